// Simulated seconds per wall second of the paper's experiment (studies/paper/experiment.yaml):
// the full closed loop (RK4 at 1 kHz, controller at 50 Hz, attitude loop at 200 Hz), and the
// per-call cost of the plant derivative and of one main-loop control update.
#include <benchmark/benchmark.h>

#include <string>

#include "vacts/sim/simulation.hpp"
#include "vacts/study/study.hpp"

namespace {

const vacts::study::Study& experiment() {
  static const vacts::study::Study st =
      vacts::study::load(std::string(VACTS_SOURCE_DIR) + "/studies/paper/experiment.yaml");
  return st;
}

void BM_ExperimentClosedLoop(benchmark::State& state) {
  const auto& st = experiment();
  vacts::sim::Options o = vacts::sim::parse_options(st);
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
BENCHMARK(BM_ExperimentClosedLoop)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlantDerivative(benchmark::State& state) {
  const auto& st = experiment();
  vacts::sim::Simulation s(st.system, vacts::sim::parse_options(st));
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
