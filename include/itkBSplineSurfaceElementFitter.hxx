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
#ifndef itkBSplineSurfaceElementFitter_hxx
#define itkBSplineSurfaceElementFitter_hxx

#include "itkBSplineSurfaceElementFitter.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace itk
{

namespace BSplineSurfaceElementFitterDetail
{
constexpr double Pi = 3.141592653589793238462643;
}

template <unsigned int VDimension>
BSplineSurfaceElementFitter<VDimension>::BSplineSurfaceElementFitter(std::vector<PointType> points, Settings settings)
    : m_Points(std::move(points)), m_Settings(settings), m_Neighbourhood(m_Points, 3.0 * settings.unit)
{
  m_Vectors.reserve(m_Points.size());
  for (const auto & point : m_Points)
  {
    m_Vectors.emplace_back(point[0], point[1], point[2]);
  }
}

template <unsigned int VDimension>
auto
BSplineSurfaceElementFitter<VDimension>::ToPoint(const VectorType & vector) -> PointType
{
  PointType point;
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    point[axis] = vector[axis];
  }
  return point;
}

template <unsigned int VDimension>
auto
BSplineSurfaceElementFitter<VDimension>::PrincipalFrame() const -> Frame
{
  Frame frame;
  for (const auto & p : m_Vectors)
  {
    frame.centre += p;
  }
  frame.centre /= static_cast<double>(std::max<std::size_t>(1, m_Vectors.size()));
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto & p : m_Vectors)
  {
    covariance += (p - frame.centre) * (p - frame.centre).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const VectorType                                     values = solver.eigenvalues().cwiseMax(1e-12);
  // Eigenvalues ascend: the pole axis is the axis of largest spread (see the class comment).
  const VectorType pole = solver.eigenvectors().col(2);
  const VectorType first = solver.eigenvectors().col(1);
  const VectorType second = pole.cross(first);
  frame.axes.col(0) = first;
  frame.axes.col(1) = second;
  frame.axes.col(2) = pole;
  frame.extents = VectorType::Constant(m_Settings.unit);
  for (const auto & p : m_Vectors)
  {
    const VectorType local = frame.axes.transpose() * (p - frame.centre);
    frame.extents = frame.extents.cwiseMax(local.cwiseAbs());
  }
  return frame;
}

template <unsigned int VDimension>
auto
BSplineSurfaceElementFitter<VDimension>::DirectionOf(double theta, double phi) -> VectorType
{
  // theta from the south pole (-z) to the north pole (+z); phi counterclockwise about +z, so that
  // dS/du x dS/dv is outward (BSplineClosedSurface).
  return VectorType(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
}

template <unsigned int VDimension>
double
BSplineSurfaceElementFitter<VDimension>::FarthestInCone(const Frame &      frame,
                                                        const VectorType & direction,
                                                        double             cosine) const
{
  const VectorType world = frame.axes * direction;
  double           farthest = -1.0;
  for (const auto & p : m_Vectors)
  {
    const VectorType offset = p - frame.centre;
    const double     along = offset.dot(world);
    if (along > 0.0 && along >= cosine * offset.norm())
    {
      farthest = std::max(farthest, along);
    }
  }
  if (farthest > 0.0)
  {
    return farthest;
  }
  // An empty cone: the radius of the ellipsoid of the extents in that direction.
  const VectorType scaled = direction.cwiseQuotient(frame.extents);
  return 1.0 / scaled.norm();
}

template <unsigned int VDimension>
auto
BSplineSurfaceElementFitter<VDimension>::Initialise() const -> SurfaceType
{
  using BSplineSurfaceElementFitterDetail::Pi;
  SurfaceType  surface(m_Settings.meridians, m_Settings.rows);
  const Frame  frame = PrincipalFrame();
  const double latitudeStep = Pi / (m_Settings.rows + 1);
  const double longitudeStep = 2.0 * Pi / m_Settings.meridians;
  // Cones as wide as the larger of the two steps at the equator, so that neighbouring cones overlap a little and a
  // point is not missed between them.
  const double cosine = std::cos(0.75 * std::max(latitudeStep, longitudeStep));
  // A cubic B-spline lies inside its control net (by about 5% on a 12-point ring); the factor and the margin put
  // the initial surface outside the data.
  auto place = [&](const VectorType & direction) -> VectorType {
    const double radius = FarthestInCone(frame, direction, cosine);
    return frame.centre + frame.axes * (direction * (1.08 * radius + m_Settings.margin * m_Settings.unit));
  };
  auto & control = surface.GetControlPoints();
  control[surface.SouthPoleIndex()] = place(DirectionOf(0.0, 0.0));
  control[surface.NorthPoleIndex()] = place(DirectionOf(Pi, 0.0));
  for (unsigned int row = 0; row < m_Settings.rows; ++row)
  {
    const double theta = Pi * surface.GrevilleV(row + 1) / surface.GetVRange();
    for (unsigned int meridian = 0; meridian < m_Settings.meridians; ++meridian)
    {
      control[surface.RingIndex(meridian, row)] = place(DirectionOf(theta, meridian * longitudeStep));
    }
  }
  return surface;
}

template <unsigned int VDimension>
unsigned int
BSplineSurfaceElementFitter<VDimension>::SamplesPerSpan(const SurfaceType & surface, double spacing)
{
  const auto & control = surface.GetControlPoints();
  double       longest = 0.0;
  for (unsigned int row = 0; row < surface.GetRows(); ++row)
  {
    for (unsigned int meridian = 0; meridian < surface.GetMeridians(); ++meridian)
    {
      const VectorType & p = control[surface.RingIndex(meridian, row)];
      longest = std::max(longest, (control[surface.RingIndex(meridian + 1, row)] - p).norm());
      const VectorType & below =
        row == 0 ? control[surface.SouthPoleIndex()] : control[surface.RingIndex(meridian, row - 1)];
      longest = std::max(longest, (p - below).norm());
    }
  }
  // The v spans are fewer than the control rows (the poles are rows), so they are a little longer than the net's.
  const double perSpan = std::ceil(1.2 * longest / std::max(1e-9, spacing));
  return static_cast<unsigned int>(std::min(32.0, std::max(2.0, perSpan)));
}

template <unsigned int VDimension>
void
BSplineSurfaceElementFitter<VDimension>::RefineFoot(const SurfaceType & surface,
                                                    const VectorType &  target,
                                                    Foot &              foot) const
{
  // Gauss-Newton on |S(u, v) - target|^2 from the nearest sample; damped because dS/du vanishes at the poles.
  for (unsigned int step = 0; step < 3; ++step)
  {
    VectorType point, du, dv;
    surface.EvaluateWithDerivatives(foot.u, foot.v, point, du, dv);
    const VectorType residual = point - target;
    Eigen::Matrix2d  normal;
    normal << du.dot(du), du.dot(dv), du.dot(dv), dv.dot(dv);
    normal += 1e-6 * (normal.trace() + 1e-12) * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d gradient(du.dot(residual), dv.dot(residual));
    const Eigen::Vector2d change = -normal.ldlt().solve(gradient);
    Foot                  next = foot;
    next.u = foot.u + std::max(-1.0, std::min(1.0, change[0]));
    next.v = std::min(surface.GetVRange(), std::max(0.0, foot.v + std::max(-1.0, std::min(1.0, change[1]))));
    next.distance = (surface.Evaluate(next.u, next.v) - target).norm();
    if (!(next.distance < foot.distance))
    {
      return;
    }
    foot = next;
  }
}

template <unsigned int VDimension>
auto
BSplineSurfaceElementFitter<VDimension>::FeetOf(const SurfaceType &                    surface,
                                                const typename SurfaceType::Sampling & sampling) const
  -> std::vector<Foot>
{
  std::vector<PointType> samples;
  samples.reserve(sampling.points.size());
  for (const auto & p : sampling.points)
  {
    samples.push_back(ToPoint(p));
  }
  const Neighbourhood nearSamples(std::move(samples), 3.0 * m_Settings.unit);
  std::vector<Foot>   feet(m_Points.size());
  for (std::size_t i = 0; i < m_Points.size(); ++i)
  {
    double            distance = 0.0;
    const std::size_t nearest = nearSamples.Nearest(m_Points[i], distance);
    feet[i].u = sampling.parameters[nearest][0];
    feet[i].v = sampling.parameters[nearest][1];
    feet[i].distance = distance;
    RefineFoot(surface, m_Vectors[i], feet[i]);
  }
  return feet;
}

template <unsigned int VDimension>
void
BSplineSurfaceElementFitter<VDimension>::AddRow(const typename SurfaceType::Weights & weights,
                                                double                                weight,
                                                const VectorType &                    target,
                                                Eigen::MatrixXd &                     normal,
                                                Eigen::MatrixXd &                     right)
{
  for (unsigned int a = 0; a < weights.count; ++a)
  {
    const double wa = weight * weights.value[a];
    for (unsigned int b = 0; b < weights.count; ++b)
    {
      normal(weights.index[a], weights.index[b]) += wa * weights.value[b];
    }
    right.row(weights.index[a]) += wa * target.transpose();
  }
}

template <unsigned int VDimension>
void
BSplineSurfaceElementFitter<VDimension>::AddBending(const SurfaceType & surface,
                                                    double              weight,
                                                    Eigen::MatrixXd &   normal) const
{
  const unsigned int            meridians = surface.GetMeridians();
  const unsigned int            rows = surface.GetRows();
  typename SurfaceType::Weights difference;
  const VectorType              zero = VectorType::Zero();
  Eigen::MatrixXd               unused = Eigen::MatrixXd::Zero(normal.rows(), 3);
  auto                          add = [&](std::size_t a, std::size_t b, std::size_t c) {
    difference.count = 3;
    difference.index = { a, b, c };
    difference.value = { 1.0, -2.0, 1.0 };
    AddRow(difference, weight, zero, normal, unused);
  };
  for (unsigned int row = 0; row < rows; ++row)
  {
    for (unsigned int meridian = 0; meridian < meridians; ++meridian)
    {
      // Along the ring (periodic).
      add(surface.RingIndex(meridian + meridians - 1, row),
          surface.RingIndex(meridian, row),
          surface.RingIndex(meridian + 1, row));
      // Along the meridian, the poles ending it.
      const std::size_t below = row == 0 ? surface.SouthPoleIndex() : surface.RingIndex(meridian, row - 1);
      const std::size_t above = row + 1 == rows ? surface.NorthPoleIndex() : surface.RingIndex(meridian, row + 1);
      add(below, surface.RingIndex(meridian, row), above);
    }
  }
  // Across each pole: a ring point, the pole and the point half a turn away (for an odd count, the nearest one).
  for (unsigned int meridian = 0; meridian < meridians; ++meridian)
  {
    const unsigned int opposite = meridian + meridians / 2;
    add(surface.RingIndex(meridian, 0), surface.SouthPoleIndex(), surface.RingIndex(opposite, 0));
    add(surface.RingIndex(meridian, rows - 1), surface.NorthPoleIndex(), surface.RingIndex(opposite, rows - 1));
  }
}

template <unsigned int VDimension>
double
BSplineSurfaceElementFitter<VDimension>::Step(SurfaceType &                   surface,
                                              const Phase &                   phase,
                                              const std::vector<bool> &       attracting,
                                              const Neighbourhood &           targets,
                                              const std::vector<VectorType> & targetVectors) const
{
  // Correspondences for this solve: samples to their nearest target point, data points to their foot points.
  const double       unit = m_Settings.unit;
  const double       tolerance = m_Settings.tolerance;
  const auto         unknowns = static_cast<Eigen::Index>(surface.GetNumberOfControlPoints());
  const unsigned int perSpan = SamplesPerSpan(surface, unit);
  const auto         coarse = surface.Sample(std::max(2u, perSpan / 2), std::max(2u, perSpan / 2));
  // Foot points start from the nearest coarse sample (about two units apart) and Gauss-Newton finishes them.
  const auto feet = FeetOf(surface, coarse);

  Eigen::MatrixXd               normal = Eigen::MatrixXd::Zero(unknowns, unknowns);
  Eigen::MatrixXd               right = Eigen::MatrixXd::Zero(unknowns, 3);
  typename SurfaceType::Weights weights;
  const double                  sampleWeight = 1.0 / static_cast<double>(coarse.points.size());
  for (std::size_t k = 0; k < coarse.points.size(); ++k)
  {
    double            distance = 0.0;
    const std::size_t nearest = targets.Nearest(ToPoint(coarse.points[k]), distance);
    if (nearest == Neighbourhood::NoPoint)
    {
      continue;
    }
    const double ratio = distance <= tolerance ? 1.0 : tolerance / distance;
    surface.ComputeWeights(coarse.parameters[k][0], coarse.parameters[k][1], weights);
    AddRow(weights, sampleWeight * std::pow(ratio, phase.falloffPower), targetVectors[nearest], normal, right);
  }
  const double dataWeight = 1.0 / static_cast<double>(m_Points.size());
  for (std::size_t i = 0; i < m_Points.size(); ++i)
  {
    if (attracting[i] && feet[i].distance <= phase.attractionDistance)
    {
      surface.ComputeWeights(feet[i].u, feet[i].v, weights);
      AddRow(weights, dataWeight, m_Vectors[i], normal, right);
    }
  }
  // The bending rows are about 3 per control point; weigh their total as W_int against each data term's total.
  AddBending(surface, phase.smoothness / (3.0 * unknowns), normal);
  const double    damping = 1e-3 * normal.trace() / unknowns;
  Eigen::MatrixXd current(unknowns, 3);
  for (Eigen::Index c = 0; c < unknowns; ++c)
  {
    current.row(c) = surface.GetControlPoints()[c].transpose();
  }
  normal.diagonal().array() += damping;
  right += damping * current;
  const Eigen::MatrixXd solution = normal.ldlt().solve(right);
  if (!solution.allFinite())
  {
    throw std::runtime_error("the surface fit diverged (non-finite control points)");
  }
  double move = 0.0;
  for (Eigen::Index c = 0; c < unknowns; ++c)
  {
    move = std::max(move, (solution.row(c) - current.row(c)).norm());
    surface.GetControlPoints()[c] = solution.row(c).transpose();
  }
  return move / unit;
}

template <unsigned int VDimension>
auto
BSplineSurfaceElementFitter<VDimension>::Fit() const -> Result
{
  if (m_Points.size() < 4)
  {
    throw std::runtime_error("BSplineSurfaceElementFitter: too few points to fit a surface");
  }
  Result      result;
  SurfaceType surface = Initialise();
  // Phase 1, the shrink-wrap: a stiff surface comes down onto the data from outside. Stiff, because a surface
  // that may bend follows a tunnel or a hole in (each solve brings more of its wall within reach) and the
  // decomposition would never see it; the global shape is what this element is for (section 3.1: "the outer
  // contour").
  const std::vector<bool> everyPoint(m_Points.size(), true);
  const Phase             wrap{ m_Settings.wrapSmoothness,
                    m_Settings.wrapAttraction * m_Settings.tolerance,
                    m_Settings.wrapFalloff };
  unsigned int            iteration = 0;
  for (; iteration < m_Settings.wrapIterations; ++iteration)
  {
    result.lastMove = Step(surface, wrap, everyPoint, m_Neighbourhood, m_Vectors);
    if (result.lastMove < StoppingMove)
    {
      break;
    }
  }
  // Phase 2, the fit: the points the wrapped surface reached (the inliers) are fitted closely with the smaller W_int;
  // the others stay residuals, and samples are drawn only to inliers, so nothing creeps into a concavity.
  const auto              feet = Classify(surface, m_Settings.tolerance).feet;
  std::vector<bool>       inlier(m_Points.size(), false);
  std::vector<PointType>  inlierPoints;
  std::vector<VectorType> inlierVectors;
  for (std::size_t i = 0; i < m_Points.size(); ++i)
  {
    if (feet[i].distance <= m_Settings.tolerance)
    {
      inlier[i] = true;
      inlierPoints.push_back(m_Points[i]);
      inlierVectors.push_back(m_Vectors[i]);
    }
  }
  if (inlierPoints.size() >= 4)
  {
    const Neighbourhood inliers(inlierPoints, 3.0 * m_Settings.unit);
    const Phase         fit{ m_Settings.smoothness, 2.0 * m_Settings.tolerance, 4.0 };
    for (; iteration < m_Settings.wrapIterations + m_Settings.maximumIterations; ++iteration)
    {
      result.lastMove = Step(surface, fit, inlier, inliers, inlierVectors);
      if (result.lastMove < StoppingMove)
      {
        break;
      }
    }
  }
  result.iterations = iteration;
  result.surface = surface;
  return result;
}

template <unsigned int VDimension>
auto
BSplineSurfaceElementFitter<VDimension>::Classify(const SurfaceType & surface, double tolerance) const -> Classification
{
  Classification     classification;
  const unsigned int perSpan = SamplesPerSpan(surface, m_Settings.unit);
  const auto         dense = surface.Sample(perSpan, perSpan);
  classification.feet = FeetOf(surface, dense);
  std::vector<double> distances;
  distances.reserve(m_Points.size());
  for (std::size_t i = 0; i < m_Points.size(); ++i)
  {
    distances.push_back(classification.feet[i].distance);
    if (classification.feet[i].distance > tolerance)
    {
      classification.residual.push_back(i);
    }
  }
  if (!distances.empty())
  {
    classification.meanDistance =
      std::accumulate(distances.begin(), distances.end(), 0.0) / static_cast<double>(distances.size());
    std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
    classification.medianDistance = distances[distances.size() / 2];
  }
  for (std::size_t k = 0; k < dense.points.size(); ++k)
  {
    double distance = 0.0;
    m_Neighbourhood.Nearest(ToPoint(dense.points[k]), distance);
    if (distance > tolerance)
    {
      classification.badSamples.push_back(dense.points[k]);
      classification.badNormals.push_back(surface.Normal(dense.parameters[k][0], dense.parameters[k][1]));
    }
  }
  return classification;
}

} // namespace itk

#endif
