// The `optimize:` section of a study (docs/optimize.md) and the optimiser's outputs:
// optimum.json, history.csv and the stdout summary.
#include "vacts/optimize/study_section.hpp"

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "vacts/io/text.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/values.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::optimize {

namespace {

using study::Range;
using study::Reader;

std::string num(double x) {
  return io::shortest_text(x);  // shortest text that reads back exactly; inf, -inf, nan
}

void check_value(const study::PathRef& ref, double v, const Reader& at, const std::string& key) {
  const std::string why = ref.check ? ref.check(v) : std::string();
  if (!why.empty()) at.fail(key, ref.path + " = " + num(v) + ": " + why);
}

}  // namespace

DesignSpec read_spec(const study::Study& st) {
  DesignSpec spec;
  spec.name = st.name;
  spec.base = st.system;
  Reader r(st.optimize, "optimize", st.file);
  if (r.is_null()) {
    r.fail(
        "the study has no 'optimize:' section; expected one with at least 'variables' "
        "(see docs/optimize.md)");
  }
  r.expect_map();

  // Design variables.
  const std::vector<Reader> vars = r.list("variables", 1, kMaxDesignVariables);
  for (const Reader& v : vars) {
    v.expect_map();
    const std::string path = v.string("path");
    study::PathRef ref = study::compile_path(st, path, v.where("path"));
    if (ref.width != 1) {
      std::string msg = "'" + path + "' is a 3-vector; a design variable is one number: use '";
      msg.append(path)
          .append("[0]', '")
          .append(path)
          .append("[1]' or '")
          .append(path)
          .append("[2]'");
      v.fail("path", msg);
    }
    const double lo = v.number("lower");
    const double hi = v.number("upper");
    if (!(lo < hi)) v.fail("upper", "expected upper > lower (" + num(lo) + "), found " + num(hi));
    check_value(ref, lo, v, "lower");
    check_value(ref, hi, v, "upper");
    double current = 0.0;
    ref.get(st.system, &current);
    const double init = v.number("initial", std::clamp(current, lo, hi), Range::closed(lo, hi));
    v.finish();
    DesignVariable dv;
    dv.path = path;
    dv.lower = lo;
    dv.upper = hi;
    dv.initial = init;
    dv.set = [set = ref.set](model::System& s, double x) { set(s, &x); };
    dv.get = [get = ref.get](const model::System& s) {
      double x = 0.0;
      get(s, &x);
      return x;
    };
    spec.variables.push_back(std::move(dv));
  }
  // Cross-field rules (e.g. thrust_min <= thrust_max) at both ends of every variable's range, the
  // others at their initial values: the rules are monotone comparisons, so the ends stand for all.
  for (std::size_t a = 0; a < spec.variables.size(); ++a) {
    for (const bool upper : {false, true}) {
      model::System probe = st.system;
      for (std::size_t b = 0; b < spec.variables.size(); ++b) {
        spec.variables[b].set(probe,
                              b != a ? spec.variables[b].initial
                                     : (upper ? spec.variables[a].upper : spec.variables[a].lower));
      }
      if (auto bad = study::validate_system(probe)) {
        vars[a].fail(upper ? "upper" : "lower",
                     spec.variables[a].path + " = " +
                         num(upper ? spec.variables[a].upper : spec.variables[a].lower) +
                         " makes the system invalid: " + bad->path + ": " + bad->message);
      }
    }
  }
  for (std::size_t a = 0; a < spec.variables.size(); ++a) {
    for (std::size_t b = a + 1; b < spec.variables.size(); ++b) {
      if (spec.variables[a].path == spec.variables[b].path) {
        vars[b].fail("path", "'" + spec.variables[b].path + "' is already design variable " +
                                 std::to_string(a));
      }
    }
  }

  // Operating set: Cartesian product of sweep-syntax axes, first axis slowest.
  struct OpAxis {
    study::PathRef ref;
    std::vector<double> values;
  };
  std::vector<OpAxis> axes;
  std::size_t total = 1;
  const std::vector<Reader> ops = r.list("operating");
  for (const Reader& o : ops) {
    o.expect_map();
    const std::string path = o.string("path");
    OpAxis ax{study::compile_path(st, path, o.where("path")), {}};
    const Reader vals = o.required("values");
    // The sweep axes' reader and formula (study/values.hpp), at most 100000 values.
    ax.values = study::read_values(vals, ax.ref.width, ax.ref.path, 100000);
    for (double x : ax.values)
      check_value(ax.ref, x, o, "values");
    o.finish();
    total *= ax.values.size() / static_cast<std::size_t>(ax.ref.width);
    if (total > kMaxOperatingPoints) {
      o.fail("values", "the operating set has more than " + std::to_string(kMaxOperatingPoints) +
                           " configurations; expected fewer (it is a product of the axes)");
    }
    axes.push_back(std::move(ax));
  }
  if (!axes.empty()) {
    for (std::size_t idx = 0; idx < total; ++idx) {
      OperatingPoint op;
      std::vector<std::pair<study::Setter, std::vector<double>>> sets;
      std::size_t rem = idx;
      for (std::size_t a = axes.size(); a-- > 0;) {  // last axis fastest
        const auto w = static_cast<std::size_t>(axes[a].ref.width);
        const std::size_t cnt = axes[a].values.size() / w;
        const std::size_t k = rem % cnt;
        rem /= cnt;
        std::vector<double> v(axes[a].values.begin() + static_cast<std::ptrdiff_t>(k * w),
                              axes[a].values.begin() + static_cast<std::ptrdiff_t>((k + 1) * w));
        op.values.insert(op.values.begin(), {axes[a].ref.path, v});
        sets.insert(sets.begin(), {axes[a].ref.set, v});
      }
      op.apply = [sets](model::System& s) {
        for (const auto& [set, v] : sets)
          set(s, v.data());
      };
      // Each configuration (with the initial design) must be a valid System.
      model::System probe = st.system;
      for (const auto& dv : spec.variables)
        dv.set(probe, dv.initial);
      op.apply(probe);
      if (auto bad = study::validate_system(probe)) {
        r.fail("operating",
               "configuration " + std::to_string(idx) + ": " + bad->path + ": " + bad->message);
      }
      spec.operating.push_back(std::move(op));
    }
  }

  // Constraints.
  const Reader c = r.map("constraints");
  spec.constraints.footprint_radius = c.number("footprint_radius", model::kInf, Range::positive());
  if (c.has("footprint_radius") && !std::isfinite(spec.constraints.footprint_radius))
    c.fail("footprint_radius", "expected a finite number > 0 (omit it for no limit)");
  spec.constraints.min_distance = c.number("min_distance", 0.0, Range::non_negative());
  static const std::regex qre(R"(^(cables|quadrotors)\[(\*|[0-9]+)\]\.([a-z_]+)$)");
  for (const Reader& b : c.list("bounds")) {
    b.expect_map();
    QuantityBound qb;
    qb.label = b.string("quantity");
    std::smatch mt;
    if (!std::regex_match(qb.label, mt, qre)) {
      b.fail("quantity",
             "expected 'cables[i].tension_min', 'cables[i].tension_max', "
             "'quadrotors[j].thrust_max' or 'quadrotors[j].footprint' (i, j an index "
             "or *), found '" +
                 qb.label + "'");
    }
    const bool cables = mt[1] == "cables";
    const std::string field = mt[3].str();
    if (cables && field == "tension_min") {
      qb.quantity = Quantity::tension_min;
    } else if (cables && field == "tension_max") {
      qb.quantity = Quantity::tension_max;
    } else if (!cables && field == "thrust_max") {
      qb.quantity = Quantity::thrust_max;
    } else if (!cables && field == "footprint") {
      qb.quantity = Quantity::footprint;
    } else {
      b.fail("quantity", "'" + field + "' is not a bounded quantity of " + std::string(mt[1]) +
                             "; expected " +
                             (cables ? "tension_min or tension_max" : "thrust_max or footprint"));
    }
    const int count = cables ? st.system.m() : st.system.n();
    if (mt[2] == "*") {
      qb.index = -1;
    } else {
      const long k = std::stol(mt[2].str());
      if (k >= count) {
        b.fail("quantity", "index " + std::to_string(k) + " out of range; the system has " +
                               std::to_string(count) + " " + std::string(mt[1]));
      }
      qb.index = static_cast<int>(k);
    }
    const auto lo = b.optional_number("min");
    const auto hi = b.optional_number("max");
    if (!lo && !hi) b.fail("expected 'min', 'max' or both");
    if (lo && hi && !(*lo <= *hi)) b.fail("max", "expected max >= min (" + num(*lo) + ")");
    qb.lower = lo ? *lo : -model::kInf;
    qb.upper = hi ? *hi : model::kInf;
    b.finish();
    spec.constraints.bounds.push_back(qb);
  }
  c.finish();

  // Solver settings.
  const Reader g = r.map("global");
  const std::string algo =
      g.choice("algorithm", {"none", "direct_l", "crs2", "halton"}, "direct_l");
  parse_global_algorithm(algo, spec.global.algorithm);
  spec.global.evaluations = static_cast<int>(g.integer("evaluations", 200, 1, 1000000));
  spec.global.starts = static_cast<int>(g.integer("starts", 4, 1, 100));
  spec.global.seed = static_cast<unsigned>(g.integer("seed", 1, 0, 4294967295LL));
  g.finish();
  const Reader ip = r.map("ipopt");
  spec.ipopt.tol = ip.number("tol", 1e-8, Range::positive());
  spec.ipopt.acceptable_tol = ip.number("acceptable_tol", 1e-6, Range::positive());
  spec.ipopt.max_iter = static_cast<int>(ip.integer("max_iter", 200, 0, 100000));
  spec.ipopt.max_cpu_time = ip.number("max_cpu_time", 60.0, Range::positive());
  ip.finish();
  r.finish();
  return spec;
}

DesignModel make_model(const study::Study& st, DesignSpec spec) {
  try {
    return DesignModel(std::move(spec));
  } catch (const std::invalid_argument& e) {
    Reader r(st.optimize, "optimize", st.file);
    std::string what = e.what();
    if (what.rfind("optimize: ", 0) == 0) what = what.substr(10);
    r.fail(what);
  }
}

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
  j["global"] = {{"algorithm", to_string(spec.global.algorithm)},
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
  o << "global " << to_string(spec.global.algorithm) << ": " << res.global.status << ", "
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

}  // namespace vacts::optimize
