// The `analysis:` section of a study file (docs/model.md §10): settings of the wrench analysis
// that belong to the study rather than to one run, validated like every other key.
#include "vacts/study/detail.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"

namespace vacts::study::detail {

void read_analysis(const Reader& a, AnalysisOptions& out) {
  out = AnalysisOptions{};
  if (a.is_null()) return;
  a.expect_map();
  // K rays per tension polygon: the polygon's area error falls as 1/K^2, its cost grows as K
  // (docs/wrench.md); below 8 the polygon is too coarse to mean anything.
  out.polygon_rays =
      static_cast<int>(a.integer("polygon_rays", out.polygon_rays, AnalysisOptions::kMinPolygonRays,
                                 AnalysisOptions::kMaxPolygonRays));
  // The quadrotors' yaws: the System's own, or the best per configuration (docs/model.md §12b).
  out.optimal_yaw = a.choice("yaw", {"fixed", "optimal"}, "fixed") == "optimal";
  // Certified tables (docs/model.md §11) asked by the study itself, so that its results do not
  // depend on remembering a flag.
  out.certify = a.boolean("certify", false);
  // Continuation along the fastest axis (docs/model.md §11b): the study's own, like certify.
  out.continuation = a.boolean("continuation", false);
  a.finish();
}

nlohmann::json analysis_json(const AnalysisOptions& a) {
  nlohmann::json j = {{"polygon_rays", a.polygon_rays}};
  if (a.optimal_yaw) j["yaw"] = "optimal";
  if (a.certify) j["certify"] = true;
  if (a.continuation) j["continuation"] = true;
  return j;
}

}  // namespace vacts::study::detail
