#pragma once
// `vacts merge`: joins the tables of the shards of one sweep (`vacts sweep --shard i/N`) into the
// table a single process writes (same results.csv bytes; results.json with the summed counts and
// the best row of all shards). Checks that every shard comes from the same study file (sha256),
// program version and columns, and that together they cover every row exactly once.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "vacts/io/results.hpp"

namespace vacts::io {

/// A merge refused (bad input: CLI exit status 2). what() names the folder and the reason.
class MergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MergeReport {
  StatusCounts counts;
  BestRow best;
  std::uint64_t rows = 0;  ///< rows of the merged table (the study's row count)
  std::size_t shards = 0;  ///< tables merged
  /// The merged table's file name (results.csv, or results.csv.gz / .zst for gzip / zstd shards)
  /// and its rows (fewer than `rows` with a filter or top-N: docs/model.md §14).
  std::string file = "results.csv";
  std::uint64_t rows_written = 0;
};

/// Merges the complete tables in `dirs` (each holding results.csv and results.json) into
/// `out`/results.csv and `out`/results.json, written atomically (results.csv.partial, renamed).
/// Shards written with output options (results.json `output`, the same in all) merge into the
/// table one process writes with them: filtered rows joined, top-N the best N of all shards,
/// compressed (gzip or zstd) in and out as the shards are.
/// Throws MergeError (inconsistent shards) or IoError.
MergeReport merge_tables(const std::vector<std::filesystem::path>& dirs,
                         const std::filesystem::path& out);

}  // namespace vacts::io
