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
#ifndef TSurfacesNumberText_h
#define TSurfacesNumberText_h

// Numbers as text for the mesh files, fast: a million-triangle surface has millions of numbers to write.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace tsurfaces
{

/** "00", "01", ..., "99": two digits at a time. */
constexpr char DigitPairs[] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                              "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                              "8081828384858687888990919293949596979899";

/** Writes `value` at `out` as std::to_chars(out, end, value, std::chars_format::general, VPrecision) does (the
 * text of printf's "%.*g", which is also what an ostream with that precision writes) and returns the end of the
 * text; `out` needs 32 characters. The common cases, whole numbers and numbers written without an exponent
 * whose rounding is not in doubt, are formatted here from one product with a power of ten, about six times faster;
 * the others go to std::to_chars. */
template <int VPrecision>
char *
GeneralNumberText(char * out, double value)
{
  static_assert(VPrecision >= 1 && VPrecision <= 15, "the digits must fit an exact double product");
  constexpr double powers[] = { 1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };
  constexpr double limit = powers[VPrecision];
  const double     magnitude = std::fabs(value);
  char *           cursor = out;
  if (magnitude < limit && magnitude == std::floor(magnitude) && !(value == 0.0 && std::signbit(value)))
  {
    // A whole number of at most VPrecision digits is written as its digits.
    if (value < 0.0)
    {
      *cursor++ = '-';
    }
    return std::to_chars(cursor, cursor + 24, static_cast<std::uint64_t>(magnitude)).ptr;
  }
  if (magnitude >= 1e-4 && magnitude < limit)
  {
    // The decimal exponent e of the first digit (10^e <= magnitude < 10^(e+1)), guessed from the powers; a wrong
    // guess shows in the scaled digits below and goes to std::to_chars.
    int exponent = VPrecision - 1;
    while (exponent > 0 && magnitude < powers[exponent])
    {
      --exponent;
    }
    if (exponent == 0 && magnitude < 1.0)
    {
      exponent = magnitude >= 0.1 ? -1 : magnitude >= 0.01 ? -2 : magnitude >= 0.001 ? -3 : -4;
    }
    // scaled = magnitude * 10^(VPrecision - 1 - e) lies in [10^(VPrecision-1), 10^VPrecision): the power is exact
    // and the product is rounded once, so it is within half a unit in the last place of the exact product, and
    // its fraction is exact. Unless that fraction is within this margin of one half, rounding it to a whole
    // number rounds the exact product the same way.
    const double     scaled = magnitude * powers[VPrecision - 1 - exponent];
    const double     whole = std::floor(scaled);
    const double     fraction = scaled - whole;
    constexpr double margin = limit / 4503599627370496.0; // one unit in the last place at 10^VPrecision (2^52)
    if (std::fabs(fraction - 0.5) > margin)
    {
      auto           digits = static_cast<std::uint64_t>(whole) + (fraction > 0.5 ? 1u : 0u);
      constexpr auto lowest = static_cast<std::uint64_t>(powers[VPrecision - 1]);
      if (digits > lowest && digits < static_cast<std::uint64_t>(limit))
      {
        // "%g" without '#': fixed notation with the trailing zeros of the fraction (and a bare point) removed.
        char text[VPrecision + 1];
        int  k = VPrecision;
        for (; k >= 2; k -= 2)
        {
          const auto pair = static_cast<unsigned int>(digits % 100) * 2;
          digits /= 100;
          text[k - 1] = DigitPairs[pair + 1];
          text[k - 2] = DigitPairs[pair];
        }
        if (k == 1)
        {
          text[0] = static_cast<char>('0' + digits);
        }
        int significant = VPrecision;
        while (significant > 1 && text[significant - 1] == '0')
        {
          --significant;
        }
        if (value < 0.0)
        {
          *cursor++ = '-';
        }
        if (exponent >= 0)
        {
          for (int k = 0; k <= exponent; ++k)
          {
            *cursor++ = text[k];
          }
          if (significant > exponent + 1)
          {
            *cursor++ = '.';
            for (int k = exponent + 1; k < significant; ++k)
            {
              *cursor++ = text[k];
            }
          }
        }
        else
        {
          *cursor++ = '0';
          *cursor++ = '.';
          for (int k = exponent; k < -1; ++k)
          {
            *cursor++ = '0';
          }
          for (int k = 0; k < significant; ++k)
          {
            *cursor++ = text[k];
          }
        }
        return cursor;
      }
    }
  }
  return std::to_chars(out, out + 32, value, std::chars_format::general, VPrecision).ptr;
}

/** Writes a whole number at `out` (20 characters at most) and returns the end of the text. */
template <typename TInteger>
char *
WholeNumberText(char * out, TInteger value)
{
  static_assert(std::is_integral_v<TInteger>, "whole numbers only");
  return std::to_chars(out, out + 24, value).ptr;
}

} // namespace tsurfaces

#endif
