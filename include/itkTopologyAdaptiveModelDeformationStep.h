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
#ifndef itkTopologyAdaptiveModelDeformationStep_h
#define itkTopologyAdaptiveModelDeformationStep_h

#include "itkSimplicialGridPredicates.h"
#include "itkTopologyAdaptiveModelBoundary.h"
#include "itkTSurfacesWorkerTeam.h"

#include <functional>
#include <vector>

namespace itk
{

/** \class TopologyAdaptiveModelDeformationStep
 * \brief One deformation step of the ACD engine, and the working memory it keeps from step to step.
 *
 * McInerney's thesis, section 4.3.4 (the algorithm) and 6.1 (3D). Run() is, as named steps:
 *  -# GatherActiveFront(): the nodes of the active simplices' elements move; every element touching one
 *     sweeps, and its other nodes join the front as fixed neighbours;
 *  -# N time steps of explicit Euler: ComputeFrontNormals(), the caller's velocity function, AdvanceFront()
 *     (each node kept within one cell of where the step began, clamped and counted);
 *  -# CommitMovedPositions(): the moved positions become the nodes';
 *  -# phase 2, FindSweptVertices(): the grid vertices the elements swept forward over burn (the signed winding
 *     number of the swept region, with exact predicates), filtered by the simple-point test when topology is
 *     preserved; once burned a vertex stays burned;
 *  -# phase 1, RecordGridEdgeCrossingsAlongside(): the moved elements' crossings with the grid edges that now
 *     cross the boundary, on the worker threads while the calling thread rebuilds the simplices around the
 *     burned vertices (the two share no written data);
 *  -# ReattachNodesToEdges(): every moved or new node goes back on its grid edge at the crossing nearest the
 *     edge's unburned end;
 *  -# UpdateTemperatures(): every active simplex not rebuilt in this step ages by one step, unless one of its
 *     nodes still advances along its edge (Settings::freezingMotion); at the freezing temperature it freezes.
 * The passes over nodes and elements run on the worker team; each item writes only its own results and lists
 * are merged in a fixed order, so the result does not depend on the number of threads.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TopologyAdaptiveModelDeformationStep
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TopologyAdaptiveModelDeformationStep);

  using BoundaryType = TopologyAdaptiveModelBoundary<VDimension>;
  using GridType = typename BoundaryType::GridType;
  using GridIndexType = typename GridType::GridIndexType;
  using GridPointType = typename GridType::GridPointType;
  using VertexKey = typename GridType::VertexKey;
  using PointType = typename GridType::PointType;
  using VectorType = typename GridType::VectorType;
  using ModelIdentifier = typename BoundaryType::ModelIdentifier;
  using NodeIdentifier = typename BoundaryType::NodeIdentifier;
  using ElementIdentifier = typename BoundaryType::ElementIdentifier;
  using Node = typename BoundaryType::Node;
  using Element = typename BoundaryType::Element;
  using Burning = typename BoundaryType::Burning;
  using Predicates = SimplicialGridPredicates<VDimension>;
  using FixedPointType = typename Predicates::FixedPointType;
  static constexpr std::uint32_t NotInFront = BoundaryType::NotInFront;

  /** What the velocity function sees: the nodes that move in this deformation step, then the fixed nodes
   * next to them. All in physical space. */
  struct ActiveFront
  {
    /** Moving nodes are 0 .. NumberOfMovingNodes-1; fixed neighbours follow. */
    std::size_t            NumberOfMovingNodes{ 0 };
    std::vector<PointType> Positions;
    /** Positions at the start of the deformation step (rest positions for viscoelastic tension). */
    std::vector<PointType> StartPositions;
    /** Outward unit normals of the model (moving nodes only). */
    std::vector<VectorType>      Normals;
    std::vector<ModelIdentifier> Models;
    /** Neighbours of moving node i: Neighbours[NeighbourOffsets[i] .. NeighbourOffsets[i+1]). In 2D the
     * first is the previous node along the contour and the second the next. */
    std::vector<std::uint32_t> NeighbourOffsets;
    std::vector<std::uint32_t> Neighbours;
    /** Distance from moving node i to each of its neighbours at the start of the step, alongside Neighbours
     * (the rest lengths of viscoelastic tension, the same for every time step of the deformation step). */
    std::vector<double> NeighbourStartDistances;
    /** The elements touching a moving node, as front indices, oriented like the model (for normals). */
    std::vector<std::array<std::uint32_t, VDimension>> Elements;
    std::vector<std::uint32_t>                         ElementOffsets;
    std::vector<std::uint32_t>                         NodeElements;
    /** Node identifiers behind the front indices. */
    std::vector<NodeIdentifier> NodeIdentifiers;
  };

  /** Fills `velocities` (one per moving node, physical units per unit time). */
  using VelocityFunctionType = std::function<void(const ActiveFront &, std::vector<VectorType> & velocities)>;

  struct DeformationStatistics
  {
    std::size_t movingNodes{ 0 };
    std::size_t sweptElements{ 0 };
    std::size_t newlyBurnedVertices{ 0 };
    std::size_t rebuiltSimplices{ 0 };
    /** Nodes whose motion was limited to one cell in this step. */
    std::size_t clampedNodes{ 0 };
    /** Nodes placed without a phase-1 intersection on their edge. */
    std::size_t fallbackNodes{ 0 };
    std::size_t activeElements{ 0 };
  };

  /** How a step runs: the time steps and the rules of temperature and topology. */
  struct Settings
  {
    double       timeStep{ 1.0 };
    unsigned int numberOfTimeSteps{ 1 };
    /** Steps a boundary simplex stays unchanged before it freezes; 0 never. */
    unsigned int freezingTemperature{ 0 };
    /** A boundary simplex ages only in the steps where none of its nodes moved farther than this, in cells
     * (grid units); 0 ages it in every step it is not rebuilt. */
    double freezingMotion{ 0.0 };
    bool   preserveTopology{ false };
    /** A vertex that several models sweep in the same step burns for none of them (else for the smallest
     * identifier). */
    bool contestedVerticesStayUnburned{ false };
  };

  explicit TopologyAdaptiveModelDeformationStep(BoundaryType & boundary) : m_Boundary(boundary) {}
  ~TopologyAdaptiveModelDeformationStep() = default;

  /** One deformation step of the boundary under `velocity`. */
  DeformationStatistics
  Run(const VelocityFunctionType & velocity, const Settings & settings);

private:
  /** Below this many elements or nodes the threads cost more than they save. */
  static constexpr std::size_t MinimumItemsForThreads = TSurfacesDetail::MinimumItemsForThreads;
  /** Runs visit(i) for i in [0, count), on the threads when count is large; the visits must be independent. */
  template <typename TVisit>
  static void
  ForEachIndexOnThreads(std::size_t count, TVisit visit)
  {
    TSurfacesDetail::ForEachIndex(count, count >= MinimumItemsForThreads, visit);
  }

  /** \name Gathering the front */
  ///@{
  void
  GatherActiveFront();
  /** The moving nodes, then the swept elements and the fixed nodes they add, into the front's identifiers. */
  void
  EnterFrontNodesAndSweptElements();
  /** The front's positions (physical and grid), models, and the swept elements' nodes as front indices. */
  void
  CopyFrontNodes();
  /** Each moving node's incident elements and deduplicated neighbours, gathered into room sized by its
   * incident elements; returns the neighbour counts' total room. */
  void
  GatherIncidentElementsAndNeighbours();
  /** One moving node's incident elements (as front indices) and its neighbours; returns how many neighbours. */
  std::uint32_t
  GatherNodeNeighbourhood(std::size_t frontIndex);
  /** The neighbour lists laid end to end, with each neighbour's distance at the start of the step. */
  void
  LayOutNeighbours();
  ///@}

  /** \name Moving */
  ///@{
  void
  ComputeFrontNormals();
  void
  AdvanceFront(const std::vector<VectorType> & velocities, double timeStep);
  /** The moved positions become the nodes' positions; the start positions are kept for the sweep. */
  void
  CommitMovedPositions();
  ///@}

  /** \name Reparameterization */
  ///@{
  /** Runs `visit(swept, list)` over the swept elements (by index into m_SweptElements) in chunks on the
   * threads, one list per chunk, while the caller first runs `alongside()` (if any); the lists are cleared
   * first and keep their memory from step to step. */
  template <typename TResult, typename TVisit, typename TAlongside = TSurfacesDetail::NothingAlongside>
  void
  MapSweptElements(TVisit visit, std::vector<std::vector<TResult>> & lists, TAlongside && alongside = {}) const;
  /** Phase 2: the vertices swept forward, each once, to the smallest model identifier that swept it, or, when
   * `contestedVerticesStayUnburned`, to none when several models swept it. */
  std::vector<Burning>
  FindSweptVertices(bool contestedVerticesStayUnburned);
  void
  FindVerticesSweptBy(const Element & element, std::vector<Burning> & burns) const;
  /** Phase 1: the crossings of the moved swept elements with the grid edges, into m_Crossings. It reads only
   * the front (m_FrontEndGridPositions) and the vertex labels, so the caller runs `alongside()` (the rebuild of
   * the boundary, which writes the nodes and elements) meanwhile. */
  template <typename TAlongside>
  void
  RecordGridEdgeCrossingsAlongside(TAlongside && alongside);
  /** Merges the per-range lists of phase 1 into m_Crossings, in range order. */
  void
  MergeCrossingLists();
  /** The crossings of swept element `swept` (an index into m_SweptElements) at its moved position. */
  void
  RecordCrossingsOfElement(std::size_t swept, std::vector<std::pair<std::uint64_t, double>> & found) const;
  /** The box of grid vertices from which an edge can meet an element: lower..upper, the first vertex
   * reached along each axis, and the extent of the vertices whose side of the element is cached. */
  struct CrossingSearchBox
  {
    static constexpr std::int64_t        CacheSize = 512;
    GridIndexType                        lower{};
    GridIndexType                        upper{};
    GridIndexType                        firstReached{};
    std::array<std::int64_t, VDimension> extent{};
    bool                                 cached{ false };
    std::int64_t
    CacheIndex(const GridIndexType & vertex) const
    {
      std::int64_t index = 0, stride = 1;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        index += (vertex[axis] - lower[axis]) * stride;
        stride *= extent[axis];
      }
      return index;
    }
  };
  static CrossingSearchBox
  SearchBoxOf(const std::array<GridPointType, VDimension> & corners,
              const std::array<std::uint64_t, VDimension> & counts);
  /** Where the grid edge from `from` to `to` crosses the element with these corners (negative: none). */
  static double
  ElementCrossing(const std::array<GridPointType, VDimension> & corners,
                  const GridPointType &                         from,
                  const GridPointType &                         to);
  /** Puts every moving node and every new node back on its grid edge; returns the new nodes placed without a
   * crossing. */
  std::size_t
  ReattachNodesToEdges(const std::vector<NodeIdentifier> & newNodes);
  /** Places one node at its recorded crossing (nearest the unburned end), or keeps it where it is. */
  bool
  ReattachNode(Node & node, bool isNew) const;
  /** Temperature: the active simplices not rebuilt in this step age, unless their nodes still move. */
  void
  UpdateTemperatures(const Settings & settings);
  /** With topology preservation: keeps, sorted, the swept vertices that the simple-point test did not let burn. */
  void
  RememberRefusedBurns(const std::vector<Burning> & refused);
  /** Whether a node's unburned end is a vertex whose burn was refused in this step: the node is held back by
   * its own model, as by a frozen vertex, however far it moved. */
  bool
  PressesOnARefusedVertex(const Node & node) const;
  /** Clears the front indices of the front's nodes and elements. */
  void
  ReleaseFront();
  std::size_t
  CountActiveElements() const;
  ///@}

  struct EdgeCrossings
  {
    /** Smallest and largest crossing parameter along the edge, from its lower to its upper vertex. */
    double lowest{ 2.0 };
    double highest{ -1.0 };
  };

  BoundaryType & m_Boundary;
  ActiveFront    m_Front{};
  /** Grid positions of the front's nodes at the start of the step and after the move (the fixed ones where
   * they started). */
  std::vector<GridPointType> m_FrontStartGridPositions{};
  std::vector<GridPointType> m_FrontEndGridPositions{};
  /** Working room of the gathering: each moving node's neighbours before they are laid end to end. */
  std::vector<std::uint32_t>     m_NeighbourRoom{};
  std::vector<std::uint32_t>     m_NeighbourCounts{};
  std::vector<ElementIdentifier> m_SweptElements{};
  /** Per element identifier: its index among the swept elements of the current step, else NotInFront. */
  std::vector<std::uint32_t> m_ElementFrontIndex{};
  std::vector<std::uint8_t>  m_Clamped{};
  /** Per front index: whether the node advanced more than Settings::freezingMotion along its edge. */
  std::vector<std::uint8_t> m_Advanced{};
  /** The vertices swept in this step whose burn the simple-point test refused, sorted. */
  std::vector<VertexKey> m_RefusedVertices{};
  /** Phase 1 results: (edge, model) to the extreme crossing parameters, reused from step to step. */
  TSurfacesKeyTable<EdgeCrossings> m_Crossings{};
  /** Per-chunk results of phases 1 and 2, kept to reuse their memory. */
  std::vector<std::vector<std::pair<std::uint64_t, double>>> m_CrossingLists{};
  std::vector<std::vector<Burning>>                          m_BurnLists{};
  std::vector<VectorType>                                    m_Velocities{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTopologyAdaptiveModelDeformationStep.hxx"
#endif

#endif
