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
#ifndef TSurfacesSeedFiles_h
#define TSurfacesSeedFiles_h

// Seed points from files (`tsurfaces segment --seeds FILE`): 3D Slicer's markups (.mrk.json, and the older .fcsv)
// and plain text. Slicer stores points in RAS or LPS and says which; ITK's physical space is LPS, so RAS points
// are turned into LPS by negating their first two coordinates.

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tsurfaces
{

namespace SeedFileDetail
{
/** A parsed JSON value: just what markups files need (objects, arrays, strings, numbers, true/false/null). */
struct JsonValue
{
  enum class Kind
  {
    Null,
    Boolean,
    Number,
    String,
    Array,
    Object
  };
  Kind                                           kind{ Kind::Null };
  double                                         number{ 0.0 };
  std::string                                    text;
  std::vector<JsonValue>                         items;
  std::vector<std::pair<std::string, JsonValue>> members;

  const JsonValue *
  Member(const std::string & name) const
  {
    for (const auto & member : members)
    {
      if (member.first == name)
      {
        return &member.second;
      }
    }
    return nullptr;
  }
};

/** A recursive-descent reader of one JSON document; throws std::runtime_error at the first syntax error. */
class JsonReader
{
public:
  explicit JsonReader(const std::string & text) : m_Text(text) {}

  JsonValue
  Document()
  {
    JsonValue value = Value(0);
    SkipSpace();
    if (m_Position != m_Text.size())
    {
      Fail("text after the JSON value");
    }
    return value;
  }

private:
  static constexpr unsigned int MaximumDepth = 64;

  [[noreturn]] void
  Fail(const std::string & what) const
  {
    throw std::runtime_error("malformed JSON at byte " + std::to_string(m_Position) + ": " + what);
  }

  void
  SkipSpace()
  {
    while (m_Position < m_Text.size() && std::isspace(static_cast<unsigned char>(m_Text[m_Position])))
    {
      ++m_Position;
    }
  }

  bool
  Consume(char expected)
  {
    SkipSpace();
    if (m_Position < m_Text.size() && m_Text[m_Position] == expected)
    {
      ++m_Position;
      return true;
    }
    return false;
  }

  void
  Expect(char expected)
  {
    if (!Consume(expected))
    {
      Fail(std::string("expected '") + expected + "'");
    }
  }

  JsonValue
  Value(unsigned int depth)
  {
    if (depth > MaximumDepth)
    {
      Fail("nested too deeply");
    }
    SkipSpace();
    if (m_Position >= m_Text.size())
    {
      Fail("unexpected end");
    }
    const char c = m_Text[m_Position];
    if (c == '{')
    {
      return Object(depth);
    }
    if (c == '[')
    {
      return Array(depth);
    }
    if (c == '"')
    {
      JsonValue value;
      value.kind = JsonValue::Kind::String;
      value.text = String();
      return value;
    }
    for (const auto & [word, kind] : { std::pair<const char *, JsonValue::Kind>{ "true", JsonValue::Kind::Boolean },
                                       { "false", JsonValue::Kind::Boolean },
                                       { "null", JsonValue::Kind::Null } })
    {
      const std::string literal(word);
      if (m_Text.compare(m_Position, literal.size(), literal) == 0)
      {
        m_Position += literal.size();
        JsonValue value;
        value.kind = kind;
        value.number = literal == "true" ? 1.0 : 0.0;
        return value;
      }
    }
    return Number();
  }

  JsonValue
  Object(unsigned int depth)
  {
    JsonValue value;
    value.kind = JsonValue::Kind::Object;
    Expect('{');
    if (Consume('}'))
    {
      return value;
    }
    do
    {
      SkipSpace();
      if (m_Position >= m_Text.size() || m_Text[m_Position] != '"')
      {
        Fail("expected a member name");
      }
      std::string name = String();
      Expect(':');
      value.members.emplace_back(std::move(name), Value(depth + 1));
    } while (Consume(','));
    Expect('}');
    return value;
  }

  JsonValue
  Array(unsigned int depth)
  {
    JsonValue value;
    value.kind = JsonValue::Kind::Array;
    Expect('[');
    if (Consume(']'))
    {
      return value;
    }
    do
    {
      value.items.push_back(Value(depth + 1));
    } while (Consume(','));
    Expect(']');
    return value;
  }

  std::string
  String()
  {
    std::string text;
    ++m_Position; // the opening quote
    while (m_Position < m_Text.size() && m_Text[m_Position] != '"')
    {
      char c = m_Text[m_Position++];
      if (c == '\\')
      {
        if (m_Position >= m_Text.size())
        {
          Fail("unfinished escape");
        }
        const char escaped = m_Text[m_Position++];
        if (escaped == 'u')
        {
          // Markups names are ASCII in practice; other code points are kept as '?'.
          if (m_Position + 4 > m_Text.size())
          {
            Fail("unfinished \\u escape");
          }
          const unsigned long code = std::stoul(m_Text.substr(m_Position, 4), nullptr, 16);
          m_Position += 4;
          c = code < 0x80 ? static_cast<char>(code) : '?';
        }
        else
        {
          const std::string from = "\"\\/bfnrt", to = "\"\\/\b\f\n\r\t";
          const auto        at = from.find(escaped);
          if (at == std::string::npos)
          {
            Fail("unknown escape");
          }
          c = to[at];
        }
      }
      text += c;
    }
    if (m_Position >= m_Text.size())
    {
      Fail("unfinished string");
    }
    ++m_Position; // the closing quote
    return text;
  }

  JsonValue
  Number()
  {
    const std::size_t start = m_Position;
    while (m_Position < m_Text.size() && std::string("+-0123456789.eE").find(m_Text[m_Position]) != std::string::npos)
    {
      ++m_Position;
    }
    std::size_t used = 0;
    double      number = 0.0;
    try
    {
      number = std::stod(m_Text.substr(start, m_Position - start), &used);
    }
    catch (const std::exception &)
    {
      used = 0;
    }
    if (used == 0 || used != m_Position - start)
    {
      m_Position = start;
      Fail("expected a value");
    }
    JsonValue value;
    value.kind = JsonValue::Kind::Number;
    value.number = number;
    return value;
  }

  const std::string & m_Text;
  std::size_t         m_Position{ 0 };
};

/** RAS to LPS (and back): the first two axes point the other way. */
inline void
FlipRasAndLps(std::vector<double> & point)
{
  point[0] = -point[0];
  point[1] = -point[1];
}

inline std::string
ReadWholeFile(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  if (!file)
  {
    throw std::runtime_error("cannot open the seeds file " + path);
  }
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/** Whether a coordinate-system name or code means RAS (Slicer: "RAS" or 0; "LPS" or 1). */
inline bool
IsRas(const std::string & name, const std::string & path)
{
  std::string upper;
  for (const char c : name)
  {
    if (!std::isspace(static_cast<unsigned char>(c)))
    {
      upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
  }
  if (upper == "RAS" || upper == "0")
  {
    return true;
  }
  if (upper == "LPS" || upper == "1")
  {
    return false;
  }
  throw std::runtime_error("the seeds file " + path + " names the coordinate system '" + name +
                           "'; RAS and LPS are read");
}

/** Slicer's markups JSON: every control point of every markup, in the markup's coordinate system. */
inline std::vector<std::vector<double>>
ReadMarkupsJson(const std::string & path)
{
  const std::string text = ReadWholeFile(path);
  JsonValue         document;
  try
  {
    document = JsonReader(text).Document();
  }
  catch (const std::runtime_error & error)
  {
    throw std::runtime_error("the seeds file " + path + " is not markups JSON: " + error.what());
  }
  const JsonValue * markups = document.Member("markups");
  if (markups == nullptr || markups->kind != JsonValue::Kind::Array)
  {
    throw std::runtime_error("the seeds file " + path + " has no \"markups\" list (a Slicer .mrk.json file)");
  }
  std::vector<std::vector<double>> points;
  for (const JsonValue & markup : markups->items)
  {
    const JsonValue * system = markup.Member("coordinateSystem");
    // Slicer writes LPS since version 4.11, and says so; a file that does not say is taken as LPS.
    const bool        ras = system != nullptr && system->kind == JsonValue::Kind::String && IsRas(system->text, path);
    const JsonValue * controlPoints = markup.Member("controlPoints");
    if (controlPoints == nullptr || controlPoints->kind != JsonValue::Kind::Array)
    {
      continue;
    }
    for (const JsonValue & controlPoint : controlPoints->items)
    {
      const JsonValue * position = controlPoint.Member("position");
      if (position == nullptr || position->kind != JsonValue::Kind::Array || position->items.size() != 3)
      {
        throw std::runtime_error("the seeds file " + path + " has a control point without a 3-number position");
      }
      std::vector<double> point;
      for (const JsonValue & coordinate : position->items)
      {
        if (coordinate.kind != JsonValue::Kind::Number || !std::isfinite(coordinate.number))
        {
          throw std::runtime_error("the seeds file " + path + " has a position that is not three finite numbers");
        }
        point.push_back(coordinate.number);
      }
      if (ras)
      {
        FlipRasAndLps(point);
      }
      points.push_back(point);
    }
  }
  return points;
}

/** The numbers of one line of text, split at commas, spaces or tabs; false when a field is not a number. */
inline bool
SplitFields(const std::string & line, std::vector<std::string> & fields, bool commasOnly)
{
  fields.clear();
  std::string field;
  for (const char c : line + (commasOnly ? "," : " "))
  {
    const bool separator = commasOnly ? c == ',' : (c == ',' || std::isspace(static_cast<unsigned char>(c)));
    if (!separator)
    {
      field += c;
    }
    else if (commasOnly || !field.empty())
    {
      fields.push_back(field);
      field.clear();
    }
  }
  return !fields.empty();
}

inline double
ParseCoordinate(const std::string & text,
                const std::string & path,
                std::size_t         lineNumber,
                const std::string & what = "seeds file")
{
  std::size_t used = 0;
  double      value = 0.0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception &)
  {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value))
  {
    throw std::runtime_error("the " + what + " " + path + ", line " + std::to_string(lineNumber) + ": '" + text +
                             "' is not a coordinate");
  }
  return value;
}

/** Slicer's fiducial CSV: "# CoordinateSystem = ..." and "# columns = id,x,y,z,..." headers, then a point a line. */
inline std::vector<std::vector<double>>
ReadFiducialCsv(const std::string & path)
{
  std::istringstream               text(ReadWholeFile(path));
  std::string                      line;
  std::size_t                      lineNumber = 0, xColumn = 1;
  bool                             ras = false; // Slicer's .fcsv says; older files without the header are LPS
  std::vector<std::string>         fields;
  std::vector<std::vector<double>> points;
  while (std::getline(text, line))
  {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    if (line.rfind("#", 0) == 0)
    {
      const auto equals = line.find('=');
      const auto key = line.substr(1, equals == std::string::npos ? std::string::npos : equals - 1);
      const auto value = equals == std::string::npos ? std::string() : line.substr(equals + 1);
      if (key.find("CoordinateSystem") != std::string::npos)
      {
        ras = IsRas(value, path);
      }
      else if (key.find("columns") != std::string::npos)
      {
        SplitFields(value, fields, true);
        for (std::size_t column = 0; column < fields.size(); ++column)
        {
          std::string name;
          for (const char c : fields[column])
          {
            if (!std::isspace(static_cast<unsigned char>(c)))
            {
              name += c;
            }
          }
          if (name == "x")
          {
            xColumn = column;
          }
        }
      }
      continue;
    }
    if (line.find_first_not_of(" \t") == std::string::npos)
    {
      continue;
    }
    SplitFields(line, fields, true);
    if (fields.size() < xColumn + 3)
    {
      throw std::runtime_error("the seeds file " + path + ", line " + std::to_string(lineNumber) +
                               ": fewer columns than x, y, z");
    }
    std::vector<double> point;
    for (std::size_t axis = 0; axis < 3; ++axis)
    {
      point.push_back(ParseCoordinate(fields[xColumn + axis], path, lineNumber));
    }
    if (ras)
    {
      FlipRasAndLps(point);
    }
    points.push_back(point);
  }
  return points;
}

/** Plain text: one point a line, "x,y[,z]" or "x y [z]", LPS; '#' starts a comment line. `what` names the file in
 * errors. */
inline std::vector<std::vector<double>>
ReadPointText(const std::string & path, const std::string & what = "seeds file")
{
  std::istringstream               text(ReadWholeFile(path));
  std::string                      line;
  std::size_t                      lineNumber = 0;
  std::vector<std::string>         fields;
  std::vector<std::vector<double>> points;
  while (std::getline(text, line))
  {
    ++lineNumber;
    if (line.rfind("#", 0) == 0 || !SplitFields(line, fields, false))
    {
      continue;
    }
    if (fields.size() < 2 || fields.size() > 3)
    {
      throw std::runtime_error("the " + what + " " + path + ", line " + std::to_string(lineNumber) +
                               ": expected x,y or x,y,z");
    }
    std::vector<double> point;
    for (const auto & field : fields)
    {
      point.push_back(ParseCoordinate(field, path, lineNumber, what));
    }
    points.push_back(point);
  }
  return points;
}

inline bool
HasSuffix(const std::string & text, const std::string & suffix)
{
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}
} // namespace SeedFileDetail

/** The seed points of a file, in ITK's LPS physical space: Slicer markups (.json, e.g. .mrk.json; honours each
 * markup's coordinateSystem), Slicer fiducial CSV (.fcsv; honours its CoordinateSystem header), or plain text (any
 * other name; LPS). Throws std::runtime_error with one line naming the file for anything it cannot read, and for a
 * file that holds no point. */
inline std::vector<std::vector<double>>
ReadSeedFile(const std::string & path)
{
  using namespace SeedFileDetail;
  std::string lower;
  for (const char c : path)
  {
    lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  std::vector<std::vector<double>> points;
  if (HasSuffix(lower, ".json"))
  {
    points = ReadMarkupsJson(path);
  }
  else if (HasSuffix(lower, ".fcsv"))
  {
    points = ReadFiducialCsv(path);
  }
  else
  {
    points = ReadPointText(path);
  }
  if (points.empty())
  {
    throw std::runtime_error("the seeds file " + path + " holds no point");
  }
  return points;
}

} // namespace tsurfaces

#endif
