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

/// Evaluates and formats rows: one per thread, holding its own copy of the base System and its
/// own wrench::Workspace, both made once (no allocation per row once the buffer has grown).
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
