// Certified tension intervals (docs/model.md §11): the interval kernel against the scalar one,
// the rounding mode, random systems against a dense scan, constructed narrow pieces.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cfenv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "support/case_study.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/tension_certify.hpp"
#include "vacts/wrench/tension_space.hpp"

namespace {

using namespace vacts;
using namespace vacts::wrench;
using model::System;

/// Bitwise equality of two doubles (-0.0 and 0.0 differ, NaNs are equal only with the same
/// payload).
bool same_bits(double x, double y) {
  return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}
/// Bitwise equality of two enclosures, member by member (four doubles, no padding).
static_assert(sizeof(SlackEnclosure) == 4 * sizeof(double));
bool same_bits(const SlackEnclosure& x, const SlackEnclosure& y) {
  return same_bits(x.lower, y.lower) && same_bits(x.upper, y.upper) &&
         same_bits(x.dlower, y.dlower) && same_bits(x.dupper, y.dupper);
}

/// Analysis options with the certification on (it is opt-in: `vacts sweep --certify`).
Options certifying() {
  Options o;
  o.certify = true;
  return o;
}

QuadStaticsModel model_of(const System& s, int j) {
  const std::vector<int> idx = model::cable_indices_on(s, j);
  QuadStaticsModel q;
  EXPECT_TRUE(build_statics_model(s, j, idx.data(), static_cast<int>(idx.size()), q));
  return q;
}

/// The range the scan and the certification share: [tension_min, min(cap, t_thrust)].
double range_hi(const QuadStaticsModel& q) {
  return std::min(q.cable[0].tension_cap, thrust_tension_bound(q));
}

/// A random single-cable system near the case study: COM, yaw, f_min, mount, exit kind, point,
/// inclination and azimuth drawn from `rng` (the kinds of configuration the sweeps meet).
System random_system(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto in = [&](double a, double b) { return a + (b - a) * u(rng); };
  System s = vacts::testing::case_study_system(true, in(0.0, 85.0));
  for (auto& qd : s.quadrotors) {
    qd.body.com = Vec3(in(-0.03, 0.03), in(-0.03, 0.03), in(-0.04, 0.03));
    qd.yaw = in(-0.5, 0.5);
    qd.body.thrust_min = in(0.0, 3.0);
    model::WinchParams& w = qd.winch;
    w.drum_radius = in(0.003, 0.05);
    w.torque_max = in(0.05, 0.6);
    if (u(rng) < 0.3) {
      w.exit = model::ExitModel::fixed;
      w.point = Vec3(in(-0.04, 0.04), in(-0.04, 0.04), in(-0.06, 0.02));
    }
  }
  for (auto& c : s.cables) {
    c.azimuth += in(-0.3, 0.3);
    c.mount.offset = Vec3(in(-0.03, 0.03), in(-0.03, 0.03), in(-0.03, 0.03));
    c.mount.rot_z = in(-3.1, 3.1);
  }
  return s;
}

/// Cable 1 of a random_system: its statics model q and its range [lo, hi] (N, range_hi); false
/// when the range is empty (the trial is skipped).
bool random_cable(std::mt19937_64& rng, QuadStaticsModel& q, double& lo, double& hi) {
  q = model_of(random_system(rng), 1);
  lo = q.cable[0].tension_min;
  hi = range_hi(q);
  return hi > lo;
}

/// A random_system, whose cables run from 95 to 175 deg instead on odd trials: v (payload ->
/// quadrotor) points down, the quadrotor below its payload, the only case where |f| has its
/// minimum at a tension t > 0 and the thrust can pass the horizontal.
System random_system_either_side(std::mt19937_64& rng, int trial) {
  System sys = random_system(rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (trial % 2 == 1) {
    for (auto& c : sys.cables)
      c.inclination = (95.0 + 80.0 * u(rng)) * std::numbers::pi / 180.0;
  }
  return sys;
}

/// Whether every slack the double kernel computes at n + 1 points of [a, b] lies in its
/// enclosure e (to its rounding, 1e-12), and every chord slope between consecutive points more
/// than 1e-4 N apart in the derivative's (mean value theorem; the slopes' rounding is below 1e-12
/// / spacing, covered by 1e-6 1/N). The first failure is reported with `what`.
::testing::AssertionResult slacks_inside(const SingleCableFeasibility& hc, double a, double b,
                                         const SlackEnclosure* e, int n, const std::string& what) {
  double prev[9] = {};
  double t_prev = a;
  for (int i = 0; i <= n; ++i) {
    const double t = i == n ? b : a + (b - a) * i / n;
    double g[9];
    int arg = 0;
    hc.slacks(t, g, arg);
    for (int k = 0; k < hc.count(); ++k) {
      if (!(e[k].lower <= e[k].upper && g[k] >= e[k].lower - 1e-12 && g[k] <= e[k].upper + 1e-12)) {
        return ::testing::AssertionFailure()
               << what << ": slack " << k << " at t " << t << " is " << g[k] << ", enclosed ["
               << e[k].lower << ", " << e[k].upper << "]";
      }
      if (i > 0 && t - t_prev > 1e-4) {
        const double slope = (g[k] - prev[k]) / (t - t_prev);
        if (!(slope >= e[k].dlower - 1e-6 && slope <= e[k].dupper + 1e-6)) {
          return ::testing::AssertionFailure()
                 << what << ": slope of slack " << k << " at t " << t << " is " << slope
                 << ", enclosed [" << e[k].dlower << ", " << e[k].dupper << "]";
        }
      }
      prev[k] = g[k];
    }
    t_prev = t;
  }
  return ::testing::AssertionSuccess();
}

/// A random segment [a, b] of [lo, hi] (N) whose width is (hi - lo) 10^(-9 u), u uniform in
/// [0, 1): from 1e-9 of the range to all of it, placed uniformly.
void random_segment(std::mt19937_64& rng, double lo, double hi, double& a, double& b) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double width = (hi - lo) * std::pow(10.0, -9.0 * u(rng));
  a = lo + (hi - lo - width) * u(rng);
  b = a + width;
}

TEST(CertifiedTension, DoubleInstanceOfTheGenericKernelIsTheScalarKernel) {
  // slacks_of<double> is the interval kernel's code on doubles: a second implementation of the
  // slacks, held to the vectorised kernel (rounding only: 1e-13 in normalised slack).
  std::mt19937_64 rng(11);
  std::printf("seed 11\n");
  for (int trial = 0; trial < 50; ++trial) {
    const System s = random_system(rng);
    const QuadStaticsModel q = model_of(s, 1);
    const SingleCableFeasibility hc(q);
    for (int i = 0; i <= 20; ++i) {
      const double t = range_hi(q) * i / 20.0;
      double a[9], b[9];
      int arg = 0;
      hc.slacks(t, a, arg);
      ASSERT_TRUE(hc.slacks_of(t, b));
      for (int k = 0; k < hc.count(); ++k)
        EXPECT_NEAR(a[k], b[k], 1e-13) << "trial " << trial << " t " << t << " slack " << k;
    }
  }
}

TEST(CertifiedTension, EnclosuresContainTheSlacksAndTheirSlopes) {
  // The interval arithmetic itself (outward rounding, products without sign cases, sqrt's lower
  // bound): over random sub-intervals [a, b] of random systems' ranges, every slack the double
  // kernel computes at 41 points of [a, b] lies in its enclosure (to its rounding, 1e-12), and
  // every chord slope between consecutive points in the derivative's (mean value theorem; the
  // slopes' rounding is below 1e-12 / spacing, covered by 1e-6 1/N). Intervals of widths from
  // 1e-9 N to the whole range, so that both the tight and the loose regime are met.
  std::mt19937_64 rng(23);
  std::printf("seed 23\n");
  int enclosed = 0;
  for (int trial = 0; trial < 60; ++trial) {
    QuadStaticsModel q;
    double lo, hi;
    if (!random_cable(rng, q, lo, hi)) continue;
    const SingleCableFeasibility hc(q);
    for (int rep = 0; rep < 5; ++rep) {
      double a, b;
      random_segment(rng, lo, hi, a, b);
      SlackEnclosure e[9];
      if (!enclose_slacks(hc, a, b, e)) continue;
      ++enclosed;
      EXPECT_TRUE(slacks_inside(hc, a, b, e, 40, "trial " + std::to_string(trial)));
    }
  }
  EXPECT_GT(enclosed, 200);
  // The rounding mode is the caller's again after them.
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
}

TEST(CertifiedTension, ExitDirectionEnclosuresContainTheUnitVector) {
  // The tangent exit's direction u = (y, z) / |(y, z)| as the slack enclosures take it
  // (enclose_exit_direction, docs/model.md §11 "Enclosures"): for components linear in t over
  // random segments, at 401 points u computed here in double (1e-13 for its rounding) and its
  // chord slopes (1e-6 1/N) lie in the enclosures, in each of the five forms (counted): the
  // larger component y > 0, y < 0, z > 0, z < 0 from the smaller (sqrt(1 - u^2)), and the
  // quotients where neither is the larger throughout. And the reason for the root: a constant
  // direction whose components scale together (y = 0, z from -0.84 to -0.70) is enclosed exactly
  // (u_z = -1, u_y = 0, both derivatives 0, to the last bits), where the quotient by |(y, z)|
  // gives u_z in [-1.2, -0.83].
  const unsigned seed = 20261219;
  std::printf("seed %u\n", seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int forms[5] = {0, 0, 0, 0, 0}, points = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    // Components from -1 to 1 with slopes up to 0.3 per N, sometimes one of them constant or
    // tiny; segments from a point to 6 N.
    const double scale = trial % 5 == 0 ? 1e-3 : 1.0;
    const double y0 = u(rng) * scale, z0 = u(rng), y1 = trial % 7 == 0 ? 0.0 : 0.3 * u(rng);
    const double z1 = trial % 11 == 0 ? 0.0 : 0.3 * u(rng);
    const double a = 3.0 * (u(rng) + 1.0);
    const double w = trial % 13 == 0 ? 0.0 : std::pow(10.0, 3.0 * u(rng) - 1.0);
    const double b = std::min(a + w, 6.0);
    const UnitEnclosure e = enclose_exit_direction(y0, y1, z0, z1, a, b);
    if (!e.ok) continue;
    ASSERT_GE(e.form, 0);
    ASSERT_LE(e.form, 4);
    ++forms[e.form];
    double prev[2] = {0.0, 0.0};
    for (int i = 0; i <= 400; ++i) {
      const double t = a + (b - a) * i / 400.0;
      const double y = y0 + y1 * t, z = z0 + z1 * t, n = std::hypot(y, z);
      const double v[2] = {y / n, z / n};
      for (int c = 0; c < 2; ++c) {
        ASSERT_GE(v[c], e.lower[c] - 1e-13) << "trial " << trial << " component " << c;
        ASSERT_LE(v[c], e.upper[c] + 1e-13) << "trial " << trial << " component " << c;
        if (i > 0 && b > a) {
          const double slope = (v[c] - prev[c]) / ((b - a) / 400.0);
          ASSERT_GE(slope, e.dlower[c] - 1e-6) << "trial " << trial << " component " << c;
          ASSERT_LE(slope, e.dupper[c] + 1e-6) << "trial " << trial << " component " << c;
        }
        prev[c] = v[c];
      }
      ++points;
    }
  }
  std::printf("%d points; forms: quotient %d, y+ %d, y- %d, z+ %d, z- %d\n", points, forms[0],
              forms[1], forms[2], forms[3], forms[4]);
  for (const int f : forms)
    EXPECT_GT(f, 100);
  // z = -0.84 + 0.037 t over [0, 3.785] N (-0.84 to -0.70), y = 0.
  const UnitEnclosure c = enclose_exit_direction(0.0, 0.0, -0.84, 0.037, 0.0, 3.785);
  ASSERT_TRUE(c.ok);
  EXPECT_EQ(c.form, 4);
  // Exact but for the last bits of 1 / sqrt(1 + r^2) (sqrt's lower bound is one ulp low).
  EXPECT_NEAR(c.lower[1], -1.0, 1e-15);
  EXPECT_NEAR(c.upper[1], -1.0, 1e-15);
  EXPECT_NEAR(c.lower[0], 0.0, 1e-15);
  EXPECT_NEAR(c.upper[0], 0.0, 1e-15);
  EXPECT_NEAR(c.dlower[1], 0.0, 1e-15);
  EXPECT_NEAR(c.dupper[1], 0.0, 1e-15);
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
}

TEST(CertifiedTension, ThrustEnclosuresContainTheThrust) {
  // The thrust's direction and length as the segment enclosures take them (enclose_thrust): at
  // 2001 points of each segment, b3 = f / |f| and |f| of f = t v + W e3 (computed here in double,
  // 1e-13 to cover their rounding) and their chord slopes (1e-6 1/N) lie in the enclosures. Cable
  // directions over the whole sphere, W from 1 to 30 N, segments around |f|'s minimum, across the
  // horizontal (v_z < 0), across t = 0 (where b3_z peaks), and random ones of widths 1e-9 to
  // 40 N; the geometric case (above the horizontal at both ends) and the step-by-step one are
  // each met (counted).
  // b3 . v too, and, where the segment is geometric and a >= 0, the closed forms' tightness:
  // |f|' = b3 . v is non-decreasing, so its enclosure is the hull of b3 . v at a and b; b3_z' =
  // -W |v_h|^2 t / |f|^3 has its upper bound at an end (to 1e-12, the ends' rounding).
  std::mt19937_64 rng(31);
  std::printf("seed 31\n");
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int geometric = 0, stepwise = 0, around_min = 0, tight = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double th = std::acos(2.0 * u(rng) - 1.0), ph = 2.0 * std::numbers::pi * u(rng);
    const Vec3 v(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    const double W = 1.0 + 29.0 * u(rng);
    const double t_min = -W * v.z() / v.squaredNorm(), t_flat = v.z() < 0.0 ? -W / v.z() : 0.0;
    double a = 0.0, b = 0.0;
    switch (trial % 4) {
      case 3:  // across t = 0 (no tension is negative, but the enclosure must hold anyway)
        a = -10.0 * u(rng);
        b = 10.0 * u(rng);
        break;
      case 0:  // around the minimum of |f|
        a = std::max(0.0, t_min - 10.0 * u(rng));
        b = t_min + 10.0 * u(rng);
        break;
      case 1:  // around the horizontal
        a = std::max(0.0, t_flat - 10.0 * u(rng));
        b = t_flat + 10.0 * u(rng);
        break;
      default: {
        const double w = 40.0 * std::pow(10.0, -9.0 * u(rng));
        a = 40.0 * u(rng);
        b = a + w;
      }
    }
    const ThrustEnclosure e = enclose_thrust(v, W, a, b);
    if (!e.ok) continue;
    (e.geometric ? geometric : stepwise) += 1;
    around_min += e.geometric && a < t_min && t_min < b ? 1 : 0;
    const auto at = [&](double t, double& along, double& u3) {
      const Vec3 f = t * v + W * Vec3::UnitZ();
      along = f.dot(v) / f.norm();
      u3 = t / (f.norm() * f.squaredNorm());
    };
    if (e.geometric && a >= 0.0) {
      double along_a, along_b, u_a, u_b;
      at(a, along_a, u_a);
      at(b, along_b, u_b);
      const double kh = W * (v.x() * v.x() + v.y() * v.y());
      EXPECT_NEAR(e.dnorm_lower, along_a, 1e-12) << "trial " << trial;
      EXPECT_NEAR(e.dnorm_upper, along_b, 1e-12) << "trial " << trial;
      EXPECT_LE(e.db3_upper[2], -kh * std::min(u_a, u_b) + 1e-12) << "trial " << trial;
      ++tight;
    }
    double prev_b3[3] = {}, prev_n = 0.0, prev_along = 0.0, t_prev = a;
    for (int i = 0; i <= 2000; ++i) {
      const double t = i == 2000 ? b : a + (b - a) * i / 2000.0;
      const Vec3 f = t * v + W * Vec3::UnitZ();
      const double n = f.norm();
      const Vec3 b3 = f / n;
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(b3[k], e.b3_lower[k] - 1e-13) << "trial " << trial << " k " << k << " t " << t;
        ASSERT_LE(b3[k], e.b3_upper[k] + 1e-13) << "trial " << trial << " k " << k << " t " << t;
      }
      ASSERT_GE(n, e.norm_lower - 1e-13 * n) << "trial " << trial << " t " << t;
      ASSERT_LE(n, e.norm_upper + 1e-13 * n) << "trial " << trial << " t " << t;
      const double along = b3.dot(v);
      ASSERT_GE(along, e.along_lower - 1e-13) << "trial " << trial << " t " << t;
      ASSERT_LE(along, e.along_upper + 1e-13) << "trial " << trial << " t " << t;
      if (i > 0 && t - t_prev > 1e-4) {
        for (int k = 0; k < 3; ++k) {
          const double slope = (b3[k] - prev_b3[k]) / (t - t_prev);
          ASSERT_GE(slope, e.db3_lower[k] - 1e-6) << "trial " << trial << " k " << k;
          ASSERT_LE(slope, e.db3_upper[k] + 1e-6) << "trial " << trial << " k " << k;
        }
        const double slope = (n - prev_n) / (t - t_prev);
        ASSERT_GE(slope, e.dnorm_lower - 1e-6) << "trial " << trial;
        ASSERT_LE(slope, e.dnorm_upper + 1e-6) << "trial " << trial;
        const double along_slope = (along - prev_along) / (t - t_prev);
        ASSERT_GE(along_slope, e.dalong_lower - 1e-6) << "trial " << trial;
        ASSERT_LE(along_slope, e.dalong_upper + 1e-6) << "trial " << trial;
      }
      for (int k = 0; k < 3; ++k)
        prev_b3[k] = b3[k];
      prev_n = n;
      prev_along = along;
      t_prev = t;
    }
  }
  std::printf("segments: %d geometric (%d around |f|'s minimum, %d from t >= 0), %d step by step\n",
              geometric, around_min, tight, stepwise);
  EXPECT_GT(geometric, 150);
  EXPECT_GT(tight, 100);
  EXPECT_GT(around_min, 30);
  EXPECT_GT(stepwise, 50);
}

TEST(CertifiedTension, ThrustGeometryEnclosuresContainTheSlacksInEveryCase) {
  // The segment enclosures take the thrust's direction and length from its geometry
  // (certify_kernel.cpp thrust_of, docs/model.md §11 "The thrust's direction"): b3 hulled from
  // its ends where the thrust stays above the horizontal, |f| with its interior minimum where
  // f . v changes sign inside the segment, step by step where the thrust is below the horizontal
  // at an end. Each case is met here on purpose (counted), and every slack and chord slope at 401
  // points of each segment must lie in its enclosure (1e-12, 1e-6 1/N as above): segments around
  // the minimum of |f| (t* = -W v_z / |v|^2), segments across the horizontal (t = -W / v_z) and
  // random ones, on random systems whose cables run from vertical to 85 deg, and for every
  // other trial from 95 to 175 deg (v, payload -> quadrotor, points down: the quadrotor below the
  // payload, the only case where |f| has a minimum at t > 0 and the thrust can pass the
  // horizontal).
  std::mt19937_64 rng(29);
  std::printf("seed 29\n");
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int above = 0, around_min = 0, across = 0, below = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const QuadStaticsModel q = model_of(random_system_either_side(rng, trial), 1);
    const double lo = q.cable[0].tension_min, hi = range_hi(q);
    if (!(hi > lo)) continue;
    const SingleCableFeasibility hc(q);
    const Vec3 v = q.cable[0].v;
    const double W = q.mass * q.g0;
    const double t_min = -W * v.z() / v.squaredNorm();      // |f| smallest
    const double t_flat = v.z() < 0.0 ? -W / v.z() : -1.0;  // f_z = 0
    std::vector<std::pair<double, double>> segs;
    for (const double c : {t_min, t_flat}) {
      if (!(c > lo && c < hi)) continue;
      for (const double w : {1e-6, 1e-3, 0.1, 1.0, 5.0})
        segs.emplace_back(std::max(lo, c - w * u(rng)), std::min(hi, c + w * u(rng)));
    }
    double a, b;
    random_segment(rng, lo, hi, a, b);
    segs.emplace_back(a, b);
    segs.emplace_back(lo, hi);
    for (const auto& [sa, sb] : segs) {
      SlackEnclosure e[9];
      if (!(sa < sb) || !enclose_slacks(hc, sa, sb, e)) continue;
      const bool up = W + sa * v.z() > 0.0 && W + sb * v.z() > 0.0;
      (up ? above : below) += 1;
      around_min += up && sa < t_min && t_min < sb ? 1 : 0;
      across += sa < t_flat && t_flat < sb ? 1 : 0;
      ASSERT_TRUE(slacks_inside(hc, sa, sb, e, 400, "trial " + std::to_string(trial)));
    }
  }
  std::printf(
      "segments: %d above the horizontal (%d around |f|'s minimum), %d below at an end (%d "
      "across it)\n",
      above, around_min, below, across);
  EXPECT_GT(above, 100);
  EXPECT_GT(around_min, 20);
  EXPECT_GT(below, 5);
}

TEST(CertifiedTension, BatchedEnclosuresAreTheOneByOneEnclosures) {
  // docs/model.md §11: the certification evaluates its enclosures 2 (SSE2), 4 (AVX2) or 8
  // (AVX-512) at a time; every lane must be bitwise the enclosure of one evaluation (the same IEEE
  // operations in the same order), so that a certified table does not depend on the processor.
  // Random systems, random segments of widths 1e-9 N to the whole range, and points; 8 lanes run
  // as AVX-512 where the processor has it, else as two batches of 4.
  std::mt19937_64 rng(41);
  std::printf("seed 41\n");
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    QuadStaticsModel q;
    double lo, hi;
    if (!random_cable(rng, q, lo, hi)) continue;
    const SingleCableFeasibility hc(q);
    double a[8], b[8];
    for (int l = 0; l < 8; ++l)
      random_segment(rng, lo, hi, a[l], b[l]);
    for (const bool derivative : {true, false}) {
      bool ok1[8], ok2[8], ok4[8], ok8[8];
      SlackEnclosure e1[72], e2[72], e4[72], e8[72];
      enclose_slacks_batch(hc, a, b, 8, 1, derivative, ok1, e1);
      enclose_slacks_batch(hc, a, b, 8, 2, derivative, ok2, e2);
      enclose_slacks_batch(hc, a, b, 8, 4, derivative, ok4, e4);
      enclose_slacks_batch(hc, a, b, 8, 8, derivative, ok8, e8);
      for (int l = 0; l < 8; ++l) {
        ASSERT_EQ(ok1[l], ok2[l]);
        ASSERT_EQ(ok1[l], ok4[l]);
        ASSERT_EQ(ok1[l], ok8[l]);
        for (int k = 0; ok1[l] && k < hc.count(); ++k) {
          const SlackEnclosure &x = e1[l * 9 + k], &y = e2[l * 9 + k], &z = e4[l * 9 + k],
                               &v = e8[l * 9 + k];
          for (const SlackEnclosure* w : {&y, &z, &v}) {
            EXPECT_TRUE(same_bits(x, *w))
                << "trial " << trial << " lane " << l << " slack " << k << ": [" << x.lower << ", "
                << x.upper << "] vs [" << w->lower << ", " << w->upper << "]";
          }
          ++compared;
        }
      }
      if (derivative) {  // one lane alone is enclose_slacks
        SlackEnclosure e[9];
        if (enclose_slacks(hc, a[0], b[0], e)) {
          ASSERT_TRUE(ok1[0]);
          for (int k = 0; k < hc.count(); ++k)
            EXPECT_TRUE(same_bits(e[k], e1[k])) << "slack " << k;
        }
      }
    }
  }
  EXPECT_GT(compared, 3000);
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
}

TEST(CertifiedTension, CableBatchesAreTheOneByOneEnclosures) {
  // docs/model.md §11 "Tight certificate": a row's cables share batches, each lane with its own
  // cable's constants (signs, exit geometry, weight), points and segments together (the points
  // that fill no whole batch in the segments' last one). Every lane must be bitwise the
  // enclosure of its cable alone. Random batches of 1 to 16 items of different random cables
  // (the same exit kind, or in every fourth batch mixed: then one by one), random segments of
  // widths 1e-9 N to the whole range, and points. On odd trials the quadrotors are below their
  // payload (random_system_either_side): there |f| has its minimum at t* = -W v_z / |v|^2 > 0,
  // and a segment across t* takes its lower bound from the lanes' low_norm (LaneCables::load,
  // computed for all lanes at once) where one cable alone computes its own.
  std::mt19937_64 rng(53);
  std::printf("seed 53\n");
  int compared = 0, shared = 0, moved = 0, across = 0;
  for (int trial = 0; trial < 120; ++trial) {
    std::uniform_int_distribution<int> count(1, 16);
    const int n = count(rng);
    std::uniform_int_distribution<int> points(0, n);
    const int n_points = points(rng);
    std::vector<SingleCableFeasibility> cables;
    std::vector<QuadStaticsModel> models;
    std::vector<double> lo_v, hi_v;
    std::vector<ExitKind> exits;
    while (static_cast<int>(cables.size()) < n) {
      const QuadStaticsModel q = model_of(random_system_either_side(rng, trial), 1);
      const double lo = q.cable[0].tension_min, hi = range_hi(q);
      if (!(hi > lo)) continue;
      if (trial % 4 != 3 && !exits.empty() && q.exit != exits[0]) continue;
      cables.emplace_back(q);
      models.push_back(q);
      exits.push_back(q.exit);
      lo_v.push_back(lo);
      hi_v.push_back(hi);
    }
    const SingleCableFeasibility* hc[16];
    double a[16], b[16];
    bool same = true;
    for (int l = 0; l < n; ++l) {
      hc[l] = &cables[static_cast<size_t>(l)];
      random_segment(rng, lo_v[static_cast<size_t>(l)], hi_v[static_cast<size_t>(l)], a[l], b[l]);
      same = same && exits[static_cast<size_t>(l)] == exits[0];
    }
    for (int l = n_points; l < n; ++l) {
      const QuadStaticsModel& q = models[static_cast<size_t>(l)];
      const Vec3& v = q.cable[0].v;
      const double t_min = -q.mass * q.g0 * v.z() / v.squaredNorm();
      across += same && a[l] < t_min && t_min < b[l] ? 1 : 0;
    }
    shared += same && n > 1 ? 1 : 0;
    // Points that go into the segments' last batch with 8 lanes (the widest; 4 and 2 likewise).
    const int rem = n_points % 8, segs = n - n_points;
    moved += same && rem > 0 && segs % 8 != 0 && rem <= 8 - segs % 8 ? 1 : 0;
    bool ok[16];
    SlackEnclosure e[16 * 9];
    enclose_cables_batch(hc, a, b, n, n_points, ok, e);
    for (int l = 0; l < n; ++l) {
      bool ok1;
      SlackEnclosure e1[9];
      enclose_slacks_batch(*hc[l], a + l, b + l, 1, 1, l >= n_points, &ok1, e1);
      ASSERT_EQ(ok1, ok[l]) << "trial " << trial << " lane " << l;
      for (int k = 0; ok1 && k < hc[l]->count(); ++k) {
        EXPECT_TRUE(same_bits(e1[k], e[l * 9 + k]))
            << "trial " << trial << " item " << l << " (points: " << n_points << ") slack " << k
            << ": [" << e1[k].lower << ", " << e1[k].upper << "] vs [" << e[l * 9 + k].lower << ", "
            << e[l * 9 + k].upper << "]";
        ++compared;
      }
    }
  }
  std::printf(
      "%d slacks compared, %d batches of several cables of one exit kind, %d with points "
      "in a batch of segments, %d shared segments across the minimum of |f|\n",
      compared, shared, moved, across);
  EXPECT_GT(compared, 4000);
  EXPECT_GT(shared, 60);
  EXPECT_GT(moved, 10);
  EXPECT_GT(across, 10);
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
}

TEST(CertifiedTension, BisectionBatchGivesTheMidpointsPlainEnclosure) {
  // docs/model.md §11 "Batches": a bisection of [a, b] at m evaluates [a, m], [m, b] and the point
  // [m, m] in one batch with derivatives, and takes the point's value part as the plain enclosure
  // of m. That value part must be bitwise the plain one (its slope part is not
  // used): every lane of that shape, 1, 2, 4 and 8 lanes, against the points' own batch.
  std::mt19937_64 rng(43);
  std::printf("seed 43\n");
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    QuadStaticsModel q;
    double lo, hi;
    if (!random_cable(rng, q, lo, hi)) continue;
    const SingleCableFeasibility hc(q);
    double a[8], b[8];
    for (int h = 0; h < 2; ++h) {  // two bisections side by side, as 8 lanes would hold them
      double sa, sb;
      random_segment(rng, lo, hi, sa, sb);
      const double m = 0.5 * sa + 0.5 * sb;
      const double la[4] = {sa, m, m, m}, lb[4] = {m, sb, m, m};
      for (int l = 0; l < 4; ++l) {
        a[4 * h + l] = la[l];
        b[4 * h + l] = lb[l];
      }
    }
    bool okp[8];
    SlackEnclosure ep[72];
    enclose_slacks_batch(hc, a, b, 8, 1, false, okp, ep);  // the points a[l] one by one
    for (const int lanes : {1, 2, 4, 8}) {
      bool ok[8];
      SlackEnclosure e[72];
      enclose_slacks_batch(hc, a, b, 8, lanes, true, ok, e);
      for (const int l : {2, 3, 6, 7}) {  // the midpoints
        ASSERT_EQ(ok[l], okp[l]) << "lanes " << lanes << " lane " << l;
        for (int k = 0; ok[l] && k < hc.count(); ++k) {
          const SlackEnclosure &x = ep[l * 9 + k], &y = e[l * 9 + k];
          EXPECT_TRUE(same_bits(x.lower, y.lower)) << trial << " " << k;
          EXPECT_TRUE(same_bits(x.upper, y.upper)) << trial << " " << k;
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 3000);
  // Every point as a segment with derivatives gives the plain enclosure's bits, also at the
  // range's ends (t = 0: a vertical thrust, whose f_z equals |f|), from the thrust's geometry or
  // step by step (cables from vertical to 175°: some below the horizontal at large tensions).
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int points = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const QuadStaticsModel q = model_of(random_system_either_side(rng, trial), 1);
    const double lo = q.cable[0].tension_min, hi = range_hi(q);
    if (!(hi > lo)) continue;
    const SingleCableFeasibility hc(q);
    const double t[8] = {0.0,
                         lo,
                         hi,
                         lo + (hi - lo) * u(rng),
                         lo + (hi - lo) * u(rng),
                         lo + 1e-9 * (hi - lo),
                         hi - 1e-9 * (hi - lo),
                         0.5 * lo + 0.5 * hi};
    bool okp[8], okd[8];
    SlackEnclosure ep[72], ed[72];
    enclose_slacks_batch(hc, t, t, 8, 8, false, okp, ep);
    enclose_slacks_batch(hc, t, t, 8, 8, true, okd, ed);
    for (int l = 0; l < 8; ++l) {
      ASSERT_EQ(okp[l], okd[l]) << "trial " << trial << " t " << t[l];
      for (int k = 0; okp[l] && k < hc.count(); ++k) {
        EXPECT_TRUE(same_bits(ep[l * 9 + k].lower, ed[l * 9 + k].lower)) << trial << " " << l;
        EXPECT_TRUE(same_bits(ep[l * 9 + k].upper, ed[l * 9 + k].upper)) << trial << " " << l;
        ++points;
      }
    }
  }
  EXPECT_GT(points, 1500);
}

TEST(CertifiedTension, RowsCertifiedTogetherEqualOneByOne) {
  // docs/model.md §11 "Batches": in a row (tension_intervals, as analyze calls it) the three
  // cables' scans run in lockstep and each cable is then certified with that scan's refined
  // boundaries as its guide; tension_interval scans and certifies one cable alone. Both must give
  // the same interval, flags and costs, bit for bit (random systems: every kind of piece, exits
  // fixed and tangent).
  std::mt19937_64 rng(47);
  std::printf("seed 47\n");
  int certified = 0, compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const System s = random_system(rng);
    std::vector<QuadStaticsModel> q;
    q.reserve(s.quadrotors.size());
    for (int j = 0; j < static_cast<int>(s.quadrotors.size()); ++j)
      q.push_back(model_of(s, j));
    std::vector<TensionInterval> got(q.size());
    const Options o = certifying();
    tension_intervals(q.data(), static_cast<int>(q.size()), o, got.data());
    for (std::size_t j = 0; j < q.size(); ++j) {
      const TensionInterval ref = tension_interval(q[j], o);
      const TensionInterval& g = got[j];
      SCOPED_TRACE("trial " + std::to_string(trial) + " quadrotor " + std::to_string(j));
      ASSERT_EQ(g.pieces, ref.pieces);
      ASSERT_TRUE(same_bits(g.lo, ref.lo));
      ASSERT_TRUE(same_bits(g.hi, ref.hi));
      ASSERT_EQ(g.limit, ref.limit);
      ASSERT_EQ(g.certified, ref.certified);
      ASSERT_EQ(g.corrected, ref.corrected);
      ASSERT_EQ(g.enclosures, ref.enclosures);
      ASSERT_EQ(g.evaluations, ref.evaluations);
      certified += g.certified ? 1 : 0;
      ++compared;
    }
  }
  EXPECT_GT(certified, compared / 2);
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
}

TEST(CertifiedTension, RoundingModeIsRestored) {
  // The enclosures run with the rounding mode upward; afterwards it must be the caller's again,
  // checked by a value that depends on it (1/3 rounds differently up and to nearest), for the
  // default mode and for a caller that set another one.
  const QuadStaticsModel q = model_of(vacts::testing::case_study_system(true, 50.0), 1);
  volatile double one = 1.0, three = 3.0;
  const double nearest = one / three;
  for (const int mode : {FE_TONEAREST, FE_DOWNWARD}) {
    ASSERT_EQ(std::fesetround(mode), 0);
    const double before = one / three;
    const TensionInterval T = tension_interval(q, certifying());
    EXPECT_TRUE(T.certified);
    EXPECT_EQ(std::fegetround(), mode);
    EXPECT_EQ(one / three, before);
  }
  std::fesetround(FE_TONEAREST);
  EXPECT_EQ(one / three, nearest);
  // And a value-sensitive computation after the certification: the sum that round-to-nearest
  // makes exactly 1 but upward rounding does not.
  tension_interval(q, certifying());
  volatile double tiny = 1e-17;
  EXPECT_EQ(one + tiny, 1.0);
}

TEST(CertifiedTension, TightCertificateAgreesWithTheCuts) {
  // docs/model.md §11 "Tight certificate": where it closes it only confirms the scan's result,
  // so the certified row must be the one the cuts alone give (certified, corrected, the piece,
  // its ends bitwise, the limit), with its first round alone and with its second too. Random
  // systems (f_min up to 3 N: pieces that start above tension_min, a rising end) and the case
  // study from 0 to 85 degrees (and at 55 and 56, where the first round's outer segments do not
  // prove the end and the second round's split ones do); the tight certificate must close on
  // most rows, with both kinds of end and in both rounds.
  const unsigned seed = 20261225;
  std::printf("seed %u\n", seed);
  std::mt19937_64 rng(seed);
  int compared = 0, tight = 0, rising = 0, second = 0, fell_back = 0;
  const auto same = [](const TensionInterval& a, const TensionInterval& b, const std::string& w) {
    ASSERT_EQ(a.certified, b.certified) << w;
    ASSERT_EQ(a.corrected, b.corrected) << w;
    ASSERT_EQ(a.pieces, b.pieces) << w;
    ASSERT_EQ(a.limit, b.limit) << w;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.lo), std::bit_cast<std::uint64_t>(b.lo)) << w;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.hi), std::bit_cast<std::uint64_t>(b.hi)) << w;
  };
  const auto check = [&](const QuadStaticsModel& q, const std::string& what) {
    const double lo = q.cable[0].tension_min, hi = range_hi(q);
    if (!(hi > lo)) return;
    const bool capped = q.cable[0].tension_cap < thrust_tension_bound(q);
    const SingleCableFeasibility hc(q);
    const TensionInterval scan = tension_interval(q, Options{});
    ScanBoundaries guide;
    guide.n = 0;
    if (scan.pieces == 1 && scan.lo > lo) guide.t[guide.n++] = scan.lo;
    if (scan.pieces == 1 && scan.hi < hi) guide.t[guide.n++] = scan.hi;
    CertifyScratch scratch;
    TensionInterval both = scan, first = scan, cuts = scan;
    certify_tension_interval(hc, lo, hi, capped, 1e-9, 4e-9, both, scratch, &guide, 2);
    certify_tension_interval(hc, lo, hi, capped, 1e-9, 4e-9, first, scratch, &guide, 1);
    certify_tension_interval(hc, lo, hi, capped, 1e-9, 4e-9, cuts, scratch, &guide, 0);
    same(both, cuts, what + " (both rounds)");
    same(first, cuts, what + " (the first round)");
    ++compared;
    // Closed by the first round: at most 9 enclosures (6 points, 3 segments) and the range's 2
    // ends, against the cuts' 15 at least. By the second: fewer than the first round and the cuts
    // (where the second round runs and does not close, the cuts follow it: more).
    if (first.certified && first.enclosures <= 11) {
      ++tight;
      rising += scan.lo > lo ? 1 : 0;
      EXPECT_EQ(both.enclosures, first.enclosures) << what;
    } else if (both.certified && both.enclosures < first.enclosures) {
      ++second;
    } else {
      ++fell_back;
    }
  };
  for (int trial = 0; trial < 60; ++trial) {
    const System s = random_system(rng);
    for (int j = 0; j < 3; ++j) {
      check(model_of(s, j), "trial " + std::to_string(trial) + " quadrotor " + std::to_string(j));
    }
  }
  std::vector<double> inclinations = {55.0, 56.0};
  for (double incl = 0.0; incl <= 85.0; incl += 5.0)
    inclinations.push_back(incl);
  for (const double incl : inclinations) {
    const System s = vacts::testing::case_study_system(true, incl);
    for (int j = 0; j < 3; ++j) {
      check(model_of(s, j),
            "case study " + std::to_string(incl) + " quadrotor " + std::to_string(j));
    }
  }
  std::printf(
      "%d intervals compared: %d closed by the tight certificate's first round (%d with a rising "
      "end), %d by its second, %d by the cuts\n",
      compared, tight, rising, second, fell_back);
  EXPECT_GT(compared, 150);
  EXPECT_GT(tight, compared / 3);
  EXPECT_GT(rising, 5);
  EXPECT_GE(second, 4);  // the case study at 55 and 56 degrees: 2 cables each at least
  EXPECT_GT(fell_back, 0);
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
}

TEST(CertifiedTension, RandomSystemsAgainstADenseScan) {
  // Seeded random systems: every certified interval against a 10^5-point scan of h. No sample of
  // the scan is feasible outside the reported piece's piece structure: the count of feasible runs
  // of the scan never exceeds the certified piece count (no missed piece), and the reported ends
  // are within one scan spacing of the scan's ends of the same run.
  const unsigned seed = 20261217;
  std::printf("seed %u\n", seed);
  std::mt19937_64 rng(seed);
  constexpr int N = 100000;
  int certified = 0, total = 0, multi = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const System s = random_system(rng);
    for (int j = 0; j < 3; ++j) {
      const QuadStaticsModel q = model_of(s, j);
      const double lo = q.cable[0].tension_min, hi = range_hi(q);
      if (!(hi > lo)) continue;
      const TensionInterval T = tension_interval(q, certifying());
      ++total;
      if (!T.certified) continue;  // flagged, never silent (counted below)
      ++certified;
      const SingleCableFeasibility hc(q);
      int runs = 0;
      bool in = false;
      double best_lo = 0, best_hi = -1, run_lo = 0, prev = lo;
      for (int i = 0; i < N; ++i) {
        const double t = i == N - 1 ? hi : lo + (hi - lo) * i / (N - 1);
        const bool f = hc(t) >= 0.0;
        if (f && !in) {
          ++runs;
          run_lo = t;
        }
        if (!f && in && prev - run_lo > best_hi - best_lo) {
          best_lo = run_lo;
          best_hi = prev;
        }
        in = f;
        prev = t;
      }
      if (in && hi - run_lo > best_hi - best_lo) {
        best_lo = run_lo;
        best_hi = hi;
      }
      EXPECT_LE(runs, T.pieces) << "trial " << trial << " quadrotor " << j;
      if (runs > 1) ++multi;
      if (runs == T.pieces && runs > 0) {
        const double spacing = (hi - lo) / (N - 1);
        EXPECT_LE(std::abs(T.lo - best_lo), spacing + 1e-9) << "trial " << trial << " q " << j;
        EXPECT_LE(std::abs(T.hi - best_hi), spacing + 1e-9) << "trial " << trial << " q " << j;
      }
      if (T.pieces > 0) {
        EXPECT_GE(hc(T.lo), 0.0);
        EXPECT_GE(hc(T.hi), 0.0);
      }
    }
  }
  std::printf("%d of %d tension intervals certified, %d with several pieces\n", certified, total,
              multi);
  EXPECT_GE(certified, total * 9 / 10) << "certification should close on almost every system";
}

TEST(CertifiedTension, ConstructedNarrowPiecesAreFoundAndCertified) {
  // f_min raised towards the value where the narrow piece of tests/data/reference/narrow_T.yaml
  // vanishes: bisection on f_min (against the certified piece count) gives pieces of decreasing
  // width, down to 1e-6 N; each must be found, certified, and its ends feasible with infeasible
  // tensions 2 tolerances beyond them.
  System s = vacts::testing::case_study_system(true, 74.0);
  for (auto& qd : s.quadrotors) {
    qd.body.mass = 1.098;
    qd.body.com = Vec3(-0.008, 0.0057, -0.0226);
    qd.body.thrust_min = 2.8;
    qd.winch.drum_radius = 0.0052;
    qd.winch.torque_max = 0.109;
    qd.winch.exit = model::ExitModel::fixed;
    qd.winch.point = Vec3(0.009, 0.0088, -0.0501);
  }
  for (auto& c : s.cables) {
    c.mount.offset = Vec3(0.0304, 0.0028, 0.0182);
    c.mount.rot_z = -130.8 * M_PI / 180.0;
  }
  s.payload.mass = 0.5;
  s.cables[0].azimuth = -10.28 * M_PI / 180.0;
  const auto piece = [&](double f_min) {
    System t = s;
    for (auto& qd : t.quadrotors)
      qd.body.thrust_min = f_min;
    return tension_interval(model_of(t, 1), certifying());
  };
  const TensionInterval base = piece(2.8);
  ASSERT_EQ(base.pieces, 1);
  ASSERT_TRUE(base.certified);
  double lo = 2.8, hi = 4.5;  // feasible at lo, empty at hi
  ASSERT_EQ(piece(hi).pieces, 0);
  for (const double width : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
    // Bisect f_min until the piece is at most `width` wide (and still there).
    TensionInterval T = piece(lo);
    for (int it = 0; it < 80 && T.hi - T.lo > width; ++it) {
      const double mid = 0.5 * (lo + hi);
      const TensionInterval M = piece(mid);
      ASSERT_TRUE(M.certified) << "f_min " << mid;
      if (M.pieces > 0) {
        lo = mid;
        T = M;
      } else {
        hi = mid;
      }
    }
    ASSERT_EQ(T.pieces, 1);
    EXPECT_TRUE(T.certified) << "width " << T.hi - T.lo;
    EXPECT_LE(T.hi - T.lo, width);
    EXPECT_GT(T.hi - T.lo, 0.0);
    System t = s;
    for (auto& qd : t.quadrotors)
      qd.body.thrust_min = lo;
    const SingleCableFeasibility hc(model_of(t, 1));
    EXPECT_GE(hc(T.lo), 0.0);
    EXPECT_GE(hc(T.hi), 0.0);
    EXPECT_LT(hc(T.lo - 2e-9), 0.0);
    EXPECT_LT(hc(T.hi + 2e-9), 0.0);
    std::printf("piece of %.3g N at f_min = %.12g: [%.12g, %.12g], %d enclosures\n", T.hi - T.lo,
                lo, T.lo, T.hi, T.enclosures);
  }
}

TEST(CertifiedTension, CaseStudyCostIsReported) {
  // Not a speed test (benchmarks/ measure that): the enclosures per certified interval of the
  // case study, printed so that a change in the bisection shows in the log.
  int total = 0, n = 0;
  for (double incl = 0.0; incl <= 80.0; incl += 10.0) {
    const QuadStaticsModel q = model_of(vacts::testing::case_study_system(true, incl), 1);
    const TensionInterval T = tension_interval(q, certifying());
    EXPECT_TRUE(T.certified) << incl;
    total += T.enclosures;
    ++n;
  }
  std::printf("%.1f enclosures per interval\n", static_cast<double>(total) / n);
}

}  // namespace
