#pragma once
// Systems whose quadrotors hold two cables (s_j = 2, docs/model.md §10), for the tests and the
// benchmarks of wrench/minkowski.hpp. Header-only, free of GoogleTest (benchmarks/ includes it).

#include <cmath>

#include "support/case_study.hpp"
#include "vacts/model/system.hpp"

namespace vacts::testing {

inline constexpr double kCoupledDeg = M_PI / 180.0;

/// Cable from payload point b (F_p, m) to quadrotor point p (F_p, m): azimuth, inclination and
/// length of the vector p - b, so the two cables of a quadrotor end at the same point (geometry
/// that closes).
inline model::Cable cable_to(int quad, int attachment, const model::Vec3& b, const model::Vec3& p) {
  const model::Vec3 v = p - b;
  model::Cable c;
  c.quadrotor = quad;
  c.attachment = attachment;
  c.length = v.norm();
  c.azimuth = std::atan2(v.y(), v.x());
  c.inclination = std::acos(v.z() / c.length);
  return c;
}

/// FlyCrane-like system: a 1.2 kg rigid payload, attachments B_0..B_2 on a 0.3 m circle (90, 210,
/// 330 deg), quadrotor j above the middle of B_j B_{j+1} at 0.45 m from the axis and 0.85 m up,
/// holding the cables to B_j and B_{j+1}. Propellers of 8 N (two cables per quadrotor).
inline model::System flycrane(int quads = 3, double radius = 0.3) {
  model::System s = vacts::testing::case_study_system(true, 45.0);
  s.payload.type = model::PayloadType::rigid;
  s.payload.mass = 1.2;
  s.payload.com = model::Vec3(0.0, 0.0, -0.03);
  s.required.moment_scale = 0.3;
  s.quadrotors.assign(static_cast<size_t>(quads), s.quadrotors[0]);
  for (auto& q : s.quadrotors)
    q.body.thrust_max = 8.0;
  s.cables.clear();
  s.payload.attachments.clear();
  const int nb = quads;
  for (int i = 0; i < nb; ++i) {
    const double a = (90.0 + 360.0 * i / nb) * kCoupledDeg;
    s.payload.attachments.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.0);
  }
  for (int j = 0; j < quads; ++j) {
    const double a = (90.0 + 360.0 * (j + 0.5) / nb) * kCoupledDeg;
    const model::Vec3 p(0.45 * std::cos(a), 0.45 * std::sin(a), 0.85);
    const int b0 = j, b1 = (j + 1) % nb;
    s.cables.push_back(cable_to(j, b0, s.payload.attachments[static_cast<size_t>(b0)], p));
    s.cables.push_back(cable_to(j, b1, s.payload.attachments[static_cast<size_t>(b1)], p));
    s.quadrotors[static_cast<size_t>(j)].yaw = a;
  }
  return s;
}

/// A 1 kg point mass under four quadrotors (azimuths 0, 90, 180, 270 deg), each holding two
/// cables whose directions differ by +-6 deg of azimuth (winch exits apart on the quadrotor).
inline model::System point_mass_four() {
  model::System s = vacts::testing::case_study_system(true, 40.0);
  s.quadrotors.assign(4, s.quadrotors[0]);
  for (auto& q : s.quadrotors)
    q.body.thrust_max = 8.0;
  s.cables.clear();
  for (int j = 0; j < 4; ++j) {
    for (int k = 0; k < 2; ++k) {
      model::Cable c;
      c.quadrotor = j;
      c.attachment = 0;
      c.azimuth = (90.0 * j + (k ? 6.0 : -6.0)) * kCoupledDeg;
      c.inclination = (40.0 + (k ? 3.0 : -3.0)) * kCoupledDeg;
      c.length = 1.0;
      s.cables.push_back(c);
    }
    s.quadrotors[static_cast<size_t>(j)].yaw = 90.0 * j * kCoupledDeg;
  }
  return s;
}

}  // namespace vacts::testing
