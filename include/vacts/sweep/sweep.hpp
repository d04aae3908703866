#pragma once
// The batch engine behind `vacts sweep` (docs/model.md §8-§9; docs/sweep.md): evaluates every
// row of a study's Cartesian product -- a copy of the base System with the axis values set, the
// four-space analysis (wrench::analyze) and the manipulability -- in parallel chunks, and streams
// the rows in order into DIR/results.csv(.partial) with periodic checkpoints, so that a killed
// sweep can be resumed and every run gives the same bytes whatever the thread count, the shard
// grouping or the number of MPI ranks.

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "vacts/study/study.hpp"
#include "vacts/io/results.hpp"
#include "vacts/io/text.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::study {

/// A refusal before or during a sweep. `bad_input`: the command line, the output folder or a
/// resume that does not match (CLI exit status 2). `io`: writing failed mid-run, e.g. a full disk
/// (status 1; the partial table and its checkpoint are kept for --resume).
class SweepError : public std::runtime_error {
 public:
  enum class Kind { bad_input, io };
  SweepError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  [[nodiscard]] Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// `--shard i/N`: slice i (0-based) of N.
struct Shard {
  std::uint64_t index = 0;
  std::uint64_t count = 1;
};

/// Parses "i/N" with 0 <= i < N; throws SweepError(bad_input) naming what was expected.
Shard parse_shard(std::string_view text);

/// The contiguous block of rows of slice `s` among `rows`: [floor(i R / N), floor((i+1) R / N)),
/// so the N slices cover every row exactly once and differ in size by at most one.
io::ShardInfo shard_rows(std::uint64_t rows, Shard s);

struct SweepOptions {
  std::filesystem::path out_dir;            ///< where results.csv / results.json go
  unsigned threads = 0;                     ///< worker threads; 0 = every core
  Shard shard;                              ///< which slice of the rows
  bool resume = false;                      ///< continue the partial table in out_dir
  bool force = false;                       ///< allow more rows than the study's row limit
  std::uint64_t row_limit = 1000000000;     ///< study::check_row_limit's limit without force
  std::FILE* progress = nullptr;            ///< draw progress there (stderr when it is a terminal)
  std::uint64_t chunk_rows = 0;             ///< rows per chunk; 0 = automatic (at most 4096)
  double checkpoint_interval_s = 2.0;       ///< seconds between fsync + checkpoint
  const std::atomic<bool>* stop = nullptr;  ///< set (by SIGINT/SIGTERM) to stop cleanly
  bool use_mpi = false;  ///< share rows between the ranks of MPI_COMM_WORLD (VACTS_HAVE_MPI only;
                         ///< the caller initialised MPI with at least MPI_THREAD_SERIALIZED)
  wrench::Options analysis;  ///< analysis settings (tolerances, scan points)
  /// Fault-injection hook for the kill/interrupt tests (docs/reliability.md): every worker sleeps
  /// this long (s, finite, in [0, 10]) after each chunk, so that a test's signal lands mid-run on
  /// any machine however fast. Does not change the table. The program sets it from the
  /// environment variable VACTS_TEST_CHUNK_DELAY_MS; 0 for every real run.
  double chunk_delay_s = 0.0;
};

enum class SweepOutcome { complete, interrupted };

struct SweepReport {
  SweepOutcome outcome = SweepOutcome::complete;
  io::StatusCounts counts;      ///< rows of this table by status (all runs, after resume)
  io::BestRow best;             ///< max capacity margin among ok rows
  io::ShardInfo shard;          ///< rows of this table
  std::uint64_t study_rows = 0;    ///< rows of the whole study
  std::uint64_t rows_done = 0;     ///< rows of this table written (== shard size when complete)
  std::uint64_t resumed_from = 0;  ///< rows already there when this run started (resume)
  double wall_time_s = 0.0;        ///< this run plus earlier runs of a resumed table
  double run_time_s = 0.0;         ///< this run only
  unsigned threads = 0;            ///< worker threads per process
  int ranks = 1;                   ///< MPI ranks (1 without MPI)
  int rank = 0;                    ///< this process's rank: only rank 0 writes files
};

/// Runs (or resumes) a sweep: validates everything first (row limit, shard, output folder,
/// checkpoint), then streams rows. Returns when complete or when `stop` was set (outcome
/// interrupted: the partial table and its checkpoint are flushed). Throws SweepError or
/// study::Error (row limit).
SweepReport run_sweep(const Study& study, const SweepOptions& options);

/// The columns of a study's table.
io::Columns columns_of(const Study& study);

/// The conventions of docs/model.md that a study's results depend on.
nlohmann::json conventions(const Study& study, const wrench::Options& analysis);

/// results.json of a (complete or partial) sweep.
nlohmann::json results_json(const Study& study, const SweepReport& report,
                            const wrench::Options& analysis);

/// Evaluates and formats rows: one per thread, holding its own copy of the base System and its
/// own wrench::Workspace, both made once (no allocation per row once the buffer has grown).
class RowEngine {
 public:
  RowEngine(const Study& study, const wrench::Options& analysis);
  ~RowEngine();
  RowEngine(const RowEngine&) = delete;
  RowEngine& operator=(const RowEngine&) = delete;

  /// Evaluates row `index` and appends its CSV line to `out`; returns its status.
  io::RowStatus row(std::uint64_t index, io::TextBuffer& out);
  /// Evaluates without formatting (benchmarks: the compute-only rate); returns the status and
  /// the capacity margin in `margin`.
  io::RowStatus evaluate(std::uint64_t index, double& margin);
  /// Rows [begin, end) appended to `out`, with their statuses and best row accumulated.
  void rows(std::uint64_t begin, std::uint64_t end, io::TextBuffer& out,
            io::StatusCounts& counts, io::BestRow& best);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vacts::study
