// Geometry that closes and quadrotors placed by their position (docs/model.md §10b).
#include "vacts/study/geometry.hpp"

#include <cmath>
#include <cstdio>

#include "vacts/model/system.hpp"
#include "vacts/model/frames.hpp"

namespace vacts::study {

namespace {

std::string metres(double x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g m", x);
  return buf;
}

// The exit point of cable i in F_j that does not depend on the attitude (m): the ACTS attachment,
// the guide hole, or the point on the drum axis the tangent exit circles around (docs/model.md §3).
model::Vec3 attitude_free_exit(const model::System& sys, int i) {
  const model::Cable& c = sys.cables[static_cast<std::size_t>(i)];
  const model::QuadrotorSlot& q = sys.quadrotors[static_cast<std::size_t>(c.quadrotor)];
  if (!sys.has_winch) return q.attach;
  if (q.winch.exit == model::ExitModel::fixed) return q.winch.point;
  return c.mount.offset +
         model::mount_rotation(c.mount) * (q.winch.axial_offset * model::Vec3::UnitX());
}

model::Vec3 attachment_of(const model::System& sys, const model::Cable& c) {
  return sys.payload.attachments[static_cast<std::size_t>(c.attachment)];
}

}  // namespace

double ClosureGap::gap() const {
  return std::abs(ends - points);
}

std::string ClosureGap::message() const {
  return "cables " + std::to_string(a) + " and " + std::to_string(b) + " of quadrotor " +
         std::to_string(quadrotor) +
         " do not meet: their ends (attachment + length x direction) are " + metres(ends) +
         " apart, their exit points on the quadrotor " + metres(points) + " (gap " + metres(gap()) +
         ", tolerance " + metres(tolerance) + ")";
}

ClosureGap closure_gap(const model::System& sys, int a, int b) {
  const model::Cable& ca = sys.cables[static_cast<std::size_t>(a)];
  const model::Cable& cb = sys.cables[static_cast<std::size_t>(b)];
  ClosureGap g;
  g.quadrotor = ca.quadrotor;
  g.a = a;
  g.b = b;
  // In F_p: R_p and x_p move both ends alike, so the distance needs no pose (docs/model.md §1).
  const model::Vec3 end_a =
      attachment_of(sys, ca) + ca.length * model::cable_unit(ca.azimuth, ca.inclination);
  const model::Vec3 end_b =
      attachment_of(sys, cb) + cb.length * model::cable_unit(cb.azimuth, cb.inclination);
  g.ends = (end_a - end_b).norm();
  // In F_j: R_j preserves the distance of two points fixed in F_j, so no attitude is needed.
  g.points = (attitude_free_exit(sys, a) - attitude_free_exit(sys, b)).norm();
  const model::QuadrotorSlot& q = sys.quadrotors[static_cast<std::size_t>(ca.quadrotor)];
  const bool tangent = sys.has_winch && q.winch.exit == model::ExitModel::tangent;
  g.tolerance = kClosureTolerance + (tangent ? 2.0 * q.winch.drum_radius : 0.0);
  return g;
}

std::optional<ClosureGap> first_open_pair(const model::System& sys) {
  const int m = sys.m();
  for (int j = 0; j < sys.n(); ++j) {
    int a = -1;
    int b = -1;
    for (int i = 0; i < m; ++i) {
      if (sys.cables[static_cast<std::size_t>(i)].quadrotor != j) continue;
      (a < 0 ? a : b) = i;
      if (b >= 0) break;
    }
    if (b < 0) continue;
    const ClosureGap g = closure_gap(sys, a, b);
    if (!g.closes()) return g;
  }
  return std::nullopt;
}

std::string place_quadrotor(model::System& sys, int j) {
  const model::QuadrotorSlot& q = sys.quadrotors[static_cast<std::size_t>(j)];
  const model::Mat3 level = model::rot_z(q.yaw);
  const model::Mat3& R_p = sys.payload.orientation;
  const bool tangent = sys.has_winch && q.winch.exit == model::ExitModel::tangent;
  for (int i = 0; i < sys.m(); ++i) {
    model::Cable& c = sys.cables[static_cast<std::size_t>(i)];
    if (c.quadrotor != j) continue;
    // From x_p: the payload end R_p x_B and the quadrotor end position + RotZ(yaw) x_I, in F_0.
    const model::Vec3 start = R_p * attachment_of(sys, c);
    model::Vec3 x_I = attitude_free_exit(sys, i);
    model::Vec3 w = model::Vec3::UnitZ();
    double length = 0.0;
    bool converged = !tangent;
    for (int step = 0; step <= 100; ++step) {
      const model::Vec3 d = q.position + level * x_I - start;
      length = d.norm();
      if (!(length > 1e-6)) {
        return "cable " + std::to_string(i) + " would have length " + metres(length) +
               " (the position puts the quadrotor's exit point on payload attachment " +
               std::to_string(c.attachment) + "); expected a cable longer than 1 um";
      }
      w = d / length;
      if (converged) break;
      // Tangent exit: x_I follows the direction (docs/model.md §3); iterate to the fixed point.
      const model::Vec3 next = model::coincident_point(sys, i, w, level);
      converged = (next - x_I).norm() <= 1e-13;
      x_I = next;
    }
    if (!converged) {
      return "the tangent exit point of cable " + std::to_string(i) +
             " did not converge in 100 steps (a cable about as short as the drum radius?)";
    }
    const model::Vec3 u = R_p.transpose() * w;
    c.azimuth = std::atan2(u.y(), u.x());
    c.inclination = std::atan2(std::hypot(u.x(), u.y()), u.z());
    c.length = length;
  }
  return "";
}

std::string place_quadrotors(model::System& sys) {
  for (int j = 0; j < sys.n(); ++j) {
    if (!sys.quadrotors[static_cast<std::size_t>(j)].placed) continue;
    const std::string why = place_quadrotor(sys, j);
    if (!why.empty()) return "quadrotors[" + std::to_string(j) + "].position: " + why;
  }
  return "";
}

}  // namespace vacts::study
