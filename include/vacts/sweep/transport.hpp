#pragma once
// How the chunks of a sweep travel (docs/sweep.md): a chunk of rows with their text and
// statistics, and, with MPI, its transport from rank r to rank 0 (transport.cpp). Internal to the
// sweep engine (run.cpp).

#include <cstdint>
#include <string_view>
#include <vector>

#include "vacts/io/results.hpp"
#include "vacts/io/text.hpp"

namespace vacts::sweep::detail {

/// Rows [begin, end) of a sweep, formatted, with their statuses and best row.
struct Chunk {
  std::uint64_t begin = 0;
  std::uint64_t end = 0;
  int owner = -1;  // the arena thread that last evaluated it (sweep::run_sweep's free lists)
  io::TextBuffer text;
  io::StatusCounts counts;
  io::BestRow best;
  io::TextBuffer spare;                  // the rows before io::select_rows (output options)
  std::vector<std::string_view> fields;  // its scratch
};

#ifdef VACTS_HAVE_MPI
/// Any rank but 0: sends chunk `c` to rank 0 (blocking).
void send_chunk(const Chunk& c);

/// Rank 0: receives the next chunk of rank `src`, which must hold the rows [begin, end); throws
/// SweepError(io) otherwise.
void receive_chunk(int src, std::uint64_t begin, std::uint64_t end, Chunk& into);
#endif

}  // namespace vacts::sweep::detail
