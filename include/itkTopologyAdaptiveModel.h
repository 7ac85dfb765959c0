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
#include "itkTopologyAdaptiveModelBoundary.h"
#include "itkTopologyAdaptiveModelDeformationStep.h"
#include "itkTopologyAdaptiveModelQueries.h"
#include "itkTSurfacesCompatibility.h"

#include <functional>
#include <string>
#include <vector>

namespace itk
{

/** \class TopologyAdaptiveModel
 * \brief The affine cell decomposition (ACD) engine: T-snakes (2D) and T-surfaces (3D) that change
 * topology on a simplicial grid.
 *
 * McInerney's thesis, chapter 4 (T-snakes, section 4.3.4 gives the algorithm) and section 6.1 (T-surfaces). Each model
 * is the iso-contour of its set of "burned" grid vertices over the boundary simplices of a Coxeter-Freudenthal-Kuhn
 * triangulation (SimplicialGrid); its nodes lie on the grid edges that cross from burned to unburned. One deformation
 * step (Deform()) is:
 *  -# N time steps of explicit Euler on the active nodes under a caller-supplied velocity function,
 *     each node kept within one cell of where the step began;
 *  -# phase 2: the grid vertices the elements swept forward over are burned (SimplicialGridSweptRegion),
 *     once burned they stay burned (the entropy condition), and a model never burns another's vertex;
 *  -# phase 1: the moved elements are intersected with the grid edges that now cross the model's boundary
 *     (run after phase 2, so that it skips the edges no node will sit on), on the worker threads while the
 *     calling thread rebuilds the simplices around newly burned vertices (the two share no written data);
 *  -# every moved or new node is put back on its grid edge at the phase 1 intersection nearest the edge's
 *     unburned end;
 *  -# temperature: a simplex that stays a boundary simplex for FreezingTemperature steps in which none of its
 *     nodes advances more than FreezingMotion freezes, and its nodes stop moving; the model is at equilibrium
 *     when no simplex is active.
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
 * This class is the engine's face: seeding, settings and state. The work is done by its collaborators:
 * TopologyAdaptiveModelBoundary (labels, nodes, elements, boundary simplices and their temperature),
 * TopologyAdaptiveModelDeformationStep (one deformation step and its working memory),
 * TopologyAdaptiveModelRefinement (the coarse-to-fine copy), TopologyAdaptiveModelQueries (which model owns
 * a point) and TopologyAdaptiveModelSimplePoints (the topology-preserving rule).
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TopologyAdaptiveModel : public Object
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

  using BoundaryType = TopologyAdaptiveModelBoundary<VDimension>;
  using DeformationStepType = TopologyAdaptiveModelDeformationStep<VDimension>;
  using QueriesType = TopologyAdaptiveModelQueries<VDimension>;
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
  using ModelIdentifier = typename BoundaryType::ModelIdentifier;
  using NodeIdentifier = typename BoundaryType::NodeIdentifier;
  using ElementIdentifier = typename BoundaryType::ElementIdentifier;
  static constexpr ModelIdentifier MaximumModelIdentifier = BoundaryType::MaximumModelIdentifier;
  static constexpr std::uint32_t   NotInFront = BoundaryType::NotInFront;

  /** Expand: burned vertices are inside and models grow from seeds. Shrink: burned vertices are outside and
   * one model shrinks from an enclosing start. */
  using PropagationMode = typename BoundaryType::PropagationMode;
  using IncidentElements = typename BoundaryType::IncidentElements;
  using Node = typename BoundaryType::Node;
  using Element = typename BoundaryType::Element;
  using ActiveFront = typename DeformationStepType::ActiveFront;
  using VelocityFunctionType = typename DeformationStepType::VelocityFunctionType;
  using DeformationStatistics = typename DeformationStepType::DeformationStatistics;
  /** Negative inside, positive outside; used for seeding. */
  using ImplicitFunctionType = std::function<double(const PointType &)>;
  /** The model a label image or mesh names at a physical point (0 for none); used for seeding. */
  using LabelFunctionType = std::function<ModelIdentifier(const PointType &)>;

  /** \name Set-up */
  ///@{
  /** Lays the engine on a grid; clears all models. Throws when the per-vertex state would not fit in memory. */
  void
  SetGrid(const GridType & grid);
  const GridType &
  GetGrid() const
  {
    return m_Boundary.GetGrid();
  }

  /** Expand (default) or Shrink; set before seeding. */
  void
  SetPropagationMode(PropagationMode mode);
  PropagationMode
  GetPropagationMode() const
  {
    return m_Boundary.GetPropagationMode();
  }

  /** Deformation steps a simplex stays a boundary simplex before it freezes (thesis 4.3.4, the "freezing
   * point" of the temperature). 0 never freezes. Default 0. */
  itkSetMacro(FreezingTemperature, unsigned int);
  itkGetConstMacro(FreezingTemperature, unsigned int);

  /** A boundary simplex ages only in the deformation steps where none of its nodes moved farther than this,
   * in cells, from where the step began to where it ends on its grid edge: a front that still advances never
   * freezes, whatever the freezing temperature. 0 ages every simplex not rebuilt in the step (the thesis's
   * rule, 4.3.4). Default 0. */
  itkSetClampMacro(FreezingMotion, double, 0.0, 1.0);
  itkGetConstMacro(FreezingMotion, double);

  /** Topology-preserving deformation (thesis 5.2.3, 6.3.1): a vertex is burned only when it is a simple
   * point of its model's burned set (TopologyAdaptiveModelSimplePoints), so models meet themselves and each
   * other without merging, splitting or closing holes. Default off. */
  itkSetMacro(PreserveTopology, bool);
  itkGetConstMacro(PreserveTopology, bool);
  itkBooleanMacro(PreserveTopology);

  /** A vertex that several models sweep in the same deformation step burns for none of them. On a coarse grid
   * of a coarse-to-fine schedule this leaves the contact between separate models to the finer grids, where it is
   * resolved within their cell; off, the smallest identifier takes it. Default off. */
  itkSetMacro(ContestedVerticesStayUnburned, bool);
  itkGetConstMacro(ContestedVerticesStayUnburned, bool);
  itkBooleanMacro(ContestedVerticesStayUnburned);

  /** Smallest distance, in cells, a node keeps from the ends of its grid edge; avoids zero-length
   * elements. Clamped to [1e-9, 0.25]. Default 1e-3. */
  void
  SetEdgeMargin(double margin);
  double
  GetEdgeMargin() const
  {
    return m_Boundary.GetEdgeMargin();
  }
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
  /** Seeds balls of the given physical centres and radii, ball i as model `models[i]`: several models at once
   * (thesis 5.1.5), visiting only the vertices in the balls' bounding boxes. A node is placed where its own
   * model's balls end. Expand mode only. Throws for a centre outside the domain, a non-positive radius, an
   * identifier out of range, or a model whose balls hold no free grid vertex. */
  void
  SeedFromSpheres(const std::vector<PointType> &       centres,
                  const std::vector<double> &          radii,
                  const std::vector<ModelIdentifier> & models);
  /** Shrink mode start: the model is the whole domain inside the grid border. */
  void
  SeedEnclosingDomain();
  /** Burns the vertices a label function names; nodes at edge midpoints. For label images and meshes. */
  void
  SeedFromVertexLabels(const LabelFunctionType & labelAtPoint);
  /** Adds the vertices a label function names to a seeded model (Expand mode), leaving burned vertices as
   * they are; new nodes at edge midpoints. Returns the number of vertices burned. */
  std::size_t
  AddVertexLabels(const LabelFunctionType & labelAtPoint);
  /** Multi-resolution (thesis 5.1.3, 6.2.2): starts this model as the exact copy of a model on a grid twice
   * as coarse (same origin and direction, twice the cell size); see TopologyAdaptiveModelRefinement. The
   * coarse nodes are preserved; with PreserveTopology on this model the copy keeps the coarse burned set's
   * topology, and is exact wherever that allows. Throws when the grids do not nest or this model is already
   * seeded. */
  void
  SeedFromCoarserModel(const Self & coarse);
  ///@}

  /** \name Evolution */
  ///@{
  /** One deformation step: `numberOfTimeSteps` Euler steps of size `timeStep`, then the reparameterization
   * (TopologyAdaptiveModelDeformationStep). */
  DeformationStatistics
  Deform(const VelocityFunctionType & velocity, double timeStep, unsigned int numberOfTimeSteps);
  bool
  IsAtEquilibrium() const
  {
    return m_Boundary.GetActiveSimplices().empty();
  }
  ///@}

  /** \name State */
  ///@{
  /** The engine's persistent state, read-only: for the outputs, the tests and the invariant checks. */
  const BoundaryType &
  GetBoundary() const
  {
    return m_Boundary;
  }
  std::size_t
  GetNumberOfNodes() const
  {
    return m_Boundary.GetNumberOfNodes();
  }
  std::size_t
  GetNumberOfElements() const
  {
    return m_Boundary.GetNumberOfElements();
  }
  std::size_t
  GetNumberOfActiveSimplices() const
  {
    return m_Boundary.GetActiveSimplices().size();
  }
  std::size_t
  GetNumberOfBurnedVertices() const
  {
    return m_Boundary.GetNumberOfBurnedVertices();
  }
  /** Node slots by identifier, dead ones included (`alive`). */
  const std::vector<Node> &
  GetNodes() const
  {
    return m_Boundary.GetNodes();
  }
  /** Element slots by identifier, dead ones included (`alive`). */
  const std::vector<Element> &
  GetElements() const
  {
    return m_Boundary.GetElements();
  }
  /** The physical position of a node. */
  PointType
  GetNodePosition(NodeIdentifier node) const
  {
    return m_Boundary.GetGrid().GridToPhysical(m_Boundary.GetNodes()[node].position);
  }
  /** Deformation steps since the element's simplex became a boundary simplex. */
  unsigned int
  GetElementAge(ElementIdentifier element) const;
  /** Removes a model as a whole between deformation steps (thesis 5.1.5: models created and destroyed
   * dynamically): its burned vertices, found from its nodes by flooding over its own label, are unburned and the
   * simplices around them rebuilt, so the models it touched are open to the freed region. Expand mode only.
   * Returns the number of vertices unburned (0 when the model has no node). */
  std::size_t
  RemoveModel(ModelIdentifier model);
  /** The identifiers of the models that have nodes, ascending. */
  std::vector<ModelIdentifier>
  GetModelIdentifiers() const;
  /** Wakes the model near a point: every boundary simplex holding a node within `radius` (physical) of it is
   * active again with age 0, so a constraint added or moved while the model evolves acts on a part that had
   * frozen. Visits every node. Returns the number of nodes within the radius. */
  std::size_t
  ActivateNear(const PointType & point, double radius);
  /** Locks a vertex: it never changes state (for constraints). */
  void
  FreezeVertex(const GridIndexType & vertex);
  ///@}

  /** \name Queries used by the outputs (TopologyAdaptiveModelQueries) */
  ///@{
  /** The model a grid vertex belongs to (0 for none), in the sense of the models, not of burning. */
  ModelIdentifier
  GetVertexModel(const GridIndexType & vertex) const
  {
    return m_Queries.GetVertexModel(vertex);
  }
  /** The model containing a physical point (0 for none), exact with respect to the model's mesh. */
  ModelIdentifier
  ModelAtPoint(const PointType & point) const
  {
    return m_Queries.ModelAtPoint(point);
  }
  /** The model owning the point of grid coordinates halfIndex / 2 (0 for none, or outside the grid). */
  ModelIdentifier
  GetHalfLatticeModel(const GridIndexType & halfIndex) const
  {
    return m_Queries.GetHalfLatticeModel(halfIndex);
  }
  /** GetHalfLatticeModel at `count` points from `halfIndex` in steps of `halfStep`, into `models`. */
  template <typename TPixel>
  void
  GetHalfLatticeModels(const GridIndexType & halfIndex,
                       const GridIndexType & halfStep,
                       std::size_t           count,
                       TPixel *              models) const
  {
    m_Queries.GetHalfLatticeModels(halfIndex, halfStep, count, models);
  }
  ///@}

protected:
  TopologyAdaptiveModel();
  ~TopologyAdaptiveModel() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** Checks the model identifier and the mode of a seeding by implicit function. */
  void
  VerifySeedModel(ModelIdentifier model) const;
  /** Whether an implicit function's value burns a vertex: f < 0 in Expand mode; in Shrink mode the burned set is
   * the outside of the model, f >= 0. */
  static bool
  IsOnBurnedSide(double value, bool shrinking)
  {
    return shrinking ? value >= 0.0 : value < 0.0;
  }
  /** Throws unless every centre lies in the grid's domain and every radius is positive and finite. */
  void
  VerifySeedBalls(const std::vector<PointType> & centres, const std::vector<double> & radii) const;
  /** Places each new node of a seeding at the zero crossing of f along its edge (bisection). */
  void
  PlaceNodesOnZeroCrossings(const std::vector<NodeIdentifier> & newNodes, const ImplicitFunctionType & function);
  /** The same with one function per model: `functionOf(model)` is f for that model's nodes. */
  template <typename TFunctionOfModel>
  void
  PlaceNodesOnZeroCrossingsOfTheirModel(const std::vector<NodeIdentifier> & newNodes, TFunctionOfModel && functionOf);
  /** Burns the vertices a label function names (the outside of the labels in Shrink mode); new nodes at edge
   * midpoints. Returns the number burned. */
  std::size_t
  BurnLabelledVertices(const LabelFunctionType & labelAtPoint);

  BoundaryType        m_Boundary{};
  DeformationStepType m_Step{ m_Boundary };
  const QueriesType   m_Queries{ m_Boundary };
  unsigned int        m_FreezingTemperature{ 0 };
  double              m_FreezingMotion{ 0.0 };
  bool                m_PreserveTopology{ false };
  bool                m_ContestedVerticesStayUnburned{ false };
  std::size_t         m_DeformationStepsDone{ 0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTopologyAdaptiveModel.hxx"
#endif

#endif
