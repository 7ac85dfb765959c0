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

// Cost of one deformation step of the ACD engine against the size of the active front and of the grid.
//
// BM_SphereOnGrid/N/R: a sphere of radius R cells expanding at unit speed (5 time steps of 0.1 per
// deformation step, half a cell per step) on an N^3 grid. Equal R on different N shows whether the cost
// follows the grid; growing R on one N shows how it follows the front (elements grow as R^2).
// The counters report the active (swept) elements per step and how many are handled per second.
//
// BM_ShortPass/N/W/T: two dependent passes over N items of W units of arithmetic each (about 1 ns a unit),
// the shape of a deformation step's passes over its moving nodes, on T threads of the worker team (T = 1 runs
// them on the caller). One iteration is two passes; its time against T = 1 is what handing a pass to the team
// gains or costs.

#include "itkTSurfacesWorkerTeam.h"
#include "itkTopologyAdaptiveModel.h"

#include <benchmark/benchmark.h>

#include <cmath>

namespace
{
using Model = itk::TopologyAdaptiveModel<3>;

Model::Pointer
SeedSphere(std::uint64_t verticesPerAxis, double radius)
{
  itk::SimplicialGrid<3>                grid;
  itk::SimplicialGrid<3>::PointType     origin;
  itk::SimplicialGrid<3>::DirectionType direction;
  itk::SimplicialGrid<3>::VectorType    cell;
  origin.Fill(0.0);
  direction.SetIdentity();
  cell.Fill(1.0);
  grid.SetGeometry(origin, direction, cell, { verticesPerAxis, verticesPerAxis, verticesPerAxis });
  auto model = Model::New();
  model->SetGrid(grid);
  Model::PointType centre;
  centre.Fill(0.5 * static_cast<double>(verticesPerAxis - 1) + 0.123);
  model->SeedFromSpheres({ centre }, { radius });
  return model;
}

void
UnitNormalSpeed(const Model::ActiveFront & front, std::vector<Model::VectorType> & velocities)
{
  for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
  {
    velocities[i] = front.Normals[i];
  }
}

void
BM_SphereOnGrid(benchmark::State & state)
{
  const auto   vertices = static_cast<std::uint64_t>(state.range(0));
  const double radius = static_cast<double>(state.range(1));
  // Restart from the seed every few steps so that the front stays near radius R.
  constexpr unsigned int stepsPerSeed = 4;
  Model::Pointer         model;
  unsigned int           steps = 0;
  double                 elements = 0.0;
  for (auto _ : state)
  {
    if (steps % stepsPerSeed == 0)
    {
      state.PauseTiming();
      model = SeedSphere(vertices, radius);
      state.ResumeTiming();
    }
    const auto statistics = model->Deform(UnitNormalSpeed, 0.1, 5);
    elements += static_cast<double>(statistics.sweptElements);
    ++steps;
  }
  state.counters["grid_vertices"] = static_cast<double>(vertices * vertices * vertices);
  state.counters["active_elements"] = elements / steps;
  // Swept elements handled per second of deformation; its inverse is the cost per element and step.
  state.counters["elements_per_second"] = benchmark::Counter(elements, benchmark::Counter::kIsRate);
}
void
BM_ShortPass(benchmark::State & state)
{
  const auto         items = static_cast<std::size_t>(state.range(0));
  const auto         work = static_cast<int>(state.range(1));
  const auto         threads = static_cast<unsigned int>(state.range(2));
  const unsigned int previous = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  itk::TSurfacesDetail::WorkerTeam::Get().Start(threads);
  std::vector<double> positions(items, 1.0), velocities(items, 0.5), moved(items, 0.0);
  for (auto _ : state)
  {
    // The second pass reads what the first wrote, as the advance reads the velocities.
    itk::TSurfacesDetail::ForEachIndex(items, true, [&](std::size_t i) {
      double velocity = velocities[i];
      for (int unit = 0; unit < work; ++unit)
      {
        velocity = std::sqrt(velocity * velocity + 1.0) * 0.5;
      }
      moved[i] = positions[i] + 0.01 * velocity;
    });
    itk::TSurfacesDetail::ForEachIndex(items, true, [&](std::size_t i) {
      velocities[i] = 0.5 * (moved[i] - positions[i]) + 0.5;
      positions[i] = moved[i];
    });
    benchmark::DoNotOptimize(positions.data());
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(previous);
}
} // namespace

BENCHMARK(BM_ShortPass)->ArgsProduct({ { 300, 1000 }, { 1, 8, 32 }, { 1, 2 } })->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_SphereOnGrid)
  ->Args({ 64, 16 })
  ->Args({ 128, 16 })
  ->Args({ 256, 16 })
  ->Args({ 128, 32 })
  ->Args({ 256, 32 })
  ->Args({ 256, 64 })
  ->Iterations(12)
  ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
