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
#ifndef itkSuperquadricCellFitter_h
#define itkSuperquadricCellFitter_h

#include "itkCovariantVector.h"
#include "itkImage.h"
#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkSuperquadricCell.h"
#include "itkSuperquadricCellSkin.h"
#include "itkTSurfacesLinearStencil.h"
#include "itkTSurfacesCompatibility.h"

#include <Eigen/Dense>

#include <bitset>
#include <vector>

namespace itk
{

/** \class SuperquadricCellFitter
 * \brief Fits one superquadric cell to an image with the first-order dynamics of thesis App. C.1: the region
 * force of the inflation speed image over the cell and the edge force image over its skin, integrated on the
 * generalised coordinates by explicit Euler, with bounds on every parameter.
 *
 * The thesis (after Metaxas and Terzopoulos) writes the skin point as X(u) = c + R T(e(u)) and the generalised
 * coordinates q = (q_c, q_theta, q_s): centre, rotation and the global shape parameters. Its displayed formulas
 * were lost in the OCR; this is our reconstruction:
 * - the Jacobian J(u) = dX/dq: the identity for the centre; omega x (X - c) for an infinitesimal rotation omega
 *   (in 2D the perpendicular of X - c); central finite differences of X at fixed u for the shape parameters;
 * - the generalised force f_q = integral over the skin of J^T f ds, with the applied force (thesis 4.2.2)
 *   f = q F(I(X)) n + p (-grad P)(X), n the outward normal. The pressure q F n on the skin is the region
 *   force: by the transport theorem its generalised force is exactly d/dq of the integral of q F over the
 *   cell's interior, so the cell grows over the pixels whose intensity fits the model and retreats from
 *   the others (a test checks f_q against the derivatives of the closed-form area);
 * - first-order (massless) motion D dq/dt = f_q with the damping matrix D = gamma integral J^T J ds, so the
 *   generalised velocity is the least-squares fit of the cell's modes to the force field on the skin; explicit
 *   Euler q <- q + dt dq/dt, with the step cut so that no skin point moves farther than MaximumDisplacement.
 * The skin is re-sampled evenly (SuperquadricCellSkin) at every step.
 *
 * Two phases, as the thesis's cells are born (5.2.4): GrowthIterations steps with the centre and the global
 * scale only (the cell stays a circle / sphere and centres itself), then the cell is oriented along the
 * principal axes of the inflation force on its skin (largest along the last, the main axis; or along a given
 * growth axis) and every parameter moves; a cell that is no longer round keeps its orientation. The time step cools
 * geometrically over the last half of the iterations, so that the binary speed's dithering about the boundary dies out.
 * Parameters are clamped to their bounds after each step. A skin point outside the image feels F = -1 and no edge
 * force, and so does one inside an excluded cell (SetExcludedCells()).
 *
 * All geometry is physical: the images' origin, spacing and direction are honoured.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT SuperquadricCellFitter : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SuperquadricCellFitter);

  using Self = SuperquadricCellFitter;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(SuperquadricCellFitter, Object);

  static constexpr unsigned int Dimension = VDimension;
  using CellType = SuperquadricCell<VDimension>;
  using SkinType = SuperquadricCellSkin<VDimension>;
  using VectorType = typename CellType::VectorType;
  using SpeedImageType = Image<float, VDimension>;
  using EdgeForceImageType = Image<CovariantVector<float, VDimension>, VDimension>;

  /** Number of generalised coordinates: centre (D), rotation (1 or 3), shape (CellType::ShapeParameters). */
  static constexpr unsigned int Coordinates = VDimension + CellType::RotationDegrees + CellType::ShapeParameters;
  using JacobianType = Eigen::Matrix<double, VDimension, Coordinates>;
  using CoordinateVectorType = Eigen::Matrix<double, Coordinates, 1>;

  /** F(I): the inflation speed image (TSurfaceInflationSpeedImageFilter), required. */
  itkSetConstObjectMacro(SpeedImage, SpeedImageType);
  itkGetConstObjectMacro(SpeedImage, SpeedImageType);
  /** -grad P: the edge force image (TSurfaceEdgePotentialImageFilter, output 0); optional. */
  itkSetConstObjectMacro(EdgeForceImage, EdgeForceImageType);
  itkGetConstObjectMacro(EdgeForceImage, EdgeForceImageType);

  /** q: weight of the region (inflation) force. Default 1. */
  itkSetMacro(InflationWeight, double);
  itkGetConstMacro(InflationWeight, double);
  /** p: weight of the edge force (normalised to a unit maximum by its filter). Default 3, as the T-snake's. */
  itkSetMacro(EdgeWeight, double);
  itkGetConstMacro(EdgeWeight, double);
  /** gamma: damping of the generalised coordinates. Default 1. */
  itkSetMacro(Damping, double);
  itkGetConstMacro(Damping, double);
  /** dt: time step, physical length per unit force; 0 (default) takes a quarter of the smallest spacing. */
  itkSetMacro(TimeStep, double);
  itkGetConstMacro(TimeStep, double);
  /** The largest motion of a skin point in one step, physical; 0 (default) takes the smallest spacing. */
  itkSetMacro(MaximumDisplacement, double);
  itkGetConstMacro(MaximumDisplacement, double);
  /** Steps of the whole fit. Default 600. */
  itkSetMacro(MaximumIterations, unsigned int);
  itkGetConstMacro(MaximumIterations, unsigned int);
  /** Steps of the first phase (centre and global scale a0 only). Default 150. */
  itkSetMacro(GrowthIterations, unsigned int);
  itkGetConstMacro(GrowthIterations, unsigned int);
  /** Elements of the sampled skin around the contour / the equator. Default 128 in 2D, 48 in 3D. */
  itkSetMacro(SkinResolution, unsigned int);
  itkGetConstMacro(SkinResolution, unsigned int);
  /** Whether the squareness eps, the tapering t and the bending b move in the second phase. Default on. */
  itkSetMacro(FitSquareness, bool);
  itkGetConstMacro(FitSquareness, bool);
  itkBooleanMacro(FitSquareness);
  itkSetMacro(FitTapering, bool);
  itkGetConstMacro(FitTapering, bool);
  itkBooleanMacro(FitTapering);
  itkSetMacro(FitBending, bool);
  itkGetConstMacro(FitBending, bool);
  itkBooleanMacro(FitBending);
  /** Whether the cell is turned along the principal axes of the inflation force when the second phase starts.
   * Default on. */
  itkSetMacro(OrientAfterGrowth, bool);
  itkGetConstMacro(OrientAfterGrowth, bool);
  itkBooleanMacro(OrientAfterGrowth);

  /** Bounds. Semi-axes: [MinimumSemiAxis, MaximumSemiAxis], physical; 0 (default) takes the smallest spacing
   * and the image's diagonal. Squareness eps: [MinimumSquareness, MaximumSquareness], default [0.1, 2].
   * Tapering |t| <= MaximumTapering, default 0.8. Bending |b| <= MaximumBending, radians, default 1.2 (and
   * always below the cell's curl limit, see SuperquadricCell::Problem()). */
  itkSetMacro(MinimumSemiAxis, double);
  itkGetConstMacro(MinimumSemiAxis, double);
  itkSetMacro(MaximumSemiAxis, double);
  itkGetConstMacro(MaximumSemiAxis, double);
  itkSetMacro(MinimumSquareness, double);
  itkGetConstMacro(MinimumSquareness, double);
  itkSetMacro(MaximumSquareness, double);
  itkGetConstMacro(MaximumSquareness, double);
  itkSetMacro(MaximumTapering, double);
  itkGetConstMacro(MaximumTapering, double);
  itkSetMacro(MaximumBending, double);
  itkGetConstMacro(MaximumBending, double);

  /** Cells already fitted to other parts of the object: the region inside them counts as F = -1 for this
   * cell, so that cells of one object share it instead of each growing over the whole (the inflation
   * image is +1 over every part). Default none. */
  void
  SetExcludedCells(const std::vector<CellType> & cells)
  {
    m_ExcludedCells = cells;
    this->Modified();
  }
  const std::vector<CellType> &
  GetExcludedCells() const
  {
    return m_ExcludedCells;
  }

  /** A point-to-point constraint (thesis App. C.2, "displacement constraints"): after every step the cell is
   * moved, a few times if need be, until its skin passes within `tolerance` of `point` (a child stays on the
   * constraint point of its parent). */
  void
  SetAnchor(const VectorType & point, double tolerance)
  {
    m_Anchor = point;
    m_AnchorTolerance = tolerance;
    m_HasAnchor = true;
    this->Modified();
  }
  void
  RemoveAnchor()
  {
    m_HasAnchor = false;
    this->Modified();
  }
  /** When set, a cell still round at the end of its growth phase turns its main (last) axis along `axis` (a
   * child along the axis from its parent's constraint point to its centre, thesis 5.2.4) instead of the
   * principal axes of the inflation force. */
  void
  SetGrowthAxis(const VectorType & axis)
  {
    m_GrowthAxis = axis.normalized();
    m_HasGrowthAxis = true;
    this->Modified();
  }
  void
  RemoveGrowthAxis()
  {
    m_HasGrowthAxis = false;
    this->Modified();
  }

  /** The statistics a cell fits with, in place of the speed image's F (thesis 7.2.2: a child cell adapts the
   * intensity threshold to what its parent saw): F = +1 where |I - mean| <= k sigma in `intensity` (the image
   * the speed filter tests, smoothed as it smooths, on the speed image's grid), -1 elsewhere. */
  struct IntensityModel
  {
    double mean{ 0.0 };
    double standardDeviation{ 0.0 };
    double k{ 0.0 };
  };
  void
  SetIntensityModel(const SpeedImageType * intensity, const IntensityModel & model)
  {
    m_IntensityImage = intensity;
    m_IntensityModel = model;
    this->Modified();
  }
  void
  RemoveIntensityModel()
  {
    m_IntensityImage = nullptr;
    this->Modified();
  }
  bool
  HasIntensityModel() const
  {
    return m_IntensityImage.IsNotNull();
  }
  const SpeedImageType *
  GetIntensityImage() const
  {
    return m_IntensityImage.GetPointer();
  }
  const IntensityModel &
  GetIntensityModel() const
  {
    return m_IntensityModel;
  }

  /** F at a physical point without the excluded cells: the intensity model's, else the speed image's; -1 outside
   * the image. `stencil` is a stencil of the speed image (it keeps the cell it last located). */
  double
  RegionSpeedAt(TSurfacesLinearStencil<VDimension> & stencil, const VectorType & point) const;
  /** The tested intensity at a physical point (the intensity model's image); NaN without one or outside. */
  double
  IntensityAt(TSurfacesLinearStencil<VDimension> & stencil, const VectorType & point) const;

  /** Fits `initial` (usually CellType::Ball at a seed) and returns the fitted cell. Throws an ExceptionObject
   * with one clear sentence when the speed image is missing, the images disagree in geometry, the initial
   * cell is invalid or its centre lies outside the image. */
  CellType
  Fit(const CellType & initial);

  /** After Fit(): the steps taken and the largest skin motion of the last one (physical). */
  itkGetConstMacro(Iterations, unsigned int);
  itkGetConstMacro(LastDisplacement, double);

  /** The generalised force f_q = sum over the skin's elements of |A_e| J^T f (with the force of the images),
   * and the damping matrix D = gamma sum |A_e| J^T J. Public for the tests. */
  void
  GeneralizedForce(const CellType &                                  cell,
                   CoordinateVectorType &                            force,
                   Eigen::Matrix<double, Coordinates, Coordinates> & damping) const;

  /** J(u) = dX/dq at one material point (see the class description). Public for the tests. */
  static JacobianType
  Jacobian(const CellType & cell, const typename CellType::MaterialPointType & material);

  /** Which shape parameters a step moves: the Jacobian's other shape columns are left zero (a step's basis has
   * no weight on them, so the finite differences there would be wasted). */
  using ShapeColumns = std::bitset<CellType::ShapeParameters>;
  static JacobianType
  Jacobian(const CellType & cell, const typename CellType::MaterialPointType & material, const ShapeColumns & columns);

protected:
  SuperquadricCellFitter() = default;
  ~SuperquadricCellFitter() override = default;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  using BasisType = Eigen::Matrix<double, Coordinates, Eigen::Dynamic>;

  /** One skin element's share of the generalised force: its measure |A_e|, J at its material point and the
   * applied force f there (zero for an element of no measure, which only bounds the step). */
  struct ElementTerms
  {
    double       measure{ 0.0 };
    JacobianType jacobian{ JacobianType::Zero() };
    VectorType   applied{ VectorType::Zero() };
  };
  /** The terms of every element of `skin`, on the worker team: each element's are independent. */
  std::vector<ElementTerms>
  ElementForces(const CellType & cell, const SkinType & skin, const ShapeColumns & columns) const;
  /** f_q and D summed in the elements' order, so the sums do not depend on the threads. */
  void
  SumElementForces(const std::vector<ElementTerms> &                 terms,
                   CoordinateVectorType &                            force,
                   Eigen::Matrix<double, Coordinates, Coordinates> & damping) const;
  /** The shape parameters with weight in `basis`. */
  static ShapeColumns
  ColumnsOf(const Eigen::Matrix<double, Coordinates, Eigen::Dynamic> & basis);

  /** Whether `point` lies in the stencil's image (the stencil then holds its cell). */
  static bool
  Locate(TSurfacesLinearStencil<VDimension> & stencil, const VectorType & point);
  /** Throws unless the inputs and the initial cell can be fitted. */
  void
  VerifyInputs(const CellType & initial) const;
  /** F at a skin point: the speed image's, -1 outside the image and inside the excluded cells. */
  template <typename TSampler>
  double
  RegionSpeed(TSampler & sampler, const VectorType & point) const;
  /** The modes that move in each phase, as columns over the generalised coordinates. */
  BasisType
  GrowthBasis(const CellType & cell) const;
  BasisType
  FullBasis() const;
  /** One explicit Euler step in the span of `basis`; returns the largest skin motion. */
  double
  Step(CellType & cell, const BasisType & basis, double timeStep) const;
  /** Applies a step of the generalised coordinates and clamps the parameters to their bounds. */
  void
  Displace(CellType & cell, const CoordinateVectorType & step) const;
  void
  ClampToBounds(CellType & cell) const;
  /** Turns the cell so that its axes follow the principal axes of the inflation force on its skin. */
  void
  OrientAlongForces(CellType & cell) const;
  /** Turns the cell so that its last axis follows the growth axis. */
  void
  OrientAlongGrowthAxis(CellType & cell) const;
  /** Moves the cell until its skin passes within the anchor's tolerance of the anchor (App. C.2). */
  void
  SatisfyAnchor(CellType & cell) const;
  bool
  CentreIsInsideTheImage(const VectorType & centre) const;
  double
  SmallestSpacing() const;
  double
  ImageDiagonal() const;

  typename SpeedImageType::ConstPointer     m_SpeedImage{};
  typename EdgeForceImageType::ConstPointer m_EdgeForceImage{};
  typename SpeedImageType::ConstPointer     m_IntensityImage{};
  IntensityModel                            m_IntensityModel{};
  std::vector<CellType>                     m_ExcludedCells{};
  VectorType                                m_Anchor{ VectorType::Zero() };
  double                                    m_AnchorTolerance{ 0.0 };
  bool                                      m_HasAnchor{ false };
  VectorType                                m_GrowthAxis{ VectorType::Unit(VDimension - 1) };
  bool                                      m_HasGrowthAxis{ false };
  double                                    m_InflationWeight{ 1.0 };
  double                                    m_EdgeWeight{ 3.0 };
  double                                    m_Damping{ 1.0 };
  double                                    m_TimeStep{ 0.0 };
  double                                    m_MaximumDisplacement{ 0.0 };
  unsigned int                              m_MaximumIterations{ 600 };
  unsigned int                              m_GrowthIterations{ 150 };
  unsigned int                              m_SkinResolution{ VDimension == 2 ? 128u : 48u };
  bool                                      m_FitSquareness{ true };
  bool                                      m_FitTapering{ true };
  bool                                      m_FitBending{ true };
  bool                                      m_OrientAfterGrowth{ true };
  double                                    m_MinimumSemiAxis{ 0.0 };
  double                                    m_MaximumSemiAxis{ 0.0 };
  double                                    m_MinimumSquareness{ 0.1 };
  double                                    m_MaximumSquareness{ 2.0 };
  double                                    m_MaximumTapering{ 0.8 };
  double                                    m_MaximumBending{ 1.2 };
  unsigned int                              m_Iterations{ 0 };
  double                                    m_LastDisplacement{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkSuperquadricCellFitter.hxx"
#endif

#endif
