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
#ifndef itkTSurfaceModelSeeding_h
#define itkTSurfaceModelSeeding_h

#include "itkMesh.h"
#include "itkSimplicialGridPredicates.h"
#include "itkTopologyAdaptiveModel.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <unordered_set>
#include <vector>

namespace itk
{

/** \class TSurfaceModelSeeding
 * \brief Starts a TopologyAdaptiveModel from a label image or from a closed mesh.
 *
 * Thesis section 5.1.4 (conversion from a classical snake / deformable surface back to a T-snake / T-surface)
 * and 5.1.5 (several seeds). Points with radii and implicit functions are seeded by the model itself
 * (SeedFromSpheres, SeedFromImplicitFunction).
 *
 * Two ways back from a closed mesh. FromMesh decides inside by even-odd crossing counts, which is right for a
 * mesh that does not cross itself. The thesis asks for a point inside the snake because a classical snake may
 * cross itself, and even-odd then takes the overlap of two lobes for outside: FromMeshAndInsidePoints burns the
 * grid vertices reachable from the given inside points along grid edges that the mesh does not cross (a flood
 * fill), which is the region the user points at whatever the mesh does elsewhere.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfaceModelSeeding
{
public:
  using ModelType = TopologyAdaptiveModel<VDimension>;
  using ModelIdentifier = typename ModelType::ModelIdentifier;
  using PointType = typename ModelType::PointType;
  using MeshType = Mesh<double, VDimension>;

  TSurfaceModelSeeding() = delete;

  /** Each grid vertex takes the label of the voxel it falls in (0 outside the image); every nonzero label
   * becomes a model of that identifier (Expand), or the nonzero region becomes model 1 (Shrink). */
  template <typename TLabelImage>
  static void
  FromLabelImage(ModelType & model, const TLabelImage * labels)
  {
    model.SeedFromVertexLabels(LabelAtPoint(labels));
  }

  /** Adds the nonzero labels of a label image to an Expand-mode model that is already seeded. */
  template <typename TLabelImage>
  static void
  AddLabelImage(ModelType & model, const TLabelImage * labels)
  {
    model.AddVertexLabels(LabelAtPoint(labels));
  }

  /** The label of the voxel a physical point falls in, 0 outside the image. */
  template <typename TLabelImage>
  static std::function<ModelIdentifier(const PointType &)>
  LabelAtPoint(const TLabelImage * labels)
  {
    if (labels == nullptr)
    {
      itkGenericExceptionMacro("TSurfaceModelSeeding: no label image");
    }
    const auto region = labels->GetBufferedRegion();
    return [labels, region](const PointType & point) -> ModelIdentifier {
      typename TLabelImage::IndexType index;
      labels->TransformPhysicalPointToIndex(point, index);
      if (!region.IsInside(index))
      {
        return 0;
      }
      const auto value = labels->GetPixel(index);
      if (value < 0 || value > ModelType::MaximumModelIdentifier)
      {
        itkGenericExceptionMacro("TSurfaceModelSeeding: label " << static_cast<double>(value)
                                                                << " is not a model identifier (1.."
                                                                << int{ ModelType::MaximumModelIdentifier } << ")");
      }
      return static_cast<ModelIdentifier>(value);
    };
  }

  /** Burns, for model `identifier`, the grid vertices inside a closed mesh (2D: line cells forming closed
   * loops; 3D: triangles). Inside is decided by exact even-odd crossing counts along grid rows. */
  static void
  FromMesh(ModelType & model, const MeshType * mesh, ModelIdentifier identifier = 1)
  {
    if (mesh == nullptr || mesh->GetNumberOfCells() == 0)
    {
      itkGenericExceptionMacro("TSurfaceModelSeeding: the seed mesh is empty");
    }
    const auto &      grid = model.GetGrid();
    const auto &      counts = grid.GetNumberOfVertices();
    const std::size_t rows = grid.GetTotalNumberOfVertices() / counts[0];
    // For every grid row along axis 0 (indexed by its other coordinates), the axis-0 positions where the
    // mesh crosses it.
    std::vector<std::vector<double>>               crossings(rows);
    std::vector<typename ModelType::GridPointType> points(mesh->GetNumberOfPoints());
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      points[i] = grid.PhysicalToGrid(mesh->GetPoint(i));
    }
    for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
    {
      const auto * cell = it.Value();
      if (cell->GetNumberOfPoints() != VDimension)
      {
        itkGenericExceptionMacro("TSurfaceModelSeeding: seed mesh cells must have " << VDimension << " points");
      }
      std::array<typename ModelType::GridPointType, VDimension> corners{};
      for (unsigned int k = 0; k < VDimension; ++k)
      {
        corners[k] = points[cell->GetPointIds()[k]];
      }
      AddRowCrossings(corners, counts, crossings);
    }
    model.SeedFromVertexLabels([&grid, &crossings, &counts, identifier](const PointType & point) -> ModelIdentifier {
      const auto  g = grid.PhysicalToGrid(point);
      std::size_t row = 0, stride = 1;
      for (unsigned int axis = 1; axis < VDimension; ++axis)
      {
        row += static_cast<std::size_t>(std::llround(g[axis])) * stride;
        stride *= counts[axis];
      }
      const auto & list = crossings[row];
      const auto   before = std::count_if(list.begin(), list.end(), [&g](double x) { return x < g[0]; });
      return (before % 2 == 1) ? identifier : ModelIdentifier{ 0 };
    });
  }

  /** Burns, for model `identifier`, the grid vertices reachable from any of `insidePoints` (physical) along grid
   * edges the closed mesh does not meet (thesis 5.1.4: the way back from a classical snake needs a point inside it).
   * Nodes start at the crossed edges' midpoints, as with FromMesh, and
   * the model resumes from there. Throws when an inside point lies outside the grid, when the mesh meets every
   * grid edge from the point to the corners of its cell (the point is too close to the mesh for the grid), and when
   * the fill reaches the grid's border (the point is outside the mesh, or the mesh is not closed). */
  static void
  FromMeshAndInsidePoints(ModelType &                    model,
                          const MeshType *               mesh,
                          const std::vector<PointType> & insidePoints,
                          ModelIdentifier                identifier = 1)
  {
    if (mesh == nullptr || mesh->GetNumberOfCells() == 0)
    {
      itkGenericExceptionMacro("TSurfaceModelSeeding: the seed mesh is empty");
    }
    if (insidePoints.empty())
    {
      itkGenericExceptionMacro("TSurfaceModelSeeding: give at least one point inside the mesh");
    }
    const auto &                            grid = model.GetGrid();
    const std::vector<Corners>              cells = CellsInGridSpace(grid, mesh);
    const std::unordered_set<std::uint64_t> blocked = BlockedEdges(grid, cells);
    std::vector<std::uint8_t>               reached(grid.GetTotalNumberOfVertices(), 0);
    for (const PointType & point : insidePoints)
    {
      Fill(grid, blocked, StartVertex(grid, cells, point), reached);
    }
    model.SeedFromVertexLabels([&grid, &reached, identifier](const PointType & point) -> ModelIdentifier {
      const auto                        g = grid.PhysicalToGrid(point);
      typename ModelType::GridIndexType index{};
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        index[axis] = static_cast<std::int64_t>(std::llround(g[axis]));
      }
      return grid.IsInside(index) && reached[grid.VertexKeyOf(index)] ? identifier : ModelIdentifier{ 0 };
    });
  }

private:
  using Predicates = SimplicialGridPredicates<VDimension - 1>;
  using GridType = typename ModelType::GridType;
  using GridPoint = typename ModelType::GridPointType;
  using GridIndex = typename ModelType::GridIndexType;
  /** A mesh cell's corners in grid coordinates (2D: a segment; 3D: a triangle). */
  using Corners = std::array<GridPoint, VDimension>;

  static std::vector<Corners>
  CellsInGridSpace(const GridType & grid, const MeshType * mesh)
  {
    std::vector<GridPoint> points(mesh->GetNumberOfPoints());
    for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
    {
      if (it.Index() >= points.size())
      {
        itkGenericExceptionMacro("TSurfaceModelSeeding: the mesh's point identifiers must run from 0 to its size - 1");
      }
      points[it.Index()] = grid.PhysicalToGrid(it.Value());
    }
    std::vector<Corners> cells;
    for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
    {
      const auto * cell = it.Value();
      if (cell == nullptr || cell->GetNumberOfPoints() != VDimension)
      {
        itkGenericExceptionMacro("TSurfaceModelSeeding: seed mesh cells must have " << VDimension << " points");
      }
      Corners corners{};
      for (unsigned int k = 0; k < VDimension; ++k)
      {
        const auto id = static_cast<std::size_t>(cell->GetPointIds()[k]);
        if (id >= points.size())
        {
          itkGenericExceptionMacro("TSurfaceModelSeeding: a cell names point " << id << ", beyond the mesh's points");
        }
        corners[k] = points[id];
      }
      cells.push_back(corners);
    }
    return cells;
  }

  /** The keys of the grid edges that a mesh cell meets (touching counts: a node on a grid edge blocks it). */
  static std::unordered_set<std::uint64_t>
  BlockedEdges(const GridType & grid, const std::vector<Corners> & cells)
  {
    std::unordered_set<std::uint64_t> blocked;
    const auto &                      counts = grid.GetNumberOfVertices();
    for (const Corners & corners : cells)
    {
      GridIndex lower{}, upper{};
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        double smallest = corners[0][axis], largest = corners[0][axis];
        for (unsigned int k = 1; k < VDimension; ++k)
        {
          smallest = std::min(smallest, corners[k][axis]);
          largest = std::max(largest, corners[k][axis]);
        }
        // An edge from v reaches v + 1 along each axis: start one vertex below the box.
        lower[axis] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(smallest)) - 1);
        upper[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(counts[axis]) - 1,
                                             static_cast<std::int64_t>(std::ceil(largest)));
      }
      ForEachVertexInBox(lower, upper, [&](const GridIndex & vertex) {
        for (unsigned int mask = 1; mask <= GridType::EdgeDirectionsPerVertex; ++mask)
        {
          const GridIndex offset = GridType::EdgeOffset(mask);
          GridIndex       other{};
          GridPoint       from{}, to{};
          for (unsigned int axis = 0; axis < VDimension; ++axis)
          {
            other[axis] = vertex[axis] + offset[axis];
            from[axis] = static_cast<double>(vertex[axis]);
            to[axis] = static_cast<double>(other[axis]);
          }
          if (grid.IsInside(other) && SegmentMeetsCell(from, to, corners))
          {
            blocked.insert(grid.EdgeKeyOf(vertex, other));
          }
        }
      });
    }
    return blocked;
  }

  template <typename TVisit>
  static void
  ForEachVertexInBox(const GridIndex & lower, const GridIndex & upper, TVisit && visit)
  {
    GridIndex vertex = lower;
    while (true)
    {
      visit(vertex);
      unsigned int axis = 0;
      for (; axis < VDimension; ++axis)
      {
        if (++vertex[axis] <= upper[axis])
        {
          break;
        }
        vertex[axis] = lower[axis];
      }
      if (axis == VDimension)
      {
        return;
      }
    }
  }

  /** Twice the signed area of (a, b, c) in the plane. */
  static double
  Orientation2(const GridPoint & a, const GridPoint & b, const GridPoint & c)
  {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  }

  /** Six times the signed volume of (a, b, c, d). */
  static double
  Orientation3(const GridPoint & a, const GridPoint & b, const GridPoint & c, const GridPoint & d)
  {
    const double u0 = b[0] - a[0], u1 = b[1] - a[1], u2 = b[2] - a[2];
    const double v0 = c[0] - a[0], v1 = c[1] - a[1], v2 = c[2] - a[2];
    const double w0 = d[0] - a[0], w1 = d[1] - a[1], w2 = d[2] - a[2];
    return u0 * (v1 * w2 - v2 * w1) - u1 * (v0 * w2 - v2 * w0) + u2 * (v0 * w1 - v1 * w0);
  }

  /** Whether the closed segment [p, q] meets the closed cell (2D: segment; 3D: triangle). Floating point: a cell
   * that only grazes an edge within rounding may count either way, and a 3D cell in the edge's plane counts as
   * meeting it (such an edge is never needed to reach the inside). */
  static bool
  SegmentMeetsCell(const GridPoint & p, const GridPoint & q, const Corners & cell)
  {
    if constexpr (VDimension == 2)
    {
      const double pa = Orientation2(p, q, cell[0]), pb = Orientation2(p, q, cell[1]);
      const double ap = Orientation2(cell[0], cell[1], p), aq = Orientation2(cell[0], cell[1], q);
      if (pa == 0.0 && pb == 0.0)
      {
        // Collinear: they meet when their extents overlap along both axes.
        for (unsigned int axis = 0; axis < 2; ++axis)
        {
          if (std::max(p[axis], q[axis]) < std::min(cell[0][axis], cell[1][axis]) ||
              std::max(cell[0][axis], cell[1][axis]) < std::min(p[axis], q[axis]))
          {
            return false;
          }
        }
        return true;
      }
      return pa * pb <= 0.0 && ap * aq <= 0.0;
    }
    else
    {
      const double sp = Orientation3(cell[0], cell[1], cell[2], p), sq = Orientation3(cell[0], cell[1], cell[2], q);
      if (sp * sq > 0.0)
      {
        return false;
      }
      if (sp == 0.0 && sq == 0.0)
      {
        return true;
      }
      const double e0 = Orientation3(p, q, cell[0], cell[1]), e1 = Orientation3(p, q, cell[1], cell[2]),
                   e2 = Orientation3(p, q, cell[2], cell[0]);
      return (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) || (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0);
    }
  }

  /** A corner of the grid cube holding `point` that the point sees without crossing the mesh. */
  static GridIndex
  StartVertex(const GridType & grid, const std::vector<Corners> & cells, const PointType & point)
  {
    const GridPoint g = grid.PhysicalToGrid(point);
    GridIndex       base{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      if (!(g[axis] >= 0.0 && g[axis] <= static_cast<double>(grid.GetNumberOfVertices()[axis] - 1)))
      {
        itkGenericExceptionMacro("TSurfaceModelSeeding: the inside point " << point << " lies outside the grid");
      }
      base[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(std::floor(g[axis])),
                                          static_cast<std::int64_t>(grid.GetNumberOfVertices()[axis]) - 2);
    }
    for (unsigned int corner = 0; corner < (1u << VDimension); ++corner)
    {
      GridIndex vertex{};
      GridPoint at{};
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        vertex[axis] = base[axis] + ((corner >> axis) & 1u);
        at[axis] = static_cast<double>(vertex[axis]);
      }
      const bool seen =
        std::none_of(cells.begin(), cells.end(), [&](const Corners & cell) { return SegmentMeetsCell(g, at, cell); });
      if (seen)
      {
        return vertex;
      }
    }
    itkGenericExceptionMacro("TSurfaceModelSeeding: the inside point " << point
                                                                       << " is too close to the mesh for the grid: "
                                                                          "move it inwards or use a finer grid");
  }

  /** Marks the vertices reachable from `start` along unblocked grid edges; throws at the grid's border. */
  static void
  Fill(const GridType &                          grid,
       const std::unordered_set<std::uint64_t> & blocked,
       const GridIndex &                         start,
       std::vector<std::uint8_t> &               reached)
  {
    std::deque<GridIndex> queue;
    auto                  visit = [&](const GridIndex & vertex) {
      auto & mark = reached[grid.VertexKeyOf(vertex)];
      if (mark == 0)
      {
        if (grid.IsOnBorder(vertex))
        {
          itkGenericExceptionMacro("TSurfaceModelSeeding: from an inside point the grid's border is reached without "
                                                    "crossing the mesh: the point is outside the mesh, or the mesh is not closed");
        }
        mark = 1;
        queue.push_back(vertex);
      }
    };
    visit(start);
    const auto offsets = GridType::NeighbourOffsets();
    while (!queue.empty())
    {
      const GridIndex vertex = queue.front();
      queue.pop_front();
      for (const auto & offset : offsets)
      {
        GridIndex neighbour{};
        for (unsigned int axis = 0; axis < VDimension; ++axis)
        {
          neighbour[axis] = vertex[axis] + offset[axis];
        }
        if (grid.IsInside(neighbour) && blocked.count(grid.EdgeKeyOf(vertex, neighbour)) == 0)
        {
          visit(neighbour);
        }
      }
    }
  }

  /** Adds where the row lines (integer coordinates on axes 1..D-1) pass through the cell projected along
   * axis 0; ties are broken by symbolic perturbation so that shared edges count once. */
  static void
  AddRowCrossings(const std::array<typename ModelType::GridPointType, VDimension> & corners,
                  const std::array<std::uint64_t, VDimension> &                     counts,
                  std::vector<std::vector<double>> &                                crossings)
  {
    std::array<std::int64_t, VDimension> lower{}, upper{};
    for (unsigned int axis = 1; axis < VDimension; ++axis)
    {
      double smallest = corners[0][axis], largest = corners[0][axis];
      for (unsigned int k = 1; k < VDimension; ++k)
      {
        smallest = std::min(smallest, corners[k][axis]);
        largest = std::max(largest, corners[k][axis]);
      }
      lower[axis] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(smallest)) - 1);
      upper[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(counts[axis]) - 1,
                                           static_cast<std::int64_t>(std::floor(largest)) + 1);
    }
    if constexpr (VDimension == 2)
    {
      const std::array<double, 1> a{ corners[0][1] }, b{ corners[1][1] };
      const auto                  fa = Predicates::Snap(a), fb = Predicates::Snap(b);
      for (std::int64_t j = lower[1]; j <= upper[1]; ++j)
      {
        // Perturbed row: y = j + e, so a vertex on the row counts on its upper side.
        const std::array<std::int64_t, 1> row{ j * static_cast<std::int64_t>(Predicates::Resolution) };
        if ((fa[0] >= row[0]) == (fb[0] >= row[0]))
        {
          continue;
        }
        const double t = (static_cast<double>(j) - a[0]) / (b[0] - a[0]);
        crossings[static_cast<std::size_t>(j)].push_back(corners[0][0] + t * (corners[1][0] - corners[0][0]));
      }
    }
    else
    {
      std::array<typename Predicates::FixedPointType, 3> projected{};
      for (unsigned int k = 0; k < 3; ++k)
      {
        projected[k] = Predicates::Snap(std::array<double, 2>{ corners[k][1], corners[k][2] });
      }
      const int orientation = Predicates::Orientation(projected[0], projected[1], projected[2]);
      if (orientation == 0)
      {
        return; // seen edge-on: the neighbouring cells carry the crossing
      }
      for (std::int64_t k = lower[2]; k <= upper[2]; ++k)
      {
        for (std::int64_t j = lower[1]; j <= upper[1]; ++j)
        {
          const std::array<std::int64_t, 2> row{ j * static_cast<std::int64_t>(Predicates::Resolution),
                                                 k * static_cast<std::int64_t>(Predicates::Resolution) };
          if (Predicates::PerturbedOrientation(projected[0], projected[1], row) != orientation ||
              Predicates::PerturbedOrientation(projected[1], projected[2], row) != orientation ||
              Predicates::PerturbedOrientation(projected[2], projected[0], row) != orientation)
          {
            continue;
          }
          // The plane through the triangle, solved for axis 0 on the row.
          const auto & p = corners[0];
          const double u1 = corners[1][1] - p[1], u2 = corners[1][2] - p[2], u0 = corners[1][0] - p[0];
          const double w1 = corners[2][1] - p[1], w2 = corners[2][2] - p[2], w0 = corners[2][0] - p[0];
          const double n0 = u1 * w2 - u2 * w1, n1 = u2 * w0 - u0 * w2, n2 = u0 * w1 - u1 * w0;
          const double x = p[0] - (n1 * (j - p[1]) + n2 * (k - p[2])) / n0;
          crossings[static_cast<std::size_t>(j + k * static_cast<std::int64_t>(counts[1]))].push_back(x);
        }
      }
    }
  }
};

} // end namespace itk

#endif
