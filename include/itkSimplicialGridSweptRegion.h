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
#ifndef itkSimplicialGridSweptRegion_h
#define itkSimplicialGridSweptRegion_h

#include "itkSimplicialGridPredicates.h"

namespace itk
{

/** \class SimplicialGridSweptRegion
 * \brief Phase 2 of the reparameterization: did a model element sweep over ("burn") a grid vertex?
 *
 * Thesis section 4.3.2 (Definitions 4.5 and 4.6, Figure 4.8 and Appendix B) in 2D and section 6.1.2 in 3D:
 * an element moving from its old to its new position bounds a polygon (2D: p1, p1', p2', p2) or an
 * eight-faced polyhedron (3D: the old and the new triangle and the three side quads, each split into
 * two triangles), and a grid vertex is burned when it lies inside.
 *
 * The thesis labels the vertex by classifying the new nodes into the subspaces cut by the lines
 * (planes) through the old nodes and the vertex, with one more test against the new element for the
 * ambiguous cases. Those subspace tests are half-space tests of the vertex against the lines (planes)
 * of the swept boundary and of one diagonal, which is exactly what is evaluated here: the polygon is
 * split into the fan triangles (p1, p1', p2') and (p1, p2', p2), the polyhedron into the tetrahedra
 * from p1 to its faces, and the signed memberships of the vertex in those pieces are summed. The sum is
 * the winding number of the swept boundary around the vertex, exact for every one of the 16 subspace
 * combinations of Figure 4.8, the ambiguous ones included, and for twisted (non-convex, self-crossing)
 * sweeps.
 *
 * We use the winding number's sign where the thesis uses parity (the "one or three crossings" rule):
 * +1 means the element moved forward over the vertex (from the burned side towards the unburned side),
 * and only that burns it. A part of an element that moves backwards, into its own model, therefore never
 * burns a vertex outside the model, which parity would do for the backward lobe of a twisted sweep.
 *
 * Conventions (grid space): a 2D element p1 -> p2 has the burned side on its left; a 3D element
 * (p1, p2, p3) has its normal (p2 - p1) x (p3 - p1) pointing to the unburned side.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT SimplicialGridSweptRegion
{
public:
  using Predicates = SimplicialGridPredicates<VDimension>;
  using FixedPointType = typename Predicates::FixedPointType;

  /** 2D: winding number around `vertex` of the boundary swept by the element old1 -> old2 moving to
   * new1 -> new2: +1 when swept forward, -1 when swept backward, 0 when not swept. */
  static int
  SegmentWinding(const FixedPointType & old1,
                 const FixedPointType & old2,
                 const FixedPointType & new1,
                 const FixedPointType & new2,
                 const FixedPointType & vertex)
  {
    return TriangleMembership(old1, new1, new2, vertex) + TriangleMembership(old1, new2, old2, vertex);
  }

  /** 3D: winding number around `vertex` of the closed surface swept by the triangle old[0..2] moving to
   * new[0..2]. Side quad i joins the element edge (old[i], old[i+1]); `diagonalFromFirst[i]` splits it
   * along old[i] -- new[i+1] when true and along old[i+1] -- new[i] when false. Neighbouring elements
   * must split a shared side alike (the engine chooses by node identifier) so that their swept regions
   * tile without gaps or overlaps. */
  static int
  TriangleWinding(const std::array<FixedPointType, 3> & oldNodes,
                  const std::array<FixedPointType, 3> & newNodes,
                  const std::array<bool, 3> &           diagonalFromFirst,
                  const FixedPointType &                vertex)
  {
    // Cone decomposition from the apex oldNodes[0]: faces through the apex span flat tetrahedra and
    // contribute nothing, so only the remaining faces are visited.
    const FixedPointType & apex = oldNodes[0];
    int                    winding = ConeMembership(apex, newNodes[0], newNodes[1], newNodes[2], vertex);
    for (unsigned int side = 0; side < 3; ++side)
    {
      const unsigned int     next = (side + 1) % 3;
      const FixedPointType & a = oldNodes[side];
      const FixedPointType & b = oldNodes[next];
      const FixedPointType & an = newNodes[side];
      const FixedPointType & bn = newNodes[next];
      if (diagonalFromFirst[side])
      {
        winding += ConeMembership(apex, a, b, bn, vertex);
        winding += ConeMembership(apex, a, bn, an, vertex);
      }
      else
      {
        winding += ConeMembership(apex, a, b, an, vertex);
        winding += ConeMembership(apex, b, bn, an, vertex);
      }
    }
    return winding;
  }

  /** 2D: +1 / -1 when the perturbed vertex is inside the counter-clockwise / clockwise triangle a, b, c. */
  static int
  TriangleMembership(const FixedPointType & a,
                     const FixedPointType & b,
                     const FixedPointType & c,
                     const FixedPointType & vertex)
  {
    const int orientation = Predicates::Orientation(a, b, c);
    if (orientation == 0)
    {
      return 0;
    }
    if (Predicates::PerturbedOrientation(a, b, vertex) != orientation ||
        Predicates::PerturbedOrientation(b, c, vertex) != orientation ||
        Predicates::PerturbedOrientation(c, a, vertex) != orientation)
    {
      return 0;
    }
    return orientation;
  }

  /** 3D: the signed membership of the perturbed vertex in the tetrahedron (apex, a, b, c): the sign of its
   * volume when the vertex is inside, else 0. */
  static int
  ConeMembership(const FixedPointType & apex,
                 const FixedPointType & a,
                 const FixedPointType & b,
                 const FixedPointType & c,
                 const FixedPointType & vertex)
  {
    const int orientation = Predicates::Orientation(apex, a, b, c);
    if (orientation == 0)
    {
      return 0;
    }
    // Barycentric signs; the perturbed query always comes last, so odd moves of it flip the sign.
    if (-Predicates::PerturbedOrientation(a, b, c, vertex) != orientation ||
        Predicates::PerturbedOrientation(apex, b, c, vertex) != orientation ||
        -Predicates::PerturbedOrientation(apex, a, c, vertex) != orientation ||
        Predicates::PerturbedOrientation(apex, a, b, vertex) != orientation)
    {
      return 0;
    }
    return orientation;
  }
};

} // end namespace itk

#endif
