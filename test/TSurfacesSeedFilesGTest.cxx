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

// The tool's --seeds files (tools/common/TSurfacesSeedFiles.h): Slicer markups in RAS and LPS, fiducial CSV, text.

#include "TSurfacesSeedFiles.h"

#include "gtest/gtest.h"

#include <cstdio>
#include <fstream>
#include <string>

namespace
{
/** Writes `text` to a file of the test's temporary folder named `name`; returns its path. */
std::string
WriteFile(const std::string & name, const std::string & text)
{
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream     file(path, std::ios::binary);
  file << text;
  return path;
}

std::string
Markups(const std::string & system, const std::string & positions)
{
  return "{ \"@schema\": \"markups-schema-v1.0.3.json#\", \"markups\": [ { \"type\": \"Fiducial\", "
         "\"coordinateSystem\": \"" +
         system + "\", \"controlPoints\": [" + positions + "] } ] }";
}

using Points = std::vector<std::vector<double>>;
} // namespace

TEST(TSurfacesSeedFiles, MarkupsInRasAndInLpsGiveTheSameLpsPoints)
{
  const auto ras = tsurfaces::ReadSeedFile(
    WriteFile("ras.mrk.json",
              Markups("RAS",
                      "{ \"id\": \"1\", \"label\": \"a \\\"b\\\"\", \"position\": [-10.5, 20.0, 3.25] },"
                      "{ \"position\": [1e1, -2E0, 0] }")));
  const auto lps = tsurfaces::ReadSeedFile(
    WriteFile("lps.mrk.json", Markups("LPS", "{ \"position\": [10.5, -20.0, 3.25] }, { \"position\": [-10, 2, 0] }")));
  const Points expected{ { 10.5, -20.0, 3.25 }, { -10.0, 2.0, 0.0 } };
  EXPECT_EQ(ras, expected);
  EXPECT_EQ(lps, expected);
}

TEST(TSurfacesSeedFiles, FiducialCsvHonoursItsCoordinateSystemAndColumns)
{
  const std::string header = "# Markups fiducial file version = 4.10\n";
  const std::string columns = "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n";
  const auto        ras = tsurfaces::ReadSeedFile(WriteFile("ras.fcsv",
                                                     header + "# CoordinateSystem = 0\n" + columns +
                                                       "vtkMRMLMarkupsFiducialNode_0,-1,2,3,0,0,0,1,1,1,0,F-1,,\r\n"));
  const auto        lps = tsurfaces::ReadSeedFile(
    WriteFile("lps.fcsv", header + "# CoordinateSystem = LPS\n" + columns + "n0,1,-2,3,0,0,0,1,1,1,0,F-1,,\n"));
  EXPECT_EQ(ras, (Points{ { 1.0, -2.0, 3.0 } }));
  EXPECT_EQ(lps, (Points{ { 1.0, -2.0, 3.0 } }));
}

TEST(TSurfacesSeedFiles, PlainTextIsLpsWithCommasOrSpaces)
{
  const auto points = tsurfaces::ReadSeedFile(WriteFile("seeds.txt", "# x y z\n1,2,3\n\n4 5\n 6\t7  8 \n"));
  EXPECT_EQ(points, (Points{ { 1.0, 2.0, 3.0 }, { 4.0, 5.0 }, { 6.0, 7.0, 8.0 } }));
}

TEST(TSurfacesSeedFiles, BadFilesGiveOneClearError)
{
  const std::vector<std::pair<std::string, std::string>> bad{
    { "truncated.mrk.json", "{\"markups\": [ {\"controlPoints\": [ {\"position\": [1, 2" },
    { "nomarkups.mrk.json", "{\"points\": []}" },
    { "twonumbers.mrk.json", Markups("LPS", "{ \"position\": [1, 2] }") },
    { "othersystem.mrk.json", Markups("XYZ", "{ \"position\": [1, 2, 3] }") },
    { "empty.mrk.json", Markups("LPS", "") },
    { "deep.mrk.json", std::string(100, '[') },
    { "word.txt", "1,two\n" },
    { "four.txt", "1 2 3 4\n" },
    { "empty.txt", "# nothing\n" },
    { "short.fcsv", "# columns = id,x,y,z\nn0,1,2\n" },
  };
  for (const auto & [name, text] : bad)
  {
    try
    {
      tsurfaces::ReadSeedFile(WriteFile(name, text));
      ADD_FAILURE() << name << " was read";
    }
    catch (const std::runtime_error & error)
    {
      const std::string message = error.what();
      EXPECT_NE(message.find(name), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  EXPECT_THROW(tsurfaces::ReadSeedFile(testing::TempDir() + "/no-such-file.mrk.json"), std::runtime_error);
}
