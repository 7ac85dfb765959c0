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
#ifndef itkTSurfaceInflationSpeedImageFilter_hxx
#define itkTSurfaceInflationSpeedImageFilter_hxx

#include "itkImageRegionConstIterator.h"
#include "itkTSurfacesLocalIntensityStatistics.h"
#include "itkTSurfacesSeparableGaussian.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace itk
{

template <typename TInputImage, typename TOutputImage>
void
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::EstimateStatistics(const InputImageType * image,
                                                                                 const MaskImageType *  mask)
{
  EstimateStatisticsFrom(image, mask);
}

template <typename TInputImage, typename TOutputImage>
template <typename TImage>
void
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::EstimateStatisticsFrom(const TImage *        image,
                                                                                     const MaskImageType * mask)
{
  if (image == nullptr || mask == nullptr)
  {
    itkExceptionMacro("EstimateStatistics needs an image and a mask");
  }
  if (image->GetLargestPossibleRegion() != mask->GetLargestPossibleRegion())
  {
    itkExceptionMacro("the statistics mask must have the image's size");
  }
  double                                  sum = 0.0, sumOfSquares = 0.0;
  std::size_t                             count = 0;
  ImageRegionConstIterator<TImage>        pixel(image, image->GetLargestPossibleRegion());
  ImageRegionConstIterator<MaskImageType> inside(mask, mask->GetLargestPossibleRegion());
  for (; !pixel.IsAtEnd(); ++pixel, ++inside)
  {
    if (inside.Get() != 0)
    {
      const double value = static_cast<double>(pixel.Get());
      sum += value;
      sumOfSquares += value * value;
      ++count;
    }
  }
  if (count == 0)
  {
    itkExceptionMacro("the seed region covers no pixel: cannot estimate the intensity statistics");
  }
  m_Mean = sum / static_cast<double>(count);
  const double variance = count > 1 ? (sumOfSquares - sum * m_Mean) / static_cast<double>(count - 1) : 0.0;
  // A flat seed region would give sigma = 0 and reject all noise: keep a floor of 1% of the mean's size.
  m_StandardDeviation = std::max(std::sqrt(std::max(variance, 0.0)), 0.01 * std::max(1.0, std::abs(m_Mean)));
  m_IntensityModel = IntensityModel::Statistics;
  this->Modified();
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  // The smoothing and the local statistics read the whole image; without them the test is pixel by pixel.
  if (auto * input = const_cast<TInputImage *>(this->GetInput());
      input != nullptr && (m_SmoothingSigma > 0.0 || m_AdaptiveStatisticsRadius > 0.0))
  {
    input->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::GenerateData()
{
  this->AllocateOutputs();
  const auto tested = PrepareTestedImage();
  EstimateLocalStatistics(tested);
  ApplyIntensityTest(tested, this->GetOutput());
  m_TestedImage = m_KeepTestedImage ? tested : nullptr;
  this->UpdateProgress(1.0f);
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::VerifyParameters() const
{
  using Id = TSurfaceParameters::Id;
  // The statistics model's parameters are checked only when that model is used.
  const bool                  statistics = m_IntensityModel == IntensityModel::Statistics;
  const std::pair<Id, double> values[] = {
    { Id::Mean, m_Mean },
    { Id::StandardDeviation, statistics ? m_StandardDeviation : TSurfaceParameters::Default(Id::StandardDeviation) },
    { Id::K, statistics ? m_K : TSurfaceParameters::Default(Id::K) },
    { Id::Threshold, m_Threshold },
    { Id::SmoothingSigma, m_SmoothingSigma },
    { Id::SmoothWidth, m_SmoothWidth },
    { Id::AdaptiveStatisticsRadius, m_AdaptiveStatisticsRadius },
  };
  for (const auto & [id, value] : values)
  {
    if (!TSurfaceParameters::Admits(id, value))
    {
      itkExceptionMacro(<< TSurfaceParameters::OutOfRangeMessage(id, value));
    }
  }
  if (!statistics && m_AdaptiveStatisticsRadius > 0.0)
  {
    itkExceptionMacro("AdaptiveStatisticsRadius re-estimates mu and sigma: it needs the Statistics intensity model");
  }
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::EstimateLocalStatistics(const FloatImageType * tested)
{
  m_LocalMean = nullptr;
  m_LocalStandardDeviation = nullptr;
  m_AdaptiveStatisticsRounds = 0;
  if (m_AdaptiveStatisticsRadius <= 0.0)
  {
    return;
  }
  const auto local = TSurfacesLocalIntensityStatistics<ImageDimension>::Estimate(
    tested, m_Mean, m_StandardDeviation, m_K, m_AdaptiveStatisticsRadius);
  m_LocalMean = local.Mean;
  m_LocalStandardDeviation = local.StandardDeviation;
  m_AdaptiveStatisticsRounds = local.Rounds;
}

template <typename TInputImage, typename TOutputImage>
auto
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::PrepareTestedImage() const ->
  typename Image<float, ImageDimension>::ConstPointer
{
  using Gaussian = TSurfacesSeparableGaussian<ImageDimension>;
  VerifyParameters();
  const auto intensity = Gaussian::AsFloat(this->GetInput());
  if (m_SmoothingSigma > 0.0)
  {
    return Gaussian::Smooth(intensity, m_SmoothingSigma).GetPointer();
  }
  return intensity;
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::ApplyIntensityTest(
  const Image<float, ImageDimension> * tested,
  TOutputImage *                       output) const
{
  using OutputPixelType = typename TOutputImage::PixelType;
  const OutputImageRegionType region = output->GetRequestedRegion();
  const SizeValueType         lineLength = region.GetSize(0);
  const SizeValueType         lines = region.GetNumberOfPixels() / std::max<SizeValueType>(lineLength, 1);
  const float *               from = tested->GetBufferPointer();
  OutputPixelType *           to = output->GetBufferPointer();
  // The local statistics share the tested image's buffer layout (null without them).
  const float * localMean = m_LocalMean ? m_LocalMean->GetBufferPointer() : nullptr;
  const float * localDeviation = m_LocalStandardDeviation ? m_LocalStandardDeviation->GetBufferPointer() : nullptr;
  auto          testLine = [&](std::size_t line) {
    // The index of the line's first pixel, axis 0 at the region's start.
    typename OutputImageRegionType::IndexType index = region.GetIndex();
    const auto within = TSurfacesDetail::LineStart<ImageDimension>(line, region.GetSize());
    for (unsigned int axis = 1; axis < ImageDimension; ++axis)
    {
      index[axis] += static_cast<IndexValueType>(within[axis]);
    }
    const auto        testedOffset = tested->ComputeOffset(index);
    const float *     in = from + testedOffset;
    OutputPixelType * out = to + output->ComputeOffset(index);
    for (SizeValueType x = 0; x < lineLength; ++x)
    {
      const double margin = localMean == nullptr ? SignedMargin(static_cast<double>(in[x]))
                                                          : SignedMargin(static_cast<double>(in[x]),
                                                                static_cast<double>(localMean[testedOffset + x]),
                                                                static_cast<double>(localDeviation[testedOffset + x]));
      out[x] = static_cast<OutputPixelType>(SpeedOfMargin(margin, m_SmoothWidth));
    }
  };
  TSurfacesDetail::ForEachIndex(
    lines, region.GetNumberOfPixels() >= TSurfacesDetail::MinimumVoxelsForThreads, testLine);
}

template <typename TInputImage, typename TOutputImage>
double
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::SignedMargin(double intensity) const
{
  if (m_IntensityModel == IntensityModel::Threshold)
  {
    return intensity - m_Threshold;
  }
  return m_K * m_StandardDeviation - std::abs(intensity - m_Mean);
}

template <typename TInputImage, typename TOutputImage>
double
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::SignedMargin(double intensity,
                                                                           double mean,
                                                                           double standardDeviation) const
{
  return m_K * standardDeviation - std::abs(intensity - mean);
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceInflationSpeedImageFilter<TInputImage, TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "IntensityModel: " << m_IntensityModel << std::endl;
  os << indent << "Mean: " << m_Mean << std::endl;
  os << indent << "StandardDeviation: " << m_StandardDeviation << std::endl;
  os << indent << "K: " << m_K << std::endl;
  os << indent << "Threshold: " << m_Threshold << std::endl;
  os << indent << "SmoothWidth: " << m_SmoothWidth << std::endl;
  os << indent << "SmoothingSigma: " << m_SmoothingSigma << std::endl;
  os << indent << "AdaptiveStatisticsRadius: " << m_AdaptiveStatisticsRadius << std::endl;
  os << indent << "LocalMean: " << m_LocalMean.GetPointer() << std::endl;
  os << indent << "KeepTestedImage: " << m_KeepTestedImage << ", TestedImage: " << m_TestedImage.GetPointer()
     << std::endl;
  os << indent << "LocalStandardDeviation: " << m_LocalStandardDeviation.GetPointer() << std::endl;
  os << indent << "AdaptiveStatisticsRounds: " << m_AdaptiveStatisticsRounds << std::endl;
}

} // end namespace itk

#endif
