#include "codec/mesh/refine.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace famc {
namespace {

Status CheckSize(const char* what, int64_t vertices, int64_t frames) {
  if (vertices > std::numeric_limits<int32_t>::max() || vertices * frames > kMaxStreamVertexFrames)
    return InvalidArgumentError(std::string(what) + ": " + std::to_string(vertices) + " vertices x " +
                                std::to_string(frames) + " frames is above the limit of " +
                                std::to_string(kMaxStreamVertexFrames) + " vertex positions");
  return Status::Ok();
}

// One level of the midpoint split.
Animation SplitOnce(const Animation& in) {
  const int nv = in.num_vertices();
  const int nt = in.num_triangles();
  const int nf = in.num_frames();
  const TriangleMatrix& tri = in.triangles();
  // Edge (min, max) -> its midpoint's id, numbered by first use.
  std::unordered_map<uint64_t, int32_t> midpoint;
  midpoint.reserve(static_cast<size_t>(nt) * 2);
  std::vector<std::pair<int32_t, int32_t>> ends;  // of each new vertex
  auto mid = [&](int32_t a, int32_t b) {
    const uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
    const auto [it, inserted] = midpoint.emplace(key, nv + static_cast<int32_t>(ends.size()));
    if (inserted) ends.emplace_back(a, b);
    return it->second;
  };
  TriangleMatrix out_tri(static_cast<Eigen::Index>(nt) * 4, 3);
  for (int t = 0; t < nt; ++t) {
    const int32_t a = tri(t, 0), b = tri(t, 1), c = tri(t, 2);
    const int32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    const Eigen::Index r = static_cast<Eigen::Index>(t) * 4;
    out_tri.row(r) << a, ab, ca;
    out_tri.row(r + 1) << ab, b, bc;
    out_tri.row(r + 2) << ca, bc, c;
    out_tri.row(r + 3) << ab, bc, ca;
  }
  const int nv2 = nv + static_cast<int>(ends.size());
  PositionMatrix pos(nf, static_cast<Eigen::Index>(nv2) * 3);
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nf; ++f) {
    const double* src = in.positions().data() + static_cast<std::ptrdiff_t>(f) * in.positions().cols();
    double* dst = pos.data() + static_cast<std::ptrdiff_t>(f) * pos.cols();
    std::copy(src, src + static_cast<std::ptrdiff_t>(nv) * 3, dst);
    for (size_t e = 0; e < ends.size(); ++e) {
      const double* p = src + 3 * static_cast<std::ptrdiff_t>(ends[e].first);
      const double* q = src + 3 * static_cast<std::ptrdiff_t>(ends[e].second);
      double* m = dst + 3 * (static_cast<std::ptrdiff_t>(nv) + static_cast<std::ptrdiff_t>(e));
      for (int r = 0; r < 3; ++r) m[r] = 0.5 * (p[r] + q[r]);
    }
  }
  return Animation(std::move(pos), std::move(out_tri), in.metadata());
}

}  // namespace

int64_t SubdividedVertexCount(int num_vertices, const TriangleMatrix& triangles, int levels) {
  std::vector<uint64_t> keys;
  keys.reserve(static_cast<size_t>(triangles.rows()) * 3);
  for (Eigen::Index r = 0; r < triangles.rows(); ++r) {
    for (int k = 0; k < 3; ++k) {
      const int32_t a = triangles(r, k), b = triangles(r, (k + 1) % 3);
      keys.push_back((static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b)));
    }
  }
  std::sort(keys.begin(), keys.end());
  int64_t e = std::unique(keys.begin(), keys.end()) - keys.begin();
  // A level adds a vertex per distinct edge, splits every edge in two and
  // adds three edges inside every triangle, which it splits in four.
  int64_t v = num_vertices, t = triangles.rows();
  for (int l = 0; l < levels && v <= std::numeric_limits<int32_t>::max(); ++l) {
    v += e;
    e = 2 * e + 3 * t;
    t *= 4;
  }
  return v;
}

StatusOr<Animation> SubdivideAnimation(const Animation& animation, int levels) {
  if (levels < 0 || levels > kMaxSubdivideLevels)
    return InvalidArgumentError("subdivide: " + std::to_string(levels) + " levels outside [0, " +
                                std::to_string(kMaxSubdivideLevels) + "]");
  if (levels > 0 && !animation.has_triangles())
    return InvalidArgumentError("subdivide: the animation has no triangles to split");
  if (levels == 0) return animation;
  // Checked before any level is built.
  const int64_t v = SubdividedVertexCount(animation.num_vertices(), animation.triangles(), levels);
  RETURN_IF_ERROR(CheckSize("subdivide", v, animation.num_frames()));
  Animation out = SplitOnce(animation);
  for (int l = 1; l < levels; ++l) out = SplitOnce(out);
  return out;
}

StatusOr<Animation> StretchAnimation(const Animation& animation, int factor) {
  if (factor < 1 || factor > kMaxStretchFactor)
    return InvalidArgumentError("stretch: factor " + std::to_string(factor) + " outside [1, " +
                                std::to_string(kMaxStretchFactor) + "]");
  const int nf = animation.num_frames();
  const int64_t nf2 = (static_cast<int64_t>(nf) - 1) * factor + 1;
  RETURN_IF_ERROR(CheckSize("stretch", animation.num_vertices(), nf2));
  if (factor == 1 || nf <= 1) return animation;
  PositionMatrix pos(nf2, animation.positions().cols());
#pragma omp parallel for schedule(static)
  for (int64_t g = 0; g < nf2; ++g) {
    const int64_t i = g / factor;
    const int k = static_cast<int>(g % factor);
    if (k == 0) {
      pos.row(g) = animation.positions().row(i);
    } else {
      const double w = static_cast<double>(k) / factor;
      pos.row(g) = (1.0 - w) * animation.positions().row(i) + w * animation.positions().row(i + 1);
    }
  }
  return Animation(std::move(pos), animation.triangles(), animation.metadata());
}

StatusOr<Animation> RefineAnimation(Animation animation, int levels, int factor) {
  if (levels != 0) {
    ASSIGN_OR_RETURN(animation, SubdivideAnimation(animation, levels));
  }
  if (factor != 1) {
    ASSIGN_OR_RETURN(animation, StretchAnimation(animation, factor));
  }
  return animation;
}

}  // namespace famc
