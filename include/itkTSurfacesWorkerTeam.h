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

#include "TSurfacesExport.h"
#include "itkMacro.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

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
 * (docs/engine.md, the worker team). */
constexpr std::size_t MinimumItemsForThreads = 1024;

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
class TSurfaces_EXPORT WorkerTeam
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(WorkerTeam);

  /** The process's team; its workers start on first use. Defined in the library (src/), so that a process has one
   * team however many shared libraries use it. */
  static WorkerTeam &
  Get();

  ~WorkerTeam();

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
    // With work alongside, finer blocks: the caller joins late, and the last blocks then balance the two.
    constexpr bool          nothing = std::is_same_v<std::decay_t<TAlongside>, NothingAlongside>;
    constexpr std::uint32_t blocksPerThread = nothing ? BlocksPerThread : AlongsideBlocksPerThread;
    if (threads < 2 || count < 2 || !BeginPass(&VisitBlock<TVisit>, context, count, threads, blocksPerThread))
    {
      alongside();
      VisitBlock<TVisit>(context, 0, count);
      return;
    }
    std::exception_ptr alongsideFailure;
    try
    {
      alongside();
    }
    catch (...)
    {
      alongsideFailure = std::current_exception();
    }
    FinishPass(alongsideFailure);
  }

  /** Starts the workers for passes on `threads` threads and waits until they are ready, so that the first pass
   * does not wait for them. */
  void
  Start(unsigned int threads);

private:
  WorkerTeam();

  /** Runs the items [first, end) of a pass; `visit` is the pass's visit, type-erased. */
  using BlockFunction = void (*)(void * visit, std::size_t first, std::size_t end);

  /** One pass: its items' visit, type-erased per block. */
  struct Pass
  {
    BlockFunction runBlock{ nullptr };
    void *        visit{ nullptr };
    std::size_t   count{ 0 };
    std::uint32_t blocks{ 0 };
  };

  static constexpr unsigned int MaximumThreads = 255;
  /** The claim word holds a block index in 12 bits. */
  static constexpr std::uint32_t MaximumBlocks = 0xfff;
  static constexpr std::uint32_t BlocksPerThread = 4;
  static constexpr std::uint32_t AlongsideBlocksPerThread = 32;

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

  /** Hands the pass to the workers and returns true, the caller then running FinishPass; or returns false when
   * the pass is to run on the caller alone (a pass inside a pass, another thread's pass running, no worker). */
  bool
  BeginPass(BlockFunction runBlock,
            void *        visit,
            std::size_t   count,
            unsigned int  threads,
            std::uint32_t blocksPerThread);

  /** The caller's share of the pass BeginPass started; waits for every block, then passes on the first failure of
   * the blocks, else `alongsideFailure`. */
  void
  FinishPass(const std::exception_ptr & alongsideFailure);

  /** Makes `pass` the current one, for `helpers` workers, and wakes the workers that sleep. */
  void
  Publish(const Pass & pass, unsigned int helpers);

  /** Waits until every block of the current pass has run, then passes on the first failure. */
  void
  WaitForBlocks(std::uint32_t blocks);

  /** Starts workers up to `helpers`; false when not even one could be started (the pass then runs on the caller). */
  bool
  AddWorkers(unsigned int helpers);

  /** Which end of the unclaimed blocks a thread takes: the caller from the front, the workers from the back. */
  enum class ClaimFrom
  {
    Front,
    Back
  };

  /** Claims and runs blocks of the pass `generation` until none is left. */
  void
  WorkOn(std::uint32_t generation, ClaimFrom side);

  /** Waits for a pass newer than `seen`: spinning first, then asleep. Returns its claim word. */
  std::uint64_t
  WaitForPass(std::uint32_t seen);

  void
  WorkerLoop(unsigned int index, std::uint32_t seen);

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

/** The ranges ForEachRange cuts `count` items into: up to RangesPerPass on the threads, one on one thread. */
inline std::size_t
NumberOfRanges(std::size_t count, bool onThreads)
{
  const bool split = onThreads && MultiThreaderBase::GetGlobalDefaultNumberOfThreads() > 1;
  return std::min(count, split ? RangesPerPass : std::size_t{ 1 });
}

/** visit(range, first, end) for NumberOfRanges(count, onThreads) contiguous ranges covering [0, count), range numbered
 * from 0: for passes over voxels too cheap for one call each (sums, maxima, scalings of a whole image). A pass that
 * runs on one thread is one range: ranges are for the threads, and a range may cost the visit tables of its own
 * (a 2D slice's copies to a finer grid took 0.13-0.22 ms in 64 plans, 0.06 ms in one). The callers combine the
 * ranges in order, so their results do not depend on the cut. `alongside` as for ForEachIndex. */
template <typename TVisit, typename TAlongside = NothingAlongside>
void
ForEachRange(std::size_t count, bool onThreads, TVisit && visit, TAlongside && alongside = {})
{
  const std::size_t ranges = NumberOfRanges(count, onThreads);
  ForEachIndex(
    ranges,
    onThreads,
    [count, ranges, &visit](std::size_t range) { visit(range, range * count / ranges, (range + 1) * count / ranges); },
    std::forward<TAlongside>(alongside));
}

} // namespace TSurfacesDetail
} // namespace itk

#endif
