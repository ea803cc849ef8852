#include "codec/baselines/draco_encoder.h"

#include <cmath>

#include <draco/compression/encode.h>
#include <draco/point_cloud/point_cloud.h>

#include "codec/baselines/draco_decoder.h"
#include "codec/core/byte_io.h"
#include "codec/keyframe/connectivity_coder.h"

namespace famc {
namespace {

// Frame f as a Draco point cloud: V points, one float32 position attribute,
// identity point -> value mapping (so point i stays vertex i).
StatusOr<std::unique_ptr<draco::PointCloud>> FrameCloud(const Animation& a, int f) {
  const int v_count = a.num_vertices();
  auto pc = std::make_unique<draco::PointCloud>();
  pc->set_num_points(v_count);
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  const int att_id = pc->AddAttribute(ga, /*identity_mapping=*/true, v_count);
  draco::PointAttribute* att = pc->attribute(att_id);
  for (int v = 0; v < v_count; ++v) {
    float p[3];
    for (int c = 0; c < 3; ++c) {
      p[c] = static_cast<float>(a.vertex(f, v)[c]);
      if (!std::isfinite(p[c]))
        return InvalidArgumentError("draco: frame " + std::to_string(f) + ", vertex " + std::to_string(v) +
                                    ": coordinate " + std::to_string(a.vertex(f, v)[c]) +
                                    " is outside the float32 range");
    }
    att->SetAttributeValue(draco::AttributeValueIndex(v), p);
  }
  return pc;
}

}  // namespace

Status DracoOptions::Validate() const {
  RETURN_IF_ERROR(CheckBaselineRange("draco", "qp", qp, kDracoMinBits, kDracoMaxBits));
  return CheckBaselineRange("draco", "cl", cl, kDracoMinLevel, kDracoMaxLevel);
}

StatusOr<BaselineEncoded> EncodeDraco(const Animation& animation, const DracoOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  const int f_count = animation.num_frames(), v_count = animation.num_vertices();
  RETURN_IF_ERROR(CheckBaselineSize(animation, "draco"));
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, options.qp);
  encoder.SetSpeedOptions(10 - options.cl, 10 - options.cl);
  // The sequential method keeps the point order (draco_shared.h).
  encoder.SetEncodingMethod(draco::POINT_CLOUD_SEQUENTIAL_ENCODING);

  BaselineEncoded out;
  out.reconstruction = Animation(f_count, v_count);
  out.reconstruction.set_triangles(animation.triangles());
  out.reconstruction.mutable_metadata() = animation.metadata();
  out.connectivity = EncodeConnectivity(animation.triangles());
  ByteWriter residual;
  for (int f = 0; f < f_count; ++f) {
    ASSIGN_OR_RETURN(const std::unique_ptr<draco::PointCloud> pc, FrameCloud(animation, f));
    draco::EncoderBuffer buffer;
    const draco::Status s = encoder.EncodePointCloudToBuffer(*pc, &buffer);
    if (!s.ok())
      return InternalError("draco: frame " + std::to_string(f) + ": encoder failed: " + s.error_msg_string());
    const std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(buffer.data()), buffer.size());
    // Draco quantizes in float32 over the frame's bounding cube: a cube
    // whose extent overflows float32 decodes to infinities. The input is then
    // what Draco cannot represent, not a corrupt stream.
    if (const Status s = DecodeDracoFrame(bytes, f, "draco", &out.reconstruction); !s.ok())
      return InvalidArgumentError(
          s.message() + " after Draco's round trip (the frame's extent is beyond Draco's float32 quantization)");
    if (f == 0) {
      out.frame0.assign(bytes.begin(), bytes.end());
    } else {
      residual.PutVarint(bytes.size());
      residual.PutBytes(bytes);
    }
  }
  out.residual = residual.Take();
  return out;
}

}  // namespace famc
