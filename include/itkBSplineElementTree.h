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
#ifndef itkBSplineElementTree_h
#define itkBSplineElementTree_h

#include "itkDataObject.h"
#include "itkObjectFactory.h"
#include "itkTSurfacesCompatibility.h"

#include <cstddef>
#include <ostream>
#include <vector>

namespace itk
{

/** One element of the Boolean tree of an approximated point cloud (Liao and Medioni, section 3.1): a closed B-snake
 * (2D) or B-spline surface (3D) fitted to a group of points. Its region is added to its parent's (`sign` = +1, a
 * missing part: B = B u P) or taken from it (`sign` = -1, a cavity, a hole or a gap: B = B \ P); the roots
 * (`parent` = -1) are the outer elements. `points` counts the data points it was fitted to, and
 * `meanDistance` is their mean distance to it. */
struct BSplineElement
{
  int         sign{ 1 };
  long        parent{ -1 };
  unsigned    depth{ 0 };
  std::size_t points{ 0 };
  std::size_t controlPoints{ 0 };
  double      meanDistance{ 0.0 };
};

/** \class BSplineElementTree
 * \brief The Boolean tree of the elements an approximation found (Liao and Medioni, section 3.1, Fig. 2c), as an
 * ITK data object: the second output of PointSetToBSplineApproximationMeshFilter.
 *
 * Elements are listed parents first; each names its parent by index.
 *
 * \ingroup TSurfaces
 */
class BSplineElementTree : public DataObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(BSplineElementTree);

  using Self = BSplineElementTree;
  using Superclass = DataObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTSurfacesTypeMacro(BSplineElementTree, DataObject);

  const std::vector<BSplineElement> &
  GetElements() const
  {
    return m_Elements;
  }

  void
  SetElements(std::vector<BSplineElement> elements)
  {
    m_Elements = std::move(elements);
    this->Modified();
  }

  void
  Initialize() override
  {
    Superclass::Initialize();
    m_Elements.clear();
  }

protected:
  BSplineElementTree() = default;
  ~BSplineElementTree() override = default;

  void
  PrintSelf(std::ostream & os, Indent indent) const override
  {
    Superclass::PrintSelf(os, indent);
    os << indent << "Elements: " << m_Elements.size() << std::endl;
    for (std::size_t i = 0; i < m_Elements.size(); ++i)
    {
      const BSplineElement & element = m_Elements[i];
      os << indent.GetNextIndent() << i << ": sign " << element.sign << ", parent " << element.parent << ", depth "
         << element.depth << ", points " << element.points << ", control points " << element.controlPoints
         << ", mean distance " << element.meanDistance << std::endl;
    }
  }

private:
  std::vector<BSplineElement> m_Elements{};
};

} // namespace itk

#endif
