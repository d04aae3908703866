#pragma once
// Bracketing of the feasibility boundaries of a tension space (docs/model.md §5, §11): the root
// searches that refine a sampled or certified sign change to the tension tolerance. Internal to
// the tension-space code (tension_interval.cpp, tension_space.cpp).

#include <algorithm>
#include <cmath>
#include <limits>

#include "vacts/wrench/tension_space.hpp"

namespace vacts::wrench::detail {

/// The slacks of point i of a kernel's output (constraint-major, kBatch points per constraint).
inline void copy_point(const double* all, int i, int count, double* out) {
  for (int k = 0; k < count; ++k)
    out[k] = all[k * SingleCableFeasibility::kBatch + i];
}

/// Safeguarded Illinois iteration on a bracket [a feasible (fa >= 0), b infeasible (fb < 0)] of a
/// scalar function h; returns the feasible end once |b - a| <= tol (and the infeasible one in
/// *b_end when given). Regula falsi alone can keep one
/// end fixed for ever, so (i) the Illinois rule halves the stale end's value, (ii) every step keeps
/// at least tol/2 from both ends (so the far end moves once the root is found), and (iii) a
/// bisection is forced when three steps did not halve the bracket.
template <class H>
double refine_boundary(H&& h, double a, double fa, double b, double fb, double tol, int& evals,
                       double* b_end = nullptr) {
  int side = 0, since = 0;
  double width_ref = std::abs(b - a);
  for (int iter = 0; iter < 200 && std::abs(b - a) > tol; ++iter) {
    const double lo = std::min(a, b), hi = std::max(a, b);
    double c;
    if (since >= 3) {
      c = 0.5 * (a + b);
      since = 0;
      width_ref = std::abs(b - a);
    } else {
      c = (a * fb - b * fa) / (fb - fa);
      if (!(c > lo && c < hi)) c = 0.5 * (a + b);
    }
    c = std::clamp(c, lo + 0.5 * tol, hi - 0.5 * tol);
    const double fc = h(c);
    ++evals;
    if (fc >= 0.0) {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    } else {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    }
    if (std::abs(b - a) <= 0.5 * width_ref) {
      since = 0;
      width_ref = std::abs(b - a);
    } else {
      ++since;
    }
  }
  if (b_end != nullptr) *b_end = b;
  return a;
}

/// A point of the scan with every slack: the refinement needs the slack of the constraint that
/// turns out active at both ends of a bracket.
struct Sample {
  double t = 0.0;
  double h = 0.0;
  int arg = 0;
  double s[9] = {};
};

/// Sample k of a scan batch: its tension ts[k] (N), feasibility h = hs[k], violated constraint
/// args[k], and its `count` slacks from the kernel's constraint-major output `all`.
inline Sample batch_sample(const double* ts, const double* hs, const int* args, const double* all,
                           int k, int count) {
  Sample smp;
  smp.t = ts[k];
  smp.h = hs[k];
  smp.arg = args[k];
  copy_point(all, k, count, smp.s);
  return smp;
}

/// The feasibility boundary between a feasible sample `a` (h >= 0) and an infeasible one `b`
/// (h < 0), to |b - a| <= tol; returns the feasible end, and in b_arg the constraint violated at
/// the infeasible end.
///
/// h = min_k g_k has kinks where the minimising constraint changes, and regula falsi on h itself
/// ends in bisection-like steps (13 evaluations per boundary on the case study). Here secant steps
/// run on the single constraint g_k violated at b, a smooth function, so the root estimate
/// converges superlinearly (the first estimate may come from the caller's interpolation of the
/// scan); once the estimated error is below tol/10, the pair of points a quarter tolerance either
/// side of the estimate, evaluated as one vector, closes the bracket (4 evaluations, 3 of them
/// sequential, per boundary on the case study). Every point is still classified by h: if another
/// constraint j is violated first (g_k(c) >= 0 but h(c) < 0) the bracket shrinks to [a, c] and the
/// iteration continues on g_j. So the returned point is always h-feasible and within tol of an
/// h-infeasible point, the guarantee of refine_boundary. Safeguard: a bisection whenever the secant
/// leaves the bracket or three steps did not halve it.
double refine_active(const SingleCableFeasibility& hc, const Sample& a0, const Sample& b0,
                     double tol, int& evals, int* b_arg,
                     double guess = std::numeric_limits<double>::quiet_NaN());

/// refine_active as a resumable iteration, so that several boundaries (of different quadrotors)
/// can advance together, their evaluations in one vector (FeasibilityLanes): `plan` names the
/// next points (1, or the closing pair), the caller evaluates them with SingleCableFeasibility's
/// slacks and passes them to `absorb`, until `plan` returns 0. refine_active is this loop with one
/// scalar (or paired) evaluation per step, so both give the same points and the same result.
class ActiveRefinement {
 public:
  /// The bracket [a0 feasible, b0 infeasible] (N) to `tol` (N); `guess`: the first estimate, or
  /// NaN. `pair_first` (continuation, docs/model.md §11b: `guess` extrapolated from the previous
  /// rows' boundaries, usually within tol/4): the first step is the closing pair around `guess`,
  /// and should it miss, the second is the closing pair around the secant root of those two
  /// points (tol/2 apart, so that root is as close as the slack's rounding allows); then the
  /// iteration goes on as without.
  void start(const Sample& a0, const Sample& b0, double tol, double guess, bool pair_first = false);
  /// The next points to evaluate into y[0..n) (N); returns n = 1 or 2, or 0 when converged.
  int plan(double* y);
  /// The points of the last `plan`, evaluated (t, h, arg, every slack), in the same order.
  void absorb(const Sample* p);
  /// The feasible end (N), and the constraint violated at the infeasible end.
  [[nodiscard]] double result() const { return a_.t; }
  [[nodiscard]] int arg_b() const { return arg_b_; }
  /// The best estimate of the boundary (N): the secant root of the last closing pair on the
  /// active constraint (far closer than tol), else the feasible end. Continuation keeps it.
  [[nodiscard]] double estimate() const { return std::isfinite(estimate_) ? estimate_ : a_.t; }
  /// The iteration's steps so far (sequential evaluations: a pair counts once).
  [[nodiscard]] int steps() const { return iter_; }

 private:
  void file(const Sample& p);
  Sample a_;
  double b_ = 0.0;
  int k_ = 0, arg_b_ = 0;
  double x0_ = 0.0, g0_ = 0.0, x1_ = 0.0, g1_ = 0.0;  // the secant pair, on g_k
  double tol_ = 0.0, guess_ = 0.0, width_ref_ = 0.0;
  double estimate_ = 0.0;
  int since_ = 0, iter_ = 0;
  bool pair_ = false, pair_first_ = false;
};

/// First estimate of where constraint c crosses zero between samples k-1 and k of a batch: the
/// inverse cubic (Lagrange in g) through samples k-2..k+1 (as many as the batch has, at least 3),
/// when g_c is strictly monotone over them; NaN otherwise. g_c is smooth, so this is ~100 times
/// closer than the secant through the two bracketing samples and saves one of the refinement's
/// sequential evaluations.
double interpolated_root(const double* ts, const double* all, int nb, int k, int c);

}  // namespace vacts::wrench::detail
