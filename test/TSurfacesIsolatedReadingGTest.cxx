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

// The tool's reading in a child process (tools/common/TSurfacesIsolatedReading.h, issue 20): what the child read
// comes back exactly, its failures come back as its messages, and a reader that aborts takes only the child down.

#include "TSurfacesIsolatedReading.h"

#include "itkImageFileWriter.h"
#include "itkImageRegionConstIterator.h"
#include "itkMetaImageIOFactory.h"
#include "itkNiftiImageIOFactory.h"

#include "gtest/gtest.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/mman.h>
#include <unistd.h>
#include <utility>

namespace
{
using FloatImage = itk::Image<float, 3>;

/** Runs `compute` in a child process with an int result; the message of what the parent then throws. */
template <typename TCompute>
std::string
FailureOfChild(TCompute && compute)
{
  try
  {
    tsurfaces::RunInChildProcess(
      "test.file",
      compute,
      [](tsurfaces::PipeWriter & writer, int value) { writer.Write(value); },
      [](tsurfaces::PipeReader & reader) { return reader.Read<int>(); });
  }
  catch (const std::exception & error)
  {
    return error.what();
  }
  return "no failure";
}

/** A small volume with an origin, spacing and direction that are not the defaults, and distinct pixels. */
FloatImage::Pointer
SlantedVolume()
{
  auto                 image = FloatImage::New();
  FloatImage::SizeType size = { { 5, 4, 3 } };
  image->SetRegions(size);
  image->Allocate();
  float next = -7.25f;
  for (itk::ImageRegionIterator<FloatImage> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it, next += 1.5f)
  {
    it.Set(next);
  }
  FloatImage::PointType origin;
  origin[0] = -12.5;
  origin[1] = 3.0;
  origin[2] = 40.25;
  image->SetOrigin(origin);
  FloatImage::SpacingType spacing;
  spacing[0] = 0.5;
  spacing[1] = 1.25;
  spacing[2] = 3.0;
  image->SetSpacing(spacing);
  FloatImage::DirectionType direction;
  direction.Fill(0.0);
  direction(0, 1) = 1.0;
  direction(1, 0) = -1.0;
  direction(2, 2) = 1.0;
  image->SetDirection(direction);
  return image;
}

/** The kB of the mapping holding `address` that this process's page tables map, and its size (/proc/self/smaps:
 * Rss and Size); {0, 0} when no mapping holds it. */
std::pair<long, long>
ResidentAndSizeOfMappingAt(std::uintptr_t address)
{
  std::FILE * smaps = std::fopen("/proc/self/smaps", "r");
  if (smaps == nullptr)
  {
    return { 0, 0 };
  }
  char line[4096];
  bool inside = false;
  long size = 0, resident = 0;
  while (std::fgets(line, sizeof line, smaps) != nullptr)
  {
    unsigned long first = 0, end = 0;
    long          kilobytes = 0;
    if (std::sscanf(line, "Size: %ld kB", &kilobytes) == 1 && inside)
    {
      size = kilobytes;
    }
    else if (std::sscanf(line, "Rss: %ld kB", &kilobytes) == 1 && inside)
    {
      resident = kilobytes;
      break;
    }
    else if (std::sscanf(line, "%lx-%lx ", &first, &end) == 2)
    {
      inside = first <= address && address < end;
    }
  }
  std::fclose(smaps);
  return { resident, size };
}
} // namespace

TEST(TSurfacesIsolatedReading, AnImageComesBackWithItsGeometryAndEveryPixel)
{
  itk::MetaImageIOFactory::RegisterOneFactory();
  const auto        written = SlantedVolume();
  const std::string path = testing::TempDir() + "/slanted.mha";
  itk::WriteImage(written, path);

  const auto read = tsurfaces::ReadImageInChildProcess<FloatImage>(path);
  EXPECT_EQ(read->GetLargestPossibleRegion(), written->GetLargestPossibleRegion());
  EXPECT_EQ(read->GetOrigin(), written->GetOrigin());
  EXPECT_EQ(read->GetSpacing(), written->GetSpacing());
  EXPECT_EQ(read->GetDirection(), written->GetDirection());
  itk::ImageRegionConstIterator<FloatImage> expected(written, written->GetBufferedRegion());
  itk::ImageRegionConstIterator<FloatImage> actual(read, read->GetBufferedRegion());
  for (; !expected.IsAtEnd(); ++expected, ++actual)
  {
    ASSERT_EQ(actual.Get(), expected.Get()) << "at " << expected.GetIndex();
  }

  const tsurfaces::ImageShape shape = tsurfaces::ImageShapeInChildProcess(path);
  EXPECT_EQ(shape.dimension, 3u);
  EXPECT_EQ(shape.pixels, 60u);
  EXPECT_EQ(shape.size, (std::vector<std::size_t>{ 5, 4, 3 }));
  EXPECT_EQ(shape.spacing, (std::vector<double>{ 0.5, 1.25, 3.0 }));
}

TEST(TSurfacesIsolatedReading, AChildsErrorComesBackAsItsMessage)
{
  EXPECT_EQ(FailureOfChild([]() -> int { throw std::runtime_error("the header has no NDims"); }),
            "the header has no NDims");
  EXPECT_THROW(tsurfaces::RunInChildProcess(
                 "test.file",
                 []() -> int { throw tsurfaces::UsageError("a seed has 2 coordinates"); },
                 [](tsurfaces::PipeWriter & writer, int value) { writer.Write(value); },
                 [](tsurfaces::PipeReader & reader) { return reader.Read<int>(); }),
               tsurfaces::UsageError);
  // ITK's exceptions lose their "ITK ERROR: Class(0x...): " prefix, as the tool prints them.
  EXPECT_EQ(FailureOfChild([]() -> int {
              throw itk::ExceptionObject(
                __FILE__, __LINE__, "ITK ERROR: ImageFileReader(0x5555): File cannot be read", ITK_LOCATION);
            }),
            "File cannot be read");
}

TEST(TSurfacesIsolatedReading, TheWaitForTheChildMapsTheProgramsMachineCode)
{
  // This function's own code page: the program's executable mapping, which the wait maps first.
  const auto    here = reinterpret_cast<std::uintptr_t>(&ResidentAndSizeOfMappingAt);
  constexpr int populateRead = 22; // MADV_POPULATE_READ (Linux 5.14)
  if (madvise(reinterpret_cast<void *>(here & ~std::uintptr_t{ 4095 }), 4096, populateRead) != 0)
  {
    GTEST_SKIP() << "this kernel cannot populate a mapping (MADV_POPULATE_READ)";
  }
  // The child waits long enough for the whole program (tens of MiB at about 0.1 ms per MiB).
  EXPECT_EQ(tsurfaces::RunInChildProcess(
              "test.file",
              [] {
                usleep(200000);
                return 5;
              },
              [](tsurfaces::PipeWriter & writer, int value) { writer.Write(value); },
              [](tsurfaces::PipeReader & reader) { return reader.Read<int>(); }),
            5);
  const auto [resident, size] = ResidentAndSizeOfMappingAt(here);
  ASSERT_GT(size, 0);
  // Every page of it is mapped, not only those the tests ran through.
  EXPECT_EQ(resident, size);
}

TEST(TSurfacesIsolatedReading, AReaderThatAbortsTakesOnlyTheChildDown)
{
  const std::string message = FailureOfChild([]() -> int { std::abort(); });
  EXPECT_NE(message.find("the reader of test.file crashed on it (it was killed by SIGABRT"), std::string::npos)
    << message;
  const std::string exited = FailureOfChild([]() -> int { _exit(7); });
  EXPECT_NE(exited.find("it exited with status 7 without an answer"), std::string::npos) << exited;
  // This process goes on reading.
  EXPECT_EQ(tsurfaces::RunInChildProcess(
              "test.file",
              [] { return 42; },
              [](tsurfaces::PipeWriter & writer, int value) { writer.Write(value); },
              [](tsurfaces::PipeReader & reader) { return reader.Read<int>(); }),
            42);
}

TEST(TSurfacesIsolatedReading, ItksAbortOnALongMetaImageFieldNameEndsOnlyTheChild)
{
  // The tool refuses this file before ITK sees it; read here without that check, ITK 5.2's MetaIO overflows a
  // 255-character buffer and glibc aborts the reading process.
  itk::MetaImageIOFactory::RegisterOneFactory();
  const std::string path = std::string(TSurfaces_TEST_INPUT_DIR) + "/LongFieldName.mha";
  try
  {
    tsurfaces::ReadImageInChildProcess<itk::Image<float, 2>>(path);
    FAIL() << "the damaged file was read";
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_NE(std::string(error.what()).find("crashed on it (it was killed by SIGABRT"), std::string::npos)
      << error.what();
  }
}

namespace
{
/** `image`'s pixels as `TPixel`, written by ITK as the uncompressed or compressed NIfTI file `name`. */
template <typename TPixel>
std::string
WrittenAsNifti(const FloatImage * image, const std::string & name)
{
  using Image = itk::Image<TPixel, 3>;
  auto narrow = Image::New();
  narrow->CopyInformation(image);
  narrow->SetRegions(image->GetLargestPossibleRegion());
  narrow->Allocate();
  itk::ImageRegionConstIterator<FloatImage> from(image, image->GetBufferedRegion());
  for (itk::ImageRegionIterator<Image> to(narrow, narrow->GetBufferedRegion()); !to.IsAtEnd(); ++to, ++from)
  {
    to.Set(static_cast<TPixel>(from.Get() + 20.0f));
  }
  const std::string path = testing::TempDir() + "/" + name;
  itk::WriteImage(narrow, path);
  return path;
}

/** Whether the child's reading of `path` as TImage gives what ITK's reader gives in this process, geometry and
 * pixels. */
template <typename TImage>
void
ExpectItksImage(const std::string & path)
{
  const auto expected = itk::ReadImage<TImage>(path);
  const auto actual = tsurfaces::ReadImageInChildProcess<TImage>(path);
  ASSERT_EQ(actual->GetLargestPossibleRegion(), expected->GetLargestPossibleRegion()) << path;
  EXPECT_EQ(actual->GetOrigin(), expected->GetOrigin()) << path;
  EXPECT_EQ(actual->GetSpacing(), expected->GetSpacing()) << path;
  EXPECT_EQ(actual->GetDirection(), expected->GetDirection()) << path;
  const std::size_t count = expected->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < count; ++i)
  {
    ASSERT_EQ(actual->GetBufferPointer()[i], expected->GetBufferPointer()[i]) << path << " at pixel " << i;
  }
}

void
OverwriteFloat(const std::string & path, long offset, float value)
{
  std::FILE * file = std::fopen(path.c_str(), "r+b");
  ASSERT_NE(file, nullptr);
  std::fseek(file, offset, SEEK_SET);
  std::fwrite(&value, sizeof(value), 1, file);
  std::fclose(file);
}
} // namespace

TEST(TSurfacesIsolatedReading, NiftiPixelsReadStraightFromTheFileAreItksPixels)
{
  itk::NiftiImageIOFactory::RegisterOneFactory();
  const auto                     volume = SlantedVolume();
  const std::vector<std::size_t> size{ 5, 4, 3 };
  const auto                     bytes = WrittenAsNifti<unsigned char>(volume, "raw_bytes.nii");
  const auto                     shorts = WrittenAsNifti<short>(volume, "raw_shorts.nii");
  const auto                     unsignedShorts = WrittenAsNifti<unsigned short>(volume, "raw_unsigned_shorts.nii");
  const auto                     floats = WrittenAsNifti<float>(volume, "raw_floats.nii");
  const auto                     compressed = WrittenAsNifti<unsigned char>(volume, "raw_bytes.nii.gz");
  // Where the file's bytes are the pixels, they are read from the file, in a narrow type or widened to floats.
  EXPECT_EQ(tsurfaces::RawNiftiPixelOffset<unsigned char>(bytes, size), std::uint64_t{ 352 });
  EXPECT_TRUE(tsurfaces::RawNiftiPixelOffset<short>(shorts, size));
  EXPECT_TRUE(tsurfaces::RawNiftiPixelOffset<float>(floats, size));
  EXPECT_FALSE(tsurfaces::RawNiftiPixelOffset<float>(bytes, size)) << "another datatype";
  EXPECT_FALSE(tsurfaces::RawNiftiPixelOffset<unsigned char>(bytes, { 5, 4, 2 })) << "another size";
  EXPECT_EQ(tsurfaces::RawNiftiPixelOffset<unsigned char>(compressed, size), std::uint64_t{ 352 }) << "compressed";
  EXPECT_FALSE(tsurfaces::RawNiftiPixelOffset<float>(compressed, size)) << "compressed, another datatype";
  ExpectItksImage<itk::Image<unsigned char, 3>>(bytes);
  ExpectItksImage<FloatImage>(bytes);
  ExpectItksImage<itk::Image<short, 3>>(shorts);
  ExpectItksImage<FloatImage>(shorts);
  ExpectItksImage<itk::Image<unsigned short, 3>>(unsignedShorts);
  ExpectItksImage<FloatImage>(floats);
  ExpectItksImage<FloatImage>(compressed);
  ExpectItksImage<itk::Image<unsigned char, 3>>(compressed);
  ExpectItksImage<FloatImage>(WrittenAsNifti<float>(volume, "raw_floats.nii.gz"));
  ExpectItksImage<FloatImage>(WrittenAsNifti<short>(volume, "raw_shorts.nii.gz"));

  // A file that scl_slope rescales is ITK's to read (as floats, rescaled).
  const auto scaled = WrittenAsNifti<unsigned char>(volume, "raw_scaled.nii");
  OverwriteFloat(scaled, 112, 2.0f);
  EXPECT_FALSE(tsurfaces::RawNiftiPixelOffset<unsigned char>(scaled, size));
  ExpectItksImage<FloatImage>(scaled);
  EXPECT_EQ(tsurfaces::ReadImageInChildProcess<FloatImage>(scaled)->GetBufferPointer()[1],
            2.0f * static_cast<float>(static_cast<unsigned char>(volume->GetBufferPointer()[1] + 20.0f)));

  // A file that ends before its last pixel is left to ITK's reader (the tool's container checks refuse it first).
  const auto truncated = WrittenAsNifti<short>(volume, "raw_truncated.nii");
  ASSERT_EQ(::truncate(truncated.c_str(), 352 + 2 * 50), 0);
  EXPECT_FALSE(tsurfaces::RawNiftiPixelOffset<short>(truncated, size));
}

namespace
{
/** The bytes of the file `path`. */
std::string
FileBytes(const std::string & path)
{
  std::ifstream stream(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
}

/** Writes `bytes` as the file `path`, and returns the path. */
std::string
WrittenFile(const std::string & path, const std::string & bytes)
{
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

/** Writes `bytes` gzip-compressed as the file `path`, and returns the path. */
std::string
Gzipped(const std::string & bytes, const std::string & path)
{
  gzFile     file = gzopen(path.c_str(), "wb");
  const bool written = file != nullptr && gzwrite(file, bytes.data(), static_cast<unsigned int>(bytes.size())) ==
                                            static_cast<int>(bytes.size());
  if (file == nullptr || gzclose(file) != Z_OK || !written)
  {
    ADD_FAILURE() << "cannot write " << path;
  }
  return path;
}

/** The message ReadImageInChildProcess<TImage> gives for `path`, or "read" when it reads the image. */
template <typename TImage>
std::string
ReadingError(const std::string & path)
{
  try
  {
    tsurfaces::ReadImageInChildProcess<TImage>(path);
    return "read";
  }
  catch (const std::runtime_error & error)
  {
    return error.what();
  }
}
} // namespace

TEST(TSurfacesIsolatedReading, ACompressedNiftiIsReadOnceAndMustEndWhole)
{
  // A .nii.gz read by the tool (its pixels as they are) or by ITK (rescaled) is refused when its stream is cut
  // short, in its pixels or its trailer: ITK 5.2's reader hands the missing pixels over as 0.
  itk::NiftiImageIOFactory::RegisterOneFactory();
  using ByteImage = itk::Image<unsigned char, 3>;
  const auto        volume = SlantedVolume();
  const std::string whole = FileBytes(WrittenAsNifti<unsigned char>(volume, "cut.nii.gz"));
  const std::string folder = testing::TempDir() + "/";
  const auto        insidePixels = WrittenFile(folder + "cut_in_pixels.nii.gz", whole.substr(0, whole.size() - 12));
  const auto        inTrailer = WrittenFile(folder + "cut_in_trailer.nii.gz", whole.substr(0, whole.size() - 4));
  for (const std::string & path : { insidePixels, inTrailer })
  {
    EXPECT_NE(ReadingError<FloatImage>(path).find("(the file is cut short)"), std::string::npos)
      << path << ": " << ReadingError<FloatImage>(path);
    EXPECT_NE(ReadingError<ByteImage>(path).find("(the file is cut short)"), std::string::npos) << path;
  }
  const std::string scaledPath = WrittenAsNifti<unsigned char>(volume, "scaled.nii");
  OverwriteFloat(scaledPath, 112, 2.0f);
  const std::string compressedScaledPath = Gzipped(FileBytes(scaledPath), folder + "scaled.nii.gz");
  const std::string compressedScaled = FileBytes(compressedScaledPath);
  ASSERT_FALSE(tsurfaces::RawNiftiPixelOffset<unsigned char>(compressedScaledPath, { 5, 4, 3 })) << "ITK's to read";
  ExpectItksImage<FloatImage>(compressedScaledPath);
  const auto scaledCut =
    WrittenFile(folder + "scaled_cut.nii.gz", compressedScaled.substr(0, compressedScaled.size() - 4));
  EXPECT_NE(ReadingError<FloatImage>(scaledCut).find("(the file is cut short)"), std::string::npos)
    << ReadingError<FloatImage>(scaledCut);
  EXPECT_EQ(ReadingError<FloatImage>(WrittenAsNifti<unsigned char>(volume, "whole.nii.gz")), "read");
}
