#pragma once
// Running a sweep (docs/sweep.md): every row of a study's Cartesian product, in parallel chunks,
// streamed in order into DIR/results.csv(.partial) with periodic checkpoints, so that a killed
// sweep can be resumed and every run gives the same bytes whatever the thread count, the shard
// grouping or the number of MPI ranks.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "vacts/io/results.hpp"
#include "vacts/study/output.hpp"
#include "vacts/study/study.hpp"
#include "vacts/sweep/shard.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::sweep {

using study::Study;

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
  /// What is written of the table (docs/model.md §14): the command line's options over the
  /// study's `output:` section; null: the study's own.
  std::shared_ptr<const study::OutputSpec> output;
  /// Fault-injection hook for the kill/interrupt tests (docs/reliability.md): every worker sleeps
  /// this long (s, finite, in [0, 10]) after each chunk, so that a test's signal lands mid-run on
  /// any machine however fast. Does not change the table. The program sets it from the
  /// environment variable VACTS_TEST_CHUNK_DELAY_MS; 0 for every real run.
  double chunk_delay_s = 0.0;
};

enum class SweepOutcome { complete, interrupted };

struct SweepReport {
  SweepOutcome outcome = SweepOutcome::complete;
  io::StatusCounts counts;         ///< rows of this table by status (all runs, after resume)
  io::BestRow best;                ///< max capacity margin among ok rows
  io::ShardInfo shard;             ///< rows of this table
  std::uint64_t study_rows = 0;    ///< rows of the whole study
  std::uint64_t rows_done = 0;     ///< rows of this table written (== shard size when complete)
  std::uint64_t resumed_from = 0;  ///< rows already there when this run started (resume)
  double wall_time_s = 0.0;        ///< this run plus earlier runs of a resumed table
  double run_time_s = 0.0;         ///< this run only
  unsigned threads = 0;            ///< worker threads per process
  int ranks = 1;                   ///< MPI ranks (1 without MPI)
  int rank = 0;                    ///< this process's rank: only rank 0 writes files
  /// The analysis settings the rows ran with: SweepOptions::analysis with the study's `analysis:`
  /// section applied (sweep_analysis), e.g. whether the table's tension intervals are certified.
  wrench::Options analysis;
};

/// Runs (or resumes) a sweep: validates everything first (row limit, shard, output folder,
/// checkpoint), then streams rows. Returns when complete or when `stop` was set (outcome
/// interrupted: the partial table and its checkpoint are flushed). Throws SweepError or
/// study::Error (row limit).
SweepReport run_sweep(const Study& study, const SweepOptions& options);

}  // namespace vacts::sweep
