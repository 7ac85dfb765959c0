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
#ifndef itkPhantomShape_hxx
#define itkPhantomShape_hxx

#include "itkPhantomShape.h"
#include "itkMath.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace itk
{

template <unsigned int VDimension>
auto
PhantomShape<VDimension>::Ball(const PointType & center, double radius) -> Pointer
{
  // `!(x > 0)` also rejects NaN.
  if (!(radius > 0.0))
  {
    itkGenericExceptionMacro(<< "PhantomShape::Ball: the radius must be > 0, got " << radius);
  }
  Pointer shape = Self::New();
  shape->m_Kind = KindEnum::Ball;
  shape->m_Center = center;
  shape->m_Radius = radius;
  return shape;
}


template <unsigned int VDimension>
auto
PhantomShape<VDimension>::Box(const PointType & minCorner, const PointType & maxCorner) -> Pointer
{
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    if (!(minCorner[axis] < maxCorner[axis]))
    {
      itkGenericExceptionMacro(<< "PhantomShape::Box: minCorner must be below maxCorner on every axis, got "
                               << minCorner << " and " << maxCorner);
    }
  }
  Pointer shape = Self::New();
  shape->m_Kind = KindEnum::Box;
  shape->m_MinCorner = minCorner;
  shape->m_MaxCorner = maxCorner;
  return shape;
}


template <unsigned int VDimension>
auto
PhantomShape<VDimension>::Torus(const PointType &  center,
                                double             majorRadius,
                                double             minorRadius,
                                const VectorType & axis) -> Pointer
{
  if (VDimension != 3)
  {
    itkGenericExceptionMacro(<< "PhantomShape::Torus: a torus needs 3 dimensions, this shape has " << VDimension);
  }
  if (!(minorRadius > 0.0) || !(majorRadius > 0.0))
  {
    itkGenericExceptionMacro(<< "PhantomShape::Torus: both radii must be > 0, got major " << majorRadius
                             << " and minor " << minorRadius);
  }
  if (!(minorRadius < majorRadius))
  {
    itkGenericExceptionMacro(<< "PhantomShape::Torus: the minor radius (" << minorRadius
                             << ") must be smaller than the major radius (" << majorRadius
                             << "), or the torus has no hole");
  }
  const double axisLength = axis.GetNorm();
  if (!(axisLength > 1e-12))
  {
    itkGenericExceptionMacro(<< "PhantomShape::Torus: the axis must be a non-zero vector, got " << axis);
  }
  Pointer shape = Self::New();
  shape->m_Kind = KindEnum::Torus;
  shape->m_Center = center;
  shape->m_MajorRadius = majorRadius;
  shape->m_MinorRadius = minorRadius;
  shape->m_Axis = axis / axisLength;
  return shape;
}


template <unsigned int VDimension>
auto
PhantomShape<VDimension>::Tube(const PolylineType & polyline, double radius) -> Pointer
{
  if (polyline.empty())
  {
    itkGenericExceptionMacro(<< "PhantomShape::Tube: the polyline must have at least one point");
  }
  if (!(radius > 0.0))
  {
    itkGenericExceptionMacro(<< "PhantomShape::Tube: the radius must be > 0, got " << radius);
  }
  Pointer shape = Self::New();
  shape->m_Kind = KindEnum::Tube;
  shape->m_Polyline = polyline;
  shape->m_Radius = radius;
  return shape;
}


template <unsigned int VDimension>
auto
PhantomShape<VDimension>::MakeCombination(KindEnum     kind,
                                          const Self * first,
                                          const Self * second,
                                          const char * operationName) -> Pointer
{
  if (first == nullptr || second == nullptr)
  {
    itkGenericExceptionMacro(<< "PhantomShape::" << operationName << ": both shapes must be non-null");
  }
  Pointer shape = Self::New();
  shape->m_Kind = kind;
  shape->m_First = first;
  shape->m_Second = second;
  return shape;
}


template <unsigned int VDimension>
auto
PhantomShape<VDimension>::Union(const Self * first, const Self * second) -> Pointer
{
  return MakeCombination(KindEnum::Union, first, second, "Union");
}


template <unsigned int VDimension>
auto
PhantomShape<VDimension>::Intersection(const Self * first, const Self * second) -> Pointer
{
  return MakeCombination(KindEnum::Intersection, first, second, "Intersection");
}


template <unsigned int VDimension>
auto
PhantomShape<VDimension>::Difference(const Self * kept, const Self * removed) -> Pointer
{
  return MakeCombination(KindEnum::Difference, kept, removed, "Difference");
}


template <unsigned int VDimension>
auto
PhantomShape<VDimension>::Translated(const Self * shape, const VectorType & offset) -> Pointer
{
  if (shape == nullptr)
  {
    itkGenericExceptionMacro(<< "PhantomShape::Translated: the shape must be non-null");
  }
  Pointer moved = Self::New();
  moved->m_Kind = KindEnum::Translated;
  moved->m_First = shape;
  moved->m_Offset = offset;
  return moved;
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::Evaluate(const PointType & point) const
{
  switch (m_Kind)
  {
    case KindEnum::Ball:
      return this->EvaluateBall(point);
    case KindEnum::Box:
      return this->EvaluateBox(point);
    case KindEnum::Torus:
      return this->EvaluateTorus(point);
    case KindEnum::Tube:
      return this->EvaluateTube(point);
    case KindEnum::Union:
      return std::min(m_First->Evaluate(point), m_Second->Evaluate(point));
    case KindEnum::Intersection:
      return std::max(m_First->Evaluate(point), m_Second->Evaluate(point));
    case KindEnum::Difference:
      return std::max(m_First->Evaluate(point), -m_Second->Evaluate(point));
    case KindEnum::Translated:
      return m_First->Evaluate(point - m_Offset);
    case KindEnum::Empty:
    default:
      return std::numeric_limits<double>::infinity();
  }
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::EvaluateBall(const PointType & point) const
{
  return point.EuclideanDistanceTo(m_Center) - m_Radius;
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::EvaluateBox(const PointType & point) const
{
  // Per axis, q is the signed distance to the nearer of the two slab planes. Outside, the distance is
  // the length of the positive parts of q; inside, it is the distance to the nearest face.
  double outsideSquared = 0.0;
  double largestExcess = -std::numeric_limits<double>::infinity();
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    const double center = 0.5 * (m_MinCorner[axis] + m_MaxCorner[axis]);
    const double halfWidth = 0.5 * (m_MaxCorner[axis] - m_MinCorner[axis]);
    const double excess = std::abs(point[axis] - center) - halfWidth;
    largestExcess = std::max(largestExcess, excess);
    if (excess > 0.0)
    {
      outsideSquared += excess * excess;
    }
  }
  return std::sqrt(outsideSquared) + std::min(largestExcess, 0.0);
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::EvaluateTorus(const PointType & point) const
{
  // Distance to the core circle, from the height along the axis and the distance from the axis.
  const VectorType fromCenter = point - m_Center;
  const double     height = fromCenter * m_Axis;
  const VectorType radial = fromCenter - m_Axis * height;
  const double     distanceFromCore = std::hypot(radial.GetNorm() - m_MajorRadius, height);
  return distanceFromCore - m_MinorRadius;
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::EvaluateTube(const PointType & point) const
{
  double nearest = point.EuclideanDistanceTo(m_Polyline.front());
  for (size_t segment = 1; segment < m_Polyline.size(); ++segment)
  {
    nearest = std::min(nearest, DistanceToSegment(point, m_Polyline[segment - 1], m_Polyline[segment]));
  }
  return nearest - m_Radius;
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::DistanceToSegment(const PointType & point, const PointType & start, const PointType & end)
{
  const VectorType along = end - start;
  const double     lengthSquared = along.GetSquaredNorm();
  if (lengthSquared == 0.0)
  {
    return point.EuclideanDistanceTo(start);
  }
  const double parameter = std::clamp(((point - start) * along) / lengthSquared, 0.0, 1.0);
  return point.EuclideanDistanceTo(start + along * parameter);
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::ExactMeasure() const
{
  return this->Measure(MeasureEnum::Interior);
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::ExactBoundaryMeasure() const
{
  return this->Measure(MeasureEnum::Boundary);
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::Measure(MeasureEnum which) const
{
  switch (m_Kind)
  {
    case KindEnum::Union:
      return UnionMeasure(*m_First, *m_Second, which);
    case KindEnum::Intersection:
      return IntersectionMeasure(*m_First, *m_Second, which);
    case KindEnum::Difference:
      return DifferenceMeasure(*m_First, *m_Second, which);
    case KindEnum::Translated:
      return m_First->Measure(which);
    default:
      return this->PrimitiveMeasure(which);
  }
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::PrimitiveMeasure(MeasureEnum which) const
{
  const bool boundary = (which == MeasureEnum::Boundary);
  switch (m_Kind)
  {
    case KindEnum::Ball:
      return boundary ? SphereMeasure(VDimension, m_Radius) : BallMeasure(VDimension, m_Radius);
    case KindEnum::Box:
    {
      // Volume: the product of the widths. Boundary: two faces per axis, each the product of the others.
      double product = 1.0;
      double faces = 0.0;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        double faceArea = 1.0;
        for (unsigned int other = 0; other < VDimension; ++other)
        {
          if (other != axis)
          {
            faceArea *= m_MaxCorner[other] - m_MinCorner[other];
          }
        }
        faces += 2.0 * faceArea;
        product *= m_MaxCorner[axis] - m_MinCorner[axis];
      }
      return boundary ? faces : product;
    }
    case KindEnum::Torus:
    {
      // Pappus: the tube's cross-section (disk or circle) swept along the core circle.
      const double pathLength = 2.0 * Math::pi * m_MajorRadius;
      return pathLength * (boundary ? SphereMeasure(2, m_MinorRadius) : BallMeasure(2, m_MinorRadius));
    }
    case KindEnum::Tube:
      return this->TubeMeasure(which);
    case KindEnum::Empty:
      return 0.0;
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::TubeMeasure(MeasureEnum which) const
{
  const bool   boundary = (which == MeasureEnum::Boundary);
  const double ballPart = boundary ? SphereMeasure(VDimension, m_Radius) : BallMeasure(VDimension, m_Radius);
  if (m_Polyline.size() == 1)
  {
    return ballPart;
  }
  if (m_Polyline.size() == 2)
  {
    // A capsule: a cylinder of the segment's length plus the two half-balls at its ends.
    const double length = m_Polyline[0].EuclideanDistanceTo(m_Polyline[1]);
    const double crossSection =
      boundary ? SphereMeasure(VDimension - 1, m_Radius) : BallMeasure(VDimension - 1, m_Radius);
    return length * crossSection + ballPart;
  }
  // Several segments overlap at their joints by amounts that depend on the turning angles.
  return std::numeric_limits<double>::quiet_NaN();
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::UnionMeasure(const Self & first, const Self & second, MeasureEnum which)
{
  PointType center;
  double    radius = 0.0;
  for (const auto & [ball, other] : { std::make_pair(&second, &first), std::make_pair(&first, &second) })
  {
    if (ball->GetAsBall(center, radius))
    {
      switch (other->PlaceBall(center, radius))
      {
        case BallPlacementEnum::Outside:
          return other->Measure(which) + ball->Measure(which);
        case BallPlacementEnum::Inside:
          return other->Measure(which);
        default:
          break;
      }
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::IntersectionMeasure(const Self & first, const Self & second, MeasureEnum which)
{
  PointType center;
  double    radius = 0.0;
  for (const auto & [ball, other] : { std::make_pair(&second, &first), std::make_pair(&first, &second) })
  {
    if (ball->GetAsBall(center, radius))
    {
      switch (other->PlaceBall(center, radius))
      {
        case BallPlacementEnum::Outside:
          return 0.0;
        case BallPlacementEnum::Inside:
          return ball->Measure(which);
        default:
          break;
      }
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::DifferenceMeasure(const Self & kept, const Self & removed, MeasureEnum which)
{
  PointType center;
  double    radius = 0.0;
  if (removed.GetAsBall(center, radius))
  {
    switch (kept.PlaceBall(center, radius))
    {
      case BallPlacementEnum::Inside:
        // A round hole: its area is taken away, its boundary added.
        return which == MeasureEnum::Boundary ? kept.Measure(which) + removed.Measure(which)
                                              : kept.Measure(which) - removed.Measure(which);
      case BallPlacementEnum::Outside:
        return kept.Measure(which);
      default:
        break;
    }
  }
  if (kept.GetAsBall(center, radius))
  {
    switch (removed.PlaceBall(center, radius))
    {
      case BallPlacementEnum::Inside:
        return 0.0;
      case BallPlacementEnum::Outside:
        return kept.Measure(which);
      default:
        break;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}


template <unsigned int VDimension>
bool
PhantomShape<VDimension>::GetAsBall(PointType & center, double & radius) const
{
  switch (m_Kind)
  {
    case KindEnum::Ball:
      center = m_Center;
      radius = m_Radius;
      return true;
    case KindEnum::Tube:
      if (m_Polyline.size() != 1)
      {
        return false;
      }
      center = m_Polyline.front();
      radius = m_Radius;
      return true;
    case KindEnum::Translated:
      if (!m_First->GetAsBall(center, radius))
      {
        return false;
      }
      center += m_Offset;
      return true;
    default:
      return false;
  }
}


template <unsigned int VDimension>
auto
PhantomShape<VDimension>::PlaceBall(const PointType & center, double radius) const -> BallPlacementEnum
{
  // Evaluate() is 1-Lipschitz with the right sign, so a value of at most -radius at the centre puts the
  // whole open ball inside, and at least +radius puts it outside.
  const double value = this->Evaluate(center);
  if (value <= -radius)
  {
    return BallPlacementEnum::Inside;
  }
  if (value >= radius)
  {
    return BallPlacementEnum::Outside;
  }
  return BallPlacementEnum::Unknown;
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::UnitBallMeasure(unsigned int dimension)
{
  const double halfDimension = 0.5 * static_cast<double>(dimension);
  return std::pow(Math::pi, halfDimension) / std::tgamma(halfDimension + 1.0);
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::BallMeasure(unsigned int dimension, double radius)
{
  return UnitBallMeasure(dimension) * std::pow(radius, static_cast<double>(dimension));
}


template <unsigned int VDimension>
double
PhantomShape<VDimension>::SphereMeasure(unsigned int dimension, double radius)
{
  // The derivative of the ball's measure with respect to its radius.
  return static_cast<double>(dimension) * BallMeasure(dimension, radius) / radius;
}


template <unsigned int VDimension>
const char *
PhantomShape<VDimension>::KindName(KindEnum kind)
{
  switch (kind)
  {
    case KindEnum::Empty:
      return "Empty";
    case KindEnum::Ball:
      return "Ball";
    case KindEnum::Box:
      return "Box";
    case KindEnum::Torus:
      return "Torus";
    case KindEnum::Tube:
      return "Tube";
    case KindEnum::Union:
      return "Union";
    case KindEnum::Intersection:
      return "Intersection";
    case KindEnum::Difference:
      return "Difference";
    case KindEnum::Translated:
      return "Translated";
  }
  return "Unknown";
}


template <unsigned int VDimension>
void
PhantomShape<VDimension>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);

  os << indent << "Kind: " << KindName(m_Kind) << std::endl;
  os << indent << "Center: " << m_Center << std::endl;
  os << indent << "Radius: " << m_Radius << std::endl;
  os << indent << "MinCorner: " << m_MinCorner << std::endl;
  os << indent << "MaxCorner: " << m_MaxCorner << std::endl;
  os << indent << "MajorRadius: " << m_MajorRadius << std::endl;
  os << indent << "MinorRadius: " << m_MinorRadius << std::endl;
  os << indent << "Axis: " << m_Axis << std::endl;
  os << indent << "Polyline: " << m_Polyline.size() << " points" << std::endl;
  for (const PointType & point : m_Polyline)
  {
    os << indent.GetNextIndent() << point << std::endl;
  }
  os << indent << "Offset: " << m_Offset << std::endl;
  itkPrintSelfObjectMacro(First);
  itkPrintSelfObjectMacro(Second);
}

} // end namespace itk

#endif // itkPhantomShape_hxx
