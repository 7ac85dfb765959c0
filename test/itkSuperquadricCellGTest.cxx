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

// The superquadric cell (itkSuperquadricCell.h) and its sampled skin (itkSuperquadricCellSkin.h) against closed
// forms: the implicit function on, inside and outside the parametric skin; the area of the superellipse and the
// volume of the superellipsoid (Gamma-function formulas), kept by bending and changed by tapering as the
// Jacobians of the two maps say; the rotation and the translation.

#include "itkSuperquadricCell.h"
#include "itkSuperquadricCellSkin.h"

#include "gtest/gtest.h"

#include <cmath>

namespace
{
using Cell2 = itk::SuperquadricCell<2>;
using Cell3 = itk::SuperquadricCell<3>;
using Skin2 = itk::SuperquadricCellSkin<2>;
using Skin3 = itk::SuperquadricCellSkin<3>;

/** Area of |x/a|^(2/eps) + |y/b|^(2/eps) <= 1: 4ab Gamma(1 + eps/2)^2 / Gamma(1 + eps). */
double
SuperellipseArea(double a, double b, double eps)
{
  return 4.0 * a * b * std::pow(std::tgamma(1.0 + 0.5 * eps), 2) / std::tgamma(1.0 + eps);
}

double
Beta(double x, double y)
{
  return std::tgamma(x) * std::tgamma(y) / std::tgamma(x + y);
}

/** Volume of the superellipsoid: 2 a1 a2 a3 eps1 eps2 B(eps1/2 + 1, eps1) B(eps2/2, eps2/2). */
double
SuperellipsoidVolume(const Eigen::Vector3d & semiAxes, double eps1, double eps2)
{
  return 2.0 * semiAxes.prod() * eps1 * eps2 * Beta(0.5 * eps1 + 1.0, eps1) * Beta(0.5 * eps2, 0.5 * eps2);
}

Cell2
MakeCell2(double a, double b, double eps, double taper, double bend, double angle)
{
  Cell2 cell;
  cell.SetCenter(Eigen::Vector2d(3.5, -2.25));
  cell.SetAngle(angle);
  cell.SetSemiAxes(Eigen::Vector2d(a, b));
  cell.SetSquareness(Cell2::ProfileType::Constant(eps));
  cell.SetTapering(Cell2::ProfileType::Constant(taper));
  cell.SetBending(bend);
  return cell;
}

Cell3
MakeCell3(const Eigen::Vector3d & semiAxes, double eps1, double eps2, double taper1, double taper2, double bend)
{
  Cell3 cell;
  cell.SetCenter(Eigen::Vector3d(-1.0, 2.0, 0.5));
  cell.SetQuaternion(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, -0.5).normalized())));
  cell.SetSemiAxes(semiAxes);
  cell.SetSquareness(Eigen::Vector2d(eps1, eps2));
  cell.SetTapering(Eigen::Vector2d(taper1, taper2));
  cell.SetBending(bend);
  return cell;
}

/** Area (2D) of the cell's inside-outside set F < 1, counted on a lattice of `n` x `n` points over a box. */
double
LatticeArea(const Cell2 & cell, double halfWidth, int n)
{
  const double step = 2.0 * halfWidth / n;
  int          inside = 0;
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      const Eigen::Vector2d point =
        cell.GetCenter() + Eigen::Vector2d(-halfWidth + (i + 0.5) * step, -halfWidth + (j + 0.5) * step);
      inside += cell.IsInside(point) ? 1 : 0;
    }
  }
  return inside * step * step;
}

double
LatticeVolume(const Cell3 & cell, double halfWidth, int n)
{
  const double step = 2.0 * halfWidth / n;
  long         inside = 0;
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int k = 0; k < n; ++k)
      {
        const Eigen::Vector3d offset(
          -halfWidth + (i + 0.5) * step, -halfWidth + (j + 0.5) * step, -halfWidth + (k + 0.5) * step);
        inside += cell.IsInside(cell.GetCenter() + offset) ? 1 : 0;
      }
    }
  }
  return inside * step * step * step;
}
} // namespace

// F = 1 on the parametric skin, and F(T(lambda e)) = lambda^(2/eps) exactly along the rays of the primitive
// (2D), so below 1 inside and above 1 outside.
TEST(SuperquadricCell, ImplicitFunctionIsOneOnTheSkin2D)
{
  for (const Cell2 & cell : { MakeCell2(4.0, 2.0, 1.0, 0.0, 0.0, 0.0),
                              MakeCell2(5.0, 3.0, 0.3, 0.4, 0.0, 0.6),
                              MakeCell2(2.0, 6.0, 1.7, -0.3, 0.8, -2.0),
                              MakeCell2(3.0, 3.0, 0.15, 0.2, -0.5, 1.0) })
  {
    ASSERT_TRUE(cell.IsValid()) << cell.Problem();
    const double eps = cell.GetSquareness()[0];
    for (int k = 0; k < 720; ++k)
    {
      const Cell2::MaterialPointType u = Cell2::MaterialPointType::Constant(-M_PI + (k + 0.37) * M_PI / 360.0);
      EXPECT_NEAR(cell.InsideOutside(cell.SkinPoint(u)), 1.0, 1e-9) << cell << " u " << u[0];
      for (double lambda : { 0.5, 0.9, 1.1, 1.3 })
      {
        const Eigen::Vector2d point =
          cell.GetCenter() + cell.GetRotation() * cell.Deform(lambda * cell.PrimitivePoint(u));
        EXPECT_NEAR(cell.InsideOutside(point), std::pow(lambda, 2.0 / eps), 1e-9);
        EXPECT_EQ(cell.IsInside(point), lambda < 1.0);
      }
    }
    EXPECT_LT(cell.InsideOutside(cell.GetCenter()), 1e-12);
  }
}

TEST(SuperquadricCell, ImplicitFunctionIsOneOnTheSkin3D)
{
  for (const Cell3 & cell : { MakeCell3({ 4.0, 3.0, 2.0 }, 1.0, 1.0, 0.0, 0.0, 0.0),
                              MakeCell3({ 3.0, 2.0, 6.0 }, 0.3, 0.6, 0.3, -0.2, 0.5),
                              MakeCell3({ 2.0, 2.0, 5.0 }, 1.5, 0.2, -0.4, 0.4, -0.7) })
  {
    ASSERT_TRUE(cell.IsValid()) << cell.Problem();
    const double eps1 = cell.GetSquareness()[0];
    for (int i = 0; i < 60; ++i)
    {
      for (int j = 0; j < 120; ++j)
      {
        Cell3::MaterialPointType uv(-0.5 * M_PI + (i + 0.41) * M_PI / 60.0, -M_PI + (j + 0.29) * M_PI / 60.0);
        EXPECT_NEAR(cell.InsideOutside(cell.SkinPoint(uv)), 1.0, 1e-9) << cell;
        for (double lambda : { 0.6, 1.3 })
        {
          const Eigen::Vector3d point =
            cell.GetCenter() + cell.GetRotation() * cell.Deform(lambda * cell.PrimitivePoint(uv));
          EXPECT_NEAR(cell.InsideOutside(point), std::pow(lambda, 2.0 / eps1), 1e-9);
        }
      }
    }
  }
}

// Undeform is the inverse of Deform inside the cell's range.
TEST(SuperquadricCell, DeformationsAreInvertible)
{
  const Cell3 cell = MakeCell3({ 3.0, 2.0, 6.0 }, 0.5, 0.8, 0.5, -0.6, 0.9);
  ASSERT_TRUE(cell.IsValid()) << cell.Problem();
  for (int k = 0; k < 1000; ++k)
  {
    const Eigen::Vector3d primitive(3.0 * std::sin(0.37 * k), 2.0 * std::cos(1.3 * k), 6.0 * std::sin(0.11 * k + 1.0));
    Eigen::Vector3d       back;
    ASSERT_TRUE(cell.Undeform(cell.Deform(primitive), back));
    EXPECT_LT((back - primitive).norm(), 1e-10);
  }
}

// The bend takes the main axis to a circular arc of curvature b / A_last, lengths along it kept: the end of
// the half axis (0, A) goes to ((1 - cos b) / kappa, sin b / kappa). The taper scales x by 1 + t y / A.
TEST(SuperquadricCell, BendingAndTaperingFollowTheirClosedForms)
{
  const double    a = 2.0, length = 5.0, bend = 0.9, taper = 0.3;
  Cell2           cell = MakeCell2(a, length, 1.0, 0.0, bend, 0.0);
  const double    kappa = bend / length;
  Eigen::Vector2d tip = cell.Deform(Eigen::Vector2d(0.0, length));
  EXPECT_NEAR(tip[0], (1.0 - std::cos(bend)) / kappa, 1e-12);
  EXPECT_NEAR(tip[1], std::sin(bend) / kappa, 1e-12);
  // A point off the axis keeps its distance to the axis along the normal of the arc.
  const Eigen::Vector2d off = cell.Deform(Eigen::Vector2d(1.5, 0.5 * length));
  const Eigen::Vector2d centreOfCurvature(1.0 / kappa, 0.0);
  EXPECT_NEAR((off - centreOfCurvature).norm(), 1.0 / kappa - 1.5, 1e-12);

  cell = MakeCell2(a, length, 1.0, taper, 0.0, 0.0);
  const Eigen::Vector2d tapered = cell.Deform(Eigen::Vector2d(1.5, 0.5 * length));
  EXPECT_NEAR(tapered[0], 1.5 * (1.0 + 0.5 * taper), 1e-12);
  EXPECT_NEAR(tapered[1], 0.5 * length, 1e-12);
}

// The area enclosed by the sampled skin (shoelace) and the area of F < 1 on a lattice against the Gamma-function
// formula; bending and tapering keep the area in 2D (their Jacobians are 1 - kappa x and 1 + t y / A, whose
// linear terms integrate to zero over the symmetric primitive).
TEST(SuperquadricCell, AreaOfTheSuperellipseMatchesTheGammaFormula)
{
  struct Case
  {
    double a, b, eps, taper, bend, angle;
  };
  for (const Case c : { Case{ 4.0, 2.0, 1.0, 0.0, 0.0, 0.0 },
                        Case{ 5.0, 3.0, 0.3, 0.0, 0.0, 0.4 },
                        Case{ 3.0, 4.0, 2.0, 0.0, 0.0, 1.0 },
                        Case{ 2.0, 6.0, 1.5, 0.4, 0.0, -0.3 },
                        Case{ 2.0, 6.0, 0.5, 0.0, 1.0, 2.0 },
                        Case{ 2.5, 5.0, 0.7, -0.5, -0.8, 0.2 } })
  {
    const Cell2 cell = MakeCell2(c.a, c.b, c.eps, c.taper, c.bend, c.angle);
    ASSERT_TRUE(cell.IsValid()) << cell.Problem();
    const double expected = SuperellipseArea(c.a, c.b, c.eps);
    const Skin2  skin(cell, 4000);
    EXPECT_NEAR(skin.EnclosedMeasure() / expected, 1.0, 2e-4) << cell;
    EXPECT_NEAR(LatticeArea(cell, 9.0, 1200) / expected, 1.0, 3e-3) << cell;
  }
  // The squareness convention: eps = 1 is the ellipse pi a b, eps = 2 the diamond 2 a b, eps -> 0 the box 4 a b.
  EXPECT_NEAR(SuperellipseArea(3.0, 2.0, 1.0), M_PI * 6.0, 1e-12);
  EXPECT_NEAR(SuperellipseArea(3.0, 2.0, 2.0), 12.0, 1e-12);
  EXPECT_NEAR(Skin2(MakeCell2(3.0, 2.0, 0.02, 0.0, 0.0, 0.0), 4000).EnclosedMeasure(), 24.0, 0.1);
  // On the diagonal the skin of |x/a|^(2/eps) + |y/a|^(2/eps) = 1 passes through a 2^(-eps/2) (1, 1).
  const Cell2  square = MakeCell2(3.0, 3.0, 0.4, 0.0, 0.0, 0.0);
  const double corner = 3.0 * std::pow(2.0, -0.2);
  EXPECT_NEAR(square.InsideOutside(square.GetCenter() + Eigen::Vector2d(corner, corner)), 1.0, 1e-12);
}

TEST(SuperquadricCell, VolumeOfTheSuperellipsoidMatchesTheBetaFormula)
{
  struct Case
  {
    Eigen::Vector3d semiAxes;
    double          eps1, eps2, taper1, taper2, bend;
  };
  const Case cases[] = { { { 4.0, 3.0, 2.0 }, 1.0, 1.0, 0.0, 0.0, 0.0 },
                         { { 3.0, 2.0, 5.0 }, 0.4, 0.7, 0.0, 0.0, 0.0 },
                         { { 2.0, 3.0, 4.0 }, 1.5, 0.3, 0.0, 0.0, 0.8 },
                         { { 2.0, 3.0, 4.0 }, 0.8, 1.2, 0.5, 0.0, -0.6 } };
  for (const Case & c : cases)
  {
    const Cell3 cell = MakeCell3(c.semiAxes, c.eps1, c.eps2, c.taper1, c.taper2, c.bend);
    ASSERT_TRUE(cell.IsValid()) << cell.Problem();
    const double expected = SuperellipsoidVolume(c.semiAxes, c.eps1, c.eps2);
    EXPECT_NEAR(Skin3(cell, 400).EnclosedMeasure() / expected, 1.0, 2e-3) << cell;
    EXPECT_NEAR(LatticeVolume(cell, 7.0, 140) / expected, 1.0, 5e-3) << cell;
  }
  // The ellipsoid tapered along both axes: the Jacobian (1 + t1 z/c)(1 + t2 z/c) adds t1 t2 / c^2 times
  // the integral of z^2, c^2/5 of the volume: V (1 + t1 t2 / 5).
  const Eigen::Vector3d semiAxes(3.0, 2.0, 4.0);
  const Cell3           tapered = MakeCell3(semiAxes, 1.0, 1.0, 0.6, 0.5, 0.0);
  const double          expected = 4.0 / 3.0 * M_PI * semiAxes.prod() * (1.0 + 0.6 * 0.5 / 5.0);
  EXPECT_NEAR(Skin3(tapered, 400).EnclosedMeasure() / expected, 1.0, 1e-3);
  EXPECT_NEAR(LatticeVolume(tapered, 7.0, 140) / expected, 1.0, 5e-3);
}

// The first axis is R's first column, the centre is c: the skin point at u = 0 is c + A_1 R e_1, and at u =
// pi/2 (3D: latitude pi/2, the pole) c + A_last R e_last.
TEST(SuperquadricCell, RotationAndTranslationAreHonoured)
{
  const double angle = 0.9;
  const Cell2  cell = MakeCell2(4.0, 2.0, 0.6, 0.0, 0.0, angle);
  EXPECT_NEAR(cell.GetAngle(), angle, 1e-12);
  const Eigen::Vector2d first(std::cos(angle), std::sin(angle));
  EXPECT_LT((cell.GetRotation().col(0) - first).norm(), 1e-12);
  EXPECT_LT((cell.SkinPoint(Cell2::MaterialPointType::Constant(0.0)) - (cell.GetCenter() + 4.0 * first)).norm(), 1e-12);
  EXPECT_LT((cell.SkinPoint(Cell2::MaterialPointType::Constant(0.5 * M_PI)) -
             (cell.GetCenter() + 2.0 * Eigen::Vector2d(-std::sin(angle), std::cos(angle))))
              .norm(),
            1e-8); // cos(pi/2) is 6e-17 in floating point, and its power 0.6 is 1e-10
  // A point at half the first semi-axis along the rotated axis: F = 0.5^(2/eps).
  EXPECT_NEAR(cell.InsideOutside(cell.GetCenter() + 2.0 * first), std::pow(0.5, 2.0 / 0.6), 1e-12);
  // The same point of the unrotated frame is elsewhere.
  EXPECT_GT(std::abs(cell.InsideOutside(cell.GetCenter() + Eigen::Vector2d(2.0, 0.0)) - std::pow(0.5, 2.0 / 0.6)),
            0.05);

  Cell2 turned = cell;
  turned.Rotate(Cell2::RotationVectorType::Constant(0.3));
  EXPECT_NEAR(turned.GetAngle(), angle + 0.3, 1e-12);

  const Cell3           cell3 = MakeCell3({ 4.0, 3.0, 2.0 }, 0.7, 0.4, 0.0, 0.0, 0.0);
  const Eigen::Matrix3d rotation = cell3.GetRotation();
  EXPECT_LT((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((cell3.SkinPoint(Cell3::MaterialPointType(0.0, 0.0)) - (cell3.GetCenter() + 4.0 * rotation.col(0))).norm(),
            1e-12);
  EXPECT_LT(
    (cell3.SkinPoint(Cell3::MaterialPointType(0.0, 0.5 * M_PI)) - (cell3.GetCenter() + 3.0 * rotation.col(1))).norm(),
    1e-5); // (6e-17)^0.4, as above
  EXPECT_LT(
    (cell3.SkinPoint(Cell3::MaterialPointType(0.5 * M_PI, 0.0)) - (cell3.GetCenter() + 2.0 * rotation.col(2))).norm(),
    1e-8);
}

// The sampled skin is even: its elements' lengths differ little even for a nearly square cell, and its vector
// areas sum to zero (a closed skin).
TEST(SuperquadricCell, SkinIsSampledEvenly)
{
  const Skin2     skin(MakeCell2(5.0, 2.0, 0.2, 0.3, 0.4, 0.3), 200);
  double          shortest = 1e30, longest = 0.0;
  Eigen::Vector2d total = Eigen::Vector2d::Zero();
  for (const auto & element : skin.GetElements())
  {
    shortest = std::min(shortest, element.areaVector.norm());
    longest = std::max(longest, element.areaVector.norm());
    total += element.areaVector;
  }
  // Equal arc lengths; a chord across a nearly right-angled corner (eps = 0.2) is down to 1/sqrt(2) of its arc.
  // (Re-spaced over Barr's u itself instead of the polar angle, the ratio was 63 here.)
  EXPECT_LT(longest / shortest, 1.45);
  EXPECT_LT(total.norm(), 1e-12);

  const Skin3     skin3(MakeCell3({ 4.0, 3.0, 2.0 }, 0.5, 0.5, 0.2, 0.1, 0.3), 64);
  Eigen::Vector3d total3 = Eigen::Vector3d::Zero();
  for (const auto & element : skin3.GetElements())
  {
    total3 += element.areaVector;
  }
  EXPECT_LT(total3.norm(), 1e-10);
}

TEST(SuperquadricCell, ProblemNamesTheBadParameter)
{
  Cell2 cell = MakeCell2(3.0, 2.0, 1.0, 0.0, 0.0, 0.0);
  EXPECT_TRUE(cell.IsValid());
  cell.SetSemiAxes(Eigen::Vector2d(-1.0, 2.0));
  EXPECT_NE(cell.Problem().find("semi-axes"), std::string::npos);
  cell = MakeCell2(3.0, 2.0, 1.0, 1.2, 0.0, 0.0);
  EXPECT_NE(cell.Problem().find("tapering"), std::string::npos);
  cell = MakeCell2(3.0, 2.0, 5.0, 0.0, 0.0, 0.0);
  EXPECT_NE(cell.Problem().find("squareness"), std::string::npos);
  // Curvature 1.5 / 2 times a half-width of 3 exceeds 1: the axis would curl past its centre.
  cell = MakeCell2(3.0, 2.0, 1.0, 0.0, 1.5, 0.0);
  EXPECT_NE(cell.Problem().find("bending"), std::string::npos);
}
