#pragma once
// Frames and rotations (docs/model.md §1), double forms of the templated geometry core
// (vacts/model/geometry.hpp): same operations, same values. All angles in radians.

#include <cmath>

#include "vacts/model/geometry.hpp"
#include "vacts/model/system.hpp"

namespace vacts::model {

/// Elementary rotations (rad), active, right-handed.
inline Mat3 rot_x(double a) {
  return rot_x_t(a);
}
inline Mat3 rot_y(double a) {
  return rot_y_t(a);
}
inline Mat3 rot_z(double a) {
  return rot_z_t(a);
}

/// Rotation R_w of a winch frame F_w in F_j: RotZ(rot_z) RotY(rot_y) RotX(rot_x) (docs/model.md
/// §3).
inline Mat3 mount_rotation(const WinchMount& mount) {
  return mount_rotation_t(mount.rot_z, mount.rot_y, mount.rot_x);
}

/// Cable unit vector u_i in F_p from azimuth phi and inclination theta (rad):
/// u = [cos(phi) sin(theta), sin(phi) sin(theta), cos(theta)], from B_i towards the quadrotor.
inline Vec3 cable_unit(double azimuth, double inclination) {
  return cable_unit_t(azimuth, inclination);
}

/// Partial derivatives of u with respect to (phi, theta): the 3x2 matrix C_i of eq:C.
inline Eigen::Matrix<double, 3, 2> cable_unit_jacobian(double azimuth, double inclination) {
  return cable_unit_jacobian_t(azimuth, inclination);
}

/// u_i and C_i together (rad): one sine and cosine per angle instead of two (a sweep row needs
/// both for every cable); the same values as cable_unit and cable_unit_jacobian, bit for bit.
inline void cable_unit_and_jacobian(double azimuth, double inclination, Vec3& u,
                                    Eigen::Matrix<double, 3, 2>& C) {
  double cp, sp, ct, st;
  sin_cos(azimuth, sp, cp);
  sin_cos(inclination, st, ct);
  u = {cp * st, sp * st, ct};
  C << -sp * st, cp * ct, cp * st, sp * ct, 0.0, -st;
}

/// Attitude R_j = [b1 b2 b3] from a thrust vector f in F_0 (N) and a yaw psi (rad), as Lee et al.
/// 2010 (attitude_from_thrust_t with the heading's cosine and sine). Returns false (and leaves R
/// untouched) when |f|^2 or |b3 x b1d|^2 is at most 1e-24: no attitude exists.
inline bool attitude_from_thrust(const Vec3& f, double yaw, Mat3& R) {
  double s, c;
  sin_cos(yaw, s, c);
  return attitude_from_thrust_t(f, c, s, R);
}

/// Skew-symmetric matrix [x]_x with [x]_x y = x cross y.
inline Mat3 skew(const Vec3& x) {
  Mat3 S;
  S << 0.0, -x.z(), x.y(), x.z(), 0.0, -x.x(), -x.y(), x.x(), 0.0;
  return S;
}

}  // namespace vacts::model
