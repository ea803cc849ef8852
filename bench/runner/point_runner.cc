#include "bench/runner/point_runner.h"

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <sys/resource.h>
#include <vector>

#include "codec/external/external_codec.h"
#include "codec/metrics/distortion.h"
#include "codec/metrics/rate.h"
#include "codec/pipeline/external_coder.h"
#include "codec/pipeline/pipeline.h"

namespace famc {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Process-wide: with --jobs > 1 the points running together share the figure.
uint64_t PeakRssBytes() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<uint64_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

// One timed repetition's figures.
struct RunTimes {
  std::vector<double> encode, decode, metrics;
};

void PoolTimes(const RunTimes& times, int repetitions, PointResult* point) {
  point->timings.repetitions = repetitions;
  point->timings.encode_seconds = Pool(times.encode);
  point->timings.decode_seconds = Pool(times.decode);
  point->timings.metrics_seconds = Pool(times.metrics);
  point->peak_rss_bytes = PeakRssBytes();
}

// An external codec's point (codec/external/external_codec.h): the rate is
// the size of the file its encoder wrote, the distortion is the input
// against the PC2 its decoder wrote from that file alone (with the input's
// triangles), and the times are the two commands' wall times.
StatusOr<PointResult> RunExternalPoint(const ExternalCoder& coder, const Animation& input, const SweepConfig& config,
                                       const DistortionOptions& distortion_options, const RateOptions& rate_options,
                                       PointResult point, Animation* decoded_out) {
  const ExternalCodecOptions& options = coder.options();
  const std::string what = "external '" + options.name + "'";
  const int warmup = config.repetitions > 1 ? 1 : 0;
  RunTimes times;
  std::vector<uint8_t> first_stream;
  for (int run = 0; run < warmup + config.repetitions; ++run) {
    ASSIGN_OR_RETURN(const ExternalEncoded encoded, RunExternalEncoder(input, input.metadata().fps, options, what));
    ASSIGN_OR_RETURN(ExternalDecoded decoded,
                     RunExternalDecoder(encoded.stream, input.num_vertices(), input.num_frames(), options, what));
    const auto t0 = Clock::now();
    Animation output(std::move(decoded.animation.mutable_positions()), input.triangles(), input.metadata());
    ASSIGN_OR_RETURN(point.distortion, ComputeDistortion(input, output, distortion_options));
    StreamBytes bytes;
    bytes[RateCategory::kFrame0] = encoded.frame0_bytes.value_or(0);
    bytes[RateCategory::kExternal] = encoded.stream.size() - bytes[RateCategory::kFrame0];
    if (encoded.frame0_bytes) {
      ASSIGN_OR_RETURN(point.rate, ComputeRate(bytes, input.num_vertices(), input.num_frames(), rate_options));
    } else {
      ASSIGN_OR_RETURN(point.rate,
                       ComputeRateFrame0Unknown(bytes, input.num_vertices(), input.num_frames(), rate_options));
    }
    const double metrics_seconds = Since(t0);
    if (run == 0)
      first_stream = encoded.stream;
    else if (encoded.stream != first_stream)
      return InvalidArgumentError(what +
                                  ": the stream differs between repetitions (a non-deterministic encoder: "
                                  "set \"repetitions\": 1 in the config to measure it once)");
    if (run < warmup) continue;
    times.encode.push_back(encoded.seconds);
    times.decode.push_back(decoded.seconds);
    times.metrics.push_back(metrics_seconds);
    if (decoded_out != nullptr) *decoded_out = std::move(output);
  }
  PoolTimes(times, config.repetitions, &point);
  return point;
}

}  // namespace

StatusOr<PointResult> RunPoint(const PlannedPoint& plan, const Animation& input, const SweepConfig& config,
                               const CoderRegistry& registry, Animation* decoded_out) {
  ASSIGN_OR_RETURN(const std::unique_ptr<Coder> coder, registry.Create(plan.coder, plan.settings));
  DistortionOptions distortion_options;
  distortion_options.surface = config.metrics.surface;
  distortion_options.surface_step_fraction = config.metrics.surface_step;
  RateOptions rate_options;
  // The sequence's rate: the config's fps, or a sequence's own "fps"
  // (LoadSequence), the rate a scene asset was sampled at.
  rate_options.fps = input.metadata().fps;

  PointResult point;
  point.sequence = plan.sequence;
  point.label = plan.label;
  point.coder = plan.coder;
  point.descriptor = coder->Descriptor();
  // Typed by the coder's table (an integer stays an integer, a string
  // parameter is a string), from the coder's own canonical values.
  ASSIGN_OR_RETURN(TypedPointParams typed,
                   TypedParams(*coder, plan.swept ? std::optional(plan.swept->first) : std::nullopt));
  point.params = std::move(typed.params);
  point.swept = std::move(typed.swept);
  if (const auto* external = dynamic_cast<const ExternalCoder*>(coder.get()))
    return RunExternalPoint(*external, input, config, distortion_options, rate_options, std::move(point), decoded_out);

  const int warmup = config.repetitions > 1 ? 1 : 0;
  std::vector<double> encode_s, decode_s, metrics_s;
  std::vector<std::string> stage_names;
  std::vector<std::vector<double>> stage_s;
  std::vector<uint8_t> first_bytes;
  const std::string stream_name = plan.sequence + "/" + point.descriptor;
  for (int run = 0; run < warmup + config.repetitions; ++run) {
    auto t0 = Clock::now();
    // The distortion is measured on what the decoder makes of the bytes, so
    // the encoder builds no reconstruction of its own (less memory).
    EncodeInputs encode_inputs;
    encode_inputs.reconstruction = false;
    ASSIGN_OR_RETURN(const EncodedStream encoded, Encode(input, *coder, encode_inputs));
    const double encode_seconds = Since(t0);
    t0 = Clock::now();
    // Its own stream: the decoding limit admits the sequence's own size.
    DecodeInputs decode_inputs;
    decode_inputs.limits =
        DecodeLimits::Admitting(int64_t{input.num_vertices()} * input.num_frames(), input.num_triangles());
    ASSIGN_OR_RETURN(Animation decoded, Decode(encoded.bytes, stream_name, registry, decode_inputs));
    const double decode_seconds = Since(t0);
    t0 = Clock::now();
    ASSIGN_OR_RETURN(point.distortion, ComputeDistortion(input, decoded, distortion_options));
    ASSIGN_OR_RETURN(point.rate,
                     ComputeRate(encoded.stream_bytes, input.num_vertices(), input.num_frames(), rate_options));
    const double metrics_seconds = Since(t0);
    // Repetitions time the same work: a coder whose stream changes between
    // runs would make the figures depend on the repetition count.
    if (run == 0)
      first_bytes = encoded.bytes;
    else if (encoded.bytes != first_bytes)
      return InternalError(stream_name + ": the stream differs between repetitions (non-deterministic encoder)");
    if (run < warmup) continue;
    encode_s.push_back(encode_seconds);
    decode_s.push_back(decode_seconds);
    metrics_s.push_back(metrics_seconds);
    for (const StageTime& st : encoded.stages) {
      size_t k = 0;
      while (k < stage_names.size() && stage_names[k] != st.name) ++k;
      if (k == stage_names.size()) {
        stage_names.push_back(st.name);
        stage_s.emplace_back();
      }
      stage_s[k].push_back(st.seconds);
    }
    if (decoded_out != nullptr) *decoded_out = std::move(decoded);
  }
  PoolTimes({encode_s, decode_s, metrics_s}, config.repetitions, &point);
  for (size_t k = 0; k < stage_names.size(); ++k) point.timings.stages.push_back({stage_names[k], Pool(stage_s[k])});
  return point;
}

}  // namespace famc
