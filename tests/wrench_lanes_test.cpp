// Several quadrotors' tension intervals computed together (tension_space.hpp: FeasibilityLanes,
// tension_intervals; docs/sweep.md "Figures"): the lockstep path must give exactly what the one-by-
// one path gives, bit for bit, since the sweep tables are compared byte for byte across versions.
// Random configurations of every exit kind, tolerances and scan sizes (the paths the lockstep
// takes and the ones it hands back to tension_interval: certification, more than 16 samples, no
// feasible sample, mixed exit kinds).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "support/case_study.hpp"
#include "support/finite_difference.hpp"
#include "vacts/model/system.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/tension_space.hpp"

using namespace vacts;
using namespace vacts::wrench;

namespace {

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

/// The statics model of the case study's quadrotor 0 with its parameters drawn at random: `kind`
/// 0 tangent exit, 1 fixed exit, 2 ACTS. The thrust range is sometimes narrow (f_min close to
/// f_max: narrow pieces, or none feasible at any sample), the inclination anywhere in [0, 180).
QuadStaticsModel random_model(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  model::System s = vacts::testing::case_study_system(kind != 2, 90.0 * (1.0 + U(rng)));
  vacts::testing::randomize_quadrotor0(s, rng, kind, true);
  const int idx[1] = {0};
  QuadStaticsModel m;
  EXPECT_TRUE(build_statics_model(s, 0, idx, 1, m));
  return m;
}

/// Point i of a batch (slacks all[k * kBatch + i], minimum h, its index arg) against the scalar
/// evaluation of f at t, bit for bit; `round` names the failing draw.
void expect_point_equals_scalar(const SingleCableFeasibility& f, double t, const double* all, int i,
                                double h, int arg, int round) {
  constexpr int B = SingleCableFeasibility::kBatch;
  double s[9];
  int a = -1;
  const double hs = f.slacks(t, s, a);
  ASSERT_EQ(bits(h), bits(hs)) << "round " << round << " point " << i;
  ASSERT_EQ(arg, a) << "round " << round << " point " << i;
  for (int k = 0; k < f.count(); ++k)
    ASSERT_EQ(bits(all[k * B + i]), bits(s[k])) << "round " << round << " slack " << k;
}

}  // namespace

TEST(TensionLanes, LanesEqualTheScalarEvaluationBitForBit) {
  const unsigned seed = vacts::testing::test_seed(1616);
  std::printf("seed %u (set VACTS_SEED to repeat)\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> T(0.0, 40.0);
  constexpr int B = SingleCableFeasibility::kBatch;
  FeasibilityLanes lanes;
  for (int round = 0; round < 300; ++round) {
    const int kind = round % 3, n = 1 + round % FeasibilityLanes::kConfigs;
    std::vector<QuadStaticsModel> models;
    std::vector<SingleCableFeasibility> hc;
    models.reserve(static_cast<std::size_t>(n));
    hc.reserve(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j)
      models.push_back(random_model(rng, kind));
    for (const QuadStaticsModel& m : models)
      hc.emplace_back(m);
    const SingleCableFeasibility* hp[FeasibilityLanes::kConfigs];
    for (int j = 0; j < n; ++j)
      hp[j] = &hc[static_cast<std::size_t>(j)];
    ASSERT_TRUE(lanes.set(hp, n));
    double t[FeasibilityLanes::kPoints], all[9 * B], h[FeasibilityLanes::kPoints];
    int arg[FeasibilityLanes::kPoints];
    for (double& x : t)
      x = round % 7 == 0 ? 0.0 : T(rng);
    lanes.evaluate(t, all, h, arg);
    for (int i = 0; i < 2 * n; ++i) {
      ASSERT_NO_FATAL_FAILURE(expect_point_equals_scalar(hc[static_cast<std::size_t>(i / 2)], t[i],
                                                         all, i, h[i], arg[i], round));
    }
  }
  // Refused: no configuration, too many, exit kinds that differ.
  std::vector<QuadStaticsModel> mixed = {random_model(rng, 0), random_model(rng, 1)};
  const SingleCableFeasibility a(mixed[0]), b(mixed[1]);
  const SingleCableFeasibility* two[2] = {&a, &b};
  EXPECT_FALSE(lanes.set(two, 2));
  EXPECT_FALSE(lanes.set(two, 0));
  const SingleCableFeasibility* many[FeasibilityLanes::kConfigs + 1];
  for (const SingleCableFeasibility*& p : many)
    p = &a;
  EXPECT_TRUE(lanes.set(many, FeasibilityLanes::kConfigs));
  EXPECT_FALSE(lanes.set(many, FeasibilityLanes::kConfigs + 1));
}

TEST(TensionLanes, IntervalsTogetherEqualIntervalsOneByOne) {
  const unsigned seed = vacts::testing::test_seed(1617);
  std::printf("seed %u (set VACTS_SEED to repeat)\n", seed);
  std::mt19937 rng(seed);
  int together = 0, empty = 0, several_pieces = 0;
  for (int round = 0; round < 400; ++round) {
    Options o;
    o.scan_points = std::vector<int>{16, 16, 16, 9, 2, 3, 48}[static_cast<std::size_t>(round % 7)];
    o.tension_tolerance = round % 5 == 0 ? 1e-6 : 1e-9;
    o.certify = round % 23 == 0;
    // Groups of kConfigs and what remains, narrow (<= kNarrow) and wide lanes.
    const int n = 1 + round % (FeasibilityLanes::kConfigs + 4);
    std::vector<QuadStaticsModel> q;
    q.reserve(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j)  // mostly one exit kind per round; every 4th round mixed
      q.push_back(random_model(rng, round % 4 == 3 ? j % 3 : (round / 4) % 3));
    std::vector<TensionInterval> got(static_cast<std::size_t>(n));
    if (round % 2 == 0) {
      tension_intervals(q.data(), n, o, got.data());
    } else {
      // By pointers (two rows of a sweep at once, analyze_pair), in reversed order.
      std::vector<const QuadStaticsModel*> qp;
      std::vector<TensionInterval*> op;
      for (int j = n; j-- > 0;) {
        qp.push_back(&q[static_cast<std::size_t>(j)]);
        op.push_back(&got[static_cast<std::size_t>(j)]);
      }
      tension_intervals(qp.data(), n, o, op.data());
    }
    for (int j = 0; j < n; ++j) {
      const TensionInterval ref = tension_interval(q[static_cast<std::size_t>(j)], o);
      const TensionInterval& g = got[static_cast<std::size_t>(j)];
      SCOPED_TRACE("round " + std::to_string(round) + " quadrotor " + std::to_string(j));
      ASSERT_EQ(g.pieces, ref.pieces);
      ASSERT_EQ(bits(g.lo), bits(ref.lo));
      ASSERT_EQ(bits(g.hi), bits(ref.hi));
      ASSERT_EQ(g.limit, ref.limit);
      ASSERT_EQ(g.evaluations, ref.evaluations);
      ASSERT_EQ(g.certified, ref.certified);
      ASSERT_EQ(g.corrected, ref.corrected);
      if (!o.certify && o.scan_points <= SingleCableFeasibility::kBatch) ++together;
      if (ref.pieces == 0) ++empty;
      if (ref.pieces > 1) ++several_pieces;
    }
  }
  // The sample must exercise empty intervals and intervals with several pieces.
  EXPECT_GT(together, 500);
  EXPECT_GT(empty, 20);
  EXPECT_GT(several_pieces, 0);
  std::printf("%d intervals on the lockstep path, %d empty, %d with several pieces\n", together,
              empty, several_pieces);
}

TEST(TensionLanes, BatchEqualsTheScalarEvaluationBitForBit) {
  // The scan's batch (SSE2, AVX2 or AVX-512, whichever the machine runs; full or padded) against
  // the scalar evaluation, point by point: the same operations in the same order, no contraction.
  const unsigned seed = vacts::testing::test_seed(1618);
  std::printf("seed %u (set VACTS_SEED to repeat)\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> T(0.0, 40.0);
  constexpr int B = SingleCableFeasibility::kBatch;
  for (int round = 0; round < 300; ++round) {
    const QuadStaticsModel m = random_model(rng, round % 3);
    const SingleCableFeasibility f(m);
    const int n = round % 4 == 0 ? 1 + round % B : B;
    double t[B], all[9 * B], h[B];
    int arg[B];
    for (double& x : t)
      x = T(rng);
    f.slacks_batch(t, n, all, h, arg);
    for (int i = 0; i < n; ++i)
      ASSERT_NO_FATAL_FAILURE(expect_point_equals_scalar(f, t[i], all, i, h[i], arg[i], round));
  }
}
