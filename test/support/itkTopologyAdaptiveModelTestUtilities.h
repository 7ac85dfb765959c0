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
#ifndef itkTopologyAdaptiveModelTestUtilities_h
#define itkTopologyAdaptiveModelTestUtilities_h

// Shared by the engine tests: grids, velocity fields, the invariant check run after every step, and an
// independent point-in-mesh test.

#include "itkTSurfacesMeshMeasures.h"
#include "itkTopologyAdaptiveModel.h"
#include "itkTopologyAdaptiveModelInspector.h"
#include "itkTSurfaceModelToMesh.h"
#include "itkTSurfaceModelSeeding.h"

#include "gtest/gtest.h"

#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace TopologyAdaptiveTest
{

template <unsigned int D>
using Model = itk::TopologyAdaptiveModel<D>;
template <unsigned int D>
using Front = typename Model<D>::ActiveFront;
template <unsigned int D>
using Vectors = std::vector<typename Model<D>::VectorType>;

/** A grid of `vertices` per axis and cell size `cell`, optionally rotated about the origin. */
template <unsigned int D>
itk::SimplicialGrid<D>
MakeGrid(std::uint64_t vertices, double cell = 1.0, double rotation = 0.0, std::array<double, D> cellPerAxis = {})
{
  itk::SimplicialGrid<D>                     grid;
  typename itk::SimplicialGrid<D>::PointType origin;
  origin.Fill(0.0);
  typename itk::SimplicialGrid<D>::DirectionType direction;
  direction.SetIdentity();
  direction[0][0] = std::cos(rotation);
  direction[0][1] = -std::sin(rotation);
  direction[1][0] = std::sin(rotation);
  direction[1][1] = std::cos(rotation);
  typename itk::SimplicialGrid<D>::VectorType cellSize;
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    cellSize[axis] = cellPerAxis[axis] > 0.0 ? cellPerAxis[axis] : cell;
  }
  std::array<std::uint64_t, D> counts{};
  counts.fill(vertices);
  grid.SetGeometry(origin, direction, cellSize, counts);
  return grid;
}

/** Velocity = speed * outward normal. */
template <unsigned int D>
typename Model<D>::VelocityFunctionType
NormalSpeed(double speed)
{
  return [speed](const Front<D> & front, Vectors<D> & velocities) {
    for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
    {
      velocities[i] = front.Normals[i] * speed;
    }
  };
}

/** Velocity = speed(x) * outward normal. */
template <unsigned int D, typename TSpeed>
typename Model<D>::VelocityFunctionType
NormalSpeedField(TSpeed speed)
{
  return [speed](const Front<D> & front, Vectors<D> & velocities) {
    for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
    {
      velocities[i] = front.Normals[i] * speed(front.Positions[i]);
    }
  };
}

template <unsigned int D>
typename itk::TSurfacesMeshMeasures<D>::Measures
MeasuresOf(const Model<D> & model)
{
  const auto mesh = itk::TSurfaceModelToMesh<D>::Build(model);
  return itk::TSurfacesMeshMeasures<D>::Compute(mesh.GetPointer());
}

/** The engine's invariants (docs/engine.md), checked after every deformation step. */
template <unsigned int D>
::testing::AssertionResult
InvariantsHold(const Model<D> & model)
{
  const std::string engineProblems = itk::TopologyAdaptiveModelInspector<D>::CheckInvariants(model);
  if (!engineProblems.empty())
  {
    return ::testing::AssertionFailure() << "engine: " << engineProblems;
  }
  const auto measures = MeasuresOf(model);
  if (!measures.problem.empty() || !measures.closed || !measures.manifold || !measures.oriented)
  {
    return ::testing::AssertionFailure() << "mesh: " << measures.problem;
  }
  if (model.GetNumberOfElements() > 0 && !(measures.measure > 0.0))
  {
    return ::testing::AssertionFailure() << "mesh encloses a non-positive measure " << measures.measure;
  }
  return ::testing::AssertionSuccess();
}

/** Independent point-in-mesh test: even-odd ray casting along +x against the mesh's cells. Returns -1
 * when the point is too close to the mesh to decide with floating point. */
template <unsigned int D>
int
RayCastInside(const typename itk::TSurfaceModelToMesh<D>::MeshType * mesh, const typename Model<D>::PointType & point)
{
  unsigned int crossings = 0;
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    const auto * ids = it.Value()->GetPointIds();
    if constexpr (D == 2)
    {
      const auto a = mesh->GetPoint(ids[0]);
      const auto b = mesh->GetPoint(ids[1]);
      if ((a[1] > point[1]) == (b[1] > point[1]))
      {
        continue;
      }
      const double x = a[0] + (point[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
      if (std::abs(x - point[0]) < 1e-7)
      {
        return -1;
      }
      crossings += x > point[0] ? 1u : 0u;
    }
    else
    {
      const auto a = mesh->GetPoint(ids[0]);
      const auto b = mesh->GetPoint(ids[1]);
      const auto c = mesh->GetPoint(ids[2]);
      // Project onto the (y, z) plane: does the ray's foot lie in the projected triangle?
      auto edge = [&point](const auto & p, const auto & q) {
        return (q[1] - p[1]) * (point[2] - p[2]) - (q[2] - p[2]) * (point[1] - p[1]);
      };
      const double e0 = edge(a, b), e1 = edge(b, c), e2 = edge(c, a);
      if (std::abs(e0) < 1e-12 || std::abs(e1) < 1e-12 || std::abs(e2) < 1e-12)
      {
        if ((e0 >= 0) == (e1 >= 0) && (e1 >= 0) == (e2 >= 0))
        {
          return -1;
        }
        continue;
      }
      if (!((e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0)))
      {
        continue;
      }
      const auto normal = itk::CrossProduct(b - a, c - a);
      // The plane n . (x - a) = 0 solved for x along the ray.
      const double x = a[0] - (normal[1] * (point[1] - a[1]) + normal[2] * (point[2] - a[2])) / normal[0];
      if (std::abs(x - point[0]) < 1e-7)
      {
        return -1;
      }
      crossings += x > point[0] ? 1u : 0u;
    }
  }
  return static_cast<int>(crossings % 2);
}

/** Seeds two new models from the model's label image (voxel centres on the grid vertices) and from its mesh,
 * and checks that both reproduce its vertex labels exactly. */
template <unsigned int D>
void
ExpectSeedingReproducesTheModel(const Model<D> & model)
{
  using LabelImage = itk::Image<unsigned char, D>;
  auto                            labels = LabelImage::New();
  typename LabelImage::RegionType region;
  typename LabelImage::SizeType   size;
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    size[axis] = model.GetGrid().GetNumberOfVertices()[axis];
  }
  region.SetSize(size);
  labels->SetRegions(region);
  labels->Allocate();
  itk::TSurfaceModelToMesh<D>::Rasterize(model, labels.GetPointer());
  auto fromLabels = Model<D>::New();
  fromLabels->SetGrid(model.GetGrid());
  itk::TSurfaceModelSeeding<D>::FromLabelImage(*fromLabels, labels.GetPointer());
  ASSERT_TRUE(InvariantsHold(*fromLabels));
  auto fromMesh = Model<D>::New();
  fromMesh->SetGrid(model.GetGrid());
  const auto mesh = itk::TSurfaceModelToMesh<D>::Build(model);
  itk::TSurfaceModelSeeding<D>::FromMesh(*fromMesh, mesh.GetPointer(), 3);
  ASSERT_TRUE(InvariantsHold(*fromMesh));
  std::size_t inside = 0;
  for (std::uint64_t key = 0; key < model.GetGrid().GetTotalNumberOfVertices(); ++key)
  {
    const auto vertex = model.GetGrid().VertexIndexOf(key);
    const bool expected = model.GetVertexModel(vertex) != 0;
    ASSERT_EQ(fromLabels->GetVertexModel(vertex) != 0, expected);
    ASSERT_EQ(fromMesh->GetVertexModel(vertex), expected ? 3 : 0);
    inside += expected ? 1u : 0u;
  }
  EXPECT_GT(inside, 100u);
  EXPECT_EQ(MeasuresOf(*fromMesh).components, MeasuresOf(model).components);
}

/** Checks the coarse-to-fine copy of a model: the fine model keeps its invariants, every fine vertex has the
 * model the coarse model's exact inside test gives at its position, and every coarse node is also a fine node. */
template <unsigned int D>
::testing::AssertionResult
RefinementCopiesTheModel(const Model<D> & coarse, const Model<D> & fine)
{
  const auto invariants = InvariantsHold(fine);
  if (!invariants)
  {
    return invariants;
  }
  const auto & grid = fine.GetGrid();
  std::size_t  disagreements = 0;
  for (std::uint64_t key = 0; key < grid.GetTotalNumberOfVertices(); ++key)
  {
    const auto vertex = grid.VertexIndexOf(key);
    const auto point = grid.GridToPhysical(itk::SimplicialGrid<D>::ToGridPoint(vertex));
    disagreements += fine.GetVertexModel(vertex) != coarse.ModelAtPoint(point) ? 1 : 0;
  }
  if (disagreements > 0)
  {
    return ::testing::AssertionFailure() << disagreements << " fine vertices disagree with the coarse model";
  }
  // Fine nodes bucketed by their fine cell; a coarse node must have a fine node within the edge margin.
  std::map<std::array<std::int64_t, D>, std::vector<typename Model<D>::PointType>> buckets;
  auto bucketOf = [&grid](const typename Model<D>::PointType & point) {
    const auto                  g = grid.PhysicalToGrid(point);
    std::array<std::int64_t, D> bucket{};
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      bucket[axis] = static_cast<std::int64_t>(std::floor(g[axis]));
    }
    return bucket;
  };
  for (typename Model<D>::NodeIdentifier id = 0; id < fine.GetNodes().size(); ++id)
  {
    if (fine.GetNodes()[id].alive)
    {
      buckets[bucketOf(fine.GetNodePosition(id))].push_back(fine.GetNodePosition(id));
    }
  }
  double largestDistance = 0.0;
  for (typename Model<D>::NodeIdentifier id = 0; id < coarse.GetNodes().size(); ++id)
  {
    if (!coarse.GetNodes()[id].alive)
    {
      continue;
    }
    const auto point = coarse.GetNodePosition(id);
    double     nearest = std::numeric_limits<double>::infinity();
    auto       centre = bucketOf(point);
    for (unsigned int neighbour = 0; neighbour < (1u << (2 * D)); ++neighbour)
    {
      auto bucket = centre;
      bool valid = true;
      for (unsigned int axis = 0; axis < D; ++axis)
      {
        const unsigned int step = (neighbour >> (2 * axis)) & 3u;
        valid = valid && step < 3;
        bucket[axis] += static_cast<std::int64_t>(step) - 1;
      }
      const auto found = valid ? buckets.find(bucket) : buckets.end();
      if (found != buckets.end())
      {
        for (const auto & candidate : found->second)
        {
          nearest = std::min(nearest, point.EuclideanDistanceTo(candidate));
        }
      }
    }
    largestDistance = std::max(largestDistance, nearest);
  }
  // Nodes keep the edge margin (1e-3 cell) from the vertices, so a coarse node next to a midpoint may move by it.
  if (!(largestDistance <= 1.001e-3 * grid.GetCellSize()[0]))
  {
    return ::testing::AssertionFailure() << "a coarse node lies " << largestDistance << " from every fine node";
  }
  return ::testing::AssertionSuccess();
}

/** The topology numbers of a model's surface: its components, Euler characteristic and (2D) holes. */
template <unsigned int D>
std::array<long, 3>
TopologyNumbersOf(const Model<D> & model)
{
  const auto measures = MeasuresOf(model);
  return { static_cast<long>(measures.components), measures.eulerCharacteristic, static_cast<long>(measures.holes) };
}

/** Random unions of 3-8 balls, a few of them touching through necks thinner than a cell, seeded on a grid of
 * cell 2 and moved a little under a random normal speed, then copied onto the grid of cell 1 with and without
 * PreserveTopology. Asserts that every topology-preserving copy keeps the coarse surface's topology numbers and
 * the invariants, and keeps them while it grows on; returns how many of the exact (free) copies changed them. */
template <unsigned int D>
std::size_t
CountTopologyChangingCopies(unsigned int runs, std::uint32_t seed)
{
  std::mt19937                           random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t                            changedByExactCopies = 0;
  for (unsigned int run = 0; run < runs; ++run)
  {
    auto coarse = Model<D>::New();
    coarse->SetGrid(MakeGrid<D>(17, 2.0, 0.2));
    std::vector<typename Model<D>::PointType> centres;
    std::vector<double>                       radii;
    const unsigned int                        balls = 3 + run % 6;
    for (unsigned int b = 0; b < balls; ++b)
    {
      typename Model<D>::PointType centre;
      for (unsigned int axis = 0; axis < D; ++axis)
      {
        centre[axis] = 8.0 + 16.0 * unit(random);
      }
      centres.push_back(centre);
      radii.push_back(1.5 + 3.0 * unit(random));
    }
    coarse->SeedFromSpheres(centres, radii);
    std::array<double, 3> c{};
    for (double & value : c)
    {
      value = 2.0 * unit(random) - 1.0;
    }
    coarse->Deform(NormalSpeedField<D>([c](const typename Model<D>::PointType & p) {
                     return 0.6 * std::sin(c[0] * p[0] + c[1] * p[1] + 3.0 * c[2]);
                   }),
                   0.5,
                   2);
    const auto coarseTopology = TopologyNumbersOf(*coarse);
    for (const bool preserve : { false, true })
    {
      auto fine = Model<D>::New();
      fine->SetGrid(MakeGrid<D>(33, 1.0, 0.2));
      fine->SetPreserveTopology(preserve);
      fine->SeedFromCoarserModel(*coarse);
      if (!preserve)
      {
        changedByExactCopies += TopologyNumbersOf(*fine) != coarseTopology ? 1 : 0;
        continue;
      }
      EXPECT_TRUE(InvariantsHold(*fine)) << "run " << run;
      EXPECT_EQ(TopologyNumbersOf(*fine), coarseTopology) << "run " << run << ": the copy";
      for (int step = 0; step < 3; ++step)
      {
        fine->Deform(NormalSpeed<D>(1.0), 0.3, 2);
      }
      EXPECT_TRUE(InvariantsHold(*fine)) << "run " << run;
      EXPECT_EQ(TopologyNumbersOf(*fine), coarseTopology) << "run " << run << ": the copy grown on";
    }
  }
  return changedByExactCopies;
}

} // namespace TopologyAdaptiveTest

#endif
