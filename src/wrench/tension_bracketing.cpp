// Bracketing of the feasibility boundaries of a tension space (docs/model.md §5, §11).
#include "vacts/wrench/tension_bracketing.hpp"

#include <cstddef>

namespace vacts::wrench::detail {

double refine_active(const SingleCableFeasibility& hc, const Sample& a0, const Sample& b0,
                     double tol, int& evals, int* b_arg, double guess) {
  Sample a = a0;
  double b = b0.t;
  int k = b0.arg, arg_b = b0.arg;
  double x0 = a.t, g0 = a.s[k], x1 = b, g1 = b0.s[k];  // the secant pair, on g_k
  Sample c;
  // Files an evaluated point into the bracket (a feasible, b infeasible) and the secant pair.
  const auto file = [&](const Sample& p) {
    if (p.h >= 0.0) {
      a = p;
    } else if (p.s[k] < 0.0) {
      b = p.t;
      arg_b = p.arg;
    } else {  // another constraint is violated before g_k's root: continue on it, on [a, p]
      b = p.t;
      k = arg_b = p.arg;
      x0 = a.t;
      g0 = a.s[k];
      x1 = p.t;
      g1 = p.s[k];
      return;
    }
    x0 = x1;
    g0 = g1;
    x1 = p.t;
    g1 = p.s[k];
  };
  const auto classify = [&](double x) {
    c.t = x;
    c.h = hc.slacks(x, c.s, c.arg);
    ++evals;
    file(c);
  };
  double width_ref = std::abs(b - a.t);
  int since = 0;
  for (int iter = 0; iter < 200 && std::abs(b - a.t) > tol; ++iter) {
    const double lo = std::min(a.t, b), hi = std::max(a.t, b);
    double x = g1 != g0 ? x1 - g1 * (x1 - x0) / (g1 - g0) : lo - 1.0;
    if (iter == 0 && guess > lo && guess < hi) x = guess;  // the caller's interpolated root
    // Once both points of the secant pair are near the root (from the third step on), the steps
    // shrink superlinearly and |x - x1|^2 / |x1 - x0| estimates the error of x.
    const double step = std::abs(x - x1);
    const bool converged =
        step <= 0.5 * tol || (iter >= 2 && step * step <= 0.1 * tol * std::abs(x1 - x0));
    if (since >= 3 || !(x > lo && x < hi)) {
      since = 0;
      width_ref = hi - lo;
      classify(0.5 * (lo + hi));
    } else if (converged) {
      // Converged: the two points a quarter tolerance either side of the estimate, evaluated
      // together (one vector evaluation), close the bracket to <= 0.5 tol.
      const double dir = b > a.t ? 1.0 : -1.0;  // from the feasible end towards the infeasible
      const double y[2] = {std::clamp(x - dir * 0.25 * tol, lo + 0.125 * tol, hi - 0.125 * tol),
                           std::clamp(x + dir * 0.25 * tol, lo + 0.125 * tol, hi - 0.125 * tol)};
      Sample p[2];
      hc.slacks2(y, p[0].s, p[1].s, p[0].h, p[1].h, p[0].arg, p[1].arg);
      evals += 2;
      p[0].t = y[0];
      p[1].t = y[1];
      // Each point only where it still shrinks the bracket (p[0] may have moved an end past p[1]).
      for (const Sample& pt : p)
        if (pt.t > std::min(a.t, b) && pt.t < std::max(a.t, b)) file(pt);
    } else {
      classify(x);
    }
    if (std::abs(b - a.t) <= 0.5 * width_ref) {
      since = 0;
      width_ref = std::abs(b - a.t);
    } else {
      ++since;
    }
  }
  if (b_arg) *b_arg = arg_b;
  return a.t;
}

double interpolated_root(const double* ts, const double* all, int nb, int k, int c) {
  constexpr int B = SingleCableFeasibility::kBatch;
  const int first = std::max(0, k - 2), last = std::min(nb - 1, k + 1);
  if (k < 1 || last - first < 2) return std::numeric_limits<double>::quiet_NaN();
  const double* g = all + static_cast<std::ptrdiff_t>(c) * B;
  const bool up = g[k] > g[k - 1];
  for (int i = first; i < last; ++i) {
    if (up ? !(g[i + 1] > g[i]) : !(g[i + 1] < g[i]))
      return std::numeric_limits<double>::quiet_NaN();
  }
  double t = 0.0;
  for (int i = first; i <= last; ++i) {
    double w = 1.0;
    for (int j = first; j <= last; ++j)
      if (j != i) w *= (0.0 - g[j]) / (g[i] - g[j]);
    t += w * ts[i];
  }
  return t;
}

}  // namespace vacts::wrench::detail
