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

// The tool's outputs that appear only whole (tools/common/TSurfacesPendingFiles.h): a failed run leaves none of
// them, a special file is written into rather than replaced, and outputs that cannot be written fail before the run.

#include "TSurfacesPendingFiles.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace
{

namespace fs = std::filesystem;

/** A fresh folder of its own for each test. */
fs::path
FreshFolder(const std::string & name)
{
  const fs::path folder = fs::temp_directory_path() / ("tsurfaces-pending-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

void
WriteText(const std::string & path, const std::string & text)
{
  std::ofstream(path) << text;
}

/** The names in `folder`, sorted. */
std::vector<std::string>
NamesIn(const fs::path & folder)
{
  std::vector<std::string> names;
  for (const auto & entry : fs::directory_iterator(folder))
  {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

} // namespace

TEST(TSurfacesPendingFiles, CommitPutsEveryFileInPlace)
{
  const fs::path folder = FreshFolder("commit");
  {
    tsurfaces::PendingFiles pending;
    WriteText(pending.Reserve((folder / "mesh.vtk").string()), "mesh");
    WriteText(pending.Reserve((folder / "report.json").string()), "report");
    EXPECT_EQ(NamesIn(folder).size(), 2u); // the temporaries only
    pending.Commit();
  }
  EXPECT_EQ(NamesIn(folder), (std::vector<std::string>{ "mesh.vtk", "report.json" }));
  fs::remove_all(folder);
}

TEST(TSurfacesPendingFiles, ARunThatFailsBeforeCommittingLeavesNothing)
{
  const fs::path folder = FreshFolder("uncommitted");
  {
    tsurfaces::PendingFiles pending;
    WriteText(pending.Reserve((folder / "mesh.vtk").string()), "mesh");
  }
  EXPECT_TRUE(NamesIn(folder).empty());
  fs::remove_all(folder);
}

TEST(TSurfacesPendingFiles, AFailedRenameTakesBackTheFilesAlreadyInPlace)
{
  const fs::path folder = FreshFolder("rollback");
  const fs::path blocked = folder / "label.nii.gz";
  {
    tsurfaces::PendingFiles pending;
    WriteText(pending.Reserve((folder / "mesh.vtk").string()), "mesh");
    WriteText(pending.Reserve(blocked.string()), "label");
    WriteText(pending.Reserve((folder / "report.json").string()), "report");
    // A directory that is not empty appears where the second output goes: its rename fails.
    fs::create_directories(blocked / "inside");
    try
    {
      pending.Commit();
      ADD_FAILURE() << "Commit over a directory did not fail";
    }
    catch (const std::runtime_error & error)
    {
      EXPECT_NE(std::string(error.what()).find("cannot write " + blocked.string()), std::string::npos);
    }
  }
  // The mesh that was already in place went again, and so did the temporaries; the directory stayed.
  EXPECT_EQ(NamesIn(folder), (std::vector<std::string>{ "label.nii.gz" }));
  EXPECT_TRUE(fs::is_directory(blocked / "inside"));
  fs::remove_all(folder);
}

TEST(TSurfacesPendingFiles, ASpecialFileIsWrittenIntoNotReplaced)
{
  const fs::path    folder = FreshFolder("special");
  const std::string pipe = (folder / "report.fifo").string();
  ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
  {
    tsurfaces::PendingFiles pending;
    EXPECT_EQ(pending.Reserve(pipe), pipe);
    pending.Commit();
  }
  struct stat status
  {};
  ASSERT_EQ(::stat(pipe.c_str(), &status), 0);
  EXPECT_TRUE(S_ISFIFO(status.st_mode));
  EXPECT_TRUE(tsurfaces::IsSpecialFile(pipe));
  EXPECT_TRUE(tsurfaces::IsSpecialFile("/dev/null"));
  EXPECT_FALSE(tsurfaces::IsSpecialFile(folder.string()));
  EXPECT_FALSE(tsurfaces::IsSpecialFile((folder / "absent.vtk").string()));
  fs::remove_all(folder);
}

TEST(TSurfacesPendingFiles, OutputsThatCannotBeWrittenFailBeforeTheRun)
{
  const fs::path folder = FreshFolder("folders");
  auto           failure = [](const std::string & flag, const std::string & path) {
    try
    {
      tsurfaces::CheckOutputFolders({ { "-o", "" }, { flag, path } });
    }
    catch (const std::runtime_error & error)
    {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_EQ(failure("--report", (folder / "report.json").string()), "");
  EXPECT_EQ(failure("--report", "/dev/null"), "");
  EXPECT_EQ(failure("--label", (folder / "missing" / "label.nii.gz").string()),
            "cannot write " + (folder / "missing" / "label.nii.gz").string() + " (--label): the folder " +
              (folder / "missing").string() + " does not exist");
  EXPECT_EQ(failure("--report", folder.string()), "cannot write " + folder.string() + " (--report): it is a directory");
  fs::remove_all(folder);
}
