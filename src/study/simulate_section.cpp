// The `simulate:` section of a study file (docs/simulation.md), read by the loader with the
// validating reader into the typed sim::SimulateSpec (Study::simulate; angles in degrees in the
// file, radians in the spec).

#include <cmath>
#include <numbers>

#include "vacts/study/detail.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"

namespace vacts::study {

using sim::Vec3;
using sim::VectorXd;
using sim::Waypoint;
namespace {

// A loop rate must give a whole number of integrator steps per period.
void check_rate(const Reader& r, std::string_view key, double rate, double step) {
  const double k = 1.0 / (rate * step);
  if (!(std::abs(k - std::round(k)) <= 1e-6 * k && std::round(k) >= 1.0)) {
    r.fail(key, "expected a rate whose period is a whole number of steps (step " +
                    std::to_string(step) + " s), found " + std::to_string(rate) + " Hz");
  }
}

sim::SimulateSpec read_simulate_section(const Reader& r, const Study& st) {
  sim::SimulateSpec o;
  r.expect_map();
  {
    const std::string integ = r.choice("integrator", {"rk4", "euler", "implicit_midpoint"}, "rk4");
    o.integrator = integ == "rk4"     ? sim::Integrator::rk4
                   : integ == "euler" ? sim::Integrator::euler
                                      : sim::Integrator::implicit_midpoint;
  }
  o.jacobian_every = static_cast<int>(r.integer("jacobian_every", o.jacobian_every, 1, 1000000));
  o.newton_tolerance = r.number("newton_tolerance", o.newton_tolerance, Range::closed(1e-15, 1e-3));
  o.step = r.number("step", o.step, Range::closed(1e-6, 0.1));
  o.duration = r.number("duration", 0.0, Range::closed(0.0, 1e5));
  {
    const Reader rates = r.map("rates");
    o.main_rate = rates.number("main", o.main_rate, Range::positive());
    o.attitude_rate = rates.number("attitude", o.attitude_rate, Range::positive());
    check_rate(rates, "main", o.main_rate, o.step);
    check_rate(rates, "attitude", o.attitude_rate, o.step);
    rates.finish();
  }
  {
    const Reader c = r.map("control");
    o.cutoff = c.number("cutoff", o.cutoff, Range::positive());
    o.damping = c.number("damping", o.damping, Range::positive());
    o.winch_gain = c.number("winch_gain", o.winch_gain, Range::non_negative());
    o.speed_fraction = c.number("speed_fraction", o.speed_fraction, Range{0.0, 1.0, true, false});
    o.attitude_cutoff = c.number("attitude_cutoff", o.attitude_cutoff, Range::positive());
    o.attitude_damping = c.number("attitude_damping", o.attitude_damping, Range::positive());
    o.moment_feedforward = c.boolean("moment_feedforward", o.moment_feedforward);
    o.tension_min = c.number("tension_min", o.tension_min, Range::non_negative());
    c.finish();
  }
  {
    const Reader p = r.map("plant");
    o.cable_stiffness = p.number("cable_stiffness", o.cable_stiffness, Range::positive());
    o.cable_damping = p.number("cable_damping", o.cable_damping, Range::non_negative());
    o.servo_gain = p.number("servo_gain", o.servo_gain, Range::non_negative());
    o.servo_integral = p.number("servo_integral", o.servo_integral, Range::non_negative());
    o.drum_inertia = p.number("drum_inertia", o.drum_inertia, Range::positive());
    o.speed_max = p.number("speed_max", o.speed_max, Range::positive());
    p.finish();
  }
  {
    const Reader m = r.map("measurement");
    o.noise_position = m.number("noise_position", 0.0, Range::non_negative());
    o.noise_velocity = m.number("noise_velocity", 0.0, Range::non_negative());
    o.latency = m.number("latency", 0.0, Range::closed(0.0, 1.0));
    const double k = o.latency / o.step;
    if (!(std::abs(k - std::round(k)) <= 1e-6 * std::max(1.0, k))) {
      m.fail("latency", "expected a multiple of the step " + std::to_string(o.step) + " s, found " +
                            std::to_string(o.latency));
    }
    o.seed = static_cast<unsigned>(m.integer("seed", 1, 0, 4294967295LL));
    m.finish();
  }
  {
    const Reader out = r.map("output");
    o.output_every = static_cast<int>(out.integer("every", 10, 1, 1000000));
    out.finish();
  }
  o.start = r.vec3("start", st.system.payload.position);
  const bool rigid = st.system.payload.type == model::PayloadType::rigid;
  // A rigid payload starts at the system's attitude (payload.attitude), the reference's origin.
  if (rigid) o.start_attitude = detail::attitude_angles(st.system.payload.orientation);
  const int m = st.system.m();
  const double deg = std::numbers::pi / 180.0;
  double prev = 0.0;
  for (const Reader& w : r.list("waypoints")) {
    Waypoint wp;
    wp.time = w.number("time", Range::above(prev));
    prev = wp.time;
    if (w.has("payload")) wp.payload = w.vec3("payload");
    if (w.has("attitude")) {
      if (!rigid) {
        w.fail("attitude",
               "applies to a rigid payload only (system.payload.type: rigid); a point mass has no "
               "attitude");
      }
      // roll and yaw within one turn; pitch inside (-90, 90) deg, where the angles are unique
      const std::vector<double> a = w.numbers("attitude", Range::closed(-360.0, 360.0), 3, 3);
      if (!(std::abs(a[1]) < 90.0)) {
        w.fail("attitude",
               "expected a pitch (second angle) strictly between -90 and 90 deg, found " +
                   std::to_string(a[1]));
      }
      wp.attitude = Vec3(a[0] * deg, a[1] * deg, a[2] * deg);
    }
    auto per_cable = [&](std::string_view key, const Range& range, double scale,
                         std::optional<VectorXd>& out) {
      if (!w.has(key)) return;
      const std::vector<double> v =
          w.numbers(key, range, static_cast<size_t>(m), static_cast<size_t>(m));
      out = VectorXd(m);
      for (int i = 0; i < m; ++i)
        (*out)[i] = v[static_cast<size_t>(i)] * scale;
    };
    per_cable("lengths", Range::positive(), 1.0, wp.lengths);
    per_cable("azimuth", Range::closed(-360.0, 360.0), deg, wp.azimuth);
    per_cable("inclination", Range{0.0, 180.0, true, true}, deg, wp.inclination);
    w.finish();
    o.waypoints.push_back(wp);
  }
  r.finish();
  if (!(o.duration > 0.0) && o.waypoints.empty())
    r.fail("expected `duration` > 0 or at least one waypoint");
  return o;
}

}  // namespace

void read_simulate(const YAML::Node& section, Study& st) {
  const Reader r(section, "simulate", st.file);
  st.where.simulate = r.where();
  if (r.is_null()) return;  // absent: simulate_spec() refuses it when asked
  st.simulate = read_simulate_section(r, st);
}

sim::SimulateSpec simulate_spec(const Study& st) {
  if (st.simulate) return *st.simulate;
  // No section reads as an empty one, which has neither a duration nor a waypoint: the same error,
  // at the same place, as before the section was typed.
  return read_simulate_section(Reader(YAML::Node(), "simulate", st.file, st.where.simulate), st);
}

}  // namespace vacts::study
