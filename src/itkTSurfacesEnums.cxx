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

#include "itkTSurfacesEnums.h"

namespace itk
{

std::ostream &
operator<<(std::ostream & out, const TSurfacesEnums::PropagationMode value)
{
  switch (value)
  {
    case TSurfacesEnums::PropagationMode::Expand:
      return out << "itk::TSurfacesEnums::PropagationMode::Expand";
    case TSurfacesEnums::PropagationMode::Shrink:
      return out << "itk::TSurfacesEnums::PropagationMode::Shrink";
  }
  return out << "INVALID VALUE FOR itk::TSurfacesEnums::PropagationMode";
}

std::ostream &
operator<<(std::ostream & out, const TSurfacesEnums::IntensityModel value)
{
  switch (value)
  {
    case TSurfacesEnums::IntensityModel::Statistics:
      return out << "itk::TSurfacesEnums::IntensityModel::Statistics";
    case TSurfacesEnums::IntensityModel::Threshold:
      return out << "itk::TSurfacesEnums::IntensityModel::Threshold";
  }
  return out << "INVALID VALUE FOR itk::TSurfacesEnums::IntensityModel";
}

} // namespace itk
