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
#include "itkTSurfacesZeroedArray.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cstdint>
#include <memory>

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

// Small arrays come from the allocator, large ones are mapped pages; both start as zeros, even in memory the
// allocator hands out again after another owner wrote it, and both copy and move their values.
TEST(TSurfacesZeroedArray, StartsAsZerosAndKeepsItsValuesSmallOrLarge)
{
  using Array = itk::TSurfacesZeroedArray<std::uint32_t>;
  const std::size_t smallCount = Array::SmallestMappedBytes / sizeof(std::uint32_t) / 4;
  const std::size_t largeCount = 2 * Array::SmallestMappedBytes / sizeof(std::uint32_t);
  for (const std::size_t count : { smallCount, largeCount })
  {
    {
      // Written memory of the same size, freed just before: the allocator is likely to hand it out again.
      std::unique_ptr<std::uint32_t[]> used(new std::uint32_t[count]);
      std::fill(used.get(), used.get() + count, 0xdeadbeefu);
    }
    Array array(count);
    ASSERT_EQ(array.size(), count);
    EXPECT_TRUE(std::all_of(array.begin(), array.end(), [](std::uint32_t value) { return value == 0; })) << count;
    for (std::size_t i = 0; i < count; i += 97)
    {
      array[i] = static_cast<std::uint32_t>(i + 1);
    }
    const Array copy(array);
    Array       moved(std::move(array));
    EXPECT_TRUE(array.empty());
    for (std::size_t i = 0; i < count; ++i)
    {
      const std::uint32_t expected = i % 97 == 0 ? static_cast<std::uint32_t>(i + 1) : 0u;
      ASSERT_EQ(copy[i], expected) << count << " values, at " << i;
      ASSERT_EQ(moved[i], expected) << count << " values, at " << i;
    }
  }
}
