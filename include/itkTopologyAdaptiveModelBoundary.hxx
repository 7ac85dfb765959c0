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
#ifndef itkTopologyAdaptiveModelBoundary_hxx
#define itkTopologyAdaptiveModelBoundary_hxx

#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <cmath>
#include <new>

namespace itk
{

template <unsigned int VDimension>
bool
TopologyAdaptiveModelBoundary<VDimension>::Allocate(const GridType & grid)
{
  // Allocated before anything changes, so that a failure leaves the state as it was.
  VertexLabelArray                   labels;
  TSurfacesZeroedArray<std::uint8_t> frozen;
  try
  {
    // Zeros that cost memory only where the model writes them (the virtual grid, thesis 1.3.4).
    labels = VertexLabelArray(grid.GetTotalNumberOfVertices());
    frozen = TSurfacesZeroedArray<std::uint8_t>(grid.GetTotalNumberOfVertices());
  }
  catch (const std::bad_alloc &)
  {
    return false;
  }
  m_Grid = grid;
  m_VertexLabel = std::move(labels);
  m_VertexFrozen = std::move(frozen);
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
  return true;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::ReserveForRefinementOf(const Self & coarse)
{
  // A surface holds about 2^(D-1) times as many simplices, nodes and elements on the grid of half the cell, a
  // little more where it is curved: a quarter more room keeps the tables from growing, and copying, at the end of
  // the build. Room never written costs no memory.
  auto room = [](std::size_t coarseCount) {
    constexpr std::size_t growth = std::size_t{ 1 } << (VDimension - 1);
    return growth * coarseCount + growth * coarseCount / 4;
  };
  m_Simplices.Reserve(room(coarse.m_Simplices.Size()));
  m_SimplexRecords.reserve(room(coarse.m_Simplices.Size()));
  m_NodeOfKey.Reserve(room(coarse.m_NodeOfKey.Size()));
  m_Nodes.reserve(room(coarse.GetNumberOfNodes()));
  m_Elements.reserve(room(coarse.GetNumberOfElements()));
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelBoundary<VDimension>::VertexLabelsOf(const SimplexVertices & vertices) const -> VertexLabels
{
  VertexLabels labels{};
  for (unsigned int v = 0; v <= VDimension; ++v)
  {
    labels[v] = m_VertexLabel[m_Grid.VertexKeyOf(vertices[v])];
  }
  return labels;
}

template <unsigned int VDimension>
std::size_t
TopologyAdaptiveModelBoundary<VDimension>::GetNumberOfFrozenVertices() const
{
  return static_cast<std::size_t>(std::count(m_VertexFrozen.begin(), m_VertexFrozen.end(), 1));
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::Burn(const std::vector<Burning> & burns)
{
  for (const auto & burn : burns)
  {
    // A label of 0 unburns (a model removed as a whole, TopologyAdaptiveModel::RemoveModel).
    if (m_VertexLabel[burn.first] == 0 && burn.second != 0)
    {
      ++m_NumberOfBurnedVertices;
    }
    else if (m_VertexLabel[burn.first] != 0 && burn.second == 0)
    {
      --m_NumberOfBurnedVertices;
    }
    m_VertexLabel[burn.first] = burn.second;
  }
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelBoundary<VDimension>::SimplicesAroundBurnedVertices(const std::vector<Burning> & burns)
  -> std::vector<SimplexKey>
{
  std::vector<SimplexKey> affected;
  std::vector<SimplexKey> around;
  affected.reserve(burns.size() * GridType::SimplicesPerVertex);
  for (const auto & burn : burns)
  {
    m_Grid.SimplicesAroundVertex(m_Grid.VertexIndexOf(burn.first), around);
    affected.insert(affected.end(), around.begin(), around.end());
  }
  // Each simplex once, in the order first met: the burns come in a fixed order (sorted, or in the order the
  // simple-point test accepted them), so the rebuild is the same on any number of threads.
  m_AffectedSimplices.Clear();
  affected.erase(std::remove_if(affected.begin(),
                                affected.end(),
                                [this](SimplexKey simplex) { return !m_AffectedSimplices.Insert(simplex); }),
                 affected.end());
  return affected;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelBoundary<VDimension>::RebuildAroundBurnedVertices(const std::vector<Burning> & burns)
  -> RebuildResult
{
  RebuildResult result;
  result.rebuiltSimplices = SimplicesAroundBurnedVertices(burns);
  m_PossiblyUnusedNodes.clear();
  for (const SimplexKey simplex : result.rebuiltSimplices)
  {
    RebuildSimplex(simplex, result.newNodes);
  }
  for (const NodeIdentifier node : m_PossiblyUnusedNodes)
  {
    DestroyNodeIfUnused(node);
  }
  m_PossiblyUnusedNodes.clear();
  return result;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::RebuildSimplex(SimplexKey simplex, std::vector<NodeIdentifier> & newNodes)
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
      ReleaseRecord(simplex, existing);
    }
    return;
  }
  StoreActiveRecord(simplex, existing, record);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::PlanNewSimplex(const GridIndexType & corner,
                                                          unsigned int          permutation,
                                                          SimplexPlan &         plan) const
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
  typename SimplexPlan::PlannedSimplex planned{ m_Grid.SimplexKeyOf(corner, permutation), 0 };
  ForEachPieceElement(permutation, labels, [&](ModelIdentifier model, const auto & localEdges) {
    typename SimplexPlan::PlannedElement element{ model, {} };
    for (unsigned int n = 0; n < VDimension; ++n)
    {
      const GridIndexType & inside = vertices[localEdges[n].inside];
      const GridIndexType & outside = vertices[localEdges[n].outside];
      const NodeKey         key = NodeKeyOf(m_Grid.EdgeKeyOf(inside, outside), GridType::IsLowerEnd(inside, outside));
      std::uint32_t &       position = plan.positionOfKey[key];
      if (position == 0)
      {
        plan.nodes.push_back({ key, model });
        position = static_cast<std::uint32_t>(plan.nodes.size());
      }
      element.nodes[n] = position - 1;
    }
    plan.elements.push_back(element);
    ++planned.numberOfElements;
  });
  plan.simplices.push_back(planned);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::BuildPlannedSimplices(std::vector<SimplexPlan> &    plans,
                                                                 std::vector<NodeIdentifier> & newNodes)
{
  itkAssertOrThrowMacro(m_FreeNodes.empty() && m_FreeElements.empty() && m_FreeSimplexRecords.empty(),
                        "planned simplices are built into a model without freed slots");
  const PlannedLayout layout = NumberPlannedSimplices(plans);
  m_Nodes.resize(layout.endNode);
  m_Elements.resize(layout.firstElementOfPlan.back());
  m_SimplexRecords.resize(layout.firstRecordOfPlan.back());
  m_ActiveSimplices.resize(layout.firstActiveSlot + (layout.firstRecordOfPlan.back() - layout.firstRecordOfPlan[0]));
  TSurfacesDetail::ForEachIndex(plans.size(),
                                plans.size() > 1 && m_Elements.size() >= TSurfacesDetail::MinimumItemsForThreads,
                                [this, &plans, &layout](std::size_t k) { WritePlan(plans[k], k, layout); });
  // An element on a node an earlier plan created joins that node's list last, plan after plan, so that every
  // list holds its elements in order.
  for (const SimplexPlan & plan : plans)
  {
    for (const auto & [node, element] : plan.laterIncidences)
    {
      m_Nodes[node].elements.push_back(element);
    }
  }
  for (NodeIdentifier node = layout.firstNode; node < layout.endNode; ++node)
  {
    newNodes.push_back(node);
  }
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelBoundary<VDimension>::NumberPlannedSimplices(std::vector<SimplexPlan> & plans) -> PlannedLayout
{
  // In order, as a build simplex by simplex would: each node's identifier where it is first met, and the keys
  // into the tables in that order (their insertion order is the order ForEach visits). The table slots are
  // prefetched a few keys ahead: these lookups miss the cache.
  constexpr std::size_t lookahead = 8;
  PlannedLayout         layout;
  layout.firstNode = static_cast<NodeIdentifier>(m_Nodes.size());
  layout.endNode = layout.firstNode;
  layout.firstNodeOfPlan.assign(plans.size(), layout.firstNode);
  layout.firstElementOfPlan.assign(plans.size() + 1, m_Elements.size());
  layout.firstRecordOfPlan.assign(plans.size() + 1, m_SimplexRecords.size());
  layout.firstActiveSlot = m_ActiveSimplices.size();
  auto nextRecord = static_cast<RecordIdentifier>(m_SimplexRecords.size());
  for (std::size_t k = 0; k < plans.size(); ++k)
  {
    SimplexPlan & plan = plans[k];
    plan.identifiers.resize(plan.nodes.size());
    layout.firstNodeOfPlan[k] = layout.endNode;
    for (std::size_t j = 0; j < plan.nodes.size(); ++j)
    {
      if (j + lookahead < plan.nodes.size())
      {
        m_NodeOfKey.Prefetch(plan.nodes[j + lookahead].key);
      }
      const std::size_t before = m_NodeOfKey.Size();
      NodeIdentifier &  identifier = m_NodeOfKey[plan.nodes[j].key];
      if (m_NodeOfKey.Size() != before)
      {
        identifier = layout.endNode++;
      }
      plan.identifiers[j] = identifier;
    }
    for (std::size_t s = 0; s < plan.simplices.size(); ++s)
    {
      if (s + lookahead < plan.simplices.size())
      {
        m_Simplices.Prefetch(plan.simplices[s + lookahead].key);
      }
      m_Simplices[plan.simplices[s].key] = nextRecord++;
    }
    layout.firstElementOfPlan[k + 1] = layout.firstElementOfPlan[k] + plan.elements.size();
    layout.firstRecordOfPlan[k + 1] = layout.firstRecordOfPlan[k] + plan.simplices.size();
  }
  return layout;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::WritePlan(SimplexPlan & plan, std::size_t k, const PlannedLayout & layout)
{
  const NodeIdentifier firstCreated = layout.firstNodeOfPlan[k];
  for (std::size_t j = 0; j < plan.nodes.size(); ++j)
  {
    if (plan.identifiers[j] >= firstCreated)
    {
      InitializePlannedNode(m_Nodes[plan.identifiers[j]], plan.nodes[j]);
    }
  }
  plan.laterIncidences.clear();
  auto       element = static_cast<ElementIdentifier>(layout.firstElementOfPlan[k]);
  auto       record = static_cast<RecordIdentifier>(layout.firstRecordOfPlan[k]);
  const auto firstRecord = static_cast<RecordIdentifier>(layout.firstRecordOfPlan[0]);
  auto       planned = plan.elements.cbegin();
  for (const auto & simplex : plan.simplices)
  {
    SimplexRecord & stored = m_SimplexRecords[record];
    for (unsigned int e = 0; e < simplex.numberOfElements; ++e, ++planned, ++element)
    {
      Element & built = m_Elements[element];
      built.simplex = simplex.key;
      built.model = planned->model;
      built.alive = true;
      for (unsigned int n = 0; n < VDimension; ++n)
      {
        const std::uint32_t position = planned->nodes[n];
        built.nodes[n] = plan.identifiers[position];
        if (built.nodes[n] >= firstCreated)
        {
          m_Nodes[built.nodes[n]].elements.push_back(element);
        }
        else
        {
          plan.laterIncidences.emplace_back(built.nodes[n], element);
        }
      }
      stored.elements[e] = element;
    }
    stored.numberOfElements = simplex.numberOfElements;
    stored.age = 0;
    stored.builtInStep = m_DeformationStep;
    stored.activeSlot = static_cast<std::uint32_t>(layout.firstActiveSlot + (record - firstRecord));
    m_ActiveSimplices[stored.activeSlot] = record;
    ++record;
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::InitializePlannedNode(
  Node &                                    node,
  const typename SimplexPlan::PlannedNode & planned) const
{
  // The key packs the edge and the side of its inside end (NodeKeyOf).
  node.edge = planned.key >> 1;
  node.insideEndIsLower = (planned.key & 1u) != 0;
  node.model = planned.model;
  node.elements.clear();
  node.frontIndex = NotInFront;
  node.alive = true;
  const auto ends = m_Grid.EdgeVertices(node.edge);
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    node.position[axis] = 0.5 * static_cast<double>(ends.first[axis] + ends.second[axis]);
  }
}

template <unsigned int VDimension>
template <typename TVisit>
void
TopologyAdaptiveModelBoundary<VDimension>::ForEachPieceElement(unsigned int         permutation,
                                                               const VertexLabels & labels,
                                                               TVisit &&            visit)
{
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
      visit(model, piece.elements[e]);
    }
  }
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelBoundary<VDimension>::BuildElements(SimplexKey                    simplex,
                                                         unsigned int                  permutation,
                                                         const SimplexVertices &       vertices,
                                                         const VertexLabels &          labels,
                                                         std::vector<NodeIdentifier> & newNodes) -> SimplexRecord
{
  SimplexRecord record;
  ForEachPieceElement(permutation, labels, [&](ModelIdentifier model, const auto & localEdges) {
    std::array<NodeIdentifier, VDimension> nodes{};
    for (unsigned int n = 0; n < VDimension; ++n)
    {
      nodes[n] = FindOrCreateNode(vertices[localEdges[n].inside], vertices[localEdges[n].outside], model, newNodes);
    }
    record.elements[record.numberOfElements++] = CreateElement(simplex, model, nodes);
  });
  return record;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::StoreActiveRecord(SimplexKey            simplex,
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
  stored.builtInStep = m_DeformationStep;
  Activate(existing);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::ReleaseRecord(SimplexKey simplex, RecordIdentifier record)
{
  Deactivate(record);
  m_Simplices.Erase(simplex);
  m_FreeSimplexRecords.push_back(record);
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelBoundary<VDimension>::FindOrCreateNode(const GridIndexType &         inside,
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
TopologyAdaptiveModelBoundary<VDimension>::CreateElement(SimplexKey                                     simplex,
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
  }
  Element & element = m_Elements[id];
  element.simplex = simplex;
  element.model = model;
  element.nodes = nodes;
  element.alive = true;
  for (const NodeIdentifier node : nodes)
  {
    m_Nodes[node].elements.push_back(id);
  }
  return id;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::DestroyElement(ElementIdentifier id)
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
TopologyAdaptiveModelBoundary<VDimension>::DestroyNodeIfUnused(NodeIdentifier id)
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
TopologyAdaptiveModelBoundary<VDimension>::GetSortedBoundarySimplices() const -> std::vector<SimplexKey>
{
  std::vector<SimplexKey> simplices;
  simplices.reserve(m_Simplices.Size());
  m_Simplices.ForEach([&simplices](SimplexKey simplex, RecordIdentifier) { simplices.push_back(simplex); });
  std::sort(simplices.begin(), simplices.end());
  return simplices;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::Activate(RecordIdentifier identifier)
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
TopologyAdaptiveModelBoundary<VDimension>::Deactivate(RecordIdentifier identifier)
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
template <typename TIsMoving>
void
TopologyAdaptiveModelBoundary<VDimension>::AgeActiveSimplices(unsigned int freezingTemperature, TIsMoving isMoving)
{
  // Backwards, because freezing moves the last active simplex into the freed slot.
  for (std::size_t slot = m_ActiveSimplices.size(); slot-- > 0;)
  {
    const RecordIdentifier identifier = m_ActiveSimplices[slot];
    SimplexRecord &        record = m_SimplexRecords[identifier];
    if (record.builtInStep == m_DeformationStep || isMoving(record))
    {
      continue;
    }
    ++record.age;
    if (freezingTemperature > 0 && record.age >= freezingTemperature)
    {
      Deactivate(identifier);
    }
  }
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelBoundary<VDimension>::InsideAndOutsideEnds(const Node & node) const
  -> std::pair<GridPointType, GridPointType>
{
  const auto ends = m_Grid.EdgeVertices(node.edge);
  const auto lower = GridType::ToGridPoint(ends.first);
  const auto upper = GridType::ToGridPoint(ends.second);
  return node.insideEndIsLower ? std::make_pair(lower, upper) : std::make_pair(upper, lower);
}

template <unsigned int VDimension>
double
TopologyAdaptiveModelBoundary<VDimension>::LargestParameter(const Node & node) const
{
  const auto            ends = m_Grid.EdgeVertices(node.edge);
  const ModelIdentifier farLabel = m_VertexLabel[m_Grid.VertexKeyOf(node.insideEndIsLower ? ends.second : ends.first)];
  // Two models meeting on an edge split it at its middle, so their contours never cross.
  return (farLabel != 0 && farLabel != node.model) ? 0.5 : 1.0;
}

template <unsigned int VDimension>
double
TopologyAdaptiveModelBoundary<VDimension>::ParameterAlongEdge(const Node & node, const GridPointType & position) const
{
  const auto ends = InsideAndOutsideEnds(node);
  const auto along = SimplicialGridDetail::Difference<VDimension>(ends.second, ends.first);
  const auto offset = SimplicialGridDetail::Difference<VDimension>(position, ends.first);
  return SimplicialGridDetail::Dot<VDimension>(offset, along) / SimplicialGridDetail::Dot<VDimension>(along, along);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModelBoundary<VDimension>::PlaceNodeOnEdge(Node & node, double parameterFromInside) const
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

} // end namespace itk

#endif
