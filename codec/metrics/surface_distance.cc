#include "codec/metrics/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "codec/metrics/shared_topology_search.h"

namespace famc {

double CountSurfaceSamples(const ConstVertexMap& vertices, const TriangleMatrix& triangles, double step) {
  double total = 0;
  for (int t = 0; t < static_cast<int>(triangles.rows()); ++t) {
    const Eigen::Vector3d p0 = vertices.row(triangles(t, 0)).transpose();
    const Eigen::Vector3d e1 = vertices.row(triangles(t, 1)).transpose() - p0;
    const Eigen::Vector3d e2 = vertices.row(triangles(t, 2)).transpose() - p0;
    const double longest = std::sqrt(std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()}));
    const double n = internal::SubdivisionCount(longest, step);
    total += n * n;
  }
  return total;
}

OneSidedSurfaceDistance SampledDistanceToSurface(const ConstVertexMap& from_vertices,
                                                 const TriangleMatrix& from_triangles,
                                                 const ConstVertexMap& to_vertices, const TriangleBvh& to, double step,
                                                 bool same_topology) {
  OneSidedSurfaceDistance out;
  if (same_topology) {
    internal::SharedTopologySurfaceDistance(internal::SurfaceKernel::kAuto, from_vertices, to_vertices, from_triangles,
                                            step, &out, nullptr);
    return out;
  }
  // Consecutive samples are close to each other, so the previous answer is
  // a tight seed for the next search.
  double max2 = 0;
  int last_nearest = -1;
  ForEachSurfaceSample(from_vertices, from_triangles, step, [&](const Eigen::Vector3d& s, int) {
    const TriangleBvh::Nearest nearest = to.Query(s, last_nearest);
    last_nearest = nearest.triangle;
    out.sum_squared += nearest.distance_squared;
    max2 = std::max(max2, nearest.distance_squared);
    ++out.num_samples;
  });
  out.max = std::sqrt(max2);
  return out;
}

StatusOr<SurfaceDistance> ComputeSurfaceDistance(const ConstVertexMap& a_vertices, const TriangleMatrix& a_triangles,
                                                 const ConstVertexMap& b_vertices, const TriangleMatrix& b_triangles,
                                                 double step) {
  return internal::ComputeSurfaceDistanceWith(internal::SurfaceKernel::kAuto, a_vertices, a_triangles, b_vertices,
                                              b_triangles, step);
}

StatusOr<SurfaceDistance> internal::ComputeSurfaceDistanceWith(SurfaceKernel kernel, const ConstVertexMap& a_vertices,
                                                               const TriangleMatrix& a_triangles,
                                                               const ConstVertexMap& b_vertices,
                                                               const TriangleMatrix& b_triangles, double step) {
  if (!SurfaceKernelAvailable(kernel)) {
    return UnimplementedError("surface distance: the AVX2 or AVX-512 kernels are not built for, or not run by, this CPU");
  }
  if (!std::isfinite(step) || step <= 0) {
    return InvalidArgumentError("surface distance: sampling step " + std::to_string(step) + " must be finite and > 0");
  }
  if (a_triangles.rows() == 0 || b_triangles.rows() == 0) {
    return InvalidArgumentError(std::string("surface distance: mesh ") + (a_triangles.rows() == 0 ? "A" : "B") +
                                " has no triangles");
  }
  const double na = CountSurfaceSamples(a_vertices, a_triangles, step);
  const double nb = CountSurfaceSamples(b_vertices, b_triangles, step);
  if (!(na <= kMaxSurfaceSamples) || !(nb <= kMaxSurfaceSamples)) {
    return InvalidArgumentError(
        "surface distance: " + std::to_string(std::max(na, nb)) + " samples on one mesh exceed the limit of " +
        std::to_string(static_cast<int64_t>(kMaxSurfaceSamples)) + " (raise the sampling step)");
  }
  const bool same_topology = a_triangles.rows() == b_triangles.rows() && a_triangles == b_triangles;
  SurfaceDistance out;
  if (same_topology) {
    SharedTopologySurfaceDistance(kernel, a_vertices, b_vertices, a_triangles, step, &out.a_to_b, &out.b_to_a);
  } else {
    const TriangleBvh bvh_a(a_vertices, a_triangles);
    const TriangleBvh bvh_b(b_vertices, b_triangles);
    out.a_to_b = SampledDistanceToSurface(a_vertices, a_triangles, b_vertices, bvh_b, step, false);
    out.b_to_a = SampledDistanceToSurface(b_vertices, b_triangles, a_vertices, bvh_a, step, false);
  }
  out.rms = std::sqrt((out.a_to_b.sum_squared + out.b_to_a.sum_squared) /
                      static_cast<double>(out.a_to_b.num_samples + out.b_to_a.num_samples));
  return out;
}

}  // namespace famc
