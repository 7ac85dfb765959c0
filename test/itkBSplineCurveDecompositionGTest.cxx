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

// The B-snake approximation of 2D point clouds (Liao and Medioni, sections 3 and 5): the curve, the fitter, the
// point-cloud queries and the decomposition into a Boolean tree, on clouds with exact boundaries.

#include "itkBSplineApproximationPointSetToMeshFilter.h"
#include "itkBSplineCurveDecomposition.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkPointCloudClusters.h"
#include "itkPointCloudFromImage.h"
#include "itkTSurfacesMeshMeasures.h"
#include "itkPointCloudPhantoms.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace
{
using PointType = itk::Point<double, 2>;
using Curve = itk::BSplineClosedCurve<2>;
using Fitter = itk::BSplineSnakeFitter<2>;
using Decomposition = itk::BSplineCurveDecomposition<2>;
using Phantoms = itk::PointCloudPhantoms;

double
Percentile(std::vector<double> values, double fraction)
{
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1))];
}

/** Distances both ways between the result and the truth's boundary: result samples to the truth, and truth samples
 * to the nearest result sample. */
struct TruthDistances
{
  double resultToTruth95{ 0.0 };
  double resultToTruthMaximum{ 0.0 };
  double truthToResult95{ 0.0 };
  double truthToResultMaximum{ 0.0 };
};

TruthDistances
MeasureAgainstTruth(const Decomposition & decomposition, const Phantoms::Scene & scene)
{
  std::vector<PointType> samples;
  for (const auto & contour : decomposition.GetContours())
  {
    const auto points = contour.Sample(contour.SampleParameters(0.25));
    samples.insert(samples.end(), points.begin(), points.end());
  }
  std::vector<double> forward;
  for (const auto & sample : samples)
  {
    forward.push_back(Phantoms::DistanceToBoundary(scene, sample));
  }
  const itk::PointCloudNeighbourhood<2> result(samples, 1.0);
  std::vector<double>                   backward;
  for (const auto & truth : Phantoms::Sample(scene, 0.5, 1.0, 0.0, 1))
  {
    double distance = 0.0;
    result.Nearest(truth, distance);
    backward.push_back(distance);
  }
  TruthDistances distances;
  distances.resultToTruth95 = Percentile(forward, 0.95);
  distances.resultToTruthMaximum = Percentile(forward, 1.0);
  distances.truthToResult95 = Percentile(backward, 0.95);
  distances.truthToResultMaximum = Percentile(backward, 1.0);
  return distances;
}

std::vector<PointType>
CircleOfPoints(double cx, double cy, double radius, std::size_t count)
{
  std::vector<PointType> points;
  for (std::size_t k = 0; k < count; ++k)
  {
    const double angle = 6.283185307179586 * static_cast<double>(k) / static_cast<double>(count);
    points.push_back(Phantoms::P(cx + radius * std::cos(angle), cy + radius * std::sin(angle)));
  }
  return points;
}
} // namespace

TEST(BSplineClosedCurve, KnotsAreTheOneFourOneAverageAndTheBasisSumsToOne)
{
  const Curve  curve(CircleOfPoints(0.0, 0.0, 10.0, 7));
  const auto & c = curve.GetControlPoints();
  for (std::size_t i = 0; i < 7; ++i)
  {
    const PointType knot = curve.Evaluate(static_cast<double>(i));
    for (unsigned int axis = 0; axis < 2; ++axis)
    {
      EXPECT_NEAR(knot[axis], (c[(i + 6) % 7][axis] + 4.0 * c[i][axis] + c[(i + 1) % 7][axis]) / 6.0, 1e-12);
    }
  }
  for (double t = 0.0; t < 7.0; t += 0.37)
  {
    const auto stencil = curve.StencilAt(t);
    EXPECT_NEAR(stencil.weights[0] + stencil.weights[1] + stencil.weights[2] + stencil.weights[3], 1.0, 1e-12);
    // The derivative against a central difference.
    const auto derivative = curve.Derivative(t);
    const auto difference = (curve.Evaluate(t + 1e-6) - curve.Evaluate(t - 1e-6)) / 2e-6;
    EXPECT_NEAR(derivative[0], difference[0], 1e-5);
    EXPECT_NEAR(derivative[1], difference[1], 1e-5);
  }
  // Counter-clockwise control points give a positive area, a little less than the control polygon's.
  const double area = curve.SignedArea(0.01);
  EXPECT_GT(area, 0.0);
  EXPECT_LT(area, 0.5 * 7 * 100.0 * std::sin(6.283185307179586 / 7));
}

TEST(PointCloudNeighbourhood, AnswersAsABruteForceSearch)
{
  std::mt19937                           random(7);
  std::uniform_real_distribution<double> coordinate(-50.0, 50.0);
  std::vector<PointType>                 points;
  for (int i = 0; i < 500; ++i)
  {
    points.push_back(Phantoms::P(coordinate(random), coordinate(random)));
  }
  const itk::PointCloudNeighbourhood<2> neighbourhood(points, 3.0);
  for (int q = 0; q < 200; ++q)
  {
    const PointType query = Phantoms::P(2.0 * coordinate(random), 2.0 * coordinate(random));
    double          best = 1e300;
    std::size_t     within = 0;
    for (const auto & point : points)
    {
      best = std::min(best, point.EuclideanDistanceTo(query));
      within += point.EuclideanDistanceTo(query) <= 7.5 ? 1u : 0u;
    }
    double distance = 0.0;
    neighbourhood.Nearest(query, distance);
    EXPECT_DOUBLE_EQ(distance, best);
    std::size_t found = 0;
    neighbourhood.ForEachWithin(query, 7.5, [&found](std::size_t, double) { ++found; });
    EXPECT_EQ(found, within);
  }
}

TEST(PointCloudNeighbourhood, FarQueriesOnSmallBucketsAnswerAsABruteForceSearch)
{
  // A dense curve on buckets of a quarter unit and queries up to 200 units away: past a few rings the occupied
  // buckets are scanned instead of the rings' (mostly empty) ones; the answer must not change.
  std::vector<PointType> points;
  for (int i = 0; i < 2000; ++i)
  {
    const double angle = 6.283185307179586 * i / 2000.0;
    points.push_back(Phantoms::P(10.0 * std::cos(angle), 10.0 * std::sin(angle) * (1.0 + 0.3 * std::cos(angle))));
  }
  const itk::PointCloudNeighbourhood<2>  neighbourhood(points, 0.25);
  std::mt19937                           random(11);
  std::uniform_real_distribution<double> coordinate(-200.0, 200.0);
  for (int q = 0; q < 300; ++q)
  {
    const PointType query = Phantoms::P(coordinate(random), coordinate(random));
    double          best = 1e300;
    for (const auto & point : points)
    {
      best = std::min(best, point.EuclideanDistanceTo(query));
    }
    double            distance = 0.0;
    const std::size_t index = neighbourhood.Nearest(query, distance);
    EXPECT_DOUBLE_EQ(distance, best);
    ASSERT_LT(index, points.size());
    EXPECT_DOUBLE_EQ(points[index].EuclideanDistanceTo(query), best);
  }
}

TEST(PointCloudClusters, ChainsOfNearPointsFormOneCluster)
{
  std::vector<PointType> points;
  for (int i = 0; i < 30; ++i)
  {
    points.push_back(Phantoms::P(i * 0.9, 0.0));          // a chain, links 0.9
    points.push_back(Phantoms::P(i * 0.9, 10.0 + i % 2)); // another, 10 away
  }
  points.push_back(Phantoms::P(100.0, 100.0)); // alone
  const auto clusters = itk::PointCloudClusters<2>::Find(points, 1.5);
  ASSERT_EQ(clusters.size(), 3u);
  EXPECT_EQ(clusters[0].size(), 30u);
  EXPECT_EQ(clusters[1].size(), 30u);
  EXPECT_EQ(clusters[2].size(), 1u);
}

TEST(BSplineSnakeFitter, ACircleOfPointsIsEnclosedWithinATenthOfAUnit)
{
  const auto                            points = CircleOfPoints(5.0, -3.0, 30.0, 190);
  const itk::PointCloudNeighbourhood<2> data(points, 2.0);
  Fitter::Settings                      settings;
  settings.unit = 1.0;
  settings.tolerance = 2.5;
  const Fitter fitter(settings);
  const Curve  initial = Fitter::InitialCurve(points, 32, 2.0, 4.0);
  const Curve  curve = fitter.Fit(initial, data, Fitter::Mode::Enclose);
  for (const double distance : fitter.DistancesToCurve(curve, points))
  {
    EXPECT_LT(distance, 0.1);
  }
  const auto residuals = fitter.FindResiduals(curve, data);
  EXPECT_TRUE(residuals.residualPoints.empty());
  EXPECT_TRUE(residuals.badSpans.empty());
}

namespace
{
void
ExpectTopologyAndDistances(const Phantoms::Scene & scene, double keep, double jitter, double allowed, unsigned int seed)
{
  Decomposition decomposition(Phantoms::Sample(scene, 1.0, keep, jitter, seed), {});
  decomposition.Run();
  EXPECT_EQ(decomposition.GetNumberOfObjects(), scene.objects);
  EXPECT_EQ(decomposition.GetNumberOfHoles(), scene.holes);
  const auto distances = MeasureAgainstTruth(decomposition, scene);
  EXPECT_LE(distances.resultToTruth95, allowed);
  EXPECT_LE(distances.truthToResult95, allowed);
  std::cout << "elements " << decomposition.GetElements().size() << " unit " << decomposition.GetUnit() << " tolerance "
            << decomposition.GetTolerance() << " data->result mean " << decomposition.GetMeanDistance() << " max "
            << decomposition.GetMaximumDistance() << "; result->truth p95 " << distances.resultToTruth95 << " max "
            << distances.resultToTruthMaximum << "; truth->result p95 " << distances.truthToResult95 << " max "
            << distances.truthToResultMaximum << "\n";
  for (const auto & stage : decomposition.GetStageSeconds())
  {
    std::cout << "  " << stage.first << " " << stage.second << " s\n";
  }
}
} // namespace

TEST(BSplineCurveDecomposition, FindsTwoObjectsAndTheHoleOfACombAndAFrame)
{
  ExpectTopologyAndDistances(Phantoms::CombAndFrame(), 1.0, 0.0, 1.0, 1);
}

TEST(BSplineCurveDecomposition, FindsTwoConcaveShapesWhoseCavitiesFaceEachOther)
{
  ExpectTopologyAndDistances(Phantoms::TwoConcaveShapes(), 1.0, 0.0, 1.0, 2);
}

TEST(BSplineCurveDecomposition, FindsTheHoleOfARing) { ExpectTopologyAndDistances(Phantoms::Ring(), 1.0, 0.0, 1.0, 3); }

TEST(BSplineCurveDecomposition, KeepsTheTopologyWithHalfThePointsAndThreeUnitsOfJitter)
{
  // Fig. 19: the bound is half the jitter plus one.
  ExpectTopologyAndDistances(Phantoms::CombAndFrame(), 0.5, 3.0, 2.5, 4);
  ExpectTopologyAndDistances(Phantoms::TwoConcaveShapes(), 0.5, 3.0, 2.5, 5);
}

TEST(BSplineCurveDecomposition, RefusesCloudsItCannotApproximate)
{
  EXPECT_THROW(Decomposition(CircleOfPoints(0, 0, 5, 6), {}).Run(), std::runtime_error);
  auto withNaN = CircleOfPoints(0, 0, 20, 100);
  withNaN[3][1] = std::nan("");
  EXPECT_THROW(Decomposition(withNaN, {}).Run(), std::runtime_error);
  std::vector<PointType> line;
  for (int i = 0; i < 50; ++i)
  {
    line.push_back(Phantoms::P(i, 2.0));
  }
  EXPECT_THROW(Decomposition(line, {}).Run(), std::runtime_error);
}

TEST(BSplineApproximationPointSetToMeshFilter, GivesClosedCountedLoopsAndTheTreeInAPipeline)
{
  using PointSet = itk::PointSet<float, 2>;
  using Mesh = itk::Mesh<double, 2>;
  using Filter = itk::BSplineApproximationPointSetToMeshFilter<PointSet, Mesh>;
  auto        points = PointSet::New();
  const auto  scene = Phantoms::Ring();
  std::size_t id = 0;
  for (const auto & point : Phantoms::Sample(scene, 1.0, 1.0, 0.0, 9))
  {
    PointSet::PointType p;
    p[0] = static_cast<float>(point[0]);
    p[1] = static_cast<float>(point[1]);
    points->SetPoint(id++, p);
  }
  auto filter = Filter::New();
  filter->SetInput(points);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfObjects(), 1u);
  EXPECT_EQ(filter->GetNumberOfHoles(), 1u);
  EXPECT_LT(filter->GetMaximumDistance(), 0.5);
  const Mesh * mesh = filter->GetOutput();
  ASSERT_GT(mesh->GetNumberOfCells(), 0u);
  // Every point starts one line cell and ends one: closed loops; no segment longer than half a unit.
  std::vector<int> starts(mesh->GetNumberOfPoints(), 0), ends(mesh->GetNumberOfPoints(), 0);
  for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
  {
    const auto * ids = cell.Value()->GetPointIds();
    ++starts[ids[0]];
    ++ends[ids[1]];
    EXPECT_LE(mesh->GetPoint(ids[0]).EuclideanDistanceTo(mesh->GetPoint(ids[1])), 0.5 + 1e-9);
  }
  for (std::size_t i = 0; i < starts.size(); ++i)
  {
    EXPECT_EQ(starts[i], 1);
    EXPECT_EQ(ends[i], 1);
  }
  const auto & elements = filter->GetElementTree()->GetElements();
  ASSERT_EQ(elements.size(), 2u);
  EXPECT_EQ(elements[0].parent, -1);
  EXPECT_EQ(elements[1].parent, 0);
  EXPECT_EQ(elements[1].sign, -1);
  // Too few points: an ITK exception, no crash.
  auto few = PointSet::New();
  for (unsigned int i = 0; i < 5; ++i)
  {
    PointSet::PointType p;
    p[0] = static_cast<float>(i);
    p[1] = static_cast<float>(i * i);
    few->SetPoint(i, p);
  }
  filter->SetInput(few);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}

TEST(PointCloudFromImage, TheBoundaryOfAnAnnulusInPhysicalSpaceGivesItsObjectAndHole)
{
  // An annulus (radii 30 and 12) on a grid with anisotropic spacing, a rotated direction and an offset origin.
  using Image = itk::Image<unsigned char, 2>;
  auto               image = Image::New();
  Image::SpacingType spacing;
  spacing[0] = 0.8;
  spacing[1] = 1.1;
  Image::DirectionType direction;
  const double         angle = 0.3;
  direction(0, 0) = std::cos(angle);
  direction(0, 1) = -std::sin(angle);
  direction(1, 0) = std::sin(angle);
  direction(1, 1) = std::cos(angle);
  image->SetRegions(Image::SizeType{ { 100, 80 } });
  image->SetSpacing(spacing);
  image->SetDirection(direction);
  image->SetOrigin(Phantoms::P(-10.0, 5.0));
  image->Allocate();
  PointType centre;
  image->TransformContinuousIndexToPhysicalPoint(
    itk::ContinuousIndex<double, 2>(std::array<double, 2>{ 50.0, 40.0 }.data()), centre);
  for (itk::ImageRegionIteratorWithIndex<Image> pixel(image, image->GetBufferedRegion()); !pixel.IsAtEnd(); ++pixel)
  {
    PointType point;
    image->TransformIndexToPhysicalPoint(pixel.GetIndex(), point);
    const double r = point.EuclideanDistanceTo(centre);
    pixel.Set(r <= 30.0 && r >= 12.0 ? 1 : 0);
  }
  const auto points = itk::PointCloudFromImage<Image>::NonzeroBoundary(image);
  for (const auto & point : points)
  {
    const double r = point.EuclideanDistanceTo(centre);
    // Half a pixel diagonal at most from the true circles.
    EXPECT_LT(std::min(std::abs(r - 30.0), std::abs(r - 12.0)), 0.5 * std::hypot(0.8, 1.1) + 1e-9);
  }
  Decomposition decomposition(points, {});
  decomposition.Run();
  EXPECT_EQ(decomposition.GetNumberOfObjects(), 1u);
  EXPECT_EQ(decomposition.GetNumberOfHoles(), 1u);
  EXPECT_LT(decomposition.GetMeanDistance(), 0.5);
}

TEST(BSplineApproximationPointSetToMeshFilter, GivesAClosedOutwardSurfaceOfTheRightGenusIn3D)
{
  // A torus (radii 12 and 5) sampled about a unit apart.
  using PointSet = itk::PointSet<double, 3>;
  using Mesh = itk::Mesh<double, 3>;
  using Filter = itk::BSplineApproximationPointSetToMeshFilter<PointSet, Mesh>;
  auto        points = PointSet::New();
  std::size_t id = 0;
  for (int i = 0; i < 75; ++i)
  {
    for (int j = 0; j < 31; ++j)
    {
      const double        u = 6.283185307179586 * i / 75.0;
      const double        v = 6.283185307179586 * j / 31.0;
      PointSet::PointType p;
      p[0] = (12.0 + 5.0 * std::cos(v)) * std::cos(u);
      p[1] = (12.0 + 5.0 * std::cos(v)) * std::sin(u);
      p[2] = 5.0 * std::sin(v);
      points->SetPoint(id++, p);
    }
  }
  auto filter = Filter::New();
  filter->SetInput(points);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfObjects(), 1u);
  EXPECT_EQ(filter->GetNumberOfHoles(), 1u); // the genus
  EXPECT_LT(filter->GetMaximumDistance(), 1.0);
  const auto measures = itk::TSurfacesMeshMeasures<3>::Compute(filter->GetOutput());
  EXPECT_TRUE(measures.closed);
  EXPECT_TRUE(measures.oriented);
  EXPECT_GT(measures.measure, 0.0); // outward: positive enclosed volume
  EXPECT_NEAR(measures.measure, 2.0 * 3.141592653589793 * 3.141592653589793 * 12.0 * 25.0, 0.05 * 5921.8);
  EXPECT_GE(filter->GetElementTree()->GetElements().size(), 2u);
}
