#include "codec/metrics/distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "codec/metrics/surface_distance.h"

namespace famc {

namespace {

double KgPercent(double numerator, double denominator) {
  if (denominator > 0) return 100.0 * numerator / denominator;
  return numerator == 0 ? 0.0 : std::numeric_limits<double>::infinity();
}

// Σ in index order: the fixed combination order of per-frame partials.
double OrderedSum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

}  // namespace

Status DistortionOptions::Validate() const {
  if (!(surface_step_fraction >= 1e-4 && surface_step_fraction <= 1.0)) {
    return InvalidArgumentError("distortion options: surface_step_fraction = " + std::to_string(surface_step_fraction) +
                                " must be in [1e-4, 1] (fraction of frame 0's bbox diagonal)");
  }
  return Status::Ok();
}

StatusOr<Distortion> ComputeDistortion(const Animation& original, const Animation& decoded,
                                       const DistortionOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  if (original.num_frames() != decoded.num_frames() || original.num_vertices() != decoded.num_vertices()) {
    return InvalidArgumentError("distortion: original has " + std::to_string(original.num_frames()) + " frames x " +
                                std::to_string(original.num_vertices()) + " vertices, decoded has " +
                                std::to_string(decoded.num_frames()) + " frames x " +
                                std::to_string(decoded.num_vertices()) + " vertices");
  }
  RETURN_IF_ERROR(original.Validate("original"));
  RETURN_IF_ERROR(decoded.Validate("decoded"));
  if (options.surface && !original.has_triangles()) {
    return InvalidArgumentError(
        "distortion: da_surface needs triangles but the original animation has none "
        "(give a mesh, or turn the surface metric off)");
  }

  const int num_frames = original.num_frames();
  const int num_vertices = original.num_vertices();
  Distortion out;
  out.diag0 = original.Diagonal0();
  if (!(out.diag0 > 0)) {
    return InvalidArgumentError(
        "distortion: frame 0 of the original has a zero bounding-box diagonal; relative "
        "figures are undefined");
  }

  // Temporal mean of every vertex (kg_vertex_mean). Column sums run over the
  // frames in order, independently of threading.
  const Eigen::RowVectorXd vertex_mean = original.positions().colwise().mean();

  std::vector<double> sq_err(num_frames), max2(num_frames), den_centroid(num_frames), den_vertex(num_frames);
#pragma omp parallel for schedule(static)
  for (int f = 0; f < num_frames; ++f) {
    const auto a = original.frame(f);
    const auto b = decoded.frame(f);
    const Eigen::RowVector3d centroid = a.colwise().mean();
    double e = 0, m = 0, dc = 0, dv = 0;
    for (int v = 0; v < num_vertices; ++v) {
      const double d2 = (a.row(v) - b.row(v)).squaredNorm();
      e += d2;
      m = std::max(m, d2);
      dc += (a.row(v) - centroid).squaredNorm();
      dv += (a.row(v) - vertex_mean.segment<3>(3 * v)).squaredNorm();
    }
    sq_err[f] = e;
    max2[f] = m;
    den_centroid[f] = dc;
    den_vertex[f] = dv;
  }

  const double total_sq = OrderedSum(sq_err);
  out.kg_denominator = std::sqrt(OrderedSum(den_centroid));
  out.kg_vertex_mean_denominator = std::sqrt(OrderedSum(den_vertex));
  out.kg = KgPercent(std::sqrt(total_sq), out.kg_denominator);
  out.kg_vertex_mean = KgPercent(std::sqrt(total_sq), out.kg_vertex_mean_denominator);
  out.rmse = std::sqrt(total_sq / (static_cast<double>(num_vertices) * num_frames));
  out.rmse_rel = out.rmse / out.diag0;
  out.max_err = std::sqrt(*std::max_element(max2.begin(), max2.end()));
  out.per_frame_rmse.resize(num_frames);
  for (int f = 0; f < num_frames; ++f) out.per_frame_rmse[f] = std::sqrt(sq_err[f] / num_vertices);
  out.da_vertex = OrderedSum(out.per_frame_rmse) / num_frames / out.diag0;

  if (!options.surface) {
    out.da_surface = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  const double step = options.surface_step_fraction * out.diag0;
  const TriangleMatrix& tris_a = original.triangles();
  const TriangleMatrix& tris_b = decoded.has_triangles() ? decoded.triangles() : tris_a;
  // Errors cannot leave an OpenMP loop: each frame records its own status
  // and the first failing frame (in frame order) is reported.
  std::vector<Status> status(num_frames);
  out.per_frame_surface_rms.assign(num_frames, 0.0);
#pragma omp parallel for schedule(dynamic, 1)
  for (int f = 0; f < num_frames; ++f) {
    StatusOr<SurfaceDistance> d = ComputeSurfaceDistance(original.frame(f), tris_a, decoded.frame(f), tris_b, step);
    if (d.ok()) {
      out.per_frame_surface_rms[f] = d->rms;
    } else {
      status[f] = d.status();
    }
  }
  for (int f = 0; f < num_frames; ++f) {
    if (!status[f].ok()) return status[f].WithPrefix("distortion: frame " + std::to_string(f));
  }
  out.da_surface = OrderedSum(out.per_frame_surface_rms) / num_frames / out.diag0;
  return out;
}

}  // namespace famc
