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
#ifndef itkBSplineClosedSurface_h
#define itkBSplineClosedSurface_h

#include "itkMesh.h"
#include "itkTriangleCell.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace itk
{

/** \class BSplineClosedSurface
 * \brief A closed genus-0 B-spline surface: one element of Liao and Medioni's decomposition (section 4.3.1).
 *
 * The control mesh is rectangular, as in the paper: `meridians` columns around u and `rows` rows in v, from the
 * south pole to the north pole, plus the two poles (Fig. 8). The paper uses a linear B-spline surface with planar
 * caps, fitted meridian by meridian with Powell's method; here the surface is a cubic tensor product,
 * periodic in u (uniform knots) and clamped in v, the first and last v rows of the tensor product being the poles
 * themselves (every u control point of those rows is the one pole point). Why:
 * - the surface is C2 away from the poles, so normals, foot points and the inside test of the decomposition are
 *   smooth functions of the control points, and a dense least-squares fit (BSplineSurfaceElementFitter) is well
 *   posed with 12 x 12 control points: each surface point is an affine combination of at most 16 of them;
 * - the clamped v knots make the surface pass through the pole points, so the surface is closed by construction
 *   and each pole is one unknown (3 coordinates), not a triangle fan of unknowns as in the paper's caps;
 * - the tangent plane at a pole is the plane of the first control ring; the paper forces the cap planar to have it
 *   G1 there. We do not constrain it: the fitter's bending term across the pole (ring point, pole, opposite ring
 *   point) drives the ring towards that plane instead, and Normal() at a pole averages the normals just off it.
 *
 * Parameters: u in [0, meridians), periodic; v in [0, GetVRange()], v = 0 is the south pole. With the control
 * points laid out counterclockwise around the south-to-north axis (as BSplineSurfaceElementFitter does), dS/du x
 * dS/dv points outward, and Sample() gives triangles whose right-hand normals point outward.
 *
 * Control point indices: 0 is the south pole, 1 + row * meridians + meridian the ring points, the last one the north
 * pole.
 *
 * \ingroup TSurfaces
 */
class BSplineClosedSurface
{
public:
  using VectorType = Eigen::Vector3d;
  using MeshType = Mesh<double, 3>;

  /** The control points and weights that make one surface point: at most 4 x 4 entries. */
  struct Weights
  {
    std::array<std::size_t, 16> index{};
    std::array<double, 16>      value{};
    unsigned int                count{ 0 };
  };

  /** Samples of the surface on a regular (u, v) grid, and the closed triangle mesh through them. */
  struct Sampling
  {
    std::vector<VectorType>                 points{};
    std::vector<std::array<double, 2>>      parameters{};
    std::vector<std::array<std::size_t, 3>> triangles{};
  };

  BSplineClosedSurface() = default;

  BSplineClosedSurface(unsigned int meridians, unsigned int rows)
      : m_Meridians{ meridians }, m_Rows{ rows },
        m_ControlPoints(static_cast<std::size_t>(meridians) * rows + 2, VectorType::Zero())
  {
    // A cubic needs four control points along each direction; rows counts the ring rows without the two poles.
    if (meridians < 4 || rows < 2)
    {
      throw std::invalid_argument("BSplineClosedSurface needs at least 4 meridians and 2 rows");
    }
  }

  unsigned int
  GetMeridians() const
  {
    return m_Meridians;
  }
  unsigned int
  GetRows() const
  {
    return m_Rows;
  }
  std::size_t
  GetNumberOfControlPoints() const
  {
    return m_ControlPoints.size();
  }
  std::size_t
  SouthPoleIndex() const
  {
    return 0;
  }
  std::size_t
  NorthPoleIndex() const
  {
    return m_ControlPoints.size() - 1;
  }
  std::size_t
  RingIndex(unsigned int meridian, unsigned int row) const
  {
    return 1 + static_cast<std::size_t>(row) * m_Meridians + (meridian % m_Meridians);
  }

  std::vector<VectorType> &
  GetControlPoints()
  {
    return m_ControlPoints;
  }
  const std::vector<VectorType> &
  GetControlPoints() const
  {
    return m_ControlPoints;
  }

  /** The v parameter of the north pole: the number of polynomial spans in v (control rows with poles, minus 3). */
  double
  GetVRange() const
  {
    return static_cast<double>(m_Rows + 2 - 3);
  }

  /** The v parameter where control row `row` (0: south pole, rows + 1: north pole) has most influence (its Greville
   * abscissa); the fitter's initial surface puts that row's points at the matching latitude. */
  double
  GrevilleV(unsigned int row) const
  {
    return (Knot(row + 1) + Knot(row + 2) + Knot(row + 3)) / 3.0;
  }

  /** The weights of the point S(u, v) and, when asked, of dS/du and dS/dv. */
  void
  ComputeWeights(double u, double v, Weights & point, Weights * du = nullptr, Weights * dv = nullptr) const
  {
    std::array<double, 4> bu{}, dbu{}, bv{}, dbv{};
    const long            firstU = PeriodicBasis(u, bu, dbu);
    const long            firstRow = ClampedBasis(v, bv, dbv);
    point.count = 0;
    if (du != nullptr)
    {
      du->count = 0;
    }
    if (dv != nullptr)
    {
      dv->count = 0;
    }
    for (unsigned int b = 0; b < 4; ++b)
    {
      const long row = firstRow + static_cast<long>(b);
      if (row == 0 || row == static_cast<long>(m_Rows) + 1)
      {
        // A pole row: its u control points are one point, and the u weights sum to 1 (their derivatives to 0).
        const std::size_t pole = row == 0 ? SouthPoleIndex() : NorthPoleIndex();
        Append(point, pole, bv[b]);
        if (dv != nullptr)
        {
          Append(*dv, pole, dbv[b]);
        }
        continue;
      }
      for (unsigned int a = 0; a < 4; ++a)
      {
        const long        meridian = firstU + static_cast<long>(a);
        const std::size_t index =
          RingIndex(static_cast<unsigned int>(Wrap(meridian)), static_cast<unsigned int>(row - 1));
        Append(point, index, bu[a] * bv[b]);
        if (du != nullptr)
        {
          Append(*du, index, dbu[a] * bv[b]);
        }
        if (dv != nullptr)
        {
          Append(*dv, index, bu[a] * dbv[b]);
        }
      }
    }
  }

  VectorType
  Combine(const Weights & weights) const
  {
    VectorType sum = VectorType::Zero();
    for (unsigned int k = 0; k < weights.count; ++k)
    {
      sum += weights.value[k] * m_ControlPoints[weights.index[k]];
    }
    return sum;
  }

  VectorType
  Evaluate(double u, double v) const
  {
    Weights point;
    ComputeWeights(u, v, point);
    return Combine(point);
  }

  void
  EvaluateWithDerivatives(double u, double v, VectorType & point, VectorType & du, VectorType & dv) const
  {
    Weights w, wu, wv;
    ComputeWeights(u, v, w, &wu, &wv);
    point = Combine(w);
    du = Combine(wu);
    dv = Combine(wv);
  }

  /** The outward unit normal, dS/du x dS/dv normalised. At a pole dS/du vanishes; there the normals of a ring just
   * off the pole are averaged, which is the normal of the pole's tangent plane when the cap is planar. */
  VectorType
  Normal(double u, double v) const
  {
    VectorType point, du, dv;
    EvaluateWithDerivatives(u, v, point, du, dv);
    VectorType normal = du.cross(dv);
    if (normal.norm() > 1e-12 * std::max(1.0, du.squaredNorm() + dv.squaredNorm()))
    {
      return normal.normalized();
    }
    const double offPole = v < 0.5 * GetVRange() ? 1e-3 : GetVRange() - 1e-3;
    VectorType   sum = VectorType::Zero();
    for (unsigned int k = 0; k < 8; ++k)
    {
      EvaluateWithDerivatives(m_Meridians * k / 8.0, offPole, point, du, dv);
      sum += du.cross(dv).normalized();
    }
    return sum.norm() > 0.0 ? VectorType(sum.normalized()) : VectorType(VectorType::UnitZ());
  }

  /** Samples `perSpanU` points per u span and `perSpanV` per v span, the two poles once each, and the closed
   * triangle mesh through them (quads split along one diagonal, fans at the poles), oriented outward. */
  Sampling
  Sample(unsigned int perSpanU, unsigned int perSpanV) const
  {
    Sampling           sampling;
    const unsigned int columns = std::max(3u, m_Meridians * std::max(1u, perSpanU));
    const unsigned int steps = std::max(2u, static_cast<unsigned int>(GetVRange()) * std::max(1u, perSpanV));
    const double       du = static_cast<double>(m_Meridians) / columns;
    const double       dv = GetVRange() / steps;
    auto               add = [&sampling, this](double u, double v) {
      sampling.points.push_back(Evaluate(u, v));
      sampling.parameters.push_back({ u, v });
    };
    add(0.0, 0.0);
    for (unsigned int k = 1; k < steps; ++k)
    {
      for (unsigned int l = 0; l < columns; ++l)
      {
        add(l * du, k * dv);
      }
    }
    add(0.0, GetVRange());
    const std::size_t north = sampling.points.size() - 1;
    auto              ring = [columns](unsigned int k, unsigned int l) -> std::size_t {
      return 1 + static_cast<std::size_t>(k - 1) * columns + (l % columns);
    };
    for (unsigned int l = 0; l < columns; ++l)
    {
      // East (u) x north (v) is outward: quads go east then north; the south fan goes (pole, east, west), the
      // north fan (west, east, pole).
      sampling.triangles.push_back({ 0, ring(1, l + 1), ring(1, l) });
      for (unsigned int k = 1; k + 1 < steps; ++k)
      {
        sampling.triangles.push_back({ ring(k, l), ring(k, l + 1), ring(k + 1, l + 1) });
        sampling.triangles.push_back({ ring(k, l), ring(k + 1, l + 1), ring(k + 1, l) });
      }
      sampling.triangles.push_back({ ring(steps - 1, l), ring(steps - 1, l + 1), north });
    }
    return sampling;
  }

  /** The signed volume of a sampling's triangles: positive when they face outward. */
  static double
  SignedVolume(const Sampling & sampling)
  {
    double volume = 0.0;
    for (const auto & t : sampling.triangles)
    {
      volume += sampling.points[t[0]].dot(sampling.points[t[1]].cross(sampling.points[t[2]])) / 6.0;
    }
    return volume;
  }

  /** The sampling as an ITK mesh of triangles. */
  static typename MeshType::Pointer
  ToMesh(const Sampling & sampling)
  {
    using TriangleType = TriangleCell<typename MeshType::CellType>;
    auto mesh = MeshType::New();
    for (std::size_t i = 0; i < sampling.points.size(); ++i)
    {
      typename MeshType::PointType point;
      for (unsigned int axis = 0; axis < 3; ++axis)
      {
        point[axis] = sampling.points[i][axis];
      }
      mesh->SetPoint(i, point);
    }
    for (std::size_t c = 0; c < sampling.triangles.size(); ++c)
    {
      typename MeshType::CellAutoPointer cell;
      cell.TakeOwnership(new TriangleType);
      for (unsigned int k = 0; k < 3; ++k)
      {
        cell->SetPointId(k, sampling.triangles[c][k]);
      }
      mesh->SetCell(c, cell);
    }
    return mesh;
  }

private:
  static void
  Append(Weights & weights, std::size_t index, double value)
  {
    // Entries of one control point (a pole reached through several rows) are merged, so a weight list never
    // names the same unknown twice.
    for (unsigned int k = 0; k < weights.count; ++k)
    {
      if (weights.index[k] == index)
      {
        weights.value[k] += value;
        return;
      }
    }
    weights.index[weights.count] = index;
    weights.value[weights.count] = value;
    ++weights.count;
  }

  long
  Wrap(long meridian) const
  {
    const long m = static_cast<long>(m_Meridians);
    return ((meridian % m) + m) % m;
  }

  /** Uniform periodic cubic: the four weights (and derivatives) of meridians first .. first + 3 at u. Meridian i
   * has its largest weight, 2/3, at u = i. */
  long
  PeriodicBasis(double u, std::array<double, 4> & b, std::array<double, 4> & db) const
  {
    const double period = static_cast<double>(m_Meridians);
    double       wrapped = std::fmod(u, period);
    if (wrapped < 0.0)
    {
      wrapped += period;
    }
    const double span = std::floor(wrapped);
    const double t = wrapped - span;
    const double s = 1.0 - t;
    b = { s * s * s / 6.0,
          (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0,
          (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
          t * t * t / 6.0 };
    db = { -0.5 * s * s, 0.5 * (3.0 * t * t - 4.0 * t), 0.5 * (-3.0 * t * t + 2.0 * t + 1.0), 0.5 * t * t };
    return static_cast<long>(span) - 1;
  }

  /** Knot k of the clamped cubic knot vector in v: 0 0 0 0 1 2 ... K K K K with K = GetVRange(). */
  double
  Knot(long k) const
  {
    const double range = GetVRange();
    return std::min(range, std::max(0.0, static_cast<double>(k - 3)));
  }

  /** Clamped cubic (Cox-de Boor): the weights (and derivatives) of control rows first .. first + 3 at v. */
  long
  ClampedBasis(double v, std::array<double, 4> & b, std::array<double, 4> & db) const
  {
    const double range = GetVRange();
    const double clamped = std::min(range, std::max(0.0, v));
    const long   span = std::min(static_cast<long>(range) - 1, static_cast<long>(std::floor(clamped))) + 3;
    // Degree 0..3 on the knot interval [Knot(span), Knot(span + 1)); basis[j] is row span - degree + j.
    std::array<double, 4> basis{ 1.0, 0.0, 0.0, 0.0 };
    std::array<double, 3> quadratic{};
    for (unsigned int degree = 1; degree <= 3; ++degree)
    {
      std::array<double, 4> next{};
      for (unsigned int j = 0; j <= degree; ++j)
      {
        const long   i = span - static_cast<long>(degree) + static_cast<long>(j);
        const double left = j >= 1 ? basis[j - 1] : 0.0;
        const double right = j < degree ? basis[j] : 0.0;
        const double a = Knot(i + degree) - Knot(i);
        const double c = Knot(i + degree + 1) - Knot(i + 1);
        next[j] = (a > 0.0 ? (clamped - Knot(i)) / a * left : 0.0) +
                  (c > 0.0 ? (Knot(i + degree + 1) - clamped) / c * right : 0.0);
      }
      if (degree == 2)
      {
        quadratic = { next[0], next[1], next[2] };
      }
      basis = next;
    }
    for (unsigned int j = 0; j < 4; ++j)
    {
      // N'_{i,3} = 3 (N_{i,2} / (t_{i+3} - t_i) - N_{i+1,2} / (t_{i+4} - t_{i+1})), rows i = span - 3 + j.
      const long   i = span - 3 + static_cast<long>(j);
      const double left = j >= 1 ? quadratic[j - 1] : 0.0;
      const double right = j < 3 ? quadratic[j] : 0.0;
      const double a = Knot(i + 3) - Knot(i);
      const double c = Knot(i + 4) - Knot(i + 1);
      db[j] = 3.0 * ((a > 0.0 ? left / a : 0.0) - (c > 0.0 ? right / c : 0.0));
      b[j] = basis[j];
    }
    return span - 3;
  }

  unsigned int            m_Meridians{ 0 };
  unsigned int            m_Rows{ 0 };
  std::vector<VectorType> m_ControlPoints{};
};

} // namespace itk

#endif
