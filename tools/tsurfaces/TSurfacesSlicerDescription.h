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
#ifndef TSurfacesSlicerDescription_h
#define TSurfacesSlicerDescription_h

// `tsurfaces --xml`: the SlicerExecutionModel description of `segment` (issue 18), so that 3D Slicer can run the
// tool as a command-line module. Slicer passes every parameter with its default and the positional ones last
// (`tsurfaces --seed X,Y,Z ... INPUT MESH`), which the segment parser accepts without the word `segment`. The
// numeric parameters, their defaults, ranges and meanings come from itk::TSurfaceParameters, the same table the
// tool's parser and `tsurfaces parameters` use.

#include "TSurfacesJson.h"

#include "itkTSurfaceParameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace tsurfaces
{

/** `text` with XML's special characters escaped. */
inline std::string
XmlText(const std::string & text)
{
  std::string escaped;
  for (const char c : text)
  {
    switch (c)
    {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

/** Slicer passes every parameter with its default, so a parameter whose default in the tool depends on the image is
 * described with 0 when 0 means that default (the edge scale: the smallest spacing), and left out otherwise (the
 * intensity smoothing, whose 0 means none). */
inline bool
SlicerDefaultIsTheTools(const itk::TSurfaceParameters::Entry & entry)
{
  return entry.CommandLineDefault[0] == '\0' || std::string(entry.CommandLineDefault) == entry.ZeroMeans;
}

/** The default Slicer passes: the table's, or 0 where 0 stands for the tool's own choice. */
inline double
SlicerDefault(const itk::TSurfaceParameters::Entry & entry)
{
  return entry.CommandLineDefault[0] == '\0' ? entry.Default : 0.0;
}

/** Whether a parameter of the table is one Slicer should show: a numeric option of `segment` that has a value of
 * its own (not a switch, not one of the intensity models' numbers, which `--estimate-statistics` replaces here). */
inline bool
IsSlicerParameter(const itk::TSurfaceParameters::Entry & entry)
{
  using Id = itk::TSurfaceParameters::Id;
  const std::string flag = entry.Flag;
  const bool        numeric = entry.ValueKind != itk::TSurfaceParameters::Kind::Switch;
  const bool        intensityModel =
    entry.Identifier == Id::Mean || entry.Identifier == Id::StandardDeviation || entry.Identifier == Id::Threshold;
  return numeric && !intensityModel && entry.Identifier != Id::SeedGridSpacing && flag.rfind("--", 0) == 0 &&
         flag.find(' ') == std::string::npos && SlicerDefaultIsTheTools(entry);
}

/** A tool flag as a Slicer long flag: Slicer's parser takes only letters, digits and underscores, so the hyphens
 * become underscores (the tool reads `--cell_size` as `--cell-size`). */
inline std::string
SlicerFlag(std::string flag)
{
  std::replace(flag.begin(), flag.end(), '-', '_');
  return flag;
}

/** One numeric parameter as Slicer describes it: its flag, label, meaning, default and range. */
inline std::string
SlicerParameter(const itk::TSurfaceParameters::Entry & entry)
{
  const bool         whole = entry.ValueKind == itk::TSurfaceParameters::Kind::WholeNumber;
  const std::string  kind = whole ? "integer" : "double";
  const std::string  flag = SlicerFlag(std::string(entry.Flag).substr(2));
  std::string        description = entry.Meaning;
  std::ostringstream xml;
  if (entry.ZeroMeans[0] != '\0')
  {
    description += " (0: " + std::string(entry.ZeroMeans) + ")";
  }
  xml << "    <" << kind << ">\n"
      << "      <name>" << entry.Name << "</name>\n"
      << "      <longflag>" << flag << "</longflag>\n"
      << "      <label>" << XmlText(flag) << "</label>\n"
      << "      <description>" << XmlText(description) << "</description>\n"
      << "      <default>" << JsonNumber(SlicerDefault(entry)) << "</default>\n";
  if (std::isfinite(entry.Minimum) && std::isfinite(entry.Maximum))
  {
    xml << "      <constraints>\n"
        << "        <minimum>" << JsonNumber(entry.Minimum) << "</minimum>\n"
        << "        <maximum>" << JsonNumber(entry.Maximum) << "</maximum>\n"
        << "        <step>" << (whole ? "1" : "0.1") << "</step>\n"
        << "      </constraints>\n";
  }
  xml << "    </" << kind << ">\n";
  return xml.str();
}

/** The SlicerExecutionModel XML of `tsurfaces segment`. */
inline std::string
SlicerDescriptionXml(const std::string & version)
{
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<executable>\n"
      << "  <category>Segmentation</category>\n"
      << "  <title>T-Surfaces</title>\n"
      << "  <description>Topology-adaptive deformable surface (McInerney's T-surfaces) grown from seed points on an "
         "affine cell decomposition of the image: an edge force and an inflation force weighted by the seeds' "
         "intensity statistics. Writes a closed, oriented surface and a label map.</description>\n"
      << "  <version>" << XmlText(version) << "</version>\n"
      << "  <documentation-url>https://github.com/InsightSoftwareConsortium/ITKTSurfaces</documentation-url>\n"
      << "  <license>Apache 2.0</license>\n"
      << "  <contributor>The TSurfaces developers</contributor>\n"
      << "  <parameters>\n"
      << "    <label>Input and output</label>\n"
      << "    <description>The volume, the seeds inside the structure, and the results.</description>\n"
      << "    <image>\n"
      << "      <name>input</name>\n"
      << "      <label>Input volume</label>\n"
      << "      <channel>input</channel>\n"
      << "      <index>0</index>\n"
      << "      <description>The image to segment (2D or 3D, any pixel type, read as float).</description>\n"
      << "    </image>\n"
      << "    <point multiple=\"true\" coordinateSystem=\"lps\">\n"
      << "      <name>seed</name>\n"
      << "      <longflag>seed</longflag>\n"
      << "      <label>Seed points</label>\n"
      << "      <channel>input</channel>\n"
      << "      <description>Points inside the structure; the intensity statistics are estimated around "
         "them.</description>\n"
      << "    </point>\n"
      << "    <boolean>\n"
      << "      <name>estimateStatistics</name>\n"
      << "      <longflag>estimate_statistics</longflag>\n"
      << "      <label>Estimate statistics at the seeds</label>\n"
      << "      <description>The intensity model's mean and standard deviation from the seed balls (always on "
         "here).</description>\n"
      << "      <default>true</default>\n"
      << "    </boolean>\n"
      << "    <geometry type=\"model\">\n"
      << "      <name>mesh</name>\n"
      << "      <label>Output surface</label>\n"
      << "      <channel>output</channel>\n"
      << "      <index>1</index>\n"
      << "      <description>The T-surface, in the image's physical space.</description>\n"
      << "    </geometry>\n"
      << "    <image type=\"label\">\n"
      << "      <name>label</name>\n"
      << "      <longflag>label</longflag>\n"
      << "      <label>Output label map</label>\n"
      << "      <channel>output</channel>\n"
      << "      <description>The voxels inside the surface, on the input's grid.</description>\n"
      << "    </image>\n"
      << "    <string-enumeration>\n"
      << "      <name>topology</name>\n"
      << "      <longflag>topology</longflag>\n"
      << "      <label>Topology</label>\n"
      << "      <description>free: the surface splits and merges; preserve: it keeps the seeds' "
         "topology.</description>\n"
      << "      <default>free</default>\n"
      << "      <element>free</element>\n"
      << "      <element>preserve</element>\n"
      << "    </string-enumeration>\n"
      << "  </parameters>\n"
      << "  <parameters advanced=\"true\">\n"
      << "    <label>Model parameters</label>\n"
      << "    <description>The weights, grid and run settings (docs/parameters.md).</description>\n";
  for (const auto & entry : itk::TSurfaceParameters::Table())
  {
    if (IsSlicerParameter(entry))
    {
      xml << SlicerParameter(entry);
    }
  }
  xml << "  </parameters>\n"
      << "</executable>\n";
  return xml.str();
}

} // namespace tsurfaces

#endif
