// Statics model of one quadrotor from a System (docs/model.md §2-§4), geometry from the core
// (vacts/model/geometry.hpp).
#include "vacts/wrench/statics.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "vacts/model/frames.hpp"

namespace vacts::wrench {

using model::Vec3;

namespace {
bool finite_rot(const model::WinchMount& m) {
  return std::isfinite(m.rot_x) && std::isfinite(m.rot_y) && std::isfinite(m.rot_z) &&
         model::all_finite(m.offset);
}
}  // namespace

void extract_statics_params(const model::System& sys, int j, int i, StaticsParams<double>& p,
                            StaticsShape& shape) {
  const model::Cable& cab = sys.cables[static_cast<std::size_t>(i)];
  const model::QuadrotorSlot& q = sys.quadrotors[static_cast<std::size_t>(j)];
  p[kAzimuth] = cab.azimuth;
  p[kInclination] = cab.inclination;
  p[kLength] = cab.length;
  p[kTensionMin] = cab.tension_min;
  p[kTensionCap] = cab.tension_max;
  p[kMassQ] = q.body.mass;
  p[kMassW] = q.winch.mass;
  for (int k = 0; k < 3; ++k) {
    p[kComQ + k] = q.body.com[k];
    p[kComW + k] = q.winch.com[k];
    p[kOffset + k] = cab.mount.offset[k];
    p[kPoint + k] = q.winch.point[k];
    p[kAttach + k] = q.attach[k];
  }
  p[kArm] = q.body.arm_length;
  p[kKf] = q.body.k_f;
  p[kKm] = q.body.k_m;
  p[kThrustMin] = q.body.thrust_min;
  p[kThrustMax] = q.body.thrust_max;
  p[kYaw] = q.yaw;
  p[kRotZ] = cab.mount.rot_z;
  p[kRotY] = cab.mount.rot_y;
  p[kRotX] = cab.mount.rot_x;
  p[kDrumRadius] = q.winch.drum_radius;
  p[kAxialOffset] = q.winch.axial_offset;
  p[kTorqueMax] = q.winch.torque_max;
  p[kGravity] = sys.gravity;
  shape.has_winch = sys.has_winch;
  shape.fixed_exit = q.winch.exit == model::ExitModel::fixed;
  shape.side = q.winch.side >= 0 ? 1 : -1;
  auto zero3 = [&p](int at) { p[at] = p[at + 1] = p[at + 2] = 0.0; };
  if (!shape.has_winch) {
    for (int k : {kMassW, kRotZ, kRotY, kRotX, kDrumRadius, kAxialOffset, kTorqueMax})
      p[k] = 0.0;
    for (int at : {kComW, kOffset, kPoint})
      zero3(at);
  } else {
    zero3(kAttach);
    if (!shape.fixed_exit) zero3(kPoint);
  }
}

namespace {
/// The checks of the quadrotor's own parameters (NaN-safe) that its part of the flattened
/// parameters p[k][kCableParamEnd..) and the shape do not hold: what a memo hit must still check.
bool quadrotor_rest_valid(const model::System& sys, const model::QuadrotorSlot& slot) {
  if (!sys.has_winch) return true;
  const model::WinchParams& w = slot.winch;
  return (w.side == 1 || w.side == -1) && model::all_finite(w.point);
}

/// The checks of the quadrotor's parameters and of its cables' mounts (NaN-safe).
bool quadrotor_valid(const model::System& sys, const model::QuadrotorSlot& slot,
                     const int* cable_idx, int s) {
  const model::QuadrotorParams& b = slot.body;
  if (!(std::isfinite(sys.gravity) && sys.gravity > 0)) return false;
  if (!(std::isfinite(b.arm_length) && b.arm_length > 0)) return false;
  if (!(std::isfinite(b.k_f) && b.k_f > 0 && std::isfinite(b.k_m) && b.k_m > 0)) return false;
  if (!(std::isfinite(b.thrust_max) && b.thrust_max > 0)) return false;
  if (!(std::isfinite(b.thrust_min) && b.thrust_min >= 0 && b.thrust_min <= b.thrust_max))
    return false;
  if (!(std::isfinite(b.mass) && b.mass > 0) || !model::all_finite(b.com) ||
      !std::isfinite(slot.yaw))
    return false;
  if (sys.has_winch) {
    const model::WinchParams& w = slot.winch;
    if (!(std::isfinite(w.mass) && w.mass >= 0)) return false;
    if (!(std::isfinite(w.drum_radius) && w.drum_radius >= 0)) return false;
    if (!(std::isfinite(w.torque_max) && w.torque_max > 0)) return false;
    if (!std::isfinite(w.axial_offset) || !model::all_finite(w.com)) return false;
    for (int k = 0; k < s; ++k)
      if (!finite_rot(sys.cables[static_cast<size_t>(cable_idx[k])].mount)) return false;
  } else if (!model::all_finite(slot.attach)) {
    return false;
  }
  return quadrotor_rest_valid(sys, slot);
}

/// build_statics_model, with a memo or without (null).
bool build(const model::System& sys, int j, const int* cable_idx, int s, QuadStaticsModel& q,
           StaticsModelMemo* memo) {
  // Input checks (NaN-safe), then the one templated builder on the flattened parameters. The
  // cables' own parameters are checked and every parameter flattened first: on a memo hit (a
  // sweep's next row, which changed only cable parameters) the quadrotor's part is bitwise the
  // one that passed quadrotor_valid when the memo was made, so only what that part does not hold
  // is checked again (the quadrotor's checks were ~1/3 of a case-study row's model building).
  if (j < 0 || j >= sys.n() || s < 1 || s > 2) return false;
  const model::QuadrotorSlot& slot = sys.quadrotors[static_cast<size_t>(j)];
  if (!model::all_finite(sys.payload.orientation)) return false;
  std::array<StaticsParams<double>, 2> p;
  StaticsShape shape;
  for (int k = 0; k < s; ++k) {
    const int i = cable_idx[k];
    if (i < 0 || i >= sys.m()) return false;
    const model::Cable& c = sys.cables[static_cast<size_t>(i)];
    if (!(std::isfinite(c.azimuth) && std::isfinite(c.inclination))) return false;
    if (!(std::isfinite(c.tension_min) && c.tension_min >= 0)) return false;
    if (std::isnan(c.tension_max)) return false;
    extract_statics_params(sys, j, i, p[static_cast<size_t>(k)], shape);
  }
  if (memo == nullptr) {
    if (!quadrotor_valid(sys, slot, cable_idx, s)) return false;
    statics_model_t(p.data(), s, shape, sys.payload.orientation, q);
    return true;
  }
  // The model's quadrotor part holds when everything past the cables' own parameters is bitwise
  // the same (bit patterns: -0.0 and 0.0 differ, as their sines do).
  bool same = memo->s == s && memo->shape.has_winch == shape.has_winch &&
              memo->shape.fixed_exit == shape.fixed_exit && memo->shape.side == shape.side;
  for (int k = 0; same && k < s; ++k) {
    const auto ku = static_cast<size_t>(k);
    std::uint64_t diff = 0;
    for (int i = kCableParamEnd; i < kStaticsParamCount; ++i) {
      const auto iu = static_cast<size_t>(i);
      diff |=
          std::bit_cast<std::uint64_t>(p[ku][iu]) ^ std::bit_cast<std::uint64_t>(memo->p[ku][iu]);
    }
    same = diff == 0;
  }
  if (same) {
    if (!quadrotor_rest_valid(sys, slot)) return false;
    for (int k = 0; k < s; ++k) {
      const auto ku = static_cast<size_t>(k);
      cable_statics_t(p[ku], sys.payload.orientation, q.cable[ku]);
    }
    return true;
  }
  if (!quadrotor_valid(sys, slot, cable_idx, s)) return false;
  statics_model_t(p.data(), s, shape, sys.payload.orientation, q);
  for (int k = 0; k < s; ++k)
    memo->p[static_cast<size_t>(k)] = p[static_cast<size_t>(k)];
  memo->shape = shape;
  memo->s = s;
  return true;
}
}  // namespace

bool build_statics_model(const model::System& sys, int j, const int* cable_idx, int s,
                         QuadStaticsModel& q) {
  return build(sys, j, cable_idx, s, q, nullptr);
}

bool build_statics_model(const model::System& sys, int j, const int* cable_idx, int s,
                         QuadStaticsModel& q, StaticsModelMemo& memo) {
  return build(sys, j, cable_idx, s, q, &memo);
}

}  // namespace vacts::wrench
