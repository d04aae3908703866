#pragma once
// The propeller allocation moved to the geometry core (vacts/model/propeller.hpp, docs/model.md
// §2); this header keeps the wrench area's names for it.

#include "vacts/model/propeller.hpp"

namespace vacts::wrench {

using model::allocation_inverse;
using model::allocation_matrix;
using model::moment_offsets;
using model::propeller_forces;

}  // namespace vacts::wrench
