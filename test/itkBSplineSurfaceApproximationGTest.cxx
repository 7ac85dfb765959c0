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

// The 3D approximation of point clouds (Liao and Medioni 1999): the closed B-spline surface element against its
// definition (closed, outward, the basis a partition of unity), the element fitter on a sphere, and the whole
// decomposition on generated clouds with known truth: a sphere (genus 0, one element), two separate tori (two
// components, genus 2 in all, Fig. 20), a sphere with a through tunnel (genus 1, the straight case of Fig. 21), and
// a torus from jittered points with half of them removed. Each result must be a closed, manifold, consistently
// oriented (outward) triangle mesh whose Euler characteristic gives the genus, within one unit of the data and of
// the truth, with edges no longer than one unit.

#include "itkBSplineClosedSurface.h"
#include "itkBSplineSurfaceDecomposition.h"
#include "itkBSplineSurfaceElementFitter.h"
#include "itkPointCloudNeighbourhood.h"
#include "itkTSurfacesMeshMeasures.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
using PointType = itk::Point<double, 3>;
using Cloud = std::vector<PointType>;
using Decomposition = itk::BSplineSurfaceDecomposition<3>;
using MeshType = itk::Mesh<double, 3>;
using Vector = Eigen::Vector3d;

constexpr double Pi = 3.141592653589793238462643;

PointType
MakePoint(double x, double y, double z)
{
  PointType p;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  return p;
}

/** Points about `spacing` apart on a sphere (a Fibonacci spiral: even density, no poles). */
Cloud
SpherePoints(const Vector & centre, double radius, double spacing)
{
  const auto   count = static_cast<std::size_t>(std::round(4.0 * Pi * radius * radius / (spacing * spacing)));
  const double golden = Pi * (3.0 - std::sqrt(5.0));
  Cloud        cloud;
  for (std::size_t i = 0; i < count; ++i)
  {
    const double z = 1.0 - 2.0 * (i + 0.5) / count;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = golden * i;
    cloud.push_back(MakePoint(
      centre[0] + radius * r * std::cos(phi), centre[1] + radius * r * std::sin(phi), centre[2] + radius * z));
  }
  return cloud;
}

/** Points about `spacing` apart on a torus about the z axis: rings of the tube, each sampled by its length. */
Cloud
TorusPoints(const Vector & centre, double major, double minor, double spacing)
{
  Cloud      cloud;
  const auto tubeSteps = static_cast<unsigned int>(std::round(2.0 * Pi * minor / spacing));
  for (unsigned int a = 0; a < tubeSteps; ++a)
  {
    const double psi = 2.0 * Pi * (a + 0.5) / tubeSteps;
    const double ring = major + minor * std::cos(psi);
    const auto   ringSteps = static_cast<unsigned int>(std::round(2.0 * Pi * ring / spacing));
    for (unsigned int b = 0; b < ringSteps; ++b)
    {
      const double theta = 2.0 * Pi * (b + 0.5 * (a % 2)) / ringSteps;
      cloud.push_back(MakePoint(
        centre[0] + ring * std::cos(theta), centre[1] + ring * std::sin(theta), centre[2] + minor * std::sin(psi)));
    }
  }
  return cloud;
}

/** A sphere of radius `radius` with a cylindrical tunnel of radius `tunnel` along x: the sphere's points outside
 * the tunnel and the tunnel's wall inside the sphere. */
Cloud
SphereWithTunnelPoints(double radius, double tunnel, double spacing)
{
  Cloud cloud;
  for (const auto & p : SpherePoints(Vector::Zero(), radius, spacing))
  {
    if (p[1] * p[1] + p[2] * p[2] > tunnel * tunnel)
    {
      cloud.push_back(p);
    }
  }
  const double half = std::sqrt(radius * radius - tunnel * tunnel);
  const auto   steps = static_cast<unsigned int>(std::round(2.0 * Pi * tunnel / spacing));
  for (double x = -half + 0.5 * spacing; x < half; x += spacing)
  {
    for (unsigned int a = 0; a < steps; ++a)
    {
      const double theta = 2.0 * Pi * (a + 0.5 * (static_cast<int>(std::floor(x / spacing)) % 2)) / steps;
      cloud.push_back(MakePoint(x, tunnel * std::cos(theta), tunnel * std::sin(theta)));
    }
  }
  return cloud;
}

/** A sphere with two perpendicular tunnels of radius `tunnel` crossing at its centre, along x and y (Fig. 21 without
 * the bar): genus 3. */
Cloud
CrossTunnelPoints(double radius, double tunnel, double spacing)
{
  auto  outsideX = [tunnel](const PointType & p) { return p[1] * p[1] + p[2] * p[2] > tunnel * tunnel; };
  auto  outsideY = [tunnel](const PointType & p) { return p[0] * p[0] + p[2] * p[2] > tunnel * tunnel; };
  Cloud cloud;
  for (const auto & p : SpherePoints(Vector::Zero(), radius, spacing))
  {
    if (outsideX(p) && outsideY(p))
    {
      cloud.push_back(p);
    }
  }
  const double half = std::sqrt(radius * radius - tunnel * tunnel);
  const auto   steps = static_cast<unsigned int>(std::round(2.0 * Pi * tunnel / spacing));
  for (double t = -half + 0.5 * spacing; t < half; t += spacing)
  {
    for (unsigned int a = 0; a < steps; ++a)
    {
      const double    theta = 2.0 * Pi * (a + 0.5 * (static_cast<int>(std::floor(t / spacing)) % 2)) / steps;
      const PointType alongX = MakePoint(t, tunnel * std::cos(theta), tunnel * std::sin(theta));
      const PointType alongY = MakePoint(tunnel * std::cos(theta), t, tunnel * std::sin(theta));
      if (outsideY(alongX))
      {
        cloud.push_back(alongX);
      }
      if (outsideX(alongY))
      {
        cloud.push_back(alongY);
      }
    }
  }
  return cloud;
}

/** The cross tunnel with a bar of radius `bar` along z across the crossing, from the tunnels' floor to their ceiling
 * (Fig. 21: "in this cross-like tunnel, there is another bar"): genus 4. */
Cloud
CrossTunnelWithBarPoints(double radius, double tunnel, double bar, double spacing)
{
  Cloud cloud;
  for (const auto & p : CrossTunnelPoints(radius, tunnel, spacing))
  {
    if (p[0] * p[0] + p[1] * p[1] > bar * bar)
    {
      cloud.push_back(p);
    }
  }
  const auto steps = static_cast<unsigned int>(std::round(2.0 * Pi * bar / spacing));
  for (double z = -tunnel + 0.5 * spacing; z < tunnel; z += spacing)
  {
    for (unsigned int a = 0; a < steps; ++a)
    {
      const double theta = 2.0 * Pi * (a + 0.5 * (static_cast<int>(std::floor(z / spacing)) % 2)) / steps;
      cloud.push_back(MakePoint(bar * std::cos(theta), bar * std::sin(theta), z));
    }
  }
  return cloud;
}

/** Moves every point by up to `jitter` along each axis and keeps each with probability `keep`. */
Cloud
Perturb(const Cloud & cloud, double jitter, double keep, unsigned int seed)
{
  std::mt19937                           random(seed);
  std::uniform_real_distribution<double> shift(-jitter, jitter);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  Cloud                                  result;
  for (const auto & p : cloud)
  {
    const PointType moved = MakePoint(p[0] + shift(random), p[1] + shift(random), p[2] + shift(random));
    if (coin(random) < keep)
    {
      result.push_back(moved);
    }
  }
  return result;
}

Cloud
Join(Cloud a, const Cloud & b)
{
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/** Distance from p to the triangle abc (Ericson's closest-point regions). */
double
PointTriangleDistance(const Vector & p, const Vector & a, const Vector & b, const Vector & c)
{
  const Vector ab = b - a;
  const Vector ac = c - a;
  const Vector ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    return ap.norm();
  }
  const Vector bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    return bp.norm();
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    return (p - (a + d1 / (d1 - d3) * ab)).norm();
  }
  const Vector cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    return cp.norm();
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    return (p - (a + d2 / (d2 - d6) * ac)).norm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denominator = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denominator) + ac * (vc * denominator))).norm();
}

struct Figures
{
  double mean{ 0.0 };
  double p95{ 0.0 };
  double maximum{ 0.0 };
};

Figures
Summarise(std::vector<double> distances)
{
  Figures figures;
  if (distances.empty())
  {
    return figures;
  }
  std::sort(distances.begin(), distances.end());
  for (const double d : distances)
  {
    figures.mean += d;
  }
  figures.mean /= distances.size();
  figures.p95 = distances[static_cast<std::size_t>(0.95 * (distances.size() - 1))];
  figures.maximum = distances.back();
  return figures;
}

/** Distances from each point to the mesh's triangles (exact, among the triangles near the point). */
Figures
PointsToMesh(const Cloud & points, const MeshType * mesh)
{
  std::vector<std::array<Vector, 3>> triangles;
  Cloud                              centres;
  double                             largest = 0.0;
  for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
  {
    std::array<Vector, 3> t;
    for (unsigned int k = 0; k < 3; ++k)
    {
      const auto p = mesh->GetPoint(cell.Value()->PointIdsBegin()[k]);
      t[k] = Vector(p[0], p[1], p[2]);
    }
    const Vector centre = (t[0] + t[1] + t[2]) / 3.0;
    for (unsigned int k = 0; k < 3; ++k)
    {
      largest = std::max(largest, (t[k] - centre).norm());
    }
    triangles.push_back(t);
    centres.push_back(MakePoint(centre[0], centre[1], centre[2]));
  }
  const itk::PointCloudNeighbourhood<3> near(centres, 1.0);
  std::vector<double>                   distances;
  for (const auto & p : points)
  {
    double nearest = 0.0;
    near.Nearest(p, nearest);
    const Vector q(p[0], p[1], p[2]);
    double       best = std::numeric_limits<double>::infinity();
    near.ForEachWithin(p, nearest + 2.0 * largest, [&](std::size_t c, double) {
      best = std::min(best, PointTriangleDistance(q, triangles[c][0], triangles[c][1], triangles[c][2]));
    });
    distances.push_back(best);
  }
  return Summarise(distances);
}

/** The exact distance to a true surface. */
using Truth = std::function<double(const Vector &)>;

Truth
SphereTruth(const Vector & centre, double radius)
{
  return [centre, radius](const Vector & p) { return std::abs((p - centre).norm() - radius); };
}

Truth
TorusTruth(const Vector & centre, double major, double minor)
{
  return [centre, major, minor](const Vector & p) {
    const Vector q = p - centre;
    return std::abs(std::hypot(std::hypot(q[0], q[1]) - major, q[2]) - minor);
  };
}

/** The sphere's part outside the tunnel and the tunnel's wall inside the sphere. */
Truth
SphereWithTunnelTruth(double radius, double tunnel)
{
  return [radius, tunnel](const Vector & p) {
    const double half = std::sqrt(radius * radius - tunnel * tunnel);
    const double across = std::hypot(p[1], p[2]);
    const double rim = std::hypot(std::abs(p[0]) - half, across - tunnel);
    // The sphere's nearest point is the radial one, unless that falls in the tunnel's mouth; then it is on the rim.
    const Vector radial = radius * p.normalized();
    const double sphere = std::hypot(radial[1], radial[2]) >= tunnel ? std::abs(p.norm() - radius) : rim;
    const double wall = std::abs(p[0]) <= half ? std::abs(across - tunnel) : rim;
    return std::min(sphere, wall);
  };
}

/** Distances from each mesh vertex to the true surface. */
Figures
MeshToTruth(const MeshType * mesh, const Truth & truth)
{
  std::vector<double> distances;
  for (std::size_t i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    const auto p = mesh->GetPoint(i);
    distances.push_back(truth(Vector(p[0], p[1], p[2])));
  }
  return Summarise(distances);
}

double
LongestEdge(const MeshType * mesh)
{
  double longest = 0.0;
  for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
  {
    const auto * ids = cell.Value()->PointIdsBegin();
    for (unsigned int k = 0; k < 3; ++k)
    {
      longest = std::max(longest, mesh->GetPoint(ids[k]).EuclideanDistanceTo(mesh->GetPoint(ids[(k + 1) % 3])));
    }
  }
  return longest;
}

struct Outcome
{
  itk::TSurfacesMeshMeasures<3>::Measures measures{};
  Figures                                 dataToMesh{};
  Figures                                 meshToTruth{};
  double                                  longestEdge{ 0.0 };
  std::vector<itk::BSplineElement>        elements{};
  double                                  unit{ 0.0 };
  double                                  spacing{ 0.0 };
  std::string                             junctions{};
  std::size_t                             connectingSurfaces{ 0 };
  std::array<std::size_t, 2>              boundaryCurves{ { 0, 0 } };
  std::array<double, 2>                   junctionAngles{ { 0.0, 0.0 } };
};

/** Runs the decomposition, prints its figures and checks what every result must be. */
Outcome
Approximate(const std::string & name, const Cloud & points, const Truth & truth, const Cloud & clean)
{
  Decomposition decomposition(points, Decomposition::Settings{});
  decomposition.Run();
  Outcome outcome;
  outcome.measures = itk::TSurfacesMeshMeasures<3>::Compute(decomposition.GetMesh());
  outcome.dataToMesh = PointsToMesh(clean, decomposition.GetMesh());
  if (truth)
  {
    outcome.meshToTruth = MeshToTruth(decomposition.GetMesh(), truth);
  }
  outcome.longestEdge = LongestEdge(decomposition.GetMesh());
  outcome.elements = decomposition.GetElements();
  outcome.unit = decomposition.GetUnit();
  outcome.spacing = decomposition.GetSpacing();
  outcome.junctions = decomposition.GetJunctions();
  outcome.connectingSurfaces = decomposition.GetNumberOfConnectingSurfaces();
  outcome.boundaryCurves = decomposition.GetBoundaryCurves();
  outcome.junctionAngles = decomposition.GetJunctionAngles();
  std::cout << "[ figure ] " << name << ": " << points.size() << " points, unit " << decomposition.GetUnit()
            << ", tolerance " << decomposition.GetTolerance() << ", elements " << outcome.elements.size() << " (signs";
  for (const auto & element : outcome.elements)
  {
    std::cout << " " << (element.sign > 0 ? '+' : '-') << "@" << element.parent;
  }
  std::cout << "), components " << outcome.measures.components << ", genus " << outcome.measures.holes << ", chi "
            << outcome.measures.eulerCharacteristic << ", volume " << outcome.measures.measure << ", vertices "
            << decomposition.GetMesh()->GetNumberOfPoints() << ", longest edge " << outcome.longestEdge
            << "; data->mesh mean " << outcome.dataToMesh.mean << " p95 " << outcome.dataToMesh.p95 << " max "
            << outcome.dataToMesh.maximum;
  if (truth)
  {
    std::cout << "; mesh->truth mean " << outcome.meshToTruth.mean << " p95 " << outcome.meshToTruth.p95 << " max "
              << outcome.meshToTruth.maximum;
  }
  std::cout << "; junctions " << outcome.junctions << " (" << outcome.connectingSurfaces << ", boundary snakes "
            << outcome.boundaryCurves[0] << " polygons " << outcome.boundaryCurves[1] << ", angles median "
            << outcome.junctionAngles[0] << " max " << outcome.junctionAngles[1] << ")"
            << (decomposition.GetJunctionsFallback().empty() ? "" : ": " + decomposition.GetJunctionsFallback());
  std::cout << "; seconds";
  for (const auto & stage : decomposition.GetStageSeconds())
  {
    std::cout << " " << stage.first << " " << stage.second;
  }
  std::cout << std::endl;
  EXPECT_TRUE(outcome.measures.closed) << outcome.measures.problem;
  EXPECT_TRUE(outcome.measures.manifold) << outcome.measures.problem;
  EXPECT_TRUE(outcome.measures.oriented) << outcome.measures.problem;
  EXPECT_GT(outcome.measures.measure, 0.0) << "outward triangles enclose a positive volume";
  EXPECT_LE(outcome.longestEdge, outcome.unit * (1.0 + 1e-9));
  return outcome;
}
} // namespace

TEST(BSplineSurfaceApproximation, TheClosedSurfaceIsClosedOutwardAndAnAffineCombination)
{
  // A control net on a sphere of radius 10, laid out as the fitter lays it out.
  itk::BSplineClosedSurface surface(12, 12);
  auto &                    control = surface.GetControlPoints();
  auto                      direction = [](double theta, double phi) {
    return Vector(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
  };
  control[surface.SouthPoleIndex()] = 10.0 * direction(0.0, 0.0);
  control[surface.NorthPoleIndex()] = 10.0 * direction(Pi, 0.0);
  for (unsigned int row = 0; row < 12; ++row)
  {
    for (unsigned int meridian = 0; meridian < 12; ++meridian)
    {
      control[surface.RingIndex(meridian, row)] =
        10.0 * direction(Pi * surface.GrevilleV(row + 1) / surface.GetVRange(), 2.0 * Pi * meridian / 12.0);
    }
  }
  // The poles are on the surface (clamped v), whatever u.
  EXPECT_NEAR((surface.Evaluate(3.7, 0.0) - control[surface.SouthPoleIndex()]).norm(), 0.0, 1e-12);
  EXPECT_NEAR((surface.Evaluate(8.1, surface.GetVRange()) - control[surface.NorthPoleIndex()]).norm(), 0.0, 1e-12);
  // Periodic in u, weights summing to 1 (so translating the net translates the surface).
  itk::BSplineClosedSurface::Weights weights;
  for (const double u : { 0.0, 0.3, 5.5, 11.99 })
  {
    for (const double v : { 0.0, 0.2, 4.5, 10.7, 11.0 })
    {
      EXPECT_NEAR((surface.Evaluate(u, v) - surface.Evaluate(u + 12.0, v)).norm(), 0.0, 1e-9);
      surface.ComputeWeights(u, v, weights);
      double sum = 0.0;
      for (unsigned int k = 0; k < weights.count; ++k)
      {
        sum += weights.value[k];
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  }
  // The derivatives agree with finite differences.
  Vector point, du, dv;
  surface.EvaluateWithDerivatives(2.3, 4.6, point, du, dv);
  EXPECT_NEAR((du - (surface.Evaluate(2.3 + 1e-6, 4.6) - surface.Evaluate(2.3 - 1e-6, 4.6)) / 2e-6).norm(), 0.0, 1e-5);
  EXPECT_NEAR((dv - (surface.Evaluate(2.3, 4.6 + 1e-6) - surface.Evaluate(2.3, 4.6 - 1e-6)) / 2e-6).norm(), 0.0, 1e-5);
  // Normals point outward, also at the poles; the sampled mesh is closed, oriented outward, of genus 0.
  for (const double u : { 0.0, 4.2, 9.9 })
  {
    for (const double v : { 0.0, 0.5, 5.0, 11.0 })
    {
      EXPECT_GT(surface.Normal(u, v).dot(surface.Evaluate(u, v).normalized()), 0.9) << u << " " << v;
    }
  }
  const auto sampling = surface.Sample(4, 4);
  EXPECT_GT(itk::BSplineClosedSurface::SignedVolume(sampling), 0.0);
  const auto measures = itk::TSurfacesMeshMeasures<3>::Compute(itk::BSplineClosedSurface::ToMesh(sampling));
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented) << measures.problem;
  EXPECT_EQ(measures.eulerCharacteristic, 2);
  EXPECT_GT(measures.measure, 0.0);
  // A cubic lies inside its control net on a sphere: a little under radius 10 (at most 10% under).
  EXPECT_LT(surface.Evaluate(1.5, 5.5).norm(), 10.0);
  EXPECT_GT(surface.Evaluate(1.5, 5.5).norm(), 9.0);
}

TEST(BSplineSurfaceApproximation, TheFitterShrinksOntoASphere)
{
  const Cloud                                   cloud = SpherePoints(Vector(3.0, -2.0, 1.0), 15.0, 1.0);
  itk::BSplineSurfaceElementFitter<3>::Settings settings;
  const itk::BSplineSurfaceElementFitter<3>     fitter(cloud, settings);
  // Initialisation (4.1): outside the data, by about the margin.
  const auto initial = fitter.Initialise();
  const auto start = fitter.Classify(initial, settings.tolerance);
  const auto fitted = fitter.Fit();
  const auto end = fitter.Classify(fitted.surface, settings.tolerance);
  double     outside = 0.0;
  for (const auto & sample : initial.Sample(4, 4).points)
  {
    outside += ((sample - Vector(3.0, -2.0, 1.0)).norm() > 15.0) ? 1.0 : 0.0;
  }
  std::cout << "[ figure ] fitter on a sphere of radius 15 (" << cloud.size() << " points): mean distance "
            << start.meanDistance << " -> " << end.meanDistance << " in " << fitted.iterations << " iterations, "
            << end.residual.size() << " residual points, " << end.badSamples.size() << " bad samples" << std::endl;
  EXPECT_GT(outside / initial.Sample(4, 4).points.size(), 0.95);
  EXPECT_GT(start.meanDistance, 1.0);
  EXPECT_LT(end.meanDistance, 0.15);
  EXPECT_TRUE(end.residual.empty());
  EXPECT_TRUE(end.badSamples.empty());
}

TEST(BSplineSurfaceApproximation, TheFitterLeavesATorusHoleToTheDecomposition)
{
  // A genus-0 element cannot follow a torus through its hole: it spans the hole (bad patches, no data within the
  // tolerance, all over the hole) and leaves the inner wall at the waist as residual data.
  const Vector                                  centre(1.0, 2.0, 3.0);
  const Cloud                                   cloud = TorusPoints(centre, 10.0, 4.0, 1.0);
  itk::BSplineSurfaceElementFitter<3>::Settings settings;
  const itk::BSplineSurfaceElementFitter<3>     fitter(cloud, settings);
  const auto                                    fitted = fitter.Classify(fitter.Fit().surface, settings.tolerance);
  auto axial = [&centre](const Vector & p) { return std::hypot(p[0] - centre[0], p[1] - centre[1]); };
  std::cout << "[ figure ] fitter on a torus (R 10, r 4, " << cloud.size() << " points): " << fitted.residual.size()
            << " residual points, " << fitted.badSamples.size() << " bad samples, median distance "
            << fitted.medianDistance << std::endl;
  EXPECT_GE(fitted.residual.size(), 12u);
  for (const std::size_t i : fitted.residual)
  {
    EXPECT_LT(axial(Vector(cloud[i][0], cloud[i][1], cloud[i][2])), 10.0) << "a residual point off the inner wall";
  }
  EXPECT_GE(fitted.badSamples.size(), 100u);
  for (const auto & sample : fitted.badSamples)
  {
    EXPECT_LT(axial(sample), 6.0) << "a bad patch outside the hole";
  }
  EXPECT_LT(fitted.medianDistance, 0.1);
}

TEST(BSplineSurfaceApproximation, ASphereIsOneElementOfGenusZero)
{
  // About 4400 points, the paper's Table 1 case (4413 points on a sphere), here 1 unit apart.
  const Cloud   cloud = SpherePoints(Vector(2.0, 1.0, -3.0), 18.7, 1.0);
  const Outcome outcome = Approximate("sphere", cloud, SphereTruth(Vector(2.0, 1.0, -3.0), 18.7), cloud);
  EXPECT_EQ(outcome.elements.size(), 1u);
  EXPECT_EQ(outcome.measures.components, 1u);
  EXPECT_EQ(outcome.measures.holes, 0u);
  EXPECT_EQ(outcome.measures.eulerCharacteristic, 2);
  EXPECT_LT(outcome.dataToMesh.mean, 0.25 * outcome.unit);
  EXPECT_LT(outcome.dataToMesh.p95, outcome.unit);
  EXPECT_LT(outcome.meshToTruth.mean, 0.25 * outcome.unit);
  EXPECT_LT(outcome.meshToTruth.p95, outcome.unit);
}

TEST(BSplineSurfaceApproximation, TheTableOneSphereOfNoisyVoxels)
{
  // Section 6, Fig. 25: the voxels of a 50^3 cube that a sphere of radius 23 passes through (here: centre within
  // 0.34 of it), each moved by a uniform random amount in [0, 1) along every axis; 4278 points (the paper: 4413).
  std::mt19937                           random(25);
  std::uniform_real_distribution<double> noise(0.0, 1.0);
  const Vector                           centre(25.0, 25.0, 25.0);
  Cloud                                  cloud;
  for (int k = 0; k < 50; ++k)
  {
    for (int j = 0; j < 50; ++j)
    {
      for (int i = 0; i < 50; ++i)
      {
        if (std::abs((Vector(i, j, k) - centre).norm() - 23.0) < 0.34)
        {
          cloud.push_back(MakePoint(i + noise(random), j + noise(random), k + noise(random)));
        }
      }
    }
  }
  // The noise moves the sphere's centre by half a voxel along each axis on average.
  const Outcome outcome =
    Approximate("Table 1 sphere of noisy voxels", cloud, SphereTruth(centre + Vector::Constant(0.5), 23.0), cloud);
  EXPECT_EQ(outcome.elements.size(), 1u);
  EXPECT_EQ(outcome.measures.components, 1u);
  EXPECT_EQ(outcome.measures.holes, 0u);
  EXPECT_LT(outcome.dataToMesh.mean, 0.3 * outcome.unit);
  EXPECT_LT(outcome.dataToMesh.p95, 0.6 * outcome.unit);
  EXPECT_LT(outcome.meshToTruth.p95, 0.5 * outcome.unit);
}

TEST(BSplineSurfaceApproximation, TwoToriAreTwoComponentsOfGenusTwo)
{
  const Cloud   first = TorusPoints(Vector(-18.0, 0.0, 0.0), 10.0, 4.0, 1.0);
  const Cloud   second = TorusPoints(Vector(18.0, 2.0, 1.0), 10.0, 4.0, 1.0);
  const Cloud   cloud = Join(first, second);
  const Truth   firstTruth = TorusTruth(Vector(-18.0, 0.0, 0.0), 10.0, 4.0);
  const Truth   secondTruth = TorusTruth(Vector(18.0, 2.0, 1.0), 10.0, 4.0);
  const Truth   truth = [&](const Vector & p) { return std::min(firstTruth(p), secondTruth(p)); };
  const Outcome outcome = Approximate("two tori", cloud, truth, cloud);
  EXPECT_EQ(outcome.measures.components, 2u);
  EXPECT_EQ(outcome.measures.holes, 2u);
  EXPECT_EQ(outcome.measures.eulerCharacteristic, 0);
  EXPECT_GE(std::count_if(outcome.elements.begin(),
                          outcome.elements.end(),
                          [](const itk::BSplineElement & e) { return e.sign < 0; }),
            2);
  // Each hole's element meets its torus's outer element at both mouths; the parent sags along the hole's wall, so
  // the junctions are built at half the tolerance (at the full one the cut splits the wall in two).
  EXPECT_EQ(outcome.junctions, "connecting surfaces");
  EXPECT_EQ(outcome.connectingSurfaces, 4u);
  EXPECT_LT(outcome.dataToMesh.mean, 0.3 * outcome.unit);
  EXPECT_LT(outcome.dataToMesh.p95, outcome.unit);
  EXPECT_LT(outcome.meshToTruth.mean, 0.3 * outcome.unit);
  EXPECT_LT(outcome.meshToTruth.p95, outcome.unit);
}

TEST(BSplineSurfaceApproximation, TwoToriTwoUnitsApartAreTwoObjects)
{
  // Fig. 20: the tori's surfaces 2 units apart, closer than the widest link (6 units). They must still be two
  // objects of genus 1 (one outer element for both filled the holes: 1 object of genus 0 before).
  const Cloud   first = TorusPoints(Vector(-15.0, 0.0, 0.0), 10.0, 4.0, 1.0);
  const Cloud   second = TorusPoints(Vector(15.0, 0.0, 0.0), 10.0, 4.0, 1.0);
  const Truth   firstTruth = TorusTruth(Vector(-15.0, 0.0, 0.0), 10.0, 4.0);
  const Truth   secondTruth = TorusTruth(Vector(15.0, 0.0, 0.0), 10.0, 4.0);
  const Truth   truth = [&](const Vector & p) { return std::min(firstTruth(p), secondTruth(p)); };
  const Outcome outcome = Approximate("two tori 2 units apart", Join(first, second), truth, Join(first, second));
  EXPECT_EQ(outcome.measures.components, 2u);
  EXPECT_EQ(outcome.measures.holes, 2u);
  EXPECT_EQ(outcome.measures.eulerCharacteristic, 0);
  EXPECT_LT(outcome.dataToMesh.p95, outcome.unit);
  EXPECT_LT(outcome.meshToTruth.p95, outcome.unit);
}

TEST(BSplineSurfaceApproximation, ASphereWithATunnelHasGenusOne)
{
  const Cloud   cloud = SphereWithTunnelPoints(16.0, 5.0, 1.0);
  const Outcome outcome = Approximate("sphere with a tunnel", cloud, SphereWithTunnelTruth(16.0, 5.0), cloud);
  EXPECT_EQ(outcome.measures.components, 1u);
  EXPECT_EQ(outcome.measures.holes, 1u);
  EXPECT_EQ(outcome.measures.eulerCharacteristic, 0);
  ASSERT_GE(outcome.elements.size(), 2u);
  EXPECT_EQ(outcome.elements[0].parent, -1);
  EXPECT_EQ(outcome.elements[1].sign, -1);
  EXPECT_EQ(outcome.elements[1].parent, 0);
  // The tunnel's element pierces the sphere's twice: a connecting surface at each mouth (4.4, Fig. 21).
  EXPECT_EQ(outcome.junctions, "connecting surfaces");
  EXPECT_EQ(outcome.connectingSurfaces, 2u);
  // Each of the four boundaries (two a mouth, one on each element) is cut along a B-snake on its Gaussian sphere.
  EXPECT_EQ(outcome.boundaryCurves[0], 4u);
  EXPECT_EQ(outcome.boundaryCurves[1], 0u);
  EXPECT_LT(outcome.dataToMesh.mean, 0.3 * outcome.unit);
  EXPECT_LT(outcome.dataToMesh.p95, outcome.unit);
  EXPECT_LT(outcome.meshToTruth.mean, 0.3 * outcome.unit);
  EXPECT_LT(outcome.meshToTruth.p95, outcome.unit);
}

TEST(BSplineSurfaceApproximation, TheRasterJunctionsAreTheReferenceOfTheConnectingSurfaces)
{
  // The same decomposition joined both ways: the same topology, the same bound; the connecting surfaces' mesh is
  // the trimmed elements and the strips, not the raster's.
  const Cloud             cloud = SphereWithTunnelPoints(16.0, 5.0, 1.0);
  Decomposition::Settings rasterSettings;
  rasterSettings.connectingSurfaces = false;
  Decomposition raster(cloud, rasterSettings);
  raster.Run();
  Decomposition joined(cloud, Decomposition::Settings{});
  joined.Run();
  EXPECT_EQ(raster.GetJunctions(), "raster");
  EXPECT_EQ(raster.GetNumberOfConnectingSurfaces(), 0u);
  EXPECT_EQ(joined.GetJunctions(), "connecting surfaces");
  const auto rasterMeasures = itk::TSurfacesMeshMeasures<3>::Compute(raster.GetMesh());
  const auto joinedMeasures = itk::TSurfacesMeshMeasures<3>::Compute(joined.GetMesh());
  EXPECT_EQ(joinedMeasures.components, rasterMeasures.components);
  EXPECT_EQ(joinedMeasures.eulerCharacteristic, rasterMeasures.eulerCharacteristic);
  EXPECT_TRUE(joinedMeasures.closed && joinedMeasures.manifold && joinedMeasures.oriented) << joinedMeasures.problem;
  EXPECT_NEAR(joinedMeasures.measure, rasterMeasures.measure, 0.03 * rasterMeasures.measure);
  EXPECT_NE(joined.GetMesh()->GetNumberOfPoints(), raster.GetMesh()->GetNumberOfPoints());
  const Figures rasterToTruth = MeshToTruth(raster.GetMesh(), SphereWithTunnelTruth(16.0, 5.0));
  const Figures joinedToTruth = MeshToTruth(joined.GetMesh(), SphereWithTunnelTruth(16.0, 5.0));
  std::cout << "[ figure ] mesh->truth p95: raster " << rasterToTruth.p95 << ", connecting surfaces "
            << joinedToTruth.p95 << "; junction angles median " << joined.GetJunctionAngles()[0] << " max "
            << joined.GetJunctionAngles()[1] << std::endl;
  EXPECT_LT(joinedToTruth.p95, joined.GetUnit());
}

TEST(BSplineSurfaceApproximation, AWideTunnelAtAnAngleHasGenusOne)
{
  // A tunnel half as wide as the sphere, turned off the axes: the outer element sags into the wide mouths, so the
  // tunnel's element ends short of the skin there unless it grows through it (genus 13 before it did).
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, Vector(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  Cloud                 cloud;
  for (const auto & p : SphereWithTunnelPoints(12.0, 6.0, 1.0))
  {
    const Vector q = rotation * Vector(p[0], p[1], p[2]);
    cloud.push_back(MakePoint(q[0], q[1], q[2]));
  }
  const Truth truth = [&rotation](const Vector & p) {
    return SphereWithTunnelTruth(12.0, 6.0)(rotation.transpose() * p);
  };
  const Outcome outcome = Approximate("wide tunnel at an angle", cloud, truth, cloud);
  EXPECT_EQ(outcome.measures.components, 1u);
  EXPECT_EQ(outcome.measures.holes, 1u);
  EXPECT_LT(outcome.dataToMesh.mean, 0.3 * outcome.unit);
  EXPECT_LT(outcome.dataToMesh.p95, outcome.unit);
  EXPECT_LT(outcome.meshToTruth.p95, outcome.unit);
}

TEST(BSplineSurfaceApproximation, ASphereWithACrossTunnelHasGenusThree)
{
  // One negative element takes both tunnels: the 12 x 12 net bends into the cross.
  const Cloud   cloud = CrossTunnelPoints(18.0, 4.0, 1.0);
  const Outcome outcome = Approximate("sphere with a cross tunnel", cloud, nullptr, cloud);
  EXPECT_EQ(outcome.measures.components, 1u);
  EXPECT_EQ(outcome.measures.holes, 3u);
  EXPECT_EQ(outcome.measures.eulerCharacteristic, -4);
  EXPECT_LT(outcome.dataToMesh.mean, 0.3 * outcome.unit);
  EXPECT_LT(outcome.dataToMesh.p95, outcome.unit);
}

TEST(BSplineSurfaceApproximation, ABarAcrossTheCrossTunnelIsANegativeElementOfTheNegativeOne)
{
  // Fig. 21: the sphere is positive, the cross tunnel negative in it, and the bar across the crossing negative in the
  // tunnel, so positive in all (4.4.5); it adds a handle: genus 4.
  const Cloud   cloud = CrossTunnelWithBarPoints(18.0, 4.5, 2.0, 1.0);
  const Outcome outcome = Approximate("sphere with a cross tunnel and a bar", cloud, nullptr, cloud);
  EXPECT_EQ(outcome.measures.components, 1u);
  EXPECT_EQ(outcome.measures.holes, 4u);
  EXPECT_EQ(outcome.measures.eulerCharacteristic, -6);
  ASSERT_GE(outcome.elements.size(), 3u);
  EXPECT_EQ(outcome.elements[1].sign, -1);
  // Some element at depth 2 under the tunnel is negative there: the bar.
  EXPECT_TRUE(std::any_of(outcome.elements.begin(), outcome.elements.end(), [](const itk::BSplineElement & e) {
    return e.depth == 2 && e.parent == 1 && e.sign < 0;
  }));
  EXPECT_LT(outcome.dataToMesh.mean, 0.3 * outcome.unit);
  EXPECT_LT(outcome.dataToMesh.p95, outcome.unit);
}

TEST(BSplineSurfaceApproximation, AJitteredHalvedTorusKeepsItsGenus)
{
  // The paper's third experiment in 3D: half of the points removed, the rest moved by up to 0.3 of the spacing.
  const Cloud   clean = TorusPoints(Vector(1.0, 2.0, 3.0), 11.0, 4.5, 0.7);
  const Cloud   cloud = Perturb(clean, 0.2, 0.5, 17);
  const Outcome outcome =
    Approximate("jittered halved torus", cloud, TorusTruth(Vector(1.0, 2.0, 3.0), 11.0, 4.5), clean);
  EXPECT_EQ(outcome.measures.components, 1u);
  EXPECT_EQ(outcome.measures.holes, 1u);
  EXPECT_LT(outcome.meshToTruth.mean, 0.5 * outcome.unit);
  EXPECT_LT(outcome.meshToTruth.p95, 1.5 * outcome.unit);
}

TEST(BSplineSurfaceApproximation, ADenseUnevenTorusIsApproximatedOnTheScaleOfItsNet)
{
  // The vertices of a mesh, as a T-surface writes them: about half a unit apart, but in pairs a tenth of a unit
  // apart, so the nearest-neighbour spacing is 0.1 while the torus is 56 across. With that spacing as the unit,
  // the fixed 12 x 12 nets could not follow the torus within two tenths and every shortfall became a child: the
  // T-surface of an oblique torus gave 3 objects in 221 s. The unit is now at least the part's extent / 64.
  const Vector                           centre(2.0, -1.0, 3.0);
  Cloud                                  cloud;
  std::mt19937                           random(31);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * Pi);
  for (const auto & p : TorusPoints(centre, 20.0, 8.0, 0.5))
  {
    cloud.push_back(p);
    // The partner: a tenth of a unit away on the torus, along its ring.
    const Vector q = Vector(p[0], p[1], p[2]) - centre;
    const double turn = 0.1 / std::hypot(q[0], q[1]) * (angle(random) < Pi ? 1.0 : -1.0);
    cloud.push_back(MakePoint(centre[0] + q[0] * std::cos(turn) - q[1] * std::sin(turn),
                              centre[1] + q[0] * std::sin(turn) + q[1] * std::cos(turn),
                              p[2]));
  }
  const Outcome outcome = Approximate("dense uneven torus", cloud, TorusTruth(centre, 20.0, 8.0), cloud);
  EXPECT_LT(outcome.spacing, 0.15);
  EXPECT_NEAR(outcome.unit, 56.0 / 64.0, 0.02);
  EXPECT_EQ(outcome.measures.components, 1u);
  EXPECT_EQ(outcome.measures.holes, 1u);
  EXPECT_LE(outcome.elements.size(), 3u);
  EXPECT_LT(outcome.dataToMesh.p95, 0.5 * outcome.unit);
  EXPECT_LT(outcome.meshToTruth.p95, 0.5 * outcome.unit);
}

TEST(BSplineSurfaceApproximation, BadInputIsRefusedWithOneSentence)
{
  auto message = [](Cloud cloud) -> std::string {
    try
    {
      Decomposition decomposition(std::move(cloud), Decomposition::Settings{});
      decomposition.Run();
    }
    catch (const std::runtime_error & error)
    {
      return error.what();
    }
    return "";
  };
  Cloud few = SpherePoints(Vector::Zero(), 1.0, 0.5);
  few.resize(10);
  EXPECT_NE(message(few).find("20 points"), std::string::npos);
  Cloud invalid = SpherePoints(Vector::Zero(), 5.0, 1.0);
  invalid[7][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(invalid).find("NaN"), std::string::npos);
  Cloud plane;
  for (int i = 0; i < 10; ++i)
  {
    for (int j = 0; j < 10; ++j)
    {
      plane.push_back(MakePoint(i, j, 0.5 * i + 0.25 * j));
    }
  }
  EXPECT_NE(message(plane).find("degenerate"), std::string::npos);
}
