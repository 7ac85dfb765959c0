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
#ifndef itkTopologyAdaptiveModelBoundary_h
#define itkTopologyAdaptiveModelBoundary_h

#include "itkSimplicialGrid.h"
#include "itkSimplicialGridEdgeCrossing.h"
#include "itkSimplicialGridIsoContour.h"
#include "itkTSurfacesCompatibility.h"
#include "itkTSurfacesEnums.h"
#include "itkTSurfacesKeyTable.h"
#include "itkTSurfacesSystemInformation.h"
#include "itkTSurfacesZeroedArray.h"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace itk
{

/** \class TopologyAdaptiveModelBoundary
 * \brief The persistent state of the ACD engine: the vertex labels and the boundary they give, as nodes,
 * elements and boundary-simplex records.
 *
 * McInerney's thesis, section 4.3 (T-snakes) and 6.1 (T-surfaces): a model is the iso-contour of its set of
 * "burned" grid vertices over the boundary simplices of the Coxeter-Freudenthal-Kuhn triangulation; its nodes
 * lie on the grid edges that cross from burned to unburned, and each boundary simplex holds the elements
 * (segments in 2D, triangles in 3D) that marching triangles / tetrahedra give for its vertices' labels.
 *
 * This class owns that state and keeps it consistent: labels change only through Burn(), and the simplices
 * around the vertices burned are rebuilt from the labels (RebuildAroundBurnedVertices()), reusing the nodes
 * that stay on their edges. A simplex's record also carries its temperature (thesis 4.3.4): its age as a
 * boundary simplex, and whether it is still active. Collaborators read the containers directly; they move
 * node positions, and change nothing else but through these functions.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TopologyAdaptiveModelBoundary
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TopologyAdaptiveModelBoundary);

  TopologyAdaptiveModelBoundary() = default;
  ~TopologyAdaptiveModelBoundary() = default;

  using Self = TopologyAdaptiveModelBoundary;
  using GridType = SimplicialGrid<VDimension>;
  using GridIndexType = typename GridType::GridIndexType;
  using GridPointType = typename GridType::GridPointType;
  using VertexKey = typename GridType::VertexKey;
  using EdgeKey = typename GridType::EdgeKey;
  using SimplexKey = typename GridType::SimplexKey;
  using SimplexVertices = typename GridType::SimplexVertices;
  using PointType = typename GridType::PointType;
  using IsoContourType = SimplicialGridIsoContour<VDimension>;

  /** Model identifiers are 1..254; 0 marks an unburned vertex. */
  using ModelIdentifier = std::uint8_t;
  /** The burning label of every grid vertex, zero where the model never wrote. */
  using VertexLabelArray = TSurfacesZeroedArray<ModelIdentifier>;
  using NodeIdentifier = std::uint32_t;
  using ElementIdentifier = std::uint32_t;
  /** Index of a SimplexRecord; records keep their index while they exist. */
  using RecordIdentifier = std::uint32_t;
  using NodeKey = std::uint64_t;
  using VertexLabels = std::array<ModelIdentifier, VDimension + 1>;
  /** A vertex to burn and the label it takes. */
  using Burning = std::pair<VertexKey, ModelIdentifier>;
  static constexpr ModelIdentifier MaximumModelIdentifier = 254;
  /** Marks "none": no front index, no active slot, no record. */
  static constexpr std::uint32_t NotInFront = 0xffffffffu;

  /** Expand: burned vertices are inside, models grow from seeds; Shrink: burned vertices are outside, one model
   * shrinks from an enclosing start (TSurfacesEnums). */
  using PropagationMode = TSurfacesEnums::PropagationMode;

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
    [[noreturn]] TSurfaces_COLD_FUNCTION static void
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

  /** A boundary simplex: its elements (model by model, a model's piece consecutive) and its temperature. */
  struct SimplexRecord
  {
    std::array<ElementIdentifier, 4> elements{};
    std::uint8_t                     numberOfElements{ 0 };
    /** Deformation steps since the simplex became (or was rebuilt as) a boundary simplex. */
    std::uint32_t age{ 0 };
    /** Position in the active list, or NotInFront once frozen. */
    std::uint32_t activeSlot{ NotInFront };
    /** The deformation step in which the record was last built (BeginDeformationStep() counts them). */
    std::uint32_t builtInStep{ 0 };
  };

  /** What a rebuild made: the nodes it created and the simplices it visited. */
  struct RebuildResult
  {
    std::vector<NodeIdentifier> newNodes;
    std::vector<SimplexKey>     rebuiltSimplices;
  };

  /** \name Set-up */
  ///@{
  /** Lays the state on a grid, every vertex unburned; false when the per-vertex state cannot be allocated. */
  bool
  Allocate(const GridType & grid);
  const GridType &
  GetGrid() const
  {
    return m_Grid;
  }
  /** Expand or Shrink (the caller checks that nothing is seeded yet). */
  void
  SetPropagationMode(PropagationMode mode)
  {
    m_PropagationMode = mode;
  }
  PropagationMode
  GetPropagationMode() const
  {
    return m_PropagationMode;
  }
  /** Smallest distance, in cells, a node keeps from the ends of its grid edge. */
  void
  SetEdgeMargin(double margin)
  {
    m_EdgeMargin = margin;
  }
  double
  GetEdgeMargin() const
  {
    return m_EdgeMargin;
  }
  /** Makes room for the boundary of a model copied from `coarse` onto a grid of half its cell. */
  void
  ReserveForRefinementOf(const Self & coarse);
  ///@}

  /** \name Labels */
  ///@{
  bool
  IsAllocated() const
  {
    return !m_VertexLabel.empty();
  }
  /** The burning label of each vertex by key: a model identifier, or 0 when unburned. */
  const VertexLabelArray &
  GetVertexLabels() const
  {
    return m_VertexLabel;
  }
  /** Written directly only by a whole-grid copy (which then sets the burned count) and by the tentative
   * burns of the simple-point test, which it undoes. */
  VertexLabelArray &
  GetVertexLabels()
  {
    return m_VertexLabel;
  }
  ModelIdentifier
  GetVertexLabel(VertexKey vertex) const
  {
    return m_VertexLabel[vertex];
  }
  /** The labels of a simplex's vertices, in the simplex's vertex order. */
  VertexLabels
  VertexLabelsOf(const SimplexVertices & vertices) const;
  /** The model a burning label stands for (they differ in Shrink mode). */
  ModelIdentifier
  ModelOfLabel(ModelIdentifier label) const
  {
    // In Shrink mode the burned vertices are the outside.
    if (m_PropagationMode == PropagationMode::Expand)
    {
      return label;
    }
    return label == 0 ? 1 : 0;
  }
  bool
  IsVertexFrozen(VertexKey vertex) const
  {
    return m_VertexFrozen[vertex] != 0;
  }
  /** Locks a vertex: it never changes state. */
  void
  FreezeVertex(VertexKey vertex)
  {
    m_VertexFrozen[vertex] = 1;
  }
  std::size_t
  GetNumberOfFrozenVertices() const;
  std::size_t
  GetNumberOfBurnedVertices() const
  {
    return m_NumberOfBurnedVertices;
  }
  /** For a whole-grid copy of the labels. */
  void
  SetNumberOfBurnedVertices(std::size_t count)
  {
    m_NumberOfBurnedVertices = count;
  }
  /** Whether a vertex may still burn: unburned, not frozen, and not on the grid's border (models stay closed
   * inside the domain in Expand mode; in Shrink mode the border is burned from the start). */
  bool
  CanBurn(const GridIndexType & vertex, VertexKey key) const
  {
    if (m_VertexLabel[key] != 0 || m_VertexFrozen[key] != 0)
    {
      return false;
    }
    return !m_Grid.IsOnBorder(vertex);
  }
  /** Gives the vertices their new labels (0 unburns). */
  void
  Burn(const std::vector<Burning> & burns);
  /** Rebuilds the simplices around burned vertices from the labels. */
  RebuildResult
  RebuildAroundBurnedVertices(const std::vector<Burning> & burns);
  /** Burn() then RebuildAroundBurnedVertices(). */
  RebuildResult
  BurnAndRebuild(const std::vector<Burning> & burns)
  {
    Burn(burns);
    return RebuildAroundBurnedVertices(burns);
  }
  ///@}

  /** \name Nodes, elements and boundary simplices */
  ///@{
  static NodeKey
  NodeKeyOf(EdgeKey edge, bool insideEndIsLower)
  {
    return (edge << 1) | (insideEndIsLower ? 1u : 0u);
  }
  /** Node slots by identifier, dead ones included (`alive`). Collaborators move positions only. */
  std::vector<Node> &
  GetNodes()
  {
    return m_Nodes;
  }
  const std::vector<Node> &
  GetNodes() const
  {
    return m_Nodes;
  }
  /** Element slots by identifier, dead ones included (`alive`). */
  const std::vector<Element> &
  GetElements() const
  {
    return m_Elements;
  }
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
  GetNumberOfFreeNodeSlots() const
  {
    return m_FreeNodes.size();
  }
  std::size_t
  GetNumberOfFreeElementSlots() const
  {
    return m_FreeElements.size();
  }
  /** The node on an edge whose inside end is the given one, or nullptr. */
  const NodeIdentifier *
  FindNode(EdgeKey edge, bool insideEndIsLower) const
  {
    return m_NodeOfKey.Find(NodeKeyOf(edge, insideEndIsLower));
  }
  /** The record of a boundary simplex, or nullptr. */
  const SimplexRecord *
  FindSimplex(SimplexKey simplex) const
  {
    const RecordIdentifier * found = m_Simplices.Find(simplex);
    return found != nullptr ? &m_SimplexRecords[*found] : nullptr;
  }
  std::size_t
  GetNumberOfBoundarySimplices() const
  {
    return m_Simplices.Size();
  }
  /** The boundary simplices' keys, sorted: the order in which a copy lays out memory as it lies in space. */
  std::vector<SimplexKey>
  GetSortedBoundarySimplices() const;
  /** The active (not frozen) boundary simplices. */
  const std::vector<RecordIdentifier> &
  GetActiveSimplices() const
  {
    return m_ActiveSimplices;
  }
  const SimplexRecord &
  GetRecord(RecordIdentifier record) const
  {
    return m_SimplexRecords[record];
  }
  /** New boundary simplices, their elements and their nodes, planned apart from the model's tables so that a copy
   * to a finer grid plans its pieces on the threads (PlanNewSimplex), then builds them in order
   * (BuildPlannedSimplices). */
  struct SimplexPlan
  {
    struct PlannedSimplex
    {
      SimplexKey   key{ 0 };
      std::uint8_t numberOfElements{ 0 };
    };
    struct PlannedElement
    {
      ModelIdentifier                       model{ 0 };
      std::array<std::uint32_t, VDimension> nodes{}; // positions in `nodes`
    };
    struct PlannedNode
    {
      NodeKey         key{ 0 };
      ModelIdentifier model{ 0 };
    };
    std::vector<PlannedSimplex> simplices;
    std::vector<PlannedElement> elements;
    /** Each node of the plan's elements once, in the order first met. */
    std::vector<PlannedNode> nodes;
    /** Position in `nodes` + 1 by node key. */
    TSurfacesKeyTable<std::uint32_t> positionOfKey;
    /** Filled by the build: the model's identifier of each of `nodes` (those this plan created are numbered from
     * its PlannedLayout::firstNodeOfPlan on). */
    std::vector<NodeIdentifier> identifiers;
    /** Filled by the build: the plan's elements on nodes an earlier plan created, appended to those nodes last. */
    std::vector<std::pair<NodeIdentifier, ElementIdentifier>> laterIncidences;
  };
  /** Adds to `plan` the elements of a simplex that no record holds yet, when it is a boundary simplex. Reads the
   * model only, so plans of different simplices can be made at once. */
  void
  PlanNewSimplex(const GridIndexType & corner, unsigned int permutation, SimplexPlan & plan) const;
  /** Builds the planned simplices of the plans, taken in order, as building each simplex in turn would: the same
   * identifiers, the same tables. Needs no freed slots (a model still being built); the records, elements and
   * nodes are written on the threads. Appends the nodes it creates to `newNodes`. */
  void
  BuildPlannedSimplices(std::vector<SimplexPlan> & plans, std::vector<NodeIdentifier> & newNodes);
  /** Makes a boundary simplex active again with age 0, as if just built (for constraints that change while a
   * model evolves); false when it is not a boundary simplex. */
  bool
  Reactivate(SimplexKey simplex)
  {
    const RecordIdentifier * found = m_Simplices.Find(simplex);
    if (found == nullptr)
    {
      return false;
    }
    m_SimplexRecords[*found].age = 0;
    Activate(*found);
    return true;
  }
  /** Starts a deformation step: the records built from now on are this step's. */
  void
  BeginDeformationStep()
  {
    ++m_DeformationStep;
  }
  /** The deformation steps begun so far. */
  std::uint32_t
  GetDeformationStep() const
  {
    return m_DeformationStep;
  }
  /** Temperature (thesis 4.3.4): every active simplex not built in this step ages by one step unless
   * `isMoving(record)`, and those that reach `freezingTemperature` (0: never) leave the active list. */
  template <typename TIsMoving>
  void
  AgeActiveSimplices(unsigned int freezingTemperature, TIsMoving isMoving);
  ///@}

  /** \name A node on its grid edge */
  ///@{
  /** Places a node at parameter t (from the inside end) along its edge, within the edge margin and short of
   * another model's end. A non-finite t puts it in the middle of that range. */
  void
  PlaceNodeOnEdge(Node & node, double parameterFromInside) const;
  /** The parameter, from the inside end, of the point of the node's edge nearest the node. */
  double
  ParameterAlongEdge(const Node & node) const
  {
    return ParameterAlongEdge(node, node.position);
  }
  /** The parameter, from the inside end of the node's edge, of the point of that edge nearest `position`. */
  double
  ParameterAlongEdge(const Node & node, const GridPointType & position) const;
  /** The node's edge ends in grid coordinates: inside, then outside. */
  std::pair<GridPointType, GridPointType>
  InsideAndOutsideEnds(const Node & node) const;
  /** The largest parameter a node may take from its inside end: 1/2 when another model owns the far end. */
  double
  LargestParameter(const Node & node) const;
  ///@}

private:
  /** Rebuilds the elements of a simplex from its vertices' labels, keeping its record if it stays a boundary
   * simplex. */
  void
  RebuildSimplex(SimplexKey simplex, std::vector<NodeIdentifier> & newNodes);
  /** visit(model, localEdges) for each element of each model's piece of a simplex with these vertex labels
   * (marching triangles or tetrahedra), a model's elements consecutive; localEdges holds, node by node, the
   * simplex edge the node lies on. */
  template <typename TVisit>
  static void
  ForEachPieceElement(unsigned int permutation, const VertexLabels & labels, TVisit && visit);
  /** The elements of each model's piece of the simplex (marching triangles or tetrahedra), with their nodes. */
  SimplexRecord
  BuildElements(SimplexKey                    simplex,
                unsigned int                  permutation,
                const SimplexVertices &       vertices,
                const VertexLabels &          labels,
                std::vector<NodeIdentifier> & newNodes);
  /** Stores a boundary simplex's elements in its record (a new one when `existing` is NotInFront), active. */
  void
  StoreActiveRecord(SimplexKey simplex, RecordIdentifier existing, const SimplexRecord & record);
  /** Frees the record of a simplex that is no longer a boundary simplex. */
  void
  ReleaseRecord(SimplexKey simplex, RecordIdentifier record);
  /** Where BuildPlannedSimplices() puts each plan: the nodes it creates [firstNode, endNode), per plan its first
   * created node (a node of plan k was created by it when its identifier is at least that), and per plan (one past
   * the last too) its first element and record; the records' active slots start at firstActiveSlot. */
  struct PlannedLayout
  {
    NodeIdentifier              firstNode{ 0 };
    NodeIdentifier              endNode{ 0 };
    std::vector<NodeIdentifier> firstNodeOfPlan;
    std::vector<std::size_t>    firstElementOfPlan;
    std::vector<std::size_t>    firstRecordOfPlan;
    std::size_t                 firstActiveSlot{ 0 };
  };
  /** The ordered step of BuildPlannedSimplices(): the plans' nodes get their identifiers (those first met in a plan
   * are created there) and the node and simplex tables their keys, plan after plan. */
  PlannedLayout
  NumberPlannedSimplices(std::vector<SimplexPlan> & plans);
  /** The threaded step of BuildPlannedSimplices(): plan `k`'s nodes, elements and records written in their slots;
   * its elements on nodes an earlier plan created are left in its laterIncidences. */
  void
  WritePlan(SimplexPlan & plan, std::size_t k, const PlannedLayout & layout);
  /** A node created by BuildPlannedSimplices, in the middle of its edge as FindOrCreateNode() leaves it. */
  void
  InitializePlannedNode(Node & node, const typename SimplexPlan::PlannedNode & planned) const;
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
  void
  Activate(RecordIdentifier record);
  void
  Deactivate(RecordIdentifier record);
  /** Each simplex around the burned vertices once, in the order first met. */
  std::vector<SimplexKey>
  SimplicesAroundBurnedVertices(const std::vector<Burning> & burns);

  GridType                           m_Grid{};
  PropagationMode                    m_PropagationMode{ PropagationMode::Expand };
  double                             m_EdgeMargin{ 1e-3 };
  VertexLabelArray                   m_VertexLabel{};
  TSurfacesZeroedArray<std::uint8_t> m_VertexFrozen{};
  std::size_t                        m_NumberOfBurnedVertices{ 0 };
  std::vector<Node>                  m_Nodes{};
  std::vector<NodeIdentifier>        m_FreeNodes{};
  TSurfacesKeyTable<NodeIdentifier>  m_NodeOfKey{};
  std::vector<Element>               m_Elements{};
  std::vector<ElementIdentifier>     m_FreeElements{};
  /** Boundary simplices: key to record; the records, and the free ones; the active ones. */
  TSurfacesKeyTable<RecordIdentifier> m_Simplices{};
  std::vector<SimplexRecord>          m_SimplexRecords{};
  std::vector<RecordIdentifier>       m_FreeSimplexRecords{};
  std::vector<RecordIdentifier>       m_ActiveSimplices{};
  /** Working room of a rebuild: the simplices it visits, each once, and the nodes that may have lost their
   * last element. */
  TSurfacesKeyTable<std::uint8_t> m_AffectedSimplices{};
  std::vector<NodeIdentifier>     m_PossiblyUnusedNodes{};
  /** Counts the deformation steps, to tell the records built in the current one. */
  std::uint32_t m_DeformationStep{ 0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTopologyAdaptiveModelBoundary.hxx"
#endif

#endif
