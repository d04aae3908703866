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

/// The tight certificate of a scan's one piece [A, B] (docs/model.md §11 "Tight certificate"),
/// tried before the cuts. For an end B that is a boundary (not the range's top): the points
/// q_B = B - delta, B - 2 tol and B + 2 tol, and the outer segment [q_B, hi], whose enclosures
/// hold over [q_B, B - 2 tol] (feasible), the narrow [B - 2 tol, B + 2 tol] (one boundary) and
/// [B + 2 tol, hi] (infeasible) inside it; for a start A likewise (q_A = A + delta, the outer
/// segment [lo, q_A]). Between them the inner segment [L, R] (L = q_A, or lo; R = q_B, or hi).
/// The range's ends lo and hi are enclosed only where the inner segment needs them.
struct Tight {
  bool rising = false, falling = false;
  // The ends' points: q_A, A - 2 tol, A + 2 tol (rising); q_B, B - 2 tol, B + 2 tol (falling).
  double p[6];
  double L, R;  // the inner segment
  int ip[6];    // where the enclosures at p[i] are (TightBatch::gp), -1: not evaluated
  int is[3];    // where those over the inner segment, [lo, q_A] and [q_B, hi] are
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
  static_assert(6 * kJobs <= kPoints && 3 * kJobs <= kSegments, "a group's enclosures fit");
  [[nodiscard]] const I* p(int i) const {
    return okp[i] ? gp + static_cast<std::ptrdiff_t>(i) * 9 : nullptr;
  }
  [[nodiscard]] const D* s(int i) const {
    return oks[i] ? gs + static_cast<std::ptrdiff_t>(i) * 9 : nullptr;
  }
};

/// The decision of one cable's tight certificate from its enclosures: true where they prove
/// `found` (one piece, its ends within 2 tol of the scan's, no other piece, the same limit).
/// The range's ends lo, hi are enclosed here where the inner segment needs them.
bool decide_tight(const SingleCableFeasibility& hc, double lo, double hi, bool capped,
                  double min_width, const Tight& t, const TightBatch& e, TensionInterval& found) {
  const int nc = hc.count();
  const I* gp[6];
  for (int i = 0; i < 6; ++i) {
    gp[i] = t.ip[i] >= 0 ? e.p(t.ip[i]) : nullptr;
    if (t.ip[i] >= 0 && gp[i] == nullptr) return false;
  }
  const D* inner = e.s(t.is[0]);
  if (inner == nullptr) return false;
  using K = CertifiedSegment::Kind;
  CertifiedSegment seg;
  bool need_a = false, need_b = false;
  if (t.rising) {
    const D* g = e.s(t.is[1]);
    if (g == nullptr || !decide(nc, g, gp[1], gp[2], t.p[1], t.p[2], hi, min_width, !capped, seg) ||
        seg.kind != K::boundary || !seg.rising || !outer_infeasible(nc, g, gp[1], true) ||
        !feasible_over(nc, g, gp[2], gp[0], t.p[2], t.p[0], need_a, need_b))
      return false;
  }
  Limit limit = capped ? Limit::cap : Limit::propeller;
  if (t.falling) {
    const D* g = e.s(t.is[2]);
    if (g == nullptr || !decide(nc, g, gp[4], gp[5], t.p[4], t.p[5], hi, min_width, !capped, seg) ||
        seg.kind != K::boundary || seg.rising || !outer_infeasible(nc, g, gp[5], false) ||
        !feasible_over(nc, g, gp[3], gp[4], t.p[3], t.p[4], need_a, need_b))
      return false;
    limit = limit_of(seg.constraint);
  }
  if (limit != found.limit) return false;
  const I* ga = gp[0];
  const I* gb = gp[3];
  if (!feasible_over(nc, inner, ga, gb, t.L, t.R, need_a, need_b)) {
    if (!(need_a || need_b)) return false;
    I g_lo[9], g_hi[9];
    if (need_a) {
      ++found.enclosures;
      if (!point_enclosure(hc, lo, g_lo)) return false;
      ga = g_lo;
    }
    if (need_b) {
      ++found.enclosures;
      if (!point_enclosure(hc, hi, g_hi)) return false;
      gb = g_hi;
    }
    need_a = need_b = false;
    if (!feasible_over(nc, inner, ga, gb, t.L, t.R, need_a, need_b)) return false;
  }
  return true;
}

}  // namespace

/// Tries the tight certificates of jobs[0..m) (m <= TightBatch::kJobs, under the upward
/// rounding mode), their enclosures in shared batches: done[k] where job k's is proven
/// (found.certified set). Enclosures are counted in found.enclosures either way.
void certify_tight(const CertifyJob* jobs, int m, double tol, double min_width, bool* done) {
  Tight t[TightBatch::kJobs];
  bool planned[TightBatch::kJobs];
  TightBatch e;
  for (int k = 0; k < m; ++k) {
    const CertifyJob& j = jobs[k];
    done[k] = false;
    planned[k] = j.tight && plan_tight(j.lo, j.hi, tol, j.guide, *j.found, t[k]);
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
  for (int k = 0; k < m; ++k) {
    const CertifyJob& j = jobs[k];
    if (!planned[k] || !decide_tight(*j.hc, j.lo, j.hi, j.capped, min_width, t[k], e, *j.found))
      continue;
    j.found->certified = true;
    j.found->corrected = false;
    done[k] = true;
  }
}

}  // namespace vacts::wrench::certify
