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
#ifndef itkBSplineSnakeFitter_hxx
#define itkBSplineSnakeFitter_hxx

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace itk
{

template <unsigned int VDimension>
auto
BSplineSnakeFitter<VDimension>::InitialCurve(const std::vector<PointType> & points,
                                             unsigned int                   directions,
                                             double                         margin,
                                             double                         controlPointSpacing) -> CurveType
{
  static_assert(VDimension == 2, "directions around the centre of mass are sampled in the plane");
  PointType centre;
  centre.Fill(0.0);
  for (const auto & point : points)
  {
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      centre[axis] += point[axis] / static_cast<double>(points.size());
    }
  }
  // The farthest point of each angular sector.
  constexpr double    twoPi = 6.283185307179586;
  std::vector<double> radius(directions, -1.0);
  for (const auto & point : points)
  {
    const double dx = point[0] - centre[0];
    const double dy = point[1] - centre[1];
    double       angle = std::atan2(dy, dx);
    if (angle < 0.0)
    {
      angle += twoPi;
    }
    const auto sector = std::min<std::size_t>(directions - 1, static_cast<std::size_t>(angle / twoPi * directions));
    radius[sector] = std::max(radius[sector], std::sqrt(dx * dx + dy * dy));
  }
  double found = 0.0;
  double count = 0.0;
  for (const double r : radius)
  {
    if (r >= 0.0)
    {
      found += r;
      count += 1.0;
    }
  }
  const double defaultRadius = count > 0.0 ? found / count : 1.0;
  for (double & r : radius)
  {
    r = r >= 0.0 ? r : defaultRadius;
  }
  // Each direction takes the largest radius of its two neighbours on either side: where sparse data leave a
  // direction with only an inner point, the polygon still passes outside the cloud instead of dipping in.
  std::vector<double> widened(directions);
  for (unsigned int sector = 0; sector < directions; ++sector)
  {
    widened[sector] = radius[sector];
    for (unsigned int offset = 1; offset <= 2; ++offset)
    {
      widened[sector] = std::max({ widened[sector],
                                   radius[(sector + offset) % directions],
                                   radius[(sector + directions - offset) % directions] });
    }
  }
  std::vector<PointType> polygon;
  for (unsigned int sector = 0; sector < directions; ++sector)
  {
    // The sector's middle direction at its farthest radius: a star-shaped polygon around the centre.
    const double angle = (static_cast<double>(sector) + 0.5) * twoPi / directions;
    const double r = widened[sector] + margin;
    PointType    vertex;
    vertex[0] = centre[0] + r * std::cos(angle);
    vertex[1] = centre[1] + r * std::sin(angle);
    polygon.push_back(vertex);
  }
  return CurveType::FromPolygon(polygon, controlPointSpacing);
}

template <unsigned int VDimension>
void
BSplineSnakeFitter<VDimension>::NormalEquations::Add(std::size_t row, std::size_t column, double value)
{
  for (auto & entry : rows[row])
  {
    if (entry.first == column)
    {
      entry.second += value;
      return;
    }
  }
  rows[row].emplace_back(column, value);
}

template <unsigned int VDimension>
auto
BSplineSnakeFitter<VDimension>::NormalEquations::Solve(const std::vector<PointType> & start) const
  -> std::vector<PointType>
{
  // Conjugate gradients with a diagonal preconditioner, per coordinate, from the current control points: the
  // matrix is symmetric positive definite (the damping sees to it) with at most seven entries a row.
  const std::size_t      n = rows.size();
  std::vector<PointType> solution = start;
  std::vector<double>    diagonal(n, 1.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (const auto & entry : rows[i])
    {
      if (entry.first == i && entry.second > 0.0)
      {
        diagonal[i] = entry.second;
      }
    }
  }
  auto multiply = [this, n](const std::vector<double> & x, std::vector<double> & y) {
    for (std::size_t i = 0; i < n; ++i)
    {
      double sum = 0.0;
      for (const auto & entry : rows[i])
      {
        sum += entry.second * x[entry.first];
      }
      y[i] = sum;
    }
  };
  std::vector<double> x(n), residual(n), preconditioned(n), direction(n), product(n);
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    double norm = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      x[i] = start[i][axis];
      norm += rightHandSide[i][axis] * rightHandSide[i][axis];
    }
    multiply(x, product);
    double rho = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      residual[i] = rightHandSide[i][axis] - product[i];
      preconditioned[i] = residual[i] / diagonal[i];
      direction[i] = preconditioned[i];
      rho += residual[i] * preconditioned[i];
    }
    const double goal = 1e-24 * std::max(norm, 1e-300);
    for (std::size_t iteration = 0; iteration < 4 * n + 50; ++iteration)
    {
      double residualNorm = 0.0;
      for (std::size_t i = 0; i < n; ++i)
      {
        residualNorm += residual[i] * residual[i];
      }
      if (residualNorm <= goal)
      {
        break;
      }
      multiply(direction, product);
      double curvature = 0.0;
      for (std::size_t i = 0; i < n; ++i)
      {
        curvature += direction[i] * product[i];
      }
      if (!(curvature > 0.0))
      {
        break;
      }
      const double step = rho / curvature;
      double       nextRho = 0.0;
      for (std::size_t i = 0; i < n; ++i)
      {
        x[i] += step * direction[i];
        residual[i] -= step * product[i];
        preconditioned[i] = residual[i] / diagonal[i];
        nextRho += residual[i] * preconditioned[i];
      }
      for (std::size_t i = 0; i < n; ++i)
      {
        direction[i] = preconditioned[i] + (nextRho / rho) * direction[i];
      }
      rho = nextRho;
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      solution[i][axis] = x[i];
    }
  }
  return solution;
}

template <unsigned int VDimension>
auto
BSplineSnakeFitter<VDimension>::Fit(const CurveType & initial, const NeighbourhoodType & data, Mode mode) const
  -> CurveType
{
  CurveType         curve = initial;
  const std::size_t n = curve.GetNumberOfControlPoints();
  if (n < 4)
  {
    throw std::invalid_argument("a B-snake needs at least four control points");
  }
  const auto & points = data.GetPoints();
  const double tolerance = m_Settings.tolerance;
  // Enclose: the curve first shrinks onto the cloud's outer side by the attraction field alone; then, for a few
  // solves, the data within the tolerance centre it in the noise band. Only a few, because each solve brings more
  // points within reach and the curve would creep into every cavity.
  bool         centring = mode == Mode::Refit;
  unsigned int centringSolves = 0;
  for (unsigned int iteration = 0; iteration < m_Settings.maximumIterations; ++iteration)
  {
    NormalEquations normal(n);
    double          terms = 0.0;
    auto            addTerm = [&](double t, const PointType & target, double weight) {
      const auto stencil = curve.StencilAt(t);
      for (std::size_t a = 0; a < 4; ++a)
      {
        const std::size_t row = stencil.controlPoints[a];
        for (std::size_t b = 0; b < 4; ++b)
        {
          normal.Add(row, stencil.controlPoints[b], weight * stencil.weights[a] * stencil.weights[b]);
        }
        for (unsigned int axis = 0; axis < VDimension; ++axis)
        {
          normal.rightHandSide[row][axis] += weight * stencil.weights[a] * target[axis];
        }
      }
      terms += weight;
    };
    // Curve -> data: each sample toward its nearest data point. Enclosing, a sample farther than the tolerance
    // pulls with the weight (tau / d)^2: many samples of a span between two objects have the same nearest point,
    // and full weights would gather the span's control points there; weakly pulled, the span stays taut.
    for (const double t : curve.SampleParameters(0.5 * m_Settings.unit))
    {
      double     distance = 0.0;
      const auto nearest = data.Nearest(curve.Evaluate(t), distance);
      if (nearest == NeighbourhoodType::NoPoint || (mode == Mode::Refit && distance > tolerance))
      {
        continue;
      }
      const double weight = distance <= tolerance ? 1.0 : (tolerance / distance) * (tolerance / distance);
      addTerm(t, points[nearest], weight);
    }
    // Data -> curve: each data point pulls its foot point.
    if (centring)
    {
      const FootPoints feet = FindFootPoints(curve, points);
      for (std::size_t i = 0; i < points.size(); ++i)
      {
        if (mode == Mode::Refit)
        {
          addTerm(feet.parameters[i], points[i], 1.0);
        }
        else if (feet.distances[i] < tolerance)
        {
          const double falloff = 1.0 - feet.distances[i] / tolerance;
          addTerm(feet.parameters[i], points[i], falloff * falloff);
        }
      }
      ++centringSolves;
    }
    // W_int on the control polygon's second differences, and a small damping toward the current control points
    // that keeps the system definite.
    const double bending = m_Settings.smoothness * terms / static_cast<double>(n);
    const double damping = 1e-3 * terms / static_cast<double>(n) + 1e-9;
    const auto & old = curve.GetControlPoints();
    for (std::size_t i = 0; i < n; ++i)
    {
      const std::array<std::size_t, 3> stencil = { (i + n - 1) % n, i, (i + 1) % n };
      const std::array<double, 3>      weights = { 1.0, -2.0, 1.0 };
      for (std::size_t a = 0; a < 3; ++a)
      {
        for (std::size_t b = 0; b < 3; ++b)
        {
          normal.Add(stencil[a], stencil[b], bending * weights[a] * weights[b]);
        }
      }
      normal.Add(i, i, damping);
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        normal.rightHandSide[i][axis] += damping * old[i][axis];
      }
    }
    const std::vector<PointType> solution = normal.Solve(old);
    std::vector<PointType>       moved(n);
    double                       largestMove = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        moved[i][axis] = solution[i][axis];
        if (!std::isfinite(moved[i][axis]))
        {
          throw std::runtime_error("the B-snake's fit diverged");
        }
      }
      largestMove = std::max(largestMove, moved[i].EuclideanDistanceTo(old[i]));
    }
    // A step of at most two units: a curve far from the data moves in as a front, not by jumps that would send a
    // spike through the middle of a cavity's mouth.
    const double largestStep = m_Settings.maximumStep * m_Settings.unit;
    if (largestMove > largestStep)
    {
      const double scale = largestStep / largestMove;
      for (std::size_t i = 0; i < n; ++i)
      {
        for (unsigned int axis = 0; axis < VDimension; ++axis)
        {
          moved[i][axis] = old[i][axis] + scale * (moved[i][axis] - old[i][axis]);
        }
      }
      largestMove = largestStep;
    }
    curve.SetControlPoints(std::move(moved));
    if (mode == Mode::Enclose && centringSolves >= m_Settings.centringSolves)
    {
      break;
    }
    if (largestMove < 1e-3 * m_Settings.unit)
    {
      if (centring)
      {
        break;
      }
      centring = true;
    }
  }
  return curve;
}

template <unsigned int VDimension>
auto
BSplineSnakeFitter<VDimension>::FindFootPoints(const CurveType & curve, const std::vector<PointType> & points) const
  -> FootPoints
{
  const auto              parameters = curve.SampleParameters(0.25 * m_Settings.unit);
  const NeighbourhoodType samples(curve.Sample(parameters), m_Settings.unit);
  FootPoints              feet;
  feet.parameters.resize(points.size());
  feet.distances.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    double       distance = 0.0;
    const auto   nearest = samples.Nearest(points[i], distance);
    const double t = curve.RefineClosestParameter(points[i], parameters[nearest]);
    const double refined = curve.Evaluate(t).EuclideanDistanceTo(points[i]);
    // Newton may wander to another local minimum; keep the sample's answer then.
    feet.parameters[i] = refined <= distance ? t : parameters[nearest];
    feet.distances[i] = std::min(refined, distance);
  }
  return feet;
}

template <unsigned int VDimension>
std::vector<double>
BSplineSnakeFitter<VDimension>::DistancesToCurve(const CurveType & curve, const std::vector<PointType> & points) const
{
  return FindFootPoints(curve, points).distances;
}

template <unsigned int VDimension>
auto
BSplineSnakeFitter<VDimension>::FindResiduals(const CurveType & curve, const NeighbourhoodType & data) const
  -> Residuals
{
  Residuals residuals;
  residuals.distances = DistancesToCurve(curve, data.GetPoints());
  double sum = 0.0;
  for (std::size_t i = 0; i < residuals.distances.size(); ++i)
  {
    sum += residuals.distances[i];
    if (residuals.distances[i] > m_Settings.tolerance)
    {
      residuals.residualPoints.push_back(i);
    }
  }
  residuals.meanDistance = residuals.distances.empty() ? 0.0 : sum / static_cast<double>(residuals.distances.size());
  // Runs of bad samples along the curve; a run through the parameter origin is joined to the last one.
  bool startsBad = false;
  bool previousBad = false;
  for (const double t : curve.SampleParameters(0.5 * m_Settings.unit))
  {
    const PointType sample = curve.Evaluate(t);
    double          distance = 0.0;
    data.Nearest(sample, distance);
    const bool bad = distance > m_Settings.tolerance;
    if (bad)
    {
      if (!previousBad)
      {
        startsBad = startsBad || (t == 0.0);
        residuals.badSpans.emplace_back();
        residuals.badSpanParameters.emplace_back();
      }
      residuals.badSpans.back().push_back(sample);
      residuals.badSpanParameters.back().push_back(t);
    }
    previousBad = bad;
  }
  if (startsBad && previousBad && residuals.badSpans.size() > 1)
  {
    auto & last = residuals.badSpans.back();
    last.insert(last.end(), residuals.badSpans.front().begin(), residuals.badSpans.front().end());
    residuals.badSpans.erase(residuals.badSpans.begin());
    auto & lastParameters = residuals.badSpanParameters.back();
    lastParameters.insert(
      lastParameters.end(), residuals.badSpanParameters.front().begin(), residuals.badSpanParameters.front().end());
    residuals.badSpanParameters.erase(residuals.badSpanParameters.begin());
  }
  return residuals;
}

} // namespace itk

#endif
