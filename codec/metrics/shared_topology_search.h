// The surface distance between two frames of one topology (the same
// triangle list), the path ComputeSurfaceDistance and SampledDistanceToSurface
// take for a decoded animation against its original. Internal to the metric
// (surface_distance.h), whose definitions it computes.
//
// For a sample s of triangle t, the exact distance d_t(s) to the other
// frame's triangle t is the seed. It is convex in s's barycentric
// coordinates, so it is at most R_t = the largest distance from t's corners
// to that triangle. Only triangles whose boxes come within R_t of t's box
// can hold a nearer point: one pass over a tree of the triangles (in a
// spatial order) lists them for every triangle and both directions. For
// each candidate c the signed distance to c's plane, the signed distances to
// its edge lines and the positions along its edges are affine in (u, v):
// the exact distance follows from them in closed form, 2, 4 or 8 doubles at
// a time (SurfaceKernel), and so do lower bounds. Samples go in runs of 8,
// taken in a compact order (row by row, upward and downward samples of a
// row interleaved, rows back and forth, so a run covers a small (u, v) box).
// Most candidates (a triangle's edge neighbours and most of those around
// its corners) lie beyond the plane through one of the own triangle's edges
// along its normal: such a candidate is at least as far as that plane and
// as its extent along the edge, which are affine in (u, v) too, so it is
// looked at only for the runs with a sample near that edge and its extent
// and never gets its own functions otherwise. The others are skipped
// whole when their bound over the triangle reaches R_t. Then a run skips c
// when the bound over the run's box reaches the run's largest distance, or
// when every sample's own bound reaches its distance. Rounding is covered by
// a slack of 1e-12 x the largest coordinate magnitude (it only keeps more
// candidates), so the result is the brute-force minimum up to rounding.
//
// The kernels are compiled once per instruction set (SSE2 baseline, AVX2
// and AVX-512F target regions, shared_topology_search.inc) and chosen at run
// time; every one gives the same bits.
#pragma once

#include "codec/mesh/animation.h"
#include "codec/metrics/surface_distance.h"

namespace famc::internal {

// Samples of frame `a` against the surface of frame `b` in *ab and, unless
// ba is null, samples of `b` against `a` in *ba; both frames V x 3 over
// `triangles`. Sums are formed per triangle, then added in input triangle
// order (the search itself works in a spatial order): the result does not
// depend on threads. Preconditions: SurfaceKernelAvailable(kernel) (kAuto
// takes AVX2 when the CPU has it), step > 0 and finite, finite coordinates.
// Thread-safe: each thread keeps its own buffers from one call to the next.
void SharedTopologySurfaceDistance(SurfaceKernel kernel, const ConstVertexMap& a, const ConstVertexMap& b,
                                   const TriangleMatrix& triangles, double step, OneSidedSurfaceDistance* ab,
                                   OneSidedSurfaceDistance* ba);

}  // namespace famc::internal
