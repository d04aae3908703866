// optimum.json, history.csv and the summary of `vacts optimize` (docs/optimize.md), moved here
// from the optimize area so that the CLI only parses and wires (the smooth path's bytes unchanged).
#include "vacts/io/optimize_output.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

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

std::string num(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest text that reads back exactly
  return std::string(buf, r.ptr);
}

}  // namespace

nlohmann::json result_json(const study::Study& st, DesignModel& model, const OptimizeResult& res) {
  using nlohmann::json;
  const DesignSpec& spec = model.spec();
  auto vec = [](const Eigen::VectorXd& v) {
    json a = json::array();
    for (int k = 0; k < v.size(); ++k)
      a.push_back(v[k]);
    return a;
  };
  auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  json j;
  j["vacts_version"] = VACTS_VERSION;
  j["study"] = {{"file", st.file}, {"name", st.name}, {"sha256", st.sha256}};
  j["status"] = res.status;
  j["capacity_margin"] = finite_or_null(res.margin);
  j["required_set_inside"] = std::isfinite(res.margin) && res.margin >= 0.0;
  json design = json::array();
  for (int k = 0; k < model.variable_count(); ++k) {
    const DesignVariable& v = spec.variables[static_cast<std::size_t>(k)];
    design.push_back({{"path", v.path},
                      {"value", res.design.size() > k ? res.design[k] : v.initial},
                      {"lower", v.lower},
                      {"upper", v.upper},
                      {"initial", v.initial}});
  }
  j["design"] = design;
  // Every operating configuration: our evaluation and the wrench area's analysis of the same
  // System.
  json configs = json::array();
  for (int c = 0; c < model.config_count(); ++c) {
    const ConfigEvaluation& e = res.configs[static_cast<std::size_t>(c)];
    json cj;
    json vals = json::object();
    if (!spec.operating.empty()) {
      for (const auto& [p, v] : spec.operating[static_cast<std::size_t>(c)].values)
        vals[p] = v.size() == 1 ? json(v[0]) : json(v);
    }
    cj["operating"] = vals;
    cj["status"] = e.feasible ? "ok" : "infeasible";
    cj["capacity_margin"] = finite_or_null(e.capacity_margin);
    const model::System sys = model.system_at(res.design, c);
    wrench::Workspace ws(sys);
    const wrench::Analysis& a = wrench::analyze(sys, ws);
    cj["analysis"] = {{"status", wrench::to_string(a.status)},
                      {"capacity_margin", finite_or_null(a.capacity_margin)}};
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
    json quads = json::array();
    for (std::size_t q = 0; q < e.thrust_max.size(); ++q)
      quads.push_back({{"thrust_max", e.thrust_max[q]}, {"footprint", e.footprint[q]}});
    cj["quadrotors"] = quads;
    cj["min_distance"] = finite_or_null(e.min_distance);
    configs.push_back(cj);
  }
  j["operating"] = configs;
  j["active_constraints"] = res.active;
  json starts = json::array();
  for (const StartOutcome& s : res.starts) {
    starts.push_back({{"origin", s.origin},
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
  }
  j["starts"] = starts;
  j["best_start"] = res.best;
  j["global"] = {{"algorithm", optimize::to_string(spec.global.algorithm)},
                 {"status", res.global.status},
                 {"evaluations", res.global.evaluations},
                 {"seconds", res.global.seconds},
                 {"starts", spec.global.starts}};
  j["ipopt"] = {{"tol", spec.ipopt.tol},
                {"max_iter", spec.ipopt.max_iter},
                {"hessian_approximation", "limited-memory"}};
  int iters = 0, fe = 0, ge = 0;
  for (const StartOutcome& s : res.starts) {
    iters += s.ipopt.iterations;
    fe += s.ipopt.f_evaluations;
    ge += s.ipopt.g_evaluations;
  }
  j["iterations"] = iters;
  j["evaluations"] = {{"global", res.global.evaluations}, {"ipopt_f", fe}, {"ipopt_g", ge}};
  j["seconds"] = res.seconds;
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
  if (res.design.size() == model.variable_count()) {
    model::System best = spec.base;
    for (int k = 0; k < model.variable_count(); ++k)
      spec.variables[static_cast<std::size_t>(k)].set(best, res.design[k]);
    j["system"] = study::system_json(best);
  }
  return j;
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
    o << "configuration " << c;
    if (!spec.operating.empty()) {
      for (const auto& [p, v] : spec.operating[static_cast<std::size_t>(c)].values) {
        o << ' ' << p << '=';
        for (std::size_t i = 0; i < v.size(); ++i)
          o << (i ? "," : "") << num(v[i]);
      }
    }
    o << ": gamma " << num(e.capacity_margin) << " N, limits";
    for (const std::string& l : e.limit)
      o << ' ' << l;
    o << '\n';
  }
  if (!res.active.empty()) {
    o << "active:";
    for (const std::string& a : res.active)
      o << "\n  " << a;
    o << '\n';
  }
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

nlohmann::json result_json(const study::Study& st, const optimize::FreeModel& model,
                           const optimize::FreeResult& res) {
  using nlohmann::json;
  const DesignSpec& spec = model.spec();
  auto vec = [](const Eigen::VectorXd& v) {
    json a = json::array();
    for (int k = 0; k < v.size(); ++k)
      a.push_back(v[k]);
    return a;
  };
  auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  json j;
  j["vacts_version"] = VACTS_VERSION;
  j["study"] = {{"file", st.file}, {"name", st.name}, {"sha256", st.sha256}};
  j["status"] = res.status;
  j["method"] = res.formulation.method;
  j["method_reason"] = res.formulation.reason;
  j["capacity_margin"] = finite_or_null(res.margin);
  j["required_set_inside"] = std::isfinite(res.margin) && res.margin >= 0.0;
  json design = json::array();
  for (int k = 0; k < model.variable_count(); ++k) {
    const DesignVariable& v = spec.variables[static_cast<std::size_t>(k)];
    design.push_back({{"path", v.path},
                      {"value", res.design.size() > k ? res.design[k] : v.initial},
                      {"lower", v.lower},
                      {"upper", v.upper},
                      {"initial", v.initial}});
  }
  j["design"] = design;
  json configs = json::array();
  for (std::size_t c = 0; c < res.configs.size(); ++c) {
    const optimize::FreeConfig& e = res.configs[c];
    json cj;
    json vals = json::object();
    if (!spec.operating.empty()) {
      for (const auto& [p, v] : spec.operating[c].values)
        vals[p] = v.size() == 1 ? json(v[0]) : json(v);
    }
    cj["operating"] = vals;
    cj["status"] = model.closure_enforced() && e.closure_gap > optimize::kClosureTolerance
                       ? "not_closed"
                       : wrench::to_string(e.status);
    cj["capacity_margin"] = finite_or_null(e.capacity_margin);
    cj["closure_gap"] = e.closure_gap;
    json cables = json::array();
    for (std::size_t i = 0; i < e.tension_max.size(); ++i) {
      cables.push_back({{"tension_min", e.tension_min[i]},
                        {"tension_max", e.tension_max[i]},
                        {"limit", e.limit[i]}});
    }
    cj["cables"] = cables;
    json quads = json::array();
    for (std::size_t q = 0; q < e.thrust_max.size(); ++q)
      quads.push_back({{"thrust_max", e.thrust_max[q]}, {"footprint", e.footprint[q]}});
    cj["quadrotors"] = quads;
    cj["min_distance"] = finite_or_null(e.min_distance);
    configs.push_back(cj);
  }
  j["operating"] = configs;
  j["worst_configuration"] = res.worst_config;
  j["active_constraints"] = res.active;
  json starts = json::array();
  int evals = 0;
  for (const optimize::FreeStart& s : res.starts) {
    evals += s.evaluations;
    starts.push_back({{"origin", s.origin},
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
  j["starts"] = starts;
  j["best_start"] = res.best;
  j["global"] = {{"algorithm", optimize::to_string(spec.global.algorithm)},
                 {"status", res.global.status},
                 {"evaluations", res.global.evaluations},
                 {"seconds", res.global.seconds},
                 {"starts", spec.global.starts}};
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
  j["seconds"] = res.seconds;
  j["formulation"] =
      "maximise min over operating configurations of gamma = wrench::analyze's capacity margin "
      "(docs/model.md §5), side constraints as the exact penalty 1e3 x violation, infeasible or "
      "unclosed geometry scored 1e6; NLopt global search, then a derivative-free local method "
      "in the unit box (docs/optimize.md, docs/model.md §12b)";
  if (res.design.size() == model.variable_count()) {
    model::System best = spec.base;
    for (int k = 0; k < model.variable_count(); ++k)
      spec.variables[static_cast<std::size_t>(k)].set(best, res.design[k]);
    j["system"] = study::system_json(best);
  }
  return j;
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
    o << (static_cast<int>(c) == res.worst_config ? "* " : "") << "configuration " << c;
    if (!spec.operating.empty()) {
      for (const auto& [p, v] : spec.operating[c].values) {
        o << ' ' << p << '=';
        for (std::size_t i = 0; i < v.size(); ++i)
          o << (i ? "," : "") << num(v[i]);
      }
    }
    o << ": gamma " << num(e.capacity_margin) << ", limits";
    for (const std::string& l : e.limit)
      o << ' ' << l;
    o << '\n';
  }
  if (!res.active.empty()) {
    o << "active:";
    for (const std::string& a : res.active)
      o << "\n  " << a;
    o << '\n';
  }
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

}  // namespace vacts::io
