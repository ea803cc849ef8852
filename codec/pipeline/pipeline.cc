#include "codec/pipeline/pipeline.h"

namespace famc {

StatusOr<EncodedStream> Encode(Animation&& animation, const Coder& coder, const EncodeInputs& inputs) {
  EncodeInputs given_up = inputs;
  given_up.consumable = &animation;
  return Encode(static_cast<const Animation&>(animation), coder, given_up);
}

StatusOr<EncodedStream> Encode(const Animation& animation, const Coder& coder, const EncodeInputs& inputs) {
  if (inputs.consumable != nullptr && inputs.consumable != &animation)
    return InvalidArgumentError("encode: EncodeInputs::consumable is not the animation being encoded");
  const std::string what = animation.metadata().source.empty() ? "animation" : animation.metadata().source;
  RETURN_IF_ERROR(animation.Validate(what));
  // Every coder's stream stores float32 or quantizes from it, and none can
  // represent more (some would write a stream their decoder rejects).
  RETURN_IF_ERROR(animation.CheckFloat32Range(what));
  RETURN_IF_ERROR(coder.Validate());
  StreamHeader header;
  header.num_vertices = animation.num_vertices();
  header.num_frames = animation.num_frames();
  header.num_triangles = animation.num_triangles();
  header.fps = animation.metadata().fps;
  header.coder_id = coder.id();
  header.coder_name = coder.name();
  header.coder_params = coder.Values();
  // The header does not depend on the chunks: its size, for coders that
  // meet a rate target, is that of the header of a stream without chunks.
  auto bare = SerializeStream(header, {});
  if (!bare.ok()) return bare.status().WithPrefix(what);
  EncodeInputs with_header = inputs;
  with_header.container_header_bytes = bare->size();

  // Nothing reads `animation` after the coder: it may have consumed it.
  auto encoded = coder.Encode(animation, with_header);
  if (!encoded.ok()) return encoded.status().WithPrefix(what);
  EncoderOutput& out = *encoded;
  auto bytes = SerializeStream(header, out.chunks);
  if (!bytes.ok()) return bytes.status().WithPrefix(what);

  EncodedStream result;
  result.bytes = std::move(bytes).value();
  // Counted from the serialized bytes, exactly as InspectStream counts them.
  ASSIGN_OR_RETURN(const ParsedStream parsed, ParseStream(result.bytes, what));
  result.stream_bytes = CountStreamBytes(parsed);
  if (inputs.reconstruction) result.reconstruction = std::move(out.reconstruction);
  result.descriptor = coder.Descriptor();
  result.stages = std::move(out.stages);
  return result;
}

StatusOr<Animation> Decode(std::span<const uint8_t> bytes, const std::string& name_for_errors,
                           const CoderRegistry& registry, const DecodeInputs& inputs) {
  RETURN_IF_ERROR(inputs.limits.Validate());
  ASSIGN_OR_RETURN(const ParsedStream stream, ParseStream(bytes, name_for_errors));
  RETURN_IF_ERROR(inputs.limits.Check(stream.header, name_for_errors));
  ASSIGN_OR_RETURN(const std::unique_ptr<Coder> coder, registry.FromStreamHeader(stream));
  StatusOr<Animation> result = coder->Decode(stream, inputs.partial);
  // Every error starts with the stream's name (the coders' own messages do;
  // this keeps the promise for any path that forgets).
  if (!result.ok()) {
    const Status& s = result.status();
    if (s.message().rfind(name_for_errors, 0) != 0) return s.WithPrefix(name_for_errors);
    return s;
  }
  Animation decoded = std::move(result).value();
  const StreamHeader& h = stream.header;
  if (decoded.num_vertices() != h.num_vertices || decoded.num_frames() != h.num_frames ||
      decoded.num_triangles() != h.num_triangles) {
    return CorruptStreamError(name_for_errors + ": coder '" + h.coder_name +
                              "' decoded a different V, F or T than the header's");
  }
  decoded.mutable_metadata().source = name_for_errors;
  decoded.mutable_metadata().fps = h.fps;
  return decoded;
}

StatusOr<StreamInfo> InspectStream(std::span<const uint8_t> bytes, const std::string& name_for_errors,
                                   const CoderRegistry& registry) {
  ASSIGN_OR_RETURN(const ParsedStream stream, ParseStream(bytes, name_for_errors));
  ASSIGN_OR_RETURN(const std::unique_ptr<Coder> coder, registry.FromStreamHeader(stream));
  StreamInfo info;
  info.header = stream.header;
  info.descriptor = coder->Descriptor();
  info.total_bytes = stream.total_bytes;
  info.header_bytes = stream.header_bytes;
  for (const ParsedChunk& c : stream.chunks) info.chunks.push_back({c.index, c.type, c.offset, c.payload.size()});
  info.stream_bytes = CountStreamBytes(stream);
  return info;
}

}  // namespace famc
