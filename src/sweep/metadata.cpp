// A sweep's metadata (docs/sweep.md): columns, conventions, results.json.
#include "vacts/sweep/metadata.hpp"

#include <cmath>
#include <string>

#include "vacts/model/system.hpp"
#include "vacts/sweep/row_engine.hpp"

namespace vacts::sweep {

// ---------------------------------------------------------------------------------------------
// Columns, conventions, metadata

wrench::Options sweep_analysis(const Study& study, const wrench::Options& given) {
  wrench::Options o = given;
  o.polygon_rays = study.analysis.polygon_rays;
  o.certify = given.certify || study.analysis.certify;
  o.continuation = given.continuation || study.analysis.continuation;
  return o;
}

io::Columns columns_of(const Study& study, const wrench::Options& analysis) {
  return {study.axis_columns(), study.system.m(), study.system.n(),
          study.analysis.optimal_yaw ? study.system.n() : 0, analysis.certify};
}

nlohmann::json conventions(const Study& study, const wrench::Options& analysis) {
  const model::System& s = study.system;
  std::string exit = "none (ACTS: no winch)";
  if (s.has_winch && !s.quadrotors.empty()) {
    bool tangent = false, fixed = false;
    for (const auto& q : s.quadrotors)
      (q.winch.exit == model::ExitModel::tangent ? tangent : fixed) = true;
    exit = tangent && fixed ? "mixed (per quadrotor)" : (tangent ? "tangent" : "fixed");
  }
  nlohmann::json c = {
      {"model_md",
       "docs/model.md §1 (frames: z up, gravity -g0 e3, cable unit u_i), §2 (propeller space P), "
       "§3 (winch, exit model), §4 (quasi-static equilibrium), §5 (four spaces, capacity margin), "
       "§6 (manipulability), §9 (result tables)"},
      {"gravity_m_s2", s.gravity},
      {"angles", "degrees in study files and in the axis columns; radians inside"},
      {"winch_exit_model", exit},
      {"tension_tolerance_N", analysis.tension_tolerance},
      {"scan_points", analysis.scan_points},
      {"certified_tension_intervals", analysis.certify},
      {"polygon_rays", analysis.polygon_rays},
      {"capacity_margin",
       "gamma = min_k min_j (d_j - n_j . w_r,k) over the facets of W_a and the required vertices; "
       "-inf with status infeasible for an empty tension space or a flat W_a"},
      {"manipulability", s.has_winch ? "VACTS: J = A^-1 [I, -U] (eq:manipulability, eq:normJ)"
                                     : "ACTS: J = A^-1 (eq:manipulability, eq:normJ)"},
      {"best_row", "largest capacity_margin among ok rows; ties go to the lowest index"},
      {"numbers",
       "shortest round-trip decimal (std::to_chars); -inf as -inf; NaN as an empty field"},
  };
  // The rays of the polygons of quadrotors with two cables (docs/model.md §11 "Polygons"): said
  // where there are any (other sweeps' metadata stays as it was).
  if (model::polygon_quadrotors(s) > 0) c["certified_tension_polygons"] = analysis.certify;
  // Only when on, so that the metadata of every other sweep stays as it was.
  if (analysis.continuation) {
    c["continuation"] =
        "along the fastest axis: each tension boundary refined from the extrapolation of the "
        "previous rows', in pairs of rows (the second two rows on), restarted every " +
        std::to_string(kContinuationBlock) +
        " rows and at each run of the axis (docs/model.md §11b); the ends differ from a sweep "
        "without it within tension_tolerance_N";
  }
  return c;
}

io::OutputPlan output_plan(const Study& study, const wrench::Options& analysis,
                           const study::OutputSpec* given) {
  const study::OutputSpec no_options;
  const study::OutputSpec& spec =
      given != nullptr ? *given : (study.output ? *study.output : no_options);
  return io::compile_output(io::csv_header(columns_of(study, analysis)), spec);
}

void add_output_metadata(const io::OutputPlan& plan, std::uint64_t rows_computed,
                         std::uint64_t rows_written, nlohmann::json& meta) {
  if (!plan.identity()) {
    nlohmann::json out = io::output_json(plan);
    out["rows_computed"] = rows_computed;
    out["rows_written"] = plan.selects() ? rows_written : rows_computed;
    meta["output"] = std::move(out);
  }
  if (plan.digits > 0) {  // --digits: the number format of the computed quantities (§9)
    meta["conventions"]["numbers"] =
        "index and axis columns: shortest round-trip decimal (std::to_chars); the computed "
        "quantities (capacity_margin, tension_min/max_<i>, thrust_max_<j>, manipulability, "
        "yaw_<j>" +
        std::string(plan.top_n > 0 ? "; not the top column " + plan.top_by + ", exact" : "") +
        "): " + std::to_string(plan.digits) +
        " significant digits, correctly rounded from the double (half to even), trailing zeros "
        "dropped, %f or %e as the shorter, an integer as N.0; -inf as -inf; NaN as an empty field";
  }
}

nlohmann::json results_json(const Study& study, const SweepReport& r) {
  const wrench::Options& analysis = r.analysis;
  const io::Columns cols = columns_of(study, analysis);
  nlohmann::json best = nullptr;
  if (r.best.found) {
    std::vector<double> v;
    study.row_values(r.best.index, v);
    nlohmann::json axes = nlohmann::json::object();
    for (std::size_t k = 0; k < cols.axes.size() && k < v.size(); ++k)
      axes[cols.axes[k]] = io::json_number(v[k]);
    best = {{"index", r.best.index},
            {"capacity_margin", io::json_number(r.best.capacity_margin)},
            {"axes", axes}};
  }
  nlohmann::json columns = nlohmann::json::array();
  {
    const std::string h = io::csv_header(cols);
    std::string_view rest(h.data(), h.size() - 1);
    // Header names hold no commas except quoted axis paths (not produced by the study grammar).
    std::size_t p = 0;
    while (p <= rest.size()) {
      const std::size_t q = std::min(rest.find(',', p), rest.size());
      columns.push_back(std::string(rest.substr(p, q - p)));
      p = q + 1;
    }
  }
  nlohmann::json out = {{"vacts_results", 1},
                        {"program", {{"name", "vacts"}, {"version", VACTS_VERSION}}},
                        {"study",
                         {{"file", study.file},
                          {"name", study.name},
                          {"sha256", study.sha256},
                          {"rows", r.study_rows}}},
                        {"resolved", study.resolved},
                        {"conventions", conventions(study, analysis)},
                        {"columns", columns},
                        {"shard",
                         {{"index", r.shard.index},
                          {"count", r.shard.count},
                          {"row_begin", r.shard.row_begin},
                          {"row_end", r.shard.row_end}}},
                        {"rows",
                         {{"total", r.counts.total()},
                          {"ok", r.counts.ok},
                          {"infeasible", r.counts.infeasible},
                          {"error", r.counts.error},
                          {"uncertified", r.counts.uncertified}}},
                        {"best", best},
                        {"wall_time_s", r.wall_time_s},
                        {"threads", r.threads},
                        {"ranks", r.ranks},
                        {"resumed", r.resumed_from > 0}};
  // Certified sweeps only (docs/model.md §11): the rows certification corrected. Absent
  // otherwise, so that the metadata of every other sweep stays as it was.
  if (analysis.certify) out["rows"]["corrected"] = r.counts.corrected;
  return out;
}

}  // namespace vacts::sweep
