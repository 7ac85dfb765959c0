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
#ifndef TSurfacesVtkModule_h
#define TSurfacesVtkModule_h

// The tool's side of its VTK module (TSurfacesVtkModuleInterface.h): finding and loading it when a run needs VTK, and
// handing it meshes and images as flat arrays. Built with the module when CMake found VTK (TSurfaces_HAS_VTK).

#include "TSurfacesImageViews.h"
#include "TSurfacesIsolatedReading.h"
#include "TSurfacesLoadableModule.h"
#include "TSurfacesOutputs.h"
#include "TSurfacesVtkModuleInterface.h"

#include <array>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace tsurfaces
{

/** Whether the tool was built with its VTK module. */
constexpr bool
BuiltWithVtk()
{
#if defined(TSurfaces_HAS_VTK)
  return true;
#else
  return false;
#endif
}

/** Whether the rendering has a display to open (VTK's X window); Xvfb provides one on a machine without a screen. */
inline bool
RenderingDisplayAvailable()
{
  const char * display = std::getenv("DISPLAY");
  return display != nullptr && *display != '\0';
}

/** The extensions VTK's writers take (with the module). */
inline bool
IsVtkMeshExtension(const std::string & extension)
{
  return extension == ".vtp" || extension == ".stl" || extension == ".ply";
}

/** The module's functions, loaded once. */
struct VtkModule
{
  TSurfacesVtkWriteMesh  writeMesh{ nullptr };
  TSurfacesVtkRender     render{ nullptr };
  TSurfacesVtkVersion    version{ nullptr };
  TSurfacesVtkReadPoints readPoints{ nullptr };
};

/** The loaded module; a failure naming where it was looked for when it cannot be loaded (or the tool was built without
 * VTK). */
inline const VtkModule &
LoadVtkModule()
{
  static const VtkModule module = []() -> VtkModule {
#if defined(TSurfaces_HAS_VTK)
    const auto addresses =
      OpenModule(ModuleCandidates(TSURFACES_VTK_MODULE_FILE, TSURFACES_VTK_MODULE_INSTALL_DIR),
                 std::array<const char *, 4>{
                   TSURFACES_VTK_WRITE_MESH, TSURFACES_VTK_RENDER, TSURFACES_VTK_VERSION, TSURFACES_VTK_READ_POINTS },
                 "the tool's VTK module (" TSURFACES_VTK_MODULE_FILE ")");
    VtkModule loaded;
    loaded.writeMesh = reinterpret_cast<TSurfacesVtkWriteMesh>(addresses[0]);
    loaded.render = reinterpret_cast<TSurfacesVtkRender>(addresses[1]);
    loaded.version = reinterpret_cast<TSurfacesVtkVersion>(addresses[2]);
    loaded.readPoints = reinterpret_cast<TSurfacesVtkReadPoints>(addresses[3]);
    return loaded;
#else
    throw std::runtime_error(
      "this needs the tool built with VTK (configure with VTK found, e.g. Debian's libvtk9-dev)");
#endif
  }();
  return module;
}

/** ", VTK x.y.z" when the module loads, ", VTK module missing" when the tool was built with it and it does not,
 * nothing without VTK. */
inline std::string
VtkVersionText()
{
  if (!BuiltWithVtk())
  {
    return {};
  }
  try
  {
    return std::string(", VTK ") + LoadVtkModule().version();
  }
  catch (const std::exception &)
  {
    return ", VTK module missing";
  }
}

/** A mesh's arrays as the module reads them. */
class FlatMesh
{
public:
  explicit FlatMesh(const SurfaceMesh * mesh)
  {
    const MeshItems items(mesh);
    m_Coordinates.reserve(3 * items.NumberOfPoints());
    for (std::size_t i = 0; i < items.NumberOfPoints(); ++i)
    {
      const auto & point = items.Point(i);
      m_Coordinates.insert(m_Coordinates.end(), { point[0], point[1], point[2] });
      m_PointModels.push_back(items.PointValue(i));
    }
    m_CellOffsets.push_back(0);
    for (std::size_t c = 0; c < items.NumberOfCells(); ++c)
    {
      const auto & cell = items.Cell(c);
      m_CellPoints.insert(m_CellPoints.end(), cell.PointIdsBegin(), cell.PointIdsEnd());
      m_CellOffsets.push_back(m_CellPoints.size());
      m_CellModels.push_back(items.CellValue(c));
    }
    m_View = { items.NumberOfPoints(), m_Coordinates.data(), m_PointModels.data(), items.NumberOfCells(),
               m_CellOffsets.data(),   m_CellPoints.data(),  m_CellModels.data() };
  }
  FlatMesh(const FlatMesh &) = delete;
  FlatMesh &
  operator=(const FlatMesh &) = delete;

  const TSurfacesFlatMesh *
  View() const
  {
    return &m_View;
  }

private:
  std::vector<double>        m_Coordinates;
  std::vector<double>        m_PointModels;
  std::vector<std::uint64_t> m_CellOffsets;
  std::vector<std::uint64_t> m_CellPoints;
  std::vector<double>        m_CellModels;
  TSurfacesFlatMesh          m_View{};
};

/** Throws the module's message when it reports a failure. */
inline void
CheckVtkResult(int result, const std::array<char, 1024> & error)
{
  if (result != 0)
  {
    throw std::runtime_error(error.data());
  }
}

/** .vtp (binary, compressed), .stl and .ply through VTK's writers, with normals (.vtp's per point and cell, .stl's per
 * facet; VTK 9.1's PLY writer writes none). */
inline void
WriteMeshWithVtk(const SurfaceMesh * mesh, const std::string & extension, const std::string & path)
{
  const VtkModule &      module = LoadVtkModule();
  const FlatMesh         flat(mesh);
  std::array<char, 1024> error{};
  CheckVtkResult(module.writeMesh(flat.View(), extension.c_str(), path.c_str(), error.data(), error.size()), error);
}

/** A rendered picture of a 3D surface over the image's three slices through `centre` (TSurfacesVtkModule.cxx's
 * Render: 1024 × 512, the surface alone and within the slices). */
template <typename TImage>
void
RenderSurfaceWithVtk(const SurfaceMesh *                mesh,
                     const TImage *                     image,
                     const typename TImage::IndexType & centre,
                     const std::string &                path)
{
  static_assert(TImage::ImageDimension == 3, "--render draws 3D surfaces");
  const VtkModule &  module = LoadVtkModule();
  const FlatMesh     flat(mesh);
  const auto         region = image->GetLargestPossibleRegion();
  const auto         range = DisplayRange(image);
  TSurfacesFlatImage view{};
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    view.size[axis] = region.GetSize(axis);
    view.origin[axis] = image->GetOrigin()[axis];
    view.spacing[axis] = image->GetSpacing()[axis];
    view.centre[axis] = centre[axis] - region.GetIndex(axis);
    for (unsigned int column = 0; column < 3; ++column)
    {
      view.direction[3 * axis + column] = image->GetDirection()[axis][column];
    }
  }
  // The region's start index shifts the origin (ITK's physical point of index 0 of the buffer).
  itk::Point<double, 3> first;
  image->TransformIndexToPhysicalPoint(region.GetIndex(), first);
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    view.origin[axis] = first[axis];
  }
  // The module takes floats: an image of another pixel type is copied as floats for the picture.
  std::vector<float> floats;
  if constexpr (std::is_same<typename TImage::PixelType, float>::value)
  {
    view.pixels = image->GetBufferPointer();
  }
  else
  {
    const auto * pixels = image->GetBufferPointer();
    floats.assign(pixels, pixels + region.GetNumberOfPixels());
    view.pixels = floats.data();
  }
  view.greyLow = range.first;
  view.greyHigh = range.second;
  std::array<char, 1024> error{};
  CheckVtkResult(module.render(flat.View(), &view, path.c_str(), 1024, error.data(), error.size()), error);
}

/** The points of a .vtp file of any encoding, read by VTK's reader in a child process (TSurfacesIsolatedReading.h),
 * so that a file that crashes VTK ends only the child. */
inline std::vector<std::array<double, 3>>
ReadVtpPointsWithVtk(const std::string & path)
{
  using Points = std::vector<std::array<double, 3>>;
  return RunInChildProcess(
    path,
    [&path] {
      const VtkModule &      module = LoadVtkModule();
      double *               coordinates = nullptr;
      std::size_t            count = 0;
      std::array<char, 1024> error{};
      CheckVtkResult(module.readPoints(path.c_str(), &coordinates, &count, error.data(), error.size()), error);
      Points points(count);
      if (count > 0)
      {
        std::memcpy(points.data(), coordinates, sizeof(double) * 3 * count);
      }
      std::free(coordinates);
      return points;
    },
    [](PipeWriter & writer, const Points & points) {
      writer.Write(points.size());
      writer.WriteBytes(points.data(), sizeof(double) * 3 * points.size());
    },
    [](PipeReader & reader) {
      Points points(reader.Read<std::size_t>());
      reader.ReadBytes(points.data(), sizeof(double) * 3 * points.size());
      return points;
    });
}

} // namespace tsurfaces

#endif
