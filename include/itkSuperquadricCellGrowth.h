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
#ifndef itkSuperquadricCellGrowth_h
#define itkSuperquadricCellGrowth_h

#include "itkSuperquadricCellFitter.h"

#include <cmath>
#include <limits>
#include <vector>

namespace itk
{

/** \class SuperquadricCellGrowth
 * \brief The cell growing and splitting of thesis 5.2.4 (2D) and 6.3.2 (3D): seed cells fit globally, their skin
 * then deforms locally, and the sections of the skin that move far from the cell seed child cells, until no
 * seed site remains or the preset number of cells is reached.
 *
 * Our reading of the thesis's steps, with what it leaves open chosen here:
 * 1. The seed cells are fitted (SuperquadricCellFitter), each with the others' interiors excluded.
 * 2. Local skin deformation: each node of the fitted cell's sampled skin moves out along the outward normal
 *    (the gradient of the inside-outside function) while the inflation speed stays positive, up to
 *    MaximumSkinDisplacement, stopping at the image's border and at other cells; the displacements are then
 *    smoothed over the node grid (SmoothingPasses rounds of neighbour averaging, the thesis's internal
 *    smoothness). This is the equilibrium of the inflating skin without the edge force, found by marching.
 * 3. Seed sites: the connected sections of the skin whose displacement exceeds SeedDisplacement; a section's
 *    seed site is the mean of its nodes moved half way out (the middle of the protrusion), and its constraint
 *    point the parent's skin node nearest the site.
 * With AdaptChildStatistics (thesis 7.2.2) each node of step 2 marches with the mean intensity just inside it
 * (the parent's spread kept), and a child fits with the mean of what the marches of its section saw.
 * 4. A child is born as a circle / sphere of BirthRadius touching the parent at the constraint point, grows by
 *    scale and translation only, is anchored to the constraint point (App. C.2, within AnchorTolerance), is
 *    then turned along the axis from the constraint point to the site and fitted fully, with every other cell
 *    excluded. It is kept when its largest semi-axis reaches MinimumChildGrowth times its birth radius, its
 *    centre lies in no other cell, and its smallest semi-axis is at most MaximumNeckRatio times the neck it grew
 *    through; kept children are examined for seed sites in turn (breadth first).
 * The neck rule is ours, not the thesis's: the neck is the least, along the segment from the constraint point
 * to the site, of half the shortest chord through F > 0 (NeckRadius()). A child much wider than the opening it grew
 * through is another structure joined by a narrow bridge (an atrium behind a valve, a neighbouring organ), which is the
 * leak the cells are there to prevent; a branch of a tree or a protrusion is about as wide as where it leaves its
 * parent. Children inherit the parent's image model (the same speed and edge images), or with AdaptChildStatistics
 * fit with the mean intensity their parent saw where they protrude (thesis 7.2.2).
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT SuperquadricCellGrowth : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SuperquadricCellGrowth);

  using Self = SuperquadricCellGrowth;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(SuperquadricCellGrowth, Object);

  using FitterType = SuperquadricCellFitter<VDimension>;
  using CellType = typename FitterType::CellType;
  using VectorType = typename CellType::VectorType;

  /** The fitter, with its images and weights set; required. Its excluded cells, anchor and growth axis are
   * set here for each fit. */
  itkSetObjectMacro(Fitter, FitterType);
  itkGetModifiableObjectMacro(Fitter, FitterType);

  /** The most cells, seeds included (thesis 5.2.4: a preset maximum). Default 16. */
  itkSetMacro(MaximumNumberOfCells, unsigned int);
  itkGetConstMacro(MaximumNumberOfCells, unsigned int);
  /** The least smoothed skin displacement, physical, that makes a seed site; 0 (default) takes four smallest
   * spacings. */
  itkSetMacro(SeedDisplacement, double);
  itkGetConstMacro(SeedDisplacement, double);
  /** How far a skin node may move out, physical; 0 (default) takes twice the cell's largest semi-axis. */
  itkSetMacro(MaximumSkinDisplacement, double);
  itkGetConstMacro(MaximumSkinDisplacement, double);
  /** Rounds of neighbour averaging of the skin displacements. Default 2. */
  itkSetMacro(SmoothingPasses, unsigned int);
  itkGetConstMacro(SmoothingPasses, unsigned int);
  /** Radius of a newborn child, physical; 0 (default) takes three smallest spacings. */
  itkSetMacro(BirthRadius, double);
  itkGetConstMacro(BirthRadius, double);
  /** How close a child's skin stays to its constraint point, physical; 0 (default) takes one smallest spacing. */
  itkSetMacro(AnchorTolerance, double);
  itkGetConstMacro(AnchorTolerance, double);
  /** A child is kept when its largest semi-axis reaches this many birth radii. Default 1.5. */
  itkSetMacro(MinimumChildGrowth, double);
  itkGetConstMacro(MinimumChildGrowth, double);

  /** A child is kept only if its smallest semi-axis is at most this many times the neck it grew through (see
   * the class description); 0 turns the rule off. Default 2.5. */
  itkSetMacro(MaximumNeckRatio, double);
  itkGetConstMacro(MaximumNeckRatio, double);

  /** Thesis 7.2.2: a child fits with the mean intensity its parent saw along the marches of the child's seed site
   * (the parent's spread and k kept), so that a chain of cells follows an object whose brightness drifts. Needs
   * a fitter with an intensity model (its statistics are the seeds'). Default off: children inherit the
   * parent's image model. */
  itkSetMacro(AdaptChildStatistics, bool);
  itkGetConstMacro(AdaptChildStatistics, bool);
  itkBooleanMacro(AdaptChildStatistics);

  using IntensityModel = typename FitterType::IntensityModel;
  /** After Grow(): the statistics each cell was fitted with (with AdaptChildStatistics; else the fitter's). */
  const std::vector<IntensityModel> &
  GetCellStatistics() const
  {
    return m_Statistics;
  }

  /** Fits the seed cells and grows children from them; throws as the fitter does. */
  void
  Grow(const std::vector<CellType> & seeds);

  /** After Grow(): the cells (seeds first) and each one's parent (-1 for a seed). */
  const std::vector<CellType> &
  GetCells() const
  {
    return m_Cells;
  }
  const std::vector<int> &
  GetParents() const
  {
    return m_Parents;
  }

  /** A seed site of a cell: the middle of a protruding skin section and the parent's nearest skin node. */
  struct SeedSite
  {
    VectorType site;
    VectorType constraint;
    /** The mean tested intensity along the section's marches (NaN without an intensity model). */
    double localMean{ std::numeric_limits<double>::quiet_NaN() };
  };
  /** The seed sites of cells[index] among `cells` (step 2 and 3 of the class description). Public for the tests. */
  std::vector<SeedSite>
  FindSeedSites(const std::vector<CellType> & cells, std::size_t index) const;
  /** The radius of the opening a child born at `site` grows through, physical: the least, along the segment from
   * the constraint point to the site, of half the shortest chord in F > 0 through the point (8 directions in
   * 2D, 13 in 3D); chords are followed up to 2 `reach`, so the answer is at most `reach`. Public for the tests. */
  double
  NeckRadius(const SeedSite & site, double reach) const;

protected:
  SuperquadricCellGrowth() = default;
  ~SuperquadricCellGrowth() override = default;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** The seeds fitted in two passes, each with the others excluded. */
  void
  FitSeeds(const std::vector<CellType> & seeds);
  /** Born, anchored, fitted; false when it does not grow or lands in another cell. */
  bool
  GrowChild(const SeedSite & site, CellType & child) const;
  /** How far the skin node at `point` moves out along `normal` while the speed stays positive. */
  template <typename TStencil>
  double
  MarchOut(TStencil &                    stencil,
           const std::vector<CellType> & others,
           const VectorType &            point,
           const VectorType &            normal,
           double                        reach) const;
  double
  SmallestSpacing() const;
  /** With AdaptChildStatistics, the fitter's intensity model takes `statistics` (its image kept). */
  void
  UseStatistics(const IntensityModel & statistics) const;
  /** The parent's statistics with the mean of the tested intensity just inside a skin node. */
  template <typename TStencil>
  IntensityModel
  LocalStatistics(TStencil &             stencil,
                  const IntensityModel & parent,
                  const VectorType &     node,
                  const VectorType &     normal) const;

  /** The mean of the tested intensities along skin marches (the child's share of what its parent saw). */
  struct IntensitySum
  {
    double      sum{ 0.0 };
    std::size_t count{ 0 };

    template <typename TStencil>
    void
    AddMarch(const FitterType & fitter,
             TStencil &         stencil,
             const VectorType & node,
             const VectorType & normal,
             double             displacement,
             double             step)
    {
      for (double distance = step; distance <= displacement && fitter.HasIntensityModel(); distance += step)
      {
        const double intensity = fitter.IntensityAt(stencil, node + distance * normal);
        if (std::isfinite(intensity))
        {
          sum += intensity;
          ++count;
        }
      }
    }
    double
    Mean() const
    {
      return count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
    }
  };

  typename FitterType::Pointer m_Fitter{};
  unsigned int                 m_MaximumNumberOfCells{ 16 };
  double                       m_SeedDisplacement{ 0.0 };
  double                       m_MaximumSkinDisplacement{ 0.0 };
  unsigned int                 m_SmoothingPasses{ 2 };
  double                       m_BirthRadius{ 0.0 };
  double                       m_AnchorTolerance{ 0.0 };
  double                       m_MinimumChildGrowth{ 1.5 };
  double                       m_MaximumNeckRatio{ 2.5 };
  bool                         m_AdaptChildStatistics{ false };
  std::vector<IntensityModel>  m_Statistics{};
  std::vector<CellType>        m_Cells{};
  std::vector<int>             m_Parents{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkSuperquadricCellGrowth.hxx"
#endif

#endif
