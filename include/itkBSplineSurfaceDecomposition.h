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
#ifndef itkBSplineSurfaceDecomposition_h
#define itkBSplineSurfaceDecomposition_h

#include "itkBSplineClosedSurface.h"
#include "itkBSplineElementJunctions.h"
#include "itkBSplineElementTree.h"
#include "itkBSplineSurfaceElementFitter.h"
#include "itkMesh.h"
#include "itkPointCloudClusters.h"
#include "itkPointCloudNeighbourhood.h"
#include "itkPointCloudSpan.h"

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace itk
{

/** \class BSplineSurfaceDecomposition
 * \brief Approximates a 3D point cloud of closed objects of any genus by a Boolean tree of closed B-spline surface
 * elements and turns the result into one closed, oriented, manifold triangle mesh (Liao and Medioni, sections 3.1,
 * 4.2 and 4.4.5).
 *
 * Run():
 * 1. checks the input (at least 20 finite points, not all on a plane or a line) and finds the unit, unless given:
 *    the data's spacing (the median nearest-neighbour distance), but at least the largest part's extent over
 *    PartExtentInUnits. An element's net is 12 x 12 whatever the part's size, so what it can follow within a
 *    tolerance of two units is a fixed fraction of the part; a denser cloud than that does not make the net finer,
 *    it only makes the tolerance smaller than the net's error, and every shortfall became a child. Measured: the
 *    vertices of a T-surface of an oblique torus (extent 42, spacing 0.24, 16 002 points) gave 3 objects and a
 *    chain of 7 elements in 221 s with the spacing as unit; 1 object of genus 1, 2 elements, in 4 s with 0.7;
 *    at 0.48 the right topology but 8 elements and 2.5 units off the data. The randomised family of
 *    benchmarks/point_clouds_3d.py (parts 28-37 across, spacing 0.585) keeps its unit;
 * 2. splits the cloud into its physically separate parts (single linkage at 1.5 or 2.5 units when that leaves no
 *    part under 2% of the points, else at three first tolerances, 6 units) and
 *    fits one outer element to each (BSplineSurfaceElementFitter). The paper fits one outer element to all the
 *    points and separates objects later by a difference (Figs. 2d-e, 20); separating what single linkage already
 *    separates gives each object an element of its own and leaves the difference for what is really connected.
 *    These outer elements are the roots of the tree (parent -1);
 * 3. the tolerance, unless given, is three times the median data-to-surface distance of the outer fits, kept
 *    between 2 and 4 units: the fit's spread sets how far a point may be and still be "well fitted";
 * 4. decomposition (4.2): the residual data points of an element (farther than the tolerance) and its bad-patch
 *    samples (no data point within the tolerance) are clustered together (PointCloudClusters, linked at twice the
 *    tolerance plus a unit, which bridges the band along a mouth where neither kind occurs); groups with fewer
 *    residual points than minimumClusterPoints (0: 1% of the element's points, at least 12), bad patches alone
 *    included, are dropped (3.1: such a bad span is "acceptable because no data points are nearby"); each
 *    remaining group is fitted as a new element, recursively, down to maximumDepth (at most 64 elements). The
 *    group's bad-patch samples are moved out by a tolerance along the parent's normal, and the well fitted data
 *    within 1.5 tolerances of the group (its rim and its junction) join it, so that the element passes through the
 *    parent's skin where the two meet: across a whole mouth, or into the wall a bar in a tunnel stands on;
 * 5. a group whose residual data lies mostly inside its parent gives a negative element (B = B \ P), otherwise a
 *    positive one (B = B u P) (3.1; the paper compares gray levels of the two regions, we look the residual points up
 *    in the parent's raster). The sign is relative to the parent; the absolute polarity is the product of the signs
 *    on the path to the root, which is what evaluating the tree bottom-up composes (4.4.5: a negative element of a
 *    negative element is positive);
 * 6. composition: every element's inside is rasterised (winding number of its sampled triangles along voxel rows,
 *    so a surface that folds over itself still has a well defined inside) on one raster of half a unit; a child
 *    grows where it meets its parent's skin (within that distance of it), by half a unit if positive, by 1.5 units
 *    if negative (a parent sagging into a wide mouth would otherwise keep a lid there); the tree is evaluated
 *    bottom-up (positive children first, then negative ones); the result is closed, then opened, by one voxel (a
 *    lip one voxel thin touching the rest diagonally became a handle in the engine's triangulation), and specks and
 *    cavities smaller than a ball of 1.5 units are removed;
 * 7. the composed raster becomes a mesh through the engine (SimplicialGrid on the raster, TopologyAdaptiveModel
 *    seeded from the labels, TSurfaceModelToMesh), which is closed, manifold and outward by construction;
 * 7b. unless Settings::connectingSurfaces is false, the elements are joined by Bezier connecting surfaces
 *    (BSplineElementJunctions, section 4.4: cut where another element of the tree is within the tolerance, the
 *    patches on the raster's boundary kept with its polarity, each gap spanned by a strip G1 with both). That
 *    mesh replaces the raster's when it is closed, manifold, oriented, encloses a volume and has the raster's
 *    number of pieces and Euler characteristic; otherwise GetJunctionsFallback() says why the raster's stays;
 * 8. every vertex is moved, in five passes, onto the plane of the data near it (Gaussian-weighted centroid and
 *    principal normal within two units) with a tangential Laplacian term for even triangles; a move that would
 *    flip a triangle or stretch an edge beyond one unit is halved, then dropped. The topology of step 7 is kept.
 *
 * Known limits (measured):
 * - two objects closer than the narrowest separating link (1.5 units) get one outer element, which squeezes
 *   through their holes; the residual data of each hole then lies outside it and the holes come out positive
 *   (filled). The paper's single negative element separating the two is not found. (Fig. 20's tori, 2 units
 *   apart, are separated since the parts are first sought at 1.5 and 2.5 units: see SeparateParts());
 * - a hole the outer element wraps through with both sheets on the data leaves no residual, and a group of bad
 *   patches alone is dropped (as 3.1 says), so the hole is missed: a sphere (R 12) with a handle of tube radius 2.5
 *   came out genus 0 (with tube radius 3, genus 1), and so did a torus whose hole is narrower than about two
 *   tolerances (R 6, r 4: a 4-unit hole);
 * - objects smaller than a ball of about 1.5 units are removed with the specks;
 * - each element keeps a byte raster (up to 2^24 voxels), so memory grows with elements x raster.
 *
 * - connecting surfaces join two elements at a time: where one element's cut boundary has no single counterpart on
 *   the other (two tori 2 units apart, a cross tunnel met by two elements at each mouth) the raster's mesh is kept.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension = 3>
class ITK_TEMPLATE_EXPORT BSplineSurfaceDecomposition
{
public:
  static_assert(VDimension == 3, "BSplineSurfaceDecomposition approximates 3D point clouds");

  using PointType = Point<double, 3>;
  using VectorType = Eigen::Vector3d;
  using MeshType = Mesh<double, 3>;
  using SurfaceType = BSplineClosedSurface;

  struct Settings
  {
    /** 0: the data's spacing, at least the largest part's extent / PartExtentInUnits (see Run()). */
    double unit{ 0.0 };
    /** 0: derived from the unit and the fit's spread. */
    double       tolerance{ 0.0 };
    unsigned int maximumDepth{ 4 };
    /** 0: derived (1% of the element's points, at least 12). */
    std::size_t  minimumClusterPoints{ 0 };
    unsigned int meridians{ 12 };
    unsigned int rows{ 12 };
    /** Join the elements with Bezier connecting surfaces (BSplineElementJunctions) where they can be built with
     * the raster composition's topology; false: always the raster composition's mesh. */
    bool connectingSurfaces{ true };
  };

  BSplineSurfaceDecomposition(std::vector<PointType> points, Settings settings);

  /** Throws std::runtime_error with one sentence for fewer than 20 points, non-finite coordinates, points all on a
   * plane or a line, or a fit that fails. */
  void
  Run();

  /** Closed, manifold, outward triangles (right-hand rule). */
  typename MeshType::Pointer
  GetMesh() const
  {
    return m_Mesh;
  }

  const std::vector<BSplineElement> &
  GetElements() const
  {
    return m_Elements;
  }

  /** The fitted surfaces, in the order of GetElements(). */
  const std::vector<SurfaceType> &
  GetSurfaces() const
  {
    return m_Surfaces;
  }

  /** Seconds per stage, in order: "initialise" (checks, unit, components, initial surfaces are inside "fit"),
   * "fit" (element fitting, all elements), "decompose" (residuals, bad patches, clusters, signs), "compose"
   * (rasters and the Boolean tree), "mesh" (the engine's mesh), "join" (connecting surfaces), "refine" (vertices onto
   * the data). */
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
  /** The data's spacing: the median nearest-neighbour distance (measured even when the unit is given). */
  double
  GetSpacing() const
  {
    return m_Spacing;
  }
  double
  GetTolerance() const
  {
    return m_Tolerance;
  }

  /** How the mesh was joined: "connecting surfaces" or "raster". */
  const std::string &
  GetJunctions() const
  {
    return m_Junctions;
  }
  /** Why the connecting surfaces were not used, when they were not (empty otherwise, or when not asked for). */
  const std::string &
  GetJunctionsFallback() const
  {
    return m_JunctionsFallback;
  }
  std::size_t
  GetNumberOfConnectingSurfaces() const
  {
    return m_ConnectingSurfaces;
  }
  /** The connecting surfaces' boundaries cut along B-snakes on the elements' Gaussian spheres, and those left as
   * the clearance's polygons (BSplineElementJunctions::SmoothBoundaries()). */
  std::array<std::size_t, 2>
  GetBoundaryCurves() const
  {
    return m_BoundaryCurves;
  }
  /** The median and largest angle (degrees) at the connecting surfaces' boundary edges (see
   * BSplineElementJunctions::GetJunctionAngles()); 0 without connecting surfaces. */
  std::array<double, 2>
  GetJunctionAngles() const
  {
    return m_JunctionAngles;
  }

private:
  using Mask = std::vector<std::uint8_t>;
  using FitterType = BSplineSurfaceElementFitter<3>;

  struct Raster
  {
    VectorType                 origin{ VectorType::Zero() };
    double                     spacing{ 1.0 };
    std::array<std::size_t, 3> size{ { 0, 0, 0 } };

    std::size_t
    Count() const
    {
      return size[0] * size[1] * size[2];
    }
    std::size_t
    Index(std::size_t i, std::size_t j, std::size_t k) const
    {
      return i + size[0] * (j + size[1] * k);
    }
  };

  struct Pending
  {
    std::vector<PointType> points{};
    long                   parent{ -1 };
    unsigned int           depth{ 0 };
    int                    sign{ 1 };
  };

  /** Well fitted data points within this many tolerances of a group's bad patches (its rim) or of its residual
   * data (its junction) join the group's fit. */
  static constexpr double JoiningFactor = 1.5;
  /** A positive child grows by this many units where it meets its parent's surface, a negative one by the second. */
  static constexpr double BandDilation = 0.5;
  static constexpr double NegativeBandDilation = 1.5;
  /** The unit is at least the largest part's extent (its bounding box's longest side) over this. */
  static constexpr double PartExtentInUnits = 64.0;
  /** A cloud whose spacing is below this many units is thinned to about a unit for the fits (see Run()). */
  static constexpr double ThinnedBelow = 0.8;
  /** The narrow links, in units, tried before the widest to separate objects that come close. */
  static constexpr std::array<double, 2> SeparatingLinks{ { 1.5, 2.5 } };
  /** The junctions' inside test steps this many raster voxels to either side of a patch. */
  static constexpr double SideStepInVoxels = 1.5;

  void
  CheckInput() const;

  double
  MedianSpacing() const;

  /** Single-linkage parts of the points: at the first of SeparatingLinks (units) that splits them into parts of at
   * least 2% of the points (and 20) each, else at `widestLink`. */
  std::vector<std::vector<std::size_t>>
  SeparateParts(const std::vector<PointType> & points, double widestLink) const;

  /** The points, each kept unless a point kept before it lies within `radius`. */
  std::vector<PointType>
  ThinnedPoints(double radius) const;

  /** The largest bounding-box side among the parts that single linkage at `linkDistance` separates. */
  double
  LargestPartExtent(double linkDistance) const;

  void
  ChooseRaster();

  typename FitterType::Settings
  FitterSettings(double tolerance) const;

  std::size_t
  AddElement(const Pending & pending, const SurfaceType & surface, double meanDistance, int sign);

  void
  Decompose(std::size_t element, const FitterType & fitter);

  Mask
  Rasterize(const SurfaceType & surface) const;

  Mask
  Dilate(const Mask & mask, double radius) const;

  bool
  IsInside(const Mask & mask, const PointType & point) const;

  static Mask
  Complement(const Mask & mask);

  Mask
  Open(const Mask & mask, double radius) const;

  Mask
  Close(const Mask & mask, double radius) const;

  Mask
  Region(std::size_t element) const;

  void
  RemoveSmallPieces(Mask & mask) const;

  void
  BuildMesh(const Mask & inside);

  /** Replaces the raster mesh by the elements joined with connecting surfaces when they can be built and have the
   * raster mesh's number of pieces and Euler characteristic. */
  void
  JoinElements(const Mask & inside);

  /** One attempt at junction width `width`: empty when it replaced the mesh (whose pieces and Euler characteristic
   * are `rasterShape`), else why not. */
  std::string
  JoinElementsAtWidth(const Mask &                         inside,
                      const std::vector<std::size_t> &     trees,
                      const std::pair<std::size_t, long> & rasterShape,
                      double                               width);

  /** The number of pieces and the Euler characteristic of a closed triangle mesh. */
  static std::pair<std::size_t, long>
  SurfaceShape(std::size_t points, const std::vector<std::array<std::size_t, 3>> & triangles);

  void
  RefineMesh();

  void
  AddSeconds(const std::string & stage, double seconds);

  std::vector<PointType>                      m_Points{};
  Settings                                    m_Settings{};
  double                                      m_Unit{ 0.0 };
  double                                      m_Spacing{ 0.0 };
  double                                      m_Tolerance{ 0.0 };
  Raster                                      m_Raster{};
  std::vector<BSplineElement>                 m_Elements{};
  std::vector<SurfaceType>                    m_Surfaces{};
  std::vector<Mask>                           m_Insides{};
  std::vector<std::vector<std::size_t>>       m_Children{};
  typename MeshType::Pointer                  m_Mesh{};
  std::string                                 m_Junctions{ "raster" };
  std::string                                 m_JunctionsFallback{};
  std::size_t                                 m_ConnectingSurfaces{ 0 };
  std::array<std::size_t, 2>                  m_BoundaryCurves{ { 0, 0 } };
  std::array<double, 2>                       m_JunctionAngles{ { 0.0, 0.0 } };
  std::vector<std::pair<std::string, double>> m_StageSeconds{};
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkBSplineSurfaceDecomposition.hxx"
#endif

#endif
