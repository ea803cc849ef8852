#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "bench/micro/synthetic_motion.h"
#include "codec/io/obj_sequence.h"
#include "codec/mesh/adjacency.h"
#include "codec/segmentation/motion_segmentation.h"
#include "codec/skinning/affine_motion.h"
#include "codec/skinning/prediction.h"
#include "codec/skinning/skinning_weights.h"
#include "famc_test_paths.h"

using namespace famc;

namespace {

// sqrt(mean squared vertex error) of a prediction against an animation.
double PredictionRmse(const Animation& anim, const PositionMatrix& predicted) {
  const double sq = (anim.positions() - predicted).squaredNorm();
  return std::sqrt(sq / (static_cast<double>(anim.num_vertices()) * anim.num_frames()));
}

double MaxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// The closed-loop motion model of DESIGN.md §4.3–4.5 (without entropy
// coding): fit, control points and back, weights from those transforms,
// quantized weights, prediction.
struct Model {
  AffineMotion motion;
  SkinningWeights weights;
  PositionMatrix hard;
  PositionMatrix blended;
};

Model RunModel(const Animation& anim, const Partition& partition, const SkinningWeightOptions& wo = {}) {
  Model m;
  const auto adj = BuildVertexAdjacency(anim.triangles(), anim.num_vertices());
  REQUIRE(adj.ok());
  const auto cadj = BuildClusterAdjacency(partition, *adj);
  REQUIRE(cadj.ok());
  const auto fitted = FitAffineMotion(anim, partition);
  REQUIRE(fitted.ok());
  const auto frames = ComputeControlFrames(anim.frame(0), partition);
  REQUIRE(frames.ok());
  const auto points = AffineToControlPoints(*fitted, *frames);
  REQUIRE(points.ok());
  const auto decoded = ControlPointsToAffine(*points, *frames);
  REQUIRE(decoded.ok());
  m.motion = *decoded;
  const auto weights = ComputeSkinningWeights(anim.frame(0), anim, partition, *cadj, m.motion, wo);
  REQUIRE(weights.ok());
  const auto q = QuantizeWeights(*weights, 16);
  REQUIRE(q.ok());
  const auto deq = DequantizeWeights(*weights, *q);
  REQUIRE(deq.ok());
  m.weights = *deq;
  const auto hard = PredictPositions(anim.frame(0), m.motion, HardAssignmentWeights(partition));
  REQUIRE(hard.ok());
  m.hard = *hard;
  const auto blended = PredictPositions(anim.frame(0), m.motion, m.weights);
  REQUIRE(blended.ok());
  m.blended = *blended;
  return m;
}

}  // namespace

TEST_CASE("affine_motion: piecewise affine parts are predicted exactly", "[skinning]") {
  std::vector<int32_t> truth;
  const Animation anim = testing::PiecewiseAffineTube({}, 4, 20, /*affine=*/true, &truth);
  const auto partition = MakePartition(truth);
  REQUIRE(partition.ok());
  const double diag0 = anim.Diagonal0();
  // Default ridge: exact up to the ridge's bias (about 1e-6 of the diagonal here).
  const Model m = RunModel(anim, *partition);
  CHECK(PredictionRmse(anim, m.hard) < 1e-5 * diag0);
  // Tiny ridge: exact to numerical noise.
  AffineFitOptions tiny;
  tiny.ridge = 1e-14;
  const auto fitted = FitAffineMotion(anim, *partition, tiny);
  REQUIRE(fitted.ok());
  const auto predicted = PredictPositions(anim.frame(0), *fitted, HardAssignmentWeights(*partition));
  REQUIRE(predicted.ok());
  CHECK(PredictionRmse(anim, *predicted) < 1e-9 * diag0);
  // Frame 0's transform is the identity.
  const auto a0 = fitted->transform(2, 0);
  CHECK((a0.leftCols<3>() - Eigen::Matrix3d::Identity()).norm() < 1e-9);
  CHECK(a0.col(3).norm() < 1e-9);
}

TEST_CASE("affine_motion: segmentation then prediction on rigid parts", "[skinning]") {
  std::vector<int32_t> truth;
  const Animation anim = testing::PiecewiseAffineTube({}, 3, 16, /*affine=*/false, &truth);
  SegmentationOptions options;
  options.target_clusters = 3;
  const auto partition = SegmentMotion(anim, options);
  REQUIRE(partition.ok());
  CHECK(testing::AgreementFraction(truth, partition->cluster_of_vertex) >= 0.95);
  const Model m = RunModel(anim, *partition);
  // Misassigned boundary vertices (if any) are few; the fit is otherwise exact.
  CHECK(PredictionRmse(anim, m.blended) < 1e-3 * anim.Diagonal0());
}

TEST_CASE("affine_motion: control points -> affine -> control points is exact", "[skinning]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const int nv = 40, kc = 4, nf = 6;
  VertexPositions frame0(nv, 3);
  std::vector<int32_t> labels(nv);
  for (int v = 0; v < nv; ++v) {
    frame0.row(v) << u(rng), u(rng), u(rng);
    labels[v] = v % kc;
  }
  // Cluster 3: a single vertex moved to its own label (all extents 0).
  labels[nv - 1] = kc;
  for (int v = 0; v < nv - 1; ++v) labels[v] = v % kc;
  const auto partition = MakePartition(labels);
  REQUIRE(partition.ok());
  const auto frames = ComputeControlFrames(frame0, *partition);
  REQUIRE(frames.ok());
  for (const auto& f : *frames) CHECK((f.extent.array() > 0.0).all());
  CHECK((*frames)[kc].extent.maxCoeff() < 1e-2);  // the single vertex: the floor

  AffineMotion motion = AffineMotion::Identity(partition->num_clusters, nf);
  for (double& c : motion.coefficients) c += 0.3 * u(rng);
  const auto points = AffineToControlPoints(motion, *frames);
  REQUIRE(points.ok());
  const auto back = ControlPointsToAffine(*points, *frames);
  REQUIRE(back.ok());
  CHECK(MaxAbsDifference(back->coefficients, motion.coefficients) < 1e-9);
  const auto again = AffineToControlPoints(*back, *frames);
  REQUIRE(again.ok());
  CHECK(MaxAbsDifference(again->coordinates, points->coordinates) < 1e-12);
  // The control points are where the transform sends c and c + d e_i.
  const auto a = motion.transform(1, 3);
  const ControlFrame& f = (*frames)[1];
  CHECK((points->point(1, 3, 0) - (a.leftCols<3>() * f.center + a.col(3))).norm() < 1e-12);
  const Eigen::Vector3d q2 = f.center + Eigen::Vector3d(0, f.extent.y(), 0);
  CHECK((points->point(1, 3, 2) - (a.leftCols<3>() * q2 + a.col(3))).norm() < 1e-12);
  // Size mismatch is an error, not a crash.
  std::vector<ControlFrame> fewer(frames->begin(), frames->end() - 1);
  CHECK_FALSE(AffineToControlPoints(motion, fewer).ok());
  CHECK_FALSE(ControlPointsToAffine(*points, fewer).ok());
}

TEST_CASE("affine_motion: degenerate clusters give finite transforms and control points", "[skinning]") {
  // Single vertex, collinear, flat and coincident clusters moving affinely.
  Animation anim(5, 12);
  const std::vector<int32_t> labels = {0, 1, 1, 1, 2, 2, 2, 2, 2, 3, 3, 3};
  for (int v = 0; v < 12; ++v) {
    Eigen::Vector3d p;
    if (v == 0)
      p = {1, 2, 3};
    else if (v <= 3)
      p = {double(v), 2.0 * v, 0.5};
    else if (v <= 8)
      p = {double(v % 3), double(v / 3), 0.0};
    else
      p = {4, 4, 4};
    for (int t = 0; t < 5; ++t) {
      const auto a = testing::PartTransform(labels[v], t, true, Eigen::Vector3d(1, 1, 1));
      anim.vertex(t, v) = a.leftCols<3>() * p + a.col(3);
    }
  }
  const auto partition = MakePartition(labels);
  REQUIRE(partition.ok());
  const auto motion = FitAffineMotion(anim, *partition);
  REQUIRE(motion.ok());
  CHECK(motion->Validate("degenerate").ok());
  const auto frames = ComputeControlFrames(anim.frame(0), *partition);
  REQUIRE(frames.ok());
  const auto points = AffineToControlPoints(*motion, *frames);
  REQUIRE(points.ok());
  const auto back = ControlPointsToAffine(*points, *frames);
  REQUIRE(back.ok());
  CHECK(back->Validate("degenerate").ok());
  CHECK(MaxAbsDifference(back->coefficients, motion->coefficients) < 1e-6);
  const auto predicted = PredictPositions(anim.frame(0), *back, HardAssignmentWeights(*partition));
  REQUIRE(predicted.ok());
  CHECK(PredictionRmse(anim, *predicted) < 1e-3 * anim.Diagonal0());
}

TEST_CASE("skinning_weights: blending lowers the error of a skinned animation", "[skinning]") {
  std::vector<int32_t> truth;
  const Animation anim = testing::BlendedTube({}, 20, 0.4, &truth);
  const auto partition = MakePartition(truth);
  REQUIRE(partition.ok());
  const Model m = RunModel(anim, *partition);
  const double hard = PredictionRmse(anim, m.hard);
  const double blended = PredictionRmse(anim, m.blended);
  INFO("hard " << hard << ", blended " << blended);
  CHECK(hard > 1e-3 * anim.Diagonal0());
  CHECK(blended < 0.7 * hard);  // measured: 0.59 (transforms are fitted to blended data)
  int count = 0;
  for (int v = 0; v < m.weights.num_vertices(); ++v) {
    if (!m.weights.blended(v)) {
      CHECK(m.weights.weights_of(v)[0] == 1.0);
      continue;
    }
    ++count;
    CHECK(m.weights.clusters_of(v)[0] == partition->cluster_of_vertex[v]);
  }
  CHECK(count > 0);
  CHECK(count < anim.num_vertices());  // the rigid ends keep hard weights

  // ratio 1 prunes everything: prediction = hard assignment.
  SkinningWeightOptions none;
  none.ratio_weights = 1.0;
  const Model pruned = RunModel(anim, *partition, none);
  CHECK(PredictionRmse(anim, pruned.blended) == Approx(hard).epsilon(1e-12));
}

TEST_CASE("prediction: the residual without the prediction, and subtracted value by value, is the same doubles",
          "[skinning]") {
  // PredictionResidual (the encoder's path when nothing keeps the
  // prediction) subtracts the same sums as target - PredictPositions.
  std::vector<int32_t> truth;
  const Animation anim = testing::BlendedTube({}, 20, 0.4, &truth);
  const auto partition = MakePartition(truth);
  REQUIRE(partition.ok());
  const Model m = RunModel(anim, *partition);
  const int f = anim.num_frames();
  const auto residual = PredictionResidual(anim.frame(0), m.motion, m.weights, anim.positions());
  REQUIRE(residual.ok());
  const PositionMatrix expected = anim.positions().bottomRows(f - 1) - m.blended.bottomRows(f - 1);
  CHECK(*residual == expected);
  CHECK(residual->cwiseAbs().maxCoeff() > 0);
  // A target of the wrong size, or one frame only, is an error.
  CHECK_FALSE(PredictionResidual(anim.frame(0), m.motion, m.weights, anim.positions().topRows(f - 1)).ok());
  CHECK_FALSE(PredictionResidual(anim.frame(0), m.motion, m.weights, anim.positions().leftCols(3)).ok());
  // SubtractPredictionResidual (the rate control's probe error, without the
  // residual made whole) gives the doubles of x - the residual, and so the
  // same sum of squares as over that expression. x stands in for a
  // reconstruction: the residual rounded to a coarse grid.
  const PositionMatrix x = (*residual * 64.0).array().round() / 64.0;
  PositionMatrix difference = x;
  REQUIRE(SubtractPredictionResidual(anim.frame(0), m.motion, m.weights, anim.positions(), &difference).ok());
  CHECK(difference == PositionMatrix(x - *residual));
  CHECK(difference.squaredNorm() == (x - *residual).squaredNorm());
  CHECK(difference.cwiseAbs().maxCoeff() > 0);
  PositionMatrix short_block = x.topRows(f - 2);
  CHECK_FALSE(SubtractPredictionResidual(anim.frame(0), m.motion, m.weights, anim.positions(), &short_block).ok());
  CHECK_FALSE(
      SubtractPredictionResidual(anim.frame(0), m.motion, m.weights, anim.positions().leftCols(3), &difference).ok());
}

TEST_CASE("skinning_weights: quantization round trip agrees on both sides", "[skinning]") {
  SkinningWeights w;
  w.offsets = {0, 1, 3, 6};
  w.clusters = {0, 1, 0, 2, 0, 1};
  w.weights = {1.0, 0.75, 0.3, 1.2, -0.15, -0.05};
  const auto q = QuantizeWeights(w, 16);
  REQUIRE(q.ok());
  CHECK(q->codes.size() == 5);  // the single-entry vertex has no code
  CHECK(static_cast<double>(static_cast<float>(q->min_weight)) == q->min_weight);
  CHECK(q->min_weight <= -0.15);
  CHECK(q->max_weight >= 1.2);
  const auto deq = DequantizeWeights(w, *q);
  REQUIRE(deq.ok());
  CHECK(deq->weights[0] == 1.0);
  for (size_t i = 1; i < w.weights.size(); ++i) {
    CHECK(std::abs(deq->weights[i] - w.weights[i]) <= 0.5 * q->step() + 1e-15);
  }
  // The decoder's layout (weights unknown) gives the same values bit for bit.
  SkinningWeights layout = w;
  std::fill(layout.weights.begin(), layout.weights.end(), 0.0);
  const auto decoder = DequantizeWeights(layout, *q);
  REQUIRE(decoder.ok());
  CHECK(decoder->weights == deq->weights);
  // Code count mismatch and bad bits are errors.
  QuantizedWeights short_q = *q;
  short_q.codes.pop_back();
  CHECK_FALSE(DequantizeWeights(w, short_q).ok());
  CHECK_FALSE(QuantizeWeights(w, 0).ok());
  CHECK_FALSE(QuantizeWeights(w, 32).ok());
  QuantizedWeights wide = *q;
  wide.codes[0] = 1u << 16;
  CHECK_FALSE(wide.Validate("test").ok());
}

TEST_CASE("skinning: identical results with 1 and 2 OpenMP threads", "[skinning]") {
  std::vector<int32_t> truth;
  const Animation anim = testing::BlendedTube({}, 12, 0.5, &truth);
  const int saved = omp_get_max_threads();
  SegmentationOptions options;
  options.target_clusters = 4;
  omp_set_num_threads(1);
  const auto p1 = SegmentMotion(anim, options);
  REQUIRE(p1.ok());
  const Model m1 = RunModel(anim, *p1);
  omp_set_num_threads(2);
  const auto p2 = SegmentMotion(anim, options);
  REQUIRE(p2.ok());
  const Model m2 = RunModel(anim, *p2);
  omp_set_num_threads(saved);
  CHECK(p1->cluster_of_vertex == p2->cluster_of_vertex);
  CHECK(m1.motion.coefficients == m2.motion.coefficients);
  CHECK(m1.weights.weights == m2.weights.weights);
  CHECK((m1.blended.array() == m2.blended.array()).all());
}

TEST_CASE("prediction: global motion subtract and add back", "[skinning]") {
  std::vector<int32_t> truth;
  Animation anim = testing::PiecewiseAffineTube({}, 2, 5, false, &truth);
  const Animation original = anim;
  const BarycenterTrajectory b = FrameBarycenters(anim);
  REQUIRE(b.rows() == 5);
  REQUIRE(SubtractGlobalMotion(b, &anim).ok());
  for (int t = 0; t < 5; ++t) {
    CHECK(anim.frame(t).colwise().mean().norm() < 1e-12);
  }
  REQUIRE(AddGlobalMotion(b, &anim).ok());
  CHECK((anim.positions() - original.positions()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK_FALSE(SubtractGlobalMotion(b.topRows(4), &anim).ok());
  // Size mismatches of the prediction inputs are errors.
  const auto partition = MakePartition(truth);
  REQUIRE(partition.ok());
  const AffineMotion id = AffineMotion::Identity(1, 5);  // too few clusters
  CHECK_FALSE(PredictPositions(anim.frame(0), id, HardAssignmentWeights(*partition)).ok());
}

TEST_CASE("skinning: Chicken, weights lower the affine prediction error", "[skinning][real]") {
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
  SegmentationOptions options;
  options.target_clusters = 20;
  const auto partition = SegmentMotion(*anim, options);
  REQUIRE(partition.ok());
  const Model m = RunModel(*anim, *partition);
  const double hard = PredictionRmse(*anim, m.hard) / anim->Diagonal0();
  const double blended = PredictionRmse(*anim, m.blended) / anim->Diagonal0();
  INFO("rmse/diag0: hard " << hard << ", blended " << blended);
  CHECK(blended < hard);
  CHECK(hard < 0.01);
}
