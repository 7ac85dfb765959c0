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
#ifndef TSurfacesDicomModuleInterface_h
#define TSurfacesDicomModuleInterface_h

// The boundary between the programs and their DICOM module (tsurfaces-dicom, tools/dicom/). GDCM's libraries cost
// every process that links them about 30 ms (its data dictionaries are built at start and torn down at exit: a
// 2D slice's whole run took 100 ms, of which 6 ms segmentation), so the programs load them only for a DICOM input
// or output. ITK's types cross the boundary: both sides link the same ITK libraries.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace itk
{
class ImageIOBase;
}

/** The DICOM series of a directory: each series' SeriesInstanceUID with its files, sorted along the slices' normal. */
using TSurfacesDicomSeriesList = std::vector<std::pair<std::string, std::vector<std::string>>>;

extern "C"
{
  /** Registers GDCM's image IO with ITK's image IO factories (once; later calls do nothing): a single DICOM file is
   * then read and written through ITK's file reader and writer. */
  using TSurfacesDicomRegisterImageIO = void (*)();
  /** A new GDCM image IO; the caller takes over the one reference it holds. */
  using TSurfacesDicomNewImageIO = itk::ImageIOBase * (*)();
  /** The DICOM series of `directory` into `*series`, as ITK's GDCM series helper finds them; 0 on success, else the
   * reason in `error`. */
  using TSurfacesDicomListSeries = int (*)(const char *               directory,
                                           TSurfacesDicomSeriesList * series,
                                           char *                     error,
                                           std::size_t                errorSize);
}

/** The names the module exports. */
#define TSURFACES_DICOM_REGISTER_IMAGE_IO "tsurfaces_dicom_register_image_io"
#define TSURFACES_DICOM_NEW_IMAGE_IO "tsurfaces_dicom_new_image_io"
#define TSURFACES_DICOM_LIST_SERIES "tsurfaces_dicom_list_series"

#endif
