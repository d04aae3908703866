#pragma once
// The `simulate:` section of a study file (docs/simulation.md) parsed into the typed, SI-unit
// sim::SimulateSpec: the study format stays here, the simulation area takes the typed spec.

#include "vacts/sim/simulation.hpp"
#include "vacts/study/study.hpp"

namespace vacts::io {

/// Reads and validates `study.simulate` (angles in degrees in the file, radians in the spec).
/// Errors: study::Error with file, line, column, path and what was expected.
sim::SimulateSpec parse_simulate_spec(const study::Study& study);

}  // namespace vacts::io
