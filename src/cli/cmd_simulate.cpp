// `vacts simulate STUDY --out DIR`: closed-loop simulation of the study's base configuration
// (its sweep, if any, is ignored) with the `simulate:` section (docs/simulation.md). Writes
// DIR/trajectory.csv and DIR/summary.json atomically (temporary file + rename).
// Exit 0 when the run completed, 1 when it diverged, 2 on bad input.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "vacts/sim/simulation.hpp"
#include "vacts/study/study.hpp"
#include "vacts/io/files.hpp"

namespace vacts::cli {
namespace {

struct SimulateArgs {
  std::string study;
  std::string out;
  bool quiet = false;
};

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

std::string header(int n, int m) {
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

int run_simulate(const SimulateArgs& a) {
  const study::Study st = study::load(a.study);
  const sim::Options opt = sim::parse_options(st);
  std::unique_ptr<sim::Simulation> simulation;
  try {
    simulation = std::make_unique<sim::Simulation>(st.system, opt);
  } catch (const std::invalid_argument& e) {
    throw study::Error(study::Location{st.file, 0, 0}, "simulate", e.what());
  }
  const int n = st.system.n(), m = st.system.m();
  std::string csv = header(n, m);
  csv.reserve(1 << 20);
  const sim::Summary S = simulation->run([&](const sim::Row& r) {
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
  });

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

  const std::filesystem::path dir(a.out);
  std::filesystem::create_directories(dir);
  io::write_file_atomic(dir / "trajectory.csv", csv);
  io::write_file_atomic(dir / "summary.json", j.dump(2) + "\n");
  if (!a.quiet) {
    std::cout << "simulated " << S.simulated_time << " s in " << S.wall_time << " s wall ("
              << (S.wall_time > 0 ? S.simulated_time / S.wall_time : 0.0) << " x real time)"
              << (S.diverged ? ", DIVERGED" : "") << "\n";
    std::cout << "payload error mean [cm]: " << 100 * S.payload_error_mean.transpose()
              << "   std [cm]: " << 100 * S.payload_error_std.transpose() << "\n";
    std::cout << "length error mean [cm]: " << 100 * S.length_error_mean.transpose()
              << "   std [cm]: " << 100 * S.length_error_std.transpose() << "\n";
    std::cout << "wrote " << (dir / "trajectory.csv").string() << " and "
              << (dir / "summary.json").string() << "\n";
  }
  return S.diverged ? 1 : 0;
}

}  // namespace

void add_simulate(CLI::App& app, Run& run) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand(
      "simulate", "Closed-loop simulation of a study's configuration (its `simulate:` section)");
  cmd->add_option("study", args->study, "Study file (YAML or JSON)")->required();
  cmd->add_option("--out,-o", args->out, "Output folder for trajectory.csv and summary.json")
      ->required();
  cmd->add_flag("--quiet,-q", args->quiet, "Print nothing on success");
  cmd->callback([&run, args] { run = [args] { return run_simulate(*args); }; });
}

}  // namespace vacts::cli
