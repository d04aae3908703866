#pragma once
// Templated kernels of the required wrench and the capacity margin (docs/model.md §5), shared by
// wrench::analyze (double) and the smooth optimiser (Eigen's AutoDiffScalar, which differentiates
// them; see zonotope.hpp for why AD rather than separate Jacobian outputs): one formula, one order
// of operations. The facets they take come from the hyperplane-shifting kernels of zonotope.hpp.

#include <Eigen/Core>
#include <cmath>

#include "vacts/model/geometry.hpp"

namespace vacts::wrench {

/// Force part of the required wrench, w_r = -(m_p g + f_e) with g = -g0 e3 (docs/model.md §5):
/// mp in kg, g0 in m/s^2, fe (N, F_0); returns N in F_0.
template <class S>
model::Vec3T<S> required_force_t(const S& mp, const S& g0, const model::Vec3T<S>& fe) {
  const model::Vec3T<S> weight(S(0.0), S(0.0), -mp * g0);  // m_p g
  return -(weight + fe);
}

/// Moment part of the required wrench of a rigid payload, scaled by the moment scale L
/// (docs/model.md §5): -((R_p x_C) x m_p g + m_e) / L. mp (kg), g0 (m/s^2); xc = R_p x_C (m,
/// F_0); me: external moment (N m, F_0); L (m). Returns N (N m / L).
template <class S>
model::Vec3T<S> required_moment_t(const S& mp, const S& g0, const model::Vec3T<S>& xc,
                                  const model::Vec3T<S>& me, const S& L) {
  const model::Vec3T<S> weight(S(0.0), S(0.0), -mp * g0);  // m_p g
  return -(xc.cross(weight) + me) / L;
}

/// The required 6-D wrench [required_force_t; required_moment_t] (docs/model.md §5), N and N m / L.
template <class S>
Eigen::Matrix<S, 6, 1> required_wrench_t(const S& mp, const S& g0, const model::Vec3T<S>& fe,
                                         const model::Vec3T<S>& xc, const model::Vec3T<S>& me,
                                         const S& L) {
  Eigen::Matrix<S, 6, 1> w;
  w.template head<3>() = required_force_t(mp, g0, fe);
  w.template tail<3>() = required_moment_t(mp, g0, xc, me, L);
  return w;
}

/// Margin of the facet n . w <= offset at one required wrench w: offset - n . w (in the units of
/// n times N; divide by |n| for newtons when n is not unit). The optimiser's epigraph rows
/// (one per facet and box vertex, docs/model.md §12a) are s |n| minus this.
template <class S, class V>
S vertex_margin_t(const V& n, const S& offset, const V& w) {
  return offset - n.dot(w);
}

/// Margin of the facet n . w <= offset over the whole disturbance box center +- half (first d
/// components): offset - n . center - sum_c |n_c| half_c, the closed form of the minimum of
/// vertex_margin_t over the box's vertices (docs/model.md §5). N for a unit n.
template <class S, class V>
S facet_margin_t(int d, const V& n, const S& offset, const V& center, const V& half) {
  using std::abs;
  S g = offset;
  for (int c = 0; c < d; ++c)
    g -= n[c] * center[c] + abs(n[c]) * half[c];
  return g;
}

}  // namespace vacts::wrench
