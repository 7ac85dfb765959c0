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
#ifndef itkTSurfaceOnDemandForces_h
#define itkTSurfaceOnDemandForces_h

#include "itkCovariantVector.h"
#include "itkImage.h"
#include "itkImageRegion.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceForceSource.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfaceParameters.h"
#include "itkTSurfacesEnums.h"
#include "itkTSurfacesLinearStencil.h"

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace itk
{

/** \class TSurfaceOnDemandForces
 * \brief The inflation speed F, the edge potential P and the edge force -grad P of a T-snake / T-surface, computed
 * in tiles only where the model samples them (thesis eq. 4.5, 4.6; the "virtual grid" of section 1.3.4 applied to
 * the forces).
 *
 * The values are those of TSurfaceInflationSpeedImageFilter and TSurfaceEdgePotentialImageFilter to the bit: each
 * tile repeats, over the tile and the halo its kernels need (3 sigma, and one voxel for each central difference),
 * the same sampled kernels, border rule and order of operations as the whole-image passes. A tile is computed the
 * first time a sample needs one of its voxels, by the thread that needs it, and kept; the cost then follows the
 * region the model sweeps, not the image.
 *
 * Two figures of the whole-image filters are maxima over the image: c = 1 / max |grad(G_sigma * I)|^2, which puts
 * P in [-1, 0], and the largest |grad P|, which scales the force to a unit maximum. Here both are maxima over the
 * tiles that meet NormalizationRegion, computed by Initialize(). By default that region is the whole image, and
 * the forces equal the whole-image filters' everywhere; a region around the seeds (RegionAround) keeps the cost of
 * a small structure independent of the volume around it, and makes its forces independent of the strongest edge
 * elsewhere in the volume. Where the window holds no edge of the structure (a seed deep inside a structure much
 * wider than the margin) the normalised noise is stronger than it would be against the image's strongest edge.
 *
 * Not covered: intensity statistics re-estimated around each pixel (AdaptiveStatisticsRadius of the speed filter),
 * which need the whole image; use the whole-image filters for them.
 *
 * \ingroup TSurfaces
 */
template <typename TInputImage>
class ITK_TEMPLATE_EXPORT TSurfaceOnDemandForces : public TSurfaceForceSource<TInputImage::ImageDimension>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TSurfaceOnDemandForces);

  static constexpr unsigned int ImageDimension = TInputImage::ImageDimension;
  using Self = TSurfaceOnDemandForces;
  using Superclass = TSurfaceForceSource<ImageDimension>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTSurfacesTypeMacro(TSurfaceOnDemandForces, TSurfaceForceSource);

  using InputImageType = TInputImage;
  using PointType = typename Superclass::PointType;
  using VectorType = typename Superclass::VectorType;
  using Sample = typename Superclass::Sample;
  using GeometryType = typename Superclass::GeometryType;
  using RegionType = ImageRegion<ImageDimension>;
  using ForcePixelType = CovariantVector<float, ImageDimension>;
  using EdgeFilterType = TSurfaceEdgePotentialImageFilter<InputImageType, Image<ForcePixelType, ImageDimension>>;
  using SpeedFilterType = TSurfaceInflationSpeedImageFilter<InputImageType>;

  /** Statistics (default) or Threshold (TSurfacesEnums), as TSurfaceInflationSpeedImageFilter's. */
  using IntensityModel = TSurfacesEnums::IntensityModel;

  /** The image (any scalar pixel type, read as float as the filters read it); its buffer must hold its largest
   * region. */
  void
  SetInput(const InputImageType * image);
  const InputImageType *
  GetInput() const
  {
    return m_Input.GetPointer();
  }

  /** sigma of the edge potential, physical units; 0 stands for the smallest spacing
   * (TSurfaceEdgePotentialImageFilter::Sigma). Range [0, 1e9]; default 1. */
  itkSetMacro(EdgeSigma, double);
  itkGetConstMacro(EdgeSigma, double);
  /** Divide the force by its largest magnitude (TSurfaceEdgePotentialImageFilter::NormalizeForce). Default on. */
  itkSetMacro(NormalizeForce, bool);
  itkGetConstMacro(NormalizeForce, bool);
  itkBooleanMacro(NormalizeForce);
  /** The Gaussian, physical units, applied before the intensity test (TSurfaceInflationSpeedImageFilter::
   * SmoothingSigma); 0 tests the raw intensities. Range [0, 1e9]; default 0. */
  itkSetMacro(IntensitySigma, double);
  itkGetConstMacro(IntensitySigma, double);

  /** The intensity model, as TSurfaceInflationSpeedImageFilter's: mu, sigma and k (Statistics, default) or the
   * threshold T, and the optional tanh width w. */
  itkSetEnumMacro(IntensityModel, IntensityModel);
  itkGetEnumMacro(IntensityModel, IntensityModel);
  /** mu. Default 0. */
  itkSetMacro(Mean, double);
  itkGetConstMacro(Mean, double);
  /** sigma of the intensity model. Range (0, 1e30]; default 1. */
  itkSetMacro(StandardDeviation, double);
  itkGetConstMacro(StandardDeviation, double);
  /** k. Range (0, 1000]; default 2. */
  itkSetMacro(K, double);
  itkGetConstMacro(K, double);
  /** T. Default 0. */
  itkSetMacro(Threshold, double);
  itkGetConstMacro(Threshold, double);
  /** w, intensity units; 0 is the binary step. Default 0. */
  itkSetMacro(SmoothWidth, double);
  itkGetConstMacro(SmoothWidth, double);

  /** Voxels along each axis of a tile; 0 picks 32 in 3D and 64 in 2D (a few hundred KB of forces a tile). A smaller
   * tile follows a thin structure more closely and recomputes more halo. Default 0. */
  itkSetMacro(TileSize, unsigned int);
  itkGetConstMacro(TileSize, unsigned int);

  /** Where the normalisation maxima are taken (index region of the input); empty (the default) stands for the
   * whole image. */
  void
  SetNormalizationRegion(const RegionType & region)
  {
    m_NormalizationRegion = region;
    this->Modified();
  }
  const RegionType &
  GetNormalizationRegion() const
  {
    return m_NormalizationRegion;
  }
  /** The index region of `image` within `margin` voxels, along every axis, of the box of `points` (physical),
   * cropped to the image. */
  static RegionType
  RegionAround(const GeometryType * image, const std::vector<PointType> & points, unsigned int margin);

  const GeometryType *
  GetGeometry() const override
  {
    return m_Input.GetPointer();
  }
  void
  Initialize() override;
  Sample
  SampleAt(const PointType & point, bool potential, bool edgeForce) const override;

  /** The voxel values themselves, computing their tile if needed (for tests and for users who read them). */
  float
  SpeedAtIndex(const typename InputImageType::IndexType & index) const;
  float
  PotentialAtIndex(const typename InputImageType::IndexType & index) const;
  ForcePixelType
  EdgeForceAtIndex(const typename InputImageType::IndexType & index) const;

  /** After Initialize(): the largest |grad(G_sigma * I)| and the largest |grad P| in the normalisation window. */
  itkGetConstMacro(LargestGradientMagnitude, double);
  itkGetConstMacro(LargestPotentialGradient, double);
  /** Tiles of the image, tiles computed so far, and the bytes they hold. */
  std::size_t
  GetNumberOfTiles() const
  {
    return m_Tiles.size();
  }
  std::size_t
  GetNumberOfComputedTiles() const
  {
    return m_ComputedTiles.load();
  }
  std::size_t
  GetComputedBytes() const;

protected:
  TSurfaceOnDemandForces() = default;
  ~TSurfaceOnDemandForces() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  using Index = std::array<std::int64_t, ImageDimension>;
  /** An index box [Lower, Upper] (inclusive) from the largest region's start. */
  struct Box
  {
    Index Lower{};
    Index Upper{};
    std::size_t
    Length(unsigned int axis) const
    {
      return static_cast<std::size_t>(Upper[axis] - Lower[axis] + 1);
    }
    std::size_t
    Count() const;
    /** The offset of `index` in a buffer laid out over the box, axis 0 fastest. */
    std::size_t
    Offset(const Index & index) const;
  };
  /** Float values over a box. */
  struct Field
  {
    Box                Extent{};
    std::vector<float> Values{};
  };
  /** The forces over one tile's box. */
  struct Tile
  {
    Box Extent{};
    // Written once, voxel by voxel: arrays without the zero fill of a vector.
    std::unique_ptr<float[]>          Speed{};
    std::unique_ptr<float[]>          Potential{};
    std::unique_ptr<ForcePixelType[]> EdgeForce{};
  };

  void
  VerifyParameters() const;
  double
  EffectiveEdgeSigma() const;
  /** The box of tile `tile` (linear tile number). */
  Box
  TileBox(std::size_t tile) const;
  /** The linear number of the tile of tile coordinates `tile`, and of the tile holding `voxel`. */
  std::size_t
  TileNumber(const Index & tile) const;
  std::size_t
  TileOf(const Index & voxel) const;
  /** `box` grown by `by` voxels along each axis and cropped to the image. */
  Box
  Grown(const Box & box, const std::array<std::int64_t, ImageDimension> & by) const;
  /** The input over `box` as floats, into `field`. */
  void
  IntensityOver(const Box & box, Field & field) const;
  /** `in` convolved along `axis` with `taps` (border voxels repeated), over `in`'s box narrowed along `axis` to
   * `target`'s extent: the arithmetic of TSurfacesSeparableGaussian::ConvolveAlongAxis. */
  void
  Convolve(const Field & in, unsigned int axis, const std::vector<float> & taps, const Box & target, Field & out) const;
  /** |grad(G_sigma * I)|^2 and G_sigma * I over a box. */
  struct EdgeFields
  {
    Field Squared{};
    Field Smoothed{};
  };
  /** |grad(G_sigma * I)|^2 over `target` (step 1 of the edge filter) and G_sigma * I over it, into `fields`. */
  void
  SquaredGradient(const Box & target, EdgeFields & fields) const;
  /** The image the intensity test reads, over `box` (the edge filter's smoothing when it is the same). */
  const Field &
  TestedIntensity(const Box & box, const Field & edgeSmoothed) const;
  /** The edge fields over tile `tile` and one voxel around it. */
  void
  RingFields(std::size_t tile, EdgeFields & fields) const;
  /** The largest value of `field` over `box`. */
  double
  LargestOver(const Field & field, const Box & box) const;
  /** Computes tile `tile` from its ring's fields, which it uses up (its force scaled when `scaled`); the largest
   * |grad P|^2 of its voxels in `largest`. */
  std::unique_ptr<Tile>
  ComputeTile(std::size_t tile, EdgeFields & fields, bool scaled, double & largest) const;
  /** Tile `tile`, computed now if it is not yet. */
  const Tile &
  TileAt(std::size_t tile) const;
  /** The tile and offset of the voxel of image index `index`. */
  std::pair<const Tile *, std::size_t>
  VoxelAtIndex(const typename InputImageType::IndexType & index) const;
  /** The tile and offset of a voxel. */
  std::pair<const Tile *, std::size_t>
  Voxel(const Index & voxel) const;
  void
  ScaleForce(Tile & tile) const;
  double
  SpeedOf(float intensity) const;

  typename InputImageType::ConstPointer m_Input{};
  double                                m_EdgeSigma{ TSurfaceParameters::Default(TSurfaceParameters::Id::Sigma) };
  bool           m_NormalizeForce{ TSurfaceParameters::DefaultSwitch(TSurfaceParameters::Id::NormalizeForce) };
  double         m_IntensitySigma{ TSurfaceParameters::Default(TSurfaceParameters::Id::SmoothingSigma) };
  IntensityModel m_IntensityModel{ IntensityModel::Statistics };
  double         m_Mean{ TSurfaceParameters::Default(TSurfaceParameters::Id::Mean) };
  double         m_StandardDeviation{ TSurfaceParameters::Default(TSurfaceParameters::Id::StandardDeviation) };
  double         m_K{ TSurfaceParameters::Default(TSurfaceParameters::Id::K) };
  double         m_Threshold{ TSurfaceParameters::Default(TSurfaceParameters::Id::Threshold) };
  double         m_SmoothWidth{ TSurfaceParameters::Default(TSurfaceParameters::Id::SmoothWidth) };
  unsigned int   m_TileSize{ 0 };
  RegionType     m_NormalizationRegion{};

  // Set by Initialize().
  Index                                                 m_ImageSize{};
  std::size_t                                           m_TileEdge{ 0 };
  Index                                                 m_TilesAlong{};
  std::array<std::vector<float>, ImageDimension>        m_SmoothingTaps{};
  std::array<std::vector<float>, ImageDimension>        m_DerivativeTaps{};
  std::array<std::vector<float>, ImageDimension>        m_IntensityTaps{};
  bool                                                  m_TestEdgeSmoothing{ false };
  double                                                m_LargestGradientMagnitude{ 0.0 };
  double                                                m_LargestPotentialGradient{ 0.0 };
  double                                                m_PotentialScale{ 0.0 };
  float                                                 m_ForceScale{ 0.0f };
  bool                                                  m_ScaleForce{ false };
  mutable std::vector<std::unique_ptr<Tile>>            m_Tiles{};
  mutable std::unique_ptr<std::once_flag[]>             m_TileOnce{};
  mutable std::atomic<std::size_t>                      m_ComputedTiles{ 0 };
  ModifiedTimeType                                      m_InitializedStamp{ 0 };
  std::optional<TSurfacesLinearStencil<ImageDimension>> m_Stencil{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTSurfaceOnDemandForces.hxx"
#endif

#endif
