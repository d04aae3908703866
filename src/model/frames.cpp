#include "vacts/model/frames.hpp"

namespace vacts::model {

Mat3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return R;
}

Mat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return R;
}

Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

Mat3 mount_rotation(const WinchMount& mount) {
  // Skip the identity factors: rot_x/rot_y are rarely used and this runs per cable per row.
  Mat3 R = rot_z(mount.rot_z);
  if (mount.rot_y != 0.0) R = R * rot_y(mount.rot_y);
  if (mount.rot_x != 0.0) R = R * rot_x(mount.rot_x);
  return R;
}

Eigen::Matrix<double, 3, 2> cable_unit_jacobian(double azimuth, double inclination) {
  const double cp = std::cos(azimuth), sp = std::sin(azimuth);
  const double ct = std::cos(inclination), st = std::sin(inclination);
  Eigen::Matrix<double, 3, 2> C;
  C << -sp * st, cp * ct, cp * st, sp * ct, 0.0, -st;
  return C;
}

bool attitude_from_thrust(const Vec3& f, double yaw, Mat3& R) {
  const double norm = f.norm();
  if (!(norm > 1e-12)) return false;
  const Vec3 b3 = f / norm;
  const Vec3 b1d(std::cos(yaw), std::sin(yaw), 0.0);
  const Vec3 c = b3.cross(b1d);
  const double cn = c.norm();
  if (!(cn > 1e-12)) return false;
  const Vec3 b2 = c / cn;
  R.col(0) = b2.cross(b3);
  R.col(1) = b2;
  R.col(2) = b3;
  return true;
}

}  // namespace vacts::model
