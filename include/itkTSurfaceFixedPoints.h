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
#ifndef itkTSurfaceFixedPoints_h
#define itkTSurfaceFixedPoints_h

#include "itkLineCell.h"
#include "itkMesh.h"
#include "itkTriangleCell.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace itk
{

/** \class TSurfaceFixedPoints
 * \brief Makes a model's mesh pass through hard fixed points (thesis 5.2.1, Fig. 5.16): each point becomes a
 * vertex of the mesh, on the segment (2D) or in the triangle (3D) nearest to it.
 *
 * The engine's nodes live on grid edges, so a point off the grid's edges cannot be one of them; the filter pulls
 * the model to each point during the run (a spring) and this class then splits the nearest cell at the point:
 * a segment a-b becomes a-p, p-b (the loop's order is kept), a triangle abc becomes abp, bcp, cap (its
 * orientation is kept). The mesh stays closed, manifold and oriented. A point farther than `reach` from the
 * mesh cannot be held there and is refused with an exception naming it and its distance.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfaceFixedPoints
{
public:
  using MeshType = Mesh<double, VDimension>;
  using PointType = typename MeshType::PointType;

  TSurfaceFixedPoints() = delete;

  /** The distance from `point` to the nearest cell of the mesh, and that cell's identifier. */
  static double
  DistanceToMesh(const MeshType & mesh, const PointType & point, typename MeshType::CellIdentifier & nearest)
  {
    double best = std::numeric_limits<double>::infinity();
    for (auto cell = mesh.GetCells()->Begin(); cell != mesh.GetCells()->End(); ++cell)
    {
      const auto * ids = cell.Value()->GetPointIds();
      const double distance =
        VDimension == 2
          ? DistanceToSegment(point, mesh.GetPoint(ids[0]), mesh.GetPoint(ids[1]))
          : DistanceToTriangle(point, mesh.GetPoint(ids[0]), mesh.GetPoint(ids[1]), mesh.GetPoint(ids[VDimension - 1]));
      if (distance < best)
      {
        best = distance;
        nearest = cell.Index();
      }
    }
    return best;
  }

  /** Inserts every point into the mesh; returns each point's distance to the mesh before it was inserted. */
  template <typename TPoint>
  static std::vector<double>
  PassThrough(MeshType & mesh, const std::vector<TPoint> & points, double reach)
  {
    std::vector<double> distances;
    for (const TPoint & given : points)
    {
      PointType point;
      point.CastFrom(given);
      typename MeshType::CellIdentifier nearest = 0;
      const double                      distance = DistanceToMesh(mesh, point, nearest);
      if (!(distance <= reach))
      {
        std::ostringstream message;
        message << "the result passes " << std::setprecision(3) << distance << " from the fixed point " << point
                << ", farther than the " << reach << " (two cells) it can be held across";
        throw std::runtime_error(message.str());
      }
      SplitCell(mesh, nearest, point);
      distances.push_back(distance);
    }
    return distances;
  }

private:
  static double
  DistanceToSegment(const PointType & p, const PointType & a, const PointType & b)
  {
    const auto   ab = b - a;
    const double length = ab * ab;
    const double t = length > 0.0 ? std::max(0.0, std::min(1.0, ((p - a) * ab) / length)) : 0.0;
    return p.EuclideanDistanceTo(a + ab * t);
  }

  static double
  DistanceToTriangle(const PointType & p, const PointType & a, const PointType & b, const PointType & c)
  {
    // Inside the triangle's prism: the distance to its plane; else to the nearest edge.
    const auto   ab = b - a;
    const auto   ac = c - a;
    const auto   ap = p - a;
    const double d00 = ab * ab, d01 = ab * ac, d11 = ac * ac, d20 = ap * ab, d21 = ap * ac;
    const double denominator = d00 * d11 - d01 * d01;
    if (denominator > 0.0)
    {
      const double v = (d11 * d20 - d01 * d21) / denominator;
      const double w = (d00 * d21 - d01 * d20) / denominator;
      if (v >= 0.0 && w >= 0.0 && v + w <= 1.0)
      {
        return p.EuclideanDistanceTo(a + ab * v + ac * w);
      }
    }
    return std::min({ DistanceToSegment(p, a, b), DistanceToSegment(p, b, c), DistanceToSegment(p, c, a) });
  }

  /** Rebuilds the cells in order with cell `split` replaced by the cells through the new point. */
  static void
  SplitCell(MeshType & mesh, typename MeshType::CellIdentifier split, const PointType & point)
  {
    using CellType = typename MeshType::CellType;
    const auto added = static_cast<typename MeshType::PointIdentifier>(mesh.GetNumberOfPoints());
    mesh.SetPoint(added, point);
    std::vector<std::vector<typename MeshType::PointIdentifier>> cells;
    std::vector<double>                                          cellValues;
    for (auto cell = mesh.GetCells()->Begin(); cell != mesh.GetCells()->End(); ++cell)
    {
      const auto * ids = cell.Value()->GetPointIds();
      double       value = 0.0;
      mesh.GetCellData(cell.Index(), &value);
      if (cell.Index() != split)
      {
        cells.emplace_back(ids, ids + VDimension);
        cellValues.push_back(value);
        continue;
      }
      double pointValue = 0.0;
      mesh.GetPointData(ids[0], &pointValue);
      mesh.SetPointData(added, pointValue);
      for (unsigned int corner = 0; corner < (VDimension == 2 ? 2u : 3u); ++corner)
      {
        if (VDimension == 2)
        {
          cells.push_back(corner == 0 ? std::vector<typename MeshType::PointIdentifier>{ ids[0], added }
                                      : std::vector<typename MeshType::PointIdentifier>{ added, ids[1] });
        }
        else
        {
          cells.push_back({ ids[corner], ids[(corner + 1) % 3], added });
        }
        cellValues.push_back(value);
      }
    }
    // The mesh owns its cells one by one (TSurfaceModelToMesh gives them with TakeOwnership) and deletes them only
    // in ReleaseCellsMemory(), which emptying the container skips: they are deleted here (LeakSanitizer found
    // them leaked).
    for (auto cell = mesh.GetCells()->Begin(); cell != mesh.GetCells()->End(); ++cell)
    {
      delete cell.Value();
    }
    mesh.GetCells()->Initialize();
    if (mesh.GetCellData() != nullptr)
    {
      mesh.GetCellData()->Initialize();
    }
    for (std::size_t c = 0; c < cells.size(); ++c)
    {
      typename CellType::CellAutoPointer cell;
      if constexpr (VDimension == 2)
      {
        cell.TakeOwnership(new LineCell<CellType>);
      }
      else
      {
        cell.TakeOwnership(new TriangleCell<CellType>);
      }
      for (unsigned int corner = 0; corner < cells[c].size(); ++corner)
      {
        cell->SetPointId(corner, cells[c][corner]);
      }
      mesh.SetCell(c, cell);
      mesh.SetCellData(c, cellValues[c]);
    }
  }
};

} // namespace itk

#endif
