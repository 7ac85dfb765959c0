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
#ifndef itkPointCloudNeighbourhood_h
#define itkPointCloudNeighbourhood_h

#include "itkPoint.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace itk
{

/** \class PointCloudNeighbourhood
 * \brief Nearest-point and within-radius queries on a fixed list of points, by a uniform grid of buckets.
 *
 * The approximation of point clouds (Liao and Medioni, sections 3-4) asks, again and again, for the data point
 * nearest a curve or surface sample and for the points near a residual point. A uniform grid of cubic buckets of
 * side `bucketSize` answers both in time that follows the points near the query, not the cloud: the nearest
 * search visits rings of buckets outward and stops once the ring is farther than the best distance found.
 * The points are copied; indices refer to the list given to the constructor.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT PointCloudNeighbourhood
{
public:
  using PointType = Point<double, VDimension>;
  static constexpr std::size_t NoPoint = std::numeric_limits<std::size_t>::max();

  PointCloudNeighbourhood(std::vector<PointType> points, double bucketSize)
      : m_Points(std::move(points)), m_BucketSize(bucketSize > 0.0 ? bucketSize : 1.0)
  {
    for (std::size_t i = 0; i < m_Points.size(); ++i)
    {
      m_Buckets[KeyOf(BucketOf(m_Points[i]))].push_back(i);
    }
    // Nearest() scans the occupied buckets from the first ring whose (2 ring + 1)^D buckets outnumber them.
    while (std::pow(2.0 * static_cast<double>(m_ScanFromRing) + 1.0, VDimension) <=
           static_cast<double>(m_Buckets.size()))
    {
      ++m_ScanFromRing;
    }
    if (!m_Points.empty())
    {
      m_Lowest = BucketOf(m_Points[0]);
      m_Highest = m_Lowest;
      for (const auto & point : m_Points)
      {
        const auto bucket = BucketOf(point);
        for (unsigned int axis = 0; axis < VDimension; ++axis)
        {
          m_Lowest[axis] = std::min(m_Lowest[axis], bucket[axis]);
          m_Highest[axis] = std::max(m_Highest[axis], bucket[axis]);
        }
      }
    }
  }

  const std::vector<PointType> &
  GetPoints() const
  {
    return m_Points;
  }

  /** The index of the point nearest `query` (NoPoint for an empty cloud); `distance` receives its distance. */
  std::size_t
  Nearest(const PointType & query, double & distance) const
  {
    std::size_t best = NoPoint;
    double      bestSquared = std::numeric_limits<double>::infinity();
    const auto  centre = BucketOf(query);
    const long  farthestRing = FarthestRing(centre);
    for (long ring = 0; ring <= farthestRing; ++ring)
    {
      // Every point of a bucket in this ring is at least (ring - 1) buckets away.
      const double ringDistance = (static_cast<double>(ring) - 1.0) * m_BucketSize;
      if (best != NoPoint && ringDistance > 0.0 && ringDistance * ringDistance > bestSquared)
      {
        break;
      }
      if (ring >= m_ScanFromRing)
      {
        // A query far from the cloud: the rings up to this one hold more buckets than the cloud occupies (a point
        // 50 units from a curve on buckets of a quarter unit: 10^5 look-ups of mostly empty buckets in 2D), so the
        // occupied buckets of this ring and beyond are scanned instead. Exact ties go to the smaller index.
        ScanOccupiedBuckets(query, centre, ring, best, bestSquared);
        break;
      }
      ForEachBucketOfRing(centre, ring, [&](const std::vector<std::size_t> & bucket) {
        for (const std::size_t index : bucket)
        {
          const double squared = query.SquaredEuclideanDistanceTo(m_Points[index]);
          if (squared < bestSquared)
          {
            bestSquared = squared;
            best = index;
          }
        }
      });
    }
    distance = best == NoPoint ? std::numeric_limits<double>::infinity() : std::sqrt(bestSquared);
    return best;
  }

  /** Calls visit(index, distance) for every point within `radius` of `query`. */
  template <typename TVisit>
  void
  ForEachWithin(const PointType & query, double radius, TVisit && visit) const
  {
    const auto  lower = BucketOf(query, -radius);
    const auto  upper = BucketOf(query, radius);
    BucketIndex bucket = lower;
    while (true)
    {
      const auto found = m_Buckets.find(KeyOf(bucket));
      if (found != m_Buckets.end())
      {
        for (const std::size_t index : found->second)
        {
          const double squared = query.SquaredEuclideanDistanceTo(m_Points[index]);
          if (squared <= radius * radius)
          {
            visit(index, std::sqrt(squared));
          }
        }
      }
      unsigned int axis = 0;
      for (; axis < VDimension; ++axis)
      {
        if (++bucket[axis] <= upper[axis])
        {
          break;
        }
        bucket[axis] = lower[axis];
      }
      if (axis == VDimension)
      {
        return;
      }
    }
  }

private:
  using BucketIndex = std::array<long, VDimension>;

  BucketIndex
  BucketOf(const PointType & point, double shift = 0.0) const
  {
    BucketIndex bucket{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      bucket[axis] = static_cast<long>(std::floor((point[axis] + shift) / m_BucketSize));
    }
    return bucket;
  }

  static std::uint64_t
  KeyOf(const BucketIndex & bucket)
  {
    // 21 bits an axis, offset to be positive: buckets of 1 unit cover +-10^6 units.
    std::uint64_t key = 0;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      key = (key << 21) | (static_cast<std::uint64_t>(bucket[axis] + (1L << 20)) & ((1ULL << 21) - 1));
    }
    return key;
  }

  /** The ring beyond which no bucket holds a point. */
  long
  FarthestRing(const BucketIndex & centre) const
  {
    long ring = 0;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      ring = std::max({ ring, std::abs(centre[axis] - m_Lowest[axis]), std::abs(m_Highest[axis] - centre[axis]) });
    }
    return ring;
  }

  /** Nearest() over the occupied buckets at Chebyshev distance `firstRing` or more from `centre`. */
  void
  ScanOccupiedBuckets(const PointType &   query,
                      const BucketIndex & centre,
                      long                firstRing,
                      std::size_t &       best,
                      double &            bestSquared) const
  {
    for (const auto & entry : m_Buckets)
    {
      const auto & members = entry.second;
      const auto   bucket = BucketOf(m_Points[members.front()]);
      long         chebyshev = 0;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        chebyshev = std::max(chebyshev, std::abs(bucket[axis] - centre[axis]));
      }
      const double ringDistance = (static_cast<double>(chebyshev) - 1.0) * m_BucketSize;
      if (chebyshev < firstRing || (ringDistance > 0.0 && ringDistance * ringDistance > bestSquared))
      {
        continue;
      }
      for (const std::size_t index : members)
      {
        const double squared = query.SquaredEuclideanDistanceTo(m_Points[index]);
        if (squared < bestSquared || (squared == bestSquared && index < best))
        {
          bestSquared = squared;
          best = index;
        }
      }
    }
  }

  /** Visits the occupied buckets whose Chebyshev distance from `centre` is exactly `ring`. */
  template <typename TVisit>
  void
  ForEachBucketOfRing(const BucketIndex & centre, long ring, TVisit && visit) const
  {
    BucketIndex offset;
    offset.fill(-ring);
    while (true)
    {
      long chebyshev = 0;
      for (unsigned int axis = 0; axis < VDimension; ++axis)
      {
        chebyshev = std::max(chebyshev, std::abs(offset[axis]));
      }
      if (chebyshev == ring)
      {
        BucketIndex bucket;
        for (unsigned int axis = 0; axis < VDimension; ++axis)
        {
          bucket[axis] = centre[axis] + offset[axis];
        }
        const auto found = m_Buckets.find(KeyOf(bucket));
        if (found != m_Buckets.end())
        {
          visit(found->second);
        }
      }
      unsigned int axis = 0;
      for (; axis < VDimension; ++axis)
      {
        // Inner rows of the ring need only their two end buckets along axis 0.
        const bool innerRow = axis == 0 && ring > 0 && offset[0] == -ring && [&] {
          for (unsigned int other = 1; other < VDimension; ++other)
          {
            if (std::abs(offset[other]) == ring)
            {
              return false;
            }
          }
          return true;
        }();
        offset[axis] += innerRow ? 2 * ring : 1;
        if (offset[axis] <= ring)
        {
          break;
        }
        offset[axis] = -ring;
      }
      if (axis == VDimension)
      {
        return;
      }
    }
  }

  std::vector<PointType>                                      m_Points{};
  double                                                      m_BucketSize{ 1.0 };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> m_Buckets{};
  BucketIndex                                                 m_Lowest{};
  BucketIndex                                                 m_Highest{};
  long                                                        m_ScanFromRing{ 0 };
};

} // namespace itk

#endif
