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

// The parameter table (itk::TSurfaceParameters) and the filters that use it: each member starts at its entry's
// default, and each filter rejects a value just outside its entry's range and accepts its bounds.

#include "itkImageRegionIteratorWithIndex.h"
#include "itkTSurfaceEdgePotentialImageFilter.h"
#include "itkTSurfaceImageToMeshFilter.h"
#include "itkTSurfaceInflationSpeedImageFilter.h"
#include "itkTSurfaceParameters.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace
{

using Parameters = itk::TSurfaceParameters;
using Id = itk::TSurfaceParameters::Id;
using Image2 = itk::Image<float, 2>;
using MeshFilter = itk::TSurfaceImageToMeshFilter<Image2>;
using EdgeFilter = itk::TSurfaceEdgePotentialImageFilter<Image2>;
using SpeedFilter = itk::TSurfaceInflationSpeedImageFilter<Image2>;

/** A 24 x 24 image, 1 inside a disc of radius 6 around (12, 12) and 0 elsewhere, with spacing `spacing`. */
Image2::Pointer
DiscImage(double spacing = 1.0)
{
  auto image = Image2::New();
  image->SetRegions(Image2::SizeType{ { 24, 24 } });
  image->SetSpacing(spacing);
  image->Allocate();
  for (itk::ImageRegionIteratorWithIndex<Image2> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const double dx = it.GetIndex()[0] - 12.0, dy = it.GetIndex()[1] - 12.0;
    it.Set(dx * dx + dy * dy <= 36.0 ? 1.0f : 0.0f);
  }
  return image;
}

/** How a test reaches one parameter of a filter by its table entry. */
template <typename TFilter>
struct Accessor
{
  Id                                     Identifier;
  std::function<double(const TFilter &)> Get;
  std::function<void(TFilter &, double)> Set;
};

#define TSURFACES_ACCESSOR(Filter, Name, Type)                                                                         \
  Accessor<Filter>                                                                                                     \
  {                                                                                                                    \
    Id::Name, [](const Filter & f) { return static_cast<double>(f.Get##Name()); },                                     \
      [](Filter & f, double value) { f.Set##Name(static_cast<Type>(value)); }                                          \
  }

std::vector<Accessor<MeshFilter>>
MeshFilterAccessors()
{
  return { TSURFACES_ACCESSOR(MeshFilter, SeedRadius, double),
           TSURFACES_ACCESSOR(MeshFilter, CellSize, double),
           TSURFACES_ACCESSOR(MeshFilter, EdgeWeight, double),
           TSURFACES_ACCESSOR(MeshFilter, InflationWeight, double),
           TSURFACES_ACCESSOR(MeshFilter, Tension, double),
           TSURFACES_ACCESSOR(MeshFilter, Rigidity, double),
           TSURFACES_ACCESSOR(MeshFilter, Damping, double),
           TSURFACES_ACCESSOR(MeshFilter, TimeStep, double),
           TSURFACES_ACCESSOR(MeshFilter, StepsPerDeformation, unsigned int),
           TSURFACES_ACCESSOR(MeshFilter, NumberOfResolutionLevels, unsigned int),
           TSURFACES_ACCESSOR(MeshFilter, FreezingTemperature, unsigned int),
           TSURFACES_ACCESSOR(MeshFilter, RefinedFreezingTemperature, unsigned int),
           TSURFACES_ACCESSOR(MeshFilter, MaximumDeformations, unsigned int),
           TSURFACES_ACCESSOR(MeshFilter, PreserveTopology, bool),
           TSURFACES_ACCESSOR(MeshFilter, EdgeStoppedRetreat, bool),
           TSURFACES_ACCESSOR(MeshFilter, RetreatFadingPower, double),
           TSURFACES_ACCESSOR(MeshFilter, OpposingEdgeForceAlongNormal, bool),
           TSURFACES_ACCESSOR(MeshFilter, ScaleInvariantRigidity, bool) };
}

std::vector<Accessor<SpeedFilter>>
SpeedFilterAccessors()
{
  return { TSURFACES_ACCESSOR(SpeedFilter, Mean, double),
           TSURFACES_ACCESSOR(SpeedFilter, StandardDeviation, double),
           TSURFACES_ACCESSOR(SpeedFilter, K, double),
           TSURFACES_ACCESSOR(SpeedFilter, Threshold, double),
           TSURFACES_ACCESSOR(SpeedFilter, SmoothingSigma, double),
           TSURFACES_ACCESSOR(SpeedFilter, SmoothWidth, double),
           TSURFACES_ACCESSOR(SpeedFilter, AdaptiveStatisticsRadius, double) };
}

std::vector<Accessor<EdgeFilter>>
EdgeFilterAccessors()
{
  return { TSURFACES_ACCESSOR(EdgeFilter, Sigma, double), TSURFACES_ACCESSOR(EdgeFilter, NormalizeForce, bool) };
}

/** Values just outside the range of `id` that a filter member of type unsigned int or double can hold. */
std::vector<double>
ValuesOutsideTheRange(Id id, bool unsignedMember)
{
  const auto &        entry = Parameters::Get(id);
  std::vector<double> values;
  if (std::isfinite(entry.Minimum))
  {
    const double below = entry.MinimumIncluded ? entry.Minimum - (unsignedMember ? 1.0 : 1e-3) : entry.Minimum;
    if (!unsignedMember || below >= 0.0)
    {
      values.push_back(below);
    }
  }
  if (std::isfinite(entry.Maximum))
  {
    values.push_back(entry.MaximumIncluded ? entry.Maximum * 1.5 + 1.0 : entry.Maximum);
  }
  return values;
}

/** A mesh filter that runs on the disc image (few deformation steps, one grid). */
MeshFilter::Pointer
RunnableMeshFilter(const Image2 * speed)
{
  auto filter = MeshFilter::New();
  filter->SetInput(speed);
  MeshFilter::PointType centre;
  centre.Fill(12.0);
  filter->SetSeedPoints({ centre });
  return filter;
}

} // namespace

TEST(TSurfaceParameters, EveryNameAndFilterIsGivenAndFlagsAreUnique)
{
  std::vector<std::string> flags;
  for (const auto & entry : Parameters::Table())
  {
    EXPECT_NE(std::string(entry.Name), "");
    EXPECT_NE(std::string(entry.Filter), "");
    EXPECT_NE(std::string(entry.Meaning), "");
    if (entry.Flag[0] != '\0')
    {
      EXPECT_EQ(std::count(flags.begin(), flags.end(), entry.Flag), 0) << entry.Flag;
      flags.emplace_back(entry.Flag);
    }
    EXPECT_TRUE(Parameters::Admits(entry.Identifier, entry.Default)) << entry.Name;
  }
}

TEST(TSurfaceParameters, FormatsNumbersAsTheDocumentsDo)
{
  EXPECT_EQ(Parameters::FormatNumber(0.2), "0.2");
  EXPECT_EQ(Parameters::FormatNumber(2000.0), "2000");
  EXPECT_EQ(Parameters::FormatNumber(1e6), "1e6");
  EXPECT_EQ(Parameters::FormatNumber(1e30), "1e30");
  EXPECT_EQ(Parameters::FormatNumber(1e-6), "1e-6");
  EXPECT_EQ(Parameters::RangeText(Id::InflationWeight), "(0, 10]");
  EXPECT_EQ(Parameters::RangeText(Id::Mean), "any finite number");
  EXPECT_EQ(Parameters::RangeText(Id::SmoothWidth), "[0, inf)");
  EXPECT_EQ(Parameters::OutOfRangeMessage(Id::EdgeWeight, 12.0), "EdgeWeight (p) must lie in [0, 10]; got 12");
}

TEST(TSurfaceParameters, MembersStartAtTheTableDefaults)
{
  const auto mesh = MeshFilter::New();
  for (const auto & accessor : MeshFilterAccessors())
  {
    EXPECT_EQ(accessor.Get(*mesh), Parameters::Default(accessor.Identifier))
      << Parameters::Get(accessor.Identifier).Name;
  }
  const auto speed = SpeedFilter::New();
  for (const auto & accessor : SpeedFilterAccessors())
  {
    EXPECT_EQ(accessor.Get(*speed), Parameters::Default(accessor.Identifier))
      << Parameters::Get(accessor.Identifier).Name;
  }
  const auto edge = EdgeFilter::New();
  for (const auto & accessor : EdgeFilterAccessors())
  {
    EXPECT_EQ(accessor.Get(*edge), Parameters::Default(accessor.Identifier))
      << Parameters::Get(accessor.Identifier).Name;
  }
}

TEST(TSurfaceParameters, TheMeshFilterRejectsEveryValueOutsideTheTable)
{
  const auto speed = DiscImage();
  speed->FillBuffer(1.0f);
  for (const auto & accessor : MeshFilterAccessors())
  {
    const auto & entry = Parameters::Get(accessor.Identifier);
    if (entry.ValueKind == Parameters::Kind::Switch)
    {
      continue;
    }
    const bool unsignedMember = entry.ValueKind == Parameters::Kind::WholeNumber;
    for (const double value : ValuesOutsideTheRange(accessor.Identifier, unsignedMember))
    {
      auto filter = RunnableMeshFilter(speed);
      accessor.Set(*filter, value);
      try
      {
        filter->Update();
        ADD_FAILURE() << entry.Name << " = " << value << " was accepted";
      }
      catch (const itk::ExceptionObject & error)
      {
        EXPECT_NE(std::string(error.GetDescription()).find(Parameters::OutOfRangeMessage(accessor.Identifier, value)),
                  std::string::npos)
          << error.GetDescription();
      }
    }
  }
}

TEST(TSurfaceParameters, TheSpeedFilterRejectsEveryValueOutsideTheTable)
{
  const auto image = DiscImage();
  for (const auto & accessor : SpeedFilterAccessors())
  {
    for (const double value : ValuesOutsideTheRange(accessor.Identifier, false))
    {
      auto filter = SpeedFilter::New();
      filter->SetInput(image);
      accessor.Set(*filter, value);
      EXPECT_THROW(filter->Update(), itk::ExceptionObject)
        << Parameters::Get(accessor.Identifier).Name << " = " << value;
    }
  }
  // The statistics model's parameters do not concern the threshold model.
  auto filter = SpeedFilter::New();
  filter->SetInput(image);
  filter->SetIntensityModel(SpeedFilter::IntensityModel::Threshold);
  filter->SetK(0.0);
  filter->SetStandardDeviation(0.0);
  EXPECT_NO_THROW(filter->Update());
}

TEST(TSurfaceParameters, AnEdgeSigmaOfZeroIsTheSmallestSpacing)
{
  const auto image = DiscImage(0.5);
  auto       automatic = EdgeFilter::New();
  automatic->SetInput(image);
  automatic->SetSigma(0.0);
  automatic->Update();
  auto given = EdgeFilter::New();
  given->SetInput(image);
  given->SetSigma(0.5);
  given->Update();
  const auto * a = automatic->GetPotential()->GetBufferPointer();
  const auto * b = given->GetPotential()->GetBufferPointer();
  EXPECT_TRUE(std::equal(a, a + 24 * 24, b));
  auto negative = EdgeFilter::New();
  negative->SetInput(image);
  negative->SetSigma(-1.0);
  EXPECT_THROW(negative->Update(), itk::ExceptionObject);
}
