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
#ifndef itkTopologyAdaptiveModel_hxx
#define itkTopologyAdaptiveModel_hxx

#include "itkTSurfacesWorkerTeam.h"
#include "itkSimplicialGridEdgeCrossing.h"
#include "itkSimplicialGridSweptRegion.h"
#include "itkSimplicialGridVertexLink.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <new>
#include <sstream>
#include <unistd.h>

namespace itk
{

namespace TopologyAdaptiveModelDetail
{
/** Bytes of physical memory, or 0 when the system does not say. */
inline double
PhysicalMemoryBytes()
{
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGE_SIZE);
  return (pages > 0 && pageSize > 0) ? static_cast<double>(pages) * static_cast<double>(pageSize) : 0.0;
}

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
TopologyAdaptiveModel<VDimension>::TopologyAdaptiveModel() = default;

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SetGrid(const GridType & grid)
{
  const double vertices = static_cast<double>(grid.GetTotalNumberOfVertices());
  const double bytesNeeded = 2.0 * vertices;
  const double physicalMemory = TopologyAdaptiveModelDetail::PhysicalMemoryBytes();
  if (physicalMemory > 0.0 && bytesNeeded > 0.5 * physicalMemory)
  {
    itkExceptionMacro("a grid of " << vertices << " vertices needs " << bytesNeeded / 1e9
                                   << " GB of per-vertex state, more than half of this machine's "
                                   << physicalMemory / 1e9 << " GB; use a larger cell size");
  }
  m_Grid = grid;
  try
  {
    m_VertexLabel.assign(grid.GetTotalNumberOfVertices(), 0);
    m_VertexFrozen.assign(grid.GetTotalNumberOfVertices(), 0);
  }
  catch (const std::bad_alloc &)
  {
    m_VertexLabel.clear();
    m_VertexFrozen.clear();
    itkExceptionMacro("cannot allocate the per-vertex state of a grid of " << vertices << " vertices");
  }
  m_NumberOfBurnedVertices = 0;
  m_Nodes.clear();
  m_FreeNodes.clear();
  m_NodeOfKey = TSurfacesKeyTable<NodeIdentifier>();
  m_Elements.clear();
  m_FreeElements.clear();
  m_Simplices = TSurfacesKeyTable<RecordIdentifier>();
  m_SimplexRecords.clear();
  m_FreeSimplexRecords.clear();
  m_ActiveSimplices.clear();
  m_DeformationStepsDone = 0;
  this->Modified();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SetPropagationMode(PropagationMode mode)
{
  if (m_NumberOfBurnedVertices != 0 && mode != m_PropagationMode)
  {
    itkExceptionMacro("the propagation mode must be chosen before seeding");
  }
  m_PropagationMode = mode;
  this->Modified();
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::GetVertexModel(const GridIndexType & vertex) const -> ModelIdentifier
{
  return ModelOfLabel(m_VertexLabel[m_Grid.VertexKeyOf(vertex)]);
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::ModelOfLabel(ModelIdentifier label) const -> ModelIdentifier
{
  // In Shrink mode the burned vertices are the outside.
  if (m_PropagationMode == PropagationMode::Expand)
  {
    return label;
  }
  return label == 0 ? 1 : 0;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::FreezeVertex(const GridIndexType & vertex)
{
  if (!m_Grid.IsInside(vertex))
  {
    itkExceptionMacro("cannot freeze a vertex outside the grid");
  }
  m_VertexFrozen[m_Grid.VertexKeyOf(vertex)] = 1;
}

template <unsigned int VDimension>
unsigned int
TopologyAdaptiveModel<VDimension>::GetElementAge(ElementIdentifier element) const
{
  const SimplexRecord * record = FindSimplex(m_Elements[element].simplex);
  return record == nullptr ? 0u : record->age;
}

template <unsigned int VDimension>
bool
TopologyAdaptiveModel<VDimension>::CanBurn(const GridIndexType & vertex, VertexKey key) const
{
  if (m_VertexLabel[key] != 0 || m_VertexFrozen[key] != 0)
  {
    return false;
  }
  // In Expand mode the border stays unburned so that models close inside the domain; in Shrink mode the
  // border is burned from the start.
  return !m_Grid.IsOnBorder(vertex);
}

// ---------------------------------------------------------------------------------------------------------
// Seeding

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedFromImplicitFunction(const ImplicitFunctionType & function,
                                                            ModelIdentifier              model)
{
  if (m_VertexLabel.empty())
  {
    itkExceptionMacro("SetGrid must be called before seeding");
  }
  if (model == 0 || model > MaximumModelIdentifier)
  {
    itkExceptionMacro("model identifiers run from 1 to " << int{ MaximumModelIdentifier } << ", got " << int{ model });
  }
  const bool shrinking = m_PropagationMode == PropagationMode::Shrink;
  if (shrinking && (model != 1 || m_NumberOfBurnedVertices != 0))
  {
    itkExceptionMacro("Shrink mode evolves a single model with identifier 1, seeded once");
  }
  // In Shrink mode the burned set is the outside of the model: f >= 0.
  const auto burnedSide = [shrinking](double value) { return shrinking ? value >= 0.0 : value < 0.0; };
  std::vector<std::pair<VertexKey, ModelIdentifier>> burns;
  std::size_t                                        insideVertices = 0;
  for (VertexKey key = 0; key < m_Grid.GetTotalNumberOfVertices(); ++key)
  {
    const GridIndexType vertex = m_Grid.VertexIndexOf(key);
    const double        value = function(m_Grid.GridToPhysical(GridType::ToGridPoint(vertex)));
    if (!std::isfinite(value))
    {
      itkExceptionMacro("the seed's implicit function is not finite at grid vertex " << key);
    }
    const bool onBorder = m_Grid.IsOnBorder(vertex);
    if (value < 0.0 && !onBorder && m_VertexFrozen[key] == 0)
    {
      ++insideVertices;
    }
    if (shrinking ? (burnedSide(value) || onBorder) : (burnedSide(value) && CanBurn(vertex, key)))
    {
      burns.emplace_back(key, model);
    }
  }
  if (insideVertices == 0)
  {
    itkExceptionMacro("the seed region contains no free grid vertex: make the seed larger than a cell or the "
                      "cell size smaller");
  }
  const std::vector<NodeIdentifier> newNodes = BurnAndRebuild(burns).first;
  // Place each new node at the zero crossing of f along its edge (bisection on the physical segment).
  for (const NodeIdentifier id : newNodes)
  {
    Node & node = m_Nodes[id];
    if (!node.alive)
    {
      continue;
    }
    const auto ends = InsideAndOutsideEnds(node);
    const auto inside = m_Grid.GridToPhysical(ends.first);
    const auto outside = m_Grid.GridToPhysical(ends.second);
    double     low = 0.0, high = 1.0;
    for (unsigned int iteration = 0; iteration < 48; ++iteration)
    {
      const double middle = 0.5 * (low + high);
      if (burnedSide(function(inside + (outside - inside) * middle)))
      {
        low = middle;
      }
      else
      {
        high = middle;
      }
    }
    PlaceNodeOnEdge(node, 0.5 * (low + high));
  }
  this->Modified();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedFromSpheres(const std::vector<PointType> & centres,
                                                   const std::vector<double> &    radii,
                                                   ModelIdentifier                model)
{
  if (centres.empty() || centres.size() != radii.size())
  {
    itkExceptionMacro("SeedFromSpheres needs one radius per centre and at least one centre");
  }
  for (std::size_t i = 0; i < centres.size(); ++i)
  {
    if (!(radii[i] > 0.0) || !std::isfinite(radii[i]))
    {
      itkExceptionMacro("seed radius " << radii[i] << " must be positive");
    }
    const GridPointType g = m_Grid.PhysicalToGrid(centres[i]);
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      if (!(g[axis] >= 0.0 && g[axis] <= static_cast<double>(m_Grid.GetNumberOfVertices()[axis] - 1)))
      {
        itkExceptionMacro("seed centre " << centres[i] << " lies outside the grid's domain");
      }
    }
  }
  SeedFromImplicitFunction(
    [&centres, &radii](const PointType & point) {
      double value = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < centres.size(); ++i)
      {
        value = std::min(value, point.EuclideanDistanceTo(centres[i]) - radii[i]);
      }
      return value;
    },
    model);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedEnclosingDomain()
{
  if (m_PropagationMode != PropagationMode::Shrink)
  {
    itkExceptionMacro("SeedEnclosingDomain starts a Shrink-mode model");
  }
  // Only the border is outside; nodes start half a cell in from it.
  SeedFromImplicitFunction([](const PointType &) { return -1.0; }, 1);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedFromVertexLabels(
  const std::function<ModelIdentifier(const PointType &)> & labelAtPoint)
{
  if (m_VertexLabel.empty())
  {
    itkExceptionMacro("SetGrid must be called before seeding");
  }
  if (BurnLabelledVertices(labelAtPoint) == 0)
  {
    itkExceptionMacro("the seed labels contain no free grid vertex");
  }
}

template <unsigned int VDimension>
std::size_t
TopologyAdaptiveModel<VDimension>::AddVertexLabels(
  const std::function<ModelIdentifier(const PointType &)> & labelAtPoint)
{
  if (m_PropagationMode != PropagationMode::Expand)
  {
    itkExceptionMacro("vertex labels are added to Expand-mode models only");
  }
  return BurnLabelledVertices(labelAtPoint);
}

template <unsigned int VDimension>
std::size_t
TopologyAdaptiveModel<VDimension>::BurnLabelledVertices(
  const std::function<ModelIdentifier(const PointType &)> & labelAtPoint)
{
  const bool                                         shrinking = m_PropagationMode == PropagationMode::Shrink;
  std::vector<std::pair<VertexKey, ModelIdentifier>> burns;
  for (VertexKey key = 0; key < m_Grid.GetTotalNumberOfVertices(); ++key)
  {
    const GridIndexType   vertex = m_Grid.VertexIndexOf(key);
    const ModelIdentifier label = labelAtPoint(m_Grid.GridToPhysical(GridType::ToGridPoint(vertex)));
    if (label > MaximumModelIdentifier)
    {
      itkExceptionMacro("label " << int{ label } << " exceeds the largest model identifier "
                                 << int{ MaximumModelIdentifier });
    }
    // In Shrink mode the burned set is the outside of the labels, and the border.
    if (shrinking ? (label == 0 || m_Grid.IsOnBorder(vertex)) : (label != 0 && CanBurn(vertex, key)))
    {
      burns.emplace_back(key, shrinking ? ModelIdentifier{ 1 } : label);
    }
  }
  for (const NodeIdentifier id : BurnAndRebuild(burns).first)
  {
    if (m_Nodes[id].alive)
    {
      PlaceNodeOnEdge(m_Nodes[id], 0.5);
    }
  }
  this->Modified();
  return burns.size();
}

template <unsigned int VDimension>
bool
TopologyAdaptiveModel<VDimension>::RefinesGridOf(const Self & coarse) const
{
  const GridType & coarseGrid = coarse.m_Grid;
  const double     tolerance = 1e-9 * m_Grid.GetCellSize().GetNorm();
  if (m_Grid.GetOrigin().EuclideanDistanceTo(coarseGrid.GetOrigin()) > tolerance)
  {
    return false;
  }
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    if (std::abs(coarseGrid.GetCellSize()[row] - 2.0 * m_Grid.GetCellSize()[row]) > tolerance ||
        m_Grid.GetNumberOfVertices()[row] < 2 * coarseGrid.GetNumberOfVertices()[row] - 1)
    {
      return false;
    }
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      if (std::abs(coarseGrid.GetDirection()[row][column] - m_Grid.GetDirection()[row][column]) > 1e-9)
      {
        return false;
      }
    }
  }
  return true;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::HalfLatticeLabel(const GridIndexType & halfIndex) const -> ModelIdentifier
{
  const auto [lower, upper] = CoarseEdgeOf(halfIndex);
  const ModelIdentifier lowerLabel = m_VertexLabel[m_Grid.VertexKeyOf(lower)];
  const ModelIdentifier upperLabel = m_VertexLabel[m_Grid.VertexKeyOf(upper)];
  if (lowerLabel == upperLabel)
  {
    return lowerLabel; // a vertex, or the midpoint of an edge the model does not cross
  }
  // The midpoint of a crossed edge is burned when the node of the edge's burned end lies beyond it.
  const EdgeKey edge = m_Grid.EdgeKeyOf(lower, upper);
  for (const bool fromLower : { true, false })
  {
    if ((fromLower ? lowerLabel : upperLabel) == 0)
    {
      continue;
    }
    const NodeIdentifier * found = m_NodeOfKey.Find(NodeKeyOf(edge, fromLower));
    if (found != nullptr && ParameterAlongEdge(m_Nodes[*found]) > 0.5)
    {
      return fromLower ? lowerLabel : upperLabel;
    }
  }
  return 0;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::GetHalfLatticeModel(const GridIndexType & halfIndex) const -> ModelIdentifier
{
  GridIndexType vertex{};
  bool          onVertex = true;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (halfIndex[axis] < 0 ||
        (halfIndex[axis] + 1) / 2 >= static_cast<std::int64_t>(m_Grid.GetNumberOfVertices()[axis]))
    {
      return 0;
    }
    vertex[axis] = halfIndex[axis] / 2;
    onVertex = onVertex && halfIndex[axis] % 2 == 0;
  }
  // A vertex is one label lookup; only an edge midpoint needs the edge's ends and node.
  return onVertex ? GetVertexModel(vertex) : ModelOfLabel(HalfLatticeLabel(halfIndex));
}

template <unsigned int VDimension>
template <typename TPixel>
void
TopologyAdaptiveModel<VDimension>::GetHalfLatticeModels(const GridIndexType & halfIndex,
                                                        const GridIndexType & halfStep,
                                                        std::size_t           count,
                                                        TPixel *              models) const
{
  if (count == 0)
  {
    return;
  }
  // The row runs along one axis in steps of whole vertices when exactly one step is nonzero and even; its two
  // ends, and so every point between, then lie in the grid when the ends do.
  unsigned int  alongAxes = 0, rowAxis = 0;
  GridIndexType last = halfIndex;
  bool          inside = true;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (halfStep[axis] != 0)
    {
      ++alongAxes;
      rowAxis = axis;
    }
    last[axis] += halfStep[axis] * static_cast<std::int64_t>(count - 1);
    const auto limit = static_cast<std::int64_t>(m_Grid.GetNumberOfVertices()[axis]);
    inside =
      inside && std::min(halfIndex[axis], last[axis]) >= 0 && (std::max(halfIndex[axis], last[axis]) + 1) / 2 < limit;
  }
  if (alongAxes != 1 || halfStep[rowAxis] % 2 != 0 || !inside)
  {
    GridIndexType point = halfIndex;
    for (std::size_t i = 0; i < count; ++i)
    {
      models[i] = static_cast<TPixel>(GetHalfLatticeModel(point));
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        point[axis] += halfStep[axis];
      }
    }
    return;
  }
  const auto [lower, upper] = CoarseEdgeOf(halfIndex);
  std::int64_t vertexStride = 1;
  for (unsigned int axis = 0; axis < rowAxis; ++axis)
  {
    vertexStride *= static_cast<std::int64_t>(m_Grid.GetNumberOfVertices()[axis]);
  }
  // Keys, not pointers, step along the row: a row may run backwards, and its last step leaves the grid.
  const std::int64_t keyStep = (halfStep[rowAxis] / 2) * vertexStride;
  auto               lowerKey = static_cast<std::int64_t>(m_Grid.VertexKeyOf(lower));
  auto               upperKey = static_cast<std::int64_t>(m_Grid.VertexKeyOf(upper));
  GridIndexType      point = halfIndex;
  for (std::size_t i = 0; i < count; ++i, lowerKey += keyStep, upperKey += keyStep)
  {
    // Equal labels at both ends: a vertex, or an edge the model does not cross.
    const ModelIdentifier lowerLabel = m_VertexLabel[static_cast<std::size_t>(lowerKey)];
    const ModelIdentifier upperLabel = m_VertexLabel[static_cast<std::size_t>(upperKey)];
    const ModelIdentifier label = lowerLabel == upperLabel ? lowerLabel : HalfLatticeLabel(point);
    models[i] = static_cast<TPixel>(ModelOfLabel(label));
    point[rowAxis] += halfStep[rowAxis];
  }
}

template <unsigned int VDimension>
template <typename TAlongside>
void
TopologyAdaptiveModel<VDimension>::LabelVerticesFromCoarserModel(const Self & coarse, TAlongside && alongside)
{
  // Row by row along axis 0, on the threads. Along a row the two ends of a vertex's coarse edge step by
  // whole coarse vertices; where both carry one label (everywhere but next to the coarse model) it is copied.
  const bool                 expanding = m_PropagationMode == PropagationMode::Expand;
  const ModelIdentifier      outsideLabel = expanding ? 0 : 1; // on the border and beyond the coarse grid's reach
  const auto &               size = m_Grid.GetNumberOfVertices();
  const auto &               coarseSize = coarse.m_Grid.GetNumberOfVertices();
  const auto                 rowLength = static_cast<std::int64_t>(size[0]);
  const std::size_t          rows = m_Grid.GetTotalNumberOfVertices() / size[0];
  std::vector<std::uint32_t> burnedInRow(rows, 0);
  auto                       labelRow = [&](std::size_t row) {
    GridIndexType vertex{}, lower{}, upper{};
    bool          outside = false;
    const auto    start = TSurfacesDetail::LineStart<VDimension>(row, size);
    for (unsigned int axis = 1; axis < VDimension; ++axis)
    {
      vertex[axis] = static_cast<std::int64_t>(start[axis]);
      lower[axis] = vertex[axis] / 2;
      upper[axis] = lower[axis] + vertex[axis] % 2;
      outside = outside || vertex[axis] == 0 || vertex[axis] + 1 == static_cast<std::int64_t>(size[axis]) ||
                upper[axis] >= static_cast<std::int64_t>(coarseSize[axis]);
    }
    const VertexKey   first = m_Grid.VertexKeyOf(vertex);
    ModelIdentifier * labels = m_VertexLabel.data() + first;
    if (outside)
    {
      std::fill(labels, labels + rowLength, outsideLabel);
      burnedInRow[row] = outsideLabel != 0 ? static_cast<std::uint32_t>(rowLength) : 0;
      return;
    }
    const ModelIdentifier * lowerLabels = coarse.m_VertexLabel.data() + coarse.m_Grid.VertexKeyOf(lower);
    const ModelIdentifier * upperLabels = coarse.m_VertexLabel.data() + coarse.m_Grid.VertexKeyOf(upper);
    const auto              coarseRowLength = static_cast<std::int64_t>(coarseSize[0]);
    std::uint32_t           burned = 0;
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
        else
        {
          vertex[0] = x; // within the coarse grid's reach: a coarse edge's midpoint
          label = coarse.HalfLatticeLabel(vertex);
        }
        if (expanding && m_VertexFrozen[first + static_cast<VertexKey>(x)] != 0)
        {
          label = 0;
        }
      }
      labels[x] = label;
      burned += label != 0 ? 1 : 0;
    }
    burnedInRow[row] = burned;
  };
  TSurfacesDetail::ForEachIndex(rows, rows >= MinimumItemsForThreads, labelRow, std::forward<TAlongside>(alongside));
  m_NumberOfBurnedVertices = std::accumulate(burnedInRow.begin(), burnedInRow.end(), std::size_t{ 0 });
}

template <unsigned int VDimension>
double
TopologyAdaptiveModel<VDimension>::ParameterFromCoarserModel(const Self & coarse, const Node & node) const
{
  const auto ends = m_Grid.EdgeVertices(node.edge);
  const auto inside = node.insideEndIsLower ? ends.first : ends.second;
  const auto outside = node.insideEndIsLower ? ends.second : ends.first;
  const auto u = GridType::ToGridPoint(inside);
  const auto r = SimplicialGridDetail::Difference<VDimension>(GridType::ToGridPoint(outside), u);
  // A node of this model in coarse grid space, doubled into this grid's space.
  auto coarseNodeAt = [&coarse](const GridIndexType & from, const GridIndexType & to, GridPointType & position) {
    const NodeIdentifier * found =
      coarse.m_NodeOfKey.Find(NodeKeyOf(coarse.m_Grid.EdgeKeyOf(from, to), GridType::IsLowerEnd(from, to)));
    if (found == nullptr)
    {
      return false;
    }
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      position[axis] = 2.0 * coarse.m_Nodes[*found].position[axis];
    }
    return true;
  };
  auto projectOntoEdge = [&u, &r](const GridPointType & point) {
    return SimplicialGridDetail::Dot<VDimension>(SimplicialGridDetail::Difference<VDimension>(point, u), r) /
           SimplicialGridDetail::Dot<VDimension>(r, r);
  };
  // The coarse vertices spanned by the edge: its ends are coarse vertices or midpoints of coarse edges.
  // At most four (two midpoints of opposite edges of a tetrahedron); no allocation per node.
  // Compared coordinate by coordinate, and each coarse label read once: this runs for every node of the copy.
  std::array<GridIndexType, 4>   spanned{};
  std::array<ModelIdentifier, 4> spannedLabel{};
  std::size_t                    spannedCount = 0;
  auto                           isSpanned = [&spanned, &spannedCount](const GridIndexType & vertex) {
    for (std::size_t k = 0; k < spannedCount; ++k)
    {
      bool same = true;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        same = same && spanned[k][axis] == vertex[axis];
      }
      if (same)
      {
        return true;
      }
    }
    return false;
  };
  for (const GridIndexType & end : { inside, outside })
  {
    const auto [lower, upper] = CoarseEdgeOf(end);
    for (const GridIndexType & vertex : { lower, upper })
    {
      if (!isSpanned(vertex))
      {
        spannedLabel[spannedCount] = coarse.m_Grid.IsInside(vertex)
                                       ? coarse.m_VertexLabel[coarse.m_Grid.VertexKeyOf(vertex)]
                                       : ModelIdentifier{ 0 };
        spanned[spannedCount++] = vertex;
      }
    }
  }
  const ModelIdentifier model = m_VertexLabel[m_Grid.VertexKeyOf(inside)];
  GridPointType         position{};
  if (spannedCount == 2)
  {
    // Half a coarse edge: the coarse node itself.
    const bool insideFirst = spannedLabel[0] == model;
    if (coarseNodeAt(insideFirst ? spanned[0] : spanned[1], insideFirst ? spanned[1] : spanned[0], position))
    {
      return projectOntoEdge(position);
    }
  }
  else if (spannedCount == 3)
  {
    // Inside a coarse triangle (a face in 3D): the model's trace there joins the nodes of its two crossing edges.
    std::array<GridPointType, 3> trace{};
    std::size_t                  traced = 0;
    for (unsigned int a = 0; a < 3; ++a)
    {
      for (unsigned int b = 0; b < 3; ++b)
      {
        if (a != b && spannedLabel[a] == model && spannedLabel[b] != model &&
            coarseNodeAt(spanned[a], spanned[b], position))
        {
          trace[std::min<std::size_t>(traced++, 2)] = position;
        }
      }
    }
    if (traced == 2)
    {
      const double t = TopologyAdaptiveModelDetail::LineMeetingParameter<VDimension>(
        u, r, trace[0], SimplicialGridDetail::Difference<VDimension>(trace[1], trace[0]));
      if (std::isfinite(t))
      {
        return t;
      }
    }
  }
  else if constexpr (VDimension == 3)
  {
    // Through the inside of a coarse tetrahedron: the model's elements there.
    GridPointType middle{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      middle[axis] = 0.25 * (2.0 * u[axis] + r[axis]);
    }
    SimplexKey            simplex = 0;
    const SimplexRecord * found = coarse.m_Grid.LocateSimplex(middle, simplex) ? coarse.FindSimplex(simplex) : nullptr;
    double                best = -1.0;
    if (found != nullptr)
    {
      for (unsigned int e = 0; e < found->numberOfElements; ++e)
      {
        const Element & element = coarse.m_Elements[found->elements[e]];
        if (element.model != node.model)
        {
          continue;
        }
        std::array<GridPointType, 3> corners{};
        for (unsigned int n = 0; n < 3; ++n)
        {
          for (unsigned int axis = 0; axis < 3; ++axis)
          {
            corners[n][axis] = 2.0 * coarse.m_Nodes[element.nodes[n]].position[axis];
          }
        }
        best = std::max(best,
                        SimplicialGridDetail::TriangleCrossing(
                          corners[0], corners[1], corners[2], u, GridType::ToGridPoint(outside)));
      }
    }
    if (best >= 0.0)
    {
      return best;
    }
  }
  // Anything else (models meeting inside one coarse simplex, rounding at a vertex): bisect the coarse model's
  // exact inside test.
  const bool expanding = m_PropagationMode == PropagationMode::Expand;
  auto       burnedAt = [&](double t) {
    GridPointType point{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      point[axis] = u[axis] + t * r[axis];
    }
    const ModelIdentifier owner = coarse.ModelAtPoint(m_Grid.GridToPhysical(point));
    return expanding ? owner == node.model : owner == 0;
  };
  double low = 0.0, high = 1.0;
  for (unsigned int iteration = 0; iteration < 30; ++iteration)
  {
    const double middle = 0.5 * (low + high);
    (burnedAt(middle) ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedFromCoarserModel(const Self & coarse)
{
  if (m_VertexLabel.empty() || m_NumberOfBurnedVertices != 0)
  {
    itkExceptionMacro("SeedFromCoarserModel needs a grid and an unseeded model");
  }
  if (coarse.m_PropagationMode != m_PropagationMode || !RefinesGridOf(coarse))
  {
    itkExceptionMacro("SeedFromCoarserModel needs a model of the same mode on a grid of twice the cell size with "
                      "the same origin and direction");
  }
  // Step 1: every vertex takes its label from the coarse model, while this thread makes room for step 2.
  std::vector<SimplexKey> coarseSimplices;
  LabelVerticesFromCoarserModel(coarse, [this, &coarse, &coarseSimplices] {
    // A surface holds about 2^(D-1) times as many simplices, nodes and elements on the grid of half the cell,
    // a little more where it is curved (4.07 times the elements on the oblique torus): a quarter more room
    // keeps the tables from growing, and copying, at the end of the build. Room never written costs no memory.
    auto room = [](std::size_t coarseCount) {
      constexpr std::size_t growth = std::size_t{ 1 } << (VDimension - 1);
      return growth * coarseCount + growth * coarseCount / 4;
    };
    m_Simplices.Reserve(room(coarse.m_Simplices.Size()));
    m_SimplexRecords.reserve(room(coarse.m_Simplices.Size()));
    m_NodeOfKey.Reserve(room(coarse.m_NodeOfKey.Size()));
    m_Nodes.reserve(room(coarse.GetNumberOfNodes()));
    m_Elements.reserve(room(coarse.GetNumberOfElements()));
    m_ElementFrontIndex.reserve(room(coarse.GetNumberOfElements()));
    // In key order, so that this model's nodes, elements and records lie in memory roughly as they lie in space.
    coarseSimplices.reserve(coarse.m_Simplices.Size());
    coarse.m_Simplices.ForEach(
      [&](SimplexKey coarseSimplex, RecordIdentifier) { coarseSimplices.push_back(coarseSimplex); });
    std::sort(coarseSimplices.begin(), coarseSimplices.end());
  });
  // Step 2: boundary simplices of this grid lie in coarse boundary simplices; build those only.
  const auto &                children = TopologyAdaptiveModelDetail::FineSimplicesOfCoarseSimplex<VDimension>();
  std::vector<NodeIdentifier> newNodes;
  m_PossiblyUnusedNodes.clear();
  for (const SimplexKey coarseSimplex : coarseSimplices)
  {
    GridIndexType corner{};
    unsigned int  permutation = 0;
    coarse.m_Grid.DecodeSimplex(coarseSimplex, corner, permutation);
    for (const auto & child : children[permutation])
    {
      GridIndexType fineCorner{};
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        fineCorner[axis] = 2 * corner[axis] + child.first[axis];
      }
      BuildNewSimplex(fineCorner, child.second, newNodes);
    }
  }
  m_PossiblyUnusedNodes.clear();
  // Step 3: each node where its edge meets the coarse model.
  ForEachIndexOnThreads(newNodes.size(), [this, &coarse, &newNodes](std::size_t i) {
    Node & node = m_Nodes[newNodes[i]];
    PlaceNodeOnEdge(node, ParameterFromCoarserModel(coarse, node));
  });
  this->Modified();
}

// ---------------------------------------------------------------------------------------------------------
// Boundary structures

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::BurnAndRebuild(const std::vector<std::pair<VertexKey, ModelIdentifier>> & burns)
  -> std::pair<std::vector<NodeIdentifier>, std::vector<SimplexKey>>
{
  Burn(burns);
  return RebuildAroundBurnedVertices(burns);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::Burn(const std::vector<std::pair<VertexKey, ModelIdentifier>> & burns)
{
  for (const auto & burn : burns)
  {
    if (m_VertexLabel[burn.first] == 0)
    {
      ++m_NumberOfBurnedVertices;
    }
    m_VertexLabel[burn.first] = burn.second;
  }
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::RebuildAroundBurnedVertices(
  const std::vector<std::pair<VertexKey, ModelIdentifier>> & burns)
  -> std::pair<std::vector<NodeIdentifier>, std::vector<SimplexKey>>
{
  std::vector<SimplexKey> affected;
  std::vector<SimplexKey> around;
  affected.reserve(burns.size() * GridType::SimplicesPerVertex);
  for (const auto & burn : burns)
  {
    m_Grid.SimplicesAroundVertex(m_Grid.VertexIndexOf(burn.first), around);
    affected.insert(affected.end(), around.begin(), around.end());
  }
  // Each simplex once, in the order first met (burns are sorted, so the order is reproducible).
  m_AffectedSimplices.Clear();
  affected.erase(std::remove_if(affected.begin(),
                                affected.end(),
                                [this](SimplexKey simplex) { return !m_AffectedSimplices.Insert(simplex); }),
                 affected.end());

  std::vector<NodeIdentifier> newNodes;
  m_PossiblyUnusedNodes.clear();
  for (const SimplexKey simplex : affected)
  {
    RebuildSimplex(simplex, newNodes);
  }
  for (const NodeIdentifier node : m_PossiblyUnusedNodes)
  {
    DestroyNodeIfUnused(node);
  }
  m_PossiblyUnusedNodes.clear();
  return { std::move(newNodes), std::move(affected) };
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::RebuildSimplex(SimplexKey simplex, std::vector<NodeIdentifier> & newNodes)
{
  // The record, if any, is reused in place: most rebuilt simplices stay boundary simplices.
  const RecordIdentifier * found = m_Simplices.Find(simplex);
  const RecordIdentifier   existing = found != nullptr ? *found : NotInFront;
  if (existing != NotInFront)
  {
    SimplexRecord & old = m_SimplexRecords[existing];
    for (unsigned int e = 0; e < old.numberOfElements; ++e)
    {
      DestroyElement(old.elements[e]);
    }
    old.numberOfElements = 0;
  }
  GridIndexType corner{};
  unsigned int  permutation = 0;
  m_Grid.DecodeSimplex(simplex, corner, permutation);
  const auto          vertices = GridType::SimplexVerticesOf(corner, permutation);
  const SimplexRecord record = BuildElements(simplex, permutation, vertices, VertexLabelsOf(vertices), newNodes);
  if (record.numberOfElements == 0)
  {
    if (existing != NotInFront)
    {
      Deactivate(existing);
      m_Simplices.Erase(simplex);
      m_FreeSimplexRecords.push_back(existing);
    }
    return;
  }
  StoreActiveRecord(simplex, existing, record);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::BuildNewSimplex(const GridIndexType &         corner,
                                                   unsigned int                  permutation,
                                                   std::vector<NodeIdentifier> & newNodes)
{
  // No record holds the simplex yet, and one with a single label on its vertices has no elements: both are
  // known without a lookup in the tables, which most simplices of a copy to a finer grid then never reach.
  const auto vertices = GridType::SimplexVerticesOf(corner, permutation);
  const auto labels = VertexLabelsOf(vertices);
  if (std::all_of(labels.begin() + 1, labels.end(), [&labels](ModelIdentifier label) { return label == labels[0]; }))
  {
    return;
  }
  // Two labels on its vertices give the simplex at least one element (marching simplices).
  const SimplexKey simplex = m_Grid.SimplexKeyOf(corner, permutation);
  StoreActiveRecord(simplex, NotInFront, BuildElements(simplex, permutation, vertices, labels, newNodes));
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::VertexLabelsOf(const SimplexVertices & vertices) const
  -> std::array<ModelIdentifier, VDimension + 1>
{
  std::array<ModelIdentifier, VDimension + 1> labels{};
  for (unsigned int v = 0; v <= VDimension; ++v)
  {
    labels[v] = m_VertexLabel[m_Grid.VertexKeyOf(vertices[v])];
  }
  return labels;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::BuildElements(SimplexKey                                          simplex,
                                                 unsigned int                                        permutation,
                                                 const SimplexVertices &                             vertices,
                                                 const std::array<ModelIdentifier, VDimension + 1> & labels,
                                                 std::vector<NodeIdentifier> & newNodes) -> SimplexRecord
{
  SimplexRecord record;
  for (unsigned int v = 0; v <= VDimension; ++v)
  {
    const ModelIdentifier model = labels[v];
    bool                  builtBefore = false;
    for (unsigned int w = 0; w < v; ++w)
    {
      builtBefore = builtBefore || labels[w] == model;
    }
    if (model == 0 || builtBefore)
    {
      continue; // unburned, or this model's piece was built from an earlier vertex
    }
    unsigned int insideMask = 0;
    for (unsigned int w = 0; w <= VDimension; ++w)
    {
      insideMask |= (labels[w] == model ? 1u : 0u) << w;
    }
    if (insideMask == (1u << (VDimension + 1)) - 1)
    {
      continue; // wholly inside
    }
    const auto & piece = IsoContourType::GetPiece(permutation, insideMask);
    for (unsigned int e = 0; e < piece.numberOfElements; ++e)
    {
      std::array<NodeIdentifier, VDimension> nodes{};
      for (unsigned int n = 0; n < VDimension; ++n)
      {
        const auto & localEdge = piece.elements[e][n];
        nodes[n] = FindOrCreateNode(vertices[localEdge.inside], vertices[localEdge.outside], model, newNodes);
      }
      record.elements[record.numberOfElements++] = CreateElement(simplex, model, nodes);
    }
  }
  return record;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::StoreActiveRecord(SimplexKey            simplex,
                                                     RecordIdentifier      existing,
                                                     const SimplexRecord & record)
{
  if (existing == NotInFront)
  {
    if (!m_FreeSimplexRecords.empty())
    {
      existing = m_FreeSimplexRecords.back();
      m_FreeSimplexRecords.pop_back();
      m_SimplexRecords[existing] = SimplexRecord{};
    }
    else
    {
      existing = static_cast<RecordIdentifier>(m_SimplexRecords.size());
      m_SimplexRecords.emplace_back();
    }
    m_Simplices[simplex] = existing;
  }
  SimplexRecord & stored = m_SimplexRecords[existing];
  stored.elements = record.elements;
  stored.numberOfElements = record.numberOfElements;
  stored.age = 0;
  Activate(existing);
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::FindOrCreateNode(const GridIndexType &         inside,
                                                    const GridIndexType &         outside,
                                                    ModelIdentifier               model,
                                                    std::vector<NodeIdentifier> & newNodes) -> NodeIdentifier
{
  const EdgeKey edge = m_Grid.EdgeKeyOf(inside, outside);
  const bool    insideEndIsLower = GridType::IsLowerEnd(inside, outside);
  const NodeKey key = NodeKeyOf(edge, insideEndIsLower);
  if (const NodeIdentifier * found = m_NodeOfKey.Find(key))
  {
    return *found;
  }
  NodeIdentifier id;
  if (!m_FreeNodes.empty())
  {
    id = m_FreeNodes.back();
    m_FreeNodes.pop_back();
  }
  else
  {
    id = static_cast<NodeIdentifier>(m_Nodes.size());
    m_Nodes.emplace_back();
  }
  Node & node = m_Nodes[id];
  node.edge = edge;
  node.insideEndIsLower = insideEndIsLower;
  node.model = model;
  node.elements.clear();
  node.frontIndex = NotInFront;
  node.alive = true;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    node.position[axis] = 0.5 * static_cast<double>(inside[axis] + outside[axis]);
  }
  m_NodeOfKey[key] = id;
  newNodes.push_back(id);
  return id;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::CreateElement(SimplexKey                                     simplex,
                                                 ModelIdentifier                                model,
                                                 const std::array<NodeIdentifier, VDimension> & nodes)
  -> ElementIdentifier
{
  ElementIdentifier id;
  if (!m_FreeElements.empty())
  {
    id = m_FreeElements.back();
    m_FreeElements.pop_back();
  }
  else
  {
    id = static_cast<ElementIdentifier>(m_Elements.size());
    m_Elements.emplace_back();
    m_ElementFrontIndex.push_back(NotInFront);
  }
  Element & element = m_Elements[id];
  element.simplex = simplex;
  element.model = model;
  element.nodes = nodes;
  element.alive = true;
  m_ElementFrontIndex[id] = NotInFront;
  for (const NodeIdentifier node : nodes)
  {
    m_Nodes[node].elements.push_back(id);
  }
  return id;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::DestroyElement(ElementIdentifier id)
{
  Element & element = m_Elements[id];
  for (const NodeIdentifier nodeId : element.nodes)
  {
    auto & incident = m_Nodes[nodeId].elements;
    incident.remove(id);
    if (incident.empty())
    {
      m_PossiblyUnusedNodes.push_back(nodeId);
    }
  }
  element.alive = false;
  m_FreeElements.push_back(id);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::DestroyNodeIfUnused(NodeIdentifier id)
{
  Node & node = m_Nodes[id];
  if (!node.alive || !node.elements.empty())
  {
    return;
  }
  m_NodeOfKey.Erase(NodeKeyOf(node.edge, node.insideEndIsLower));
  node.alive = false;
  node.frontIndex = NotInFront;
  m_FreeNodes.push_back(id);
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::FindSimplex(SimplexKey simplex) -> SimplexRecord *
{
  const RecordIdentifier * found = m_Simplices.Find(simplex);
  return found != nullptr ? &m_SimplexRecords[*found] : nullptr;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::FindSimplex(SimplexKey simplex) const -> const SimplexRecord *
{
  const RecordIdentifier * found = m_Simplices.Find(simplex);
  return found != nullptr ? &m_SimplexRecords[*found] : nullptr;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::Activate(RecordIdentifier identifier)
{
  SimplexRecord & record = m_SimplexRecords[identifier];
  if (record.activeSlot == NotInFront)
  {
    record.activeSlot = static_cast<std::uint32_t>(m_ActiveSimplices.size());
    m_ActiveSimplices.push_back(identifier);
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::Deactivate(RecordIdentifier identifier)
{
  SimplexRecord & record = m_SimplexRecords[identifier];
  if (record.activeSlot == NotInFront)
  {
    return;
  }
  const std::uint32_t    slot = record.activeSlot;
  const RecordIdentifier moved = m_ActiveSimplices.back();
  m_ActiveSimplices[slot] = moved;
  m_ActiveSimplices.pop_back();
  if (slot < m_ActiveSimplices.size())
  {
    m_SimplexRecords[moved].activeSlot = slot;
  }
  record.activeSlot = NotInFront;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::InsideAndOutsideEnds(const Node & node) const
  -> std::pair<GridPointType, GridPointType>
{
  const auto ends = m_Grid.EdgeVertices(node.edge);
  const auto lower = GridType::ToGridPoint(ends.first);
  const auto upper = GridType::ToGridPoint(ends.second);
  return node.insideEndIsLower ? std::make_pair(lower, upper) : std::make_pair(upper, lower);
}

template <unsigned int VDimension>
double
TopologyAdaptiveModel<VDimension>::LargestParameter(const Node & node) const
{
  const auto            ends = m_Grid.EdgeVertices(node.edge);
  const ModelIdentifier farLabel = m_VertexLabel[m_Grid.VertexKeyOf(node.insideEndIsLower ? ends.second : ends.first)];
  // Two models meeting on an edge split it at its middle, so their contours never cross.
  return (farLabel != 0 && farLabel != node.model) ? 0.5 : 1.0;
}

template <unsigned int VDimension>
double
TopologyAdaptiveModel<VDimension>::ParameterAlongEdge(const Node & node) const
{
  const auto ends = InsideAndOutsideEnds(node);
  const auto along = SimplicialGridDetail::Difference<VDimension>(ends.second, ends.first);
  const auto offset = SimplicialGridDetail::Difference<VDimension>(node.position, ends.first);
  return SimplicialGridDetail::Dot<VDimension>(offset, along) / SimplicialGridDetail::Dot<VDimension>(along, along);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::PlaceNodeOnEdge(Node & node, double parameterFromInside)
{
  const double largest = LargestParameter(node);
  double       t = std::isfinite(parameterFromInside) ? parameterFromInside : 0.5 * largest;
  t = std::min(std::max(t, m_EdgeMargin), largest - m_EdgeMargin);
  const auto ends = InsideAndOutsideEnds(node);
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    node.position[axis] = ends.first[axis] + t * (ends.second[axis] - ends.first[axis]);
  }
}

// ---------------------------------------------------------------------------------------------------------
// The deformation step

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::Deform(const VelocityFunctionType & velocity,
                                          double                       timeStep,
                                          unsigned int                 numberOfTimeSteps) -> DeformationStatistics
{
  if (!(timeStep > 0.0) || !std::isfinite(timeStep))
  {
    itkExceptionMacro("the time step must be positive and finite, got " << timeStep);
  }
  if (numberOfTimeSteps == 0)
  {
    itkExceptionMacro("a deformation step needs at least one time step");
  }
  if (!velocity)
  {
    itkExceptionMacro("no velocity function");
  }
  DeformationStatistics statistics;
  GatherActiveFront();
  statistics.movingNodes = m_Front.NumberOfMovingNodes;
  statistics.sweptElements = m_SweptElements.size();

  std::vector<VectorType> & velocities = m_Velocities;
  m_Clamped.assign(m_Front.NumberOfMovingNodes, 0);
  try
  {
    for (unsigned int step = 0; step < numberOfTimeSteps && m_Front.NumberOfMovingNodes > 0; ++step)
    {
      ComputeFrontNormals();
      velocities.assign(m_Front.NumberOfMovingNodes, VectorType(0.0));
      velocity(m_Front, velocities);
      AdvanceFront(velocities, timeStep);
    }
  }
  catch (...)
  {
    ReleaseFront();
    throw;
  }
  statistics.clampedNodes = static_cast<std::size_t>(std::count(m_Clamped.begin(), m_Clamped.end(), 1));

  // The moved positions become the nodes' positions; m_FrontStartGridPositions keeps the old ones.
  const std::size_t moving = m_Front.NumberOfMovingNodes;
  m_FrontEndGridPositions.resize(m_Front.NodeIdentifiers.size());
  for (std::size_t i = 0; i < moving; ++i)
  {
    m_FrontEndGridPositions[i] = m_Grid.PhysicalToGrid(m_Front.Positions[i]);
    m_Nodes[m_Front.NodeIdentifiers[i]].position = m_FrontEndGridPositions[i];
  }
  // The fixed neighbours stay where they started.
  std::copy(m_FrontStartGridPositions.begin() + static_cast<std::ptrdiff_t>(moving),
            m_FrontStartGridPositions.end(),
            m_FrontEndGridPositions.begin() + static_cast<std::ptrdiff_t>(moving));
  auto burns = FindSweptVertices();
  if (m_PreserveTopology)
  {
    burns = KeepSimplePoints(burns);
  }
  statistics.newlyBurnedVertices = burns.size();
  UpdateTemperatures();
  // Phase 1 after the labels change: it then records crossings only on the edges that will carry a node.
  Burn(burns);
  std::pair<std::vector<NodeIdentifier>, std::vector<SimplexKey>> rebuild;
  RecordGridEdgeCrossingsAlongside([this, &burns, &rebuild] { rebuild = RebuildAroundBurnedVertices(burns); });
  statistics.rebuiltSimplices = rebuild.second.size();
  statistics.fallbackNodes = ReattachNodesToEdges(rebuild.first);
  ReleaseFront();
  statistics.activeElements = 0;
  for (const RecordIdentifier record : m_ActiveSimplices)
  {
    statistics.activeElements += m_SimplexRecords[record].numberOfElements;
  }
  ++m_DeformationStepsDone;
  this->Modified();
  return statistics;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::GatherActiveFront()
{
  ActiveFront & front = m_Front;
  front.NodeIdentifiers.clear();
  m_SweptElements.clear();
  auto enterFront = [this, &front](NodeIdentifier id) {
    Node & node = m_Nodes[id];
    if (node.frontIndex == NotInFront)
    {
      node.frontIndex = static_cast<std::uint32_t>(front.NodeIdentifiers.size());
      front.NodeIdentifiers.push_back(id);
    }
  };
  // Moving nodes: those of the elements in active simplices.
  for (const RecordIdentifier active : m_ActiveSimplices)
  {
    const SimplexRecord & record = m_SimplexRecords[active];
    for (unsigned int e = 0; e < record.numberOfElements; ++e)
    {
      for (const NodeIdentifier id : m_Elements[record.elements[e]].nodes)
      {
        enterFront(id);
      }
    }
  }
  front.NumberOfMovingNodes = front.NodeIdentifiers.size();
  // Every element touching a moving node sweeps; its other nodes join the front as fixed neighbours.
  for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
  {
    for (const ElementIdentifier element : m_Nodes[front.NodeIdentifiers[i]].elements)
    {
      if (m_ElementFrontIndex[element] == NotInFront)
      {
        m_ElementFrontIndex[element] = static_cast<std::uint32_t>(m_SweptElements.size());
        m_SweptElements.push_back(element);
        for (const NodeIdentifier id : m_Elements[element].nodes)
        {
          enterFront(id);
        }
      }
    }
  }
  const std::size_t frontSize = front.NodeIdentifiers.size();
  front.Positions.resize(frontSize);
  front.StartPositions.resize(frontSize);
  front.Models.resize(frontSize);
  m_FrontStartGridPositions.resize(frontSize);
  ForEachIndexOnThreads(frontSize, [this, &front](std::size_t i) {
    const Node & node = m_Nodes[front.NodeIdentifiers[i]];
    m_FrontStartGridPositions[i] = node.position;
    front.Positions[i] = m_Grid.GridToPhysical(node.position);
    front.StartPositions[i] = front.Positions[i];
    front.Models[i] = node.model;
  });
  front.Elements.resize(m_SweptElements.size());
  ForEachIndexOnThreads(m_SweptElements.size(), [this, &front](std::size_t e) {
    const Element & element = m_Elements[m_SweptElements[e]];
    for (unsigned int n = 0; n < VDimension; ++n)
    {
      front.Elements[e][n] = m_Nodes[element.nodes[n]].frontIndex;
    }
  });
  // Incident elements and neighbours of each moving node: each node's list is gathered and deduplicated on the
  // threads into room for every incident element's other nodes, then the lists are laid end to end.
  const std::size_t moving = front.NumberOfMovingNodes;
  front.ElementOffsets.resize(moving + 1);
  front.ElementOffsets[0] = 0;
  std::transform_inclusive_scan(
    front.NodeIdentifiers.begin(),
    front.NodeIdentifiers.begin() + static_cast<std::ptrdiff_t>(moving),
    front.ElementOffsets.begin() + 1,
    std::plus<std::uint32_t>(),
    [this](NodeIdentifier id) { return static_cast<std::uint32_t>(m_Nodes[id].elements.size()); });
  front.NodeElements.resize(front.ElementOffsets[moving]);
  m_NeighbourRoom.resize(std::size_t{ front.ElementOffsets[moving] } * (VDimension - 1));
  m_NeighbourCounts.resize(moving);
  ForEachIndexOnThreads(moving, [this, &front](std::size_t i) {
    const Node &    node = m_Nodes[front.NodeIdentifiers[i]];
    std::uint32_t   slot = front.ElementOffsets[i];
    std::uint32_t * neighbours = m_NeighbourRoom.data() + std::size_t{ slot } * (VDimension - 1);
    std::uint32_t   count = 0;
    std::uint32_t   previous = NotInFront, next = NotInFront;
    for (const ElementIdentifier element : node.elements)
    {
      const std::uint32_t local = m_ElementFrontIndex[element];
      front.NodeElements[slot++] = local;
      const auto & nodes = front.Elements[local];
      for (unsigned int n = 0; n < VDimension; ++n)
      {
        if (nodes[n] != i)
        {
          neighbours[count++] = nodes[n];
        }
        else if (VDimension == 2)
        {
          (n == 0 ? next : previous) = nodes[1 - n];
        }
      }
    }
    if (VDimension == 2 && previous != NotInFront && next != NotInFront)
    {
      neighbours[0] = previous;
      neighbours[1] = next;
      count = 2;
    }
    else
    {
      std::sort(neighbours, neighbours + count);
      count = static_cast<std::uint32_t>(std::unique(neighbours, neighbours + count) - neighbours);
    }
    m_NeighbourCounts[i] = count;
  });
  front.NeighbourOffsets.resize(moving + 1);
  front.NeighbourOffsets[0] = 0;
  std::inclusive_scan(m_NeighbourCounts.begin(), m_NeighbourCounts.end(), front.NeighbourOffsets.begin() + 1);
  // Laid out with each neighbour's distance at the start of the step (the tension's rest length).
  front.Neighbours.resize(front.NeighbourOffsets[moving]);
  front.NeighbourStartDistances.resize(front.Neighbours.size());
  ForEachIndexOnThreads(moving, [this, &front](std::size_t i) {
    const std::uint32_t * neighbours =
      m_NeighbourRoom.data() + std::size_t{ front.ElementOffsets[i] } * (VDimension - 1);
    for (std::uint32_t n = 0, k = front.NeighbourOffsets[i]; n < m_NeighbourCounts[i]; ++n, ++k)
    {
      front.Neighbours[k] = neighbours[n];
      front.NeighbourStartDistances[k] = (front.StartPositions[neighbours[n]] - front.StartPositions[i]).GetNorm();
    }
  });
  front.Normals.resize(front.NumberOfMovingNodes);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::ComputeFrontNormals()
{
  ActiveFront & front = m_Front;
  // Elements are oriented towards the unburned side in grid space; the map to physical space may reflect,
  // and in Shrink mode the unburned side is the model's inside.
  const double sign =
    static_cast<double>(m_Grid.GetHandedness()) * (m_PropagationMode == PropagationMode::Expand ? 1.0 : -1.0);
  ForEachIndexOnThreads(front.NumberOfMovingNodes, [&front, sign](std::size_t i) {
    VectorType sum(0.0);
    for (std::uint32_t k = front.ElementOffsets[i]; k < front.ElementOffsets[i + 1]; ++k)
    {
      const auto & nodes = front.Elements[front.NodeElements[k]];
      const auto   first = front.Positions[nodes[1]] - front.Positions[nodes[0]];
      if constexpr (VDimension == 2)
      {
        sum[0] += first[1];
        sum[1] -= first[0];
      }
      else
      {
        const auto second = front.Positions[nodes[2]] - front.Positions[nodes[0]];
        sum[0] += first[1] * second[2] - first[2] * second[1];
        sum[1] += first[2] * second[0] - first[0] * second[2];
        sum[2] += first[0] * second[1] - first[1] * second[0];
      }
    }
    const double length = sum.GetNorm();
    front.Normals[i] = (length > 0.0) ? sum * (sign / length) : VectorType(0.0);
  });
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::AdvanceFront(const std::vector<VectorType> & velocities, double timeStep)
{
  ActiveFront & front = m_Front;
  if (velocities.size() != front.NumberOfMovingNodes)
  {
    itkExceptionMacro("the velocity function returned " << velocities.size() << " velocities for "
                                                        << front.NumberOfMovingNodes << " moving nodes");
  }
  // Each node moves on its own: on the threads.
  ForEachIndexOnThreads(front.NumberOfMovingNodes, [this, &front, &velocities, timeStep](std::size_t i) {
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      if (!std::isfinite(velocities[i][axis]))
      {
        itkExceptionMacro("the velocity function returned a non-finite velocity at "
                          << front.Positions[i] << "; check the force weights and the time step");
      }
    }
    const PointType moved = front.Positions[i] + velocities[i] * timeStep;
    // The CFL-like bound: no node moves more than one cell (per axis) in one deformation step, so the
    // region an element sweeps stays well formed and within the neighbouring cells.
    const GridPointType displacement = m_Grid.PhysicalToGridVector(moved - front.StartPositions[i]);
    double              largest = 0.0;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      largest = std::max(largest, std::abs(displacement[axis]));
    }
    if (largest > 1.0)
    {
      GridPointType limited{};
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        limited[axis] = displacement[axis] / largest;
      }
      front.Positions[i] = front.StartPositions[i] + m_Grid.GridToPhysicalVector(limited);
      m_Clamped[i] = 1;
    }
    else
    {
      front.Positions[i] = moved;
    }
  });
}

template <unsigned int VDimension>
template <typename TResult, typename TVisit, typename TAlongside>
void
TopologyAdaptiveModel<VDimension>::MapSweptElements(TVisit                              visit,
                                                    std::vector<std::vector<TResult>> & lists,
                                                    TAlongside &&                       alongside) const
{
  // Elements are independent: ranges of them run on the threads, each into its own list, and the caller
  // merges the lists in range order, so the result does not depend on the number of threads.
  const std::size_t count = m_SweptElements.size();
  lists.resize(std::max(lists.size(), TSurfacesDetail::RangesPerPass));
  for (auto & list : lists)
  {
    list.clear();
  }
  TSurfacesDetail::ForEachRange(
    count,
    count >= MinimumItemsForThreads,
    [&lists, &visit](std::size_t range, std::size_t first, std::size_t end) {
      for (std::size_t e = first; e < end; ++e)
      {
        visit(e, lists[range]);
      }
    },
    std::forward<TAlongside>(alongside));
}

template <unsigned int VDimension>
template <typename TVisit>
void
TopologyAdaptiveModel<VDimension>::ForEachIndexOnThreads(std::size_t count, TVisit visit)
{
  TSurfacesDetail::ForEachIndex(count, count >= MinimumItemsForThreads, visit);
}

template <unsigned int VDimension>
template <typename TAlongside>
void
TopologyAdaptiveModel<VDimension>::RecordGridEdgeCrossingsAlongside(TAlongside && alongside)
{
  MapSweptElements<std::pair<std::uint64_t, double>>(
    [this](std::size_t swept, auto & list) { RecordCrossingsOfElement(swept, list); },
    m_CrossingLists,
    std::forward<TAlongside>(alongside));
  MergeCrossingLists();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::MergeCrossingLists()
{
  std::size_t count = 0;
  for (const auto & list : m_CrossingLists)
  {
    count += list.size();
  }
  m_Crossings.Clear();
  m_Crossings.Reserve(count);
  for (const auto & list : m_CrossingLists)
  {
    for (const auto & crossing : list)
    {
      EdgeCrossings & crossings = m_Crossings[crossing.first];
      crossings.lowest = std::min(crossings.lowest, crossing.second);
      crossings.highest = std::max(crossings.highest, crossing.second);
    }
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::RecordCrossingsOfElement(std::size_t                                     swept,
                                                            std::vector<std::pair<std::uint64_t, double>> & found) const
{
  using namespace SimplicialGridDetail;
  const auto &                          counts = m_Grid.GetNumberOfVertices();
  const auto &                          frontNodes = m_Front.Elements[swept];
  const ModelIdentifier                 model = m_Front.Models[frontNodes[0]]; // an element's nodes share its model
  std::array<GridPointType, VDimension> corners{};
  GridIndexType                         lower{}, upper{}, firstReached{};
  std::array<std::int64_t, VDimension>  extent{};
  for (unsigned int n = 0; n < VDimension; ++n)
  {
    corners[n] = m_FrontEndGridPositions[frontNodes[n]];
  }
  std::int64_t cachedVertices = 1;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    double smallest = corners[0][axis], largest = corners[0][axis];
    for (unsigned int n = 1; n < VDimension; ++n)
    {
      smallest = std::min(smallest, corners[n][axis]);
      largest = std::max(largest, corners[n][axis]);
    }
    // An edge from k to k + offset meets the box only if k lies in [ceil(min) - offset, floor(max)].
    firstReached[axis] = static_cast<std::int64_t>(std::ceil(smallest));
    lower[axis] = std::max<std::int64_t>(0, firstReached[axis] - 1);
    upper[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(counts[axis]) - 1,
                                         static_cast<std::int64_t>(std::floor(largest)));
    // Edge ends reach one vertex beyond `upper`.
    extent[axis] =
      std::min<std::int64_t>(upper[axis] + 1, static_cast<std::int64_t>(counts[axis]) - 1) - lower[axis] + 1;
    cachedVertices *= std::max<std::int64_t>(extent[axis], 1);
  }
  // Only edges whose ends are not strictly on one side of the element's line (plane) can cross it; the side
  // of each vertex of the box is computed once.
  const auto                    side = ElementSideFunction<VDimension>(corners);
  constexpr std::int64_t        CacheSize = 512;
  std::array<double, CacheSize> sides; // not zeroed: only the box entries are written and read
  const bool                    cached = cachedVertices <= CacheSize;
  auto                          cacheIndex = [&lower, &extent](const GridIndexType & vertex) {
    std::int64_t index = 0, stride = 1;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      index += (vertex[axis] - lower[axis]) * stride;
      stride *= extent[axis];
    }
    return index;
  };
  if (cached)
  {
    GridIndexType last{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      last[axis] = lower[axis] + extent[axis] - 1;
    }
    ForEachIndexInBox<VDimension>(lower, last, [&](const GridIndexType & vertex) {
      sides[cacheIndex(vertex)] = side(GridType::ToGridPoint(vertex));
    });
  }
  auto sideOf = [&](const GridIndexType & vertex) {
    return cached ? sides[cacheIndex(vertex)] : side(GridType::ToGridPoint(vertex));
  };
  // A crossing is looked up only on an edge that carries a node of the element's model: one end the model's.
  auto isModels = [this, model](const GridIndexType & vertex) {
    return m_VertexLabel[m_Grid.VertexKeyOf(vertex)] == model;
  };
  ForEachIndexInBox<VDimension>(lower, upper, [&](const GridIndexType & vertex) {
    const double fromSide = sideOf(vertex);
    const bool   fromModels = isModels(vertex);
    // Along the axes where the vertex lies below the box only edges that step up along them can reach it.
    unsigned int required = 0;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      required |= (vertex[axis] < firstReached[axis] ? 1u : 0u) << axis;
    }
    for (unsigned int mask = 1; mask <= GridType::EdgeDirectionsPerVertex; ++mask)
    {
      if ((mask & required) != required)
      {
        continue;
      }
      GridIndexType to = vertex;
      bool          inside = true;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        to[axis] += (mask >> axis) & 1u;
        inside = inside && to[axis] < static_cast<std::int64_t>(counts[axis]);
      }
      if (!inside)
      {
        continue;
      }
      const double toSide = sideOf(to);
      if ((fromSide > 0.0 && toSide > 0.0) || (fromSide < 0.0 && toSide < 0.0) || isModels(to) == fromModels)
      {
        continue;
      }
      const GridPointType from = GridType::ToGridPoint(vertex);
      const GridPointType toPoint = GridType::ToGridPoint(to);
      double              t;
      if constexpr (VDimension == 2)
      {
        t = SegmentCrossing(corners[0], corners[1], from, toPoint);
      }
      else
      {
        t = TriangleCrossing(corners[0], corners[1], corners[2], from, toPoint);
      }
      if (t >= 0.0)
      {
        found.emplace_back(((m_Grid.VertexKeyOf(vertex) << VDimension | mask) << 8) | model, t);
      }
    }
  });
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::FindSweptVertices() -> std::vector<std::pair<VertexKey, ModelIdentifier>>
{
  MapSweptElements<std::pair<VertexKey, ModelIdentifier>>(
    [this](std::size_t swept, auto & list) { FindVerticesSweptBy(m_Elements[m_SweptElements[swept]], list); },
    m_BurnLists);
  std::vector<std::pair<VertexKey, ModelIdentifier>> burns;
  for (const auto & list : m_BurnLists)
  {
    burns.insert(burns.end(), list.begin(), list.end());
  }
  // A vertex swept by several models goes to the smallest identifier, whatever the order of the sweep.
  std::sort(burns.begin(), burns.end());
  burns.erase(
    std::unique(burns.begin(), burns.end(), [](const auto & a, const auto & b) { return a.first == b.first; }),
    burns.end());
  return burns;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::FindVerticesSweptBy(const Element &                                      element,
                                                       std::vector<std::pair<VertexKey, ModelIdentifier>> & burns) const
{
  using SweptRegion = SimplicialGridSweptRegion<VDimension>;
  const auto &                           counts = m_Grid.GetNumberOfVertices();
  std::array<FixedPointType, VDimension> oldNodes{}, newNodes{};
  GridIndexType                          lower{}, upper{};
  lower.fill(std::numeric_limits<std::int64_t>::max());
  upper.fill(std::numeric_limits<std::int64_t>::min());
  for (unsigned int n = 0; n < VDimension; ++n)
  {
    const Node &          node = m_Nodes[element.nodes[n]];
    const GridPointType & start = m_FrontStartGridPositions[node.frontIndex];
    oldNodes[n] = Predicates::Snap(start);
    newNodes[n] = Predicates::Snap(node.position);
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      const double smallest = std::min(start[axis], node.position[axis]);
      const double largest = std::max(start[axis], node.position[axis]);
      lower[axis] = std::min(lower[axis], static_cast<std::int64_t>(std::ceil(smallest)));
      upper[axis] = std::max(upper[axis], static_cast<std::int64_t>(std::floor(largest)));
    }
  }
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    lower[axis] = std::max<std::int64_t>(lower[axis], 1);
    upper[axis] = std::min<std::int64_t>(upper[axis], static_cast<std::int64_t>(counts[axis]) - 2);
  }
  std::array<bool, 3> diagonalFromFirst{};
  if constexpr (VDimension == 3)
  {
    for (unsigned int side = 0; side < 3; ++side)
    {
      diagonalFromFirst[side] = element.nodes[side] < element.nodes[(side + 1) % 3];
    }
  }
  SimplicialGridDetail::ForEachIndexInBox<VDimension>(lower, upper, [&](const GridIndexType & vertex) {
    const VertexKey key = m_Grid.VertexKeyOf(vertex);
    if (!CanBurn(vertex, key))
    {
      return;
    }
    const FixedPointType query = Predicates::SnapIndex(vertex);
    int                  winding;
    if constexpr (VDimension == 2)
    {
      winding = SweptRegion::SegmentWinding(oldNodes[0], oldNodes[1], newNodes[0], newNodes[1], query);
    }
    else
    {
      winding = SweptRegion::TriangleWinding(oldNodes, newNodes, diagonalFromFirst, query);
    }
    if (winding > 0)
    {
      burns.emplace_back(key, element.model);
    }
  });
}

template <unsigned int VDimension>
std::size_t
TopologyAdaptiveModel<VDimension>::ReattachNodesToEdges(const std::vector<NodeIdentifier> & newNodes)
{
  std::size_t fallbacks = 0;
  auto        reattach = [this, &fallbacks](Node & node, bool isNew) {
    const std::uint64_t   key = (node.edge << 8) | node.model;
    const EdgeCrossings * found = m_Crossings.Find(key);
    if (found != nullptr)
    {
      // Of several crossings keep the one nearest the unburned end (thesis 4.3.2, phase 1).
      const double t = node.insideEndIsLower ? found->highest : 1.0 - found->lowest;
      PlaceNodeOnEdge(node, t);
      return;
    }
    const auto ends = InsideAndOutsideEnds(node);
    if (isNew)
    {
      ++fallbacks;
      PlaceNodeOnEdge(node, 0.5);
      return;
    }
    // No crossing on its edge: the node moved back into the model or along it; keep its projection.
    PlaceNodeOnEdge(node, ParameterAlongEdge(node));
  };
  // Each moving node is placed on its own edge: independent, so on the threads.
  ForEachIndexOnThreads(m_Front.NumberOfMovingNodes, [this, &reattach](std::size_t i) {
    Node & node = m_Nodes[m_Front.NodeIdentifiers[i]];
    if (node.alive && node.frontIndex == i)
    {
      reattach(node, false);
    }
  });
  for (const NodeIdentifier id : newNodes)
  {
    if (m_Nodes[id].alive)
    {
      reattach(m_Nodes[id], true);
    }
  }
  return fallbacks;
}


template <unsigned int VDimension>
bool
TopologyAdaptiveModel<VDimension>::IsSimplePoint(const GridIndexType & vertex, ModelIdentifier model) const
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
    inside[k] = m_Grid.IsInside(neighbour) && m_VertexLabel[m_Grid.VertexKeyOf(neighbour)] == model;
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

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::KeepSimplePoints(const std::vector<std::pair<VertexKey, ModelIdentifier>> & burns)
  -> std::vector<std::pair<VertexKey, ModelIdentifier>>
{
  std::vector<std::pair<VertexKey, ModelIdentifier>> kept;
  std::vector<bool>                                  taken(burns.size(), false);
  // A burn can become simple once a neighbour is burned: sweep until nothing changes.
  for (bool changed = true; changed;)
  {
    changed = false;
    for (std::size_t i = 0; i < burns.size(); ++i)
    {
      if (!taken[i] && IsSimplePoint(m_Grid.VertexIndexOf(burns[i].first), burns[i].second))
      {
        m_VertexLabel[burns[i].first] = burns[i].second;
        kept.push_back(burns[i]);
        taken[i] = true;
        changed = true;
      }
    }
  }
  // Undo the tentative labels: BurnAndRebuild applies them with the boundary update.
  for (const auto & burn : kept)
  {
    m_VertexLabel[burn.first] = 0;
  }
  return kept;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::UpdateTemperatures()
{
  // Every active simplex ages by one step; those rebuilt afterwards restart at zero.
  for (std::size_t slot = m_ActiveSimplices.size(); slot-- > 0;)
  {
    const RecordIdentifier identifier = m_ActiveSimplices[slot];
    SimplexRecord &        record = m_SimplexRecords[identifier];
    ++record.age;
    if (m_FreezingTemperature > 0 && record.age >= m_FreezingTemperature)
    {
      Deactivate(identifier);
    }
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::ReleaseFront()
{
  for (const NodeIdentifier id : m_Front.NodeIdentifiers)
  {
    m_Nodes[id].frontIndex = NotInFront;
  }
  for (const ElementIdentifier id : m_SweptElements)
  {
    m_ElementFrontIndex[id] = NotInFront;
  }
  m_Front.NodeIdentifiers.clear();
  m_Front.NumberOfMovingNodes = 0;
  m_SweptElements.clear();
}

// ---------------------------------------------------------------------------------------------------------
// Queries

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::ModelAtPoint(const PointType & point) const -> ModelIdentifier
{
  if (m_VertexLabel.empty())
  {
    return 0;
  }
  const GridPointType gridPoint = m_Grid.PhysicalToGrid(point);
  // Most points lie in a cube whose corners share one label, where no element can pass.
  GridIndexType corner{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    const auto last = static_cast<std::int64_t>(m_Grid.GetNumberOfVertices()[axis]) - 1;
    if (!(gridPoint[axis] >= 0.0 && gridPoint[axis] <= static_cast<double>(last)))
    {
      return 0;
    }
    corner[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(gridPoint[axis]), last - 1);
  }
  const VertexKey cornerKey = m_Grid.VertexKeyOf(corner);
  const auto      cornerLabel = m_VertexLabel[cornerKey];
  bool            uniform = true;
  for (unsigned int mask = 1; mask < (1u << VDimension) && uniform; ++mask)
  {
    uniform = m_VertexLabel[cornerKey + m_Grid.VertexKeyOf(GridType::EdgeOffset(mask))] == cornerLabel;
  }
  if (uniform)
  {
    return GetVertexModel(corner);
  }
  SimplexKey simplex = 0;
  if (!m_Grid.LocateSimplex(gridPoint, simplex))
  {
    return 0;
  }
  const SimplexRecord * found = FindSimplex(simplex);
  if (found == nullptr)
  {
    // Not a boundary simplex: all its vertices share one state.
    return GetVertexModel(m_Grid.SimplexVerticesOf(simplex)[0]);
  }
  const FixedPointType  query = Predicates::Snap(m_Grid.PhysicalToGrid(point));
  const SimplexRecord & record = *found;
  auto                  snappedNodes = [this](const Element & element) {
    std::array<FixedPointType, VDimension> nodes{};
    for (unsigned int n = 0; n < VDimension; ++n)
    {
      nodes[n] = Predicates::Snap(m_Nodes[element.nodes[n]].position);
    }
    return nodes;
  };
  // Is the point on the burned side of a model's piece? Elements of one model's piece are consecutive.
  ModelIdentifier burnedBy = 0;
  for (unsigned int e = 0; e < record.numberOfElements && burnedBy == 0; ++e)
  {
    const Element & element = m_Elements[record.elements[e]];
    const auto      nodes = snappedNodes(element);
    bool            burnedSide;
    if constexpr (VDimension == 2)
    {
      burnedSide = Predicates::PerturbedOrientation(nodes[0], nodes[1], query) > 0;
    }
    else
    {
      burnedSide = Predicates::PerturbedOrientation(nodes[0], nodes[1], nodes[2], query) < 0;
      const bool quad = e + 1 < record.numberOfElements && m_Elements[record.elements[e + 1]].model == element.model;
      if (quad)
      {
        // The two triangles of a quadrilateral fold along their shared diagonal: the burned part of the
        // simplex is the union of their burned half-spaces when the fold is convex towards the unburned side,
        // else their intersection.
        const Element & second = m_Elements[record.elements[e + 1]];
        const auto      secondNodes = snappedNodes(second);
        unsigned int    apart = 0;
        while (std::find(element.nodes.begin(), element.nodes.end(), second.nodes[apart]) != element.nodes.end())
        {
          ++apart;
        }
        const bool foldsOutward = Predicates::Orientation(nodes[0], nodes[1], nodes[2], secondNodes[apart]) > 0;
        const bool secondBurnedSide =
          Predicates::PerturbedOrientation(secondNodes[0], secondNodes[1], secondNodes[2], query) < 0;
        burnedSide = foldsOutward ? (burnedSide || secondBurnedSide) : (burnedSide && secondBurnedSide);
        ++e;
      }
    }
    if (burnedSide)
    {
      burnedBy = element.model;
    }
  }
  if (m_PropagationMode == PropagationMode::Expand)
  {
    return burnedBy;
  }
  return burnedBy == 0 ? 1 : 0;
}

template <unsigned int VDimension>
std::string
TopologyAdaptiveModel<VDimension>::CheckInvariants() const
{
  std::ostringstream problems;
  unsigned int       reported = 0;
  auto               report = [&problems, &reported](const std::string & text) {
    if (reported++ < 8)
    {
      problems << text << "\n";
    }
  };
  // Boundary simplices expected from the labels.
  std::vector<SimplexKey> expected, around;
  for (VertexKey key = 0; key < m_Grid.GetTotalNumberOfVertices(); ++key)
  {
    if (m_VertexLabel[key] == 0)
    {
      continue;
    }
    const GridIndexType vertex = m_Grid.VertexIndexOf(key);
    m_Grid.SimplicesAroundVertex(vertex, around);
    for (const SimplexKey simplex : around)
    {
      for (const auto & other : m_Grid.SimplexVerticesOf(simplex))
      {
        if (m_VertexLabel[m_Grid.VertexKeyOf(other)] != m_VertexLabel[key])
        {
          expected.push_back(simplex);
          break;
        }
      }
    }
  }
  std::sort(expected.begin(), expected.end());
  expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
  if (expected.size() != m_Simplices.Size())
  {
    report("boundary simplices: " + std::to_string(m_Simplices.Size()) + " recorded, " +
           std::to_string(expected.size()) + " expected from the labels");
  }
  for (const SimplexKey simplex : expected)
  {
    const SimplexRecord * found = FindSimplex(simplex);
    if (found == nullptr)
    {
      report("boundary simplex " + std::to_string(simplex) + " has no elements");
      continue;
    }
    GridIndexType corner{};
    unsigned int  permutation = 0;
    m_Grid.DecodeSimplex(simplex, corner, permutation);
    if (!m_Grid.IsCubeInside(corner))
    {
      report("element outside the domain in simplex " + std::to_string(simplex));
    }
    const auto                                  vertices = m_Grid.SimplexVerticesOf(simplex);
    unsigned int                                expectedElements = 0;
    std::array<ModelIdentifier, VDimension + 1> labels{};
    for (unsigned int v = 0; v <= VDimension; ++v)
    {
      labels[v] = m_VertexLabel[m_Grid.VertexKeyOf(vertices[v])];
    }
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
        expectedElements += IsoContourType::GetPiece(permutation, mask).numberOfElements;
      }
    }
    if (expectedElements != found->numberOfElements)
    {
      report("simplex " + std::to_string(simplex) + " holds " + std::to_string(found->numberOfElements) +
             " elements, its labels give " + std::to_string(expectedElements));
    }
    for (unsigned int e = 0; e < found->numberOfElements; ++e)
    {
      const Element & element = m_Elements[found->elements[e]];
      if (!element.alive || element.simplex != simplex)
      {
        report("simplex " + std::to_string(simplex) + " lists a dead or foreign element");
      }
    }
  }
  // Nodes strictly inside their crossing edges.
  for (const Node & node : m_Nodes)
  {
    if (!node.alive)
    {
      continue;
    }
    const auto            ends = m_Grid.EdgeVertices(node.edge);
    const ModelIdentifier insideLabel =
      m_VertexLabel[m_Grid.VertexKeyOf(node.insideEndIsLower ? ends.first : ends.second)];
    const ModelIdentifier outsideLabel =
      m_VertexLabel[m_Grid.VertexKeyOf(node.insideEndIsLower ? ends.second : ends.first)];
    if (insideLabel != node.model || outsideLabel == node.model)
    {
      report("node on an edge that does not cross its model's boundary");
    }
    if (node.elements.empty())
    {
      report("node without elements");
    }
    const auto   inOut = InsideAndOutsideEnds(node);
    const auto   along = SimplicialGridDetail::Difference<VDimension>(inOut.second, inOut.first);
    const auto   offset = SimplicialGridDetail::Difference<VDimension>(node.position, inOut.first);
    const double t = ParameterAlongEdge(node);
    double       off = 0.0;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      off = std::max(off, std::abs(offset[axis] - t * along[axis]));
    }
    if (off > 1e-9 || t < m_EdgeMargin * 0.5 || t > 1.0 - m_EdgeMargin * 0.5)
    {
      report("node off its grid edge (distance " + std::to_string(off) + ", parameter " + std::to_string(t) + ")");
    }
  }
  return problems.str();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Grid:" << std::endl;
  m_Grid.Print(os, indent.GetNextIndent());
  os << indent << "PropagationMode: " << (m_PropagationMode == PropagationMode::Expand ? "Expand" : "Shrink")
     << std::endl;
  os << indent << "FreezingTemperature: " << m_FreezingTemperature << std::endl;
  os << indent << "EdgeMargin: " << m_EdgeMargin << std::endl;
  os << indent << "PreserveTopology: " << (m_PreserveTopology ? "On" : "Off") << std::endl;
  os << indent << "NumberOfBurnedVertices: " << m_NumberOfBurnedVertices << std::endl;
  os << indent << "FrozenVertices: " << std::count(m_VertexFrozen.begin(), m_VertexFrozen.end(), 1) << std::endl;
  os << indent << "Nodes: " << GetNumberOfNodes() << " (" << m_FreeNodes.size() << " free slots)" << std::endl;
  os << indent << "Elements: " << GetNumberOfElements() << " (" << m_FreeElements.size() << " free slots)" << std::endl;
  os << indent << "BoundarySimplices: " << m_Simplices.Size() << std::endl;
  os << indent << "ActiveSimplices: " << m_ActiveSimplices.size() << std::endl;
  os << indent << "DeformationStepsDone: " << m_DeformationStepsDone << std::endl;
}

} // end namespace itk

#endif
