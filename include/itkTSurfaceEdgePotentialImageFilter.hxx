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

#include "itkGradientImageFilter.h"
#include "itkGradientMagnitudeRecursiveGaussianImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkProgressAccumulator.h"

#include <cmath>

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
  if (!(m_Sigma > 0.0) || !std::isfinite(m_Sigma))
  {
    itkExceptionMacro("Sigma must be positive, got " << m_Sigma);
  }
  auto progress = ProgressAccumulator::New();
  progress->SetMiniPipelineFilter(this);

  // Step 1: |grad(G_sigma * I)| in physical units.
  using MagnitudeFilterType = GradientMagnitudeRecursiveGaussianImageFilter<TInputImage, PotentialImageType>;
  auto magnitude = MagnitudeFilterType::New();
  magnitude->SetInput(this->GetInput());
  magnitude->SetSigma(m_Sigma);
  progress->RegisterInternalFilter(magnitude, 0.6f);
  magnitude->Update();

  // Step 2: P = -c |grad(G_sigma * I)|^2 with c = 1 / max |grad(G_sigma * I)|^2.
  typename PotentialImageType::Pointer potential = magnitude->GetOutput();
  potential->DisconnectPipeline();
  double largest = 0.0;
  for (ImageRegionConstIterator<PotentialImageType> it(potential, potential->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    largest = std::max(largest, static_cast<double>(it.Get()));
  }
  m_LargestGradientMagnitude = largest;
  const double c = largest > 0.0 ? 1.0 / (largest * largest) : 0.0;
  for (ImageRegionIterator<PotentialImageType> it(potential, potential->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const double g = it.Get();
    it.Set(static_cast<float>(-c * g * g));
  }

  // Step 3: grad P in physical space (spacing and direction honoured).
  using GradientFilterType = GradientImageFilter<PotentialImageType, float, float, TOutputImage>;
  auto gradient = GradientFilterType::New();
  gradient->SetInput(potential);
  gradient->SetUseImageSpacing(true);
  gradient->SetUseImageDirection(true);
  progress->RegisterInternalFilter(gradient, 0.3f);
  gradient->Update();
  typename TOutputImage::Pointer force = gradient->GetOutput();

  // Step 4: the force is -grad P, which points up the gradient magnitude, towards the edges; scaled so that
  // the largest force has unit magnitude.
  {
    double largestForce = 0.0;
    for (ImageRegionConstIterator<TOutputImage> it(force, force->GetBufferedRegion()); !it.IsAtEnd(); ++it)
    {
      largestForce = std::max(largestForce, static_cast<double>(it.Get().GetNorm()));
    }
    if (largestForce > 0.0)
    {
      const double magnitude = m_NormalizeForce ? 1.0 / largestForce : 1.0;
      const auto   scale = static_cast<typename TOutputImage::PixelType::ValueType>(-magnitude);
      for (ImageRegionIterator<TOutputImage> it(force, force->GetBufferedRegion()); !it.IsAtEnd(); ++it)
      {
        it.Set(it.Get() * scale);
      }
    }
  }
  this->GraftOutput(force);
  this->GetPotential()->Graft(potential);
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
