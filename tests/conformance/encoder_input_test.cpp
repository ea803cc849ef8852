// What every registered coder does with input it cannot represent or that
// sits at the edge of the float32 range (issue 19, "hostile input"): the
// pipeline's Encode refuses non-finite and beyond-float32 coordinates for
// every coder (kInvalidArgument naming the frame and the vertex), and a
// valid animation at 1e25 or 1e38 either encodes to a stream that decodes
// to the encoder's reconstruction, close to the input, or is refused with a
// kInvalidArgument that says why. Never a crash, never a stream the coder's
// own decoder rejects.
#include <cfloat>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/metrics/distortion.h"
#include "codec/pipeline/pipeline.h"
#include "tests/conformance/conformance_registry.h"
#include "tests/conformance/test_clip.h"

namespace famc {
namespace {

// A 6 x 6 grid of unit size (36 vertices, 50 triangles) moving over 5
// frames, every coordinate multiplied by `scale`.
Animation MovingGrid(double scale) {
  constexpr int kSide = 6, kFrames = 5;
  Animation a(kFrames, kSide * kSide);
  for (int f = 0; f < kFrames; ++f)
    for (int j = 0; j < kSide; ++j)
      for (int i = 0; i < kSide; ++i) {
        const double x = (i + 0.1 * f + 0.05 * std::sin(i + f)) / kSide;
        const double y = (j + 0.2 * std::sin(0.5 * f + i)) / kSide;
        const double z = 0.3 * std::cos(0.7 * i + 0.3 * j + 0.4 * f);
        a.vertex(f, j * kSide + i) = Eigen::Vector3d(x, y, z) * scale;
      }
  TriangleMatrix t((kSide - 1) * (kSide - 1) * 2, 3);
  int n = 0;
  for (int j = 0; j + 1 < kSide; ++j)
    for (int i = 0; i + 1 < kSide; ++i) {
      const int v = j * kSide + i;
      t.row(n++) << v, v + 1, v + kSide + 1;
      t.row(n++) << v, v + kSide + 1, v + kSide;
    }
  a.set_triangles(std::move(t));
  a.mutable_metadata().fps = 25;
  return a;
}

// The settings to try for `name`: its TestSettings, and for a coder with a
// `target_bpvf` the targets 100 and 300 bpvf too (the pca encoder once
// crashed at both on a grid near 1e25).
std::vector<std::vector<CoderParamValue>> SettingsToTry(const std::string& name) {
  const std::unique_ptr<Coder> probe = testing::ConfiguredCoder(name);
  std::vector<std::vector<CoderParamValue>> out = {probe->TestSettings()};
  for (const ParamInfo& p : probe->Params()) {
    if (p.key != "target_bpvf") continue;
    for (const char* bpvf : {"100", "300"}) {
      std::vector<CoderParamValue> s = probe->TestSettings();
      for (CoderParamValue& v : s)
        if (v.key == "target_bpvf") v.value = bpvf;
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace

TEST_CASE("encoder input: every coder refuses non-finite or beyond-float32 coordinates, naming frame and vertex",
          "[conformance]") {
  const double kBad[] = {1e39, -1e39, 1e308, std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()};
  for (const std::string& name : testing::ConformanceRegistry().Names()) {
    const std::unique_ptr<Coder> coder = testing::ConfiguredCoder(name);
    for (const double bad : kBad) {
      INFO("coder " << name << ", coordinate " << bad);
      Animation a = testing::ConformanceClip();
      a.mutable_metadata().source = "bad.pc2";
      a.vertex(3, 5)[1] = bad;
      auto enc = Encode(a, *coder);
      REQUIRE_FALSE(enc.ok());
      CHECK(enc.status().code() == StatusCode::kInvalidArgument);
      CHECK(enc.status().message().rfind("bad.pc2: frame 3, vertex 5: coordinate", 0) == 0);
    }
    // The largest float32 itself passes the check; the coder then encodes
    // a stream it decodes, or says why it cannot.
    INFO("coder " << name << ", coordinate FLT_MAX");
    Animation edge = testing::ConformanceClip();
    edge.vertex(3, 5)[1] = FLT_MAX;
    auto enc = Encode(edge, *coder);
    if (enc.ok()) {
      CHECK(Decode(enc->bytes, name + ".famc", testing::ConformanceRegistry()).ok());
    } else {
      CHECK(enc.status().code() == StatusCode::kInvalidArgument);
      CHECK(enc.status().message().find("does not fit in float32") == std::string::npos);
    }
  }
}

TEST_CASE("encoder input: a valid grid at 1e25 or 1e38 encodes and decodes with every coder, or is refused cleanly",
          "[conformance]") {
  DistortionOptions no_surface;
  no_surface.surface = false;
  for (const double scale : {1e25, 1e38}) {
    const Animation grid = MovingGrid(scale);
    for (const std::string& name : testing::ConformanceRegistry().Names()) {
      for (const std::vector<CoderParamValue>& settings : SettingsToTry(name)) {
        auto coder = testing::ConformanceRegistry().Create(name, settings);
        REQUIRE(coder.ok());
        INFO("scale " << scale << ", coder " << (*coder)->Descriptor());
        auto enc = Encode(grid, **coder);
        if (!enc.ok()) {
          CHECK(enc.status().code() == StatusCode::kInvalidArgument);
          CHECK_FALSE(enc.status().message().empty());
          continue;
        }
        auto dec = Decode(enc->bytes, name + ".famc", testing::ConformanceRegistry());
        REQUIRE(dec.ok());
        CHECK(dec->positions() == enc->reconstruction.positions());
        auto error = ComputeDistortion(grid, *dec, no_surface);
        REQUIRE(error.ok());
        // Every coder's test settings keep the peak error far below 2 % of
        // the diagonal on this grid at scale 1.
        CHECK(error->max_err < 0.02 * error->diag0);
      }
    }
  }
}

}  // namespace famc
