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
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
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
 * In 3D everything but the sums is read from the triangles around each node, node by node on the worker team
 * for a large mesh; the sums run in the order of the cells, so the figures do not depend on the threads.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfacesMeshMeasures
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
  using PointType = typename MeshType::PointType;
  static constexpr unsigned int NoComponent = ~0u;
  static constexpr std::size_t  Nowhere = std::numeric_limits<std::size_t>::max();
  /** From this many cells the passes over cells and nodes run on the worker team. */
  static constexpr std::size_t MinimumCellsForThreads = 8192;

public:
  static Measures
  Compute(const MeshType * mesh)
  {
    if (mesh->GetNumberOfPoints() <= std::numeric_limits<std::uint32_t>::max())
    {
      return Work<std::uint32_t>::Run(mesh);
    }
    return Work<std::size_t>::Run(mesh);
  }

private:
  /** What a range of nodes found: its first node with a faulty directed edge and its first node whose triangles do
   * not form a single fan, with their problems. */
  struct RangeFindings
  {
    std::size_t edgeNode{ Nowhere };
    bool        edgeRepeated{ false };
    std::string edgeProblem;
    std::size_t fanNode{ Nowhere };
    std::string fanProblem;
  };

  /** The work of Compute with point numbers of type TIndex: 32 bits for every mesh of fewer than 2^32 points, which
   * halves the memory the passes read and write. */
  template <typename TIndex>
  struct Work
  {
    using Cell = std::array<TIndex, VDimension>;
    static Measures
    Run(const MeshType * mesh)
    {
      Measures          result;
      const std::size_t numberOfPoints = mesh->GetNumberOfPoints();
      std::vector<Cell> cells;
      if (!ReadCells(mesh, numberOfPoints, cells, result))
      {
        return result;
      }
      const bool                      onThreads = cells.size() >= MinimumCellsForThreads;
      const std::vector<unsigned int> componentOfPoint = NumberComponents(cells, numberOfPoints, result);
      AccumulateCells(cells,
                      numberOfPoints == 0 ? nullptr : mesh->GetPoints()->CastToSTLConstContainer().data(),
                      componentOfPoint,
                      result);
      result.measure = std::accumulate(result.componentMeasures.begin(), result.componentMeasures.end(), 0.0);
      if constexpr (VDimension == 2)
      {
        CheckContours(result, cells, componentOfPoint);
        for (const double area : result.componentMeasures)
        {
          result.holes += area < 0.0 ? 1u : 0u;
        }
        result.manifold = result.closed;
      }
      else
      {
        CheckSurface(result, cells, componentOfPoint, onThreads);
      }
      return result;
    }

    /** The cells' point identifiers; false (with the problem) when a cell is not a segment (2D) or a triangle (3D),
     * the first such cell in order, or names a point the mesh does not have. */
    static bool
    ReadCells(const MeshType * mesh, std::size_t numberOfPoints, std::vector<Cell> & cells, Measures & result)
    {
      if (mesh->GetCells() == nullptr)
      {
        return true;
      }
      const auto &      source = mesh->GetCells()->CastToSTLConstContainer();
      const std::size_t count = source.size();
      cells.resize(count);
      // Each range keeps its first bad cell; the first range's that has one is the first of all.
      std::array<std::size_t, TSurfacesDetail::RangesPerPass> firstBad;
      firstBad.fill(Nowhere);
      TSurfacesDetail::ForEachRange(
        count, count >= MinimumCellsForThreads, [&](std::size_t range, std::size_t first, std::size_t end) {
          for (std::size_t i = first; i < end; ++i)
          {
            const auto * cell = source[i];
            if (static_cast<std::size_t>(cell->PointIdsEnd() - cell->PointIdsBegin()) != VDimension)
            {
              firstBad[range] = i;
              return;
            }
            for (unsigned int k = 0; k < VDimension; ++k)
            {
              const auto id = cell->PointIdsBegin()[k];
              if (id >= numberOfPoints)
              {
                firstBad[range] = i;
                return;
              }
              cells[i][k] = static_cast<TIndex>(id);
            }
          }
        });
      const auto bad = std::find_if(firstBad.begin(), firstBad.end(), [](std::size_t i) { return i != Nowhere; });
      if (bad == firstBad.end())
      {
        return true;
      }
      const auto *      cell = source[*bad];
      const std::size_t size = static_cast<std::size_t>(cell->PointIdsEnd() - cell->PointIdsBegin());
      result.problem = size != VDimension ? "a cell with " + std::to_string(size) + " points"
                                          : "cell " + std::to_string(*bad) + " names a point the mesh does not have";
      cells.clear();
      return false;
    }

    /** The component of each point used by a cell (NoComponent for the others), the components numbered in the
     * order of their first point. Sets the number of components. */
    static std::vector<unsigned int>
    NumberComponents(const std::vector<Cell> & cells, std::size_t numberOfPoints, Measures & result)
    {
      std::vector<TIndex> parent(numberOfPoints);
      std::iota(parent.begin(), parent.end(), TIndex{ 0 });
      std::vector<unsigned int> componentOfPoint(numberOfPoints, NoComponent);
      for (const auto & cell : cells)
      {
        componentOfPoint[cell[0]] = 0;
        for (std::size_t k = 1; k < cell.size(); ++k)
        {
          componentOfPoint[cell[k]] = 0;
          Unite(parent, cell[0], cell[k]);
        }
      }
      std::vector<unsigned int> componentOfRoot(numberOfPoints, NoComponent);
      for (std::size_t i = 0; i < numberOfPoints; ++i)
      {
        if (componentOfPoint[i] != NoComponent)
        {
          auto & component = componentOfRoot[Find(parent, static_cast<TIndex>(i))];
          if (component == NoComponent)
          {
            component = result.components++;
          }
          componentOfPoint[i] = component;
        }
      }
      result.componentMeasures.assign(result.components, 0.0);
      return componentOfPoint;
    }

    /** Adds each cell's signed area / volume to its component and its length / area to the boundary measure, in
     * the order of the cells. */
    static void
    AccumulateCells(const std::vector<Cell> &         cells,
                    const PointType *                 points,
                    const std::vector<unsigned int> & componentOfPoint,
                    Measures &                        result)
    {
      for (const auto & cell : cells)
      {
        const unsigned int component = componentOfPoint[cell[0]];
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
    }

    static TIndex
    Find(std::vector<TIndex> & parent, TIndex i)
    {
      while (parent[i] != i)
      {
        parent[i] = parent[parent[i]];
        i = parent[i];
      }
      return i;
    }

    static void
    Unite(std::vector<TIndex> & parent, TIndex a, TIndex b)
    {
      parent[Find(parent, a)] = Find(parent, b);
    }

    /** 2D: every used node starts one segment and ends one; the first node in order that does not is the problem. */
    static void
    CheckContours(Measures &                        result,
                  const std::vector<Cell> &         cells,
                  const std::vector<unsigned int> & componentOfPoint)
    {
      result.closed = true;
      result.oriented = true;
      const std::size_t         numberOfPoints = componentOfPoint.size();
      std::vector<unsigned int> outgoing(numberOfPoints, 0), incoming(numberOfPoints, 0);
      for (const auto & cell : cells)
      {
        ++outgoing[cell[0]];
        ++incoming[cell[1]];
      }
      for (std::size_t i = 0; i < numberOfPoints; ++i)
      {
        if (componentOfPoint[i] == NoComponent)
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

    /** For node v and triangle (v, a, b) in cyclic order, a -> b is a step around v's fan; v -> a is then a directed
     * edge leaving v and b -> v one arriving at it. */
    using Step = std::pair<TIndex, TIndex>;

    /** The steps of every node, node by node in one array (node v's from first[v] to first[v + 1]), each node's in
     * the order of the cells. */
    struct FanSteps
    {
      std::vector<std::size_t> first;
      std::vector<Step>        steps;
    };

    static FanSteps
    CollectSteps(const std::vector<Cell> & cells, std::size_t numberOfPoints)
    {
      FanSteps fans;
      fans.first.assign(numberOfPoints + 1, 0);
      for (const auto & cell : cells)
      {
        for (const auto id : cell)
        {
          ++fans.first[id + 1];
        }
      }
      std::partial_sum(fans.first.begin(), fans.first.end(), fans.first.begin());
      fans.steps.resize(fans.first.back());
      std::vector<std::size_t> filled(fans.first.begin(), fans.first.end() - 1);
      for (const auto & cell : cells)
      {
        for (unsigned int k = 0; k < 3; ++k)
        {
          fans.steps[filled[cell[k]]++] = Step{ cell[(k + 1) % 3], cell[(k + 2) % 3] };
        }
      }
      return fans;
    }

    /** Sorts one node's steps by their first node, keeping the order of the cells among equal ones. */
    static void
    SortStepsStably(Step * begin, Step * end)
    {
      // A node has a handful of steps: insertion sort, without the buffer std::stable_sort allocates.
      if (end - begin > 32)
      {
        std::stable_sort(begin, end, [](const Step & x, const Step & y) { return x.first < y.first; });
        return;
      }
      for (Step * it = begin + 1; it < end; ++it)
      {
        const Step step = *it;
        Step *     hole = it;
        for (; hole != begin && (hole - 1)->first > step.first; --hole)
        {
          *hole = *(hole - 1);
        }
        *hole = step;
      }
    }

    /** Node v's directed edges, in the order of the nodes they lead to: the first that is used more than once
     * (not oriented) or has no opposite half (an open boundary, or a neighbour of the opposite orientation); and
     * how many edges v counts for the Euler characteristic (each edge once: from its smaller end when both
     * halves exist). The steps are sorted by their first node. */
    static unsigned int
    CheckEdgesOf(std::size_t v, const Step * begin, const Step * end, RangeFindings & findings)
    {
      unsigned int counted = 0;
      for (const Step * it = begin; it != end;)
      {
        const std::size_t a = it->first;
        const Step *      next = it;
        while (next != end && next->first == a)
        {
          ++next;
        }
        const bool paired = std::any_of(begin, end, [a](const Step & step) { return step.second == a; });
        if (findings.edgeNode == Nowhere)
        {
          if (next - it != 1)
          {
            findings.edgeNode = v;
            findings.edgeRepeated = true;
            findings.edgeProblem = "a directed edge is used " + std::to_string(next - it) + " times";
          }
          else if (!paired)
          {
            findings.edgeNode = v;
            findings.edgeProblem = "edge (" + std::to_string(v) + ", " + std::to_string(a) + ") has no opposite half";
          }
        }
        counted += v < a || !paired ? 1u : 0u;
        it = next;
      }
      return counted;
    }

    /** Whether node v's triangles, linked through their shared edges, form one cycle (no pinch); else the problem.
     * The steps are sorted by their first node; of steps with the same first node the last (the latest cell's)
     * stays, and they are compacted in place. */
    static bool
    FanIsSingle(std::size_t v, Step * begin, Step * end, std::string & problem)
    {
      Step * kept = begin;
      for (Step * it = begin; it != end; ++it)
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
        const Step * next =
          std::lower_bound(begin, end, current, [](const Step & entry, std::size_t key) { return entry.first < key; });
        if (next == end || next->first != current)
        {
          problem = "the fan around node " + std::to_string(v) + " is open";
          return false;
        }
        current = next->second;
        ++walked;
      } while (current != start && walked <= size);
      if (walked != size)
      {
        problem = "node " + std::to_string(v) + " joins " + "several fans (a pinch)";
        return false;
      }
      return true;
    }

    /** 3D: closed and oriented (every directed edge used once, with its opposite half), the Euler characteristic
     * and genus of each component, and manifold (closed, and a single fan around every node). The first problem
     * in the order of the nodes is reported: the first directed edge's, else the first fan's. */
    static void
    CheckSurface(Measures &                        result,
                 const std::vector<Cell> &         cells,
                 const std::vector<unsigned int> & componentOfPoint,
                 bool                              onThreads)
    {
      const std::size_t                                         numberOfPoints = componentOfPoint.size();
      FanSteps                                                  fans = CollectSteps(cells, numberOfPoints);
      std::vector<unsigned int>                                 edgesOfNode(numberOfPoints, 0);
      std::array<RangeFindings, TSurfacesDetail::RangesPerPass> findings;
      TSurfacesDetail::ForEachRange(
        numberOfPoints, onThreads, [&](std::size_t range, std::size_t first, std::size_t end) {
          RangeFindings & found = findings[range];
          for (std::size_t v = first; v < end; ++v)
          {
            Step * const begin = fans.steps.data() + fans.first[v];
            Step * const stop = fans.steps.data() + fans.first[v + 1];
            if (begin == stop)
            {
              continue;
            }
            SortStepsStably(begin, stop);
            edgesOfNode[v] = CheckEdgesOf(v, begin, stop, found);
            if (found.fanNode == Nowhere && !FanIsSingle(v, begin, stop, found.fanProblem))
            {
              found.fanNode = v;
            }
          }
        });
      result.closed = true;
      result.oriented = true;
      const auto edgeFault =
        std::find_if(findings.begin(), findings.end(), [](const RangeFindings & f) { return f.edgeNode != Nowhere; });
      if (edgeFault != findings.end())
      {
        (edgeFault->edgeRepeated ? result.oriented : result.closed) = false;
        result.problem = edgeFault->edgeProblem;
      }
      std::vector<long> euler(result.components, 0);
      for (std::size_t v = 0; v < numberOfPoints; ++v)
      {
        if (componentOfPoint[v] != NoComponent)
        {
          euler[componentOfPoint[v]] += 1L - static_cast<long>(edgesOfNode[v]);
        }
      }
      for (const auto & cell : cells)
      {
        ++euler[componentOfPoint[cell[0]]];
      }
      result.eulerCharacteristic = std::accumulate(euler.begin(), euler.end(), 0L);
      for (const long chi : euler)
      {
        result.holes += static_cast<unsigned int>(std::max(0L, (2 - chi) / 2));
      }
      const auto fanFault =
        std::find_if(findings.begin(), findings.end(), [](const RangeFindings & f) { return f.fanNode != Nowhere; });
      result.manifold = result.closed && fanFault == findings.end();
      if (result.closed && fanFault != findings.end())
      {
        result.problem = fanFault->fanProblem;
      }
    }
  };
};

} // end namespace itk

#endif
