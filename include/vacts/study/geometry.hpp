#pragma once
// Geometry that closes (docs/model.md §10b): the two cables of one quadrotor must end at that
// quadrotor, and a quadrotor may be placed by its position, its cables' directions and lengths
// then following from it. Both are checked or computed without the quadrotor's attitude, which
// the analysis finds later (docs/model.md §4).

#include <optional>
#include <string>

#include "vacts/model/system.hpp"

namespace vacts::study {

/// The tolerance of the closure rule for points fixed in F_j (m): 1 mm.
inline constexpr double kClosureTolerance = 1e-3;

/// How far the cable pair (a, b) on one quadrotor is from closing (docs/model.md §10b).
struct ClosureGap {
  int quadrotor = -1;
  int a = -1;              ///< the first cable (index into System::cables)
  int b = -1;              ///< the second cable
  double ends = 0.0;       ///< |end_a - end_b| (m), end = x_B + l u in F_p (R_p preserves it)
  double points = 0.0;     ///< |x_I,a - x_I,b| in F_j (m); tangent exits: the drum points
  double tolerance = 0.0;  ///< 1 mm; tangent exits: one drum diameter + 1 mm (m)
  /// |ends - points| (m).
  [[nodiscard]] double gap() const;
  /// Whether the pair closes; false for NaN.
  [[nodiscard]] bool closes() const { return gap() <= tolerance; }
  /// "cables A and B of quadrotor J do not meet: ..." with the distances and the gap (m).
  [[nodiscard]] std::string message() const;
};

/// The closure of the cables a and b (indices into sys.cables, both on the same quadrotor).
/// Exit points: the ACTS attachment `attach`, the fixed exit `winch.point`, or for a tangent exit
/// the point x_w + R_w a x_w on the drum axis, from which the real exit is one drum radius away
/// whatever the attitude (hence the tolerance of one diameter + 1 mm). Needs valid indices.
ClosureGap closure_gap(const model::System& sys, int a, int b);

/// The first quadrotor (in index order) whose two cables do not close; nullopt when all close.
/// Needs valid cable and attachment indices (validate_system checks them first).
std::optional<ClosureGap> first_open_pair(const model::System& sys);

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
