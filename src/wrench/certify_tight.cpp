// The tight certificates of certified tension intervals (docs/model.md §11 "Tight certificate"):
// a scan's one piece proven by a few points and segments around its ends, the cables of a row in
// shared batches (CableBatch, certify_kernel.cpp), tried before the cuts of tension_certify.cpp.
// This file is compiled with -frounding-math -ffp-contract=off, as the classification's: its
// interval operations run with the rounding mode set upward.
#include <algorithm>
#include <cstddef>

#include "certify_batch.hpp"
#include "certify_classify.hpp"
#include "certify_interval.hpp"

namespace vacts::wrench::certify {

namespace {

/// One end of the scan's piece in a tight certificate (docs/model.md §11 "Tight certificate"):
/// side 0 the start A (rising), side 1 the end B (falling). Its outer segment, from q (q_A = A +
/// delta, q_B = B - delta) to the range's end, is one segment in the first round; where that
/// does not prove the end (a wide outer segment whose derivative enclosures straddle 0), the
/// second round splits it: the near segment from q to c[0] and the far pieces between c[0],
/// ..., c[n] (B + delta, B + 8 delta, B + 24 delta inside the range, then its end; A - ... for a
/// start), with the points at c[0..n].
struct Side {
  // The arrays are set before they are read (plan_split, queue_second) and left uninitialised
  // here: certify_tight declares kTightJobs jobs of two sides each per row, and zero-filling their
  // arrays took a third of its time (perf annotate: a `rep stos` per array).
  int n = 0;    // far pieces (0: the first round's one outer segment)
  double c[4];  // the cut points, c[n] the range's end
  int ip[4];    // where the points at c[i] are (round 2)
  int is[4];    // where the near segment (is[0]) and the far pieces (is[1 + i]) are
  bool proven = false;
  int constraint = -1;  // the crossing slack of the end's narrow segment
};

/// The tight certificate of a scan's one piece [A, B], tried before the cuts. For an end B
/// that is a boundary (not the range's top): the points q_B = B - delta, B - 2 tol and B + 2 tol,
/// and the outer segment [q_B, hi] (Side), whose enclosures hold over [q_B, B - 2 tol]
/// (feasible), the narrow [B - 2 tol, B + 2 tol] (one boundary) and [B + 2 tol, hi] (infeasible)
/// inside it; for a start A likewise (q_A = A + delta, the outer segment [lo, q_A]). Between them
/// the inner segment [L, R] (L = q_A, or lo; R = q_B, or hi). The range's ends lo and hi are
/// enclosed only where the inner segment needs them.
struct Tight {
  bool rising = false, falling = false;
  // The ends' points: q_A, A - 2 tol, A + 2 tol (rising); q_B, B - 2 tol, B + 2 tol (falling).
  double p[6];
  double A, B;  // the scan's piece
  double L, R;  // the inner segment
  int ip[6];    // where the enclosures at p[i] are (TightBatch::gp), -1: not evaluated
  int is[3];    // where those over the inner segment, [lo, q_A] and [q_B, hi] are
  Side side[2];
  bool inner = false;  // the inner segment proven feasible
  // The second round's thirds of the inner segment where the first did not prove it: cuts at
  // L + (R - L) / 3 and L + 2 (R - L) / 3, the points there (ic[0], ic[1]) and at the range's
  // ends where L or R is one (ic[2]: lo, ic[3]: hi; -1: q_A or q_B, from the first round), the
  // three pieces (is3).
  bool split_inner = false;
  double m[2];
  int ic[4];
  int is3[3];
  /// Whether the piece has end k (0: a rising start, 1: a falling end) that is a boundary.
  [[nodiscard]] bool has(int k) const { return k == 0 ? rising : falling; }
};

/// Plans the tight certificate of `found` over [lo, hi] (delta = (hi - lo) / 64, as the cuts'):
/// false where it does not apply (not one piece, a guide that is not the piece's ends, or ends
/// too close to each other or to the range's).
bool plan_tight(double lo, double hi, double tol, const ScanBoundaries* guide,
                const TensionInterval& found, Tight& t) {
  if (guide == nullptr || found.pieces != 1 || !(found.lo < found.hi)) return false;
  t.rising = found.lo > lo;
  t.falling = found.hi < hi;
  const int n = (t.rising ? 1 : 0) + (t.falling ? 1 : 0);
  if (guide->n != n) return false;
  if (t.rising && guide->t[0] != found.lo) return false;
  if (t.falling && guide->t[n - 1] != found.hi) return false;
  const double e = 2.0 * tol, delta = (hi - lo) / 64.0;
  t.A = found.lo;
  t.B = found.hi;
  t.p[0] = found.lo + delta;
  t.p[1] = found.lo - e;
  t.p[2] = found.lo + e;
  t.p[3] = found.hi - delta;
  t.p[4] = found.hi - e;
  t.p[5] = found.hi + e;
  t.L = t.rising ? t.p[0] : lo;
  t.R = t.falling ? t.p[3] : hi;
  if (t.rising && !(t.p[1] > lo && t.p[1] < found.lo && t.p[2] > found.lo && t.p[0] > t.p[2]))
    return false;
  if (t.falling && !(t.p[5] < hi && t.p[4] < found.hi && t.p[5] > found.hi && t.p[3] < t.p[4]))
    return false;
  return t.L < t.R;
}

/// Plans the second round of side `k` (0 rising, 1 falling) of `t`: the cuts at the end -+ 1, 8
/// and 24 delta (as the cuts' outer ones) strictly between its outer 2 tol point and the range's
/// end lo or hi; false where none fits (the outer segment is then the near one: nothing to
/// split).
bool plan_split(double lo, double hi, Tight& t, int k) {
  static constexpr double kCuts[3] = {1.0, 8.0, 24.0};
  const double delta = (hi - lo) / 64.0;
  Side& s = t.side[k];
  s.n = 0;
  for (const double f : kCuts) {
    const double c = k == 0 ? t.A - f * delta : t.B + f * delta;
    if (k == 0 ? !(c > lo && c < t.p[1]) : !(c < hi && c > t.p[5])) break;
    if (s.n > 0 && (k == 0 ? !(c < s.c[s.n - 1]) : !(c > s.c[s.n - 1]))) break;
    s.c[s.n++] = c;
  }
  if (s.n == 0) return false;
  s.c[s.n] = k == 0 ? lo : hi;
  return true;
}

/// Whether every slack is >= 0 over the segment [L, R] from enclosures g that hold over it (its
/// own, or a wider segment's) and those at its ends (ga, gb; nullptr: not enclosed). A slack
/// whose natural enclosure does not decide is bounded below by its value at the end where it is
/// smallest (a derivative of one sign), by the mean-value form from an end (g(x) >= g(R) - d+ (R
/// - x)), or with both ends by the range of slack_range. `need_a`, `need_b`: an end that was
/// missing and would be used.
bool feasible_over(int nc, const D* g, const I* ga, const I* gb, double L, double R, bool& need_a,
                   bool& need_b) {
  const I w(0.0, R - L);
  bool ok = true;
  for (int k = 0; k < nc; ++k) {
    if (g[k].v.lower() >= 0.0) continue;
    const I& d = g[k].d;
    if (d.upper() < 0.0 && gb != nullptr) {
      if (gb[k].lower() >= 0.0) continue;
      return false;
    }
    if (d.lower() > 0.0 && ga != nullptr) {
      if (ga[k].lower() >= 0.0) continue;
      return false;
    }
    if (gb != nullptr && (gb[k] - d * w).lower() >= 0.0) continue;
    if (ga != nullptr && (ga[k] + d * w).lower() >= 0.0) continue;
    if (ga != nullptr && gb != nullptr) {
      if (slack_range(g[k].v, d, ga[k], gb[k], w).lower() >= 0.0) continue;
      return false;
    }
    need_a = need_a || ga == nullptr;
    need_b = need_b || gb == nullptr;
    ok = false;
  }
  return ok;
}

/// Some slack below 0 over the whole outer remainder: rising, [lo, A - 2 tol] (a slack that
/// increases over the outer segment, below 0 at A - 2 tol); falling, [B + 2 tol, hi] (one that
/// decreases over it, below 0 at B + 2 tol).
bool outer_infeasible(int nc, const D* g, const I* at, bool rising) {
  for (int k = 0; k < nc; ++k) {
    const bool mono = rising ? g[k].d.lower() > 0.0 : g[k].d.upper() < 0.0;
    if (mono && at[k].upper() < 0.0) return true;
  }
  return false;
}

/// The enclosures of a group's tight certificates (CableBatch), read back: nullptr where one
/// could not be enclosed.
struct TightBatch : CableBatch {
  static constexpr int kJobs = kTightJobs;
  static_assert(6 * kJobs <= kPoints && 3 * kJobs <= kSegments, "a group's first round fits");
  static_assert(12 * kJobs <= kPoints && 11 * kJobs <= kSegments, "a group's second round fits");
  [[nodiscard]] const I* p(int i) const {
    return okp[i] ? gp + static_cast<std::ptrdiff_t>(i) * 9 : nullptr;
  }
  [[nodiscard]] const D* s(int i) const {
    return oks[i] ? gs + static_cast<std::ptrdiff_t>(i) * 9 : nullptr;
  }
};

/// The enclosures at the first round's six points of `t` (nullptr where not evaluated): false
/// where one that was evaluated could not be enclosed.
bool first_points(const Tight& t, const TightBatch& e, const I** gp) {
  for (int i = 0; i < 6; ++i) {
    gp[i] = t.ip[i] >= 0 ? e.p(t.ip[i]) : nullptr;
    if (t.ip[i] >= 0 && gp[i] == nullptr) return false;
  }
  return true;
}

/// Side k of `t` (0: the start, rising; 1: the end, falling) from the enclosures over its near
/// segment (`near`: the outer segment in the first round) and the points gp of the first round:
/// its narrow segment one boundary the side's way, the part between q and the narrow segment
/// feasible, the part between the narrow segment and the near segment's outer end infeasible;
/// then (round 2, s.n > 0) each far piece infeasible, from the enclosures `far` over it and
/// `gc` at the cuts. Sets s.constraint.
bool side_proven(int nc, double hi, double min_width, bool capped, const Tight& t, int k,
                 const D* near, const I* const* gp, const D* const* far, const I* const* gc,
                 Side& s) {
  using K = CertifiedSegment::Kind;
  if (near == nullptr) return false;
  const bool rising = k == 0;
  const int o = rising ? 0 : 3;  // q, end - 2 tol, end + 2 tol at p[o], p[o + 1], p[o + 2]
  CertifiedSegment seg;
  bool need_a = false, need_b = false;  // the ends are given: never needed
  if (!decide(nc, near, gp[o + 1], gp[o + 2], t.p[o + 1], t.p[o + 2], hi, min_width, !capped,
              seg) ||
      seg.kind != K::boundary || seg.rising != rising)
    return false;
  if (!outer_infeasible(nc, near, rising ? gp[1] : gp[5], rising)) return false;
  const bool inside = rising
                          ? feasible_over(nc, near, gp[2], gp[0], t.p[2], t.p[0], need_a, need_b)
                          : feasible_over(nc, near, gp[3], gp[4], t.p[3], t.p[4], need_a, need_b);
  if (!inside) return false;
  s.constraint = seg.constraint;
  for (int i = 0; i < s.n; ++i) {
    // The piece between c[i] and c[i + 1], left to right in tension.
    const int l = rising ? i + 1 : i, r = rising ? i : i + 1;
    CertifiedSegment piece;
    if (far[i] == nullptr || gc[l] == nullptr || gc[r] == nullptr ||
        !decide(nc, far[i], gc[l], gc[r], s.c[l], s.c[r], hi, min_width, !capped, piece) ||
        piece.kind != K::infeasible)
      return false;
  }
  return true;
}

/// The first round's decision on job `t`'s sides and inner segment (t.side[k].proven, t.inner).
/// The range's ends lo, hi are enclosed here, one by one, where the inner segment needs them and
/// both sides are proven (the job may then close in the first round); where a side is not, the
/// second round follows anyway, and the inner segment's thirds take the ends in its batches.
void decide_first(const SingleCableFeasibility& hc, double lo, double hi, bool capped,
                  double min_width, Tight& t, const TightBatch& e, TensionInterval& found) {
  const int nc = hc.count();
  t.inner = false;
  t.side[0].proven = t.side[1].proven = false;
  const I* gp[6];
  if (!first_points(t, e, gp)) return;
  const D* inner = e.s(t.is[0]);
  if (inner == nullptr) return;
  for (int k = 0; k < 2; ++k) {
    if (!t.has(k)) continue;
    Side& s = t.side[k];
    s.n = 0;
    s.proven =
        side_proven(nc, hi, min_width, capped, t, k, e.s(t.is[1 + k]), gp, nullptr, nullptr, s);
  }
  const I* ga = gp[0];
  const I* gb = gp[3];
  bool need_a = false, need_b = false;
  if (feasible_over(nc, inner, ga, gb, t.L, t.R, need_a, need_b)) {
    t.inner = true;
    return;
  }
  const bool sides = (!t.rising || t.side[0].proven) && (!t.falling || t.side[1].proven);
  if (!(need_a || need_b) || !sides) return;
  I g_lo[9], g_hi[9];
  if (need_a) {
    ++found.enclosures;
    if (!point_enclosure(hc, lo, g_lo)) return;
    ga = g_lo;
  }
  if (need_b) {
    ++found.enclosures;
    if (!point_enclosure(hc, hi, g_hi)) return;
    gb = g_hi;
  }
  need_a = need_b = false;
  t.inner = feasible_over(nc, inner, ga, gb, t.L, t.R, need_a, need_b);
}

/// Whether every part of `t` is proven and its limit is the scan's.
bool tight_done(const Tight& t, bool capped, const TensionInterval& found) {
  if (!t.inner || (t.rising && !t.side[0].proven) || (t.falling && !t.side[1].proven)) return false;
  const Limit limit =
      t.falling ? limit_of(t.side[1].constraint) : (capped ? Limit::cap : Limit::propeller);
  return limit == found.limit;
}

/// Queues the second round of `t` in `e`: the unproven sides' split outer segments (plan_split)
/// and, where the first round did not prove the inner segment, its thirds; false where a side
/// cannot be split or the inner segment is too narrow to be (the job then goes to the cuts).
bool queue_second(const CertifyJob& j, Tight& t, TightBatch& e) {
  for (int k = 0; k < 2; ++k) {
    if (!t.has(k) || t.side[k].proven) continue;
    if (!plan_split(j.lo, j.hi, t, k)) return false;
  }
  t.split_inner = !t.inner;
  if (t.split_inner) {
    const double w = t.R - t.L;
    t.m[0] = t.L + w / 3.0;
    t.m[1] = t.L + 2.0 * (w / 3.0);
    if (!(t.L < t.m[0] && t.m[0] < t.m[1] && t.m[1] < t.R)) return false;
    t.ic[0] = e.point(j.hc, t.m[0]);
    t.ic[1] = e.point(j.hc, t.m[1]);
    t.ic[2] = t.rising ? -1 : e.point(j.hc, j.lo);
    t.ic[3] = t.falling ? -1 : e.point(j.hc, j.hi);
    t.is3[0] = e.segment(j.hc, t.L, t.m[0]);
    t.is3[1] = e.segment(j.hc, t.m[0], t.m[1]);
    t.is3[2] = e.segment(j.hc, t.m[1], t.R);
    j.found->enclosures += 5 + (t.rising ? 0 : 1) + (t.falling ? 0 : 1);
  }
  for (int k = 0; k < 2; ++k) {
    Side& s = t.side[k];
    if (!t.has(k) || s.proven) continue;
    for (int i = 0; i <= s.n; ++i)
      s.ip[i] = e.point(j.hc, s.c[i]);
    // The near segment from q (p[0] or p[3]) to c[0], then the far pieces, each left to right.
    s.is[0] = k == 0 ? e.segment(j.hc, s.c[0], t.p[0]) : e.segment(j.hc, t.p[3], s.c[0]);
    for (int i = 0; i < s.n; ++i) {
      s.is[1 + i] =
          k == 0 ? e.segment(j.hc, s.c[i + 1], s.c[i]) : e.segment(j.hc, s.c[i], s.c[i + 1]);
    }
    j.found->enclosures += 2 * (s.n + 1);
  }
  return true;
}

/// The second round's decision on the sides of `t` it split (t.side[k].proven) and on the thirds
/// of its inner segment (t.inner: each third feasible, from its enclosures and its ends').
void decide_second(const SingleCableFeasibility& hc, double hi, bool capped, double min_width,
                   const TightBatch& first, const TightBatch& e, Tight& t) {
  const int nc = hc.count();
  const I* gp[6];
  if (!first_points(t, first, gp)) return;
  if (t.split_inner) {
    // The ends of the thirds: L (q_A, or lo), the two cuts, R (q_B, or hi).
    const I* ends[4] = {t.rising ? gp[0] : e.p(t.ic[2]), e.p(t.ic[0]), e.p(t.ic[1]),
                        t.falling ? gp[3] : e.p(t.ic[3])};
    const double at[4] = {t.L, t.m[0], t.m[1], t.R};
    bool all = true;
    for (int i = 0; i < 3 && all; ++i) {
      const D* g = e.s(t.is3[i]);
      bool need_a = false, need_b = false;  // both ends given
      all = g != nullptr && ends[i] != nullptr && ends[i + 1] != nullptr &&
            feasible_over(nc, g, ends[i], ends[i + 1], at[i], at[i + 1], need_a, need_b);
    }
    t.inner = all;
  }
  for (int k = 0; k < 2; ++k) {
    Side& s = t.side[k];
    if (!t.has(k) || s.proven) continue;
    const D* far[3];
    const I* gc[4];
    for (int i = 0; i <= s.n; ++i)
      gc[i] = e.p(s.ip[i]);
    for (int i = 0; i < s.n; ++i)
      far[i] = e.s(s.is[1 + i]);
    s.proven = side_proven(nc, hi, min_width, capped, t, k, e.s(s.is[0]), gp, far, gc, s);
  }
}

}  // namespace

/// Tries the tight certificates of jobs[0..m) (m <= TightBatch::kJobs, under the upward
/// rounding mode), their enclosures in shared batches: done[k] where job k's is proven
/// (found.certified set). Enclosures are counted in found.enclosures either way. The first round
/// evaluates every planned job's points and segments; the second splits the outer segments of
/// the ends the first did not prove, and the inner segment in thirds where it did not prove
/// that (docs/model.md §11 "Tight certificate").
void certify_tight(const CertifyJob* jobs, int m, double tol, double min_width, bool* done) {
  Tight t[TightBatch::kJobs];
  bool planned[TightBatch::kJobs];
  TightBatch e;
  for (int k = 0; k < m; ++k) {
    const CertifyJob& j = jobs[k];
    done[k] = false;
    planned[k] = j.tight_rounds > 0 && plan_tight(j.lo, j.hi, tol, j.guide, *j.found, t[k]);
    if (!planned[k]) continue;
    for (int i = 0; i < 6; ++i) {
      const bool used = i < 3 ? t[k].rising : t[k].falling;
      t[k].ip[i] = used ? e.point(j.hc, t[k].p[i]) : -1;
      j.found->enclosures += used ? 1 : 0;
    }
    t[k].is[0] = e.segment(j.hc, t[k].L, t[k].R);
    t[k].is[1] = t[k].rising ? e.segment(j.hc, j.lo, t[k].p[0]) : -1;
    t[k].is[2] = t[k].falling ? e.segment(j.hc, t[k].p[3], j.hi) : -1;
    j.found->enclosures += 1 + (t[k].rising ? 1 : 0) + (t[k].falling ? 1 : 0);
  }
  e.evaluate();
  bool second[TightBatch::kJobs];
  int n_second = 0;
  TightBatch e2;
  for (int k = 0; k < m; ++k) {
    const CertifyJob& j = jobs[k];
    second[k] = false;
    if (!planned[k]) continue;
    decide_first(*j.hc, j.lo, j.hi, j.capped, min_width, t[k], e, *j.found);
    if (tight_done(t[k], j.capped, *j.found)) {
      done[k] = true;
      continue;
    }
    // The second round where a part of the first did not hold. Its points and segments fit: at
    // most 2 x 4 + 4 points and 2 x 4 + 3 segments per job, within kPoints and kSegments.
    second[k] = j.tight_rounds > 1 && queue_second(j, t[k], e2);
    n_second += second[k] ? 1 : 0;
  }
  if (n_second > 0) {
    e2.evaluate();
    for (int k = 0; k < m; ++k) {
      if (!second[k]) continue;
      const CertifyJob& j = jobs[k];
      decide_second(*j.hc, j.hi, j.capped, min_width, e, e2, t[k]);
      done[k] = tight_done(t[k], j.capped, *j.found);
    }
  }
  for (int k = 0; k < m; ++k) {
    if (!done[k]) continue;
    jobs[k].found->certified = true;
    jobs[k].found->corrected = false;
  }
}

}  // namespace vacts::wrench::certify
