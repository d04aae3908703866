// Throughput of the batch engine on the paper's case study (model.md section 7: 3 quadrotors,
// point mass, tangent exit) with a winch axis (drum radius) and the common inclination swept:
// compute only (analysis + manipulability per row), compute + CSV formatting, CSV number
// formatting alone, and end to end (run_sweep writing results.csv) for 1 and 2 threads.
// Counters: rows/s (items_per_second).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "vacts/study/study.hpp"
#include "vacts/study/sweep.hpp"
#include "vacts/table/text.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vacts;

std::string study_text(int radii, int inclinations) {
  return R"(vacts: 1
name: bench
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_min: 0.0, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.02}
  payload: {type: point, mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0,    inclination: 50}
    - {quadrotor: 1, azimuth: 120,  inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
sweep:
  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: )" +
         std::to_string(radii) + R"(}}
  - {path: "cables[*].inclination", values: {from: 0, to: 80, count: )" +
         std::to_string(inclinations) + "}}\n";
}

const study::Study& bench_study() {
  static const study::Study s = study::load_text(study_text(100, 2000), "bench.yaml");
  return s;
}

void BM_ComputeOnly(benchmark::State& state) {
  const study::Study& s = bench_study();
  study::RowEngine e(s, {});
  std::uint64_t r = 0;
  const std::uint64_t rows = s.row_count();
  for (auto _ : state) {
    double margin = 0;
    benchmark::DoNotOptimize(e.evaluate(r, margin));
    benchmark::DoNotOptimize(margin);
    r = (r + 1) % rows;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ComputeOnly);

void BM_ComputeAndFormat(benchmark::State& state) {
  const study::Study& s = bench_study();
  study::RowEngine e(s, {});
  table::TextBuffer b;
  std::uint64_t r = 0;
  const std::uint64_t rows = s.row_count();
  for (auto _ : state) {
    if (b.size() > (1u << 20)) b.clear();
    benchmark::DoNotOptimize(e.row(r, b));
    r = (r + 1) % rows;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ComputeAndFormat);

void BM_FormatDouble(benchmark::State& state) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::vector<double> v(4096);
  for (double& x : v)
    x = u(rng);
  char buf[table::kMaxDoubleChars];
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(table::put_double(buf, v[k]));
    k = (k + 1) & 4095;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_FormatDouble);

// End to end: the whole 200,000-row table written to a temporary folder (page cache; the fsync
// of each checkpoint is included).
void BM_EndToEnd(benchmark::State& state) {
  const study::Study& s = bench_study();
  const fs::path out =
      fs::temp_directory_path() / ("vacts_sweep_bench_" + std::to_string(::getpid()));
  for (auto _ : state) {
    fs::remove_all(out);
    study::SweepOptions o;
    o.out_dir = out;
    o.threads = static_cast<unsigned>(state.range(0));
    const study::SweepReport r = study::run_sweep(s, o);
    benchmark::DoNotOptimize(r.counts.total());
  }
  fs::remove_all(out);
  state.SetItemsProcessed(
      static_cast<std::int64_t>(state.iterations() * bench_study().row_count()));
}
BENCHMARK(BM_EndToEnd)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
