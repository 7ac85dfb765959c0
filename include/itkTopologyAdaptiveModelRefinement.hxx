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
#ifndef itkTopologyAdaptiveModelRefinement_hxx
#define itkTopologyAdaptiveModelRefinement_hxx

#include "itkSimplicialGridEdgeCrossing.h"
#include "itkTopologyAdaptiveModelSimplePoints.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace itk
{

namespace TopologyAdaptiveModelDetail
{
/** The lines u + t r and p + s q (coplanar in 3D) meet at this t; NaN when they are parallel. */
template <unsigned int VDimension>
double
LineMeetingParameter(const std::array<double, VDimension> & u,
                     const std::array<double, VDimension> & r,
                     const std::array<double, VDimension> & p,
                     const std::array<double, VDimension> & q)
{
  const auto toP = SimplicialGridDetail::Difference<VDimension>(p, u);
  if constexpr (VDimension == 2)
  {
    const double denominator = r[0] * q[1] - r[1] * q[0];
    return denominator != 0.0 ? (toP[0] * q[1] - toP[1] * q[0]) / denominator
                              : std::numeric_limits<double>::quiet_NaN();
  }
  else
  {
    const auto   rq = SimplicialGridDetail::Cross(r, q);
    const double denominator = SimplicialGridDetail::Dot<3>(rq, rq);
    return denominator > 0.0 ? SimplicialGridDetail::Dot<3>(SimplicialGridDetail::Cross(toP, q), rq) / denominator
                             : std::numeric_limits<double>::quiet_NaN();
  }
}

/** For each simplex (permutation) of a cube, the 2^D simplices of the once-refined grid that fill it, as
 * (corner offset of the fine cube in fine cells, fine permutation). Freudenthal's subdivision: found once by
 * locating each fine simplex's centroid. */
template <unsigned int VDimension>
const std::vector<std::vector<std::pair<std::array<std::int64_t, VDimension>, unsigned int>>> &
FineSimplicesOfCoarseSimplex()
{
  using GridType = SimplicialGrid<VDimension>;
  static const auto table = [] {
    std::vector<std::vector<std::pair<typename GridType::GridIndexType, unsigned int>>> children(
      GridType::SimplicesPerCube);
    typename GridType::DirectionType identity;
    identity.SetIdentity();
    typename GridType::VectorType unit;
    unit.Fill(1.0);
    std::array<std::uint64_t, VDimension> fineCount{}, coarseCount{};
    fineCount.fill(5); // grids need three vertices per axis; only the first cube is used
    coarseCount.fill(3);
    GridType fine, coarse;
    fine.SetGeometry(typename GridType::PointType(0.0), identity, unit, fineCount);
    coarse.SetGeometry(typename GridType::PointType(0.0), identity, unit, coarseCount);
    for (unsigned int cube = 0; cube < (1u << VDimension); ++cube)
    {
      typename GridType::GridIndexType offset{};
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        offset[axis] = (cube >> axis) & 1u;
      }
      for (unsigned int permutation = 0; permutation < GridType::SimplicesPerCube; ++permutation)
      {
        typename GridType::GridPointType centroid{};
        for (const auto & vertex : fine.SimplexVerticesOf(fine.SimplexKeyOf(offset, permutation)))
        {
          for (unsigned int axis = 0; axis < VDimension; ++axis)
          {
            centroid[axis] += static_cast<double>(vertex[axis]) / (2.0 * (VDimension + 1));
          }
        }
        typename GridType::SimplexKey    key = 0;
        typename GridType::GridIndexType corner{};
        unsigned int                     coarsePermutation = 0;
        coarse.LocateSimplex(centroid, key);
        coarse.DecodeSimplex(key, corner, coarsePermutation);
        children[coarsePermutation].emplace_back(offset, permutation);
      }
    }
    return children;
  }();
  return table;
}
} // namespace TopologyAdaptiveModelDetail

template <unsigned int VDimension>
bool
TopologyAdaptiveModelRefinement<VDimension>::RefinesGridOf(const GridType & fine, const GridType & coarse)
{
  const double tolerance = 1e-9 * fine.GetCellSize().GetNorm();
  if (fine.GetOrigin().EuclideanDistanceTo(coarse.GetOrigin()) > tolerance)
  {
    return false;
  }
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    if (std::abs(coarse.GetCellSize()[row] - 2.0 * fine.GetCellSize()[row]) > tolerance ||
        fine.GetNumberOfVertices()[row] < 2 * coarse.GetNumberOfVertices()[row] - 1)
    {
      return false;
    }
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      if (std::abs(coarse.GetDirection()[row][column] - fine.GetDirection()[row][column]) > 1e-9)
      {
        return false;
      }
    }
  }
  return true;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelRefinement<VDimension>::Run()
{
  // While the workers label the vertices, this thread makes room for the build and sorts the coarse simplices
  // (in key order, this model's nodes, elements and records then lie in memory roughly as they lie in space).
  std::vector<SimplexKey> coarseSimplices;
  LabelVertices([this, &coarseSimplices] {
    m_Fine.ReserveForRefinementOf(m_Coarse);
    coarseSimplices = m_Coarse.GetSortedBoundarySimplices();
  });
  if (m_KeepCoarseTopology)
  {
    AddSimpleMidpoints();
  }
  std::vector<NodeIdentifier> newNodes;
  BuildFineSimplices(coarseSimplices, newNodes);
  PlaceNodes(newNodes);
}

template <unsigned int VDimension>
template <typename TAlongside>
void
TopologyAdaptiveModelRefinement<VDimension>::LabelVertices(TAlongside && alongside)
{
  const auto &               size = m_Fine.GetGrid().GetNumberOfVertices();
  const std::size_t          rows = m_Fine.GetGrid().GetTotalNumberOfVertices() / size[0];
  std::vector<std::uint32_t> burnedInRow(rows, 0);
  m_CoarseBurnedBox = CoarseBurnedBox();
  if (m_KeepCoarseTopology)
  {
    m_MidpointsOfRow.assign(rows, {});
  }
  TSurfacesDetail::ForEachIndex(
    rows,
    rows >= TSurfacesDetail::MinimumItemsForThreads,
    [this, &burnedInRow](std::size_t row) { burnedInRow[row] = LabelRow(row); },
    std::forward<TAlongside>(alongside));
  m_Fine.SetNumberOfBurnedVertices(std::accumulate(burnedInRow.begin(), burnedInRow.end(), std::size_t{ 0 }));
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelRefinement<VDimension>::CoarseBurnedBox() const -> std::pair<GridIndexType, GridIndexType>
{
  const auto &  coarseSize = m_Coarse.GetGrid().GetNumberOfVertices();
  GridIndexType lowest{}, highest{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    highest[axis] = static_cast<std::int64_t>(coarseSize[axis]) - 1;
  }
  if (m_Fine.GetPropagationMode() != BoundaryType::PropagationMode::Expand)
  {
    return { lowest, highest };
  }
  GridIndexType least, most;
  least.fill(std::numeric_limits<std::int64_t>::max());
  most.fill(std::numeric_limits<std::int64_t>::min());
  for (const auto & node : m_Coarse.GetNodes())
  {
    if (!node.alive)
    {
      continue;
    }
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      least[axis] = std::min(least[axis], static_cast<std::int64_t>(std::floor(node.position[axis])) - 1);
      most[axis] = std::max(most[axis], static_cast<std::int64_t>(std::ceil(node.position[axis])) + 1);
    }
  }
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    lowest[axis] = std::max(lowest[axis], least[axis]);
    highest[axis] = std::min(highest[axis], most[axis]);
  }
  return { lowest, highest };
}

template <unsigned int VDimension>
std::uint32_t
TopologyAdaptiveModelRefinement<VDimension>::LabelRow(std::size_t row)
{
  // Along a row the two ends of a vertex's coarse edge step by whole coarse vertices; where both carry one label
  // (everywhere but next to the coarse model) it is copied.
  const bool            expanding = m_Fine.GetPropagationMode() == BoundaryType::PropagationMode::Expand;
  const ModelIdentifier outsideLabel = expanding ? 0 : 1; // on the border and beyond the coarse grid's reach
  const auto &          size = m_Fine.GetGrid().GetNumberOfVertices();
  const auto &          coarseSize = m_Coarse.GetGrid().GetNumberOfVertices();
  const auto            rowLength = static_cast<std::int64_t>(size[0]);
  GridIndexType         vertex{}, lower{}, upper{};
  bool                  outside = false;
  const auto            start = TSurfacesDetail::LineStart<VDimension>(row, size);
  for (unsigned int axis = 1; axis < VDimension; ++axis)
  {
    vertex[axis] = static_cast<std::int64_t>(start[axis]);
    lower[axis] = vertex[axis] / 2;
    upper[axis] = lower[axis] + vertex[axis] % 2;
    outside = outside || vertex[axis] == 0 || vertex[axis] + 1 == static_cast<std::int64_t>(size[axis]) ||
              upper[axis] >= static_cast<std::int64_t>(coarseSize[axis]);
    // Both coarse rows lie beyond every burned coarse vertex: the row copies zeros, which it already holds.
    if (expanding && (upper[axis] < m_CoarseBurnedBox.first[axis] || lower[axis] > m_CoarseBurnedBox.second[axis]))
    {
      return 0;
    }
  }
  const auto        first = m_Fine.GetGrid().VertexKeyOf(vertex);
  ModelIdentifier * labels = m_Fine.GetVertexLabels().data() + first;
  // The fine model is new, its labels zeros: a row that stays unburned is not written, so its memory is never
  // touched (the virtual grid, thesis 1.3.4).
  if (outside)
  {
    if (outsideLabel != 0)
    {
      std::fill(labels, labels + rowLength, outsideLabel);
    }
    return outsideLabel != 0 ? static_cast<std::uint32_t>(rowLength) : 0;
  }
  const auto &            coarseLabels = m_Coarse.GetVertexLabels();
  const ModelIdentifier * lowerLabels = coarseLabels.data() + m_Coarse.GetGrid().VertexKeyOf(lower);
  const ModelIdentifier * upperLabels = coarseLabels.data() + m_Coarse.GetGrid().VertexKeyOf(upper);
  const auto              coarseRowLength = static_cast<std::int64_t>(coarseSize[0]);
  const auto              unburned = [coarseRowLength](const ModelIdentifier * coarseRow) {
    return std::all_of(coarseRow, coarseRow + coarseRowLength, [](ModelIdentifier label) { return label == 0; });
  };
  if (expanding && unburned(lowerLabels) && unburned(upperLabels))
  {
    return 0; // every vertex of the row copies 0, or a frozen vertex's 0
  }
  std::uint32_t burned = 0;
  for (std::int64_t x = 0; x < rowLength; ++x)
  {
    ModelIdentifier label = outsideLabel;
    if (x > 0 && x + 1 < rowLength && (x + 1) / 2 < coarseRowLength)
    {
      const ModelIdentifier lowerLabel = lowerLabels[x / 2], upperLabel = upperLabels[x / 2 + x % 2];
      if (lowerLabel == upperLabel)
      {
        label = lowerLabel;
      }
      else if (m_KeepCoarseTopology)
      {
        // Freudenthal's subdivision: the fine simplices whose vertices are coarse burned vertices or midpoints
        // of coarse edges with both ends burned fill exactly the coarse simplices whose vertices are all
        // burned, so the two burned sets (and their complements) have the same topology. The midpoint goes to
        // the side the front moves into, and AddSimpleMidpoints() decides the exact copy's label.
        label = expanding ? ModelIdentifier{ 0 } : std::max(lowerLabel, upperLabel);
        vertex[0] = x;
        const ModelIdentifier exact = m_CoarseQueries.HalfLatticeLabel(vertex);
        if (exact != label && !(expanding && m_Fine.IsVertexFrozen(first + static_cast<std::uint64_t>(x))))
        {
          m_MidpointsOfRow[row].emplace_back(first + static_cast<std::uint64_t>(x), exact);
        }
      }
      else
      {
        vertex[0] = x; // within the coarse grid's reach: a coarse edge's midpoint
        label = m_CoarseQueries.HalfLatticeLabel(vertex);
      }
      if (expanding && m_Fine.IsVertexFrozen(first + static_cast<std::uint64_t>(x)))
      {
        label = 0;
      }
    }
    labels[x] = label;
    burned += label != 0 ? 1 : 0;
  }
  return burned;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelRefinement<VDimension>::AddSimpleMidpoints()
{
  // Each burn of a simple point keeps every model's topology, so the copy keeps the coarse topology however
  // many are taken (in Shrink mode the burn that takes a vertex out of the model is a simple point of the
  // outside, label 0).
  std::vector<Burning> midpoints;
  for (auto & row : m_MidpointsOfRow)
  {
    midpoints.insert(midpoints.end(), row.begin(), row.end());
  }
  m_MidpointsOfRow.clear();
  const auto  kept = TopologyAdaptiveModelSimplePoints<VDimension>::KeepSimplePoints(m_Fine, midpoints);
  auto &      labels = m_Fine.GetVertexLabels();
  std::size_t burned = m_Fine.GetNumberOfBurnedVertices();
  for (const auto & [key, label] : kept)
  {
    // Every midpoint changes between 0 and the model's label (the model's in Expand mode, 0 in Shrink mode).
    burned = label != 0 ? burned + 1 : burned - 1;
    labels[key] = label;
  }
  m_Fine.SetNumberOfBurnedVertices(burned);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelRefinement<VDimension>::BuildFineSimplices(const std::vector<SimplexKey> & coarseSimplices,
                                                                std::vector<NodeIdentifier> &   newNodes)
{
  // Boundary simplices of the fine grid lie in coarse boundary simplices; build those only. Contiguous runs of
  // the sorted coarse simplices are planned on the threads, and the plans built in order: the model is the one a
  // build simplex by simplex would make, whatever the number of threads.
  const bool onThreads = coarseSimplices.size() >= TSurfacesDetail::MinimumItemsForThreads;
  std::vector<typename BoundaryType::SimplexPlan> plans(
    TSurfacesDetail::NumberOfRanges(coarseSimplices.size(), onThreads));
  TSurfacesDetail::ForEachRange(
    coarseSimplices.size(),
    onThreads,
    [this, &coarseSimplices, &plans](std::size_t range, std::size_t first, std::size_t end) {
      PlanFineSimplices(coarseSimplices, first, end, plans[range]);
    });
  m_Fine.BuildPlannedSimplices(plans, newNodes);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelRefinement<VDimension>::PlanFineSimplices(const std::vector<SimplexKey> &      coarseSimplices,
                                                               std::size_t                          first,
                                                               std::size_t                          end,
                                                               typename BoundaryType::SimplexPlan & plan) const
{
  const auto & children = TopologyAdaptiveModelDetail::FineSimplicesOfCoarseSimplex<VDimension>();
  for (std::size_t i = first; i < end; ++i)
  {
    GridIndexType corner{};
    unsigned int  permutation = 0;
    m_Coarse.GetGrid().DecodeSimplex(coarseSimplices[i], corner, permutation);
    for (const auto & child : children[permutation])
    {
      GridIndexType fineCorner{};
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        fineCorner[axis] = 2 * corner[axis] + child.first[axis];
      }
      m_Fine.PlanNewSimplex(fineCorner, child.second, plan);
    }
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelRefinement<VDimension>::PlaceNodes(const std::vector<NodeIdentifier> & newNodes)
{
  auto & nodes = m_Fine.GetNodes();
  TSurfacesDetail::ForEachIndex(newNodes.size(),
                                newNodes.size() >= TSurfacesDetail::MinimumItemsForThreads,
                                [this, &nodes, &newNodes](std::size_t i) {
                                  Node & node = nodes[newNodes[i]];
                                  m_Fine.PlaceNodeOnEdge(node, ParameterFromCoarseModel(node));
                                });
}

template <unsigned int VDimension>
double
TopologyAdaptiveModelRefinement<VDimension>::ParameterFromCoarseModel(const Node & node) const
{
  const auto ends = m_Fine.GetGrid().EdgeVertices(node.edge);
  FineEdge   edge;
  edge.insideVertex = node.insideEndIsLower ? ends.first : ends.second;
  edge.outsideVertex = node.insideEndIsLower ? ends.second : ends.first;
  edge.inside = GridType::ToGridPoint(edge.insideVertex);
  edge.along = SimplicialGridDetail::Difference<VDimension>(GridType::ToGridPoint(edge.outsideVertex), edge.inside);
  const SpannedCoarseVertices spanned = SpannedBy(edge);
  const ModelIdentifier       insideLabel = m_Fine.GetVertexLabel(m_Fine.GetGrid().VertexKeyOf(edge.insideVertex));
  double                      t = std::numeric_limits<double>::quiet_NaN();
  if (spanned.count == 2)
  {
    t = ParameterOnCoarseEdge(edge, spanned, insideLabel);
  }
  else if (spanned.count == 3)
  {
    t = ParameterOnCoarseFace(edge, spanned, insideLabel);
  }
  else if constexpr (VDimension == 3)
  {
    t = ParameterInCoarseTetrahedron(edge, node.model);
  }
  return std::isfinite(t) ? t : ParameterByBisection(edge, node.model);
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelRefinement<VDimension>::SpannedBy(const FineEdge & edge) const -> SpannedCoarseVertices
{
  // Compared coordinate by coordinate, and each coarse label read once: this runs for every node of the copy.
  SpannedCoarseVertices spanned;
  auto                  isSpanned = [&spanned](const GridIndexType & vertex) {
    for (std::size_t k = 0; k < spanned.count; ++k)
    {
      bool same = true;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        same = same && spanned.vertices[k][axis] == vertex[axis];
      }
      if (same)
      {
        return true;
      }
    }
    return false;
  };
  const GridType & coarseGrid = m_Coarse.GetGrid();
  for (const GridIndexType & end : { edge.insideVertex, edge.outsideVertex })
  {
    const auto [lower, upper] = QueriesType::CoarseEdgeOf(end);
    for (const GridIndexType & vertex : { lower, upper })
    {
      if (!isSpanned(vertex))
      {
        spanned.labels[spanned.count] =
          coarseGrid.IsInside(vertex) ? m_Coarse.GetVertexLabel(coarseGrid.VertexKeyOf(vertex)) : ModelIdentifier{ 0 };
        spanned.vertices[spanned.count++] = vertex;
      }
    }
  }
  return spanned;
}

template <unsigned int VDimension>
bool
TopologyAdaptiveModelRefinement<VDimension>::CoarseNodeAt(const GridIndexType & from,
                                                          const GridIndexType & to,
                                                          GridPointType &       position) const
{
  const auto * found = m_Coarse.FindNode(m_Coarse.GetGrid().EdgeKeyOf(from, to), GridType::IsLowerEnd(from, to));
  if (found == nullptr)
  {
    return false;
  }
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    position[axis] = 2.0 * m_Coarse.GetNodes()[*found].position[axis];
  }
  return true;
}

template <unsigned int VDimension>
double
TopologyAdaptiveModelRefinement<VDimension>::ProjectOntoEdge(const FineEdge & edge, const GridPointType & point)
{
  return SimplicialGridDetail::Dot<VDimension>(SimplicialGridDetail::Difference<VDimension>(point, edge.inside),
                                               edge.along) /
         SimplicialGridDetail::Dot<VDimension>(edge.along, edge.along);
}

template <unsigned int VDimension>
double
TopologyAdaptiveModelRefinement<VDimension>::ParameterOnCoarseEdge(const FineEdge &              edge,
                                                                   const SpannedCoarseVertices & spanned,
                                                                   ModelIdentifier               model) const
{
  const bool    insideFirst = spanned.labels[0] == model;
  GridPointType position{};
  if (CoarseNodeAt(insideFirst ? spanned.vertices[0] : spanned.vertices[1],
                   insideFirst ? spanned.vertices[1] : spanned.vertices[0],
                   position))
  {
    return ProjectOntoEdge(edge, position);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

template <unsigned int VDimension>
double
TopologyAdaptiveModelRefinement<VDimension>::ParameterOnCoarseFace(const FineEdge &              edge,
                                                                   const SpannedCoarseVertices & spanned,
                                                                   ModelIdentifier               model) const
{
  // The model's trace in the triangle joins the nodes of its two crossing edges.
  std::array<GridPointType, 3> trace{};
  std::size_t                  traced = 0;
  GridPointType                position{};
  for (unsigned int a = 0; a < 3; ++a)
  {
    for (unsigned int b = 0; b < 3; ++b)
    {
      if (a != b && spanned.labels[a] == model && spanned.labels[b] != model &&
          CoarseNodeAt(spanned.vertices[a], spanned.vertices[b], position))
      {
        trace[std::min<std::size_t>(traced++, 2)] = position;
      }
    }
  }
  if (traced != 2)
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return TopologyAdaptiveModelDetail::LineMeetingParameter<VDimension>(
    edge.inside, edge.along, trace[0], SimplicialGridDetail::Difference<VDimension>(trace[1], trace[0]));
}

template <unsigned int VDimension>
double
TopologyAdaptiveModelRefinement<VDimension>::ParameterInCoarseTetrahedron(const FineEdge & edge,
                                                                          ModelIdentifier  model) const
{
  GridPointType middle{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    middle[axis] = 0.25 * (2.0 * edge.inside[axis] + edge.along[axis]);
  }
  SimplexKey   simplex = 0;
  const auto * found = m_Coarse.GetGrid().LocateSimplex(middle, simplex) ? m_Coarse.FindSimplex(simplex) : nullptr;
  double       best = -1.0;
  if (found != nullptr)
  {
    const auto & elements = m_Coarse.GetElements();
    const auto & nodes = m_Coarse.GetNodes();
    for (unsigned int e = 0; e < found->numberOfElements; ++e)
    {
      const auto & element = elements[found->elements[e]];
      if (element.model != model)
      {
        continue;
      }
      std::array<GridPointType, 3> corners{};
      for (unsigned int n = 0; n < 3; ++n)
      {
        for (unsigned int axis = 0; axis < 3; ++axis)
        {
          corners[n][axis] = 2.0 * nodes[element.nodes[n]].position[axis];
        }
      }
      best = std::max(best,
                      SimplicialGridDetail::TriangleCrossing(
                        corners[0], corners[1], corners[2], edge.inside, GridType::ToGridPoint(edge.outsideVertex)));
    }
  }
  return best >= 0.0 ? best : std::numeric_limits<double>::quiet_NaN();
}

template <unsigned int VDimension>
double
TopologyAdaptiveModelRefinement<VDimension>::ParameterByBisection(const FineEdge & edge, ModelIdentifier model) const
{
  const bool expanding = m_Fine.GetPropagationMode() == BoundaryType::PropagationMode::Expand;
  auto       burnedAt = [&](double t) {
    GridPointType point{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      point[axis] = edge.inside[axis] + t * edge.along[axis];
    }
    const ModelIdentifier owner = m_CoarseQueries.ModelAtPoint(m_Fine.GetGrid().GridToPhysical(point));
    return expanding ? owner == model : owner == 0;
  };
  double low = 0.0, high = 1.0;
  for (unsigned int iteration = 0; iteration < 30; ++iteration)
  {
    const double middle = 0.5 * (low + high);
    (burnedAt(middle) ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

} // end namespace itk

#endif
