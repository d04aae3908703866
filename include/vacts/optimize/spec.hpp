#pragma once
// The typed settings of an optimal design (docs/optimize.md): what the study's `optimize:` section
// says, in file units for the design variables (degrees for angles, SI otherwise) and SI for the
// rest. The study area reads the section into an OptimizeSpec (src/study/optimize_section.cpp);
// the optimize area takes it as plain values, without YAML.

#include "vacts/optimize/design.hpp"

namespace vacts::optimize {

/// The derivative-free local method run after the global stage (NLopt's LN_* algorithms).
enum class LocalAlgorithm {
  sbplx,   ///< NLopt LN_SBPLX (Rowan's Subplex: Nelder-Mead on subspaces; robust at kinks)
  bobyqa,  ///< NLopt LN_BOBYQA (Powell: bound-constrained quadratic models)
  cobyla,  ///< NLopt LN_COBYLA (Powell: linear models in a trust region)
};

struct DerivativeFreeSettings {
  LocalAlgorithm algorithm = LocalAlgorithm::sbplx;
  int evaluations = 300;  ///< budget of each local solve (margin evaluations)
  double xtol = 1e-6;     ///< stop when a step moves every scaled variable less than this
  double ftol = 1e-7;     ///< stop when the merit changes by less than this (N)
  int polygon_rays = 64;  ///< wrench::Options::polygon_rays of every analysis (s_j = 2)
};

/// The study's `method:`: which formulation the user asked for. `automatic` lets
/// choose_formulation decide from the system; `smooth` is refused (an error at optimize.method)
/// when the smooth formulation does not cover the system.
enum class Method { automatic, smooth, derivative_free };

/// Everything the `optimize:` section says: the design problem (variables, operating set,
/// constraints, global and Ipopt settings), the derivative-free settings and the method asked for.
struct OptimizeSpec {
  DesignSpec design;
  DerivativeFreeSettings free;
  Method method = Method::automatic;
};

}  // namespace vacts::optimize
