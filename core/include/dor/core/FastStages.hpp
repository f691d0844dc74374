#pragma once

#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/Stages.hpp"

// Fast versions of two stages with the results of PCL's; removeOutliers and extractClusters stay
// as the reference. Both spread their work over TBB's threads.
namespace dor {

// The result of removeOutliers (PCL's StatisticalOutlierRemoval): a point's score is the mean
// distance to its k nearest neighbours, itself excluded, among all finite points of `cloud` (PCL
// searches the whole cloud, not only `indices`). Points scoring above mean + stddev_mul * stddev
// of all scores are outliers; non-finite points are kept, as PCL does. Both lists keep the order
// of `indices`. Scores are computed as PCL computes them (float squared distances, square roots
// summed in double in ascending order), so the labels are PCL's. Organized clouds (height > 1)
// are searched exactly too; PCL switches to a projective neighbour search for those.
OutlierResult removeOutliersFast(const Cloud& cloud, const Indices& indices, const OutlierParams& params);

// The clusters of extractClusters (PCL's EuclideanClusterExtraction): connected components of
// the points of `indices` under "distance < tolerance" (strict, as PCL's radius search), kept when
// their size is within [min_size, max_size]; larger components are dropped, not split. Non-finite
// points belong to no cluster (PCL aborts on them); repeated indices count once.
// Order: clusters by size descending, equal sizes by their smallest index; indices ascending within
// a cluster (PCL sorts by size too but leaves the order of equal sizes unspecified).
std::vector<Indices> extractClustersFast(const Cloud& cloud, const Indices& indices,
                                         const ClusterParams& params);

}  // namespace dor
