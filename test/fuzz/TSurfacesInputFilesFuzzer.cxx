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

// libFuzzer target for every file reader of the tool (issue 20): the input's first byte picks a format, the rest
// is the file. Images go through what `tsurfaces segment` does before it segments: the container checks of
// TSurfacesInputValidation.h in this process, then ITK's header and pixel readers in a child process
// (TSurfacesIsolatedReading.h), with the memory budget between them; seed files through ReadSeedFile; point clouds
// through ReadPointCloudFile. Any error must be an exception: a crash, an abort, a sanitizer report, a hang or an
// allocation beyond libFuzzer's limit in this process is a finding. An ITK reader that crashes in its child is what
// the tool survives; their number is printed at the end.

#include "TSurfacesInputValidation.h"
#include "TSurfacesIsolatedReading.h"
#include "TSurfacesMemoryBudget.h"
#include "TSurfacesPointFiles.h"
#include "TSurfacesProgram.h"
#include "TSurfacesSeedFiles.h"

#include "itkImage.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

namespace
{

enum class Reader
{
  Image,
  Seeds,
  Points
};

struct Format
{
  const char * extension;
  Reader       reader;
};

constexpr std::array<Format, 14> Formats{ { { ".png", Reader::Image },
                                            { ".jpg", Reader::Image },
                                            { ".mha", Reader::Image },
                                            { ".nrrd", Reader::Image },
                                            { ".nii", Reader::Image },
                                            { ".tif", Reader::Image },
                                            { ".bmp", Reader::Image },
                                            { ".mrk.json", Reader::Seeds },
                                            { ".fcsv", Reader::Seeds },
                                            { ".txt", Reader::Seeds },
                                            { ".xyz", Reader::Points },
                                            { ".csv", Reader::Points },
                                            { ".vtk", Reader::Points },
                                            { ".vtp", Reader::Points } } };

/** What the tool does with an image before it segments it, up to the pixels in memory. */
void
ReadImageAsTheToolDoes(const std::string & path)
{
  tsurfaces::ValidateImageFile(path);
  const tsurfaces::ImageShape shape = tsurfaces::ImageShapeInChildProcess(path);
  tsurfaces::CheckImageFitsInMemory(shape.pixels, path);
  // A budget far below the machine's, so that a header's large but possible size is refused as the tool would
  // refuse it with --memory-limit, rather than read for seconds.
  tsurfaces::MemoryBudget(64.0 * tsurfaces::BytesPerMebibyte)
    .Require(tsurfaces::SegmentationFixedBytes(static_cast<double>(shape.pixels), 0.0), "the image");
  tsurfaces::ReadImageInChildProcess<itk::Image<float, 3>>(path);
}

/** The inputs whose ITK reader crashed in its child process, and the first of their messages. */
struct ChildCrashes
{
  std::size_t count{ 0 };
  std::string first;
};

/** Never destroyed: PrintCrashes runs at exit, after the destructors of statics made later than its registration. */
ChildCrashes &
Crashes()
{
  static ChildCrashes * const crashes = new ChildCrashes;
  return *crashes;
}

void
PrintCrashes()
{
  std::fprintf(stderr,
               "TSurfacesInputFilesFuzzer: %zu inputs crashed ITK's reader in its child process%s%s\n",
               Crashes().count,
               Crashes().count > 0 ? "; the first: " : "",
               Crashes().first.c_str());
}

std::string
ScratchPath(const char * extension)
{
  return "/tmp/tsurfaces-fuzz-" + std::to_string(getpid()) + extension;
}

} // namespace

extern "C" int
LLVMFuzzerInitialize(int *, char ***)
{
  itk::Object::GlobalWarningDisplayOff();
  std::atexit(PrintCrashes);
  return 0;
}

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size == 0)
  {
    return 0;
  }
  const Format &    format = Formats[data[0] % Formats.size()];
  const std::string path = ScratchPath(format.extension);
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char *>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try
  {
    switch (format.reader)
    {
      case Reader::Image:
        ReadImageAsTheToolDoes(path);
        break;
      case Reader::Seeds:
        tsurfaces::ReadSeedFile(path);
        break;
      case Reader::Points:
        tsurfaces::ReadPointCloudFile(path);
        break;
    }
  }
  catch (const tsurfaces::ReaderCrashed & error)
  {
    if (Crashes().count++ == 0)
    {
      Crashes().first = error.what();
    }
  }
  catch (const itk::ExceptionObject &)
  {}
  catch (const std::exception &)
  {}
  std::remove(path.c_str());
  return 0;
}
