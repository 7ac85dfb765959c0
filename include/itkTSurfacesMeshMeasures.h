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
#ifndef itkTSurfacesMeshMeasures_h
#define itkTSurfacesMeshMeasures_h

#include "itkMesh.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <string>
#include <vector>

namespace itk
{

/** \class TSurfacesMeshMeasures
 * \brief Topology and size of a model's mesh: closed, manifold, oriented; components, Euler characteristic,
 * holes or genus; area and perimeter (2D) or volume and surface area (3D).
 *
 * Works on the meshes TSurfaceModelToMesh builds (2D: oriented line cells; 3D: triangles) and on any
 * other mesh of that form. These are the invariants the deformation step must keep (docs/engine.md) and
 * the topology numbers of every report (docs/command-line.md).
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class TSurfacesMeshMeasures
{
public:
  using MeshType = Mesh<double, VDimension>;

  struct Measures
  {
    /** Every node in exactly two segments (2D) / every edge in exactly two triangles (3D). */
    bool closed{ false };
    /** 3D: the triangles around every node form a single fan; 2D: as closed. */
    bool manifold{ false };
    /** Neighbouring cells agree on orientation (each directed edge used once). */
    bool oriented{ false };
    /** Connected components (2D: closed contours). */
    unsigned int components{ 0 };
    /** 3D: V - E + F of the whole mesh; 2D: 0 for closed contours. */
    long eulerCharacteristic{ 0 };
    /** 2D: contours with negative signed area (the boundaries of holes). 3D: total genus, sum of (2 - chi)/2. */
    unsigned int holes{ 0 };
    /** Signed area (2D) or volume (3D) enclosed, summed over components. */
    double measure{ 0.0 };
    /** Perimeter (2D) or surface area (3D). */
    double boundaryMeasure{ 0.0 };
    /** Signed area / volume of each component. */
    std::vector<double> componentMeasures;
    /** Empty when closed, manifold and oriented, else the first problem found. */
    std::string problem;
  };

  TSurfacesMeshMeasures() = delete;

private:
  using Cell = std::array<std::size_t, VDimension>;
  using DirectedEdge = std::pair<std::size_t, std::size_t>;
  /** The directed edges of the cells with the number of cells using each, sorted (flat: the meshes have
   * hundreds of thousands of edges, and a node-based map made the measures slower than the segmentation). */
  class DirectedEdges
  {
  public:
    explicit DirectedEdges(std::vector<DirectedEdge> edges)
    {
      std::sort(edges.begin(), edges.end());
      for (const auto & edge : edges)
      {
        if (!m_Counts.empty() && m_Counts.back().first == edge)
        {
          ++m_Counts.back().second;
        }
        else
        {
          m_Counts.emplace_back(edge, 1u);
        }
      }
    }
    auto
    begin() const
    {
      return m_Counts.begin();
    }
    auto
    end() const
    {
      return m_Counts.end();
    }
    bool
    Contains(const DirectedEdge & edge) const
    {
      const auto found =
        std::lower_bound(m_Counts.begin(), m_Counts.end(), edge, [](const auto & entry, const DirectedEdge & key) {
          return entry.first < key;
        });
      return found != m_Counts.end() && found->first == edge;
    }

  private:
    std::vector<std::pair<DirectedEdge, unsigned int>> m_Counts;
  };
  static constexpr unsigned int NoComponent = ~0u;

public:
  static Measures
  Compute(const MeshType * mesh)
  {
    Measures                 result;
    const std::size_t        numberOfPoints = mesh->GetNumberOfPoints();
    std::vector<std::size_t> parent(numberOfPoints);
    std::iota(parent.begin(), parent.end(), std::size_t{ 0 });
    std::vector<Cell> cells;
    if (!ReadCells(mesh, parent, cells, result))
    {
      return result;
    }
    std::vector<PointType> points(numberOfPoints);
    for (std::size_t i = 0; i < numberOfPoints; ++i)
    {
      points[i] = mesh->GetPoint(i);
    }
    std::vector<bool>               used;
    const std::vector<unsigned int> componentOfRoot = NumberComponents(cells, parent, used, result);
    const DirectedEdges             directedEdges(AccumulateCells(cells, points, parent, componentOfRoot, result));
    result.measure = std::accumulate(result.componentMeasures.begin(), result.componentMeasures.end(), 0.0);
    CheckClosedAndOriented(result, cells, directedEdges, numberOfPoints, used);
    if constexpr (VDimension == 2)
    {
      for (const double area : result.componentMeasures)
      {
        result.holes += area < 0.0 ? 1u : 0u;
      }
      result.manifold = result.closed;
    }
    else
    {
      ComputeEulerAndGenus(result, cells, directedEdges, used, parent, componentOfRoot);
      result.manifold = result.closed && FansAreSingle(cells, numberOfPoints, result);
    }
    return result;
  }

private:
  using PointType = typename MeshType::PointType;

  /** The cells' point identifiers, their points united into components; false (with the problem) when a
   * cell is not a segment (2D) or a triangle (3D). */
  static bool
  ReadCells(const MeshType * mesh, std::vector<std::size_t> & parent, std::vector<Cell> & cells, Measures & result)
  {
    cells.reserve(mesh->GetNumberOfCells());
    for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
    {
      const auto *      cell = it.Value();
      const std::size_t size = static_cast<std::size_t>(cell->PointIdsEnd() - cell->PointIdsBegin());
      if (size != VDimension)
      {
        result.problem = "a cell with " + std::to_string(size) + " points";
        return false;
      }
      Cell ids{};
      std::copy(cell->PointIdsBegin(), cell->PointIdsEnd(), ids.begin());
      for (std::size_t k = 1; k < ids.size(); ++k)
      {
        Unite(parent, ids[0], ids[k]);
      }
      cells.push_back(ids);
    }
    return true;
  }

  /** The component number of each root, over the points used by cells, numbered in the order of their first
   * point; `used` marks those points. Sets the number of components. */
  static std::vector<unsigned int>
  NumberComponents(const std::vector<Cell> &  cells,
                   std::vector<std::size_t> & parent,
                   std::vector<bool> &        used,
                   Measures &                 result)
  {
    const std::size_t         numberOfPoints = parent.size();
    std::vector<unsigned int> componentOfRoot(numberOfPoints, NoComponent);
    used.assign(numberOfPoints, false);
    for (const auto & cell : cells)
    {
      for (const auto id : cell)
      {
        used[id] = true;
      }
    }
    for (std::size_t i = 0; i < numberOfPoints; ++i)
    {
      if (used[i] && componentOfRoot[Find(parent, i)] == NoComponent)
      {
        componentOfRoot[Find(parent, i)] = result.components++;
      }
    }
    result.componentMeasures.assign(result.components, 0.0);
    return componentOfRoot;
  }

  /** Adds each cell's signed area / volume to its component and its length / area to the boundary measure;
   * returns the cells' directed edges (3D: all three; 2D: the segment). */
  static std::vector<DirectedEdge>
  AccumulateCells(const std::vector<Cell> &         cells,
                  const std::vector<PointType> &    points,
                  std::vector<std::size_t> &        parent,
                  const std::vector<unsigned int> & componentOfRoot,
                  Measures &                        result)
  {
    std::vector<DirectedEdge> edges;
    edges.reserve(cells.size() * (VDimension == 3 ? 3 : 1));
    for (const auto & cell : cells)
    {
      const unsigned int component = componentOfRoot[Find(parent, cell[0])];
      for (std::size_t k = 0; k < cell.size(); ++k)
      {
        if (VDimension == 3 || k == 0)
        {
          edges.emplace_back(cell[k], cell[(k + 1) % cell.size()]);
        }
      }
      if constexpr (VDimension == 2)
      {
        const auto & a = points[cell[0]];
        const auto & b = points[cell[1]];
        result.componentMeasures[component] += 0.5 * (a[0] * b[1] - a[1] * b[0]);
        result.boundaryMeasure += a.EuclideanDistanceTo(b);
      }
      else
      {
        const auto & a = points[cell[0]];
        const auto & b = points[cell[1]];
        const auto & c = points[cell[2]];
        const auto   normal = CrossProduct(b - a, c - a);
        result.componentMeasures[component] += (a[0] * normal[0] + a[1] * normal[1] + a[2] * normal[2]) / 6.0;
        result.boundaryMeasure += 0.5 * normal.GetNorm();
      }
    }
    return edges;
  }


  static std::size_t
  Find(std::vector<std::size_t> & parent, std::size_t i)
  {
    while (parent[i] != i)
    {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  }

  static void
  Unite(std::vector<std::size_t> & parent, std::size_t a, std::size_t b)
  {
    parent[Find(parent, a)] = Find(parent, b);
  }

  static void
  CheckClosedAndOriented(Measures &                result,
                         const std::vector<Cell> & cells,
                         const DirectedEdges &     directedEdges,
                         std::size_t               numberOfPoints,
                         const std::vector<bool> & used)
  {
    result.closed = true;
    result.oriented = true;
    if constexpr (VDimension == 2)
    {
      std::vector<unsigned int> outgoing(numberOfPoints, 0), incoming(numberOfPoints, 0);
      for (const auto & cell : cells)
      {
        ++outgoing[cell[0]];
        ++incoming[cell[1]];
      }
      for (std::size_t i = 0; i < numberOfPoints; ++i)
      {
        if (!used[i])
        {
          continue;
        }
        if (outgoing[i] + incoming[i] != 2)
        {
          result.closed = false;
          result.problem =
            "node " + std::to_string(i) + " lies in " + std::to_string(outgoing[i] + incoming[i]) + " segments";
          return;
        }
        if (outgoing[i] != 1)
        {
          result.oriented = false;
          result.problem = "segments at node " + std::to_string(i) + " disagree on orientation";
          return;
        }
      }
    }
    else
    {
      for (const auto & edge : directedEdges)
      {
        if (edge.second != 1)
        {
          result.oriented = false;
          result.problem = "a directed edge is used " + std::to_string(edge.second) + " times";
          return;
        }
        if (!directedEdges.Contains({ edge.first.second, edge.first.first }))
        {
          // An open boundary, or a neighbour of the opposite orientation.
          result.closed = false;
          result.problem = "edge (" + std::to_string(edge.first.first) + ", " + std::to_string(edge.first.second) +
                           ") has no opposite half";
          return;
        }
      }
    }
  }

  static void
  ComputeEulerAndGenus(Measures &                        result,
                       const std::vector<Cell> &         cells,
                       const DirectedEdges &             directedEdges,
                       const std::vector<bool> &         used,
                       std::vector<std::size_t> &        parent,
                       const std::vector<unsigned int> & componentOfRoot)
  {
    std::vector<long> euler(result.components, 0);
    for (std::size_t i = 0; i < used.size(); ++i)
    {
      if (used[i])
      {
        ++euler[componentOfRoot[Find(parent, i)]];
      }
    }
    for (const auto & edge : directedEdges)
    {
      if (edge.first.first < edge.first.second || !directedEdges.Contains({ edge.first.second, edge.first.first }))
      {
        --euler[componentOfRoot[Find(parent, edge.first.first)]];
      }
    }
    for (const auto & cell : cells)
    {
      ++euler[componentOfRoot[Find(parent, cell[0])]];
    }
    result.eulerCharacteristic = std::accumulate(euler.begin(), euler.end(), 0L);
    for (const long chi : euler)
    {
      result.holes += static_cast<unsigned int>(std::max(0L, (2 - chi) / 2));
    }
  }

  /** The triangles around each node, linked through their shared edges, form one cycle (no pinch). */
  static bool
  FansAreSingle(const std::vector<Cell> & cells, std::size_t numberOfPoints, Measures & result)
  {
    // For node v and triangle (v, a, b) in cyclic order, a -> b is a step around v's fan. The steps of all
    // nodes are kept in one array, node by node; a repeated a keeps its last b, as a map assignment would.
    std::vector<std::size_t> first(numberOfPoints + 1, 0);
    for (const auto & cell : cells)
    {
      for (const auto id : cell)
      {
        ++first[id + 1];
      }
    }
    std::partial_sum(first.begin(), first.end(), first.begin());
    std::vector<DirectedEdge> steps(first.back());
    std::vector<std::size_t>  filled(first.begin(), first.end() - 1);
    for (const auto & cell : cells)
    {
      for (unsigned int k = 0; k < 3; ++k)
      {
        steps[filled[cell[k]]++] = { cell[(k + 1) % 3], cell[(k + 2) % 3] };
      }
    }
    for (std::size_t v = 0; v < numberOfPoints; ++v)
    {
      const auto begin = steps.begin() + static_cast<std::ptrdiff_t>(first[v]);
      auto       end = steps.begin() + static_cast<std::ptrdiff_t>(first[v + 1]);
      if (begin == end)
      {
        continue;
      }
      std::stable_sort(begin, end, [](const DirectedEdge & x, const DirectedEdge & y) { return x.first < y.first; });
      // Of equal keys the last (stably sorted: the latest cell) stays.
      auto kept = begin;
      for (auto it = begin; it != end; ++it)
      {
        if (it + 1 == end || (it + 1)->first != it->first)
        {
          *kept++ = *it;
        }
      }
      end = kept;
      const auto        size = static_cast<std::size_t>(end - begin);
      const std::size_t start = begin->first;
      std::size_t       current = start;
      std::size_t       walked = 0;
      do
      {
        const auto next = std::lower_bound(
          begin, end, current, [](const DirectedEdge & entry, std::size_t key) { return entry.first < key; });
        if (next == end || next->first != current)
        {
          result.problem = "the fan around node " + std::to_string(v) + " is open";
          return false;
        }
        current = next->second;
        ++walked;
      } while (current != start && walked <= size);
      if (walked != size)
      {
        result.problem = "node " + std::to_string(v) + " joins " + "several fans (a pinch)";
        return false;
      }
    }
    return true;
  }
};

} // end namespace itk

#endif
