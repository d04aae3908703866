// The outputs of `vacts simulate` (moved out of src/cli/cmd_simulate.cpp so that the Python
// module formats the same bytes).
#include "vacts/io/simulation_report.hpp"

#include <charconv>
#include <cmath>

namespace vacts::io {

namespace {

void put(std::string& s, double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);  // shortest round-trip form
  s.append(b, r.ptr);
}

nlohmann::json num(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  return v;
}

nlohmann::json arr(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    a.push_back(num(v[i]));
  return a;
}

}  // namespace

std::string trajectory_header(int n, int m) {
  std::string h = "t,x_p,y_p,z_p,vx_p,vy_p,vz_p,xd_p,yd_p,zd_p";
  for (int j = 0; j < n; ++j) {
    const std::string s = std::to_string(j);
    for (const char* f :
         {"x_", "y_", "z_", "vx_", "vy_", "vz_", "qw_", "qx_", "qy_", "qz_", "thrust_"})
      h += "," + std::string(f) + s;
  }
  for (int i = 0; i < m; ++i) {
    const std::string s = std::to_string(i);
    for (const char* f : {"l_", "ld_", "tension_", "winch_speed_"})
      h += "," + std::string(f) + s;
  }
  return h + "\n";
}

void append_trajectory_row(std::string& csv, const sim::Row& r, int n, int m) {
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
  for (int j = 0; j < n; ++j) {
    v3(r.x_q[static_cast<size_t>(j)]);
    v3(r.v_q[static_cast<size_t>(j)]);
    for (int c = 0; c < 4; ++c) {
      csv += ',';
      put(csv, r.q_q[static_cast<size_t>(j)][c]);
    }
    csv += ',';
    put(csv, r.thrust[j]);
  }
  for (int i = 0; i < m; ++i) {
    for (double v : {r.l[i], r.l_desired[i], r.tension[i], r.winch_speed[i]}) {
      csv += ',';
      put(csv, v);
    }
  }
  csv += '\n';
}

nlohmann::json simulation_summary_json(const study::Study& st, const sim::Options& opt,
                                       const sim::Summary& S) {
  nlohmann::json j;
  j["study"] = st.file;
  j["study_sha256"] = st.sha256;
  j["version"] = VACTS_VERSION;
  j["status"] = S.diverged ? "diverged" : "ok";
  j["integrator"] = opt.integrator == sim::Integrator::rk4 ? "rk4 (classic Runge-Kutta, order 4)"
                                                           : "semi-implicit Euler (order 1)";
  j["step"] = opt.step;
  j["rates"] = {
      {"integrator", 1.0 / opt.step}, {"main", opt.main_rate}, {"attitude", opt.attitude_rate}};
  j["errors_sampled_at"] = opt.main_rate;
  j["payload_error"] = {{"axes", {"x", "y", "z"}},
                        {"mean", arr(S.payload_error_mean)},
                        {"std", arr(S.payload_error_std)},
                        {"rms", arr(S.payload_error_rms)},
                        {"max_abs", arr(S.payload_error_max)}};
  j["length_error"] = {{"mean", arr(S.length_error_mean)},
                       {"std", arr(S.length_error_std)},
                       {"max_abs", arr(S.length_error_max)}};
  j["winch_saturation_time"] = arr(S.winch_saturation_time);
  j["propeller_saturation_time"] = S.propeller_saturation_time;
  j["tension_min"] = arr(S.tension_min);
  j["tension_max"] = arr(S.tension_max);
  j["minimal_tension"] = num(S.tension_min.size() ? S.tension_min.minCoeff() : NAN);
  j["simulated_time"] = S.simulated_time;
  j["steps"] = S.steps;
  j["wall_time"] = S.wall_time;
  j["simulated_seconds_per_wall_second"] =
      num(S.wall_time > 0 ? S.simulated_time / S.wall_time : NAN);
  j["units"] = "SI: m, s, N, rad/s; errors are actual - desired";

  return j;
}

}  // namespace vacts::io
