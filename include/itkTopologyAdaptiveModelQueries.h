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
#ifndef itkTopologyAdaptiveModelQueries_h
#define itkTopologyAdaptiveModelQueries_h

#include "itkSimplicialGridPredicates.h"
#include "itkTopologyAdaptiveModelBoundary.h"

namespace itk
{

/** \class TopologyAdaptiveModelQueries
 * \brief Which model owns a point: exact point-in-model tests on the engine's boundary, for the outputs and
 * for the copy to a finer grid.
 *
 * A point in a cube whose vertices share one label belongs to that label's model. In a boundary simplex
 * (McInerney's thesis, sections 4.3 and 6.1) it is tested against the element(s) there with the exact
 * orientation predicates of SimplicialGridPredicates, so the answer agrees with the mesh the model outputs.
 * The half-lattice queries answer at grid vertices and edge midpoints, where a label image whose voxels are
 * the grid's cells (or half of them) samples the model. Reads the boundary only; any number of threads may
 * query at once.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TopologyAdaptiveModelQueries
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TopologyAdaptiveModelQueries);

  using BoundaryType = TopologyAdaptiveModelBoundary<VDimension>;
  using GridType = typename BoundaryType::GridType;
  using GridIndexType = typename GridType::GridIndexType;
  using PointType = typename GridType::PointType;
  using ModelIdentifier = typename BoundaryType::ModelIdentifier;
  using Element = typename BoundaryType::Element;
  using SimplexRecord = typename BoundaryType::SimplexRecord;
  using Predicates = SimplicialGridPredicates<VDimension>;
  using FixedPointType = typename Predicates::FixedPointType;

  explicit TopologyAdaptiveModelQueries(const BoundaryType & boundary) : m_Boundary(boundary) {}
  ~TopologyAdaptiveModelQueries() = default;

  /** The model a grid vertex belongs to (0 for none), in the sense of the models, not of burning. */
  ModelIdentifier
  GetVertexModel(const GridIndexType & vertex) const
  {
    return m_Boundary.ModelOfLabel(m_Boundary.GetVertexLabel(m_Boundary.GetGrid().VertexKeyOf(vertex)));
  }
  /** The model containing a physical point (0 for none): exact with respect to the model's mesh. */
  ModelIdentifier
  ModelAtPoint(const PointType & point) const;
  /** The burning label at grid coordinates halfIndex / 2, whose edge ends lie in the grid: a vertex's label,
   * or at an edge midpoint the label of the end whose node lies beyond the midpoint. */
  ModelIdentifier
  HalfLatticeLabel(const GridIndexType & halfIndex) const;
  /** The model owning the point of grid coordinates halfIndex / 2 (0 for none, or outside the grid): a vertex
   * when every coordinate is even, else the midpoint of the grid edge from the vertex below it to the vertex
   * above it. Exact, as ModelAtPoint. */
  ModelIdentifier
  GetHalfLatticeModel(const GridIndexType & halfIndex) const;
  /** GetHalfLatticeModel at `count` points from `halfIndex` in steps of `halfStep`, into `models`. A row along
   * one grid axis in whole-vertex steps reads the labels of two rows of vertices, and a node only where their
   * labels differ. */
  template <typename TPixel>
  void
  GetHalfLatticeModels(const GridIndexType & halfIndex,
                       const GridIndexType & halfStep,
                       std::size_t           count,
                       TPixel *              models) const;

  /** The coarse edge whose midpoint a vertex of the once-refined grid is (both ends equal when it is a coarse
   * vertex), in coarse grid indices; likewise the edge of a half-lattice point. */
  static std::pair<GridIndexType, GridIndexType>
  CoarseEdgeOf(const GridIndexType & vertex)
  {
    GridIndexType lower{}, upper{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      lower[axis] = vertex[axis] / 2;
      upper[axis] = lower[axis] + vertex[axis] % 2;
    }
    return { lower, upper };
  }

private:
  /** Whether a point lies in a cube whose corners share one label; that label's model goes to `model`. */
  bool
  IsInUniformCube(const typename GridType::GridPointType & gridPoint, ModelIdentifier & model) const;
  /** The model whose piece of a boundary simplex has the point on its burned side (0 for none). */
  ModelIdentifier
  BurningModelInSimplex(const SimplexRecord & record, const FixedPointType & query) const;
  /** In 3D, whether the point is on the burned side of the quadrilateral `first` and `second` form. */
  bool
  IsOnBurnedSideOfQuad(const Element & first, const Element & second, const FixedPointType & query) const;
  /** Whether a row of GetHalfLatticeModels runs along one axis in whole vertices inside the grid; its axis. */
  bool
  IsWholeVertexRowInGrid(const GridIndexType & halfIndex,
                         const GridIndexType & halfStep,
                         std::size_t           count,
                         unsigned int &        rowAxis) const;
  std::array<FixedPointType, VDimension>
  SnappedNodes(const Element & element) const;

  const BoundaryType & m_Boundary;
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTopologyAdaptiveModelQueries.hxx"
#endif

#endif
