// Writes the seed corpora and the stream dictionary of the fuzz targets
// (docs/fuzzing.md) into a folder, one subfolder per target, from real
// encodes and the project's own writers. Run through
// scripts/make-fuzz-corpus.sh, which adds the config and results seeds (a
// real sweep) and replaces fuzz/corpus/.
//
//   famc_make_fuzz_seeds OUT_DIR
//
// Streams: every registered coder, at its TestSettings() and at its defaults
// (and at its TestSettings() with each variant of tests/conformance/variants.h
// too: motion=rdo, pca's prediction=levels),
// on the conformance clip (192 vertices, 12 frames), on a tiny tube (24
// vertices, 4 frames) and on the clip's first frame alone; the `payload-NAME`
// corpora hold the tiny and one-frame streams behind the control byte of
// payload_fuzz.cc. Readers: the first 3 frames of the clip as PC2,
// MDD, an OBJ sequence and a hand-laid MD2 (there is no MD2 writer).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "codec/core/file_io.h"
#include "codec/io/gltf.h"
#include "codec/io/mdd.h"
#include "codec/io/obj_sequence.h"
#include "codec/io/pc2.h"
#include "codec/io/ply.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "tests/conformance/test_clip.h"
#include "tests/conformance/variants.h"

namespace {

using famc::Animation;
using famc::Status;

Animation FirstFrames(const Animation& a, int frames) {
  return Animation(a.positions().topRows(frames), a.triangles(), a.metadata());
}

Status Put(const std::string& dir, const std::string& name, std::span<const uint8_t> bytes) {
  std::filesystem::create_directories(dir);
  return famc::WriteFileAtomic(dir + "/" + name, bytes);
}
Status Put(const std::string& dir, const std::string& name, const std::string& text) {
  return Put(dir, name, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

void PutI32(std::vector<uint8_t>* out, int32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(static_cast<uint32_t>(v) >> (8 * i)));
}
void PutF32(std::vector<uint8_t>* out, float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  PutI32(out, static_cast<int32_t>(u));
}

// An MD2 file of the animation (layout in codec/io/md2.h): one texture
// coordinate, positions quantized to 8 bits per frame.
std::vector<uint8_t> Md2Bytes(const Animation& a) {
  const int v = a.num_vertices(), t = a.num_triangles(), f = a.num_frames();
  const int frame_size = 40 + 4 * v;
  const int ofs_st = 68, ofs_tris = ofs_st + 4, ofs_frames = ofs_tris + 12 * t, ofs_end = ofs_frames + frame_size * f;
  std::vector<uint8_t> out = {'I', 'D', 'P', '2'};
  for (int32_t field :
       {8, 64, 64, frame_size, 0, v, 1, t, 0, f, ofs_st, ofs_st, ofs_tris, ofs_frames, ofs_end, ofs_end}) {
    PutI32(&out, field);
  }
  PutI32(&out, 0);  // st: s = t = 0 (uint16 each)
  for (int i = 0; i < t; ++i) {
    for (int k = 0; k < 3; ++k) out.push_back(a.triangles()(i, k) & 0xff), out.push_back(a.triangles()(i, k) >> 8);
    for (int k = 0; k < 6; ++k) out.push_back(0);
  }
  for (int fr = 0; fr < f; ++fr) {
    const auto frame = a.frame(fr);
    const Eigen::Vector3d lo = frame.colwise().minCoeff(), hi = frame.colwise().maxCoeff();
    const Eigen::Vector3d scale = ((hi - lo) / 255.0).cwiseMax(1e-9);
    for (int k = 0; k < 3; ++k) PutF32(&out, static_cast<float>(scale[k]));
    for (int k = 0; k < 3; ++k) PutF32(&out, static_cast<float>(lo[k]));
    const std::string name = "frame" + std::to_string(fr);
    for (int k = 0; k < 16; ++k) out.push_back(k < static_cast<int>(name.size()) ? name[k] : 0);
    for (int i = 0; i < v; ++i) {
      for (int k = 0; k < 3; ++k) out.push_back(static_cast<uint8_t>(std::lround((frame(i, k) - lo[k]) / scale[k])));
      out.push_back(0);
    }
  }
  return out;
}

bool HasParam(const famc::Coder& coder, const std::string& key) {
  for (const famc::ParamInfo& p : coder.Params())
    if (p.key == key) return true;
  return false;
}

// libFuzzer dictionary line: "\xNN" escapes for anything not plain printable.
std::string DictEntry(const std::string& word) {
  std::string out = "\"";
  for (unsigned char c : word) {
    if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out + "\"\n";
}

Status Run(const std::string& out) {
  using namespace famc;
  const CoderRegistry& registry = CoderRegistry::Builtin();
  const Animation clip = testing::ConformanceClip();
  const Animation one_frame = FirstFrames(clip, 1);
  // The payload seeds are small so that the fuzzer runs fast: a decode costs
  // in proportion to V x F (the clip's 2304 vertex-frames take ~15 ms under
  // the sanitizers and the coverage instrumentation, this one ~1 ms).
  testing::Tube tiny_tube;
  tiny_tube.around = 4;
  tiny_tube.along = 6;
  std::vector<int32_t> labels;
  Animation tiny_clip = testing::PiecewiseAffineTube(tiny_tube, /*parts=*/2, /*frames=*/4, /*affine=*/true, &labels);
  tiny_clip.mutable_metadata().fps = 25;
  const Animation& tiny = tiny_clip;
  std::set<std::string> words = {"FAMC"};
  for (const std::string& name : registry.StreamCoderNames()) {
    ASSIGN_OR_RETURN(const std::unique_ptr<Coder> probe, registry.Create(name));
    words.insert(name);
    for (const ParamInfo& p : probe->Params()) words.insert(p.key);
    std::vector<std::vector<CoderParamValue>> settings = {probe->TestSettings(), {}};
    // Each variant's layouts (motion=rdo: the referenced affine chunk;
    // prediction=levels: pca's version-2 payload).
    for (const testing::CoderVariant& v : testing::CoderVariants(*probe)) {
      settings.push_back(probe->TestSettings());
      settings.back().push_back({v.key, v.value});
    }
    int n = 0;
    for (const auto& setting : settings) {
      ASSIGN_OR_RETURN(const std::unique_ptr<Coder> coder, registry.Create(name, setting));
      for (const Animation* input : {&clip, &tiny, &one_frame}) {
        auto enc = Encode(*input, *coder);
        if (!enc.ok() && HasParam(*coder, "target_bpvf")) {  // a rate target too low for this input: a high one
          auto with_target = setting;
          with_target.push_back(ParseKeyValue("target_bpvf=400").value());
          ASSIGN_OR_RETURN(const std::unique_ptr<Coder> targeted, registry.Create(name, with_target));
          enc = Encode(*input, *targeted);
        }
        if (!enc.ok()) {  // e.g. a rate target the one-frame clip cannot meet: no seed, said
          std::cout << name << ": no seed for " << coder->Descriptor() << " on " << input->num_frames()
                    << " frame(s): " << enc.status().message() << "\n";
          continue;
        }
        const std::string file = name + "-" + std::to_string(n++) + ".famc";
        RETURN_IF_ERROR(Put(out + "/stream", file, enc->bytes));
        if (input == &clip) continue;  // the whole clip seeds `stream` only
        std::vector<uint8_t> payload = {0};
        payload.insert(payload.end(), enc->bytes.begin(), enc->bytes.end());
        RETURN_IF_ERROR(Put(out + "/payload-" + name, file, payload));
        if (name == "ld") {  // the partial decodes: I/P only, first layer
          payload[0] = 0x03;
          RETURN_IF_ERROR(Put(out + "/payload-" + name, "partial-" + file, payload));
        }
      }
    }
  }
  std::string dict = "# Coder names, parameter keys and the magic (fuzz/make_seeds.cc).\n";
  for (const std::string& w : words) dict += DictEntry(w);
  for (uint8_t type = 1; type < kChunkTypeEnd; ++type) dict += DictEntry(std::string(1, static_cast<char>(type)));
  RETURN_IF_ERROR(Put(out + "/dict", "stream.dict", dict));

  const Animation small = FirstFrames(clip, 3);
  ASSIGN_OR_RETURN(const std::vector<uint8_t> pc2, EncodePc2(small, "seed.pc2"));
  RETURN_IF_ERROR(Put(out + "/pc2", "clip3.pc2", pc2));
  ASSIGN_OR_RETURN(const std::vector<uint8_t> mdd, EncodeMdd(small, "seed.mdd"));
  RETURN_IF_ERROR(Put(out + "/mdd", "clip3.mdd", mdd));
  RETURN_IF_ERROR(Put(out + "/md2", "clip3.md2", Md2Bytes(small)));
  // glTF: the .glb writer's morph-target animation (scripts/make-fuzz-corpus.sh
  // adds a skinned .gltf of assimp-testmodels); PLY: one frame, both encodings.
  ASSIGN_OR_RETURN(const std::vector<uint8_t> glb, EncodeGlb(small, "seed.glb"));
  RETURN_IF_ERROR(Put(out + "/gltf", "clip3.glb", glb));
  for (const bool ascii : {true, false}) {
    const std::string ply = FormatPlyFrame(small, 0, ascii);
    RETURN_IF_ERROR(Put(out + "/ply", ascii ? "clip-ascii.ply" : "clip-binary.ply", ply));
  }
  std::string obj;
  for (int f = 0; f < small.num_frames(); ++f) obj += (f ? "#famc-frame\n" : "") + FormatObjFrame(small, f);
  RETURN_IF_ERROR(Put(out + "/obj", "clip3.txt", obj));
  RETURN_IF_ERROR(Put(out + "/obj", "quads.txt",
                      "# a quad with texture and normal indices\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\n"
                      "vn 0 0 1\nf 1/1/1 2/1/1 3/1/1 4/1/1\n#famc-frame\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                      "f 1 2 3 4\n"));
  std::string partition(1, static_cast<char>(clip.num_vertices() - 1));
  for (int v = 0; v < clip.num_vertices(); ++v) partition += std::to_string(v * 3 / clip.num_vertices()) + "\n";
  RETURN_IF_ERROR(Put(out + "/partition", "three.txt", partition));
  // Two curves of kbps against KG error, the second 10 % cheaper.
  std::string csv = "\x01kbps,kg\n";
  std::string test = "kbps,kg\n";
  for (int i = 0; i < 6; ++i) {
    const double rate = 40 * std::pow(1.5, i), error = 0.5 * std::pow(0.6, i);
    csv += std::to_string(rate) + "," + std::to_string(error) + "\n";
    test += std::to_string(0.9 * rate) + "," + std::to_string(error) + "\n";
  }
  RETURN_IF_ERROR(Put(out + "/csv", "kg.csv", csv + "#famc-test\n" + test));
  // The input and config of the sweep whose results file seeds `results`
  // (run by scripts/make-fuzz-corpus.sh, which removes this folder).
  std::filesystem::create_directories(out + "/sweep/clip");
  RETURN_IF_ERROR(WriteObjSequence(clip, out + "/sweep/clip/frame_%d.obj"));
  RETURN_IF_ERROR(Put(out + "/sweep", "tiny.json", R"({
  "name": "fuzz-seed",
  "description": "The sweep whose results seed the results fuzz target (fuzz/make_seeds.cc).",
  "fps": 25,
  "threads": 1,
  "repetitions": 1,
  "metrics": {"surface": false},
  "anchor": "lift",
  "sequences": [{"name": "clip", "path": "clip", "frames": [0, 6]}],
  "coders": [
    {"coder": "lift", "ladder": {"qCoord": [5, 7]}},
    {"coder": "quant-zstd", "label": "zstd", "params": {"q": 8}}
  ]
}
)"));
  return Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: famc_make_fuzz_seeds OUT_DIR\n";
    return 2;
  }
  const famc::Status s = Run(argv[1]);
  if (!s.ok()) {
    std::cerr << "famc_make_fuzz_seeds: " << s.message() << "\n";
    return 1;
  }
  return 0;
}
