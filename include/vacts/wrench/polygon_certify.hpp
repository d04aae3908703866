#pragma once
// Certified rays of a tension polygon (docs/model.md §11 "Polygons"): the tension polygon of a
// quadrotor that holds two cables (tension_polygon) is the convex hull of the ends of rays cast
// from an interior point, each end the ray's first boundary as a sampled march and a refinement
// found it. Interval enclosures of every leg constraint's slack along the ray prove that the
// segment from the interior point to the end is feasible and that the first exit lies within the
// end accuracy of it, or find the exit the march missed.

#include <array>
#include <vector>

#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/tension_certify.hpp"
#include "vacts/wrench/tension_space.hpp"

namespace vacts::wrench {

/// The slacks of a quadrotor with two cables (q.s == 2), in the order of constraint_slacks (8
/// propeller bounds, then the two winch torques of a VACTS), as the certification encloses them:
/// the same real functions of the tensions (t_a, t_b) as quad_statics + constraint_slacks, with
/// the constants (doubles) the double evaluation uses. src/wrench/certify_two_cable.cpp
/// instantiates `slacks_of` for doubles and for intervals with derivatives.
class TwoCableFeasibility {
 public:
  /// From a model with q.s == 2 (build_statics_model). SI units; frames as in QuadStaticsModel.
  explicit TwoCableFeasibility(const QuadStaticsModel& q);
  /// Number of constraints: 8 propeller bounds, plus the two winch torques for a VACTS.
  [[nodiscard]] int count() const { return leg_[0].count() == 8 ? 8 : 10; }
  /// Every slack at tensions t[0], t[1] (N, of the quadrotor's first and second cable) into
  /// out[0..count()); false where the evaluation cannot be enclosed (a zero-length thrust or b2,
  /// or a tangent exit whose direction degenerates, somewhere in t): every slack unknown there.
  /// T: double, or the interval types of src/wrench/certify_interval.hpp.
  template <class T>
  bool slacks_of(const T* t, T* out) const;
  /// slacks_of in its two steps: the thrust's direction b3 (F_0) and length |f| (N) at tensions
  /// t (false: |f|^2 not above 1e-24 for every t), and the slacks given them (which a caller
  /// may have tightened: certify_two_cable.cpp's rays, docs/model.md §11 "Polygons").
  template <class T>
  bool thrust_of(const T* t, T* b3, T& fz) const;
  template <class T>
  bool slacks_from_thrust(const T* t, const T* b3, const T& fz, T* out) const;
  /// Cable k's unit direction in F_0 (payload -> quadrotor).
  [[nodiscard]] const Vec3& cable_direction(int k) const { return leg_[k].v_; }

 private:
  // The constants of each cable as a quadrotor with that cable alone would have them (the
  // quadrotor's own constants, m_j and x_G with both winches, are the same in both).
  SingleCableFeasibility leg_[2];
};

/// The enclosures of the slacks at the rays' common interior point p0 (N, in the (t_a, t_b)
/// plane), computed once for all the rays of a polygon: `ok` where they could be, `feasible`
/// where every one is >= 0.
struct RayOrigin {
  Vec2 p0 = Vec2::Zero();
  bool ok = false, feasible = false;
  std::array<double, 10> lower{}, upper{};
};
RayOrigin ray_origin(const TwoCableFeasibility& hc, const Vec2& p0);

/// What the enclosures prove about one ray of a tension polygon.
struct RayCertificate {
  /// The segment from the interior point to the ray's end is feasible and the ray's first exit
  /// lies within the end accuracy of the end (or the end is on the box of tensions, feasible up
  /// to it); with `corrected`, of the corrected end.
  bool certified = false;
  /// The enclosures proved an exit before the end (the march stepped over an infeasible part):
  /// `end` is then that exit, refined inside its boundary segment to the tolerance.
  bool corrected = false;
  double end = 0.0;    ///< the ray's end (N along the ray): the given one, or the corrected one
  int enclosures = 0;  ///< interval evaluations (cost measure)
};

/// Certifies the end `s_end` (N along the unit direction `dir` from the interior point `p0`
/// (ray_origin), in the (t_a, t_b) plane) of one ray of tension_polygon. `s_out` > s_end: the
/// infeasible end of the refinement's last bracket (within `tol` of s_end); or s_out = s_end when
/// the ray ends on the box of tensions (`at_box`: the cable ratings, the lower bounds or the
/// total-thrust bound, beyond which nothing is feasible in closed form), where the whole segment
/// must be feasible. `h` is the double feasibility along the ray (the function the march evaluated,
/// h(s) >= 0 feasible), used only to refine a corrected end. Sets the rounding mode upward while it
/// encloses and restores it (also on an exception).
template <class H>
RayCertificate certify_ray(const TwoCableFeasibility& hc, const RayOrigin& p0, const Vec2& dir,
                           double s_end, double s_out, bool at_box, double tol, H&& h);

/// One ray of a polygon for classify_rays: its unit direction in the (t_a, t_b) plane, its end
/// s_end and the end s_out >= s_end of its proof (N along it).
struct RayQuery {
  Vec2 dir = Vec2::Zero();
  double s_end = 0.0, s_out = 0.0;
};
/// What classify_rays proves of one ray: `verdict` 1 when [0, s_out] is feasible, 2 when a
/// segment [exit_a, exit_b] holding the first exit was proven (feasible before it, one boundary
/// or infeasible in it), 0 when a segment stayed undecided below the end accuracy or could not
/// be enclosed; `enclosures` the interval evaluations it took.
struct RayClass {
  int verdict = 0;
  double exit_a = 0.0, exit_b = 0.0;
  int enclosures = 0;
};
/// The interval part of certify_ray, without the refinement of a corrected end, on the n rays of
/// one polygon from the interior point p0: each ray's segments of [0, s_out], left to right, up
/// to the first one that is not feasible, cut an end accuracy (`min_width`, N) before s_end and
/// bisected where undecided. Each ray's segments and verdict are those it would have alone, but
/// the enclosures of every ray's next point or segment are evaluated together, `lanes` at a time
/// (0: the widest the processor runs, 8 with AVX-512, 4 with AVX2; 1: one by one), each lane
/// bitwise its one-by-one enclosure.
void classify_rays(const TwoCableFeasibility& hc, const RayOrigin& p0, const RayQuery* rays, int n,
                   double min_width, RayClass* out, int lanes = 0);

/// The rest of certify_ray given its classification `c` (classify_rays on [0, s_out], or on [0,
/// s_end] when `at_box`): the certificate, with a corrected end refined by `h`.
template <class H>
RayCertificate finish_ray(const RayClass& c, double s_end, bool at_box, double tol, H&& h);

/// One ray of tension_polygon as its march found it: its unit direction (the (t_a, t_b) plane),
/// the box of tensions' end smax along it, the feasible end s_hit and the infeasible end s_out
/// of the refinement's last bracket (s_out = s_hit = smax where none was found), N along the
/// ray, and the double evaluations it took.
struct RayMarch {
  Vec2 dir = Vec2::Zero();
  double smax = 0.0, s_hit = 0.0, s_out = 0.0;
  int evaluations = 0;
};

/// What certify_rays proves of a polygon's rays (docs/model.md §11 "Polygons").
struct RaysCertificate {
  bool certified = true;   ///< every ray certified (RayCertificate::certified)
  bool corrected = false;  ///< some ray's end corrected
  int evaluations = 0;     ///< the marches' double evaluations, as one ray after the other
  int enclosures = 0;      ///< the interval evaluations, as one ray after the other
};

/// Marches the K rays of a polygon from the interior point `origin` and certifies each one:
/// `march(r, r_prev)` is ray r's RayMarch, given the end r_prev (N) of the ray before it (< 0 for
/// the first), and `along(dir)` the double feasibility along the ray of direction dir (a
/// function of s, N). The result, and each ray's end in `rays[r].s_hit` (rays resized to K), are
/// those of marching and certifying one ray after the other, each march from the certified
/// (possibly corrected) end of the ray before (certify_ray, with its end's tests: at the box
/// within tol of smax, the proof 2 tol past the end); but the enclosures of all rays are
/// evaluated together (classify_rays), and the rays after a corrected one, whose marches started
/// from the end before its correction, are marched and certified again from the corrected end.
template <class March, class Along>
RaysCertificate certify_rays(const TwoCableFeasibility& hc, const RayOrigin& origin, int K,
                             double tol, March&& march, Along&& along, std::vector<RayMarch>& rays,
                             std::vector<RayQuery>& queries, std::vector<RayClass>& classes);

/// Whether any tension of the box [lo, hi] (N, in the (t_a, t_b) plane) is feasible, by interval
/// enclosures over sub-boxes, the box halved across its longer side where undecided, at most
/// `max_boxes` enclosures (added to `enclosures`), docs/model.md §11 "Polygons": 1 none (each
/// sub-box infeasible: some slack below 0 over all of it), 2 a feasible point (a sub-box every
/// slack >= 0 over, or the centre of an undecided one feasible in doubles: into *feasible), 0
/// undecided (a sub-box narrower than `min_width`, N, still undecided, or the budget spent).
int certify_empty(const TwoCableFeasibility& hc, const Vec2& lo, const Vec2& hi, int max_boxes,
                  double min_width, int& enclosures, Vec2* feasible);

/// The thrust's direction b3 (F_0) and length |f| (N) over the points p0 + s dir, s in [a, b],
/// with their derivatives in s, as the ray's segment enclosures take them (tightened from the
/// thrust's geometry, certify_two_cable.cpp; `geometric` unused). For tests.
ThrustEnclosure enclose_ray_thrust(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir,
                                   double a, double b);

/// enclose_ray_slacks on n <= 8 rays of directions dir[i] (segments [a[i], b[i]], with
/// derivatives) or, without `derivative`, at the points s = a[i] (plain intervals, dlower =
/// dupper = 0), evaluated `lanes` at a time (1, 4 or 8, at most ray_batch_lanes' width; each lane
/// bitwise the one-by-one enclosure): ok[i], out[i * 10 + k]. Returns the lanes used. For tests
/// and benchmarks.
int enclose_ray_slacks_batch(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2* dir,
                             const double* a, const double* b, int n, int lanes, bool derivative,
                             bool* ok, SlackEnclosure* out);

/// Every slack of `hc` over n <= 8 boxes of tensions [lo[i], hi[i]] (N, in the (t_a, t_b) plane;
/// plain intervals, as the emptiness proof encloses them), `lanes` at a time (1, 4 or 8, at most
/// the processor's; each lane bitwise the one-by-one enclosure): ok[i], out[i * 10 + k] (dlower
/// = dupper = 0). Returns the lanes used. For tests.
int enclose_box_slacks_batch(const TwoCableFeasibility& hc, const Vec2* lo, const Vec2* hi, int n,
                             int lanes, bool* ok, SlackEnclosure* out);

/// Every slack of `hc` over the points p0 + s dir, s in [a, b] (N along the unit direction dir
/// in the (t_a, t_b) plane), with its derivative in s (per N), by the interval arithmetic of the
/// certification (the rounding mode set upward and restored): out[0..hc.count()). False where the
/// evaluation cannot be enclosed. For tests and diagnostics.
bool enclose_ray_slacks(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double a,
                        double b, SlackEnclosure* out);

}  // namespace vacts::wrench

#include "vacts/wrench/tension_bracketing.hpp"

namespace vacts::wrench {

template <class H>
RayCertificate finish_ray(const RayClass& c, double s_end, bool at_box, double tol, H&& h) {
  RayCertificate out;
  out.end = s_end;
  out.enclosures = c.enclosures;
  const double acc = 4.0 * tol;  // the end accuracy of tension intervals (certified_end_accuracy)
  if (c.verdict == 1) {          // feasible up to s_out: right only when that is the box
    out.certified = at_box;
    return out;
  }
  if (c.verdict != 2) return out;
  const double ea = c.exit_a, eb = c.exit_b;
  if (ea >= s_end - acc) {  // the first exit within the end accuracy of the end (classify_rays
                            // cuts the ray there)
    out.certified = true;
    return out;
  }
  // An exit before the end: refined inside its segment, from a feasible to an infeasible
  // double evaluation (the guarantee of refine_boundary), else left uncertified.
  const double ha = h(ea), hb = h(eb);
  if (!(ha >= 0.0 && hb < 0.0)) return out;
  int evals = 0;
  out.end = detail::refine_boundary(h, ea, ha, eb, hb, tol, evals);
  out.corrected = true;
  out.certified = true;
  return out;
}

template <class H>
RayCertificate certify_ray(const TwoCableFeasibility& hc, const RayOrigin& p0, const Vec2& dir,
                           double s_end, double s_out, bool at_box, double tol, H&& h) {
  const RayQuery q{dir, s_end, at_box ? s_end : s_out};
  RayClass c;
  classify_rays(hc, p0, &q, 1, 4.0 * tol, &c, 1);
  return finish_ray(c, s_end, at_box, tol, h);
}

template <class March, class Along>
RaysCertificate certify_rays(const TwoCableFeasibility& hc, const RayOrigin& origin, int K,
                             double tol, March&& march, Along&& along, std::vector<RayMarch>& rays,
                             std::vector<RayQuery>& queries, std::vector<RayClass>& classes) {
  RaysCertificate out;
  rays.resize(static_cast<std::size_t>(K));
  queries.resize(static_cast<std::size_t>(K));
  classes.resize(static_cast<std::size_t>(K));
  const auto at_box = [tol](const RayMarch& m) {
    // At the box's edge (no infeasible point found, or the infeasible point within tol of the
    // edge, where the box's own slack may round below 0): feasible up to it.
    return !(m.s_out > m.s_hit) || m.s_out >= m.smax - tol;
  };
  double r_prev = -1.0;
  for (int r0 = 0; r0 < K;) {
    for (int r = r0; r < K; ++r) {
      const auto ru = static_cast<std::size_t>(r);
      rays[ru] = march(r, r_prev);
      const RayMarch& m = rays[ru];
      r_prev = m.s_hit;
      // The refinement's infeasible end can lie on the crossing to the rounding (its slack
      // ~1e-15, not provably below 0): the proof looks 2 tol past the end, within the end
      // accuracy (4 tol), and not past the box.
      const double s_check = std::min(std::max(m.s_out, m.s_hit + 2.0 * tol), m.smax);
      queries[ru] = RayQuery{m.dir, m.s_hit, at_box(m) ? m.s_hit : s_check};
    }
    const auto r0u = static_cast<std::size_t>(r0);
    classify_rays(hc, origin, queries.data() + r0u, K - r0, 4.0 * tol, classes.data() + r0u);
    int next = K;
    for (int r = r0; r < K; ++r) {
      const auto ru = static_cast<std::size_t>(r);
      RayMarch& m = rays[ru];
      const RayCertificate c = finish_ray(classes[ru], m.s_hit, at_box(m), tol, along(m.dir));
      out.evaluations += m.evaluations;
      out.enclosures += c.enclosures;
      out.certified = out.certified && c.certified;
      out.corrected = out.corrected || c.corrected;
      r_prev = c.end;
      if (c.end != m.s_hit) {  // the next rays were marched from the uncorrected end
        m.s_hit = c.end;
        next = r + 1;
        break;
      }
    }
    r0 = next;
  }
  return out;
}

}  // namespace vacts::wrench
