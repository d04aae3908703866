#pragma once
// The `optimize:` section of a study file (docs/optimize.md), read and validated with the study
// area's Reader so that every bad input is one line "FILE:LINE:COLUMN: PATH: MESSAGE".

#include <string>

#include "vacts/optimize/derivative_free.hpp"
#include "vacts/optimize/design.hpp"
#include "vacts/study/study.hpp"

namespace vacts::optimize {

/// Upper limit of the operating set's size (product of its axes).
inline constexpr std::size_t kMaxOperatingPoints = 1000;

/// Builds the design specification from `study.optimize` and the study's base System. Throws
/// study::Error on a missing or invalid section (including what DesignModel cannot cover).
DesignSpec read_spec(const study::Study& study);

/// Everything the `optimize:` section says: the design specification, the derivative-free
/// settings (`derivative_free:`) and the formulation chosen for it (`method:` auto, smooth or
/// derivative_free; auto routes by choose_formulation). Throws study::Error like read_spec, and
/// when `method: smooth` is asked of a system the smooth formulation does not cover.
struct Problem {
  DesignSpec spec;
  DerivativeFreeSettings free;
  Formulation formulation;
};
Problem read_problem(const study::Study& study);

/// Builds the DesignModel of `spec`, turning what the smooth formulation cannot cover into a
/// study::Error at the `optimize` section of `study`.
DesignModel make_model(const study::Study& study, DesignSpec spec);

/// Builds the FreeModel of `spec` (derivative-free path), turning what it cannot evaluate into a
/// study::Error at the `optimize` section of `study`.
FreeModel make_free_model(const study::Study& study, DesignSpec spec,
                          const DerivativeFreeSettings& settings);

}  // namespace vacts::optimize
