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
#ifndef itkTSurfaceClassicalModelMeshFilter_hxx
#define itkTSurfaceClassicalModelMeshFilter_hxx

#include "itkTSurfacesLinearStencil.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <utility>

namespace itk
{

template <typename TMesh, typename TSpeedImage, typename TForceImage>
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::TSurfaceClassicalModelMeshFilter()
{
  // Inputs 1 (speed) and 2 (edge force) are optional.
  this->SetNumberOfRequiredInputs(1);
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::SetSpeedImage(const SpeedImageType * speed)
{
  this->ProcessObject::SetNthInput(1, const_cast<SpeedImageType *>(speed));
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
auto
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::GetSpeedImage() const -> const SpeedImageType *
{
  return dynamic_cast<const SpeedImageType *>(this->ProcessObject::GetInput(1));
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::SetEdgeForceImage(const ForceImageType * force)
{
  this->ProcessObject::SetNthInput(2, const_cast<ForceImageType *>(force));
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
auto
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::GetEdgeForceImage() const -> const ForceImageType *
{
  return dynamic_cast<const ForceImageType *>(this->ProcessObject::GetInput(2));
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::SetEdgePotentialImage(
  const PotentialImageType * potential)
{
  this->ProcessObject::SetNthInput(3, const_cast<PotentialImageType *>(potential));
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
auto
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::GetEdgePotentialImage() const
  -> const PotentialImageType *
{
  return dynamic_cast<const PotentialImageType *>(this->ProcessObject::GetInput(3));
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::VerifyParameters() const
{
  using Id = TSurfaceParameters::Id;
  const std::pair<Id, double> values[] = {
    { Id::ClassicalTension, m_Tension },
    { Id::ClassicalRigidity, m_Rigidity },
    { Id::ClassicalEdgeWeight, m_EdgeWeight },
    { Id::ClassicalInflationWeight, m_InflationWeight },
    { Id::ClassicalRetreatFadingPower, m_RetreatFadingPower },
    { Id::ClassicalDamping, m_Damping },
    { Id::ClassicalTimeStep, m_TimeStep },
    { Id::ClassicalNumberOfTimeSteps, static_cast<double>(m_NumberOfTimeSteps) },
  };
  for (const auto & [id, value] : values)
  {
    if (!TSurfaceParameters::Admits(id, value))
    {
      itkExceptionMacro(<< TSurfaceParameters::OutOfRangeMessage(id, value));
    }
  }
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::GenerateData()
{
  VerifyParameters();
  const MeshType * input = this->GetInput();
  if (input == nullptr || input->GetNumberOfPoints() == 0 || input->GetNumberOfCells() == 0)
  {
    itkExceptionMacro("the classical model needs a closed mesh with points and cells");
  }
  std::vector<VectorType> positions(input->GetNumberOfPoints());
  for (auto it = input->GetPoints()->Begin(); it != input->GetPoints()->End(); ++it)
  {
    if (it.Index() >= positions.size())
    {
      itkExceptionMacro("the mesh's point identifiers must run from 0 to the number of points - 1");
    }
    positions[it.Index()] = it.Value().GetVectorFromOrigin();
  }
  Topology topology = ReadTopology(input);
  SetRestLengths(positions, topology);
  m_TimeStepUsed = m_TimeStep > 0.0 ? m_TimeStep : ChooseTimeStep(topology);
  for (unsigned int step = 0; step < m_NumberOfTimeSteps; ++step)
  {
    TimeStepOnce(positions, topology, m_TimeStepUsed);
    if (step % 16 == 0)
    {
      this->UpdateProgress(static_cast<float>(step) / static_cast<float>(m_NumberOfTimeSteps));
    }
  }
  MeshType * output = this->GetOutput();
  this->CopyInputMeshToOutputMeshCells();
  this->CopyInputMeshToOutputMeshCellData();
  this->CopyInputMeshToOutputMeshPointData();
  auto points = MeshType::PointsContainer::New();
  points->Reserve(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
  {
    typename MeshType::PointType point;
    for (unsigned int axis = 0; axis < Dimension; ++axis)
    {
      point[axis] = positions[i][axis];
    }
    points->SetElement(static_cast<PointIdentifier>(i), point);
  }
  output->SetPoints(points);
  this->UpdateProgress(1.0f);
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
auto
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::ReadTopology(const MeshType * mesh) const -> Topology
{
  Topology topology;
  if constexpr (Dimension == 2)
  {
    ReadLoops(mesh, topology);
  }
  else
  {
    ReadTriangles(mesh, topology);
  }
  ConnectEdges(mesh->GetNumberOfPoints(), topology);
  for (std::size_t point = 0; point < topology.Neighbours.size(); ++point)
  {
    if (topology.Neighbours[point].empty())
    {
      itkExceptionMacro("point " << point
                                 << " of the mesh belongs to no cell: the classical model needs every "
                                    "point on the closed curve or surface");
    }
  }
  return topology;
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::ReadLoops(const MeshType * mesh,
                                                                             Topology &       topology) const
{
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  const std::size_t     points = mesh->GetNumberOfPoints();
  topology.Next.assign(points, none);
  topology.Previous.assign(points, none);
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    const auto * cell = it.Value();
    if (cell == nullptr || cell->GetNumberOfPoints() != 2)
    {
      itkExceptionMacro("a 2D classical model is made of line cells (2 points); cell " << it.Index() << " is not one");
    }
    const auto from = static_cast<std::size_t>(cell->GetPointIds()[0]);
    const auto to = static_cast<std::size_t>(cell->GetPointIds()[1]);
    if (from >= points || to >= points || from == to || topology.Next[from] != none || topology.Previous[to] != none)
    {
      itkExceptionMacro("the line cells do not form closed loops (each point must start one cell and end one); "
                        "see cell "
                        << it.Index());
    }
    topology.Next[from] = to;
    topology.Previous[to] = from;
    topology.Edges.push_back({ std::min(from, to), std::max(from, to) });
  }
  for (std::size_t point = 0; point < points; ++point)
  {
    if ((topology.Next[point] == none) != (topology.Previous[point] == none))
    {
      itkExceptionMacro("the line cells do not form closed loops: point " << point << " ends an open curve");
    }
  }
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::ReadTriangles(const MeshType * mesh,
                                                                                 Topology &       topology) const
{
  const std::size_t                                       points = mesh->GetNumberOfPoints();
  std::map<std::pair<std::size_t, std::size_t>, unsigned> uses;
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    const auto * cell = it.Value();
    if (cell == nullptr || cell->GetNumberOfPoints() != 3)
    {
      itkExceptionMacro("a 3D classical model is made of triangles; cell " << it.Index() << " has "
                                                                           << cell->GetNumberOfPoints() << " points");
    }
    std::array<std::size_t, 3> corners{};
    for (unsigned int k = 0; k < 3; ++k)
    {
      corners[k] = static_cast<std::size_t>(cell->GetPointIds()[k]);
      if (corners[k] >= points)
      {
        itkExceptionMacro("cell " << it.Index() << " names point " << corners[k] << ", beyond the mesh's points");
      }
    }
    topology.Triangles.push_back(corners);
    for (unsigned int k = 0; k < 3; ++k)
    {
      const std::size_t a = corners[k], b = corners[(k + 1) % 3];
      ++uses[{ std::min(a, b), std::max(a, b) }];
    }
  }
  for (const auto & [edge, count] : uses)
  {
    if (count != 2)
    {
      itkExceptionMacro("the triangles do not form a closed surface: the edge ("
                        << edge.first << ", " << edge.second << ") lies in " << count << " triangles, not 2");
    }
    topology.Edges.push_back({ edge.first, edge.second });
  }
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::ConnectEdges(std::size_t points, Topology & topology)
{
  topology.Neighbours.assign(points, {});
  // Components by union-find over the edges.
  std::vector<std::size_t> parent(points);
  std::iota(parent.begin(), parent.end(), std::size_t{ 0 });
  auto root = [&parent](std::size_t point) {
    while (parent[point] != point)
    {
      parent[point] = parent[parent[point]];
      point = parent[point];
    }
    return point;
  };
  for (const auto & [a, b] : topology.Edges)
  {
    topology.Neighbours[a].push_back(b);
    topology.Neighbours[b].push_back(a);
    parent[root(a)] = root(b);
  }
  std::vector<std::size_t> numberOfRoot(points, std::numeric_limits<std::size_t>::max());
  std::size_t              components = 0;
  topology.Component.resize(points);
  for (std::size_t point = 0; point < points; ++point)
  {
    std::size_t & number = numberOfRoot[root(point)];
    if (number == std::numeric_limits<std::size_t>::max())
    {
      number = components++;
    }
    topology.Component[point] = number;
  }
  topology.RestLength.assign(components, 0.0);
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::SetRestLengths(
  const std::vector<VectorType> & positions,
  Topology &                      topology)
{
  std::vector<std::size_t> count(topology.RestLength.size(), 0);
  for (const auto & [a, b] : topology.Edges)
  {
    topology.RestLength[topology.Component[a]] += (positions[b] - positions[a]).GetNorm();
    ++count[topology.Component[a]];
  }
  for (std::size_t component = 0; component < count.size(); ++component)
  {
    topology.RestLength[component] /= static_cast<double>(std::max<std::size_t>(count[component], 1));
    if (!(topology.RestLength[component] > 0.0))
    {
      itkGenericExceptionMacro("TSurfaceClassicalModelMeshFilter: component "
                               << component << " has no length (all its points coincide)");
    }
  }
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
double
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::ChooseTimeStep(const Topology & topology) const
{
  std::size_t mostNeighbours = 0;
  for (const auto & neighbours : topology.Neighbours)
  {
    mostNeighbours = std::max(mostNeighbours, neighbours.size());
  }
  const double shortest = *std::min_element(topology.RestLength.begin(), topology.RestLength.end());
  const double stiffness = 2.0 * m_Tension * static_cast<double>(mostNeighbours) + 4.0 * m_Rigidity / shortest +
                           m_EdgeWeight * LargestForceDerivative();
  double step = stiffness > 0.0 ? 0.5 * 2.0 * m_Damping / stiffness : std::numeric_limits<double>::infinity();
  // F jumps between -1 and +1 at the object's boundary, where a node then chatters by q dt / gamma per step: at
  // most a tenth of the shortest rest length.
  if (GetSpeedImage() != nullptr && m_InflationWeight > 0.0)
  {
    step = std::min(step, 0.1 * shortest * m_Damping / m_InflationWeight);
  }
  // Nothing acts (all weights 0): any step leaves the nodes in place.
  return std::isfinite(step) ? step : 1.0;
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
double
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::LargestForceDerivative() const
{
  const ForceImageType * force = GetEdgeForceImage();
  if (force == nullptr)
  {
    return 0.0;
  }
  // Forward differences along each axis, per physical length: the largest is a bound, up to sqrt(D), of the
  // spectral norm of the force's Jacobian, the stiffness the edge force adds.
  const auto   region = force->GetBufferedRegion();
  const auto * pixels = force->GetBufferPointer();
  double       largest = 0.0;
  std::size_t  stride = 1;
  for (unsigned int axis = 0; axis < Dimension; ++axis)
  {
    const std::size_t length = region.GetSize(axis);
    const double      spacing = force->GetSpacing()[axis];
    for (std::size_t i = 0; i < region.GetNumberOfPixels(); ++i)
    {
      if ((i / stride) % length + 1 < length)
      {
        largest = std::max(largest, static_cast<double>((pixels[i + stride] - pixels[i]).GetNorm()) / spacing);
      }
    }
    stride *= length;
  }
  return std::sqrt(static_cast<double>(Dimension)) * largest;
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
auto
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::Normals(const std::vector<VectorType> & positions,
                                                                           const Topology & topology) const
  -> std::vector<VectorType>
{
  std::vector<VectorType> normals(positions.size(), VectorType(0.0));
  if constexpr (Dimension == 2)
  {
    for (std::size_t point = 0; point < positions.size(); ++point)
    {
      // Counter-clockwise around the inside: the outward normal is the chord turned clockwise.
      const VectorType chord = positions[topology.Next[point]] - positions[topology.Previous[point]];
      normals[point][0] = chord[1];
      normals[point][1] = -chord[0];
    }
  }
  else
  {
    for (const auto & triangle : topology.Triangles)
    {
      const VectorType u = positions[triangle[1]] - positions[triangle[0]];
      const VectorType v = positions[triangle[2]] - positions[triangle[0]];
      // Twice the area times the unit normal: the mean below is weighted by area.
      const VectorType cross = CrossProduct(u, v);
      for (const std::size_t corner : triangle)
      {
        normals[corner] += cross;
      }
    }
  }
  for (VectorType & normal : normals)
  {
    const double length = normal.GetNorm();
    normal = length > 0.0 ? normal / length : VectorType(0.0);
  }
  return normals;
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
auto
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::InternalForces(
  const std::vector<VectorType> & positions,
  const Topology &                topology) const -> std::vector<VectorType>
{
  std::vector<VectorType> forces(positions.size(), VectorType(0.0));
  for (const auto & [a, b] : topology.Edges)
  {
    const VectorType r = positions[b] - positions[a];
    const double     length = r.GetNorm();
    if (length > 0.0)
    {
      const VectorType pull = (m_Tension * (length - topology.RestLength[topology.Component[a]]) / length) * r;
      forces[a] += pull;
      forces[b] -= pull;
    }
  }
  if (m_Rigidity > 0.0)
  {
    for (std::size_t point = 0; point < positions.size(); ++point)
    {
      const auto & neighbours = topology.Neighbours[point];
      VectorType   centroid(0.0);
      for (const std::size_t neighbour : neighbours)
      {
        centroid += positions[neighbour];
      }
      centroid /= static_cast<double>(neighbours.size());
      const VectorType displacement =
        (m_Rigidity / topology.RestLength[topology.Component[point]]) * (positions[point] - centroid);
      forces[point] -= displacement;
      const VectorType share = displacement / static_cast<double>(neighbours.size());
      for (const std::size_t neighbour : neighbours)
      {
        forces[neighbour] += share;
      }
    }
  }
  return forces;
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::AddImageForces(
  const std::vector<VectorType> & positions,
  const Topology &                topology,
  std::vector<VectorType> &       forces) const
{
  const SpeedImageType *     speed = m_InflationWeight > 0.0 ? GetSpeedImage() : nullptr;
  const ForceImageType *     force = m_EdgeWeight > 0.0 ? GetEdgeForceImage() : nullptr;
  const PotentialImageType * potential = GetEdgePotentialImage();
  if (speed == nullptr && force == nullptr)
  {
    return;
  }
  const std::vector<VectorType> normals = Normals(positions, topology);
  using Stencil = TSurfacesLinearStencil<Dimension>;
  // The images may lie on different grids: one stencil each.
  std::optional<Stencil> onSpeed, onForce, onPotential;
  if (speed != nullptr)
  {
    onSpeed.emplace(speed);
  }
  if (force != nullptr)
  {
    onForce.emplace(force);
  }
  if (speed != nullptr && potential != nullptr)
  {
    onPotential.emplace(potential);
  }
  for (std::size_t point = 0; point < positions.size(); ++point)
  {
    typename Stencil::PointType at;
    for (unsigned int axis = 0; axis < Dimension; ++axis)
    {
      at[axis] = positions[point][axis];
    }
    double push = 0.0;
    if (onSpeed)
    {
      // Beyond the image there is no object: the node is pushed back.
      double value = onSpeed->Locate(at) ? onSpeed->Scalar(speed->GetBufferPointer()) : -1.0;
      if (value < 0.0 && onPotential && onPotential->Locate(at))
      {
        value *= TSurfaceForceSource<Dimension>::RetreatFading(onPotential->Scalar(potential->GetBufferPointer()),
                                                               m_RetreatFadingPower);
      }
      push += m_InflationWeight * value;
    }
    if (onForce && onForce->Locate(at))
    {
      push += m_EdgeWeight * (onForce->template Vector<VectorType>(force->GetBufferPointer()) * normals[point]);
    }
    forces[point] += push * normals[point];
  }
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::TimeStepOnce(std::vector<VectorType> & positions,
                                                                                const Topology &          topology,
                                                                                double timeStep) const
{
  std::vector<VectorType> forces = InternalForces(positions, topology);
  AddImageForces(positions, topology, forces);
  const double rate = timeStep / m_Damping;
  for (std::size_t point = 0; point < positions.size(); ++point)
  {
    positions[point] += rate * forces[point];
  }
}

template <typename TMesh, typename TSpeedImage, typename TForceImage>
void
TSurfaceClassicalModelMeshFilter<TMesh, TSpeedImage, TForceImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Tension: " << m_Tension << std::endl;
  os << indent << "Rigidity: " << m_Rigidity << std::endl;
  os << indent << "EdgeWeight: " << m_EdgeWeight << std::endl;
  os << indent << "InflationWeight: " << m_InflationWeight << std::endl;
  os << indent << "RetreatFadingPower: " << m_RetreatFadingPower << std::endl;
  os << indent << "Damping: " << m_Damping << std::endl;
  os << indent << "TimeStep: " << m_TimeStep << std::endl;
  os << indent << "NumberOfTimeSteps: " << m_NumberOfTimeSteps << std::endl;
  os << indent << "TimeStepUsed: " << m_TimeStepUsed << std::endl;
}

} // end namespace itk

#endif
