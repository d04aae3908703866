// Closed-loop simulation of rigid payloads (docs/model.md §13): energy of the free plant over
// 10 s, the attitude reference against finite differences, hover equilibrium, tracking of a
// take-off and a yaw turn on two different six-quadrotor platforms, and the waypoint `attitude`
// of the `simulate:` section.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>

#include "support/finite_difference.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/sim/reference.hpp"
#include "vacts/sim/simulation.hpp"
#include "vacts/study/study.hpp"

namespace {

using namespace vacts;
using Eigen::VectorXd;
using model::Mat3;
using model::Vec3;

constexpr double kDeg = std::numbers::pi / 180.0;

study::Study platform_study() {
  return study::load(std::string(VACTS_SOURCE_DIR) + "/studies/paper/rigid_platform.yaml");
}

// A second platform: 1.2 kg, 0.2 m in radius, its COM 5 cm below P (the plant's COM coupling is
// exercised), an ACTS (cables at the quadrotors' J, no winches), cables at 35 deg and +/- 20 deg.
model::System second_platform() {
  model::System s = platform_study().system;
  s.has_winch = false;
  s.payload.mass = 1.2;
  s.payload.com = Vec3(0.0, 0.0, -0.05);
  s.payload.inertia = Vec3(0.012, 0.012, 0.024);
  for (int k = 0; k < 6; ++k) {
    const double a = 60.0 * k * kDeg;
    s.payload.attachments[static_cast<size_t>(k)] = 0.2 * Vec3(std::cos(a), std::sin(a), 0.0);
    model::Cable& c = s.cables[static_cast<size_t>(k)];
    c.azimuth = a + (k % 2 == 0 ? 20.0 : -20.0) * kDeg;
    c.inclination = 35.0 * kDeg;
    c.length = 0.9;
  }
  return s;
}

// Internal energy: total energy minus that of the centre of mass (kinetic and gravitational).
// In free fall the centre of mass falls on a parabola, which RK4 integrates exactly, so the total
// energy's drift is the internal energy's; the internal energy sets the scale of "relative"
// (the total depends on the datum of heights).
double cm_energy(const sim::Simulation& s, const VectorXd& x) {
  const dynamics::Model& dm = s.model();
  auto rot = [&](int o) {
    return Eigen::Quaterniond(x[o], x[o + 1], x[o + 2], x[o + 3]).normalized().toRotationMatrix();
  };
  const Mat3 Rp = rot(6);
  const Vec3 rp = Rp * dm.x_C;
  double M = dm.m_p;
  Vec3 p = dm.m_p * (x.head<3>() + rp);
  Vec3 v = dm.m_p * (x.segment<3>(3) + Vec3(x.segment<3>(10)).cross(rp));
  for (int j = 0; j < dm.kin.n; ++j) {
    const int o = s.quad_offset(j);
    const dynamics::QuadrotorModel& q = dm.quads[static_cast<size_t>(j)];
    const Vec3 r = rot(o + 6) * q.com;
    M += q.mass;
    p += q.mass * (x.segment<3>(o) + r);
    v += q.mass * (x.segment<3>(o + 3) + Vec3(x.segment<3>(o + 10)).cross(r));
  }
  return 0.5 * v.squaredNorm() / M + dm.g0 * p.z();
}

// The free (no damping, no control) platform in free fall, spinning (see the energy test).
// No damping and no control: propellers at zero, the platform in free fall. Conservative and
// smooth only while every cable stays taut (a slack cable is a kink in the force, where RK4
// loses its order), so the fleet is set spinning at 3 rad/s about the vertical through P with
// horizontal radial cables: in the falling frame a relative equilibrium whose centrifugal load
// (~14 N per cable) keeps the cables taut, perturbed by small random velocities and spins that
// excite every degree of freedom (the cable force below the quadrotors' COM makes them nutate).
// The ACTS twin: a winch drum left free (no servo) would pay the cable out under load.
sim::Simulation spinning_platform(unsigned seed, sim::Integrator integrator, double step) {
  const study::Study st = platform_study();
  model::System sys = st.system;
  sys.has_winch = false;
  // (the hover start is built from the study's cables; the spinning state then replaces it)
  sim::Options o = study::simulate_spec(st);
  o.integrator = integrator;
  o.step = step;
  o.cable_damping = 0.0;
  o.servo_gain = 0.0;
  o.servo_integral = 0.0;
  sim::Simulation s(sys, o);
  for (auto& f : s.propellers())
    f.setZero();
  const dynamics::Model& dm = s.model();
  VectorXd& x = s.mutable_state();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double spin = 3.0, L = 1.0;
  const Vec3 W(0.0, 0.0, spin), xp = x.head<3>();
  x.segment<4>(6) << 1.0, 0.0, 0.0, 0.0;
  x.segment<3>(3) = 0.01 * Vec3(U(rng), U(rng), U(rng));
  x.segment<3>(10) = W + 0.02 * Vec3(U(rng), U(rng), U(rng));
  for (int i = 0; i < 6; ++i) {
    const Vec3 b = sys.payload.attachments[static_cast<size_t>(i)];
    const Vec3 er = b.normalized();
    const int q = s.quad_offset(i);
    x.segment<3>(q) = xp + b + L * er - dm.kin.x_I[static_cast<size_t>(i)];
    x.segment<4>(q + 6) << 1.0, 0.0, 0.0, 0.0;
    x.segment<3>(q + 3) = W.cross(Vec3(x.segment<3>(q)) - xp) + 0.01 * Vec3(U(rng), U(rng), U(rng));
    x.segment<3>(q + 10) = W + 0.02 * Vec3(U(rng), U(rng), U(rng));
    // Stretch for the centripetal force of the quadrotor's COM.
    const dynamics::QuadrotorModel& qm = dm.quads[static_cast<size_t>(i)];
    const Vec3 g = Vec3(x.segment<3>(q)) + qm.com - xp;
    const double T = qm.mass * spin * spin * std::hypot(g.x(), g.y());
    x[s.winch_offset(i)] = L - T / o.cable_stiffness;
  }
  return s;
}

TEST(RigidPlant, FreeFallConservesEnergyOver10s) {
  const unsigned seed = vacts::testing::test_seed(1415u);
  std::printf("seed %u\n", seed);
  sim::Simulation s = spinning_platform(seed, sim::Integrator::rk4, 1e-3);
  const VectorXd x = s.state();
  const double e0 = s.energy(x), scale = e0 - cm_energy(s, x);
  double worst = 0.0, worst_internal = 0.0;
  double t_lo = 1e300;
  VectorXd tension(6);
  for (int k = 0; k < 10000; ++k) {
    s.step_plant(&tension);
    t_lo = std::min(t_lo, tension.minCoeff());
    const double e = s.energy(s.state());
    worst = std::max(worst, std::abs(e - e0));
    worst_internal = std::max(worst_internal, std::abs(e - cm_energy(s, s.state()) - scale));
  }
  std::printf(
      "internal energy %.4f J; drift over 10 s: total %.3e J (%.2e relative), internal "
      "%.3e J; lowest tension %.2f N; fell %.1f m\n",
      scale, worst, worst / scale, worst_internal, t_lo, -s.state()[2]);
  ASSERT_GT(t_lo, 0.0) << "a cable went slack: the set-up would not be smooth";
  EXPECT_LT(worst / scale, 1e-6);
  EXPECT_LT(worst_internal / scale, 1e-6);
}

TEST(RigidPlant, ImplicitMidpointIsSecondOrderAndKeepsEnergy) {
  const unsigned seed = vacts::testing::test_seed(1416u);
  std::printf("seed %u\n", seed);
  auto run = [&](sim::Integrator integ, double h, double T) {
    sim::Simulation s = spinning_platform(seed, integ, h);
    const double e0 = s.energy(s.state());
    for (long k = 0; k < std::lround(T / h); ++k)
      s.step_plant(nullptr);
    std::printf(
        "  h = %.2e s: energy drift %.2e J, %ld Jacobians, %ld Newton iterations, %ld "
        "unconverged\n",
        h, std::abs(s.energy(s.state()) - e0), s.implicit_stats().jacobians,
        s.implicit_stats().newton_iterations, s.implicit_stats().unconverged);
    EXPECT_EQ(s.implicit_stats().unconverged, 0);
    return VectorXd(s.state());
  };
  const double T = 0.04, h = 2e-3;
  const VectorXd ref = run(sim::Integrator::rk4, h / 16.0, T);  // O(h^4): far below the others
  const double e1 = (run(sim::Integrator::implicit_midpoint, h, T) - ref).norm();
  const double e2 = (run(sim::Integrator::implicit_midpoint, h / 2.0, T) - ref).norm();
  const double p = std::log2(e1 / e2);
  std::printf("implicit midpoint: observed order %.2f (expected 2)\n", p);
  EXPECT_NEAR(p, 2.0, 0.3);
}

// The closed loop integrated by two methods: implicit midpoint at 2.5 ms (parsed from the study
// text) against RK4 at 1 ms, the six-quadrotor platform taking off by 0.3 m in 2 s. Both are
// within 1e-7 m of each other at the end (the benchmark's errors against a fine RK4 are ~6e-8 m
// and ~5e-10 m on the twelve-quadrotor fleet).
TEST(RigidSimulation, ImplicitMidpointClosedLoopMatchesRk4) {
  std::string text;
  {
    std::ifstream f(std::string(VACTS_SOURCE_DIR) + "/studies/paper/rigid_platform.yaml");
    text.assign(std::istreambuf_iterator<char>(f), {});
  }
  text.replace(text.find("integrator: rk4"), 15, "integrator: implicit_midpoint");
  text.replace(text.find("step: 0.001"), 11, "step: 0.0025");
  const study::Study st = study::load_text(text, "implicit.yaml");
  sim::Options implicit = study::simulate_spec(st);
  ASSERT_EQ(implicit.integrator, sim::Integrator::implicit_midpoint);
  implicit.waypoints.assign(1, sim::Waypoint{2.0});
  implicit.waypoints[0].payload = Vec3(0.0, 0.0, 0.3);
  sim::Options rk4 = implicit;
  rk4.integrator = sim::Integrator::rk4;
  rk4.step = 1e-3;
  sim::Simulation a(st.system, implicit), b(st.system, rk4);
  const sim::Summary Sa = a.run({}), Sb = b.run({});
  ASSERT_FALSE(Sa.diverged || Sb.diverged);
  const double d = (a.state().head<3>() - b.state().head<3>()).norm();
  std::printf(
      "implicit midpoint (2.5 ms) vs RK4 (1 ms): %.2e m apart; %ld Jacobians, %.2f Newton "
      "iterations per step\n",
      d, a.implicit_stats().jacobians,
      static_cast<double>(a.implicit_stats().newton_iterations) / Sa.steps);
  EXPECT_LT(d, 1e-7);
  EXPECT_EQ(a.implicit_stats().unconverged, 0);
}

TEST(RigidReference, AttitudeRatesMatchFiniteDifferences) {
  // omega from skew(omega) = Rdot R^T, alpha from the derivative of omega, both by central
  // differences of R_z R_y R_x along a smooth angle path.
  auto angles = [](double t) {
    return Vec3(0.3 * std::sin(t), -0.2 * std::cos(1.3 * t), 0.5 * t * t);
  };
  auto rates = [](double t) { return Vec3(0.3 * std::cos(t), 0.26 * std::sin(1.3 * t), 1.0 * t); };
  auto accs = [](double t) { return Vec3(-0.3 * std::sin(t), 0.338 * std::cos(1.3 * t), 1.0); };
  const double h = 1e-5;
  for (double t : {0.2, 0.9, 1.7}) {
    Vec3 w, a, wp, ap, wm, am;
    sim::attitude_rates(angles(t), rates(t), accs(t), w, a);
    sim::attitude_rates(angles(t + h), rates(t + h), accs(t + h), wp, ap);
    sim::attitude_rates(angles(t - h), rates(t - h), accs(t - h), wm, am);
    const Mat3 Rd =
        (sim::attitude_matrix(angles(t + h)) - sim::attitude_matrix(angles(t - h))) / (2.0 * h);
    const Mat3 S = Rd * sim::attitude_matrix(angles(t)).transpose();
    // Central differences: O(h^2) ~ 1e-10 truncation, round-off eps/h ~ 1e-11.
    EXPECT_LT((Vec3(S(2, 1), S(0, 2), S(1, 0)) - w).norm(), 1e-8) << t;
    EXPECT_LT(((wp - wm) / (2.0 * h) - a).norm(), 1e-8) << t;
  }
}

TEST(RigidSimulation, HoverEquilibriumHolds) {
  const study::Study st = platform_study();
  sim::Options o = study::simulate_spec(st);
  o.waypoints.clear();
  o.duration = 2.0;
  sim::Simulation s(st.system, o);
  const sim::Summary S = s.run({});
  ASSERT_FALSE(S.diverged);
  // Round-off of the equilibrium only (tensions by the QP, attitudes and propeller forces to
  // ~1e-15 relative): 1e-9 m and 1e-9 rad over 2 s.
  EXPECT_LT(S.payload_error_max.maxCoeff(), 1e-9);
  EXPECT_LT(S.attitude_error_max.maxCoeff(), 1e-9);
  EXPECT_EQ(S.tension_infeasible_time, 0.0);
}

// Take-off by 1 m in 5 s, hover, a 15 deg yaw turn in 4 s, hover; mean errors (the issue's
// acceptance: < 5 cm, < 2 deg) and the worst ones.
void take_off_and_turn(const model::System& sys, const sim::Options& base, const char* name) {
  sim::Options o = base;
  o.waypoints.clear();
  o.waypoints.resize(4);
  o.waypoints[0].time = 5.0;
  o.waypoints[0].payload = Vec3(0.0, 0.0, 1.0);
  o.waypoints[1].time = 7.0;
  o.waypoints[2].time = 11.0;
  o.waypoints[2].attitude = Vec3(0.0, 0.0, 15.0 * kDeg);
  o.waypoints[3].time = 13.0;
  o.duration = 0.0;
  sim::Simulation s(sys, o);
  double yaw_end = 0.0;
  const sim::Summary S = s.run([&](const sim::Row& r) {
    const Eigen::Quaterniond q(r.q_p[0], r.q_p[1], r.q_p[2], r.q_p[3]);
    const Mat3 R = q.toRotationMatrix();
    yaw_end = std::atan2(R(1, 0), R(0, 0));
  });
  ASSERT_FALSE(S.diverged) << name;
  const double pos = S.payload_error_mean.cwiseAbs().maxCoeff();
  const double att = S.attitude_error_mean.cwiseAbs().maxCoeff() / kDeg;
  std::printf(
      "%s: mean |error| %.2e m, %.2e deg; max %.2e m, %.2e deg; final yaw %.4f deg; "
      "tension min %.2f N; propeller saturation %.2f s\n",
      name, pos, att, S.payload_error_max.maxCoeff(), S.attitude_error_max.maxCoeff() / kDeg,
      yaw_end / kDeg, S.tension_min.minCoeff(), S.propeller_saturation_time);
  EXPECT_LT(pos, 0.05);
  EXPECT_LT(att, 2.0);
  // The turn was made: the yaw reached 15 deg (within 0.1 deg after 2 s of hover).
  EXPECT_NEAR(yaw_end / kDeg, 15.0, 0.1);
  EXPECT_GE(S.tension_min.minCoeff(), 0.9 * o.tension_min);
  EXPECT_EQ(S.tension_infeasible_time, 0.0);
}

TEST(RigidSimulation, SixQuadrotorPlatformTakesOffAndTurns) {
  const study::Study st = platform_study();
  take_off_and_turn(st.system, study::simulate_spec(st), "2 kg VACTS platform");
}

TEST(RigidSimulation, SecondPlatformTakesOffAndTurns) {
  const study::Study st = platform_study();
  take_off_and_turn(second_platform(), study::simulate_spec(st),
                    "1.2 kg ACTS platform, COM offset");
}

// Eight quadrotors on a platform whose COM is 1 cm off centre: redundant cables (W is 6 x 8), so
// the distribution has a null space. The min-norm tensions at hover range from 2.40 to 4.00 N;
// the largest smallest tension any distribution reaches is 2.64 N (an LP, scipy's linprog,
// offline), so a 2.5 N floor is feasible and active. With the floor a take-off keeps every cable
// above it; without, the same run goes below it. (Outward cables of one inclination cannot hold
// a COM far off centre: at 12 cm no t >= 0 exists, which the start check reports.)
TEST(RigidSimulation, RedundantCablesStayAboveTheFloor) {
  const study::Study st = platform_study();
  model::System s = st.system;
  s.payload.com = Vec3(0.01, 0.0, 0.0);
  model::QuadrotorSlot slot = s.quadrotors[0];
  s.quadrotors.assign(8, slot);
  s.payload.attachments.clear();
  s.cables.resize(8, s.cables[0]);
  for (int k = 0; k < 8; ++k) {
    const double a = 45.0 * k * kDeg;
    s.payload.attachments.push_back(0.3 * Vec3(std::cos(a), std::sin(a), 0.0));
    model::Cable& c = s.cables[static_cast<size_t>(k)];
    c.quadrotor = k;
    c.attachment = k;
    c.azimuth = a + (k % 2 == 0 ? 15.0 : -15.0) * kDeg;
  }
  double lowest[2] = {0.0, 0.0};
  for (int with_floor = 0; with_floor < 2; ++with_floor) {
    sim::Options o = study::simulate_spec(st);
    o.tension_min = with_floor ? 2.5 : 0.0;
    o.waypoints.resize(2);
    o.waypoints[0] = sim::Waypoint{5.0};
    o.waypoints[0].payload = Vec3(0.0, 0.0, 1.0);
    o.waypoints[1] = sim::Waypoint{7.0};
    sim::Simulation sim(s, o);
    const sim::Summary S = sim.run({});
    ASSERT_FALSE(S.diverged);
    EXPECT_EQ(S.tension_infeasible_time, 0.0);
    EXPECT_LT(S.payload_error_mean.cwiseAbs().maxCoeff(), 0.05);
    EXPECT_LT(S.attitude_error_mean.cwiseAbs().maxCoeff(), 2.0 * kDeg);
    lowest[with_floor] = S.tension_min.minCoeff();
    std::printf(
        "floor %.1f N: lowest cable tension %.3f N, worst position error %.2e m, "
        "%d NNLS changes at most\n",
        o.tension_min, lowest[with_floor], S.payload_error_max.maxCoeff(),
        S.tension_iterations_max);
  }
  EXPECT_LT(lowest[0], 2.45);
  // The plant's tensions follow the distributed ones up to the cables' dynamics (~1 %).
  EXPECT_GT(lowest[1], 0.98 * 2.5);
}

// s_j = 2: three quadrotors with winches, two cables each, on a 1.5 kg platform (each pair of
// cables leaves the quadrotor's guide hole, so the loop closes whatever the quadrotor's
// attitude). The cable parameters come from the library's inverse geometric model (eq:GM) with
// the guide holes placed at radius 0.9 m, 0.8 m above the platform, between their two
// attachments; the propellers are rated 6 N (two winches weigh 0.3 kg).
TEST(RigidSimulation, TwoCablesPerQuadrotorTakeOffAndTurn) {
  const study::Study st = platform_study();
  model::System s = st.system;
  s.payload.mass = 1.5;
  model::QuadrotorSlot slot = s.quadrotors[0];
  slot.body.thrust_max = 6.0;
  s.quadrotors.assign(3, slot);
  for (int i = 0; i < 6; ++i)
    s.cables[static_cast<size_t>(i)].quadrotor = i / 2;
  const kinematics::Model km = kinematics::make_model(s);
  kinematics::Quadrotors q(3);
  for (int j = 0; j < 3; ++j) {
    const double a = (120.0 * j + 30.0) * kDeg;
    q.x[static_cast<size_t>(j)] =
        Vec3(0.9 * std::cos(a), 0.9 * std::sin(a), 0.8) - km.x_I[2 * static_cast<size_t>(j)];
  }
  kinematics::Configuration cfg(6);
  ASSERT_TRUE(kinematics::cable_parameters(km, q, cfg));
  for (int i = 0; i < 6; ++i) {
    s.cables[static_cast<size_t>(i)].azimuth = cfg.phi[i];
    s.cables[static_cast<size_t>(i)].inclination = cfg.theta[i];
    s.cables[static_cast<size_t>(i)].length = cfg.l[i];
  }
  sim::Options o = study::simulate_spec(st);
  o.waypoints.clear();
  o.duration = 1.0;
  {
    sim::Simulation hover(s, o);
    const sim::Summary S = hover.run({});
    ASSERT_FALSE(S.diverged);
    EXPECT_LT(S.payload_error_max.maxCoeff(), 1e-9);
    EXPECT_LT(S.attitude_error_max.maxCoeff(), 1e-9);
  }
  take_off_and_turn(s, o, "s_j = 2: 3 quadrotors, 6 cables, 1.5 kg");
}

TEST(RigidSimulation, RejectsAPayloadTheCablesCannotHold) {
  // Radial cables give no yaw moment: W has rank 5.
  model::System s = platform_study().system;
  for (int k = 0; k < 6; ++k)
    s.cables[static_cast<size_t>(k)].azimuth = 60.0 * k * kDeg;
  EXPECT_THROW(sim::Simulation(s, sim::Options{}), std::invalid_argument);
}

TEST(SimulateSection, AttitudeWaypoints) {
  const study::Study st = platform_study();
  const sim::Options o = study::simulate_spec(st);
  ASSERT_EQ(o.waypoints.size(), 6u);
  ASSERT_TRUE(o.waypoints[2].attitude.has_value());
  EXPECT_NEAR((*o.waypoints[2].attitude)[2], 15.0 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(o.tension_min, 1.0);
  std::string text;
  {
    std::ifstream f(std::string(VACTS_SOURCE_DIR) + "/studies/paper/rigid_platform.yaml");
    text.assign(std::istreambuf_iterator<char>(f), {});
  }
  auto expect_error = [&](const std::string& from, const std::string& to, const char* path) {
    std::string t = text;
    const size_t at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      (void)study::simulate_spec(study::load_text(t, "bad.yaml"));
      ADD_FAILURE() << "accepted " << to;
    } catch (const study::Error& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find("bad.yaml:"), std::string::npos) << w;
      EXPECT_NE(w.find(path), std::string::npos) << w;
    }
  };
  expect_error("attitude: [0, 0, 15]", "attitude: [0, 15]", "simulate.waypoints[2].attitude");
  expect_error("attitude: [0, 0, 15]", "attitude: [0, 95, 15]", "simulate.waypoints[2].attitude");
  expect_error("attitude: [0, 0, 15]", "attitude: [0, .nan, 15]", "simulate.waypoints[2].attitude");
  expect_error("tension_min: 1.0", "tension_min: -1", "simulate.control.tension_min");
}

}  // namespace
