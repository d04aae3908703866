#pragma once
// The paper's case study (docs/model.md §7) for tests and benchmarks, written once: the System
// built in code (for the areas below `study`), and study text whose system is the committed
// studies/bench/throughput.yaml (for the sweep engine and the program), with the caller's sweep.
//
// Header-only and free of GoogleTest so that benchmarks/ can include it too (they define
// VACTS_SOURCE_DIR like the test support library does).

#include <fstream>
#include <initializer_list>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "vacts/model/system.hpp"

namespace vacts::testing {

/// The case study's quadrotor body (docs/model.md §7): m_q = 1.05 kg, x_Q = [0, 0, -0.02] m in
/// F_j, arm r = 0.125 m, k_f = 3.55e-6, k_m = 5.4e-8, f_p in [0, 4.5] N, principal inertia
/// [0.0123, 0.0123, 0.0224] kg m^2 (studies/paper/*.yaml).
inline model::QuadrotorParams case_study_quadrotor() {
  model::QuadrotorParams b;
  b.mass = 1.05;
  b.com = model::Vec3(0, 0, -0.02);
  b.arm_length = 0.125;
  b.k_f = 3.55e-6;
  b.k_m = 5.4e-8;
  b.thrust_min = 0.0;
  b.thrust_max = 4.5;
  b.inertia = model::Vec3(0.0123, 0.0123, 0.0224);
  return b;
}

/// The case study's winch: m_w = 0.15 kg, drum radius 0.02 m, stall torque 6 kg.cm = 0.5886 N m,
/// coincident point 0.02 m along the drum axis, tangent exit on side +1, mounted at J.
inline model::WinchParams case_study_winch() {
  model::WinchParams w;
  w.mass = 0.15;
  w.drum_radius = 0.02;
  w.torque_max = 0.5886;
  w.axial_offset = 0.02;
  w.exit = model::ExitModel::tangent;
  w.side = 1;
  return w;
}

/// The case study: n = m = 3, cable i on quadrotor i at azimuth 0, 120, -120 deg and the common
/// inclination `inclination_deg` (deg), 1 m cables, a 1 kg point mass, g0 = 9.81 m/s^2, yaw 0.
/// With `winch` a VACTS (case_study_winch, mount offset 0), else its ACTS twin (attachment at J).
inline model::System case_study_system(bool winch = true, double inclination_deg = 50.0) {
  constexpr double deg = std::numbers::pi / 180.0;
  model::System s;
  s.gravity = 9.81;
  s.has_winch = winch;
  model::QuadrotorSlot q;
  q.body = case_study_quadrotor();
  q.winch = case_study_winch();
  s.quadrotors.assign(3, q);
  const double azimuth_deg[3] = {0.0, 120.0, -120.0};
  for (int i = 0; i < 3; ++i) {
    model::Cable c;
    c.quadrotor = i;
    c.azimuth = azimuth_deg[i] * deg;
    c.inclination = inclination_deg * deg;
    c.length = 1.0;
    s.cables.push_back(c);
  }
  s.payload.type = model::PayloadType::point;
  s.payload.mass = 1.0;
  s.payload.attachments = {model::Vec3::Zero()};
  return s;
}

/// Draws quadrotor 0 of a case-study system `s` (case_study_system) at random, for the tests that
/// hold a fast statics path against a reference on many configurations: cable 0's azimuth, the
/// yaw, the COM, f_min, the attachment, the winch's side, drum radius, axial offset and stall
/// torque, for `kind` 1 a fixed exit point, cable 0's mount offset and rotations (units of
/// docs/model.md §8: m, rad, N, N m). With `wide`, f_min is sometimes close to f_max (narrow
/// pieces, or none feasible at any sample), the stall torque starts at 0.05 instead of 0.2 N m
/// and some cables get a rating (N); without it, the draws of the first test that used it.
/// The draws are made in a fixed order from `rng`, so a seed names one set of systems.
inline void randomize_quadrotor0(model::System& s, std::mt19937& rng, int kind, bool wide) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  constexpr double pi = std::numbers::pi;
  s.cables[0].azimuth = pi * U(rng);
  model::QuadrotorSlot& q = s.quadrotors[0];
  q.yaw = pi * U(rng);
  q.body.com = model::Vec3(0.02 * U(rng), 0.02 * U(rng), -0.02 + 0.01 * U(rng));
  if (wide) {
    q.body.thrust_min = U(rng) > 0.6 ? 4.0 + 0.45 * U(rng) : 0.3 * (1.0 + U(rng));
  } else {
    q.body.thrust_min = 0.3 * (1.0 + U(rng));
  }
  q.attach = model::Vec3(0.03 * U(rng), 0.03 * U(rng), -0.05 + 0.02 * U(rng));
  q.winch.side = U(rng) > 0 ? 1 : -1;
  q.winch.drum_radius = 0.01 + 0.02 * (1.0 + U(rng));
  q.winch.axial_offset = 0.03 * U(rng);
  q.winch.torque_max = (wide ? 0.05 : 0.2) + 0.4 * (1.0 + U(rng));
  if (kind == 1) {
    q.winch.exit = model::ExitModel::fixed;
    q.winch.point = model::Vec3(0.01 * U(rng), 0.01 * U(rng), -0.064);
  }
  s.cables[0].mount.offset = model::Vec3(0.04 * U(rng), 0.04 * U(rng), -0.03 + 0.02 * U(rng));
  s.cables[0].mount.rot_z = pi * U(rng);
  s.cables[0].mount.rot_y = 0.3 * U(rng);
  s.cables[0].mount.rot_x = 0.3 * U(rng);
  if (wide && U(rng) > 0.7) s.cables[0].tension_max = 3.0 + 10.0 * (1.0 + U(rng));
}

/// The paper's experiment (docs/model.md §7, studies/paper/experiment.yaml): the case study with
/// a 0.67 kg payload and the prototype's guide-hole exit x_I = [0, 0, -0.064] m in F_j, with the
/// servo's reflected drum inertia 5e-3 kg m^2 and no-load speed 6.5 rad/s that experiment.yaml
/// chooses.
inline model::System experiment_system(double inclination_deg = 45.0) {
  model::System s = case_study_system(true, inclination_deg);
  for (model::QuadrotorSlot& q : s.quadrotors) {
    q.winch.exit = model::ExitModel::fixed;
    q.winch.point = model::Vec3(0, 0, -0.064);
    q.winch.drum_inertia = 5e-3;
    q.winch.speed_max = 6.5;
  }
  s.payload.mass = 0.67;
  return s;
}

/// The text of studies/bench/throughput.yaml without its leading comment lines.
inline std::string throughput_study_text() {
  const std::string path = std::string(VACTS_SOURCE_DIR) + "/studies/bench/throughput.yaml";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the committed case-study study");
  std::string text, line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header && line.rfind('#', 0) == 0) continue;
    header = false;
    text += line + '\n';
  }
  return text;
}

/// Sweep axes for case_study_text: 7 drum radii x 2 mount offsets x 17 inclinations (238 rows).
inline const std::string kSmallSweep =
    "  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: 7}}\n"
    "  - {path: winch.mount.offset, values: [[0, 0, 0], [0.03, 0, -0.05]]}\n"
    "  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, step: 5}}\n";

/// A study of the case study (the system of studies/bench/throughput.yaml) named `name`, with its
/// sweep axes replaced by `sweep` (YAML lines of the `sweep:` list, each ending in a newline;
/// empty: no sweep, one row).
inline std::string case_study_text(const std::string& name, const std::string& sweep) {
  std::string text = throughput_study_text();
  const std::size_t at_name = text.find("\nname: ");
  const std::size_t at_sweep = text.find("\nsweep:\n");
  if (at_name == std::string::npos || at_sweep == std::string::npos)
    throw std::runtime_error("studies/bench/throughput.yaml: expected `name:` and `sweep:` lines");
  const std::size_t name_end = text.find('\n', at_name + 1);
  std::string out = text.substr(0, at_name) + "\nname: " + name +
                    text.substr(name_end, at_sweep - name_end) + '\n';
  if (!sweep.empty()) out += "sweep:\n" + sweep;
  return out;
}

/// studies/bench/throughput.yaml as it is (its own sweep), with the k-th `count: N` of its sweep
/// replaced by counts[k] (the same override scripts/sweep_throughput.sh makes).
inline std::string throughput_study_text(std::initializer_list<long> counts) {
  std::string text = throughput_study_text();
  std::size_t at = text.find("\nsweep:\n");
  if (at == std::string::npos)
    throw std::runtime_error("studies/bench/throughput.yaml: expected a `sweep:` line");
  for (const long n : counts) {
    at = text.find("count: ", at);
    if (at == std::string::npos)
      throw std::runtime_error("studies/bench/throughput.yaml: fewer `count:` keys than overrides");
    at += 7;
    const std::size_t end = text.find_first_not_of("0123456789", at);
    text.replace(at, end - at, std::to_string(n));
  }
  return text;
}

}  // namespace vacts::testing
