// The optimisation pipeline of `vacts optimize` (include/vacts/optimize/design.hpp,
// docs/optimize.md): global derivative-free stage, Ipopt from the initial point and from each
// global start, the best feasible design and its active constraints.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "vacts/optimize/design.hpp"

namespace vacts::optimize {

namespace {

double min_margin(const std::vector<ConfigEvaluation>& ev) {
  double g = model::kInf;
  for (const ConfigEvaluation& e : ev)
    g = std::min(g, e.feasible ? e.capacity_margin : -model::kInf);
  return g;
}

}  // namespace

OptimizeResult optimize(DesignModel& model) {
  const auto t0 = std::chrono::steady_clock::now();
  OptimizeResult res;
  const DesignSpec& spec = model.spec();
  const int nx = model.variable_count();
  const std::vector<std::string>& names = model.constraint_names();
  auto is_margin_row = [&](int r) {
    return names[static_cast<std::size_t>(r)].find(" margin ") != std::string::npos;
  };

  Eigen::VectorXd lower(nx), upper(nx), x_init(nx);
  for (int k = 0; k < nx; ++k) {
    lower[k] = spec.variables[static_cast<std::size_t>(k)].lower;
    upper[k] = spec.variables[static_cast<std::size_t>(k)].upper;
    x_init[k] = std::clamp(spec.variables[static_cast<std::size_t>(k)].initial, lower[k], upper[k]);
  }
  std::vector<ConfigEvaluation> ev;
  Eigen::VectorXd g;
  // Largest violation of the side (non-margin) rows at design x.
  auto violation = [&](const Eigen::VectorXd& x) -> double {
    if (!model.constraints(x, 0.0, g, nullptr)) return model::kInf;
    double worst = 0.0;
    for (int r = 0; r < g.size(); ++r)
      if (!is_margin_row(r)) worst = std::max(worst, g[r]);
    return worst;
  };

  // Global stage: minimise -gamma_min + 1e3 * violation (finite everywhere: 1e6 where T is empty).
  std::vector<std::pair<std::string, Eigen::VectorXd>> starts;
  starts.emplace_back("initial", x_init);
  if (spec.global.algorithm != GlobalAlgorithm::none) {
    auto merit = [&](const Eigen::VectorXd& x) -> double {
      if (!model.evaluate(x, ev)) return 1e6;
      const double gm = min_margin(ev);
      if (!std::isfinite(gm)) return 1e6;
      return -gm + 1e3 * violation(x);
    };
    res.global = global_search(merit, lower, upper, spec.global);
    for (std::size_t k = 0; k < res.global.starts.size(); ++k) {
      const Eigen::VectorXd& xs = res.global.starts[k].x;
      bool dup = false;
      for (const auto& [o, x] : starts)
        if ((x - xs).cwiseAbs().maxCoeff() <= 1e-12) dup = true;
      if (!dup) starts.emplace_back("global #" + std::to_string(k), xs);
    }
  }

  EpigraphProblem problem(model);
  for (const auto& [origin, xs] : starts) {
    StartOutcome so;
    so.origin = origin;
    so.start = xs;
    model.evaluate(xs, ev);
    so.start_margin = min_margin(ev);
    const double s0 = std::isfinite(so.start_margin) ? so.start_margin : 0.0;
    IpoptSettings st = spec.ipopt;
    st.bound_push_small = origin != "initial";
    // Tension variables start at the true intervals of the start design (0 where empty).
    const int m = spec.base.m();
    Eigen::VectorXd tau0 = Eigen::VectorXd::Zero(model.tension_variable_count());
    for (int c = 0; c < model.config_count(); ++c) {
      for (int i = 0; i < m; ++i) {
        const ConfigEvaluation& e = ev[static_cast<std::size_t>(c)];
        if (e.tension_max.size() != static_cast<std::size_t>(m)) continue;
        tau0[c * 2 * m + i] = std::max(0.0, e.tension_min[i]);
        tau0[c * 2 * m + m + i] = std::max(0.0, e.tension_max[i]);
      }
    }
    so.ipopt = solve_ipopt(problem, problem.scaled(xs, s0, tau0), st);
    so.design = problem.design(so.ipopt.x);
    // Record the history in file units: the design and s (the tension variables are left out).
    for (IterationRecord& rec : so.ipopt.history) {
      if (rec.x.size() == problem.n()) {
        const double s = rec.x[nx];
        rec.x = problem.design(rec.x);
        rec.x.conservativeResize(nx + 1);
        rec.x[nx] = s;
      }
    }
    const bool ok = model.evaluate(so.design, ev);
    so.margin = ok ? min_margin(ev) : -model::kInf;
    so.max_violation = violation(so.design);
    so.feasible = ok && std::isfinite(so.margin) && so.max_violation <= 1e-6;
    res.starts.push_back(std::move(so));
  }

  // Best: the feasible outcome with the largest margin; none feasible: the least violation.
  for (int k = 0; k < static_cast<int>(res.starts.size()); ++k) {
    const StartOutcome& s = res.starts[static_cast<std::size_t>(k)];
    if (res.best < 0) {
      res.best = k;
      continue;
    }
    const StartOutcome& b = res.starts[static_cast<std::size_t>(res.best)];
    if (s.feasible != b.feasible) {
      if (s.feasible) res.best = k;
    } else if (s.feasible ? s.margin > b.margin : s.max_violation < b.max_violation) {
      res.best = k;
    }
  }
  const StartOutcome& best = res.starts[static_cast<std::size_t>(res.best)];
  res.design = best.design;
  res.margin = best.margin;
  model.evaluate(res.design, res.configs);
  if (!best.feasible) {
    res.status = "infeasible";
  } else {
    res.status = best.ipopt.converged ? "optimal" : "not_converged";
  }

  // Active constraints at the best design.
  if (model.constraints(res.design, res.margin, g, nullptr)) {
    for (int r = 0; r < g.size(); ++r) {
      if (is_margin_row(r)) {
        // Active facet: its own margin equals the optimum (g_r = s|N| - slack = 0).
        if (g[r] > -1e-6 * std::max(1.0, std::abs(res.margin)))
          res.active.push_back(names[static_cast<std::size_t>(r)]);
      } else if (g[r] > -1e-6) {
        res.active.push_back(names[static_cast<std::size_t>(r)]);
      }
    }
  }
  for (int k = 0; k < nx; ++k) {
    const double span = upper[k] - lower[k];
    const std::string& p = spec.variables[static_cast<std::size_t>(k)].path;
    if (res.design[k] <= lower[k] + 1e-7 * span) {
      res.active.push_back(p + " at lower bound");
    } else if (res.design[k] >= upper[k] - 1e-7 * span) {
      res.active.push_back(p + " at upper bound");
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace vacts::optimize
