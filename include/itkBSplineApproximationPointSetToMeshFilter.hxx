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
  settings.controlPointSpacing = m_ControlPointSpacing;
  settings.refitControlPointSpacing = m_RefitControlPointSpacing;
  settings.smoothness = m_Smoothness;
  settings.maximumDepth = m_MaximumDepth;
  settings.minimumClusterPoints = m_MinimumClusterPoints;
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
  DecompositionType decomposition(InputPoints(), DecompositionSettings());
  try
  {
    decomposition.Run();
  }
  catch (const std::runtime_error & error)
  {
    itkExceptionMacro(<< error.what());
  }
  const auto       mesh = decomposition.GetMesh();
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
    typename OutputMeshType::CellAutoPointer copy;
    copy.TakeOwnership(new LineCell<typename OutputMeshType::CellType>);
    copy->SetPointId(0, cell.Value()->GetPointIds()[0]);
    copy->SetPointId(1, cell.Value()->GetPointIds()[1]);
    output->SetCell(cell.Index(), copy);
  }
  auto * tree = itkDynamicCastInDebugMode<BSplineElementTree *>(this->ProcessObject::GetOutput(1));
  tree->SetElements(decomposition.GetElements());
  m_UnitUsed = decomposition.GetUnit();
  m_ToleranceUsed = decomposition.GetTolerance();
  m_NumberOfObjects = decomposition.GetNumberOfObjects();
  m_NumberOfHoles = decomposition.GetNumberOfHoles();
  m_MeanDistance = decomposition.GetMeanDistance();
  m_MaximumDistance = decomposition.GetMaximumDistance();
  m_StageSeconds = decomposition.GetStageSeconds();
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
  os << indent << "UnitUsed: " << m_UnitUsed << std::endl;
  os << indent << "ToleranceUsed: " << m_ToleranceUsed << std::endl;
  os << indent << "NumberOfObjects: " << m_NumberOfObjects << std::endl;
  os << indent << "NumberOfHoles: " << m_NumberOfHoles << std::endl;
  os << indent << "MeanDistance: " << m_MeanDistance << std::endl;
  os << indent << "MaximumDistance: " << m_MaximumDistance << std::endl;
  os << indent << "StageSeconds: " << m_StageSeconds.size() << " stages" << std::endl;
}

} // namespace itk

#endif
