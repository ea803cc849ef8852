#include "codec/segmentation/component_links.h"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>

namespace famc {
namespace {

// d(v, u) of the header: the exact expression of the scan, in its order.
inline double SquaredDistance(const double* a, const double* b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
}

constexpr int kLeafSize = 16;

class ComponentTree {
 public:
  ComponentTree(const double* points, int count, int stride, const std::vector<int32_t>& comp)
      : points_(points), stride_(stride), comp_(comp), order_(static_cast<size_t>(count)) {
    std::iota(order_.begin(), order_.end(), 0);
    nodes_.reserve(static_cast<size_t>(2 * (count / kLeafSize + 1)));
    if (count > 0) Build(0, count);
  }

  int32_t Nearest(int32_t v) const {
    Best best{std::numeric_limits<double>::infinity(), -1};
    if (!nodes_.empty()) Visit(0, point(v), comp_[v], &best);
    return best.u;
  }

 private:
  struct Node {
    std::array<double, 3> lo, hi;
    int begin, end;           // range of order_
    int left = -1, right = -1;  // children (-1: leaf)
    int32_t label;            // the one component of every point, or -1
  };
  struct Best {
    double d;
    int32_t u;
  };

  const double* point(int32_t v) const { return points_ + static_cast<size_t>(v) * stride_; }

  int Build(int begin, int end) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back({});
    Node n;
    n.begin = begin;
    n.end = end;
    n.lo.fill(std::numeric_limits<double>::infinity());
    n.hi.fill(-std::numeric_limits<double>::infinity());
    n.label = comp_[order_[begin]];
    for (int i = begin; i < end; ++i) {
      const double* p = point(order_[i]);
      for (int a = 0; a < 3; ++a) {
        n.lo[a] = std::min(n.lo[a], p[a]);
        n.hi[a] = std::max(n.hi[a], p[a]);
      }
      if (comp_[order_[i]] != n.label) n.label = -1;
    }
    if ((end - begin > kLeafSize && n.label == -1) || end - begin > 4 * kLeafSize) {
      int axis = 0;
      for (int a = 1; a < 3; ++a)
        if (n.hi[a] - n.lo[a] > n.hi[axis] - n.lo[axis]) axis = a;
      const int mid = begin + (end - begin) / 2;
      // Ties broken by index: the tree, hence the visit order, is the same
      // on every platform (the answer would not change anyway).
      std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                       [&](int32_t x, int32_t y) {
                         const double px = point(x)[axis], py = point(y)[axis];
                         return px < py || (px == py && x < y);
                       });
      n.left = Build(begin, mid);
      n.right = Build(mid, end);
    }
    nodes_[static_cast<size_t>(id)] = n;
    return id;
  }

  // Lower bound of d(p, u) over the node's box, never above the computed
  // distance of a point inside it (monotone rounding of -, * and +).
  static double BoxDistance(const Node& n, const double* p) {
    double sum = 0;
    for (int a = 0; a < 3; ++a) {
      double gap = 0;
      if (p[a] < n.lo[a])
        gap = n.lo[a] - p[a];
      else if (p[a] > n.hi[a])
        gap = p[a] - n.hi[a];
      sum += gap * gap;
    }
    return sum;
  }

  void Visit(int id, const double* p, int32_t own, Best* best) const {
    const Node& n = nodes_[static_cast<size_t>(id)];
    if (n.label == own) return;
    // Strict: a box at exactly the best distance may hold a smaller index.
    if (BoxDistance(n, p) > best->d) return;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const int32_t u = order_[i];
        if (comp_[u] == own) continue;
        const double d = SquaredDistance(p, point(u));
        if (d < best->d || (d == best->d && u < best->u)) *best = {d, u};
      }
      return;
    }
    const double dl = BoxDistance(nodes_[static_cast<size_t>(n.left)], p);
    const double dr = BoxDistance(nodes_[static_cast<size_t>(n.right)], p);
    if (dl <= dr) {
      Visit(n.left, p, own, best);
      Visit(n.right, p, own, best);
    } else {
      Visit(n.right, p, own, best);
      Visit(n.left, p, own, best);
    }
  }

  const double* points_;
  int stride_;
  const std::vector<int32_t>& comp_;
  std::vector<int32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace

std::vector<int32_t> NearestInOtherComponent(const double* points, int count, int stride,
                                             const std::vector<int32_t>& comp) {
  const ComponentTree tree(points, count, stride, comp);
  std::vector<int32_t> nearest(static_cast<size_t>(count), -1);
#pragma omp parallel for schedule(dynamic, 256)
  for (int v = 0; v < count; ++v) nearest[v] = tree.Nearest(v);
  return nearest;
}

std::vector<int32_t> internal::NearestInOtherComponentBruteForce(const double* points, int count, int stride,
                                                                 const std::vector<int32_t>& comp) {
  std::vector<int32_t> nearest(static_cast<size_t>(count), -1);
#pragma omp parallel for schedule(dynamic, 32)
  for (int v = 0; v < count; ++v) {
    const double* pv = points + static_cast<size_t>(v) * stride;
    double best = std::numeric_limits<double>::infinity();
    for (int u = 0; u < count; ++u) {
      if (comp[u] == comp[v]) continue;
      const double d = SquaredDistance(pv, points + static_cast<size_t>(u) * stride);
      if (d < best) {
        best = d;
        nearest[v] = u;
      }
    }
  }
  return nearest;
}

}  // namespace famc
