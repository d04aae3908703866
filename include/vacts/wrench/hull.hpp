#pragma once
// Convex hulls in the wrench space (d = 3 or 6): the independent oracle of the hyperplane shifting
// (zonotope.hpp) and of the Minkowski-sum facets (minkowski.hpp, docs/model.md §10a) in the tests,
// and the vertices of W_a for `analyze --json` when some quadrotor carries two cables. Facets and
// gamma of the analysis never come from here. Backed by CGAL (convex_hull_3 and the dD Triangulation with
// Epick_d<Dimension_tag<6>>); all CGAL code lives in src/wrench/hull.cpp so that its heavy headers
// are never included from a public header.

#include <cstdint>
#include <vector>

#include "vacts/wrench/analysis.hpp"

namespace vacts::wrench {

enum class HullStatus : std::uint8_t { ok, flat, failed };

/// Tolerance for merging coplanar hull triangles/simplices into one facet: two unit normals are the
/// same facet when they differ by at most this much in every component.
inline constexpr double kFacetMergeTol = 1e-9;

/// Facets {n . w <= offset} of conv(points) in R^d (only the first d components used), with unit
/// outward normals, coplanar simplices merged (unique normals). `vertices` (optional) receives the
/// extreme points. flat: the points do not span R^d (facets empty). failed: CGAL threw.
HullStatus convex_hull(int d, const std::vector<Vec6>& points, std::vector<Facet>& facets,
                       std::vector<Vec6>* vertices);

/// Hull vertices of `points` (extreme points only). flat point sets are returned unchanged with
/// status flat.
HullStatus hull_vertices(int d, const std::vector<Vec6>& points, std::vector<Vec6>& vertices);

/// Vertices of the convex hull of the Minkowski sum of the point sets `sets` in R^d, pruned to hull
/// vertices after each addition (while the partial sum still spans R^d).
HullStatus minkowski_sum_vertices(int d, const std::vector<std::vector<Vec6>>& sets,
                                  std::vector<Vec6>& vertices);

}  // namespace vacts::wrench
