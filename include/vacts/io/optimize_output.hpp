#pragma once
// The outputs of `vacts optimize` (docs/optimize.md): optimum.json, history.csv and the stdout
// summary, for the smooth (Ipopt) path and the derivative-free path (docs/model.md §12, §12b).
// Writers only: the CLI parses and wires, the optimize area solves.

#include <nlohmann/json.hpp>
#include <string>

#include "vacts/optimize/derivative_free.hpp"
#include "vacts/optimize/design.hpp"
#include "vacts/study/study.hpp"

namespace vacts::io {

/// optimum.json of the smooth path: the design, gamma at every operating configuration (ours and
/// the wrench area's analysis of the same System), active constraints and cable limits, solver
/// outcomes.
nlohmann::json result_json(const study::Study& study, optimize::DesignModel& model,
                           const optimize::OptimizeResult& result);

/// history.csv of the smooth path: one row per Ipopt iteration of every start (start, iteration,
/// restoration, objective, inf_pr, inf_du, mu, alpha_pr, one column per design variable, margin).
std::string history_csv(const optimize::DesignModel& model, const optimize::OptimizeResult& result);

/// The readable summary of the smooth path printed by `vacts optimize`.
std::string summary_text(const optimize::DesignModel& model,
                         const optimize::OptimizeResult& result);

/// optimum.json of the derivative-free path: the same top-level keys as the smooth path where
/// they mean the same (status, capacity_margin, design, operating, active_constraints, starts,
/// global, seconds, system), plus "method" and "method_reason" (which formulation ran and why),
/// "derivative_free" (the local method's settings) and "worst_configuration".
nlohmann::json result_json(const study::Study& study, const optimize::FreeModel& model,
                           const optimize::FreeResult& result);

/// history.csv of the derivative-free path: one row per margin evaluation of every local solve
/// (start, evaluation, merit, one column per design variable in file units, margin = -merit
/// where the point is feasible, else empty).
std::string history_csv(const optimize::FreeModel& model, const optimize::FreeResult& result);

/// The readable summary of the derivative-free path.
std::string summary_text(const optimize::FreeModel& model, const optimize::FreeResult& result);

}  // namespace vacts::io
