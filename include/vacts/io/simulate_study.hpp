#pragma once
// `vacts simulate` as one library call (docs/simulation.md): the closed-loop simulation of a
// study's base configuration under its typed `simulate:` settings, with trajectory.csv and
// summary.json formatted. The CLI and the Python module parse arguments and call this.

#include <string>

#include "vacts/io/simulation_output.hpp"
#include "vacts/sim/simulation.hpp"
#include "vacts/study/study.hpp"

namespace vacts::io {

/// The outputs of one simulation.
struct SimulateOutcome {
  sim::Summary summary;         ///< tracking errors, timing, divergence (SI units)
  std::string summary_json;     ///< summary.json's text
  TrajectoryWriter trajectory;  ///< trajectory.csv (text())
  bool rigid = false;           ///< a rigid payload (attitude columns and errors)
};

/// Simulates study.system with study::simulate_spec(study); `on_row`-free (rows go to the
/// trajectory). Throws study::Error on a missing or bad `simulate:` section, including what the
/// simulation refuses at construction (reported at the section, path "simulate").
SimulateOutcome simulate_study(const study::Study& study);

}  // namespace vacts::io
