#include "bench/runner/sequence_input.h"

#include <bit>
#include <cstdint>
#include <filesystem>
#include <type_traits>
#include <utility>
#include <vector>

#include "bench/runner/sha256.h"
#include "codec/io/animation_io.h"
#include "codec/mesh/refine.h"

namespace fs = std::filesystem;

namespace famc {
namespace {

template <class T>
void AppendLittleEndian(T value, std::vector<uint8_t>* out) {
  using U = std::conditional_t<sizeof(T) == 8, uint64_t, uint32_t>;
  const U bits = std::bit_cast<U>(value);
  for (size_t b = 0; b < sizeof(U); ++b) out->push_back(static_cast<uint8_t>(bits >> (8 * b)));
}

}  // namespace

std::string InputSha256(const Animation& animation) {
  Sha256 hash;
  std::vector<uint8_t> buf;
  const PositionMatrix& pos = animation.positions();
  for (Eigen::Index f = 0; f < pos.rows(); ++f) {  // one frame at a time keeps the buffer small
    buf.clear();
    for (Eigen::Index c = 0; c < pos.cols(); ++c) AppendLittleEndian(pos(f, c), &buf);
    hash.Update(buf);
  }
  buf.clear();
  const TriangleMatrix& tri = animation.triangles();
  for (Eigen::Index t = 0; t < tri.rows(); ++t)
    for (int k = 0; k < 3; ++k) AppendLittleEndian(tri(t, k), &buf);
  hash.Update(buf);
  return hash.HexDigest();
}

StatusOr<std::string> ResolveSequencePath(const SequenceSpec& spec, const std::string& data_dir) {
  if (!spec.path.empty()) return spec.path;
  const fs::path folder = fs::path(data_dir) / spec.data;
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    return InvalidArgumentError("data '" + spec.data + "': no folder " + folder.string() +
                                " (run scripts/fetch-data.sh " + spec.data + ", or set --data-dir)");
  std::vector<std::string> singles;
  bool has_obj = false;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string ext = e.path().extension().string();
    has_obj = has_obj || ext == ".obj";
    if (ext == ".md2" || ext == ".pc2" || ext == ".mdd" || ext == ".glb" || ext == ".gltf" || ext == ".fbx" ||
        ext == ".dae")
      singles.push_back(e.path().string());
  }
  if (has_obj) return folder.string();
  if (singles.size() == 1) return singles[0];
  return InvalidArgumentError(
      "data '" + spec.data + "': " + folder.string() +
      " holds no .obj frames and not exactly one .md2/.pc2/.mdd/.glb/.gltf/.fbx/.dae file (use \"path\")");
}

StatusOr<LoadedSequence> LoadSequence(const SweepConfig& config, size_t index, const std::string& config_path,
                                      const std::string& data_dir) {
  const SequenceSpec& spec = config.sequences[index];
  const std::string where = config_path + ": sequences[" + std::to_string(index) + "] (" + spec.name + ")";
  auto path = ResolveSequencePath(spec, data_dir);
  if (!path.ok()) return path.status().WithPrefix(where);
  ASSIGN_OR_RETURN(const AnimationFormat format, FormatFromPath(*path));
  if (format == AnimationFormat::kFamc)
    return InvalidArgumentError(where + ": " + *path + " is a coded stream, not an input animation");
  const double fps = spec.fps.value_or(config.fps);
  ReadOptions read_options;
  if (IsSceneFormat(format)) {
    read_options.asset.fps = fps;  // sampled at the rate its figures use
    read_options.asset.animation = spec.animation;
    if (spec.time) read_options.asset.time_start = spec.time->first, read_options.asset.time_end = spec.time->second;
    read_options.asset.weld = spec.weld;
  } else if (!spec.animation.empty() || spec.time || !spec.weld) {
    return InvalidArgumentError(where +
                                ": \"animation\", \"time\" and \"weld\" apply only to scene assets (.gltf, "
                                ".glb, .fbx, ...), not to " +
                                *path);
  }
  ASSIGN_OR_RETURN(Animation full, ReadAnimation(*path, read_options));
  LoadedSequence out;
  if (spec.frames) {
    const auto [first, end] = *spec.frames;
    if (end > full.num_frames())
      return InvalidArgumentError(where + ": frames [" + std::to_string(first) + ", " + std::to_string(end) +
                                  ") go beyond the " + std::to_string(full.num_frames()) + " frames of " + *path);
    PositionMatrix rows = full.positions().middleRows(first, end - first);
    out.animation = Animation(std::move(rows), full.triangles(), full.metadata());
  } else {
    out.animation = std::move(full);
  }
  auto refined = RefineAnimation(std::move(out.animation), spec.subdivide, spec.stretch);
  if (!refined.ok()) return refined.status().WithPrefix(where);
  out.animation = std::move(*refined);
  // The stream header records fps; the sequence's fps (the config's unless it
  // has its own) is the one the rate figures use, so both agree.
  out.animation.mutable_metadata().fps = fps;
  RETURN_IF_ERROR(out.animation.Validate(*path));
  out.result.name = spec.name;
  out.result.data = spec.data;
  out.result.path = spec.path;
  out.result.frames = spec.frames;
  out.result.input_sha256 = InputSha256(out.animation);
  out.result.facts = DescribeAnimation(out.animation, AnimationFormatName(format));
  return out;
}

}  // namespace famc
