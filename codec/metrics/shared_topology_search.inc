// The kernels of the shared-topology search (SharedTopologySearch and what
// it calls), compiled once per instruction set by shared_topology_search.cc,
// each time inside its own namespace: with FAMC_SURFACE_AVX2 defined, packs
// are four doubles (AVX2, in a region compiled for it); else two (SSE2,
// which every x86-64 has; plain scalars elsewhere). Every lane does the same
// IEEE operations in the same order whatever the width (no fused
// multiply-add: FMA is not enabled), so every path gives the same bits; a
// test checks it.
// Needs, from the includer: kInf, kBlock, kNumCoefficients (the flat layout
// of a candidate's functions), FrameTriangle, PrepareFrame, SpatialOrder,
// ForEachTriangleUvCompact, Accumulator. Not a header: no include guard.
//
// (Written with intrinsics because GCC does not if-convert these min/max
// chains under its default -ftrapping-math.)
#if defined(FAMC_SURFACE_AVX2)
constexpr int kLanes = 4;
struct Pack {
  __m256d x;
};
inline Pack Load(const double* p) { return {_mm256_loadu_pd(p)}; }
inline void Store(double* p, Pack a) { _mm256_storeu_pd(p, a.x); }
inline Pack Splat(double a) { return {_mm256_set1_pd(a)}; }
inline Pack operator+(Pack a, Pack b) { return {_mm256_add_pd(a.x, b.x)}; }
inline Pack operator-(Pack a, Pack b) { return {_mm256_sub_pd(a.x, b.x)}; }
inline Pack operator*(Pack a, Pack b) { return {_mm256_mul_pd(a.x, b.x)}; }
inline Pack Min(Pack a, Pack b) { return {_mm256_min_pd(a.x, b.x)}; }  // a < b ? a : b
inline Pack Max(Pack a, Pack b) { return {_mm256_max_pd(a.x, b.x)}; }  // a > b ? a : b
inline Pack Abs(Pack a) { return {_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.x)}; }
// 0 in the lanes where m >= 0, else q.
inline Pack ZeroWhereNonNegative(Pack m, Pack q) {
  return {_mm256_andnot_pd(_mm256_cmp_pd(m.x, _mm256_setzero_pd(), _CMP_GE_OS), q.x)};
}
// Bit l set where a < b in lane l.
inline int LessMask(Pack a, Pack b) { return _mm256_movemask_pd(_mm256_cmp_pd(a.x, b.x, _CMP_LT_OS)); }
#elif defined(__SSE2__)
constexpr int kLanes = 2;
struct Pack {
  __m128d x;
};
inline Pack Load(const double* p) { return {_mm_loadu_pd(p)}; }
inline void Store(double* p, Pack a) { _mm_storeu_pd(p, a.x); }
inline Pack Splat(double a) { return {_mm_set1_pd(a)}; }
inline Pack operator+(Pack a, Pack b) { return {_mm_add_pd(a.x, b.x)}; }
inline Pack operator-(Pack a, Pack b) { return {_mm_sub_pd(a.x, b.x)}; }
inline Pack operator*(Pack a, Pack b) { return {_mm_mul_pd(a.x, b.x)}; }
inline Pack Min(Pack a, Pack b) { return {_mm_min_pd(a.x, b.x)}; }  // a < b ? a : b
inline Pack Max(Pack a, Pack b) { return {_mm_max_pd(a.x, b.x)}; }  // a > b ? a : b
inline Pack Abs(Pack a) { return {_mm_andnot_pd(_mm_set1_pd(-0.0), a.x)}; }
inline Pack ZeroWhereNonNegative(Pack m, Pack q) { return {_mm_andnot_pd(_mm_cmpge_pd(m.x, _mm_setzero_pd()), q.x)}; }
inline int LessMask(Pack a, Pack b) { return _mm_movemask_pd(_mm_cmplt_pd(a.x, b.x)); }
#else
constexpr int kLanes = 2;
struct Pack {
  double x[kLanes];
};
template <typename Op>
inline Pack Lanewise(Pack a, Pack b, Op op) {
  return {{op(a.x[0], b.x[0]), op(a.x[1], b.x[1])}};
}
inline Pack Load(const double* p) { return {{p[0], p[1]}}; }
inline void Store(double* p, Pack a) { p[0] = a.x[0], p[1] = a.x[1]; }
inline Pack Splat(double a) { return {{a, a}}; }
inline Pack operator+(Pack a, Pack b) {
  return Lanewise(a, b, [](double x, double y) { return x + y; });
}
inline Pack operator-(Pack a, Pack b) {
  return Lanewise(a, b, [](double x, double y) { return x - y; });
}
inline Pack operator*(Pack a, Pack b) {
  return Lanewise(a, b, [](double x, double y) { return x * y; });
}
inline Pack Min(Pack a, Pack b) {
  return Lanewise(a, b, [](double x, double y) { return x < y ? x : y; });
}
inline Pack Max(Pack a, Pack b) {
  return Lanewise(a, b, [](double x, double y) { return x > y ? x : y; });
}
inline Pack Abs(Pack a) { return {{std::abs(a.x[0]), std::abs(a.x[1])}}; }
inline Pack ZeroWhereNonNegative(Pack m, Pack q) {
  return Lanewise(m, q, [](double x, double y) { return x >= 0 ? 0.0 : y; });
}
inline int LessMask(Pack a, Pack b) { return (a.x[0] < b.x[0] ? 1 : 0) | (a.x[1] < b.x[1] ? 2 : 0); }
#endif
// a < b in some lane.
inline bool AnyLess(Pack a, Pack b) { return LessMask(a, b) != 0; }
static_assert(kBlock % kLanes == 0 && 8 % kLanes == 0, "FrameTriangle's 8 functions and a block are whole packs");

// p0, e1 and e2 of the samples of one triangle, each coordinate in every lane.
struct SampleFrame {
  Pack p0[3], e1[3], e2[3];
  SampleFrame(const Eigen::Vector3d& p, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    for (int a = 0; a < 3; ++a) {
      p0[a] = Splat(p[a]);
      e1[a] = Splat(u[a]);
      e2[a] = Splat(v[a]);
    }
  }
};

// Writes c0, cu, cv of g_j .. g_{j+kLanes-1} of c, affine functions of the
// (u, v) of the samples p0 + u·e1 + v·e2, at flat[3j ...]:
// (w·p0 − offset, w·e1, w·e2), one function per lane.
inline void AffineLanes(const FrameTriangle& c, const SampleFrame& x, int j, double* flat) {
  const Pack w0 = Load(&c.w[0][j]), w1 = Load(&c.w[1][j]), w2 = Load(&c.w[2][j]);
  double c0[kLanes], cu[kLanes], cv[kLanes];
  Store(c0, (w0 * x.p0[0] + w1 * x.p0[1] + w2 * x.p0[2]) - Load(&c.offset[j]));
  Store(cu, w0 * x.e1[0] + w1 * x.e1[1] + w2 * x.e1[2]);
  Store(cv, w0 * x.e2[0] + w1 * x.e2[1] + w2 * x.e2[2]);
  for (int l = 0; l < kLanes; ++l) {
    double* g = flat + 3 * (j + l);
    g[0] = c0[l], g[1] = cu[l], g[2] = cv[l];
  }
}

// False only if no point of `other` is within `radius` of `self`, shown by a
// separating direction of `self`: its normal (both ways) or an inward edge
// normal. `self` lies in each one's half-space, so if all of other's corners
// are farther than `radius` beyond it, so is every point of `other`. The
// four functions go in packs, with the offsets precomputed (their rounding,
// ~1e-16 of the coordinates, is far inside the search's slack).
inline bool MayComeWithin(const FrameTriangle& self, const FrameTriangle& other, double radius) {
  if (self.tri.degenerate()) return true;
  Pack px[3][3];
  for (int c = 0; c < 3; ++c) {
    for (int a = 0; a < 3; ++a) px[c][a] = Splat(other.tri.corner(c)[a]);
  }
  const Pack below = Splat(-radius), above = Splat(radius);
  int reject = 0;
  for (int j = 0; j < 4; j += kLanes) {
    const Pack w0 = Load(&self.w[0][j]), w1 = Load(&self.w[1][j]), w2 = Load(&self.w[2][j]);
    const Pack offset = Load(&self.offset[j]);
    Pack lo, hi;
    for (int c = 0; c < 3; ++c) {
      const Pack g = (w0 * px[c][0] + w1 * px[c][1] + w2 * px[c][2]) - offset;
      lo = c == 0 ? g : Min(lo, g);
      hi = c == 0 ? g : Max(hi, g);
    }
    // Every corner more than `radius` behind a function's zero line; for
    // the plane (j = 0) also every corner more than `radius` in front.
    reject |= LessMask(hi, below) << j;
    if (j == 0) reject |= LessMask(above, lo) & 1;
  }
  return reject == 0;
}

// The plane and edge-line functions h, s_0..2 of c (what the bounds need):
// flat[0..11].
inline void PlaneFunctionsOf(const FrameTriangle& c, const SampleFrame& x, double* flat) {
  for (int j = 0; j < 4; j += kLanes) AffineLanes(c, x, j, flat);
}

// The rest, flat[12..23]: t_0..2, then the edge lengths (over g_7, the
// zero padding).
inline void EdgeFunctionsOf(const FrameTriangle& c, const SampleFrame& x, double* flat) {
  for (int j = 4; j < 8; j += kLanes) AffineLanes(c, x, j, flat);
  for (int k = 0; k < 3; ++k) flat[21 + k] = c.len[k];
}

// False when no sample (u[i], v[i]) can come nearer to c than best[i]:
// per sample, h² + max(0, −s_edge)² (the bound of CandidateSet::LowerBounds
// at a point) already reaches best[i]. Lowered by `slack` for rounding.
// `flat`: c's coefficients (kNumCoefficients).
inline bool MayImprove(const double* flat, int edge, const double* u, const double* v, const double* best, Pack slack) {
  const Pack zero = Splat(0.0);
  const int j = 3 + 3 * edge;
  const Pack h0 = Splat(flat[0]), hu = Splat(flat[1]), hv = Splat(flat[2]);
  const Pack s0 = Splat(flat[j]), su = Splat(flat[j + 1]), sv = Splat(flat[j + 2]);
  for (int i = 0; i < kBlock; i += kLanes) {
    const Pack pu = Load(u + i), pv = Load(v + i);
    const Pack h = Max(Abs(h0 + pu * hu + pv * hv) - slack, zero);
    const Pack o = Max(zero - (s0 + pu * su + pv * sv) - slack, zero);
    if (AnyLess(h * h + o * o, Load(best + i))) return true;
  }
  return false;
}

// best[i] = h(sample i)², the squared distance to c's plane: d² when the
// sample projects inside c.
// `f`: c's coefficients (splat where used: a broadcast load).
inline void PlaneDistances(const double* f, const double* u, const double* v, double* best) {
  for (int i = 0; i < kBlock; i += kLanes) {
    const Pack h = Splat(f[0]) + Load(u + i) * Splat(f[1]) + Load(v + i) * Splat(f[2]);
    Store(best + i, h * h);
  }
}

// best[i] = d²(sample i, c) when kSeed, else min(d², best[i]), for the kBlock
// samples (u[i], v[i]): the formula at kNumCoefficients, branch-free.
// `f`: c's coefficients.
template <bool kSeed>
void ExactDistances(const double* f, const double* u, const double* v, double* best) {
  const Pack zero = Splat(0.0);
  for (int i = 0; i < kBlock; i += kLanes) {
    const Pack pu = Load(u + i), pv = Load(v + i);
    auto at = [&](int j) { return Splat(f[3 * j]) + pu * Splat(f[3 * j + 1]) + pv * Splat(f[3 * j + 2]); };
    const Pack h = at(0);
    Pack q = zero, m = zero;
    for (int k = 0; k < 3; ++k) {
      const Pack sk = at(1 + k), tk = at(4 + k);
      // max(0, −t_k, t_k − len_k) as a sum: len_k > 0, so at most one term
      // is positive and the sum is exact.
      const Pack xk = Max(zero - tk, zero) + Max(tk - Splat(f[21 + k]), zero);
      const Pack qk = sk * sk + xk * xk;
      q = k == 0 ? qk : Min(q, qk);
      m = k == 0 ? sk : Min(m, sk);
    }
    const Pack d2 = h * h + ZeroWhereNonNegative(m, q);
    Store(best + i, kSeed ? d2 : Min(d2, Load(best + i)));
  }
}

// Candidates of one triangle: their coefficients (flat, for MayImprove and
// ExactDistances) and, as columns for a vectorised lower-bound pass over all
// candidates of a block, the coefficients of h and of the edge function s_k
// that is most negative at the triangle's centroid (the edge line c lies
// across). Storage is kept between triangles (Clear keeps the capacity).
class CandidateSet {
 public:
  void Clear() { size_ = 0; }
  // Room for the coefficients of one more candidate: the caller fills
  // them, then keeps the candidate with Commit (or leaves it).
  double* Next() {
    if (size_ == capacity_) Grow();
    return flat_.data() + static_cast<size_t>(size_) * kNumCoefficients;
  }
  void Commit() {
    const double* f = flat(size_);
    // Compared at 3x the centroid value (no division; the same order).
    auto s_at_centroid3 = [f](int k) { return 3.0 * f[3 + 3 * k] + (f[4 + 3 * k] + f[5 + 3 * k]); };
    int k = 0;
    for (int j = 1; j < 3; ++j) {
      if (s_at_centroid3(j) < s_at_centroid3(k)) k = j;
    }
    edge_[size_] = k;
    const double* a[2] = {f, f + 3 + 3 * k};  // h, s_k
    for (int j = 0; j < 2; ++j) {
      column(5 * j)[size_] = a[j][0];
      column(5 * j + 1)[size_] = a[j][1];
      column(5 * j + 2)[size_] = a[j][2];
      column(5 * j + 3)[size_] = std::abs(a[j][1]);
      column(5 * j + 4)[size_] = std::abs(a[j][2]);
    }
    ++size_;
  }
  int size() const { return size_; }
  const double* flat(int k) const { return flat_.data() + static_cast<size_t>(k) * kNumCoefficients; }
  int edge(int k) const { return edge_[k]; }

  // lb[k] = a lower bound of d²(sample, candidate k) over the (u, v) box
  // [uc ± wu] x [vc ± wv] (lb has room for size() rounded up to whole
  // packs). Over the box an affine g spans g(centre) ± (|g_u|·wu + |g_v|·wv);
  // h² is at least the smallest |h|², and a point outside edge line k by o
  // is at least o from c in its plane, so
  //   lb = max(0, min |h|)² + max(0, −max s_k)²,
  // each term lowered by `slack` for rounding.
  void LowerBounds(double uc, double vc, double wu, double wv, double slack, double* lb) const {
    // The columns hold capacity_ (a multiple of 8) entries, so the last pack is whole;
    // its lanes past size_ hold stale or zero values and are never read back.
    const double* c[10];
    for (int i = 0; i < 10; ++i) c[i] = column(i);
    const Pack zero = Splat(0.0), pslack = Splat(slack);
    const Pack puc = Splat(uc), pvc = Splat(vc), pwu = Splat(wu), pwv = Splat(wv);
    for (int k = 0; k < size_; k += kLanes) {
      const Pack hc = Load(c[0] + k) + puc * Load(c[1] + k) + pvc * Load(c[2] + k);
      const Pack hlow = Max(Abs(hc) - (Load(c[3] + k) * pwu + Load(c[4] + k) * pwv) - pslack, zero);
      const Pack smax =
          Load(c[5] + k) + puc * Load(c[6] + k) + pvc * Load(c[7] + k) + (Load(c[8] + k) * pwu + Load(c[9] + k) * pwv);
      const Pack o = Max(zero - smax - pslack, zero);
      Store(lb + k, hlow * hlow + o * o);
    }
  }

 private:
  double* column(int i) { return columns_.data() + static_cast<size_t>(i) * capacity_; }
  const double* column(int i) const { return columns_.data() + static_cast<size_t>(i) * capacity_; }
  void Grow() {
    const int capacity = std::max(32, 2 * capacity_);  // a multiple of 8 >= kLanes
    std::vector<double> columns(10 * static_cast<size_t>(capacity), 0.0);
    for (int i = 0; i < 10; ++i) std::copy_n(column(i), size_, &columns[static_cast<size_t>(i) * capacity]);
    columns_.swap(columns);
    capacity_ = capacity;
    flat_.resize(static_cast<size_t>(capacity) * kNumCoefficients);
    edge_.resize(capacity);
  }

  int size_ = 0, capacity_ = 0;
  std::vector<double> flat_;  // kNumCoefficients per candidate
  std::vector<int> edge_;     // the s_k of the quick bound (MayImprove)
  // c0, cu, cv, |cu|, |cv| of h, then of the chosen s_k: 10 columns of capacity_.
  std::vector<double> columns_;
};

// The boxes of a list of triangles of one frame, as columns.
class BoxColumns {
 public:
  void Gather(const std::vector<FrameTriangle>& frame, const std::vector<int32_t>& ids) {
    // Padded to whole packs with empty boxes far away (never listed).
    for (auto& c : col_) c.assign((ids.size() + kLanes - 1) / kLanes * kLanes, 0.0);
    for (size_t i = 0; i < ids.size(); ++i) {
      const FrameTriangle& f = frame[ids[i]];
      for (int k = 0; k < 3; ++k) {
        col_[k][i] = f.lo[k];
        col_[3 + k][i] = f.hi[k];
      }
    }
  }
  // *out = the ids[i] != self whose box is within `radius` of t's box
  // (box-to-box distance), in list order; *d2 is scratch.
  void Near(const FrameTriangle& t, double radius, const std::vector<int32_t>& ids, int self, std::vector<double>* d2,
            std::vector<int32_t>* out) const {
    const int num = static_cast<int>(ids.size());
    d2->resize(col_[0].size());
    double* dist = d2->data();
    const Pack zero = Splat(0.0);
    for (int i = 0; i < num; i += kLanes) {
      Pack sum = zero;
      for (int k = 0; k < 3; ++k) {
        const Pack gap =
            Max(Max(Load(col_[k].data() + i) - Splat(t.hi[k]), Splat(t.lo[k]) - Load(col_[3 + k].data() + i)), zero);
        sum = sum + gap * gap;
      }
      Store(dist + i, sum);
    }
    const double r2 = radius * radius;
    out->clear();
    for (int i = 0; i < num; ++i) {
      if (dist[i] <= r2 && ids[i] != self) out->push_back(ids[i]);
    }
  }

 private:
  std::array<std::vector<double>, 6> col_;  // lo x, y, z, hi x, y, z
};

// The search of shared_topology_search.h, for both directions of a frame
// pair at once: one grid over the union of each triangle's boxes in the two
// frames, one query per triangle whose list serves both directions.
//
// One instance per thread (ForThisThread) keeps its buffers from one call to
// the next: the per-frame arrays are megabytes on real meshes, and fresh
// ones cost a page fault per 4 KiB page on every frame.
class SharedTopologySearch {
 public:
  static SharedTopologySearch& ForThisThread() {
    static thread_local SharedTopologySearch search;
    return search;
  }

  // A to B in *ab, and B to A in *ba unless ba is null.
  void Run(const ConstVertexMap& a, const ConstVertexMap& b, const TriangleMatrix& triangles, double step,
           OneSidedSurfaceDistance* ab, OneSidedSurfaceDistance* ba) {
    step_ = step;
    const int num_tris = static_cast<int>(triangles.rows());
    // Work in a spatial order of the triangles (their neighbours are then
    // near in memory, and consecutive triangles share one grid query); the
    // sums are kept per input triangle and added in input order, so the
    // order changes only the speed.
    SpatialOrder(a, triangles, &centroid_, &keyed_, &order_);
    const std::vector<int32_t>& order = order_;
    TriangleMatrix& tris = tris_;
    tris.resize(num_tris, 3);
    for (int p = 0; p < num_tris; ++p) tris.row(p) = triangles.row(order[p]);
    PrepareFrame(a, tris, &frame_a_);
    PrepareFrame(b, tris, &frame_b_);
    const std::vector<FrameTriangle>& frame_a = frame_a_;
    const std::vector<FrameTriangle>& frame_b = frame_b_;
    grid_.Rebuild(a, b, tris);
    const TriangleGrid& grid = grid_;
    // Slack for rounding (of the samples' functions, of R_t and of the
    // bounds): it only lengthens the candidate lists.
    double extent = 0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      extent = std::max({extent, a.row(i).cwiseAbs().maxCoeff(), b.row(i).cwiseAbs().maxCoeff()});
    }
    slack_ = 1e-12 * extent;
    std::vector<Accumulator>& sums_ab = sums_ab_;
    std::vector<Accumulator>& sums_ba = sums_ba_;
    sums_ab.assign(num_tris, Accumulator{});
    sums_ba.assign(ba != nullptr ? num_tris : 0, Accumulator{});
    std::vector<int32_t>& near = near_;
    // Consecutive triangles (in the spatial order) per grid query.
    constexpr int kCluster = 4;
    Eigen::Vector3d ca[kCluster][3], cb[kCluster][3];
    double r_ab[kCluster], r_ba[kCluster];
    for (int first = 0; first < num_tris; first += kCluster) {
      const int size = std::min(kCluster, num_tris - first);
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
      double reach = 0;
      for (int m = 0; m < size; ++m) {
        const int p = first + m;
        for (int c = 0; c < 3; ++c) {
          ca[m][c] = a.row(tris(p, c)).transpose();
          cb[m][c] = b.row(tris(p, c)).transpose();
          lo = lo.cwiseMin(ca[m][c]).cwiseMin(cb[m][c]);
          hi = hi.cwiseMax(ca[m][c]).cwiseMax(cb[m][c]);
        }
        // R_t of each direction: the distance from a sample to the
        // same-index triangle is convex in (u, v), so at most its largest
        // value at t's corners (at most the largest corner displacement).
        r_ab[m] = CornerRadius(ca[m], frame_b[p]);
        r_ba[m] = ba != nullptr ? CornerRadius(cb[m], frame_a[p]) : 0.0;
        reach = std::max({reach, r_ab[m], r_ba[m]});
      }
      near.clear();
      grid.CollectNearBox(lo, hi, reach, &near);
      boxes_a_.Gather(frame_a, near);
      boxes_b_.Gather(frame_b, near);
      for (int m = 0; m < size; ++m) {
        const int p = first + m;
        boxes_b_.Near(frame_a[p], r_ab[m], near, p, &d2_, &candidates_of_);
        Triangle(p, frame_a[p], ca[m], frame_b, candidates_of_, r_ab[m], &sums_ab[order[p]]);
        if (ba != nullptr) {
          boxes_a_.Near(frame_b[p], r_ba[m], near, p, &d2_, &candidates_of_);
          Triangle(p, frame_b[p], cb[m], frame_a, candidates_of_, r_ba[m], &sums_ba[order[p]]);
        }
      }
    }
    *ab = Accumulator::Total(sums_ab).Result();
    if (ba != nullptr) *ba = Accumulator::Total(sums_ba).Result();
  }

 private:
  // The samples of triangle t (corners `from`) against the triangles `to` of
  // the other frame: t's counterpart and the others listed in `near` (those
  // whose boxes come within `radius` of t's).
  void Triangle(int t, const FrameTriangle& self, const Eigen::Vector3d (&from)[3],
                const std::vector<FrameTriangle>& to, const std::vector<int32_t>& near, double radius,
                Accumulator* acc) {
    const Eigen::Vector3d p0 = from[0], e1 = from[1] - from[0], e2 = from[2] - from[0];
    const double r2 = radius * radius;
    candidates_.Clear();
    degenerate_.clear();
    const SampleFrame x(p0, e1, e2);
    for (int32_t c : near) {
      const FrameTriangle& fc = to[c];
      // t's own separating directions (its normal and edge normals).
      if (!MayComeWithin(self, fc, radius)) {
        continue;
      }
      if (fc.tri.degenerate()) {
        degenerate_.push_back(&fc.tri);
        continue;
      }
      double* f = candidates_.Next();
      PlaneFunctionsOf(fc, x, f);
      // The bound of CandidateSet::LowerBounds over the whole triangle (an
      // affine function's extremes are at the corners (0,0), (1,0), (0,1)):
      // a candidate that stays R_t away cannot beat the same-index triangle.
      auto lowest = [](const double* g) { return std::min({g[0], g[0] + g[1], g[0] + g[2]}); };
      auto highest = [](const double* g) { return std::max({g[0], g[0] + g[1], g[0] + g[2]}); };
      const double hlow = std::max(std::max(lowest(f), -highest(f)) - slack_, 0.0);
      double o = 0;
      for (int k = 0; k < 3; ++k) o = std::max(o, -highest(f + 3 + 3 * k) - slack_);
      if (hlow * hlow + o * o >= r2) continue;
      EdgeFunctionsOf(fc, x, f);
      candidates_.Commit();
    }
    const int num_candidates = candidates_.size();
    lb_.resize(num_candidates + kLanes);

    const FrameTriangle& own = to[t];
    const bool own_exact = !own.tri.degenerate();
    double own_flat[kNumCoefficients] = {};
    if (own_exact) {
      PlaneFunctionsOf(own, x, own_flat);
      EdgeFunctionsOf(own, x, own_flat);
    }
    double u[kBlock], v[kBlock], best[kBlock];
    int count = 0;
    const Pack slack = Splat(slack_);
    auto flush = [&] {
      // A short block is padded with copies of its last sample: they change
      // no box and no maximum, so every pass below runs on kBlock lanes.
      for (int i = count; i < kBlock; ++i) {
        u[i] = u[count - 1];
        v[i] = v[count - 1];
      }
      double umin = u[0], umax = u[0], vmin = v[0], vmax = v[0];
      for (int i = 1; i < kBlock; ++i) {
        umin = std::min(umin, u[i]);
        umax = std::max(umax, u[i]);
        vmin = std::min(vmin, v[i]);
        vmax = std::max(vmax, v[i]);
      }
      if (own_exact) {
        // Where every s_k of the own triangle is >= 0 over the block's box
        // (with the slack, so at every sample too), every sample projects
        // inside it and its distance is |h|: the exact formula's value, bit
        // for bit, without the edge terms. Most blocks are such.
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {
          const double* g = own_flat + 3 * (1 + k);
          const double low = g[0] + std::min(g[1] * umin, g[1] * umax) + std::min(g[2] * vmin, g[2] * vmax);
          inside = low >= slack_;
        }
        if (inside) {
          PlaneDistances(own_flat, u, v, best);
        } else {
          ExactDistances<true>(own_flat, u, v, best);
        }
      } else {
        for (int i = 0; i < kBlock; ++i) best[i] = own.tri.DistanceSquared(p0 + u[i] * e1 + v[i] * e2);
      }
      for (const PreparedTriangle* d : degenerate_) {
        for (int i = 0; i < kBlock; ++i) {
          best[i] = std::min(best[i], d->DistanceSquaredIfBelow(p0 + u[i] * e1 + v[i] * e2, best[i]));
        }
      }
      if (num_candidates > 0) {
        double worst = *std::max_element(best, best + kBlock);
        candidates_.LowerBounds(0.5 * (umin + umax), 0.5 * (vmin + vmax), 0.5 * (umax - umin), 0.5 * (vmax - vmin),
                                slack_, lb_.data());
        // The block's worst distance only falls: a bound that reaches it
        // rules the candidate out for every sample of the block. The masks
        // (bound below the worst at the start of a pack) find the few
        // candidates left; each is checked again against the current worst.
        for (int first = 0; first < num_candidates; first += kLanes) {
          for (int mask = LessMask(Load(lb_.data() + first), Splat(worst)); mask != 0; mask &= mask - 1) {
            const int k = first + __builtin_ctz(static_cast<unsigned>(mask));
            if (k >= num_candidates || lb_[k] >= worst) continue;
            if (!MayImprove(candidates_.flat(k), candidates_.edge(k), u, v, best, slack)) continue;
            ExactDistances<false>(candidates_.flat(k), u, v, best);
            worst = *std::max_element(best, best + kBlock);
          }
        }
      }
      for (int i = 0; i < count; ++i) {
        acc->sum += best[i];
        acc->max2 = std::max(acc->max2, best[i]);
      }
      acc->count += count;
      count = 0;
    };
    ForEachTriangleUvCompact(internal::TriangleSubdivision(e1, e2, step_), [&](double su, double sv) {
      u[count] = su;
      v[count] = sv;
      if (++count == kBlock) flush();
    });
    if (count > 0) flush();
  }

  // Largest distance from the corners `from` to the triangle `own`, padded.
  double CornerRadius(const Eigen::Vector3d (&from)[3], const FrameTriangle& own) const {
    double r2 = 0;
    for (int c = 0; c < 3; ++c) r2 = std::max(r2, own.tri.DistanceSquared(from[c]));
    return std::sqrt(r2) * (1 + 1e-9) + slack_;
  }

  SharedTopologySearch() = default;

  double step_ = 0;
  double slack_ = 0;
  // Buffers kept between calls.
  std::vector<Eigen::Vector3d> centroid_;
  std::vector<std::pair<uint32_t, int32_t>> keyed_;
  std::vector<int32_t> order_, near_;
  TriangleMatrix tris_;
  std::vector<FrameTriangle> frame_a_, frame_b_;
  TriangleGrid grid_;
  std::vector<Accumulator> sums_ab_, sums_ba_;
  BoxColumns boxes_a_, boxes_b_;
  std::vector<double> d2_;
  std::vector<int32_t> candidates_of_;
  CandidateSet candidates_;
  std::vector<const PreparedTriangle*> degenerate_;
  std::vector<double> lb_;
};
