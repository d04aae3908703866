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

#include <cstdint>
#include <vector>

#include "vacts/wrench/analysis.hpp"

namespace vacts::wrench {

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
