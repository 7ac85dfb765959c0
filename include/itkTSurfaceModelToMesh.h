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
#ifndef itkTSurfaceModelToMesh_h
#define itkTSurfaceModelToMesh_h

#include "itkImage.h"
#include "itkLineCell.h"
#include "itkMesh.h"
#include "itkTSurfacesWorkerTeam.h"
#include "itkTopologyAdaptiveModel.h"
#include "itkTriangleCell.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <utility>

namespace itk
{

/** \class TSurfaceModelToMesh
 * \brief Turns the state of a TopologyAdaptiveModel into its outputs: an itk::Mesh and a label image.
 *
 * docs/command-line.md (the label image) and thesis section 4.3.4 (the model as a boundary plus its interior grid
 * vertices). The mesh has one point per model node, in physical space, with the model identifier as point data. In 3D
 * its cells are triangles with outward normals by the right-hand rule in physical space (the orientation
 * accounts for reflecting image directions and for Shrink mode); in 2D they are line cells that follow each
 * closed contour counter-clockwise around the model's inside, one contour after another. Cell data is the
 * model identifier.
 *
 * The label image takes the grid of any image: a voxel is labelled with the model containing its centre,
 * decided exactly against the model's elements (TopologyAdaptiveModel::ModelAtPoint).
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfaceModelToMesh
{
public:
  using ModelType = TopologyAdaptiveModel<VDimension>;
  using MeshType = Mesh<double, VDimension>;
  using MeshPointer = typename MeshType::Pointer;
  using ModelIdentifier = typename ModelType::ModelIdentifier;

  TSurfaceModelToMesh() = delete;

  /** The model's mesh; all models when `model` is 0, else only that one. */
  static MeshPointer
  Build(const ModelType & model, ModelIdentifier only = 0)
  {
    auto                               mesh = MeshType::New();
    const auto &                       nodes = model.GetNodes();
    PointMap                           pointOfNode(nodes.size(), NoPoint);
    typename MeshType::PointIdentifier points = 0;
    for (typename ModelType::NodeIdentifier id = 0; id < nodes.size(); ++id)
    {
      if (nodes[id].alive && (only == 0 || nodes[id].model == only))
      {
        pointOfNode[id] = points++;
      }
    }
    // The containers are sized once: growing them point by point cost as much as filling them.
    auto positions = MeshType::PointsContainer::New();
    auto pointData = MeshType::PointDataContainer::New();
    positions->Reserve(points);
    pointData->Reserve(points);
    for (typename ModelType::NodeIdentifier id = 0; id < nodes.size(); ++id)
    {
      if (pointOfNode[id] != NoPoint)
      {
        positions->SetElement(pointOfNode[id], model.GetNodePosition(id));
        pointData->SetElement(pointOfNode[id], static_cast<double>(nodes[id].model));
      }
    }
    mesh->SetPoints(positions);
    mesh->SetPointData(pointData);
    // Elements face the unburned side in grid space: flip when physical space is reflected, and in
    // Shrink mode, where the unburned side is the inside.
    const bool flip =
      (model.GetGrid().GetHandedness() < 0) != (model.GetPropagationMode() == ModelType::PropagationMode::Shrink);
    if constexpr (VDimension == 3)
    {
      AddTriangles(model, only, flip, pointOfNode, *mesh);
    }
    else
    {
      AddContours(model, only, flip, pointOfNode, *mesh);
    }
    return mesh;
  }

  /** 2D only: the contours as a mesh in 3D with z = 0. ITK 5.2 writes a 2D mesh to `.vtk` with two
   * coordinates per point, which VTK, ParaView and Slicer misread; this form is read correctly. */
  static typename Mesh<double, 3>::Pointer
  BuildPlanar(const ModelType & model, ModelIdentifier only = 0)
  {
    static_assert(VDimension == 2, "BuildPlanar embeds 2D contours in 3D");
    return Planar(Build(model, only));
  }

  /** 2D only: a mesh of line cells (one Build() made, perhaps with fixed points added) in 3D with z = 0, as
   * BuildPlanar. */
  static typename Mesh<double, 3>::Pointer
  Planar(const MeshType * contours)
  {
    static_assert(VDimension == 2, "Planar embeds 2D contours in 3D");
    using PlanarMesh = Mesh<double, 3>;
    auto planar = PlanarMesh::New();
    for (auto it = contours->GetPoints()->Begin(); it != contours->GetPoints()->End(); ++it)
    {
      typename PlanarMesh::PointType point;
      point[0] = it.Value()[0];
      point[1] = it.Value()[1];
      point[2] = 0.0;
      planar->SetPoint(it.Index(), point);
      double value = 0.0;
      contours->GetPointData(it.Index(), &value);
      planar->SetPointData(it.Index(), value);
    }
    for (auto it = contours->GetCells()->Begin(); it != contours->GetCells()->End(); ++it)
    {
      typename PlanarMesh::CellAutoPointer cell;
      cell.TakeOwnership(new LineCell<typename PlanarMesh::CellType>);
      cell->SetPointId(0, it.Value()->GetPointIds()[0]);
      cell->SetPointId(1, it.Value()->GetPointIds()[1]);
      planar->SetCell(it.Index(), cell);
      double value = 0.0;
      contours->GetCellData(it.Index(), &value);
      planar->SetCellData(it.Index(), value);
    }
    return planar;
  }

  /** Fills `labels` (already allocated, any geometry) with the model containing each voxel centre. Rows of
   * voxels run on the threads, while the calling thread first runs `alongside()` if given (it may read the model,
   * not the labels). */
  template <typename TLabelImage, typename TAlongside = TSurfacesDetail::NothingAlongside>
  static void
  Rasterize(const ModelType & model, TLabelImage * labels, TAlongside && alongside = {})
  {
    using GridIndexType = typename ModelType::GridType::GridIndexType;
    using PixelType = typename TLabelImage::PixelType;
    const auto &      region = labels->GetBufferedRegion();
    const auto        start = region.GetIndex();
    const std::size_t rowLength = region.GetSize(0);
    const std::size_t rows = rowLength == 0 ? 0 : region.GetNumberOfPixels() / rowLength;
    PixelType *       buffer = labels->GetBufferPointer();
    const auto        lattice = VoxelCentresOnHalfLattice(model.GetGrid(), labels);
    const auto        box = NodeBox(model, labels);
    auto              fillRow = [&](SizeValueType row) {
      typename TLabelImage::IndexType index = start;
      const auto                      within = TSurfacesDetail::LineStart<VDimension>(row, region.GetSize());
      bool                            missesBox = box.first[0] > box.second[0];
      for (unsigned int axis = 1; axis < VDimension; ++axis)
      {
        index[axis] += static_cast<typename TLabelImage::IndexValueType>(within[axis]);
        missesBox = missesBox || index[axis] < box.first[axis] || index[axis] > box.second[axis];
      }
      PixelType * out = buffer + row * rowLength;
      if (missesBox)
      {
        std::fill(out, out + rowLength, PixelType{ 0 });
        return;
      }
      // Within the row, the box's part along axis 0 is looked up and the rest is outside.
      const auto first = static_cast<std::size_t>(box.first[0] - start[0]);
      const auto end = static_cast<std::size_t>(box.second[0] - start[0]) + 1;
      std::fill(out, out + first, PixelType{ 0 });
      std::fill(out + end, out + rowLength, PixelType{ 0 });
      if (lattice.onHalfLattice)
      {
        // A voxel centre on a vertex takes the vertex's label, one on an edge midpoint the label the edge's node
        // gives it: nodes never lie on vertices.
        GridIndexType halfIndex = lattice.first;
        for (unsigned int axis = 1; axis < VDimension; ++axis)
        {
          for (unsigned int g = 0; g < VDimension; ++g)
          {
            halfIndex[g] += lattice.steps[axis][g] * (index[axis] - start[axis]);
          }
        }
        for (unsigned int g = 0; g < VDimension; ++g)
        {
          halfIndex[g] += lattice.steps[0][g] * static_cast<std::int64_t>(first);
        }
        model.GetHalfLatticeModels(halfIndex, lattice.steps[0], end - first, out + first);
        return;
      }
      typename ModelType::PointType point;
      for (std::size_t x = first; x < end; ++x)
      {
        index[0] = start[0] + static_cast<typename TLabelImage::IndexValueType>(x);
        labels->TransformIndexToPhysicalPoint(index, point);
        out[x] = static_cast<PixelType>(model.ModelAtPoint(point));
      }
    };
    // Looking labels up costs too little per voxel to wake the threads for a small image; the exact inside
    // test of the other path is worth it from a few rows on.
    TSurfacesDetail::ForEachIndex(
      rows,
      lattice.onHalfLattice ? region.GetNumberOfPixels() >= TSurfacesDetail::MinimumVoxelsForThreads : rows >= 64,
      fillRow,
      std::forward<TAlongside>(alongside));
  }

private:
  /** The index box of `labels` outside which no voxel centre can be inside a model: the box of the model's nodes,
   * grown by a cell (a voxel centre between a node and the burned vertex behind it) and a voxel. In Expand mode every
   * burned region is enclosed by its nodes; in Shrink mode, or without nodes, the box is the whole image. */
  template <typename TLabelImage>
  static std::pair<typename TLabelImage::IndexType, typename TLabelImage::IndexType>
  NodeBox(const ModelType & model, const TLabelImage * labels)
  {
    using IndexValueType = typename TLabelImage::IndexValueType;
    const auto &                    region = labels->GetBufferedRegion();
    typename TLabelImage::IndexType lower = region.GetIndex(), upper = region.GetUpperIndex();
    const auto &                    nodes = model.GetNodes();
    const bool anyNode = std::any_of(nodes.begin(), nodes.end(), [](const auto & node) { return node.alive; });
    if (model.GetPropagationMode() != ModelType::PropagationMode::Expand || !anyNode)
    {
      return { lower, upper };
    }
    const auto & spacing = labels->GetSpacing();
    const double margin =
      std::ceil(model.GetGrid().GetCellSize()[0] / *std::min_element(spacing.Begin(), spacing.End())) + 1.0;
    std::array<double, VDimension> least, most;
    least.fill(std::numeric_limits<double>::infinity());
    most.fill(-std::numeric_limits<double>::infinity());
    for (typename ModelType::NodeIdentifier id = 0; id < nodes.size(); ++id)
    {
      if (!nodes[id].alive)
      {
        continue;
      }
      ContinuousIndex<double, VDimension> index;
      labels->TransformPhysicalPointToContinuousIndex(model.GetNodePosition(id), index);
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        least[axis] = std::min(least[axis], index[axis]);
        most[axis] = std::max(most[axis], index[axis]);
      }
    }
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      lower[axis] = std::max(lower[axis], static_cast<IndexValueType>(std::floor(least[axis] - margin)));
      upper[axis] = std::min(upper[axis], static_cast<IndexValueType>(std::ceil(most[axis] + margin)));
    }
    return { lower, upper };
  }

  /** Whether every voxel centre of an image lies on the half-cell lattice of the grid (a vertex, or the midpoint
   * of a grid edge: the default cells of the smallest spacing on an image whose spacings are whole or half
   * multiples of it, as 2 x 2 x 3 mm), and then the doubled grid coordinates of the first voxel and their step
   * along each image axis. */
  struct HalfLattice
  {
    bool                                                                onHalfLattice{ true };
    typename ModelType::GridType::GridIndexType                         first{};
    std::array<typename ModelType::GridType::GridIndexType, VDimension> steps{};
  };
  template <typename TLabelImage>
  static HalfLattice
  VoxelCentresOnHalfLattice(const typename ModelType::GridType & grid, const TLabelImage * labels)
  {
    HalfLattice                   lattice;
    typename ModelType::PointType point;
    auto                          doubledGridPointOf = [&](const typename TLabelImage::IndexType & index) {
      labels->TransformIndexToPhysicalPoint(index, point);
      auto doubled = grid.PhysicalToGrid(point);
      for (unsigned int g = 0; g < VDimension; ++g)
      {
        doubled[g] *= 2.0;
      }
      return doubled;
    };
    auto       isWhole = [](double value) { return std::abs(value - std::round(value)) < 1e-6; };
    const auto start = labels->GetBufferedRegion().GetIndex();
    const auto origin = doubledGridPointOf(start);
    for (unsigned int g = 0; g < VDimension; ++g)
    {
      lattice.onHalfLattice = lattice.onHalfLattice && isWhole(origin[g]);
      lattice.first[g] = std::llround(origin[g]);
    }
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      auto next = start;
      ++next[axis];
      const auto moved = doubledGridPointOf(next);
      for (unsigned int g = 0; g < VDimension; ++g)
      {
        lattice.onHalfLattice = lattice.onHalfLattice && isWhole(moved[g] - origin[g]);
        lattice.steps[axis][g] = std::llround(moved[g] - origin[g]);
      }
    }
    return lattice;
  }

  /** The mesh point of each node identifier, NoPoint for dead nodes and other models. */
  using PointMap = std::vector<typename MeshType::PointIdentifier>;
  static constexpr typename MeshType::PointIdentifier NoPoint = ~typename MeshType::PointIdentifier{ 0 };

  static void
  AddTriangles(const ModelType & model, ModelIdentifier only, bool flip, const PointMap & pointOfNode, MeshType & mesh)
  {
    using TriangleType = TriangleCell<typename MeshType::CellType>;
    const auto & elements = model.GetElements();
    const auto   count =
      static_cast<std::size_t>(std::count_if(elements.begin(), elements.end(), [only](const auto & element) {
        return element.alive && (only == 0 || element.model == only);
      }));
    auto cells = MeshType::CellsContainer::New();
    auto cellData = MeshType::CellDataContainer::New();
    cells->Reserve(count);
    cellData->Reserve(count);
    typename MeshType::CellIdentifier cellId = 0;
    for (const auto & element : elements)
    {
      if (!element.alive || (only != 0 && element.model != only))
      {
        continue;
      }
      auto * triangle = new TriangleType;
      triangle->SetPointId(0, pointOfNode[element.nodes[0]]);
      triangle->SetPointId(1, pointOfNode[element.nodes[flip ? 2 : 1]]);
      triangle->SetPointId(2, pointOfNode[element.nodes[flip ? 1 : 2]]);
      // The mesh owns its cells: ITK's Mesh deletes them when released.
      cells->SetElement(cellId, triangle);
      cellData->SetElement(cellId, static_cast<double>(element.model));
      ++cellId;
    }
    mesh.SetCells(cells);
    mesh.SetCellData(cellData);
  }

  static void
  AddContours(const ModelType & model, ModelIdentifier only, bool flip, const PointMap & pointOfNode, MeshType & mesh)
  {
    using LineType = LineCell<typename MeshType::CellType>;
    const auto & elements = model.GetElements();
    const auto & nodes = model.GetNodes();
    // Each node starts exactly one element: walk element to element to emit closed loops in order.
    std::unordered_map<typename ModelType::NodeIdentifier, typename ModelType::ElementIdentifier> startingAt;
    for (typename ModelType::ElementIdentifier id = 0; id < elements.size(); ++id)
    {
      if (elements[id].alive && (only == 0 || elements[id].model == only))
      {
        startingAt[elements[id].nodes[0]] = id;
      }
    }
    std::vector<bool>                 emitted(elements.size(), false);
    typename MeshType::CellIdentifier cellId = 0;
    for (typename ModelType::ElementIdentifier first = 0; first < elements.size(); ++first)
    {
      if (!elements[first].alive || emitted[first] || (only != 0 && elements[first].model != only))
      {
        continue;
      }
      std::vector<typename ModelType::ElementIdentifier> loop;
      auto                                               current = first;
      while (!emitted[current])
      {
        emitted[current] = true;
        loop.push_back(current);
        const auto next = startingAt.find(elements[current].nodes[1]);
        if (next == startingAt.end() || !nodes[elements[current].nodes[1]].alive)
        {
          break;
        }
        current = next->second;
      }
      if (flip)
      {
        // Walk the loop backwards so that consecutive cells still join head to tail.
        std::reverse(loop.begin(), loop.end());
      }
      for (const auto id : loop)
      {
        const auto &                       element = elements[id];
        typename MeshType::CellAutoPointer cell;
        cell.TakeOwnership(new LineType);
        cell->SetPointId(0, pointOfNode.at(element.nodes[flip ? 1 : 0]));
        cell->SetPointId(1, pointOfNode.at(element.nodes[flip ? 0 : 1]));
        mesh.SetCell(cellId, cell);
        mesh.SetCellData(cellId, static_cast<double>(element.model));
        ++cellId;
      }
    }
  }
};

} // end namespace itk

#endif
