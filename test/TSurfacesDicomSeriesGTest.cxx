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

// A DICOM series directory as the tool's INPUT (tools/common/TSurfacesDicomSeries.h, issue 18): the test writes a
// volume with an oblique direction as a series of slices (and a shorter second series beside it), reads it back as
// the tool does, and runs the tool on the directory and on the volume. The tool does not link GDCM: it loads the
// DICOM module (tools/dicom) for these runs, and for a single DICOM file in or out.

#include "TSurfacesIsolatedReading.h"

#include "itkGDCMImageIO.h"
#include "itkGDCMImageIOFactory.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMetaDataObject.h"
#include "itkMetaImageIOFactory.h"
#include "itkRegionOfInterestImageFilter.h"

#include "gtest/gtest.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace
{
using ShortVolume = itk::Image<short, 3>;
using FloatVolume = itk::Image<float, 3>;

constexpr const char * StudyUid = "1.2.826.0.1.3680043.8.498.1";
constexpr const char * VolumeUid = "1.2.826.0.1.3680043.8.498.1.1";
constexpr const char * ShortUid = "1.2.826.0.1.3680043.8.498.1.2";

/** A ball of radius 7 (value 100 over 20, with a gentle ramp along x) on an oblique, anisotropic 40 x 36 x 20 grid. */
ShortVolume::Pointer
BallVolume()
{
  auto                  volume = ShortVolume::New();
  ShortVolume::SizeType size = { { 40, 36, 20 } };
  volume->SetRegions(size);
  volume->Allocate();
  ShortVolume::SpacingType spacing;
  spacing[0] = 0.8;
  spacing[1] = 0.7;
  spacing[2] = 2.5;
  volume->SetSpacing(spacing);
  ShortVolume::PointType origin;
  origin[0] = -20.0;
  origin[1] = 10.0;
  origin[2] = 5.0;
  volume->SetOrigin(origin);
  const double               angle = 0.5; // about 29 degrees about the slice normal
  ShortVolume::DirectionType direction;
  direction.SetIdentity();
  direction(0, 0) = std::cos(angle);
  direction(0, 1) = -std::sin(angle);
  direction(1, 0) = std::sin(angle);
  direction(1, 1) = std::cos(angle);
  volume->SetDirection(direction);
  for (itk::ImageRegionIteratorWithIndex<ShortVolume> it(volume, volume->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto   index = it.GetIndex();
    const double dx = (index[0] - 20.0) * spacing[0], dy = (index[1] - 18.0) * spacing[1],
                 dz = (index[2] - 10.0) * spacing[2];
    const bool inside = dx * dx + dy * dy + dz * dz <= 49.0;
    it.Set(static_cast<short>((inside ? 100 : 20) + index[0] / 8));
  }
  return volume;
}

/** Slice `z` of `volume`, with the tags of an MR slice of the series `seriesUid`. */
ShortVolume::Pointer
DicomSlice(const ShortVolume * volume, const char * seriesUid, unsigned int z)
{
  auto                    extract = itk::RegionOfInterestImageFilter<ShortVolume, ShortVolume>::New();
  ShortVolume::RegionType region = volume->GetLargestPossibleRegion();
  region.SetIndex(2, z);
  region.SetSize(2, 1);
  extract->SetInput(volume);
  extract->SetRegionOfInterest(region);
  extract->Update();
  ShortVolume::Pointer slice = extract->GetOutput();
  slice->DisconnectPipeline();
  auto & tags = slice->GetMetaDataDictionary();
  itk::EncapsulateMetaData<std::string>(tags, "0008|0060", "MR");
  itk::EncapsulateMetaData<std::string>(tags, "0028|0004", "MONOCHROME2");
  itk::EncapsulateMetaData<std::string>(tags, "0020|000d", StudyUid);
  itk::EncapsulateMetaData<std::string>(tags, "0020|000e", seriesUid);
  itk::EncapsulateMetaData<std::string>(tags, "0008|0018", std::string(seriesUid) + "." + std::to_string(z + 1));
  itk::EncapsulateMetaData<std::string>(tags, "0020|0013", std::to_string(z + 1));
  return slice;
}

/** Writes `slice` as the DICOM file `file`, keeping its UIDs. */
void
WriteDicomFile(const ShortVolume * slice, const std::string & file)
{
  auto io = itk::GDCMImageIO::New();
  io->KeepOriginalUIDOn();
  auto writer = itk::ImageFileWriter<ShortVolume>::New();
  writer->SetImageIO(io);
  writer->SetInput(slice);
  writer->SetFileName(file);
  writer->Update();
}

/** Writes `slices` slices of `volume` from its first as the DICOM series `seriesUid` into `directory`, one file a
 * slice, named so that their order on disk is not their order in space. */
void
WriteSeries(const ShortVolume * volume, const std::string & directory, const char * seriesUid, unsigned int slices)
{
  for (unsigned int z = 0; z < slices; ++z)
  {
    WriteDicomFile(DicomSlice(volume, seriesUid, z),
                   directory + "/" + seriesUid + "-" + std::to_string((z * 7) % slices) + ".dcm");
  }
}

/** A folder of the test's own, emptied. */
std::string
FreshDirectory(const std::string & name)
{
  const std::string path = testing::TempDir() + "/" + name;
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

std::string
FailureOf(const std::string & directory, const std::string & series)
{
  try
  {
    tsurfaces::ImageShapeInChildProcess(directory, series);
  }
  catch (const std::exception & error)
  {
    return error.what();
  }
  return "no failure";
}
} // namespace

TEST(TSurfacesDicomSeries, ASeriesComesBackAsTheVolumeItWasWrittenFrom)
{
  itk::GDCMImageIOFactory::RegisterOneFactory();
  const auto        volume = BallVolume();
  const std::string directory = FreshDirectory("dicom-series");
  WriteSeries(volume, directory, VolumeUid, 20);
  WriteSeries(volume, directory, ShortUid, 3);

  // Without --series: the series with the most slices, stacked in the order of their positions.
  const tsurfaces::ImageShape shape = tsurfaces::ImageShapeInChildProcess(directory);
  EXPECT_EQ(shape.dimension, 3u);
  EXPECT_EQ(shape.size, (std::vector<std::size_t>{ 40, 36, 20 }));
  const auto read = tsurfaces::ReadImageInChildProcess<FloatVolume>(directory);
  ASSERT_EQ(read->GetLargestPossibleRegion().GetSize(), volume->GetLargestPossibleRegion().GetSize());
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    EXPECT_NEAR(read->GetOrigin()[axis], volume->GetOrigin()[axis], 1e-4) << "origin, axis " << axis;
    EXPECT_NEAR(read->GetSpacing()[axis], volume->GetSpacing()[axis], 1e-4) << "spacing, axis " << axis;
    for (unsigned int column = 0; column < 3; ++column)
    {
      EXPECT_NEAR(read->GetDirection()(axis, column), volume->GetDirection()(axis, column), 1e-5);
    }
  }
  itk::ImageRegionConstIterator<ShortVolume> expected(volume, volume->GetBufferedRegion());
  itk::ImageRegionConstIterator<FloatVolume> actual(read, read->GetBufferedRegion());
  for (; !expected.IsAtEnd(); ++expected, ++actual)
  {
    ASSERT_EQ(actual.Get(), static_cast<float>(expected.Get())) << "at " << expected.GetIndex();
  }

  // --series chooses the other one.
  const tsurfaces::ImageShape shortShape = tsurfaces::ImageShapeInChildProcess(directory, ShortUid);
  EXPECT_EQ(shortShape.size, (std::vector<std::size_t>{ 40, 36, 3 }));
}

TEST(TSurfacesDicomSeries, AMissingSeriesIsOneClearError)
{
  itk::GDCMImageIOFactory::RegisterOneFactory();
  const std::string directory = FreshDirectory("dicom-two-series");
  WriteSeries(BallVolume(), directory, ShortUid, 3);
  const std::string unknown = FailureOf(directory, "1.2.3");
  EXPECT_NE(unknown.find("holds no DICOM series 1.2.3; its series: " + std::string(ShortUid) + " (3 files)"),
            std::string::npos)
    << unknown;
  const std::string empty = FailureOf(FreshDirectory("dicom-empty"), "");
  EXPECT_NE(empty.find("holds no DICOM series"), std::string::npos) << empty;
}

TEST(TSurfacesDicomSeries, ASliceCutShortOrMissingIsRefused)
{
  // GDCM reads a slice cut short without an error, and ITK's series reader stacks the slices that are there: both
  // would give a volume with wrong pixels or a wrong slice spacing.
  itk::GDCMImageIOFactory::RegisterOneFactory();
  const std::string directory = FreshDirectory("dicom-damaged");
  WriteSeries(BallVolume(), directory, VolumeUid, 20);
  const std::string sliceFile = directory + "/" + VolumeUid + "-7.dcm";
  const auto        bytes = tsurfaces::ReadFileBytes(sliceFile);
  {
    std::ofstream cut(sliceFile, std::ios::binary | std::ios::trunc);
    cut.write(reinterpret_cast<const char *>(bytes.data()), static_cast<std::streamsize>(bytes.size() - 600));
  }
  const std::string cutShort = FailureOf(directory, "");
  EXPECT_NE(
    cutShort.find("-7.dcm is cut short or damaged: its element (7FE0,0010) declares 2880 bytes where 2280 remain"),
    std::string::npos)
    << cutShort;
  try
  {
    tsurfaces::ReadImageInChildProcess<FloatVolume>(directory);
    ADD_FAILURE() << "a slice cut short was read";
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_NE(std::string(error.what()).find("is cut short"), std::string::npos) << error.what();
  }

  std::filesystem::remove(sliceFile); // now a slice is missing
  try
  {
    tsurfaces::ReadImageInChildProcess<FloatVolume>(directory);
    ADD_FAILURE() << "a series with a missing slice was read";
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_NE(std::string(error.what()).find("is not evenly spaced"), std::string::npos) << error.what();
  }
}

#if defined(TSurfaces_TOOL_PATH)
/** Whether two label images have the same size and the same labels; `inside` counts the labelled pixels. */
template <typename TLabels>
bool
SameLabels(const TLabels * a, const TLabels * b, std::size_t & inside)
{
  if (a->GetLargestPossibleRegion() != b->GetLargestPossibleRegion())
  {
    return false;
  }
  inside = 0;
  itk::ImageRegionConstIterator<TLabels> first(a, a->GetBufferedRegion());
  itk::ImageRegionConstIterator<TLabels> second(b, b->GetBufferedRegion());
  for (; !first.IsAtEnd(); ++first, ++second)
  {
    if (first.Get() != second.Get())
    {
      return false;
    }
    inside += first.Get() != 0 ? 1 : 0;
  }
  return true;
}

/** Runs `tsurfaces segment` on `input` from `seed` with the threshold 60, its labels written to `labels`, and reads
 * them back. */
template <unsigned int VDimension>
typename itk::Image<unsigned char, VDimension>::Pointer
LabelsOfTheTool(const std::string & input, const std::string & labels, const ShortVolume::PointType & seed)
{
  std::string seedText;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    seedText += (axis > 0 ? "," : "") + std::to_string(seed[axis]);
  }
  const std::string command = std::string(TSurfaces_TOOL_PATH) + " segment " + input + " -o " + labels +
                              ".vtk --label " + labels + " --seed " + seedText + " --threshold 60 --quiet";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return itk::ReadImage<itk::Image<unsigned char, VDimension>>(labels);
}

TEST(TSurfacesDicomSeries, TheToolSegmentsASeriesAsTheVolumeItWasWrittenFrom)
{
  itk::GDCMImageIOFactory::RegisterOneFactory();
  itk::MetaImageIOFactory::RegisterOneFactory();
  const auto        volume = BallVolume();
  const std::string directory = FreshDirectory("dicom-tool");
  const std::string series = directory + "/series";
  std::filesystem::create_directories(series);
  WriteSeries(volume, series, VolumeUid, 20);
  WriteSeries(volume, series, ShortUid, 3);
  itk::WriteImage(volume, directory + "/volume.mha");

  // The ball's centre in physical space.
  ShortVolume::PointType centre;
  volume->TransformIndexToPhysicalPoint({ { 20, 18, 10 } }, centre);
  const std::string seed =
    std::to_string(centre[0]) + "," + std::to_string(centre[1]) + "," + std::to_string(centre[2]);
  const auto fromSeries = LabelsOfTheTool<3>(series, directory + "/from-series.mha", centre);
  const auto fromVolume = LabelsOfTheTool<3>(directory + "/volume.mha", directory + "/from-volume.mha", centre);
  ASSERT_EQ(fromSeries->GetLargestPossibleRegion(), fromVolume->GetLargestPossibleRegion());
  std::size_t inside = 0;
  EXPECT_TRUE(SameLabels(fromSeries.GetPointer(), fromVolume.GetPointer(), inside));
  EXPECT_GT(inside, 500u); // the ball: about 4/3 pi 7^3 / (0.8 0.7 2.5) = 1026 voxels
  EXPECT_NE(std::system((std::string(TSurfaces_TOOL_PATH) + " segment " + directory + "/volume.mha -o " + directory +
                         "/x.vtk --series " + VolumeUid + " --seed " + seed + " --threshold 60 2>/dev/null")
                          .c_str()),
            0);
}

TEST(TSurfacesDicomSeries, TheToolReadsAndWritesASingleDicomFile)
{
  // One slice in a DICOM file in (a 2D image), the labels as a DICOM file out: both go through ITK's file reader and
  // writer, with GDCM's IO registered from the module when no format of the tool's takes the file.
  itk::GDCMImageIOFactory::RegisterOneFactory();
  itk::MetaImageIOFactory::RegisterOneFactory();
  auto                       volume = BallVolume();
  ShortVolume::DirectionType identity;
  identity.SetIdentity();
  volume->SetDirection(identity);
  const std::string directory = FreshDirectory("dicom-file");
  const auto        slice = DicomSlice(volume, VolumeUid, 10);
  WriteDicomFile(slice, directory + "/slice.dcm");
  itk::WriteImage(slice, directory + "/slice.mha");
  ShortVolume::PointType centre;
  volume->TransformIndexToPhysicalPoint({ { 20, 18, 10 } }, centre);
  const auto  fromDicom = LabelsOfTheTool<2>(directory + "/slice.dcm", directory + "/from-dicom.dcm", centre);
  const auto  fromVolume = LabelsOfTheTool<2>(directory + "/slice.mha", directory + "/from-volume.mha", centre);
  std::size_t inside = 0;
  EXPECT_TRUE(SameLabels(fromDicom.GetPointer(), fromVolume.GetPointer(), inside));
  EXPECT_GT(inside, 100u); // the ball's middle section: about pi 7^2 / (0.8 0.7) = 275 pixels
}
#endif
