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
#ifndef itkBSplineSnakeFitter_h
#define itkBSplineSnakeFitter_h

#include "itkBSplineClosedCurve.h"
#include "itkPointCloudNeighbourhood.h"

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

namespace itk
{

/** \class BSplineSnakeFitter
 * \brief Fits a closed B-snake (BSplineClosedCurve) to a point cloud by minimising
 * E_total = W_int E_int + E_ext (Liao and Medioni, sections 3.1-3.2).
 *
 * E_ext has two sums of squared distances: from curve samples to their nearest data points (the attraction field
 * around the data, which makes a curve that starts outside shrink onto the cloud) and from data points to their
 * nearest curve points (which makes the fitted parts exact). E_int = sum_i |c_{i-1} - 2 c_i + c_{i+1}|^2, the
 * control polygon's bending, weighted by W_int per data term.
 *
 * The paper minimises with Powell's method. Here the nearest points are re-found and the control points solved
 * for in closed form, again and again (a Gauss-Newton scheme on foot points): each solve is a banded least-squares
 * problem (every curve point depends on four control points, so the normal matrix has seven diagonals, cyclic),
 * solved by preconditioned conjugate gradients from the current control points in a few sweeps of O(n), where
 * Powell needs O(n) line searches of the whole energy per sweep. A fit converges in tens of solves.
 *
 * Two modes. Enclose (the outer contour and every element of the decomposition): every curve sample is pulled
 * to its nearest data point until the curve stops, and then, for a few solves, the data points within the
 * tolerance pull it too (with a weight falling to zero at the tolerance), which centres it in noisy data; so the
 * curve spans the mouths of narrow cavities and the gaps between objects instead of folding into them, and what
 * it cannot reach is left to FindResiduals(). Refit (the final contours, which start on the boundary): every data point
 * given pulls the curve, and curve samples are pulled only by data within the tolerance, so that a stretch without data
 * (points removed) is bridged smoothly.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension = 2>
class ITK_TEMPLATE_EXPORT BSplineSnakeFitter
{
public:
  using CurveType = BSplineClosedCurve<VDimension>;
  using PointType = typename CurveType::PointType;
  using NeighbourhoodType = PointCloudNeighbourhood<VDimension>;

  enum class Mode
  {
    Enclose,
    Refit
  };

  struct Settings
  {
    /** The data's unit length (their typical spacing); the curve is sampled at half of it. */
    double unit{ 1.0 };
    /** The distance within which a data point counts as fitted, tau. */
    double tolerance{ 2.5 };
    /** W_int, per data term. */
    double smoothness{ 0.05 };
    /** The solves at most; a fit stops earlier when no control point moves more than 10^-3 units. */
    unsigned int maximumIterations{ 200 };
    /** The largest move of a control point per solve, in units. */
    double maximumStep{ 2.0 };
    /** Enclose: the solves that centre the shrunk curve in the data near it. */
    unsigned int centringSolves{ 8 };
  };

  /** The data points left unfitted and the bad spans: runs of consecutive curve samples with no data point
   * within the tolerance. */
  struct Residuals
  {
    std::vector<std::size_t>            residualPoints{};
    std::vector<std::vector<PointType>> badSpans{};
    std::vector<std::vector<double>>    badSpanParameters{};
    std::vector<double>                 distances{};
    double                              meanDistance{ 0.0 };
  };

  explicit BSplineSnakeFitter(Settings settings) : m_Settings(settings) {}

  /** Section 3.2: the polygon of the farthest data points in `directions` sampled directions around the centre of
   * mass, pushed out by `margin` so that it encloses the data, as a curve of `controlPoints` control points.
   * A direction with no data point takes the mean radius of the others. */
  static CurveType
  InitialCurve(const std::vector<PointType> & points,
               unsigned int                   directions,
               double                         margin,
               double                         controlPointSpacing);

  CurveType
  Fit(const CurveType & initial, const NeighbourhoodType & data, Mode mode) const;

  Residuals
  FindResiduals(const CurveType & curve, const NeighbourhoodType & data) const;

  /** The distance from each data point to the curve (its foot point found on samples, refined by Newton). */
  std::vector<double>
  DistancesToCurve(const CurveType & curve, const std::vector<PointType> & points) const;

private:
  /** The normal equations of one solve: sparse symmetric rows (at most seven entries each) and a right-hand side
   * per coordinate. */
  struct NormalEquations
  {
    explicit NormalEquations(std::size_t size) : rows(size), rightHandSide(size, std::array<double, VDimension>{}) {}
    void
    Add(std::size_t row, std::size_t column, double value);
    std::vector<PointType>
    Solve(const std::vector<PointType> & start) const;

    std::vector<std::vector<std::pair<std::size_t, double>>> rows;
    std::vector<std::array<double, VDimension>>              rightHandSide;
  };

  struct FootPoints
  {
    std::vector<double> parameters{};
    std::vector<double> distances{};
  };

  FootPoints
  FindFootPoints(const CurveType & curve, const std::vector<PointType> & points) const;

  Settings m_Settings{};
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkBSplineSnakeFitter.hxx"
#endif

#endif
