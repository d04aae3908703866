#pragma once
// The row engine of a sweep (docs/sweep.md): a copy of the base System with the axis values set,
// the four-space analysis (wrench::analyze) and the manipulability, formatted as a CSV line.
#include <cstdint>
#include <memory>

#include "vacts/io/results.hpp"
#include "vacts/io/text.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::sweep {

using study::Study;

/// Continuation blocks (docs/model.md §11b): the state that wrench::Options::continuation carries
/// from row to row is reset every kContinuationBlock rows of the table (and wherever the fastest
/// axis starts again), so a row's result depends on at most this many rows before it, and a work
/// unit that starts inside a block re-evaluates at most this many - 1 rows.
inline constexpr std::uint64_t kContinuationBlock = 64;

/// Rows per work unit: `requested` (`--chunk-rows`, 0: automatic) or, automatically, for `rows`
/// rows on `workers` threads in all, a few thousand to amortise the pipeline's hand-offs while
/// small sweeps still get >= 8 chunks per worker so that every thread has work (a multiple of
/// kContinuationBlock in [64, 4096]). With `continuation` a requested size is rounded up to
/// whole kContinuationBlock blocks, so that chunks on the table's grid of blocks start blocks (a
/// chunk of 50 rows would otherwise re-evaluate up to 63 rows before each). The table does not
/// depend on it.
inline std::uint64_t chunk_rows(std::uint64_t requested, std::uint64_t rows, unsigned workers,
                                bool continuation) {
  const auto blocks = [](std::uint64_t n) {
    return (n + kContinuationBlock - 1) / kContinuationBlock * kContinuationBlock;
  };
  if (requested > 0) return continuation ? blocks(requested) : requested;
  const std::uint64_t rounded = blocks(rows / (8ull * (workers > 0 ? workers : 1u)) + 1);
  return rounded < 64 ? 64 : (rounded > 4096 ? 4096 : rounded);
}

/// Evaluates and formats rows: one per thread, holding its own copy of the base System and its
/// own wrench::Workspace, both made once (no allocation per row once the buffer has grown). With
/// wrench::Options::continuation, rows may come in any order: each is evaluated after the rows
/// of its continuation block before it (again if the engine did not just evaluate them), in the
/// block's pairs of rows where rows go two at a time (docs/model.md §11b).
class RowEngine {
 public:
  /// `digits`: significant digits of the computed quantities (io::append_row), 0: shortest.
  RowEngine(const Study& study, const wrench::Options& analysis, int digits = 0);
  ~RowEngine();
  RowEngine(const RowEngine&) = delete;
  RowEngine& operator=(const RowEngine&) = delete;

  /// Evaluates row `index` and appends its CSV line to `out`; returns its status.
  io::RowStatus row(std::uint64_t index, io::TextBuffer& out);
  /// Evaluates without formatting (benchmarks: the compute-only rate); returns the status and
  /// the capacity margin in `margin`.
  io::RowStatus evaluate(std::uint64_t index, double& margin);
  /// Rows [begin, end) appended to `out`, with their statuses and best row accumulated.
  void rows(std::uint64_t begin, std::uint64_t end, io::TextBuffer& out, io::StatusCounts& counts,
            io::BestRow& best);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vacts::sweep
