// The JSON report of `vacts analyze --json` (moved out of src/cli/cmd_analyze.cpp so that the
// Python module calls the same code).
#include "vacts/io/analysis_report.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace vacts::io {

namespace {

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

}  // namespace

/// Roll, pitch, yaw (deg) of R = RotZ(yaw) RotY(pitch) RotX(roll).
model::Vec3 rpy_deg(const model::Mat3& R) {
  const double k = 180.0 / M_PI;
  return {std::atan2(R(2, 1), R(2, 2)) * k, std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * k,
          std::atan2(R(1, 0), R(0, 0)) * k};
}

nlohmann::json analysis_json(const study::Study& st, const wrench::Analysis& a, double w_s) {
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

}  // namespace vacts::io
