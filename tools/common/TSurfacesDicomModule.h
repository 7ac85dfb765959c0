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
#ifndef TSurfacesDicomModule_h
#define TSurfacesDicomModule_h

// The programs' side of their DICOM module (TSurfacesDicomModuleInterface.h): GDCM's image IO and series helper,
// loaded the first time a run reads or writes DICOM.

#include "TSurfacesDicomModuleInterface.h"
#include "TSurfacesInputValidation.h"
#include "TSurfacesLoadableModule.h"

#include "itkImageIOBase.h"
#include "itkImageIOFactory.h"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef TSURFACES_DICOM_MODULE_BUILD_PATH
#  define TSURFACES_DICOM_MODULE_BUILD_PATH ""
#endif

namespace tsurfaces
{

/** The module's functions, loaded once. */
struct DicomModule
{
  TSurfacesDicomRegisterImageIO registerImageIO{ nullptr };
  TSurfacesDicomNewImageIO      newImageIO{ nullptr };
  TSurfacesDicomListSeries      listSeries{ nullptr };
};

/** The loaded module; a failure naming where it was looked for when it cannot be loaded. */
inline const DicomModule &
LoadDicomModule()
{
  static const DicomModule module = [] {
    const auto addresses =
      OpenModule(ModuleCandidates(
                   TSURFACES_DICOM_MODULE_FILE, TSURFACES_DICOM_MODULE_INSTALL_DIR, TSURFACES_DICOM_MODULE_BUILD_PATH),
                 std::array<const char *, 3>{
                   TSURFACES_DICOM_REGISTER_IMAGE_IO, TSURFACES_DICOM_NEW_IMAGE_IO, TSURFACES_DICOM_LIST_SERIES },
                 "the DICOM module (" TSURFACES_DICOM_MODULE_FILE ")");
    DicomModule loaded;
    loaded.registerImageIO = reinterpret_cast<TSurfacesDicomRegisterImageIO>(addresses[0]);
    loaded.newImageIO = reinterpret_cast<TSurfacesDicomNewImageIO>(addresses[1]);
    loaded.listSeries = reinterpret_cast<TSurfacesDicomListSeries>(addresses[2]);
    return loaded;
  }();
  return module;
}

/** A new GDCM image IO. */
inline itk::ImageIOBase::Pointer
NewDicomImageIO()
{
  itk::ImageIOBase *        created = LoadDicomModule().newImageIO();
  itk::ImageIOBase::Pointer io = created;
  created->UnRegister(); // the module's reference, now held by `io`
  return io;
}

/** The DICOM series of `directory` (none when it holds no DICOM series). */
inline TSurfacesDicomSeriesList
DicomSeriesOf(const std::string & directory)
{
  TSurfacesDicomSeriesList series;
  std::array<char, 1024>   error{};
  if (LoadDicomModule().listSeries(directory.c_str(), &series, error.data(), error.size()) != 0)
  {
    throw std::runtime_error("cannot read the DICOM series of " + directory + ": " + error.data());
  }
  return series;
}

/** Whether a file's first bytes carry the DICOM Part 10 mark ("DICM" after the 128-byte preamble). */
inline bool
HasDicomMark(const std::vector<unsigned char> & bytes)
{
  return bytes.size() >= 132 && std::string(bytes.begin() + 128, bytes.begin() + 132) == "DICM";
}

/** Makes `path` readable (or writable) through ITK's image IO factories when none of the formats the program
 * registered at start takes it: GDCM's IO is then registered from the DICOM module. When the module cannot be
 * loaded, a DICOM file to read is refused with the module's error; otherwise ITK's own error follows. */
inline void
RegisterDicomImageIOWhenNeeded(const std::string & path, itk::ImageIOFactory::IOFileModeEnum mode)
{
  if (itk::ImageIOFactory::CreateImageIO(path.c_str(), mode))
  {
    return;
  }
  try
  {
    LoadDicomModule().registerImageIO();
  }
  catch (const std::runtime_error & failure)
  {
    // Without the module a file that is not DICOM gets ITK's own error; a DICOM file gets the module's.
    if (mode == itk::ImageIOFactory::IOFileModeEnum::ReadMode && HasDicomMark(ReadFileBytes(path, 132)))
    {
      throw std::runtime_error("cannot read the DICOM file " + path + ": " + failure.what());
    }
  }
}

} // namespace tsurfaces

#endif
