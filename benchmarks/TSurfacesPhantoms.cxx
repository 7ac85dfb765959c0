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

// Writes the phantom cases of the side-by-side comparison (benchmarks/compare_peers.py):
//
//   TSurfacesPhantoms OUTPUT_DIR [--size2 256] [--size3 96] [--noise 20] [--blur 1] [--k 2.5]
//                     [--oblique Torus|none] [--only CASE,CASE,...]
//
// For every name of itk::PhantomShapeCatalogue<2>::Names() and <3>::Names() (the case is the name with
// "2D" or "3D" appended), and for one extra 3D case "<Name>3DOblique" on an anisotropic grid (spacing
// 1 x 1 x 1.5) with a rotated direction (30 degrees about (1, 2, 2) / 3) and a non-zero origin:
//
//   CASE.nii.gz        float image: 200 inside, 50 outside, Gaussian blur of --blur (physical units),
//                      additive Gaussian noise of --noise (a fixed random seed per case);
//   CASE_truth.nii.gz  the exact mask (unsigned char, 1 where the voxel centre is inside the shape);
//   CASE.json          the sidecar: geometry, seeds, seed radius, intensity model, true topology.
//
// Seeds: one per connected component of the exact mask (26- / 8-connected), at the voxel centre where
// the shape's signed distance is most negative (the deepest point of that component). The seed radius,
// shared by all seeds, is half the smallest of those depths, capped at 4 times the largest spacing, so
// every seed ball lies well inside its component. The intensity model is mean = inside value,
// stddev = the noise, k as given: thresholds mean -/+ k stddev.
// The last line of stdout is a JSON list of the cases written.

#include "TSurfacesImageFiles.h"
#include "TSurfacesJson.h"
#include "TSurfacesProgram.h"
#include "itkConnectedComponentImageFilter.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkPhantomImageSource.h"
#include "itkPhantomShapeCatalogue.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using tsurfaces::JsonNumber;

constexpr const char * UsageText =
  "usage: TSurfacesPhantoms OUTPUT_DIR [--size2 256] [--size3 96] [--noise 20] [--blur 1] [--k 2.5]\n"
  "                         [--oblique Torus|none] [--only CASE,CASE,...]\n";

using tsurfaces::UsageError;

struct Settings
{
  std::string           outputDirectory;
  unsigned int          size2{ 256 };
  unsigned int          size3{ 96 };
  double                noise{ 20.0 };
  double                blur{ 1.0 };
  double                k{ 2.5 };
  std::string           oblique{ "Torus" };
  std::set<std::string> only;
  double                insideValue{ 200.0 };
  double                outsideValue{ 50.0 };
};

using tsurfaces::ParseFiniteNumber;

/** Applies one `--NAME VALUE` option to the settings. */
void
ApplyOption(Settings & settings, const std::string & word, const std::string & value)
{
  if (word == "--size2")
  {
    settings.size2 = static_cast<unsigned int>(ParseFiniteNumber(value, word));
  }
  else if (word == "--size3")
  {
    settings.size3 = static_cast<unsigned int>(ParseFiniteNumber(value, word));
  }
  else if (word == "--noise")
  {
    settings.noise = ParseFiniteNumber(value, word);
  }
  else if (word == "--blur")
  {
    settings.blur = ParseFiniteNumber(value, word);
  }
  else if (word == "--k")
  {
    settings.k = ParseFiniteNumber(value, word);
  }
  else if (word == "--oblique")
  {
    settings.oblique = value;
  }
  else if (word == "--only")
  {
    std::stringstream stream(value);
    std::string       item;
    while (std::getline(stream, item, ','))
    {
      if (!item.empty())
      {
        settings.only.insert(item);
      }
    }
  }
  else
  {
    throw UsageError("unknown option " + word);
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
  if (settings.size2 < 16 || settings.size3 < 16)
  {
    throw UsageError("--size2 and --size3 must be at least 16");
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

/** The geometry of one case. */
template <unsigned int VDimension>
struct Geometry
{
  using ImageType = itk::Image<float, VDimension>;
  typename ImageType::SizeType      size;
  typename ImageType::SpacingType   spacing;
  typename ImageType::PointType     origin;
  typename ImageType::DirectionType direction;
};

/** The rotation by `degrees` about `axis` (Rodrigues' formula). */
itk::Matrix<double, 3, 3>
Rotation(itk::Vector<double, 3> axis, double degrees)
{
  axis.Normalize();
  const double              angle = degrees * itk::Math::pi / 180.0;
  const double              c = std::cos(angle);
  const double              s = std::sin(angle);
  itk::Matrix<double, 3, 3> rotation;
  for (unsigned int row = 0; row < 3; ++row)
  {
    for (unsigned int column = 0; column < 3; ++column)
    {
      rotation[row][column] = (1.0 - c) * axis[row] * axis[column] + (row == column ? c : 0.0);
    }
  }
  rotation[0][1] -= s * axis[2];
  rotation[0][2] += s * axis[1];
  rotation[1][0] += s * axis[2];
  rotation[1][2] -= s * axis[0];
  rotation[2][0] -= s * axis[1];
  rotation[2][1] += s * axis[0];
  return rotation;
}

/** The largest axis-aligned physical cube, centred on the image domain, that the (possibly rotated)
 * image domain contains: its lowest corner and its extent. */
template <unsigned int VDimension>
void
InscribedBox(const Geometry<VDimension> &                         geometry,
             typename itk::PhantomShape<VDimension>::PointType &  lowest,
             typename itk::PhantomShape<VDimension>::VectorType & extent)
{
  // The domain is the set of continuous indices in [-0.5, N - 0.5] on every axis.
  typename itk::PhantomShape<VDimension>::PointType centre;
  double                                            halfSide = std::numeric_limits<double>::infinity();
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    centre[row] = geometry.origin[row];
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      centre[row] += geometry.direction[row][column] * geometry.spacing[column] * 0.5 *
                     (static_cast<double>(geometry.size[column]) - 1.0);
    }
  }
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    // A cube offset v (|v_j| <= a) has the coordinate sum_j D[j][axis] v_j along image axis `axis`.
    double spread = 0.0;
    for (unsigned int j = 0; j < VDimension; ++j)
    {
      spread += std::abs(geometry.direction[j][axis]);
    }
    const double halfLength = 0.5 * static_cast<double>(geometry.size[axis]) * geometry.spacing[axis];
    halfSide = std::min(halfSide, halfLength / spread);
  }
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    lowest[axis] = centre[axis] - halfSide;
    extent[axis] = 2.0 * halfSide;
  }
}

/** The source of a case's float image and its exact mask (an Image<unsigned char>). */
template <unsigned int VDimension>
using PhantomSource = itk::PhantomImageSource<itk::Image<float, VDimension>>;
template <unsigned int VDimension>
using MaskImage = typename PhantomSource<VDimension>::MaskImageType;
template <unsigned int VDimension>
using PhysicalPoint = typename itk::Image<float, VDimension>::PointType;

/** The phantom image of one case (its output 0) and its exact mask (GetMask()), generated. */
template <unsigned int VDimension>
typename PhantomSource<VDimension>::Pointer
GeneratePhantom(const Settings &                                                            settings,
                const typename itk::PhantomShapeCatalogue<VDimension>::PhantomDescription & description,
                const Geometry<VDimension> &                                                geometry,
                unsigned int                                                                randomSeed)
{
  auto source = PhantomSource<VDimension>::New();
  source->SetShape(description.shape);
  source->SetSize(geometry.size);
  source->SetSpacing(geometry.spacing);
  source->SetOrigin(geometry.origin);
  source->SetDirection(geometry.direction);
  source->SetInsideValue(settings.insideValue);
  source->SetOutsideValue(settings.outsideValue);
  source->SetBlurSigma(settings.blur);
  source->SetNoiseStandardDeviation(settings.noise);
  source->SetRandomSeed(randomSeed);
  source->Update();
  return source;
}


/** The deepest voxel centre of one connected component of the exact mask. */
template <unsigned int VDimension>
struct DeepestVoxel
{
  double                    depth{ -std::numeric_limits<double>::infinity() };
  PhysicalPoint<VDimension> point{};
  size_t                    voxels{ 0 };
};

/** The seeds of a case: the deepest voxel of each connected component of the exact mask (by component
 * label), the number of mask voxels, and the seed radius shared by all seeds. */
template <unsigned int VDimension>
struct CaseSeeds
{
  std::map<unsigned int, DeepestVoxel<VDimension>> deepest;
  size_t                                           truthVoxels{ 0 };
  double                                           radius{ 0.0 };
};

/** The deepest voxel centre (most negative signed distance of `shape`) of each 26- / 8-connected
 * component of `mask`, and the number of mask voxels. */
template <unsigned int VDimension>
void
FindDeepestVoxels(const MaskImage<VDimension> *         mask,
                  const itk::PhantomShape<VDimension> & shape,
                  CaseSeeds<VDimension> &               seeds)
{
  using LabelType = itk::Image<unsigned int, VDimension>;
  auto components = itk::ConnectedComponentImageFilter<MaskImage<VDimension>, LabelType>::New();
  components->SetInput(mask);
  components->SetFullyConnected(true);
  components->Update();
  itk::ImageRegionConstIteratorWithIndex<LabelType> it(components->GetOutput(),
                                                       components->GetOutput()->GetLargestPossibleRegion());
  PhysicalPoint<VDimension>                         point;
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() == 0)
    {
      continue;
    }
    ++seeds.truthVoxels;
    mask->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    const double               depth = -shape.Evaluate(point);
    DeepestVoxel<VDimension> & record = seeds.deepest[it.Get()];
    ++record.voxels;
    if (depth > record.depth)
    {
      record.depth = depth;
      record.point = point;
    }
  }
}

/** Half the smallest depth of the seeds, capped at 4 times the largest spacing. */
template <unsigned int VDimension>
double
SeedRadius(const CaseSeeds<VDimension> & seeds, const Geometry<VDimension> & geometry)
{
  double smallestDepth = std::numeric_limits<double>::infinity();
  double largestSpacing = 0.0;
  for (const auto & entry : seeds.deepest)
  {
    smallestDepth = std::min(smallestDepth, entry.second.depth);
  }
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    largestSpacing = std::max(largestSpacing, geometry.spacing[axis]);
  }
  return std::min(0.5 * smallestDepth, 4.0 * largestSpacing);
}

/** One seed per connected component of the exact mask, at its deepest voxel centre, and their radius. */
template <unsigned int VDimension>
CaseSeeds<VDimension>
PlaceSeeds(const MaskImage<VDimension> *         mask,
           const itk::PhantomShape<VDimension> & shape,
           const Geometry<VDimension> &          geometry)
{
  CaseSeeds<VDimension> seeds;
  FindDeepestVoxels<VDimension>(mask, shape, seeds);
  seeds.radius = SeedRadius(seeds, geometry);
  return seeds;
}

/** The JSON lists of the seeds' points and of their depths. */
template <unsigned int VDimension>
void
JsonSeedLists(const CaseSeeds<VDimension> & seeds, std::string & points, std::string & depths)
{
  points = "[";
  depths = "[";
  bool first = true;
  for (const auto & entry : seeds.deepest)
  {
    points += (first ? "" : ", ") + JsonVector(entry.second.point, VDimension);
    depths += (first ? "" : ", ") + JsonNumber(entry.second.depth);
    first = false;
  }
  points += "]";
  depths += "]";
}

/** The direction matrix as a JSON list of its rows. */
template <unsigned int VDimension>
std::string
JsonDirection(const Geometry<VDimension> & geometry)
{
  std::string direction = "[";
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    direction += (row == 0 ? "" : ", ") + JsonVector(geometry.direction[row], VDimension);
  }
  return direction + "]";
}

/** The intensity model as a JSON object: mean = inside value, stddev = the noise, thresholds mean -/+ k stddev. */
std::string
JsonIntensity(const Settings & settings)
{
  const double       mean = settings.insideValue;
  const double       stddev = settings.noise;
  std::ostringstream intensity;
  intensity << "{\"inside\": " << JsonNumber(settings.insideValue)
            << ", \"outside\": " << JsonNumber(settings.outsideValue) << ", \"mean\": " << JsonNumber(mean)
            << ", \"stddev\": " << JsonNumber(stddev) << ", \"k\": " << JsonNumber(settings.k)
            << ", \"lower\": " << JsonNumber(mean - settings.k * stddev)
            << ", \"upper\": " << JsonNumber(mean + settings.k * stddev) << "}";
  return intensity.str();
}

/** CASE.json: geometry, seeds, seed radius, intensity model and the true topology of the case. */
template <unsigned int VDimension>
void
WriteSidecar(const Settings &                                                            settings,
             const std::string &                                                         caseName,
             const typename itk::PhantomShapeCatalogue<VDimension>::PhantomDescription & description,
             const Geometry<VDimension> &                                                geometry,
             unsigned int                                                                randomSeed,
             const CaseSeeds<VDimension> &                                               seeds)
{
  std::string points;
  std::string depths;
  JsonSeedLists(seeds, points, depths);
  const std::string fileName = settings.outputDirectory + "/" + caseName + ".json";
  std::ofstream     json(fileName);
  json << "{\n"
       << "  \"case\": \"" << caseName << "\",\n"
       << "  \"phantom\": \"" << description.name << "\",\n"
       << "  \"dimension\": " << VDimension << ",\n"
       << "  \"image\": \"" << caseName << ".nii.gz\",\n"
       << "  \"truth\": \"" << caseName << "_truth.nii.gz\",\n"
       << "  \"size\": " << JsonVector(geometry.size, VDimension) << ",\n"
       << "  \"spacing\": " << JsonVector(geometry.spacing, VDimension) << ",\n"
       << "  \"origin\": " << JsonVector(geometry.origin, VDimension) << ",\n"
       << "  \"direction\": " << JsonDirection(geometry) << ",\n"
       << "  \"seeds\": " << points << ",\n"
       << "  \"seed_depths\": " << depths << ",\n"
       << "  \"seed_radius\": " << JsonNumber(seeds.radius) << ",\n"
       << "  \"intensity\": " << JsonIntensity(settings) << ",\n"
       << "  \"noise_stddev\": " << JsonNumber(settings.noise) << ",\n"
       << "  \"blur_sigma\": " << JsonNumber(settings.blur) << ",\n"
       << "  \"random_seed\": " << randomSeed << ",\n"
       << "  \"components\": " << description.components << ",\n"
       << "  \"holes\": " << description.holes << ",\n"
       << "  \"mask_components\": " << seeds.deepest.size() << ",\n"
       << "  \"truth_voxels\": " << seeds.truthVoxels << ",\n"
       << "  \"exact_measure\": " << JsonNumber(description.shape->ExactMeasure()) << "\n"
       << "}\n";
  if (!json)
  {
    throw std::runtime_error("cannot write " + fileName);
  }
}

/** CASE.nii.gz, CASE_truth.nii.gz and CASE.json in the output directory. */
template <unsigned int VDimension>
void
WriteCase(const Settings &                                                            settings,
          const std::string &                                                         caseName,
          const typename itk::PhantomShapeCatalogue<VDimension>::PhantomDescription & description,
          const Geometry<VDimension> &                                                geometry,
          unsigned int                                                                randomSeed)
{
  const auto        source = GeneratePhantom<VDimension>(settings, description, geometry, randomSeed);
  const std::string base = settings.outputDirectory + "/" + caseName;
  WriteCompressed(source->GetOutput(), base + ".nii.gz");
  WriteCompressed(source->GetMask(), base + "_truth.nii.gz");
  const CaseSeeds<VDimension> seeds = PlaceSeeds<VDimension>(source->GetMask(), *description.shape, geometry);
  WriteSidecar<VDimension>(settings, caseName, description, geometry, randomSeed, seeds);
  if (seeds.deepest.size() != description.components)
  {
    std::cerr << "TSurfacesPhantoms: warning: " << caseName << ": the mask has " << seeds.deepest.size()
              << " components, the shape " << description.components << std::endl;
  }
}

template <unsigned int VDimension>
void
WriteDimension(const Settings & settings, std::vector<std::string> & written, unsigned int & randomSeed)
{
  using CatalogueType = itk::PhantomShapeCatalogue<VDimension>;
  const unsigned int   side = VDimension == 2 ? settings.size2 : settings.size3;
  Geometry<VDimension> geometry;
  geometry.size.Fill(side);
  geometry.spacing.Fill(1.0);
  geometry.origin.Fill(0.0);
  geometry.direction.SetIdentity();
  typename CatalogueType::PointType  lowest;
  typename CatalogueType::VectorType extent;
  InscribedBox(geometry, lowest, extent);
  const std::string suffix = std::to_string(VDimension) + "D";
  for (const std::string & name : CatalogueType::Names())
  {
    ++randomSeed;
    const std::string caseName = name + suffix;
    if (!settings.only.empty() && settings.only.count(caseName) == 0)
    {
      continue;
    }
    WriteCase<VDimension>(settings, caseName, CatalogueType::ByName(name, lowest, extent), geometry, randomSeed);
    written.push_back(caseName);
  }
}

void
WriteOblique(const Settings & settings, std::vector<std::string> & written, unsigned int & randomSeed)
{
  ++randomSeed;
  if (settings.oblique == "none")
  {
    return;
  }
  const std::string caseName = settings.oblique + "3DOblique";
  if (!settings.only.empty() && settings.only.count(caseName) == 0)
  {
    return;
  }
  using CatalogueType = itk::PhantomShapeCatalogue<3>;
  Geometry<3> geometry;
  geometry.size[0] = settings.size3;
  geometry.size[1] = settings.size3;
  geometry.size[2] = static_cast<itk::SizeValueType>(std::lround(settings.size3 / 1.5));
  geometry.spacing[0] = 1.0;
  geometry.spacing[1] = 1.0;
  geometry.spacing[2] = 1.5;
  geometry.origin[0] = 10.0;
  geometry.origin[1] = -20.0;
  geometry.origin[2] = 5.0;
  itk::Vector<double, 3> axis;
  axis[0] = 1.0;
  axis[1] = 2.0;
  axis[2] = 2.0;
  geometry.direction = Rotation(axis, 30.0);
  CatalogueType::PointType  lowest;
  CatalogueType::VectorType extent;
  InscribedBox(geometry, lowest, extent);
  WriteCase<3>(settings, caseName, CatalogueType::ByName(settings.oblique, lowest, extent), geometry, randomSeed);
  written.push_back(caseName);
}

} // namespace

int
main(int argc, char * argv[])
{
  return tsurfaces::RunReportingErrors("TSurfacesPhantoms", UsageText, [&]() -> int {
    const Settings           settings = ParseSettings(argc, argv);
    std::vector<std::string> written;
    unsigned int             randomSeed = 20240;
    WriteDimension<2>(settings, written, randomSeed);
    WriteDimension<3>(settings, written, randomSeed);
    WriteOblique(settings, written, randomSeed);
    std::string list = "[";
    for (size_t i = 0; i < written.size(); ++i)
    {
      list += (i == 0 ? "\"" : ", \"") + written[i] + "\"";
    }
    std::cout << list << "]" << std::endl;
    return EXIT_SUCCESS;
  });
}
