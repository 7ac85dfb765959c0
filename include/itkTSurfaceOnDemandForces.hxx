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
#ifndef itkTSurfaceOnDemandForces_hxx
#define itkTSurfaceOnDemandForces_hxx

#include "itkSimplicialGridEdgeCrossing.h"
#include "itkTSurfacesSeparableGaussian.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itk
{

template <typename TInputImage>
std::size_t
TSurfaceOnDemandForces<TInputImage>::Box::Count() const
{
  std::size_t count = 1;
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    count *= Length(axis);
  }
  return count;
}

template <typename TInputImage>
std::size_t
TSurfaceOnDemandForces<TInputImage>::Box::Offset(const Index & index) const
{
  std::size_t offset = 0;
  for (unsigned int axis = ImageDimension; axis-- > 0;)
  {
    offset = offset * Length(axis) + static_cast<std::size_t>(index[axis] - Lower[axis]);
  }
  return offset;
}

template <typename TInputImage>
void
TSurfaceOnDemandForces<TInputImage>::SetInput(const InputImageType * image)
{
  if (image != m_Input.GetPointer())
  {
    m_Input = image;
    this->Modified();
  }
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::RegionAround(const GeometryType *           image,
                                                  const std::vector<PointType> & points,
                                                  unsigned int                   margin) -> RegionType
{
  const RegionType largest = image->GetLargestPossibleRegion();
  if (points.empty())
  {
    return largest;
  }
  std::array<double, ImageDimension> lower, upper;
  lower.fill(std::numeric_limits<double>::infinity());
  upper.fill(-std::numeric_limits<double>::infinity());
  for (const PointType & point : points)
  {
    ContinuousIndex<double, ImageDimension> index;
    image->TransformPhysicalPointToContinuousIndex(point, index);
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      lower[axis] = std::min(lower[axis], index[axis]);
      upper[axis] = std::max(upper[axis], index[axis]);
    }
  }
  typename RegionType::IndexType start;
  typename RegionType::SizeType  size;
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    const double first = static_cast<double>(largest.GetIndex(axis));
    const double last = first + static_cast<double>(largest.GetSize(axis)) - 1.0;
    const double from = std::clamp(std::floor(lower[axis]) - margin, first, last);
    const double to = std::clamp(std::ceil(upper[axis]) + margin, first, last);
    start[axis] = static_cast<IndexValueType>(from);
    size[axis] = static_cast<SizeValueType>(std::max(to - from, 0.0)) + 1;
  }
  return RegionType(start, size);
}

template <typename TInputImage>
void
TSurfaceOnDemandForces<TInputImage>::VerifyParameters() const
{
  using Id = TSurfaceParameters::Id;
  if (m_Input.IsNull())
  {
    itkExceptionMacro("no input image");
  }
  if (m_Input->GetBufferedRegion() != m_Input->GetLargestPossibleRegion())
  {
    itkExceptionMacro("the input's buffer must hold its largest region");
  }
  const std::pair<Id, double> values[] = {
    { Id::Sigma, m_EdgeSigma },
    { Id::SmoothingSigma, m_IntensitySigma },
    { Id::Mean, m_Mean },
    { Id::StandardDeviation, m_StandardDeviation },
    { Id::K, m_K },
    { Id::Threshold, m_Threshold },
    { Id::SmoothWidth, m_SmoothWidth },
  };
  for (const auto & [id, value] : values)
  {
    if (!TSurfaceParameters::Admits(id, value))
    {
      itkExceptionMacro(<< TSurfaceParameters::OutOfRangeMessage(id, value));
    }
  }
  if (m_TileSize == 1 || m_TileSize > 4096)
  {
    itkExceptionMacro("TileSize must be 0 (automatic) or lie in [2, 4096], got " << m_TileSize);
  }
}

template <typename TInputImage>
double
TSurfaceOnDemandForces<TInputImage>::EffectiveEdgeSigma() const
{
  if (m_EdgeSigma > 0.0)
  {
    return m_EdgeSigma;
  }
  const auto spacing = m_Input->GetSpacing();
  return *std::min_element(spacing.Begin(), spacing.End());
}

template <typename TInputImage>
void
TSurfaceOnDemandForces<TInputImage>::Initialize()
{
  using Gaussian = TSurfacesSeparableGaussian<ImageDimension>;
  VerifyParameters();
  // A second call with nothing changed (the tool, then the evolution filter) keeps the tiles; SetInput() and every
  // setter modify this object.
  const ModifiedTimeType stamp = std::max(this->GetMTime(), m_Input->GetMTime());
  if (m_InitializedStamp == stamp)
  {
    return;
  }
  const auto & region = m_Input->GetLargestPossibleRegion();
  m_TileEdge = m_TileSize > 0 ? m_TileSize : (ImageDimension == 2 ? 64 : 32);
  std::size_t tiles = 1;
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    m_ImageSize[axis] = static_cast<std::int64_t>(region.GetSize(axis));
    m_TilesAlong[axis] =
      (m_ImageSize[axis] + static_cast<std::int64_t>(m_TileEdge) - 1) / static_cast<std::int64_t>(m_TileEdge);
    tiles *= static_cast<std::size_t>(m_TilesAlong[axis]);
  }
  // The kernels of the whole-image passes, per axis (TSurfacesSeparableGaussian::ConvolveAxis).
  const double edgeSigma = EffectiveEdgeSigma();
  const auto   asFloats = [](const std::vector<double> & taps) { return std::vector<float>(taps.begin(), taps.end()); };
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    const double spacing = m_Input->GetSpacing()[axis];
    m_SmoothingTaps[axis] = asFloats(Gaussian::AxisKernel(edgeSigma, spacing, false));
    m_DerivativeTaps[axis] = asFloats(Gaussian::AxisKernel(edgeSigma, spacing, true));
    m_IntensityTaps[axis] =
      m_IntensitySigma > 0.0 ? asFloats(Gaussian::AxisKernel(m_IntensitySigma, spacing, false)) : std::vector<float>{};
  }
  // The same sigma tests the edge filter's own G_sigma * I (the tool's 2D pipeline): the same values, one chain.
  m_TestEdgeSmoothing = m_IntensitySigma > 0.0 && m_IntensitySigma == edgeSigma;
  m_Stencil.emplace(static_cast<const GeometryType *>(m_Input.GetPointer()));
  m_Tiles.clear();
  m_Tiles.resize(tiles);
  m_TileOnce = std::make_unique<std::once_flag[]>(tiles);
  m_ComputedTiles = 0;

  // The normalisation: the maxima over the tiles that meet the window, as the whole-image filters take them over
  // every voxel. The tiles are kept: the model usually starts inside the window.
  RegionType window = m_NormalizationRegion;
  if (window.GetNumberOfPixels() == 0)
  {
    window = region;
  }
  if (!window.Crop(region))
  {
    itkExceptionMacro("the normalisation region " << window << " lies outside the image " << region);
  }
  std::vector<std::size_t> windowTiles;
  Index                    first{}, last{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    first[axis] = (window.GetIndex(axis) - region.GetIndex(axis)) / static_cast<std::int64_t>(m_TileEdge);
    last[axis] = (window.GetIndex(axis) - region.GetIndex(axis) + static_cast<std::int64_t>(window.GetSize(axis)) - 1) /
                 static_cast<std::int64_t>(m_TileEdge);
  }
  SimplicialGridDetail::ForEachIndexInBox<ImageDimension>(
    first, last, [&](const Index & tile) { windowTiles.push_back(TileNumber(tile)); });
  const bool          onThreads = windowTiles.size() > 1;
  std::vector<double> largest(windowTiles.size(), 0.0);
  // The first pass's fields serve the second unless the window is large (then they are computed again).
  const std::size_t ringBytes =
    2 * sizeof(float) * static_cast<std::size_t>(std::pow(m_TileEdge + 2.0, ImageDimension));
  const bool              keep = windowTiles.size() * ringBytes <= (std::size_t{ 256 } << 20);
  std::vector<EdgeFields> fields(keep ? windowTiles.size() : 0);
  TSurfacesDetail::ForEachIndex(windowTiles.size(), onThreads, [&](std::size_t i) {
    thread_local EdgeFields scratch;
    EdgeFields &            computed = keep ? fields[i] : scratch;
    RingFields(windowTiles[i], computed);
    largest[i] = LargestOver(computed.Squared, TileBox(windowTiles[i]));
  });
  const double largestSquared = largest.empty() ? 0.0 : *std::max_element(largest.begin(), largest.end());
  m_LargestGradientMagnitude = std::sqrt(largestSquared);
  m_PotentialScale = largestSquared > 0.0 ? 1.0 / largestSquared : 0.0;
  std::fill(largest.begin(), largest.end(), 0.0);
  TSurfacesDetail::ForEachIndex(windowTiles.size(), onThreads, [&](std::size_t i) {
    thread_local EdgeFields scratch;
    if (!keep)
    {
      RingFields(windowTiles[i], scratch);
    }
    m_Tiles[windowTiles[i]] = ComputeTile(windowTiles[i], keep ? fields[i] : scratch, false, largest[i]);
    if (keep)
    {
      fields[i] = EdgeFields{};
    }
  });
  m_LargestPotentialGradient = std::sqrt(largest.empty() ? 0.0 : *std::max_element(largest.begin(), largest.end()));
  // ScaleForce of the edge filter: a zero field is left as it is.
  m_ScaleForce = m_LargestPotentialGradient > 0.0;
  m_ForceScale = static_cast<float>(-(m_NormalizeForce ? 1.0 / m_LargestPotentialGradient : 1.0));
  for (const std::size_t tile : windowTiles)
  {
    ScaleForce(*m_Tiles[tile]);
    std::call_once(m_TileOnce[tile], [] {});
  }
  m_ComputedTiles = windowTiles.size();
  m_InitializedStamp = stamp;
}

template <typename TInputImage>
void
TSurfaceOnDemandForces<TInputImage>::ScaleForce(Tile & tile) const
{
  if (!m_ScaleForce)
  {
    return;
  }
  const std::size_t count = tile.Extent.Count();
  for (std::size_t i = 0; i < count; ++i)
  {
    tile.EdgeForce[i] *= m_ForceScale;
  }
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::TileBox(std::size_t tile) const -> Box
{
  Box box;
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    const auto along = static_cast<std::size_t>(m_TilesAlong[axis]);
    const auto position = static_cast<std::int64_t>(tile % along);
    tile /= along;
    box.Lower[axis] = position * static_cast<std::int64_t>(m_TileEdge);
    box.Upper[axis] = std::min(box.Lower[axis] + static_cast<std::int64_t>(m_TileEdge), m_ImageSize[axis]) - 1;
  }
  return box;
}

template <typename TInputImage>
std::size_t
TSurfaceOnDemandForces<TInputImage>::TileNumber(const Index & tile) const
{
  std::size_t number = 0;
  for (unsigned int axis = ImageDimension; axis-- > 0;)
  {
    number = number * static_cast<std::size_t>(m_TilesAlong[axis]) + static_cast<std::size_t>(tile[axis]);
  }
  return number;
}

template <typename TInputImage>
std::size_t
TSurfaceOnDemandForces<TInputImage>::TileOf(const Index & voxel) const
{
  Index tile{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    tile[axis] = voxel[axis] / static_cast<std::int64_t>(m_TileEdge);
  }
  return TileNumber(tile);
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::Grown(const Box & box, const std::array<std::int64_t, ImageDimension> & by) const
  -> Box
{
  Box grown;
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    grown.Lower[axis] = std::max<std::int64_t>(box.Lower[axis] - by[axis], 0);
    grown.Upper[axis] = std::min<std::int64_t>(box.Upper[axis] + by[axis], m_ImageSize[axis] - 1);
  }
  return grown;
}

template <typename TInputImage>
void
TSurfaceOnDemandForces<TInputImage>::IntensityOver(const Box & box, Field & field) const
{
  field.Extent = box;
  field.Values.resize(box.Count());
  const auto * pixels = m_Input->GetBufferPointer();
  std::size_t  at = 0;
  // Lines along axis 0, copied from the image's buffer (axis 0 fastest there too).
  Index lineStarts = box.Upper;
  lineStarts[0] = box.Lower[0];
  SimplicialGridDetail::ForEachIndexInBox<ImageDimension>(box.Lower, lineStarts, [&](const Index & line) {
    std::size_t start = 0;
    for (unsigned int axis = ImageDimension; axis-- > 0;)
    {
      start = start * static_cast<std::size_t>(m_ImageSize[axis]) + static_cast<std::size_t>(line[axis]);
    }
    for (std::size_t x = 0; x < box.Length(0); ++x)
    {
      field.Values[at++] = static_cast<float>(pixels[start + x]);
    }
  });
}

template <typename TInputImage>
void
TSurfaceOnDemandForces<TInputImage>::Convolve(const Field &              in,
                                              unsigned int               axis,
                                              const std::vector<float> & taps,
                                              const Box &                target,
                                              Field &                    out) const
{
  Box extent = in.Extent;
  extent.Lower[axis] = target.Lower[axis];
  extent.Upper[axis] = target.Upper[axis];
  out.Extent = extent;
  out.Values.resize(extent.Count());
  // The buffer as [outer][axis][inner], as in ConvolveAlongAxis; every output voxel sums its taps in the same
  // order from 0, with the image's (not the box's) border voxel repeated.
  std::size_t inner = 1, outer = 1;
  for (unsigned int a = 0; a < ImageDimension; ++a)
  {
    if (a < axis)
    {
      inner *= extent.Length(a);
    }
    else if (a > axis)
    {
      outer *= extent.Length(a);
    }
  }
  const auto         inLength = in.Extent.Length(axis);
  const auto         outLength = extent.Length(axis);
  const std::int64_t radius = static_cast<std::int64_t>(taps.size() / 2);
  const std::int64_t last = m_ImageSize[axis] - 1;
  const float *      source = in.Values.data();
  float *            target_ = out.Values.data();
  if (axis == 0)
  {
    // Runs of one voxel: whole lines, each copied with the image's border voxel repeated where the line reaches
    // the border, as ConvolveAlongAxis filters axis 0 (the same sums in the same order, and vectorisable).
    std::vector<float> padded(outLength + 2 * static_cast<std::size_t>(radius));
    for (std::size_t line = 0; line < outer; ++line)
    {
      const float * from = source + line * inLength;
      for (std::size_t p = 0; p < padded.size(); ++p)
      {
        const std::int64_t i = extent.Lower[0] - radius + static_cast<std::int64_t>(p);
        padded[p] = from[std::min(std::max(i, std::int64_t{ 0 }), last) - in.Extent.Lower[0]];
      }
      float * destination = target_ + line * outLength;
      std::fill(destination, destination + outLength, 0.0f);
      for (std::int64_t x = -radius; x <= radius; ++x)
      {
        const float * shifted = padded.data() + radius - x;
        const float   weight = taps[static_cast<std::size_t>(x + radius)];
        for (std::size_t i = 0; i < outLength; ++i)
        {
          destination[i] += weight * shifted[i];
        }
      }
    }
    return;
  }
  for (std::size_t block = 0; block < outer; ++block)
  {
    for (std::size_t o = 0; o < outLength; ++o)
    {
      const std::int64_t i = extent.Lower[axis] + static_cast<std::int64_t>(o);
      float *            destination = target_ + (block * outLength + o) * inner;
      std::fill(destination, destination + inner, 0.0f);
      for (std::int64_t x = -radius; x <= radius; ++x)
      {
        const std::int64_t at = std::min(std::max(i - x, std::int64_t{ 0 }), last) - in.Extent.Lower[axis];
        const float *      from = source + (block * inLength + static_cast<std::size_t>(at)) * inner;
        const float        weight = taps[static_cast<std::size_t>(x + radius)];
        for (std::size_t j = 0; j < inner; ++j)
        {
          destination[j] += weight * from[j];
        }
      }
    }
  }
}

template <typename TInputImage>
void
TSurfaceOnDemandForces<TInputImage>::SquaredGradient(const Box & target, EdgeFields & fields) const
{
  // The passes of TSurfaceEdgePotentialImageFilter::SquaredGradientMagnitude: the derivative along axis a from the
  // smoothing along the axes below it, then G_sigma along the axes above; each pass narrows one axis of the box to
  // the target's, so the first box is the target grown by the kernels' radii.
  std::array<std::int64_t, ImageDimension> radius{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    radius[axis] = static_cast<std::int64_t>(m_SmoothingTaps[axis].size() / 2);
  }
  // Work buffers kept by each thread from tile to tile: a tile's passes then allocate nothing.
  thread_local Field below, along, spare;
  IntensityOver(Grown(target, radius), below);
  Field & squared = fields.Squared;
  squared.Extent = target;
  squared.Values.resize(target.Count());
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    Convolve(below, axis, m_DerivativeTaps[axis], target, along);
    for (unsigned int above = axis + 1; above < ImageDimension; ++above)
    {
      Convolve(along, above, m_SmoothingTaps[above], target, spare);
      std::swap(along, spare);
    }
    for (std::size_t i = 0; i < squared.Values.size(); ++i)
    {
      squared.Values[i] = (axis == 0 ? 0.0f : squared.Values[i]) + along.Values[i] * along.Values[i];
    }
    Convolve(below, axis, m_SmoothingTaps[axis], target, spare);
    std::swap(below, spare);
  }
  std::swap(fields.Smoothed, below);
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::TestedIntensity(const Box & box, const Field & edgeSmoothed) const -> const Field &
{
  if (m_TestEdgeSmoothing)
  {
    return edgeSmoothed;
  }
  thread_local Field tested, spare;
  if (m_IntensitySigma > 0.0)
  {
    // TSurfacesSeparableGaussian::Smooth: one pass per axis, in axis order.
    std::array<std::int64_t, ImageDimension> radius{};
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      radius[axis] = static_cast<std::int64_t>(m_IntensityTaps[axis].size() / 2);
    }
    IntensityOver(Grown(box, radius), tested);
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      Convolve(tested, axis, m_IntensityTaps[axis], box, spare);
      std::swap(tested, spare);
    }
    return tested;
  }
  IntensityOver(box, tested);
  return tested;
}

template <typename TInputImage>
void
TSurfaceOnDemandForces<TInputImage>::RingFields(std::size_t tile, EdgeFields & fields) const
{
  // P is needed over the tile and one voxel around it, for the central differences.
  std::array<std::int64_t, ImageDimension> one;
  one.fill(1);
  SquaredGradient(Grown(TileBox(tile), one), fields);
}

template <typename TInputImage>
double
TSurfaceOnDemandForces<TInputImage>::LargestOver(const Field & field, const Box & box) const
{
  double largest = 0.0;
  SimplicialGridDetail::ForEachIndexInBox<ImageDimension>(box.Lower, box.Upper, [&](const Index & voxel) {
    largest = std::max(largest, static_cast<double>(field.Values[field.Extent.Offset(voxel)]));
  });
  return largest;
}

template <typename TInputImage>
double
TSurfaceOnDemandForces<TInputImage>::SpeedOf(float intensity) const
{
  // TSurfaceInflationSpeedImageFilter::SignedMargin, and its step.
  const double value = static_cast<double>(intensity);
  const double margin = m_IntensityModel == IntensityModel::Threshold
                          ? value - m_Threshold
                          : m_K * m_StandardDeviation - std::abs(value - m_Mean);
  return SpeedFilterType::SpeedOfMargin(margin, m_SmoothWidth);
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::ComputeTile(std::size_t  tile,
                                                 EdgeFields & fields,
                                                 bool         scaled,
                                                 double &     largest) const -> std::unique_ptr<Tile>
{
  auto   result = std::make_unique<Tile>();
  Tile & forces = *result;
  forces.Extent = TileBox(tile);
  const Box &   box = forces.Extent;
  const Box     ring = fields.Squared.Extent;
  const Field & smoothed = fields.Smoothed;
  Field &       potential = fields.Squared;
  for (float & value : potential.Values)
  {
    value = static_cast<float>(-m_PotentialScale * value);
  }
  // The tested intensity over the tile (the edge smoothing covers the ring; the test reads the tile).
  const Field                            tested = TestedIntensity(m_TestEdgeSmoothing ? ring : box, smoothed);
  const auto &                           spacing = m_Input->GetSpacing();
  const auto &                           direction = m_Input->GetDirection();
  typename InputImageType::DirectionType identity;
  identity.SetIdentity();
  const bool        turned = direction != identity;
  const std::size_t count = box.Count();
  forces.Speed.reset(new float[count]);
  forces.Potential.reset(new float[count]);
  forces.EdgeForce.reset(new ForcePixelType[count]);
  largest = 0.0;
  // The ring's strides: a voxel's neighbours along each axis, or the voxel itself at the image's border.
  std::array<std::size_t, ImageDimension> stride{};
  stride[0] = 1;
  for (unsigned int axis = 1; axis < ImageDimension; ++axis)
  {
    stride[axis] = stride[axis - 1] * ring.Length(axis - 1);
  }
  const float * P = potential.Values.data();
  std::size_t   i = 0;
  // Line by line along axis 0; the voxels of a line are contiguous in the ring, the tested field and the tile.
  Index lineStarts = box.Upper;
  lineStarts[0] = box.Lower[0];
  SimplicialGridDetail::ForEachIndexInBox<ImageDimension>(box.Lower, lineStarts, [&](const Index & voxel) {
    const std::size_t lineInRing = ring.Offset(voxel);
    const std::size_t lineInTested = tested.Extent.Offset(voxel);
    for (std::int64_t x = box.Lower[0]; x <= box.Upper[0]; ++x, ++i)
    {
      const std::size_t at = lineInRing + static_cast<std::size_t>(x - box.Lower[0]);
      forces.Potential[i] = P[at];
      forces.Speed[i] =
        static_cast<float>(SpeedOf(tested.Values[lineInTested + static_cast<std::size_t>(x - box.Lower[0])]));
      // TSurfaceEdgePotentialImageFilter::PotentialGradient: central differences, the image's border voxel
      // repeated.
      std::array<double, ImageDimension> alongAxes{};
      for (unsigned int axis = 0; axis < ImageDimension; ++axis)
      {
        const std::int64_t position = axis == 0 ? x : voxel[axis];
        const std::size_t  below = position > 0 ? at - stride[axis] : at;
        const std::size_t  above = position + 1 < m_ImageSize[axis] ? at + stride[axis] : at;
        alongAxes[axis] = (P[above] - P[below]) / (2.0 * spacing[axis]);
      }
      largest = std::max(largest, EdgeFilterType::PhysicalGradient(alongAxes, direction, turned, forces.EdgeForce[i]));
    }
  });
  if (scaled)
  {
    ScaleForce(forces);
  }
  return result;
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::TileAt(std::size_t tile) const -> const Tile &
{
  std::call_once(m_TileOnce[tile], [this, tile] {
    thread_local EdgeFields fields;
    RingFields(tile, fields);
    double unused = 0.0;
    m_Tiles[tile] = ComputeTile(tile, fields, true, unused);
    ++m_ComputedTiles;
  });
  return *m_Tiles[tile];
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::Voxel(const Index & voxel) const -> std::pair<const Tile *, std::size_t>
{
  const Tile & tile = TileAt(TileOf(voxel));
  return { &tile, tile.Extent.Offset(voxel) };
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::SampleAt(const PointType & point, bool potential, bool edgeForce) const -> Sample
{
  Sample                                 sample;
  TSurfacesLinearStencil<ImageDimension> stencil = *m_Stencil;
  if (!stencil.Locate(point))
  {
    return sample;
  }
  sample.Inside = true;
  using Stencil = TSurfacesLinearStencil<ImageDimension>;
  std::array<std::pair<const Tile *, std::size_t>, Stencil::Corners> corners;
  // Most stencils lie within one tile: one lookup then serves every corner.
  const auto lowest = stencil.CornerIndex(0);
  const auto highest = stencil.CornerIndex(Stencil::Corners - 1);
  Index      low{}, high{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    low[axis] = static_cast<std::int64_t>(lowest[axis]);
    high[axis] = static_cast<std::int64_t>(highest[axis]);
  }
  const std::size_t tileOfLowest = TileOf(low);
  if (tileOfLowest == TileOf(high))
  {
    const Tile &                            tile = TileAt(tileOfLowest);
    const std::size_t                       base = tile.Extent.Offset(low);
    std::size_t                             stride = 1;
    std::array<std::size_t, ImageDimension> step{};
    for (unsigned int axis = 0; axis < ImageDimension; ++axis)
    {
      step[axis] = high[axis] > low[axis] ? stride : 0;
      stride *= tile.Extent.Length(axis);
    }
    for (unsigned int corner = 0; corner < Stencil::Corners; ++corner)
    {
      std::size_t offset = base;
      for (unsigned int axis = 0; axis < ImageDimension; ++axis)
      {
        offset += ((corner >> axis) & 1u) ? step[axis] : 0;
      }
      corners[corner] = { &tile, offset };
    }
  }
  else
  {
    for (unsigned int corner = 0; corner < Stencil::Corners; ++corner)
    {
      const auto at = stencil.CornerIndex(corner);
      Index      voxel{};
      for (unsigned int axis = 0; axis < ImageDimension; ++axis)
      {
        voxel[axis] = static_cast<std::int64_t>(at[axis]);
      }
      corners[corner] = Voxel(voxel);
    }
  }
  // The sums of TSurfacesLinearStencil::Scalar and Vector, corner by corner in the same order.
  double speed = 0.0, potentialSum = 0.0;
  sample.EdgeForce.Fill(0.0);
  for (unsigned int corner = 0; corner < Stencil::Corners; ++corner)
  {
    const auto [tile, offset] = corners[corner];
    const double weight = stencil.Weight(corner);
    speed += weight * static_cast<double>(tile->Speed[offset]);
    if (potential)
    {
      potentialSum += weight * static_cast<double>(tile->Potential[offset]);
    }
    if (edgeForce)
    {
      for (unsigned int axis = 0; axis < ImageDimension; ++axis)
      {
        sample.EdgeForce[axis] += weight * static_cast<double>(tile->EdgeForce[offset][axis]);
      }
    }
  }
  sample.Speed = speed;
  sample.Potential = potentialSum;
  return sample;
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::VoxelAtIndex(const typename InputImageType::IndexType & index) const
  -> std::pair<const Tile *, std::size_t>
{
  Index voxel{};
  for (unsigned int axis = 0; axis < ImageDimension; ++axis)
  {
    voxel[axis] = index[axis] - m_Input->GetLargestPossibleRegion().GetIndex(axis);
  }
  return Voxel(voxel);
}

template <typename TInputImage>
float
TSurfaceOnDemandForces<TInputImage>::SpeedAtIndex(const typename InputImageType::IndexType & index) const
{
  const auto [tile, offset] = VoxelAtIndex(index);
  return tile->Speed[offset];
}

template <typename TInputImage>
float
TSurfaceOnDemandForces<TInputImage>::PotentialAtIndex(const typename InputImageType::IndexType & index) const
{
  const auto [tile, offset] = VoxelAtIndex(index);
  return tile->Potential[offset];
}

template <typename TInputImage>
auto
TSurfaceOnDemandForces<TInputImage>::EdgeForceAtIndex(const typename InputImageType::IndexType & index) const
  -> ForcePixelType
{
  const auto [tile, offset] = VoxelAtIndex(index);
  return tile->EdgeForce[offset];
}

template <typename TInputImage>
std::size_t
TSurfaceOnDemandForces<TInputImage>::GetComputedBytes() const
{
  std::size_t bytes = 0;
  for (const auto & tile : m_Tiles)
  {
    if (tile)
    {
      bytes += tile->Extent.Count() * (2 * sizeof(float) + sizeof(ForcePixelType));
    }
  }
  return bytes;
}

template <typename TInputImage>
void
TSurfaceOnDemandForces<TInputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Input: " << m_Input.GetPointer() << std::endl;
  os << indent << "EdgeSigma: " << m_EdgeSigma << std::endl;
  os << indent << "NormalizeForce: " << (m_NormalizeForce ? "On" : "Off") << std::endl;
  os << indent << "IntensitySigma: " << m_IntensitySigma << std::endl;
  os << indent << "IntensityModel: " << m_IntensityModel << std::endl;
  os << indent << "Mean: " << m_Mean << std::endl;
  os << indent << "StandardDeviation: " << m_StandardDeviation << std::endl;
  os << indent << "K: " << m_K << std::endl;
  os << indent << "Threshold: " << m_Threshold << std::endl;
  os << indent << "SmoothWidth: " << m_SmoothWidth << std::endl;
  os << indent << "TileSize: " << m_TileSize << " (in use: " << m_TileEdge << ")" << std::endl;
  os << indent << "NormalizationRegion: " << m_NormalizationRegion << std::endl;
  os << indent << "LargestGradientMagnitude: " << m_LargestGradientMagnitude << std::endl;
  os << indent << "LargestPotentialGradient: " << m_LargestPotentialGradient << std::endl;
  os << indent << "Tiles: " << m_Tiles.size() << ", computed: " << m_ComputedTiles.load() << std::endl;
}

} // end namespace itk

#endif
