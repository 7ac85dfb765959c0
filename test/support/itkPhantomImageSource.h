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
#ifndef itkPhantomImageSource_h
#define itkPhantomImageSource_h

#include "itkImageSource.h"
#include "itkImage.h"
#include "itkPhantomShape.h"
#include "itkMersenneTwisterRandomVariateGenerator.h"
#include "itkTSurfacesCompatibility.h"

#include <type_traits>

namespace itk
{

/** \class PhantomImageSource
 * \brief Rasterises a PhantomShape into a two-valued image, optionally blurred and noisy, and its exact mask.
 *
 * A pixel is inside when the shape is negative at the pixel's centre, the physical point given by
 * TransformIndexToPhysicalPoint (so Origin, Spacing and Direction are all honoured). The pipeline is:
 *
 * 1. the clean image: InsideValue inside, OutsideValue outside;
 * 2. if BlurSigma > 0, a Gaussian blur of standard deviation BlurSigma in physical units (the same in
 *    every physical direction whatever the spacing);
 * 3. if NoiseStandardDeviation > 0, additive Gaussian noise, drawn in the order of the pixels from a
 *    Mersenne Twister seeded with RandomSeed, so a seed always gives the same image;
 * 4. conversion to the output pixel type, rounded and clamped to its range for integer types.
 *
 * Output 0 (GetOutput()) is that intensity image. Output 1 (GetMask()) is an Image<unsigned char> with 1
 * inside and 0 outside by the centre rule, untouched by blur and noise: the exact ground truth.
 *
 * The blur (itk::DiscreteGaussianImageFilter with the image spacing) needs the whole image, so any
 * requested region is enlarged to the largest possible region.
 *
 * \tparam TOutputImage an image of a scalar pixel type (integer or floating point).
 *
 * \ingroup TSurfaces
 */
template <typename TOutputImage>
class ITK_TEMPLATE_EXPORT PhantomImageSource : public ImageSource<TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PhantomImageSource);

  /** Standard class type aliases. */
  using Self = PhantomImageSource;
  using Superclass = ImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  /** Method for creation through the object factory. */
  itkNewMacro(Self);

  /** Run-time type information. */
  itkTSurfacesTypeMacro(PhantomImageSource, ImageSource);

  static constexpr unsigned int ImageDimension = TOutputImage::ImageDimension;

  using OutputImageType = TOutputImage;
  using OutputImagePointer = typename OutputImageType::Pointer;
  using OutputPixelType = typename OutputImageType::PixelType;
  static_assert(std::is_arithmetic<OutputPixelType>::value, "PhantomImageSource makes images of scalar pixels");
  using SizeType = typename OutputImageType::SizeType;
  using SpacingType = typename OutputImageType::SpacingType;
  using PointType = typename OutputImageType::PointType;
  using DirectionType = typename OutputImageType::DirectionType;
  using RegionType = typename OutputImageType::RegionType;

  using MaskPixelType = unsigned char;
  using MaskImageType = Image<MaskPixelType, ImageDimension>;

  using ShapeType = PhantomShape<ImageDimension>;
  using ShapeConstPointer = typename ShapeType::ConstPointer;

  using RandomGeneratorType = Statistics::MersenneTwisterRandomVariateGenerator;
  using RandomSeedType = RandomGeneratorType::IntegerType;

  /** Number of pixels along each axis (default 64 on every axis). */
  itkSetMacro(Size, SizeType);
  itkGetConstReferenceMacro(Size, SizeType);

  /** Physical size of a pixel (default 1 on every axis). */
  itkSetMacro(Spacing, SpacingType);
  itkGetConstReferenceMacro(Spacing, SpacingType);

  /** Physical position of the centre of the first pixel (default 0). */
  itkSetMacro(Origin, PointType);
  itkGetConstReferenceMacro(Origin, PointType);

  /** Orientation of the image axes, an orthonormal matrix (default identity). */
  itkSetMacro(Direction, DirectionType);
  itkGetConstReferenceMacro(Direction, DirectionType);

  /** The shape to rasterise, in physical coordinates (default none: Update() throws). */
  itkSetConstObjectMacro(Shape, ShapeType);
  itkGetConstObjectMacro(Shape, ShapeType);

  /** Intensity of the pixels inside the shape (default 200). */
  itkSetMacro(InsideValue, double);
  itkGetConstMacro(InsideValue, double);

  /** Intensity of the pixels outside the shape (default 50). */
  itkSetMacro(OutsideValue, double);
  itkGetConstMacro(OutsideValue, double);

  /** Standard deviation of the Gaussian blur, in physical units (default 0: no blur). */
  itkSetMacro(BlurSigma, double);
  itkGetConstMacro(BlurSigma, double);

  /** Standard deviation of the additive Gaussian noise, in intensity units (default 0: no noise). */
  itkSetMacro(NoiseStandardDeviation, double);
  itkGetConstMacro(NoiseStandardDeviation, double);

  /** Seed of the noise generator (default 0). The same seed gives the same image. */
  itkSetMacro(RandomSeed, RandomSeedType);
  itkGetConstMacro(RandomSeed, RandomSeedType);

  /** The exact mask (output 1): 1 where the pixel centre is inside the shape, 0 elsewhere. */
  MaskImageType *
  GetMask();

  /** Output 0 is a TOutputImage, output 1 a MaskImageType. */
  using Superclass::MakeOutput;
  ProcessObject::DataObjectPointer
  MakeOutput(ProcessObject::DataObjectPointerArraySizeType index) override;

protected:
  PhantomImageSource();
  ~PhantomImageSource() override = default;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

  /** Throws if there is no shape, a zero in the size, a non-positive spacing, a direction that is not
   * orthonormal, or a negative blur or noise. */
  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateOutputInformation() override;

  /** Every output is produced whole: the blur couples all pixels. */
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;

  void
  GenerateData() override;

private:
  /** Intensities are computed in float and converted to the output pixel type at the end. */
  using RealImageType = Image<float, ImageDimension>;

  void
  RasterizeMask(MaskImageType * mask);

  typename RealImageType::Pointer
  MakeCleanIntensities(const MaskImageType * mask) const;

  typename RealImageType::Pointer
  Blur(RealImageType * clean);

  void
  WriteOutputWithNoise(const RealImageType * intensities, OutputImageType * output) const;

  static OutputPixelType
  ConvertToOutputPixel(double value);

  SizeType          m_Size{};
  SpacingType       m_Spacing{};
  PointType         m_Origin{};
  DirectionType     m_Direction{};
  ShapeConstPointer m_Shape{};
  double            m_InsideValue{ 200.0 };
  double            m_OutsideValue{ 50.0 };
  double            m_BlurSigma{ 0.0 };
  double            m_NoiseStandardDeviation{ 0.0 };
  RandomSeedType    m_RandomSeed{ 0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkPhantomImageSource.hxx"
#endif

#endif // itkPhantomImageSource_h
