// Closed-loop simulation: integrator order (energy of the free plant, state convergence), hover
// equilibrium, winch saturation, convergence from a perturbed start, the `simulate:` section.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "support/case_study.hpp"
#include "support/finite_difference.hpp"
#include "vacts/sim/simulation.hpp"
#include "vacts/study/study.hpp"

namespace {

using namespace vacts;
using Eigen::VectorXd;
using model::Vec3;

// The paper's experiment (studies/paper/experiment.yaml) built in code.
using vacts::testing::experiment_system;

// The free plant: no propellers, no servo torque, no cable damping, so the total energy is
// conserved. Soft cables (50 N/m) pre-stretched by 20 cm keep every cable taut over the 48 ms
// horizon (the unilateral kink would otherwise cost the integrator its order), and random
// velocities and spins excite every degree of freedom.
sim::Simulation free_plant(sim::Integrator integrator, double step, unsigned seed) {
  sim::Options o;
  o.integrator = integrator;
  o.step = step;
  o.cable_stiffness = 50.0;
  o.cable_damping = 0.0;
  o.servo_gain = 0.0;
  o.servo_integral = 0.0;
  sim::Simulation s(experiment_system(), o);
  for (auto& f : s.propellers())
    f.setZero();
  VectorXd& x = s.mutable_state();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  x.segment<3>(3) = 0.1 * Vec3(U(rng), U(rng), U(rng));
  for (int j = 0; j < 3; ++j) {
    const int o6 = 6 + 13 * j;
    x.segment<3>(o6 + 3) = 0.1 * Vec3(U(rng), U(rng), U(rng));
    x.segment<3>(o6 + 10) = 0.5 * Vec3(U(rng), U(rng), U(rng));
  }
  for (int i = 0; i < 3; ++i) {
    x[6 + 39 + 3 * i] -= 0.2;
    x[6 + 39 + 3 * i + 1] = 0.5 * U(rng);
  }
  return s;
}

VectorXd run_free(sim::Integrator integrator, double step, unsigned seed, double T, double* drift) {
  sim::Simulation s = free_plant(integrator, step, seed);
  const double e0 = s.energy(s.state());
  VectorXd tension(3);
  const long n = std::lround(T / step);
  double worst = 0.0;  // largest energy error over the run: robust to sign changes at one instant
  for (long k = 0; k < n; ++k) {
    s.step_plant(&tension);
    EXPECT_GT(tension.minCoeff(), 0.0) << "a cable went slack: the test would lose its order";
    worst = std::max(worst, std::abs(s.energy(s.state()) - e0));
  }
  if (drift) *drift = worst;
  return s.state();
}

TEST(Integrator, Rk4ConservesEnergyToFourthOrder) {
  const unsigned seed = vacts::testing::test_seed(99u);
  std::printf("seed %u\n", seed);
  double d1 = 0, d2 = 0;
  run_free(sim::Integrator::rk4, 2e-3, seed, 0.048, &d1);
  run_free(sim::Integrator::rk4, 1e-3, seed, 0.048, &d2);
  std::printf("RK4 energy drift: h=2ms %.3e J, h=1ms %.3e J, ratio %.2f\n", d1, d2, d1 / d2);
  // Halving h divides an O(h^4) error by 16; the quaternion renormalisation and round-off blur it
  // a little, hence [10, 24].
  EXPECT_GT(d1 / d2, 10.0);
  EXPECT_LT(d1 / d2, 24.0);
  EXPECT_LT(d2, 1e-6);
}

TEST(Integrator, StateErrorOrder) {
  const unsigned seed = vacts::testing::test_seed(98u);
  std::printf("seed %u\n", seed);
  for (auto [integ, order] :
       {std::pair{sim::Integrator::rk4, 4.0}, std::pair{sim::Integrator::euler, 1.0}}) {
    const double T = 0.048, h = integ == sim::Integrator::rk4 ? 4e-3 : 1e-3;
    const VectorXd ref = run_free(integ, h / 16.0, seed, T, nullptr);
    const double e1 = (run_free(integ, h, seed, T, nullptr) - ref).norm();
    const double e2 = (run_free(integ, h / 2.0, seed, T, nullptr) - ref).norm();
    const double p = std::log2(e1 / e2);
    std::printf("observed order %.2f (expected %.0f)\n", p, order);
    // The reference has its own (much smaller) error; the observed order is within 0.4 of the
    // theoretical one for both schemes.
    EXPECT_NEAR(p, order, 0.4);
  }
}

TEST(Simulation, HoverEquilibriumHolds) {
  sim::Options o;
  o.duration = 2.0;
  o.moment_feedforward = true;  // with it, the start is an exact equilibrium of plant + controller
  sim::Simulation s(experiment_system(), o);
  const sim::Summary S = s.run({});
  ASSERT_FALSE(S.diverged);
  // Round-off of the equilibrium only (the static tensions, attitudes and propeller forces are
  // computed to ~1e-15 relative): 1e-9 m over 2 s.
  EXPECT_LT(S.payload_error_max.maxCoeff(), 1e-9);
  EXPECT_LT(S.length_error_max.maxCoeff(), 1e-9);
  EXPECT_EQ(S.winch_saturation_time.sum(), 0.0);
  EXPECT_NEAR(S.tension_min.minCoeff(), S.tension_max.minCoeff(), 1e-6);
}

TEST(Simulation, ConvergesFromAPerturbedStart) {
  sim::Options o;
  o.duration = 8.0;
  o.moment_feedforward = true;
  o.output_every = 1;
  sim::Simulation s(experiment_system(), o);
  // Shift the whole system by 6 cm and give the payload a push: the controller sees the error.
  VectorXd& x = s.mutable_state();
  const Vec3 shift(0.04, -0.03, 0.03);
  x.head<3>() += shift;
  x.segment<3>(3) = Vec3(0.1, 0.0, -0.05);
  for (int j = 0; j < 3; ++j)
    x.segment<3>(6 + 13 * j) += shift;
  double first = -1.0, last = -1.0;
  s.run([&](const sim::Row& r) {
    const double e = (r.x_p - r.x_p_desired).norm();
    if (first < 0) first = e;
    last = e;
  });
  std::printf("payload error %.4f m -> %.2e m after 8 s\n", first, last);
  EXPECT_GT(first, 0.05);
  // Closed loop at 2 rad/s, critically damped: (1 + w t) e^{-w t} = 3e-6 at 8 s; the plant's
  // attitude lag and cable stretch leave a residual well below 1 mm.
  EXPECT_LT(last, 1e-3);
}

TEST(Simulation, WinchSaturatesOnlyWhenAskedTooMuch) {
  // Speed limit at ~4 N tension: 0.7 * 0.02 * 6.5 * (1 - 0.02*4/0.5886) ~ 0.079 m/s. A quintic
  // over 0.4 m peaks at 1.875 * 0.4 / T: 0.075 m/s for T = 10 s (just inside), 0.25 m/s for 3 s.
  for (double T : {10.0, 3.0}) {
    sim::Options o;
    o.waypoints = {sim::Waypoint{1.0}, sim::Waypoint{1.0 + T}};
    o.waypoints[1].lengths = VectorXd::Constant(3, 1.4);
    o.moment_feedforward = true;
    sim::Simulation s(experiment_system(), o);
    double vmax = 0.0;
    const sim::Summary S = s.run([&](const sim::Row& r) {
      vmax = std::max(vmax, 0.02 * r.winch_speed.cwiseAbs().maxCoeff());
    });
    ASSERT_FALSE(S.diverged);
    std::printf("T=%g s: saturated %.2f s, peak cable speed %.4f m/s\n", T,
                S.winch_saturation_time.maxCoeff(), vmax);
    if (T > 5.0) {
      EXPECT_EQ(S.winch_saturation_time.maxCoeff(), 0.0);
    } else {
      EXPECT_GT(S.winch_saturation_time.minCoeff(), 0.5);
      // The drum never exceeds the unloaded safety limit 0.7 * r_d * omega_max = 0.091 m/s (the
      // servo may overshoot its command by its own dynamics: 5 % margin).
      EXPECT_LT(vmax, 0.7 * 0.02 * 6.5 * 1.05);
    }
  }
}

TEST(SimulateSection, ExperimentStudyParses) {
  const study::Study st =
      study::load(std::string(VACTS_SOURCE_DIR) + "/studies/paper/experiment.yaml");
  const sim::Options o = study::simulate_spec(st);
  EXPECT_EQ(o.waypoints.size(), 6u);
  EXPECT_DOUBLE_EQ(o.main_rate, 50.0);
  EXPECT_DOUBLE_EQ(o.attitude_rate, 200.0);
  EXPECT_DOUBLE_EQ(o.speed_fraction, 0.7);
  ASSERT_TRUE(o.waypoints[2].lengths.has_value());
  EXPECT_DOUBLE_EQ((*o.waypoints[2].lengths)[1], 1.4);
}

TEST(SimulateSection, BadInputNamesFileLineColumnAndPath) {
  const std::string text =
      "vacts: 1\nname: x\nsystem:\n  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, "
      "k_m: 5.4e-8, thrust_max: 4.5}\n  payload: {mass: 0.67}\n  cables:\n"
      "    - {quadrotor: 0, azimuth: 0, inclination: 45}\nsimulate:\n  rates: {main: 33}\n";
  try {
    const study::Study st = study::load_text(text, "bad.yaml");
    (void)study::simulate_spec(st);
    FAIL() << "accepted a main rate that does not divide 1 kHz";
  } catch (const study::Error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("bad.yaml:9:"), std::string::npos) << w;
    EXPECT_NE(w.find("simulate.rates.main"), std::string::npos) << w;
  }
  const std::string text2 =
      text.substr(0, text.find("  rates")) + "  waypoints:\n    - {time: 2, lengths: [1.0, 1.2]}\n";
  try {
    const study::Study st = study::load_text(text2, "bad.yaml");
    (void)study::simulate_spec(st);
    FAIL() << "accepted 2 lengths for 1 cable";
  } catch (const study::Error& e) {
    EXPECT_NE(std::string(e.what()).find("simulate.waypoints[0].lengths"), std::string::npos)
        << e.what();
  }
}

}  // namespace
