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
#ifndef itkTSurfaceImageToMeshFilter_hxx
#define itkTSurfaceImageToMeshFilter_hxx

#include "itkTSurfacesSystemInformation.h"
#include "itkTSurfacesWorkerTeam.h"
#include "itkTSurfaceModelToMesh.h"
#include "itkTSurfaceModelSeeding.h"

#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <utility>

namespace itk
{

template <typename TSpeedImage, typename TForceImage>
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::TSurfaceImageToMeshFilter()
{
  this->SetNumberOfRequiredOutputs(2);
  this->SetNthOutput(1, this->MakeOutput(1));
}

template <typename TSpeedImage, typename TForceImage>
DataObject::Pointer
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::MakeOutput(ProcessObject::DataObjectPointerArraySizeType index)
{
  if (index == 1)
  {
    return LabelImageType::New().GetPointer();
  }
  return Superclass::MakeOutput(index);
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SetEdgeForceImage(const ForceImageType * force)
{
  this->ProcessObject::SetInput("EdgeForce", const_cast<ForceImageType *>(force));
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::GetEdgeForceImage() const -> const ForceImageType *
{
  return dynamic_cast<const ForceImageType *>(this->ProcessObject::GetInput("EdgeForce"));
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SetEdgePotentialImage(const PotentialImageType * potential)
{
  this->ProcessObject::SetInput("EdgePotential", const_cast<PotentialImageType *>(potential));
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::GetEdgePotentialImage() const -> const PotentialImageType *
{
  return dynamic_cast<const PotentialImageType *>(this->ProcessObject::GetInput("EdgePotential"));
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SetSeedMask(const LabelImageType * mask)
{
  this->ProcessObject::SetInput("SeedMask", const_cast<LabelImageType *>(mask));
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::GetSeedMask() const -> const LabelImageType *
{
  return dynamic_cast<const LabelImageType *>(this->ProcessObject::GetInput("SeedMask"));
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::AddModel(const PointType & centre, double radius) ->
  typename ModelType::ModelIdentifier
{
  if (m_Model.IsNull() || !m_Evolving)
  {
    itkExceptionMacro("AddModel acts between the deformation steps of a run (from an IterationEvent observer)");
  }
  const auto                          used = m_Model->GetModelIdentifiers();
  typename ModelType::ModelIdentifier identifier = 1;
  while (std::find(used.begin(), used.end(), identifier) != used.end())
  {
    if (identifier == ModelType::MaximumModelIdentifier)
    {
      itkExceptionMacro("all " << int{ ModelType::MaximumModelIdentifier } << " model identifiers are in use");
    }
    ++identifier;
  }
  m_Model->SeedFromSpheres({ centre }, { radius }, { identifier });
  return identifier;
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::RemoveModel(typename ModelType::ModelIdentifier model)
{
  if (m_Model.IsNull() || !m_Evolving)
  {
    itkExceptionMacro("RemoveModel acts between the deformation steps of a run (from an IterationEvent observer)");
  }
  m_Model->RemoveModel(model);
  // Where the removed model met the others, their frozen fronts may now move on.
  m_Model->ActivateNear(m_Model->GetGrid().GridToPhysical(typename ModelType::GridPointType{}),
                        std::numeric_limits<double>::infinity());
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::AddForbiddenSphere(const PointType & centre, double radius)
{
  m_Constraints.AddForbiddenSphere(centre, radius);
  this->Modified();
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::ClearForbiddenSpheres()
{
  m_Constraints.ClearForbiddenSpheres();
  this->Modified();
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SetForbiddenMask(const LabelImageType * mask)
{
  this->ProcessObject::SetInput("ForbiddenMask", const_cast<LabelImageType *>(mask));
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::GetForbiddenMask() const -> const LabelImageType *
{
  return dynamic_cast<const LabelImageType *>(this->ProcessObject::GetInput("ForbiddenMask"));
}

template <typename TSpeedImage, typename TForceImage>
std::size_t
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::AddSpring(const PointType & anchor, double stiffness, double reach)
{
  const std::size_t index = m_Constraints.AddSpring({ anchor, stiffness, reach });
  m_SpringsChanged = true;
  this->Modified();
  return index;
}

template <typename TSpeedImage, typename TForceImage>
std::size_t
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::AddPin(const PointType & anchor, double stiffness, double reach)
{
  const std::size_t index = m_Constraints.AddSpring({ anchor, stiffness, reach, ConstraintsType::SpringKind::Pin });
  m_SpringsChanged = true;
  this->Modified();
  return index;
}

template <typename TSpeedImage, typename TForceImage>
std::size_t
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::AddVolcano(const PointType & centre,
                                                                double            stiffness,
                                                                double            reach)
{
  const std::size_t index = m_Constraints.AddSpring({ centre, stiffness, reach, ConstraintsType::SpringKind::Volcano });
  m_SpringsChanged = true;
  this->Modified();
  return index;
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SetSkinSpring(typename ConstraintsType::SkinFunctionType skin,
                                                                   double                                     stiffness)
{
  // Central differences over a quarter of the finest cell: fine against the cells, coarse against rounding.
  const double step = 0.25 * (Geometry() != nullptr ? FinestCellSize() : 1.0);
  m_Constraints.SetSkinSpring(std::move(skin), stiffness, step);
  this->Modified();
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SetSpring(std::size_t index, const SpringType & spring)
{
  m_Constraints.SetSpring(index, spring);
  m_SpringsChanged = true;
  this->Modified();
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::RemoveSpring(std::size_t index)
{
  if (index >= m_Constraints.GetSprings().size())
  {
    itkExceptionMacro("no spring " << index << ": there are " << m_Constraints.GetSprings().size());
  }
  m_Constraints.RemoveSpring(index);
  m_SpringsChanged = true;
  this->Modified();
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::ClearSprings()
{
  m_Constraints.ClearSprings();
  m_SpringsChanged = true;
  this->Modified();
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SpeedImage() const -> const SpeedImageType *
{
  return dynamic_cast<const SpeedImageType *>(this->ProcessObject::GetInput(0));
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::Geometry() const -> const ImageBase<ImageDimension> *
{
  if (m_ForceSource)
  {
    return m_ForceSource->GetGeometry();
  }
  return SpeedImage();
}

template <typename TSpeedImage, typename TForceImage>
double
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SmallestSpacing() const
{
  const auto & spacing = Geometry()->GetSpacing();
  return *std::min_element(spacing.Begin(), spacing.End());
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SetForceSource(ForceSourceType * source)
{
  if (source != m_ForceSource.GetPointer())
  {
    m_ForceSource = source;
    // The source replaces input 0, which then need not be set.
    this->SetNumberOfRequiredInputs(source != nullptr ? 0 : 1);
    this->Modified();
  }
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SetSeedPoints(const std::vector<PointType> & points)
{
  m_SeedPoints = points;
  this->Modified();
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::GetLabelImage() -> LabelImageType *
{
  return dynamic_cast<LabelImageType *>(this->ProcessObject::GetOutput(1));
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::GenerateOutputInformation()
{
  // The label image has the speed image's grid; the mesh has no information to propagate.
  const auto *     speed = Geometry();
  LabelImageType * labels = this->GetLabelImage();
  if (speed != nullptr && labels != nullptr)
  {
    labels->CopyInformation(speed);
    labels->SetLargestPossibleRegion(speed->GetLargestPossibleRegion());
  }
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::VerifyParameters() const
{
  using Id = TSurfaceParameters::Id;
  const std::pair<Id, double> values[] = {
    { Id::SeedRadius, m_SeedRadius },
    { Id::SeedGridSpacing, m_SeedGridSpacing },
    { Id::CellSize, m_CellSize },
    { Id::EdgeWeight, m_EdgeWeight },
    { Id::InflationWeight, m_InflationWeight },
    { Id::Tension, m_Tension },
    { Id::Rigidity, m_Rigidity },
    { Id::Damping, m_Damping },
    { Id::TimeStep, m_TimeStep },
    { Id::StepsPerDeformation, m_StepsPerDeformation },
    { Id::NumberOfResolutionLevels, m_NumberOfResolutionLevels },
    { Id::FreezingTemperature, m_FreezingTemperature },
    { Id::RefinedFreezingTemperature, m_RefinedFreezingTemperature },
    { Id::FreezingMotion, m_FreezingMotion },
    { Id::MaximumDeformations, m_MaximumDeformations },
    { Id::RetreatFadingPower, m_RetreatFadingPower },
  };
  for (const auto & [id, value] : values)
  {
    if (!TSurfaceParameters::Admits(id, value))
    {
      itkExceptionMacro(<< TSurfaceParameters::OutOfRangeMessage(id, value));
    }
  }
}

template <typename TSpeedImage, typename TForceImage>
double
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::FinestCellSize() const
{
  return m_CellSize > 0.0 ? m_CellSize : SmallestSpacing();
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::GridOfLevel(unsigned int level) const ->
  typename ModelType::GridType
{
  const auto * speed = Geometry();
  VectorType   cellSize;
  cellSize.Fill(FinestCellSize() * static_cast<double>(1u << level));
  std::array<std::uint64_t, ImageDimension> size{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    size[axis] = speed->GetLargestPossibleRegion().GetSize(axis);
  }
  // The grid starts at the first voxel centre of the largest region, on every level: the grids nest.
  PointType origin;
  speed->TransformIndexToPhysicalPoint(speed->GetLargestPossibleRegion().GetIndex(), origin);
  typename ModelType::GridType grid;
  grid.SetFromImageGeometry(origin, speed->GetSpacing(), speed->GetDirection(), size, cellSize);
  return grid;
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::CreateModel(unsigned int level) const ->
  typename ModelType::Pointer
{
  auto model = ModelType::New();
  model->SetGrid(GridOfLevel(level));
  model->SetPropagationMode(m_PropagationMode);
  model->SetFreezingTemperature(m_FreezingTemperature);
  model->SetFreezingMotion(m_FreezingMotion);
  model->SetPreserveTopology(m_PreserveTopology);
  // Separate models meet on the finest grid: a coarse grid would settle their contact a coarse cell off.
  model->SetContestedVerticesStayUnburned(m_SeparateModels && level > 0);
  if (level < m_ForbiddenVertices.size())
  {
    for (const GridIndexType & vertex : m_ForbiddenVertices[level])
    {
      model->FreezeVertex(vertex);
    }
  }
  if (level > 0)
  {
    // A coarse front crosses a volcano's ball faster than its push acts, and what it burns stays burned: the
    // coarse grids keep out of the ball, and the finest grid settles where the push balances the inflation.
    for (const SpringType & spring : m_Constraints.GetSprings())
    {
      if (spring.Kind == ConstraintsType::SpringKind::Volcano)
      {
        ForEachVertexWithin(model->GetGrid(),
                            spring.Anchor,
                            spring.Reach,
                            [&model](const GridIndexType & vertex, const PointType &, double) {
                              if (model->GetGrid().IsInside(vertex))
                              {
                                model->FreezeVertex(vertex);
                              }
                            });
      }
    }
  }
  return model;
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::PrepareForbiddenVertices()
{
  m_Constraints.SetForbiddenMask(this->GetForbiddenMask());
  m_ForbiddenVertices.clear();
  if (!m_Constraints.HasForbiddenZones())
  {
    return;
  }
  m_ForbiddenVertices.push_back(m_Constraints.ForbiddenVertices(GridOfLevel(0)));
  for (unsigned int level = 1; level < m_NumberOfResolutionLevels; ++level)
  {
    m_ForbiddenVertices.push_back(
      ConstraintsType::CoarsenForbiddenVertices(m_ForbiddenVertices.back(), GridOfLevel(level)));
  }
}

template <typename TSpeedImage, typename TForceImage>
double
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::RequestedSeedRadius() const
{
  return m_SeedRadius > 0.0 ? m_SeedRadius : 2.0 * FinestCellSize();
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SeedModel(ModelType &                 model,
                                                               const std::vector<double> & seedRadii) const
{
  if (m_InitialModelFromFixedPoints)
  {
    // The zero crossings of the signed distance lie on the polygon: the nodes start on it.
    model.SeedFromImplicitFunction([this](const PointType & point) {
      return TSurfaceFixedPolygon<ImageDimension>::SignedDistance(m_FixedPoints, point);
    });
    return;
  }
  const LabelImageType * mask = this->GetSeedMask();
  if (mask != nullptr)
  {
    model.SeedFromVertexLabels(SeedMaskLabels(mask));
    return;
  }
  if (m_PropagationMode == PropagationMode::Shrink)
  {
    model.SeedEnclosingDomain();
    return;
  }
  if (m_Seeds.empty())
  {
    itkExceptionMacro("no seed: give seed points or a seed mask");
  }
  for (std::size_t s = 0; s < m_Seeds.size(); ++s)
  {
    if (m_Constraints.IsForbidden(m_Seeds[s]))
    {
      itkExceptionMacro("seed " << s + 1 << " at " << m_Seeds[s] << " lies in a forbidden zone");
    }
  }
  if (m_SeparateModels && m_Seeds.size() > ModelType::MaximumModelIdentifier)
  {
    itkExceptionMacro("separate models take at most " << int{ ModelType::MaximumModelIdentifier } << " seeds, got "
                                                      << m_Seeds.size());
  }
  if (!m_SeparateModels)
  {
    model.SeedFromSpheres(m_Seeds, seedRadii);
    return;
  }
  std::vector<typename ModelType::ModelIdentifier> identifiers(m_Seeds.size());
  std::iota(identifiers.begin(), identifiers.end(), typename ModelType::ModelIdentifier{ 1 });
  model.SeedFromSpheres(m_Seeds, seedRadii, identifiers);
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SeedMaskLabels(const LabelImageType * mask) const ->
  typename ModelType::LabelFunctionType
{
  auto labelAtPoint = TSurfaceModelSeeding<ImageDimension>::LabelAtPoint(mask);
  if (m_SeparateModels)
  {
    return labelAtPoint;
  }
  return [labelAtPoint](const PointType & point) {
    return labelAtPoint(point) != 0 ? typename ModelType::ModelIdentifier{ 1 }
                                    : typename ModelType::ModelIdentifier{ 0 };
  };
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::NearestVertex(const GridType &  grid,
                                                                   const PointType & point,
                                                                   double &          distance) -> GridIndexType
{
  // The grid is isotropic, so the nearest vertex in grid space is the nearest in physical space.
  const auto    position = grid.PhysicalToGrid(point);
  GridIndexType nearest{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    nearest[axis] = static_cast<std::int64_t>(std::llround(position[axis]));
  }
  distance = grid.GridToPhysical(GridType::ToGridPoint(nearest)).EuclideanDistanceTo(point);
  return nearest;
}

template <typename TSpeedImage, typename TForceImage>
template <typename TVisit>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::ForEachVertexWithin(const GridType &  grid,
                                                                         const PointType & point,
                                                                         double            radius,
                                                                         TVisit &&         visit)
{
  double        nearestDistance = 0.0;
  const auto    nearest = NearestVertex(grid, point, nearestDistance);
  const auto    extent = static_cast<std::int64_t>(std::ceil(radius / grid.GetCellSize()[0])) + 1;
  GridIndexType lower{}, upper{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    lower[axis] = nearest[axis] - extent;
    upper[axis] = nearest[axis] + extent;
  }
  SimplicialGridDetail::ForEachIndexInBox<ImageDimension>(lower, upper, [&](const GridIndexType & vertex) {
    const PointType vertexPoint = grid.GridToPhysical(GridType::ToGridPoint(vertex));
    const double    distance = vertexPoint.EuclideanDistanceTo(point);
    if (distance < radius)
    {
      visit(vertex, vertexPoint, distance);
    }
  });
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::PlaceSeedGrid() const -> std::vector<PointType>
{
  if (this->GetSeedMask() != nullptr || m_PropagationMode == PropagationMode::Shrink)
  {
    itkExceptionMacro("a seed grid starts models in Expand mode, without a seed mask");
  }
  // Points SeedGridSpacing apart along the image's axes, centred in the extent of its voxel centres.
  const auto *                             speed = Geometry();
  const auto                               region = speed->GetLargestPossibleRegion();
  std::array<std::int64_t, ImageDimension> lower{}, upper{};
  std::array<double, ImageDimension>       first{}, step{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    const double extent = static_cast<double>(region.GetSize(axis) - 1) * speed->GetSpacing()[axis];
    const auto   count = static_cast<std::int64_t>(std::floor(extent / m_SeedGridSpacing)) + 1;
    upper[axis] = count - 1;
    step[axis] = m_SeedGridSpacing / speed->GetSpacing()[axis];
    first[axis] = static_cast<double>(region.GetIndex(axis)) +
                  0.5 * (extent - static_cast<double>(count - 1) * m_SeedGridSpacing) / speed->GetSpacing()[axis];
  }
  // A seed is kept where the intensity model accepts every vertex of the finest grid within its ball: a seed
  // that would retreat cannot vanish once started (a burned vertex stays burned), so it is never started.
  const GridType                         grid = GridOfLevel(0);
  const double                           radius = RequestedSeedRadius();
  TSurfacesLinearStencil<ImageDimension> stencil(speed);
  std::vector<PointType>                 seeds;
  SimplicialGridDetail::ForEachIndexInBox<ImageDimension>(lower, upper, [&](const GridIndexType & cell) {
    ContinuousIndex<double, ImageDimension> index;
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      index[axis] = first[axis] + static_cast<double>(cell[axis]) * step[axis];
    }
    PointType seed;
    speed->TransformContinuousIndexToPhysicalPoint(index, seed);
    bool accepted = !m_Constraints.IsForbidden(seed);
    bool holdsVertex = false;
    ForEachVertexWithin(grid, seed, radius, [&](const GridIndexType & vertex, const PointType & point, double) {
      holdsVertex = true;
      accepted = accepted && grid.IsInside(vertex) && !grid.IsOnBorder(vertex) && SpeedAt(stencil, point) > 0.0;
    });
    if (accepted && holdsVertex)
    {
      seeds.push_back(seed);
    }
  });
  if (seeds.empty())
  {
    itkExceptionMacro("the seed grid of spacing " << m_SeedGridSpacing << " holds no seed the intensity model accepts"
                                                  << " (F > 0 within the seed radius " << radius
                                                  << "); check the intensity model or use a smaller spacing");
  }
  if (m_SeparateModels && seeds.size() > ModelType::MaximumModelIdentifier)
  {
    itkExceptionMacro("the seed grid keeps " << seeds.size() << " seeds, more than the "
                                             << int{ ModelType::MaximumModelIdentifier }
                                             << " separate models allow; use a larger spacing or one model");
  }
  return seeds;
}

template <typename TSpeedImage, typename TForceImage>
std::vector<double>
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::FitSeedRadii() const
{
  const double        requested = RequestedSeedRadius();
  std::vector<double> radii(m_Seeds.size(), requested);
  if (this->GetSeedMask() != nullptr || m_PropagationMode == PropagationMode::Shrink)
  {
    return {};
  }
  // A ball wider than its structure burns vertices outside it, which an expanding model never gives back; in
  // a structure thinner than the ball every node of the seed may retreat and the model vanish. A ball that
  // cannot keep out such a vertex and still hold the seed's nearest one stays as requested: the seed then lies
  // outside the intensity model, which CheckSeedIsAccepted() reports.
  const GridType                         grid = GridOfLevel(0);
  const double                           cell = grid.GetCellSize()[0];
  TSurfacesLinearStencil<ImageDimension> stencil(Geometry());
  for (std::size_t s = 0; s < m_Seeds.size(); ++s)
  {
    const PointType & seed = m_Seeds[s];
    double            nearestDistance = 0.0;
    if (!grid.IsInside(NearestVertex(grid, seed, nearestDistance)))
    {
      continue; // SeedFromSpheres() reports it
    }
    double retreatDistance = std::numeric_limits<double>::infinity();
    ForEachVertexWithin(
      grid, seed, requested, [&](const GridIndexType & vertex, const PointType & point, double distance) {
        if (grid.IsInside(vertex) && !grid.IsOnBorder(vertex) && distance < retreatDistance &&
            !(SpeedAt(stencil, point) > 0.0))
        {
          retreatDistance = distance;
        }
      });
    // The surface half a cell short of the retreating vertex, or just past the nearest vertex.
    const double fitted = std::max(retreatDistance - 0.5 * cell, nearestDistance + 0.25 * cell);
    if (retreatDistance < requested && fitted < retreatDistance)
    {
      radii[s] = fitted;
    }
  }
  return radii;
}

template <typename TSpeedImage, typename TForceImage>
bool
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SeedsFitGrid(const ModelType &           model,
                                                                  const std::vector<double> & fittedRadii,
                                                                  std::vector<double> &       seedRadii) const
{
  seedRadii = fittedRadii;
  if (m_InitialModelFromFixedPoints)
  {
    return false; // the polygon starts on the finest grid, which holds it most exactly
  }
  if (this->GetSeedMask() != nullptr)
  {
    // A mask's small pieces are added back on the finer levels, which would change a preserved topology: a
    // topology-preserving run from a mask keeps the mask's topology on the finest grid.
    return !m_PreserveTopology;
  }
  if (m_PropagationMode == PropagationMode::Shrink)
  {
    return true; // the domain fits every grid
  }
  const GridType &                       grid = model.GetGrid();
  const double                           cell = grid.GetCellSize()[0];
  TSurfacesLinearStencil<ImageDimension> stencil(Geometry());
  for (std::size_t s = 0; s < m_Seeds.size(); ++s)
  {
    const PointType &   seed = m_Seeds[s];
    const double        radius = fittedRadii[s];
    double              distance = 0.0;
    const GridIndexType nearest = NearestVertex(grid, seed, distance);
    if (!grid.IsInside(nearest) || grid.IsOnBorder(nearest))
    {
      return false;
    }
    // A seed ball of a cell or more holds a model that can grow on this grid. A smaller one (or one between the
    // vertices, which then reaches on to just past the nearest one) serves this grid only when the structure
    // around it is at least two cells wide: every vertex within a cell beyond the ball grows (F > 0 there).
    // In a thinner structure a model of one or two coarse vertices did not grow, nor did its copies on the
    // finer grids, and the seed starts on a finer grid.
    const bool holdsVertex = distance < radius;
    if (holdsVertex && radius >= cell)
    {
      continue;
    }
    const double reach = holdsVertex ? radius : distance + 1e-3 * cell;
    bool         accepted = true;
    ForEachVertexWithin(grid, seed, reach + cell, [&](const GridIndexType & vertex, const PointType & point, double) {
      accepted = accepted && grid.IsInside(vertex) && !grid.IsOnBorder(vertex) && SpeedAt(stencil, point) > 0.0;
    });
    if (!accepted)
    {
      return false;
    }
    seedRadii[s] = reach;
  }
  return true;
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SeedCoarsestLevel(const std::vector<double> & fittedRadii,
                                                                       unsigned int &              level) const ->
  typename ModelType::Pointer
{
  const unsigned int  coarsest = m_NumberOfResolutionLevels - 1;
  std::vector<double> seedRadii;
  for (level = coarsest; level > 0; --level)
  {
    // A coarse grid that cannot hold the image or the seeds, or on whose nodes the seed would retreat, is
    // skipped; the finest grid reports the error.
    try
    {
      auto model = CreateModel(level);
      // A coarse grid the run starts on ages its elements by the thesis's rule, so that a front creeping
      // through noise still freezes there (the T1 volume's cell-8 grid ran to the step limit otherwise); the
      // finer grids, and the finest when a run starts on it, do not freeze a front that still advances.
      model->SetFreezingMotion(0.0);
      if (SeedsFitGrid(*model, fittedRadii, seedRadii))
      {
        SeedModel(*model, seedRadii);
        CheckSeedIsAccepted(*model);
        return model;
      }
    }
    catch (const ExceptionObject &)
    {
      // The next finer level is tried.
    }
  }
  auto model = CreateModel(0);
  SeedModel(*model, fittedRadii);
  CheckSeedIsAccepted(*model);
  return model;
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::Refine(const ModelType & coarse, unsigned int fineLevel) const ->
  typename ModelType::Pointer
{
  auto fine = CreateModel(fineLevel);
  if (m_FreezingTemperature > 0)
  {
    fine->SetFreezingTemperature(std::min(m_FreezingTemperature, m_RefinedFreezingTemperature));
  }
  fine->SeedFromCoarserModel(coarse);
  const LabelImageType * mask = this->GetSeedMask();
  if (mask != nullptr && m_PropagationMode == PropagationMode::Expand)
  {
    // Pieces of the mask smaller than a coarse cell were lost on the coarse grid.
    fine->AddVertexLabels(SeedMaskLabels(mask));
  }
  return fine;
}

template <typename TSpeedImage, typename TForceImage>
double
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SpeedAt(TSurfacesLinearStencil<ImageDimension> & stencil,
                                                             const PointType &                        point) const
{
  if (m_ForceSource)
  {
    const auto sample = m_ForceSource->SampleAt(point, false, false);
    return sample.Inside ? sample.Speed : -1.0;
  }
  return stencil.Locate(point) ? stencil.Scalar(SpeedImage()->GetBufferPointer()) : -1.0;
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::CheckSeedIsAccepted(const ModelType & model) const
{
  if (model.GetNumberOfElements() == 0)
  {
    itkExceptionMacro("the model vanished: the seed covers no part of the image");
  }
  const auto &                           nodes = model.GetNodes();
  TSurfacesLinearStencil<ImageDimension> stencil(Geometry());
  // Each model must have a node that moves on (one model, or each of the separate ones).
  std::array<bool, ModelType::MaximumModelIdentifier + 1> present{}, accepted{};
  for (typename ModelType::NodeIdentifier id = 0; id < nodes.size(); ++id)
  {
    if (!nodes[id].alive || accepted[nodes[id].model])
    {
      continue;
    }
    present[nodes[id].model] = true;
    const double value = SpeedAt(stencil, model.GetNodePosition(id));
    // In Expand mode a seed node with F > 0 will grow; in Shrink mode one with F < 0 will shrink.
    accepted[nodes[id].model] = (m_PropagationMode == PropagationMode::Expand) == (value > 0.0);
  }
  for (unsigned int identifier = 1; identifier < present.size(); ++identifier)
  {
    if (present[identifier] && !accepted[identifier])
    {
      itkExceptionMacro("the model vanished: the intensity model makes every seed"
                        << (m_SeparateModels ? " of model " + std::to_string(identifier) : std::string{})
                        << " retreat (F " << (m_PropagationMode == PropagationMode::Expand ? "< 0" : "> 0")
                        << " at every node of the seed); check the mean / standard deviation or threshold");
    }
  }
}

template <typename TSpeedImage, typename TForceImage>
double
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::ChooseTimeStep(const ModelType & model) const
{
  if (m_TimeStep > 0.0)
  {
    return m_TimeStep;
  }
  // The inflation moves a node 0.9 cell per deformation step. The normalised edge force is at most p; explicit
  // Euler stays stable near an edge for p up to about 2 / (0.9 / N) times the inflation, and the engine clamps
  // any larger motion within a deformation step to one cell.
  const double cell = model.GetGrid().GetCellSize()[0];
  return 0.9 * cell * m_Damping / (TimeStepsPerDeformation(model) * m_InflationWeight);
}

template <typename TSpeedImage, typename TForceImage>
unsigned int
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::TimeStepsPerDeformation(const ModelType & model) const
{
  // On grids coarser than twice the finest cell the deformation step is split into more time steps, each no
  // longer than on the grid of twice the finest cell: a longer step lets the edge force throw nodes across
  // an edge (the forces vary on the scale of the image, not of the grid), and what a coarse grid burns stays
  // burned; with it, three levels keep the accuracy of one grid.
  if (m_TimeStep > 0.0)
  {
    return m_StepsPerDeformation;
  }
  const double ratio = model.GetGrid().GetCellSize()[0] / (2.0 * FinestCellSize());
  return m_StepsPerDeformation * std::max(1u, static_cast<unsigned int>(std::lround(ratio)));
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::InternalForce(const typename ModelType::ActiveFront & front,
                                                                   std::size_t                             node,
                                                                   double voxelLength) const -> VectorType
{
  VectorType      force(0.0);
  const PointType x = front.Positions[node];
  VectorType      centroidOffset(0.0);
  double          distanceSum = 0.0;
  const auto      first = front.NeighbourOffsets[node], last = front.NeighbourOffsets[node + 1];
  if (first == last)
  {
    return force;
  }
  for (auto k = first; k < last; ++k)
  {
    const auto       j = front.Neighbours[k];
    const VectorType r = front.Positions[j] - x;
    const double     length = r.GetNorm();
    // Tension: a spring whose rest length is the element length at the start of the deformation step.
    const double restLength = front.NeighbourStartDistances[k];
    if (length > 0.0)
    {
      force += r * (m_Tension * (length - restLength) / (length * voxelLength));
    }
    centroidOffset += r;
    distanceSum += length;
  }
  const double count = static_cast<double>(last - first);
  // Rigidity: d_i = x_i - centroid = -centroidOffset / n.
  VectorType displacementToCentroid = centroidOffset / count;
  if (m_ScaleInvariantRigidity && distanceSum > 0.0)
  {
    displacementToCentroid /= (distanceSum / count);
  }
  force += displacementToCentroid * m_Rigidity;
  return force;
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::ImageForce(const VectorType &                normal,
                                                                double                            inflation,
                                                                const std::optional<VectorType> & edgeForce) const
  -> VectorType
{
  VectorType force = normal * (m_InflationWeight * inflation);
  if (edgeForce)
  {
    VectorType edge = *edgeForce * m_EdgeWeight;
    // Against the inflation, only the part along the normal: so measured, narrow fronts passed the mouths of
    // thin protrusions on the thin-structure family and the phantoms kept their Dice (docs/engine.md).
    const double alongNormal = edge * normal;
    if (m_OpposingEdgeForceAlongNormal && alongNormal * inflation < 0.0)
    {
      edge = normal * alongNormal;
    }
    force += edge;
  }
  return force;
}

template <typename TSpeedImage, typename TForceImage>
auto
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::SampledForce(const typename ModelType::ActiveFront & front,
                                                                  SizeValueType i) const -> VectorType
{
  const bool                edgeWanted = m_EdgeWeight > 0.0;
  const auto                sample = m_ForceSource->SampleAt(front.Positions[i], RetreatFades(), edgeWanted);
  double                    inflation = sample.Inside ? sample.Speed : -1.0;
  std::optional<VectorType> edge;
  if (sample.Inside)
  {
    if (RetreatFades() && inflation < 0.0)
    {
      inflation *= ForceSourceType::RetreatFading(sample.Potential, m_RetreatFadingPower);
    }
    if (edgeWanted)
    {
      edge = sample.EdgeForce;
    }
  }
  return ImageForce(front.Normals[i], inflation, edge);
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::AddConstraintForces(const PointType & x, VectorType & force) const
{
  if (!m_SpringAttachments.empty())
  {
    force += m_Constraints.SpringForce(x, m_SpringAttachments);
  }
  if (m_Constraints.HasSkinSpring())
  {
    force += m_Constraints.SkinForce(x);
  }
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::ComputeVelocities(const typename ModelType::ActiveFront & front,
                                                                       std::vector<VectorType> & velocities) const
{
  using Stencil = TSurfacesLinearStencil<ImageDimension>;
  // With a force source the images are not read.
  const SpeedImageType *     speed = m_ForceSource ? nullptr : SpeedImage();
  const ForceImageType *     edgeForce = m_ForceSource || m_EdgeWeight == 0.0 ? nullptr : this->GetEdgeForceImage();
  const PotentialImageType * potential = m_ForceSource || !RetreatFades() ? nullptr : this->GetEdgePotentialImage();
  const double               inverseDamping = 1.0 / m_Damping;
  const double               voxelLength = SmallestSpacing();
  // One stencil per node serves the three images when they share a grid (the usual pipeline).
  const Stencil grid(Geometry());
  const bool    potentialFits = potential == nullptr || grid.Fits(potential);
  const bool    forceFits = edgeForce == nullptr || grid.Fits(edgeForce);
  const bool    forbiddenZones = m_Constraints.HasForbiddenZones();
  auto          velocityOf = [&](SizeValueType i) {
    const PointType & x = front.Positions[i];
    // A node that entered a forbidden zone stops there (thesis 5.2.1), and its elements cool and freeze.
    if (forbiddenZones && m_Constraints.IsForbidden(x))
    {
      velocities[i].Fill(0.0);
      return;
    }
    if (m_ForceSource)
    {
      VectorType force = SampledForce(front, i);
      force += InternalForce(front, i, voxelLength);
      AddConstraintForces(x, force);
      velocities[i] = force * inverseDamping;
      return;
    }
    Stencil    stencil = grid;
    const bool inside = stencil.Locate(x);
    // Samples an image with the shared stencil, or with one of its own when the image lies on another grid.
    auto sampleAt = [&](const auto * image, bool fits, auto read) {
      if (fits)
      {
        if (inside)
        {
          read(stencil);
        }
        return;
      }
      Stencil own(image);
      if (own.Locate(x))
      {
        read(own);
      }
    };
    double                    inflation = inside ? stencil.Scalar(speed->GetBufferPointer()) : -1.0;
    std::optional<VectorType> edge;
    // Near a strong edge the retreat fades with (1 + P)^m, so the edge force can pull a node that crossed the
    // intensity threshold on to the gradient maximum rather than leave it where the threshold falls.
    if (potential != nullptr && inflation < 0.0)
    {
      sampleAt(potential, potentialFits, [&](const Stencil & located) {
        inflation *=
          ForceSourceType::RetreatFading(located.Scalar(potential->GetBufferPointer()), m_RetreatFadingPower);
      });
    }
    if (edgeForce != nullptr)
    {
      sampleAt(edgeForce, forceFits, [&](const Stencil & located) {
        edge = located.template Vector<VectorType>(edgeForce->GetBufferPointer());
      });
    }
    VectorType force = ImageForce(front.Normals[i], inflation, edge);
    force += InternalForce(front, i, voxelLength);
    AddConstraintForces(x, force);
    velocities[i] = force * inverseDamping;
  };
  // Every node's velocity is independent: the same result on any number of threads.
  const std::size_t count = front.NumberOfMovingNodes;
  TSurfacesDetail::ForEachIndex(count, count >= TSurfacesDetail::MinimumItemsForThreads, velocityOf);
}

template <typename TSpeedImage, typename TForceImage>
std::size_t
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::AttachFixedPoints()
{
  const std::size_t before = m_Constraints.GetSprings().size();
  m_FixedPointDistances.clear();
  const double cell = FinestCellSize();
  for (std::size_t i = 0; i < m_FixedPoints.size(); ++i)
  {
    typename SpeedImageType::IndexType index;
    Geometry()->TransformPhysicalPointToIndex(m_FixedPoints[i], index);
    if (!Geometry()->GetLargestPossibleRegion().IsInside(index))
    {
      itkExceptionMacro("the fixed point " << m_FixedPoints[i] << " lies outside the image");
    }
    for (std::size_t j = 0; j < i; ++j)
    {
      if (m_FixedPoints[i].EuclideanDistanceTo(m_FixedPoints[j]) < cell)
      {
        itkExceptionMacro("the fixed points " << m_FixedPoints[j] << " and " << m_FixedPoints[i]
                                              << " are closer than a cell (" << cell
                                              << "); one grid simplex cannot hold both");
      }
    }
    if (!(m_FixedPointStiffness > 0.0 && m_FixedPointStiffness <= 10.0))
    {
      itkExceptionMacro("FixedPointStiffness must lie in (0, 10], got " << m_FixedPointStiffness);
    }
  }
  for (const PointType & point : m_FixedPoints)
  {
    m_Constraints.AddSpring({ point, m_FixedPointStiffness, 3.0 * cell });
  }
  m_SpringsChanged = m_SpringsChanged || !m_FixedPoints.empty();
  return before;
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::VerifyFixedPolygon() const
{
  if (!m_InitialModelFromFixedPoints)
  {
    return;
  }
  if (ImageDimension != 2)
  {
    itkExceptionMacro("a polygon of fixed points starts a 2D model; the image is " << ImageDimension << "D");
  }
  if (m_FixedPoints.size() < 3)
  {
    itkExceptionMacro("a polygon of fixed points needs at least 3 points, got " << m_FixedPoints.size());
  }
  if (!m_SeedPoints.empty() || this->GetSeedMask() != nullptr || m_SeedGridSpacing > 0.0 ||
      m_PropagationMode == PropagationMode::Shrink)
  {
    itkExceptionMacro("the polygon of fixed points is the initial model and grows from there: give no seed points, "
                      "seed mask, seed grid or Shrink mode with it");
  }
  const std::string crossing = TSurfaceFixedPolygon<ImageDimension>::SelfIntersection(m_FixedPoints);
  if (!crossing.empty())
  {
    itkExceptionMacro(<< crossing);
  }
  if (GridVerticesInsideFixedPolygon() == 0)
  {
    itkExceptionMacro("the polygon of fixed points holds no vertex of the grid (cell " << FinestCellSize()
                                                                                       << "); draw it larger or "
                                                                                          "use a smaller cell");
  }
}

template <typename TSpeedImage, typename TForceImage>
std::size_t
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::GridVerticesInsideFixedPolygon() const
{
  // The polygon's box in grid space holds every vertex inside it: the grid is an affine image of space.
  const GridType grid = GridOfLevel(0);
  GridIndexType  lower{}, upper{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    lower[axis] = std::numeric_limits<std::int64_t>::max();
    upper[axis] = std::numeric_limits<std::int64_t>::min();
  }
  for (const PointType & point : m_FixedPoints)
  {
    const auto g = grid.PhysicalToGrid(point);
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      lower[axis] = std::min(lower[axis], static_cast<std::int64_t>(std::floor(g[axis])));
      upper[axis] = std::max(upper[axis], static_cast<std::int64_t>(std::ceil(g[axis])));
    }
  }
  std::size_t inside = 0;
  SimplicialGridDetail::ForEachIndexInBox<ImageDimension>(lower, upper, [&](const GridIndexType & vertex) {
    if (grid.IsInside(vertex) && !grid.IsOnBorder(vertex) &&
        TSurfaceFixedPolygon<ImageDimension>::SignedDistance(m_FixedPoints,
                                                             grid.GridToPhysical(GridType::ToGridPoint(vertex))) < 0.0)
    {
      ++inside;
    }
  });
  return inside;
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::PrepareSprings(ModelType & model)
{
  const auto & springs = m_Constraints.GetSprings();
  if (springs.empty())
  {
    m_SpringAttachments.clear();
    m_SpringAttachmentNodes.clear();
    m_PinDestinations.clear();
    return;
  }
  m_SpringAttachmentNodes = m_Constraints.AttachmentNodes(model);
  m_SpringAttachments.clear();
  for (std::size_t s = 0; s < springs.size(); ++s)
  {
    m_SpringAttachments.push_back(m_SpringAttachmentNodes[s] != ConstraintsType::NoAttachmentNode
                                    ? model.GetNodePosition(m_SpringAttachmentNodes[s])
                                    : springs[s].Anchor);
  }
  m_Constraints.HoldPins(m_SpringAttachments);
  // A pin whose node does not move this step holds on where it is.
  m_PinDestinations = m_SpringAttachments;
  if (m_SpringsChanged)
  {
    for (std::size_t s = 0; s < springs.size(); ++s)
    {
      // A volcano acts around its centre, a spring around the node it attaches to.
      const bool volcano = springs[s].Kind == ConstraintsType::SpringKind::Volcano;
      model.ActivateNear(volcano ? springs[s].Anchor : m_SpringAttachments[s], springs[s].Reach);
    }
    m_SpringsChanged = false;
  }
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::FollowPins(const typename ModelType::ActiveFront & front,
                                                                const std::vector<VectorType> &         velocities,
                                                                double                                  timeStep,
                                                                const GridType &                        grid)
{
  const auto & springs = m_Constraints.GetSprings();
  for (std::size_t s = 0; s < springs.size(); ++s)
  {
    if (springs[s].Kind != ConstraintsType::SpringKind::Pin ||
        m_SpringAttachmentNodes[s] == ConstraintsType::NoAttachmentNode)
    {
      continue;
    }
    for (std::size_t i = 0; i < front.NumberOfMovingNodes; ++i)
    {
      if (front.NodeIdentifiers[i] != m_SpringAttachmentNodes[s])
      {
        continue;
      }
      // The engine's bound (TopologyAdaptiveModelDeformationStep::AdvanceFront): a node moves at most a cell along
      // each grid axis from where the deformation step began.
      const PointType moved = front.Positions[i] + velocities[i] * timeStep;
      auto            displacement = grid.PhysicalToGridVector(moved - front.StartPositions[i]);
      double          largest = 1.0;
      for (unsigned int axis = 0; axis < ImageDimension; ++axis)
      {
        largest = std::max(largest, std::abs(displacement[axis]));
      }
      for (unsigned int axis = 0; axis < ImageDimension; ++axis)
      {
        displacement[axis] /= largest;
      }
      m_PinDestinations[s] = front.StartPositions[i] + grid.GridToPhysicalVector(displacement);
      break;
    }
  }
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::CarryPins()
{
  for (std::size_t s = 0; s < m_PinDestinations.size(); ++s)
  {
    m_Constraints.CarryPin(s, m_PinDestinations[s]);
  }
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::Evolve(ModelType & model)
{
  const double       timeStep = ChooseTimeStep(model);
  const unsigned int timeSteps = TimeStepsPerDeformation(model);
  auto               velocity = [this, timeStep, &model](const typename ModelType::ActiveFront & front,
                                           std::vector<VectorType> &               velocities) {
    ComputeVelocities(front, velocities);
    if (m_Constraints.HasPins())
    {
      FollowPins(front, velocities, timeStep, model.GetGrid());
    }
  };
  m_Converged = false;
  // AddModel and RemoveModel act only while this runs, also when a step throws.
  struct EvolvingWhileInScope
  {
    bool & evolving;
    explicit EvolvingWhileInScope(bool & flag) : evolving(flag) { evolving = true; }
    ~EvolvingWhileInScope() { evolving = false; }
    EvolvingWhileInScope(const EvolvingWhileInScope &) = delete;
    EvolvingWhileInScope &
    operator=(const EvolvingWhileInScope &) = delete;
  } evolvingWhileInScope(m_Evolving);
  m_SpringsChanged = true; // a new level's model attaches every spring afresh
  while (m_DeformationSteps < m_MaximumDeformations)
  {
    PrepareSprings(model);
    if (model.IsAtEquilibrium())
    {
      m_Converged = true;
      break;
    }
    const auto statistics = model.Deform(velocity, timeStep, timeSteps);
    CarryPins();
    m_ClampedNodeSteps += statistics.clampedNodes;
    ++m_DeformationSteps;
    if (model.GetNumberOfElements() == 0)
    {
      itkExceptionMacro("the model vanished after " << m_DeformationSteps << " deformation steps");
    }
    this->UpdateProgress(static_cast<float>(m_DeformationSteps) / static_cast<float>(m_MaximumDeformations));
    this->InvokeEvent(IterationEvent());
  }
  m_Converged = m_Converged || model.IsAtEquilibrium();
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::WriteOutputs(const ModelType & model)
{
  auto buildMesh = [this, &model] {
    auto             built = TSurfaceModelToMesh<ImageDimension>::Build(model);
    OutputMeshType * output = this->GetOutput();
    // A freshly built mesh knows nothing of the region the pipeline asked for; without it the pipeline would
    // find the output out of date and re-execute on every Update.
    built->SetRequestedRegion(output);
    built->SetBufferedRegion(built->GetRequestedRegion());
    output->Graft(built);
  };
  LabelImageType * labels = this->GetLabelImage();
  if (!m_GenerateLabelImage)
  {
    labels->Initialize(); // a buffer of an earlier update goes; the geometry stays
    buildMesh();
    return;
  }
  labels->SetBufferedRegion(labels->GetLargestPossibleRegion());
  labels->SetRequestedRegion(labels->GetLargestPossibleRegion());
  labels->Allocate();
  TSurfacesSystemInformation::PreferLargePages(labels->GetBufferPointer(),
                                               labels->GetLargestPossibleRegion().GetNumberOfPixels());
  // Both outputs only read the model: the mesh is built on this thread while the workers fill the labels.
  TSurfaceModelToMesh<ImageDimension>::Rasterize(model, labels, buildMesh);
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::GenerateData()
{
  if (Geometry() == nullptr)
  {
    itkExceptionMacro("no speed image");
  }
  VerifyParameters();
  if (m_ForceSource)
  {
    m_ForceSource->Initialize();
  }
  const ForceImageType * edgeForce = m_ForceSource ? nullptr : this->GetEdgeForceImage();
  if (edgeForce != nullptr &&
      edgeForce->GetLargestPossibleRegion().GetSize() != SpeedImage()->GetLargestPossibleRegion().GetSize())
  {
    itkExceptionMacro("the edge force image must have the speed image's size");
  }
  m_DeformationSteps = 0;
  m_ClampedNodeSteps = 0;
  m_Evolving = false;
  m_Levels.clear();
  using Clock = std::chrono::steady_clock;
  auto start = Clock::now();
  auto secondsSince = [](Clock::time_point from) { return std::chrono::duration<double>(Clock::now() - from).count(); };
  unsigned int level = 0;
  // Each run's pins attach afresh, to the nodes nearest their anchors.
  m_Constraints.ReleasePins();
  // The fixed points' springs act during this run only.
  const std::size_t userSprings = AttachFixedPoints();
  struct RemoveFixedPointSprings
  {
    ConstraintsType & constraints;
    std::size_t       keep;
    ~RemoveFixedPointSprings()
    {
      while (constraints.GetSprings().size() > keep)
      {
        constraints.RemoveSpring(constraints.GetSprings().size() - 1);
      }
    }
  } removeFixedPointSprings{ m_Constraints, userSprings };
  VerifyFixedPolygon();
  PrepareForbiddenVertices();
  m_Seeds = m_SeedGridSpacing > 0.0 ? PlaceSeedGrid() : m_SeedPoints;
  m_FittedSeedRadii = FitSeedRadii();
  m_Model = SeedCoarsestLevel(m_FittedSeedRadii, level);
  m_StartLevel = level;
  while (true)
  {
    LevelStatistics statistics;
    statistics.CellSize = m_Model->GetGrid().GetCellSize()[0];
    statistics.StartSeconds = secondsSince(start);
    const unsigned int stepsBefore = m_DeformationSteps;
    start = Clock::now();
    Evolve(*m_Model);
    statistics.DeformationSteps = m_DeformationSteps - stepsBefore;
    statistics.EvolutionSeconds = secondsSince(start);
    statistics.Elements = m_Model->GetNumberOfElements();
    m_Levels.push_back(statistics);
    if (level == 0)
    {
      break;
    }
    start = Clock::now();
    m_Model = Refine(*m_Model, --level);
  }
  start = Clock::now();
  WriteOutputs(*m_Model);
  try
  {
    m_FixedPointDistances =
      TSurfaceFixedPoints<ImageDimension>::PassThrough(*this->GetOutput(), m_FixedPoints, 2.0 * FinestCellSize());
  }
  catch (const std::runtime_error & error)
  {
    itkExceptionMacro(<< error.what());
  }
  m_OutputSeconds = secondsSince(start);
  this->UpdateProgress(1.0f);
}

template <typename TSpeedImage, typename TForceImage>
void
TSurfaceImageToMeshFilter<TSpeedImage, TForceImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SeedPoints: " << m_SeedPoints.size() << std::endl;
  os << indent << "SeedGridSpacing: " << m_SeedGridSpacing << std::endl;
  os << indent << "Seeds (of the last run): " << m_Seeds.size() << std::endl;
  os << indent << "SeedRadius: " << m_SeedRadius << std::endl;
  os << indent << "FixedPoints: " << m_FixedPoints.size() << std::endl;
  os << indent << "FixedPointStiffness: " << m_FixedPointStiffness << std::endl;
  os << indent << "InitialModelFromFixedPoints: " << (m_InitialModelFromFixedPoints ? "On" : "Off") << std::endl;
  os << indent << "FixedPointDistances (of the last run): " << m_FixedPointDistances.size() << std::endl;
  os << indent << "EdgeWeight (p): " << m_EdgeWeight << std::endl;
  os << indent << "InflationWeight (q): " << m_InflationWeight << std::endl;
  os << indent << "Tension (a): " << m_Tension << std::endl;
  os << indent << "Rigidity (b): " << m_Rigidity << std::endl;
  os << indent << "EdgeStoppedRetreat: " << (m_EdgeStoppedRetreat ? "On" : "Off") << std::endl;
  os << indent << "RetreatFadingPower: " << m_RetreatFadingPower << std::endl;
  os << indent << "OpposingEdgeForceAlongNormal: " << (m_OpposingEdgeForceAlongNormal ? "On" : "Off") << std::endl;
  os << indent << "ScaleInvariantRigidity: " << (m_ScaleInvariantRigidity ? "On" : "Off") << std::endl;
  os << indent << "Damping (gamma): " << m_Damping << std::endl;
  os << indent << "TimeStep (Delta t): " << m_TimeStep << std::endl;
  os << indent << "StepsPerDeformation (N): " << m_StepsPerDeformation << std::endl;
  os << indent << "CellSize: " << m_CellSize << std::endl;
  os << indent << "NumberOfResolutionLevels (L): " << m_NumberOfResolutionLevels << std::endl;
  os << indent << "RefinedFreezingTemperature: " << m_RefinedFreezingTemperature << std::endl;
  os << indent << "FreezingMotion: " << m_FreezingMotion << std::endl;
  os << indent << "FreezingTemperature (F): " << m_FreezingTemperature << std::endl;
  os << indent << "MaximumDeformations (M): " << m_MaximumDeformations << std::endl;
  os << indent << "PropagationMode: " << m_PropagationMode << std::endl;
  os << indent << "PreserveTopology: " << (m_PreserveTopology ? "On" : "Off") << std::endl;
  os << indent << "SeparateModels: " << (m_SeparateModels ? "On" : "Off") << std::endl;
  os << indent << "GenerateLabelImage: " << (m_GenerateLabelImage ? "On" : "Off") << std::endl;
  os << indent << "Constraints:" << std::endl;
  m_Constraints.Print(os, indent.GetNextIndent());
  os << indent << "ForbiddenVertices (per level):";
  for (const auto & vertices : m_ForbiddenVertices)
  {
    os << ' ' << vertices.size();
  }
  os << std::endl;
  os << indent << "DeformationSteps: " << m_DeformationSteps << std::endl;
  os << indent << "Converged: " << (m_Converged ? "true" : "false") << std::endl;
  os << indent << "ClampedNodeSteps: " << m_ClampedNodeSteps << std::endl;
  os << indent << "StartLevel: " << m_StartLevel << std::endl;
  os << indent << "FittedSeedRadii:";
  for (const double radius : m_FittedSeedRadii)
  {
    os << ' ' << radius;
  }
  os << std::endl;
  os << indent << "Levels: " << m_Levels.size() << std::endl;
  os << indent << "OutputSeconds: " << m_OutputSeconds << std::endl;
  os << indent << "Model: " << m_Model.GetPointer() << std::endl;
}

} // end namespace itk

#endif
