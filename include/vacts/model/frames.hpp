#pragma once
// Frames and rotations (docs/model.md §1). All angles in radians.

#include <cmath>

#include "vacts/model/system.hpp"

namespace vacts::model {

/// Elementary rotations (rad), active, right-handed.
Mat3 rot_x(double a);
Mat3 rot_y(double a);
Mat3 rot_z(double a);

/// Rotation R_w of a winch frame F_w in F_j: RotZ(rot_z) RotY(rot_y) RotX(rot_x).
Mat3 mount_rotation(const WinchMount& mount);

/// Cable unit vector u_i in F_p from azimuth phi and inclination theta (rad):
/// u = [cos(phi) sin(theta), sin(phi) sin(theta), cos(theta)], from B_i towards the quadrotor.
inline Vec3 cable_unit(double azimuth, double inclination) {
  const double st = std::sin(inclination);
  return {std::cos(azimuth) * st, std::sin(azimuth) * st, std::cos(inclination)};
}

/// Partial derivatives of u with respect to (phi, theta): the 3x2 matrix C_i of eq:C.
Eigen::Matrix<double, 3, 2> cable_unit_jacobian(double azimuth, double inclination);

/// u_i and C_i together (rad): one sine and cosine per angle instead of two (a sweep row needs
/// both for every cable); the same values as cable_unit and cable_unit_jacobian, bit for bit.
inline void cable_unit_and_jacobian(double azimuth, double inclination, Vec3& u,
                                    Eigen::Matrix<double, 3, 2>& C) {
  const double cp = std::cos(azimuth), sp = std::sin(azimuth);
  const double ct = std::cos(inclination), st = std::sin(inclination);
  u = {cp * st, sp * st, ct};
  C << -sp * st, cp * ct, cp * st, sp * ct, 0.0, -st;
}

/// Attitude R_j = [b1 b2 b3] from a thrust vector f in F_0 (N) and a yaw psi (rad), as Lee et al.
/// 2010: b3 = f/|f|, b1d = [cos psi, sin psi, 0], b2 = b3 x b1d / |b3 x b1d|, b1 = b2 x b3.
/// Returns false (and leaves R untouched) when |f| or |b3 x b1d| is below 1e-12: no attitude exists.
bool attitude_from_thrust(const Vec3& f, double yaw, Mat3& R);

/// Skew-symmetric matrix [x]_x with [x]_x y = x cross y.
inline Mat3 skew(const Vec3& x) {
  Mat3 S;
  S << 0.0, -x.z(), x.y(), x.z(), 0.0, -x.x(), -x.y(), x.x(), 0.0;
  return S;
}

}  // namespace vacts::model
