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
#ifndef itkBSplineElementJunctions_h
#define itkBSplineElementJunctions_h

#include "itkBSplineClosedSurface.h"
#include "itkBezierConnectingSurface.h"
#include "itkMath.h"
#include "itkPointCloudNeighbourhood.h"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace itk
{
namespace BSplineElementJunctionsDetail
{
/** A boundary B-snake's control points around its centre on the Gaussian sphere (the paper's eight, section 5). */
constexpr unsigned int
SnakePoints()
{
  return 8;
}
} // namespace BSplineElementJunctionsDetail


/** \class BSplineElementJunctions
 * \brief Joins the closed B-spline elements of a decomposition into one closed, oriented triangle mesh: each
 * element trimmed where another comes near, Bezier connecting surfaces G1 across every gap (Liao and Medioni,
 * section 4.4).
 *
 * Run():
 * 1. samples every element (outward triangles, at most `spacing` apart) and measures, at each sample, its clearance:
 *    the distance to the nearest sample of any other element of its tree, less the junction width delta;
 * 2. trims each element at clearance 0 (the zero of the clearance interpolated along the sample edges), so the
 *    part of an element within delta of another, where the two overlap or meet, is cut away on both;
 * 3. decides which of the remaining patches bound the object, and with which orientation, from the composed
 *    inside the caller gives (the Boolean tree evaluated on a raster; 4.4.5's polarity): a patch is kept when most
 *    of its samples have the inside on one side and the outside on the other, a side step along the normal away,
 *    and it is turned inward when the inside is on its outer side (the surface of a negative element);
 * 4. makes each boundary of the kept patches a closed B-snake on the element's (u, v) parameter space, mapped onto
 *    its Gaussian sphere (u the longitude, v the colatitude) as the paper does to initialise its boundary curves
 *    (4.4.6): about the boundary's centre there, the angular distance is a periodic cubic B-spline of the angle
 *    around it with 8 control points (the paper's count, section 5), fitted by least squares to the cut polygon's
 *    vertices; the element is cut again along the snakes. A boundary that is not star-shaped about its centre, a
 *    snake more than 0.15 rad off the polygon, or a new cut with other boundaries leaves the element's polygons;
 * 5. traces the boundaries (closed polygons in half-edge order) and pairs each with the boundary of the element
 *    that trimmed it (each boundary's nearest one on that element, both ways);
 * 6. joins each pair with a BezierConnectingSurface whose tangent lengths are fitted to the data points in the gap
 *    (4.4.7), and checks that the whole is closed, manifold at every edge and vertex, and consistently oriented.
 *
 * A junction the steps cannot build (a boundary with no partner, three elements meeting within delta, a patch that
 * is neither clearly kept nor clearly dropped) makes Run() report false with the reason; the caller keeps its
 * raster composition then. The paper initialises the boundary curves from the residual data on the Gaussian sphere
 * (4.4.6) and then tunes their control points in (u, v) to the data (4.4.7); here they start from the cut at a fixed
 * clearance, and only the strips' tangent lengths are tuned to the data, which keeps every junction closed by
 * construction.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension = 3>
class ITK_TEMPLATE_EXPORT BSplineElementJunctions
{
public:
  static_assert(VDimension == 3, "BSplineElementJunctions joins 3D surface elements");

  using VectorType = Eigen::Vector3d;
  using PointType = Point<double, 3>;
  using SurfaceType = BSplineClosedSurface;
  using Triangle = std::array<std::size_t, 3>;
  using InsideFunction = std::function<bool(const VectorType &)>;

  struct Settings
  {
    /** Samples and strip rows at most this far apart. */
    double spacing{ 0.5 };
    /** delta: an element is trimmed where another is nearer than this. */
    double junctionWidth{ 2.0 };
    /** The side step of the inside test along a patch's normal. */
    double sideStep{ 0.5 };
  };

  /** `trees[e]` names element e's tree (its root): elements trim only elements of their own tree, so two objects
   * that come close stay apart as the composition keeps them. */
  BSplineElementJunctions(const std::vector<SurfaceType> & surfaces,
                          std::vector<std::size_t>         trees,
                          const std::vector<PointType> &   data,
                          InsideFunction                   insideComposition,
                          Settings                         settings);

  /** True when every junction was built and the mesh is closed, manifold and oriented; otherwise GetReason(). */
  bool
  Run();

  const std::string &
  GetReason() const
  {
    return m_Reason;
  }
  const std::vector<VectorType> &
  GetPoints() const
  {
    return m_Points;
  }
  const std::vector<Triangle> &
  GetTriangles() const
  {
    return m_Triangles;
  }
  std::size_t
  GetNumberOfConnectingSurfaces() const
  {
    return m_ConnectingSurfaces;
  }
  /** The boundaries cut along B-snakes on the Gaussian sphere, and those left as the clearance's polygons. */
  std::size_t
  GetNumberOfBoundarySnakes() const
  {
    return m_BoundarySnakes;
  }
  std::size_t
  GetNumberOfBoundaryPolygons() const
  {
    return m_BoundaryPolygons;
  }
  /** For every strip triangle on a boundary edge, the angle (degrees) between its normal and the element's normal
   * there. G1 makes it the surface's turn over one strip row, so it falls with the spacing; without the strips the
   * elements would meet at a crease. */
  const std::vector<double> &
  GetJunctionAngles() const
  {
    return m_JunctionAngles;
  }

private:
  struct Element
  {
    std::vector<VectorType>  points{};
    std::vector<VectorType>  directions{};
    std::vector<VectorType>  normals{};
    std::vector<Triangle>    triangles{};
    std::vector<double>      clearance{};
    std::vector<std::size_t> nearestElement{};
  };

  /** An element's trimmed, oriented triangles over its own vertices (samples first, then the cut points). */
  struct Trimmed
  {
    std::vector<VectorType>  points{};
    std::vector<VectorType>  normals{};
    std::vector<VectorType>  directions{};
    std::vector<std::size_t> partner{};
    /** Vertices below this are the element's samples, the rest cut points. */
    std::size_t           samples{ 0 };
    std::vector<Triangle> triangles{};
  };

  /** A boundary as a closed B-snake on the element's Gaussian sphere: the angular distance from `centre` a periodic
   * cubic B-spline of the angle around it (section 4.4.6). */
  struct BoundarySnake
  {
    VectorType                                                       centre{ VectorType::UnitZ() };
    VectorType                                                       east{ VectorType::UnitX() };
    VectorType                                                       north{ VectorType::UnitY() };
    std::array<double, BSplineElementJunctionsDetail::SnakePoints()> radii{};
    bool                                                             keptInside{ false };

    /** (angle around the centre, angular distance from it) of a direction. */
    std::array<double, 2>
    Polar(const VectorType & direction) const
    {
      return { { std::atan2(direction.dot(north), direction.dot(east)),
                 std::acos(std::clamp(direction.dot(centre), -1.0, 1.0)) } };
    }
    /** The four control points and weights of the uniform periodic cubic at an angle. */
    static std::pair<std::array<unsigned int, 4>, std::array<double, 4>>
    Basis(double angle)
    {
      constexpr unsigned int                                        K = BSplineElementJunctionsDetail::SnakePoints();
      const double                                                  x = (angle / (2.0 * Math::pi) + 1.0) * K;
      const double                                                  base = std::floor(x);
      const double                                                  f = x - base;
      std::pair<std::array<unsigned int, 4>, std::array<double, 4>> weights;
      weights.second = { { (1.0 - f) * (1.0 - f) * (1.0 - f) / 6.0,
                           (3.0 * f * f * f - 6.0 * f * f + 4.0) / 6.0,
                           (-3.0 * f * f * f + 3.0 * f * f + 3.0 * f + 1.0) / 6.0,
                           f * f * f / 6.0 } };
      for (unsigned int a = 0; a < 4; ++a)
      {
        weights.first[a] = static_cast<unsigned int>((static_cast<long>(base) + a + 2 * K - 1) % K);
      }
      return weights;
    }
    double
    Radius(double angle) const
    {
      const auto weights = Basis(angle);
      double     radius = 0.0;
      for (unsigned int a = 0; a < 4; ++a)
      {
        radius += weights.second[a] * radii[weights.first[a]];
      }
      return radius;
    }
  };

  struct Loop
  {
    std::size_t              element{ 0 };
    std::size_t              partner{ 0 };
    std::vector<std::size_t> vertices{};
    VectorType               centre{ VectorType::Zero() };
  };

  void
  SampleElements();

  void
  MeasureClearance();

  /** The element's triangles cut at the zero of `clearance` (one value a sample; kept where positive). */
  Trimmed
  Trim(const Element & element, const std::vector<double> & clearance) const;

  bool
  KeepBoundingPatches(Trimmed & trimmed);

  /** Replaces the cut of a trimmed element and its boundary `cycles` by one along closed B-snakes fitted to those
   * boundaries on the Gaussian sphere, when each is star-shaped about its centre there and the snakes give as many
   * boundaries; otherwise the polygons of the clearance's zero stay. */
  void
  SmoothBoundaries(const Element & element, Trimmed & trimmed, std::vector<std::vector<std::size_t>> & cycles);

  static bool
  FitBoundarySnake(const Trimmed & trimmed, const std::vector<std::size_t> & cycle, BoundarySnake & snake);

  /** The closed boundaries of a set of oriented triangles, each in half-edge order. */
  bool
  BoundaryCycles(const std::vector<Triangle> & triangles, std::vector<std::vector<std::size_t>> & cycles);

  /** Adds the trimmed element's triangles to the mesh and its boundary `cycles` to `loops`. */
  void
  TraceLoops(std::size_t                                   element,
             const Trimmed &                               trimmed,
             const std::vector<std::vector<std::size_t>> & cycles,
             std::vector<Loop> &                           loops);

  bool
  PairLoops(const std::vector<Loop> & loops, std::vector<std::pair<std::size_t, std::size_t>> & pairs);

  void
  BuildConnectingSurface(const Loop & first, const Loop & second);

  void
  MeasureJunctionAngles(const std::vector<Triangle> & stripTriangles,
                        const Loop &                  first,
                        const Loop &                  second,
                        std::size_t                   interiorBase);

  bool
  CheckClosedManifoldOriented();

  std::vector<VectorType>
  GapData(const BezierConnectingSurface & strip) const;

  const std::vector<SurfaceType> & m_Surfaces;
  std::vector<std::size_t>         m_Trees{};
  PointCloudNeighbourhood<3>       m_Data;
  InsideFunction                   m_InsideComposition{};
  Settings                         m_Settings{};
  std::vector<Element>             m_Elements{};
  std::vector<std::size_t>         m_FirstVertexOf{};
  std::vector<VectorType>          m_Points{};
  std::vector<VectorType>          m_Normals{};
  std::vector<Triangle>            m_Triangles{};
  std::string                      m_Reason{};
  std::size_t                      m_ConnectingSurfaces{ 0 };
  std::size_t                      m_BoundarySnakes{ 0 };
  std::size_t                      m_BoundaryPolygons{ 0 };
  std::vector<double>              m_JunctionAngles{};
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkBSplineElementJunctions.hxx"
#endif

#endif
