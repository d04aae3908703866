#pragma once
// The four-space wrench analysis of one configuration: P -> H -> T -> W_a -> capacity margin
// (the paper's section "Wrench Analysis"; docs/model.md §4-§5).
//
// Hot path: `analyze` runs millions of times in a sweep. It allocates nothing once the Workspace is
// sized from the System's shape (n, m, s_j, payload type), throws nothing and prints nothing: every
// failure is a Status in the Analysis.

#include <array>
#include <cstdint>
#include <vector>

#include "vacts/model/system.hpp"

namespace vacts::wrench {

using model::Mat3;
using model::Vec2;
using model::Vec3;
using model::Vec6;

enum class Status : std::uint8_t {
  ok,          ///< analysis complete; capacity_margin finite (may be negative)
  infeasible,  ///< empty tension space or flat W_a: capacity_margin = -inf
  error,       ///< the configuration cannot be analysed (see Analysis::error)
};

/// Why an analysis ended with Status::infeasible.
enum class InfeasibleReason : std::uint8_t {
  none,
  empty_tension_space,  ///< some quadrotor's tension interval or polygon is empty
  flat_wrench_set,      ///< the cable wrenches do not span R^d: W_a has no interior
};

/// What bounds a cable's upper tension t_max.
enum class Limit : std::uint8_t { none, propeller, winch_torque, cap };

/// Why an analysis ended with Status::error (no strings on the hot path; see message()).
enum class ErrorCode : std::uint8_t {
  none,
  bad_shape,          ///< the System does not match the Workspace it was sized for
  invalid_parameter,  ///< a parameter is non-finite or out of range (defence in depth)
  hull_failed,        ///< the convex hull backend threw (no longer produced by analyze: kept
                      ///< for the table's error strings)
};

const char* to_string(Status s);
const char* to_string(Limit l);
const char* to_string(InfeasibleReason r);
const char* message(ErrorCode e);

struct CableResult {
  double tension_min = 0.0;   ///< lower end of the tension interval (N)
  double tension_max = 0.0;   ///< upper end t_max (N)
  Limit limit = Limit::none;  ///< what bounds t_max
  int pieces = 0;             ///< number of disjoint feasible pieces found (s_j = 1); 0 = empty
  /// s_j = 1: the interval, its piece count and limit are certified (docs/model.md §11); s_j = 2:
  /// every ray of the quadrotor's polygon is (§11 "Polygons": its ends are the rays' first exits,
  /// the limit is not part of it). False where certification could not close (reported, never
  /// silent), or was switched off.
  bool certified = false;
  /// Certification found what the scan or the ray search missed and replaced it (a piece, an
  /// exit, a polygon the grid called empty): the values are the certified ones, not the
  /// uncertified analysis' (docs/model.md §11).
  bool corrected = false;
};

struct QuadrotorResult {
  int cables = 0;           ///< s_j
  double thrust_max = 0.0;  ///< fz_hi(m_b) at the tension upper bound(s) (N)
  std::array<double, 4>
      propeller_forces_at_tension_max{};  ///< f_p (N) at t_max (s_j = 1) or at the
                                          ///< polygon vertex maximising t_a + t_b
  Mat3 attitude = Mat3::Identity();       ///< R_j at the tension upper bound(s)
  std::vector<Vec2> polygon;              ///< s_j = 2: (t_a, t_b) vertices, counter-clockwise (N)
};

/// A facet n . w <= offset of W_a, |n| = 1, in the (scaled) wrench space of `dimension` 3 or 6.
struct Facet {
  Vec6 normal = Vec6::Zero();  ///< only the first `dimension` components are used
  double offset = 0.0;
};

struct WrenchSet {
  int dimension = 3;  ///< 3 (point mass) or 6 (rigid payload, moments / L)
  std::vector<Facet> facets;
  std::vector<Vec6> vertices;  ///< filled only when Options::want_vertices
  /// want_vertices was asked but the vertices were not computed: a 6-D coupled sum of more than
  /// 1000 points (its CGAL hull is too slow); the facets are exact all the same.
  bool vertices_omitted = false;
  std::uint64_t candidate_count = 0;  ///< generator subsets (HSM) or candidate normals examined
  /// false: a coupled W_a searched for its limiting facet alone (Options::list_facets off):
  /// `facets` holds that facet only, `facets_pruned` counts the branches and candidates skipped.
  bool facets_listed = true;
  std::uint64_t facets_pruned = 0;
};

struct Analysis {
  Status status = Status::error;
  ErrorCode error = ErrorCode::none;
  InfeasibleReason reason = InfeasibleReason::none;  ///< set when status is infeasible
  double capacity_margin =
      -model::kInf;  ///< gamma (N, or N and N m/L mixed in 6-D); -inf if infeasible
  std::vector<CableResult> cables;
  std::vector<QuadrotorResult> quadrotors;
  WrenchSet wrench_set;
  Vec6 required_center = Vec6::Zero();  ///< w_r (first `dimension` components)
  std::vector<Vec6> required_vertices;  ///< the 2^d disturbance-box vertices (duplicates removed)
  int limiting_facet = -1;              ///< index of the facet that sets gamma
  int limiting_vertex = -1;             ///< index into required_vertices that sets gamma
};

struct Options {
  bool want_vertices = false;  ///< compute W_a's vertices (analyze --json); off in sweeps
  /// List every facet of a coupled W_a (some s_j = 2; analyze, tests). Off (sweeps, optimisation,
  /// best yaw): the limiting facet alone is found by branch and bound (docs/model.md §10c), with
  /// the same gamma, limiting facet and vertex; WrenchSet::facets then holds that facet only. The
  /// zonotope path (every s_j = 1) always lists its facets.
  bool list_facets = false;
  double tension_tolerance = 1e-9;  ///< absolute tolerance of tension-interval ends (N)
  int scan_points = 16;   ///< bracketing grid of each tension interval (s_j = 1), docs/wrench.md
  int polygon_rays = 64;  ///< boundary rays of each s_j = 2 tension polygon
  /// Certify every tension interval by interval enclosures of its slacks (docs/model.md §11).
  /// Opt-in for sweeps (`vacts sweep --certify`, or the study's analysis.certify): about 2x a
  /// row's CPU time today, and the default tables must keep their speed; uncertified rows are
  /// counted in results.json. `vacts analyze` and optimum.json's cross-checks always certify.
  bool certify = false;
  /// Continuation along a sweep's fastest axis (docs/model.md §11b): each tension-interval
  /// boundary starts from the extrapolation of the previous analyses' boundaries in the same
  /// Workspace (one evaluation step instead of ~3), so consecutive analyses must be consecutive
  /// rows of the axis and the Workspace must be reset (reset_continuation) where the rows stop
  /// being so. The ends keep their guarantee (feasible, within tension_tolerance of an infeasible
  /// point) with other last bits than without. Opt-in: `vacts sweep --continuation` or the
  /// study's analysis.continuation; sweep::RowEngine does the resets.
  bool continuation = false;
};

/// Scratch memory for `analyze`, sized once from a System's shape and reused for every row.
class Workspace {
 public:
  explicit Workspace(const model::System& shape, const Options& options = {});
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  [[nodiscard]] const Options& options() const;
  struct Impl;
  Impl& impl() { return *impl_; }
  [[nodiscard]] const Impl& impl() const { return *impl_; }

 private:
  Impl* impl_;
};

/// Runs the four-space analysis of `sys` (which must have the shape the Workspace was made for) and
/// returns a reference to the result stored in the Workspace, valid until the next call.
const Analysis& analyze(const model::System& sys, Workspace& ws);

/// analyze(sys_a, ws_a) and analyze(sys_b, ws_b), their results (in the two Workspaces) the same,
/// bit for bit: two rows of a sweep at once. Where every quadrotor of both holds one cable, the
/// boundary refinements of both rows' tension intervals advance in lockstep, one vector
/// evaluation per step for all of them (each refinement is a chain of sequential evaluations,
/// latency-bound: two rows' chains overlap where one row's leave the vector half empty). Otherwise
/// (two-cable quadrotors, more than FeasibilityLanes::kConfigs quadrotors, or Workspaces whose
/// settings differ) each is analysed alone. The Workspaces must be different.
/// With Options::continuation (both Workspaces; docs/model.md §11b) the two are consecutive rows
/// of a sweep, continued from ws_a's state alone, which then holds both rows: together, both
/// rows' boundaries are extrapolated from the rows before the pair (the second two rows on);
/// otherwise (a row that is an error before its tension intervals, or the fallbacks above) row
/// b continues from row a, as analyze would one after the other. So b's results are not
/// analyze(sys_b)'s of any one Workspace, but a function of the rows before the pair and the
/// pair alone; ws_b's own continuation state is not used.
std::array<const Analysis*, 2> analyze_pair(const model::System& sys_a, Workspace& ws_a,
                                            const model::System& sys_b, Workspace& ws_b);

/// Forgets what continuation (Options::continuation) learnt from the Workspace's previous
/// analyses: the next analysis refines as without continuation. No-op without it.
void reset_continuation(Workspace& ws);

/// Exchanges what continuation learnt between two Workspaces of one System's shape (the row
/// engine's two slots share one state: sweep::RowEngine).
void swap_continuation(Workspace& a, Workspace& b);

/// Continuation's predictions since the Workspace was made: `hits` closed their boundary in one
/// step, `misses` needed more (cost measure, benchmarks and tests).
struct ContinuationCounts {
  long long hits = 0, misses = 0;
};
[[nodiscard]] ContinuationCounts continuation_counts(const Workspace& ws);

}  // namespace vacts::wrench
