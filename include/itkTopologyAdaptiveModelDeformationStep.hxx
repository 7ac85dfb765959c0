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
#ifndef itkTopologyAdaptiveModelDeformationStep_hxx
#define itkTopologyAdaptiveModelDeformationStep_hxx

#include "itkSimplicialGridEdgeCrossing.h"
#include "itkSimplicialGridSweptRegion.h"
#include "itkTopologyAdaptiveModelSimplePoints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace itk
{

template <unsigned int VDimension>
auto
TopologyAdaptiveModelDeformationStep<VDimension>::Run(const VelocityFunctionType & velocity, const Settings & settings)
  -> DeformationStatistics
{
  DeformationStatistics statistics;
  // Whatever throws (the velocity function, a full node, memory), the front's marks are cleared on the way out.
  struct FrontRelease
  {
    TopologyAdaptiveModelDeformationStep & step;
    ~FrontRelease() { step.ReleaseFront(); }
  } release{ *this };
  m_Boundary.BeginDeformationStep();
  GatherActiveFront();
  statistics.movingNodes = m_Front.NumberOfMovingNodes;
  statistics.sweptElements = m_SweptElements.size();
  m_Clamped.assign(m_Front.NumberOfMovingNodes, 0);
  for (unsigned int step = 0; step < settings.numberOfTimeSteps && m_Front.NumberOfMovingNodes > 0; ++step)
  {
    ComputeFrontNormals();
    m_Velocities.assign(m_Front.NumberOfMovingNodes, VectorType(0.0));
    velocity(m_Front, m_Velocities);
    AdvanceFront(m_Velocities, settings.timeStep);
  }
  statistics.clampedNodes = static_cast<std::size_t>(std::count(m_Clamped.begin(), m_Clamped.end(), 1));
  CommitMovedPositions();
  auto burns = FindSweptVertices(settings.contestedVerticesStayUnburned);
  m_RefusedVertices.clear();
  if (settings.preserveTopology)
  {
    std::vector<Burning> refused;
    burns = TopologyAdaptiveModelSimplePoints<VDimension>::KeepSimplePoints(m_Boundary, burns, &refused);
    RememberRefusedBurns(refused);
  }
  statistics.newlyBurnedVertices = burns.size();
  // Phase 1 after the labels change: it then records crossings only on the edges that will carry a node.
  m_Boundary.Burn(burns);
  typename BoundaryType::RebuildResult rebuild;
  RecordGridEdgeCrossingsAlongside(
    [this, &burns, &rebuild] { rebuild = m_Boundary.RebuildAroundBurnedVertices(burns); });
  statistics.rebuiltSimplices = rebuild.rebuiltSimplices.size();
  statistics.fallbackNodes = ReattachNodesToEdges(rebuild.newNodes);
  UpdateTemperatures(settings);
  statistics.activeElements = CountActiveElements();
  return statistics;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::GatherActiveFront()
{
  EnterFrontNodesAndSweptElements();
  CopyFrontNodes();
  GatherIncidentElementsAndNeighbours();
  LayOutNeighbours();
  m_Front.Normals.resize(m_Front.NumberOfMovingNodes);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::EnterFrontNodesAndSweptElements()
{
  ActiveFront & front = m_Front;
  auto &        nodes = m_Boundary.GetNodes();
  const auto &  elements = m_Boundary.GetElements();
  front.NodeIdentifiers.clear();
  m_SweptElements.clear();
  // Elements created since the last step have no front index yet.
  m_ElementFrontIndex.resize(std::max(m_ElementFrontIndex.size(), elements.size()), NotInFront);
  auto enterFront = [&nodes, &front](NodeIdentifier id) {
    Node & node = nodes[id];
    if (node.frontIndex == NotInFront)
    {
      node.frontIndex = static_cast<std::uint32_t>(front.NodeIdentifiers.size());
      front.NodeIdentifiers.push_back(id);
    }
  };
  // Moving nodes: those of the elements in active simplices.
  for (const auto active : m_Boundary.GetActiveSimplices())
  {
    const auto & record = m_Boundary.GetRecord(active);
    for (unsigned int e = 0; e < record.numberOfElements; ++e)
    {
      for (const NodeIdentifier id : elements[record.elements[e]].nodes)
      {
        enterFront(id);
      }
    }
  }
  front.NumberOfMovingNodes = front.NodeIdentifiers.size();
  // Every element touching a moving node sweeps; its other nodes join the front as fixed neighbours.
  for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
  {
    for (const ElementIdentifier element : nodes[front.NodeIdentifiers[i]].elements)
    {
      if (m_ElementFrontIndex[element] == NotInFront)
      {
        m_ElementFrontIndex[element] = static_cast<std::uint32_t>(m_SweptElements.size());
        m_SweptElements.push_back(element);
        for (const NodeIdentifier id : elements[element].nodes)
        {
          enterFront(id);
        }
      }
    }
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::CopyFrontNodes()
{
  ActiveFront &     front = m_Front;
  const auto &      nodes = m_Boundary.GetNodes();
  const auto &      elements = m_Boundary.GetElements();
  const GridType &  grid = m_Boundary.GetGrid();
  const std::size_t frontSize = front.NodeIdentifiers.size();
  front.Positions.resize(frontSize);
  front.StartPositions.resize(frontSize);
  front.Models.resize(frontSize);
  m_FrontStartGridPositions.resize(frontSize);
  ForEachIndexOnThreads(frontSize, [this, &front, &nodes, &grid](std::size_t i) {
    const Node & node = nodes[front.NodeIdentifiers[i]];
    m_FrontStartGridPositions[i] = node.position;
    front.Positions[i] = grid.GridToPhysical(node.position);
    front.StartPositions[i] = front.Positions[i];
    front.Models[i] = node.model;
  });
  front.Elements.resize(m_SweptElements.size());
  ForEachIndexOnThreads(m_SweptElements.size(), [this, &front, &nodes, &elements](std::size_t e) {
    const Element & element = elements[m_SweptElements[e]];
    for (unsigned int n = 0; n < VDimension; ++n)
    {
      front.Elements[e][n] = nodes[element.nodes[n]].frontIndex;
    }
  });
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::GatherIncidentElementsAndNeighbours()
{
  // Each node's list is gathered and deduplicated on the threads into room for every incident element's other
  // nodes; LayOutNeighbours() then lays the lists end to end.
  ActiveFront &     front = m_Front;
  const auto &      nodes = m_Boundary.GetNodes();
  const std::size_t moving = front.NumberOfMovingNodes;
  front.ElementOffsets.resize(moving + 1);
  front.ElementOffsets[0] = 0;
  std::transform_inclusive_scan(
    front.NodeIdentifiers.begin(),
    front.NodeIdentifiers.begin() + static_cast<std::ptrdiff_t>(moving),
    front.ElementOffsets.begin() + 1,
    std::plus<std::uint32_t>(),
    [&nodes](NodeIdentifier id) { return static_cast<std::uint32_t>(nodes[id].elements.size()); });
  front.NodeElements.resize(front.ElementOffsets[moving]);
  m_NeighbourRoom.resize(std::size_t{ front.ElementOffsets[moving] } * (VDimension - 1));
  m_NeighbourCounts.resize(moving);
  ForEachIndexOnThreads(moving, [this](std::size_t i) { m_NeighbourCounts[i] = GatherNodeNeighbourhood(i); });
}

template <unsigned int VDimension>
std::uint32_t
TopologyAdaptiveModelDeformationStep<VDimension>::GatherNodeNeighbourhood(std::size_t i)
{
  ActiveFront &   front = m_Front;
  const Node &    node = m_Boundary.GetNodes()[front.NodeIdentifiers[i]];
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
  // In 2D the neighbours are the previous and the next node along the contour, in that order.
  if (VDimension == 2 && previous != NotInFront && next != NotInFront)
  {
    neighbours[0] = previous;
    neighbours[1] = next;
    return 2;
  }
  std::sort(neighbours, neighbours + count);
  return static_cast<std::uint32_t>(std::unique(neighbours, neighbours + count) - neighbours);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::LayOutNeighbours()
{
  ActiveFront &     front = m_Front;
  const std::size_t moving = front.NumberOfMovingNodes;
  front.NeighbourOffsets.resize(moving + 1);
  front.NeighbourOffsets[0] = 0;
  std::inclusive_scan(m_NeighbourCounts.begin(), m_NeighbourCounts.end(), front.NeighbourOffsets.begin() + 1);
  // With each neighbour's distance at the start of the step (the tension's rest length).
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
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::ComputeFrontNormals()
{
  ActiveFront & front = m_Front;
  // Elements are oriented towards the unburned side in grid space; the map to physical space may reflect,
  // and in Shrink mode the unburned side is the model's inside.
  const bool   expanding = m_Boundary.GetPropagationMode() == BoundaryType::PropagationMode::Expand;
  const double sign = static_cast<double>(m_Boundary.GetGrid().GetHandedness()) * (expanding ? 1.0 : -1.0);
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
TopologyAdaptiveModelDeformationStep<VDimension>::AdvanceFront(const std::vector<VectorType> & velocities,
                                                               double                          timeStep)
{
  ActiveFront & front = m_Front;
  if (velocities.size() != front.NumberOfMovingNodes)
  {
    itkGenericExceptionMacro("the velocity function returned " << velocities.size() << " velocities for "
                                                               << front.NumberOfMovingNodes << " moving nodes");
  }
  const GridType & grid = m_Boundary.GetGrid();
  // Each node moves on its own: on the threads.
  ForEachIndexOnThreads(front.NumberOfMovingNodes, [this, &front, &grid, &velocities, timeStep](std::size_t i) {
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      if (!std::isfinite(velocities[i][axis]))
      {
        itkGenericExceptionMacro("the velocity function returned a non-finite velocity at "
                                 << front.Positions[i] << "; check the force weights and the time step");
      }
    }
    const PointType moved = front.Positions[i] + velocities[i] * timeStep;
    // The CFL-like bound: no node moves more than one cell (per axis) in one deformation step, so the
    // region an element sweeps stays well formed and within the neighbouring cells.
    const GridPointType displacement = grid.PhysicalToGridVector(moved - front.StartPositions[i]);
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
      front.Positions[i] = front.StartPositions[i] + grid.GridToPhysicalVector(limited);
      m_Clamped[i] = 1;
    }
    else
    {
      front.Positions[i] = moved;
    }
  });
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::CommitMovedPositions()
{
  // The moved positions become the nodes' positions; m_FrontStartGridPositions keeps the old ones.
  auto &            nodes = m_Boundary.GetNodes();
  const GridType &  grid = m_Boundary.GetGrid();
  const std::size_t moving = m_Front.NumberOfMovingNodes;
  m_FrontEndGridPositions.resize(m_Front.NodeIdentifiers.size());
  for (std::size_t i = 0; i < moving; ++i)
  {
    m_FrontEndGridPositions[i] = grid.PhysicalToGrid(m_Front.Positions[i]);
    nodes[m_Front.NodeIdentifiers[i]].position = m_FrontEndGridPositions[i];
  }
  // The fixed neighbours stay where they started.
  std::copy(m_FrontStartGridPositions.begin() + static_cast<std::ptrdiff_t>(moving),
            m_FrontStartGridPositions.end(),
            m_FrontEndGridPositions.begin() + static_cast<std::ptrdiff_t>(moving));
}

template <unsigned int VDimension>
template <typename TResult, typename TVisit, typename TAlongside>
void
TopologyAdaptiveModelDeformationStep<VDimension>::MapSweptElements(TVisit                              visit,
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
auto
TopologyAdaptiveModelDeformationStep<VDimension>::FindSweptVertices(bool contestedVerticesStayUnburned)
  -> std::vector<Burning>
{
  const auto & elements = m_Boundary.GetElements();
  MapSweptElements<Burning>(
    [this, &elements](std::size_t swept, auto & list) { FindVerticesSweptBy(elements[m_SweptElements[swept]], list); },
    m_BurnLists);
  std::vector<Burning> burns;
  for (const auto & list : m_BurnLists)
  {
    burns.insert(burns.end(), list.begin(), list.end());
  }
  // A vertex swept by several models goes to the smallest identifier, whatever the order of the sweep, or, when
  // contested vertices stay unburned, to none.
  std::sort(burns.begin(), burns.end());
  if (contestedVerticesStayUnburned)
  {
    std::size_t kept = 0;
    for (std::size_t first = 0, last = 0; first < burns.size(); first = last)
    {
      bool contested = false;
      for (last = first + 1; last < burns.size() && burns[last].first == burns[first].first; ++last)
      {
        contested = contested || burns[last].second != burns[first].second;
      }
      if (!contested)
      {
        burns[kept++] = burns[first];
      }
    }
    burns.resize(kept);
    return burns;
  }
  burns.erase(
    std::unique(burns.begin(), burns.end(), [](const auto & a, const auto & b) { return a.first == b.first; }),
    burns.end());
  return burns;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::FindVerticesSweptBy(const Element &        element,
                                                                      std::vector<Burning> & burns) const
{
  using SweptRegion = SimplicialGridSweptRegion<VDimension>;
  const GridType &                       grid = m_Boundary.GetGrid();
  const auto &                           nodes = m_Boundary.GetNodes();
  const auto &                           counts = grid.GetNumberOfVertices();
  std::array<FixedPointType, VDimension> oldNodes{}, newNodes{};
  GridIndexType                          lower{}, upper{};
  lower.fill(std::numeric_limits<std::int64_t>::max());
  upper.fill(std::numeric_limits<std::int64_t>::min());
  for (unsigned int n = 0; n < VDimension; ++n)
  {
    const Node &          node = nodes[element.nodes[n]];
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
  // In 3D, the side quads of a swept triangle split along the diagonal chosen by node identifier, so that two
  // neighbouring elements split their shared side alike.
  std::array<bool, 3> diagonalFromFirst{};
  if constexpr (VDimension == 3)
  {
    for (unsigned int side = 0; side < 3; ++side)
    {
      diagonalFromFirst[side] = element.nodes[side] < element.nodes[(side + 1) % 3];
    }
  }
  SimplicialGridDetail::ForEachIndexInBox<VDimension>(lower, upper, [&](const GridIndexType & vertex) {
    const VertexKey key = grid.VertexKeyOf(vertex);
    if (!m_Boundary.CanBurn(vertex, key))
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
template <typename TAlongside>
void
TopologyAdaptiveModelDeformationStep<VDimension>::RecordGridEdgeCrossingsAlongside(TAlongside && alongside)
{
  MapSweptElements<std::pair<std::uint64_t, double>>(
    [this](std::size_t swept, auto & list) { RecordCrossingsOfElement(swept, list); },
    m_CrossingLists,
    std::forward<TAlongside>(alongside));
  MergeCrossingLists();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::MergeCrossingLists()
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
auto
TopologyAdaptiveModelDeformationStep<VDimension>::SearchBoxOf(const std::array<GridPointType, VDimension> & corners,
                                                              const std::array<std::uint64_t, VDimension> & counts)
  -> CrossingSearchBox
{
  CrossingSearchBox box;
  std::int64_t      vertices = 1;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    double smallest = corners[0][axis], largest = corners[0][axis];
    for (unsigned int n = 1; n < VDimension; ++n)
    {
      smallest = std::min(smallest, corners[n][axis]);
      largest = std::max(largest, corners[n][axis]);
    }
    // An edge from k to k + offset meets the box only if k lies in [ceil(min) - offset, floor(max)].
    box.firstReached[axis] = static_cast<std::int64_t>(std::ceil(smallest));
    box.lower[axis] = std::max<std::int64_t>(0, box.firstReached[axis] - 1);
    box.upper[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(counts[axis]) - 1,
                                             static_cast<std::int64_t>(std::floor(largest)));
    // Edge ends reach one vertex beyond `upper`.
    box.extent[axis] =
      std::min<std::int64_t>(box.upper[axis] + 1, static_cast<std::int64_t>(counts[axis]) - 1) - box.lower[axis] + 1;
    vertices *= std::max<std::int64_t>(box.extent[axis], 1);
  }
  box.cached = vertices <= CrossingSearchBox::CacheSize;
  return box;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::RecordCrossingsOfElement(
  std::size_t                                     swept,
  std::vector<std::pair<std::uint64_t, double>> & found) const
{
  using namespace SimplicialGridDetail;
  const GridType &                      grid = m_Boundary.GetGrid();
  const auto &                          labels = m_Boundary.GetVertexLabels();
  const auto &                          counts = grid.GetNumberOfVertices();
  const auto &                          frontNodes = m_Front.Elements[swept];
  const ModelIdentifier                 model = m_Front.Models[frontNodes[0]]; // an element's nodes share its model
  std::array<GridPointType, VDimension> corners{};
  for (unsigned int n = 0; n < VDimension; ++n)
  {
    corners[n] = m_FrontEndGridPositions[frontNodes[n]];
  }
  const CrossingSearchBox box = SearchBoxOf(corners, counts);
  // Only edges whose ends are not strictly on one side of the element's line (plane) can cross it; the side
  // of each vertex of the box is computed once.
  const auto                                       side = ElementSideFunction<VDimension>(corners);
  std::array<double, CrossingSearchBox::CacheSize> sides; // not zeroed: only the box entries are written and read
  if (box.cached)
  {
    GridIndexType last{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      last[axis] = box.lower[axis] + box.extent[axis] - 1;
    }
    ForEachIndexInBox<VDimension>(box.lower, last, [&](const GridIndexType & vertex) {
      sides[box.CacheIndex(vertex)] = side(GridType::ToGridPoint(vertex));
    });
  }
  auto sideOf = [&](const GridIndexType & vertex) {
    return box.cached ? sides[box.CacheIndex(vertex)] : side(GridType::ToGridPoint(vertex));
  };
  // A crossing is looked up only on an edge that carries a node of the element's model: one end the model's.
  auto isModels = [&labels, &grid, model](const GridIndexType & vertex) {
    return labels[grid.VertexKeyOf(vertex)] == model;
  };
  ForEachIndexInBox<VDimension>(box.lower, box.upper, [&](const GridIndexType & vertex) {
    const double fromSide = sideOf(vertex);
    const bool   fromModels = isModels(vertex);
    // Along the axes where the vertex lies below the box only edges that step up along them can reach it.
    unsigned int required = 0;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      required |= (vertex[axis] < box.firstReached[axis] ? 1u : 0u) << axis;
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
      const double t = ElementCrossing(corners, GridType::ToGridPoint(vertex), GridType::ToGridPoint(to));
      if (t >= 0.0)
      {
        found.emplace_back(((grid.VertexKeyOf(vertex) << VDimension | mask) << 8) | model, t);
      }
    }
  });
}

template <unsigned int VDimension>
double
TopologyAdaptiveModelDeformationStep<VDimension>::ElementCrossing(const std::array<GridPointType, VDimension> & corners,
                                                                  const GridPointType &                         from,
                                                                  const GridPointType &                         to)
{
  if constexpr (VDimension == 2)
  {
    return SimplicialGridDetail::SegmentCrossing(corners[0], corners[1], from, to);
  }
  else
  {
    return SimplicialGridDetail::TriangleCrossing(corners[0], corners[1], corners[2], from, to);
  }
}

template <unsigned int VDimension>
std::size_t
TopologyAdaptiveModelDeformationStep<VDimension>::ReattachNodesToEdges(const std::vector<NodeIdentifier> & newNodes)
{
  auto & nodes = m_Boundary.GetNodes();
  // Each moving node is placed on its own edge: independent, so on the threads.
  ForEachIndexOnThreads(m_Front.NumberOfMovingNodes, [this, &nodes](std::size_t i) {
    Node & node = nodes[m_Front.NodeIdentifiers[i]];
    if (node.alive && node.frontIndex == i)
    {
      ReattachNode(node, false);
    }
  });
  std::size_t fallbacks = 0;
  for (const NodeIdentifier id : newNodes)
  {
    if (nodes[id].alive && !ReattachNode(nodes[id], true))
    {
      ++fallbacks;
    }
  }
  return fallbacks;
}

template <unsigned int VDimension>
bool
TopologyAdaptiveModelDeformationStep<VDimension>::ReattachNode(Node & node, bool isNew) const
{
  const std::uint64_t   key = (node.edge << 8) | node.model;
  const EdgeCrossings * found = m_Crossings.Find(key);
  if (found != nullptr)
  {
    // Of several crossings keep the one nearest the unburned end (thesis 4.3.2, phase 1).
    const double t = node.insideEndIsLower ? found->highest : 1.0 - found->lowest;
    m_Boundary.PlaceNodeOnEdge(node, t);
    return true;
  }
  if (isNew)
  {
    m_Boundary.PlaceNodeOnEdge(node, 0.5);
    return false;
  }
  // No crossing on its edge: the node moved back into the model or along it; keep its projection.
  m_Boundary.PlaceNodeOnEdge(node, m_Boundary.ParameterAlongEdge(node));
  return true;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::UpdateTemperatures(const Settings & settings)
{
  if (!(settings.freezingMotion > 0.0))
  {
    m_Boundary.AgeActiveSimplices(settings.freezingTemperature, [](const auto &) { return false; });
    return;
  }
  // Whether each moving node advanced, measured once per node (a node serves several simplices) where it ended
  // the step, on its edge, towards the unburned end: a node held back (by another model, the border or a frozen
  // vertex) counts as still however hard it is pushed, and a node that moves back and forth ages in the steps
  // it moves back, so that jitter in noise still freezes. The fixed neighbours did not move.
  const auto &      nodes = m_Boundary.GetNodes();
  const std::size_t moving = m_Front.NumberOfMovingNodes;
  m_Advanced.assign(m_Front.NodeIdentifiers.size(), 0);
  ForEachIndexOnThreads(moving, [this, &nodes, &settings](std::size_t i) {
    const Node & node = nodes[m_Front.NodeIdentifiers[i]];
    if (node.alive && node.frontIndex == i && !PressesOnARefusedVertex(node))
    {
      const double advance =
        m_Boundary.ParameterAlongEdge(node) - m_Boundary.ParameterAlongEdge(node, m_FrontStartGridPositions[i]);
      m_Advanced[i] = advance > settings.freezingMotion ? 1 : 0;
    }
  });
  // A node that advances by more than FreezingMotion of its edge in each step crosses the edge, which rebuilds
  // the simplex, within 1 / FreezingMotion steps; a simplex not rebuilt after that many steps for each of its
  // edges is moving back and forth (noise), and ages however its nodes move.
  const auto          edgesPerSimplex = static_cast<std::uint32_t>(VDimension * (VDimension + 1) / 2);
  const std::uint32_t longestMotion =
    edgesPerSimplex * static_cast<std::uint32_t>(std::ceil(1.0 / settings.freezingMotion));
  const std::uint32_t now = m_Boundary.GetDeformationStep();
  const auto &        elements = m_Boundary.GetElements();
  auto advanced = [this, &nodes, &elements, longestMotion, now](const typename BoundaryType::SimplexRecord & record) {
    if (now - record.builtInStep > longestMotion)
    {
      return false;
    }
    for (unsigned int e = 0; e < record.numberOfElements; ++e)
    {
      for (const NodeIdentifier id : elements[record.elements[e]].nodes)
      {
        const std::uint32_t index = nodes[id].frontIndex;
        if (index != NotInFront && m_Advanced[index] != 0)
        {
          return true;
        }
      }
    }
    return false;
  };
  m_Boundary.AgeActiveSimplices(settings.freezingTemperature, advanced);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::RememberRefusedBurns(const std::vector<Burning> & refused)
{
  for (const Burning & burn : refused)
  {
    m_RefusedVertices.push_back(burn.first);
  }
  std::sort(m_RefusedVertices.begin(), m_RefusedVertices.end());
}

template <unsigned int VDimension>
bool
TopologyAdaptiveModelDeformationStep<VDimension>::PressesOnARefusedVertex(const Node & node) const
{
  if (m_RefusedVertices.empty())
  {
    return false;
  }
  const auto      ends = m_Boundary.GetGrid().EdgeVertices(node.edge);
  const VertexKey unburned = m_Boundary.GetGrid().VertexKeyOf(node.insideEndIsLower ? ends.second : ends.first);
  return std::binary_search(m_RefusedVertices.begin(), m_RefusedVertices.end(), unburned);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelDeformationStep<VDimension>::ReleaseFront()
{
  auto & nodes = m_Boundary.GetNodes();
  for (const NodeIdentifier id : m_Front.NodeIdentifiers)
  {
    nodes[id].frontIndex = NotInFront;
  }
  for (const ElementIdentifier id : m_SweptElements)
  {
    m_ElementFrontIndex[id] = NotInFront;
  }
  m_Front.NodeIdentifiers.clear();
  m_Front.NumberOfMovingNodes = 0;
  m_SweptElements.clear();
}

template <unsigned int VDimension>
std::size_t
TopologyAdaptiveModelDeformationStep<VDimension>::CountActiveElements() const
{
  std::size_t count = 0;
  for (const auto record : m_Boundary.GetActiveSimplices())
  {
    count += m_Boundary.GetRecord(record).numberOfElements;
  }
  return count;
}

} // end namespace itk

#endif
