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
#ifndef TSurfacesJson_h
#define TSurfacesJson_h

// Shared by the command-line tool and the benchmark programs, which all write JSON reports.

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace tsurfaces
{

/** A number for JSON: finite values with ten significant digits, `null` otherwise. */
inline std::string
JsonNumber(double value)
{
  if (!std::isfinite(value))
  {
    return "null";
  }
  std::ostringstream text;
  text << std::setprecision(10) << value;
  return text.str();
}

/** The numbers from `first` to `last` as a JSON array of JsonNumber. */
template <typename TIterator>
std::string
JsonNumberList(TIterator first, TIterator last)
{
  std::string text = "[";
  for (TIterator at = first; at != last; ++at)
  {
    text += (at == first ? "" : ", ") + JsonNumber(static_cast<double>(*at));
  }
  return text + "]";
}

/** A string for JSON, quoted, with quotes, backslashes and control characters escaped. */
inline std::string
JsonString(const std::string & value)
{
  std::ostringstream text;
  text << '"';
  for (const char c : value)
  {
    if (c == '"' || c == '\\')
    {
      text << '\\' << c;
    }
    else if (static_cast<unsigned char>(c) < 0x20)
    {
      text << "\\u" << std::hex << std::setw(4) << std::setfill('0') << static_cast<int>(c) << std::dec;
    }
    else
    {
      text << c;
    }
  }
  text << '"';
  return text.str();
}

} // namespace tsurfaces

#endif
