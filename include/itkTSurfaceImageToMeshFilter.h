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
#ifndef itkTSurfaceImageToMeshFilter_h
#define itkTSurfaceImageToMeshFilter_h

#include "itkCovariantVector.h"
#include "itkImageToMeshFilter.h"
#include "itkMesh.h"
#include "itkTSurfaceConstraints.h"
#include "itkTSurfaceFixedPoints.h"
#include "itkTSurfaceFixedPolygon.h"
#include "itkTSurfaceForceSource.h"
#include "itkTSurfaceParameters.h"
#include "itkTSurfacesLinearStencil.h"
#include "itkTSurfacesCompatibility.h"
#include "itkTopologyAdaptiveModel.h"

#include <optional>

namespace itk
{

/** \class TSurfaceImageToMeshFilter
 * \brief Segments an image with T-snakes (2D) or T-surfaces (3D): evolves topology-adaptive models from
 * seeds under image forces and outputs their mesh and label image.
 *
 * McInerney's thesis, chapter 4 (eq. 4.1-4.7, section 4.3.4), sections 5.2.2 and 6.1; docs/engine.md
 * describes the forces. Each model node i moves by explicit Euler steps of
 *
 *   gamma dx_i/dt = q F(I(x_i)) n_i - p grad P(x_i) + a (tension) + b (rigidity)
 *
 * where F is the inflation speed image (input 0, e.g. from TSurfaceInflationSpeedImageFilter), -grad P the
 * edge force field (named input "EdgeForce", e.g. from TSurfaceEdgePotentialImageFilter; optional), n_i
 * the outward unit normal, the tension springs have as rest lengths the element lengths at the start of
 * the deformation step (viscoelastic), and rigidity pulls each node towards its neighbours' centroid. Both
 * images are sampled by (bi/tri)linear interpolation in physical space. The affine cell decomposition
 * (TopologyAdaptiveModel) re-parameterises the models after every StepsPerDeformation time steps, changes
 * their topology as they meet or split, freezes the elements that stop, and declares equilibrium when none
 * is active.
 *
 * Seeds: points with a radius (SetSeedPoints), or the nonzero voxels of a seed mask (named input
 * "SeedMask"); in Shrink mode the model starts from the seed mask or, without one, encloses the domain.
 *
 * Outputs: 0, the mesh (2D: closed loops of line cells; 3D: outward triangles), in physical space, with
 * the model identifier as point and cell data; 1, the label image on the speed image's grid (a voxel is
 * inside when its centre is inside the mesh). An IterationEvent is invoked after each deformation step and
 * the progress advances with the deformation steps.
 *
 * \ingroup TSurfaces
 */
template <typename TSpeedImage,
          typename TForceImage =
            Image<CovariantVector<float, TSpeedImage::ImageDimension>, TSpeedImage::ImageDimension>>
class ITK_TEMPLATE_EXPORT TSurfaceImageToMeshFilter
    : public ImageToMeshFilter<TSpeedImage, Mesh<double, TSpeedImage::ImageDimension>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TSurfaceImageToMeshFilter);

  static constexpr unsigned int ImageDimension = TSpeedImage::ImageDimension;
  using OutputMeshType = Mesh<double, ImageDimension>;
  using Self = TSurfaceImageToMeshFilter;
  using Superclass = ImageToMeshFilter<TSpeedImage, OutputMeshType>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(TSurfaceImageToMeshFilter, ImageToMeshFilter);

  using SpeedImageType = TSpeedImage;
  using ForceImageType = TForceImage;
  using LabelImageType = Image<unsigned char, ImageDimension>;
  using ModelType = TopologyAdaptiveModel<ImageDimension>;
  using PointType = typename ModelType::PointType;
  using VectorType = typename ModelType::VectorType;
  using PropagationMode = typename ModelType::PropagationMode;

  /** The edge force field -grad P (optional). */
  void
  SetEdgeForceImage(const ForceImageType * force);
  const ForceImageType *
  GetEdgeForceImage() const;
  /** The edge potential P in [-1, 0] (optional; TSurfaceEdgePotentialImageFilter::GetPotential()). With it a
   * retreating node (F < 0) is pushed back with q F (1 + P)^m instead of q F (see EdgeStoppedRetreat). */
  using PotentialImageType = Image<float, ImageDimension>;
  void
  SetEdgePotentialImage(const PotentialImageType * potential);
  const PotentialImageType *
  GetEdgePotentialImage() const;
  /** The forces from a source instead of the speed, force and potential images (TSurfaceOnDemandForces computes
   * them only where the model samples them; issue 14). With a source the three images are not read and input 0
   * may be left unset: the source's geometry is the grid of the label image. The filter calls its Initialize()
   * when a run starts. Default none. */
  using ForceSourceType = TSurfaceForceSource<ImageDimension>;
  void
  SetForceSource(ForceSourceType * source);
  ForceSourceType *
  GetForceSource() const
  {
    return m_ForceSource.GetPointer();
  }
  /** Nonzero voxels start the model (optional; replaces seed points when given). */
  void
  SetSeedMask(const LabelImageType * mask);
  const LabelImageType *
  GetSeedMask() const;

  /** \name Models created and destroyed while a run continues (thesis 5.1.5)
   * Called between deformation steps, from an IterationEvent observer; they act on the model of the current grid
   * level, which the finer levels inherit. Outside a run they throw: seed points start the models of a run. */
  ///@{
  /** Starts a new model, with the smallest identifier no model uses, from a ball of the given physical centre and
   * radius (vertices other models hold stay theirs); returns its identifier. */
  typename ModelType::ModelIdentifier
  AddModel(const PointType & centre, double radius);
  /** Removes a model as a whole (TopologyAdaptiveModel::RemoveModel); the others may grow into its place. */
  void
  RemoveModel(typename ModelType::ModelIdentifier model);
  ///@}

  /** \name Constraints (thesis 5.2.1, 5.1.7; TSurfaceConstraints)
   * Forbidden zones (balls and the nonzero voxels of a mask) that no model enters, and anchored springs and pins
   * that pull the model towards points. Springs and pins may be added, changed and removed between deformation
   * steps (from an IterationEvent observer) while a run continues: the filter then wakes the frozen part of the
   * model near them. */
  ///@{
  using ConstraintsType = TSurfaceConstraints<ImageDimension>;
  using SpringType = typename ConstraintsType::Spring;
  void
  AddForbiddenSphere(const PointType & centre, double radius);
  void
  ClearForbiddenSpheres();
  /** The nonzero voxels of `mask` are forbidden (named input "ForbiddenMask"; optional, any geometry). */
  void
  SetForbiddenMask(const LabelImageType * mask);
  const LabelImageType *
  GetForbiddenMask() const;
  /** Adds an anchored spring of stiffness k (force per unit distance) whose pull falls to zero at `reach`
   * (physical) from the node nearest the anchor; returns its index. */
  std::size_t
  AddSpring(const PointType & anchor, double stiffness, double reach);
  /** Adds a pin (thesis 5.1.7: a sustained spring force that pins the model to a point): it pulls as an anchored
   * spring of stiffness k and reach `reach` does, but from one material point of the model instead of the node
   * nearest the anchor. It attaches to the node nearest the anchor in the first deformation step after it is
   * added; after each step the filter carries the point it holds to where that node moved, and the pin attaches
   * to the node nearest there. Moving the anchor with SetSpring (keeping the kind Pin) therefore drags the part
   * the pin holds instead of letting the spring slip to the part nearest the anchor. A new run (Update) attaches
   * every pin afresh. Returns its index among the springs. */
  std::size_t
  AddPin(const PointType & anchor, double stiffness, double reach);
  /** Adds a volcano (thesis 5.1.7) that pushes the nodes within `reach` of `centre` away from it with a force of
   * at most `stiffness`; returns its index among the springs. */
  std::size_t
  AddVolcano(const PointType & centre, double stiffness, double reach);
  /** Ties every node to the skin B = 1 of an inside-outside function (B < 1 inside; e.g. the blend of superquadric
   * cells, TSurfaceSuperquadricCellFittingImageFilter) with stiffness k (thesis 5.2.4); k = 0 removes it. */
  void
  SetSkinSpring(typename ConstraintsType::SkinFunctionType skin, double stiffness);
  void
  SetSpring(std::size_t index, const SpringType & spring);
  void
  RemoveSpring(std::size_t index);
  void
  ClearSprings();
  const std::vector<SpringType> &
  GetSprings() const
  {
    return m_Constraints.GetSprings();
  }
  const ConstraintsType &
  GetConstraints() const
  {
    return m_Constraints;
  }
  /** Where each spring and pin pulled from in the last deformation step: the position of its attachment node, one
   * per spring in the order of GetSprings() followed by the fixed points' springs (a volcano's entry is unused: it
   * pushes from its centre). */
  const std::vector<PointType> &
  GetSpringAttachments() const
  {
    return m_SpringAttachments;
  }
  ///@}

  /** \name Hard fixed points (thesis 5.2.1, Fig. 5.16)
   * The result passes through each point: during the run a spring of stiffness FixedPointStiffness pulls the
   * nodes near it there, and the output mesh then takes the point as a vertex on its nearest segment or triangle
   * (TSurfaceFixedPoints). A point outside the image, two points closer than a cell, or a result that ends
   * farther than two cells from a point is an error. The label image is the model's, without the points. */
  ///@{
  void
  AddFixedPoint(const PointType & point)
  {
    m_FixedPoints.push_back(point);
    this->Modified();
  }
  void
  ClearFixedPoints()
  {
    m_FixedPoints.clear();
    this->Modified();
  }
  const std::vector<PointType> &
  GetFixedPoints() const
  {
    return m_FixedPoints;
  }
  /** The spring's stiffness k toward each fixed point (default 2). */
  itkSetMacro(FixedPointStiffness, double);
  itkGetConstMacro(FixedPointStiffness, double);
  /** After Update(): each fixed point's distance to the model's mesh before it was inserted. */
  const std::vector<double> &
  GetFixedPointDistances() const
  {
    return m_FixedPointDistances;
  }
  /** 2D: the model starts as the closed polygon of the fixed points, in their order (thesis 5.2.1, Fig. 5.16: "these
   * points are connected to form a closed polygon and the polygon is converted to an initial T-snake"), and grows
   * from it in Expand mode; the points stay springs and become vertices of the result as above. The grid vertices
   * inside the polygon start burned and the nodes lie where the polygon crosses the grid edges
   * (TSurfaceFixedPolygon), on the finest grid, so the start is the polygon as exactly as the grid holds it. The
   * polygon replaces the seeds: seed points, a seed mask, a seed grid or Shrink mode with it are errors, as are a
   * 3D image, fewer than 3 points, a polygon that crosses itself and one that holds no grid vertex. Default off. */
  itkSetMacro(InitialModelFromFixedPoints, bool);
  itkGetConstMacro(InitialModelFromFixedPoints, bool);
  itkBooleanMacro(InitialModelFromFixedPoints);
  ///@}

  /** Seed points in physical coordinates, all grown as model 1 with radius SeedRadius. */
  void
  SetSeedPoints(const std::vector<PointType> & points);
  const std::vector<PointType> &
  GetSeedPoints() const
  {
    return m_SeedPoints;
  }
  /* The defaults and ranges of the parameters below are those of TSurfaceParameters, which VerifyParameters applies; a
   * test checks that each comment states them as the table does. */

  /** Radius of the seed discs / balls, physical units; 0 stands for two cells. Range [0, 1e9]; default 0. */
  itkSetMacro(SeedRadius, double);
  itkGetConstMacro(SeedRadius, double);

  /** Automatic segmentation (thesis 5.1.5, Fig 5.13): seeds of radius SeedRadius on a grid of this spacing
   * (physical units) along the image's axes replace the seed points. A seed is kept only where the intensity
   * model accepts every vertex of the finest grid within it (F > 0): the thesis lets rejected seeds shrink and
   * vanish, which the entropy condition (a burned vertex stays burned) does not allow, so they are never started.
   * The kept seeds grow, merge and split as one model (as separate models with SeparateModels, at most 254).
   * 0 means no seed grid. Range [0, 1e9]; default 0. */
  itkSetMacro(SeedGridSpacing, double);
  itkGetConstMacro(SeedGridSpacing, double);
  /** The seeds of the last run: the seed points, or those the seed grid kept. */
  const std::vector<PointType> &
  GetSeedsOfLastRun() const
  {
    return m_Seeds;
  }

  /** p: weight of the edge force -p grad P (thesis eq. 4.6). The force is normalised to a unit maximum, so
   * p = 3 q stops the model at every edge of at least a third of the strongest edge's contrast, and weaker
   * edges let the inflation through. Range [0, 10]; default 3. */
  itkSetMacro(EdgeWeight, double);
  itkGetConstMacro(EdgeWeight, double);
  /** q: weight of the inflation q F n (thesis eq. 4.5). Range (0, 10]; default 1. */
  itkSetMacro(InflationWeight, double);
  itkGetConstMacro(InflationWeight, double);
  /** a: spring constant of the tension (thesis eq. 4.2), per length in the image's smallest spacing: the stretch is
   * measured in voxels, so that the same image in another unit (spacing 100 or 0.01) segments alike. Range [0, 10];
   * default 0.2. */
  itkSetMacro(Tension, double);
  itkGetConstMacro(Tension, double);
  /** b: rigidity, the pull towards the neighbours' centroid (thesis eq. 4.3, 6.1). Range [0, 10]; default 0.4. */
  itkSetMacro(Rigidity, double);
  itkGetConstMacro(Rigidity, double);
  /** Scale the retreat by 1 + P (needs the edge potential input). The threshold mu - k sigma of a blurred
   * edge lies inside the edge; without this the model stops there, with it the edge force carries the node to
   * the gradient maximum, as an edge-driven model would. Default on. */
  itkSetMacro(EdgeStoppedRetreat, bool);
  itkGetConstMacro(EdgeStoppedRetreat, bool);
  itkBooleanMacro(EdgeStoppedRetreat);
  /** m: the retreat fades as (1 + P)^m. With m = 1 a node stops where q (1 + P) meets the edge force, short of
   * the gradient maximum wherever the edge is weaker than the strongest one (P > -1): the phantoms' surfaces lay
   * 0.2 voxel inside their edges. With the default 3 they lie within 0.1 voxel, and noise far from edges (P near
   * 0) still turns a node back. Range [0, 16]; default 3 (docs/engine.md). */
  itkSetMacro(RetreatFadingPower, double);
  itkGetConstMacro(RetreatFadingPower, double);
  /** Where the edge force -p grad P opposes the inflation q F n (its component along n has the sign opposite to
   * F's), only that component along n acts and the tangential rest is dropped; where it helps the inflation it
   * acts whole. Noise inside a thin structure makes edge forces of a third to a half of the largest one, in every
   * direction; acting whole they stopped narrow fronts at the mouths of protrusions (docs/engine.md), while a real
   * edge still stops the model with the normal part. Default on. */
  itkSetMacro(OpposingEdgeForceAlongNormal, bool);
  itkGetConstMacro(OpposingEdgeForceAlongNormal, bool);
  itkBooleanMacro(OpposingEdgeForceAlongNormal);
  /** Divide the rigidity displacement by the mean neighbour distance (scale invariant, thesis 6.1). Default on. */
  itkSetMacro(ScaleInvariantRigidity, bool);
  itkGetConstMacro(ScaleInvariantRigidity, bool);
  itkBooleanMacro(ScaleInvariantRigidity);
  /** gamma: damping (thesis eq. 4.7); a node's velocity is its force divided by gamma. Range (0, 100]; default 1. */
  itkSetMacro(Damping, double);
  itkGetConstMacro(Damping, double);
  /** Delta t: the time step. 0 picks the step at which the inflation alone moves a node 0.9 cell per deformation
   * step. Range [0, 1e6]; default 0. */
  itkSetMacro(TimeStep, double);
  itkGetConstMacro(TimeStep, double);
  /** N: time steps per deformation step (thesis 4.3.2). Range [1, 100]; default 4. */
  itkSetMacro(StepsPerDeformation, unsigned int);
  itkGetConstMacro(StepsPerDeformation, unsigned int);
  /** Grid cell size, physical units, the same along every axis; 0 stands for the smallest image spacing.
   * Range [0, 1e9]; default 0. */
  itkSetMacro(CellSize, double);
  itkGetConstMacro(CellSize, double);
  /** L: number of grid resolutions (thesis 5.1.3, 6.2.2, and the speed-up of section 7's conclusion). The
   * model first evolves on a grid of cell 2^(L-1) CellSize, and each finer grid starts from the coarser
   * result, copied exactly (the finer grid keeps the coarse nodes), and evolves on to equilibrium; the
   * output is on the CellSize grid. A seed ball smaller than a coarse cell serves that grid only where the
   * structure is two of its cells wide around it (a ball that holds no vertex then reaches on to the nearest
   * one); otherwise the seed starts on the finest grid that holds it. With topology preservation the copies
   * keep the coarse model's topology (TopologyAdaptiveModelRefinement); a seed mask then starts on the finest
   * grid.
   * Range [1, 8]; default 3. */
  itkSetMacro(NumberOfResolutionLevels, unsigned int);
  itkGetConstMacro(NumberOfResolutionLevels, unsigned int);
  /** The freezing temperature on the levels after the first; the smaller of it and F applies (F = 0 never
   * freezes). A copied model starts at the coarser equilibrium, so a short wait shows that an element has
   * stopped; where the model still moves it burns vertices, which resets the temperature. Range [1, 1e6];
   * default 1. */
  itkSetMacro(RefinedFreezingTemperature, unsigned int);
  itkGetConstMacro(RefinedFreezingTemperature, unsigned int);
  /** A boundary element ages towards its freezing temperature only in the deformation steps where none of its
   * nodes advanced farther than this along its grid edge, as a fraction of the edge, from where the step began
   * to where it ends: a front that still advances (up a thin tube, into a protrusion, on a finer grid than the
   * one it stopped on) does not freeze, while one that jitters in noise or is held back still does. It applies
   * on the finer grids and on the finest grid when a run starts there; a coarser grid a run starts on keeps
   * the thesis's rule (4.3.4), so that a front creeping through noise freezes there. 0 everywhere gives the
   * thesis's rule. Range [0, 1]; default 0.15. */
  itkSetMacro(FreezingMotion, double);
  itkGetConstMacro(FreezingMotion, double);
  /** F: deformation steps after which an unchanged boundary element freezes (thesis 4.3.4); 0 never freezes.
   * The front crosses a cell in about one step, so a few unchanged steps show that it has stopped.
   * Range [0, 1e6]; default 3 (4 cost 2-12% more time and changed no Dice by more than 0.003: docs/engine.md). */
  itkSetMacro(FreezingTemperature, unsigned int);
  itkGetConstMacro(FreezingTemperature, unsigned int);
  /** M: the most deformation steps run; the result is reported as not converged when reached. Range [1, 1e7];
   * default 2000. */
  itkSetMacro(MaximumDeformations, unsigned int);
  itkGetConstMacro(MaximumDeformations, unsigned int);
  /** One model per seed (thesis 5.1.5, Figs 5.10-5.12): seed point i grows as model i + 1, and each nonzero label
   * of a seed mask as the model of that identifier. The models collide without merging: a model never burns
   * another's vertex, and a node stops at the middle of a grid edge whose far end another model owns, so two
   * models meet along a common boundary. The label image holds each voxel's model identifier. Off: every seed,
   * and every nonzero label of a seed mask, is model 1. At most 254 models. Default off. */
  itkSetMacro(SeparateModels, bool);
  itkGetConstMacro(SeparateModels, bool);
  itkBooleanMacro(SeparateModels);
  /** Keep each model's topology (thesis 5.2.3, 6.3.1): models meet themselves without merging or splitting.
   * Default off (free topology). */
  itkSetMacro(PreserveTopology, bool);
  itkGetConstMacro(PreserveTopology, bool);
  itkBooleanMacro(PreserveTopology);
  /** Whether the update fills output 1, the label image (default on). Off: the label image keeps its geometry and no
   * buffer, for a caller that needs only the mesh or rasterises the model itself (TSurfaceModelToMesh::Rasterize into
   * a buffer it already holds): a 1024^3 volume's run then never holds a second whole image. */
  itkSetMacro(GenerateLabelImage, bool);
  itkGetConstMacro(GenerateLabelImage, bool);
  itkBooleanMacro(GenerateLabelImage);
  /** Expand (grow from seeds, default) or Shrink (shrink-wrap from the seed mask or the domain). */
  void
  SetPropagationMode(PropagationMode mode)
  {
    if (mode != m_PropagationMode)
    {
      m_PropagationMode = mode;
      this->Modified();
    }
  }
  PropagationMode
  GetPropagationMode() const
  {
    return m_PropagationMode;
  }

  /** \name Results of the last update */
  ///@{
  LabelImageType *
  GetLabelImage();
  itkGetConstMacro(DeformationSteps, unsigned int);
  itkGetConstMacro(Converged, bool);
  itkGetConstMacro(ClampedNodeSteps, std::size_t);
  /** The level the evolution started on: L - 1, or finer when the seeds did not fit the coarser grids. */
  itkGetConstMacro(StartLevel, unsigned int);
  /** The radius of each seed ball as seeded: SeedRadius, or smaller where the ball did not fit its structure
   * (see FitSeedRadii()); empty for a mask or Shrink mode. */
  const std::vector<double> &
  GetFittedSeedRadii() const
  {
    return m_FittedSeedRadii;
  }
  /** What each grid level did, coarsest first. */
  struct LevelStatistics
  {
    double       CellSize{ 0.0 };
    unsigned int DeformationSteps{ 0 };
    std::size_t  Elements{ 0 };
    /** Seeding (first level) or copying from the coarser level, and the evolution, in seconds. */
    double StartSeconds{ 0.0 };
    double EvolutionSeconds{ 0.0 };
  };
  const std::vector<LevelStatistics> &
  GetLevels() const
  {
    return m_Levels;
  }
  /** Seconds spent building the mesh and the label image. */
  itkGetConstMacro(OutputSeconds, double);
  /** The engine of the last run (its grid, nodes and elements). */
  const ModelType *
  GetModel() const
  {
    return m_Model.GetPointer();
  }
  ///@}

  using Superclass::MakeOutput;
  DataObject::Pointer
  MakeOutput(ProcessObject::DataObjectPointerArraySizeType index) override;

protected:
  TSurfaceImageToMeshFilter();
  ~TSurfaceImageToMeshFilter() override = default;

  void
  GenerateOutputInformation() override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  const SpeedImageType *
  SpeedImage() const;
  /** The grid the forces and the label image live on: the force source's, else the speed image's. */
  const ImageBase<ImageDimension> *
  Geometry() const;
  void
  VerifyParameters() const;
  /** The finest grid cell: CellSize, or the smallest spacing when CellSize is 0. */
  double
  FinestCellSize() const;
  /** The grid of level `level`: cell 2^level times the finest, from the first voxel centre. */
  typename ModelType::GridType
  GridOfLevel(unsigned int level) const;
  /** A model on the grid of level `level`. */
  typename ModelType::Pointer
  CreateModel(unsigned int level) const;
  /** Seeds the model from the mask, the enclosing domain or the seed balls of radii `seedRadii`. */
  void
  SeedModel(ModelType & model, const std::vector<double> & seedRadii) const;
  /** The model a seed mask names at a physical point: its label with SeparateModels, else 1 where nonzero. */
  typename ModelType::LabelFunctionType
  SeedMaskLabels(const LabelImageType * mask) const;
  /** The seed radius, or twice the finest cell when it is 0. */
  double
  RequestedSeedRadius() const;
  using GridType = typename ModelType::GridType;
  using GridIndexType = typename ModelType::GridIndexType;
  /** The vertex of an isotropic grid nearest a physical point, and its distance (in `distance`). */
  static GridIndexType
  NearestVertex(const GridType & grid, const PointType & point, double & distance);
  /** Calls visit(vertex, its physical point, its distance) for each grid vertex (inside the grid or not) closer
   * than `radius` to `point`, in index order. */
  template <typename TVisit>
  static void
  ForEachVertexWithin(const GridType & grid, const PointType & point, double radius, TVisit && visit);
  /** The seeds of the seed grid the intensity model accepts (see SeedGridSpacing). */
  std::vector<PointType>
  PlaceSeedGrid() const;
  /** Each seed ball shrunk to what fits its structure: short of the nearest vertex of the finest grid where the
   * model would retreat (F <= 0), as long as it still holds the seed's nearest vertex. */
  std::vector<double>
  FitSeedRadii() const;
  /** Whether the seeds (balls of radii `fittedRadii`) fit the model's grid, and the radius of each seed ball
   * on it (in `seedRadii`). */
  bool
  SeedsFitGrid(const ModelType & model, const std::vector<double> & fittedRadii, std::vector<double> & seedRadii) const;
  /** The seeded model on the coarsest level whose grid the seeds fit and accept; sets `level`. */
  typename ModelType::Pointer
  SeedCoarsestLevel(const std::vector<double> & fittedRadii, unsigned int & level) const;
  /** The model of the next finer level, started from `coarse`. */
  typename ModelType::Pointer
  Refine(const ModelType & coarse, unsigned int fineLevel) const;
  /** F at a physical point, sampled as the velocity function samples it (-1, retreat, outside the image), with
   * a stencil on the speed image. */
  double
  SpeedAt(TSurfacesLinearStencil<ImageDimension> & stencil, const PointType & point) const;
  /** The model vanishes when the intensity model rejects every node of the seed. */
  void
  CheckSeedIsAccepted(const ModelType & model) const;
  double
  ChooseTimeStep(const ModelType & model) const;
  /** N, or more on grids coarser than twice the finest cell (automatic time step only). */
  unsigned int
  TimeStepsPerDeformation(const ModelType & model) const;
  /** The velocity of every moving node: the forces of thesis eq. 4.1 divided by the damping. */
  void
  ComputeVelocities(const typename ModelType::ActiveFront & front, std::vector<VectorType> & velocities) const;
  /** The image forces at a node: q F n (F the speed, already faded by 1 + P where asked) and -p grad P when given. */
  VectorType
  ImageForce(const VectorType & normal, double inflation, const std::optional<VectorType> & edgeForce) const;
  /** The image forces at moving node i, from the force source. */
  VectorType
  SampledForce(const typename ModelType::ActiveFront & front, SizeValueType i) const;
  /** Whether a retreat fades near edges: EdgeStoppedRetreat on and a power above 0 (power 0 is the switch off, and
   * needs no potential sampled). */
  bool
  RetreatFades() const
  {
    return m_EdgeStoppedRetreat && m_RetreatFadingPower > 0.0;
  }
  /** Adds the springs', pins', volcanoes' and skin's pull at x to `force`. */
  void
  AddConstraintForces(const PointType & x, VectorType & force) const;
  /** Tension and rigidity at `node`; `voxelLength` is the image's smallest spacing, the tension's unit of length. */
  VectorType
  InternalForce(const typename ModelType::ActiveFront & front, std::size_t node, double voxelLength) const;
  /** The smallest spacing of the image the forces are sampled on. */
  double
  SmallestSpacing() const;
  /** The vertices each grid level freezes for the forbidden zones, finest first (TSurfaceConstraints). */
  void
  PrepareForbiddenVertices();
  /** Before a deformation step: wakes the model near springs changed since the last step, finds where each
   * spring attaches, and lets each pin hold its attachment. */
  void
  PrepareSprings(ModelType & model);
  /** After each time step: where each pin's attachment node has moved to, as the engine moves it (at most a cell
   * along each grid axis in a deformation step). */
  void
  FollowPins(const typename ModelType::ActiveFront & front,
             const std::vector<VectorType> &         velocities,
             double                                  timeStep,
             const GridType &                        grid);
  /** After a deformation step: each pin holds the point its attachment node moved to (the nodes themselves are
   * recreated by the reparameterisation, the point is carried). */
  void
  CarryPins();
  /** Checks the fixed points against the image and each other and adds their springs; returns how many springs
   * there were before. */
  std::size_t
  AttachFixedPoints();
  /** With InitialModelFromFixedPoints: throws unless the fixed points make a polygon the model can start from. */
  void
  VerifyFixedPolygon() const;
  /** The number of vertices of the finest grid inside the fixed points' polygon, off the grid's border. */
  std::size_t
  GridVerticesInsideFixedPolygon() const;
  void
  Evolve(ModelType & model);
  void
  WriteOutputs(const ModelType & model);

  std::vector<PointType> m_SeedPoints{};
  /** The seeds of the run: the seed points or the seed grid's. */
  std::vector<PointType>                  m_Seeds{};
  ConstraintsType                         m_Constraints{};
  std::vector<PointType>                  m_FixedPoints{};
  double                                  m_FixedPointStiffness{ 2.0 };
  bool                                    m_InitialModelFromFixedPoints{ false };
  std::vector<double>                     m_FixedPointDistances{};
  std::vector<std::vector<GridIndexType>> m_ForbiddenVertices{};
  std::vector<PointType>                  m_SpringAttachments{};
  /** The node each spring attached to in this deformation step, and where each pin's node has moved to. */
  std::vector<typename ModelType::NodeIdentifier> m_SpringAttachmentNodes{};
  std::vector<PointType>                          m_PinDestinations{};
  bool                                            m_SpringsChanged{ false };
  /** Whether Evolve() runs: AddModel and RemoveModel act only then. */
  bool m_Evolving{ false };
  using Parameters = TSurfaceParameters;
  using ParameterId = TSurfaceParameters::Id;
  double       m_SeedRadius{ Parameters::Default(ParameterId::SeedRadius) };
  double       m_SeedGridSpacing{ Parameters::Default(ParameterId::SeedGridSpacing) };
  double       m_EdgeWeight{ Parameters::Default(ParameterId::EdgeWeight) };
  double       m_InflationWeight{ Parameters::Default(ParameterId::InflationWeight) };
  double       m_Tension{ Parameters::Default(ParameterId::Tension) };
  double       m_Rigidity{ Parameters::Default(ParameterId::Rigidity) };
  bool         m_ScaleInvariantRigidity{ Parameters::DefaultSwitch(ParameterId::ScaleInvariantRigidity) };
  bool         m_EdgeStoppedRetreat{ Parameters::DefaultSwitch(ParameterId::EdgeStoppedRetreat) };
  double       m_RetreatFadingPower{ Parameters::Default(ParameterId::RetreatFadingPower) };
  bool         m_OpposingEdgeForceAlongNormal{ Parameters::DefaultSwitch(ParameterId::OpposingEdgeForceAlongNormal) };
  double       m_Damping{ Parameters::Default(ParameterId::Damping) };
  double       m_TimeStep{ Parameters::Default(ParameterId::TimeStep) };
  unsigned int m_StepsPerDeformation{ Parameters::DefaultWholeNumber(ParameterId::StepsPerDeformation) };
  double       m_CellSize{ Parameters::Default(ParameterId::CellSize) };
  unsigned int m_NumberOfResolutionLevels{ Parameters::DefaultWholeNumber(ParameterId::NumberOfResolutionLevels) };
  unsigned int m_RefinedFreezingTemperature{ Parameters::DefaultWholeNumber(ParameterId::RefinedFreezingTemperature) };
  double       m_FreezingMotion{ Parameters::Default(ParameterId::FreezingMotion) };
  unsigned int m_FreezingTemperature{ Parameters::DefaultWholeNumber(ParameterId::FreezingTemperature) };
  unsigned int m_MaximumDeformations{ Parameters::DefaultWholeNumber(ParameterId::MaximumDeformations) };
  PropagationMode m_PropagationMode{ PropagationMode::Expand };
  bool            m_PreserveTopology{ Parameters::DefaultSwitch(ParameterId::PreserveTopology) };
  bool            m_SeparateModels{ Parameters::DefaultSwitch(ParameterId::SeparateModels) };
  bool            m_GenerateLabelImage{ true };

  unsigned int                      m_DeformationSteps{ 0 };
  bool                              m_Converged{ false };
  std::size_t                       m_ClampedNodeSteps{ 0 };
  unsigned int                      m_StartLevel{ 0 };
  std::vector<double>               m_FittedSeedRadii{};
  std::vector<LevelStatistics>      m_Levels{};
  double                            m_OutputSeconds{ 0.0 };
  typename ModelType::Pointer       m_Model{};
  typename ForceSourceType::Pointer m_ForceSource{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTSurfaceImageToMeshFilter.hxx"
#endif

#endif
