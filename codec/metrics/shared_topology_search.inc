// The kernels of the shared-topology search (SharedTopologySearch and what
// it calls), compiled once per instruction set by shared_topology_search.cc,
// each time inside its own namespace: with FAMC_SURFACE_AVX512 defined,
// packs are eight doubles (AVX-512F, in a region compiled for it), with
// FAMC_SURFACE_AVX2 four (AVX2); else two (SSE2, which every x86-64 has;
// plain scalars elsewhere). Every lane does the same IEEE operations in the
// same order whatever the width (no fused multiply-add: FMA is not enabled,
// or contraction is off), so every path gives the same bits; a test checks
// it.
// Needs, from the includer: kBlock, kNumCoefficients, kCu, kCv, kLen
// (the flat layout of a candidate's functions), FrameTriangle, PrepareFrame,
// SpatialOrder, CompactUvCursor, SampleChunk, kTabledSubdivision, NearLists,
// Accumulator. Not a header: no include guard.
//
// (Written with intrinsics because GCC does not if-convert these min/max
// chains under its default -ftrapping-math.)
#if defined(FAMC_SURFACE_AVX512)
constexpr int kLanes = 8;
struct Pack {
  __m512d x;
};
inline Pack Load(const double* p) { return {_mm512_loadu_pd(p)}; }
inline void Store(double* p, Pack a) { _mm512_storeu_pd(p, a.x); }
inline Pack Splat(double a) { return {_mm512_set1_pd(a)}; }
inline Pack operator+(Pack a, Pack b) { return {_mm512_add_pd(a.x, b.x)}; }
inline Pack operator-(Pack a, Pack b) { return {_mm512_sub_pd(a.x, b.x)}; }
inline Pack operator*(Pack a, Pack b) { return {_mm512_mul_pd(a.x, b.x)}; }
inline Pack Min(Pack a, Pack b) { return {_mm512_min_pd(a.x, b.x)}; }  // a < b ? a : b
inline Pack Max(Pack a, Pack b) { return {_mm512_max_pd(a.x, b.x)}; }  // a > b ? a : b
inline Pack Abs(Pack a) { return {_mm512_abs_pd(a.x)}; }
// 0 in the lanes where m >= 0, else q.
inline Pack ZeroWhereNonNegative(Pack m, Pack q) {
  return {_mm512_maskz_mov_pd(static_cast<__mmask8>(~_mm512_cmp_pd_mask(m.x, _mm512_setzero_pd(), _CMP_GE_OS)), q.x)};
}
// Bit l set where a < b in lane l.
inline int LessMask(Pack a, Pack b) { return _mm512_cmp_pd_mask(a.x, b.x, _CMP_LT_OS); }
#elif defined(FAMC_SURFACE_AVX2)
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
// (u, v) of the samples p0 + u·e1 + v·e2, to their places in flat:
// (w·p0 − offset, w·e1, w·e2), one function per lane.
inline void AffineLanes(const FrameTriangle& c, const SampleFrame& x, int j, double* flat) {
  const Pack w0 = Load(&c.w[0][j]), w1 = Load(&c.w[1][j]), w2 = Load(&c.w[2][j]);
  Store(flat + j, (w0 * x.p0[0] + w1 * x.p0[1] + w2 * x.p0[2]) - Load(&c.offset[j]));
  Store(flat + kCu + j, w0 * x.e1[0] + w1 * x.e1[1] + w2 * x.e1[2]);
  Store(flat + kCv + j, w0 * x.e2[0] + w1 * x.e2[1] + w2 * x.e2[2]);
}

// How candidate c lies against the own triangle's edges (all in one frame):
// edge k is separating when the edge plane of edge k (through edge k, along
// own's normal) has all of c's corners on its outer side, to within
// `slack`; then so has every point of c (it is convex). [lo, hi] is the
// range of c's corners along edge k's direction (t_k). A point x whose
// signed distance to that edge plane is s_k(x) (inside > 0) and whose
// position along the edge is t_k(x) is then, since the plane's normal and
// the edge are orthogonal, at least sqrt(max(0, s_k(x) − slack)² + gap²)
// from c, gap = the distance from t_k(x) to [lo, hi]. The edge
// neighbours of a triangle are separated so (by their shared edge), and so
// are most triangles around its corners.
struct Separation {
  int edge = -1;  // the first separating edge, -1 if none
  double lo = 0, hi = 0;
};
inline Separation SeparatingEdge(const FrameTriangle& own, const FrameTriangle& c, double slack) {
  Pack px[3][3];
  for (int v = 0; v < 3; ++v) {
    for (int a = 0; a < 3; ++a) px[v][a] = Splat(c.tri.corner(v)[a]);
  }
  const Pack limit = Splat(slack);
  int beyond = 0;  // bit j: some corner is inside function j's zero by more than the slack
  for (int j = 0; j < 4; j += kLanes) {
    const Pack w0 = Load(&own.w[0][j]), w1 = Load(&own.w[1][j]), w2 = Load(&own.w[2][j]);
    const Pack offset = Load(&own.offset[j]);
    Pack high;
    for (int v = 0; v < 3; ++v) {
      const Pack g = (w0 * px[v][0] + w1 * px[v][1] + w2 * px[v][2]) - offset;
      high = v == 0 ? g : Max(high, g);
    }
    beyond |= LessMask(limit, high) << j;
  }
  Separation out;
  // Functions 1-3: the edge planes (bit 3 stands for "none": no branch on
  // it, the range along edge 0 is computed and not used).
  const int first = __builtin_ctz(static_cast<unsigned>((~(beyond >> 1) & 7) | 8));
  out.edge = first < 3 ? first : -1;
  const int j = 4 + (first & 3 & -static_cast<int>(first < 3));  // along the edge
  for (int v = 0; v < 3; ++v) {
    const Eigen::Vector3d& p = c.tri.corner(v);
    const double t = (own.w[0][j] * p[0] + own.w[1][j] * p[1] + own.w[2][j] * p[2]) - own.offset[j];
    out.lo = v == 0 ? t : std::min(out.lo, t);
    out.hi = v == 0 ? t : std::max(out.hi, t);
  }
  return out;
}

// The plane and edge-line functions h, s_0..2 of c (what the bounds need);
// with packs of 8, all 8 functions at once.
inline void PlaneFunctionsOf(const FrameTriangle& c, const SampleFrame& x, double* flat) {
  for (int j = 0; j < 4; j += kLanes) AffineLanes(c, x, j, flat);
}

// The rest: t_0..2 (unless PlaneFunctionsOf wrote them), then the edge
// lengths.
inline void EdgeFunctionsOf(const FrameTriangle& c, const SampleFrame& x, double* flat) {
  if constexpr (kLanes < 8) {
    for (int j = 4; j < 8; j += kLanes) AffineLanes(c, x, j, flat);
  }
  for (int k = 0; k < 3; ++k) flat[kLen + k] = c.len[k];
}

// False when no sample (u[i], v[i]) can come nearer to c than best[i]:
// per sample, h² + max(0, −s_edge)² (the bound of BlockBounds
// at a point) already reaches best[i]. Lowered by `slack` for rounding.
// `flat`: c's coefficients (kNumCoefficients).
inline bool MayImprove(const double* flat, int edge, const double* u, const double* v, const double* best, Pack slack) {
  const Pack zero = Splat(0.0);
  const int j = 1 + edge;
  const Pack h0 = Splat(flat[0]), hu = Splat(flat[kCu]), hv = Splat(flat[kCv]);
  const Pack s0 = Splat(flat[j]), su = Splat(flat[kCu + j]), sv = Splat(flat[kCv + j]);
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
    const Pack h = Splat(f[0]) + Load(u + i) * Splat(f[kCu]) + Load(v + i) * Splat(f[kCv]);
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
    auto at = [&](int j) { return Splat(f[j]) + pu * Splat(f[kCu + j]) + pv * Splat(f[kCv + j]); };
    const Pack h = at(0);
    Pack q = zero, m = zero;
    for (int k = 0; k < 3; ++k) {
      const Pack sk = at(1 + k), tk = at(4 + k);
      // max(0, −t_k, t_k − len_k) as a sum: len_k > 0, so at most one term
      // is positive and the sum is exact.
      const Pack xk = Max(zero - tk, zero) + Max(tk - Splat(f[kLen + k]), zero);
      const Pack qk = sk * sk + xk * xk;
      q = k == 0 ? qk : Min(q, qk);
      m = k == 0 ? sk : Min(m, sk);
    }
    const Pack d2 = h * h + ZeroWhereNonNegative(m, q);
    Store(best + i, kSeed ? d2 : Min(d2, Load(best + i)));
  }
}

// Candidates of one triangle: the triangle, the own triangle's edges that
// separate it (SeparatingEdge), its coefficients (flat, for BlockBounds,
// MayImprove and ExactDistances: the plane functions are computed the
// first time a run may need the candidate, the edge functions the first
// time a run needs its exact distance) and the edge of MayImprove's quick
// bound (the edge line c lies across as seen from t's centroid). Storage
// is kept between triangles (Clear keeps the capacity).
class CandidateSet {
 public:
  enum State : uint8_t { kNew, kPlanes, kExact, kRejected };
  void Clear() { size_ = 0; }
  void Add(const FrameTriangle* c, const Separation& separation) {
    if (size_ == static_cast<int>(tri_.size())) {
      range_.resize(range_.size() + 32);
      flat_.resize(flat_.size() + 32 * kNumCoefficients);
      edge_.resize(edge_.size() + 32);
      tri_.resize(tri_.size() + 32);
      separating_.resize(separating_.size() + 32);
      state_.resize(state_.size() + 32);
    }
    tri_[size_] = c;
    separating_[size_] = static_cast<int8_t>(separation.edge);
    range_[size_] = {separation.lo, separation.hi};
    state_[size_] = kNew;
    ++size_;
  }
  // Picks MayImprove's edge, once the plane functions are in flat(k).
  void SetEdge(int k) {
    const double* f = flat(k);
    // Compared at 3x the centroid value (no division; the same order).
    auto s_at_centroid3 = [f](int j) { return 3.0 * f[1 + j] + (f[kCu + 1 + j] + f[kCv + 1 + j]); };
    int e = 0;
    for (int j = 1; j < 3; ++j) {
      if (s_at_centroid3(j) < s_at_centroid3(e)) e = j;
    }
    edge_[k] = e;
  }
  int size() const { return size_; }
  double* flat(int k) { return flat_.data() + static_cast<size_t>(k) * kNumCoefficients; }
  int edge(int k) const { return edge_[k]; }
  const FrameTriangle& triangle(int k) const { return *tri_[k]; }
  // The separating edge, or -1.
  int separating(int k) const { return separating_[k]; }
  // c's range along it.
  const std::array<double, 2>& range(int k) const { return range_[k]; }
  State& state(int k) { return state_[k]; }

 private:
  int size_ = 0;
  std::vector<double> flat_;  // kNumCoefficients per candidate
  std::vector<int> edge_;
  std::vector<const FrameTriangle*> tri_;
  std::vector<int8_t> separating_;
  std::vector<std::array<double, 2>> range_;
  std::vector<State> state_;
};

// For the samples of a chunk and an own edge k (functions j_s = 1 + k: s_k
// and j_t = 4 + k: t_k of the own triangle's flat): q[i] = max(0, s_k −
// 2·slack)² (one slack for c's corners, one for rounding) and t[i] = t_k at
// sample i, and the runs with a sample where q[i] < best[i] (the others
// cannot be nearer to anything beyond the edge plane).
inline uint64_t BeyondEdge(const double* f, int j_s, int j_t, const SampleChunk& chunk, const double* best,
                           Pack slack2, double* q, double* t) {
  const Pack zero = Splat(0.0);
  const Pack s0 = Splat(f[j_s]), su = Splat(f[kCu + j_s]), sv = Splat(f[kCv + j_s]);
  const Pack t0 = Splat(f[j_t]), tu = Splat(f[kCu + j_t]), tv = Splat(f[kCv + j_t]);
  uint64_t open = 0;
  for (int b = 0; b < chunk.num_blocks; ++b) {
    int mask = 0;
    for (int i = b * kBlock; i < (b + 1) * kBlock; i += kLanes) {
      const Pack u = Load(chunk.u + i), v = Load(chunk.v + i);
      const Pack o = Max(s0 + u * su + v * sv - slack2, zero);
      const Pack oo = o * o;
      Store(q + i, oo);
      Store(t + i, t0 + u * tu + v * tv);
      mask |= LessMask(oo, Load(best + i));
    }
    if (mask != 0) open |= uint64_t{1} << b;
  }
  return open;
}

// True when some sample of run b may be nearer to a candidate separated by
// an edge than best (the bound of Separation), with q and t of BeyondEdge
// for that edge and the candidate's range [lo, hi] along it.
inline bool MayImproveBeyond(const double* q, const double* t, const double* best, double lo, double hi,
                             Pack slack2) {
  const Pack zero = Splat(0.0), plo = Splat(lo) - slack2, phi = Splat(hi) + slack2;
  for (int i = 0; i < kBlock; i += kLanes) {
    const Pack pt = Load(t + i);
    const Pack gap = Max(Max(plo - pt, pt - phi), zero);
    if (AnyLess(Load(q + i) + gap * gap, Load(best + i))) return true;
  }
  return false;
}

// lb[b] = a lower bound of d²(sample, c) over the (u, v) box of run b
// (centre uc, vc, half-widths wu, wv), for the runs [0, num_blocks) rounded
// up to whole packs. Over the box an affine g spans g(centre) ± (|g_u|·wu +
// |g_v|·wv); h² is at least the smallest |h|², and a point outside edge line
// k by o is at least o from c in its plane, so
//   lb = max(0, min |h|)² + max(0, −max s_k)²,
// each term lowered by `slack` for rounding. `f`: c's plane functions; k:
// the edge (MayImprove's).
inline void BlockBounds(const double* f, int edge, const SampleChunk& chunk, Pack slack, double* lb) {
  const Pack zero = Splat(0.0);
  const int j = 1 + edge;
  const Pack h0 = Splat(f[0]), hu = Splat(f[kCu]), hv = Splat(f[kCv]), ahu = Splat(std::abs(f[kCu])),
             ahv = Splat(std::abs(f[kCv]));
  const Pack s0 = Splat(f[j]), su = Splat(f[kCu + j]), sv = Splat(f[kCv + j]), asu = Splat(std::abs(f[kCu + j])),
             asv = Splat(std::abs(f[kCv + j]));
  for (int b = 0; b < chunk.num_blocks; b += kLanes) {
    const Pack uc = Load(chunk.uc + b), vc = Load(chunk.vc + b), wu = Load(chunk.wu + b), wv = Load(chunk.wv + b);
    const Pack hlow = Max(Abs(h0 + uc * hu + vc * hv) - (ahu * wu + ahv * wv) - slack, zero);
    const Pack smax = s0 + uc * su + vc * sv + (asu * wu + asv * wv);
    const Pack o = Max(zero - smax - slack, zero);
    Store(lb + b, hlow * hlow + o * o);
  }
}

inline double MaxOf(const double* x) { return *std::max_element(x, x + kBlock); }

// The search of shared_topology_search.h, for both directions of a frame
// pair at once: one pass of NearLists gives every triangle's candidates in
// both directions.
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
    // Work in a spatial order of the triangles (neighbours are then near in
    // memory); the sums are kept per input triangle and added in input
    // order, so the order changes only the speed.
    SpatialOrder(a, triangles, &centroid_, &keyed_, &order_);
    const std::vector<int32_t>& order = order_;
    TriangleMatrix& tris = tris_;
    tris.resize(num_tris, 3);
    for (int p = 0; p < num_tris; ++p) tris.row(p) = triangles.row(order[p]);
    PrepareFrame(a, tris, &frame_a_);
    PrepareFrame(b, tris, &frame_b_);
    const std::vector<FrameTriangle>& frame_a = frame_a_;
    const std::vector<FrameTriangle>& frame_b = frame_b_;
    // Slack for rounding (of the samples' functions, of R_t and of the
    // bounds): it only lengthens the candidate lists.
    double extent = 0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      extent = std::max({extent, a.row(i).cwiseAbs().maxCoeff(), b.row(i).cwiseAbs().maxCoeff()});
    }
    slack_ = 1e-12 * extent;
    // R_t of each direction: the distance from a sample to the same-index
    // triangle is convex in (u, v), so at most its largest value at t's
    // corners (at most the largest corner displacement).
    r_ab_.resize(num_tris);
    r_ba_.assign(ba != nullptr ? num_tris : 0, 0.0);
    for (int p = 0; p < num_tris; ++p) {
      r_ab_[p] = CornerRadius(frame_a[p], frame_b[p]);
      if (ba != nullptr) r_ba_[p] = CornerRadius(frame_b[p], frame_a[p]);
    }
    near_.Build(frame_a, frame_b, r_ab_, ba != nullptr ? &r_ba_ : nullptr);
    std::vector<Accumulator>& sums_ab = sums_ab_;
    std::vector<Accumulator>& sums_ba = sums_ba_;
    sums_ab.assign(num_tris, Accumulator{});
    sums_ba.assign(ba != nullptr ? num_tris : 0, Accumulator{});
    for (int p = 0; p < num_tris; ++p) {
      Triangle(p, frame_a[p], frame_b, near_.ab(p), r_ab_[p], &sums_ab[order[p]]);
      if (ba != nullptr) Triangle(p, frame_b[p], frame_a, near_.ba(p), r_ba_[p], &sums_ba[order[p]]);
    }
    *ab = Accumulator::Total(sums_ab).Result();
    if (ba != nullptr) *ba = Accumulator::Total(sums_ba).Result();
  }

 private:
  // The samples of triangle t (`self`) against the triangles `to` of the
  // other frame: t's counterpart and the others listed in `near` (those
  // whose boxes come within `radius` of t's).
  void Triangle(int t, const FrameTriangle& self, const std::vector<FrameTriangle>& to, NearLists::List near,
                double radius, Accumulator* acc) {
    const Eigen::Vector3d p0 = self.tri.corner(0), e1 = self.tri.corner(1) - p0, e2 = self.tri.corner(2) - p0;
    const double r2 = radius * radius;
    candidates_.Clear();
    degenerate_.clear();
    const SampleFrame x(p0, e1, e2);
    own_ = &to[t];
    own_exact_ = !own_->tri.degenerate();
    for (int i = 0; i < near.size; ++i) {
      const FrameTriangle& fc = to[near.first[i]];
      if (fc.tri.degenerate()) {
        degenerate_.push_back(&fc.tri);
        continue;
      }
      candidates_.Add(&fc, own_exact_ ? SeparatingEdge(*own_, fc, slack_) : Separation{});
    }
    radius2_ = r2;
    x_ = &x;
    if (own_exact_) {
      PlaneFunctionsOf(*own_, x, own_flat_);
      EdgeFunctionsOf(*own_, x, own_flat_);
    }
    const int n = internal::TriangleSubdivision(e1, e2, step_);
    if (n <= kTabledSubdivision) {
      if (tables_.empty()) tables_.resize(kTabledSubdivision + 1);
      std::unique_ptr<SampleChunk>& table = tables_[n];
      if (table == nullptr) {
        table = std::make_unique<SampleChunk>();
        CompactUvCursor cursor(n);
        table->Fill(&cursor);
      }
      Chunk(*table, p0, e1, e2, acc);
      return;
    }
    if (scratch_ == nullptr) scratch_ = std::make_unique<SampleChunk>();
    CompactUvCursor cursor(n);
    while (scratch_->Fill(&cursor)) Chunk(*scratch_, p0, e1, e2, acc);
  }

  // The samples of one chunk: the own triangle's distances first, then each
  // candidate against the runs whose bound stays below their largest
  // distance so far.
  void Chunk(const SampleChunk& chunk, const Eigen::Vector3d& p0, const Eigen::Vector3d& e1,
             const Eigen::Vector3d& e2, Accumulator* acc) {
    const int num_blocks = chunk.num_blocks;
    double* best = best_;
    for (int b = 0; b < num_blocks; ++b) {
      const double *u = chunk.u + b * kBlock, *v = chunk.v + b * kBlock;
      double* d = best + b * kBlock;
      if (own_exact_) {
        // Where every s_k of the own triangle is >= 0 over the run's box
        // (with the slack, so at every sample too), every sample projects
        // inside it and its distance is |h|: the exact formula's value, bit
        // for bit, without the edge terms. Most runs are such.
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {
          const double *g = own_flat_ + 1 + k, gu = g[kCu], gv = g[kCv];
          const double low = g[0] + std::min(gu * chunk.umin[b], gu * chunk.umax[b]) +
                             std::min(gv * chunk.vmin[b], gv * chunk.vmax[b]);
          inside = low >= slack_;
        }
        if (inside) {
          PlaneDistances(own_flat_, u, v, d);
        } else {
          ExactDistances<true>(own_flat_, u, v, d);
        }
      } else {
        for (int i = 0; i < kBlock; ++i) d[i] = own_->tri.DistanceSquared(p0 + u[i] * e1 + v[i] * e2);
      }
      for (const PreparedTriangle* dt : degenerate_) {
        for (int i = 0; i < kBlock; ++i) {
          d[i] = std::min(d[i], dt->DistanceSquaredIfBelow(p0 + u[i] * e1 + v[i] * e2, d[i]));
        }
      }
      worst_[b] = MaxOf(d);
    }
    // Padding runs never pass (every bound is >= 0).
    for (int b = num_blocks; b < (num_blocks + kLanes - 1) / kLanes * kLanes; ++b) worst_[b] = -1.0;
    const Pack slack = Splat(slack_);
    // For the separated candidates, per own edge e: the runs that may be
    // nearer to what lies beyond it and BeyondEdge's per-sample data;
    // computed on first use.
    bool beyond_computed = false;
    const Pack slack2 = Splat(2 * slack_);
    for (int k = 0; k < candidates_.size(); ++k) {
      CandidateSet::State& state = candidates_.state(k);
      if (state == CandidateSet::kRejected) continue;
      const int edge = candidates_.separating(k);
      uint64_t runs = ~uint64_t{0};
      if (edge >= 0) {
        if (!beyond_computed) {
          for (int e = 0; e < 3; ++e) {
            open_[e] = BeyondEdge(own_flat_, 1 + e, 4 + e, chunk, best, slack2,
                                  beyond_q_[e], beyond_t_[e]);
          }
          beyond_computed = true;
        }
        uint64_t near = 0;
        for (uint64_t open = open_[edge]; open != 0; open &= open - 1) {
          const int b = __builtin_ctzll(open);
          const int at = b * kBlock;
          if (MayImproveBeyond(beyond_q_[edge] + at, beyond_t_[edge] + at, best + at, candidates_.range(k)[0],
                               candidates_.range(k)[1], slack2)) {
            near |= uint64_t{1} << b;
          }
        }
        if (near == 0) continue;
        runs = near;
      }
      if (state == CandidateSet::kNew && !Planes(k, edge < 0)) continue;
      double* f = candidates_.flat(k);
      if (edge < 0) {
        // A run's largest distance only falls, and each run meets each
        // candidate once: a bound that reaches it rules the candidate out
        // for every sample of the run.
        BlockBounds(f, candidates_.edge(k), chunk, slack, lb_);
        uint64_t below = 0;
        for (int first = 0; first < num_blocks; first += kLanes) {
          below |= static_cast<uint64_t>(LessMask(Load(lb_ + first), Load(worst_ + first))) << first;
        }
        runs = below;
      }
      for (; runs != 0; runs &= runs - 1) {
        const int b = __builtin_ctzll(runs);
        const double *u = chunk.u + b * kBlock, *v = chunk.v + b * kBlock;
        double* d = best + b * kBlock;
        if (!MayImprove(f, candidates_.edge(k), u, v, d, slack)) continue;
        if (state == CandidateSet::kPlanes) {
          EdgeFunctionsOf(candidates_.triangle(k), *x_, f);
          state = CandidateSet::kExact;
        }
        ExactDistances<false>(f, u, v, d);
        worst_[b] = MaxOf(d);
      }
    }
    for (int i = 0; i < chunk.num_samples; ++i) {
      acc->sum += best[i];
      acc->max2 = std::max(acc->max2, best[i]);
    }
    acc->count += chunk.num_samples;
  }

  // Candidate k's plane functions, and unless !bound the bound of
  // BlockBounds over the whole triangle (an affine function's extremes are at the corners (0,0),
  // (1,0), (0,1)): false (and rejected for good) when it stays R_t away, so
  // that it cannot beat the same-index triangle anywhere.
  bool Planes(int k, bool bound) {
    double* f = candidates_.flat(k);
    PlaneFunctionsOf(candidates_.triangle(k), *x_, f);
    if (!bound) {
      candidates_.SetEdge(k);
      candidates_.state(k) = CandidateSet::kPlanes;
      return true;
    }
    auto lowest = [f](int j) { return std::min({f[j], f[j] + f[kCu + j], f[j] + f[kCv + j]}); };
    auto highest = [f](int j) { return std::max({f[j], f[j] + f[kCu + j], f[j] + f[kCv + j]}); };
    const double hlow = std::max(std::max(lowest(0), -highest(0)) - slack_, 0.0);
    double o = 0;
    for (int j = 1; j < 4; ++j) o = std::max(o, -highest(j) - slack_);
    if (hlow * hlow + o * o >= radius2_) {
      candidates_.state(k) = CandidateSet::kRejected;
      return false;
    }
    candidates_.SetEdge(k);
    candidates_.state(k) = CandidateSet::kPlanes;
    return true;
  }

  // Largest distance from the corners of `from` to the triangle `own`,
  // padded: the closed form at (u, v) = (0, 0), (1, 0), (0, 1).
  double CornerRadius(const FrameTriangle& from, const FrameTriangle& own) const {
    double r2 = 0;
    if (own.tri.degenerate()) {
      for (int c = 0; c < 3; ++c) r2 = std::max(r2, own.tri.DistanceSquared(from.tri.corner(c)));
    } else {
      const Eigen::Vector3d& p0 = from.tri.corner(0);
      const SampleFrame x(p0, from.tri.corner(1) - p0, from.tri.corner(2) - p0);
      double f[kNumCoefficients];
      PlaneFunctionsOf(own, x, f);
      EdgeFunctionsOf(own, x, f);
      static constexpr double u[kBlock] = {0, 1, 0, 0, 0, 0, 0, 0}, v[kBlock] = {0, 0, 1, 0, 0, 0, 0, 0};
      double d[kBlock];
      ExactDistances<true>(f, u, v, d);
      r2 = std::max({d[0], d[1], d[2]});
    }
    return std::sqrt(r2) * (1 + 1e-9) + slack_;
  }

  SharedTopologySearch() = default;

  double step_ = 0;
  double slack_ = 0;
  // Buffers kept between calls.
  std::vector<Eigen::Vector3d> centroid_;
  std::vector<std::pair<uint32_t, int32_t>> keyed_;
  std::vector<int32_t> order_;
  TriangleMatrix tris_;
  std::vector<FrameTriangle> frame_a_, frame_b_;
  std::vector<double> r_ab_, r_ba_;
  NearLists near_;
  std::vector<Accumulator> sums_ab_, sums_ba_;
  CandidateSet candidates_;
  std::vector<const PreparedTriangle*> degenerate_;
  // The triangle being searched: its counterpart in the other frame.
  const FrameTriangle* own_ = nullptr;
  bool own_exact_ = false;
  double own_flat_[kNumCoefficients] = {};
  // Sample tables by subdivision n (filled on first use), a chunk for
  // larger triangles, and per-chunk scratch.
  std::vector<std::unique_ptr<SampleChunk>> tables_;
  std::unique_ptr<SampleChunk> scratch_;
  double best_[kChunkBlocks * kBlock];
  double worst_[kChunkBlocks], lb_[kChunkBlocks];
  uint64_t open_[3] = {};
  double beyond_q_[3][kChunkBlocks * kBlock], beyond_t_[3][kChunkBlocks * kBlock];
  double radius2_ = 0;              // R_t² of the triangle being searched
  const SampleFrame* x_ = nullptr;  // its samples' frame
};
