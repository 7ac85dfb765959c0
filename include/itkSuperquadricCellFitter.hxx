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
#ifndef itkSuperquadricCellFitter_hxx
#define itkSuperquadricCellFitter_hxx

#include "itkTSurfacesLinearStencil.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace itk
{

namespace SuperquadricCellFitterDetail
{
/** The stencils and buffers that sample the speed and edge force images at physical points. */
template <unsigned int VDimension>
struct ImageSampler
{
  using StencilType = TSurfacesLinearStencil<VDimension>;
  using PointType = typename StencilType::PointType;

  template <typename TSpeed, typename TEdge>
  ImageSampler(const TSpeed * speed, const TEdge * edge)
      : speedStencil(speed), speedBuffer(speed->GetBufferPointer()),
        edgeStencil(edge != nullptr ? StencilType(edge) : StencilType(speed)),
        edgeBuffer(edge != nullptr ? edge->GetBufferPointer() : nullptr)
  {}

  template <typename TVector>
  static PointType
  ToPoint(const TVector & vector)
  {
    PointType point;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      point[axis] = vector[axis];
    }
    return point;
  }

  StencilType                                speedStencil;
  const float *                              speedBuffer;
  StencilType                                edgeStencil;
  const CovariantVector<float, VDimension> * edgeBuffer;
};
} // namespace SuperquadricCellFitterDetail

template <unsigned int VDimension>
auto
SuperquadricCellFitter<VDimension>::Jacobian(const CellType &                             cell,
                                             const typename CellType::MaterialPointType & material) -> JacobianType
{
  return Jacobian(cell, material, ShapeColumns().set());
}

template <unsigned int VDimension>
auto
SuperquadricCellFitter<VDimension>::Jacobian(const CellType &                             cell,
                                             const typename CellType::MaterialPointType & material,
                                             const ShapeColumns &                         columns) -> JacobianType
{
  constexpr unsigned int rotation = VDimension;
  constexpr unsigned int shape = VDimension + CellType::RotationDegrees;
  JacobianType           jacobian = JacobianType::Zero();
  const VectorType       offset = cell.SkinPoint(material) - cell.GetCenter();
  jacobian.template leftCols<VDimension>().setIdentity();
  if constexpr (VDimension == 2)
  {
    jacobian.col(rotation) = VectorType(-offset[1], offset[0]);
  }
  else
  {
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      jacobian.col(rotation + axis) = Eigen::Vector3d::Unit(axis).cross(offset);
    }
  }
  // The global deformations are nonlinear in their parameters: central differences at fixed material
  // coordinates, with steps relative to the semi-axes' size and absolute for the dimensionless parameters.
  const typename CellType::ShapeVectorType parameters = cell.GetShapeVector();
  for (unsigned int k = 0; k < CellType::ShapeParameters; ++k)
  {
    if (!columns.test(k))
    {
      continue;
    }
    const double step = k < VDimension ? 1e-6 * parameters[k] : 1e-6;
    CellType     plus = cell;
    CellType     minus = cell;
    auto         moved = parameters;
    moved[k] = parameters[k] + step;
    plus.SetShapeVector(moved);
    moved[k] = parameters[k] - step;
    minus.SetShapeVector(moved);
    jacobian.col(shape + k) = (plus.SkinPoint(material) - minus.SkinPoint(material)) / (2.0 * step);
  }
  return jacobian;
}

template <unsigned int VDimension>
void
SuperquadricCellFitter<VDimension>::GeneralizedForce(const CellType &                                  cell,
                                                     CoordinateVectorType &                            force,
                                                     Eigen::Matrix<double, Coordinates, Coordinates> & damping) const
{
  const SkinType skin(cell, m_SkinResolution);
  SumElementForces(ElementForces(cell, skin, ShapeColumns().set()), force, damping);
}

template <unsigned int VDimension>
auto
SuperquadricCellFitter<VDimension>::ElementForces(const CellType &     cell,
                                                  const SkinType &     skin,
                                                  const ShapeColumns & columns) const -> std::vector<ElementTerms>
{
  const SuperquadricCellFitterDetail::ImageSampler<VDimension> sampler(m_SpeedImage.GetPointer(),
                                                                       m_EdgeForceImage.GetPointer());
  const auto &                                                 elements = skin.GetElements();
  std::vector<ElementTerms>                                    terms(elements.size());
  auto                                                         termsOf = [&](std::size_t index) {
    const auto &   element = elements[index];
    ElementTerms & term = terms[index];
    term.jacobian = Jacobian(cell, element.material, columns);
    const double measure = element.areaVector.norm();
    if (!(measure > 0.0))
    {
      return;
    }
    term.measure = measure;
    // Each element samples with its own copy: a stencil keeps the cell it last located.
    auto             local = sampler;
    const VectorType normal = element.areaVector / measure;
    // The applied force of thesis 4.2.2 at the element: inflation along the normal, edge attraction.
    term.applied = m_InflationWeight * RegionSpeed(local, element.point) * normal;
    if (local.edgeBuffer != nullptr && local.edgeStencil.Locate(local.ToPoint(element.point)))
    {
      const auto edge = local.edgeStencil.template Vector<Vector<double, VDimension>>(local.edgeBuffer);
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        term.applied[axis] += m_EdgeWeight * edge[axis];
      }
    }
  };
  // A skin of a few hundred elements, each some twenty skin evaluations: worth the team from a few dozen.
  TSurfacesDetail::ForEachIndex(elements.size(), elements.size() >= 32, termsOf);
  return terms;
}

template <unsigned int VDimension>
void
SuperquadricCellFitter<VDimension>::SumElementForces(const std::vector<ElementTerms> &                 terms,
                                                     CoordinateVectorType &                            force,
                                                     Eigen::Matrix<double, Coordinates, Coordinates> & damping) const
{
  force.setZero();
  damping.setZero();
  for (const ElementTerms & term : terms)
  {
    if (!(term.measure > 0.0))
    {
      continue;
    }
    force.noalias() += term.measure * term.jacobian.transpose() * term.applied;
    damping.noalias() += m_Damping * term.measure * term.jacobian.transpose() * term.jacobian;
  }
}

template <unsigned int VDimension>
auto
SuperquadricCellFitter<VDimension>::ColumnsOf(const Eigen::Matrix<double, Coordinates, Eigen::Dynamic> & basis)
  -> ShapeColumns
{
  constexpr unsigned int shape = VDimension + CellType::RotationDegrees;
  ShapeColumns           columns;
  for (unsigned int k = 0; k < CellType::ShapeParameters; ++k)
  {
    columns.set(k, !basis.row(shape + k).isZero(0.0));
  }
  return columns;
}

template <unsigned int VDimension>
template <typename TSampler>
double
SuperquadricCellFitter<VDimension>::RegionSpeed(TSampler & sampler, const VectorType & point) const
{
  for (const CellType & excluded : m_ExcludedCells)
  {
    if (excluded.IsInside(point))
    {
      return -1.0;
    }
  }
  return RegionSpeedAt(sampler.speedStencil, point);
}

template <unsigned int VDimension>
double
SuperquadricCellFitter<VDimension>::RegionSpeedAt(TSurfacesLinearStencil<VDimension> & stencil,
                                                  const VectorType &                   point) const
{
  if (!Locate(stencil, point))
  {
    return -1.0;
  }
  if (m_IntensityImage.IsNotNull())
  {
    const double intensity = stencil.Scalar(m_IntensityImage->GetBufferPointer());
    // NaN fails the test, as in the speed filter.
    return m_IntensityModel.k * m_IntensityModel.standardDeviation - std::abs(intensity - m_IntensityModel.mean) >= 0.0
             ? 1.0
             : -1.0;
  }
  return stencil.Scalar(m_SpeedImage->GetBufferPointer());
}

template <unsigned int VDimension>
bool
SuperquadricCellFitter<VDimension>::Locate(TSurfacesLinearStencil<VDimension> & stencil, const VectorType & point)
{
  typename TSurfacesLinearStencil<VDimension>::PointType physical;
  std::copy(point.data(), point.data() + VDimension, physical.Begin());
  return stencil.Locate(physical);
}

template <unsigned int VDimension>
double
SuperquadricCellFitter<VDimension>::IntensityAt(TSurfacesLinearStencil<VDimension> & stencil,
                                                const VectorType &                   point) const
{
  if (m_IntensityImage.IsNull() || !Locate(stencil, point))
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return stencil.Scalar(m_IntensityImage->GetBufferPointer());
}

template <unsigned int VDimension>
auto
SuperquadricCellFitter<VDimension>::GrowthBasis(const CellType & cell) const -> BasisType
{
  BasisType basis = BasisType::Zero(Coordinates, VDimension + 1);
  basis.template topLeftCorner<VDimension, VDimension>().setIdentity();
  // The global scale a0: every semi-axis grows in proportion, so the aspect ratios stay.
  basis.col(VDimension).template segment<VDimension>(VDimension + CellType::RotationDegrees) = cell.GetSemiAxes();
  return basis;
}

template <unsigned int VDimension>
auto
SuperquadricCellFitter<VDimension>::FullBasis() const -> BasisType
{
  constexpr unsigned int    squareness = VDimension + CellType::RotationDegrees + VDimension;
  constexpr unsigned int    tapering = squareness + CellType::MaterialDimension;
  constexpr unsigned int    bending = tapering + CellType::MaterialDimension;
  std::vector<unsigned int> free;
  for (unsigned int k = 0; k < squareness; ++k)
  {
    free.push_back(k);
  }
  for (unsigned int k = 0; k < CellType::MaterialDimension; ++k)
  {
    if (m_FitSquareness)
    {
      free.push_back(squareness + k);
    }
    if (m_FitTapering)
    {
      free.push_back(tapering + k);
    }
  }
  if (m_FitBending)
  {
    free.push_back(bending);
  }
  BasisType basis = BasisType::Zero(Coordinates, static_cast<Eigen::Index>(free.size()));
  for (unsigned int column = 0; column < free.size(); ++column)
  {
    basis(free[column], column) = 1.0;
  }
  return basis;
}

template <unsigned int VDimension>
double
SuperquadricCellFitter<VDimension>::Step(CellType & cell, const BasisType & basis, double timeStep) const
{
  const SkinType                                  skin(cell, m_SkinResolution);
  const std::vector<ElementTerms>                 terms = ElementForces(cell, skin, ColumnsOf(basis));
  CoordinateVectorType                            force;
  Eigen::Matrix<double, Coordinates, Coordinates> damping;
  SumElementForces(terms, force, damping);
  Eigen::MatrixXd       reducedDamping = basis.transpose() * damping * basis;
  const Eigen::VectorXd reducedForce = basis.transpose() * force;
  // A mode the skin does not feel (the rotation of a circle) gets a tiny damping floor instead of a singular solve.
  const double floor = 1e-9 * std::max(reducedDamping.trace() / reducedDamping.rows(), 1e-300);
  reducedDamping.diagonal().array() += floor;
  CoordinateVectorType step = timeStep * basis * reducedDamping.ldlt().solve(reducedForce);

  // Cut the step so that no skin point moves farther than the bound (the cell's CFL-like rule).
  double largest = 0.0;
  for (const ElementTerms & term : terms)
  {
    largest = std::max(largest, (term.jacobian * step).norm());
  }
  const double bound = m_MaximumDisplacement > 0.0 ? m_MaximumDisplacement : SmallestSpacing();
  if (largest > bound)
  {
    step *= bound / largest;
    largest = bound;
  }
  Displace(cell, step);
  return largest;
}

template <unsigned int VDimension>
void
SuperquadricCellFitter<VDimension>::Displace(CellType & cell, const CoordinateVectorType & step) const
{
  const VectorType centre = cell.GetCenter() + step.template head<VDimension>();
  if (CentreIsInsideTheImage(centre))
  {
    cell.SetCenter(centre);
  }
  cell.Rotate(step.template segment<CellType::RotationDegrees>(VDimension));
  cell.SetShapeVector(cell.GetShapeVector() + step.template tail<CellType::ShapeParameters>());
  ClampToBounds(cell);
  if (m_HasAnchor)
  {
    SatisfyAnchor(cell);
  }
}

template <unsigned int VDimension>
void
SuperquadricCellFitter<VDimension>::SatisfyAnchor(CellType & cell) const
{
  // The displacement constraint of Gleicher and Witkin as the thesis uses it: the constraint is met by moving
  // the cell after the force step, uncoupled from the forces; a few rounds, since the nearest skin point moves.
  for (unsigned int round = 0; round < 8; ++round)
  {
    const SkinType skin(cell, m_SkinResolution);
    VectorType     nearest = skin.GetNodes().front();
    for (const VectorType & node : skin.GetNodes())
    {
      if ((node - m_Anchor).squaredNorm() < (nearest - m_Anchor).squaredNorm())
      {
        nearest = node;
      }
    }
    const double gap = (m_Anchor - nearest).norm() - m_AnchorTolerance;
    if (!(gap > 0.0))
    {
      return;
    }
    const VectorType centre = cell.GetCenter() + gap * (m_Anchor - nearest).normalized();
    if (!CentreIsInsideTheImage(centre))
    {
      return;
    }
    cell.SetCenter(centre);
  }
}

template <unsigned int VDimension>
void
SuperquadricCellFitter<VDimension>::OrientAlongGrowthAxis(CellType & cell) const
{
  if constexpr (VDimension == 2)
  {
    // The last axis (R's second column, (-sin, cos)) along the growth axis.
    cell.SetAngle(std::atan2(-m_GrowthAxis[0], m_GrowthAxis[1]));
  }
  else
  {
    cell.SetQuaternion(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), m_GrowthAxis));
  }
}

template <unsigned int VDimension>
void
SuperquadricCellFitter<VDimension>::ClampToBounds(CellType & cell) const
{
  const double smallest = m_MinimumSemiAxis > 0.0 ? m_MinimumSemiAxis : SmallestSpacing();
  const double largest = m_MaximumSemiAxis > 0.0 ? m_MaximumSemiAxis : ImageDiagonal();
  cell.SetSemiAxes(cell.GetSemiAxes().cwiseMax(smallest).cwiseMin(largest));
  cell.SetSquareness(cell.GetSquareness().cwiseMax(m_MinimumSquareness).cwiseMin(m_MaximumSquareness));
  cell.SetTapering(cell.GetTapering().cwiseMax(-m_MaximumTapering).cwiseMin(m_MaximumTapering));
  // The bend must leave the tapered cell on the near side of its centre of curvature, with a margin.
  const VectorType semiAxes = cell.GetSemiAxes();
  const double     curlLimit = 0.9 * semiAxes[VDimension - 1] / (semiAxes[0] * (1.0 + std::abs(cell.GetTapering()[0])));
  const double     bendLimit = std::min(m_MaximumBending, curlLimit);
  cell.SetBending(std::min(std::max(cell.GetBending(), -bendLimit), bendLimit));
}

template <unsigned int VDimension>
void
SuperquadricCellFitter<VDimension>::OrientAlongForces(CellType & cell) const
{
  SuperquadricCellFitterDetail::ImageSampler<VDimension> sampler(m_SpeedImage.GetPointer(),
                                                                 static_cast<const EdgeForceImageType *>(nullptr));
  const SkinType                                         skin(cell, m_SkinResolution);
  Eigen::Matrix<double, VDimension, VDimension>          moment = Eigen::Matrix<double, VDimension, VDimension>::Zero();
  for (const auto & element : skin.GetElements())
  {
    const double measure = element.areaVector.norm();
    if (measure > 0.0)
    {
      const VectorType normal = element.areaVector / measure;
      moment += measure * RegionSpeed(sampler, element.point) * normal * normal.transpose();
    }
  }
  // Ascending eigenvalues: the direction that pushes out most becomes the last axis, the one tapering and
  // bending act along.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, VDimension, VDimension>> solver(moment);
  Eigen::Matrix<double, VDimension, VDimension>                                      axes = solver.eigenvectors();
  if (axes.determinant() < 0.0)
  {
    axes.col(0) = -axes.col(0);
  }
  if constexpr (VDimension == 2)
  {
    cell.SetAngle(std::atan2(axes(1, 0), axes(0, 0)));
  }
  else
  {
    cell.SetQuaternion(Eigen::Quaterniond(axes));
  }
}

template <unsigned int VDimension>
bool
SuperquadricCellFitter<VDimension>::CentreIsInsideTheImage(const VectorType & centre) const
{
  TSurfacesLinearStencil<VDimension> stencil(m_SpeedImage.GetPointer());
  return stencil.Locate(SuperquadricCellFitterDetail::ImageSampler<VDimension>::ToPoint(centre));
}

template <unsigned int VDimension>
double
SuperquadricCellFitter<VDimension>::SmallestSpacing() const
{
  const auto & spacing = m_SpeedImage->GetSpacing();
  return *std::min_element(spacing.Begin(), spacing.End());
}

template <unsigned int VDimension>
double
SuperquadricCellFitter<VDimension>::ImageDiagonal() const
{
  double       squared = 0.0;
  const auto & size = m_SpeedImage->GetLargestPossibleRegion().GetSize();
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    const double extent = static_cast<double>(size[axis]) * m_SpeedImage->GetSpacing()[axis];
    squared += extent * extent;
  }
  return std::sqrt(squared);
}

template <unsigned int VDimension>
void
SuperquadricCellFitter<VDimension>::VerifyInputs(const CellType & initial) const
{
  if (m_SpeedImage.IsNull())
  {
    itkExceptionMacro("the cell fitting needs an inflation speed image");
  }
  if (m_SpeedImage->GetBufferedRegion().GetNumberOfPixels() == 0)
  {
    itkExceptionMacro("the inflation speed image is empty");
  }
  if (m_EdgeForceImage.IsNotNull() && m_EdgeForceImage->GetBufferedRegion().GetNumberOfPixels() == 0)
  {
    itkExceptionMacro("the edge force image is empty");
  }
  if (m_IntensityImage.IsNotNull() &&
      !TSurfacesLinearStencil<VDimension>(m_SpeedImage.GetPointer()).Fits(m_IntensityImage.GetPointer()))
  {
    itkExceptionMacro("the intensity model's image must lie on the speed image's grid");
  }
  if (m_IntensityImage.IsNotNull() &&
      !(m_IntensityModel.standardDeviation > 0.0 && m_IntensityModel.k > 0.0 && std::isfinite(m_IntensityModel.mean)))
  {
    itkExceptionMacro("the intensity model needs a finite mean and a positive standard deviation and k");
  }
  if (const std::string problem = initial.Problem(); !problem.empty())
  {
    itkExceptionMacro("the initial cell is invalid: " << problem);
  }
  if (!CentreIsInsideTheImage(initial.GetCenter()))
  {
    itkExceptionMacro("the initial cell's centre lies outside the image");
  }
  if (!(m_InflationWeight >= 0.0 && m_EdgeWeight >= 0.0 && m_Damping > 0.0 && m_TimeStep >= 0.0 &&
        m_MaximumDisplacement >= 0.0))
  {
    itkExceptionMacro("the weights and the time step must not be negative, and the damping must be positive");
  }
  if (!(m_MinimumSquareness > 0.0 && m_MinimumSquareness <= m_MaximumSquareness && m_MaximumSquareness <= 4.0 &&
        m_MaximumTapering >= 0.0 && m_MaximumTapering < 1.0 && m_MaximumBending >= 0.0 && m_MaximumBending < M_PI))
  {
    itkExceptionMacro("the bounds must satisfy 0 < minimum squareness <= maximum squareness <= 4, "
                      "0 <= maximum tapering < 1 and 0 <= maximum bending < pi");
  }
}

template <unsigned int VDimension>
auto
SuperquadricCellFitter<VDimension>::Fit(const CellType & initial) -> CellType
{
  VerifyInputs(initial);
  const double spacing = SmallestSpacing();
  const double timeStep = m_TimeStep > 0.0 ? m_TimeStep : 0.25 * spacing;
  CellType     cell = initial;
  ClampToBounds(cell);
  // The growth phase ends early once the circle / sphere holds still.
  unsigned int growthEnd = std::min(m_GrowthIterations, m_MaximumIterations);
  unsigned int still = 0;
  m_LastDisplacement = 0.0;
  m_Iterations = 0;
  for (unsigned int iteration = 0; iteration < m_MaximumIterations; ++iteration)
  {
    const bool growing = iteration < growthEnd;
    // Only a round cell has no orientation of its own (a refit of a fitted cell keeps its axes).
    const bool round = cell.GetAspectRatios().minCoeff() > 0.99 * cell.GetAspectRatios().maxCoeff();
    if (iteration == growthEnd && m_OrientAfterGrowth && round)
    {
      if (m_HasGrowthAxis)
      {
        OrientAlongGrowthAxis(cell);
      }
      else
      {
        OrientAlongForces(cell);
      }
    }
    // Cooling over the second half of the second phase: the step falls geometrically to 2% of dt.
    const double secondPhase = static_cast<double>(m_MaximumIterations - growthEnd);
    const double progress = growing ? 0.0 : (iteration - growthEnd) / std::max(secondPhase, 1.0);
    const double cooling = progress < 0.5 ? 1.0 : std::pow(0.02, 2.0 * (progress - 0.5));
    m_LastDisplacement = Step(cell, growing ? GrowthBasis(cell) : FullBasis(), timeStep * cooling);
    m_Iterations = iteration + 1;
    still = m_LastDisplacement < 0.02 * spacing ? still + 1 : 0;
    if (growing && still >= 5)
    {
      growthEnd = iteration + 1;
      still = 0;
    }
  }
  return cell;
}

template <unsigned int VDimension>
void
SuperquadricCellFitter<VDimension>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SpeedImage: " << m_SpeedImage.GetPointer() << std::endl;
  os << indent << "EdgeForceImage: " << m_EdgeForceImage.GetPointer() << std::endl;
  os << indent << "IntensityImage: " << m_IntensityImage.GetPointer() << ", model mean " << m_IntensityModel.mean
     << ", standard deviation " << m_IntensityModel.standardDeviation << ", k " << m_IntensityModel.k << std::endl;
  os << indent << "ExcludedCells: " << m_ExcludedCells.size() << std::endl;
  os << indent << "Anchor: " << (m_HasAnchor ? "" : "none ") << m_Anchor.transpose() << ", tolerance "
     << m_AnchorTolerance << std::endl;
  os << indent << "GrowthAxis: " << (m_HasGrowthAxis ? "" : "none ") << m_GrowthAxis.transpose() << std::endl;
  os << indent << "InflationWeight: " << m_InflationWeight << std::endl;
  os << indent << "EdgeWeight: " << m_EdgeWeight << std::endl;
  os << indent << "Damping: " << m_Damping << std::endl;
  os << indent << "TimeStep: " << m_TimeStep << std::endl;
  os << indent << "MaximumDisplacement: " << m_MaximumDisplacement << std::endl;
  os << indent << "MaximumIterations: " << m_MaximumIterations << std::endl;
  os << indent << "GrowthIterations: " << m_GrowthIterations << std::endl;
  os << indent << "SkinResolution: " << m_SkinResolution << std::endl;
  os << indent << "FitSquareness: " << m_FitSquareness << std::endl;
  os << indent << "FitTapering: " << m_FitTapering << std::endl;
  os << indent << "FitBending: " << m_FitBending << std::endl;
  os << indent << "OrientAfterGrowth: " << m_OrientAfterGrowth << std::endl;
  os << indent << "MinimumSemiAxis: " << m_MinimumSemiAxis << std::endl;
  os << indent << "MaximumSemiAxis: " << m_MaximumSemiAxis << std::endl;
  os << indent << "MinimumSquareness: " << m_MinimumSquareness << std::endl;
  os << indent << "MaximumSquareness: " << m_MaximumSquareness << std::endl;
  os << indent << "MaximumTapering: " << m_MaximumTapering << std::endl;
  os << indent << "MaximumBending: " << m_MaximumBending << std::endl;
  os << indent << "Iterations: " << m_Iterations << std::endl;
  os << indent << "LastDisplacement: " << m_LastDisplacement << std::endl;
}

} // end namespace itk

#endif
