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
#ifndef itkTSurfaceSuperquadricCellFittingImageFilter_h
#define itkTSurfaceSuperquadricCellFittingImageFilter_h

#include "itkImageToImageFilter.h"
#include "itkSimpleDataObjectDecorator.h"
#include "itkSuperquadricCell.h"
#include "itkSuperquadricCellBlend.h"
#include "itkSuperquadricCellFitter.h"
#include "itkSuperquadricCellGrowth.h"
#include "itkTSurfacesCompatibility.h"

#include <vector>

namespace itk
{

/** \class TSurfaceSuperquadricCellFittingImageFilter
 * \brief Fits a superquadric cell at each seed point to the inflation speed (and edge force) images and writes
 * the superelliptic blend of the cells as a seed mask: the fourth stage of the pipeline, the cells' global
 * shape prior (thesis 5.2.4, 6.3.2, App. C).
 *
 * Input 0 is the inflation speed F(I) (TSurfaceInflationSpeedImageFilter); the named input "EdgeForce" is the
 * edge force -grad P (TSurfaceEdgePotentialImageFilter, output 0), optional. Each seed grows a cell born as a
 * circle / sphere of SeedRadius there (SuperquadricCellFitter: centre and scale first, then every parameter).
 *
 * Output 0 is an image of the speed image's geometry with 1 where the voxel centre lies inside the blend
 * B < 1 of the cells (SuperquadricCellBlend, tightness BlendTightness), 0 elsewhere: the seed mask of
 * TSurfaceImageToMeshFilter (SetSeedMask), so the T-snake / T-surface starts from the cells. Output 1
 * (GetCellsOutput()) holds the fitted cells, in the order of the seeds, in physical space.
 *
 * With GrowAndSplit on, the seed cells grow children where their skin, deformed locally, moves far from them
 * (SuperquadricCellGrowth, thesis 5.2.4), up to MaximumNumberOfCells cells; GetCellParents() says whose child
 * each cell is. Off (the default), one cell per seed.
 *
 * \ingroup TSurfaces
 */
template <typename TSpeedImage, typename TOutputImage = Image<unsigned char, TSpeedImage::ImageDimension>>
class ITK_TEMPLATE_EXPORT TSurfaceSuperquadricCellFittingImageFilter
    : public ImageToImageFilter<TSpeedImage, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TSurfaceSuperquadricCellFittingImageFilter);

  using Self = TSurfaceSuperquadricCellFittingImageFilter;
  using Superclass = ImageToImageFilter<TSpeedImage, TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(TSurfaceSuperquadricCellFittingImageFilter, ImageToImageFilter);

  static constexpr unsigned int ImageDimension = TSpeedImage::ImageDimension;
  using SpeedImageType = TSpeedImage;
  using OutputImageType = TOutputImage;
  using FitterType = SuperquadricCellFitter<ImageDimension>;
  using EdgeForceImageType = typename FitterType::EdgeForceImageType;
  using CellType = SuperquadricCell<ImageDimension>;
  using CellListType = std::vector<CellType>;
  using CellListObjectType = SimpleDataObjectDecorator<CellListType>;
  using PointType = Point<double, ImageDimension>;
  using SeedListType = std::vector<PointType>;

  /** -grad P: the edge force image (named input "EdgeForce"); optional. */
  void
  SetEdgeForceImage(const EdgeForceImageType * force);
  const EdgeForceImageType *
  GetEdgeForceImage() const;

  /** The seed points, physical: one cell is born at each. */
  void
  SetSeeds(const SeedListType & seeds)
  {
    m_Seeds = seeds;
    this->Modified();
  }
  const SeedListType &
  GetSeeds() const
  {
    return m_Seeds;
  }
  void
  AddSeed(const PointType & seed)
  {
    m_Seeds.push_back(seed);
    this->Modified();
  }

  /** Radius of the newborn cells, physical; 0 (default) takes three times the smallest spacing. */
  itkSetMacro(SeedRadius, double);
  itkGetConstMacro(SeedRadius, double);
  /** The most cells the filter fits (thesis 5.2.4: a preset maximum). Default 16. */
  itkSetMacro(MaximumNumberOfCells, unsigned int);
  itkGetConstMacro(MaximumNumberOfCells, unsigned int);
  /** A child cell is kept only if its smallest semi-axis is at most this many times the opening it grew through
   * (SuperquadricCellGrowth's neck rule, ours: a child much wider than its neck is a neighbour joined by a bridge);
   * 0 turns the rule off. Default 2.5. */
  itkSetMacro(MaximumNeckRatio, double);
  itkGetConstMacro(MaximumNeckRatio, double);
  /** rho: tightness of the superelliptic blend (App. C.3); larger wraps the cells more tightly. Default 4. */
  itkSetMacro(BlendTightness, double);
  itkGetConstMacro(BlendTightness, double);
  /** Whether the seed cells grow and split into children (thesis 5.2.4). Default off. */
  itkSetMacro(GrowAndSplit, bool);
  itkGetConstMacro(GrowAndSplit, bool);
  itkBooleanMacro(GrowAndSplit);
  /** q: weight of the region (inflation) force on the cells. Default 1. */
  itkSetMacro(InflationWeight, double);
  itkGetConstMacro(InflationWeight, double);
  /** p: weight of the edge force on the cells. Default 3, as the T-snake's. */
  itkSetMacro(EdgeWeight, double);
  itkGetConstMacro(EdgeWeight, double);
  /** Steps of each cell's fit. Default 600. */
  itkSetMacro(MaximumIterations, unsigned int);
  itkGetConstMacro(MaximumIterations, unsigned int);
  /** Steps of the growth phase (centre and scale only). Default 150. */
  itkSetMacro(GrowthIterations, unsigned int);
  itkGetConstMacro(GrowthIterations, unsigned int);
  /** Whether squareness eps, tapering t and bending b are fitted. Default on. */
  itkSetMacro(FitSquareness, bool);
  itkGetConstMacro(FitSquareness, bool);
  itkBooleanMacro(FitSquareness);
  itkSetMacro(FitTapering, bool);
  itkGetConstMacro(FitTapering, bool);
  itkBooleanMacro(FitTapering);
  itkSetMacro(FitBending, bool);
  itkGetConstMacro(FitBending, bool);
  itkBooleanMacro(FitBending);

  /** Thesis 7.2.2: the cells fit with an intensity model (mean, standard deviation, k) in place of the speed
   * image, and each child with the mean its parent saw where it protrudes (SuperquadricCellGrowth's
   * AdaptChildStatistics), so that a chain of cells follows an object whose brightness drifts. `tested` is the
   * image the speed filter tests (smoothed as it smooths), on the speed image's grid. Off by default. */
  void
  SetAdaptiveChildStatistics(const TSpeedImage * tested, double mean, double standardDeviation, double k)
  {
    m_TestedIntensity = tested;
    m_GivenStatistics = { mean, standardDeviation, k };
    this->Modified();
  }
  void
  RemoveAdaptiveChildStatistics()
  {
    m_TestedIntensity = nullptr;
    this->Modified();
  }
  /** After Update() with adaptive child statistics: the statistics each cell was fitted with. */
  const std::vector<typename FitterType::IntensityModel> &
  GetCellStatistics() const
  {
    return m_CellStatistics;
  }

  /** Output 1: the fitted cells. */
  CellListObjectType *
  GetCellsOutput();
  const CellListType &
  GetCells() const;
  /** After Update(): the index of each cell's parent, -1 for a seed cell. */
  const std::vector<int> &
  GetCellParents() const
  {
    return m_CellParents;
  }

protected:
  TSurfaceSuperquadricCellFittingImageFilter();
  ~TSurfaceSuperquadricCellFittingImageFilter() override = default;

  using Superclass::MakeOutput;
  ProcessObject::DataObjectPointer
  MakeOutput(ProcessObject::DataObjectPointerArraySizeType index) override;
  /** The fit samples the images anywhere the cells reach: it asks for the whole of both. */
  void
  GenerateInputRequestedRegion() override;
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  /** Step 1 VerifyParameters, step 2 FitCells, step 3 RasterizeBlend. */
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  void
  VerifyParameters() const;
  /** The fitted cells, and their parents in m_CellParents. */
  CellListType
  FitCells();
  typename FitterType::Pointer
  MakeFitter() const;
  /** 1 where the voxel centre lies inside the blend, over the blend's bounding box only. */
  void
  RasterizeBlend(const SuperquadricCellBlend<ImageDimension> & blend, OutputImageType * output) const;

  SeedListType                                     m_Seeds{};
  double                                           m_SeedRadius{ 0.0 };
  unsigned int                                     m_MaximumNumberOfCells{ 16 };
  double                                           m_MaximumNeckRatio{ 2.5 };
  double                                           m_BlendTightness{ 4.0 };
  double                                           m_InflationWeight{ 1.0 };
  double                                           m_EdgeWeight{ 3.0 };
  unsigned int                                     m_MaximumIterations{ 600 };
  unsigned int                                     m_GrowthIterations{ 150 };
  bool                                             m_FitSquareness{ true };
  bool                                             m_FitTapering{ true };
  bool                                             m_FitBending{ true };
  bool                                             m_GrowAndSplit{ false };
  std::vector<int>                                 m_CellParents{};
  typename TSpeedImage::ConstPointer               m_TestedIntensity{};
  typename FitterType::IntensityModel              m_GivenStatistics{};
  std::vector<typename FitterType::IntensityModel> m_CellStatistics{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTSurfaceSuperquadricCellFittingImageFilter.hxx"
#endif

#endif
