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
#ifndef itkSimplicialGrid_h
#define itkSimplicialGrid_h

#include "itkIndent.h"
#include "itkMatrix.h"
#include "itkPoint.h"
#include "itkVector.h"

#include <array>
#include <cstdint>
#include <vector>

namespace itk
{

/** \class SimplicialGrid
 * \brief The Coxeter-Freudenthal-Kuhn triangulation of a regular cube grid laid over a physical domain.
 *
 * The grid has `GetNumberOfVertices()[i]` vertices along axis i. Vertex `k` (an integer index) sits at
 * the physical point `origin + direction * (k .* cellSize)`, so the image's origin, direction and a
 * per-axis cell size are honoured. Every cube of the grid is split along its main diagonal into D!
 * simplices (2 triangles in 2D, 6 tetrahedra in 3D, thesis section 4.3 and 6.1.1): simplex `p` of the cube
 * with corner `c` has the vertices `c, c + e_p(0), c + e_p(0) + e_p(1), ...` for the permutation p of
 * the axes. Nothing is stored per cube or simplex: vertices, edges and simplices are named by packed
 * integer keys computed from indices.
 *
 * Coordinates in "grid space" are continuous indices: vertex k is at grid point k.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT SimplicialGrid
{
public:
  static constexpr unsigned int Dimension = VDimension;
  static constexpr unsigned int VerticesPerSimplex = VDimension + 1;
  /** Nonzero 0/1 offsets: an edge joins k and k + offset(mask) for mask in [1, 2^D). */
  static constexpr unsigned int EdgeDirectionsPerVertex = (1u << VDimension) - 1;
  static constexpr unsigned int SimplicesPerCube = (VDimension == 2) ? 2 : (VDimension == 3) ? 6 : 24;
  /** Each vertex lies in (D + 1) * D! simplices: 6 in 2D, 24 in 3D. */
  static constexpr unsigned int SimplicesPerVertex = (VDimension + 1) * SimplicesPerCube;

  using VertexKey = std::uint64_t;
  using EdgeKey = std::uint64_t;
  using SimplexKey = std::uint64_t;
  using GridIndexType = std::array<std::int64_t, VDimension>;
  using GridPointType = std::array<double, VDimension>;
  using PointType = Point<double, VDimension>;
  using VectorType = Vector<double, VDimension>;
  using DirectionType = Matrix<double, VDimension, VDimension>;
  using SimplexVertices = std::array<GridIndexType, VerticesPerSimplex>;

  static_assert(VDimension == 2 || VDimension == 3, "SimplicialGrid is instantiated for 2 and 3 dimensions");

  SimplicialGrid();

  /** Lays the grid over the physical box covered by an image's pixel centres: from index 0 to index
   * size - 1 along each axis. The number of vertices per axis is the largest that fits in that box
   * with the given cell size. Throws itk::ExceptionObject for a non-positive cell size, a
   * singular direction, fewer than three vertices along an axis, or a grid too large to index. */
  void
  SetFromImageGeometry(const PointType &                             origin,
                       const VectorType &                            spacing,
                       const DirectionType &                         direction,
                       const std::array<std::uint64_t, VDimension> & size,
                       const VectorType &                            cellSize);

  /** Sets the grid directly: vertex counts per axis, the physical position of vertex 0, the direction
   * cosines and the cell size per axis. */
  void
  SetGeometry(const PointType &                             origin,
              const DirectionType &                         direction,
              const VectorType &                            cellSize,
              const std::array<std::uint64_t, VDimension> & numberOfVertices);

  const std::array<std::uint64_t, VDimension> &
  GetNumberOfVertices() const
  {
    return m_NumberOfVertices;
  }
  std::uint64_t
  GetTotalNumberOfVertices() const
  {
    return m_TotalNumberOfVertices;
  }
  const PointType &
  GetOrigin() const
  {
    return m_Origin;
  }
  const DirectionType &
  GetDirection() const
  {
    return m_Direction;
  }
  const VectorType &
  GetCellSize() const
  {
    return m_CellSize;
  }
  /** +1 when grid space and physical space have the same handedness, -1 when the map reflects. */
  int
  GetHandedness() const
  {
    return m_Handedness;
  }

  /** \name Vertices */
  ///@{
  VertexKey
  VertexKeyOf(const GridIndexType & index) const;
  GridIndexType
  VertexIndexOf(VertexKey key) const;
  bool
  IsInside(const GridIndexType & index) const;
  /** A vertex on the outer faces of the grid: models never burn it, so they stay closed. */
  bool
  IsOnBorder(const GridIndexType & index) const;
  ///@}

  /** \name Edges: an edge is named by its lower vertex and the 0/1 offset to its upper vertex. */
  ///@{
  static GridIndexType
  EdgeOffset(unsigned int mask);
  EdgeKey
  EdgeKeyOf(const GridIndexType & a, const GridIndexType & b) const;
  /** True when `a` is the lower end of the edge (a, b), the end its key is named by. */
  static bool
  IsLowerEnd(const GridIndexType & a, const GridIndexType & b);
  /** The lower (first) and upper (second) vertex of an edge. */
  std::pair<GridIndexType, GridIndexType>
  EdgeVertices(EdgeKey key) const;
  /** The 2 * (2^D - 1) edge neighbours of a vertex (6 in 2D, 14 in 3D), including those outside the grid. */
  static std::array<GridIndexType, 2 * EdgeDirectionsPerVertex>
  NeighbourOffsets();
  ///@}

  /** \name Simplices */
  ///@{
  /** The permutation of axes defining simplex `p` of a cube. */
  static const std::array<unsigned int, VDimension> &
  Permutation(unsigned int p);
  /** +1 when simplex p is positively oriented in grid space (its vertices in path order), else -1. */
  static int
  PermutationParity(unsigned int p);
  SimplexKey
  SimplexKeyOf(const GridIndexType & cubeCorner, unsigned int permutation) const;
  void
  DecodeSimplex(SimplexKey key, GridIndexType & cubeCorner, unsigned int & permutation) const;
  /** The vertices of a simplex in path order c, c + e_p(0), ... */
  SimplexVertices
  SimplexVerticesOf(SimplexKey key) const;
  /** The same from the cube corner and permutation, without decoding a key. */
  static SimplexVertices
  SimplexVerticesOf(const GridIndexType & cubeCorner, unsigned int permutation);
  /** True when the cube with this corner lies wholly in the grid. */
  bool
  IsCubeInside(const GridIndexType & cubeCorner) const;
  /** The keys of all simplices of the grid that contain the vertex (at most 6 in 2D, 24 in 3D). */
  void
  SimplicesAroundVertex(const GridIndexType & vertex, std::vector<SimplexKey> & simplices) const;
  /** The simplex containing a grid-space point, or false when the point is outside the grid. */
  bool
  LocateSimplex(const GridPointType & point, SimplexKey & simplex) const;
  ///@}

  /** \name Maps between grid space and physical space */
  ///@{
  PointType
  GridToPhysical(const GridPointType & gridPoint) const;
  GridPointType
  PhysicalToGrid(const PointType & point) const;
  /** A physical displacement expressed in grid units. */
  GridPointType
  PhysicalToGridVector(const VectorType & vector) const;
  VectorType
  GridToPhysicalVector(const GridPointType & vector) const;
  static GridPointType
  ToGridPoint(const GridIndexType & index);
  ///@}

  void
  Print(std::ostream & os, Indent indent = Indent()) const;

private:
  void
  UpdateDerivedGeometry();

  std::array<std::uint64_t, VDimension> m_NumberOfVertices{};
  std::array<std::uint64_t, VDimension> m_Strides{};
  std::uint64_t                         m_TotalNumberOfVertices{ 0 };
  PointType                             m_Origin{};
  DirectionType                         m_Direction{};
  VectorType                            m_CellSize{};
  /** direction * diag(cellSize) and its inverse. */
  DirectionType m_GridToPhysical{};
  DirectionType m_PhysicalToGrid{};
  int           m_Handedness{ 1 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkSimplicialGrid.hxx"
#endif

#endif
