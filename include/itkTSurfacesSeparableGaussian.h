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
#ifndef itkTSurfacesSeparableGaussian_h
#define itkTSurfacesSeparableGaussian_h

#include "itkImage.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace itk
{

/** \class TSurfacesSeparableGaussian
 * \brief Gaussian smoothing and derivative-of-Gaussian filtering along one image axis at a time, on float
 * buffers, for the force images (thesis section 2.1: the edge potential is built on G_sigma * I).
 *
 * Sampled kernels truncated at 3 sigma (at least one voxel), normalised so that smoothing keeps constants and
 * the derivative of a unit ramp is 1; borders repeat the edge voxel. For the sigmas of the force images (about a
 * voxel) a direct kernel costs a few operations per voxel and pass, a fraction of ITK's general-purpose
 * recursive filters and their pipelines. The passes read memory in order and run on the threads.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfacesSeparableGaussian
{
public:
  using FloatImageType = Image<float, VDimension>;

  TSurfacesSeparableGaussian() = delete;

  /** The kernel of G_sigma (order 0) or of its first derivative (order 1), sigma in voxels; taps from -r to r.
   * Below a tenth of a voxel every sigma samples to the same kernel, a unit tap or a central difference (the
   * neighbours' weight exp(-50) is far below a float's precision), so sigma is taken as at least that: the square
   * of a far smaller one underflows, and 0/0 at the centre tap had made every force of an edge sigma of 1e-300 NaN. */
  static std::vector<double>
  Kernel(double sigmaInVoxels, unsigned int order)
  {
    constexpr double narrowest = 0.1;
    sigmaInVoxels = std::max(sigmaInVoxels, narrowest);
    const int           radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigmaInVoxels)));
    std::vector<double> taps(2 * radius + 1);
    double              sum = 0.0, moment = 0.0;
    for (int x = -radius; x <= radius; ++x)
    {
      const double gaussian = std::exp(-0.5 * x * x / (sigmaInVoxels * sigmaInVoxels));
      taps[x + radius] = order == 0 ? gaussian : -x * gaussian;
      sum += taps[x + radius];
      moment += x * taps[x + radius];
    }
    // Convolution (f * k)(i) = sum_x f(i - x) k(x): a constant keeps its value, and a unit ramp has slope 1.
    const double scale = order == 0 ? 1.0 / sum : -1.0 / moment;
    for (double & tap : taps)
    {
      tap *= scale;
    }
    return taps;
  }

  /** out = in convolved along `axis` with `kernel`; both images share the buffered region. The image is seen as
   * [outer][axis][inner] with `inner` contiguous voxels (the axes before `axis`), so that every tap is added to
   * a contiguous run of voxels: memory is read in order along every axis. */
  static void
  ConvolveAlongAxis(const FloatImageType *      in,
                    FloatImageType *            out,
                    unsigned int                axis,
                    const std::vector<double> & kernel)
  {
    const auto    size = in->GetBufferedRegion().GetSize();
    const float * source = in->GetBufferPointer();
    float *       target = out->GetBufferPointer();
    std::size_t   inner = 1, outer = 1;
    for (unsigned int a = 0; a < VDimension; ++a)
    {
      (a < axis ? inner : outer) *= (a == axis ? 1 : size[a]);
    }
    const auto               length = static_cast<std::int64_t>(size[axis]);
    const auto               radius = static_cast<std::int64_t>(kernel.size() / 2);
    const std::vector<float> taps(kernel.begin(), kernel.end());
    // One run: the `inner` voxels at position i along the axis in block o.
    auto filterRun = [&](SizeValueType run) {
      const std::size_t  block = run / static_cast<std::size_t>(length);
      const std::int64_t i = static_cast<std::int64_t>(run % static_cast<std::size_t>(length));
      float *            destination = target + run * inner;
      std::fill(destination, destination + inner, 0.0f);
      for (std::int64_t x = -radius; x <= radius; ++x)
      {
        const std::int64_t at = std::min(std::max(i - x, std::int64_t{ 0 }), length - 1);
        const float * from = source + (block * static_cast<std::size_t>(length) + static_cast<std::size_t>(at)) * inner;
        const float   weight = taps[x + radius];
        for (std::size_t j = 0; j < inner; ++j)
        {
          destination[j] += weight * from[j];
        }
      }
    };
    // Along axis 0 the runs are single voxels: filter whole lines, each copied with its border voxels repeated
    // `radius` times, so that each tap is again added to a contiguous run.
    auto filterLine = [&](SizeValueType line) {
      const float *      from = source + line * static_cast<std::size_t>(length);
      float *            destination = target + line * static_cast<std::size_t>(length);
      std::vector<float> padded(static_cast<std::size_t>(length + 2 * radius));
      std::fill(padded.begin(), padded.begin() + radius, from[0]);
      std::copy(from, from + length, padded.begin() + radius);
      std::fill(padded.begin() + radius + length, padded.end(), from[length - 1]);
      std::fill(destination, destination + length, 0.0f);
      for (std::int64_t x = -radius; x <= radius; ++x)
      {
        const float * shifted = padded.data() + radius - x;
        const float   weight = taps[x + radius];
        for (std::int64_t i = 0; i < length; ++i)
        {
          destination[i] += weight * shifted[i];
        }
      }
    };
    const bool onThreads = outer * inner * static_cast<std::size_t>(length) >= TSurfacesDetail::MinimumVoxelsForThreads;
    if (axis == 0)
    {
      TSurfacesDetail::ForEachIndex(outer, onThreads, filterLine);
    }
    else
    {
      TSurfacesDetail::ForEachIndex(outer * static_cast<std::size_t>(length), onThreads, filterRun);
    }
  }

  /** out = G_sigma (or, with `derivative`, its first derivative per physical length) along index axis `axis` of
   * `in`, sigma in physical units: one pass of a smoothing or a derivative. */
  static void
  ConvolveAxis(const FloatImageType * in, FloatImageType * out, double sigma, unsigned int axis, bool derivative)
  {
    ConvolveAlongAxis(in, out, axis, AxisKernel(sigma, in->GetSpacing()[axis], derivative));
  }

  /** The kernel of one pass along an axis of voxel `spacing`, sigma in physical units: G_sigma, or its first
   * derivative per physical length (TSurfaceOnDemandForces builds its tiles' passes from the same taps). */
  static std::vector<double>
  AxisKernel(double sigma, double spacing, bool derivative)
  {
    std::vector<double> kernel = Kernel(sigma / spacing, derivative ? 1 : 0);
    if (derivative)
    {
      for (double & tap : kernel)
      {
        tap /= spacing;
      }
    }
    return kernel;
  }

  /** A new float image with the geometry and buffered region of `like`. */
  template <typename TImage>
  static typename FloatImageType::Pointer
  Like(const TImage * like)
  {
    auto image = FloatImageType::New();
    image->CopyInformation(like);
    image->SetRegions(like->GetBufferedRegion());
    image->Allocate();
    return image;
  }

  /** The image itself when it is already a float image, else a float copy of its buffered region. */
  template <typename TImage>
  static typename FloatImageType::ConstPointer
  AsFloat(const TImage * image)
  {
    if constexpr (std::is_same<TImage, FloatImageType>::value)
    {
      return image;
    }
    else
    {
      auto                                copy = Like(image);
      ImageRegionConstIterator<TImage>    in(image, image->GetBufferedRegion());
      ImageRegionIterator<FloatImageType> out(copy, image->GetBufferedRegion());
      for (; !in.IsAtEnd(); ++in, ++out)
      {
        out.Set(static_cast<float>(in.Get()));
      }
      return copy;
    }
  }

  /** G_sigma * I, sigma in physical units (per axis in voxels: sigma / spacing): one pass per axis, in axis order,
   * between two work images. */
  static typename FloatImageType::Pointer
  Smooth(const FloatImageType * image, double sigma)
  {
    typename FloatImageType::Pointer from = Like(image), to = Like(image);
    ConvolveAxis(image, from, sigma, 0, false);
    for (unsigned int axis = 1; axis < VDimension; ++axis)
    {
      ConvolveAxis(from, to, sigma, axis, false);
      std::swap(from, to);
    }
    return from;
  }
};

} // end namespace itk

#endif
