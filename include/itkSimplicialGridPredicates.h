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
#ifndef itkSimplicialGridPredicates_h
#define itkSimplicialGridPredicates_h

#include "itkMacro.h"

#include <array>
#include <cmath>
#include <cstdint>

namespace itk
{

/** \class SimplicialGridPredicates
 * \brief Exact orientation tests on grid-space points snapped to a fixed-point lattice.
 *
 * The classification of burned vertices (thesis section 4.3.2, 6.1.2 and Appendix B) reduces to the
 * signs of half-space tests: on which side of the line (plane) through model nodes a grid vertex lies.
 * Floating-point signs can disagree between two elements that share a side, burning a vertex twice or
 * never. Here every grid-space coordinate is snapped to a multiple of 2^-16 cell (an error below
 * 8e-6 cell), the determinants are evaluated exactly in 128-bit integers, and ties are broken by
 * symbolic perturbation of the query point, moving it by (e, e^2, e^3) for an infinitesimal e. A query
 * point therefore never lies on a line (plane) through two (three) distinct lattice points, and the
 * sign of a test depends only on the oriented line (plane), so neighbouring elements agree.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT SimplicialGridPredicates
{
public:
  using FixedPointType = std::array<std::int64_t, VDimension>;
  using GridPointType = std::array<double, VDimension>;
  using Wide = __int128;

  /** Lattice steps per grid cell. */
  static constexpr double Resolution = 65536.0;

  static FixedPointType
  Snap(const GridPointType & point)
  {
    FixedPointType snapped{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      snapped[axis] = RoundHalfAwayFromZero(point[axis] * Resolution);
    }
    return snapped;
  }

  /** std::llround without the library call (phase 2 snaps six points per swept element): halves round away
   * from zero. Exact for |value| < 2^52, where the truncation and the fraction left are both exact. */
  static std::int64_t
  RoundHalfAwayFromZero(double value)
  {
    const auto   truncated = static_cast<std::int64_t>(value);
    const double fraction = value - static_cast<double>(truncated);
    return truncated + (fraction >= 0.5 ? 1 : 0) - (fraction <= -0.5 ? 1 : 0);
  }

  template <typename TIndex>
  static FixedPointType
  SnapIndex(const TIndex & index)
  {
    FixedPointType snapped{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      snapped[axis] = static_cast<std::int64_t>(index[axis]) * static_cast<std::int64_t>(Resolution);
    }
    return snapped;
  }

  static int
  SignOf(Wide value)
  {
    return (value > 0) - (value < 0);
  }

  /** 2D: the sign of det[b - a, c - a]: +1 when c is left of the line a -> b. Exact, may be 0. */
  static int
  Orientation(const FixedPointType & a, const FixedPointType & b, const FixedPointType & c)
  {
    static_assert(VDimension == 2, "two-dimensional orientation");
    const Wide ux = b[0] - a[0];
    const Wide uy = b[1] - a[1];
    const Wide wx = c[0] - a[0];
    const Wide wy = c[1] - a[1];
    return SignOf(ux * wy - uy * wx);
  }

  /** 2D: the orientation of the perturbed query q + (e, e^2): never 0 unless a == b. */
  static int
  PerturbedOrientation(const FixedPointType & a, const FixedPointType & b, const FixedPointType & query)
  {
    static_assert(VDimension == 2, "two-dimensional orientation");
    const int exact = Orientation(a, b, query);
    if (exact != 0)
    {
      return exact;
    }
    // det[u, (e, e^2)] = -u_y e + u_x e^2.
    const std::int64_t ux = b[0] - a[0];
    const std::int64_t uy = b[1] - a[1];
    if (uy != 0)
    {
      return uy > 0 ? -1 : 1;
    }
    return (ux > 0) - (ux < 0);
  }

  /** 3D: the sign of det[b - a, c - a, d - a]: +1 when d is on the side the normal (b-a)x(c-a) points to. */
  static int
  Orientation(const FixedPointType & a, const FixedPointType & b, const FixedPointType & c, const FixedPointType & d)
  {
    static_assert(VDimension == 3, "three-dimensional orientation");
    const std::array<Wide, 3> normal = Normal(a, b, c);
    return SignOf(normal[0] * Wide(d[0] - a[0]) + normal[1] * Wide(d[1] - a[1]) + normal[2] * Wide(d[2] - a[2]));
  }

  /** 3D: the orientation of the perturbed query q + (e, e^2, e^3): never 0 unless a, b, c are collinear. */
  static int
  PerturbedOrientation(const FixedPointType & a,
                       const FixedPointType & b,
                       const FixedPointType & c,
                       const FixedPointType & query)
  {
    static_assert(VDimension == 3, "three-dimensional orientation");
    const std::array<Wide, 3> normal = Normal(a, b, c);
    const Wide                exact =
      normal[0] * Wide(query[0] - a[0]) + normal[1] * Wide(query[1] - a[1]) + normal[2] * Wide(query[2] - a[2]);
    if (exact != 0)
    {
      return SignOf(exact);
    }
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      if (normal[axis] != 0)
      {
        return SignOf(normal[axis]);
      }
    }
    return 0;
  }

private:
  static std::array<Wide, 3>
  Normal(const FixedPointType & a, const FixedPointType & b, const FixedPointType & c)
  {
    const Wide ux = b[0] - a[0];
    const Wide uy = b[1] - a[1];
    const Wide uz = b[2] - a[2];
    const Wide wx = c[0] - a[0];
    const Wide wy = c[1] - a[1];
    const Wide wz = c[2] - a[2];
    return { uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx };
  }
};

} // end namespace itk

#endif
