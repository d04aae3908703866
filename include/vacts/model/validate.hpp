#pragma once
// The rules a resolved System must satisfy (docs/model.md §8, §10b), walked from the System schema
// (model/schema.hpp): every field's range, the cross-field rules lower <= upper, the structural
// rules (counts, indices, cables per quadrotor) and the closure of a quadrotor's two cables.
// Messages are in file units (degrees for angles), so the study loader reports them as they are.

#include <optional>
#include <string>

#include "vacts/model/system.hpp"

namespace vacts::model {

/// Most cables (and payload attachments) a System may have.
inline constexpr int kMaxCables = 24;

/// A rule a System breaks: the resolved path (e.g. "quadrotors[1].winch.drum_radius") and what was
/// expected and found, in file units.
struct Violation {
  std::string path;
  std::string message;
};

/// Checks every range and cross-field rule of `sys` (SI units inside, messages in file units) and
/// the closure of each quadrotor's two cables (docs/model.md §10b); the first broken rule, in the
/// order of model::kFields within an element, or nullopt. Allocates only when a rule is broken.
std::optional<Violation> validate(const System& sys);

/// validate without the closure rule (docs/model.md §10b): the ranges and cross-field rules of
/// single fields and the structure. For the optimiser's bounds, where a design whose geometry does
/// not close is an infeasible point, and for the loader's probe of each sweep value.
std::optional<Violation> validate_open(const System& sys);

}  // namespace vacts::model
