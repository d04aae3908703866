#pragma once
// Internal helpers of the simulation sources (hover.cpp, plant.cpp, scheduler.cpp): state access
// and the running error statistics. Not installed: the state layout is documented in
// simulation.hpp.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "vacts/kinematics/kinematics.hpp"

namespace vacts::sim::detail {

using kinematics::Mat3;
using kinematics::Vec3;
using kinematics::VectorXd;

/// Rotation of the unit quaternion (w, x, y, z) stored at x[off].
inline Mat3 rotation_of(const VectorXd& x, int off) {
  // Normalised on the fly: inside an RK4 stage the quaternion drifts from unit norm by O(h).
  return Eigen::Quaterniond(x[off], x[off + 1], x[off + 2], x[off + 3])
      .normalized()
      .toRotationMatrix();
}

/// qdot = 1/2 [0, omega] (x) q with omega in F_0 (rad/s), for the quaternion at x[off].
inline Eigen::Vector4d quaternion_rate(const VectorXd& x, int off, const Vec3& w) {
  const Eigen::Quaterniond q(x[off], x[off + 1], x[off + 2], x[off + 3]);
  const Eigen::Quaterniond qd = Eigen::Quaterniond(0.0, w.x(), w.y(), w.z()) * q;
  return {0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z()};
}

/// Mean, standard deviation, RMS and largest magnitude of a 3-vector sampled over a run.
struct ErrorStats {
  Vec3 sum = Vec3::Zero(), sq = Vec3::Zero(), max = Vec3::Zero();
  long n = 0;
  void add(const Vec3& e) {
    sum += e;
    sq += e.cwiseAbs2();
    max = max.cwiseMax(e.cwiseAbs());
    ++n;
  }
  void finish(Vec3& mean, Vec3& std, Vec3& rms, Vec3& max_abs) const {
    max_abs = max;
    if (n == 0) return;
    const double ns = static_cast<double>(n);
    mean = sum / ns;
    rms = (sq / ns).cwiseSqrt();
    std = (sq / ns - mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  }
};

}  // namespace vacts::sim::detail
