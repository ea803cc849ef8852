// Test helpers of tests/codec/io: a fresh temporary folder per test, small
// synthetic animations, raw file writers for hand-made (bad) fixtures.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/core/byte_io.h"
#include "codec/mesh/animation.h"

namespace famc::testing {

// A folder created empty for one test and removed (with its contents) after it.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("famc_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  // Path of `name` inside the folder.
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }
  // Names of every entry in the folder (hidden temporaries included), sorted.
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

inline void WriteBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  REQUIRE(out.good());
}

// F frames of a 5-vertex, 3-triangle patch moving along x. Every coordinate is
// a multiple of 1/8, so float32 holds it exactly (PC2/MDD round trips).
inline Animation SmallAnimation(int num_frames = 4) {
  const int num_vertices = 5;
  Animation a(num_frames, num_vertices);
  for (int f = 0; f < num_frames; ++f) {
    for (int v = 0; v < num_vertices; ++v) {
      a.vertex(f, v) = Eigen::Vector3d(v + 0.125 * f, (v % 2) - 0.5 * f, -0.25 * v + 3);
    }
  }
  TriangleMatrix t(3, 3);
  t << 0, 1, 2,  //
      1, 3, 2,   //
      2, 3, 4;
  a.set_triangles(t);
  return a;
}

// Fails the test with a clear message when a data folder is missing (the test
// script fetches the data first: scripts/fetch-data.sh).
inline void RequireData(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    FAIL("test data " << path << " is missing: run scripts/fetch-data.sh");
  }
}

}  // namespace famc::testing
