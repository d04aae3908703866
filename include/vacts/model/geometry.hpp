#pragma once
// The geometry of a (V)ACTS written once, templated on the scalar type S (double on the hot paths,
// Eigen's AutoDiffScalar in the optimiser), as Pinocchio's ModelTpl<Scalar> does: elementary and
// winch-mount rotations (docs/model.md §1, §3), the cable unit u_i and its Jacobian C_i (eq:C), the
// attitude of a quadrotor from its thrust (Lee et al. 2010; docs/model.md §4), the tangent-exit
// coincident point (docs/model.md §3), the quadrotor position of eq:GM and the centre of mass x_G
// of a quadrotor with its winches (docs/model.md §2). Every other area (wrench/statics.hpp,
// kinematics, dynamics, the simulator, the optimiser) calls these; the hand-vectorised tension
// kernel of wrench/tension_space.cpp repeats the same operations in the same order and
// tests/model_test.cpp holds it equal to them.
//
// The operations and their order are part of the contract: the result tables are compared byte for
// byte across versions, so a rewrite of a formula here (e.g. hypot for sqrt) is a visible change.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace vacts::model {

/// sin(x) and cos(x) of an angle x (rad), exactly the values of std::sin and std::cos, remembered
/// per thread. A sweep row evaluates the same few angles again and again (a cable's azimuth, a
/// mount rotation, a slow axis's value; docs/sweep.md "Figures"), ~15 sine-cosine pairs per row of
/// the case study of which ~1 is new. The memo is a pure function of x (a direct-mapped table of
/// 64 entries keyed by x's bits: a hit returns what std::sin/std::cos returned for those very
/// bits), so no result depends on what the thread computed before. Non-finite x is not cached.
inline void sin_cos(double x, double& s, double& c) {
  struct Entry {
    std::uint64_t key;  // ~bits of x: the zero-initialised table holds no finite x
    double s, c;
  };
  thread_local Entry table[64];  // zero-initialised: no guard, no constructor
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  if (!std::isfinite(x)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  Entry& e = table[(bits * 0x9E3779B97F4A7C15ull) >> 58];
  if (e.key != ~bits) {
    e.s = std::sin(x);
    e.c = std::cos(x);
    e.key = ~bits;
  }
  s = e.s;
  c = e.c;
}

/// sin and cos in the scalar type S: the memo of sin_cos for double, std::sin / std::cos (or the
/// type's own, found by argument-dependent lookup) otherwise.
template <class S>
void sin_cos_t(const S& x, S& s, S& c) {
  if constexpr (std::is_same_v<S, double>) {
    sin_cos(x, s, c);
  } else {
    using std::cos;
    using std::sin;
    s = sin(x);
    c = cos(x);
  }
}

template <class S>
using Vec3T = Eigen::Matrix<S, 3, 1>;
template <class S>
using Vec4T = Eigen::Matrix<S, 4, 1>;
template <class S>
using Mat3T = Eigen::Matrix<S, 3, 3>;

/// Active right-handed rotation by `a` (rad) about x.
template <class S>
Mat3T<S> rot_x_t(const S& a) {
  S c, s;
  sin_cos_t(a, s, c);
  const S z(0.0), one(1.0);
  Mat3T<S> R;
  R << one, z, z, z, c, -s, z, s, c;
  return R;
}

/// Active right-handed rotation by `a` (rad) about y.
template <class S>
Mat3T<S> rot_y_t(const S& a) {
  S c, s;
  sin_cos_t(a, s, c);
  const S z(0.0), one(1.0);
  Mat3T<S> R;
  R << c, z, s, z, one, z, -s, z, c;
  return R;
}

/// Active right-handed rotation by `a` (rad) about z.
template <class S>
Mat3T<S> rot_z_t(const S& a) {
  S c, s;
  sin_cos_t(a, s, c);
  const S z(0.0), one(1.0);
  Mat3T<S> R;
  R << c, -s, z, s, c, z, z, z, one;
  return R;
}

/// R_w of a winch frame F_w in F_j (docs/model.md §3): RotZ(rz) RotY(ry) RotX(rx), angles in rad.
/// In double a factor whose angle is exactly 0 is skipped (it runs per cable per sweep row and
/// rot_y, rot_x are rarely used; the product with an exact identity would give the same values).
/// Other scalar types always multiply, so that the derivative of a zero angle is kept.
template <class S>
Mat3T<S> mount_rotation_t(const S& rz, const S& ry, const S& rx) {
  Mat3T<S> R = rot_z_t(rz);
  if constexpr (std::is_same_v<S, double>) {
    if (ry != 0.0) R = R * rot_y_t(ry);
    if (rx != 0.0) R = R * rot_x_t(rx);
  } else {
    R = R * rot_y_t(ry);
    R = R * rot_x_t(rx);
  }
  return R;
}

/// Cable unit u_i in F_p from azimuth phi and inclination theta (rad) (docs/model.md §1):
/// u = [cos(phi) sin(theta), sin(phi) sin(theta), cos(theta)], from B_i towards the quadrotor.
template <class S>
Vec3T<S> cable_unit_t(const S& azimuth, const S& inclination) {
  S sp, cp, st, ct;
  sin_cos_t(azimuth, sp, cp);
  sin_cos_t(inclination, st, ct);
  return Vec3T<S>(cp * st, sp * st, ct);
}

/// C_i = du/d(phi, theta) of eq:C (3x2, per rad).
template <class S>
Eigen::Matrix<S, 3, 2> cable_unit_jacobian_t(const S& azimuth, const S& inclination) {
  S sp, cp, st, ct;
  sin_cos_t(azimuth, sp, cp);
  sin_cos_t(inclination, st, ct);
  Eigen::Matrix<S, 3, 2> C;
  C << -sp * st, cp * ct, cp * st, sp * ct, S(0.0), -st;
  return C;
}

/// Attitude R = [b1 b2 b3] from a thrust vector f (N, F_0) and the heading (cos psi, sin psi) as
/// Lee et al. 2010 (docs/model.md §4): b3 = f/|f|, b1d = [cos psi, sin psi, 0],
/// b2 = b3 x b1d / |b3 x b1d|, b1 = b2 x b3. Returns false (R untouched) when |f|^2 or
/// |b3 x b1d|^2 is at most 1e-24: no attitude exists.
template <class S>
bool attitude_from_thrust_t(const Vec3T<S>& f, const S& cos_yaw, const S& sin_yaw, Mat3T<S>& R) {
  using std::sqrt;
  const S n2 = f.squaredNorm();
  if (!(n2 > S(1e-24))) return false;
  const Vec3T<S> b3 = f / sqrt(n2);
  const Vec3T<S> b1d(cos_yaw, sin_yaw, S(0));
  const Vec3T<S> c = b3.cross(b1d);
  const S c2 = c.squaredNorm();
  if (!(c2 > S(1e-24))) return false;
  const Vec3T<S> b2 = c / sqrt(c2);
  R.col(0) = b2.cross(b3);
  R.col(1) = b2;
  R.col(2) = b3;
  return true;
}

/// Coincident point of a tangent drum exit (docs/model.md §3), in F_j (m). Rw, xw: the winch frame
/// F_w in F_j (origin in m); vb: the cable direction R_j^T v in F_j (unit, payload -> quadrotor);
/// a: axial offset (m); rd: drum radius (m); side: +1 or -1.
/// d = -(R_w^T v_b) points towards the payload in F_w, d_perp = (0, d_y, d_z). When
/// |d_perp|^2 > 1e-18, x_I^w = a x + side r_d (x cross d_perp/|d_perp|) and `dperp` = |d_perp|
/// (the winch torque is t r_d |d_perp|); otherwise (cable along the drum axis) x_I^w = a x and
/// `dperp` = 0. Returns x_I = x_w + R_w x_I^w.
template <class S>
Vec3T<S> tangent_exit_point(const Mat3T<S>& Rw, const Vec3T<S>& xw, const Vec3T<S>& vb, const S& a,
                            const S& rd, const S& side, S& dperp) {
  using std::sqrt;
  const Vec3T<S> d = -(Rw.transpose() * vb);
  const S dp2 = d.y() * d.y() + d.z() * d.z();
  Vec3T<S> xIw(a, S(0), S(0));
  dperp = S(0);
  if (dp2 > S(1e-18)) {
    const S dp = sqrt(dp2);
    // x cross e with e = (0, d_y, d_z)/|d_perp| is (0, -e_z, e_y).
    const S k_side = side * rd / dp;
    xIw.y() = -k_side * d.z();
    xIw.z() = k_side * d.y();
    dperp = dp;
  }
  return xw + Rw * xIw;
}

/// x_j - x_p by the geometric model eq:GM, x_j = x_p + R_p (x_B + l u_i) - R_j x_I (docs/model.md
/// §1, §3), with its vectors already in F_0 (m): xb = R_p x_B (zero for a point mass), l (m) and
/// v = R_p u_i (unit, payload -> quadrotor), R the attitude R_j and xI the coincident point x_I
/// in F_j. Used by the optimiser's footprint and distance rows.
template <class S>
Vec3T<S> quadrotor_offset_t(const Vec3T<S>& xb, const S& l, const Vec3T<S>& v, const Mat3T<S>& R,
                            const Vec3T<S>& xI) {
  const Vec3T<S> rxI = R * xI;
  return xb + l * v - rxI;
}

/// Centre of mass x_G of quadrotor j with its s winches, in F_j (m) (docs/model.md §2):
/// x_G = (m_q x_Q + m_w sum_k (x_w,k + R_w,k x_A)) / (m_q + s m_w). mq, mw in kg; xQ in F_j; xA in
/// F_w; xw[k], Rw[k] the mounts of the quadrotor's s winches. `mass` receives m_q + s m_w.
template <class S>
Vec3T<S> quadrotor_com_t(const S& mq, const Vec3T<S>& xQ, const S& mw, const Vec3T<S>& xA,
                         const Vec3T<S>* xw, const Mat3T<S>* Rw, int s, S& mass) {
  Vec3T<S> moment = mq * xQ;
  mass = mq + S(static_cast<double>(s)) * mw;
  for (int k = 0; k < s; ++k)
    moment += mw * (xw[k] + Rw[k] * xA);
  return moment / mass;
}

}  // namespace vacts::model
