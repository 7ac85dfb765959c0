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
#ifndef TSurfacesProgram_h
#define TSurfacesProgram_h

// What the command-line programs (the tool and the benchmark programs) share: the usage error, the mapping
// of errors to one line on stderr and an exit code (docs/command-line.md: 2 for usage, 1 for failures), and the
// shape of an input image read from its header.

#include "TSurfacesLibraryMessages.h"

#include "itkImageIOFactory.h"
#include "itkMacro.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tsurfaces
{

/** A malformed command line: exit code 2. */
struct UsageError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/** The finite number `text` spells, else a usage error naming `what`. */
inline double
ParseFiniteNumber(const std::string & text, const std::string & what)
{
  char *       end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0' || !std::isfinite(value))
  {
    throw UsageError(what + ": not a number: \"" + text + "\"");
  }
  return value;
}

/** Reads the command line of a program that writes into a folder, `PROGRAM OUTPUT_DIR [--NAME VALUE]...`:
 * `-h` or `--help` prints `usage` and exits with 0, and each option goes to `applyOption(name, value)`.
 * Returns OUTPUT_DIR; a second folder, an option without a value or no folder is a usage error. */
template <typename TApplyOption>
std::string
ParseOutputDirectoryAndOptions(int argc, char * argv[], const char * usage, TApplyOption applyOption)
{
  std::string outputDirectory;
  for (int i = 1; i < argc; ++i)
  {
    const std::string word = argv[i];
    if (word == "-h" || word == "--help")
    {
      std::cout << usage;
      std::exit(EXIT_SUCCESS);
    }
    if (word.compare(0, 2, "--") != 0)
    {
      if (!outputDirectory.empty())
      {
        throw UsageError("only one OUTPUT_DIR, got \"" + word + "\" too");
      }
      outputDirectory = word;
      continue;
    }
    if (i + 1 >= argc)
    {
      throw UsageError(word + " needs a value");
    }
    applyOption(word, std::string(argv[++i]));
  }
  if (outputDirectory.empty())
  {
    throw UsageError("missing OUTPUT_DIR");
  }
  return outputDirectory;
}

/** `message` on one line: line breaks (ITK's descriptions have them, "... for reading.\nReason: ...") become
 * spaces, and trailing white space goes. */
inline std::string
OneLine(std::string message)
{
  for (char & c : message)
  {
    if (c == '\n' || c == '\r')
    {
      c = ' ';
    }
  }
  while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back())) != 0)
  {
    message.pop_back();
  }
  return message;
}

/** An ITK exception's description without itkExceptionMacro's "ITK ERROR: Class(0x...): " prefix: the user
 * reads what went wrong, not an address. */
inline std::string
WithoutItkPrefix(const std::string & description)
{
  const std::string prefix = "ITK ERROR: ";
  if (description.rfind(prefix, 0) == 0)
  {
    const auto end = description.find("): ", prefix.size());
    if (end != std::string::npos)
    {
      return description.substr(end + 3);
    }
  }
  return description;
}

/** Runs `body` (which returns the exit code) and turns an escaping error into "NAME: message" on stderr: a
 * usage error (followed by `usage`, when given) exits with 2, any other error with 1. */
template <typename TBody>
int
RunReportingErrors(const std::string & name, const std::string & usage, TBody body)
{
  try
  {
    const int code = body();
    // What the readers said on a run that succeeded: one note instead of their own lines.
    for (const auto & words : LibraryMessages())
    {
      std::cerr << name << ": note: " << OneLine(words.Text()) << std::endl;
    }
    return code;
  }
  catch (const UsageError & error)
  {
    std::cerr << name << ": " << OneLine(error.what()) << "\n" << usage;
    return 2;
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << name << ": " << OneLine(WithLibraryContext(WithoutItkPrefix(error.GetDescription()))) << std::endl;
    return 1;
  }
  catch (const std::exception & error)
  {
    std::cerr << name << ": " << OneLine(WithLibraryContext(error.what())) << std::endl;
    return 1;
  }
}

/** Whether `path` is a directory (an input that is one is read as a DICOM series). */
inline bool
IsSeriesDirectory(const std::string & path)
{
  std::error_code error;
  return std::filesystem::is_directory(path, error);
}

/** What a program needs to know of an image before reading it. */
struct ImageShape
{
  unsigned int dimension{ 0 };
  std::size_t  pixels{ 0 };
  /** Pixels and spacing along each of the `dimension` axes. */
  std::vector<std::size_t> size;
  std::vector<double>      spacing;
  /** The scalar pixel type a file holds, unscaled; UNKNOWNCOMPONENTTYPE for several components or a DICOM series
   * (read as floats). */
  itk::IOComponentEnum pixelType{ itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE };

  /** The smallest positive spacing; 0 without one. */
  double
  SmallestSpacing() const
  {
    double smallest = 0.0;
    for (const double s : spacing)
    {
      smallest = smallest > 0.0 ? std::min(smallest, s) : s;
    }
    return smallest;
  }

  /** The vertices of a simplicial grid of cell `cellSize` (the smallest spacing when 0) over the image. */
  double
  GridVertices(double cellSize) const
  {
    const double cell = cellSize > 0.0 ? cellSize : SmallestSpacing();
    double       vertices = 1.0;
    for (unsigned int axis = 0; axis < dimension && cell > 0.0; ++axis)
    {
      vertices *= std::ceil(static_cast<double>(size[axis]) * spacing[axis] / cell) + 1.0;
    }
    return vertices;
  }
};

inline ImageShape
ImageShapeOf(const std::string & path)
{
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    std::ifstream probe(path);
    throw std::runtime_error(probe ? "cannot read " + path + ": not an image format ITK knows"
                                   : "cannot open " + path + ": no such readable file");
  }
  io->SetFileName(path);
  io->ReadImageInformation();
  ImageShape shape;
  shape.dimension = io->GetNumberOfDimensions();
  shape.pixels = 1;
  for (unsigned int axis = 0; axis < shape.dimension; ++axis)
  {
    shape.pixels *= io->GetDimensions(axis);
  }
  // Trailing axes of length 1 (a 2D slice stored as 3D) do not count.
  while (shape.dimension > 2 && io->GetDimensions(shape.dimension - 1) == 1)
  {
    --shape.dimension;
  }
  for (unsigned int axis = 0; axis < shape.dimension; ++axis)
  {
    shape.size.push_back(io->GetDimensions(axis));
    shape.spacing.push_back(std::abs(io->GetSpacing(axis)));
  }
  // ITK's NIfTI reader reports a file whose scl_slope and scl_inter rescale it as floats.
  if (io->GetNumberOfComponents() == 1)
  {
    shape.pixelType = io->GetComponentType();
  }
  return shape;
}

} // namespace tsurfaces

#endif
