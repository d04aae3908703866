// A study's typed `optimize:` settings to the optimiser's models (see optimize_problem.hpp).
#include "vacts/study/optimize_problem.hpp"

#include <stdexcept>
#include <string>

// Named here although the header has it: the fuzz build leaves out the study sources that include
// an algorithm area's header, and this one calls the optimiser.
#include "vacts/optimize/derivative_free.hpp"

namespace vacts::study {

namespace {

// The models' refusals ("optimize: at least one design variable ...") as one line at the section.
[[noreturn]] void refuse(const Study& st, const std::invalid_argument& e) {
  std::string what = e.what();
  if (what.rfind("optimize: ", 0) == 0) what = what.substr(10);
  throw Error(st.where.optimize, "optimize", what);
}

}  // namespace

OptimizeProblem optimize_problem(const Study& st) {
  const optimize::OptimizeSpec& spec = optimize_spec(st);
  OptimizeProblem p{spec.design, spec.free, optimize::choose_formulation(spec)};
  if (spec.method == optimize::Method::smooth && !p.formulation.smooth) {
    throw Error(st.where.optimize_method, "optimize.method",
                "the smooth formulation does not cover this system: " + p.formulation.reason +
                    "; use method: auto or derivative_free");
  }
  return p;
}

optimize::DesignModel make_design_model(const Study& st, optimize::DesignSpec spec) {
  try {
    return optimize::DesignModel(std::move(spec));
  } catch (const std::invalid_argument& e) {
    refuse(st, e);
  }
}

optimize::FreeModel make_free_model(const Study& st, optimize::DesignSpec spec,
                                    const optimize::DerivativeFreeSettings& settings) {
  try {
    return optimize::FreeModel(std::move(spec), settings);
  } catch (const std::invalid_argument& e) {
    refuse(st, e);
  }
}

}  // namespace vacts::study
