// Controller pieces: quintic trajectories, gains, the winch loop's saturation, the attitude
// controller, and the desired thrust at equilibrium.
#include "vacts/control/control.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>

#include "support/case_study.hpp"
#include "support/finite_difference.hpp"
#include "vacts/model/frames.hpp"

namespace {

using namespace vacts;
using Eigen::VectorXd;
using model::Mat3;
using model::Vec3;

TEST(Quintic, EndpointsDerivativesAndPeakSpeed) {
  control::Quintic q{2.0, 4.0, VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 1.4)};
  VectorXd p, v, a;
  q.eval(2.0, p, v, a);
  EXPECT_DOUBLE_EQ(p[0], 1.0);
  q.eval(6.0, p, v, a);
  EXPECT_DOUBLE_EQ(p[0], 1.4);
  EXPECT_EQ(v[0], 0.0);
  EXPECT_EQ(a[0], 0.0);
  q.eval(4.0, p, v, a);  // midpoint: half way, peak speed 15/8 (p1 - p0)/T, zero acceleration
  EXPECT_NEAR(p[0], 1.2, 1e-15);
  EXPECT_NEAR(v[0], 1.875 * 0.4 / 4.0, 1e-15);
  EXPECT_NEAR(a[0], 0.0, 1e-15);
  // Velocity and acceleration against central differences of position and velocity.
  for (double t : {2.3, 3.1, 4.7, 5.9}) {
    VectorXd s(1);
    s[0] = t;
    q.eval(t, p, v, a);
    EXPECT_TRUE(vacts::testing::jacobian_matches(
        [&](const VectorXd& x) {
          VectorXd pp, vv, aa;
          q.eval(x[0], pp, vv, aa);
          return pp;
        },
        s, v));
    EXPECT_TRUE(vacts::testing::jacobian_matches(
        [&](const VectorXd& x) {
          VectorXd pp, vv, aa;
          q.eval(x[0], pp, vv, aa);
          return vv;
        },
        s, a));
  }
}

TEST(Gains, CutoffAndDamping) {
  const control::Gains g = control::Gains::from_cutoff(3.0, 0.7);
  EXPECT_DOUBLE_EQ(g.kp, 9.0);
  EXPECT_DOUBLE_EQ(g.kd, 4.2);
}

TEST(WinchLoop, SaturatesOnTheSpeedTorqueLine) {
  dynamics::WinchModel w;
  w.drum_radius = 0.02;
  w.lever = 0.02;
  w.torque_max = 0.6;
  w.speed_max = 6.0;
  bool sat = false;
  // Tension 10 N: load 0.2/0.6 = 1/3, available speed 0.7 * 6 * 2/3 = 2.8 rad/s = 0.056 m/s.
  const double limit = 0.7 * 0.02 * 6.0 * (1.0 - 0.2 / 0.6);
  EXPECT_NEAR(control::winch_command(w, 0.03, 1.0, 1.0, 2.0, 10.0, 0.7, sat), 0.03, 1e-15);
  EXPECT_FALSE(sat);
  EXPECT_NEAR(control::winch_command(w, 0.03, 1.02, 1.0, 2.0, 10.0, 0.7, sat), limit, 1e-15);
  EXPECT_TRUE(sat);  // 0.03 + 2 * 0.02 = 0.07 > 0.056
  EXPECT_NEAR(control::winch_command(w, -0.1, 1.0, 1.0, 2.0, 10.0, 0.7, sat), -limit, 1e-15);
  EXPECT_TRUE(sat);
  // At or beyond the stall tension (30 N) the winch cannot move.
  EXPECT_EQ(control::winch_command(w, 0.01, 1.0, 1.0, 2.0, 30.0, 0.7, sat), 0.0);
  EXPECT_TRUE(sat);
}

TEST(Attitude, ZeroErrorGivesThrustAndGyroscopicMomentOnly) {
  const Vec3 f(1.0, -2.0, 12.0);
  Mat3 R;
  ASSERT_TRUE(model::attitude_from_thrust(f, 0.3, R));
  const Mat3 I = Vec3(0.02, 0.02, 0.03).asDiagonal();
  double fz = 0.0;
  Vec3 M;
  ASSERT_TRUE(
      control::attitude_control(f, 0.3, R, Vec3::Zero(), I, 20.0, 1.0, Vec3::Zero(), fz, M));
  EXPECT_NEAR(fz, f.norm(), 1e-12);
  EXPECT_LT(M.norm(), 1e-12);
}

// A rigid body driven by the attitude controller (200 Hz zero-order hold, RK4-free fine Euler
// integration of the body dynamics at 0.1 ms) converges to the desired attitude from 40 degrees
// off with a spin.
TEST(Attitude, ConvergesFromAPerturbedAttitude) {
  const Mat3 I = Vec3(0.0123, 0.0123, 0.0224).asDiagonal();
  const Vec3 f(0.5, 0.3, 12.0);
  Mat3 Rd;
  ASSERT_TRUE(model::attitude_from_thrust(f, 0.0, Rd));
  Mat3 R = Rd * Eigen::AngleAxisd(40.0 * std::numbers::pi / 180.0, Vec3(1, 1, 0).normalized())
                    .toRotationMatrix();
  Vec3 w(1.0, -0.5, 0.3);  // body rates (rad/s)
  const double dt = 1e-4;
  Vec3 M = Vec3::Zero();
  for (int k = 0; k < 20000; ++k) {  // 2 s
    if (k % 50 == 0) {
      double fz;
      control::attitude_control(f, 0.0, R, w, I, 25.0, 1.0, Vec3::Zero(), fz, M);
    }
    const Vec3 wd = I.inverse() * (M - w.cross(I * w));
    w += dt * wd;
    R = R * Eigen::AngleAxisd(w.norm() * dt, w.norm() > 0 ? Vec3(w.normalized()) : Vec3::UnitX())
                .toRotationMatrix();
  }
  const Eigen::AngleAxisd err(Rd.transpose() * R);
  // Critically damped at 25 rad/s: after 2 s the error is e^-50-ish of 40 deg, far below the
  // 1e-6 rad asked here (the 5 ms hold costs a little phase, not convergence).
  EXPECT_LT(std::abs(err.angle()), 1e-6);
  EXPECT_LT(w.norm(), 1e-5);
}

TEST(DesiredThrust, EqualsStaticThrustAtRestOnTheReference) {
  // The experiment's system (fixed exit, 0.67 kg), every cable at 0.8 rad.
  const model::System s = vacts::testing::experiment_system(0.8 * 180.0 / std::numbers::pi);
  const dynamics::Model M = dynamics::make_model(s);
  control::ThrustData td(M);
  control::TaskReference ref(M.kin);
  kinematics::Configuration cfg(3);
  for (int i = 0; i < 3; ++i) {
    cfg.phi[i] = ref.pose.phi[i] = s.cables[i].azimuth;
    cfg.theta[i] = ref.pose.theta[i] = s.cables[i].inclination;
    cfg.l[i] = ref.pose.l[i] = 1.0;
  }
  const kinematics::Quadrotors q(3);
  ASSERT_TRUE(control::desired_thrust(M, cfg, VectorXd::Zero(M.kin.nt()), q, ref,
                                      control::Gains::from_cutoff(2.0, 1.0), td));
  // Static balance by hand: tensions t solve sum t_i u_i = m_p g0 e3; f_j = t_j u_j + m_j g0 e3.
  Eigen::Matrix3d W;
  for (int i = 0; i < 3; ++i)
    W.col(i) = model::cable_unit(cfg.phi[i], cfg.theta[i]);
  const Vec3 t = W.inverse() * Vec3(0, 0, 0.67 * 9.81);
  for (int j = 0; j < 3; ++j) {
    const Vec3 fj = t[j] * W.col(j) + Vec3(0, 0, 1.2 * 9.81);
    EXPECT_LT((td.f.segment<3>(3 * Eigen::Index{j}) - fj).norm(), 1e-10);
    EXPECT_NEAR(td.t[j], t[j], 1e-10);
  }
}

}  // namespace
