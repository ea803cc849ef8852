#include "codec/keyframe/keyframe_shared.h"

#include <array>
#include <deque>

#include "codec/mesh/adjacency.h"

namespace famc {

Status KeyframeOptions::Validate() const {
  if (quant_bits < 4 || quant_bits > 24)
    return InvalidArgumentError("qFrame0 = " + std::to_string(quant_bits) + " bits: allowed range is [4, 24]");
  return Status::Ok();
}

Eigen::Vector3d KeyframeGrid::Reconstruct(const Eigen::Vector3i& q) const { return origin + q.cast<double>() * step; }

std::vector<PredictionStep> PlanKeyframeTraversal(const TriangleMatrix& triangles, int num_vertices) {
  std::vector<PredictionStep> steps;
  steps.reserve(static_cast<size_t>(num_vertices));
  std::vector<char> coded(static_cast<size_t>(num_vertices), 0);
  int32_t last = -1;
  auto emit = [&](PredictionStep s) {
    coded[static_cast<size_t>(s.vertex)] = 1;
    last = s.vertex;
    steps.push_back(s);
  };

  const int T = static_cast<int>(triangles.rows());
  if (T > 0) {
    // The caller validated the indices, so this cannot fail.
    const StatusOr<CsrAdjacency> adj = BuildTriangleAdjacency(triangles, num_vertices);
    std::vector<int32_t> parent(static_cast<size_t>(T), -1);
    std::vector<char> seen(static_cast<size_t>(T), 0);
    std::deque<int32_t> queue;
    for (int root = 0; root < T; ++root) {
      if (seen[root]) continue;
      seen[root] = 1;
      queue.push_back(root);
      while (!queue.empty()) {
        const int32_t t = queue.front();
        queue.pop_front();
        const std::array<int32_t, 3> tv = {triangles(t, 0), triangles(t, 1), triangles(t, 2)};
        // The parent's edge shared with t, and the parent's opposite vertex.
        int32_t ea = -1, eb = -1, opp = -1;
        if (parent[t] >= 0) {
          const int32_t p = parent[t];
          for (int i = 0; i < 3; ++i) {
            const int32_t pv = triangles(p, i);
            const bool shared = pv == tv[0] || pv == tv[1] || pv == tv[2];
            if (!shared)
              opp = pv;
            else if (ea < 0)
              ea = pv;
            else if (pv != ea)
              eb = pv;
          }
        }
        for (int i = 0; i < 3; ++i) {
          const int32_t v = tv[i];
          if (coded[v]) continue;
          PredictionStep s{v};
          if (ea >= 0 && eb >= 0 && opp >= 0 && v != ea && v != eb && coded[ea] && coded[eb] && coded[opp]) {
            s.a = ea;
            s.b = eb;
            s.c = opp;
          } else {
            for (int j = 0; j < 3 && s.a < 0; ++j)
              if (tv[j] != v && coded[tv[j]]) s.a = tv[j];
            if (s.a < 0) s.a = last;  // first vertex of a component: previous one
          }
          emit(s);
        }
        if (adj.ok()) {
          for (int32_t n : adj->of(t)) {
            if (seen[n]) continue;
            seen[n] = 1;
            parent[n] = t;
            queue.push_back(n);
          }
        }
      }
    }
  }
  for (int32_t v = 0; v < num_vertices; ++v) {
    if (!coded[v]) emit(PredictionStep{v, last});
  }
  return steps;
}

}  // namespace famc
