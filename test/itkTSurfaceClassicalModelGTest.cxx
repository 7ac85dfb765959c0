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

// Conversion to the classical model and back (issue 16, item 6; thesis 5.1.4, 6.2.2): the nodes of a T-snake /
// T-surface evolved without the grid, and a closed mesh with an inside point turned back into a model.

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkPhantomImageSource.h"
#include "itkPhantomShapeCatalogue.h"
#include "itkTSurfaceClassicalModelMeshFilter.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceImageToMeshFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfaceModelSeeding.h"
#include "itkTSurfaceModelToMesh.h"
#include "itkTSurfacesMeshMeasures.h"

#include "itkLabelImageOverlap.h"

#include "gtest/gtest.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>

namespace
{
template <unsigned int D>
using FloatImage = itk::Image<float, D>;
template <unsigned int D>
using MaskImage = itk::Image<unsigned char, D>;
template <unsigned int D>
using MeshType = itk::Mesh<double, D>;
template <unsigned int D>
using Classical = itk::TSurfaceClassicalModelMeshFilter<MeshType<D>>;

constexpr double Pi = 3.14159265358979323846;

/** A regular polygon of `nodes` nodes and radius `radius` around (20, 20), counter-clockwise. */
MeshType<2>::Pointer
RegularPolygon(unsigned int nodes, double radius)
{
  auto mesh = MeshType<2>::New();
  for (unsigned int i = 0; i < nodes; ++i)
  {
    MeshType<2>::PointType point;
    point[0] = 20.0 + radius * std::cos(2.0 * Pi * i / nodes);
    point[1] = 20.0 + radius * std::sin(2.0 * Pi * i / nodes);
    mesh->SetPoint(i, point);
  }
  for (unsigned int i = 0; i < nodes; ++i)
  {
    MeshType<2>::CellAutoPointer line;
    line.TakeOwnership(new itk::LineCell<MeshType<2>::CellType>);
    line->SetPointId(0, i);
    line->SetPointId(1, (i + 1) % nodes);
    mesh->SetCell(i, line);
  }
  return mesh;
}

/** The coefficient of variation (deviation / mean) of the lengths of the mesh's element edges, each edge once. */
template <unsigned int D>
double
EdgeLengthVariation(const MeshType<D> * mesh)
{
  std::map<std::pair<std::size_t, std::size_t>, double> lengths;
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    const auto * cell = it.Value();
    for (unsigned int k = 0; k < cell->GetNumberOfPoints(); ++k)
    {
      const std::size_t a = cell->GetPointIds()[k];
      const std::size_t b = cell->GetPointIds()[(k + 1) % cell->GetNumberOfPoints()];
      lengths[{ std::min(a, b), std::max(a, b) }] = mesh->GetPoint(a).EuclideanDistanceTo(mesh->GetPoint(b));
    }
  }
  double sum = 0.0, squares = 0.0;
  for (const auto & entry : lengths)
  {
    sum += entry.second;
    squares += entry.second * entry.second;
  }
  const double n = static_cast<double>(lengths.size());
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, squares / n - mean * mean)) / mean;
}

/** 2D: the pixels whose centres lie inside the closed loops (even-odd), independent of the module's code. */
MaskImage<2>::Pointer
RasterizeLoops(const MeshType<2> * mesh, const MaskImage<2> * like)
{
  auto mask = MaskImage<2>::New();
  mask->CopyInformation(like);
  mask->SetRegions(like->GetBufferedRegion());
  mask->Allocate();
  itk::ImageRegionConstIteratorWithIndex<MaskImage<2>> pixel(like, like->GetBufferedRegion());
  for (; !pixel.IsAtEnd(); ++pixel)
  {
    MaskImage<2>::PointType p;
    like->TransformIndexToPhysicalPoint(pixel.GetIndex(), p);
    bool inside = false;
    for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
    {
      const auto a = mesh->GetPoint(it.Value()->GetPointIds()[0]);
      const auto b = mesh->GetPoint(it.Value()->GetPointIds()[1]);
      if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
      {
        inside = !inside;
      }
    }
    mask->SetPixel(pixel.GetIndex(), inside ? 1 : 0);
  }
  return mask;
}

/** The voxels of `mask` whose box of half-width `radius` lies wholly in it. */
template <unsigned int D>
typename MaskImage<D>::Pointer
DeepInside(const MaskImage<D> * mask, int radius)
{
  auto deep = MaskImage<D>::New();
  deep->CopyInformation(mask);
  deep->SetRegions(mask->GetBufferedRegion());
  deep->Allocate();
  deep->FillBuffer(0);
  const auto                                           region = mask->GetBufferedRegion();
  itk::ImageRegionConstIteratorWithIndex<MaskImage<D>> pixel(mask, region);
  for (; !pixel.IsAtEnd(); ++pixel)
  {
    bool all = pixel.Get() != 0;
    for (int k = 0; all && k < static_cast<int>(std::pow(2 * radius + 1, D)); ++k)
    {
      auto index = pixel.GetIndex();
      int  code = k;
      for (unsigned int axis = 0; axis < D; ++axis)
      {
        index[axis] += code % (2 * radius + 1) - radius;
        code /= 2 * radius + 1;
      }
      all = region.IsInside(index) && mask->GetPixel(index) != 0;
    }
    deep->SetPixel(pixel.GetIndex(), all ? 1 : 0);
  }
  return deep;
}

/** Writes the loops' points, one "x,y,loop" line each in loop order, for docs/images/make_pictures.py. */
void
WriteLoops(const MeshType<2> * mesh, const std::string & path)
{
  std::ofstream                      file(path);
  std::map<std::size_t, std::size_t> next;
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    next[it.Value()->GetPointIds()[0]] = it.Value()->GetPointIds()[1];
  }
  std::size_t loop = 0;
  while (!next.empty())
  {
    std::size_t point = next.begin()->first;
    while (next.count(point) != 0)
    {
      file << mesh->GetPoint(point)[0] << ',' << mesh->GetPoint(point)[1] << ',' << loop << '\n';
      const std::size_t following = next[point];
      next.erase(point);
      point = following;
    }
    ++loop;
  }
}

template <unsigned int D>
struct Segmentation
{
  typename FloatImage<D>::Pointer                                         image;
  typename MaskImage<D>::Pointer                                          truth;
  typename itk::TSurfaceInflationSpeedImageFilter<FloatImage<D>>::Pointer speed;
  typename itk::TSurfaceEdgePotentialImageFilter<FloatImage<D>>::Pointer  edge;
  typename MeshType<D>::Pointer                                           mesh;
  typename MaskImage<D>::Pointer                                          labels;
};

/** A catalogue phantom of `size` voxels per axis (noise 10, blur 1) segmented by the pipeline with default weights
 * from seeds at the truth's deep inside (the voxels whose whole box of half-width 3 is inside). */
template <unsigned int D>
Segmentation<D>
Segment(const std::string & name, unsigned int size, int seedDepth = 3)
{
  using Source = itk::PhantomImageSource<FloatImage<D>>;
  typename itk::PhantomShape<D>::PointType  origin;
  typename itk::PhantomShape<D>::VectorType extent;
  origin.Fill(0.0);
  extent.Fill(static_cast<double>(size - 1));
  auto                             source = Source::New();
  typename FloatImage<D>::SizeType imageSize;
  imageSize.Fill(size);
  source->SetSize(imageSize);
  source->SetShape(itk::PhantomShapeCatalogue<D>::ByName(name, origin, extent).shape);
  source->SetBlurSigma(1.0);
  source->SetNoiseStandardDeviation(10.0);
  source->SetRandomSeed(23);
  source->Update();
  Segmentation<D> result;
  result.image = source->GetOutput();
  result.truth = source->GetMask();
  result.speed = itk::TSurfaceInflationSpeedImageFilter<FloatImage<D>>::New();
  result.speed->SetInput(result.image);
  result.speed->SetMean(200.0);
  result.speed->SetStandardDeviation(10.0);
  result.speed->SetK(2.5);
  result.speed->SetSmoothingSigma(1.0);
  result.edge = itk::TSurfaceEdgePotentialImageFilter<FloatImage<D>>::New();
  result.edge->SetInput(result.image);
  result.edge->SetSigma(1.0);
  auto evolution = itk::TSurfaceImageToMeshFilter<FloatImage<D>>::New();
  evolution->SetInput(result.speed->GetOutput());
  evolution->SetEdgeForceImage(result.edge->GetOutput());
  evolution->SetEdgePotentialImage(result.edge->GetPotential());
  evolution->SetSeedMask(DeepInside<D>(result.truth, seedDepth));
  evolution->Update();
  result.mesh = evolution->GetOutput();
  result.labels = evolution->GetLabelImage();
  return result;
}

/** One physical point deep inside each connected piece of the truth is more than the tests need: the first voxel
 * of the deep inside, in index order. */
template <unsigned int D>
typename itk::Point<double, D>
FirstDeepPoint(const MaskImage<D> * mask, int radius)
{
  const auto                                           deep = DeepInside<D>(mask, radius);
  itk::ImageRegionConstIteratorWithIndex<MaskImage<D>> pixel(deep, deep->GetBufferedRegion());
  for (; !pixel.IsAtEnd(); ++pixel)
  {
    if (pixel.Get() != 0)
    {
      itk::Point<double, D> point;
      deep->TransformIndexToPhysicalPoint(pixel.GetIndex(), point);
      return point;
    }
  }
  throw std::runtime_error("no deep inside voxel");
}

/** A model on the image's grid (cell = spacing) seeded from the mesh and inside points, and its mesh again. */
template <unsigned int D>
typename itk::TopologyAdaptiveModel<D>::Pointer
ModelFromMesh(const MaskImage<D> * like, const MeshType<D> * mesh, const std::vector<itk::Point<double, D>> & points)
{
  itk::SimplicialGrid<D>       grid;
  std::array<std::uint64_t, D> size{};
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    size[axis] = like->GetBufferedRegion().GetSize(axis);
  }
  grid.SetFromImageGeometry(like->GetOrigin(), like->GetSpacing(), like->GetDirection(), size, like->GetSpacing());
  auto model = itk::TopologyAdaptiveModel<D>::New();
  model->SetGrid(grid);
  itk::TSurfaceModelSeeding<D>::FromMeshAndInsidePoints(*model, mesh, points);
  return model;
}

template <unsigned int D>
typename MeshType<D>::Pointer
ToClassical(const Segmentation<D> & segmentation, unsigned int steps)
{
  auto classical = Classical<D>::New();
  classical->SetInput(segmentation.mesh);
  classical->SetSpeedImage(segmentation.speed->GetOutput());
  classical->SetEdgeForceImage(segmentation.edge->GetOutput());
  classical->SetEdgePotentialImage(segmentation.edge->GetPotential());
  classical->SetNumberOfTimeSteps(steps);
  classical->Update();
  return classical->GetOutput();
}
} // namespace

TEST(TSurfaceClassicalModel, ACircleUnderTheInternalForcesFollowsTheClosedForm)
{
  constexpr unsigned int nodes = 48;
  constexpr double       radius = 10.0;
  const double           theta = 2.0 * Pi / nodes;
  const double           rest = 2.0 * radius * std::sin(theta / 2.0);
  auto                   radiusOf = [](const MeshType<2> * mesh, unsigned int i) {
    const auto p = mesh->GetPoint(i);
    return std::hypot(p[0] - 20.0, p[1] - 20.0);
  };
  // Tension alone: every element has the rest length, so nothing moves.
  {
    auto filter = Classical<2>::New();
    filter->SetInput(RegularPolygon(nodes, radius));
    filter->SetTension(0.5);
    filter->SetRigidity(0.0);
    filter->SetTimeStep(0.1);
    filter->SetNumberOfTimeSteps(100);
    filter->Update();
    for (unsigned int i = 0; i < nodes; ++i)
    {
      EXPECT_NEAR(radiusOf(filter->GetOutput(), i), radius, 1e-5); // the mesh's coordinates are floats
    }
  }
  // Rigidity alone, on 12 nodes: each step scales the radius by 1 - dt (b / l) (1 - cos theta)^2; the polygon stays
  // regular.
  {
    const double coarse = 2.0 * Pi / 12.0;
    const double coarseRest = 2.0 * radius * std::sin(coarse / 2.0);
    auto         filter = Classical<2>::New();
    filter->SetInput(RegularPolygon(12, radius));
    filter->SetTension(0.0);
    filter->SetRigidity(0.4);
    filter->SetTimeStep(0.5);
    filter->SetNumberOfTimeSteps(400);
    filter->Update();
    const double factor = 1.0 - 0.5 * (0.4 / coarseRest) * std::pow(1.0 - std::cos(coarse), 2.0);
    const double expected = radius * std::pow(factor, 400.0);
    std::cout << "[ figure ] rigidity alone, 400 steps: radius " << radiusOf(filter->GetOutput(), 0) << ", closed form "
              << expected << std::endl;
    EXPECT_LT(expected, radius - 1.0);
    for (unsigned int i = 0; i < 12; ++i)
    {
      EXPECT_NEAR(radiusOf(filter->GetOutput(), i), expected, 1e-5 * radius);
    }
  }
  // Both, with the automatic step: the radius settles where the springs' push balances the rigidity's pull,
  // r* = r0 4 a s^2 / (4 a s^2 + (b / l) (1 - cos theta)^2), s = sin(theta / 2).
  {
    auto filter = Classical<2>::New();
    filter->SetInput(RegularPolygon(nodes, radius));
    filter->SetTension(0.5);
    filter->SetRigidity(0.4);
    filter->SetNumberOfTimeSteps(12000);
    filter->Update();
    const double s2 = std::pow(std::sin(theta / 2.0), 2.0);
    const double bend = (0.4 / rest) * std::pow(1.0 - std::cos(theta), 2.0);
    const double settled = radius * 4.0 * 0.5 * s2 / (4.0 * 0.5 * s2 + bend);
    std::cout << "[ figure ] tension and rigidity, automatic dt " << filter->GetTimeStepUsed() << ": radius "
              << radiusOf(filter->GetOutput(), 0) << ", equilibrium " << settled << std::endl;
    EXPECT_GT(filter->GetTimeStepUsed(), 0.0);
    EXPECT_NEAR(radiusOf(filter->GetOutput(), 0), settled, 1e-4 * radius);
    EXPECT_LT(settled, radius - 0.01);
  }
}

TEST(TSurfaceClassicalModel, NodesSpreadEvenlyWhileTheShapeStays2D)
{
  for (const std::string name : { "Blobs", "Annulus", "ShapeWithHoles" })
  {
    const auto   segmentation = Segment<2>(name, 64);
    const auto   classical = ToClassical<2>(segmentation, 200);
    const double before = EdgeLengthVariation<2>(segmentation.mesh);
    const double after = EdgeLengthVariation<2>(classical);
    const double diceBefore =
      itk::LabelImageDice(RasterizeLoops(segmentation.mesh, segmentation.truth), segmentation.truth);
    const double diceAfter = itk::LabelImageDice(RasterizeLoops(classical, segmentation.truth), segmentation.truth);
    const auto   measuresBefore = itk::TSurfacesMeshMeasures<2>::Compute(segmentation.mesh);
    const auto   measuresAfter = itk::TSurfacesMeshMeasures<2>::Compute(classical);
    std::cout << "[ figure ] 2D " << name << ": edge length variation " << before << " -> " << after << " ("
              << before / after << "x), Dice " << diceBefore << " -> " << diceAfter << ", area "
              << measuresBefore.measure << " -> " << measuresAfter.measure << std::endl;
    WriteLoops(segmentation.mesh, std::string(TSurfaces_TEST_OUTPUT_DIR) + "/classical_" + name + "_before.csv");
    WriteLoops(classical, std::string(TSurfaces_TEST_OUTPUT_DIR) + "/classical_" + name + "_after.csv");
    EXPECT_LT(after, before / 1.8) << name;
    EXPECT_GT(diceAfter, 0.96) << name;
    EXPECT_GT(diceAfter, diceBefore - 0.02) << name;
    EXPECT_EQ(measuresAfter.components, measuresBefore.components);
    EXPECT_TRUE(measuresAfter.closed && measuresAfter.oriented);
  }
}

TEST(TSurfaceClassicalModel, NodesSpreadEvenlyWhileTheShapeStays3D)
{
  const auto   segmentation = Segment<3>("Sphere", 40);
  const auto   classical = ToClassical<3>(segmentation, 200);
  const double before = EdgeLengthVariation<3>(segmentation.mesh);
  const double after = EdgeLengthVariation<3>(classical);
  const auto   measuresBefore = itk::TSurfacesMeshMeasures<3>::Compute(segmentation.mesh);
  const auto   measuresAfter = itk::TSurfacesMeshMeasures<3>::Compute(classical);
  double       truthVolume = 0.0;
  itk::ImageRegionConstIterator<MaskImage<3>> voxel(segmentation.truth, segmentation.truth->GetBufferedRegion());
  for (; !voxel.IsAtEnd(); ++voxel)
  {
    truthVolume += voxel.Get() != 0 ? 1.0 : 0.0;
  }
  // Back on the grid, the converted surface's label image against the truth.
  const auto model = ModelFromMesh<3>(segmentation.truth, classical, { FirstDeepPoint<3>(segmentation.truth, 3) });
  auto       labels = MaskImage<3>::New();
  labels->CopyInformation(segmentation.truth);
  labels->SetRegions(segmentation.truth->GetBufferedRegion());
  labels->Allocate();
  itk::TSurfaceModelToMesh<3>::Rasterize(*model, labels.GetPointer());
  const double dice = itk::LabelImageDice(labels, segmentation.truth);
  std::cout << "[ figure ] 3D sphere: edge length variation " << before << " -> " << after << " (" << before / after
            << "x), volume " << measuresBefore.measure << " -> " << measuresAfter.measure << " (truth " << truthVolume
            << "), Dice after the round trip " << dice << std::endl;
  EXPECT_LT(after, before / 2.0);
  EXPECT_NEAR(measuresAfter.measure, measuresBefore.measure, 0.01 * measuresBefore.measure);
  EXPECT_NEAR(measuresAfter.measure, truthVolume, 0.08 * truthVolume);
  EXPECT_TRUE(measuresAfter.closed && measuresAfter.manifold && measuresAfter.oriented);
  EXPECT_EQ(measuresAfter.eulerCharacteristic, 2);
  EXPECT_GT(dice, 0.93);
}

TEST(TSurfaceClassicalModel, MeshToGridToMeshKeepsTopologyAndMeasure)
{
  // 2D annulus (one contour and one hole), 3D torus (genus 1); the T-snake's own mesh and its classical form.
  {
    const auto segmentation = Segment<2>("Annulus", 64);
    const auto classical = ToClassical<2>(segmentation, 200);
    for (const auto * mesh : { segmentation.mesh.GetPointer(), classical.GetPointer() })
    {
      const auto model = ModelFromMesh<2>(segmentation.truth, mesh, { FirstDeepPoint<2>(segmentation.truth, 2) });
      const auto before = itk::TSurfacesMeshMeasures<2>::Compute(mesh);
      const auto after = itk::TSurfacesMeshMeasures<2>::Compute(itk::TSurfaceModelToMesh<2>::Build(*model));
      std::cout << "[ figure ] 2D annulus round trip: contours " << before.components << " -> " << after.components
                << ", holes " << before.holes << " -> " << after.holes << ", area " << before.measure << " -> "
                << after.measure << std::endl;
      EXPECT_EQ(after.components, before.components);
      EXPECT_EQ(after.holes, before.holes);
      EXPECT_EQ(after.holes, 1u);
      EXPECT_NEAR(after.measure, before.measure, 0.03 * before.measure);
    }
  }
  {
    const auto segmentation = Segment<3>("Torus", 48, 1);
    const auto classical = ToClassical<3>(segmentation, 100);
    for (const auto * mesh : { segmentation.mesh.GetPointer(), classical.GetPointer() })
    {
      const auto model = ModelFromMesh<3>(segmentation.truth, mesh, { FirstDeepPoint<3>(segmentation.truth, 1) });
      const auto before = itk::TSurfacesMeshMeasures<3>::Compute(mesh);
      const auto after = itk::TSurfacesMeshMeasures<3>::Compute(itk::TSurfaceModelToMesh<3>::Build(*model));
      std::cout << "[ figure ] 3D torus round trip: components " << before.components << " -> " << after.components
                << ", genus " << before.holes << " -> " << after.holes << ", volume " << before.measure << " -> "
                << after.measure << std::endl;
      EXPECT_EQ(after.components, before.components);
      EXPECT_EQ(after.holes, before.holes);
      EXPECT_EQ(after.holes, 1u);
      EXPECT_NEAR(after.measure, before.measure, 0.05 * before.measure);
    }
  }
}

TEST(TSurfaceClassicalModel, TheInsidePointChoosesTheRegionOfASnakeThatCrossesItself)
{
  // A loop wound twice around (20, 20), radius 8 then 10: even-odd counts two crossings inside the inner turn and
  // so takes the disc for outside; the inside point takes the disc the user points at.
  auto                   mesh = MeshType<2>::New();
  constexpr unsigned int nodes = 120;
  for (unsigned int i = 0; i < nodes; ++i)
  {
    const double           angle = 4.0 * Pi * i / nodes;
    const double           r = 8.0 + 2.0 * std::sin(Pi * i / nodes);
    MeshType<2>::PointType point;
    point[0] = 20.0 + r * std::cos(angle);
    point[1] = 20.0 + r * std::sin(angle);
    mesh->SetPoint(i, point);
    MeshType<2>::CellAutoPointer line;
    line.TakeOwnership(new itk::LineCell<MeshType<2>::CellType>);
    line->SetPointId(0, i);
    line->SetPointId(1, (i + 1) % nodes);
    mesh->SetCell(i, line);
  }
  auto like = MaskImage<2>::New();
  like->SetRegions(MaskImage<2>::SizeType{ { 41, 41 } });
  itk::Point<double, 2> centre;
  centre.Fill(20.0);
  const auto pointed = ModelFromMesh<2>(like, mesh, { centre });
  auto       evenOdd = itk::TopologyAdaptiveModel<2>::New();
  evenOdd->SetGrid(pointed->GetGrid());
  itk::TSurfaceModelSeeding<2>::FromMesh(*evenOdd, mesh);
  const double area = itk::TSurfacesMeshMeasures<2>::Compute(itk::TSurfaceModelToMesh<2>::Build(*pointed)).measure;
  std::cout << "[ figure ] doubly wound loop: burned vertices with the inside point "
            << pointed->GetNumberOfBurnedVertices() << " (area " << area << "), by even-odd "
            << evenOdd->GetNumberOfBurnedVertices() << std::endl;
  // The inner turn's disc: its radius runs from 8 to 9 over the first turn.
  EXPECT_GT(area, Pi * 8.0 * 8.0 * 0.9);
  EXPECT_LT(area, Pi * 9.0 * 9.0 * 1.05);
  EXPECT_LT(evenOdd->GetNumberOfBurnedVertices(), pointed->GetNumberOfBurnedVertices() / 2);
  // A point outside every loop reaches the border, and a point off the grid is refused.
  itk::Point<double, 2> outside;
  outside.Fill(2.0);
  EXPECT_THROW(ModelFromMesh<2>(like, mesh, { outside }), itk::ExceptionObject);
  outside.Fill(-5.0);
  EXPECT_THROW(ModelFromMesh<2>(like, mesh, { outside }), itk::ExceptionObject);
}

TEST(TSurfaceClassicalModel, BadMeshesAndParametersGiveOneClearError)
{
  // An open curve: a polygon's points joined by all segments but the last.
  const auto polygon = RegularPolygon(12, 5.0);
  auto       open = MeshType<2>::New();
  open->SetPoints(polygon->GetPoints());
  for (unsigned int i = 0; i + 1 < 12; ++i)
  {
    MeshType<2>::CellAutoPointer line;
    line.TakeOwnership(new itk::LineCell<MeshType<2>::CellType>);
    line->SetPointId(0, i);
    line->SetPointId(1, i + 1);
    open->SetCell(i, line);
  }
  auto filter = Classical<2>::New();
  filter->SetInput(open);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  // An empty mesh.
  auto empty = Classical<2>::New();
  empty->SetInput(MeshType<2>::New());
  EXPECT_THROW(empty->Update(), itk::ExceptionObject);
  // A surface with a hole: one triangle of a tetrahedron missing.
  auto surface = MeshType<3>::New();
  for (unsigned int i = 0; i < 4; ++i)
  {
    MeshType<3>::PointType point;
    point.Fill(0.0);
    if (i > 0)
    {
      point[i - 1] = 1.0;
    }
    surface->SetPoint(i, point);
  }
  const unsigned int faces[3][3] = { { 0, 2, 1 }, { 0, 1, 3 }, { 0, 3, 2 } };
  for (unsigned int f = 0; f < 3; ++f)
  {
    MeshType<3>::CellAutoPointer triangle;
    triangle.TakeOwnership(new itk::TriangleCell<MeshType<3>::CellType>);
    for (unsigned int k = 0; k < 3; ++k)
    {
      triangle->SetPointId(k, faces[f][k]);
    }
    surface->SetCell(f, triangle);
  }
  auto surfaceFilter = Classical<3>::New();
  surfaceFilter->SetInput(surface);
  EXPECT_THROW(surfaceFilter->Update(), itk::ExceptionObject);
  // Values outside the parameter table.
  auto negative = Classical<2>::New();
  negative->SetInput(RegularPolygon(12, 5.0));
  negative->SetTension(-1.0);
  EXPECT_THROW(negative->Update(), itk::ExceptionObject);
  auto noDamping = Classical<2>::New();
  noDamping->SetInput(RegularPolygon(12, 5.0));
  noDamping->SetDamping(0.0);
  EXPECT_THROW(noDamping->Update(), itk::ExceptionObject);
}

TEST(TSurfaceClassicalModel, MembersStartAtTheTableDefaultsAndValuesOutsideItAreRefused)
{
  using Id = itk::TSurfaceParameters::Id;
  using Parameters = itk::TSurfaceParameters;
  using Filter = Classical<2>;
  struct Accessor
  {
    Id                                    identifier;
    std::function<double(const Filter &)> get;
    std::function<void(Filter &, double)> set;
  };
  const std::vector<Accessor> accessors = {
    { Id::ClassicalTension,
      [](const Filter & f) { return f.GetTension(); },
      [](Filter & f, double v) { f.SetTension(v); } },
    { Id::ClassicalRigidity,
      [](const Filter & f) { return f.GetRigidity(); },
      [](Filter & f, double v) { f.SetRigidity(v); } },
    { Id::ClassicalEdgeWeight,
      [](const Filter & f) { return f.GetEdgeWeight(); },
      [](Filter & f, double v) { f.SetEdgeWeight(v); } },
    { Id::ClassicalInflationWeight,
      [](const Filter & f) { return f.GetInflationWeight(); },
      [](Filter & f, double v) { f.SetInflationWeight(v); } },
    { Id::ClassicalDamping,
      [](const Filter & f) { return f.GetDamping(); },
      [](Filter & f, double v) { f.SetDamping(v); } },
    { Id::ClassicalTimeStep,
      [](const Filter & f) { return f.GetTimeStep(); },
      [](Filter & f, double v) { f.SetTimeStep(v); } },
  };
  for (const auto & accessor : accessors)
  {
    const auto & entry = Parameters::Get(accessor.identifier);
    EXPECT_EQ(std::string(entry.Filter), "TSurfaceClassicalModelMeshFilter");
    EXPECT_EQ(accessor.get(*Filter::New()), entry.Default) << entry.Name;
    const double outside[] = { entry.MinimumIncluded ? entry.Minimum - 1e-3 : entry.Minimum,
                               entry.MaximumIncluded ? entry.Maximum * 1.5 + 1.0 : entry.Maximum };
    for (const double value : outside)
    {
      auto filter = Filter::New();
      filter->SetInput(RegularPolygon(12, 5.0));
      accessor.set(*filter, value);
      try
      {
        filter->Update();
        ADD_FAILURE() << entry.Name << " = " << value << " was accepted";
      }
      catch (const itk::ExceptionObject & error)
      {
        EXPECT_NE(std::string(error.GetDescription()).find(Parameters::OutOfRangeMessage(accessor.identifier, value)),
                  std::string::npos)
          << error.GetDescription();
      }
    }
  }
  EXPECT_EQ(Filter::New()->GetNumberOfTimeSteps(), Parameters::DefaultWholeNumber(Id::ClassicalNumberOfTimeSteps));
}
