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

// tsurfaces: segment a 2D or 3D image with T-snakes / T-surfaces (docs/command-line.md).
//
//   tsurfaces segment INPUT -o MESH [--label LABEL] [--report REPORT.json] [--overlay PICTURE.png] ...
//   tsurfaces parameters [--markdown | --list]   the parameter table (docs/parameters.md is its --markdown)
//
// Exit codes: 0 success, 1 failure (unreadable input, bad image, a model that vanishes, ...), 2 usage.

#include "TSurfacesApproximateCommand.h"
#include "TSurfacesCellsCommand.h"
#include "TSurfacesCommandLine.h"
#include "TSurfacesFileFormats.h"
#include "TSurfacesInputValidation.h"
#include "TSurfacesImageViews.h"
#include "TSurfacesSlicerDescription.h"
#include "TSurfacesJson.h"
#include "TSurfacesMemoryBudget.h"
#include "TSurfacesMeshFiles.h"
#include "TSurfacesProcessSetup.h"
#include "TSurfacesSeedFiles.h"
#include "TSurfacesVtkModule.h"

#include "itkCastImageFilter.h"
#include "itkCommand.h"
#include "itkImageIOFactory.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"
#include "itkSuperquadricCellBlend.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceImageToMeshFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfaceOnDemandForces.h"
#include "itkTSurfacesMeshMeasures.h"
#include "itkTSurfaceModelToMesh.h"
#include "itkTSurfaceSuperquadricCellFittingImageFilter.h"
#include "itkVersion.h"

#include <chrono>
#include <memory>
#include <cstdio>
#include <iomanip>
#include <iostream>
#if defined(_WIN32)
#  include <io.h> // isatty
#  ifndef STDERR_FILENO
#    define STDERR_FILENO 2
#  endif
#else
#  include <unistd.h> // isatty, STDERR_FILENO
#endif

namespace tsurfaces
{

/** A progress bar on stderr, redrawn after each deformation step. */
class ProgressBar : public itk::Command
{
public:
  using Self = ProgressBar;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  void
  Execute(itk::Object * caller, const itk::EventObject & event) override
  {
    Execute(static_cast<const itk::Object *>(caller), event);
  }
  void
  Execute(const itk::Object * caller, const itk::EventObject &) override
  {
    const auto * process = dynamic_cast<const itk::ProcessObject *>(caller);
    if (++m_Calls % 5 != 0 || process == nullptr)
    {
      return;
    }
    const int width = 40;
    const int filled = static_cast<int>(process->GetProgress() * width);
    std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << m_Calls
              << " deformation steps" << std::flush;
  }
  void
  Finish() const
  {
    if (m_Calls >= 5)
    {
      std::cerr << "\r" << std::string(72, ' ') << "\r" << std::flush;
    }
  }

private:
  unsigned int m_Calls{ 0 };
};

/** Progress in the form 3D Slicer reads from a command-line module's standard output: <filter-start> with the
 * module's name and a comment, <filter-progress> lines with the fraction done (0 to 1), <filter-end> with the
 * seconds taken. Printed only when the tool is called as Slicer calls it (tsurfaces --xml). */
class SlicerProgress
{
public:
  explicit SlicerProgress(bool enabled) : m_Enabled(enabled) {}

  void
  Start(const std::string & comment) const
  {
    if (m_Enabled)
    {
      std::cout << "<filter-start>\n<filter-name>tsurfaces</filter-name>\n<filter-comment>" << comment
                << "</filter-comment>\n</filter-start>" << std::endl;
    }
  }

  /** Prints the fraction when it has moved on by a hundredth or more since the last line (never backwards). */
  void
  Report(double fraction)
  {
    fraction = std::min(1.0, std::max(fraction, m_Last));
    if (m_Enabled && (fraction >= m_Last + 0.01 || (fraction == 1.0 && m_Last < 1.0)))
    {
      std::cout << "<filter-progress>" << JsonNumber(fraction) << "</filter-progress>" << std::endl;
      m_Last = fraction;
    }
  }

  void
  End(double seconds)
  {
    Report(1.0);
    if (m_Enabled)
    {
      std::cout << "<filter-end>\n<filter-name>tsurfaces</filter-name>\n<filter-time>" << JsonNumber(seconds)
                << "</filter-time>\n</filter-end>" << std::endl;
    }
  }

private:
  bool   m_Enabled{ false };
  double m_Last{ 0.0 };
};

using Clock = std::chrono::steady_clock;

/** Refuses before the run a --label whose extension no image writer of ITK's (nor the DICOM module's) takes: ITK's
 * own error came after the run and listed every image IO it had tried. */
inline void
CheckLabelImageFormat(const std::string & label)
{
  if (label.empty())
  {
    return;
  }
  RegisterDicomImageIOWhenNeeded(label, itk::ImageIOFactory::IOFileModeEnum::WriteMode);
  if (!itk::ImageIOFactory::CreateImageIO(label.c_str(), itk::ImageIOFactory::IOFileModeEnum::WriteMode))
  {
    throw std::runtime_error("cannot write the label image " + label +
                             ": ITK writes no image format with its extension (use e.g. .nii.gz, .nii, .nrrd or .mha)");
  }
}

/** Refuses before the run what VTK cannot do here: --render with a tool built without VTK or of a 2D image (usage
 * errors), without an X display for VTK's window, or a VTK output whose module does not load (failures). */
inline void
CheckVtkOutputs(const Options & options, unsigned int dimension)
{
  if (BuiltWithVtk() && IsVtkMeshExtension(LowerCaseExtension(options.mesh)))
  {
    LoadVtkModule();
  }
  if (options.render.empty())
  {
    return;
  }
  if (!BuiltWithVtk())
  {
    throw UsageError("--render needs the tool built with VTK (configure with VTK found, e.g. Debian's libvtk9-dev)");
  }
  if (dimension != 3)
  {
    throw UsageError("--render draws a 3D surface; for a " + std::to_string(dimension) + "D image use --overlay");
  }
  if (!RenderingDisplayAvailable())
  {
    throw std::runtime_error("--render needs an X display for VTK's window: set DISPLAY, or run the tool under "
                             "xvfb-run on a machine without a screen");
  }
  LoadVtkModule();
}

inline double
SecondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/** A segmentation of an image kept in memory with pixels of `TPixel`: floats, or for a file of 8- or 16-bit integers
 * served by force tiles its pixels as they are (a quarter or half of the memory, and of the pages first touched;
 * the tiles read any scalar pixel as a float, so the forces are the same to the bit). */
template <unsigned int D, typename TPixel = float>
class Segmentation
{
public:
  using ImageType = itk::Image<TPixel, D>;
  /** The whole-image filters' and the evolution's images. */
  using FloatImageType = itk::Image<float, D>;
  using LabelImageType = itk::Image<unsigned char, D>;
  using PointType = itk::Point<double, D>;
  using SpeedFilterType = itk::TSurfaceInflationSpeedImageFilter<FloatImageType>;
  using EdgeFilterType = itk::TSurfaceEdgePotentialImageFilter<FloatImageType>;
  using EvolutionFilterType = itk::TSurfaceImageToMeshFilter<FloatImageType>;
  using ForcesType = itk::TSurfaceOnDemandForces<ImageType>;
  using Measures = typename itk::TSurfacesMeshMeasures<D>::Measures;

  /** `fixedBytes`: the image-sized part of the run's memory, already checked against `budget`. */
  Segmentation(const Options & options, const MemoryBudget & budget, double fixedBytes)
      : m_Options(options), m_Budget(budget), m_FixedBytes(fixedBytes), m_SlicerProgress(options.slicerProgress)
  {}

  void
  Run()
  {
    const auto start = Clock::now();
    m_SlicerProgress.Start(D == 2 ? "T-snake segmentation" : "T-surface segmentation");
    ReadAndCheckImage();
    PrepareSeeds();
    BuildPipeline();
    m_ReadSeconds = SecondsSince(start);
    m_SlicerProgress.Report(0.1);
    const auto filtersStart = Clock::now();
    PrepareForces();
    m_FiltersSeconds = SecondsSince(filtersStart);
    m_SlicerProgress.Report(0.25);
    if (m_Options.cells)
    {
      const auto cellsStart = Clock::now();
      StartFromCells();
      m_CellsSeconds = SecondsSince(cellsStart);
    }
    m_SlicerProgress.Report(0.4);
    const auto evolutionStart = Clock::now();
    auto       progress = ProgressBar::New();
    if (!m_Options.quiet && isatty(STDERR_FILENO))
    {
      m_Evolution->AddObserver(itk::IterationEvent(), progress);
    }
    WatchModelMemory();
    ReportEvolutionProgress();
    RecordMovie();
    m_Evolution->Update();
    FinishMovie();
    progress->Finish();
    RasterizeLabelsIntoInput();
    m_EvolutionSeconds = SecondsSince(evolutionStart);
    m_SlicerProgress.Report(0.9);
    m_Measures = itk::TSurfacesMeshMeasures<D>::Compute(m_Evolution->GetOutput());
    MeasureEachModel();
    WriteOutputs(start);
    m_SlicerProgress.End(SecondsSince(start));
  }

private:
  /** Whether --label takes the input's own buffer (NeedsOwnLabelImage): an input of bytes, which is the label image's
   * pixel type and grid. */
  bool
  LabelsInInputBuffer() const
  {
    return std::is_same<ImageType, LabelImageType>::value && !m_Options.label.empty() &&
           !NeedsOwnLabelImage(m_Options, true);
  }

  /** With LabelsInInputBuffer(): the model's labels written over the input, which nothing reads any more (the
   * tiles have taken their samples). The pages are the input's, already touched: no second whole image, no page
   * faults. */
  void
  RasterizeLabelsIntoInput()
  {
    if constexpr (std::is_same<ImageType, LabelImageType>::value)
    {
      if (LabelsInInputBuffer())
      {
        const auto start = Clock::now();
        // The label image carries no metadata of the input's file, as the filter's own does not.
        m_Image->SetMetaDataDictionary({});
        itk::TSurfaceModelToMesh<D>::Rasterize(*m_Evolution->GetModel(), m_Image.GetPointer());
        m_Labels = m_Image;
        m_LabelSeconds = SecondsSince(start);
      }
    }
  }

  /** The label image to write: the filter's, or the input's buffer holding the labels. */
  const LabelImageType *
  Labels()
  {
    return m_Labels ? m_Labels.GetPointer() : m_Evolution->GetLabelImage();
  }

  /** The force images, or with tiles the normalisation window's tiles (the rest follow the model). */
  void
  PrepareForces()
  {
    if (m_Forces)
    {
      m_Forces->Initialize();
      return;
    }
    m_Speed->Update();
    m_Edge->Update();
  }

  /** --forces tiles: the speed filter's intensity model (as --estimate-statistics left it) and the edge and
   * intensity sigmas, computed where the model samples them; the edge normalisation's window is the seeds' box
   * with the margin, or the whole image when the model starts from a mask, a seed grid or the domain. */
  void
  BuildForceTiles()
  {
    m_Forces = ForcesType::New();
    m_Forces->SetInput(m_Image);
    m_Forces->SetEdgeSigma(m_EdgeSigma);
    m_Forces->SetIntensitySigma(m_IntensitySigma);
    m_Forces->SetIntensityModel(m_Speed->GetIntensityModel() == SpeedFilterType::IntensityModel::Threshold
                                  ? ForcesType::IntensityModel::Threshold
                                  : ForcesType::IntensityModel::Statistics);
    m_Forces->SetMean(m_Speed->GetMean());
    m_Forces->SetStandardDeviation(m_Speed->GetStandardDeviation());
    m_Forces->SetK(m_Speed->GetK());
    m_Forces->SetThreshold(m_Speed->GetThreshold());
    m_Forces->SetSmoothWidth(m_Speed->GetSmoothWidth());
    m_Forces->SetNormalizationRegion(m_NormalizationWindow);
    m_Evolution->SetForceSource(m_Forces);
  }

  /** The seed points' and fixed points' box grown by the margin; the whole image when the model starts from a
   * mask, a seed grid or the domain. */
  typename ImageType::RegionType
  NormalizationWindow() const
  {
    const bool fromPoints = StartsFromSeedPoints(m_Options);
    auto       points = m_Seeds;
    for (const auto & point :
         SeedPointsInImage(m_Image.GetPointer(), m_Options.fixedPoints, m_Options.input, "fixed point"))
    {
      points.push_back(point);
    }
    const unsigned int margin = NormalizationMargin(m_Options, D);
    return fromPoints && !points.empty() ? ForcesType::RegionAround(m_Image, points, margin)
                                         : m_Image->GetLargestPossibleRegion();
  }

  /** Tiles where they serve and, unless asked for, only where the window holds less than half the image: tiles
   * recompute their halos, so over most of the image the whole-image passes are faster (19 against 30 ms for a
   * 128^3 window), and the whole image is then the normalisation's window. */
  bool
  ForcesInTiles() const
  {
    if (!UsesForceTiles(m_Options))
    {
      return false;
    }
    const auto window = m_NormalizationWindow.GetNumberOfPixels();
    return m_Options.forces || 2 * window < m_Image->GetLargestPossibleRegion().GetNumberOfPixels();
  }

  /** The report's "forces": whole images, or the tiles computed and the normalisation window. */
  void
  WriteForces(std::ostream & json) const
  {
    json << "  \"forces\": { \"computed_in\": \"" << (m_Forces ? "tiles" : "images") << "\"";
    if (m_Forces)
    {
      const auto & window = m_Forces->GetNormalizationRegion();
      json << ", \"tiles\": " << m_Forces->GetNumberOfTiles()
           << ", \"computed_tiles\": " << m_Forces->GetNumberOfComputedTiles()
           << ", \"computed_mib\": " << JsonNumber(m_Forces->GetComputedBytes() / BytesPerMebibyte)
           << ", \"normalization_window\": { \"index\": [";
      for (unsigned int axis = 0; axis < D; ++axis)
      {
        json << (axis ? ", " : "") << window.GetIndex(axis);
      }
      json << "], \"size\": [";
      for (unsigned int axis = 0; axis < D; ++axis)
      {
        json << (axis ? ", " : "") << window.GetSize(axis);
      }
      json << "] }";
    }
    json << " },\n";
  }

  /** Slicer's progress over the evolution, from 0.4 to 0.9: the grid levels done, and within a level s / (s + 20)
   * after s deformation steps (how many a level takes is known only when it has converged). */
  void
  ReportEvolutionProgress()
  {
    if (!m_Options.slicerProgress)
    {
      return;
    }
    m_Evolution->AddObserver(itk::IterationEvent(), [this](const itk::EventObject &) {
      const auto & levels = m_Evolution->GetLevels();
      unsigned int stepsBefore = 0;
      for (const auto & level : levels)
      {
        stepsBefore += level.DeformationSteps;
      }
      const double steps = m_Evolution->GetDeformationSteps() - stepsBefore;
      const double toRun = m_Evolution->GetStartLevel() + 1.0;
      const double done = (static_cast<double>(levels.size()) + steps / (steps + 20.0)) / toRun;
      m_SlicerProgress.Report(0.4 + 0.5 * std::min(done, 1.0));
    });
  }

  /** --movie: an overlay of the model every `movieEvery` deformation steps (its voxels as the label image would hold
   * them, drawn like --overlay about the first seed, or the image's centre, so that every frame shows the same
   * slices). */
  void
  RecordMovie()
  {
    if (m_Options.movie.empty())
    {
      return;
    }
    // The frames' label image: a byte a pixel beside the run's image-sized part.
    m_FixedBytes += static_cast<double>(m_Image->GetLargestPossibleRegion().GetNumberOfPixels());
    m_Budget.Require(m_FixedBytes, "--movie's label image beside the run");
    m_Movie = std::make_unique<MovieFrames>(m_Options.movie);
    m_MovieLabels = LabelImageType::New();
    m_MovieLabels->CopyInformation(m_Image);
    m_MovieLabels->SetRegions(m_Image->GetLargestPossibleRegion());
    m_MovieLabels->Allocate();
    const auto region = m_Image->GetLargestPossibleRegion();
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      m_MovieCentre[axis] = region.GetIndex(axis) + static_cast<long>(region.GetSize(axis) / 2);
    }
    if (!m_Seeds.empty())
    {
      m_Image->TransformPhysicalPointToIndex(m_Seeds.front(), m_MovieCentre);
    }
    m_Evolution->AddObserver(itk::IterationEvent(), [this](const itk::EventObject &) {
      if (++m_MovieSteps % m_Options.movieEvery == 0)
      {
        WriteMovieFrame();
      }
    });
  }

  /** The last frame, of the final model, unless the last step already gave it. */
  void
  FinishMovie()
  {
    if (m_Movie && (m_MovieSteps % m_Options.movieEvery != 0 || m_Movie->Count() == 0))
    {
      WriteMovieFrame();
    }
  }

  void
  WriteMovieFrame()
  {
    itk::TSurfaceModelToMesh<D>::Rasterize(*m_Evolution->GetModel(), m_MovieLabels.GetPointer());
    WritePicture(DrawOverlay(m_Image.GetPointer(),
                             m_MovieLabels.GetPointer(),
                             m_MovieCentre,
                             ModelTints(),
                             [](const PointType &, double, RGBPixel &) {}),
                 m_Movie->Next());
  }

  /** Stops the run between deformation steps, in one sentence, when the model's nodes outgrow the memory budget
   * (their number follows the structure, which no header tells). */
  void
  WatchModelMemory()
  {
    m_Evolution->AddObserver(itk::IterationEvent(), [this](const itk::EventObject &) {
      const auto nodes = static_cast<double>(m_Evolution->GetModel()->GetNumberOfNodes());
      m_MostNodes = std::max(m_MostNodes, nodes);
      m_Budget.Require(m_FixedBytes + MemoryCosts::BytesPerNode * nodes,
                       "the model has grown to " + std::to_string(static_cast<long long>(nodes)) + " nodes: the run");
    });
  }

  using CellFilterType = itk::TSurfaceSuperquadricCellFittingImageFilter<FloatImageType, LabelImageType>;
  using CellType = itk::SuperquadricCell<D>;
  using BlendType = itk::SuperquadricCellBlend<D>;

  /** --cells (thesis 5.2.4): superquadric cells grown and split from the seeds; the model starts from their blend
   * and, with --cell-springs, is tied to the blended skin. */
  void
  StartFromCells()
  {
    m_CellFilter = CellFilterType::New();
    m_CellFilter->SetInput(m_Speed->GetOutput());
    m_CellFilter->SetEdgeForceImage(m_Edge->GetOutput());
    m_CellFilter->SetSeeds(m_Seeds);
    m_CellFilter->SetGrowAndSplit(true);
    m_CellFilter->SetMaximumNumberOfCells(m_Options.maxCells);
    m_CellFilter->SetMaximumNeckRatio(m_Options.cellNeckRatio);
    const FloatImageType * tested = nullptr;
    if (m_Options.cellStatistics == "adapt")
    {
      tested = m_Speed->GetTestedImage();
      m_CellFilter->SetAdaptiveChildStatistics(
        tested, m_Speed->GetMean(), m_Speed->GetStandardDeviation(), m_Options.k);
    }
    m_CellFilter->Update();
    m_Blend = std::make_unique<BlendType>(m_CellFilter->GetCells(), m_CellFilter->GetBlendTightness());
    m_Evolution->SetSeedMask(m_CellFilter->GetOutput());
    if (tested)
    {
      m_CellSpeed = CellAdaptedSpeed(tested);
      m_Evolution->SetInput(m_CellSpeed);
    }
    if (m_Options.cellSprings > 0.0)
    {
      const BlendType * blend = m_Blend.get();
      m_Evolution->SetSkinSpring([blend](const PointType & point) { return blend->Evaluate(ToVector(point)); },
                                 m_Options.cellSprings);
    }
  }

  /** --cell-statistics adapt: the evolution's F with each cell's mean, blended between the cells as their
   * superelliptic blend weighs them (w_c = F_c^-rho, F_c the cell's inside-outside function), the global spread
   * and k: F = +1 where |I - mean(x)| <= k sigma, else -1. */
  typename FloatImageType::Pointer
  CellAdaptedSpeed(const FloatImageType * tested) const
  {
    const auto & cells = m_CellFilter->GetCells();
    const auto & statistics = m_CellFilter->GetCellStatistics();
    const double rho = m_CellFilter->GetBlendTightness();
    const double limit = m_Options.k * m_Speed->GetStandardDeviation();
    auto         speed = FloatImageType::New();
    speed->CopyInformation(tested);
    speed->SetRegions(tested->GetLargestPossibleRegion());
    speed->Allocate();
    itk::ImageRegionConstIteratorWithIndex<FloatImageType> in(tested, tested->GetLargestPossibleRegion());
    itk::ImageRegionIterator<FloatImageType>               out(speed, speed->GetLargestPossibleRegion());
    PointType                                              point;
    for (; !in.IsAtEnd(); ++in, ++out)
    {
      tested->TransformIndexToPhysicalPoint(in.GetIndex(), point);
      double weights = 0.0, mean = 0.0;
      for (std::size_t c = 0; c < cells.size(); ++c)
      {
        const double inside = std::max(cells[c].InsideOutside(ToVector(point)), 1e-12);
        const double weight = std::isfinite(inside) ? std::pow(inside, -rho) : 0.0;
        weights += weight;
        mean += weight * statistics[c].mean;
      }
      mean = weights > 0.0 ? mean / weights : m_Speed->GetMean();
      out.Set(limit - std::abs(in.Get() - mean) >= 0.0 ? 1.0f : -1.0f);
    }
    return speed;
  }

  static typename CellType::VectorType
  ToVector(const PointType & point)
  {
    typename CellType::VectorType vector;
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      vector[axis] = point[axis];
    }
    return vector;
  }

  /** The thesis's shape abnormality (5.2.4): each node's displacement from the blended skin, to first order
   * |B - 1| / |grad B|; mean and largest over the nodes. */
  std::pair<double, double>
  ShapeAbnormality() const
  {
    itk::TSurfaceConstraints<D> skin;
    const BlendType *           blend = m_Blend.get();
    skin.SetSkinSpring(
      [blend](const PointType & point) { return blend->Evaluate(ToVector(point)); }, 1.0, 0.25 * m_CellSize);
    double       sum = 0.0, largest = 0.0;
    std::size_t  count = 0;
    const auto * mesh = m_Evolution->GetOutput();
    for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
    {
      PointType skinPoint;
      if (skin.SkinPointNear(it.Value(), skinPoint))
      {
        const double displacement = skinPoint.EuclideanDistanceTo(it.Value());
        sum += displacement;
        largest = std::max(largest, displacement);
        ++count;
      }
    }
    return { count > 0 ? sum / static_cast<double>(count) : 0.0, largest };
  }

  /** With separate models, the measures of each model's own mesh, by identifier. */
  void
  MeasureEachModel()
  {
    m_ModelMeasures.clear();
    if (m_Options.models != "separate")
    {
      return;
    }
    const auto *          model = m_Evolution->GetModel();
    std::array<bool, 256> present{};
    for (const auto & node : model->GetNodes())
    {
      present[node.model] = present[node.model] || node.alive;
    }
    for (unsigned int identifier = 1; identifier < present.size(); ++identifier)
    {
      if (present[identifier])
      {
        const auto mesh = itk::TSurfaceModelToMesh<D>::Build(*model, static_cast<std::uint8_t>(identifier));
        m_ModelMeasures.emplace_back(identifier, itk::TSurfacesMeshMeasures<D>::Compute(mesh));
      }
    }
  }

  void
  ReadAndCheckImage()
  {
    m_Image = ReadCheckedImage<ImageType>(m_Options.input, m_Options.series);
  }

  /** The seed points of the flags and of the --seeds files; a file's points lose their third coordinate for a 2D
   * image (Slicer writes three). */
  std::vector<std::vector<double>>
  AllSeedPoints() const
  {
    std::vector<std::vector<double>> points = m_Options.seeds;
    for (const auto & file : m_Options.seedFiles)
    {
      for (auto point : ReadSeedFile(file))
      {
        if (D == 2 && point.size() == 3)
        {
          point.pop_back();
        }
        points.push_back(point);
      }
    }
    return points;
  }

  void
  PrepareSeeds()
  {
    m_Seeds = SeedPointsInImage(m_Image.GetPointer(), AllSeedPoints(), m_Options.input);
    if (!m_Options.seedMask.empty())
    {
      m_SeedMask = ReadMaskImage<LabelImageType>(m_Options.seedMask);
    }
    const auto spacing = m_Image->GetSpacing();
    m_SmallestSpacing = spacing[0];
    for (unsigned int axis = 1; axis < D; ++axis)
    {
      m_SmallestSpacing = std::min(m_SmallestSpacing, spacing[axis]);
    }
    m_CellSize = m_Options.cellSize > 0.0 ? m_Options.cellSize : m_SmallestSpacing;
    m_SeedRadius = m_Options.seedRadius > 0.0 ? m_Options.seedRadius : 2.0 * m_CellSize;
  }

  /** A constraint's point and value (X,Y[,Z],V) for this image's dimension. */
  std::pair<PointType, double>
  ConstraintPoint(const std::string & flag, const std::vector<double> & numbers) const
  {
    if (numbers.size() != D + 1)
    {
      throw UsageError(flag + " takes " + std::to_string(D + 1) + " numbers for a " + std::to_string(D) +
                       "D image, got " + std::to_string(numbers.size()));
    }
    PointType point;
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      point[axis] = numbers[axis];
    }
    return { point, numbers[D] };
  }

  /** A spring's or a pin's anchor and stiffness (X,Y[,Z],K), K in (0, 10]. */
  std::pair<PointType, double>
  AnchorAndStiffness(const std::string & flag, const std::vector<double> & numbers) const
  {
    const auto [anchor, stiffness] = ConstraintPoint(flag, numbers);
    if (!(stiffness > 0.0 && stiffness <= 10.0))
    {
      throw UsageError(flag + " needs a stiffness K in (0, 10], got " + JsonNumber(stiffness));
    }
    return { anchor, stiffness };
  }

  /** Forbidden zones and springs (thesis 5.2.1, 5.1.7), checked and handed to the evolution filter. */
  void
  PrepareConstraints()
  {
    for (const auto & numbers : m_Options.forbiddenSpheres)
    {
      const auto [centre, radius] = ConstraintPoint("--forbid-sphere", numbers);
      if (!(radius > 0.0))
      {
        throw UsageError("--forbid-sphere needs a positive radius, got " + JsonNumber(radius));
      }
      m_Evolution->AddForbiddenSphere(centre, radius);
    }
    if (!m_Options.forbiddenMask.empty())
    {
      m_ForbiddenMask = ReadMaskImage<LabelImageType>(m_Options.forbiddenMask);
      m_Evolution->SetForbiddenMask(m_ForbiddenMask);
    }
    for (const auto & numbers : m_Options.springs)
    {
      const auto [anchor, stiffness] = AnchorAndStiffness("--spring", numbers);
      // The pull falls to zero three cells from the node nearest the anchor: a small neighbourhood, as the thesis's
      // mouse spring (5.1.7).
      m_Evolution->AddSpring(anchor, stiffness, 3.0 * m_CellSize);
    }
    for (const auto & numbers : m_Options.pins)
    {
      const auto [anchor, stiffness] = AnchorAndStiffness("--pin", numbers);
      // The reach of --spring: a pin differs from it only in holding on to the part it first attaches to.
      m_Evolution->AddPin(anchor, stiffness, 3.0 * m_CellSize);
    }
    m_Evolution->SetInitialModelFromFixedPoints(m_Options.fixedPolygon);
    for (const auto & point :
         SeedPointsInImage(m_Image.GetPointer(), m_Options.fixedPoints, m_Options.input, "fixed point"))
    {
      m_Evolution->AddFixedPoint(point);
    }
    for (const auto & numbers : m_Options.volcanos)
    {
      const auto [centre, radius] = ConstraintPoint("--volcano", numbers);
      if (!(radius > 0.0))
      {
        throw UsageError("--volcano needs a positive radius, got " + JsonNumber(radius));
      }
      // Twice the inflation at the centre: the front stops inside the ball, where the push has fallen to q.
      m_Evolution->AddVolcano(centre, 2.0 * m_Options.inflation, radius);
    }
  }

  /** Pixels of the seed region on the image grid: the seed mask, or the seed balls. */
  typename LabelImageType::Pointer
  SeedRegion() const
  {
    auto region = LabelImageType::New();
    region->CopyInformation(m_Image);
    region->SetRegions(m_Image->GetLargestPossibleRegion());
    region->Allocate();
    region->FillBuffer(0);
    for (itk::ImageRegionIteratorWithIndex<LabelImageType> it(region, region->GetBufferedRegion()); !it.IsAtEnd(); ++it)
    {
      PointType point;
      region->TransformIndexToPhysicalPoint(it.GetIndex(), point);
      bool inside = false;
      if (m_SeedMask)
      {
        typename LabelImageType::IndexType index;
        inside = m_SeedMask->TransformPhysicalPointToIndex(point, index) && m_SeedMask->GetPixel(index) != 0;
      }
      for (const auto & seed : m_Seeds)
      {
        inside = inside || point.EuclideanDistanceTo(seed) <= m_SeedRadius;
      }
      it.Set(inside ? 1 : 0);
    }
    return region;
  }

  /** The smoothing before the intensity test reduces white noise by the same factor, 1 / (2 sqrt(pi)), in 2D
   * and 3D: a Gaussian of sigma s voxels divides it by (2 sqrt(pi) s)^(D/2), so s = 1 in 2D and
   * (2 sqrt(pi))^(-1/3) = 0.66 in 3D. A wider one in 3D dimmed tubes 4-5 voxels wide below mu - k sigma along
   * most of their length (the thin-structure family). */
  double
  DefaultIntensitySigma() const
  {
    return D == 2 ? m_SmallestSpacing : m_SmallestSpacing / std::cbrt(2.0 * std::sqrt(M_PI));
  }

  /** The input as floats for the whole-image filters: the image itself, or a cast of its pixels that runs only if
   * those filters run (with force tiles they do not). */
  void
  ConnectFloatInput()
  {
    if constexpr (std::is_same<TPixel, float>::value)
    {
      m_FloatInput = m_Image;
    }
    else
    {
      auto cast = itk::CastImageFilter<ImageType, FloatImageType>::New();
      cast->SetInput(m_Image);
      m_FloatInput = cast->GetOutput();
      m_FloatCast = cast;
    }
  }

  void
  BuildPipeline()
  {
    ConnectFloatInput();
    m_Edge = EdgeFilterType::New();
    m_Edge->SetInput(m_FloatInput);
    // The tool's default edge sigma, and the meaning of 0, is the smallest spacing (itk::TSurfaceParameters).
    m_EdgeSigma = m_Options.edgeSigma.value_or(0.0) > 0.0 ? *m_Options.edgeSigma : m_SmallestSpacing;
    m_Edge->SetSigma(m_EdgeSigma);

    m_Speed = SpeedFilterType::New();
    m_Speed->SetK(m_Options.k);
    m_IntensitySigma = m_Options.intensitySigma ? *m_Options.intensitySigma : DefaultIntensitySigma();
    // With one sigma for both (the default) the edge filter's G_sigma * I is the image the intensity model tests.
    if (m_IntensitySigma == m_EdgeSigma)
    {
      m_Speed->SetInput(m_Edge->GetSmoothed());
      m_Speed->SetSmoothingSigma(0.0);
    }
    else
    {
      m_Speed->SetInput(m_FloatInput);
      m_Speed->SetSmoothingSigma(m_IntensitySigma);
    }
    SetIntensityModel(*m_Speed, m_Options, m_Image.GetPointer(), [this] { return SeedRegion(); });
    m_Speed->SetAdaptiveStatisticsRadius(m_Options.adaptiveStatisticsRadius);
    // Cells that adapt their mean test it on the image the speed filter read: one smoothing, not two.
    m_Speed->SetKeepTestedImage(m_Options.cellStatistics == "adapt");
    m_Evolution = EvolutionFilterType::New();
    m_NormalizationWindow = NormalizationWindow();
    if (ForcesInTiles())
    {
      BuildForceTiles();
    }
    else
    {
      m_Evolution->SetInput(m_Speed->GetOutput());
      m_Evolution->SetEdgeForceImage(m_Edge->GetOutput());
      m_Evolution->SetEdgePotentialImage(m_Edge->GetPotential());
    }
    m_Evolution->SetSeedPoints(m_Seeds);
    m_Evolution->SetSeedRadius(m_SeedRadius);
    m_Evolution->SetSeedGridSpacing(m_Options.seedGrid);
    if (m_SeedMask)
    {
      m_Evolution->SetSeedMask(m_SeedMask);
    }
    m_Evolution->SetPropagationMode(m_Options.shrink ? EvolutionFilterType::PropagationMode::Shrink
                                                     : EvolutionFilterType::PropagationMode::Expand);
    m_Evolution->SetEdgeWeight(m_Options.edgeWeight);
    m_Evolution->SetInflationWeight(m_Options.inflation);
    m_Evolution->SetTension(m_Options.tension);
    m_Evolution->SetRigidity(m_Options.rigidity);
    m_Evolution->SetDamping(m_Options.damping);
    m_Evolution->SetTimeStep(m_Options.timeStep);
    m_Evolution->SetStepsPerDeformation(m_Options.steps);
    m_Evolution->SetCellSize(m_CellSize);
    m_Evolution->SetFreezingTemperature(m_Options.freeze);
    m_Evolution->SetNumberOfResolutionLevels(m_Options.levels);
    m_Evolution->SetRefinedFreezingTemperature(m_Options.refinedFreeze);
    m_Evolution->SetFreezingMotion(m_Options.freezeMotion);
    m_Evolution->SetMaximumDeformations(m_Options.maxDeformations);
    m_Evolution->SetPreserveTopology(m_Options.topology == "preserve");
    m_Evolution->SetSeparateModels(m_Options.models == "separate");
    PrepareConstraints();
    m_Evolution->SetOpposingEdgeForceAlongNormal(m_Options.opposingEdgeForce == "normal");
    m_Evolution->SetRetreatFadingPower(m_Options.retreatPower);
    m_Evolution->SetGenerateLabelImage(NeedsOwnLabelImage(m_Options, std::is_same<ImageType, LabelImageType>::value));
  }

  void
  WriteOutputs(Clock::time_point start)
  {
    PendingFiles pending;
    if constexpr (D == 2)
    {
      // The filter's mesh, which holds the fixed points as vertices.
      WriteMesh(itk::TSurfaceModelToMesh<2>::Planar(m_Evolution->GetOutput()),
                true,
                m_Options.mesh,
                pending.Reserve(m_Options.mesh));
    }
    else
    {
      WriteMesh(m_Evolution->GetOutput(), false, m_Options.mesh, pending.Reserve(m_Options.mesh));
    }
    if (!m_Options.label.empty())
    {
      const std::string labelPath = pending.Reserve(m_Options.label);
      RegisterDicomImageIOWhenNeeded(labelPath, itk::ImageIOFactory::IOFileModeEnum::WriteMode);
      auto writer = itk::ImageFileWriter<LabelImageType>::New();
      writer->SetInput(Labels());
      writer->SetFileName(labelPath);
      writer->UseCompressionOn();
      writer->Update();
    }
    if (!m_Options.overlay.empty())
    {
      WritePicture(Overlay(), pending.Reserve(m_Options.overlay));
    }
    if (!m_Options.render.empty())
    {
      Render(pending.Reserve(m_Options.render));
    }
    if (!m_Options.cellsOut.empty())
    {
      std::ofstream out(pending.Reserve(m_Options.cellsOut));
      out << CellsJsonDocument(m_CellFilter->GetCells(),
                               m_CellFilter->GetCellParents(),
                               m_CellFilter->GetBlendTightness(),
                               CellIntensityMeans(*m_CellFilter));
      if (!out)
      {
        throw std::runtime_error("cannot write " + m_Options.cellsOut);
      }
    }
    const double total = SecondsSince(start);
    if (!m_Options.report.empty())
    {
      std::ofstream out(pending.Reserve(m_Options.report));
      out << Report(total);
      if (!out)
      {
        throw std::runtime_error("cannot write " + m_Options.report);
      }
    }
    pending.Commit();
    if (m_Movie)
    {
      m_Movie->Keep();
    }
    if (!m_Options.quiet)
    {
      std::cerr << "tsurfaces: " << m_Evolution->GetDeformationSteps() << " deformation steps"
                << (m_Evolution->GetConverged() ? " (converged)" : " (stopped at --max-deformations)") << ", "
                << m_Measures.components << (D == 2 ? " contours" : " surfaces") << ", " << std::fixed
                << std::setprecision(2) << total << " s" << std::endl;
    }
  }

  std::string
  Report(double totalSeconds) const
  {
    const auto *       model = m_Evolution->GetModel();
    std::ostringstream json;
    json << "{\n";
    json << "  \"dimension\": " << D << ",\n";
    json << "  \"input\": " << JsonString(m_Options.input) << ",\n";
    json << "  \"tsurfaces_version\": " << JsonString(TSURFACES_VERSION)
         << ", \"itk_version\": " << JsonString(itk::Version::GetITKVersion()) << ",\n";
    json << "  \"command_line\": [";
    for (std::size_t a = 0; a < m_Options.commandLine.size(); ++a)
    {
      json << (a > 0 ? ", " : "") << JsonString(m_Options.commandLine[a]);
    }
    json << "],\n";
    json << "  \"cell_size\": " << JsonNumber(m_CellSize) << ",\n";
    json << "  \"resolution_levels\": { \"requested\": " << m_Options.levels
         << ", \"started_on_level\": " << m_Evolution->GetStartLevel() << ", \"levels\": [";
    for (const auto & level : m_Evolution->GetLevels())
    {
      json << (&level == &m_Evolution->GetLevels().front() ? "" : ", ")
           << "{ \"cell_size\": " << JsonNumber(level.CellSize) << ", \"deformation_steps\": " << level.DeformationSteps
           << ", \"elements\": " << level.Elements << ", \"start_seconds\": " << JsonNumber(level.StartSeconds)
           << ", \"evolution_seconds\": " << JsonNumber(level.EvolutionSeconds) << " }";
    }
    json << "], \"mesh_and_label_seconds\": " << JsonNumber(m_Evolution->GetOutputSeconds() + m_LabelSeconds)
         << " },\n";
    json << "  \"deformation_steps\": " << m_Evolution->GetDeformationSteps() << ",\n";
    json << "  \"converged\": " << (m_Evolution->GetConverged() ? "true" : "false") << ",\n";
    json << "  \"seconds\": { \"total\": " << JsonNumber(totalSeconds)
         << ", \"evolution\": " << JsonNumber(m_EvolutionSeconds) << ", \"reading\": " << JsonNumber(m_ReadSeconds)
         << ", \"force_images\": " << JsonNumber(m_FiltersSeconds) << ", \"cells\": " << JsonNumber(m_CellsSeconds)
         << ", \"outputs\": "
         << JsonNumber(totalSeconds - m_ReadSeconds - m_FiltersSeconds - m_CellsSeconds - m_EvolutionSeconds)
         << " },\n";
    // The estimate with the most nodes the model had; the peak is the process's so far (the outputs are written).
    const double mostNodes = std::max(m_MostNodes, static_cast<double>(model->GetNumberOfNodes()));
    json << "  \"memory\": { \"image_sized_mib\": " << JsonNumber(std::ceil(m_FixedBytes / BytesPerMebibyte))
         << ", \"estimate_mib\": "
         << JsonNumber(std::ceil((m_FixedBytes + MemoryCosts::BytesPerNode * mostNodes) / BytesPerMebibyte))
         << ", \"peak_mib\": " << JsonNumber(std::ceil(PeakResidentBytes() / BytesPerMebibyte))
         << ", \"limit_mib\": " << JsonNumber(std::floor(m_Budget.LimitBytes() / BytesPerMebibyte))
         << ", \"limit_given\": " << (m_Budget.Given() ? "true" : "false") << " },\n";
    json << "  \"nodes\": " << model->GetNumberOfNodes() << ",\n";
    json << "  \"elements\": " << model->GetNumberOfElements() << ",\n";
    json << "  \"components\": " << m_Measures.components << ",\n";
    if constexpr (D == 2)
    {
      json << "  \"contours\": " << m_Measures.components << ",\n";
      json << "  \"holes\": " << m_Measures.holes << ",\n";
      json << "  \"area\": " << JsonNumber(m_Measures.measure) << ",\n";
      json << "  \"perimeter\": " << JsonNumber(m_Measures.boundaryMeasure) << ",\n";
    }
    else
    {
      json << "  \"euler_characteristic\": " << m_Measures.eulerCharacteristic << ",\n";
      json << "  \"genus\": " << m_Measures.holes << ",\n";
      json << "  \"volume\": " << JsonNumber(m_Measures.measure) << ",\n";
      json << "  \"surface_area\": " << JsonNumber(m_Measures.boundaryMeasure) << ",\n";
    }
    if (!m_ModelMeasures.empty())
    {
      json << "  \"models\": [";
      for (const auto & [identifier, measures] : m_ModelMeasures)
      {
        json << (identifier == m_ModelMeasures.front().first ? "" : ", ") << "{ \"identifier\": " << identifier
             << ", \"components\": " << measures.components << (D == 2 ? ", \"holes\": " : ", \"genus\": ")
             << measures.holes << (D == 2 ? ", \"area\": " : ", \"volume\": ") << JsonNumber(measures.measure) << " }";
      }
      json << "],\n";
    }
    json << "  \"closed_manifold_oriented\": "
         << (m_Measures.closed && m_Measures.manifold && m_Measures.oriented ? "true" : "false") << ",\n";
    json << "  \"clamped_node_steps\": " << m_Evolution->GetClampedNodeSteps() << ",\n";
    json << "  \"intensity_model\": { ";
    if (m_Options.threshold)
    {
      json << "\"type\": \"threshold\", \"threshold\": " << JsonNumber(*m_Options.threshold);
    }
    else
    {
      json << "\"type\": \"statistics\", \"mean\": " << JsonNumber(m_Speed->GetMean())
           << ", \"stddev\": " << JsonNumber(m_Speed->GetStandardDeviation()) << ", \"k\": " << JsonNumber(m_Options.k)
           << ", \"estimated\": " << (m_Options.estimateStatistics ? "true" : "false")
           << ", \"adaptive_statistics_radius\": " << JsonNumber(m_Options.adaptiveStatisticsRadius)
           << ", \"adaptive_statistics_rounds\": " << m_Speed->GetAdaptiveStatisticsRounds();
    }
    json << " },\n";
    WriteForces(json);
    json << "  \"parameters\": { \"edge_weight\": " << JsonNumber(m_Options.edgeWeight)
         << ", \"inflation\": " << JsonNumber(m_Options.inflation) << ", \"tension\": " << JsonNumber(m_Options.tension)
         << ", \"rigidity\": " << JsonNumber(m_Options.rigidity) << ", \"damping\": " << JsonNumber(m_Options.damping)
         << ", \"time_step\": " << JsonNumber(m_Options.timeStep) << ", \"steps\": " << m_Options.steps
         << ", \"edge_sigma\": " << JsonNumber(m_EdgeSigma) << ", \"intensity_sigma\": " << JsonNumber(m_IntensitySigma)
         << ", \"seed_radius\": " << JsonNumber(m_SeedRadius) << ", \"max_deformations\": " << m_Options.maxDeformations
         << ", \"freeze\": " << m_Options.freeze << ", \"levels\": " << m_Options.levels
         << ", \"refined_freeze\": " << m_Options.refinedFreeze
         << ", \"freeze_motion\": " << JsonNumber(m_Options.freezeMotion) << ", \"topology\": \"" << m_Options.topology
         << "\", \"forbidden_spheres\": " << m_Options.forbiddenSpheres.size()
         << ", \"forbidden_mask\": " << JsonString(m_Options.forbiddenMask)
         << ", \"springs\": " << m_Options.springs.size() << ", \"pins\": " << m_Options.pins.size()
         << ", \"volcanos\": " << m_Options.volcanos.size()
         << ", \"fixed_polygon\": " << (m_Options.fixedPolygon ? "true" : "false")
         << ", \"fixed_points\": " << m_Options.fixedPoints.size() << ", \"models\": \"" << m_Options.models
         << "\", \"opposing_edge_force\": \"" << m_Options.opposingEdgeForce
         << "\", \"retreat_power\": " << JsonNumber(m_Options.retreatPower)
         << ", \"shrink\": " << (m_Options.shrink ? "true" : "false") << ", \"seeds\": " << m_Seeds.size() << " },\n";
    if (!m_Options.fixedPoints.empty())
    {
      // Each point and the result's distance from it before it became a vertex.
      json << "  \"fixed_points\": [";
      const auto & distances = m_Evolution->GetFixedPointDistances();
      for (std::size_t i = 0; i < distances.size(); ++i)
      {
        json << (i ? ", " : "") << "{\"point\": [";
        for (unsigned int axis = 0; axis < D; ++axis)
        {
          json << (axis ? ", " : "") << JsonNumber(m_Options.fixedPoints[i][axis]);
        }
        json << "], \"distance\": " << JsonNumber(distances[i]) << "}";
      }
      json << "],\n";
    }
    if (m_CellFilter)
    {
      const auto abnormality = ShapeAbnormality();
      json << "  \"cells\": "
           << CellListJson(
                m_CellFilter->GetCells(), m_CellFilter->GetCellParents(), "    ", CellIntensityMeans(*m_CellFilter))
           << ",\n  \"shape_abnormality\": { \"mean\": " << JsonNumber(abnormality.first)
           << ", \"max\": " << JsonNumber(abnormality.second) << " },\n";
    }
    if (m_Options.seedGrid > 0.0)
    {
      json << "  \"seed_grid\": { \"spacing\": " << JsonNumber(m_Options.seedGrid)
           << ", \"seeds_kept\": " << m_Evolution->GetSeedsOfLastRun().size() << " },\n";
    }
    // Each seed ball as seeded: the seed radius, or smaller where the ball did not fit its structure.
    json << "  \"fitted_seed_radii\": [";
    const auto & fitted = m_Evolution->GetFittedSeedRadii();
    for (std::size_t s = 0; s < fitted.size(); ++s)
    {
      json << (s > 0 ? ", " : "") << JsonNumber(fitted[s]);
    }
    json << "]\n";
    json << "}\n";
    return json.str();
  }

  /** 2D: the contours over the image. 3D: three orthogonal slices through the model's centre, side by side, with
   * the model's cross-sections outlined; a tint per model (separate models, the first blue), forbidden zones red,
   * the blended cells' outline magenta (--cells). */
  RGBImage::Pointer
  Overlay() const
  {
    typename ImageType::IndexType centre;
    ModelCentre(centre);
    const auto & constraints = m_Evolution->GetConstraints();
    return DrawOverlay(
      m_Image.GetPointer(),
      m_Evolution->GetLabelImage(),
      centre,
      ModelTints(),
      [&constraints](const PointType & point, double grey, RGBPixel & colour) {
        if (constraints.IsForbidden(point))
        {
          colour.Set(static_cast<unsigned char>(0.5 * grey + 110), 0, 0);
        }
      },
      m_CellFilter ? m_CellFilter->GetOutput() : nullptr);
  }

  /** --render: the 3D surface over the image's three slices through the model's centre (CheckVtkOutputs() has
   * refused it without VTK, in 2D and without a display). */
  void
  Render([[maybe_unused]] const std::string & path) const
  {
    if constexpr (D == 3)
    {
      typename ImageType::IndexType centre;
      ModelCentre(centre);
      RenderSurfaceWithVtk(m_Evolution->GetOutput(), m_Image.GetPointer(), centre, path);
    }
  }

  /** The tint of each model's voxels in the pictures (separate models: the first blue). */
  static std::vector<std::array<unsigned char, 3>>
  ModelTints()
  {
    return { { 0, 50, 76 }, { 76, 40, 0 }, { 20, 76, 20 }, { 76, 0, 60 } };
  }

  /** The voxel nearest the centroid of the model's nodes. */
  void
  ModelCentre(typename ImageType::IndexType & centre) const
  {
    const auto * mesh = m_Evolution->GetOutput();
    PointType    centroid;
    centroid.Fill(0.0);
    for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
    {
      for (unsigned int axis = 0; axis < D; ++axis)
      {
        centroid[axis] += it.Value()[axis] / mesh->GetNumberOfPoints();
      }
    }
    m_Image->TransformPhysicalPointToIndex(centroid, centre);
    const auto region = m_Image->GetLargestPossibleRegion();
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      centre[axis] = std::min<long>(std::max<long>(centre[axis], region.GetIndex(axis)),
                                    region.GetIndex(axis) + region.GetSize(axis) - 1);
    }
  }

  const Options &      m_Options;
  const MemoryBudget & m_Budget;
  double               m_FixedBytes{ 0.0 };
  /** The most nodes the model had at the end of a deformation step. */
  double                                m_MostNodes{ 0.0 };
  typename ImageType::Pointer           m_Image;
  typename FloatImageType::Pointer      m_FloatInput;
  itk::ProcessObject::Pointer           m_FloatCast;
  typename LabelImageType::Pointer      m_SeedMask;
  std::vector<PointType>                m_Seeds;
  std::unique_ptr<MovieFrames>          m_Movie;
  typename LabelImageType::Pointer      m_MovieLabels;
  typename ImageType::IndexType         m_MovieCentre{};
  unsigned int                          m_MovieSteps{ 0 };
  double                                m_SmallestSpacing{ 1.0 };
  double                                m_CellSize{ 1.0 };
  double                                m_SeedRadius{ 2.0 };
  double                                m_EdgeSigma{ 1.0 };
  double                                m_IntensitySigma{ 0.0 };
  double                                m_EvolutionSeconds{ 0.0 };
  double                                m_ReadSeconds{ 0.0 };
  double                                m_FiltersSeconds{ 0.0 };
  typename SpeedFilterType::Pointer     m_Speed;
  typename EdgeFilterType::Pointer      m_Edge;
  typename ForcesType::Pointer          m_Forces;
  typename ImageType::RegionType        m_NormalizationWindow;
  typename EvolutionFilterType::Pointer m_Evolution;
  typename LabelImageType::Pointer      m_ForbiddenMask;
  typename CellFilterType::Pointer      m_CellFilter;
  SlicerProgress                        m_SlicerProgress{ false };
  typename FloatImageType::Pointer      m_CellSpeed;
  std::unique_ptr<BlendType>            m_Blend;
  double                                m_CellsSeconds{ 0.0 };
  Measures                              m_Measures;
  /** Each model's identifier and measures, with --models separate. */
  std::vector<std::pair<unsigned int, Measures>> m_ModelMeasures;
  /** With LabelsInInputBuffer(): the input holding the labels, and the seconds their rasterisation took. */
  typename LabelImageType::Pointer m_Labels{};
  double                           m_LabelSeconds{ 0.0 };
};

/** A command line the parser refused: an empty message asks for the usage (`--help`, exit 0), any other is one
 * line on stderr followed by the usage, exit 2. */
inline int
ReportCommandLineError(const UsageError & error)
{
  if (std::string(error.what()).empty())
  {
    std::cout << UsageText();
    return 0;
  }
  std::cerr << "tsurfaces: " << error.what() << "\n" << UsageText();
  return 2;
}

/** `tsurfaces parameters [--markdown | --list]`: the parameter table on stdout. */
inline int
PrintParameters(int argc, char * argv[])
{
  try
  {
    WriteParameterTable(std::cout, ParseParametersCommand(argc, argv));
    return 0;
  }
  catch (const UsageError & error)
  {
    return ReportCommandLineError(error);
  }
}

/** The file's pixel type when the run keeps it in memory as it is (8- and 16-bit integers, where force tiles will
 * serve the run), else UNKNOWNCOMPONENTTYPE: floats. Tiles serve a run from seed points whose window (one seed's, a
 * lower bound before the seeds are read) holds less than half the image, or --forces tiles; elsewhere the
 * whole-image filters need floats, and a narrow copy beside them would only add memory. */
inline itk::IOComponentEnum
KeptPixelType(const ImageShape & shape, const Options & options)
{
  using IOComponent = itk::IOComponentEnum;
  const bool narrow = shape.pixelType == IOComponent::UCHAR || shape.pixelType == IOComponent::SHORT ||
                      shape.pixelType == IOComponent::USHORT;
  const bool tiles =
    UsesForceTiles(options) &&
    (options.forces || (StartsFromSeedPoints(options) &&
                        2.0 * NormalizationWindowPixels(options, shape.dimension) < static_cast<double>(shape.pixels)));
  return narrow && tiles ? shape.pixelType : IOComponent::UNKNOWNCOMPONENTTYPE;
}

/** The bytes a pixel of the kept type takes (floats: 4). */
inline double
KeptPixelBytes(itk::IOComponentEnum kept)
{
  using IOComponent = itk::IOComponentEnum;
  return kept == IOComponent::UCHAR ? 1.0 : (kept == IOComponent::SHORT || kept == IOComponent::USHORT ? 2.0 : 4.0);
}

/** Runs a segmentation whose outputs are written, and keeps its objects when it succeeds: the process ends next,
 * and the system takes their memory back at once, where destroying them freed the mesh's cells one by one (the T1
 * volume's 322 000 triangles: 14 ms; the 96^3 sphere's 93 000: 3 ms). They stay reachable from here, so the
 * sanitizer builds' leak checker does not count them. A run that fails destroys them on the way out. */
template <typename TSegmentation>
void
RunAndKeep(const Options & options, const MemoryBudget & budget, double fixedBytes)
{
  static TSegmentation * kept = nullptr;
  auto                   segmentation = std::make_unique<TSegmentation>(options, budget, fixedBytes);
  segmentation->Run();
  kept = segmentation.release();
}

/** A segmentation of the image's dimension with its pixels kept as `kept` (KeptPixelType()). */
template <unsigned int D>
void
RunSegmentation(const Options & options, const MemoryBudget & budget, double fixedBytes, itk::IOComponentEnum kept)
{
  using IOComponent = itk::IOComponentEnum;
  switch (kept)
  {
    case IOComponent::UCHAR:
      RunAndKeep<Segmentation<D, unsigned char>>(options, budget, fixedBytes);
      break;
    case IOComponent::SHORT:
      RunAndKeep<Segmentation<D, short>>(options, budget, fixedBytes);
      break;
    case IOComponent::USHORT:
      RunAndKeep<Segmentation<D, unsigned short>>(options, budget, fixedBytes);
      break;
    default:
      RunAndKeep<Segmentation<D>>(options, budget, fixedBytes);
      break;
  }
}

} // namespace tsurfaces

int
main(int argc, char * argv[])
{
  using namespace tsurfaces;
  InterruptCleanup::Install();
  RegisterFileFormats();
  // The cells and approximate commands answer their own --help (TSurfacesCellsCommand.h,
  // TSurfacesApproximateCommand.h).
  if (argc >= 2 && std::string(argv[1]) == "cells")
  {
    return RunCellsCommand(argc, argv);
  }
  if (argc >= 2 && std::string(argv[1]) == "approximate")
  {
    return RunApproximateCommand(argc, argv);
  }
  // --help or -h anywhere, and --version, answer before anything else is read.
  for (int a = 1; a < argc; ++a)
  {
    const std::string argument = argv[a];
    if (argument == "--help" || argument == "-h")
    {
      std::cout << UsageText();
      return 0;
    }
    if (argument == "--xml")
    {
      std::cout << SlicerDescriptionXml(TSURFACES_VERSION);
      return 0;
    }
    if (argument == "--version")
    {
      std::cout << "tsurfaces " << TSURFACES_VERSION << " (ITK " << itk::Version::GetITKVersion() << VtkVersionText()
                << ")\n";
      return 0;
    }
  }
  if (argc >= 2 && std::string(argv[1]) == "parameters")
  {
    return PrintParameters(argc, argv);
  }
  Options options;
  try
  {
    options = ParseCommandLine(argc, argv);
  }
  catch (const UsageError & error)
  {
    return ReportCommandLineError(error);
  }
  // Usage errors found after parsing (a seed of the wrong dimension) do not repeat the usage text.
  return RunReportingErrors("tsurfaces", "", [&]() -> int {
    CheckOutputFolders(SegmentOutputFiles(options));
    if (options.threads > 0)
    {
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(options.threads);
    }
    const ImageShape shape = CheckedImageShape(options.input, options.series);
    CheckCellSizeAgainstImage(options.cellSize, shape);
    CheckVtkOutputs(options, shape.dimension);
    CheckMeshExtension(options.mesh, shape.dimension == 2);
    CheckLabelImageFormat(options.label);
    const MemoryBudget budget(options.memoryLimit);
    // A file of 8- or 16-bit integers keeps its type where force tiles serve the run (see Segmentation).
    const auto   kept = KeptPixelType(shape, options);
    const double fixedBytes =
      (UsesForceTiles(options)
         ? TiledSegmentationFixedBytes(static_cast<double>(shape.pixels),
                                       NormalizationWindowPixels(options, shape.dimension),
                                       KeptPixelBytes(kept))
         : SegmentationFixedBytes(static_cast<double>(shape.pixels), shape.GridVertices(options.cellSize))) +
      (options.cellStatistics == "adapt" ? MemoryCosts::AdaptedCellBytesPerPixel * static_cast<double>(shape.pixels)
                                         : 0.0) -
      (NeedsOwnLabelImage(options, kept == itk::IOComponentEnum::UCHAR) ? 0.0 : static_cast<double>(shape.pixels));
    budget.Require(fixedBytes, "a run on the " + std::to_string(shape.pixels) + " pixels of " + options.input);
    PrepareProcessMemory();
    // The image-sized buffers are written first: the wait for the reading child faults their pages in, at most
    // 64 MiB of them (with force tiles the estimate is a bound that most runs stay far below).
    HeapBytesToPrefault() =
      static_cast<std::size_t>(std::min(std::max(fixedBytes - MemoryCosts::BaseBytes, 0.0), 64.0 * BytesPerMebibyte));
    StartThreadPool();
    const unsigned int dimension = shape.dimension;
    if (dimension == 2)
    {
      RunSegmentation<2>(options, budget, fixedBytes, kept);
    }
    else if (dimension == 3)
    {
      RunSegmentation<3>(options, budget, fixedBytes, kept);
    }
    else
    {
      throw std::runtime_error("the image " + options.input + " is " + std::to_string(dimension) +
                               "D; tsurfaces segments 2D and 3D images");
    }
    return 0;
  });
}
