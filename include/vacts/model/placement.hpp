#pragma once
// Quadrotors placed by their position (docs/model.md §10b, §12b), written once for the study
// loader (`position:` of a quadrotor, a sweep of quadrotors[j].position) and the optimiser (a
// design variable quadrotors[j].position[k]): the quadrotor is taken at the level attitude
// R_j = RotZ(yaw_j), the attitude the analysis finds only later (docs/model.md §4), and its cables
// follow from eq:GM.

#include <string>

#include "vacts/model/system.hpp"

namespace vacts::model {

/// The exit point of cable i in F_j that does not depend on the attitude (m): the ACTS attachment
/// `attach`, the fixed exit `winch.point`, or for a tangent exit the point x_w + R_w a x_w on the
/// drum axis, from which the real exit is one drum radius away whatever the attitude
/// (docs/model.md §3). Needs a valid cable index.
Vec3 attitude_free_exit(const System& sys, int i);

/// Position J_j of quadrotor c.quadrotor (F_0, m) from cable i alone by eq:GM at the level
/// attitude R_j = RotZ(yaw_j): x_p + R_p x_B,i + l_i R_p u_i - R_j x_I,i (x_I at the cable's own
/// direction, docs/model.md §3). Needs a valid cable index.
Vec3 quadrotor_position_from_cable(const System& sys, int i);

/// Derives the azimuth, inclination (rad, F_p) and length (m) of every cable of quadrotor j from
/// `offset`, its position relative to the payload's (F_0 axes, m: J_j - x_p), at the level attitude
/// RotZ(yaw_j): the cable runs from x_p + R_p x_B to x_p + offset + RotZ(yaw_j) x_I (inverse
/// eq:GM). A tangent exit's x_I depends on the cable direction (docs/model.md §3): the fixed point
/// is iterated, a contraction of factor about r_d / l. Returns "" on success, else why it cannot
/// be placed (a cable of length below 1 um, or no convergence in 100 steps); the cables of j
/// handled before the failing one keep their new values.
std::string place_quadrotor(System& sys, int j, const Vec3& offset);

/// A length x (m) as the messages of placement and closure write it: 6 significant digits and
/// " m" ("0.0125 m").
std::string metres_text(double x);

}  // namespace vacts::model
