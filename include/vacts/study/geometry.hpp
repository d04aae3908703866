#pragma once
// Geometry that closes (docs/model.md §10b): the two cables of one quadrotor must end at that
// quadrotor, and a quadrotor may be placed by its position, its cables' directions and lengths
// then following from it. Both are checked or computed without the quadrotor's attitude, which
// the analysis finds later (docs/model.md §4).

#include <optional>
#include <string>

#include "vacts/model/closure.hpp"
#include "vacts/model/system.hpp"

namespace vacts::study {

// The closure rule lives in the model area (model/closure.hpp); study code names it here.
using model::closure_gap;
using model::ClosureGap;
using model::first_open_pair;
using model::kClosureTolerance;

/// Derives the azimuth, inclination (rad, F_p) and length (m) of every cable of the placed
/// quadrotor j from its `position` (m, F_0, from x_p) at the level attitude RotZ(yaw_j): the
/// cable runs from x_p + R_p x_B to x_p + position + RotZ(yaw_j) x_I. A tangent exit's x_I
/// depends on the cable direction (docs/model.md §3): the fixed point is iterated, a contraction
/// of factor about r_d / l. Returns "" on success, else why it cannot be placed (a cable of
/// length below 1 um, or no convergence in 100 steps); the cables are then unchanged.
std::string place_quadrotor(model::System& sys, int j);

/// place_quadrotor for every placed quadrotor; "" or "quadrotors[j].position: <why>" for the
/// first failure.
std::string place_quadrotors(model::System& sys);

}  // namespace vacts::study
