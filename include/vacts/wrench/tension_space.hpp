#pragma once
// Tension space T of one quadrotor (model.md section 5): the tensions of its cables for which the
// quasi-static equilibrium (statics.hpp) keeps every propeller force in P and every winch torque
// below its stall torque.
//
// s_j = 1: an interval found by scanning a feasibility function h(t) = min of the normalised slacks
// on Options::scan_points points of [tension_min, t_cap] and refining each feasible/infeasible
// boundary with a safeguarded Illinois (regula falsi) root solver to Options::tension_tolerance.
// s_j = 2: a convex polygon in (t_a, t_b) whose vertices lie on the boundary of the feasible set
// (rays from an interior point, each refined to the tolerance), counter-clockwise.

#include <vector>

#include "vacts/model/system.hpp"
#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/statics.hpp"

namespace vacts::wrench {

/// h(t): the minimum normalised slack of `constraint_slacks` at tensions t[0..s) (N), >= 0 iff the
/// equilibrium is feasible. `argmin` (optional) receives the index of the minimum constraint.
double feasibility(const QuadStaticsModel& q, const double* t, int* argmin = nullptr);

/// Upper bound (N) of any feasible tension of a single cable from the total-thrust limit
/// |f| <= F = 4 f_max: t <= -m g0 v_z + sqrt(F^2 - m^2 g0^2 (1 - v_z^2)). Returns -inf when even
/// t = 0... no tension reaches |f| <= F (discriminant < 0).
double thrust_tension_bound(const QuadStaticsModel& q);

struct TensionInterval {
  double lo = 0.0;            ///< t_min (N)
  double hi = 0.0;            ///< t_max (N)
  Limit limit = Limit::none;  ///< what bounds t_max
  int pieces = 0;             ///< feasible pieces found by the scan; 0 = empty
  int evaluations = 0;        ///< calls of the statics (cost measure)
};

/// T_i for a quadrotor with one cable (q.s == 1). Empty -> pieces = 0. Scan points below 2 are
/// treated as 2.
TensionInterval tension_interval(const QuadStaticsModel& q, const Options& options);

/// Scratch for `tension_polygon` (sized on first use, reused).
struct PolygonScratch {
  std::vector<Vec2> points;
};

struct TensionPolygon {
  bool empty = true;
  int evaluations = 0;
};

/// T_j for a quadrotor with two cables (q.s == 2): counter-clockwise convex polygon `poly` (N) of
/// boundary points of the feasible (t_a, t_b) set, Options::polygon_rays rays from the most
/// interior point of a 17 x 17 grid, each boundary located to Options::tension_tolerance along its
/// ray.
TensionPolygon tension_polygon(const QuadStaticsModel& q, const Options& options,
                               std::vector<Vec2>& poly, PolygonScratch& scratch);

/// Which constraint is violated just beyond a boundary point t (N, s entries) in direction `dir`:
/// propeller or winch_torque, or cap when the cable rating is what ends the set.
Limit limit_beyond(const QuadStaticsModel& q, const double* t_outside);

/// Counter-clockwise convex hull of 2-D points (Andrew's monotone chain); collinear points dropped.
void convex_hull_2d(std::vector<Vec2>& pts, std::vector<Vec2>& hull);

}  // namespace vacts::wrench
