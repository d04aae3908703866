// The report of `vacts analyze` (docs/model.md §9): see vacts/io/analysis_report.hpp.
#include "vacts/io/analysis_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "vacts/dynamics/manipulability.hpp"
#include "vacts/io/results.hpp"
#include "vacts/io/text.hpp"
#include "vacts/model/system.hpp"

namespace vacts::io {

model::Vec3 rpy_deg(const model::Mat3& R) {
  const double k = 180.0 / M_PI;
  return {std::atan2(R(2, 1), R(2, 2)) * k, std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * k,
          std::atan2(R(1, 0), R(0, 0)) * k};
}

namespace {

/// A vector of doubles in JSON, each by the results.json number convention (json_number).
nlohmann::json vec(const double* v, int n) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < n; ++i)
    a.push_back(json_number(v[i]));
  return a;
}

std::string fmt_num(double v, const char* f = "%.6g") {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// What certification says of cable i's tension interval, or of the polygon of its quadrotor
/// when that holds two cables (docs/model.md §11): proven, not proven, or nothing (an error).
enum class Certification { proven, unproven, none };
Certification certification_of(const model::System& sys, const wrench::Analysis& a, int i) {
  if (a.status == wrench::Status::error) return Certification::none;
  const int q = sys.cables[static_cast<size_t>(i)].quadrotor;
  const int c = a.quadrotors[static_cast<size_t>(q)].cables;
  if (c != 1 && c != 2) return Certification::none;
  return a.cables[static_cast<size_t>(i)].certified ? Certification::proven
                                                    : Certification::unproven;
}

/// The JSON of a Certification: true, false, or null.
nlohmann::json to_json(Certification c) {
  return c == Certification::none ? nlohmann::json(nullptr)
                                  : nlohmann::json(c == Certification::proven);
}

std::string fmt_vec(const double* v, int n, const char* f = "%.6g") {
  std::string s = "[";
  for (int i = 0; i < n; ++i) {
    if (i > 0) s += ", ";
    s += fmt_num(v[i], f);  // appended (GCC 12 warns wrongly on "..." + string, inlined with LTO)
  }
  return s + "]";
}

}  // namespace

nlohmann::json certified_json(const model::System& sys, const wrench::Analysis& a, int i) {
  return to_json(certification_of(sys, a, i));
}

wrench::Options analysis_options(const study::Study& st) {
  wrench::Options opt;
  opt.want_vertices = true;
  opt.list_facets = true;
  opt.polygon_rays = st.analysis.polygon_rays;
  opt.certify = true;
  return opt;
}

StudyAnalysis::StudyAnalysis(const study::Study& st)
    : study(st), workspace(st.system, analysis_options(st)), analysed(st.system) {
  if (st.analysis.optimal_yaw) best = optimize::best_yaw(st.system, analysed, workspace);
  result = &wrench::analyze(analysed, workspace);
  manipulability = dynamics::manipulability(analysed, analysed.has_winch);
}

nlohmann::json StudyAnalysis::json() const {
  nlohmann::json j = analysis_json(study, *result, manipulability);
  if (study.analysis.optimal_yaw) {
    nlohmann::json y = nlohmann::json::array();
    for (double v : best.yaw)
      y.push_back(v * 180.0 / std::numbers::pi);
    j["best_yaw"] = {{"yaw_deg", y},
                     {"capacity_margin_at_study_yaw", json_number(best.margin_at_start)},
                     {"analyses", best.analyses},
                     {"gap_bound", best.gap_bound}};
  }
  return j;
}

void StudyAnalysis::write_text(std::ostream& out) const {
  if (study.analysis.optimal_yaw) {
    out << "best yaw (analysis: {yaw: optimal}):";
    for (double v : best.yaw)
      out << ' ' << shortest_text(v * 180.0 / std::numbers::pi);
    out << " deg; capacity margin at the study's yaws " << shortest_text(best.margin_at_start)
        << ", " << best.analyses << " analyses\n";
  }
  write_analysis_text(out, study, *result, manipulability);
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
  j["capacity_margin"] = json_number(a.capacity_margin);
  j["manipulability"] = json_number(w_s);
  j["system"] = {{"kind", sys.has_winch ? "VACTS" : "ACTS"},
                 {"quadrotors", sys.n()},
                 {"cables", sys.m()},
                 {"payload",
                  {{"type", sys.payload.type == model::PayloadType::rigid ? "rigid" : "point"},
                   {"mass", json_number(sys.payload.mass)}}},
                 {"gravity", json_number(sys.gravity)}};
  nlohmann::json cables = nlohmann::json::array();
  int uncertified = 0;
  for (int i = 0; i < sys.m(); ++i) {
    const wrench::CableResult& c = a.cables[static_cast<size_t>(i)];
    nlohmann::json cj = {{"quadrotor", sys.cables[static_cast<size_t>(i)].quadrotor},
                         {"tension_min", json_number(c.tension_min)},
                         {"tension_max", json_number(c.tension_max)},
                         {"limit", wrench::to_string(c.limit)},
                         {"pieces", c.pieces}};
    // docs/model.md §11: true proven, false not (a tangency or degenerate attitude narrower than
    // the end accuracy, or a polygon's ray undecided), null in an error.
    const Certification cert = certification_of(sys, a, i);
    cj["certified"] = to_json(cert);
    // Only where it happened (every other report stays as it was): certification replaced what
    // the uncertified search found (§11).
    if (c.corrected && a.status != wrench::Status::error) cj["corrected"] = true;
    if (cert == Certification::unproven) ++uncertified;
    cables.push_back(cj);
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
        {"thrust_max", json_number(r.thrust_max)},
        {"propeller_forces_at_tension_max", vec(r.propeller_forces_at_tension_max.data(), 4)},
        {"attitude", att},
        {"roll_pitch_yaw_deg", vec(e.data(), 3)},
        {"thrust_min_per_propeller",
         json_number(sys.quadrotors[static_cast<size_t>(q)].body.thrust_min)},
        {"thrust_max_per_propeller",
         json_number(sys.quadrotors[static_cast<size_t>(q)].body.thrust_max)}};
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
    facets.push_back({{"normal", vec(f.normal.data(), d)}, {"offset", json_number(f.offset)}});
  nlohmann::json verts = nlohmann::json::array();
  for (const wrench::Vec6& v : a.wrench_set.vertices)
    verts.push_back(vec(v.data(), d));
  j["wrench_set"] = {{"dimension", d},
                     {"facets", facets},
                     {"vertices", verts},
                     {"candidates", a.wrench_set.candidate_count},
                     {"limiting_facet", a.limiting_facet}};
  // A 6-D coupled sum too large for CGAL's hull: the facets alone (docs/wrench.md).
  if (a.wrench_set.vertices_omitted) j["wrench_set"]["vertices_omitted"] = true;
  nlohmann::json rv = nlohmann::json::array();
  for (const wrench::Vec6& v : a.required_vertices)
    rv.push_back(vec(v.data(), d));
  j["required"] = {{"center", vec(a.required_center.data(), d)},
                   {"vertices", rv},
                   {"limiting_vertex", a.limiting_vertex},
                   {"moment_scale", json_number(sys.required.moment_scale)}};
  j["conventions"] = {
      {"frames",
       "F_0 z up, gravity [0,0,-g0]; cable u from payload to quadrotor (docs/model.md §1)"},
      {"wrench",
       d == 3 ? "w = sum t_i v_i (N)" : "w = sum t_i [v_i; (R_p x_Bi) x v_i / L] (N, N m / L)"},
      {"capacity_margin",
       "min over required vertices and facets of d_j - n_j . w (docs/model.md §5)"},
      {"tension_tolerance_N", 1e-9},
      {"certified_tension_intervals", true},
      {"uncertified_cables", uncertified},
      {"infinity", "\"inf\" / \"-inf\"; NaN is null"}};
  if (st.resolved.contains("analysis")) j["conventions"]["polygon_rays"] = st.analysis.polygon_rays;
  // The polygons' rays (§11 "Polygons"), where there are any.
  if (model::polygon_quadrotors(sys) > 0) j["conventions"]["certified_tension_polygons"] = true;
  return j;
}

namespace {

void print_report(std::ostream& out, const study::Study& st, const wrench::Analysis& a,
                  double w_s) {
  const model::System& sys = st.system;
  const int d = a.wrench_set.dimension;
  out << "study:     " << st.name << " (" << st.file << ")\n"
      << "system:    " << (sys.has_winch ? "VACTS (winches)" : "ACTS (fixed cables)")
      << ", n = " << sys.n() << " quadrotors, m = " << sys.m() << " cables, "
      << (sys.payload.type == model::PayloadType::rigid ? "rigid payload " : "point-mass payload ")
      << fmt_num(sys.payload.mass) << " kg\n";
  out << "status:    " << wrench::to_string(a.status);
  if (a.status == wrench::Status::ok) {
    out << (a.capacity_margin >= 0 ? " (feasible: the required wrench set lies in W_a)"
                                   : " (infeasible: the required wrench set leaves W_a)");
  } else if (a.status == wrench::Status::infeasible) {
    out << " (empty tension space or flat W_a: no capacity margin)";
  } else {
    out << ": " << wrench::message(a.error);
  }
  out << "\n\nquadrotor  cables  thrust_max at t_max (N)  propeller forces at t_max (N)"
         "            roll, pitch, yaw (deg)\n";
  for (int q = 0; q < sys.n(); ++q) {
    const wrench::QuadrotorResult& r = a.quadrotors[static_cast<size_t>(q)];
    const model::Vec3 e = rpy_deg(r.attitude);
    char line[256];
    std::snprintf(line, sizeof line, "%-10d %-7d %-24s %-40s %s\n", q, r.cables,
                  fmt_num(r.thrust_max).c_str(),
                  fmt_vec(r.propeller_forces_at_tension_max.data(), 4, "%.4f").c_str(),
                  fmt_vec(e.data(), 3, "%.2f").c_str());
    out << line;
  }
  out << "  (propeller bounds [" << fmt_num(sys.quadrotors[0].body.thrust_min) << ", "
      << fmt_num(sys.quadrotors[0].body.thrust_max) << "] N; thrust_max is fz_hi for the moment "
      << "demand at the tension upper bound)\n";
  out << "\ncable  quadrotor  tension_min (N)  tension_max (N)  limit         pieces  certified\n";
  // Counts of proven and unproven cables, of intervals [0] and of polygons [1].
  int uncertified[2] = {0, 0}, certified[2] = {0, 0}, corrected = 0;
  for (int i = 0; i < sys.m(); ++i) {
    const wrench::CableResult& c = a.cables[static_cast<size_t>(i)];
    const Certification cert = certification_of(sys, a, i);
    const int kind =
        a.quadrotors[static_cast<size_t>(sys.cables[static_cast<size_t>(i)].quadrotor)].cables == 2
            ? 1
            : 0;
    if (cert == Certification::unproven) ++uncertified[kind];
    if (cert == Certification::proven) ++certified[kind];
    corrected += c.corrected ? 1 : 0;
    char line[256];
    std::snprintf(line, sizeof line, "%-6d %-10d %-16s %-16s %-13s %-7d %s\n", i,
                  sys.cables[static_cast<size_t>(i)].quadrotor,
                  fmt_num(c.tension_min, "%.9g").c_str(), fmt_num(c.tension_max, "%.9g").c_str(),
                  wrench::to_string(c.limit), c.pieces,
                  cert == Certification::proven     ? "yes"
                  : cert == Certification::unproven ? "NO"
                                                    : "-");
    out << line;
  }
  if (uncertified[0] > 0) {
    out << "  (" << uncertified[0] << " tension interval" << (uncertified[0] == 1 ? "" : "s")
        << " NOT certified: a tangency or a degenerate attitude narrower than the end accuracy;"
        << " the values are the scan's, unproven; docs/model.md §11)\n";
  }
  if (uncertified[1] > 0) {
    out << "  (" << uncertified[1] << " cable" << (uncertified[1] == 1 ? "" : "s")
        << " of a tension polygon NOT certified: a ray's end not proven its first exit; the"
        << " values are the ray search's, unproven; docs/model.md §11)\n";
  }
  if (certified[0] > 0) {
    out << "  (certified: interval enclosures prove that no feasible piece was missed and that"
        << " the ends are within the tolerance; docs/model.md §11)\n";
  }
  if (certified[1] > 0) {
    out << "  (certified, for a cable that shares its quadrotor: interval enclosures prove that"
        << " each ray of its tension polygon ends at its first exit, within the end accuracy,"
        << " feasible from the interior point on; not the limit; docs/model.md §11)\n";
  }
  if (corrected > 0 && a.status != wrench::Status::error) {
    out << "  (corrected: for " << corrected << " cable" << (corrected == 1 ? "" : "s")
        << " certification found what the sampled search missed, a piece, an exit or a whole"
        << " tension polygon, and these are its values; docs/model.md §11)\n";
  }
  out << "\nW_a:       dimension " << d << ", " << a.wrench_set.facets.size() << " facets, "
      << a.wrench_set.vertices.size() << " vertices\n";
  out << "required:  w_r = " << fmt_vec(a.required_center.data(), d) << " ("
      << a.required_vertices.size() << " vertex" << (a.required_vertices.size() == 1 ? "" : "es")
      << " with the disturbance box)\n";
  out << "capacity margin: " << fmt_num(a.capacity_margin) << (d == 3 ? " N" : " (N, N m / L)");
  if (a.limiting_facet >= 0) {
    const wrench::Facet& f = a.wrench_set.facets[static_cast<size_t>(a.limiting_facet)];
    out << ", limited by facet " << a.limiting_facet
        << " (n = " << fmt_vec(f.normal.data(), d, "%.4f") << ", offset " << fmt_num(f.offset)
        << ") at required vertex " << a.limiting_vertex;
  }
  out << "\nmanipulability:  "
      << (std::isnan(w_s) ? std::string("n/a (rigid payload or shared quadrotor)") : fmt_num(w_s))
      << "\n";
}

}  // namespace

void write_analysis_json(std::ostream& out, const study::Study& study,
                         const wrench::Analysis& analysis, double w_s) {
  out << analysis_json(study, analysis, w_s).dump(2) << '\n';
}

void write_analysis_text(std::ostream& out, const study::Study& study,
                         const wrench::Analysis& analysis, double w_s) {
  print_report(out, study, analysis, w_s);
}

}  // namespace vacts::io
