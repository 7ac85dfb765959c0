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
#ifndef itkSuperquadricCellGrowth_hxx
#define itkSuperquadricCellGrowth_hxx

#include "itkTSurfacesLinearStencil.h"

#include <algorithm>
#include <deque>
#include <limits>

namespace itk
{

template <unsigned int VDimension>
double
SuperquadricCellGrowth<VDimension>::SmallestSpacing() const
{
  const auto & spacing = m_Fitter->GetSpeedImage()->GetSpacing();
  return *std::min_element(spacing.Begin(), spacing.End());
}

template <unsigned int VDimension>
template <typename TStencil>
double
SuperquadricCellGrowth<VDimension>::MarchOut(TStencil &                    stencil,
                                             const std::vector<CellType> & others,
                                             const VectorType &            point,
                                             const VectorType &            normal,
                                             double                        reach) const
{
  const double step = 0.5 * SmallestSpacing();
  double       reached = 0.0;
  for (double distance = step; distance <= reach; distance += step)
  {
    const VectorType at = point + distance * normal;
    if (!(m_Fitter->RegionSpeedAt(stencil, at) > 0.0))
    {
      break;
    }
    const bool covered =
      std::any_of(others.begin(), others.end(), [&at](const CellType & other) { return other.IsInside(at); });
    if (covered)
    {
      break;
    }
    reached = distance;
  }
  return reached;
}

template <unsigned int VDimension>
auto
SuperquadricCellGrowth<VDimension>::FindSeedSites(const std::vector<CellType> & cells, std::size_t index) const
  -> std::vector<SeedSite>
{
  const CellType &      cell = cells[index];
  std::vector<CellType> others = cells;
  others.erase(others.begin() + static_cast<std::ptrdiff_t>(index));
  const typename FitterType::SkinType skin(cell, m_Fitter->GetSkinResolution());
  const auto &                        nodes = skin.GetNodes();
  const std::size_t                   columns = skin.GetColumns();
  const std::size_t                   rows = nodes.size() / columns;
  TSurfacesLinearStencil<VDimension>  stencil(m_Fitter->GetSpeedImage());
  const double reach = m_MaximumSkinDisplacement > 0.0 ? m_MaximumSkinDisplacement : 2.0 * cell.GetScale();
  const double threshold = m_SeedDisplacement > 0.0 ? m_SeedDisplacement : 4.0 * SmallestSpacing();
  const auto   parentStatistics = m_Fitter->GetIntensityModel();

  // Step 2: the outward normal (the gradient of F, by central differences) and the march along it.
  std::vector<VectorType> normals(nodes.size());
  std::vector<double>     displacement(nodes.size(), 0.0);
  const double            h = 1e-4 * cell.GetScale();
  for (std::size_t n = 0; n < nodes.size(); ++n)
  {
    VectorType gradient;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      const VectorType offset = h * VectorType::Unit(axis);
      gradient[axis] = cell.InsideOutside(nodes[n] + offset) - cell.InsideOutside(nodes[n] - offset);
    }
    if (!gradient.allFinite() || !(gradient.norm() > 0.0))
    {
      continue;
    }
    normals[n] = gradient.normalized();
    if (m_AdaptChildStatistics)
    {
      // Thesis 7.2.2: the skin marches with the local image intensity it sits on, so that a cell whose object
      // darkens (or brightens) beyond the parent's threshold still finds where it goes on.
      UseStatistics(LocalStatistics(stencil, parentStatistics, nodes[n], normals[n]));
    }
    displacement[n] = MarchOut(stencil, others, nodes[n], normals[n], reach);
  }
  if (m_AdaptChildStatistics)
  {
    UseStatistics(parentStatistics);
  }
  // The node grid's neighbours: along the contour (2D) or the row, with the rows above and below (3D).
  auto forEachNeighbour = [&](std::size_t n, auto visit) {
    const std::size_t row = n / columns, column = n % columns;
    visit(row * columns + (column + 1) % columns);
    visit(row * columns + (column + columns - 1) % columns);
    if (row > 0)
    {
      visit((row - 1) * columns + column);
    }
    if (row + 1 < rows)
    {
      visit((row + 1) * columns + column);
    }
  };
  for (unsigned int pass = 0; pass < m_SmoothingPasses; ++pass)
  {
    std::vector<double> smoothed(displacement.size());
    for (std::size_t n = 0; n < nodes.size(); ++n)
    {
      double sum = displacement[n];
      int    count = 1;
      forEachNeighbour(n, [&](std::size_t m) {
        sum += displacement[m];
        ++count;
      });
      smoothed[n] = sum / count;
    }
    displacement.swap(smoothed);
  }

  // Step 3: the connected sections above the threshold, each a seed site.
  std::vector<SeedSite> sites;
  std::vector<bool>     visited(nodes.size(), false);
  for (std::size_t start = 0; start < nodes.size(); ++start)
  {
    if (visited[start] || !(displacement[start] > threshold))
    {
      continue;
    }
    VectorType              middle = VectorType::Zero();
    std::size_t             count = 0;
    IntensitySum            seen;
    std::deque<std::size_t> pending{ start };
    visited[start] = true;
    while (!pending.empty())
    {
      const std::size_t n = pending.front();
      pending.pop_front();
      middle += nodes[n] + 0.5 * displacement[n] * normals[n];
      ++count;
      seen.AddMarch(*m_Fitter, stencil, nodes[n], normals[n], displacement[n], 0.5 * SmallestSpacing());
      forEachNeighbour(n, [&](std::size_t m) {
        if (!visited[m] && displacement[m] > threshold)
        {
          visited[m] = true;
          pending.push_back(m);
        }
      });
    }
    middle /= static_cast<double>(count);
    const bool covered =
      cell.IsInside(middle) ||
      std::any_of(others.begin(), others.end(), [&middle](const CellType & other) { return other.IsInside(middle); });
    if (covered)
    {
      continue;
    }
    VectorType nearest = nodes.front();
    for (const VectorType & node : nodes)
    {
      if ((node - middle).squaredNorm() < (nearest - middle).squaredNorm())
      {
        nearest = node;
      }
    }
    sites.push_back({ middle, nearest, seen.Mean() });
  }
  return sites;
}

template <unsigned int VDimension>
double
SuperquadricCellGrowth<VDimension>::NeckRadius(const SeedSite & site, double reach) const
{
  // Half the shortest chord through a point, over 8 (2D) or 13 (3D) directions: unlike the distance to the
  // nearest wall, it does not shrink much when the segment runs off the opening's centre (a chord at offset o
  // from the axis of a tube of radius r is 2 (r^2 - o^2)^(1/2)).
  std::vector<VectorType> directions;
  if constexpr (VDimension == 2)
  {
    for (unsigned int k = 0; k < 8; ++k)
    {
      const double angle = M_PI * k / 8.0;
      directions.emplace_back(std::cos(angle), std::sin(angle));
    }
  }
  else
  {
    for (int i = -1; i <= 1; ++i)
    {
      for (int j = -1; j <= 1; ++j)
      {
        for (int k = -1; k <= 1; ++k)
        {
          const VectorType direction(i, j, k);
          // One of each opposite pair: the first non-zero coordinate positive.
          const bool first = i > 0 || (i == 0 && (j > 0 || (j == 0 && k > 0)));
          if (first)
          {
            directions.push_back(direction.normalized());
          }
        }
      }
    }
  }
  TSurfacesLinearStencil<VDimension> stencil(m_Fitter->GetSpeedImage());
  const double                       step = 0.5 * SmallestSpacing();
  const VectorType                   along = site.site - site.constraint;
  const double                       length = along.norm();
  if (!(length > step))
  {
    return 0.0;
  }
  const VectorType unit = along / length;
  double           neck = reach;
  // From one step off the parent's skin node (the march out started there) to the site.
  for (double distance = step; distance <= length; distance += step)
  {
    const VectorType point = site.constraint + distance * unit;
    for (const VectorType & direction : directions)
    {
      const double chord =
        MarchOut(stencil, {}, point, direction, 2.0 * reach) + MarchOut(stencil, {}, point, -direction, 2.0 * reach);
      neck = std::min(neck, 0.5 * chord);
    }
  }
  return neck;
}

template <unsigned int VDimension>
void
SuperquadricCellGrowth<VDimension>::FitSeeds(const std::vector<CellType> & seeds)
{
  m_Cells = seeds;
  m_Parents.assign(seeds.size(), -1);
  const unsigned int passes = seeds.size() > 1 ? 2 : 1;
  for (unsigned int pass = 0; pass < passes; ++pass)
  {
    for (std::size_t k = 0; k < m_Cells.size(); ++k)
    {
      std::vector<CellType> others = m_Cells;
      others.erase(others.begin() + static_cast<std::ptrdiff_t>(k));
      m_Fitter->SetExcludedCells(others);
      m_Cells[k] = m_Fitter->Fit(m_Cells[k]);
    }
  }
}

template <unsigned int VDimension>
bool
SuperquadricCellGrowth<VDimension>::GrowChild(const SeedSite & site, CellType & child) const
{
  const double     radius = m_BirthRadius > 0.0 ? m_BirthRadius : 3.0 * SmallestSpacing();
  const double     tolerance = m_AnchorTolerance > 0.0 ? m_AnchorTolerance : SmallestSpacing();
  const VectorType axis = (site.site - site.constraint).normalized();
  if (!axis.allFinite())
  {
    return false;
  }
  const CellType                                         born = CellType::Ball(site.constraint + radius * axis, radius);
  TSurfacesLinearStencil<VDimension>                     stencil(m_Fitter->GetSpeedImage());
  typename TSurfacesLinearStencil<VDimension>::PointType centre;
  std::copy(born.GetCenter().data(), born.GetCenter().data() + VDimension, centre.Begin());
  if (!stencil.Locate(centre))
  {
    return false;
  }
  m_Fitter->SetExcludedCells(m_Cells);
  m_Fitter->SetAnchor(site.constraint, tolerance);
  m_Fitter->SetGrowthAxis(axis);
  child = m_Fitter->Fit(born);
  m_Fitter->RemoveAnchor();
  m_Fitter->RemoveGrowthAxis();
  if (child.GetSemiAxes().maxCoeff() < m_MinimumChildGrowth * radius)
  {
    return false;
  }
  const double smallest = child.GetSemiAxes().minCoeff();
  if (m_MaximumNeckRatio > 0.0 && smallest > m_MaximumNeckRatio * NeckRadius(site, smallest))
  {
    return false;
  }
  return std::none_of(
    m_Cells.begin(), m_Cells.end(), [&child](const CellType & other) { return other.IsInside(child.GetCenter()); });
}

template <unsigned int VDimension>
void
SuperquadricCellGrowth<VDimension>::Grow(const std::vector<CellType> & seeds)
{
  if (m_Fitter.IsNull() || m_Fitter->GetSpeedImage() == nullptr)
  {
    itkExceptionMacro("the cell growth needs a fitter with an inflation speed image");
  }
  if (seeds.empty() || seeds.size() > m_MaximumNumberOfCells)
  {
    itkExceptionMacro("the cell growth needs between 1 and MaximumNumberOfCells ("
                      << m_MaximumNumberOfCells << ") seed cells, not " << seeds.size());
  }
  if (m_AdaptChildStatistics && !m_Fitter->HasIntensityModel())
  {
    itkExceptionMacro("AdaptChildStatistics needs a fitter with an intensity model (SetIntensityModel)");
  }
  const auto given = m_Fitter->GetIntensityModel();
  FitSeeds(seeds);
  m_Statistics.assign(m_Cells.size(), given);
  std::deque<std::size_t> examine;
  for (std::size_t k = 0; k < m_Cells.size(); ++k)
  {
    examine.push_back(k);
  }
  while (!examine.empty() && m_Cells.size() < m_MaximumNumberOfCells)
  {
    const std::size_t parent = examine.front();
    examine.pop_front();
    UseStatistics(m_Statistics[parent]);
    for (const SeedSite & site : FindSeedSites(m_Cells, parent))
    {
      // Thesis 7.2.2: the child fits with the mean its parent saw where it protrudes, the parent's spread kept.
      auto statistics = m_Statistics[parent];
      if (m_AdaptChildStatistics && std::isfinite(site.localMean))
      {
        statistics.mean = site.localMean;
      }
      UseStatistics(statistics);
      CellType child;
      if (m_Cells.size() < m_MaximumNumberOfCells && GrowChild(site, child))
      {
        m_Cells.push_back(child);
        m_Parents.push_back(static_cast<int>(parent));
        m_Statistics.push_back(statistics);
        examine.push_back(m_Cells.size() - 1);
      }
      UseStatistics(m_Statistics[parent]);
    }
  }
  UseStatistics(given);
  m_Fitter->SetExcludedCells({});
}

template <unsigned int VDimension>
template <typename TStencil>
auto
SuperquadricCellGrowth<VDimension>::LocalStatistics(TStencil &             stencil,
                                                    const IntensityModel & parent,
                                                    const VectorType &     node,
                                                    const VectorType &     normal) const -> IntensityModel
{
  // The mean of six samples from half a spacing to three spacings inside the skin node; the spread is the parent's.
  IntensitySum inside;
  inside.AddMarch(*m_Fitter, stencil, node, -normal, 3.0 * SmallestSpacing(), 0.5 * SmallestSpacing());
  IntensityModel local = parent;
  if (std::isfinite(inside.Mean()))
  {
    local.mean = inside.Mean();
  }
  return local;
}

template <unsigned int VDimension>
void
SuperquadricCellGrowth<VDimension>::UseStatistics(const IntensityModel & statistics) const
{
  if (m_AdaptChildStatistics)
  {
    m_Fitter->SetIntensityModel(m_Fitter->GetIntensityImage(), statistics);
  }
}

template <unsigned int VDimension>
void
SuperquadricCellGrowth<VDimension>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Fitter: " << m_Fitter.GetPointer() << std::endl;
  os << indent << "MaximumNumberOfCells: " << m_MaximumNumberOfCells << std::endl;
  os << indent << "SeedDisplacement: " << m_SeedDisplacement << std::endl;
  os << indent << "MaximumSkinDisplacement: " << m_MaximumSkinDisplacement << std::endl;
  os << indent << "SmoothingPasses: " << m_SmoothingPasses << std::endl;
  os << indent << "BirthRadius: " << m_BirthRadius << std::endl;
  os << indent << "AnchorTolerance: " << m_AnchorTolerance << std::endl;
  os << indent << "MinimumChildGrowth: " << m_MinimumChildGrowth << std::endl;
  os << indent << "MaximumNeckRatio: " << m_MaximumNeckRatio << std::endl;
  os << indent << "AdaptChildStatistics: " << m_AdaptChildStatistics << std::endl;
  os << indent << "Cells: " << m_Cells.size() << std::endl;
}

} // end namespace itk

#endif
