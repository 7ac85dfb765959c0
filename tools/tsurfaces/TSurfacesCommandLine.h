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

// The arguments of `tsurfaces segment` (DESIGN.md section 4) and their parsing.

#include "TSurfacesProgram.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tsurfaces
{

struct Options
{
  std::string                      input;
  std::string                      mesh;
  std::string                      label;
  std::string                      report;
  std::string                      overlay;
  std::vector<std::vector<double>> seeds;
  double                           seedRadius{ 0.0 };
  std::string                      seedMask;
  bool                             shrink{ false };
  std::optional<double>            mean, stddev, threshold;
  double                           k{ 2.0 };
  bool                             estimateStatistics{ false };
  double                           cellSize{ 0.0 };
  double                           edgeWeight{ 3.0 };
  double                           inflation{ 1.0 };
  double                           tension{ 0.2 };
  double                           rigidity{ 0.4 };
  double                           damping{ 1.0 };
  double                           timeStep{ 0.0 };
  unsigned int                     steps{ 4 };
  double                           edgeSigma{ 0.0 };
  std::optional<double>            intensitySigma;
  unsigned int                     maxDeformations{ 2000 };
  unsigned int                     freeze{ 3 };
  unsigned int                     levels{ 3 };
  unsigned int                     refinedFreeze{ 1 };
  std::string                      topology{ "free" };
  unsigned int                     threads{ 0 };
  bool                             quiet{ false };
};

inline const char *
UsageText()
{
  return "usage: tsurfaces segment INPUT -o MESH [--label LABEL_IMAGE] [--report REPORT.json] [--overlay PICTURE.png]\n"
         "  seeds:      --seed X,Y[,Z] (physical, repeatable) [--seed-radius R] | --seed-mask IMAGE | --shrink\n"
         "  intensity:  --mean M --stddev S [--k K] | --estimate-statistics [--k K] | --threshold T\n"
         "  grid:       --cell-size H (physical; default: the smallest spacing) --levels L (3: coarse-to-fine grids)\n"
         "  forces:     --edge-weight P (3) --inflation Q (1) --tension A (0.2) --rigidity B (0.4)\n"
         "              --damping G (1) --time-step DT (0 = automatic) --steps N (4) --edge-sigma S (smallest "
         "spacing)\n"
         "              --intensity-sigma S (smoothing before the intensity test; default: the smallest spacing)\n"
         "  run:        --max-deformations M (2000) --freeze F (3) --refined-freeze F (1, on the finer levels)\n"
         "              --topology free|preserve --threads T --quiet\n"
         "  MESH by extension: .vtk .obj .off .stl .vtp (2D contours: .vtk .vtp)\n";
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
  if (used != text.size() || !std::isfinite(value))
  {
    throw UsageError(flag + " expects a number, got '" + text + "'");
  }
  return value;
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

inline std::vector<double>
ParsePoint(const std::string & text)
{
  std::vector<double> coordinates;
  std::stringstream   stream(text);
  std::string         part;
  while (std::getline(stream, part, ','))
  {
    coordinates.push_back(ParseNumber("--seed", part));
  }
  if (coordinates.size() < 2 || coordinates.size() > 3)
  {
    throw UsageError("--seed expects X,Y or X,Y,Z, got '" + text + "'");
  }
  return coordinates;
}

inline void
RequireInRange(const std::string & flag, double value, double lowest, double highest, bool lowestIncluded = true)
{
  if (!(value <= highest) || value < lowest || (!lowestIncluded && value == lowest))
  {
    std::ostringstream message;
    message << flag << " must lie in " << (lowestIncluded ? "[" : "(") << lowest << ", " << highest << "], got "
            << value;
    throw UsageError(message.str());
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
  if (arguments[0] != "segment")
  {
    throw UsageError("unknown command '" + arguments[0] + "' (the command is 'segment')");
  }
  Options     options;
  std::size_t i = 1;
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
    if (flag == "-o" || flag == "--output")
      options.mesh = value(flag);
    else if (flag == "--label")
      options.label = value(flag);
    else if (flag == "--report")
      options.report = value(flag);
    else if (flag == "--overlay")
      options.overlay = value(flag);
    else if (flag == "--seed")
      options.seeds.push_back(ParsePoint(value(flag)));
    else if (flag == "--seed-radius")
      options.seedRadius = ParseNumber(flag, value(flag));
    else if (flag == "--seed-mask")
      options.seedMask = value(flag);
    else if (flag == "--shrink")
      options.shrink = true;
    else if (flag == "--mean")
      options.mean = ParseNumber(flag, value(flag));
    else if (flag == "--stddev")
      options.stddev = ParseNumber(flag, value(flag));
    else if (flag == "--k")
      options.k = ParseNumber(flag, value(flag));
    else if (flag == "--estimate-statistics")
      options.estimateStatistics = true;
    else if (flag == "--threshold")
      options.threshold = ParseNumber(flag, value(flag));
    else if (flag == "--cell-size")
      options.cellSize = ParseNumber(flag, value(flag));
    else if (flag == "--edge-weight")
      options.edgeWeight = ParseNumber(flag, value(flag));
    else if (flag == "--inflation")
      options.inflation = ParseNumber(flag, value(flag));
    else if (flag == "--tension")
      options.tension = ParseNumber(flag, value(flag));
    else if (flag == "--rigidity")
      options.rigidity = ParseNumber(flag, value(flag));
    else if (flag == "--damping")
      options.damping = ParseNumber(flag, value(flag));
    else if (flag == "--time-step")
      options.timeStep = ParseNumber(flag, value(flag));
    else if (flag == "--steps")
      options.steps = ParseCount(flag, value(flag), 1, 100);
    else if (flag == "--edge-sigma")
      options.edgeSigma = ParseNumber(flag, value(flag));
    else if (flag == "--intensity-sigma")
      options.intensitySigma = ParseNumber(flag, value(flag));
    else if (flag == "--max-deformations")
      options.maxDeformations = ParseCount(flag, value(flag), 1, 10000000);
    else if (flag == "--levels")
      options.levels = ParseCount(flag, value(flag), 1, 8);
    else if (flag == "--refined-freeze")
      options.refinedFreeze = ParseCount(flag, value(flag), 1, 1000000);
    else if (flag == "--freeze")
      options.freeze = ParseCount(flag, value(flag), 0, 1000000);
    else if (flag == "--topology")
      options.topology = value(flag);
    else if (flag == "--threads")
      options.threads = ParseCount(flag, value(flag), 1, 1024);
    else if (flag == "--quiet" || flag == "-q")
      options.quiet = true;
    else if (flag.rfind("-", 0) == 0)
      throw UsageError("unknown option '" + flag + "'");
    else if (options.input.empty())
      options.input = flag;
    else
      throw UsageError("unexpected argument '" + flag + "' (one INPUT only)");
  }
  if (options.input.empty())
  {
    throw UsageError("no INPUT image");
  }
  if (options.mesh.empty())
  {
    throw UsageError("no output mesh: give -o MESH");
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
  if (options.stddev)
  {
    RequireInRange("--stddev", *options.stddev, 0.0, 1e30, false);
  }
  RequireInRange("--k", options.k, 0.0, 1000.0, false);
  if (options.seeds.empty() && options.seedMask.empty() && !options.shrink)
  {
    throw UsageError("no seed: give --seed X,Y[,Z], --seed-mask IMAGE or --shrink");
  }
  if (options.estimateStatistics && options.seeds.empty() && options.seedMask.empty())
  {
    throw UsageError("--estimate-statistics needs seeds (--seed or --seed-mask) to estimate from");
  }
  RequireInRange("--seed-radius", options.seedRadius, 0.0, 1e9);
  RequireInRange("--cell-size", options.cellSize, 0.0, 1e9);
  RequireInRange("--edge-weight", options.edgeWeight, 0.0, 10.0);
  RequireInRange("--inflation", options.inflation, 0.0, 10.0, false);
  RequireInRange("--tension", options.tension, 0.0, 10.0);
  RequireInRange("--rigidity", options.rigidity, 0.0, 10.0);
  RequireInRange("--damping", options.damping, 0.0, 100.0, false);
  RequireInRange("--time-step", options.timeStep, 0.0, 1e6);
  RequireInRange("--edge-sigma", options.edgeSigma, 0.0, 1e9);
  if (options.intensitySigma)
  {
    RequireInRange("--intensity-sigma", *options.intensitySigma, 0.0, 1e9);
  }
  if (options.topology != "free" && options.topology != "preserve")
  {
    throw UsageError("--topology expects 'free' or 'preserve', got '" + options.topology + "'");
  }
  return options;
}

} // namespace tsurfaces

#endif
