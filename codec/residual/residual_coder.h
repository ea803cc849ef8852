// The residual-coder interface (DESIGN.md §5): what every FAMC residual
// coder (dct, lift, ld, pca, lift-opt, and any added later) implements, and
// all that the FAMC pipeline (codec/pipeline/famc_encoder.cc) knows of one.
//
// The pipeline codes frame 0, the global motion and the partition once, and
// offers the coder the motion model at any qAT it asks for
// (MotionCandidates::At); the coder picks the qAT (its matched rule, the
// user's qAT, or for rate-targeted coders its own rate control), codes the
// residual of frames 1..F-1 against that motion and returns the payload with
// its reconstruction. The decoder gets the same context from the decoded
// side information and returns the residual block.
//
// A coder is a ResidualEncoder/ResidualDecoder pair built from its typed
// options struct by a spec (codec/pipeline/famc_coder.h says what a spec
// provides; registering it is one line in codec/pipeline/famc_coders.cc).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <variant>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/mesh/animation.h"
#include "codec/mesh/partition.h"
#include "codec/signal/signal_block.h"

namespace famc {

// What a decoder may leave out (scalable streams, DESIGN.md §5 `ld`). The
// default decodes everything; a decoder without the scalability is never
// given another value (the coder refuses it first, naming the option).
struct PartialDecode {
  int ld_layers = -1;       // decode only the first n spatial layers (base = 1), n >= 1; -1 all
  bool ld_ip_only = false;  // decode only the I/P frames; B frames interpolated in time
  bool is_default() const { return ld_layers == -1 && !ld_ip_only; }
};

// What both sides know when the residual is coded. The residual block is
// (F-1) x 3V (frames 1..F-1, famc_shared.h); F = 1 has no residual.
struct ResidualContext {
  int num_vertices = 0;                            // V
  int num_frames = 0;                              // F
  const TriangleMatrix* triangles = nullptr;       // T x 3, always given
  const CsrAdjacency* vertex_adjacency = nullptr;  // of the triangles, always given
  const Partition* partition = nullptr;            // the motion partition; nullptr without a motion model
  // Whether the caller reads ResidualEncoding::reconstruction. When false a
  // coder may leave it empty and may transform the candidate's residual in
  // place (its bytes stay the same): the pipeline then builds no
  // reconstruction (EncodeInputs::reconstruction), which saves a copy of
  // the animation or two at the encoder's peak memory.
  bool reconstruction = true;
};

// The explicit "the rate target cannot pay for this": a rate-targeted coder
// returns it (instead of an error) when the bytes left for its residual are
// fewer than it needs at the qAT it tried; its rate control then tries
// coarser motion. Only when no choice fits does it become an error
// (kInvalidArgument with `message`, which gives the figures).
struct BudgetShortfall {
  int64_t budget_bytes = 0;  // what the target left for the residual payload (may be <= 0)
  int64_t needed_bytes = 0;  // the least the coder needs, or what the side information takes
  std::string message;
};

// One coding of the motion model at a qAT, offered by the pipeline.
struct MotionCandidate {
  int qat = 0;
  // (F-1) x 3V: the target minus the prediction of frames 1..F-1 (empty
  // when F = 1). The coder may move from it (transform it in place) when it
  // no longer needs it; the pipeline does not read it afterwards.
  SignalBlock residual;
  // Bytes of the stream that a rate target counts besides the residual
  // payload: container header, the framing of every chunk (the residual's
  // too), and the side-information payloads (global motion, partition,
  // affine, weights); frame 0 and the connectivity are outside every
  // FAMC-comparable rate (metrics/rate.h).
  int64_t side_bytes = 0;
};

// The pipeline's offer: the motion model coded at any qAT in [4, 24]. At()
// codes it on first use (affine, weights, prediction) and keeps it until
// Discard(); the pointer stays valid until then.
class MotionCandidates {
 public:
  virtual ~MotionCandidates() = default;
  virtual StatusOr<MotionCandidate*> At(int qat) = 0;
  // The coder will not ask for this qAT again (frees its prediction).
  virtual void Discard(int qat) = 0;
  // Whether Restore works: a coder may then free a candidate's residual
  // that it may need again.
  virtual bool CanRestore() const { return false; }
  // Makes the residual of a qAT already given (At) again if it was freed:
  // the same doubles, the candidate at the same address.
  virtual Status Restore(int qat) {
    return InternalError("motion candidates: qAT " + std::to_string(qat) + " cannot be restored");
  }
  // *x -= the residual of a qAT already given (At), value by value, without
  // making the residual whole (when CanRestore): the values of x minus the
  // residual Restore would make, bit for bit. x is (F-1) x 3V.
  virtual Status SubtractResidual(int qat, SignalBlock* x) {
    (void)x;
    return InternalError("motion candidates: qAT " + std::to_string(qat) + " cannot be made again");
  }
};

// One candidate offered at every qAT (a coder without a motion model in
// famc_encoder.cc; tests that hand a coder a residual of their own).
class FixedMotionCandidates final : public MotionCandidates {
 public:
  explicit FixedMotionCandidates(MotionCandidate candidate) : candidate_(std::move(candidate)) {}
  StatusOr<MotionCandidate*> At(int qat) override {
    candidate_.qat = qat;
    return &candidate_;
  }
  void Discard(int) override {}

 private:
  MotionCandidate candidate_;
};

// What the encoder chose: the qAT the stream carries and the residual coded
// against the motion at that qAT (empty when F = 1).
struct ResidualChoice {
  int qat = 0;
  ResidualEncoding encoding;
};

class ResidualEncoder {
 public:
  virtual ~ResidualEncoder() = default;
  // True: codes the skinning residuals (the pipeline runs the motion
  // model). False: codes x_t - decoded frame 0, with no motion side
  // information at all (ld with skinning = 0).
  virtual bool UsesMotionModel() const { return true; }
  // The skinning-weight bits when the user gives none (qWeights = 0).
  virtual int MatchedQweights() const { return 16; }
  // Codes the residual. `qat_option` is the user's qAT (0 = the coder
  // chooses). Without a motion model (UsesMotionModel false) `motion`
  // offers only the static prediction, at any qAT, with side_bytes of the
  // header and framing only, and ctx.partition is nullptr.
  // Errors are real failures (bad input, a target that nothing fits).
  virtual StatusOr<ResidualChoice> Encode(const ResidualContext& ctx, int qat_option,
                                          MotionCandidates& motion) const = 0;

  // For motion=rdo's search (codec/pipeline/famc_encoder.cc), which tries
  // several motion candidates and keeps one by its cost: codes the residual
  // against the candidate at `qat` only, with no rate control of its own.
  // A rate-targeted coder answers BudgetShortfall where its target cannot
  // be met (Encode would fail); the default is Encode(ctx, qat, motion).
  using CodedOrShortfall = std::variant<ResidualChoice, BudgetShortfall>;
  virtual StatusOr<CodedOrShortfall> EncodeAt(const ResidualContext& ctx, int qat, MotionCandidates& motion) const;
  // ResidualEncoding::step of coding `residual` ((F-1) x 3V), found without
  // coding it; 0 when the coder has no such step (motion=rdo then codes the
  // residual once to measure its error instead).
  virtual double QuantizerStep(const SignalBlock& residual) const {
    (void)residual;
    return 0;
  }
  // Whether the coder meets a rate target: the search then keeps the least
  // error among the candidates that meet it, instead of the least
  // Lagrangian cost.
  virtual bool RateTargeted() const { return false; }
  // Whether Encode asks MotionCandidates::At for one qAT only (the
  // fixed-quantization coders): the pipeline may then free, once that
  // candidate is made, what only another one would need (the motion
  // model's target, a copy of the animation). Never asked by EncodeAt.
  virtual bool CodesOneCandidate() const { return false; }
};

class ResidualDecoder {
 public:
  virtual ~ResidualDecoder() = default;
  // As ResidualEncoder::UsesMotionModel, read from the stream header's
  // parameters (the only decoder input outside the chunks).
  virtual bool UsesMotionModel() const { return true; }
  // Whether `partial` may be other than the default.
  virtual bool DecodesPartially() const { return false; }
  // Rebuilds the (F-1) x 3V block from the residual chunk's payload (F >= 2).
  // Errors are kCorruptStream prefixed with `where` (the chunk).
  virtual StatusOr<SignalBlock> Decode(std::span<const uint8_t> payload, const ResidualContext& ctx,
                                       const std::string& where, const PartialDecode& partial) const = 0;
};

// The fixed-quantization coders' Encode (dct, lift, ld): the motion at the
// user's qAT or at the coder's matched one, then one coding of the residual.
class QuantizedResidualEncoder : public ResidualEncoder {
 public:
  StatusOr<ResidualChoice> Encode(const ResidualContext& ctx, int qat_option, MotionCandidates& motion) const final;
  bool CodesOneCandidate() const final { return true; }

 protected:
  // The qAT matched to the residual quantization (famc_shared.h: the affine
  // noise should stay below the residual's).
  virtual int MatchedQat() const = 0;
  // Codes a (F-1) x 3V block, F >= 2.
  virtual StatusOr<ResidualEncoding> EncodeBlock(const SignalBlock& residual, const ResidualContext& ctx) const = 0;
  // The same bytes when nothing reads the block afterwards
  // (!ctx.reconstruction): the coder may transform or free the block (the
  // candidate's own) and leave the reconstruction empty. The default codes
  // it as EncodeBlock does.
  virtual StatusOr<ResidualEncoding> EncodeBlockInPlace(SignalBlock& residual, const ResidualContext& ctx) const {
    return EncodeBlock(residual, ctx);
  }
};

}  // namespace famc
