#pragma once
// A sweep's metadata (model.md section 9; docs/sweep.md): its columns, the conventions its
// numbers depend on, and results.json.
#include <nlohmann/json.hpp>

#include "vacts/io/output_plan.hpp"
#include "vacts/io/results.hpp"
#include "vacts/study/study.hpp"
#include "vacts/sweep/run.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::sweep {

/// The analysis settings a sweep of `study` runs with: `given` (the command line's) with the
/// study's `analysis:` section applied: its polygon_rays, and certification when either asks
/// (docs/model.md §11). Every entry point (run_sweep, run_sweep_in_memory, the CLI's checks of
/// the header) goes through it, so that the columns, the rows and the checkpoint agree.
wrench::Options sweep_analysis(const Study& study, const wrench::Options& given);

/// The columns of a study's table swept with `analysis` (its certify setting adds certified_<i>,
/// docs/model.md §11).
io::Columns columns_of(const Study& study, const wrench::Options& analysis);

/// The conventions of model.md and docs/model.md that a study's results depend on.
nlohmann::json conventions(const Study& study, const wrench::Options& analysis);

/// What the sweep of `study` writes (docs/model.md §14): `given` (options over the study's
/// section, e.g. SweepOptions::output), else the study's `output:` section, resolved against the
/// table's columns under `analysis`. Throws study::Error for an unknown column or a bad filter.
io::OutputPlan output_plan(const Study& study, const wrench::Options& analysis,
                           const study::OutputSpec* given);

/// What an output plan kept (docs/model.md §14), added to results.json's `meta` when the plan is
/// not the identity (so that default results.json files stay as they were): "output" with the
/// rows computed and written (`rows_written` counts only where the plan selects rows), and with
/// digits the number format in "conventions".
void add_output_metadata(const io::OutputPlan& plan, std::uint64_t rows_computed,
                         std::uint64_t rows_written, nlohmann::json& meta);

/// results.json of a (complete or partial) sweep, with the analysis settings it ran with
/// (report.analysis).
nlohmann::json results_json(const Study& study, const SweepReport& report);

}  // namespace vacts::sweep
