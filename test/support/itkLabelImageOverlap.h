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
#ifndef itkLabelImageOverlap_h
#define itkLabelImageOverlap_h

#include "itkImageRegionConstIterator.h"

#include <cstddef>
#include <type_traits>

namespace itk
{

/** The Dice coefficient of the nonzero voxels of two label images on the same grid (the tests' accuracy measure):
 * 2 |A and B| / (|A| + |B|), 1 for two empty images. Takes raw or smart pointers. */
template <typename TFirst, typename TSecond>
double
LabelImageDice(const TFirst & first, const TSecond & second)
{
  using FirstImage = std::remove_cv_t<std::remove_reference_t<decltype(*first)>>;
  using SecondImage = std::remove_cv_t<std::remove_reference_t<decltype(*second)>>;
  std::size_t                           both = 0, inFirst = 0, inSecond = 0;
  ImageRegionConstIterator<FirstImage>  a(&*first, first->GetBufferedRegion());
  ImageRegionConstIterator<SecondImage> b(&*second, second->GetBufferedRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    const bool inA = a.Get() != 0, inB = b.Get() != 0;
    both += (inA && inB) ? 1 : 0;
    inFirst += inA ? 1 : 0;
    inSecond += inB ? 1 : 0;
  }
  return inFirst + inSecond == 0 ? 1.0 : 2.0 * static_cast<double>(both) / static_cast<double>(inFirst + inSecond);
}

} // end namespace itk

#endif
