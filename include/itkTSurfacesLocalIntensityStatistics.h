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
#ifndef itkTSurfacesLocalIntensityStatistics_h
#define itkTSurfacesLocalIntensityStatistics_h

#include "itkImage.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace itk
{

/** \class TSurfacesLocalIntensityStatistics
 * \brief The object's intensity mean and standard deviation estimated around every pixel, for images whose
 * brightness drifts (thesis sections 5.2.4, 7.2.2, 7.3.5 and 7.3.6 name the need; none of them gives a method).
 *
 * The thesis weights the inflation with one global mean mu and deviation sigma (eq. 5.1, section 5.2.2). In the
 * retinal angiograms of section 7.2.2 the brightness falls from the centre to the periphery, and the thesis
 * resorts to forbidden zones, naming a normalisation of the local mean and contrast as future work; sections
 * 7.3.5 and 7.3.6 name an adaptive threshold from local grey-level statistics as future work; in section 5.2.4 a
 * parent superquadric cell passes what it learnt of the local intensity to its children. What is done here:
 *
 * 1. The pixels the global model accepts (|I - mu| <= k sigma) form the first support set A.
 * 2. Around every pixel x, in an axis-aligned box of half-width R (physical units, so R / spacing voxels per
 *    axis, at least one), the count n(x), mean m(x) and deviation s(x) of the intensities of A are found with
 *    running sums (a cost per pixel that does not grow with R).
 * 3. The local model is blended with the global one as a prior worth n0 pixels, n0 a fixed fraction of the box
 *    (PriorFraction): mu(x) = (n m + n0 mu) / (n + n0) and sigma(x)^2 = (n (sigma min(1, s / s_ref))^2 + n0
 *    sigma^2) / (n + n0). Where few accepted pixels lie near x (the background, thin parts) the global model
 *    holds.
 * 4. The pixels the local model accepts, |I(x) - mu(x)| <= k sigma(x), are the next A, and steps 2-4 repeat
 *    until A holds still (or after as many rounds as the box needs to cross the image, plus two).
 *
 * The deviation is scaled, not replaced: s_ref is the mean of s(x) over the pixels of the first A (where the
 * global model holds). The global sigma says how wide the user, or the seed region, wants the model (it is often
 * measured on the raw image while the test reads a smoothed one); the local estimates say only how that width
 * changes across the image, as it does under a multiplicative bias that darkens the object. The ratio is capped at
 * 1: a box that straddles an edge sees the edge's intermediate values, whose wider spread would widen the test and
 * let the model creep, round after round, into a neighbour (measured: a neighbour 50 darker was taken with the
 * cap removed). An object that brightens keeps the global width. With no drift sigma(x) stays sigma, and the
 * result stays that of the global model. A ratio also cancels the truncation of A at +-k sigma, which would
 * otherwise shrink a re-estimated sigma every round (by about 0.88 per round for k = 2).
 *
 * Each round carries the model about one box further along a drifting object: a pixel joins A when it is within
 * k sigma(x) of the accepted pixels near it, so a drift of less than about k sigma per half box is followed, while
 * a neighbouring structure whose intensity differs by more than k sigma never joins A, so never enters the
 * statistics that would accept it. The box must be wider than the edge's blur (the image's and the intensity
 * smoothing's): with a box of a few pixels the edge's intermediate values fill it, and a neighbour only 1.5 k sigma
 * away was taken in a test.
 *
 * Why not the region the model has covered, which issue 16 suggests: the thesis's sections describe no such
 * update (7.2.2 leaves the drift to forbidden zones), and the inflation speed is an image computed before the
 * model moves (a stage of the pipeline); a statistics image grown from the accepted pixels gives the same
 * locality without tying the speed to one run of the model. The box is aligned with the image axes, so with an
 * oblique direction it turns with the image (its half-width is still R in physical units).
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfacesLocalIntensityStatistics
{
public:
  using FloatImageType = Image<float, VDimension>;
  using SizeType = typename FloatImageType::SizeType;
  using HalfWidthsType = std::array<std::size_t, VDimension>;

  TSurfacesLocalIntensityStatistics() = delete;

  /** The local model: mean and standard deviation images of the intensity's geometry, and the rounds run. */
  struct LocalModel
  {
    typename FloatImageType::Pointer Mean;
    typename FloatImageType::Pointer StandardDeviation;
    unsigned int                     Rounds{ 0 };
  };

  /** The prior's weight n0 as a fraction of the pixels in the box: a box a twentieth full of accepted pixels
   * weighs them as much as the global model. */
  static constexpr double PriorFraction = 0.05;

  /** The local model of `intensity` (its buffered region) from the global mu, sigma and k, box half-width
   * `radius` in physical units (> 0). */
  static LocalModel
  Estimate(const FloatImageType * intensity, double mean, double standardDeviation, double k, double radius)
  {
    const SizeType       size = intensity->GetBufferedRegion().GetSize();
    const HalfWidthsType halfWidths = HalfWidthsOf(intensity, radius);
    double               boxPixels = 1.0;
    for (const std::size_t halfWidth : halfWidths)
    {
      boxPixels *= static_cast<double>(2 * halfWidth + 1);
    }
    const std::size_t         pixels = intensity->GetBufferedRegion().GetNumberOfPixels();
    const float *             values = intensity->GetBufferPointer();
    std::vector<float>        localMean(pixels, static_cast<float>(mean));
    std::vector<float>        localDeviation(pixels, static_cast<float>(standardDeviation));
    std::vector<std::uint8_t> accepted = Accepted(values, localMean, localDeviation, k);
    const unsigned int        maximumRounds = RoundsToCrossTheImage(intensity, radius) + 2;
    double                    referenceDeviation = 0.0;
    LocalModel                model;
    for (unsigned int round = 1; round <= maximumRounds; ++round)
    {
      const Moments moments = BoxMoments(values, accepted, size, halfWidths, mean);
      if (round == 1)
      {
        referenceDeviation = ReferenceDeviation(moments, accepted);
      }
      Blend(moments, mean, standardDeviation, referenceDeviation, PriorFraction * boxPixels, localMean, localDeviation);
      std::vector<std::uint8_t> next = Accepted(values, localMean, localDeviation, k);
      model.Rounds = round;
      const bool stable = next == accepted;
      accepted.swap(next);
      if (stable)
      {
        break;
      }
    }
    model.Mean = ImageOf(intensity, localMean);
    model.StandardDeviation = ImageOf(intensity, localDeviation);
    return model;
  }

  /** The box half-widths in voxels: R / spacing per axis, rounded, at least 1. */
  static HalfWidthsType
  HalfWidthsOf(const FloatImageType * image, double radius)
  {
    HalfWidthsType halfWidths{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      halfWidths[axis] = static_cast<std::size_t>(std::max(1.0, std::round(radius / image->GetSpacing()[axis])));
    }
    return halfWidths;
  }

  /** out[i] = the sum of in over the box of half-width `halfWidth` along `axis` around i, clipped at the
   * image's ends (running sums in double precision, one line at a time). */
  static void
  BoxSumAlongAxis(const std::vector<float> & in,
                  std::vector<float> &       out,
                  const SizeType &           size,
                  unsigned int               axis,
                  std::size_t                halfWidth)
  {
    std::size_t stride = 1;
    for (unsigned int a = 0; a < axis; ++a)
    {
      stride *= size[a];
    }
    const std::size_t length = size[axis];
    const std::size_t blocks = in.size() / (length * stride);
    auto              sumBlock = [&](std::size_t block) {
      std::vector<double> prefix(length + 1);
      for (std::size_t inner = 0; inner < stride; ++inner)
      {
        const std::size_t start = block * length * stride + inner;
        prefix[0] = 0.0;
        for (std::size_t i = 0; i < length; ++i)
        {
          prefix[i + 1] = prefix[i] + static_cast<double>(in[start + i * stride]);
        }
        for (std::size_t i = 0; i < length; ++i)
        {
          const std::size_t low = i >= halfWidth ? i - halfWidth : 0;
          const std::size_t high = std::min(length, i + halfWidth + 1);
          out[start + i * stride] = static_cast<float>(prefix[high] - prefix[low]);
        }
      }
    };
    TSurfacesDetail::ForEachIndex(blocks, in.size() >= TSurfacesDetail::MinimumVoxelsForThreads, sumBlock);
  }

  /** The box sum of `values` along every axis in turn. */
  static std::vector<float>
  BoxSum(std::vector<float> values, const SizeType & size, const HalfWidthsType & halfWidths)
  {
    std::vector<float> scratch(values.size());
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      BoxSumAlongAxis(values, scratch, size, axis, halfWidths[axis]);
      values.swap(scratch);
    }
    return values;
  }

private:
  /** Per pixel, over the accepted pixels of its box: their number, the sum of their intensities less the global
   * mean, and the sum of the squares of those (centred so that single precision keeps the digits). */
  struct Moments
  {
    std::vector<float> Count, First, Second;
  };

  /** 1 where |I - mu(x)| <= k sigma(x) (NaN intensities fail). */
  static std::vector<std::uint8_t>
  Accepted(const float * values, const std::vector<float> & mean, const std::vector<float> & deviation, double k)
  {
    std::vector<std::uint8_t> accepted(mean.size());
    for (std::size_t i = 0; i < accepted.size(); ++i)
    {
      accepted[i] = std::abs(static_cast<double>(values[i]) - mean[i]) <= k * deviation[i] ? 1 : 0;
    }
    return accepted;
  }

  static Moments
  BoxMoments(const float *                     values,
             const std::vector<std::uint8_t> & accepted,
             const SizeType &                  size,
             const HalfWidthsType &            halfWidths,
             double                            mean)
  {
    const std::size_t pixels = accepted.size();
    Moments           moments{ std::vector<float>(pixels), std::vector<float>(pixels), std::vector<float>(pixels) };
    for (std::size_t i = 0; i < pixels; ++i)
    {
      const double centred = accepted[i] ? static_cast<double>(values[i]) - mean : 0.0;
      moments.Count[i] = static_cast<float>(accepted[i]);
      moments.First[i] = static_cast<float>(centred);
      moments.Second[i] = static_cast<float>(centred * centred);
    }
    moments.Count = BoxSum(std::move(moments.Count), size, halfWidths);
    moments.First = BoxSum(std::move(moments.First), size, halfWidths);
    moments.Second = BoxSum(std::move(moments.Second), size, halfWidths);
    return moments;
  }

  /** The number of accepted pixels in the box of pixel i: the box sums of 0/1 are whole numbers up to rounding. */
  static double
  CountAt(const Moments & moments, std::size_t i)
  {
    return static_cast<double>(std::round(moments.Count[i]));
  }

  /** The deviation of the accepted intensities in the box of pixel i (0 with fewer than two). */
  static double
  DeviationAt(const Moments & moments, std::size_t i)
  {
    const double n = CountAt(moments, i);
    if (n < 2.0)
    {
      return 0.0;
    }
    const double sum = moments.First[i];
    return std::sqrt(std::max(0.0, (static_cast<double>(moments.Second[i]) - sum * sum / n) / n));
  }

  /** s_ref: the mean local deviation over the pixels the global model accepts (0 when there are none). */
  static double
  ReferenceDeviation(const Moments & moments, const std::vector<std::uint8_t> & accepted)
  {
    double      sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < accepted.size(); ++i)
    {
      if (accepted[i] && CountAt(moments, i) >= 2.0)
      {
        sum += DeviationAt(moments, i);
        ++count;
      }
    }
    return count > 0 ? sum / static_cast<double>(count) : 0.0;
  }

  /** Step 3: the local mu and sigma, blended with the global prior of weight n0. */
  static void
  Blend(const Moments &      moments,
        double               mean,
        double               standardDeviation,
        double               referenceDeviation,
        double               priorWeight,
        std::vector<float> & localMean,
        std::vector<float> & localDeviation)
  {
    const double globalVariance = standardDeviation * standardDeviation;
    for (std::size_t i = 0; i < localMean.size(); ++i)
    {
      const double n = CountAt(moments, i);
      const double sum = n > 0.0 ? static_cast<double>(moments.First[i]) : 0.0;
      // A flat reference (every accepted pixel alike) gives no scale to compare with: keep sigma.
      const double scale = referenceDeviation > 0.0 ? std::min(1.0, DeviationAt(moments, i) / referenceDeviation) : 1.0;
      const double variance = n >= 2.0 ? globalVariance * scale * scale : globalVariance;
      localMean[i] = static_cast<float>(mean + sum / (n + priorWeight));
      localDeviation[i] =
        static_cast<float>(std::sqrt((n * variance + priorWeight * globalVariance) / (n + priorWeight)));
    }
  }

  /** How many box half-widths the image's largest physical extent spans (at most 1000). */
  static unsigned int
  RoundsToCrossTheImage(const FloatImageType * image, double radius)
  {
    double extent = 0.0;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      extent =
        std::max(extent, image->GetSpacing()[axis] * static_cast<double>(image->GetBufferedRegion().GetSize(axis)));
    }
    return static_cast<unsigned int>(std::min(1000.0, std::ceil(extent / radius)));
  }

  static typename FloatImageType::Pointer
  ImageOf(const FloatImageType * like, const std::vector<float> & values)
  {
    auto image = FloatImageType::New();
    image->CopyInformation(like);
    image->SetRegions(like->GetBufferedRegion());
    image->Allocate();
    std::copy(values.begin(), values.end(), image->GetBufferPointer());
    return image;
  }
};

} // end namespace itk

#endif
