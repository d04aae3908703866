#pragma once
// The immutable description of one (V)ACTS configuration: quadrotors, winches, cables and payload.
// Plain value types; SI units inside (angles in radians), see
// docs/model.md §1-§3 and §8. A `System` is what the study loader produces after
// defaults and per-quadrotor / per-cable overrides are resolved: every quadrotor slot and every
// cable holds its own complete parameters, so the analysis never looks anything up.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

namespace vacts::model {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Whether every coefficient of the fixed-size matrix or vector `m` is finite. Eigen's allFinite
/// (x - x == x - x, coefficient by coefficient) is an out-of-line unrolled call in GCC's code, ~1 %
/// of a sweep row where the analysis checks its inputs per quadrotor; this is a loop of
/// std::isfinite that the compiler keeps inline.
template <class Derived>
bool all_finite(const Eigen::PlainObjectBase<Derived>& m) {
  bool ok = true;
  for (Eigen::Index k = 0; k < m.size(); ++k)
    ok = ok && std::isfinite(m.data()[k]);
  return ok;
}

/// Quadrotor body without winches (docs/model.md §2; the paper's eq:quad).
struct QuadrotorParams {
  double mass = 0.0;            ///< m_q (kg), body only
  Vec3 com = Vec3::Zero();      ///< x_Q, COM of the body in F_j (m)
  double arm_length = 0.0;      ///< r, propeller distance from J (m)
  double k_f = 0.0;             ///< thrust coefficient (N s^2 / rad^2)
  double k_m = 0.0;             ///< drag-moment coefficient (N m s^2 / rad^2)
  double thrust_min = 0.0;      ///< per-propeller lower bound f_min (N)
  double thrust_max = 0.0;      ///< per-propeller upper bound f_max (N)
  Vec3 inertia = Vec3::Zero();  ///< principal inertia of the body about its COM, in F_j (kg m^2)
};

enum class ExitModel { tangent, fixed };

/// Pose of a winch frame F_w in the quadrotor frame F_j (docs/model.md §3).
/// R_w = RotZ(rot_z) * RotY(rot_y) * RotX(rot_x); the drum axis is x_w.
struct WinchMount {
  Vec3 offset = Vec3::Zero();  ///< x_w, origin of F_w in F_j (m)
  double rot_z = 0.0;          ///< (rad)
  double rot_y = 0.0;          ///< (rad), optional
  double rot_x = 0.0;          ///< (rad), optional
};

/// Winch design shared by the cables of one quadrotor (docs/model.md §3). The mount is per cable.
struct WinchParams {
  double mass = 0.0;          ///< m_w (kg), one winch
  double drum_radius = 0.0;   ///< r_d (m)
  Vec3 com = Vec3::Zero();    ///< x_A, COM of the winch in F_w (m)
  double torque_max = 0.0;    ///< tau_max (N m), stall torque
  double axial_offset = 0.0;  ///< a, position of the coincident point along x_w (m)
  ExitModel exit = ExitModel::tangent;
  int side = 1;               ///< +1 or -1: which side of the drum the cable leaves (tangent exit)
  Vec3 point = Vec3::Zero();  ///< x_I in F_j for the fixed (guide hole) exit (m)
  double drum_inertia = 0.0;  ///< I_xx of the drum about x_w (kg m^2), dynamics only
  double speed_max = 0.0;  ///< no-load drum speed omega_r,max (rad/s), dynamics only; 0 = unlimited
};

enum class PayloadType { point, rigid };

struct PayloadParams {
  PayloadType type = PayloadType::point;
  double mass = 0.0;                    ///< m_p (kg)
  Vec3 com = Vec3::Zero();              ///< x_C in F_p (m), rigid only
  Vec3 inertia = Vec3::Zero();          ///< principal inertia about C in F_p (kg m^2), rigid only
  std::vector<Vec3> attachments;        ///< x_B,i in F_p (m); point mass: one entry, the origin
  Vec3 position = Vec3::Zero();         ///< x_p in F_0 (m)
  Mat3 orientation = Mat3::Identity();  ///< R_p, F_p in F_0
};

/// One quadrotor, fully resolved (base values with its overrides applied).
struct QuadrotorSlot {
  QuadrotorParams body;
  WinchParams winch;           ///< meaningful only when System::has_winch
  double yaw = 0.0;            ///< psi_j (rad)
  Vec3 attach = Vec3::Zero();  ///< ACTS only: cable attachment x_I in F_j (m)
  /// Placed by `quadrotors[j].position` (docs/model.md §10b): its cables' directions and lengths
  /// are derived from `position` (study::place_quadrotor), not given.
  bool placed = false;
  Vec3 position = Vec3::Zero();  ///< placed only: x_J - x_p in F_0 (m), at level attitude
};

/// One cable, from payload attachment B_i to quadrotor `quadrotor` (docs/model.md §1).
struct Cable {
  int quadrotor = 0;          ///< index j of the quadrotor it ends on
  int attachment = 0;         ///< index into PayloadParams::attachments
  double azimuth = 0.0;       ///< phi_i (rad), in F_p
  double inclination = 0.0;   ///< theta_i (rad) from z_p
  double length = 1.0;        ///< l_i (m)
  double tension_min = 0.0;   ///< lower tension bound (N), >= 0
  double tension_max = kInf;  ///< optional cap (N): cable or sensor rating; `cap` limit
  WinchMount mount;           ///< resolved mount of this cable's winch (VACTS only)
};

/// The wrench the cables must supply (docs/model.md §5).
struct Required {
  Vec3 external_force = Vec3::Zero();      ///< f_e on the payload, in F_0 (N)
  Vec3 external_moment = Vec3::Zero();     ///< m_e on the payload, in F_0 (N m)
  Vec3 disturbance_force = Vec3::Zero();   ///< half-widths of the disturbance box (N)
  Vec3 disturbance_moment = Vec3::Zero();  ///< half-widths (N m)
  double moment_scale = 1.0;               ///< L (m): moments are divided by L in W
};

struct System {
  double gravity = 9.81;   ///< g0 (m/s^2), gravity is -g0 e3 in F_0
  bool has_winch = false;  ///< VACTS (true) or ACTS (false)
  std::vector<QuadrotorSlot> quadrotors;
  std::vector<Cable> cables;
  PayloadParams payload;
  Required required;

  /// Number of quadrotors n and cables m.
  [[nodiscard]] int n() const { return static_cast<int>(quadrotors.size()); }
  [[nodiscard]] int m() const { return static_cast<int>(cables.size()); }
};

/// Number of cables s_j that end on quadrotor j.
int cables_on(const System& sys, int j);

/// Number of quadrotors that hold two cables: those whose tension space is a polygon
/// (docs/model.md §5), which certification (§11) does not cover.
int polygon_quadrotors(const System& sys);

/// Indices of the cables that end on quadrotor j, in cable order (at most 2 in valid systems).
std::vector<int> cable_indices_on(const System& sys, int j);

/// Mass m_j = m_q + s_j m_w of quadrotor j (kg); ACTS: m_q.
double quadrotor_mass(const System& sys, int j);

/// Coincident point x_I of cable i in F_j (m), docs/model.md §3, for a cable whose world
/// direction (from B_i towards the quadrotor) is `v` and a quadrotor attitude R_j (F_j in F_0).
/// Fixed exit: the guide hole; tangent exit: tangent to the drum (model::tangent_exit_point);
/// ACTS: the attachment.
Vec3 coincident_point(const System& sys, int i, const Vec3& v, const Mat3& R_j);

/// COM x_G of quadrotor j with its winches, in F_j (m) (docs/model.md §2).
Vec3 quadrotor_com(const System& sys, int j);

}  // namespace vacts::model
