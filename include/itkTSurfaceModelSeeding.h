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
#ifndef itkTSurfaceModelSeeding_h
#define itkTSurfaceModelSeeding_h

#include "itkMesh.h"
#include "itkSimplicialGridPredicates.h"
#include "itkTopologyAdaptiveModel.h"

#include <algorithm>
#include <vector>

namespace itk
{

/** \class TSurfaceModelSeeding
 * \brief Starts a TopologyAdaptiveModel from a label image or from a closed mesh.
 *
 * Thesis section 5.1.4 (conversion from a classical snake / deformable surface back to a T-snake / T-surface
 * needs only an inside test) and 5.1.5 (several seeds). Points with radii and implicit functions are seeded
 * by the model itself (SeedFromSpheres, SeedFromImplicitFunction).
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class TSurfaceModelSeeding
{
public:
  using ModelType = TopologyAdaptiveModel<VDimension>;
  using ModelIdentifier = typename ModelType::ModelIdentifier;
  using PointType = typename ModelType::PointType;
  using MeshType = Mesh<double, VDimension>;

  TSurfaceModelSeeding() = delete;

  /** Each grid vertex takes the label of the voxel it falls in (0 outside the image); every nonzero label
   * becomes a model of that identifier (Expand), or the nonzero region becomes model 1 (Shrink). */
  template <typename TLabelImage>
  static void
  FromLabelImage(ModelType & model, const TLabelImage * labels)
  {
    model.SeedFromVertexLabels(LabelAtPoint(labels));
  }

  /** Adds the nonzero labels of a label image to an Expand-mode model that is already seeded. */
  template <typename TLabelImage>
  static void
  AddLabelImage(ModelType & model, const TLabelImage * labels)
  {
    model.AddVertexLabels(LabelAtPoint(labels));
  }

  /** The label of the voxel a physical point falls in, 0 outside the image. */
  template <typename TLabelImage>
  static std::function<ModelIdentifier(const PointType &)>
  LabelAtPoint(const TLabelImage * labels)
  {
    if (labels == nullptr)
    {
      itkGenericExceptionMacro("TSurfaceModelSeeding: no label image");
    }
    const auto region = labels->GetBufferedRegion();
    return [labels, region](const PointType & point) -> ModelIdentifier {
      typename TLabelImage::IndexType index;
      labels->TransformPhysicalPointToIndex(point, index);
      if (!region.IsInside(index))
      {
        return 0;
      }
      const auto value = labels->GetPixel(index);
      if (value < 0 || value > ModelType::MaximumModelIdentifier)
      {
        itkGenericExceptionMacro("TSurfaceModelSeeding: label " << static_cast<double>(value)
                                                                << " is not a model identifier (1.."
                                                                << int{ ModelType::MaximumModelIdentifier } << ")");
      }
      return static_cast<ModelIdentifier>(value);
    };
  }

  /** Burns, for model `identifier`, the grid vertices inside a closed mesh (2D: line cells forming closed
   * loops; 3D: triangles). Inside is decided by exact even-odd crossing counts along grid rows. */
  static void
  FromMesh(ModelType & model, const MeshType * mesh, ModelIdentifier identifier = 1)
  {
    if (mesh == nullptr || mesh->GetNumberOfCells() == 0)
    {
      itkGenericExceptionMacro("TSurfaceModelSeeding: the seed mesh is empty");
    }
    const auto &      grid = model.GetGrid();
    const auto &      counts = grid.GetNumberOfVertices();
    const std::size_t rows = grid.GetTotalNumberOfVertices() / counts[0];
    // For every grid row along axis 0 (indexed by its other coordinates), the axis-0 positions where the
    // mesh crosses it.
    std::vector<std::vector<double>>               crossings(rows);
    std::vector<typename ModelType::GridPointType> points(mesh->GetNumberOfPoints());
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      points[i] = grid.PhysicalToGrid(mesh->GetPoint(i));
    }
    for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
    {
      const auto * cell = it.Value();
      if (cell->GetNumberOfPoints() != VDimension)
      {
        itkGenericExceptionMacro("TSurfaceModelSeeding: seed mesh cells must have " << VDimension << " points");
      }
      std::array<typename ModelType::GridPointType, VDimension> corners{};
      for (unsigned int k = 0; k < VDimension; ++k)
      {
        corners[k] = points[cell->GetPointIds()[k]];
      }
      AddRowCrossings(corners, counts, crossings);
    }
    model.SeedFromVertexLabels([&grid, &crossings, &counts, identifier](const PointType & point) -> ModelIdentifier {
      const auto  g = grid.PhysicalToGrid(point);
      std::size_t row = 0, stride = 1;
      for (unsigned int axis = 1; axis < VDimension; ++axis)
      {
        row += static_cast<std::size_t>(std::llround(g[axis])) * stride;
        stride *= counts[axis];
      }
      const auto & list = crossings[row];
      const auto   before = std::count_if(list.begin(), list.end(), [&g](double x) { return x < g[0]; });
      return (before % 2 == 1) ? identifier : ModelIdentifier{ 0 };
    });
  }

private:
  using Predicates = SimplicialGridPredicates<VDimension - 1>;

  /** Adds where the row lines (integer coordinates on axes 1..D-1) pass through the cell projected along
   * axis 0; ties are broken by symbolic perturbation so that shared edges count once. */
  static void
  AddRowCrossings(const std::array<typename ModelType::GridPointType, VDimension> & corners,
                  const std::array<std::uint64_t, VDimension> &                     counts,
                  std::vector<std::vector<double>> &                                crossings)
  {
    std::array<std::int64_t, VDimension> lower{}, upper{};
    for (unsigned int axis = 1; axis < VDimension; ++axis)
    {
      double smallest = corners[0][axis], largest = corners[0][axis];
      for (unsigned int k = 1; k < VDimension; ++k)
      {
        smallest = std::min(smallest, corners[k][axis]);
        largest = std::max(largest, corners[k][axis]);
      }
      lower[axis] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(smallest)) - 1);
      upper[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(counts[axis]) - 1,
                                           static_cast<std::int64_t>(std::floor(largest)) + 1);
    }
    if constexpr (VDimension == 2)
    {
      const std::array<double, 1> a{ corners[0][1] }, b{ corners[1][1] };
      const auto                  fa = Predicates::Snap(a), fb = Predicates::Snap(b);
      for (std::int64_t j = lower[1]; j <= upper[1]; ++j)
      {
        // Perturbed row: y = j + e, so a vertex on the row counts on its upper side.
        const std::array<std::int64_t, 1> row{ j * static_cast<std::int64_t>(Predicates::Resolution) };
        if ((fa[0] >= row[0]) == (fb[0] >= row[0]))
        {
          continue;
        }
        const double t = (static_cast<double>(j) - a[0]) / (b[0] - a[0]);
        crossings[static_cast<std::size_t>(j)].push_back(corners[0][0] + t * (corners[1][0] - corners[0][0]));
      }
    }
    else
    {
      std::array<typename Predicates::FixedPointType, 3> projected{};
      for (unsigned int k = 0; k < 3; ++k)
      {
        projected[k] = Predicates::Snap(std::array<double, 2>{ corners[k][1], corners[k][2] });
      }
      const int orientation = Predicates::Orientation(projected[0], projected[1], projected[2]);
      if (orientation == 0)
      {
        return; // seen edge-on: the neighbouring cells carry the crossing
      }
      for (std::int64_t k = lower[2]; k <= upper[2]; ++k)
      {
        for (std::int64_t j = lower[1]; j <= upper[1]; ++j)
        {
          const std::array<std::int64_t, 2> row{ j * static_cast<std::int64_t>(Predicates::Resolution),
                                                 k * static_cast<std::int64_t>(Predicates::Resolution) };
          if (Predicates::PerturbedOrientation(projected[0], projected[1], row) != orientation ||
              Predicates::PerturbedOrientation(projected[1], projected[2], row) != orientation ||
              Predicates::PerturbedOrientation(projected[2], projected[0], row) != orientation)
          {
            continue;
          }
          // The plane through the triangle, solved for axis 0 on the row.
          const auto & p = corners[0];
          const double u1 = corners[1][1] - p[1], u2 = corners[1][2] - p[2], u0 = corners[1][0] - p[0];
          const double w1 = corners[2][1] - p[1], w2 = corners[2][2] - p[2], w0 = corners[2][0] - p[0];
          const double n0 = u1 * w2 - u2 * w1, n1 = u2 * w0 - u0 * w2, n2 = u0 * w1 - u1 * w0;
          const double x = p[0] - (n1 * (j - p[1]) + n2 * (k - p[2])) / n0;
          crossings[static_cast<std::size_t>(j + k * static_cast<std::int64_t>(counts[1]))].push_back(x);
        }
      }
    }
  }
};

} // end namespace itk

#endif
