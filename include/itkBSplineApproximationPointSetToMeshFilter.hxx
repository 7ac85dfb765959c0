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
#ifndef itkBSplineApproximationPointSetToMeshFilter_hxx
#define itkBSplineApproximationPointSetToMeshFilter_hxx

#include "itkPointCloudNeighbourhood.h"
#include "itkTSurfacesMeshMeasures.h"
#include "itkTriangleCell.h"

#include <stdexcept>

namespace itk
{

template <typename TInputPointSet, typename TOutputMesh>
BSplineApproximationPointSetToMeshFilter<TInputPointSet, TOutputMesh>::BSplineApproximationPointSetToMeshFilter()
{
  this->SetNumberOfRequiredInputs(1);
  this->SetNumberOfRequiredOutputs(2);
  this->ProcessObject::SetNthOutput(1, this->MakeOutput(1));
}

template <typename TInputPointSet, typename TOutputMesh>
DataObject::Pointer
BSplineApproximationPointSetToMeshFilter<TInputPointSet, TOutputMesh>::MakeOutput(DataObjectPointerArraySizeType index)
{
  if (index == 1)
  {
    return BSplineElementTree::New().GetPointer();
  }
  return Superclass::MakeOutput(index);
}

template <typename TInputPointSet, typename TOutputMesh>
auto
BSplineApproximationPointSetToMeshFilter<TInputPointSet, TOutputMesh>::DecompositionSettings() const ->
  typename DecompositionType::Settings
{
  if (m_Unit < 0.0 || m_Tolerance < 0.0 || !(m_ControlPointSpacing > 0.0) || !(m_RefitControlPointSpacing > 0.0) ||
      m_Smoothness < 0.0)
  {
    itkExceptionMacro("Unit and Tolerance must be >= 0, the control-point spacings > 0 and Smoothness >= 0");
  }
  typename DecompositionType::Settings settings;
  settings.unit = m_Unit;
  settings.tolerance = m_Tolerance;
  settings.maximumDepth = m_MaximumDepth;
  settings.minimumClusterPoints = m_MinimumClusterPoints;
  if constexpr (Dimension == 2)
  {
    settings.controlPointSpacing = m_ControlPointSpacing;
    settings.refitControlPointSpacing = m_RefitControlPointSpacing;
    settings.smoothness = m_Smoothness;
  }
  else
  {
    if (m_Meridians < 4 || m_Rows < 4)
    {
      itkExceptionMacro("Meridians and Rows must be at least 4");
    }
    settings.meridians = m_Meridians;
    settings.rows = m_Rows;
    settings.connectingSurfaces = m_ConnectingSurfaces;
  }
  return settings;
}

template <typename TInputPointSet, typename TOutputMesh>
auto
BSplineApproximationPointSetToMeshFilter<TInputPointSet, TOutputMesh>::InputPoints() const
  -> std::vector<typename DecompositionType::PointType>
{
  const InputPointSetType * input = this->GetInput();
  if (input == nullptr || input->GetPoints() == nullptr)
  {
    itkExceptionMacro("no input points");
  }
  std::vector<typename DecompositionType::PointType> points;
  points.reserve(input->GetNumberOfPoints());
  for (auto point = input->GetPoints()->Begin(); point != input->GetPoints()->End(); ++point)
  {
    typename DecompositionType::PointType converted;
    for (unsigned int axis = 0; axis < Dimension; ++axis)
    {
      converted[axis] = static_cast<double>(point.Value()[axis]);
    }
    points.push_back(converted);
  }
  return points;
}

template <typename TInputPointSet, typename TOutputMesh>
void
BSplineApproximationPointSetToMeshFilter<TInputPointSet, TOutputMesh>::GenerateData()
{
  const auto        points = InputPoints();
  DecompositionType decomposition(points, DecompositionSettings());
  try
  {
    decomposition.Run();
  }
  catch (const std::runtime_error & error)
  {
    itkExceptionMacro(<< error.what());
  }
  const auto mesh = decomposition.GetMesh();
  CopyMesh(mesh.GetPointer());
  auto * tree = itkDynamicCastInDebugMode<BSplineElementTree *>(this->ProcessObject::GetOutput(1));
  tree->SetElements(decomposition.GetElements());
  m_UnitUsed = decomposition.GetUnit();
  m_ToleranceUsed = decomposition.GetTolerance();
  m_StageSeconds = decomposition.GetStageSeconds();
  if constexpr (Dimension == 2)
  {
    m_NumberOfObjects = decomposition.GetNumberOfObjects();
    m_NumberOfHoles = decomposition.GetNumberOfHoles();
    m_MeanDistance = decomposition.GetMeanDistance();
    m_MaximumDistance = decomposition.GetMaximumDistance();
    m_DataSpacing = m_UnitUsed;
  }
  else
  {
    m_DataSpacing = decomposition.GetSpacing();
    m_Junctions = decomposition.GetJunctions();
    m_JunctionsFallback = decomposition.GetJunctionsFallback();
    m_NumberOfConnectingSurfaces = decomposition.GetNumberOfConnectingSurfaces();
    m_NumberOfBoundarySnakes = decomposition.GetBoundaryCurves()[0];
    m_NumberOfBoundaryPolygons = decomposition.GetBoundaryCurves()[1];
    m_JunctionAngles = decomposition.GetJunctionAngles();
    MeasureSurface(mesh.GetPointer(), points);
  }
}

template <typename TInputPointSet, typename TOutputMesh>
void
BSplineApproximationPointSetToMeshFilter<TInputPointSet, TOutputMesh>::CopyMesh(const Mesh<double, Dimension> * mesh)
{
  OutputMeshType * output = this->GetOutput();
  output->Initialize();
  for (auto point = mesh->GetPoints()->Begin(); point != mesh->GetPoints()->End(); ++point)
  {
    typename OutputMeshType::PointType converted;
    for (unsigned int axis = 0; axis < Dimension; ++axis)
    {
      converted[axis] = static_cast<typename OutputMeshType::CoordRepType>(point.Value()[axis]);
    }
    output->SetPoint(point.Index(), converted);
  }
  for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
  {
    // 2D: line cells of the closed loops; 3D: triangles.
    typename OutputMeshType::CellAutoPointer copy;
    if constexpr (Dimension == 2)
    {
      copy.TakeOwnership(new LineCell<typename OutputMeshType::CellType>);
    }
    else
    {
      copy.TakeOwnership(new TriangleCell<typename OutputMeshType::CellType>);
    }
    for (unsigned int corner = 0; corner < Dimension; ++corner)
    {
      copy->SetPointId(corner, cell.Value()->GetPointIds()[corner]);
    }
    output->SetCell(cell.Index(), copy);
  }
}

template <typename TInputPointSet, typename TOutputMesh>
void
BSplineApproximationPointSetToMeshFilter<TInputPointSet, TOutputMesh>::MeasureSurface(
  const Mesh<double, Dimension> *               mesh,
  const std::vector<Point<double, Dimension>> & points)
{
  // The objects and the genus from the mesh's Euler characteristic; the distances from the data to the nearest
  // mesh vertex (the mesh's edges are at most a unit long, so this is within half a unit of the distance to it).
  const auto measures = TSurfacesMeshMeasures<Dimension>::Compute(mesh);
  m_NumberOfObjects = measures.components;
  m_NumberOfHoles = measures.holes;
  std::vector<Point<double, Dimension>> vertices;
  for (auto point = mesh->GetPoints()->Begin(); point != mesh->GetPoints()->End(); ++point)
  {
    vertices.push_back(point.Value());
  }
  const PointCloudNeighbourhood<Dimension> nearest(vertices, std::max(m_UnitUsed, 1e-9) * 2.0);
  double                                   sum = 0.0;
  m_MaximumDistance = 0.0;
  for (const auto & point : points)
  {
    double distance = 0.0;
    nearest.Nearest(point, distance);
    sum += distance;
    m_MaximumDistance = std::max(m_MaximumDistance, distance);
  }
  m_MeanDistance = points.empty() ? 0.0 : sum / static_cast<double>(points.size());
}

template <typename TInputPointSet, typename TOutputMesh>
void
BSplineApproximationPointSetToMeshFilter<TInputPointSet, TOutputMesh>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Unit: " << m_Unit << std::endl;
  os << indent << "Tolerance: " << m_Tolerance << std::endl;
  os << indent << "ControlPointSpacing: " << m_ControlPointSpacing << std::endl;
  os << indent << "RefitControlPointSpacing: " << m_RefitControlPointSpacing << std::endl;
  os << indent << "Smoothness: " << m_Smoothness << std::endl;
  os << indent << "MaximumDepth: " << m_MaximumDepth << std::endl;
  os << indent << "MinimumClusterPoints: " << m_MinimumClusterPoints << std::endl;
  os << indent << "Meridians: " << m_Meridians << std::endl;
  os << indent << "Rows: " << m_Rows << std::endl;
  os << indent << "UnitUsed: " << m_UnitUsed << std::endl;
  os << indent << "DataSpacing: " << m_DataSpacing << std::endl;
  os << indent << "ToleranceUsed: " << m_ToleranceUsed << std::endl;
  os << indent << "NumberOfObjects: " << m_NumberOfObjects << std::endl;
  os << indent << "NumberOfHoles: " << m_NumberOfHoles << std::endl;
  os << indent << "MeanDistance: " << m_MeanDistance << std::endl;
  os << indent << "MaximumDistance: " << m_MaximumDistance << std::endl;
  os << indent << "StageSeconds: " << m_StageSeconds.size() << " stages" << std::endl;
  os << indent << "ConnectingSurfaces: " << m_ConnectingSurfaces << std::endl;
  os << indent << "Junctions: " << m_Junctions << std::endl;
  os << indent << "JunctionsFallback: " << m_JunctionsFallback << std::endl;
  os << indent << "NumberOfConnectingSurfaces: " << m_NumberOfConnectingSurfaces << std::endl;
  os << indent << "NumberOfBoundarySnakes: " << m_NumberOfBoundarySnakes << std::endl;
  os << indent << "NumberOfBoundaryPolygons: " << m_NumberOfBoundaryPolygons << std::endl;
  os << indent << "JunctionAngles: " << m_JunctionAngles[0] << ", " << m_JunctionAngles[1] << std::endl;
}

} // namespace itk

#endif
