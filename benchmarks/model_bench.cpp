// Micro-benchmark of the attitude construction used once per tension evaluation.
#include <benchmark/benchmark.h>

#include "vacts/model/frames.hpp"

static void BM_AttitudeFromThrust(benchmark::State& state) {
  vacts::model::Vec3 f(0.3, -0.2, 11.0);
  vacts::model::Mat3 R;
  for (auto _ : state) {
    f.x() += 1e-9;
    benchmark::DoNotOptimize(vacts::model::attitude_from_thrust(f, 0.0, R));
    benchmark::DoNotOptimize(R);
  }
}
BENCHMARK(BM_AttitudeFromThrust);
BENCHMARK_MAIN();
