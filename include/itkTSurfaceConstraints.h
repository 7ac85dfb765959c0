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
#ifndef itkTSurfaceConstraints_h
#define itkTSurfaceConstraints_h

#include "itkImage.h"
#include "itkTopologyAdaptiveModel.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <limits>
#include <vector>

namespace itk
{

/** \class TSurfaceConstraints
 * \brief The geometric constraints of a T-snake / T-surface run: forbidden zones, anchored springs and pins.
 *
 * McInerney's thesis, section 5.2.1 (hard constraints: "forbidden zones", implicit shapes a model may not
 * enter) and section 5.1.7 (soft constraints: "anchored springs" that pull the model towards a point).
 *
 * **Forbidden zones** are balls and the nonzero voxels of a mask. They act on the grid and on the nodes:
 *  - the grid vertices in a zone are frozen before seeding, so no model burns them, and the models stop at the
 *    zone's boundary;
 *  - a node inside a zone does not move (the thesis's "instantly frozen"), so its elements cool and freeze.
 *  On a coarse grid of the coarse-to-fine schedule a vertex is frozen when a vertex of the next finer grid within
 *  half a coarse cell of it (a box of 3^D fine vertices) is: every coarse grid edge then has a frozen end where
 *  its two fine halves have one, so a zone that separates the finest grid's vertices separates every coarser
 *  grid's too, and a coarse model cannot leak past a zone thinner than its cell.
 *
 * **Anchored springs** pull the nodes nearest an anchor point with the force k w (anchor - x), where w falls
 * linearly from 1 at the model node nearest the anchor (found among all nodes, frozen ones included, at the
 * start of each deformation step) to 0 at the spring's reach, so a spring slips along the model as the thesis's
 * mouse spring does. **Pins** (thesis 5.1.7, "a sustained spring force") pull with the same force but hold on to
 * one material point of the model: a pin first attaches to the node nearest its anchor and from then on to the
 * node nearest the point it holds, which the evolution filter carries along with the model after each
 * deformation step (CarryPin()); the nodes are recreated at every reparameterisation, so the point, not a node,
 * is what a pin remembers. Moving a pin's anchor drags the part it holds. **Volcanos** (thesis 5.1.7) push the
 * nodes near a point away from it: k w (x - p) / |x - p|, w falling linearly from 1 at p to 0 at the reach.
 * Springs, pins and volcanos may be added, moved and removed between deformation steps; the evolution filter
 * wakes the frozen simplices near a changed one.
 *
 * **A skin spring** (thesis 5.2.4, the cells' springs) ties every node to the level 1 of an inside-outside
 * function B (B < 1 inside, 1 on the skin; the superelliptic blend of superquadric cells) with the force
 * k (s - x), s = x - (B(x) - 1) grad B / |grad B|^2 the Newton step onto the skin, grad B by central differences.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfaceConstraints
{
public:
  using ModelType = TopologyAdaptiveModel<VDimension>;
  using PointType = typename ModelType::PointType;
  using VectorType = typename ModelType::VectorType;
  using GridType = typename ModelType::GridType;
  using GridIndexType = typename ModelType::GridIndexType;
  using MaskImageType = Image<unsigned char, VDimension>;

  struct ForbiddenSphere
  {
    PointType Centre{};
    double    Radius{ 0.0 };
  };

  /** An anchored spring pulls the model towards its anchor from the node nearest it; a volcano pushes the model
   * away from it; a pin pulls the model towards it from the material point it holds. */
  enum class SpringKind : std::uint8_t
  {
    Anchored,
    Volcano,
    Pin
  };

  struct Spring
  {
    /** The point the spring pulls towards (a volcano pushes away from), physical coordinates. */
    PointType Anchor{};
    /** k: force per unit of distance (thesis 5.1.7). */
    double Stiffness{ 0.0 };
    /** Physical distance, from the node nearest the anchor (a volcano: from the anchor; a pin: from the node it
     * holds), over which the force falls to zero. */
    double     Reach{ 0.0 };
    SpringKind Kind{ SpringKind::Anchored };
  };

  /** \name Forbidden zones (thesis 5.2.1) */
  ///@{
  void
  AddForbiddenSphere(const PointType & centre, double radius)
  {
    if (!(radius > 0.0) || !std::isfinite(radius))
    {
      itkGenericExceptionMacro("a forbidden sphere needs a positive, finite radius, got " << radius);
    }
    m_ForbiddenSpheres.push_back({ centre, radius });
  }
  const std::vector<ForbiddenSphere> &
  GetForbiddenSpheres() const
  {
    return m_ForbiddenSpheres;
  }
  void
  ClearForbiddenSpheres()
  {
    m_ForbiddenSpheres.clear();
  }
  /** The nonzero voxels of `mask` are forbidden (any geometry; nullptr for none). */
  void
  SetForbiddenMask(const MaskImageType * mask)
  {
    m_ForbiddenMask = mask;
  }
  const MaskImageType *
  GetForbiddenMask() const
  {
    return m_ForbiddenMask;
  }
  bool
  HasForbiddenZones() const
  {
    return !m_ForbiddenSpheres.empty() || m_ForbiddenMask != nullptr;
  }
  /** Whether a physical point lies in a forbidden zone. */
  bool
  IsForbidden(const PointType & point) const
  {
    for (const auto & sphere : m_ForbiddenSpheres)
    {
      if (point.EuclideanDistanceTo(sphere.Centre) < sphere.Radius)
      {
        return true;
      }
    }
    return m_ForbiddenMask != nullptr && MaskAt(point) != 0;
  }
  /** The vertices of `grid` that lie in a forbidden zone; visits the zones, not the grid. */
  std::vector<GridIndexType>
  ForbiddenVertices(const GridType & grid) const;
  /** The vertices to freeze on the grid of twice the cell, from those frozen on the finer grid (see the class
   * description), sorted and each once. */
  static std::vector<GridIndexType>
  CoarsenForbiddenVertices(const std::vector<GridIndexType> & fineVertices, const GridType & coarseGrid);
  ///@}

  /** \name Anchored springs and pins (thesis 5.1.7) */
  ///@{
  /** Adds a spring; returns its index. Throws for a negative or non-finite stiffness or reach. */
  std::size_t
  AddSpring(const Spring & spring)
  {
    VerifySpring(spring);
    m_Springs.push_back(spring);
    m_Holds.emplace_back();
    return m_Springs.size() - 1;
  }
  /** Replaces a spring. A pin that stays a pin keeps the point it holds, so moving its anchor drags that point;
   * any other change lets go. */
  void
  SetSpring(std::size_t index, const Spring & spring)
  {
    VerifySpring(spring);
    Spring & current = m_Springs.at(index);
    if (current.Kind != SpringKind::Pin || spring.Kind != SpringKind::Pin)
    {
      m_Holds[index] = Hold{};
    }
    current = spring;
  }
  void
  RemoveSpring(std::size_t index)
  {
    m_Springs.erase(m_Springs.begin() + static_cast<std::ptrdiff_t>(index));
    m_Holds.erase(m_Holds.begin() + static_cast<std::ptrdiff_t>(index));
  }
  void
  ClearSprings()
  {
    m_Springs.clear();
    m_Holds.clear();
  }
  const std::vector<Spring> &
  GetSprings() const
  {
    return m_Springs;
  }
  /** Where each spring attaches: the identifier of a model node (all nodes, frozen or not), or
   * NoAttachmentNode when the model has none. An anchored spring and a volcano take the node nearest the
   * anchor, a pin the node nearest the point it holds (the anchor until it first attaches). */
  static constexpr typename ModelType::NodeIdentifier NoAttachmentNode =
    std::numeric_limits<typename ModelType::NodeIdentifier>::max();
  std::vector<typename ModelType::NodeIdentifier>
  AttachmentNodes(const ModelType & model) const;
  /** The positions of AttachmentNodes(); the anchor where there is no node. */
  std::vector<PointType>
  AttachmentPoints(const ModelType & model) const;
  /** Each pin takes hold of its attachment (one position per spring, as AttachmentPoints() gives them). */
  void
  HoldPins(const std::vector<PointType> & attachments)
  {
    for (std::size_t s = 0; s < m_Springs.size(); ++s)
    {
      if (m_Springs[s].Kind == SpringKind::Pin)
      {
        m_Holds[s] = Hold{ true, attachments[s] };
      }
    }
  }
  /** Carries the point pin `index` holds to where the model took it. */
  void
  CarryPin(std::size_t index, const PointType & point)
  {
    if (m_Springs.at(index).Kind == SpringKind::Pin)
    {
      m_Holds[index] = Hold{ true, point };
    }
  }
  /** Every pin lets go: each attaches afresh to the node nearest its anchor (a new run). */
  void
  ReleasePins()
  {
    std::fill(m_Holds.begin(), m_Holds.end(), Hold{});
  }
  bool
  HasPins() const
  {
    return std::any_of(
      m_Springs.begin(), m_Springs.end(), [](const Spring & spring) { return spring.Kind == SpringKind::Pin; });
  }
  /** Whether spring `index` is a pin that holds a point, and which (in `point`). */
  bool
  GetPinHold(std::size_t index, PointType & point) const
  {
    point = m_Holds.at(index).Point;
    return m_Holds[index].Held;
  }
  /** The springs' force on a node at `position`, given the attachment points of AttachmentPoints(). */
  VectorType
  SpringForce(const PointType & position, const std::vector<PointType> & attachments) const
  {
    VectorType force(0.0);
    for (std::size_t s = 0; s < m_Springs.size(); ++s)
    {
      const Spring & spring = m_Springs[s];
      if (spring.Kind == SpringKind::Volcano)
      {
        const VectorType away = position - spring.Anchor;
        const double     distance = away.GetNorm();
        if (distance > 0.0 && distance < spring.Reach)
        {
          force += away * (spring.Stiffness * (1.0 - distance / spring.Reach) / distance);
        }
        continue;
      }
      const double distance = position.EuclideanDistanceTo(attachments[s]);
      if (distance < spring.Reach || (spring.Reach == 0.0 && distance == 0.0))
      {
        const double weight = spring.Reach > 0.0 ? 1.0 - distance / spring.Reach : 1.0;
        force += (spring.Anchor - position) * (spring.Stiffness * weight);
      }
    }
    return force;
  }
  ///@}

  /** \name The skin spring (thesis 5.2.4) */
  ///@{
  using SkinFunctionType = std::function<double(const PointType &)>;
  /** Ties the nodes to the skin B = 1 of `skin` with stiffness k; `step` is the physical step of the central
   * differences (a fraction of a cell). An empty function or k = 0 removes it. */
  void
  SetSkinSpring(SkinFunctionType skin, double stiffness, double step)
  {
    if (!(stiffness >= 0.0) || !std::isfinite(stiffness) || !(step > 0.0) || !std::isfinite(step))
    {
      itkGenericExceptionMacro("a skin spring needs a finite stiffness >= 0 and a positive step, got "
                               << stiffness << " and " << step);
    }
    m_Skin = std::move(skin);
    m_SkinStiffness = stiffness;
    m_SkinStep = step;
  }
  bool
  HasSkinSpring() const
  {
    return static_cast<bool>(m_Skin) && m_SkinStiffness > 0.0;
  }
  /** The point of the skin nearest `position` to first order (one Newton step); false where B is not finite or
   * flat. */
  bool
  SkinPointNear(const PointType & position, PointType & skinPoint) const
  {
    const double value = m_Skin(position);
    VectorType   gradient;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      PointType ahead = position, behind = position;
      ahead[axis] += m_SkinStep;
      behind[axis] -= m_SkinStep;
      gradient[axis] = (m_Skin(ahead) - m_Skin(behind)) / (2.0 * m_SkinStep);
    }
    const double squaredNorm = gradient.GetSquaredNorm();
    if (!std::isfinite(value) || !(squaredNorm > 0.0) || !std::isfinite(squaredNorm))
    {
      return false;
    }
    skinPoint = position - gradient * ((value - 1.0) / squaredNorm);
    return true;
  }
  /** k (s - x) towards the skin, or zero where the skin point is undefined. */
  VectorType
  SkinForce(const PointType & position) const
  {
    PointType skinPoint;
    if (!HasSkinSpring() || !SkinPointNear(position, skinPoint))
    {
      return VectorType(0.0);
    }
    return (skinPoint - position) * m_SkinStiffness;
  }
  ///@}

  void
  Print(std::ostream & os, Indent indent) const
  {
    os << indent << "ForbiddenSpheres: " << m_ForbiddenSpheres.size() << std::endl;
    for (const auto & sphere : m_ForbiddenSpheres)
    {
      os << indent.GetNextIndent() << sphere.Centre << " radius " << sphere.Radius << std::endl;
    }
    os << indent << "ForbiddenMask: " << m_ForbiddenMask.GetPointer() << std::endl;
    os << indent << "SkinSpring: " << (HasSkinSpring() ? "stiffness " + std::to_string(m_SkinStiffness) : "none")
       << std::endl;
    os << indent << "Springs: " << m_Springs.size() << std::endl;
    for (std::size_t s = 0; s < m_Springs.size(); ++s)
    {
      const Spring & spring = m_Springs[s];
      os << indent.GetNextIndent() << KindName(spring.Kind) << ' ' << spring.Anchor << " stiffness " << spring.Stiffness
         << " reach " << spring.Reach;
      if (m_Holds[s].Held)
      {
        os << " holds " << m_Holds[s].Point;
      }
      os << std::endl;
    }
  }

private:
  /** What a pin holds: nothing until it first attaches, then the point of the model it holds (physical). */
  struct Hold
  {
    bool      Held{ false };
    PointType Point{};
  };

  static const char *
  KindName(SpringKind kind)
  {
    switch (kind)
    {
      case SpringKind::Volcano:
        return "volcano";
      case SpringKind::Pin:
        return "pin";
      default:
        return "spring";
    }
  }

  static void
  VerifySpring(const Spring & spring)
  {
    if (!(spring.Stiffness >= 0.0) || !std::isfinite(spring.Stiffness) || !(spring.Reach >= 0.0) ||
        !std::isfinite(spring.Reach))
    {
      itkGenericExceptionMacro("a spring needs a finite stiffness >= 0 and a finite reach >= 0, got stiffness "
                               << spring.Stiffness << " and reach " << spring.Reach);
    }
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      if (!std::isfinite(spring.Anchor[axis]))
      {
        itkGenericExceptionMacro("a spring's anchor must be finite, got " << spring.Anchor);
      }
    }
  }

  /** The mask's value in the voxel holding `point`, 0 outside the mask. */
  unsigned char
  MaskAt(const PointType & point) const
  {
    typename MaskImageType::IndexType index;
    if (!m_ForbiddenMask->TransformPhysicalPointToIndex(point, index) ||
        !m_ForbiddenMask->GetBufferedRegion().IsInside(index))
    {
      return 0;
    }
    return m_ForbiddenMask->GetPixel(index);
  }

  std::vector<ForbiddenSphere>         m_ForbiddenSpheres{};
  typename MaskImageType::ConstPointer m_ForbiddenMask{};
  std::vector<Spring>                  m_Springs{};
  /** Alongside m_Springs: what each pin holds (unused for the other kinds). */
  std::vector<Hold> m_Holds{};
  SkinFunctionType  m_Skin{};
  double            m_SkinStiffness{ 0.0 };
  double            m_SkinStep{ 1.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTSurfaceConstraints.hxx"
#endif

#endif
