#pragma once
// The output side of a sweep (docs/sweep.md), on the process that writes (rank 0): the partial
// table, its checkpoints, resume, progress and the final rename. Internal to the sweep engine
// (run.cpp).

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vacts/io/compression.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/output_plan.hpp"
#include "vacts/io/progress.hpp"
#include "vacts/io/results.hpp"
#include "vacts/sweep/run.hpp"

namespace vacts::sweep::detail {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Paths {
  fs::path partial, final_csv, json, checkpoint;
  /// `table`: results.csv, or results.csv.gz / .zst with --compress gzip / zstd (docs/model.md
  /// §14).
  Paths(const fs::path& dir, const std::string& table)
      : partial(dir / (table + ".partial")),
        final_csv(dir / table),
        json(dir / "results.json"),
        checkpoint(dir / "results.checkpoint.json") {}
};

/// A refusal of the command line, the output folder or a resume (SweepError bad_input).
SweepError bad(const std::string& what);

/// "i/N (rows a..b)", for messages.
std::string shard_text(const io::ShardInfo& s);

// The output side, on the process that writes (rank 0): partial table, checkpoints, progress.
class Sink {
 public:
  /// `plan`: what is written of the table (docs/model.md §14); outlives the sink.
  Sink(const Study& study, const SweepOptions& opt, const io::ShardInfo& range,
       const io::OutputPlan& plan);

  /// Validates the output folder and any unfinished table; opens the partial table. Returns
  /// false when the table is already complete (only results.json was missing).
  bool open();

  Sink(const Sink&) = delete;
  Sink& operator=(const Sink&) = delete;
  ~Sink();

  [[nodiscard]] std::uint64_t rows_done() const { return ck_.rows_done; }
  [[nodiscard]] const io::Checkpoint& state() const { return ck_; }
  [[nodiscard]] double elapsed() const;

  void start_progress();
  /// The progress line, or nullptr without a terminal (the workers count rows into it).
  [[nodiscard]] io::Progress* progress() {
    return progress_ && opt_.progress != nullptr ? &*progress_ : nullptr;
  }

  /// Appends the rows [begin, end) of one chunk (they follow the rows already written), as the
  /// plan selected them (io::select_rows); with top-N they are offered to the best rows instead.
  void write(std::string_view text, std::uint64_t end, const io::StatusCounts& counts,
             const io::BestRow& best) {
    if (plan_.selects()) {
      take_selected(text);
    } else {
      put(text);
    }
    ck_.rows_done = end - range_.row_begin;
    ck_.counts.add(counts);
    ck_.best.offer(best);
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_checkpoint_).count() >= opt_.checkpoint_interval_s)
      checkpoint();
    if (progress_) progress_->update(ck_.rows_done);
  }

  /// fsync the table, then record (atomically) how much of it is complete.
  void checkpoint();

  void interrupted();

  /// The table is complete: rename it, write results.json, drop the checkpoint.
  void complete(const SweepReport& report);

 private:
  // One writer per folder: a second `vacts sweep` into the same folder, or the ranks of an
  // mpirun killed by SIGKILL (they outlive it by about a second), would interleave rows. The
  // kernel releases a flock when its holder dies, however it dies, so a stale lock cannot stay.
  // A holder that is still there is waited for (at most 10 s: a dying job), then refused.
  void lock_folder();

  void check_matches(const io::Checkpoint& old) const;

  /// Text to the table: plain, or into the open gzip member or zstd frame.
  void put(std::string_view text) { io::write_table(compressor_.get(), text, *file_); }
  /// Rows of a chunk after select_rows: written (filter, columns) or ranked (top-N).
  void take_selected(std::string_view text);
  /// Top-N: offers whole lines to the best rows.
  void offer_top(std::string_view lines);

  static std::string read_prefix(const fs::path& p, std::size_t n);

  const Study& study_;
  const SweepOptions& opt_;
  const io::OutputPlan& plan_;
  std::unique_ptr<io::Compressor> compressor_;  ///< nullptr: a plain table
  io::TopRows top_;
  std::vector<std::string_view> fields_;  // scratch of offer_top
  Paths paths_;
  io::ShardInfo range_;
  std::string header_;
  io::Checkpoint ck_;
  std::optional<io::AppendFile> file_;
  std::optional<io::Progress> progress_;
  double prior_elapsed_ = 0.0;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_checkpoint_ = Clock::now();
  int lock_fd_ = -1;
};

}  // namespace vacts::sweep::detail
