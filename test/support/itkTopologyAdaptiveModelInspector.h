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
#ifndef itkTopologyAdaptiveModelInspector_h
#define itkTopologyAdaptiveModelInspector_h

#include "itkTopologyAdaptiveModel.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace itk
{

/** \class TopologyAdaptiveModelInspector
 * \brief Test support: checks the ACD engine's invariants against the labels, visiting the whole grid.
 *
 * Every boundary simplex (a simplex whose vertices carry more than one label) holds exactly the elements
 * marching triangles / tetrahedra give for its labels and no other simplex holds a record (McInerney's thesis,
 * section 4.3: the model is the iso-contour of the burned set); no element lies in a cube outside the domain;
 * every node lies strictly inside a grid edge that crosses from its model to another state, and has
 * elements. The cost follows the grid, not the front: for tests only, not part of the installed library.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class TopologyAdaptiveModelInspector
{
public:
  using ModelType = TopologyAdaptiveModel<VDimension>;
  using BoundaryType = typename ModelType::BoundaryType;
  using GridType = typename ModelType::GridType;
  using GridIndexType = typename GridType::GridIndexType;
  using SimplexKey = typename GridType::SimplexKey;
  using VertexKey = typename GridType::VertexKey;
  using ModelIdentifier = typename ModelType::ModelIdentifier;
  using IsoContourType = typename ModelType::IsoContourType;

  /** An empty string when every invariant holds, else the first violations, one a line. */
  static std::string
  CheckInvariants(const ModelType & model)
  {
    Problems             problems;
    const BoundaryType & boundary = model.GetBoundary();
    CheckBoundarySimplices(boundary, problems);
    CheckNodes(boundary, problems);
    return problems.text.str();
  }

private:
  struct Problems
  {
    std::ostringstream text;
    unsigned int       reported{ 0 };
    void
    Report(const std::string & problem)
    {
      if (reported++ < 8)
      {
        text << problem << "\n";
      }
    }
  };

  /** The simplices whose vertices carry more than one label, sorted. */
  static std::vector<SimplexKey>
  ExpectedBoundarySimplices(const BoundaryType & boundary)
  {
    const GridType &        grid = boundary.GetGrid();
    const auto &            labels = boundary.GetVertexLabels();
    std::vector<SimplexKey> expected, around;
    for (VertexKey key = 0; key < grid.GetTotalNumberOfVertices(); ++key)
    {
      if (labels[key] == 0)
      {
        continue;
      }
      grid.SimplicesAroundVertex(grid.VertexIndexOf(key), around);
      for (const SimplexKey simplex : around)
      {
        for (const auto & other : grid.SimplexVerticesOf(simplex))
        {
          if (labels[grid.VertexKeyOf(other)] != labels[key])
          {
            expected.push_back(simplex);
            break;
          }
        }
      }
    }
    std::sort(expected.begin(), expected.end());
    expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
    return expected;
  }

  /** The number of elements marching simplices give for a simplex's labels. */
  static unsigned int
  ExpectedElements(const BoundaryType & boundary, SimplexKey simplex, unsigned int permutation)
  {
    const auto   labels = boundary.VertexLabelsOf(boundary.GetGrid().SimplexVerticesOf(simplex));
    unsigned int count = 0;
    for (unsigned int v = 0; v <= VDimension; ++v)
    {
      if (labels[v] == 0 || std::find(labels.begin(), labels.begin() + v, labels[v]) != labels.begin() + v)
      {
        continue;
      }
      unsigned int mask = 0;
      for (unsigned int w = 0; w <= VDimension; ++w)
      {
        mask |= (labels[w] == labels[v] ? 1u : 0u) << w;
      }
      if (mask != (1u << (VDimension + 1)) - 1)
      {
        count += IsoContourType::GetPiece(permutation, mask).numberOfElements;
      }
    }
    return count;
  }

  static void
  CheckBoundarySimplices(const BoundaryType & boundary, Problems & problems)
  {
    const GridType & grid = boundary.GetGrid();
    const auto       expected = ExpectedBoundarySimplices(boundary);
    if (expected.size() != boundary.GetNumberOfBoundarySimplices())
    {
      problems.Report("boundary simplices: " + std::to_string(boundary.GetNumberOfBoundarySimplices()) + " recorded, " +
                      std::to_string(expected.size()) + " expected from the labels");
    }
    for (const SimplexKey simplex : expected)
    {
      const auto * found = boundary.FindSimplex(simplex);
      if (found == nullptr)
      {
        problems.Report("boundary simplex " + std::to_string(simplex) + " has no elements");
        continue;
      }
      GridIndexType corner{};
      unsigned int  permutation = 0;
      grid.DecodeSimplex(simplex, corner, permutation);
      if (!grid.IsCubeInside(corner))
      {
        problems.Report("element outside the domain in simplex " + std::to_string(simplex));
      }
      const unsigned int expectedElements = ExpectedElements(boundary, simplex, permutation);
      if (expectedElements != found->numberOfElements)
      {
        problems.Report("simplex " + std::to_string(simplex) + " holds " + std::to_string(found->numberOfElements) +
                        " elements, its labels give " + std::to_string(expectedElements));
      }
      for (unsigned int e = 0; e < found->numberOfElements; ++e)
      {
        const auto & element = boundary.GetElements()[found->elements[e]];
        if (!element.alive || element.simplex != simplex)
        {
          problems.Report("simplex " + std::to_string(simplex) + " lists a dead or foreign element");
        }
      }
    }
  }

  static void
  CheckNodes(const BoundaryType & boundary, Problems & problems)
  {
    const GridType & grid = boundary.GetGrid();
    const double     margin = boundary.GetEdgeMargin();
    for (const auto & node : boundary.GetNodes())
    {
      if (!node.alive)
      {
        continue;
      }
      const auto            ends = grid.EdgeVertices(node.edge);
      const ModelIdentifier insideLabel =
        boundary.GetVertexLabel(grid.VertexKeyOf(node.insideEndIsLower ? ends.first : ends.second));
      const ModelIdentifier outsideLabel =
        boundary.GetVertexLabel(grid.VertexKeyOf(node.insideEndIsLower ? ends.second : ends.first));
      if (insideLabel != node.model || outsideLabel == node.model)
      {
        problems.Report("node on an edge that does not cross its model's boundary");
      }
      if (node.elements.empty())
      {
        problems.Report("node without elements");
      }
      const auto   inOut = boundary.InsideAndOutsideEnds(node);
      const double t = boundary.ParameterAlongEdge(node);
      double       off = 0.0;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        const double along = inOut.second[axis] - inOut.first[axis];
        off = std::max(off, std::abs(node.position[axis] - inOut.first[axis] - t * along));
      }
      if (off > 1e-9 || t < margin * 0.5 || t > 1.0 - margin * 0.5)
      {
        problems.Report("node off its grid edge (distance " + std::to_string(off) + ", parameter " + std::to_string(t) +
                        ")");
      }
    }
  }
};

} // end namespace itk

#endif
