#include "uniform_quant_coder.h"

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "codec/baselines/quant_grid.h"
#include "codec/core/bit_io.h"
#include "codec/core/byte_io.h"
#include "codec/core/params.h"
#include "codec/keyframe/connectivity_coder.h"
#include "codec/pipeline/baseline_adapter.h"
#include "codec/pipeline/stream_ids.h"

namespace custom_coder {
namespace {

using famc::Status;
using famc::StatusOr;

// Bytes of `count` indices of `bits` bits, the last byte padded. count is at
// most 3·kMaxStreamVertexFrames (2^29.6) and bits at most 24: no overflow.
int64_t PackedBytes(int64_t count, int bits) { return (count * bits + 7) / 8; }

std::vector<uint8_t> Pack(std::span<const int64_t> indices, int bits) {
  famc::BitWriter writer;
  for (const int64_t k : indices) writer.PutBits(static_cast<uint64_t>(k), bits);
  return writer.Take();
}

// A chunk's size is a claim to check against V, F and q before anything of
// the sequence's size is allocated (STYLE.md lesson 19).
Status CheckPackedSize(std::span<const uint8_t> bytes, int64_t count, int bits, const std::string& where) {
  if (static_cast<int64_t>(bytes.size()) == PackedBytes(count, bits)) return Status::Ok();
  return famc::CorruptStreamError(where + ": " + std::to_string(bytes.size()) + " bytes of indices where " +
                                  std::to_string(count) + " indices of " + std::to_string(bits) + " bits take " +
                                  std::to_string(PackedBytes(count, bits)));
}

// Dequantizes the indices of `bytes` (size checked) into dst[0, count).
Status Unpack(std::span<const uint8_t> bytes, int64_t count, const famc::QuantGrid& grid, const std::string& where,
              double* dst) {
  famc::BitReader reader(bytes, where);
  for (int64_t i = 0; i < count; ++i) {
    uint32_t k = 0;
    RETURN_IF_ERROR(reader.GetBits(grid.bits, &k));
    dst[i] = grid.Dequantize(static_cast<int>(i % 3), k);
  }
  return Status::Ok();
}

}  // namespace

StatusOr<famc::BaselineEncoded> EncodeUniformQuant(const famc::Animation& animation,
                                                   const UniformQuantOptions& options) {
  RETURN_IF_ERROR(famc::CheckBaselineSize(animation, kUniformQuantName));
  ASSIGN_OR_RETURN(const famc::QuantGrid grid, famc::SequenceGrid(animation, options.q, kUniformQuantName));
  famc::BaselineEncoded out;
  std::vector<int64_t> k;  // k[(f·V + v)·3 + c]
  out.reconstruction = famc::QuantizeToGrid(animation, grid, &k);
  out.connectivity = famc::EncodeConnectivity(animation.triangles());
  const std::span<const int64_t> indices(k);
  const size_t per_frame = 3 * static_cast<size_t>(animation.num_vertices());
  famc::ByteWriter frame0;
  famc::WriteGridBox(grid, &frame0);
  frame0.PutBytes(Pack(indices.first(per_frame), options.q));
  out.frame0 = frame0.Take();
  if (animation.num_frames() > 1) out.residual = Pack(indices.subspan(per_frame), options.q);
  return out;
}

StatusOr<famc::Animation> DecodeUniformQuant(const famc::BaselineChunks& chunks, const UniformQuantOptions& options) {
  // Checks V, F >= 1 and V·F against the stream limit first.
  ASSIGN_OR_RETURN(famc::TriangleMatrix triangles, famc::DecodeBaselineConnectivity(chunks, kUniformQuantName));
  famc::ByteReader reader(chunks.frame0, chunks.where_frame0);
  ASSIGN_OR_RETURN(const famc::QuantGrid grid, famc::ReadGridBox(&reader, options.q));
  std::span<const uint8_t> frame0;
  RETURN_IF_ERROR(reader.GetSpan(reader.remaining(), &frame0));
  const int64_t per_frame = 3 * int64_t{chunks.num_vertices};
  const int64_t later = per_frame * (chunks.num_frames - 1);
  RETURN_IF_ERROR(CheckPackedSize(frame0, per_frame, options.q, chunks.where_frame0));
  RETURN_IF_ERROR(CheckPackedSize(chunks.residual, later, options.q, chunks.where_residual));

  famc::Animation out(chunks.num_frames, chunks.num_vertices);
  double* dst = out.mutable_positions().data();
  RETURN_IF_ERROR(Unpack(frame0, per_frame, grid, chunks.where_frame0, dst));
  RETURN_IF_ERROR(Unpack(chunks.residual, later, grid, chunks.where_residual, dst + per_frame));
  out.set_triangles(std::move(triangles));
  out.mutable_metadata().fps = chunks.fps;
  return out;
}

std::unique_ptr<famc::Coder> MakeUniformQuantCoder() {
  famc::CoderDefinition<UniformQuantOptions> def;
  def.name = kUniformQuantName;
  def.id = famc::CoderId::kUnregistered;  // shared by coders registered outside famcbench
  def.summary = "example (examples/custom_coder): q-bit grid over the sequence's box, every index stored as it is";
  def.params.push_back(
      famc::IntParam<UniformQuantOptions>("q", "bits", "grid bits per axis over the whole sequence's bounding box",
                                          kUniformQuantMinBits, kUniformQuantMaxBits, &UniformQuantOptions::q));
  return famc::MakeBaselineCoder(std::move(def), &EncodeUniformQuant, &DecodeUniformQuant);
}

}  // namespace custom_coder
