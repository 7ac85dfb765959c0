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
#ifndef itkSimplicialGridEdgeCrossing_h
#define itkSimplicialGridEdgeCrossing_h

#include <array>
#include <cmath>
#include <cstdint>

namespace itk
{
/** \file
 * Phase 1 of the reparameterization (thesis section 4.3.2 and 6.1.2): where a moved model element crosses
 * the grid edges near it, with the small vector helpers the engine shares. Floating point suffices here:
 * the crossings only place nodes; which vertices are inside is decided exactly in phase 2.
 * \ingroup TSurfaces
 */
namespace SimplicialGridDetail
{
/** Calls `visit(index)` for every grid index in the box [lower, upper] (inclusive). */
template <unsigned int VDimension, typename TVisitor>
void
ForEachIndexInBox(const std::array<std::int64_t, VDimension> & lower,
                  const std::array<std::int64_t, VDimension> & upper,
                  TVisitor &&                                  visit)
{
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (lower[axis] > upper[axis])
    {
      return;
    }
  }
  std::array<std::int64_t, VDimension> index = lower;
  while (true)
  {
    visit(index);
    unsigned int axis = 0;
    while (axis < VDimension)
    {
      if (++index[axis] <= upper[axis])
      {
        break;
      }
      index[axis] = lower[axis];
      ++axis;
    }
    if (axis == VDimension)
    {
      return;
    }
  }
}

template <unsigned int VDimension>
double
Dot(const std::array<double, VDimension> & a, const std::array<double, VDimension> & b)
{
  double sum = 0.0;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    sum += a[axis] * b[axis];
  }
  return sum;
}

template <unsigned int VDimension>
std::array<double, VDimension>
Difference(const std::array<double, VDimension> & a, const std::array<double, VDimension> & b)
{
  std::array<double, VDimension> result{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    result[axis] = a[axis] - b[axis];
  }
  return result;
}

inline std::array<double, 3>
Cross(const std::array<double, 3> & a, const std::array<double, 3> & b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}

/** Tolerance that lets an edge through a shared side of two elements be found by both. */
constexpr double IntersectionSlack = 1e-9;

/** Parameter t in [0, 1] along u -> w where the segment a -> b crosses it, or a negative value. */
inline double
SegmentCrossing(const std::array<double, 2> & a,
                const std::array<double, 2> & b,
                const std::array<double, 2> & u,
                const std::array<double, 2> & w)
{
  const double rx = b[0] - a[0], ry = b[1] - a[1];
  const double sx = w[0] - u[0], sy = w[1] - u[1];
  const double denominator = rx * sy - ry * sx;
  if (std::abs(denominator) < 1e-300)
  {
    return -1.0;
  }
  const double qx = u[0] - a[0], qy = u[1] - a[1];
  const double alongElement = (qx * sy - qy * sx) / denominator;
  const double alongEdge = (qx * ry - qy * rx) / denominator;
  if (alongElement < -IntersectionSlack || alongElement > 1.0 + IntersectionSlack || alongEdge < 0.0 || alongEdge > 1.0)
  {
    return -1.0;
  }
  return alongEdge;
}

/** Parameter t in [0, 1] along u -> w where the triangle (a, b, c) crosses it, or a negative value. */
inline double
TriangleCrossing(const std::array<double, 3> & a,
                 const std::array<double, 3> & b,
                 const std::array<double, 3> & c,
                 const std::array<double, 3> & u,
                 const std::array<double, 3> & w)
{
  const std::array<double, 3> edge1 = Difference<3>(b, a);
  const std::array<double, 3> edge2 = Difference<3>(c, a);
  const std::array<double, 3> direction = Difference<3>(w, u);
  const std::array<double, 3> p = Cross(direction, edge2);
  const double                determinant = Dot<3>(edge1, p);
  if (std::abs(determinant) < 1e-300)
  {
    return -1.0;
  }
  const double                inverse = 1.0 / determinant;
  const std::array<double, 3> s = Difference<3>(u, a);
  const double                beta = Dot<3>(s, p) * inverse;
  if (beta < -IntersectionSlack || beta > 1.0 + IntersectionSlack)
  {
    return -1.0;
  }
  const std::array<double, 3> q = Cross(s, edge1);
  const double                gamma = Dot<3>(direction, q) * inverse;
  if (gamma < -IntersectionSlack || beta + gamma > 1.0 + IntersectionSlack)
  {
    return -1.0;
  }
  const double t = Dot<3>(edge2, q) * inverse;
  return (t >= 0.0 && t <= 1.0) ? t : -1.0;
}
/** A function giving a point's signed offset from the element's line (2D) or plane (3D), with a slack
 * that keeps points on it (within rounding) at zero, so that no crossing is pruned by mistake. */
template <unsigned int VDimension>
auto
ElementSideFunction(const std::array<std::array<double, VDimension>, VDimension> & corners)
{
  std::array<double, VDimension> normal{};
  if constexpr (VDimension == 2)
  {
    normal = { corners[0][1] - corners[1][1], corners[1][0] - corners[0][0] };
  }
  else
  {
    normal = Cross(Difference<3>(corners[1], corners[0]), Difference<3>(corners[2], corners[0]));
  }
  const double slack = 1e-9 * std::sqrt(Dot<VDimension>(normal, normal));
  const auto   origin = corners[0];
  return [normal, slack, origin](const std::array<double, VDimension> & point) {
    const double offset = Dot<VDimension>(normal, Difference<VDimension>(point, origin));
    return std::abs(offset) <= slack ? 0.0 : offset;
  };
}
} // namespace SimplicialGridDetail
} // end namespace itk

#endif
