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

// A NIfTI-1 file whose pixels are the very bytes ITK's reader would deliver, read by the tool itself (issue 14).
// ITK 5.2's NIfTI reader takes a large image through one buffer of its own and, when streamed, a seek and a read per
// row (a 1024^3 byte volume: 2.7 s of a 4 s run); an uncompressed file is read straight from the file on the threads. A
// gzip-compressed one is decompressed once, straight into the image (ITK's reader and the check that its stream is
// whole had decompressed it twice: 0.5 s each for a 512^3 byte volume). ITK still reads and checks the header (in
// the child process of TSurfacesIsolatedReading.h); this header only says where the pixels lie and reads them.

#include "TSurfacesInputValidation.h"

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

/** Whether `path` names a gzip-compressed NIfTI file (.nii.gz), whose pixels are read through zlib. */
inline bool
IsCompressedNifti(const std::string & path)
{
  return EndsWith(path, ".nii.gz");
}

/** The first 348 bytes of the NIfTI file `path` (decompressed for a .nii.gz) and, for an uncompressed file, its
 * length in bytes; none when they cannot be read. */
inline std::optional<std::pair<std::vector<unsigned char>, std::uint64_t>>
NiftiHeaderBytes(const std::string & path)
{
  if (IsCompressedNifti(path))
  {
    auto header = GzipNiftiHeaderBytes(GzipFile(path));
    if (!header)
    {
      return std::nullopt;
    }
    return std::make_pair(std::move(*header), std::uint64_t{ 0 });
  }
  std::vector<unsigned char> header(348);
  const int                  descriptor = ::open(path.c_str(), O_RDONLY);
  if (descriptor < 0)
  {
    return std::nullopt;
  }
  struct stat status
  {};
  const bool whole = ::pread(descriptor, header.data(), header.size(), 0) == static_cast<ssize_t>(header.size()) &&
                     ::fstat(descriptor, &status) == 0;
  ::close(descriptor);
  if (!whole)
  {
    return std::nullopt;
  }
  return std::make_pair(std::move(header), static_cast<std::uint64_t>(status.st_size));
}

/** The byte offset of the pixels of the single-file NIfTI-1 image `path` (.nii, or .nii.gz counted in the
 * decompressed stream), when the file is in this machine's byte order, holds `size` pixels of TFilePixel's datatype
 * (further dimensions of extent 1 only) that no scl_slope or scl_inter rescales, and, uncompressed, is long enough to
 * hold them all; otherwise none (ITK's reader then reads it). A compressed stream's length is checked as it is read. */
template <typename TFilePixel>
std::optional<std::uint64_t>
RawNiftiPixelOffset(const std::string & path, const std::vector<std::size_t> & size)
{
  constexpr short datatype = NiftiDatatypeOf<TFilePixel>();
  if (datatype == 0 || !(EndsWith(path, ".nii") || IsCompressedNifti(path)) || size.empty() || size.size() > 7)
  {
    return std::nullopt;
  }
  const auto read = NiftiHeaderBytes(path);
  if (!read)
  {
    return std::nullopt;
  }
  const NiftiHeaderFields header(read->first);
  const std::uint16_t     one = 1;
  const bool              bigEndianMachine = *reinterpret_cast<const unsigned char *>(&one) == 0;
  if (!header.valid || header.swapped != bigEndianMachine || std::memcmp(read->first.data() + 344, "n+1", 4) != 0 ||
      header.Half(70) != datatype || header.Half(72) != 8 * static_cast<int>(sizeof(TFilePixel)))
  {
    return std::nullopt;
  }
  const auto dimensions = header.Half(40);
  if (dimensions < static_cast<std::int16_t>(size.size()) || dimensions > 7)
  {
    return std::nullopt;
  }
  std::uint64_t pixels = 1;
  for (std::int16_t axis = 1; axis <= dimensions; ++axis)
  {
    const auto extent = header.Half(40 + 2 * static_cast<std::size_t>(axis));
    const auto expected = static_cast<std::size_t>(axis) <= size.size() ? size[axis - 1] : 1;
    if (extent < 1 || static_cast<std::size_t>(extent) != expected)
    {
      return std::nullopt;
    }
    pixels *= static_cast<std::uint64_t>(extent);
  }
  const float slope = header.Float(112), intercept = header.Float(116), offset = header.Float(108);
  const bool  unscaled = (slope == 0.0f || slope == 1.0f) && intercept == 0.0f;
  if (!unscaled || !(offset >= 352.0f) || offset != static_cast<float>(static_cast<std::uint64_t>(offset)))
  {
    return std::nullopt;
  }
  const auto start = static_cast<std::uint64_t>(offset);
  if (!IsCompressedNifti(path) && read->second < start + pixels * sizeof(TFilePixel))
  {
    return std::nullopt;
  }
  return start;
}

/** Reads `count` pixels of TFilePixel from `offset` of the decompressed stream of the .nii.gz `path` into `pixels`,
 * each converted to TPixel as ITK's reader converts it (a static_cast), in one pass of zlib; then the stream must end
 * whole. Throws, as CheckCompressedNiftiPixels refuses them, on a stream cut short or damaged. */
template <typename TFilePixel, typename TPixel>
void
ReadCompressedPixels(const std::string & path, std::uint64_t offset, TPixel * pixels, std::size_t count)
{
  const GzipFile gzip(path);
  if (gzip.file == nullptr)
  {
    throw std::runtime_error("cannot open " + path);
  }
  gzbuffer(gzip.file, 1u << 18); // zlib's 8 KiB input buffer makes a read per 8 KiB of the file
  // Forward in a stream read: zlib skips the bytes as it reads; a stream shorter than that reads nothing below.
  const bool skippedAll = gzseek(gzip.file, static_cast<z_off_t>(offset), SEEK_SET) == static_cast<z_off_t>(offset);
  constexpr std::size_t   block = std::size_t{ 1 } << 20; // pixels converted at a time
  std::vector<TFilePixel> converted;
  std::size_t             done = 0;
  while (skippedAll && done < count)
  {
    const std::size_t length = std::min(block, count - done);
    void *            target = pixels + done;
    if constexpr (!std::is_same<TFilePixel, TPixel>::value)
    {
      converted.resize(length);
      target = converted.data();
    }
    const std::size_t bytes = ReadGzipBytes(gzip.file, target, length * sizeof(TFilePixel));
    const std::size_t whole = bytes / sizeof(TFilePixel);
    if constexpr (!std::is_same<TFilePixel, TPixel>::value)
    {
      std::transform(converted.begin(),
                     converted.begin() + static_cast<std::ptrdiff_t>(whole),
                     pixels + done,
                     [](TFilePixel value) { return static_cast<TPixel>(value); });
    }
    done += whole;
    if (whole < length)
    {
      break;
    }
  }
  CheckGzipStreamEnded(gzip.file, path);
  CheckPixelDataComplete(
    static_cast<double>(done) * sizeof(TFilePixel), static_cast<double>(count) * sizeof(TFilePixel), path, "NIfTI");
  CheckGzipStreamReadToItsEnd(gzip.file, path);
}

/** Reads `count` pixels of TFilePixel from `offset` of `path` into `pixels`, each converted to TPixel as ITK's reader
 * converts it (a static_cast): from an uncompressed file in as many parts as the threads, from a .nii.gz through
 * zlib (ReadCompressedPixels); throws on a short read. */
template <typename TFilePixel, typename TPixel>
void
ReadRawPixels(const std::string & path, std::uint64_t offset, TPixel * pixels, std::size_t count)
{
  if (IsCompressedNifti(path))
  {
    ReadCompressedPixels<TFilePixel>(path, offset, pixels, count);
    return;
  }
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
