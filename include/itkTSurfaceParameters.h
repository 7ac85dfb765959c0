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
#ifndef itkTSurfaceParameters_h
#define itkTSurfaceParameters_h

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

namespace itk
{

/** \class TSurfaceParameters
 * \brief The one definition of every numeric and on/off parameter of the T-surface filters: its default, its
 * range, its command-line flag, its thesis symbol and its meaning.
 *
 * TSurfaceImageToMeshFilter, TSurfaceEdgePotentialImageFilter and TSurfaceInflationSpeedImageFilter initialise
 * their members from this table and check their values against it; the `tsurfaces` tool takes its defaults and
 * ranges from it and prints it (`tsurfaces parameters --markdown`), which is how docs/parameters.md and the
 * README's parameter table are written. A test fails when those documents, or the "Default ...; range ..."
 * words in the filters' Doxygen, disagree with the table.
 *
 * Every value must be finite. A range bound may be open or closed; an infinite bound is always open. Where 0
 * stands for an automatic choice, ZeroMeans says which, and 0 lies in the range.
 *
 * \ingroup TSurfaces
 */
class TSurfaceParameters
{
public:
  /** Whether a parameter takes any real number, a whole number, or on (1) / off (0). */
  enum class Kind : std::uint8_t
  {
    Real,
    WholeNumber,
    Switch
  };

  /** Identifies an entry; the order is the table's. */
  enum class Id : std::uint8_t
  {
    SeedRadius,
    SeedGridSpacing,
    CellSize,
    EdgeWeight,
    InflationWeight,
    Tension,
    Rigidity,
    Damping,
    TimeStep,
    StepsPerDeformation,
    NumberOfResolutionLevels,
    FreezingTemperature,
    RefinedFreezingTemperature,
    FreezingMotion,
    MaximumDeformations,
    PreserveTopology,
    SeparateModels,
    EdgeStoppedRetreat,
    RetreatFadingPower,
    OpposingEdgeForceAlongNormal,
    ScaleInvariantRigidity,
    Sigma,
    NormalizeForce,
    Mean,
    StandardDeviation,
    K,
    Threshold,
    SmoothingSigma,
    SmoothWidth,
    AdaptiveStatisticsRadius,
    ClassicalTension,
    ClassicalRigidity,
    ClassicalEdgeWeight,
    ClassicalInflationWeight,
    ClassicalRetreatFadingPower,
    ClassicalDamping,
    ClassicalTimeStep,
    ClassicalNumberOfTimeSteps,
    NumberOfParameters
  };

  struct Entry
  {
    Id           Identifier;
    const char * Filter;
    /** The name of the filter's Set/Get methods. */
    const char * Name;
    /** The `tsurfaces segment` option that sets it, or "" when the tool has none. */
    const char * Flag;
    /** The symbol of McInerney's thesis (UTF-8), or "". */
    const char * Symbol;
    Kind         ValueKind;
    double       Default;
    double       Minimum;
    bool         MinimumIncluded;
    double       Maximum;
    bool         MaximumIncluded;
    /** What 0 stands for when it is an automatic choice, or "". */
    const char * ZeroMeans;
    /** The tool's default when it is not Default (it depends on the image or on other options), or "". */
    const char * CommandLineDefault;
    /** One line, present tense. */
    const char * Meaning;
  };

  static constexpr std::size_t NumberOfEntries = static_cast<std::size_t>(Id::NumberOfParameters);
  using TableType = std::array<Entry, NumberOfEntries>;

  /** The table, in the order of Id. */
  static constexpr const TableType &
  Table()
  {
    return s_Table;
  }

  static constexpr const Entry &
  Get(Id id)
  {
    return s_Table[static_cast<std::size_t>(id)];
  }

  static constexpr double
  Default(Id id)
  {
    return Get(id).Default;
  }

  static constexpr unsigned int
  DefaultWholeNumber(Id id)
  {
    return static_cast<unsigned int>(Get(id).Default);
  }

  static constexpr bool
  DefaultSwitch(Id id)
  {
    return Get(id).Default != 0.0;
  }

  /** Whether `value` is finite, inside the range of `id` and, for a whole number or a switch, integral. */
  static bool
  Admits(Id id, double value)
  {
    const Entry & entry = Get(id);
    if (!std::isfinite(value))
    {
      return false;
    }
    if (entry.ValueKind != Kind::Real && value != std::floor(value))
    {
      return false;
    }
    const bool aboveMinimum = entry.MinimumIncluded ? value >= entry.Minimum : value > entry.Minimum;
    const bool belowMaximum = entry.MaximumIncluded ? value <= entry.Maximum : value < entry.Maximum;
    return aboveMinimum && belowMaximum;
  }

  /** A bound or a default as the documents and messages print it: whole numbers below 10^6 in full, others in
   * the shortest form (0.2, 1e9, 1e-6). */
  static std::string
  FormatNumber(double value)
  {
    std::ostringstream text;
    if (value == std::floor(value) && std::abs(value) < 1e6)
    {
      text << static_cast<long long>(value);
      return text.str();
    }
    text << value;
    // The stream writes 1e+09 and 1e-06; the documents write 1e9 and 1e-6.
    std::string formatted = text.str();
    const auto  exponent = formatted.find('e');
    if (exponent == std::string::npos)
    {
      return formatted;
    }
    const bool  negative = formatted[exponent + 1] == '-';
    std::string digits = formatted.substr(exponent + 2);
    digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));
    return formatted.substr(0, exponent) + (negative ? "e-" : "e") + digits;
  }

  /** The range in interval notation: "[0, 10]", "(0, 100]", "[0, inf)", "any finite number". */
  static std::string
  RangeText(Id id)
  {
    const Entry & entry = Get(id);
    if (entry.ValueKind == Kind::Switch)
    {
      return "on or off";
    }
    const bool noMinimum = entry.Minimum == -std::numeric_limits<double>::infinity();
    const bool noMaximum = entry.Maximum == std::numeric_limits<double>::infinity();
    if (noMinimum && noMaximum)
    {
      return "any finite number";
    }
    std::string text = noMinimum ? "(-inf" : (entry.MinimumIncluded ? "[" : "(") + FormatNumber(entry.Minimum);
    text += ", ";
    text += noMaximum ? "inf)" : FormatNumber(entry.Maximum) + (entry.MaximumIncluded ? "]" : ")");
    return text;
  }

  /** The default as the documents print it: a number, or "on" / "off". */
  static std::string
  DefaultText(Id id)
  {
    const Entry & entry = Get(id);
    if (entry.ValueKind == Kind::Switch)
    {
      return DefaultSwitch(id) ? "on" : "off";
    }
    return FormatNumber(entry.Default);
  }

  /** The one message format for a value outside its range: "EdgeWeight (p) must lie in [0, 10]; got 12". */
  static std::string
  OutOfRangeMessage(Id id, double value)
  {
    const Entry &      entry = Get(id);
    std::ostringstream message;
    message << entry.Name;
    if (entry.Symbol[0] != '\0')
    {
      message << " (" << entry.Symbol << ")";
    }
    if (entry.ValueKind == Kind::WholeNumber)
    {
      message << " must be a whole number in ";
    }
    else
    {
      message << " must lie in ";
    }
    message << RangeText(id) << "; got " << value;
    return message.str();
  }

  /** Checks of the table, run at compile time (see the static_asserts after the class). */
  static constexpr bool
  IdentifiersFollowTheTable()
  {
    for (std::size_t index = 0; index < NumberOfEntries; ++index)
    {
      if (static_cast<std::size_t>(s_Table[index].Identifier) != index)
      {
        return false;
      }
    }
    return true;
  }

  static constexpr bool
  DefaultsLieInTheirRanges()
  {
    for (const Entry & entry : s_Table)
    {
      const bool aboveMinimum = entry.MinimumIncluded ? entry.Default >= entry.Minimum : entry.Default > entry.Minimum;
      const bool belowMaximum = entry.MaximumIncluded ? entry.Default <= entry.Maximum : entry.Default < entry.Maximum;
      if (!aboveMinimum || !belowMaximum)
      {
        return false;
      }
    }
    return true;
  }


private:
  static constexpr double Infinity = std::numeric_limits<double>::infinity();
  static constexpr bool   Closed = true;
  static constexpr bool   Open = false;

  static constexpr const char * MeshFilter = "TSurfaceImageToMeshFilter";
  static constexpr const char * EdgeFilter = "TSurfaceEdgePotentialImageFilter";
  static constexpr const char * SpeedFilter = "TSurfaceInflationSpeedImageFilter";
  static constexpr const char * ClassicalFilter = "TSurfaceClassicalModelMeshFilter";
  static constexpr Kind         Real = Kind::Real;
  static constexpr Kind         Whole = Kind::WholeNumber;
  static constexpr Kind         Switch = Kind::Switch;

  // clang-format off
  static constexpr TableType s_Table{ {
    { Id::SeedRadius, MeshFilter, "SeedRadius", "--seed-radius", "", Real,
      0.0, 0.0, Closed, 1e9, Closed, "two cells", "",
      "radius of the seed discs or balls around the seed points, physical units" },
    { Id::SeedGridSpacing, MeshFilter, "SeedGridSpacing", "--seed-grid", "", Real,
      0.0, 0.0, Closed, 1e9, Closed, "no seed grid", "",
      "automatic segmentation: seeds on a grid of this spacing, kept where the intensity model accepts them (5.1.5)" },
    { Id::CellSize, MeshFilter, "CellSize", "--cell-size", "h", Real,
      0.0, 0.0, Closed, 1e9, Closed, "the smallest image spacing", "",
      "grid cell size, physical units, the same along every axis: the resolution of the result" },
    { Id::EdgeWeight, MeshFilter, "EdgeWeight", "--edge-weight", "p", Real,
      3.0, 0.0, Closed, 10.0, Closed, "", "",
      "weight of the edge force -p grad P (thesis eq. 4.6); the force is normalised to a unit maximum" },
    { Id::InflationWeight, MeshFilter, "InflationWeight", "--inflation", "q", Real,
      1.0, 0.0, Open, 10.0, Closed, "", "",
      "weight of the inflation q F n (thesis eq. 4.5)" },
    { Id::Tension, MeshFilter, "Tension", "--tension", "a", Real,
      0.2, 0.0, Closed, 10.0, Closed, "", "",
      "spring constant of the tension, per length in the image's smallest spacing, so that it does not depend on the unit (thesis eq. 4.2)" },
    { Id::Rigidity, MeshFilter, "Rigidity", "--rigidity", "b", Real,
      0.4, 0.0, Closed, 10.0, Closed, "", "",
      "weight of the pull towards the neighbours' centroid (thesis eq. 4.3, 6.1)" },
    { Id::Damping, MeshFilter, "Damping", "--damping", "γ", Real,
      1.0, 0.0, Open, 100.0, Closed, "", "",
      "damping: a node's velocity is the sum of its forces divided by gamma (thesis eq. 4.7)" },
    { Id::TimeStep, MeshFilter, "TimeStep", "--time-step", "Δt", Real,
      0.0, 0.0, Closed, 1e6, Closed,
      "the step at which the inflation moves a node 0.9 cell per deformation step", "",
      "time step of the explicit Euler integration" },
    { Id::StepsPerDeformation, MeshFilter, "StepsPerDeformation", "--steps", "N", Whole,
      4.0, 1.0, Closed, 100.0, Closed, "", "",
      "time steps per deformation step, between two reparameterisations (thesis 4.3.2)" },
    { Id::NumberOfResolutionLevels, MeshFilter, "NumberOfResolutionLevels", "--levels", "L", Whole,
      3.0, 1.0, Closed, 8.0, Closed, "", "",
      "grid resolutions, coarse to fine: the first grid has cells of 2^(L-1) CellSize (thesis 5.1.3, 6.2.2)" },
    { Id::FreezingTemperature, MeshFilter, "FreezingTemperature", "--freeze", "F", Whole,
      3.0, 0.0, Closed, 1e6, Closed, "never freeze", "",
      "deformation steps after which an unchanged boundary element freezes (thesis 4.3.4)" },
    { Id::RefinedFreezingTemperature, MeshFilter, "RefinedFreezingTemperature", "--refined-freeze", "", Whole,
      1.0, 1.0, Closed, 1e6, Closed, "", "",
      "freezing temperature on the grid levels after the first; the smaller of it and F applies" },
    { Id::FreezingMotion, MeshFilter, "FreezingMotion", "--freeze-motion", "", Real,
      0.15, 0.0, Closed, 1.0, Closed, "age in every step not rebuilt (the thesis's rule)", "",
      "on the finer grids, an element ages only in the steps where no node advanced more than this of its edge" },
    { Id::MaximumDeformations, MeshFilter, "MaximumDeformations", "--max-deformations", "M", Whole,
      2000.0, 1.0, Closed, 1e7, Closed, "", "",
      "the most deformation steps run; a run that reaches it reports that it has not converged" },
    { Id::PreserveTopology, MeshFilter, "PreserveTopology", "--topology preserve", "", Switch,
      0.0, 0.0, Closed, 1.0, Closed, "", "",
      "models keep their topology: they meet themselves without merging or splitting (thesis 5.2.3, 6.3.1)" },
    { Id::SeparateModels, MeshFilter, "SeparateModels", "--models separate", "", Switch,
      0.0, 0.0, Closed, 1.0, Closed, "", "",
      "one model per seed: models collide without merging, and the label image holds their identifiers (5.1.5)" },
    { Id::EdgeStoppedRetreat, MeshFilter, "EdgeStoppedRetreat", "", "", Switch,
      1.0, 0.0, Closed, 1.0, Closed, "", "",
      "a retreating node (F < 0) is pushed back with q F (1 + P)^m, so the edge force can carry it to the edge" },
    { Id::RetreatFadingPower, MeshFilter, "RetreatFadingPower", "--retreat-power", "m", Real,
      3.0, 0.0, Closed, 16.0, Closed, "", "",
      "power m of the retreat's fading (1 + P)^m near an edge; 1 is the plain edge stop, 0 no fading" },
    { Id::OpposingEdgeForceAlongNormal, MeshFilter, "OpposingEdgeForceAlongNormal", "--opposing-edge-force normal",
      "", Switch, 1.0, 0.0, Closed, 1.0, Closed, "", "",
      "where the edge force -p grad P opposes the inflation q F n, only its component along n acts" },
    { Id::ScaleInvariantRigidity, MeshFilter, "ScaleInvariantRigidity", "", "", Switch,
      1.0, 0.0, Closed, 1.0, Closed, "", "",
      "the rigidity displacement is divided by the mean neighbour distance (thesis 6.1)" },
    { Id::Sigma, EdgeFilter, "Sigma", "--edge-sigma", "σ", Real,
      1.0, 0.0, Closed, 1e9, Closed, "the smallest image spacing", "the smallest image spacing",
      "Gaussian scale of the edge potential P = -c |grad(G_sigma * I)|^2, physical units (thesis eq. 2.5)" },
    { Id::NormalizeForce, EdgeFilter, "NormalizeForce", "", "", Switch,
      1.0, 0.0, Closed, 1.0, Closed, "", "",
      "the edge force field is divided by its largest magnitude" },
    { Id::Mean, SpeedFilter, "Mean", "--mean", "μ", Real,
      0.0, -Infinity, Open, Infinity, Open, "", "none: given with --stddev",
      "the object's mean intensity (thesis 4.2.2)" },
    { Id::StandardDeviation, SpeedFilter, "StandardDeviation", "--stddev", "σ", Real,
      1.0, 0.0, Open, 1e30, Closed, "", "none: given with --mean",
      "the object's intensity standard deviation (thesis 4.2.2)" },
    { Id::K, SpeedFilter, "K", "--k", "k", Real,
      2.0, 0.0, Open, 1000.0, Closed, "", "",
      "standard deviations from the mean that still count as object: F = +1 where |I - mu| <= k sigma" },
    { Id::Threshold, SpeedFilter, "Threshold", "--threshold", "T", Real,
      0.0, -Infinity, Open, Infinity, Open, "", "none: given for the threshold model",
      "intensity at and above which the threshold model counts as object (F = +1 where I >= T)" },
    { Id::SmoothingSigma, SpeedFilter, "SmoothingSigma", "--intensity-sigma", "", Real,
      0.0, 0.0, Closed, 1e9, Closed, "the raw intensities",
      "the smallest image spacing in 2D, 0.66 of it in 3D (the same noise reduction)",
      "Gaussian scale, physical units, of the smoothing before the intensity test" },
    { Id::SmoothWidth, SpeedFilter, "SmoothWidth", "", "w", Real,
      0.0, 0.0, Closed, Infinity, Open, "the binary step", "",
      "width, intensity units, of the optional tanh transition of F" },
    { Id::AdaptiveStatisticsRadius, SpeedFilter, "AdaptiveStatisticsRadius", "--adaptive-statistics", "R", Real,
      0.0, 0.0, Closed, 1e9, Closed, "the global mu and sigma everywhere", "",
      "half-width, physical units, of the box in which mu and sigma are re-estimated around each pixel from the "
      "pixels the model accepts, for drifting brightness (thesis 7.2.2, 7.3.5)" },
    { Id::ClassicalTension, ClassicalFilter, "Tension", "", "a", Real,
      2.0, 0.0, Closed, 10.0, Closed, "", "",
      "classical model: spring constant of the tension towards the component's mean element length (thesis 5.1.4)" },
    { Id::ClassicalRigidity, ClassicalFilter, "Rigidity", "", "b", Real,
      0.4, 0.0, Closed, 10.0, Closed, "", "",
      "classical model: weight of the pull towards the neighbours' centroid, per mean element length" },
    { Id::ClassicalEdgeWeight, ClassicalFilter, "EdgeWeight", "", "p", Real,
      3.0, 0.0, Closed, 10.0, Closed, "", "",
      "classical model: weight of the edge force -p grad P" },
    { Id::ClassicalInflationWeight, ClassicalFilter, "InflationWeight", "", "q", Real,
      1.0, 0.0, Closed, 10.0, Closed, "", "",
      "classical model: weight of the inflation q F n" },
    { Id::ClassicalRetreatFadingPower, ClassicalFilter, "RetreatFadingPower", "", "m", Real,
      3.0, 0.0, Closed, 16.0, Closed, "", "",
      "classical model: a retreating node (F < 0) is pushed back with q F (1 + P)^m when P is given" },
    { Id::ClassicalDamping, ClassicalFilter, "Damping", "", "γ", Real,
      1.0, 0.0, Open, 100.0, Closed, "", "",
      "classical model: damping, a node's velocity is the sum of its forces divided by gamma" },
    { Id::ClassicalTimeStep, ClassicalFilter, "TimeStep", "", "Δt", Real,
      0.0, 0.0, Closed, 1e6, Closed, "half the explicit Euler stability bound of the internal forces", "",
      "classical model: time step of the explicit Euler integration" },
    { Id::ClassicalNumberOfTimeSteps, ClassicalFilter, "NumberOfTimeSteps", "", "N", Whole,
      200.0, 0.0, Closed, 1e7, Closed, "", "",
      "classical model: explicit Euler steps of one update (thesis 5.1.4, 6.2.2)" },
  } };
  // clang-format on
};

static_assert(TSurfaceParameters::IdentifiersFollowTheTable(), "the entries of the table must be in the order of Id");
static_assert(TSurfaceParameters::DefaultsLieInTheirRanges(), "every default must lie in its range");

} // end namespace itk

#endif
