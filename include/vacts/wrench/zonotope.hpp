#pragma once
// Facets of a zonotope Z = c + sum_i [-1, 1] h_i g_i by hyperplane shifting (Bouchard, Gosselin and
// Moore 2010; docs/model.md §5): every (d-1)-subset of generators of rank d-1 spans a hyperplane
// with normal n; the two facets are n . w <= n . c + sum_i h_i |n . g_i| and the same with -n.
//
// The normals are enumerated as: for every (d-2)-subset Q (lexicographic), an orthonormal basis
// (e1, e2) of Q's orthogonal complement (Householder QR), then for every later generator g_k,
// n = (g_k . e2) e1 - (g_k . e1) e2, which is orthogonal to Q and g_k. Several subsets spanning the
// same hyperplane (degenerate generators) are counted once: the subset is kept only if it is the
// greedy (lexicographically first) basis of the generators lying in that hyperplane.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "vacts/model/geometry.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::wrench {

// ---------------------------------------------------------------------------------------------
// Templated kernels of the hyperplane shifting, on the scalar type S: double in `analyze` and
// `sweep` (hyperplane_shifting below), Eigen's AutoDiffScalar in the smooth optimiser
// (src/optimize/design_impl.hpp), which differentiates them by forward-mode AD instead of
// separate Jacobian outputs: its design derivatives arrive already seeded in the generators and
// the tension ends (implicit derivatives), and the chain rule through these short formulas is
// what AD does without a second copy of them. The double instantiation has no derivative cost.
// ---------------------------------------------------------------------------------------------

template <class S>
using Vec6T = Eigen::Matrix<S, 6, 1>;

/// The value of a scalar (double itself, or an AutoDiffScalar's value): tolerances and pivots
/// are decided on values, so that both instantiations take the same branches.
template <class S>
double value_of(const S& x) {
  if constexpr (std::is_arithmetic_v<S>) {
    return static_cast<double>(x);
  } else {
    return x.value();
  }
}

/// Lexicographic successor of the k-subset c[0..k) (increasing) of {0, ..., n-1}: false after the
/// last one. Both the double path (its (d-2)-prefixes) and the optimiser (its pairs and
/// 5-subsets) enumerate generator subsets in this order, so facet j means the same subset in both.
inline bool next_combination(int* c, int k, int n) {
  int i = k - 1;
  while (i >= 0 && c[i] == n - k + i)
    --i;
  if (i < 0) return false;
  ++c[i];
  for (int j = i + 1; j < k; ++j)
    c[j] = c[j - 1] + 1;
  return true;
}

/// Wrench generator of a cable (docs/model.md §5): g = [v; (x_B x v)/L] in 6-D (rigid payload),
/// g = [v; 0] in 3-D. v: cable direction R_p u_i in F_0 (unit, payload -> quadrotor); xb: R_p x_B,i
/// (m, F_0); L: moment scale (m). The moment rows are N m / L per newton of tension.
template <class S>
Vec6T<S> wrench_generator_t(int d, const model::Vec3T<S>& v, const model::Vec3T<S>& xb,
                            const S& L) {
  Vec6T<S> g = Vec6T<S>::Zero();
  g.template head<3>() = v;
  if (d == 6) g.template tail<3>() = xb.cross(v) / L;
  return g;
}

/// The zonotope of a tension box [lo_i, hi_i] (N): Z = c + sum_i [-1, 1] h_i g_i with
/// c = sum_i (lo_i + hi_i)/2 g_i and h_i = (hi_i - lo_i)/2 (docs/model.md §5). V: the generator
/// vector type (3- or 6-vector of S); c in the generators' units times N.
template <class S, class V>
void segment_zonotope_t(const V* g, const S* lo, const S* hi, int m, V& c, S* h) {
  c.setZero();
  for (int i = 0; i < m; ++i) {
    c += S(0.5) * (lo[i] + hi[i]) * g[i];
    h[i] = S(0.5) * (hi[i] - lo[i]);
  }
}

/// Unit generator u = g/|g| (first D components) and its weight h |g| (N), the form the support
/// below sums over. Returns |g| (0: u untouched).
template <int D, class S, class V>
S unit_generator_t(const V& g, const S& h, V& u, S& weight) {
  using std::abs;
  const S gn = g.template head<D>().norm();
  weight = abs(h) * gn;
  if (value_of(gn) > 0) {
    u.setZero();
    u.template head<D>() = g.template head<D>() / gn;
  }
  return gn;
}

/// Normal of the plane spanned by two generators in 3-D: a x b (unnormalised; zero when they
/// are parallel). a, b: 3-vectors of any common scale.
template <class S>
model::Vec3T<S> pair_normal_t(const model::Vec3T<S>& a, const model::Vec3T<S>& b) {
  return a.cross(b);
}

/// det(A) of an N x N matrix by Gaussian elimination with partial pivoting on the values; 0 when
/// a pivot is below 1e-12 of the largest entry (numerically singular).
template <class S, int N>
S determinant_pivot_t(Eigen::Matrix<S, N, N> A) {
  double scale = 0.0;
  for (int r = 0; r < N; ++r) {
    for (int c = 0; c < N; ++c)
      scale = std::max(scale, std::abs(value_of(A(r, c))));
  }
  S det = S(1.0);
  for (int k = 0; k < N; ++k) {
    int piv = k;
    for (int r = k + 1; r < N; ++r)
      if (std::abs(value_of(A(r, k))) > std::abs(value_of(A(piv, k)))) piv = r;
    if (!(std::abs(value_of(A(piv, k))) > 1e-12 * scale)) return S(0.0);
    if (piv != k) {
      A.row(k).swap(A.row(piv));
      det = -det;
    }
    det *= A(k, k);
    for (int r = k + 1; r < N; ++r) {
      const S f = A(r, k) / A(k, k);
      for (int c = k; c < N; ++c)
        A(r, c) -= f * A(k, c);
    }
  }
  return det;
}

/// Normal of the hyperplane spanned by five generators in 6-D, the generalised cross product of
/// the columns of G: n_k = (-1)^k det(G without row k). Orthogonal to every column (expand the
/// 6x6 determinant [G | g_j] along its last column), zero iff the columns are dependent, and
/// |n| is the 5-volume they span (docs/model.md §5, §12a). Unnormalised.
template <class S>
Vec6T<S> subset_normal_t(const Eigen::Matrix<S, 6, 5>& G) {
  Vec6T<S> n;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<S, 5, 5> M;
    for (int r = 0, rr = 0; r < 6; ++r) {
      if (r == k) continue;
      M.row(rr++) = G.row(r);
    }
    const S det = determinant_pivot_t<S, 5>(M);
    n[k] = (k % 2 == 0) ? det : S(-det);
  }
  return n;
}

/// Hyperplane shifting along a normal n (any scale; docs/model.md §5): the support
/// sum_i weight_i |n . u_i| of sum_i [-1, 1] weight_i u_i over the generators not lying in the
/// plane, |n . u_i| > plane_tol (plane_tol = kRankTol |n|: those in the plane, the subset that
/// spans it among them, contribute nothing). The facet offsets are then +-n . c + support.
/// unit: `count` unit generators (V: 3- or 6-vector; first D components used); weight: h_i |g_i|
/// (N). `plane` receives the number of generators in the plane; `dots`, when not null, each
/// n . u_i.
template <int D, class S, class V>
S facet_support_t(const Eigen::Matrix<S, D, 1>& n, const V* unit, const S* weight, int count,
                  double plane_tol, S* dots, int& plane) {
  using std::abs;
  S support = S(0.0);
  plane = 0;
  for (int i = 0; i < count; ++i) {
    const S di = n.dot(unit[i].template head<D>());
    if (dots) dots[i] = di;
    if (std::abs(value_of(di)) <= plane_tol) {
      ++plane;
    } else {
      support += weight[i] * abs(di);
    }
  }
  return support;
}

/// Tolerances of the hyperplane shifting, on unit-normalised generators: a subset has rank d-1 when
/// each Gram-Schmidt residual exceeds `rank_tol`; a generator lies in a hyperplane when
/// |n . g/|g|| <= `rank_tol` (the same quantity, so the two tests agree).
inline constexpr double kRankTol = 1e-9;

/// C(n, k) in 64 bits (saturating).
std::uint64_t binomial(int n, int k);

struct ZonotopeScratch {
  std::vector<Vec6> unit;      ///< unit generators (non-zero ones)
  std::vector<double> weight;  ///< h_i |g_i|
  std::vector<int> index;      ///< original index of each kept generator
  std::vector<double> dots;    ///< n . unit_i for the current normal
  std::vector<int> in_plane;   ///< generators lying in the current hyperplane
  void reserve(int m);
};

enum class ZonotopeStatus : std::uint8_t { ok, flat };

/// Appends to `facets` (cleared first) the facets of Z in R^d (d = 3 or 6; only the first d
/// components of g, c are used), unit outward normals and offsets. g: m generators, h: m
/// half-widths
/// >= 0 (N). Returns flat when the generators do not span R^d (then `facets` is empty).
/// `candidates` receives the number of (d-1)-subsets examined. No allocation when `facets` has
/// capacity 2 C(m, d-1) and the scratch was reserved for m.
ZonotopeStatus hyperplane_shifting(int d, const Vec6* g, const double* h, int m, const Vec6& c,
                                   std::vector<Facet>& facets, std::uint64_t& candidates,
                                   ZonotopeScratch& scratch);

/// Vertices of the same zonotope (appended to `out`, cleared first), from its facets: the vertices
/// of each facet are c + sum_{i not in plane} h_i sign(n . g_i) g_i + sum_{i in plane} +-h_i g_i.
/// Returns -1 when a facet holds more than 16 generators (vertex count would explode), 0 when the
/// points are exactly the vertices, 1 when some facet held more than d-1 generators: then the
/// points include non-extreme points of that facet and the caller prunes them (hull.hpp).
int zonotope_vertices(int d, const Vec6* g, const double* h, int m, const Vec6& c,
                      const std::vector<Facet>& facets, std::vector<Vec6>& out);

}  // namespace vacts::wrench
