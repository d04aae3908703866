// Facets of Minkowski sums of segments and polygons (wrench/minkowski.hpp, docs/model.md §10a):
// checked against CGAL's hull of the summed vertex sets (wrench/hull.hpp), against brute-force
// support values over every vertex of every summand, and on random directions. Seeds printed.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "support/case_study.hpp"
#include "support/coupled_systems.hpp"
#include "support/finite_difference.hpp"
#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/capacity_margin.hpp"
#include "vacts/wrench/hull.hpp"
#include "vacts/wrench/minkowski.hpp"
#include "vacts/wrench/tension_space.hpp"

using namespace vacts;
using namespace vacts::wrench;
using model::System;
using vacts::testing::flycrane;
using vacts::testing::point_mass_four;

namespace {

constexpr double kDeg = M_PI / 180.0;

/// A random convex polygon with K vertices (counter-clockwise) around c: points on a random
/// ellipse at sorted random angles (N).
std::vector<Vec2> random_polygon(std::mt19937& rng, int K) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> ang(static_cast<size_t>(K));
  for (double& a : ang)
    a = 2 * M_PI * u(rng);
  std::sort(ang.begin(), ang.end());
  const Vec2 c(2 + 3 * u(rng), 2 + 3 * u(rng));
  const double ax = 0.5 + 2 * u(rng), ay = 0.5 + 2 * u(rng), rot = 2 * M_PI * u(rng);
  std::vector<Vec2> pts;
  for (double a : ang) {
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

/// The vertex sets of every summand (for CGAL and brute force).
std::vector<std::vector<Vec6>> vertex_sets(const MinkowskiScratch& s) {
  std::vector<std::vector<Vec6>> sets;
  for (const Summand& g : s.summands) {
    std::vector<Vec6> v;
    if (g.dim == 0) v.push_back(g.origin);
    if (g.dim == 1) {
      v.push_back(g.origin);
      v.push_back(g.origin + g.u);
    }
    if (g.dim == 2) {
      for (int k = 0; k < g.count; ++k) {
        const Vec2& p = s.local[static_cast<size_t>(g.first) + static_cast<size_t>(k)];
        v.push_back(g.origin + p.x() * g.e1 + p.y() * g.e2);
      }
    }
    sets.push_back(v);
  }
  return sets;
}

double scale_of(const MinkowskiScratch& s) {
  double sc = 0;
  for (const auto& set : vertex_sets(s)) {
    double m = 0;
    for (const Vec6& v : set)
      m = std::max(m, v.head(s.d).norm());
    sc += m;
  }
  return sc;
}

/// Our facets against CGAL's hull of the summed vertex sets: same count, every normal matched to
/// 1e-9 per component and its offset to 1e-9 (1 + scale) (CGAL's facets are refitted on the
/// points, accurate to rounding, hull.cpp); every offset equals the brute-force support value.
/// Returns the facets.
std::vector<Facet> expect_matches_cgal(MinkowskiScratch& s, const char* what) {
  std::vector<Facet> ours;
  std::uint64_t cand = 0;
  EXPECT_EQ(minkowski_facets(s, ours, cand), MinkowskiStatus::ok) << what;
  const int d = s.d;
  const double scale = scale_of(s);
  for (const Facet& f : ours) {
    EXPECT_NEAR(f.normal.head(d).norm(), 1.0, 1e-12) << what;
    EXPECT_NEAR(f.offset, support_brute_force(s, f.normal), 1e-9 * (1 + scale)) << what;
  }
  std::vector<Vec6> verts;
  EXPECT_EQ(minkowski_sum_vertices(d, vertex_sets(s), verts), HullStatus::ok) << what;
  std::vector<Facet> ref;
  EXPECT_EQ(convex_hull(d, verts, ref, nullptr), HullStatus::ok) << what;
  EXPECT_EQ(ours.size(), ref.size()) << what << ": candidates " << cand;
  int unmatched = 0;
  for (const Facet& r : ref) {
    double best = model::kInf;
    const Facet* bf = nullptr;
    for (const Facet& f : ours) {
      const double e = (f.normal.head(d) - r.normal.head(d)).cwiseAbs().maxCoeff();
      if (e < best) {
        best = e;
        bf = &f;
      }
    }
    if (!(best <= 1e-9)) {
      std::printf("%s: CGAL facet offset %.12g unmatched, nearest normal %.3g away\n", what,
                  r.offset, best);
      ++unmatched;
      continue;
    }
    EXPECT_NEAR(bf->offset, r.offset, 1e-9 * (1 + scale)) << what;
  }
  EXPECT_EQ(unmatched, 0) << what;
  return ours;
}

/// gamma from our facets and from CGAL's equal to 1e-9 (1 + scale) for a random box.
void expect_gamma_matches(MinkowskiScratch& s, std::mt19937& rng, const char* what) {
  std::vector<Facet> ours;
  std::uint64_t cand = 0;
  ASSERT_EQ(minkowski_facets(s, ours, cand), MinkowskiStatus::ok);
  std::vector<Vec6> verts;
  ASSERT_EQ(minkowski_sum_vertices(s.d, vertex_sets(s), verts), HullStatus::ok);
  std::vector<Facet> ref;
  ASSERT_EQ(convex_hull(s.d, verts, ref, nullptr), HullStatus::ok);
  Vec6 c = Vec6::Zero();
  for (const Vec6& v : verts)
    c += v / static_cast<double>(verts.size());
  std::uniform_real_distribution<double> u(0.0, 0.3);
  Vec6 half = Vec6::Zero();
  for (int k = 0; k < s.d; ++k)
    half[k] = u(rng);
  const Margin a = capacity_margin(s.d, ours, c, half);
  const Margin b = capacity_margin(s.d, ref, c, half);
  EXPECT_NEAR(a.gamma, b.gamma, 1e-9 * (1 + scale_of(s))) << what;
}

}  // namespace

TEST(Minkowski, RandomSums3DMatchCgal) {
  const unsigned seed = vacts::testing::test_seed(1101);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> np(0, 6), ns(0, 6), nk(3, 10);
  for (int trial = 0; trial < 16; ++trial) {
    MinkowskiScratch s;
    s.clear(3);
    const int P = np(rng), S = ns(rng);
    if (2 * P + S < 3) continue;
    for (int i = 0; i < P; ++i) {
      const std::vector<Vec2> poly = random_polygon(rng, nk(rng));
      add_polygon(s, random_unit(rng, 3), random_unit(rng, 3), poly.data(),
                  static_cast<int>(poly.size()));
    }
    for (int i = 0; i < S; ++i) {
      std::uniform_real_distribution<double> t(0.0, 5.0);
      const double a = t(rng), b = t(rng);
      add_segment(s, random_unit(rng, 3), std::min(a, b), std::max(a, b));
    }
    char what[64];
    std::snprintf(what, sizeof what, "3-D trial %d: %d polygons, %d segments", trial, P, S);
    expect_matches_cgal(s, what);
    expect_gamma_matches(s, rng, what);
  }
}

TEST(Minkowski, RandomSums6DMatchCgal) {
  const unsigned seed = vacts::testing::test_seed(1102);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  // Small cases: CGAL's 6-D triangulation is the slow part (K <= 16 polygons, <= 3 segments).
  const int cases[][3] = {{3, 0, 4}, {2, 2, 5}, {1, 3, 16}, {3, 1, 3}};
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
    if (2 * cs[0] + cs[1] < 6) continue;
    char what[64];
    std::snprintf(what, sizeof what, "6-D: %d polygons (K %d), %d segments", cs[0], cs[2], cs[1]);
    expect_matches_cgal(s, what);
    expect_gamma_matches(s, rng, what);
  }
}

TEST(Minkowski, DegenerateSums) {
  const unsigned seed = vacts::testing::test_seed(1103);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  const std::vector<Vec2> P1 = random_polygon(rng, 9), P2 = random_polygon(rng, 7);
  const Vec6 a = random_unit(rng, 3), b = random_unit(rng, 3), c = random_unit(rng, 3);
  {
    // Polygons in parallel planes (the same two columns, and the columns swapped) + a segment.
    MinkowskiScratch s;
    s.clear(3);
    add_polygon(s, a, b, P1.data(), 9);
    add_polygon(s, b, a, P2.data(), 7);
    add_polygon(s, a, 2.0 * b, P2.data(), 7);
    add_segment(s, c, 0.0, 2.0);
    expect_matches_cgal(s, "parallel planes");
  }
  {
    // Parallel edges in different summands: the same polygon twice and a translate of it (every
    // edge of the sum is shared by three summands), and a square with a rotated copy.
    MinkowskiScratch s;
    s.clear(3);
    add_polygon(s, a, b, P1.data(), 9);
    add_polygon(s, c, b, P1.data(), 9);
    std::vector<Vec2> shifted = P1;
    for (Vec2& p : shifted)
      p += Vec2(1.0, 0.5);
    add_polygon(s, c, a, shifted.data(), 9);
    const std::vector<Vec2> sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    add_polygon(s, a, c, sq.data(), 4);
    add_segment(s, a, 0.0, 1.0);  // parallel to edges of the square's image
    expect_matches_cgal(s, "parallel edges");
  }
  {
    // A polygon whose columns are parallel collapses to a segment; one of a single point to a
    // point; a two-vertex polygon to a segment.
    MinkowskiScratch s;
    s.clear(3);
    add_polygon(s, a, -a, P1.data(), 9);
    EXPECT_EQ(s.summands.back().dim, 1);
    const std::vector<Vec2> pt{{1.0, 2.0}};
    add_polygon(s, b, c, pt.data(), 1);
    EXPECT_EQ(s.summands.back().dim, 0);
    const std::vector<Vec2> seg{{1.0, 2.0}, {3.0, 1.0}};
    add_polygon(s, b, c, seg.data(), 2);
    EXPECT_EQ(s.summands.back().dim, 1);
    add_polygon(s, b, c, P2.data(), 7);
    expect_matches_cgal(s, "collapsed polygons");
  }
  {
    // Flat sums: two polygons in 6-D span 4 dimensions; polygons in one plane in 3-D.
    MinkowskiScratch s;
    s.clear(6);
    add_polygon(s, random_unit(rng, 6), random_unit(rng, 6), P1.data(), 9);
    add_polygon(s, random_unit(rng, 6), random_unit(rng, 6), P2.data(), 7);
    std::vector<Facet> f;
    std::uint64_t cand = 0;
    EXPECT_EQ(minkowski_facets(s, f, cand), MinkowskiStatus::flat);
    EXPECT_TRUE(f.empty());
    s.clear(3);
    add_polygon(s, a, b, P1.data(), 9);
    add_polygon(s, a + b, a - b, P2.data(), 7);
    add_segment(s, (a + 2 * b).normalized(), 0.0, 1.0);
    EXPECT_EQ(minkowski_facets(s, f, cand), MinkowskiStatus::flat);
  }
}

TEST(Minkowski, FlatWrenchSetIsInfeasibleWithReason) {
  // A rigid payload whose three quadrotors hold their two cables to one attachment point at the
  // centre: every cable wrench has zero moment about it, so W_a spans 3 of 6 dimensions.
  System s = flycrane();
  s.payload.attachments.assign(3, model::Vec3::Zero());
  s.payload.com.setZero();
  Options o;
  o.polygon_rays = 16;
  Workspace ws(s, o);
  const Analysis& a = analyze(s, ws);
  EXPECT_EQ(a.status, Status::infeasible);
  EXPECT_EQ(a.reason, InfeasibleReason::flat_wrench_set) << to_string(a.reason);
  EXPECT_TRUE(a.wrench_set.facets.empty());
}

namespace {
/// gamma of CGAL's hull of the sum of the analysis's tension polygons and intervals.
double cgal_gamma(const System& s, const Analysis& a, size_t* facet_count = nullptr) {
  const int d = a.wrench_set.dimension;
  std::vector<std::vector<Vec6>> sets(static_cast<size_t>(s.n()));
  const model::Mat3& Rp = s.payload.orientation;
  // Columns from the cable directions (the statics model of each quadrotor).
  std::vector<int> first(static_cast<size_t>(s.n()), -1);
  std::vector<Vec6> g(static_cast<size_t>(s.m()));
  for (int i = 0; i < s.m(); ++i) {
    const model::Cable& c = s.cables[static_cast<size_t>(i)];
    std::vector<int> idx;
    for (int k = 0; k < s.m(); ++k)
      if (s.cables[static_cast<size_t>(k)].quadrotor == c.quadrotor) idx.push_back(k);
    QuadStaticsModel q;
    EXPECT_TRUE(build_statics_model(s, c.quadrotor, idx.data(), static_cast<int>(idx.size()), q));
    const Vec3 v = q.cable[idx[0] == i ? 0 : 1].v;
    Vec6 col = Vec6::Zero();
    col.head<3>() = v;
    if (d == 6) {
      const Vec3 xb = Rp * s.payload.attachments[static_cast<size_t>(c.attachment)];
      col.tail<3>() = xb.cross(v) / s.required.moment_scale;
    }
    g[static_cast<size_t>(i)] = col;
  }
  for (int j = 0; j < s.n(); ++j) {
    std::vector<int> idx;
    for (int k = 0; k < s.m(); ++k)
      if (s.cables[static_cast<size_t>(k)].quadrotor == j) idx.push_back(k);
    auto& set = sets[static_cast<size_t>(j)];
    if (idx.size() == 1) {
      const CableResult& cr = a.cables[static_cast<size_t>(idx[0])];
      set.push_back(cr.tension_min * g[static_cast<size_t>(idx[0])]);
      set.push_back(cr.tension_max * g[static_cast<size_t>(idx[0])]);
    } else {
      for (const Vec2& t : a.quadrotors[static_cast<size_t>(j)].polygon) {
        set.push_back(t.x() * g[static_cast<size_t>(idx[0])] +
                      t.y() * g[static_cast<size_t>(idx[1])]);
      }
    }
  }
  std::vector<Vec6> verts;
  EXPECT_EQ(minkowski_sum_vertices(d, sets, verts), HullStatus::ok);
  std::vector<Facet> ref;
  EXPECT_EQ(convex_hull(d, verts, ref, nullptr), HullStatus::ok);
  if (facet_count) *facet_count = ref.size();
  Vec6 c, half;
  required_wrench(s, d, c, half);
  return capacity_margin(d, ref, c, half).gamma;
}
}  // namespace

TEST(Minkowski, FlyCraneFacetsSupportAndDirections) {
  const unsigned seed = vacts::testing::test_seed(1104);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  System s = flycrane();
  s.required.disturbance_force = model::Vec3(0.2, 0.2, 0.3);
  s.required.disturbance_moment = model::Vec3(0.01, 0.01, 0.02);
  Options o;
  o.polygon_rays = 64;
  o.list_facets = true;  // every facet (the default finds the limiting one alone)
  Workspace ws(s, o);
  const Analysis& a = analyze(s, ws);
  ASSERT_EQ(a.status, Status::ok) << message(a.error) << " " << to_string(a.reason);
  for (int j = 0; j < 3; ++j)
    EXPECT_EQ(a.quadrotors[static_cast<size_t>(j)].cables, 2);
  std::printf("FlyCrane K = 64: %zu facets, gamma %.12g\n", a.wrench_set.facets.size(),
              a.capacity_margin);
  // (CGAL's 6-D hull of this sum takes minutes: the random 6-D sums above are the CGAL check.)
  // 1e5 random directions: h(n) - h_B(n) >= gamma for a box inside W_a (gamma > 0): the margin
  // is the distance from the box's vertices to the boundary, the minimum of h - h_B over unit n.
  // The support h(n) of the same sum, rebuilt from the analysis's polygons.
  MinkowskiScratch ms;
  ms.clear(6);
  std::vector<int> idx[3];
  for (int i = 0; i < s.m(); ++i)
    idx[s.cables[static_cast<size_t>(i)].quadrotor].push_back(i);
  for (int j = 0; j < 3; ++j) {
    QuadStaticsModel q;
    ASSERT_TRUE(build_statics_model(s, j, idx[j].data(), 2, q));
    Vec6 g[2];
    for (int k = 0; k < 2; ++k) {
      const int i = idx[j][static_cast<size_t>(k)];
      g[k] = Vec6::Zero();
      g[k].head<3>() = q.cable[static_cast<size_t>(k)].v;
      g[k].tail<3>() =
          (s.payload.orientation *
           s.payload.attachments[static_cast<size_t>(s.cables[static_cast<size_t>(i)].attachment)])
              .cross(q.cable[static_cast<size_t>(k)].v) /
          s.required.moment_scale;
    }
    const auto& poly = a.quadrotors[static_cast<size_t>(j)].polygon;
    add_polygon(ms, g[0], g[1], poly.data(), static_cast<int>(poly.size()));
  }
  Vec6 c, half;
  required_wrench(s, 6, c, half);
  double worst = model::kInf;
  for (int r = 0; r < 100000; ++r) {
    const Vec6 n = random_unit(rng, 6);
    double hb = 0;
    for (int k = 0; k < 6; ++k)
      hb += n[k] * c[k] + std::abs(n[k]) * half[k];
    worst = std::min(worst, support(ms, n) - hb);
  }
  std::printf("min over 1e5 directions of h - h_B: %.9g (gamma %.9g)\n", worst, a.capacity_margin);
  if (a.capacity_margin > 0) EXPECT_GE(worst, a.capacity_margin - 1e-9);
  // Every facet is a facet: offset = brute-force support, and the maximising vertices of the
  // summands (within 1e-9 (1 + scale) of each one's maximum) span d-1 dimensions.
  const auto sets = vertex_sets(ms);
  const double scale = scale_of(ms);
  for (const Facet& f : a.wrench_set.facets) {
    EXPECT_NEAR(f.offset, support_brute_force(ms, f.normal), 1e-9 * (1 + scale));
    Eigen::MatrixXd D(6, 0);
    for (const auto& set : sets) {
      double best = -model::kInf;
      for (const Vec6& v : set)
        best = std::max(best, f.normal.dot(v));
      const Vec6* first = nullptr;
      for (const Vec6& v : set) {
        if (f.normal.dot(v) < best - 1e-9 * (1 + scale)) continue;
        if (!first) {
          first = &v;
          continue;
        }
        D.conservativeResize(6, D.cols() + 1);
        D.col(D.cols() - 1) = v - *first;
      }
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(D);
    lu.setThreshold(1e-9);
    EXPECT_EQ(lu.rank(), 5);
  }
  // And the limiting facet attains it.
  const Facet& lf = a.wrench_set.facets[static_cast<size_t>(a.limiting_facet)];
  EXPECT_NEAR(lf.offset, support_brute_force(ms, lf.normal), 1e-9 * 100);
}

TEST(Minkowski, PointMassFourQuadrotorsMatchesCgal) {
  // The tension polygons have vertices collinear to rounding (rays ending on one straight
  // constraint): add_polygon drops them, else their edges would double facets that CGAL merges.
  System s = point_mass_four();
  Options o;
  o.polygon_rays = 24;  // CGAL's incremental sum of four 3-D polygons stays about a second
  o.list_facets = true;
  Workspace ws(s, o);
  const Analysis& a = analyze(s, ws);
  ASSERT_EQ(a.status, Status::ok) << message(a.error) << " " << to_string(a.reason);
  std::printf("point mass, 4 x 2 cables, K = 24: %zu facets, gamma %.12g\n",
              a.wrench_set.facets.size(), a.capacity_margin);
  size_t ref_count = 0;
  EXPECT_NEAR(a.capacity_margin, cgal_gamma(s, a, &ref_count), 1e-9 * (1 + 100));
  EXPECT_EQ(a.wrench_set.facets.size(), ref_count);
}

TEST(Minkowski, WorkEstimate) {
  // FlyCrane: two polygons whole, the third's K edges: 3 K candidates.
  const WorkEstimate w = estimate_work(flycrane(), Options{});
  EXPECT_EQ(w.dimension, 6);
  EXPECT_EQ(w.polygons, 3);
  EXPECT_EQ(w.segments, 0);
  EXPECT_EQ(w.polygon_vertices, 64);
  EXPECT_DOUBLE_EQ(w.candidate_faces, 3 * 64);
  // Point mass, four polygons in 3-D: 4 planes (2 normals each) + C(4,2) K K/2 edge pairs.
  const WorkEstimate p = estimate_work(point_mass_four(), Options{});
  EXPECT_DOUBLE_EQ(p.candidate_faces, 4 * 2 + 6 * 64 * 32);
  // All segments: the hyperplane shifting's C(m, d-1).
  const WorkEstimate z = estimate_work(3, 3, 0, 64);
  EXPECT_DOUBLE_EQ(z.candidate_faces, 3);
}
