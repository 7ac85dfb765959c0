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
#ifndef itkBSplineApproximationPointSetToMeshFilter_h
#define itkBSplineApproximationPointSetToMeshFilter_h

#include "itkBSplineCurveDecomposition.h"
#include "itkBSplineElementTree.h"
#include "itkBSplineSurfaceDecomposition.h"
#include "itkMeshSource.h"
#include "itkTSurfacesCompatibility.h"

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace itk
{

/** \class BSplineApproximationPointSetToMeshFilter
 * \brief Approximates a point cloud of unknown topology by B-splines, the method of Liao and Medioni ("Surface
 * approximation and complex object segmentation", sections 3-4): an itk::PointSet of boundary points in, an
 * itk::Mesh out (output 0), and the Boolean tree of the elements found (output 1, a BSplineElementTree).
 *
 * 2D: closed B-snakes (BSplineCurveDecomposition); the mesh is the final curves sampled at most min(1, unit) / 2
 * apart, as closed loops of line cells counter-clockwise around each object's inside (holes run clockwise).
 * 3D: closed B-spline surface elements (BSplineSurfaceDecomposition); the mesh is a closed, manifold surface of
 * outward triangles (right-hand rule).
 * The filter's parameters are those of the decompositions: Unit (0: the data's median nearest-neighbour
 * spacing; in 3D at least the largest part's extent / 64, see BSplineSurfaceDecomposition), Tolerance tau (0: from the
 * unit and the noise), the tree's depth and the smallest cluster; in 2D the control-point spacings and W_int, in 3D the
 * control mesh (meridians x rows).
 *
 * \ingroup TSurfaces
 */
template <typename TInputPointSet, typename TOutputMesh>
class ITK_TEMPLATE_EXPORT BSplineApproximationPointSetToMeshFilter : public MeshSource<TOutputMesh>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(BSplineApproximationPointSetToMeshFilter);

  using Self = BSplineApproximationPointSetToMeshFilter;
  using Superclass = MeshSource<TOutputMesh>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  static constexpr unsigned int Dimension = TOutputMesh::PointDimension;
  static_assert(TInputPointSet::PointDimension == Dimension, "the points and the mesh share their dimension");
  static_assert(Dimension == 2 || Dimension == 3,
                "BSplineApproximationPointSetToMeshFilter approximates 2D and 3D clouds");

  using InputPointSetType = TInputPointSet;
  using OutputMeshType = TOutputMesh;
  using DecompositionType =
    std::conditional_t<Dimension == 2, BSplineCurveDecomposition<2>, BSplineSurfaceDecomposition<3>>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(BSplineApproximationPointSetToMeshFilter, MeshSource);

  using Superclass::SetInput;
  void
  SetInput(const InputPointSetType * points)
  {
    this->ProcessObject::SetNthInput(0, const_cast<InputPointSetType *>(points));
  }
  const InputPointSetType *
  GetInput() const
  {
    return itkDynamicCastInDebugMode<const InputPointSetType *>(this->ProcessObject::GetInput(0));
  }

  /** Output 1: the Boolean tree of the elements. */
  const BSplineElementTree *
  GetElementTree() const
  {
    return itkDynamicCastInDebugMode<const BSplineElementTree *>(this->ProcessObject::GetOutput(1));
  }

  /** The data's unit length; 0 (default): the median nearest-neighbour spacing. */
  itkSetMacro(Unit, double);
  itkGetConstMacro(Unit, double);
  /** tau, the distance within which a point counts as fitted; 0 (default): max(2.5 units, 2.5 x the noise). */
  itkSetMacro(Tolerance, double);
  itkGetConstMacro(Tolerance, double);
  /** The elements' control-point spacing in units (default 4; at least 2 tau). */
  itkSetMacro(ControlPointSpacing, double);
  itkGetConstMacro(ControlPointSpacing, double);
  /** The final contours' control-point spacing in units (default 2; at least 0.8 tau). */
  itkSetMacro(RefitControlPointSpacing, double);
  itkGetConstMacro(RefitControlPointSpacing, double);
  /** W_int, the weight of the control polygon's bending (default 0.05). */
  itkSetMacro(Smoothness, double);
  itkGetConstMacro(Smoothness, double);
  /** The depth of the Boolean tree at most (default 6). */
  itkSetMacro(MaximumDepth, unsigned int);
  itkGetConstMacro(MaximumDepth, unsigned int);
  /** The data points a cluster needs to become an element; 0 (default): 2D max(8, 2 tau / unit), 3D 1% of the
   * element's points and at least 12. */
  itkSetMacro(MinimumClusterPoints, SizeValueType);
  itkGetConstMacro(MinimumClusterPoints, SizeValueType);
  /** 3D: the control mesh of each element, meridians around and rows from pole to pole (default 12 x 12, the
   * paper's section 5). */
  itkSetMacro(Meridians, unsigned int);
  itkGetConstMacro(Meridians, unsigned int);
  itkSetMacro(Rows, unsigned int);
  itkGetConstMacro(Rows, unsigned int);
  /** 3D: join the elements with Bezier connecting surfaces, G1 at the junctions (default on; the raster
   * composition's mesh where they cannot be built with its topology, see BSplineSurfaceDecomposition). */
  itkSetMacro(ConnectingSurfaces, bool);
  itkGetConstMacro(ConnectingSurfaces, bool);
  itkBooleanMacro(ConnectingSurfaces);

  /** After Update(): the unit and tolerance used, what was found, and the distances from the data to it. */
  itkGetConstMacro(UnitUsed, double);
  /** 3D: the data's median nearest-neighbour spacing, which the unit may exceed (2D: the unit used). */
  itkGetConstMacro(DataSpacing, double);
  itkGetConstMacro(ToleranceUsed, double);
  itkGetConstMacro(NumberOfObjects, unsigned int);
  /** 2D: the contours that bound holes; 3D: the genus summed over the objects. */
  itkGetConstMacro(NumberOfHoles, unsigned int);
  itkGetConstMacro(MeanDistance, double);
  itkGetConstMacro(MaximumDistance, double);
  const std::vector<std::pair<std::string, double>> &
  GetStageSeconds() const
  {
    return m_StageSeconds;
  }
  /** 3D, after Update(): "connecting surfaces" or "raster", why not connecting surfaces (or empty), how many
   * were built, and the median and largest angle at their junctions in degrees. */
  const std::string &
  GetJunctions() const
  {
    return m_Junctions;
  }
  const std::string &
  GetJunctionsFallback() const
  {
    return m_JunctionsFallback;
  }
  itkGetConstMacro(NumberOfConnectingSurfaces, SizeValueType);
  /** Their boundaries that are B-snakes on the elements' Gaussian spheres, and those left as polygons. */
  itkGetConstMacro(NumberOfBoundarySnakes, SizeValueType);
  itkGetConstMacro(NumberOfBoundaryPolygons, SizeValueType);
  std::array<double, 2>
  GetJunctionAngles() const
  {
    return m_JunctionAngles;
  }

protected:
  BSplineApproximationPointSetToMeshFilter();
  ~BSplineApproximationPointSetToMeshFilter() override = default;

  using DataObjectPointerArraySizeType = ProcessObject::DataObjectPointerArraySizeType;
  using Superclass::MakeOutput;
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType index) override;

  void
  GenerateOutputInformation() override
  {}

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  typename DecompositionType::Settings
  DecompositionSettings() const;
  void
  CopyMesh(const Mesh<double, Dimension> * mesh);
  void
  MeasureSurface(const Mesh<double, Dimension> * mesh, const std::vector<Point<double, Dimension>> & points);
  std::vector<typename DecompositionType::PointType>
  InputPoints() const;

  double                                      m_Unit{ 0.0 };
  double                                      m_Tolerance{ 0.0 };
  double                                      m_ControlPointSpacing{ 4.0 };
  double                                      m_RefitControlPointSpacing{ 2.0 };
  double                                      m_Smoothness{ 0.05 };
  unsigned int                                m_MaximumDepth{ 6 };
  SizeValueType                               m_MinimumClusterPoints{ 0 };
  unsigned int                                m_Meridians{ 12 };
  unsigned int                                m_Rows{ 12 };
  double                                      m_UnitUsed{ 0.0 };
  double                                      m_DataSpacing{ 0.0 };
  double                                      m_ToleranceUsed{ 0.0 };
  unsigned int                                m_NumberOfObjects{ 0 };
  unsigned int                                m_NumberOfHoles{ 0 };
  double                                      m_MeanDistance{ 0.0 };
  double                                      m_MaximumDistance{ 0.0 };
  std::vector<std::pair<std::string, double>> m_StageSeconds{};
  bool                                        m_ConnectingSurfaces{ true };
  std::string                                 m_Junctions{};
  std::string                                 m_JunctionsFallback{};
  SizeValueType                               m_NumberOfConnectingSurfaces{ 0 };
  SizeValueType                               m_NumberOfBoundarySnakes{ 0 };
  SizeValueType                               m_NumberOfBoundaryPolygons{ 0 };
  std::array<double, 2>                       m_JunctionAngles{ { 0.0, 0.0 } };
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkBSplineApproximationPointSetToMeshFilter.hxx"
#endif

#endif
