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
#ifndef TSurfacesApproximateCommand_h
#define TSurfacesApproximateCommand_h

// `tsurfaces approximate POINTS -o MESH [--report REPORT.json] [--overlay PICTURE.png]` (../shared/DESIGN.md
// section 4, docs/point-clouds.md): approximates a point cloud of unknown topology by B-splines (Liao and Medioni)
// and writes the closed curves (2D) or closed surfaces (3D) as MESH. Self-contained: options, parsing, run and outputs
// are here; tsurfaces.cxx only dispatches to RunApproximateCommand().

// First: the B-spline headers include Eigen 3.4's sparse module, which must come before any ITK header that pulls
// in ITK's internal copy of Eigen's core.
#include "itkBSplineApproximationPointSetToMeshFilter.h"

#include "TSurfacesCommandLine.h"
#include "TSurfacesImageViews.h"
#include "TSurfacesInputValidation.h"
#include "TSurfacesJson.h"
#include "TSurfacesMeshFiles.h"
#include "TSurfacesPointFiles.h"
#include "TSurfacesProgram.h"

#include "itkImageRegionIterator.h"
#include "itkPointCloudFromImage.h"
#include "itkLineCell.h"
#include "itkPointSet.h"
#include "itkTriangleCell.h"
#include "itkVersion.h"

#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace tsurfaces
{

struct ApproximateOptions
{
  std::string  input;
  std::string  output;
  std::string  report;
  std::string  overlay;
  double       unit{ 0.0 };
  double       tolerance{ 0.0 };
  double       controlPointSpacing{ 4.0 };
  unsigned int maxDepth{ 6 };
  bool         quiet{ false };
  /** An image as POINTS: the boundary of the pixels >= threshold (default: of the nonzero pixels), or with
   * `edges` the centres of its nonzero pixels. */
  std::optional<double> threshold;
  bool                  edges{ false };
  /** 3D: join the elements with Bezier connecting surfaces (default) or take the raster composition's mesh. */
  bool connectingSurfaces{ true };
};

inline std::string
ApproximateUsageText()
{
  return "usage: tsurfaces approximate POINTS -o MESH [--report REPORT.json] [--overlay PICTURE.png]\n"
         "         [--unit U (median spacing)] [--tolerance T (max(2.5 U, 2.5 x noise))] [--control-spacing S (4)]\n"
         "         [--max-depth N (6)] [--threshold T | --edges] [--junctions bezier|raster (bezier)] [--quiet]\n"
         "  POINTS: one point a line (x y or x y z; spaces or commas; .xyz, .txt, .csv) or VTK polydata points\n"
         "  (.vtk ASCII, .vtp ASCII), or an image (.nii, .nii.gz, .mha, .mhd, .nrrd, .png, .tif, ...): the boundary "
         "of\n"
         "  its nonzero pixels, of its pixels >= T with --threshold T, or with --edges the centres of its nonzero\n"
         "  pixels (an edge map, e.g. Canny's). 2D clouds give closed B-snakes: MESH (.vtk or .vtp) holds the\n"
         "  closed curves, counter-clockwise around each object (holes clockwise), sampled at most half a unit\n"
         "  apart. 3D clouds give closed B-spline surfaces: MESH (.vtk .vtp .stl .obj .off) a closed, outward\n"
         "  triangle surface, its elements joined by Bezier connecting surfaces (--junctions raster: the Boolean\n"
         "  tree's raster). The report lists the objects, holes (2D) or genus (3D), the Boolean tree of\n"
         "  elements and the distances from the data to the result (docs/point-clouds.md).\n";
}

/** Whether POINTS names an image (by its extension) rather than a point file. */
inline bool
IsImagePath(const std::string & path)
{
  std::string lower = path;
  for (auto & c : lower)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  for (const char * extension : { ".nii",
                                  ".nii.gz",
                                  ".mha",
                                  ".mhd",
                                  ".nrrd",
                                  ".nhdr",
                                  ".png",
                                  ".tif",
                                  ".tiff",
                                  ".jpg",
                                  ".jpeg",
                                  ".bmp",
                                  ".hdr" })
  {
    if (SeedFileDetail::HasSuffix(lower, extension))
    {
      return true;
    }
  }
  return false;
}

/** The point cloud of an image: its region's boundary or its edge pixels, in physical space. */
template <unsigned int VDimension>
PointCloudFile
PointCloudOfImage(const ApproximateOptions & options)
{
  using ImageType = itk::Image<float, VDimension>;
  const auto image = ReadCheckedImage<ImageType>(options.input);
  using Points = itk::PointCloudFromImage<ImageType>;
  const double   threshold = options.threshold.value_or(0.0);
  const auto     points = options.edges ? Points::EdgePixels(image)
                          : options.threshold
                            ? Points::RegionBoundary(image, [threshold](float v) { return v >= threshold; })
                            : Points::NonzeroBoundary(image);
  PointCloudFile cloud;
  cloud.dimension = VDimension;
  for (const auto & point : points)
  {
    cloud.points.push_back({ point[0], point[1], VDimension > 2 ? point[VDimension - 1] : 0.0 });
  }
  if (cloud.points.empty())
  {
    throw std::runtime_error("the image " + options.input +
                             " gives no point: " + (options.edges ? "no nonzero pixel" : "no region boundary"));
  }
  return cloud;
}

/** The files `approximate` writes, as (flag, path); empty paths are outputs not asked for. */
inline std::vector<std::pair<std::string, std::string>>
ApproximateOutputFiles(const ApproximateOptions & options)
{
  return { { "-o", options.output }, { "--report", options.report }, { "--overlay", options.overlay } };
}

/** Parses `approximate POINTS ...`; throws UsageError for anything malformed or out of range, and an empty UsageError
 * for --help, -h or --version anywhere. */
inline ApproximateOptions
ParseApproximateCommand(int argc, char * argv[])
{
  std::vector<std::string> arguments(argv + 1, argv + argc);
  ApproximateOptions       options;
  for (const std::string & argument : arguments)
  {
    if (argument == "--help" || argument == "-h" || argument == "--version")
    {
      throw UsageError("");
    }
  }
  std::size_t i = 1;
  auto        value = [&arguments, &i](const std::string & flag) -> std::string {
    if (i + 1 >= arguments.size())
    {
      throw UsageError(flag + " needs a value");
    }
    return arguments[++i];
  };
  auto positive = [](const std::string & flag, double number) {
    if (!(number > 0.0) || number > 1e12)
    {
      throw UsageError(flag + " must be positive, got " + JsonNumber(number));
    }
    return number;
  };
  for (; i < arguments.size(); ++i)
  {
    const std::string flag = arguments[i];
    if (flag == "-o" || flag == "--output")
      options.output = value(flag);
    else if (flag == "--report")
      options.report = value(flag);
    else if (flag == "--overlay")
      options.overlay = value(flag);
    else if (flag == "--unit")
      options.unit = positive(flag, ParseNumber(flag, value(flag)));
    else if (flag == "--tolerance")
      options.tolerance = positive(flag, ParseNumber(flag, value(flag)));
    else if (flag == "--control-spacing")
      options.controlPointSpacing = positive(flag, ParseNumber(flag, value(flag)));
    else if (flag == "--max-depth")
      options.maxDepth = ParseCount(flag, value(flag), 0, 32);
    else if (flag == "--threshold")
      options.threshold = ParseNumber(flag, value(flag));
    else if (flag == "--edges")
      options.edges = true;
    else if (flag == "--quiet" || flag == "-q")
      options.quiet = true;
    else if (flag == "--junctions")
    {
      const std::string junctions = value(flag);
      if (junctions != "bezier" && junctions != "raster")
      {
        throw UsageError("--junctions must be bezier or raster, got '" + junctions + "'");
      }
      options.connectingSurfaces = junctions == "bezier";
    }
    else if (flag.rfind("-", 0) == 0)
      throw UsageError("unknown option '" + flag + "' of 'approximate'");
    else if (options.input.empty())
      options.input = flag;
    else
      throw UsageError("unexpected argument '" + flag + "' (one POINTS file only)");
  }
  if (options.input.empty())
  {
    throw UsageError("no POINTS file");
  }
  if (options.output.empty())
  {
    throw UsageError("no output: give -o MESH");
  }
  CheckOutputsAreDistinct(ApproximateOutputFiles(options), options.input);
  if (options.threshold && options.edges)
  {
    throw UsageError("--threshold and --edges exclude each other");
  }
  if ((options.threshold || options.edges) && !IsImagePath(options.input))
  {
    throw UsageError("--threshold and --edges take points from an image; " + options.input + " is not one");
  }
  return options;
}

/** The run of `approximate` on a 2D or 3D cloud. */
template <unsigned int VDimension>
class PointCloudApproximation
{
public:
  using PointSetType = itk::PointSet<double, VDimension>;
  using MeshType = itk::Mesh<double, VDimension>;
  using FilterType = itk::BSplineApproximationPointSetToMeshFilter<PointSetType, MeshType>;

  PointCloudApproximation(const ApproximateOptions & options, const PointCloudFile & cloud)
      : m_Options(options), m_Cloud(cloud)
  {}

  void
  Run()
  {
    const auto start = std::chrono::steady_clock::now();
    auto       points = PointSetType::New();
    for (std::size_t i = 0; i < m_Cloud.points.size(); ++i)
    {
      typename PointSetType::PointType point;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        point[axis] = m_Cloud.points[i][axis];
      }
      points->SetPoint(i, point);
    }
    m_Filter = FilterType::New();
    m_Filter->SetInput(points);
    m_Filter->SetUnit(m_Options.unit);
    m_Filter->SetTolerance(m_Options.tolerance);
    m_Filter->SetControlPointSpacing(m_Options.controlPointSpacing);
    m_Filter->SetMaximumDepth(m_Options.maxDepth);
    m_Filter->SetConnectingSurfaces(m_Options.connectingSurfaces);
    m_Filter->Update();
    m_Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteOutputs();
  }

private:
  void
  WriteOutputs() const
  {
    PendingFiles pending;
    WriteMesh(SurfaceMeshOfOutput().GetPointer(), VDimension == 2, m_Options.output, pending.Reserve(m_Options.output));
    if (!m_Options.report.empty())
    {
      std::ofstream out(pending.Reserve(m_Options.report));
      out << ReportJson();
      if (!out)
      {
        throw std::runtime_error("cannot write " + m_Options.report);
      }
    }
    if (!m_Options.overlay.empty())
    {
      WritePicture(Overlay().GetPointer(), pending.Reserve(m_Options.overlay));
    }
    pending.Commit();
    if (!m_Options.quiet)
    {
      std::cout << m_Filter->GetNumberOfObjects() << " object(s), " << (VDimension == 2 ? "" : "genus ")
                << m_Filter->GetNumberOfHoles() << (VDimension == 2 ? " hole(s)" : "") << " from "
                << m_Cloud.points.size() << " points written to " << m_Options.output << "\n";
    }
  }

  /** The output as the writers' 3D mesh: 2D curves in the plane z = 0, 3D surfaces as they are. */
  SurfaceMesh::Pointer
  SurfaceMeshOfOutput() const
  {
    const MeshType * mesh = m_Filter->GetOutput();
    auto             embedded = SurfaceMesh::New();
    for (auto point = mesh->GetPoints()->Begin(); point != mesh->GetPoints()->End(); ++point)
    {
      SurfaceMesh::PointType position;
      position.Fill(0.0);
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        position[axis] = point.Value()[axis];
      }
      embedded->SetPoint(point.Index(), position);
    }
    for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
    {
      SurfaceMesh::CellAutoPointer copy;
      if constexpr (VDimension == 2)
      {
        copy.TakeOwnership(new itk::LineCell<SurfaceMesh::CellType>);
      }
      else
      {
        copy.TakeOwnership(new itk::TriangleCell<SurfaceMesh::CellType>);
      }
      for (unsigned int corner = 0; corner < VDimension; ++corner)
      {
        copy->SetPointId(corner, cell.Value()->GetPointIds()[corner]);
      }
      embedded->SetCell(cell.Index(), copy);
    }
    return embedded;
  }

  std::string
  ReportJson() const
  {
    std::ostringstream json;
    json << "{\n  \"command\": \"approximate\",\n  \"input\": " << JsonString(m_Options.input)
         << ",\n  \"dimension\": " << VDimension << ",\n  \"points\": " << m_Cloud.points.size()
         << ",\n  \"components\": " << m_Filter->GetNumberOfObjects() << ",\n  \""
         << (VDimension == 2 ? "holes" : "genus") << "\": " << m_Filter->GetNumberOfHoles() << ",\n  \"elements\": [";
    const auto & elements = m_Filter->GetElementTree()->GetElements();
    for (std::size_t e = 0; e < elements.size(); ++e)
    {
      const auto & element = elements[e];
      json << (e ? "," : "") << "\n    {\"sign\": " << element.sign << ", \"parent\": " << element.parent
           << ", \"depth\": " << element.depth << ", \"points\": " << element.points
           << ", \"control_points\": " << element.controlPoints
           << ", \"mean_distance\": " << JsonNumber(element.meanDistance) << "}";
    }
    json << "\n  ],\n  \"mean_distance\": " << JsonNumber(m_Filter->GetMeanDistance())
         << ",\n  \"max_distance\": " << JsonNumber(m_Filter->GetMaximumDistance())
         << ",\n  \"unit\": " << JsonNumber(m_Filter->GetUnitUsed())
         << (VDimension == 3 ? ",\n  \"spacing\": " + JsonNumber(m_Filter->GetDataSpacing()) : std::string())
         << ",\n  \"tolerance\": " << JsonNumber(m_Filter->GetToleranceUsed())
         << (VDimension == 2 ? ",\n  \"control_spacing\": " + JsonNumber(m_Options.controlPointSpacing) : std::string())
         << ",\n  \"max_depth\": " << m_Options.maxDepth << (VDimension == 3 ? JunctionsJson() : std::string())
         << ",\n  \"seconds\": {\"total\": " << JsonNumber(m_Seconds);
    for (const auto & stage : m_Filter->GetStageSeconds())
    {
      json << ", " << JsonString(stage.first) << ": " << JsonNumber(stage.second);
    }
    json << "}\n}\n";
    return json.str();
  }

  /** 3D: how the elements were joined, the connecting surfaces and their junction angles (degrees), and why the
   * raster was used when connecting surfaces were asked for. */
  std::string
  JunctionsJson() const
  {
    const auto angles = m_Filter->GetJunctionAngles();
    return ",\n  \"junctions\": " + JsonString(m_Filter->GetJunctions()) +
           ",\n  \"connecting_surfaces\": " + std::to_string(m_Filter->GetNumberOfConnectingSurfaces()) +
           ",\n  \"boundary_snakes\": " + std::to_string(m_Filter->GetNumberOfBoundarySnakes()) +
           ",\n  \"boundary_polygons\": " + std::to_string(m_Filter->GetNumberOfBoundaryPolygons()) +
           ",\n  \"junction_angle_median\": " + JsonNumber(angles[0]) +
           ",\n  \"junction_angle_max\": " + JsonNumber(angles[1]) +
           ",\n  \"junctions_fallback\": " + JsonString(m_Filter->GetJunctionsFallback());
  }

  /** The data points (grey) and the curves (objects blue, holes red; 3D: the surface's edges, blue, seen along z)
   * on white, about 800 pixels wide. */
  RGBImage::Pointer
  Overlay() const
  {
    double lowX = m_Cloud.points[0][0], highX = lowX, lowY = m_Cloud.points[0][1], highY = lowY;
    for (const auto & point : m_Cloud.points)
    {
      lowX = std::min(lowX, point[0]);
      highX = std::max(highX, point[0]);
      lowY = std::min(lowY, point[1]);
      highY = std::max(highY, point[1]);
    }
    const double pixel = std::max(highX - lowX, highY - lowY) / 760.0;
    const auto   width = static_cast<std::size_t>((highX - lowX) / pixel) + 41;
    const auto   height = static_cast<std::size_t>((highY - lowY) / pixel) + 41;
    auto         picture = RGBImage::New();
    picture->SetRegions(RGBImage::SizeType{ { width, height } });
    picture->Allocate();
    RGBPixel white;
    white.Set(255, 255, 255);
    picture->FillBuffer(white);
    auto plot = [&](double x, double y, unsigned char r, unsigned char g, unsigned char b) {
      // y up, as in the data.
      const long column = std::lround((x - lowX) / pixel) + 20;
      const long row = static_cast<long>(height) - 1 - (std::lround((y - lowY) / pixel) + 20);
      if (column >= 0 && row >= 0 && column < static_cast<long>(width) && row < static_cast<long>(height))
      {
        RGBPixel colour;
        colour.Set(r, g, b);
        picture->SetPixel({ { column, row } }, colour);
      }
    };
    for (const auto & point : m_Cloud.points)
    {
      for (int dx = -1; dx <= 1; ++dx)
      {
        for (int dy = -1; dy <= 1; ++dy)
        {
          plot(point[0] + dx * pixel, point[1] + dy * pixel, 130, 130, 130);
        }
      }
    }
    auto segment = [&](const auto & a, const auto & b, bool hole) {
      const auto steps = static_cast<int>(std::ceil(a.EuclideanDistanceTo(b) / (0.5 * pixel))) + 1;
      for (int s = 0; s <= steps; ++s)
      {
        const double t = static_cast<double>(s) / steps;
        plot(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), hole ? 220 : 20, 40, hole ? 40 : 220);
      }
    };
    const MeshType * mesh = m_Filter->GetOutput();
    if constexpr (VDimension == 3)
    {
      ShadeSurface(*mesh, lowX, lowY, pixel, *picture);
      return picture;
    }
    // 2D: the signed area of each loop says whether it bounds an object or a hole.
    std::vector<double>      twiceArea;
    std::vector<std::size_t> loopOfCell;
    for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
    {
      const auto * ids = cell.Value()->GetPointIds();
      // Loops follow one another, each cell starting where the one before it ended.
      if (twiceArea.empty() || mesh->GetCells()->ElementAt(cell.Index() - 1)->GetPointIds()[1] != ids[0])
      {
        twiceArea.push_back(0.0);
      }
      const auto a = mesh->GetPoint(ids[0]);
      const auto b = mesh->GetPoint(ids[1]);
      twiceArea.back() += a[0] * b[1] - a[1] * b[0];
      loopOfCell.push_back(twiceArea.size() - 1);
    }
    for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
    {
      const auto * ids = cell.Value()->GetPointIds();
      segment(mesh->GetPoint(ids[0]), mesh->GetPoint(ids[1]), twiceArea[loopOfCell[cell.Index()]] < 0.0);
    }
    return picture;
  }

  /** 3D: the surface seen from +z, flat-shaded by the triangles' slope, nearest triangle in front. */
  static void
  ShadeSurface(const MeshType & mesh, double lowX, double lowY, double pixel, RGBImage & picture)
  {
    const auto          size = picture.GetBufferedRegion().GetSize();
    std::vector<double> depth(size[0] * size[1], -std::numeric_limits<double>::infinity());
    for (auto cell = mesh.GetCells()->Begin(); cell != mesh.GetCells()->End(); ++cell)
    {
      const auto * ids = cell.Value()->GetPointIds();
      const auto   a = mesh.GetPoint(ids[0]);
      const auto   b = mesh.GetPoint(ids[1]);
      const auto   c = mesh.GetPoint(ids[2]);
      auto         normal = itk::CrossProduct(b - a, c - a);
      const double length = normal.GetNorm();
      if (!(length > 0.0))
      {
        continue;
      }
      const auto shade = static_cast<unsigned char>(60.0 + 190.0 * std::abs(normal[2]) / length);
      // The triangle in picture coordinates (column, row from the top), filled by barycentric tests.
      auto toPicture = [&](const auto & p) {
        return std::array<double, 3>{ (p[0] - lowX) / pixel + 20.0,
                                      static_cast<double>(size[1]) - 1.0 - ((p[1] - lowY) / pixel + 20.0),
                                      p[2] };
      };
      const auto   pa = toPicture(a), pb = toPicture(b), pc = toPicture(c);
      const double area = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pc[0] - pa[0]) * (pb[1] - pa[1]);
      if (area == 0.0)
      {
        continue;
      }
      const long firstColumn = std::max(0L, static_cast<long>(std::floor(std::min({ pa[0], pb[0], pc[0] }))));
      const long lastColumn =
        std::min(static_cast<long>(size[0]) - 1, static_cast<long>(std::ceil(std::max({ pa[0], pb[0], pc[0] }))));
      const long firstRow = std::max(0L, static_cast<long>(std::floor(std::min({ pa[1], pb[1], pc[1] }))));
      const long lastRow =
        std::min(static_cast<long>(size[1]) - 1, static_cast<long>(std::ceil(std::max({ pa[1], pb[1], pc[1] }))));
      for (long row = firstRow; row <= lastRow; ++row)
      {
        for (long column = firstColumn; column <= lastColumn; ++column)
        {
          const double x = static_cast<double>(column), y = static_cast<double>(row);
          const double wa = ((pb[0] - x) * (pc[1] - y) - (pc[0] - x) * (pb[1] - y)) / area;
          const double wb = ((pc[0] - x) * (pa[1] - y) - (pa[0] - x) * (pc[1] - y)) / area;
          const double wc = 1.0 - wa - wb;
          if (wa < 0.0 || wb < 0.0 || wc < 0.0)
          {
            continue;
          }
          const double z = wa * pa[2] + wb * pb[2] + wc * pc[2];
          auto &       nearest = depth[static_cast<std::size_t>(row) * size[0] + static_cast<std::size_t>(column)];
          if (z > nearest)
          {
            nearest = z;
            RGBPixel colour;
            colour.Set(static_cast<unsigned char>(shade / 5), static_cast<unsigned char>(shade / 3), shade);
            picture.SetPixel({ { column, row } }, colour);
          }
        }
      }
    }
  }

  const ApproximateOptions &   m_Options;
  const PointCloudFile &       m_Cloud;
  typename FilterType::Pointer m_Filter;
  double                       m_Seconds{ 0.0 };
};

/** The cloud of a points file; a .vtp with binary or appended arrays (VTK's writers', and the tool's with VTK) read
 * by VTK's reader when the tool has it. */
inline PointCloudFile
ReadPointCloudOrVtp(const std::string & path)
{
  try
  {
    return ReadPointCloudFile(path);
  }
  catch (const BinaryVtpArrays &)
  {
    if (!BuiltWithVtk())
    {
      throw;
    }
  }
  PointCloudFile cloud = PointCloudOfPolyDataPoints(ReadVtpPointsWithVtk(path));
  if (cloud.points.empty())
  {
    throw std::runtime_error("the points file " + path + " holds no point");
  }
  return cloud;
}

/** `tsurfaces approximate ...`: exit 0 on success, 2 for usage errors (one line, then the usage), 1 for failures. */
inline int
RunApproximateCommand(int argc, char * argv[])
{
  return RunCommandWithOwnUsage(
    argc, argv, ApproximateUsageText(), ParseApproximateCommand, [](const ApproximateOptions & options) {
      CheckOutputFolders(ApproximateOutputFiles(options));
      PointCloudFile cloud;
      if (IsImagePath(options.input))
      {
        const ImageShape shape = CheckedImageShape(options.input);
        if (shape.dimension != 2 && shape.dimension != 3)
        {
          throw std::runtime_error("the image " + options.input + " is " + std::to_string(shape.dimension) +
                                   "D; tsurfaces approximates 2D and 3D point clouds");
        }
        cloud = shape.dimension == 2 ? PointCloudOfImage<2>(options) : PointCloudOfImage<3>(options);
      }
      else
      {
        cloud = ReadPointCloudOrVtp(options.input);
      }
      CheckMeshExtension(options.output, cloud.dimension == 2); // before the fit, not after it
      if (cloud.dimension == 2)
      {
        PointCloudApproximation<2>(options, cloud).Run();
      }
      else
      {
        PointCloudApproximation<3>(options, cloud).Run();
      }
    });
}

} // namespace tsurfaces

#endif
