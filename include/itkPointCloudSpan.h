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
#ifndef itkPointCloudSpan_h
#define itkPointCloudSpan_h

#include "itkPoint.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace itk
{

/** \class PointCloudSpan
 * \brief The extent of a point cloud against its unit, and the refusal of a cloud too wide for it.
 *
 * The approximations' costs follow the extent in units (their rasters, control points and samples): a cloud whose
 * points span more than `MaximumUnits` of their own spacing is almost always an outlier or a mistyped coordinate,
 * and would take hours and gigabytes; it is refused with one sentence.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT PointCloudSpan
{
public:
  static constexpr double MaximumUnits = 1e5;

  PointCloudSpan() = delete;

  /** The largest side of the points' bounding box. */
  static double
  Extent(const std::vector<Point<double, VDimension>> & points)
  {
    double extent = 0.0;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      const auto [lowest, highest] = std::minmax_element(
        points.begin(), points.end(), [axis](const auto & a, const auto & b) { return a[axis] < b[axis]; });
      if (lowest != points.end())
      {
        extent = std::max(extent, (*highest)[axis] - (*lowest)[axis]);
      }
    }
    return extent;
  }

  static void
  RequireWithinUnits(const std::vector<Point<double, VDimension>> & points, double unit)
  {
    const double extent = Extent(points);
    if (!(extent <= MaximumUnits * unit))
    {
      std::ostringstream message;
      message << "the points span " << extent << ", more than " << MaximumUnits << " times their spacing " << unit
              << "; an outlier or a wrong coordinate?";
      throw std::runtime_error(message.str());
    }
  }
};

} // namespace itk

#endif
