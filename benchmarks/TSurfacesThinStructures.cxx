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

// Writes cases of the randomised family of thin structures (itk::PhantomThinStructureFamily) for
// benchmarks/thin_structures.py:
//
//   TSurfacesThinStructures OUTPUT_DIR [--count 8] [--first 1] [--dimension 2|3|both]
//                           [--noise 20] [--blur 1] [--k 2.5]
//
// For each dimension asked for, the cases of the seeds FIRST .. FIRST + COUNT - 1 (the kind follows the
// seed: seed % 4 is CurvedTube, Spiral, Comb, Tree), each as
//
//   CASE.nii.gz        float image: 200 inside, 50 outside, Gaussian blur of --blur voxels of the smallest
//                      spacing, additive Gaussian noise of --noise (the case's own fixed random seed);
//   CASE_truth.nii.gz  the exact mask (unsigned char, 1 where the voxel centre is inside the shape);
//   CASE.json          the sidecar: geometry, the seed at one end and its radius (half the radius of the
//                      tube it lies in), intensity model (mean 200, stddev = the noise, k), true topology,
//                      kind, widths.
//
// The same seed gives the same files byte for byte. The last line of stdout is a JSON list of the cases.

#include "TSurfacesImageFiles.h"
#include "TSurfacesJson.h"
#include "TSurfacesProgram.h"
#include "itkConnectedComponentImageFilter.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIterator.h"
#include "itkPhantomImageSource.h"
#include "itkPhantomThinStructureFamily.h"

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using tsurfaces::JsonNumber;
using tsurfaces::ParseFiniteNumber;
using tsurfaces::UsageError;

constexpr const char * UsageText =
  "usage: TSurfacesThinStructures OUTPUT_DIR [--count 8] [--first 1] [--dimension 2|3|both]\n"
  "                               [--noise 20] [--blur 1] [--k 2.5]\n";

struct Settings
{
  std::string   outputDirectory;
  std::uint64_t count{ 8 };
  std::uint64_t first{ 1 };
  std::string   dimension{ "both" };
  double        noise{ 20.0 };
  double        blurInVoxels{ 1.0 };
  double        k{ 2.5 };
  double        insideValue{ 200.0 };
  double        outsideValue{ 50.0 };
};

std::uint64_t
ParseWholeNumber(const std::string & text, const std::string & what)
{
  const double value = ParseFiniteNumber(text, what);
  if (value < 0.0 || value != static_cast<double>(static_cast<std::uint64_t>(value)))
  {
    throw UsageError(what + ": not a whole number: \"" + text + "\"");
  }
  return static_cast<std::uint64_t>(value);
}

void
ApplyOption(Settings & settings, const std::string & option, const std::string & value)
{
  if (option == "--count")
  {
    settings.count = ParseWholeNumber(value, option);
  }
  else if (option == "--first")
  {
    settings.first = ParseWholeNumber(value, option);
  }
  else if (option == "--dimension")
  {
    if (value != "2" && value != "3" && value != "both")
    {
      throw UsageError("--dimension expects 2, 3 or both, got \"" + value + "\"");
    }
    settings.dimension = value;
  }
  else if (option == "--noise")
  {
    settings.noise = ParseFiniteNumber(value, option);
  }
  else if (option == "--blur")
  {
    settings.blurInVoxels = ParseFiniteNumber(value, option);
  }
  else if (option == "--k")
  {
    settings.k = ParseFiniteNumber(value, option);
  }
  else
  {
    throw UsageError("unknown option " + option);
  }
}

Settings
ParseSettings(int argc, char * argv[])
{
  Settings settings;
  settings.outputDirectory = tsurfaces::ParseOutputDirectoryAndOptions(
    argc, argv, UsageText, [&settings](const std::string & option, const std::string & value) {
      ApplyOption(settings, option, value);
    });
  if (settings.noise < 0.0 || settings.blurInVoxels < 0.0 || settings.k <= 0.0)
  {
    throw UsageError("--noise and --blur must not be negative, --k must be positive");
  }
  return settings;
}

template <typename TVector>
std::string
JsonVector(const TVector & vector, unsigned int count)
{
  std::string text = "[";
  for (unsigned int i = 0; i < count; ++i)
  {
    text += (i == 0 ? "" : ", ") + JsonNumber(static_cast<double>(vector[i]));
  }
  return text + "]";
}

template <typename TMatrix>
std::string
JsonMatrix(const TMatrix & matrix, unsigned int count)
{
  std::string text = "[";
  for (unsigned int row = 0; row < count; ++row)
  {
    text += (row == 0 ? "" : ", ") + JsonVector(matrix[row], count);
  }
  return text + "]";
}

/** What the program measures on the exact mask. */
struct MaskFigures
{
  size_t voxels{ 0 };
  size_t components{ 0 };
  bool   seedVoxelInside{ false };
};

template <unsigned int VDimension>
MaskFigures
MeasureMask(const itk::Image<unsigned char, VDimension> * mask, const itk::Point<double, VDimension> & seed)
{
  using MaskType = itk::Image<unsigned char, VDimension>;
  using LabelType = itk::Image<unsigned int, VDimension>;
  auto components = itk::ConnectedComponentImageFilter<MaskType, LabelType>::New();
  components->SetInput(mask);
  components->SetFullyConnected(true);
  components->Update();
  MaskFigures figures;
  figures.components = components->GetObjectCount();
  for (itk::ImageRegionConstIterator<MaskType> it(mask, mask->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    figures.voxels += it.Get() != 0 ? 1 : 0;
  }
  typename MaskType::IndexType index;
  figures.seedVoxelInside = mask->TransformPhysicalPointToIndex(seed, index) && mask->GetPixel(index) != 0;
  return figures;
}

template <unsigned int VDimension>
void
WriteSidecar(const Settings &                                                              settings,
             const typename itk::PhantomThinStructureFamily<VDimension>::CaseDescription & description,
             const MaskFigures &                                                           figures,
             const std::string &                                                           base)
{
  using FamilyType = itk::PhantomThinStructureFamily<VDimension>;
  const auto &  geometry = description.geometry;
  const double  mean = settings.insideValue;
  const double  stddev = settings.noise;
  std::ofstream json(base + ".json");
  json << "{\n"
       << "  \"case\": \"" << description.name << "\",\n"
       << "  \"family\": \"PhantomThinStructureFamily\",\n"
       << "  \"family_seed\": " << description.seed << ",\n"
       << "  \"kind\": \"" << FamilyType::KindName(description.kind) << "\",\n"
       << "  \"dimension\": " << VDimension << ",\n"
       << "  \"image\": \"" << description.name << ".nii.gz\",\n"
       << "  \"truth\": \"" << description.name << "_truth.nii.gz\",\n"
       << "  \"size\": " << JsonVector(geometry.size, VDimension) << ",\n"
       << "  \"spacing\": " << JsonVector(geometry.spacing, VDimension) << ",\n"
       << "  \"origin\": " << JsonVector(geometry.origin, VDimension) << ",\n"
       << "  \"direction\": " << JsonMatrix(geometry.direction, VDimension) << ",\n"
       << "  \"anisotropic\": " << (geometry.anisotropic ? "true" : "false") << ",\n"
       << "  \"rotation_degrees\": " << JsonNumber(geometry.rotationDegrees) << ",\n"
       << "  \"seeds\": [" << JsonVector(description.seedPoint, VDimension) << "],\n"
       << "  \"seed_depth\": " << JsonNumber(-description.shape->Evaluate(description.seedPoint)) << ",\n"
       << "  \"seed_radius\": " << JsonNumber(description.seedRadius) << ",\n"
       << "  \"seed_tube_radius\": " << JsonNumber(description.seedTubeRadius) << ",\n"
       << "  \"width_voxels\": {\"smallest\": " << JsonNumber(description.smallestWidthInVoxels)
       << ", \"largest\": " << JsonNumber(description.largestWidthInVoxels) << "},\n"
       << "  \"tubes\": " << description.tubes.size() << ",\n"
       << "  \"centreline_length\": " << JsonNumber(description.centrelineLength) << ",\n"
       << "  \"intensity\": {\"inside\": " << JsonNumber(settings.insideValue)
       << ", \"outside\": " << JsonNumber(settings.outsideValue) << ", \"mean\": " << JsonNumber(mean)
       << ", \"stddev\": " << JsonNumber(stddev) << ", \"k\": " << JsonNumber(settings.k)
       << ", \"lower\": " << JsonNumber(mean - settings.k * stddev)
       << ", \"upper\": " << JsonNumber(mean + settings.k * stddev) << "},\n"
       << "  \"noise_stddev\": " << JsonNumber(settings.noise) << ",\n"
       << "  \"blur_voxels\": " << JsonNumber(settings.blurInVoxels) << ",\n"
       << "  \"random_seed\": " << description.noiseSeed << ",\n"
       << "  \"components\": " << description.components << ",\n"
       << "  \"holes\": " << description.holes << ",\n"
       << "  \"mask_components\": " << figures.components << ",\n"
       << "  \"seed_voxel_inside\": " << (figures.seedVoxelInside ? "true" : "false") << ",\n"
       << "  \"truth_voxels\": " << figures.voxels << "\n"
       << "}\n";
  if (!json)
  {
    throw std::runtime_error("cannot write " + base + ".json");
  }
}


template <unsigned int VDimension>
std::string
WriteCase(const Settings & settings, std::uint64_t seed)
{
  using FamilyType = itk::PhantomThinStructureFamily<VDimension>;
  using ImageType = itk::Image<float, VDimension>;
  using SourceType = itk::PhantomImageSource<ImageType>;

  const typename FamilyType::CaseDescription description = FamilyType::Generate(seed);
  const auto &                               geometry = description.geometry;
  double                                     smallestSpacing = geometry.spacing[0];
  for (unsigned int axis = 1; axis < VDimension; ++axis)
  {
    smallestSpacing = std::min(smallestSpacing, geometry.spacing[axis]);
  }
  auto source = SourceType::New();
  source->SetShape(description.shape);
  source->SetSize(geometry.size);
  source->SetSpacing(geometry.spacing);
  source->SetOrigin(geometry.origin);
  source->SetDirection(geometry.direction);
  source->SetInsideValue(settings.insideValue);
  source->SetOutsideValue(settings.outsideValue);
  source->SetBlurSigma(settings.blurInVoxels * smallestSpacing);
  source->SetNoiseStandardDeviation(settings.noise);
  source->SetRandomSeed(description.noiseSeed);
  source->Update();

  const std::string base = settings.outputDirectory + "/" + description.name;
  WriteCompressed(source->GetOutput(), base + ".nii.gz");
  WriteCompressed(source->GetMask(), base + "_truth.nii.gz");
  const MaskFigures figures = MeasureMask<VDimension>(source->GetMask(), description.seedPoint);
  WriteSidecar<VDimension>(settings, description, figures, base);
  if (figures.components != description.components || !figures.seedVoxelInside)
  {
    std::cerr << "TSurfacesThinStructures: warning: " << description.name << ": the mask has " << figures.components
              << " components (the shape " << description.components << "), the seed's voxel is "
              << (figures.seedVoxelInside ? "inside" : "outside") << std::endl;
  }
  return description.name;
}

template <unsigned int VDimension>
void
WriteDimension(const Settings & settings, std::vector<std::string> & written)
{
  for (std::uint64_t seed = settings.first; seed < settings.first + settings.count; ++seed)
  {
    written.push_back(WriteCase<VDimension>(settings, seed));
  }
}

} // namespace

int
main(int argc, char * argv[])
{
  return tsurfaces::RunReportingErrors("TSurfacesThinStructures", UsageText, [&]() -> int {
    const Settings           settings = ParseSettings(argc, argv);
    std::vector<std::string> written;
    if (settings.dimension != "3")
    {
      WriteDimension<2>(settings, written);
    }
    if (settings.dimension != "2")
    {
      WriteDimension<3>(settings, written);
    }
    std::string list = "[";
    for (size_t i = 0; i < written.size(); ++i)
    {
      list += (i == 0 ? "\"" : ", \"") + written[i] + "\"";
    }
    std::cout << list << "]" << std::endl;
    return EXIT_SUCCESS;
  });
}
