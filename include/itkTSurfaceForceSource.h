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
#ifndef itkTSurfaceForceSource_h
#define itkTSurfaceForceSource_h

#include "itkImageBase.h"
#include "itkObject.h"
#include "itkPoint.h"
#include "itkTSurfacesCompatibility.h"
#include "itkVector.h"

#include <algorithm>
#include <cmath>

namespace itk
{

/** \class TSurfaceForceSource
 * \brief Where TSurfaceImageToMeshFilter reads its image forces when they do not come as whole images: the
 * inflation speed F, the edge potential P and the edge force -grad P at a physical point (thesis eq. 4.5, 4.6).
 *
 * The filter normally samples three whole images (TSurfaceInflationSpeedImageFilter,
 * TSurfaceEdgePotentialImageFilter). A force source computes the same values where the model samples them and
 * nowhere else (TSurfaceOnDemandForces), so that a small structure in a large volume costs what the structure
 * costs (issue 14; the thesis's "virtual grid" of section 1.3.4 applied to the forces). Sampling is
 * (bi/tri)linear interpolation of the grid's voxels, exactly as TSurfacesLinearStencil does it on the images.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT TSurfaceForceSource : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TSurfaceForceSource);

  using Self = TSurfaceForceSource;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkTSurfacesTypeMacro(TSurfaceForceSource, Object);

  static constexpr unsigned int ImageDimension = VDimension;
  using PointType = Point<double, VDimension>;
  using VectorType = Vector<double, VDimension>;
  using GeometryType = ImageBase<VDimension>;

  /** The values at one point. Outside the grid (beyond half a voxel) `Inside` is false and nothing else is set. */
  struct Sample
  {
    bool       Inside{ false };
    double     Speed{ 0.0 };
    double     Potential{ 0.0 };
    VectorType EdgeForce{};
  };

  /** The grid the forces live on: origin, spacing, direction and largest region (its buffer is not read). */
  virtual const GeometryType *
  GetGeometry() const = 0;

  /** Checks the parameters and computes what needs the whole of a normalisation window; called once before a run
   * samples. Throws ExceptionObject on bad parameters. */
  virtual void
  Initialize() = 0;

  /** F at `point` and, when asked, P and -grad P there. Safe to call from several threads at once. */
  virtual Sample
  SampleAt(const PointType & point, bool potential, bool edgeForce) const = 0;

  /** The factor (1 + P)^m that scales a retreat (F < 0) at a point of potential P: the mesh filters'
   * RetreatFadingPower m. */
  static double
  RetreatFading(double potential, double power)
  {
    // P lies in [-1, 0]; rounding must not make the base negative, which an odd power would turn into a push.
    const double closeness = std::max(0.0, 1.0 + potential);
    // A whole power, the default among them, by products: 2 ns a call where std::pow took 21 (this VM, -O2).
    if (power == std::floor(power))
    {
      double fading = 1.0;
      for (int factor = 0; factor < static_cast<int>(power); ++factor)
      {
        fading *= closeness;
      }
      return fading;
    }
    return std::pow(closeness, power);
  }

protected:
  TSurfaceForceSource() = default;
  ~TSurfaceForceSource() override = default;
};

} // end namespace itk

#endif
