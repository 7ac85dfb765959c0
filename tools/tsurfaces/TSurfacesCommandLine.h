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
#ifndef TSurfacesCommandLine_h
#define TSurfacesCommandLine_h

// The arguments of `tsurfaces segment` (docs/command-line.md) and their parsing, and `tsurfaces parameters`,
// which prints the parameter table. Defaults and ranges come from itk::TSurfaceParameters.

#include "TSurfacesJson.h"
#include "TSurfacesMemoryBudget.h"
#include "TSurfacesProgram.h"
#include "itkTSurfaceParameters.h"
#include "itkVersion.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace tsurfaces
{

using Parameters = itk::TSurfaceParameters;
using ParameterId = itk::TSurfaceParameters::Id;

struct Options
{
  std::string input;
  /** --series UID: the DICOM series of an INPUT directory (empty: the one with the most slices). */
  std::string                      series;
  std::string                      mesh;
  std::string                      label;
  std::string                      report;
  std::string                      overlay;
  std::string                      render; ///< --render PICTURE.png: a rendered view of the 3D surface (with VTK)
  std::string                      movie;  ///< --movie DIR: the evolution's frames, overlays every movieEvery steps
  unsigned int                     movieEvery{ 2 };
  std::vector<std::vector<double>> seeds;
  /** --seeds files (Slicer markups, fiducial CSV, plain text), read once the image's dimension is known. */
  std::vector<std::string> seedFiles;
  double                   seedRadius{ Parameters::Default(ParameterId::SeedRadius) };
  double                   seedGrid{ Parameters::Default(ParameterId::SeedGridSpacing) };
  std::string              seedMask;
  bool                     shrink{ false };
  /** Constraints as given, X,Y[,Z] then R or K: the image's dimension decides how many numbers they need. */
  std::vector<std::vector<double>> forbiddenSpheres;
  std::string                      forbiddenMask;
  std::vector<std::vector<double>> springs;
  std::vector<std::vector<double>> fixedPoints;
  std::vector<std::vector<double>> volcanos;
  std::vector<std::vector<double>> pins;
  /** --fixed-polygon: the model starts as the closed polygon of the --fixed-point points, in their order. */
  bool fixedPolygon{ false };
  /** --cells: the model starts from the blend of superquadric cells fitted at the seeds (thesis 5.2.4). */
  bool         cells{ false };
  unsigned int maxCells{ 16 };
  double       cellSprings{ 0.0 };
  /** --cell-neck-ratio: a child cell wider than this many times the opening it grew through is dropped (0: off). */
  double cellNeckRatio{ 2.5 };
  /** --cell-statistics: child cells inherit the intensity model, or adapt its mean (thesis 7.2.2). */
  std::string cellStatistics{ "inherit" };
  std::string cellsOut;
  /** --forces: the force values computed in tiles where the model samples them (TSurfaceOnDemandForces) or as
   * whole images; absent: tiles wherever they serve (not with --cells or --adaptive-statistics). */
  std::optional<std::string> forces;
  /** --normalization-margin: the edge normalisation's window around the seeds, in voxels; absent: 64 in 3D and 256
   * in 2D. */
  std::optional<unsigned int> normalizationMargin;
  /** Called as 3D Slicer calls a command-line module (options first, no `segment`): progress goes to stdout in
   * Slicer's <filter-progress> form. */
  bool slicerProgress{ false };
  /** The program's arguments as given, argv[0] first (the report repeats them). */
  std::vector<std::string> commandLine;
  std::optional<double>    mean, stddev, threshold;
  double                   k{ Parameters::Default(ParameterId::K) };
  bool                     estimateStatistics{ false };
  double                   cellSize{ Parameters::Default(ParameterId::CellSize) };
  double                   edgeWeight{ Parameters::Default(ParameterId::EdgeWeight) };
  double                   inflation{ Parameters::Default(ParameterId::InflationWeight) };
  double                   tension{ Parameters::Default(ParameterId::Tension) };
  double                   rigidity{ Parameters::Default(ParameterId::Rigidity) };
  double                   damping{ Parameters::Default(ParameterId::Damping) };
  double                   timeStep{ Parameters::Default(ParameterId::TimeStep) };
  unsigned int             steps{ Parameters::DefaultWholeNumber(ParameterId::StepsPerDeformation) };
  /** Absent: the tool's default of the table (the smallest spacing; 0.66 of it for the 3D intensity test). */
  std::optional<double> edgeSigma;
  std::optional<double> intensitySigma;
  unsigned int          maxDeformations{ Parameters::DefaultWholeNumber(ParameterId::MaximumDeformations) };
  unsigned int          freeze{ Parameters::DefaultWholeNumber(ParameterId::FreezingTemperature) };
  double                retreatPower{ Parameters::Default(ParameterId::RetreatFadingPower) };
  unsigned int          levels{ Parameters::DefaultWholeNumber(ParameterId::NumberOfResolutionLevels) };
  unsigned int          refinedFreeze{ Parameters::DefaultWholeNumber(ParameterId::RefinedFreezingTemperature) };
  double                freezeMotion{ Parameters::Default(ParameterId::FreezingMotion) };
  std::string           topology{ Parameters::DefaultSwitch(ParameterId::PreserveTopology) ? "preserve" : "free" };
  std::string           models{ Parameters::DefaultSwitch(ParameterId::SeparateModels) ? "separate" : "one" };
  std::string  opposingEdgeForce{ Parameters::DefaultSwitch(ParameterId::OpposingEdgeForceAlongNormal) ? "normal"
                                                                                                       : "full" };
  unsigned int threads{ 0 };
  bool         quiet{ false };
  /** --memory-limit, in bytes; 0: the memory the system has available (TSurfacesMemoryBudget.h). */
  double memoryLimit{ 0.0 };

  /** --adaptive-statistics R: mu and sigma re-estimated in boxes of half-width R (0: the global model). */
  double adaptiveStatisticsRadius{ Parameters::Default(ParameterId::AdaptiveStatisticsRadius) };
};

/** Calls visit(id, field) for every option of `segment` whose flag, default and range the parameter table
 * holds, in the table's order. */
template <typename TOptions, typename TVisit>
void
ForEachTableOption(TOptions & options, TVisit visit)
{
  visit(ParameterId::SeedRadius, options.seedRadius);
  visit(ParameterId::SeedGridSpacing, options.seedGrid);
  visit(ParameterId::CellSize, options.cellSize);
  visit(ParameterId::EdgeWeight, options.edgeWeight);
  visit(ParameterId::InflationWeight, options.inflation);
  visit(ParameterId::Tension, options.tension);
  visit(ParameterId::Rigidity, options.rigidity);
  visit(ParameterId::Damping, options.damping);
  visit(ParameterId::TimeStep, options.timeStep);
  visit(ParameterId::StepsPerDeformation, options.steps);
  visit(ParameterId::NumberOfResolutionLevels, options.levels);
  visit(ParameterId::FreezingTemperature, options.freeze);
  visit(ParameterId::RefinedFreezingTemperature, options.refinedFreeze);
  visit(ParameterId::FreezingMotion, options.freezeMotion);
  visit(ParameterId::MaximumDeformations, options.maxDeformations);
  visit(ParameterId::RetreatFadingPower, options.retreatPower);
  visit(ParameterId::Sigma, options.edgeSigma);
  visit(ParameterId::Mean, options.mean);
  visit(ParameterId::StandardDeviation, options.stddev);
  visit(ParameterId::K, options.k);
  visit(ParameterId::Threshold, options.threshold);
  visit(ParameterId::SmoothingSigma, options.intensitySigma);
  visit(ParameterId::AdaptiveStatisticsRadius, options.adaptiveStatisticsRadius);
}

inline std::string
UsageText()
{
  auto defaultOf = [](ParameterId id) { return Parameters::DefaultText(id); };
  return "usage: tsurfaces segment INPUT -o MESH [--label LABEL_IMAGE] [--report REPORT.json] [--overlay PICTURE.png]\n"
         "                          [--render PICTURE.png (3D: the surface rendered over the image's slices; needs "
         "VTK\n"
         "                          and an X display, e.g. xvfb-run)]\n"
         "                          [--movie DIR [--movie-every N] (the evolution's frames, an overlay every N "
         "deformation\n"
         "                          steps (2), into a new or empty DIR; examples/make_movie.py makes a GIF)]\n"
         "  INPUT:      an image file, or a DICOM series directory [--series UID] (default: its series with the "
         "most slices)\n"
         "  seeds:      --seed X,Y[,Z] (physical, repeatable) [--seed-radius R] | --seed-mask IMAGE | --shrink\n"
         "              --seeds FILE (repeatable: Slicer markups .mrk.json or .fcsv, RAS or LPS as they say; or "
         "x,y[,z]\n"
         "              a line, LPS)\n"
         "              | --seed-grid SPACING (automatic: small seeds every SPACING, kept where the intensity model\n"
         "              accepts them)\n"
         "  constraints (repeatable): --forbid-sphere X,Y[,Z],R | --forbid-mask IMAGE (zones no model enters)\n"
         "              --spring X,Y[,Z],K (an anchored spring of stiffness K, 0 < K <= 10, pulls the nearest nodes)\n"
         "              --fixed-point X,Y[,Z] (the result passes through the point: a vertex of the mesh)\n"
         "              --volcano X,Y[,Z],R (pushes the model out of the ball of radius R)\n"
         "              --pin X,Y[,Z],K (a spring of stiffness K, 0 < K <= 10, that holds on to the part of the\n"
         "              model it first attaches to)\n"
         "              --fixed-polygon (2D: the model starts as the closed polygon of the --fixed-point points, in\n"
         "              their order, instead of seeds)\n"
         "  cells:      --cells [--max-cells N (16)] [--cell-springs K] [--cells-out CELLS.json] (start from "
         "superquadric\n"
         "              cells fitted at the seeds, tied to their blended skin by springs of stiffness K)\n"
         "              --cell-neck-ratio R (2.5: a child cell wider than R times the opening it grew through is\n"
         "              dropped, a neighbour behind a bridge; 0 = off)\n"
         "              --cell-statistics inherit|adapt (adapt: each child cell, and the model over it, takes the "
         "mean\n"
         "              intensity its parent saw where it protrudes, for an object whose brightness drifts)\n"
         "              --models one|separate (one: every seed is one model; separate: one model per seed (per label\n"
         "              of the seed mask), which collide without merging; the label image holds their identifiers)\n"
         "  intensity:  --mean M --stddev S [--k K] | --estimate-statistics [--k K] | --threshold T\n"
         "              --adaptive-statistics R (mu and sigma re-estimated in boxes of half-width R, physical, for "
         "drifting brightness; 0 = off)\n"
         "  grid:       --cell-size H (physical; default: the smallest spacing) --levels L (" +
         defaultOf(ParameterId::NumberOfResolutionLevels) + ": coarse-to-fine grids)\n" +
         "  forces:     --edge-weight P (" + defaultOf(ParameterId::EdgeWeight) + ") --inflation Q (" +
         defaultOf(ParameterId::InflationWeight) + ") --tension A (" + defaultOf(ParameterId::Tension) +
         ") --rigidity B (" + defaultOf(ParameterId::Rigidity) + ")\n" + "              --damping G (" +
         defaultOf(ParameterId::Damping) + ") --time-step DT (0 = automatic) --steps N (" +
         defaultOf(ParameterId::StepsPerDeformation) + ") --edge-sigma S (smallest spacing)\n" +
         "              --intensity-sigma S (smoothing before the intensity test; default: the smallest spacing, 0.66 "
         "of it in 3D)\n" +
         "              --forces tiles|images (tiles: computed where the model samples them, the default where they "
         "serve;\n"
         "              images: over the whole image) --normalization-margin N (voxels around the seeds where the "
         "edge\n"
         "              normalisation's maxima are taken, with tiles; 64 in 3D, 256 in 2D)\n" +
         "  run:        --max-deformations M (" + defaultOf(ParameterId::MaximumDeformations) + ") --freeze F (" +
         defaultOf(ParameterId::FreezingTemperature) + ") --refined-freeze F (" +
         defaultOf(ParameterId::RefinedFreezingTemperature) + ", on the finer levels)\n" +
         "              --freeze-motion D (" + defaultOf(ParameterId::FreezingMotion) +
         ": an element that advances more than D of its edge in a step does not age)\n" +
         "              --topology free|preserve --opposing-edge-force normal|full (" +
         (Parameters::DefaultSwitch(ParameterId::OpposingEdgeForceAlongNormal) ? "normal" : "full") +
         ": where the edge force opposes the inflation, its normal part or all of it)\n" +
         "              --retreat-power M (" + defaultOf(ParameterId::RetreatFadingPower) +
         ": a retreating node near an edge is pushed back with q F (1 + P)^M)\n" +
         "              --threads T --quiet --memory-limit SIZE (e.g. 2G; default: the memory available; a run "
         "that\n"
         "              would need more is refused before it starts or stopped when its model outgrows it)\n" +
         "  MESH by extension: .vtk .obj .off .stl .vtp .ply .gii (2D contours: .vtk .vtp); with VTK, .vtp (binary,\n"
         "              compressed), .stl and .ply through VTK's writers, with normals\n" +
         "       tsurfaces cells INPUT -o CELLS.json [--overlay PICTURE.png] --seed X,Y[,Z] ... <intensity> "
         "[--max-cells N]\n"
         "                                                    superquadric cells at the seeds (tsurfaces cells "
         "--help)\n"
         "       tsurfaces approximate POINTS -o MESH [--report REPORT.json] [--overlay PICTURE.png]\n"
         "                                                    B-splines fitted to a point cloud of unknown topology\n"
         "                                                    (tsurfaces approximate --help)\n"
         "       tsurfaces parameters [--markdown | --markdown-flags | --list]   every parameter's default, range and "
         "meaning\n"
         "       tsurfaces --version                          the tool's and ITK's versions\n"
         "       tsurfaces --xml                              segment as a 3D Slicer command-line module (its "
         "SlicerExecutionModel XML;\n"
         "                                                    Slicer then calls tsurfaces OPTIONS INPUT MESH)\n"
         "  Coordinates (seeds, meshes) are ITK's physical LPS space; --help or -h anywhere prints this.\n";
}

inline double
ParseNumber(const std::string & flag, const std::string & text)
{
  std::size_t used = 0;
  double      value = 0.0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception &)
  {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value))
  {
    throw UsageError(flag + " expects a number, got '" + text + "'");
  }
  return value;
}

/** The comma-separated numbers of a flag's value; an empty field (",," or a comma at either end) is malformed, not
 * a zero. */
inline std::vector<double>
ParseNumberList(const std::string & flag, const std::string & text)
{
  std::vector<double> numbers;
  for (std::size_t start = 0;;)
  {
    const std::size_t comma = text.find(',', start);
    const std::string field = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (field.empty())
    {
      throw UsageError(flag + " has an empty number in '" + text + "'");
    }
    numbers.push_back(ParseNumber(flag, field));
    if (comma == std::string::npos)
    {
      return numbers;
    }
    start = comma + 1;
  }
}

/** --memory-limit SIZE in bytes (TSurfacesMemoryBudget.h says which sizes). */
inline double
ParseMemoryLimit(const std::string & text)
{
  try
  {
    return ParseMemorySize(text);
  }
  catch (const MemorySizeError & error)
  {
    throw UsageError(error.what());
  }
}

inline unsigned int
ParseCount(const std::string & flag, const std::string & text, unsigned int lowest, unsigned int highest)
{
  const double value = ParseNumber(flag, text);
  if (value != std::floor(value) || value < lowest || value > highest)
  {
    throw UsageError(flag + " expects a whole number in [" + std::to_string(lowest) + ", " + std::to_string(highest) +
                     "], got '" + text + "'");
  }
  return static_cast<unsigned int>(value);
}

/** A whole number in the (closed) range of the table's entry `id`. */
inline unsigned int
ParseCount(ParameterId id, const std::string & text)
{
  const auto & entry = Parameters::Get(id);
  return ParseCount(
    entry.Flag, text, static_cast<unsigned int>(entry.Minimum), static_cast<unsigned int>(entry.Maximum));
}

inline std::vector<double>
ParsePoint(const std::string & text)
{
  const std::vector<double> coordinates = ParseNumberList("--seed", text);
  if (coordinates.size() < 2 || coordinates.size() > 3)
  {
    throw UsageError("--seed expects X,Y or X,Y,Z, got '" + text + "'");
  }
  return coordinates;
}

/** A point and a number, "X,Y,V" or "X,Y,Z,V" (forbidden spheres, springs). */
inline std::vector<double>
ParsePointAndValue(const std::string & flag, const std::string & text)
{
  const std::vector<double> numbers = ParseNumberList(flag, text);
  if (numbers.size() < 3 || numbers.size() > 4)
  {
    throw UsageError(flag + " expects X,Y,V or X,Y,Z,V, got '" + text + "'");
  }
  return numbers;
}

/** A usage error when a real value given for the table's entry `id` lies outside its range. */
inline void
RequireInRange(ParameterId id, double value)
{
  if (!Parameters::Admits(id, value))
  {
    std::ostringstream message;
    message << Parameters::Get(id).Flag << " must lie in " << Parameters::RangeText(id) << ", got " << value;
    throw UsageError(message.str());
  }
}

inline void
RequireInRange(ParameterId id, const std::optional<double> & value)
{
  if (value)
  {
    RequireInRange(id, *value);
  }
}

/** Parses the value `text` of the table's option `id` into `field`: reals are range-checked after parsing (see
 * RequireRealsInRange), whole numbers at once. */
inline void
AssignTableOption(ParameterId id, const std::string & text, double & field)
{
  field = ParseNumber(Parameters::Get(id).Flag, text);
}

inline void
AssignTableOption(ParameterId id, const std::string & text, std::optional<double> & field)
{
  field = ParseNumber(Parameters::Get(id).Flag, text);
}

inline void
AssignTableOption(ParameterId id, const std::string & text, unsigned int & field)
{
  field = ParseCount(id, text);
}

/** Every real option of the table against its range (whole numbers were checked as they were parsed). */
inline void
RequireRealsInRange(const Options & options)
{
  ForEachTableOption(options, [](ParameterId id, const auto & field) {
    if constexpr (!std::is_same_v<std::decay_t<decltype(field)>, unsigned int>)
    {
      RequireInRange(id, field);
    }
  });
}

/** Reads the value of `flag` (with `value`) into `options` when the parameter table has the flag. */
template <typename TValue>
bool
ParseTableOption(Options & options, const std::string & flag, TValue value)
{
  bool matched = false;
  ForEachTableOption(options, [&](ParameterId id, auto & field) {
    if (!matched && flag == Parameters::Get(id).Flag)
    {
      matched = true;
      AssignTableOption(id, value(flag), field);
    }
  });
  return matched;
}

/** The cell growth's options, as `segment --cells` and `cells` read them: the neck ratio 0 (off) or in [1, 100],
 * the statistics `inherit` or `adapt`, and `adapt` only with a mean and spread to adapt (`otherModel`: a
 * threshold or the image-level adaptive statistics was asked for). */
inline void
CheckCellGrowthOptions(double neckRatio, const std::string & statistics, bool otherModel)
{
  if (!(neckRatio == 0.0 || (neckRatio >= 1.0 && neckRatio <= 100.0)))
  {
    throw UsageError("--cell-neck-ratio needs 0 (off) or a ratio in [1, 100], got " + std::to_string(neckRatio));
  }
  if (statistics != "inherit" && statistics != "adapt")
  {
    throw UsageError("--cell-statistics expects 'inherit' or 'adapt', got '" + statistics + "'");
  }
  if (statistics == "adapt" && otherModel)
  {
    throw UsageError("--cell-statistics adapt re-estimates the mean of --mean/--stddev or --estimate-statistics: it "
                     "takes neither --threshold nor --adaptive-statistics");
  }
}

/** Whether segment computes its forces in tiles where the model samples them: by default wherever they serve;
 * cells and the image-level adaptive statistics read whole images. */
inline bool
UsesForceTiles(const Options & options)
{
  const bool served = !options.cells && options.adaptiveStatisticsRadius == 0.0;
  return options.forces ? *options.forces == "tiles" : served;
}

/** Whether segment's filter fills a label image of its own: for an overlay, which draws it over the input, and for
 * --label unless the input is kept as bytes that nothing reads once the evolution is over (no overlay, rendering,
 * movie or cells): that buffer then takes the labels, and the run never holds a second whole image (issue 14). */
inline bool
NeedsOwnLabelImage(const Options & options, bool inputKeptAsBytes)
{
  const bool inputReadAfterEvolution =
    !options.overlay.empty() || !options.render.empty() || !options.movie.empty() || options.cells;
  return !options.overlay.empty() || (!options.label.empty() && (!inputKeptAsBytes || inputReadAfterEvolution));
}

/** Whether the model starts from seed points (not a seed mask, a seed grid or the shrinking domain): only then is
 * the edge normalisation's window the seeds' box. */
inline bool
StartsFromSeedPoints(const Options & options)
{
  return options.seedMask.empty() && options.seedGrid == 0.0 && !options.shrink;
}

/** The margin of the edge normalisation's window around the seeds, in voxels. */
inline unsigned int
NormalizationMargin(const Options & options, unsigned int dimension)
{
  return options.normalizationMargin.value_or(dimension == 2 ? 256 : 64);
}

/** The most pixels the window of one seed holds (the memory estimate's figure before the seeds are read). */
inline double
NormalizationWindowPixels(const Options & options, unsigned int dimension)
{
  return std::pow(2.0 * NormalizationMargin(options, dimension) + 1.0, dimension);
}

/** --forces tiles|images, and tiles only where they serve. */
inline void
CheckForceOptions(const Options & options)
{
  if (options.forces && *options.forces != "tiles" && *options.forces != "images")
  {
    throw UsageError("--forces expects 'tiles' or 'images', got '" + *options.forces + "'");
  }
  if (options.forces == std::optional<std::string>("tiles") &&
      (options.cells || options.adaptiveStatisticsRadius > 0.0))
  {
    throw UsageError("--forces tiles does not serve --cells or --adaptive-statistics, which read whole images: use "
                     "--forces images");
  }
  if (options.normalizationMargin && !UsesForceTiles(options))
  {
    throw UsageError("--normalization-margin sets the window of the force tiles; with whole images the edge "
                     "normalisation covers the image");
  }
}

/** One usage error when two outputs, or an output and an input, name the same file (compared as the paths they
 * resolve to): the second writer would replace the first one's file, and an output would replace a file the run
 * reads. `outputs` and `otherInputs` (the seed and forbidden masks, the seeds files) are (flag, path); empty paths
 * are files not asked for. */
inline void
CheckOutputsAreDistinct(const std::vector<std::pair<std::string, std::string>> & outputs,
                        const std::string &                                      input,
                        const std::vector<std::pair<std::string, std::string>> & otherInputs = {})
{
  auto resolved = [](const std::string & path) {
    std::error_code error;
    const auto      absolute = std::filesystem::absolute(std::filesystem::path(path), error);
    const auto      canonical = error ? absolute : std::filesystem::weakly_canonical(absolute, error);
    return error ? path : canonical.string();
  };
  const std::string inputPath = resolved(input);
  for (std::size_t i = 0; i < outputs.size(); ++i)
  {
    if (outputs[i].second.empty())
    {
      continue;
    }
    const std::string path = resolved(outputs[i].second);
    if (path == inputPath)
    {
      throw UsageError(outputs[i].first + " " + outputs[i].second + " would overwrite the INPUT");
    }
    for (const auto & [flag, other] : otherInputs)
    {
      if (!other.empty() && resolved(other) == path)
      {
        throw UsageError(outputs[i].first + " " + outputs[i].second + " would overwrite the " + flag + " input");
      }
    }
    for (std::size_t j = 0; j < i; ++j)
    {
      if (!outputs[j].second.empty() && resolved(outputs[j].second) == path)
      {
        throw UsageError(outputs[j].first + " and " + outputs[i].first + " name the same file, " + outputs[i].second);
      }
    }
  }
}

/** Fails for a --cell-size finer than a tenth of the image's smallest spacing: the image holds nothing at that scale,
 * and the grid's vertices, a thousand times the pixels in 3D, would take the run hours before the memory limit
 * stopped it. Fails too for one so coarse that the finest grid has fewer than 3 vertices along an axis of the image
 * (its extent, from the first pixel's centre to the last one's, holds fewer than 2 cells). */
inline void
CheckCellSizeAgainstImage(double cellSize, const ImageShape & shape)
{
  for (unsigned int axis = 0; axis < shape.dimension && cellSize > 0.0; ++axis)
  {
    if (shape.size[axis] < 2)
    {
      continue; // the image is refused as too small when it is read
    }
    const double extent = static_cast<double>(shape.size[axis] - 1) * shape.spacing[axis];
    if (std::floor(extent / cellSize) < 2.0)
    {
      std::ostringstream message;
      message << "--cell-size " << JsonNumber(cellSize) << " is too coarse for the image: its grid needs 2 cells "
              << "along every axis, and axis " << axis << " spans " << JsonNumber(extent) << " (at most --cell-size "
              << JsonNumber(extent / 2.0) << ")";
      throw std::runtime_error(message.str());
    }
  }
  const double smallest = shape.SmallestSpacing();
  if (cellSize > 0.0 && cellSize < 0.1 * smallest)
  {
    std::ostringstream message;
    message << "--cell-size " << cellSize << " is finer than a tenth of the image's smallest spacing (" << smallest
            << "): its grid would have " << shape.GridVertices(cellSize) << " vertices for " << shape.pixels
            << " pixels";
    throw std::runtime_error(message.str());
  }
}

/** The files `segment` writes, as (flag, path); empty paths are outputs not asked for. */
inline std::vector<std::pair<std::string, std::string>>
SegmentOutputFiles(const Options & options)
{
  return { { "-o", options.mesh },           { "--label", options.label },   { "--report", options.report },
           { "--overlay", options.overlay }, { "--render", options.render }, { "--cells-out", options.cellsOut } };
}

/** The files `segment` reads besides INPUT, as (flag, path). */
inline std::vector<std::pair<std::string, std::string>>
SegmentInputFiles(const Options & options)
{
  std::vector<std::pair<std::string, std::string>> files{ { "--seed-mask", options.seedMask },
                                                          { "--forbid-mask", options.forbiddenMask } };
  for (const auto & seeds : options.seedFiles)
  {
    files.emplace_back("--seeds", seeds);
  }
  return files;
}

/** The checks across options, after every option is read. */
inline void
CheckOptionsAgree(const Options & options)
{
  if (options.input.empty())
  {
    throw UsageError("no INPUT image");
  }
  if (options.mesh.empty())
  {
    throw UsageError("no output mesh: give -o MESH");
  }
  CheckOutputsAreDistinct(SegmentOutputFiles(options), options.input, SegmentInputFiles(options));
  std::string renderExtension = std::filesystem::path(options.render).extension().string();
  std::transform(renderExtension.begin(), renderExtension.end(), renderExtension.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  if (!options.render.empty() && renderExtension != ".png")
  {
    throw UsageError("--render writes a PNG picture; " + options.render + " does not end in .png");
  }
  if (!options.movie.empty())
  {
    std::error_code error;
    if (std::filesystem::exists(options.movie, error) &&
        !(std::filesystem::is_directory(options.movie, error) && std::filesystem::is_empty(options.movie, error)))
    {
      throw UsageError("--movie writes its frames into a new or empty directory; " + options.movie + " is not one");
    }
  }
  if (!options.series.empty() && !IsSeriesDirectory(options.input))
  {
    throw UsageError("--series chooses a DICOM series in an INPUT directory; " + options.input + " is not a directory");
  }
  const int models =
    (options.threshold ? 1 : 0) + (options.estimateStatistics ? 1 : 0) + ((options.mean || options.stddev) ? 1 : 0);
  if (models != 1)
  {
    throw UsageError("give exactly one intensity model: --mean M --stddev S [--k K], --estimate-statistics, or "
                     "--threshold T");
  }
  if ((options.mean.has_value()) != (options.stddev.has_value()))
  {
    throw UsageError("--mean and --stddev go together");
  }
  RequireInRange(ParameterId::StandardDeviation, options.stddev);
  RequireInRange(ParameterId::K, options.k);
  if (options.threshold && options.adaptiveStatisticsRadius > 0.0)
  {
    throw UsageError("--adaptive-statistics re-estimates mean and standard deviation: it needs --mean/--stddev or "
                     "--estimate-statistics, not --threshold");
  }
  const bool seedPoints = !options.seeds.empty() || !options.seedFiles.empty();
  if (options.fixedPolygon &&
      (seedPoints || !options.seedMask.empty() || options.seedGrid != 0.0 || options.shrink || options.cells))
  {
    throw UsageError("--fixed-polygon starts the model from the polygon of the --fixed-point points: give it without "
                     "--seed, --seeds, --seed-mask, --seed-grid, --shrink or --cells");
  }
  if (!seedPoints && options.seedMask.empty() && !options.shrink && options.seedGrid == 0.0 && !options.fixedPolygon)
  {
    throw UsageError("no seed: give --seed X,Y[,Z], --seeds FILE, --seed-mask IMAGE, --seed-grid SPACING or --shrink");
  }
  if (options.seedGrid != 0.0 && (seedPoints || !options.seedMask.empty() || options.shrink))
  {
    throw UsageError("--seed-grid places the seeds itself: give it without --seed, --seeds, --seed-mask or --shrink");
  }
  if (options.seedGrid != 0.0 && options.estimateStatistics)
  {
    throw UsageError("--seed-grid needs the intensity model given (--mean and --stddev, or --threshold)");
  }
  if (options.estimateStatistics && !seedPoints && options.seedMask.empty())
  {
    throw UsageError("--estimate-statistics needs seeds (--seed or --seed-mask) to estimate from");
  }
  RequireRealsInRange(options);
  if (options.topology != "free" && options.topology != "preserve")
  {
    throw UsageError("--topology expects 'free' or 'preserve', got '" + options.topology + "'");
  }
  if (options.models != "one" && options.models != "separate")
  {
    throw UsageError("--models expects 'one' or 'separate', got '" + options.models + "'");
  }
  if (options.models == "separate" && options.shrink)
  {
    throw UsageError("--models separate grows one model per seed; --shrink shrinks one model");
  }
  if (options.models == "separate" && options.seeds.size() > 254)
  {
    throw UsageError("--models separate takes at most 254 seeds, got " + std::to_string(options.seeds.size()));
  }
  if (!options.cells && (options.cellSprings != 0.0 || !options.cellsOut.empty() || options.maxCells != 16 ||
                         options.cellNeckRatio != 2.5 || options.cellStatistics != "inherit"))
  {
    throw UsageError("--max-cells, --cell-springs, --cell-neck-ratio, --cell-statistics and --cells-out go with "
                     "--cells");
  }
  CheckForceOptions(options);
  CheckCellGrowthOptions(options.cellNeckRatio,
                         options.cellStatistics,
                         options.threshold.has_value() || options.adaptiveStatisticsRadius > 0.0);
  if (options.cells && (!seedPoints || !options.seedMask.empty() || options.seedGrid != 0.0 || options.shrink))
  {
    throw UsageError("--cells fits a cell at each seed point: give --seed or --seeds, without --seed-mask, --seed-grid "
                     "or --shrink");
  }
  if (!(options.cellSprings >= 0.0 && options.cellSprings <= 10.0))
  {
    throw UsageError("--cell-springs needs a stiffness K in [0, 10], got " + std::to_string(options.cellSprings));
  }
  if (options.opposingEdgeForce != "normal" && options.opposingEdgeForce != "full")
  {
    throw UsageError("--opposing-edge-force expects 'normal' or 'full', got '" + options.opposingEdgeForce + "'");
  }
}

/** Parses `segment INPUT ...`; throws UsageError for anything malformed or out of range. */
inline Options
ParseCommandLine(int argc, char * argv[])
{
  std::vector<std::string> arguments(argv + 1, argv + argc);
  if (arguments.empty())
  {
    throw UsageError("no command given");
  }
  if (arguments[0] == "--help" || arguments[0] == "-h")
  {
    throw UsageError("");
  }
  // Slicer's calling style (tsurfaces --xml): options first, then INPUT and MESH, without the word `segment`.
  const bool impliedSegment = arguments[0].rfind("--", 0) == 0;
  if (arguments[0] != "segment" && !impliedSegment)
  {
    throw UsageError("unknown command '" + arguments[0] + "' (the commands are 'segment', 'cells' and 'parameters')");
  }
  Options options;
  options.commandLine.assign(argv, argv + argc);
  options.slicerProgress = impliedSegment;
  std::size_t i = impliedSegment ? 0 : 1;
  auto        value = [&arguments, &i](const std::string & flag) -> std::string {
    if (i + 1 >= arguments.size())
    {
      throw UsageError(flag + " needs a value");
    }
    return arguments[++i];
  };
  for (; i < arguments.size(); ++i)
  {
    std::string flag = arguments[i];
    const auto  equals = flag.find('=');
    if (flag.rfind("--", 0) == 0 && equals != std::string::npos)
    {
      arguments.insert(arguments.begin() + static_cast<long>(i) + 1, flag.substr(equals + 1));
      flag = flag.substr(0, equals);
    }
    if (flag.rfind("--", 0) == 0)
    {
      // Slicer's long flags cannot hold hyphens (TSurfacesSlicerDescription.h): --cell_size is --cell-size.
      std::replace(flag.begin(), flag.end(), '_', '-');
    }
    if (ParseTableOption(options, flag, value))
      continue;
    if (flag == "-o" || flag == "--output")
      options.mesh = value(flag);
    else if (flag == "--label")
      options.label = value(flag);
    else if (flag == "--report")
      options.report = value(flag);
    else if (flag == "--overlay")
      options.overlay = value(flag);
    else if (flag == "--render")
      options.render = value(flag);
    else if (flag == "--seed")
      options.seeds.push_back(ParsePoint(value(flag)));
    else if (flag == "--seeds")
      options.seedFiles.push_back(value(flag));
    else if (flag == "--seed-mask")
      options.seedMask = value(flag);
    else if (flag == "--series")
      options.series = value(flag);
    else if (flag == "--shrink")
      options.shrink = true;
    else if (flag == "--estimate-statistics")
      options.estimateStatistics = true;
    else if (flag == "--topology")
      options.topology = value(flag);
    else if (flag == "--models")
      options.models = value(flag);
    else if (flag == "--forbid-sphere")
      options.forbiddenSpheres.push_back(ParsePointAndValue(flag, value(flag)));
    else if (flag == "--forbid-mask")
      options.forbiddenMask = value(flag);
    else if (flag == "--spring")
      options.springs.push_back(ParsePointAndValue(flag, value(flag)));
    else if (flag == "--fixed-point")
      options.fixedPoints.push_back(ParsePoint(value(flag)));
    else if (flag == "--cells")
      options.cells = true;
    else if (flag == "--max-cells")
      options.maxCells = ParseCount(flag, value(flag), 1, 254);
    else if (flag == "--cell-springs")
      options.cellSprings = ParseNumber(flag, value(flag));
    else if (flag == "--cell-neck-ratio")
      options.cellNeckRatio = ParseNumber(flag, value(flag));
    else if (flag == "--cell-statistics")
      options.cellStatistics = value(flag);
    else if (flag == "--forces")
      options.forces = value(flag);
    else if (flag == "--movie")
      options.movie = value(flag);
    else if (flag == "--movie-every")
      options.movieEvery = ParseCount(flag, value(flag), 1, 1000000);
    else if (flag == "--normalization-margin")
      options.normalizationMargin = ParseCount(flag, value(flag), 0, 1u << 20);
    else if (flag == "--cells-out")
      options.cellsOut = value(flag);
    else if (flag == "--volcano")
      options.volcanos.push_back(ParsePointAndValue(flag, value(flag)));
    else if (flag == "--pin")
      options.pins.push_back(ParsePointAndValue(flag, value(flag)));
    else if (flag == "--fixed-polygon")
      options.fixedPolygon = true;
    else if (flag == "--opposing-edge-force")
      options.opposingEdgeForce = value(flag);
    else if (flag == "--threads")
      options.threads = ParseCount(flag, value(flag), 1, 1024);
    else if (flag == "--quiet" || flag == "-q")
      options.quiet = true;
    else if (flag == "--memory-limit")
      options.memoryLimit = ParseMemoryLimit(value(flag));
    else if (flag.rfind("-", 0) == 0)
      throw UsageError("unknown option '" + flag + "'");
    else if (options.input.empty())
      options.input = flag;
    else if (options.mesh.empty() && impliedSegment)
      options.mesh = flag; // Slicer's second positional argument
    else
      throw UsageError("unexpected argument '" + flag + "' (one INPUT only)");
  }
  CheckOptionsAgree(options);
  return options;
}

/** How `tsurfaces parameters` prints the table. */
enum class TableFormat
{
  Text,
  Markdown,
  /** The Markdown table of the parameters the tool sets, those with a flag (the README's). */
  MarkdownOfTheToolsFlags,
  List
};

inline std::string
EscapeMarkdownCell(const std::string & text)
{
  std::string escaped;
  for (const char c : text)
  {
    if (c == '|')
    {
      escaped += '\\';
    }
    escaped += c;
  }
  return escaped;
}

inline std::string
Quoted(const std::string & text)
{
  return text.empty() ? std::string() : "`" + text + "`";
}

/** The default column: the table's default and, when the tool's differs, the tool's. */
inline std::string
DefaultCell(const Parameters::Entry & entry)
{
  std::string text = Parameters::DefaultText(entry.Identifier);
  if (entry.CommandLineDefault[0] != '\0')
  {
    text += " (tool: " + std::string(entry.CommandLineDefault) + ")";
  }
  return text;
}

/** The range column: the interval and, when 0 stands for an automatic choice, which. */
inline std::string
RangeCell(const Parameters::Entry & entry)
{
  std::string text = Parameters::RangeText(entry.Identifier);
  if (entry.ZeroMeans[0] != '\0')
  {
    text += "; 0 = " + std::string(entry.ZeroMeans);
  }
  return text;
}

inline void
WriteParameterTableAsMarkdown(std::ostream & out, bool onlyTheToolsFlags = false)
{
  out << "| filter | parameter | flag | symbol | default | range | meaning |\n";
  out << "|---|---|---|---|---|---|---|\n";
  for (const auto & entry : Parameters::Table())
  {
    if (onlyTheToolsFlags && entry.Flag[0] == '\0')
    {
      continue;
    }
    out << "| " << Quoted(entry.Filter) << " | " << Quoted(entry.Name) << " | " << Quoted(entry.Flag) << " | "
        << entry.Symbol << " | " << EscapeMarkdownCell(DefaultCell(entry)) << " | "
        << EscapeMarkdownCell(RangeCell(entry)) << " | " << EscapeMarkdownCell(entry.Meaning) << " |\n";
  }
}

/** One line a parameter, tab-separated: filter, name, flag, symbol, default, range (for scripts and tests). */
inline void
WriteParameterTableAsList(std::ostream & out)
{
  for (const auto & entry : Parameters::Table())
  {
    out << entry.Filter << '\t' << entry.Name << '\t' << entry.Flag << '\t' << entry.Symbol << '\t'
        << Parameters::DefaultText(entry.Identifier) << '\t' << Parameters::RangeText(entry.Identifier) << '\n';
  }
}

inline void
WriteParameterTableAsText(std::ostream & out)
{
  for (const auto & entry : Parameters::Table())
  {
    out << entry.Filter << "::" << entry.Name;
    if (entry.Flag[0] != '\0')
    {
      out << " (" << entry.Flag << ")";
    }
    out << "\n    default " << DefaultCell(entry) << "; range " << RangeCell(entry) << "\n    " << entry.Meaning
        << "\n";
  }
}

/** Parses `parameters [--markdown | --markdown-flags | --list]`. */
inline TableFormat
ParseParametersCommand(int argc, char * argv[])
{
  if (argc > 3)
  {
    throw UsageError("'parameters' takes one option at most: --markdown, --markdown-flags or --list");
  }
  const std::string option = argc == 3 ? argv[2] : "";
  if (option.empty())
  {
    return TableFormat::Text;
  }
  if (option == "--markdown")
  {
    return TableFormat::Markdown;
  }
  if (option == "--markdown-flags")
  {
    return TableFormat::MarkdownOfTheToolsFlags;
  }
  if (option == "--list")
  {
    return TableFormat::List;
  }
  if (option == "--help" || option == "-h")
  {
    throw UsageError("");
  }
  throw UsageError("unknown option '" + option + "' of 'parameters' (--markdown, --markdown-flags or --list)");
}

inline void
WriteParameterTable(std::ostream & out, TableFormat format)
{
  switch (format)
  {
    case TableFormat::Markdown:
      WriteParameterTableAsMarkdown(out);
      break;
    case TableFormat::MarkdownOfTheToolsFlags:
      WriteParameterTableAsMarkdown(out, true);
      break;
    case TableFormat::List:
      WriteParameterTableAsList(out);
      break;
    case TableFormat::Text:
      WriteParameterTableAsText(out);
      break;
  }
}

/** Runs a command that answers its own --help (`cells`, `approximate`): `parse(argc, argv)` returns the options or
 * throws UsageError (empty for --help, -h or --version anywhere), `run(options)` does the work. Exit 0 on success
 * and for --help, -h and --version; 2 for a usage error (its line, then `usage`); 1 for a failure (one line). */
template <typename TParse, typename TRun>
int
RunCommandWithOwnUsage(int argc, char * argv[], const std::string & usage, TParse && parse, TRun && run)
{
  decltype(parse(argc, argv)) options;
  try
  {
    options = parse(argc, argv);
  }
  catch (const UsageError & error)
  {
    if (std::string(error.what()).empty())
    {
      const bool version = std::find(argv + 1, argv + argc, std::string("--version")) != argv + argc;
      std::cout << (version
                      ? "tsurfaces " TSURFACES_VERSION " (ITK " + std::string(itk::Version::GetITKVersion()) + ")\n"
                      : usage);
      return 0;
    }
    std::cerr << "tsurfaces: " << OneLine(error.what()) << "\n" << usage;
    return 2;
  }
  return RunReportingErrors("tsurfaces", "", [&]() -> int {
    run(options);
    return 0;
  });
}

} // namespace tsurfaces

#endif
