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
#ifndef itkSimplicialGridIsoContour_h
#define itkSimplicialGridIsoContour_h

#include "itkSimplicialGrid.h"

#include <array>

namespace itk
{

/** \class SimplicialGridIsoContour
 * \brief Marching triangles / tetrahedra: the piece of a model inside one boundary simplex.
 *
 * Thesis section 4.3.1 and 6.1.1 (Figures 4.4 and 6.2). A simplex whose vertices are partly inside a model
 * (the "inside mask" over its D + 1 vertices in path order) holds one segment in 2D, and one triangle or
 * one quadrilateral (two triangles) in 3D. Each element's nodes lie on the simplex edges that join an
 * inside vertex to an outside one. Unlike marching cubes there is no ambiguous case.
 *
 * The pieces are oriented in grid space: a segment has the inside on its left, a triangle's normal
 * (n1 - n0) x (n2 - n0) points to the outside. Because the Kuhn simplices of one cube differ in
 * handedness, the table is built per permutation from the actual vertex coordinates, with nodes at edge
 * midpoints; a node anywhere strictly inside its edge keeps that orientation.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT SimplicialGridIsoContour
{
public:
  using GridType = SimplicialGrid<VDimension>;
  static constexpr unsigned int VerticesPerSimplex = VDimension + 1;
  static constexpr unsigned int NodesPerElement = VDimension;
  static constexpr unsigned int MaximumElementsPerPiece = (VDimension == 2) ? 1 : 2;

  /** A simplex edge by its local vertex numbers, inside end first. */
  struct LocalEdge
  {
    unsigned char inside{ 0 };
    unsigned char outside{ 0 };
  };

  struct Piece
  {
    unsigned int                                                                numberOfElements{ 0 };
    std::array<std::array<LocalEdge, NodesPerElement>, MaximumElementsPerPiece> elements{};
  };

  /** The piece for simplex permutation `permutation` and inside mask `insideMask` (bit i = local vertex i). */
  static const Piece &
  GetPiece(unsigned int permutation, unsigned int insideMask)
  {
    return Table::Get().pieces[permutation][insideMask];
  }

private:
  using GridPointType = typename GridType::GridPointType;
  static constexpr unsigned int NumberOfMasks = 1u << VerticesPerSimplex;

  struct Table
  {
    std::array<std::array<Piece, NumberOfMasks>, GridType::SimplicesPerCube> pieces{};

    Table()
    {
      for (unsigned int p = 0; p < GridType::SimplicesPerCube; ++p)
      {
        const auto vertices = ReferenceVertices(p);
        for (unsigned int mask = 1; mask + 1 < NumberOfMasks; ++mask)
        {
          pieces[p][mask] = BuildPiece(vertices, mask);
        }
      }
    }

    static const Table &
    Get()
    {
      static const Table table;
      return table;
    }
  };

  static std::array<GridPointType, VerticesPerSimplex>
  ReferenceVertices(unsigned int permutation)
  {
    std::array<GridPointType, VerticesPerSimplex> vertices{};
    const auto &                                  axes = GridType::Permutation(permutation);
    for (unsigned int step = 0; step < VDimension; ++step)
    {
      vertices[step + 1] = vertices[step];
      vertices[step + 1][axes[step]] += 1.0;
    }
    return vertices;
  }

  static GridPointType
  Midpoint(const std::array<GridPointType, VerticesPerSimplex> & vertices, const LocalEdge & edge)
  {
    GridPointType midpoint{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      midpoint[axis] = 0.5 * (vertices[edge.inside][axis] + vertices[edge.outside][axis]);
    }
    return midpoint;
  }

  /** Signed measure of the element relative to the outside direction: positive when correctly oriented. */
  static double
  OrientationAgainst(const std::array<GridPointType, VerticesPerSimplex> & vertices,
                     const std::array<LocalEdge, NodesPerElement> &        element,
                     const GridPointType &                                 outsideDirection)
  {
    std::array<GridPointType, NodesPerElement> nodes{};
    for (unsigned int n = 0; n < NodesPerElement; ++n)
    {
      nodes[n] = Midpoint(vertices, element[n]);
    }
    if constexpr (VDimension == 2)
    {
      // Inside on the left means the outside direction is to the right of n0 -> n1.
      const double tx = nodes[1][0] - nodes[0][0];
      const double ty = nodes[1][1] - nodes[0][1];
      return ty * outsideDirection[0] - tx * outsideDirection[1];
    }
    else
    {
      const double ux = nodes[1][0] - nodes[0][0], uy = nodes[1][1] - nodes[0][1], uz = nodes[1][2] - nodes[0][2];
      const double wx = nodes[2][0] - nodes[0][0], wy = nodes[2][1] - nodes[0][1], wz = nodes[2][2] - nodes[0][2];
      return (uy * wz - uz * wy) * outsideDirection[0] + (uz * wx - ux * wz) * outsideDirection[1] +
             (ux * wy - uy * wx) * outsideDirection[2];
    }
  }

  static Piece
  BuildPiece(const std::array<GridPointType, VerticesPerSimplex> & vertices, unsigned int mask)
  {
    std::array<unsigned char, VerticesPerSimplex> inside{}, outside{};
    unsigned int                                  insideCount = 0, outsideCount = 0;
    GridPointType                                 insideCentroid{}, outsideCentroid{};
    for (unsigned char v = 0; v < VerticesPerSimplex; ++v)
    {
      const bool isInside = (mask >> v) & 1u;
      (isInside ? inside[insideCount++] : outside[outsideCount++]) = v;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        (isInside ? insideCentroid : outsideCentroid)[axis] += vertices[v][axis];
      }
    }
    GridPointType outsideDirection{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      outsideDirection[axis] = outsideCentroid[axis] / outsideCount - insideCentroid[axis] / insideCount;
    }

    Piece piece;
    if (insideCount * outsideCount == VDimension)
    {
      // One inside or one outside vertex: the crossing edges form one element. (Their count is the product,
      // NodesPerElement; the bound says so to the compiler, which cannot see it and warns.)
      unsigned int n = 0;
      for (unsigned int i = 0; i < insideCount; ++i)
      {
        for (unsigned int o = 0; o < outsideCount && n < NodesPerElement; ++o)
        {
          piece.elements[0][n++] = LocalEdge{ inside[i], outside[o] };
        }
      }
      piece.numberOfElements = 1;
    }
    else if constexpr (VDimension == 3)
    {
      // 3D, two inside and two outside vertices: the quadrilateral i0o0, i0o1, i1o1, i1o0 split along
      // its first diagonal.
      const LocalEdge a{ inside[0], outside[0] }, b{ inside[0], outside[1] };
      const LocalEdge c{ inside[1], outside[1] }, d{ inside[1], outside[0] };
      piece.elements[0] = { a, b, c };
      piece.elements[1] = { a, c, d };
      piece.numberOfElements = 2;
    }
    for (unsigned int e = 0; e < piece.numberOfElements; ++e)
    {
      if (OrientationAgainst(vertices, piece.elements[e], outsideDirection) < 0.0)
      {
        std::swap(piece.elements[e][0], piece.elements[e][1]);
      }
    }
    return piece;
  }
};

} // end namespace itk

#endif
