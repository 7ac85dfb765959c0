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
#ifndef itkSuperquadricCellSkin_h
#define itkSuperquadricCellSkin_h

#include "itkSuperquadricCell.h"
#include "itkTSurfacesWorkerTeam.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace itk
{

/** \class SuperquadricCellSkin
 * \brief The parametric skin of a superquadric cell sampled into small elements of nearly equal size, over
 * which the fitting integrates its forces (thesis App. C.1: "we scale or warp the material coordinates u of a
 * cell to create a more even distribution of cell nodes").
 *
 * The material coordinates are re-spaced by arc length of the deformed skin: in 2D along the whole contour;
 * in 3D along the meridian v = 0 for the latitude u and along the equator u = 0 for the longitude v (a
 * separable warp). Barr's parametrisation alone crowds the nodes near the "corners" of a square cell, and
 * its derivative is infinite there (|sin u|^eps near u = 0), so the arc length is measured over the polar
 * angle of the primitive, which is smooth, and mapped to Barr's coordinates (PolarToMaterial()).
 *
 * Each element carries its material coordinates (at its middle), its skin point there and its outward
 * vector area: the outward normal times its length (2D) or area (3D). Elements are the segments between
 * consecutive nodes (2D) or the quadrilaterals of the (u, v) grid (3D, vector area half the cross product of
 * the diagonals; the rows at the poles are triangles), so the vector areas of a closed skin sum to zero and
 * a sum over elements is an exact integral over the polygon / polyhedron through the nodes.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT SuperquadricCellSkin
{
public:
  using CellType = SuperquadricCell<VDimension>;
  using VectorType = typename CellType::VectorType;
  using MaterialPointType = typename CellType::MaterialPointType;
  static constexpr unsigned int MaterialDimension = CellType::MaterialDimension;

  struct Element
  {
    MaterialPointType material;
    VectorType        point;
    VectorType        areaVector;
  };

  /** Samples the skin into `resolution` elements around the contour (2D) or around the equator, with half as
   * many rows from pole to pole (3D). A resolution below 8 is raised to 8. */
  SuperquadricCellSkin(const CellType & cell, unsigned int resolution);

  const std::vector<Element> &
  GetElements() const
  {
    return m_Elements;
  }
  /** The nodes, physical: the contour in order (2D); the grid row by row from the south pole (3D). */
  const std::vector<VectorType> &
  GetNodes() const
  {
    return m_Nodes;
  }
  /** Columns of the node grid (2D: the number of nodes, 3D: the longitudes). */
  unsigned int
  GetColumns() const
  {
    return m_Columns;
  }

  /** The area (2D) or volume (3D) enclosed by the sampled skin, by the divergence theorem. */
  double
  EnclosedMeasure() const;
  /** The length (2D) or area (3D) of the sampled skin. */
  double
  BoundaryMeasure() const;

  /** `count + 1` material coordinates from `start` to `end` that cut the curve into pieces of equal arc length
   * (the curve is sampled 16 times as finely to measure it). */
  static std::vector<double>
  EvenBoundaries(const std::function<VectorType(double)> & curve, double start, double end, unsigned int count);

  /** Barr's material coordinate of the point of a superellipse with semi-axes `first`, `second` and squareness
   * `squareness` that lies in the direction `angle` from its centre. */
  static double
  PolarToMaterial(double angle, double first, double second, double squareness);

private:
  void
  SampleContour(const CellType & cell, unsigned int resolution);
  void
  SampleSurface(const CellType & cell, unsigned int resolution);

  std::vector<Element>    m_Elements{};
  std::vector<VectorType> m_Nodes{};
  unsigned int            m_Columns{ 0 };
};

template <unsigned int VDimension>
SuperquadricCellSkin<VDimension>::SuperquadricCellSkin(const CellType & cell, unsigned int resolution)
{
  resolution = std::max(resolution, 8u);
  if constexpr (VDimension == 2)
  {
    SampleContour(cell, resolution);
  }
  else
  {
    SampleSurface(cell, resolution);
  }
}

template <unsigned int VDimension>
std::vector<double>
SuperquadricCellSkin<VDimension>::EvenBoundaries(const std::function<VectorType(double)> & curve,
                                                 double                                    start,
                                                 double                                    end,
                                                 unsigned int                              count)
{
  const unsigned int fine = 16 * count;
  const double       step = (end - start) / fine;
  // The fine samples are the skin's main cost and independent of each other: on the worker team.
  std::vector<VectorType> samples(fine + 1);
  auto                    sample = [&](std::size_t k) { samples[k] = curve(start + static_cast<double>(k) * step); };
  TSurfacesDetail::ForEachIndex(samples.size(), samples.size() >= 256, sample);
  std::vector<double> length(fine + 1, 0.0);
  for (unsigned int k = 1; k <= fine; ++k)
  {
    length[k] = length[k - 1] + (samples[k] - samples[k - 1]).norm();
  }
  std::vector<double> boundaries(count + 1);
  boundaries.front() = start;
  boundaries.back() = end;
  unsigned int k = 0;
  for (unsigned int i = 1; i < count; ++i)
  {
    const double target = length[fine] * i / count;
    while (k + 1 < fine && length[k + 1] < target)
    {
      ++k;
    }
    const double piece = length[k + 1] - length[k];
    const double fraction = piece > 0.0 ? (target - length[k]) / piece : 0.0;
    boundaries[i] = start + (k + fraction) * step;
  }
  return boundaries;
}

template <unsigned int VDimension>
double
SuperquadricCellSkin<VDimension>::PolarToMaterial(double angle, double first, double second, double squareness)
{
  // The skin point of the primitive in direction `angle` is r (cos angle, sin angle); Barr's coordinate of it
  // follows from cos u ~ sgn(x) |x / first|^(1/eps), sin u ~ sgn(y) |y / second|^(1/eps), and r cancels.
  return std::atan2(CellType::SignedPower(std::sin(angle) / second, 1.0 / squareness),
                    CellType::SignedPower(std::cos(angle) / first, 1.0 / squareness));
}

template <unsigned int VDimension>
void
SuperquadricCellSkin<VDimension>::SampleContour(const CellType & cell, unsigned int resolution)
{
  // Barr's u has an infinite derivative at the "corners" of a square cell (|sin u|^eps near u = 0), so the
  // arc length is measured over the polar angle of the primitive, which is smooth, and mapped to u after.
  const typename CellType::VectorType semiAxes = cell.GetSemiAxes();
  const double                        eps = cell.GetSquareness()[0];
  auto material = [&](double angle) { return PolarToMaterial(angle, semiAxes[0], semiAxes[1], eps); };
  auto contour = [&](double angle) { return cell.SkinPoint(MaterialPointType::Constant(material(angle))); };
  const std::vector<double> boundaries = EvenBoundaries(contour, -M_PI, M_PI, resolution);
  m_Columns = resolution;
  for (unsigned int i = 0; i < resolution; ++i)
  {
    m_Nodes.push_back(contour(boundaries[i]));
  }
  for (unsigned int i = 0; i < resolution; ++i)
  {
    const VectorType along = m_Nodes[(i + 1) % resolution] - m_Nodes[i];
    Element          element;
    element.material = MaterialPointType::Constant(material(0.5 * (boundaries[i] + boundaries[i + 1])));
    element.point = cell.SkinPoint(element.material);
    // The contour runs counter-clockwise (rotation, taper and bend keep the orientation): outward is to the right.
    element.areaVector = VectorType(along[1], -along[0]);
    m_Elements.push_back(element);
  }
}

template <unsigned int VDimension>
void
SuperquadricCellSkin<VDimension>::SampleSurface(const CellType & cell, unsigned int resolution)
{
  // As in 2D, over polar angles: the latitude along the meridian in the plane of the first and last axes,
  // the longitude along the equator.
  const typename CellType::VectorType semiAxes = cell.GetSemiAxes();
  const auto &                        eps = cell.GetSquareness();
  auto latitudeOf = [&](double angle) { return PolarToMaterial(angle, semiAxes[0], semiAxes[VDimension - 1], eps[0]); };
  auto longitudeOf = [&](double angle) {
    return PolarToMaterial(angle, semiAxes[0], semiAxes[1], eps[MaterialDimension - 1]);
  };
  auto at = [&cell](double u, double v) {
    MaterialPointType material;
    material[0] = u;
    material[MaterialDimension - 1] = v;
    return cell.SkinPoint(material);
  };
  const unsigned int  rows = std::max(resolution / 2, 4u);
  std::vector<double> latitudes =
    EvenBoundaries([&](double angle) { return at(latitudeOf(angle), 0.0); }, -0.5 * M_PI, 0.5 * M_PI, rows);
  std::vector<double> longitudes =
    EvenBoundaries([&](double angle) { return at(0.0, longitudeOf(angle)); }, -M_PI, M_PI, resolution);
  std::vector<double> latitudeMiddles(rows), longitudeMiddles(resolution);
  for (unsigned int i = 0; i < rows; ++i)
  {
    latitudeMiddles[i] = latitudeOf(0.5 * (latitudes[i] + latitudes[i + 1]));
  }
  for (unsigned int j = 0; j < resolution; ++j)
  {
    longitudeMiddles[j] = longitudeOf(0.5 * (longitudes[j] + longitudes[j + 1]));
  }
  std::transform(latitudes.begin(), latitudes.end(), latitudes.begin(), latitudeOf);
  std::transform(longitudes.begin(), longitudes.end(), longitudes.begin(), longitudeOf);
  m_Columns = resolution;
  // Each node and each element is one skin evaluation, independent of the others: on the worker team.
  m_Nodes.resize(static_cast<std::size_t>(rows + 1) * resolution);
  auto nodeAt = [&](std::size_t index) {
    m_Nodes[index] = at(latitudes[index / resolution], longitudes[index % resolution]);
  };
  TSurfacesDetail::ForEachIndex(m_Nodes.size(), m_Nodes.size() >= 256, nodeAt);
  m_Elements.resize(static_cast<std::size_t>(rows) * resolution);
  auto elementAt = [&](std::size_t index) {
    const std::size_t  i = index / resolution;
    const std::size_t  j = index % resolution;
    const std::size_t  next = (j + 1) % resolution;
    const VectorType & a = m_Nodes[i * resolution + j];
    const VectorType & b = m_Nodes[(i + 1) * resolution + j];
    const VectorType & c = m_Nodes[(i + 1) * resolution + next];
    const VectorType & d = m_Nodes[i * resolution + next];
    Element &          element = m_Elements[index];
    element.material[0] = latitudeMiddles[i];
    element.material[MaterialDimension - 1] = longitudeMiddles[j];
    element.point = cell.SkinPoint(element.material);
    // Outward for increasing latitude and longitude (checked on the sphere by the tests' divergence theorem).
    element.areaVector = 0.5 * (d - b).cross(c - a);
  };
  TSurfacesDetail::ForEachIndex(m_Elements.size(), m_Elements.size() >= 256, elementAt);
}

template <unsigned int VDimension>
double
SuperquadricCellSkin<VDimension>::EnclosedMeasure() const
{
  // The divergence theorem on the polygon (shoelace) or the triangulated polyhedron through the nodes.
  double measure = 0.0;
  if constexpr (VDimension == 2)
  {
    for (unsigned int i = 0; i < m_Nodes.size(); ++i)
    {
      const VectorType & a = m_Nodes[i];
      const VectorType & b = m_Nodes[(i + 1) % m_Nodes.size()];
      measure += 0.5 * (a[0] * b[1] - a[1] * b[0]);
    }
  }
  else
  {
    const unsigned int columns = m_Columns;
    const unsigned int rows = static_cast<unsigned int>(m_Nodes.size()) / columns - 1;
    for (unsigned int i = 0; i < rows; ++i)
    {
      for (unsigned int j = 0; j < columns; ++j)
      {
        const unsigned int next = (j + 1) % columns;
        const VectorType & a = m_Nodes[i * columns + j];
        const VectorType & b = m_Nodes[(i + 1) * columns + j];
        const VectorType & c = m_Nodes[(i + 1) * columns + next];
        const VectorType & d = m_Nodes[i * columns + next];
        // Two triangles a-b-c and a-c-d, each a signed tetrahedron with the origin.
        measure += (a.dot(c.cross(b)) + a.dot(d.cross(c))) / 6.0;
      }
    }
  }
  return measure;
}

template <unsigned int VDimension>
double
SuperquadricCellSkin<VDimension>::BoundaryMeasure() const
{
  double measure = 0.0;
  for (const Element & element : m_Elements)
  {
    measure += element.areaVector.norm();
  }
  return measure;
}

} // end namespace itk

#endif
