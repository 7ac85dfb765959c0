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
#ifndef itkPointCloudPhantoms_h
#define itkPointCloudPhantoms_h

#include "itkPoint.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace itk
{

/** \class PointCloudPhantoms
 * \brief Point clouds with exact boundaries for the B-snake approximation's tests and benchmarks, of the kinds of
 * Liao and Medioni's section 5: polygons with deep concavities, objects with holes, objects close together,
 * sampled one unit apart, optionally with half of the points removed and every coordinate shifted by up to a
 * given jitter (Fig. 19).
 * \ingroup TSurfaces
 */
class PointCloudPhantoms
{
public:
  using PointType = Point<double, 2>;
  /** A closed polygon; counter-clockwise for an object's outline, clockwise for a hole. */
  using Polygon = std::vector<PointType>;

  struct Scene
  {
    std::vector<Polygon> polygons{};
    unsigned int         objects{ 0 };
    unsigned int         holes{ 0 };
  };

  PointCloudPhantoms() = delete;

  static PointType
  P(double x, double y)
  {
    PointType point;
    point[0] = x;
    point[1] = y;
    return point;
  }

  /** Two objects 20 units apart (Fig. 18's kind): an E whose two slots are 50 deep and 20 wide, and a block with a
   * rectangular hole; offset moves the scene. */
  static Scene
  CombAndFrame(double offsetX = 0.0, double offsetY = 0.0)
  {
    Scene scene;
    auto  q = [&](double x, double y) { return P(x + offsetX, y + offsetY); };
    scene.polygons.push_back({ q(20, 20),
                               q(90, 20),
                               q(90, 60),
                               q(40, 60),
                               q(40, 80),
                               q(90, 80),
                               q(90, 120),
                               q(40, 120),
                               q(40, 140),
                               q(90, 140),
                               q(90, 180),
                               q(20, 180) });
    scene.polygons.push_back({ q(110, 30), q(180, 30), q(180, 170), q(110, 170) });
    scene.polygons.push_back({ q(130, 70), q(130, 130), q(160, 130), q(160, 70) });
    scene.objects = 2;
    scene.holes = 1;
    return scene;
  }

  /** Two U shapes whose deep cavities face each other (Fig. 17's kind). */
  static Scene
  TwoConcaveShapes()
  {
    Scene scene;
    scene.polygons.push_back(
      { P(20, 20), P(90, 20), P(90, 45), P(45, 45), P(45, 155), P(90, 155), P(90, 180), P(20, 180) });
    scene.polygons.push_back(
      { P(180, 20), P(180, 180), P(105, 180), P(105, 150), P(150, 150), P(150, 50), P(105, 50), P(105, 20) });
    scene.objects = 2;
    scene.holes = 0;
    return scene;
  }

  /** A disc of radius 40 with a round hole of radius 15 off its centre. */
  static Scene
  Ring()
  {
    Scene scene;
    scene.polygons.push_back(Circle(100, 100, 40, false));
    scene.polygons.push_back(Circle(110, 95, 15, true));
    scene.objects = 1;
    scene.holes = 1;
    return scene;
  }

  static Polygon
  Circle(double cx, double cy, double radius, bool clockwise)
  {
    Polygon    polygon;
    const auto sides = static_cast<int>(std::ceil(6.283185307179586 * radius));
    for (int k = 0; k < sides; ++k)
    {
      const double angle = (clockwise ? -1.0 : 1.0) * 6.283185307179586 * k / sides;
      polygon.push_back(P(cx + radius * std::cos(angle), cy + radius * std::sin(angle)));
    }
    return polygon;
  }

  /** Points one `spacing` apart along every polygon; `keep` of them kept at random, each coordinate shifted by a
   * uniform amount in [-jitter, jitter]. */
  static std::vector<PointType>
  Sample(const Scene & scene, double spacing, double keep, double jitter, unsigned int seed)
  {
    std::mt19937                           random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_real_distribution<double> shift(-jitter, jitter);
    std::vector<PointType>                 points;
    for (const Polygon & polygon : scene.polygons)
    {
      for (std::size_t i = 0; i < polygon.size(); ++i)
      {
        const PointType & a = polygon[i];
        const PointType & b = polygon[(i + 1) % polygon.size()];
        const double      length = a.EuclideanDistanceTo(b);
        const auto        steps = static_cast<int>(std::ceil(length / spacing));
        for (int s = 0; s < steps; ++s)
        {
          const double t = static_cast<double>(s) / steps;
          if (unit(random) >= keep)
          {
            continue;
          }
          PointType point = P(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
          if (jitter > 0.0)
          {
            point[0] += shift(random);
            point[1] += shift(random);
          }
          points.push_back(point);
        }
      }
    }
    return points;
  }

  /** The distance from a point to the scene's boundary. */
  static double
  DistanceToBoundary(const Scene & scene, const PointType & point)
  {
    double best = 1e300;
    for (const Polygon & polygon : scene.polygons)
    {
      for (std::size_t i = 0; i < polygon.size(); ++i)
      {
        const PointType & a = polygon[i];
        const PointType & b = polygon[(i + 1) % polygon.size()];
        const double      dx = b[0] - a[0];
        const double      dy = b[1] - a[1];
        const double      lengthSquared = dx * dx + dy * dy;
        double t = lengthSquared > 0.0 ? ((point[0] - a[0]) * dx + (point[1] - a[1]) * dy) / lengthSquared : 0.0;
        t = std::max(0.0, std::min(1.0, t));
        const double ex = a[0] + t * dx - point[0];
        const double ey = a[1] + t * dy - point[1];
        best = std::min(best, std::sqrt(ex * ex + ey * ey));
      }
    }
    return best;
  }
};

} // namespace itk

#endif
