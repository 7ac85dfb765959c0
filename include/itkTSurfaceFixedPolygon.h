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
#ifndef itkTSurfaceFixedPolygon_h
#define itkTSurfaceFixedPolygon_h

#include "itkPoint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace itk
{

/** \class TSurfaceFixedPolygon
 * \brief The closed polygon of hard fixed points that starts a T-snake (thesis 5.2.1, Fig. 5.16a: "these points
 * are connected to form a closed polygon and the polygon is converted to an initial T-snake").
 *
 * The vertices are the fixed points in their given order, the last joined to the first. The polygon must be
 * simple: no two edges meet except consecutive ones at their shared vertex (SelfIntersection() names the first
 * pair that does). SignedDistance() is the implicit function the model is seeded from: negative inside, so the
 * grid vertices inside the polygon are burned and the nodes placed where the polygon crosses the grid edges.
 * Only the first two coordinates are read: the polygon is a 2D start.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfaceFixedPolygon
{
public:
  using PointType = Point<double, VDimension>;

  TSurfaceFixedPolygon() = delete;

  /** The distance from `point` to the polygon's boundary, negative inside (even-odd rule). */
  static double
  SignedDistance(const std::vector<PointType> & vertices, const PointType & point)
  {
    double nearest = std::numeric_limits<double>::infinity();
    bool   inside = false;
    for (std::size_t i = 0, n = vertices.size(); i < n; ++i)
    {
      const PointType & a = vertices[i];
      const PointType & b = vertices[(i + 1) % n];
      nearest = std::min(nearest, DistanceToSegment(point, a, b));
      // A crossing of the horizontal ray to the right of the point; an edge's lower end counts, its upper not.
      if ((a[1] > point[1]) != (b[1] > point[1]))
      {
        const double x = a[0] + (point[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
        inside = x > point[0] ? !inside : inside;
      }
    }
    return inside ? -nearest : nearest;
  }

  /** Empty when the polygon is simple; else a sentence naming two of its edges that meet. */
  static std::string
  SelfIntersection(const std::vector<PointType> & vertices)
  {
    const std::size_t n = vertices.size();
    for (std::size_t i = 0; i < n; ++i)
    {
      for (std::size_t j = i + 1; j < n; ++j)
      {
        const bool consecutive = j == i + 1 || (i == 0 && j == n - 1);
        // Consecutive edges share a vertex; they meet elsewhere only when they fold back along one line.
        const bool meet = consecutive ? FoldsBack(vertices, i, j) : SegmentsMeet(vertices, i, j);
        if (meet)
        {
          std::ostringstream message;
          message << "the polygon of fixed points crosses itself: its edges " << EdgeName(vertices, i) << " and "
                  << EdgeName(vertices, j) << " meet";
          return message.str();
        }
      }
    }
    return {};
  }

private:
  static double
  Cross(const PointType & o, const PointType & a, const PointType & b)
  {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  }

  static double
  DistanceToSegment(const PointType & p, const PointType & a, const PointType & b)
  {
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double length = dx * dx + dy * dy;
    const double t =
      length > 0.0 ? std::max(0.0, std::min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length)) : 0.0;
    return std::hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
  }

  /** Whether q, on the line through a and b, lies within their bounding box. */
  static bool
  WithinBox(const PointType & a, const PointType & b, const PointType & q)
  {
    return std::min(a[0], b[0]) <= q[0] && q[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= q[1] &&
           q[1] <= std::max(a[1], b[1]);
  }

  /** Whether the closed edges i and j meet (touching counts). */
  static bool
  SegmentsMeet(const std::vector<PointType> & vertices, std::size_t i, std::size_t j)
  {
    const std::size_t n = vertices.size();
    const PointType & a = vertices[i];
    const PointType & b = vertices[(i + 1) % n];
    const PointType & c = vertices[j];
    const PointType & d = vertices[(j + 1) % n];
    const double      d1 = Cross(c, d, a), d2 = Cross(c, d, b), d3 = Cross(a, b, c), d4 = Cross(a, b, d);
    if (((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)))
    {
      return true;
    }
    return (d1 == 0.0 && WithinBox(c, d, a)) || (d2 == 0.0 && WithinBox(c, d, b)) ||
           (d3 == 0.0 && WithinBox(a, b, c)) || (d4 == 0.0 && WithinBox(a, b, d));
  }

  /** Whether consecutive edges i and j lie along one line and overlap beyond their shared vertex. */
  static bool
  FoldsBack(const std::vector<PointType> & vertices, std::size_t i, std::size_t j)
  {
    const std::size_t n = vertices.size();
    // The shared vertex is the end of the earlier edge along the loop.
    const std::size_t first = (j == i + 1) ? i : j;
    const PointType & a = vertices[first];
    const PointType & shared = vertices[(first + 1) % n];
    const PointType & c = vertices[(first + 2) % n];
    const double      along = (a[0] - shared[0]) * (c[0] - shared[0]) + (a[1] - shared[1]) * (c[1] - shared[1]);
    return Cross(shared, a, c) == 0.0 && along > 0.0;
  }

  /** "P2 (x, y)-P3 (x, y)", counting the points from 1 as they were given. */
  static std::string
  EdgeName(const std::vector<PointType> & vertices, std::size_t i)
  {
    std::ostringstream name;
    for (const std::size_t k : { i, (i + 1) % vertices.size() })
    {
      name << (k == i ? "" : "-") << "P" << k + 1 << " (" << vertices[k][0] << ", " << vertices[k][1] << ")";
    }
    return name.str();
  }
};

} // end namespace itk

#endif
