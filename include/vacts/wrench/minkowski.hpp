#pragma once
// Facets of a Minkowski sum of segments and planar polygons in the wrench space R^d (d = 3 or 6),
// without a convex hull and without the product of all vertex choices (docs/model.md §10a,
// docs/wrench.md). A quadrotor with one cable (s_j = 1) adds the segment [t_min, t_max] g_i; one
// with two cables (s_j = 2) adds its tension polygon T_j mapped by its two wrench columns
// [g_a g_b] (the paper's eq:wrench, W_a = sum_j G_j T_j).
//
// A facet of a sum is a sum of one face per summand (vertex, edge, whole segment or polygon) whose
// direction spans add up to d-1 dimensions and whose normal cones meet (Gritzmann and Sturmfels
// 1993; Fukuda 2004). The enumeration walks the summands' normal fans: choose the summands that
// contribute their whole direction span (a segment's direction, a polygon's plane), then polygons
// that contribute one edge each; the last of these is not enumerated: the others fix a 2-D space
// of normals, which the last polygon's plane sees as a linear image, so its admissible edges are
// those whose outward normals lie in the image of the arc allowed by the cone conditions of the
// others, found by binary search on its sorted edge normals. Each facet is kept only from its
// canonical choice (the greedy basis of its faces, wholes first, then edges, in summand order), so
// facets with the same normal (parallel edges or planes in different summands) appear once.

#include <cstdint>
#include <vector>

#include "vacts/wrench/analysis.hpp"

namespace vacts::wrench {

/// Tolerances of the facet enumeration, on unit directions and unit normals: a direction adds a
/// dimension when its Gram-Schmidt residual exceeds kMinkowskiRankTol (the same value as the
/// hyperplane shifting's kRankTol); a polygon's face is its whole plane when the normal's
/// projection on the plane is below it, an edge when the projection's angle is within
/// kMinkowskiAngleTol (rad) of the edge's outward normal.
inline constexpr double kMinkowskiRankTol = 1e-9;
inline constexpr double kMinkowskiAngleTol = 1e-9;

/// One summand after reduction to its true dimension (a polygon whose wrench columns are parallel,
/// or whose tension polygon is a segment or a point, is reduced to a segment or a point).
struct Summand {
  int dim = 0;                 ///< 0 point, 1 segment, 2 polygon
  Vec6 origin = Vec6::Zero();  ///< point; segment start; polygon: origin of the local frame
  Vec6 u = Vec6::Zero();       ///< segment: end - start
  Vec6 unit = Vec6::Zero();    ///< segment: u / |u|
  Vec6 e1 = Vec6::Zero(), e2 = Vec6::Zero();  ///< polygon: orthonormal basis of its plane
  int first = 0;                              ///< polygon: first vertex / edge in MinkowskiScratch
  int count = 0;                              ///< polygon: number of vertices (= edges), >= 3
  int rot = 0;      ///< polygon: edge with the smallest outward-normal angle
  int source = -1;  ///< caller's index (quadrotor), for reports
};

/// The sum's description and scratch, sized once (reserve) and refilled for every configuration.
/// Polygon vertices are in the local (e1, e2) coordinates of their summand, counter-clockwise.
struct MinkowskiScratch {
  int d = 3;
  std::vector<Summand> summands;
  std::vector<Vec2> local;    ///< polygon vertices (local coordinates, N)
  std::vector<Vec2> normal2;  ///< outward unit normal of edge k (from vertex k to k+1), local
  std::vector<double> angle;  ///< sorted outward-normal angles of each polygon (rad, in [-pi, pi])
  std::vector<int> sorted_edge;  ///< edge index of each sorted angle
  std::vector<Vec6> edge;        ///< unit edge directions in R^d
  std::vector<Vec6> point;  ///< polygon vertices in R^d (filled by minkowski_margin, for its bound)
  std::vector<Vec2> hull_in, hull_out;  ///< 2-D hull scratch
  std::vector<int> choice;  ///< per summand during the enumeration: -2 none, -1 whole, k edge
  /// Per edge, during the margin's seed search (docs/model.md §10c): whether the edge is near the
  /// best direction found so far (1) or skipped (0).
  std::vector<std::uint8_t> window;
  /// Sizes the scratch for `summands` summands of at most `max_vertices` vertices each.
  void reserve(int summands, int max_vertices);
  /// Starts a new sum in R^d (d = 3 or 6).
  void clear(int dim);
};

/// Adds the segment {t g : lo <= t <= hi} (g: wrench column in R^d, lo <= hi tensions in N); a
/// zero-length segment or zero column is a point.
void add_segment(MinkowskiScratch& s, const Vec6& g, double lo, double hi, int source = -1);

/// Adds the polygon {t_a g_a + t_b g_b : (t_a, t_b) in T} for the counter-clockwise tension
/// polygon T with `count` vertices t (N); g_a, g_b: the two cables' wrench columns in R^d. Parallel
/// columns or a degenerate polygon reduce it to a segment or a point.
void add_polygon(MinkowskiScratch& s, const Vec6& ga, const Vec6& gb, const Vec2* t, int count,
                 int source = -1);

enum class MinkowskiStatus : std::uint8_t {
  ok,
  flat,  ///< the summands' directions do not span R^d: W_a has no interior (no facets)
};

/// Support value h(n) = max_{w in sum} n . w (N) for n in R^d (any length), as the sum of the
/// summands' supports (each polygon's by binary search on its edge normals).
double support(const MinkowskiScratch& s, const Vec6& n);

/// The same by brute force over every vertex of every summand (tests).
double support_brute_force(const MinkowskiScratch& s, const Vec6& n);

/// Facets {n . w <= offset} of the sum (unit outward normals, offset = support value), appended
/// to `facets` after clear. `candidates` receives the number of candidate normals solved for.
/// Allocates only when `facets` grows beyond its capacity.
MinkowskiStatus minkowski_facets(MinkowskiScratch& s, std::vector<Facet>& facets,
                                 std::uint64_t& candidates);

/// The capacity margin of the sum against a required box, without listing the facets
/// (docs/model.md §10c): `facet` is the facet that capacity_margin would pick from the full list
/// of minkowski_facets (the first, in the enumeration's order, with the smallest margin
/// d - n . w_r - sum_c |n_c| half_c), found by branch and bound over the same choices.
struct MinkowskiMargin {
  MinkowskiStatus status = MinkowskiStatus::ok;
  bool found = false;                 ///< false only if the sum has no facet (flat)
  Facet facet;                        ///< the limiting facet (unit normal, offset = support value)
  std::uint64_t candidates = 0;       ///< candidate normals checked in full
  std::uint64_t pruned_branches = 0;  ///< partial choices cut by the region bound
  std::uint64_t pruned_candidates = 0;  ///< candidate normals cut by their quick bound
  /// The threshold tau the walk started from (N): max(0, the smallest g(n) over the seed's unit
  /// directions, docs/model.md §10c), an upper bound of gamma when gamma >= 0 (tests check it).
  double seed = model::kInf;
};

/// Estimated candidate normals (estimate_work) of a sum above which minkowski_margin widens its
/// seed search (docs/model.md §10c): below it, the wider search would cost more than it saves.
inline constexpr double kMinkowskiLongWalk = 1e5;

/// The limiting facet of the sum for the required box center +- half (w_r and the disturbance
/// half-widths, N and N m / L, first d components used, half >= 0). The seed search is widened
/// when the full walk's estimated candidate normals exceed `long_walk` (tests pass 0 to widen
/// it always); the result never depends on it. Allocates nothing beyond the scratch's reserve.
MinkowskiMargin minkowski_margin(MinkowskiScratch& s, const Vec6& center, const Vec6& half,
                                 double long_walk = kMinkowskiLongWalk);

/// The enumeration's size before it runs (vacts check): summands by kind, the largest polygon, and
/// an estimate of the candidate normals (the sum over the choices of whole summands and edge
/// polygons of the edges enumerated, each last polygon counted at K_last / 2 admissible edges).
struct WorkEstimate {
  int dimension = 3;
  int polygons = 0;
  int segments = 0;
  int polygon_vertices = 0;    ///< K (the largest)
  double candidate_faces = 0;  ///< estimate of the candidate normals (may be large: a double)
};

/// The estimate for a sum in R^d of `segments` segments and `polygons` polygons with K vertices
/// each, all in general position.
WorkEstimate estimate_work(int d, int segments, int polygons, int K);

/// The estimate for a System analysed with `options` (s_j = 1 quadrotors are segments, s_j = 2
/// quadrotors polygons of Options::polygon_rays vertices).
WorkEstimate estimate_work(const model::System& sys, const Options& options);

}  // namespace vacts::wrench
