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

// The ITK peers of the side-by-side comparison (benchmarks/compare_peers.py), run on the same input,
// the same seeds and the same intensity model as the `tsurfaces` tool:
//
//   TSurfacesPeers threshold-levelset INPUT LABEL --seed X,Y[,Z] [--seed ...] --seed-radius R
//       (--lower L --upper U | --mean M --stddev S [--k K])
//       [--propagation 1] [--curvature 1] [--iterations N] [--max-rms E] [--threads T]
//       [--stall-interval 25] [--stall-tolerance 2] [--stall-fraction 1e-4]
//   TSurfacesPeers geodesic-levelset INPUT LABEL --seed ... --seed-radius R --sigma S
//       (--alpha A --beta B | --edge-gradient K1) [--propagation 2] [--curvature 1] [--advection 1]
//       [--diffusion-iterations 5] [--iterations N] [--max-rms E] [--threads T] [--stall-...]
//       [--feature-output SPEED_IMAGE]
//   TSurfacesPeers shi-levelset INPUT LABEL --seed ... --seed-radius R (--lower L --upper U | --mean M --stddev S
//       [--k K]) [--iterations N] [--stall-interval 25] [--stall-tolerance 2] [--stall-fraction 1e-4]
//   TSurfacesPeers connected-threshold INPUT LABEL --seed ... --seed-radius R (--lower L --upper U | --mean M
//       --stddev S [--k K])
//   TSurfacesPeers shape-prior-levelset INPUT LABEL --seed ... --seed-radius R --mean-shape IMAGE
//       --modes N --mode-pattern PATTERN [--start X,Y] [--sigma 1] [--propagation 0.5]
//       [--shape-prior-scaling 0.02] [--curvature 1] [--advection 1] [--iterations N] [--max-rms E] ...
//   TSurfacesPeers info INPUT [--seed ...]
//
// threshold-levelset: itk::ThresholdSegmentationLevelSetImageFilter with thresholds [L, U] (or
//   M -/+ K S), the scalings of the ITK Software Guide's example (propagation 1, curvature 1).
// geodesic-levelset: the ITK Software Guide's geodesic active contour pipeline:
//   CurvatureAnisotropicDiffusionImageFilter (5 iterations, conductance 9; 0 iterations skips it) ->
//   GradientMagnitudeRecursiveGaussianImageFilter (sigma, physical units) -> SigmoidImageFilter (alpha,
//   beta, output [0, 1]) -> GeodesicActiveContourLevelSetImageFilter (propagation 2, curvature 1,
//   advection 1 by default, as in the Guide). With --edge-gradient K1 instead of --alpha/--beta, the
//   sigmoid follows the Guide's rule alpha = -(K1 - K2) / 6, beta = (K1 + K2) / 2, with K2 the mean
//   gradient magnitude inside the seed balls.
// shi-levelset: Shi and Karl's sparse level set of ITK's LevelSetsv4 (ShiSparseLevelSetImage, its
//   LevelSetEvolution), driven by their own rule: a term whose value is the speed F = +1 inside the
//   thresholds and -1 outside (Shi's update moves the outer layer in where the update is negative, so the
//   term's value is -F). It starts from the seed balls' binary image, and stops every --stall-interval
//   iterations when at most max(--stall-tolerance, --stall-fraction x inside voxels) points of its inner
//   layer changed at two checks in a row (the inside set holds still), or at --iterations.
// connected-threshold: ITK's ConnectedThresholdImageFilter over the same thresholds from the seeds' voxels, the
//   floor of region-driven segmentation (a flood fill: it leaks and keeps noise holes); --seed-radius is
//   required like the others' but unused.
// shape-prior-levelset (2D): the ITK Software Guide's shape-guided geodesic active contour
//   (GeodesicActiveContourShapePriorLevelSetImageFilter): the same diffusion and gradient magnitude, the
//   feature image 1 / (1 + |grad|) (BoundedReciprocalImageFilter), a PCA shape model (the mean signed
//   distance image and N mode images, PATTERN a printf pattern of the mode index, standard deviations
//   1) under a rigid 2D transform, the MAP cost with the Guide's weights (contour 1, image 20, shape 1,
//   pose 1) optimised by the Guide's (1+1) evolutionary optimiser (its seed, scales and radii). --start
//   is the shape's initial translation in the Guide's frame (the image centred on the origin); the
//   transform turns about the image's centre, so the Guide's figures mean the same on the input's own
//   geometry, and the label lies on the input's grid like the others.
// All start from the signed distance to the seed balls, computed exactly in physical space
// (phi(x) = min_s |x - s| - R, negative inside), and run until the RMS change of an iteration falls
// below --max-rms or --iterations is reached. The label is 1 where the final level set is <= 0, on the
// input image's grid (same size, origin, spacing and direction).
// info: prints the geometry of INPUT and the continuous indices of the seeds (for the Python peers).
//
// The last line of stdout is one JSON object: seconds (wall time of the segmentation, from the initial
// level set to the thresholded output; reading and writing excluded), iterations, the final RMS change
// and how the run stopped: "rms" (ITK's rule, the RMS change of an iteration below --max-rms),
// "stalled" (every --stall-interval iterations the inside set is compared with the previous check; it
// stops when at most max(--stall-tolerance, --stall-fraction x inside voxels) voxels changed at two
// checks in a row; on noisy images the RMS change of the active layer stays well above any small
// --max-rms after the front has stopped) or "iterations" (the cap: not converged).
// Errors: one line on stderr, exit code 2 for usage errors, 1 for failures.

#include "TSurfacesJson.h"
#include "TSurfacesProgram.h"
#include "TSurfacesProcessSetup.h"
#include "itkBinaryThresholdImageFilter.h"
#include "itkBoundedReciprocalImageFilter.h"
#include "itkEuler2DTransform.h"
#include "itkGeodesicActiveContourShapePriorLevelSetImageFilter.h"
#include "itkNormalVariateGenerator.h"
#include "itkOnePlusOneEvolutionaryOptimizer.h"
#include "itkPCAShapeSignedDistanceFunction.h"
#include "itkShapePriorMAPCostFunction.h"
#include "itkCurvatureAnisotropicDiffusionImageFilter.h"
#include "itkGeodesicActiveContourLevelSetImageFilter.h"
#include "itkGradientMagnitudeRecursiveGaussianImageFilter.h"
#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkBinaryImageToLevelSetImageAdaptor.h"
#include "itkConnectedThresholdImageFilter.h"
#include "itkLabelMapToLabelImageFilter.h"
#include "itkLevelSetContainer.h"
#include "itkLevelSetEquationContainer.h"
#include "itkLevelSetEquationTermBase.h"
#include "itkLevelSetEquationTermContainer.h"
#include "itkLevelSetEvolution.h"
#include "itkLevelSetEvolutionStoppingCriterion.h"
#include "itkShiSparseLevelSetImage.h"
#include "itkMultiThreaderBase.h"
#include "itkSigmoidImageFilter.h"
#include "itkThresholdSegmentationLevelSetImageFilter.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <algorithm>
#include <iterator>
#include <vector>

namespace
{
using tsurfaces::JsonNumber;

using tsurfaces::UsageError;

constexpr const char * UsageText =
  "usage:\n"
  "  TSurfacesPeers threshold-levelset INPUT LABEL --seed X,Y[,Z] [--seed ...] --seed-radius R\n"
  "      (--lower L --upper U | --mean M --stddev S [--k K])\n"
  "      [--propagation 1] [--curvature 1] [--iterations N] [--max-rms E] [--threads T]\n"
  "      [--stall-interval 25] [--stall-tolerance 2] [--stall-fraction 1e-4]\n"
  "  TSurfacesPeers geodesic-levelset INPUT LABEL --seed ... --seed-radius R [--sigma 1]\n"
  "      (--alpha A --beta B | --edge-gradient K1) [--propagation 2] [--curvature 1] [--advection 1]\n"
  "      [--diffusion-iterations 5] [--conductance 9] [--iterations N] [--max-rms E] [--threads T]\n"
  "      [--stall-interval 25] [--stall-tolerance 2] [--stall-fraction 1e-4] [--feature-output IMAGE]\n"
  "  TSurfacesPeers shi-levelset INPUT LABEL --seed ... --seed-radius R (--lower L --upper U | --mean M --stddev S\n"
  "      [--k K]) [--iterations N] [--stall-interval 25] [--stall-tolerance 2] [--stall-fraction 1e-4] [--threads T]\n"
  "  TSurfacesPeers connected-threshold INPUT LABEL --seed ... --seed-radius R (--lower L --upper U | --mean M\n"
  "      --stddev S [--k K])\n"
  "  TSurfacesPeers shape-prior-levelset INPUT LABEL --seed ... --seed-radius R --mean-shape IMAGE --modes N\n"
  "      --mode-pattern PATTERN [--start X,Y] [--sigma 1] [--propagation 0.5] [--shape-prior-scaling 0.02]\n"
  "      [--curvature 1] [--advection 1] [--diffusion-iterations 5] [--iterations N] [--max-rms E] [--threads T]\n"
  "  TSurfacesPeers info INPUT [--seed X,Y[,Z] ...]\n";

/** The command line after the subcommand: positional arguments, repeatable seeds, and `--name value`. */
struct Arguments
{
  std::string                        command;
  std::vector<std::string>           positional;
  std::vector<std::vector<double>>   seeds;
  std::map<std::string, std::string> options;

  bool
  Has(const std::string & name) const
  {
    return options.count(name) != 0;
  }

  double
  Number(const std::string & name) const
  {
    const auto found = options.find(name);
    if (found == options.end())
    {
      throw UsageError("missing --" + name);
    }
    return tsurfaces::ParseFiniteNumber(found->second, "--" + name);
  }

  double
  Number(const std::string & name, double fallback) const
  {
    return this->Has(name) ? this->Number(name) : fallback;
  }
};

std::vector<double>
ParseSeed(const std::string & text)
{
  std::vector<double> coordinates;
  std::stringstream   stream(text);
  std::string         item;
  while (std::getline(stream, item, ','))
  {
    coordinates.push_back(tsurfaces::ParseFiniteNumber(item, "--seed"));
  }
  if (coordinates.size() < 2 || coordinates.size() > 3)
  {
    throw UsageError("--seed needs 2 or 3 comma-separated coordinates, got \"" + text + "\"");
  }
  return coordinates;
}

Arguments
ParseArguments(int argc, char * argv[])
{
  if (argc < 2)
  {
    throw UsageError("missing subcommand");
  }
  Arguments arguments;
  arguments.command = argv[1];
  for (int i = 2; i < argc; ++i)
  {
    const std::string word = argv[i];
    if (word.size() > 2 && word.compare(0, 2, "--") == 0)
    {
      if (i + 1 >= argc)
      {
        throw UsageError(word + " needs a value");
      }
      const std::string name = word.substr(2);
      const std::string value = argv[++i];
      if (name == "seed")
      {
        arguments.seeds.push_back(ParseSeed(value));
      }
      else
      {
        arguments.options[name] = value;
      }
    }
    else
    {
      arguments.positional.push_back(word);
    }
  }
  return arguments;
}

std::string
JsonString(const std::string & text)
{
  std::string quoted = "\"";
  for (const char c : text)
  {
    if (c == '"' || c == '\\')
    {
      quoted += '\\';
    }
    quoted += c;
  }
  return quoted + "\"";
}

using Clock = std::chrono::steady_clock;

double
SecondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/** A level-set filter that also stops when its segmentation has stalled.
 *
 * ITK's filters stop when the RMS change of the level set in an iteration falls below
 * MaximumRMSError, or at NumberOfIterations. On noisy images the RMS change of the sparse field's
 * active layer does not fall to a small value once the front has stopped: values keep oscillating
 * around a fixed zero set. This adds a third rule: every StallInterval iterations the inside set
 * (level set <= 0) is compared with the one of the previous check; when at most
 * max(StallTolerance, StallFraction x inside voxels) voxels changed, twice in a row, the evolution has
 * stalled. A check is one pass over the output, a small fraction of the cost of the StallInterval
 * iterations between two checks. */
template <typename TBase>
class StallAwareLevelSet : public TBase
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(StallAwareLevelSet);
  using Self = StallAwareLevelSet;
  using Superclass = TBase;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  unsigned int StallInterval{ 25 };
  double       StallTolerance{ 2.0 };
  double       StallFraction{ 1e-4 };
  /** "rms", "iterations" or "stalled" once the evolution has stopped. */
  std::string         StopReason{};
  std::vector<size_t> ChangedVoxels{};
  size_t              InsideVoxels{ 0 };

protected:
  StallAwareLevelSet() = default;
  ~StallAwareLevelSet() override = default;

  bool
  Halt() override
  {
    const itk::IdentifierType elapsed = this->GetElapsedIterations();
    if (Superclass::Halt())
    {
      StopReason = elapsed >= this->GetNumberOfIterations() ? "iterations" : "rms";
      return true;
    }
    if (StallInterval == 0 || elapsed == 0 || elapsed % StallInterval != 0)
    {
      return false;
    }
    const auto * output = this->GetOutput();
    const size_t count = output->GetBufferedRegion().GetNumberOfPixels();
    const auto * values = output->GetBufferPointer();
    if (m_Inside.size() != count)
    {
      m_Inside.assign(count, 2); // 2: no previous check yet, every voxel counts as changed
    }
    size_t changed = 0;
    size_t inside = 0;
    for (size_t i = 0; i < count; ++i)
    {
      const unsigned char now = values[i] <= 0 ? 1 : 0;
      changed += now != m_Inside[i] ? 1 : 0;
      inside += now;
      m_Inside[i] = now;
    }
    ChangedVoxels.push_back(changed);
    InsideVoxels = inside;
    const double tolerance = std::max(StallTolerance, StallFraction * static_cast<double>(inside));
    m_QuietChecks = static_cast<double>(changed) <= tolerance ? m_QuietChecks + 1 : 0;
    if (m_QuietChecks >= 2)
    {
      StopReason = "stalled";
      return true;
    }
    return false;
  }

private:
  std::vector<unsigned char> m_Inside{};
  unsigned int               m_QuietChecks{ 0 };
};

/** Shi and Karl's speed as a LevelSetsv4 term: the value is -F, with F = +1 where lower <= I <= upper and -1
 * elsewhere (Shi's update moves an outer-layer point in where the update is negative, an inner one out where
 * it is positive). */
template <typename TInput, typename TLevelSetContainer>
class ThresholdSpeedTerm : public itk::LevelSetEquationTermBase<TInput, TLevelSetContainer>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ThresholdSpeedTerm);
  using Self = ThresholdSpeedTerm;
  using Superclass = itk::LevelSetEquationTermBase<TInput, TLevelSetContainer>;
  using Pointer = itk::SmartPointer<Self>;
  using LevelSetInputIndexType = typename Superclass::LevelSetInputIndexType;
  using LevelSetOutputRealType = typename Superclass::LevelSetOutputRealType;
  using LevelSetDataType = typename Superclass::LevelSetDataType;
  itkNewMacro(Self);

  double Lower{ 0.0 };
  double Upper{ 0.0 };

  void
  Update() override
  {}
  void
  InitializeParameters() override
  {
    this->SetUp();
  }
  void
  Initialize(const LevelSetInputIndexType &) override
  {}
  void
  UpdatePixel(const LevelSetInputIndexType &, const LevelSetOutputRealType &, const LevelSetOutputRealType &) override
  {}

protected:
  ThresholdSpeedTerm() { this->m_TermName = "Shi and Karl's threshold speed"; }
  ~ThresholdSpeedTerm() override = default;

  LevelSetOutputRealType
  Value(const LevelSetInputIndexType & index) override
  {
    const double intensity = this->m_Input->GetPixel(index);
    return intensity >= Lower && intensity <= Upper ? -1.0 : 1.0;
  }
  LevelSetOutputRealType
  Value(const LevelSetInputIndexType & index, const LevelSetDataType &) override
  {
    return this->Value(index);
  }
};

/** Stops Shi's evolution at the iteration cap, or when its inner layer (the voxels just inside the front) has held
 * still: every StallInterval iterations the layer is compared with the previous check's, and the evolution stops
 * when at most max(StallTolerance, StallFraction x inside voxels) of its points changed, twice in a row. */
template <typename TLevelSetContainer, typename TLevelSet>
class ShiStallCriterion : public itk::LevelSetEvolutionStoppingCriterion<TLevelSetContainer>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ShiStallCriterion);
  using Self = ShiStallCriterion;
  using Superclass = itk::LevelSetEvolutionStoppingCriterion<TLevelSetContainer>;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  const TLevelSet * LevelSet{ nullptr };
  unsigned int      StallInterval{ 25 };
  double            StallTolerance{ 2.0 };
  double            StallFraction{ 1e-4 };
  /** "iterations" or "stalled" once the evolution has stopped; the inner layer's changes at each check. */
  mutable std::string         StopReason{};
  mutable std::vector<size_t> ChangedVoxels{};
  mutable size_t              InsideVoxels{ 0 };

  bool
  IsSatisfied() const override
  {
    const auto iteration = this->m_CurrentIteration;
    if (iteration >= this->m_NumberOfIterations)
    {
      StopReason = "iterations";
      return true;
    }
    if (StallInterval == 0 || iteration == 0 || iteration % StallInterval != 0)
    {
      return false;
    }
    std::vector<typename TLevelSet::InputType> layer;
    for (const auto & point : LevelSet->GetLayer(TLevelSet::MinusOneLayer()))
    {
      layer.push_back(point.first);
    }
    std::vector<typename TLevelSet::InputType> changed;
    std::set_symmetric_difference(layer.begin(),
                                  layer.end(),
                                  m_Layer.begin(),
                                  m_Layer.end(),
                                  std::back_inserter(changed),
                                  itk::Functor::LexicographicCompare());
    m_Layer.swap(layer);
    const auto * labels = LevelSet->GetLabelMap();
    InsideVoxels = labels->GetLabelObject(TLevelSet::MinusThreeLayer())->Size() + m_Layer.size();
    ChangedVoxels.push_back(changed.size());
    const double tolerance = std::max(StallTolerance, StallFraction * static_cast<double>(InsideVoxels));
    m_QuietChecks = static_cast<double>(changed.size()) <= tolerance ? m_QuietChecks + 1 : 0;
    if (m_QuietChecks >= 2)
    {
      StopReason = "stalled";
      return true;
    }
    return false;
  }

  std::string
  GetDescription() const override
  {
    return "the iteration cap, or an inner layer that holds still";
  }

protected:
  ShiStallCriterion() = default;
  ~ShiStallCriterion() override = default;

private:
  mutable std::vector<typename TLevelSet::InputType> m_Layer{};
  mutable unsigned int                               m_QuietChecks{ 0 };
};

/** Everything one run produces, printed as the JSON line. */
struct RunRecord
{
  std::vector<std::pair<std::string, std::string>> fields;

  void
  Add(const std::string & key, double value)
  {
    fields.emplace_back(key, JsonNumber(value));
  }
  void
  AddText(const std::string & key, const std::string & value)
  {
    fields.emplace_back(key, JsonString(value));
  }
  void
  AddBool(const std::string & key, bool value)
  {
    fields.emplace_back(key, value ? "true" : "false");
  }
  void
  AddRaw(const std::string & key, const std::string & json)
  {
    fields.emplace_back(key, json);
  }

  std::string
  Json() const
  {
    std::string line = "{";
    for (size_t i = 0; i < fields.size(); ++i)
    {
      line += (i == 0 ? "" : ", ") + JsonString(fields[i].first) + ": " + fields[i].second;
    }
    return line + "}";
  }
};

template <unsigned int VDimension>
class PeerRunner
{
public:
  using RealImageType = itk::Image<float, VDimension>;
  using LabelImageType = itk::Image<unsigned char, VDimension>;
  using PointType = typename RealImageType::PointType;

  explicit PeerRunner(const Arguments & arguments) : m_Arguments(arguments)
  {
    if (m_Arguments.Has("threads"))
    {
      const auto threads = static_cast<itk::ThreadIdType>(m_Arguments.Number("threads"));
      if (threads < 1)
      {
        throw UsageError("--threads must be >= 1");
      }
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
      itk::MultiThreaderBase::SetGlobalMaximumNumberOfThreads(threads);
    }
    tsurfaces::StartThreadPool();
    for (const std::vector<double> & seed : m_Arguments.seeds)
    {
      if (seed.size() != VDimension)
      {
        throw UsageError("a seed has " + std::to_string(seed.size()) + " coordinates, the image is " +
                         std::to_string(VDimension) + "D");
      }
      PointType point;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        point[axis] = seed[axis];
      }
      m_Seeds.push_back(point);
    }
  }

  int
  Run()
  {
    const std::string & command = m_Arguments.command;
    if (command == "info")
    {
      return this->Info();
    }
    if (m_Arguments.positional.size() != 2)
    {
      throw UsageError(command + " needs INPUT and LABEL");
    }
    if (m_Seeds.empty())
    {
      throw UsageError(command + " needs at least one --seed");
    }
    m_Radius = m_Arguments.Number("seed-radius");
    if (!(m_Radius > 0.0))
    {
      throw UsageError("--seed-radius must be > 0");
    }
    this->ReadInput();
    this->CheckSeedsInside();
    m_Record.AddText("method", command);
    m_Record.Add("dimension", VDimension);
    m_Record.Add("threads", itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads());
    if (command == "threshold-levelset")
    {
      this->ThresholdLevelSet();
    }
    else if (command == "geodesic-levelset")
    {
      this->GeodesicLevelSet();
    }
    else if (command == "connected-threshold")
    {
      this->ConnectedThreshold();
    }
    else if (command == "shi-levelset")
    {
      this->ShiLevelSet();
    }
    else if (command == "shape-prior-levelset")
    {
      this->ShapePriorLevelSet();
    }
    else
    {
      throw UsageError("unknown subcommand \"" + command + "\"");
    }
    this->WriteLabel(m_Arguments.positional[1]);
    std::cout << m_Record.Json() << std::endl;
    return EXIT_SUCCESS;
  }

private:
  void
  ReadInput()
  {
    auto reader = itk::ImageFileReader<RealImageType>::New();
    reader->SetFileName(m_Arguments.positional[0]);
    reader->Update();
    m_Input = reader->GetOutput();
    m_Input->DisconnectPipeline();
  }

  void
  CheckSeedsInside() const
  {
    for (const PointType & seed : m_Seeds)
    {
      typename RealImageType::IndexType index;
      if (!m_Input->TransformPhysicalPointToIndex(seed, index))
      {
        std::ostringstream message;
        message << "seed " << seed << " lies outside the image";
        throw std::runtime_error(message.str());
      }
    }
  }

  /** phi(x) = min over seeds of |x - s| - R, in physical units, on the input's grid. */
  typename RealImageType::Pointer
  SeedLevelSet() const
  {
    auto levelSet = RealImageType::New();
    levelSet->CopyInformation(m_Input);
    levelSet->SetRegions(m_Input->GetLargestPossibleRegion());
    levelSet->Allocate();
    itk::ImageRegionIteratorWithIndex<RealImageType> it(levelSet, levelSet->GetLargestPossibleRegion());
    PointType                                        point;
    for (; !it.IsAtEnd(); ++it)
    {
      levelSet->TransformIndexToPhysicalPoint(it.GetIndex(), point);
      double nearest = std::numeric_limits<double>::infinity();
      for (const PointType & seed : m_Seeds)
      {
        nearest = std::min(nearest, point.EuclideanDistanceTo(seed));
      }
      it.Set(static_cast<float>(nearest - m_Radius));
    }
    return levelSet;
  }

  /** How a run stopped (StopReason "iterations" is the cap, not convergence), its stall rule and the changes the
   * rule saw at each check: the same fields for the ITK filters and for Shi's evolution. */
  template <typename TStopping>
  void
  RecordStopping(const TStopping & stopping)
  {
    m_Record.AddBool("converged", stopping.StopReason != "iterations");
    m_Record.AddText("stopped_by", stopping.StopReason);
    m_Record.Add("stall_interval", stopping.StallInterval);
    m_Record.Add("stall_tolerance", stopping.StallTolerance);
    m_Record.Add("stall_fraction", stopping.StallFraction);
    std::string history = "[";
    for (size_t i = 0; i < stopping.ChangedVoxels.size(); ++i)
    {
      history += (i == 0 ? "" : ", ") + std::to_string(stopping.ChangedVoxels[i]);
    }
    m_Record.AddRaw("changed_voxels_per_interval", history + "]");
  }

  /** Common settings of both level-set filters, then Update() and the record of the run. */
  template <typename TFilter>
  void
  Evolve(TFilter * filter, Clock::time_point start)
  {
    const auto   iterations = static_cast<itk::IdentifierType>(m_Arguments.Number("iterations", 20000));
    const double maximumRMS = m_Arguments.Number("max-rms", 0.002);
    filter->SetNumberOfIterations(iterations);
    filter->SetMaximumRMSError(maximumRMS);
    filter->SetIsoSurfaceValue(0.0);
    filter->StallInterval = static_cast<unsigned int>(m_Arguments.Number("stall-interval", 25));
    filter->StallTolerance = m_Arguments.Number("stall-tolerance", 2.0);
    filter->StallFraction = m_Arguments.Number("stall-fraction", 1e-4);
    const Clock::time_point evolutionStart = Clock::now();
    filter->Update();
    const double evolutionSeconds = SecondsSince(evolutionStart);

    auto inside = itk::BinaryThresholdImageFilter<RealImageType, LabelImageType>::New();
    inside->SetInput(filter->GetOutput());
    inside->SetLowerThreshold(itk::NumericTraits<float>::NonpositiveMin());
    inside->SetUpperThreshold(0.0f);
    inside->SetInsideValue(1);
    inside->SetOutsideValue(0);
    inside->Update();
    m_Label = inside->GetOutput();
    m_Label->DisconnectPipeline();
    const double seconds = SecondsSince(start);

    const itk::IdentifierType used = filter->GetElapsedIterations();
    m_Record.Add("seconds", seconds);
    m_Record.Add("seconds_evolution", evolutionSeconds);
    m_Record.Add("iterations", static_cast<double>(used));
    m_Record.Add("max_iterations", static_cast<double>(iterations));
    m_Record.Add("rms_change", filter->GetRMSChange());
    m_Record.Add("max_rms_error", maximumRMS);
    // Stopping on the RMS rule or on the stall rule is convergence; stopping on the cap is not.
    this->RecordStopping(*filter);
    m_Record.Add("propagation_scaling", filter->GetPropagationScaling());
    m_Record.Add("curvature_scaling", filter->GetCurvatureScaling());
    m_Record.Add("advection_scaling", filter->GetAdvectionScaling());
    m_Record.Add("inside_voxels", static_cast<double>(this->CountInside()));
  }

  /** [L, U] from --lower/--upper, or M -/+ K S from --mean/--stddev/--k (K 2.5 by default). */
  std::pair<double, double>
  Thresholds() const
  {
    double lower = 0.0;
    double upper = 0.0;
    if (m_Arguments.Has("lower") || m_Arguments.Has("upper"))
    {
      lower = m_Arguments.Number("lower");
      upper = m_Arguments.Number("upper");
    }
    else if (m_Arguments.Has("mean"))
    {
      const double mean = m_Arguments.Number("mean");
      const double spread = m_Arguments.Number("k", 2.5) * m_Arguments.Number("stddev");
      lower = mean - spread;
      upper = mean + spread;
    }
    else
    {
      throw UsageError(m_Arguments.command + " needs --lower/--upper or --mean/--stddev");
    }
    if (!(lower < upper))
    {
      throw UsageError("the lower threshold must be below the upper one");
    }
    return { lower, upper };
  }

  void
  ThresholdLevelSet()
  {
    const auto [lower, upper] = this->Thresholds();

    using FilterType = StallAwareLevelSet<itk::ThresholdSegmentationLevelSetImageFilter<RealImageType, RealImageType>>;
    const Clock::time_point start = Clock::now();
    auto                    filter = FilterType::New();
    filter->SetInput(this->SeedLevelSet());
    filter->SetFeatureImage(m_Input);
    filter->SetLowerThreshold(lower);
    filter->SetUpperThreshold(upper);
    filter->SetPropagationScaling(m_Arguments.Number("propagation", 1.0));
    filter->SetCurvatureScaling(m_Arguments.Number("curvature", 1.0));
    this->Evolve(filter.GetPointer(), start);
    m_Record.Add("lower_threshold", lower);
    m_Record.Add("upper_threshold", upper);
  }

  /** Shi and Karl's sparse level set (LevelSetsv4) with their threshold speed, from the seed balls. */
  void
  ShiLevelSet()
  {
    const auto [lower, upper] = this->Thresholds();
    using LevelSetType = itk::ShiSparseLevelSetImage<VDimension>;
    using ContainerType = itk::LevelSetContainer<itk::IdentifierType, LevelSetType>;
    using TermContainerType = itk::LevelSetEquationTermContainer<RealImageType, ContainerType>;
    using EquationContainerType = itk::LevelSetEquationContainer<TermContainerType>;
    using TermType = ThresholdSpeedTerm<RealImageType, ContainerType>;
    using CriterionType = ShiStallCriterion<ContainerType, LevelSetType>;

    const Clock::time_point start = Clock::now();
    auto                    adaptor = itk::BinaryImageToLevelSetImageAdaptor<LabelImageType, LevelSetType>::New();
    adaptor->SetInputImage(this->SeedBalls());
    adaptor->Initialize();
    typename LevelSetType::Pointer levelSet = adaptor->GetModifiableLevelSet();
    auto                           container = ContainerType::New();
    container->SetHeaviside(nullptr);
    container->AddLevelSet(0, levelSet);

    auto term = TermType::New();
    term->SetInput(m_Input);
    term->SetCoefficient(1.0);
    term->Lower = lower;
    term->Upper = upper;
    auto terms = TermContainerType::New();
    terms->SetLevelSetContainer(container);
    terms->SetInput(m_Input);
    terms->AddTerm(0, term);
    auto equations = EquationContainerType::New();
    equations->SetLevelSetContainer(container);
    equations->AddEquation(0, terms);

    auto criterion = CriterionType::New();
    criterion->SetNumberOfIterations(static_cast<itk::IdentifierType>(m_Arguments.Number("iterations", 20000)));
    criterion->LevelSet = levelSet;
    criterion->StallInterval = static_cast<unsigned int>(m_Arguments.Number("stall-interval", 25));
    criterion->StallTolerance = m_Arguments.Number("stall-tolerance", 2.0);
    criterion->StallFraction = m_Arguments.Number("stall-fraction", 1e-4);
    auto evolution = itk::LevelSetEvolution<EquationContainerType, LevelSetType>::New();
    evolution->SetEquationContainer(equations);
    evolution->SetStoppingCriterion(criterion);
    evolution->SetLevelSetContainer(container);
    const Clock::time_point evolutionStart = Clock::now();
    evolution->Update();
    const double evolutionSeconds = SecondsSince(evolutionStart);
    m_Label = this->InsideOf(levelSet.GetPointer());
    const double seconds = SecondsSince(start);

    m_Record.Add("seconds", seconds);
    m_Record.Add("seconds_evolution", evolutionSeconds);
    m_Record.Add("iterations", static_cast<double>(criterion->GetCurrentIteration()));
    m_Record.Add("max_iterations", static_cast<double>(criterion->GetNumberOfIterations()));
    this->RecordStopping(*criterion);
    m_Record.Add("inside_voxels", static_cast<double>(this->CountInside()));
    m_Record.Add("lower_threshold", lower);
    m_Record.Add("upper_threshold", upper);
  }

  /** The flood fill over [L, U] from the seeds' voxels. */
  void
  ConnectedThreshold()
  {
    const auto [lower, upper] = this->Thresholds();
    const Clock::time_point start = Clock::now();
    auto                    flood = itk::ConnectedThresholdImageFilter<RealImageType, LabelImageType>::New();
    flood->SetInput(m_Input);
    flood->SetLower(lower);
    flood->SetUpper(upper);
    flood->SetReplaceValue(1);
    for (const PointType & seed : m_Seeds)
    {
      typename RealImageType::IndexType index;
      m_Input->TransformPhysicalPointToIndex(seed, index);
      flood->AddSeed(index);
    }
    flood->Update();
    m_Label = flood->GetOutput();
    m_Label->DisconnectPipeline();
    m_Record.Add("seconds", SecondsSince(start));
    m_Record.Add("seconds_evolution", SecondsSince(start));
    m_Record.Add("iterations", 0);
    m_Record.AddBool("converged", true);
    m_Record.Add("inside_voxels", static_cast<double>(this->CountInside()));
    m_Record.Add("lower_threshold", lower);
    m_Record.Add("upper_threshold", upper);
  }

  /** 1 inside the seed balls (phi <= 0), 0 elsewhere, on the input's grid. */
  typename LabelImageType::Pointer
  SeedBalls() const
  {
    auto inside = itk::BinaryThresholdImageFilter<RealImageType, LabelImageType>::New();
    inside->SetInput(this->SeedLevelSet());
    inside->SetLowerThreshold(itk::NumericTraits<float>::NonpositiveMin());
    inside->SetUpperThreshold(0.0f);
    inside->SetInsideValue(1);
    inside->SetOutsideValue(0);
    inside->Update();
    typename LabelImageType::Pointer balls = inside->GetOutput();
    balls->DisconnectPipeline();
    return balls;
  }

  /** 1 where Shi's level set is negative (its interior and inner layer), on the input's grid. */
  template <typename TLevelSet>
  typename LabelImageType::Pointer
  InsideOf(const TLevelSet * levelSet) const
  {
    using LayerImageType = itk::Image<typename TLevelSet::LayerIdType, VDimension>;
    auto toImage = itk::LabelMapToLabelImageFilter<typename TLevelSet::LabelMapType, LayerImageType>::New();
    toImage->SetInput(levelSet->GetLabelMap());
    toImage->Update();
    auto label = LabelImageType::New();
    label->CopyInformation(m_Input);
    label->SetRegions(m_Input->GetLargestPossibleRegion());
    label->Allocate();
    itk::ImageRegionConstIterator<LayerImageType>     from(toImage->GetOutput(), label->GetLargestPossibleRegion());
    itk::ImageRegionIteratorWithIndex<LabelImageType> to(label, label->GetLargestPossibleRegion());
    for (; !to.IsAtEnd(); ++from, ++to)
    {
      to.Set(from.Get() < 0 ? 1 : 0);
    }
    return label;
  }

  size_t
  CountInside() const
  {
    size_t                                        count = 0;
    itk::ImageRegionConstIterator<LabelImageType> it(m_Label, m_Label->GetLargestPossibleRegion());
    for (; !it.IsAtEnd(); ++it)
    {
      count += it.Get() != 0 ? 1 : 0;
    }
    return count;
  }

  /** The alpha and beta of the sigmoid that maps the gradient magnitude to the speed image. */
  struct SigmoidParameters
  {
    double alpha{ 0.0 };
    double beta{ 0.0 };
  };

  /** The ITK Software Guide's geodesic active contour: diffusion, gradient magnitude, sigmoid, evolution. */
  void
  GeodesicLevelSet()
  {
    const double sigma = m_Arguments.Number("sigma", 1.0);
    const auto   diffusionIterations = static_cast<unsigned int>(m_Arguments.Number("diffusion-iterations", 5));
    const bool   fromEdgeGradient = m_Arguments.Has("edge-gradient");
    if (!fromEdgeGradient && !(m_Arguments.Has("alpha") && m_Arguments.Has("beta")))
    {
      throw UsageError("geodesic-levelset needs --alpha and --beta, or --edge-gradient");
    }

    const Clock::time_point               start = Clock::now();
    const typename RealImageType::Pointer levelSet = this->SeedLevelSet();
    const typename RealImageType::Pointer smoothed = this->AnisotropicDiffusion(diffusionIterations);
    const typename RealImageType::Pointer gradient = this->GradientMagnitude(smoothed, sigma);
    const SigmoidParameters               parameters =
      fromEdgeGradient ? this->SigmoidFromEdgeGradient(gradient, levelSet) : this->SigmoidFromArguments();
    const typename RealImageType::Pointer speed = this->Speed(gradient, parameters);
    const double                          preprocessingSeconds = SecondsSince(start);
    if (m_Arguments.Has("feature-output"))
    {
      this->WriteSpeed(speed, m_Arguments.options.at("feature-output"));
    }

    this->EvolveGeodesicActiveContour(levelSet, speed, start);
    m_Record.Add("seconds_preprocessing", preprocessingSeconds);
    m_Record.Add("sigma", sigma);
    m_Record.Add("alpha", parameters.alpha);
    m_Record.Add("beta", parameters.beta);
    m_Record.Add("diffusion_iterations", diffusionIterations);
  }

  /** The Guide's smoothing: CurvatureAnisotropicDiffusionImageFilter on the input (the input itself for 0
   * iterations). */
  typename RealImageType::Pointer
  AnisotropicDiffusion(unsigned int iterations) const
  {
    if (iterations == 0)
    {
      return m_Input;
    }
    // 5 iterations, conductance 9, time step 0.125 in 2D. The filter warns above 0.5 / 2^D whatever the
    // spacing; spacings below 1 lower the stable step further.
    double minimumSpacing = m_Input->GetSpacing()[0];
    for (unsigned int axis = 1; axis < VDimension; ++axis)
    {
      minimumSpacing = std::min(minimumSpacing, m_Input->GetSpacing()[axis]);
    }
    auto diffusion = itk::CurvatureAnisotropicDiffusionImageFilter<RealImageType, RealImageType>::New();
    diffusion->SetInput(m_Input);
    diffusion->SetNumberOfIterations(iterations);
    diffusion->SetConductanceParameter(m_Arguments.Number("conductance", 9.0));
    diffusion->SetTimeStep(std::min(1.0, minimumSpacing) * 0.5 / std::pow(2.0, VDimension));
    diffusion->Update();
    typename RealImageType::Pointer smoothed = diffusion->GetOutput();
    smoothed->DisconnectPipeline();
    return smoothed;
  }

  /** |grad (G_sigma * image)|, sigma in physical units. */
  static typename RealImageType::Pointer
  GradientMagnitude(const RealImageType * image, double sigma)
  {
    auto gradient = itk::GradientMagnitudeRecursiveGaussianImageFilter<RealImageType, RealImageType>::New();
    gradient->SetInput(image);
    gradient->SetSigma(sigma);
    gradient->Update();
    typename RealImageType::Pointer magnitude = gradient->GetOutput();
    magnitude->DisconnectPipeline();
    return magnitude;
  }

  /** The Guide's rule from --edge-gradient K1 (the gradient on the edges to stop at) and K2 (the mean
   * gradient inside the seed balls): alpha = -(K1 - K2) / 6, beta = (K1 + K2) / 2. Records K1 and K2. */
  SigmoidParameters
  SigmoidFromEdgeGradient(const RealImageType * gradient, const RealImageType * levelSet)
  {
    const double      edgeGradient = m_Arguments.Number("edge-gradient");
    const double      insideGradient = MeanInsideSeeds(gradient, levelSet);
    SigmoidParameters parameters;
    parameters.alpha = -(edgeGradient - insideGradient) / 6.0;
    parameters.beta = 0.5 * (edgeGradient + insideGradient);
    if (!(parameters.alpha < 0.0))
    {
      throw std::runtime_error("--edge-gradient " + JsonNumber(edgeGradient) +
                               " is not above the gradient inside the seeds (" + JsonNumber(insideGradient) + ")");
    }
    m_Record.Add("edge_gradient", edgeGradient);
    m_Record.Add("inside_gradient", insideGradient);
    return parameters;
  }

  SigmoidParameters
  SigmoidFromArguments() const
  {
    SigmoidParameters parameters;
    parameters.alpha = m_Arguments.Number("alpha");
    parameters.beta = m_Arguments.Number("beta");
    return parameters;
  }

  /** The mean of `image` over the voxels where the seed level set is <= 0 (0 when there are none). */
  static double
  MeanInsideSeeds(const RealImageType * image, const RealImageType * levelSet)
  {
    double                                       sum = 0.0;
    size_t                                       count = 0;
    itk::ImageRegionConstIterator<RealImageType> git(image, levelSet->GetLargestPossibleRegion());
    itk::ImageRegionConstIterator<RealImageType> lit(levelSet, levelSet->GetLargestPossibleRegion());
    for (; !git.IsAtEnd(); ++git, ++lit)
    {
      if (lit.Get() <= 0.0f)
      {
        sum += git.Get();
        ++count;
      }
    }
    return count > 0 ? sum / static_cast<double>(count) : 0.0;
  }

  /** The speed image: the sigmoid of the gradient magnitude, in [0, 1]. */
  static typename RealImageType::Pointer
  Speed(const RealImageType * gradient, const SigmoidParameters & parameters)
  {
    auto sigmoid = itk::SigmoidImageFilter<RealImageType, RealImageType>::New();
    sigmoid->SetInput(gradient);
    sigmoid->SetOutputMinimum(0.0f);
    sigmoid->SetOutputMaximum(1.0f);
    sigmoid->SetAlpha(parameters.alpha);
    sigmoid->SetBeta(parameters.beta);
    sigmoid->Update();
    typename RealImageType::Pointer speed = sigmoid->GetOutput();
    speed->DisconnectPipeline();
    return speed;
  }

  /** The Guide's shape-guided geodesic active contour (2D): diffusion, gradient magnitude, 1 / (1 + |grad|),
   * a PCA shape model under a rigid transform fitted by the MAP cost, evolution. */
  void
  ShapePriorLevelSet()
  {
    if constexpr (VDimension != 2)
    {
      throw UsageError("shape-prior-levelset is 2D only (the Guide's rigid 2D transform)");
    }
    else
    {
      const double sigma = m_Arguments.Number("sigma", 1.0);
      const auto   diffusionIterations = static_cast<unsigned int>(m_Arguments.Number("diffusion-iterations", 5));
      const auto   shape = this->PrincipalComponentShape();

      const Clock::time_point               start = Clock::now();
      const typename RealImageType::Pointer levelSet = this->SeedLevelSet();
      const typename RealImageType::Pointer smoothed = this->AnisotropicDiffusion(diffusionIterations);
      auto reciprocal = itk::BoundedReciprocalImageFilter<RealImageType, RealImageType>::New();
      reciprocal->SetInput(this->GradientMagnitude(smoothed, sigma));
      reciprocal->Update();
      const double preprocessingSeconds = SecondsSince(start);

      using FilterType =
        StallAwareLevelSet<itk::GeodesicActiveContourShapePriorLevelSetImageFilter<RealImageType, RealImageType>>;
      auto filter = FilterType::New();
      filter->SetInput(levelSet);
      filter->SetFeatureImage(reciprocal->GetOutput());
      filter->SetPropagationScaling(m_Arguments.Number("propagation", 0.5));
      filter->SetShapePriorScaling(m_Arguments.Number("shape-prior-scaling", 0.02));
      filter->SetCurvatureScaling(m_Arguments.Number("curvature", 1.0));
      filter->SetAdvectionScaling(m_Arguments.Number("advection", 1.0));
      filter->SetNumberOfLayers(4);
      filter->SetShapeFunction(shape);
      auto costFunction = this->ShapeCost(shape->GetNumberOfShapeParameters());
      filter->SetCostFunction(costFunction);
      auto generator = itk::Statistics::NormalVariateGenerator::New();
      filter->SetOptimizer(this->ShapeOptimizer(shape->GetNumberOfParameters(), generator));
      filter->SetInitialParameters(this->InitialShapeParameters(shape->GetNumberOfParameters()));
      this->Evolve(filter.GetPointer(), start);

      m_Record.Add("seconds_preprocessing", preprocessingSeconds);
      m_Record.Add("sigma", sigma);
      m_Record.Add("shape_prior_scaling", filter->GetShapePriorScaling());
      m_Record.Add("diffusion_iterations", diffusionIterations);
      const auto & fitted = filter->GetCurrentParameters();
      m_Record.AddRaw(
        "shape_parameters", "[" + [&]() {
          std::string text;
          for (unsigned int i = 0; i < fitted.size(); ++i)
          {
            text += (i == 0 ? "" : ", ") + JsonNumber(fitted[i]);
          }
          return text;
        }() + "]");
    }
  }

  using ShapeFunctionType = itk::PCAShapeSignedDistanceFunction<double, VDimension, RealImageType>;

  static typename RealImageType::Pointer
  ReadRealImage(const std::string & fileName)
  {
    auto reader = itk::ImageFileReader<RealImageType>::New();
    reader->SetFileName(fileName);
    reader->Update();
    typename RealImageType::Pointer image = reader->GetOutput();
    image->DisconnectPipeline();
    return image;
  }

  /** The mean shape and the mode images (unit standard deviations, as in the Guide), under a rigid
   * transform that turns about the input's centre. */
  typename ShapeFunctionType::Pointer
  PrincipalComponentShape() const
  {
    const double modes = m_Arguments.Number("modes");
    if (!(modes >= 1.0 && modes <= 50.0) || modes != std::floor(modes))
    {
      throw UsageError("--modes must be a whole number in [1, 50]");
    }
    const auto modeCount = static_cast<unsigned int>(modes);
    if (!m_Arguments.Has("mean-shape") || !m_Arguments.Has("mode-pattern"))
    {
      throw UsageError("shape-prior-levelset needs --mean-shape and --mode-pattern");
    }
    auto shape = ShapeFunctionType::New();
    shape->SetNumberOfPrincipalComponents(modeCount);
    shape->SetMeanImage(ReadRealImage(m_Arguments.options.at("mean-shape")));
    std::vector<typename RealImageType::Pointer> modeImages;
    const std::string &                          pattern = m_Arguments.options.at("mode-pattern");
    for (unsigned int mode = 0; mode < modeCount; ++mode)
    {
      std::vector<char> name(pattern.size() + 32);
      std::snprintf(name.data(), name.size(), pattern.c_str(), mode);
      modeImages.push_back(ReadRealImage(name.data()));
    }
    shape->SetPrincipalComponentImages(modeImages);
    typename ShapeFunctionType::ParametersType deviations(modeCount);
    deviations.Fill(1.0);
    shape->SetPrincipalComponentStandardDeviations(deviations);

    auto transform = itk::Euler2DTransform<double>::New();
    transform->SetCenter(this->InputCentre());
    shape->SetTransform(transform);
    return shape;
  }

  /** The physical centre of the input's pixel grid: the point that ITK's CenterImageOn moves to the origin. */
  PointType
  InputCentre() const
  {
    const auto                               size = m_Input->GetLargestPossibleRegion().GetSize();
    itk::ContinuousIndex<double, VDimension> middle;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      middle[axis] = 0.5 * (static_cast<double>(size[axis]) - 1.0);
    }
    PointType centre;
    m_Input->TransformContinuousIndexToPhysicalPoint(middle, centre);
    return centre;
  }

  /** The Guide's MAP cost: weights contour 1, image 20, shape 1, pose 1; shape parameters N(0, 1). */
  static typename itk::ShapePriorMAPCostFunction<RealImageType, float>::Pointer
  ShapeCost(unsigned int shapeParameters)
  {
    using CostType = itk::ShapePriorMAPCostFunction<RealImageType, float>;
    auto                           cost = CostType::New();
    typename CostType::WeightsType weights;
    weights[0] = 1.0;
    weights[1] = 20.0;
    weights[2] = 1.0;
    weights[3] = 1.0;
    cost->SetWeights(weights);
    typename CostType::ArrayType means(shapeParameters);
    typename CostType::ArrayType deviations(shapeParameters);
    means.Fill(0.0);
    deviations.Fill(1.0);
    cost->SetShapeParameterMeans(means);
    cost->SetShapeParameterStandardDeviations(deviations);
    return cost;
  }

  /** The Guide's (1+1) evolutionary optimiser: its generator seed, scales (modes 20, rotation 350,
   * translations 1), radii (1.05, grow 1.1, shrink 1.1^-1/4), epsilon 1e-6 and 15 iterations. */
  static itk::OnePlusOneEvolutionaryOptimizer::Pointer
  ShapeOptimizer(unsigned int parameters, itk::Statistics::NormalVariateGenerator * generator)
  {
    generator->Initialize(20020702);
    auto optimizer = itk::OnePlusOneEvolutionaryOptimizer::New();
    optimizer->SetNormalVariateGenerator(generator);
    itk::OnePlusOneEvolutionaryOptimizer::ScalesType scales(parameters);
    scales.Fill(1.0);
    const unsigned int modes = parameters - 3;
    for (unsigned int mode = 0; mode < modes; ++mode)
    {
      scales[mode] = 20.0;
    }
    scales[modes] = 350.0;
    optimizer->SetScales(scales);
    const double grow = 1.1;
    optimizer->Initialize(1.05, grow, std::pow(grow, -0.25));
    optimizer->SetEpsilon(1.0e-6);
    optimizer->SetMaximumIteration(15);
    return optimizer;
  }

  /** Modes 0, rotation 0 and the translation --start (default 0, 0) of the Guide's frame, the image centred on the
   * origin. The transform turns about the centre c and adds c, so the translation that maps a point as the Guide
   * maps it is start - c. */
  itk::OptimizerParameters<double>
  InitialShapeParameters(unsigned int parameters) const
  {
    itk::OptimizerParameters<double> initial(parameters);
    initial.Fill(0.0);
    std::vector<double> start{ 0.0, 0.0 };
    if (m_Arguments.Has("start"))
    {
      start = ParseSeed(m_Arguments.options.at("start"));
      if (start.size() != 2)
      {
        throw UsageError("--start needs 2 coordinates");
      }
    }
    const PointType centre = this->InputCentre();
    initial[parameters - 2] = start[0] - centre[0];
    initial[parameters - 1] = start[1] - centre[1];
    return initial;
  }

  /** The speed image, for inspecting the choice of alpha and beta (written outside the timing). */
  static void
  WriteSpeed(const RealImageType * speed, const std::string & fileName)
  {
    auto writer = itk::ImageFileWriter<RealImageType>::New();
    writer->SetInput(speed);
    writer->SetFileName(fileName);
    writer->Update();
  }

  void
  EvolveGeodesicActiveContour(RealImageType * levelSet, RealImageType * speed, Clock::time_point start)
  {
    using FilterType = StallAwareLevelSet<itk::GeodesicActiveContourLevelSetImageFilter<RealImageType, RealImageType>>;
    auto filter = FilterType::New();
    filter->SetInput(levelSet);
    filter->SetFeatureImage(speed);
    filter->SetPropagationScaling(m_Arguments.Number("propagation", 2.0));
    filter->SetCurvatureScaling(m_Arguments.Number("curvature", 1.0));
    filter->SetAdvectionScaling(m_Arguments.Number("advection", 1.0));
    this->Evolve(filter.GetPointer(), start);
  }

  void
  WriteLabel(const std::string & fileName) const
  {
    auto writer = itk::ImageFileWriter<LabelImageType>::New();
    writer->SetInput(m_Label);
    writer->SetFileName(fileName);
    writer->UseCompressionOn();
    writer->Update();
  }

  /** Geometry and the seeds' continuous indices, for the peers that work on the voxel array. */
  int
  Info()
  {
    if (m_Arguments.positional.size() != 1)
    {
      throw UsageError("info needs INPUT");
    }
    auto io =
      itk::ImageIOFactory::CreateImageIO(m_Arguments.positional[0].c_str(), itk::CommonEnums::IOFileMode::ReadMode);
    io->SetFileName(m_Arguments.positional[0]);
    io->ReadImageInformation();
    auto                                  image = RealImageType::New();
    typename RealImageType::RegionType    region;
    typename RealImageType::SpacingType   spacing;
    typename RealImageType::PointType     origin;
    typename RealImageType::DirectionType direction;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      region.SetSize(axis, io->GetDimensions(axis));
      spacing[axis] = io->GetSpacing(axis);
      origin[axis] = io->GetOrigin(axis);
      const std::vector<double> column = io->GetDirection(axis);
      for (unsigned int row = 0; row < VDimension; ++row)
      {
        direction[row][axis] = column[row];
      }
    }
    image->SetRegions(region);
    image->SetSpacing(spacing);
    image->SetOrigin(origin);
    image->SetDirection(direction);

    auto vector = [](auto get, unsigned int n) {
      std::string text = "[";
      for (unsigned int i = 0; i < n; ++i)
      {
        text += (i == 0 ? "" : ", ") + JsonNumber(get(i));
      }
      return text + "]";
    };
    RunRecord record;
    record.Add("dimension", VDimension);
    record.AddRaw("size", vector([&](unsigned int i) { return static_cast<double>(region.GetSize(i)); }, VDimension));
    record.AddRaw("spacing", vector([&](unsigned int i) { return spacing[i]; }, VDimension));
    record.AddRaw("origin", vector([&](unsigned int i) { return origin[i]; }, VDimension));
    // Row-major: direction[row][column], the columns being the image axes in physical space.
    record.AddRaw(
      "direction",
      vector([&](unsigned int i) { return direction[i / VDimension][i % VDimension]; }, VDimension * VDimension));
    std::string seeds = "[";
    for (size_t s = 0; s < m_Seeds.size(); ++s)
    {
      itk::ContinuousIndex<double, VDimension> index;
      image->TransformPhysicalPointToContinuousIndex(m_Seeds[s], index);
      seeds += (s == 0 ? "" : ", ") + vector([&](unsigned int i) { return index[i]; }, VDimension);
    }
    record.AddRaw("seed_indices", seeds + "]");
    std::cout << record.Json() << std::endl;
    return EXIT_SUCCESS;
  }

  const Arguments &                m_Arguments;
  std::vector<PointType>           m_Seeds;
  double                           m_Radius{ 0.0 };
  typename RealImageType::Pointer  m_Input;
  typename LabelImageType::Pointer m_Label;
  RunRecord                        m_Record;
};

} // namespace

int
main(int argc, char * argv[])
{
  return tsurfaces::RunReportingErrors("TSurfacesPeers", UsageText, [&]() -> int {
    const Arguments arguments = ParseArguments(argc, argv);
    if (arguments.command == "-h" || arguments.command == "--help" || arguments.command == "help")
    {
      std::cout << UsageText;
      return EXIT_SUCCESS;
    }
    if (arguments.positional.empty())
    {
      throw UsageError(arguments.command + " needs INPUT");
    }
    const tsurfaces::ImageShape shape = tsurfaces::ImageShapeOf(arguments.positional[0]);
    // The same allocator set-up as the tool's, so that the comparison measures the methods, not the allocator.
    tsurfaces::PrepareProcessMemory();
    // The tool maps its machine code while its reading child works; the peers map theirs here, before any clock.
    tsurfaces::PrefaultCode();
    const unsigned int dimension = shape.dimension;
    if (dimension == 2)
    {
      return PeerRunner<2>(arguments).Run();
    }
    if (dimension == 3)
    {
      return PeerRunner<3>(arguments).Run();
    }
    throw std::runtime_error("only 2D and 3D images are supported, \"" + arguments.positional[0] + "\" is " +
                             std::to_string(dimension) + "D");
  });
}
