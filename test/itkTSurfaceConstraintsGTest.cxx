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

// Models and constraints (thesis 5.1.5, 5.1.7, 5.2.1): separate models, forbidden zones, anchored springs. Each
// test runs the same case with and without the capability and asserts the difference.

#include "itkCommand.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkPhantomImageSource.h"
#include "itkPhantomShape.h"
#include "itkSuperquadricCellBlend.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceImageToMeshFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfaceModelToMesh.h"
#include "itkTSurfaceSuperquadricCellFittingImageFilter.h"
#include "itkTSurfacesMeshMeasures.h"
#include "itkTopologyAdaptiveModelTestUtilities.h"

#include "itkLabelImageOverlap.h"

#include "gtest/gtest.h"

#include <array>
#include <functional>
#include <cmath>
#include <limits>
#include <random>
#include <set>

namespace
{
template <unsigned int D>
using FloatImage = itk::Image<float, D>;
template <unsigned int D>
using MaskImage = itk::Image<unsigned char, D>;
template <unsigned int D>
using Shape = itk::PhantomShape<D>;
template <unsigned int D>
using Point = typename Shape<D>::PointType;
template <unsigned int D>
using Filter = itk::TSurfaceImageToMeshFilter<FloatImage<D>>;

template <unsigned int D>
Point<D>
MakePoint(const std::array<double, D> & coordinates)
{
  Point<D> point;
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    point[axis] = coordinates[axis];
  }
  return point;
}

/** A blurred, noisy image of `shape` (inside 200, outside 50) on `size` unit voxels per axis, and its mask. */
template <unsigned int D>
struct Picture
{
  typename FloatImage<D>::Pointer image;
  typename MaskImage<D>::Pointer  truth;
};

template <unsigned int D>
Picture<D>
Draw(const Shape<D> * shape, unsigned int size)
{
  auto                             source = itk::PhantomImageSource<FloatImage<D>>::New();
  typename FloatImage<D>::SizeType imageSize;
  imageSize.Fill(size);
  source->SetSize(imageSize);
  source->SetShape(shape);
  source->SetBlurSigma(1.0);
  source->SetNoiseStandardDeviation(20.0);
  source->SetRandomSeed(23);
  source->Update();
  return { source->GetOutput(), source->GetMask() };
}

/** The default pipeline, intensity model 200 +- 2.5 * 20, as the tool builds it. */
template <unsigned int D>
struct Pipeline
{
  typename itk::TSurfaceInflationSpeedImageFilter<FloatImage<D>>::Pointer speed;
  typename itk::TSurfaceEdgePotentialImageFilter<FloatImage<D>>::Pointer  edge;
  typename Filter<D>::Pointer                                             evolution;
};

template <unsigned int D>
Pipeline<D>
MakePipeline(const FloatImage<D> * image, const std::vector<Point<D>> & seeds)
{
  Pipeline<D> pipeline{ itk::TSurfaceInflationSpeedImageFilter<FloatImage<D>>::New(),
                        itk::TSurfaceEdgePotentialImageFilter<FloatImage<D>>::New(),
                        Filter<D>::New() };
  pipeline.speed->SetInput(image);
  pipeline.speed->SetMean(200.0);
  pipeline.speed->SetStandardDeviation(20.0);
  pipeline.speed->SetK(2.5);
  pipeline.speed->SetSmoothingSigma(1.0);
  pipeline.edge->SetInput(image);
  pipeline.evolution->SetInput(pipeline.speed->GetOutput());
  pipeline.evolution->SetEdgeForceImage(pipeline.edge->GetOutput());
  pipeline.evolution->SetEdgePotentialImage(pipeline.edge->GetPotential());
  pipeline.evolution->SetSeedPoints(seeds);
  return pipeline;
}

/** Runs the filter and expects one ExceptionObject whose description holds `fragment`; the filter's own springs
 * (those of its fixed points) are gone afterwards. */
template <unsigned int D>
void
ExpectUpdateFails(Filter<D> * filter, const std::string & fragment)
{
  try
  {
    filter->Update();
    ADD_FAILURE() << "no error for " << fragment;
  }
  catch (const itk::ExceptionObject & error)
  {
    EXPECT_NE(std::string(error.GetDescription()).find(fragment), std::string::npos) << error.GetDescription();
  }
  EXPECT_TRUE(filter->GetSprings().empty());
}

/** How many voxels carry each label value. */
template <unsigned int D>
std::array<std::size_t, 256>
LabelCounts(const MaskImage<D> * labels)
{
  std::array<std::size_t, 256>                counts{};
  itk::ImageRegionConstIterator<MaskImage<D>> it(labels, labels->GetBufferedRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    ++counts[it.Get()];
  }
  return counts;
}

/** The fraction of the voxels inside `region` (a shape) that carry a nonzero label. */
template <unsigned int D>
double
FractionLabelled(const MaskImage<D> * labels, const Shape<D> * region)
{
  std::size_t                                          inside = 0, labelled = 0;
  itk::ImageRegionConstIteratorWithIndex<MaskImage<D>> it(labels, labels->GetBufferedRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    Point<D> point;
    labels->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    if (region->IsInside(point))
    {
      ++inside;
      labelled += it.Get() != 0 ? 1 : 0;
    }
  }
  return static_cast<double>(labelled) / static_cast<double>(inside);
}

/** The smallest distance from a point to a node of the output mesh. */
template <unsigned int D>
double
NearestNodeDistance(const typename Filter<D>::OutputMeshType * mesh, const Point<D> & point)
{
  double nearest = std::numeric_limits<double>::infinity();
  for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
  {
    nearest = std::min(nearest, it.Value().EuclideanDistanceTo(point));
  }
  return nearest;
}

template <unsigned int D>
typename Shape<D>::Pointer
Ball(const std::array<double, D> & centre, double radius)
{
  return Shape<D>::Ball(MakePoint<D>(centre), radius);
}

/** Two balls of radius 13 whose centres are 24 apart: one object of the intensity model, two anatomical parts. */
template <unsigned int D>
void
SeparateModelsMeetAlongACommonBoundary()
{
  const unsigned int    size = D == 2 ? 80 : 56;
  std::array<double, D> first{}, second{};
  first.fill(0.5 * (size - 1));
  second.fill(0.5 * (size - 1));
  first[0] -= 12.0;
  second[0] += 12.0;
  const auto                  shape = Shape<D>::Union(Ball<D>(first, 13.0), Ball<D>(second, 13.0));
  const auto                  picture = Draw<D>(shape, size);
  const std::vector<Point<D>> seeds{ MakePoint<D>(first), MakePoint<D>(second) };

  auto one = MakePipeline<D>(picture.image, seeds);
  one.evolution->Update();
  const auto oneCounts = LabelCounts<D>(one.evolution->GetLabelImage());
  EXPECT_GT(oneCounts[1], 0u);
  EXPECT_EQ(oneCounts[2], 0u);
  EXPECT_EQ(itk::TSurfacesMeshMeasures<D>::Compute(one.evolution->GetOutput()).components, 1u)
    << "two seeds of one model merge";

  auto separate = MakePipeline<D>(picture.image, seeds);
  separate.evolution->SetSeparateModels(true);
  separate.evolution->Update();
  const auto * labels = separate.evolution->GetLabelImage();
  const auto   counts = LabelCounts<D>(labels);
  EXPECT_GT(counts[1], 0u);
  EXPECT_GT(counts[2], 0u);
  EXPECT_EQ(counts[3], 0u);
  EXPECT_GT(itk::LabelImageDice(labels, picture.truth), 0.95);
  EXPECT_NEAR(itk::LabelImageDice(labels, picture.truth),
              itk::LabelImageDice(one.evolution->GetLabelImage(), picture.truth),
              0.02);
  // Each model is one closed piece, and the models meet near the plane between the two centres.
  const auto * model = separate.evolution->GetModel();
  for (std::uint8_t identifier = 1; identifier <= 2; ++identifier)
  {
    const auto measures =
      itk::TSurfacesMeshMeasures<D>::Compute(itk::TSurfaceModelToMesh<D>::Build(*model, identifier));
    EXPECT_EQ(measures.components, 1u) << "model " << int{ identifier };
    EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented) << "model " << int{ identifier };
  }
  std::size_t                                          onTheirSide = 0, labelled = 0;
  itk::ImageRegionConstIteratorWithIndex<MaskImage<D>> it(labels, labels->GetBufferedRegion());
  const double                                         middle = 0.5 * (size - 1);
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() != 0)
    {
      ++labelled;
      const double x = static_cast<double>(it.GetIndex()[0]);
      onTheirSide += ((it.Get() == 1) == (x < middle)) ? 1 : 0;
    }
  }
  EXPECT_GT(static_cast<double>(onTheirSide) / static_cast<double>(labelled), 0.97);
}

TEST(TSurfaceConstraints, SeparateModelsMeetAlongACommonBoundary2D) { SeparateModelsMeetAlongACommonBoundary<2>(); }

TEST(TSurfaceConstraints, SeparateModelsMeetAlongACommonBoundary3D) { SeparateModelsMeetAlongACommonBoundary<3>(); }

/** Calls `act(filter)` once, from an IterationEvent observer, after deformation step `when`. */
template <unsigned int D, typename TAct>
void
ActAfterStep(Filter<D> * filter, unsigned int when, TAct act)
{
  struct Observer : itk::Command
  {
    ITK_DISALLOW_COPY_AND_MOVE(Observer);
    Observer() = default;
    Filter<D> *           filter{ nullptr };
    unsigned int          when{ 0 };
    std::function<void()> action;
    bool                  done{ false };
    void
    Execute(itk::Object * caller, const itk::EventObject & event) override
    {
      Execute(static_cast<const itk::Object *>(caller), event);
    }
    void
    Execute(const itk::Object *, const itk::EventObject &) override
    {
      if (!done && filter->GetDeformationSteps() == when)
      {
        done = true;
        action();
      }
    }
  };
  auto observer = itk::SmartPointer<Observer>(new Observer);
  observer->UnRegister();
  observer->filter = filter;
  observer->when = when;
  observer->action = [filter, act] { act(filter); };
  filter->AddObserver(itk::IterationEvent(), observer);
}

TEST(TSurfaceConstraints, ModelsAddedAndRemovedBetweenStepsAppearAndDisappear)
{
  constexpr unsigned int D = 2;
  const Point<D>         left = MakePoint<D>({ 25.0, 40.0 }), right = MakePoint<D>({ 60.0, 40.0 });
  const auto             shape = Shape<D>::Union(Ball<D>({ 25.0, 40.0 }, 13.0), Ball<D>({ 60.0, 40.0 }, 13.0));
  const auto             picture = Draw<D>(shape, 80);
  const auto             rightBall = Ball<D>({ 60.0, 40.0 }, 12.0);

  // One seed on the left; a second model started at the right after step 3 grows there as model 2.
  auto added = MakePipeline<D>(picture.image, { left });
  added.evolution->SetSeparateModels(true);
  typename Filter<D>::ModelType::ModelIdentifier identifier = 0;
  ActAfterStep<D>(
    added.evolution, 3, [&identifier, right](Filter<D> * filter) { identifier = filter->AddModel(right, 3.0); });
  added.evolution->Update();
  EXPECT_EQ(identifier, 2);
  const auto addedCounts = LabelCounts<D>(added.evolution->GetLabelImage());
  EXPECT_GT(addedCounts[1], 400u);
  EXPECT_GT(addedCounts[2], 400u);
  EXPECT_GT(FractionLabelled<D>(added.evolution->GetLabelImage(), rightBall), 0.95);

  // Two seeds; model 2 removed after step 3: the right ball is empty at the end.
  auto removed = MakePipeline<D>(picture.image, { left, right });
  removed.evolution->SetSeparateModels(true);
  ActAfterStep<D>(removed.evolution, 3, [](Filter<D> * filter) { filter->RemoveModel(2); });
  removed.evolution->Update();
  const auto removedCounts = LabelCounts<D>(removed.evolution->GetLabelImage());
  EXPECT_GT(removedCounts[1], 400u);
  EXPECT_EQ(removedCounts[2], 0u);
  EXPECT_LT(FractionLabelled<D>(removed.evolution->GetLabelImage(), rightBall), 0.01);
  const auto measures = itk::TSurfacesMeshMeasures<D>::Compute(removed.evolution->GetOutput());
  EXPECT_EQ(measures.components, 1u);
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented);

  // Outside a run they are refused.
  EXPECT_THROW(removed.evolution->AddModel(right, 3.0), itk::ExceptionObject);
}

/** Objects with holes, found from a seed grid without a seed point: 2D, an annulus, a disk and a disk with two
 * holes; 3D, a torus and a ball. Without the seed grid a seed point finds its own object only. */
template <unsigned int D>
void
ASeedGridFindsEveryObjectAndHole()
{
  typename Shape<D>::Pointer shape;
  unsigned int               size = 0, components = 0, holes = 0;
  Point<D>                   inFirstObject;
  if constexpr (D == 2)
  {
    size = 120;
    const auto annulus = Shape<D>::Difference(Ball<D>({ 30.0, 30.0 }, 20.0), Ball<D>({ 30.0, 30.0 }, 9.0));
    const auto holed = Shape<D>::Difference(
      Shape<D>::Difference(Ball<D>({ 60.0, 85.0 }, 25.0), Ball<D>({ 50.0, 85.0 }, 6.0)), Ball<D>({ 72.0, 85.0 }, 6.0));
    shape = Shape<D>::Union(Shape<D>::Union(annulus, Ball<D>({ 85.0, 30.0 }, 16.0)), holed);
    components = 3;
    holes = 3;
    inFirstObject = MakePoint<D>({ 30.0, 15.0 });
  }
  else
  {
    size = 64;
    typename Shape<D>::VectorType axis;
    axis.Fill(0.0);
    axis[2] = 1.0;
    const auto torus = Shape<D>::Torus(MakePoint<D>({ 22.0, 22.0, 32.0 }), 12.0, 5.0, axis);
    shape = Shape<D>::Union(torus, Ball<D>({ 46.0, 44.0, 32.0 }, 11.0));
    components = 2;
    holes = 1;
    inFirstObject = MakePoint<D>({ 10.0, 22.0, 32.0 });
  }
  const auto picture = Draw<D>(shape, size);

  auto pointSeeded = MakePipeline<D>(picture.image, { inFirstObject });
  pointSeeded.evolution->Update();
  EXPECT_EQ(itk::TSurfacesMeshMeasures<D>::Compute(pointSeeded.evolution->GetOutput()).components, D == 2 ? 2u : 1u);

  auto gridSeeded = MakePipeline<D>(picture.image, {});
  // Finer than the structures: a seed must fit inside the torus's tube (radius 5) to start.
  gridSeeded.evolution->SetSeedGridSpacing(D == 2 ? 8.0 : 4.0);
  gridSeeded.evolution->Update();
  const auto measures = itk::TSurfacesMeshMeasures<D>::Compute(gridSeeded.evolution->GetOutput());
  // 2D: components counts the contours, outer and inner; holes the inner ones.
  EXPECT_EQ(measures.components, D == 2 ? components + holes : components);
  EXPECT_EQ(measures.holes, holes);
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented);
  EXPECT_GT(itk::LabelImageDice(gridSeeded.evolution->GetLabelImage(), picture.truth), 0.95);
  EXPECT_GT(gridSeeded.evolution->GetSeedsOfLastRun().size(), components);
  EXPECT_TRUE(gridSeeded.evolution->GetConverged());
}

TEST(TSurfaceConstraints, ASeedGridFindsEveryObjectAndHole2D) { ASeedGridFindsEveryObjectAndHole<2>(); }

TEST(TSurfaceConstraints, ASeedGridFindsEveryObjectAndHole3D) { ASeedGridFindsEveryObjectAndHole<3>(); }

/** A dumbbell: two balls joined by a bridge (5 voxels wide unless told); the seed is in the first ball. */
template <unsigned int D>
struct Dumbbell
{
  typename Shape<D>::Pointer near, far, whole;
  Point<D>                   seed, bridgeCentre;
  unsigned int               size{ 0 };
};

template <unsigned int D>
Dumbbell<D>
MakeDumbbell(double bridgeRadius = 2.5)
{
  Dumbbell<D> dumbbell;
  dumbbell.size = D == 2 ? 100 : 64;
  const double          middle = 0.5 * (dumbbell.size - 1);
  const double          offset = D == 2 ? 28.0 : 18.0, radius = D == 2 ? 15.0 : 11.0;
  std::array<double, D> first{}, second{};
  first.fill(middle);
  second.fill(middle);
  first[0] -= offset;
  second[0] += offset;
  dumbbell.near = Ball<D>(first, radius);
  dumbbell.far = Ball<D>(second, radius);
  const auto bridge = Shape<D>::Tube({ MakePoint<D>(first), MakePoint<D>(second) }, bridgeRadius);
  dumbbell.whole = Shape<D>::Union(Shape<D>::Union(dumbbell.near, dumbbell.far), bridge);
  dumbbell.seed = MakePoint<D>(first);
  std::array<double, D> centre{};
  centre.fill(middle);
  dumbbell.bridgeCentre = MakePoint<D>(centre);
  return dumbbell;
}

template <unsigned int D>
void
AForbiddenSphereStopsALeakThroughABridge()
{
  const auto dumbbell = MakeDumbbell<D>();
  const auto picture = Draw<D>(dumbbell.whole, dumbbell.size);

  auto free = MakePipeline<D>(picture.image, { dumbbell.seed });
  free.evolution->Update();
  EXPECT_GT(FractionLabelled<D>(free.evolution->GetLabelImage(), dumbbell.far), 0.9) << "the model leaks";
  const double nearCovered = FractionLabelled<D>(free.evolution->GetLabelImage(), dumbbell.near);

  auto zoned = MakePipeline<D>(picture.image, { dumbbell.seed });
  zoned.evolution->AddForbiddenSphere(dumbbell.bridgeCentre, 4.0);
  zoned.evolution->Update();
  EXPECT_LT(FractionLabelled<D>(zoned.evolution->GetLabelImage(), dumbbell.far), 0.01);
  EXPECT_GT(FractionLabelled<D>(zoned.evolution->GetLabelImage(), dumbbell.near), 0.9);
  EXPECT_NEAR(FractionLabelled<D>(zoned.evolution->GetLabelImage(), dumbbell.near), nearCovered, 0.01);
  EXPECT_TRUE(zoned.evolution->GetConverged());
  // No node lies inside the zone by more than half a cell.
  const auto * mesh = zoned.evolution->GetOutput();
  EXPECT_GT(NearestNodeDistance<D>(mesh, dumbbell.bridgeCentre), 4.0 - 0.5);
}

TEST(TSurfaceConstraints, AForbiddenSphereStopsALeakThroughABridge2D) { AForbiddenSphereStopsALeakThroughABridge<2>(); }

TEST(TSurfaceConstraints, AForbiddenSphereStopsALeakThroughABridge3D) { AForbiddenSphereStopsALeakThroughABridge<3>(); }

TEST(TSurfaceConstraints, ACellSeededSpringTiedRunDoesNotLeakThroughABridge)
{
  // Issue 15's leak case: a bridge 5 pixels wide joins the target to a neighbour of the same intensity. The plain
  // T-snake leaks (AForbiddenSphereStopsALeakThroughABridge2D asserts it on this phantom); started from the blend of
  // the superquadric cells fitted at the seed and tied to their skin by springs, it does not.
  constexpr unsigned int D = 2;
  const auto             dumbbell = MakeDumbbell<D>();
  const auto             picture = Draw<D>(dumbbell.whole, dumbbell.size);
  auto                   pipeline = MakePipeline<D>(picture.image, { dumbbell.seed });
  using CellFilter = itk::TSurfaceSuperquadricCellFittingImageFilter<FloatImage<D>, MaskImage<D>>;
  auto cells = CellFilter::New();
  cells->SetInput(pipeline.speed->GetOutput());
  cells->SetEdgeForceImage(pipeline.edge->GetOutput());
  cells->SetSeeds({ dumbbell.seed });
  cells->Update();
  const itk::SuperquadricCellBlend<D> blend(cells->GetCells(), cells->GetBlendTightness());
  pipeline.evolution->SetSeedMask(cells->GetOutput());
  pipeline.evolution->SetSkinSpring(
    [&blend](const Point<D> & point) {
      return blend.Evaluate(typename itk::SuperquadricCell<D>::VectorType(point[0], point[1]));
    },
    1.0);
  pipeline.evolution->Update();
  EXPECT_LT(FractionLabelled<D>(pipeline.evolution->GetLabelImage(), dumbbell.far), 0.01);
  EXPECT_GT(FractionLabelled<D>(pipeline.evolution->GetLabelImage(), dumbbell.near), 0.95);
  const auto measures = itk::TSurfacesMeshMeasures<D>::Compute(pipeline.evolution->GetOutput());
  EXPECT_EQ(measures.components, 1u);
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented);
}

TEST(TSurfaceConstraints, AForbiddenMaskThinnerThanTheCoarseCellsStopsTheLeakOnEveryLevel)
{
  constexpr unsigned int D = 2;
  // A bridge 12 voxels wide, which the cell-4 grid passes.
  const auto dumbbell = MakeDumbbell<D>(6.0);
  const auto picture = Draw<D>(dumbbell.whole, dumbbell.size);
  auto       free = MakePipeline<D>(picture.image, { dumbbell.seed });
  free.evolution->Update();
  ASSERT_EQ(free.evolution->GetStartLevel(), 2u) << "the test needs a run that starts on the cell-4 grid";
  EXPECT_GT(FractionLabelled<D>(free.evolution->GetLabelImage(), dumbbell.far), 0.9) << "the model leaks";
  // A wall one voxel thick across the bridge, at x = 51: no vertex of the cell-2 and cell-4 grids lies in it.
  auto wall = MaskImage<D>::New();
  wall->CopyInformation(picture.truth);
  wall->SetRegions(picture.truth->GetLargestPossibleRegion());
  wall->Allocate();
  wall->FillBuffer(0);
  for (unsigned int y = 0; y < dumbbell.size; ++y)
  {
    wall->SetPixel({ { 51, static_cast<itk::IndexValueType>(y) } }, 1);
  }
  auto zoned = MakePipeline<D>(picture.image, { dumbbell.seed });
  zoned.evolution->SetForbiddenMask(wall);
  ASSERT_EQ(zoned.evolution->GetNumberOfResolutionLevels(), 3u);
  zoned.evolution->Update();
  EXPECT_EQ(zoned.evolution->GetStartLevel(), 2u);
  EXPECT_LT(FractionLabelled<D>(zoned.evolution->GetLabelImage(), dumbbell.far), 0.01);
  EXPECT_GT(FractionLabelled<D>(zoned.evolution->GetLabelImage(), dumbbell.near), 0.95);
}

/** Every coarse grid edge whose two fine halves have a frozen end has a frozen end itself: a zone that separates
 * the fine grid's vertices separates the coarse grid's. */
template <unsigned int D>
void
CoarsenedZonesBlockEveryCoarseEdgeTheirFineHalvesBlock()
{
  using Constraints = itk::TSurfaceConstraints<D>;
  using Index = typename Constraints::GridIndexType;
  const auto   fineGrid = TopologyAdaptiveTest::MakeGrid<D>(D == 2 ? 41 : 17, 1.0, 0.3);
  const auto   coarseGrid = TopologyAdaptiveTest::MakeGrid<D>(D == 2 ? 21 : 9, 2.0, 0.3);
  std::mt19937 random(5);
  for (unsigned int trial = 0; trial < 20; ++trial)
  {
    std::set<std::uint64_t>     fineFrozen;
    std::vector<Index>          fine;
    std::bernoulli_distribution frozen(0.03 + 0.01 * trial);
    for (std::uint64_t key = 0; key < fineGrid.GetTotalNumberOfVertices(); ++key)
    {
      if (frozen(random))
      {
        fineFrozen.insert(key);
        fine.push_back(fineGrid.VertexIndexOf(key));
      }
    }
    std::set<std::uint64_t> coarseFrozen;
    for (const Index & vertex : Constraints::CoarsenForbiddenVertices(fine, coarseGrid))
    {
      coarseFrozen.insert(coarseGrid.VertexKeyOf(vertex));
    }
    std::size_t blocked = 0;
    for (std::uint64_t key = 0; key < coarseGrid.GetTotalNumberOfVertices(); ++key)
    {
      const Index start = coarseGrid.VertexIndexOf(key);
      for (unsigned int bits = 1; bits < (1u << D); ++bits) // the Freudenthal edges run along binary vectors
      {
        Index end = start, fineStart{}, fineMiddle{}, fineEnd{};
        for (unsigned int axis = 0; axis < D; ++axis)
        {
          const std::int64_t step = (bits >> axis) & 1u;
          end[axis] += step;
          fineStart[axis] = 2 * start[axis];
          fineMiddle[axis] = 2 * start[axis] + step;
          fineEnd[axis] = 2 * end[axis];
        }
        if (!coarseGrid.IsInside(end))
        {
          continue;
        }
        const bool fineBlocked = fineFrozen.count(fineGrid.VertexKeyOf(fineStart)) != 0 ||
                                 fineFrozen.count(fineGrid.VertexKeyOf(fineMiddle)) != 0 ||
                                 fineFrozen.count(fineGrid.VertexKeyOf(fineEnd)) != 0;
        const bool coarseBlocked = coarseFrozen.count(key) != 0 || coarseFrozen.count(coarseGrid.VertexKeyOf(end)) != 0;
        ASSERT_TRUE(!fineBlocked || coarseBlocked) << "trial " << trial << " coarse vertex " << key;
        blocked += fineBlocked ? 1 : 0;
      }
    }
    EXPECT_GT(blocked, 0u);
  }
}

TEST(TSurfaceConstraints, CoarsenedZonesBlockEveryCoarseEdgeTheirFineHalvesBlock2D)
{
  CoarsenedZonesBlockEveryCoarseEdgeTheirFineHalvesBlock<2>();
}

TEST(TSurfaceConstraints, CoarsenedZonesBlockEveryCoarseEdgeTheirFineHalvesBlock3D)
{
  CoarsenedZonesBlockEveryCoarseEdgeTheirFineHalvesBlock<3>();
}

TEST(TSurfaceConstraints, ASeedInAForbiddenZoneIsAnError)
{
  constexpr unsigned int D = 2;
  const auto             dumbbell = MakeDumbbell<D>();
  const auto             picture = Draw<D>(dumbbell.whole, dumbbell.size);
  auto                   zoned = MakePipeline<D>(picture.image, { dumbbell.seed });
  zoned.evolution->AddForbiddenSphere(dumbbell.seed, 3.0);
  EXPECT_THROW(zoned.evolution->Update(), itk::ExceptionObject);
  EXPECT_THROW(zoned.evolution->AddForbiddenSphere(dumbbell.seed, -1.0), itk::ExceptionObject);
}

/** A disk of radius 15; the anchor lies 10 outside its top. */
struct SpringCase
{
  itk::PhantomShape<2>::Pointer disk = Ball<2>({ 40.0, 45.0 }, 15.0);
  Point<2>                      anchor = MakePoint<2>({ 40.0, 20.0 });
  Point<2>                      seed = MakePoint<2>({ 40.0, 45.0 });
};

TEST(TSurfaceConstraints, ASpringPullsTheModelTowardsItsAnchor)
{
  const SpringCase spring;
  const auto       picture = Draw<2>(spring.disk, 80);
  auto             plain = MakePipeline<2>(picture.image, { spring.seed });
  plain.evolution->Update();
  const double plainDistance = NearestNodeDistance<2>(plain.evolution->GetOutput(), spring.anchor);
  EXPECT_NEAR(plainDistance, 10.0, 1.0);

  auto pulled = MakePipeline<2>(picture.image, { spring.seed });
  pulled.evolution->AddSpring(spring.anchor, 1.0, 3.0);
  pulled.evolution->Update();
  const double pulledDistance = NearestNodeDistance<2>(pulled.evolution->GetOutput(), spring.anchor);
  EXPECT_LT(pulledDistance, plainDistance - 3.0);
  const auto measures = itk::TSurfacesMeshMeasures<2>::Compute(pulled.evolution->GetOutput());
  EXPECT_EQ(measures.components, 1u);
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented);
  // Only the neighbourhood of the spring moves: the rest of the disk is where it was.
  EXPECT_GT(itk::LabelImageDice(pulled.evolution->GetLabelImage(), picture.truth), 0.95);
}

TEST(TSurfaceConstraints, ASpringAddedWhileTheRunContinuesWakesTheFrozenModel)
{
  const SpringCase spring;
  const auto       picture = Draw<2>(spring.disk, 80);
  auto             plain = MakePipeline<2>(picture.image, { spring.seed });
  plain.evolution->SetNumberOfResolutionLevels(1);
  plain.evolution->Update();
  const unsigned int steps = plain.evolution->GetDeformationSteps();
  ASSERT_TRUE(plain.evolution->GetConverged());

  // The same run, with the spring added by an observer one step before it would have converged, when the part
  // of the model near the anchor has long frozen.
  auto late = MakePipeline<2>(picture.image, { spring.seed });
  late.evolution->SetNumberOfResolutionLevels(1);
  Filter<2> * evolution = late.evolution;
  auto        addSpring = itk::CStyleCommand::New();
  struct Context
  {
    Filter<2> *  evolution;
    unsigned int when;
    Point<2>     anchor;
    bool         added;
  } context{ evolution, steps - 1, spring.anchor, false };
  addSpring->SetClientData(&context);
  addSpring->SetCallback([](itk::Object *, const itk::EventObject &, void * data) {
    auto * c = static_cast<Context *>(data);
    if (!c->added && c->evolution->GetDeformationSteps() == c->when)
    {
      c->evolution->AddSpring(c->anchor, 1.0, 3.0);
      c->added = true;
    }
  });
  late.evolution->AddObserver(itk::IterationEvent(), addSpring);
  late.evolution->Update();
  ASSERT_TRUE(context.added);
  EXPECT_GT(late.evolution->GetDeformationSteps(), steps) << "the woken part moves on";
  EXPECT_LT(NearestNodeDistance<2>(late.evolution->GetOutput(), spring.anchor),
            NearestNodeDistance<2>(plain.evolution->GetOutput(), spring.anchor) - 3.0);
}

TEST(TSurfaceConstraints, AVolcanoKeepsTheModelOutOfItsBall)
{
  const auto     disk = Ball<2>({ 40.0, 40.0 }, 20.0);
  const auto     picture = Draw<2>(disk, 80);
  const Point<2> crater = MakePoint<2>({ 40.0, 24.0 }); // 4 inside the disk's edge
  const Point<2> seed = MakePoint<2>({ 40.0, 40.0 });
  auto           plain = MakePipeline<2>(picture.image, { seed });
  plain.evolution->Update();
  auto pushed = MakePipeline<2>(picture.image, { seed });
  pushed.evolution->AddVolcano(crater, 2.0, 6.0);
  pushed.evolution->Update();
  const auto inCrater = Ball<2>({ 40.0, 24.0 }, 2.5);
  EXPECT_GT(FractionLabelled<2>(plain.evolution->GetLabelImage(), inCrater), 0.95);
  EXPECT_LT(FractionLabelled<2>(pushed.evolution->GetLabelImage(), inCrater), 0.05);
  // The push 2 (1 - d / 6) balances the inflation 1 at d = 3, less what tension and rigidity add.
  EXPECT_GT(NearestNodeDistance<2>(pushed.evolution->GetOutput(), crater), 2.5);
  EXPECT_GT(itk::LabelImageDice(pushed.evolution->GetLabelImage(), picture.truth), 0.93);
  const auto measures = itk::TSurfacesMeshMeasures<2>::Compute(pushed.evolution->GetOutput());
  EXPECT_EQ(measures.components, 1u);
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented);
}

TEST(TSurfaceConstraints, ShrinkWrappingTwoSpheresWithPreservedTopologyDoesNotSplit)
{
  constexpr unsigned int D = 3;
  const auto separated = Shape<D>::Union(Ball<D>({ 14.0, 24.0, 24.0 }, 8.0), Ball<D>({ 34.0, 24.0, 24.0 }, 8.0));
  const auto picture = Draw<D>(separated, 48);
  for (const bool preserve : { false, true })
  {
    auto pipeline = MakePipeline<D>(picture.image, {});
    pipeline.evolution->SetPropagationMode(Filter<D>::PropagationMode::Shrink);
    pipeline.evolution->SetPreserveTopology(preserve);
    pipeline.evolution->Update();
    const auto measures = itk::TSurfacesMeshMeasures<D>::Compute(pipeline.evolution->GetOutput());
    EXPECT_EQ(measures.components, preserve ? 1u : 2u) << (preserve ? "preserved" : "free");
    EXPECT_EQ(measures.eulerCharacteristic, preserve ? 2 : 4) << (preserve ? "preserved" : "free");
    EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented);
  }
}

} // namespace

namespace
{
/** A disk (ball) of radius 15 and a fixed point two units outside its edge, off the grid's edges. */
template <unsigned int D>
void
AFixedPointOffTheEdgeIsAVertexOfTheResult()
{
  std::array<double, D> centre{};
  centre.fill(40.0);
  const auto picture = Draw<D>(Ball<D>(centre, 15.0), 80);
  auto       fixedCoordinates = centre;
  fixedCoordinates[0] += 17.3;
  fixedCoordinates[1] += 0.35;
  const Point<D> fixed = MakePoint<D>(fixedCoordinates);

  auto plain = MakePipeline<D>(picture.image, { MakePoint<D>(centre) });
  plain.evolution->Update();
  EXPECT_GT(NearestNodeDistance<D>(plain.evolution->GetOutput(), fixed), 1.5);

  auto held = MakePipeline<D>(picture.image, { MakePoint<D>(centre) });
  held.evolution->AddFixedPoint(fixed);
  held.evolution->Update();
  // The mesh's coordinates are floats.
  EXPECT_LT(NearestNodeDistance<D>(held.evolution->GetOutput(), fixed), 1e-4);
  ASSERT_EQ(held.evolution->GetFixedPointDistances().size(), 1u);
  EXPECT_LT(held.evolution->GetFixedPointDistances()[0], 2.0);
  const auto measures = itk::TSurfacesMeshMeasures<D>::Compute(held.evolution->GetOutput());
  EXPECT_EQ(measures.components, 1u);
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented) << measures.problem;
  EXPECT_GT(itk::LabelImageDice(held.evolution->GetLabelImage(), picture.truth), 0.95);
  // The filter's springs are its own: the user's list is as it was.
  EXPECT_TRUE(held.evolution->GetSprings().empty());
}
} // namespace

TEST(TSurfaceConstraints, AFixedPointOffTheEdgeIsAVertexOfTheResult2D)
{
  AFixedPointOffTheEdgeIsAVertexOfTheResult<2>();
}

TEST(TSurfaceConstraints, AFixedPointOffTheEdgeIsAVertexOfTheResult3D)
{
  AFixedPointOffTheEdgeIsAVertexOfTheResult<3>();
}

TEST(TSurfaceConstraints, ImpossibleFixedPointsAreErrors)
{
  const auto picture = Draw<2>(Ball<2>({ 40.0, 40.0 }, 15.0), 80);
  auto       expectError =
    [&picture](const std::vector<Point<2>> & fixedPoints, const std::string & fragment, double stiffness = 2.0) {
      auto pipeline = MakePipeline<2>(picture.image, { MakePoint<2>({ 40.0, 40.0 }) });
      pipeline.evolution->SetFixedPointStiffness(stiffness);
      for (const auto & point : fixedPoints)
      {
        pipeline.evolution->AddFixedPoint(point);
      }
      ExpectUpdateFails<2>(pipeline.evolution, fragment);
    };
  expectError({ MakePoint<2>({ 140.0, 40.0 }) }, "lies outside the image");
  expectError({ MakePoint<2>({ 55.0, 40.0 }), MakePoint<2>({ 55.3, 40.2 }) }, "closer than a cell");
  // The spring pulls the node nearest the point, 34 units away, with k times that distance: at k = 0.02 less
  // than the retreat outside the disk, so the model stops at the disk's edge. (At the default k = 2 it draws a
  // thread of the model out to the point.)
  expectError({ MakePoint<2>({ 75.0, 75.0 }) }, "from the fixed point [75, 75]", 0.02);
}

namespace
{
/** Calls `act(filter)` from an IterationEvent observer after every deformation step. */
template <unsigned int D>
void
ActAfterEveryStep(Filter<D> * filter, std::function<void(Filter<D> *)> act)
{
  struct Observer : itk::Command
  {
    ITK_DISALLOW_COPY_AND_MOVE(Observer);
    Observer() = default;
    Filter<D> *                      filter{ nullptr };
    std::function<void(Filter<D> *)> action;
    void
    Execute(itk::Object * caller, const itk::EventObject & event) override
    {
      Execute(static_cast<const itk::Object *>(caller), event);
    }
    void
    Execute(const itk::Object *, const itk::EventObject &) override
    {
      action(filter);
    }
  };
  auto observer = itk::SmartPointer<Observer>(new Observer);
  observer->UnRegister();
  observer->filter = filter;
  observer->action = std::move(act);
  filter->AddObserver(itk::IterationEvent(), observer);
}

/** The position of the model's node nearest `point`. */
template <unsigned int D>
Point<D>
NearestModelNode(const typename Filter<D>::ModelType & model, const Point<D> & point)
{
  Point<D> nearest = point;
  double   best = std::numeric_limits<double>::infinity();
  for (typename Filter<D>::ModelType::NodeIdentifier id = 0; id < model.GetNodes().size(); ++id)
  {
    if (model.GetNodes()[id].alive && model.GetNodePosition(id).EuclideanDistanceTo(point) < best)
    {
      best = model.GetNodePosition(id).EuclideanDistanceTo(point);
      nearest = model.GetNodePosition(id);
    }
  }
  return nearest;
}

/** What a spring or a pin did when its anchor moved along the boundary. */
struct DraggedAnchor
{
  bool moved{ false };
  /** In the step after the move: the attachment's distance from the node nearest the new anchor. */
  double fromNearestAfterMove{ 0.0 };
  /** The attachment's distance from the new anchor in the step after the move and at the end. */
  double fromAnchorAfterMove{ 0.0 };
  double fromAnchorAtTheEnd{ 0.0 };
  /** The largest distance the attachment went between two deformation steps. */
  double largestJump{ 0.0 };
  /** The labelled fraction of a small disk under the new anchor, half way from the boundary to it. */
  double labelledUnderTheAnchor{ 0.0 };
};

/** SpringCase's disk with a spring or a pin of stiffness 1 at its anchor, 10 above the top; after step `when` the
 * anchor moves along the boundary, 45 degrees round it and still 10 outside. One grid, so that every step is on the
 * same grid. */
DraggedAnchor
DragTheAnchor(bool pin, unsigned int when)
{
  const SpringCase spring;
  const auto       picture = Draw<2>(spring.disk, 80);
  auto             pipeline = MakePipeline<2>(picture.image, { spring.seed });
  pipeline.evolution->SetNumberOfResolutionLevels(1);
  const double   turn = std::acos(-1.0) / 4.0;
  const Point<2> moved = MakePoint<2>({ 40.0 + 25.0 * std::sin(turn), 45.0 - 25.0 * std::cos(turn) });
  if (pin)
  {
    pipeline.evolution->AddPin(spring.anchor, 1.0, 3.0);
  }
  else
  {
    pipeline.evolution->AddSpring(spring.anchor, 1.0, 3.0);
  }
  DraggedAnchor result;
  Point<2>      previous, nearestAtTheMove;
  ActAfterEveryStep<2>(pipeline.evolution, [&](Filter<2> * filter) {
    const unsigned int step = filter->GetDeformationSteps();
    const Point<2>     attachment = filter->GetSpringAttachments()[0];
    if (step > 1)
    {
      result.largestJump = std::max(result.largestJump, attachment.EuclideanDistanceTo(previous));
    }
    previous = attachment;
    if (step == when)
    {
      auto moving = filter->GetSprings()[0];
      moving.Anchor = moved;
      filter->SetSpring(0, moving);
      result.moved = true;
      // The next step attaches on this model.
      nearestAtTheMove = NearestModelNode<2>(*filter->GetModel(), moved);
    }
    if (step == when + 1)
    {
      result.fromNearestAfterMove = attachment.EuclideanDistanceTo(nearestAtTheMove);
      result.fromAnchorAfterMove = attachment.EuclideanDistanceTo(moved);
    }
    result.fromAnchorAtTheEnd = attachment.EuclideanDistanceTo(moved);
  });
  pipeline.evolution->Update();
  const auto underTheAnchor = Ball<2>({ 40.0 + 19.0 * std::sin(turn), 45.0 - 19.0 * std::cos(turn) }, 1.5);
  result.labelledUnderTheAnchor = FractionLabelled<2>(pipeline.evolution->GetLabelImage(), underTheAnchor);
  const auto measures = itk::TSurfacesMeshMeasures<2>::Compute(pipeline.evolution->GetOutput());
  EXPECT_EQ(measures.components, 1u);
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented) << measures.problem;
  return result;
}
} // namespace

TEST(TSurfaceConstraints, APinDragsThePartItHoldsWhereASpringSlips)
{
  // After step 25 the model's top has risen to 1.5 of the anchor; then the anchor moves along the boundary.
  const DraggedAnchor spring = DragTheAnchor(false, 25);
  const DraggedAnchor pin = DragTheAnchor(true, 25);
  ASSERT_TRUE(spring.moved && pin.moved);
  // The spring slips at once to the node nearest the new anchor, 17 units round the model from the top.
  EXPECT_LT(spring.fromNearestAfterMove, 1e-9);
  EXPECT_GT(spring.largestJump, 10.0);
  EXPECT_GT(spring.labelledUnderTheAnchor, 0.5) << "the spring pulls the disk out under the new anchor";
  // The pin holds on to the top: its attachment moves with the model, at most the engine's cell per step plus
  // the distance to the nearest node, and drags the top towards the new anchor.
  EXPECT_GT(pin.fromNearestAfterMove, 10.0);
  EXPECT_LT(pin.largestJump, 2.0);
  EXPECT_LT(pin.fromAnchorAtTheEnd, pin.fromAnchorAfterMove - 5.0);
  EXPECT_LT(pin.labelledUnderTheAnchor, 0.1) << "the disk under the new anchor stays where it was";
}

namespace
{
/** An L of arms 20 wide (concave at (35, 35)) and the polygon of fixed points 1.5 inside its six corners. */
struct PolygonCase
{
  itk::PhantomShape<2>::Pointer shape =
    Shape<2>::Union(Shape<2>::Box(MakePoint<2>({ 15.0, 15.0 }), MakePoint<2>({ 65.0, 35.0 })),
                    Shape<2>::Box(MakePoint<2>({ 15.0, 15.0 }), MakePoint<2>({ 35.0, 65.0 })));
  std::vector<Point<2>> polygon{ MakePoint<2>({ 16.5, 16.5 }), MakePoint<2>({ 63.5, 16.5 }),
                                 MakePoint<2>({ 63.5, 33.5 }), MakePoint<2>({ 33.5, 33.5 }),
                                 MakePoint<2>({ 33.5, 63.5 }), MakePoint<2>({ 16.5, 63.5 }) };
};

template <unsigned int D>
void
AddFixedPoints(Filter<D> * filter, const std::vector<Point<D>> & points)
{
  for (const auto & point : points)
  {
    filter->AddFixedPoint(point);
  }
}
} // namespace

TEST(TSurfaceConstraints, APolygonOfFixedPointsStartsTheModelAndTheResultPassesThroughIt)
{
  const PolygonCase polygonCase;
  const auto        picture = Draw<2>(polygonCase.shape, 80);
  using Polygon = itk::TSurfaceFixedPolygon<2>;

  // The start: one deformation step too short to move a node leaves the model as it was seeded.
  auto start = MakePipeline<2>(picture.image, {});
  AddFixedPoints<2>(start.evolution, polygonCase.polygon);
  start.evolution->InitialModelFromFixedPointsOn();
  start.evolution->SetMaximumDeformations(1);
  start.evolution->SetTimeStep(1e-9);
  start.evolution->Update();
  std::size_t inside = 0, differ = 0;
  for (itk::ImageRegionConstIteratorWithIndex<MaskImage<2>> it(start.evolution->GetLabelImage(),
                                                               start.evolution->GetLabelImage()->GetBufferedRegion());
       !it.IsAtEnd();
       ++it)
  {
    Point<2> centre;
    start.evolution->GetLabelImage()->TransformIndexToPhysicalPoint(it.GetIndex(), centre);
    const bool inPolygon = Polygon::SignedDistance(polygonCase.polygon, centre) < 0.0;
    inside += inPolygon ? 1 : 0;
    differ += inPolygon != (it.Get() != 0) ? 1 : 0;
  }
  EXPECT_GT(inside, 1000u);
  EXPECT_EQ(differ, 0u) << "the start is the polygon's interior on the grid";
  double       offPolygon = 0.0;
  const auto * startMesh = start.evolution->GetOutput();
  for (auto it = startMesh->GetPoints()->Begin(); it != startMesh->GetPoints()->End(); ++it)
  {
    offPolygon = std::max(offPolygon, std::abs(Polygon::SignedDistance(polygonCase.polygon, it.Value())));
  }
  EXPECT_LT(offPolygon, 1e-3) << "the start's nodes lie on the polygon";

  // The run: from the polygon the model grows to the L's edges and passes through every point.
  auto run = MakePipeline<2>(picture.image, {});
  AddFixedPoints<2>(run.evolution, polygonCase.polygon);
  run.evolution->InitialModelFromFixedPointsOn();
  run.evolution->Update();
  EXPECT_TRUE(run.evolution->GetConverged());
  const double dice = itk::LabelImageDice(run.evolution->GetLabelImage(), picture.truth);
  double       farthest = 0.0;
  for (const auto & point : polygonCase.polygon)
  {
    farthest = std::max(farthest, NearestNodeDistance<2>(run.evolution->GetOutput(), point));
  }
  EXPECT_GT(dice, 0.98);
  EXPECT_LT(farthest, 1e-4) << "each point is a vertex of the result";
  // Before they became vertices the result passed within two cells of each point (1.39 at the concave corner).
  for (const double distance : run.evolution->GetFixedPointDistances())
  {
    EXPECT_LT(distance, 2.0);
  }
  const auto measures = itk::TSurfacesMeshMeasures<2>::Compute(run.evolution->GetOutput());
  EXPECT_EQ(measures.components, 1u);
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented) << measures.problem;

  // Without the polygon the fixed points alone start nothing.
  auto unseeded = MakePipeline<2>(picture.image, {});
  AddFixedPoints<2>(unseeded.evolution, polygonCase.polygon);
  EXPECT_THROW(unseeded.evolution->Update(), itk::ExceptionObject);
}

TEST(TSurfaceConstraints, ImpossiblePolygonsOfFixedPointsAreErrors)
{
  const auto picture = Draw<2>(Ball<2>({ 40.0, 40.0 }, 15.0), 80);
  auto       expectError =
    [&picture](const std::vector<Point<2>> & points, const std::string & fragment, bool withSeed = false) {
      auto pipeline = MakePipeline<2>(picture.image, {});
      if (withSeed)
      {
        pipeline.evolution->SetSeedPoints({ MakePoint<2>({ 40.0, 40.0 }) });
      }
      AddFixedPoints<2>(pipeline.evolution, points);
      pipeline.evolution->InitialModelFromFixedPointsOn();
      ExpectUpdateFails<2>(pipeline.evolution, fragment);
    };
  const std::vector<Point<2>> square{ MakePoint<2>({ 32.0, 32.0 }),
                                      MakePoint<2>({ 48.0, 32.0 }),
                                      MakePoint<2>({ 48.0, 48.0 }),
                                      MakePoint<2>({ 32.0, 48.0 }) };
  expectError({ square[0], square[1] }, "at least 3 points");
  expectError({ square[0], square[2], square[1], square[3] }, "crosses itself");
  // Three points along one line fold the polygon back on itself.
  expectError({ MakePoint<2>({ 32.0, 40.0 }), MakePoint<2>({ 48.0, 40.0 }), MakePoint<2>({ 40.0, 40.0 }) },
              "crosses itself");
  // A sliver between two rows of grid vertices.
  expectError({ MakePoint<2>({ 36.2, 40.3 }), MakePoint<2>({ 44.2, 40.3 }), MakePoint<2>({ 40.2, 40.7 }) },
              "holds no vertex of the grid");
  expectError(square, "give no seed points", true);

  const auto picture3D = Draw<3>(Ball<3>({ 20.0, 20.0, 20.0 }, 8.0), 40);
  auto       pipeline3D = MakePipeline<3>(picture3D.image, {});
  AddFixedPoints<3>(
    pipeline3D.evolution,
    { MakePoint<3>({ 16.0, 16.0, 20.0 }), MakePoint<3>({ 24.0, 16.0, 20.0 }), MakePoint<3>({ 20.0, 24.0, 20.0 }) });
  pipeline3D.evolution->InitialModelFromFixedPointsOn();
  EXPECT_THROW(pipeline3D.evolution->Update(), itk::ExceptionObject);
}
