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
#ifndef itkSuperquadricCell_h
#define itkSuperquadricCell_h

#include "itkMacro.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ostream>
#include <string>

namespace itk
{

/** \class SuperquadricCell
 * \brief A superquadric "cell" (thesis 5.2.4, 6.3.2, App. C): a superellipse in 2D, a superellipsoid in 3D,
 * with a centre, a rotation, a global scale and aspect ratios, squareness, and the global deformations
 * tapering and bending; its implicit inside-outside function and its parametric skin.
 *
 * The thesis's displayed formulas (C.1-C.4, C.7) were lost in the OCR; what follows is our reconstruction
 * from Barr's superquadrics and Metaxas and Terzopoulos's deformable superquadrics, which the thesis cites, and
 * every formula is tested against a closed form (test/itkSuperquadricCellGTest.cxx).
 *
 * Material coordinates: 2D u in [-pi, pi); 3D (u, v), u the latitude in [-pi/2, pi/2], v the longitude in
 * [-pi, pi). With the signed powers C_w^e = sgn(cos w)|cos w|^e and S_w^e = sgn(sin w)|sin w|^e and the
 * semi-axes A_i = a0 a_i (scale a0 times aspect ratio a_i), the primitive e (thesis eq. C.3/C.4) is
 *   2D: e(u)    = (A_1 C_u^eps, A_2 S_u^eps),
 *   3D: e(u, v) = (A_1 C_u^eps1 C_v^eps2, A_2 C_u^eps1 S_v^eps2, A_3 S_u^eps1),
 * and its inside-outside function, 1 on the skin, below 1 inside, above 1 outside, is
 *   2D: F = |x/A_1|^(2/eps) + |y/A_2|^(2/eps),
 *   3D: F = (|x/A_1|^(2/eps2) + |y/A_2|^(2/eps2))^(eps2/eps1) + |z/A_3|^(2/eps1).
 *
 * Squareness convention: the squareness eps is Barr's exponent of the parametric form: eps = 1 is the ellipse
 * (ellipsoid), eps -> 0 a box, eps = 2 a diamond (straight sides), eps > 2 pinched. The thesis's 2D implicit
 * form (C.1) writes |x/A_1|^e + |y/A_2|^e = 1 with e = 2 the ellipse and large e box-like: its exponent e is
 * our 2/eps. CELLS.json stores eps.
 *
 * The global deformations T act along the cell's last axis (y in 2D, z in 3D), the "main" axis:
 * - tapering t_i (one per other axis, |t_i| < 1): x_i' = (1 + t_i z / A_last) x_i, so the cell widens
 *   towards +z for t_i > 0 (Metaxas and Terzopoulos's linear tapering);
 * - bending b (dimensionless, the angle in radians through which the half main axis turns): the main axis
 *   becomes a circular arc of curvature kappa = b / A_last in the plane of the first and last axes, turning
 *   towards +x for b > 0 (Barr's bend, lengths along the axis kept):
 *   x' = x cos(kappa z) + (1 - cos(kappa z)) / kappa,  z' = (1/kappa - x) sin(kappa z).
 * The reference shape is s = Bend(Taper(e)) and a skin point is X = c + R s (thesis eq. C.5-C.7). The implicit
 * function of the deformed cell is F(T^-1(R^T (x - c))), with the exact inverses of both deformations
 * (valid while kappa x < 1 and the taper factors stay positive; IsValid() checks the parameters).
 *
 * The rotation is a unit quaternion (thesis App. C.1, q_theta); in 2D it turns about z, and SetAngle() /
 * GetAngle() give its angle. The columns of GetRotation() are the cell's axes in physical space.
 * All lengths are physical (the image's LPS space).
 *
 * A cell is a small value type (not an itk::Object): cells are copied, stored in vectors and perturbed by
 * the fitting's finite differences thousands of times.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT SuperquadricCell
{
public:
  static_assert(VDimension == 2 || VDimension == 3, "superquadric cells are 2D or 3D");
  static constexpr unsigned int Dimension = VDimension;
  /** Material coordinates of the skin: u in 2D, (u, v) in 3D. */
  static constexpr unsigned int MaterialDimension = VDimension - 1;
  /** Degrees of freedom of a rotation: 1 in 2D, 3 in 3D. */
  static constexpr unsigned int RotationDegrees = VDimension == 2 ? 1 : 3;
  /** The shape parameters in order: semi-axes (D), squareness (D-1), tapering (D-1), bending (1). */
  static constexpr unsigned int ShapeParameters = VDimension + 2 * (VDimension - 1) + 1;

  using VectorType = Eigen::Matrix<double, VDimension, 1>;
  using MatrixType = Eigen::Matrix<double, VDimension, VDimension>;
  using MaterialPointType = Eigen::Matrix<double, MaterialDimension, 1>;
  using ProfileType = Eigen::Matrix<double, MaterialDimension, 1>;
  using ShapeVectorType = Eigen::Matrix<double, ShapeParameters, 1>;
  using RotationVectorType = Eigen::Matrix<double, RotationDegrees, 1>;

  SuperquadricCell() = default;

  /** A circle (2D) or sphere (3D) of the given radius: how cells are born (thesis 5.2.4). */
  static SuperquadricCell
  Ball(const VectorType & center, double radius);

  /** c: the cell's centre, physical. Default 0. */
  void
  SetCenter(const VectorType & center)
  {
    m_Center = center;
  }
  const VectorType &
  GetCenter() const
  {
    return m_Center;
  }

  /** q_theta: the orientation (normalised here). Default identity. In 2D only rotations about z are meaningful. */
  void
  SetQuaternion(const Eigen::Quaterniond & quaternion);
  const Eigen::Quaterniond &
  GetQuaternion() const
  {
    return m_Quaternion;
  }
  /** 2D: the angle, radians, from the x axis to the cell's first axis. Default 0. */
  void
  SetAngle(double angle);
  double
  GetAngle() const;
  /** R: the rotation, whose columns are the cell's axes. */
  MatrixType
  GetRotation() const;
  /** Turns the cell by the rotation vector `omega` given in physical space (2D: an angle). */
  void
  Rotate(const RotationVectorType & omega);

  /** a0: the global scale, the largest semi-axis when the aspect ratios are normalised. Default 1. */
  void
  SetScale(double scale)
  {
    m_Scale = scale;
  }
  double
  GetScale() const
  {
    return m_Scale;
  }
  /** a_1..a_D: the aspect ratios, in (0, 1] after SetSemiAxes(). Default 1. */
  void
  SetAspectRatios(const VectorType & ratios)
  {
    m_AspectRatios = ratios;
  }
  const VectorType &
  GetAspectRatios() const
  {
    return m_AspectRatios;
  }
  /** A_i = a0 a_i: the half-extents along the cell's own axes. SetSemiAxes sets a0 to the largest. */
  VectorType
  GetSemiAxes() const
  {
    return m_Scale * m_AspectRatios;
  }
  void
  SetSemiAxes(const VectorType & semiAxes);

  /** eps (2D) or (eps1, eps2) (3D): Barr's squareness, see the class description. Default 1 (ellipse). */
  void
  SetSquareness(const ProfileType & squareness)
  {
    m_Squareness = squareness;
  }
  const ProfileType &
  GetSquareness() const
  {
    return m_Squareness;
  }
  /** t_i: the tapering of each axis but the last along the last. Default 0. */
  void
  SetTapering(const ProfileType & tapering)
  {
    m_Tapering = tapering;
  }
  const ProfileType &
  GetTapering() const
  {
    return m_Tapering;
  }
  /** b: the bending angle of the half main axis, radians. Default 0. */
  void
  SetBending(double bending)
  {
    m_Bending = bending;
  }
  double
  GetBending() const
  {
    return m_Bending;
  }

  /** The shape parameters as one vector (semi-axes, squareness, tapering, bending), for the fitting. */
  ShapeVectorType
  GetShapeVector() const;
  void
  SetShapeVector(const ShapeVectorType & shape);

  /** An empty string when the parameters describe a cell whose deformations are invertible; else what is wrong. */
  std::string
  Problem() const;
  bool
  IsValid() const
  {
    return Problem().empty();
  }

  /** e(u): the undeformed primitive, in the cell's frame. */
  VectorType
  PrimitivePoint(const MaterialPointType & material) const;
  /** T(e) = Bend(Taper(e)), in the cell's frame. */
  VectorType
  Deform(const VectorType & primitive) const;
  /** T^-1(s); false when `deformed` has no pre-image (beyond the taper's or the bend's range). */
  bool
  Undeform(const VectorType & deformed, VectorType & primitive) const;
  /** X(u) = c + R T(e(u)): a point of the skin, physical. */
  VectorType
  SkinPoint(const MaterialPointType & material) const;

  /** F of the undeformed primitive at a point of the cell's frame. */
  double
  PrimitiveInsideOutside(const VectorType & primitive) const;
  /** F(T^-1(R^T (x - c))) at a physical point: 1 on the skin, < 1 inside, > 1 outside (+inf without pre-image). */
  double
  InsideOutside(const VectorType & point) const;
  bool
  IsInside(const VectorType & point) const
  {
    return InsideOutside(point) < 1.0;
  }

  /** sgn(base) |base|^exponent. */
  static double
  SignedPower(double base, double exponent);

  void
  Print(std::ostream & os) const;

  /** Exact equality of every parameter (SimpleDataObjectDecorator compares before it sets). */
  bool
  operator==(const SuperquadricCell & other) const
  {
    return m_Center == other.m_Center && m_Quaternion.coeffs() == other.m_Quaternion.coeffs() &&
           m_Scale == other.m_Scale && m_AspectRatios == other.m_AspectRatios && m_Squareness == other.m_Squareness &&
           m_Tapering == other.m_Tapering && m_Bending == other.m_Bending;
  }
  bool
  operator!=(const SuperquadricCell & other) const
  {
    return !(*this == other);
  }

private:
  /** kappa = b / A_last, the curvature of the bent main axis. */
  double
  Curvature() const;

  VectorType         m_Center{ VectorType::Zero() };
  Eigen::Quaterniond m_Quaternion{ Eigen::Quaterniond::Identity() };
  double             m_Scale{ 1.0 };
  VectorType         m_AspectRatios{ VectorType::Ones() };
  ProfileType        m_Squareness{ ProfileType::Ones() };
  ProfileType        m_Tapering{ ProfileType::Zero() };
  double             m_Bending{ 0.0 };
};

template <unsigned int VDimension>
std::ostream &
operator<<(std::ostream & os, const SuperquadricCell<VDimension> & cell)
{
  cell.Print(os);
  return os;
}

} // end namespace itk

#include "itkSuperquadricCell.hxx"

#endif
