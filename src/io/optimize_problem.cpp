// A study's typed `optimize:` settings to the optimiser's models (see optimize_problem.hpp).
#include "vacts/io/optimize_problem.hpp"

#include <stdexcept>
#include <string>

namespace vacts::io {

namespace {

// The models' refusals ("optimize: at least one design variable ...") as one line at the section.
[[noreturn]] void refuse(const study::Study& st, const std::invalid_argument& e) {
  std::string what = e.what();
  if (what.rfind("optimize: ", 0) == 0) what = what.substr(10);
  throw study::Error(st.where.optimize, "optimize", what);
}

}  // namespace

OptimizeProblem optimize_problem(const study::Study& st) {
  const optimize::OptimizeSpec& spec = study::optimize_spec(st);
  OptimizeProblem p{spec.design, spec.free, optimize::choose_formulation(spec)};
  if (spec.method == optimize::Method::smooth && !p.formulation.smooth) {
    throw study::Error(st.where.optimize_method, "optimize.method",
                       "the smooth formulation does not cover this system: " +
                           p.formulation.reason + "; use method: auto or derivative_free");
  }
  return p;
}

optimize::DesignModel make_design_model(const study::Study& st, optimize::DesignSpec spec) {
  try {
    return optimize::DesignModel(std::move(spec));
  } catch (const std::invalid_argument& e) {
    refuse(st, e);
  }
}

optimize::FreeModel make_free_model(const study::Study& st, optimize::DesignSpec spec,
                                    const optimize::DerivativeFreeSettings& settings) {
  try {
    return optimize::FreeModel(std::move(spec), settings);
  } catch (const std::invalid_argument& e) {
    refuse(st, e);
  }
}

}  // namespace vacts::io
