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
#ifndef itkPhantomSuperquadricImage_h
#define itkPhantomSuperquadricImage_h

#include "itkImage.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkSuperquadricCell.h"

#include <cmath>
#include <random>
#include <vector>

namespace itk
{

/** \class PhantomSuperquadricImage
 * \brief A phantom of superquadric cells with known parameters: each voxel holds the outside value blended
 * with the inside value by the fraction of its 4^D sub-voxel points inside any of the cells (partial volume,
 * so the boundary is known to a fraction of a voxel), plus Gaussian noise of a given standard deviation from
 * a seeded generator. Origin, spacing and direction are honoured, so the cells are placed in physical space.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class PhantomSuperquadricImage
{
public:
  using ImageType = Image<float, VDimension>;
  using CellType = SuperquadricCell<VDimension>;

  typename ImageType::SizeType      size{};
  typename ImageType::SpacingType   spacing{ 1.0 };
  typename ImageType::PointType     origin{};
  typename ImageType::DirectionType direction{ ImageType::DirectionType::GetIdentity() };
  std::vector<CellType>             cells{};
  double                            insideValue{ 200.0 };
  double                            outsideValue{ 50.0 };
  double                            noiseStandardDeviation{ 0.0 };
  unsigned int                      randomSeed{ 7 };

  typename ImageType::Pointer
  Make() const
  {
    auto image = ImageType::New();
    image->SetRegions(typename ImageType::RegionType(size));
    image->SetSpacing(spacing);
    image->SetOrigin(origin);
    image->SetDirection(direction);
    image->Allocate();
    std::mt19937                     generator(randomSeed);
    std::normal_distribution<double> noise(0.0, 1.0);
    constexpr int                    subdivisions = 4;
    constexpr int                    samples = VDimension == 2 ? 16 : 64;
    for (ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      int inside = 0;
      for (int sample = 0; sample < samples; ++sample)
      {
        ContinuousIndex<double, VDimension> index;
        int                                 code = sample;
        for (unsigned int axis = 0; axis < VDimension; ++axis)
        {
          index[axis] = it.GetIndex()[axis] - 0.5 + (code % subdivisions + 0.5) / subdivisions;
          code /= subdivisions;
        }
        Point<double, VDimension> point;
        image->TransformContinuousIndexToPhysicalPoint(index, point);
        typename CellType::VectorType at;
        for (unsigned int axis = 0; axis < VDimension; ++axis)
        {
          at[axis] = point[axis];
        }
        for (const CellType & cell : cells)
        {
          if (cell.IsInside(at))
          {
            ++inside;
            break;
          }
        }
      }
      const double fraction = static_cast<double>(inside) / samples;
      const double clean = outsideValue + fraction * (insideValue - outsideValue);
      it.Set(static_cast<float>(clean + noiseStandardDeviation * noise(generator)));
    }
    return image;
  }
};

} // end namespace itk

#endif
