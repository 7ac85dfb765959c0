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
#ifndef TSurfacesRawNifti_h
#define TSurfacesRawNifti_h

// An uncompressed NIfTI-1 file whose pixels are the very bytes ITK's reader would deliver, read straight from the
// file on the threads (issue 14): ITK 5.2's NIfTI reader takes a large image through one buffer of its own and, when
// streamed, a seek and a read per row (a 1024^3 byte volume: 2.7 s of a 4 s run). ITK still reads and checks the
// header (in the child process of TSurfacesIsolatedReading.h); this header only says where the pixels lie.

#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <optional>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <type_traits>
#include <unistd.h>
#include <vector>

namespace tsurfaces
{

/** The NIfTI-1 datatype code of a pixel type, 0 for a type without one. */
template <typename TPixel>
constexpr short
NiftiDatatypeOf()
{
  return std::is_same<TPixel, unsigned char>::value    ? 2
         : std::is_same<TPixel, short>::value          ? 4
         : std::is_same<TPixel, int>::value            ? 8
         : std::is_same<TPixel, float>::value          ? 16
         : std::is_same<TPixel, double>::value         ? 64
         : std::is_same<TPixel, signed char>::value    ? 256
         : std::is_same<TPixel, unsigned short>::value ? 512
                                                       : 0;
}

/** The byte offset of the pixels of the single-file NIfTI-1 image `path`, when the file is uncompressed, in this
 * machine's byte order, holds `size` pixels of TFilePixel's datatype (further dimensions of extent 1 only) that no
 * scl_slope or scl_inter rescales, and is long enough to hold them all; otherwise none (ITK's reader then reads it). */
template <typename TFilePixel>
std::optional<std::uint64_t>
RawNiftiPixelOffset(const std::string & path, const std::vector<std::size_t> & size)
{
  constexpr short datatype = NiftiDatatypeOf<TFilePixel>();
  const auto      dot = path.rfind('.');
  if (datatype == 0 || dot == std::string::npos || path.substr(dot) != ".nii" || size.empty() || size.size() > 7)
  {
    return std::nullopt;
  }
  unsigned char header[348];
  const int     descriptor = ::open(path.c_str(), O_RDONLY);
  if (descriptor < 0)
  {
    return std::nullopt;
  }
  struct stat status
  {};
  const bool whole = ::pread(descriptor, header, sizeof(header), 0) == static_cast<ssize_t>(sizeof(header)) &&
                     ::fstat(descriptor, &status) == 0;
  ::close(descriptor);
  if (!whole)
  {
    return std::nullopt;
  }
  auto field = [&header](auto value, std::size_t offset) {
    std::memcpy(&value, header + offset, sizeof(value));
    return value;
  };
  if (field(std::int32_t{}, 0) != 348 || std::memcmp(header + 344, "n+1", 4) != 0 ||
      field(std::int16_t{}, 70) != datatype || field(std::int16_t{}, 72) != 8 * static_cast<int>(sizeof(TFilePixel)))
  {
    return std::nullopt;
  }
  const auto dimensions = field(std::int16_t{}, 40);
  if (dimensions < static_cast<std::int16_t>(size.size()) || dimensions > 7)
  {
    return std::nullopt;
  }
  std::uint64_t pixels = 1;
  for (std::int16_t axis = 1; axis <= dimensions; ++axis)
  {
    const auto extent = field(std::int16_t{}, 40 + 2 * static_cast<std::size_t>(axis));
    const auto expected = static_cast<std::size_t>(axis) <= size.size() ? size[axis - 1] : 1;
    if (extent < 1 || static_cast<std::size_t>(extent) != expected)
    {
      return std::nullopt;
    }
    pixels *= static_cast<std::uint64_t>(extent);
  }
  const float slope = field(float{}, 112), intercept = field(float{}, 116), offset = field(float{}, 108);
  const bool  unscaled = (slope == 0.0f || slope == 1.0f) && intercept == 0.0f;
  if (!unscaled || !(offset >= 352.0f) || offset != static_cast<float>(static_cast<std::uint64_t>(offset)))
  {
    return std::nullopt;
  }
  const auto start = static_cast<std::uint64_t>(offset);
  if (static_cast<std::uint64_t>(status.st_size) < start + pixels * sizeof(TFilePixel))
  {
    return std::nullopt;
  }
  return start;
}

/** Reads `count` pixels of TFilePixel from `offset` of `path` into `pixels`, each converted to TPixel as ITK's reader
 * converts it (a static_cast), in as many parts as the threads; throws on a short read. */
template <typename TFilePixel, typename TPixel>
void
ReadRawPixels(const std::string & path, std::uint64_t offset, TPixel * pixels, std::size_t count)
{
  const int descriptor = ::open(path.c_str(), O_RDONLY);
  if (descriptor < 0)
  {
    throw std::runtime_error("cannot open " + path);
  }
  constexpr std::size_t block = std::size_t{ 1 } << 20; // pixels a pread brings
  const std::size_t     blocks = (count + block - 1) / block;
  std::vector<char>     failed(blocks, 0);
  auto                  readBlock = [&](itk::SizeValueType index) {
    const std::size_t       first = index * block;
    const std::size_t       length = std::min(block, count - first);
    std::vector<TFilePixel> converted;
    void *                  target = pixels + first;
    if constexpr (!std::is_same<TFilePixel, TPixel>::value)
    {
      converted.resize(length);
      target = converted.data();
    }
    auto *      bytes = static_cast<char *>(target);
    std::size_t left = length * sizeof(TFilePixel);
    auto        at = static_cast<off_t>(offset + first * sizeof(TFilePixel));
    while (left > 0)
    {
      const ssize_t got = ::pread(descriptor, bytes, left, at);
      if (got <= 0)
      {
        failed[index] = 1;
        return;
      }
      bytes += got;
      at += got;
      left -= static_cast<std::size_t>(got);
    }
    if constexpr (!std::is_same<TFilePixel, TPixel>::value)
    {
      std::transform(converted.begin(), converted.end(), pixels + first, [](TFilePixel value) {
        return static_cast<TPixel>(value);
      });
    }
  };
  itk::MultiThreaderBase::New()->ParallelizeArray(0, static_cast<itk::SizeValueType>(blocks), readBlock, nullptr);
  ::close(descriptor);
  if (std::find(failed.begin(), failed.end(), 1) != failed.end())
  {
    throw std::runtime_error("cannot read the pixels of " + path + ": the file ended early");
  }
}

} // namespace tsurfaces

#endif
