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
#ifndef itkSimplicialGridVertexLink_h
#define itkSimplicialGridVertexLink_h

#include "itkSimplicialGrid.h"

#include <algorithm>
#include <vector>

namespace itk
{

/** \class SimplicialGridVertexLink
 * \brief The link of a grid vertex in the Freudenthal triangulation: its 6 (2D) or 14 (3D) edge neighbours
 * and the edges (and, in 3D, the triangles) among them that the simplices around the vertex contribute.
 *
 * The simple-point test of topology-preserving deformation (thesis 5.2.3, 6.3.1) reads it. Built once from
 * a reference vertex; offsets are relative to the vertex.
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
struct ITK_TEMPLATE_EXPORT SimplicialGridVertexLink
{
  using GridType = SimplicialGrid<VDimension>;
  std::array<typename GridType::GridIndexType, 2 * GridType::EdgeDirectionsPerVertex> offsets{};
  std::vector<std::array<unsigned int, 2>>                                            edges;
  std::vector<std::array<unsigned int, 3>>                                            triangles;

  SimplicialGridVertexLink()
  {
    offsets = GridType::NeighbourOffsets();
    GridType                              grid;
    typename GridType::PointType          origin;
    typename GridType::DirectionType      direction;
    typename GridType::VectorType         cell;
    std::array<std::uint64_t, VDimension> counts{};
    origin.Fill(0.0);
    direction.SetIdentity();
    cell.Fill(1.0);
    counts.fill(3);
    grid.SetGeometry(origin, direction, cell, counts);
    typename GridType::GridIndexType centre{};
    centre.fill(1);
    std::vector<typename GridType::SimplexKey> around;
    grid.SimplicesAroundVertex(centre, around);
    for (const auto simplex : around)
    {
      std::vector<unsigned int> opposite;
      for (const auto & vertex : grid.SimplexVerticesOf(simplex))
      {
        if (vertex == centre)
        {
          continue;
        }
        typename GridType::GridIndexType offset{};
        for (unsigned int axis = 0; axis < VDimension; ++axis)
        {
          offset[axis] = vertex[axis] - centre[axis];
        }
        opposite.push_back(
          static_cast<unsigned int>(std::find(offsets.begin(), offsets.end(), offset) - offsets.begin()));
      }
      std::sort(opposite.begin(), opposite.end());
      for (std::size_t a = 0; a < opposite.size(); ++a)
      {
        for (std::size_t b = a + 1; b < opposite.size(); ++b)
        {
          edges.push_back({ opposite[a], opposite[b] });
        }
      }
      if (VDimension == 3)
      {
        triangles.push_back({ opposite[0], opposite[1], opposite[VDimension - 1] });
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }

  static const SimplicialGridVertexLink &
  Get()
  {
    static const SimplicialGridVertexLink link;
    return link;
  }
};
} // end namespace itk

#endif
