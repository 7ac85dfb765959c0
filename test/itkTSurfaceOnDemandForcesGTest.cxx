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
// TSurfaceOnDemandForces against the whole-image filters it stands in for: the same bits at every voxel, and the
// same segmentation through TSurfaceImageToMeshFilter.

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceImageToMeshFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfaceOnDemandForces.h"

#include "gtest/gtest.h"

#include <cmath>
#include <cstring>
#include <random>

namespace
{

template <unsigned int D>
using ByteImage = itk::Image<unsigned char, D>;
template <unsigned int D>
using FloatImage = itk::Image<float, D>;

/** Bright balls on a dark background with noise, on a grid of the given size, spacing and direction. */
template <unsigned int D>
typename ByteImage<D>::Pointer
NoisyBalls(const std::array<unsigned int, D> & size,
           const std::array<double, D> &       spacing,
           double                              degrees,
           unsigned int                        seed)
{
  auto                               image = ByteImage<D>::New();
  typename ByteImage<D>::SizeType    extent;
  typename ByteImage<D>::IndexType   start;
  typename ByteImage<D>::SpacingType voxel;
  typename ByteImage<D>::PointType   origin;
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    extent[axis] = size[axis];
    start[axis] = static_cast<itk::IndexValueType>(axis) - 1; // a largest region that does not start at 0
    voxel[axis] = spacing[axis];
    origin[axis] = 3.5 - 2.0 * axis;
  }
  typename ByteImage<D>::DirectionType direction;
  direction.SetIdentity();
  const double angle = degrees * M_PI / 180.0;
  direction[0][0] = std::cos(angle);
  direction[0][1] = -std::sin(angle);
  direction[1][0] = std::sin(angle);
  direction[1][1] = std::cos(angle);
  image->SetRegions(typename ByteImage<D>::RegionType(start, extent));
  image->SetSpacing(voxel);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->Allocate();
  std::mt19937                                    random(seed);
  std::normal_distribution<double>                noise(0.0, 20.0);
  itk::ImageRegionIteratorWithIndex<ByteImage<D>> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    double inside = 0.0, elsewhere = 0.0;
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      const double x = static_cast<double>(it.GetIndex()[axis] - start[axis]) / size[axis];
      inside += (x - 0.4) * (x - 0.4);
      elsewhere += (x - 0.8) * (x - 0.8);
    }
    const bool bright = inside < 0.07 || elsewhere < 0.02;
    it.Set(static_cast<unsigned char>(std::clamp((bright ? 200.0 : 50.0) + noise(random), 0.0, 255.0)));
  }
  return image;
}

template <unsigned int D>
struct WholeImages
{
  typename FloatImage<D>::Pointer                                        speed;
  typename itk::TSurfaceEdgePotentialImageFilter<FloatImage<D>>::Pointer edge;
};

/** The tool's pipeline on whole images: the edge filter on the intensities as floats, and the speed filter on its
 * smoothed image (intensity sigma = edge sigma) or on the intensities with its own smoothing. */
template <unsigned int D>
WholeImages<D>
RunWholeImageFilters(const ByteImage<D> * input, double edgeSigma, double intensitySigma, double smoothWidth)
{
  using Gaussian = itk::TSurfacesSeparableGaussian<D>;
  const auto     asFloat = Gaussian::AsFloat(input);
  auto           floats = const_cast<FloatImage<D> *>(asFloat.GetPointer());
  WholeImages<D> whole;
  whole.edge = itk::TSurfaceEdgePotentialImageFilter<FloatImage<D>>::New();
  whole.edge->SetInput(floats);
  whole.edge->SetSigma(edgeSigma);
  whole.edge->Update();
  auto speed = itk::TSurfaceInflationSpeedImageFilter<FloatImage<D>>::New();
  if (intensitySigma == edgeSigma)
  {
    speed->SetInput(whole.edge->GetSmoothed());
  }
  else
  {
    speed->SetInput(floats);
    speed->SetSmoothingSigma(intensitySigma);
  }
  speed->SetMean(200.0);
  speed->SetStandardDeviation(20.0);
  speed->SetK(2.5);
  speed->SetSmoothWidth(smoothWidth);
  speed->Update();
  whole.speed = speed->GetOutput();
  return whole;
}

template <unsigned int D>
typename itk::TSurfaceOnDemandForces<ByteImage<D>>::Pointer
OnDemand(const ByteImage<D> * input, double edgeSigma, double intensitySigma, double smoothWidth, unsigned int tile)
{
  auto forces = itk::TSurfaceOnDemandForces<ByteImage<D>>::New();
  forces->SetInput(input);
  forces->SetEdgeSigma(edgeSigma);
  forces->SetIntensitySigma(intensitySigma);
  forces->SetMean(200.0);
  forces->SetStandardDeviation(20.0);
  forces->SetK(2.5);
  forces->SetSmoothWidth(smoothWidth);
  forces->SetTileSize(tile);
  forces->Initialize();
  return forces;
}

bool
SameBits(float a, float b)
{
  return std::memcmp(&a, &b, sizeof(float)) == 0;
}

/** Every voxel's F, P and -grad P from the tiles against the whole-image filters, bit for bit; returns the
 * number of voxels that differ. */
template <unsigned int D>
std::size_t
DifferingVoxels(const ByteImage<D> *                              input,
                const WholeImages<D> &                            whole,
                const itk::TSurfaceOnDemandForces<ByteImage<D>> & forces)
{
  std::size_t                                          differing = 0;
  itk::ImageRegionConstIteratorWithIndex<ByteImage<D>> it(input, input->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    bool         same = SameBits(forces.SpeedAtIndex(index), whole.speed->GetPixel(index)) &&
                SameBits(forces.PotentialAtIndex(index), whole.edge->GetPotential()->GetPixel(index));
    const auto tiled = forces.EdgeForceAtIndex(index);
    const auto full = whole.edge->GetOutput()->GetPixel(index);
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      same = same && SameBits(tiled[axis], full[axis]);
    }
    differing += same ? 0 : 1;
  }
  return differing;
}

} // namespace

TEST(TSurfaceOnDemandForces, TilesGiveTheWholeImageFiltersValuesToTheBitIn3D)
{
  // Odd sizes, so that tiles end short at the image's far border; anisotropic, rotated, off-origin.
  const auto   input = NoisyBalls<3>({ 37, 29, 23 }, { 1.0, 0.8, 1.5 }, 30.0, 1);
  const double edgeSigma = 0.8, intensitySigma = 0.8 / std::cbrt(2.0 * std::sqrt(M_PI));
  const auto   whole = RunWholeImageFilters<3>(input, edgeSigma, intensitySigma, 0.0);
  for (const unsigned int tile : { 5u, 8u, 0u })
  {
    const auto forces = OnDemand<3>(input, edgeSigma, intensitySigma, 0.0, tile);
    EXPECT_EQ(DifferingVoxels<3>(input, whole, *forces), 0u) << "tile " << tile;
    EXPECT_DOUBLE_EQ(forces->GetLargestGradientMagnitude(), whole.edge->GetLargestGradientMagnitude());
    EXPECT_EQ(forces->GetNumberOfComputedTiles(), forces->GetNumberOfTiles());
  }
}

TEST(TSurfaceOnDemandForces, TilesGiveTheWholeImageFiltersValuesToTheBitIn2D)
{
  // The 2D pipeline tests the edge filter's own smoothing (one sigma for both); a tanh speed.
  const auto input = NoisyBalls<2>({ 71, 53 }, { 0.7, 1.1 }, -20.0, 2);
  const auto whole = RunWholeImageFilters<2>(input, 0.7, 0.7, 15.0);
  for (const unsigned int tile : { 7u, 16u, 0u })
  {
    const auto forces = OnDemand<2>(input, 0.7, 0.7, 15.0, tile);
    EXPECT_EQ(DifferingVoxels<2>(input, whole, *forces), 0u) << "tile " << tile;
  }
}

TEST(TSurfaceOnDemandForces, OnlyTheTilesSampledAreComputed)
{
  const auto input = NoisyBalls<3>({ 64, 64, 64 }, { 1.0, 1.0, 1.0 }, 0.0, 3);
  auto       forces = itk::TSurfaceOnDemandForces<ByteImage<3>>::New();
  forces->SetInput(input);
  forces->SetMean(200.0);
  forces->SetStandardDeviation(20.0);
  forces->SetTileSize(16);
  typename ByteImage<3>::IndexType corner = input->GetLargestPossibleRegion().GetIndex();
  forces->SetNormalizationRegion(itk::ImageRegion<3>(corner, { { 10, 10, 10 } }));
  forces->Initialize();
  EXPECT_EQ(forces->GetNumberOfTiles(), 64u);
  EXPECT_EQ(forces->GetNumberOfComputedTiles(), 1u); // the window
  typename ByteImage<3>::PointType point;
  input->TransformIndexToPhysicalPoint(corner + itk::Offset<3>{ { 40, 40, 40 } }, point);
  const auto sample = forces->SampleAt(point, true, true);
  EXPECT_TRUE(sample.Inside);
  EXPECT_EQ(forces->GetNumberOfComputedTiles(), 2u);
  EXPECT_LE(forces->GetComputedBytes(), 2u * 16 * 16 * 16 * (2 * sizeof(float) + 3 * sizeof(float)));
}

namespace
{

/** The evolution's mesh points and label image from whole images and from the tiles, which must be the same. */
template <unsigned int D>
void
ExpectTheSameSegmentation(const ByteImage<D> * input, double edgeSigma, double intensitySigma)
{
  using Evolution = itk::TSurfaceImageToMeshFilter<FloatImage<D>>;
  const auto                       whole = RunWholeImageFilters<D>(input, edgeSigma, intensitySigma, 0.0);
  typename ByteImage<D>::IndexType centre = input->GetLargestPossibleRegion().GetIndex();
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    centre[axis] += static_cast<itk::IndexValueType>(0.4 * input->GetLargestPossibleRegion().GetSize(axis));
  }
  typename Evolution::PointType seed;
  input->TransformIndexToPhysicalPoint(centre, seed);
  auto fromImages = Evolution::New();
  fromImages->SetInput(whole.speed);
  fromImages->SetEdgeForceImage(whole.edge->GetOutput());
  fromImages->SetEdgePotentialImage(whole.edge->GetPotential());
  fromImages->SetSeedPoints({ seed });
  fromImages->Update();

  auto fromTiles = Evolution::New();
  auto forces = OnDemand<D>(input, edgeSigma, intensitySigma, 0.0, 0);
  fromTiles->SetForceSource(forces);
  fromTiles->SetSeedPoints({ seed });
  fromTiles->Update();

  const auto * expected = fromImages->GetOutput();
  const auto * got = fromTiles->GetOutput();
  ASSERT_GT(expected->GetNumberOfPoints(), 100u);
  ASSERT_EQ(got->GetNumberOfPoints(), expected->GetNumberOfPoints());
  ASSERT_EQ(got->GetNumberOfCells(), expected->GetNumberOfCells());
  std::size_t differing = 0;
  for (itk::IdentifierType p = 0; p < expected->GetNumberOfPoints(); ++p)
  {
    differing += expected->GetPoint(p) == got->GetPoint(p) ? 0 : 1;
  }
  EXPECT_EQ(differing, 0u);
  const auto * expectedLabels = fromImages->GetLabelImage();
  const auto * gotLabels = fromTiles->GetLabelImage();
  ASSERT_EQ(gotLabels->GetLargestPossibleRegion(), expectedLabels->GetLargestPossibleRegion());
  EXPECT_EQ(gotLabels->GetOrigin(), expectedLabels->GetOrigin());
  EXPECT_EQ(gotLabels->GetDirection(), expectedLabels->GetDirection());
  EXPECT_EQ(std::memcmp(gotLabels->GetBufferPointer(),
                        expectedLabels->GetBufferPointer(),
                        expectedLabels->GetLargestPossibleRegion().GetNumberOfPixels()),
            0);
  EXPECT_EQ(fromTiles->GetDeformationSteps(), fromImages->GetDeformationSteps());
}

} // namespace

TEST(TSurfaceOnDemandForces, TheEvolutionFromTilesIsTheEvolutionFromWholeImages)
{
  ExpectTheSameSegmentation<3>(NoisyBalls<3>({ 45, 40, 36 }, { 1.0, 0.9, 1.3 }, 25.0, 4), 0.9, 0.9 * 0.66);
  ExpectTheSameSegmentation<2>(NoisyBalls<2>({ 90, 80 }, { 1.0, 1.0 }, 0.0, 5), 1.0, 1.0);
}

TEST(TSurfaceOnDemandForces, AnInputWithoutAForceSourceIsStillRequired)
{
  using Evolution = itk::TSurfaceImageToMeshFilter<FloatImage<2>>;
  auto evolution = Evolution::New();
  evolution->SetSeedPoints({ Evolution::PointType{} });
  EXPECT_THROW(evolution->Update(), itk::ExceptionObject);
  auto forces = itk::TSurfaceOnDemandForces<ByteImage<2>>::New();
  evolution->SetForceSource(forces); // no input image: Initialize() says so
  EXPECT_THROW(evolution->Update(), itk::ExceptionObject);
}
