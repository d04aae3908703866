#pragma once
// Geometry that closes (docs/model.md §10b): the two cables of one quadrotor must end at that
// quadrotor. Checked without the quadrotor's attitude, which the analysis finds later
// (docs/model.md §4); model::validate applies it (model/validate.hpp).

#include <optional>
#include <string>

#include "vacts/model/system.hpp"

namespace vacts::model {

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
/// Needs valid cable and attachment indices (model::validate checks them first).
std::optional<ClosureGap> first_open_pair(const model::System& sys);

}  // namespace vacts::model
