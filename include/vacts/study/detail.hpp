#pragma once
// Helpers shared by the study sources (not part of the contract other areas code against).

#include <string>

#include "vacts/model/system.hpp"

namespace vacts::study::detail {

/// Radians to degrees for files and messages; snaps to 9 decimals when that is within 1e-12
/// relative, so that 50 deg read and written back prints as 50 (not 50.00000000000001).
double to_degrees(double rad);
/// Degrees (file units) to radians.
double to_radians(double deg);

/// Euler angles [roll, pitch, yaw] (rad) of R = RotZ(yaw) RotY(pitch) RotX(roll), the payload
/// attitude convention of study files; pitch in [-pi/2, pi/2], roll 0 at gimbal lock.
model::Vec3 attitude_angles(const model::Mat3& R);
/// R = RotZ(yaw) RotY(pitch) RotX(roll) from [roll, pitch, yaw] (rad).
model::Mat3 attitude_matrix(const model::Vec3& rpy);

/// Shortest decimal text that reads back to the same double.
std::string format_number(double x);

}  // namespace vacts::study::detail
