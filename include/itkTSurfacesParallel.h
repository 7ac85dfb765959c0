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
#ifndef itkTSurfacesParallel_h
#define itkTSurfacesParallel_h

#include "itkMultiThreaderBase.h"

#include <cstddef>

namespace itk
{
namespace TSurfacesDetail
{

/** Below this many voxels a pass over an image costs less than waking ITK's threads. */
constexpr std::size_t MinimumVoxelsForThreads = 65536;

/** visit(i) for i in [0, count): on ITK's threads when `onThreads`, else in order on the calling thread. The
 * callers' items are independent, so the result is the same either way. */
template <typename TVisit>
void
ForEachIndex(std::size_t count, bool onThreads, TVisit && visit)
{
  if (!onThreads)
  {
    for (std::size_t i = 0; i < count; ++i)
    {
      visit(i);
    }
    return;
  }
  MultiThreaderBase::New()->ParallelizeArray(
    0, static_cast<SizeValueType>(count), [&visit](SizeValueType i) { visit(static_cast<std::size_t>(i)); }, nullptr);
}

} // namespace TSurfacesDetail
} // namespace itk

#endif
