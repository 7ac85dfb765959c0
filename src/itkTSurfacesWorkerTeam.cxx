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

// The worker team's functions that are no template: compiled once, in the library, so that the process has one
// team (its singleton, its threads, the thread-local mark of being inside a pass) however many shared libraries
// use the team. What stays in the header is what a pass instantiates: RunAlongside and the block visit.

#include "itkTSurfacesWorkerTeam.h"

#include <chrono>
#include <cstdlib>
#include <system_error>
#if defined(__x86_64__) || defined(__i386__) || defined(_M_X64) || defined(_M_IX86)
#  include <immintrin.h>
#endif

namespace itk
{
namespace TSurfacesDetail
{
namespace
{
// The claim word: generation (32 bits) | helping workers (8) | end of the unclaimed blocks (12) | first
// unclaimed block (12); a pass starts with the range [0, blocks). Claiming is one compare-and-swap on it,
// which also proves the pass is still the one the claimer saw.
std::uint64_t
ClaimWord(std::uint32_t generation, unsigned int helpers, std::uint32_t blocks)
{
  return (std::uint64_t{ generation } << 32) | (std::uint64_t{ helpers } << 24) | (std::uint64_t{ blocks } << 12);
}

std::uint32_t
GenerationOf(std::uint64_t word)
{
  return static_cast<std::uint32_t>(word >> 32);
}

unsigned int
HelpersOf(std::uint64_t word)
{
  return static_cast<unsigned int>((word >> 24) & 0xffu);
}

std::uint32_t
UnclaimedEndOf(std::uint64_t word)
{
  return static_cast<std::uint32_t>((word >> 12) & 0xfffu);
}

std::uint32_t
NextBlockOf(std::uint64_t word)
{
  return static_cast<std::uint32_t>(word & 0xfffu);
}

/** The processor's spin-wait hint, where it has one. */
inline void
Pause()
{
#if defined(__x86_64__) || defined(__i386__) || defined(_M_X64) || defined(_M_IX86)
  _mm_pause();
#endif
}

/** Spins a while, then yields: a worker descheduled mid-block must not cost the caller its core. */
inline void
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

// Long enough to bridge the serial work between two passes of a step (tens to hundreds of microseconds).
constexpr int SpinMicroseconds = 300;

// True on the team's workers, and on a caller while it runs its pass: a pass started there runs on its thread.
thread_local bool t_InsideTeam{ false };
} // namespace

WorkerTeam &
WorkerTeam::Get()
{
  static WorkerTeam team;
  return team;
}

WorkerTeam::WorkerTeam() = default;

WorkerTeam::~WorkerTeam()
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

void
WorkerTeam::Start(unsigned int threads)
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

bool
WorkerTeam::BeginPass(BlockFunction runBlock,
                      void *        visit,
                      std::size_t   count,
                      unsigned int  threads,
                      std::uint32_t blocksPerThread)
{
  if (t_InsideTeam || !m_RunMutex.try_lock())
  {
    return false;
  }
  threads = std::min(threads, MaximumThreads);
  if (!AddWorkers(threads - 1))
  {
    m_RunMutex.unlock();
    return false;
  }
  const auto blocks = static_cast<std::uint32_t>(
    std::min<std::size_t>({ count, std::size_t{ blocksPerThread } * threads, std::size_t{ MaximumBlocks } }));
  Publish(Pass{ runBlock, visit, count, blocks }, threads - 1);
  t_InsideTeam = true;
  return true;
}

void
WorkerTeam::FinishPass(const std::exception_ptr & alongsideFailure)
{
  // BeginPass left the run mutex locked for this pass.
  const std::unique_lock<std::mutex> running(m_RunMutex, std::adopt_lock);
  WorkOn(m_Generation, ClaimFrom::Front);
  t_InsideTeam = false;
  WaitForBlocks(m_Pass.blocks);
  if (alongsideFailure)
  {
    std::rethrow_exception(alongsideFailure);
  }
}

void
WorkerTeam::Publish(const Pass & pass, unsigned int helpers)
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

void
WorkerTeam::WaitForBlocks(std::uint32_t blocks)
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

bool
WorkerTeam::AddWorkers(unsigned int helpers)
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

// The caller takes blocks from the front and the workers from the back, so that in the passes of a step each
// thread mostly meets the items, and the memory, it met in the pass before: on two threads an item's data then
// rarely moves between the cores (a pass over 300 nodes took as long on two threads as on one while it did).
void
WorkerTeam::WorkOn(std::uint32_t generation, ClaimFrom side)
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

std::uint64_t
WorkerTeam::WaitForPass(std::uint32_t seen)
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
  m_Wake.wait(sleeping,
              [this, seen] { return GenerationOf(m_Claims.load(std::memory_order_seq_cst)) != seen || m_Stop.load(); });
  m_Sleepers.fetch_sub(1, std::memory_order_seq_cst);
  return m_Claims.load(std::memory_order_acquire);
}

void
WorkerTeam::WorkerLoop(unsigned int index, std::uint32_t seen)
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

} // namespace TSurfacesDetail
} // namespace itk
