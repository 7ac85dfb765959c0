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

// What `tsurfaces segment` writes: meshes by extension and pictures, through the files of TSurfacesPendingFiles.h
// that appear only whole.

#include "itkImage.h"
#include "itkImageFileWriter.h"
#include "itkMesh.h"
#include "itkMeshFileWriter.h"
#include "itkRGBPixel.h"
#include "itkTSurfacesWorkerTeam.h"

#include "TSurfacesDicomModule.h"
#include "TSurfacesPendingFiles.h"
#include "TSurfacesNumberText.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace tsurfaces
{

/** The numbered frames of --movie in their folder (created when missing): frame_00000.png, … . A run that fails
 * removes the frames it wrote (and the folder, when it made it) unless Keep() was called. */
class MovieFrames
{
public:
  explicit MovieFrames(std::string folder) : m_Folder(std::move(folder))
  {
    std::error_code error;
    m_CreatedFolder = std::filesystem::create_directories(m_Folder, error);
    if (error)
    {
      throw std::runtime_error("cannot create the --movie folder " + m_Folder + ": " + error.message());
    }
  }
  MovieFrames(const MovieFrames &) = delete;
  MovieFrames &
  operator=(const MovieFrames &) = delete;
  ~MovieFrames()
  {
    if (m_Kept)
    {
      return;
    }
    for (const auto & frame : m_Frames)
    {
      std::remove(frame.c_str());
    }
    if (m_CreatedFolder)
    {
      std::error_code error;
      std::filesystem::remove(m_Folder, error);
    }
  }

  /** The path of the next frame, counted as written. */
  std::string
  Next()
  {
    char name[32];
    std::snprintf(name, sizeof(name), "/frame_%05zu.png", m_Frames.size());
    m_Frames.push_back(m_Folder + name);
    return m_Frames.back();
  }
  std::size_t
  Count() const
  {
    return m_Frames.size();
  }
  void
  Keep()
  {
    m_Kept = true;
  }

private:
  std::string              m_Folder;
  std::vector<std::string> m_Frames;
  bool                     m_CreatedFolder{ false };
  bool                     m_Kept{ false };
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

/** A piece of a file's text. */
struct TextPiece
{
  std::unique_ptr<char[]> text;
  std::size_t             size{ 0 };
};

/** The text of a mesh file's `count` items in at most RangesPerPass pieces, formatted on the worker team when there
 * are many: `format(out, i)` writes item i at `out` (at most `maximumBytes` characters) and returns the end; a
 * piece starts with room for `typicalBytes` per item and grows when it must. Written one after another, the pieces
 * are the text one loop over the items would write. */
template <typename TFormat>
std::vector<TextPiece>
FormatPieces(std::size_t count, std::size_t typicalBytes, std::size_t maximumBytes, TFormat && format)
{
  std::vector<TextPiece> pieces(std::min(count, itk::TSurfacesDetail::RangesPerPass));
  itk::TSurfacesDetail::ForEachRange(count, count >= 4096, [&](std::size_t range, std::size_t first, std::size_t end) {
    TextPiece & piece = pieces[range];
    std::size_t room = (end - first) * typicalBytes + maximumBytes;
    piece.text.reset(new char[room]); // not zeroed: every byte up to `size` is written
    for (std::size_t i = first; i < end; ++i)
    {
      if (room - piece.size < maximumBytes)
      {
        room = 2 * room + maximumBytes;
        std::unique_ptr<char[]> larger(new char[room]);
        std::memcpy(larger.get(), piece.text.get(), piece.size);
        piece.text = std::move(larger);
      }
      piece.size = static_cast<std::size_t>(format(piece.text.get() + piece.size, i) - piece.text.get());
    }
  });
  return pieces;
}

/** Writes the pieces in order. */
inline void
WritePieces(std::ofstream & out, const std::vector<TextPiece> & pieces)
{
  for (const auto & piece : pieces)
  {
    out.write(piece.text.get(), static_cast<std::streamsize>(piece.size));
  }
}

/** A mesh's points, point data and cells as the file writers read them: straight from its containers, so that the
 * pieces can be formatted on several threads. */
class MeshItems
{
public:
  explicit MeshItems(const SurfaceMesh * mesh)
      : m_Mesh(mesh), m_Cells(mesh->GetCells()), m_PointData(mesh->GetPointData()), m_CellData(mesh->GetCellData())
  {}

  std::size_t
  NumberOfPoints() const
  {
    return m_Mesh->GetNumberOfPoints();
  }
  std::size_t
  NumberOfCells() const
  {
    return m_Mesh->GetNumberOfCells();
  }
  const SurfaceMesh::PointType &
  Point(std::size_t i) const
  {
    return m_Mesh->GetPoints()->ElementAt(i);
  }
  const SurfaceMesh::CellType &
  Cell(std::size_t i) const
  {
    return *m_Cells->ElementAt(i);
  }
  /** The data of point / cell i, 0 when it has none (as Mesh::GetPointData and GetCellData leave it). */
  double
  PointValue(std::size_t i) const
  {
    return m_PointData != nullptr && i < m_PointData->Size() ? m_PointData->ElementAt(i) : 0.0;
  }
  double
  CellValue(std::size_t i) const
  {
    return m_CellData != nullptr && i < m_CellData->Size() ? m_CellData->ElementAt(i) : 0.0;
  }
  /** The most points a cell has (the text of a cell is sized by it). */
  std::size_t
  MaximumCellPoints() const
  {
    std::size_t most = 0;
    for (std::size_t i = 0; i < NumberOfCells(); ++i)
    {
      most = std::max<std::size_t>(most, Cell(i).GetNumberOfPoints());
    }
    return most;
  }
  /** Whether the cells are line segments (2D contours) rather than triangles, judged by the first. */
  bool
  Lines() const
  {
    return NumberOfCells() > 0 && Cell(0).GetNumberOfPoints() == 2;
  }

private:
  const SurfaceMesh *                     m_Mesh;
  const SurfaceMesh::CellsContainer *     m_Cells;
  const SurfaceMesh::PointDataContainer * m_PointData;
  const SurfaceMesh::CellDataContainer *  m_CellData;
};

/** Binary STL of a triangle mesh (normals from the right-hand rule). */
inline void
WriteStl(const SurfaceMesh * mesh, const std::string & path)
{
  const MeshItems     items(mesh);
  std::ofstream       out(path, std::ios::binary);
  char                header[80] = "tsurfaces T-surface";
  const std::uint32_t count = static_cast<std::uint32_t>(items.NumberOfCells());
  out.write(header, 80);
  out.write(reinterpret_cast<const char *>(&count), 4);
  constexpr std::size_t bytesPerTriangle = 12 * sizeof(float) + 2;
  WritePieces(
    out, FormatPieces(items.NumberOfCells(), bytesPerTriangle, bytesPerTriangle, [&items](char * text, std::size_t i) {
      const auto * ids = items.Cell(i).GetPointIds();
      const auto & a = items.Point(ids[0]);
      const auto & b = items.Point(ids[1]);
      const auto & c = items.Point(ids[2]);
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
      std::memcpy(text, values, sizeof(values));
      const std::uint16_t attributes = 0;
      std::memcpy(text + sizeof(values), &attributes, 2);
      return text + bytesPerTriangle;
    }));
  if (!out)
  {
    throw std::runtime_error("cannot write " + path);
  }
}

/** Longest text of one number: a sign, 17 digits, a point, an exponent. */
constexpr std::size_t NumberBytes = 32;

/** VTK XML PolyData (ASCII): triangles as Polys, contours as Lines, the model id as point and cell data. The
 * numbers are written as an ostream writes them: the model ids with its default precision, 6, the coordinates with
 * precision 12. */
inline void
WriteVtp(const SurfaceMesh * mesh, const std::string & path)
{
  const MeshItems   items(mesh);
  std::ofstream     out(path);
  const bool        lines = items.Lines();
  const std::size_t points = items.NumberOfPoints();
  const std::size_t cells = items.NumberOfCells();
  auto              values = [](std::size_t count, auto valueOf) {
    return FormatPieces(count, 2, NumberBytes + 1, [&valueOf](char * text, std::size_t i) {
      text = GeneralNumberText<6>(text, valueOf(i));
      *text++ = '\n';
      return text;
    });
  };
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<PolyData><Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"0\" NumberOfLines=\""
      << (lines ? cells : 0) << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << (lines ? 0 : cells) << "\">\n";
  out << "<PointData Scalars=\"model\"><DataArray type=\"Float64\" Name=\"model\" format=\"ascii\">\n";
  WritePieces(out, values(points, [&items](std::size_t i) { return items.PointValue(i); }));
  out << "</DataArray></PointData>\n<CellData Scalars=\"model\"><DataArray type=\"Float64\" Name=\"model\" "
         "format=\"ascii\">\n";
  WritePieces(out, values(cells, [&items](std::size_t i) { return items.CellValue(i); }));
  out << "</DataArray></CellData>\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  WritePieces(out, FormatPieces(points, 40, 3 * (NumberBytes + 1), [&items](char * text, std::size_t i) {
                const auto & p = items.Point(i);
                for (unsigned int axis = 0; axis < 3; ++axis)
                {
                  text = GeneralNumberText<12>(text, p[axis]);
                  *text++ = axis < 2 ? ' ' : '\n';
                }
                return text;
              }));
  out << "</DataArray></Points>\n<" << (lines ? "Lines" : "Polys")
      << "><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  const std::size_t perCell = lines ? 2 : 3;
  WritePieces(
    out,
    FormatPieces(cells, 24, items.MaximumCellPoints() * (NumberBytes + 1) + 1, [&items](char * text, std::size_t i) {
      const auto & cell = items.Cell(i);
      for (auto id = cell.PointIdsBegin(); id != cell.PointIdsEnd(); ++id)
      {
        text = WholeNumberText(text, *id);
        *text++ = ' ';
      }
      *text++ = '\n';
      return text;
    }));
  out << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  WritePieces(out, FormatPieces(cells, 8, NumberBytes + 1, [perCell](char * text, std::size_t i) {
                text = WholeNumberText(text, (i + 1) * perCell);
                *text++ = '\n';
                return text;
              }));
  out << "</DataArray></" << (lines ? "Lines" : "Polys") << ">\n</Piece></PolyData></VTKFile>\n";
  if (!out)
  {
    throw std::runtime_error("cannot write " + path);
  }
}

/** Legacy VTK PolyData (ASCII), numbers as an ostream with precision 12 writes them. ITK 5.2's mesh writer takes
 * seconds for a brain-sized surface; this one formats the file's pieces on the worker team. */
inline void
WriteVtkLegacy(const SurfaceMesh * mesh, const std::string & path)
{
  const MeshItems    items(mesh);
  const bool         lines = items.Lines();
  const std::size_t  points = items.NumberOfPoints();
  const std::size_t  cells = items.NumberOfCells();
  const unsigned int perCell = lines ? 2 : 3;
  std::ofstream      out(path, std::ios::binary);
  auto               heading = [&out](const std::string & text) {
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  };
  heading(std::string("# vtk DataFile Version 3.0\ntsurfaces ") + (lines ? "T-snake contours" : "T-surface") +
          "\nASCII\nDATASET POLYDATA\nPOINTS " + std::to_string(points) + " double\n");
  WritePieces(out, FormatPieces(points, 40, 3 * (NumberBytes + 1), [&items](char * text, std::size_t i) {
                const auto & p = items.Point(i);
                for (unsigned int axis = 0; axis < 3; ++axis)
                {
                  text = GeneralNumberText<12>(text, p[axis]);
                  *text++ = axis < 2 ? ' ' : '\n';
                }
                return text;
              }));
  heading(std::string(lines ? "LINES " : "POLYGONS ") + std::to_string(cells) + ' ' +
          std::to_string(cells * (perCell + 1)) + '\n');
  WritePieces(
    out,
    FormatPieces(
      cells, 24, (items.MaximumCellPoints() + 2) * (NumberBytes + 1), [&items, perCell](char * text, std::size_t i) {
        const auto & cell = items.Cell(i);
        text = WholeNumberText(text, perCell);
        for (auto id = cell.PointIdsBegin(); id != cell.PointIdsEnd(); ++id)
        {
          *text++ = ' ';
          text = WholeNumberText(text, *id);
        }
        *text++ = '\n';
        return text;
      }));
  auto scalars = [&](const char * title, std::size_t count, auto valueOf) {
    heading(title + std::to_string(count) + "\nSCALARS model double 1\nLOOKUP_TABLE default\n");
    WritePieces(out, FormatPieces(count, 2, NumberBytes + 1, [&valueOf](char * text, std::size_t i) {
                  text = GeneralNumberText<12>(text, valueOf(i));
                  *text++ = '\n';
                  return text;
                }));
  };
  scalars("POINT_DATA ", points, [&items](std::size_t i) { return items.PointValue(i); });
  scalars("CELL_DATA ", cells, [&items](std::size_t i) { return items.CellValue(i); });
  if (!out)
  {
    throw std::runtime_error("cannot write " + path);
  }
}

using RGBPixel = itk::RGBPixel<unsigned char>;
using RGBImage = itk::Image<RGBPixel, 2>;

inline void
WritePicture(const RGBImage * picture, const std::string & path)
{
  RegisterDicomImageIOWhenNeeded(path, itk::ImageIOFactory::IOFileModeEnum::WriteMode);
  auto writer = itk::ImageFileWriter<RGBImage>::New();
  writer->SetInput(picture);
  writer->SetFileName(path);
  writer->Update();
}

} // namespace tsurfaces

#endif
