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

// The tool's VTK module (TSurfacesVtkModuleInterface.h): mesh files through VTK's writers (.vtp binary and
// compressed, .stl, .ply) and the rendered view of --render. Loaded by the tool only when a run needs it.

#include "TSurfacesVtkModuleInterface.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPLYWriter.h>
#include <vtkPNGWriter.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSTLWriter.h>
#include <vtkSmartPointer.h>
#include <vtkTexture.h>
#include <vtkVersion.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace
{

/** The mesh as VTK polydata: its vertices, line segments and triangles, and the model id as point and cell data named
 * "model". The points keep the mesh's order; the cells keep it within each kind (VTK lists vertices, then lines, then
 * triangles; a T-snake's are lines and its fixed points' vertices, a T-surface's triangles). */
vtkSmartPointer<vtkPolyData>
PolyDataOfMesh(const TSurfacesFlatMesh & mesh)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.pointCount));
  vtkNew<vtkDoubleArray> pointModel;
  pointModel->SetName("model");
  pointModel->SetNumberOfValues(static_cast<vtkIdType>(mesh.pointCount));
  for (std::size_t i = 0; i < mesh.pointCount; ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), mesh.coordinates + 3 * i);
    pointModel->SetValue(static_cast<vtkIdType>(i), mesh.pointModels[i]);
  }
  std::array<vtkNew<vtkCellArray>, 4> cellsOfSize; // index: points per cell (1, 2, 3)
  vtkNew<vtkDoubleArray>              cellModel;
  cellModel->SetName("model");
  for (const std::uint64_t size : { 1u, 2u, 3u })
  {
    for (std::size_t c = 0; c < mesh.cellCount; ++c)
    {
      if (mesh.cellOffsets[c + 1] - mesh.cellOffsets[c] != size)
      {
        continue;
      }
      cellsOfSize[size]->InsertNextCell(static_cast<int>(size));
      for (std::uint64_t k = mesh.cellOffsets[c]; k < mesh.cellOffsets[c + 1]; ++k)
      {
        cellsOfSize[size]->InsertCellPoint(static_cast<vtkIdType>(mesh.cellPoints[k]));
      }
      cellModel->InsertNextValue(mesh.cellModels[c]);
    }
  }
  if (static_cast<std::size_t>(cellModel->GetNumberOfValues()) != mesh.cellCount)
  {
    throw std::runtime_error("the mesh has cells of more than 3 points");
  }
  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  polyData->SetPoints(points);
  polyData->SetVerts(cellsOfSize[1]);
  polyData->SetLines(cellsOfSize[2]);
  polyData->SetPolys(cellsOfSize[3]);
  polyData->GetPointData()->SetScalars(pointModel);
  polyData->GetCellData()->SetScalars(cellModel);
  return polyData;
}

/** The surface with point and cell normals. The mesh is already closed and oriented (outward normals by the
 * right-hand rule), so VTK is told neither to reorder the triangles nor to split sharp edges: the points, their order
 * and the triangles stay the mesh's. Contours get none. */
vtkSmartPointer<vtkPolyData>
WithNormals(vtkPolyData * polyData)
{
  if (polyData->GetNumberOfPolys() == 0)
  {
    return polyData;
  }
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(polyData);
  normals->SplittingOff();
  normals->ConsistencyOff();
  normals->AutoOrientNormalsOff();
  normals->ComputePointNormalsOn();
  normals->ComputeCellNormalsOn();
  normals->Update();
  return normals->GetOutput();
}

template <typename TWriter>
void
RunWriter(TWriter * writer, vtkPolyData * polyData, const char * path)
{
  writer->SetInputData(polyData);
  writer->SetFileName(path);
  if (writer->Write() != 1)
  {
    throw std::runtime_error(std::string("cannot write ") + path);
  }
}

/** Binary files; the .vtp's arrays are compressed with zlib and hold the point and cell normals; the .stl has its
 * facet normals; VTK 9.1's PLY writer writes no normals (its header says so), only the points and triangles. */
void
WriteMesh(const TSurfacesFlatMesh & mesh, const std::string & extension, const char * path)
{
  const auto polyData = WithNormals(PolyDataOfMesh(mesh));
  const bool contours = polyData->GetNumberOfPolys() == 0 && polyData->GetNumberOfLines() > 0;
  if (contours && extension != ".vtp")
  {
    throw std::runtime_error("2D contours cannot be written as " + extension + "; use .vtk or .vtp");
  }
  if (extension == ".vtp")
  {
    vtkNew<vtkXMLPolyDataWriter> writer;
    // Raw appended data (not base64 text), compressed.
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
    RunWriter(writer.Get(), polyData, path);
  }
  else if (extension == ".stl")
  {
    vtkNew<vtkSTLWriter> writer;
    writer->SetFileTypeToBinary();
    RunWriter(writer.Get(), polyData, path);
  }
  else if (extension == ".ply")
  {
    vtkNew<vtkPLYWriter> writer;
    writer->SetFileTypeToBinary();
    writer->AddComment("tsurfaces T-surface, ITK's LPS physical space");
    RunWriter(writer.Get(), polyData, path);
  }
  else
  {
    throw std::runtime_error("VTK's writers do not write '" + extension + "' here");
  }
}

/** The physical point of a continuous index of the image (ITK's rule: origin + direction · (spacing ∘ index)). */
std::array<double, 3>
PhysicalPoint(const TSurfacesFlatImage & image, const std::array<double, 3> & index)
{
  std::array<double, 3> point{};
  for (unsigned int row = 0; row < 3; ++row)
  {
    point[row] = image.origin[row];
    for (unsigned int column = 0; column < 3; ++column)
    {
      point[row] += image.direction[3 * row + column] * image.spacing[column] * index[column];
    }
  }
  return point;
}

/** One slice of the image through its centre voxel, across `axes`, as a textured plane in physical space: its corners
 * are the physical points of the slice's outer voxel corners, so origin, spacing and direction place it exactly. */
vtkSmartPointer<vtkActor>
SliceActor(const TSurfacesFlatImage & image, const std::array<unsigned int, 2> & axes)
{
  vtkNew<vtkImageData> texture;
  texture->SetDimensions(static_cast<int>(image.size[axes[0]]), static_cast<int>(image.size[axes[1]]), 1);
  texture->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto *            grey = static_cast<unsigned char *>(texture->GetScalarPointer());
  const std::size_t stride[3] = { 1, image.size[0], image.size[0] * image.size[1] };
  std::size_t       index[3] = { static_cast<std::size_t>(image.centre[0]),
                                 static_cast<std::size_t>(image.centre[1]),
                                 static_cast<std::size_t>(image.centre[2]) };
  for (std::size_t v = 0; v < image.size[axes[1]]; ++v)
  {
    for (std::size_t u = 0; u < image.size[axes[0]]; ++u)
    {
      index[axes[0]] = u;
      index[axes[1]] = v;
      const float  pixel = image.pixels[index[0] * stride[0] + index[1] * stride[1] + index[2] * stride[2]];
      const double value = (pixel - image.greyLow) / (image.greyHigh - image.greyLow);
      *grey++ = static_cast<unsigned char>(255.0 * std::min(1.0, std::max(0.0, value)));
    }
  }
  auto corner = [&](double alongU, double alongV) {
    std::array<double, 3> continuous{ static_cast<double>(image.centre[0]),
                                      static_cast<double>(image.centre[1]),
                                      static_cast<double>(image.centre[2]) };
    continuous[axes[0]] = -0.5 + alongU * static_cast<double>(image.size[axes[0]]);
    continuous[axes[1]] = -0.5 + alongV * static_cast<double>(image.size[axes[1]]);
    return PhysicalPoint(image, continuous);
  };
  vtkNew<vtkPlaneSource> plane;
  plane->SetOrigin(corner(0, 0).data());
  plane->SetPoint1(corner(1, 0).data());
  plane->SetPoint2(corner(0, 1).data());
  vtkNew<vtkTexture> slice;
  slice->SetInputData(texture);
  slice->InterpolateOff();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(plane->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetTexture(slice);
  actor->GetProperty()->LightingOff();
  return actor;
}

/** The surface as a shaded actor (one colour; its normals smooth the shading). */
vtkSmartPointer<vtkActor>
SurfaceActor(vtkPolyData * surface)
{
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(surface);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(1.0, 0.78, 0.25);
  actor->GetProperty()->SetSpecular(0.3);
  actor->GetProperty()->SetSpecularPower(20.0);
  return actor;
}

/** Two views, `width` × `width`/2 pixels: on the left the surface alone, on the right the surface within the
 * image's three orthogonal slices through the centre voxel, framed on the surface and a quarter of its size around
 * it. Both look from the front, right and above in ITK's LPS space (from -x, -y, +z), superior upwards. Rendered off
 * screen; VTK's X window needs a display (Xvfb on a machine without a screen). */
void
Render(const TSurfacesFlatMesh & mesh, const TSurfacesFlatImage & image, const char * path, int width)
{
  const auto          surface = WithNormals(PolyDataOfMesh(mesh));
  vtkNew<vtkRenderer> alone;
  vtkNew<vtkRenderer> withSlices;
  alone->SetViewport(0.0, 0.0, 0.5, 1.0);
  withSlices->SetViewport(0.5, 0.0, 1.0, 1.0);
  alone->AddActor(SurfaceActor(surface));
  withSlices->AddActor(SurfaceActor(surface));
  for (const auto & axes : { std::array<unsigned int, 2>{ 0, 1 }, { 0, 2 }, { 1, 2 } })
  {
    withSlices->AddActor(SliceActor(image, axes));
  }
  alone->SetBackground(0.08, 0.09, 0.12);
  withSlices->SetBackground(0.08, 0.09, 0.12);
  double bounds[6];
  surface->GetBounds(bounds);
  const double middle[3] = { 0.5 * (bounds[0] + bounds[1]),
                             0.5 * (bounds[2] + bounds[3]),
                             0.5 * (bounds[4] + bounds[5]) };
  vtkCamera *  camera = alone->GetActiveCamera();
  camera->SetFocalPoint(middle);
  camera->SetPosition(middle[0] - 0.55, middle[1] - 1.0, middle[2] + 0.6);
  camera->SetViewUp(0.0, 0.0, 1.0);
  alone->ResetCamera(bounds);
  double around[6];
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    const double margin = 0.25 * (bounds[2 * axis + 1] - bounds[2 * axis]);
    around[2 * axis] = bounds[2 * axis] - margin;
    around[2 * axis + 1] = bounds[2 * axis + 1] + margin;
  }
  vtkNew<vtkCamera> sliceCamera;
  sliceCamera->DeepCopy(camera);
  withSlices->SetActiveCamera(sliceCamera);
  withSlices->ResetCamera(around);
  withSlices->ResetCameraClippingRange();

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->AddRenderer(alone);
  window->AddRenderer(withSlices);
  window->SetSize(width, width / 2);
  window->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->ReadFrontBufferOff();
  capture->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(capture->GetOutputPort());
  writer->SetFileName(path);
  writer->Write();
  if (writer->GetErrorCode() != 0)
  {
    throw std::runtime_error(std::string("cannot write ") + path);
  }
}

/** The points of a VTK XML polydata file, in a malloc'd array. */
void
ReadPoints(const char * path, double ** coordinates, std::size_t * count)
{
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path);
  reader->Update();
  vtkPolyData * polyData = reader->GetOutput();
  if (reader->GetErrorCode() != 0 || polyData == nullptr || polyData->GetPoints() == nullptr)
  {
    throw std::runtime_error(std::string("VTK's reader cannot read the points of ") + path);
  }
  const vtkIdType points = polyData->GetNumberOfPoints();
  *count = static_cast<std::size_t>(points);
  *coordinates = static_cast<double *>(std::malloc(sizeof(double) * 3 * static_cast<std::size_t>(points) + 1));
  if (*coordinates == nullptr)
  {
    throw std::runtime_error("no memory for the points");
  }
  for (vtkIdType i = 0; i < points; ++i)
  {
    polyData->GetPoint(i, *coordinates + 3 * i);
  }
}

/** Runs `work`, turning an exception into 1 and its message in `error`. VTK's own messages are silenced: the tool
 * reports a failure in one line of its own. */
template <typename TWork>
int
Reporting(char * error, std::size_t errorSize, TWork && work)
{
  vtkObject::GlobalWarningDisplayOff();
  try
  {
    work();
    return 0;
  }
  catch (const std::exception & exception)
  {
    std::snprintf(error, errorSize, "%s", exception.what());
  }
  catch (...)
  {
    std::snprintf(error, errorSize, "VTK failed");
  }
  return 1;
}

} // namespace

extern "C"
{
  __attribute__((visibility("default"))) int
  tsurfaces_vtk_write_mesh(const TSurfacesFlatMesh * mesh,
                           const char *              extension,
                           const char *              path,
                           char *                    error,
                           std::size_t               errorSize)
  {
    return Reporting(error, errorSize, [&] { WriteMesh(*mesh, extension, path); });
  }

  __attribute__((visibility("default"))) int
  tsurfaces_vtk_render(const TSurfacesFlatMesh *  mesh,
                       const TSurfacesFlatImage * image,
                       const char *               path,
                       int                        width,
                       char *                     error,
                       std::size_t                errorSize)
  {
    return Reporting(error, errorSize, [&] { Render(*mesh, *image, path, width); });
  }

  __attribute__((visibility("default"))) int
  tsurfaces_vtk_read_points(const char *  path,
                            double **     coordinates,
                            std::size_t * count,
                            char *        error,
                            std::size_t   errorSize)
  {
    return Reporting(error, errorSize, [&] { ReadPoints(path, coordinates, count); });
  }

  __attribute__((visibility("default"))) const char *
  tsurfaces_vtk_version()
  {
    return vtkVersion::GetVTKVersion();
  }
}
