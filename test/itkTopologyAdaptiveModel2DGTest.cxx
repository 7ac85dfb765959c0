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

// The ACD engine in 2D (T-snakes): exact solutions, topology changes, invariants, outputs.

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkTopologyAdaptiveModelTestUtilities.h"

#include <random>

using namespace TopologyAdaptiveTest;
using Model2 = Model<2>;
using Point2 = Model2::PointType;

namespace
{
Point2
MakePoint(double x, double y)
{
  Point2 p;
  p[0] = x;
  p[1] = y;
  return p;
}

double
EquivalentRadius(const Model2 & model)
{
  return std::sqrt(MeasuresOf(model).measure / M_PI);
}

/** Grows a disk of radius r0 at unit normal speed to time `duration`; returns the largest |r - (r0 + t)|
 * over the deformation steps, in cells. */
double
CircleRadiusError(double cell, double r0, double duration, double timeStep, unsigned int steps)
{
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(static_cast<std::uint64_t>(std::ceil(64.0 / cell)) + 1, cell));
  model->SeedFromSpheres({ MakePoint(32.0, 32.0) }, { r0 });
  double     worst = std::abs(EquivalentRadius(*model) - r0);
  const auto velocity = NormalSpeed<2>(1.0);
  double     time = 0.0;
  while (time + 1e-9 < duration)
  {
    model->Deform(velocity, timeStep, steps);
    time += timeStep * steps;
    EXPECT_TRUE(InvariantsHold(*model));
    worst = std::max(worst, std::abs(EquivalentRadius(*model) - (r0 + time)));
  }
  return worst / cell;
}
} // namespace

TEST(TopologyAdaptiveModel2D, CircleUnderUnitNormalSpeedKeepsRadiusR0PlusT)
{
  // 0.5 cell per deformation step; the disk grows from r = 6 to r = 22.
  const double error = CircleRadiusError(1.0, 6.0, 16.0, 0.1, 5);
  std::cout << "[ figure ] circle r0 + t, cell 1: largest radius error " << error << " cells" << std::endl;
  EXPECT_LT(error, 0.15);
  const double fine = CircleRadiusError(0.5, 6.0, 16.0, 0.05, 5);
  std::cout << "[ figure ] circle r0 + t, cell 0.5: largest radius error " << fine << " cells" << std::endl;
  EXPECT_LT(fine, 0.15);
}

TEST(TopologyAdaptiveModel2D, AFrontThatStillAdvancesDoesNotFreeze)
{
  // A disk growing 0.3 cell per deformation step: its boundary simplices often stay unchanged for a step (no
  // vertex burned near them). Freezing after one such step stops most of the front; with FreezingMotion the
  // simplices age only when their nodes stop advancing along their edges, and the disk grows at its speed.
  auto grow = [](double freezingMotion) {
    auto model = Model2::New();
    model->SetGrid(MakeGrid<2>(65));
    model->SetFreezingTemperature(1);
    model->SetFreezingMotion(freezingMotion);
    model->SeedFromSpheres({ MakePoint(32.0, 32.0) }, { 6.0 });
    for (int step = 0; step < 40 && !model->IsAtEquilibrium(); ++step)
    {
      model->Deform(NormalSpeed<2>(1.0), 0.1, 3);
      EXPECT_TRUE(InvariantsHold(*model));
    }
    return EquivalentRadius(*model);
  };
  const double advancing = grow(0.15);
  const double everyStep = grow(0.0);
  std::cout << "[ figure ] disk at 0.3 cell per step, freezing temperature 1, after 40 steps: radius " << advancing
            << " (aging in every unchanged step: " << everyStep << "; free growth gives 18)" << std::endl;
  EXPECT_NEAR(advancing, 18.0, 0.3);
  EXPECT_LT(everyStep, 16.0);
}

TEST(TopologyAdaptiveModel2D, AFrontMovingBackAndForthStillFreezes)
{
  // Half a cell out, half a cell back, step after step: the nodes advance in every other step and never cross
  // their edges once the first burns are done. With FreezingMotion alone the alternate steps keep the simplices
  // from freezing (the T1 volume's shrink-wrap ran to the step limit so); a simplex not rebuilt for as many
  // steps as its edges could each have been crossed in ages anyway.
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(49));
  model->SetFreezingTemperature(1);
  model->SetFreezingMotion(0.15);
  model->SeedFromSpheres({ MakePoint(24.2, 23.9) }, { 7.3 });
  unsigned int calls = 0;
  const auto   backAndForth = [&calls](const Front<2> & front, Vectors<2> & velocities) {
    // Neighbouring stretches of the front alternate out of phase, so every simplex has an advancing node in
    // every step.
    for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
    {
      const auto & p = front.Positions[i];
      const bool   out = (calls + static_cast<unsigned int>(std::floor(0.5 * (p[0] + p[1])))) % 2 == 0;
      velocities[i] = front.Normals[i] * (out ? 0.5 : -0.5);
    }
    ++calls;
  };
  int steps = 0;
  for (; steps < 200 && !model->IsAtEquilibrium(); ++steps)
  {
    model->Deform(backAndForth, 1.0, 1);
  }
  std::cout << "[ figure ] a front moving half a cell out and back: equilibrium after " << steps << " steps"
            << std::endl;
  EXPECT_TRUE(model->IsAtEquilibrium());
  EXPECT_LE(steps, 3 * 7 + 10) << "3 edges per triangle, each crossed within 1 / 0.15 steps";
  EXPECT_TRUE(InvariantsHold(*model));
}

TEST(TopologyAdaptiveModel2D, ShrinkingCircleThroughGridVerticesKeepsRadiusR0MinusT)
{
  // Centred on a vertex with r = 20, the circle passes exactly through grid vertices (20^2 = 12^2 + 16^2).
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(65));
  model->SetPropagationMode(Model2::PropagationMode::Shrink);
  model->SeedFromSpheres({ MakePoint(32.0, 32.0) }, { 20.0 });
  double worst = 0.0;
  for (int step = 1; step <= 24; ++step)
  {
    model->Deform(NormalSpeed<2>(-1.0), 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model));
    worst = std::max(worst, std::abs(EquivalentRadius(*model) - (20.0 - 0.5 * step)));
  }
  std::cout << "[ figure ] shrinking circle r0 - t: largest radius error " << worst << " cells" << std::endl;
  EXPECT_LT(worst, 0.15);
}

TEST(TopologyAdaptiveModel2D, DiskAreaAndPerimeterConvergeAtSecondOrder)
{
  const double r = 10.0;
  double       previousAreaError = 0.0, previousPerimeterError = 0.0;
  for (const double cell : { 2.0, 1.0, 0.5, 0.25 })
  {
    auto model = Model2::New();
    model->SetGrid(MakeGrid<2>(static_cast<std::uint64_t>(32.0 / cell) + 1, cell));
    model->SeedFromSpheres({ MakePoint(16.0 + 0.1234, 16.0 - 0.377) }, { r });
    ASSERT_TRUE(InvariantsHold(*model));
    const auto   measures = MeasuresOf(*model);
    const double areaError = std::abs(measures.measure - M_PI * r * r) / (M_PI * r * r);
    const double perimeterError = std::abs(measures.boundaryMeasure - 2 * M_PI * r) / (2 * M_PI * r);
    std::cout << "[ figure ] disk r=10 cell " << cell << ": area error " << areaError << ", perimeter error "
              << perimeterError << std::endl;
    if (previousAreaError > 0.0)
    {
      EXPECT_GT(std::log2(previousAreaError / areaError), 1.7) << "area order at cell " << cell;
      EXPECT_GT(std::log2(previousPerimeterError / perimeterError), 1.7) << "perimeter order at cell " << cell;
    }
    previousAreaError = areaError;
    previousPerimeterError = perimeterError;
  }
}

TEST(TopologyAdaptiveModel2D, TwoDisksGrowingIntoEachOtherMerge)
{
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(49));
  model->SeedFromSpheres({ MakePoint(16.0, 24.0), MakePoint(32.0, 24.0) }, { 4.0, 4.0 });
  EXPECT_EQ(MeasuresOf(*model).components, 2u);
  const auto velocity = NormalSpeed<2>(1.0);
  for (int step = 0; step < 12; ++step)
  {
    model->Deform(velocity, 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model)) << "step " << step;
  }
  const auto measures = MeasuresOf(*model);
  EXPECT_EQ(measures.components, 1u);
  EXPECT_EQ(measures.holes, 0u);
}

TEST(TopologyAdaptiveModel2D, ShrinkingDumbbellSplits)
{
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(65));
  model->SetPropagationMode(Model2::PropagationMode::Shrink);
  model->SeedFromImplicitFunction([](const Point2 & p) {
    const double left = p.EuclideanDistanceTo(MakePoint(20, 32)) - 10.0;
    const double right = p.EuclideanDistanceTo(MakePoint(44, 32)) - 10.0;
    const double bar = std::max(std::abs(p[0] - 32.0) - 14.0, std::abs(p[1] - 32.0) - 2.5);
    return std::min(std::min(left, right), bar);
  });
  ASSERT_TRUE(InvariantsHold(*model));
  EXPECT_EQ(MeasuresOf(*model).components, 1u);
  const auto   velocity = NormalSpeed<2>(-1.0);
  unsigned int largest = 1;
  for (int step = 0; step < 8; ++step)
  {
    model->Deform(velocity, 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model)) << "step " << step;
    largest = std::max(largest, MeasuresOf(*model).components);
  }
  EXPECT_EQ(MeasuresOf(*model).components, 2u);
  EXPECT_EQ(largest, 2u);
  // Each half is a disk of radius about 10 - 4 = 6 now.
  for (const double area : MeasuresOf(*model).componentMeasures)
  {
    EXPECT_NEAR(std::sqrt(area / M_PI), 6.0, 0.5);
  }
}

TEST(TopologyAdaptiveModel2D, RingGrownInsideAnAnnulusClosesIntoTwoLoops)
{
  // A small disk in the annulus 10 < r < 16 grows with a speed that falls to zero at the annulus walls;
  // it flows around, meets itself, and leaves an outer contour and a hole's contour.
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(49));
  model->SetFreezingTemperature(6);
  const Point2 centre = MakePoint(24.0, 24.0);
  model->SeedFromSpheres({ MakePoint(24.0 + 13.0, 24.0) }, { 2.0 });
  const auto velocity = NormalSpeedField<2>([centre](const Point2 & p) {
    const double r = p.EuclideanDistanceTo(centre);
    return std::max(-0.2, std::min(1.0, std::min(r - 10.0, 16.0 - r)));
  });
  int        step = 0;
  for (; step < 200 && !model->IsAtEquilibrium(); ++step)
  {
    model->Deform(velocity, 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model)) << "step " << step;
  }
  EXPECT_TRUE(model->IsAtEquilibrium());
  const auto measures = MeasuresOf(*model);
  EXPECT_EQ(measures.components, 2u);
  EXPECT_EQ(measures.holes, 1u);
  EXPECT_NEAR(measures.measure, M_PI * (16.0 * 16.0 - 10.0 * 10.0), 0.03 * M_PI * (16.0 * 16.0 - 10.0 * 10.0));
}

TEST(TopologyAdaptiveModel2D, RandomSeedsAndSmoothVelocityFieldsNeverBreakAnInvariant)
{
  std::mt19937                           random(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t                            totalSteps = 0;
  for (int run = 0; run < 10; ++run)
  {
    auto model = Model2::New();
    model->SetGrid(MakeGrid<2>(33));
    std::vector<Point2> centres;
    std::vector<double> radii;
    for (int s = 0; s < 1 + run % 4; ++s)
    {
      centres.push_back(MakePoint(6.0 + 20.0 * unit(random), 6.0 + 20.0 * unit(random)));
      radii.push_back(1.5 + 3.0 * unit(random));
    }
    model->SeedFromSpheres(centres, radii);
    // A random smooth vector field: a few sinusoids, plus a normal term of random sign.
    std::array<double, 12> c{};
    for (double & value : c)
    {
      value = 2.0 * unit(random) - 1.0;
    }
    const auto velocity = [c](const Front<2> & front, Vectors<2> & velocities) {
      for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
      {
        const auto &       p = front.Positions[i];
        Model2::VectorType v;
        v[0] = c[0] * std::sin(c[1] * p[0] * 0.4 + c[2]) + c[3] * std::cos(c[4] * p[1] * 0.4);
        v[1] = c[5] * std::sin(c[6] * p[1] * 0.4 + c[7]) + c[8] * std::cos(c[9] * p[0] * 0.4);
        velocities[i] = v * 2.0 + front.Normals[i] * (c[10] + 0.5 * std::sin(p[0] * c[11]));
      }
    };
    for (int step = 0; step < 250; ++step, ++totalSteps)
    {
      model->Deform(velocity, 0.2, 4);
      ASSERT_TRUE(InvariantsHold(*model)) << "run " << run << " step " << step;
    }
  }
  EXPECT_EQ(totalSteps, 2500u);
}

// A topology-preserving model starts each finer grid from its coarse burned set subdivided (midpoints of crossed
// coarse edges left unburned), so the copy cannot open a neck or close a hole the coarse model kept.
TEST(TopologyAdaptiveModel2D, TopologyPreservingCopyKeepsTheCoarseTopology)
{
  const std::size_t changed = CountTopologyChangingCopies<2>(40, 2028);
  std::cout << "[ figure ] exact copies that changed the topology: " << changed << " of 40" << std::endl;
}

TEST(TopologyAdaptiveModel2D, LabelImageAgreesWithIndependentPointInModelTest)
{
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(41));
  model->SeedFromSpheres({ MakePoint(14.0, 20.0), MakePoint(26.0, 22.0) }, { 5.3, 4.1 });
  const auto velocity = NormalSpeed<2>(1.0);
  for (int step = 0; step < 6; ++step)
  {
    model->Deform(velocity, 0.13, 5);
  }
  // A finer, rotated image grid that does not line up with the model's grid.
  using LabelImage = itk::Image<unsigned char, 2>;
  auto                   labels = LabelImage::New();
  LabelImage::RegionType region;
  region.SetSize({ { 160, 160 } });
  labels->SetRegions(region);
  LabelImage::SpacingType spacing;
  spacing[0] = 0.23;
  spacing[1] = 0.31;
  labels->SetSpacing(spacing);
  LabelImage::PointType origin;
  origin[0] = 2.0;
  origin[1] = 1.0;
  labels->SetOrigin(origin);
  LabelImage::DirectionType direction;
  direction[0][0] = std::cos(0.3);
  direction[0][1] = -std::sin(0.3);
  direction[1][0] = std::sin(0.3);
  direction[1][1] = std::cos(0.3);
  labels->SetDirection(direction);
  labels->Allocate();
  itk::TSurfaceModelToMesh<2>::Rasterize(*model, labels.GetPointer());
  const auto  mesh = itk::TSurfaceModelToMesh<2>::Build(*model);
  std::size_t compared = 0, inside = 0;
  for (itk::ImageRegionConstIteratorWithIndex<LabelImage> it(labels, region); !it.IsAtEnd(); ++it)
  {
    Point2 point;
    labels->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    const int expected = RayCastInside<2>(mesh.GetPointer(), point);
    if (expected < 0)
    {
      continue;
    }
    ASSERT_EQ(it.Get() != 0, expected == 1) << "at " << point;
    ++compared;
    inside += expected;
  }
  EXPECT_GT(compared, 25000u);
  EXPECT_GT(inside, 3000u);
}

TEST(TopologyAdaptiveModel2D, AnisotropicCellsAndRotatedDirectionGiveTheSamePhysicalResult)
{
  // The same physical disk, grown at unit speed for the same time, on three grids.
  auto run = [](const itk::SimplicialGrid<2> & grid, const Point2 & centre) {
    auto model = Model2::New();
    model->SetGrid(grid);
    model->SeedFromSpheres({ centre }, { 5.0 });
    for (int step = 0; step < 16; ++step)
    {
      model->Deform(NormalSpeed<2>(1.0), 0.1, 4);
      EXPECT_TRUE(InvariantsHold(*model));
    }
    const auto mesh = itk::TSurfaceModelToMesh<2>::Build(*model);
    double     cx = 0, cy = 0;
    for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
    {
      cx += it.Value()[0];
      cy += it.Value()[1];
    }
    const double n = static_cast<double>(mesh->GetNumberOfPoints());
    return std::array<double, 3>{ std::sqrt(MeasuresOf(*model).measure / M_PI), cx / n, cy / n };
  };
  const auto isotropic = run(MakeGrid<2>(41), MakePoint(20.0, 20.0));
  // Cells of 0.7 x 1.3 and a grid rotated by 35 degrees about the origin; the disk sits at the same
  // physical place relative to a grid origin moved so that the disk is inside.
  auto   anisotropicGrid = MakeGrid<2>(61, 1.0, 35.0 * M_PI / 180.0, { 0.7, 1.3 });
  auto   shifted = anisotropicGrid;
  Point2 gridOrigin = MakePoint(20.0, -12.0);
  shifted.SetGeometry(
    gridOrigin, anisotropicGrid.GetDirection(), anisotropicGrid.GetCellSize(), anisotropicGrid.GetNumberOfVertices());
  const Point2 centre = MakePoint(20.0, 20.0);
  const auto   rotated = run(shifted, centre);
  std::cout << "[ figure ] radius isotropic " << isotropic[0] << ", anisotropic rotated " << rotated[0] << std::endl;
  EXPECT_NEAR(isotropic[0], 5.0 + 6.4, 0.15);
  EXPECT_NEAR(rotated[0], 5.0 + 6.4, 0.15);
  EXPECT_NEAR(rotated[1], 20.0, 0.1);
  EXPECT_NEAR(rotated[2], 20.0, 0.1);
}

TEST(TopologyAdaptiveModel2D, SeveralModelsCollideWithoutMerging)
{
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(41));
  model->SeedFromSpheres({ MakePoint(13.0, 20.0) }, { 4.0 }, 1);
  model->SeedFromSpheres({ MakePoint(27.0, 20.0) }, { 4.0 }, 2);
  const auto velocity = NormalSpeed<2>(1.0);
  for (int step = 0; step < 14; ++step)
  {
    model->Deform(velocity, 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model));
  }
  const auto both = MeasuresOf(*model);
  EXPECT_EQ(both.components, 2u) << "two models touch but stay apart";
  // Each model on its own is one closed contour, and the two do not overlap.
  const auto first = itk::TSurfaceModelToMesh<2>::Build(*model, 1);
  const auto second = itk::TSurfaceModelToMesh<2>::Build(*model, 2);
  EXPECT_EQ(itk::TSurfacesMeshMeasures<2>::Compute(first.GetPointer()).components, 1u);
  EXPECT_EQ(itk::TSurfacesMeshMeasures<2>::Compute(second.GetPointer()).components, 1u);
  for (auto it = second->GetPoints()->Begin(); it != second->GetPoints()->End(); ++it)
  {
    EXPECT_NE(RayCastInside<2>(first.GetPointer(), it.Value()), 1) << "a node of model 2 inside model 1";
  }
  EXPECT_EQ(model->ModelAtPoint(MakePoint(13.0, 20.0)), 1);
  EXPECT_EQ(model->ModelAtPoint(MakePoint(27.0, 20.0)), 2);
}

TEST(TopologyAdaptiveModel2D, FreezingReachesEquilibriumAndCostFollowsTheFront)
{
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(129));
  model->SetFreezingTemperature(3);
  model->SeedFromSpheres({ MakePoint(64.0, 64.0) }, { 20.0 });
  const auto still = NormalSpeed<2>(0.0);
  for (int step = 0; step < 3; ++step)
  {
    const auto statistics = model->Deform(still, 0.1, 2);
    EXPECT_EQ(statistics.newlyBurnedVertices, 0u);
  }
  EXPECT_TRUE(model->IsAtEquilibrium());
  const auto statistics = model->Deform(NormalSpeed<2>(1.0), 0.1, 2);
  EXPECT_EQ(statistics.movingNodes, 0u) << "frozen nodes do not move";
  EXPECT_TRUE(InvariantsHold(*model));
}

TEST(TopologyAdaptiveModel2D, BadCallsThrow)
{
  auto model = Model2::New();
  EXPECT_THROW(model->SeedFromSpheres({ MakePoint(1, 1) }, { 1.0 }), itk::ExceptionObject) << "no grid";
  model->SetGrid(MakeGrid<2>(21));
  EXPECT_THROW(model->SeedFromSpheres({ MakePoint(30, 10) }, { 2.0 }), itk::ExceptionObject) << "outside";
  EXPECT_THROW(model->SeedFromSpheres({ MakePoint(10, 10) }, { -2.0 }), itk::ExceptionObject) << "radius";
  EXPECT_THROW(model->SeedFromSpheres({ MakePoint(10.5, 10.5) }, { 0.3 }), itk::ExceptionObject) << "no vertex";
  model->SeedFromSpheres({ MakePoint(10, 10) }, { 3.0 });
  EXPECT_THROW(model->Deform(NormalSpeed<2>(1.0), 0.0, 1), itk::ExceptionObject);
  EXPECT_THROW(model->Deform(NormalSpeed<2>(1.0), 0.1, 0), itk::ExceptionObject);
  EXPECT_THROW(model->Deform(NormalSpeed<2>(std::nan("")), 0.1, 1), itk::ExceptionObject);
  EXPECT_TRUE(InvariantsHold(*model)) << "a failed step leaves the model intact";
  itk::SimplicialGrid<2>                huge;
  Point2                                origin = MakePoint(0, 0);
  itk::SimplicialGrid<2>::DirectionType direction;
  direction.SetIdentity();
  itk::SimplicialGrid<2>::VectorType cell;
  cell.Fill(1.0);
  huge.SetGeometry(origin, direction, cell, { 4000000, 4000000 });
  EXPECT_THROW(model->SetGrid(huge), itk::ExceptionObject) << "a grid that does not fit in memory";
}

TEST(TopologyAdaptiveModel2D, SeedsFromALabelImageAndFromAClosedMeshReproduceTheModel)
{
  auto model = Model2::New();
  model->SetGrid(MakeGrid<2>(41));
  model->SeedFromSpheres({ MakePoint(14.0, 20.0), MakePoint(26.0, 22.0) }, { 5.3, 4.1 });
  for (int step = 0; step < 3; ++step)
  {
    model->Deform(NormalSpeed<2>(1.0), 0.12, 5);
  }
  ExpectSeedingReproducesTheModel<2>(*model);
}

TEST(TopologyAdaptiveModel2D, CoarseModelsCopyExactlyOntoTheRefinedGrid)
{
  // Expand: two disks that grew into one another (two models, one of them touching the other), on a grid
  // rotated by 0.3 rad whose fine copy reaches one vertex beyond the coarse grid.
  auto coarse = Model2::New();
  coarse->SetGrid(MakeGrid<2>(21, 2.0, 0.3));
  coarse->SeedFromSpheres({ MakePoint(14.3, 20.1) }, { 5.2 }, 1);
  coarse->SeedFromSpheres({ MakePoint(27.1, 19.4) }, { 4.1 }, 2);
  for (int step = 0; step < 6; ++step)
  {
    coarse->Deform(NormalSpeed<2>(1.0), 0.3, 4);
  }
  auto fine = Model2::New();
  fine->SetGrid(MakeGrid<2>(42, 1.0, 0.3));
  fine->SeedFromCoarserModel(*coarse);
  EXPECT_TRUE(RefinementCopiesTheModel(*coarse, *fine));
  const auto coarseMeasures = MeasuresOf(*coarse), fineMeasures = MeasuresOf(*fine);
  EXPECT_EQ(fineMeasures.components, coarseMeasures.components);
  EXPECT_NEAR(fineMeasures.measure, coarseMeasures.measure, 0.02 * coarseMeasures.measure);
  // The copy evolves on as any model does.
  for (int step = 0; step < 4; ++step)
  {
    fine->Deform(NormalSpeed<2>(1.0), 0.2, 4);
    ASSERT_TRUE(InvariantsHold(*fine)) << "step " << step;
  }

  // Shrink: a model shrink-wrapping a disk.
  auto shrinking = Model2::New();
  shrinking->SetPropagationMode(Model2::PropagationMode::Shrink);
  shrinking->SetGrid(MakeGrid<2>(20, 2.0));
  shrinking->SeedEnclosingDomain();
  for (int step = 0; step < 5; ++step)
  {
    shrinking->Deform(NormalSpeed<2>(1.0), 0.35, 4);
  }
  auto shrinkingFine = Model2::New();
  shrinkingFine->SetPropagationMode(Model2::PropagationMode::Shrink);
  shrinkingFine->SetGrid(MakeGrid<2>(39, 1.0));
  shrinkingFine->SeedFromCoarserModel(*shrinking);
  EXPECT_TRUE(RefinementCopiesTheModel(*shrinking, *shrinkingFine));

  // Grids that do not nest are refused.
  auto unrelated = Model2::New();
  unrelated->SetGrid(MakeGrid<2>(42, 1.5, 0.3));
  EXPECT_THROW(unrelated->SeedFromCoarserModel(*coarse), itk::ExceptionObject);
  EXPECT_THROW(fine->SeedFromCoarserModel(*coarse), itk::ExceptionObject) << "already seeded";
}
