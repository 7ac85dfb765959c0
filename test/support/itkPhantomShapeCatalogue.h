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
#ifndef itkPhantomShapeCatalogue_h
#define itkPhantomShapeCatalogue_h

#include "itkPhantomShape.h"
#include "itkMath.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace itk
{

/** \class PhantomShapeCatalogue
 * \brief The named phantoms that the TSurfaces tests and benchmarks share, with their true topology.
 *
 * Each phantom is designed in the unit square (cube) and placed in a physical box given by its origin
 * (lowest corner) and extent. The scale is the smallest extent, so disks stay disks in a box that is not
 * square, and the design is centred along the longer axes. Every design keeps more than
 * MinimumMarginFraction of the unit box free on every side, and its thinnest part is at least
 * MinimumThicknessFraction thick, so the placed shape keeps at least those fractions of the extent of
 * every axis.
 *
 * 2D: Blobs, Annulus, SpiralTube, ShapeWithHoles, NarrowProtrusions.
 * 3D: Sphere, Blobs, Torus, LinkedRings, BranchingTubes.
 * A builder of the other dimension throws.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class PhantomShapeCatalogue
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PhantomShapeCatalogue);
  PhantomShapeCatalogue() = delete;

  using ShapeType = PhantomShape<VDimension>;
  using ShapePointer = typename ShapeType::Pointer;
  using PointType = typename ShapeType::PointType;
  using VectorType = typename ShapeType::VectorType;

  /** A phantom and its true topology. */
  struct PhantomDescription
  {
    std::string  name{};
    ShapePointer shape{};
    /** Number of connected components. */
    unsigned int components{ 0 };
    /** 2D: number of holes; 3D: total genus (sum over components). */
    unsigned int holes{ 0 };
  };

  /** Free border kept on every side, as a fraction of the extent of that axis. */
  static constexpr double MinimumMarginFraction = 0.08;
  /** Smallest thickness of any part, as a fraction of the smallest extent. */
  static constexpr double MinimumThicknessFraction = 0.04;

  /** The names of the phantoms of this dimension, in a fixed order. */
  static std::vector<std::string>
  Names();

  /** The phantom called `name`, placed in the box [origin, origin + extent]. Throws on an unknown name
   * (the message lists the known ones) and on an extent that is not positive on every axis. */
  static PhantomDescription
  ByName(const std::string & name, const PointType & origin, const VectorType & extent);

  /** 2D: two overlapping disks and a separate one (2 components, 0 holes).
   *  3D: two overlapping spheres and a separate one (2 components, genus 0). */
  static PhantomDescription
  Blobs(const PointType & origin, const VectorType & extent);

  /** 2D: a ring between two concentric circles (1 component, 1 hole). */
  static PhantomDescription
  Annulus(const PointType & origin, const VectorType & extent);

  /** 2D: a tube along an Archimedean spiral of 1.5 turns (1 component, 0 holes). */
  static PhantomDescription
  SpiralTube(const PointType & origin, const VectorType & extent);

  /** 2D: a disk with three round holes (1 component, 3 holes). */
  static PhantomDescription
  ShapeWithHoles(const PointType & origin, const VectorType & extent);

  /** 2D: a disk with four thin rectangular fingers, 4% of the extent wide (1 component, 0 holes). */
  static PhantomDescription
  NarrowProtrusions(const PointType & origin, const VectorType & extent);

  /** 3D: one sphere (1 component, genus 0). */
  static PhantomDescription
  Sphere(const PointType & origin, const VectorType & extent);

  /** 3D: a torus with a slightly tilted axis (1 component, genus 1). */
  static PhantomDescription
  Torus(const PointType & origin, const VectorType & extent);

  /** 3D: two interlocking tori that do not touch (2 components, genus 1 each). */
  static PhantomDescription
  LinkedRings(const PointType & origin, const VectorType & extent);

  /** 3D: a Y-shaped tree of a thick trunk and two thinner bent branches (1 component, genus 0). */
  static PhantomDescription
  BranchingTubes(const PointType & origin, const VectorType & extent);

private:
  using BuilderType = PhantomDescription (*)(const PointType &, const VectorType &);

  /** The builders of this dimension, by name. */
  static std::vector<std::pair<std::string, BuilderType>>
  Builders();

  /** Maps the unit design box into the physical box: x = origin + offset + scale * u. */
  struct Frame
  {
    PointType  origin{};
    VectorType offset{};
    double     scale{ 0.0 };
  };

  static Frame
  MakeFrame(const PointType & origin, const VectorType & extent);

  /** A physical point from its coordinates in the unit design box. */
  static PointType
  Place(const Frame & frame, std::initializer_list<double> unitCoordinates);
  static PointType
  Place(const Frame & frame, const double * unitCoordinates, size_t count);

  /** A direction, which the uniform scaling of the frame leaves unchanged. */
  static VectorType
  Direction(std::initializer_list<double> components);

  static double
  Scale(const Frame & frame, double unitLength)
  {
    return frame.scale * unitLength;
  }

  static ShapePointer
  UnitBall(const Frame & frame, std::initializer_list<double> unitCenter, double unitRadius);

  static ShapePointer
  UnitBox(const Frame & frame, std::initializer_list<double> unitMin, std::initializer_list<double> unitMax);

  static ShapePointer
  UnitTube(const Frame & frame, const std::vector<std::vector<double>> & unitPolyline, double unitRadius);

  static void
  RequireDimension(unsigned int dimension, const char * phantomName);

  static PhantomDescription
  Describe(const char * name, ShapePointer shape, unsigned int components, unsigned int holes);

  static PhantomDescription
  Blobs2D(const Frame & frame);

  static PhantomDescription
  Blobs3D(const Frame & frame);
};


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Builders() -> std::vector<std::pair<std::string, BuilderType>>
{
  if (VDimension == 2)
  {
    return { { "Blobs", &Blobs },
             { "Annulus", &Annulus },
             { "SpiralTube", &SpiralTube },
             { "ShapeWithHoles", &ShapeWithHoles },
             { "NarrowProtrusions", &NarrowProtrusions } };
  }
  if (VDimension == 3)
  {
    return { { "Sphere", &Sphere },
             { "Blobs", &Blobs },
             { "Torus", &Torus },
             { "LinkedRings", &LinkedRings },
             { "BranchingTubes", &BranchingTubes } };
  }
  return {};
}


template <unsigned int VDimension>
std::vector<std::string>
PhantomShapeCatalogue<VDimension>::Names()
{
  std::vector<std::string> names;
  for (const auto & builder : Builders())
  {
    names.push_back(builder.first);
  }
  return names;
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::ByName(const std::string & name, const PointType & origin, const VectorType & extent)
  -> PhantomDescription
{
  for (const auto & builder : Builders())
  {
    if (builder.first == name)
    {
      return builder.second(origin, extent);
    }
  }
  std::ostringstream known;
  for (const std::string & knownName : Names())
  {
    known << ' ' << knownName;
  }
  itkGenericExceptionMacro(<< "PhantomShapeCatalogue<" << VDimension << ">: unknown phantom \"" << name
                           << "\"; the known ones are:" << known.str());
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Blobs(const PointType & origin, const VectorType & extent) -> PhantomDescription
{
  const Frame frame = MakeFrame(origin, extent);
  if (VDimension == 2)
  {
    return Blobs2D(frame);
  }
  RequireDimension(3, "Blobs");
  return Blobs3D(frame);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Blobs2D(const Frame & frame) -> PhantomDescription
{
  // The first two disks overlap over a wide chord (about 0.24), so they merge without a thin neck; the
  // third keeps a gap of 0.06 from the second.
  const ShapePointer left = UnitBall(frame, { 0.30, 0.35 }, 0.17);
  const ShapePointer middle = UnitBall(frame, { 0.50, 0.40 }, 0.15);
  const ShapePointer apart = UnitBall(frame, { 0.68, 0.70 }, 0.14);
  const ShapePointer pair = ShapeType::Union(left, middle);
  return Describe("Blobs", ShapeType::Union(pair, apart), 2, 0);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Blobs3D(const Frame & frame) -> PhantomDescription
{
  // As in 2D: an overlapping pair and a sphere about 0.08 away from it.
  const ShapePointer left = UnitBall(frame, { 0.32, 0.40, 0.45 }, 0.17);
  const ShapePointer middle = UnitBall(frame, { 0.50, 0.45, 0.50 }, 0.15);
  const ShapePointer apart = UnitBall(frame, { 0.70, 0.70, 0.66 }, 0.13);
  const ShapePointer pair = ShapeType::Union(left, middle);
  return Describe("Blobs", ShapeType::Union(pair, apart), 2, 0);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Annulus(const PointType & origin, const VectorType & extent) -> PhantomDescription
{
  RequireDimension(2, "Annulus");
  const Frame        frame = MakeFrame(origin, extent);
  const ShapePointer outer = UnitBall(frame, { 0.5, 0.5 }, 0.35);
  const ShapePointer inner = UnitBall(frame, { 0.5, 0.5 }, 0.20);
  return Describe("Annulus", ShapeType::Difference(outer, inner), 1, 1);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::SpiralTube(const PointType & origin, const VectorType & extent) -> PhantomDescription
{
  RequireDimension(2, "SpiralTube");
  const Frame frame = MakeFrame(origin, extent);
  // r(theta) = 0.06 + b theta over 1.5 turns ends at r = 0.36; successive turns are 2 pi b = 0.2 apart,
  // which leaves 0.14 between the walls of a tube of radius 0.03.
  constexpr double                 startRadius = 0.06;
  constexpr double                 endRadius = 0.36;
  constexpr double                 turns = 1.5;
  constexpr unsigned               segments = 180;
  const double                     endAngle = 2.0 * Math::pi * turns;
  const double                     growthPerRadian = (endRadius - startRadius) / endAngle;
  std::vector<std::vector<double>> polyline;
  for (unsigned int step = 0; step <= segments; ++step)
  {
    const double angle = endAngle * static_cast<double>(step) / static_cast<double>(segments);
    const double radius = startRadius + growthPerRadian * angle;
    polyline.push_back({ 0.5 + radius * std::cos(angle), 0.5 + radius * std::sin(angle) });
  }
  return Describe("SpiralTube", UnitTube(frame, polyline, 0.03), 1, 0);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::ShapeWithHoles(const PointType & origin, const VectorType & extent)
  -> PhantomDescription
{
  RequireDimension(2, "ShapeWithHoles");
  const Frame  frame = MakeFrame(origin, extent);
  ShapePointer shape = UnitBall(frame, { 0.5, 0.5 }, 0.36);
  // Three holes of radius 0.07 on a circle of radius 0.18: at least 0.11 of material around each.
  constexpr double holeCircleRadius = 0.18;
  for (unsigned int hole = 0; hole < 3; ++hole)
  {
    const double       angle = 0.5 * Math::pi + 2.0 * Math::pi * static_cast<double>(hole) / 3.0;
    const ShapePointer removed =
      UnitBall(frame, { 0.5 + holeCircleRadius * std::cos(angle), 0.5 + holeCircleRadius * std::sin(angle) }, 0.07);
    shape = ShapeType::Difference(shape, removed);
  }
  return Describe("ShapeWithHoles", shape, 1, 3);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::NarrowProtrusions(const PointType & origin, const VectorType & extent)
  -> PhantomDescription
{
  RequireDimension(2, "NarrowProtrusions");
  const Frame  frame = MakeFrame(origin, extent);
  ShapePointer shape = UnitBall(frame, { 0.5, 0.5 }, 0.20);
  // Fingers from the centre out to 0.1 from the border, along +x, -x, +y, -y.
  constexpr double   halfWidth = 0.5 * MinimumThicknessFraction;
  constexpr double   reach = 0.40;
  const ShapePointer fingers[] = { UnitBox(frame, { 0.5, 0.5 - halfWidth }, { 0.5 + reach, 0.5 + halfWidth }),
                                   UnitBox(frame, { 0.5 - reach, 0.5 - halfWidth }, { 0.5, 0.5 + halfWidth }),
                                   UnitBox(frame, { 0.5 - halfWidth, 0.5 }, { 0.5 + halfWidth, 0.5 + reach }),
                                   UnitBox(frame, { 0.5 - halfWidth, 0.5 - reach }, { 0.5 + halfWidth, 0.5 }) };
  for (const ShapePointer & finger : fingers)
  {
    shape = ShapeType::Union(shape, finger);
  }
  return Describe("NarrowProtrusions", shape, 1, 0);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Sphere(const PointType & origin, const VectorType & extent) -> PhantomDescription
{
  RequireDimension(3, "Sphere");
  const Frame frame = MakeFrame(origin, extent);
  return Describe("Sphere", UnitBall(frame, { 0.5, 0.5, 0.5 }, 0.30), 1, 0);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Torus(const PointType & origin, const VectorType & extent) -> PhantomDescription
{
  RequireDimension(3, "Torus");
  const Frame frame = MakeFrame(origin, extent);
  // Tilted so that no grid axis is special; whatever the tilt, the torus stays within R + r = 0.35 of
  // its centre along every axis.
  const VectorType   axis = Direction({ 0.25, -0.15, 1.0 });
  const ShapePointer torus =
    ShapeType::Torus(Place(frame, { 0.5, 0.5, 0.5 }), Scale(frame, 0.25), Scale(frame, 0.10), axis);
  return Describe("Torus", torus, 1, 1);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::LinkedRings(const PointType & origin, const VectorType & extent)
  -> PhantomDescription
{
  RequireDimension(3, "LinkedRings");
  const Frame frame = MakeFrame(origin, extent);
  // A Hopf link: ring A lies in the xy-plane, ring B in the xz-plane through A's hole, its centre on A's
  // core circle. The two core circles are then exactly R apart at their closest, leaving R - 2r = 0.08
  // between the tubes. The whole link spans 3R + 2r = 0.72 along x.
  constexpr double   majorRadius = 0.20;
  constexpr double   minorRadius = 0.06;
  const VectorType   axisA = Direction({ 0.0, 0.0, 1.0 });
  const VectorType   axisB = Direction({ 0.0, 1.0, 0.0 });
  const ShapePointer ringA =
    ShapeType::Torus(Place(frame, { 0.40, 0.5, 0.5 }), Scale(frame, majorRadius), Scale(frame, minorRadius), axisA);
  const ShapePointer ringB = ShapeType::Torus(
    Place(frame, { 0.40 + majorRadius, 0.5, 0.5 }), Scale(frame, majorRadius), Scale(frame, minorRadius), axisB);
  return Describe("LinkedRings", ShapeType::Union(ringA, ringB), 2, 2);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::BranchingTubes(const PointType & origin, const VectorType & extent)
  -> PhantomDescription
{
  RequireDimension(3, "BranchingTubes");
  const Frame frame = MakeFrame(origin, extent);
  // A trunk of radius 0.05 splits at the junction into two bent branches of radius 0.03 (6% thick) that
  // diverge in x and y, so they never touch again.
  const std::vector<double> junction{ 0.50, 0.50, 0.48 };
  const ShapePointer        trunk = UnitTube(frame, { { 0.50, 0.50, 0.20 }, junction }, 0.05);
  const ShapePointer        left = UnitTube(frame, { junction, { 0.36, 0.45, 0.64 }, { 0.26, 0.38, 0.80 } }, 0.03);
  const ShapePointer        right = UnitTube(frame, { junction, { 0.64, 0.55, 0.64 }, { 0.74, 0.62, 0.80 } }, 0.03);
  const ShapePointer        branches = ShapeType::Union(left, right);
  return Describe("BranchingTubes", ShapeType::Union(trunk, branches), 1, 0);
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::MakeFrame(const PointType & origin, const VectorType & extent) -> Frame
{
  Frame frame;
  frame.origin = origin;
  frame.scale = extent[0];
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (!(extent[axis] > 0.0))
    {
      itkGenericExceptionMacro(<< "PhantomShapeCatalogue: the extent must be positive on every axis, got " << extent);
    }
    frame.scale = std::min(frame.scale, extent[axis]);
  }
  // Centring along the longer axes keeps the margin fraction: (e - s) / 2 + m s >= m e for m <= 1/2.
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    frame.offset[axis] = 0.5 * (extent[axis] - frame.scale);
  }
  return frame;
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Place(const Frame & frame, std::initializer_list<double> unitCoordinates)
  -> PointType
{
  return Place(frame, unitCoordinates.begin(), unitCoordinates.size());
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Place(const Frame & frame, const double * unitCoordinates, size_t count) -> PointType
{
  // The designs are written per dimension; a wrong count is a bug in this file, not a user error.
  if (count != VDimension)
  {
    itkGenericExceptionMacro(<< "PhantomShapeCatalogue: a design point has " << count << " coordinates in dimension "
                             << VDimension);
  }
  PointType point;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    point[axis] = frame.origin[axis] + frame.offset[axis] + frame.scale * unitCoordinates[axis];
  }
  return point;
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Direction(std::initializer_list<double> components) -> VectorType
{
  Frame unitFrame;
  unitFrame.scale = 1.0;
  return Place(unitFrame, components).GetVectorFromOrigin();
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::UnitBall(const Frame &                 frame,
                                            std::initializer_list<double> unitCenter,
                                            double                        unitRadius) -> ShapePointer
{
  return ShapeType::Ball(Place(frame, unitCenter), Scale(frame, unitRadius));
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::UnitBox(const Frame &                 frame,
                                           std::initializer_list<double> unitMin,
                                           std::initializer_list<double> unitMax) -> ShapePointer
{
  return ShapeType::Box(Place(frame, unitMin), Place(frame, unitMax));
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::UnitTube(const Frame &                            frame,
                                            const std::vector<std::vector<double>> & unitPolyline,
                                            double                                   unitRadius) -> ShapePointer
{
  typename ShapeType::PolylineType polyline;
  for (const std::vector<double> & unitPoint : unitPolyline)
  {
    polyline.push_back(Place(frame, unitPoint.data(), unitPoint.size()));
  }
  return ShapeType::Tube(polyline, Scale(frame, unitRadius));
}


template <unsigned int VDimension>
void
PhantomShapeCatalogue<VDimension>::RequireDimension(unsigned int dimension, const char * phantomName)
{
  if (VDimension != dimension)
  {
    itkGenericExceptionMacro(<< "PhantomShapeCatalogue: the phantom \"" << phantomName << "\" is " << dimension
                             << "D, the catalogue is " << VDimension << "D");
  }
}


template <unsigned int VDimension>
auto
PhantomShapeCatalogue<VDimension>::Describe(const char * name,
                                            ShapePointer shape,
                                            unsigned int components,
                                            unsigned int holes) -> PhantomDescription
{
  PhantomDescription description;
  description.name = name;
  description.shape = std::move(shape);
  description.components = components;
  description.holes = holes;
  return description;
}

} // end namespace itk

#endif // itkPhantomShapeCatalogue_h
