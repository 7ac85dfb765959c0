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
#ifndef itkPhantomImageSource_hxx
#define itkPhantomImageSource_hxx

#include "itkPhantomImageSource.h"
#include "itkDiscreteGaussianImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkNumericTraits.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace itk
{

template <typename TOutputImage>
PhantomImageSource<TOutputImage>::PhantomImageSource()
{
  m_Size.Fill(64);
  m_Spacing.Fill(1.0);
  m_Origin.Fill(0.0);
  m_Direction.SetIdentity();

  // Output 0 was made by ImageSource's constructor; the mask is the second, of another type.
  this->SetNumberOfRequiredOutputs(2);
  this->SetNthOutput(1, this->MakeOutput(1));
}


template <typename TOutputImage>
ProcessObject::DataObjectPointer
PhantomImageSource<TOutputImage>::MakeOutput(ProcessObject::DataObjectPointerArraySizeType index)
{
  if (index == 1)
  {
    return MaskImageType::New().GetPointer();
  }
  return Superclass::MakeOutput(index);
}


template <typename TOutputImage>
auto
PhantomImageSource<TOutputImage>::GetMask() -> MaskImageType *
{
  return itkDynamicCastInDebugMode<MaskImageType *>(this->ProcessObject::GetOutput(1));
}


template <typename TOutputImage>
void
PhantomImageSource<TOutputImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();

  if (m_Shape.IsNull())
  {
    itkExceptionMacro(<< "No Shape is set: call SetShape() with a PhantomShape before Update()");
  }
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    if (m_Size[axis] == 0)
    {
      itkExceptionMacro(<< "Size must be positive on every axis, got " << m_Size);
    }
    if (!(m_Spacing[axis] > 0.0))
    {
      itkExceptionMacro(<< "Spacing must be positive on every axis, got " << m_Spacing);
    }
  }
  // The blur is isotropic in physical space only if the image axes are orthonormal.
  const auto product = m_Direction.GetTranspose() * m_Direction.GetVnlMatrix();
  for (unsigned int row = 0; row < ImageDimension; ++row)
  {
    for (unsigned int column = 0; column < ImageDimension; ++column)
    {
      const double expected = (row == column) ? 1.0 : 0.0;
      if (std::abs(product(row, column) - expected) > 1e-6)
      {
        itkExceptionMacro(<< "Direction must be an orthonormal matrix, got" << std::endl << m_Direction);
      }
    }
  }
  if (!(m_BlurSigma >= 0.0))
  {
    itkExceptionMacro(<< "BlurSigma must be >= 0, got " << m_BlurSigma);
  }
  if (!(m_NoiseStandardDeviation >= 0.0))
  {
    itkExceptionMacro(<< "NoiseStandardDeviation must be >= 0, got " << m_NoiseStandardDeviation);
  }
}


template <typename TOutputImage>
void
PhantomImageSource<TOutputImage>::GenerateOutputInformation()
{
  // There are no inputs to copy from: both outputs take the geometry set on this source.
  const RegionType largestRegion(m_Size);
  for (unsigned int index = 0; index < this->GetNumberOfIndexedOutputs(); ++index)
  {
    auto * output = dynamic_cast<ImageBase<ImageDimension> *>(this->ProcessObject::GetOutput(index));
    if (output != nullptr)
    {
      output->SetLargestPossibleRegion(largestRegion);
      output->SetSpacing(m_Spacing);
      output->SetOrigin(m_Origin);
      output->SetDirection(m_Direction);
    }
  }
}


template <typename TOutputImage>
void
PhantomImageSource<TOutputImage>::EnlargeOutputRequestedRegion(DataObject * itkNotUsed(output))
{
  for (unsigned int index = 0; index < this->GetNumberOfIndexedOutputs(); ++index)
  {
    DataObject * output = this->ProcessObject::GetOutput(index);
    if (output != nullptr)
    {
      output->SetRequestedRegionToLargestPossibleRegion();
    }
  }
}


template <typename TOutputImage>
void
PhantomImageSource<TOutputImage>::GenerateData()
{
  this->AllocateOutputs();

  MaskImageType * mask = this->GetMask();
  this->RasterizeMask(mask);

  typename RealImageType::Pointer intensities = this->MakeCleanIntensities(mask);
  if (m_BlurSigma > 0.0)
  {
    intensities = this->Blur(intensities);
  }
  this->WriteOutputWithNoise(intensities, this->GetOutput());
}


template <typename TOutputImage>
void
PhantomImageSource<TOutputImage>::RasterizeMask(MaskImageType * mask)
{
  const ShapeType * shape = m_Shape.GetPointer();
  const auto        classifyRegion = [mask, shape](const RegionType & region) {
    for (ImageRegionIteratorWithIndex<MaskImageType> it(mask, region); !it.IsAtEnd(); ++it)
    {
      typename MaskImageType::PointType center;
      mask->TransformIndexToPhysicalPoint(it.GetIndex(), center);
      it.Set(shape->IsInside(center) ? MaskPixelType{ 1 } : MaskPixelType{ 0 });
    }
  };
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  this->GetMultiThreader()->template ParallelizeImageRegion<ImageDimension>(
    mask->GetBufferedRegion(), classifyRegion, this);
}


template <typename TOutputImage>
auto
PhantomImageSource<TOutputImage>::MakeCleanIntensities(const MaskImageType * mask) const ->
  typename RealImageType::Pointer
{
  auto clean = RealImageType::New();
  clean->CopyInformation(mask);
  clean->SetRegions(mask->GetBufferedRegion());
  clean->Allocate();

  const auto                              inside = static_cast<float>(m_InsideValue);
  const auto                              outside = static_cast<float>(m_OutsideValue);
  ImageRegionConstIterator<MaskImageType> maskIt(mask, mask->GetBufferedRegion());
  ImageRegionIterator<RealImageType>      cleanIt(clean, clean->GetBufferedRegion());
  for (; !maskIt.IsAtEnd(); ++maskIt, ++cleanIt)
  {
    cleanIt.Set(maskIt.Get() != 0 ? inside : outside);
  }
  return clean;
}


template <typename TOutputImage>
auto
PhantomImageSource<TOutputImage>::Blur(RealImageType * clean) -> typename RealImageType::Pointer
{
  using BlurFilterType = DiscreteGaussianImageFilter<RealImageType, RealImageType>;
  auto blur = BlurFilterType::New();
  blur->SetInput(clean);
  blur->SetUseImageSpacing(true);
  blur->SetVariance(m_BlurSigma * m_BlurSigma);
  blur->SetMaximumError(0.001);
  // Let the kernel reach well beyond 4 sigma along the finest axis instead of being cut at the default
  // 32 pixels, which would make a wide blur narrower than asked.
  const double finestSpacing = *std::min_element(m_Spacing.Begin(), m_Spacing.End());
  const int    radiusInPixels = static_cast<int>(std::ceil(6.0 * m_BlurSigma / finestSpacing));
  blur->SetMaximumKernelWidth(2 * radiusInPixels + 1);
  blur->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  blur->Update();
  return blur->GetOutput();
}


template <typename TOutputImage>
void
PhantomImageSource<TOutputImage>::WriteOutputWithNoise(const RealImageType * intensities,
                                                       OutputImageType *     output) const
{
  // One generator drawn in pixel order, never shared between threads, so the noise depends on the seed
  // alone and not on the number of threads or on earlier uses of ITK's global generator.
  auto generator = RandomGeneratorType::New();
  generator->SetSeed(m_RandomSeed);
  const double noiseVariance = m_NoiseStandardDeviation * m_NoiseStandardDeviation;
  const bool   addNoise = noiseVariance > 0.0;

  ImageRegionConstIterator<RealImageType> inIt(intensities, intensities->GetBufferedRegion());
  ImageRegionIterator<OutputImageType>    outIt(output, output->GetRequestedRegion());
  for (; !outIt.IsAtEnd(); ++inIt, ++outIt)
  {
    double value = inIt.Get();
    if (addNoise)
    {
      // GetNormalVariate takes the variance, not the standard deviation.
      value += generator->GetNormalVariate(0.0, noiseVariance);
    }
    outIt.Set(ConvertToOutputPixel(value));
  }
}


template <typename TOutputImage>
auto
PhantomImageSource<TOutputImage>::ConvertToOutputPixel(double value) -> OutputPixelType
{
  if constexpr (std::is_integral<OutputPixelType>::value)
  {
    const double lowest = static_cast<double>(NumericTraits<OutputPixelType>::NonpositiveMin());
    const double highest = static_cast<double>(NumericTraits<OutputPixelType>::max());
    return static_cast<OutputPixelType>(std::clamp(std::round(value), lowest, highest));
  }
  else
  {
    return static_cast<OutputPixelType>(value);
  }
}


template <typename TOutputImage>
void
PhantomImageSource<TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);

  os << indent << "Size: " << m_Size << std::endl;
  os << indent << "Spacing: " << m_Spacing << std::endl;
  os << indent << "Origin: " << m_Origin << std::endl;
  os << indent << "Direction: " << std::endl << m_Direction << std::endl;
  itkPrintSelfObjectMacro(Shape);
  os << indent << "InsideValue: " << m_InsideValue << std::endl;
  os << indent << "OutsideValue: " << m_OutsideValue << std::endl;
  os << indent << "BlurSigma: " << m_BlurSigma << std::endl;
  os << indent << "NoiseStandardDeviation: " << m_NoiseStandardDeviation << std::endl;
  os << indent << "RandomSeed: " << m_RandomSeed << std::endl;
}

} // end namespace itk

#endif // itkPhantomImageSource_hxx
