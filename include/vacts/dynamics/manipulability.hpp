#pragma once
// Manipulability and reconfigurability (docs/model.md §6; the paper's eq:manipulability,
// eq:normJ and comparisons (iii), (iv)).

#include "vacts/model/system.hpp"

namespace vacts::dynamics {

/// w_s = sqrt(det(J_norm J_norm^T)) for a point-mass payload with one cable per quadrotor
/// (dimensionless in the normalised task space). `variable_lengths` selects the VACTS Jacobian
/// J = A^{-1} [I, -U] (true) or the ACTS one J = A^{-1} (false). Returns NaN when the index does
/// not apply (rigid payload, some s_j = 2) and 0 at a singular configuration.
double manipulability(const model::System& sys, bool variable_lengths);

/// Control complexity: 4n (ACTS) or 4n + m (VACTS) control variables.
int control_complexity(const model::System& sys, bool variable_lengths);

/// Reconfigurable variables: 3n - m (ACTS) or 4n - m (VACTS).
int reconfigurable_variables(const model::System& sys, bool variable_lengths);

}  // namespace vacts::dynamics
