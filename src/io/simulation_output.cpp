// trajectory.csv and summary.json of `vacts simulate`; see simulation_output.hpp.
#include "vacts/io/simulation_output.hpp"

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "vacts/io/files.hpp"
#include "vacts/io/results.hpp"  // json_number: the results.json number convention
#include "vacts/study/detail.hpp"

namespace vacts::io {
namespace {

void put(std::string& s, double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);  // shortest round-trip form
  s.append(b, r.ptr);
}

nlohmann::json arr(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    a.push_back(json_number(v[i]));  // null for NaN, "inf" / "-inf"
  return a;
}

}  // namespace

TrajectoryWriter::TrajectoryWriter(int n, int m, bool rigid) : n_(n), m_(m), rigid_(rigid) {
  std::string h = "t,x_p,y_p,z_p,vx_p,vy_p,vz_p,xd_p,yd_p,zd_p";
  if (rigid_) {
    h += ",qw_p,qx_p,qy_p,qz_p,wx_p,wy_p,wz_p,roll_p,pitch_p,yaw_p,rolld_p,pitchd_p,yawd_p";
  }
  for (int j = 0; j < n; ++j) {
    const std::string s = std::to_string(j);
    for (const char* f :
         {"x_", "y_", "z_", "vx_", "vy_", "vz_", "qw_", "qx_", "qy_", "qz_", "thrust_"}) {
      // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on the chained
      // operator+ of temporaries once this is inlined.
      h += ',';
      h += f;
      h += s;
    }
  }
  for (int i = 0; i < m; ++i) {
    const std::string s = std::to_string(i);
    for (const char* f : {"l_", "ld_", "tension_", "winch_speed_"}) {
      h += ',';
      h += f;
      h += s;
    }
  }
  csv_ = h + "\n";
  csv_.reserve(1 << 20);
}

void TrajectoryWriter::add(const sim::Row& r) {
  std::string& csv = csv_;
  put(csv, r.t);
  auto v3 = [&](const Eigen::Vector3d& v) {
    for (int c = 0; c < 3; ++c) {
      csv += ',';
      put(csv, v[c]);
    }
  };
  v3(r.x_p);
  v3(r.v_p);
  v3(r.x_p_desired);
  if (rigid_) {
    for (int c = 0; c < 4; ++c) {
      csv += ',';
      put(csv, r.q_p[c]);
    }
    v3(r.w_p);
    const Eigen::Quaterniond q(r.q_p[0], r.q_p[1], r.q_p[2], r.q_p[3]);
    v3(study::detail::attitude_angles(q.normalized().toRotationMatrix()));
    v3(r.attitude_desired);
  }
  for (int j = 0; j < n_; ++j) {
    v3(r.x_q[static_cast<size_t>(j)]);
    v3(r.v_q[static_cast<size_t>(j)]);
    for (int c = 0; c < 4; ++c) {
      csv += ',';
      put(csv, r.q_q[static_cast<size_t>(j)][c]);
    }
    csv += ',';
    put(csv, r.thrust[j]);
  }
  for (int i = 0; i < m_; ++i) {
    for (double v : {r.l[i], r.l_desired[i], r.tension[i], r.winch_speed[i]}) {
      csv += ',';
      put(csv, v);
    }
  }
  csv += '\n';
}

std::string summary_json(const SimulationInfo& info, const sim::Options& opt,
                         const sim::Summary& S) {
  nlohmann::json j;
  j["study"] = info.study;
  j["study_sha256"] = info.study_sha256;
  j["version"] = VACTS_VERSION;
  j["status"] = S.diverged ? "diverged" : "ok";
  j["integrator"] = opt.integrator == sim::Integrator::rk4 ? "rk4 (classic Runge-Kutta, order 4)"
                    : opt.integrator == sim::Integrator::euler ? "semi-implicit Euler (order 1)"
                                                               : "implicit midpoint (order 2)";
  j["step"] = opt.step;
  j["rates"] = {
      {"integrator", 1.0 / opt.step}, {"main", opt.main_rate}, {"attitude", opt.attitude_rate}};
  j["errors_sampled_at"] = opt.main_rate;
  j["payload_error"] = {{"axes", {"x", "y", "z"}},
                        {"mean", arr(S.payload_error_mean)},
                        {"std", arr(S.payload_error_std)},
                        {"rms", arr(S.payload_error_rms)},
                        {"max_abs", arr(S.payload_error_max)}};
  if (info.rigid) {
    const double deg = 180.0 / std::numbers::pi;
    j["payload_attitude_error"] = {
        {"axes", {"x", "y", "z"}},
        {"definition", "rotation vector of R_p R_p,desired^T in F_0 (deg)"},
        {"mean", arr(deg * S.attitude_error_mean)},
        {"std", arr(deg * S.attitude_error_std)},
        {"rms", arr(deg * S.attitude_error_rms)},
        {"max_abs", arr(deg * S.attitude_error_max)}};
    j["tension_distribution"] = {{"floor", opt.tension_min},
                                 {"infeasible_time", S.tension_infeasible_time},
                                 {"iterations_max", S.tension_iterations_max}};
  }
  j["length_error"] = {{"mean", arr(S.length_error_mean)},
                       {"std", arr(S.length_error_std)},
                       {"max_abs", arr(S.length_error_max)}};
  j["winch_saturation_time"] = arr(S.winch_saturation_time);
  j["propeller_saturation_time"] = S.propeller_saturation_time;
  j["tension_min"] = arr(S.tension_min);
  j["tension_max"] = arr(S.tension_max);
  j["minimal_tension"] = json_number(S.tension_min.size() ? S.tension_min.minCoeff() : NAN);
  j["simulated_time"] = S.simulated_time;
  j["steps"] = S.steps;
  j["wall_time"] = S.wall_time;
  j["simulated_seconds_per_wall_second"] =
      json_number(S.wall_time > 0 ? S.simulated_time / S.wall_time : NAN);
  j["units"] = "SI: m, s, N, rad/s; errors are actual - desired";
  return j.dump(2) + "\n";
}

void write_simulation(const std::filesystem::path& dir, const TrajectoryWriter& trajectory,
                      const std::string& summary) {
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "trajectory.csv", trajectory.text());
  write_file_atomic(dir / "summary.json", summary);
}

}  // namespace vacts::io
