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
#ifndef itkSuperquadricCell_hxx
#define itkSuperquadricCell_hxx

#include <cmath>
#include <limits>
#include <sstream>

namespace itk
{

namespace SuperquadricCellDetail
{
/** sin(theta) / theta, with its limit 1 at 0. */
inline double
Sinc(double theta)
{
  return std::abs(theta) < 1e-6 ? 1.0 - theta * theta / 6.0 : std::sin(theta) / theta;
}

/** (1 - cos(theta)) / theta, with its limit 0 at 0: written with the half angle to avoid the cancellation. */
inline double
VersineOverAngle(double theta)
{
  if (std::abs(theta) < 1e-6)
  {
    return 0.5 * theta;
  }
  const double half = std::sin(0.5 * theta);
  return 2.0 * half * half / theta;
}
} // namespace SuperquadricCellDetail

template <unsigned int VDimension>
SuperquadricCell<VDimension>
SuperquadricCell<VDimension>::Ball(const VectorType & center, double radius)
{
  SuperquadricCell cell;
  cell.SetCenter(center);
  cell.SetScale(radius);
  return cell;
}

template <unsigned int VDimension>
void
SuperquadricCell<VDimension>::SetQuaternion(const Eigen::Quaterniond & quaternion)
{
  m_Quaternion = quaternion.normalized();
}

template <unsigned int VDimension>
void
SuperquadricCell<VDimension>::SetAngle(double angle)
{
  m_Quaternion = Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
}

template <unsigned int VDimension>
double
SuperquadricCell<VDimension>::GetAngle() const
{
  return std::remainder(2.0 * std::atan2(m_Quaternion.z(), m_Quaternion.w()), 2.0 * M_PI);
}

template <unsigned int VDimension>
auto
SuperquadricCell<VDimension>::GetRotation() const -> MatrixType
{
  return m_Quaternion.toRotationMatrix().template topLeftCorner<VDimension, VDimension>();
}

template <unsigned int VDimension>
void
SuperquadricCell<VDimension>::Rotate(const RotationVectorType & omega)
{
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double          angle = omega[0];
  if constexpr (VDimension == 3)
  {
    angle = omega.norm();
    if (angle == 0.0)
    {
      return;
    }
    axis = omega / angle;
  }
  // The increment is expressed in physical space, so it multiplies from the left.
  m_Quaternion = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)) * m_Quaternion).normalized();
}

template <unsigned int VDimension>
void
SuperquadricCell<VDimension>::SetSemiAxes(const VectorType & semiAxes)
{
  m_Scale = semiAxes.maxCoeff();
  m_AspectRatios = semiAxes / m_Scale;
}

template <unsigned int VDimension>
auto
SuperquadricCell<VDimension>::GetShapeVector() const -> ShapeVectorType
{
  ShapeVectorType shape;
  shape.template head<VDimension>() = GetSemiAxes();
  shape.template segment<MaterialDimension>(VDimension) = m_Squareness;
  shape.template segment<MaterialDimension>(VDimension + MaterialDimension) = m_Tapering;
  shape[ShapeParameters - 1] = m_Bending;
  return shape;
}

template <unsigned int VDimension>
void
SuperquadricCell<VDimension>::SetShapeVector(const ShapeVectorType & shape)
{
  SetSemiAxes(shape.template head<VDimension>());
  m_Squareness = shape.template segment<MaterialDimension>(VDimension);
  m_Tapering = shape.template segment<MaterialDimension>(VDimension + MaterialDimension);
  m_Bending = shape[ShapeParameters - 1];
}

template <unsigned int VDimension>
std::string
SuperquadricCell<VDimension>::Problem() const
{
  std::ostringstream problem;
  const VectorType   semiAxes = GetSemiAxes();
  if (!m_Center.allFinite() || !m_Quaternion.coeffs().allFinite())
  {
    problem << "the centre and the rotation must be finite";
  }
  else if (!(semiAxes.minCoeff() > 0.0) || !semiAxes.allFinite())
  {
    problem << "the semi-axes must be positive and finite";
  }
  else if (!(m_Squareness.minCoeff() > 0.0) || !(m_Squareness.maxCoeff() <= 4.0))
  {
    problem << "the squareness must lie in (0, 4]";
  }
  else if (!(m_Tapering.cwiseAbs().maxCoeff() < 1.0))
  {
    problem << "the tapering must lie in (-1, 1)";
  }
  else if (!(std::abs(m_Bending) < M_PI))
  {
    problem << "the bending angle must lie in (-pi, pi)";
  }
  // The bend is invertible while the tapered cell stays on the near side of its centre of curvature.
  else if (!(std::abs(Curvature()) * semiAxes[0] * (1.0 + std::abs(m_Tapering[0])) < 1.0))
  {
    problem << "the bending is too strong for the cell's width: its axis would curl past its centre of curvature";
  }
  return problem.str();
}

template <unsigned int VDimension>
double
SuperquadricCell<VDimension>::Curvature() const
{
  return m_Bending / (m_Scale * m_AspectRatios[VDimension - 1]);
}

template <unsigned int VDimension>
double
SuperquadricCell<VDimension>::SignedPower(double base, double exponent)
{
  const double magnitude = std::pow(std::abs(base), exponent);
  return base < 0.0 ? -magnitude : magnitude;
}

template <unsigned int VDimension>
auto
SuperquadricCell<VDimension>::PrimitivePoint(const MaterialPointType & material) const -> VectorType
{
  const VectorType semiAxes = GetSemiAxes();
  VectorType       point;
  if constexpr (VDimension == 2)
  {
    const double u = material[0];
    point[0] = semiAxes[0] * SignedPower(std::cos(u), m_Squareness[0]);
    point[1] = semiAxes[1] * SignedPower(std::sin(u), m_Squareness[0]);
  }
  else
  {
    const double u = material[0];
    const double v = material[1];
    const double latitude = SignedPower(std::cos(u), m_Squareness[0]);
    point[0] = semiAxes[0] * latitude * SignedPower(std::cos(v), m_Squareness[1]);
    point[1] = semiAxes[1] * latitude * SignedPower(std::sin(v), m_Squareness[1]);
    point[2] = semiAxes[2] * SignedPower(std::sin(u), m_Squareness[0]);
  }
  return point;
}

template <unsigned int VDimension>
auto
SuperquadricCell<VDimension>::Deform(const VectorType & primitive) const -> VectorType
{
  constexpr unsigned int last = VDimension - 1;
  const double           axialLength = m_Scale * m_AspectRatios[last];
  VectorType             deformed = primitive;
  for (unsigned int axis = 0; axis < last; ++axis)
  {
    deformed[axis] *= 1.0 + m_Tapering[axis] * primitive[last] / axialLength;
  }
  const double theta = Curvature() * deformed[last];
  const double x = deformed[0];
  const double z = deformed[last];
  deformed[0] = x * std::cos(theta) + z * SuperquadricCellDetail::VersineOverAngle(theta);
  deformed[last] = z * SuperquadricCellDetail::Sinc(theta) - x * std::sin(theta);
  return deformed;
}

template <unsigned int VDimension>
bool
SuperquadricCell<VDimension>::Undeform(const VectorType & deformed, VectorType & primitive) const
{
  constexpr unsigned int last = VDimension - 1;
  primitive = deformed;
  const double kappa = Curvature();
  if (kappa != 0.0)
  {
    const double x = deformed[0];
    const double z = deformed[last];
    const double towardsCentre = 1.0 - kappa * x;
    // |kappa| times the distance from the centre of curvature; 0 at the centre, which has no pre-image.
    const double scaledRadius = std::hypot(towardsCentre, kappa * z);
    if (!(scaledRadius > 0.0))
    {
      return false;
    }
    // x = R - sgn(R) r rewritten without the cancellation of two large terms when kappa is small.
    primitive[0] = (2.0 * x - kappa * (x * x + z * z)) / (1.0 + scaledRadius);
    primitive[last] = std::atan2(kappa * z, towardsCentre) / kappa;
  }
  const double axialLength = m_Scale * m_AspectRatios[last];
  for (unsigned int axis = 0; axis < last; ++axis)
  {
    const double factor = 1.0 + m_Tapering[axis] * primitive[last] / axialLength;
    if (!(factor > 0.0))
    {
      return false;
    }
    primitive[axis] /= factor;
  }
  return true;
}

template <unsigned int VDimension>
auto
SuperquadricCell<VDimension>::SkinPoint(const MaterialPointType & material) const -> VectorType
{
  return m_Center + GetRotation() * Deform(PrimitivePoint(material));
}

template <unsigned int VDimension>
double
SuperquadricCell<VDimension>::PrimitiveInsideOutside(const VectorType & primitive) const
{
  const VectorType semiAxes = GetSemiAxes();
  if constexpr (VDimension == 2)
  {
    const double exponent = 2.0 / m_Squareness[0];
    return std::pow(std::abs(primitive[0] / semiAxes[0]), exponent) +
           std::pow(std::abs(primitive[1] / semiAxes[1]), exponent);
  }
  else
  {
    const double crossSection = 2.0 / m_Squareness[1];
    const double planar = std::pow(std::abs(primitive[0] / semiAxes[0]), crossSection) +
                          std::pow(std::abs(primitive[1] / semiAxes[1]), crossSection);
    return std::pow(planar, m_Squareness[1] / m_Squareness[0]) +
           std::pow(std::abs(primitive[2] / semiAxes[2]), 2.0 / m_Squareness[0]);
  }
}

template <unsigned int VDimension>
double
SuperquadricCell<VDimension>::InsideOutside(const VectorType & point) const
{
  VectorType primitive;
  if (!Undeform(GetRotation().transpose() * (point - m_Center), primitive))
  {
    return std::numeric_limits<double>::infinity();
  }
  return PrimitiveInsideOutside(primitive);
}

template <unsigned int VDimension>
void
SuperquadricCell<VDimension>::Print(std::ostream & os) const
{
  const Eigen::IOFormat row(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[", "]");
  os << "SuperquadricCell" << VDimension << "D{center " << m_Center.transpose().format(row) << ", quaternion (w "
     << m_Quaternion.w() << ", " << m_Quaternion.vec().transpose().format(row) << "), scale " << m_Scale
     << ", aspect ratios " << m_AspectRatios.transpose().format(row) << ", squareness "
     << m_Squareness.transpose().format(row) << ", tapering " << m_Tapering.transpose().format(row) << ", bending "
     << m_Bending << "}";
}

} // end namespace itk

#endif
