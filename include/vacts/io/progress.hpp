#pragma once
// Progress of a long sweep on stderr: rows done, rate and ETA, redrawn in place at most a few
// times a second. Only for terminals: the caller enables it when isatty(stderr), so logs and
// pipes get nothing. Rows count when they are evaluated, not when their chunk is written, so a
// slow sweep (a few rows per second) shows its rate from its first rows on.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>

namespace vacts::io {

class Progress {
 public:
  /// `total` rows to do in this run, `done` already done before it (resume); `out` is where to
  /// draw (stderr), nullptr disables every output.
  Progress(std::uint64_t total, std::uint64_t done, std::FILE* out);
  /// Rows written so far (absolute); draws when 0.2 s passed since the last drawing.
  void update(std::uint64_t done);
  /// `rows` more rows evaluated (thread-safe, called by the workers as they go): draws on the
  /// first row and then when 0.2 s passed, unless another thread is drawing.
  void evaluated(std::uint64_t rows);
  /// Draws the final state and ends the line.
  void finish(std::uint64_t done);

 private:
  void draw(bool final);  // with mutex_ held
  std::uint64_t total_;
  std::uint64_t start_done_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;  // of the last drawing, with mutex_ held
  std::uint64_t written_;                       // absolute rows written, with mutex_ held
  std::atomic<std::uint64_t> evaluated_{0};     // rows evaluated in this run
  bool drawn_ = false;                          // something was drawn, with mutex_ held
  std::mutex mutex_;
};

}  // namespace vacts::io
