// The capacity margin by branch and bound (minkowski_margin, docs/model.md §10c) against the full
// facet enumeration followed by capacity_margin (itself checked against CGAL in
// wrench_minkowski_test.cpp): the same limiting facet (normal and offset bit for bit), the same
// box vertex and gamma, on seeded random sums in 3-D and 6-D (segments and polygons, boxes inside
// and outside W_a), on the degenerate sums of wrench_minkowski_test.cpp (parallel planes and
// edges: ties between facets) and on the two-cable systems of the benchmarks. Seeds printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "support/coupled_systems.hpp"
#include "support/finite_difference.hpp"
#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/capacity_margin.hpp"
#include "vacts/wrench/minkowski.hpp"
#include "vacts/wrench/tension_space.hpp"

using namespace vacts;
using namespace vacts::wrench;
using model::System;

namespace {

std::vector<Vec2> random_polygon(std::mt19937& rng, int K) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec2> pts;
  const Vec2 c(2 + 3 * u(rng), 2 + 3 * u(rng));
  const double ax = 0.5 + 2 * u(rng), ay = 0.5 + 2 * u(rng), rot = 2 * M_PI * u(rng);
  for (int k = 0; k < K; ++k) {
    const double a = 2 * M_PI * u(rng);
    const Vec2 e(ax * std::cos(a), ay * std::sin(a));
    pts.emplace_back(c.x() + std::cos(rot) * e.x() - std::sin(rot) * e.y(),
                     c.y() + std::sin(rot) * e.x() + std::cos(rot) * e.y());
  }
  std::vector<Vec2> hull;
  convex_hull_2d(pts, hull);
  return hull;
}

Vec6 random_unit(std::mt19937& rng, int d) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec6 v = Vec6::Zero();
  for (int c = 0; c < d; ++c)
    v[c] = g(rng);
  v.head(d).normalize();
  return v;
}

/// Seeds checked by expect_same_margin since the last reset: those with gamma > 0, and those
/// equal to gamma (the seed search found the limiting facet's normal). A seed below gamma would
/// prune the limiting facet; the tight cases show that a seed made too small would be caught.
struct SeedCount {
  int positive = 0;
  int tight = 0;
};
SeedCount g_seeds;

/// Branch and bound against the full list for the box center +- half: same facet bit for bit
/// (normal and offset), same vertex, gamma equal (the same arithmetic: to 1e-12 relative is
/// what is required, equality is what holds), and a seed >= gamma (to the rounding of two
/// evaluations of the same support value, 1e-12 relative). Returns the fraction of candidates
/// checked.
double expect_same_margin(MinkowskiScratch& s, const Vec6& center, const Vec6& half,
                          const std::string& what) {
  std::vector<Facet> all;
  std::uint64_t cand = 0;
  const MinkowskiStatus st = minkowski_facets(s, all, cand);
  const MinkowskiMargin mm = minkowski_margin(s, center, half);
  EXPECT_EQ(mm.status, st) << what;
  if (st != MinkowskiStatus::ok) return 1.0;
  const Margin full = capacity_margin(s.d, all, center, half);
  EXPECT_TRUE(mm.found) << what;
  if (!mm.found || full.facet < 0) return 1.0;
  const std::vector<Facet> one{mm.facet};
  const Margin bb = capacity_margin(s.d, one, center, half);
  const Facet& ref = all[static_cast<size_t>(full.facet)];
  EXPECT_EQ(mm.facet.normal.head(s.d), ref.normal.head(s.d)) << what;
  EXPECT_EQ(mm.facet.offset, ref.offset) << what;
  EXPECT_NEAR(bb.gamma, full.gamma, 1e-12 * std::max(1.0, std::abs(full.gamma))) << what;
  EXPECT_EQ(bb.vertex, full.vertex) << what;
  // The same with the seed search widened (as for long walks): the same facet, a seed >= gamma.
  const MinkowskiMargin wide = minkowski_margin(s, center, half, 0.0);
  EXPECT_TRUE(wide.found) << what;
  EXPECT_EQ(wide.facet.normal.head(s.d), ref.normal.head(s.d)) << what << " (wide seed)";
  EXPECT_EQ(wide.facet.offset, ref.offset) << what << " (wide seed)";
  if (full.gamma > 0) {
    const double tol = 1e-12 * std::max(1.0, full.gamma);
    EXPECT_GE(mm.seed, full.gamma - tol) << what;
    EXPECT_GE(wide.seed, full.gamma - tol) << what << " (wide seed)";
    ++g_seeds.positive;
    if (std::abs(wide.seed - full.gamma) <= tol) ++g_seeds.tight;
  }
  return static_cast<double>(mm.candidates) / static_cast<double>(std::max<std::uint64_t>(cand, 1));
}

/// Boxes around the sum: centred near its middle (gamma > 0), off-centre and far outside
/// (gamma < 0), with and without disturbance half-widths.
void check_boxes(MinkowskiScratch& s, std::mt19937& rng, const std::string& what) {
  const int d = s.d;
  Vec6 mid = Vec6::Zero();
  for (const Summand& g : s.summands) {
    mid += g.origin + 0.5 * g.u;
    if (g.dim == 2) {
      Vec2 c = Vec2::Zero();
      for (int k = 0; k < g.count; ++k)
        c += s.local[static_cast<size_t>(g.first) + static_cast<size_t>(k)] / g.count;
      mid += c.x() * g.e1 + c.y() * g.e2;
    }
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int b = 0; b < 4; ++b) {
    Vec6 c = Vec6::Zero(), half = Vec6::Zero();
    const double off = b == 0 ? 0.0 : (b == 3 ? 20.0 : 2.0 * u(rng));
    c.head(d) = mid.head(d) + off * random_unit(rng, d).head(d);
    if (b % 2 == 1) {
      for (int k = 0; k < d; ++k)
        half[k] = 0.3 * u(rng);
    }
    expect_same_margin(s, c, half, what + ", box " + std::to_string(b));
  }
}

}  // namespace

TEST(MinkowskiMargin, RandomSums3D) {
  const unsigned seed = vacts::testing::test_seed(1111);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  g_seeds = SeedCount{};
  std::uniform_int_distribution<int> np(0, 5), ns(0, 5), nk(3, 24);
  for (int trial = 0; trial < 40; ++trial) {
    MinkowskiScratch s;
    s.clear(3);
    const int P = np(rng), S = ns(rng);
    for (int i = 0; i < P; ++i) {
      const std::vector<Vec2> poly = random_polygon(rng, nk(rng));
      add_polygon(s, random_unit(rng, 3), random_unit(rng, 3), poly.data(),
                  static_cast<int>(poly.size()));
    }
    for (int i = 0; i < S; ++i) {
      add_segment(s, random_unit(rng, 3), 0.5,
                  0.5 + 4 * std::uniform_real_distribution<>(0, 1)(rng));
    }
    check_boxes(s, rng,
                "3-D trial " + std::to_string(trial) + ": " + std::to_string(P) + " polygons, " +
                    std::to_string(S) + " segments");
  }
  std::printf("seeds: %d with gamma > 0, %d equal to gamma\n", g_seeds.positive, g_seeds.tight);
  EXPECT_GT(g_seeds.tight, 0);
}

TEST(MinkowskiMargin, RandomSums6D) {
  const unsigned seed = vacts::testing::test_seed(1112);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  g_seeds = SeedCount{};
  // {polygons, segments, K}: the patterns of the enumeration (wholes, edges, last polygon).
  const int cases[][3] = {{3, 0, 12}, {2, 2, 10}, {1, 4, 16}, {3, 1, 8}, {4, 0, 8},
                          {5, 0, 6},  {6, 0, 5},  {4, 2, 6},  {2, 5, 8}};
  for (const auto& cs : cases) {
    MinkowskiScratch s;
    s.clear(6);
    for (int i = 0; i < cs[0]; ++i) {
      const std::vector<Vec2> poly = random_polygon(rng, cs[2]);
      add_polygon(s, random_unit(rng, 6), random_unit(rng, 6), poly.data(),
                  static_cast<int>(poly.size()));
    }
    for (int i = 0; i < cs[1]; ++i)
      add_segment(s, random_unit(rng, 6), 0.5, 3.0);
    check_boxes(s, rng,
                "6-D: " + std::to_string(cs[0]) + " polygons (K " + std::to_string(cs[2]) + "), " +
                    std::to_string(cs[1]) + " segments");
  }
  std::printf("seeds: %d with gamma > 0, %d equal to gamma\n", g_seeds.positive, g_seeds.tight);
  EXPECT_GT(g_seeds.tight, 0);
}

TEST(MinkowskiMargin, DegenerateSums) {
  const unsigned seed = vacts::testing::test_seed(1113);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  const std::vector<Vec2> P1 = random_polygon(rng, 9), P2 = random_polygon(rng, 7);
  const Vec6 a = random_unit(rng, 3), b = random_unit(rng, 3), c = random_unit(rng, 3);
  {
    MinkowskiScratch s;  // parallel planes
    s.clear(3);
    add_polygon(s, a, b, P1.data(), 9);
    add_polygon(s, b, a, P2.data(), 7);
    add_polygon(s, a, 2.0 * b, P2.data(), 7);
    add_segment(s, c, 0.0, 2.0);
    check_boxes(s, rng, "parallel planes");
  }
  {
    MinkowskiScratch s;  // parallel edges in different summands: tied normals
    s.clear(3);
    add_polygon(s, a, b, P1.data(), 9);
    add_polygon(s, c, b, P1.data(), 9);
    std::vector<Vec2> shifted = P1;
    for (Vec2& p : shifted)
      p += Vec2(1.0, 0.5);
    add_polygon(s, c, a, shifted.data(), 9);
    const std::vector<Vec2> sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    add_polygon(s, a, c, sq.data(), 4);
    add_segment(s, a, 0.0, 1.0);
    check_boxes(s, rng, "parallel edges");
  }
  {
    MinkowskiScratch s;  // collapsed polygons
    s.clear(3);
    add_polygon(s, a, -a, P1.data(), 9);
    const std::vector<Vec2> pt{{1.0, 2.0}};
    add_polygon(s, b, c, pt.data(), 1);
    const std::vector<Vec2> seg{{1.0, 2.0}, {3.0, 1.0}};
    add_polygon(s, b, c, seg.data(), 2);
    add_polygon(s, b, c, P2.data(), 7);
    check_boxes(s, rng, "collapsed polygons");
  }
  {
    MinkowskiScratch s;  // a centrally symmetric sum: every facet tied with its opposite
    s.clear(3);
    const std::vector<Vec2> sq{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    add_polygon(s, a, b, sq.data(), 4);
    add_polygon(s, b, c, sq.data(), 4);
    add_polygon(s, c, a, sq.data(), 4);
    expect_same_margin(s, Vec6::Zero(), Vec6::Zero(), "symmetric, centred");
  }
  {
    MinkowskiScratch s;  // flat
    s.clear(6);
    add_polygon(s, random_unit(rng, 6), random_unit(rng, 6), P1.data(), 9);
    add_polygon(s, random_unit(rng, 6), random_unit(rng, 6), P2.data(), 7);
    EXPECT_EQ(minkowski_margin(s, Vec6::Zero(), Vec6::Zero()).status, MinkowskiStatus::flat);
  }
}

namespace {
/// analyze with and without the full listing: identical gamma, limiting facet and vertex.
void expect_same_analysis(const System& s, int K, const char* what) {
  Options full, fast;
  full.polygon_rays = fast.polygon_rays = K;
  full.list_facets = true;
  Workspace wf(s, full), wb(s, fast);
  const Analysis& a = analyze(s, wf);
  const Analysis& b = analyze(s, wb);
  ASSERT_EQ(a.status, b.status) << what;
  EXPECT_TRUE(a.wrench_set.facets_listed);
  if (a.status != Status::ok) return;
  EXPECT_FALSE(b.wrench_set.facets_listed);
  ASSERT_EQ(b.wrench_set.facets.size(), 1u) << what;
  EXPECT_EQ(b.limiting_facet, 0);
  const Facet& fa = a.wrench_set.facets[static_cast<size_t>(a.limiting_facet)];
  const Facet& fb = b.wrench_set.facets[0];
  EXPECT_EQ(fa.normal, fb.normal) << what;
  EXPECT_EQ(fa.offset, fb.offset) << what;
  EXPECT_EQ(a.capacity_margin, b.capacity_margin) << what;
  EXPECT_EQ(a.limiting_vertex, b.limiting_vertex) << what;
  std::printf(
      "%s, K = %d: gamma %.12g, %zu facets listed; margin only: %llu candidates, %llu "
      "pruned\n",
      what, K, a.capacity_margin, a.wrench_set.facets.size(),
      static_cast<unsigned long long>(b.wrench_set.candidate_count),
      static_cast<unsigned long long>(b.wrench_set.facets_pruned));
}
}  // namespace

TEST(MinkowskiMargin, CoupledSystemsAsAnalysed) {
  System fc = vacts::testing::flycrane(3);
  expect_same_analysis(fc, 64, "FlyCrane");
  fc.required.disturbance_force = model::Vec3(0.2, 0.2, 0.3);
  fc.required.disturbance_moment = model::Vec3(0.01, 0.01, 0.02);
  expect_same_analysis(fc, 64, "FlyCrane with a disturbance box");
  expect_same_analysis(vacts::testing::point_mass_four(), 64, "point mass under 4 x 2 cables");
  System pm = vacts::testing::point_mass_four();
  pm.required.disturbance_force = model::Vec3(0.5, 0.3, 0.4);
  expect_same_analysis(pm, 32, "point mass with a disturbance box");
  expect_same_analysis(vacts::testing::flycrane(6), 8, "six two-cable quadrotors");
  expect_same_analysis(vacts::testing::flycrane(6), 16, "six two-cable quadrotors");
  // The benchmark's system (about 1 s for its 1,078,734 facets): its seed search finds gamma's
  // facet, so a seed below gamma would prune it.
  expect_same_analysis(vacts::testing::flycrane(6), 32, "six two-cable quadrotors");
}
