#pragma once
// Tension space T of one quadrotor (docs/model.md §5): the tensions of its cables for which the
// quasi-static equilibrium (statics.hpp) keeps every propeller force in P and every winch torque
// below its stall torque.
//
// s_j = 1: an interval found by scanning a feasibility function h(t) = min of the normalised slacks
// on Options::scan_points points of [tension_min, t_cap] (SingleCableFeasibility, batched) and
// refining each feasible/infeasible boundary by secant steps on the constraint violated there, to
// Options::tension_tolerance (docs/wrench.md).
// s_j = 2: a convex polygon in (t_a, t_b) whose vertices lie on the boundary of the feasible set
// (rays from an interior point, each refined to the tolerance), counter-clockwise.

#include <cstdint>
#include <vector>

#include "vacts/model/system.hpp"
#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/statics.hpp"

namespace vacts::wrench {

/// h(t): the minimum normalised slack of `constraint_slacks` at tensions t[0..s) (N), >= 0 iff the
/// equilibrium is feasible. `argmin` (optional) receives the index of the minimum constraint.
double feasibility(const QuadStaticsModel& q, const double* t, int* argmin = nullptr);

/// feasibility at n <= kFeasibilityEach points: h[i] at tensions t[i * q.s .. (i + 1) * q.s)
/// (N), bitwise feasibility of each point, by quad_statics' three steps each done for every point
/// before the next (as quad_statics_each), so that the points' chains of square roots and
/// divisions overlap instead of each waiting on itself.
inline constexpr int kFeasibilityEach = 4;
void feasibility_each(const QuadStaticsModel& q, const double* t, int n, double* h);

/// Upper bound (N) of any feasible tension of a single cable from the total-thrust limit
/// |f| <= F = 4 f_max: t <= -m g0 v_z + sqrt(F^2 - m^2 g0^2 (1 - v_z^2)). Returns -inf when even
/// t = 0... no tension reaches |f| <= F (discriminant < 0).
double thrust_tension_bound(const QuadStaticsModel& q);

/// h(t) of a quadrotor with one cable (s_j = 1), specialised for the tension-interval search: the
/// same quantities as quad_statics + constraint_slacks (docs/model.md §4), with everything that
/// does not depend on t folded into constants once per configuration, and no QuadStaticsState
/// written. The scan and the root refinement call it ~25 times per cable and per sweep row, so it
/// is the innermost loop of a sweep. Results equal `feasibility` to rounding (tests hold them to
/// 1e-13 in normalised slack); `argmin` gets the same constraint index.
class FeasibilityLanes;
class TwoCableFeasibility;
namespace detail {
struct CertifySteps;  // the steps of slacks_of (src/wrench/certify_steps.hpp)
/// The constants of the slack kernel (tension_kernel.cpp), one set (V = double) or one per point
/// (V = double[FeasibilityLanes::kPoints]).
template <class V>
struct KernelConstants {
  V vx, vy, vz, W, cyaw, syaw, gx, gy, gz;
  V inv2r, inv4k, f_min, f_max, inv_f, rd, tau_max, inv_tau, a, side_rd;
  V Rw[9];  // F_w in F_j, row-major
  V xw[3], p[3];
};
}  // namespace detail

class SingleCableFeasibility {
 public:
  /// From a model with q.s == 1 (build_statics_model). SI units; frames as in QuadStaticsModel.
  explicit SingleCableFeasibility(const QuadStaticsModel& q);
  /// Minimum normalised slack (>= 0 feasible) at tension t (N) of the quadrotor's cable.
  double operator()(double t, int* argmin = nullptr) const;
  /// Every normalised slack at tension t (N), in the order of constraint_slacks, into
  /// out[0..count()); returns their minimum and its (first) index in `argmin`.
  double slacks(double t, double* out, int& argmin) const;
  /// Batch form for the scan: n tensions t[0..n) (N, n <= kBatch) -> slacks out[k * kBatch + i]
  /// of constraint k at t[i], minima h[i] and their indices arg[i]. The points are independent,
  /// so the kernel runs constraint by constraint over all of them: the sqrt/div latency chain
  /// of one evaluation overlaps with the others' (and the loops vectorise). Same operations in
  /// the same order as `slacks`, hence bitwise the same values.
  static constexpr int kBatch = 16;
  /// Two points t[0], t[1] at once (the closing pair of a refinement): slacks into out0 and out1,
  /// minima and their indices.
  void slacks2(const double* t, double* out0, double* out1, double& h0, double& h1, int& arg0,
               int& arg1) const;
  void slacks_batch(const double* t, int n, double* out, double* h, int* arg) const;
  /// Number of constraints: 8 propeller bounds, plus the winch torque for a VACTS.
  [[nodiscard]] int count() const { return exit_ == ExitKind::attach ? 8 : 9; }

  /// The same slacks as `slacks`, in any arithmetic T that has +, -, *, /, sqrt and a
  /// construction from double, and sq, mul_pos, nonneg, times_t (src/wrench/certify_kernel.cpp
  /// instantiates it for interval values with their derivatives, docs/model.md §11):
  /// out[0..count()) at tension t (N). Returns false where the evaluation cannot be enclosed (a
  /// zero-length thrust or b2, or a tangent exit whose direction degenerates, anywhere in t): the
  /// caller treats every slack as unknown there.
  template <class T>
  bool slacks_of(const T& t, T* out) const;

 private:
  template <int n>
  [[gnu::always_inline]] inline void kernel(const double* t, double* out, double* h,
                                            int* arg) const;
  void full_batch(const double* t, double* out, double* h, int* arg) const;
  void full_batch_avx2(const double* t, double* out, double* h, int* arg) const;
  void full_batch_avx512(const double* t, double* out, double* h, int* arg) const;
  /// The kernel's constants into c (point i of a per-point set; ignored for V = double).
  template <class V>
  [[gnu::always_inline]] inline void constants(detail::KernelConstants<V>& c, int i) const;
  friend class FeasibilityLanes;
  friend class TwoCableFeasibility;  // a leg's constants, one per cable
  friend struct detail::CertifySteps;
  ExitKind exit_;
  Vec3 v_;    // cable direction in F_0 (unit)
  double W_;  // m_j g0 (N)
  Vec3 WxG_;  // m_j g0 x_G (N m), x_G in F_j
  double cy_, sy_;
  double inv2r_, inv4k_, f_min_, f_max_, inv_f_;
  double rd_, tau_max_, inv_tau_;
  double a_, side_rd_;  // axial offset (m), side * r_d (m)
  Mat3 Rw_;             // F_w in F_j
  Vec3 xw_;             // winch origin in F_j (m)
  Vec3 point_;          // x_I in F_j for the fixed and attach exits (m)
};

/// Several quadrotors' h(t) evaluated together, two points each (docs/sweep.md "Figures"): the
/// refinements of the quadrotors of one configuration are independent chains of sequential
/// evaluations (each waits for the last), so one evaluation of all of them, the points in vector
/// lanes with each lane's own constants, costs about the latency of one. Point i belongs to
/// configuration i / 2; the operations are those of SingleCableFeasibility::slacks in the same
/// order, hence bitwise the same values. Up to kNarrow configurations (a sweep row of the case
/// study: 3 quadrotors) are evaluated as one vector of kPoints / 2 points; more (two rows at once,
/// tension_intervals over pointers) as kPoints, two independent vectors whose chains overlap.
class FeasibilityLanes {
 public:
  static constexpr int kConfigs = 8;
  static constexpr int kPoints = 2 * kConfigs;
  static constexpr int kNarrow = kConfigs / 2;
  /// The configurations hc[0..n) (1 <= n <= kConfigs; they must outlive nothing: the constants are
  /// copied). False, and nothing usable, when n is out of range or their exit kinds differ.
  bool set(const SingleCableFeasibility* const* hc, int n);
  /// Number of points `evaluate` computes: 2 * kNarrow when the configurations set fit in it,
  /// else kPoints.
  [[nodiscard]] int points() const { return n_ <= kNarrow ? 2 * kNarrow : kPoints; }
  /// Every slack at t[0..points()) (N): out[k * SingleCableFeasibility::kBatch + i], the minima
  /// h[i] and their first indices arg[i], as SingleCableFeasibility::slacks_batch.
  void evaluate(const double* t, double* out, double* h, int* arg) const;

 private:
  void evaluate_avx2(const double* t, double* out, double* h, int* arg) const;
  void evaluate_avx512(const double* t, double* out, double* h, int* arg) const;
  void evaluate_wide_avx2(const double* t, double* out, double* h, int* arg) const;
  void evaluate_wide_avx512(const double* t, double* out, double* h, int* arg) const;
  alignas(64) detail::KernelConstants<double[kPoints]> c_{};
  ExitKind exit_ = ExitKind::tangent;
  int nc_ = 9;
  int n_ = 1;
};

struct TensionInterval {
  double lo = 0.0;            ///< t_min (N)
  double hi = 0.0;            ///< t_max (N)
  Limit limit = Limit::none;  ///< what bounds t_max
  int pieces = 0;             ///< feasible pieces found by the scan; 0 = empty
  int evaluations = 0;        ///< calls of the statics (cost measure)
  /// docs/model.md §11: true when interval enclosures of the slacks proved the piece count, the
  /// piece kept and its limit (every end within the certified bracket); false where they could
  /// not (a tangency, or a degenerate attitude, narrower than the end accuracy). Certification
  /// off (Options::certify): false.
  bool certified = false;
  bool corrected = false;  ///< certification found what the scan missed and replaced it
  int enclosures = 0;      ///< interval evaluations of the certification (cost measure)
};

/// T_i for a quadrotor with one cable (q.s == 1). Empty -> pieces = 0. Scan points below 2 are
/// treated as 2.
TensionInterval tension_interval(const QuadStaticsModel& q, const Options& options);

/// tension_interval of the quadrotors q[0..n) (each q.s == 1), out[0..n): the same values, computed
/// together: the boundary refinements of up to FeasibilityLanes::kConfigs quadrotors advance in
/// lockstep, one vector evaluation per step for all of them (a sweep row's quadrotors are
/// independent, and each refinement is a chain of sequential evaluations). With certification,
/// more than kBatch scan points, or many boundaries, one by one as tension_interval.
void tension_intervals(const QuadStaticsModel* q, int n, const Options& options,
                       TensionInterval* out);
/// The same for quadrotors given by pointers, *q[j] -> *out[j]: the quadrotors of two rows of a
/// sweep at once (wrench::analyze_pair), whose refinements then advance in lockstep too (up to
/// FeasibilityLanes::kConfigs of them). Each out[j] is what tension_interval(*q[j]) gives.
void tension_intervals(const QuadStaticsModel* const* q, int n, const Options& options,
                       TensionInterval* const* out);

/// Continuation along a sweep's fastest axis (docs/model.md §11b, Options::continuation): what the
/// previous rows' boundary refinements found, quadrotor by quadrotor, so that the next row's
/// refinements start from an extrapolated boundary instead of the scan's interpolation. A row's
/// result then depends on the rows before it since the last reset (sweep::RowEngine resets it
/// on a grid of row indices that no thread count, chunk size, shard or rank changes).
struct TensionContinuation {
  static constexpr int kBoundaries = 16;  ///< SingleCableFeasibility::kBatch: a scan's most
  static constexpr int kHistory = 4;      ///< rows kept: a cubic through the last four
  /// One quadrotor's boundaries in the order the scan walks them: their kinds (bit b set: the
  /// b-th starts a feasible run), and the refinement's last estimates of each, newest first.
  struct Track {
    int boundaries = -1;  ///< -1: no previous row (or its boundaries were not refined together)
    std::uint32_t starts = 0;
    int rows = 0;  ///< consecutive rows with this shape of boundaries, at most kHistory
    double x[kBoundaries][kHistory] = {};
  };
  std::vector<Track> tracks;       ///< one per quadrotor
  long long hits = 0, misses = 0;  ///< predictions that closed at once, or did not (cost measure)
  /// Forgets every track (sizes kept): the next row refines as without continuation.
  void reset() {
    for (Track& t : tracks) {
      t.boundaries = -1;
      t.rows = 0;
    }
  }
};

/// tension_intervals with continuation: as above, each boundary's first estimate extrapolated
/// from `cont`'s tracks of the previous rows (q[j]'s track is cont->tracks[j], j = 0..n-1),
/// evaluated as the closing pair at once; `cont` then holds
/// this row's estimates. The reported ends keep their guarantee (feasible, within
/// Options::tension_tolerance of an infeasible point), but their last bits depend on the path,
/// so they differ from tension_intervals' within that tolerance. nullptr: tension_intervals.
void tension_intervals(const QuadStaticsModel* q, int n, const Options& options,
                       TensionInterval* out, TensionContinuation* cont);

/// tension_intervals with continuation over consecutive rows of a sweep at once
/// (wrench::analyze_pair, docs/model.md §11b): q[0..n) are the quadrotors of `rows` rows (1 or
/// 2; n / rows each, row by row, n <= FeasibilityLanes::kConfigs), quadrotor j of every row on
/// cont->tracks[j]. Each row's boundaries are extrapolated from the rows before these (the
/// second row two rows on), their refinements advance in lockstep, and the tracks then hold
/// the rows in order. With rows = 1 the same as tension_intervals(q, n, options, out, cont).
/// Throws std::invalid_argument otherwise.
void tension_intervals(const QuadStaticsModel* const* q, int n, const Options& options,
                       TensionInterval* const* out, TensionContinuation* cont, int rows);

/// Scratch for `tension_polygon` (sized on first use, reused).
struct PolygonScratch {
  std::vector<Vec2> points;
};

struct TensionPolygon {
  bool empty = true;
  int evaluations = 0;
  /// docs/model.md §11 "Polygons" (Options::certify): every ray's end proven its first exit
  /// within the end accuracy, the segment from the interior point to it feasible (certify_ray);
  /// false where one could not be, or certification is off.
  bool certified = false;
  bool corrected = false;  ///< some ray's end was an exit the march stepped over, and corrected
  int enclosures = 0;      ///< interval evaluations of the certification (cost measure)
};

/// T_j for a quadrotor with two cables (q.s == 2): counter-clockwise convex polygon `poly` (N) of
/// boundary points of the feasible (t_a, t_b) set, Options::polygon_rays rays from an interior
/// point (the best of a 9 x 9 grid, improved by a compass search), each boundary located to
/// Options::tension_tolerance along its ray: bracketed around the previous ray's distance when
/// that brackets it, else by a 16-point march (docs/wrench.md). With Options::certify, each ray's
/// end is then certified, or corrected, by interval enclosures along the ray (certify_ray).
TensionPolygon tension_polygon(const QuadStaticsModel& q, const Options& options,
                               std::vector<Vec2>& poly, PolygonScratch& scratch);

/// Which constraint is violated just beyond a boundary point t (N, s entries) in direction `dir`:
/// propeller or winch_torque, or cap when the cable rating is what ends the set.
Limit limit_beyond(const QuadStaticsModel& q, const double* t_outside);

/// Counter-clockwise convex hull of 2-D points (Andrew's monotone chain); collinear points dropped.
void convex_hull_2d(std::vector<Vec2>& pts, std::vector<Vec2>& hull);

}  // namespace vacts::wrench
