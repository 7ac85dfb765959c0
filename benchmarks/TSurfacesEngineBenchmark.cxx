/*=========================================================================
 *
 *  TSurfaces: engine benchmarks (placeholder).
 *
 *  Licensed under the Apache License, Version 2.0 (see LICENSE).
 *
 *=========================================================================*/
// Placeholder; the engine benchmarks replace this file.

#include "itkImage.h"

#include <benchmark/benchmark.h>

static void
BM_AllocateImage(benchmark::State & state)
{
  using ImageType = itk::Image<float, 2>;
  ImageType::SizeType size;
  size.Fill(static_cast<itk::SizeValueType>(state.range(0)));
  ImageType::RegionType region;
  region.SetSize(size);
  for (auto _ : state)
  {
    auto image = ImageType::New();
    image->SetRegions(region);
    image->Allocate(true);
    benchmark::DoNotOptimize(image->GetBufferPointer());
  }
}
BENCHMARK(BM_AllocateImage)->Arg(64)->Arg(256);

BENCHMARK_MAIN();
