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
#ifndef TSurfacesMeshFiles_h
#define TSurfacesMeshFiles_h

// The mesh file of `segment` and `approximate`, chosen by its extension.

#include "TSurfacesOutputs.h"
#include "TSurfacesVtkModule.h"

#include "itkMeshFileWriter.h"

#include <stdexcept>
#include <string>

namespace tsurfaces
{

/** Refuses, with the line WriteMesh would end with, a mesh file whose extension the tool cannot write for a surface
 * (3D) or planar contours (2D): checked before the run as well, so that a wrong extension does not cost a
 * segmentation. */
inline void
CheckMeshExtension(const std::string & destination, bool contours)
{
  const std::string extension = LowerCaseExtension(destination);
  if (BuiltWithVtk() && IsVtkMeshExtension(extension))
  {
    return;
  }
  if (extension == ".ply")
  {
    throw std::runtime_error("writing .ply needs the tool built with VTK; use .vtk, .vtp, .stl, .obj or .off");
  }
  if (extension == ".stl" && contours)
  {
    throw std::runtime_error("2D contours cannot be written as .stl; use .vtk or .vtp");
  }
  const bool ownWriter = extension == ".stl" || extension == ".vtp" || extension == ".vtk";
  if (!ownWriter && (contours || (extension != ".obj" && extension != ".off" && extension != ".gii")))
  {
    throw std::runtime_error("cannot write a " + std::string(contours ? "contour" : "surface") + " mesh as '" +
                             extension + "'; use " + (contours ? ".vtk or .vtp" : ".vtk, .vtp, .stl, .obj, .off"));
  }
}

/** Writes a surface (3D) or planar-contour (2D, z = 0) mesh by the extension of `destination`: with VTK, .vtp, .stl and
 * .ply through VTK's writers (the tool's VTK module, TSurfacesVtkModule.h); .vtk, and without VTK .vtp and .stl, by
 * the tool's own writers (ASCII .vtp); .obj, .off and .gii through ITK's mesh IO. */
inline void
WriteMesh(const SurfaceMesh * mesh, bool contours, const std::string & destination, const std::string & path)
{
  CheckMeshExtension(destination, contours);
  const std::string extension = LowerCaseExtension(destination);
  if (BuiltWithVtk() && IsVtkMeshExtension(extension))
  {
    WriteMeshWithVtk(mesh, extension, path);
  }
  else if (extension == ".stl")
  {
    WriteStl(mesh, path);
  }
  else if (extension == ".vtp")
  {
    WriteVtp(mesh, path);
  }
  else if (extension == ".vtk")
  {
    WriteVtkLegacy(mesh, path);
  }
  else
  {
    auto writer = itk::MeshFileWriter<SurfaceMesh>::New();
    writer->SetInput(mesh);
    writer->SetFileName(path);
    writer->Update();
  }
}

} // namespace tsurfaces

#endif
