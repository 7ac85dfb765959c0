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

// Evolves T-snakes and T-surfaces through topology changes with the ACD engine alone (no image): in 2D,
// three seeds inside an annulus-shaped region grow, merge and close around the hole; in 3D, a torus grows
// until its hole closes. Writes the meshes (.vtk), the label images, a picture of the 2D result and the 2D
// evolution's frames (OUTPUT_DIRECTORY/tsnake_frames/frame_NNN.png, every 5 steps; examples/make_movie.py makes an
// animated GIF of them).
//
// Usage: TSurfacesEvolveExample OUTPUT_DIRECTORY

#include "itkImageRegionIteratorWithIndex.h"
#include "itkImageFileWriter.h"
#include "itkMeshFileWriter.h"
#include "itkRGBPixel.h"
#include "itkTSurfacesMeshMeasures.h"
#include "itkTopologyAdaptiveModel.h"
#include "itkTSurfaceModelToMesh.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>

namespace
{
template <unsigned int D>
itk::SimplicialGrid<D>
MakeGrid(std::uint64_t vertices, double cell)
{
  itk::SimplicialGrid<D>                         grid;
  typename itk::SimplicialGrid<D>::PointType     origin;
  typename itk::SimplicialGrid<D>::DirectionType direction;
  typename itk::SimplicialGrid<D>::VectorType    cellSize;
  origin.Fill(0.0);
  direction.SetIdentity();
  cellSize.Fill(cell);
  std::array<std::uint64_t, D> counts{};
  counts.fill(vertices);
  grid.SetGeometry(origin, direction, cellSize, counts);
  return grid;
}

template <unsigned int D, typename TSpeed>
typename itk::TopologyAdaptiveModel<D>::VelocityFunctionType
NormalSpeedField(TSpeed speed)
{
  return [speed](const typename itk::TopologyAdaptiveModel<D>::ActiveFront &       front,
                 std::vector<typename itk::TopologyAdaptiveModel<D>::VectorType> & velocities) {
    for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
    {
      velocities[i] = front.Normals[i] * speed(front.Positions[i]);
    }
  };
}

template <unsigned int D>
void
Report(const char * label, unsigned int step, const itk::TopologyAdaptiveModel<D> & model)
{
  const auto mesh = itk::TSurfaceModelToMesh<D>::Build(model);
  const auto measures = itk::TSurfacesMeshMeasures<D>::Compute(mesh.GetPointer());
  std::cout << std::setw(4) << label << " step " << std::setw(3) << step << ": " << std::setw(6)
            << model.GetNumberOfElements() << " elements, " << std::setw(5) << model.GetNumberOfActiveSimplices()
            << " active simplices, components " << measures.components << (D == 2 ? ", holes " : ", genus ")
            << measures.holes;
  if (D == 3)
  {
    std::cout << ", Euler characteristic " << measures.eulerCharacteristic;
  }
  std::cout << (D == 2 ? ", area " : ", volume ") << measures.measure << (measures.problem.empty() ? "" : "  PROBLEM: ")
            << measures.problem << std::endl;
}

/** An RGB picture of the 2D result: model interiors tinted, contours in yellow. */
void
WritePicture(const itk::TopologyAdaptiveModel<2> & model, double extent, const std::string & fileName)
{
  using RGBImage = itk::Image<itk::RGBPixel<unsigned char>, 2>;
  auto                 picture = RGBImage::New();
  RGBImage::RegionType region;
  const unsigned int   size = 512;
  region.SetSize({ { size, size } });
  picture->SetRegions(region);
  RGBImage::SpacingType spacing;
  spacing.Fill(extent / (size - 1));
  picture->SetSpacing(spacing);
  picture->Allocate();
  using LabelImage = itk::Image<unsigned char, 2>;
  auto labels = LabelImage::New();
  labels->SetRegions(region);
  labels->SetSpacing(spacing);
  labels->Allocate();
  itk::TSurfaceModelToMesh<2>::Rasterize(model, labels.GetPointer());
  const std::array<itk::RGBPixel<unsigned char>, 4> tints = [] {
    std::array<itk::RGBPixel<unsigned char>, 4> t{};
    const unsigned char values[4][3] = { { 20, 20, 30 }, { 60, 110, 200 }, { 200, 90, 60 }, { 80, 170, 90 } };
    for (unsigned int k = 0; k < 4; ++k)
    {
      t[k].Set(values[k][0], values[k][1], values[k][2]);
    }
    return t;
  }();
  itk::ImageRegionIteratorWithIndex<RGBImage> out(picture, region);
  for (; !out.IsAtEnd(); ++out)
  {
    out.Set(tints[std::min<unsigned int>(3, labels->GetPixel(out.GetIndex()))]);
  }
  itk::RGBPixel<unsigned char> contour;
  contour.Set(255, 230, 40);
  const auto mesh = itk::TSurfaceModelToMesh<2>::Build(model);
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    const auto a = mesh->GetPoint(it.Value()->GetPointIds()[0]);
    const auto b = mesh->GetPoint(it.Value()->GetPointIds()[1]);
    for (double t = 0.0; t <= 1.0; t += 0.05)
    {
      itk::Point<double, 2> p = a + (b - a) * t;
      RGBImage::IndexType   index;
      if (picture->TransformPhysicalPointToIndex(p, index))
      {
        picture->SetPixel(index, contour);
      }
    }
  }
  auto writer = itk::ImageFileWriter<RGBImage>::New();
  writer->SetInput(picture);
  writer->SetFileName(fileName);
  writer->Update();
}

void
RunTSnakes(const std::string & directory)
{
  // Three seeds in the annulus 14 < r < 26 around (32, 32): they grow at unit speed, slowing to rest at
  // the annulus walls, merge where they meet, and close into an outer contour and a hole's contour.
  using Model = itk::TopologyAdaptiveModel<2>;
  using PointType = Model::PointType;
  auto model = Model::New();
  model->SetGrid(MakeGrid<2>(129, 0.5));
  model->SetFreezingTemperature(8);
  PointType centre;
  centre.Fill(32.0);
  std::vector<PointType> seeds(3);
  for (unsigned int k = 0; k < 3; ++k)
  {
    seeds[k][0] = 32.0 + 20.0 * std::cos(2.0 * M_PI * k / 3.0);
    seeds[k][1] = 32.0 + 20.0 * std::sin(2.0 * M_PI * k / 3.0);
  }
  model->SeedFromSpheres(seeds, { 2.0, 2.5, 3.0 });
  const auto velocity = NormalSpeedField<2>([centre](const PointType & p) {
    const double r = p.EuclideanDistanceTo(centre);
    return std::max(-0.2, std::min(1.0, std::min(r - 14.0, 26.0 - r)));
  });
  Report<2>("2D", 0, *model);
  const std::string frames = directory + "/tsnake_frames";
  std::filesystem::create_directories(frames);
  auto writeFrame = [&](unsigned int number) {
    char name[32];
    std::snprintf(name, sizeof(name), "/frame_%03u.png", number);
    WritePicture(*model, 64.0, frames + name);
  };
  unsigned int step = 0;
  unsigned int frame = 0;
  writeFrame(frame++);
  while (!model->IsAtEquilibrium() && step < 400)
  {
    model->Deform(velocity, 0.05, 4);
    ++step;
    if (step % 20 == 0)
    {
      Report<2>("2D", step, *model);
    }
    if (step % 5 == 0)
    {
      writeFrame(frame++);
    }
  }
  if (step % 5 != 0)
  {
    writeFrame(frame);
  }
  Report<2>("2D", step, *model);
  auto meshWriter = itk::MeshFileWriter<itk::Mesh<double, 3>>::New();
  meshWriter->SetInput(itk::TSurfaceModelToMesh<2>::BuildPlanar(*model));
  meshWriter->SetFileName(directory + "/tsnake_contours.vtk");
  meshWriter->Update();
  WritePicture(*model, 64.0, directory + "/tsnake.png");
}

void
RunTSurface(const std::string & directory)
{
  // A torus (R = 10, r = 3) grows at unit speed: its Euler characteristic stays 0 until the hole closes
  // near t = 7, then becomes 2.
  using Model = itk::TopologyAdaptiveModel<3>;
  using PointType = Model::PointType;
  auto model = Model::New();
  model->SetGrid(MakeGrid<3>(49, 1.0));
  model->SetFreezingTemperature(8);
  PointType centre;
  centre.Fill(24.0);
  model->SeedFromImplicitFunction([centre](const PointType & p) {
    const double dx = p[0] - centre[0], dy = p[1] - centre[1], dz = p[2] - centre[2];
    return std::hypot(std::hypot(dx, dy) - 10.0, dz) - 3.0;
  });
  const auto velocity = NormalSpeedField<3>([](const PointType &) { return 1.0; });
  Report<3>("3D", 0, *model);
  auto writer = itk::MeshFileWriter<itk::Mesh<double, 3>>::New();
  writer->SetInput(itk::TSurfaceModelToMesh<3>::Build(*model));
  writer->SetFileName(directory + "/tsurface_torus_start.vtk");
  writer->Update();
  for (unsigned int step = 1; step <= 18; ++step)
  {
    model->Deform(velocity, 0.1, 5);
    if (step % 3 == 0)
    {
      Report<3>("3D", step, *model);
    }
  }
  writer->SetInput(itk::TSurfaceModelToMesh<3>::Build(*model));
  writer->SetFileName(directory + "/tsurface_torus_end.vtk");
  writer->Update();
}
} // namespace

int
main(int argc, char * argv[])
{
  if (argc != 2)
  {
    std::cerr << "usage: " << argv[0] << " OUTPUT_DIRECTORY" << std::endl;
    return 2;
  }
  try
  {
    RunTSnakes(argv[1]);
    RunTSurface(argv[1]);
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << "TSurfacesEvolveExample: " << error.GetDescription() << std::endl;
    return 1;
  }
  std::cout << "wrote " << argv[1] << "/{tsnake_contours.vtk, tsnake.png, tsnake_frames/, tsurface_torus_start.vtk, "
            << "tsurface_torus_end.vtk}" << std::endl;
  return EXIT_SUCCESS;
}
