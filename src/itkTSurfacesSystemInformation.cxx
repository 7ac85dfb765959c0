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

#include "itkTSurfacesSystemInformation.h"

#if defined(_WIN32)
#  ifndef NOMINMAX
#    define NOMINMAX
#  endif
#  ifndef WIN32_LEAN_AND_MEAN
#    define WIN32_LEAN_AND_MEAN
#  endif
#  include <windows.h>
#elif defined(__unix__) || defined(__APPLE__)
#  include <sys/mman.h>
#  include <unistd.h>
#endif

#include <cstdint>

namespace itk
{

double
TSurfacesSystemInformation::GetPhysicalMemoryBytes()
{
#if defined(_WIN32)
  MEMORYSTATUSEX status{};
  status.dwLength = sizeof(status);
  return GlobalMemoryStatusEx(&status) != 0 ? static_cast<double>(status.ullTotalPhys) : 0.0;
#elif (defined(__unix__) || defined(__APPLE__)) && defined(_SC_PHYS_PAGES) && defined(_SC_PAGESIZE)
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGESIZE);
  return (pages > 0 && pageSize > 0) ? static_cast<double>(pages) * static_cast<double>(pageSize) : 0.0;
#else
  return 0.0;
#endif
}

auto
TSurfacesSystemInformation::PreferLargePages(void * buffer, std::size_t bytes) -> LargePageRange
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const auto           start = reinterpret_cast<std::uintptr_t>(buffer);
  const std::uintptr_t first = LargePageAbove(start);
  const std::uintptr_t last = LargePageBelow(start + bytes);
  if (last > first && madvise(reinterpret_cast<void *>(first), last - first, MADV_HUGEPAGE) == 0)
  {
    return { first, last };
  }
#else
  (void)buffer;
  (void)bytes;
#endif
  return {};
}

} // namespace itk
