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
#ifndef TSurfacesCellsCommand_h
#define TSurfacesCellsCommand_h

// `tsurfaces cells INPUT -o CELLS.json [--overlay PICTURE.png] --seed ... <intensity model> [--max-cells N]`
// (../shared/DESIGN.md section 4, docs/superquadric-cells.md): fits a superquadric cell at each seed, grows and
// splits them up to N cells, and writes them as CELLS.json. Self-contained: its options, parsing, run and outputs are
// here; tsurfaces.cxx only dispatches to RunCellsCommand().

#include "TSurfacesCommandLine.h"
#include "TSurfacesImageViews.h"
#include "TSurfacesInputValidation.h"
#include "TSurfacesJson.h"
#include "TSurfacesOutputs.h"
#include "TSurfacesProgram.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfaceSuperquadricCellFittingImageFilter.h"
#include "itkVersion.h"

#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace tsurfaces
{

struct CellsOptions
{
  std::string                      input;
  std::string                      series;
  std::string                      output;
  std::string                      overlay;
  std::vector<std::vector<double>> seeds;
  double                           seedRadius{ 0.0 };
  std::optional<double>            mean, stddev, threshold;
  double                           k{ Parameters::Default(ParameterId::K) };
  bool                             estimateStatistics{ false };
  std::optional<double>            edgeSigma, intensitySigma;
  double                           edgeWeight{ 3.0 };
  double                           inflation{ 1.0 };
  double                           blendTightness{ 4.0 };
  unsigned int                     maxCells{ 16 };
  double                           neckRatio{ 2.5 };
  std::string                      cellStatistics{ "inherit" };
  unsigned int                     iterations{ 600 };
  unsigned int                     threads{ 0 };
  bool                             quiet{ false };
  double                           memoryLimit{ 0.0 };
};

inline std::string
CellsUsageText()
{
  return "usage: tsurfaces cells INPUT -o CELLS.json [--overlay PICTURE.png] --seed X,Y[,Z] (repeatable)\n"
         "         INPUT: an image file, or a DICOM series directory [--series UID (default: the most slices)]\n"
         "         --mean M --stddev S [--k K] | --estimate-statistics [--k K] | --threshold T   intensity model\n"
         "         [--max-cells N (16)] [--cell-neck-ratio R (2.5; 0 = off)] [--cell-statistics inherit|adapt]\n"
         "         [--seed-radius R (3 smallest spacings)]\n"
         "         [--edge-weight P (3)] [--inflation Q (1)]\n"
         "         [--edge-sigma S] [--intensity-sigma S] [--blend-tightness RHO (4)] [--iterations N (600)]\n"
         "         [--threads T] [--quiet] [--memory-limit SIZE (e.g. 2G; default: the memory available)]\n"
         "  A superquadric cell is fitted at each seed (physical LPS coordinates); cells whose skin protrudes\n"
         "  grow children, up to --max-cells cells. CELLS.json lists them in physical space with their parents\n"
         "  (docs/superquadric-cells.md). The overlay shows the blended cells on the image.\n";
}

/** The files `cells` writes, as (flag, path); empty paths are outputs not asked for. */
inline std::vector<std::pair<std::string, std::string>>
CellsOutputFiles(const CellsOptions & options)
{
  return { { "-o", options.output }, { "--overlay", options.overlay } };
}

/** Parses `cells INPUT ...`; throws UsageError for anything malformed or out of range, and an empty UsageError for
 * --help, -h or --version anywhere. */
inline CellsOptions
ParseCellsCommand(int argc, char * argv[])
{
  std::vector<std::string> arguments(argv + 1, argv + argc);
  CellsOptions             options;
  std::size_t              i = 1;
  auto                     value = [&arguments, &i](const std::string & flag) -> std::string {
    if (i + 1 >= arguments.size())
    {
      throw UsageError(flag + " needs a value");
    }
    return arguments[++i];
  };
  auto positive = [](const std::string & flag, double number) {
    if (!(number > 0.0))
    {
      throw UsageError(flag + " must be positive, got " + JsonNumber(number));
    }
    return number;
  };
  for (const std::string & argument : arguments)
  {
    if (argument == "--help" || argument == "-h" || argument == "--version")
    {
      throw UsageError("");
    }
  }
  for (; i < arguments.size(); ++i)
  {
    const std::string flag = arguments[i];
    if (flag == "-o" || flag == "--output")
      options.output = value(flag);
    else if (flag == "--series")
      options.series = value(flag);
    else if (flag == "--overlay")
      options.overlay = value(flag);
    else if (flag == "--seed")
      options.seeds.push_back(ParsePoint(value(flag)));
    else if (flag == "--seed-radius")
      options.seedRadius = positive(flag, ParseNumber(flag, value(flag)));
    else if (flag == "--mean")
      options.mean = ParseNumber(flag, value(flag));
    else if (flag == "--stddev")
      options.stddev = ParseNumber(flag, value(flag));
    else if (flag == "--k")
      options.k = ParseNumber(flag, value(flag));
    else if (flag == "--threshold")
      options.threshold = ParseNumber(flag, value(flag));
    else if (flag == "--estimate-statistics")
      options.estimateStatistics = true;
    else if (flag == "--edge-sigma")
      options.edgeSigma = positive(flag, ParseNumber(flag, value(flag)));
    else if (flag == "--intensity-sigma")
      options.intensitySigma = ParseNumber(flag, value(flag));
    else if (flag == "--edge-weight")
      options.edgeWeight = ParseNumber(flag, value(flag));
    else if (flag == "--inflation")
      options.inflation = ParseNumber(flag, value(flag));
    else if (flag == "--blend-tightness")
      options.blendTightness = positive(flag, ParseNumber(flag, value(flag)));
    else if (flag == "--max-cells")
      options.maxCells = ParseCount(flag, value(flag), 1, 1000);
    else if (flag == "--cell-neck-ratio")
      options.neckRatio = ParseNumber(flag, value(flag));
    else if (flag == "--cell-statistics")
      options.cellStatistics = value(flag);
    else if (flag == "--iterations")
      options.iterations = ParseCount(flag, value(flag), 1, 100000);
    else if (flag == "--threads")
      options.threads = ParseCount(flag, value(flag), 1, 1024);
    else if (flag == "--quiet" || flag == "-q")
      options.quiet = true;
    else if (flag == "--memory-limit")
      options.memoryLimit = ParseMemoryLimit(value(flag));
    else if (flag.rfind("-", 0) == 0)
      throw UsageError("unknown option '" + flag + "' of 'cells'");
    else if (options.input.empty())
      options.input = flag;
    else
      throw UsageError("unexpected argument '" + flag + "' (one INPUT only)");
  }
  if (options.input.empty())
  {
    throw UsageError("no INPUT image");
  }
  if (options.output.empty())
  {
    throw UsageError("no output: give -o CELLS.json");
  }
  CheckOutputsAreDistinct(CellsOutputFiles(options), options.input);
  if (!options.series.empty() && !IsSeriesDirectory(options.input))
  {
    throw UsageError("--series chooses a DICOM series in an INPUT directory; " + options.input + " is not a directory");
  }
  if (options.seeds.empty())
  {
    throw UsageError("no seed: give --seed X,Y[,Z] (one cell grows at each)");
  }
  CheckCellGrowthOptions(options.neckRatio, options.cellStatistics, options.threshold.has_value());
  if (options.seeds.size() > options.maxCells)
  {
    throw UsageError(std::to_string(options.seeds.size()) + " seeds but --max-cells " +
                     std::to_string(options.maxCells));
  }
  const int models =
    (options.threshold ? 1 : 0) + (options.estimateStatistics ? 1 : 0) + ((options.mean || options.stddev) ? 1 : 0);
  if (models != 1)
  {
    throw UsageError("give exactly one intensity model: --mean M --stddev S [--k K], --estimate-statistics, or "
                     "--threshold T");
  }
  if (options.mean.has_value() != options.stddev.has_value())
  {
    throw UsageError("--mean and --stddev go together");
  }
  RequireInRange(ParameterId::StandardDeviation, options.stddev);
  RequireInRange(ParameterId::K, options.k);
  RequireInRange(ParameterId::SmoothingSigma, options.intensitySigma);
  if (!(options.edgeWeight >= 0.0 && options.edgeWeight <= 10.0) ||
      !(options.inflation >= 0.0 && options.inflation <= 10.0))
  {
    throw UsageError("--edge-weight and --inflation must lie in [0, 10]");
  }
  return options;
}

/** Eigen values as a JSON array. */
template <typename TVector>
std::string
JsonArray(const TVector & values)
{
  return JsonNumberList(values.data(), values.data() + values.size());
}

/** The cells as the JSON list of CELLS.json (DESIGN.md section 4), physical space: `rotation` row by row, its
 * columns the cell's axes; `parent` -1 for a seed cell, else the index of the cell it grew from; with adapted
 * statistics (--cell-statistics adapt) each cell's `intensity_mean`. */
template <typename TCell, typename TParents>
std::string
CellListJson(const std::vector<TCell> &  cells,
             const TParents &            parents,
             const std::string &         indent,
             const std::vector<double> & means = {})
{
  constexpr unsigned int D = TCell::Dimension;
  std::ostringstream     out;
  out << "[";
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    const TCell & cell = cells[c];
    const auto    rotation = cell.GetRotation();
    out << (c == 0 ? "\n" : ",\n") << indent << "{\"center\": " << JsonArray(cell.GetCenter())
        << ", \"semi_axes\": " << JsonArray(cell.GetSemiAxes()) << ", \"rotation\": [";
    for (unsigned int row = 0; row < D; ++row)
    {
      out << (row == 0 ? "" : ", ") << JsonArray(rotation.row(row).transpose().eval());
    }
    out << "], \"squareness\": " << JsonArray(cell.GetSquareness())
        << ", \"bending\": " << JsonNumber(cell.GetBending()) << ", \"tapering\": " << JsonArray(cell.GetTapering())
        << ", \"parent\": " << parents[c];
    if (c < means.size())
    {
      out << ", \"intensity_mean\": " << JsonNumber(means[c]);
    }
    out << "}";
  }
  out << "\n" << indent.substr(0, indent.size() >= 2 ? indent.size() - 2 : 0) << "]";
  return out.str();
}

/** Each cell's intensity mean after a fit with adaptive child statistics, else none (CELLS.json's
 * `intensity_mean`). */
template <typename TCellFilter>
std::vector<double>
CellIntensityMeans(const TCellFilter & filter)
{
  std::vector<double> means;
  for (const auto & statistics : filter.GetCellStatistics())
  {
    means.push_back(statistics.mean);
  }
  return means;
}

/** The whole CELLS.json document: the cells and the conventions a reader needs. */
template <typename TCell, typename TParents>
std::string
CellsJsonDocument(const std::vector<TCell> &  cells,
                  const TParents &            parents,
                  double                      blendTightness,
                  const std::vector<double> & means = {})
{
  std::ostringstream out;
  out << "{\n  \"dimension\": " << TCell::Dimension
      << ",\n  \"squareness_convention\": \"barr\",\n  \"blend_tightness\": " << JsonNumber(blendTightness)
      << ",\n  \"cells\": " << CellListJson(cells, parents, "    ", means) << "\n}\n";
  return out.str();
}

template <unsigned int D>
class CellsCommand
{
public:
  using ImageType = itk::Image<float, D>;
  using MaskType = itk::Image<unsigned char, D>;
  using PointType = itk::Point<double, D>;
  using SpeedFilterType = itk::TSurfaceInflationSpeedImageFilter<ImageType>;
  using EdgeFilterType = itk::TSurfaceEdgePotentialImageFilter<ImageType>;
  using CellFilterType = itk::TSurfaceSuperquadricCellFittingImageFilter<ImageType, MaskType>;
  using CellType = itk::SuperquadricCell<D>;

  explicit CellsCommand(const CellsOptions & options) : m_Options(options) {}

  void
  Run()
  {
    ReadAndCheckImage();
    PrepareSeeds();
    BuildPipeline();
    if (m_Options.cellStatistics == "adapt")
    {
      // The statistics (given or estimated from the seeds) and the tested image are known once the speed filter
      // has run.
      m_Speed->KeepTestedImageOn();
      m_Speed->Update();
      m_Cells->SetAdaptiveChildStatistics(
        m_Speed->GetTestedImage(), m_Speed->GetMean(), m_Speed->GetStandardDeviation(), m_Options.k);
    }
    m_Cells->Update();
    WriteOutputs();
  }

private:
  void
  ReadAndCheckImage()
  {
    m_Image = ReadCheckedImage<ImageType>(m_Options.input, m_Options.series);
    const auto & spacing = m_Image->GetSpacing();
    m_SmallestSpacing = *std::min_element(spacing.Begin(), spacing.End());
  }

  void
  PrepareSeeds()
  {
    m_Seeds = SeedPointsInImage(m_Image.GetPointer(), m_Options.seeds, m_Options.input);
    m_SeedRadius = m_Options.seedRadius > 0.0 ? m_Options.seedRadius : 3.0 * m_SmallestSpacing;
  }

  /** The seed balls on the image grid: the region --estimate-statistics reads. */
  typename MaskType::Pointer
  SeedRegion() const
  {
    auto region = MaskType::New();
    region->CopyInformation(m_Image);
    region->SetRegions(m_Image->GetLargestPossibleRegion());
    region->Allocate();
    for (itk::ImageRegionIteratorWithIndex<MaskType> it(region, region->GetBufferedRegion()); !it.IsAtEnd(); ++it)
    {
      PointType point;
      region->TransformIndexToPhysicalPoint(it.GetIndex(), point);
      bool inside = false;
      for (const auto & seed : m_Seeds)
      {
        inside = inside || point.EuclideanDistanceTo(seed) <= m_SeedRadius;
      }
      it.Set(inside ? 1 : 0);
    }
    return region;
  }

  /** The speed and edge filters as `segment` sets them up (the same defaults), then the cell fitting. */
  void
  BuildPipeline()
  {
    m_Edge = EdgeFilterType::New();
    m_Edge->SetInput(m_Image);
    m_Edge->SetSigma(m_Options.edgeSigma.value_or(m_SmallestSpacing));
    m_Speed = SpeedFilterType::New();
    m_Speed->SetInput(m_Image);
    m_Speed->SetK(m_Options.k);
    m_Speed->SetSmoothingSigma(m_Options.intensitySigma.value_or(
      D == 2 ? m_SmallestSpacing : m_SmallestSpacing / std::cbrt(2.0 * std::sqrt(M_PI))));
    SetIntensityModel(*m_Speed, m_Options, m_Image.GetPointer(), [this] { return SeedRegion(); });
    m_Cells = CellFilterType::New();
    m_Cells->SetInput(m_Speed->GetOutput());
    m_Cells->SetEdgeForceImage(m_Edge->GetOutput());
    m_Cells->SetSeeds(m_Seeds);
    m_Cells->SetSeedRadius(m_SeedRadius);
    m_Cells->SetMaximumNumberOfCells(m_Options.maxCells);
    m_Cells->SetMaximumNeckRatio(m_Options.neckRatio);
    // DESIGN.md section 4: the seed cells grow and split, up to --max-cells cells.
    m_Cells->SetGrowAndSplit(true);
    m_Cells->SetBlendTightness(m_Options.blendTightness);
    m_Cells->SetEdgeWeight(m_Options.edgeWeight);
    m_Cells->SetInflationWeight(m_Options.inflation);
    m_Cells->SetMaximumIterations(m_Options.iterations);
    m_Cells->SetGrowthIterations(std::min(150u, m_Options.iterations / 4));
  }

  /** CELLS.json (DESIGN.md section 4). */
  std::string
  CellsJson() const
  {
    return CellsJsonDocument(
      m_Cells->GetCells(), m_Cells->GetCellParents(), m_Options.blendTightness, CellIntensityMeans(*m_Cells));
  }

  /** The image (2D; in 3D the three planes through the first cell's centre, side by side) with the blended cells
   * tinted and their outline in yellow. */
  RGBImage::Pointer
  Overlay() const
  {
    itk::Index<D> centre;
    PointType     first;
    const auto &  cell = m_Cells->GetCells().front();
    std::copy(cell.GetCenter().data(), cell.GetCenter().data() + D, first.Begin());
    m_Image->TransformPhysicalPointToIndex(first, centre);
    return DrawOverlay(
      m_Image.GetPointer(), m_Cells->GetOutput(), centre, { { 76, 30, 0 } }, [](const PointType &, double, RGBPixel &) {
      });
  }

  void
  WriteOutputs() const
  {
    PendingFiles pending;
    {
      std::ofstream out(pending.Reserve(m_Options.output));
      out << CellsJson();
      if (!out)
      {
        throw std::runtime_error("cannot write " + m_Options.output);
      }
    }
    if (!m_Options.overlay.empty())
    {
      WritePicture(Overlay(), pending.Reserve(m_Options.overlay));
    }
    pending.Commit();
    if (!m_Options.quiet)
    {
      std::cout << m_Cells->GetCells().size() << " cell(s) written to " << m_Options.output << "\n";
    }
  }

  const CellsOptions &              m_Options;
  typename ImageType::Pointer       m_Image;
  std::vector<PointType>            m_Seeds;
  double                            m_SmallestSpacing{ 1.0 };
  double                            m_SeedRadius{ 3.0 };
  typename SpeedFilterType::Pointer m_Speed;
  typename EdgeFilterType::Pointer  m_Edge;
  typename CellFilterType::Pointer  m_Cells;
};

/** `tsurfaces cells ...`: exit 0 on success, 2 for usage errors (one line, then the usage), 1 for failures. */
inline int
RunCellsCommand(int argc, char * argv[])
{
  return RunCommandWithOwnUsage(argc, argv, CellsUsageText(), ParseCellsCommand, [](const CellsOptions & options) {
    CheckOutputFolders(CellsOutputFiles(options));
    if (options.threads > 0)
    {
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(options.threads);
    }
    const ImageShape shape = CheckedImageShape(options.input, options.series);
    // The image and its force images as in a segmentation, without a model.
    MemoryBudget(options.memoryLimit)
      .Require(SegmentationFixedBytes(static_cast<double>(shape.pixels), 0.0),
               "fitting cells on the " + std::to_string(shape.pixels) + " pixels of " + options.input);
    if (shape.dimension == 2)
    {
      CellsCommand<2>(options).Run();
    }
    else if (shape.dimension == 3)
    {
      CellsCommand<3>(options).Run();
    }
    else
    {
      throw std::runtime_error("the image " + options.input + " is " + std::to_string(shape.dimension) +
                               "D; tsurfaces fits cells in 2D and 3D images");
    }
  });
}

} // namespace tsurfaces

#endif
