#pragma once
// Thrust space H of one quadrotor (the paper's eq:optimf; docs/model.md §5).
//
// For a moment demand m_b, f_p = (f_z/4) 1 + b(m_b) (propeller.hpp), so f_min <= f_p,k <= f_max for
// all k is the interval fz_lo = 4 max_k (f_min - b_k) <= f_z <= fz_hi = 4 min_k (f_max - b_k): the
// LP of eq:optimf has this closed form because M is square.

#include <Eigen/Core>

#include "vacts/wrench/propeller.hpp"

namespace vacts::wrench {

/// Range of total thrust f_z (N) compatible with the moment demand m_b (N m, F_j) and propeller
/// bounds [f_min, f_max] (N each). r: arm length (m), kappa = k_m/k_f (m). The range is empty when
/// fz_lo > fz_hi (the moment alone saturates a propeller).
template <class S>
struct ThrustRange {
  S lo;
  S hi;
  [[nodiscard]] bool feasible() const { return !(lo > hi); }
};

template <class S>
ThrustRange<S> thrust_range(const Eigen::Matrix<S, 3, 1>& mb, const S& r, const S& kappa,
                            const S& f_min, const S& f_max) {
  const Eigen::Matrix<S, 4, 1> b = moment_offsets(mb, r, kappa);
  S lo = f_min - b[0], hi = f_max - b[0];
  for (int k = 1; k < 4; ++k) {
    const S l = f_min - b[k], h = f_max - b[k];
    if (l > lo) lo = l;
    if (h < hi) hi = h;
  }
  return {S(4) * lo, S(4) * hi};
}

}  // namespace vacts::wrench
