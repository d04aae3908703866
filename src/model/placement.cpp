// Quadrotors placed by their position at the level attitude RotZ(yaw) (docs/model.md §10b, §12b).
#include "vacts/model/placement.hpp"

#include <cmath>
#include <cstdio>

#include "vacts/model/frames.hpp"

namespace vacts::model {

std::string metres_text(double x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g m", x);
  return buf;
}

Vec3 attitude_free_exit(const System& sys, int i) {
  const Cable& c = sys.cables[static_cast<std::size_t>(i)];
  const QuadrotorSlot& q = sys.quadrotors[static_cast<std::size_t>(c.quadrotor)];
  if (!sys.has_winch) return q.attach;
  if (q.winch.exit == ExitModel::fixed) return q.winch.point;
  return c.mount.offset + mount_rotation(c.mount) * (q.winch.axial_offset * Vec3::UnitX());
}

Vec3 quadrotor_position_from_cable(const System& sys, int i) {
  const Cable& c = sys.cables[static_cast<std::size_t>(i)];
  const Mat3& Rp = sys.payload.orientation;
  const Vec3 xB = sys.payload.attachments[static_cast<std::size_t>(c.attachment)];
  const Vec3 v = Rp * cable_unit(c.azimuth, c.inclination);
  const Mat3 Rj = rot_z(sys.quadrotors[static_cast<std::size_t>(c.quadrotor)].yaw);
  return sys.payload.position + Rp * xB + c.length * v - Rj * coincident_point(sys, i, v, Rj);
}

std::string place_quadrotor(System& sys, int j, const Vec3& offset) {
  const QuadrotorSlot& q = sys.quadrotors[static_cast<std::size_t>(j)];
  const Mat3 level = rot_z(q.yaw);
  const Mat3& R_p = sys.payload.orientation;
  const bool tangent = sys.has_winch && q.winch.exit == ExitModel::tangent;
  for (int i = 0; i < sys.m(); ++i) {
    Cable& c = sys.cables[static_cast<std::size_t>(i)];
    if (c.quadrotor != j) continue;
    // From x_p: the payload end R_p x_B and the quadrotor end offset + RotZ(yaw) x_I, in F_0.
    const Vec3 start = R_p * sys.payload.attachments[static_cast<std::size_t>(c.attachment)];
    Vec3 x_I = attitude_free_exit(sys, i);
    Vec3 w = Vec3::UnitZ();
    double length = 0.0;
    bool converged = !tangent;
    for (int step = 0; step <= 100; ++step) {
      const Vec3 d = offset + level * x_I - start;
      length = d.norm();
      if (!(length > 1e-6)) {
        return "cable " + std::to_string(i) + " would have length " + metres_text(length) +
               " (the position puts the quadrotor's exit point on payload attachment " +
               std::to_string(c.attachment) + "); expected a cable longer than 1 um";
      }
      w = d / length;
      if (converged) break;
      // Tangent exit: x_I follows the direction (docs/model.md §3); iterate to the fixed point.
      const Vec3 next = coincident_point(sys, i, w, level);
      converged = (next - x_I).norm() <= 1e-13;
      x_I = next;
    }
    if (!converged) {
      return "the tangent exit point of cable " + std::to_string(i) +
             " did not converge in 100 steps (a cable about as short as the drum radius?)";
    }
    const Vec3 u = R_p.transpose() * w;
    c.azimuth = std::atan2(u.y(), u.x());
    c.inclination = std::atan2(std::hypot(u.x(), u.y()), u.z());
    c.length = length;
  }
  return "";
}

}  // namespace vacts::model
