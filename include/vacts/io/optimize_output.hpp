#pragma once
// `vacts optimize` as one library call (docs/optimize.md): solve a study's design problem with the
// formulation chosen for it (Ipopt on the smooth lifted epigraph, docs/model.md §12, or the
// derivative-free path, §12b) and format its outputs: optimum.json, history.csv and the stdout
// summary. The CLI and the Python module parse arguments and call this.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "vacts/study/study.hpp"

namespace vacts::io {

/// The outputs of one optimisation, whichever formulation ran.
// bugprone-exception-escape: only through nlohmann::json's noexcept move, which clang-tidy 14
// follows into a throw its null case never reaches (LLVM #54956); as for sweep::MemorySweep.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct OptimizeOutcome {
  /// "optimal", or "not_converged" / "infeasible" (the best point found is still reported).
  std::string status;
  /// optimum.json: the design, the worst capacity margin and every operating configuration, the
  /// starts and the global stage, the best System; the smooth path adds the wrench area's analysis
  /// of each configuration and Ipopt's counts, the derivative-free path "method", "method_reason",
  /// "derivative_free" and "worst_configuration".
  nlohmann::json optimum;
  /// history.csv: one row per Ipopt iteration (smooth) or per margin evaluation (derivative-free)
  /// of every start, one column per design variable in file units.
  std::string history;
  std::string summary;  ///< the readable summary `vacts optimize` prints
};

/// Solves the study's `optimize:` settings (io::optimize_problem). `before_solve`, when given,
/// runs once the model is built and before the solve: the CLI checks its output folder there, so
/// that a bad study fails before the folder and a bad folder before minutes of solving. Throws
/// study::Error on a missing or unsupported `optimize:` section.
OptimizeOutcome optimize_study(const study::Study& study,
                               const std::function<void()>& before_solve = {});

/// Writes DIR/optimum.json (indented by 2, newline-terminated) and DIR/history.csv, each
/// atomically (temporary file + rename).
void write_optimize_outputs(const std::filesystem::path& dir, const OptimizeOutcome& outcome);

}  // namespace vacts::io
