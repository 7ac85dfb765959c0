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
#ifndef itkBSplineElementJunctions_hxx
#define itkBSplineElementJunctions_hxx

#include "itkBSplineSurfaceElementFitter.h"

#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace itk
{

namespace BSplineElementJunctionsDetail
{
inline Point<double, 3>
ToPoint(const Eigen::Vector3d & vector)
{
  Point<double, 3> point;
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    point[axis] = vector[axis];
  }
  return point;
}

inline std::uint64_t
EdgeKey(std::size_t from, std::size_t to)
{
  return (static_cast<std::uint64_t>(from) << 32) | static_cast<std::uint64_t>(to);
}

/** The connected piece of every vertex of a set of triangles, named by one of its vertices (union-find). */
inline std::vector<std::size_t>
VertexComponents(std::size_t vertices, const std::vector<std::array<std::size_t, 3>> & triangles)
{
  std::vector<std::size_t> root(vertices);
  std::iota(root.begin(), root.end(), 0);
  auto find = [&root](std::size_t v) {
    while (root[v] != v)
    {
      root[v] = root[root[v]];
      v = root[v];
    }
    return v;
  };
  for (const auto & t : triangles)
  {
    root[find(t[1])] = find(t[0]);
    root[find(t[2])] = find(t[0]);
  }
  for (std::size_t v = 0; v < vertices; ++v)
  {
    root[v] = find(v);
  }
  return root;
}

/** A patch is kept or dropped by at least this share of its samples' votes, or judged ambiguous. */
constexpr double DecisiveShare = 0.6;
/** Patches of fewer samples are specks of the trimming and dropped. */
constexpr std::size_t SmallestPatch = 8;
/** The data points a connecting surface is fitted to, at most. */
constexpr std::size_t MaximumGapData = 400;
/** A boundary whose B-snake misses one of its vertices by more than this (radians on the sphere) stays a polygon. */
constexpr double LargestSnakeResidual = 0.15;
/** The samples within this angle (radians) of a boundary B-snake tell which side of it the kept patch lies on. */
constexpr double NearSnake = 0.3;
} // namespace BSplineElementJunctionsDetail

template <unsigned int VDimension>
BSplineElementJunctions<VDimension>::BSplineElementJunctions(const std::vector<SurfaceType> & surfaces,
                                                             std::vector<std::size_t>         trees,
                                                             const std::vector<PointType> &   data,
                                                             InsideFunction                   insideComposition,
                                                             Settings                         settings)
    : m_Surfaces(surfaces), m_Trees(std::move(trees)), m_Data(data, std::max(settings.spacing, settings.junctionWidth)),
      m_InsideComposition(std::move(insideComposition)), m_Settings(settings)
{}

template <unsigned int VDimension>
bool
BSplineElementJunctions<VDimension>::Run()
{
  m_Points.clear();
  m_Normals.clear();
  m_Triangles.clear();
  m_Reason.clear();
  m_ConnectingSurfaces = 0;
  m_BoundarySnakes = 0;
  m_BoundaryPolygons = 0;
  m_JunctionAngles.clear();
  SampleElements();
  MeasureClearance();
  std::vector<Loop> loops;
  for (std::size_t e = 0; e < m_Elements.size(); ++e)
  {
    Trimmed                               trimmed = Trim(m_Elements[e], m_Elements[e].clearance);
    std::vector<std::vector<std::size_t>> cycles;
    if (!KeepBoundingPatches(trimmed) || !BoundaryCycles(trimmed.triangles, cycles))
    {
      return false;
    }
    SmoothBoundaries(m_Elements[e], trimmed, cycles);
    TraceLoops(e, trimmed, cycles, loops);
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (!PairLoops(loops, pairs))
  {
    return false;
  }
  for (const auto & pair : pairs)
  {
    BuildConnectingSurface(loops[pair.first], loops[pair.second]);
  }
  return CheckClosedManifoldOriented();
}

template <unsigned int VDimension>
void
BSplineElementJunctions<VDimension>::SampleElements()
{
  m_Elements.clear();
  for (const SurfaceType & surface : m_Surfaces)
  {
    const unsigned int perSpan = BSplineSurfaceElementFitter<3>::SamplesPerSpan(surface, m_Settings.spacing);
    auto               sampling = surface.Sample(perSpan, perSpan);
    // An element fitted inside out (a negative volume) is turned; the composition decides its side later.
    if (SurfaceType::SignedVolume(sampling) < 0.0)
    {
      for (auto & t : sampling.triangles)
      {
        std::swap(t[1], t[2]);
      }
    }
    Element element;
    // The paper's Gaussian sphere of the element (4.4.6): u the longitude, v the colatitude from the south pole.
    for (const auto & parameter : sampling.parameters)
    {
      const double longitude = 2.0 * Math::pi * parameter[0] / surface.GetMeridians();
      const double colatitude = Math::pi * parameter[1] / surface.GetVRange();
      element.directions.emplace_back(
        std::sin(colatitude) * std::cos(longitude), std::sin(colatitude) * std::sin(longitude), -std::cos(colatitude));
    }
    element.points = std::move(sampling.points);
    element.triangles = std::move(sampling.triangles);
    element.normals.assign(element.points.size(), VectorType::Zero());
    for (const auto & t : element.triangles)
    {
      const VectorType area =
        (element.points[t[1]] - element.points[t[0]]).cross(element.points[t[2]] - element.points[t[0]]);
      for (const std::size_t v : t)
      {
        element.normals[v] += area;
      }
    }
    for (auto & normal : element.normals)
    {
      normal = normal.norm() > 0.0 ? VectorType(normal.normalized()) : VectorType::UnitZ();
    }
    m_Elements.push_back(std::move(element));
  }
}

template <unsigned int VDimension>
void
BSplineElementJunctions<VDimension>::MeasureClearance()
{
  using BSplineElementJunctionsDetail::ToPoint;
  const double width = m_Settings.junctionWidth;
  // Only the sign of the clearance matters away from its zero, and a cut edge is at most about a spacing long: values
  // are exact up to two spacings above zero and capped there, so the search radius is the width plus two spacings
  // (twice the width took three quarters of a run's time on two tori with six elements).
  const double                           cap = 2.0 * m_Settings.spacing;
  const double                           radius = width + cap;
  std::vector<std::array<VectorType, 2>> boxes;
  for (auto & element : m_Elements)
  {
    element.clearance.assign(element.points.size(), cap);
    element.nearestElement.assign(element.points.size(), 0);
    std::array<VectorType, 2> box{ { VectorType::Constant(std::numeric_limits<double>::max()),
                                     VectorType::Constant(std::numeric_limits<double>::lowest()) } };
    for (const auto & p : element.points)
    {
      box[0] = box[0].cwiseMin(p);
      box[1] = box[1].cwiseMax(p);
    }
    boxes.push_back(box);
  }
  for (std::size_t other = 0; other < m_Elements.size(); ++other)
  {
    std::vector<PointType> samples;
    for (const auto & p : m_Elements[other].points)
    {
      samples.push_back(ToPoint(p));
    }
    const PointCloudNeighbourhood<3> near(samples, radius);
    const VectorType                 lowest = boxes[other][0] - VectorType::Constant(radius);
    const VectorType                 highest = boxes[other][1] + VectorType::Constant(radius);
    for (std::size_t e = 0; e < m_Elements.size(); ++e)
    {
      if (e == other || m_Trees[e] != m_Trees[other])
      {
        continue;
      }
      auto & element = m_Elements[e];
      for (std::size_t v = 0; v < element.points.size(); ++v)
      {
        const VectorType & p = element.points[v];
        if ((p.array() < lowest.array()).any() || (p.array() > highest.array()).any())
        {
          continue;
        }
        double nearest = radius;
        near.ForEachWithin(
          ToPoint(p), radius, [&nearest](std::size_t, double distance) { nearest = std::min(nearest, distance); });
        if (nearest - width < element.clearance[v])
        {
          element.clearance[v] = nearest - width;
          element.nearestElement[v] = other;
        }
      }
    }
  }
}

template <unsigned int VDimension>
auto
BSplineElementJunctions<VDimension>::Trim(const Element & element, const std::vector<double> & clearance) const
  -> Trimmed
{
  Trimmed trimmed;
  trimmed.points = element.points;
  trimmed.normals = element.normals;
  trimmed.directions = element.directions;
  trimmed.partner = element.nearestElement;
  trimmed.samples = element.points.size();
  std::unordered_map<std::uint64_t, std::size_t> cuts;
  // The cut point on the edge from a kept sample to a trimmed one, shared by the edge's two triangles.
  auto cut = [&](std::size_t kept, std::size_t gone) -> std::size_t {
    const std::uint64_t key = BSplineElementJunctionsDetail::EdgeKey(std::min(kept, gone), std::max(kept, gone));
    const auto          found = cuts.find(key);
    if (found != cuts.end())
    {
      return found->second;
    }
    const double     f = clearance[kept] / (clearance[kept] - clearance[gone]);
    const VectorType normal = element.normals[kept] + f * (element.normals[gone] - element.normals[kept]);
    trimmed.points.push_back(element.points[kept] + f * (element.points[gone] - element.points[kept]));
    trimmed.normals.push_back(normal.norm() > 0.0 ? VectorType(normal.normalized()) : element.normals[kept]);
    const VectorType direction = element.directions[kept] + f * (element.directions[gone] - element.directions[kept]);
    trimmed.directions.push_back(direction.norm() > 0.0 ? VectorType(direction.normalized())
                                                        : element.directions[kept]);
    trimmed.partner.push_back(element.nearestElement[gone]);
    cuts.emplace(key, trimmed.points.size() - 1);
    return trimmed.points.size() - 1;
  };
  for (const Triangle & t : element.triangles)
  {
    const std::array<bool, 3> keep{ { clearance[t[0]] > 0.0, clearance[t[1]] > 0.0, clearance[t[2]] > 0.0 } };
    const int                 kept = keep[0] + keep[1] + keep[2];
    if (kept == 3)
    {
      trimmed.triangles.push_back(t);
    }
    else if (kept == 1)
    {
      // Rotate (keeping the order) so that the kept sample comes first.
      const unsigned int r = keep[0] ? 0 : (keep[1] ? 1 : 2);
      const std::size_t  a = t[r], b = t[(r + 1) % 3], c = t[(r + 2) % 3];
      trimmed.triangles.push_back({ a, cut(a, b), cut(a, c) });
    }
    else if (kept == 2)
    {
      // Rotate so that the trimmed sample comes last.
      const unsigned int r = !keep[0] ? 1 : (!keep[1] ? 2 : 0);
      const std::size_t  a = t[r], b = t[(r + 1) % 3], c = t[(r + 2) % 3];
      const std::size_t  bc = cut(b, c);
      trimmed.triangles.push_back({ a, b, bc });
      trimmed.triangles.push_back({ a, bc, cut(a, c) });
    }
  }
  return trimmed;
}

template <unsigned int VDimension>
bool
BSplineElementJunctions<VDimension>::KeepBoundingPatches(Trimmed & trimmed)
{
  using namespace BSplineElementJunctionsDetail;
  // Patches: triangles linked through shared vertices.
  const std::vector<std::size_t> patch = VertexComponents(trimmed.points.size(), trimmed.triangles);
  struct Votes
  {
    std::size_t samples{ 0 };
    std::size_t outward{ 0 };
    std::size_t inward{ 0 };
  };
  std::unordered_map<std::size_t, Votes> votes;
  std::vector<bool>                      used(trimmed.points.size(), false);
  for (const Triangle & t : trimmed.triangles)
  {
    for (const std::size_t v : t)
    {
      used[v] = true;
    }
  }
  for (std::size_t v = 0; v < trimmed.points.size(); ++v)
  {
    if (!used[v] || v >= trimmed.samples)
    {
      continue;
    }
    Votes &          votesOfPatch = votes[patch[v]];
    const VectorType step = m_Settings.sideStep * trimmed.normals[v];
    const bool       below = m_InsideComposition(trimmed.points[v] - step);
    const bool       above = m_InsideComposition(trimmed.points[v] + step);
    ++votesOfPatch.samples;
    votesOfPatch.outward += below && !above;
    votesOfPatch.inward += above && !below;
  }
  // Each patch: +1 kept as sampled, -1 kept turned inward, 0 dropped.
  std::unordered_map<std::size_t, int> decision;
  for (const auto & entry : votes)
  {
    const Votes & v = entry.second;
    const double  samples = static_cast<double>(v.samples);
    int           sign = 0;
    if (v.samples < SmallestPatch || static_cast<double>(v.outward + v.inward) <= (1.0 - DecisiveShare) * samples)
    {
      sign = 0;
    }
    else if (static_cast<double>(v.outward) >= DecisiveShare * samples)
    {
      sign = 1;
    }
    else if (static_cast<double>(v.inward) >= DecisiveShare * samples)
    {
      sign = -1;
    }
    else
    {
      m_Reason = "a trimmed element's patch is neither clearly on the object's boundary nor clearly off it";
      return false;
    }
    decision[entry.first] = sign;
  }
  std::vector<Triangle> kept;
  for (const Triangle & t : trimmed.triangles)
  {
    const auto found = decision.find(patch[t[0]]);
    const int  sign = found == decision.end() ? 0 : found->second;
    if (sign > 0)
    {
      kept.push_back(t);
    }
    else if (sign < 0)
    {
      kept.push_back({ t[0], t[2], t[1] });
    }
  }
  for (std::size_t v = 0; v < trimmed.points.size(); ++v)
  {
    const auto found = decision.find(patch[v]);
    if (found != decision.end() && found->second < 0)
    {
      trimmed.normals[v] = -trimmed.normals[v];
    }
  }
  trimmed.triangles = std::move(kept);
  return true;
}

template <unsigned int VDimension>
bool
BSplineElementJunctions<VDimension>::FitBoundarySnake(const Trimmed &                  trimmed,
                                                      const std::vector<std::size_t> & cycle,
                                                      BoundarySnake &                  snake)
{
  using namespace BSplineElementJunctionsDetail;
  VectorType centre = VectorType::Zero();
  for (const std::size_t v : cycle)
  {
    centre += trimmed.directions[v];
  }
  if (centre.norm() < 1e-6 * static_cast<double>(cycle.size()))
  {
    return false;
  }
  snake.centre = centre.normalized();
  snake.east = snake.centre.unitOrthogonal();
  snake.north = snake.centre.cross(snake.east);
  // Star-shaped about the centre (the paper samples the farthest point along each meridian of the rotated sphere):
  // the angle around it turns one way, once.
  std::vector<std::array<double, 2>> polar;
  for (const std::size_t v : cycle)
  {
    polar.push_back(snake.Polar(trimmed.directions[v]));
  }
  double turned = 0.0;
  int    sense = 0;
  for (std::size_t k = 0; k < polar.size(); ++k)
  {
    double step = polar[(k + 1) % polar.size()][0] - polar[k][0];
    step -= 2.0 * Math::pi * std::round(step / (2.0 * Math::pi));
    const int stepSense = step > 0.0 ? 1 : (step < 0.0 ? -1 : 0);
    if (stepSense != 0 && sense != 0 && stepSense != sense)
    {
      return false;
    }
    sense = sense == 0 ? stepSense : sense;
    turned += step;
  }
  if (std::abs(std::abs(turned) - 2.0 * Math::pi) > 0.1)
  {
    return false;
  }
  // Least squares for the periodic cubic's control radii, with a light bending term.
  constexpr unsigned int      K = SnakePoints();
  Eigen::Matrix<double, K, K> normal = Eigen::Matrix<double, K, K>::Zero();
  Eigen::Matrix<double, K, 1> right = Eigen::Matrix<double, K, 1>::Zero();
  for (const auto & p : polar)
  {
    const auto weights = BoundarySnake::Basis(p[0]);
    for (unsigned int a = 0; a < 4; ++a)
    {
      right[weights.first[a]] += weights.second[a] * p[1];
      for (unsigned int b = 0; b < 4; ++b)
      {
        normal(weights.first[a], weights.first[b]) += weights.second[a] * weights.second[b];
      }
    }
  }
  const double bending = 1e-3 * static_cast<double>(polar.size()) / K;
  for (unsigned int i = 0; i < K; ++i)
  {
    const std::array<unsigned int, 3> index{ { (i + K - 1) % K, i, (i + 1) % K } };
    const std::array<double, 3>       second{ { 1.0, -2.0, 1.0 } };
    for (unsigned int a = 0; a < 3; ++a)
    {
      for (unsigned int b = 0; b < 3; ++b)
      {
        normal(index[a], index[b]) += bending * second[a] * second[b];
      }
    }
  }
  const Eigen::Matrix<double, K, 1> radii = normal.ldlt().solve(right);
  for (unsigned int i = 0; i < K; ++i)
  {
    snake.radii[i] = radii[i];
  }
  for (const auto & p : polar)
  {
    if (!std::isfinite(snake.Radius(p[0])) || std::abs(snake.Radius(p[0]) - p[1]) > LargestSnakeResidual)
    {
      return false;
    }
  }
  return true;
}

template <unsigned int VDimension>
void
BSplineElementJunctions<VDimension>::SmoothBoundaries(const Element &                         element,
                                                      Trimmed &                               trimmed,
                                                      std::vector<std::vector<std::size_t>> & cycles)
{
  if (cycles.empty())
  {
    return;
  }
  const std::string reason = m_Reason;
  // The patch each boundary bounds.
  const std::vector<std::size_t> patch =
    BSplineElementJunctionsDetail::VertexComponents(trimmed.points.size(), trimmed.triangles);
  std::vector<bool> used(trimmed.points.size(), false);
  for (const Triangle & t : trimmed.triangles)
  {
    used[t[0]] = used[t[1]] = used[t[2]] = true;
  }
  std::vector<BoundarySnake> snakes(cycles.size());
  std::vector<std::size_t>   patchOf(cycles.size());
  for (std::size_t c = 0; c < cycles.size(); ++c)
  {
    if (!FitBoundarySnake(trimmed, cycles[c], snakes[c]))
    {
      m_BoundaryPolygons += cycles.size();
      return;
    }
    patchOf[c] = patch[cycles[c].front()];
  }
  // Which side of each snake its patch lies on: the majority of the patch's kept samples near the boundary.
  for (std::size_t c = 0; c < cycles.size(); ++c)
  {
    long inside = 0;
    for (std::size_t v = 0; v < element.points.size(); ++v)
    {
      if (used[v] && patch[v] == patchOf[c])
      {
        const auto   polar = snakes[c].Polar(trimmed.directions[v]);
        const double offset = polar[1] - snakes[c].Radius(polar[0]);
        if (std::abs(offset) < BSplineElementJunctionsDetail::NearSnake)
        {
          inside += offset < 0.0 ? 1 : -1;
        }
      }
    }
    snakes[c].keptInside = inside > 0;
  }
  // The new cut: kept where, for some patch, the sample is on the kept side of every one of its snakes.
  std::map<std::size_t, std::vector<std::size_t>> snakesOfPatch;
  for (std::size_t c = 0; c < cycles.size(); ++c)
  {
    snakesOfPatch[patchOf[c]].push_back(c);
  }
  std::vector<double> field(element.points.size(), -std::numeric_limits<double>::max());
  for (std::size_t v = 0; v < element.points.size(); ++v)
  {
    for (const auto & patch : snakesOfPatch)
    {
      double value = std::numeric_limits<double>::max();
      for (const std::size_t c : patch.second)
      {
        const auto   polar = snakes[c].Polar(element.directions[v]);
        const double offset = snakes[c].Radius(polar[0]) - polar[1];
        value = std::min(value, snakes[c].keptInside ? offset : -offset);
      }
      field[v] = std::max(field[v], value);
    }
  }
  Trimmed                               smoothed = Trim(element, field);
  std::vector<std::vector<std::size_t>> smoothedCycles;
  if (!KeepBoundingPatches(smoothed) || !BoundaryCycles(smoothed.triangles, smoothedCycles) ||
      smoothedCycles.size() != cycles.size())
  {
    m_Reason = reason;
    m_BoundaryPolygons += cycles.size();
    return;
  }
  trimmed = std::move(smoothed);
  cycles = std::move(smoothedCycles);
  m_BoundarySnakes += cycles.size();
}

template <unsigned int VDimension>
bool
BSplineElementJunctions<VDimension>::BoundaryCycles(const std::vector<Triangle> &           triangles,
                                                    std::vector<std::vector<std::size_t>> & cycles)
{
  using BSplineElementJunctionsDetail::EdgeKey;
  // Boundary half-edges: those whose reverse is in no triangle.
  std::unordered_set<std::uint64_t> halfEdges;
  for (const Triangle & t : triangles)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      halfEdges.insert(EdgeKey(t[k], t[(k + 1) % 3]));
    }
  }
  std::map<std::size_t, std::size_t> next;
  for (const Triangle & t : triangles)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      const std::size_t from = t[k];
      const std::size_t to = t[(k + 1) % 3];
      if (halfEdges.count(EdgeKey(to, from)) == 0 && !next.emplace(from, to).second)
      {
        m_Reason = "a trimmed element's boundary passes twice through one vertex";
        return false;
      }
    }
  }
  std::unordered_set<std::size_t> traced;
  for (const auto & start : next)
  {
    if (traced.count(start.first) != 0)
    {
      continue;
    }
    std::vector<std::size_t> cycle;
    std::size_t              v = start.first;
    while (traced.insert(v).second)
    {
      cycle.push_back(v);
      const auto found = next.find(v);
      if (found == next.end())
      {
        m_Reason = "a trimmed element's boundary is not closed";
        return false;
      }
      v = found->second;
    }
    if (v != start.first || cycle.size() < 3)
    {
      m_Reason = "a trimmed element's boundary is not a simple closed polygon";
      return false;
    }
    cycles.push_back(std::move(cycle));
  }
  return true;
}

template <unsigned int VDimension>
void
BSplineElementJunctions<VDimension>::TraceLoops(std::size_t                                   element,
                                                const Trimmed &                               trimmed,
                                                const std::vector<std::vector<std::size_t>> & cycles,
                                                std::vector<Loop> &                           loops)
{
  // The kept vertices join the mesh.
  const std::size_t        unused = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> global(trimmed.points.size(), unused);
  for (const Triangle & t : trimmed.triangles)
  {
    Triangle mapped{};
    for (unsigned int k = 0; k < 3; ++k)
    {
      if (global[t[k]] == unused)
      {
        global[t[k]] = m_Points.size();
        m_Points.push_back(trimmed.points[t[k]]);
        m_Normals.push_back(trimmed.normals[t[k]]);
      }
      mapped[k] = global[t[k]];
    }
    m_Triangles.push_back(mapped);
  }
  for (const auto & cycle : cycles)
  {
    Loop                               loop;
    std::map<std::size_t, std::size_t> partners;
    loop.element = element;
    for (const std::size_t v : cycle)
    {
      loop.vertices.push_back(global[v]);
      loop.centre += trimmed.points[v];
      ++partners[trimmed.partner[v]];
    }
    loop.centre /= static_cast<double>(loop.vertices.size());
    loop.partner = std::max_element(partners.begin(), partners.end(), [](const auto & a, const auto & b) {
                     return a.second < b.second;
                   })->first;
    loops.push_back(std::move(loop));
  }
}

template <unsigned int VDimension>
bool
BSplineElementJunctions<VDimension>::PairLoops(const std::vector<Loop> &                          loops,
                                               std::vector<std::pair<std::size_t, std::size_t>> & pairs)
{
  // Each boundary's partner: the nearest boundary (by centre) on the element that trimmed it, trimmed by it.
  const std::size_t        none = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> nearest(loops.size(), none);
  for (std::size_t i = 0; i < loops.size(); ++i)
  {
    double best = std::numeric_limits<double>::max();
    for (std::size_t j = 0; j < loops.size(); ++j)
    {
      if (loops[j].element == loops[i].partner && loops[j].partner == loops[i].element)
      {
        const double distance = (loops[j].centre - loops[i].centre).norm();
        if (distance < best)
        {
          best = distance;
          nearest[i] = j;
        }
      }
    }
  }
  for (std::size_t i = 0; i < loops.size(); ++i)
  {
    if (nearest[i] == none || nearest[nearest[i]] != i)
    {
      m_Reason = "a boundary of element " + std::to_string(loops[i].element) + " (" +
                 std::to_string(loops[i].vertices.size()) + " vertices) has no counterpart on element " +
                 std::to_string(loops[i].partner);
      return false;
    }
    if (i < nearest[i])
    {
      pairs.emplace_back(i, nearest[i]);
    }
  }
  return true;
}

template <unsigned int VDimension>
auto
BSplineElementJunctions<VDimension>::GapData(const BezierConnectingSurface & strip) const -> std::vector<VectorType>
{
  using BSplineElementJunctionsDetail::MaximumGapData;
  using BSplineElementJunctionsDetail::ToPoint;
  std::unordered_set<std::size_t> found;
  constexpr unsigned int          around = 48;
  for (unsigned int c = 0; c < around; ++c)
  {
    const double     w = static_cast<double>(c) / around;
    const VectorType middle = strip.Evaluate(0.5, w);
    const double     radius = 0.6 * (strip.Curve(1, w) - strip.Curve(0, w)).norm() + m_Settings.spacing;
    m_Data.ForEachWithin(ToPoint(middle), radius, [&found](std::size_t i, double) { found.insert(i); });
  }
  // In index order, every k-th for at most MaximumGapData: the fit's cost is data x surface samples.
  std::vector<std::size_t> indices(found.begin(), found.end());
  std::sort(indices.begin(), indices.end());
  const std::size_t       stride = 1 + indices.size() / MaximumGapData;
  std::vector<VectorType> data;
  for (std::size_t k = 0; k < indices.size(); k += stride)
  {
    const auto & p = m_Data.GetPoints()[indices[k]];
    data.emplace_back(p[0], p[1], p[2]);
  }
  return data;
}

template <unsigned int VDimension>
void
BSplineElementJunctions<VDimension>::BuildConnectingSurface(const Loop & first, const Loop & second)
{
  BezierConnectingSurface::Boundary boundaries[2];
  const Loop *                      loops[2] = { &first, &second };
  for (unsigned int k = 0; k < 2; ++k)
  {
    for (const std::size_t v : loops[k]->vertices)
    {
      boundaries[k].points.push_back(m_Points[v]);
      boundaries[k].normals.push_back(m_Normals[v]);
    }
  }
  BezierConnectingSurface strip(boundaries[0], boundaries[1]);
  strip.FitTangentLengths(GapData(strip), m_Settings.junctionWidth);
  const auto        triangulation = strip.Triangulate(m_Settings.spacing);
  const std::size_t n0 = first.vertices.size();
  const std::size_t n1 = second.vertices.size();
  const std::size_t base = m_Points.size();
  for (const VectorType & p : triangulation.interior)
  {
    m_Points.push_back(p);
    m_Normals.push_back(VectorType::Zero());
  }
  for (const Triangle & t : triangulation.triangles)
  {
    Triangle mapped{};
    for (unsigned int k = 0; k < 3; ++k)
    {
      mapped[k] =
        t[k] < n0 ? first.vertices[t[k]] : (t[k] < n0 + n1 ? second.vertices[t[k] - n0] : base + t[k] - n0 - n1);
    }
    m_Triangles.push_back(mapped);
  }
  ++m_ConnectingSurfaces;
  MeasureJunctionAngles(triangulation.triangles, first, second, base);
}

template <unsigned int VDimension>
void
BSplineElementJunctions<VDimension>::MeasureJunctionAngles(const std::vector<Triangle> & stripTriangles,
                                                           const Loop &                  first,
                                                           const Loop &                  second,
                                                           std::size_t                   interiorBase)
{
  // A strip triangle with an edge on a boundary meets the element there; its normal against the element's normal
  // at that edge is the discrete junction's turn (a crease of the trimmed elements alone would be tens of degrees).
  const std::size_t n0 = first.vertices.size();
  const std::size_t n1 = second.vertices.size();
  for (const Triangle & t : stripTriangles)
  {
    std::vector<std::size_t> onBoundary;
    for (const std::size_t v : t)
    {
      if (v < n0)
      {
        onBoundary.push_back(first.vertices[v]);
      }
      else if (v < n0 + n1)
      {
        onBoundary.push_back(second.vertices[v - n0]);
      }
    }
    if (onBoundary.size() != 2)
    {
      continue;
    }
    auto at = [&](std::size_t v) -> const VectorType & {
      return v < n0 ? m_Points[first.vertices[v]]
                    : (v < n0 + n1 ? m_Points[second.vertices[v - n0]] : m_Points[interiorBase + v - n0 - n1]);
    };
    const VectorType normal = (at(t[1]) - at(t[0])).cross(at(t[2]) - at(t[0]));
    const VectorType element = m_Normals[onBoundary[0]] + m_Normals[onBoundary[1]];
    if (normal.norm() == 0.0 || element.norm() == 0.0)
    {
      continue;
    }
    const double cosine = std::clamp(normal.normalized().dot(element.normalized()), -1.0, 1.0);
    m_JunctionAngles.push_back(std::acos(cosine) * 180.0 / Math::pi);
  }
}

template <unsigned int VDimension>
bool
BSplineElementJunctions<VDimension>::CheckClosedManifoldOriented()
{
  using BSplineElementJunctionsDetail::EdgeKey;
  // Degenerate index triples (a vertex twice) are dropped: they come from cut points shared by both ends.
  std::vector<Triangle> triangles;
  for (const Triangle & t : m_Triangles)
  {
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
    {
      triangles.push_back(t);
    }
  }
  std::unordered_set<std::uint64_t> halfEdges;
  for (const Triangle & t : triangles)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      if (!halfEdges.insert(EdgeKey(t[k], t[(k + 1) % 3])).second)
      {
        m_Reason = "the joined mesh has an edge used twice in one direction";
        return false;
      }
    }
  }
  for (const Triangle & t : triangles)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      if (halfEdges.count(EdgeKey(t[(k + 1) % 3], t[k])) == 0)
      {
        m_Reason = "the joined mesh is not closed";
        return false;
      }
    }
  }
  // Every vertex's triangles form one fan: following "the edge opposite the vertex" returns after all of them.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> fans(m_Points.size());
  for (const Triangle & t : triangles)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      fans[t[k]].emplace_back(t[(k + 1) % 3], t[(k + 2) % 3]);
    }
  }
  for (const auto & fan : fans)
  {
    if (fan.empty())
    {
      continue;
    }
    std::unordered_map<std::size_t, std::size_t> step(fan.begin(), fan.end());
    std::size_t                                  v = fan.front().first;
    std::size_t                                  visited = 0;
    do
    {
      v = step[v];
      ++visited;
    } while (v != fan.front().first && visited <= fan.size());
    if (visited != fan.size())
    {
      m_Reason = "the joined mesh is pinched at a vertex";
      return false;
    }
  }
  // Unused vertices (trimmed sample points shared by nothing) are compacted away.
  const std::size_t        unused = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> index(m_Points.size(), unused);
  std::vector<VectorType>  points;
  for (Triangle & t : triangles)
  {
    for (std::size_t & v : t)
    {
      if (index[v] == unused)
      {
        index[v] = points.size();
        points.push_back(m_Points[v]);
      }
      v = index[v];
    }
  }
  m_Points = std::move(points);
  m_Triangles = std::move(triangles);
  m_Normals.clear();
  return true;
}

} // namespace itk

#endif
