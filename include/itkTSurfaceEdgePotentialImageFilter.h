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
#ifndef itkTSurfaceEdgePotentialImageFilter_h
#define itkTSurfaceEdgePotentialImageFilter_h

#include "itkCovariantVector.h"
#include "itkImageToImageFilter.h"

#include <array>
#include "itkTSurfaceParameters.h"
#include "itkTSurfacesCompatibility.h"

namespace itk
{

/** \class TSurfaceEdgePotentialImageFilter
 * \brief The edge force field of a T-snake / T-surface: -grad P for the potential P = -c |grad(G_sigma * I)|^2.
 *
 * Thesis eq. 2.5 and 4.6 (section 2.1 and 4.2.2). The potential is lowest on strong edges; the force that
 * descends it, -grad P = c grad |grad(G_sigma * I)|^2, pulls a node towards the nearest gradient maximum.
 * (The OCR of eq. 4.6 loses the sign; attraction to edges needs the minus, which a test checks.) The Gaussian scale
 * `Sigma` is in physical units. Two normalisations make the default weights work on any intensity range: c = 1 / max
 * |grad(G_sigma * I)|^2, so that P lies in [-1, 0], and the force field is divided by its largest magnitude, so that
 * its magnitude is at most 1 everywhere and the edge weight p compares directly with the inflation weight q: with p
 * slightly larger than q a strong edge stops the inflation and a weak one does not.
 *
 * The output is a covariant-vector image in physical space (origin, spacing and direction honoured), the
 * input of TSurfaceImageToMeshFilter's edge force; the potential P is the second output (GetPotential()) and
 * the smoothed image G_sigma * I, computed on the way to the derivatives, the third (GetSmoothed()): given to
 * TSurfaceInflationSpeedImageFilter with a smoothing sigma of 0 it spares that filter smoothing the image again.
 *
 * Not the same as itk::EdgePotentialImageFilter, which maps a gradient image to exp(-|G|).
 *
 * \ingroup TSurfaces
 */
template <typename TInputImage,
          typename TOutputImage =
            Image<CovariantVector<float, TInputImage::ImageDimension>, TInputImage::ImageDimension>>
class ITK_TEMPLATE_EXPORT TSurfaceEdgePotentialImageFilter : public ImageToImageFilter<TInputImage, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TSurfaceEdgePotentialImageFilter);

  using Self = TSurfaceEdgePotentialImageFilter;
  using Superclass = ImageToImageFilter<TInputImage, TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(TSurfaceEdgePotentialImageFilter, ImageToImageFilter);

  static constexpr unsigned int ImageDimension = TInputImage::ImageDimension;
  using InputImageType = TInputImage;
  using OutputImageType = TOutputImage;
  using PotentialImageType = Image<float, ImageDimension>;

  /** sigma: Gaussian scale of G_sigma, physical units (thesis eq. 2.5); 0 stands for the smallest image spacing.
   * Range [0, 1e9]; default 1 (TSurfaceParameters). */
  itkSetMacro(Sigma, double);
  itkGetConstMacro(Sigma, double);

  /** Divide the force field by its largest magnitude. Default on. When off the field is -grad P with
   * P normalised to [-1, 0], in units of 1 / physical length. */
  itkSetMacro(NormalizeForce, bool);
  itkGetConstMacro(NormalizeForce, bool);
  itkBooleanMacro(NormalizeForce);

  /** P = -c |grad(G_sigma * I)|^2: the filter's second output, ready to connect to
   * TSurfaceImageToMeshFilter::SetEdgePotentialImage. */
  PotentialImageType *
  GetPotential()
  {
    return dynamic_cast<PotentialImageType *>(this->ProcessObject::GetOutput(1));
  }

  /** G_sigma * I, as a float image: the filter's third output. */
  PotentialImageType *
  GetSmoothed()
  {
    return dynamic_cast<PotentialImageType *>(this->ProcessObject::GetOutput(2));
  }

  using Superclass::MakeOutput;
  DataObject::Pointer
  MakeOutput(ProcessObject::DataObjectPointerArraySizeType index) override
  {
    if (index == 1 || index == 2)
    {
      return PotentialImageType::New().GetPointer();
    }
    return Superclass::MakeOutput(index);
  }

  /** grad P at a voxel in physical space from its central differences along the index axes, turned by `direction`
   * when `turned`; written to `pixel`, its squared norm returned. TSurfaceOnDemandForces computes its tiles with
   * it, so that they hold the same bits. */
  template <typename TPixel>
  static double
  PhysicalGradient(const std::array<double, ImageDimension> &  alongAxes,
                   const typename TInputImage::DirectionType & direction,
                   bool                                        turned,
                   TPixel &                                    pixel)
  {
    double norm = 0.0;
    for (unsigned int row = 0; row < ImageDimension; ++row)
    {
      double value = alongAxes[row];
      if (turned)
      {
        value = 0.0;
        for (unsigned int column = 0; column < ImageDimension; ++column)
        {
          value += direction[row][column] * alongAxes[column];
        }
      }
      pixel[row] = static_cast<typename TPixel::ValueType>(value);
      norm += value * value;
    }
    return norm;
  }

  /** The largest |grad(G_sigma * I)| found, in intensity per physical length (for reports). */
  itkGetConstMacro(LargestGradientMagnitude, double);

protected:
  TSurfaceEdgePotentialImageFilter()
  {
    this->SetNumberOfRequiredOutputs(3);
    this->SetNthOutput(1, this->MakeOutput(1));
    this->SetNthOutput(2, this->MakeOutput(2));
  }
  ~TSurfaceEdgePotentialImageFilter() override = default;

  void
  GenerateInputRequestedRegion() override;
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  void
  GenerateData() override;

  /** |grad(G_sigma * I)|^2 per voxel, and its largest value in `largest`; grafts G_sigma * I onto the third
   * output. */
  typename PotentialImageType::Pointer
  SquaredGradientMagnitude(const TInputImage * input, double & largest);
  /** P = -c |grad(G_sigma * I)|^2 in place, c = 1 / `largestSquared` (P in [-1, 0]). */
  void
  NormalizePotential(PotentialImageType & potential, double largestSquared) const;
  /** grad P in physical space, by central differences; its largest magnitude in `largestForce`. */
  typename TOutputImage::Pointer
  PotentialGradient(const TInputImage & input, const PotentialImageType & potential, double & largestForce) const;
  /** The force -grad P, scaled to a unit maximum when NormalizeForce is on. */
  void
  ScaleForce(TOutputImage & force, double largestForce) const;
  /** The derivative along `axis` of G_sigma * I from I smoothed along the axes below it, computed in the two
   * work images; returns the one that holds it. */
  PotentialImageType *
  DerivativeFromPartialSmoothing(const PotentialImageType * smoothedBelow,
                                 unsigned int               axis,
                                 PotentialImageType *       work,
                                 PotentialImageType *       spare) const;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** Sigma, or the smallest input spacing when Sigma is 0. */
  double
  EffectiveSigma() const;

  double m_Sigma{ TSurfaceParameters::Default(TSurfaceParameters::Id::Sigma) };
  bool   m_NormalizeForce{ TSurfaceParameters::DefaultSwitch(TSurfaceParameters::Id::NormalizeForce) };
  double m_LargestGradientMagnitude{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTSurfaceEdgePotentialImageFilter.hxx"
#endif

#endif
