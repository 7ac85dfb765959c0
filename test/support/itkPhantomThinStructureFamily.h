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
#ifndef itkPhantomThinStructureFamily_h
#define itkPhantomThinStructureFamily_h

#include "itkImage.h"
#include "itkMath.h"
#include "itkPhantomShape.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace itk
{

/** \class PhantomThinStructureFamily
 * \brief A deterministic family of random thin structures (curved tubes, spirals, combs, small trees) with
 * their image geometry, for tests and benchmarks of models that must flow along narrow parts from one seed.
 *
 * Generate(seed) returns one case: a PhantomShape built from tubes (itk::PhantomShape::Tube, joined by
 * Union), its true topology (one component, no hole / genus 0), a seed point at one end of the structure
 * (on the centreline, SeedInsetInRadii radii in from the end) with a seed radius that fits (half the local
 * tube radius), and the geometry of an image to rasterise it
 * on: size, spacing (isotropic or anisotropic), direction (identity or rotated) and a non-zero origin.
 *
 * The kind follows the seed: seed % 4 gives CurvedTube, Spiral, Comb, Tree, so any run of consecutive
 * seeds has the kinds in equal shares.
 *
 * - CurvedTube: a tube along a random smooth centreline, a graph over one axis of a sum of 2-3 sinusoids
 *   per other axis (it cannot cross itself);
 * - Spiral: 2D an Archimedean spiral of 0.75-2.5 turns, 3D a helix of 1.25-2.5 turns, seeded at the inner
 *   (2D) or lower (3D) end, as in the thesis's spiral tube (McInerney, section 5.1.1);
 * - Comb: a bar with 3-6 teeth of random lengths, seeded at one end of the bar; 2D teeth on one side with
 *   small tilts, 3D teeth turned about the bar from one to the next (a bottle brush);
 * - Tree: a trunk that branches 2 or 3 times into two, each generation narrower and shorter, seeded at the
 *   foot of the trunk.
 *
 * Widths are 2 x radius, in voxels of the smallest spacing: tubes and teeth 3-8 voxels in 2D. In 3D the
 * smallest radius is 2 voxels (width 4): a 3-voxel 3D tube blurred by one voxel peaks at about half the
 * contrast, below the intensity model of the benchmarks, and would test the image, not the model.
 * Every part keeps the others at a wall-to-wall gap of at least WallGapInWidths widths of the narrower one,
 * except near the junction they share (MeetsClearance() checks it on the sampled centrelines), and
 * stays at least MarginInVoxels voxels inside the image domain.
 *
 * Determinism: the random numbers come from std::mt19937_64, whose sequence the C++ standard fixes,
 * mapped to [0, 1) here by its top 53 bits. std::uniform_real_distribution and the other standard
 * distributions are not used: their algorithms are left to each standard library, so they would give
 * other structures with libc++ or MSVC than with libstdc++. The same seed gives the same case (and,
 * with the same mathematical library, the same doubles) everywhere.
 *
 * \tparam VDimension 2 or 3.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class PhantomThinStructureFamily
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PhantomThinStructureFamily);
  PhantomThinStructureFamily() = delete;

  static_assert(VDimension == 2 || VDimension == 3, "PhantomThinStructureFamily is for 2D and 3D");

  using ShapeType = PhantomShape<VDimension>;
  using ShapePointer = typename ShapeType::Pointer;
  using PointType = typename ShapeType::PointType;
  using VectorType = typename ShapeType::VectorType;
  using PolylineType = typename ShapeType::PolylineType;
  using ImageType = Image<float, VDimension>;
  using SizeType = typename ImageType::SizeType;
  using SpacingType = typename ImageType::SpacingType;
  using DirectionType = typename ImageType::DirectionType;

  enum class KindEnum : std::uint8_t
  {
    CurvedTube,
    Spiral,
    Comb,
    Tree
  };

  /** Wall-to-wall gap between parts that are not neighbours along the structure, in widths. */
  static constexpr double WallGapInWidths = 2.0;
  /** Free border between the structure and the image boundary, in voxels of the largest spacing. */
  static constexpr double MarginInVoxels = 4.0;
  /** Radii in voxels of the smallest spacing. */
  static constexpr double SmallestRadiusInVoxels = VDimension == 2 ? 1.5 : 2.0;
  static constexpr double LargestRadiusInVoxels = 4.0;
  /** The seed lies on the centreline of the first tube this many of its radii from its end (at most a quarter
   * of its length): at the very end, the blurred cap is the faintest part of the tube. */
  static constexpr double SeedInsetInRadii = 1.5;

  /** The grid of the image the case is rasterised on. */
  struct GeometryType
  {
    SizeType      size{};
    SpacingType   spacing{};
    PointType     origin{};
    DirectionType direction{};
    bool          anisotropic{ false };
    double        rotationDegrees{ 0.0 };
  };

  /** One straight or curved tube of the structure; it starts on its parent (-1 for the first tube). */
  struct TubeType
  {
    PolylineType centreline{};
    double       radius{ 0.0 };
    int          parent{ -1 };
  };

  /** One case of the family. */
  struct CaseDescription
  {
    std::string           name{};
    std::uint64_t         seed{ 0 };
    KindEnum              kind{ KindEnum::CurvedTube };
    ShapePointer          shape{};
    std::vector<TubeType> tubes{};
    /** True topology: connected components, and holes (2D) or total genus (3D). */
    unsigned int components{ 1 };
    unsigned int holes{ 0 };
    /** Physical seed point at one end, inside the first tube, and a radius that fits there. */
    PointType seedPoint{};
    double    seedRadius{ 0.0 };
    /** Radius of the tube the seed lies in, physical. */
    double seedTubeRadius{ 0.0 };
    /** Smallest and largest width (2 x radius) in voxels of the smallest spacing. */
    double       smallestWidthInVoxels{ 0.0 };
    double       largestWidthInVoxels{ 0.0 };
    double       centrelineLength{ 0.0 };
    GeometryType geometry{};
    /** The seed of the image noise for this case. */
    std::uint32_t noiseSeed{ 0 };
  };

  static const char *
  KindName(KindEnum kind)
  {
    switch (kind)
    {
      case KindEnum::CurvedTube:
        return "CurvedTube";
      case KindEnum::Spiral:
        return "Spiral";
      case KindEnum::Comb:
        return "Comb";
      case KindEnum::Tree:
      default:
        return "Tree";
    }
  }

  /** The case of this seed; the same seed always gives the same case. */
  static CaseDescription
  Generate(std::uint64_t seed)
  {
    RandomSource    random(MixSeed(seed));
    CaseDescription description;
    description.seed = seed;
    description.kind = static_cast<KindEnum>(seed % 4);
    description.geometry = DrawGeometry(random);
    description.noiseSeed = static_cast<std::uint32_t>(random.Integer(1, 0x7fffffffu));
    const Frame frame = MakeFrame(random, description.geometry);
    description.tubes = DrawStructure(random, frame, description.kind);
    for (TubeType & tube : description.tubes)
    {
      for (PointType & point : tube.centreline)
      {
        point = Place(frame, point);
      }
    }
    Describe(description, frame.voxel);
    return description;
  }

  /** True when every two samples of the centrelines that lie further apart along the structure than three
   * times their clearance are at least that clearance apart in space; the clearance of two samples is the
   * sum of their radii plus WallGapInWidths widths of the narrower one. Centrelines are sampled every
   * `step` (physical). Exposed for tests. */
  static bool
  MeetsClearance(const std::vector<TubeType> & tubes, double step)
  {
    const Samples                       samples = SampleTubes(tubes, step);
    const size_t                        count = samples.position.size();
    const std::vector<std::vector<int>> neighbours = Neighbours(samples);
    for (size_t from = 0; from < count; ++from)
    {
      const std::vector<double> along = DistancesAlongStructure(samples, neighbours, from);
      for (size_t to = from + 1; to < count; ++to)
      {
        const double clearance = Clearance(samples.radius[from], samples.radius[to]);
        if (along[to] > 3.0 * clearance && samples.position[from].EuclideanDistanceTo(samples.position[to]) < clearance)
        {
          return false;
        }
      }
    }
    return true;
  }

private:
  /** Uniform numbers from a fixed engine, with a fixed mapping (see the class description). */
  class RandomSource
  {
  public:
    explicit RandomSource(std::uint64_t seed) : m_Engine(seed) {}

    /** Uniform in [0, 1): the top 53 bits of one draw. */
    double
    UnitInterval()
    {
      return static_cast<double>(m_Engine() >> 11) * (1.0 / 9007199254740992.0);
    }

    double
    Uniform(double low, double high)
    {
      return low + (high - low) * this->UnitInterval();
    }

    /** Uniform among the integers low..high (inclusive). */
    std::uint64_t
    Integer(std::uint64_t low, std::uint64_t high)
    {
      const double        count = static_cast<double>(high - low) + 1.0;
      const std::uint64_t offset = static_cast<std::uint64_t>(this->UnitInterval() * count);
      return low + std::min(offset, high - low);
    }

    bool
    Chance(double probability)
    {
      return this->UnitInterval() < probability;
    }

    double
    Sign()
    {
      return this->Chance(0.5) ? 1.0 : -1.0;
    }

  private:
    std::mt19937_64 m_Engine;
  };

  /** The design box: a cube of half side `halfSide` about `centre`, spanned by `axes` (signed coordinate
   * axes in a random order), inside the image domain; design coordinates are offsets along the axes. */
  struct Frame
  {
    PointType                          centre{};
    double                             halfSide{ 0.0 };
    std::array<VectorType, VDimension> axes{};
    /** The smallest spacing (a voxel, for radii) and the border to keep free, physical. */
    double voxel{ 1.0 };
    double margin{ 0.0 };
  };

  /** Centreline samples with their radius and the tree they form (`link` is the previous sample, or -1). */
  struct Samples
  {
    std::vector<PointType> position{};
    std::vector<double>    radius{};
    std::vector<int>       link{};
  };

  /** SplitMix64 of the seed and the dimension: neighbouring seeds give unrelated engines. */
  static std::uint64_t
  MixSeed(std::uint64_t seed)
  {
    std::uint64_t value = seed * 0x9E3779B97F4A7C15ull + VDimension * 0xBF58476D1CE4E5B9ull + 0x632BE59BD9B4E019ull;
    value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9ull;
    value = (value ^ (value >> 27)) * 0x94D049BB133111EBull;
    return value ^ (value >> 31);
  }

  static double
  Clearance(double firstRadius, double secondRadius)
  {
    return firstRadius + secondRadius + WallGapInWidths * 2.0 * std::min(firstRadius, secondRadius);
  }

  static double
  Radians(double degrees)
  {
    return degrees * Math::pi / 180.0;
  }

  /** Size 128-192 (2D) or 64-80 (3D) along the finer axes; half the cases have one coarser axis (1.3 in 2D,
   * 1.5 in 3D, fewer voxels along it so the domain stays about square); a third a rotated direction. */
  static GeometryType
  DrawGeometry(RandomSource & random)
  {
    GeometryType geometry;
    const double side =
      VDimension == 2 ? static_cast<double>(random.Integer(128, 192)) : static_cast<double>(random.Integer(64, 80));
    const double smallestSpacing = random.Uniform(0.8, 1.25);
    geometry.anisotropic = random.Chance(0.5);
    const unsigned int coarseAxis = static_cast<unsigned int>(random.Integer(0, VDimension - 1));
    const double       coarseFactor = VDimension == 2 ? 1.3 : 1.5;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      const bool coarse = geometry.anisotropic && axis == coarseAxis;
      geometry.spacing[axis] = smallestSpacing * (coarse ? coarseFactor : 1.0);
      geometry.size[axis] = static_cast<SizeValueType>(std::lround(coarse ? side / coarseFactor : side));
      geometry.origin[axis] = random.Uniform(-60.0, 60.0);
    }
    geometry.direction.SetIdentity();
    if (random.Chance(1.0 / 3.0))
    {
      geometry.rotationDegrees = random.Sign() * random.Uniform(10.0, 40.0);
      geometry.direction = RandomRotation(random, Radians(geometry.rotationDegrees));
    }
    return geometry;
  }

  /** 2D: the rotation by `angle`; 3D: the rotation by `angle` about a random axis (Rodrigues' formula). */
  static DirectionType
  RandomRotation(RandomSource & random, double angle)
  {
    DirectionType rotation;
    rotation.SetIdentity();
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    if constexpr (VDimension == 2)
    {
      rotation[0][0] = c;
      rotation[0][1] = -s;
      rotation[1][0] = s;
      rotation[1][1] = c;
    }
    else
    {
      const VectorType axis = RandomUnitVector(random);
      for (unsigned int row = 0; row < 3; ++row)
      {
        for (unsigned int column = 0; column < 3; ++column)
        {
          rotation[row][column] = (1.0 - c) * axis[row] * axis[column] + (row == column ? c : 0.0);
        }
      }
      rotation[0][1] -= s * axis[2];
      rotation[0][2] += s * axis[1];
      rotation[1][0] += s * axis[2];
      rotation[1][2] -= s * axis[0];
      rotation[2][0] -= s * axis[1];
      rotation[2][1] += s * axis[0];
    }
    return rotation;
  }

  /** A direction uniform on the sphere (circle), by rejection from the cube. */
  static VectorType
  RandomUnitVector(RandomSource & random)
  {
    while (true)
    {
      VectorType vector;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        vector[axis] = random.Uniform(-1.0, 1.0);
      }
      const double norm = vector.GetNorm();
      if (norm > 0.1 && norm <= 1.0)
      {
        return vector / norm;
      }
    }
  }

  /** The largest cube about the domain's centre that the (possibly rotated) domain contains, with the
   * coordinate axes shuffled and flipped at random as its design axes. */
  static Frame
  MakeFrame(RandomSource & random, const GeometryType & geometry)
  {
    Frame frame;
    frame.halfSide = std::numeric_limits<double>::infinity();
    double largestSpacing = 0.0;
    frame.voxel = std::numeric_limits<double>::infinity();
    for (unsigned int row = 0; row < VDimension; ++row)
    {
      frame.centre[row] = geometry.origin[row];
      for (unsigned int column = 0; column < VDimension; ++column)
      {
        frame.centre[row] += geometry.direction[row][column] * geometry.spacing[column] * 0.5 *
                             (static_cast<double>(geometry.size[column]) - 1.0);
      }
    }
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      // A cube offset v (|v_j| <= a) reaches sum_j |D[j][axis]| a along image axis `axis`.
      double spread = 0.0;
      for (unsigned int j = 0; j < VDimension; ++j)
      {
        spread += std::abs(geometry.direction[j][axis]);
      }
      const double halfLength = 0.5 * (static_cast<double>(geometry.size[axis]) - 1.0) * geometry.spacing[axis];
      frame.halfSide = std::min(frame.halfSide, halfLength / spread);
      largestSpacing = std::max(largestSpacing, geometry.spacing[axis]);
      frame.voxel = std::min(frame.voxel, geometry.spacing[axis]);
    }
    frame.margin = MarginInVoxels * largestSpacing;
    std::array<unsigned int, VDimension> order;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      order[axis] = axis;
    }
    for (unsigned int axis = VDimension - 1; axis > 0; --axis)
    {
      std::swap(order[axis], order[random.Integer(0, axis)]);
    }
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      frame.axes[axis].Fill(0.0);
      frame.axes[axis][order[axis]] = random.Sign();
    }
    return frame;
  }

  /** The physical point of design coordinates `local`. */
  static PointType
  Place(const Frame & frame, const PointType & local)
  {
    PointType point = frame.centre;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      point += frame.axes[axis] * local[axis];
    }
    return point;
  }

  /** Draws structures of the kind until one keeps its clearance and stays in the box; the later attempts
   * draw narrower tubes (the draw scales radii towards the smallest), and the last resort is a straight
   * tube of the smallest radius, which always fits. */
  static std::vector<TubeType>
  DrawStructure(RandomSource & random, const Frame & frame, KindEnum kind)
  {
    constexpr unsigned int attempts = 60;
    for (unsigned int attempt = 0; attempt < attempts; ++attempt)
    {
      const double          narrowing = 1.0 - static_cast<double>(attempt) / attempts;
      std::vector<TubeType> tubes;
      switch (kind)
      {
        case KindEnum::CurvedTube:
          tubes = DrawCurvedTube(random, frame, narrowing);
          break;
        case KindEnum::Spiral:
          tubes = DrawSpiral(random, frame, narrowing);
          break;
        case KindEnum::Comb:
          tubes = DrawComb(random, frame, narrowing);
          break;
        case KindEnum::Tree:
        default:
          tubes = DrawTree(random, frame, narrowing);
          break;
      }
      if (!tubes.empty() && InsideBox(tubes, frame) && MeetsClearance(tubes, 0.5 * frame.voxel))
      {
        return tubes;
      }
    }
    const double radius = SmallestRadiusInVoxels * frame.voxel;
    PointType    start;
    start.Fill(0.0);
    PointType end = start;
    start[0] = -(frame.halfSide - frame.margin - radius);
    end[0] = -start[0];
    return { TubeType{ { start, end }, radius, -1 } };
  }

  /** A radius drawn in [smallest, smallest + narrowing (largest - smallest)] voxels, physical. */
  static double
  DrawRadius(RandomSource & random,
             const Frame &  frame,
             double         narrowing,
             double         smallest = SmallestRadiusInVoxels,
             double         largest = LargestRadiusInVoxels)
  {
    return frame.voxel * random.Uniform(smallest, smallest + narrowing * (largest - smallest));
  }

  /** True when every tube, with its radius, lies in the design box less the margin. */
  static bool
  InsideBox(const std::vector<TubeType> & tubes, const Frame & frame)
  {
    for (const TubeType & tube : tubes)
    {
      const double reach = frame.halfSide - frame.margin - tube.radius;
      for (const PointType & point : tube.centreline)
      {
        for (unsigned int axis = 0; axis < VDimension; ++axis)
        {
          if (std::abs(point[axis]) > reach)
          {
            return false;
          }
        }
      }
    }
    return true;
  }

  /** A graph over design axis 0: each other coordinate a sum of 2-3 sinusoids of 0.3-2 periods over the
   * length, their amplitudes summing to at most the free half side. */
  static std::vector<TubeType>
  DrawCurvedTube(RandomSource & random, const Frame & frame, double narrowing)
  {
    TubeType tube;
    tube.radius = DrawRadius(random, frame, narrowing);
    const double reach = frame.halfSide - frame.margin - tube.radius;
    if (reach <= 0.0)
    {
      return {};
    }
    struct Wave
    {
      double amplitude, frequency, phase;
    };
    std::array<std::vector<Wave>, VDimension> waves;
    for (unsigned int axis = 1; axis < VDimension; ++axis)
    {
      const double budget = random.Uniform(0.25, 1.0) * reach;
      double       weights = 0.0;
      const auto   terms = random.Integer(2, 3);
      for (std::uint64_t term = 0; term < terms; ++term)
      {
        waves[axis].push_back(
          { random.Uniform(0.2, 1.0), random.Uniform(0.3, 2.0), random.Uniform(0.0, 2.0 * Math::pi) });
        weights += waves[axis].back().amplitude;
      }
      for (Wave & wave : waves[axis])
      {
        wave.amplitude *= budget / weights;
      }
    }
    const double step = 1.5 * frame.voxel;
    const auto   count = static_cast<unsigned int>(std::ceil(2.0 * reach / step));
    for (unsigned int i = 0; i <= count; ++i)
    {
      const double fraction = static_cast<double>(i) / count;
      PointType    point;
      point[0] = -reach + 2.0 * reach * fraction;
      for (unsigned int axis = 1; axis < VDimension; ++axis)
      {
        point[axis] = 0.0;
        for (const Wave & wave : waves[axis])
        {
          point[axis] += wave.amplitude * std::sin(2.0 * Math::pi * wave.frequency * fraction + wave.phase);
        }
      }
      tube.centreline.push_back(point);
    }
    return { tube };
  }

  /** 2D: an Archimedean spiral about the centre from its inner end; 3D: a helix about design axis 2 from
   * its lower end. The pitch keeps the turns a clearance apart, the inner radius keeps the bend gentle. */
  static std::vector<TubeType>
  DrawSpiral(RandomSource & random, const Frame & frame, double narrowing)
  {
    TubeType tube;
    tube.radius = DrawRadius(random, frame, narrowing);
    const double reach = frame.halfSide - frame.margin - tube.radius;
    const double clearance = Clearance(tube.radius, tube.radius);
    const double pitch = clearance * random.Uniform(1.05, 1.4);
    const double handedness = random.Sign();
    const double startAngle = random.Uniform(0.0, 2.0 * Math::pi);
    double       turns = random.Uniform(1.25, 2.5);
    double       innerRadius = 0.0;
    if constexpr (VDimension == 2)
    {
      innerRadius = clearance * random.Uniform(0.7, 1.1);
      turns = std::min(turns, (reach - innerRadius) / pitch);
    }
    else
    {
      innerRadius = random.Uniform(std::min(0.7 * clearance, reach), reach);
      turns = std::min(turns, 2.0 * reach / pitch);
    }
    if (turns < 0.75)
    {
      return {};
    }
    const double step = 1.5 * frame.voxel;
    double       angle = 0.0;
    const double lastAngle = 2.0 * Math::pi * turns;
    while (true)
    {
      const double fraction = angle / lastAngle;
      const double radius = VDimension == 2 ? innerRadius + pitch * angle / (2.0 * Math::pi) : innerRadius;
      PointType    point;
      point[0] = radius * std::cos(startAngle + handedness * angle);
      point[1] = radius * std::sin(startAngle + handedness * angle);
      if constexpr (VDimension == 3)
      {
        point[2] = -reach + fraction * pitch * turns;
      }
      tube.centreline.push_back(point);
      if (angle >= lastAngle)
      {
        break;
      }
      angle = std::min(lastAngle, angle + step / std::max(radius, step));
    }
    return { tube };
  }

  /** The direction `angle` away from `direction`, turned towards `across` (a unit vector orthogonal to it). */
  static VectorType
  Turn(const VectorType & direction, const VectorType & across, double angle)
  {
    return direction * std::cos(angle) + across * std::sin(angle);
  }

  /** 2D: a bar along design axis 0 near the low end of axis 1, and 3-6 teeth towards +axis 1, tilted by up
   * to 8 degrees; 3D: a bar along design axis 0 through the centre, its teeth turned about it by about 137
   * degrees from one to the next (a bottle brush), so the bar needs less room per tooth. Teeth are evenly
   * spread with some jitter, of random lengths; the seed end of the bar keeps a clearance free of teeth. */
  static std::vector<TubeType>
  DrawComb(RandomSource & random, const Frame & frame, double narrowing)
  {
    const double barRadius = DrawRadius(random, frame, narrowing, 2.0);
    const double toothRadius = DrawRadius(random, frame, narrowing, SmallestRadiusInVoxels, 3.0);
    const double reach = frame.halfSide - frame.margin;
    TubeType     bar{ { PointType{}, PointType{} }, barRadius, -1 };
    bar.centreline[0].Fill(0.0);
    bar.centreline[0][0] = -(reach - barRadius);
    if constexpr (VDimension == 2)
    {
      bar.centreline[0][1] = -(reach - barRadius);
    }
    bar.centreline[1] = bar.centreline[0];
    bar.centreline[1][0] = reach - barRadius;
    const double toothClearance = Clearance(toothRadius, toothRadius);
    const double spacingOfTeeth =
      VDimension == 2 ? 1.1 * toothClearance : std::max(2.0 * toothRadius + 2.0 * frame.voxel, 0.5 * toothClearance);
    const double firstTooth = bar.centreline[0][0] + Clearance(barRadius, toothRadius);
    const double lastTooth = bar.centreline[1][0] - toothRadius;
    // With jitter in [0.4, 0.6] of a slot, neighbouring roots are at least 0.8 slot apart.
    const double fitting = std::floor(0.8 * (lastTooth - firstTooth) / spacingOfTeeth);
    const auto   teeth =
      std::min<std::uint64_t>(random.Integer(3, 6), static_cast<std::uint64_t>(std::max(0.0, fitting)));
    if (teeth < 3)
    {
      return {};
    }
    std::vector<TubeType> tubes{ bar };
    const double          slot = (lastTooth - firstTooth) / static_cast<double>(teeth);
    double                aroundBar = random.Uniform(0.0, 2.0 * Math::pi);
    for (std::uint64_t tooth = 0; tooth < teeth; ++tooth)
    {
      PointType root = bar.centreline[0];
      root[0] = firstTooth + slot * (static_cast<double>(tooth) + random.Uniform(0.4, 0.6));
      VectorType direction;
      direction.Fill(0.0);
      double room = 2.0 * reach - 2.0 * barRadius - toothRadius;
      if constexpr (VDimension == 2)
      {
        direction[1] = 1.0;
        VectorType along;
        along.Fill(0.0);
        along[0] = 1.0;
        direction = Turn(direction, along, Radians(random.Uniform(-8.0, 8.0)));
      }
      else
      {
        aroundBar += Radians(random.Uniform(117.0, 157.0));
        direction[1] = std::cos(aroundBar);
        direction[2] = std::sin(aroundBar);
        room = (reach - toothRadius) / std::max(std::abs(direction[1]), std::abs(direction[2]));
      }
      const double length = random.Uniform(0.35, 1.0) * room;
      tubes.push_back(TubeType{ { root, root + direction * length }, toothRadius, 0 });
    }
    return tubes;
  }

  /** A unit vector orthogonal to the unit vector `direction`: 2D its left normal; 3D at a random angle about it. */
  static VectorType
  RandomOrthogonal(RandomSource & random, const VectorType & direction)
  {
    VectorType across;
    if constexpr (VDimension == 2)
    {
      across[0] = -direction[1];
      across[1] = direction[0];
      (void)random;
    }
    else
    {
      do
      {
        across = RandomUnitVector(random);
        across -= direction * (across * direction);
      } while (across.GetNorm() < 0.1);
      across.Normalize();
    }
    return across;
  }

  /** A trunk up design axis 1 from near the low end, then 2 or 3 generations of two children each, turned
   * 25-45 degrees to either side (3D: in a random plane through the parent), each 0.6-0.85 (3D 0.7-0.9) as long and
   * 0.7-0.85 as wide as its parent, never narrower than the smallest radius. */
  static std::vector<TubeType>
  DrawTree(RandomSource & random, const Frame & frame, double narrowing)
  {
    const double reach = frame.halfSide - frame.margin;
    const double trunkRadius = DrawRadius(random, frame, narrowing, 2.5);
    const auto   generations = random.Integer(2, 3);
    TubeType     trunk;
    trunk.radius = trunkRadius;
    PointType foot;
    foot.Fill(0.0);
    foot[1] = -(reach - trunkRadius);
    VectorType up;
    up.Fill(0.0);
    up[1] = 1.0;
    // 3D trees spread in depth too, so they can be taller for the same box.
    const double trunkLength = (VDimension == 2 ? random.Uniform(0.18, 0.3) : random.Uniform(0.28, 0.4)) * 2.0 * reach;
    trunk.centreline = { foot, foot + up * trunkLength };
    std::vector<TubeType> tubes{ trunk };
    std::vector<int>      parents{ 0 };
    std::vector<double>   lengths{ trunkLength };
    for (std::uint64_t generation = 0; generation < generations; ++generation)
    {
      std::vector<int>    children;
      std::vector<double> childLengths;
      for (size_t p = 0; p < parents.size(); ++p)
      {
        const TubeType &  parent = tubes[parents[p]];
        const PointType & fork = parent.centreline.back();
        VectorType        direction = fork - parent.centreline.front();
        direction.Normalize();
        const VectorType across = RandomOrthogonal(random, direction);
        for (const double side : { 1.0, -1.0 })
        {
          const double length = lengths[p] * random.Uniform(0.6, 0.85);
          const double radius =
            std::max(SmallestRadiusInVoxels * frame.voxel, parent.radius * random.Uniform(0.7, 0.85));
          const VectorType heading = Turn(direction, across * side, Radians(random.Uniform(25.0, 45.0)));
          tubes.push_back(TubeType{ { fork, fork + heading * length }, radius, parents[p] });
          children.push_back(static_cast<int>(tubes.size()) - 1);
          childLengths.push_back(length);
        }
      }
      parents = children;
      lengths = childLengths;
    }
    return tubes;
  }

  /** The centrelines sampled every `step` at most; a tube's first sample links to the nearest sample of
   * its parent, so the links form a tree over the whole structure. */
  static Samples
  SampleTubes(const std::vector<TubeType> & tubes, double step)
  {
    Samples                samples;
    std::vector<long long> firstOfTube;
    for (const TubeType & tube : tubes)
    {
      firstOfTube.push_back(static_cast<long long>(samples.position.size()));
      int link = -1;
      if (tube.parent >= 0)
      {
        link = NearestSample(
          samples, firstOfTube[tube.parent], LastSampleOf(samples, firstOfTube, tube.parent), tube.centreline.front());
      }
      samples.position.push_back(tube.centreline.front());
      samples.radius.push_back(tube.radius);
      samples.link.push_back(link);
      for (size_t vertex = 1; vertex < tube.centreline.size(); ++vertex)
      {
        const PointType & from = tube.centreline[vertex - 1];
        const VectorType  segment = tube.centreline[vertex] - from;
        const auto        pieces = static_cast<unsigned int>(std::max(1.0, std::ceil(segment.GetNorm() / step)));
        for (unsigned int piece = 1; piece <= pieces; ++piece)
        {
          samples.position.push_back(from + segment * (static_cast<double>(piece) / pieces));
          samples.radius.push_back(tube.radius);
          samples.link.push_back(static_cast<int>(samples.position.size()) - 2);
        }
      }
    }
    return samples;
  }

  /** One past the last sample of tube `tube` (its parents come before it, so it is complete). */
  static long long
  LastSampleOf(const Samples & samples, const std::vector<long long> & firstOfTube, int tube)
  {
    return static_cast<size_t>(tube) + 1 < firstOfTube.size() ? firstOfTube[tube + 1]
                                                              : static_cast<long long>(samples.position.size());
  }

  static int
  NearestSample(const Samples & samples, long long first, long long last, const PointType & point)
  {
    int    nearest = static_cast<int>(first);
    double best = std::numeric_limits<double>::infinity();
    for (long long i = first; i < last; ++i)
    {
      const double distance = samples.position[i].SquaredEuclideanDistanceTo(point);
      if (distance < best)
      {
        best = distance;
        nearest = static_cast<int>(i);
      }
    }
    return nearest;
  }

  /** The neighbours of every sample in the tree of links. */
  static std::vector<std::vector<int>>
  Neighbours(const Samples & samples)
  {
    std::vector<std::vector<int>> neighbours(samples.position.size());
    for (size_t i = 0; i < samples.position.size(); ++i)
    {
      if (samples.link[i] >= 0)
      {
        neighbours[i].push_back(samples.link[i]);
        neighbours[samples.link[i]].push_back(static_cast<int>(i));
      }
    }
    return neighbours;
  }

  /** Distances from sample `from` to every sample along the tree of links (a walk over the tree). */
  static std::vector<double>
  DistancesAlongStructure(const Samples & samples, const std::vector<std::vector<int>> & neighbours, size_t from)
  {
    const size_t        count = samples.position.size();
    std::vector<double> distance(count, std::numeric_limits<double>::infinity());
    std::vector<int>    pending{ static_cast<int>(from) };
    distance[from] = 0.0;
    while (!pending.empty())
    {
      const int current = pending.back();
      pending.pop_back();
      for (const int next : neighbours[current])
      {
        if (distance[next] == std::numeric_limits<double>::infinity())
        {
          distance[next] = distance[current] + samples.position[current].EuclideanDistanceTo(samples.position[next]);
          pending.push_back(next);
        }
      }
    }
    return distance;
  }

  /** The point at arc length `distance` along the polyline, or at a quarter of its length if that is less. */
  static PointType
  PointAlong(const PolylineType & polyline, double distance)
  {
    double length = 0.0;
    for (size_t vertex = 1; vertex < polyline.size(); ++vertex)
    {
      length += polyline[vertex].EuclideanDistanceTo(polyline[vertex - 1]);
    }
    double remaining = std::min(distance, 0.25 * length);
    for (size_t vertex = 1; vertex < polyline.size(); ++vertex)
    {
      const double segment = polyline[vertex].EuclideanDistanceTo(polyline[vertex - 1]);
      if (segment >= remaining && segment > 0.0)
      {
        return polyline[vertex - 1] + (polyline[vertex] - polyline[vertex - 1]) * (remaining / segment);
      }
      remaining -= segment;
    }
    return polyline.back();
  }

  /** Fills the shape, the seed and the measures of a case whose tubes are placed. */
  static void
  Describe(CaseDescription & description, double voxel)
  {
    description.shape = ShapeType::New();
    double smallest = std::numeric_limits<double>::infinity();
    double largest = 0.0;
    for (const TubeType & tube : description.tubes)
    {
      const ShapePointer piece = ShapeType::Tube(tube.centreline, tube.radius);
      description.shape = ShapeType::Union(description.shape, piece);
      smallest = std::min(smallest, tube.radius);
      largest = std::max(largest, tube.radius);
      for (size_t vertex = 1; vertex < tube.centreline.size(); ++vertex)
      {
        description.centrelineLength += tube.centreline[vertex].EuclideanDistanceTo(tube.centreline[vertex - 1]);
      }
    }
    const TubeType & first = description.tubes.front();
    description.seedPoint = PointAlong(first.centreline, SeedInsetInRadii * first.radius);
    description.seedTubeRadius = first.radius;
    description.seedRadius = 0.5 * first.radius;
    description.smallestWidthInVoxels = 2.0 * smallest / voxel;
    description.largestWidthInVoxels = 2.0 * largest / voxel;
    description.name =
      "Thin" + std::to_string(VDimension) + "D_" + std::to_string(description.seed) + "_" + KindName(description.kind);
  }
};

} // end namespace itk

#endif // itkPhantomThinStructureFamily_h
