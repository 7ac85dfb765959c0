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
#ifndef itkTopologyAdaptiveModel_h
#define itkTopologyAdaptiveModel_h

#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkSimplicialGrid.h"
#include "itkSimplicialGridIsoContour.h"
#include "itkSimplicialGridPredicates.h"
#include "itkTSurfacesKeyTable.h"
#include "itkTSurfacesCompatibility.h"
#include "itkTSurfacesWorkerTeam.h"

#include <functional>
#include <string>
#include <vector>

namespace itk
{

/** \class TopologyAdaptiveModel
 * \brief The affine cell decomposition (ACD) engine: T-snakes (2D) and T-surfaces (3D) that change
 * topology on a simplicial grid.
 *
 * Thesis chapter 4 (T-snakes, section 4.3.4 gives the algorithm) and section 6.1 (T-surfaces). Each model is
 * the iso-contour of its set of "burned" grid vertices over the boundary simplices of a
 * Coxeter-Freudenthal-Kuhn triangulation (SimplicialGrid); its nodes lie on the grid edges that cross
 * from burned to unburned. One deformation step (Deform()) is:
 *  -# N time steps of explicit Euler on the active nodes under a caller-supplied velocity function,
 *     each node kept within one cell of where the step began;
 *  -# phase 2: the grid vertices the elements swept forward over are burned (SimplicialGridSweptRegion),
 *     once burned they stay burned (the entropy condition), and a model never burns another's vertex;
 *  -# phase 1: the moved elements are intersected with the grid edges that now cross the model's boundary
 *     (run after phase 2, so that it skips the edges no node will sit on), on the worker threads while the
 *     calling thread rebuilds the simplices around newly burned vertices (the two share no written data);
 *  -# every moved or new node is put back on its grid edge at the phase 1 intersection nearest the edge's
 *     unburned end;
 *  -# temperature: a simplex that stays a boundary simplex for FreezingTemperature steps freezes and its
 *     nodes stop moving; the model is at equilibrium when no simplex is active.
 * Merging, splitting and self-collision follow from the burned set alone. Grid vertices on the border of
 * the grid are never burned, so every model stays closed inside the domain.
 *
 * In Expand mode the burned vertices are the models' interiors and the models grow; in Shrink mode
 * (one model only) the burned vertices are the exterior and the model shrink-wraps.
 *
 * The engine knows nothing of images: forces arrive through the velocity function, which sees the active
 * front (positions, outward normals, neighbours) in physical space. Work per deformation step follows the
 * active front, not the grid.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class TopologyAdaptiveModel : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TopologyAdaptiveModel);

  using Self = TopologyAdaptiveModel;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(TopologyAdaptiveModel, Object);

  static constexpr unsigned int Dimension = VDimension;
  static constexpr unsigned int NodesPerElement = VDimension;

  using GridType = SimplicialGrid<VDimension>;
  using GridIndexType = typename GridType::GridIndexType;
  using GridPointType = typename GridType::GridPointType;
  using VertexKey = typename GridType::VertexKey;
  using EdgeKey = typename GridType::EdgeKey;
  using SimplexKey = typename GridType::SimplexKey;
  using SimplexVertices = typename GridType::SimplexVertices;
  using PointType = typename GridType::PointType;
  using VectorType = typename GridType::VectorType;
  using IsoContourType = SimplicialGridIsoContour<VDimension>;
  using Predicates = SimplicialGridPredicates<VDimension>;
  using FixedPointType = typename Predicates::FixedPointType;

  /** Model identifiers are 1..254; 0 marks an unburned vertex. */
  using ModelIdentifier = std::uint8_t;
  using NodeIdentifier = std::uint32_t;
  using ElementIdentifier = std::uint32_t;
  static constexpr ModelIdentifier MaximumModelIdentifier = 254;

  enum class PropagationMode : std::uint8_t
  {
    /** Burned vertices are inside; models grow from seeds. */
    Expand,
    /** Burned vertices are outside; one model shrinks from an enclosing start. */
    Shrink
  };

  /** The elements that share a node, kept in the node: a heap list per node made creating and destroying
   * nodes the engine's main cost in memory allocation. A grid edge lies in at most 2 (2D) or 6 (3D)
   * simplices, and a simplex holds at most two elements of one model through one node. */
  class IncidentElements
  {
  public:
    static constexpr unsigned int Capacity = VDimension == 2 ? 2 : 12;
    const ElementIdentifier *
    begin() const
    {
      return m_Elements.data();
    }
    const ElementIdentifier *
    end() const
    {
      return m_Elements.data() + m_Size;
    }
    std::size_t
    size() const
    {
      return m_Size;
    }
    bool
    empty() const
    {
      return m_Size == 0;
    }
    void
    clear()
    {
      m_Size = 0;
    }
    void
    push_back(ElementIdentifier element)
    {
      if (m_Size == Capacity)
      {
        ThrowFull();
      }
      m_Elements[m_Size++] = element;
    }
    /** Removes an element (the last one takes its place); false when absent. */
    bool
    remove(ElementIdentifier element)
    {
      for (unsigned int k = 0; k < m_Size; ++k)
      {
        if (m_Elements[k] == element)
        {
          m_Elements[k] = m_Elements[--m_Size];
          return true;
        }
      }
      return false;
    }

  private:
    /** Out of line, so that push_back, called for every element of every rebuild, is inlined. */
#if defined(__GNUC__)
    __attribute__((noinline, cold))
#endif
    [[noreturn]] static void
    ThrowFull()
    {
      itkGenericExceptionMacro("a node cannot share more than " << Capacity << " elements");
    }

    std::array<ElementIdentifier, Capacity> m_Elements{};
    std::uint8_t                            m_Size{ 0 };
  };

  /** A model node: a point on a grid edge between a burned ("inside end") and an unburned vertex. */
  struct Node
  {
    EdgeKey          edge{ 0 };
    bool             insideEndIsLower{ true };
    ModelIdentifier  model{ 0 };
    GridPointType    position{};
    IncidentElements elements{};
    /** Index in the active front during a deformation step, else NotInFront. */
    std::uint32_t frontIndex{ NotInFront };
    bool          alive{ false };
  };

  /** A model element: a segment (2D) or triangle (3D) inside one boundary simplex, oriented so that the
   * burned side is on the left (2D) or behind the normal (3D) in grid space. */
  struct Element
  {
    SimplexKey                             simplex{ 0 };
    ModelIdentifier                        model{ 0 };
    std::array<NodeIdentifier, VDimension> nodes{};
    bool                                   alive{ false };
  };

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
  /** Negative inside, positive outside; used for seeding. */
  using ImplicitFunctionType = std::function<double(const PointType &)>;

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

  /** \name Set-up */
  ///@{
  /** Lays the engine on a grid; clears all models. Throws when the per-vertex state would not fit in memory. */
  void
  SetGrid(const GridType & grid);
  const GridType &
  GetGrid() const
  {
    return m_Grid;
  }

  /** Expand (default) or Shrink; set before seeding. */
  void
  SetPropagationMode(PropagationMode mode);
  PropagationMode
  GetPropagationMode() const
  {
    return m_PropagationMode;
  }

  /** Deformation steps a simplex stays a boundary simplex before it freezes (thesis 4.3.4, "freezing
   * point" of the temperature). 0 never freezes. Default 0. */
  itkSetMacro(FreezingTemperature, unsigned int);
  itkGetConstMacro(FreezingTemperature, unsigned int);

  /** Topology-preserving deformation (thesis 5.2.3, 6.3.1): a vertex is burned only when it is a simple
   * point of its model's burned set (the burned part of its link is one contractible piece), so models
   * meet themselves and each other without merging, splitting or closing holes. Default off. */
  itkSetMacro(PreserveTopology, bool);
  itkGetConstMacro(PreserveTopology, bool);
  itkBooleanMacro(PreserveTopology);

  /** Smallest distance, in cells, a node keeps from the ends of its grid edge; avoids zero-length
   * elements. Range (0, 0.25]. Default 1e-3. */
  itkSetClampMacro(EdgeMargin, double, 1e-9, 0.25);
  itkGetConstMacro(EdgeMargin, double);
  ///@}

  /** \name Seeding (thesis 5.1.5: one or several models) */
  ///@{
  /** Burns the grid vertices where f < 0 for model `model` (Expand), or, in Shrink mode, burns the
   * vertices where f >= 0 so that the model is {f < 0}. Nodes are placed on the zero crossing of f along
   * each crossing edge. Throws when the region holds no free grid vertex. */
  void
  SeedFromImplicitFunction(const ImplicitFunctionType & function, ModelIdentifier model = 1);
  /** Seeds discs (spheres) of the given physical centres and radii as one model. Throws for a centre
   * outside the domain or a non-positive radius. */
  void
  SeedFromSpheres(const std::vector<PointType> & centres, const std::vector<double> & radii, ModelIdentifier model = 1);
  /** Shrink mode start: the model is the whole domain inside the grid border. */
  void
  SeedEnclosingDomain();
  /** Burns the listed grid vertices for a model; nodes at edge midpoints. For label images and meshes. */
  void
  SeedFromVertexLabels(const std::function<ModelIdentifier(const PointType &)> & labelAtPoint);
  /** Adds the vertices a label function names to a seeded model (Expand mode), leaving burned vertices as
   * they are; new nodes at edge midpoints. Returns the number of vertices burned. */
  std::size_t
  AddVertexLabels(const std::function<ModelIdentifier(const PointType &)> & labelAtPoint);
  /** Multi-resolution (thesis 5.1.3, 6.2.2): starts this model as the copy of a model on a grid twice as
   * coarse (same origin and direction, twice the cell size). Every vertex of this grid is a coarse vertex or
   * the midpoint of a coarse edge, and every edge of this grid lies in one coarse simplex, so the copy is
   * exact: a vertex takes its coarse vertex's label, a midpoint is inside when its coarse edge's node lies
   * beyond it, and each node is placed where its edge meets the coarse model's elements. The coarse nodes
   * are thereby preserved. Only the simplices inside coarse boundary simplices are built. Throws when the
   * grids do not nest or this model is already seeded. */
  void
  SeedFromCoarserModel(const Self & coarse);
  ///@}

  /** \name Evolution */
  ///@{
  /** One deformation step: `numberOfTimeSteps` Euler steps of size `timeStep`, then the reparameterization. */
  DeformationStatistics
  Deform(const VelocityFunctionType & velocity, double timeStep, unsigned int numberOfTimeSteps);
  bool
  IsAtEquilibrium() const
  {
    return m_ActiveSimplices.empty();
  }
  ///@}

  /** \name State */
  ///@{
  std::size_t
  GetNumberOfNodes() const
  {
    return m_Nodes.size() - m_FreeNodes.size();
  }
  std::size_t
  GetNumberOfElements() const
  {
    return m_Elements.size() - m_FreeElements.size();
  }
  std::size_t
  GetNumberOfActiveSimplices() const
  {
    return m_ActiveSimplices.size();
  }
  std::size_t
  GetNumberOfBurnedVertices() const
  {
    return m_NumberOfBurnedVertices;
  }
  const std::vector<Node> &
  GetNodes() const
  {
    return m_Nodes;
  }
  const std::vector<Element> &
  GetElements() const
  {
    return m_Elements;
  }
  /** The model a grid vertex belongs to (0 for none), in the sense of the models, not of burning. */
  ModelIdentifier
  GetVertexModel(const GridIndexType & vertex) const;
  /** The model owning the point of grid coordinates halfIndex / 2 (0 for none, or outside the grid): a vertex
   * when every coordinate is even, else the midpoint of the grid edge from the vertex below it to the vertex
   * above it. Exact, as ModelAtPoint, for a vertex lookup or a node lookup. */
  ModelIdentifier
  GetHalfLatticeModel(const GridIndexType & halfIndex) const;
  /** GetHalfLatticeModel at `count` points from `halfIndex` in steps of `halfStep`, into `models`. A row along
   * one grid axis in whole-vertex steps (the label image of an image whose voxels are the grid's cells, or
   * whole or half multiples of them along each axis) reads the labels of two rows of vertices, and a node only
   * where their labels differ. */
  template <typename TPixel>
  void
  GetHalfLatticeModels(const GridIndexType & halfIndex,
                       const GridIndexType & halfStep,
                       std::size_t           count,
                       TPixel *              models) const;
  /** The physical position of a node. */
  PointType
  GetNodePosition(NodeIdentifier node) const
  {
    return m_Grid.GridToPhysical(m_Nodes[node].position);
  }
  /** Deformation steps since the element's simplex became a boundary simplex. */
  unsigned int
  GetElementAge(ElementIdentifier element) const;
  /** Locks a vertex: it never changes state (for constraints). */
  void
  FreezeVertex(const GridIndexType & vertex);
  ///@}

  /** \name Queries used by the outputs */
  ///@{
  /** The model containing a physical point (0 for none), exact with respect to the model's mesh: inside a
   * boundary simplex the point is tested against the element(s) there. */
  ModelIdentifier
  ModelAtPoint(const PointType & point) const;
  /** Checks the engine's invariants: every boundary simplex holds exactly the elements its labels give,
   * every node lies strictly inside its grid edge, no element lies outside the domain. Returns an empty
   * string when all hold, else a description of the first violations. Visits the whole grid: for tests. */
  std::string
  CheckInvariants() const;
  ///@}

  static constexpr std::uint32_t NotInFront = 0xffffffffu;

protected:
  TopologyAdaptiveModel();
  ~TopologyAdaptiveModel() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  struct SimplexRecord
  {
    std::array<ElementIdentifier, 4> elements{};
    std::uint8_t                     numberOfElements{ 0 };
    std::uint32_t                    age{ 0 };
    /** Position in m_ActiveSimplices, or NotInFront once frozen. */
    std::uint32_t activeSlot{ NotInFront };
  };
  struct EdgeCrossings
  {
    /** Smallest and largest crossing parameter along the edge, from its lower to its upper vertex. */
    double lowest{ 2.0 };
    double highest{ -1.0 };
  };
  using NodeKey = std::uint64_t;
  /** Index of a SimplexRecord in m_SimplexRecords; records keep their index while they exist. */
  using RecordIdentifier = std::uint32_t;

  /** \name Labels */
  ///@{
  bool
  IsBurned(VertexKey vertex) const
  {
    return m_VertexLabel[vertex] != 0;
  }
  bool
  CanBurn(const GridIndexType & vertex, VertexKey key) const;
  /** Burns the vertices a label function names (the outside of the labels in Shrink mode); new nodes at edge
   * midpoints. Returns the number burned. */
  std::size_t
  BurnLabelledVertices(const std::function<ModelIdentifier(const PointType &)> & labelAtPoint);
  /** Burns vertices and rebuilds the simplices around them; returns the new nodes and the rebuilt simplices. */
  std::pair<std::vector<NodeIdentifier>, std::vector<SimplexKey>>
  BurnAndRebuild(const std::vector<std::pair<VertexKey, ModelIdentifier>> & burns);
  /** Gives the vertices their new labels. */
  void
  Burn(const std::vector<std::pair<VertexKey, ModelIdentifier>> & burns);
  /** Rebuilds the simplices around burned vertices; returns the new nodes and the rebuilt simplices. */
  std::pair<std::vector<NodeIdentifier>, std::vector<SimplexKey>>
  RebuildAroundBurnedVertices(const std::vector<std::pair<VertexKey, ModelIdentifier>> & burns);
  ///@}

  /** \name Boundary structures */
  ///@{
  static NodeKey
  NodeKeyOf(EdgeKey edge, bool insideEndIsLower)
  {
    return (edge << 1) | (insideEndIsLower ? 1u : 0u);
  }
  /** Rebuilds the elements of a simplex from its vertices' labels, keeping its record if it stays a boundary
   * simplex. */
  void
  RebuildSimplex(SimplexKey simplex, std::vector<NodeIdentifier> & newNodes);
  /** Builds the elements of a simplex that no record holds yet, when it is a boundary simplex. */
  void
  BuildNewSimplex(const GridIndexType & corner, unsigned int permutation, std::vector<NodeIdentifier> & newNodes);
  std::array<ModelIdentifier, VDimension + 1>
  VertexLabelsOf(const SimplexVertices & vertices) const;
  /** The elements of each model's piece of the simplex (marching triangles or tetrahedra), with their nodes. */
  SimplexRecord
  BuildElements(SimplexKey                                          simplex,
                unsigned int                                        permutation,
                const SimplexVertices &                             vertices,
                const std::array<ModelIdentifier, VDimension + 1> & labels,
                std::vector<NodeIdentifier> &                       newNodes);
  /** Stores a boundary simplex's elements in its record (a new one when `existing` is NotInFront), active. */
  void
  StoreActiveRecord(SimplexKey simplex, RecordIdentifier existing, const SimplexRecord & record);
  NodeIdentifier
  FindOrCreateNode(const GridIndexType &         inside,
                   const GridIndexType &         outside,
                   ModelIdentifier               model,
                   std::vector<NodeIdentifier> & newNodes);
  ElementIdentifier
  CreateElement(SimplexKey simplex, ModelIdentifier model, const std::array<NodeIdentifier, VDimension> & nodes);
  void
  DestroyElement(ElementIdentifier element);
  void
  DestroyNodeIfUnused(NodeIdentifier node);
  /** The record of a boundary simplex, or nullptr. */
  SimplexRecord *
  FindSimplex(SimplexKey simplex);
  const SimplexRecord *
  FindSimplex(SimplexKey simplex) const;
  void
  Activate(RecordIdentifier record);
  void
  Deactivate(RecordIdentifier record);
  /** Places a node at parameter t (from the inside end) along its edge, within the edge margin. */
  void
  PlaceNodeOnEdge(Node & node, double parameterFromInside);
  /** The parameter, from the inside end, of the point of the node's edge nearest the node. */
  double
  ParameterAlongEdge(const Node & node) const;
  std::pair<GridPointType, GridPointType>
  InsideAndOutsideEnds(const Node & node) const;
  /** Whether this grid is `coarse`'s grid refined once. */
  bool
  RefinesGridOf(const Self & coarse) const;
  /** The coarse edge whose midpoint a vertex of the once-refined grid is (both ends equal when it is a coarse
   * vertex), in coarse grid indices. */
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
  /** Step 1 of SeedFromCoarserModel: every vertex of this grid takes its label from the coarser model, on the
   * workers while the caller runs `alongside()` (which must not touch the labels). */
  template <typename TAlongside>
  void
  LabelVerticesFromCoarserModel(const Self & coarse, TAlongside && alongside);
  /** The model a burning label stands for (they differ in Shrink mode). */
  ModelIdentifier
  ModelOfLabel(ModelIdentifier label) const;
  /** The burning label at grid coordinates halfIndex / 2, whose edge ends (CoarseEdgeOf) lie in the grid: a
   * vertex's label, or at an edge midpoint the label of the end whose node lies beyond the midpoint. */
  ModelIdentifier
  HalfLatticeLabel(const GridIndexType & halfIndex) const;
  /** Where a node's edge of this grid meets the coarser model, as a parameter from the inside end. */
  double
  ParameterFromCoarserModel(const Self & coarse, const Node & node) const;
  /** The largest parameter a node may take from its inside end: 1/2 when another model owns the far end. */
  double
  LargestParameter(const Node & node) const;
  ///@}

  /** \name The deformation step */
  ///@{
  void
  GatherActiveFront();
  void
  ComputeFrontNormals();
  void
  AdvanceFront(const std::vector<VectorType> & velocities, double timeStep);
  /** Runs `visit(swept, list)` over the swept elements (by index into m_SweptElements) in chunks on the
   * threads, one list per chunk, while the caller first runs `alongside()` (if any); the lists are cleared first and
   * keep their memory from step to step. */
  template <typename TResult, typename TVisit, typename TAlongside = TSurfacesDetail::NothingAlongside>
  void
  MapSweptElements(TVisit visit, std::vector<std::vector<TResult>> & lists, TAlongside && alongside = {}) const;
  /** Below this many elements or nodes the threads cost more than they save. */
  static constexpr std::size_t MinimumItemsForThreads = TSurfacesDetail::MinimumItemsForThreads;
  /** Runs visit(i) for i in [0, count), on the threads when count is large; the visits must be independent. */
  template <typename TVisit>
  static void
  ForEachIndexOnThreads(std::size_t count, TVisit visit);
  /** Phase 1 of the reparameterization: the crossings of the moved swept elements with the grid edges, into
   * m_Crossings. It reads only the front (m_FrontEndGridPositions) and the vertex labels, so the caller runs
   * `alongside()` (the rebuild of the boundary, which writes the nodes and elements) meanwhile. */
  template <typename TAlongside>
  void
  RecordGridEdgeCrossingsAlongside(TAlongside && alongside);
  /** Merges the per-range lists of phase 1 into m_Crossings, in range order. */
  void
  MergeCrossingLists();
  /** The crossings of swept element `swept` (an index into m_SweptElements) at its moved position. */
  void
  RecordCrossingsOfElement(std::size_t swept, std::vector<std::pair<std::uint64_t, double>> & found) const;
  std::vector<std::pair<VertexKey, ModelIdentifier>>
  FindSweptVertices();
  void
  FindVerticesSweptBy(const Element & element, std::vector<std::pair<VertexKey, ModelIdentifier>> & burns) const;
  std::size_t
  ReattachNodesToEdges(const std::vector<NodeIdentifier> & newNodes);
  /** Keeps the burns that leave every model's topology unchanged, deciding them one after another. */
  std::vector<std::pair<VertexKey, ModelIdentifier>>
  KeepSimplePoints(const std::vector<std::pair<VertexKey, ModelIdentifier>> & burns);
  bool
  IsSimplePoint(const GridIndexType & vertex, ModelIdentifier model) const;
  void
  UpdateTemperatures();
  void
  ReleaseFront();
  ///@}

  GridType                          m_Grid{};
  PropagationMode                   m_PropagationMode{ PropagationMode::Expand };
  unsigned int                      m_FreezingTemperature{ 0 };
  double                            m_EdgeMargin{ 1e-3 };
  bool                              m_PreserveTopology{ false };
  std::vector<ModelIdentifier>      m_VertexLabel{};
  std::vector<std::uint8_t>         m_VertexFrozen{};
  std::size_t                       m_NumberOfBurnedVertices{ 0 };
  std::vector<Node>                 m_Nodes{};
  std::vector<NodeIdentifier>       m_FreeNodes{};
  TSurfacesKeyTable<NodeIdentifier> m_NodeOfKey{};
  std::vector<Element>              m_Elements{};
  std::vector<ElementIdentifier>    m_FreeElements{};
  /** Boundary simplices: key to record; the records, and the free ones; the active ones. */
  TSurfacesKeyTable<RecordIdentifier> m_Simplices{};
  std::vector<SimplexRecord>          m_SimplexRecords{};
  std::vector<RecordIdentifier>       m_FreeSimplexRecords{};
  std::vector<RecordIdentifier>       m_ActiveSimplices{};

  /** Working state of the current deformation step. */
  ActiveFront                m_Front{};
  std::vector<GridPointType> m_FrontStartGridPositions{};
  /** Grid positions of the front's nodes after the move (the fixed ones where they started). */
  std::vector<GridPointType> m_FrontEndGridPositions{};
  /** Working room of GatherActiveFront: each moving node's neighbours before they are laid end to end. */
  std::vector<std::uint32_t>     m_NeighbourRoom{};
  std::vector<std::uint32_t>     m_NeighbourCounts{};
  std::vector<ElementIdentifier> m_SweptElements{};
  /** Per element: its index among the swept elements of the current step, else NotInFront. */
  std::vector<std::uint32_t>  m_ElementFrontIndex{};
  std::vector<std::uint8_t>   m_Clamped{};
  std::vector<NodeIdentifier> m_PossiblyUnusedNodes{};
  /** Phase 1 results: (edge, model) to the extreme crossing parameters, reused from step to step. */
  TSurfacesKeyTable<EdgeCrossings> m_Crossings{};
  /** The simplices a rebuild visits, each once. */
  TSurfacesKeyTable<std::uint8_t> m_AffectedSimplices{};
  /** Per-chunk results of phases 1 and 2, kept to reuse their memory. */
  std::vector<std::vector<std::pair<std::uint64_t, double>>>      m_CrossingLists{};
  std::vector<std::vector<std::pair<VertexKey, ModelIdentifier>>> m_BurnLists{};
  std::vector<VectorType>                                         m_Velocities{};
  std::size_t                                                     m_DeformationStepsDone{ 0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTopologyAdaptiveModel.hxx"
#endif

#endif
