#pragma once
// Templated kernels of the capacity margin (docs/model.md §5), shared by wrench::analyze (double)
// and the optimiser (Eigen's AutoDiffScalar): one formula, one order of operations.

#include <Eigen/Core>

#include "vacts/model/geometry.hpp"

namespace vacts::wrench {

/// Force part of the required wrench, w_r = -(m_p g + f_e) with g = -g0 e3 (docs/model.md §5):
/// mp in kg, g0 in m/s^2, fe (N, F_0); returns N in F_0.
template <class S>
model::Vec3T<S> required_force_t(const S& mp, const S& g0, const model::Vec3T<S>& fe) {
  const model::Vec3T<S> weight(S(0.0), S(0.0), -mp * g0);  // m_p g
  return -(weight + fe);
}

}  // namespace vacts::wrench
