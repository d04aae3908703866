// The derivative-free design path (docs/optimize.md, docs/model.md §12b): worst capacity margin by
// wrench::analyze over the operating set, NLopt global search, then NLopt SBPLX / BOBYQA / COBYLA.
#include "vacts/optimize/derivative_free.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlopt.hpp>
#include <stdexcept>

#include "nlopt_status.hpp"
#include "vacts/kinematics/kinematics.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/model/placement.hpp"

namespace vacts::optimize {

const char* to_string(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::sbplx:
      return "sbplx";
    case LocalAlgorithm::bobyqa:
      return "bobyqa";
    case LocalAlgorithm::cobyla:
      return "cobyla";
  }
  return "sbplx";
}

bool parse_local_algorithm(const std::string& text, LocalAlgorithm& out) {
  for (LocalAlgorithm a : {LocalAlgorithm::sbplx, LocalAlgorithm::bobyqa, LocalAlgorithm::cobyla}) {
    if (text == to_string(a)) {
      out = a;
      return true;
    }
  }
  return false;
}

Formulation choose_formulation(const DesignSpec& spec, const DerivativeFreeSettings& settings,
                               bool forced_derivative_free) {
  Formulation f;
  const model::System& s = spec.base;
  bool two = false;
  for (int j = 0; j < s.n(); ++j)
    two = two || model::cables_on(s, j) != 1;
  const std::string df = std::string("nlopt ") + to_string(spec.global.algorithm) + " + " +
                         to_string(settings.algorithm) + " (derivative-free, polygon_rays " +
                         std::to_string(settings.polygon_rays) + ")";
  if (forced_derivative_free) {
    f.method = df;
    f.reason = "requested by optimize.method: derivative_free";
  } else if (two) {
    f.method = df;
    f.reason =
        "a quadrotor holds two cables (s_j = 2): its tension set is a polygon, so the margin is "
        "not smooth in the design";
  } else if (s.payload.type != model::PayloadType::point &&
             (s.m() < 6 || !s.required.disturbance_moment.isZero())) {
    f.method = df;
    f.reason =
        "rigid payload with fewer than 6 cables or a moment disturbance box: the smooth 6-D "
        "formulation (docs/model.md §12a) does not cover it";
  } else if (s.payload.type != model::PayloadType::point) {
    f.smooth = true;
    f.method = "ipopt (smooth lifted epigraph, 6-D hyperplane shifting, exact first derivatives)";
    f.reason =
        "rigid payload with one cable per quadrotor (s_j = 1): the 6-D margin is smooth between "
        "kinks that the lifted formulation removes (docs/model.md §12a)";
  } else {
    f.smooth = true;
    f.method = "ipopt (smooth lifted epigraph, exact first derivatives)";
    f.reason =
        "point-mass payload with one cable per quadrotor (s_j = 1): the margin is smooth "
        "between kinks that the lifted formulation removes";
  }
  return f;
}

Formulation choose_formulation(const OptimizeSpec& spec) {
  return choose_formulation(spec.design, spec.free, spec.method == Method::derivative_free);
}

namespace {

nlopt::algorithm nlopt_algorithm(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::bobyqa:
      return nlopt::LN_BOBYQA;
    case LocalAlgorithm::cobyla:
      return nlopt::LN_COBYLA;
    case LocalAlgorithm::sbplx:
      break;
  }
  return nlopt::LN_SBPLX;
}

}  // namespace

double closure_gap(const model::System& sys) {
  double gap = 0.0;
  for (int j = 0; j < sys.n(); ++j) {
    int first = -1;
    model::Vec3 x0 = model::Vec3::Zero();
    for (int i = 0; i < sys.m(); ++i) {
      if (sys.cables[static_cast<std::size_t>(i)].quadrotor != j) continue;
      const model::Vec3 x = model::quadrotor_position_from_cable(sys, i);
      if (first < 0) {
        first = i;
        x0 = x;
      } else {
        gap = std::max(gap, (x - x0).norm());
      }
    }
  }
  return gap;
}

FreeModel::FreeModel(DesignSpec spec, const DerivativeFreeSettings& settings)
    : spec_(std::move(spec)), settings_(settings) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (spec_.variables.empty()) bad("optimize: at least one design variable is needed");
  for (const DesignVariable& v : spec_.variables) {
    if (!(std::isfinite(v.lower) && std::isfinite(v.upper) && v.lower < v.upper))
      bad("optimize: variable " + v.path + ": bounds must be finite with lower < upper");
  }
  if (!(settings_.polygon_rays >= 3)) bad("optimize: polygon_rays must be at least 3");
  wrench::Options opt;
  opt.polygon_rays = settings_.polygon_rays;
  const int C = spec_.operating.empty() ? 1 : static_cast<int>(spec_.operating.size());
  Eigen::VectorXd x0(variable_count());
  for (int k = 0; k < variable_count(); ++k)
    x0[k] = spec_.variables[static_cast<std::size_t>(k)].initial;
  const model::System& b = spec_.base;
  for (int c = 0; c < C; ++c) {
    model::System s = system_at(x0, c);
    if (s.m() != b.m() || s.n() != b.n() || s.payload.type != b.payload.type)
      bad("optimize: an operating configuration changes the system's shape");
    for (int i = 0; i < s.m(); ++i) {
      if (s.cables[static_cast<std::size_t>(i)].quadrotor !=
          b.cables[static_cast<std::size_t>(i)].quadrotor)
        bad("optimize: an operating configuration changes the system's shape");
    }
    work_.emplace_back(s, opt);
    sys_.push_back(std::move(s));
  }
  scratch_.resize(static_cast<std::size_t>(C));
  initial_gap_ = closure_gap(sys_.front());
  enforce_closure_ = initial_gap_ <= kClosureTolerance;
}

model::System FreeModel::system_at(const Eigen::VectorXd& x, int c) const {
  model::System s = spec_.base;
  for (int k = 0; k < x.size() && k < variable_count(); ++k)
    spec_.variables[static_cast<std::size_t>(k)].set(s, x[k]);
  if (!spec_.operating.empty() && spec_.operating[static_cast<std::size_t>(c)].apply)
    spec_.operating[static_cast<std::size_t>(c)].apply(s);
  return s;
}

double FreeModel::evaluate(const Eigen::VectorXd& x, std::vector<FreeConfig>& out) {
  out.resize(work_.size());
  double worst = model::kInf;
  for (std::size_t c = 0; c < work_.size(); ++c) {
    model::System& s = sys_[c];
    s = spec_.base;
    for (int k = 0; k < variable_count(); ++k)
      spec_.variables[static_cast<std::size_t>(k)].set(s, x[k]);
    if (!spec_.operating.empty() && spec_.operating[c].apply) spec_.operating[c].apply(s);
    FreeConfig& e = out[c];
    e.closure_gap = closure_gap(s);
    if (enforce_closure_ && e.closure_gap > kClosureTolerance) {
      // Geometry that does not close is an infeasible point: nothing to analyse.
      e.status = wrench::Status::infeasible;
      e.capacity_margin = -model::kInf;
      e.tension_min.clear();
      e.tension_max.clear();
      e.limit.clear();
      e.thrust_max.clear();
      e.footprint.clear();
      e.min_distance = model::kInf;
      worst = -model::kInf;
      continue;
    }
    const wrench::Analysis& a = wrench::analyze(s, work_[c]);
    e.status = a.status;
    e.capacity_margin = a.status == wrench::Status::ok ? a.capacity_margin : -model::kInf;
    const auto m = static_cast<std::size_t>(s.m());
    const auto n = static_cast<std::size_t>(s.n());
    e.tension_min.resize(m);
    e.tension_max.resize(m);
    e.limit.resize(m);
    for (std::size_t i = 0; i < m && i < a.cables.size(); ++i) {
      e.tension_min[i] = a.cables[i].tension_min;
      e.tension_max[i] = a.cables[i].tension_max;
      e.limit[i] = wrench::to_string(a.cables[i].limit);
    }
    e.thrust_max.resize(n);
    e.footprint.resize(n);
    std::vector<model::Vec3> pos(n);
    for (std::size_t j = 0; j < n; ++j) {
      e.thrust_max[j] = j < a.quadrotors.size() ? a.quadrotors[j].thrust_max : 0.0;
      const std::vector<int> on = model::cable_indices_on(s, static_cast<int>(j));
      pos[j] =
          on.empty() ? s.payload.position : model::quadrotor_position_from_cable(s, on.front());
      e.footprint[j] = (pos[j] - s.payload.position).head<2>().norm();
    }
    e.min_distance = model::kInf;
    for (std::size_t a1 = 0; a1 < n; ++a1) {
      for (std::size_t b1 = a1 + 1; b1 < n; ++b1)
        e.min_distance = std::min(e.min_distance, (pos[a1] - pos[b1]).norm());
    }
    const bool closed = !enforce_closure_ || e.closure_gap <= kClosureTolerance;
    worst = std::min(worst, closed ? e.capacity_margin : -model::kInf);
  }
  return worst;
}

double FreeModel::violation(const std::vector<FreeConfig>& ev) const {
  const DesignConstraints& k = spec_.constraints;
  double worst = 0.0;
  auto over = [&worst](double v) {
    if (std::isnan(v)) v = model::kInf;
    worst = std::max(worst, v);
  };
  for (const FreeConfig& e : ev) {
    if (enforce_closure_) over(e.closure_gap - kClosureTolerance);
    for (double f : e.footprint)
      over(f - k.footprint_radius);
    if (k.min_distance > 0) over(k.min_distance - e.min_distance);
    for (const QuantityBound& qb : k.bounds) {
      const std::vector<double>* v = nullptr;
      switch (qb.quantity) {
        case Quantity::tension_min:
          v = &e.tension_min;
          break;
        case Quantity::tension_max:
          v = &e.tension_max;
          break;
        case Quantity::thrust_max:
          v = &e.thrust_max;
          break;
        case Quantity::footprint:
          v = &e.footprint;
          break;
      }
      for (std::size_t i = 0; i < v->size(); ++i) {
        if (qb.index >= 0 && static_cast<std::size_t>(qb.index) != i) continue;
        if (std::isfinite(qb.lower)) over(qb.lower - (*v)[i]);
        if (std::isfinite(qb.upper)) over((*v)[i] - qb.upper);
      }
    }
  }
  return worst;
}

std::vector<std::string> FreeModel::active(const std::vector<FreeConfig>& ev) const {
  std::vector<std::string> out;
  const DesignConstraints& k = spec_.constraints;
  for (std::size_t c = 0; c < ev.size(); ++c) {
    const FreeConfig& e = ev[c];
    const std::string pre = "c" + std::to_string(c) + " ";
    if (enforce_closure_ && e.closure_gap > kClosureTolerance)
      out.push_back(pre + "closure violated");
    for (std::size_t j = 0; j < e.footprint.size(); ++j) {
      if (e.footprint[j] >= k.footprint_radius - 1e-6)
        out.push_back(pre + "footprint quadrotor " + std::to_string(j));
    }
    if (k.min_distance > 0 && e.min_distance <= k.min_distance + 1e-6)
      out.push_back(pre + "min_distance");
    for (const QuantityBound& qb : k.bounds) {
      const std::vector<double>& v = qb.quantity == Quantity::tension_min   ? e.tension_min
                                     : qb.quantity == Quantity::tension_max ? e.tension_max
                                     : qb.quantity == Quantity::thrust_max  ? e.thrust_max
                                                                            : e.footprint;
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (qb.index >= 0 && static_cast<std::size_t>(qb.index) != i) continue;
        if (std::isfinite(qb.lower) && v[i] <= qb.lower + 1e-6)
          out.push_back(pre + qb.label + " min (" + std::to_string(i) + ")");
        if (std::isfinite(qb.upper) && v[i] >= qb.upper - 1e-6)
          out.push_back(pre + qb.label + " max (" + std::to_string(i) + ")");
      }
    }
  }
  return out;
}

double FreeModel::merit(const Eigen::VectorXd& x) {
  const double g = evaluate(x, scratch_);
  const double v = violation(scratch_);
  if (!std::isfinite(g)) return 1e6 + std::min(v, 1e6);
  return -g + 1e3 * v;
}

FreeResult optimize_free(FreeModel& model, const Formulation& formulation) {
  const auto t0 = std::chrono::steady_clock::now();
  FreeResult res;
  res.formulation = formulation;
  const DesignSpec& spec = model.spec();
  const DerivativeFreeSettings& set = model.settings();
  const int nx = model.variable_count();
  Eigen::VectorXd lower(nx), upper(nx), x_init(nx);
  for (int k = 0; k < nx; ++k) {
    const DesignVariable& v = spec.variables[static_cast<std::size_t>(k)];
    lower[k] = v.lower;
    upper[k] = v.upper;
    x_init[k] = std::clamp(v.initial, v.lower, v.upper);
  }
  const Eigen::VectorXd span = upper - lower;

  std::vector<std::pair<std::string, Eigen::VectorXd>> starts;
  starts.emplace_back("initial", x_init);
  if (spec.global.algorithm != GlobalAlgorithm::none) {
    res.global = global_search([&](const Eigen::VectorXd& x) { return model.merit(x); }, lower,
                               upper, spec.global);
    for (std::size_t k = 0; k < res.global.starts.size(); ++k) {
      const Eigen::VectorXd& xs = res.global.starts[k].x;
      bool dup = false;
      for (const auto& [o, x] : starts)
        dup = dup || (x - xs).cwiseAbs().maxCoeff() <= 1e-12;
      if (!dup) starts.emplace_back("global #" + std::to_string(k), xs);
    }
  }

  std::vector<FreeConfig> ev;
  for (const auto& [origin, xs] : starts) {
    FreeStart so;
    so.origin = origin;
    so.start = xs;
    so.start_margin = model.evaluate(xs, ev);
    const auto ts = std::chrono::steady_clock::now();
    // The local method works in the unit box u = (x - lower) / span, so that one tolerance and
    // one initial step fit every variable whatever its unit.
    nlopt::opt opt(nlopt_algorithm(set.algorithm), static_cast<unsigned>(nx));
    opt.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(nx), 0.0));
    opt.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(nx), 1.0));
    opt.set_maxeval(set.evaluations);
    opt.set_xtol_abs(set.xtol);
    opt.set_ftol_abs(set.ftol);
    // A global start already sits in its basin: a smaller first step than from the initial point.
    opt.set_initial_step(origin == "initial" ? 0.1 : 0.03);
    double best_f = model::kInf;
    Eigen::VectorXd best_x = xs;
    Eigen::VectorXd x(nx);
    auto fun = [&](const std::vector<double>& u) {
      for (int k = 0; k < nx; ++k)
        x[k] = lower[k] + span[k] * std::clamp(u[static_cast<std::size_t>(k)], 0.0, 1.0);
      const double f = model.merit(x);
      Eigen::VectorXd rec(nx + 1);
      rec << x, f;
      so.history.push_back(std::move(rec));
      if (f < best_f) {
        best_f = f;
        best_x = x;
      }
      return f;
    };
    struct Ctx {
      decltype(fun)* f;
    } ctx{&fun};
    opt.set_min_objective(
        [](unsigned n, const double* u, double*, void* data) {
          auto* c = static_cast<Ctx*>(data);
          return (*c->f)(std::vector<double>(u, u + n));
        },
        &ctx);
    std::vector<double> u(static_cast<std::size_t>(nx));
    for (int k = 0; k < nx; ++k)
      u[static_cast<std::size_t>(k)] = (xs[k] - lower[k]) / span[k];
    double fopt = 0.0;
    try {
      so.status = nlopt_status_text(opt.optimize(u, fopt));
    } catch (const nlopt::roundoff_limited&) {
      so.status = "ROUNDOFF_LIMITED";
    } catch (const std::exception&) {
      so.status = "FAILURE";
    }
    so.evaluations = static_cast<int>(so.history.size());
    so.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    so.design = best_x;
    so.margin = model.evaluate(best_x, ev);
    so.max_violation = model.violation(ev);
    so.feasible = std::isfinite(so.margin) && so.max_violation <= 1e-6;
    res.starts.push_back(std::move(so));
  }

  for (int k = 0; k < static_cast<int>(res.starts.size()); ++k) {
    const FreeStart& s = res.starts[static_cast<std::size_t>(k)];
    if (res.best < 0) {
      res.best = k;
      continue;
    }
    const FreeStart& b = res.starts[static_cast<std::size_t>(res.best)];
    if (s.feasible != b.feasible) {
      if (s.feasible) res.best = k;
    } else if (s.feasible ? s.margin > b.margin : s.max_violation < b.max_violation) {
      res.best = k;
    }
  }
  // Each local solve reports the best point it evaluated (a simplex can stop at a kink), and it
  // starts at its global point, so the result is never worse than the global stage's best.
  const FreeStart& best = res.starts[static_cast<std::size_t>(res.best)];
  res.design = best.design;
  res.margin = model.evaluate(res.design, res.configs);
  if (!best.feasible) {
    res.status = "infeasible";
  } else {
    const bool stopped = best.status == "XTOL_REACHED" || best.status == "FTOL_REACHED" ||
                         best.status == "SUCCESS" || best.status == "ROUNDOFF_LIMITED";
    res.status = stopped ? "optimal" : "not_converged";
  }
  double w = model::kInf;
  for (std::size_t c = 0; c < res.configs.size(); ++c) {
    const double g = res.configs[c].capacity_margin;
    if (res.worst_config < 0 || g < w) {
      w = g;
      res.worst_config = static_cast<int>(c);
    }
  }
  res.active = model.active(res.configs);
  for (int k = 0; k < nx; ++k) {
    const std::string& p = spec.variables[static_cast<std::size_t>(k)].path;
    if (res.design[k] <= lower[k] + 1e-7 * span[k]) {
      res.active.push_back(p + " at lower bound");
    } else if (res.design[k] >= upper[k] - 1e-7 * span[k]) {
      res.active.push_back(p + " at upper bound");
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace vacts::optimize
