#pragma once
// Reference of the closed-loop simulation (docs/simulation.md): waypoint k-1 -> k along a
// rest-to-rest quintic (control::Quintic) for the payload position, the payload attitude angles
// (rigid payloads) and the cable parameters; evaluated into a control::TaskReference.

#include <vector>

#include "vacts/control/control.hpp"
#include "vacts/kinematics/kinematics.hpp"

namespace vacts::sim {

struct Waypoint;

/// Payload attitude from roll, pitch, yaw (rad): R_p = R_z(yaw) R_y(pitch) R_x(roll), the study
/// format's `attitude` convention (docs/model.md §1, §13).
kinematics::Mat3 attitude_matrix(const kinematics::Vec3& rpy);

/// Angular velocity and acceleration (rad/s, rad/s^2, F_0) of R_z R_y R_x from the angles (rad),
/// their rates and accelerations: omega = yawdot e_z + pitchdot R_z e_y + rolldot R_z R_y e_x.
void attitude_rates(const kinematics::Vec3& rpy, const kinematics::Vec3& rate,
                    const kinematics::Vec3& acc, kinematics::Vec3& omega, kinematics::Vec3& alpha);

/// The piecewise-quintic reference. Vector layout [x_p (3), roll/pitch/yaw (3, rigid only),
/// phi (m), theta (m), l (m)].
class Reference {
 public:
  /// Starts at rest at (x0, rpy0, phi0, theta0, l0) (m, rad); absent waypoint fields hold the
  /// previous value.
  Reference(const kinematics::Model& km, const kinematics::Vec3& x0, const kinematics::Vec3& rpy0,
            const kinematics::VectorXd& phi0, const kinematics::VectorXd& theta0,
            const kinematics::VectorXd& l0, const std::vector<Waypoint>& waypoints);
  /// Fills ref (pose, xdot, xddot in the layout of kinematics.hpp) at time t (s); allocates
  /// nothing.
  void eval(double t, control::TaskReference& ref);
  /// Roll, pitch, yaw (rad) of the last eval (zero for a point mass).
  [[nodiscard]] const kinematics::Vec3& attitude() const { return rpy_; }

 private:
  int m_ = 0, na_ = 0;  // cables; 3 attitude angles for a rigid payload, else 0
  std::vector<int> cable_col_;
  std::vector<control::Quintic> segs_;
  kinematics::VectorXd p_, v_, a_;
  kinematics::Vec3 rpy_ = kinematics::Vec3::Zero();
};

}  // namespace vacts::sim
