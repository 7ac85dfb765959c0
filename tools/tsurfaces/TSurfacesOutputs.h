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
#ifndef TSurfacesOutputs_h
#define TSurfacesOutputs_h

// What `tsurfaces segment` writes: meshes by extension, pictures, and files that appear only whole.

#include "itkImage.h"
#include "itkImageFileWriter.h"
#include "itkMesh.h"
#include "itkMeshFileWriter.h"
#include "itkRGBPixel.h"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <string>
#include <type_traits>
#include <vector>
#if defined(_WIN32)
#  include <process.h> // getpid
#else
#  include <unistd.h> // getpid
#endif

namespace tsurfaces
{

/** Output files are written under a temporary name and renamed into place only when every output
 * succeeded, so a failed run leaves no partial file. */
class PendingFiles
{
public:
  PendingFiles() = default;
  PendingFiles(const PendingFiles &) = delete;
  PendingFiles &
  operator=(const PendingFiles &) = delete;
  ~PendingFiles()
  {
    for (const auto & file : m_Files)
    {
      std::remove(file.first.c_str());
    }
  }

  /** A temporary path in the destination's folder that keeps its extension (writers go by extension). */
  std::string
  Reserve(const std::string & destination)
  {
    const auto  slash = destination.find_last_of('/');
    std::string folder = slash == std::string::npos ? std::string() : destination.substr(0, slash + 1);
    std::string name = slash == std::string::npos ? destination : destination.substr(slash + 1);
    std::string temporary = folder + ".tsurfaces-" + std::to_string(getpid()) + "-" + name;
    m_Files.emplace_back(temporary, destination);
    return temporary;
  }

  /** Renames every temporary file into place. */
  void
  Commit()
  {
    for (const auto & file : m_Files)
    {
      if (std::rename(file.first.c_str(), file.second.c_str()) != 0)
      {
        throw std::runtime_error("cannot write " + file.second);
      }
    }
    m_Files.clear();
  }

private:
  std::vector<std::pair<std::string, std::string>> m_Files;
};

inline std::string
LowerCaseExtension(const std::string & path)
{
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos)
  {
    return "";
  }
  std::string extension = path.substr(dot);
  for (auto & c : extension)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return extension;
}

using SurfaceMesh = itk::Mesh<double, 3>;

/** Binary STL of a triangle mesh (normals from the right-hand rule). */
inline void
WriteStl(const SurfaceMesh * mesh, const std::string & path)
{
  std::ofstream out(path, std::ios::binary);
  char          header[80] = "tsurfaces T-surface";
  out.write(header, 80);
  const std::uint32_t count = static_cast<std::uint32_t>(mesh->GetNumberOfCells());
  out.write(reinterpret_cast<const char *>(&count), 4);
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    const auto * ids = it.Value()->GetPointIds();
    const auto   a = mesh->GetPoint(ids[0]), b = mesh->GetPoint(ids[1]), c = mesh->GetPoint(ids[2]);
    auto         normal = itk::CrossProduct(b - a, c - a);
    const double length = normal.GetNorm();
    if (length > 0.0)
    {
      normal /= length;
    }
    float values[12] = { float(normal[0]), float(normal[1]), float(normal[2]) };
    for (unsigned int k = 0; k < 3; ++k)
    {
      values[3 + k] = static_cast<float>(a[k]);
      values[6 + k] = static_cast<float>(b[k]);
      values[9 + k] = static_cast<float>(c[k]);
    }
    out.write(reinterpret_cast<const char *>(values), sizeof(values));
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char *>(&attributes), 2);
  }
  if (!out)
  {
    throw std::runtime_error("cannot write " + path);
  }
}

/** VTK XML PolyData (ASCII): triangles as Polys, contours as Lines, the model id as point and cell data. */
inline void
WriteVtp(const SurfaceMesh * mesh, const std::string & path)
{
  std::ofstream out(path);
  bool          lines = mesh->GetNumberOfCells() > 0 && mesh->GetCells()->Begin().Value()->GetNumberOfPoints() == 2;
  const auto    points = mesh->GetNumberOfPoints();
  const auto    cells = mesh->GetNumberOfCells();
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<PolyData><Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"0\" NumberOfLines=\""
      << (lines ? cells : 0) << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << (lines ? 0 : cells) << "\">\n";
  out << "<PointData Scalars=\"model\"><DataArray type=\"Float64\" Name=\"model\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < points; ++i)
  {
    double value = 0.0;
    mesh->GetPointData(i, &value);
    out << value << "\n";
  }
  out << "</DataArray></PointData>\n<CellData Scalars=\"model\"><DataArray type=\"Float64\" Name=\"model\" "
         "format=\"ascii\">\n";
  for (std::size_t i = 0; i < cells; ++i)
  {
    double value = 0.0;
    mesh->GetCellData(i, &value);
    out << value << "\n";
  }
  out << "</DataArray></CellData>\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  out.precision(12);
  for (std::size_t i = 0; i < points; ++i)
  {
    const auto p = mesh->GetPoint(i);
    out << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  out << "</DataArray></Points>\n<" << (lines ? "Lines" : "Polys")
      << "><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    for (auto id = it.Value()->PointIdsBegin(); id != it.Value()->PointIdsEnd(); ++id)
    {
      out << *id << " ";
    }
    out << "\n";
  }
  out << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 1; i <= cells; ++i)
  {
    out << i * (lines ? 2 : 3) << "\n";
  }
  out << "</DataArray></" << (lines ? "Lines" : "Polys") << ">\n</Piece></PolyData></VTKFile>\n";
  if (!out)
  {
    throw std::runtime_error("cannot write " + path);
  }
}

/** Legacy VTK PolyData (ASCII): ITK 5.2's mesh writer takes seconds for a brain-sized surface. */
inline void
WriteVtkLegacy(const SurfaceMesh * mesh, const std::string & path)
{
  const bool lines = mesh->GetNumberOfCells() > 0 && mesh->GetCells()->Begin().Value()->GetNumberOfPoints() == 2;
  const auto points = mesh->GetNumberOfPoints();
  const auto cells = mesh->GetNumberOfCells();
  const unsigned int perCell = lines ? 2 : 3;
  // The text is formatted into one buffer (as an ostream with precision 12 would write it, several times faster).
  std::string text;
  text.reserve(64 * points + 24 * cells + 256);
  auto number = [&text](auto value) {
    char                 buffer[32];
    std::to_chars_result written;
    if constexpr (std::is_floating_point_v<decltype(value)>)
    {
      written = std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 12);
    }
    else
    {
      written = std::to_chars(buffer, buffer + sizeof(buffer), value);
    }
    text.append(buffer, written.ptr);
  };
  text += "# vtk DataFile Version 3.0\ntsurfaces ";
  text += lines ? "T-snake contours" : "T-surface";
  text += "\nASCII\nDATASET POLYDATA\nPOINTS ";
  number(points);
  text += " double\n";
  for (std::size_t i = 0; i < points; ++i)
  {
    const auto p = mesh->GetPoint(i);
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      number(p[axis]);
      text += axis < 2 ? ' ' : '\n';
    }
  }
  text += lines ? "LINES " : "POLYGONS ";
  number(cells);
  text += ' ';
  number(cells * (perCell + 1));
  text += '\n';
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    number(perCell);
    for (auto id = it.Value()->PointIdsBegin(); id != it.Value()->PointIdsEnd(); ++id)
    {
      text += ' ';
      number(*id);
    }
    text += '\n';
  }
  auto scalars = [&](const char * heading, std::size_t count, auto valueOf) {
    text += heading;
    number(count);
    text += "\nSCALARS model double 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < count; ++i)
    {
      number(valueOf(i));
      text += '\n';
    }
  };
  scalars("POINT_DATA ", points, [mesh](std::size_t i) {
    double value = 0.0;
    mesh->GetPointData(i, &value);
    return value;
  });
  scalars("CELL_DATA ", cells, [mesh](std::size_t i) {
    double value = 0.0;
    mesh->GetCellData(i, &value);
    return value;
  });
  std::ofstream out(path, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out)
  {
    throw std::runtime_error("cannot write " + path);
  }
}

/** Writes a surface (3D) or planar-contour (2D, z = 0) mesh by the extension of `destination`. */
inline void
WriteMesh(const SurfaceMesh * mesh, bool contours, const std::string & destination, const std::string & path)
{
  const std::string extension = LowerCaseExtension(destination);
  if (extension == ".stl")
  {
    if (contours)
    {
      throw std::runtime_error("2D contours cannot be written as .stl; use .vtk or .vtp");
    }
    WriteStl(mesh, path);
    return;
  }
  if (extension == ".vtp")
  {
    WriteVtp(mesh, path);
    return;
  }
  if (extension == ".vtk")
  {
    WriteVtkLegacy(mesh, path);
    return;
  }
  if (contours || (extension != ".obj" && extension != ".off" && extension != ".gii"))
  {
    throw std::runtime_error("cannot write a " + std::string(contours ? "contour" : "surface") + " mesh as '" +
                             extension + "'; use " + (contours ? ".vtk or .vtp" : ".vtk, .vtp, .stl, .obj, .off"));
  }
  auto writer = itk::MeshFileWriter<SurfaceMesh>::New();
  writer->SetInput(mesh);
  writer->SetFileName(path);
  writer->Update();
}

using RGBPixel = itk::RGBPixel<unsigned char>;
using RGBImage = itk::Image<RGBPixel, 2>;

inline void
WritePicture(const RGBImage * picture, const std::string & path)
{
  auto writer = itk::ImageFileWriter<RGBImage>::New();
  writer->SetInput(picture);
  writer->SetFileName(path);
  writer->Update();
}

} // namespace tsurfaces

#endif
