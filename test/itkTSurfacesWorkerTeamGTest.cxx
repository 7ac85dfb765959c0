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

#include "itkTSurfacesWorkerTeam.h"

#include "gtest/gtest.h"

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace
{
using itk::TSurfacesDetail::ForEachIndex;
using itk::TSurfacesDetail::WorkerTeam;

// Every index of a pass is visited exactly once, whatever the number of threads and the size of the pass
// (sizes below, at and above the number of blocks, and one that does not divide into them).
TEST(TSurfacesWorkerTeam, VisitsEveryIndexOnce)
{
  for (const unsigned int threads : { 1u, 2u, 3u, 8u })
  {
    for (const std::size_t count : { std::size_t{ 0 },
                                     std::size_t{ 1 },
                                     std::size_t{ 7 },
                                     std::size_t{ 32 },
                                     std::size_t{ 1001 },
                                     std::size_t{ 100000 } })
    {
      std::vector<std::atomic<int>> visits(count);
      auto                          visit = [&visits](std::size_t i) { visits[i].fetch_add(1); };
      WorkerTeam::Get().Run(count, threads, visit);
      for (std::size_t i = 0; i < count; ++i)
      {
        ASSERT_EQ(visits[i].load(), 1) << "index " << i << " of " << count << " on " << threads << " threads";
      }
    }
  }
}

// As many threads as the tool accepts, with and without work alongside (whose blocks are finer): the pass's
// blocks still fit the claim word, and every index runs once.
TEST(TSurfacesWorkerTeam, PassesOnTheMostThreadsComplete)
{
  for (const unsigned int threads : { 128u, 200u, 1024u })
  {
    std::vector<std::atomic<int>> visits(100000);
    auto                          visit = [&visits](std::size_t i) { visits[i].fetch_add(1); };
    bool                          alongsideRan = false;
    WorkerTeam::Get().RunAlongside(visits.size(), threads, visit, [&alongsideRan] { alongsideRan = true; });
    WorkerTeam::Get().Run(visits.size(), threads, visit);
    EXPECT_TRUE(alongsideRan);
    for (std::size_t i = 0; i < visits.size(); ++i)
    {
      ASSERT_EQ(visits[i].load(), 2) << "index " << i << " on " << threads << " threads";
    }
  }
}

// Many short passes in a row, as a deformation step makes them: none is lost or run twice.
TEST(TSurfacesWorkerTeam, ManyShortPassesEachComplete)
{
  std::atomic<long> total{ 0 };
  auto              visit = [&total](std::size_t i) { total.fetch_add(static_cast<long>(i) + 1); };
  for (int pass = 0; pass < 5000; ++pass)
  {
    WorkerTeam::Get().Run(50, 2, visit);
  }
  EXPECT_EQ(total.load(), 5000L * 50 * 51 / 2);
}

// With one thread, or with threading off, every index runs on the caller.
TEST(TSurfacesWorkerTeam, OneThreadRunsOnTheCaller)
{
  const auto        caller = std::this_thread::get_id();
  std::atomic<bool> elsewhere{ false };
  auto              visit = [&](std::size_t) {
    if (std::this_thread::get_id() != caller)
    {
      elsewhere = true;
    }
  };
  WorkerTeam::Get().Run(100000, 1, visit);
  EXPECT_FALSE(elsewhere.load());
  ForEachIndex(100000, false, visit);
  EXPECT_FALSE(elsewhere.load());
}

// An exception thrown in any block reaches the caller, after the pass has finished, and the team stays usable.
TEST(TSurfacesWorkerTeam, AnExceptionReachesTheCaller)
{
  std::atomic<int> visited{ 0 };
  auto             failing = [&visited](std::size_t i) {
    visited.fetch_add(1);
    if (i == 777)
    {
      throw std::runtime_error("block failed");
    }
  };
  EXPECT_THROW(WorkerTeam::Get().Run(1000, 2, failing), std::runtime_error);
  EXPECT_GE(visited.load(), 1);
  std::atomic<int> after{ 0 };
  auto             counting = [&after](std::size_t) { after.fetch_add(1); };
  WorkerTeam::Get().Run(1000, 2, counting);
  EXPECT_EQ(after.load(), 1000);
}

// A pass started from inside a pass runs on the thread that starts it, and both complete.
TEST(TSurfacesWorkerTeam, NestedPassesComplete)
{
  std::atomic<int> inner{ 0 };
  auto             outer = [&inner](std::size_t) {
    auto innerVisit = [&inner](std::size_t) { inner.fetch_add(1); };
    WorkerTeam::Get().Run(10, 2, innerVisit);
  };
  WorkerTeam::Get().Run(100, 2, outer);
  EXPECT_EQ(inner.load(), 1000);
}

// Passes started from two threads at once both complete: the second runs on its own thread.
TEST(TSurfacesWorkerTeam, ConcurrentCallersBothComplete)
{
  std::atomic<long> first{ 0 }, second{ 0 };
  auto              run = [](std::atomic<long> & sum) {
    auto visit = [&sum](std::size_t i) { sum.fetch_add(static_cast<long>(i)); };
    for (int pass = 0; pass < 200; ++pass)
    {
      WorkerTeam::Get().Run(1000, 2, visit);
    }
  };
  std::thread other([&] { run(second); });
  run(first);
  other.join();
  EXPECT_EQ(first.load(), 200L * 999 * 1000 / 2);
  EXPECT_EQ(second.load(), 200L * 999 * 1000 / 2);
}

// The workers start on the pass while the caller runs the work alongside it: the alongside work sees a worker's
// visit before it returns. Every index is still visited once and the alongside work runs once.
TEST(TSurfacesWorkerTeam, AlongsideWorkOverlapsThePass)
{
  const auto                    caller = std::this_thread::get_id();
  constexpr std::size_t         count = 4096;
  std::vector<std::atomic<int>> visits(count);
  std::atomic<int>              byWorkers{ 0 };
  auto                          visit = [&](std::size_t i) {
    visits[i].fetch_add(1);
    if (std::this_thread::get_id() != caller)
    {
      byWorkers.fetch_add(1);
    }
  };
  int  alongsideRuns = 0;
  bool sawWorker = false;
  WorkerTeam::Get().RunAlongside(count, 2, visit, [&] {
    ++alongsideRuns;
    const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (byWorkers.load() == 0 && std::chrono::steady_clock::now() < giveUp)
    {
      std::this_thread::yield();
    }
    sawWorker = byWorkers.load() > 0;
  });
  EXPECT_EQ(alongsideRuns, 1);
  EXPECT_TRUE(sawWorker);
  for (std::size_t i = 0; i < count; ++i)
  {
    ASSERT_EQ(visits[i].load(), 1) << "index " << i;
  }
}

// On one thread the alongside work and then every visit run on the caller.
TEST(TSurfacesWorkerTeam, AlongsideOnOneThreadRunsOnTheCaller)
{
  const auto        caller = std::this_thread::get_id();
  std::atomic<bool> elsewhere{ false };
  std::atomic<int>  visited{ 0 };
  int               visitedBeforeAlongside = -1;
  auto              visit = [&](std::size_t) {
    visited.fetch_add(1);
    if (std::this_thread::get_id() != caller)
    {
      elsewhere = true;
    }
  };
  ForEachIndex(1000, false, visit, [&] { visitedBeforeAlongside = visited.load(); });
  EXPECT_EQ(visitedBeforeAlongside, 0);
  EXPECT_EQ(visited.load(), 1000);
  EXPECT_FALSE(elsewhere.load());
}

// A failure of the alongside work reaches the caller only after every block of the pass has run (the visits may
// refer to the caller's data), and the team stays usable.
TEST(TSurfacesWorkerTeam, AnExceptionOfTheAlongsideWorkWaitsForThePass)
{
  std::atomic<int> visited{ 0 };
  auto             visit = [&visited](std::size_t) { visited.fetch_add(1); };
  EXPECT_THROW(WorkerTeam::Get().RunAlongside(5000, 2, visit, [] { throw std::runtime_error("alongside failed"); }),
               std::runtime_error);
  EXPECT_EQ(visited.load(), 5000);
  std::atomic<int> after{ 0 };
  auto             counting = [&after](std::size_t) { after.fetch_add(1); };
  WorkerTeam::Get().RunAlongside(1000, 2, counting, [] {});
  EXPECT_EQ(after.load(), 1000);
}
} // namespace
