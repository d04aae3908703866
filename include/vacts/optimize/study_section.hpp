#pragma once
// The `optimize:` section of a study file (docs/optimize.md), read and validated with the study
// area's Reader so that every bad input is one line "FILE:LINE:COLUMN: PATH: MESSAGE".

#include <nlohmann/json.hpp>
#include <string>

#include "vacts/optimize/design.hpp"
#include "vacts/study/study.hpp"

namespace vacts::optimize {

/// Upper limit of the operating set's size (product of its axes).
inline constexpr std::size_t kMaxOperatingPoints = 1000;

/// Builds the design specification from `study.optimize` and the study's base System. Throws
/// study::Error on a missing or invalid section (including what DesignModel cannot cover).
DesignSpec read_spec(const study::Study& study);

/// Builds the DesignModel of `spec`, turning what the smooth formulation cannot cover into a
/// study::Error at the `optimize` section of `study`.
DesignModel make_model(const study::Study& study, DesignSpec spec);

/// optimum.json: the design, gamma at every operating configuration (ours and the wrench area's
/// analysis of the same System), active constraints and cable limits, solver outcomes.
nlohmann::json result_json(const study::Study& study, DesignModel& model,
                           const OptimizeResult& result);

/// history.csv: one row per Ipopt iteration of every start (start, iteration, restoration,
/// objective, inf_pr, inf_du, mu, alpha_pr, one column per design variable, margin).
std::string history_csv(const DesignModel& model, const OptimizeResult& result);

/// The readable summary printed by `vacts optimize`.
std::string summary_text(const DesignModel& model, const OptimizeResult& result);

}  // namespace vacts::optimize
