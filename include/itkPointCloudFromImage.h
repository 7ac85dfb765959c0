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
#ifndef itkPointCloudFromImage_h
#define itkPointCloudFromImage_h

#include "itkImage.h"
#include "itkContinuousIndex.h"
#include "itkImageRegionConstIteratorWithIndex.h"

#include <vector>

namespace itk
{

/** \class PointCloudFromImage
 * \brief Point clouds for the B-spline approximation taken from images, in physical space (origin, spacing and
 * direction honoured): the boundary of a region (a label image, a thresholded image, a T-surface's label
 * output) or the pixels of an edge map (e.g. ITK's CannyEdgeDetectionImageFilter).
 *
 * The boundary points are the midpoints between the centres of face-adjacent pixels of which exactly one is
 * inside: they lie on the region's boundary to within half a pixel, about one a pixel of boundary, and a region
 * touching the image's border is closed there by the outside beyond it.
 *
 * \ingroup TSurfaces
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT PointCloudFromImage
{
public:
  static constexpr unsigned int Dimension = TImage::ImageDimension;
  using PointType = Point<double, Dimension>;
  using PixelType = typename TImage::PixelType;

  PointCloudFromImage() = delete;

  /** The boundary of the pixels for which inside(value) holds. */
  template <typename TInside>
  static std::vector<PointType>
  RegionBoundary(const TImage * image, TInside && inside)
  {
    std::vector<PointType> points;
    const auto             region = image->GetBufferedRegion();
    for (ImageRegionConstIteratorWithIndex<TImage> pixel(image, region); !pixel.IsAtEnd(); ++pixel)
    {
      const bool here = inside(pixel.Get());
      for (unsigned int axis = 0; axis < Dimension; ++axis)
      {
        for (const int step : { -1, 1 })
        {
          auto neighbour = pixel.GetIndex();
          neighbour[axis] += step;
          const bool beyond = !region.IsInside(neighbour);
          // Each inside-outside pair once, from its inside pixel; beyond the image's border is outside.
          const bool there = !beyond && inside(image->GetPixel(neighbour));
          if (here && !there)
          {
            points.push_back(Midpoint(image, pixel.GetIndex(), axis, step));
          }
        }
      }
    }
    return points;
  }

  /** The boundary of the nonzero pixels. */
  static std::vector<PointType>
  NonzeroBoundary(const TImage * image)
  {
    return RegionBoundary(image, [](const PixelType & value) { return value != PixelType{}; });
  }

  /** The centres of the nonzero pixels of an edge map. */
  static std::vector<PointType>
  EdgePixels(const TImage * edges)
  {
    std::vector<PointType> points;
    for (ImageRegionConstIteratorWithIndex<TImage> pixel(edges, edges->GetBufferedRegion()); !pixel.IsAtEnd(); ++pixel)
    {
      if (pixel.Get() != PixelType{})
      {
        PointType point;
        edges->TransformIndexToPhysicalPoint(pixel.GetIndex(), point);
        points.push_back(point);
      }
    }
    return points;
  }

private:
  static PointType
  Midpoint(const TImage * image, const typename TImage::IndexType & index, unsigned int axis, int step)
  {
    ContinuousIndex<double, Dimension> between;
    for (unsigned int a = 0; a < Dimension; ++a)
    {
      between[a] = static_cast<double>(index[a]);
    }
    between[axis] += 0.5 * step;
    PointType point;
    image->TransformContinuousIndexToPhysicalPoint(between, point);
    return point;
  }
};

} // namespace itk

#endif
