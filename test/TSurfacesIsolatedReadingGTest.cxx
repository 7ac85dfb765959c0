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

#include "gtest/gtest.h"

#include <cstdlib>
#include <string>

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
