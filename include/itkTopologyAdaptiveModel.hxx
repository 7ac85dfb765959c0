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

#include "itkTopologyAdaptiveModelRefinement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itk
{

template <unsigned int VDimension>
TopologyAdaptiveModel<VDimension>::TopologyAdaptiveModel() = default;

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SetGrid(const GridType & grid)
{
  const double vertices = static_cast<double>(grid.GetTotalNumberOfVertices());
  const double bytesNeeded = 2.0 * vertices;
  const double physicalMemory = TSurfacesSystemInformation::GetPhysicalMemoryBytes();
  if (physicalMemory > 0.0 && bytesNeeded > 0.5 * physicalMemory)
  {
    itkExceptionMacro("a grid of " << vertices << " vertices needs " << bytesNeeded / 1e9
                                   << " GB of per-vertex state, more than half of this machine's "
                                   << physicalMemory / 1e9 << " GB; use a larger cell size");
  }
  if (!m_Boundary.Allocate(grid))
  {
    itkExceptionMacro("cannot allocate the per-vertex state of a grid of " << vertices << " vertices");
  }
  m_DeformationStepsDone = 0;
  this->Modified();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SetPropagationMode(PropagationMode mode)
{
  if (m_Boundary.GetNumberOfBurnedVertices() != 0 && mode != m_Boundary.GetPropagationMode())
  {
    itkExceptionMacro("the propagation mode must be chosen before seeding");
  }
  m_Boundary.SetPropagationMode(mode);
  this->Modified();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SetEdgeMargin(double margin)
{
  const double clamped = std::min(std::max(margin, 1e-9), 0.25);
  if (clamped != m_Boundary.GetEdgeMargin())
  {
    m_Boundary.SetEdgeMargin(clamped);
    this->Modified();
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::FreezeVertex(const GridIndexType & vertex)
{
  if (!m_Boundary.GetGrid().IsInside(vertex))
  {
    itkExceptionMacro("cannot freeze a vertex outside the grid");
  }
  m_Boundary.FreezeVertex(m_Boundary.GetGrid().VertexKeyOf(vertex));
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModel<VDimension>::GetModelIdentifiers() const -> std::vector<ModelIdentifier>
{
  std::array<bool, MaximumModelIdentifier + 1> present{};
  for (const Node & node : m_Boundary.GetNodes())
  {
    present[node.model] = present[node.model] || node.alive;
  }
  std::vector<ModelIdentifier> identifiers;
  for (unsigned int identifier = 1; identifier <= MaximumModelIdentifier; ++identifier)
  {
    if (present[identifier])
    {
      identifiers.push_back(static_cast<ModelIdentifier>(identifier));
    }
  }
  return identifiers;
}

template <unsigned int VDimension>
std::size_t
TopologyAdaptiveModel<VDimension>::RemoveModel(ModelIdentifier model)
{
  if (m_Boundary.GetPropagationMode() != PropagationMode::Expand)
  {
    itkExceptionMacro("models are removed in Expand mode only");
  }
  if (model == 0)
  {
    itkExceptionMacro("model identifiers run from 1 to " << int{ MaximumModelIdentifier });
  }
  // Every component of a model's burned set has a boundary, and so a node whose inside end lies in it.
  const GridType &                            grid = m_Boundary.GetGrid();
  const auto &                                labels = m_Boundary.GetVertexLabels();
  std::vector<typename BoundaryType::Burning> unburns;
  std::vector<GridIndexType>                  pending;
  TSurfacesKeyTable<std::uint8_t>             visited;
  auto                                        visit = [&](const GridIndexType & vertex) {
    if (!grid.IsInside(vertex))
    {
      return;
    }
    const VertexKey key = grid.VertexKeyOf(vertex);
    if (labels[key] == model && visited.Insert(key))
    {
      unburns.emplace_back(key, ModelIdentifier{ 0 });
      pending.push_back(vertex);
    }
  };
  for (const Node & node : m_Boundary.GetNodes())
  {
    if (node.alive && node.model == model)
    {
      const GridPointType inside = m_Boundary.InsideAndOutsideEnds(node).first;
      GridIndexType       vertex{};
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        vertex[axis] = static_cast<std::int64_t>(std::llround(inside[axis]));
      }
      visit(vertex);
    }
  }
  const auto offsets = GridType::NeighbourOffsets();
  while (!pending.empty())
  {
    const GridIndexType vertex = pending.back();
    pending.pop_back();
    for (const auto & offset : offsets)
    {
      GridIndexType neighbour = vertex;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        neighbour[axis] += offset[axis];
      }
      visit(neighbour);
    }
  }
  std::sort(unburns.begin(), unburns.end());
  auto & nodes = m_Boundary.GetNodes();
  for (const NodeIdentifier id : m_Boundary.BurnAndRebuild(unburns).newNodes)
  {
    if (nodes[id].alive)
    {
      m_Boundary.PlaceNodeOnEdge(nodes[id], 0.5);
    }
  }
  this->Modified();
  return unburns.size();
}

template <unsigned int VDimension>
std::size_t
TopologyAdaptiveModel<VDimension>::ActivateNear(const PointType & point, double radius)
{
  const auto & nodes = m_Boundary.GetNodes();
  const auto & elements = m_Boundary.GetElements();
  std::size_t  nodesNear = 0;
  for (NodeIdentifier id = 0; id < nodes.size(); ++id)
  {
    if (!nodes[id].alive || GetNodePosition(id).EuclideanDistanceTo(point) > radius)
    {
      continue;
    }
    ++nodesNear;
    for (const ElementIdentifier element : nodes[id].elements)
    {
      m_Boundary.Reactivate(elements[element].simplex);
    }
  }
  if (nodesNear > 0)
  {
    this->Modified();
  }
  return nodesNear;
}

template <unsigned int VDimension>
unsigned int
TopologyAdaptiveModel<VDimension>::GetElementAge(ElementIdentifier element) const
{
  const auto * record = m_Boundary.FindSimplex(m_Boundary.GetElements()[element].simplex);
  return record == nullptr ? 0u : record->age;
}

// ---------------------------------------------------------------------------------------------------------
// Seeding

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::VerifySeedModel(ModelIdentifier model) const
{
  if (!m_Boundary.IsAllocated())
  {
    itkExceptionMacro("SetGrid must be called before seeding");
  }
  if (model == 0 || model > MaximumModelIdentifier)
  {
    itkExceptionMacro("model identifiers run from 1 to " << int{ MaximumModelIdentifier } << ", got " << int{ model });
  }
  if (m_Boundary.GetPropagationMode() == PropagationMode::Shrink &&
      (model != 1 || m_Boundary.GetNumberOfBurnedVertices() != 0))
  {
    itkExceptionMacro("Shrink mode evolves a single model with identifier 1, seeded once");
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedFromImplicitFunction(const ImplicitFunctionType & function,
                                                            ModelIdentifier              model)
{
  VerifySeedModel(model);
  const GridType &                            grid = m_Boundary.GetGrid();
  const bool                                  shrinking = m_Boundary.GetPropagationMode() == PropagationMode::Shrink;
  std::vector<typename BoundaryType::Burning> burns;
  std::size_t                                 insideVertices = 0;
  for (VertexKey key = 0; key < grid.GetTotalNumberOfVertices(); ++key)
  {
    const GridIndexType vertex = grid.VertexIndexOf(key);
    const double        value = function(grid.GridToPhysical(GridType::ToGridPoint(vertex)));
    if (!std::isfinite(value))
    {
      itkExceptionMacro("the seed's implicit function is not finite at grid vertex " << key);
    }
    const bool onBorder = grid.IsOnBorder(vertex);
    if (value < 0.0 && !onBorder && !m_Boundary.IsVertexFrozen(key))
    {
      ++insideVertices;
    }
    if (shrinking ? (IsOnBurnedSide(value, shrinking) || onBorder)
                  : (IsOnBurnedSide(value, shrinking) && m_Boundary.CanBurn(vertex, key)))
    {
      burns.emplace_back(key, model);
    }
  }
  if (insideVertices == 0)
  {
    itkExceptionMacro("the seed region contains no free grid vertex: make the seed larger than a cell or the "
                      "cell size smaller");
  }
  PlaceNodesOnZeroCrossings(m_Boundary.BurnAndRebuild(burns).newNodes, function);
  this->Modified();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::PlaceNodesOnZeroCrossings(const std::vector<NodeIdentifier> & newNodes,
                                                             const ImplicitFunctionType &        function)
{
  PlaceNodesOnZeroCrossingsOfTheirModel(
    newNodes, [&function](ModelIdentifier) -> const ImplicitFunctionType & { return function; });
}

template <unsigned int VDimension>
template <typename TFunctionOfModel>
void
TopologyAdaptiveModel<VDimension>::PlaceNodesOnZeroCrossingsOfTheirModel(const std::vector<NodeIdentifier> & newNodes,
                                                                         TFunctionOfModel &&                 functionOf)
{
  const GridType & grid = m_Boundary.GetGrid();
  const bool       shrinking = m_Boundary.GetPropagationMode() == PropagationMode::Shrink;
  auto &           nodes = m_Boundary.GetNodes();
  // Bisection on the physical segment of each node's edge.
  for (const NodeIdentifier id : newNodes)
  {
    Node & node = nodes[id];
    if (!node.alive)
    {
      continue;
    }
    const auto & function = functionOf(node.model);
    const auto   ends = m_Boundary.InsideAndOutsideEnds(node);
    const auto   inside = grid.GridToPhysical(ends.first);
    const auto   outside = grid.GridToPhysical(ends.second);
    double       low = 0.0, high = 1.0;
    for (unsigned int iteration = 0; iteration < 48; ++iteration)
    {
      const double middle = 0.5 * (low + high);
      if (IsOnBurnedSide(function(inside + (outside - inside) * middle), shrinking))
      {
        low = middle;
      }
      else
      {
        high = middle;
      }
    }
    m_Boundary.PlaceNodeOnEdge(node, 0.5 * (low + high));
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedFromSpheres(const std::vector<PointType> & centres,
                                                   const std::vector<double> &    radii,
                                                   ModelIdentifier                model)
{
  VerifySeedBalls(centres, radii);
  if (m_Boundary.GetPropagationMode() == PropagationMode::Expand)
  {
    // The same burns and node positions as the implicit function below, from the balls' boxes only.
    SeedFromSpheres(centres, radii, std::vector<ModelIdentifier>(centres.size(), model));
    return;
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
TopologyAdaptiveModel<VDimension>::VerifySeedBalls(const std::vector<PointType> & centres,
                                                   const std::vector<double> &    radii) const
{
  if (centres.empty() || centres.size() != radii.size())
  {
    itkExceptionMacro("SeedFromSpheres needs one radius per centre and at least one centre");
  }
  const GridType & grid = m_Boundary.GetGrid();
  for (std::size_t i = 0; i < centres.size(); ++i)
  {
    if (!(radii[i] > 0.0) || !std::isfinite(radii[i]))
    {
      itkExceptionMacro("seed radius " << radii[i] << " must be positive");
    }
    const GridPointType g = grid.PhysicalToGrid(centres[i]);
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      if (!(g[axis] >= 0.0 && g[axis] <= static_cast<double>(grid.GetNumberOfVertices()[axis] - 1)))
      {
        itkExceptionMacro("seed centre " << centres[i] << " lies outside the grid's domain");
      }
    }
  }
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedFromSpheres(const std::vector<PointType> &       centres,
                                                   const std::vector<double> &          radii,
                                                   const std::vector<ModelIdentifier> & models)
{
  if (models.size() != centres.size())
  {
    itkExceptionMacro("SeedFromSpheres needs one model identifier per centre");
  }
  for (const ModelIdentifier model : models)
  {
    VerifySeedModel(model);
  }
  if (m_Boundary.GetPropagationMode() != PropagationMode::Expand)
  {
    itkExceptionMacro("several seed models need Expand mode");
  }
  VerifySeedBalls(centres, radii);
  const GridType &                            grid = m_Boundary.GetGrid();
  std::vector<typename BoundaryType::Burning> burns;
  std::vector<std::size_t>                    freeVerticesOfModel(MaximumModelIdentifier + 1, 0);
  for (std::size_t ball = 0; ball < centres.size(); ++ball)
  {
    // A ball is an axis-aligned ellipsoid in grid coordinates (the grid is a rotation and a scaling per axis).
    const GridPointType centre = grid.PhysicalToGrid(centres[ball]);
    GridIndexType       lower{}, upper{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      const double reach = radii[ball] / grid.GetCellSize()[axis];
      lower[axis] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(centre[axis] - reach)));
      upper[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(grid.GetNumberOfVertices()[axis]) - 1,
                                           static_cast<std::int64_t>(std::ceil(centre[axis] + reach)));
    }
    SimplicialGridDetail::ForEachIndexInBox<VDimension>(lower, upper, [&](const GridIndexType & vertex) {
      const VertexKey key = grid.VertexKeyOf(vertex);
      if (grid.GridToPhysical(GridType::ToGridPoint(vertex)).EuclideanDistanceTo(centres[ball]) < radii[ball] &&
          m_Boundary.CanBurn(vertex, key))
      {
        ++freeVerticesOfModel[models[ball]];
        burns.emplace_back(key, models[ball]);
      }
    });
  }
  for (const ModelIdentifier model : models)
  {
    if (freeVerticesOfModel[model] == 0)
    {
      itkExceptionMacro("the seed region of model " << int{ model }
                                                    << " contains no free grid vertex: make the seed larger than a "
                                                       "cell or the cell size smaller");
    }
  }
  // A vertex in two balls goes to the first; grid order keeps the rebuild independent of the order of the balls.
  std::stable_sort(
    burns.begin(), burns.end(), [](const auto & first, const auto & second) { return first.first < second.first; });
  burns.erase(std::unique(burns.begin(),
                          burns.end(),
                          [](const auto & first, const auto & second) { return first.first == second.first; }),
              burns.end());
  std::vector<ImplicitFunctionType> functionOfModel(MaximumModelIdentifier + 1);
  for (const ModelIdentifier model : models)
  {
    functionOfModel[model] = [&centres, &radii, &models, model](const PointType & point) {
      double value = std::numeric_limits<double>::infinity();
      for (std::size_t ball = 0; ball < centres.size(); ++ball)
      {
        if (models[ball] == model)
        {
          value = std::min(value, point.EuclideanDistanceTo(centres[ball]) - radii[ball]);
        }
      }
      return value;
    };
  }
  PlaceNodesOnZeroCrossingsOfTheirModel(
    m_Boundary.BurnAndRebuild(burns).newNodes,
    [&functionOfModel](ModelIdentifier model) -> const ImplicitFunctionType & { return functionOfModel[model]; });
  this->Modified();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedEnclosingDomain()
{
  if (m_Boundary.GetPropagationMode() != PropagationMode::Shrink)
  {
    itkExceptionMacro("SeedEnclosingDomain starts a Shrink-mode model");
  }
  // Only the border is outside; nodes start half a cell in from it.
  SeedFromImplicitFunction([](const PointType &) { return -1.0; }, 1);
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedFromVertexLabels(const LabelFunctionType & labelAtPoint)
{
  if (!m_Boundary.IsAllocated())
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
TopologyAdaptiveModel<VDimension>::AddVertexLabels(const LabelFunctionType & labelAtPoint)
{
  if (m_Boundary.GetPropagationMode() != PropagationMode::Expand)
  {
    itkExceptionMacro("vertex labels are added to Expand-mode models only");
  }
  return BurnLabelledVertices(labelAtPoint);
}

template <unsigned int VDimension>
std::size_t
TopologyAdaptiveModel<VDimension>::BurnLabelledVertices(const LabelFunctionType & labelAtPoint)
{
  const GridType &                            grid = m_Boundary.GetGrid();
  const bool                                  shrinking = m_Boundary.GetPropagationMode() == PropagationMode::Shrink;
  std::vector<typename BoundaryType::Burning> burns;
  for (VertexKey key = 0; key < grid.GetTotalNumberOfVertices(); ++key)
  {
    const GridIndexType   vertex = grid.VertexIndexOf(key);
    const ModelIdentifier label = labelAtPoint(grid.GridToPhysical(GridType::ToGridPoint(vertex)));
    if (label > MaximumModelIdentifier)
    {
      itkExceptionMacro("label " << int{ label } << " exceeds the largest model identifier "
                                 << int{ MaximumModelIdentifier });
    }
    // In Shrink mode the burned set is the outside of the labels, and the border.
    if (shrinking ? (label == 0 || grid.IsOnBorder(vertex)) : (label != 0 && m_Boundary.CanBurn(vertex, key)))
    {
      burns.emplace_back(key, shrinking ? ModelIdentifier{ 1 } : label);
    }
  }
  auto & nodes = m_Boundary.GetNodes();
  for (const NodeIdentifier id : m_Boundary.BurnAndRebuild(burns).newNodes)
  {
    if (nodes[id].alive)
    {
      m_Boundary.PlaceNodeOnEdge(nodes[id], 0.5);
    }
  }
  this->Modified();
  return burns.size();
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::SeedFromCoarserModel(const Self & coarse)
{
  if (!m_Boundary.IsAllocated() || m_Boundary.GetNumberOfBurnedVertices() != 0)
  {
    itkExceptionMacro("SeedFromCoarserModel needs a grid and an unseeded model");
  }
  using RefinementType = TopologyAdaptiveModelRefinement<VDimension>;
  if (coarse.GetPropagationMode() != GetPropagationMode() ||
      !RefinementType::RefinesGridOf(m_Boundary.GetGrid(), coarse.GetGrid()))
  {
    itkExceptionMacro("SeedFromCoarserModel needs a model of the same mode on a grid of twice the cell size with "
                      "the same origin and direction");
  }
  RefinementType(m_Boundary, coarse.m_Boundary, m_PreserveTopology).Run();
  this->Modified();
}

// ---------------------------------------------------------------------------------------------------------
// Evolution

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
  typename DeformationStepType::Settings settings;
  settings.timeStep = timeStep;
  settings.numberOfTimeSteps = numberOfTimeSteps;
  settings.freezingTemperature = m_FreezingTemperature;
  settings.freezingMotion = m_FreezingMotion;
  settings.preserveTopology = m_PreserveTopology;
  settings.contestedVerticesStayUnburned = m_ContestedVerticesStayUnburned;
  const DeformationStatistics statistics = m_Step.Run(velocity, settings);
  ++m_DeformationStepsDone;
  this->Modified();
  return statistics;
}

template <unsigned int VDimension>
void
TopologyAdaptiveModel<VDimension>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Grid:" << std::endl;
  m_Boundary.GetGrid().Print(os, indent.GetNextIndent());
  os << indent << "PropagationMode: " << m_Boundary.GetPropagationMode() << std::endl;
  os << indent << "FreezingTemperature: " << m_FreezingTemperature << std::endl;
  os << indent << "FreezingMotion: " << m_FreezingMotion << std::endl;
  os << indent << "EdgeMargin: " << m_Boundary.GetEdgeMargin() << std::endl;
  os << indent << "PreserveTopology: " << (m_PreserveTopology ? "On" : "Off") << std::endl;
  os << indent << "ContestedVerticesStayUnburned: " << (m_ContestedVerticesStayUnburned ? "On" : "Off") << std::endl;
  os << indent << "NumberOfBurnedVertices: " << m_Boundary.GetNumberOfBurnedVertices() << std::endl;
  os << indent << "FrozenVertices: " << m_Boundary.GetNumberOfFrozenVertices() << std::endl;
  os << indent << "Nodes: " << GetNumberOfNodes() << " (" << m_Boundary.GetNumberOfFreeNodeSlots() << " free slots)"
     << std::endl;
  os << indent << "Elements: " << GetNumberOfElements() << " (" << m_Boundary.GetNumberOfFreeElementSlots()
     << " free slots)" << std::endl;
  os << indent << "BoundarySimplices: " << m_Boundary.GetNumberOfBoundarySimplices() << std::endl;
  os << indent << "ActiveSimplices: " << GetNumberOfActiveSimplices() << std::endl;
  os << indent << "DeformationStepsDone: " << m_DeformationStepsDone << std::endl;
}

} // end namespace itk

#endif
