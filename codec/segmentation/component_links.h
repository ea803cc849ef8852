// For every point, its nearest point in another component: the proximity
// links that motion segmentation (motion_segmentation.h, step 4) adds
// between the disconnected pieces of a mesh.
//
// Exact: the answer for point v is the u with comp[u] != comp[v] that
// minimises (d(v, u), u) lexicographically, where d is the squared Euclidean
// distance summed over x, y, z in that order, the same double operations as
// the brute-force scan it replaces (so the links, and the partitions and
// streams made from them, do not change). -1 where every point is in v's
// component.
//
// Cost: a k-d tree over the points whose nodes know whether all their points
// are in one component; a query skips a node that is all in its own
// component or whose box is farther than the best point so far. The box
// bound never exceeds a point's computed distance (rounding is monotone), so
// the pruning is exact. O(V log V) for meshes whose components are not
// interleaved point by point, against O(V^2) for the scan.
#pragma once

#include <cstdint>
#include <vector>

namespace famc {

// points: `count` points of 3 doubles, `stride` doubles apart (>= 3);
// comp: their component ids (size count). Precondition: finite coordinates.
std::vector<int32_t> NearestInOtherComponent(const double* points, int count, int stride,
                                             const std::vector<int32_t>& comp);

namespace internal {
// The O(V^2) scan, the oracle of the tests and benchmarks.
std::vector<int32_t> NearestInOtherComponentBruteForce(const double* points, int count, int stride,
                                                       const std::vector<int32_t>& comp);
}  // namespace internal

}  // namespace famc
