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
#ifndef TSurfacesInterruptCleanup_h
#define TSurfacesInterruptCleanup_h

// A run interrupted by SIGINT, SIGTERM or SIGHUP leaves none of its files behind (issue 20): the files it is
// writing, and those it has already renamed into place while the others were still on their way, are removed
// before the process ends by the signal as it would have without the handler (a shell sees 128 + the signal).
//
// A signal handler may neither allocate nor lock, so the paths live in fixed storage, each slot published by a flag
// that the handler reads; only the main thread writes the slots.

#include <atomic>
#include <csignal>
#include <cstddef>
#include <cstring>
#include <string>

#if defined(__unix__) || defined(__APPLE__)
#  include <unistd.h>
#endif

namespace tsurfaces
{

class InterruptCleanup
{
public:
  /** More outputs than a run of the tool writes; a path beyond them is simply not removed on a signal. */
  static constexpr std::size_t MaximumFiles = 32;
  /** Linux's PATH_MAX. */
  static constexpr std::size_t MaximumPathBytes = 4096;

  /** Removes `path` if the process is interrupted; returns its slot, or MaximumFiles when it is not kept. */
  static std::size_t
  Add(const std::string & path)
  {
    auto & files = Files();
    if (path.size() >= MaximumPathBytes)
    {
      return MaximumFiles;
    }
    for (std::size_t slot = 0; slot < MaximumFiles; ++slot)
    {
      if (files.used[slot] == 0)
      {
        Write(slot, path);
        return slot;
      }
    }
    return MaximumFiles;
  }

  /** The file of `slot` is now at `path` (a temporary renamed into place). */
  static void
  Move(std::size_t slot, const std::string & path)
  {
    if (slot < MaximumFiles && path.size() < MaximumPathBytes)
    {
      Write(slot, path);
    }
  }

  /** The file of `slot` is no longer the handler's to remove. */
  static void
  Forget(std::size_t slot)
  {
    if (slot < MaximumFiles)
    {
      Files().used[slot] = 0;
      std::atomic_signal_fence(std::memory_order_seq_cst);
    }
  }

  /** Installs the handler for SIGINT, SIGTERM and SIGHUP. Call once, early in main(). */
  static void
  Install()
  {
#if defined(__unix__) || defined(__APPLE__)
    struct sigaction action
    {};
    action.sa_handler = &InterruptCleanup::OnSignal;
    sigemptyset(&action.sa_mask);
    for (const int signal : { SIGINT, SIGTERM, SIGHUP })
    {
      sigaddset(&action.sa_mask, signal);
    }
    for (const int signal : { SIGINT, SIGTERM, SIGHUP })
    {
      sigaction(signal, &action, nullptr);
    }
#endif
  }

private:
  struct Storage
  {
    char                  paths[MaximumFiles][MaximumPathBytes];
    volatile sig_atomic_t used[MaximumFiles];
  };

  static Storage &
  Files()
  {
    static Storage storage{};
    return storage;
  }

  static void
  Write(std::size_t slot, const std::string & path)
  {
    auto & files = Files();
    files.used[slot] = 0;
    std::atomic_signal_fence(std::memory_order_seq_cst);
    std::memcpy(files.paths[slot], path.c_str(), path.size() + 1);
    std::atomic_signal_fence(std::memory_order_seq_cst);
    files.used[slot] = 1;
  }

  /** Only async-signal-safe calls: unlink, then the signal's default action. */
  static void
  OnSignal(int signal)
  {
#if defined(__unix__) || defined(__APPLE__)
    auto & files = Files();
    for (std::size_t slot = 0; slot < MaximumFiles; ++slot)
    {
      if (files.used[slot] != 0)
      {
        unlink(files.paths[slot]);
      }
    }
    std::signal(signal, SIG_DFL);
    std::raise(signal);
#else
    (void)signal;
#endif
  }
};

} // namespace tsurfaces

#endif
