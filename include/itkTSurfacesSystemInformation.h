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
#ifndef itkTSurfacesSystemInformation_h
#define itkTSurfacesSystemInformation_h

#include "TSurfacesExport.h"

#include <cstddef>
#include <cstdint>

namespace itk
{

/** \class TSurfacesSystemInformation
 * \brief What TSurfaces asks of the machine and the compiler, in one portable place.
 *
 * The probes of the operating system are compiled into the TSurfaces library (src/), one branch per system
 * (POSIX sysconf, Windows GlobalMemoryStatusEx); the bit counting is inline, as hot loops use it.
 *
 * \ingroup TSurfaces
 */
class TSurfaces_EXPORT TSurfacesSystemInformation
{
public:
  TSurfacesSystemInformation() = delete;

  /** Linux's transparent huge page. */
  static constexpr std::uintptr_t LargePageBytes = std::uintptr_t{ 2 } << 20;

  /** `address` rounded down (or up) to a large-page boundary. */
  static constexpr std::uintptr_t
  LargePageBelow(std::uintptr_t address)
  {
    return address & ~(LargePageBytes - 1);
  }
  static constexpr std::uintptr_t
  LargePageAbove(std::uintptr_t address)
  {
    return LargePageBelow(address + LargePageBytes - 1);
  }

  /** The whole large pages of a buffer, addresses [First, Last); empty when none was marked. */
  struct LargePageRange
  {
    std::uintptr_t First{ 0 };
    std::uintptr_t Last{ 0 };
  };

  /** Asks the system to back the 2 MiB-aligned part of a buffer not yet touched with large pages, where it can
   * (Linux's transparent huge pages in madvise mode): a buffer written whole then takes one page fault per 2 MiB
   * instead of per 4 KiB. A buffer of more than 1 GiB comes from its own mapping, which the process set-up's
   * prepared heap does not cover; on this virtual machine its 4 KiB faults took 10 s for a 4 GiB float image.
   * Returns the range marked: empty when the buffer holds no whole large page or the system refused. */
  static LargePageRange
  PreferLargePages(void * buffer, std::size_t bytes);

  /** Bytes of physical memory of the machine, or 0 when the system does not say. */
  static double
  GetPhysicalMemoryBytes();

  /** The number of bits set in `bits`. GCC and Clang count with their builtin (one instruction where the target
   * has one); other compilers with a loop over the set bits. */
  static constexpr unsigned int
  PopulationCount(std::uint64_t bits) noexcept
  {
#if defined(__GNUC__) || defined(__clang__)
    return static_cast<unsigned int>(__builtin_popcountll(bits));
#else
    unsigned int count = 0;
    for (; bits != 0; bits &= bits - 1)
    {
      ++count;
    }
    return count;
#endif
  }
};

} // namespace itk

#endif
