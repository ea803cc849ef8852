// End-to-end tests of the famcbench binary (FAMC_CLI_PATH): each test writes
// small synthetic inputs into a fresh temporary folder and runs the real
// command with stdout/stderr redirected to files.
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "famc_test_paths.h"

namespace fs = std::filesystem;

namespace {

struct RunResult {
  int exit_status = -1;
  std::string out;
  std::string err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh temporary folder, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "famc_cli_XXXXXX").string();
    REQUIRE(::mkdtemp(tmpl.data()) != nullptr);
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }
  // Names of every entry in the folder (to prove nothing was left behind).
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path path_;
};

// Runs `famcbench <args>` inside `dir` (paths in args are relative to it).
RunResult Run(const TempDir& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir.path().string() + "' && '" FAMC_CLI_PATH "' " + args + " > .stdout 2> .stderr";
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.exit_status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = Slurp(dir.path() / ".stdout");
  r.err = Slurp(dir.path() / ".stderr");
  fs::remove(dir.path() / ".stdout");
  fs::remove(dir.path() / ".stderr");
  return r;
}

// Frames x vertices of a smooth synthetic motion; coordinates are float32
// exact only after rounding (the writers below store float32).
std::vector<float> MakePositions(int F, int V) {
  std::vector<float> p;
  for (int f = 0; f < F; ++f)
    for (int v = 0; v < V; ++v) {
      p.push_back(static_cast<float>(0.1 * v + 0.02 * f));
      p.push_back(static_cast<float>(std::sin(0.5 * v + 0.3 * f)));
      p.push_back(static_cast<float>(1.0 / 3.0 + 0.05 * (v % 2) - 0.01 * f));
    }
  return p;
}

void PutLE(std::string* s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>(v >> (8 * i)));
}
void PutBE(std::string* s, uint32_t v) {
  for (int i = 3; i >= 0; --i) s->push_back(static_cast<char>(v >> (8 * i)));
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// PC2 (DESIGN.md §3): 32-byte header then samples x points x 3 float32.
std::string Pc2Bytes(int F, int V, const std::vector<float>& pos, const char* magic = "POINTCACHE2") {
  std::string s(magic, 11);
  s.push_back('\0');
  PutLE(&s, 1);
  PutLE(&s, static_cast<uint32_t>(V));
  PutLE(&s, std::bit_cast<uint32_t>(0.0f));
  PutLE(&s, std::bit_cast<uint32_t>(1.0f));
  PutLE(&s, static_cast<uint32_t>(F));
  for (float x : pos) PutLE(&s, std::bit_cast<uint32_t>(x));
  return s;
}

// MDD: big-endian F, V, F times, then frames; `rest_block` adds the extra
// rest-pose block of old Blender exporters.
std::string MddBytes(int F, int V, const std::vector<float>& pos, bool rest_block) {
  std::string s;
  PutBE(&s, static_cast<uint32_t>(F));
  PutBE(&s, static_cast<uint32_t>(V));
  for (int f = 0; f < F; ++f) PutBE(&s, std::bit_cast<uint32_t>(static_cast<float>(f) / 25.0f));
  if (rest_block)
    for (int i = 0; i < 3 * V; ++i) PutBE(&s, std::bit_cast<uint32_t>(pos[static_cast<size_t>(i)]));
  for (float x : pos) PutBE(&s, std::bit_cast<uint32_t>(x));
  return s;
}

// One OBJ frame; `faces` are 1-based OBJ index triples.
std::string ObjText(const float* xyz, int V, const std::vector<std::array<int, 3>>& faces) {
  std::ostringstream s;
  s.precision(9);
  for (int v = 0; v < V; ++v) s << "v " << xyz[3 * v] << " " << xyz[3 * v + 1] << " " << xyz[3 * v + 2] << "\n";
  for (const auto& f : faces) s << "f " << f[0] << " " << f[1] << " " << f[2] << "\n";
  return s.str();
}

std::vector<std::array<int, 3>> StripFaces(int V) {
  std::vector<std::array<int, 3>> faces;
  for (int i = 1; i + 2 <= V; ++i) faces.push_back({i, i + 1, i + 2});
  return faces;
}

constexpr int kF = 4;
constexpr int kV = 6;

// Writes in.pc2 and mesh.obj (the strip's triangles) into `dir`.
void WritePc2WithMesh(const TempDir& dir) {
  const auto pos = MakePositions(kF, kV);
  WriteFile(dir / "in.pc2", Pc2Bytes(kF, kV, pos));
  WriteFile(dir / "mesh.obj", ObjText(pos.data(), kV, StripFaces(kV)));
}

// Writes an OBJ sequence folder `name` with frames 1.obj .. F.obj.
void WriteObjSequence(const TempDir& dir, const std::string& name) {
  const auto pos = MakePositions(kF, kV);
  fs::create_directory(dir / name);
  for (int f = 0; f < kF; ++f)
    WriteFile(dir / (name + "/" + std::to_string(f + 1) + ".obj"),
              ObjText(pos.data() + 3 * kV * f, kV, StripFaces(kV)));
}

double JsonNumber(const std::string& text, const std::string& pointer) {
  const auto j = nlohmann::json::parse(text);
  return j.at(nlohmann::json::json_pointer(pointer)).get<double>();
}

// Runs a command that must fail on bad input: exit status 2, a message with
// every string of `must_name`, and no output: neither a new file nor a change
// to a pre-existing one at `output`.
void ExpectBadInput(const TempDir& dir, const std::string& args, const std::string& output,
                    const std::vector<std::string>& must_name) {
  INFO("famcbench " << args);
  const auto before = dir.Entries();
  RunResult r = Run(dir, args);
  INFO("stderr: " << r.err);
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::StartsWith("famcbench: error: "));
  for (const auto& s : must_name) CHECK_THAT(r.err, Catch::Contains(s));
  CHECK(dir.Entries() == before);  // no output, no temporary file left
  // Again with a pre-existing output file: it must be left unchanged.
  WriteFile(dir / output, "precious");
  r = Run(dir, args);
  CHECK(r.exit_status == 2);
  CHECK(Slurp(dir / output) == "precious");
  fs::remove(dir / output);
  CHECK(dir.Entries() == before);
}

}  // namespace

TEST_CASE("cli: encode, info, decode and metrics of a PC2 with the none coder", "[cli]") {
  TempDir dir;
  WritePc2WithMesh(dir);
  RunResult r = Run(dir, "encode in.pc2 -o s.famc --coder none --mesh mesh.obj --fps 30");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::StartsWith("s.famc: ") && Catch::Contains(" bytes, ") && Catch::Contains(" kbps") &&
                        Catch::Contains("coder none") && Catch::Contains("encode "));
  const auto stream_size = fs::file_size(dir / "s.famc");

  r = Run(dir, "info s.famc --json");
  REQUIRE(r.exit_status == 0);
  CHECK(JsonNumber(r.out, "/stream/num_vertices") == kV);
  CHECK(JsonNumber(r.out, "/stream/num_frames") == kF);
  CHECK(JsonNumber(r.out, "/stream/num_triangles") == kV - 2);
  CHECK(JsonNumber(r.out, "/stream/fps") == 30);
  CHECK(JsonNumber(r.out, "/rate/bytes") == stream_size);
  CHECK(JsonNumber(r.out, "/rate/bytes_by_chunk/residual") == 12.0 * kV * (kF - 1));
  CHECK(JsonNumber(r.out, "/rate/bytes_frame0") == 12.0 * kV + 12.0 * (kV - 2));
  // kbps = 8·(bytes − frame 0)·fps / (1024·F)
  CHECK(JsonNumber(r.out, "/rate/kbps") ==
        Approx(8.0 * (stream_size - 12.0 * kV - 12.0 * (kV - 2)) * 30 / (1024.0 * kF)));
  CHECK(nlohmann::json::parse(r.out)["stream"]["coder"] == "none");
  r = Run(dir, "info s.famc");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("stream.coder: none\n") &&
                        Catch::Contains("stream.chunks[2].type: raw_positions\n") &&
                        Catch::Contains("rate.kbps_with_frame0: "));

  r = Run(dir, "decode s.famc -o out.pc2");
  REQUIRE(r.exit_status == 0);
  // PC2 stores float32, so the none coder's round trip is exact.
  const std::string in = Slurp(dir / "in.pc2"), out = Slurp(dir / "out.pc2");
  REQUIRE(out.size() == in.size());
  CHECK(out.substr(32) == in.substr(32));

  r = Run(dir, "metrics in.pc2 s.famc --mesh mesh.obj --surface-step 0.05 --json");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK(JsonNumber(r.out, "/distortion/kg") < 1e-4);
  CHECK(JsonNumber(r.out, "/distortion/max_err") < 1e-6);
  CHECK(JsonNumber(r.out, "/distortion/da_surface") < 1e-6);
  CHECK(JsonNumber(r.out, "/rate/bytes") == stream_size);
  CHECK(nlohmann::json::parse(r.out)["distortion"]["per_frame_rmse"].size() == kF);
  r = Run(dir, "metrics in.pc2 out.pc2 --no-surface");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("distortion.kg: 0\n"));
}

TEST_CASE("cli: OBJ sequence through encode, decode to an OBJ pattern, convert and info", "[cli]") {
  TempDir dir;
  WriteObjSequence(dir, "seq");
  RunResult r = Run(dir, "info seq --json");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK(JsonNumber(r.out, "/animation/num_frames") == kF);
  CHECK(JsonNumber(r.out, "/animation/num_triangles") == kV - 2);
  CHECK(JsonNumber(r.out, "/animation/bbox_frame0/min/0") == 0.0);
  CHECK(JsonNumber(r.out, "/animation/diag0") > 0.5);
  REQUIRE(Run(dir, "encode seq -o s.famc --coder none").exit_status == 0);
  fs::create_directory(dir / "dec");
  r = Run(dir, "decode s.famc -o dec/f_%04d.obj");
  REQUIRE(r.exit_status == 0);
  CHECK(fs::exists(dir / "dec/f_0001.obj"));
  CHECK(fs::exists(dir / "dec/f_0004.obj"));
  r = Run(dir, "metrics seq dec --no-surface --json");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK(JsonNumber(r.out, "/distortion/kg") < 1e-4);

  REQUIRE(Run(dir, "convert seq a.mdd").exit_status == 0);
  REQUIRE(Run(dir, "convert a.mdd b.pc2").exit_status == 0);
  r = Run(dir, "metrics seq b.pc2 --no-surface --json");
  REQUIRE(r.exit_status == 0);
  CHECK(JsonNumber(r.out, "/distortion/kg") < 1e-4);
  r = Run(dir, "info b.pc2");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("animation.format: pc2\n") && Catch::Contains("animation.num_vertices: 6\n"));
}

TEST_CASE("cli: --help of every command explains its options", "[cli]") {
  TempDir dir;
  for (const char* cmd : {"info", "encode", "decode", "metrics", "convert"}) {
    const RunResult r = Run(dir, std::string(cmd) + " --help");
    INFO(cmd);
    CHECK(r.exit_status == 0);
    CHECK_THAT(r.out, Catch::Contains("Usage:"));
  }
  const RunResult r = Run(dir, "encode --help");
  CHECK_THAT(r.out, Catch::Contains("none: raw float32") && Catch::Contains("--mdd-skip-rest-block") &&
                        Catch::Contains("default"));
  CHECK_THAT(Run(dir, "metrics --help").out, Catch::Contains("default: 0.005"));
}

TEST_CASE("cli: bad PC2 inputs exit 2, name the file and write nothing", "[cli]") {
  TempDir dir;
  const auto pos = MakePositions(kF, kV);
  const std::string good = Pc2Bytes(kF, kV, pos);
  WriteFile(dir / "trunc.pc2", good.substr(0, good.size() - 7));
  WriteFile(dir / "long.pc2", good + std::string(12, '\0'));
  WriteFile(dir / "magic.pc2", Pc2Bytes(kF, kV, pos, "POINTCACHE3"));
  auto nan_pos = pos;
  nan_pos[3 * kV * 2 + 3 * 1 + 2] = std::numeric_limits<float>::quiet_NaN();  // frame 2, vertex 1
  WriteFile(dir / "nan.pc2", Pc2Bytes(kF, kV, nan_pos));

  ExpectBadInput(dir, "encode trunc.pc2 -o out.famc --coder none", "out.famc", {"trunc.pc2"});
  ExpectBadInput(dir, "encode long.pc2 -o out.famc --coder none", "out.famc", {"long.pc2"});
  ExpectBadInput(dir, "encode magic.pc2 -o out.famc --coder none", "out.famc", {"magic.pc2"});
  ExpectBadInput(dir, "encode nan.pc2 -o out.famc --coder none", "out.famc", {"nan.pc2", "frame 2"});
  ExpectBadInput(dir, "convert nan.pc2 out.mdd", "out.mdd", {"nan.pc2", "frame 2"});
}

TEST_CASE("cli: bad OBJ sequences exit 2, name the file and frame or line", "[cli]") {
  TempDir dir;
  const auto pos = MakePositions(kF, kV);
  auto write_seq = [&](const std::string& name) {
    fs::create_directory(dir / name);
    for (int f = 0; f < kF; ++f)
      WriteFile(dir / (name + "/" + std::to_string(f + 1) + ".obj"),
                ObjText(pos.data() + 3 * kV * f, kV, StripFaces(kV)));
  };
  write_seq("faces");
  auto other_faces = StripFaces(kV);
  other_faces[1] = {1, 3, 2};
  WriteFile(dir / "faces/3.obj", ObjText(pos.data() + 3 * kV * 2, kV, other_faces));
  write_seq("fewer");
  WriteFile(dir / "fewer/2.obj", ObjText(pos.data() + 3 * kV, kV - 1, StripFaces(kV - 1)));
  write_seq("range");
  auto bad_index = StripFaces(kV);
  bad_index.push_back({1, 2, 9});
  WriteFile(dir / "range/1.obj", ObjText(pos.data(), kV, bad_index));
  fs::create_directory(dir / "empty");

  ExpectBadInput(dir, "encode faces -o out.famc --coder none", "out.famc", {"3.obj", "face"});
  ExpectBadInput(dir, "encode fewer -o out.famc --coder none", "out.famc", {"2.obj"});
  ExpectBadInput(dir, "convert range out.pc2", "out.pc2", {"1.obj", "line"});
  ExpectBadInput(dir, "encode empty -o out.famc --coder none", "out.famc", {"empty"});
}

TEST_CASE("cli: MDD with the extra rest-pose block is refused unless asked for", "[cli]") {
  TempDir dir;
  const auto pos = MakePositions(kF, kV);
  WriteFile(dir / "rest.mdd", MddBytes(kF, kV, pos, true));
  ExpectBadInput(dir, "encode rest.mdd -o out.famc --coder none", "out.famc", {"rest.mdd", "rest"});
  const RunResult r = Run(dir, "encode rest.mdd -o out.famc --coder none --mdd-skip-rest-block");
  INFO(r.err);
  CHECK(r.exit_status == 0);
  const RunResult info = Run(dir, "info out.famc --json");
  REQUIRE(info.exit_status == 0);
  CHECK(JsonNumber(info.out, "/stream/num_frames") == kF);
}

TEST_CASE("cli: corrupt or truncated famc streams exit 2 and write nothing", "[cli]") {
  TempDir dir;
  WritePc2WithMesh(dir);
  REQUIRE(Run(dir, "encode in.pc2 -o s.famc --coder none").exit_status == 0);
  std::string bytes = Slurp(dir / "s.famc");
  std::string corrupt = bytes;
  corrupt[corrupt.size() / 2] ^= 0x5A;
  WriteFile(dir / "corrupt.famc", corrupt);
  WriteFile(dir / "short.famc", bytes.substr(0, bytes.size() - 10));
  WriteFile(dir / "notfamc.famc", "hello, world");
  fs::remove(dir / "s.famc");

  ExpectBadInput(dir, "decode corrupt.famc -o out.pc2", "out.pc2", {"corrupt.famc", "CRC mismatch"});
  ExpectBadInput(dir, "decode short.famc -o out.pc2", "out.pc2", {"short.famc", "chunk"});
  ExpectBadInput(dir, "decode notfamc.famc -o out.pc2", "out.pc2", {"notfamc.famc", "bad magic"});
  ExpectBadInput(dir, "convert short.famc out.mdd", "out.mdd", {"short.famc"});
  CHECK(Run(dir, "info corrupt.famc").exit_status == 2);
  CHECK(Run(dir, "metrics in.pc2 corrupt.famc").exit_status == 2);
}

TEST_CASE("cli: a stream above --max-vertex-frames exits 2 naming the file and the limit", "[cli]") {
  TempDir dir;
  WritePc2WithMesh(dir);
  REQUIRE(Run(dir, "encode in.pc2 -o s.famc --coder none --mesh mesh.obj").exit_status == 0);  // V x F = 24
  const std::string below = " --max-vertex-frames " + std::to_string(kV * kF - 1);
  const std::vector<std::string> names = {"s.famc: header declares V x F = 6 x 4 = 24", "decoding limit of 23",
                                          "--max-vertex-frames"};
  // Every command that decodes a file has the option.
  ExpectBadInput(dir, "decode s.famc -o out.pc2" + below, "out.pc2", names);
  ExpectBadInput(dir, "convert s.famc out.mdd" + below, "out.mdd", names);
  ExpectBadInput(dir, "encode s.famc -o again.famc --coder none" + below, "again.famc", names);
  RunResult r = Run(dir, "metrics in.pc2 s.famc --mesh mesh.obj --no-surface" + below);
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains(names[0]));
  r = Run(dir, "metrics s.famc in.pc2 --no-surface" + below);
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains(names[0]));
  // At the stream's own size, and by default, it decodes.
  CHECK(Run(dir, "decode s.famc -o out.pc2 --max-vertex-frames 24").exit_status == 0);
  CHECK(Run(dir, "metrics in.pc2 s.famc --mesh mesh.obj --no-surface --max-vertex-frames 24").exit_status == 0);
  CHECK(Run(dir, "decode s.famc -o out2.pc2").exit_status == 0);
  // Outside [1, 2^28]: a usage error naming the option.
  for (const char* bad : {"0", "268435457"}) {
    r = Run(dir, std::string("decode s.famc -o out3.pc2 --max-vertex-frames ") + bad);
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains("--max-vertex-frames"));
  }
  r = Run(dir, "decode --help");
  CHECK_THAT(r.out, Catch::Contains("--max-vertex-frames") && Catch::Contains("33554432"));
}

TEST_CASE("cli: unknown coder name and unknown --set key exit 2 naming them", "[cli]") {
  TempDir dir;
  WritePc2WithMesh(dir);
  ExpectBadInput(dir, "encode in.pc2 -o out.famc --coder lifty", "out.famc",
                 {"unknown coder 'lifty'", "known coders: none"});
  ExpectBadInput(dir, "encode in.pc2 -o out.famc --coder none --set qCoord=8", "out.famc",
                 {"unknown parameter 'qCoord'"});
  ExpectBadInput(dir, "encode in.pc2 -o out.famc --coder none --set qCoord", "out.famc",
                 {"'qCoord' is not of the form key=value"});
  ExpectBadInput(dir, "encode in.pc2 -o out.pc2 --coder none", "out.pc2", {"out.pc2", ".famc"});
  ExpectBadInput(dir, "metrics in.pc2 in.pc2 --surface-step 7", "nothing", {"surface_step_fraction"});
}

TEST_CASE("cli: encode --partition uses the given motion partition, bad files exit 2", "[cli]") {
  TempDir dir;
  WritePc2WithMesh(dir);
  std::string two, short_file, bad;
  for (int v = 0; v < kV; ++v) two += std::to_string(v < kV / 2 ? 0 : 5) + "\n";
  for (int v = 0; v + 1 < kV; ++v) short_file += "0\n";
  for (int v = 0; v < kV; ++v) {
    bad += v == 3 ? "x" : "0";
    bad += '\n';
  }
  WriteFile(dir / "two.txt", two);
  WriteFile(dir / "short.txt", short_file);
  WriteFile(dir / "bad.txt", bad);
  RunResult r = Run(dir, "encode in.pc2 --mesh mesh.obj -o given.famc --coder lift --partition two.txt");
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_status == 0);
  r = Run(dir, "encode in.pc2 --mesh mesh.obj -o own.famc --coder lift --set clusters=1");
  REQUIRE(r.exit_status == 0);
  CHECK(Slurp(dir / "given.famc") != Slurp(dir / "own.famc"));
  REQUIRE(Run(dir, "decode given.famc -o given.pc2").exit_status == 0);
  for (const char* f : {"given.famc", "own.famc", "given.pc2"}) fs::remove(dir / f);

  ExpectBadInput(dir, "encode in.pc2 --mesh mesh.obj -o out.famc --coder lift --partition short.txt", "out.famc",
                 {"short.txt"});
  ExpectBadInput(dir, "encode in.pc2 --mesh mesh.obj -o out.famc --coder dct --partition bad.txt", "out.famc",
                 {"bad.txt", "line 4"});
  ExpectBadInput(dir, "encode in.pc2 --mesh mesh.obj -o out.famc --coder lift --partition nofile.txt", "out.famc",
                 {"nofile.txt"});
  ExpectBadInput(dir, "encode in.pc2 -o out.famc --coder none --partition two.txt", "out.famc",
                 {"coder 'none' has no motion partition"});
}

TEST_CASE("cli: decode --ld-layers and --ld-ip-only give valid partial decodes of an ld stream", "[cli][data]") {
  TempDir dir;
  const std::string faerie = FAMC_DATA_DIR "/faerie/faerie.md2";
  RunResult r = Run(dir, "encode '" + faerie + "' -o ld.famc --coder ld --set qLD=7 --set ldLayers=4");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  REQUIRE(Run(dir, "decode ld.famc -o full.pc2").exit_status == 0);
  double last = 1e300;
  for (int layers = 1; layers <= 4; ++layers) {
    INFO("layers " << layers);
    std::string out = "l";  // += : GCC 12's -Wrestrict misfires on "l" + to_string(...)
    out += std::to_string(layers);
    out += ".pc2";
    r = Run(dir, "decode ld.famc -o " + out + " --ld-layers " + std::to_string(layers));
    INFO(r.err);
    REQUIRE(r.exit_status == 0);
    r = Run(dir, "metrics '" + faerie + "' " + out + " --no-surface --json");
    REQUIRE(r.exit_status == 0);
    const double rmse = JsonNumber(r.out, "/distortion/rmse");
    CHECK(rmse < last);
    last = rmse;
  }
  r = Run(dir, "decode ld.famc -o ip.pc2 --ld-ip-only");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  r = Run(dir, "metrics '" + faerie + "' ip.pc2 --no-surface --json");
  REQUIRE(r.exit_status == 0);
  CHECK(std::isfinite(JsonNumber(r.out, "/distortion/rmse")));
  // A stream without layers refuses the option, writing nothing.
  REQUIRE(Run(dir, "encode '" + faerie + "' -o lift.famc --coder lift").exit_status == 0);
  ExpectBadInput(dir, "decode lift.famc -o p.pc2 --ld-layers 2", "p.pc2", {"--ld-layers", "lift"});
}
