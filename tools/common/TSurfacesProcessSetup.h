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
#ifndef TSurfacesProcessSetup_h
#define TSurfacesProcessSetup_h

// How the command-line programs (the tool and the benchmark programs, so that every method of the comparison
// runs alike) set up the process before they time anything.
//
// Memory: touching a fresh 4 KiB page costs about 11 us on the virtual machines measured here (0.3 us per
// 4 KiB inside a 2 MiB huge page), so a 96^3 float image costs 10 ms of page faults before any arithmetic.
// Freed buffers stay in the process and are reused instead of being returned and faulted in again, and the
// heap the run is expected to need is reserved once and marked for transparent huge pages (glibc-specific,
// harmless elsewhere).
//
// Threads: ITK starts the threads of its pool inside the first filter that runs on them, which cost a 2D
// slice's force images 3 ms of their 4; starting them first leaves the timed work to the work. The same holds
// for the worker team of the deformation steps.

#include "itkMultiThreaderBase.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#if defined(__GLIBC__)
#  include <malloc.h>
#  include <sys/mman.h>
#endif

namespace tsurfaces
{

/** Keeps freed memory for reuse and reserves the heap a run on an image of `pixels` pixels is expected to need
 * in huge pages: about 128 bytes per pixel (the input, the force images, the grid levels, the models and the
 * outputs; the Sphere 3D run needed more than 64), at least 64 MiB, at most 1 GiB, below which the allocator
 * serves requests from the heap rather than from separate mappings. Call once, early. */
inline void
PrepareProcessMemory(std::size_t pixels)
{
#if defined(__GLIBC__)
  constexpr std::size_t heapLimit = std::size_t{ 1 } << 30;
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(heapLimit));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(heapLimit));
  // One arena: the workers' allocations (force tiles computed where a worker samples them) then come from the
  // prepared heap below instead of a fresh arena of their own, page fault by page fault (force tiles of a 128^3
  // window: 46 -> 31 ms on 2 threads).
  mallopt(M_ARENA_MAX, 1);
#  if defined(MADV_HUGEPAGE)
  // At least 64 MiB: small images pay for page faults too (a 2D slice's first force images took 5 ms, of
  // which 0.6 ms arithmetic), and untouched reserved memory costs nothing.
  constexpr std::uintptr_t hugePage = std::uintptr_t{ 2 } << 20;
  const std::size_t        bytes =
    std::min(std::max(128 * pixels, std::size_t{ 64 } << 20), heapLimit - (std::size_t{ 64 } << 20));
  // The block is never touched: marking it costs no memory, and once freed it stays at the top of the heap,
  // where the run's allocations then take it.
  void * block = std::malloc(bytes);
  if (block == nullptr)
  {
    return;
  }
  const auto start = reinterpret_cast<std::uintptr_t>(block);
  const auto first = (start + hugePage - 1) & ~(hugePage - 1);
  const auto last = (start + bytes) & ~(hugePage - 1);
  madvise(reinterpret_cast<void *>(first), last - first, MADV_HUGEPAGE);
  std::free(block);
  // The part of the block below the first huge-page boundary (up to 2 MiB, wherever the heap happened to
  // start) stays in small pages; left free, the run's first buffers would land there and fault page by page
  // (a 2D slice's force images then took 3.3 ms instead of 1.3). It is taken, never touched, and kept.
  static void * smallPageHead = nullptr;
  if (smallPageHead == nullptr && first - start > 64)
  {
    smallPageHead = std::malloc(first - start - 32); // less two chunk headers: the next chunk starts at `first`
  }
#  endif
#else
  (void)pixels;
#endif
}

/** Starts the threads of ITK's pool and of the TSurfaces worker team (with the global default number of
 * threads; set it first). */
inline void
StartThreadPool()
{
  auto threader = itk::MultiThreaderBase::New();
  threader->ParallelizeArray(
    0, 4 * static_cast<itk::SizeValueType>(threader->GetMaximumNumberOfThreads()), [](itk::SizeValueType) {}, nullptr);
  itk::TSurfacesDetail::WorkerTeam::Get().Start(itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads());
}

} // namespace tsurfaces

#endif
