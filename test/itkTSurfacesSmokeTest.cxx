/*=========================================================================
 *
 *  TSurfaces: smoke test for the ITK-style regression test driver.
 *
 *  Licensed under the Apache License, Version 2.0 (see LICENSE).
 *
 *=========================================================================*/
// Writes a small deterministic PNG (a filled disc on a horizontal ramp) to
// argv[1]; the driver's --compare checks it against test/Baseline.
// To be replaced by real tests.

#include "itkTSurfacesCompatibility.h"
#include "itkImage.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <cstdlib>
#include <iostream>

int
itkTSurfacesSmokeTest(int argc, char * argv[])
{
  if (argc < 2)
  {
    std::cerr << "Usage: " << argv[0] << " outputImage.png" << std::endl;
    return EXIT_FAILURE;
  }

  using PixelType = unsigned char;
  using ImageType = itk::Image<PixelType, 2>;

  constexpr unsigned int width = 32;
  constexpr unsigned int height = 24;

  ImageType::SizeType size;
  size[0] = width;
  size[1] = height;
  ImageType::RegionType region;
  region.SetSize(size);

  auto image = ImageType::New();
  image->SetRegions(region);
  image->Allocate();

  const double centerX = 15.0;
  const double centerY = 11.0;
  const double radius = 7.0;

  itk::ImageRegionIteratorWithIndex<ImageType> it(image, region);
  for (it.GoToBegin(); !it.IsAtEnd(); ++it)
  {
    const ImageType::IndexType idx = it.GetIndex();
    const double               dx = static_cast<double>(idx[0]) - centerX;
    const double               dy = static_cast<double>(idx[1]) - centerY;
    if (dx * dx + dy * dy <= radius * radius)
    {
      it.Set(255);
    }
    else
    {
      it.Set(static_cast<PixelType>(4 * idx[0]));
    }
  }

  using WriterType = itk::ImageFileWriter<ImageType>;
  auto writer = WriterType::New();
  writer->SetFileName(argv[1]);
  writer->SetInput(image);
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << "Writing " << argv[1] << " failed: " << error << std::endl;
    return EXIT_FAILURE;
  }

  std::cout << "Wrote " << argv[1] << std::endl;
  return EXIT_SUCCESS;
}
