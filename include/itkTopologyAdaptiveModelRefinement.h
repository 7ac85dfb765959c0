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
#ifndef itkTopologyAdaptiveModelRefinement_h
#define itkTopologyAdaptiveModelRefinement_h

#include "itkTopologyAdaptiveModelQueries.h"

#include <array>
#include <vector>

namespace itk
{

/** \class TopologyAdaptiveModelRefinement
 * \brief The coarse-to-fine copy: starts a model on a grid of half the cell size as the exact copy of a model
 * on the coarser grid.
 *
 * McInerney's thesis, sections 5.1.3 and 6.2.2: when grid resolutions are multiples of a coarse one, the
 * finer grid keeps the coarse model's nodes. The copy is exact because every vertex of the finer grid is a
 * coarse vertex or the midpoint of a coarse edge, and every finer edge lies in one coarse simplex:
 *  -# LabelVertices(): a vertex takes its coarse vertex's label; a midpoint is inside when the node of its
 *     coarse edge lies beyond it (on the threads, row by row). A topology-preserving copy first burns no
 *     midpoint of a crossed coarse edge, which gives the coarse burned set's topology by construction, and
 *     then, in AddSimpleMidpoints(), burns those the exact copy burns one after another while each is a
 *     simple point: the copy is then exact wherever that keeps the topology;
 *  -# BuildFineSimplices(): only the 2^D finer simplices inside each coarse boundary simplex can be boundary
 *     simplices; they are built from the labels;
 *  -# PlaceNodes(): each new node goes where its edge meets the coarse model's elements (half a coarse edge:
 *     the coarse node itself; a coarse face: the model's trace in it; through a tetrahedron: its triangles),
 *     falling back to bisection of the coarse model's exact inside test.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TopologyAdaptiveModelRefinement
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TopologyAdaptiveModelRefinement);

  using BoundaryType = TopologyAdaptiveModelBoundary<VDimension>;
  using QueriesType = TopologyAdaptiveModelQueries<VDimension>;
  using GridType = typename BoundaryType::GridType;
  using GridIndexType = typename GridType::GridIndexType;
  using GridPointType = typename GridType::GridPointType;
  using SimplexKey = typename GridType::SimplexKey;
  using Burning = typename BoundaryType::Burning;
  using ModelIdentifier = typename BoundaryType::ModelIdentifier;
  using NodeIdentifier = typename BoundaryType::NodeIdentifier;
  using Node = typename BoundaryType::Node;

  /** `fine` is allocated on the refined grid and unseeded; `coarse` is the model to copy. With
   * `keepCoarseTopology` (topology-preserving models) a midpoint of a crossed coarse edge burns only as a
   * simple point of the coarse burned set subdivided (see LabelRow() and AddSimpleMidpoints()). */
  TopologyAdaptiveModelRefinement(BoundaryType & fine, const BoundaryType & coarse, bool keepCoarseTopology)
      : m_Fine(fine), m_Coarse(coarse), m_CoarseQueries(coarse), m_KeepCoarseTopology(keepCoarseTopology)
  {}
  ~TopologyAdaptiveModelRefinement() = default;

  /** Whether `fine` is `coarse` refined once: same origin and direction, half the cell size, and at least
   * twice as many cells along each axis. */
  static bool
  RefinesGridOf(const GridType & fine, const GridType & coarse);

  /** Makes the copy. */
  void
  Run();

private:
  /** The coarse vertices an edge of the fine grid spans (its ends are coarse vertices or midpoints of coarse
   * edges), and their coarse labels: at most four (two midpoints of opposite edges of a tetrahedron). */
  struct SpannedCoarseVertices
  {
    std::array<GridIndexType, 4>   vertices{};
    std::array<ModelIdentifier, 4> labels{};
    std::size_t                    count{ 0 };
  };
  /** A fine edge from its inside end u along r (to the outside end), in fine grid coordinates. */
  struct FineEdge
  {
    GridPointType                  inside{};
    std::array<double, VDimension> along{};
    GridIndexType                  insideVertex{};
    GridIndexType                  outsideVertex{};
  };

  /** Step 1: every vertex takes its label from the coarse model, on the workers while the caller runs
   * `alongside()` (which must not touch the labels). */
  template <typename TAlongside>
  void
  LabelVertices(TAlongside && alongside);
  /** The box of coarse vertices outside which none is burned: the coarse nodes' box grown by a vertex when the model
   * expands (its burned regions are enclosed by its nodes), the whole grid otherwise. */
  std::pair<GridIndexType, GridIndexType>
  CoarseBurnedBox() const;
  /** The labels of one row of fine vertices along axis 0; returns how many are burned. */
  std::uint32_t
  LabelRow(std::size_t row);
  /** Step 1b, topology-preserving copies: the midpoints the exact copy burns and LabelRow() left unburned,
   * each burned while it is a simple point, in row order, until none is left that is. */
  void
  AddSimpleMidpoints();
  /** Step 2: the fine simplices inside the coarse boundary simplices, in the coarse keys' order. */
  void
  BuildFineSimplices(const std::vector<SimplexKey> & coarseSimplices, std::vector<NodeIdentifier> & newNodes);
  /** Plans the fine boundary simplices inside coarse simplices [first, end) of `coarseSimplices`. */
  void
  PlanFineSimplices(const std::vector<SimplexKey> &      coarseSimplices,
                    std::size_t                          first,
                    std::size_t                          end,
                    typename BoundaryType::SimplexPlan & plan) const;
  /** Step 3: each new node where its edge meets the coarse model. */
  void
  PlaceNodes(const std::vector<NodeIdentifier> & newNodes);

  /** Where a node's fine edge meets the coarse model, as a parameter from the inside end. */
  double
  ParameterFromCoarseModel(const Node & node) const;
  SpannedCoarseVertices
  SpannedBy(const FineEdge & edge) const;
  /** A coarse node's position doubled into fine grid space; false when the coarse edge has no node. */
  bool
  CoarseNodeAt(const GridIndexType & from, const GridIndexType & to, GridPointType & position) const;
  /** The parameter of a point projected onto the fine edge. */
  static double
  ProjectOntoEdge(const FineEdge & edge, const GridPointType & point);
  /** Half a coarse edge: the coarse node itself. NaN when the coarse edge has no node. */
  double
  ParameterOnCoarseEdge(const FineEdge & edge, const SpannedCoarseVertices & spanned, ModelIdentifier model) const;
  /** Inside a coarse triangle (a face in 3D): where the fine edge meets the line through the model's nodes on
   * the triangle's two crossing edges. NaN when the trace is not one segment. */
  double
  ParameterOnCoarseFace(const FineEdge & edge, const SpannedCoarseVertices & spanned, ModelIdentifier model) const;
  /** Through the inside of a coarse tetrahedron: the farthest crossing with the model's elements there. NaN
   * when none is crossed. */
  double
  ParameterInCoarseTetrahedron(const FineEdge & edge, ModelIdentifier model) const;
  /** Anything else (models meeting inside one coarse simplex, rounding at a vertex): bisection of the coarse
   * model's exact inside test. */
  double
  ParameterByBisection(const FineEdge & edge, ModelIdentifier model) const;

  BoundaryType &       m_Fine;
  const BoundaryType & m_Coarse;
  const QueriesType    m_CoarseQueries;
  const bool           m_KeepCoarseTopology;
  /** CoarseBurnedBox(), found by LabelVertices(): rows of fine vertices beyond it copy zeros without reading the
   * coarse labels (at 1024^3 their scan was 0.28 s of a 0.6 s run). */
  std::pair<GridIndexType, GridIndexType> m_CoarseBurnedBox{};
  /** Per row of fine vertices: the midpoints left to AddSimpleMidpoints(), with the exact copy's label. */
  std::vector<std::vector<Burning>> m_MidpointsOfRow{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTopologyAdaptiveModelRefinement.hxx"
#endif

#endif
