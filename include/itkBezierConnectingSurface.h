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
#ifndef itkBezierConnectingSurface_h
#define itkBezierConnectingSurface_h

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

namespace itk
{

/** \class BezierConnectingSurface
 * \brief The cubic Bezier blending surface that joins two elements of a decomposition across the gap between their
 * trimmed boundaries, G1 with both (Liao and Medioni, sections 4.4.1-4.4.4).
 *
 * Each boundary is a closed polygon on an element's surface, given in the direction of that surface's boundary
 * half-edges (the kept surface on its left seen from outside), with the element's outward normal at every vertex.
 * Then:
 * - the cross-border tangent at a vertex is CT = T x N (4.4.3): T the boundary's tangent, N the outward normal. It
 *   lies in the element's tangent plane and points away from the kept surface, into the gap;
 * - both boundaries are parameterised by arc length, w in [0, 1). The second one runs backwards, so that the strip
 *   is oriented like both elements (the paper's polarity D, 4.4.2, follows from the half-edge directions here); its
 *   offset K is the one of N equally spaced shifts that minimises sum |C1(w_i) - C2(w_i + K)|^2 (4.4.2);
 * - G(t, w) = (1-t)^3 C1 + 3 (1-t)^2 t (C1 + a1 CT1) + 3 (1-t) t^2 (C2 + a2 CT2) + t^3 C2 (4.4.1), with tangent
 *   lengths a_k = m_k |C1(w) - C2(w)|. dG/dt at t = 0 is 3 a1 CT1, in the first element's tangent plane, and at
 *   t = 1 it is -3 a2 CT2, in the second's: the junctions are G1 for any m_k > 0, which is why the paper can tune the
 *   tangents' norms freely. Here m1 and m2 are fitted to the data points of the gap (FitTangentLengths); the paper
 *   also moves the boundary curves' control points, here the boundaries are fixed where the elements were trimmed.
 *
 * Triangulate() gives rows of constant t, the two boundaries' own vertices as the first and last rows, so the strip
 * closes exactly onto both trimmed elements.
 *
 * \ingroup TSurfaces
 */
class BezierConnectingSurface
{
public:
  using VectorType = Eigen::Vector3d;
  using Triangle = std::array<std::size_t, 3>;

  /** A closed boundary on an element: vertices in half-edge order and the element's outward normal at each. */
  struct Boundary
  {
    std::vector<VectorType> points{};
    std::vector<VectorType> normals{};
  };

  /** The strip's triangles. Indices below the first boundary's size name its vertices, the next ones the second
   * boundary's (in their given order), the rest `interior`. */
  struct Triangulation
  {
    std::vector<VectorType> interior{};
    std::vector<Triangle>   triangles{};
  };

  /** The tangent-length multipliers m1, m2 start here: a cubic through a quarter circle has handles of 0.39 of its
   * chord. */
  static constexpr double InitialTangentLength = 0.4;

  BezierConnectingSurface(const Boundary & first, const Boundary & second)
  {
    if (first.points.size() < 3 || second.points.size() < 3 || first.normals.size() != first.points.size() ||
        second.normals.size() != second.points.size())
    {
      throw std::invalid_argument("a connecting surface needs two closed boundaries of at least 3 vertices");
    }
    m_Curves[0] = MakeCurve(first, false);
    m_Curves[1] = MakeCurve(second, true);
    FindOffset();
  }

  /** The offset K of the second boundary's parameter (4.4.2). */
  double
  GetOffset() const
  {
    return m_Offset;
  }

  void
  SetTangentLengths(double first, double second)
  {
    m_TangentLength = { first, second };
  }
  std::array<double, 2>
  GetTangentLengths() const
  {
    return m_TangentLength;
  }

  /** The boundary curve C_k(w) and its cross-border tangent CT_k(w), k = 0 or 1, in the common parameter. */
  VectorType
  Curve(unsigned int k, double w) const
  {
    return Interpolate(m_Curves[k], m_Curves[k].points, CurveParameter(k, w));
  }
  VectorType
  CrossBorderTangent(unsigned int k, double w) const
  {
    const VectorType tangent = Interpolate(m_Curves[k], m_Curves[k].crossTangents, CurveParameter(k, w));
    return tangent.norm() > 0.0 ? VectorType(tangent.normalized()) : tangent;
  }

  /** G(t, w) of the class comment. */
  VectorType
  Evaluate(double t, double w) const
  {
    const auto   b = BezierPoints(w);
    const double s = 1.0 - t;
    return s * s * s * b[0] + 3.0 * s * s * t * b[1] + 3.0 * s * t * t * b[2] + t * t * t * b[3];
  }

  /** dG/dt: 3 a1 CT1 at t = 0 and -3 a2 CT2 at t = 1. */
  VectorType
  DerivativeAcross(double t, double w) const
  {
    const auto   b = BezierPoints(w);
    const double s = 1.0 - t;
    return 3.0 * s * s * (b[1] - b[0]) + 6.0 * s * t * (b[2] - b[1]) + 3.0 * t * t * (b[3] - b[2]);
  }

  /** Chooses m1, m2 in [0.05, 1] that minimise the mean squared distance from `data` (the points of the gap) to
   * the surface, each distance capped at `cap`, by a coarse grid and a finer one around its best (no tuning of the
   * boundaries, see the class comment). Keeps the initial lengths when `data` is empty. */
  void
  FitTangentLengths(const std::vector<VectorType> & data, double cap)
  {
    if (data.empty())
    {
      return;
    }
    std::array<double, 2> best = m_TangentLength;
    double                bestEnergy = Energy(data, cap);
    double                step = 0.1;
    for (unsigned int level = 0; level < 2; ++level, step /= 4.0)
    {
      const std::array<double, 2> centre = best;
      for (int i = -4; i <= 4; ++i)
      {
        for (int j = -4; j <= 4; ++j)
        {
          m_TangentLength = { std::clamp(centre[0] + i * step, 0.05, 1.0),
                              std::clamp(centre[1] + j * step, 0.05, 1.0) };
          const double energy = Energy(data, cap);
          if (energy < bestEnergy)
          {
            bestEnergy = energy;
            best = m_TangentLength;
          }
        }
      }
    }
    m_TangentLength = best;
  }

  /** Rows of constant t about `spacing` apart; inner rows of equally spaced w, at least as many as the longer
   * boundary has vertices; consecutive rows joined by merging their w (oriented like the elements). */
  Triangulation
  Triangulate(double spacing) const
  {
    const std::size_t n0 = m_Curves[0].points.size();
    const std::size_t n1 = m_Curves[1].points.size();
    // Enough rows for the longest curve across and columns for the longest row, so no edge exceeds the spacing
    // by much (the boundaries' own vertices excepted).
    double across = 0.0;
    double perimeter = std::max(m_Curves[0].length, m_Curves[1].length);
    for (unsigned int i = 0; i < Samples(); i += 4)
    {
      const double w = static_cast<double>(i) / Samples();
      double       length = 0.0;
      for (unsigned int k = 0; k < 16; ++k)
      {
        length += (Evaluate((k + 1) / 16.0, w) - Evaluate(k / 16.0, w)).norm();
      }
      across = std::max(across, length);
    }
    for (const double t : { 0.25, 0.5, 0.75 })
    {
      double length = 0.0;
      for (unsigned int i = 0; i < Samples(); ++i)
      {
        length +=
          (Evaluate(t, static_cast<double>(i + 1) / Samples()) - Evaluate(t, static_cast<double>(i) / Samples()))
            .norm();
      }
      perimeter = std::max(perimeter, length);
    }
    const auto        rows = static_cast<unsigned int>(std::max(2.0, std::ceil(across / spacing)));
    const std::size_t columns =
      std::max({ n0, n1, static_cast<std::size_t>(std::ceil(perimeter / spacing)), std::size_t{ 3 } });
    Triangulation strip;
    // A row: its vertices' indices and parameters, in ascending w from its first vertex.
    struct Row
    {
      std::vector<std::size_t> index{};
      std::vector<double>      w{};
    };
    std::vector<Row> all(rows + 1);
    for (std::size_t i = 0; i < n0; ++i)
    {
      all[0].index.push_back(i);
      all[0].w.push_back(m_Curves[0].parameter[i]);
    }
    for (unsigned int r = 1; r < rows; ++r)
    {
      const double t = static_cast<double>(r) / rows;
      for (std::size_t c = 0; c < columns; ++c)
      {
        const double w = static_cast<double>(c) / columns;
        all[r].index.push_back(n0 + n1 + strip.interior.size());
        all[r].w.push_back(w);
        strip.interior.push_back(Evaluate(t, w));
      }
    }
    // The second boundary is stored reversed; its vertex k (in strip order) is the given vertex n1 - 1 - k.
    std::vector<std::pair<double, std::size_t>> last;
    for (std::size_t k = 0; k < n1; ++k)
    {
      last.emplace_back(CommonParameter(m_Curves[1].parameter[k]), n0 + (n1 - 1 - k));
    }
    std::sort(last.begin(), last.end());
    for (const auto & entry : last)
    {
      all[rows].w.push_back(entry.first);
      all[rows].index.push_back(entry.second);
    }
    for (unsigned int r = 0; r < rows; ++r)
    {
      Zip(all[r].index, all[r].w, all[r + 1].index, all[r + 1].w, strip.triangles);
    }
    return strip;
  }

private:
  struct Polygon
  {
    std::vector<VectorType> points{};
    std::vector<VectorType> crossTangents{};
    std::vector<double>     parameter{};
    double                  length{ 0.0 };
  };

  /** The cubic's four control points across the gap at w: C1, C1 + a1 CT1, C2 + a2 CT2, C2. */
  std::array<VectorType, 4>
  BezierPoints(double w) const
  {
    const VectorType c1 = Curve(0, w);
    const VectorType c2 = Curve(1, w);
    const double     chord = (c2 - c1).norm();
    return { { c1,
               c1 + m_TangentLength[0] * chord * CrossBorderTangent(0, w),
               c2 + m_TangentLength[1] * chord * CrossBorderTangent(1, w),
               c2 } };
  }

  static unsigned int
  Samples()
  {
    return 96;
  }

  static Polygon
  MakeCurve(const Boundary & boundary, bool reversed)
  {
    const std::size_t n = boundary.points.size();
    Polygon           curve;
    // Cross-border tangents in the boundary's own (half-edge) direction: T x N points away from the kept surface.
    std::vector<VectorType> cross(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      const VectorType tangent = boundary.points[(i + 1) % n] - boundary.points[(i + n - 1) % n];
      VectorType       across = tangent.cross(boundary.normals[i]);
      cross[i] = across.norm() > 0.0 ? VectorType(across.normalized()) : VectorType::Zero();
    }
    for (std::size_t k = 0; k < n; ++k)
    {
      const std::size_t i = reversed ? n - 1 - k : k;
      curve.points.push_back(boundary.points[i]);
      curve.crossTangents.push_back(cross[i]);
    }
    double length = 0.0;
    for (std::size_t k = 0; k < n; ++k)
    {
      curve.parameter.push_back(length);
      length += (curve.points[(k + 1) % n] - curve.points[k]).norm();
    }
    if (!(length > 0.0))
    {
      throw std::invalid_argument("a connecting surface's boundary has no length");
    }
    for (double & w : curve.parameter)
    {
      w /= length;
    }
    curve.length = length;
    return curve;
  }

  /** The second curve's own parameter at common parameter w (the first curve's is w itself). */
  double
  CurveParameter(unsigned int k, double w) const
  {
    return Wrap(k == 0 ? w : w + m_Offset);
  }
  /** The common parameter of the second curve's own parameter s. */
  double
  CommonParameter(double s) const
  {
    return Wrap(s - m_Offset);
  }

  static double
  Wrap(double w)
  {
    const double wrapped = w - std::floor(w);
    return wrapped >= 1.0 ? 0.0 : wrapped;
  }

  /** Piecewise linear interpolation of per-vertex values at the curve's own parameter s. */
  static VectorType
  Interpolate(const Polygon & curve, const std::vector<VectorType> & values, double s)
  {
    const std::size_t n = curve.parameter.size();
    const auto        after = std::upper_bound(curve.parameter.begin(), curve.parameter.end(), s);
    const std::size_t i = static_cast<std::size_t>(after - curve.parameter.begin()) - 1;
    const double      start = curve.parameter[i];
    const double      end = i + 1 < n ? curve.parameter[i + 1] : 1.0;
    const double      f = end > start ? (s - start) / (end - start) : 0.0;
    return (1.0 - f) * values[i] + f * values[(i + 1) % n];
  }

  void
  FindOffset()
  {
    double bestError = std::numeric_limits<double>::max();
    for (unsigned int k = 0; k < Samples(); ++k)
    {
      const double offset = static_cast<double>(k) / Samples();
      double       error = 0.0;
      for (unsigned int i = 0; i < Samples(); ++i)
      {
        const double w = static_cast<double>(i) / Samples();
        error += (Interpolate(m_Curves[0], m_Curves[0].points, w) -
                  Interpolate(m_Curves[1], m_Curves[1].points, Wrap(w + offset)))
                   .squaredNorm();
      }
      if (error < bestError)
      {
        bestError = error;
        m_Offset = offset;
      }
    }
  }

  /** The mean squared distance from the data to the surface: each datum's nearest sample of a grid over (t, w),
   * then the segments of the grid through that sample (the nearest sample alone favours short tangents, whose
   * samples crowd at the boundaries). */
  double
  Energy(const std::vector<VectorType> & data, double cap) const
  {
    constexpr unsigned int  rows = 24;
    constexpr unsigned int  columns = 48;
    std::vector<VectorType> grid;
    grid.reserve((rows + 1) * columns);
    for (unsigned int r = 0; r <= rows; ++r)
    {
      for (unsigned int c = 0; c < columns; ++c)
      {
        grid.push_back(Evaluate(static_cast<double>(r) / rows, static_cast<double>(c) / columns));
      }
    }
    auto at = [&grid](unsigned int r, unsigned int c) -> const VectorType & { return grid[r * columns + c % columns]; };
    double energy = 0.0;
    for (const VectorType & datum : data)
    {
      std::size_t nearest = 0;
      double      best = std::numeric_limits<double>::max();
      for (std::size_t g = 0; g < grid.size(); ++g)
      {
        const double squared = (grid[g] - datum).squaredNorm();
        if (squared < best)
        {
          best = squared;
          nearest = g;
        }
      }
      const unsigned int r = static_cast<unsigned int>(nearest / columns);
      const unsigned int c = static_cast<unsigned int>(nearest % columns);
      const VectorType & centre = grid[nearest];
      if (r > 0)
      {
        best = std::min(best, SegmentDistanceSquared(datum, at(r - 1, c), centre));
      }
      if (r < rows)
      {
        best = std::min(best, SegmentDistanceSquared(datum, centre, at(r + 1, c)));
      }
      best = std::min(best, SegmentDistanceSquared(datum, at(r, c + columns - 1), centre));
      best = std::min(best, SegmentDistanceSquared(datum, centre, at(r, c + 1)));
      energy += std::min(best, cap * cap);
    }
    return energy / static_cast<double>(data.size());
  }

  static double
  SegmentDistanceSquared(const VectorType & p, const VectorType & a, const VectorType & b)
  {
    const VectorType along = b - a;
    const double     length = along.squaredNorm();
    const double     f = length > 0.0 ? std::clamp((p - a).dot(along) / length, 0.0, 1.0) : 0.0;
    return (a + f * along - p).squaredNorm();
  }

  /** Joins two rows (cyclic, ascending w) with triangles whose edges run against the first row's order and along
   * the second's, so the strip's boundaries are the reverse of the elements' boundary half-edges. */
  static void
  Zip(const std::vector<std::size_t> & first,
      const std::vector<double> &      firstW,
      const std::vector<std::size_t> & second,
      const std::vector<double> &      secondW,
      std::vector<Triangle> &          triangles)
  {
    const std::size_t na = first.size();
    const std::size_t nb = second.size();
    // The second row unrolled from its first vertex at or after the first row's first vertex.
    std::size_t start = 0;
    double      closest = std::numeric_limits<double>::max();
    for (std::size_t j = 0; j < nb; ++j)
    {
      const double ahead = Wrap(secondW[j] - firstW[0]);
      if (ahead < closest)
      {
        closest = ahead;
        start = j;
      }
    }
    auto a = [&](std::size_t i) { return first[i % na]; };
    auto aw = [&](std::size_t i) { return i < na ? firstW[i] : firstW[0] + 1.0; };
    auto b = [&](std::size_t k) { return second[(start + k) % nb]; };
    auto bw = [&](std::size_t k) {
      return firstW[0] + Wrap(secondW[(start + k) % nb] - firstW[0]) + (k < nb ? 0.0 : 1.0);
    };
    std::size_t i = 0;
    std::size_t k = 0;
    while (i < na || k < nb)
    {
      const bool advanceFirst = k == nb || (i < na && aw(i + 1) <= bw(k + 1));
      if (advanceFirst)
      {
        triangles.push_back({ a(i + 1), a(i), b(k) });
        ++i;
      }
      else
      {
        triangles.push_back({ a(i), b(k), b(k + 1) });
        ++k;
      }
    }
  }

  std::array<Polygon, 2> m_Curves{};
  double                 m_Offset{ 0.0 };
  std::array<double, 2>  m_TangentLength{ { InitialTangentLength, InitialTangentLength } };
};

} // namespace itk

#endif
