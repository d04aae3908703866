// `vacts optimize` as one library call (docs/optimize.md): the study's design problem solved by the
// formulation chosen for it, and its outputs, optimum.json (one writer for both paths),
// history.csv and the stdout summary.
#include "vacts/io/optimize_output.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "vacts/io/analysis_report.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/optimize_problem.hpp"
#include "vacts/io/text.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::io {

using optimize::ConfigEvaluation;
using optimize::DesignModel;
using optimize::DesignSpec;
using optimize::DesignVariable;
using optimize::IterationRecord;
using optimize::OptimizeResult;
using optimize::StartOutcome;

namespace {

/// Numbers in reports: the program's one shortest round-trip formatter.
std::string num(double x) {
  return shortest_text(x);
}

using nlohmann::json;

/// One configuration's line of a summary, shared by both formulations: its operating values
/// (none without an operating set), gamma with `gamma_unit` (" N" or ""), its limits; then the
/// active rows, if any, are written by active_lines.
void config_line(std::ostringstream& o, const DesignSpec& spec, std::size_t c, double gamma,
                 const char* gamma_unit, const std::vector<std::string>& limits) {
  o << "configuration " << c;
  if (!spec.operating.empty()) {
    for (const auto& [p, v] : spec.operating[c].values) {
      o << ' ' << p << '=';
      for (std::size_t i = 0; i < v.size(); ++i)
        o << (i ? "," : "") << num(v[i]);
    }
  }
  o << ": gamma " << num(gamma) << gamma_unit << ", limits";
  for (const std::string& l : limits)
    o << ' ' << l;
  o << '\n';
}

/// The "active:" block of a summary (nothing when no row is active).
void active_lines(std::ostringstream& o, const std::vector<std::string>& active) {
  if (active.empty()) return;
  o << "active:";
  for (const std::string& a : active)
    o << "\n  " << a;
  o << '\n';
}

json finite_or_null(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

/// The cross-check of one operating configuration at the optimum: the wrench area's own analysis
/// of its System, with every single-cable tension interval certified (docs/model.md §11), so that
/// optimum.json says per cable whether the interval at the reported design is proven.
json checked_analysis(const model::System& sys, int polygon_rays) {
  wrench::Options opt;
  opt.polygon_rays = polygon_rays;
  opt.certify = true;
  wrench::Workspace ws(sys, opt);
  const wrench::Analysis& a = wrench::analyze(sys, ws);
  json certified = json::array();
  for (int i = 0; i < sys.m(); ++i)
    certified.push_back(certified_json(sys, a, i));
  return {{"status", wrench::to_string(a.status)},
          {"capacity_margin", finite_or_null(a.capacity_margin)},
          {"certified", certified}};
}

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int k = 0; k < v.size(); ++k)
    a.push_back(v[k]);
  return a;
}

/// What both paths report under the same keys; each path fills `configs` (one object per operating
/// configuration with its own keys: status, capacity_margin, cables, ...), `starts` and `extra`
/// (its own top-level keys).
struct Optimum {
  const std::string& status;
  double margin;
  const Eigen::VectorXd& design;
  const optimize::GlobalResult& global;
  const std::vector<std::string>& active;
  int best;
  double seconds;
  json configs = json::array();
  json starts = json::array();
  json extra = json::object();
};

/// The per-configuration side quantities both paths evaluate alike (per quadrotor, m and N).
template <class Evaluation>
void side_quantities(const Evaluation& e, json& cj) {
  json quads = json::array();
  for (std::size_t q = 0; q < e.thrust_max.size(); ++q)
    quads.push_back({{"thrust_max", e.thrust_max[q]}, {"footprint", e.footprint[q]}});
  cj["quadrotors"] = quads;
  cj["min_distance"] = finite_or_null(e.min_distance);
}

/// optimum.json (docs/optimize.md), written once for both paths: the study, the outcome, the
/// design against its bounds, every operating configuration, the starts, the global stage and the
/// best System, plus the path's own keys.
json optimum_json(const study::Study& st, const DesignSpec& spec, Optimum o) {
  json j = std::move(o.extra);
  j["vacts_version"] = VACTS_VERSION;
  j["study"] = {{"file", st.file}, {"name", st.name}, {"sha256", st.sha256}};
  j["status"] = o.status;
  j["capacity_margin"] = finite_or_null(o.margin);
  j["required_set_inside"] = std::isfinite(o.margin) && o.margin >= 0.0;
  const auto nx = static_cast<Eigen::Index>(spec.variables.size());
  json design = json::array();
  for (Eigen::Index k = 0; k < nx; ++k) {
    const DesignVariable& v = spec.variables[static_cast<std::size_t>(k)];
    design.push_back({{"path", v.path},
                      {"value", o.design.size() > k ? o.design[k] : v.initial},
                      {"lower", v.lower},
                      {"upper", v.upper},
                      {"initial", v.initial}});
  }
  j["design"] = design;
  for (std::size_t c = 0; c < o.configs.size(); ++c) {
    json vals = json::object();
    if (!spec.operating.empty()) {
      for (const auto& [p, v] : spec.operating[c].values)
        vals[p] = v.size() == 1 ? json(v[0]) : json(v);
    }
    o.configs[c]["operating"] = vals;
  }
  j["operating"] = std::move(o.configs);
  j["active_constraints"] = o.active;
  j["starts"] = std::move(o.starts);
  j["best_start"] = o.best;
  j["global"] = {{"algorithm", optimize::to_string(spec.global.algorithm)},
                 {"status", o.global.status},
                 {"evaluations", o.global.evaluations},
                 {"seconds", o.global.seconds},
                 {"starts", spec.global.starts}};
  j["seconds"] = o.seconds;
  if (o.design.size() == nx) {
    model::System best = spec.base;
    for (Eigen::Index k = 0; k < nx; ++k)
      spec.variables[static_cast<std::size_t>(k)].set(best, o.design[k]);
    j["system"] = study::system_json(best);
  }
  return j;
}

json result_json(const study::Study& st, DesignModel& model, const OptimizeResult& res) {
  const DesignSpec& spec = model.spec();
  Optimum o{res.status, res.margin, res.design, res.global, res.active, res.best, res.seconds};
  // Every operating configuration: our evaluation and the wrench area's analysis of the same
  // System.
  for (int c = 0; c < model.config_count(); ++c) {
    const ConfigEvaluation& e = res.configs[static_cast<std::size_t>(c)];
    json cj;
    cj["status"] = e.feasible ? "ok" : "infeasible";
    cj["capacity_margin"] = finite_or_null(e.capacity_margin);
    cj["analysis"] =
        checked_analysis(model.system_at(res.design, c), wrench::Options{}.polygon_rays);
    json cables = json::array();
    for (std::size_t i = 0; i < e.tension_max.size(); ++i) {
      cables.push_back({{"tension_min", e.tension_min[i]},
                        {"tension_max", e.tension_max[i]},
                        {"limit", e.limit[i]},
                        {"limit_min", e.limit_min[i]},
                        {"equilibrium_tension", i < e.equilibrium_tension.size()
                                                    ? finite_or_null(e.equilibrium_tension[i])
                                                    : json(nullptr)}});
    }
    cj["cables"] = cables;
    side_quantities(e, cj);
    o.configs.push_back(cj);
  }
  int iters = 0, fe = 0, ge = 0;
  for (const StartOutcome& s : res.starts) {
    o.starts.push_back({{"origin", s.origin},
                        {"start", vec(s.start)},
                        {"start_capacity_margin", finite_or_null(s.start_margin)},
                        {"status", s.ipopt.status},
                        {"converged", s.ipopt.converged},
                        {"iterations", s.ipopt.iterations},
                        {"f_evaluations", s.ipopt.f_evaluations},
                        {"g_evaluations", s.ipopt.g_evaluations},
                        {"seconds", s.ipopt.seconds},
                        {"design", vec(s.design)},
                        {"capacity_margin", finite_or_null(s.margin)},
                        {"max_violation", finite_or_null(s.max_violation)},
                        {"feasible", s.feasible}});
    iters += s.ipopt.iterations;
    fe += s.ipopt.f_evaluations;
    ge += s.ipopt.g_evaluations;
  }
  json& j = o.extra;
  j["ipopt"] = {{"tol", spec.ipopt.tol},
                {"max_iter", spec.ipopt.max_iter},
                {"hessian_approximation", "limited-memory"}};
  j["iterations"] = iters;
  j["evaluations"] = {{"global", res.global.evaluations}, {"ipopt_f", fe}, {"ipopt_g", ge}};
  j["constraint_rows"] = model.constraint_count();
  const bool six = std::string(model.formulation()) == "smooth_6d";
  j["formulation_name"] = model.formulation();
  j["formulation"] =
      std::string(
          "Ipopt, exact gradients: maximise s subject to s |N_j| <= D_j(tau) - N_j . w_r,k "
          "for every facet j of W_a ") +
      (six ? "(6-D: unnormalised normals of generator 5-subsets by the generalised cross product)"
           : "(unnormalised normals of generator pairs)") +
      ", required vertex k and operating configuration, with the tension box tau of every cable a "
      "variable whose ends must be feasible tensions "
      "(lifted form); reported tension bounds differentiated implicitly; limited-memory Hessian "
      "(docs/optimize.md)";
  return optimum_json(st, spec, std::move(o));
}

std::string history_csv(const DesignModel& model, const OptimizeResult& res) {
  std::ostringstream o;
  o << "start,iteration,restoration,objective,inf_pr,inf_du,mu,alpha_pr";
  for (const DesignVariable& v : model.spec().variables)
    o << ",\"" << v.path << '"';
  o << ",margin\n";
  for (std::size_t s = 0; s < res.starts.size(); ++s) {
    for (const IterationRecord& r : res.starts[s].ipopt.history) {
      o << s << ',' << r.iteration << ',' << (r.restoration ? 1 : 0) << ',' << num(r.objective)
        << ',' << num(r.inf_pr) << ',' << num(r.inf_du) << ',' << num(r.mu) << ','
        << num(r.alpha_pr);
      for (int k = 0; k < r.x.size(); ++k)
        o << ',' << num(r.x[k]);
      o << '\n';
    }
  }
  return o.str();
}

std::string summary_text(const DesignModel& model, const OptimizeResult& res) {
  std::ostringstream o;
  const DesignSpec& spec = model.spec();
  o << "optimize " << spec.name << ": " << res.status << ", worst capacity margin "
    << num(res.margin) << " N over " << model.config_count() << " operating configuration"
    << (model.config_count() == 1 ? "" : "s") << '\n';
  if (std::isfinite(res.margin) && res.margin < 0)
    o << "  warning: the margin is negative: the required wrench set is not inside W_a\n";
  o << "design:\n";
  for (int k = 0; k < model.variable_count(); ++k) {
    const DesignVariable& v = spec.variables[static_cast<std::size_t>(k)];
    o << "  " << v.path << " = " << num(res.design[k]) << "   [" << num(v.lower) << ", "
      << num(v.upper) << "]\n";
  }
  for (int c = 0; c < model.config_count(); ++c) {
    const ConfigEvaluation& e = res.configs[static_cast<std::size_t>(c)];
    config_line(o, spec, static_cast<std::size_t>(c), e.capacity_margin, " N", e.limit);
  }
  active_lines(o, res.active);
  o << "formulation: " << model.formulation() << " (Ipopt, exact gradients)\n";
  o << "global " << optimize::to_string(spec.global.algorithm) << ": " << res.global.status << ", "
    << res.global.evaluations << " evaluations\n";
  for (std::size_t s = 0; s < res.starts.size(); ++s) {
    const StartOutcome& so = res.starts[s];
    o << (static_cast<int>(s) == res.best ? " *" : "  ") << " start " << s << " (" << so.origin
      << "): " << so.ipopt.status << ", " << so.ipopt.iterations << " iterations, gamma "
      << num(so.margin) << (so.feasible ? "" : " (infeasible)") << '\n';
  }
  char t[64];
  std::snprintf(t, sizeof t, "%.3f", res.seconds);
  o << "time " << t << " s\n";
  return o.str();
}

// ---- the derivative-free path --------------------------------------------------------------

json result_json(const study::Study& st, const optimize::FreeModel& model,
                 const optimize::FreeResult& res) {
  const DesignSpec& spec = model.spec();
  Optimum o{res.status, res.margin, res.design, res.global, res.active, res.best, res.seconds};
  for (std::size_t c = 0; c < res.configs.size(); ++c) {
    const optimize::FreeConfig& e = res.configs[c];
    json cj;
    cj["status"] = model.closure_enforced() && e.closure_gap > optimize::kClosureTolerance
                       ? "not_closed"
                       : wrench::to_string(e.status);
    cj["capacity_margin"] = finite_or_null(e.capacity_margin);
    cj["closure_gap"] = e.closure_gap;
    cj["analysis"] = checked_analysis(model.system_at(res.design, static_cast<int>(c)),
                                      model.settings().polygon_rays);
    json cables = json::array();
    for (std::size_t i = 0; i < e.tension_max.size(); ++i) {
      cables.push_back({{"tension_min", e.tension_min[i]},
                        {"tension_max", e.tension_max[i]},
                        {"limit", e.limit[i]}});
    }
    cj["cables"] = cables;
    side_quantities(e, cj);
    o.configs.push_back(cj);
  }
  int evals = 0;
  for (const optimize::FreeStart& s : res.starts) {
    evals += s.evaluations;
    o.starts.push_back({{"origin", s.origin},
                        {"start", vec(s.start)},
                        {"start_capacity_margin", finite_or_null(s.start_margin)},
                        {"status", s.status},
                        {"evaluations", s.evaluations},
                        {"seconds", s.seconds},
                        {"design", vec(s.design)},
                        {"capacity_margin", finite_or_null(s.margin)},
                        {"max_violation", finite_or_null(s.max_violation)},
                        {"feasible", s.feasible}});
  }
  json& j = o.extra;
  j["method"] = res.formulation.method;
  j["method_reason"] = res.formulation.reason;
  j["worst_configuration"] = res.worst_config;
  const optimize::DerivativeFreeSettings& df = model.settings();
  j["derivative_free"] = {{"algorithm", optimize::to_string(df.algorithm)},
                          {"evaluations", df.evaluations},
                          {"xtol", df.xtol},
                          {"ftol", df.ftol},
                          {"polygon_rays", df.polygon_rays},
                          {"closure_tolerance_m", optimize::kClosureTolerance},
                          {"closure_enforced", model.closure_enforced()},
                          {"initial_closure_gap_m", model.initial_closure_gap()}};
  j["evaluations"] = {{"global", res.global.evaluations}, {"local", evals}};
  j["formulation"] =
      "maximise min over operating configurations of gamma = wrench::analyze's capacity margin "
      "(docs/model.md §5), side constraints as the exact penalty 1e3 x violation, infeasible or "
      "unclosed geometry scored 1e6; NLopt global search, then a derivative-free local method "
      "in the unit box (docs/optimize.md, docs/model.md §12b)";
  return optimum_json(st, spec, std::move(o));
}

std::string history_csv(const optimize::FreeModel& model, const optimize::FreeResult& res) {
  std::ostringstream o;
  o << "start,evaluation,merit";
  for (const DesignVariable& v : model.spec().variables)
    o << ",\"" << v.path << '"';
  o << ",margin\n";
  const int nx = model.variable_count();
  for (std::size_t s = 0; s < res.starts.size(); ++s) {
    const auto& h = res.starts[s].history;
    for (std::size_t e = 0; e < h.size(); ++e) {
      const double merit = h[e][nx];
      o << s << ',' << e << ',' << num(merit);
      for (int k = 0; k < nx; ++k)
        o << ',' << num(h[e][k]);
      o << ',';
      if (merit < 1e6) o << num(-merit);
      o << '\n';
    }
  }
  return o.str();
}

std::string summary_text(const optimize::FreeModel& model, const optimize::FreeResult& res) {
  std::ostringstream o;
  const DesignSpec& spec = model.spec();
  o << "optimize " << spec.name << ": " << res.status << ", worst capacity margin "
    << num(res.margin) << " over " << model.config_count() << " operating configuration"
    << (model.config_count() == 1 ? "" : "s") << '\n';
  o << "method: " << res.formulation.method << "\n  why: " << res.formulation.reason << '\n';
  if (std::isfinite(res.margin) && res.margin < 0)
    o << "  warning: the margin is negative: the required wrench set is not inside W_a\n";
  o << "design:\n";
  for (int k = 0; k < model.variable_count(); ++k) {
    const DesignVariable& v = spec.variables[static_cast<std::size_t>(k)];
    o << "  " << v.path << " = " << num(res.design[k]) << "   [" << num(v.lower) << ", "
      << num(v.upper) << "]\n";
  }
  for (std::size_t c = 0; c < res.configs.size(); ++c) {
    const optimize::FreeConfig& e = res.configs[c];
    o << (static_cast<int>(c) == res.worst_config ? "* " : "");
    config_line(o, spec, c, e.capacity_margin, "", e.limit);
  }
  active_lines(o, res.active);
  o << "global " << optimize::to_string(spec.global.algorithm) << ": " << res.global.status << ", "
    << res.global.evaluations << " evaluations\n";
  for (std::size_t s = 0; s < res.starts.size(); ++s) {
    const optimize::FreeStart& so = res.starts[s];
    o << (static_cast<int>(s) == res.best ? " *" : "  ") << " start " << s << " (" << so.origin
      << "): " << optimize::to_string(model.settings().algorithm) << ' ' << so.status << ", "
      << so.evaluations << " evaluations, gamma " << num(so.margin)
      << (so.feasible ? "" : " (infeasible)") << '\n';
  }
  char t[64];
  std::snprintf(t, sizeof t, "%.3f", res.seconds);
  o << "time " << t << " s\n";
  return o.str();
}

}  // namespace

OptimizeOutcome optimize_study(const study::Study& st, const std::function<void()>& before_solve) {
  io::OptimizeProblem problem = io::optimize_problem(st);
  OptimizeOutcome out;
  // One path for both formulations: build the model, let the caller check its output folder, solve,
  // format (docs/model.md §12 smooth, §12b derivative-free).
  auto run = [&](auto& model, const auto& res) {
    out.status = res.status;
    out.optimum = result_json(st, model, res);
    out.history = history_csv(model, res);
    out.summary = summary_text(model, res);
  };
  if (problem.formulation.smooth) {
    optimize::DesignModel model = io::make_design_model(st, std::move(problem.spec));
    if (before_solve) before_solve();
    run(model, optimize::optimize(model));
  } else {
    optimize::FreeModel model = io::make_free_model(st, std::move(problem.spec), problem.free);
    if (before_solve) before_solve();
    run(model, optimize::optimize_free(model, problem.formulation));
  }
  return out;
}

void write_optimize_outputs(const std::filesystem::path& dir, const OptimizeOutcome& outcome) {
  write_file_atomic(dir / "optimum.json", outcome.optimum.dump(2) + "\n");
  write_file_atomic(dir / "history.csv", outcome.history);
}

}  // namespace vacts::io
