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
#ifndef itkTSurfaceInflationSpeedImageFilter_h
#define itkTSurfaceInflationSpeedImageFilter_h

#include "itkImageToImageFilter.h"

#include <cmath>
#include "itkTSurfaceParameters.h"
#include "itkTSurfacesCompatibility.h"
#include "itkTSurfacesEnums.h"

namespace itk
{

/** \class TSurfaceInflationSpeedImageFilter
 * \brief The statistics-weighted inflation F(I) of a T-snake / T-surface: +1 where the intensity fits the
 * object's intensity model, -1 elsewhere.
 *
 * Thesis section 4.2.2 (eq. 4.5) and 5.2.2. Two intensity models:
 * - Statistics (default): F = +1 where |I - Mean| <= K * StandardDeviation, else -1 (mu, sigma and k of the
 *   thesis). Mean and StandardDeviation may be given or estimated from the pixels of a seed mask with
 *   EstimateStatistics().
 * - Threshold: F = +1 where I >= Threshold (T), else -1.
 * A node moves out where F = +1 and back where F = -1, so the model grows over the object and stops, with
 * the help of the edge force, at its boundary.
 *
 * With `SmoothWidth` w > 0 the step becomes tanh(distance-to-threshold / w), a smooth variant; the default
 * 0 keeps the thesis's binary form. The output is a float image of the input's geometry.
 *
 * With `AdaptiveStatisticsRadius` R > 0 (Statistics model only) mu and sigma become images, re-estimated around
 * every pixel in a box of half-width R (physical units) from the pixels the model accepts and blended with the
 * global values where few are accepted (TSurfacesLocalIntensityStatistics, which says how and why): a model then
 * follows an object whose brightness drifts across the image (thesis 7.2.2, 7.3.5), while a neighbour of clearly
 * different intensity stays rejected. GetLocalMean() and GetLocalStandardDeviation() hold the images after an
 * update. The default 0 is the thesis's global model, unchanged.
 *
 * \ingroup TSurfaces
 */
template <typename TInputImage, typename TOutputImage = Image<float, TInputImage::ImageDimension>>
class ITK_TEMPLATE_EXPORT TSurfaceInflationSpeedImageFilter : public ImageToImageFilter<TInputImage, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TSurfaceInflationSpeedImageFilter);

  using Self = TSurfaceInflationSpeedImageFilter;
  using Superclass = ImageToImageFilter<TInputImage, TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(TSurfaceInflationSpeedImageFilter, ImageToImageFilter);

  static constexpr unsigned int ImageDimension = TInputImage::ImageDimension;
  using InputImageType = TInputImage;
  using OutputImageType = TOutputImage;
  using OutputImageRegionType = typename TOutputImage::RegionType;
  using MaskImageType = Image<unsigned char, ImageDimension>;

  /** Statistics (default) or Threshold (TSurfacesEnums). */
  using IntensityModel = TSurfacesEnums::IntensityModel;

  itkSetEnumMacro(IntensityModel, IntensityModel);
  itkGetEnumMacro(IntensityModel, IntensityModel);

  /* The defaults and ranges of the parameters below are those of TSurfaceParameters, which the filter applies;
   * a test checks that each comment states them as the table does. */

  /** mu: the object's mean intensity. Range any finite number; default 0. */
  itkSetMacro(Mean, double);
  itkGetConstMacro(Mean, double);
  /** sigma: the object's intensity standard deviation (Statistics model). Range (0, 1e30]; default 1. */
  itkSetMacro(StandardDeviation, double);
  itkGetConstMacro(StandardDeviation, double);
  /** k: how many standard deviations from the mean still count as object (Statistics model). Range (0, 1000];
   * default 2. */
  itkSetMacro(K, double);
  itkGetConstMacro(K, double);
  /** T: intensity at and above which the Threshold model counts as object. Range any finite number; default 0. */
  itkSetMacro(Threshold, double);
  itkGetConstMacro(Threshold, double);
  /** Gaussian scale, physical units, of a smoothing applied to the image before the intensity test, so
   * that isolated noisy pixels do not punch holes in the model; 0 tests the raw intensities. Range [0, 1e9];
   * default 0. */
  itkSetMacro(SmoothingSigma, double);
  itkGetConstMacro(SmoothingSigma, double);
  /** w: width of the optional tanh transition, intensity units; 0 is the binary step. Range [0, inf);
   * default 0. */
  itkSetMacro(SmoothWidth, double);
  itkGetConstMacro(SmoothWidth, double);
  /** R: half-width, physical units, of the box in which mu and sigma are re-estimated around each pixel (Statistics
   * model); 0 keeps the global mu and sigma everywhere. Range [0, 1e9]; default 0. */
  itkSetMacro(AdaptiveStatisticsRadius, double);
  itkGetConstMacro(AdaptiveStatisticsRadius, double);

  using FloatImageType = Image<float, ImageDimension>;
  /** The local mu and sigma of the last update with AdaptiveStatisticsRadius > 0 (else null), and the rounds of
   * re-estimation it took. */
  const FloatImageType *
  GetLocalMean() const
  {
    return m_LocalMean.GetPointer();
  }
  const FloatImageType *
  GetLocalStandardDeviation() const
  {
    return m_LocalStandardDeviation.GetPointer();
  }
  itkGetConstMacro(AdaptiveStatisticsRounds, unsigned int);

  /** Whether the last update keeps the image the intensity test read (the input as floats, smoothed by
   * SmoothingSigma), for stages that test other statistics on it (superquadric cells that adapt their mean). Off
   * by default: the image is then released when the update ends. */
  itkSetMacro(KeepTestedImage, bool);
  itkGetConstMacro(KeepTestedImage, bool);
  itkBooleanMacro(KeepTestedImage);
  /** The tested image of the last update with KeepTestedImage, else null. */
  const FloatImageType *
  GetTestedImage() const
  {
    return m_TestedImage.GetPointer();
  }

  /** F from the signed distance to the model's boundary, in intensity units (positive inside the object's range):
   * tanh(margin / w) with a smooth width w > 0, else +1 or -1; NaN gives -1. TSurfaceOnDemandForces tests with it
   * too. */
  static double
  SpeedOfMargin(double margin, double smoothWidth)
  {
    if (smoothWidth > 0.0)
    {
      return std::tanh(margin / smoothWidth);
    }
    // NaN intensities fail both tests and push the model back.
    return margin >= 0.0 ? 1.0 : -1.0;
  }

  /** Sets Mean and StandardDeviation from the input pixels where `mask` is nonzero (the mask must have the
   * input's geometry). Switches to the Statistics model. Throws when the mask selects no pixel. */
  void
  EstimateStatistics(const InputImageType * image, const MaskImageType * mask);

  /** The same from an image of any scalar pixel type with the input's geometry (e.g. the bytes a file holds, before
   * any cast to the input's type). */
  template <typename TImage>
  void
  EstimateStatisticsFrom(const TImage * image, const MaskImageType * mask);

protected:
  TSurfaceInflationSpeedImageFilter() = default;
  ~TSurfaceInflationSpeedImageFilter() override = default;

  void
  GenerateInputRequestedRegion() override;
  /** Step 1, PrepareTestedImage: checks the parameters and smooths the input when asked. Step 2,
   * ApplyIntensityTest: F per pixel, on the worker team in lines along axis 0 (a small image's test is shorter
   * than the wake-up of ITK's thread pool). */
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** Throws when a parameter lies outside its range in TSurfaceParameters. */
  void
  VerifyParameters() const;
  /** The image the test reads: the input as floats, or its smoothed copy. */
  typename Image<float, ImageDimension>::ConstPointer
  PrepareTestedImage() const;
  /** With AdaptiveStatisticsRadius > 0: the local mu and sigma of the tested image (else it clears them). */
  void
  EstimateLocalStatistics(const FloatImageType * tested);
  void
  ApplyIntensityTest(const Image<float, ImageDimension> * tested, TOutputImage * output) const;

  /** Signed distance, in intensity units, from the model's boundary: positive inside the object's range. */
  double
  SignedMargin(double intensity) const;
  /** The same for the Statistics model with a given (local) mean and standard deviation. */
  double
  SignedMargin(double intensity, double mean, double standardDeviation) const;

  IntensityModel m_IntensityModel{ IntensityModel::Statistics };
  double         m_Mean{ TSurfaceParameters::Default(TSurfaceParameters::Id::Mean) };
  double         m_StandardDeviation{ TSurfaceParameters::Default(TSurfaceParameters::Id::StandardDeviation) };
  double         m_K{ TSurfaceParameters::Default(TSurfaceParameters::Id::K) };
  double         m_Threshold{ TSurfaceParameters::Default(TSurfaceParameters::Id::Threshold) };
  double         m_SmoothWidth{ TSurfaceParameters::Default(TSurfaceParameters::Id::SmoothWidth) };
  double         m_SmoothingSigma{ TSurfaceParameters::Default(TSurfaceParameters::Id::SmoothingSigma) };
  double m_AdaptiveStatisticsRadius{ TSurfaceParameters::Default(TSurfaceParameters::Id::AdaptiveStatisticsRadius) };
  typename FloatImageType::Pointer      m_LocalMean{};
  typename FloatImageType::Pointer      m_LocalStandardDeviation{};
  unsigned int                          m_AdaptiveStatisticsRounds{ 0 };
  bool                                  m_KeepTestedImage{ false };
  typename FloatImageType::ConstPointer m_TestedImage{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTSurfaceInflationSpeedImageFilter.hxx"
#endif

#endif
