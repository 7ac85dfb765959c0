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
#ifndef itkBSplineCurveDecomposition_h
#define itkBSplineCurveDecomposition_h

#include "itkBSplineElementTree.h"
#include "itkBSplineSnakeFitter.h"
#include "itkMesh.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace itk
{

/** \class BSplineCurveDecomposition
 * \brief Approximates a 2D point cloud of unknown topology by closed B-snakes: the outer contour, the residual
 * decomposition into a Boolean tree of elements, and a final refit of every traced contour (Liao and Medioni,
 * section 3, Figs. 2-4 and 17-19).
 *
 * The steps, each a named function:
 * 1. FitElement(): a B-snake initialised from the farthest points around the group's centre of mass (section 3.2)
 *    shrinks onto the group (BSplineSnakeFitter, Enclose).
 * 2. Its residual data points (farther than the tolerance tau from it) and bad spans (samples with no data point
 *    within tau) are clustered (PointCloudClusters, single linkage); a cluster with too few data points, or with
 *    none (a bad span with no data near it is acceptable), is dropped. Every other cluster is fitted in turn
 *    (step 1) as a child element: negative when it lies inside its parent (B = B \ P: a cavity, a hole, a gap
 *    between objects), positive otherwise (B = B u P: a missing part), recursively (section 3.1).
 * 3. ComposeRegion(): the tree is evaluated on a raster (the paper's "gray levels"); each child is widened by
 *    tau / 2 before it is added or taken away, so that no sliver stays across a cavity's mouth where the child's
 *    fit and the parent's differ by less than the tolerance.
 * 4. TraceContours(): the region's boundary is traced by the T-snake engine's label-image seeding, which gives
 *    closed, non-intersecting loops, counter-clockwise around the inside (holes clockwise).
 * 5. RefitContours(): each loop starts a B-snake fitted to the data points nearest it (BSplineSnakeFitter,
 *    Refit), which removes the raster's steps and the sharp angles the Boolean operations leave (Fig. 3a).
 *
 * The unit (the data's typical spacing, the median nearest-neighbour distance) and the tolerance (2.5 units, or
 * 2.5 times the noise measured as the spread of the points about local lines, whichever is larger) are found
 * from the data unless set.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension = 2>
class ITK_TEMPLATE_EXPORT BSplineCurveDecomposition
{
public:
  static_assert(VDimension == 2, "BSplineCurveDecomposition approximates planar point clouds");
  using PointType = Point<double, VDimension>;
  using CurveType = BSplineClosedCurve<VDimension>;
  using FitterType = BSplineSnakeFitter<VDimension>;
  using MeshType = Mesh<double, VDimension>;

  struct Settings
  {
    /** The data's unit length; 0: the median nearest-neighbour distance. */
    double unit{ 0.0 };
    /** tau, the distance within which a point counts as fitted; 0: from the unit and the noise. */
    double tolerance{ 0.0 };
    /** The spacing of the elements' control points in units; their number follows the initial curve's length. */
    double controlPointSpacing{ 4.0 };
    /** The spacing of the final contours' control points in units. */
    double refitControlPointSpacing{ 2.0 };
    /** W_int of the fits. */
    double smoothness{ 0.05 };
    /** The depth of the Boolean tree at most (the outer contour is depth 0). */
    unsigned int maximumDepth{ 6 };
    /** A cluster needs this many data points to become an element; 0: max(8, 2 tau / unit). */
    std::size_t minimumClusterPoints{ 0 };
  };

  BSplineCurveDecomposition(std::vector<PointType> points, Settings settings);

  /** Runs every step; throws std::runtime_error with one sentence when the data cannot be approximated. */
  void
  Run();

  /** The final closed curves, counter-clockwise around the inside. */
  const std::vector<CurveType> &
  GetContours() const
  {
    return m_Contours;
  }

  /** The final curves sampled at most min(1, unit) / 2 apart as closed loops of line cells. */
  typename MeshType::Pointer
  GetMesh() const;

  const std::vector<BSplineElement> &
  GetElements() const
  {
    return m_Elements;
  }

  const std::vector<CurveType> &
  GetElementCurves() const
  {
    return m_ElementCurves;
  }

  std::vector<std::pair<std::string, double>>
  GetStageSeconds() const
  {
    return m_StageSeconds;
  }

  double
  GetUnit() const
  {
    return m_Unit;
  }
  double
  GetTolerance() const
  {
    return m_Tolerance;
  }
  /** The noise: the median spread of the points about their local line. */
  double
  GetNoise() const
  {
    return m_Noise;
  }
  unsigned int
  GetNumberOfObjects() const
  {
    return m_Objects;
  }
  unsigned int
  GetNumberOfHoles() const
  {
    return m_Holes;
  }
  /** Data to result: the mean and largest distance from a data point to the nearest final curve. */
  double
  GetMeanDistance() const
  {
    return m_MeanDistance;
  }
  double
  GetMaximumDistance() const
  {
    return m_MaximumDistance;
  }

private:
  /** A group to fit: data points (indices into the cloud) and the bad-span samples of its parent. */
  struct Group
  {
    std::vector<std::size_t> data{};
    std::vector<PointType>   spans{};
  };

  /** The raster the elements are composed on. */
  struct Raster
  {
    PointType                  origin{};
    double                     spacing{ 1.0 };
    std::array<std::size_t, 2> size{};
  };
  using Mask = std::vector<std::uint8_t>;

  void
  CheckPoints() const;
  void
  CheckNotOnALine() const;
  void
  RequireSamplesWithinLimit() const;
  void
  EstimateUnitAndTolerance();
  long
  FitElement(const Group & group, long parent, unsigned int depth);
  /** A group's data points followed by its spans. */
  std::vector<PointType>
  GroupPoints(const Group & group) const;
  /** A fitter with this decomposition's unit, tolerance and W_int. */
  FitterType
  MakeFitter() const;
  std::size_t
  MinimumClusterPoints() const;
  double
  ElementControlPointSpacing() const;
  std::vector<Group>
  ChildGroups(const Group & group, const CurveType & curve) const;
  int
  SignInside(const CurveType & child, const CurveType & parent) const;
  static bool
  InsidePolygon(const std::vector<PointType> & polygon, const PointType & point);
  Raster
  ChooseRaster() const;
  Mask
  ComposeRegion(const Raster & raster) const;
  Mask
  ElementRegion(const Raster & raster, std::size_t element) const;
  Mask
  Fill(const Raster & raster, const CurveType & curve) const;
  void
  Widen(const Raster & raster, Mask & mask, double distance) const;
  std::vector<std::vector<PointType>>
  TraceContours(const Raster & raster, const Mask & region) const;
  void
  RefitContours(const std::vector<std::vector<PointType>> & loops);
  void
  Measure();

  std::vector<PointType>                      m_Points{};
  Settings                                    m_Settings{};
  double                                      m_Unit{ 1.0 };
  double                                      m_Tolerance{ 2.5 };
  double                                      m_Noise{ 0.0 };
  std::vector<BSplineElement>                 m_Elements{};
  std::vector<CurveType>                      m_ElementCurves{};
  std::vector<CurveType>                      m_Contours{};
  unsigned int                                m_Objects{ 0 };
  unsigned int                                m_Holes{ 0 };
  double                                      m_MeanDistance{ 0.0 };
  double                                      m_MaximumDistance{ 0.0 };
  std::vector<std::pair<std::string, double>> m_StageSeconds{};
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkBSplineCurveDecomposition.hxx"
#endif

#endif
