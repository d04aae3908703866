#pragma once
// The outputs of `vacts simulate` (docs/simulation.md): trajectory.csv's header and rows and
// summary.json. Shared by the program and the Python module (docs/model.md §15).

#include <nlohmann/json.hpp>
#include <string>

#include "vacts/sim/simulation.hpp"
#include "vacts/study/study.hpp"

namespace vacts::io {

/// trajectory.csv's header line (with its '\n') for n quadrotors and m cables.
std::string trajectory_header(int n, int m);

/// Appends one row of trajectory.csv (shortest round-trip numbers, SI units: m, s, N, rad/s; the
/// quaternions w, x, y, z of body to F_0) with its '\n'.
void append_trajectory_row(std::string& csv, const sim::Row& r, int n, int m);

/// summary.json of a run of `study` with options `opt` (NaN -> null, infinities -> "inf").
nlohmann::json simulation_summary_json(const study::Study& study, const sim::Options& opt,
                                       const sim::Summary& summary);

}  // namespace vacts::io
