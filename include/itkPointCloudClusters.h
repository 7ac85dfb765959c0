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
#ifndef itkPointCloudClusters_h
#define itkPointCloudClusters_h

#include "itkPointCloudNeighbourhood.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace itk
{

/** \class PointCloudClusters
 * \brief Single-linkage clusters of points: two points share a cluster when a chain of points, each within
 * `linkDistance` of the next, joins them (Liao and Medioni, section 3.1: residual data points and bad spans are
 * "clustered into groups").
 *
 * Clusters are listed by their smallest point index, and each cluster's indices ascend, so the result does not
 * depend on the bucket layout.
 *
 * \ingroup TSurfaces
 */
template <unsigned int VDimension>
class ITK_TEMPLATE_EXPORT PointCloudClusters
{
public:
  using PointType = Point<double, VDimension>;
  using Cluster = std::vector<std::size_t>;

  PointCloudClusters() = delete;

  static std::vector<Cluster>
  Find(const std::vector<PointType> & points, double linkDistance)
  {
    const PointCloudNeighbourhood<VDimension> neighbourhood(points, linkDistance);
    std::vector<std::size_t>                  root(points.size());
    std::iota(root.begin(), root.end(), std::size_t{ 0 });
    auto find = [&root](std::size_t index) {
      while (root[index] != index)
      {
        root[index] = root[root[index]];
        index = root[index];
      }
      return index;
    };
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      neighbourhood.ForEachWithin(points[i], linkDistance, [&](std::size_t j, double) {
        const std::size_t a = find(i);
        const std::size_t b = find(j);
        if (a != b)
        {
          root[std::max(a, b)] = std::min(a, b);
        }
      });
    }
    std::vector<Cluster>     clusters;
    std::vector<std::size_t> clusterOfRoot(points.size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      const std::size_t r = find(i);
      if (clusterOfRoot[r] == points.size())
      {
        clusterOfRoot[r] = clusters.size();
        clusters.emplace_back();
      }
      clusters[clusterOfRoot[r]].push_back(i);
    }
    return clusters;
  }
};

} // namespace itk

#endif
