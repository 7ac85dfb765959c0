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
#ifndef itkTSurfaceConstraints_hxx
#define itkTSurfaceConstraints_hxx

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkSimplicialGridEdgeCrossing.h"

namespace itk
{

namespace TSurfaceConstraintsDetail
{
/** Calls visit(vertex) for each vertex of `grid` in the grid-space box around a physical point that holds every
 * vertex within `reach` of it (the grid is a rotation and a scaling per axis, so a ball is an axis-aligned
 * ellipsoid in grid coordinates). */
template <unsigned int VDimension, typename TGrid, typename TPoint, typename TVisit>
void
ForEachVertexNear(const TGrid & grid, const TPoint & point, double reach, TVisit && visit)
{
  const auto                           centre = grid.PhysicalToGrid(point);
  std::array<std::int64_t, VDimension> lower{}, upper{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    const double extent = reach / grid.GetCellSize()[axis];
    lower[axis] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(centre[axis] - extent)));
    upper[axis] = std::min<std::int64_t>(static_cast<std::int64_t>(grid.GetNumberOfVertices()[axis]) - 1,
                                         static_cast<std::int64_t>(std::ceil(centre[axis] + extent)));
  }
  SimplicialGridDetail::ForEachIndexInBox<VDimension>(lower, upper, visit);
}

template <unsigned int VDimension, typename TGrid, typename TIndex>
void
SortByKeyAndRemoveRepeats(const TGrid & grid, std::vector<TIndex> & vertices)
{
  std::sort(vertices.begin(), vertices.end(), [&grid](const TIndex & first, const TIndex & second) {
    return grid.VertexKeyOf(first) < grid.VertexKeyOf(second);
  });
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
}
} // namespace TSurfaceConstraintsDetail

template <unsigned int VDimension>
auto
TSurfaceConstraints<VDimension>::ForbiddenVertices(const GridType & grid) const -> std::vector<GridIndexType>
{
  std::vector<GridIndexType> vertices;
  auto                       vertexPoint = [&grid](const GridIndexType & vertex) {
    return grid.GridToPhysical(GridType::ToGridPoint(vertex));
  };
  for (const auto & sphere : m_ForbiddenSpheres)
  {
    TSurfaceConstraintsDetail::ForEachVertexNear<VDimension>(
      grid, sphere.Centre, sphere.Radius, [&](const GridIndexType & vertex) {
        if (vertexPoint(vertex).EuclideanDistanceTo(sphere.Centre) < sphere.Radius)
        {
          vertices.push_back(vertex);
        }
      });
  }
  if (m_ForbiddenMask != nullptr)
  {
    // Each nonzero voxel claims the grid vertices that fall in it: the cost follows the zone, not the grid.
    double halfDiagonal = 0.0;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      halfDiagonal += 0.25 * m_ForbiddenMask->GetSpacing()[axis] * m_ForbiddenMask->GetSpacing()[axis];
    }
    halfDiagonal = std::sqrt(halfDiagonal);
    ImageRegionConstIteratorWithIndex<MaskImageType> voxel(m_ForbiddenMask, m_ForbiddenMask->GetBufferedRegion());
    for (; !voxel.IsAtEnd(); ++voxel)
    {
      if (voxel.Get() == 0)
      {
        continue;
      }
      PointType centre;
      m_ForbiddenMask->TransformIndexToPhysicalPoint(voxel.GetIndex(), centre);
      TSurfaceConstraintsDetail::ForEachVertexNear<VDimension>(
        grid, centre, halfDiagonal, [&](const GridIndexType & vertex) {
          typename MaskImageType::IndexType index;
          if (m_ForbiddenMask->TransformPhysicalPointToIndex(vertexPoint(vertex), index) && index == voxel.GetIndex())
          {
            vertices.push_back(vertex);
          }
        });
    }
  }
  TSurfaceConstraintsDetail::SortByKeyAndRemoveRepeats<VDimension>(grid, vertices);
  return vertices;
}

template <unsigned int VDimension>
auto
TSurfaceConstraints<VDimension>::CoarsenForbiddenVertices(const std::vector<GridIndexType> & fineVertices,
                                                          const GridType & coarseGrid) -> std::vector<GridIndexType>
{
  std::vector<GridIndexType> vertices;
  for (const GridIndexType & fine : fineVertices)
  {
    // The coarse vertices c with |2 c - fine| <= 1 along every axis: one per even coordinate, two per odd one.
    GridIndexType lower{}, upper{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      lower[axis] = fine[axis] % 2 == 0 ? fine[axis] / 2 : (fine[axis] - 1) / 2;
      upper[axis] = fine[axis] % 2 == 0 ? fine[axis] / 2 : (fine[axis] + 1) / 2;
    }
    SimplicialGridDetail::ForEachIndexInBox<VDimension>(lower, upper, [&](const GridIndexType & coarse) {
      if (coarseGrid.IsInside(coarse))
      {
        vertices.push_back(coarse);
      }
    });
  }
  TSurfaceConstraintsDetail::SortByKeyAndRemoveRepeats<VDimension>(coarseGrid, vertices);
  return vertices;
}

template <unsigned int VDimension>
auto
TSurfaceConstraints<VDimension>::AttachmentNodes(const ModelType & model) const
  -> std::vector<typename ModelType::NodeIdentifier>
{
  std::vector<typename ModelType::NodeIdentifier> attachments;
  const auto &                                    nodes = model.GetNodes();
  for (std::size_t s = 0; s < m_Springs.size(); ++s)
  {
    // A pin that holds a point looks for the model there, wherever its anchor has gone.
    const PointType & target = m_Holds[s].Held ? m_Holds[s].Point : m_Springs[s].Anchor;
    auto              nearest = NoAttachmentNode;
    double            nearestDistance = std::numeric_limits<double>::infinity();
    for (typename ModelType::NodeIdentifier id = 0; id < nodes.size(); ++id)
    {
      if (!nodes[id].alive)
      {
        continue;
      }
      const double distance = model.GetNodePosition(id).EuclideanDistanceTo(target);
      if (distance < nearestDistance)
      {
        nearestDistance = distance;
        nearest = id;
      }
    }
    attachments.push_back(nearest);
  }
  return attachments;
}

template <unsigned int VDimension>
auto
TSurfaceConstraints<VDimension>::AttachmentPoints(const ModelType & model) const -> std::vector<PointType>
{
  const auto             nodes = AttachmentNodes(model);
  std::vector<PointType> attachments;
  for (std::size_t s = 0; s < nodes.size(); ++s)
  {
    attachments.push_back(nodes[s] != NoAttachmentNode ? model.GetNodePosition(nodes[s]) : m_Springs[s].Anchor);
  }
  return attachments;
}

} // end namespace itk

#endif
