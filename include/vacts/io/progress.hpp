#pragma once
// Progress of a long sweep on stderr: rows done, rate and ETA, redrawn in place at most a few
// times a second. Only for terminals: the caller enables it when isatty(stderr), so logs and
// pipes get nothing.

#include <chrono>
#include <cstdint>
#include <cstdio>

namespace vacts::io {

class Progress {
 public:
  /// `total` rows to do in this run, `done` already done before it (resume); `out` is where to
  /// draw (stderr), nullptr disables every output.
  Progress(std::uint64_t total, std::uint64_t done, std::FILE* out);
  /// Rows done so far (absolute); draws when 0.2 s passed since the last drawing.
  void update(std::uint64_t done);
  /// Draws the final state and ends the line.
  void finish(std::uint64_t done);

 private:
  void draw(std::uint64_t done, bool final);
  std::uint64_t total_;
  std::uint64_t start_done_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace vacts::io
