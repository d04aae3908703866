#pragma once
// Shards of a sweep (docs/sweep.md): `--shard i/N` and the rows of each slice.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "vacts/io/results.hpp"

namespace vacts::sweep {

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

}  // namespace vacts::sweep
