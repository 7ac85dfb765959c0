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

// Adaptive intensity statistics (issue 16, item 7): mu and sigma re-estimated locally so that a model follows
// an object whose brightness drifts across the image, segmented through the whole pipeline.

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceImageToMeshFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfacesLocalIntensityStatistics.h"

#include "itkLabelImageOverlap.h"

#include "gtest/gtest.h"

#include <cmath>
#include <random>

namespace
{
template <unsigned int D>
using FloatImageOf = itk::Image<float, D>;
template <unsigned int D>
using MaskImageOf = itk::Image<unsigned char, D>;
using FloatImage = FloatImageOf<2>;
using MaskImage = MaskImageOf<2>;
using SpeedFilter = itk::TSurfaceInflationSpeedImageFilter<FloatImage>;

/** How the phantom's brightness changes from left (x = 0) to right (x = 1, as a fraction of the width). */
struct Brightness
{
  double insideLeft, insideRight, outsideLeft, outsideRight;
};

template <unsigned int D>
struct PhantomOf
{
  typename FloatImageOf<D>::Pointer image;
  typename MaskImageOf<D>::Pointer  truth;
  typename MaskImageOf<D>::Pointer  seed;
};
using Phantom = PhantomOf<2>;

/** An ellipse across most of a 128 x 96 image (spacing 0.8 x 1, so that physical units matter), its brightness
 * `ramp` from left to right, white noise of deviation 8; optionally a disc touching its lower edge, 50 below the
 * ellipse's brightness (six deviations: a neighbour of clearly different intensity), which is not in the truth.
 * The seed is a disc of radius 6 near the left end. */
Phantom
MakePhantom(const Brightness & ramp, double neighbour)
{
  FloatImage::SizeType    size{ { 128, 96 } };
  FloatImage::SpacingType spacing;
  spacing[0] = 0.8;
  spacing[1] = 1.0;
  Phantom phantom{ FloatImage::New(), MaskImage::New(), MaskImage::New() };
  for (itk::ImageBase<2> * image : std::initializer_list<itk::ImageBase<2> *>{
         phantom.image.GetPointer(), phantom.truth.GetPointer(), phantom.seed.GetPointer() })
  {
    image->SetRegions(size);
    image->SetSpacing(spacing);
  }
  phantom.image->Allocate();
  phantom.truth->Allocate();
  phantom.seed->Allocate();
  const double                                  width = 0.8 * 127.0;
  std::mt19937                                  generator(11);
  std::normal_distribution<>                    noise(0.0, 8.0);
  itk::ImageRegionIteratorWithIndex<FloatImage> pixel(phantom.image, phantom.image->GetBufferedRegion());
  for (; !pixel.IsAtEnd(); ++pixel)
  {
    FloatImage::PointType point;
    phantom.image->TransformIndexToPhysicalPoint(pixel.GetIndex(), point);
    const double fraction = point[0] / width;
    const double ex = (point[0] - 51.0) / 43.0, ey = (point[1] - 44.0) / 22.0;
    const bool   inside = ex * ex + ey * ey <= 1.0;
    const double dx = point[0] - 51.0, dy = point[1] - 80.0;
    const bool   inNeighbour = neighbour != 0.0 && !inside && dx * dx + dy * dy <= 15.0 * 15.0;
    const double insideValue = ramp.insideLeft + (ramp.insideRight - ramp.insideLeft) * fraction;
    double       value = ramp.outsideLeft + (ramp.outsideRight - ramp.outsideLeft) * fraction;
    value = inside ? insideValue : (inNeighbour ? insideValue + neighbour : value);
    pixel.Set(static_cast<float>(value + noise(generator)));
    phantom.truth->SetPixel(pixel.GetIndex(), inside ? 1 : 0);
    const double sx = point[0] - 16.0, sy = point[1] - 44.0;
    phantom.seed->SetPixel(pixel.GetIndex(), sx * sx + sy * sy <= 36.0 ? 1 : 0);
  }
  return phantom;
}

/** The whole pipeline, mu and sigma estimated from the seed region as the tool's --estimate-statistics does,
 * k = 2.5, intensity smoothing 1; `radius` is AdaptiveStatisticsRadius. Returns the Dice of the label image. */
template <unsigned int D>
double
SegmentedDice(const PhantomOf<D> & phantom, double radius, unsigned int * rounds = nullptr)
{
  auto speed = itk::TSurfaceInflationSpeedImageFilter<FloatImageOf<D>>::New();
  speed->SetInput(phantom.image);
  speed->EstimateStatistics(phantom.image, phantom.seed);
  speed->SetK(2.5);
  speed->SetSmoothingSigma(1.0);
  speed->SetAdaptiveStatisticsRadius(radius);
  auto edge = itk::TSurfaceEdgePotentialImageFilter<FloatImageOf<D>>::New();
  edge->SetInput(phantom.image);
  edge->SetSigma(1.0);
  auto evolution = itk::TSurfaceImageToMeshFilter<FloatImageOf<D>>::New();
  evolution->SetInput(speed->GetOutput());
  evolution->SetEdgeForceImage(edge->GetOutput());
  evolution->SetEdgePotentialImage(edge->GetPotential());
  evolution->SetSeedMask(phantom.seed);
  evolution->Update();
  if (rounds != nullptr)
  {
    *rounds = speed->GetAdaptiveStatisticsRounds();
  }
  return itk::LabelImageDice(evolution->GetLabelImage(), phantom.truth);
}

/** 3D: an ellipsoid (semi-axes 26, 12, 10 physical) across a 64 x 32 x 20 image of spacing 1 x 1 x 1.5 in a rotated
 * frame (direction: 0.3 rad about the third axis), inside 200 -> 120 and outside 50 -> 0 along the ellipsoid's long
 * axis, noise 8; the seed is a ball of radius 4 near its bright end. */
PhantomOf<3>
MakeRampEllipsoid()
{
  using Image3 = FloatImageOf<3>;
  Image3::SizeType    size{ { 64, 32, 20 } };
  Image3::SpacingType spacing;
  spacing[0] = 1.0;
  spacing[1] = 1.0;
  spacing[2] = 1.5;
  Image3::DirectionType direction;
  direction.SetIdentity();
  direction[0][0] = std::cos(0.3);
  direction[0][1] = -std::sin(0.3);
  direction[1][0] = std::sin(0.3);
  direction[1][1] = std::cos(0.3);
  PhantomOf<3> phantom{ Image3::New(), MaskImageOf<3>::New(), MaskImageOf<3>::New() };
  for (itk::ImageBase<3> * image : std::initializer_list<itk::ImageBase<3> *>{
         phantom.image.GetPointer(), phantom.truth.GetPointer(), phantom.seed.GetPointer() })
  {
    image->SetRegions(size);
    image->SetSpacing(spacing);
    image->SetDirection(direction);
  }
  phantom.image->Allocate();
  phantom.truth->Allocate();
  phantom.seed->Allocate();
  // The ellipsoid's centre, at the image's centre, and its long axis, the image's first axis (rotated).
  Image3::PointType centre;
  phantom.image->TransformContinuousIndexToPhysicalPoint(
    itk::ContinuousIndex<double, 3>(std::array<double, 3>{ { 31.5, 15.5, 9.5 } }.data()), centre);
  std::mt19937                              generator(13);
  std::normal_distribution<>                noise(0.0, 8.0);
  itk::ImageRegionIteratorWithIndex<Image3> pixel(phantom.image, phantom.image->GetBufferedRegion());
  for (; !pixel.IsAtEnd(); ++pixel)
  {
    Image3::PointType point;
    phantom.image->TransformIndexToPhysicalPoint(pixel.GetIndex(), point);
    // Coordinates along the image's own axes, relative to the centre.
    double local[3];
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      local[axis] = 0.0;
      for (unsigned int k = 0; k < 3; ++k)
      {
        local[axis] += direction[k][axis] * (point[k] - centre[k]);
      }
    }
    const double e = std::pow(local[0] / 26.0, 2) + std::pow(local[1] / 12.0, 2) + std::pow(local[2] / 10.0, 2);
    const bool   inside = e <= 1.0;
    const double fraction = (local[0] + 32.0) / 64.0;
    const double value = inside ? 200.0 - 80.0 * fraction : 50.0 - 50.0 * fraction;
    pixel.Set(static_cast<float>(value + noise(generator)));
    phantom.truth->SetPixel(pixel.GetIndex(), inside ? 1 : 0);
    const double s = std::pow(local[0] + 18.0, 2) + local[1] * local[1] + local[2] * local[2];
    phantom.seed->SetPixel(pixel.GetIndex(), s <= 16.0 ? 1 : 0);
  }
  return phantom;
}
} // namespace

TEST(TSurfaceAdaptiveStatistics, ADriftingObjectIsFollowedThatTheGlobalModelLoses)
{
  // Inside 200 -> 120 and outside 50 -> 0 from left to right: the seed (near x = 16) sees about 187, and the
  // global model (k sigma about 20) rejects the object beyond about a third of its length.
  const Phantom phantom = MakePhantom({ 200.0, 120.0, 50.0, 0.0 }, 0.0);
  unsigned int  rounds = 0;
  const double  global = SegmentedDice<2>(phantom, 0.0);
  const double  adaptive = SegmentedDice<2>(phantom, 8.0, &rounds);
  std::cout << "[ figure ] ramp 200->120 / 50->0: Dice global " << global << ", adaptive (R = 8) " << adaptive
            << " after " << rounds << " rounds" << std::endl;
  EXPECT_LT(global, 0.8);
  EXPECT_GT(adaptive, 0.95);
  EXPECT_GT(adaptive - global, 0.15);
}

TEST(TSurfaceAdaptiveStatistics, AMultiplicativeDriftIsFollowedToo)
{
  // Brightness times 1 -> 0.55 (inside 200 -> 110, outside 40 -> 22): the contrast shrinks with it.
  const Phantom phantom = MakePhantom({ 200.0, 110.0, 40.0, 22.0 }, 0.0);
  const double  global = SegmentedDice<2>(phantom, 0.0);
  const double  adaptive = SegmentedDice<2>(phantom, 8.0);
  std::cout << "[ figure ] multiplicative ramp 1 -> 0.55: Dice global " << global << ", adaptive " << adaptive
            << std::endl;
  EXPECT_LT(global, 0.8);
  EXPECT_GT(adaptive, 0.95);
}

TEST(TSurfaceAdaptiveStatistics, WithoutDriftTheResultIsTheGlobalModelsAndTheNeighbourStaysOut)
{
  // Constant brightness, and a touching disc 30 to 50 darker or 40 brighter (k sigma is about 20) that neither
  // model may take; boxes from 8 to 30 physical units.
  for (const double neighbour : { -50.0, -40.0, 40.0, -30.0 })
  {
    const Phantom phantom = MakePhantom({ 180.0, 180.0, 30.0, 30.0 }, neighbour);
    const double  global = SegmentedDice<2>(phantom, 0.0);
    std::cout << "[ figure ] no drift, neighbour " << neighbour << ": Dice global " << global;
    for (const double radius : { 3.0, 8.0, 16.0, 30.0 })
    {
      const double adaptive = SegmentedDice<2>(phantom, radius);
      std::cout << ", R = " << radius << " " << adaptive;
      // A box of a few pixels is no wider than the smoothed edge: at a neighbour only 1.5 k sigma away the model
      // then creeps through the edge's intermediate values (docs/adaptive-statistics.md). It is reported, not
      // asserted.
      if (radius > 3.0)
      {
        EXPECT_NEAR(adaptive, global, 0.01) << "neighbour " << neighbour << ", R = " << radius;
      }
    }
    std::cout << std::endl;
    EXPECT_GT(global, 0.95);
  }
}

TEST(TSurfaceAdaptiveStatistics, ADriftingObjectIsFollowedIn3DOnARotatedAnisotropicGrid)
{
  const PhantomOf<3> phantom = MakeRampEllipsoid();
  unsigned int       rounds = 0;
  const double       global = SegmentedDice<3>(phantom, 0.0);
  const double       adaptive = SegmentedDice<3>(phantom, 6.0, &rounds);
  std::cout << "[ figure ] 3D ramp 200->120 / 50->0, spacing 1 x 1 x 1.5, rotated: Dice global " << global
            << ", adaptive (R = 6) " << adaptive << " after " << rounds << " rounds" << std::endl;
  EXPECT_LT(global, 0.8);
  EXPECT_GT(adaptive, 0.9);
  EXPECT_GT(adaptive - global, 0.15);
}

TEST(TSurfaceAdaptiveStatistics, TheDefaultIsTheGlobalTestPixelForPixel)
{
  const Phantom phantom = MakePhantom({ 200.0, 120.0, 50.0, 0.0 }, 0.0);
  auto          speed = SpeedFilter::New();
  speed->SetInput(phantom.image);
  speed->SetMean(187.0);
  speed->SetStandardDeviation(8.0);
  speed->SetK(2.5);
  speed->Update();
  EXPECT_EQ(speed->GetLocalMean(), nullptr);
  EXPECT_EQ(speed->GetAdaptiveStatisticsRounds(), 0u);
  const float * in = phantom.image->GetBufferPointer();
  const float * out = speed->GetOutput()->GetBufferPointer();
  std::size_t   differences = 0;
  for (std::size_t i = 0; i < phantom.image->GetBufferedRegion().GetNumberOfPixels(); ++i)
  {
    const float expected = std::abs(static_cast<double>(in[i]) - 187.0) <= 2.5 * 8.0 ? 1.0f : -1.0f;
    differences += out[i] != expected ? 1 : 0;
  }
  EXPECT_EQ(differences, 0u);
}

TEST(TSurfaceAdaptiveStatistics, LocalMeanFollowsARampAndFallsBackToTheGlobalMeanFarFromTheObject)
{
  const Phantom phantom = MakePhantom({ 200.0, 120.0, 50.0, 0.0 }, 0.0);
  auto          speed = SpeedFilter::New();
  speed->SetInput(phantom.image);
  speed->SetMean(187.0);
  speed->SetStandardDeviation(8.0);
  speed->SetK(2.5);
  speed->SetAdaptiveStatisticsRadius(8.0);
  speed->Update();
  const FloatImage * mean = speed->GetLocalMean();
  ASSERT_NE(mean, nullptr);
  // On the ellipse's axis near its right end (x = 88 physical, index 110) the object is 200 - 80 * 88 / 101.6.
  FloatImage::IndexType right{ { 110, 44 } };
  EXPECT_NEAR(mean->GetPixel(right), 200.0 - 80.0 * 88.0 / (0.8 * 127.0), 6.0);
  // A corner far from the object keeps the global mean: no accepted pixel lies in its box.
  FloatImage::IndexType corner{ { 127, 0 } };
  EXPECT_NEAR(mean->GetPixel(corner), 187.0, 1e-3);
  // With no drift at all the local deviation stays the global one on the object.
  const Phantom flat = MakePhantom({ 180.0, 180.0, 30.0, 30.0 }, 0.0);
  auto          flatSpeed = SpeedFilter::New();
  flatSpeed->SetInput(flat.image);
  flatSpeed->SetMean(180.0);
  flatSpeed->SetStandardDeviation(8.0);
  flatSpeed->SetK(2.5);
  flatSpeed->SetAdaptiveStatisticsRadius(8.0);
  flatSpeed->Update();
  FloatImage::IndexType centre{ { 64, 44 } };
  EXPECT_NEAR(flatSpeed->GetLocalStandardDeviation()->GetPixel(centre), 8.0, 1.0);
  EXPECT_NEAR(flatSpeed->GetLocalMean()->GetPixel(centre), 180.0, 2.0);
}

TEST(TSurfaceAdaptiveStatistics, BoxSumsAreExactAndClippedAtTheEnds)
{
  using Statistics = itk::TSurfacesLocalIntensityStatistics<2>;
  FloatImage::SizeType size{ { 5, 3 } };
  std::vector<float>   ones(15, 1.0f);
  const auto           sums = Statistics::BoxSum(ones, size, { { 1, 1 } });
  // Corner: 2 x 2 pixels; edge of axis 0: 3 x 2; interior: 3 x 3.
  EXPECT_EQ(sums[0], 4.0f);
  EXPECT_EQ(sums[1], 6.0f);
  EXPECT_EQ(sums[5 + 1], 9.0f);
  EXPECT_EQ(sums[5 + 0], 6.0f);
}

TEST(TSurfaceAdaptiveStatistics, TheThresholdModelRefusesTheOption)
{
  const Phantom phantom = MakePhantom({ 180.0, 180.0, 30.0, 30.0 }, 0.0);
  auto          speed = SpeedFilter::New();
  speed->SetInput(phantom.image);
  speed->SetIntensityModel(SpeedFilter::IntensityModel::Threshold);
  speed->SetThreshold(100.0);
  speed->SetAdaptiveStatisticsRadius(5.0);
  EXPECT_THROW(speed->Update(), itk::ExceptionObject);
}
