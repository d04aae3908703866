#pragma once
// The JSON report of `vacts analyze --json` (docs/model.md §9): one object with the four-space
// analysis of a study's base configuration. Shared by the program and the Python module
// (docs/model.md §15), so that both print the same fields and the same numbers.

#include <nlohmann/json.hpp>

#include "vacts/model/frames.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::io {

/// The report of `analysis` (of `study.system`, computed with Options::want_vertices) and the
/// manipulability `manipulability` (NaN when not defined). Numbers: shortest round-trip, NaN ->
/// null, infinities -> "inf" / "-inf" (the convention of results.json). Forces in N, moments in
/// N m / L for a rigid payload (docs/model.md §5), angles in degrees.
nlohmann::json analysis_json(const study::Study& study, const wrench::Analysis& analysis,
                             double manipulability);

/// Roll, pitch, yaw (deg) of R = RotZ(yaw) RotY(pitch) RotX(roll) (R: body to F_0, docs/model.md
/// §1).
model::Vec3 rpy_deg(const model::Mat3& R);

}  // namespace vacts::io
