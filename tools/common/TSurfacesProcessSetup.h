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
// Memory: touching a fresh 4 KiB page costs 8-11 us on the virtual machines measured here; inside a 2 MiB huge
// page 0.2 us per 4 KiB when the memory is recycled, about 5 us when the host has not backed it yet. So a 96^3
// float image costs 10 ms of page faults before any arithmetic, in small pages.
// Freed buffers stay in the process and are reused instead of being returned and faulted in again, and the
// heap the allocator serves requests from is reserved once and marked for transparent huge pages (glibc-specific,
// harmless elsewhere); after a child process that shared them, split huge pages are joined again.
//
// Threads: ITK starts the threads of its pool inside the first filter that runs on them, which cost a 2D
// slice's force images 3 ms of their 4; starting them first leaves the timed work to the work. The same holds
// for the worker team of the deformation steps.

#include "itkMultiThreaderBase.h"
#include "itkTSurfacesSystemInformation.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

#if defined(__GLIBC__)
#  include <malloc.h>
#endif
#if defined(__linux__)
#  include <poll.h>
#  include <sys/mman.h>
#  include <unistd.h>
#endif

namespace tsurfaces
{

/** The part of the heap PrepareProcessMemory marked for transparent huge pages; empty when none. */
inline itk::TSurfacesSystemInformation::LargePageRange &
MarkedHugePageHeap()
{
  static itk::TSurfacesSystemInformation::LargePageRange heap;
  return heap;
}

/** Keeps freed memory for reuse and reserves in huge pages the heap below which the allocator serves requests
 * rather than from separate mappings: 1 GiB less 64 MiB. The reservation is address space only, never touched: a
 * run faults in just what it uses, 2 MiB at a time. It does not follow the image's size, because a model's memory
 * does not: the T1 volume's run (1 M pixels) peaks at 232 MiB, and the 128 bytes per pixel once reserved left
 * 18 000 of its evolution's page faults in 4 KiB pages (150 ms of 900). Call once, early. */
inline void
PrepareProcessMemory()
{
#if defined(__GLIBC__)
  constexpr std::size_t heapLimit = std::size_t{ 1 } << 30;
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(heapLimit));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(heapLimit));
  // One arena: the workers' allocations (force tiles computed where a worker samples them) then come from the
  // prepared heap below instead of a fresh arena of their own, page fault by page fault (force tiles of a 128^3
  // window: 46 -> 31 ms on 2 threads).
  mallopt(M_ARENA_MAX, 1);
  constexpr std::size_t bytes = heapLimit - (std::size_t{ 64 } << 20);
  // The block is never touched: marking it costs no memory, and once freed it stays at the top of the heap,
  // where the run's allocations then take it.
  void * block = std::malloc(bytes);
  if (block == nullptr)
  {
    return;
  }
  const auto start = reinterpret_cast<std::uintptr_t>(block);
  const auto marked = itk::TSurfacesSystemInformation::PreferLargePages(block, bytes);
  std::free(block);
  if (marked.First == marked.Last)
  {
    return;
  }
  MarkedHugePageHeap() = marked;
  // The part of the block below the first huge-page boundary (up to 2 MiB, wherever the heap happened to
  // start) stays in small pages; left free, the run's first buffers would land there and fault page by page
  // (a 2D slice's force images then took 3.3 ms instead of 1.3). It is taken, never touched, and kept.
  static void * smallPageHead = nullptr;
  if (smallPageHead == nullptr && marked.First - start > 64)
  {
    // Less two chunk headers: the next chunk starts at the first huge page.
    smallPageHead = std::malloc(marked.First - start - 32);
  }
#endif
}

#if defined(__GLIBC__) && defined(__linux__) && (__GLIBC__ > 2 || __GLIBC_MINOR__ >= 33) // mallinfo2
#  define TSURFACES_KNOWS_HEAP_TOP 1
/** Where the heap's unused top chunk starts: the heap is used from its start up to there, and the top ends at the
 * program break. */
inline std::uintptr_t
HeapTopStart()
{
  return reinterpret_cast<std::uintptr_t>(sbrk(0)) - mallinfo2().keepcost;
}
#endif

/** Call after a child process forked from this one has ended. While the child lived, the huge pages this process
 * had touched were shared with it, copy-on-write; each one this process wrote to meanwhile (the buffer that receives
 * the image the child reads) was split into 4 KiB pages that fault one by one when next written (a 2D slice's force
 * images: 282 faults, 3.5 ms instead of 0.4). Joining the heap's used part back into huge pages copies 2 MiB per
 * split page (0.4 ms) and leaves the others as they are (Linux 6.1's MADV_COLLAPSE; elsewhere nothing happens). */
inline void
RejoinHugePagesAfterChild()
{
#if defined(TSURFACES_KNOWS_HEAP_TOP)
  constexpr int collapse = 25; // MADV_COLLAPSE, absent from older system headers
  const auto &  heap = MarkedHugePageHeap();
  if (heap.First == heap.Last)
  {
    return;
  }
  const auto usedEnd = std::min(heap.Last, itk::TSurfacesSystemInformation::LargePageAbove(HeapTopStart()));
  if (usedEnd > heap.First)
  {
    madvise(reinterpret_cast<void *>(heap.First), usedEnd - heap.First, collapse);
  }
#endif
}

/** Call just before fork(): moves the start of the heap's unused top to a huge-page boundary. After the fork every
 * page this process had touched is shared with the child, copy on write, and the first write to a shared huge page
 * splits it into 4 KiB pages that fault one by one. The big buffers both processes allocate next (the child's image,
 * the image this process receives) come from the heap's top; when the allocations before the fork had reached into
 * a huge page (the worker team's threads start there), those buffers began in it: the T1 volume read on 2 threads
 * took 1 040 more faults and 34 ms instead of 17. A block up to the boundary, kept and never written, leaves the top's
 * headers in the page below and its space in pages nobody has touched. */
inline void
StartHeapTopOnLargePage()
{
#if defined(TSURFACES_KNOWS_HEAP_TOP)
  constexpr std::uintptr_t header = 16; // a chunk's size words, before the memory malloc returns
  const auto &             heap = MarkedHugePageHeap();
  if (heap.First == heap.Last)
  {
    return;
  }
  const auto topStart = HeapTopStart();
  const auto boundary = itk::TSurfacesSystemInformation::LargePageAbove(topStart + 2 * header);
  // A top outside the marked heap (a sanitizer's allocator) is left alone, as is one already at a boundary.
  if (topStart < heap.First || boundary >= heap.Last || boundary - topStart < 4 * header)
  {
    return;
  }
  // A chunk of boundary - header - topStart bytes: malloc's request of that size less one size word.
  static std::vector<void *> fences;
  fences.push_back(std::malloc(boundary - header - topStart - sizeof(std::size_t)));
#endif
}

#if defined(__linux__)
/** madvise(`advice`) over [first, end) a chunk at a time, until `descriptor` (when >= 0) can be read: a reading
 * child's answer, or its end. Returns where it stopped: `end` when done or when the system refuses a chunk (an
 * older kernel), else the first chunk not advised. */
inline std::uintptr_t
AdviseUntilAnswered(int descriptor, std::uintptr_t first, std::uintptr_t end, std::size_t chunkBytes, int advice)
{
  pollfd answer{ descriptor, POLLIN, 0 };
  for (auto chunk = first; chunk < end; chunk += chunkBytes)
  {
    if (descriptor >= 0 && poll(&answer, 1, 0) != 0)
    {
      return chunk;
    }
    if (madvise(reinterpret_cast<void *>(chunk), std::min<std::uintptr_t>(chunkBytes, end - chunk), advice) != 0)
    {
      return end;
    }
  }
  return end;
}
#endif

/** The bytes of heap the run is about to write (its image-sized buffers), which the next wait for a reading child may
 * fault in beforehand (PrefaultHeapWhileChildWorks); 0: none. */
inline std::size_t &
HeapBytesToPrefault()
{
  static std::size_t bytes = 0;
  return bytes;
}

/** Call in this process after fork(), before it waits for the child's answer on `descriptor`: faults in, a huge page
 * at a time, the heap's top up to HeapBytesToPrefault() bytes (once: it then resets them), and stops as soon as the
 * child's answer, or its end, can be read. The run's next buffers (the image it receives, the force images) come
 * from there; their page faults, slow on virtual machines (the hypervisor backs each fresh page), then happen while
 * this process would only wait. The pages are this process's alone (faulted after the fork, no copy on write), and
 * MADV_POPULATE_WRITE (Linux 5.14) writes nothing into them; elsewhere nothing happens. */
inline void
PrefaultHeapWhileChildWorks(int descriptor)
{
#if defined(TSURFACES_KNOWS_HEAP_TOP)
  constexpr int  populateWrite = 23; // MADV_POPULATE_WRITE, absent from older system headers
  constexpr auto pageBytes = itk::TSurfacesSystemInformation::LargePageBytes;
  const auto &   heap = MarkedHugePageHeap();
  const auto     bytes = std::exchange(HeapBytesToPrefault(), std::size_t{ 0 });
  // Most forks have nothing to fault in: they return before asking the allocator where its top is.
  if (heap.First == heap.Last || bytes == 0)
  {
    return;
  }
  const auto topStart = HeapTopStart();
  if (topStart < heap.First)
  {
    return;
  }
  const auto last = std::min(heap.Last, itk::TSurfacesSystemInformation::LargePageAbove(topStart + bytes));
  // From the first whole page of the top: the page it starts in was touched before the fork and is shared with the
  // child, where a populating write would split it into 4 KiB pages.
  AdviseUntilAnswered(
    descriptor, itk::TSurfacesSystemInformation::LargePageAbove(topStart), last, pageBytes, populateWrite);
#else
  (void)descriptor;
#endif
}

#if defined(__linux__)
/** The executable file mappings of this process (/proc/self/maps: r-xp with a path), the one holding this function
 * first. */
inline std::vector<std::pair<std::uintptr_t, std::uintptr_t>>
ExecutableFileMappings()
{
  std::vector<std::pair<std::uintptr_t, std::uintptr_t>> ranges;
  std::FILE *                                            maps = std::fopen("/proc/self/maps", "r");
  if (maps == nullptr)
  {
    return ranges;
  }
  char line[4096];
  while (std::fgets(line, sizeof line, maps) != nullptr)
  {
    unsigned long first = 0, end = 0;
    char          permissions[8] = "";
    char          path[2] = "";
    // The path's first character only: a file's starts with '/', [vdso] and anonymous mappings do not.
    if (std::sscanf(line, "%lx-%lx %7s %*s %*s %*s %1s", &first, &end, permissions, path) == 4 &&
        std::strcmp(permissions, "r-xp") == 0 && path[0] == '/')
    {
      ranges.emplace_back(first, end);
    }
  }
  std::fclose(maps);
  const auto here = reinterpret_cast<std::uintptr_t>(&ExecutableFileMappings);
  std::stable_partition(
    ranges.begin(), ranges.end(), [here](const auto & range) { return range.first <= here && here < range.second; });
  return ranges;
}
#endif

/** Maps this process's machine code into its page tables, 1 MiB at a time, from where the previous call stopped;
 * with a `descriptor` (>= 0) it stops as soon as that can be read (a reading child's answer or its end). Code runs
 * from file pages the system already caches, but each first call into a page not yet mapped faults, 5-25 us on
 * the virtual machines measured here: a 2D slice's segmentation ran into about 30 of them (seeding, the first
 * steps, each grid's copy), 0.15 ms of its 2.6. MADV_POPULATE_READ (Linux 5.14) maps them beforehand, about
 * 0.1 ms per MiB (the tool and its libraries: 15 MiB); elsewhere nothing happens. */
inline void
PrefaultCode(int descriptor = -1)
{
#if defined(__linux__)
  constexpr int         populateRead = 22; // MADV_POPULATE_READ, absent from older system headers
  constexpr std::size_t chunkBytes = std::size_t{ 1 } << 20;
  // What is still to map: each range's start moves on as it is mapped.
  static std::vector<std::pair<std::uintptr_t, std::uintptr_t>> ranges = ExecutableFileMappings();
  static std::size_t                                            next = 0;
  for (; next < ranges.size(); ++next)
  {
    auto & [first, end] = ranges[next];
    first = AdviseUntilAnswered(descriptor, first, end, chunkBytes, populateRead);
    if (first < end)
    {
      return;
    }
  }
#else
  (void)descriptor;
#endif
}

/** Call in this process after fork(), before it waits for the child's answer on `descriptor`: the wait faults in
 * the heap the run writes next, then maps the code, until the answer can be read. */
inline void
PrefaultWhileChildWorks(int descriptor)
{
  PrefaultHeapWhileChildWorks(descriptor);
  PrefaultCode(descriptor);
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
