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
#ifndef itkTSurfacesLinearStencil_h
#define itkTSurfacesLinearStencil_h

#include "itkImage.h"

#include <array>
#include <cmath>

namespace itk
{

/** \class TSurfacesLinearStencil
 * \brief The 2^D voxels and (bi/tri)linear weights around a physical point of an image grid, found once and
 * applied to every image on that grid (thesis 4.3.2: the forces are sampled at the node positions).
 *
 * Within half a voxel of the border the value is held constant; beyond it Locate() says the point is outside.
 * The stencil copies the grid's geometry, so it may be copied to each thread.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfacesLinearStencil
{
public:
  static constexpr unsigned int Corners = 1u << VDimension;
  using PointType = Point<double, VDimension>;

  template <typename TImage>
  explicit TSurfacesLinearStencil(const TImage * image)
      : m_Origin(image->GetOrigin()), m_PhysicalToIndex(PhysicalToIndex(image))
  {
    const auto & region = image->GetBufferedRegion();
    std::size_t  stride = 1;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      m_Lowest[axis] = static_cast<double>(region.GetIndex(axis));
      m_Size[axis] = region.GetSize(axis);
      m_Stride[axis] = stride;
      stride *= m_Size[axis];
    }
  }

  /** Whether `other` samples the same voxels (same origin, axes and buffered region). */
  template <typename TImage>
  bool
  Fits(const TImage * other) const
  {
    const auto & region = other->GetBufferedRegion();
    bool         same = other->GetOrigin() == m_Origin && PhysicalToIndex(other) == m_PhysicalToIndex;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      same =
        same && static_cast<double>(region.GetIndex(axis)) == m_Lowest[axis] && region.GetSize(axis) == m_Size[axis];
    }
    return same;
  }

  /** Finds the voxels and weights around `point`; false when it lies beyond half a voxel outside the image. */
  bool
  Locate(const PointType & point)
  {
    std::array<double, VDimension>      fraction{};
    std::array<std::size_t, VDimension> base{};
    for (unsigned int row = 0; row < VDimension; ++row)
    {
      double index = 0.0;
      for (unsigned int column = 0; column < VDimension; ++column)
      {
        index += m_PhysicalToIndex[row][column] * (point[column] - m_Origin[column]);
      }
      const double highest = m_Lowest[row] + static_cast<double>(m_Size[row]) - 1.0;
      if (!(index >= m_Lowest[row] - 0.5 && index <= highest + 0.5))
      {
        return false;
      }
      const double clamped = std::min(std::max(index, m_Lowest[row]), highest);
      const double cell = std::min(std::floor(clamped), std::max(m_Lowest[row], highest - 1.0));
      base[row] = static_cast<std::size_t>(cell - m_Lowest[row]);
      fraction[row] = m_Size[row] > 1 ? clamped - cell : 0.0;
    }
    m_Base = base;
    for (unsigned int corner = 0; corner < Corners; ++corner)
    {
      double      weight = 1.0;
      std::size_t offset = 0;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        const bool upper = (corner >> axis) & 1u;
        weight *= upper ? fraction[axis] : 1.0 - fraction[axis];
        offset += (base[axis] + ((upper && m_Size[axis] > 1) ? 1 : 0)) * m_Stride[axis];
      }
      m_Offsets[corner] = offset;
      m_Weights[corner] = weight;
    }
    return true;
  }

  /** The index, from the buffered region's start, of corner `corner` (bit a set: the upper voxel along axis a) of
   * the located point, and its weight: for values that are not stored in one buffer (TSurfaceOnDemandForces). */
  std::array<std::size_t, VDimension>
  CornerIndex(unsigned int corner) const
  {
    std::array<std::size_t, VDimension> index = m_Base;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      index[axis] += (((corner >> axis) & 1u) && m_Size[axis] > 1) ? 1 : 0;
    }
    return index;
  }
  double
  Weight(unsigned int corner) const
  {
    return m_Weights[corner];
  }

  /** The interpolated value of a scalar buffer at the located point. */
  template <typename TPixel>
  double
  Scalar(const TPixel * buffer) const
  {
    double sum = 0.0;
    for (unsigned int corner = 0; corner < Corners; ++corner)
    {
      sum += m_Weights[corner] * static_cast<double>(buffer[m_Offsets[corner]]);
    }
    return sum;
  }

  /** The interpolated value of a buffer of D-component vectors at the located point. */
  template <typename TVector, typename TPixel>
  TVector
  Vector(const TPixel * buffer) const
  {
    TVector sum;
    sum.Fill(0.0);
    for (unsigned int corner = 0; corner < Corners; ++corner)
    {
      const auto & pixel = buffer[m_Offsets[corner]];
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        sum[axis] += m_Weights[corner] * static_cast<double>(pixel[axis]);
      }
    }
    return sum;
  }

private:
  using MatrixType = typename Image<float, VDimension>::DirectionType;

  /** (direction diag(spacing))^-1 = diag(1 / spacing) direction^-1. */
  template <typename TImage>
  static MatrixType
  PhysicalToIndex(const TImage * image)
  {
    MatrixType matrix = image->GetInverseDirection();
    for (unsigned int row = 0; row < VDimension; ++row)
    {
      for (unsigned int column = 0; column < VDimension; ++column)
      {
        matrix[row][column] /= image->GetSpacing()[row];
      }
    }
    return matrix;
  }

  PointType                           m_Origin;
  MatrixType                          m_PhysicalToIndex;
  std::array<double, VDimension>      m_Lowest{};
  std::array<std::size_t, VDimension> m_Size{};
  std::array<std::size_t, VDimension> m_Stride{};
  std::array<std::size_t, VDimension> m_Base{};
  std::array<std::size_t, Corners>    m_Offsets{};
  std::array<double, Corners>         m_Weights{};
};

} // end namespace itk

#endif
