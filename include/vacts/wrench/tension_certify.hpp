#pragma once
// Certified tension intervals (docs/model.md §11): enclosures of every leg constraint's slack over
// an interval of tension, by interval arithmetic with outward rounding on the slacks and on their
// derivatives, so that the pieces of T are proven, not sampled.

#include <array>

#include "vacts/wrench/tension_space.hpp"

namespace vacts::wrench {

/// What the enclosures prove about a piece of [lo, hi]: every t in it feasible (h >= 0),
/// infeasible (some slack < 0), one boundary of one constraint (its slack monotone and changing
/// sign; `constraint` says which and `rising` whether feasibility starts there), or nothing
/// (narrower than the end accuracy: a tangency, or a degenerate attitude).
struct CertifiedSegment {
  enum class Kind { feasible, infeasible, boundary, unknown };
  Kind kind = Kind::unknown;
  double a = 0.0, b = 0.0;  ///< the segment (N)
  int constraint = -1;      ///< boundary: index of the slack that crosses zero (constraint_slacks)
  bool rising = false;      ///< boundary: infeasible at a, feasible at b
};

/// Scratch for `certify_tension_interval`: the segments, left to right (fixed size, so that a
/// row allocates nothing; more segments than kMax: not certified).
struct CertifyScratch {
  static constexpr int kMax = 256;
  std::array<CertifiedSegment, kMax> segments;
  int count = 0;
};

/// The end accuracy of certification (N): segments narrower than this that stay undecided are
/// reported uncertified (docs/model.md §11). 4 tension tolerances: wide enough that a bracket of
/// the scan (tol) fits inside, narrow enough that pieces of 1e-6 N are resolved.
inline double certified_end_accuracy(double tol) {
  return 4.0 * tol;
}

/// The boundaries the scan refined (N, increasing): where the certification expects the sign of
/// h to change. They only choose where the range is split first (docs/model.md §11); what is
/// certified does not depend on them. More than kMax: the first kMax.
struct ScanBoundaries {
  static constexpr int kMax = 16;
  int n = 0;
  double t[kMax];
};

/// Enclosures of one slack and of its derivative over an interval of tension (normalised slack,
/// and per N).
struct SlackEnclosure {
  double lower, upper;    ///< g_k(t) for every t in [a, b]
  double dlower, dupper;  ///< g_k'(t) for every t in [a, b] (1/N)
};

/// Every slack of the quadrotor `hc` describes over [a, b] (N, a <= b), in the order of
/// constraint_slacks, into out[0..hc.count()), by the interval arithmetic of the certification
/// (outward rounding, the rounding mode set upward and restored). False where the evaluation cannot
/// be enclosed (SingleCableFeasibility::slacks_of). For tests and diagnostics.
bool enclose_slacks(const SingleCableFeasibility& hc, double a, double b, SlackEnclosure* out);

/// Enclosures of the thrust f = t v + W e3 over the tensions t in [a, b] (N), as the segment
/// enclosures take them (docs/model.md §11 "The thrust's direction"): its direction b3 = f / |f|
/// (world frame) and length |f| (N), each with its derivative in t (1/N, and 1), and b3 . v (the
/// cable's direction along the thrust, the z component of R^T v) with its derivative (1/N). `v`:
/// the cable's unit direction (payload -> quadrotor, world frame); `W` = m_j g0 (N). geometric:
/// from the thrust's geometry (above the horizontal at a and b), else step by step. For tests.
struct ThrustEnclosure {
  bool ok = false, geometric = false;
  double b3_lower[3], b3_upper[3], db3_lower[3], db3_upper[3];
  double norm_lower, norm_upper, dnorm_lower, dnorm_upper;
  double along_lower, along_upper, dalong_lower, dalong_upper;
};
ThrustEnclosure enclose_thrust(const Vec3& v, double W, double a, double b);

/// Enclosures of the unit vector u = (y, z) / |(y, z)| (the tangent exit's direction in the
/// drum's plane, docs/model.md §11 "Enclosures") over the tensions t in [a, b] (N), of a plane
/// vector whose components are linear in t (y = y0 + y1 t, z = z0 + z1 t), as the slack
/// enclosures take it: lower[i], upper[i] (u_y, u_z), dlower[i], dupper[i] (their derivatives in
/// t, 1/N). `form`: 0 both quotients by |(y, z)|, 1 to 4 the larger component y > 0, y < 0,
/// z > 0, z < 0 from the smaller (sqrt(1 - u^2)) where it is the larger over all of [a, b] (the
/// test the kernel makes; its root's own condition is not reported). ok false where |(y, z)|^2
/// is not above 1e-18 over all of [a, b] (the kernel's condition for an exit direction). For
/// tests.
struct UnitEnclosure {
  bool ok = false;
  int form = 0;
  double lower[2], upper[2], dlower[2], dupper[2];
};
UnitEnclosure enclose_exit_direction(double y0, double y1, double z0, double z1, double a,
                                     double b);

/// The enclosures the certification evaluates in batches, for tests and benchmarks: n <= 8
/// segments [a[l], b[l]] (N) evaluated together in `lanes` = 1, 2, 4 or 8 lanes (8: AVX-512, 4:
/// AVX2, where the processor has them, else as batches of 4 or 2), with derivatives
/// (`derivative`) or as the plain intervals of the points a[l] (b ignored). ok[l]: lane l could be
/// enclosed; out[l * 9 + k]: slack k of lane l (dlower = dupper = 0 without derivatives). The
/// bounds must not depend on `lanes`.
void enclose_slacks_batch(const SingleCableFeasibility& hc, const double* a, const double* b, int n,
                          int lanes, bool derivative, bool* ok, SlackEnclosure* out);

/// The enclosures of a row's cables in shared batches (docs/model.md §11 "Tight certificate"),
/// for tests and benchmarks: n <= 16 items of the one-cable quadrotors hc[l], the first
/// `n_points` the plain intervals of the points a[l], the others the segments [a[l], b[l]] (N)
/// with derivatives, evaluated together with each lane's own cable's constants (8 lanes with
/// AVX-512, 4 with AVX2, else 2; points that fill no whole batch in the segments' last batch
/// where it has room). ok[l], out[l * 9 + k] as enclose_slacks_batch (dlower = dupper = 0 for a
/// point); the bounds must be lane l's one by one.
void enclose_cables_batch(const SingleCableFeasibility* const* hc, const double* a, const double* b,
                          int n, int n_points, bool* ok, SlackEnclosure* out);

/// Certifies, or corrects, the scan's `found` = tension_interval's result over [lo, hi] (N, the
/// scan's range) of the quadrotor `hc` describes: bisects [lo, hi] until every segment is
/// feasible, infeasible or one boundary (or narrower than `min_width`, N: unknown), then compares
/// the feasible pieces with `found`. Sets found.certified when they agree (piece count, each end
/// of the piece kept within its boundary segment, the limit); when they do not and no segment is
/// unknown, replaces lo, hi, pieces and limit by the certified ones (each end refined in its
/// segment to `tol`) and sets corrected. `capped`: the range ends at the cable rating.
/// Restores the floating-point rounding mode before returning (and on an exception).
///
/// `guide` (optional): the scan's boundaries b. The range is then first cut at b -+ delta,
/// b -+ 8 delta and b -+ 24 delta (delta = (hi - lo) / 64) into segments expected to be feasible,
/// one boundary, or infeasible, each bisected only if its enclosures do not decide it; with fewer
/// than 6 such cuts inside the range (or no guide) the widest pieces are halved up to 6 cuts. A
/// boundary the scan missed, or a wrong one, only costs the bisection of the segments around it:
/// the guide chooses where to cut, never what is proven.
///
/// `tight_rounds`: the rounds of the tight certificate tried before the cuts (docs/model.md §11
/// "Tight certificate"): 2 (the default: the first, then a second that splits the outer segment
/// of an end or the inner segment the first did not prove), 1 (the first alone), 0 (the cuts
/// alone); other values than 2
/// only for tests, which hold the results equal either way.
void certify_tension_interval(const SingleCableFeasibility& hc, double lo, double hi, bool capped,
                              double tol, double min_width, TensionInterval& found,
                              CertifyScratch& scratch, const ScanBoundaries* guide = nullptr,
                              int tight_rounds = 2);

/// One cable of certify_tension_intervals: certify_tension_interval's arguments.
struct CertifyJob {
  const SingleCableFeasibility* hc = nullptr;
  double lo = 0.0, hi = 0.0;  ///< the scan's range (N)
  bool capped = false;
  const ScanBoundaries* guide = nullptr;
  TensionInterval* found = nullptr;
  int tight_rounds = 2;  ///< the tight certificate's rounds (certify_tension_interval)
};

/// certify_tension_interval of n cables (a row's quadrotors: tension_intervals), scratch[k] for
/// jobs[k]: the same results, bit for bit, with one change of the rounding mode for all of them
/// (each change stalls the pipeline) instead of one per cable. Restores the mode as that does.
void certify_tension_intervals(const CertifyJob* jobs, int n, double tol, double min_width,
                               CertifyScratch* scratch);

}  // namespace vacts::wrench
