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
#ifndef itkTopologyAdaptiveModelQueries_hxx
#define itkTopologyAdaptiveModelQueries_hxx

#include <algorithm>

namespace itk
{

template <unsigned int VDimension>
auto
TopologyAdaptiveModelQueries<VDimension>::ModelAtPoint(const PointType & point) const -> ModelIdentifier
{
  if (!m_Boundary.IsAllocated())
  {
    return 0;
  }
  const GridType &                       grid = m_Boundary.GetGrid();
  const typename GridType::GridPointType gridPoint = grid.PhysicalToGrid(point);
  // Most points lie in a cube whose corners share one label, where no element can pass.
  ModelIdentifier uniformModel = 0;
  if (IsInUniformCube(gridPoint, uniformModel))
  {
    return uniformModel;
  }
  typename GridType::SimplexKey simplex = 0;
  if (!grid.LocateSimplex(gridPoint, simplex))
  {
    return 0;
  }
  const SimplexRecord * found = m_Boundary.FindSimplex(simplex);
  if (found == nullptr)
  {
    // Not a boundary simplex: all its vertices share one state.
    return GetVertexModel(grid.SimplexVerticesOf(simplex)[0]);
  }
  return m_Boundary.ModelOfLabel(BurningModelInSimplex(*found, Predicates::Snap(gridPoint)));
}

template <unsigned int VDimension>
bool
TopologyAdaptiveModelQueries<VDimension>::IsInUniformCube(const typename GridType::GridPointType & gridPoint,
                                                          ModelIdentifier &                        model) const
{
  const GridType & grid = m_Boundary.GetGrid();
  GridIndexType    corner{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    const auto last = static_cast<std::int64_t>(grid.GetNumberOfVertices()[axis]) - 1;
    if (!(gridPoint[axis] >= 0.0 && gridPoint[axis] <= static_cast<double>(last)))
    {
      model = 0; // outside the grid: no model
      return true;
    }
    corner[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(gridPoint[axis]), last - 1);
  }
  const auto & labels = m_Boundary.GetVertexLabels();
  const auto   cornerKey = grid.VertexKeyOf(corner);
  const auto   cornerLabel = labels[cornerKey];
  for (unsigned int mask = 1; mask < (1u << VDimension); ++mask)
  {
    if (labels[cornerKey + grid.VertexKeyOf(GridType::EdgeOffset(mask))] != cornerLabel)
    {
      return false;
    }
  }
  model = GetVertexModel(corner);
  return true;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelQueries<VDimension>::SnappedNodes(const Element & element) const
  -> std::array<FixedPointType, VDimension>
{
  const auto &                           nodes = m_Boundary.GetNodes();
  std::array<FixedPointType, VDimension> snapped{};
  for (unsigned int n = 0; n < VDimension; ++n)
  {
    snapped[n] = Predicates::Snap(nodes[element.nodes[n]].position);
  }
  return snapped;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelQueries<VDimension>::BurningModelInSimplex(const SimplexRecord &  record,
                                                                const FixedPointType & query) const -> ModelIdentifier
{
  // Is the point on the burned side of a model's piece? Elements of one model's piece are consecutive.
  const auto & elements = m_Boundary.GetElements();
  for (unsigned int e = 0; e < record.numberOfElements; ++e)
  {
    const Element & element = elements[record.elements[e]];
    bool            burnedSide;
    if constexpr (VDimension == 2)
    {
      const auto nodes = SnappedNodes(element);
      burnedSide = Predicates::PerturbedOrientation(nodes[0], nodes[1], query) > 0;
    }
    else
    {
      const bool quad = e + 1 < record.numberOfElements && elements[record.elements[e + 1]].model == element.model;
      if (quad)
      {
        burnedSide = IsOnBurnedSideOfQuad(element, elements[record.elements[e + 1]], query);
        ++e;
      }
      else
      {
        const auto nodes = SnappedNodes(element);
        burnedSide = Predicates::PerturbedOrientation(nodes[0], nodes[1], nodes[2], query) < 0;
      }
    }
    if (burnedSide)
    {
      return element.model;
    }
  }
  return 0;
}

template <unsigned int VDimension>
bool
TopologyAdaptiveModelQueries<VDimension>::IsOnBurnedSideOfQuad(const Element &        first,
                                                               const Element &        second,
                                                               const FixedPointType & query) const
{
  const auto   firstNodes = SnappedNodes(first);
  const auto   secondNodes = SnappedNodes(second);
  unsigned int apart = 0;
  while (std::find(first.nodes.begin(), first.nodes.end(), second.nodes[apart]) != first.nodes.end())
  {
    ++apart;
  }
  // The two triangles of a quadrilateral fold along their shared diagonal: the burned part of the simplex is
  // the union of their burned half-spaces when the fold is convex towards the unburned side, else their
  // intersection.
  const bool foldsOutward =
    Predicates::Orientation(firstNodes[0], firstNodes[1], firstNodes[2], secondNodes[apart]) > 0;
  const bool firstBurnedSide = Predicates::PerturbedOrientation(firstNodes[0], firstNodes[1], firstNodes[2], query) < 0;
  const bool secondBurnedSide =
    Predicates::PerturbedOrientation(secondNodes[0], secondNodes[1], secondNodes[2], query) < 0;
  return foldsOutward ? (firstBurnedSide || secondBurnedSide) : (firstBurnedSide && secondBurnedSide);
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelQueries<VDimension>::HalfLatticeLabel(const GridIndexType & halfIndex) const -> ModelIdentifier
{
  const GridType & grid = m_Boundary.GetGrid();
  const auto [lower, upper] = CoarseEdgeOf(halfIndex);
  const ModelIdentifier lowerLabel = m_Boundary.GetVertexLabel(grid.VertexKeyOf(lower));
  const ModelIdentifier upperLabel = m_Boundary.GetVertexLabel(grid.VertexKeyOf(upper));
  if (lowerLabel == upperLabel)
  {
    return lowerLabel; // a vertex, or the midpoint of an edge the model does not cross
  }
  // The midpoint of a crossed edge is burned when the node of the edge's burned end lies beyond it.
  const auto edge = grid.EdgeKeyOf(lower, upper);
  for (const bool fromLower : { true, false })
  {
    if ((fromLower ? lowerLabel : upperLabel) == 0)
    {
      continue;
    }
    const auto * found = m_Boundary.FindNode(edge, fromLower);
    if (found != nullptr && m_Boundary.ParameterAlongEdge(m_Boundary.GetNodes()[*found]) > 0.5)
    {
      return fromLower ? lowerLabel : upperLabel;
    }
  }
  return 0;
}

template <unsigned int VDimension>
auto
TopologyAdaptiveModelQueries<VDimension>::GetHalfLatticeModel(const GridIndexType & halfIndex) const -> ModelIdentifier
{
  const auto &  size = m_Boundary.GetGrid().GetNumberOfVertices();
  GridIndexType vertex{};
  bool          onVertex = true;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (halfIndex[axis] < 0 || (halfIndex[axis] + 1) / 2 >= static_cast<std::int64_t>(size[axis]))
    {
      return 0;
    }
    vertex[axis] = halfIndex[axis] / 2;
    onVertex = onVertex && halfIndex[axis] % 2 == 0;
  }
  // A vertex is one label lookup; only an edge midpoint needs the edge's ends and node.
  return onVertex ? GetVertexModel(vertex) : m_Boundary.ModelOfLabel(HalfLatticeLabel(halfIndex));
}

template <unsigned int VDimension>
bool
TopologyAdaptiveModelQueries<VDimension>::IsWholeVertexRowInGrid(const GridIndexType & halfIndex,
                                                                 const GridIndexType & halfStep,
                                                                 std::size_t           count,
                                                                 unsigned int &        rowAxis) const
{
  // The row runs along one axis in steps of whole vertices when exactly one step is nonzero and even; its two
  // ends, and so every point between, then lie in the grid when the ends do.
  const auto &  size = m_Boundary.GetGrid().GetNumberOfVertices();
  unsigned int  alongAxes = 0;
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
    const auto limit = static_cast<std::int64_t>(size[axis]);
    inside =
      inside && std::min(halfIndex[axis], last[axis]) >= 0 && (std::max(halfIndex[axis], last[axis]) + 1) / 2 < limit;
  }
  return alongAxes == 1 && halfStep[rowAxis] % 2 == 0 && inside;
}

template <unsigned int VDimension>
template <typename TPixel>
void
TopologyAdaptiveModelQueries<VDimension>::GetHalfLatticeModels(const GridIndexType & halfIndex,
                                                               const GridIndexType & halfStep,
                                                               std::size_t           count,
                                                               TPixel *              models) const
{
  if (count == 0)
  {
    return;
  }
  unsigned int rowAxis = 0;
  if (!IsWholeVertexRowInGrid(halfIndex, halfStep, count, rowAxis))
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
  const GridType & grid = m_Boundary.GetGrid();
  const auto &     labels = m_Boundary.GetVertexLabels();
  const auto [lower, upper] = CoarseEdgeOf(halfIndex);
  std::int64_t vertexStride = 1;
  for (unsigned int axis = 0; axis < rowAxis; ++axis)
  {
    vertexStride *= static_cast<std::int64_t>(grid.GetNumberOfVertices()[axis]);
  }
  // Keys, not pointers, step along the row: a row may run backwards, and its last step leaves the grid.
  const std::int64_t keyStep = (halfStep[rowAxis] / 2) * vertexStride;
  auto               lowerKey = static_cast<std::int64_t>(grid.VertexKeyOf(lower));
  auto               upperKey = static_cast<std::int64_t>(grid.VertexKeyOf(upper));
  GridIndexType      point = halfIndex;
  for (std::size_t i = 0; i < count; ++i, lowerKey += keyStep, upperKey += keyStep)
  {
    // Equal labels at both ends: a vertex, or an edge the model does not cross.
    const ModelIdentifier lowerLabel = labels[static_cast<std::size_t>(lowerKey)];
    const ModelIdentifier upperLabel = labels[static_cast<std::size_t>(upperKey)];
    const ModelIdentifier label = lowerLabel == upperLabel ? lowerLabel : HalfLatticeLabel(point);
    models[i] = static_cast<TPixel>(m_Boundary.ModelOfLabel(label));
    point[rowAxis] += halfStep[rowAxis];
  }
}

} // end namespace itk

#endif
