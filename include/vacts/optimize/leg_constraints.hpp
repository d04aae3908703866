#pragma once
// The optimiser's constraint functions on one leg (cable i and its quadrotor j, s_j = 1) and on the
// payload, written on the wrench area's statics (vacts/wrench/statics.hpp: the one templated model,
// docs/model.md §2-§4): no second statics here, only how the optimiser states the limits (in
// newtons, so that one tolerance serves them all) and which payload parameters the required wrench
// reads (docs/model.md §5).

#include <array>

#include "vacts/model/system.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/thrust_space.hpp"

namespace vacts::optimize::detail {

using wrench::StaticsParams;
using wrench::StaticsShape;

/// Payload-level parameters: what the required wrench depends on (docs/model.md §5).
enum PP : int {
  kPayloadMass,                ///< m_p (kg)
  kPGravity,                   ///< g0 (m/s^2)
  kForceExt,                   ///< f_e (3, N, F_0)
  kDistForce = kForceExt + 3,  ///< disturbance half-widths (3, N)
  kPayloadCount = kDistForce + 3
};

/// Flattens the payload-level parameters.
inline void extract_payload(const model::System& sys, std::array<double, kPayloadCount>& q) {
  q[kPayloadMass] = sys.payload.mass;
  q[kPGravity] = sys.gravity;
  for (int k = 0; k < 3; ++k) {
    q[kForceExt + k] = sys.required.external_force[k];
    q[kDistForce + k] = sys.required.disturbance_force[k];
  }
}

/// The wrench statics model of one leg (s = 1) from its parameters: wrench::statics_model_t, the
/// builder behind wrench::build_statics_model, so design derivatives are carried through the one
/// model. Rp: payload orientation, a constant of the design.
template <class T>
wrench::QuadStaticsModelT<T> leg_model(const StaticsParams<T>& p, const StaticsShape& shape,
                                       const model::Mat3& Rp) {
  wrench::QuadStaticsModelT<T> q;
  wrench::statics_model_t(&p, 1, shape, Rp, q);
  return q;
}

/// Number of inequality functions c_k(t) <= 0 that bound a leg's tension interval.
inline constexpr int kLegConstraints = 10;

/// What each constraint index means (docs/model.md §9 `limit_<i>`): 0-3 propeller at f_max,
/// 4-7 propeller at f_min, 8 winch torque, 9 tension cap.
enum class LegLimit : int { propeller_max, propeller_min, winch_torque, cap };
inline LegLimit leg_limit_kind(int k) {
  if (k < 4) return LegLimit::propeller_max;
  if (k < 8) return LegLimit::propeller_min;
  return k == 8 ? LegLimit::winch_torque : LegLimit::cap;
}

/// Constraint k of the leg at tension t (N) and its equilibrium `s` = quad_statics(q, &t)
/// (<= 0 when satisfied), in N: propeller forces against [f_min, f_max], the winch torque divided
/// by the drum radius and the tension against its cap, so that all ten share one unit and one
/// tolerance (wrench::constraint_slacks normalises instead; the optimiser keeps newtons so that
/// Ipopt's constraint scaling does not depend on f_max).
template <class T>
T leg_constraint(const wrench::QuadStaticsModelT<T>& q, const wrench::QuadStaticsStateT<T>& s,
                 const T& t, int k) {
  if (k < 4) return s.fp[k] - q.f_max;
  if (k < 8) return q.f_min - s.fp[k - 4];
  if (k == 8) {
    if (q.exit == wrench::ExitKind::attach) return T(-1.0);  // never active
    return (s.tau[0] - q.tau_max) / q.drum_radius;
  }
  if (!(q.cable[0].tension_cap < model::kInf)) return T(-1.0);
  return t - q.cable[0].tension_cap;
}

/// The leg's equilibrium at tension t (N): wrench::quad_statics with s = 1.
template <class T>
wrench::QuadStaticsStateT<T> leg_state(const wrench::QuadStaticsModelT<T>& q, const T& t) {
  wrench::QuadStaticsStateT<T> s;
  wrench::quad_statics(q, &t, s);
  return s;
}

/// Upper total thrust fz_hi (N) of the thrust space H for the moment demand of state `s`
/// (eq:optimf in closed form, wrench/thrust_space.hpp).
template <class T>
T leg_fz_hi(const wrench::QuadStaticsModelT<T>& q, const wrench::QuadStaticsStateT<T>& s) {
  return wrench::thrust_range(s.mb, q.r, q.kappa, q.f_min, q.f_max).hi;
}

}  // namespace vacts::optimize::detail
