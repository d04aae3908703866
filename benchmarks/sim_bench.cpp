// Simulated seconds per wall second of the paper's experiment (studies/paper/experiment.yaml)
// and of the six-quadrotor rigid platform (studies/paper/rigid_platform.yaml): the full closed
// loop (RK4 at 1 kHz, controller at 50 Hz, attitude loop at 200 Hz), and the per-call cost of the
// plant derivative, of one main-loop control update and of the tension distribution QP.
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "vacts/io/simulate_spec.hpp"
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
  vacts::sim::Options o = vacts::io::parse_simulate_spec(st);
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
  vacts::sim::Simulation s(st.system, vacts::io::parse_simulate_spec(st));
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
  vacts::sim::Simulation s(st.system, vacts::io::parse_simulate_spec(st));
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

}  // namespace

BENCHMARK_MAIN();
