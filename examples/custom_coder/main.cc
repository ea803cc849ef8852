// custom_coder_sweep: famcbench used as an installed library
// (docs/library.md). It registers a coder of its own (uniform_quant_coder.h)
// in a copy of the built-in registry, writes a small synthetic animation,
// reads it back, runs its coder by descriptor by hand (encode, the stream's
// header, decode, the metrics; and shows that the built-in registry refuses
// the stream), then runs the sweep CONFIG in which that coder stands beside
// built-in ones, into one results file.
//
//   custom_coder_sweep CONFIG OUTPUT_DIR
//
// OUTPUT_DIR receives data/tube/frame_NNN.obj (the input: CONFIG names it
// as {"data": "tube"}), uniform-quant.famc (the stream made by hand) and
// results.json (the sweep; a second run with the same CONFIG finds every
// point there and runs none). Exit status: 0 done, 2 bad input (the message
// names the file or key), 1 internal error.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <system_error>
#include <vector>

#include "bench/runner/results.h"
#include "bench/runner/sweep.h"
#include "codec/core/file_io.h"
#include "codec/core/params.h"
#include "codec/core/status.h"
#include "codec/io/animation_io.h"
#include "codec/mesh/animation.h"
#include "codec/metrics/distortion.h"
#include "codec/metrics/rate.h"
#include "codec/pipeline/container.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "uniform_quant_coder.h"

namespace fs = std::filesystem;
using famc::Status;
using famc::StatusOr;

namespace {

// A tube of kAround x kAlong vertices (radius 0.2, length 1 along z) that
// bends back and forth: ring j at height z_j turns about the x axis by
// θ_j(t) = 0.8·sin(2π t / F)·z_j, so its motion is smooth but not rigid.
famc::Animation BendingTube(int frames) {
  constexpr int kAround = 12, kAlong = 24;
  famc::PositionMatrix positions(frames, 3 * kAround * kAlong);
  for (int t = 0; t < frames; ++t)
    for (int j = 0; j < kAlong; ++j) {
      const double z = static_cast<double>(j) / (kAlong - 1);
      const double angle = 0.8 * std::sin(2 * std::numbers::pi * t / frames) * z;
      for (int i = 0; i < kAround; ++i) {
        const double phi = 2 * std::numbers::pi * i / kAround;
        const double x = 0.2 * std::cos(phi), y = 0.2 * std::sin(phi);
        const int v = j * kAround + i;
        positions(t, 3 * v) = x;
        positions(t, 3 * v + 1) = y * std::cos(angle) - z * std::sin(angle);
        positions(t, 3 * v + 2) = y * std::sin(angle) + z * std::cos(angle);
      }
    }
  famc::TriangleMatrix triangles(2 * kAround * (kAlong - 1), 3);
  for (int j = 0, n = 0; j + 1 < kAlong; ++j)
    for (int i = 0; i < kAround; ++i) {
      const int a = j * kAround + i, b = j * kAround + (i + 1) % kAround;
      triangles.row(n++) << a, b, a + kAround;
      triangles.row(n++) << b, b + kAround, a + kAround;
    }
  return famc::Animation(std::move(positions), std::move(triangles));
}

// One point by hand: what the sweep does for every point of its config.
Status CodeByHand(const famc::Animation& input, const famc::CoderRegistry& registry, const fs::path& stream_path) {
  ASSIGN_OR_RETURN(const std::unique_ptr<famc::Coder> coder, registry.FromDescriptor("uniform-quant:q=8"));
  ASSIGN_OR_RETURN(const famc::EncodedStream encoded, famc::Encode(input, *coder));
  RETURN_IF_ERROR(famc::WriteFileAtomic(stream_path.string(), encoded.bytes));

  // The container parses any stream, whoever registered its coder.
  const std::string name = stream_path.string();
  ASSIGN_OR_RETURN(const famc::ParsedStream parsed, famc::ParseStream(encoded.bytes, name));
  std::cout << name << ": " << encoded.bytes.size() << " bytes, coder '" << parsed.header.coder_name << "' (id "
            << static_cast<int>(parsed.header.coder_id) << "), descriptor " << encoded.descriptor << "\n";

  // Decoded from the bytes alone, by the registry that holds the coder.
  ASSIGN_OR_RETURN(const famc::Animation decoded, famc::Decode(encoded.bytes, name, registry));
  famc::DistortionOptions distortion_options;
  distortion_options.surface = false;  // da_surface samples the surfaces: slow, and not needed here
  ASSIGN_OR_RETURN(const famc::Distortion d, famc::ComputeDistortion(input, decoded, distortion_options));
  ASSIGN_OR_RETURN(const famc::RateFigures r,
                   famc::ComputeRate(encoded.stream_bytes, input.num_vertices(), input.num_frames(), {}));
  std::cout << "  " << r.kbps << " kbps (" << r.bpvf << " bpvf without frame 0), da_vertex " << d.da_vertex << ", kg "
            << d.kg << " %, max error " << d.max_err << "\n";

  // The built-in registry does not know the coder: it must refuse the stream.
  const StatusOr<famc::Animation> builtin = famc::Decode(encoded.bytes, name, famc::CoderRegistry::Builtin());
  if (builtin.ok()) return famc::InternalError(name + ": the built-in registry decoded a uniform-quant stream");
  std::cout << "  built-in registry: " << builtin.status().ToString() << "\n";
  return Status::Ok();
}

Status Run(const std::string& config_path, const fs::path& out_dir) {
  // The built-in coders and ours, in a registry of our own.
  famc::CoderRegistry registry = famc::CoderRegistry::Builtin();
  RETURN_IF_ERROR(registry.Register(&custom_coder::MakeUniformQuantCoder));

  // The input, written as an OBJ sequence (it carries the triangles; a PC2
  // would need a --mesh, which a sweep config cannot give).
  const fs::path data_dir = out_dir / "data";
  std::error_code ec;
  fs::create_directories(data_dir / "tube", ec);
  if (ec) return famc::IoError((data_dir / "tube").string() + ": cannot create the folder: " + ec.message());
  famc::WriteOptions write_options;
  write_options.remove_stale = true;  // the folder is ours
  RETURN_IF_ERROR(
      famc::WriteAnimation(BendingTube(32), (data_dir / "tube" / "frame_%03d.obj").string(), write_options));
  ASSIGN_OR_RETURN(const famc::Animation input, famc::ReadAnimation((data_dir / "tube").string()));
  std::cout << (data_dir / "tube").string() << ": " << input.num_vertices() << " vertices, " << input.num_frames()
            << " frames, " << input.num_triangles() << " triangles\n";

  RETURN_IF_ERROR(CodeByHand(input, registry, out_dir / "uniform-quant.famc"));

  // The sweep: config parsing, every point's encode and decode and the
  // results all go through `registry`.
  std::cout << std::flush;  // before the sweep's progress lines on stderr
  famc::SweepOptions sweep;
  sweep.config_path = config_path;
  sweep.output_path = (out_dir / "results.json").string();
  sweep.data_dir = data_dir.string();
  sweep.resume = true;  // a second run keeps the points already there
  sweep.progress = &std::cerr;
  ASSIGN_OR_RETURN(const famc::SweepSummary summary, famc::RunSweep(sweep, registry));
  ASSIGN_OR_RETURN(const famc::ResultsFile results, famc::ReadResultsFile(sweep.output_path));
  std::cout << sweep.output_path << ": " << results.points.size() << " points (" << summary.finished << " run now)\n";
  for (const famc::PointResult& p : results.points)
    std::cout << "  " << p.label
              << (p.swept
                      ? " " + p.swept->key + "=" +
                            famc::FormatParamValue(p.swept->number(), p.swept->type == famc::PointParam::Type::kInteger)
                      : "")
              << ": " << p.rate.bytes << " bytes, " << p.rate.kbps << " kbps, da_vertex " << p.distortion.da_vertex
              << "\n";
  return Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: custom_coder_sweep CONFIG OUTPUT_DIR (CONFIG: examples/custom_coder/sweep.json)\n";
    return 2;
  }
  const Status s = Run(argv[1], argv[2]);
  if (s.ok()) return 0;
  std::cerr << "custom_coder_sweep: " << s.ToString() << "\n";
  return s.code() == famc::StatusCode::kInternal ? 1 : 2;
}
