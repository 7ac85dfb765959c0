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

// The mesh files' number text of tools/common/TSurfacesNumberText.h: the same characters as std::to_chars (and so
// as printf's "%.*g" and an ostream with that precision), which the files were written with before.

#include "TSurfacesNumberText.h"

#include "gtest/gtest.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{

template <int VPrecision>
std::string
Expected(double value)
{
  char text[64];
  return std::string(text, std::to_chars(text, text + sizeof(text), value, std::chars_format::general, VPrecision).ptr);
}

template <int VPrecision>
std::string
Written(double value)
{
  char text[64];
  return std::string(text, tsurfaces::GeneralNumberText<VPrecision>(text, value));
}

/** Coordinates of every scale, decimal numbers (ties among them), whole numbers, neighbours of powers of ten and
 * random bit patterns, from a fixed seed. */
std::vector<double>
Samples()
{
  std::vector<double>                    values{ 0.0,
                              -0.0,
                              1.0,
                              -1.0,
                              0.1,
                              0.5,
                              2.5,
                              1e-4,
                              1e-5,
                              9.99999999999e-5,
                              1e11,
                              1e12,
                              999999999999.0,
                              999999999999.5,
                              123456.5,
                              0.0001234567890125,
                              1e15,
                              1e16,
                              330.0,
                              std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity(),
                              std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::denorm_min() };
  std::mt19937_64                        random(20261217);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 400000; ++i)
  {
    double value = 0.0;
    switch (i % 7)
    {
      case 0:
        value = unit(random) * 330.0;
        break;
      case 1:
        value = (unit(random) - 0.5) * std::pow(10.0, static_cast<int>(random() % 40) - 20);
        break;
      case 2:
      {
        const std::uint64_t bits = random();
        std::memcpy(&value, &bits, sizeof(value));
        break;
      }
      case 3:
        value = static_cast<double>(static_cast<std::int64_t>(random() % 2000000000000000ull) - 1000000000000000ll) /
                std::pow(10.0, static_cast<int>(random() % 18));
        break;
      case 4:
        value = static_cast<double>(random() % 100000000000000ull) * 5.0 /
                std::pow(10.0, static_cast<int>(random() % 16) + 1);
        break;
      case 5:
        value = std::nextafter(std::pow(10.0, static_cast<int>(random() % 30) - 10), (random() & 1) ? 0.0 : 1e300);
        break;
      default:
        value = static_cast<double>(static_cast<std::int64_t>(random() % 20000000000000ull) - 10000000000000ll) *
                ((random() & 1) ? 1.0 : 0.5);
        break;
    }
    values.push_back((random() & 1) ? value : -value);
  }
  return values;
}

template <int VPrecision>
void
ExpectTheTextOfToChars(const std::vector<double> & values)
{
  int differences = 0;
  for (const double value : values)
  {
    const std::string expected = Expected<VPrecision>(value);
    const std::string written = Written<VPrecision>(value);
    if (written != expected && ++differences <= 10)
    {
      ADD_FAILURE() << "precision " << VPrecision << ", value " << Expected<17>(value) << ": wrote '" << written
                    << "', std::to_chars '" << expected << "'";
    }
  }
  EXPECT_EQ(differences, 0);
}

TEST(TSurfacesNumberText, GeneralNumbersAreWrittenAsStdToCharsWritesThem)
{
  const auto values = Samples();
  ExpectTheTextOfToChars<12>(values); // the legacy VTK file and the coordinates of the VTK XML file
  ExpectTheTextOfToChars<6>(values);  // the model ids of the VTK XML file (an ostream's default precision)
  ExpectTheTextOfToChars<1>(values);
  ExpectTheTextOfToChars<15>(values);
}

TEST(TSurfacesNumberText, ExamplesReadAsExpected)
{
  EXPECT_EQ(Written<12>(1.0), "1");
  EXPECT_EQ(Written<12>(-0.0), "-0");
  EXPECT_EQ(Written<12>(127.25), "127.25");
  EXPECT_EQ(Written<12>(0.000123), "0.000123");
  EXPECT_EQ(Written<12>(1.0 / 3.0), "0.333333333333");
  EXPECT_EQ(Written<12>(1e12), "1e+12");
  EXPECT_EQ(Written<6>(2.0000005), "2");
  char text[24];
  EXPECT_EQ(std::string(text, tsurfaces::WholeNumberText(text, std::size_t{ 1105352 })), "1105352");
}

} // namespace
