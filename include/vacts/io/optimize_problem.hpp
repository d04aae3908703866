#pragma once
// From a study's typed `optimize:` settings to the optimiser's models (docs/optimize.md): the
// formulation chosen for the system, and the DesignModel or FreeModel built from the spec, with
// what they refuse turned into a study::Error at the `optimize` section (a bad study, exit 2).

#include "vacts/optimize/derivative_free.hpp"
#include "vacts/optimize/design.hpp"
#include "vacts/study/study.hpp"

namespace vacts::io {

/// The design problem of a study ready to solve: the spec, the derivative-free settings and the
/// formulation chosen for it (optimize::choose_formulation; docs/model.md §12, §12b).
struct OptimizeProblem {
  optimize::DesignSpec spec;
  optimize::DerivativeFreeSettings free;
  optimize::Formulation formulation;
};

/// study::optimize_spec(study) with its formulation. Throws study::Error when the study has no
/// `optimize:` section, and at optimize.method when `method: smooth` is asked of a system the
/// smooth formulation does not cover.
OptimizeProblem optimize_problem(const study::Study& study);

/// Builds the DesignModel of `spec` (smooth path), turning what the smooth formulation cannot
/// cover into a study::Error at the `optimize` section of `study`.
optimize::DesignModel make_design_model(const study::Study& study, optimize::DesignSpec spec);

/// Builds the FreeModel of `spec` (derivative-free path), turning what it cannot evaluate into an
/// Error at the `optimize` section of `study`.
optimize::FreeModel make_free_model(const study::Study& study, optimize::DesignSpec spec,
                                    const optimize::DerivativeFreeSettings& settings);

}  // namespace vacts::io
