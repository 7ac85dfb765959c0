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
#ifndef itkPhantomShape_h
#define itkPhantomShape_h

#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkPoint.h"
#include "itkVector.h"
#include "itkTSurfacesCompatibility.h"

#include <cstdint>
#include <vector>

namespace itk
{

/** \class PhantomShape
 * \brief An implicit shape with exact ground truth, built as a small CSG tree, for synthetic phantoms.
 *
 * A shape is a function \f$ f : \mathbb{R}^D \to \mathbb{R} \f$ evaluated in physical coordinates:
 * negative inside, positive outside, zero on the surface.
 *
 * - Primitives (ball, axis-aligned box, torus, tube along a polyline) return the exact Euclidean
 *   signed distance to their surface.
 * - Union, intersection and difference return min(a, b), max(a, b) and max(a, -b). The result is no
 *   longer an exact distance everywhere, but it keeps the right sign and stays 1-Lipschitz, so
 *   |f(x)| never exceeds the true distance from x to the surface. ExactMeasure() relies on this.
 * - Translated(shape, offset) moves a shape rigidly and keeps exactness.
 *
 * Shapes are immutable once built: the static factories are the way to make them. A shape made with
 * New() is the empty set (f = +infinity everywhere), which is the neutral element of Union().
 *
 * ExactMeasure() (area in 2D, volume in 3D) and ExactBoundaryMeasure() (perimeter in 2D, surface
 * area in 3D) return the exact values where they follow from the tree without integration, NaN
 * otherwise. They are known for balls, boxes, tori, single-segment tubes, translations of those,
 * and for Union / Intersection / Difference where one child is a ball lying wholly inside or wholly
 * outside the other child (an annulus, a disk with round holes, separated disks).
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT PhantomShape : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PhantomShape);

  /** Standard class type aliases. */
  using Self = PhantomShape;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  /** Method for creation through the object factory: the empty shape. */
  itkNewMacro(Self);

  /** Run-time type information. */
  itkTSurfacesTypeMacro(PhantomShape, Object);

  static constexpr unsigned int Dimension = VDimension;

  using PointType = Point<double, VDimension>;
  using VectorType = Vector<double, VDimension>;
  using PolylineType = std::vector<PointType>;

  /** The node type of the CSG tree. */
  enum class KindEnum : std::uint8_t
  {
    Empty,
    Ball,
    Box,
    Torus,
    Tube,
    Union,
    Intersection,
    Difference,
    Translated
  };

  /** A ball (a disk in 2D). Throws if radius <= 0. */
  static Pointer
  Ball(const PointType & center, double radius);

  /** The axis-aligned box [minCorner, maxCorner]. Throws unless minCorner < maxCorner on every axis. */
  static Pointer
  Box(const PointType & minCorner, const PointType & maxCorner);

  /** A torus (3D only) around `axis` through `center`: the points at distance minorRadius from the circle
   * of radius majorRadius. The axis is normalised here, so any non-zero direction works. Throws in 2D,
   * for a zero axis, for a non-positive radius, and unless minorRadius < majorRadius (a torus without
   * its hole would not have genus 1). */
  static Pointer
  Torus(const PointType & center, double majorRadius, double minorRadius, const VectorType & axis);

  /** The points within `radius` of a polyline (a union of capsules). A single point gives a ball.
   * Throws for an empty polyline or radius <= 0. */
  static Pointer
  Tube(const PolylineType & polyline, double radius);

  /** Boolean combinations. Throw if a child is null. */
  static Pointer
  Union(const Self * first, const Self * second);
  static Pointer
  Intersection(const Self * first, const Self * second);
  static Pointer
  Difference(const Self * kept, const Self * removed);

  /** The shape moved by `offset`. Throws if the shape is null. */
  static Pointer
  Translated(const Self * shape, const VectorType & offset);

  /** Negative inside, positive outside, zero on the surface (see the class description for exactness). */
  double
  Evaluate(const PointType & point) const;

  /** True where Evaluate() < 0: points on the surface are outside. */
  bool
  IsInside(const PointType & point) const
  {
    return this->Evaluate(point) < 0.0;
  }

  /** Exact area (2D) or volume (3D) when known from the tree, NaN otherwise. */
  double
  ExactMeasure() const;

  /** Exact perimeter (2D) or surface area (3D) when known from the tree, NaN otherwise. */
  double
  ExactBoundaryMeasure() const;

  /** The node type of this shape. */
  KindEnum
  GetKind() const
  {
    return m_Kind;
  }

  /** A readable name of a node type, for printing. */
  static const char *
  KindName(KindEnum kind);

protected:
  PhantomShape() = default;
  ~PhantomShape() override = default;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  static Pointer
  MakeCombination(KindEnum kind, const Self * first, const Self * second, const char * operationName);

  double
  EvaluateBall(const PointType & point) const;
  double
  EvaluateBox(const PointType & point) const;
  double
  EvaluateTorus(const PointType & point) const;
  double
  EvaluateTube(const PointType & point) const;

  static double
  DistanceToSegment(const PointType & point, const PointType & start, const PointType & end);

  /** Measure of a `dimension`-ball of the given radius, and of its boundary sphere. */
  static double
  BallMeasure(unsigned int dimension, double radius);
  static double
  SphereMeasure(unsigned int dimension, double radius);

  /** Fills center and radius and returns true when this shape is a ball, possibly translated. */
  bool
  GetAsBall(PointType & center, double & radius) const;

  /** How a ball lies relative to a shape; `Unknown` when the Lipschitz bound cannot decide. */
  enum class BallPlacementEnum : std::uint8_t
  {
    Inside,
    Outside,
    Unknown
  };
  BallPlacementEnum
  PlaceBall(const PointType & center, double radius) const;

  /** Which measure to compute: of the shape itself (area / volume) or of its boundary. */
  enum class MeasureEnum : std::uint8_t
  {
    Interior,
    Boundary
  };
  double
  Measure(MeasureEnum which) const;
  double
  PrimitiveMeasure(MeasureEnum which) const;
  double
  TubeMeasure(MeasureEnum which) const;
  static double
  UnionMeasure(const Self & first, const Self & second, MeasureEnum which);
  static double
  IntersectionMeasure(const Self & first, const Self & second, MeasureEnum which);
  static double
  DifferenceMeasure(const Self & kept, const Self & removed, MeasureEnum which);

  /** Measure of the unit ball of `dimension` dimensions (2 for a segment, pi for a disk, ...). */
  static double
  UnitBallMeasure(unsigned int dimension);

  KindEnum     m_Kind{ KindEnum::Empty };
  PointType    m_Center{};
  double       m_Radius{ 0.0 };
  PointType    m_MinCorner{};
  PointType    m_MaxCorner{};
  double       m_MajorRadius{ 0.0 };
  double       m_MinorRadius{ 0.0 };
  VectorType   m_Axis{};
  PolylineType m_Polyline{};
  VectorType   m_Offset{};
  ConstPointer m_First{};
  ConstPointer m_Second{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkPhantomShape.hxx"
#endif

#endif // itkPhantomShape_h
