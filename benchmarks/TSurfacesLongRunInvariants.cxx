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

// The engine's invariants over a long run of random deformation steps (issue 20; docs/engine.md lists the
// invariants): not a test of the suite, whose runs check 2 500 2D and 600 3D steps, but a program to run by hand.
//
//   TSurfacesLongRunInvariants [--steps-2d 100000] [--steps-3d 100000] [--seed 1]
//
// Runs of 250 (2D) or 100 (3D) deformation steps, each on a random grid (17-48 vertices a side, rotated in 2D,
// anisotropic cells), from 1-5 random seed balls, under a random smooth velocity field with a normal term of random
// and varying sign (the model grows, shrinks, merges and splits), a random time step and number of time steps;
// every other run preserves the topology. After every step the engine's invariants
// (TopologyAdaptiveModelInspector) and the mesh's (closed, manifold, oriented, positive measure) are checked; a
// topology-preserving run must also keep its starting components and holes (genus in 3D). The first violation ends the
// program with exit status 1 and names its run and step; otherwise it prints the figures and exits with 0.

#include "itkTopologyAdaptiveModelTestUtilities.h"

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>

namespace
{

using namespace TopologyAdaptiveTest;

struct Figures
{
  std::size_t steps{ 0 };
  std::size_t runs{ 0 };
  std::size_t preservingRuns{ 0 };
  std::size_t mostNodes{ 0 };
  std::size_t vanished{ 0 };
  double      seconds{ 0.0 };
};

/** A random smooth field: sinusoids of the position plus a normal speed whose sign varies along the front. */
template <unsigned int D>
typename Model<D>::VelocityFunctionType
RandomVelocity(std::mt19937 & random)
{
  std::uniform_real_distribution<double> symmetric(-1.0, 1.0);
  std::array<double, 4 * D + 4>          c{};
  for (double & value : c)
  {
    value = symmetric(random);
  }
  return [c](const Front<D> & front, Vectors<D> & velocities) {
    for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
    {
      const auto &                  p = front.Positions[i];
      typename Model<D>::VectorType v;
      double                        phase = c[4 * D];
      for (unsigned int axis = 0; axis < D; ++axis)
      {
        const unsigned int other = (axis + 1) % D;
        v[axis] = c[4 * axis] * std::sin(0.4 * c[4 * axis + 1] * p[other] + c[4 * axis + 2]) +
                  c[4 * axis + 3] * std::cos(0.3 * p[axis]);
        phase += c[4 * D + 1] * p[axis];
      }
      velocities[i] = v * 1.5 + front.Normals[i] * (c[4 * D + 2] + 0.6 * std::sin(c[4 * D + 3] * phase));
    }
  };
}

/** A random grid: its vertices a side, cell sizes and rotation (2D). */
template <unsigned int D>
struct RandomGrid
{
  explicit RandomGrid(std::mt19937 & random)
  {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    vertices = D == 2 ? 25 + random() % 24 : 17 + random() % 9;
    for (double & cell : cells)
    {
      cell = 0.8 + 0.4 * unit(random);
    }
    rotation = D == 2 ? 0.5 * unit(random) : 0.0;
  }

  itk::SimplicialGrid<D>
  Grid() const
  {
    return MakeGrid<D>(vertices, 1.0, rotation, cells);
  }

  /** A random point at least four cells inside the domain. */
  typename Model<D>::PointType
  InnerPoint(std::mt19937 & random) const
  {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::array<double, D>                  local{};
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      local[axis] = cells[axis] * (4.0 + static_cast<double>(vertices - 9) * unit(random));
    }
    typename Model<D>::PointType point;
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      point[axis] = local[axis];
    }
    point[0] = std::cos(rotation) * local[0] - std::sin(rotation) * local[1];
    point[1] = std::sin(rotation) * local[0] + std::cos(rotation) * local[1];
    return point;
  }

  std::uint64_t         vertices{ 0 };
  std::array<double, D> cells{};
  double                rotation{ 0.0 };
};

/** One run; returns false, after printing it, at the first violated invariant. */
template <unsigned int D>
bool
RunOnce(std::mt19937 & random, std::size_t run, std::size_t steps, bool preserve, Figures & figures)
{
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const RandomGrid<D>                    grid(random);
  auto                                   model = Model<D>::New();
  model->SetGrid(grid.Grid());
  model->SetPreserveTopology(preserve);
  std::vector<typename Model<D>::PointType> centres;
  std::vector<double>                       radii;
  for (unsigned int s = 0, seeds = 1 + random() % 5; s < seeds; ++s)
  {
    centres.push_back(grid.InnerPoint(random));
    radii.push_back(1.5 + 3.0 * unit(random));
  }
  model->SeedFromSpheres(centres, radii);
  const auto topologyOf = [&model] {
    const auto measures = MeasuresOf(*model);
    return std::make_pair(measures.components, measures.holes);
  };
  const auto         startTopology = topologyOf();
  const auto         velocity = RandomVelocity<D>(random);
  const double       timeStep = 0.1 + 0.2 * unit(random);
  const unsigned int timeSteps = 2 + random() % 4;
  for (std::size_t step = 0; step < steps; ++step)
  {
    model->Deform(velocity, timeStep, timeSteps);
    ++figures.steps;
    figures.mostNodes = std::max<std::size_t>(figures.mostNodes, model->GetNumberOfNodes());
    const auto invariants = InvariantsHold(*model);
    const bool keptTopology = !preserve || topologyOf() == startTopology;
    if (!invariants || !keptTopology)
    {
      std::cout << D << "D run " << run << " step " << step << (preserve ? " (preserving)" : "") << ": "
                << (invariants ? "the components or holes changed" : invariants.message()) << std::endl;
      return false;
    }
    if (model->GetNumberOfElements() == 0)
    {
      ++figures.vanished;
      break;
    }
  }
  return true;
}

template <unsigned int D>
bool
RunMany(std::size_t totalSteps, unsigned int seed, Figures & figures)
{
  std::mt19937      random(seed + D);
  const std::size_t stepsPerRun = D == 2 ? 250 : 100;
  const auto        start = std::chrono::steady_clock::now();
  for (std::size_t run = 0; figures.steps < totalSteps; ++run)
  {
    const bool preserve = run % 2 == 1;
    figures.preservingRuns += preserve ? 1 : 0;
    ++figures.runs;
    if (!RunOnce<D>(random, run, std::min(stepsPerRun, totalSteps - figures.steps), preserve, figures))
    {
      return false;
    }
  }
  figures.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

void
Print(unsigned int dimension, const Figures & figures)
{
  std::cout << dimension << "D: " << figures.steps << " deformation steps in " << figures.runs << " runs ("
            << figures.preservingRuns << " preserving the topology, " << figures.vanished
            << " ended when the model vanished), most nodes " << figures.mostNodes << ", " << figures.seconds
            << " s: every invariant held after every step" << std::endl;
}

std::size_t
WholeNumber(const std::string & flag, const char * text)
{
  char *     end = nullptr;
  const auto value = std::strtoull(text, &end, 10);
  if (end == text || *end != '\0')
  {
    std::cerr << "TSurfacesLongRunInvariants: " << flag << " expects a whole number, got '" << text << "'\n";
    std::exit(2);
  }
  return value;
}

} // namespace

int
main(int argc, char * argv[])
{
  std::size_t  steps2D = 100000, steps3D = 100000;
  unsigned int seed = 1;
  for (int a = 1; a < argc; ++a)
  {
    const std::string flag = argv[a];
    if (a + 1 >= argc)
    {
      std::cerr << "usage: TSurfacesLongRunInvariants [--steps-2d N] [--steps-3d N] [--seed S]\n";
      return 2;
    }
    if (flag == "--steps-2d")
      steps2D = WholeNumber(flag, argv[++a]);
    else if (flag == "--steps-3d")
      steps3D = WholeNumber(flag, argv[++a]);
    else if (flag == "--seed")
      seed = static_cast<unsigned int>(WholeNumber(flag, argv[++a]));
    else
    {
      std::cerr << "TSurfacesLongRunInvariants: unknown option '" << flag << "'\n";
      return 2;
    }
  }
  Figures figures2D, figures3D;
  if (!RunMany<2>(steps2D, seed, figures2D))
  {
    return 1;
  }
  Print(2, figures2D);
  if (!RunMany<3>(steps3D, seed, figures3D))
  {
    return 1;
  }
  Print(3, figures3D);
  return 0;
}
