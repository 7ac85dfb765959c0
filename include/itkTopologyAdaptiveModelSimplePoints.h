/*=========================================================================
 *
 *  Copyright NumFOCUS
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         https://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/
#ifndef itkTopologyAdaptiveModelSimplePoints_h
#define itkTopologyAdaptiveModelSimplePoints_h

#include "itkSimplicialGridVertexLink.h"
#include "itkTopologyAdaptiveModelBoundary.h"

#include <array>
#include <vector>

namespace itk
{

/** \class TopologyAdaptiveModelSimplePoints
 * \brief Topology-preserving deformation: keeps the burns of a deformation step that change no model's
 * topology.
 *
 * McInerney's thesis, sections 5.2.3 (2D) and 6.3.1 (3D): a vertex may burn only when it is a simple point of
 * its model's burned set, i.e. the burned part of its link in the triangulation (6 neighbours in 2D, 14 in
 * 3D; SimplicialGridVertexLink) is one contractible piece: one connected component with Euler characteristic
 * 1. Burns are then decided one after another, each seeing the ones accepted before it, so two neighbours
 * that would together close a hole are never both taken. Models then meet themselves and each other without
 * merging, splitting or closing holes.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TopologyAdaptiveModelSimplePoints
{
public:
  using BoundaryType = TopologyAdaptiveModelBoundary<VDimension>;
  using GridType = typename BoundaryType::GridType;
  using GridIndexType = typename GridType::GridIndexType;
  using ModelIdentifier = typename BoundaryType::ModelIdentifier;
  using Burning = typename BoundaryType::Burning;

  /** Whether burning `vertex` for `model` leaves the model's topology unchanged, given the labels. */
  static bool
  IsSimplePoint(const GridType &                                grid,
                const typename BoundaryType::VertexLabelArray & labels,
                const GridIndexType &                           vertex,
                ModelIdentifier                                 model)
  {
    const auto &                       link = SimplicialGridVertexLink<VDimension>::Get();
    constexpr unsigned int             LinkSize = 2 * GridType::EdgeDirectionsPerVertex;
    std::array<bool, LinkSize>         inside{};
    std::array<unsigned int, LinkSize> parent{};
    long                               euler = 0;
    for (unsigned int k = 0; k < LinkSize; ++k)
    {
      GridIndexType neighbour = vertex;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        neighbour[axis] += link.offsets[k][axis];
      }
      inside[k] = grid.IsInside(neighbour) && labels[grid.VertexKeyOf(neighbour)] == model;
      parent[k] = k;
      euler += inside[k] ? 1 : 0;
    }
    if (euler == 0 || euler == static_cast<long>(LinkSize))
    {
      return false; // an isolated new piece, or a filled cavity
    }
    auto find = [&parent](unsigned int k) {
      while (parent[k] != k)
      {
        k = parent[k] = parent[parent[k]];
      }
      return k;
    };
    unsigned int pieces = static_cast<unsigned int>(euler);
    for (const auto & edge : link.edges)
    {
      if (inside[edge[0]] && inside[edge[1]])
      {
        --euler;
        const unsigned int a = find(edge[0]), b = find(edge[1]);
        if (a != b)
        {
          parent[a] = b;
          --pieces;
        }
      }
    }
    for (const auto & triangle : link.triangles)
    {
      euler += (inside[triangle[0]] && inside[triangle[1]] && inside[triangle[2]]) ? 1 : 0;
    }
    // The burned part of the link is contractible: one piece with Euler characteristic 1.
    return pieces == 1 && euler == 1;
  }

  /** The burns that leave every model's topology unchanged, in the order they were accepted; the others go to
   * `refused` when it is given. The labels are changed tentatively while deciding and restored before
   * returning; the caller burns the kept ones. */
  static std::vector<Burning>
  KeepSimplePoints(BoundaryType &               boundary,
                   const std::vector<Burning> & burns,
                   std::vector<Burning> *       refused = nullptr)
  {
    const GridType &     grid = boundary.GetGrid();
    auto &               labels = boundary.GetVertexLabels();
    std::vector<Burning> kept;
    std::vector<bool>    taken(burns.size(), false);
    // A burn can become simple once a neighbour is burned: sweep until nothing changes.
    for (bool changed = true; changed;)
    {
      changed = false;
      for (std::size_t i = 0; i < burns.size(); ++i)
      {
        if (!taken[i] && IsSimplePoint(grid, labels, grid.VertexIndexOf(burns[i].first), burns[i].second))
        {
          labels[burns[i].first] = burns[i].second;
          kept.push_back(burns[i]);
          taken[i] = true;
          changed = true;
        }
      }
    }
    for (const auto & burn : kept)
    {
      labels[burn.first] = 0;
    }
    for (std::size_t i = 0; refused != nullptr && i < burns.size(); ++i)
    {
      if (!taken[i])
      {
        refused->push_back(burns[i]);
      }
    }
    return kept;
  }
};

} // end namespace itk

#endif
