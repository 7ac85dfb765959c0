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
#ifndef itkBSplineCurveDecomposition_hxx
#define itkBSplineCurveDecomposition_hxx

#include "itkImage.h"
#include "itkLineCell.h"
#include "itkPointCloudClusters.h"
#include "itkPointCloudSpan.h"
#include "itkSimplicialGrid.h"
#include "itkTSurfaceModelSeeding.h"
#include "itkTSurfaceModelToMesh.h"
#include "itkTopologyAdaptiveModel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace itk
{

template <unsigned int VDimension>
BSplineCurveDecomposition<VDimension>::BSplineCurveDecomposition(std::vector<PointType> points, Settings settings)
    : m_Points(std::move(points)), m_Settings(settings)
{}

template <unsigned int VDimension>
void
BSplineCurveDecomposition<VDimension>::Run()
{
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); };
  m_Elements.clear();
  m_ElementCurves.clear();
  m_Contours.clear();
  m_StageSeconds.clear();
  CheckPoints();
  auto start = Clock::now();
  EstimateUnitAndTolerance();
  PointCloudSpan<VDimension>::RequireWithinUnits(m_Points, m_Unit);
  CheckNotOnALine();
  m_StageSeconds.emplace_back("unit", seconds(start));

  start = Clock::now();
  Group all;
  all.data.resize(m_Points.size());
  std::iota(all.data.begin(), all.data.end(), std::size_t{ 0 });
  FitElement(all, -1, 0);
  m_StageSeconds.emplace_back("elements", seconds(start));

  start = Clock::now();
  const Raster raster = ChooseRaster();
  const Mask   region = ComposeRegion(raster);
  m_StageSeconds.emplace_back("composition", seconds(start));

  start = Clock::now();
  const auto loops = TraceContours(raster, region);
  if (loops.empty())
  {
    throw std::runtime_error("the approximation found no closed contour in the points");
  }
  m_StageSeconds.emplace_back("tracing", seconds(start));

  start = Clock::now();
  RefitContours(loops);
  if (m_Contours.empty())
  {
    throw std::runtime_error("the approximation found no closed contour in the points");
  }
  RequireSamplesWithinLimit();
  m_StageSeconds.emplace_back("refit", seconds(start));
  Measure();
}

template <unsigned int VDimension>
void
BSplineCurveDecomposition<VDimension>::CheckNotOnALine() const
{
  // The spread across the principal axis: a cloud thinner than a quarter of its own spacing is a line, which no
  // closed curve approximates.
  double mx = 0.0, my = 0.0;
  for (const auto & point : m_Points)
  {
    mx += point[0];
    my += point[1];
  }
  mx /= static_cast<double>(m_Points.size());
  my /= static_cast<double>(m_Points.size());
  double cxx = 0.0, cyy = 0.0, cxy = 0.0;
  for (const auto & point : m_Points)
  {
    cxx += (point[0] - mx) * (point[0] - mx);
    cyy += (point[1] - my) * (point[1] - my);
    cxy += (point[0] - mx) * (point[1] - my);
  }
  const double n = static_cast<double>(m_Points.size());
  cxx /= n;
  cyy /= n;
  cxy /= n;
  const double smallest = 0.5 * (cxx + cyy) - std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  if (!(std::sqrt(std::max(0.0, smallest)) >= 0.25 * m_Unit))
  {
    throw std::runtime_error("the points lie on a line; a closed curve cannot approximate them");
  }
}

template <unsigned int VDimension>
void
BSplineCurveDecomposition<VDimension>::RequireSamplesWithinLimit() const
{
  // GetMesh() samples at most min(1, unit) / 2 apart, in the coordinates' own unit; the control polygons are at
  // least as long as the curves.
  double length = 0.0;
  for (const auto & contour : m_Contours)
  {
    const auto & controlPoints = contour.GetControlPoints();
    for (std::size_t i = 0; i < controlPoints.size(); ++i)
    {
      length += controlPoints[i].EuclideanDistanceTo(controlPoints[(i + 1) % controlPoints.size()]);
    }
  }
  const double samples = length / (0.5 * std::min(1.0, m_Unit));
  if (!(samples <= 5e7))
  {
    throw std::runtime_error("the curves are " + std::to_string(length) +
                             " long: sampling them once per unit length would take more than 5e7 points");
  }
}

template <unsigned int VDimension>
void
BSplineCurveDecomposition<VDimension>::CheckPoints() const
{
  if (m_Points.size() < 10)
  {
    throw std::runtime_error("a B-snake approximation needs at least 10 points, got " +
                             std::to_string(m_Points.size()));
  }
  PointType lowest = m_Points[0];
  PointType highest = m_Points[0];
  for (const auto & point : m_Points)
  {
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      if (!std::isfinite(point[axis]))
      {
        throw std::runtime_error("a point has a coordinate that is not a finite number");
      }
      lowest[axis] = std::min(lowest[axis], point[axis]);
      highest[axis] = std::max(highest[axis], point[axis]);
    }
  }
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (!(highest[axis] > lowest[axis]))
    {
      throw std::runtime_error("the points lie on a line; a closed curve cannot approximate them");
    }
  }
}

template <unsigned int VDimension>
void
BSplineCurveDecomposition<VDimension>::EstimateUnitAndTolerance()
{
  PointType lowest = m_Points[0];
  PointType highest = m_Points[0];
  for (const auto & point : m_Points)
  {
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      lowest[axis] = std::min(lowest[axis], point[axis]);
      highest[axis] = std::max(highest[axis], point[axis]);
    }
  }
  double extent = 0.0;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    extent += highest[axis] - lowest[axis];
  }
  // Points on curves: the spacing is about the extent over the number of points.
  const double                              guess = std::max(extent / static_cast<double>(m_Points.size()), 1e-9);
  const PointCloudNeighbourhood<VDimension> neighbourhood(m_Points, 2.0 * guess);
  const std::size_t                         stride = std::max<std::size_t>(1, m_Points.size() / 4000);
  m_Unit = m_Settings.unit;
  if (!(m_Unit > 0.0))
  {
    std::vector<double> nearest;
    for (std::size_t i = 0; i < m_Points.size(); i += stride)
    {
      double best = std::numeric_limits<double>::infinity();
      for (double radius = 2.0 * guess; radius <= 64.0 * guess && !std::isfinite(best); radius *= 2.0)
      {
        neighbourhood.ForEachWithin(m_Points[i], radius, [&best](std::size_t, double distance) {
          if (distance > 0.0)
          {
            best = std::min(best, distance);
          }
        });
      }
      if (std::isfinite(best))
      {
        nearest.push_back(best);
      }
    }
    if (nearest.empty())
    {
      throw std::runtime_error("the points are too sparse or all equal; give their spacing (unit)");
    }
    std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
    m_Unit = nearest[nearest.size() / 2];
  }
  {
    // The noise: the spread of the points about their local line (PCA within six units), median over the cloud.
    const double                              radius = 6.0 * m_Unit;
    const PointCloudNeighbourhood<VDimension> local(m_Points, radius);
    std::vector<double>                       spreads;
    const std::size_t                         noiseStride = std::max<std::size_t>(1, m_Points.size() / 2000);
    for (std::size_t i = 0; i < m_Points.size(); i += noiseStride)
    {
      double sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0, count = 0.0;
      local.ForEachWithin(m_Points[i], radius, [&](std::size_t j, double) {
        const double x = m_Points[j][0] - m_Points[i][0];
        const double y = m_Points[j][1] - m_Points[i][1];
        sx += x;
        sy += y;
        sxx += x * x;
        syy += y * y;
        sxy += x * y;
        count += 1.0;
      });
      if (count < 5.0)
      {
        continue;
      }
      const double cxx = sxx / count - (sx / count) * (sx / count);
      const double cyy = syy / count - (sy / count) * (sy / count);
      const double cxy = sxy / count - (sx / count) * (sy / count);
      const double smallest = 0.5 * (cxx + cyy) - std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
      spreads.push_back(std::sqrt(std::max(0.0, smallest)));
    }
    double noise = 0.0;
    if (!spreads.empty())
    {
      std::nth_element(spreads.begin(), spreads.begin() + spreads.size() / 2, spreads.end());
      noise = spreads[spreads.size() / 2];
    }
    m_Noise = noise;
  }
  m_Tolerance = m_Settings.tolerance > 0.0 ? m_Settings.tolerance : std::max(2.5 * m_Unit, 2.5 * m_Noise);
}

template <unsigned int VDimension>
long
BSplineCurveDecomposition<VDimension>::FitElement(const Group & group, long parent, unsigned int depth)
{
  const std::vector<PointType>              points = GroupPoints(group);
  const PointCloudNeighbourhood<VDimension> neighbourhood(points, 2.0 * m_Unit);
  const FitterType                          fitter = MakeFitter();
  const unsigned int                        directions =
    static_cast<unsigned int>(std::min<std::size_t>(64, std::max<std::size_t>(16, points.size() / 8)));
  const CurveType initial = FitterType::InitialCurve(points, directions, 2.0 * m_Unit, ElementControlPointSpacing());
  const CurveType curve = fitter.Fit(initial, neighbourhood, FitterType::Mode::Enclose);

  BSplineElement element;
  element.parent = parent;
  element.depth = depth;
  element.points = group.data.size();
  element.controlPoints = curve.GetNumberOfControlPoints();
  element.sign = parent < 0 ? 1 : SignInside(curve, m_ElementCurves[static_cast<std::size_t>(parent)]);
  const auto distances = fitter.DistancesToCurve(curve, points);
  double     sum = 0.0;
  for (std::size_t i = 0; i < group.data.size(); ++i)
  {
    sum += distances[i];
  }
  element.meanDistance = group.data.empty() ? 0.0 : sum / static_cast<double>(group.data.size());
  m_Elements.push_back(element);
  m_ElementCurves.push_back(curve);
  const long index = static_cast<long>(m_Elements.size()) - 1;
  if (depth < m_Settings.maximumDepth)
  {
    for (const Group & child : ChildGroups(group, curve))
    {
      FitElement(child, index, depth + 1);
    }
  }
  return index;
}

template <unsigned int VDimension>
auto
BSplineCurveDecomposition<VDimension>::GroupPoints(const Group & group) const -> std::vector<PointType>
{
  std::vector<PointType> points;
  points.reserve(group.data.size() + group.spans.size());
  for (const std::size_t index : group.data)
  {
    points.push_back(m_Points[index]);
  }
  points.insert(points.end(), group.spans.begin(), group.spans.end());
  return points;
}

template <unsigned int VDimension>
auto
BSplineCurveDecomposition<VDimension>::MakeFitter() const -> FitterType
{
  typename FitterType::Settings settings;
  settings.unit = m_Unit;
  settings.tolerance = m_Tolerance;
  settings.smoothness = m_Settings.smoothness;
  return FitterType(settings);
}

template <unsigned int VDimension>
std::size_t
BSplineCurveDecomposition<VDimension>::MinimumClusterPoints() const
{
  return m_Settings.minimumClusterPoints > 0
           ? m_Settings.minimumClusterPoints
           : std::max<std::size_t>(8, static_cast<std::size_t>(2.0 * m_Tolerance / m_Unit));
}

template <unsigned int VDimension>
double
BSplineCurveDecomposition<VDimension>::ElementControlPointSpacing() const
{
  // Noisy data need a stiffer curve: control points at least two tolerances apart.
  return std::max(m_Settings.controlPointSpacing * m_Unit, 2.0 * m_Tolerance);
}

template <unsigned int VDimension>
auto
BSplineCurveDecomposition<VDimension>::ChildGroups(const Group & group, const CurveType & curve) const
  -> std::vector<Group>
{
  const std::vector<PointType>              points = GroupPoints(group);
  const PointCloudNeighbourhood<VDimension> neighbourhood(points, 2.0 * m_Unit);
  const auto                                residuals = MakeFitter().FindResiduals(curve, neighbourhood);

  // The residual points (data and the parent's spans) in clusters; a bad span joins the clusters near it (section
  // 3.1: "for each span, we check whether there is a group of residual data points associated with it"), and a
  // span with none is acceptable.
  std::vector<PointType> residualPoints;
  for (const std::size_t i : residuals.residualPoints)
  {
    residualPoints.push_back(points[i]);
  }
  const double             link = std::max(3.0 * m_Unit, 3.0 * m_Tolerance);
  const auto               clusters = PointCloudClusters<VDimension>::Find(residualPoints, link);
  std::vector<std::size_t> clusterOfPoint(residualPoints.size());
  for (std::size_t c = 0; c < clusters.size(); ++c)
  {
    for (const std::size_t i : clusters[c])
    {
      clusterOfPoint[i] = c;
    }
  }
  std::vector<std::size_t> root(clusters.size());
  std::iota(root.begin(), root.end(), std::size_t{ 0 });
  auto find = [&root](std::size_t c) {
    while (root[c] != c)
    {
      root[c] = root[root[c]];
      c = root[c];
    }
    return c;
  };
  const PointCloudNeighbourhood<VDimension> residualIndex(residualPoints, link);
  const double                              association = 2.0 * m_Tolerance + 2.0 * m_Unit;
  std::vector<long>                         clusterOfSpan(residuals.badSpans.size(), -1);
  for (std::size_t s = 0; s < residuals.badSpans.size(); ++s)
  {
    for (const PointType & sample : residuals.badSpans[s])
    {
      residualIndex.ForEachWithin(sample, association, [&](std::size_t i, double) {
        const std::size_t c = find(clusterOfPoint[i]);
        if (clusterOfSpan[s] < 0)
        {
          clusterOfSpan[s] = static_cast<long>(c);
        }
        const std::size_t joined = find(static_cast<std::size_t>(clusterOfSpan[s]));
        root[std::max(c, joined)] = std::min(c, joined);
      });
    }
  }
  std::vector<Group> groups(clusters.size());
  for (std::size_t i = 0; i < residualPoints.size(); ++i)
  {
    const std::size_t point = residuals.residualPoints[i];
    Group &           group_ = groups[find(clusterOfPoint[i])];
    if (point < group.data.size())
    {
      group_.data.push_back(group.data[point]);
    }
    else
    {
      group_.spans.push_back(residualPoints[i]);
    }
  }
  for (std::size_t s = 0; s < residuals.badSpans.size(); ++s)
  {
    if (clusterOfSpan[s] >= 0)
    {
      // The span moves out through the parent's skin by tau, so that a child taken away opens the mouth it
      // spans instead of leaving a sliver across it.
      auto &       spans = groups[find(static_cast<std::size_t>(clusterOfSpan[s]))].spans;
      const double outward = curve.SignedArea(m_Unit) > 0.0 ? 1.0 : -1.0;
      for (const double t : residuals.badSpanParameters[s])
      {
        auto tangent = curve.Derivative(t);
        tangent.Normalize();
        PointType moved = curve.Evaluate(t);
        moved[0] += outward * m_Tolerance * tangent[1];
        moved[1] -= outward * m_Tolerance * tangent[0];
        spans.push_back(moved);
      }
    }
  }
  const std::size_t  minimum = MinimumClusterPoints();
  std::vector<Group> children;
  for (Group & child : groups)
  {
    // A group as large as its parent would not make progress.
    if (child.data.size() >= minimum && child.data.size() * 10 < group.data.size() * 9)
    {
      children.push_back(std::move(child));
    }
  }
  return children;
}

template <unsigned int VDimension>
int
BSplineCurveDecomposition<VDimension>::SignInside(const CurveType & child, const CurveType & parent) const
{
  // By area: the share of the child's inside (on a grid of about 64 x 64 points over its box) that lies inside
  // the parent. Its outline would mislead: a child's mouth reaches through the parent's skin on purpose.
  const auto childPolygon = child.Sample(child.SampleParameters(0.5 * m_Unit));
  const auto parentPolygon = parent.Sample(parent.SampleParameters(0.5 * m_Unit));
  PointType  lowest = childPolygon[0];
  PointType  highest = childPolygon[0];
  for (const auto & point : childPolygon)
  {
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      lowest[axis] = std::min(lowest[axis], point[axis]);
      highest[axis] = std::max(highest[axis], point[axis]);
    }
  }
  std::size_t inChild = 0;
  std::size_t inBoth = 0;
  for (int row = 0; row < 64; ++row)
  {
    for (int column = 0; column < 64; ++column)
    {
      PointType q;
      q[0] = lowest[0] + (column + 0.5) / 64.0 * (highest[0] - lowest[0]);
      q[1] = lowest[1] + (row + 0.5) / 64.0 * (highest[1] - lowest[1]);
      if (InsidePolygon(childPolygon, q))
      {
        ++inChild;
        inBoth += InsidePolygon(parentPolygon, q) ? 1u : 0u;
      }
    }
  }
  return 2 * inBoth > inChild ? -1 : 1;
}

template <unsigned int VDimension>
bool
BSplineCurveDecomposition<VDimension>::InsidePolygon(const std::vector<PointType> & polygon, const PointType & q)
{
  bool odd = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++)
  {
    const PointType & a = polygon[i];
    const PointType & b = polygon[j];
    if ((a[1] > q[1]) != (b[1] > q[1]) && q[0] < (b[0] - a[0]) * (q[1] - a[1]) / (b[1] - a[1]) + a[0])
    {
      odd = !odd;
    }
  }
  return odd;
}

template <unsigned int VDimension>
auto
BSplineCurveDecomposition<VDimension>::ChooseRaster() const -> Raster
{
  PointType lowest;
  PointType highest;
  lowest.Fill(std::numeric_limits<double>::infinity());
  highest.Fill(-std::numeric_limits<double>::infinity());
  for (const auto & curve : m_ElementCurves)
  {
    // A B-spline lies in the convex hull of its control points.
    for (const auto & point : curve.GetControlPoints())
    {
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        lowest[axis] = std::min(lowest[axis], point[axis]);
        highest[axis] = std::max(highest[axis], point[axis]);
      }
    }
  }
  Raster       raster;
  const double area = (highest[0] - lowest[0]) * (highest[1] - lowest[1]);
  raster.spacing = std::max(m_Unit / 3.0, std::sqrt(area / 4e6));
  const double margin = m_Tolerance + 4.0 * raster.spacing;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    raster.origin[axis] = lowest[axis] - margin;
    raster.size[axis] =
      static_cast<std::size_t>(std::ceil((highest[axis] - lowest[axis] + 2.0 * margin) / raster.spacing)) + 1;
  }
  return raster;
}

template <unsigned int VDimension>
auto
BSplineCurveDecomposition<VDimension>::ComposeRegion(const Raster & raster) const -> Mask
{
  Mask region(raster.size[0] * raster.size[1], 0);
  for (std::size_t element = 0; element < m_Elements.size(); ++element)
  {
    if (m_Elements[element].parent < 0)
    {
      const Mask root = ElementRegion(raster, element);
      for (std::size_t i = 0; i < region.size(); ++i)
      {
        region[i] = static_cast<std::uint8_t>(region[i] | root[i]);
      }
    }
  }
  return region;
}

template <unsigned int VDimension>
auto
BSplineCurveDecomposition<VDimension>::ElementRegion(const Raster & raster, std::size_t element) const -> Mask
{
  Mask region = Fill(raster, m_ElementCurves[element]);
  for (std::size_t child = element + 1; child < m_Elements.size(); ++child)
  {
    if (m_Elements[child].parent != static_cast<long>(element))
    {
      continue;
    }
    Mask part = ElementRegion(raster, child);
    Widen(raster, part, 0.5 * m_Tolerance);
    const bool subtract = m_Elements[child].sign < 0;
    for (std::size_t i = 0; i < region.size(); ++i)
    {
      region[i] = static_cast<std::uint8_t>(subtract ? (region[i] & (part[i] ^ 1u)) : (region[i] | part[i]));
    }
  }
  return region;
}

template <unsigned int VDimension>
auto
BSplineCurveDecomposition<VDimension>::Fill(const Raster & raster, const CurveType & curve) const -> Mask
{
  // Even-odd scanlines through the pixel centres of the curve's dense polygon.
  const auto                       polygon = curve.Sample(curve.SampleParameters(0.5 * raster.spacing));
  Mask                             mask(raster.size[0] * raster.size[1], 0);
  std::vector<std::vector<double>> crossings(raster.size[1]);
  for (std::size_t i = 0; i < polygon.size(); ++i)
  {
    const PointType & a = polygon[i];
    const PointType & b = polygon[(i + 1) % polygon.size()];
    const double      ya = (a[1] - raster.origin[1]) / raster.spacing;
    const double      yb = (b[1] - raster.origin[1]) / raster.spacing;
    if (ya == yb)
    {
      continue;
    }
    const double low = std::min(ya, yb);
    const double high = std::max(ya, yb);
    for (auto row = static_cast<long>(std::ceil(low)); static_cast<double>(row) < high; ++row)
    {
      if (row < 0 || row >= static_cast<long>(raster.size[1]))
      {
        continue;
      }
      const double fraction = (static_cast<double>(row) - ya) / (yb - ya);
      const double x = (a[0] - raster.origin[0]) / raster.spacing + fraction * (b[0] - a[0]) / raster.spacing;
      crossings[static_cast<std::size_t>(row)].push_back(x);
    }
  }
  for (std::size_t row = 0; row < raster.size[1]; ++row)
  {
    auto & xs = crossings[row];
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
    {
      const auto first = static_cast<long>(std::max(0.0, std::ceil(xs[k])));
      const auto last = static_cast<long>(std::min(static_cast<double>(raster.size[0] - 1), std::floor(xs[k + 1])));
      for (long column = first; column <= last; ++column)
      {
        mask[row * raster.size[0] + static_cast<std::size_t>(column)] = 1;
      }
    }
  }
  return mask;
}

template <unsigned int VDimension>
void
BSplineCurveDecomposition<VDimension>::Widen(const Raster & raster, Mask & mask, double distance) const
{
  // A 3-4 chamfer distance to the mask, two passes; pixels within `distance` join it.
  const std::size_t         width = raster.size[0];
  const std::size_t         height = raster.size[1];
  constexpr unsigned int    far = std::numeric_limits<unsigned int>::max() / 2;
  std::vector<unsigned int> chamfer(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i)
  {
    chamfer[i] = mask[i] ? 0u : far;
  }
  auto relax = [&](std::size_t i, long dx, long dy, std::size_t x, std::size_t y, unsigned int step) {
    const long nx = static_cast<long>(x) + dx;
    const long ny = static_cast<long>(y) + dy;
    if (nx >= 0 && ny >= 0 && nx < static_cast<long>(width) && ny < static_cast<long>(height))
    {
      chamfer[i] =
        std::min(chamfer[i], chamfer[static_cast<std::size_t>(ny) * width + static_cast<std::size_t>(nx)] + step);
    }
  };
  for (std::size_t y = 0; y < height; ++y)
  {
    for (std::size_t x = 0; x < width; ++x)
    {
      const std::size_t i = y * width + x;
      relax(i, -1, 0, x, y, 3);
      relax(i, 0, -1, x, y, 3);
      relax(i, -1, -1, x, y, 4);
      relax(i, 1, -1, x, y, 4);
    }
  }
  for (std::size_t y = height; y-- > 0;)
  {
    for (std::size_t x = width; x-- > 0;)
    {
      const std::size_t i = y * width + x;
      relax(i, 1, 0, x, y, 3);
      relax(i, 0, 1, x, y, 3);
      relax(i, 1, 1, x, y, 4);
      relax(i, -1, 1, x, y, 4);
    }
  }
  const double limit = 3.0 * distance / raster.spacing;
  for (std::size_t i = 0; i < mask.size(); ++i)
  {
    mask[i] = static_cast<double>(chamfer[i]) <= limit ? 1 : 0;
  }
}

template <unsigned int VDimension>
auto
BSplineCurveDecomposition<VDimension>::TraceContours(const Raster & raster, const Mask & region) const
  -> std::vector<std::vector<PointType>>
{
  using LabelImage = Image<unsigned char, VDimension>;
  auto                                  labels = LabelImage::New();
  typename LabelImage::RegionType       imageRegion;
  typename LabelImage::SpacingType      spacing;
  std::array<std::uint64_t, VDimension> size{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    imageRegion.SetSize(axis, raster.size[axis]);
    spacing[axis] = raster.spacing;
    size[axis] = raster.size[axis];
  }
  labels->SetRegions(imageRegion);
  labels->SetOrigin(raster.origin);
  labels->SetSpacing(spacing);
  labels->Allocate();
  std::copy(region.begin(), region.end(), labels->GetBufferPointer());
  // The raster's border stays outside so that every loop closes inside it.
  for (std::size_t x = 0; x < raster.size[0]; ++x)
  {
    labels->GetBufferPointer()[x] = 0;
    labels->GetBufferPointer()[(raster.size[1] - 1) * raster.size[0] + x] = 0;
  }
  for (std::size_t y = 0; y < raster.size[1]; ++y)
  {
    labels->GetBufferPointer()[y * raster.size[0]] = 0;
    labels->GetBufferPointer()[y * raster.size[0] + raster.size[0] - 1] = 0;
  }
  SimplicialGrid<VDimension> grid;
  grid.SetFromImageGeometry(
    labels->GetOrigin(), labels->GetSpacing(), labels->GetDirection(), size, labels->GetSpacing());
  auto model = TopologyAdaptiveModel<VDimension>::New();
  model->SetGrid(grid);
  TSurfaceModelSeeding<VDimension>::FromLabelImage(*model, labels.GetPointer());
  const auto mesh = TSurfaceModelToMesh<VDimension>::Build(*model);

  // Each line cell runs head to tail; walk point to point.
  std::unordered_map<typename MeshType::PointIdentifier, typename MeshType::PointIdentifier> next;
  for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
  {
    const auto * ids = cell.Value()->GetPointIds();
    next[ids[0]] = ids[1];
  }
  std::vector<std::vector<PointType>>                          loops;
  std::unordered_map<typename MeshType::PointIdentifier, bool> visited;
  for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
  {
    auto current = cell.Value()->GetPointIds()[0];
    if (visited[current])
    {
      continue;
    }
    std::vector<PointType> loop;
    while (!visited[current])
    {
      visited[current] = true;
      loop.push_back(mesh->GetPoint(current));
      const auto found = next.find(current);
      if (found == next.end())
      {
        break;
      }
      current = found->second;
    }
    if (loop.size() >= 8)
    {
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

template <unsigned int VDimension>
void
BSplineCurveDecomposition<VDimension>::RefitContours(const std::vector<std::vector<PointType>> & loops)
{
  // Each data point near a traced loop belongs to the nearest loop.
  std::vector<PointType>   vertices;
  std::vector<std::size_t> loopOfVertex;
  for (std::size_t l = 0; l < loops.size(); ++l)
  {
    vertices.insert(vertices.end(), loops[l].begin(), loops[l].end());
    loopOfVertex.insert(loopOfVertex.end(), loops[l].size(), l);
  }
  const PointCloudNeighbourhood<VDimension> traced(vertices, 2.0 * m_Unit);
  std::vector<std::vector<PointType>>       dataOfLoop(loops.size());
  const double                              reach = 1.5 * m_Tolerance + 2.0 * m_Unit;
  for (const auto & point : m_Points)
  {
    double     distance = 0.0;
    const auto nearest = traced.Nearest(point, distance);
    if (distance <= reach)
    {
      dataOfLoop[loopOfVertex[nearest]].push_back(point);
    }
  }
  const FitterType fitter = MakeFitter();
  for (std::size_t l = 0; l < loops.size(); ++l)
  {
    // A loop with fewer data points than an element needs is a sliver of the composition (where two elements'
    // fits cross), not a contour of the data.
    if (dataOfLoop[l].size() < MinimumClusterPoints())
    {
      continue;
    }
    const PointCloudNeighbourhood<VDimension> data(dataOfLoop[l], 2.0 * m_Unit);
    const double spacing = std::max(m_Settings.refitControlPointSpacing * m_Unit, 4.0 * m_Noise);
    m_Contours.push_back(fitter.Fit(CurveType::FromPolygon(loops[l], spacing), data, FitterType::Mode::Refit));
  }
}

template <unsigned int VDimension>
void
BSplineCurveDecomposition<VDimension>::Measure()
{
  m_Objects = 0;
  m_Holes = 0;
  std::vector<PointType> samples;
  for (const auto & contour : m_Contours)
  {
    (contour.SignedArea(0.5 * m_Unit) > 0.0 ? m_Objects : m_Holes) += 1;
    const auto points = contour.Sample(contour.SampleParameters(0.25 * m_Unit));
    samples.insert(samples.end(), points.begin(), points.end());
  }
  const FitterType fitter = MakeFitter();
  double           sum = 0.0;
  m_MaximumDistance = 0.0;
  std::vector<double> best(m_Points.size(), std::numeric_limits<double>::infinity());
  for (const auto & contour : m_Contours)
  {
    const auto distances = fitter.DistancesToCurve(contour, m_Points);
    for (std::size_t i = 0; i < m_Points.size(); ++i)
    {
      best[i] = std::min(best[i], distances[i]);
    }
  }
  for (const double distance : best)
  {
    sum += distance;
    m_MaximumDistance = std::max(m_MaximumDistance, distance);
  }
  m_MeanDistance = sum / static_cast<double>(m_Points.size());
}

template <unsigned int VDimension>
auto
BSplineCurveDecomposition<VDimension>::GetMesh() const -> typename MeshType::Pointer
{
  using LineType = LineCell<typename MeshType::CellType>;
  auto                               mesh = MeshType::New();
  typename MeshType::PointIdentifier pointId = 0;
  typename MeshType::CellIdentifier  cellId = 0;
  const double                       spacing = 0.5 * std::min(1.0, m_Unit);
  for (const auto & contour : m_Contours)
  {
    const auto points = contour.Sample(contour.SampleParameters(spacing));
    const auto first = pointId;
    for (const auto & point : points)
    {
      mesh->SetPoint(pointId++, point);
    }
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      typename MeshType::CellAutoPointer cell;
      cell.TakeOwnership(new LineType);
      cell->SetPointId(0, first + i);
      cell->SetPointId(1, first + (i + 1) % points.size());
      mesh->SetCell(cellId++, cell);
    }
  }
  return mesh;
}

} // namespace itk

#endif
