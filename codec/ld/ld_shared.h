// What the FAMC `ld` residual encoder and decoder agree on (DESIGN.md §5
// "ld" row, §6; Stefanoski et al. 2007; STYLE.md lesson 2).
//
// Input: a signal block N x 3V (signal_block.h: row t = frame t, column
// 3v + j = coordinate j of vertex v), either the skinning residuals of frames
// 1..F-1 or the raw positions of all F frames; the connectivity gives the
// spatial layers (ld_layers.h).
//
// Temporal structure (rows of the block):
//   - anchors: row 0 is the I frame; rows p, 2p, ... (p = p_distance) and
//     the last row N-1 are P frames, each referencing the previous anchor;
//   - between two anchors a < b, B frames by recursive bisection:
//     m = (a + b) / 2 references a and b, then (a, m) and (m, b) recurse.
//     The bisection depth is ceil(log2(b - a)), so p_distance must fit
//     b_levels levels: p_distance <= 2^b_levels (b_levels = 0: all P).
//   Decoding order: every anchor in time order, then the B frames gap by gap
//   in bisection order (B frames reference only anchors and earlier B frames
//   of their gap, so this order is the I P B B B P B B B ... order with the
//   gaps' B frames moved behind the anchors; it lets a decoder stop after
//   the anchors).
//
// Prediction of vertex v in frame t (all from decoded values, closed loop),
// layer by layer coarse to fine, in each layer's order. With the ring N(v)
// (ld_layers.h), s_t = mean over u in N(v) of x̂_t(u) (0 when N(v) is empty)
// and the references r (none for I, one for P, two for B):
//   I frame:             p = s_t (spatial; base vertices: mean of the
//                        neighbours coded before them along the BFS, the
//                        first vertex of a component 0);
//   kDelta:              p = mean_r x̂_r(v);
//   kLinear:             p = s_t + mean_r (x̂_r(v) − s_r);
//   kRotationInvariant:  p = s_t + mean_r M_t M_rᵀ (x̂_r(v) − s_r), M_f the
//                        orthonormal frame [tangent, bitangent, normal] of the
//                        ring in frame f: normal = Σ (p_i − s) × (p_{i+1} − s)
//                        over the ring in its order (cyclic), tangent = p_0 − s
//                        orthogonalised; a reference whose ring has fewer than
//                        3 vertices or a degenerate frame in t or r uses the
//                        kLinear term instead.
// Quantization per component j: bin_j = (max_j − min_j) / 2^qLD over the
// whole block; level q = round((x − p) / bin_j), x̂ = p + q·bin_j, so
// |x − x̂| <= bin_j / 2. A constant component (bin_j = 0) is min_j exactly.
//
// Entropy coding (codec/entropy, one coder for the project): the levels
// are split in 2·(L+1) independent arithmetic streams, stream (c, l) =
// temporal class c (0: I/P frames, 1: B frames) and layer l, so a decoder
// can skip fine layers or B frames without parsing them. Inside a stream:
// frames of the class in decoding order, the layer's vertices in order,
// x y z; each level EncodeSigned with the contexts of (frame type I/P/B,
// layer, coordinate, neighbourhood), neighbourhood = bit_width(m) capped
// at kLdNeighbourhoods - 1, m = rounded mean |level| of the ring in the same
// frame and coordinate + |level| of the previous coordinate of v. Rice split
// of each (frame type, layer, coordinate) chosen by the encoder from the
// mean magnitude; binarization and split rule are coefficient_coding.h's
// RiceLevelConfig and RiceSplitForMean.
//
// Payload (little-endian):
//   u8 version (kLdVersion); u8 qLD; u8 layers (requested);
//   u8 num_layers (built; the decoder rebuilds the layers and checks it);
//   varint p_distance; u8 b_levels; u8 predictor;
//   3 x (f64 min_j, f64 bin_j);
//   rice splits: 3 x num_layers x 3 nibbles (type-major, then layer, then
//   coordinate), two per byte, low nibble first, zero-padded;
//   2·num_layers varint stream lengths (class 0 layers 0..L, class 1 layers
//   0..L); the streams back to back, nothing after them.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/entropy/binarization.h"
#include "codec/ld/ld_layers.h"
#include "codec/signal/coefficient_coding.h"  // RiceLevelConfig: levels binarized as by the other coders
#include "codec/signal/signal_block.h"

namespace famc {

// ldPred (prediction formulas in the file comment). The values are stored in
// the payload: frozen, never renumbered.
enum class LdPredictor { kDelta = 0, kLinear = 1, kRotationInvariant = 2 };

inline constexpr int kMinLdBits = 1;  // qLD range [bits]
inline constexpr int kMaxLdBits = 24;
inline constexpr int kMaxLdBLevels = 16;  // largest b_levels
inline constexpr uint8_t kLdVersion = 1;  // payload format version (first byte)

struct LdParams {
  int qLD = 10;        // quantization: bin = (max_j - min_j) / 2^qLD per component j of the input signal, bits [1, 24]
  int layers = 6;      // ldLayers: spatial layers to build, base included [1, 16] (fewer if nothing can be removed)
  int p_distance = 4;  // ldP: distance between I/P frames [frames], >= 1 (1 = all P, no B)
  int b_levels = 2;    // hierarchical B levels between P frames [0, 16] (0 = none); p_distance <= 2^b_levels
  LdPredictor predictor = LdPredictor::kLinear;  // ldPred
  // Names the bad field and its allowed range.
  Status Validate() const;
};

// Partial decoding (spatial and temporal scalability).
struct LdDecodeOptions {
  int max_layers = -1;   // decode only the first n spatial layers (base = 1), n >= 1; -1 all.
                         // Vertices of the other layers are placed at the mean of their ring.
  bool ip_only = false;  // only I/P frames; B frames interpolated linearly in time from them
};

namespace ld_internal {

enum class FrameType : uint8_t { kI = 0, kP = 1, kB = 2 };
inline constexpr int kFrameTypes = 3;
inline constexpr int kLdNeighbourhoods = 6;
inline constexpr int kMaxLdRice = 15;  // a Rice split is stored in a nibble

struct PlannedFrame {
  int row = 0;
  FrameType type = FrameType::kI;
  int ref0 = -1, ref1 = -1;                 // reference rows (-1: none)
  int anchor_before = 0, anchor_after = 0;  // enclosing anchors (B frames; interpolation)
};

// Frames in decoding order (see the file comment). rows >= 1.
std::vector<PlannedFrame> PlanFrames(int rows, int p_distance);

// Header fields (everything before the streams).
struct LdHeader {
  LdParams params;     // qLD, layers (requested), p_distance, b_levels, predictor
  int num_layers = 0;  // layers built
  double min[3] = {0, 0, 0};
  double bin[3] = {0, 0, 0};
  std::vector<uint8_t> rice;  // kFrameTypes x num_layers x 3
  size_t RiceIndex(FrameType t, int layer, int j) const {
    return (static_cast<size_t>(t) * static_cast<size_t>(num_layers) + static_cast<size_t>(layer)) * 3 +
           static_cast<size_t>(j);
  }
};

// The closed loop shared by both sides (one piece of code, so the decoder's
// arithmetic is the encoder's bit for bit). Runs every planned frame in
// order over layers [0, decoded_layers). When `input` is given (encoder) the
// levels are computed from it and written to `levels`; otherwise (decoder)
// they are read from `levels`. `recon` (N x 3V) receives x̂. Frames of
// `frames` not listed are left untouched.
// `frame_hook`, when given, is called with (i, false) before frames[i] is
// coded and with (i, true) after it.
void RunClosedLoop(const LdLayers& layers, const LdHeader& header, const std::vector<PlannedFrame>& frames,
                   int decoded_layers, const SignalBlock* input, IntSignalBlock* levels, SignalBlock* recon,
                   const std::function<void(size_t, bool)>& frame_hook = {});

// Places the vertices of layers [first_layer, num_layers) of frame row at
// the mean of their rings (partial decoding).
void PlaceSkippedLayers(const LdLayers& layers, int first_layer, int row, SignalBlock* recon);

// Context class of (v, j) in frame row: the neighbourhood of the file comment.
int Neighbourhood(const LdLayer& layer, int i, int j, const IntSignalBlock& levels, int row);

// Index of the stream of (class, layer).
inline int StreamIndex(int temporal_class, int layer, int num_layers) { return temporal_class * num_layers + layer; }
inline int TemporalClass(FrameType t) { return t == FrameType::kB ? 1 : 0; }
inline constexpr int kTemporalClasses = 2;

// Contexts of one stream: kFrameTypes x 3 coordinates x kLdNeighbourhoods.
inline size_t ContextIndex(FrameType t, int j, int neighbourhood) {
  return (static_cast<size_t>(t) * 3 + static_cast<size_t>(j)) * kLdNeighbourhoods + static_cast<size_t>(neighbourhood);
}
inline constexpr size_t kStreamContexts = static_cast<size_t>(kFrameTypes) * 3 * kLdNeighbourhoods;

// The values of stream (temporal_class, layer) in coding order: calls
// fn(frame, i, j) for every frame of the class (decoding order), vertex i of
// the layer, coordinate j. Encoder and decoder both iterate with it.
template <class Fn>
void ForEachStreamValue(const std::vector<PlannedFrame>& frames, const LdLayer& layer, int temporal_class, Fn&& fn) {
  for (const PlannedFrame& f : frames) {
    if (TemporalClass(f.type) != temporal_class) continue;
    for (int i = 0; i < layer.size(); ++i)
      for (int j = 0; j < 3; ++j) fn(f, i, j);
  }
}

}  // namespace ld_internal
}  // namespace famc
