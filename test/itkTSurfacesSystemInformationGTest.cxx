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

// The portable system probe and bit count of itkTSurfacesSystemInformation.h.

#include "itkTSurfacesSystemInformation.h"

#include "gtest/gtest.h"

#include <cstdint>

namespace
{
using itk::TSurfacesSystemInformation;

// Usable in constant expressions, as the grid's tables may need it.
static_assert(TSurfacesSystemInformation::PopulationCount(0) == 0);
static_assert(TSurfacesSystemInformation::PopulationCount(0xffffffffffffffffull) == 64);

TEST(TSurfacesSystemInformation, PopulationCountMatchesAPlainCount)
{
  // Small masks (the grid's corner masks), single bits and words with high bits.
  for (std::uint64_t bits = 0; bits < 4096; ++bits)
  {
    unsigned int expected = 0;
    for (unsigned int bit = 0; bit < 64; ++bit)
    {
      expected += static_cast<unsigned int>((bits >> bit) & 1u);
    }
    EXPECT_EQ(TSurfacesSystemInformation::PopulationCount(bits), expected) << bits;
  }
  for (unsigned int bit = 0; bit < 64; ++bit)
  {
    EXPECT_EQ(TSurfacesSystemInformation::PopulationCount(std::uint64_t{ 1 } << bit), 1u) << bit;
  }
  EXPECT_EQ(TSurfacesSystemInformation::PopulationCount(0x8000000000000001ull), 2u);
  EXPECT_EQ(TSurfacesSystemInformation::PopulationCount(0x5555555555555555ull), 32u);
}

TEST(TSurfacesSystemInformation, PhysicalMemoryIsKnownAndPlausible)
{
  const double bytes = TSurfacesSystemInformation::GetPhysicalMemoryBytes();
#if defined(__linux__) || defined(_WIN32) || defined(__APPLE__)
  // Every machine this runs on has more than 64 MiB and less than 1 PiB.
  EXPECT_GT(bytes, 64.0 * 1024 * 1024);
  EXPECT_LT(bytes, 1024.0 * 1024 * 1024 * 1024 * 1024);
#else
  EXPECT_GE(bytes, 0.0);
#endif
}
} // namespace
