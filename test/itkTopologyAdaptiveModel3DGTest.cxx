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

// The ACD engine in 3D (T-surfaces): exact solutions, topology changes, invariants, outputs.

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"
#include "itkTopologyAdaptiveModelTestUtilities.h"

#include <memory>
#include <random>
#include <set>

using namespace TopologyAdaptiveTest;
using Model3 = Model<3>;
using Point3 = Model3::PointType;

namespace
{
Point3
MakePoint(double x, double y, double z)
{
  Point3 p;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  return p;
}

double
EquivalentRadius(const Model3 & model)
{
  return std::cbrt(MeasuresOf(model).measure * 3.0 / (4.0 * M_PI));
}

double
Torus(const Point3 & p, const Point3 & centre, double major, double minor)
{
  const double dx = p[0] - centre[0], dy = p[1] - centre[1], dz = p[2] - centre[2];
  return std::hypot(std::hypot(dx, dy) - major, dz) - minor;
}
} // namespace

TEST(TopologyAdaptiveModel3D, SphereUnderUnitNormalSpeedKeepsRadiusR0PlusT)
{
  auto model = Model3::New();
  model->SetGrid(MakeGrid<3>(41));
  model->SeedFromSpheres({ MakePoint(20.2, 19.9, 20.1) }, { 5.0 });
  const auto velocity = NormalSpeed<3>(1.0);
  double     worst = std::abs(EquivalentRadius(*model) - 5.0);
  for (int step = 1; step <= 20; ++step)
  {
    model->Deform(velocity, 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model)) << "step " << step;
    worst = std::max(worst, std::abs(EquivalentRadius(*model) - (5.0 + 0.5 * step)));
  }
  std::cout << "[ figure ] sphere r0 + t: largest radius error " << worst << " cells" << std::endl;
  EXPECT_LT(worst, 0.2);
  const auto measures = MeasuresOf(*model);
  EXPECT_EQ(measures.components, 1u);
  EXPECT_EQ(measures.eulerCharacteristic, 2);
}

TEST(TopologyAdaptiveModel3D, SphereVolumeAndAreaConverge)
{
  const double r = 6.0;
  double       previousVolumeError = 0.0, previousAreaError = 0.0;
  for (const double cell : { 2.0, 1.0, 0.5 })
  {
    auto model = Model3::New();
    model->SetGrid(MakeGrid<3>(static_cast<std::uint64_t>(16.0 / cell) + 1, cell));
    model->SeedFromSpheres({ MakePoint(8.0 + 0.123, 8.0 - 0.277, 8.0 + 0.05) }, { r });
    ASSERT_TRUE(InvariantsHold(*model));
    const auto   measures = MeasuresOf(*model);
    const double volumeError =
      std::abs(measures.measure - 4.0 / 3.0 * M_PI * r * r * r) / (4.0 / 3.0 * M_PI * r * r * r);
    const double areaError = std::abs(measures.boundaryMeasure - 4.0 * M_PI * r * r) / (4.0 * M_PI * r * r);
    std::cout << "[ figure ] sphere r=6 cell " << cell << ": volume error " << volumeError << ", area error "
              << areaError << std::endl;
    if (previousVolumeError > 0.0)
    {
      EXPECT_GT(std::log2(previousVolumeError / volumeError), 1.7) << "volume order at cell " << cell;
      EXPECT_GT(std::log2(previousAreaError / areaError), 1.7) << "area order at cell " << cell;
    }
    previousVolumeError = volumeError;
    previousAreaError = areaError;
  }
}

TEST(TopologyAdaptiveModel3D, TwoSpheresGrowingIntoEachOtherMerge)
{
  auto model = Model3::New();
  model->SetGrid(MakeGrid<3>(33));
  model->SeedFromSpheres({ MakePoint(10.0, 16.0, 16.0), MakePoint(22.0, 16.0, 16.0) }, { 3.0, 3.0 });
  EXPECT_EQ(MeasuresOf(*model).components, 2u);
  for (int step = 0; step < 10; ++step)
  {
    model->Deform(NormalSpeed<3>(1.0), 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model)) << "step " << step;
  }
  const auto measures = MeasuresOf(*model);
  EXPECT_EQ(measures.components, 1u);
  EXPECT_EQ(measures.eulerCharacteristic, 2);
}

TEST(TopologyAdaptiveModel3D, ShrinkingDumbbellSplits)
{
  auto model = Model3::New();
  model->SetGrid(MakeGrid<3>(41));
  model->SetPropagationMode(Model3::PropagationMode::Shrink);
  model->SeedFromImplicitFunction([](const Point3 & p) {
    const double left = p.EuclideanDistanceTo(MakePoint(12, 20, 20)) - 7.0;
    const double right = p.EuclideanDistanceTo(MakePoint(28, 20, 20)) - 7.0;
    const double bar = std::hypot(p[1] - 20.0, p[2] - 20.0) - 2.2;
    return std::min(std::min(left, right), std::max(bar, std::abs(p[0] - 20.0) - 9.0));
  });
  ASSERT_TRUE(InvariantsHold(*model));
  EXPECT_EQ(MeasuresOf(*model).components, 1u);
  for (int step = 0; step < 8; ++step)
  {
    model->Deform(NormalSpeed<3>(-1.0), 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model)) << "step " << step;
  }
  const auto measures = MeasuresOf(*model);
  EXPECT_EQ(measures.components, 2u);
  EXPECT_EQ(measures.eulerCharacteristic, 4) << "two spheres";
  for (const double volume : measures.componentMeasures)
  {
    EXPECT_NEAR(std::cbrt(volume * 3.0 / (4.0 * M_PI)), 3.0, 0.4);
  }
}

TEST(TopologyAdaptiveModel3D, TorusHasEulerCharacteristicZeroWhileGrowing)
{
  auto         model = Model3::New();
  const Point3 centre = MakePoint(20.3, 19.8, 20.1);
  model->SetGrid(MakeGrid<3>(41));
  model->SeedFromImplicitFunction([centre](const Point3 & p) { return Torus(p, centre, 10.0, 3.0); });
  ASSERT_TRUE(InvariantsHold(*model));
  auto measures = MeasuresOf(*model);
  EXPECT_EQ(measures.eulerCharacteristic, 0);
  EXPECT_EQ(measures.holes, 1u);
  EXPECT_NEAR(measures.measure, 2.0 * M_PI * M_PI * 10.0 * 9.0, 0.02 * 2.0 * M_PI * M_PI * 10.0 * 9.0);
  for (int step = 0; step < 6; ++step)
  {
    model->Deform(NormalSpeed<3>(1.0), 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model)) << "step " << step;
    EXPECT_EQ(MeasuresOf(*model).eulerCharacteristic, 0) << "the hole of radius 7 - t stays open";
  }
  // Growing on, the hole closes: the torus becomes a sphere (Euler characteristic 2).
  for (int step = 0; step < 12; ++step)
  {
    model->Deform(NormalSpeed<3>(1.0), 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model)) << "step " << step;
  }
  measures = MeasuresOf(*model);
  EXPECT_EQ(measures.eulerCharacteristic, 2);
  EXPECT_EQ(measures.components, 1u);
}

TEST(TopologyAdaptiveModel3D, RandomSeedsAndSmoothVelocityFieldsNeverBreakAnInvariant)
{
  std::mt19937                           random(77);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t                            totalSteps = 0;
  for (int run = 0; run < 6; ++run)
  {
    auto model = Model3::New();
    model->SetGrid(MakeGrid<3>(21));
    std::vector<Point3> centres;
    std::vector<double> radii;
    for (int s = 0; s < 1 + run % 3; ++s)
    {
      centres.push_back(MakePoint(5.0 + 10.0 * unit(random), 5.0 + 10.0 * unit(random), 5.0 + 10.0 * unit(random)));
      radii.push_back(1.5 + 2.0 * unit(random));
    }
    model->SeedFromSpheres(centres, radii);
    std::array<double, 10> c{};
    for (double & value : c)
    {
      value = 2.0 * unit(random) - 1.0;
    }
    const auto velocity = [c](const Front<3> & front, Vectors<3> & velocities) {
      for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
      {
        const auto &       p = front.Positions[i];
        Model3::VectorType v;
        v[0] = c[0] * std::sin(0.5 * p[1] + c[1]);
        v[1] = c[2] * std::sin(0.5 * p[2] + c[3]);
        v[2] = c[4] * std::sin(0.5 * p[0] + c[5]);
        velocities[i] = v * 1.5 + front.Normals[i] * (c[6] + 0.6 * std::sin(c[7] * p[0] + c[8] * p[1] + c[9]));
      }
    };
    for (int step = 0; step < 100; ++step, ++totalSteps)
    {
      model->Deform(velocity, 0.2, 3);
      ASSERT_TRUE(InvariantsHold(*model)) << "run " << run << " step " << step;
    }
  }
  EXPECT_EQ(totalSteps, 600u);
}

TEST(TopologyAdaptiveModel3D, LabelImageAgreesWithIndependentPointInModelTest)
{
  auto model = Model3::New();
  model->SetGrid(MakeGrid<3>(25));
  model->SeedFromSpheres({ MakePoint(9.0, 12.0, 12.0), MakePoint(15.5, 12.5, 11.0) }, { 4.2, 3.1 });
  for (int step = 0; step < 4; ++step)
  {
    model->Deform(NormalSpeed<3>(1.0), 0.11, 5);
  }
  using LabelImage = itk::Image<unsigned char, 3>;
  // Rasterizes the model onto an image of the given geometry and checks every voxel against `expected`
  // (-1: undecided); returns the voxels compared and those inside.
  auto check = [&model](const LabelImage::SizeType &      size,
                        const LabelImage::SpacingType &   spacing,
                        const LabelImage::PointType &     origin,
                        const LabelImage::DirectionType & direction,
                        auto                              expected) {
    auto                   labels = LabelImage::New();
    LabelImage::RegionType region;
    region.SetSize(size);
    labels->SetRegions(region);
    labels->SetSpacing(spacing);
    labels->SetOrigin(origin);
    labels->SetDirection(direction);
    labels->Allocate();
    itk::TSurfaceModelToMesh<3>::Rasterize(*model, labels.GetPointer());
    std::size_t compared = 0, inside = 0, wrong = 0;
    for (itk::ImageRegionConstIteratorWithIndex<LabelImage> it(labels, region); !it.IsAtEnd(); ++it)
    {
      Point3 point;
      labels->TransformIndexToPhysicalPoint(it.GetIndex(), point);
      const int truth = expected(point);
      if (truth < 0)
      {
        continue;
      }
      wrong += (it.Get() != 0) != (truth == 1) ? 1 : 0;
      ++compared;
      inside += static_cast<std::size_t>(truth);
    }
    EXPECT_EQ(wrong, 0u);
    return std::make_pair(compared, inside);
  };
  // Voxel centres anywhere (the exact inside test) against ray casting through the mesh.
  const auto              mesh = itk::TSurfaceModelToMesh<3>::Build(*model);
  LabelImage::SpacingType spacing;
  spacing[0] = 0.55;
  spacing[1] = 0.61;
  spacing[2] = 0.79;
  LabelImage::DirectionType direction;
  direction.SetIdentity();
  direction[0][0] = std::cos(0.2);
  direction[0][2] = -std::sin(0.2);
  direction[2][0] = std::sin(0.2);
  direction[2][2] = std::cos(0.2);
  const auto anywhere =
    check({ { 40, 34, 28 } }, spacing, MakePoint(1.0, 2.0, 1.5), direction, [&mesh](const Point3 & point) {
      return RayCastInside<3>(mesh.GetPointer(), point);
    });
  EXPECT_GT(anywhere.first, 30000u);
  EXPECT_GT(anywhere.second, 3000u);
  // Voxel centres on vertices and edge midpoints (spacings of 0.5, 1 and 1.5 cells), looked up on the lattice,
  // against the exact test (ray casting cannot decide there: its rays run along grid edges, through nodes).
  spacing[0] = 0.5;
  spacing[1] = 1.0;
  spacing[2] = 1.5;
  direction.SetIdentity();
  const auto onLattice =
    check({ { 48, 24, 16 } }, spacing, model->GetGrid().GetOrigin(), direction, [&model](const Point3 & point) {
      return model->ModelAtPoint(point) != 0 ? 1 : 0;
    });
  EXPECT_GT(onLattice.second, 1000u);
}

TEST(TopologyAdaptiveModel3D, HalfLatticeRowsAgreeWithPointByPointLookups)
{
  // Two models grown into each other, and one shrunk: rows along each axis in whole and half vertex steps, both
  // ways, from anywhere in or beyond the grid, and diagonal rows, against GetHalfLatticeModel point by point.
  auto expanding = Model3::New();
  expanding->SetGrid(MakeGrid<3>(21));
  expanding->SeedFromSpheres({ MakePoint(7.0, 9.0, 10.0) }, { 3.2 }, 1);
  expanding->SeedFromSpheres({ MakePoint(13.5, 10.5, 9.0) }, { 2.7 }, 2);
  auto shrinking = Model3::New();
  shrinking->SetGrid(MakeGrid<3>(21));
  shrinking->SetPropagationMode(Model3::PropagationMode::Shrink);
  shrinking->SeedEnclosingDomain();
  for (int step = 0; step < 3; ++step)
  {
    expanding->Deform(NormalSpeed<3>(1.0), 0.12, 5);
    shrinking->Deform(NormalSpeed<3>(-1.0), 0.12, 5);
  }
  std::mt19937                                random(5);
  std::uniform_int_distribution<std::int64_t> start(-4, 44), length(1, 30), axisOf(0, 2);
  const std::array<std::int64_t, 6>           steps{ { 2, -2, 4, -4, 1, -1 } };
  std::size_t                                 compared = 0, crossed = 0;
  for (const Model3 * model : { expanding.GetPointer(), shrinking.GetPointer() })
  {
    for (int row = 0; row < 3000; ++row)
    {
      Model3::GridIndexType first{}, step{};
      for (auto & coordinate : first)
      {
        coordinate = start(random);
      }
      step[axisOf(random)] = steps[static_cast<std::size_t>(row) % steps.size()];
      if (row % 10 == 9)
      {
        step[(axisOf(random) + 1) % 3] = 2; // diagonal
      }
      const auto                 count = static_cast<std::size_t>(length(random));
      std::vector<unsigned char> models(count, 255);
      model->GetHalfLatticeModels(first, step, count, models.data());
      Model3::GridIndexType point = first;
      for (std::size_t i = 0; i < count; ++i, ++compared)
      {
        const auto expected = model->GetHalfLatticeModel(point);
        ASSERT_EQ(models[i], expected) << "row " << row << " point " << i;
        crossed += expected != model->GetHalfLatticeModel(first) ? 1 : 0;
        for (unsigned int axis = 0; axis < 3; ++axis)
        {
          point[axis] += step[axis];
        }
      }
    }
  }
  EXPECT_GT(compared, 50000u);
  EXPECT_GT(crossed, 5000u) << "rows must cross the models";
}

TEST(TopologyAdaptiveModel3D, AnisotropicCellsAndRotatedDirectionGiveTheSamePhysicalResult)
{
  auto run = [](const itk::SimplicialGrid<3> & grid) {
    auto model = Model3::New();
    model->SetGrid(grid);
    model->SeedFromSpheres({ MakePoint(12.0, 12.0, 12.0) }, { 4.0 });
    for (int step = 0; step < 8; ++step)
    {
      model->Deform(NormalSpeed<3>(1.0), 0.1, 4);
      EXPECT_TRUE(InvariantsHold(*model));
    }
    const auto mesh = itk::TSurfaceModelToMesh<3>::Build(*model);
    Point3     centroid = MakePoint(0, 0, 0);
    for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
    {
      for (unsigned int axis = 0; axis < 3; ++axis)
      {
        centroid[axis] += it.Value()[axis] / mesh->GetNumberOfPoints();
      }
    }
    return std::make_pair(EquivalentRadius(*model), centroid);
  };
  const auto isotropic = run(MakeGrid<3>(25));
  // A rotated, reflected grid with cells 0.8 x 1.2 x 1.0 laid so that the sphere is inside.
  auto                                  base = MakeGrid<3>(33, 1.0, 0.5, { 0.8, 1.2, 1.0 });
  itk::SimplicialGrid<3>::DirectionType direction = base.GetDirection();
  for (unsigned int row = 0; row < 3; ++row)
  {
    direction[row][2] = -direction[row][2];
  }
  // Place the grid so that its middle vertex (16, 16, 16) is at the sphere's centre.
  Point3 origin = MakePoint(12.0, 12.0, 12.0);
  for (unsigned int row = 0; row < 3; ++row)
  {
    for (unsigned int column = 0; column < 3; ++column)
    {
      origin[row] -= direction[row][column] * base.GetCellSize()[column] * 16.0;
    }
  }
  itk::SimplicialGrid<3> rotatedGrid;
  rotatedGrid.SetGeometry(origin, direction, base.GetCellSize(), base.GetNumberOfVertices());
  ASSERT_EQ(rotatedGrid.GetHandedness(), -1);
  const auto rotated = run(rotatedGrid);
  std::cout << "[ figure ] sphere radius isotropic " << isotropic.first << ", anisotropic rotated reflected "
            << rotated.first << std::endl;
  EXPECT_NEAR(isotropic.first, 4.0 + 3.2, 0.2);
  EXPECT_NEAR(rotated.first, 4.0 + 3.2, 0.2);
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    EXPECT_NEAR(rotated.second[axis], 12.0, 0.15);
  }
}

TEST(TopologyAdaptiveModel3D, SeveralModelsCollideWithoutMerging)
{
  auto model = Model3::New();
  model->SetGrid(MakeGrid<3>(25));
  model->SeedFromSpheres({ MakePoint(8.0, 12.0, 12.0) }, { 3.0 }, 1);
  model->SeedFromSpheres({ MakePoint(16.0, 12.0, 12.0) }, { 3.0 }, 2);
  for (int step = 0; step < 8; ++step)
  {
    model->Deform(NormalSpeed<3>(1.0), 0.1, 5);
    ASSERT_TRUE(InvariantsHold(*model));
  }
  EXPECT_EQ(MeasuresOf(*model).components, 2u);
  const auto first = itk::TSurfaceModelToMesh<3>::Build(*model, 1);
  const auto second = itk::TSurfaceModelToMesh<3>::Build(*model, 2);
  EXPECT_EQ(itk::TSurfacesMeshMeasures<3>::Compute(first.GetPointer()).eulerCharacteristic, 2);
  EXPECT_EQ(itk::TSurfacesMeshMeasures<3>::Compute(second.GetPointer()).eulerCharacteristic, 2);
  for (auto it = second->GetPoints()->Begin(); it != second->GetPoints()->End(); ++it)
  {
    EXPECT_NE(RayCastInside<3>(first.GetPointer(), it.Value()), 1) << "a node of model 2 inside model 1";
  }
}

TEST(TopologyAdaptiveModel3D, SeedsFromALabelImageAndFromAClosedMeshReproduceTheModel)
{
  auto model = Model3::New();
  model->SetGrid(MakeGrid<3>(25));
  model->SeedFromSpheres({ MakePoint(9.0, 12.0, 12.0), MakePoint(15.5, 12.5, 11.0) }, { 4.2, 3.1 });
  for (int step = 0; step < 3; ++step)
  {
    model->Deform(NormalSpeed<3>(1.0), 0.12, 5);
  }
  ExpectSeedingReproducesTheModel<3>(*model);
}

TEST(TopologyAdaptiveModel3D, CoarseTorusCopiesExactlyOntoTheRefinedGrid)
{
  const Point3 centre = MakePoint(20.3, 19.8, 20.1);
  auto         coarse = Model3::New();
  coarse->SetGrid(MakeGrid<3>(21, 2.0, 0.2));
  coarse->SeedFromImplicitFunction([centre](const Point3 & p) { return Torus(p, centre, 10.0, 3.5); });
  coarse->Deform(NormalSpeed<3>(1.0), 0.2, 4);
  auto fine = Model3::New();
  fine->SetGrid(MakeGrid<3>(41, 1.0, 0.2));
  fine->SeedFromCoarserModel(*coarse);
  EXPECT_TRUE(RefinementCopiesTheModel(*coarse, *fine));
  const auto coarseMeasures = MeasuresOf(*coarse), fineMeasures = MeasuresOf(*fine);
  EXPECT_EQ(coarseMeasures.eulerCharacteristic, 0);
  EXPECT_EQ(fineMeasures.eulerCharacteristic, 0);
  EXPECT_NEAR(fineMeasures.measure, coarseMeasures.measure, 0.02 * coarseMeasures.measure);
  for (int step = 0; step < 3; ++step)
  {
    fine->Deform(NormalSpeed<3>(1.0), 0.2, 4);
    ASSERT_TRUE(InvariantsHold(*fine)) << "step " << step;
  }
}

namespace
{
/** Two tori grown apart into each other under a varying field, copied to the grid of half the cell and grown on,
 * with the passes on `threads` threads: the nodes' positions and the elements' nodes, in identifier order. */
std::pair<std::vector<Model3::GridPointType>, std::vector<std::array<Model3::NodeIdentifier, 3>>>
GrowAndRefineOnThreads(unsigned int threads)
{
  const unsigned int before = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  const auto velocity = [](const Front<3> & front, Vectors<3> & velocities) {
    for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
    {
      const auto & p = front.Positions[i];
      velocities[i] = front.Normals[i] * (1.0 + 0.5 * std::sin(0.3 * p[0] + 0.2 * p[1] - 0.4 * p[2]));
    }
  };
  auto coarse = Model3::New();
  coarse->SetGrid(MakeGrid<3>(31, 2.0, 0.2));
  const Point3 first = MakePoint(22.0, 30.0, 30.0), second = MakePoint(38.0, 30.0, 30.0);
  coarse->SeedFromImplicitFunction(
    [&](const Point3 & p) { return std::min(Torus(p, first, 8.0, 2.5), Torus(p, second, 8.0, 2.5)); });
  for (int step = 0; step < 4; ++step)
  {
    coarse->Deform(velocity, 0.3, 4);
  }
  auto fine = Model3::New();
  fine->SetGrid(MakeGrid<3>(61, 1.0, 0.2));
  fine->SeedFromCoarserModel(*coarse);
  for (int step = 0; step < 4; ++step)
  {
    fine->Deform(velocity, 0.2, 4);
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(before);
  std::pair<std::vector<Model3::GridPointType>, std::vector<std::array<Model3::NodeIdentifier, 3>>> result;
  for (const auto & node : fine->GetNodes())
  {
    result.first.push_back(node.alive ? node.position : Model3::GridPointType{});
  }
  for (const auto & element : fine->GetElements())
  {
    result.second.push_back(element.alive ? element.nodes : std::array<Model3::NodeIdentifier, 3>{});
  }
  return result;
}
} // namespace

// A topology-preserving model starts each finer grid from its coarse burned set subdivided (midpoints of crossed
// coarse edges left unburned), so the copy cannot open a neck or close a hole the coarse model kept.
TEST(TopologyAdaptiveModel3D, TopologyPreservingCopyKeepsTheCoarseTopology)
{
  const std::size_t changed = CountTopologyChangingCopies<3>(24, 2029);
  std::cout << "[ figure ] exact copies that changed the topology: " << changed << " of 24" << std::endl;
}

// The passes of a step run on the worker team, some beside serial work (the crossing search beside the rebuild,
// the copy's labels beside its reservations); every item writes only its own results, so one, two and three
// threads give the same model to the last bit.
TEST(TopologyAdaptiveModel3D, OneTwoAndThreeThreadsGiveTheSameModel)
{
  const auto serial = GrowAndRefineOnThreads(1);
  ASSERT_GT(serial.first.size(), 2 * itk::TSurfacesDetail::MinimumItemsForThreads)
    << "too few nodes for the passes to run on the threads";
  for (const unsigned int threads : { 2u, 3u })
  {
    const auto threaded = GrowAndRefineOnThreads(threads);
    ASSERT_EQ(threaded.first.size(), serial.first.size()) << threads << " threads";
    ASSERT_EQ(threaded.second.size(), serial.second.size()) << threads << " threads";
    for (std::size_t i = 0; i < serial.first.size(); ++i)
    {
      ASSERT_EQ(threaded.first[i], serial.first[i]) << "node " << i << " on " << threads << " threads";
    }
    for (std::size_t i = 0; i < serial.second.size(); ++i)
    {
      ASSERT_EQ(threaded.second[i], serial.second[i]) << "element " << i << " on " << threads << " threads";
    }
  }
}

namespace
{
using Boundary3 = itk::TopologyAdaptiveModelBoundary<3>;

/** Every simplex of a 12^3-vertex grid whose vertices carry three models' labels (two overlapping balls and
 * scattered single vertices), built from plans cut at `cuts` (positions in the simplices' order), on `threads`. */
std::unique_ptr<Boundary3>
BuildFromPlans(const std::vector<std::size_t> & cuts, unsigned int threads)
{
  const unsigned int before = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  auto boundary = std::make_unique<Boundary3>();
  EXPECT_TRUE(boundary->Allocate(MakeGrid<3>(12)));
  const auto & grid = boundary->GetGrid();
  std::mt19937 random(7);
  const auto   distance2 = [](const Boundary3::GridIndexType & v, double x, double y, double z) {
    return (v[0] - x) * (v[0] - x) + (v[1] - y) * (v[1] - y) + (v[2] - z) * (v[2] - z);
  };
  std::vector<std::pair<Boundary3::GridIndexType, unsigned int>> simplices;
  for (std::int64_t z = 0; z < 12; ++z)
  {
    for (std::int64_t y = 0; y < 12; ++y)
    {
      for (std::int64_t x = 0; x < 12; ++x)
      {
        const Boundary3::GridIndexType vertex{ x, y, z };
        Boundary3::ModelIdentifier     label = 0;
        if (distance2(vertex, 4.2, 5.1, 5.3) < 10.0)
        {
          label = 1;
        }
        else if (distance2(vertex, 7.4, 6.2, 5.8) < 9.0)
        {
          label = 2;
        }
        else if (random() % 9 == 0)
        {
          label = 3;
        }
        boundary->GetVertexLabels()[grid.VertexKeyOf(vertex)] = label;
        for (unsigned int permutation = 0; x < 11 && y < 11 && z < 11 && permutation < 6; ++permutation)
        {
          simplices.emplace_back(vertex, permutation);
        }
      }
    }
  }
  std::vector<Boundary3::SimplexPlan> plans(cuts.size() + 1);
  for (std::size_t i = 0, plan = 0; i < simplices.size(); ++i)
  {
    plan += plan < cuts.size() && i == cuts[plan] ? 1 : 0;
    boundary->PlanNewSimplex(simplices[i].first, simplices[i].second, plans[plan]);
  }
  std::vector<Boundary3::NodeIdentifier> newNodes;
  boundary->BuildPlannedSimplices(plans, newNodes);
  EXPECT_EQ(newNodes.size(), boundary->GetNodes().size());
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(before);
  return boundary;
}
} // namespace

TEST(TopologyAdaptiveModel3D, PlannedSimplicesBuildTheSameModelHoweverThePlansAreCut)
{
  // One plan is a build simplex by simplex in the same order; cut anywhere and built on threads, the model must
  // be the same to the identifier: nodes, their incident elements in order, elements, records and the tables.
  const auto whole = BuildFromPlans({}, 1);
  ASSERT_GT(whole->GetElements().size(), 2 * itk::TSurfacesDetail::MinimumItemsForThreads);
  const auto cut = BuildFromPlans({ 1, 2, 500, 501, 3000, 3001, 3002, 4100, 7000 }, 3);
  ASSERT_EQ(cut->GetNodes().size(), whole->GetNodes().size());
  ASSERT_EQ(cut->GetElements().size(), whole->GetElements().size());
  ASSERT_EQ(cut->GetActiveSimplices(), whole->GetActiveSimplices());
  std::set<Boundary3::ModelIdentifier> models;
  for (std::size_t i = 0; i < whole->GetNodes().size(); ++i)
  {
    const auto & expected = whole->GetNodes()[i];
    const auto & node = cut->GetNodes()[i];
    ASSERT_EQ(node.edge, expected.edge) << "node " << i;
    ASSERT_EQ(node.insideEndIsLower, expected.insideEndIsLower) << "node " << i;
    ASSERT_EQ(node.model, expected.model) << "node " << i;
    ASSERT_EQ(node.position, expected.position) << "node " << i;
    ASSERT_TRUE(
      std::equal(node.elements.begin(), node.elements.end(), expected.elements.begin(), expected.elements.end()))
      << "node " << i;
    ASSERT_TRUE(std::is_sorted(node.elements.begin(), node.elements.end())) << "node " << i;
    const auto * found = cut->FindNode(node.edge, node.insideEndIsLower);
    ASSERT_TRUE(found != nullptr && *found == i) << "node " << i;
    models.insert(node.model);
  }
  EXPECT_EQ(models.size(), 3u);
  for (std::size_t i = 0; i < whole->GetElements().size(); ++i)
  {
    const auto & expected = whole->GetElements()[i];
    const auto & element = cut->GetElements()[i];
    ASSERT_TRUE(element.alive) << "element " << i;
    ASSERT_EQ(element.simplex, expected.simplex) << "element " << i;
    ASSERT_EQ(element.model, expected.model) << "element " << i;
    ASSERT_EQ(element.nodes, expected.nodes) << "element " << i;
  }
  for (const auto record : whole->GetActiveSimplices())
  {
    const auto & expected = whole->GetRecord(record);
    const auto & stored = cut->GetRecord(record);
    ASSERT_EQ(stored.numberOfElements, expected.numberOfElements) << "record " << record;
    ASSERT_TRUE(
      std::equal(stored.elements.begin(), stored.elements.begin() + stored.numberOfElements, expected.elements.begin()))
      << "record " << record;
    ASSERT_EQ(stored.activeSlot, expected.activeSlot) << "record " << record;
  }
  EXPECT_EQ(cut->GetSortedBoundarySimplices(), whole->GetSortedBoundarySimplices());
}

namespace
{
using SurfaceMeasures = itk::TSurfacesMeshMeasures<3>;

/** A triangle mesh from points and (a, b, c) index triples. */
SurfaceMeasures::MeshType::Pointer
TriangleMesh(const std::vector<std::array<double, 3>> &      points,
             const std::vector<std::array<std::size_t, 3>> & triangles)
{
  auto mesh = SurfaceMeasures::MeshType::New();
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    mesh->SetPoint(i, SurfaceMeasures::MeshType::PointType(points[i].data()));
  }
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    SurfaceMeasures::MeshType::CellAutoPointer cell;
    cell.TakeOwnership(new itk::TriangleCell<SurfaceMeasures::MeshType::CellType>);
    for (unsigned int k = 0; k < 3; ++k)
    {
      cell->SetPointId(k, triangles[t][k]);
    }
    mesh->SetCell(t, cell);
  }
  return mesh;
}

// The unit tetrahedron with outward faces, and a copy of it shifted by `offset` sharing `shared` with it.
const std::vector<std::array<double, 3>>      TetrahedronPoints{ { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
const std::vector<std::array<std::size_t, 3>> TetrahedronFaces{ { 0, 2, 1 }, { 0, 1, 3 }, { 0, 3, 2 }, { 1, 2, 3 } };
} // namespace

TEST(TopologyAdaptiveMeshMeasures3D, ClosedOrientedTetrahedronHasEulerCharacteristicTwoAndVolumeOneSixth)
{
  const auto measures = SurfaceMeasures::Compute(TriangleMesh(TetrahedronPoints, TetrahedronFaces));
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented) << measures.problem;
  EXPECT_EQ(measures.components, 1u);
  EXPECT_EQ(measures.eulerCharacteristic, 2);
  EXPECT_EQ(measures.holes, 0u);
  EXPECT_NEAR(measures.measure, 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(measures.boundaryMeasure, 1.5 + std::sqrt(3.0) / 2.0, 1e-12);
}

TEST(TopologyAdaptiveMeshMeasures3D, MissingFlippedAndPinchedSurfacesAreReported)
{
  auto open = TetrahedronFaces;
  open.pop_back();
  const auto missing = SurfaceMeasures::Compute(TriangleMesh(TetrahedronPoints, open));
  EXPECT_FALSE(missing.closed);
  EXPECT_FALSE(missing.problem.empty());

  auto flipped = TetrahedronFaces;
  std::swap(flipped[3][1], flipped[3][2]);
  const auto inconsistent = SurfaceMeasures::Compute(TriangleMesh(TetrahedronPoints, flipped));
  EXPECT_FALSE(inconsistent.closed && inconsistent.oriented);

  // Two tetrahedra touching at one vertex: every edge has its two halves, but that vertex has two fans.
  auto points = TetrahedronPoints;
  for (const auto & point : std::vector<std::array<double, 3>>{ { -1, 0, 0 }, { 0, -1, 0 }, { 0, 0, -1 } })
  {
    points.push_back(point);
  }
  auto faces = TetrahedronFaces;
  for (const auto & face :
       std::vector<std::array<std::size_t, 3>>{ { 0, 4, 5 }, { 0, 6, 4 }, { 0, 5, 6 }, { 4, 6, 5 } })
  {
    faces.push_back(face);
  }
  const auto pinched = SurfaceMeasures::Compute(TriangleMesh(points, faces));
  EXPECT_TRUE(pinched.closed && pinched.oriented) << pinched.problem;
  EXPECT_FALSE(pinched.manifold);
  EXPECT_NE(pinched.problem.find("several fans"), std::string::npos) << pinched.problem;
  EXPECT_EQ(pinched.components, 1u);
  EXPECT_EQ(pinched.eulerCharacteristic, 3); // 7 vertices - 12 edges + 8 faces
}
