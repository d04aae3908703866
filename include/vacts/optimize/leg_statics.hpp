#pragma once
// The optimiser's view of one leg: cable i and its quadrotor j (s_j = 1), with every continuous
// System parameter the quasi-static equilibrium reads in one flat array (`LegParams`, indexed by
// `LP`). The equilibrium itself is the wrench area's (vacts/wrench/statics.hpp: docs/model.md
// §2-§4, the paper's eq:quadforce and eq:quadmoment at zero rates, eq:quad, eq:propellerspace):
// `leg_model` maps the array onto wrench::QuadStaticsModelT<T> and wrench::quad_statics does the
// rest, with T = double or Eigen's AutoDiffScalar.
//
// Why a flat array: study setters are affine in the file values, so the derivative of these
// parameters with respect to the design variables is a constant matrix that seeds the AutoDiff
// directions directly; `leg_model` then carries those derivatives into the derived quantities
// (cable direction, winch rotation, centre of mass, kappa) that wrench::build_statics_model
// computes from a System in doubles. tests/optimize_test.cpp holds the two models equal.

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "vacts/model/system.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/thrust_space.hpp"

namespace vacts::optimize::detail {

/// Indices of the continuous parameters of one leg (cable i and its quadrotor j), SI units,
/// angles in radians, vectors in F_j (quadrotor body) or F_w (winch frame) as in docs/model.md §1.
enum LP : int {
  kAzimuth,             ///< phi_i (rad), in F_p
  kInclination,         ///< theta_i (rad)
  kLength,              ///< l_i (m)
  kTensionMin,          ///< lower tension bound (N)
  kTensionCap,          ///< optional tension cap (N), may be +inf
  kMassQ,               ///< m_q (kg)
  kMassW,               ///< m_w (kg), 0 for an ACTS
  kComQ,                ///< x_Q (3, m, F_j)
  kComW = kComQ + 3,    ///< x_A (3, m, F_w)
  kArm = kComW + 3,     ///< r (m)
  kKf,                  ///< k_f
  kKm,                  ///< k_m
  kThrustMin,           ///< f_min (N)
  kThrustMax,           ///< f_max (N)
  kYaw,                 ///< psi_j (rad)
  kOffset,              ///< x_w (3, m, F_j)
  kRotZ = kOffset + 3,  ///< winch mount rotations (rad)
  kRotY,
  kRotX,
  kDrumRadius,             ///< r_d (m)
  kAxialOffset,            ///< a (m)
  kTorqueMax,              ///< tau_max (N m)
  kPoint,                  ///< fixed exit x_I (3, m, F_j)
  kAttach = kPoint + 3,    ///< ACTS attachment x_I (3, m, F_j)
  kGravity = kAttach + 3,  ///< g0 (m/s^2)
  kLegCount
};

/// Payload-level parameters: what the required wrench depends on (docs/model.md §5).
enum PP : int {
  kPayloadMass,                ///< m_p (kg)
  kPGravity,                   ///< g0 (m/s^2)
  kForceExt,                   ///< f_e (3, N, F_0)
  kDistForce = kForceExt + 3,  ///< disturbance half-widths (3, N)
  kPayloadCount = kDistForce + 3
};

/// Discrete, non-differentiable data of one leg.
struct LegShape {
  bool has_winch = false;
  bool fixed_exit = false;
  int side = 1;
};

template <class T>
using LegParams = std::array<T, kLegCount>;

/// Flattens cable `i` of `sys` and its quadrotor into the parameter array (doubles). Parameters
/// the statics does not read for this leg's shape are zeroed, so that a design variable acting
/// only on them is seen to have no effect.
void extract_leg(const model::System& sys, int i, LegParams<double>& p, LegShape& shape);
/// Flattens the payload-level parameters.
void extract_payload(const model::System& sys, std::array<double, kPayloadCount>& q);

/// Active right-handed rotation by `a` (rad) about coordinate axis `axis` (0 = x, 1 = y, 2 = z),
/// templated for AutoDiff (model::rot_x/rot_y/rot_z are doubles only).
template <class T>
wrench::Mat3T<T> axis_rotation(int axis, const T& a) {
  using std::cos;
  using std::sin;
  const int i = (axis + 1) % 3, k = (axis + 2) % 3;
  wrench::Mat3T<T> R = wrench::Mat3T<T>::Identity();
  R(i, i) = cos(a);
  R(i, k) = -sin(a);
  R(k, i) = sin(a);
  R(k, k) = cos(a);
  return R;
}

/// The 3-vector stored at p[at], p[at + 1], p[at + 2].
template <class T>
wrench::Vec3T<T> param3(const LegParams<T>& p, int at) {
  return wrench::Vec3T<T>(p[at], p[at + 1], p[at + 2]);
}

/// The wrench statics model of the leg (s = 1) from its parameters: what
/// wrench::build_statics_model computes from the System, with the parameters' derivatives carried
/// through. Rp: payload orientation R_p (F_p in F_0), a constant of the design.
/// v = R_p u(phi, theta) (docs/model.md §1), R_w = RotZ RotY RotX of the mount, m_j = m_q + m_w,
/// x_G = (m_q x_Q + m_w (x_w + R_w x_A)) / m_j (docs/model.md §2), kappa = k_m / k_f.
template <class T>
wrench::QuadStaticsModelT<T> leg_model(const LegParams<T>& p, const LegShape& shape,
                                       const model::Mat3& Rp) {
  using std::cos;
  using std::sin;
  wrench::QuadStaticsModelT<T> q;
  q.s = 1;
  q.g0 = p[kGravity];
  q.r = p[kArm];
  q.kappa = p[kKm] / p[kKf];
  q.f_min = p[kThrustMin];
  q.f_max = p[kThrustMax];
  q.cos_yaw = cos(p[kYaw]);
  q.sin_yaw = sin(p[kYaw]);
  wrench::CableStaticsT<T>& c = q.cable[0];
  const T st = sin(p[kInclination]);
  const wrench::Vec3T<T> u(cos(p[kAzimuth]) * st, sin(p[kAzimuth]) * st, cos(p[kInclination]));
  c.v = Rp.cast<T>() * u;
  c.tension_min = p[kTensionMin];
  c.tension_cap = p[kTensionCap];
  const wrench::Vec3T<T> xQ = param3(p, kComQ);
  if (!shape.has_winch) {  // ACTS: the cable ends at the attachment point, no winch
    q.exit = wrench::ExitKind::attach;
    q.mass = p[kMassQ];
    q.xG = xQ;
    c.point = param3(p, kAttach);
    return q;
  }
  q.exit = shape.fixed_exit ? wrench::ExitKind::fixed : wrench::ExitKind::tangent;
  q.mass = p[kMassQ] + p[kMassW];
  q.drum_radius = p[kDrumRadius];
  q.axial_offset = p[kAxialOffset];
  q.side = T(static_cast<double>(shape.side));
  q.tau_max = p[kTorqueMax];
  c.Rw = axis_rotation(2, p[kRotZ]) * axis_rotation(1, p[kRotY]) * axis_rotation(0, p[kRotX]);
  c.xw = param3(p, kOffset);
  c.point = param3(p, kPoint);
  q.xG = (p[kMassQ] * xQ + p[kMassW] * (c.xw + c.Rw * param3(p, kComW))) / q.mass;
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
