// Simulated seconds per wall second of the paper's experiment (studies/paper/experiment.yaml)
// and of the six-quadrotor rigid platform (studies/paper/rigid_platform.yaml): the full closed
// loop (RK4 at 1 kHz, controller at 50 Hz, attitude loop at 200 Hz), and the per-call cost of the
// plant derivative, of one main-loop control update and of the tension distribution QP.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>

#include "vacts/sim/simulation.hpp"
#include "vacts/study/study.hpp"

namespace {

const vacts::study::Study& experiment() {
  static const vacts::study::Study st =
      vacts::study::load(std::string(VACTS_SOURCE_DIR) + "/studies/paper/experiment.yaml");
  return st;
}

const vacts::study::Study& platform() {
  static const vacts::study::Study st =
      vacts::study::load(std::string(VACTS_SOURCE_DIR) + "/studies/paper/rigid_platform.yaml");
  return st;
}

void closed_loop(benchmark::State& state, const vacts::study::Study& st) {
  vacts::sim::Options o = vacts::study::simulate_spec(st);
  double simulated = 0.0;
  for (auto _ : state) {
    vacts::sim::Simulation s(st.system, o);
    const vacts::sim::Summary S = s.run({});
    simulated += S.simulated_time;
    benchmark::DoNotOptimize(S.payload_error_mean);
  }
  // Rate counter: simulated seconds per wall second.
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
void BM_ExperimentClosedLoop(benchmark::State& state) {
  closed_loop(state, experiment());
}
BENCHMARK(BM_ExperimentClosedLoop)->Unit(benchmark::kMillisecond)->UseRealTime();

// 28 s: take-off, hover, 15 deg yaw turn, resize at a fixed pose.
void BM_RigidPlatformClosedLoop(benchmark::State& state) {
  closed_loop(state, platform());
}
BENCHMARK(BM_RigidPlatformClosedLoop)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RigidPlantDerivative(benchmark::State& state) {
  const auto& st = platform();
  vacts::sim::Simulation s(st.system, vacts::study::simulate_spec(st));
  Eigen::VectorXd dx(s.state().size()), t(st.system.m());
  for (auto _ : state) {
    s.derivative(s.state(), dx, &t);
    benchmark::DoNotOptimize(dx.data());
  }
}
BENCHMARK(BM_RigidPlantDerivative);

// The QP on a redundant map: 6 x 12, random, seeded, with a floor that is active.
void BM_TensionDistribution(benchmark::State& state) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Eigen::MatrixXd W = Eigen::MatrixXd::NullaryExpr(6, 12, [&] { return U(rng); });
  const Eigen::VectorXd w = W * Eigen::VectorXd::Constant(12, 5.0);
  const Eigen::VectorXd floor = Eigen::VectorXd::Constant(12, 4.0);
  vacts::control::TensionData data;
  Eigen::VectorXd t(12);
  for (auto _ : state) {
    const auto r = vacts::control::distribute_tensions(W, w, floor, data, t);
    benchmark::DoNotOptimize(r.iterations);
    benchmark::DoNotOptimize(t.data());
  }
}
BENCHMARK(BM_TensionDistribution);

void BM_PlantDerivative(benchmark::State& state) {
  const auto& st = experiment();
  vacts::sim::Simulation s(st.system, vacts::study::simulate_spec(st));
  Eigen::VectorXd dx(s.state().size()), t(st.system.m());
  for (auto _ : state) {
    s.derivative(s.state(), dx, &t);
    benchmark::DoNotOptimize(dx.data());
  }
}
BENCHMARK(BM_PlantDerivative);

void BM_DesiredThrust(benchmark::State& state) {
  const auto& st = experiment();
  const vacts::dynamics::Model M = vacts::dynamics::make_model(st.system);
  vacts::control::ThrustData td(M);
  vacts::control::TaskReference ref(M.kin);
  vacts::kinematics::Configuration cfg(M.kin.m);
  for (int i = 0; i < M.kin.m; ++i) {
    cfg.phi[i] = ref.pose.phi[i] = st.system.cables[static_cast<size_t>(i)].azimuth;
    cfg.theta[i] = ref.pose.theta[i] = st.system.cables[static_cast<size_t>(i)].inclination;
    cfg.l[i] = ref.pose.l[i] = st.system.cables[static_cast<size_t>(i)].length;
  }
  const vacts::kinematics::Quadrotors q(M.kin.n);
  const Eigen::VectorXd xdot = Eigen::VectorXd::Zero(M.kin.nt());
  const auto gains = vacts::control::Gains::from_cutoff(2.0, 1.0);
  for (auto _ : state) {
    vacts::control::desired_thrust(M, cfg, xdot, q, ref, gains, td);
    benchmark::DoNotOptimize(td.f.data());
  }
}
BENCHMARK(BM_DesiredThrust);

// Stiff cables, a large fleet: twelve quadrotors (one cable each, 10^5 N/m) carry a 4 kg
// platform 0.5 m in radius up by 0.3 m in 2 s, closed loop. Each run's error is the distance of
// its final payload position from that of RK4 at h = 0.125 ms (counter `error_m`; inf: diverged);
// the time is the cost of the 2 s run. Args: integrator (0 RK4, 2 implicit midpoint), step in
// microseconds, log10 of the cable stiffness (N/m).
vacts::model::System fleet12() {
  vacts::model::System s = platform().system;
  constexpr double deg = 3.14159265358979323846 / 180.0;
  s.payload.mass = 4.0;
  s.payload.inertia = Eigen::Vector3d(0.25, 0.25, 0.5);
  const vacts::model::QuadrotorSlot slot = s.quadrotors[0];
  s.quadrotors.assign(12, slot);
  const vacts::model::Cable c0 = s.cables[0];
  s.cables.assign(12, c0);
  s.payload.attachments.clear();
  for (int k = 0; k < 12; ++k) {
    const double a = 30.0 * k * deg;
    s.payload.attachments.emplace_back(0.5 * std::cos(a), 0.5 * std::sin(a), 0.0);
    vacts::model::Cable& c = s.cables[static_cast<size_t>(k)];
    c.quadrotor = k;
    c.attachment = k;
    c.azimuth = a + (k % 2 == 0 ? 15.0 : -15.0) * deg;
  }
  return s;
}

vacts::sim::Options fleet12_options(vacts::sim::Integrator integ, double h, double k) {
  vacts::sim::Options o = vacts::study::simulate_spec(platform());
  o.integrator = integ;
  o.step = h;
  o.cable_stiffness = k;
  o.waypoints.assign(1, vacts::sim::Waypoint{2.0});
  o.waypoints[0].payload = Eigen::Vector3d(0.0, 0.0, 0.3);
  return o;
}

Eigen::Vector3d fleet12_final(vacts::sim::Integrator integ, double h, double k) {
  vacts::sim::Simulation s(fleet12(), fleet12_options(integ, h, k));
  (void)s.run({});
  return s.state().head<3>();
}

void BM_Fleet12StiffCables(benchmark::State& state) {
  const double k = std::pow(10.0, static_cast<double>(state.range(2)));
  static std::map<int64_t, Eigen::Vector3d> refs;
  if (!refs.count(state.range(2)))
    refs[state.range(2)] = fleet12_final(vacts::sim::Integrator::rk4, 1.25e-4, k);
  const Eigen::Vector3d ref = refs[state.range(2)];
  const auto integ = static_cast<vacts::sim::Integrator>(state.range(0));
  const double h = 1e-6 * static_cast<double>(state.range(1));
  const vacts::model::System sys = fleet12();
  const vacts::sim::Options o = fleet12_options(integ, h, k);
  double err = 0.0, simulated = 0.0;
  long jac = 0, newton = 0, steps = 0;
  for (auto _ : state) {
    vacts::sim::Simulation s(sys, o);
    const vacts::sim::Summary S = s.run({});
    err = (s.state().head<3>() - ref).norm();
    if (S.diverged || !std::isfinite(err)) err = std::numeric_limits<double>::infinity();
    simulated += S.simulated_time;
    jac = s.implicit_stats().jacobians;
    newton = s.implicit_stats().newton_iterations;
    steps = S.steps;
  }
  state.counters["error_m"] = err;
  state.counters["jacobians"] = static_cast<double>(jac);
  state.counters["newton_per_step"] = steps > 0 ? static_cast<double>(newton) / steps : 0.0;
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Fleet12StiffCables)
    ->Args({0, 1000, 5})
    ->Args({0, 2500, 5})
    ->Args({0, 5000, 5})
    ->Args({2, 1000, 5})
    ->Args({2, 2500, 5})
    ->Args({2, 5000, 5})
    ->Args({0, 500, 7})
    ->Args({0, 1000, 7})
    ->Args({2, 1000, 7})
    ->Args({2, 5000, 7})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
