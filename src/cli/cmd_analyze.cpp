// `vacts analyze STUDY [--json]`: the four-space wrench analysis (P -> H -> T -> W_a -> capacity
// margin) of the study's base configuration, without its sweep (model.md sections 4-5 and 9).
// Default: a readable report. --json: one object with the fields of model.md section 9 and more.
// Exit 0 when analysed (feasible or not), 1 when the analysis itself failed, 2 on a bad study.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "commands.hpp"
#include "vacts/dynamics/manipulability.hpp"
#include "vacts/optimize/best_yaw.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::cli {

namespace {

struct AnalyzeArgs {
  std::string study;
  bool json = false;
};

/// Numbers in JSON: shortest round-trip (nlohmann), NaN -> null, infinities -> "inf" / "-inf"
/// (the convention of results.json).
nlohmann::json num(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  return v;
}

nlohmann::json vec(const double* v, int n) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < n; ++i)
    a.push_back(num(v[i]));
  return a;
}

/// Roll, pitch, yaw (deg) of R = RotZ(yaw) RotY(pitch) RotX(roll).
model::Vec3 rpy_deg(const model::Mat3& R) {
  const double k = 180.0 / M_PI;
  return {std::atan2(R(2, 1), R(2, 2)) * k, std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * k,
          std::atan2(R(1, 0), R(0, 0)) * k};
}

std::string fmt(double v, const char* f = "%.6g") {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string fmtv(const double* v, int n, const char* f = "%.6g") {
  std::string s = "[";
  for (int i = 0; i < n; ++i)
    s += (i ? ", " : "") + fmt(v[i], f);
  return s + "]";
}

nlohmann::json to_json(const study::Study& st, const wrench::Analysis& a, double w_s) {
  const model::System& sys = st.system;
  const int d = a.wrench_set.dimension;
  nlohmann::json j;
  j["vacts_version"] = VACTS_VERSION;
  j["study"] = st.file;
  j["name"] = st.name;
  j["sha256"] = st.sha256;
  j["status"] = wrench::to_string(a.status);
  if (a.status == wrench::Status::error) j["error"] = wrench::message(a.error);
  j["capacity_margin"] = num(a.capacity_margin);
  j["manipulability"] = num(w_s);
  j["system"] = {{"kind", sys.has_winch ? "VACTS" : "ACTS"},
                 {"quadrotors", sys.n()},
                 {"cables", sys.m()},
                 {"payload",
                  {{"type", sys.payload.type == model::PayloadType::rigid ? "rigid" : "point"},
                   {"mass", num(sys.payload.mass)}}},
                 {"gravity", num(sys.gravity)}};
  nlohmann::json cables = nlohmann::json::array();
  for (int i = 0; i < sys.m(); ++i) {
    const wrench::CableResult& c = a.cables[static_cast<size_t>(i)];
    cables.push_back({{"quadrotor", sys.cables[static_cast<size_t>(i)].quadrotor},
                      {"tension_min", num(c.tension_min)},
                      {"tension_max", num(c.tension_max)},
                      {"limit", wrench::to_string(c.limit)},
                      {"pieces", c.pieces}});
  }
  j["cables"] = cables;
  nlohmann::json quads = nlohmann::json::array();
  for (int q = 0; q < sys.n(); ++q) {
    const wrench::QuadrotorResult& r = a.quadrotors[static_cast<size_t>(q)];
    nlohmann::json att = nlohmann::json::array();
    for (int row = 0; row < 3; ++row) {
      const model::Vec3 v = r.attitude.row(row).transpose();
      att.push_back(vec(v.data(), 3));
    }
    const model::Vec3 e = rpy_deg(r.attitude);
    nlohmann::json qj = {
        {"cables", r.cables},
        {"thrust_max", num(r.thrust_max)},
        {"propeller_forces_at_tension_max", vec(r.propeller_forces_at_tension_max.data(), 4)},
        {"attitude", att},
        {"roll_pitch_yaw_deg", vec(e.data(), 3)},
        {"thrust_min_per_propeller", num(sys.quadrotors[static_cast<size_t>(q)].body.thrust_min)},
        {"thrust_max_per_propeller", num(sys.quadrotors[static_cast<size_t>(q)].body.thrust_max)}};
    if (r.cables == 2) {
      nlohmann::json poly = nlohmann::json::array();
      for (const model::Vec2& p : r.polygon)
        poly.push_back(vec(p.data(), 2));
      qj["tension_polygon"] = poly;
    }
    quads.push_back(qj);
  }
  j["quadrotors"] = quads;
  nlohmann::json facets = nlohmann::json::array();
  for (const wrench::Facet& f : a.wrench_set.facets)
    facets.push_back({{"normal", vec(f.normal.data(), d)}, {"offset", num(f.offset)}});
  nlohmann::json verts = nlohmann::json::array();
  for (const wrench::Vec6& v : a.wrench_set.vertices)
    verts.push_back(vec(v.data(), d));
  j["wrench_set"] = {{"dimension", d},
                     {"facets", facets},
                     {"vertices", verts},
                     {"candidates", a.wrench_set.candidate_count},
                     {"limiting_facet", a.limiting_facet}};
  nlohmann::json rv = nlohmann::json::array();
  for (const wrench::Vec6& v : a.required_vertices)
    rv.push_back(vec(v.data(), d));
  j["required"] = {{"center", vec(a.required_center.data(), d)},
                   {"vertices", rv},
                   {"limiting_vertex", a.limiting_vertex},
                   {"moment_scale", num(sys.required.moment_scale)}};
  j["conventions"] = {
      {"frames", "F_0 z up, gravity [0,0,-g0]; cable u from payload to quadrotor (model.md 1)"},
      {"wrench",
       d == 3 ? "w = sum t_i v_i (N)" : "w = sum t_i [v_i; (R_p x_Bi) x v_i / L] (N, N m / L)"},
      {"capacity_margin", "min over required vertices and facets of d_j - n_j . w (model.md 5)"},
      {"tension_tolerance_N", 1e-9},
      {"infinity", "\"inf\" / \"-inf\"; NaN is null"}};
  return j;
}

void print_report(const study::Study& st, const wrench::Analysis& a, double w_s) {
  const model::System& sys = st.system;
  const int d = a.wrench_set.dimension;
  std::cout << "study:     " << st.name << " (" << st.file << ")\n"
            << "system:    " << (sys.has_winch ? "VACTS (winches)" : "ACTS (fixed cables)")
            << ", n = " << sys.n() << " quadrotors, m = " << sys.m() << " cables, "
            << (sys.payload.type == model::PayloadType::rigid ? "rigid payload "
                                                              : "point-mass payload ")
            << fmt(sys.payload.mass) << " kg\n";
  std::cout << "status:    " << wrench::to_string(a.status);
  if (a.status == wrench::Status::ok) {
    std::cout << (a.capacity_margin >= 0 ? " (feasible: the required wrench set lies in W_a)"
                                         : " (infeasible: the required wrench set leaves W_a)");
  } else if (a.status == wrench::Status::infeasible) {
    std::cout << " (empty tension space or flat W_a: no capacity margin)";
  } else {
    std::cout << ": " << wrench::message(a.error);
  }
  std::cout << "\n\nquadrotor  cables  thrust_max at t_max (N)  propeller forces at t_max (N)"
               "            roll, pitch, yaw (deg)\n";
  for (int q = 0; q < sys.n(); ++q) {
    const wrench::QuadrotorResult& r = a.quadrotors[static_cast<size_t>(q)];
    const model::Vec3 e = rpy_deg(r.attitude);
    char line[256];
    std::snprintf(line, sizeof line, "%-10d %-7d %-24s %-40s %s\n", q, r.cables,
                  fmt(r.thrust_max).c_str(),
                  fmtv(r.propeller_forces_at_tension_max.data(), 4, "%.4f").c_str(),
                  fmtv(e.data(), 3, "%.2f").c_str());
    std::cout << line;
  }
  std::cout << "  (propeller bounds [" << fmt(sys.quadrotors[0].body.thrust_min) << ", "
            << fmt(sys.quadrotors[0].body.thrust_max) << "] N; thrust_max is fz_hi for the moment "
            << "demand at the tension upper bound)\n";
  std::cout << "\ncable  quadrotor  tension_min (N)  tension_max (N)  limit         pieces\n";
  for (int i = 0; i < sys.m(); ++i) {
    const wrench::CableResult& c = a.cables[static_cast<size_t>(i)];
    char line[256];
    std::snprintf(line, sizeof line, "%-6d %-10d %-16s %-16s %-13s %d\n", i,
                  sys.cables[static_cast<size_t>(i)].quadrotor, fmt(c.tension_min, "%.9g").c_str(),
                  fmt(c.tension_max, "%.9g").c_str(), wrench::to_string(c.limit), c.pieces);
    std::cout << line;
  }
  std::cout << "\nW_a:       dimension " << d << ", " << a.wrench_set.facets.size() << " facets, "
            << a.wrench_set.vertices.size() << " vertices\n";
  std::cout << "required:  w_r = " << fmtv(a.required_center.data(), d) << " ("
            << a.required_vertices.size() << " vertex"
            << (a.required_vertices.size() == 1 ? "" : "es") << " with the disturbance box)\n";
  std::cout << "capacity margin: " << fmt(a.capacity_margin) << (d == 3 ? " N" : " (N, N m / L)");
  if (a.limiting_facet >= 0) {
    const wrench::Facet& f = a.wrench_set.facets[static_cast<size_t>(a.limiting_facet)];
    std::cout << ", limited by facet " << a.limiting_facet
              << " (n = " << fmtv(f.normal.data(), d, "%.4f") << ", offset " << fmt(f.offset)
              << ") at required vertex " << a.limiting_vertex;
  }
  std::cout << "\nmanipulability:  "
            << (std::isnan(w_s) ? std::string("n/a (rigid payload or shared quadrotor)") : fmt(w_s))
            << "\n";
}

int run_analyze(const AnalyzeArgs& args) {
  const study::Study st = study::load(args.study);
  wrench::Options opt;
  opt.want_vertices = true;
  wrench::Workspace ws(st.system, opt);
  // analysis: {yaw: optimal} (docs/model.md §12b): analyse at the yaws that maximise gamma.
  model::System best = st.system;
  optimize::BestYaw by;
  if (st.analysis.optimal_yaw) by = optimize::best_yaw(st.system, best, ws);
  const wrench::Analysis& a = wrench::analyze(best, ws);
  const double w_s = dynamics::manipulability(best, best.has_winch);
  if (args.json) {
    nlohmann::json j = to_json(st, a, w_s);
    if (st.analysis.optimal_yaw) {
      nlohmann::json y = nlohmann::json::array();
      for (double v : by.yaw)
        y.push_back(v * 180.0 / std::numbers::pi);
      j["best_yaw"] = {{"yaw_deg", y},
                       {"capacity_margin_at_study_yaw", num(by.margin_at_start)},
                       {"analyses", by.analyses},
                       {"gap_bound", by.gap_bound}};
    }
    std::cout << j.dump(2) << '\n';
  } else {
    if (st.analysis.optimal_yaw) {
      std::cout << "best yaw (analysis: {yaw: optimal}):";
      for (double v : by.yaw)
        std::cout << ' ' << fmt(v * 180.0 / std::numbers::pi);
      std::cout << " deg; capacity margin at the study's yaws " << fmt(by.margin_at_start) << ", "
                << by.analyses << " analyses\n";
    }
    print_report(st, a, w_s);
  }
  return a.status == wrench::Status::error ? 1 : 0;
}

}  // namespace

void add_analyze(CLI::App& app, Run& run) {
  auto args = std::make_shared<AnalyzeArgs>();
  auto* cmd = app.add_subcommand(
      "analyze", "Four-space wrench analysis (P, H, T, W_a, capacity margin) of a study's system");
  cmd->add_option("STUDY", args->study, "study file (YAML, or JSON)")->required();
  cmd->add_flag("--json", args->json, "print one JSON object (model.md section 9)");
  cmd->callback([&run, args] { run = [args] { return run_analyze(*args); }; });
}

}  // namespace vacts::cli
