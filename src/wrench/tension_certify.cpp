// Certified tension intervals (docs/model.md §11): the classification of the range into proven
// segments, and the certified row. The enclosures it classifies are
// src/wrench/certify_kernel.cpp's. This file is compiled with -frounding-math -ffp-contract=off:
// the interval operations of the classification run with the rounding mode set upward, and the
// compiler must neither fold nor reorder them under the assumption of round-to-nearest.
#include "vacts/wrench/tension_certify.hpp"

#include <algorithm>
#include <cfenv>
#include <cmath>

#include "certify_batch.hpp"
#include "certify_classify.hpp"
#include "certify_interval.hpp"
#include "vacts/wrench/tension_bracketing.hpp"

namespace vacts::wrench {

using namespace certify;  // the interval types (src/wrench/certify_interval.hpp)

namespace certify {

/// The decision of `classify` on one segment [a, b] (N) of the range (whose top is `hi`) from
/// the enclosures g of its nc slacks over it (value and derivative) and ga, gb at its ends:
/// true, with seg.kind (and for a boundary seg.constraint and seg.rising) set, where they decide
/// it; false where it must be bisected.
bool decide(int nc, const D* g, const I* ga, const I* gb, double a, double b, double hi,
            double min_width, bool top_of_range, CertifiedSegment& seg) {
  using K = CertifiedSegment::Kind;
  const I w(0.0, b - a);  // x - a and b - x over the segment (upward: encloses b - a)
  int negative = -1, unsure = 0, crossing = -1, falling = 0, rising = 0;
  bool winch = false, propeller = false;
  int end_falling = -1, end_unsure = 0;  // at the top of the range: see below
  bool all_positive = true;
  for (int k = 0; k < nc; ++k) {
    // Where the natural enclosure decides the sign, every range below decides it the same
    // way (each is inside it: the end enclosures are those of sub-intervals, interval
    // arithmetic with outward rounding is inclusion-monotone, and an empty intersection
    // falls back to it), so it is taken at once.
    if (g[k].v.lower() >= 0.0) continue;
    if (g[k].v.upper() < 0.0) {
      negative = k;
      break;
    }
    const I& d = g[k].d;
    const bool monotone = d.lower() > 0.0 || d.upper() < 0.0;
    const I range = slack_range(g[k].v, d, ga[k], gb[k], w);
    if (range.upper() < 0.0) {
      negative = k;
      break;
    }
    if (range.lower() >= 0.0) continue;
    all_positive = false;
    ++unsure;
    const bool falls = ga[k].lower() >= 0.0 && gb[k].upper() < 0.0;
    const bool rises = ga[k].upper() < 0.0 && gb[k].lower() >= 0.0;
    if (monotone && d.upper() < 0.0 && ga[k].lower() >= 0.0) {
      end_falling = k;
      ++end_unsure;
    }
    if (monotone && (falls || rises || top_of_range)) {
      if (falls || rises) crossing = k;
      falling += falls ? 1 : 0;
      rising += rises ? 1 : 0;
      (is_winch_constraint(k) ? winch : propeller) = true;
    }
  }
  if (negative >= 0) {
    seg.kind = K::infeasible;
    return true;
  }
  if (all_positive) {
    seg.kind = K::feasible;
    return true;
  }
  // Every unsure slack monotone and crossing zero the same way (several at once: a symmetric
  // configuration whose propellers reach a bound together): the feasible part of the segment
  // is one half of it, so the segment holds exactly one boundary. Its limit must be one kind.
  if (crossing >= 0 && (falling == unsure || rising == unsure) && !(winch && propeller)) {
    seg.kind = K::boundary;
    seg.constraint = crossing;
    seg.rising = ga[crossing].upper() < 0.0;
    return true;
  }
  // The last segment of the range, below the end accuracy, every undecided slack falling
  // from >= 0 to ~0 at the top (attach = COM: all four propellers reach f_max exactly at the
  // thrust bound t_thrust, beyond which nothing is feasible): the piece ends in it, to the end
  // accuracy. Only at the top: elsewhere a feasible segment could follow.
  if (top_of_range && b == hi && b - a <= min_width && end_unsure == unsure &&
      !(winch && propeller)) {
    seg.kind = K::boundary;
    seg.constraint = end_falling;
    seg.rising = false;
    return true;
  }
  return false;
}

/// The limit a boundary of slack `constraint` gives its piece.
Limit limit_of(int constraint) {
  return is_winch_constraint(constraint) ? Limit::winch_torque : Limit::propeller;
}

}  // namespace certify

namespace {

/// A segment waiting to be classified, with the enclosures of the slacks at its two ends.
struct Pending {
  double a, b;
  bool ok_a, ok_b;
  I ga[9], gb[9];
  bool ok_g;  ///< g could be enclosed (and both ends)
  D g[9];     ///< the enclosures over [a, b], evaluated with the other half of its bisection
};

/// A segment to classify, its end enclosures where they already are (no copy).
struct Segment {
  double a, b;
  bool ok_a, ok_b;
  const I* ga;
  const I* gb;
};

/// Appends a segment, merged with the previous one when both are feasible or both infeasible;
/// false when the scratch is full (then nothing is certified).
bool emit(CertifyScratch& sc, const CertifiedSegment& s) {
  using K = CertifiedSegment::Kind;
  if (sc.count > 0 && sc.segments[sc.count - 1].kind == s.kind &&
      (s.kind == K::feasible || s.kind == K::infeasible)) {
    sc.segments[sc.count - 1].b = s.b;
    return true;
  }
  if (sc.count == CertifyScratch::kMax) return false;
  sc.segments[sc.count++] = s;
  return true;
}

/// Phase 1, under the upward rounding mode: the segments of `first` = [a, b] (with the
/// enclosures of the slacks at its ends), left to right; `hi`: the top of the whole range.
/// `g_first` (optional): the enclosures of `first` over [a, b] already evaluated (`ok_first`:
/// whether they could be), as `classify_cut` batches them.
int classify(const SingleCableFeasibility& hc, const Segment& first, double hi, double min_width,
             bool top_of_range, CertifyScratch& segs, bool& full, const D* g_first = nullptr,
             bool ok_first = false) {
  using K = CertifiedSegment::Kind;
  const int nc = hc.count();
  const bool four = has_avx2(), eight = batch_lanes() == 8;
  int enclosures = 0;
  // Depth-first, left half on top: at most one pending segment per bisection level. The first
  // segment is read where it is; only the halves of a bisection are copied onto the stack.
  Pending stack[80];
  int top = 0;
  Segment p = first;
  const D* given = g_first;
  for (;; p = {stack[top].a, stack[top].b, stack[top].ok_a, stack[top].ok_b, stack[top].ga,
               stack[top].gb},
          given = stack[top].g, ok_first = stack[top].ok_g) {
    CertifiedSegment seg;
    seg.a = p.a;
    seg.b = p.b;
    D own[9];
    const D* g = own;
    bool ok;
    if (given != nullptr) {
      g = given;
      given = nullptr;
      ok = ok_first;
    } else {
      ok = p.ok_a && p.ok_b && segment_enclosure(hc, p.a, p.b, own);
    }
    ++enclosures;
    if (ok && decide(nc, g, p.ga, p.gb, p.a, p.b, hi, min_width, top_of_range, seg)) {
      full = !emit(segs, seg) || full;
      goto next;
    }
    {  // undecided: bisect (a block, so that `goto next` above skips no initialisation)
      const double m = 0.5 * p.a + 0.5 * p.b;
      if (!(p.b - p.a > min_width && m > p.a && m < p.b) || top + 2 > 80) {
        seg.kind = K::unknown;
        full = !emit(segs, seg) || full;
      } else {
        // Both halves' enclosures at once, and with AVX2 the midpoint's in the same batch (lane 2:
        // the point [m, m], whose value part is bitwise the plain enclosure of m, as the
        // derivative never enters a value; the lanes after it repeat it): each lane the
        // one-by-one enclosure. With AVX-512 in the batch of 8 that the pieces use, though 3
        // lanes would do: its code is in the instruction cache already, where the batch of 4
        // would bring a second copy of the kernel (million --certify: 3.90-3.91 against
        // 3.93-3.94 us of CPU per row). The left half is classified next, the right one once the
        // left is done.
        I gm[9];
        bool ok_m;
        const double ha[8] = {p.a, m, m, m, m, m, m, m}, hb[8] = {m, p.b, m, m, m, m, m, m};
        bool okh[8];
        D gh[8 * 9];
        if (eight) {
          segments_batch(8, hc, ha, hb, okh, gh);
          ok_m = okh[2];
          for (int k = 0; k < nc; ++k)
            gm[k] = gh[2 * 9 + k].v;
        } else if (four) {
          segments4(hc, ha, hb, okh, gh);
          ok_m = okh[2];
          for (int k = 0; k < nc; ++k)
            gm[k] = gh[2 * 9 + k].v;
        } else {
          ok_m = point_enclosure(hc, m, gm);
          segments2(hc, ha, hb, okh, gh);
        }
        ++enclosures;
        // The halves at stack[top] (right) and stack[top + 1] (left, popped first). p's ends may
        // be stack[top]'s own arrays (the segment just popped): the left half takes p.ga before
        // the right half's ga is written, and the right half's gb is p.gb in place.
        Pending& left = stack[top + 1];
        Pending& right = stack[top];
        left.a = p.a;
        left.b = m;
        left.ok_a = p.ok_a;
        left.ok_b = ok_m;
        left.ok_g = p.ok_a && ok_m && okh[0];
        for (int k = 0; k < nc; ++k) {
          left.ga[k] = p.ga[k];
          left.gb[k] = gm[k];
          left.g[k] = gh[k];
        }
        const double b = p.b;
        const bool ok_b = p.ok_b;
        const I* gb = p.gb;
        right.a = m;
        right.b = b;
        right.ok_a = ok_m;
        right.ok_b = ok_b;
        right.ok_g = ok_m && ok_b && okh[1];
        for (int k = 0; k < nc; ++k) {
          right.gb[k] = gb[k];
          right.ga[k] = gm[k];
          right.g[k] = gh[9 + k];
        }
        top += 2;
      }
    }
  next:
    if (top == 0) break;
    --top;
  }
  return enclosures;
}

/// Phase 1 over [lo, hi]: cut at the points `cuts` (increasing, inside (lo, hi)), each piece
/// classified (and bisected where undecided); the slacks at every cut enclosed once, shared by the
/// two pieces it ends. The enclosures at the cuts and over the pieces are evaluated 4 (AVX2) or 2
/// at a time, a bisection's two halves together (the same bounds as one by one).
int classify_cut(const SingleCableFeasibility& hc, double lo, double hi, const double* cuts,
                 int ncuts, double min_width, bool top_of_range, CertifyScratch& segs, bool& full) {
  constexpr int kPoints = 6 * ScanBoundaries::kMax + 2, kPad = 8;
  const int lanes = batch_lanes();
  const int np = ncuts + 2;
  double t[kPoints + kPad];
  t[0] = lo;
  for (int i = 0; i < ncuts; ++i)
    t[i + 1] = cuts[i];
  t[np - 1] = hi;
  for (int i = np; i < np + kPad; ++i)
    t[i] = hi;  // padding: the lanes past the last point or piece
  I gp[(kPoints + kPad) * 9];
  bool okp[kPoints + kPad];
  for (int i = 0; i < np; i += lanes) {
    I* out = gp + static_cast<std::ptrdiff_t>(i) * 9;
    points_batch(lanes, hc, t + i, okp + i, out);
  }
  int enclosures = 0;
  D gs[kPad * 9];
  bool oks[kPad];
  Segment p;
  for (int i = 0; i < np - 1 && !full; ++i) {
    const int l = i % lanes;
    if (l == 0) segments_batch(lanes, hc, t + i, t + i + 1, oks, gs);
    p.a = t[i];
    p.b = t[i + 1];
    p.ok_a = okp[i];
    p.ok_b = okp[i + 1];
    p.ga = gp + static_cast<std::ptrdiff_t>(i) * 9;
    p.gb = gp + static_cast<std::ptrdiff_t>(i + 1) * 9;
    enclosures += (i == 0 ? 2 : 1);  // the points at its ends (lo: the first piece's)
    enclosures += classify(hc, p, hi, min_width, top_of_range, segs, full,
                           gs + static_cast<std::ptrdiff_t>(l) * 9, p.ok_a && p.ok_b && oks[l]);
  }
  return enclosures;
}

struct Piece {
  int start = -1, end = -1;  // boundary segments; -1: the range's end
};

}  // namespace

namespace {

/// certify_tension_interval in two phases. This one, with the rounding mode upward (set by the
/// caller): the segments into `scratch`; false where the certification ended there.
bool certify_segments(const SingleCableFeasibility& hc, double lo, double hi, bool capped,
                      double min_width, TensionInterval& found, CertifyScratch& scratch,
                      const ScanBoundaries* guide) {
  scratch.count = 0;
  bool full = false;
  found.certified = false;
  found.corrected = false;
  {
    // Cuts at b -+ delta, b -+ 8 delta and b -+ 24 delta around each boundary b of the guide
    // (increasing, inside (lo, hi), at least delta / 2 apart): the segment [b - delta, b + delta]
    // is then usually one boundary by its first enclosure, and the segments further out, whose
    // slacks stay away from 0 by more the wider they are, feasible or infeasible by theirs
    // (16.1 enclosures per case-study interval with -+ 1, 4, 16 delta, 15.0 with -+ 1, 8; 14.9).
    double cuts[6 * ScanBoundaries::kMax];
    int ncuts = 0;
    const double delta = (hi - lo) / 64.0;
    for (int i = 0; guide != nullptr && i < guide->n; ++i) {
      const double b = guide->t[i];
      for (const double c : {b - 24.0 * delta, b - 8.0 * delta, b - delta, b + delta,
                             b + 8.0 * delta, b + 24.0 * delta}) {
        const double prev = ncuts > 0 ? cuts[ncuts - 1] : lo;
        if (c > prev + 0.5 * delta && c < hi - 0.5 * delta) cuts[ncuts++] = c;
      }
    }
    // Cuts that fell outside the range (a boundary near one end, or none) leave lanes of the
    // batches of 8 points and 7 pieces unused: the widest piece is halved until there are 6 cuts
    // (or every piece is narrower than 4 delta). A fixed count, not the processor's batch width:
    // the cuts, and so the segments, must not depend on the machine.
    while (ncuts < 6) {
      int widest = 0;  // piece i is [cuts[i - 1], cuts[i]] with cuts[-1] = lo, cuts[ncuts] = hi
      double width = -1.0;
      for (int i = 0; i <= ncuts; ++i) {
        const double a = i == 0 ? lo : cuts[i - 1], b = i == ncuts ? hi : cuts[i];
        if (b - a > width) {
          width = b - a;
          widest = i;
        }
      }
      if (!(width >= 4.0 * delta)) break;
      const double a = widest == 0 ? lo : cuts[widest - 1], b = widest == ncuts ? hi : cuts[widest];
      for (int i = ncuts; i > widest; --i)
        cuts[i] = cuts[i - 1];
      cuts[widest] = 0.5 * a + 0.5 * b;
      ++ncuts;
    }
    found.enclosures += classify_cut(hc, lo, hi, cuts, ncuts, min_width, !capped, scratch, full);
  }
  return !full;
}

/// The second, in the caller's rounding mode (round to nearest): the feasible pieces the
/// segments prove, compared with or replacing `found`.
void certify_pieces(const SingleCableFeasibility& hc, double lo, double hi, bool capped, double tol,
                    TensionInterval& found, const CertifyScratch& scratch) {
  using K = CertifiedSegment::Kind;
  const auto& segs = scratch.segments;
  Piece pieces[64];
  int np = 0;
  bool feasible = false, overflow = false;
  for (int i = 0; i < scratch.count; ++i) {
    const CertifiedSegment& s = segs[static_cast<size_t>(i)];
    if (s.kind == K::unknown) return;  // a tangency or a degenerate attitude: not certified
    const bool starts = (s.kind == K::feasible && !feasible) || (s.kind == K::boundary && s.rising);
    const bool ends = (s.kind == K::infeasible && feasible) || (s.kind == K::boundary && !s.rising);
    if (starts) {
      if (np == 64) {
        overflow = true;
        break;
      }
      pieces[np++] = {i == 0 && s.kind == K::feasible ? -1 : i, -1};
      feasible = true;
    }
    if (ends) {
      if (i == 0) {  // feasible at lo, ending in the first segment
        if (np == 64) {
          overflow = true;
          break;
        }
        pieces[np++] = {-1, -1};
      }
      pieces[np - 1].end = i;
      feasible = false;
    }
  }
  if (overflow) return;
  // The bracket of each end: [a, b] of its boundary segment (a feasible/infeasible segment that
  // follows the other kind directly: its shared end, exactly), or the range's end.
  const auto start_bracket = [&](const Piece& p, double& a, double& b) {
    if (p.start < 0) {
      a = b = lo;
      return;
    }
    const CertifiedSegment& s = segs[static_cast<size_t>(p.start)];
    a = s.a;
    b = s.kind == K::boundary ? s.b : s.a;
  };
  const auto end_bracket = [&](const Piece& p, double& a, double& b, Limit& limit) {
    if (p.end < 0) {
      a = b = hi;
      limit = capped ? Limit::cap : Limit::propeller;
      return;
    }
    const CertifiedSegment& s = segs[static_cast<size_t>(p.end)];
    a = s.a;
    b = s.kind == K::boundary ? s.b : s.a;
    limit = s.kind == K::boundary ? limit_of(s.constraint) : Limit::none;
  };
  if (np == 0 && found.pieces == 0) {
    found.certified = true;
    return;
  }
  // The certified piece the scan kept, if any: both of its ends inside their brackets (to tol)
  // and the same limit.
  int match = -1;
  for (int i = 0; i < np && match < 0 && found.pieces > 0; ++i) {
    double sa, sb, ea, eb;
    Limit limit;
    start_bracket(pieces[i], sa, sb);
    end_bracket(pieces[i], ea, eb, limit);
    if (found.lo >= sa - tol && found.lo <= sb + tol && found.hi >= ea - tol &&
        found.hi <= eb + tol && limit == found.limit)
      match = i;
  }
  // Every other certified piece's ends refined in their brackets (the scan's piece keeps its
  // ends), the longest kept, the first on ties as in the scan. The scan's result is certified
  // when it is that piece and the counts agree; otherwise the certified piece replaces it (a
  // piece the scan missed).
  const auto sample = [&](double t) {
    detail::Sample s;
    s.t = t;
    s.h = hc.slacks(t, s.s, s.arg);
    return s;
  };
  double best_lo = 0.0, best_hi = -1.0;
  Limit best_limit = Limit::none;
  int best = -1;
  for (int i = 0; i < np; ++i) {
    double sa, sb, ea, eb;
    Limit limit;
    start_bracket(pieces[i], sa, sb);
    end_bracket(pieces[i], ea, eb, limit);
    // A piece that cannot be longer than the scan's (nor as long, before it) needs no ends.
    if (match >= 0 && i != match &&
        (i < match ? eb - sa < found.hi - found.lo : eb - sa <= found.hi - found.lo))
      continue;
    double t_lo = sa, t_hi = ea;
    if (i == match) {
      t_lo = found.lo;
      t_hi = found.hi;
      limit = found.limit;
    } else if (sb > sa) {
      const detail::Sample in = sample(sb), out = sample(sa);
      found.evaluations += 2;
      if (!(in.h >= 0.0 && out.h < 0.0)) return;  // rounding disagrees with the enclosure
      t_lo = detail::refine_active(hc, in, out, tol, found.evaluations, nullptr);
    }
    if (i != match && eb > ea) {
      const detail::Sample in = sample(ea), out = sample(eb);
      found.evaluations += 2;
      if (!(in.h >= 0.0 && out.h < 0.0)) return;
      t_hi = detail::refine_active(hc, in, out, tol, found.evaluations, nullptr);
    }
    if (t_hi - t_lo > best_hi - best_lo) {
      best = i;
      best_lo = t_lo;
      best_hi = t_hi;
      best_limit = limit;
    }
  }
  if (best == match && np == found.pieces) {
    found.certified = true;
    return;
  }
  found.pieces = np;
  found.lo = np > 0 ? best_lo : 0.0;
  found.hi = np > 0 ? best_hi : 0.0;
  found.limit = np > 0 ? best_limit : Limit::none;
  found.certified = true;
  found.corrected = true;
}

}  // namespace

void certify_tension_interval(const SingleCableFeasibility& hc, double lo, double hi, bool capped,
                              double tol, double min_width, TensionInterval& found,
                              CertifyScratch& scratch, const ScanBoundaries* guide, int tight_rounds) {
  const CertifyJob job{&hc, lo, hi, capped, guide, &found, tight_rounds};
  certify_tension_intervals(&job, 1, tol, min_width, &scratch);
}

void certify_tension_intervals(const CertifyJob* jobs, int n, double tol, double min_width,
                               CertifyScratch* scratch) {
  constexpr int kMaxJobs = 64;
  bool segmented[kMaxJobs];
  for (int k0 = 0; k0 < n; k0 += kMaxJobs) {
    const int m = std::min(kMaxJobs, n - k0);
    {
      const RoundingGuard guard;  // upward for every cable's enclosures; the caller's mode after
      // The tight certificates first, a group's enclosures in shared batches; the cuts where
      // one does not close.
      bool done[kMaxJobs];
      for (int k = 0; k < m; ++k) {
        jobs[k0 + k].found->certified = false;
        jobs[k0 + k].found->corrected = false;
      }
      for (int g = 0; g < m; g += kTightJobs)
        certify_tight(jobs + k0 + g, std::min(kTightJobs, m - g), tol, min_width, done + g);
      for (int k = 0; k < m; ++k) {
        const CertifyJob& j = jobs[k0 + k];
        if (done[k]) {
          segmented[k] = false;
          continue;
        }
        segmented[k] = certify_segments(*j.hc, j.lo, j.hi, j.capped, min_width, *j.found,
                                        scratch[k0 + k], j.guide);
      }
    }
    // In the caller's rounding mode: the feasible pieces the segments prove.
    for (int k = 0; k < m; ++k) {
      const CertifyJob& j = jobs[k0 + k];
      if (segmented[k]) certify_pieces(*j.hc, j.lo, j.hi, j.capped, tol, *j.found, scratch[k0 + k]);
    }
  }
}

}  // namespace vacts::wrench
