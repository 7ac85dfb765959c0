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
#ifndef itkTSurfacesEnums_h
#define itkTSurfacesEnums_h

#include "TSurfacesExport.h"

#include <cstdint>
#include <ostream>

namespace itk
{

/** \class TSurfacesEnums
 * \brief The enumerations of the TSurfaces classes, in one class that is not a template, as ITK 5 keeps its own
 * (itk::CommonEnums, itk::MeshEnums): one type for every dimension and pixel type, which Python's wrapping
 * sees as itk.TSurfacesEnums.PropagationMode_Expand and so on, and an operator<< that prints the qualified name.
 *
 * The classes keep their former names as aliases (TSurfaceImageToMeshFilter<...>::PropagationMode,
 * TopologyAdaptiveModel<d>::PropagationMode, TSurfaceInflationSpeedImageFilter<...>::IntensityModel,
 * TSurfaceOnDemandForces<...>::IntensityModel), so code written against them is unchanged.
 *
 * \ingroup TSurfaces
 */
class TSurfacesEnums
{
public:
  /** \class PropagationMode
   * \brief Which side of the model the burned grid vertices are on.
   * \ingroup TSurfaces */
  enum class PropagationMode : std::uint8_t
  {
    /** Burned vertices are inside; models grow from seeds. */
    Expand,
    /** Burned vertices are outside; one model shrinks from an enclosing start. */
    Shrink
  };

  /** \class IntensityModel
   * \brief How the inflation speed F(I) is made from the intensity (TSurfaceInflationSpeedImageFilter,
   * TSurfaceOnDemandForces).
   * \ingroup TSurfaces */
  enum class IntensityModel : std::uint8_t
  {
    /** F = +1 where |I - mu| <= k sigma, else -1 (the default). */
    Statistics,
    /** F = +1 where I >= T, else -1. */
    Threshold
  };
};

/** Prints the qualified name, e.g. "itk::TSurfacesEnums::PropagationMode::Expand". */
extern TSurfaces_EXPORT std::ostream &
                        operator<<(std::ostream & out, TSurfacesEnums::PropagationMode value);
/** Prints the qualified name, e.g. "itk::TSurfacesEnums::IntensityModel::Statistics". */
extern TSurfaces_EXPORT std::ostream &
                        operator<<(std::ostream & out, TSurfacesEnums::IntensityModel value);

} // namespace itk

#endif // itkTSurfacesEnums_h
