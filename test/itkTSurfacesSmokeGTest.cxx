/*=========================================================================
 *
 *  TSurfaces: smoke test for the GoogleTest driver.
 *
 *  Licensed under the Apache License, Version 2.0 (see LICENSE).
 *
 *=========================================================================*/
// Proves that TSurfacesGTestDriver builds, links ITK and is discovered by ctest.
// To be replaced by real tests.

#include "itkTSurfacesCompatibility.h"
#include "itkImage.h"

#include "itksys/SystemTools.hxx"

#include "gtest/gtest.h"

TEST(TSurfacesSmoke, BuildsAnImage)
{
  using ImageType = itk::Image<unsigned char, 2>;

  ImageType::SizeType size;
  size[0] = 8;
  size[1] = 5;
  ImageType::RegionType region;
  region.SetSize(size);

  auto image = ImageType::New();
  image->SetRegions(region);
  image->Allocate(true);

  const ImageType::SizeType got = image->GetLargestPossibleRegion().GetSize();
  EXPECT_EQ(got[0], 8u);
  EXPECT_EQ(got[1], 5u);
  ImageType::IndexType index;
  index.Fill(0);
  EXPECT_EQ(image->GetPixel(index), 0);
}

TEST(TSurfacesSmoke, OutputDirectoryExists)
{
  const std::string outputDir = TSurfaces_TEST_OUTPUT_DIR;
  ASSERT_FALSE(outputDir.empty());
  EXPECT_TRUE(itksys::SystemTools::FileIsDirectory(outputDir));
}
