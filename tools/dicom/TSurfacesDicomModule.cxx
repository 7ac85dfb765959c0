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

// The programs' DICOM module (TSurfacesDicomModuleInterface.h): GDCM's image IO and series helper, loaded only
// when an input or output is DICOM.

#include "TSurfacesDicomModuleInterface.h"

#include "itkGDCMImageIO.h"
#include "itkGDCMImageIOFactory.h"
#include "itkGDCMSeriesFileNames.h"

#include <algorithm>
#include <cstring>
#include <exception>

namespace
{
void
CopyMessage(const char * message, char * error, std::size_t errorSize)
{
  if (error == nullptr || errorSize == 0)
  {
    return;
  }
  const std::size_t length = std::min(std::strlen(message), errorSize - 1);
  std::memcpy(error, message, length);
  error[length] = '\0';
}
} // namespace

extern "C"
{
  __attribute__((visibility("default"))) void
  tsurfaces_dicom_register_image_io()
  {
    static const bool registered = [] {
      itk::GDCMImageIOFactory::RegisterOneFactory();
      return true;
    }();
    (void)registered;
  }

  __attribute__((visibility("default"))) itk::ImageIOBase *
  tsurfaces_dicom_new_image_io()
  {
    itk::GDCMImageIO::Pointer io = itk::GDCMImageIO::New();
    io->Register(); // the reference handed to the caller
    return io.GetPointer();
  }

  __attribute__((visibility("default"))) int
  tsurfaces_dicom_list_series(const char *               directory,
                              TSurfacesDicomSeriesList * series,
                              char *                     error,
                              std::size_t                errorSize)
  {
    try
    {
      auto names = itk::GDCMSeriesFileNames::New();
      // The plain SeriesInstanceUID names a series, as Slicer and the DICOM tags show it.
      names->SetUseSeriesDetails(false);
      names->SetGlobalWarningDisplay(false);
      names->SetDirectory(directory);
      series->clear();
      for (const std::string & uid : names->GetSeriesUIDs())
      {
        series->emplace_back(uid, names->GetFileNames(uid));
      }
      return 0;
    }
    catch (const std::exception & failure)
    {
      CopyMessage(failure.what(), error, errorSize);
      return 1;
    }
  }
}
