#pragma once
// A sweep into memory (docs/model.md §15): the rows of `vacts sweep`'s results.csv, evaluated by
// the same RowEngine in parallel and appended in row order to one string, with results.json's
// metadata, and no file written. For callers that use the table right away (the Python module's
// vacts.sweep): the CLI's run_sweep streams to disk instead, with checkpoints and resume.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "vacts/study/output.hpp"
#include "vacts/study/study.hpp"
#include "vacts/sweep/sweep.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::sweep {

struct MemorySweepOptions {
  unsigned threads = 0;                     ///< worker threads; 0 = every core
  bool force = false;                       ///< allow more rows than `row_limit`
  std::uint64_t row_limit = 1000000000;     ///< study::check_row_limit's limit without force
  std::uint64_t chunk_rows = 0;             ///< rows per chunk; 0 = automatic (64 to 4096)
  const std::atomic<bool>* stop = nullptr;  ///< set to stop after the current batch of chunks
  wrench::Options analysis;                 ///< analysis settings (tolerances, scan points)
  /// What the table keeps (docs/model.md §14: columns, filter, top-N, digits), overriding the
  /// study's `output:` section; null: the study's own. In memory the text is never compressed.
  std::shared_ptr<const study::OutputSpec> output;
  /// Called in the calling thread after each batch of chunks (a few per worker) with the rows
  /// done so far and the total: the place to draw progress or to check for an interrupt (the
  /// Python module's Ctrl-C). Returning false stops the sweep as `stop` does.
  std::function<bool(std::uint64_t done, std::uint64_t total)> progress;
};

// NOLINTNEXTLINE(bugprone-exception-escape): only through nlohmann::json's destructor (no throw)
struct MemorySweep {
  SweepReport report;       ///< outcome, counts, best row, times (rank 0 of 1 process, one shard)
  std::string csv;          ///< results.csv's bytes: the header and the rows done that the
                            ///< output options keep (all by default), in row order
  nlohmann::json metadata;  ///< results.json of this table (results_json)
};

/// Runs every row of `study` (study::check_row_limit first; throws study::Error, also for a bad
/// output option). The rows are the bytes run_sweep would write for the same study, analysis and
/// output options (never compressed), whatever the thread count. When stopped, `csv` holds what
/// the options keep of the rows [0, report.rows_done) and the outcome is interrupted.
MemorySweep run_sweep_in_memory(const Study& study, const MemorySweepOptions& options);

}  // namespace vacts::sweep
