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

// libFuzzer target for the tool's command-line parsers (issue 20): the input, split at line breaks, is the
// argument list after `tsurfaces`; it goes to the parser of its command (segment, cells or approximate) and each
// argument also to the number, point and memory-size readers. Every malformed line must be a UsageError.

#include "TSurfacesApproximateCommand.h"
#include "TSurfacesCellsCommand.h"
#include "TSurfacesCommandLine.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace
{

std::vector<std::string>
Arguments(const std::uint8_t * data, std::size_t size)
{
  std::vector<std::string> arguments{ "tsurfaces" };
  std::string              current;
  for (std::size_t i = 0; i < size; ++i)
  {
    if (data[i] == '\n')
    {
      arguments.push_back(current);
      current.clear();
    }
    else
    {
      current += static_cast<char>(data[i]);
    }
  }
  arguments.push_back(current);
  return arguments;
}

template <typename TParse>
void
ParseRefusingOnlyWithUsageErrors(TParse parse)
{
  try
  {
    parse();
  }
  catch (const tsurfaces::UsageError &)
  {}
}

} // namespace

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  std::vector<std::string> arguments = Arguments(data, size);
  std::vector<char *>      argv;
  for (auto & argument : arguments)
  {
    argv.push_back(argument.data());
  }
  argv.push_back(nullptr);
  const int argc = static_cast<int>(arguments.size());
  if (arguments.size() > 1 && arguments[1] == "cells")
  {
    ParseRefusingOnlyWithUsageErrors([&] { tsurfaces::ParseCellsCommand(argc, argv.data()); });
  }
  else if (arguments.size() > 1 && arguments[1] == "approximate")
  {
    ParseRefusingOnlyWithUsageErrors([&] { tsurfaces::ParseApproximateCommand(argc, argv.data()); });
  }
  else
  {
    ParseRefusingOnlyWithUsageErrors([&] { tsurfaces::ParseCommandLine(argc, argv.data()); });
  }
  for (std::size_t a = 1; a < arguments.size(); ++a)
  {
    ParseRefusingOnlyWithUsageErrors([&] { tsurfaces::ParseNumber("--number", arguments[a]); });
    ParseRefusingOnlyWithUsageErrors([&] { tsurfaces::ParsePoint(arguments[a]); });
    ParseRefusingOnlyWithUsageErrors([&] { tsurfaces::ParseMemoryLimit(arguments[a]); });
  }
  return 0;
}
