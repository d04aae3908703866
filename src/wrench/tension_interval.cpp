// Tension interval T of a quadrotor with one cable (docs/model.md §5, §11).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "vacts/wrench/tension_bracketing.hpp"
#include "vacts/wrench/tension_certify.hpp"
#include "vacts/wrench/tension_space.hpp"

namespace vacts::wrench {

using detail::ActiveRefinement;
using detail::copy_point;
using detail::interpolated_root;
using detail::refine_active;
using detail::Sample;

double thrust_tension_bound(const QuadStaticsModel& q) {
  const double W = q.mass * q.g0, F = 4.0 * q.f_max, vz = q.cable[0].v.z();
  const double disc = F * F - W * W * (1.0 - vz * vz);
  if (!(disc >= 0.0)) return -model::kInf;
  return -W * vz + std::sqrt(disc);
}

Limit limit_beyond(const QuadStaticsModel& q, const double* t_outside) {
  int arg = 0;
  feasibility(q, t_outside, &arg);
  return is_winch_constraint(arg) ? Limit::winch_torque : Limit::propeller;
}

namespace {

/// The scan of docs/wrench.md: samples, refined boundaries, and the search between samples when
/// none is feasible.
/// `found` (optional): receives every boundary the scan refined, in increasing order, for the
/// certification to split its range there (ScanBoundaries).
TensionInterval scan_tension_interval(const QuadStaticsModel& q, const SingleCableFeasibility& hc,
                                      const Options& options, ScanBoundaries* found) {
  if (found != nullptr) found->n = 0;
  const auto record = [found](double t) {
    if (found != nullptr && found->n < ScanBoundaries::kMax) found->t[found->n++] = t;
  };
  TensionInterval out;
  const CableStaticsT<double>& c = q.cable[0];
  const double t_thrust = thrust_tension_bound(q);
  const bool capped = c.tension_cap < t_thrust;
  const double lo = c.tension_min, hi = capped ? c.tension_cap : t_thrust;
  if (!(hi >= lo)) return out;  // empty (also when t_thrust is -inf)
  const double tol = options.tension_tolerance > 0 ? options.tension_tolerance : 1e-9;
  const int N = std::max(2, options.scan_points);

  // Scan, tracking the runs of feasible samples; only the longest run is kept, and each run's ends
  // are refined (they decide which run is the longest). The samples are evaluated kBatch at a
  // time (slacks_batch), then walked in order.
  constexpr int B = SingleCableFeasibility::kBatch;
  double best_lo = 0.0, best_hi = -1.0;
  int best_arg = -1;  // constraint violated just beyond best_hi; -1: feasible to the end
  double run_lo = 0.0;
  bool in_run = false;
  Sample last;  // the previous batch's last sample (the left neighbour of this batch's first)
  const double step = (hi - lo) / (N - 1);
  double ts[B], hs[B], all[9 * B];
  int args[B];
  const int nc = hc.count();
  // The two highest local maxima of the sampled h, each with its neighbours (for the search of a
  // piece that falls between samples when none is feasible).
  struct Peak {
    double h = -model::kInf, left = 0.0, right = 0.0;
  };
  Peak peaks[2];
  double win_t[2] = {lo, lo}, win_h[2] = {-model::kInf, -model::kInf};  // samples i-2, i-1
  const auto offer_peak = [&](double left, double h_mid, double right) {
    if (h_mid > peaks[0].h) {
      peaks[1] = peaks[0];
      peaks[0] = {h_mid, left, right};
    } else if (h_mid > peaks[1].h) {
      peaks[1] = {h_mid, left, right};
    }
  };
  const auto close_run = [&](double run_hi, int arg) {
    in_run = false;
    if (run_hi - run_lo > best_hi - best_lo) {
      best_lo = run_lo;
      best_hi = run_hi;
      best_arg = arg;
    }
  };
  for (int i0 = 0; i0 < N; i0 += B) {
    const int nb = std::min(B, N - i0);
    for (int k = 0; k < nb; ++k) {
      const int i = i0 + k;
      ts[k] = (i == N - 1) ? hi : lo + step * i;
    }
    hc.slacks_batch(ts, nb, all, hs, args);
    out.evaluations += nb;
    // Samples with their slacks are made only where a boundary is refined.
    const auto sample = [&](int k) {
      return k < 0 ? last : detail::batch_sample(ts, hs, args, all, k, nc);
    };
    static_assert(B < 32, "one bit per sample of a batch");
    std::uint32_t feasible = 0;  // bit k: sample k has h >= 0 (NaN counts as infeasible)
    for (int k = 0; k < nb; ++k)
      feasible |= static_cast<std::uint32_t>(hs[k] >= 0.0) << k;
    if (feasible == 0 && out.pieces == 0) {
      // Nothing feasible so far: track the local maxima of h, for the search below. (Once a
      // sample is feasible they are never used, so a scan with a feasible sample skips this.)
      for (int k = 0; k < nb; ++k) {
        const int i = i0 + k;
        // Sample i-1 is a local maximum if h(i-1) >= both neighbours (a missing one is -inf).
        if (i >= 1 && win_h[1] >= win_h[0] && win_h[1] >= hs[k])
          offer_peak(i >= 2 ? win_t[0] : win_t[1], win_h[1], ts[k]);
        if (i == N - 1 && hs[k] >= win_h[1]) offer_peak(win_t[1], hs[k], ts[k]);
        win_t[0] = win_t[1];
        win_h[0] = win_h[1];
        win_t[1] = ts[k];
        win_h[1] = hs[k];
      }
    }
    // Walk only the samples where feasibility changes: a run starts at a feasible sample after an
    // infeasible one (refined against it unless it is the first sample of the scan) and ends at
    // an infeasible sample after a feasible one (refined, with the interpolated first estimate).
    const std::uint32_t before = (feasible << 1) | (in_run ? 1u : 0u);
    std::uint32_t change = (feasible ^ before) & ((std::uint32_t{1} << nb) - 1);
    while (change != 0) {
      const int k = __builtin_ctz(change);
      change &= change - 1;
      if ((feasible >> k) & 1u) {
        in_run = true;
        ++out.pieces;
        if (i0 + k == 0) {
          run_lo = ts[k];
        } else {
          run_lo = refine_active(hc, sample(k), sample(k - 1), tol, out.evaluations, nullptr);
          record(run_lo);
        }
      } else {
        int arg = -1;
        const double run_hi = refine_active(hc, sample(k - 1), sample(k), tol, out.evaluations,
                                            &arg, interpolated_root(ts, all, nb, k, args[k]));
        record(run_hi);
        close_run(run_hi, arg);
      }
    }
    if (i0 + nb == N && in_run) close_run(ts[nb - 1], -1);  // feasible up to the end of the scan
    if (i0 + B < N) last = sample(nb - 1);
  }
  if (out.pieces == 0) {
    // No sample is feasible, yet a piece narrower than the spacing may lie between two samples
    // (seen with f_min close to f_max: a piece 0.6 N wide in a 10 N range). Search the highest
    // local maxima of the sampled h for a feasible point: h is a minimum of smooth constraints,
    // unimodal between the neighbours of a sampled peak, so a golden-section search converges to
    // its maximum. Stop at the first feasible point (then refine the piece's two ends against the
    // neighbours, infeasible samples), or when the bracket is below 1e-7 of the range: a piece
    // narrower than that (1e-6 N on the case study) is reported missed (docs/wrench.md).
    const double resolution = std::max(tol, 1e-7 * (hi - lo));
    for (const Peak& pk : peaks) {
      if (!(pk.h > -model::kInf) || !(pk.right > pk.left)) continue;
      constexpr double g = 0.6180339887498949;  // (sqrt(5) - 1) / 2
      double a = pk.left, b = pk.right;
      Sample x1, x2, found;
      bool feasible = false;
      const auto eval = [&](Sample& smp, double t) {
        smp.t = t;
        smp.h = hc.slacks(t, smp.s, smp.arg);
        ++out.evaluations;
        if (smp.h >= 0.0 && !feasible) {
          feasible = true;
          found = smp;
        }
      };
      eval(x1, b - g * (b - a));
      eval(x2, a + g * (b - a));
      while (!feasible && b - a > resolution) {
        if (x1.h >= x2.h) {
          b = x2.t;
          x2 = x1;
          eval(x1, b - g * (b - a));
        } else {
          a = x1.t;
          x1 = x2;
          eval(x2, a + g * (b - a));
        }
      }
      if (!feasible) continue;
      Sample left, right;
      left.t = pk.left;
      left.h = hc.slacks(left.t, left.s, left.arg);
      right.t = pk.right;
      right.h = hc.slacks(right.t, right.s, right.arg);
      out.evaluations += 2;
      // The neighbours are samples, infeasible; except at the ends of the range, where the peak's
      // own sample (also infeasible) is its neighbour.
      int arg = -1;
      out.lo = refine_active(hc, found, left, tol, out.evaluations, nullptr);
      out.hi = refine_active(hc, found, right, tol, out.evaluations, &arg);
      record(out.lo);
      record(out.hi);
      out.pieces = 1;
      out.limit = is_winch_constraint(arg) ? Limit::winch_torque : Limit::propeller;
      return out;
    }
    return out;
  }
  out.lo = best_lo;
  out.hi = best_hi;
  if (best_arg < 0) {
    // Feasible up to the end of the scan: the cable rating, or the total thrust with every
    // propeller at f_max (m_b = 0).
    out.limit = capped ? Limit::cap : Limit::propeller;
  } else {
    out.limit = is_winch_constraint(best_arg) ? Limit::winch_torque : Limit::propeller;
  }
  return out;
}

// ---- several quadrotors together (tension_intervals) -------------------------------------------

/// A quadrotor's scan in one batch (scan_points <= kBatch, no certification), its boundaries
/// refined later with the other quadrotors': the samples, and for each boundary, in the order the
/// scan walks them, its bracketing samples, first estimate and (after refine_together) result.
struct OneBatch {
  static constexpr int B = SingleCableFeasibility::kBatch;
  double ts[B], hs[B], all[9 * B];
  int args[B];
  int n = 0, nc = 9;  // samples, constraints
  bool capped = false;
  std::uint32_t feasible = 0, change = 0;
  struct Boundary {
    int feasible_k, infeasible_k;
    double guess, result;
    int arg, evals;
    bool pair_first;  // continuation: `guess` is extrapolated, its closing pair comes first
    double estimate;  // the refinement's best estimate (continuation's history)
  };
  Boundary bd[B];
  int n_bd = 0;
  std::uint32_t starts = 0;  // bit b: boundary b starts a feasible run

  [[nodiscard]] Sample sample(int k) const {
    return detail::batch_sample(ts, hs, args, all, k, nc);
  }
};

/// Continuation's first estimate of boundary b of a track (N): the polynomial through the
/// track's last rows (up to a cubic through four), extrapolated `steps` rows on (1: the next row;
/// 2: the second of a pair of rows, docs/model.md §11b); NaN without history. The sweep's axis
/// values are equally spaced along a range axis, so consecutive rows are steps of one size;
/// elsewhere the estimate is only worse, never wrong (the refinement decides).
double extrapolated(const TensionContinuation::Track& tr, int b, int steps) {
  // Lagrange weights at row `steps` of the polynomial through rows 0, -1, .., 1 - rows (the
  // newest first), by the number of rows, for 1 and 2 steps. Summed from the newest on: with one
  // step the same operations as 4 x0 - 6 x1 + 4 x2 - x3 and its shorter forms.
  static constexpr double kWeights[2][4][4] = {
      {{1, 0, 0, 0}, {2, -1, 0, 0}, {3, -3, 1, 0}, {4, -6, 4, -1}},
      {{1, 0, 0, 0}, {3, -2, 0, 0}, {6, -8, 3, 0}, {10, -20, 15, -4}}};
  if (tr.rows < 1 || tr.rows > TensionContinuation::kHistory || steps < 1 || steps > 2)
    return std::numeric_limits<double>::quiet_NaN();
  const double* x = tr.x[b];
  const double* w = kWeights[steps - 1][tr.rows - 1];
  double sum = w[0] * x[0];
  for (int h = 1; h < tr.rows; ++h)
    sum += w[h] * x[h];
  return sum;
}

/// The scan of scan_tension_interval for N <= kBatch samples: the batch, and the boundaries it
/// would refine (the same samples, the same first estimates). Returns false when the range is
/// empty or no sample is feasible (scan_tension_interval then does the whole search itself).
/// `track`: continuation's history of this quadrotor (docs/model.md §11b), or nullptr; `steps`:
/// how many rows on from the track's newest this row is.
bool scan_one_batch(const QuadStaticsModel& q, const SingleCableFeasibility& hc, int N, OneBatch& s,
                    const TensionContinuation::Track* track = nullptr, int steps = 1) {
  const CableStaticsT<double>& c = q.cable[0];
  const double t_thrust = thrust_tension_bound(q);
  s.capped = c.tension_cap < t_thrust;
  const double lo = c.tension_min, hi = s.capped ? c.tension_cap : t_thrust;
  if (!(hi >= lo)) return false;
  const double step = (hi - lo) / (N - 1);
  for (int i = 0; i < N; ++i)
    s.ts[i] = (i == N - 1) ? hi : lo + step * i;
  hc.slacks_batch(s.ts, N, s.all, s.hs, s.args);
  s.n = N;
  s.nc = hc.count();
  std::uint32_t feasible = 0;
  for (int k = 0; k < N; ++k)
    feasible |= static_cast<std::uint32_t>(s.hs[k] >= 0.0) << k;
  if (feasible == 0) return false;
  s.feasible = feasible;
  s.change = (feasible ^ (feasible << 1)) & ((std::uint32_t{1} << N) - 1);
  s.n_bd = 0;
  s.starts = 0;
  for (std::uint32_t ch = s.change; ch != 0; ch &= ch - 1) {
    const int k = __builtin_ctz(ch);
    OneBatch::Boundary& b = s.bd[s.n_bd];
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    if ((feasible >> k) & 1u) {  // a run starts: refined against the infeasible sample before
      if (k == 0) continue;
      b = {k, k - 1, nan, 0.0, 0, 0, false, nan};
      s.starts |= std::uint32_t{1} << s.n_bd;
    } else {
      b = {k - 1, k, nan, 0.0, 0, 0, false, nan};
    }
    ++s.n_bd;
  }
  // Continuation (docs/model.md §11b): where the previous rows had boundaries of the same kinds
  // in the same order, each starts from its extrapolation when that lies inside the scan's
  // bracket; a run's end otherwise from the interpolated first estimate, as without.
  const bool same = track != nullptr && track->rows > 0 && track->boundaries == s.n_bd &&
                    track->starts == s.starts;
  for (int i = 0; i < s.n_bd; ++i) {
    OneBatch::Boundary& b = s.bd[i];
    if (same) {
      const double x = extrapolated(*track, i, steps);
      const double lo = std::min(s.ts[b.feasible_k], s.ts[b.infeasible_k]);
      const double hi = std::max(s.ts[b.feasible_k], s.ts[b.infeasible_k]);
      if (x > lo && x < hi) {
        b.guess = x;
        b.pair_first = true;
        continue;
      }
    }
    if (!((s.starts >> i) & 1u))  // a run ends: refined from the interpolated first estimate
      b.guess = interpolated_root(s.ts, s.all, N, b.infeasible_k, s.args[b.infeasible_k]);
  }
  return true;
}

/// A row's boundaries into its track (continuation's history): one row more of the same shape,
/// else a new shape with this row alone.
void record_track(const OneBatch& s, TensionContinuation::Track& tr) {
  if (tr.rows > 0 && tr.boundaries == s.n_bd && tr.starts == s.starts) {
    tr.rows = std::min(tr.rows + 1, TensionContinuation::kHistory);
  } else {
    tr.boundaries = s.n_bd;
    tr.starts = s.starts;
    tr.rows = 1;
  }
  for (int b = 0; b < s.n_bd; ++b) {
    double* x = tr.x[b];
    for (int h = TensionContinuation::kHistory - 1; h > 0; --h)
      x[h] = x[h - 1];
    x[0] = s.bd[b].estimate;
  }
}

/// The walk of scan_tension_interval over the refined boundaries: pieces, the longest run, its
/// limit; the same comparisons in the same order.
TensionInterval finish_one_batch(const OneBatch& s) {
  TensionInterval out;
  out.evaluations = s.n;
  double best_lo = 0.0, best_hi = -1.0, run_lo = 0.0;
  int best_arg = -1;
  bool in_run = false;
  const auto close_run = [&](double run_hi, int arg) {
    in_run = false;
    if (run_hi - run_lo > best_hi - best_lo) {
      best_lo = run_lo;
      best_hi = run_hi;
      best_arg = arg;
    }
  };
  int next = 0;
  for (std::uint32_t ch = s.change; ch != 0; ch &= ch - 1) {
    const int k = __builtin_ctz(ch);
    if ((s.feasible >> k) & 1u) {
      in_run = true;
      ++out.pieces;
      if (k == 0) {
        run_lo = s.ts[0];
      } else {
        const OneBatch::Boundary& b = s.bd[next++];
        out.evaluations += b.evals;
        run_lo = b.result;
      }
    } else {
      const OneBatch::Boundary& b = s.bd[next++];
      out.evaluations += b.evals;
      close_run(b.result, b.arg);
    }
  }
  if (in_run) close_run(s.ts[s.n - 1], -1);  // feasible up to the end of the scan
  out.lo = best_lo;
  out.hi = best_hi;
  if (best_arg < 0) {
    out.limit = s.capped ? Limit::cap : Limit::propeller;
  } else {
    out.limit = is_winch_constraint(best_arg) ? Limit::winch_torque : Limit::propeller;
  }
  return out;
}

/// The boundaries of quadrotors 0..n) (n <= FeasibilityLanes::kConfigs, equal exit kinds),
/// refined in lockstep: each step evaluates the next point (or the closing pair) of every
/// quadrotor's current boundary in one FeasibilityLanes evaluation. Each refinement sees the
/// points and values refine_active would give it (ActiveRefinement), so its result is the same.
void refine_together(const FeasibilityLanes& lanes, const SingleCableFeasibility* const* hc,
                     OneBatch* const* sb, int n, double tol) {
  constexpr int C = FeasibilityLanes::kConfigs;
  // Per thread, not per call: both zero their members when constructed (1.4 kB a row), and
  // start() and each step write every field they read.
  thread_local ActiveRefinement it[C];
  int cur[C] = {}, np[C] = {};
  const auto start = [&](int j) {
    const OneBatch& s = *sb[j];
    const OneBatch::Boundary& b = s.bd[cur[j]];
    it[j].start(s.sample(b.feasible_k), s.sample(b.infeasible_k), tol, b.guess, b.pair_first);
  };
  for (int j = 0; j < n; ++j)
    if (sb[j]->n_bd > 0) start(j);
  double t[FeasibilityLanes::kPoints], all[9 * SingleCableFeasibility::kBatch];
  double h[FeasibilityLanes::kPoints];
  int arg[FeasibilityLanes::kPoints];
  thread_local Sample p[C][2];             // the points of a step
  const int lanes_c = lanes.points() / 2;  // the configurations evaluate computes (n and idle)
  for (;;) {
    bool any = false;
    for (int j = 0; j < lanes_c; ++j) {
      np[j] = 0;
      double y[2] = {0.0, 0.0};  // an idle lane evaluates t = 0 (finite); its values are ignored
      while (j < n && cur[j] < sb[j]->n_bd) {
        np[j] = it[j].plan(y);
        if (np[j] > 0) break;
        OneBatch::Boundary& b = sb[j]->bd[cur[j]];  // converged
        b.result = it[j].result();
        b.arg = it[j].arg_b();
        b.estimate = it[j].estimate();
        if (++cur[j] < sb[j]->n_bd) start(j);
      }
      t[2 * static_cast<std::ptrdiff_t>(j)] = y[0];
      t[2 * j + 1] = np[j] == 2 ? y[1] : y[0];
      any = any || np[j] > 0;
    }
    if (!any) return;
    lanes.evaluate(t, all, h, arg);
    for (int j = 0; j < n; ++j) {
      if (np[j] == 0) continue;
      for (int k = 0; k < np[j]; ++k) {
        const int i = 2 * j + k;
        p[j][k].t = t[i];
        p[j][k].h = h[i];
        p[j][k].arg = arg[i];
        copy_point(all, i, hc[j]->count(), p[j][k].s);
      }
      sb[j]->bd[cur[j]].evals += np[j];
      it[j].absorb(p[j]);
    }
  }
}

/// The range the certification of quadrotor `q`'s scan covers (the scan's): false where it is
/// empty, by the thrust bound or the rating, in closed form (certified so).
bool certified_range(const QuadStaticsModel& q, double& lo, double& hi, bool& capped) {
  // The same range as the scan: above t_thrust no tension is feasible.
  const double t_thrust = thrust_tension_bound(q);
  capped = q.cable[0].tension_cap < t_thrust;
  lo = q.cable[0].tension_min;
  hi = capped ? q.cable[0].tension_cap : t_thrust;
  return hi >= lo;
}

/// The scans' boundaries of a group, per thread (certification's guides), one set for every
/// instantiation of intervals_of.
ScanBoundaries* scan_guides() {
  thread_local ScanBoundaries guides[FeasibilityLanes::kConfigs];
  return guides;
}

/// The certification's scratch of a group, per thread: one set for every instantiation of
/// certify_group (a thread_local inside the template would be one per instantiation), made
/// once (256 segments, 8 kB, per quadrotor: not constructed per row).
CertifyScratch* group_scratch() {
  // On the heap, made on first use: as a thread_local array it was 64 kB of every thread's
  // static TLS block, certifying or not.
  thread_local std::vector<CertifyScratch> scratch;
  if (scratch.empty()) scratch.resize(FeasibilityLanes::kConfigs);
  return scratch.data();
}

/// certify_scanned for the m quadrotors of a group (q(j), hc(j), out(j), the scans' boundaries
/// guide[j]): certify_tension_intervals, one change of the rounding mode for all of them. The
/// ranges are computed here, in the caller's rounding mode, as certify_scanned does.
template <class Q, class H, class Out>
void certify_group(int m, const Q& q, const H& hc, const Options& options,
                   const ScanBoundaries* guide, const Out& out) {
  constexpr int C = FeasibilityLanes::kConfigs;
  const double tol = options.tension_tolerance > 0 ? options.tension_tolerance : 1e-9;
  CertifyJob jobs[C];
  int n = 0;
  for (int j = 0; j < m; ++j) {
    CertifyJob& k = jobs[n];
    if (!certified_range(q(j), k.lo, k.hi, k.capped)) {
      out(j).certified = true;  // empty by the thrust bound or the rating, in closed form
      continue;
    }
    k.hc = &hc(j);
    k.guide = &guide[j];
    k.found = &out(j);
    ++n;
  }
  certify_tension_intervals(jobs, n, tol, certified_end_accuracy(tol), group_scratch());
}

/// Certifies (or corrects) the scan's `out` of the quadrotor `q` (docs/model.md §11), the scan's
/// refined boundaries `guide` choosing the first cuts.
void certify_scanned(const QuadStaticsModel& q, const SingleCableFeasibility& hc,
                     const Options& options, const ScanBoundaries& guide, TensionInterval& out) {
  double lo = 0.0, hi = 0.0;
  bool capped = false;
  if (!certified_range(q, lo, hi, capped)) {
    out.certified = true;  // empty by the thrust bound or the rating, in closed form
    return;
  }
  const double tol = options.tension_tolerance > 0 ? options.tension_tolerance : 1e-9;
  // Per thread: the 256 segments (8 kB) would otherwise be constructed for every cable.
  thread_local CertifyScratch scratch;
  certify_tension_interval(hc, lo, hi, capped, tol, certified_end_accuracy(tol), out, scratch,
                           &guide);
}

}  // namespace

namespace {
/// Room for one quadrotor's kernel, constructed in place by emplace (std::optional without the
/// zero-filled storage; SingleCableFeasibility has no destructor to run).
union KernelSlot {
  KernelSlot() {}  // NOLINT(modernize-use-equals-default): = default would not compile (v)
  void emplace(const QuadStaticsModel& q) { new (&v) SingleCableFeasibility(q); }
  SingleCableFeasibility v;
};
static_assert(std::is_trivially_destructible_v<SingleCableFeasibility>);

/// tension_intervals on quadrotors q(j) -> out(j), j in [0, n) (accessors: contiguous arrays or
/// pointers).
/// With continuation, q(j) is quadrotor j % per_row of row j / per_row (rows of per_row
/// quadrotors, consecutive rows of a sweep): its track is cont->tracks[j % per_row], and its
/// boundaries are extrapolated 1 + j / per_row rows on from the rows before these.
template <class Q, class Out>
void intervals_of(const Q& q, int n, const Options& options, const Out& out,
                  TensionContinuation* cont, int per_row) {
  constexpr int C = FeasibilityLanes::kConfigs;
  const int N = std::max(2, options.scan_points);
  // A Workspace sizes the tracks; a caller may not.
  if (cont != nullptr && static_cast<int>(cont->tracks.size()) < per_row) {
    cont->tracks.resize(static_cast<std::size_t>(per_row));
  }
  if (N > SingleCableFeasibility::kBatch) {
    for (int j = 0; j < n; ++j)
      out(j) = tension_interval(q(j), options);
    if (cont != nullptr) cont->reset();
    return;
  }
  const double tol = options.tension_tolerance > 0 ? options.tension_tolerance : 1e-9;
  // Per thread (a few kB each, not constructed per call); every field read is written first.
  thread_local OneBatch batches[C];
  thread_local FeasibilityLanes lanes;
  for (int j0 = 0; j0 < n; j0 += C) {
    const int m = std::min(C, n - j0);
    // The quadrotors' kernels, constructed in place: std::optional<...>[C] here was zero-filled
    // whole by GCC 12 (2.3 kB, a `rep stos` per group: per row of a sweep).
    KernelSlot hc[C];
    const SingleCableFeasibility* hp[C];
    OneBatch* sb[C];
    int together = 0;  // the quadrotors with a feasible sample, first in hp and sb
    bool scanned[C];
    TensionContinuation::Track* track[C] = {};
    for (int j = 0; j < m; ++j) {
      hc[j].emplace(q(j0 + j));  // trivially destructible: nothing to destroy
      int steps = 1;
      if (cont != nullptr) {
        track[j] = &cont->tracks[static_cast<std::size_t>((j0 + j) % per_row)];
        steps = 1 + (j0 + j) / per_row;
      }
      scanned[j] = scan_one_batch(q(j0 + j), hc[j].v, N, batches[j], track[j], steps);
      if (scanned[j]) {
        hp[together] = &hc[j].v;
        sb[together++] = &batches[j];
      }
    }
    bool recorded = false;  // continuation: the tracks of this group's scanned quadrotors
    if (together > 0) {
      if (lanes.set(hp, together)) {
        recorded = true;
        refine_together(lanes, hp, sb, together, tol);
      } else {  // exit kinds differ: one by one
        for (int k = 0; k < together; ++k) {
          for (int b = 0; b < sb[k]->n_bd; ++b) {
            OneBatch::Boundary& bd = sb[k]->bd[b];
            bd.evals = 0;
            bd.result =
                refine_active(*hp[k], sb[k]->sample(bd.feasible_k), sb[k]->sample(bd.infeasible_k),
                              tol, bd.evals, &bd.arg, bd.guess);
          }
        }
      }
    }
    // Continuation follows only what the lockstep refinement found: any other quadrotor's track
    // starts again at its next row. In the order of the configurations, so that where rows share
    // the tracks they hold the rows one after the other (all scans above read the rows before).
    for (int j = 0; cont != nullptr && j < m; ++j) {
      if (!(recorded && scanned[j])) {
        *track[j] = TensionContinuation::Track{};
        continue;
      }
      for (int b = 0; b < batches[j].n_bd; ++b) {
        if (!batches[j].bd[b].pair_first) continue;
        ++(batches[j].bd[b].evals == 2 ? cont->hits : cont->misses);
      }
      record_track(batches[j], *track[j]);
    }
    // Certified: the boundaries each scan refined, in the order scan_tension_interval records
    // them (the same values: the lockstep refinements are the one-by-one ones), then the proof.
    ScanBoundaries* const guide = options.certify ? scan_guides() : nullptr;
    for (int j = 0; j < m; ++j) {
      if (scanned[j]) {
        out(j0 + j) = finish_one_batch(batches[j]);
        if (guide != nullptr) {
          ScanBoundaries& g = guide[j];
          g.n = 0;
          for (int b = 0; b < batches[j].n_bd && g.n < ScanBoundaries::kMax; ++b)
            g.t[g.n++] = batches[j].bd[b].result;
        }
      } else {
        out(j0 + j) = scan_tension_interval(q(j0 + j), hc[j].v, options,
                                            guide != nullptr ? &guide[j] : nullptr);
      }
    }
    if (guide != nullptr) {
      const KernelSlot* h = hc;
      certify_group(
          m, [&](int j) -> const QuadStaticsModel& { return q(j0 + j); },
          [h](int j) -> const SingleCableFeasibility& { return h[j].v; }, options, guide,
          [&](int j) -> TensionInterval& { return out(j0 + j); });
    }
  }
}

}  // namespace

void tension_intervals(const QuadStaticsModel* q, int n, const Options& options,
                       TensionInterval* out) {
  tension_intervals(q, n, options, out, nullptr);
}

void tension_intervals(const QuadStaticsModel* q, int n, const Options& options,
                       TensionInterval* out, TensionContinuation* cont) {
  intervals_of([q](int j) -> const QuadStaticsModel& { return q[j]; }, n, options,
               [out](int j) -> TensionInterval& { return out[j]; }, cont, n);
}

void tension_intervals(const QuadStaticsModel* const* q, int n, const Options& options,
                       TensionInterval* const* out) {
  intervals_of([q](int j) -> const QuadStaticsModel& { return *q[j]; }, n, options,
               [out](int j) -> TensionInterval& { return *out[j]; }, nullptr, n);
}

void tension_intervals(const QuadStaticsModel* const* q, int n, const Options& options,
                       TensionInterval* const* out, TensionContinuation* cont, int rows) {
  if (cont == nullptr || !(rows == 1 || rows == 2) || n % rows != 0 ||
      n > FeasibilityLanes::kConfigs) {
    throw std::invalid_argument(
        "tension_intervals: continuation over 1 or 2 rows of equal size, at most "
        "FeasibilityLanes::kConfigs quadrotors in all");
  }
  intervals_of([q](int j) -> const QuadStaticsModel& { return *q[j]; }, n, options,
               [out](int j) -> TensionInterval& { return *out[j]; }, cont, n / rows);
}

TensionInterval tension_interval(const QuadStaticsModel& q, const Options& options) {
  if (!options.certify)
    return scan_tension_interval(q, SingleCableFeasibility(q), options, nullptr);
  thread_local ScanBoundaries boundaries;  // per thread (no workspace argument)
  const SingleCableFeasibility hc(q);
  TensionInterval out = scan_tension_interval(q, hc, options, &boundaries);
  certify_scanned(q, hc, options, boundaries, out);
  return out;
}

}  // namespace vacts::wrench
