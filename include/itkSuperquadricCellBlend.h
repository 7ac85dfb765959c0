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
#ifndef itkSuperquadricCellBlend_h
#define itkSuperquadricCellBlend_h

#include "itkSuperquadricCell.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace itk
{

/** \class SuperquadricCellBlend
 * \brief The superelliptic blend of the cells' inside-outside functions (thesis App. C.3, after Ricci): one
 * implicit function whose level 1 is a smooth surface closely bounding the cells, the initial T-snake /
 * T-surface of the cells.
 *
 * The OCR lost the thesis's formula; our reconstruction, from Ricci's superelliptic union and the thesis's
 * description ("as the blend parameter is increased the isosurface wraps the cells more tightly, and as it goes
 * to infinity it approaches the union"), is
 *   B(x) = (sum_i F_i(x)^(-rho))^(-1/rho),
 * with F_i the cells' inside-outside functions (1 on each skin) and rho > 0 the tightness. B < 1 inside. As
 * rho -> infinity, B -> min_i F_i, the union. For one cell B = F; for n cells that coincide B = n^(-1/rho) F, so
 * the blend swells each cell by the factor n^(eps/(2 rho)) along its rays (a test checks this closed form).
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT SuperquadricCellBlend
{
public:
  using CellType = SuperquadricCell<VDimension>;
  using VectorType = typename CellType::VectorType;

  SuperquadricCellBlend(std::vector<CellType> cells, double tightness)
      : m_Cells(std::move(cells)), m_Tightness(tightness)
  {}

  const std::vector<CellType> &
  GetCells() const
  {
    return m_Cells;
  }
  /** rho: the blend's tightness. */
  double
  GetTightness() const
  {
    return m_Tightness;
  }

  /** B(x); +infinity without cells. */
  double
  Evaluate(const VectorType & point) const
  {
    // Factored by the smallest F so that large powers neither overflow nor underflow: B = m (sum
    // (F_i/m)^-rho)^(-1/rho).
    double smallest = std::numeric_limits<double>::infinity();
    for (const CellType & cell : m_Cells)
    {
      smallest = std::min(smallest, cell.InsideOutside(point));
    }
    if (!(smallest > 0.0) || !std::isfinite(smallest))
    {
      return smallest;
    }
    double sum = 0.0;
    for (const CellType & cell : m_Cells)
    {
      sum += std::pow(cell.InsideOutside(point) / smallest, -m_Tightness);
    }
    return smallest * std::pow(sum, -1.0 / m_Tightness);
  }

  bool
  IsInside(const VectorType & point) const
  {
    return Evaluate(point) < 1.0;
  }

  /** A box, physical, that holds every point where B < 1: where B < 1, some F_i < n^(1/rho), which lies within
   * the cell's skin swollen by lambda = n^(eps1/(2 rho)) along its rays (F(T(lambda e)) = lambda^(2/eps1)). */
  void
  BoundingBox(VectorType & lowest, VectorType & highest) const
  {
    lowest.setConstant(std::numeric_limits<double>::infinity());
    highest.setConstant(-std::numeric_limits<double>::infinity());
    const double level = std::pow(static_cast<double>(m_Cells.size()), 1.0 / m_Tightness);
    for (const CellType & cell : m_Cells)
    {
      const double swelling = 1.02 * std::pow(level, 0.5 * cell.GetSquareness()[0]);
      ForEachSwollenSkinPoint(cell, swelling, [&](const VectorType & point) {
        lowest = lowest.cwiseMin(point);
        highest = highest.cwiseMax(point);
      });
    }
  }

private:
  /** Visits points c + R T(lambda e(u)) on a grid of material coordinates. */
  template <typename TVisitor>
  static void
  ForEachSwollenSkinPoint(const CellType & cell, double swelling, TVisitor visit)
  {
    constexpr int                        steps = 96;
    const auto                           rotation = cell.GetRotation();
    typename CellType::MaterialPointType material;
    const int                            rows = VDimension == 2 ? 1 : steps / 2 + 1;
    for (int i = 0; i < rows; ++i)
    {
      for (int j = 0; j < steps; ++j)
      {
        material[CellType::MaterialDimension - 1] = -M_PI + 2.0 * M_PI * j / steps;
        if constexpr (VDimension == 3)
        {
          material[0] = -0.5 * M_PI + M_PI * i / (rows - 1);
        }
        visit(cell.GetCenter() + rotation * cell.Deform(swelling * cell.PrimitivePoint(material)));
      }
    }
  }

  std::vector<CellType> m_Cells{};
  double                m_Tightness{ 4.0 };
};

} // end namespace itk

#endif
