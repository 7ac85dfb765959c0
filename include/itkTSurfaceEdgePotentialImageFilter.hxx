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
#ifndef itkTSurfaceEdgePotentialImageFilter_hxx
#define itkTSurfaceEdgePotentialImageFilter_hxx

#include "itkTSurfacesWorkerTeam.h"
#include "itkTSurfacesSeparableGaussian.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

namespace itk
{

template <typename TInputImage, typename TOutputImage>
void
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  // The normalisation needs the maximum over the whole image.
  if (auto * input = const_cast<TInputImage *>(this->GetInput()))
  {
    input->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::EnlargeOutputRequestedRegion(DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  output->SetRequestedRegionToLargestPossibleRegion();
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::GenerateData()
{
  if (!TSurfaceParameters::Admits(TSurfaceParameters::Id::Sigma, m_Sigma))
  {
    itkExceptionMacro(<< TSurfaceParameters::OutOfRangeMessage(TSurfaceParameters::Id::Sigma, m_Sigma));
  }
  const TInputImage * input = this->GetInput();

  // Step 1: |grad(G_sigma * I)|^2 in physical units, and G_sigma * I as the third output. Its work images are
  // released on return, so that the force image and the next filters reuse their memory.
  double                               largestSquared = 0.0;
  typename PotentialImageType::Pointer potential = SquaredGradientMagnitude(input, largestSquared);
  // Step 2: P = -c |grad(G_sigma * I)|^2 with c = 1 / max |grad(G_sigma * I)|^2.
  m_LargestGradientMagnitude = std::sqrt(largestSquared);
  NormalizePotential(*potential, largestSquared);
  // Step 3: grad P in physical space.
  double                         largestForce = 0.0;
  typename TOutputImage::Pointer force = PotentialGradient(*input, *potential, largestForce);
  // Step 4: the force is -grad P, which points up the gradient magnitude, towards the edges; scaled so that
  // the largest force has unit magnitude.
  ScaleForce(*force, largestForce);
  this->GraftOutput(force);
  this->GetPotential()->Graft(potential);
  this->UpdateProgress(1.0f);
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::NormalizePotential(PotentialImageType & potential,
                                                                                double largestSquared) const
{
  float *           squared = potential.GetBufferPointer();
  const std::size_t count = potential.GetBufferedRegion().GetNumberOfPixels();
  const double      c = largestSquared > 0.0 ? 1.0 / largestSquared : 0.0;
  TSurfacesDetail::ForEachRange(count,
                                count >= TSurfacesDetail::MinimumVoxelsForThreads,
                                [squared, c](std::size_t, std::size_t first, std::size_t end) {
                                  for (std::size_t i = first; i < end; ++i)
                                  {
                                    squared[i] = static_cast<float>(-c * squared[i]);
                                  }
                                });
}

template <typename TInputImage, typename TOutputImage>
auto
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::PotentialGradient(const TInputImage &        input,
                                                                               const PotentialImageType & potential,
                                                                               double & largestForce) const ->
  typename TOutputImage::Pointer
{
  // Central differences along the index axes (the border voxel repeated), divided by the spacing and turned by
  // the direction.
  const auto & region = input.GetBufferedRegion();
  auto         force = TOutputImage::New();
  force->CopyInformation(&input);
  force->SetRegions(region);
  force->Allocate();
  const auto &                            size = region.GetSize();
  const auto &                            spacing = input.GetSpacing();
  const auto &                            direction = input.GetDirection();
  std::array<std::size_t, ImageDimension> strides{};
  std::size_t                             stride = 1;
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    strides[axis] = stride;
    stride *= size[axis];
  }
  const float *                       P = potential.GetBufferPointer();
  auto *                              gradient = force->GetBufferPointer();
  typename TInputImage::DirectionType identity;
  identity.SetIdentity();
  const bool turned = direction != identity;
  // Lines along axis 0 run on the threads; each keeps its own largest force.
  const std::size_t   count = region.GetNumberOfPixels();
  const std::size_t   lines = count / size[0];
  std::vector<double> largestOfLine(lines, 0.0);
  auto                differentiateLine = [&](SizeValueType line) {
    auto   index = TSurfacesDetail::LineStart<ImageDimension>(line, size);
    double largest = 0.0;
    for (std::size_t x = 0, i = line * size[0]; x < size[0]; ++x, ++i)
    {
      index[0] = x;
      std::array<double, ImageDimension> alongAxes{};
      for (unsigned int axis = 0; axis < ImageDimension; ++axis)
      {
        const std::size_t below = index[axis] > 0 ? i - strides[axis] : i;
        const std::size_t above = index[axis] + 1 < size[axis] ? i + strides[axis] : i;
        alongAxes[axis] = (P[above] - P[below]) / (2.0 * spacing[axis]);
      }
      largest = std::max(largest, PhysicalGradient(alongAxes, direction, turned, gradient[i]));
    }
    largestOfLine[line] = largest;
  };
  TSurfacesDetail::ForEachIndex(lines, count >= TSurfacesDetail::MinimumVoxelsForThreads, differentiateLine);
  largestForce = std::sqrt(*std::max_element(largestOfLine.begin(), largestOfLine.end()));
  return force;
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::ScaleForce(TOutputImage & force, double largestForce) const
{
  if (!(largestForce > 0.0))
  {
    return;
  }
  auto *            gradient = force.GetBufferPointer();
  const std::size_t count = force.GetBufferedRegion().GetNumberOfPixels();
  const auto        scale =
    static_cast<typename TOutputImage::PixelType::ValueType>(-(m_NormalizeForce ? 1.0 / largestForce : 1.0));
  TSurfacesDetail::ForEachRange(count,
                                count >= TSurfacesDetail::MinimumVoxelsForThreads,
                                [gradient, scale](std::size_t, std::size_t first, std::size_t end) {
                                  for (std::size_t i = first; i < end; ++i)
                                  {
                                    gradient[i] *= scale;
                                  }
                                });
}

template <typename TInputImage, typename TOutputImage>
auto
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::SquaredGradientMagnitude(const TInputImage * input,
                                                                                      double &            largest) ->
  typename PotentialImageType::Pointer
{
  // The derivative along axis a is the passes along axes 0 .. D-1 in order, the derivative kernel on axis a and
  // G_sigma on the others; the partial smoothings along axes below a are shared by the derivatives, and one more
  // pass of the last gives G_sigma * I itself (the third output): D(D+1)/2 + D passes, where the derivatives
  // alone took D^2 and a separate smoothing D more.
  using Gaussian = TSurfacesSeparableGaussian<ImageDimension>;
  const auto                                intensity = Gaussian::AsFloat(input);
  typename PotentialImageType::Pointer      potential = Gaussian::Like(input);
  float *                                   squared = potential->GetBufferPointer();
  const std::size_t                         count = input->GetBufferedRegion().GetNumberOfPixels();
  const bool                                onThreads = count >= TSurfacesDetail::MinimumVoxelsForThreads;
  const auto                                work = Gaussian::Like(input), spare = Gaussian::Like(input);
  typename PotentialImageType::ConstPointer smoothedBelow = intensity; // G_sigma along the axes below `axis`
  // The largest value is taken while the last axis's term is added: no pass of its own.
  std::vector<double> largestOfRange(TSurfacesDetail::RangesPerPass, 0.0);
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    const float * along = DerivativeFromPartialSmoothing(smoothedBelow, axis, work, spare)->GetBufferPointer();
    const bool    last = axis + 1 == ImageDimension;
    TSurfacesDetail::ForEachRange(
      count,
      onThreads,
      [squared, along, axis, last, &largestOfRange](std::size_t range, std::size_t first, std::size_t end) {
        double rangeLargest = 0.0;
        for (std::size_t i = first; i < end; ++i)
        {
          squared[i] = (axis == 0 ? 0.0f : squared[i]) + along[i] * along[i];
          if (last)
          {
            rangeLargest = std::max(rangeLargest, static_cast<double>(squared[i]));
          }
        }
        largestOfRange[range] = rangeLargest;
      });
    typename PotentialImageType::Pointer smoothedThrough = Gaussian::Like(input);
    Gaussian::ConvolveAxis(smoothedBelow, smoothedThrough, EffectiveSigma(), axis, false);
    smoothedBelow = smoothedThrough;
    this->UpdateProgress(0.6f * static_cast<float>(axis + 1) / ImageDimension);
  }
  this->GetSmoothed()->Graft(const_cast<PotentialImageType *>(smoothedBelow.GetPointer()));
  largest = *std::max_element(largestOfRange.begin(), largestOfRange.end());
  return potential;
}

template <typename TInputImage, typename TOutputImage>
auto
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::DerivativeFromPartialSmoothing(
  const PotentialImageType * smoothedBelow,
  unsigned int               axis,
  PotentialImageType *       work,
  PotentialImageType *       spare) const -> PotentialImageType *
{
  using Gaussian = TSurfacesSeparableGaussian<ImageDimension>;
  const double sigma = EffectiveSigma();
  Gaussian::ConvolveAxis(smoothedBelow, work, sigma, axis, true);
  PotentialImageType * from = work;
  PotentialImageType * to = spare;
  for (unsigned int above = axis + 1; above < ImageDimension; ++above)
  {
    Gaussian::ConvolveAxis(from, to, sigma, above, false);
    std::swap(from, to);
  }
  return from;
}

template <typename TInputImage, typename TOutputImage>
double
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::EffectiveSigma() const
{
  if (m_Sigma > 0.0)
  {
    return m_Sigma;
  }
  const auto spacing = this->GetInput()->GetSpacing();
  return *std::min_element(spacing.Begin(), spacing.End());
}

template <typename TInputImage, typename TOutputImage>
void
TSurfaceEdgePotentialImageFilter<TInputImage, TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Sigma: " << m_Sigma << std::endl;
  os << indent << "NormalizeForce: " << (m_NormalizeForce ? "On" : "Off") << std::endl;
  os << indent << "LargestGradientMagnitude: " << m_LargestGradientMagnitude << std::endl;
}

} // end namespace itk

#endif
