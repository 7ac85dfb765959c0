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
#ifndef TSurfacesMemoryBudget_h
#define TSurfacesMemoryBudget_h

// What a run may use (`--memory-limit`, or the memory the system has available) and what it is expected to need
// (issue 20). A run is refused before the image is read when its image-sized buffers alone would not fit, and
// stopped between deformation steps when its model outgrows what is left: the refusal is one sentence, not an
// allocation failure minutes in or the kernel's out-of-memory killer.
//
// The figures are upper bounds of peak resident memory measured with the tool on 2D images of 0.07-4.2 Mpixels and
// 3D images of 0.26-7.1 Mvoxels, cell sizes 0.5-2 voxels, 1 200-410 000 nodes (docs/command-line.md, "Memory"):
// the peak was 29 MiB + 31 bytes a pixel in 2D, 33 MiB + 33 bytes a voxel + 1.2 kB a node in 3D. Kept free of ITK,
// so that the fuzz targets can include it.

#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <iomanip>
#include <string>

#if defined(__unix__) || defined(__APPLE__)
#  include <sys/resource.h>
#  include <unistd.h>
#endif

namespace tsurfaces
{

/** A memory limit that is malformed or out of range (the tool reports it as a usage error). */
struct MemorySizeError : std::invalid_argument
{
  using std::invalid_argument::invalid_argument;
};

/** What a run's peak resident memory is expected to be. */
struct MemoryCosts
{
  /** The process with ITK's libraries, the thread pool and the outputs' fixed parts. */
  static constexpr double BaseBytes = 40.0 * (1 << 20);
  /** The input as floats, its smoothed copy, the edge potential and force, the inflation speed, the label
   * image and the overlay. */
  static constexpr double BytesPerPixel = 40.0;
  /** With cells that adapt their statistics: the cell-adapted speed image and the tested intensity's own smoothed
   * copy (when the intensity and edge sigmas differ), floats. */
  static constexpr double AdaptedCellBytesPerPixel = 8.0;
  /** A vertex of the finest simplicial grid (its burn state and element lookups), with whole force images. With
   * force tiles the vertex state is mapped pages that cost memory only where the model writes them, which the
   * nodes' share covers. */
  static constexpr double BytesPerGridVertex = 4.0;
  /** With force tiles: the input as floats and the label image (an input kept as 8- or 16-bit integers: 3 or 2 less).
   */
  static constexpr double TiledBytesPerPixel = 5.0;
  /** A node of the model with its share of the elements, the edge-crossing tables and the output mesh. */
  static constexpr double BytesPerNode = 1536.0;
};

inline constexpr double BytesPerMebibyte = 1024.0 * 1024.0;

/** `text` as a number of bytes: a number with an optional binary unit, K, M, G or T (also KiB, MB, ...: every
 * unit here counts in 1024s); a number without a unit counts mebibytes. Throws MemorySizeError. */
inline double
ParseMemorySize(const std::string & text)
{
  std::size_t end = 0;
  double      number = 0.0;
  try
  {
    number = std::stod(text, &end);
  }
  catch (const std::exception &)
  {
    throw MemorySizeError("--memory-limit: not a size: \"" + text + "\" (e.g. 512M, 2G)");
  }
  std::string unit;
  for (std::size_t i = end; i < text.size(); ++i)
  {
    unit += static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
  }
  double scale = 0.0;
  if (unit.empty() || unit == "M" || unit == "MB" || unit == "MIB")
    scale = BytesPerMebibyte;
  else if (unit == "K" || unit == "KB" || unit == "KIB")
    scale = 1024.0;
  else if (unit == "G" || unit == "GB" || unit == "GIB")
    scale = 1024.0 * BytesPerMebibyte;
  else if (unit == "T" || unit == "TB" || unit == "TIB")
    scale = 1024.0 * 1024.0 * BytesPerMebibyte;
  else if (unit == "B")
    scale = 1.0;
  if (scale == 0.0 || !std::isfinite(number) || !(number > 0.0) || !std::isfinite(number * scale))
  {
    throw MemorySizeError("--memory-limit: not a positive size: \"" + text + "\" (e.g. 512M, 2G)");
  }
  return number * scale;
}

/** The memory the system can give a new process without swapping (Linux: MemAvailable of /proc/meminfo), else
 * the physical memory; 0 when neither is known. */
inline double
AvailableMemoryBytes()
{
  std::ifstream meminfo("/proc/meminfo");
  std::string   line;
  while (std::getline(meminfo, line))
  {
    if (line.rfind("MemAvailable:", 0) == 0)
    {
      std::istringstream fields(line.substr(13));
      double             kibibytes = 0.0;
      if (fields >> kibibytes && kibibytes > 0.0)
      {
        return kibibytes * 1024.0;
      }
    }
  }
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGESIZE)
  const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
  if (pages > 0 && pageSize > 0)
  {
    return static_cast<double>(pages) * static_cast<double>(pageSize);
  }
#endif
  return 0.0;
}

/** The peak resident memory of this process so far, in bytes (0 where the system does not say). */
inline double
PeakResidentBytes()
{
#if defined(__unix__) || defined(__APPLE__)
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0)
  {
#  if defined(__APPLE__)
    return static_cast<double>(usage.ru_maxrss); // bytes on macOS
#  else
    return static_cast<double>(usage.ru_maxrss) * 1024.0; // kibibytes on Linux
#  endif
  }
#endif
  return 0.0;
}

/** "N MiB", N rounded up; a damaged header's absurd size (beyond what a long long holds, where the cast would be
 * undefined: found by the sanitizer build's fuzzing) in three significant digits. */
inline std::string
MebibytesText(double bytes)
{
  const double mebibytes = std::ceil(bytes / BytesPerMebibyte);
  if (mebibytes < 1e15)
  {
    return std::to_string(static_cast<long long>(mebibytes)) + " MiB";
  }
  std::ostringstream text;
  text << std::setprecision(3) << mebibytes << " MiB";
  return text.str();
}

/** How much memory a run may use, and whether the user said so. */
class MemoryBudget
{
public:
  /** The `--memory-limit` (bytes; 0 when not given), else what the system has available. */
  explicit MemoryBudget(double limitBytes)
      : m_Given(limitBytes > 0.0), m_LimitBytes(limitBytes > 0.0 ? limitBytes : AvailableMemoryBytes())
  {}

  double
  LimitBytes() const
  {
    return m_LimitBytes;
  }

  bool
  Given() const
  {
    return m_Given;
  }

  /** Throws, in one sentence, when `bytes` (what `what` needs) exceed the budget. */
  void
  Require(double bytes, const std::string & what) const
  {
    if (m_LimitBytes > 0.0 && bytes > m_LimitBytes)
    {
      throw std::runtime_error(what + " needs about " + MebibytesText(bytes) + ", more than the " +
                               MebibytesText(m_LimitBytes) +
                               (m_Given ? " --memory-limit allows" : " of memory this machine has available") +
                               (m_Given ? "" : " (--memory-limit sets another limit)"));
    }
  }

private:
  bool   m_Given{ false };
  double m_LimitBytes{ 0.0 };
};

/** The image-sized part of a segmentation's memory: `pixels` of the image and `gridVertices` of the finest grid. */
inline double
SegmentationFixedBytes(double pixels, double gridVertices)
{
  return MemoryCosts::BaseBytes + MemoryCosts::BytesPerPixel * pixels + MemoryCosts::BytesPerGridVertex * gridVertices;
}

/** The same with force tiles: the input and the labels for every pixel, whole-image costs for the `windowPixels` of
 * the normalisation window (its tiles, or whole images when it covers the image). */
inline double
TiledSegmentationFixedBytes(double pixels, double windowPixels, double inputBytesPerPixel = 4.0)
{
  // An input kept in a narrower type than float is cast to floats for the whole-image filters.
  const double narrowInput = 4.0 - inputBytesPerPixel;
  const double castBytes = narrowInput > 0.0 ? 4.0 : 0.0;
  return MemoryCosts::BaseBytes + (MemoryCosts::TiledBytesPerPixel - narrowInput) * pixels +
         (MemoryCosts::BytesPerPixel - MemoryCosts::TiledBytesPerPixel + castBytes) * std::min(pixels, windowPixels);
}

/** A segmentation's memory with a model of `nodes` nodes. */
inline double
SegmentationBytes(double pixels, double gridVertices, double nodes)
{
  return SegmentationFixedBytes(pixels, gridVertices) + MemoryCosts::BytesPerNode * nodes;
}

} // namespace tsurfaces

#endif
