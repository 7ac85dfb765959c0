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

// The Bezier connecting surface (Liao and Medioni 4.4) between two boundaries with an exact answer: the circles
// z = 0 and z = h of a cylinder of radius r, the lower surface below the first, the upper above the second. The
// cross-border tangents are then +z and -z, so every G(t, w) of the right correspondence lies on the cylinder, and
// the strip's edges must meet both boundaries' half-edges in reverse.

#include "itkBezierConnectingSurface.h"

#include "gtest/gtest.h"

#include <cmath>
#include <map>
#include <utility>

namespace
{
using Surface = itk::BezierConnectingSurface;
using Vector = Eigen::Vector3d;

constexpr double Pi = 3.141592653589793238462643;
constexpr double Radius = 5.0;
constexpr double Height = 4.0;

/** A circle of radius 5 and `count` vertices at height z, turning clockwise seen from +z when `clockwise`, starting
 * `shift` vertices on; normals radial (the cylinder's outward normal). */
Surface::Boundary
Circle(double z, unsigned int count, bool clockwise, unsigned int shift)
{
  Surface::Boundary boundary;
  for (unsigned int k = 0; k < count; ++k)
  {
    const double angle = (clockwise ? -1.0 : 1.0) * 2.0 * Pi * (k + shift) / count;
    boundary.points.emplace_back(Radius * std::cos(angle), Radius * std::sin(angle), z);
    boundary.normals.emplace_back(std::cos(angle), std::sin(angle), 0.0);
  }
  return boundary;
}

// Kept surface on the left of each half-edge seen from outside: below z = 0 the circle runs clockwise seen from +z,
// above z = h counterclockwise.
Surface
CylinderWall(unsigned int lowerCount, unsigned int upperCount, unsigned int upperShift)
{
  return Surface(Circle(0.0, lowerCount, true, 0), Circle(Height, upperCount, false, upperShift));
}
} // namespace

TEST(BezierConnectingSurface, CrossBorderTangentsPointIntoTheGap)
{
  const Surface wall = CylinderWall(64, 64, 0);
  for (double w : { 0.0, 0.13, 0.5, 0.77 })
  {
    EXPECT_NEAR(wall.CrossBorderTangent(0, w).dot(Vector::UnitZ()), 1.0, 1e-9);
    EXPECT_NEAR(wall.CrossBorderTangent(1, w).dot(Vector::UnitZ()), -1.0, 1e-9);
  }
}

TEST(BezierConnectingSurface, TheRightCorrespondenceKeepsTheStripOnTheCylinder)
{
  // The upper circle starts 17 vertices on and has another vertex count: only the offset of 4.4.2 lines them up.
  const Surface wall = CylinderWall(64, 80, 17);
  // A chord of a 64-gon lies at most r (1 - cos(pi / 64)) inside the circle.
  const double polygonGap = Radius * (1.0 - std::cos(Pi / 64.0));
  for (double t = 0.0; t <= 1.0; t += 0.125)
  {
    for (double w = 0.0; w < 1.0; w += 0.01)
    {
      const Vector p = wall.Evaluate(t, w);
      EXPECT_NEAR(std::hypot(p[0], p[1]), Radius, polygonGap + 1e-9) << "t " << t << " w " << w;
      EXPECT_GE(p[2], -1e-9);
      EXPECT_LE(p[2], Height + 1e-9);
    }
  }
  // Corresponding points lie straight above each other: same angle.
  for (double w = 0.0; w < 1.0; w += 0.05)
  {
    const Vector lower = wall.Curve(0, w);
    const Vector upper = wall.Curve(1, w);
    EXPECT_LT(std::abs(std::atan2(lower[1], lower[0]) - std::atan2(upper[1], upper[0])), 2.0 * Pi / 64.0) << "w " << w;
  }
}

TEST(BezierConnectingSurface, TheJunctionsAreG1ForAnyTangentLength)
{
  Surface wall = CylinderWall(48, 48, 5);
  for (const auto lengths : { std::pair<double, double>{ 0.05, 0.05 }, { 0.4, 0.9 }, { 1.0, 0.2 } })
  {
    wall.SetTangentLengths(lengths.first, lengths.second);
    for (double w = 0.0; w < 1.0; w += 0.1)
    {
      const Vector start = wall.DerivativeAcross(0.0, w);
      const Vector end = wall.DerivativeAcross(1.0, w);
      // dG/dt = 3 a1 CT1 at t = 0 and -3 a2 CT2 at t = 1: in each element's tangent plane, across the border.
      const Vector normal0 = wall.Curve(0, w).normalized();
      EXPECT_NEAR(start.normalized().dot(wall.CrossBorderTangent(0, w)), 1.0, 1e-9);
      EXPECT_NEAR(end.normalized().dot(-wall.CrossBorderTangent(1, w)), 1.0, 1e-9);
      EXPECT_NEAR(start.dot(Vector(normal0[0], normal0[1], 0.0)), 0.0, 1e-9);
      EXPECT_NEAR(start.norm(), 3.0 * lengths.first * Height, 1e-6);
    }
  }
}

TEST(BezierConnectingSurface, TheStripClosesOntoBothBoundaries)
{
  const unsigned int lower = 40;
  const unsigned int upper = 56;
  const Surface      wall = CylinderWall(lower, upper, 9);
  const auto         strip = wall.Triangulate(0.5);
  ASSERT_FALSE(strip.interior.empty());
  std::map<std::pair<std::size_t, std::size_t>, int> halfEdges;
  for (const auto & t : strip.triangles)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      ++halfEdges[{ t[k], t[(k + 1) % 3] }];
    }
  }
  for (const auto & entry : halfEdges)
  {
    EXPECT_EQ(entry.second, 1) << "a half-edge used twice";
  }
  // Each boundary's half-edge is in the strip reversed, and it is the strip's only free edge there.
  std::size_t free = 0;
  for (const auto & entry : halfEdges)
  {
    const auto reverse = std::make_pair(entry.first.second, entry.first.first);
    if (halfEdges.count(reverse) == 0)
    {
      ++free;
      const std::size_t from = entry.first.first;
      const std::size_t to = entry.first.second;
      const bool        onLower = from < lower && to < lower && to == (from + lower - 1) % lower;
      const bool        onUpper = from >= lower && to >= lower && from < lower + upper && to < lower + upper &&
                           to - lower == (from - lower + upper - 1) % upper;
      EXPECT_TRUE(onLower || onUpper) << "free edge " << from << " -> " << to;
    }
  }
  EXPECT_EQ(free, lower + upper);
  // Outward like the cylinder's surface.
  for (const auto & t : strip.triangles)
  {
    auto at = [&](std::size_t v) -> Vector {
      if (v < lower)
      {
        return Circle(0.0, lower, true, 0).points[v];
      }
      if (v < lower + upper)
      {
        return Circle(Height, upper, false, 9).points[v - lower];
      }
      return strip.interior[v - lower - upper];
    };
    const Vector normal = (at(t[1]) - at(t[0])).cross(at(t[2]) - at(t[0]));
    const Vector centre = (at(t[0]) + at(t[1]) + at(t[2])) / 3.0;
    EXPECT_GT(normal.dot(Vector(centre[0], centre[1], 0.0)), 0.0);
  }
}

TEST(BezierConnectingSurface, FittedTangentLengthsMakeAFilletOfTheData)
{
  // A plane z = 0 (outward +z) kept outside radius 8 and the cylinder of radius 5 kept above z = 3, the data on the
  // quarter-circle fillet of radius 3 between them (centre at radius 8, height 3). The cubic closest to a quarter
  // circle has handles of 0.552 of its radius: 0.39 of the chord.
  Surface::Boundary plane;
  for (unsigned int k = 0; k < 64; ++k)
  {
    const double angle = -2.0 * Pi * k / 64.0;
    plane.points.emplace_back(8.0 * std::cos(angle), 8.0 * std::sin(angle), 0.0);
    plane.normals.emplace_back(Vector::UnitZ());
  }
  Surface             fillet(plane, Circle(3.0, 64, false, 0));
  std::vector<Vector> data;
  for (unsigned int k = 0; k < 64; ++k)
  {
    for (unsigned int j = 0; j <= 8; ++j)
    {
      const double angle = 2.0 * Pi * k / 64.0;
      const double turn = 0.5 * Pi * j / 8.0;
      const double radius = 8.0 - 3.0 * std::sin(turn);
      data.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 3.0 - 3.0 * std::cos(turn));
    }
  }
  EXPECT_NEAR(fillet.CrossBorderTangent(0, 0.0).dot(-Vector::UnitX()), 1.0, 1e-9) << "inward along the plane";
  EXPECT_NEAR(fillet.CrossBorderTangent(1, 0.0).dot(-Vector::UnitZ()), 1.0, 1e-9);
  fillet.FitTangentLengths(data, 2.0);
  const auto lengths = fillet.GetTangentLengths();
  EXPECT_NEAR(lengths[0], 0.39, 0.05);
  EXPECT_NEAR(lengths[1], 0.39, 0.05);
  // The fitted surface passes within 0.05 of the fillet's middle.
  const Vector middle = fillet.Evaluate(0.5, 0.0);
  EXPECT_NEAR(std::hypot(std::hypot(middle[0], middle[1]) - 8.0, middle[2] - 3.0), 3.0, 0.05);
}

TEST(BezierConnectingSurface, DegenerateBoundariesAreRefused)
{
  Surface::Boundary two;
  two.points = { Vector::Zero(), Vector::UnitX() };
  two.normals = { Vector::UnitZ(), Vector::UnitZ() };
  EXPECT_THROW(Surface(two, Circle(1.0, 8, false, 0)), std::invalid_argument);
  Surface::Boundary point;
  point.points.assign(4, Vector::Zero());
  point.normals.assign(4, Vector::UnitZ());
  EXPECT_THROW(Surface(point, Circle(1.0, 8, false, 0)), std::invalid_argument);
}
