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
#ifndef itkTSurfaceClassicalModelMeshFilter_h
#define itkTSurfaceClassicalModelMeshFilter_h

#include "itkCovariantVector.h"
#include "itkImage.h"
#include "itkMesh.h"
#include "itkMeshToMeshFilter.h"
#include "itkTSurfaceForceSource.h"
#include "itkTSurfaceParameters.h"
#include "itkTSurfacesCompatibility.h"

#include <array>
#include <vector>

namespace itk
{

/** \class TSurfaceClassicalModelMeshFilter
 * \brief A T-snake or T-surface converted to the classical model: the grid is discarded and the same nodes keep
 * evolving under the internal and image forces, so that they spread evenly along the model.
 *
 * Thesis section 5.1.4 (conversion to a classical snake, Fig. 5.8), 6.2.2 (to a classical deformable surface,
 * Fig. 6.11) and 4.2 (the forces). The input is a closed mesh as TSurfaceImageToMeshFilter writes it: in 2D line
 * cells forming closed loops, each running counter-clockwise around its inside; in 3D triangles with outward normals
 * by the right-hand rule, every edge in exactly two of them. The output has the same points, in the same order,
 * moved, and the same cells: no reparameterisation, so no topology change.
 *
 * Each of NumberOfTimeSteps explicit Euler steps moves node i by (TimeStep / Damping) times the sum of (the forces
 * of docs/DESIGN.md, "the forces, written out", our reading of the thesis's garbled eq. 4.1-4.7):
 * - tension, per element (2D segment, 3D triangle edge) r = x_j - x_i: e = |r| - l, node i feels +a e r/|r| and
 *   node j the opposite;
 * - rigidity: d_i = x_i - mean of its neighbours (the nodes it shares an element with), divided by l; node i feels
 *   -b d_i and each of its n neighbours +b d_i / n;
 * - inflation q F(x_i) n_i with the outward unit normal n_i (2D: across the chord of the two neighbours; 3D: the
 *   area-weighted mean of the incident triangles' normals), when a speed image F is given; with the edge potential
 *   P in [-1, 0] also given, a retreating node (F < 0) feels q F (1 + P) n_i instead, so that it stops on a strong
 *   edge as in TSurfaceImageToMeshFilter (EdgeStoppedRetreat);
 * - edge force p ((-grad P)(x_i) . n_i) n_i, when the edge force image (TSurfaceEdgePotentialImageFilter's output 0)
 *   is given: its component along the normal only. The tangential part of -grad P moves nodes along the model
 *   towards the strongest stretches of edge and so bunches them, against what the conversion is for; the normal
 *   part is what holds the shape on the edge, and the tangential motion is left to the internal forces.
 * The images are interpolated linearly; a node beyond the image feels F = -1 and no edge force.
 *
 * The rest length l. In the T-snake it is the element's length one step earlier (a viscoelastic spring, thesis
 * 4.2.1), which resists change but never evens the spacing, and the reparameterisation resets it every deformation
 * step. Without the grid nothing resets it, and what the thesis shows after the conversion (Figs. 5.8, 6.11) is
 * nodes spread evenly: so the classical model gives every element of a connected component one rest length, the
 * component's mean element length when the filter starts. Stretched elements then pull, short ones push, and the
 * total length is kept to first order. The same l scales the rigidity (the thesis divides it by the neighbour
 * distance, for scale invariance): one length per component keeps the force linear in the positions, and the
 * stable step does not collapse at the very short elements that marching simplices leave.
 *
 * TimeStep 0 chooses the step from the stability bound of explicit Euler, dt < 2 gamma / lambda_max, with
 * lambda_max bounded by 2 a v (v the largest number of neighbours of a node, Gershgorin's bound of the springs) plus
 * 4 b / l (the rigidity is b / l times a squared averaging difference, whose eigenvalues lie in [0, 4]) plus p times
 * a bound of the edge force's Jacobian (its largest difference between neighbouring pixels per length, times
 * sqrt(D)), halved for a margin; and, with a speed image, q dt / gamma at most a tenth of the shortest l, since F
 * jumps at the boundary and a node there chatters by that much. Derived here; the thesis chooses dt by hand.
 *
 * For a regular polygon of radius r and N nodes (theta = 2 pi / N) under rigidity alone, each step scales r by
 * 1 - (dt / gamma) (b / l) (1 - cos theta)^2; under tension alone it does not move (test
 * ACircleUnderTheInternalForcesFollowsTheClosedForm).
 *
 * Back to the T-snake: TSurfaceModelSeeding::FromMeshAndInsidePoints.
 *
 * \ingroup TSurfaces
 */
template <typename TMesh,
          typename TSpeedImage = Image<float, TMesh::PointDimension>,
          typename TForceImage = Image<CovariantVector<float, TMesh::PointDimension>, TMesh::PointDimension>>
class ITK_TEMPLATE_EXPORT TSurfaceClassicalModelMeshFilter : public MeshToMeshFilter<TMesh, TMesh>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TSurfaceClassicalModelMeshFilter);

  using Self = TSurfaceClassicalModelMeshFilter;
  using Superclass = MeshToMeshFilter<TMesh, TMesh>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(TSurfaceClassicalModelMeshFilter, MeshToMeshFilter);

  static constexpr unsigned int Dimension = TMesh::PointDimension;
  static_assert(Dimension == 2 || Dimension == 3, "the classical model is a closed curve (2D) or surface (3D)");
  using MeshType = TMesh;
  using SpeedImageType = TSpeedImage;
  using ForceImageType = TForceImage;
  using PointIdentifier = typename MeshType::PointIdentifier;
  using VectorType = Vector<double, Dimension>;

  /** The inflation speed F (TSurfaceInflationSpeedImageFilter's output; optional). */
  void
  SetSpeedImage(const SpeedImageType * speed);
  const SpeedImageType *
  GetSpeedImage() const;
  /** The edge force field -grad P (TSurfaceEdgePotentialImageFilter's output 0; optional). */
  void
  SetEdgeForceImage(const ForceImageType * force);
  const ForceImageType *
  GetEdgeForceImage() const;
  /** The edge potential P in [-1, 0] (TSurfaceEdgePotentialImageFilter::GetPotential(); optional): with it a
   * retreating node is pushed back with q F (1 + P). */
  using PotentialImageType = Image<float, Dimension>;
  void
  SetEdgePotentialImage(const PotentialImageType * potential);
  const PotentialImageType *
  GetEdgePotentialImage() const;

  /* The defaults and ranges of the parameters below are those of TSurfaceParameters, which the filter applies; a
   * test checks that each comment states them as the table does. */

  /** a: spring constant of the tension towards the component's mean element length; ten times the T-snake's, since
   * here the springs alone even the spacing (measured on the phantoms of the tests: 0.2 leaves the spread of the
   * element lengths as it was after 200 steps, 2 halves it). Range [0, 10]; default 2. */
  itkSetMacro(Tension, double);
  itkGetConstMacro(Tension, double);
  /** b: weight of the pull towards the neighbours' centroid. Range [0, 10]; default 0.4. */
  itkSetMacro(Rigidity, double);
  itkGetConstMacro(Rigidity, double);
  /** p: weight of the edge force (used with an edge force image). Range [0, 10]; default 3. */
  itkSetMacro(EdgeWeight, double);
  itkGetConstMacro(EdgeWeight, double);
  /** q: weight of the inflation q F n (used with a speed image). Range [0, 10]; default 1. */
  itkSetMacro(InflationWeight, double);
  itkGetConstMacro(InflationWeight, double);
  /** m: with an edge potential P, a retreating node (F < 0) is pushed back with q F (1 + P)^m, as in
   * TSurfaceImageToMeshFilter, so that a T-surface's result converted here stays where its edge force held it.
   * Range [0, 16]; default 3. */
  itkSetMacro(RetreatFadingPower, double);
  itkGetConstMacro(RetreatFadingPower, double);
  /** gamma: damping; a node's velocity is the sum of its forces divided by gamma. Range (0, 100]; default 1. */
  itkSetMacro(Damping, double);
  itkGetConstMacro(Damping, double);
  /** dt: time step; 0 chooses it from the stability bound. Range [0, 1e6]; default 0. */
  itkSetMacro(TimeStep, double);
  itkGetConstMacro(TimeStep, double);
  /** N: explicit Euler steps of one update. Range [0, 1e7]; default 200. */
  itkSetMacro(NumberOfTimeSteps, unsigned int);
  itkGetConstMacro(NumberOfTimeSteps, unsigned int);

  /** The time step the last update used (TimeStep, or the automatic one). */
  itkGetConstMacro(TimeStepUsed, double);

protected:
  TSurfaceClassicalModelMeshFilter();
  ~TSurfaceClassicalModelMeshFilter() override = default;

  /** Step 1, ReadTopology: the elements, neighbours and components, checked closed. Step 2: rest lengths and time
   * step. Step 3, TimeStepOnce N times. Step 4: the output, the input's cells and moved points. */
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** The connectivity the forces need, read once from the mesh. */
  struct Topology
  {
    /** Every element edge once (2D: the segments; 3D: the triangles' edges), as (lower, higher) point ids. */
    std::vector<std::array<std::size_t, 2>> Edges;
    std::vector<std::vector<std::size_t>>   Neighbours;
    /** 2D: the next and previous point along each loop; 3D: the triangles, as oriented. */
    std::vector<std::size_t>                Next, Previous;
    std::vector<std::array<std::size_t, 3>> Triangles;
    /** The connected component of each point, and each component's rest length l. */
    std::vector<std::size_t> Component;
    std::vector<double>      RestLength;
  };

  void
  VerifyParameters() const;
  Topology
  ReadTopology(const MeshType * mesh) const;
  void
  ReadLoops(const MeshType * mesh, Topology & topology) const;
  void
  ReadTriangles(const MeshType * mesh, Topology & topology) const;
  /** Neighbour lists and components from the edges. */
  static void
  ConnectEdges(std::size_t points, Topology & topology);
  static void
  SetRestLengths(const std::vector<VectorType> & positions, Topology & topology);
  double
  ChooseTimeStep(const Topology & topology) const;
  /** The largest forward difference of the edge force image per physical length, times sqrt(D) (0 without it). */
  double
  LargestForceDerivative() const;
  /** The outward unit normal at every point (zero where it is undefined). */
  std::vector<VectorType>
  Normals(const std::vector<VectorType> & positions, const Topology & topology) const;
  /** The sum of the internal forces on every point. */
  std::vector<VectorType>
  InternalForces(const std::vector<VectorType> & positions, const Topology & topology) const;
  /** Adds q F n and p (-grad P) at every point. */
  void
  AddImageForces(const std::vector<VectorType> & positions,
                 const Topology &                topology,
                 std::vector<VectorType> &       forces) const;
  void
  TimeStepOnce(std::vector<VectorType> & positions, const Topology & topology, double timeStep) const;

  double       m_Tension{ TSurfaceParameters::Default(TSurfaceParameters::Id::ClassicalTension) };
  double       m_Rigidity{ TSurfaceParameters::Default(TSurfaceParameters::Id::ClassicalRigidity) };
  double       m_EdgeWeight{ TSurfaceParameters::Default(TSurfaceParameters::Id::ClassicalEdgeWeight) };
  double       m_InflationWeight{ TSurfaceParameters::Default(TSurfaceParameters::Id::ClassicalInflationWeight) };
  double       m_RetreatFadingPower{ TSurfaceParameters::Default(TSurfaceParameters::Id::ClassicalRetreatFadingPower) };
  double       m_Damping{ TSurfaceParameters::Default(TSurfaceParameters::Id::ClassicalDamping) };
  double       m_TimeStep{ TSurfaceParameters::Default(TSurfaceParameters::Id::ClassicalTimeStep) };
  unsigned int m_NumberOfTimeSteps{ TSurfaceParameters::DefaultWholeNumber(
    TSurfaceParameters::Id::ClassicalNumberOfTimeSteps) };
  double       m_TimeStepUsed{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTSurfaceClassicalModelMeshFilter.hxx"
#endif

#endif
