#include "codec/segmentation/motion_segmentation.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "bench/micro/synthetic_motion.h"
#include "codec/io/obj_sequence.h"
#include "codec/io/partition_file.h"
#include "codec/segmentation/affine_fit.h"
#include "famc_test_paths.h"

using namespace famc;

namespace {

std::string TempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "famc_segmentation_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string Lines(int count, const std::string& value = "0") {
  std::string s;
  for (int i = 0; i < count; ++i) s += value + "\n";
  return s;
}

// Chicken's first `frames` frames (the data that scripts/fetch-data.sh gets).
StatusOr<Animation> ChickenFirstFrames(size_t frames) {
  const std::string folder = FAMC_DATA_DIR "/chicken";
  if (!std::filesystem::exists(folder + "/1.obj")) {
    FAIL(folder << " is missing: run scripts/fetch-data.sh");
  }
  auto files = ListObjSequence(folder);
  REQUIRE(files.ok());
  files->resize(frames);
  return ReadObjFrames(*files, folder);
}

}  // namespace

TEST_CASE("motion_segmentation: rigid parts on a tube are recovered", "[segmentation]") {
  std::vector<int32_t> truth;
  const Animation anim = testing::PiecewiseAffineTube({}, 4, 24, /*affine=*/false, &truth);
  SegmentationOptions options;
  options.target_clusters = 4;
  const auto partition = SegmentMotion(anim, options);
  REQUIRE(partition.ok());
  REQUIRE(partition->num_clusters == 4);
  REQUIRE(partition->Validate("test").ok());
  CHECK(testing::AgreementFraction(truth, partition->cluster_of_vertex) >= 0.95);
  // The parts move exactly affinely: the partition's fit is at the ridge's noise.
  const auto rmse = PartitionFitRmse(anim, *partition, 1e-12);
  REQUIRE(rmse.ok());
  CHECK(*rmse < 1e-3);
}

TEST_CASE("motion_segmentation: affine parts, threshold mode stops at the part count", "[segmentation]") {
  std::vector<int32_t> truth;
  const Animation anim = testing::PiecewiseAffineTube({}, 3, 20, /*affine=*/true, &truth);
  SegmentationOptions options;  // threshold mode, global_rmse 0.0025
  const auto partition = SegmentMotion(anim, options);
  REQUIRE(partition.ok());
  // Merging two parts costs far above the threshold; each part fits exactly.
  CHECK(partition->num_clusters >= 3);
  CHECK(partition->num_clusters <= 5);
  CHECK(testing::AgreementFraction(truth, partition->cluster_of_vertex) >= 0.95);
  const auto rmse = PartitionFitRmse(anim, *partition);
  REQUIRE(rmse.ok());
  CHECK(*rmse <= options.global_rmse);
}

TEST_CASE("motion_segmentation: identical for 1 and 2 OpenMP threads", "[segmentation]") {
  std::vector<int32_t> truth;
  const Animation anim = testing::PiecewiseAffineTube({}, 5, 16, /*affine=*/true, &truth);
  SegmentationOptions options;
  options.target_clusters = 7;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = SegmentMotion(anim, options);
  omp_set_num_threads(2);
  const auto two = SegmentMotion(anim, options);
  omp_set_num_threads(saved);
  REQUIRE(one.ok());
  REQUIRE(two.ok());
  CHECK(one->num_clusters == 7);
  CHECK(one->cluster_of_vertex == two->cluster_of_vertex);
}

TEST_CASE("motion_segmentation: ids are renumbered in order of first vertex", "[segmentation]") {
  std::vector<int32_t> truth;
  const Animation anim = testing::PiecewiseAffineTube({}, 3, 10, false, &truth);
  SegmentationOptions options;
  options.target_clusters = 3;
  const auto p = SegmentMotion(anim, options);
  REQUIRE(p.ok());
  int32_t next = 0;
  for (int32_t k : p->cluster_of_vertex) {
    REQUIRE(k <= next);
    if (k == next) ++next;
  }
  CHECK(next == 3);
}

TEST_CASE("motion_segmentation: disconnected components", "[segmentation]") {
  // Two tubes, each moving rigidly as a whole (parts = 1 each, different motions).
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> triangles;
  testing::Tube tube;
  tube.along = 10;
  testing::MakeTube(tube, &points, &triangles);
  const int first = static_cast<int>(points.size());
  tube.offset_y = 3.0;
  testing::MakeTube(tube, &points, &triangles);
  Animation anim = testing::BuildAnimation(points, triangles, 12);
  for (int t = 0; t < 12; ++t) {
    for (int v = 0; v < static_cast<int>(points.size()); ++v) {
      const int part = v < first ? 0 : 2;
      const auto a = testing::PartTransform(part, t, false, Eigen::Vector3d(2, 0, 0));
      anim.vertex(t, v) = a.leftCols<3>() * points[v] + a.col(3);
    }
  }
  SegmentationOptions threshold;  // components are never merged in this mode
  const auto by_rmse = SegmentMotion(anim, threshold);
  REQUIRE(by_rmse.ok());
  CHECK(by_rmse->num_clusters == 2);
  SegmentationOptions one;
  one.target_clusters = 1;  // needs merging across the components
  const auto merged = SegmentMotion(anim, one);
  REQUIRE(merged.ok());
  CHECK(merged->num_clusters == 1);

  // Without triangles at all: target mode still works, threshold mode refuses.
  Animation cloud(anim.positions(), TriangleMatrix());
  SegmentationOptions three;
  three.target_clusters = 2;
  const auto cloud_parts = SegmentMotion(cloud, three);
  REQUIRE(cloud_parts.ok());
  CHECK(cloud_parts->num_clusters == 2);
  std::vector<int32_t> truth(points.size(), 0);
  for (size_t v = static_cast<size_t>(first); v < truth.size(); ++v) truth[v] = 1;
  CHECK(testing::AgreementFraction(truth, cloud_parts->cluster_of_vertex) >= 0.95);
  // Threshold mode: linked by proximity it works; merging only along
  // (absent) mesh edges it refuses.
  const auto cloud_threshold = SegmentMotion(cloud, threshold);
  REQUIRE(cloud_threshold.ok());
  // The nearest-neighbour links of a cloud form a forest, so the threshold
  // mode may keep several clusters per tube; none may mix the two tubes.
  CHECK(cloud_threshold->num_clusters >= 2);
  std::vector<int> tube_of_cluster(static_cast<size_t>(cloud_threshold->num_clusters), -1);
  bool pure = true;
  for (size_t v = 0; v < truth.size(); ++v) {
    int& t = tube_of_cluster[cloud_threshold->cluster_of_vertex[v]];
    if (t >= 0 && t != truth[v]) pure = false;
    t = truth[v];
  }
  CHECK(pure);
  SegmentationOptions unlinked;
  unlinked.link_components = false;
  CHECK_FALSE(SegmentMotion(cloud, unlinked).ok());
  unlinked.target_clusters = 1;
  const auto fallback = SegmentMotion(anim, unlinked);
  REQUIRE(fallback.ok());
  CHECK(fallback->num_clusters == 1);
}

TEST_CASE("motion_segmentation: options and tiny inputs", "[segmentation]") {
  SegmentationOptions bad;
  bad.target_clusters = -1;
  CHECK_FALSE(bad.Validate().ok());
  bad = {};
  bad.global_rmse = 0.0;
  CHECK_FALSE(bad.Validate().ok());
  bad = {};
  bad.ridge = 0.0;
  CHECK_FALSE(bad.Validate().ok());

  // One vertex, and more clusters asked than vertices.
  Animation single(3, 1);
  SegmentationOptions k5;
  k5.target_clusters = 5;
  const auto p1 = SegmentMotion(single, k5);
  REQUIRE(p1.ok());
  CHECK(p1->num_clusters == 1);
  std::vector<int32_t> truth;
  const Animation anim = testing::PiecewiseAffineTube({3, 2}, 1, 2, false, &truth);
  SegmentationOptions many;
  many.target_clusters = 100;
  const auto p6 = SegmentMotion(anim, many);
  REQUIRE(p6.ok());
  CHECK(p6->num_clusters == 6);
}

TEST_CASE("motion_segmentation: degenerate clusters give finite transforms", "[segmentation]") {
  // Vertex 0 alone, 1..3 collinear, 4..8 flat (z = 0), 9..10 identical points.
  Animation anim(4, 11);
  for (int v = 0; v < 11; ++v) {
    Eigen::Vector3d p;
    if (v == 0)
      p = {1, 2, 3};
    else if (v <= 3)
      p = {double(v), 2.0 * v, 0.5};
    else if (v <= 8)
      p = {double(v % 3), double(v / 3), 0.0};
    else
      p = {5, 5, 5};
    for (int t = 0; t < 4; ++t) anim.vertex(t, v) = p * (1.0 + 0.1 * t) + Eigen::Vector3d(t, 0, -t);
  }
  const std::vector<int32_t> labels = {0, 1, 1, 1, 2, 2, 2, 2, 2, 3, 3};
  const double lambda = RidgeLambda(AffineFitOptions{}, anim.Diagonal0());
  const auto transforms = FitClusterTransforms(anim, labels, 4, lambda);
  REQUIRE(transforms.ok());
  for (const auto& a : *transforms) CHECK(a.allFinite());
  // Each cluster's own points are still reproduced closely.
  for (int v = 0; v < 11; ++v) {
    for (int t = 0; t < 4; ++t) {
      const auto& a = (*transforms)[static_cast<size_t>(labels[v]) * 4 + t];
      const Eigen::Vector3d p = a.leftCols<3>() * anim.vertex(0, v) + a.col(3);
      CHECK((p - anim.vertex(t, v)).norm() < 1e-3 * anim.Diagonal0());
    }
  }
  CHECK_FALSE(FitClusterTransforms(anim, labels, 3, lambda).ok());  // label 3 out of range
}

TEST_CASE("motion_segmentation: cluster adjacency", "[segmentation]") {
  std::vector<int32_t> truth;
  const Animation anim = testing::PiecewiseAffineTube({}, 3, 2, false, &truth);
  const auto adj = BuildVertexAdjacency(anim.triangles(), anim.num_vertices());
  REQUIRE(adj.ok());
  const auto p = MakePartition(truth);
  REQUIRE(p.ok());
  const auto cadj = BuildClusterAdjacency(*p, *adj);
  REQUIRE(cadj.ok());
  REQUIRE(cadj->size() == 3);
  CHECK(std::vector<int32_t>(cadj->of(0).begin(), cadj->of(0).end()) == std::vector<int32_t>{1});
  CHECK(std::vector<int32_t>(cadj->of(1).begin(), cadj->of(1).end()) == std::vector<int32_t>{0, 2});
  CHECK(std::vector<int32_t>(cadj->of(2).begin(), cadj->of(2).end()) == std::vector<int32_t>{1});
}

TEST_CASE("partition_file: reads the reference anchors and round-trips", "[segmentation]") {
  const std::string dir = FAMC_SOURCE_DIR "/../shared/anchors/partitions/";
  struct Case {
    const char* name;
    int vertices;
    int clusters;
  };
  for (const Case c :
       {Case{"chickenCrossing_k20_partition.txt", 3030, 20}, Case{"chickenCrossing_k30_partition.txt", 3030, 30},
        Case{"pcow_k20_partition.txt", 2904, 20}, Case{"pcow_k30_partition.txt", 2904, 30}}) {
    INFO(c.name);
    const std::string path = dir + c.name;
    if (!std::filesystem::exists(path)) FAIL(path << " is missing (../shared/anchors)");
    const auto p = ReadPartitionFile(path, c.vertices);
    REQUIRE(p.ok());
    CHECK(p->num_clusters == c.clusters);
    CHECK(p->Validate("anchor").ok());
    const std::string out = TempPath(std::string("copy_") + c.name);
    REQUIRE(WritePartitionFile(*p, out).ok());
    const auto back = ReadPartitionFile(out, c.vertices);
    REQUIRE(back.ok());
    CHECK(back->cluster_of_vertex == p->cluster_of_vertex);
  }
  // Sparse ids are renumbered compactly in order of first vertex; CRLF accepted.
  const auto sparse = ReadPartitionFile(WriteText("sparse.txt", "4\r\n4\r\n1\r\n3\r\n1\r\n\r\n"), 5);
  REQUIRE(sparse.ok());
  CHECK(sparse->num_clusters == 3);
  CHECK(sparse->cluster_of_vertex == std::vector<int32_t>{0, 0, 1, 2, 1});
}

TEST_CASE("partition_file: bad files name the file and the line", "[segmentation]") {
  struct Bad {
    const char* name;
    std::string text;
    const char* needle;
  };
  const std::vector<Bad> cases = {
      {"short.txt", Lines(4), "line 5"},
      {"long.txt", Lines(6), "line 6"},
      {"float.txt", "0\n1\n1.5\n0\n0\n", "line 3"},
      {"word.txt", "0\nabc\n1\n0\n0\n", "line 2"},
      {"negative.txt", "0\n1\n0\n-2\n0\n", "line 4"},
      {"blank.txt", "0\n\n1\n0\n0\n0\n", "line 2"},
  };
  for (const Bad& b : cases) {
    INFO(b.name);
    const std::string path = WriteText(b.name, b.text);
    const auto p = ReadPartitionFile(path, 5);
    REQUIRE_FALSE(p.ok());
    CHECK_THAT(p.status().message(), Catch::Contains(path) && Catch::Contains(b.needle));
  }
  const auto missing = ReadPartitionFile(TempPath("does_not_exist.txt"), 5);
  REQUIRE_FALSE(missing.ok());
  CHECK_THAT(missing.status().message(), Catch::Contains("does_not_exist.txt"));
}

TEST_CASE("motion_segmentation: Chicken, fit error falls as K grows", "[segmentation][real]") {
  const std::string folder = FAMC_DATA_DIR "/chicken";
  if (!std::filesystem::exists(folder + "/1.obj")) {
    FAIL(folder << " is missing: run scripts/fetch-data.sh");
  }
  auto files = ListObjSequence(folder);
  REQUIRE(files.ok());
  REQUIRE(files->size() >= 50);
  files->resize(50);
  const auto anim = ReadObjFrames(*files, folder);
  REQUIRE(anim.ok());
  REQUIRE(anim->num_vertices() == 3030);
  double previous = 1e9;
  for (int k : {5, 30}) {
    SegmentationOptions options;
    options.target_clusters = k;
    const auto p = SegmentMotion(*anim, options);
    REQUIRE(p.ok());
    CHECK(p->num_clusters == k);
    const auto rmse = PartitionFitRmse(*anim, *p);
    REQUIRE(rmse.ok());
    INFO("K = " << k << ": rmse/diag0 = " << *rmse);
    CHECK(*rmse < previous);
    previous = *rmse;
  }
  SegmentationOptions threshold;
  const auto p = SegmentMotion(*anim, threshold);
  REQUIRE(p.ok());
  const auto rmse = PartitionFitRmse(*anim, *p);
  REQUIRE(rmse.ok());
  INFO("threshold mode: K = " << p->num_clusters << ", rmse/diag0 = " << *rmse);
  CHECK(*rmse <= threshold.global_rmse);
  CHECK(p->num_clusters > 1);
}

TEST_CASE("motion_segmentation: the lazy greedy above eager_degree fits as well as the exact order",
          "[segmentation][real]") {
  // Chicken's first 30 frames: with the default eager_degree it is the exact
  // greedy's partition (no cluster above 512 neighbours; 192 would not be).
  // With every merge lazy (eager_degree 1, far beyond what a real mesh
  // needs) the partition is valid, has K clusters and fits within 30 % of
  // the exact greedy's RMSE (measured: 21 %).
  const auto anim = ChickenFirstFrames(30);
  REQUIRE(anim.ok());
  SegmentationOptions exact;
  exact.target_clusters = 30;
  exact.eager_degree = 1 << 30;
  SegmentationOptions lazy = exact;
  lazy.eager_degree = 1;
  SegmentationOptions standard = exact;
  standard.eager_degree = SegmentationOptions().eager_degree;
  const auto pe = SegmentMotion(*anim, exact);
  const auto pl = SegmentMotion(*anim, lazy);
  const auto ps = SegmentMotion(*anim, standard);
  REQUIRE(pe.ok());
  REQUIRE(pl.ok());
  REQUIRE(ps.ok());
  CHECK(ps->cluster_of_vertex == pe->cluster_of_vertex);
  REQUIRE(pl->Validate("lazy").ok());
  CHECK(pl->num_clusters == 30);
  const double re = PartitionFitRmse(*anim, *pe).value();
  const double rl = PartitionFitRmse(*anim, *pl).value();
  INFO("exact rmse/diag0 " << re << ", lazy " << rl);
  CHECK(rl <= 1.3 * re);
  exact.eager_degree = 0;
  CHECK_THAT(SegmentMotion(*anim, exact).status().message(), Catch::Contains("eager_degree 0 must be >= 1"));
}

TEST_CASE("motion_segmentation: the second thread's share of the merges' pair costs changes no merge",
          "[segmentation][real]") {
  // With two threads a helper costs part of each merge's pairs
  // (PairCostHelper); on one thread nothing does. Chicken's first 30 frames
  // merge clusters of dozens of neighbours, so most batches are shared.
  // Every eager_degree: the exact greedy, the default, every merge lazy.
  const auto anim = ChickenFirstFrames(30);
  REQUIRE(anim.ok());
  const int saved = omp_get_max_threads();
  for (const int eager : {1 << 30, SegmentationOptions().eager_degree, 8, 1}) {
    for (const int clusters : {30, 0}) {
      SegmentationOptions options;
      options.target_clusters = clusters;
      options.eager_degree = eager;
      INFO("eager_degree " << eager << ", target_clusters " << clusters);
      omp_set_num_threads(1);
      const auto one = SegmentMotion(*anim, options);
      omp_set_num_threads(2);
      const auto two = SegmentMotion(*anim, options);
      omp_set_num_threads(saved);
      REQUIRE(one.ok());
      REQUIRE(two.ok());
      CHECK(one->num_clusters > 1);
      CHECK(one->cluster_of_vertex == two->cluster_of_vertex);
    }
  }
}
