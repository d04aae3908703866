#pragma once
// The report of `vacts analyze`: one configuration's four-space analysis (P -> H -> T -> W_a ->
// capacity margin, docs/model.md §5) and its manipulability (§6), as one JSON object (the fields
// of docs/model.md §9 and more) or as a readable text. A writer of the io area, so that the CLI
// and the Python module print the same bytes.

#include <nlohmann/json.hpp>
#include <ostream>

#include "vacts/optimize/best_yaw.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::io {

/// The analysis options of the report, from the study (one place, so that `vacts analyze` and the
/// Python module analyse alike): W_a's vertices and every facet listed (docs/wrench.md), the
/// study's `analysis.polygon_rays`, and every single-cable tension interval certified
/// (docs/model.md §11; a few microseconds per cable, nothing for one analysis).
wrench::Options analysis_options(const study::Study& study);

/// `vacts analyze` of a study, whole: the analysis with analysis_options, at the yaws that
/// maximise gamma first when the study says `analysis: {yaw: optimal}` (docs/model.md §12b), and
/// the manipulability of that configuration. The CLI and the Python module both run this.
struct StudyAnalysis {
  explicit StudyAnalysis(const study::Study& study);
  StudyAnalysis(const StudyAnalysis&) = delete;
  StudyAnalysis& operator=(const StudyAnalysis&) = delete;
  const study::Study& study;
  wrench::Workspace workspace;
  model::System analysed;          ///< the study's system, with the best yaws when asked
  optimize::BestYaw best;          ///< the yaw search (analyses 0 when not asked)
  const wrench::Analysis* result;  ///< into `workspace`
  double manipulability;           ///< w_s of `analysed` (NaN where it does not apply)
  /// The JSON report (analysis_json), with `best_yaw` when the study asked for it.
  [[nodiscard]] nlohmann::json json() const;
  /// The readable report (write_analysis_text), after the best yaws' line when asked.
  void write_text(std::ostream& out) const;
};

/// What certification says of cable i's tension interval in `analysis` (of `system`, analysed
/// with wrench::Options::certify): true proven, false not (a tangency or degenerate attitude
/// narrower than the end accuracy), null for a cable that shares its quadrotor (a polygon, not
/// certified) or an analysis that failed (docs/model.md §11). As the reports write it.
nlohmann::json certified_json(const model::System& system, const wrench::Analysis& analysis, int i);

/// The JSON report of `analysis` as an object (the value write_analysis_json prints): for callers
/// that keep it in memory (the Python module).
nlohmann::json analysis_json(const study::Study& study, const wrench::Analysis& analysis,
                             double w_s);

/// Roll, pitch, yaw (deg) of R = RotZ(yaw) RotY(pitch) RotX(roll) (R: body to F_0, docs/model.md
/// §1), as printed in the reports.
model::Vec3 rpy_deg(const model::Mat3& R);

/// Writes the JSON report of `analysis` (of `study.system`, analysed with
/// `wrench::Options::want_vertices` so that W_a's vertices are listed) and the manipulability
/// `w_s` (dimensionless, NaN where it does not apply) to `out`: one object indented by 2, then a
/// newline. Forces in N, moments divided by the study's moment scale L (N), angles in degrees,
/// attitudes as row-major 3x3 rotation matrices F_j -> F_0; infinities as "inf" / "-inf", NaN as
/// null (docs/model.md §9).
void write_analysis_json(std::ostream& out, const study::Study& study,
                         const wrench::Analysis& analysis, double w_s);

/// Writes the readable report of the same quantities to `out` (tables of the quadrotors and the
/// cables, W_a's size, the required wrench, gamma with its limiting facet and vertex).
void write_analysis_text(std::ostream& out, const study::Study& study,
                         const wrench::Analysis& analysis, double w_s);

}  // namespace vacts::io
