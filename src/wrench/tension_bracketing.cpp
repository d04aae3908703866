// Bracketing of the feasibility boundaries of a tension space (docs/model.md §5, §11).
#include "vacts/wrench/tension_bracketing.hpp"

#include <cstddef>

namespace vacts::wrench::detail {

void ActiveRefinement::start(const Sample& a0, const Sample& b0, double tol, double guess,
                             bool pair_first) {
  a_ = a0;
  b_ = b0.t;
  k_ = arg_b_ = b0.arg;
  x0_ = a0.t;  // the secant pair, on g_k
  g0_ = a0.s[k_];
  x1_ = b0.t;
  g1_ = b0.s[k_];
  tol_ = tol;
  guess_ = guess;
  width_ref_ = std::abs(b_ - a_.t);
  since_ = 0;
  iter_ = 0;
  pair_ = false;
  pair_first_ = pair_first;
  estimate_ = std::numeric_limits<double>::quiet_NaN();
}

void ActiveRefinement::file(const Sample& p) {
  if (p.h >= 0.0) {
    a_ = p;
  } else if (p.s[k_] < 0.0) {
    b_ = p.t;
    arg_b_ = p.arg;
  } else {  // another constraint is violated before g_k's root: continue on it, on [a, p]
    b_ = p.t;
    k_ = arg_b_ = p.arg;
    x0_ = a_.t;
    g0_ = a_.s[k_];
    x1_ = p.t;
    g1_ = p.s[k_];
    return;
  }
  x0_ = x1_;
  g0_ = g1_;
  x1_ = p.t;
  g1_ = p.s[k_];
}

int ActiveRefinement::plan(double* y) {
  if (!(iter_ < 200 && std::abs(b_ - a_.t) > tol_)) return 0;
  const double tol = tol_;
  const double lo = std::min(a_.t, b_), hi = std::max(a_.t, b_);
  double x = g1_ != g0_ ? x1_ - g1_ * (x1_ - x0_) / (g1_ - g0_) : lo - 1.0;
  if (iter_ == 0 && guess_ > lo && guess_ < hi) x = guess_;  // the caller's interpolated root
  // Once both points of the secant pair are near the root (from the third step on), the steps
  // shrink superlinearly and |x - x1|^2 / |x1 - x0| estimates the error of x.
  const double step = std::abs(x - x1_);
  // Continuation: the extrapolated guess, then the secant root of the pair around it, are
  // taken as converged (steps 0 and 1); a miss costs one step, and the iteration goes on.
  const bool converged = step <= 0.5 * tol ||
                         (iter_ >= 2 && step * step <= 0.1 * tol * std::abs(x1_ - x0_)) ||
                         (pair_first_ && iter_ < 2);
  pair_ = false;
  if (since_ >= 3 || !(x > lo && x < hi)) {
    since_ = 0;
    width_ref_ = hi - lo;
    y[0] = 0.5 * (lo + hi);
    return 1;
  }
  if (converged) {
    // Converged: the two points a quarter tolerance either side of the estimate, evaluated
    // together (one vector evaluation), close the bracket to <= 0.5 tol.
    const double dir = b_ > a_.t ? 1.0 : -1.0;  // from the feasible end towards the infeasible
    y[0] = std::clamp(x - dir * 0.25 * tol, lo + 0.125 * tol, hi - 0.125 * tol);
    y[1] = std::clamp(x + dir * 0.25 * tol, lo + 0.125 * tol, hi - 0.125 * tol);
    pair_ = true;
    return 2;
  }
  y[0] = x;
  return 1;
}

void ActiveRefinement::absorb(const Sample* p) {
  if (pair_) {
    // The secant root of the pair on the active constraint: the points are tol/2 apart around
    // the boundary, so it is closer than tol by orders of magnitude (continuation keeps it).
    const double g0 = p[0].s[k_], g1 = p[1].s[k_];
    if (g0 != g1) estimate_ = p[0].t - g0 * (p[1].t - p[0].t) / (g1 - g0);
    // Each point only where it still shrinks the bracket (p[0] may have moved an end past p[1]).
    for (int i = 0; i < 2; ++i)
      if (p[i].t > std::min(a_.t, b_) && p[i].t < std::max(a_.t, b_)) file(p[i]);
    if (pair_first_ && iter_ == 0) {
      // Continuation's first pair missed: the next secant runs through its two points (on the
      // constraint now active), not through a far end of the scan's bracket.
      x0_ = p[0].t;
      g0_ = p[0].s[k_];
      x1_ = p[1].t;
      g1_ = p[1].s[k_];
    }
  } else {
    file(p[0]);
  }
  if (std::abs(b_ - a_.t) <= 0.5 * width_ref_) {
    since_ = 0;
    width_ref_ = std::abs(b_ - a_.t);
  } else {
    ++since_;
  }
  ++iter_;
}

double refine_active(const SingleCableFeasibility& hc, const Sample& a0, const Sample& b0,
                     double tol, int& evals, int* b_arg, double guess) {
  ActiveRefinement r;
  r.start(a0, b0, tol, guess);
  double y[2];
  Sample p[2];
  for (int n = r.plan(y); n > 0; n = r.plan(y)) {
    if (n == 1) {
      p[0].t = y[0];
      p[0].h = hc.slacks(y[0], p[0].s, p[0].arg);
    } else {
      hc.slacks2(y, p[0].s, p[1].s, p[0].h, p[1].h, p[0].arg, p[1].arg);
      p[0].t = y[0];
      p[1].t = y[1];
    }
    evals += n;
    r.absorb(p);
  }
  if (b_arg) *b_arg = r.arg_b();
  return r.result();
}

namespace {
/// The inverse Lagrange interpolant through the N points (g_i, t_i) at g = 0:
/// sum_i t_i prod_{j != i} (0 - g_j) / (g_i - g_j), in the order of i and of j. N is a constant,
/// so that the loops unroll, and the N (N - 1) quotients are computed two to an SSE2 division
/// (each lane correctly rounded as a scalar division is: the same quotients) before the products
/// and the sum take them in the scalar order: 12 sequential-throughput divisions were 4 % of a
/// case-study row.
template <int N>
double lagrange_root(const double* ts, const double* g) {
  using V2 = double __attribute__((vector_size(16)));
  constexpr int M = N * (N - 1);  // 6 or 12: even
  int pi[M], pj[M];               // the pairs (i, j != i), in the order of i, then of j
  int m = 0;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      if (j == i) continue;
      pi[m] = i;
      pj[m] = j;
      ++m;
    }
  }
  double q[M];
  for (int r = 0; r < M; r += 2) {
    const V2 gi = {g[pi[r]], g[pi[r + 1]]}, gj = {g[pj[r]], g[pj[r + 1]]};
    const V2 zero = {0.0, 0.0};
    const V2 qq = (zero - gj) / (gi - gj);
    q[r] = qq[0];
    q[r + 1] = qq[1];
  }
  double t = 0.0;
  m = 0;
  for (int i = 0; i < N; ++i) {
    double w = 1.0;
    for (int j = 0; j < N - 1; ++j)
      w *= q[m++];
    t += w * ts[i];
  }
  return t;
}
}  // namespace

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
  return last - first == 3 ? lagrange_root<4>(ts + first, g + first)
                           : lagrange_root<3>(ts + first, g + first);
}

}  // namespace vacts::wrench::detail
