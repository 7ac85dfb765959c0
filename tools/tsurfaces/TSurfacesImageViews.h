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
#ifndef TSurfacesImageViews_h
#define TSurfacesImageViews_h

// What the tool's commands (`segment`, `cells`) share about their input image: reading it with its checks, the
// seed points inside it, and the overlay picture of a label image over it.

#include "TSurfacesInputValidation.h"
#include "TSurfacesIsolatedReading.h"
#include "TSurfacesJson.h"
#include "TSurfacesOutputs.h"
#include "TSurfacesPendingFiles.h"
#include "TSurfacesProgram.h"

#include "itkContinuousIndex.h"
#include "itkImageRegionConstIterator.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tsurfaces
{

/** Refuses an image path that names a named pipe, a socket or a device: ITK's readers open a file more than once
 * (the header, then the pixels), so a pipe blocked the tool until a writer came, and what a writer sent the first
 * reading took. A directory (a DICOM series) and a missing file are left to the readers' own messages. */
inline void
RefuseSpecialImageFile(const std::string & path)
{
  const std::string kind = SpecialFileKind(path);
  if (!kind.empty())
  {
    throw std::runtime_error("cannot read " + path + ": it is a " + kind +
                             ", not an image file (ITK's readers open a file more than once)");
  }
}

/** The shape of the image at `path` (a file, or a directory's DICOM series `series`) from its header, once the file has
 * passed the checks of TSurfacesInputValidation.h (damage some of ITK 5.2's readers answer with abort() or a crash;
 * issue 20) and its pixels would fit in memory. ITK reads the header in a child process (TSurfacesIsolatedReading.h).
 */
inline ImageShape
CheckedImageShape(const std::string & path, const std::string & series = {})
{
  return ReadWithLibraryMessagesCaptured(path, [&path, &series] {
    RefuseSpecialImageFile(path);
    if (!IsSeriesDirectory(path))
    {
      ValidateImageFile(path); // a series' files are checked as ITK reads them
    }
    const ImageShape shape = ImageShapeInChildProcess(path, series);
    CheckImageFitsInMemory(shape.pixels, path);
    return shape;
  });
}

/** A mask image (seed mask, forbidden zones) as it is, after the checks of CheckedImageShape(). */
template <typename TImage>
typename TImage::Pointer
ReadMaskImage(const std::string & path)
{
  CheckedImageShape(path);
  return ReadWithLibraryMessagesCaptured(path, [&path] { return ReadImageInChildProcess<TImage>(path); });
}

/** Reads an image (a file already validated, or a directory's DICOM series `series`; ITK reads it in a child
 * process) and refuses one with an axis of
 * fewer than 2 pixels, NaN or infinite pixels, or one value everywhere. */
template <typename TImage>
typename TImage::Pointer
ReadCheckedImage(const std::string & path, const std::string & series = {})
{
  const typename TImage::Pointer image =
    ReadWithLibraryMessagesCaptured(path, [&path, &series] { return ReadImageInChildProcess<TImage>(path, series); });
  const auto size = image->GetLargestPossibleRegion().GetSize();
  for (unsigned int axis = 0; axis < TImage::ImageDimension; ++axis)
  {
    if (size[axis] < 2)
    {
      throw std::runtime_error("the image " + path + " is empty or too small (" + std::to_string(size[axis]) +
                               " pixels along axis " + std::to_string(axis) + ")");
    }
  }
  const auto *      pixels = image->GetBufferPointer();
  const std::size_t count = image->GetBufferedRegion().GetNumberOfPixels();
  using PixelType = typename TImage::PixelType;
  if constexpr (std::numeric_limits<PixelType>::is_integer)
  {
    // Integers are finite, and the first pixel unlike the first disproves an empty image: the scan ends there (a
    // 1024^3 byte volume's full scan took 0.9 s on one thread).
    const PixelType first = pixels[0];
    if (std::all_of(pixels, pixels + count, [first](PixelType value) { return value == first; }))
    {
      throw std::runtime_error("the image " + path + " is empty: every pixel is " +
                               JsonNumber(static_cast<double>(first)));
    }
    return image;
  }
  // Ranges of the buffer on the worker team, each with its own extremes (a 512^3 volume's scan took 0.15 s with an
  // image iterator on one thread).
  std::vector<double> lowestOf(itk::TSurfacesDetail::RangesPerPass, std::numeric_limits<double>::infinity());
  std::vector<double> highestOf(itk::TSurfacesDetail::RangesPerPass, -std::numeric_limits<double>::infinity());
  std::vector<char>   finite(itk::TSurfacesDetail::RangesPerPass, 1);
  itk::TSurfacesDetail::ForEachRange(count,
                                     count >= itk::TSurfacesDetail::MinimumVoxelsForThreads,
                                     [&](std::size_t range, std::size_t first, std::size_t end) {
                                       double least = lowestOf[range], most = highestOf[range];
                                       bool   allFinite = true;
                                       for (std::size_t i = first; i < end; ++i)
                                       {
                                         const double value = static_cast<double>(pixels[i]);
                                         allFinite = allFinite && std::isfinite(value);
                                         least = std::min(least, value);
                                         most = std::max(most, value);
                                       }
                                       lowestOf[range] = least;
                                       highestOf[range] = most;
                                       finite[range] = allFinite ? 1 : 0;
                                     });
  if (std::find(finite.begin(), finite.end(), 0) != finite.end())
  {
    throw std::runtime_error("the image " + path + " has NaN or infinite pixels");
  }
  const double lowest = *std::min_element(lowestOf.begin(), lowestOf.end());
  const double highest = *std::max_element(highestOf.begin(), highestOf.end());
  if (lowest == highest)
  {
    throw std::runtime_error("the image " + path + " is empty: every pixel is " + JsonNumber(lowest));
  }
  return image;
}

/** The seed points (or other points, named by `what`) as physical points of the image's dimension: a usage error for a
 * point with the wrong number of coordinates, a failure for one outside the image's extent (named after `path`). */
template <typename TImage>
std::vector<itk::Point<double, TImage::ImageDimension>>
SeedPointsInImage(const TImage *                           image,
                  const std::vector<std::vector<double>> & seeds,
                  const std::string &                      path,
                  const std::string &                      what = "seed")
{
  constexpr unsigned int             D = TImage::ImageDimension;
  std::vector<itk::Point<double, D>> points;
  const auto                         region = image->GetLargestPossibleRegion();
  for (const auto & coordinates : seeds)
  {
    if (coordinates.size() != D)
    {
      throw UsageError("a " + what + " has " + std::to_string(coordinates.size()) + " coordinates; the image is " +
                       std::to_string(D) + "D");
    }
    itk::Point<double, D> point;
    std::copy(coordinates.begin(), coordinates.end(), point.Begin());
    itk::ContinuousIndex<double, D> index;
    image->TransformPhysicalPointToContinuousIndex(point, index);
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      if (!(index[axis] >= region.GetIndex(axis) && index[axis] <= region.GetIndex(axis) + region.GetSize(axis) - 1.0))
      {
        std::ostringstream message;
        message << "the " << what << " " << JsonNumberList(point.Begin(), point.End())
                << " lies outside the image (physical extent of " << path << ")";
        throw std::runtime_error(message.str());
      }
    }
    points.push_back(point);
  }
  return points;
}

/** Gives the speed filter the intensity model of the command line: the threshold, the mean and standard deviation
 * estimated from `seedRegion()` (a function, called only then), or the given ones. */
template <typename TSpeedFilter, typename TOptions, typename TImage, typename TSeedRegion>
void
SetIntensityModel(TSpeedFilter & speed, const TOptions & options, const TImage * image, TSeedRegion && seedRegion)
{
  if (options.threshold)
  {
    speed.SetIntensityModel(TSpeedFilter::IntensityModel::Threshold);
    speed.SetThreshold(*options.threshold);
  }
  else if (options.estimateStatistics)
  {
    speed.EstimateStatisticsFrom(image, seedRegion());
  }
  else
  {
    speed.SetMean(*options.mean);
    speed.SetStandardDeviation(*options.stddev);
  }
}

/** The grey range of a picture: the image's 1st and 99th percentiles. */
template <typename TImage>
std::pair<double, double>
DisplayRange(const TImage * image)
{
  std::vector<float> values(image->GetBufferPointer(),
                            image->GetBufferPointer() + image->GetBufferedRegion().GetNumberOfPixels());
  std::nth_element(values.begin(), values.begin() + values.size() / 100, values.end());
  const double low = values[values.size() / 100];
  std::nth_element(values.begin(), values.begin() + values.size() * 99 / 100, values.end());
  const double high = values[values.size() * 99 / 100];
  return { low, high > low ? high : low + 1.0 };
}

/** The smallest side, in pixels, of the overlay pictures: small images are enlarged by a whole factor to reach it, so
 * that a person can judge the contours. */
constexpr unsigned int OverlayMinimumSide = 512;

/** Black pixels between the panels of a 3D overlay. */
constexpr unsigned int PanelGap = 4;

/** One panel of an overlay: two axes of the image, sampled at `pixel` physical units a picture pixel. */
template <typename TImage>
class OverlayPanel
{
public:
  using IndexType = typename TImage::IndexType;

  OverlayPanel(const TImage * image, const std::array<unsigned int, 2> & axes, const IndexType & centre, double pixel)
      : m_Axes(axes), m_Centre(centre), m_Size(image->GetLargestPossibleRegion().GetSize()),
        m_Spacing(image->GetSpacing()), m_Pixel(pixel)
  {}

  unsigned int
  Width() const
  {
    return Extent(0);
  }
  unsigned int
  Height() const
  {
    return Extent(1);
  }
  const std::array<unsigned int, 2> &
  Axes() const
  {
    return m_Axes;
  }
  /** Whether the picture pixel (x, y) of the panel lies on the image. */
  bool
  Inside(long x, long y) const
  {
    return x >= 0 && y >= 0 && x < static_cast<long>(Width()) && y < static_cast<long>(Height());
  }
  /** The voxel the picture pixel (x, y) shows. */
  IndexType
  Voxel(long x, long y) const
  {
    IndexType index = m_Centre;
    index[m_Axes[0]] = VoxelAlong(0, x);
    index[m_Axes[1]] = VoxelAlong(1, y);
    return index;
  }

private:
  unsigned int
  Extent(unsigned int which) const
  {
    const unsigned int axis = m_Axes[which];
    return static_cast<unsigned int>(std::ceil(m_Size[axis] * m_Spacing[axis] / m_Pixel - 1e-9));
  }
  long
  VoxelAlong(unsigned int which, long position) const
  {
    const unsigned int axis = m_Axes[which];
    return std::min<long>(m_Size[axis] - 1, static_cast<long>(position * m_Pixel / m_Spacing[axis]));
  }

  std::array<unsigned int, 2>  m_Axes;
  IndexType                    m_Centre;
  typename TImage::SizeType    m_Size;
  typename TImage::SpacingType m_Spacing;
  double                       m_Pixel;
};

/** Whether the labelled picture pixel (x, y) of a panel lies within `width` pixels of a pixel showing another label,
 * or of the panel's edge: the boundary lines, drawn inside the labelled region. */
template <typename TImage, typename TLabelImage>
bool
IsLabelBoundary(const TLabelImage * labels, const OverlayPanel<TImage> & panel, long x, long y, long width)
{
  const auto label = labels->GetPixel(panel.Voxel(x, y));
  for (const auto & step : { std::array<long, 2>{ -1, 0 }, { 1, 0 }, { 0, -1 }, { 0, 1 } })
  {
    for (long distance = 1; distance <= width; ++distance)
    {
      const long u = x + step[0] * distance, v = y + step[1] * distance;
      if (!panel.Inside(u, v) || labels->GetPixel(panel.Voxel(u, v)) != label)
      {
        return true;
      }
    }
  }
  return false;
}

/** A picture of `labels` over `image`: 2D, the whole image; 3D, the three orthogonal planes through `centre`,
 * side by side. Pixels are resampled to square physical size (the smallest spacing, divided by a whole factor until
 * the picture's larger side reaches OverlayMinimumSide), grey values mapped between the 1st and 99th percentiles,
 * label boundaries drawn in yellow and labelled voxels tinted with `tints[(label - 1) % size]`;
 * `unlabelled(point, grey, colour)` may colour the other voxels (it gets their physical point). The boundary of
 * `outline`'s non-zero voxels (same grid; optional: the cells' blend) is drawn in magenta under the labels'.
 * Orientation: a 2D image as it is stored (row 0 at the top, as image viewers show it); in 3D the first panel (axes
 * 0 and 1, axial for LPS) likewise, the two with axis 2 (coronal and sagittal) with it upwards. */
template <typename TImage, typename TLabelImage, typename TUnlabelled>
RGBImage::Pointer
DrawOverlay(const TImage *                                    image,
            const TLabelImage *                               labels,
            const typename TImage::IndexType &                centre,
            const std::vector<std::array<unsigned char, 3>> & tints,
            TUnlabelled &&                                    unlabelled,
            const TLabelImage *                               outline = nullptr)
{
  constexpr unsigned int D = TImage::ImageDimension;
  const auto             range = DisplayRange(image);
  // Each panel shows two axes (u, v) of the volume at the centre's index on the third.
  std::vector<std::array<unsigned int, 2>> panelAxes;
  if (D == 2)
  {
    panelAxes.push_back({ 0, 1 });
  }
  else
  {
    panelAxes = { { 0, 1 }, { 0, 2 }, { 1, 2 } };
  }
  const auto spacing = image->GetSpacing();
  // Square pixels of the smallest spacing, enlarged by a whole factor until the picture's larger side reaches
  // OverlayMinimumSide.
  const double nativePixel = *std::min_element(spacing.Begin(), spacing.End());
  auto         pictureSize = [&](double pixel) {
    std::array<unsigned int, 2> extent{ 0, 0 };
    for (const auto & axes : panelAxes)
    {
      const OverlayPanel<TImage> panel(image, axes, centre, pixel);
      extent[0] += panel.Width() + PanelGap;
      extent[1] = std::max(extent[1], panel.Height());
    }
    return extent;
  };
  unsigned int enlargement = 1;
  auto         extent = pictureSize(nativePixel);
  while (std::max(extent[0], extent[1]) < OverlayMinimumSide)
  {
    extent = pictureSize(nativePixel / ++enlargement);
  }
  const double pixel = nativePixel / enlargement;
  const long   lineWidth = enlargement >= 3 ? 2 : 1;
  auto         picture = RGBImage::New();
  picture->SetRegions(RGBImage::SizeType{ { extent[0], extent[1] } });
  picture->Allocate();
  RGBPixel black;
  black.Fill(0);
  picture->FillBuffer(black);
  unsigned int left = 0;
  for (const auto & axes : panelAxes)
  {
    const OverlayPanel<TImage> panel(image, axes, centre, pixel);
    for (long y = 0; y < static_cast<long>(panel.Height()); ++y)
    {
      for (long x = 0; x < static_cast<long>(panel.Width()); ++x)
      {
        const auto   index = panel.Voxel(x, y);
        const double grey =
          std::min(255.0, std::max(0.0, 255.0 * (image->GetPixel(index) - range.first) / (range.second - range.first)));
        RGBPixel colour;
        colour.Fill(static_cast<unsigned char>(grey));
        const unsigned char label = labels->GetPixel(index);
        if (label != 0 && IsLabelBoundary(labels, panel, x, y, lineWidth))
        {
          colour.Set(255, 220, 0);
        }
        else if (outline != nullptr && outline->GetPixel(index) != 0 &&
                 IsLabelBoundary(outline, panel, x, y, lineWidth))
        {
          colour.Set(255, 0, 255);
        }
        else if (label != 0)
        {
          const auto & tint = tints[(label - 1) % tints.size()];
          colour.Set(static_cast<unsigned char>(0.7 * grey + tint[0]),
                     static_cast<unsigned char>(0.7 * grey + tint[1]),
                     static_cast<unsigned char>(0.7 * grey + tint[2]));
        }
        else
        {
          itk::Point<double, D> point;
          image->TransformIndexToPhysicalPoint(index, point);
          unlabelled(point, grey, colour);
        }
        const long row = axes[1] == 2 ? static_cast<long>(panel.Height()) - 1 - y : y;
        picture->SetPixel({ { static_cast<long>(left) + x, row } }, colour);
      }
    }
    left += panel.Width() + PanelGap;
  }
  return picture;
}

} // namespace tsurfaces

#endif
