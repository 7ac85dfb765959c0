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
#ifndef itkBSplineSurfaceElementFitter_h
#define itkBSplineSurfaceElementFitter_h

#include "itkBSplineClosedSurface.h"
#include "itkPointCloudNeighbourhood.h"

#include <Eigen/Dense>

#include <cstddef>
#include <vector>

namespace itk
{

/** \class BSplineSurfaceElementFitter
 * \brief Fits one closed B-spline surface element (BSplineClosedSurface) to a point set: Liao and Medioni,
 * sections 4.1 (initialisation) and 4.3 (element fitting).
 *
 * Initialisation (4.1): the control points are placed in the data's principal (PCA) frame, centred at the centre
 * of mass, at the farthest data point found in a cone around each control point's direction; a direction whose cone
 * holds no data point gets a default radius, the radius in that direction of the ellipsoid whose semi-axes are the
 * data's extents along the principal axes (the paper says only "a predefined constant"; the ellipsoid keeps the
 * default on the scale and the shape of the data). Every radius is enlarged by a margin so that the surface starts
 * outside the data and shrinks onto it, as the paper's initial curve "encloses all of the data points". The pole
 * axis is the principal axis of largest spread, so that the poles sit at the far ends of an elongated cloud and the
 * coarse middle of the net spans the rest. Measured on a torus (R 10, r 4): with the poles on the axis through the
 * hole, the dense rows around the pole follow the inner wall into the hole in two solves, the two caps meet at the
 * waist and no residual is left to reveal the hole; with the poles in the torus's plane the caps stay 3 units
 * above and below the waist and the inner wall is residual.
 *
 * Fitting (4.3): minimises E_total = W_int E_int + E_ext, E_ext the distance between the surface and the data (the
 * paper's attraction field) and E_int the bending of the control net. The paper minimises it with Powell's method,
 * meridian by meridian (cap, curve and mesh fitting, Fig. 7), because its energy is evaluated, not differentiated.
 * Here every term is a squared distance between a point that is linear in the control points and a fixed target
 * once the correspondences are fixed, so the energy is quadratic and one dense linear least-squares solve (Eigen,
 * 3 right-hand sides, 12 x 12 + 2 unknowns) minimises it exactly; the correspondences are re-found and the solve
 * repeated (an iterated closest-point scheme). That takes a few tens of solves instead of the thousands of energy
 * evaluations Powell's direction set needs for hundreds of variables, and needs no splitting into strips. Terms:
 * - shrink-wrap: each surface sample is pulled to its nearest data point, fully within the tolerance and with a
 *   weight falling as (tolerance / distance)^p beyond, so that the surface over a hole or a gap (a "bad patch") is
 *   left to the bending term and spans it instead of being sucked in;
 * - data to surface: each data point near the surface pulls its foot point (the nearest surface point, found by
 *   Gauss-Newton from the nearest sample), so the surface covers the data evenly; points farther away are
 *   residuals left for the decomposition;
 * - bending: second differences of the control net along the rings (periodic), along the meridians and across each
 *   pole (ring point, pole, opposite ring point), weighted by W_int;
 * - a small damping towards the previous control points, which keeps the solve well posed when a part of the
 *   surface has no data near it.
 *
 * The solves run in two phases. The shrink-wrap (wrapIterations solves, W_int = wrapSmoothness, p = wrapFalloff,
 * data within one tolerance pull) brings a stiff surface down onto the data from outside. Then the points it reached
 * (within the tolerance: the inliers) are fitted closely (at most maximumIterations solves, W_int = smoothness, p = 4,
 * inliers within two tolerances pull, samples are drawn to inliers only). Fixing the inliers is what keeps the
 * surface out of tunnels and holes: with one phase of W_int 0.02 each solve brought more of a tunnel's wall within
 * reach and the surface of a sphere with a tunnel (R 16, r 5) crept through it to 0.75 units of the centre; with the
 * two phases it stops at the mouth (14.2 units from the centre, the mouth being at 15.2) and leaves the wall as
 * residual data. A phase also ends when no control point moves more than StoppingMove units in a solve.
 *
 * Classify() reports the residual data points (farther than the tolerance from the surface) and the bad patches
 * (samples of the surface, about one per unit length, with no data point within the tolerance): the input of the
 * decomposition (section 4.2).
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension = 3>
class ITK_TEMPLATE_EXPORT BSplineSurfaceElementFitter
{
public:
  static_assert(VDimension == 3, "BSplineSurfaceElementFitter fits closed surfaces in 3D");

  using PointType = Point<double, 3>;
  using VectorType = Eigen::Vector3d;
  using SurfaceType = BSplineClosedSurface;

  struct Settings
  {
    unsigned int meridians{ 12 };
    unsigned int rows{ 12 };
    /** The data's sampling step: the length scale of samples, margins and stopping. */
    double unit{ 1.0 };
    /** Residual and bad-patch distance; also where the shrink-wrap weight starts to fall. */
    double tolerance{ 2.0 };
    /** W_int, relative to the data terms. */
    double smoothness{ 0.02 };
    /** W_int of the shrink-wrap that precedes the fit: stiff, so the surface does not follow tunnels in. */
    double wrapSmoothness{ 0.5 };
    /** Beyond the tolerance, a sample's pull falls as (tolerance / distance)^wrapFalloff in the shrink-wrap. */
    double wrapFalloff{ 4.0 };
    /** In the shrink-wrap, data points within this many tolerances pull their foot points. */
    double wrapAttraction{ 1.0 };
    /** Solves of the shrink-wrap, then of the fit (at most). */
    unsigned int wrapIterations{ 10 };
    unsigned int maximumIterations{ 12 };
    /** How far outside the farthest data the initial surface starts, in units. */
    double margin{ 1.5 };
  };

  /** Where each data point meets the surface. */
  struct Foot
  {
    double u{ 0.0 };
    double v{ 0.0 };
    double distance{ 0.0 };
  };

  struct Classification
  {
    std::vector<Foot>        feet{};
    std::vector<std::size_t> residual{};
    std::vector<VectorType>  badSamples{};
    /** The outward unit normal of the surface at each bad sample. */
    std::vector<VectorType> badNormals{};
    double                  meanDistance{ 0.0 };
    double                  medianDistance{ 0.0 };
  };

  struct Result
  {
    SurfaceType  surface{};
    unsigned int iterations{ 0 };
    /** The largest control point move of the last solve, in units. */
    double lastMove{ 0.0 };
  };

  BSplineSurfaceElementFitter(std::vector<PointType> points, Settings settings);

  /** The initial surface of section 4.1. */
  SurfaceType
  Initialise() const;

  /** Initialise() then the iterated least-squares fit. Throws std::runtime_error if the fit leaves finite numbers. */
  Result
  Fit() const;

  /** Distances from the data to `surface`, its residual data points and its bad-patch samples for `tolerance`. */
  Classification
  Classify(const SurfaceType & surface, double tolerance) const;

  /** Samples per span that put the surface's samples about `spacing` apart along its longest spans. */
  static unsigned int
  SamplesPerSpan(const SurfaceType & surface, double spacing);

  const std::vector<PointType> &
  GetPoints() const
  {
    return m_Points;
  }

private:
  using Neighbourhood = PointCloudNeighbourhood<3>;

  struct Frame
  {
    VectorType centre{ VectorType::Zero() };
    /** Columns: the two equatorial axes and the pole axis, right-handed. */
    Eigen::Matrix3d axes{ Eigen::Matrix3d::Identity() };
    VectorType      extents{ VectorType::Ones() };
  };

  /** A phase stops when no control point moved more than this many units in a solve. */
  static constexpr double StoppingMove = 0.02;

  /** The weights of one phase of the fit. */
  struct Phase
  {
    double smoothness{ 0.0 };
    /** Data points within this distance of the surface pull their foot points. */
    double attractionDistance{ 0.0 };
    /** Beyond the tolerance, a sample's pull falls as (tolerance / distance)^falloffPower. */
    double falloffPower{ 2.0 };
  };

  /** One least-squares solve; returns the largest control point move in units. */
  double
  Step(SurfaceType &                   surface,
       const Phase &                   phase,
       const std::vector<bool> &       attracting,
       const Neighbourhood &           targets,
       const std::vector<VectorType> & targetVectors) const;

  Frame
  PrincipalFrame() const;

  static VectorType
  DirectionOf(double theta, double phi);

  double
  FarthestInCone(const Frame & frame, const VectorType & direction, double cosine) const;

  std::vector<Foot>
  FeetOf(const SurfaceType & surface, const typename SurfaceType::Sampling & sampling) const;

  void
  RefineFoot(const SurfaceType & surface, const VectorType & target, Foot & foot) const;

  void
  AddBending(const SurfaceType & surface, double weight, Eigen::MatrixXd & normal) const;

  static void
  AddRow(const typename SurfaceType::Weights & weights,
         double                                weight,
         const VectorType &                    target,
         Eigen::MatrixXd &                     normal,
         Eigen::MatrixXd &                     right);

  static PointType
  ToPoint(const VectorType & vector);

  std::vector<PointType>  m_Points{};
  std::vector<VectorType> m_Vectors{};
  Settings                m_Settings{};
  Neighbourhood           m_Neighbourhood;
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkBSplineSurfaceElementFitter.hxx"
#endif

#endif
