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
#ifndef TSurfacesPendingFiles_h
#define TSurfacesPendingFiles_h

// Output files that appear only whole: written under a temporary name, renamed into place once every output of the
// run is written, and gone again when the run fails or is interrupted (TSurfacesInterruptCleanup.h).

#include "TSurfacesInterruptCleanup.h"

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>
#if defined(_WIN32)
#  include <process.h> // getpid
#else
#  include <sys/stat.h>
#  include <unistd.h> // getpid, access
#endif

namespace tsurfaces
{

/** What `path` names when it is an existing file that is neither a regular file nor a directory: "named pipe",
 * "socket" or "device" (/dev/null, /dev/stdout); empty otherwise. */
inline std::string
SpecialFileKind(const std::string & path)
{
#if defined(_WIN32)
  (void)path;
  return {};
#else
  struct stat status
  {};
  if (::stat(path.c_str(), &status) != 0 || S_ISREG(status.st_mode) || S_ISDIR(status.st_mode))
  {
    return {};
  }
  return S_ISFIFO(status.st_mode) ? "named pipe" : S_ISSOCK(status.st_mode) ? "socket" : "device";
#endif
}

/** Whether `path` names a device, a pipe or a socket (SpecialFileKind). A rename would replace it by a regular
 * file, so outputs are written into it. */
inline bool
IsSpecialFile(const std::string & path)
{
  return !SpecialFileKind(path).empty();
}

/** Fails, before the run, for an output that names a directory or lies in a folder that does not exist or cannot
 * be written: else the run would fail only after its work. `outputs` are (flag, path); empty paths are outputs not
 * asked for. */
inline void
CheckOutputFolders(const std::vector<std::pair<std::string, std::string>> & outputs)
{
  for (const auto & [flag, path] : outputs)
  {
    if (path.empty() || IsSpecialFile(path))
    {
      continue;
    }
    std::error_code             error;
    const std::filesystem::path file(path);
    const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    std::string                 reason;
    if (std::filesystem::is_directory(file, error))
    {
      reason = "it is a directory";
    }
    else if (!std::filesystem::is_directory(folder, error))
    {
      reason = "the folder " + folder.string() + " does not exist";
    }
#if !defined(_WIN32)
    else if (::access(folder.c_str(), W_OK) != 0)
    {
      reason = "the folder " + folder.string() + " is not writable";
    }
#endif
    if (!reason.empty())
    {
      throw std::runtime_error("cannot write " + path + " (" + flag + "): " + reason);
    }
  }
}

/** Output files are written under a temporary name and renamed into place only when every output
 * succeeded, so a failed run leaves no partial file and no output at all; an interrupted one leaves none of them
 * (TSurfacesInterruptCleanup.h). A device, pipe or socket (IsSpecialFile) is written directly. */
class PendingFiles
{
public:
  PendingFiles() = default;
  PendingFiles(const PendingFiles &) = delete;
  PendingFiles &
  operator=(const PendingFiles &) = delete;
  ~PendingFiles()
  {
    for (const auto & file : m_Files)
    {
      InterruptCleanup::Forget(file.slot);
      std::remove(file.temporary.c_str());
    }
  }

  /** A temporary path in the destination's folder that keeps its extension (writers go by extension); a special
   * file itself. */
  std::string
  Reserve(const std::string & destination)
  {
    if (IsSpecialFile(destination))
    {
      return destination;
    }
    const auto  slash = destination.find_last_of('/');
    std::string folder = slash == std::string::npos ? std::string() : destination.substr(0, slash + 1);
    std::string name = slash == std::string::npos ? destination : destination.substr(slash + 1);
    std::string temporary = folder + ".tsurfaces-" + std::to_string(getpid()) + "-" + name;
    m_Files.push_back({ temporary, destination, InterruptCleanup::Add(temporary) });
    return temporary;
  }

  /** Renames every temporary file into place. Until the last is, a signal removes those already renamed too, and
   * so does a rename that fails. */
  void
  Commit()
  {
    for (std::size_t i = 0; i < m_Files.size(); ++i)
    {
      if (std::rename(m_Files[i].temporary.c_str(), m_Files[i].destination.c_str()) != 0)
      {
        const std::string failed = m_Files[i].destination;
        for (std::size_t placed = 0; placed < i; ++placed)
        {
          InterruptCleanup::Forget(m_Files[placed].slot);
          std::remove(m_Files[placed].destination.c_str());
        }
        m_Files.erase(m_Files.begin(), m_Files.begin() + static_cast<std::ptrdiff_t>(i));
        throw std::runtime_error("cannot write " + failed);
      }
      InterruptCleanup::Move(m_Files[i].slot, m_Files[i].destination);
    }
    for (const auto & file : m_Files)
    {
      InterruptCleanup::Forget(file.slot);
    }
    m_Files.clear();
  }

private:
  struct File
  {
    std::string temporary;
    std::string destination;
    std::size_t slot;
  };
  std::vector<File> m_Files;
};

} // namespace tsurfaces

#endif
