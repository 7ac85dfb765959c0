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

// Tests of the synthetic phantoms: exact distances of the shapes, exact measures, the topology and
// margins the catalogue promises, and the image source's geometry, blur and noise.

#include "itkPhantomImageSource.h"
#include "itkPhantomShape.h"
#include "itkPhantomShapeCatalogue.h"

#include "itkConnectedComponentImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{

constexpr double pi = 3.14159265358979323846;

using Shape2 = itk::PhantomShape<2>;
using Shape3 = itk::PhantomShape<3>;
using Catalogue2 = itk::PhantomShapeCatalogue<2>;
using Catalogue3 = itk::PhantomShapeCatalogue<3>;
using Point2 = Shape2::PointType;
using Point3 = Shape3::PointType;
using Vector2 = Shape2::VectorType;
using Vector3 = Shape3::VectorType;

template <unsigned int VDimension>
itk::Point<double, VDimension>
MakePoint(const std::array<double, VDimension> & coordinates)
{
  itk::Point<double, VDimension> point;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    point[axis] = coordinates[axis];
  }
  return point;
}

template <unsigned int VDimension>
itk::Vector<double, VDimension>
MakeVector(const std::array<double, VDimension> & coordinates)
{
  itk::Vector<double, VDimension> vector;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    vector[axis] = coordinates[axis];
  }
  return vector;
}

Point2
P2(double x, double y)
{
  return MakePoint<2>({ x, y });
}

Point3
P3(double x, double y, double z)
{
  return MakePoint<3>({ x, y, z });
}

template <unsigned int VDimension>
using MaskImage = itk::Image<unsigned char, VDimension>;

template <unsigned int VDimension>
using FloatImage = itk::Image<float, VDimension>;

template <unsigned int VDimension>
using FloatSource = itk::PhantomImageSource<FloatImage<VDimension>>;

/** A rotation matrix about a unit axis (3D, Rodrigues) or by an angle (2D). */
itk::Matrix<double, 2, 2>
Rotation2D(double angle)
{
  itk::Matrix<double, 2, 2> rotation;
  rotation(0, 0) = std::cos(angle);
  rotation(0, 1) = -std::sin(angle);
  rotation(1, 0) = std::sin(angle);
  rotation(1, 1) = std::cos(angle);
  return rotation;
}

itk::Matrix<double, 3, 3>
Rotation3D(Vector3 axis, double angle)
{
  axis.Normalize();
  const double              c = std::cos(angle);
  const double              s = std::sin(angle);
  itk::Matrix<double, 3, 3> rotation;
  for (unsigned int row = 0; row < 3; ++row)
  {
    for (unsigned int column = 0; column < 3; ++column)
    {
      rotation(row, column) = (1.0 - c) * axis[row] * axis[column] + (row == column ? c : 0.0);
    }
  }
  rotation(0, 1) -= s * axis[2];
  rotation(1, 0) += s * axis[2];
  rotation(0, 2) += s * axis[1];
  rotation(2, 0) -= s * axis[1];
  rotation(1, 2) -= s * axis[0];
  rotation(2, 1) += s * axis[0];
  return rotation;
}

/** A source whose pixel centres tile the physical box [origin, origin + extent] with `pixelsOnShortestAxis`
 * pixels along its shortest axis and square pixels. */
template <unsigned int VDimension>
typename FloatSource<VDimension>::Pointer
MakeSourceCoveringBox(const itk::PhantomShape<VDimension> *   shape,
                      const itk::Point<double, VDimension> &  origin,
                      const itk::Vector<double, VDimension> & extent,
                      unsigned int                            pixelsOnShortestAxis)
{
  double shortest = extent[0];
  for (unsigned int axis = 1; axis < VDimension; ++axis)
  {
    shortest = std::min(shortest, extent[axis]);
  }
  const double                                  step = shortest / pixelsOnShortestAxis;
  typename FloatSource<VDimension>::SizeType    size;
  typename FloatSource<VDimension>::SpacingType spacing;
  typename FloatSource<VDimension>::PointType   firstCenter;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    size[axis] = static_cast<itk::SizeValueType>(std::lround(extent[axis] / step));
    spacing[axis] = extent[axis] / size[axis];
    firstCenter[axis] = origin[axis] + 0.5 * spacing[axis];
  }
  auto source = FloatSource<VDimension>::New();
  source->SetShape(shape);
  source->SetSize(size);
  source->SetSpacing(spacing);
  source->SetOrigin(firstCenter);
  return source;
}

template <unsigned int VDimension>
typename MaskImage<VDimension>::Pointer
RasterizeInBox(const itk::PhantomShape<VDimension> *   shape,
               const itk::Point<double, VDimension> &  origin,
               const itk::Vector<double, VDimension> & extent,
               unsigned int                            pixelsOnShortestAxis)
{
  auto source = MakeSourceCoveringBox<VDimension>(shape, origin, extent, pixelsOnShortestAxis);
  source->Update();
  return source->GetMask();
}

template <unsigned int VDimension>
double
PixelMeasure(const itk::ImageBase<VDimension> * image)
{
  double measure = 1.0;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    measure *= image->GetSpacing()[axis];
  }
  return measure;
}

template <unsigned int VDimension>
size_t
CountInside(const MaskImage<VDimension> * mask)
{
  size_t count = 0;
  for (itk::ImageRegionConstIterator<MaskImage<VDimension>> it(mask, mask->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    count += (it.Get() != 0) ? 1 : 0;
  }
  return count;
}

template <unsigned int VDimension>
typename MaskImage<VDimension>::Pointer
Invert(const MaskImage<VDimension> * mask)
{
  auto inverted = MaskImage<VDimension>::New();
  inverted->CopyInformation(mask);
  inverted->SetRegions(mask->GetBufferedRegion());
  inverted->Allocate();
  itk::ImageRegionConstIterator<MaskImage<VDimension>> in(mask, mask->GetBufferedRegion());
  itk::ImageRegionIterator<MaskImage<VDimension>>      out(inverted, inverted->GetBufferedRegion());
  for (; !in.IsAtEnd(); ++in, ++out)
  {
    out.Set(in.Get() != 0 ? 0 : 1);
  }
  return inverted;
}

template <unsigned int VDimension>
typename itk::Image<unsigned int, VDimension>::Pointer
LabelComponents(const MaskImage<VDimension> * mask, bool fullyConnected, unsigned int & count)
{
  using FilterType = itk::ConnectedComponentImageFilter<MaskImage<VDimension>, itk::Image<unsigned int, VDimension>>;
  auto filter = FilterType::New();
  filter->SetInput(mask);
  filter->SetFullyConnected(fullyConnected);
  filter->Update();
  count = filter->GetObjectCount();
  return filter->GetOutput();
}

/** Foreground components, 8-connected in 2D and 26-connected in 3D. */
template <unsigned int VDimension>
unsigned int
CountForegroundComponents(const MaskImage<VDimension> * mask)
{
  unsigned int count = 0;
  LabelComponents<VDimension>(mask, true, count);
  return count;
}

/** Background components (with the dual connectivity) that do not touch the image border: the holes in
 * 2D, the enclosed cavities in 3D. */
template <unsigned int VDimension>
unsigned int
CountEnclosedBackgroundComponents(const MaskImage<VDimension> * mask)
{
  unsigned int           count = 0;
  const auto             labels = LabelComponents<VDimension>(Invert<VDimension>(mask), false, count);
  const auto             region = labels->GetBufferedRegion();
  std::set<unsigned int> touchingBorder;
  for (itk::ImageRegionConstIteratorWithIndex<itk::Image<unsigned int, VDimension>> it(labels, region); !it.IsAtEnd();
       ++it)
  {
    const auto index = it.GetIndex();
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      if (index[axis] == region.GetIndex(axis) ||
          index[axis] == region.GetIndex(axis) + static_cast<itk::IndexValueType>(region.GetSize(axis)) - 1)
      {
        if (it.Get() != 0)
        {
          touchingBorder.insert(it.Get());
        }
      }
    }
  }
  return count - static_cast<unsigned int>(touchingBorder.size());
}

/** The Euler characteristic of the union of the closed voxels of a 3D mask: V - E + F - C of its cubical
 * complex. For solids without cavities, it is the number of components minus the total genus. */
long
VoxelEulerCharacteristic(const MaskImage<3> * mask)
{
  const auto region = mask->GetBufferedRegion();
  const long n[3] = { static_cast<long>(region.GetSize(0)),
                      static_cast<long>(region.GetSize(1)),
                      static_cast<long>(region.GetSize(2)) };
  const auto inside = [&](long i, long j, long k) {
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2])
    {
      return false;
    }
    itk::Index<3> index{ { region.GetIndex(0) + i, region.GetIndex(1) + j, region.GetIndex(2) + k } };
    return mask->GetPixel(index) != 0;
  };
  // A cell of the complex is present when any voxel it bounds is inside. A cell is named by its lowest
  // lattice corner and the axes it spans; the voxels it bounds are offset by -1 or 0 along the others.
  long euler = 0;
  for (unsigned int spanned = 0; spanned < 8; ++spanned)
  {
    const int  cellDimension = ((spanned & 1) ? 1 : 0) + ((spanned & 2) ? 1 : 0) + ((spanned & 4) ? 1 : 0);
    const long sign = (cellDimension % 2 == 0) ? 1 : -1;
    for (long i = 0; i <= n[0]; ++i)
    {
      for (long j = 0; j <= n[1]; ++j)
      {
        for (long k = 0; k <= n[2]; ++k)
        {
          bool present = false;
          for (unsigned int corner = 0; corner < 8 && !present; ++corner)
          {
            // Along a spanned axis the voxel's offset is 0; along the others it is 0 or -1.
            const long offset[3] = { (spanned & 1) ? 0 : -static_cast<long>(corner & 1),
                                     (spanned & 2) ? 0 : -static_cast<long>((corner >> 1) & 1),
                                     (spanned & 4) ? 0 : -static_cast<long>((corner >> 2) & 1) };
            present = inside(i + offset[0], j + offset[1], k + offset[2]);
          }
          euler += present ? sign : 0;
        }
      }
    }
  }
  return euler;
}

template <unsigned int VDimension>
itk::Point<double, VDimension>
PhysicalCentroid(const MaskImage<VDimension> * mask)
{
  itk::Vector<double, VDimension> sum;
  sum.Fill(0.0);
  size_t count = 0;
  for (itk::ImageRegionConstIteratorWithIndex<MaskImage<VDimension>> it(mask, mask->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    if (it.Get() != 0)
    {
      itk::Point<double, VDimension> point;
      mask->TransformIndexToPhysicalPoint(it.GetIndex(), point);
      sum += point.GetVectorFromOrigin();
      ++count;
    }
  }
  itk::Point<double, VDimension> centroid;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    centroid[axis] = sum[axis] / static_cast<double>(count);
  }
  return centroid;
}

/** Sets the origin so that the image's centre lies at `center` whatever the direction and spacing. */
template <unsigned int VDimension>
void
CenterSourceAt(FloatSource<VDimension> * source, const itk::Point<double, VDimension> & center)
{
  itk::Vector<double, VDimension> halfDiagonal;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    halfDiagonal[axis] = 0.5 * (source->GetSize()[axis] - 1.0) * source->GetSpacing()[axis];
  }
  source->SetOrigin(center - source->GetDirection() * halfDiagonal);
}

double
SmallestSpacing(const itk::ImageBase<3> * image)
{
  return std::min({ image->GetSpacing()[0], image->GetSpacing()[1], image->GetSpacing()[2] });
}

// ---------------------------------------------------------------------------------------------------------
// PhantomShape: distances
// ---------------------------------------------------------------------------------------------------------

TEST(PhantomShape, BallSignedDistanceIsExact)
{
  const auto disk = Shape2::Ball(P2(1.0, -2.0), 3.0);
  EXPECT_DOUBLE_EQ(disk->Evaluate(P2(1.0, -2.0)), -3.0);
  EXPECT_DOUBLE_EQ(disk->Evaluate(P2(4.0, -2.0)), 0.0);
  EXPECT_DOUBLE_EQ(disk->Evaluate(P2(1.0 + 3.0, -2.0 + 4.0)), 2.0);
  EXPECT_DOUBLE_EQ(disk->Evaluate(P2(1.0, -1.0)), -2.0);
  EXPECT_TRUE(disk->IsInside(P2(2.0, -2.0)));
  EXPECT_FALSE(disk->IsInside(P2(4.0, -2.0))); // on the surface is outside

  const auto ball = Shape3::Ball(P3(0.5, 0.5, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(ball->Evaluate(P3(0.5 + 2.0, 0.5 + 3.0, 0.5 + 6.0)), 7.0 - 2.0);
  EXPECT_DOUBLE_EQ(ball->Evaluate(P3(0.5, 0.5, 1.5)), -1.0);
}

TEST(PhantomShape, BoxSignedDistanceIsExactInsideAtFacesAndCorners)
{
  const auto box = Shape3::Box(P3(0.0, 0.0, 0.0), P3(4.0, 2.0, 6.0));
  EXPECT_DOUBLE_EQ(box->Evaluate(P3(2.0, 1.0, 3.0)), -1.0);  // nearest faces are y = 0 and y = 2
  EXPECT_DOUBLE_EQ(box->Evaluate(P3(3.5, 1.0, 3.0)), -0.5);  // nearest face x = 4
  EXPECT_DOUBLE_EQ(box->Evaluate(P3(7.0, 1.0, 3.0)), 3.0);   // beyond a face
  EXPECT_DOUBLE_EQ(box->Evaluate(P3(7.0, 6.0, 3.0)), 5.0);   // beyond an edge: hypot(3, 4)
  EXPECT_DOUBLE_EQ(box->Evaluate(P3(-1.0, -2.0, 8.0)), 3.0); // beyond a corner: sqrt(1 + 4 + 4)
  EXPECT_DOUBLE_EQ(box->Evaluate(P3(4.0, 1.0, 3.0)), 0.0);
}

TEST(PhantomShape, TorusDistanceIsExactOnAndOffItsTube)
{
  constexpr double majorRadius = 5.0;
  constexpr double minorRadius = 1.5;
  const Point3     center = P3(1.0, 2.0, -1.0);
  // A tilted, unnormalised axis: the factory must normalise it.
  Vector3       axis = MakeVector<3>({ 1.0, 2.0, 2.0 }); // length 3
  const auto    torus = Shape3::Torus(center, majorRadius, minorRadius, axis);
  const Vector3 unitAxis = axis / 3.0;
  // Two unit vectors perpendicular to the axis span the torus's plane.
  const Vector3 first = MakeVector<3>({ 2.0, -1.0, 0.0 }) / std::sqrt(5.0);
  const Vector3 second = CrossProduct(unitAxis, first);

  for (const double angle : { 0.0, 0.7, 2.0, 4.4 })
  {
    const Vector3 radial = first * std::cos(angle) + second * std::sin(angle);
    // On the core circle: the depth is the minor radius.
    EXPECT_NEAR(torus->Evaluate(center + radial * majorRadius), -minorRadius, 1e-12);
    // On the tube's surface, in any direction around the core.
    for (const double tubeAngle : { 0.0, 1.0, 2.5, 3.9 })
    {
      const Vector3 out = radial * std::cos(tubeAngle) + unitAxis * std::sin(tubeAngle);
      EXPECT_NEAR(torus->Evaluate(center + radial * majorRadius + out * minorRadius), 0.0, 1e-12);
      EXPECT_NEAR(torus->Evaluate(center + radial * majorRadius + out * (minorRadius + 2.0)), 2.0, 1e-12);
      EXPECT_NEAR(torus->Evaluate(center + radial * majorRadius + out * 0.5), 0.5 - minorRadius, 1e-12);
    }
  }
  // On the axis at height h, every point of the core circle is at distance sqrt(R^2 + h^2).
  EXPECT_NEAR(torus->Evaluate(center), majorRadius - minorRadius, 1e-12);
  EXPECT_NEAR(torus->Evaluate(center + unitAxis * 12.0), 13.0 - minorRadius, 1e-12);
  EXPECT_FALSE(torus->IsInside(center)); // the hole
}

TEST(PhantomShape, TubeDistanceToTwoSegmentPolylineIsExact)
{
  // An L: from (0,0) to (10,0), then up to (10,6).
  const auto tube = Shape2::Tube({ P2(0.0, 0.0), P2(10.0, 0.0), P2(10.0, 6.0) }, 1.0);
  EXPECT_DOUBLE_EQ(tube->Evaluate(P2(5.0, 0.0)), -1.0);   // on the first segment
  EXPECT_DOUBLE_EQ(tube->Evaluate(P2(5.0, 3.0)), 2.0);    // nearer the first segment (3) than the second (5)
  EXPECT_DOUBLE_EQ(tube->Evaluate(P2(8.0, 3.0)), 1.0);    // nearer the second segment (2) than the first (3)
  EXPECT_DOUBLE_EQ(tube->Evaluate(P2(-3.0, 4.0)), 4.0);   // beyond the first end: distance 5 to (0,0)
  EXPECT_DOUBLE_EQ(tube->Evaluate(P2(13.0, 10.0)), 4.0);  // beyond the last end: distance 5 to (10,6)
  EXPECT_DOUBLE_EQ(tube->Evaluate(P2(13.0, -4.0)), 4.0);  // outside the corner: distance 5 to (10,0)
  EXPECT_DOUBLE_EQ(tube->Evaluate(P2(10.5, 0.25)), -0.5); // inside the joint, nearest the second segment
  EXPECT_DOUBLE_EQ(tube->Evaluate(P2(10.0, 6.0)), -1.0);

  const auto tube3 = Shape3::Tube({ P3(0.0, 0.0, 0.0), P3(0.0, 0.0, 4.0), P3(3.0, 0.0, 8.0) }, 0.5);
  EXPECT_NEAR(tube3->Evaluate(P3(1.5, 0.0, 6.0)), -0.5, 1e-12);                        // on the oblique segment
  EXPECT_NEAR(tube3->Evaluate(P3(1.5 + 0.8 * 2.0, 0.0, 6.0 - 0.6 * 2.0)), 1.5, 1e-12); // its normal (0.8, 0, -0.6)
  EXPECT_NEAR(tube3->Evaluate(P3(0.0, 3.0, 2.0)), 2.5, 1e-12);

  // A single point is a ball.
  const auto dot = Shape2::Tube({ P2(1.0, 1.0) }, 2.0);
  EXPECT_DOUBLE_EQ(dot->Evaluate(P2(4.0, 5.0)), 3.0);
}

TEST(PhantomShape, BooleansAndTranslationCombineValues)
{
  const auto   a = Shape2::Ball(P2(0.0, 0.0), 2.0);
  const auto   b = Shape2::Ball(P2(3.0, 0.0), 2.0);
  const auto   both = Shape2::Union(a, b);
  const auto   common = Shape2::Intersection(a, b);
  const auto   aOnly = Shape2::Difference(a, b);
  const Point2 probe = P2(1.0, 0.0); // a: -1, b: 0
  EXPECT_DOUBLE_EQ(both->Evaluate(probe), -1.0);
  EXPECT_DOUBLE_EQ(common->Evaluate(probe), 0.0);
  EXPECT_DOUBLE_EQ(aOnly->Evaluate(probe), 0.0); // max(-1, -0)
  EXPECT_TRUE(both->IsInside(P2(4.0, 0.0)));
  EXPECT_FALSE(common->IsInside(P2(0.0, 0.0)));
  EXPECT_TRUE(common->IsInside(P2(1.5, 0.0)));
  EXPECT_TRUE(aOnly->IsInside(P2(-1.0, 0.0)));
  EXPECT_FALSE(aOnly->IsInside(P2(1.5, 0.0)));

  const auto moved = Shape2::Translated(aOnly, MakeVector<2>({ 10.0, -5.0 }));
  EXPECT_DOUBLE_EQ(moved->Evaluate(P2(9.0, -5.0)), aOnly->Evaluate(P2(-1.0, 0.0)));
  EXPECT_DOUBLE_EQ(Shape2::Translated(a, MakeVector<2>({ 1.0, 1.0 }))->Evaluate(P2(1.0, 4.0)), 1.0);

  const auto empty = Shape2::New();
  EXPECT_FALSE(empty->IsInside(P2(0.0, 0.0)));
  EXPECT_DOUBLE_EQ(Shape2::Union(empty, a)->Evaluate(P2(5.0, 0.0)), 3.0);
}

TEST(PhantomShape, ExactMeasuresWhereKnown)
{
  EXPECT_NEAR(Shape2::Ball(P2(0, 0), 2.0)->ExactMeasure(), pi * 4.0, 1e-12);
  EXPECT_NEAR(Shape2::Ball(P2(0, 0), 2.0)->ExactBoundaryMeasure(), 4.0 * pi, 1e-12);
  EXPECT_NEAR(Shape3::Ball(P3(0, 0, 0), 2.0)->ExactMeasure(), 4.0 / 3.0 * pi * 8.0, 1e-12);
  EXPECT_NEAR(Shape3::Ball(P3(0, 0, 0), 2.0)->ExactBoundaryMeasure(), 16.0 * pi, 1e-12);
  EXPECT_NEAR(Shape2::Box(P2(0, 0), P2(3, 2))->ExactMeasure(), 6.0, 1e-12);
  EXPECT_NEAR(Shape2::Box(P2(0, 0), P2(3, 2))->ExactBoundaryMeasure(), 10.0, 1e-12);
  EXPECT_NEAR(Shape3::Box(P3(0, 0, 0), P3(3, 2, 1))->ExactMeasure(), 6.0, 1e-12);
  EXPECT_NEAR(Shape3::Box(P3(0, 0, 0), P3(3, 2, 1))->ExactBoundaryMeasure(), 22.0, 1e-12);

  const auto torus = Shape3::Torus(P3(0, 0, 0), 4.0, 1.0, MakeVector<3>({ 0, 0, 1 }));
  EXPECT_NEAR(torus->ExactMeasure(), 2.0 * pi * pi * 4.0, 1e-12);
  EXPECT_NEAR(torus->ExactBoundaryMeasure(), 4.0 * pi * pi * 4.0, 1e-12);

  const auto annulus = Shape2::Difference(Shape2::Ball(P2(1, 1), 3.0), Shape2::Ball(P2(1, 1), 1.0));
  EXPECT_NEAR(annulus->ExactMeasure(), pi * (9.0 - 1.0), 1e-12);
  EXPECT_NEAR(annulus->ExactBoundaryMeasure(), 2.0 * pi * (3.0 + 1.0), 1e-12);

  const auto capsule = Shape2::Tube({ P2(0, 0), P2(4, 0) }, 1.0);
  EXPECT_NEAR(capsule->ExactMeasure(), 8.0 + pi, 1e-12);
  EXPECT_NEAR(capsule->ExactBoundaryMeasure(), 8.0 + 2.0 * pi, 1e-12);
  const auto capsule3 = Shape3::Tube({ P3(0, 0, 0), P3(0, 4, 0) }, 1.0);
  EXPECT_NEAR(capsule3->ExactMeasure(), 4.0 * pi + 4.0 / 3.0 * pi, 1e-12);
  EXPECT_NEAR(capsule3->ExactBoundaryMeasure(), 8.0 * pi + 4.0 * pi, 1e-12);

  // Separate disks add up; a translated annulus keeps its area.
  const auto apart = Shape2::Union(Shape2::Ball(P2(0, 0), 1.0), Shape2::Ball(P2(5, 0), 2.0));
  EXPECT_NEAR(apart->ExactMeasure(), 5.0 * pi, 1e-12);
  EXPECT_NEAR(Shape2::Translated(annulus, MakeVector<2>({ 3, 3 }))->ExactMeasure(), 8.0 * pi, 1e-12);

  // Overlapping disks and bent tubes are not known in closed form here.
  EXPECT_TRUE(std::isnan(Shape2::Union(Shape2::Ball(P2(0, 0), 1.0), Shape2::Ball(P2(1, 0), 1.0))->ExactMeasure()));
  EXPECT_TRUE(std::isnan(Shape2::Tube({ P2(0, 0), P2(4, 0), P2(4, 4) }, 1.0)->ExactMeasure()));
  // A hole that crosses the boundary is not a simple subtraction.
  EXPECT_TRUE(
    std::isnan(Shape2::Difference(Shape2::Ball(P2(0, 0), 3.0), Shape2::Ball(P2(2.5, 0), 1.0))->ExactMeasure()));
}

TEST(PhantomShape, BadParametersThrow)
{
  EXPECT_THROW(Shape2::Ball(P2(0, 0), 0.0), itk::ExceptionObject);
  EXPECT_THROW(Shape3::Ball(P3(0, 0, 0), -1.0), itk::ExceptionObject);
  EXPECT_THROW(Shape2::Ball(P2(0, 0), std::numeric_limits<double>::quiet_NaN()), itk::ExceptionObject);
  EXPECT_THROW(Shape2::Box(P2(0, 0), P2(1, 0)), itk::ExceptionObject);
  EXPECT_THROW(Shape3::Box(P3(0, 0, 0), P3(-1, 1, 1)), itk::ExceptionObject);
  EXPECT_THROW(Shape2::Torus(P2(0, 0), 2.0, 1.0, MakeVector<2>({ 0, 1 })), itk::ExceptionObject);
  EXPECT_THROW(Shape3::Torus(P3(0, 0, 0), 2.0, 2.0, MakeVector<3>({ 0, 0, 1 })), itk::ExceptionObject);
  EXPECT_THROW(Shape3::Torus(P3(0, 0, 0), 2.0, 3.0, MakeVector<3>({ 0, 0, 1 })), itk::ExceptionObject);
  EXPECT_THROW(Shape3::Torus(P3(0, 0, 0), 2.0, 0.0, MakeVector<3>({ 0, 0, 1 })), itk::ExceptionObject);
  EXPECT_THROW(Shape3::Torus(P3(0, 0, 0), 2.0, 1.0, MakeVector<3>({ 0, 0, 0 })), itk::ExceptionObject);
  EXPECT_THROW(Shape2::Tube({}, 1.0), itk::ExceptionObject);
  EXPECT_THROW(Shape2::Tube({ P2(0, 0), P2(1, 1) }, 0.0), itk::ExceptionObject);
  const auto ball = Shape2::Ball(P2(0, 0), 1.0);
  EXPECT_THROW(Shape2::Union(ball, nullptr), itk::ExceptionObject);
  EXPECT_THROW(Shape2::Intersection(nullptr, ball), itk::ExceptionObject);
  EXPECT_THROW(Shape2::Difference(ball, nullptr), itk::ExceptionObject);
  EXPECT_THROW(Shape2::Translated(nullptr, MakeVector<2>({ 1, 1 })), itk::ExceptionObject);

  try
  {
    Shape3::Torus(P3(0, 0, 0), 1.0, 2.0, MakeVector<3>({ 0, 0, 1 }));
    FAIL() << "no exception";
  }
  catch (const itk::ExceptionObject & error)
  {
    EXPECT_NE(std::string(error.GetDescription()).find("minor radius"), std::string::npos) << error.GetDescription();
  }
}

// ---------------------------------------------------------------------------------------------------------
// PhantomImageSource
// ---------------------------------------------------------------------------------------------------------

TEST(PhantomImageSource, DiskMaskAreaIsWithinOnePercent)
{
  constexpr double radius = 70.0;
  const auto       disk = Shape2::Ball(P2(99.8, 99.3), radius);
  auto             source = FloatSource<2>::New();
  source->SetShape(disk);
  source->SetSize({ { 200, 200 } });
  source->Update();
  const double area = CountInside<2>(source->GetMask()) * PixelMeasure<2>(source->GetMask());
  EXPECT_NEAR(area, pi * radius * radius, 0.01 * pi * radius * radius);
  EXPECT_NEAR(area, disk->ExactMeasure(), 0.01 * disk->ExactMeasure());
}

TEST(PhantomImageSource, BallMaskVolumeIsWithinOnePercent)
{
  constexpr double radius = 18.0;
  const auto       ball = Shape3::Ball(P3(24.1, 23.7, 24.3), radius);
  auto             source = FloatSource<3>::New();
  source->SetShape(ball);
  source->SetSize({ { 96, 96, 96 } });
  source->SetSpacing(MakeVector<3>({ 0.5, 0.5, 0.5 }));
  source->Update();
  const double volume = CountInside<3>(source->GetMask()) * PixelMeasure<3>(source->GetMask());
  const double exact = 4.0 / 3.0 * pi * radius * radius * radius;
  EXPECT_NEAR(volume, exact, 0.01 * exact);
}

TEST(PhantomImageSource, CleanImageIsTwoValuedAndMatchesTheMask)
{
  using ImageType = itk::Image<unsigned char, 2>;
  auto source = itk::PhantomImageSource<ImageType>::New();
  source->SetShape(Shape2::Ball(P2(20.0, 30.0), 12.0));
  source->SetSize({ { 50, 60 } });
  source->Update();
  EXPECT_EQ(source->GetInsideValue(), 200.0);
  EXPECT_EQ(source->GetOutsideValue(), 50.0);
  const ImageType *                                 image = source->GetOutput();
  const ImageType *                                 mask = source->GetMask();
  itk::ImageRegionConstIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const bool inside = std::hypot(it.GetIndex()[0] - 20.0, it.GetIndex()[1] - 30.0) < 12.0;
    ASSERT_EQ(mask->GetPixel(it.GetIndex()), inside ? 1 : 0) << it.GetIndex();
    ASSERT_EQ(it.Get(), inside ? 200 : 50) << it.GetIndex();
  }
}

TEST(PhantomImageSource, BothOutputsCarryTheGeometryAndTheWholeRegion)
{
  auto source = FloatSource<3>::New();
  source->SetShape(Shape3::Ball(P3(0, 0, 0), 5.0));
  const FloatSource<3>::SizeType size{ { 12, 9, 7 } };
  const auto                     direction = Rotation3D(MakeVector<3>({ 0.3, -1.0, 0.5 }), 0.8);
  source->SetSize(size);
  source->SetSpacing(MakeVector<3>({ 0.5, 1.25, 2.0 }));
  source->SetOrigin(P3(-3.0, -4.0, -5.0));
  source->SetDirection(direction);
  // A downstream filter asking for a piece must still get a complete image: the blur needs all of it.
  source->UpdateOutputInformation();
  const FloatSource<3>::RegionType::IndexType pieceStart{ { 2, 2, 2 } };
  const FloatSource<3>::SizeType              pieceSize{ { 3, 3, 3 } };
  const FloatSource<3>::RegionType            piece(pieceStart, pieceSize);
  source->GetOutput()->SetRequestedRegion(piece);
  source->SetBlurSigma(1.0);
  source->Update();

  const itk::ImageBase<3> * outputs[] = { source->GetOutput(), source->GetMask() };
  for (const itk::ImageBase<3> * output : outputs)
  {
    EXPECT_EQ(output->GetLargestPossibleRegion().GetSize(), size);
    EXPECT_EQ(output->GetBufferedRegion(), output->GetLargestPossibleRegion());
    EXPECT_EQ(output->GetSpacing(), source->GetSpacing());
    EXPECT_EQ(output->GetOrigin(), source->GetOrigin());
    EXPECT_EQ(output->GetDirection(), direction);
  }
  EXPECT_NE(dynamic_cast<MaskImage<3> *>(source->GetOutputs()[1].GetPointer()), nullptr);
}

TEST(PhantomImageSource, MaskFollowsThePixelCentreRuleUnderRotationAndAnisotropy)
{
  const auto shape = Catalogue3::ByName("Torus", P3(-20, -20, -20), MakeVector<3>({ 40, 40, 40 })).shape;
  auto       source = FloatSource<3>::New();
  source->SetShape(shape);
  source->SetSize({ { 48, 40, 30 } });
  source->SetSpacing(MakeVector<3>({ 0.9, 1.1, 1.4 }));
  source->SetDirection(Rotation3D(MakeVector<3>({ 1.0, 2.0, 3.0 }), 0.6));
  CenterSourceAt<3>(source, P3(0, 0, 0));
  source->Update();
  const MaskImage<3> * mask = source->GetMask();

  // The physical point of each pixel centre, computed here independently: origin + D (index .* spacing).
  const auto origin = source->GetOrigin();
  const auto spacing = source->GetSpacing();
  const auto direction = source->GetDirection();
  size_t     insideCount = 0;
  for (itk::ImageRegionConstIteratorWithIndex<MaskImage<3>> it(mask, mask->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    Vector3 scaled;
    for (unsigned int axis = 0; axis < 3; ++axis)
    {
      scaled[axis] = it.GetIndex()[axis] * spacing[axis];
    }
    const Point3 center = origin + direction * scaled;
    const double value = shape->Evaluate(center);
    if (std::abs(value) > 1e-9)
    {
      ASSERT_EQ(it.Get(), value < 0.0 ? 1 : 0) << it.GetIndex();
    }
    insideCount += it.Get();
  }
  EXPECT_GT(insideCount, 1000u);
}

TEST(PhantomImageSource, MaskCentroidMatchesTheShapeUnderRotationAndAnisotropy2D)
{
  // Two separate disks of different sizes: the centroid is off both centres, so a wrong origin,
  // spacing or direction moves it.
  const Point2 bigCenter = P2(12.0, -7.0);
  const Point2 smallCenter = P2(-10.0, 6.0);
  const auto   shape = Shape2::Union(Shape2::Ball(bigCenter, 9.0), Shape2::Ball(smallCenter, 5.0));
  Point2       expected;
  for (unsigned int axis = 0; axis < 2; ++axis)
  {
    expected[axis] = (81.0 * bigCenter[axis] + 25.0 * smallCenter[axis]) / (81.0 + 25.0);
  }
  auto source = FloatSource<2>::New();
  source->SetShape(shape);
  source->SetSize({ { 160, 100 } });
  source->SetSpacing(MakeVector<2>({ 0.35, 0.6 }));
  source->SetDirection(Rotation2D(0.52));
  CenterSourceAt<2>(source, P2(1.0, -0.5));
  source->Update();
  const MaskImage<2> * mask = source->GetMask();
  // The centroid is computed with the mask's own geometry, which must be the one asked for.
  ASSERT_EQ(mask->GetDirection(), Rotation2D(0.52));
  ASSERT_EQ(mask->GetSpacing(), source->GetSpacing());
  ASSERT_EQ(mask->GetOrigin(), source->GetOrigin());

  const Point2 centroid = PhysicalCentroid<2>(mask);
  EXPECT_LT(centroid.EuclideanDistanceTo(expected), 0.5 * 0.35);
  const double area = CountInside<2>(mask) * PixelMeasure<2>(mask);
  EXPECT_NEAR(area, shape->ExactMeasure(), 0.01 * shape->ExactMeasure());
  EXPECT_NEAR(shape->ExactMeasure(), pi * (81.0 + 25.0), 1e-9);
}

TEST(PhantomImageSource, MaskCentroidMatchesTheShapeUnderRotationAndAnisotropy3D)
{
  const Point3 bigCenter = P3(10.0, -5.0, 3.0);
  const Point3 smallCenter = P3(-8.0, 6.0, -4.0);
  const auto   shape = Shape3::Union(Shape3::Ball(bigCenter, 8.0), Shape3::Ball(smallCenter, 5.0));
  Point3       expected;
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    expected[axis] = (512.0 * bigCenter[axis] + 125.0 * smallCenter[axis]) / (512.0 + 125.0);
  }
  auto source = FloatSource<3>::New();
  source->SetShape(shape);
  source->SetSize({ { 90, 64, 50 } });
  source->SetSpacing(MakeVector<3>({ 0.7, 1.0, 1.3 }));
  source->SetDirection(Rotation3D(MakeVector<3>({ 1.0, 2.0, 3.0 }), 0.7));
  CenterSourceAt<3>(source, P3(1.0, 0.5, -0.5));
  source->Update();
  const MaskImage<3> * mask = source->GetMask();
  ASSERT_EQ(mask->GetDirection(), Rotation3D(MakeVector<3>({ 1.0, 2.0, 3.0 }), 0.7));
  ASSERT_EQ(mask->GetSpacing(), source->GetSpacing());
  ASSERT_EQ(mask->GetOrigin(), source->GetOrigin());

  const Point3 centroid = PhysicalCentroid<3>(mask);
  EXPECT_LT(centroid.EuclideanDistanceTo(expected), 0.5 * SmallestSpacing(mask));
  const double volume = CountInside<3>(mask) * PixelMeasure<3>(mask);
  EXPECT_NEAR(volume, shape->ExactMeasure(), 0.01 * shape->ExactMeasure());
}

TEST(PhantomImageSource, BlurFollowsTheErfProfileInPhysicalUnits)
{
  // A box whose faces x = 50 and y = 80 lie midway between pixel centres; x has half the spacing of y,
  // so a blur measured in pixels instead of physical units would give two different profiles.
  constexpr double inside = 200.0;
  constexpr double outside = 50.0;
  constexpr double sigma = 2.0;
  auto             source = FloatSource<2>::New();
  source->SetShape(Shape2::Box(P2(-100.0, 20.0), P2(50.0, 80.0)));
  source->SetSize({ { 200, 100 } });
  source->SetSpacing(MakeVector<2>({ 0.5, 1.0 }));
  source->SetOrigin(P2(0.25, 0.5));
  source->SetBlurSigma(sigma);
  source->Update();
  const FloatImage<2> * image = source->GetOutput();

  const auto expectedAt = [&](double signedDistance) {
    return outside + (inside - outside) * 0.5 * std::erfc(signedDistance / (sigma * std::sqrt(2.0)));
  };
  const double tolerance = 0.01 * (inside - outside);
  for (itk::IndexValueType i = 80; i < 120; ++i) // across x = 50, in the row y = 50.5
  {
    const itk::Index<2> index{ { i, 50 } };
    const double        x = 0.25 + 0.5 * i;
    EXPECT_NEAR(image->GetPixel(index), expectedAt(x - 50.0), tolerance) << "x = " << x;
  }
  for (itk::IndexValueType j = 70; j < 90; ++j) // across y = 80, in the column x = 25.25
  {
    const itk::Index<2> index{ { 50, j } };
    const double        y = 0.5 + j;
    EXPECT_NEAR(image->GetPixel(index), expectedAt(y - 80.0), tolerance) << "y = " << y;
  }
  // Far from every face the blur leaves the values alone.
  EXPECT_NEAR(image->GetPixel({ { 40, 50 } }), inside, 1e-3);
  EXPECT_NEAR(image->GetPixel({ { 150, 95 } }), outside, 1e-3);
  // The mask is not blurred.
  EXPECT_EQ(source->GetMask()->GetPixel({ { 99, 50 } }), 1);
  EXPECT_EQ(source->GetMask()->GetPixel({ { 100, 50 } }), 0);
}

TEST(PhantomImageSource, NoiseIsReproducibleAndHasTheRequestedDeviation)
{
  constexpr double deviation = 10.0;
  const auto       makeSource = [&](itk::PhantomImageSource<FloatImage<2>>::RandomSeedType seed) {
    auto source = FloatSource<2>::New();
    source->SetShape(Shape2::Ball(P2(64.0, 64.0), 20.0));
    source->SetSize({ { 128, 128 } });
    source->SetNoiseStandardDeviation(deviation);
    source->SetRandomSeed(seed);
    source->Update();
    return source;
  };
  const auto first = makeSource(7);
  const auto again = makeSource(7);
  const auto other = makeSource(8);

  const FloatImage<2> *                                 image = first->GetOutput();
  const MaskImage<2> *                                  mask = first->GetMask();
  itk::ImageRegionConstIteratorWithIndex<FloatImage<2>> it(image, image->GetBufferedRegion());
  size_t                                                differences = 0;
  double                                                sum = 0.0;
  double                                                sumOfSquares = 0.0;
  size_t                                                count = 0;
  for (; !it.IsAtEnd(); ++it)
  {
    ASSERT_EQ(it.Get(), again->GetOutput()->GetPixel(it.GetIndex()));
    differences += (it.Get() != other->GetOutput()->GetPixel(it.GetIndex())) ? 1 : 0;
    if (mask->GetPixel(it.GetIndex()) == 0)
    {
      sum += it.Get();
      sumOfSquares += it.Get() * it.Get();
      ++count;
    }
  }
  EXPECT_GT(differences, image->GetBufferedRegion().GetNumberOfPixels() / 2);
  const double mean = sum / count;
  const double sampleDeviation = std::sqrt((sumOfSquares - count * mean * mean) / (count - 1));
  EXPECT_NEAR(mean, 50.0, 0.5);
  EXPECT_NEAR(sampleDeviation, deviation, 0.05 * deviation);
}

TEST(PhantomImageSource, IntegerOutputIsRoundedAndClampedNotWrapped)
{
  using ImageType = itk::Image<unsigned char, 2>;
  auto source = itk::PhantomImageSource<ImageType>::New();
  source->SetShape(Shape2::Ball(P2(32.0, 32.0), 20.0));
  source->SetInsideValue(250.0);
  source->SetOutsideValue(5.0);
  source->SetNoiseStandardDeviation(10.0);
  source->SetRandomSeed(3);
  source->Update();
  size_t                                            saturatedHigh = 0;
  size_t                                            saturatedLow = 0;
  itk::ImageRegionConstIteratorWithIndex<ImageType> it(source->GetOutput(), source->GetOutput()->GetBufferedRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    if (source->GetMask()->GetPixel(it.GetIndex()) != 0)
    {
      ASSERT_GT(it.Get(), 150) << "a wrapped value at " << it.GetIndex();
      saturatedHigh += (it.Get() == 255) ? 1 : 0;
    }
    else
    {
      ASSERT_LT(it.Get(), 100) << "a wrapped value at " << it.GetIndex();
      saturatedLow += (it.Get() == 0) ? 1 : 0;
    }
  }
  EXPECT_GT(saturatedHigh, 100u);
  EXPECT_GT(saturatedLow, 100u);
}

TEST(PhantomImageSource, BadParametersThrow)
{
  auto source = FloatSource<2>::New();
  EXPECT_THROW(source->Update(), itk::ExceptionObject); // no shape
  try
  {
    source->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    EXPECT_NE(std::string(error.GetDescription()).find("Shape"), std::string::npos) << error.GetDescription();
  }

  source->SetShape(Shape2::Ball(P2(5, 5), 3.0));
  source->SetSize({ { 16, 0 } });
  EXPECT_THROW(source->Update(), itk::ExceptionObject);
  source->SetSize({ { 16, 16 } });
  EXPECT_NO_THROW(source->Update());

  source->SetSpacing(MakeVector<2>({ 1.0, 0.0 }));
  EXPECT_THROW(source->Update(), itk::ExceptionObject);
  source->SetSpacing(MakeVector<2>({ 1.0, 1.0 }));

  auto sheared = source->GetDirection();
  sheared(0, 1) = 0.5;
  source->SetDirection(sheared);
  EXPECT_THROW(source->Update(), itk::ExceptionObject);
  source->SetDirection(Rotation2D(0.3));

  source->SetBlurSigma(-1.0);
  EXPECT_THROW(source->Update(), itk::ExceptionObject);
  source->SetBlurSigma(0.0);
  source->SetNoiseStandardDeviation(-2.0);
  EXPECT_THROW(source->Update(), itk::ExceptionObject);
  source->SetNoiseStandardDeviation(0.0);
  EXPECT_NO_THROW(source->Update());
}

TEST(PhantomImageSource, PrintSelfShowsTheParameters)
{
  auto source = FloatSource<2>::New();
  source->SetShape(Shape2::Ball(P2(5, 5), 3.0));
  source->SetBlurSigma(1.5);
  std::ostringstream printed;
  source->Print(printed);
  for (const char * word : { "Size",
                             "Spacing",
                             "Origin",
                             "Direction",
                             "Shape",
                             "Ball",
                             "InsideValue",
                             "OutsideValue",
                             "BlurSigma: 1.5",
                             "NoiseStandardDeviation",
                             "RandomSeed" })
  {
    EXPECT_NE(printed.str().find(word), std::string::npos) << word;
  }
}

// ---------------------------------------------------------------------------------------------------------
// PhantomShapeCatalogue
// ---------------------------------------------------------------------------------------------------------

// Boxes that are neither square nor at the origin, so that scaling and centring are exercised.
const Point2  boxOrigin2 = P2(-30.0, 12.0);
const Vector2 boxExtent2 = MakeVector<2>({ 120.0, 80.0 });
const Point3  boxOrigin3 = P3(5.0, -10.0, 20.0);
const Vector3 boxExtent3 = MakeVector<3>({ 90.0, 110.0, 100.0 });

TEST(PhantomShapeCatalogue, NamesAndDimensions)
{
  EXPECT_EQ(Catalogue2::Names(),
            (std::vector<std::string>{ "Blobs", "Annulus", "SpiralTube", "ShapeWithHoles", "NarrowProtrusions" }));
  EXPECT_EQ(Catalogue3::Names(),
            (std::vector<std::string>{ "Sphere", "Blobs", "Torus", "LinkedRings", "BranchingTubes" }));
  for (const std::string & name : Catalogue2::Names())
  {
    EXPECT_EQ(Catalogue2::ByName(name, boxOrigin2, boxExtent2).name, name);
  }
  try
  {
    Catalogue2::ByName("Torus", boxOrigin2, boxExtent2);
    FAIL() << "no exception";
  }
  catch (const itk::ExceptionObject & error)
  {
    EXPECT_NE(std::string(error.GetDescription()).find("SpiralTube"), std::string::npos) << error.GetDescription();
  }
  EXPECT_THROW(Catalogue3::ByName("Annulus", boxOrigin3, boxExtent3), itk::ExceptionObject);
  EXPECT_THROW(Catalogue2::Torus(boxOrigin2, boxExtent2), itk::ExceptionObject);
  EXPECT_THROW(Catalogue3::SpiralTube(boxOrigin3, boxExtent3), itk::ExceptionObject);
  EXPECT_THROW(Catalogue2::Annulus(boxOrigin2, MakeVector<2>({ 10.0, 0.0 })), itk::ExceptionObject);
}

TEST(PhantomShapeCatalogue, TopologyOf2DPhantomsMatchesTheirDescription)
{
  // At 1% of the extent per pixel, the thinnest parts (4%) are still 4 pixels wide.
  for (const unsigned int resolution : { 100u, 200u })
  {
    for (const std::string & name : Catalogue2::Names())
    {
      const auto phantom = Catalogue2::ByName(name, boxOrigin2, boxExtent2);
      const auto mask = RasterizeInBox<2>(phantom.shape, boxOrigin2, boxExtent2, resolution);
      EXPECT_EQ(CountForegroundComponents<2>(mask), phantom.components) << name << " at " << resolution;
      EXPECT_EQ(CountEnclosedBackgroundComponents<2>(mask), phantom.holes) << name << " at " << resolution;
    }
  }
}

TEST(PhantomShapeCatalogue, TopologyOf3DPhantomsMatchesTheirDescription)
{
  for (const std::string & name : Catalogue3::Names())
  {
    const auto         phantom = Catalogue3::ByName(name, boxOrigin3, boxExtent3);
    const auto         mask = RasterizeInBox<3>(phantom.shape, boxOrigin3, boxExtent3, 80);
    const unsigned int components = CountForegroundComponents<3>(mask);
    EXPECT_EQ(components, phantom.components) << name;
    EXPECT_EQ(CountEnclosedBackgroundComponents<3>(mask), 0u) << name << " has a cavity";
    const long genus = static_cast<long>(components) - VoxelEulerCharacteristic(mask);
    EXPECT_EQ(genus, static_cast<long>(phantom.holes)) << name;
  }
}

TEST(PhantomShapeCatalogue, ExactMeasuresAgreeWithTheMasks)
{
  std::set<std::string> known;
  for (const std::string & name : Catalogue2::Names())
  {
    const auto phantom = Catalogue2::ByName(name, boxOrigin2, boxExtent2);
    if (!std::isnan(phantom.shape->ExactMeasure()))
    {
      known.insert(name);
      const auto mask = RasterizeInBox<2>(phantom.shape, boxOrigin2, boxExtent2, 200);
      EXPECT_NEAR(CountInside<2>(mask) * PixelMeasure<2>(mask),
                  phantom.shape->ExactMeasure(),
                  0.01 * phantom.shape->ExactMeasure())
        << name;
    }
  }
  EXPECT_EQ(known, (std::set<std::string>{ "Annulus", "ShapeWithHoles" }));
  for (const char * name : { "Sphere", "Torus" })
  {
    const auto phantom = Catalogue3::ByName(name, boxOrigin3, boxExtent3);
    const auto mask = RasterizeInBox<3>(phantom.shape, boxOrigin3, boxExtent3, 80);
    EXPECT_NEAR(
      CountInside<3>(mask) * PixelMeasure<3>(mask), phantom.shape->ExactMeasure(), 0.01 * phantom.shape->ExactMeasure())
      << name;
  }
}

/** Checks that no point of the box closer than 8% of the extent to a side is inside the shape: samples on
 * a grid of `steps` per axis, reaching one step into the interior so that every point of the margin lies
 * within half a cell diagonal of a sample, and requires each sample to be outside by more than that half
 * diagonal (Evaluate() is 1-Lipschitz). */
template <unsigned int VDimension>
void
ExpectMarginIsEmpty(const std::string &                     name,
                    const itk::PhantomShape<VDimension> *   shape,
                    const itk::Point<double, VDimension> &  origin,
                    const itk::Vector<double, VDimension> & extent,
                    unsigned int                            steps)
{
  constexpr double margin = 0.08;
  double           halfDiagonal = 0.0;
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    halfDiagonal += std::pow(0.5 * extent[axis] / steps, 2);
  }
  halfDiagonal = std::sqrt(halfDiagonal);

  std::array<unsigned int, VDimension> counter{};
  size_t                               checked = 0;
  double                               closest = std::numeric_limits<double>::infinity();
  while (true)
  {
    bool                           inMargin = false;
    itk::Point<double, VDimension> point;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      const double fraction = static_cast<double>(counter[axis]) / steps;
      point[axis] = origin[axis] + fraction * extent[axis];
      inMargin = inMargin || fraction < margin + 1.0 / steps || fraction > 1.0 - margin - 1.0 / steps;
    }
    if (inMargin)
    {
      closest = std::min(closest, shape->Evaluate(point));
      ++checked;
    }
    unsigned int axis = 0;
    while (axis < VDimension && ++counter[axis] > steps)
    {
      counter[axis] = 0;
      ++axis;
    }
    if (axis == VDimension)
    {
      break;
    }
  }
  EXPECT_GT(checked, 0u);
  EXPECT_GT(closest, halfDiagonal) << name << " comes within " << closest << " of its margin";
}

TEST(PhantomShapeCatalogue, EveryShapeKeepsAnEightPercentMargin)
{
  for (const std::string & name : Catalogue2::Names())
  {
    ExpectMarginIsEmpty<2>(name, Catalogue2::ByName(name, boxOrigin2, boxExtent2).shape, boxOrigin2, boxExtent2, 400);
    // A box taller than wide, too.
    const Vector2 tall = MakeVector<2>({ 50.0, 170.0 });
    ExpectMarginIsEmpty<2>(name, Catalogue2::ByName(name, boxOrigin2, tall).shape, boxOrigin2, tall, 400);
  }
  for (const std::string & name : Catalogue3::Names())
  {
    ExpectMarginIsEmpty<3>(name, Catalogue3::ByName(name, boxOrigin3, boxExtent3).shape, boxOrigin3, boxExtent3, 120);
  }
}

TEST(PhantomShapeCatalogue, ProtrusionsAreThinButResolvable)
{
  // The fingers of NarrowProtrusions are 4% of the extent wide: a point 1.5% off a finger's centre line
  // is inside, a point 2.5% off is outside.
  const auto   shape = Catalogue2::NarrowProtrusions(P2(0.0, 0.0), MakeVector<2>({ 100.0, 100.0 })).shape;
  const double alongFinger = 80.0; // beyond the disk (radius 20 about 50), before the tip (90)
  EXPECT_TRUE(shape->IsInside(P2(alongFinger, 50.0 + 1.5)));
  EXPECT_FALSE(shape->IsInside(P2(alongFinger, 50.0 + 2.5)));
  EXPECT_TRUE(shape->IsInside(P2(50.0 - 1.5, 100.0 - alongFinger)));
  EXPECT_FALSE(shape->IsInside(P2(50.0 - 2.5, 100.0 - alongFinger)));
  EXPECT_NEAR(shape->Evaluate(P2(alongFinger, 50.0)), -2.0, 1e-12);
}

} // namespace
