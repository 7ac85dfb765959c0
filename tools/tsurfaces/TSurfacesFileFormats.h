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
#ifndef TSurfacesFileFormats_h
#define TSurfacesFileFormats_h

// The file formats the tool reads and writes, registered with ITK's IO factories at start. ITK's generated
// registration (ITK_IO_FACTORY_REGISTER_MANAGER) would also register GDCM's image IO and so link GDCM, whose
// dictionaries cost every run about 30 ms; the tool registers the same formats in the same order without it, and
// DICOM comes from the DICOM module when a run needs it (TSurfacesDicomModule.h).

#include "itkBMPImageIOFactory.h"
#include "itkGiftiMeshIOFactory.h"
#include "itkJPEGImageIOFactory.h"
#include "itkMetaImageIOFactory.h"
#include "itkNiftiImageIOFactory.h"
#include "itkNrrdImageIOFactory.h"
#include "itkOBJMeshIOFactory.h"
#include "itkOFFMeshIOFactory.h"
#include "itkPNGImageIOFactory.h"
#include "itkTIFFImageIOFactory.h"
#include "itkVTKPolyDataMeshIOFactory.h"

namespace tsurfaces
{

/** Registers the image and mesh file formats with ITK's IO factories (once). */
inline void
RegisterFileFormats()
{
  static const bool registered = [] {
    itk::BMPImageIOFactory::RegisterOneFactory();
    itk::JPEGImageIOFactory::RegisterOneFactory();
    itk::MetaImageIOFactory::RegisterOneFactory();
    itk::NiftiImageIOFactory::RegisterOneFactory();
    itk::NrrdImageIOFactory::RegisterOneFactory();
    itk::PNGImageIOFactory::RegisterOneFactory();
    itk::TIFFImageIOFactory::RegisterOneFactory();
    itk::GiftiMeshIOFactory::RegisterOneFactory();
    itk::OBJMeshIOFactory::RegisterOneFactory();
    itk::OFFMeshIOFactory::RegisterOneFactory();
    itk::VTKPolyDataMeshIOFactory::RegisterOneFactory();
    return true;
  }();
  (void)registered;
}

} // namespace tsurfaces

#endif
