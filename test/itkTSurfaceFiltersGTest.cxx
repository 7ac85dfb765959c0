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

// The image-driven filters: edge potential, inflation speed, and the T-snake / T-surface evolution on
// phantoms with exact masks.

#include "itkBinaryBallStructuringElement.h"
#include "itkBinaryErodeImageFilter.h"
#include "itkCommand.h"
#include "itkImageRegionConstIterator.h"
#include "itkPhantomImageSource.h"
#include "itkPhantomThinStructureFamily.h"
#include "itkPhantomShapeCatalogue.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceImageToMeshFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfacesSeparableGaussian.h"
#include "itkTSurfacesMeshMeasures.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIteratorWithIndex.h"

#include "itkLabelImageOverlap.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace
{
template <unsigned int D>
using FloatImage = itk::Image<float, D>;
template <unsigned int D>
using MaskImage = itk::Image<unsigned char, D>;

template <unsigned int D>
struct Phantom
{
  typename FloatImage<D>::Pointer image;
  typename MaskImage<D>::Pointer  truth;
  unsigned int                    components{ 0 };
  unsigned int                    holes{ 0 };
};

/** A catalogue phantom on a grid of `size` voxels per axis, blurred and noisy, with its exact mask. */
template <unsigned int D>
Phantom<D>
MakePhantom(const std::string & name, unsigned int size, double noise, double rotation = 0.0, double anisotropy = 1.0)
{
  using Source = itk::PhantomImageSource<FloatImage<D>>;
  typename itk::PhantomShape<D>::PointType  origin;
  typename itk::PhantomShape<D>::VectorType extent;
  origin.Fill(0.0);
  extent.Fill(static_cast<double>(size - 1));
  const auto                       description = itk::PhantomShapeCatalogue<D>::ByName(name, origin, extent);
  auto                             source = Source::New();
  typename FloatImage<D>::SizeType imageSize;
  imageSize.Fill(size);
  typename FloatImage<D>::SpacingType spacing;
  spacing.Fill(1.0);
  spacing[0] = anisotropy;
  imageSize[0] = static_cast<unsigned int>(std::ceil((size - 1) / anisotropy)) + 1;
  typename FloatImage<D>::DirectionType direction;
  direction.SetIdentity();
  typename FloatImage<D>::PointType imageOrigin;
  imageOrigin.Fill(0.0);
  if (rotation != 0.0)
  {
    // Rotate the grid about the centre of the box so the shape stays inside.
    direction[0][0] = std::cos(rotation);
    direction[0][1] = -std::sin(rotation);
    direction[1][0] = std::sin(rotation);
    direction[1][1] = std::cos(rotation);
    const double half = 0.5 * (size - 1);
    imageOrigin[0] = half - (direction[0][0] * half + direction[0][1] * half);
    imageOrigin[1] = half - (direction[1][0] * half + direction[1][1] * half);
  }
  source->SetSize(imageSize);
  source->SetSpacing(spacing);
  source->SetOrigin(imageOrigin);
  source->SetDirection(direction);
  source->SetShape(description.shape);
  source->SetBlurSigma(1.0);
  source->SetNoiseStandardDeviation(noise);
  source->SetRandomSeed(17);
  source->Update();
  Phantom<D> phantom;
  phantom.image = source->GetOutput();
  phantom.truth = source->GetMask();
  phantom.components = description.components;
  phantom.holes = description.holes;
  return phantom;
}

/** The truth eroded by a few voxels: a seed region inside every component. */
template <unsigned int D>
typename MaskImage<D>::Pointer
ErodedSeed(const MaskImage<D> * truth, unsigned int radius)
{
  using Element = itk::BinaryBallStructuringElement<unsigned char, D>;
  Element element;
  element.SetRadius(radius);
  element.CreateStructuringElement();
  auto erode = itk::BinaryErodeImageFilter<MaskImage<D>, MaskImage<D>, Element>::New();
  erode->SetInput(truth);
  erode->SetKernel(element);
  erode->SetForegroundValue(1);
  erode->Update();
  return erode->GetOutput();
}

template <unsigned int D>
struct Segmented
{
  typename MaskImage<D>::Pointer                   labels;
  typename itk::TSurfacesMeshMeasures<D>::Measures measures;
  unsigned int                                     steps{ 0 };
  bool                                             converged{ false };
};

/** The pipeline with default weights: inflation from the phantom's intensity model, edge force, evolution. The
 * three filters are kept together: an output holds only a weak pointer to the filter that makes it. */
template <unsigned int D>
struct Pipeline
{
  typename itk::TSurfaceInflationSpeedImageFilter<FloatImage<D>>::Pointer speed;
  typename itk::TSurfaceEdgePotentialImageFilter<FloatImage<D>>::Pointer  edge;
  typename itk::TSurfaceImageToMeshFilter<FloatImage<D>>::Pointer         evolution;
};

template <unsigned int D>
Pipeline<D>
MakePipeline(const Phantom<D> & phantom, double noise)
{
  Pipeline<D> pipeline{ itk::TSurfaceInflationSpeedImageFilter<FloatImage<D>>::New(),
                        itk::TSurfaceEdgePotentialImageFilter<FloatImage<D>>::New(),
                        itk::TSurfaceImageToMeshFilter<FloatImage<D>>::New() };
  pipeline.speed->SetInput(phantom.image);
  pipeline.speed->SetMean(200.0);
  pipeline.speed->SetStandardDeviation(noise);
  pipeline.speed->SetK(2.5);
  pipeline.speed->SetSmoothingSigma(1.0);
  pipeline.edge->SetInput(phantom.image);
  pipeline.edge->SetSigma(1.0);
  pipeline.evolution->SetInput(pipeline.speed->GetOutput());
  pipeline.evolution->SetEdgeForceImage(pipeline.edge->GetOutput());
  pipeline.evolution->SetEdgePotentialImage(pipeline.edge->GetPotential());
  return pipeline;
}

template <unsigned int D>
Segmented<D>
Segment(const Phantom<D> & phantom,
        double             noise,
        bool               preserveTopology = false,
        bool               shrink = false,
        unsigned int       levels = 0)
{
  const auto pipeline = MakePipeline<D>(phantom, noise);
  const auto evolution = pipeline.evolution;
  if (shrink)
  {
    evolution->SetPropagationMode(itk::TSurfaceImageToMeshFilter<FloatImage<D>>::PropagationMode::Shrink);
  }
  else
  {
    evolution->SetSeedMask(ErodedSeed<D>(phantom.truth, 3));
  }
  evolution->SetPreserveTopology(preserveTopology);
  if (levels > 0) // else the filter's default
  {
    evolution->SetNumberOfResolutionLevels(levels);
  }
  evolution->Update();
  Segmented<D> result;
  result.labels = evolution->GetLabelImage();
  result.measures = itk::TSurfacesMeshMeasures<D>::Compute(evolution->GetOutput());
  result.steps = evolution->GetDeformationSteps();
  result.converged = evolution->GetConverged();
  return result;
}
} // namespace

TEST(TSurfaceInflationSpeedImageFilter, StatisticsAndThresholdModelsGiveTheThesisStep)
{
  auto                    image = FloatImage<2>::New();
  FloatImage<2>::SizeType size = { { 5, 1 } };
  image->SetRegions(size);
  image->Allocate();
  const float values[5] = { 89.f, 100.f, 110.f, 120.f, std::nanf("") };
  for (long i = 0; i < 5; ++i)
  {
    image->SetPixel({ { i, 0 } }, values[i]);
  }
  auto speed = itk::TSurfaceInflationSpeedImageFilter<FloatImage<2>>::New();
  speed->SetInput(image);
  speed->SetMean(100.0);
  speed->SetStandardDeviation(5.0);
  speed->SetK(2.0);
  speed->Update();
  const float expected[5] = { -1.f, 1.f, 1.f, -1.f, -1.f };
  for (long i = 0; i < 5; ++i)
  {
    EXPECT_EQ(speed->GetOutput()->GetPixel({ { i, 0 } }), expected[i]) << "pixel " << i;
  }
  speed->SetIntensityModel(itk::TSurfaceInflationSpeedImageFilter<FloatImage<2>>::IntensityModel::Threshold);
  speed->SetThreshold(105.0);
  speed->Update();
  EXPECT_EQ(speed->GetOutput()->GetPixel({ { 1, 0 } }), -1.f);
  EXPECT_EQ(speed->GetOutput()->GetPixel({ { 2, 0 } }), 1.f);

  auto mask = MaskImage<2>::New();
  mask->SetRegions(size);
  mask->Allocate();
  mask->FillBuffer(0);
  mask->SetPixel({ { 1, 0 } }, 1);
  mask->SetPixel({ { 2, 0 } }, 1);
  mask->SetPixel({ { 3, 0 } }, 1);
  speed->EstimateStatistics(image, mask);
  EXPECT_DOUBLE_EQ(speed->GetMean(), 110.0);
  EXPECT_DOUBLE_EQ(speed->GetStandardDeviation(), 10.0);
  mask->FillBuffer(0);
  EXPECT_THROW(speed->EstimateStatistics(image, mask), itk::ExceptionObject);
  speed->SetStandardDeviation(0.0);
  EXPECT_THROW(speed->Update(), itk::ExceptionObject);
}

TEST(TSurfaceInflationSpeedImageFilter, EveryVoxelOfALargeImageAndOfARequestedRegionIsTested)
{
  // 80^3 voxels run on the threads; the input is unsigned char, so the test reads a float copy.
  using CharImage = itk::Image<unsigned char, 3>;
  auto                image = CharImage::New();
  CharImage::SizeType size = { { 80, 80, 80 } };
  image->SetRegions(size);
  const double origin[3] = { -3.0, 2.0, 7.0 };
  image->SetOrigin(origin);
  image->Allocate();
  for (itk::ImageRegionIteratorWithIndex<CharImage> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    it.Set(static_cast<unsigned char>((index[0] * 7 + index[1] * 13 + index[2] * 29) % 251));
  }
  auto expected = [](unsigned char value) { return std::abs(value - 120.0) <= 2.0 * 30.0 ? 1.f : -1.f; };
  auto speed = itk::TSurfaceInflationSpeedImageFilter<CharImage>::New();
  speed->SetInput(image);
  speed->SetMean(120.0);
  speed->SetStandardDeviation(30.0);
  speed->SetK(2.0);
  speed->Update();
  std::size_t wrong = 0;
  for (itk::ImageRegionConstIteratorWithIndex<CharImage> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    wrong += speed->GetOutput()->GetPixel(it.GetIndex()) != expected(it.Get()) ? 1 : 0;
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(speed->GetOutput()->GetOrigin(), image->GetOrigin());

  // A requested region away from the origin: each of its voxels is tested at its own index.
  auto                  part = itk::TSurfaceInflationSpeedImageFilter<CharImage>::New();
  CharImage::RegionType region({ { 5, 17, 40 } }, { { 31, 9, 12 } });
  part->SetInput(image);
  part->SetMean(120.0);
  part->SetStandardDeviation(30.0);
  part->SetK(2.0);
  part->GetOutput()->SetRequestedRegion(region);
  part->Update();
  ASSERT_EQ(part->GetOutput()->GetBufferedRegion(), region);
  wrong = 0;
  for (itk::ImageRegionConstIteratorWithIndex<CharImage> it(image, region); !it.IsAtEnd(); ++it)
  {
    wrong += part->GetOutput()->GetPixel(it.GetIndex()) != expected(it.Get()) ? 1 : 0;
  }
  EXPECT_EQ(wrong, 0u);
}

TEST(TSurfaceEdgePotentialImageFilter, ForcePointsToTheEdgeInPhysicalSpace)
{
  // A rotated, anisotropic image of a disk: the force just inside points out, just outside points in.
  const auto phantom = MakePhantom<2>("Blobs", 96, 0.0, 0.5, 0.7);
  auto       edge = itk::TSurfaceEdgePotentialImageFilter<FloatImage<2>>::New();
  edge->SetInput(phantom.image);
  edge->SetSigma(1.5);
  edge->Update();
  const auto * potential = edge->GetPotential();
  double       lowest = 0.0, highest = -2.0, largestForce = 0.0;
  for (itk::ImageRegionConstIterator<FloatImage<2>> it(potential, potential->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    lowest = std::min(lowest, static_cast<double>(it.Get()));
    highest = std::max(highest, static_cast<double>(it.Get()));
  }
  const auto * force = edge->GetOutput();
  for (itk::ImageRegionConstIterator<typename decltype(edge)::ObjectType::OutputImageType> it(
         force, force->GetBufferedRegion());
       !it.IsAtEnd();
       ++it)
  {
    largestForce = std::max(largestForce, static_cast<double>(it.Get().GetNorm()));
  }
  EXPECT_NEAR(lowest, -1.0, 1e-6);
  EXPECT_LE(highest, 0.0);
  EXPECT_NEAR(largestForce, 1.0, 1e-5);
  // Along the mask boundary: step from each boundary voxel along the outward direction.
  const auto * truth = phantom.truth.GetPointer();
  unsigned int agree = 0, checked = 0;
  for (itk::ImageRegionConstIteratorWithIndex<MaskImage<2>> it(truth, truth->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    auto index = it.GetIndex();
    if (it.Get() == 0 || index[0] < 3 || index[1] < 3 || index[0] > 130 || index[1] > 90)
    {
      continue;
    }
    auto outer = index;
    outer[0] += 3;
    if (!truth->GetLargestPossibleRegion().IsInside(outer) || truth->GetPixel(outer) != 0)
    {
      continue;
    }
    // Inside near the edge, the force points towards +index[0] in physical terms.
    FloatImage<2>::PointType here, there;
    phantom.image->TransformIndexToPhysicalPoint(index, here);
    phantom.image->TransformIndexToPhysicalPoint(outer, there);
    const auto towardsEdge = there - here;
    const auto f = force->GetPixel(index);
    ++checked;
    agree += (f[0] * towardsEdge[0] + f[1] * towardsEdge[1] > 0.0) ? 1 : 0;
  }
  EXPECT_GT(checked, 20u);
  EXPECT_GE(agree, checked * 9 / 10);
}

namespace
{
// The edge filter's third output is G_sigma * I exactly as the inflation filter smooths it, so that the speed image
// made from it with no smoothing of its own is the one the inflation filter makes from the image.
template <unsigned int D>
void
ExpectSmoothedOutputIsTheSpeedFiltersSmoothing(const Phantom<D> & phantom, double sigma)
{
  auto edge = itk::TSurfaceEdgePotentialImageFilter<FloatImage<D>>::New();
  edge->SetInput(phantom.image);
  edge->SetSigma(sigma);
  edge->Update();
  const auto   expected = itk::TSurfacesSeparableGaussian<D>::Smooth(phantom.image, sigma);
  const auto * smoothed = edge->GetSmoothed();
  ASSERT_EQ(smoothed->GetBufferedRegion(), phantom.image->GetBufferedRegion());
  EXPECT_EQ(smoothed->GetSpacing(), phantom.image->GetSpacing());
  EXPECT_EQ(smoothed->GetDirection(), phantom.image->GetDirection());
  const std::size_t count = smoothed->GetBufferedRegion().GetNumberOfPixels();
  std::size_t       different = 0;
  for (std::size_t i = 0; i < count; ++i)
  {
    different += smoothed->GetBufferPointer()[i] != expected->GetBufferPointer()[i] ? 1 : 0;
  }
  EXPECT_EQ(different, 0u);

  auto speedFromImage = itk::TSurfaceInflationSpeedImageFilter<FloatImage<D>>::New();
  auto speedFromSmoothed = itk::TSurfaceInflationSpeedImageFilter<FloatImage<D>>::New();
  for (const auto & speed : { speedFromImage, speedFromSmoothed })
  {
    speed->SetMean(200.0);
    speed->SetStandardDeviation(20.0);
    speed->SetK(2.5);
  }
  speedFromImage->SetInput(phantom.image);
  speedFromImage->SetSmoothingSigma(sigma);
  speedFromSmoothed->SetInput(edge->GetSmoothed());
  speedFromSmoothed->SetSmoothingSigma(0.0);
  speedFromImage->Update();
  speedFromSmoothed->Update();
  std::size_t differentSpeeds = 0;
  for (std::size_t i = 0; i < count; ++i)
  {
    differentSpeeds +=
      speedFromImage->GetOutput()->GetBufferPointer()[i] != speedFromSmoothed->GetOutput()->GetBufferPointer()[i] ? 1
                                                                                                                  : 0;
  }
  EXPECT_EQ(differentSpeeds, 0u);
}
} // namespace

TEST(TSurfaceEdgePotentialImageFilter, ThirdOutputIsTheSmoothedImage)
{
  ExpectSmoothedOutputIsTheSpeedFiltersSmoothing<2>(MakePhantom<2>("Blobs", 96, 20.0, 0.5, 0.7), 1.5);
  ExpectSmoothedOutputIsTheSpeedFiltersSmoothing<3>(MakePhantom<3>("Torus", 40, 20.0, 1.0, 1.5), 1.0);
}

TEST(TSurfaceEdgePotentialImageFilter, AnEdgeSigmaFarBelowAVoxelIsTheNarrowGaussiansLimit)
{
  // Below a tenth of a voxel every sigma samples to a unit tap and a central difference; an edge sigma of 1e-300
  // had made every force NaN (its square underflows: 0/0 at the centre tap).
  using Gaussian = itk::TSurfacesSeparableGaussian<2>;
  for (const double sigma : { 1e-300, 1e-20, 0.05 })
  {
    const auto smoothing = Gaussian::Kernel(sigma, 0);
    const auto derivative = Gaussian::Kernel(sigma, 1);
    ASSERT_EQ(smoothing.size(), 3u) << sigma;
    ASSERT_EQ(derivative.size(), 3u) << sigma;
    EXPECT_NEAR(smoothing[1], 1.0, 1e-15) << sigma;
    EXPECT_NEAR(smoothing[0] + smoothing[2], 0.0, 1e-15) << sigma;
    EXPECT_NEAR(derivative[0], 0.5, 1e-15) << sigma;
    EXPECT_EQ(derivative[1], 0.0) << sigma;
    EXPECT_NEAR(derivative[2], -0.5, 1e-15) << sigma;
  }
  const auto phantom = MakePhantom<2>("Blobs", 64, 0.0, 1.0, 1.0);
  auto       edge = itk::TSurfaceEdgePotentialImageFilter<FloatImage<2>>::New();
  edge->SetInput(phantom.image);
  edge->SetSigma(1e-300);
  edge->Update();
  double largestForce = 0.0;
  for (itk::ImageRegionConstIterator<typename decltype(edge)::ObjectType::OutputImageType> it(
         edge->GetOutput(), edge->GetOutput()->GetBufferedRegion());
       !it.IsAtEnd();
       ++it)
  {
    ASSERT_TRUE(std::isfinite(it.Get().GetNorm())) << "at " << it.GetIndex();
    largestForce = std::max(largestForce, static_cast<double>(it.Get().GetNorm()));
  }
  EXPECT_NEAR(largestForce, 1.0, 1e-5);
}

TEST(TSurfaceImageToMeshFilter, SegmentsNoisy2DPhantomsWithTheirTopology)
{
  const double noise = 25.0;
  for (const std::string name : { "Blobs", "Annulus", "ShapeWithHoles", "SpiralTube", "NarrowProtrusions" })
  {
    const auto   phantom = MakePhantom<2>(name, 200, noise);
    const auto   result = Segment<2>(phantom, noise);
    const double dice = itk::LabelImageDice(result.labels, phantom.truth);
    std::cout << "[ figure ] 2D " << name << ": Dice " << dice << ", contours " << result.measures.components
              << ", holes " << result.measures.holes << " (truth " << phantom.components << ", " << phantom.holes
              << "), " << result.steps << " steps" << std::endl;
    EXPECT_TRUE(result.converged) << name;
    EXPECT_GT(dice, 0.98) << name;
    EXPECT_EQ(result.measures.components - result.measures.holes, phantom.components) << name;
    EXPECT_EQ(result.measures.holes, phantom.holes) << name;
  }
}

TEST(TSurfaceImageToMeshFilter, CoarseToFineGridsGiveTheSingleGridSegmentation)
{
  const double noise = 25.0;
  for (const std::string name : { "Blobs", "SpiralTube", "ShapeWithHoles" })
  {
    const auto phantom = MakePhantom<2>(name, 200, noise);
    const auto single = Segment<2>(phantom, noise, false, false, 1);
    for (const unsigned int levels : { 2u, 3u })
    {
      const auto   result = Segment<2>(phantom, noise, false, false, levels);
      const double agreement = itk::LabelImageDice(result.labels, single.labels);
      const double dice = itk::LabelImageDice(result.labels, phantom.truth);
      std::cout << "[ figure ] 2D " << name << ", " << levels << " levels: Dice vs one grid " << agreement
                << ", vs truth " << dice << " (one grid " << itk::LabelImageDice(single.labels, phantom.truth)
                << "), steps " << result.steps << " (one grid " << single.steps << ")" << std::endl;
      EXPECT_TRUE(result.converged) << name;
      // Without the split time steps of grids coarser than twice the cell, three levels overshoot (SpiralTube:
      // agreement 0.968) and fail here.
      EXPECT_GT(agreement, 0.995) << name;
      EXPECT_GT(dice, 0.98) << name;
      EXPECT_EQ(result.measures.holes, phantom.holes) << name;
    }
  }
  // A seed ball of radius 0.6 centred 0.4 pixel up and right of a pixel with odd indices holds that pixel's vertex
  // and no vertex of the grids of cell 2 or 4 (even indices). On a coarse grid it reaches on to the nearest vertex
  // when the structure is two cells wide there (every vertex within a cell beyond that one grows, F > 0), so a
  // seed deep inside starts on the coarsest grid and one whose nearest coarse vertices are rejected starts on the
  // finest grid.
  const auto phantom = MakePhantom<2>("Blobs", 200, noise);
  const auto pipeline = MakePipeline<2>(phantom, noise);
  pipeline.speed->Update();
  const auto * speed = pipeline.speed->GetOutput();
  auto         grows = [speed](itk::Index<2> index) {
    return speed->GetLargestPossibleRegion().IsInside(index) && speed->GetPixel(index) > 0.0f;
  };
  auto nearestCoarseVertex = [](itk::Index<2> index, long cell) {
    for (unsigned int axis = 0; axis < 2; ++axis)
    {
      index[axis] = cell * std::lround((static_cast<double>(index[axis]) + 0.4) / static_cast<double>(cell));
    }
    return index;
  };
  const auto                   deepInside = ErodedSeed<2>(phantom.truth, 3);
  const auto                   twoCoarseCellsInside = ErodedSeed<2>(phantom.truth, 12);
  std::optional<itk::Index<2>> inside, nearEdge;
  for (itk::ImageRegionConstIteratorWithIndex<MaskImage<2>> it(deepInside, deepInside->GetBufferedRegion());
       !it.IsAtEnd();
       ++it)
  {
    const auto index = it.GetIndex();
    if (index[0] % 2 == 0 || index[1] % 2 == 0 || !grows(index))
    {
      continue;
    }
    if (!inside && twoCoarseCellsInside->GetPixel(index) != 0)
    {
      inside = index;
    }
    bool neighboursGrow = true; // so that the model can grow from the seed on the finest grid
    for (const itk::Offset<2> offset : { itk::Offset<2>{ { 1, 0 } }, itk::Offset<2>{ { 0, 1 } } })
    {
      neighboursGrow = neighboursGrow && grows(index + offset) && grows(index - offset);
    }
    if (!nearEdge && neighboursGrow && !grows(nearestCoarseVertex(index, 2)) && !grows(nearestCoarseVertex(index, 4)))
    {
      nearEdge = index;
    }
  }
  ASSERT_TRUE(inside && nearEdge);
  for (const auto & [index, startLevel] : { std::make_pair(*inside, 2u), std::make_pair(*nearEdge, 0u) })
  {
    itk::Point<double, 2> seed;
    phantom.truth->TransformIndexToPhysicalPoint(index, seed);
    seed[0] += 0.4;
    seed[1] += 0.4;
    const auto evolution = pipeline.evolution;
    evolution->SetNumberOfResolutionLevels(3);
    evolution->SetSeedPoints({ seed });
    evolution->SetSeedRadius(0.6);
    evolution->Update();
    EXPECT_EQ(evolution->GetStartLevel(), startLevel) << "seed at " << index;
    EXPECT_GT(evolution->GetModel()->GetNumberOfElements(), startLevel > 0 ? 20u : 0u) << "seed at " << index;
  }
}

TEST(TSurfaceImageToMeshFilter, SeedMaskPiecesSmallerThanACoarseCellAreKept)
{
  // One blob seeded by its eroded mask, the other by a single pixel with odd indices, which holds no vertex of
  // the coarse grid (even indices): it is added back on the fine grid and grows there.
  const double               noise = 25.0;
  const auto                 phantom = MakePhantom<2>("Blobs", 200, noise);
  auto                       mask = ErodedSeed<2>(phantom.truth, 3);
  std::vector<itk::Index<2>> inside;
  for (itk::ImageRegionConstIteratorWithIndex<MaskImage<2>> it(mask, mask->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    if (it.Get() != 0)
    {
      inside.push_back(it.GetIndex());
    }
  }
  ASSERT_FALSE(inside.empty());
  // The two blobs lie apart along the scan order: keep the first blob's pixels and, of the last blob, one pixel.
  const itk::Index<2> last = inside.back();
  itk::Index<2>       single = last;
  for (auto it = inside.rbegin(); it != inside.rend(); ++it)
  {
    if ((*it)[0] % 2 == 1 && (*it)[1] % 2 == 1)
    {
      single = *it;
      break;
    }
  }
  const auto firstRow = inside.front()[1];
  for (itk::ImageRegionIteratorWithIndex<MaskImage<2>> it(mask, mask->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const bool firstBlob = it.GetIndex()[1] < firstRow + 10;
    it.Set(it.GetIndex() == single ? 1 : (firstBlob && it.Get() != 0 ? 1 : 0));
  }
  const auto pipeline = MakePipeline<2>(phantom, noise);
  const auto evolution = pipeline.evolution;
  evolution->SetSeedMask(mask);
  evolution->SetNumberOfResolutionLevels(2);
  evolution->Update();
  const auto measures = itk::TSurfacesMeshMeasures<2>::Compute(evolution->GetOutput());
  EXPECT_EQ(evolution->GetStartLevel(), 1u);
  EXPECT_EQ(measures.components - measures.holes, phantom.components) << "both blobs, one grown from a pixel";
  EXPECT_EQ(measures.holes, 0u);
  EXPECT_GT(itk::LabelImageDice(evolution->GetLabelImage(), phantom.truth), 0.97);
}

TEST(TSurfaceImageToMeshFilter, RotatedAnisotropicImageGivesTheSameSegmentation)
{
  const double noise = 20.0;
  const auto   plain = Segment<2>(MakePhantom<2>("Annulus", 160, noise), noise);
  const auto   rotatedPhantom = MakePhantom<2>("Annulus", 160, noise, 0.6, 0.8);
  const auto   rotated = Segment<2>(rotatedPhantom, noise);
  const double dice = itk::LabelImageDice(rotated.labels, rotatedPhantom.truth);
  std::cout << "[ figure ] 2D annulus, rotated 0.6 rad with spacing 0.8 x 1: Dice " << dice << ", area "
            << rotated.measures.measure << " vs " << plain.measures.measure << std::endl;
  EXPECT_GT(dice, 0.985);
  EXPECT_NEAR(rotated.measures.measure, plain.measures.measure, 0.01 * plain.measures.measure);
  EXPECT_EQ(rotated.measures.holes, 1u);
}

/** A copy of `image` in another unit: spacing and origin times `scale`. */
template <typename TImage>
typename TImage::Pointer
InOtherUnit(const TImage * image, double scale)
{
  auto copy = TImage::New();
  copy->SetRegions(image->GetLargestPossibleRegion());
  copy->Allocate();
  std::copy_n(
    image->GetBufferPointer(), image->GetLargestPossibleRegion().GetNumberOfPixels(), copy->GetBufferPointer());
  auto spacing = image->GetSpacing();
  auto origin = image->GetOrigin();
  for (unsigned int axis = 0; axis < TImage::ImageDimension; ++axis)
  {
    spacing[axis] *= scale;
    origin[axis] *= scale;
  }
  copy->SetSpacing(spacing);
  copy->SetOrigin(origin);
  copy->SetDirection(image->GetDirection());
  return copy;
}

TEST(TSurfaceImageToMeshFilter, TheSameImageInAnotherUnitSegmentsAlike)
{
  // Powers of two scale every length exactly, so the segmentation must match, not just come close. With the tension
  // in physical units the annulus leaked at spacing 64 and stayed at its seed at 1/64.
  const double noise = 20.0;
  const auto   phantom = MakePhantom<2>("Annulus", 96, noise);
  const auto   plain = Segment<2>(phantom, noise);
  for (const double scale : { 64.0, 1.0 / 64.0 })
  {
    Phantom<2> scaled = phantom;
    scaled.image = InOtherUnit(phantom.image.GetPointer(), scale);
    scaled.truth = InOtherUnit(phantom.truth.GetPointer(), scale);
    auto pipeline = MakePipeline<2>(scaled, noise);
    pipeline.speed->SetSmoothingSigma(scale);
    pipeline.edge->SetSigma(scale);
    pipeline.evolution->SetSeedMask(ErodedSeed<2>(scaled.truth, 3));
    pipeline.evolution->Update();
    const double dice = itk::LabelImageDice(pipeline.evolution->GetLabelImage(), plain.labels);
    const auto   measures = itk::TSurfacesMeshMeasures<2>::Compute(pipeline.evolution->GetOutput());
    std::cout << "[ figure ] 2D annulus at spacing " << scale << ": Dice " << dice
              << " against spacing 1, area / scale^2 " << measures.measure / (scale * scale) << " vs "
              << plain.measures.measure << std::endl;
    EXPECT_EQ(dice, 1.0);
    EXPECT_NEAR(measures.measure / (scale * scale), plain.measures.measure, 1e-9 * plain.measures.measure);
    EXPECT_EQ(pipeline.evolution->GetDeformationSteps(), plain.steps);
  }
}

TEST(TSurfaceImageToMeshFilter, SegmentsNoisy3DPhantomsWithTheirTopology)
{
  const double noise = 20.0;
  for (const std::string name : { "Sphere", "Torus" })
  {
    const auto   phantom = MakePhantom<3>(name, 64, noise);
    const auto   result = Segment<3>(phantom, noise);
    const double dice = itk::LabelImageDice(result.labels, phantom.truth);
    std::size_t  inTruth = 0, inResult = 0;
    for (itk::ImageRegionConstIterator<MaskImage<3>> t(phantom.truth, phantom.truth->GetBufferedRegion()),
         r(result.labels, result.labels->GetBufferedRegion());
         !t.IsAtEnd();
         ++t, ++r)
    {
      inTruth += t.Get() != 0;
      inResult += r.Get() != 0;
    }
    std::cout << "[ figure ] 3D " << name << ": voxels " << inResult << " vs truth " << inTruth << ", Dice " << dice
              << ", surfaces " << result.measures.components << ", genus " << result.measures.holes << " (truth "
              << phantom.components << ", " << phantom.holes << "), " << result.steps << " steps" << std::endl;
    EXPECT_TRUE(result.converged) << name;
    // 64^3 is small: the torus tube is about 5 voxels thick, and a third of a voxel costs 0.06 of Dice.
    EXPECT_GT(dice, name == "Sphere" ? 0.975 : 0.95) << name;
    EXPECT_EQ(result.measures.components, phantom.components) << name;
    EXPECT_EQ(result.measures.holes, phantom.holes) << name;
    EXPECT_TRUE(result.measures.closed && result.measures.manifold && result.measures.oriented);
  }
}

TEST(TSurfaceForceSource, TheRetreatFadesAsAPowerOfOnePlusThePotential)
{
  using Source = itk::TSurfaceForceSource<3>;
  EXPECT_EQ(Source::RetreatFading(-0.5, 3.0), 0.125);
  EXPECT_EQ(Source::RetreatFading(-0.5, 1.0), 0.5);
  EXPECT_EQ(Source::RetreatFading(-0.5, 0.0), 1.0);
  EXPECT_EQ(Source::RetreatFading(-0.25, 2.5), std::pow(0.75, 2.5));
  EXPECT_EQ(Source::RetreatFading(0.0, 3.0), 1.0);
  // At the strongest edge (and a rounding past it) the retreat vanishes; it never turns into a push.
  EXPECT_EQ(Source::RetreatFading(-1.0, 3.0), 0.0);
  EXPECT_EQ(Source::RetreatFading(-1.0000001, 3.0), 0.0);
}

TEST(TSurfaceImageToMeshFilter, TheSurfaceSettlesOnTheBlurredEdgeNotInsideIt)
{
  // A ball of radius 0.3 of the box, blurred by a voxel: mu - k sigma = 150 lies 0.4 voxel inside its edge. The
  // edge force must carry the surface on to the edge; with the plain edge stop (1 + P) the retreat held it short.
  const double noise = 20.0;
  const auto   phantom = MakePhantom<3>("Sphere", 64, noise);
  const double radius = 0.3 * 63.0;
  auto         offsetWith = [&](std::optional<double> power) {
    auto pipeline = MakePipeline<3>(phantom, noise);
    pipeline.evolution->SetSeedMask(ErodedSeed<3>(phantom.truth, 3));
    if (power)
    {
      pipeline.evolution->SetRetreatFadingPower(*power);
    }
    pipeline.evolution->Update();
    const auto measures = itk::TSurfacesMeshMeasures<3>::Compute(pipeline.evolution->GetOutput());
    EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented);
    // The radius of the ball of the surface's volume, less the truth's.
    return std::cbrt(3.0 * measures.measure / (4.0 * itk::Math::pi)) - radius;
  };
  const double faded = offsetWith(std::nullopt);
  const double plain = offsetWith(1.0);
  std::cout << "[ figure ] sphere: the surface lies " << faded << " voxel from the edge (default), " << plain
            << " with the plain edge stop" << std::endl;
  EXPECT_LT(std::abs(faded), 0.12);
  EXPECT_LT(plain, faded - 0.05);
}

TEST(TSurfaceImageToMeshFilter, ShrinkWrapsFromTheDomain)
{
  const double noise = 20.0;
  const auto   phantom = MakePhantom<2>("Blobs", 128, noise);
  const auto   result = Segment<2>(phantom, noise, false, true);
  const double dice = itk::LabelImageDice(result.labels, phantom.truth);
  std::cout << "[ figure ] 2D blobs shrink-wrapped: Dice " << dice << std::endl;
  EXPECT_GT(dice, 0.985);
  EXPECT_EQ(result.measures.components, phantom.components);
}

TEST(TSurfaceImageToMeshFilter, PreservedTopologyKeepsOneContourAroundTheAnnulus)
{
  // Seeded from one small disc in the ring: free topology closes the ring (a hole appears); preserved
  // topology lets the front meet itself without merging, so the model stays a disc.
  const double noise = 20.0;
  auto         phantom = MakePhantom<2>("Annulus", 128, noise);
  auto         speed = itk::TSurfaceInflationSpeedImageFilter<FloatImage<2>>::New();
  speed->SetInput(phantom.image);
  speed->SetMean(200.0);
  speed->SetStandardDeviation(noise);
  speed->SetK(2.5);
  speed->SetSmoothingSigma(1.0);
  // A seed inside the ring: the truth voxel farthest along +x from the centre row.
  FloatImage<2>::IndexType seedIndex = { { 0, 64 } };
  for (long x = 127; x >= 64; --x)
  {
    if (phantom.truth->GetPixel({ { x, 64 } }) != 0)
    {
      seedIndex[0] = x - 4;
      break;
    }
  }
  FloatImage<2>::PointType seed;
  phantom.image->TransformIndexToPhysicalPoint(seedIndex, seed);
  for (const bool preserve : { false, true })
  {
    auto evolution = itk::TSurfaceImageToMeshFilter<FloatImage<2>>::New();
    evolution->SetInput(speed->GetOutput());
    evolution->SetSeedPoints({ seed });
    evolution->SetSeedRadius(2.0);
    evolution->SetPreserveTopology(preserve);
    evolution->Update();
    const auto   measures = itk::TSurfacesMeshMeasures<2>::Compute(evolution->GetOutput());
    const double dice = itk::LabelImageDice(evolution->GetLabelImage(), phantom.truth);
    std::cout << "[ figure ] annulus from one seed, topology " << (preserve ? "preserved" : "free") << ": contours "
              << measures.components << ", holes " << measures.holes << ", Dice " << dice << std::endl;
    EXPECT_EQ(measures.components, preserve ? 1u : 2u);
    EXPECT_EQ(measures.holes, preserve ? 0u : 1u);
    EXPECT_GT(dice, 0.95);
  }
}

TEST(TSurfaceImageToMeshFilter, PreservedTopologyRunsOnTheCoarseToFineGrids)
{
  // A torus grown from one ball in its tube: the free model closes the ring (genus 1), the preserving one meets
  // itself without merging (genus 0). Both start on a coarse grid; the preserving copies keep the topology.
  const double noise = 20.0;
  const auto   phantom = MakePhantom<3>("Torus", 96, noise);
  // The seed: the middle of the tube where the centre row leaves the torus along +x.
  long first = -1, last = -1;
  for (long x = 48; x < 96; ++x)
  {
    if (phantom.truth->GetPixel({ { x, 48, 48 } }) != 0)
    {
      first = first < 0 ? x : first;
      last = x;
    }
  }
  ASSERT_GE(first, 0);
  FloatImage<3>::PointType seed;
  phantom.image->TransformIndexToPhysicalPoint({ { (first + last) / 2, 48, 48 } }, seed);
  double diceOf[2] = { 0.0, 0.0 };
  for (const bool preserve : { false, true })
  {
    const auto pipeline = MakePipeline<3>(phantom, noise);
    pipeline.evolution->SetSeedPoints({ seed });
    pipeline.evolution->SetSeedRadius(3.0);
    pipeline.evolution->SetPreserveTopology(preserve);
    pipeline.evolution->Update();
    const auto measures = itk::TSurfacesMeshMeasures<3>::Compute(pipeline.evolution->GetOutput());
    diceOf[preserve] = itk::LabelImageDice(pipeline.evolution->GetLabelImage(), phantom.truth);
    std::cout << "[ figure ] 3D torus from one seed, topology " << (preserve ? "preserved" : "free") << ": surfaces "
              << measures.components << ", genus " << measures.holes << ", Dice " << diceOf[preserve]
              << ", started on level " << pipeline.evolution->GetStartLevel() << ", "
              << pipeline.evolution->GetDeformationSteps() << " steps" << std::endl;
    EXPECT_GT(pipeline.evolution->GetStartLevel(), 0u);
    EXPECT_TRUE(pipeline.evolution->GetConverged());
    EXPECT_EQ(measures.components, 1u);
    EXPECT_EQ(measures.holes, preserve ? 0u : 1u);
    EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented);
  }
  EXPECT_GT(diceOf[0], 0.97);
  EXPECT_NEAR(diceOf[1], diceOf[0], 0.01) << "the preserving model leaves only a thin wall where it meets itself";
}

namespace
{
/** The speed filter of the noisy 2D blobs and the evolution it drives, seeded by the eroded truth. */
struct BlobsPipeline2D
{
  itk::TSurfaceInflationSpeedImageFilter<FloatImage<2>>::Pointer speed;
  itk::TSurfaceImageToMeshFilter<FloatImage<2>>::Pointer         evolution;
};

BlobsPipeline2D
MakeBlobsPipeline2D()
{
  const double noise = 20.0;
  const auto   phantom = MakePhantom<2>("Blobs", 96, noise);
  auto         speed = itk::TSurfaceInflationSpeedImageFilter<FloatImage<2>>::New();
  speed->SetInput(phantom.image);
  speed->SetMean(200.0);
  speed->SetStandardDeviation(noise);
  auto evolution = itk::TSurfaceImageToMeshFilter<FloatImage<2>>::New();
  evolution->SetInput(speed->GetOutput());
  evolution->SetSeedMask(ErodedSeed<2>(phantom.truth, 3));
  return { speed, evolution };
}
} // namespace

TEST(TSurfaceImageToMeshFilter, UpdateReExecutesOnlyWhatChangedAndReportsIterations)
{
  const auto   pipeline = MakeBlobsPipeline2D();
  const auto   evolution = pipeline.evolution;
  unsigned int iterations = 0;
  auto         counter = itk::CStyleCommand::New();
  counter->SetClientData(&iterations);
  counter->SetCallback(
    [](itk::Object *, const itk::EventObject &, void * data) { ++*static_cast<unsigned int *>(data); });
  evolution->AddObserver(itk::IterationEvent(), counter);
  evolution->Update();
  const unsigned int first = iterations;
  EXPECT_EQ(first, evolution->GetDeformationSteps());
  EXPECT_GT(first, 0u);
  EXPECT_FLOAT_EQ(evolution->GetProgress(), 1.0f);
  evolution->Update();
  EXPECT_EQ(iterations, first) << "nothing changed: no new deformation step";
  evolution->SetRigidity(0.5);
  evolution->Update();
  EXPECT_GT(iterations, first) << "a parameter changed: the evolution runs again";
}

// GenerateLabelImage off (issue 14): the update leaves the label image without a buffer and builds the same mesh; a
// caller's own rasterisation of the model into any buffer of the label grid gives the filter's label image.
TEST(TSurfaceImageToMeshFilter, WithoutTheLabelImageTheMeshIsTheSameAndTheModelRasterisesIntoAnyBuffer)
{
  const auto pipeline = MakeBlobsPipeline2D();
  const auto evolution = pipeline.evolution;
  EXPECT_TRUE(evolution->GetGenerateLabelImage());
  evolution->Update();
  const auto labels = MaskImage<2>::New();
  labels->Graft(evolution->GetLabelImage());
  labels->DisconnectPipeline();
  const auto points = evolution->GetOutput()->GetNumberOfPoints();
  const auto cells = evolution->GetOutput()->GetNumberOfCells();
  ASSERT_GT(points, 0u);

  evolution->GenerateLabelImageOff();
  evolution->Update();
  EXPECT_EQ(evolution->GetLabelImage()->GetBufferedRegion().GetNumberOfPixels(), 0u);
  EXPECT_EQ(evolution->GetLabelImage()->GetLargestPossibleRegion(), labels->GetLargestPossibleRegion());
  EXPECT_EQ(evolution->GetOutput()->GetNumberOfPoints(), points);
  EXPECT_EQ(evolution->GetOutput()->GetNumberOfCells(), cells);

  // The caller's buffer holds something else first: every pixel is written.
  auto own = MaskImage<2>::New();
  own->CopyInformation(labels);
  own->SetRegions(labels->GetLargestPossibleRegion());
  own->Allocate();
  own->FillBuffer(77);
  itk::TSurfaceModelToMesh<2>::Rasterize(*evolution->GetModel(), own.GetPointer());
  const std::size_t count = labels->GetLargestPossibleRegion().GetNumberOfPixels();
  EXPECT_TRUE(std::equal(own->GetBufferPointer(), own->GetBufferPointer() + count, labels->GetBufferPointer()));
  EXPECT_GT(std::count(own->GetBufferPointer(), own->GetBufferPointer() + count, 1), 0);
}

namespace
{
/** A straight tube of radius 1.6 voxels along x through a 40 x 24 x 24 volume, 200 inside and 50 outside, and
 * its mask: thinner than a seed ball of radius 4. */
Phantom<3>
StraightThinTube()
{
  Phantom<3> phantom;
  phantom.image = FloatImage<3>::New();
  phantom.truth = MaskImage<3>::New();
  const FloatImage<3>::RegionType region({ { 0, 0, 0 } }, { { 40, 24, 24 } });
  phantom.image->SetRegions(region);
  phantom.image->Allocate();
  phantom.truth->SetRegions(region);
  phantom.truth->Allocate();
  for (itk::ImageRegionIteratorWithIndex<FloatImage<3>> it(phantom.image, region); !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    const bool   inside = index[0] >= 3 && index[0] <= 36 && std::hypot(index[1] - 12.0, index[2] - 12.0) <= 1.6;
    it.Set(inside ? 200.f : 50.f);
    phantom.truth->SetPixel(index, inside ? 1 : 0);
  }
  phantom.components = 1;
  return phantom;
}
} // namespace

// A seed ball wider than its structure shrinks to what fits (issue 13, item 3): short of the vertices where F <= 0,
// which an expanding model would otherwise keep, and so that a structure thinner than the ball still starts a
// model where some node of the ball lies inside it.
TEST(TSurfaceImageToMeshFilter, SeedBallShrinksToFitAThinStructure)
{
  const auto phantom = StraightThinTube();
  auto       speed = itk::TSurfaceInflationSpeedImageFilter<FloatImage<3>>::New();
  speed->SetInput(phantom.image);
  speed->SetMean(200.0);
  speed->SetStandardDeviation(20.0);
  speed->SetK(2.5);
  auto edge = itk::TSurfaceEdgePotentialImageFilter<FloatImage<3>>::New();
  edge->SetInput(phantom.image);
  edge->SetSigma(1.0);
  auto evolution = itk::TSurfaceImageToMeshFilter<FloatImage<3>>::New();
  evolution->SetInput(speed->GetOutput());
  evolution->SetEdgeForceImage(edge->GetOutput());
  evolution->SetEdgePotentialImage(edge->GetPotential());
  FloatImage<3>::PointType seed;
  phantom.image->TransformIndexToPhysicalPoint({ { 6, 12, 12 } }, seed);
  evolution->SetSeedPoints({ seed });
  evolution->SetSeedRadius(4.0);
  evolution->Update();
  ASSERT_EQ(evolution->GetFittedSeedRadii().size(), 1u);
  const double fitted = evolution->GetFittedSeedRadii()[0];
  const double dice = itk::LabelImageDice(evolution->GetLabelImage(), phantom.truth);
  const auto   measures = itk::TSurfacesMeshMeasures<3>::Compute(evolution->GetOutput());
  std::cout << "[ figure ] seed ball of radius 4 in a tube of radius 1.6: fitted radius " << fitted << ", Dice " << dice
            << ", started on level " << evolution->GetStartLevel() << std::endl;
  EXPECT_LT(fitted, 1.6);
  EXPECT_GT(fitted, 0.0);
  EXPECT_GT(dice, 0.8) << "the model follows the tube from its end";
  EXPECT_EQ(measures.components, 1u);
  EXPECT_TRUE(measures.closed && measures.manifold && measures.oriented);

  // A seed that really lies outside the intensity model is still reported.
  phantom.image->TransformIndexToPhysicalPoint({ { 20, 4, 4 } }, seed);
  evolution->SetSeedPoints({ seed });
  try
  {
    evolution->Update();
    FAIL() << "a seed in the background must be reported";
  }
  catch (const itk::ExceptionObject & error)
  {
    EXPECT_NE(std::string(error.GetDescription()).find("vanished"), std::string::npos) << error.GetDescription();
  }
}

TEST(TSurfaceImageToMeshFilter, ReportsAVanishingModelAndBadParameters)
{
  const double noise = 20.0;
  const auto   phantom = MakePhantom<2>("Blobs", 96, noise);
  auto         speed = itk::TSurfaceInflationSpeedImageFilter<FloatImage<2>>::New();
  speed->SetInput(phantom.image);
  speed->SetMean(1000.0); // no pixel is near this: every seed retreats
  speed->SetStandardDeviation(noise);
  auto evolution = itk::TSurfaceImageToMeshFilter<FloatImage<2>>::New();
  evolution->SetInput(speed->GetOutput());
  evolution->SetSeedMask(ErodedSeed<2>(phantom.truth, 3));
  try
  {
    evolution->Update();
    FAIL() << "a model whose every seed retreats must be reported";
  }
  catch (const itk::ExceptionObject & error)
  {
    EXPECT_NE(std::string(error.GetDescription()).find("vanished"), std::string::npos) << error.GetDescription();
  }
  speed->SetMean(200.0);
  evolution->SetInflationWeight(-1.0);
  EXPECT_THROW(evolution->Update(), itk::ExceptionObject);
  evolution->SetInflationWeight(1.0);
  evolution->SetStepsPerDeformation(0);
  EXPECT_THROW(evolution->Update(), itk::ExceptionObject);
}

TEST(TSurfaceImageToMeshFilter, ThinStructuresAreFollowedFromASeedAtTheirEnd)
{
  // Two cases of the thin-structure family (test support): a comb of 5.7-6.4-voxel teeth and a curved tube 4.2
  // voxels wide, both on anisotropic grids, blurred by a voxel and noisy, seeded near one end (thesis Figs
  // 5.1-5.3 show a model following such a tube from one seed). The defaults (three grid levels, the finer ones
  // freezing after one step without advance) must find what the conservative configuration finds: one grid,
  // freezing after 6 unchanged steps, p = 1.2. Before FreezingMotion and the coarse-seed rule the defaults gave
  // 0.09 and 0.003.
  using Family = itk::PhantomThinStructureFamily<2>;
  using EvolutionType = itk::TSurfaceImageToMeshFilter<FloatImage<2>>;
  constexpr double noise = 20.0;
  for (const std::uint64_t seed : { 6u, 20u })
  {
    const Family::CaseDescription description = Family::Generate(seed);
    const auto &                  geometry = description.geometry;
    auto                          source = itk::PhantomImageSource<FloatImage<2>>::New();
    const double                  smallestSpacing = std::min(geometry.spacing[0], geometry.spacing[1]);
    source->SetShape(description.shape);
    source->SetSize(geometry.size);
    source->SetSpacing(geometry.spacing);
    source->SetOrigin(geometry.origin);
    source->SetDirection(geometry.direction);
    source->SetBlurSigma(smallestSpacing);
    source->SetNoiseStandardDeviation(noise);
    source->SetRandomSeed(description.noiseSeed);
    source->Update();
    auto dice = [&](bool conservative) {
      // As the tool connects the filters: both smoothings at the smallest spacing.
      auto edge = itk::TSurfaceEdgePotentialImageFilter<FloatImage<2>>::New();
      edge->SetInput(source->GetOutput());
      edge->SetSigma(smallestSpacing);
      auto speed = itk::TSurfaceInflationSpeedImageFilter<FloatImage<2>>::New();
      speed->SetInput(edge->GetSmoothed());
      speed->SetSmoothingSigma(0.0);
      speed->SetMean(200.0);
      speed->SetStandardDeviation(noise);
      speed->SetK(2.5);
      auto evolution = EvolutionType::New();
      evolution->SetInput(speed->GetOutput());
      evolution->SetEdgeForceImage(edge->GetOutput());
      evolution->SetEdgePotentialImage(edge->GetPotential());
      evolution->SetSeedPoints({ description.seedPoint });
      evolution->SetSeedRadius(description.seedRadius);
      if (conservative)
      {
        evolution->SetNumberOfResolutionLevels(1);
        evolution->SetFreezingTemperature(6);
        evolution->SetEdgeWeight(1.2);
      }
      evolution->Update();
      EXPECT_TRUE(evolution->GetConverged());
      return itk::LabelImageDice(evolution->GetLabelImage(), source->GetMask());
    };
    const double followed = dice(false);
    const double reference = dice(true);
    std::cout << "[ figure ] 2D " << description.name << " (" << description.smallestWidthInVoxels << "-"
              << description.largestWidthInVoxels << " voxels wide) from one end: Dice " << followed
              << " (the conservative configuration: " << reference << ")" << std::endl;
    EXPECT_GT(followed, 0.9) << description.name;
    EXPECT_GT(followed, reference - 0.01) << description.name;
  }
}
