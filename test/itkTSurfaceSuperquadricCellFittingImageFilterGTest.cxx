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

// The superelliptic blend of cells (itkSuperquadricCellBlend.h) against closed forms, and the cell-fitting
// filter (itkTSurfaceSuperquadricCellFittingImageFilter.h) composed with the module's speed and edge filters.

#include "itkPhantomImageSource.h"
#include "itkPhantomShape.h"
#include "itkPhantomSuperquadricImage.h"
#include "itkSuperquadricCellBlend.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceImageToMeshFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfaceSuperquadricCellFittingImageFilter.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "gtest/gtest.h"

#include <cmath>
#include <random>

namespace
{
using Cell2 = itk::SuperquadricCell<2>;
using Blend2 = itk::SuperquadricCellBlend<2>;
using ImageType = itk::Image<float, 2>;
using MaskType = itk::Image<unsigned char, 2>;
using CellFilter = itk::TSurfaceSuperquadricCellFittingImageFilter<ImageType>;

double
LatticeArea(const Blend2 & blend, double halfWidth, int n)
{
  const double step = 2.0 * halfWidth / n;
  int          inside = 0;
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      inside += blend.IsInside(Eigen::Vector2d(-halfWidth + (i + 0.5) * step, -halfWidth + (j + 0.5) * step)) ? 1 : 0;
    }
  }
  return inside * step * step;
}

Cell2
Ellipse(double x, double y, double a, double b, double angle, double eps = 1.0)
{
  Cell2 cell;
  cell.SetCenter(Eigen::Vector2d(x, y));
  cell.SetAngle(angle);
  cell.SetSemiAxes(Eigen::Vector2d(a, b));
  cell.SetSquareness(Cell2::ProfileType::Constant(eps));
  return cell;
}

/** A noisy two-valued phantom of `cells` on an oblique, anisotropic grid, and its speed and edge force. */
struct Phantom
{
  ImageType::Pointer                                     image;
  ImageType::Pointer                                     speed;
  itk::Image<itk::CovariantVector<float, 2>, 2>::Pointer edge;
};

Phantom
MakePhantom(const std::vector<Cell2> & cells)
{
  itk::PhantomSuperquadricImage<2> phantom;
  phantom.size.Fill(80);
  phantom.spacing[0] = 0.8;
  phantom.spacing[1] = 1.1;
  phantom.direction[0][0] = std::cos(0.3);
  phantom.direction[0][1] = -std::sin(0.3);
  phantom.direction[1][0] = std::sin(0.3);
  phantom.direction[1][1] = std::cos(0.3);
  phantom.origin[0] = -25.0;
  phantom.origin[1] = -40.0;
  phantom.cells = cells;
  phantom.noiseStandardDeviation = 15.0;
  Phantom result;
  result.image = phantom.Make();
  auto speed = itk::TSurfaceInflationSpeedImageFilter<ImageType>::New();
  speed->SetInput(result.image);
  speed->SetMean(200.0);
  speed->SetStandardDeviation(15.0);
  speed->SetK(5.0);
  speed->SetSmoothingSigma(0.8);
  speed->Update();
  auto edge = itk::TSurfaceEdgePotentialImageFilter<ImageType>::New();
  edge->SetInput(result.image);
  edge->SetSigma(0.8);
  edge->Update();
  result.speed = speed->GetOutput();
  result.edge = edge->GetOutput();
  return result;
}

itk::Point<double, 2>
At(double x, double y)
{
  itk::Point<double, 2> point;
  point[0] = x;
  point[1] = y;
  return point;
}
} // namespace

// One cell: the blend is the cell. n coincident cells: B = n^(-1/rho) F, whose inside is the cell swollen by
// lambda = n^(eps/(2 rho)) along its rays, of area lambda^2 times the cell's.
TEST(SuperquadricCellBlend, MatchesItsClosedFormsForCoincidentCells)
{
  const Cell2  cell = Ellipse(1.0, -2.0, 6.0, 3.0, 0.4, 0.6);
  const Blend2 single({ cell }, 4.0);
  for (int k = 0; k < 50; ++k)
  {
    const Eigen::Vector2d point(1.0 + 8.0 * std::sin(0.7 * k), -2.0 + 5.0 * std::cos(1.3 * k));
    EXPECT_NEAR(single.Evaluate(point), cell.InsideOutside(point), 1e-12 * cell.InsideOutside(point));
  }
  const double          rho = 3.0;
  const Blend2          triple({ cell, cell, cell }, rho);
  const Eigen::Vector2d point(2.0, -1.0);
  EXPECT_NEAR(triple.Evaluate(point), std::pow(3.0, -1.0 / rho) * cell.InsideOutside(point), 1e-12);
  const double ellipseArea = 4.0 * 18.0 * std::pow(std::tgamma(1.3), 2) / std::tgamma(1.6);
  const double lambda = std::pow(3.0, 0.6 / (2.0 * rho));
  EXPECT_NEAR(LatticeArea(triple, 12.0, 1200) / (lambda * lambda * ellipseArea), 1.0, 3e-3);
}

// A tight blend of two overlapping disks is their union: 2 pi r^2 minus the lens 2 r^2 acos(d / 2r) -
// (d / 2) sqrt(4 r^2 - d^2); a loose one is larger, and the bounding box holds the whole blend.
TEST(SuperquadricCellBlend, TightBlendIsTheUnion)
{
  const double r = 4.0, d = 5.0;
  const Cell2  first = Cell2::Ball(Eigen::Vector2d(-0.5 * d, 0.0), r);
  const Cell2  second = Cell2::Ball(Eigen::Vector2d(0.5 * d, 0.0), r);
  const double lens = 2.0 * r * r * std::acos(d / (2.0 * r)) - 0.5 * d * std::sqrt(4.0 * r * r - d * d);
  const double unionArea = 2.0 * M_PI * r * r - lens;
  EXPECT_NEAR(LatticeArea(Blend2({ first, second }, 200.0), 10.0, 1000) / unionArea, 1.0, 3e-3);
  const Blend2 loose({ first, second }, 2.0);
  EXPECT_GT(LatticeArea(loose, 10.0, 1000), 1.02 * unionArea);
  Eigen::Vector2d lowest, highest;
  loose.BoundingBox(lowest, highest);
  for (int i = 0; i < 400; ++i)
  {
    for (int j = 0; j < 400; ++j)
    {
      const Eigen::Vector2d point(-10.0 + 0.05 * i, -10.0 + 0.05 * j);
      if (loose.IsInside(point))
      {
        EXPECT_TRUE((point.array() >= lowest.array()).all() && (point.array() <= highest.array()).all()) << point;
      }
    }
  }
}

// Two cells joined at their tips (a V), one seed in each: each cell is recovered, and the blended seed mask
// covers the phantom's truth (Dice >= 0.95) on the speed image's grid. (Where true cells overlap much, the
// fitted cells share the overlap instead, since each excludes the others' interiors.)
TEST(TSurfaceSuperquadricCellFittingImageFilter, FitsTwoCellsAndBlendsThem)
{
  const std::vector<Cell2> truth = { Ellipse(0.0, 0.0, 6.0, 16.0, 0.3), Ellipse(14.5, -10.3, 5.0, 12.0, -1.1) };
  const Phantom            phantom = MakePhantom(truth);
  auto                     filter = CellFilter::New();
  filter->SetInput(phantom.speed);
  filter->SetEdgeForceImage(phantom.edge);
  filter->SetFitTapering(false);
  filter->SetFitBending(false);
  filter->AddSeed(At(0.5, 3.0));
  filter->AddSeed(At(16.0, -9.0));
  filter->SetBlendTightness(8.0);
  filter->Update();
  const auto & cells = filter->GetCells();
  ASSERT_EQ(cells.size(), 2u);
  for (unsigned int k = 0; k < 2; ++k)
  {
    std::cout << "truth " << truth[k] << "\nfitted " << cells[k] << std::endl;
    EXPECT_LT((cells[k].GetCenter() - truth[k].GetCenter()).norm(), 1.0) << k;
    // Measured: 15.9 for 16 and 12.0 for 12 (the joint is shared, the edge force places both tips).
    EXPECT_NEAR(cells[k].GetSemiAxes().maxCoeff(), truth[k].GetSemiAxes().maxCoeff(), 1.0) << k;
    EXPECT_NEAR(cells[k].GetSemiAxes().minCoeff(), truth[k].GetSemiAxes().minCoeff(), 0.6) << k;
  }
  const MaskType * mask = filter->GetOutput();
  EXPECT_EQ(mask->GetOrigin(), phantom.speed->GetOrigin());
  EXPECT_EQ(mask->GetSpacing(), phantom.speed->GetSpacing());
  EXPECT_EQ(mask->GetDirection(), phantom.speed->GetDirection());
  EXPECT_EQ(mask->GetLargestPossibleRegion(), phantom.speed->GetLargestPossibleRegion());
  std::size_t both = 0, inMask = 0, inTruth = 0;
  for (itk::ImageRegionConstIteratorWithIndex<MaskType> it(mask, mask->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    itk::Point<double, 2> point;
    mask->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    const Eigen::Vector2d at(point[0], point[1]);
    const bool            inside = truth[0].IsInside(at) || truth[1].IsInside(at);
    both += (inside && it.Get() != 0) ? 1 : 0;
    inMask += it.Get() != 0 ? 1 : 0;
    inTruth += inside ? 1 : 0;
  }
  const double dice = 2.0 * both / static_cast<double>(inMask + inTruth);
  std::cout << "Dice of the blended seed mask: " << dice << std::endl;
  EXPECT_GE(dice, 0.95);
}

TEST(TSurfaceSuperquadricCellFittingImageFilter, BadInputGivesOneClearError)
{
  const Phantom phantom = MakePhantom({ Ellipse(0.0, 0.0, 6.0, 10.0, 0.0) });
  auto          filter = CellFilter::New();
  filter->SetInput(phantom.speed);
  auto expectError = [&filter](const char * words) {
    try
    {
      filter->Update();
      ADD_FAILURE() << "no error; expected one with '" << words << "'";
    }
    catch (const itk::ExceptionObject & error)
    {
      EXPECT_NE(std::string(error.GetDescription()).find(words), std::string::npos) << error.GetDescription();
    }
  };
  expectError("at least one seed");
  filter->AddSeed(At(500.0, 0.0));
  expectError("outside the image");
  filter->SetSeeds({ At(0.0, 0.0), At(1.0, 1.0) });
  filter->SetMaximumNumberOfCells(1);
  expectError("at most 1 cells");
  filter->SetMaximumNumberOfCells(4);
  filter->SetBlendTightness(-1.0);
  expectError("blend tightness");
}

namespace
{
double
Dice(const MaskType * first, const MaskType * second)
{
  std::size_t                             both = 0, sum = 0;
  itk::ImageRegionConstIterator<MaskType> a(first, first->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<MaskType> b(second, second->GetLargestPossibleRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    both += (a.Get() != 0 && b.Get() != 0) ? 1 : 0;
    sum += (a.Get() != 0 ? 1 : 0) + (b.Get() != 0 ? 1 : 0);
  }
  return 2.0 * both / static_cast<double>(sum);
}
} // namespace

// Growing and splitting (thesis 5.2.4): a Y of three thick tubes (the test support's own tubes, its own
// rasteriser, noise, an oblique anisotropic grid) from one seed at the junction: the seed cell takes one arm,
// the protrusions of its skin seed children in the two others; the blend seeds a T-snake that covers the Y.
TEST(TSurfaceSuperquadricCellFittingImageFilter, GrowsAndSplitsAlongAY)
{
  using Shape = itk::PhantomShape<2>;
  using Source = itk::PhantomImageSource<ImageType>;
  Shape::Pointer y = Shape::New();
  for (const double angle : { 0.5 * M_PI, 0.5 * M_PI + 2.0 * M_PI / 3.0, 0.5 * M_PI - 2.0 * M_PI / 3.0 })
  {
    Shape::PointType centre, end;
    centre.Fill(0.0);
    end[0] = 26.0 * std::cos(angle);
    end[1] = 26.0 * std::sin(angle);
    y = Shape::Union(y, Shape::Tube({ centre, end }, 5.0));
  }
  auto source = Source::New();
  source->SetShape(y);
  itk::Size<2> size = { { 80, 72 } };
  source->SetSize(size);
  ImageType::SpacingType spacing;
  spacing[0] = 0.9;
  spacing[1] = 1.0;
  source->SetSpacing(spacing);
  ImageType::DirectionType direction;
  direction[0][0] = std::cos(0.2);
  direction[0][1] = -std::sin(0.2);
  direction[1][0] = std::sin(0.2);
  direction[1][1] = std::cos(0.2);
  source->SetDirection(direction);
  ImageType::PointType origin;
  origin[0] = -28.0;
  origin[1] = -42.0;
  source->SetOrigin(origin);
  source->SetInsideValue(200.0);
  source->SetOutsideValue(50.0);
  source->SetNoiseStandardDeviation(15.0);
  source->Update();

  auto speed = itk::TSurfaceInflationSpeedImageFilter<ImageType>::New();
  speed->SetInput(source->GetOutput());
  speed->SetMean(200.0);
  speed->SetStandardDeviation(15.0);
  speed->SetK(5.0);
  speed->SetSmoothingSigma(0.9);
  auto edge = itk::TSurfaceEdgePotentialImageFilter<ImageType>::New();
  edge->SetInput(source->GetOutput());
  edge->SetSigma(0.9);
  auto cells = CellFilter::New();
  cells->SetInput(speed->GetOutput());
  cells->SetEdgeForceImage(edge->GetOutput());
  cells->AddSeed(At(1.0, 1.0));
  cells->SetGrowAndSplit(true);
  cells->SetMaximumNumberOfCells(6);
  cells->SetFitTapering(false);
  cells->SetFitBending(false);
  cells->SetBlendTightness(8.0);
  cells->Update();
  const auto & fitted = cells->GetCells();
  for (std::size_t k = 0; k < fitted.size(); ++k)
  {
    std::cout << "cell " << k << " (parent " << cells->GetCellParents()[k] << "): " << fitted[k] << std::endl;
  }
  ASSERT_GE(fitted.size(), 3u);
  EXPECT_EQ(cells->GetCellParents()[0], -1);
  for (std::size_t k = 1; k < fitted.size(); ++k)
  {
    const int parent = cells->GetCellParents()[k];
    ASSERT_GE(parent, 0);
    EXPECT_LT(parent, static_cast<int>(k));
    // The point-to-point constraint (App. C.2): the child's skin passes within the anchor's tolerance (one
    // spacing) of a node of its parent's skin, here within 1.5 spacings of the parent's sampled skin.
    // Named: a range over a temporary's GetNodes() would outlive the temporary.
    const itk::SuperquadricCellSkin<2> childSkin(fitted[k], 256), parentSkin(fitted[parent], 256);
    double                             closest = 1e30;
    for (const auto & node : childSkin.GetNodes())
    {
      for (const auto & other : parentSkin.GetNodes())
      {
        closest = std::min(closest, (node - other).norm());
      }
    }
    EXPECT_LT(closest, 1.35) << "child " << k;
  }
  // Each arm's far half holds a cell's centre.
  for (const double angle : { 0.5 * M_PI, 0.5 * M_PI + 2.0 * M_PI / 3.0, 0.5 * M_PI - 2.0 * M_PI / 3.0 })
  {
    const Eigen::Vector2d direction2(std::cos(angle), std::sin(angle));
    const bool            held = std::any_of(fitted.begin(), fitted.end(), [&](const Cell2 & cell) {
      const double along = cell.GetCenter().dot(direction2);
      const double across = (cell.GetCenter() - along * direction2).norm();
      return along > 6.0 && across < 3.0;
    });
    EXPECT_TRUE(held) << "no cell along the arm at " << angle;
  }
  const double blendDice = Dice(cells->GetOutput(), source->GetMask());
  std::cout << fitted.size() << " cells; Dice of the blended seed mask " << blendDice << std::endl;
  EXPECT_GE(blendDice, 0.93); // measured 0.964

  auto evolution = itk::TSurfaceImageToMeshFilter<ImageType>::New();
  evolution->SetInput(speed->GetOutput());
  evolution->SetEdgeForceImage(edge->GetOutput());
  evolution->SetEdgePotentialImage(edge->GetPotential());
  evolution->SetSeedMask(cells->GetOutput());
  evolution->Update();
  const double modelDice = Dice(evolution->GetLabelImage(), source->GetMask());
  std::cout << "Dice of the T-snake seeded by the blend " << modelDice << std::endl;
  EXPECT_GE(modelDice, 0.95); // measured 0.985
}

// The same in 3D (thesis 6.3.2): a Y of three tubes in a tilted plane, one seed, superellipsoidal cells.
TEST(TSurfaceSuperquadricCellFittingImageFilter, GrowsAndSplitsAlongAY3D)
{
  using Image3 = itk::Image<float, 3>;
  using Mask3 = itk::Image<unsigned char, 3>;
  using Shape = itk::PhantomShape<3>;
  using Source = itk::PhantomImageSource<Image3>;
  const Eigen::Vector3d        normal = Eigen::Vector3d(0.3, 1.0, 0.2).normalized();
  const Eigen::Vector3d        first = normal.cross(Eigen::Vector3d::UnitX()).normalized();
  const Eigen::Vector3d        second = normal.cross(first);
  std::vector<Eigen::Vector3d> arms;
  Shape::Pointer               y = Shape::New();
  for (const double angle : { 0.0, 2.0 * M_PI / 3.0, 4.0 * M_PI / 3.0 })
  {
    arms.push_back(std::cos(angle) * first + std::sin(angle) * second);
    Shape::PointType centre, end;
    centre.Fill(0.0);
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      end[axis] = 20.0 * arms.back()[axis];
    }
    y = Shape::Union(y, Shape::Tube({ centre, end }, 4.5));
  }
  auto source = Source::New();
  source->SetShape(y);
  itk::Size<3> size = { { 48, 48, 44 } };
  source->SetSize(size);
  Image3::SpacingType spacing;
  spacing[0] = 1.0;
  spacing[1] = 1.0;
  spacing[2] = 1.1;
  source->SetSpacing(spacing);
  Image3::PointType origin;
  origin.Fill(-24.0);
  source->SetOrigin(origin);
  source->SetInsideValue(200.0);
  source->SetOutsideValue(50.0);
  source->SetNoiseStandardDeviation(15.0);
  source->Update();
  auto speed = itk::TSurfaceInflationSpeedImageFilter<Image3>::New();
  speed->SetInput(source->GetOutput());
  speed->SetMean(200.0);
  speed->SetStandardDeviation(15.0);
  speed->SetK(5.0);
  speed->SetSmoothingSigma(1.0);
  auto edge = itk::TSurfaceEdgePotentialImageFilter<Image3>::New();
  edge->SetInput(source->GetOutput());
  edge->SetSigma(1.0);
  auto cells = itk::TSurfaceSuperquadricCellFittingImageFilter<Image3>::New();
  cells->SetInput(speed->GetOutput());
  cells->SetEdgeForceImage(edge->GetOutput());
  itk::Point<double, 3> seed;
  seed.Fill(0.5);
  cells->AddSeed(seed);
  cells->SetGrowAndSplit(true);
  cells->SetMaximumNumberOfCells(6);
  cells->SetFitTapering(false);
  cells->SetFitBending(false);
  cells->SetBlendTightness(8.0);
  cells->Update();
  const auto & fitted = cells->GetCells();
  for (std::size_t k = 0; k < fitted.size(); ++k)
  {
    std::cout << "cell " << k << " (parent " << cells->GetCellParents()[k] << "): " << fitted[k] << std::endl;
  }
  ASSERT_GE(fitted.size(), 3u);
  for (const Eigen::Vector3d & arm : arms)
  {
    const bool held = std::any_of(fitted.begin(), fitted.end(), [&](const itk::SuperquadricCell<3> & cell) {
      const double along = cell.GetCenter().dot(arm);
      return along > 5.0 && (cell.GetCenter() - along * arm).norm() < 3.0;
    });
    EXPECT_TRUE(held) << "no cell along the arm " << arm.transpose();
  }
  std::size_t                          both = 0, sum = 0;
  itk::ImageRegionConstIterator<Mask3> a(cells->GetOutput(), cells->GetOutput()->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<Mask3> b(source->GetMask(), source->GetMask()->GetLargestPossibleRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    both += (a.Get() != 0 && b.Get() != 0) ? 1 : 0;
    sum += (a.Get() != 0 ? 1 : 0) + (b.Get() != 0 ? 1 : 0);
  }
  const double dice = 2.0 * both / static_cast<double>(sum);
  std::cout << fitted.size() << " cells; Dice of the blended seed mask " << dice << std::endl;
  EXPECT_GE(dice, 0.88); // measured 0.906
}

// The neck rule of SuperquadricCellGrowth: a disk of radius 11 joined to a disk of radius 13 of the same intensity
// by a bridge 7 wide, seeded in the first. Without the rule a child grows through the bridge and fills the far
// disk; with it (the default ratio 2.5: 13 > 2.5 x 3.5) the far disk is no child of the first.
TEST(TSurfaceSuperquadricCellFittingImageFilter, AChildWiderThanItsNeckIsNotKept)
{
  using Shape = itk::PhantomShape<2>;
  using Source = itk::PhantomImageSource<ImageType>;
  Shape::PointType near, far, bridgeStart, bridgeEnd;
  near[0] = -16.0;
  near[1] = 0.0;
  far[0] = 16.0;
  far[1] = 0.0;
  bridgeStart[0] = -7.0;
  bridgeStart[1] = 0.0;
  bridgeEnd[0] = 5.0;
  bridgeEnd[1] = 0.0;
  const auto dumbbell = Shape::Union(Shape::Union(Shape::Ball(near, 11.0), Shape::Ball(far, 13.0)),
                                     Shape::Tube({ bridgeStart, bridgeEnd }, 3.5));
  auto       source = Source::New();
  source->SetShape(dumbbell);
  itk::Size<2> size = { { 80, 44 } };
  source->SetSize(size);
  ImageType::PointType origin;
  origin[0] = -40.0;
  origin[1] = -22.0;
  source->SetOrigin(origin);
  source->SetInsideValue(200.0);
  source->SetOutsideValue(50.0);
  source->SetNoiseStandardDeviation(15.0);
  source->Update();
  auto speed = itk::TSurfaceInflationSpeedImageFilter<ImageType>::New();
  speed->SetInput(source->GetOutput());
  speed->SetMean(200.0);
  speed->SetStandardDeviation(15.0);
  speed->SetK(5.0);
  speed->SetSmoothingSigma(1.0);
  auto edge = itk::TSurfaceEdgePotentialImageFilter<ImageType>::New();
  edge->SetInput(source->GetOutput());
  edge->SetSigma(1.0);

  auto cellsWithNeckRatio = [&](double ratio) {
    auto cells = CellFilter::New();
    cells->SetInput(speed->GetOutput());
    cells->SetEdgeForceImage(edge->GetOutput());
    cells->AddSeed(At(-17.0, 1.0));
    cells->SetGrowAndSplit(true);
    cells->SetMaximumNumberOfCells(4);
    cells->SetMaximumNeckRatio(ratio);
    cells->Update();
    return cells->GetCells();
  };
  auto inFarDisk = [&](const std::vector<Cell2> & cells) {
    return std::count_if(cells.begin(), cells.end(), [&](const Cell2 & cell) {
      return (cell.GetCenter() - Eigen::Vector2d(16.0, 0.0)).norm() < 8.0;
    });
  };
  const auto unruled = cellsWithNeckRatio(0.0);
  const auto ruled = cellsWithNeckRatio(2.5);
  std::cout << unruled.size() << " cells without the neck rule, " << ruled.size() << " with it" << std::endl;
  EXPECT_GE(inFarDisk(unruled), 1) << "without the rule a child should fill the far disk";
  EXPECT_EQ(inFarDisk(ruled), 0);
  ASSERT_GE(ruled.size(), 1u);
  EXPECT_LT((ruled.front().GetCenter() - Eigen::Vector2d(-16.0, 0.0)).norm(), 1.5);
}

// Thesis 7.2.2: a tube whose brightness falls from 200 to 90 along its 100 pixels (background 40, noise 5), seeded
// at its bright end, with the statistics of the bright end (mean 200, standard deviation 10, k 2.5: 175 to 225).
// Children that inherit the model stop where the tube gets darker than 175; children that fit with the mean their
// parent saw where they protrude follow it towards the dark end.
TEST(TSurfaceSuperquadricCellFittingImageFilter, ChildrenThatAdaptTheirStatisticsFollowADriftingBrightness)
{
  auto         image = ImageType::New();
  itk::Size<2> size = { { 120, 30 } };
  image->SetRegions(size);
  ImageType::SpacingType spacing;
  spacing[0] = 1.0;
  spacing[1] = 0.9;
  image->SetSpacing(spacing);
  image->Allocate();
  std::mt19937                     random(7);
  std::normal_distribution<double> noise(0.0, 5.0);
  auto                             tube = MaskType::New();
  tube->CopyInformation(image);
  tube->SetRegions(size);
  tube->Allocate();
  itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    ImageType::PointType point;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    const bool inside = point[0] >= 10.0 && point[0] <= 110.0 && std::abs(point[1] - 13.0) <= 4.5;
    tube->SetPixel(it.GetIndex(), inside ? 1 : 0);
    it.Set(static_cast<float>((inside ? 200.0 - 110.0 * (point[0] - 10.0) / 100.0 : 40.0) + noise(random)));
  }
  auto speed = itk::TSurfaceInflationSpeedImageFilter<ImageType>::New();
  speed->SetInput(image);
  speed->SetMean(200.0);
  speed->SetStandardDeviation(10.0);
  speed->SetK(2.5);
  speed->SetSmoothingSigma(0.0);
  speed->Update();

  auto covered = [&](bool adapt) {
    auto cells = CellFilter::New();
    cells->SetInput(speed->GetOutput());
    cells->AddSeed(At(16.0, 13.0));
    cells->SetGrowAndSplit(true);
    cells->SetMaximumNumberOfCells(8);
    cells->SetFitTapering(false);
    cells->SetFitBending(false);
    if (adapt)
    {
      cells->SetAdaptiveChildStatistics(image, 200.0, 10.0, 2.5);
    }
    cells->Update();
    for (std::size_t k = 0; k < cells->GetCells().size(); ++k)
    {
      std::cout << (adapt ? "adapted" : "inherited") << " cell " << k << ": " << cells->GetCells()[k]
                << (adapt ? " mean " + std::to_string(cells->GetCellStatistics()[k].mean) : std::string()) << std::endl;
    }
    if (adapt)
    {
      EXPECT_EQ(cells->GetCellStatistics().size(), cells->GetCells().size());
    }
    // The share of the tube's length under the blend, along its axis.
    unsigned int reached = 0;
    for (unsigned int x = 10; x <= 110; ++x)
    {
      MaskType::IndexType index = { { static_cast<long>(x), static_cast<long>(std::lround(13.0 / 0.9)) } };
      reached += cells->GetOutput()->GetPixel(index) != 0 ? 1 : 0;
    }
    return reached / 101.0;
  };
  const double inherited = covered(false);
  const double adapted = covered(true);
  std::cout << "tube axis under the blend: inherited " << inherited << ", adapted " << adapted << std::endl;
  EXPECT_LT(inherited, 0.5);
  EXPECT_GT(adapted, 0.8);
}
