// Wrench area: propeller allocation, thrust space, statics, tension space, zonotope, capacity
// margin and their composition (docs/model.md §2-§5). Every number is checked against something
// independent: closed forms, GLPK linear programs, finite differences, brute-force scans, CGAL.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <unsupported/Eigen/AutoDiff>
#include <utility>
#include <vector>

#include "support/case_study.hpp"
#include "support/finite_difference.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/capacity_margin.hpp"
#include "vacts/wrench/hull.hpp"
#include "vacts/wrench/propeller.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/tension_space.hpp"
#include "vacts/wrench/thrust_space.hpp"
#include "vacts/wrench/zonotope.hpp"

#ifdef VACTS_HAVE_GLPK
#include <glpk.h>
#endif

using namespace vacts;
using namespace vacts::wrench;
using model::System;

namespace {

constexpr double kDeg = M_PI / 180.0;

/// The bits of a double (bitwise comparisons).
std::uint64_t bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

/// A generator seeded with test_seed(default_seed) (VACTS_SEED overrides it), the seed
/// printed.
std::mt19937 seeded_rng(unsigned default_seed) {
  const unsigned seed = vacts::testing::test_seed(default_seed);
  std::printf("seed %u\n", seed);
  return std::mt19937(seed);
}

/// The paper's case study (docs/model.md §7): tests/support/case_study.hpp.
System case_study(bool winch = true, double incl_deg = 50.0) {
  return vacts::testing::case_study_system(winch, incl_deg);
}

/// A rigid payload with one cable per quadrotor from attachments on a 0.3 m circle (6 cables).
System rigid_six(double incl_deg = 40.0) {
  System s = case_study(true, incl_deg);
  s.payload.type = model::PayloadType::rigid;
  s.payload.mass = 1.5;
  s.payload.com = model::Vec3(0.01, -0.02, -0.05);
  s.quadrotors.resize(6, s.quadrotors[0]);
  s.cables.clear();
  s.payload.attachments.clear();
  for (int i = 0; i < 6; ++i) {
    const double a = (60.0 * i + (i % 2 ? 25.0 : -25.0)) * kDeg;
    s.payload.attachments.emplace_back(0.3 * std::cos(a), 0.3 * std::sin(a),
                                       (i % 2) ? 0.05 : -0.05);
    model::Cable c;
    c.quadrotor = i;
    c.attachment = i;
    c.azimuth = (60.0 * i + (i % 2 ? -50.0 : 50.0)) * kDeg;
    c.inclination = incl_deg * kDeg;
    s.cables.push_back(c);
  }
  return s;
}

QuadStaticsModel model_of(const System& s, int j) {
  const std::vector<int> idx = model::cable_indices_on(s, j);
  QuadStaticsModel q;
  EXPECT_TRUE(build_statics_model(s, j, idx.data(), static_cast<int>(idx.size()), q));
  return q;
}

/// The first and last feasible tensions (N) of an N-point scan of h on [0, cap]; NaN when none.
std::pair<double, double> dense_feasible_range(const QuadStaticsModel& q, double cap, int N) {
  double lo = NAN, hi = NAN;
  for (int i = 0; i < N; ++i) {
    const double t = cap * i / (N - 1);
    if (feasibility(q, &t) >= 0) {
      if (std::isnan(lo)) lo = t;
      hi = t;
    }
  }
  return {lo, hi};
}

#ifdef VACTS_HAVE_GLPK
/// A small LP wrapper: maximise c . x over lo <= x <= hi, A_eq x = b_eq, A_le x <= b_le.
/// Solved by the simplex then re-solved in exact rational arithmetic (glp_exact), so its optimum
/// is exact up to the double rounding of the data: a fair reference at 1e-9.
struct Lp {
  Eigen::VectorXd c, lo, hi;
  Eigen::MatrixXd Aeq, Ale;
  Eigen::VectorXd beq, ble;
  bool feasible = false;
  double value = 0.0;
  Eigen::VectorXd x;
  void solve() {
    const int n = static_cast<int>(c.size());
    glp_prob* p = glp_create_prob();
    glp_set_obj_dir(p, GLP_MAX);
    const int re = static_cast<int>(Aeq.rows()), rl = static_cast<int>(Ale.rows());
    if (re + rl > 0) glp_add_rows(p, re + rl);
    glp_add_cols(p, n);
    for (int j = 0; j < n; ++j) {
      const bool fl = std::isfinite(lo[j]), fh = std::isfinite(hi[j]);
      glp_set_col_bnds(p, j + 1,
                       fl && fh ? (lo[j] == hi[j] ? GLP_FX : GLP_DB)
                       : fl     ? GLP_LO
                       : fh     ? GLP_UP
                                : GLP_FR,
                       fl ? lo[j] : 0.0, fh ? hi[j] : 0.0);
      glp_set_obj_coef(p, j + 1, c[j]);
    }
    std::vector<int> ia{0}, ja{0};
    std::vector<double> ar{0.0};
    for (int r = 0; r < re + rl; ++r) {
      const bool eq = r < re;
      const double b = eq ? beq[r] : ble[r - re];
      glp_set_row_bnds(p, r + 1, eq ? GLP_FX : GLP_UP, b, b);
      for (int j = 0; j < n; ++j) {
        const double v = eq ? Aeq(r, j) : Ale(r - re, j);
        if (v != 0.0) {
          ia.push_back(r + 1);
          ja.push_back(j + 1);
          ar.push_back(v);
        }
      }
    }
    glp_load_matrix(p, static_cast<int>(ar.size()) - 1, ia.data(), ja.data(), ar.data());
    glp_smcp parm;
    glp_init_smcp(&parm);
    parm.msg_lev = GLP_MSG_OFF;
    glp_simplex(p, &parm);
    glp_exact(p, &parm);
    feasible = glp_get_status(p) == GLP_OPT;
    value = glp_get_obj_val(p);
    x.resize(n);
    for (int j = 0; j < n; ++j)
      x[j] = glp_get_col_prim(p, j + 1);
    glp_delete_prob(p);
  }
};
#endif

}  // namespace

// ---------------------------------------------------------------------------------------------
// P and H.

TEST(Propeller, ClosedFormInverseInvertsM) {
  const unsigned seed = vacts::testing::test_seed(11);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int k = 0; k < 50; ++k) {
    const double r = 0.05 + std::abs(U(rng)) * 0.1, kappa = 0.005 + std::abs(U(rng)) * 0.01;
    const Eigen::Vector4d w(10 + U(rng), U(rng), U(rng), 0.1 * U(rng));
    const Eigen::Vector4d fp = propeller_forces(w[0], Eigen::Vector3d(w.tail<3>()), r, kappa);
    // M f_p reproduces [f_z; m_b] to rounding (entries O(10), so 1e-12 absolute).
    EXPECT_LT((allocation_matrix(r, kappa) * fp - w).cwiseAbs().maxCoeff(), 1e-12);
    // ... and agrees with a numerical inverse of M.
    const Eigen::Vector4d ref = allocation_matrix(r, kappa).inverse() * w;
    EXPECT_LT((fp - ref).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(ThrustSpace, ClosedFormMatchesLinearProgram) {
#ifndef VACTS_HAVE_GLPK
  GTEST_SKIP() << "GLPK not linked";
#else
  const unsigned seed = vacts::testing::test_seed(12);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int feasible = 0, infeasible = 0;
  for (int k = 0; k < 200; ++k) {
    const double r = 0.125, kappa = 5.4e-8 / 3.55e-6, fmin = 0.3 * std::abs(U(rng)), fmax = 4.5;
    const Eigen::Vector3d mb(0.6 * U(rng), 0.6 * U(rng), 0.06 * U(rng));
    const ThrustRange<double> H = thrust_range(mb, r, kappa, fmin, fmax);
    const Eigen::Matrix4d M = allocation_matrix(r, kappa);
    for (int dir : {+1, -1}) {
      Lp lp;
      lp.c = dir * Eigen::Vector4d::Ones();  // f_z = sum f_p
      lp.lo = Eigen::Vector4d::Constant(fmin);
      lp.hi = Eigen::Vector4d::Constant(fmax);
      lp.Aeq = M.bottomRows<3>();
      lp.beq = mb;
      lp.solve();
      EXPECT_EQ(lp.feasible, H.feasible()) << "mb " << mb.transpose();
      if (!lp.feasible || !H.feasible()) continue;
      // LP vs closed form. The closed form rounds at 1e-15 N; GLPK's reported optimum differs by
      // up to ~1e-9 N (observed 1.03e-9 at f_z = 12.7 N: it is what glp_get_obj_val gives back
      // after the exact phase), so 1e-8 N.
      EXPECT_NEAR(dir * lp.value, dir > 0 ? H.hi : H.lo, 1e-8);
    }
    (H.feasible() ? feasible : infeasible)++;
  }
  // The sample exercises both outcomes.
  EXPECT_GT(feasible, 20);
  EXPECT_GT(infeasible, 5);
#endif
}

// ---------------------------------------------------------------------------------------------
// Statics.

TEST(Statics, EquilibriumHoldsInTheWorldFrame) {
  // Check eq:quadforce / eq:quadmoment directly in F_0 with the propeller forces mapped back by M:
  // f_z R e3 = f and R m_b + (R x_G) x m_j g - sum (R x_I) x t v = 0 (eq:quadmoment, zero rates).
  for (const bool winch : {false, true}) {
    System s = case_study(winch, 35.0);
    s.quadrotors[1].yaw = 0.7;
    s.cables[1].mount.rot_z = 0.9;
    s.cables[1].mount.offset = model::Vec3(0.03, -0.01, -0.05);
    s.quadrotors[1].attach = model::Vec3(0.01, 0.02, -0.03);
    const QuadStaticsModel q = model_of(s, 1);
    const double t = 7.3;
    QuadStaticsState st;
    quad_statics(q, &t, st);
    ASSERT_TRUE(st.attitude_ok);
    const Eigen::Vector4d w = allocation_matrix(q.r, q.kappa) * st.fp;
    const model::Vec3 g(0, 0, -q.g0);
    EXPECT_LT((w[0] * st.R.col(2) - st.f).norm(), 1e-12);
    EXPECT_LT((st.f + q.mass * g - t * q.cable[0].v).norm(), 1e-12);  // eq:quadforce
    const model::Vec3 moment = st.R * w.tail<3>() + (st.R * q.xG).cross(q.mass * g) -
                               (st.R * st.xI[0]).cross(t * q.cable[0].v);
    EXPECT_LT(moment.norm(), 1e-12);
    EXPECT_NEAR(model::quadrotor_mass(s, 1), q.mass, 1e-15);
    EXPECT_LT((model::quadrotor_com(s, 1) - q.xG).norm(), 1e-15);
  }
}

TEST(Statics, TangentExitIsTangentToTheDrum) {
  System s = case_study(true, 63.0);
  s.cables[2].mount.rot_z = 0.4;
  s.cables[2].mount.rot_y = 0.3;
  s.cables[2].mount.offset = model::Vec3(0.02, 0.01, -0.04);
  for (int side : {1, -1}) {
    s.quadrotors[2].winch.side = side;
    const QuadStaticsModel q = model_of(s, 2);
    const double t = 5.0;
    QuadStaticsState st;
    quad_statics(q, &t, st);
    ASSERT_TRUE(st.attitude_ok);
    const model::Mat3 Rw = q.cable[0].Rw;
    const model::Vec3 xIw = Rw.transpose() * (st.xI[0] - q.cable[0].xw);
    const model::Vec3 d = -(Rw.transpose() * st.R.transpose() * q.cable[0].v);
    const model::Vec3 radial = xIw - model::Vec3(q.axial_offset, 0, 0);
    // On the drum circle (radius r_d, plane x_w = a), the cable line tangent to it there.
    EXPECT_NEAR(radial.x(), 0.0, 1e-15);
    EXPECT_NEAR(radial.norm(), q.drum_radius, 1e-15);
    EXPECT_NEAR(radial.dot(d), 0.0, 1e-15);
    // Winch torque of the paper, tau = k . (x_I^w x t u^w) with u^w = -d: its magnitude is
    // t r_d |d_perp| (the moment of the tension about the drum axis).
    const double tau_paper = std::abs(xIw.cross(t * (-d)).x());
    EXPECT_NEAR(st.tau[0], tau_paper, 1e-14);
    // side flips the sign of the paper's torque: the cable leaves the other side of the drum.
    EXPECT_NEAR(xIw.cross(-d).x() * side, st.tau[0] / t, 1e-14);
  }
}

TEST(Statics, CableAlongDrumAxisHasNoTorque) {
  // Cable direction in F_w along x_w: |d_perp| = 0, so x_I^w = a x and tau = 0 (docs/model.md §3).
  // Vertical cable (inclination 0: v = e3, level attitude, so R^T v = e3) and the drum axis
  // turned vertical: RotY(-90 deg) maps x_w to +z_j.
  System s = case_study(true, 0.0);
  s.cables[0].mount.rot_y = -M_PI / 2;
  const QuadStaticsModel q = model_of(s, 0);
  const double t = 4.0;
  QuadStaticsState st;
  quad_statics(q, &t, st);
  ASSERT_TRUE(st.attitude_ok);
  EXPECT_EQ(st.tau[0], 0.0);
  EXPECT_LT((st.xI[0] - q.cable[0].Rw * model::Vec3(q.axial_offset, 0, 0)).norm(), 1e-15);
  EXPECT_TRUE(std::isfinite(st.fp.sum()));
}

TEST(Statics, AutoDiffDerivativesMatchFiniteDifferences) {
  using AD = Eigen::AutoDiffScalar<Eigen::Vector2d>;
  System s = case_study(true, 50.0);
  s.cables[0].mount.rot_z = 0.3;
  s.cables[0].mount.offset = model::Vec3(0.02, 0.0, -0.03);
  const QuadStaticsModel q = model_of(s, 0);
  // Derivatives of the slacks with respect to (t, r_d).
  auto slacks = [&](const Eigen::VectorXd& x) {
    QuadStaticsModel qq = q;
    qq.drum_radius = x[1];
    QuadStaticsState st;
    quad_statics(qq, &x[0], st);
    double out[10];
    const int n = constraint_slacks(qq, st, out);
    return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(out, n));
  };
  Eigen::VectorXd x(2);
  x << 6.0, 0.02;
  QuadStaticsModelT<AD> qa = cast_model<AD>(q);
  qa.drum_radius = AD(x[1], 2, 1);
  const AD t(x[0], 2, 0);
  QuadStaticsStateT<AD> st;
  quad_statics(qa, &t, st);
  AD out[10];
  const int n = constraint_slacks(qa, st, out);
  Eigen::MatrixXd J(n, 2);
  for (int i = 0; i < n; ++i)
    J.row(i) = out[i].derivatives().transpose();
  EXPECT_TRUE(vacts::testing::jacobian_matches(slacks, x, J, 1e-6, 1e-8));
  EXPECT_NEAR(out[0].value(), slacks(x)[0], 1e-15);
}

/// Every field of two statics models equal (==: what the memo must reproduce).
void expect_same_model(const QuadStaticsModel& a, const QuadStaticsModel& b, const char* what) {
  EXPECT_EQ(a.s, b.s) << what;
  EXPECT_EQ(a.exit, b.exit) << what;
  const double sa[] = {a.mass,    a.g0,      a.r,           a.kappa,        a.f_min, a.f_max,
                       a.cos_yaw, a.sin_yaw, a.drum_radius, a.axial_offset, a.side,  a.tau_max};
  const double sb[] = {b.mass,    b.g0,      b.r,           b.kappa,        b.f_min, b.f_max,
                       b.cos_yaw, b.sin_yaw, b.drum_radius, b.axial_offset, b.side,  b.tau_max};
  for (int k = 0; k < 12; ++k)
    EXPECT_EQ(sa[k], sb[k]) << what << " scalar " << k;
  EXPECT_EQ(a.xG, b.xG) << what;
  for (int k = 0; k < a.s; ++k) {
    const auto ku = static_cast<size_t>(k);
    EXPECT_EQ(a.cable[ku].v, b.cable[ku].v) << what << " cable " << k;
    EXPECT_EQ(a.cable[ku].Rw, b.cable[ku].Rw) << what << " cable " << k;
    EXPECT_EQ(a.cable[ku].xw, b.cable[ku].xw) << what << " cable " << k;
    EXPECT_EQ(a.cable[ku].point, b.cable[ku].point) << what << " cable " << k;
    EXPECT_EQ(a.cable[ku].tension_min, b.cable[ku].tension_min) << what << " cable " << k;
    EXPECT_EQ(a.cable[ku].tension_cap, b.cable[ku].tension_cap) << what << " cable " << k;
  }
}

TEST(Statics, EachEqualsOneByOne) {
  // quad_statics_each (the report of a row's quadrotors at t_max, step by step over all of them)
  // against quad_statics one quadrotor at a time, bit for bit, on seeded random models of every
  // exit kind, with tensions from 0 to beyond the thrust bound and degenerate attitudes (zero
  // thrust, thrust horizontal along the heading).
  std::mt19937 rng = seeded_rng(20261225u);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int degenerate = 0;
  for (int round = 0; round < 300; ++round) {
    const int n = 1 + round % 8;
    std::vector<QuadStaticsModel> models;
    std::vector<double> t;
    models.reserve(static_cast<std::size_t>(n));
    t.reserve(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {
      const int kind = (round + j) % 3;  // 0 tangent, 1 fixed, 2 ACTS
      System s = case_study(kind != 2, 180.0 * U(rng));
      vacts::testing::randomize_quadrotor0(s, rng, kind, false);
      QuadStaticsModel q = model_of(s, 0);
      double tj = 1.2 * thrust_tension_bound(q) * U(rng);
      if (round % 17 == 0 && j == 0) {  // zero thrust: t v = -W e3
        q.cable[0].v = -model::Vec3::UnitZ();
        tj = q.mass * q.g0;
      }
      if (round % 19 == 0 && j == n - 1) {  // horizontal thrust along the heading
        q.cable[0].v = model::Vec3(q.cos_yaw, q.sin_yaw, 0.0);
        q.mass = 0.0;
      }
      models.push_back(q);
      t.push_back(tj);
    }
    std::vector<const QuadStaticsModel*> qp;
    qp.reserve(models.size());
    for (const QuadStaticsModel& q : models)
      qp.push_back(&q);
    std::vector<QuadStaticsState> each(static_cast<std::size_t>(n));
    quad_statics_each(qp.data(), t.data(), each.data(), n);
    for (int j = 0; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      QuadStaticsState ref;
      quad_statics(models[ju], &t[ju], ref);
      const QuadStaticsState& got = each[ju];
      SCOPED_TRACE("round " + std::to_string(round) + " quadrotor " + std::to_string(j));
      ASSERT_EQ(got.attitude_ok, ref.attitude_ok);
      degenerate += ref.attitude_ok ? 0 : 1;
      ASSERT_EQ(bits(got.fz), bits(ref.fz));
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(bits(got.f[k]), bits(ref.f[k]));
        ASSERT_EQ(bits(got.mb[k]), bits(ref.mb[k]));
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(bits(got.R(k, c)), bits(ref.R(k, c)));
      }
      for (int k = 0; k < 4; ++k)
        ASSERT_EQ(bits(got.fp[k]), bits(ref.fp[k]));
      ASSERT_EQ(bits(got.tau[0]), bits(ref.tau[0]));
      if (ref.attitude_ok) {
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(bits(got.xI[0][k]), bits(ref.xI[0][k]));
      }
    }
  }
  EXPECT_GT(degenerate, 10);
}

TEST(Statics, MemoGivesTheModelOfAFreshBuild) {
  // build_statics_model with a StaticsModelMemo keeps the quadrotor's part when only the cables'
  // own parameters changed. On a random walk that changes a cable's direction or bounds most
  // steps and a quadrotor or mount parameter (or the exit, the payload's attitude) some steps,
  // the memo's model equals a fresh build at every step, with one cable and with two.
  const unsigned seed = vacts::testing::test_seed(20261224u);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  System s = case_study(true, 50.0);
  s.cables[1].quadrotor = 0;  // quadrotor 0 holds cables 0 and 1
  const std::array<int, 2> both{0, 1};
  for (int s_j : {1, 2}) {
    QuadStaticsModel q;
    StaticsModelMemo memo;
    int hits = 0;
    for (int k = 0; k < 400; ++k) {
      const double u = U(rng);
      auto& c = s.cables[static_cast<size_t>(k % s_j)];
      auto& quad = s.quadrotors[0];
      if (u < 0.5) {
        c.inclination = M_PI * U(rng);
      } else if (u < 0.6) {
        c.azimuth = 6 * U(rng);
      } else if (u < 0.7) {
        c.tension_min = U(rng);
        c.tension_max = U(rng) < 0.5 ? model::kInf : 20 + U(rng);
      } else if (u < 0.75) {
        c.mount.rot_z = 6 * U(rng);
      } else if (u < 0.8) {
        c.mount.offset.x() = 0.05 * U(rng);
      } else if (u < 0.85) {
        quad.yaw = 6 * U(rng);
      } else if (u < 0.88) {
        quad.winch.exit = U(rng) < 0.5 ? model::ExitModel::fixed : model::ExitModel::tangent;
      } else if (u < 0.91) {
        quad.body.mass = 1 + U(rng);
      } else if (u < 0.92) {
        quad.winch.side = U(rng) < 0.5 ? -1 : 1;
      } else if (u < 0.93) {
        s.gravity = 9 + U(rng);
      } else if (u < 0.94) {
        quad.winch.point = model::Vec3(0.01 * U(rng), 0.0, -0.02);  // read with a fixed exit
      } else if (u < 0.95) {
        quad.body.thrust_max = 4 + U(rng);
        quad.body.k_m = 5e-8 * (1 + U(rng));
      } else if (u < 0.96) {
        quad.winch.com = model::Vec3(0.0, 0.01 * U(rng), 0.0);
        quad.winch.axial_offset = 0.03 * U(rng);
        quad.winch.torque_max = 0.3 + U(rng);
      } else {
        s.payload.orientation = Eigen::AngleAxisd(U(rng), model::Vec3::UnitZ()).toRotationMatrix();
      }
      const int before = memo.s;
      const bool same_quad = before == s_j && u < 0.7;
      ASSERT_TRUE(build_statics_model(s, 0, both.data(), s_j, q, memo));
      QuadStaticsModel fresh;
      ASSERT_TRUE(build_statics_model(s, 0, both.data(), s_j, fresh));
      expect_same_model(q, fresh, s_j == 1 ? "one cable" : "two cables");
      if (same_quad) ++hits;
    }
    EXPECT_GT(hits, 200) << "the walk should mostly change the cables alone";
  }
  // A failed build leaves the model and memo as they were: the next build still agrees.
  System bad = s;
  bad.quadrotors[0].body.arm_length = -1.0;
  QuadStaticsModel q;
  StaticsModelMemo memo;
  ASSERT_TRUE(build_statics_model(s, 0, both.data(), 1, q, memo));
  EXPECT_FALSE(build_statics_model(bad, 0, both.data(), 1, q, memo));
  s.cables[0].inclination = 0.7;
  ASSERT_TRUE(build_statics_model(s, 0, both.data(), 1, q, memo));
  QuadStaticsModel fresh;
  ASSERT_TRUE(build_statics_model(s, 0, both.data(), 1, fresh));
  expect_same_model(q, fresh, "after a failed build");
}

TEST(Statics, MemoRejectsWhatAFreshBuildRejects) {
  // A memo hit skips the checks of the quadrotor's part of the flattened parameters (it passed
  // them when the memo was made), so every input a fresh build refuses must still be refused
  // right after a successful build with the memo, including the fields that part does not hold:
  // the winch's side (only its sign is in the shape) and its exit point with a tangent exit
  // (zeroed when flattened), and the payload's attitude.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  using Edit = std::function<void(System&)>;
  const std::vector<std::pair<const char*, Edit>> edits = {
      {"inclination NaN", [&](System& s) { s.cables[0].inclination = nan; }},
      {"azimuth inf", [](System& s) { s.cables[0].azimuth = model::kInf; }},
      {"tension_min < 0", [](System& s) { s.cables[0].tension_min = -1.0; }},
      {"tension_max NaN", [&](System& s) { s.cables[0].tension_max = nan; }},
      {"winch side 2", [](System& s) { s.quadrotors[0].winch.side = 2; }},
      {"winch side 0", [](System& s) { s.quadrotors[0].winch.side = 0; }},
      {"tangent exit, point NaN", [&](System& s) { s.quadrotors[0].winch.point.x() = nan; }},
      {"payload attitude NaN", [&](System& s) { s.payload.orientation(1, 2) = nan; }},
      {"arm length 0", [](System& s) { s.quadrotors[0].body.arm_length = 0.0; }},
      {"mount rotation NaN", [&](System& s) { s.cables[0].mount.rot_y = nan; }},
      {"torque_max 0", [](System& s) { s.quadrotors[0].winch.torque_max = 0.0; }},
      {"gravity NaN", [&](System& s) { s.gravity = nan; }},
  };
  const int cable = 0;
  for (const auto& [what, edit] : edits) {
    System s = case_study(true, 50.0);
    ASSERT_EQ(s.quadrotors[0].winch.exit, model::ExitModel::tangent);
    QuadStaticsModel q, fresh;
    StaticsModelMemo memo;
    ASSERT_TRUE(build_statics_model(s, 0, &cable, 1, q, memo)) << what;
    edit(s);
    EXPECT_FALSE(build_statics_model(s, 0, &cable, 1, fresh)) << what;
    EXPECT_FALSE(build_statics_model(s, 0, &cable, 1, q, memo)) << what;
  }
}

// ---------------------------------------------------------------------------------------------
// T for one cable.

TEST(TensionSpace, ClosedFormForCentredActs) {
  // ACTS with x_I = x_G = 0: m_b = 0, every propeller carries f_z/4, and t_max solves
  // |t v + m g0 e3| = 4 f_max: t_max = -m g0 cos(theta) + sqrt(f^2 - m^2 g0^2 sin^2(theta)).
  for (double incl : {0.0, 10.0, 30.0, 50.0, 70.0, 89.0, 90.0}) {
    System s = case_study(false, incl);
    s.quadrotors[0].body.com.setZero();
    const QuadStaticsModel q = model_of(s, 0);
    const double th = incl * kDeg, W = 1.05 * 9.81, F = 4 * 4.5;
    const double expected =
        -W * std::cos(th) + std::sqrt(F * F - W * W * std::sin(th) * std::sin(th));
    const TensionInterval T = tension_interval(q, Options{});
    ASSERT_EQ(T.pieces, 1) << incl;
    EXPECT_NEAR(T.hi, expected, 1e-9) << incl;  // the tension tolerance
    EXPECT_EQ(T.lo, 0.0);
    EXPECT_EQ(T.limit, Limit::propeller);
    QuadStaticsState st;
    quad_statics(q, &T.hi, st);
    // All four at f_max (m_b = 0); d f_p / d t <= 1/4, so 1e-9 N of tension is < 1e-9 N of force.
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(st.fp[k], 4.5, 1e-9);
  }
}

TEST(TensionSpace, SingleCableEvaluatorEqualsGeneralStatics) {
  // The specialised h(t) of the interval search against quad_statics + constraint_slacks on random
  // configurations of every exit kind (yaw, mount offset and rotation, side, COM, f_min, cables in
  // every direction) and tensions from 0 to beyond the thrust bound. Both compute the same
  // expressions in a different order: slacks are O(1) and formed from O(10) N forces, so 1e-12
  // absolute is ~100 ulp. The limiting constraint must be the same unless two slacks tie.
  const unsigned seed = vacts::testing::test_seed(21);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int compared = 0, infeasible = 0;
  for (int k = 0; k < 300; ++k) {
    const int kind = k % 3;  // 0 tangent, 1 fixed, 2 ACTS
    System s = case_study(kind != 2, 90.0 * (1.0 + U(rng)));
    vacts::testing::randomize_quadrotor0(s, rng, kind, false);
    const QuadStaticsModel qm = model_of(s, 0);
    const SingleCableFeasibility fast(qm);
    const double top = std::max(1.0, 1.2 * thrust_tension_bound(qm));
    for (int i = 0; i <= 20; ++i) {
      const double t = top * i / 20.0;
      int a_ref = -1, a_fast = -1;
      const double ref = feasibility(qm, &t, &a_ref);
      const double got = fast(t, &a_fast);
      ASSERT_NEAR(got, ref, 1e-12) << "case " << k << " t " << t;
      ++compared;
      if (ref < 0) ++infeasible;
      if (a_fast != a_ref) {
        // A tie: the two constraints' slacks agree to rounding.
        QuadStaticsState st;
        quad_statics(qm, &t, st);
        double sl[10];
        constraint_slacks(qm, st, sl);
        EXPECT_NEAR(sl[a_fast], sl[a_ref], 1e-12) << "case " << k << " t " << t;
      }
    }
  }
  // The sample must exercise both sides of the boundary.
  EXPECT_GT(infeasible, compared / 10);
  EXPECT_LT(infeasible, compared * 9 / 10);
}

TEST(TensionSpace, IntervalMatchesDenseScanAndBoundsAreActive) {
  // Case study and variations: the reported interval against a 20001-point scan of h(t) on
  // [0, t_cap]; at t_max one constraint is active (to the tolerance) and all hold.
  for (double incl : {0.0, 20.0, 50.0, 75.0}) {
    for (double rd : {0.005, 0.02, 0.05}) {
      System s = case_study(true, incl);
      s.quadrotors[0].winch.drum_radius = rd;
      s.cables[0].mount.offset = model::Vec3(0.03, 0.0, -0.05);
      const QuadStaticsModel q = model_of(s, 0);
      const TensionInterval T = tension_interval(q, Options{});
      const double cap = thrust_tension_bound(q);
      const int N = 20001;
      const auto [lo, hi] = dense_feasible_range(q, cap, N);
      if (std::isnan(lo)) {
        EXPECT_EQ(T.pieces, 0);
        continue;
      }
      ASSERT_GE(T.pieces, 1);
      const double res = cap / (N - 1);  // scan resolution
      EXPECT_LE(std::abs(T.lo - lo), res) << incl << " " << rd;
      EXPECT_LE(std::abs(T.hi - hi), res) << incl << " " << rd;
      EXPECT_GE(feasibility(q, &T.hi), 0.0);
      EXPECT_GE(feasibility(q, &T.lo), 0.0);
      const double beyond = T.hi + 2e-9;
      if (T.hi < cap - 1e-6) EXPECT_LT(feasibility(q, &beyond), 0.0);
      QuadStaticsState st;
      quad_statics(q, &T.hi, st);
      const double fmax_seen = st.fp.maxCoeff();
      if (T.limit == Limit::propeller) EXPECT_NEAR(fmax_seen, 4.5, 1e-8);
      if (T.limit == Limit::winch_torque) EXPECT_NEAR(st.tau[0], 0.5886, 1e-9);
      EXPECT_LE(fmax_seen, 4.5 + 1e-12);
      EXPECT_GE(st.fp.minCoeff(), -1e-12);
      EXPECT_LE(st.tau[0], 0.5886 + 1e-12);
    }
  }
}

TEST(TensionSpace, NarrowPieceBetweenScanSamplesIsFound) {
  // f_min close to f_max and a fixed exit off the axis (tests/data/reference/narrow_T.yaml, found
  // by the independent reference): T_1 = [0.0093, 0.613] N lies between the first two of the 16
  // samples of [0, ~10 N], all of which are infeasible. The peak search must find it; checked
  // against a 200001-point scan (resolution 5e-5 N) of the same h.
  const study::Study st = study::load_text(R"(vacts: 1
system:
  quadrotor: {mass: 1.098, com: [-0.008, 0.0057, -0.0226], arm_length: 0.125, k_f: 3.55e-6,
              k_m: 5.4e-8, thrust_min: 2.8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.0052, torque_max: 0.109, exit: fixed,
          point: [0.009, 0.0088, -0.0501], mount: {offset: [0.0304, 0.0028, 0.0182], rot_z: -130.8}}
  payload: {type: point, mass: 0.5}
  cables:
    - {quadrotor: 0, azimuth: -10.28, inclination: 74}
    - {quadrotor: 1, azimuth: 110,    inclination: 74}
    - {quadrotor: 2, azimuth: -130,   inclination: 74}
)",
                                           "narrow.yaml");
  const QuadStaticsModel q = model_of(st.system, 1);
  const double cap = thrust_tension_bound(q);
  int feasible_samples = 0;
  for (int i = 0; i < 16; ++i) {
    const double t = cap * i / 15.0;
    if (feasibility(q, &t) >= 0) ++feasible_samples;
  }
  ASSERT_EQ(feasible_samples, 0) << "the configuration no longer exercises the peak search";
  const TensionInterval T = tension_interval(q, Options{});
  ASSERT_EQ(T.pieces, 1);
  const int N = 200001;
  const auto [lo, hi] = dense_feasible_range(q, cap, N);
  ASSERT_FALSE(std::isnan(lo));
  const double res = cap / (N - 1);
  EXPECT_LE(std::abs(T.lo - lo), res);
  EXPECT_LE(std::abs(T.hi - hi), res);
  EXPECT_GE(feasibility(q, &T.lo), 0.0);
  EXPECT_GE(feasibility(q, &T.hi), 0.0);
  const double below = T.lo - 2e-9, above = T.hi + 2e-9;
  EXPECT_LT(feasibility(q, &below), 0.0);
  EXPECT_LT(feasibility(q, &above), 0.0);
  EXPECT_EQ(T.limit, Limit::propeller);
}

TEST(TensionSpace, CableRatingCapsTheInterval) {
  System s = case_study(true, 50.0);
  s.cables[0].tension_max = 2.0;
  const TensionInterval T = tension_interval(model_of(s, 0), Options{});
  EXPECT_EQ(T.hi, 2.0);
  EXPECT_EQ(T.limit, Limit::cap);
  s.cables[0].tension_min = 3.0;  // above the cap: empty
  EXPECT_EQ(tension_interval(model_of(s, 0), Options{}).pieces, 0);
}

TEST(TensionSpace, WinchTorqueLimits) {
  System s = case_study(true, 50.0);
  s.quadrotors[0].winch.torque_max = 0.05;  // 0.05 N m / 0.02 m = 2.5 N at most
  const TensionInterval T = tension_interval(model_of(s, 0), Options{});
  ASSERT_EQ(T.pieces, 1);
  EXPECT_EQ(T.limit, Limit::winch_torque);
  QuadStaticsState st;
  quad_statics(model_of(s, 0), &T.hi, st);
  EXPECT_NEAR(st.tau[0], 0.05, 1e-9 * 0.02 * 1.01);  // d tau / d t <= r_d
}

// ---------------------------------------------------------------------------------------------
// Zonotope (hyperplane shifting) against CGAL hulls of its 2^m vertices.

namespace {

struct RandomZonotope {
  int d = 3;
  std::vector<Vec6> g;
  std::vector<double> h;
  Vec6 c = Vec6::Zero();
};

RandomZonotope random_zonotope(std::mt19937& rng, int d, int m) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.2, 3.0);
  RandomZonotope z;
  z.d = d;
  for (int i = 0; i < m; ++i) {
    Vec6 g = Vec6::Zero();
    for (int a = 0; a < d; ++a)
      g[a] = N(rng);
    z.g.push_back(g);
    z.h.push_back(U(rng));
  }
  for (int a = 0; a < d; ++a)
    z.c[a] = N(rng);
  return z;
}

std::vector<Vec6> all_vertices(const RandomZonotope& z) {
  const int m = static_cast<int>(z.g.size());
  std::vector<Vec6> pts;
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    Vec6 p = z.c;
    for (int i = 0; i < m; ++i)
      p += ((mask >> i) & 1u ? z.h[i] : -z.h[i]) * z.g[i];
    pts.push_back(p);
  }
  return pts;
}

/// Every facet of `a` has a facet of `b` with the same normal and offset (to tol).
::testing::AssertionResult same_facets(int d, const std::vector<Facet>& a,
                                       const std::vector<Facet>& b, double tol) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << a.size() << " vs " << b.size() << " facets";
  for (const Facet& f : a) {
    bool found = false;
    for (const Facet& e : b) {
      if ((f.normal.head(d) - e.normal.head(d)).cwiseAbs().maxCoeff() <= tol &&
          std::abs(f.offset - e.offset) <= tol * (1 + std::abs(f.offset))) {
        found = true;
        break;
      }
    }
    if (!found) {
      return ::testing::AssertionFailure() << "facet n = " << f.normal.head(d).transpose()
                                           << ", d = " << f.offset << " has no match";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(Zonotope, HyperplaneShiftingMatchesCgalHull) {
  const unsigned seed = vacts::testing::test_seed(13);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  for (int d : {3, 6}) {
    for (int m = d; m <= (d == 3 ? 12 : 8); ++m) {
      const RandomZonotope z = random_zonotope(rng, d, m);
      std::vector<Facet> hsm, cg;
      std::uint64_t cand = 0;
      ZonotopeScratch scratch;
      ASSERT_EQ(hyperplane_shifting(d, z.g.data(), z.h.data(), m, z.c, hsm, cand, scratch),
                ZonotopeStatus::ok);
      EXPECT_EQ(cand, binomial(m, d - 1));
      // Generic generators: every (d-1)-subset gives two facets.
      EXPECT_EQ(hsm.size(), 2 * binomial(m, d - 1));
      std::vector<Vec6> verts;
      ASSERT_EQ(convex_hull(d, all_vertices(z), cg, &verts), HullStatus::ok);
      // Unit normals and offsets of O(10): double-precision hulls agree to ~1e-12; 1e-9 stated.
      EXPECT_TRUE(same_facets(d, hsm, cg, 1e-9)) << "d " << d << " m " << m;
      // Capacity margin of a random point, with and without a disturbance box.
      Vec6 w = z.c, half = Vec6::Zero();
      for (int a = 0; a < d; ++a)
        w[a] += 0.5 * std::normal_distribution<double>(0, 1)(rng);
      half.head(d).setConstant(0.1);
      for (const Vec6& hw : {Vec6(Vec6::Zero()), half}) {
        const Margin a = capacity_margin(d, hsm, w, hw), b = capacity_margin(d, cg, w, hw);
        EXPECT_NEAR(a.gamma, b.gamma, 1e-9);
      }
      // Vertices from the facets = the hull's extreme points.
      std::vector<Vec6> zv;
      ASSERT_EQ(zonotope_vertices(d, z.g.data(), z.h.data(), m, z.c, hsm, zv), 0);
      EXPECT_EQ(zv.size(), verts.size());
    }
  }
}

TEST(Zonotope, DegenerateGeneratorsAreDeduplicated) {
  // Parallel and coplanar generators: several subsets span one hyperplane. Compare with CGAL.
  const unsigned seed = vacts::testing::test_seed(14);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  for (int d : {3, 6}) {
    // 6-D: 8 generators (256 points for CGAL); 3-D: 7 plus a zero generator.
    RandomZonotope z = random_zonotope(rng, d, d == 3 ? d + 1 : d);
    z.g.push_back(-2.0 * z.g[0]);  // parallel to g_0
    z.h.push_back(0.7);
    z.g.push_back(z.g[1] + 0.5 * z.g[2]);  // in span(g_1, g_2)
    z.h.push_back(1.1);
    z.g.push_back(Vec6::Zero());  // zero generator
    z.h.push_back(1.0);
    const int m = static_cast<int>(z.g.size());
    std::vector<Facet> hsm, cg;
    std::uint64_t cand = 0;
    ZonotopeScratch scratch;
    ASSERT_EQ(hyperplane_shifting(d, z.g.data(), z.h.data(), m, z.c, hsm, cand, scratch),
              ZonotopeStatus::ok);
    ASSERT_EQ(convex_hull(d, all_vertices(z), cg, nullptr), HullStatus::ok);
    EXPECT_TRUE(same_facets(d, hsm, cg, 1e-9)) << "d " << d;
  }
}

TEST(Zonotope, FlatGeneratorsAreReported) {
  // Coplanar cables (all horizontal) in 3-D and fewer than 6 cables in 6-D: rank < d.
  RandomZonotope z;
  z.d = 3;
  for (int i = 0; i < 5; ++i) {
    Vec6 g = Vec6::Zero();
    g[0] = std::cos(i);
    g[1] = std::sin(i);
    z.g.push_back(g);
    z.h.push_back(1.0);
  }
  std::vector<Facet> f;
  std::uint64_t cand = 0;
  ZonotopeScratch scratch;
  EXPECT_EQ(hyperplane_shifting(3, z.g.data(), z.h.data(), 5, z.c, f, cand, scratch),
            ZonotopeStatus::flat);
  EXPECT_TRUE(f.empty());
  EXPECT_EQ(hyperplane_shifting(6, z.g.data(), z.h.data(), 5, z.c, f, cand, scratch),
            ZonotopeStatus::flat);
  std::vector<Facet> cg;
  EXPECT_EQ(convex_hull(3, all_vertices(z), cg, nullptr), HullStatus::flat);
}

TEST(Zonotope, BinomialIs64Bit) {
  EXPECT_EQ(binomial(24, 5), 42504u);
  EXPECT_EQ(binomial(24, 2), 276u);
  EXPECT_EQ(binomial(60, 30), 118264581564861424ull);
  EXPECT_EQ(binomial(5, 7), 0u);
}

// ---------------------------------------------------------------------------------------------
// Capacity margin against linear programs on whole analyses.

namespace {

#ifdef VACTS_HAVE_GLPK
/// The tension set of an analysis as LP constraints on t (m entries): boxes for s_j = 1 and the
/// polygon's edge half-planes for s_j = 2.
void tension_constraints(const System& sys, const Analysis& a, Lp& lp) {
  const int m = sys.m();
  lp.lo.resize(m);
  lp.hi.resize(m);
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> rhs;
  for (int i = 0; i < m; ++i) {
    lp.lo[i] = a.cables[i].tension_min;
    lp.hi[i] = a.cables[i].tension_max;
  }
  for (int j = 0; j < sys.n(); ++j) {
    const auto& poly = a.quadrotors[j].polygon;
    if (poly.size() < 3) continue;
    const std::vector<int> idx = model::cable_indices_on(sys, j);
    for (size_t k = 0; k < poly.size(); ++k) {
      const Vec2 p = poly[k], q = poly[(k + 1) % poly.size()];
      // Counter-clockwise: inside is to the left, (q - p) x (t - p) >= 0.
      Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(m);
      r[idx[0]] = (q - p).y();
      r[idx[1]] = -(q - p).x();
      rows.push_back(r);
      rhs.push_back((q - p).y() * p.x() - (q - p).x() * p.y());
    }
  }
  lp.Ale.resize(static_cast<int>(rows.size()), m);
  lp.ble.resize(static_cast<int>(rows.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    lp.Ale.row(static_cast<int>(r)) = rows[r];
    lp.ble[static_cast<int>(r)] = rhs[r];
  }
}

Eigen::MatrixXd wrench_matrix(const System& sys, int d) {
  Eigen::MatrixXd G(d, sys.m());
  for (int i = 0; i < sys.m(); ++i) {
    const model::Cable& c = sys.cables[i];
    const model::Vec3 v = sys.payload.orientation * model::cable_unit(c.azimuth, c.inclination);
    G.col(i).head<3>() = v;
    if (d == 6) {
      const model::Vec3 xb = sys.payload.orientation * sys.payload.attachments[c.attachment];
      G.col(i).tail<3>() = xb.cross(v) / sys.required.moment_scale;
    }
  }
  return G;
}

/// max s such that w + s u is in W_a (LP over t and s); NaN when w + s u is never in W_a.
double ray_lp(const System& sys, const Analysis& a, const Eigen::VectorXd& w,
              const Eigen::VectorXd& u) {
  const int m = sys.m(), d = static_cast<int>(w.size());
  Lp base;
  tension_constraints(sys, a, base);
  Lp lp;
  lp.c = Eigen::VectorXd::Zero(m + 1);
  lp.c[m] = 1.0;
  lp.lo.resize(m + 1);
  lp.hi.resize(m + 1);
  lp.lo.head(m) = base.lo;
  lp.hi.head(m) = base.hi;
  lp.lo[m] = -1e6;
  lp.hi[m] = 1e6;
  lp.Aeq.resize(d, m + 1);
  lp.Aeq.leftCols(m) = wrench_matrix(sys, d);
  lp.Aeq.col(m) = -u;
  lp.beq = w;
  lp.Ale = Eigen::MatrixXd::Zero(base.Ale.rows(), m + 1);
  lp.Ale.leftCols(m) = base.Ale;
  lp.ble = base.ble;
  lp.solve();
  return lp.feasible ? lp.value : NAN;
}

/// Checks a finished analysis against LPs: facet offsets are support values of W_a, gamma equals
/// the ray LP along the limiting normal (when feasible), every random ray reaches at least gamma,
/// and membership of w_r agrees with the sign of gamma.
void check_against_lp(const System& sys, const Analysis& a, std::mt19937& rng) {
  ASSERT_EQ(a.status, Status::ok);
  const int d = a.wrench_set.dimension, m = sys.m();
  Lp base;
  tension_constraints(sys, a, base);
  const Eigen::MatrixXd G = wrench_matrix(sys, d);
  // LP optimum vs closed-form / hull offsets: data O(10 N), exact LP; 1e-8 allows for the
  // polygon's tolerance-sized vertices and the double arithmetic of the offsets.
  for (const Facet& f : a.wrench_set.facets) {
    Lp lp = base;
    lp.c = G.transpose() * f.normal.head(d);
    lp.solve();
    ASSERT_TRUE(lp.feasible);
    EXPECT_NEAR(lp.value, f.offset, 1e-8);
  }
  const Eigen::VectorXd w = a.required_center.head(d);
  const Vec6 n = a.wrench_set.facets[a.limiting_facet].normal;
  const double s_star = ray_lp(sys, a, w, n.head(d));
  if (a.capacity_margin >= 0) {
    EXPECT_NEAR(s_star, a.capacity_margin, 1e-8);
    std::normal_distribution<double> N(0, 1);
    for (int k = 0; k < 10; ++k) {
      Eigen::VectorXd u(d);
      for (int c = 0; c < d; ++c)
        u[c] = N(rng);
      u.normalize();
      EXPECT_GE(ray_lp(sys, a, w, u), a.capacity_margin - 1e-8);
    }
  }
  // Membership: w_r in W_a iff gamma >= 0 (away from the boundary, |gamma| > 1e-7).
  Lp mem = base;
  mem.c = Eigen::VectorXd::Zero(m);
  mem.Aeq = G;
  mem.beq = w;
  mem.solve();
  if (std::abs(a.capacity_margin) > 1e-7) EXPECT_EQ(mem.feasible, a.capacity_margin > 0);
}
#endif

}  // namespace

TEST(CapacityMargin, MatchesLinearProgramsOnRandomSystems) {
#ifndef VACTS_HAVE_GLPK
  GTEST_SKIP() << "GLPK not linked";
#else
  const unsigned seed = vacts::testing::test_seed(15);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int feasible = 0, infeasible = 0;
  for (int k = 0; k < 30; ++k) {
    System s = case_study(U(rng) < 0.5, 30.0);
    s.payload.mass = 0.2 + 1.2 * U(rng);
    for (auto& c : s.cables) {
      c.azimuth += 0.5 * (U(rng) - 0.5);
      c.inclination = (15 + 45 * U(rng)) * kDeg;
      c.mount.rot_z = 2 * M_PI * U(rng);
      c.mount.offset = model::Vec3(0.04 * (U(rng) - 0.5), 0.04 * (U(rng) - 0.5), -0.05 * U(rng));
    }
    Workspace ws(s);
    const Analysis& a = analyze(s, ws);
    if (a.status != Status::ok) continue;
    (a.capacity_margin > 0 ? feasible : infeasible)++;
    check_against_lp(s, a, rng);
  }
  EXPECT_GT(feasible, 3);
  EXPECT_GT(infeasible, 3);
#endif
}

TEST(CapacityMargin, RigidPayloadMatchesCgalAndLp) {
  const unsigned seed = vacts::testing::test_seed(16);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  System s = rigid_six(40.0);
  s.required.disturbance_force = model::Vec3(0.2, 0.1, 0.0);
  s.required.disturbance_moment = model::Vec3(0.0, 0.05, 0.02);
  Options o;
  o.want_vertices = true;
  Workspace ws(s, o);
  const Analysis& a = analyze(s, ws);
  ASSERT_EQ(a.status, Status::ok);
  EXPECT_EQ(a.wrench_set.dimension, 6);
  EXPECT_EQ(a.required_vertices.size(), 16u);  // 4 non-zero half-widths
  // The W_a zonotope against the CGAL hull of its own vertices.
  std::vector<Facet> cg;
  ASSERT_EQ(convex_hull(6, a.wrench_set.vertices, cg, nullptr), HullStatus::ok);
  EXPECT_TRUE(same_facets(6, a.wrench_set.facets, cg, 1e-9));
  // gamma from the closed form = the minimum over the box vertices, directly.
  double direct = model::kInf;
  for (const Vec6& w : a.required_vertices) {
    for (const Facet& f : a.wrench_set.facets)
      direct = std::min(direct, f.offset - f.normal.dot(w));
  }
  EXPECT_NEAR(a.capacity_margin, direct, 1e-12);
  const Facet& lim = a.wrench_set.facets[a.limiting_facet];
  EXPECT_NEAR(lim.offset - lim.normal.dot(a.required_vertices[a.limiting_vertex]),
              a.capacity_margin, 1e-12);
#ifdef VACTS_HAVE_GLPK
  check_against_lp(s, a, rng);
#endif
}

// ---------------------------------------------------------------------------------------------
// Two cables on one quadrotor: tension polygon and the CGAL Minkowski path.

namespace {
System shared_quadrotor() {
  // Rigid payload, 4 quadrotors, 6 cables: quadrotors 0 and 1 carry two cables each.
  System s = rigid_six(35.0);
  s.quadrotors.resize(4);
  s.cables[1].quadrotor = 0;
  s.cables[3].quadrotor = 1;
  s.cables[2].quadrotor = 2;
  s.cables[4].quadrotor = 3;
  s.cables[5].quadrotor = 1;
  s.cables[0].quadrotor = 0;
  // Two cables per quadrotor double the load: stronger propellers keep T non-empty.
  for (auto& q : s.quadrotors)
    q.body.thrust_max = 8.0;
  s.payload.mass = 1.0;
  return s;
}
}  // namespace

TEST(Statics, FeasibilityEachEqualsOneByOne) {
  // feasibility_each (the points of a tension polygon's grid, bracket and march, docs/wrench.md)
  // against feasibility one point at a time, bit for bit: seeded random one-cable models of every
  // exit kind and the two-cable quadrotor of shared_quadrotor(), 1 to 4 points, tensions from 0
  // to beyond the thrust bound, and a point of zero thrust among regular ones (its attitude
  // undefined: every slack -1).
  std::mt19937 rng = seeded_rng(20261229u);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const QuadStaticsModel two = model_of(shared_quadrotor(), 0);
  ASSERT_EQ(two.s, 2);
  int compared = 0, degenerate = 0;
  for (int round = 0; round < 400; ++round) {
    const int n = 1 + round % kFeasibilityEach;
    QuadStaticsModel q = two;
    double t[2 * kFeasibilityEach];
    if (round % 2 == 0) {
      const int kind = (round / 2) % 3;  // 0 tangent, 1 fixed, 2 ACTS
      System s = case_study(kind != 2, 180.0 * U(rng));
      vacts::testing::randomize_quadrotor0(s, rng, kind, false);
      q = model_of(s, 0);
      for (int i = 0; i < n; ++i)
        t[i] = 1.2 * thrust_tension_bound(q) * U(rng);
      if (round % 10 == 0) {  // zero thrust at the last point: t v = -W e3
        q.cable[0].v = -model::Vec3::UnitZ();
        t[n - 1] = q.mass * q.g0;
      }
    } else {
      for (int i = 0; i < 2 * n; ++i)
        t[i] = 40.0 * U(rng);
    }
    double h[kFeasibilityEach];
    feasibility_each(q, t, n, h);
    for (int i = 0; i < n; ++i) {
      const double ref = feasibility(q, t + static_cast<std::ptrdiff_t>(i) * q.s);
      ASSERT_EQ(bits(h[i]), bits(ref)) << "round " << round << " point " << i;
      degenerate += ref == -1.0 ? 1 : 0;
      ++compared;
    }
  }
  std::printf("%d points compared, %d of them without an attitude\n", compared, degenerate);
  EXPECT_GT(compared, 900);
  EXPECT_GT(degenerate, 10);
}

TEST(TensionPolygon, MatchesBruteForceGrid) {
  System s = shared_quadrotor();
  const QuadStaticsModel q = model_of(s, 0);
  ASSERT_EQ(q.s, 2);
  std::vector<Vec2> poly;
  PolygonScratch scratch;
  Options o;
  const TensionPolygon P = tension_polygon(q, o, poly, scratch);
  ASSERT_FALSE(P.empty);
  ASSERT_GE(poly.size(), 3u);
  // Counter-clockwise.
  double area = 0;
  for (size_t k = 0; k < poly.size(); ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % poly.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_GT(area, 0);
  // Vertices on the boundary: feasible, with an infeasible point within 1e-6 N outside.
  Vec2 centroid = Vec2::Zero();
  for (const Vec2& p : poly)
    centroid += p / static_cast<double>(poly.size());
  double max_edge = 0;
  for (size_t k = 0; k < poly.size(); ++k)
    max_edge = std::max(max_edge, (poly[(k + 1) % poly.size()] - poly[k]).norm());
  // Brute force on a 201 x 201 grid of the polygon's bounding box, grown by 20 %.
  Vec2 lo = poly[0], hi = poly[0];
  for (const Vec2& p : poly) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec2 pad = 0.2 * (hi - lo);
  lo = (lo - pad).cwiseMax(Vec2(q.cable[0].tension_min, q.cable[1].tension_min));
  hi += pad;
  auto signed_dist = [&](const Vec2& t) {  // > 0 inside
    double dmin = model::kInf;
    for (size_t k = 0; k < poly.size(); ++k) {
      const Vec2 a = poly[k], b = poly[(k + 1) % poly.size()];
      const Vec2 e = (b - a).normalized();
      dmin = std::min(dmin, e.x() * (t - a).y() - e.y() * (t - a).x());
    }
    return dmin;
  };
  const int G = 201;
  double worst_outside = 0;
  int inside_infeasible = 0, inside = 0;
  for (int i = 0; i < G; ++i) {
    for (int k = 0; k < G; ++k) {
      const Vec2 t(lo.x() + (hi.x() - lo.x()) * i / (G - 1),
                   lo.y() + (hi.y() - lo.y()) * k / (G - 1));
      const bool feas = feasibility(q, t.data()) >= 0 && (t.array() >= 0).all();
      const double sd = signed_dist(t);
      if (sd > 1e-9) {
        ++inside;
        inside_infeasible += feas ? 0 : 1;
      } else if (feas) {
        worst_outside = std::max(worst_outside, -sd);
      }
    }
  }
  EXPECT_GT(inside, 100);
  // The feasible set is convex here, so the inscribed polygon is inside it.
  EXPECT_EQ(inside_infeasible, 0);
  // Feasible points outside lie in the caps cut off by the chords: their depth is bounded by the
  // sagitta of an edge, at most a quarter of the longest edge for a turn of <= 90 deg per edge.
  std::printf("polygon: %zu vertices, longest edge %.4g N, deepest feasible point outside %.4g N\n",
              poly.size(), max_edge, worst_outside);
  EXPECT_LE(worst_outside, 0.25 * max_edge);
}

TEST(Analysis, SharedQuadrotorUsesTheHullPath) {
  const unsigned seed = vacts::testing::test_seed(17);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  System s = shared_quadrotor();
  Options o;
  o.want_vertices = true;
  // 8 rays: the 6-D Minkowski sum then has 8 x 8 x 2 x 2 = 256 points; CGAL's dD triangulation
  // of ~1000 points takes over a minute on the CI machine (see docs/wrench.md).
  o.polygon_rays = 8;
  Workspace ws(s, o);
  const Analysis& a = analyze(s, ws);
  ASSERT_EQ(a.status, Status::ok) << message(a.error) << " pieces " << a.cables[0].pieces << " "
                                  << a.cables[3].pieces << " " << a.cables[2].pieces << " "
                                  << a.cables[4].pieces;
  EXPECT_EQ(a.quadrotors[0].cables, 2);
  EXPECT_GE(a.quadrotors[0].polygon.size(), 3u);
  EXPECT_FALSE(a.wrench_set.facets.empty());
  EXPECT_FALSE(a.wrench_set.vertices.empty());
  for (const Facet& f : a.wrench_set.facets)
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
#ifdef VACTS_HAVE_GLPK
  check_against_lp(s, a, rng);
#endif
}

// ---------------------------------------------------------------------------------------------
// Degenerate physics and bad input: clear statuses, finite numbers.

namespace {
void expect_no_nan(const Analysis& a) {
  EXPECT_FALSE(std::isnan(a.capacity_margin));
  for (const CableResult& c : a.cables) {
    EXPECT_TRUE(std::isfinite(c.tension_min));
    EXPECT_TRUE(std::isfinite(c.tension_max));
  }
  for (const QuadrotorResult& q : a.quadrotors) {
    EXPECT_TRUE(std::isfinite(q.thrust_max));
    EXPECT_TRUE(q.attitude.allFinite());
    for (double f : q.propeller_forces_at_tension_max)
      EXPECT_TRUE(std::isfinite(f));
  }
  for (const Facet& f : a.wrench_set.facets)
    EXPECT_TRUE(f.normal.allFinite() && std::isfinite(f.offset));
  if (a.status != Status::ok) EXPECT_EQ(a.capacity_margin, -model::kInf);
}
}  // namespace

TEST(Analysis, CaseStudyIsConsistent) {
  const System s = case_study(true, 50.0);
  Workspace ws(s);
  const Analysis& a = analyze(s, ws);
  ASSERT_EQ(a.status, Status::ok);
  EXPECT_EQ(a.wrench_set.facets.size(), 6u);  // 3 generators in 3-D: a parallelepiped
  EXPECT_EQ(a.required_vertices.size(), 1u);
  EXPECT_NEAR(a.required_center[2], 9.81, 1e-15);
  // With rot_z = 0 on every quadrotor the drum axis makes a different angle with each cable, so
  // the three cables differ; what limits them is a propeller (the yaw moment of the tangent exit's
  // lever arm: yaw is the weak axis, kappa = 0.015 m << r = 0.125 m).
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(a.cables[i].limit, Limit::propeller);
  expect_no_nan(a);
  // The ACTS twin has a larger margin (the paper's comparison (i): the VACTS pays for the winch
  // moments). With x_G = 0 it is symmetric (m_b = 0 for every quadrotor): the three cables agree to
  // the tension tolerance. (With x_G = [0,0,-0.02] they do not: the gravity moment of a quadrotor
  // tilted along an arm loads one propeller pair, tilted between arms it is shared.)
  System acts = case_study(false, 50.0);
  Workspace wa0(acts);
  EXPECT_GT(analyze(acts, wa0).capacity_margin, a.capacity_margin);
  for (auto& q : acts.quadrotors)
    q.body.com.setZero();
  Workspace wa(acts);
  const Analysis& b = analyze(acts, wa);
  ASSERT_EQ(b.status, Status::ok);
  for (int i = 1; i < 3; ++i)
    EXPECT_NEAR(b.cables[i].tension_max, b.cables[0].tension_max, 2e-9);
  EXPECT_GT(b.capacity_margin, 0.0);
}

TEST(Analysis, DegenerateConfigurationsGiveStatuses) {
  {
    System s = case_study(true, 90.0);  // coplanar horizontal cables: flat W_a
    Workspace ws(s);
    const Analysis& a = analyze(s, ws);
    EXPECT_EQ(a.status, Status::infeasible);
    expect_no_nan(a);
  }
  {
    System s = case_study(true, 0.0);  // all cables vertical: rank 1
    Workspace ws(s);
    const Analysis& a = analyze(s, ws);
    EXPECT_EQ(a.status, Status::infeasible);
    expect_no_nan(a);
  }
  {
    System s = case_study(true, 50.0);
    s.payload.mass = 30.0;  // too heavy: W_a exists, gamma < 0
    Workspace ws(s);
    const Analysis& a = analyze(s, ws);
    EXPECT_EQ(a.status, Status::ok);
    EXPECT_LT(a.capacity_margin, 0.0);
    expect_no_nan(a);
  }
  {
    System s = case_study(true, 50.0);
    for (auto& q : s.quadrotors)
      q.body.mass = 2.0;  // cannot lift itself: empty T
    Workspace ws(s);
    const Analysis& a = analyze(s, ws);
    EXPECT_EQ(a.status, Status::infeasible);
    EXPECT_EQ(a.cables[0].pieces, 0);
    expect_no_nan(a);
  }
  {
    System s = case_study(true, 50.0);
    for (auto& q : s.quadrotors)
      q.body.thrust_min = q.body.thrust_max;  // P is a point
    Workspace ws(s);
    const Analysis& a = analyze(s, ws);
    EXPECT_EQ(a.status, Status::infeasible);
    expect_no_nan(a);
  }
  {
    System s = case_study(true, 180.0);  // cables straight down: the thrust vanishes at t = m g0
    Workspace ws(s);
    const Analysis& a = analyze(s, ws);
    EXPECT_NE(a.status, Status::error);
    expect_no_nan(a);
  }
  {
    System s = case_study(true, 50.0);
    s.quadrotors[1].body.thrust_max = NAN;
    Workspace ws(s);
    const Analysis& a = analyze(s, ws);
    EXPECT_EQ(a.status, Status::error);
    EXPECT_EQ(a.error, ErrorCode::invalid_parameter);
    expect_no_nan(a);
  }
  {
    const System s = case_study(true, 50.0);
    Workspace ws(s);
    const System other = rigid_six();
    EXPECT_EQ(analyze(other, ws).error, ErrorCode::bad_shape);
  }
}

TEST(Analysis, AReusedWorkspaceGivesAFreshOnesResults) {
  // A sweep reuses one Workspace row after row (its statics memos keep the quadrotors' parts):
  // along the inclination, with the drum radius or a mount changed now and then, every result
  // equals that of a fresh Workspace, exactly.
  System s = case_study(true, 0.0);
  Workspace ws(s);
  for (int k = 0; k < 600; ++k) {
    for (auto& c : s.cables)
      c.inclination = (0.2 * (k % 200)) * kDeg * 2.0;
    if (k % 200 == 0) {
      const int block = k / 200;
      for (auto& q : s.quadrotors)
        q.winch.drum_radius = 0.005 + 0.01 * block;
      s.cables[1].mount.rot_z = 0.3 * block;
    }
    const Analysis& a = analyze(s, ws);
    Workspace fresh_ws(s);
    const Analysis& b = analyze(s, fresh_ws);
    ASSERT_EQ(a.status, b.status) << "row " << k;
    EXPECT_EQ(a.capacity_margin, b.capacity_margin) << "row " << k;
    for (std::size_t i = 0; i < a.cables.size(); ++i) {
      EXPECT_EQ(a.cables[i].tension_min, b.cables[i].tension_min) << "row " << k;
      EXPECT_EQ(a.cables[i].tension_max, b.cables[i].tension_max) << "row " << k;
      EXPECT_EQ(a.cables[i].pieces, b.cables[i].pieces) << "row " << k;
    }
    for (std::size_t j = 0; j < a.quadrotors.size(); ++j)
      EXPECT_EQ(a.quadrotors[j].thrust_max, b.quadrotors[j].thrust_max) << "row " << k;
  }
}

/// Two analyses bit for bit equal (what analyze_pair must give against analyze alone).
void expect_same_analysis(const Analysis& a, const Analysis& b, const std::string& what) {
  ASSERT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.error, b.error) << what;
  EXPECT_EQ(a.reason, b.reason) << what;
  EXPECT_EQ(bits(a.capacity_margin), bits(b.capacity_margin)) << what;
  EXPECT_EQ(a.limiting_facet, b.limiting_facet) << what;
  EXPECT_EQ(a.wrench_set.facets.size(), b.wrench_set.facets.size()) << what;
  for (std::size_t i = 0; i < a.cables.size(); ++i) {
    EXPECT_EQ(bits(a.cables[i].tension_min), bits(b.cables[i].tension_min)) << what << " " << i;
    EXPECT_EQ(bits(a.cables[i].tension_max), bits(b.cables[i].tension_max)) << what << " " << i;
    EXPECT_EQ(a.cables[i].pieces, b.cables[i].pieces) << what << " " << i;
    EXPECT_EQ(a.cables[i].limit, b.cables[i].limit) << what << " " << i;
    EXPECT_EQ(a.cables[i].certified, b.cables[i].certified) << what << " " << i;
  }
  for (std::size_t j = 0; j < a.quadrotors.size(); ++j)
    EXPECT_EQ(bits(a.quadrotors[j].thrust_max), bits(b.quadrotors[j].thrust_max)) << what;
}

TEST(Analysis, PairsGiveWhatEachRowGivesAlone) {
  // analyze_pair against analyze on each system alone (fresh Workspaces), on seeded random pairs
  // of case-study systems (every exit kind, feasible and not, some invalid), with and without
  // certification; and where it must fall back: a two-cable quadrotor (hull path), continuation,
  // six quadrotors per row (more than the lanes hold for two rows).
  const unsigned seed = vacts::testing::test_seed(20261224u);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const auto random_system = [&](System s) {
    for (auto& q : s.quadrotors) {
      q.winch.drum_radius = 0.05 * U(rng);
      q.winch.exit = U(rng) < 0.2 ? model::ExitModel::fixed : model::ExitModel::tangent;
      q.yaw = 6 * U(rng);
    }
    for (auto& c : s.cables) {
      c.inclination = 1.4 * U(rng);
      c.mount.rot_z = 6 * U(rng);
    }
    if (U(rng) < 0.05) s.quadrotors[1].body.arm_length = -1.0;  // invalid: an error result
    return s;
  };
  int together = 0;
  for (int k = 0; k < 200; ++k) {
    Options o;
    o.certify = k % 3 == 0;
    const System a = random_system(case_study(true, 50.0));
    const System b = random_system(case_study(k % 4 != 0, 50.0));  // ACTS with VACTS too
    Workspace wa(a, o), wb(b, o);
    const std::array<const Analysis*, 2> r = analyze_pair(a, wa, b, wb);
    Workspace fa(a, o), fb(b, o);
    expect_same_analysis(*r[0], analyze(a, fa), "first of pair " + std::to_string(k));
    expect_same_analysis(*r[1], analyze(b, fb), "second of pair " + std::to_string(k));
    together += r[0]->status != Status::error && r[1]->status != Status::error ? 1 : 0;
  }
  EXPECT_GT(together, 150);
  // Fallbacks: the same results, each analysed alone.
  Options cont;
  cont.continuation = true;
  const System six = rigid_six(40.0), shared = shared_quadrotor();
  for (const auto& [sys, o] : std::vector<std::pair<System, Options>>{
           {shared, Options{}}, {case_study(true, 45.0), cont}, {six, Options{}}}) {
    System other = sys;
    other.cables[0].inclination += 0.05;
    Workspace wa(sys, o), wb(other, o);
    const std::array<const Analysis*, 2> r = analyze_pair(sys, wa, other, wb);
    Workspace fa(sys, o), fb(other, o);
    expect_same_analysis(*r[0], analyze(sys, fa), "fallback, first");
    expect_same_analysis(*r[1], analyze(other, fb), "fallback, second");
  }
}

TEST(Analysis, RandomSystemsNeverProduceNaN) {
  const unsigned seed = vacts::testing::test_seed(18);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  System s = case_study(true, 50.0);
  Workspace ws(s);
  for (int k = 0; k < 300; ++k) {
    for (auto& q : s.quadrotors) {
      q.winch.drum_radius = 0.1 * U(rng);
      q.winch.axial_offset = 0.1 * (U(rng) - 0.5);
      q.winch.torque_max = 0.01 + U(rng);
      q.winch.exit = U(rng) < 0.2 ? model::ExitModel::fixed : model::ExitModel::tangent;
      q.yaw = 6 * U(rng);
    }
    for (auto& c : s.cables) {
      c.inclination = M_PI * U(rng);
      c.azimuth = 6 * U(rng);
      c.mount.rot_z = 6 * U(rng);
      c.mount.rot_x = U(rng) < 0.3 ? 6 * U(rng) : 0.0;
      c.mount.offset = model::Vec3(0.1 * (U(rng) - 0.5), 0.1 * (U(rng) - 0.5), -0.1 * U(rng));
    }
    s.payload.mass = 3 * U(rng);
    const Analysis& a = analyze(s, ws);
    ASSERT_NE(a.status, Status::error) << message(a.error);
    expect_no_nan(a);
  }
}
