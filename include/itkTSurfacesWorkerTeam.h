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
#ifndef itkTSurfacesWorkerTeam_h
#define itkTSurfacesWorkerTeam_h

#include "itkMacro.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>
#if defined(__x86_64__) || defined(__i386__)
#  include <immintrin.h>
#endif

namespace itk
{
namespace TSurfacesDetail
{

/** The work alongside a pass when there is none (ForEachIndex, ForEachRange): the pass is then split as a plain one. */
struct NothingAlongside
{
  void
  operator()() const
  {}
};

/** Below this many voxels a pass over an image costs less than handing it to the threads. */
constexpr std::size_t MinimumVoxelsForThreads = 65536;

/** Below this many nodes or elements a pass of a deformation step costs less than handing it to the worker team
 * (measured on the branching tubes: 64, 128 and 256 alike within the noise, 4096 20-30% slower). */
constexpr std::size_t MinimumItemsForThreads = 128;

/** \class WorkerTeam
 * \brief Threads that stay awake between the short passes of a deformation step.
 *
 * A deformation step on a growing tip is a dozen passes over a few hundred nodes or elements, each a few tens
 * of microseconds of work: about what ITK's pool takes to wake its threads for one ParallelizeArray call, so
 * there threading made such steps slower. The team's workers spin for a short while after each pass and
 * only then sleep, so handing out a pass costs about a microsecond. A pass is split into contiguous blocks
 * that the caller and the workers claim one at a time; the callers' items are independent, so the result
 * does not depend on who runs which block. A pass started from inside a pass, or while another thread's pass
 * runs, runs on its calling thread.
 *
 * \ingroup TSurfaces
 */
class WorkerTeam
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(WorkerTeam);

  /** The process's team; its workers start on first use. */
  static WorkerTeam &
  Get()
  {
    static WorkerTeam team;
    return team;
  }

  ~WorkerTeam()
  {
    {
      const std::lock_guard<std::mutex> sleeping(m_SleepMutex);
      m_Stop.store(true);
    }
    m_Wake.notify_all();
    for (auto & worker : m_Workers)
    {
      worker.join();
    }
  }

  /** visit(i) for every i in [0, count), on `threads` threads counting the caller. */
  template <typename TVisit>
  void
  Run(std::size_t count, unsigned int threads, TVisit & visit)
  {
    RunAlongside(count, threads, visit, NothingAlongside{});
  }

  /** Like Run, but the caller first runs `alongside()`, work independent of the pass, while the workers start on
   * the pass; the caller then joins in. visit(i) and alongside() must not touch the same data. A failure of either
   * is passed on once every block has run. */
  template <typename TVisit, typename TAlongside>
  void
  RunAlongside(std::size_t count, unsigned int threads, TVisit & visit, TAlongside && alongside)
  {
    void * const context = const_cast<void *>(static_cast<const void *>(std::addressof(visit)));
    threads = std::min(threads, MaximumThreads);
    std::unique_lock<std::mutex> running;
    if (!t_InsideTeam && threads > 1 && count > 1)
    {
      running = std::unique_lock<std::mutex>(m_RunMutex, std::try_to_lock);
    }
    if (!running.owns_lock() || !AddWorkers(threads - 1))
    {
      alongside();
      VisitBlock<TVisit>(context, 0, count);
      return;
    }
    // With work alongside, finer blocks: the caller joins late, and the last blocks then balance the two.
    constexpr bool          nothing = std::is_same_v<std::decay_t<TAlongside>, NothingAlongside>;
    constexpr std::uint32_t blocksPerThread = nothing ? BlocksPerThread : AlongsideBlocksPerThread;
    const auto blocks = static_cast<std::uint32_t>(std::min<std::size_t>(count, blocksPerThread * threads));
    Publish(Pass{ &VisitBlock<TVisit>, context, count, blocks }, threads - 1);
    t_InsideTeam = true;
    std::exception_ptr alongsideFailure;
    try
    {
      alongside();
    }
    catch (...)
    {
      alongsideFailure = std::current_exception();
    }
    WorkOn(m_Generation, ClaimFrom::Front);
    t_InsideTeam = false;
    WaitForBlocks(blocks);
    if (alongsideFailure)
    {
      std::rethrow_exception(alongsideFailure);
    }
  }

  /** Starts the workers for passes on `threads` threads and waits until they are ready, so that the first pass
   * does not wait for them. */
  void
  Start(unsigned int threads)
  {
    const std::lock_guard<std::mutex> running(m_RunMutex);
    threads = std::min(threads, MaximumThreads);
    if (threads > 1)
    {
      AddWorkers(threads - 1);
    }
    while (m_ReadyWorkers.load(std::memory_order_acquire) < m_Workers.size())
    {
      std::this_thread::yield();
    }
  }

private:
  WorkerTeam() = default;

  /** One pass: its items' visit, type-erased per block. */
  struct Pass
  {
    void (*runBlock)(void *, std::size_t, std::size_t){ nullptr };
    void *        visit{ nullptr };
    std::size_t   count{ 0 };
    std::uint32_t blocks{ 0 };
  };

  // The claim word: generation (32 bits) | helping workers (8) | end of the unclaimed blocks (12) | first
  // unclaimed block (12); a pass starts with the range [0, blocks). Claiming is one compare-and-swap on it,
  // which also proves the pass is still the one the claimer saw.
  static constexpr unsigned int  MaximumThreads = 255;
  static constexpr std::uint32_t BlocksPerThread = 4;
  static constexpr std::uint32_t AlongsideBlocksPerThread = 32;
  static std::uint64_t
  ClaimWord(std::uint32_t generation, unsigned int helpers, std::uint32_t blocks)
  {
    return (std::uint64_t{ generation } << 32) | (std::uint64_t{ helpers } << 24) | (std::uint64_t{ blocks } << 12);
  }
  static std::uint32_t
  GenerationOf(std::uint64_t word)
  {
    return static_cast<std::uint32_t>(word >> 32);
  }
  static unsigned int
  HelpersOf(std::uint64_t word)
  {
    return static_cast<unsigned int>((word >> 24) & 0xffu);
  }
  static std::uint32_t
  UnclaimedEndOf(std::uint64_t word)
  {
    return static_cast<std::uint32_t>((word >> 12) & 0xfffu);
  }
  static std::uint32_t
  NextBlockOf(std::uint64_t word)
  {
    return static_cast<std::uint32_t>(word & 0xfffu);
  }

  template <typename TVisit>
  static void
  VisitBlock(void * visit, std::size_t first, std::size_t end)
  {
    TVisit & blockVisit = *static_cast<TVisit *>(visit);
    for (std::size_t i = first; i < end; ++i)
    {
      blockVisit(i);
    }
  }

  /** Makes `pass` the current one, for `helpers` workers, and wakes the workers that sleep. */
  void
  Publish(const Pass & pass, unsigned int helpers)
  {
    m_Pass = pass;
    m_Failure = nullptr;
    m_FinishedBlocks.store(0, std::memory_order_relaxed);
    ++m_Generation;
    m_Claims.store(ClaimWord(m_Generation, helpers, pass.blocks), std::memory_order_seq_cst);
    if (m_Sleepers.load(std::memory_order_seq_cst) > 0)
    {
      {
        // Taken and released so that no worker is between its last look at the claims and its wait.
        const std::lock_guard<std::mutex> sleeping(m_SleepMutex);
      }
      m_Wake.notify_all();
    }
  }

  /** Waits until every block of the current pass has run, then passes on the first failure. */
  void
  WaitForBlocks(std::uint32_t blocks)
  {
    for (unsigned int spins = 0; m_FinishedBlocks.load(std::memory_order_acquire) != blocks; ++spins)
    {
      Relax(spins);
    }
    if (m_Failure)
    {
      std::rethrow_exception(m_Failure);
    }
  }

  /** The processor's spin-wait hint, where it has one. */
  static void
  Pause()
  {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
  }

  /** Spins a while, then yields: a worker descheduled mid-block must not cost the caller its core. */
  static void
  Relax(unsigned int spins)
  {
    if (spins < 4096)
    {
      Pause();
    }
    else
    {
      std::this_thread::yield();
    }
  }

  /** Starts workers up to `helpers`; false when not even one could be started (the pass then runs on the caller). */
  bool
  AddWorkers(unsigned int helpers)
  {
    try
    {
      while (m_Workers.size() < helpers)
      {
        const auto index = static_cast<unsigned int>(m_Workers.size());
        m_Workers.emplace_back([this, index, seen = m_Generation] { WorkerLoop(index, seen); });
      }
    }
    catch (const std::system_error &)
    {
      // Out of threads: the workers already started take part.
    }
    return !m_Workers.empty();
  }

  /** Which end of the unclaimed blocks a thread takes: the caller from the front, the workers from the back. */
  enum class ClaimFrom
  {
    Front,
    Back
  };

  /** Claims and runs blocks of the pass `generation` until none is left. The caller takes blocks from the front
   * and the workers from the back, so that in the passes of a step each thread mostly meets the items, and the
   * memory, it met in the pass before: on two threads an item's data then rarely moves between the cores (a
   * pass over 300 nodes took as long on two threads as on one while it did). */
  void
  WorkOn(std::uint32_t generation, ClaimFrom side)
  {
    for (;;)
    {
      std::uint64_t word = m_Claims.load(std::memory_order_acquire);
      std::uint64_t claimed = 0;
      do
      {
        if (GenerationOf(word) != generation || NextBlockOf(word) >= UnclaimedEndOf(word))
        {
          return;
        }
        claimed = side == ClaimFrom::Front ? word + 1 : word - (std::uint64_t{ 1 } << 12);
      } while (!m_Claims.compare_exchange_weak(word, claimed, std::memory_order_acq_rel, std::memory_order_acquire));
      const std::uint64_t block = side == ClaimFrom::Front ? NextBlockOf(word) : UnclaimedEndOf(word) - 1;
      const std::size_t   first = static_cast<std::size_t>(block * m_Pass.count / m_Pass.blocks);
      const std::size_t   last = static_cast<std::size_t>((block + 1) * m_Pass.count / m_Pass.blocks);
      try
      {
        m_Pass.runBlock(m_Pass.visit, first, last);
      }
      catch (...)
      {
        const std::lock_guard<std::mutex> failing(m_FailureMutex);
        if (!m_Failure)
        {
          m_Failure = std::current_exception();
        }
      }
      m_FinishedBlocks.fetch_add(1, std::memory_order_release);
    }
  }

  /** Waits for a pass newer than `seen`: spinning first, then asleep. Returns its claim word. */
  std::uint64_t
  WaitForPass(std::uint32_t seen)
  {
    const auto spinUntil = std::chrono::steady_clock::now() + std::chrono::microseconds(SpinMicroseconds);
    for (unsigned int spins = 1;; ++spins)
    {
      const std::uint64_t word = m_Claims.load(std::memory_order_acquire);
      if (GenerationOf(word) != seen || m_Stop.load(std::memory_order_relaxed))
      {
        return word;
      }
      if (spins % 64 == 0 && std::chrono::steady_clock::now() > spinUntil)
      {
        break;
      }
      Pause();
    }
    std::unique_lock<std::mutex> sleeping(m_SleepMutex);
    m_Sleepers.fetch_add(1, std::memory_order_seq_cst);
    m_Wake.wait(sleeping, [this, seen] {
      return GenerationOf(m_Claims.load(std::memory_order_seq_cst)) != seen || m_Stop.load();
    });
    m_Sleepers.fetch_sub(1, std::memory_order_seq_cst);
    return m_Claims.load(std::memory_order_acquire);
  }

  void
  WorkerLoop(unsigned int index, std::uint32_t seen)
  {
    t_InsideTeam = true;
    // A thread's first allocation makes glibc set up the thread's own heap (a fresh 64 MiB mapping); in the first
    // pass whose visit allocates, that took 0.2-0.8 ms (the first refined step of a 2D slice, 15 us otherwise).
    void * volatile firstAllocation = std::malloc(64);
    std::free(firstAllocation);
    m_ReadyWorkers.fetch_add(1, std::memory_order_release);
    for (;;)
    {
      const std::uint64_t word = WaitForPass(seen);
      if (m_Stop.load())
      {
        return;
      }
      seen = GenerationOf(word);
      if (index < HelpersOf(word))
      {
        WorkOn(seen, ClaimFrom::Back);
      }
    }
  }

  // Long enough to bridge the serial work between two passes of a step (tens to hundreds of microseconds).
  static constexpr int SpinMicroseconds = 300;

  static inline thread_local bool t_InsideTeam{ false };

  std::mutex                 m_RunMutex;
  Pass                       m_Pass;
  std::uint32_t              m_Generation{ 0 };
  std::atomic<std::uint64_t> m_Claims{ 0 };
  std::atomic<std::uint32_t> m_FinishedBlocks{ 0 };
  std::mutex                 m_FailureMutex;
  std::exception_ptr         m_Failure;
  std::mutex                 m_SleepMutex;
  std::condition_variable    m_Wake;
  std::atomic<int>           m_Sleepers{ 0 };
  std::atomic<bool>          m_Stop{ false };
  std::atomic<std::size_t>   m_ReadyWorkers{ 0 };
  std::vector<std::thread>   m_Workers;
};

/** visit(i) for i in [0, count): on the worker team with ITK's global number of threads when `onThreads`, else in
 * order on the calling thread. The callers' items are independent, so the result is the same either way. The
 * calling thread first runs `alongside()`, which must not touch what the visits touch, while the workers start. */
template <typename TVisit, typename TAlongside = NothingAlongside>
void
ForEachIndex(std::size_t count, bool onThreads, TVisit && visit, TAlongside && alongside = {})
{
  const unsigned int threads = onThreads ? MultiThreaderBase::GetGlobalDefaultNumberOfThreads() : 1;
  WorkerTeam::Get().RunAlongside(count, threads, visit, std::forward<TAlongside>(alongside));
}

/** Where line `line` of the lines along axis 0 of a box of `size` lies along each axis (axis 1 runs fastest; the
 * entry of axis 0 is 0): the passes over images and grids hand out whole lines. */
template <unsigned int VDimension, typename TSize>
std::array<std::size_t, VDimension>
LineStart(std::size_t line, const TSize & size)
{
  std::array<std::size_t, VDimension> start{};
  for (unsigned int axis = 1; axis < VDimension; ++axis)
  {
    const auto length = static_cast<std::size_t>(size[axis]);
    start[axis] = line % length;
    line /= length;
  }
  return start;
}

/** Contiguous ranges per pass of ForEachRange. */
constexpr std::size_t RangesPerPass = 64;

/** visit(range, first, end) for at most RangesPerPass contiguous ranges covering [0, count), range numbered from
 * 0: for passes over voxels too cheap for one call each (sums, maxima, scalings of a whole image). `alongside` as
 * for ForEachIndex. */
template <typename TVisit, typename TAlongside = NothingAlongside>
void
ForEachRange(std::size_t count, bool onThreads, TVisit && visit, TAlongside && alongside = {})
{
  const std::size_t ranges = std::min(count, RangesPerPass);
  ForEachIndex(
    ranges,
    onThreads,
    [count, ranges, &visit](std::size_t range) { visit(range, range * count / ranges, (range + 1) * count / ranges); },
    std::forward<TAlongside>(alongside));
}

} // namespace TSurfacesDetail
} // namespace itk

#endif
