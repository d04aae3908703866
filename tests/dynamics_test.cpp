// Dynamic models: the inverse dynamic model eq:IDM against the forward dynamics and against
// second differences of the geometric model, hover, the quadrotor rigid body about J against
// Newton-Euler about the COM, the propeller allocation and the winch.
#include "vacts/dynamics/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cstdio>
#include <numbers>
#include <random>

#include "support/case_study.hpp"
#include "support/finite_difference.hpp"
#include "vacts/model/frames.hpp"

namespace {

using namespace vacts;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using model::Mat3;
using model::Vec3;
constexpr double kDeg = std::numbers::pi / 180.0;

Mat3 expmap(const Vec3& w) {
  const double a = w.norm();
  return a > 0 ? Eigen::AngleAxisd(a, w / a).toRotationMatrix() : Mat3::Identity();
}

// The paper's case study (docs/model.md §7) with a fixed exit; `rigid` gives a 6-cable rigid
// payload instead of the point mass.
model::System case_study(bool rigid) {
  // The experiment's quadrotors and winches, with per-cable geometry made distinct so that no
  // symmetry hides an index mix-up.
  model::System s = vacts::testing::experiment_system();
  const int n = rigid ? 6 : 3;
  s.quadrotors.assign(static_cast<size_t>(n), s.quadrotors[0]);
  s.cables.assign(static_cast<size_t>(n), model::Cable{});
  for (int j = 0; j < n; ++j) {
    s.quadrotors[static_cast<size_t>(j)].winch.point = Vec3(0.01 * j, -0.005 * j, -0.064);
    model::Cable& c = s.cables[static_cast<size_t>(j)];
    c.quadrotor = j;
    c.attachment = rigid ? j : 0;
    c.azimuth = (rigid ? 60.0 * j : 120.0 * j) * kDeg;
    c.inclination = (rigid ? 40.0 + 5.0 * j : 50.0) * kDeg;
    c.length = 1.0 + 0.1 * j;
    c.mount.offset = Vec3(0.0, 0.0, -0.03);
  }
  s.payload.mass = rigid ? 2.0 : 1.0;
  if (rigid) {
    s.payload.type = model::PayloadType::rigid;
    s.payload.com = Vec3(0.01, -0.02, 0.03);
    s.payload.inertia = Vec3(0.02, 0.03, 0.04);
    s.payload.attachments.clear();
    for (int j = 0; j < n; ++j) {
      s.payload.attachments.push_back(
          Vec3(0.2 * std::cos(j * 1.1), 0.2 * std::sin(j * 1.1), (j % 2 ? 0.05 : -0.05)));
    }
  }
  return s;
}

kinematics::Configuration configuration_of(const model::System& s) {
  kinematics::Configuration c(s.m());
  c.x_p = Vec3(0.1, -0.2, 1.0);
  c.R_p =
      s.payload.type == model::PayloadType::rigid ? expmap(Vec3(0.1, -0.2, 0.3)) : Mat3::Identity();
  for (int i = 0; i < s.m(); ++i) {
    c.phi[i] = s.cables[static_cast<size_t>(i)].azimuth;
    c.theta[i] = s.cables[static_cast<size_t>(i)].inclination;
    c.l[i] = s.cables[static_cast<size_t>(i)].length;
  }
  return c;
}

class Dynamics : public ::testing::TestWithParam<bool> {};

// Forward dynamics, written independently of eq:IDM: with the length accelerations given, the
// unknowns are the payload accelerations, the angle accelerations and the tensions; the equations
// are the payload's Newton-Euler equations and each quadrotor's eq:quadforce with its
// acceleration from the kinematics (B qddot = A xddot_t + b).
TEST_P(Dynamics, InverseModelAgainstForwardDynamics) {
  const bool rigid = GetParam();
  const unsigned seed = vacts::testing::test_seed(7u);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const model::System sys = case_study(rigid);
  const dynamics::Model M = dynamics::make_model(sys);
  const kinematics::Model& k = M.kin;
  dynamics::Data d(M);
  const kinematics::Configuration c = configuration_of(sys);
  kinematics::Quadrotors q(k.n);
  for (int j = 0; j < k.n; ++j) {
    q.R[static_cast<size_t>(j)] = expmap(Vec3(U(rng), U(rng), U(rng)) * 0.2);
    q.omega[static_cast<size_t>(j)] = Vec3(U(rng), U(rng), U(rng));
    q.alpha[static_cast<size_t>(j)] = Vec3(U(rng), U(rng), U(rng));
  }
  VectorXd xdot(k.nt()), xdd(k.nt());
  for (int i = 0; i < k.nt(); ++i) {
    xdot[i] = 0.3 * U(rng);
    xdd[i] = U(rng);
  }
  ASSERT_TRUE(dynamics::inverse_dynamics(M, c, xdot, q, d));
  const VectorXd f = d.Dq * xdd + d.Gq;

  // Unknowns z = [payload acc (np), (phi'', theta'') per cable, t (m)].
  const int np = k.payload_dofs(), m = k.m;
  const int nz = np + 3 * m;
  MatrixXd K = MatrixXd::Zero(np + 3 * k.n, nz);
  VectorXd rhs = VectorXd::Zero(np + 3 * k.n);
  // Payload: M_p acc - W t = -c.
  K.topLeftCorner(np, np) = d.Mp;
  K.block(0, np + 2 * m, np, m) = -d.W;
  rhs.head(np) = -d.c;
  // Quadrotor j (one cable i): m_j (A xddot_t + b)_i + t_i v_i = f_j - d_j.
  for (int i = 0; i < m; ++i) {
    const int j = k.quad_of[static_cast<size_t>(i)];
    const double mj = M.quads[static_cast<size_t>(j)].mass;
    const auto Ai = d.kin.A.middleRows(3 * Eigen::Index{i}, 3);
    K.block(np + 3 * j, 0, 3, np) = mj * Ai.leftCols(np);
    K.block(np + 3 * j, np + 2 * i, 3, 2) = mj * Ai.middleCols(k.cable_col(i), 2);
    K.block(np + 3 * j, np + 2 * m + i, 3, 1) = d.W.block(0, i, 3, 1);
    rhs.segment<3>(np + 3 * j) = f.segment<3>(3 * Eigen::Index{j}) -
                                 d.d.segment<3>(3 * Eigen::Index{j}) -
                                 mj * (d.kin.b.segment<3>(3 * Eigen::Index{i}) +
                                       Ai.col(k.cable_col(i) + 2) * xdd[k.cable_col(i) + 2]);
  }
  const VectorXd z = K.fullPivLu().solve(rhs);
  // Both sides are O(10) numbers through well-conditioned 12x12 / 24x24 solves: 1e-9.
  EXPECT_LT((z.head(np) - xdd.head(np)).norm(), 1e-9);
  for (int i = 0; i < m; ++i) {
    EXPECT_NEAR(z[np + 2 * i], xdd[k.cable_col(i)], 1e-9);
    EXPECT_NEAR(z[np + 2 * i + 1], xdd[k.cable_col(i) + 1], 1e-9);
  }
  VectorXd t;
  dynamics::tensions(d, xdd.head(np), t);
  EXPECT_LT((z.tail(m) - t).norm(), 1e-9);
}

// eq:IDM against second differences of the geometric model (point mass): the quadrotor forces
// are f = M_q qddot + U t + d with qddot from the geometric model along the motion.
TEST(DynamicsPointMass, InverseModelAgainstGeometricSecondDifferences) {
  const model::System sys = case_study(false);
  const dynamics::Model M = dynamics::make_model(sys);
  const kinematics::Model& k = M.kin;
  const kinematics::Configuration c0 = configuration_of(sys);
  VectorXd x0(k.nt()), v(k.nt()), acc(k.nt());
  x0.head<3>() = c0.x_p;
  for (int i = 0; i < k.m; ++i)
    x0.segment<3>(k.cable_col(i)) << c0.phi[i], c0.theta[i], c0.l[i];
  for (int i = 0; i < k.nt(); ++i) {
    v[i] = 0.2 * std::sin(1.0 + i);
    acc[i] = std::cos(2.0 + 3 * i);
  }
  kinematics::Quadrotors q(k.n);  // level, not rotating: x_I terms are constant
  auto quad_positions = [&](double s) {
    const VectorXd xs = x0 + s * v + 0.5 * s * s * acc;
    kinematics::Configuration cs = c0;
    cs.x_p = xs.head<3>();
    for (int i = 0; i < k.m; ++i) {
      cs.phi[i] = xs[k.cable_col(i)];
      cs.theta[i] = xs[k.cable_col(i) + 1];
      cs.l[i] = xs[k.cable_col(i) + 2];
    }
    kinematics::Quadrotors qs = q;
    kinematics::quadrotor_positions(k, cs, qs);
    VectorXd out(3 * k.n);
    for (int j = 0; j < k.n; ++j)
      out.segment<3>(3 * Eigen::Index{j}) = qs.x[static_cast<size_t>(j)];
    return out;
  };
  const double h = 1e-4;
  const VectorXd qdd =
      (quad_positions(h) - 2.0 * quad_positions(0.0) + quad_positions(-h)) / (h * h);
  dynamics::Data d(M);
  ASSERT_TRUE(dynamics::inverse_dynamics(M, c0, v, q, d));
  VectorXd t;
  dynamics::tensions(d, acc.head<3>(), t);
  const VectorXd f_ref = d.Mq * qdd + d.U * t + d.d;
  // Second differences: ~3e-8 m/s^2 error (see kinematics_test), times masses ~1.2 kg.
  EXPECT_LT((d.Dq * acc + d.Gq - f_ref).lpNorm<Eigen::Infinity>(), 1e-6);
  // D_q is the derivative of f with respect to xddot_t (finite differences of the IDM).
  EXPECT_TRUE(vacts::testing::jacobian_matches(
      [&](const VectorXd& a) { return VectorXd(d.Dq * a + d.Gq); }, acc, d.Dq));
}

TEST_P(Dynamics, HoverCarriesTheTotalWeight) {
  const model::System sys = case_study(GetParam());
  const dynamics::Model M = dynamics::make_model(sys);
  dynamics::Data d(M);
  const kinematics::Quadrotors q(M.kin.n);
  ASSERT_TRUE(
      dynamics::inverse_dynamics(M, configuration_of(sys), VectorXd::Zero(M.kin.nt()), q, d));
  Vec3 total = Vec3::Zero();
  double weight = M.m_p * M.g0;
  for (int j = 0; j < M.kin.n; ++j) {
    total += d.Gq.segment<3>(3 * Eigen::Index{j});
    weight += M.quads[static_cast<size_t>(j)].mass * M.g0;
  }
  // Sum of eq:quadforce and the payload's: thrusts carry everything (round-off, 1e-10 N).
  EXPECT_NEAR(total.z(), weight, 1e-10);
  EXPECT_NEAR(total.head<2>().norm(), 0.0, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(PointMassAndRigid, Dynamics, ::testing::Values(false, true));

TEST(DynamicsQuadrotor, RigidBodyAboutJAgainstNewtonEulerAboutCom) {
  const model::System sys = case_study(false);
  const dynamics::Model M = dynamics::make_model(sys);
  const dynamics::QuadrotorModel& q = M.quads[0];
  const Mat3 R = expmap(Vec3(0.3, -0.2, 0.5));
  const Vec3 w(0.4, -1.0, 2.0), F(1.0, -2.0, 13.0), MJ(0.05, 0.02, -0.01);
  Vec3 acc, alpha;
  dynamics::quadrotor_accelerations(q, R, w, F, MJ, acc, alpha);
  // About the COM G: a_G = F/m, I_G alpha + w x I_G w = M_J - r x F; then a_J = a_G - alpha x r
  // - w x (w x r).
  const Vec3 r = R * q.com;
  const Mat3 IG = R * q.inertia * R.transpose() -
                  q.mass * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  const Vec3 alpha_ref = IG.inverse() * (MJ - r.cross(F) - w.cross(IG * w));
  const Vec3 acc_ref = F / q.mass - alpha_ref.cross(r) - w.cross(w.cross(r));
  EXPECT_LT((alpha - alpha_ref).norm(), 1e-10);
  EXPECT_LT((acc - acc_ref).norm(), 1e-10);
}

TEST(DynamicsQuadrotor, AllocationClipsToPropellerSpace) {
  const dynamics::Model M = dynamics::make_model(case_study(false));
  const dynamics::QuadrotorModel& q = M.quads[0];
  Eigen::Vector4d fp, w;
  EXPECT_FALSE(dynamics::allocate(q, 10.0, Vec3(0.1, -0.05, 0.01), fp, w));
  EXPECT_LT((w - Eigen::Vector4d(10.0, 0.1, -0.05, 0.01)).norm(), 1e-12);
  EXPECT_TRUE(dynamics::allocate(q, 17.0, Vec3(0.5, 0.0, 0.0), fp, w));
  EXPECT_LE(fp.maxCoeff(), q.f_max);
  EXPECT_GE(fp.minCoeff(), q.f_min);
  EXPECT_LT((q.alloc * fp - w).norm(), 1e-12);
}

TEST(DynamicsWinch, SpeedTorqueLineAndDrum) {
  dynamics::WinchModel w;
  w.drum_radius = 0.02;
  w.lever = 0.02;
  w.drum_inertia = 5e-3;
  w.torque_max = 0.6;
  w.speed_max = 6.0;
  EXPECT_DOUBLE_EQ(dynamics::available_torque(w, 3.0, 1.0), 0.3);   // half speed: half torque
  EXPECT_DOUBLE_EQ(dynamics::available_torque(w, 3.0, -1.0), 0.6);  // braking: full torque
  EXPECT_DOUBLE_EQ(dynamics::available_torque(w, 7.0, 1.0), 0.0);   // beyond no-load speed
  // Holding 10 N needs -0.2 N m: then the drum does not accelerate.
  EXPECT_DOUBLE_EQ(dynamics::drum_acceleration(w, -0.2, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(dynamics::drum_acceleration(w, 0.0, 10.0), 0.2 / 5e-3);
}

}  // namespace
