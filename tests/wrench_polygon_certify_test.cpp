// Certified rays of tension polygons (docs/model.md §11 "Polygons"): the two-cable slack kernel
// against the statics it encloses, its enclosures against sampled values and slopes, and the
// rays' certificates against dense scans (seeded; each test prints its seed).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cfenv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "support/coupled_systems.hpp"
#include "vacts/model/system.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/polygon_certify.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/tension_space.hpp"

namespace {

using namespace vacts;
using namespace vacts::wrench;
using model::System;

QuadStaticsModel model_of(const System& s, int j) {
  const std::vector<int> idx = model::cable_indices_on(s, j);
  QuadStaticsModel q;
  EXPECT_EQ(idx.size(), 2u);
  EXPECT_TRUE(build_statics_model(s, j, idx.data(), 2, q));
  return q;
}

/// The slacks of quad_statics + constraint_slacks at tensions t (the double path the tables use).
int statics_slacks(const QuadStaticsModel& q, const double* t, double* out) {
  QuadStaticsState st;
  quad_statics(q, t, st);
  return constraint_slacks(q, st, out);
}

/// FlyCrane variants: the three exit kinds, random yaw offsets, COM and f_min (seeded).
std::vector<System> systems(std::mt19937_64& rng) {
  std::vector<System> out;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 12; ++k) {
    System s = k % 4 == 3 ? vacts::testing::point_mass_four() : vacts::testing::flycrane(3);
    for (auto& q : s.quadrotors) {
      q.yaw += 0.3 * u(rng);
      q.body.com = model::Vec3(0.01 * u(rng), 0.01 * u(rng), -0.02 + 0.01 * u(rng));
      q.body.thrust_min = k % 2 == 0 ? 0.0 : 0.3 + 0.2 * u(rng);
      if (k % 3 == 1) q.winch.exit = model::ExitModel::fixed;
    }
    if (k % 3 == 2) s.has_winch = false;  // ACTS: the attachments
    out.push_back(s);
  }
  return out;
}

/// The bits of a double (bitwise comparisons: -0 and 0 differ, a NaN equals itself).
std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

/// A seeded generator, its seed printed (every random test here).
std::mt19937_64 seeded(unsigned seed) {
  std::printf("seed %u\n", seed);
  return std::mt19937_64(seed);
}

/// The tensions t* where q's thrust is horizontal along its heading d, so that b2 = b3 x d /
/// |b3 x d| is undefined: f_z = 0 and f x d = 0 (f = W e3 + t_a v_a + t_b v_b; negative
/// tensions, which the enclosures take as any other).
Vec2 horizontal_thrust(const QuadStaticsModel& q) {
  const Vec3 &va = q.cable[0].v, &vb = q.cable[1].v;
  const double W = q.mass * q.g0, cy = q.cos_yaw, sy = q.sin_yaw;
  const double m11 = va.z(), m12 = vb.z(), m21 = va.y() * cy - va.x() * sy,
               m22 = vb.y() * cy - vb.x() * sy, det = m11 * m22 - m12 * m21;
  return Vec2(-W * m22 / det, W * m21 / det);
}

/// An interior point of q's tension polygon, the best of an 11 x 11 grid of [1.5, 16.5]^2 N (as
/// tension_polygon's): false where even that point's slack is below 0.05 (no ray test from it).
bool interior_point(const QuadStaticsModel& q, Vec2& p0) {
  double best = -1.0;
  for (int a = 1; a < 12; ++a) {
    for (int b = 1; b < 12; ++b) {
      const Vec2 t(1.5 * a, 1.5 * b);
      const double h = feasibility(q, t.data());
      if (h > best) {
        best = h;
        p0 = t;
      }
    }
  }
  return best > 0.05;
}

/// f(q, hc, j) for every quadrotor j of the random systems drawn from `rng`: its model and kernel.
template <class F>
void each_quadrotor(std::mt19937_64& rng, F&& f) {
  for (const System& s : systems(rng)) {
    for (int j = 0; j < s.n(); ++j) {
      const QuadStaticsModel q = model_of(s, j);
      const TwoCableFeasibility hc(q);
      f(q, hc, j);
    }
  }
}

// The kernel is the real function of quad_statics + constraint_slacks: on doubles the two agree to
// rounding (1e-12 in normalised slack: the body axes come from identities exact in the reals,
// computed in another order, on slacks of order 1 and tensions up to ~40 N).
TEST(PolygonCertify, KernelIsTheStaticsOfTwoCables) {
  std::mt19937_64 rng = seeded(20261224);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int points = 0;
  each_quadrotor(rng, [&](const QuadStaticsModel& q, const TwoCableFeasibility& hc, int j) {
    ASSERT_EQ(hc.count(), constraint_count(q));
    for (int p = 0; p < 50; ++p) {
      const double t[2] = {30.0 * u(rng), 30.0 * u(rng)};
      double a[10], b[10];
      statics_slacks(q, t, a);
      QuadStaticsState st;
      quad_statics(q, t, st);
      if (!st.attitude_ok) continue;
      ASSERT_TRUE(hc.slacks_of(t, b));
      for (int k = 0; k < hc.count(); ++k)
        EXPECT_NEAR(b[k], a[k], 1e-12) << "system quadrotor " << j << " slack " << k;
      ++points;
    }
  });
  EXPECT_GT(points, 1500);
}

// The enclosures over a segment of a ray hold the kernel's values at 201 points of it and the
// chord slopes between them (up to the doubles' own rounding, 1e-12), and the rounding mode is
// restored (a value-sensitive sum after it: 1 + 2^-53 rounds to 1 only to nearest).
TEST(PolygonCertify, RayEnclosuresHoldValuesAndSlopes) {
  std::mt19937_64 rng = seeded(20261225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int segments = 0;
  each_quadrotor(rng, [&](const QuadStaticsModel& q, const TwoCableFeasibility& hc, int j) {
    // Short and long segments (to 20 N: the thrust's direction turns far, its components and
    // |f| not monotone over many of them, which the geometric tightening must respect).
    for (int r = 0; r < 12; ++r) {
      const Vec2 p0(30.0 * u(rng), 30.0 * u(rng));
      const double ang = 2.0 * std::numbers::pi * u(rng);
      const Vec2 dir(std::cos(ang), std::sin(ang));
      const double width = r % 3 == 0 ? 1e-3 : (r % 3 == 1 ? 3.0 : 20.0);
      const double a = 5.0 * u(rng) - 2.5, b = a + width * u(rng);
      SlackEnclosure e[10];
      if (!enclose_ray_slacks(hc, p0, dir, a, b, e)) continue;
      EXPECT_EQ(std::fegetround(), FE_TONEAREST);
      volatile double one = 1.0, tiny = 0x1p-53;
      EXPECT_EQ(one + tiny, 1.0);
      double prev[10] = {};
      double s_prev = 0.0;
      for (int i = 0; i <= 200; ++i) {
        const double sv = a + (b - a) * i / 200.0;
        const Vec2 t = p0 + sv * dir;
        double g[10];
        if (!hc.slacks_of(t.data(), g)) continue;
        for (int k = 0; k < hc.count(); ++k) {
          EXPECT_GE(g[k], e[k].lower - 1e-12) << k;
          EXPECT_LE(g[k], e[k].upper + 1e-12) << k;
          if (i > 0 && sv - s_prev > 1e-3 * (b - a)) {
            const double slope = (g[k] - prev[k]) / (sv - s_prev);
            const double slack = 1e-12 / (sv - s_prev);  // the values' rounding over the step
            EXPECT_GE(slope, e[k].dlower - slack) << k;
            EXPECT_LE(slope, e[k].dupper + slack) << k;
          }
          prev[k] = g[k];
        }
        s_prev = sv;
      }
      ++segments;
    }
  });
  EXPECT_GT(segments, 300);
}

// The thrust's enclosures along rays (tightened from its geometry) hold f / |f|, |f| and their
// chord slopes at 2001 points of random segments, short and long, with tensions of either sign
// (the enclosures hold for any t): segments over which a component of b3, or |f|, is not
// monotone are counted, and must occur (removing a monotonicity test fails this).
TEST(PolygonCertify, RayThrustEnclosuresHoldTheThrust) {
  std::mt19937_64 rng = seeded(20261227);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int segments = 0, turning = 0, dipping = 0;
  each_quadrotor(rng, [&](const QuadStaticsModel& q, const TwoCableFeasibility& hc, int j) {
    const double W = q.mass * q.g0;
    for (int r = 0; r < 30; ++r) {
      const Vec2 p0(60.0 * u(rng) - 30.0, 60.0 * u(rng) - 30.0);
      const double ang = 2.0 * std::numbers::pi * u(rng);
      const Vec2 dir(std::cos(ang), std::sin(ang));
      const double width = r % 3 == 0 ? 0.1 : (r % 3 == 1 ? 5.0 : 40.0);
      const double a = 10.0 * u(rng) - 5.0, b = a + width * u(rng);
      const ThrustEnclosure e = enclose_ray_thrust(hc, p0, dir, a, b);
      if (!e.ok) continue;
      ++segments;
      model::Vec3 prev_b3 = model::Vec3::Zero();
      double prev_n = 0.0, prev_s = 0.0;
      bool first = true;
      int sign[4] = {0, 0, 0, 0}, changes[4] = {0, 0, 0, 0};
      for (int i = 0; i <= 2000; ++i) {
        const double sv = a + (b - a) * i / 2000.0;
        const Vec2 t = p0 + sv * dir;
        const model::Vec3 f =
            t.x() * q.cable[0].v + t.y() * q.cable[1].v + W * model::Vec3::UnitZ();
        const double n = f.norm();
        const model::Vec3 b3 = f / n;
        for (int k = 0; k < 3; ++k) {
          EXPECT_GE(b3[k], e.b3_lower[k] - 1e-12) << k;
          EXPECT_LE(b3[k], e.b3_upper[k] + 1e-12) << k;
        }
        EXPECT_GE(n, e.norm_lower - 1e-12 * n);
        EXPECT_LE(n, e.norm_upper + 1e-12 * n);
        if (!first && sv - prev_s > 0.0) {
          const double h = sv - prev_s, slack = 1e-11 / h;
          for (int k = 0; k < 4; ++k) {
            const double slope = k < 3 ? (b3[k] - prev_b3[k]) / h : (n - prev_n) / h;
            const double lo = k < 3 ? e.db3_lower[k] : e.dnorm_lower;
            const double hi = k < 3 ? e.db3_upper[k] : e.dnorm_upper;
            EXPECT_GE(slope, lo - slack) << k;
            EXPECT_LE(slope, hi + slack) << k;
            const int sg = slope > 1e-9 ? 1 : (slope < -1e-9 ? -1 : 0);
            if (sg != 0 && sign[k] != 0 && sg != sign[k]) ++changes[k];
            if (sg != 0) sign[k] = sg;
          }
        }
        prev_b3 = b3;
        prev_n = n;
        prev_s = sv;
        first = false;
      }
      turning += (changes[0] + changes[1] + changes[2]) > 0 ? 1 : 0;
      dipping += changes[3] > 0 ? 1 : 0;
    }
  });
  std::printf("%d segments: %d with a component of b3 not monotone, %d with |f| not\n", segments,
              turning, dipping);
  EXPECT_GT(segments, 1000);
  EXPECT_GT(turning, 50);
  EXPECT_GT(dipping, 20);
}

/// h(s) along a ray: the minimum slack of the statics (the physics; the box is the caller's).
struct RayH {
  const QuadStaticsModel* q;
  Vec2 p0, dir;
  double operator()(double s) const {
    const Vec2 t = p0 + s * dir;
    return feasibility(*q, t.data());
  }
};

// Rays from an interior point of FlyCrane polygons: the first exit found by a dense scan (10^4
// points, then bisection to 1e-12 N) is certified as the end; an end past the exit (the march
// stepped over it) is corrected to within the tolerance of the exit; an end short of it, with an
// infeasible point claimed within tol, is not certified.
TEST(PolygonCertify, RaysAgainstADenseScan) {
  std::mt19937_64 rng = seeded(20261226);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double tol = 1e-9;
  int exact = 0, corrected = 0, refused = 0;
  each_quadrotor(rng, [&](const QuadStaticsModel& q, const TwoCableFeasibility& hc, int j) {
    Vec2 p0;
    if (!interior_point(q, p0)) return;
    const RayOrigin origin = ray_origin(hc, p0);
    ASSERT_TRUE(origin.ok && origin.feasible);
    for (int r = 0; r < 12; ++r) {
      const double ang = 2.0 * std::numbers::pi * u(rng);
      const RayH h{&q, p0, Vec2(std::cos(ang), std::sin(ang))};
      // The box of positive tensions along the ray, capped at 40 N.
      double smax = 40.0;
      for (int a = 0; a < 2; ++a)
        if (h.dir[a] < -1e-12) smax = std::min(smax, -p0[a] / h.dir[a]);
      const int n = 10000;
      double s_in = -1.0, s_x = -1.0;
      for (int i = 1; i <= n; ++i) {
        const double sv = smax * i / n;
        if (h(sv) < 0.0) {
          s_in = smax * (i - 1) / n;
          s_x = sv;
          break;
        }
      }
      if (s_in < 0.0) continue;  // no exit inside the box
      while (s_x - s_in > 1e-12) {
        const double m = 0.5 * (s_in + s_x);
        (h(m) >= 0.0 ? s_in : s_x) = m;
      }
      // (a) the exit itself.
      const RayCertificate c = certify_ray(hc, origin, h.dir, s_in, s_in + 2 * tol, false, tol, h);
      EXPECT_EQ(std::fegetround(), FE_TONEAREST);
      if (c.certified) {
        EXPECT_FALSE(c.corrected);
        EXPECT_EQ(c.end, s_in);
        ++exact;
      } else {
        ++refused;  // a tangency or a degenerate attitude within the end accuracy: counted
      }
      // (b) an end past the exit (as if the march had stepped over an infeasible part to a
      // feasible one beyond): corrected to the exit, within the tolerance.
      const double past = std::min(s_in + 0.5 * (smax - s_in), s_in + 3.0);
      const RayCertificate d = certify_ray(hc, origin, h.dir, past, past + 2 * tol, false, tol, h);
      EXPECT_TRUE(d.corrected) << "ray " << r;
      if (d.certified) {
        EXPECT_NEAR(d.end, s_in, 2 * tol);
        EXPECT_GE(h(d.end), 0.0);
        ++corrected;
      }
      // (c) an end short of the exit, claimed infeasible 2 tol beyond: not certified.
      const double short_end = 0.5 * s_in;
      const RayCertificate e =
          certify_ray(hc, origin, h.dir, short_end, short_end + 2 * tol, false, tol, h);
      EXPECT_FALSE(e.certified) << "ray " << r << " short end " << short_end;
    }
  });
  std::printf("%d exits certified, %d ends past the exit corrected, %d not certified\n", exact,
              corrected, refused);
  EXPECT_GT(exact, 100);
  EXPECT_GT(corrected, 100);
  EXPECT_LE(refused, exact / 20);
}

// The rays' batches (docs/model.md §11 "Polygons"): each lane of a batch of 4 or 8 rays, points
// and segments, is bitwise the enclosure of its ray alone (memcmp), on random systems, rays and
// segments, including batches that a lane's segment through a degenerate attitude splits (the
// other lanes then evaluated one by one); and classify_rays gives every ray the same verdict, exit
// segment and enclosure count whatever the batch width.
TEST(PolygonCertify, RayBatchesAreBitwiseOneByOne) {
  std::mt19937_64 rng = seeded(20261227);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int batches = 0, lanes_used = 1, rays_classified = 0, split = 0;
  each_quadrotor(rng, [&](const QuadStaticsModel& qm, const TwoCableFeasibility& hc, int) {
    // A segment through t* (horizontal_thrust) cannot be enclosed, and splits the batch that
    // holds it.
    const Vec2 t_star = horizontal_thrust(qm);
    for (int r = 0; r < 7; ++r) {
      const Vec2 p0(20.0 * u(rng), 20.0 * u(rng));
      Vec2 dir[8];
      double a[8], b[8];
      for (int i = 0; i < 8; ++i) {
        const double ang = 2.0 * std::numbers::pi * u(rng);
        dir[i] = Vec2(std::cos(ang), std::sin(ang));
        a[i] = 10.0 * u(rng);
        b[i] = a[i] + (r % 2 == 0 ? 1e-3 : 8.0) * u(rng);
      }
      if (r == 6) {  // lane 2 through t*
        const double d = (t_star - p0).norm();
        dir[2] = (t_star - p0) / d;
        a[2] = d - 0.01;
        b[2] = d + 0.01;
      }
      const int n = r == 0 || r == 6 ? 8 : 2 + r;  // full and partial batches
      for (const bool derivative : {false, true}) {
        bool ok1[8], okw[8];
        SlackEnclosure e1[80], ew[80];
        for (int i = 0; i < n; ++i) {
          enclose_ray_slacks_batch(hc, p0, dir + i, a + i, b + i, 1, 1, derivative, ok1 + i,
                                   e1 + static_cast<std::ptrdiff_t>(10) * i);
        }
        if (r == 6 && derivative) {
          EXPECT_FALSE(ok1[2]) << "the segment through t* = " << t_star.transpose();
          split += ok1[2] ? 0 : 1;
        }
        for (const int lanes : {4, 8}) {
          const int used =
              enclose_ray_slacks_batch(hc, p0, dir, a, b, n, lanes, derivative, okw, ew);
          lanes_used = std::max(lanes_used, used);
          for (int i = 0; i < n; ++i) {
            ASSERT_EQ(okw[i], ok1[i]) << "lane " << i;
            const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(10) * i;
            if (ok1[i]) {
              EXPECT_EQ(std::memcmp(ew + at, e1 + at, sizeof(SlackEnclosure) * hc.count()), 0)
                  << "lane " << i << " of " << used;
            }
          }
          ++batches;
        }
      }
      // Whole rays: classify_rays with 1, 4 and 8 lanes.
      const RayOrigin origin = ray_origin(hc, p0);
      RayQuery q[8];
      for (int i = 0; i < 8; ++i)
        q[i] = RayQuery{dir[i], b[i], b[i] + 2e-9};
      RayClass c1[8], cw[8];
      classify_rays(hc, origin, q, 8, 4e-9, c1, 1);
      for (const int lanes : {4, 8}) {
        classify_rays(hc, origin, q, 8, 4e-9, cw, lanes);
        for (int i = 0; i < 8; ++i) {
          EXPECT_EQ(cw[i].verdict, c1[i].verdict) << i;
          EXPECT_EQ(cw[i].enclosures, c1[i].enclosures) << i;
          EXPECT_EQ(bits(cw[i].exit_a), bits(c1[i].exit_a)) << i;
          EXPECT_EQ(bits(cw[i].exit_b), bits(c1[i].exit_b)) << i;
        }
      }
      rays_classified += 8;
    }
  });
  std::printf(
      "%d batches compared (%d split by a segment through t*), widest %d lanes; %d rays "
      "classified\n",
      batches, split, lanes_used, rays_classified);
  EXPECT_GT(batches, 500);
  EXPECT_GT(split, 20);
}

// The emptiness proof's batches of boxes: each lane bitwise the box's enclosure alone, on random
// boxes from 1e-6 N to 30 N wide, and boxes holding t* (the thrust horizontal along the heading:
// not enclosable) among others, whose lanes are then evaluated one by one.
TEST(PolygonCertify, BoxBatchesAreBitwiseOneByOne) {
  std::mt19937_64 rng = seeded(20261230);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0, refused = 0, lanes_used = 1;
  each_quadrotor(rng, [&](const QuadStaticsModel& qm, const TwoCableFeasibility& hc, int) {
    const Vec2 t_star = horizontal_thrust(qm);
    for (int r = 0; r < 6; ++r) {
      Vec2 lo[8], hi[8];
      for (int i = 0; i < 8; ++i) {
        const double w = std::pow(10.0, -6.0 + 7.5 * u(rng));
        lo[i] = Vec2(40.0 * u(rng), 40.0 * u(rng));
        hi[i] = lo[i] + Vec2(w * u(rng), w * u(rng));
      }
      if (r == 5) {  // box 3 around t*
        lo[3] = t_star - Vec2(0.01, 0.01);
        hi[3] = t_star + Vec2(0.01, 0.01);
      }
      const int n = r == 0 || r == 5 ? 8 : 2 + r;
      bool ok1[8], okw[8];
      SlackEnclosure e1[80], ew[80];
      for (int i = 0; i < n; ++i) {
        enclose_box_slacks_batch(hc, lo + i, hi + i, 1, 1, ok1 + i,
                                 e1 + static_cast<std::ptrdiff_t>(10) * i);
      }
      if (r == 5) {
        EXPECT_FALSE(ok1[3]) << "the box around t* = " << t_star.transpose();
        refused += ok1[3] ? 0 : 1;
      }
      for (const int lanes : {4, 8}) {
        lanes_used = std::max(lanes_used, enclose_box_slacks_batch(hc, lo, hi, n, lanes, okw, ew));
        for (int i = 0; i < n; ++i) {
          ASSERT_EQ(okw[i], ok1[i]) << "box " << i;
          const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(10) * i;
          if (ok1[i]) {
            EXPECT_EQ(std::memcmp(ew + at, e1 + at, sizeof(SlackEnclosure) * hc.count()), 0)
                << "box " << i;
          }
          ++compared;
        }
      }
    }
  });
  std::printf("%d boxes compared, %d batches with a box around t*, widest %d lanes\n", compared,
              refused, lanes_used);
  EXPECT_GT(compared, 1500);
  EXPECT_GT(refused, 20);
}

// certify_rays (the rays' enclosures in batches, the rays after a corrected one marched again)
// against certifying one ray after the other, each march from the ray before's certified end: a
// march that places every third ray's end past its exit (the march stepped over it, so the
// certification corrects it), and the next ray's past its exit as well when it starts from an
// uncorrected end. The same ends (bitwise), evaluations, enclosures and flags; the rays after a
// corrected one are marched again.
TEST(PolygonCertify, CertifyRaysIsRayAfterRay) {
  std::mt19937_64 rng = seeded(20261228);
  const double tol = 1e-9;
  const int K = 24;  // more than classify_rays groups together (16)
  int polygons = 0, corrected_rays = 0, remarched = 0;
  each_quadrotor(rng, [&](const QuadStaticsModel& q, const TwoCableFeasibility& hc, int) {
    Vec2 p0;
    if (!interior_point(q, p0)) return;
    const RayOrigin origin = ray_origin(hc, p0);
    // Each ray's first exit by a scan of 2000 points and bisection (smax where none is found).
    double exit[K], smax[K];
    for (int r = 0; r < K; ++r) {
      const RayH h{
          &q, p0,
          Vec2(std::cos(2 * std::numbers::pi * r / K), std::sin(2 * std::numbers::pi * r / K))};
      smax[r] = 40.0;
      for (int a = 0; a < 2; ++a)
        if (h.dir[a] < -1e-12) smax[r] = std::min(smax[r], -p0[a] / h.dir[a]);
      double s_in = smax[r], s_x = smax[r];
      for (int i = 1; i <= 2000; ++i) {
        if (h(smax[r] * i / 2000) < 0.0) {
          s_in = smax[r] * (i - 1) / 2000;
          s_x = smax[r] * i / 2000;
          break;
        }
      }
      while (s_x - s_in > tol) {
        const double m = 0.5 * (s_in + s_x);
        (h(m) >= 0.0 ? s_in : s_x) = m;
      }
      exit[r] = s_in;
    }
    int marches = 0;
    const auto march = [&](int r, double r_prev) {
      ++marches;
      RayMarch m;
      m.dir = Vec2(std::cos(2 * std::numbers::pi * r / K), std::sin(2 * std::numbers::pi * r / K));
      m.smax = smax[r];
      const bool wrong_start = r > 0 && r_prev > exit[r - 1] + 0.5;  // from an uncorrected end
      const bool past = exit[r] < smax[r] - 1.0 && (r % 3 == 1 || wrong_start);
      m.s_hit = past ? exit[r] + 0.5 : exit[r];
      m.s_out = m.s_hit < smax[r] ? m.s_hit + tol : m.s_hit;
      m.evaluations = 10 + r + (wrong_start ? 100 : 0);
      return m;
    };
    const auto along = [&](const Vec2& dir) { return RayH{&q, p0, dir}; };
    // One ray after the other.
    std::vector<double> ends;
    RaysCertificate want;
    double r_prev = -1.0;
    for (int r = 0; r < K; ++r) {
      const RayMarch m = march(r, r_prev);
      const bool at_box = !(m.s_out > m.s_hit) || m.s_out >= m.smax - tol;
      const double s_check = std::min(std::max(m.s_out, m.s_hit + 2.0 * tol), m.smax);
      const RayCertificate c =
          certify_ray(hc, origin, m.dir, m.s_hit, s_check, at_box, tol, along(m.dir));
      want.evaluations += m.evaluations;
      want.enclosures += c.enclosures;
      want.certified = want.certified && c.certified;
      want.corrected = want.corrected || c.corrected;
      corrected_rays += c.corrected ? 1 : 0;
      ends.push_back(c.end);
      r_prev = c.end;
    }
    marches = 0;
    std::vector<RayMarch> rays;
    std::vector<RayQuery> queries;
    std::vector<RayClass> classes;
    const RaysCertificate got =
        certify_rays(hc, origin, K, tol, march, along, rays, queries, classes);
    EXPECT_EQ(got.evaluations, want.evaluations);
    EXPECT_EQ(got.enclosures, want.enclosures);
    EXPECT_EQ(got.certified, want.certified);
    EXPECT_EQ(got.corrected, want.corrected);
    ASSERT_EQ(rays.size(), static_cast<size_t>(K));
    for (int r = 0; r < K; ++r) {
      EXPECT_EQ(bits(rays[static_cast<size_t>(r)].s_hit), bits(ends[static_cast<size_t>(r)]))
          << "ray " << r;
    }
    remarched += marches - K;
    ++polygons;
  });
  std::printf("%d polygons, %d rays corrected, %d rays marched again\n", polygons, corrected_rays,
              remarched);
  EXPECT_GT(polygons, 10);
  EXPECT_GT(corrected_rays, 50);
  EXPECT_GT(remarched, 50);
}

// tension_polygon with certification: the same polygon, bit for bit, every ray certified on the
// FlyCrane and the four-quadrotor point mass.
TEST(PolygonCertify, PolygonsOfTheStudiesAreCertifiedAndUnchanged) {
  for (const System& s : {vacts::testing::flycrane(3), vacts::testing::point_mass_four()}) {
    for (int j = 0; j < s.n(); ++j) {
      const QuadStaticsModel q = model_of(s, j);
      for (const int rays : {16, 64}) {
        Options plain, cert;
        plain.polygon_rays = cert.polygon_rays = rays;
        cert.certify = true;
        std::vector<Vec2> p1, p2;
        PolygonScratch sc;
        const TensionPolygon a = tension_polygon(q, plain, p1, sc);
        const TensionPolygon b = tension_polygon(q, cert, p2, sc);
        EXPECT_FALSE(a.certified);
        EXPECT_TRUE(b.certified) << "quadrotor " << j << ", " << rays << " rays";
        EXPECT_FALSE(b.corrected);
        EXPECT_GT(b.enclosures, rays);
        ASSERT_EQ(p1.size(), p2.size());
        for (size_t v = 0; v < p1.size(); ++v) {
          EXPECT_EQ(p1[v].x(), p2[v].x());
          EXPECT_EQ(p1[v].y(), p2[v].y());
        }
        EXPECT_EQ(std::fegetround(), FE_TONEAREST);
      }
    }
  }
}

}  // namespace

namespace {

// Emptiness (docs/model.md §11 "Polygons"): raising f_min shrinks T to nothing. Where the 9 x 9
// grid of tension_polygon sees no feasible point, certification either proves the box empty (a
// dense 300 x 300 scan of it then finds no feasible point either) or finds a feasible sub-box
// the grid missed (the polygon is then non-empty, corrected, its rays certified); where the grid
// sees one, the polygon is the same with and without certification.
TEST(PolygonCertify, EmptyPolygonsProvenOrCorrected) {
  int proven = 0, corrected = 0, open = 0, nonempty = 0, most = 0;
  for (int step = 0; step < 160; ++step) {
    System s = vacts::testing::flycrane(3);
    s.quadrotors[0].body.thrust_min = 0.05 * step;  // f_max = 8 N
    const QuadStaticsModel q = model_of(s, 0);
    Options plain, cert;
    plain.polygon_rays = cert.polygon_rays = 16;
    cert.certify = true;
    std::vector<Vec2> p1, p2;
    PolygonScratch sc;
    const TensionPolygon a = tension_polygon(q, plain, p1, sc);
    const TensionPolygon b = tension_polygon(q, cert, p2, sc);
    if (!a.empty) {
      ++nonempty;
      EXPECT_FALSE(b.empty);
      EXPECT_EQ(p1.size(), p2.size()) << "f_min " << 0.05 * step;
      continue;
    }
    if (!b.empty) {  // the grid missed T: found, corrected, certified
      EXPECT_TRUE(b.corrected);
      EXPECT_TRUE(b.certified) << "f_min " << 0.05 * step;
      ++corrected;
      most = std::max(most, b.enclosures);
      continue;
    }
    if (!b.certified) {
      int found = 0;
      for (int i = 0; i <= 1000; ++i) {
        for (int k = 0; k <= 1000; ++k) {
          const double t[2] = {40.0 * i / 1000, 40.0 * k / 1000};
          found += feasibility(q, t) >= 0.0 ? 1 : 0;
        }
      }
      std::printf("f_min %.2f: not proven (%d enclosures), %d feasible of 10^6\n", 0.05 * step,
                  b.enclosures, found);
      ++open;
      continue;
    }
    ++proven;
    most = std::max(most, b.enclosures);
    // The box of tension_polygon contains T (the ratings, the total thrust): a dense scan of
    // [0, 40]^2 finds no feasible point.
    for (int i = 0; i <= 300; ++i) {
      for (int k = 0; k <= 300; ++k) {
        const double t[2] = {40.0 * i / 300, 40.0 * k / 300};
        ASSERT_LT(feasibility(q, t), 0.0)
            << "f_min " << 0.05 * step << " at " << t[0] << ", " << t[1];
      }
    }
  }
  std::printf(
      "%d polygons non-empty, %d empty proven, %d corrected, %d undecided (%d enclosures at "
      "most)\n",
      nonempty, proven, corrected, open, most);
  EXPECT_GT(nonempty, 10);
  EXPECT_GT(proven, 10);
  EXPECT_LE(open, 2);
  EXPECT_GT(corrected, 0);  // the grid does miss small T: these rows are the reason
}

// The FlyCrane study with every quadrotor's f_min raised to 4.5 N (f_max 6 N): each T is a thin
// region that the 9 x 9 grid misses, so the uncertified analysis calls the system infeasible;
// certified, each polygon is found (the row corrected to ok) and certified, and a dense scan of
// each quadrotor's box (400 x 400) finds feasible points, independently (docs/model.md §11
// "Polygons").
TEST(PolygonCertify, TheFlyCraneStudysThinTensionSpacesAreFound) {
  study::Study st = study::load(std::string(VACTS_SOURCE_DIR) + "/studies/flycrane/flycrane.yaml");
  for (auto& q : st.system.quadrotors)
    q.body.thrust_min = 4.5;
  Options plain;
  plain.polygon_rays = st.analysis.polygon_rays;
  Options cert = plain;
  cert.certify = true;
  Workspace wp(st.system, plain), wc(st.system, cert);
  const Analysis& a = analyze(st.system, wp);
  std::printf("uncertified: %s\n", a.status == Status::infeasible ? "infeasible" : "ok");
  const Analysis& b = analyze(st.system, wc);
  ASSERT_EQ(b.status, Status::ok);
  for (const CableResult& c : b.cables)
    EXPECT_TRUE(c.certified);
  for (int j = 0; j < st.system.n(); ++j) {
    const QuadStaticsModel q = model_of(st.system, j);
    int feasible = 0;
    for (int i = 0; i <= 400 && feasible == 0; ++i) {
      for (int k = 0; k <= 400; ++k) {
        const double t[2] = {40.0 * i / 400, 40.0 * k / 400};
        feasible += feasibility(q, t) >= 0.0 ? 1 : 0;
      }
    }
    EXPECT_GT(feasible, 0) << "quadrotor " << j;
    EXPECT_GE(b.quadrotors[static_cast<size_t>(j)].polygon.size(), 3u);
  }
}

}  // namespace
