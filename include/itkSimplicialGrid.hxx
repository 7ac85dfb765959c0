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
#ifndef itkSimplicialGrid_hxx
#define itkSimplicialGrid_hxx

#include "itkMacro.h"
#include "itkTSurfacesSystemInformation.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace itk
{

namespace SimplicialGridDetail
{
/** The D! permutations of the axes in lexicographic order, with their parities. */
template <unsigned int VDimension>
struct PermutationTable
{
  static constexpr unsigned int                           Count = SimplicialGrid<VDimension>::SimplicesPerCube;
  std::array<std::array<unsigned int, VDimension>, Count> permutations{};
  std::array<int, Count>                                  parities{};

  PermutationTable()
  {
    std::array<unsigned int, VDimension> axes{};
    std::iota(axes.begin(), axes.end(), 0u);
    unsigned int p = 0;
    do
    {
      permutations[p] = axes;
      parities[p] = ParityOf(axes);
      ++p;
    } while (std::next_permutation(axes.begin(), axes.end()));
  }

  static int
  ParityOf(const std::array<unsigned int, VDimension> & axes)
  {
    int inversions = 0;
    for (unsigned int i = 0; i < VDimension; ++i)
    {
      for (unsigned int j = i + 1; j < VDimension; ++j)
      {
        inversions += (axes[i] > axes[j]) ? 1 : 0;
      }
    }
    return (inversions % 2 == 0) ? 1 : -1;
  }

  static const PermutationTable &
  Get()
  {
    static const PermutationTable table;
    return table;
  }
};

template <unsigned int VDimension>
double
Determinant(const Matrix<double, VDimension, VDimension> & m)
{
  if constexpr (VDimension == 2)
  {
    return m[0][0] * m[1][1] - m[0][1] * m[1][0];
  }
  else
  {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }
}

/** The inverse of an invertible 2 x 2 or 3 x 3 matrix whose determinant is `determinant`: its adjugate divided
 * by the determinant. (Matrix::GetInverse goes through vnl's SVD: on the first model of a run that cost 0.2 ms,
 * most of the time spent seeding a 2D slice.) */
template <unsigned int VDimension>
Matrix<double, VDimension, VDimension>
Inverse(const Matrix<double, VDimension, VDimension> & m, double determinant)
{
  Matrix<double, VDimension, VDimension> inverse;
  if constexpr (VDimension == 2)
  {
    inverse[0][0] = m[1][1];
    inverse[0][1] = -m[0][1];
    inverse[1][0] = -m[1][0];
    inverse[1][1] = m[0][0];
  }
  else
  {
    for (unsigned int row = 0; row < 3; ++row)
    {
      for (unsigned int column = 0; column < 3; ++column)
      {
        // Entry (row, column) of the adjugate is the cofactor of entry (column, row).
        const unsigned int r0 = (column + 1) % 3, r1 = (column + 2) % 3, c0 = (row + 1) % 3, c1 = (row + 2) % 3;
        inverse[row][column] = m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
      }
    }
  }
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      inverse[row][column] /= determinant;
    }
  }
  return inverse;
}

/** Keys must stay below 2^56 so that an edge key shifted by 8 bits for a model id still fits. */
constexpr std::uint64_t MaximumTotalVertices = std::uint64_t{ 1 } << 44;
/** Fixed-point predicates keep grid coordinates times 2^16 below 2^40. */
constexpr std::uint64_t MaximumVerticesPerAxis = std::uint64_t{ 1 } << 22;
} // namespace SimplicialGridDetail

template <unsigned int VDimension>
SimplicialGrid<VDimension>::SimplicialGrid()
{
  m_Direction.SetIdentity();
  m_CellSize.Fill(1.0);
  m_NumberOfVertices.fill(0);
  m_Origin.Fill(0.0);
  UpdateDerivedGeometry();
}

template <unsigned int VDimension>
void
SimplicialGrid<VDimension>::SetFromImageGeometry(const PointType &                             origin,
                                                 const VectorType &                            spacing,
                                                 const DirectionType &                         direction,
                                                 const std::array<std::uint64_t, VDimension> & size,
                                                 const VectorType &                            cellSize)
{
  std::array<std::uint64_t, VDimension> numberOfVertices{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (!(cellSize[axis] > 0.0) || !std::isfinite(cellSize[axis]))
    {
      itkGenericExceptionMacro("SimplicialGrid: the cell size along axis " << axis << " must be positive, got "
                                                                           << cellSize[axis]);
    }
    if (!(spacing[axis] > 0.0) || !std::isfinite(spacing[axis]))
    {
      itkGenericExceptionMacro("SimplicialGrid: the image spacing along axis " << axis << " must be positive, got "
                                                                               << spacing[axis]);
    }
    if (size[axis] == 0)
    {
      itkGenericExceptionMacro("SimplicialGrid: the image is empty along axis " << axis);
    }
    const double extent = static_cast<double>(size[axis] - 1) * spacing[axis];
    // A small relative tolerance keeps a cell size that divides the extent exactly from losing a vertex.
    const double cells = std::floor(extent / cellSize[axis] * (1.0 + 1e-12) + 1e-9);
    if (cells + 1.0 > static_cast<double>(SimplicialGridDetail::MaximumVerticesPerAxis))
    {
      itkGenericExceptionMacro("SimplicialGrid: " << cells + 1.0 << " vertices along axis " << axis
                                                  << " exceed the supported maximum of "
                                                  << SimplicialGridDetail::MaximumVerticesPerAxis);
    }
    numberOfVertices[axis] = static_cast<std::uint64_t>(cells) + 1;
  }
  SetGeometry(origin, direction, cellSize, numberOfVertices);
}

template <unsigned int VDimension>
void
SimplicialGrid<VDimension>::SetGeometry(const PointType &                             origin,
                                        const DirectionType &                         direction,
                                        const VectorType &                            cellSize,
                                        const std::array<std::uint64_t, VDimension> & numberOfVertices)
{
  double total = 1.0;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (!(cellSize[axis] > 0.0) || !std::isfinite(cellSize[axis]))
    {
      itkGenericExceptionMacro("SimplicialGrid: the cell size along axis " << axis << " must be positive, got "
                                                                           << cellSize[axis]);
    }
    if (numberOfVertices[axis] < 3)
    {
      itkGenericExceptionMacro("SimplicialGrid: at least 3 vertices are needed along axis "
                               << axis << ", the domain holds " << numberOfVertices[axis]
                               << "; use a smaller cell size");
    }
    if (numberOfVertices[axis] > SimplicialGridDetail::MaximumVerticesPerAxis)
    {
      itkGenericExceptionMacro("SimplicialGrid: " << numberOfVertices[axis] << " vertices along axis " << axis
                                                  << " exceed the supported maximum");
    }
    total *= static_cast<double>(numberOfVertices[axis]);
  }
  if (total > static_cast<double>(SimplicialGridDetail::MaximumTotalVertices))
  {
    itkGenericExceptionMacro("SimplicialGrid: " << total << " grid vertices exceed the supported maximum of "
                                                << SimplicialGridDetail::MaximumTotalVertices
                                                << "; use a larger cell size");
  }
  const double determinant = SimplicialGridDetail::Determinant<VDimension>(direction);
  if (!(std::abs(determinant) > 1e-12))
  {
    itkGenericExceptionMacro("SimplicialGrid: the direction matrix is singular");
  }
  m_Origin = origin;
  m_Direction = direction;
  m_CellSize = cellSize;
  m_NumberOfVertices = numberOfVertices;
  UpdateDerivedGeometry();
}

template <unsigned int VDimension>
void
SimplicialGrid<VDimension>::UpdateDerivedGeometry()
{
  std::uint64_t stride = 1;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    m_Strides[axis] = stride;
    stride *= m_NumberOfVertices[axis];
  }
  m_TotalNumberOfVertices = stride;
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      m_GridToPhysical[row][column] = m_Direction[row][column] * m_CellSize[column];
    }
  }
  const double determinant = SimplicialGridDetail::Determinant<VDimension>(m_GridToPhysical);
  m_Handedness = (determinant < 0.0) ? -1 : 1;
  if (std::abs(determinant) > 0.0)
  {
    m_PhysicalToGrid = SimplicialGridDetail::Inverse<VDimension>(m_GridToPhysical, determinant);
  }
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::VertexKeyOf(const GridIndexType & index) const -> VertexKey
{
  VertexKey key = 0;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    key += static_cast<VertexKey>(index[axis]) * m_Strides[axis];
  }
  return key;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::VertexIndexOf(VertexKey key) const -> GridIndexType
{
  GridIndexType index{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    index[axis] = static_cast<std::int64_t>(key % m_NumberOfVertices[axis]);
    key /= m_NumberOfVertices[axis];
  }
  return index;
}

template <unsigned int VDimension>
bool
SimplicialGrid<VDimension>::IsInside(const GridIndexType & index) const
{
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (index[axis] < 0 || index[axis] >= static_cast<std::int64_t>(m_NumberOfVertices[axis]))
    {
      return false;
    }
  }
  return true;
}

template <unsigned int VDimension>
bool
SimplicialGrid<VDimension>::IsOnBorder(const GridIndexType & index) const
{
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (index[axis] == 0 || index[axis] == static_cast<std::int64_t>(m_NumberOfVertices[axis]) - 1)
    {
      return true;
    }
  }
  return false;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::EdgeOffset(unsigned int mask) -> GridIndexType
{
  GridIndexType offset{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    offset[axis] = (mask >> axis) & 1u;
  }
  return offset;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::EdgeKeyOf(const GridIndexType & a, const GridIndexType & b) const -> EdgeKey
{
  // The lower end is the one with the smaller coordinates; the offset between the ends is a 0/1 vector.
  const bool            aIsLower = IsLowerEnd(a, b);
  const GridIndexType & lower = aIsLower ? a : b;
  const GridIndexType & upper = aIsLower ? b : a;
  unsigned int          mask = 0;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    mask |= static_cast<unsigned int>(upper[axis] - lower[axis]) << axis;
  }
  return (VertexKeyOf(lower) << VDimension) | mask;
}

template <unsigned int VDimension>
bool
SimplicialGrid<VDimension>::IsLowerEnd(const GridIndexType & a, const GridIndexType & b)
{
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (a[axis] != b[axis])
    {
      return a[axis] < b[axis];
    }
  }
  return true;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::EdgeVertices(EdgeKey key) const -> std::pair<GridIndexType, GridIndexType>
{
  const unsigned int  mask = static_cast<unsigned int>(key & EdgeDirectionsPerVertex);
  const GridIndexType lower = VertexIndexOf(key >> VDimension);
  const GridIndexType offset = EdgeOffset(mask);
  GridIndexType       upper{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    upper[axis] = lower[axis] + offset[axis];
  }
  return { lower, upper };
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::NeighbourOffsets() -> std::array<GridIndexType, 2 * EdgeDirectionsPerVertex>
{
  std::array<GridIndexType, 2 * EdgeDirectionsPerVertex> offsets{};
  for (unsigned int mask = 1; mask <= EdgeDirectionsPerVertex; ++mask)
  {
    const GridIndexType offset = EdgeOffset(mask);
    GridIndexType       negated{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      negated[axis] = -offset[axis];
    }
    offsets[2 * (mask - 1)] = offset;
    offsets[2 * (mask - 1) + 1] = negated;
  }
  return offsets;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::Permutation(unsigned int p) -> const std::array<unsigned int, VDimension> &
{
  return SimplicialGridDetail::PermutationTable<VDimension>::Get().permutations[p];
}

template <unsigned int VDimension>
int
SimplicialGrid<VDimension>::PermutationParity(unsigned int p)
{
  return SimplicialGridDetail::PermutationTable<VDimension>::Get().parities[p];
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::SimplexKeyOf(const GridIndexType & cubeCorner, unsigned int permutation) const -> SimplexKey
{
  return VertexKeyOf(cubeCorner) * SimplicesPerCube + permutation;
}

template <unsigned int VDimension>
void
SimplicialGrid<VDimension>::DecodeSimplex(SimplexKey key, GridIndexType & cubeCorner, unsigned int & permutation) const
{
  permutation = static_cast<unsigned int>(key % SimplicesPerCube);
  cubeCorner = VertexIndexOf(key / SimplicesPerCube);
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::SimplexVerticesOf(SimplexKey key) const -> SimplexVertices
{
  GridIndexType corner{};
  unsigned int  permutation = 0;
  DecodeSimplex(key, corner, permutation);
  return SimplexVerticesOf(corner, permutation);
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::SimplexVerticesOf(const GridIndexType & cubeCorner, unsigned int permutation)
  -> SimplexVertices
{
  const auto &    axes = Permutation(permutation);
  SimplexVertices vertices{};
  vertices[0] = cubeCorner;
  for (unsigned int step = 0; step < VDimension; ++step)
  {
    vertices[step + 1] = vertices[step];
    ++vertices[step + 1][axes[step]];
  }
  return vertices;
}

template <unsigned int VDimension>
bool
SimplicialGrid<VDimension>::IsCubeInside(const GridIndexType & cubeCorner) const
{
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (cubeCorner[axis] < 0 || cubeCorner[axis] + 1 >= static_cast<std::int64_t>(m_NumberOfVertices[axis]))
    {
      return false;
    }
  }
  return true;
}

template <unsigned int VDimension>
void
SimplicialGrid<VDimension>::SimplicesAroundVertex(const GridIndexType &     vertex,
                                                  std::vector<SimplexKey> & simplices) const
{
  simplices.clear();
  // The vertex is corner `vertex - s` + s of each cube below it; simplex p of that cube contains it
  // exactly when s is a prefix sum e_p(0) + ... + e_p(k-1) of the permutation's axes.
  for (unsigned int cornerMask = 0; cornerMask < (1u << VDimension); ++cornerMask)
  {
    GridIndexType corner = vertex;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      corner[axis] -= (cornerMask >> axis) & 1u;
    }
    if (!IsCubeInside(corner))
    {
      continue;
    }
    const unsigned int prefixLength = TSurfacesSystemInformation::PopulationCount(cornerMask);
    for (unsigned int p = 0; p < SimplicesPerCube; ++p)
    {
      const auto & axes = Permutation(p);
      unsigned int prefixMask = 0;
      for (unsigned int step = 0; step < prefixLength; ++step)
      {
        prefixMask |= 1u << axes[step];
      }
      if (prefixMask == cornerMask)
      {
        simplices.push_back(SimplexKeyOf(corner, p));
      }
    }
  }
}

template <unsigned int VDimension>
bool
SimplicialGrid<VDimension>::LocateSimplex(const GridPointType & point, SimplexKey & simplex) const
{
  GridIndexType                  corner{};
  std::array<double, VDimension> fraction{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    const double upperLimit = static_cast<double>(m_NumberOfVertices[axis] - 1);
    if (!(point[axis] >= 0.0 && point[axis] <= upperLimit))
    {
      return false;
    }
    std::int64_t cell = static_cast<std::int64_t>(std::floor(point[axis]));
    cell = std::min<std::int64_t>(cell, static_cast<std::int64_t>(m_NumberOfVertices[axis]) - 2);
    corner[axis] = cell;
    fraction[axis] = point[axis] - static_cast<double>(cell);
  }
  // Simplex p holds the points whose fractional coordinates decrease along p's axis order.
  std::array<unsigned int, VDimension> axes{};
  std::iota(axes.begin(), axes.end(), 0u);
  std::stable_sort(
    axes.begin(), axes.end(), [&fraction](unsigned int a, unsigned int b) { return fraction[a] > fraction[b]; });
  const auto & table = SimplicialGridDetail::PermutationTable<VDimension>::Get().permutations;
  const auto   found = std::find(table.begin(), table.end(), axes);
  simplex = SimplexKeyOf(corner, static_cast<unsigned int>(found - table.begin()));
  return true;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::GridToPhysical(const GridPointType & gridPoint) const -> PointType
{
  PointType point = m_Origin;
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      point[row] += m_GridToPhysical[row][column] * gridPoint[column];
    }
  }
  return point;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::PhysicalToGrid(const PointType & point) const -> GridPointType
{
  GridPointType gridPoint{};
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      gridPoint[row] += m_PhysicalToGrid[row][column] * (point[column] - m_Origin[column]);
    }
  }
  return gridPoint;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::PhysicalToGridVector(const VectorType & vector) const -> GridPointType
{
  GridPointType gridVector{};
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      gridVector[row] += m_PhysicalToGrid[row][column] * vector[column];
    }
  }
  return gridVector;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::GridToPhysicalVector(const GridPointType & gridVector) const -> VectorType
{
  VectorType vector{};
  vector.Fill(0.0);
  for (unsigned int row = 0; row < VDimension; ++row)
  {
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      vector[row] += m_GridToPhysical[row][column] * gridVector[column];
    }
  }
  return vector;
}

template <unsigned int VDimension>
auto
SimplicialGrid<VDimension>::ToGridPoint(const GridIndexType & index) -> GridPointType
{
  GridPointType point{};
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    point[axis] = static_cast<double>(index[axis]);
  }
  return point;
}

template <unsigned int VDimension>
void
SimplicialGrid<VDimension>::Print(std::ostream & os, Indent indent) const
{
  os << indent << "NumberOfVertices: [";
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    os << (axis ? ", " : "") << m_NumberOfVertices[axis];
  }
  os << "]" << std::endl;
  os << indent << "TotalNumberOfVertices: " << m_TotalNumberOfVertices << std::endl;
  os << indent << "Origin: " << m_Origin << std::endl;
  os << indent << "Direction: " << m_Direction << std::endl;
  os << indent << "CellSize: " << m_CellSize << std::endl;
  os << indent << "Handedness: " << m_Handedness << std::endl;
}

} // end namespace itk

#endif
