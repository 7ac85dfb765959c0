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
#ifndef itkBSplineSurfaceDecomposition_hxx
#define itkBSplineSurfaceDecomposition_hxx

#include "itkBSplineSurfaceDecomposition.h"
#include "itkImage.h"
#include "itkSimplicialGrid.h"
#include "itkTSurfaceModelSeeding.h"
#include "itkTSurfaceModelToMesh.h"
#include "itkTopologyAdaptiveModel.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace itk
{

namespace BSplineSurfaceDecompositionDetail
{
using BSplineElementJunctionsDetail::ToPoint;

/** Seconds since `start`. */
inline double
SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
} // namespace BSplineSurfaceDecompositionDetail

template <unsigned int VDimension>
BSplineSurfaceDecomposition<VDimension>::BSplineSurfaceDecomposition(std::vector<PointType> points, Settings settings)
    : m_Points(std::move(points)), m_Settings(settings)
{}

template <unsigned int VDimension>
void
BSplineSurfaceDecomposition<VDimension>::AddSeconds(const std::string & stage, double seconds)
{
  for (auto & entry : m_StageSeconds)
  {
    if (entry.first == stage)
    {
      entry.second += seconds;
      return;
    }
  }
  m_StageSeconds.emplace_back(stage, seconds);
}

template <unsigned int VDimension>
void
BSplineSurfaceDecomposition<VDimension>::CheckInput() const
{
  if (m_Points.size() < 20)
  {
    throw std::runtime_error("at least 20 points are needed to approximate a surface, got " +
                             std::to_string(m_Points.size()));
  }
  VectorType centre = VectorType::Zero();
  for (const auto & p : m_Points)
  {
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      if (!std::isfinite(p[axis]))
      {
        throw std::runtime_error("the points have a NaN or infinite coordinate");
      }
    }
    centre += VectorType(p[0], p[1], p[2]);
  }
  centre /= static_cast<double>(m_Points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto & p : m_Points)
  {
    const VectorType offset = VectorType(p[0], p[1], p[2]) - centre;
    covariance += offset * offset.transpose();
  }
  const VectorType values = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues();
  // The spread across the thinnest axis against the widest: 1e-4 of it is a plane up to rounding.
  if (!(values[2] > 0.0) || std::sqrt(std::max(0.0, values[0]) / values[2]) < 1e-4)
  {
    throw std::runtime_error("the points are degenerate (all on a plane, a line or one point): no closed surface");
  }
}

template <unsigned int VDimension>
double
BSplineSurfaceDecomposition<VDimension>::MedianSpacing() const
{
  // A bucket about the mean spacing of points on the bounding box's surface; the nearest other point is searched
  // in growing balls. At most 4000 points, evenly spread over the list, are probed.
  VectorType lowest = VectorType::Constant(std::numeric_limits<double>::max());
  VectorType highest = -lowest;
  for (const auto & p : m_Points)
  {
    const VectorType v(p[0], p[1], p[2]);
    lowest = lowest.cwiseMin(v);
    highest = highest.cwiseMax(v);
  }
  const VectorType                 extent = (highest - lowest).cwiseMax(1e-12);
  const double                     area = 2.0 * (extent[0] * extent[1] + extent[1] * extent[2] + extent[0] * extent[2]);
  const double                     guess = std::max(1e-9, std::sqrt(area / static_cast<double>(m_Points.size())));
  const PointCloudNeighbourhood<3> neighbourhood(m_Points, guess);
  const std::size_t                stride = std::max<std::size_t>(1, m_Points.size() / 4000);
  std::vector<double>              spacings;
  for (std::size_t i = 0; i < m_Points.size(); i += stride)
  {
    double radius = guess;
    double best = std::numeric_limits<double>::infinity();
    for (unsigned int attempt = 0; attempt < 20 && !std::isfinite(best); ++attempt, radius *= 2.0)
    {
      neighbourhood.ForEachWithin(m_Points[i], radius, [&](std::size_t j, double distance) {
        if (j != i && distance > 0.0)
        {
          best = std::min(best, distance);
        }
      });
    }
    if (std::isfinite(best))
    {
      spacings.push_back(best);
    }
  }
  if (spacings.empty())
  {
    throw std::runtime_error("the points have no spacing (all at one place)");
  }
  std::nth_element(spacings.begin(), spacings.begin() + spacings.size() / 2, spacings.end());
  return spacings[spacings.size() / 2];
}

template <unsigned int VDimension>
double
BSplineSurfaceDecomposition<VDimension>::LargestPartExtent(double linkDistance) const
{
  double largest = 0.0;
  for (const auto & part : PointCloudClusters<3>::Find(m_Points, linkDistance))
  {
    VectorType lowest = VectorType::Constant(std::numeric_limits<double>::max());
    VectorType highest = -lowest;
    for (const std::size_t i : part)
    {
      const VectorType v(m_Points[i][0], m_Points[i][1], m_Points[i][2]);
      lowest = lowest.cwiseMin(v);
      highest = highest.cwiseMax(v);
    }
    largest = std::max(largest, (highest - lowest).maxCoeff());
  }
  return largest;
}

template <unsigned int VDimension>
std::vector<std::vector<std::size_t>>
BSplineSurfaceDecomposition<VDimension>::SeparateParts(const std::vector<PointType> & points, double widestLink) const
{
  // The narrowest link (in units) at which no part is a fragment: two objects 2 units apart (Fig. 20's tori) are
  // two parts at 1.5 units, where the widest link of six units gave them one outer element and filled their holes.
  // A cloud with gaps (noise, points removed) breaks into fragments at the narrow links and keeps the widest.
  const std::size_t smallest = std::max<std::size_t>(20, points.size() / 50);
  for (const double units : SeparatingLinks)
  {
    if (units * m_Unit >= widestLink)
    {
      break;
    }
    auto parts = PointCloudClusters<3>::Find(points, units * m_Unit);
    if (parts.size() > 1 &&
        std::all_of(parts.begin(), parts.end(), [smallest](const auto & part) { return part.size() >= smallest; }))
    {
      return parts;
    }
  }
  return PointCloudClusters<3>::Find(points, widestLink);
}

template <unsigned int VDimension>
auto
BSplineSurfaceDecomposition<VDimension>::ThinnedPoints(double radius) const -> std::vector<PointType>
{
  // Greedy, in the input's order: a point is kept when no kept point lies within the radius. Kept points are
  // hashed in cells of the radius, so only the 27 cells about a point are looked at.
  using Cell = std::array<long long, 3>;
  struct CellHash
  {
    std::size_t
    operator()(const Cell & cell) const
    {
      return static_cast<std::size_t>(cell[0] * 73856093LL ^ cell[1] * 19349663LL ^ cell[2] * 83492791LL);
    }
  };
  std::unordered_map<Cell, std::vector<std::size_t>, CellHash> cells;
  std::vector<PointType>                                       kept;
  const double                                                 squared = radius * radius;
  for (const auto & p : m_Points)
  {
    Cell cell;
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      cell[axis] = static_cast<long long>(std::floor(p[axis] / radius));
    }
    bool near = false;
    for (long long dz = -1; dz <= 1 && !near; ++dz)
    {
      for (long long dy = -1; dy <= 1 && !near; ++dy)
      {
        for (long long dx = -1; dx <= 1 && !near; ++dx)
        {
          const auto found = cells.find(Cell{ { cell[0] + dx, cell[1] + dy, cell[2] + dz } });
          if (found == cells.end())
          {
            continue;
          }
          for (const std::size_t k : found->second)
          {
            near = near || p.SquaredEuclideanDistanceTo(kept[k]) < squared;
          }
        }
      }
    }
    if (!near)
    {
      cells[cell].push_back(kept.size());
      kept.push_back(p);
    }
  }
  return kept;
}

template <unsigned int VDimension>
void
BSplineSurfaceDecomposition<VDimension>::ChooseRaster()
{
  VectorType lowest = VectorType::Constant(std::numeric_limits<double>::max());
  VectorType highest = -lowest;
  for (const auto & p : m_Points)
  {
    const VectorType v(p[0], p[1], p[2]);
    lowest = lowest.cwiseMin(v);
    highest = highest.cwiseMax(v);
  }
  // Half a unit keeps the engine's edges (at most the diagonal of a grid cell, 0.87 spacing) under one unit; a
  // raster beyond 2^24 voxels is coarsened instead, and its edges may then exceed one unit.
  const double margin = 4.0 * m_Unit;
  double       spacing = 0.5 * m_Unit;
  VectorType   extent = highest - lowest + VectorType::Constant(2.0 * margin);
  const double voxels = (extent / spacing).prod();
  const double budget = 16.0 * 1024.0 * 1024.0;
  if (voxels > budget)
  {
    spacing *= std::cbrt(voxels / budget);
  }
  m_Raster.spacing = spacing;
  m_Raster.origin = lowest - VectorType::Constant(margin);
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    m_Raster.size[axis] = static_cast<std::size_t>(std::ceil(extent[axis] / spacing)) + 1;
  }
}

template <unsigned int VDimension>
auto
BSplineSurfaceDecomposition<VDimension>::FitterSettings(double tolerance) const -> typename FitterType::Settings
{
  typename FitterType::Settings settings;
  settings.meridians = m_Settings.meridians;
  settings.rows = m_Settings.rows;
  settings.unit = m_Unit;
  settings.tolerance = tolerance;
  return settings;
}

template <unsigned int VDimension>
std::size_t
BSplineSurfaceDecomposition<VDimension>::AddElement(const Pending &     pending,
                                                    const SurfaceType & surface,
                                                    double              meanDistance,
                                                    int                 sign)
{
  BSplineElement element;
  element.sign = sign;
  element.parent = pending.parent;
  element.depth = pending.depth;
  element.points = pending.points.size();
  element.controlPoints = surface.GetNumberOfControlPoints();
  element.meanDistance = meanDistance;
  m_Elements.push_back(element);
  m_Surfaces.push_back(surface);
  m_Insides.push_back(Rasterize(surface));
  m_Children.emplace_back();
  const std::size_t index = m_Elements.size() - 1;
  if (pending.parent >= 0)
  {
    m_Children[static_cast<std::size_t>(pending.parent)].push_back(index);
  }
  return index;
}

template <unsigned int VDimension>
void
BSplineSurfaceDecomposition<VDimension>::Decompose(std::size_t element, const FitterType & fitter)
{
  using BSplineSurfaceDecompositionDetail::SecondsSince;
  using BSplineSurfaceDecompositionDetail::ToPoint;
  auto       start = std::chrono::steady_clock::now();
  const auto classification = fitter.Classify(m_Surfaces[element], m_Tolerance);
  m_Elements[element].meanDistance = classification.meanDistance;
  constexpr std::size_t maximumElements = 64;
  if (m_Elements[element].depth >= m_Settings.maximumDepth || m_Elements.size() >= maximumElements)
  {
    AddSeconds("decompose", SecondsSince(start));
    return;
  }
  // Residual data points and bad-patch samples, clustered together (section 4.2).
  std::vector<PointType> pool;
  std::vector<bool>      isData;
  for (const std::size_t i : classification.residual)
  {
    pool.push_back(fitter.GetPoints()[i]);
    isData.push_back(true);
  }
  for (std::size_t k = 0; k < classification.badSamples.size(); ++k)
  {
    // A bad patch is moved out by a tolerance along its normal, so that the element fitted to it reaches through
    // the parent's skin: a negative element then opens the mouth it spans instead of leaving a lid, and its
    // rounded ends fall outside the parent.
    pool.push_back(ToPoint(classification.badSamples[k] + m_Tolerance * classification.badNormals[k]));
    isData.push_back(false);
  }
  const auto                       groups = PointCloudClusters<3>::Find(pool, 2.0 * m_Tolerance + m_Unit);
  const std::size_t                minimum = m_Settings.minimumClusterPoints > 0
                                               ? m_Settings.minimumClusterPoints
                                               : std::max<std::size_t>(12, fitter.GetPoints().size() / 100);
  const PointCloudNeighbourhood<3> elementPoints(fitter.GetPoints(), m_Tolerance);
  std::vector<bool>                residualPoint(fitter.GetPoints().size(), false);
  for (const std::size_t i : classification.residual)
  {
    residualPoint[i] = true;
  }
  std::vector<Pending> children;
  for (const auto & group : groups)
  {
    const auto residual = static_cast<std::size_t>(
      std::count_if(group.begin(), group.end(), [&isData](std::size_t i) { return isData[i]; }));
    // A group of bad patches only is surface spanning empty space next to well fitted data: acceptable (3.1).
    if (residual < minimum || group.size() < 20)
    {
      continue;
    }
    Pending child;
    child.parent = static_cast<long>(element);
    child.depth = m_Elements[element].depth + 1;
    // Negative when most of the group's residual data lies inside the parent (3.1: "if P is inside B"): the parent
    // covers data it should not, a cavity, a hole or a gap; positive when the data lies outside, a missing part.
    // The residual data decides, not the element's own inside, which reaches out through the skin by design.
    std::size_t inside = 0;
    for (const std::size_t i : group)
    {
      inside += isData[i] && IsInside(m_Insides[element], pool[i]) ? 1 : 0;
    }
    child.sign = 2 * inside > residual ? -1 : 1;
    // The rim and the junction: the well fitted data points next to the group's bad patches (the nearest data of a
    // bad sample is just over a tolerance away) and next to its residual data join the group. With them the element
    // passes through the rim of a mouth it spans instead of tapering inside it (which would leave a thin, broken
    // lip of the parent across the mouth), and an element added inside a cavity (a bar across a tunnel) reaches the
    // cavity's wall instead of floating a tolerance short of it. Measured on a sphere with a cross tunnel and a bar
    // across the crossing (genus 4): 1.5 tolerances gives genus 4 with bars of radius 2 and 3; 1 tolerance gives 9
    // and 3, without the junction 2 (the bar floats).
    std::vector<bool> joins(fitter.GetPoints().size(), false);
    auto              join = [&](const PointType & anchor) {
      elementPoints.ForEachWithin(
        anchor, JoiningFactor * m_Tolerance, [&](std::size_t j, double) { joins[j] = !residualPoint[j]; });
    };
    for (const std::size_t i : group)
    {
      child.points.push_back(pool[i]);
      join(isData[i] ? pool[i] : ToPoint(classification.badSamples[i - classification.residual.size()]));
    }
    for (std::size_t j = 0; j < joins.size(); ++j)
    {
      if (joins[j])
      {
        child.points.push_back(fitter.GetPoints()[j]);
      }
    }
    children.push_back(std::move(child));
  }
  AddSeconds("decompose", SecondsSince(start));
  for (const auto & child : children)
  {
    if (m_Elements.size() >= maximumElements)
    {
      break;
    }
    start = std::chrono::steady_clock::now();
    const FitterType childFitter(child.points, FitterSettings(m_Tolerance));
    const auto       fitted = childFitter.Fit();
    AddSeconds("fit", SecondsSince(start));
    start = std::chrono::steady_clock::now();
    const std::size_t index = AddElement(child, fitted.surface, 0.0, child.sign);
    AddSeconds("decompose", SecondsSince(start));
    Decompose(index, childFitter);
  }
}

template <unsigned int VDimension>
auto
BSplineSurfaceDecomposition<VDimension>::Rasterize(const SurfaceType & surface) const -> Mask
{
  // Winding number along +x rows through the voxel centres: each triangle crossed counts +1 where the ray enters
  // (outward normal against the ray) and -1 where it leaves; a voxel is inside where the count is positive, which
  // also tolerates a surface that folds over itself.
  const unsigned int                               perSpan = FitterType::SamplesPerSpan(surface, m_Raster.spacing);
  const auto                                       sampling = surface.Sample(perSpan, perSpan);
  const int                                        orientation = SurfaceType::SignedVolume(sampling) >= 0.0 ? 1 : -1;
  const auto &                                     size = m_Raster.size;
  std::vector<std::vector<std::pair<double, int>>> crossings(size[1] * size[2]);
  std::vector<VectorType>                          local;
  local.reserve(sampling.points.size());
  for (const auto & p : sampling.points)
  {
    local.push_back((p - m_Raster.origin) / m_Raster.spacing);
  }
  // Rays pass a little off the voxel centres, so that one rarely meets an edge or a vertex exactly.
  const double offsetY = 1.3e-6;
  const double offsetZ = 0.7e-6;
  for (const auto & t : sampling.triangles)
  {
    const VectorType & a = local[t[0]];
    const VectorType & b = local[t[1]];
    const VectorType & c = local[t[2]];
    const double       det = (b[1] - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (b[2] - a[2]);
    if (det == 0.0)
    {
      continue;
    }
    const long firstJ = std::max(0L, static_cast<long>(std::ceil(std::min({ a[1], b[1], c[1] }) - offsetY)));
    const long lastJ =
      std::min(static_cast<long>(size[1]) - 1, static_cast<long>(std::floor(std::max({ a[1], b[1], c[1] }) - offsetY)));
    const long firstK = std::max(0L, static_cast<long>(std::ceil(std::min({ a[2], b[2], c[2] }) - offsetZ)));
    const long lastK =
      std::min(static_cast<long>(size[2]) - 1, static_cast<long>(std::floor(std::max({ a[2], b[2], c[2] }) - offsetZ)));
    const int delta = (det > 0.0 ? -1 : 1) * orientation;
    for (long k = firstK; k <= lastK; ++k)
    {
      for (long j = firstJ; j <= lastJ; ++j)
      {
        const double py = j + offsetY - a[1];
        const double pz = k + offsetZ - a[2];
        const double s = (py * (c[2] - a[2]) - (c[1] - a[1]) * pz) / det;
        const double r = ((b[1] - a[1]) * pz - py * (b[2] - a[2])) / det;
        if (s < 0.0 || r < 0.0 || s + r > 1.0)
        {
          continue;
        }
        const double x = a[0] + s * (b[0] - a[0]) + r * (c[0] - a[0]);
        crossings[static_cast<std::size_t>(j) + size[1] * static_cast<std::size_t>(k)].emplace_back(x, delta);
      }
    }
  }
  Mask inside(m_Raster.Count(), 0);
  for (std::size_t row = 0; row < crossings.size(); ++row)
  {
    auto & list = crossings[row];
    if (list.empty())
    {
      continue;
    }
    std::sort(list.begin(), list.end());
    int         winding = 0;
    std::size_t next = 0;
    for (std::size_t i = 0; i < size[0]; ++i)
    {
      while (next < list.size() && list[next].first < static_cast<double>(i))
      {
        winding += list[next].second;
        ++next;
      }
      inside[i + size[0] * row] = winding > 0 ? 1 : 0;
    }
  }
  return inside;
}

template <unsigned int VDimension>
auto
BSplineSurfaceDecomposition<VDimension>::Dilate(const Mask & mask, double radius) const -> Mask
{
  // Stamps a ball from every voxel of the mask's boundary: the cost follows the boundary, not the raster.
  const long                       reach = static_cast<long>(std::floor(radius / m_Raster.spacing));
  const double                     reachSquared = (radius / m_Raster.spacing) * (radius / m_Raster.spacing);
  std::vector<std::array<long, 3>> ball;
  for (long k = -reach; k <= reach; ++k)
  {
    for (long j = -reach; j <= reach; ++j)
    {
      for (long i = -reach; i <= reach; ++i)
      {
        if (static_cast<double>(i * i + j * j + k * k) <= reachSquared)
        {
          ball.push_back({ i, j, k });
        }
      }
    }
  }
  const auto & size = m_Raster.size;
  Mask         grown = mask;
  const long   nx = static_cast<long>(size[0]);
  const long   ny = static_cast<long>(size[1]);
  const long   nz = static_cast<long>(size[2]);
  auto         at = [&](long i, long j, long k) -> bool {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz &&
           mask[static_cast<std::size_t>(i + nx * (j + ny * k))] != 0;
  };
  for (long k = 0; k < nz; ++k)
  {
    for (long j = 0; j < ny; ++j)
    {
      for (long i = 0; i < nx; ++i)
      {
        if (!at(i, j, k) || (at(i - 1, j, k) && at(i + 1, j, k) && at(i, j - 1, k) && at(i, j + 1, k) &&
                             at(i, j, k - 1) && at(i, j, k + 1)))
        {
          continue;
        }
        for (const auto & o : ball)
        {
          const long a = i + o[0];
          const long b = j + o[1];
          const long c = k + o[2];
          if (a >= 0 && b >= 0 && c >= 0 && a < nx && b < ny && c < nz)
          {
            grown[static_cast<std::size_t>(a + nx * (b + ny * c))] = 1;
          }
        }
      }
    }
  }
  return grown;
}

template <unsigned int VDimension>
bool
BSplineSurfaceDecomposition<VDimension>::IsInside(const Mask & mask, const PointType & point) const
{
  std::array<std::size_t, 3> index{};
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    const double voxel = std::round((point[axis] - m_Raster.origin[axis]) / m_Raster.spacing);
    if (voxel < 0.0 || voxel >= static_cast<double>(m_Raster.size[axis]))
    {
      return false;
    }
    index[axis] = static_cast<std::size_t>(voxel);
  }
  return mask[m_Raster.Index(index[0], index[1], index[2])] != 0;
}

template <unsigned int VDimension>
auto
BSplineSurfaceDecomposition<VDimension>::Complement(const Mask & mask) -> Mask
{
  Mask complement(mask.size());
  for (std::size_t v = 0; v < mask.size(); ++v)
  {
    complement[v] = mask[v] ? 0 : 1;
  }
  return complement;
}

template <unsigned int VDimension>
auto
BSplineSurfaceDecomposition<VDimension>::Open(const Mask & mask, double radius) const -> Mask
{
  if (radius <= 0.0)
  {
    return mask;
  }
  return Dilate(Complement(Dilate(Complement(mask), radius)), radius);
}

template <unsigned int VDimension>
auto
BSplineSurfaceDecomposition<VDimension>::Close(const Mask & mask, double radius) const -> Mask
{
  if (radius <= 0.0)
  {
    return mask;
  }
  return Complement(Open(Complement(mask), radius));
}

template <unsigned int VDimension>
auto
BSplineSurfaceDecomposition<VDimension>::Region(std::size_t element) const -> Mask
{
  Mask       region = m_Insides[element];
  const long parent = m_Elements[element].parent;
  if (parent >= 0)
  {
    // Grow the child, but only near its parent's surface: that closes the gap a smooth fit leaves across a mouth
    // or a junction without moving the rest of the child. A negative child grows more: where the parent sags into a
    // wide mouth the child ends short of the parent's skin and a lid is left (a sphere of radius 12 with a tunnel of
    // radius 5 or 6 came out genus 23 or 13 with half a unit, genus 1 with 1.5 units; 2 units gave a cross tunnel
    // with a bar genus 6 instead of 4). The band cut costs some accuracy at the rims (tunnel R 16, r 5: data->mesh
    // p95 0.05 -> 0.12 units).
    const Mask & parentInside = m_Insides[static_cast<std::size_t>(parent)];
    const double band = (m_Elements[element].sign < 0 ? NegativeBandDilation : BandDilation) * m_Unit;
    const Mask   grown = Dilate(region, band);
    const Mask   outerBand = Dilate(parentInside, band);
    Mask         outside(parentInside.size());
    for (std::size_t v = 0; v < outside.size(); ++v)
    {
      outside[v] = parentInside[v] ? 0 : 1;
    }
    const Mask innerBandComplement = Dilate(outside, band);
    for (std::size_t v = 0; v < region.size(); ++v)
    {
      region[v] |= grown[v] & outerBand[v] & innerBandComplement[v];
    }
  }
  // Missing parts are added first, then cavities, holes and gaps are taken from the whole (a tunnel through an
  // added part is cut too).
  for (const std::size_t child : m_Children[element])
  {
    if (m_Elements[child].sign > 0)
    {
      const Mask part = Region(child);
      for (std::size_t v = 0; v < region.size(); ++v)
      {
        region[v] |= part[v];
      }
    }
  }
  for (const std::size_t child : m_Children[element])
  {
    if (m_Elements[child].sign < 0)
    {
      const Mask part = Region(child);
      for (std::size_t v = 0; v < region.size(); ++v)
      {
        region[v] &= static_cast<std::uint8_t>(part[v] ? 0 : 1);
      }
    }
  }
  return region;
}

template <unsigned int VDimension>
void
BSplineSurfaceDecomposition<VDimension>::RemoveSmallPieces(Mask & mask) const
{
  // Specks of inside and cavities of outside smaller than a ball of 1.5 units are raster noise of the Boolean
  // operations (a sliver at a junction, a pocket between two fits), not structure the data can show.
  const double             ball = 4.0 / 3.0 * 3.14159265358979 * std::pow(1.5 * m_Unit / m_Raster.spacing, 3.0);
  const auto               minimum = static_cast<std::size_t>(ball);
  const auto &             size = m_Raster.size;
  const long               nx = static_cast<long>(size[0]);
  const long               ny = static_cast<long>(size[1]);
  const long               nz = static_cast<long>(size[2]);
  std::vector<bool>        seen(mask.size(), false);
  std::vector<std::size_t> piece;
  std::deque<std::size_t>  queue;
  for (const std::uint8_t value : { std::uint8_t{ 1 }, std::uint8_t{ 0 } })
  {
    std::fill(seen.begin(), seen.end(), false);
    for (std::size_t start = 0; start < mask.size(); ++start)
    {
      if (seen[start] || mask[start] != value)
      {
        continue;
      }
      piece.clear();
      bool touchesBorder = false;
      queue.push_back(start);
      seen[start] = true;
      while (!queue.empty())
      {
        const std::size_t v = queue.front();
        queue.pop_front();
        piece.push_back(v);
        const long i = static_cast<long>(v) % nx;
        const long j = (static_cast<long>(v) / nx) % ny;
        const long k = static_cast<long>(v) / (nx * ny);
        touchesBorder = touchesBorder || i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1;
        const std::array<std::array<long, 3>, 6> steps{
          { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } }
        };
        for (const auto & s : steps)
        {
          const long a = i + s[0];
          const long b = j + s[1];
          const long c = k + s[2];
          if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz)
          {
            continue;
          }
          const auto w = static_cast<std::size_t>(a + nx * (b + ny * c));
          if (!seen[w] && mask[w] == value)
          {
            seen[w] = true;
            queue.push_back(w);
          }
        }
      }
      if (piece.size() < minimum && (value == 1 || !touchesBorder))
      {
        for (const std::size_t v : piece)
        {
          mask[v] = static_cast<std::uint8_t>(1 - value);
        }
      }
    }
  }
}

template <unsigned int VDimension>
void
BSplineSurfaceDecomposition<VDimension>::BuildMesh(const Mask & inside)
{
  using LabelImageType = Image<unsigned char, 3>;
  auto                                 labels = LabelImageType::New();
  typename LabelImageType::RegionType  region;
  typename LabelImageType::SizeType    size;
  typename LabelImageType::PointType   origin;
  typename LabelImageType::SpacingType spacing;
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    size[axis] = m_Raster.size[axis];
    origin[axis] = m_Raster.origin[axis];
    spacing[axis] = m_Raster.spacing;
  }
  region.SetSize(size);
  labels->SetRegions(region);
  labels->SetOrigin(origin);
  labels->SetSpacing(spacing);
  labels->Allocate();
  unsigned char * buffer = labels->GetBufferPointer();
  for (std::size_t k = 0; k < m_Raster.size[2]; ++k)
  {
    for (std::size_t j = 0; j < m_Raster.size[1]; ++j)
    {
      for (std::size_t i = 0; i < m_Raster.size[0]; ++i)
      {
        const bool border = i == 0 || j == 0 || k == 0 || i + 1 == m_Raster.size[0] || j + 1 == m_Raster.size[1] ||
                            k + 1 == m_Raster.size[2];
        const std::size_t v = m_Raster.Index(i, j, k);
        // The engine's models stay off the grid border.
        buffer[v] = border ? 0 : inside[v];
      }
    }
  }
  SimplicialGrid<3>            grid;
  std::array<std::uint64_t, 3> counts{};
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    counts[axis] = m_Raster.size[axis];
  }
  grid.SetFromImageGeometry(
    labels->GetOrigin(), labels->GetSpacing(), labels->GetDirection(), counts, labels->GetSpacing());
  auto model = TopologyAdaptiveModel<3>::New();
  model->SetGrid(grid);
  TSurfaceModelSeeding<3>::FromLabelImage(*model, labels.GetPointer());
  m_Mesh = TSurfaceModelToMesh<3>::Build(*model);
}

template <unsigned int VDimension>
void
BSplineSurfaceDecomposition<VDimension>::JoinElements(const Mask & inside)
{
  std::vector<std::size_t> trees;
  for (std::size_t e = 0; e < m_Elements.size(); ++e)
  {
    std::size_t root = e;
    while (m_Elements[root].parent >= 0)
    {
      root = static_cast<std::size_t>(m_Elements[root].parent);
    }
    trees.push_back(root);
  }
  std::vector<std::array<std::size_t, 3>> rasterTriangles;
  for (auto cell = m_Mesh->GetCells()->Begin(); cell != m_Mesh->GetCells()->End(); ++cell)
  {
    const auto * ids = cell.Value()->PointIdsBegin();
    rasterTriangles.push_back(
      { static_cast<std::size_t>(ids[0]), static_cast<std::size_t>(ids[1]), static_cast<std::size_t>(ids[2]) });
  }
  const auto  rasterShape = SurfaceShape(m_Mesh->GetNumberOfPoints(), rasterTriangles);
  std::string reasons;
  // The full width fails where a parent lies along its child over a band (a torus's outer element sagging against
  // the hole's wall): the cut then splits the child's wall into pieces that no strip can join. Half of it is next.
  for (const double width : { m_Tolerance, 0.5 * m_Tolerance })
  {
    const std::string reason = JoinElementsAtWidth(inside, trees, rasterShape, width);
    if (reason.empty())
    {
      m_JunctionsFallback.clear();
      return;
    }
    reasons += (reasons.empty() ? "" : "; ") + ("junction width " + std::to_string(width) + ": " + reason);
  }
  m_JunctionsFallback = reasons;
}

template <unsigned int VDimension>
std::string
BSplineSurfaceDecomposition<VDimension>::JoinElementsAtWidth(const Mask &                         inside,
                                                             const std::vector<std::size_t> &     trees,
                                                             const std::pair<std::size_t, long> & rasterShape,
                                                             double                               width)
{
  using BSplineSurfaceDecompositionDetail::ToPoint;
  typename BSplineElementJunctions<3>::Settings settings;
  settings.spacing = m_Raster.spacing;
  settings.junctionWidth = width;
  settings.sideStep = SideStepInVoxels * m_Raster.spacing;
  BSplineElementJunctions<3> junctions(
    m_Surfaces, trees, m_Points, [&](const VectorType & x) { return IsInside(inside, ToPoint(x)); }, settings);
  if (!junctions.Run())
  {
    return junctions.GetReason();
  }
  const auto joinedShape = SurfaceShape(junctions.GetPoints().size(), junctions.GetTriangles());
  if (rasterShape != joinedShape)
  {
    return "the joined elements have " + std::to_string(joinedShape.first) + " pieces and Euler characteristic " +
           std::to_string(joinedShape.second) + ", the raster composition " + std::to_string(rasterShape.first) +
           " and " + std::to_string(rasterShape.second);
  }
  BSplineClosedSurface::Sampling joined;
  joined.points = junctions.GetPoints();
  joined.triangles = junctions.GetTriangles();
  if (BSplineClosedSurface::SignedVolume(joined) <= 0.0)
  {
    return "the joined elements enclose no volume";
  }
  m_Mesh = BSplineClosedSurface::ToMesh(joined);
  m_Junctions = "connecting surfaces";
  m_ConnectingSurfaces = junctions.GetNumberOfConnectingSurfaces();
  m_BoundaryCurves = { junctions.GetNumberOfBoundarySnakes(), junctions.GetNumberOfBoundaryPolygons() };
  std::vector<double> angles = junctions.GetJunctionAngles();
  if (!angles.empty())
  {
    std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
    m_JunctionAngles = { angles[angles.size() / 2], *std::max_element(angles.begin(), angles.end()) };
  }
  return {};
}

template <unsigned int VDimension>
std::pair<std::size_t, long>
BSplineSurfaceDecomposition<VDimension>::SurfaceShape(std::size_t                                     points,
                                                      const std::vector<std::array<std::size_t, 3>> & triangles)
{
  // Pieces (vertices linked by the triangles) and V - E + F, each edge shared by two triangles.
  const std::vector<std::size_t> component = BSplineElementJunctionsDetail::VertexComponents(points, triangles);
  std::vector<bool>              used(points, false);
  for (const auto & t : triangles)
  {
    used[t[0]] = used[t[1]] = used[t[2]] = true;
  }
  std::size_t pieces = 0;
  long        vertices = 0;
  for (std::size_t v = 0; v < points; ++v)
  {
    vertices += used[v];
    pieces += used[v] && component[v] == v;
  }
  const long faces = static_cast<long>(triangles.size());
  return { pieces, vertices - 3 * faces / 2 + faces };
}

template <unsigned int VDimension>
void
BSplineSurfaceDecomposition<VDimension>::RefineMesh()
{
  const std::size_t       count = m_Mesh->GetNumberOfPoints();
  std::vector<VectorType> position(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    const auto p = m_Mesh->GetPoint(i);
    position[i] = VectorType(p[0], p[1], p[2]);
  }
  std::vector<std::array<std::size_t, 3>> triangles;
  triangles.reserve(m_Mesh->GetNumberOfCells());
  for (auto cell = m_Mesh->GetCells()->Begin(); cell != m_Mesh->GetCells()->End(); ++cell)
  {
    const auto * ids = cell.Value()->PointIdsBegin();
    triangles.push_back(
      { static_cast<std::size_t>(ids[0]), static_cast<std::size_t>(ids[1]), static_cast<std::size_t>(ids[2]) });
  }
  // Triangles around each vertex and the vertex's neighbours, as compressed lists.
  std::vector<std::size_t> firstTriangle(count + 1, 0);
  for (const auto & t : triangles)
  {
    for (const std::size_t v : t)
    {
      ++firstTriangle[v + 1];
    }
  }
  for (std::size_t v = 0; v < count; ++v)
  {
    firstTriangle[v + 1] += firstTriangle[v];
  }
  std::vector<std::size_t> around(firstTriangle[count]);
  {
    std::vector<std::size_t> fill(firstTriangle.begin(), firstTriangle.end() - 1);
    for (std::size_t c = 0; c < triangles.size(); ++c)
    {
      for (const std::size_t v : triangles[c])
      {
        around[fill[v]++] = c;
      }
    }
  }
  auto normalOf = [&](std::size_t c) -> VectorType {
    const auto & t = triangles[c];
    return (position[t[1]] - position[t[0]]).cross(position[t[2]] - position[t[0]]);
  };
  const PointCloudNeighbourhood<3> data(m_Points, 2.0 * m_Unit);
  const double                     radius = 2.0 * m_Unit;
  const double                     longest = std::max(m_Unit, std::sqrt(3.0) * m_Raster.spacing);
  for (unsigned int pass = 0; pass < 5; ++pass)
  {
    for (std::size_t v = 0; v < count; ++v)
    {
      VectorType  meshNormal = VectorType::Zero();
      VectorType  neighbours = VectorType::Zero();
      std::size_t neighbourCount = 0;
      for (std::size_t a = firstTriangle[v]; a < firstTriangle[v + 1]; ++a)
      {
        meshNormal += normalOf(around[a]);
        for (const std::size_t w : triangles[around[a]])
        {
          if (w != v)
          {
            neighbours += position[w];
            ++neighbourCount;
          }
        }
      }
      if (meshNormal.norm() == 0.0 || neighbourCount == 0)
      {
        continue;
      }
      meshNormal.normalize();
      // The data's local plane: Gaussian-weighted centroid and the normal of the weighted covariance.
      PointType query;
      for (unsigned int axis = 0; axis < 3; ++axis)
      {
        query[axis] = position[v][axis];
      }
      double          weightSum = 0.0;
      VectorType      centroid = VectorType::Zero();
      Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
      std::size_t     found = 0;
      data.ForEachWithin(query, radius, [&](std::size_t i, double distance) {
        const double     w = std::exp(-(distance * distance) / (m_Unit * m_Unit));
        const VectorType p(m_Points[i][0], m_Points[i][1], m_Points[i][2]);
        weightSum += w;
        centroid += w * p;
        moment += w * p * p.transpose();
        ++found;
      });
      VectorType normal = meshNormal;
      VectorType target = position[v];
      if (found >= 3 && weightSum > 0.0)
      {
        centroid /= weightSum;
        const Eigen::Matrix3d covariance = moment / weightSum - centroid * centroid.transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
        normal = solver.eigenvectors().col(0);
        if (normal.dot(meshNormal) < 0.0)
        {
          normal = -normal;
        }
        // A normal far from the mesh's means the data there is not a sheet (an edge, a junction): keep the mesh's.
        if (normal.dot(meshNormal) < 0.5)
        {
          normal = meshNormal;
        }
        target += (centroid - position[v]).dot(normal) * normal;
      }
      const VectorType laplacian = neighbours / static_cast<double>(neighbourCount) - position[v];
      target += 0.5 * (laplacian - laplacian.dot(normal) * normal);
      VectorType step = target - position[v];
      if (step.norm() > 0.5 * m_Unit)
      {
        step *= 0.5 * m_Unit / step.norm();
      }
      const VectorType old = position[v];
      for (unsigned int attempt = 0; attempt < 3; ++attempt, step *= 0.5)
      {
        std::vector<VectorType> before;
        std::vector<double>     longestBefore;
        for (std::size_t a = firstTriangle[v]; a < firstTriangle[v + 1]; ++a)
        {
          before.push_back(normalOf(around[a]));
          double edge = longest;
          for (const std::size_t w : triangles[around[a]])
          {
            edge = std::max(edge, (position[w] - old).norm());
          }
          longestBefore.push_back(edge);
        }
        position[v] = old + step;
        bool acceptable = true;
        for (std::size_t a = firstTriangle[v]; a < firstTriangle[v + 1] && acceptable; ++a)
        {
          const VectorType after = normalOf(around[a]);
          // No flip, no collapse, no edge beyond one unit (or beyond what it was, on a coarsened raster).
          acceptable = after.dot(before[a - firstTriangle[v]]) > 0.1 * before[a - firstTriangle[v]].squaredNorm() &&
                       after.norm() > 1e-3 * m_Unit * m_Unit;
          for (const std::size_t w : triangles[around[a]])
          {
            acceptable =
              acceptable && (w == v || (position[w] - position[v]).norm() <= longestBefore[a - firstTriangle[v]]);
          }
        }
        if (acceptable)
        {
          break;
        }
        position[v] = old;
      }
    }
  }
  for (std::size_t i = 0; i < count; ++i)
  {
    typename MeshType::PointType p;
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      p[axis] = position[i][axis];
    }
    m_Mesh->SetPoint(i, p);
  }
}

template <unsigned int VDimension>
void
BSplineSurfaceDecomposition<VDimension>::Run()
{
  using BSplineSurfaceDecompositionDetail::SecondsSince;
  m_Elements.clear();
  m_Surfaces.clear();
  m_Insides.clear();
  m_Children.clear();
  m_StageSeconds.clear();
  m_Mesh = nullptr;
  m_Junctions = "raster";
  m_JunctionsFallback.clear();
  m_ConnectingSurfaces = 0;
  m_BoundaryCurves = { 0, 0 };
  m_JunctionAngles = { 0.0, 0.0 };
  auto start = std::chrono::steady_clock::now();
  CheckInput();
  m_Spacing = MedianSpacing();
  // Parts linked as in step 2, at the spacing's first tolerance; see the class comment for the extent's floor.
  m_Unit = m_Settings.unit > 0.0 ? m_Settings.unit
                                 : std::max(m_Spacing, LargestPartExtent(6.0 * m_Spacing) / PartExtentInUnits);
  PointCloudSpan<3>::RequireWithinUnits(m_Points, m_Unit);
  ChooseRaster();
  const double firstTolerance = m_Settings.tolerance > 0.0 ? m_Settings.tolerance : 2.0 * m_Unit;
  const auto   fitted = m_Spacing < ThinnedBelow * m_Unit ? ThinnedPoints(m_Unit) : m_Points;
  // Physically separate parts get an outer element each (see the class comment).
  std::vector<Pending> roots;
  for (const auto & component : SeparateParts(fitted, 3.0 * firstTolerance))
  {
    if (component.size() < 20)
    {
      continue;
    }
    Pending root;
    for (const std::size_t i : component)
    {
      root.points.push_back(fitted[i]);
    }
    roots.push_back(std::move(root));
  }
  if (roots.empty())
  {
    throw std::runtime_error("the points form no group of 20 or more: nothing to approximate");
  }
  AddSeconds("initialise", SecondsSince(start));

  std::vector<std::unique_ptr<FitterType>> fitters;
  std::vector<double>                      spreads;
  for (const auto & root : roots)
  {
    start = std::chrono::steady_clock::now();
    fitters.push_back(std::make_unique<FitterType>(root.points, FitterSettings(firstTolerance)));
    const auto fitted = fitters.back()->Fit();
    AddSeconds("fit", SecondsSince(start));
    start = std::chrono::steady_clock::now();
    AddElement(root, fitted.surface, 0.0, 1);
    if (m_Settings.tolerance <= 0.0)
    {
      for (const auto & foot : fitters.back()->Classify(fitted.surface, firstTolerance).feet)
      {
        spreads.push_back(foot.distance);
      }
    }
    AddSeconds("decompose", SecondsSince(start));
  }
  m_Tolerance = firstTolerance;
  if (!spreads.empty())
  {
    std::nth_element(spreads.begin(), spreads.begin() + spreads.size() / 2, spreads.end());
    m_Tolerance = std::min(4.0 * m_Unit, std::max(2.0 * m_Unit, 3.0 * spreads[spreads.size() / 2]));
  }
  const std::size_t rootCount = m_Elements.size();
  for (std::size_t r = 0; r < rootCount; ++r)
  {
    Decompose(r, *fitters[r]);
  }
  for (const auto & element : m_Elements)
  {
    if (!std::isfinite(element.meanDistance))
    {
      throw std::runtime_error("a surface fit failed (non-finite distances)");
    }
  }

  start = std::chrono::steady_clock::now();
  Mask inside(m_Raster.Count(), 0);
  for (std::size_t r = 0; r < rootCount; ++r)
  {
    const Mask region = Region(r);
    for (std::size_t v = 0; v < inside.size(); ++v)
    {
      inside[v] |= region[v];
    }
  }
  inside = Open(Close(inside, m_Raster.spacing), m_Raster.spacing);
  RemoveSmallPieces(inside);
  if (std::find(inside.begin(), inside.end(), std::uint8_t{ 1 }) == inside.end())
  {
    throw std::runtime_error("the fitted elements enclose no volume");
  }
  AddSeconds("compose", SecondsSince(start));

  start = std::chrono::steady_clock::now();
  try
  {
    BuildMesh(inside);
  }
  catch (const ExceptionObject & error)
  {
    throw std::runtime_error(std::string("the mesh of the fitted elements could not be built: ") +
                             error.GetDescription());
  }
  AddSeconds("mesh", SecondsSince(start));
  start = std::chrono::steady_clock::now();
  if (m_Settings.connectingSurfaces)
  {
    JoinElements(inside);
  }
  AddSeconds("join", SecondsSince(start));
  start = std::chrono::steady_clock::now();
  RefineMesh();
  AddSeconds("refine", SecondsSince(start));
}

} // namespace itk

#endif
