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
#ifndef TSurfacesPointFiles_h
#define TSurfacesPointFiles_h

// The point clouds `tsurfaces approximate` reads (../shared/DESIGN.md section 4): text with one point a line
// (`x y` or `x y z`, spaces or commas; .xyz, .txt, .csv or any other name) and the points of VTK polydata (.vtk
// legacy ASCII, .vtp XML with ASCII arrays). The dimension follows from the coordinates: two a line is 2D, three
// is 3D, and VTK points whose z are all equal are 2D.

#include "TSurfacesSeedFiles.h"

#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

namespace tsurfaces
{

struct PointCloudFile
{
  unsigned int                       dimension{ 0 };
  std::vector<std::array<double, 3>> points{};
};

/** A .vtp whose arrays are binary or appended (VTK's own writers'), which this file's reader does not decode; the
 * tool built with VTK reads it with VTK's reader instead (TSurfacesVtkModule.h). */
class BinaryVtpArrays : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/** The cloud of VTK polydata points: 2D when every point has the first one's z (as the tool writes contours). */
inline PointCloudFile
PointCloudOfPolyDataPoints(std::vector<std::array<double, 3>> points)
{
  PointCloudFile cloud;
  cloud.points = std::move(points);
  bool planar = true;
  for (const auto & point : cloud.points)
  {
    planar = planar && point[2] == cloud.points.front()[2];
  }
  cloud.dimension = planar ? 2 : 3;
  return cloud;
}

namespace PointFileDetail
{
inline std::string
LowerCase(std::string text)
{
  for (auto & c : text)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return text;
}

/** Three numbers a point from `text`, `count` points. */
inline std::vector<std::array<double, 3>>
ParseTriples(std::istream & text, std::size_t count, const std::string & path)
{
  std::vector<std::array<double, 3>> points(count);
  for (auto & point : points)
  {
    for (double & coordinate : point)
    {
      std::string word;
      if (!(text >> word))
      {
        throw std::runtime_error("the points file " + path + " ends before its " + std::to_string(count) + " points");
      }
      std::size_t used = 0;
      try
      {
        coordinate = std::stod(word, &used);
      }
      catch (const std::exception &)
      {
        used = 0;
      }
      if (used == 0 || used != word.size() || !std::isfinite(coordinate))
      {
        throw std::runtime_error("the points file " + path + ": '" + word + "' is not a coordinate");
      }
    }
  }
  return points;
}

inline std::vector<std::array<double, 3>>
ReadVtkLegacyPoints(const std::string & path, const std::string & content)
{
  std::istringstream text(content);
  std::string        line;
  for (int header = 0; header < 3 && std::getline(text, line); ++header)
  {
    if (header == 2 && LowerCase(line).find("ascii") == std::string::npos)
    {
      throw std::runtime_error("the points file " + path + " is binary VTK; save it as ASCII");
    }
  }
  std::string word;
  while (text >> word)
  {
    if (LowerCase(word) == "points")
    {
      std::size_t count = 0;
      std::string type;
      if (!(text >> count >> type))
      {
        throw std::runtime_error("the points file " + path + " has a malformed POINTS line");
      }
      return ParseTriples(text, count, path);
    }
  }
  throw std::runtime_error("the points file " + path + " has no POINTS");
}

inline std::vector<std::array<double, 3>>
ReadVtpPoints(const std::string & path, const std::string & content)
{
  const auto points = content.find("<Points");
  const auto array = points == std::string::npos ? std::string::npos : content.find("<DataArray", points);
  const auto close = array == std::string::npos ? std::string::npos : content.find('>', array);
  const auto end = close == std::string::npos ? std::string::npos : content.find("</DataArray>", close);
  const auto piece = content.find("NumberOfPoints=\"");
  const auto format = close == std::string::npos ? std::string::npos : content.find("format=\"", array);
  if (format != std::string::npos && format < close && content.compare(format, 14, "format=\"ascii\"") != 0)
  {
    // VTK's own writers (and the tool's, built with VTK) write binary or appended arrays.
    throw BinaryVtpArrays("the points file " + path +
                          " has binary or appended data arrays; without VTK, approximate reads .vtp files with "
                          "ASCII arrays (or write the points as .vtk, .xyz or .csv)");
  }
  if (end == std::string::npos || piece == std::string::npos)
  {
    throw std::runtime_error("the points file " + path + " has no <Points> data array");
  }
  if (content.substr(array, close - array).find("format=\"ascii\"") == std::string::npos)
  {
    throw std::runtime_error("the points file " + path + " stores its points in binary; save it with ASCII arrays");
  }
  std::size_t count = 0;
  try
  {
    count = std::stoull(content.substr(piece + 16));
  }
  catch (const std::exception &)
  {
    throw std::runtime_error("the points file " + path + " has a malformed NumberOfPoints");
  }
  std::istringstream text(content.substr(close + 1, end - close - 1));
  return ParseTriples(text, count, path);
}
} // namespace PointFileDetail

/** Reads a point cloud; throws std::runtime_error with one line naming the file for anything it cannot read, for
 * lines of different lengths and for a file with no point. */
inline PointCloudFile
ReadPointCloudFile(const std::string & path)
{
  using namespace PointFileDetail;
  std::ifstream file(path, std::ios::binary);
  if (!file)
  {
    throw std::runtime_error("cannot open the points file " + path);
  }
  std::ostringstream buffer;
  buffer << file.rdbuf();
  const std::string content = buffer.str();
  const std::string lower = LowerCase(path);
  PointCloudFile    cloud;
  const bool        vtk = SeedFileDetail::HasSuffix(lower, ".vtk");
  const bool        vtp = SeedFileDetail::HasSuffix(lower, ".vtp");
  if (vtk || vtp)
  {
    cloud = PointCloudOfPolyDataPoints(vtk ? ReadVtkLegacyPoints(path, content) : ReadVtpPoints(path, content));
  }
  else
  {
    for (const auto & point : SeedFileDetail::ReadPointText(path, "points file"))
    {
      if (cloud.dimension == 0)
      {
        cloud.dimension = static_cast<unsigned int>(point.size());
      }
      if (point.size() != cloud.dimension)
      {
        throw std::runtime_error("the points file " + path + " mixes 2D and 3D points");
      }
      cloud.points.push_back({ point[0], point[1], point.size() > 2 ? point[2] : 0.0 });
    }
  }
  if (cloud.points.empty())
  {
    throw std::runtime_error("the points file " + path + " holds no point");
  }
  return cloud;
}

} // namespace tsurfaces

#endif
