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
#ifndef TSurfacesLoadableModule_h
#define TSurfacesLoadableModule_h

// Finding and opening the programs' shared modules (the tool's VTK module, the DICOM module): libraries that are
// expensive to start, loaded only by the runs that need them.

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <dlfcn.h>
#include <unistd.h>

namespace tsurfaces
{

/** Where the module file `file` may be: beside the running program (the tool in the build tree), in the install's
 * `libraryFolder` beside its bin folder, then at `buildPath` (where the build put it: the tests' programs live in
 * other folders of the build tree). */
inline std::vector<std::string>
ModuleCandidates(const std::string & file, const std::string & libraryFolder, const std::string & buildPath = {})
{
  std::vector<std::string> candidates;
  std::array<char, 4096>   executable{};
  const ssize_t            length = readlink("/proc/self/exe", executable.data(), executable.size() - 1);
  if (length > 0)
  {
    std::string folder(executable.data(), static_cast<std::size_t>(length));
    folder = folder.substr(0, folder.find_last_of('/'));
    candidates.push_back(folder + "/" + file);
    candidates.push_back(folder + "/../" + libraryFolder + "/" + file);
  }
  if (!buildPath.empty())
  {
    candidates.push_back(buildPath);
  }
  return candidates;
}

/** Opens the first of `candidates` that loads and exports every one of `names`, and returns their addresses in the
 * order of `names`; the module stays loaded for the rest of the process. Throws, naming `what` and every candidate's
 * reason, when none does. */
template <std::size_t VCount>
std::array<void *, VCount>
OpenModule(const std::vector<std::string> &         candidates,
           const std::array<const char *, VCount> & names,
           const std::string &                      what)
{
  std::string reasons;
  for (const auto & candidate : candidates)
  {
    void * handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr)
    {
      reasons += std::string(reasons.empty() ? "" : "; ") + dlerror();
      continue;
    }
    std::array<void *, VCount> addresses{};
    bool                       complete = true;
    for (std::size_t i = 0; i < VCount; ++i)
    {
      addresses[i] = dlsym(handle, names[i]);
      complete = complete && addresses[i] != nullptr;
    }
    if (complete)
    {
      return addresses;
    }
    reasons += (reasons.empty() ? "" : "; ") + candidate + " lacks the module's functions";
    dlclose(handle);
  }
  throw std::runtime_error("cannot load " + what + ": " + reasons);
}

} // namespace tsurfaces

#endif
