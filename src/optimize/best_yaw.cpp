// Best yaw per configuration (docs/model.md §12b): joint coarse grid, joint SBPLX from its best
// points, coordinate-wise grids that confirm the result (or restart the local search).
#include "vacts/optimize/best_yaw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlopt.hpp>
#include <numbers>
#include <utility>
#include <vector>

namespace vacts::optimize {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// psi wrapped into [-pi, pi).
double wrap(double psi) {
  double w = std::fmod(psi + std::numbers::pi, kTwoPi);
  if (w < 0) w += kTwoPi;
  return w - std::numbers::pi;
}

}  // namespace

BestYaw best_yaw(const model::System& sys, model::System& scratch, wrench::Workspace& ws,
                 const BestYawSettings& set) {
  BestYaw out;
  scratch = sys;
  const int n = sys.n();
  out.yaw.resize(static_cast<std::size_t>(n));
  // gamma at the yaws in scratch; -inf (infeasible) compares below every finite margin.
  auto gamma = [&]() {
    ++out.analyses;
    const wrench::Analysis& a = wrench::analyze(scratch, ws);
    return a.status == wrench::Status::ok ? a.capacity_margin : -model::kInf;
  };
  double best = gamma();
  out.margin_at_start = best;
  for (int j = 0; j < n; ++j)
    out.yaw[static_cast<std::size_t>(j)] = wrap(sys.quadrotors[static_cast<std::size_t>(j)].yaw);

  // 1. Joint coarse grid (odometer order over the n yaws); keep the `local_starts` best points.
  std::vector<std::pair<double, std::vector<double>>> top;  // (gamma, yaws), best first
  top.emplace_back(best, out.yaw);
  const double total = std::pow(static_cast<double>(set.joint_grid), n);
  if (n > 0 && set.joint_grid > 1 && total <= set.joint_budget) {
    std::vector<int> idx(static_cast<std::size_t>(n), 0);
    std::vector<double> y(static_cast<std::size_t>(n));
    const double hj = kTwoPi / set.joint_grid;
    for (auto k = static_cast<std::int64_t>(total); k-- > 0;) {
      for (int j = 0; j < n; ++j) {
        y[static_cast<std::size_t>(j)] = -std::numbers::pi + hj * idx[static_cast<std::size_t>(j)];
        scratch.quadrotors[static_cast<std::size_t>(j)].yaw = y[static_cast<std::size_t>(j)];
      }
      const double g = gamma();
      if (static_cast<int>(top.size()) < set.local_starts || g > top.back().first) {
        if (static_cast<int>(top.size()) >= set.local_starts) top.pop_back();
        auto at = std::find_if(top.begin(), top.end(), [g](const auto& t) { return g > t.first; });
        top.insert(at, {g, y});
      }
      for (int j = 0; j < n && ++idx[static_cast<std::size_t>(j)] == set.joint_grid; ++j)
        idx[static_cast<std::size_t>(j)] = 0;
    }
  }

  // 2. A joint derivative-free local search (NLopt SBPLX: the margin has kinks where the limiting
  // facet changes, at which coordinate ascent stalls) from each kept grid point; yaws unbounded
  // (gamma is periodic), wrapped at the end.
  std::vector<double> bestyaw = top.front().second;
  best = top.front().first;
  auto local = [&](std::vector<double> y0) {
    nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n));
    opt.set_maxeval(set.local_evaluations);
    opt.set_xtol_abs(1e-7);
    opt.set_initial_step(kTwoPi / set.joint_grid / 4);
    struct Ctx {
      model::System* s;
      decltype(gamma)* g;
    } ctx{&scratch, &gamma};
    opt.set_max_objective(
        [](unsigned nn, const double* y, double*, void* data) {
          auto* c = static_cast<Ctx*>(data);
          for (unsigned j = 0; j < nn; ++j)
            c->s->quadrotors[j].yaw = y[j];
          const double g = (*c->g)();
          return std::isfinite(g) ? g : -1e300;
        },
        &ctx);
    double f = 0.0;
    try {
      opt.optimize(y0, f);
    } catch (const std::exception&) {
      // roundoff or forced stop: y0 holds the last point; its value is re-evaluated below
    }
    for (int j = 0; j < n; ++j)
      scratch.quadrotors[static_cast<std::size_t>(j)].yaw = y0[static_cast<std::size_t>(j)];
    const double g = gamma();
    if (g > best) {
      best = g;
      bestyaw = y0;
    }
  };
  if (n > 0) {
    for (const auto& t : top)
      local(t.second);
  }

  // 3. Coordinate-wise 1-D grids at the best point: each either confirms the coordinate (no grid
  // value is better) and gives the slope estimate, or finds a better yaw, from which the local
  // search restarts.
  const double h = kTwoPi / set.grid;
  for (out.sweeps = 0; out.sweeps < set.max_sweeps;) {
    ++out.sweeps;
    for (int j = 0; j < n; ++j)
      scratch.quadrotors[static_cast<std::size_t>(j)].yaw = bestyaw[static_cast<std::size_t>(j)];
    double lip = 0.0;
    bool improved = false;
    for (int j = 0; j < n && !improved; ++j) {
      double& psi = scratch.quadrotors[static_cast<std::size_t>(j)].yaw;
      const double keep = psi;
      double first = 0.0, prev = 0.0;
      for (int k = 0; k < set.grid; ++k) {
        psi = keep + h * k;  // the grid starts at the current yaw: its own value is k = 0
        const double g = gamma();
        if (k == 0) first = g;
        if (k > 0 && std::isfinite(g) && std::isfinite(prev))
          lip = std::max(lip, std::abs(g - prev) / h);
        prev = g;
        if (g > best + set.tolerance) {
          best = g;
          bestyaw[static_cast<std::size_t>(j)] = psi;
          improved = true;
        }
      }
      if (std::isfinite(first) && std::isfinite(prev))
        lip = std::max(lip, std::abs(first - prev) / h);  // periodic neighbour
      psi = bestyaw[static_cast<std::size_t>(j)];
    }
    out.lipschitz_estimate = lip;
    if (!improved) break;
    local(bestyaw);
  }
  for (int j = 0; j < n; ++j) {
    scratch.quadrotors[static_cast<std::size_t>(j)].yaw =
        wrap(bestyaw[static_cast<std::size_t>(j)]);
  }
  for (int j = 0; j < n; ++j)
    out.yaw[static_cast<std::size_t>(j)] = scratch.quadrotors[static_cast<std::size_t>(j)].yaw;
  // The final analysis at the reported yaws: its status and margin are what a row reports.
  ++out.analyses;
  const wrench::Analysis& a = wrench::analyze(scratch, ws);
  out.status = a.status;
  out.capacity_margin = a.status == wrench::Status::ok ? a.capacity_margin : -model::kInf;
  out.gap_bound = out.lipschitz_estimate * h / 2.0;
  return out;
}

}  // namespace vacts::optimize
