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
#ifndef itkTSurfaceSuperquadricCellFittingImageFilter_hxx
#define itkTSurfaceSuperquadricCellFittingImageFilter_hxx

#include "itkImageRegionIteratorWithIndex.h"

#include <algorithm>
#include <cmath>

namespace itk
{

template <typename TSpeedImage, typename TOutputImage>
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::TSurfaceSuperquadricCellFittingImageFilter()
{
  this->SetNumberOfRequiredOutputs(2);
  this->SetNthOutput(1, this->MakeOutput(1));
}

template <typename TSpeedImage, typename TOutputImage>
ProcessObject::DataObjectPointer
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::MakeOutput(
  ProcessObject::DataObjectPointerArraySizeType index)
{
  if (index == 1)
  {
    return CellListObjectType::New().GetPointer();
  }
  return Superclass::MakeOutput(index);
}

template <typename TSpeedImage, typename TOutputImage>
void
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::SetEdgeForceImage(
  const EdgeForceImageType * force)
{
  this->ProcessObject::SetInput("EdgeForce", const_cast<EdgeForceImageType *>(force));
}

template <typename TSpeedImage, typename TOutputImage>
auto
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::GetEdgeForceImage() const
  -> const EdgeForceImageType *
{
  return dynamic_cast<const EdgeForceImageType *>(this->ProcessObject::GetInput("EdgeForce"));
}

template <typename TSpeedImage, typename TOutputImage>
auto
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::GetCellsOutput() -> CellListObjectType *
{
  return static_cast<CellListObjectType *>(this->ProcessObject::GetOutput(1));
}

template <typename TSpeedImage, typename TOutputImage>
auto
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::GetCells() const -> const CellListType &
{
  return static_cast<const CellListObjectType *>(this->ProcessObject::GetOutput(1))->Get();
}

template <typename TSpeedImage, typename TOutputImage>
void
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  if (auto * speed = const_cast<SpeedImageType *>(this->GetInput()); speed != nullptr)
  {
    speed->SetRequestedRegionToLargestPossibleRegion();
  }
  if (auto * force = const_cast<EdgeForceImageType *>(GetEdgeForceImage()); force != nullptr)
  {
    force->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TSpeedImage, typename TOutputImage>
void
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::EnlargeOutputRequestedRegion(DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  if (auto * image = dynamic_cast<OutputImageType *>(output); image != nullptr)
  {
    image->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TSpeedImage, typename TOutputImage>
void
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::VerifyParameters() const
{
  if (m_Seeds.empty())
  {
    itkExceptionMacro("the cell fitting needs at least one seed point");
  }
  if (m_Seeds.size() > m_MaximumNumberOfCells)
  {
    itkExceptionMacro("there are " << m_Seeds.size() << " seeds but at most " << m_MaximumNumberOfCells
                                   << " cells (MaximumNumberOfCells)");
  }
  if (!(m_SeedRadius >= 0.0) || !std::isfinite(m_SeedRadius))
  {
    itkExceptionMacro("the seed radius must be a finite number >= 0, not " << m_SeedRadius);
  }
  if (!(m_BlendTightness > 0.0) || !std::isfinite(m_BlendTightness))
  {
    itkExceptionMacro("the blend tightness must be a finite number > 0, not " << m_BlendTightness);
  }
  if (m_MaximumIterations == 0)
  {
    itkExceptionMacro("the cell fitting needs at least one iteration");
  }
}

template <typename TSpeedImage, typename TOutputImage>
auto
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::MakeFitter() const ->
  typename FitterType::Pointer
{
  auto fitter = FitterType::New();
  fitter->SetSpeedImage(this->GetInput());
  fitter->SetEdgeForceImage(GetEdgeForceImage());
  fitter->SetInflationWeight(m_InflationWeight);
  fitter->SetEdgeWeight(m_EdgeWeight);
  fitter->SetMaximumIterations(m_MaximumIterations);
  fitter->SetGrowthIterations(m_GrowthIterations);
  fitter->SetFitSquareness(m_FitSquareness);
  fitter->SetFitTapering(m_FitTapering);
  fitter->SetFitBending(m_FitBending);
  return fitter;
}

template <typename TSpeedImage, typename TOutputImage>
auto
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::FitCells() -> CellListType
{
  const auto & spacing = this->GetInput()->GetSpacing();
  const double radius = m_SeedRadius > 0.0 ? m_SeedRadius : 3.0 * *std::min_element(spacing.Begin(), spacing.End());
  // Every cell is born before any grows, so that a seed inside another's final place is still honoured.
  CellListType seeds;
  for (const PointType & seed : m_Seeds)
  {
    typename CellType::VectorType centre;
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      centre[axis] = seed[axis];
    }
    seeds.push_back(CellType::Ball(centre, radius));
  }
  // The speed image is +1 over every part of the object, so each cell is fitted with the others' interiors
  // excluded (SuperquadricCellGrowth: two passes over the seeds, which undoes the first pass's advantage of the
  // earlier seeds); children grow only with GrowAndSplit.
  auto growth = SuperquadricCellGrowth<ImageDimension>::New();
  growth->SetFitter(MakeFitter());
  growth->SetBirthRadius(radius);
  growth->SetMaximumNumberOfCells(m_GrowAndSplit ? m_MaximumNumberOfCells : static_cast<unsigned int>(seeds.size()));
  growth->SetMaximumNeckRatio(m_MaximumNeckRatio);
  if (m_TestedIntensity.IsNotNull())
  {
    growth->GetModifiableFitter()->SetIntensityModel(m_TestedIntensity, m_GivenStatistics);
    growth->AdaptChildStatisticsOn();
  }
  growth->Grow(seeds);
  m_CellParents = growth->GetParents();
  m_CellStatistics =
    m_TestedIntensity.IsNotNull() ? growth->GetCellStatistics() : std::vector<typename FitterType::IntensityModel>{};
  return growth->GetCells();
}

template <typename TSpeedImage, typename TOutputImage>
void
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::RasterizeBlend(
  const SuperquadricCellBlend<ImageDimension> & blend,
  OutputImageType *                             output) const
{
  using RegionType = typename OutputImageType::RegionType;
  const RegionType whole = output->GetLargestPossibleRegion();
  output->FillBuffer(0);
  typename CellType::VectorType lowest, highest;
  blend.BoundingBox(lowest, highest);
  // The index box of the physical box: the continuous indices of its 2^D corners (the direction may be oblique).
  typename RegionType::IndexType first, last;
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    first[axis] = NumericTraits<IndexValueType>::max();
    last[axis] = NumericTraits<IndexValueType>::NonpositiveMin();
  }
  for (unsigned int corner = 0; corner < (1u << ImageDimension); ++corner)
  {
    PointType point;
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      point[axis] = ((corner >> axis) & 1u) ? highest[axis] : lowest[axis];
    }
    const auto index = output->template TransformPhysicalPointToContinuousIndex<double>(point);
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      const double clamped = std::min(std::max(index[axis], -1e9), 1e9);
      first[axis] = std::min(first[axis], static_cast<IndexValueType>(std::floor(clamped)));
      last[axis] = std::max(last[axis], static_cast<IndexValueType>(std::ceil(clamped)));
    }
  }
  RegionType box;
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    const IndexValueType begin = std::max(first[axis], whole.GetIndex(axis));
    const IndexValueType end =
      std::min(last[axis], whole.GetIndex(axis) + static_cast<IndexValueType>(whole.GetSize(axis)) - 1);
    if (end < begin)
    {
      return;
    }
    box.SetIndex(axis, begin);
    box.SetSize(axis, static_cast<SizeValueType>(end - begin + 1));
  }
  for (ImageRegionIteratorWithIndex<OutputImageType> it(output, box); !it.IsAtEnd(); ++it)
  {
    PointType point;
    output->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    typename CellType::VectorType at;
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      at[axis] = point[axis];
    }
    if (blend.IsInside(at))
    {
      it.Set(1);
    }
  }
}

template <typename TSpeedImage, typename TOutputImage>
void
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::GenerateData()
{
  VerifyParameters();
  this->AllocateOutputs();
  CellListType cells = FitCells();
  this->UpdateProgress(0.9f);
  RasterizeBlend(SuperquadricCellBlend<ImageDimension>(cells, m_BlendTightness), this->GetOutput());
  GetCellsOutput()->Set(std::move(cells));
  this->UpdateProgress(1.0f);
}

template <typename TSpeedImage, typename TOutputImage>
void
TSurfaceSuperquadricCellFittingImageFilter<TSpeedImage, TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Seeds: " << m_Seeds.size() << std::endl;
  for (const PointType & seed : m_Seeds)
  {
    os << indent.GetNextIndent() << seed << std::endl;
  }
  os << indent << "SeedRadius: " << m_SeedRadius << std::endl;
  os << indent << "MaximumNumberOfCells: " << m_MaximumNumberOfCells << std::endl;
  os << indent << "MaximumNeckRatio: " << m_MaximumNeckRatio << std::endl;
  os << indent << "TestedIntensity: " << m_TestedIntensity.GetPointer() << ", given mean " << m_GivenStatistics.mean
     << ", standard deviation " << m_GivenStatistics.standardDeviation << ", k " << m_GivenStatistics.k << std::endl;
  os << indent << "CellStatistics: " << m_CellStatistics.size() << std::endl;
  os << indent << "BlendTightness: " << m_BlendTightness << std::endl;
  os << indent << "InflationWeight: " << m_InflationWeight << std::endl;
  os << indent << "EdgeWeight: " << m_EdgeWeight << std::endl;
  os << indent << "MaximumIterations: " << m_MaximumIterations << std::endl;
  os << indent << "GrowthIterations: " << m_GrowthIterations << std::endl;
  os << indent << "FitSquareness: " << (m_FitSquareness ? "On" : "Off") << std::endl;
  os << indent << "FitTapering: " << (m_FitTapering ? "On" : "Off") << std::endl;
  os << indent << "FitBending: " << (m_FitBending ? "On" : "Off") << std::endl;
  os << indent << "GrowAndSplit: " << (m_GrowAndSplit ? "On" : "Off") << std::endl;
  os << indent << "CellParents: " << m_CellParents.size() << std::endl;
}

} // end namespace itk

#endif
