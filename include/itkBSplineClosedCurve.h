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
#ifndef itkBSplineClosedCurve_h
#define itkBSplineClosedCurve_h

#include "itkPoint.h"
#include "itkVector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace itk
{

/** \class BSplineClosedCurve
 * \brief A closed uniform cubic B-spline curve: the B-snake of Liao and Medioni (section 3.2, after Menet et al.).
 *
 * n control points c_0 ... c_{n-1} (n >= 4) and a parameter t in [0, n): span i = floor(t) with local u = t - i is
 * C(t) = sum_k B_k(u) c_{(i - 1 + k) mod n}, k = 0..3, with the uniform cubic basis B_0 = (1 - u)^3 / 6,
 * B_1 = (3u^3 - 6u^2 + 4) / 6, B_2 = (-3u^3 + 3u^2 + 3u + 1) / 6, B_3 = u^3 / 6. The curve is C^2 everywhere and
 * each point depends on four control points, which is what makes the fit a banded least-squares problem.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension = 2>
class ITK_TEMPLATE_EXPORT BSplineClosedCurve
{
public:
  using PointType = Point<double, VDimension>;
  using VectorType = Vector<double, VDimension>;

  /** The four control points a parameter depends on and their weights. */
  struct Stencil
  {
    std::array<std::size_t, 4> controlPoints{};
    std::array<double, 4>      weights{};
  };

  BSplineClosedCurve() = default;
  explicit BSplineClosedCurve(std::vector<PointType> controlPoints) : m_ControlPoints(std::move(controlPoints)) {}

  /** A curve whose control points lie evenly along a closed polygon, about `spacing` apart and at least
   * `minimum` of them: the control polygon of a dense polygon is close to its curve, so this starts a fit on it. */
  static BSplineClosedCurve
  FromPolygon(const std::vector<PointType> & polygon, double spacing, std::size_t minimum = 8)
  {
    double perimeter = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i)
    {
      perimeter += polygon[i].EuclideanDistanceTo(polygon[(i + 1) % polygon.size()]);
    }
    const auto             count = std::max(minimum, static_cast<std::size_t>(std::round(perimeter / spacing)));
    std::vector<PointType> controlPoints;
    std::size_t            edge = 0;
    double                 walked = 0.0;
    for (std::size_t k = 0; k < count; ++k)
    {
      const double along = perimeter * static_cast<double>(k) / static_cast<double>(count);
      while (edge + 1 < polygon.size() && walked + polygon[edge].EuclideanDistanceTo(polygon[edge + 1]) < along)
      {
        walked += polygon[edge].EuclideanDistanceTo(polygon[edge + 1]);
        ++edge;
      }
      const PointType & a = polygon[edge];
      const PointType & b = polygon[(edge + 1) % polygon.size()];
      const double      length = a.EuclideanDistanceTo(b);
      const double      fraction = length > 0.0 ? std::min(1.0, (along - walked) / length) : 0.0;
      PointType         point;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        point[axis] = a[axis] + fraction * (b[axis] - a[axis]);
      }
      controlPoints.push_back(point);
    }
    return BSplineClosedCurve(controlPoints);
  }

  std::size_t
  GetNumberOfControlPoints() const
  {
    return m_ControlPoints.size();
  }

  const std::vector<PointType> &
  GetControlPoints() const
  {
    return m_ControlPoints;
  }

  void
  SetControlPoints(std::vector<PointType> controlPoints)
  {
    m_ControlPoints = std::move(controlPoints);
  }

  /** The parameter range is [0, n). */
  double
  GetParameterLength() const
  {
    return static_cast<double>(m_ControlPoints.size());
  }

  Stencil
  StencilAt(double t) const
  {
    const std::size_t n = m_ControlPoints.size();
    const double      wrapped = Wrap(t);
    const auto        span = std::min(static_cast<std::size_t>(wrapped), n - 1);
    const double      u = wrapped - static_cast<double>(span);
    const double      v = 1.0 - u;
    Stencil           stencil;
    stencil.weights = { v * v * v / 6.0,
                        (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0,
                        (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) / 6.0,
                        u * u * u / 6.0 };
    for (std::size_t k = 0; k < 4; ++k)
    {
      stencil.controlPoints[k] = (span + n - 1 + k) % n;
    }
    return stencil;
  }

  PointType
  Evaluate(double t) const
  {
    return Combine(StencilAt(t));
  }

  /** dC/dt. */
  VectorType
  Derivative(double t) const
  {
    const std::size_t           n = m_ControlPoints.size();
    const double                wrapped = Wrap(t);
    const auto                  span = std::min(static_cast<std::size_t>(wrapped), n - 1);
    const double                u = wrapped - static_cast<double>(span);
    const std::array<double, 4> weights = {
      -(1.0 - u) * (1.0 - u) / 2.0, (3.0 * u * u - 4.0 * u) / 2.0, (-3.0 * u * u + 2.0 * u + 1.0) / 2.0, u * u / 2.0
    };
    VectorType derivative{};
    derivative.Fill(0.0);
    for (std::size_t k = 0; k < 4; ++k)
    {
      derivative += m_ControlPoints[(span + n - 1 + k) % n].GetVectorFromOrigin() * weights[k];
    }
    return derivative;
  }

  /** The curve's parameters sampled so that consecutive points are at most `spacing` apart (a bound from the
   * control polygon's spans, which are never shorter than the curve's). */
  std::vector<double>
  SampleParameters(double spacing) const
  {
    std::vector<double> parameters;
    const std::size_t   n = m_ControlPoints.size();
    for (std::size_t span = 0; span < n; ++span)
    {
      // A span's arc is at most the polygon of its four control points' three legs, over 2 (the basis averages).
      double legs = 0.0;
      for (std::size_t k = 0; k < 3; ++k)
      {
        legs += m_ControlPoints[(span + n - 1 + k) % n].EuclideanDistanceTo(m_ControlPoints[(span + n + k) % n]);
      }
      const auto pieces = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(legs / spacing)));
      for (std::size_t piece = 0; piece < pieces; ++piece)
      {
        parameters.push_back(static_cast<double>(span) + static_cast<double>(piece) / static_cast<double>(pieces));
      }
    }
    return parameters;
  }

  std::vector<PointType>
  Sample(const std::vector<double> & parameters) const
  {
    std::vector<PointType> points;
    points.reserve(parameters.size());
    for (const double t : parameters)
    {
      points.push_back(Evaluate(t));
    }
    return points;
  }

  /** The parameter of the curve point nearest `point`, refined by Newton steps from `start`. */
  double
  RefineClosestParameter(const PointType & point, double start) const
  {
    double t = start;
    for (unsigned int iteration = 0; iteration < 4; ++iteration)
    {
      const VectorType offset = Evaluate(t) - point;
      const VectorType first = Derivative(t);
      const double     step = 1e-4;
      const VectorType second = (Derivative(t + step) - Derivative(t - step)) / (2.0 * step);
      const double     gradient = offset * first;
      const double     curvature = first * first + offset * second;
      if (!(curvature > 0.0))
      {
        break;
      }
      const double change = std::max(-0.5, std::min(0.5, gradient / curvature));
      t -= change;
      if (std::abs(change) < 1e-7)
      {
        break;
      }
    }
    return Wrap(t);
  }

  /** Twice the signed area enclosed (2D): positive when the curve runs counter-clockwise. Sampled. */
  double
  SignedArea(double spacing) const
  {
    static_assert(VDimension == 2, "the enclosed area is a 2D notion");
    const auto points = Sample(SampleParameters(spacing));
    double     twice = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      const PointType & a = points[i];
      const PointType & b = points[(i + 1) % points.size()];
      twice += a[0] * b[1] - a[1] * b[0];
    }
    return 0.5 * twice;
  }

private:
  double
  Wrap(double t) const
  {
    const double length = GetParameterLength();
    double       wrapped = std::fmod(t, length);
    if (wrapped < 0.0)
    {
      wrapped += length;
    }
    return wrapped >= length ? 0.0 : wrapped;
  }

  PointType
  Combine(const Stencil & stencil) const
  {
    PointType point;
    point.Fill(0.0);
    for (std::size_t k = 0; k < 4; ++k)
    {
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        point[axis] += stencil.weights[k] * m_ControlPoints[stencil.controlPoints[k]][axis];
      }
    }
    return point;
  }

  std::vector<PointType> m_ControlPoints{};
};

} // namespace itk

#endif
