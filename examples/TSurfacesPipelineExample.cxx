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

// Segments a 2D or 3D image with the module's three filters composed in an ordinary ITK pipeline:
//
//   image -> TSurfaceEdgePotentialImageFilter -> edge force (output 0), potential (GetPotential())
//                 `-> G_sigma * I (GetSmoothed()) -> TSurfaceInflationSpeedImageFilter -> speed F(I)
//   speed, edge force, potential, seed point -> TSurfaceImageToMeshFilter -> mesh, label image
//
// Usage: TSurfacesPipelineExample INPUT_IMAGE OUTPUT_MESH OUTPUT_LABEL_IMAGE X,Y[,Z] MEAN STDDEV K
//
// The seed X,Y[,Z] is a physical point (ITK's LPS space, millimetres for medical images); MEAN, STDDEV and
// K are the intensity model mu, sigma, k of the inflation (object where |I - mu| <= k sigma).
//
// With the same seed and intensity model, the label image equals the one of
//   tsurfaces segment INPUT -o MESH --label LABEL --seed X,Y[,Z] --mean MEAN --stddev STDDEV --k K
// because this program sets what the tool sets by default: one Gaussian scale, the smallest image spacing, for
// the edge potential and for the intensity test (so the speed filter reads the edge filter's smoothed image
// and smooths nothing itself), and the filter's own defaults for everything else (the cell size and the seed
// radius, 0, mean the smallest spacing and two cells). The tool also sets up its process (huge pages, threads
// started early), which changes its speed only, never its output.
//
// The mesh is written with ITK's mesh writer (by extension, e.g. .vtk). A 2D contour is written as a mesh in
// 3D with z = 0, which VTK, ParaView and Slicer read correctly (ITK 5.2 writes a 2D mesh with two coordinates
// per point, which they misread); ITK's writer joins consecutive line cells into polylines.

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"
#include "itkMeshFileWriter.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceImageToMeshFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfaceModelToMesh.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{

struct Arguments
{
  std::string         input, mesh, label;
  std::vector<double> seed;
  double              mean{ 0.0 }, stddev{ 1.0 }, k{ 2.0 };
};

template <unsigned int D>
void
Segment(const Arguments & arguments)
{
  using ImageType = itk::Image<float, D>;
  using EdgeFilterType = itk::TSurfaceEdgePotentialImageFilter<ImageType>;
  using SpeedFilterType = itk::TSurfaceInflationSpeedImageFilter<ImageType>;
  using EvolutionFilterType = itk::TSurfaceImageToMeshFilter<ImageType>;

  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(arguments.input);
  reader->UpdateOutputInformation(); // the spacing, for the Gaussian scale
  const auto   spacing = reader->GetOutput()->GetSpacing();
  const double smallestSpacing = *std::min_element(spacing.Begin(), spacing.End());

  typename EvolutionFilterType::PointType seed;
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    seed[axis] = arguments.seed[axis];
  }

  // The pipeline: edge force and potential, then the inflation speed from the edge filter's smoothed image.
  auto edge = EdgeFilterType::New();
  edge->SetInput(reader->GetOutput());
  edge->SetSigma(smallestSpacing); // physical units

  auto speed = SpeedFilterType::New();
  speed->SetInput(edge->GetSmoothed()); // G_sigma * I, already smoothed at the same sigma
  speed->SetSmoothingSigma(0.0);
  speed->SetMean(arguments.mean);
  speed->SetStandardDeviation(arguments.stddev);
  speed->SetK(arguments.k);

  auto evolution = EvolutionFilterType::New();
  evolution->SetInput(speed->GetOutput());
  evolution->SetEdgeForceImage(edge->GetOutput());
  evolution->SetEdgePotentialImage(edge->GetPotential());
  evolution->SetSeedPoints({ seed }); // radius: two cells by default
  evolution->Update();

  auto labelWriter = itk::ImageFileWriter<typename EvolutionFilterType::LabelImageType>::New();
  labelWriter->SetInput(evolution->GetLabelImage());
  labelWriter->SetFileName(arguments.label);
  labelWriter->Update();
  // End of the pipeline.

  if constexpr (D == 2)
  {
    auto meshWriter = itk::MeshFileWriter<itk::Mesh<double, 3>>::New();
    meshWriter->SetInput(itk::TSurfaceModelToMesh<2>::BuildPlanar(*evolution->GetModel()));
    meshWriter->SetFileName(arguments.mesh);
    meshWriter->Update();
  }
  else
  {
    auto meshWriter = itk::MeshFileWriter<typename EvolutionFilterType::OutputMeshType>::New();
    meshWriter->SetInput(evolution->GetOutput());
    meshWriter->SetFileName(arguments.mesh);
    meshWriter->Update();
  }
  std::cout << evolution->GetDeformationSteps() << " deformation steps"
            << (evolution->GetConverged() ? " (converged)" : " (not converged)") << ", "
            << evolution->GetOutput()->GetNumberOfPoints() << " nodes, " << evolution->GetOutput()->GetNumberOfCells()
            << " cells" << std::endl;
}

/** The image's dimension from its header, not counting trailing axes of length 1. */
unsigned int
ImageDimensionOf(const std::string & path)
{
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    throw std::runtime_error("cannot read " + path);
  }
  io->SetFileName(path);
  io->ReadImageInformation();
  unsigned int dimension = io->GetNumberOfDimensions();
  while (dimension > 2 && io->GetDimensions(dimension - 1) == 1)
  {
    --dimension;
  }
  return dimension;
}

double
Number(const std::string & text)
{
  std::size_t used = 0;
  double      value = 0.0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception &)
  {
    used = 0;
  }
  if (text.empty() || used != text.size())
  {
    throw std::invalid_argument("not a number: '" + text + "'");
  }
  return value;
}

} // namespace

int
main(int argc, char * argv[])
{
  if (argc != 8)
  {
    std::cerr << "usage: " << argv[0] << " INPUT_IMAGE OUTPUT_MESH OUTPUT_LABEL_IMAGE X,Y[,Z] MEAN STDDEV K"
              << std::endl;
    return 2;
  }
  Arguments arguments;
  try
  {
    arguments.input = argv[1];
    arguments.mesh = argv[2];
    arguments.label = argv[3];
    std::stringstream coordinates(argv[4]);
    for (std::string part; std::getline(coordinates, part, ',');)
    {
      arguments.seed.push_back(Number(part));
    }
    arguments.mean = Number(argv[5]);
    arguments.stddev = Number(argv[6]);
    arguments.k = Number(argv[7]);
  }
  catch (const std::exception & error)
  {
    std::cerr << "TSurfacesPipelineExample: " << error.what() << std::endl;
    return 2;
  }
  try
  {
    const unsigned int dimension = ImageDimensionOf(arguments.input);
    if (dimension != arguments.seed.size() || (dimension != 2 && dimension != 3))
    {
      std::cerr << "TSurfacesPipelineExample: the image is " << dimension << "D and the seed has "
                << arguments.seed.size() << " coordinates" << std::endl;
      return 2;
    }
    if (dimension == 2)
    {
      Segment<2>(arguments);
    }
    else
    {
      Segment<3>(arguments);
    }
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << "TSurfacesPipelineExample: " << error.GetDescription() << std::endl;
    return 1;
  }
  catch (const std::exception & error)
  {
    std::cerr << "TSurfacesPipelineExample: " << error.what() << std::endl;
    return 1;
  }
  return EXIT_SUCCESS;
}
