// Flattening of a System's continuous leg parameters for the optimiser's leg statics
// (include/vacts/optimize/leg_statics.hpp).
#include "vacts/optimize/leg_statics.hpp"

namespace vacts::optimize::detail {

void extract_leg(const model::System& sys, int i, LegParams<double>& p, LegShape& shape) {
  const model::Cable& cab = sys.cables[static_cast<std::size_t>(i)];
  const model::QuadrotorSlot& q = sys.quadrotors[static_cast<std::size_t>(cab.quadrotor)];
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
  // Parameters the statics does not read are zeroed, so that a design variable acting only on
  // them is detected as having no effect (DesignModel refuses it).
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

void extract_payload(const model::System& sys, std::array<double, kPayloadCount>& q) {
  q[kPayloadMass] = sys.payload.mass;
  q[kPGravity] = sys.gravity;
  for (int k = 0; k < 3; ++k) {
    q[kForceExt + k] = sys.required.external_force[k];
    q[kDistForce + k] = sys.required.disturbance_force[k];
  }
}

}  // namespace vacts::optimize::detail
