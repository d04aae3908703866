// Statics model of one quadrotor from a System (docs/model.md §2-§4).
#include "vacts/wrench/statics.hpp"

#include <cmath>

#include "vacts/model/frames.hpp"

namespace vacts::wrench {

using model::Vec3;

namespace {
bool finite3(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}
bool finite_rot(const model::WinchMount& m) {
  return std::isfinite(m.rot_x) && std::isfinite(m.rot_y) && std::isfinite(m.rot_z) &&
         finite3(m.offset);
}
}  // namespace

bool build_statics_model(const model::System& sys, int j, const int* cable_idx, int s,
                         QuadStaticsModel& q) {
  if (j < 0 || j >= sys.n() || s < 1 || s > 2) return false;
  const model::QuadrotorSlot& slot = sys.quadrotors[static_cast<size_t>(j)];
  const model::QuadrotorParams& b = slot.body;
  q.s = s;
  q.g0 = sys.gravity;
  q.r = b.arm_length;
  q.kappa = b.k_m / b.k_f;
  q.f_min = b.thrust_min;
  q.f_max = b.thrust_max;
  q.cos_yaw = std::cos(slot.yaw);
  q.sin_yaw = std::sin(slot.yaw);
  if (!(std::isfinite(sys.gravity) && sys.gravity > 0)) return false;
  if (!(std::isfinite(b.arm_length) && b.arm_length > 0)) return false;
  if (!(std::isfinite(b.k_f) && b.k_f > 0 && std::isfinite(b.k_m) && b.k_m > 0)) return false;
  if (!(std::isfinite(b.thrust_max) && b.thrust_max > 0)) return false;
  if (!(std::isfinite(b.thrust_min) && b.thrust_min >= 0 && b.thrust_min <= b.thrust_max))
    return false;
  if (!(std::isfinite(b.mass) && b.mass > 0) || !finite3(b.com) || !std::isfinite(slot.yaw))
    return false;
  const model::Mat3& Rp = sys.payload.orientation;
  if (!Rp.allFinite()) return false;
  if (sys.has_winch) {
    const model::WinchParams& w = slot.winch;
    if (!(std::isfinite(w.mass) && w.mass >= 0)) return false;
    if (!(std::isfinite(w.drum_radius) && w.drum_radius >= 0)) return false;
    if (!(std::isfinite(w.torque_max) && w.torque_max > 0)) return false;
    if (!std::isfinite(w.axial_offset) || !finite3(w.com) || !finite3(w.point)) return false;
    if (!(w.side == 1 || w.side == -1)) return false;
    q.exit = w.exit == model::ExitModel::fixed ? ExitKind::fixed : ExitKind::tangent;
    q.mass = b.mass + s * w.mass;
    q.drum_radius = w.drum_radius;
    q.axial_offset = w.axial_offset;
    q.side = static_cast<double>(w.side);
    q.tau_max = w.torque_max;
    // x_G = (m_q x_Q + m_w sum_k (x_w,k + R_w,k x_A)) / m_j over this quadrotor's cables only.
    Vec3 moment = b.mass * b.com;
    for (int k = 0; k < s; ++k) {
      if (cable_idx[k] < 0 || cable_idx[k] >= sys.m()) return false;
      const model::Cable& c = sys.cables[static_cast<size_t>(cable_idx[k])];
      if (!finite_rot(c.mount)) return false;
      // R_w once per cable (its sines and cosines are a visible share of a sweep row).
      q.cable[static_cast<size_t>(k)].Rw = model::mount_rotation(c.mount);
      moment += w.mass * (c.mount.offset + q.cable[static_cast<size_t>(k)].Rw * w.com);
    }
    q.xG = moment / q.mass;
  } else {
    if (!finite3(slot.attach)) return false;
    q.exit = ExitKind::attach;
    q.mass = b.mass;
    q.xG = b.com;
    q.drum_radius = 0.0;
    q.axial_offset = 0.0;
    q.side = 1.0;
    q.tau_max = 0.0;
  }
  for (int k = 0; k < s; ++k) {
    const int i = cable_idx[k];
    if (i < 0 || i >= sys.m()) return false;
    const model::Cable& c = sys.cables[static_cast<size_t>(i)];
    if (!(std::isfinite(c.azimuth) && std::isfinite(c.inclination))) return false;
    if (!(std::isfinite(c.tension_min) && c.tension_min >= 0)) return false;
    if (std::isnan(c.tension_max)) return false;
    CableStaticsT<double>& cs = q.cable[static_cast<size_t>(k)];
    cs.v = Rp * model::cable_unit(c.azimuth, c.inclination);
    cs.tension_min = c.tension_min;
    cs.tension_cap = c.tension_max;
    if (sys.has_winch) {
      cs.xw = c.mount.offset;  // cs.Rw set with x_G above
      cs.point = slot.winch.point;
    } else {
      cs.Rw.setIdentity();
      cs.xw.setZero();
      cs.point = slot.attach;
    }
  }
  return true;
}

}  // namespace vacts::wrench
