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

// The fitting of superquadric cells (itkSuperquadricCellFitter.h): the generalised force of a uniform pressure
// against the derivatives of the closed-form area / volume, and the recovery of known cells from noisy phantoms
// through the module's own speed and edge filters, in physical space (non-unit spacing, rotated direction).

#include "itkPhantomImageSource.h"
#include "itkPhantomShape.h"
#include "itkPhantomSuperquadricImage.h"
#include "itkSuperquadricCellFitter.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"

#include "gtest/gtest.h"

#include <cmath>
#include <iostream>

namespace
{
template <unsigned int D>
using Fitter = itk::SuperquadricCellFitter<D>;
template <unsigned int D>
using Cell = itk::SuperquadricCell<D>;

double
SuperellipseArea(const Eigen::Matrix<double, 5, 1> & shape)
{
  const double eps = shape[2];
  return 4.0 * shape[0] * shape[1] * std::pow(std::tgamma(1.0 + 0.5 * eps), 2) / std::tgamma(1.0 + eps);
}

double
Beta(double x, double y)
{
  return std::tgamma(x) * std::tgamma(y) / std::tgamma(x + y);
}

/** The superellipsoid's volume, times (1 + t1 t2 / 5), the tapering's factor, exact for the ellipsoid only. */
double
TaperedVolume(const Eigen::Matrix<double, 8, 1> & shape)
{
  const double eps1 = shape[3], eps2 = shape[4];
  return 2.0 * shape[0] * shape[1] * shape[2] * eps1 * eps2 * Beta(0.5 * eps1 + 1.0, eps1) *
         Beta(0.5 * eps2, 0.5 * eps2) * (1.0 + shape[5] * shape[6] / 5.0);
}

template <unsigned int D>
typename itk::Image<float, D>::Pointer
UniformSpeed(double halfWidth)
{
  using ImageType = itk::Image<float, D>;
  auto                          image = ImageType::New();
  typename ImageType::SizeType  size;
  typename ImageType::PointType origin;
  size.Fill(static_cast<itk::SizeValueType>(2 * halfWidth + 1));
  origin.Fill(-halfWidth);
  image->SetRegions(typename ImageType::RegionType(size));
  image->SetOrigin(origin);
  image->Allocate();
  image->FillBuffer(1.0f);
  return image;
}

/** The generalised force of F = 1 (q = 1, no edge force) on the shape parameters, and d/dq of `measure` by
 * central differences of the closed form. */
template <unsigned int D, typename TMeasure>
void
ExpectPressureIsTheMeasureGradient(const Cell<D> &                   cell,
                                   unsigned int                      resolution,
                                   TMeasure                          measure,
                                   const std::vector<unsigned int> & checked,
                                   double                            tolerance)
{
  auto fitter = Fitter<D>::New();
  fitter->SetSpeedImage(UniformSpeed<D>(20.0));
  fitter->SetSkinResolution(resolution);
  typename Fitter<D>::CoordinateVectorType                              force;
  Eigen::Matrix<double, Fitter<D>::Coordinates, Fitter<D>::Coordinates> damping;
  fitter->GeneralizedForce(cell, force, damping);
  const auto shape = cell.GetShapeVector();
  // A uniform pressure neither moves nor turns a closed skin (to the sampling's accuracy: in 3D the torque is
  // taken at skin points off the flat elements).
  EXPECT_LT(force.template head<D + Cell<D>::RotationDegrees>().norm(), tolerance * measure(shape) / cell.GetScale());
  for (unsigned int k : checked)
  {
    auto         plus = shape, minus = shape;
    const double step = 1e-5;
    plus[k] += step;
    minus[k] -= step;
    const double expected = (measure(plus) - measure(minus)) / (2.0 * step);
    const double scale = measure(shape) / cell.GetScale();
    EXPECT_NEAR(force[D + Cell<D>::RotationDegrees + k], expected, tolerance * scale) << "shape parameter " << k;
  }
}

/** The speed and edge force of a phantom through the module's filters: the statistics model with k set so
 * that mu - k sigma lies halfway to the background, and the edge force at the scale of the spacing. */
template <unsigned int D>
struct ForceImages
{
  typename itk::Image<float, D>::Pointer                          speed;
  typename itk::Image<itk::CovariantVector<float, D>, D>::Pointer edge;
};

template <unsigned int D>
ForceImages<D>
MakeForces(const itk::Image<float, D> * image, double inside, double outside, double noise)
{
  using ImageType = itk::Image<float, D>;
  const double spacing = *std::min_element(image->GetSpacing().Begin(), image->GetSpacing().End());
  auto         speedFilter = itk::TSurfaceInflationSpeedImageFilter<ImageType>::New();
  speedFilter->SetInput(image);
  speedFilter->SetMean(inside);
  speedFilter->SetStandardDeviation(noise);
  speedFilter->SetK(0.5 * (inside - outside) / noise);
  speedFilter->SetSmoothingSigma(spacing);
  speedFilter->Update();
  auto edgeFilter = itk::TSurfaceEdgePotentialImageFilter<ImageType>::New();
  edgeFilter->SetInput(image);
  edgeFilter->SetSigma(spacing);
  edgeFilter->Update();
  return { speedFilter->GetOutput(), edgeFilter->GetOutput() };
}

template <unsigned int D>
typename itk::Image<float, D>::SpacingType
Spacing(const std::array<double, D> & values)
{
  typename itk::Image<float, D>::SpacingType spacing;
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    spacing[axis] = values[axis];
  }
  return spacing;
}

/** The angle between two axes, ignoring their sense. */
template <typename TVector>
double
AxisAngle(const TVector & a, const TVector & b)
{
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

/** For each axis of `truth`, the fitted axis nearest in direction: its semi-axis and the angle between them. */
template <unsigned int D>
void
ExpectSameAxes(const Cell<D> & truth, const Cell<D> & fitted, double lengthTolerance, double angleTolerance)
{
  const auto rotation = truth.GetRotation();
  const auto fittedRotation = fitted.GetRotation();
  for (unsigned int k = 0; k < D; ++k)
  {
    unsigned int best = 0;
    for (unsigned int j = 1; j < D; ++j)
    {
      if (AxisAngle(rotation.col(k).eval(), fittedRotation.col(j).eval()) <
          AxisAngle(rotation.col(k).eval(), fittedRotation.col(best).eval()))
      {
        best = j;
      }
    }
    const double angle = AxisAngle(rotation.col(k).eval(), fittedRotation.col(best).eval());
    std::cout << "  axis " << k << ": true " << truth.GetSemiAxes()[k] << ", fitted " << fitted.GetSemiAxes()[best]
              << ", angle " << angle * 180.0 / M_PI << " degrees" << std::endl;
    EXPECT_NEAR(fitted.GetSemiAxes()[best], truth.GetSemiAxes()[k], lengthTolerance) << "axis " << k;
    // The direction of a round cell's axes is arbitrary.
    if (std::abs(truth.GetSemiAxes().maxCoeff() - truth.GetSemiAxes().minCoeff()) > 0.1 * truth.GetScale())
    {
      EXPECT_LT(angle, angleTolerance) << "axis " << k;
    }
  }
}

template <unsigned int D>
typename itk::Image<float, D>::DirectionType
Oblique(double angle)
{
  typename itk::Image<float, D>::DirectionType direction;
  direction.SetIdentity();
  direction[0][0] = std::cos(angle);
  direction[0][1] = -std::sin(angle);
  direction[1][0] = std::sin(angle);
  direction[1][1] = std::cos(angle);
  return direction;
}

/** A phantom of `truth` on an oblique grid with spacing `spacing`, noise 10% of the contrast, its force images,
 * and the fit from a small ball off the true centre. */
template <unsigned int D>
Cell<D>
FitPhantom(const Cell<D> &                                    truth,
           const typename itk::Image<float, D>::SpacingType & spacing,
           unsigned int                                       voxels,
           const typename Cell<D>::VectorType &               seedOffset,
           bool                                               fitTapering)
{
  itk::PhantomSuperquadricImage<D> phantom;
  phantom.size.Fill(voxels);
  phantom.spacing = spacing;
  phantom.direction = Oblique<D>(0.35);
  // The grid's centre at the cell's centre: the origin is the centre minus the rotated half extent.
  typename itk::Image<float, D>::PointType origin;
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    origin[axis] = 0.0;
    for (unsigned int k = 0; k < D; ++k)
    {
      origin[axis] -= phantom.direction[axis][k] * 0.5 * (voxels - 1) * spacing[k];
    }
    origin[axis] += truth.GetCenter()[axis] + 1.3;
  }
  phantom.origin = origin;
  phantom.cells = { truth };
  phantom.noiseStandardDeviation = 15.0;
  const auto image = phantom.Make();
  const auto forces = MakeForces<D>(image, phantom.insideValue, phantom.outsideValue, 15.0);
  auto       fitter = Fitter<D>::New();
  fitter->SetSpeedImage(forces.speed);
  fitter->SetEdgeForceImage(forces.edge);
  fitter->SetFitTapering(fitTapering);
  fitter->SetFitBending(fitTapering);
  const double  spacingMin = *std::min_element(spacing.Begin(), spacing.End());
  const Cell<D> fitted = fitter->Fit(Cell<D>::Ball(truth.GetCenter() + seedOffset, 3.0 * spacingMin));
  std::cout << "truth  " << truth << "\nfitted " << fitted << "\n  after " << fitter->GetIterations()
            << " steps, last motion " << fitter->GetLastDisplacement() << std::endl;
  return fitted;
}
} // namespace

TEST(SuperquadricCellFitter, UniformPressureIsTheAreaGradient2D)
{
  Cell<2> cell;
  cell.SetCenter(Eigen::Vector2d(1.0, -2.0));
  cell.SetAngle(0.6);
  cell.SetSemiAxes(Eigen::Vector2d(6.0, 4.0));
  for (const double eps : { 0.4, 1.0, 1.6 })
  {
    cell.SetSquareness(Eigen::Matrix<double, 1, 1>(eps));
    cell.SetTapering(Eigen::Matrix<double, 1, 1>(0.3));
    cell.SetBending(0.4);
    // Semi-axes and squareness change the area as the Gamma formula says; tapering and bending keep it.
    ExpectPressureIsTheMeasureGradient<2>(cell, 3000, SuperellipseArea, { 0, 1, 2, 3, 4 }, 2e-3);
  }
}

TEST(SuperquadricCellFitter, UniformPressureIsTheVolumeGradient3D)
{
  Cell<3> cell;
  cell.SetCenter(Eigen::Vector3d(1.0, -2.0, 0.5));
  cell.SetQuaternion(Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1.0, -1.0, 2.0).normalized())));
  cell.SetSemiAxes(Eigen::Vector3d(5.0, 4.0, 7.0));
  // A superellipsoid without tapering: semi-axes and both squareness parameters against the Beta formula.
  cell.SetSquareness(Eigen::Vector2d(0.7, 1.3));
  ExpectPressureIsTheMeasureGradient<3>(cell, 160, TaperedVolume, { 0, 1, 2, 3, 4, 7 }, 5e-3);
  // The tapered, bent ellipsoid: dV/dt1 = V t2 / 5, dV/dt2 = V t1 / 5, and the bend keeps the volume.
  cell.SetSquareness(Eigen::Vector2d(1.0, 1.0));
  cell.SetTapering(Eigen::Vector2d(0.3, -0.4));
  cell.SetBending(0.5);
  ExpectPressureIsTheMeasureGradient<3>(cell, 160, TaperedVolume, { 0, 1, 2, 5, 6, 7 }, 5e-3);
}

TEST(SuperquadricCellFitter, RecoversADisk2D)
{
  Cell<2>       truth = Cell<2>::Ball(Eigen::Vector2d(10.0, -5.0), 14.0);
  const Cell<2> fitted = FitPhantom<2>(truth, Spacing<2>({ 0.8, 1.1 }), 48, Eigen::Vector2d(3.0, -2.0), false);
  EXPECT_LT((fitted.GetCenter() - truth.GetCenter()).norm(), 0.3);
  ExpectSameAxes<2>(truth, fitted, 0.4, 0.0);
  EXPECT_NEAR(fitted.GetSquareness()[0], 1.0, 0.1);
}

TEST(SuperquadricCellFitter, RecoversARotatedEllipse2D)
{
  Cell<2> truth;
  truth.SetCenter(Eigen::Vector2d(-4.0, 7.0));
  truth.SetAngle(0.5);
  truth.SetSemiAxes(Eigen::Vector2d(9.0, 18.0));
  const Cell<2> fitted = FitPhantom<2>(truth, Spacing<2>({ 0.9, 1.2 }), 44, Eigen::Vector2d(2.0, 3.0), false);
  EXPECT_LT((fitted.GetCenter() - truth.GetCenter()).norm(), 0.5);
  ExpectSameAxes<2>(truth, fitted, 0.5, 2.0 * M_PI / 180.0);
  EXPECT_NEAR(fitted.GetSquareness()[0], 1.0, 0.1);
}

TEST(SuperquadricCellFitter, RecoversARotatedRoundedBox2D)
{
  Cell<2> truth;
  truth.SetCenter(Eigen::Vector2d(3.0, 2.0));
  truth.SetAngle(-0.9);
  truth.SetSemiAxes(Eigen::Vector2d(16.0, 10.0));
  truth.SetSquareness(Eigen::Matrix<double, 1, 1>(0.3));
  const Cell<2> fitted = FitPhantom<2>(truth, Spacing<2>({ 1.1, 0.8 }), 48, Eigen::Vector2d(-2.0, 1.0), false);
  EXPECT_LT((fitted.GetCenter() - truth.GetCenter()).norm(), 0.5);
  ExpectSameAxes<2>(truth, fitted, 0.5, 2.0 * M_PI / 180.0);
  EXPECT_NEAR(fitted.GetSquareness()[0], 0.3, 0.1);
}

TEST(SuperquadricCellFitter, RecoversATaperedBentCell2D)
{
  Cell<2> truth;
  truth.SetCenter(Eigen::Vector2d(1.0, -1.0));
  truth.SetAngle(0.3);
  truth.SetSemiAxes(Eigen::Vector2d(7.0, 20.0));
  truth.SetSquareness(Eigen::Matrix<double, 1, 1>(0.7));
  truth.SetTapering(Eigen::Matrix<double, 1, 1>(0.4));
  truth.SetBending(0.5);
  const Cell<2> fitted = FitPhantom<2>(truth, Spacing<2>({ 0.9, 1.0 }), 52, Eigen::Vector2d(1.0, 2.0), true);
  EXPECT_LT((fitted.GetCenter() - truth.GetCenter()).norm(), 0.8);
  ExpectSameAxes<2>(truth, fitted, 0.8, 3.0 * M_PI / 180.0);
  EXPECT_NEAR(fitted.GetSquareness()[0], 0.7, 0.15);
  // The fit may come out turned by half a turn, the same shape with x -> -x and y -> -y: the taper and the bend
  // then both change sign, so they are compared in the sense of the true main axis.
  const double sense = fitted.GetRotation().col(1).dot(truth.GetRotation().col(1)) > 0.0 ? 1.0 : -1.0;
  EXPECT_NEAR(sense * fitted.GetTapering()[0], 0.4, 0.1);
  EXPECT_NEAR(sense * fitted.GetBending(), 0.5, 0.1);
}

TEST(SuperquadricCellFitter, RecoversARotatedEllipsoid3D)
{
  Cell<3> truth;
  truth.SetCenter(Eigen::Vector3d(2.0, -3.0, 1.0));
  truth.SetQuaternion(Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1.0, 2.0, 0.5).normalized())));
  truth.SetSemiAxes(Eigen::Vector3d(6.0, 9.0, 13.0));
  const Cell<3> fitted =
    FitPhantom<3>(truth, Spacing<3>({ 1.0, 1.2, 0.9 }), 34, Eigen::Vector3d(1.0, -1.0, 1.5), false);
  EXPECT_LT((fitted.GetCenter() - truth.GetCenter()).norm(), 0.6);
  ExpectSameAxes<3>(truth, fitted, 0.6, 3.0 * M_PI / 180.0);
  EXPECT_NEAR(fitted.GetSquareness()[0], 1.0, 0.15);
  EXPECT_NEAR(fitted.GetSquareness()[1], 1.0, 0.15);
}

TEST(SuperquadricCellFitter, RecoversARotatedRoundedBox3D)
{
  Cell<3> truth;
  truth.SetCenter(Eigen::Vector3d(-1.0, 2.0, 0.0));
  truth.SetQuaternion(Eigen::Quaterniond(Eigen::AngleAxisd(-0.5, Eigen::Vector3d(0.3, -1.0, 1.0).normalized())));
  truth.SetSemiAxes(Eigen::Vector3d(7.0, 9.0, 12.0));
  truth.SetSquareness(Eigen::Vector2d(0.4, 0.4));
  const Cell<3> fitted =
    FitPhantom<3>(truth, Spacing<3>({ 1.1, 0.9, 1.0 }), 34, Eigen::Vector3d(-1.0, 1.0, 1.0), false);
  EXPECT_LT((fitted.GetCenter() - truth.GetCenter()).norm(), 0.6);
  ExpectSameAxes<3>(truth, fitted, 0.6, 3.0 * M_PI / 180.0);
  EXPECT_NEAR(fitted.GetSquareness()[0], 0.4, 0.12);
  EXPECT_NEAR(fitted.GetSquareness()[1], 0.4, 0.12);
}

// An independent phantom: the test support's axis-aligned box (PhantomImageSource, its own rasteriser, voxel
// centres, no partial volume) on an oblique grid. The fit is a nearly square cell with the box's half-extents.
TEST(SuperquadricCellFitter, RecoversABoxOfThePhantomSource2D)
{
  using Source = itk::PhantomImageSource<itk::Image<float, 2>>;
  using Shape = itk::PhantomShape<2>;
  Shape::PointType lowest, highest;
  lowest[0] = -14.0;
  lowest[1] = -8.0;
  highest[0] = 14.0;
  highest[1] = 8.0;
  auto source = Source::New();
  source->SetShape(Shape::Box(lowest, highest));
  itk::Size<2> size = { { 56, 48 } };
  source->SetSize(size);
  source->SetSpacing(Spacing<2>({ 0.7, 0.9 }));
  source->SetDirection(Oblique<2>(0.4));
  Source::PointType origin;
  origin[0] = -10.0;
  origin[1] = -28.0;
  source->SetOrigin(origin);
  source->SetInsideValue(200.0);
  source->SetOutsideValue(50.0);
  source->SetNoiseStandardDeviation(15.0);
  source->Update();
  const auto forces = MakeForces<2>(source->GetOutput(), 200.0, 50.0, 15.0);
  auto       fitter = Fitter<2>::New();
  fitter->SetSpeedImage(forces.speed);
  fitter->SetEdgeForceImage(forces.edge);
  fitter->SetFitTapering(false);
  fitter->SetFitBending(false);
  const Cell<2> fitted = fitter->Fit(Cell<2>::Ball(Eigen::Vector2d(2.0, -1.0), 2.1));
  std::cout << "fitted " << fitted << std::endl;
  Cell<2> truth;
  truth.SetSemiAxes(Eigen::Vector2d(14.0, 8.0));
  EXPECT_LT(fitted.GetCenter().norm(), 0.5);
  // Voxel centres inside the box: the digital box is up to a voxel short of the true one.
  ExpectSameAxes<2>(truth, fitted, 0.7, 2.0 * M_PI / 180.0);
  EXPECT_LT(fitted.GetSquareness()[0], 0.35);
}

TEST(SuperquadricCellFitter, BadInputGivesOneClearError)
{
  auto fitter = Fitter<2>::New();
  auto expectError = [&fitter](const Cell<2> & cell, const char * words) {
    try
    {
      fitter->Fit(cell);
      ADD_FAILURE() << "no error; expected one with '" << words << "'";
    }
    catch (const itk::ExceptionObject & error)
    {
      EXPECT_NE(std::string(error.GetDescription()).find(words), std::string::npos) << error.GetDescription();
    }
  };
  const Cell<2> ball = Cell<2>::Ball(Eigen::Vector2d(0.0, 0.0), 3.0);
  expectError(ball, "needs an inflation speed image");
  fitter->SetSpeedImage(UniformSpeed<2>(10.0));
  expectError(Cell<2>::Ball(Eigen::Vector2d(40.0, 0.0), 3.0), "outside the image");
  expectError(Cell<2>::Ball(Eigen::Vector2d(0.0, 0.0), -3.0), "semi-axes must be positive");
  fitter->SetMaximumTapering(1.5);
  expectError(ball, "maximum tapering < 1");
}

// Growth, then every parameter, stays within the bounds: a cell in a uniform speed grows to the largest
// semi-axis allowed and no further.
TEST(SuperquadricCellFitter, ParametersStayWithinTheirBounds)
{
  auto fitter = Fitter<2>::New();
  fitter->SetSpeedImage(UniformSpeed<2>(30.0));
  fitter->SetMaximumSemiAxis(9.0);
  fitter->SetMaximumIterations(300);
  const Cell<2> fitted = fitter->Fit(Cell<2>::Ball(Eigen::Vector2d(0.0, 0.0), 3.0));
  EXPECT_LE(fitted.GetSemiAxes().maxCoeff(), 9.0);
  EXPECT_NEAR(fitted.GetSemiAxes().minCoeff(), 9.0, 1e-6);
  EXPECT_LE(fitted.GetSquareness()[0], 2.0);
  EXPECT_GE(fitted.GetSquareness()[0], 0.1);
  EXPECT_LE(std::abs(fitted.GetTapering()[0]), 0.8);
  EXPECT_LE(std::abs(fitted.GetBending()), 1.2);
}
