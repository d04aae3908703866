// The MPI transport of a sweep's chunks (docs/sweep.md, MPI).
#include "vacts/sweep/transport.hpp"

#ifdef VACTS_HAVE_MPI
#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>

#include "vacts/sweep/shard.hpp"

namespace vacts::sweep::detail {

// A chunk travels from rank r to rank 0 as a fixed-size header (its rows, statistics and text
// size) followed by its text in pieces of at most 1 GiB: MPI counts are ints, and a chunk of
// 2^24 rows can exceed 2^31 bytes. Messages from one rank with one tag arrive in the order they
// were sent (MPI's non-overtaking rule), which keeps each rank's chunks in order. The ranks are
// assumed to share the byte order and the double format (a homogeneous cluster).
struct ChunkHeader {
  std::uint64_t begin, end, ok, infeasible, error, uncertified, corrected, found, best_index,
      text_bytes;
  double best_margin;
};
constexpr int kHeaderTag = 1;
constexpr int kTextTag = 2;
constexpr std::size_t kMaxPiece = std::size_t{1} << 30;

void send_chunk(const Chunk& c) {
  const ChunkHeader h{c.begin,
                      c.end,
                      c.counts.ok,
                      c.counts.infeasible,
                      c.counts.error,
                      c.counts.uncertified,
                      c.counts.corrected,
                      c.best.found ? 1u : 0u,
                      c.best.index,
                      c.text.size(),
                      c.best.capacity_margin};
  MPI_Send(&h, static_cast<int>(sizeof h), MPI_BYTE, 0, kHeaderTag, MPI_COMM_WORLD);
  const std::string_view text = c.text.view();
  for (std::size_t off = 0; off < text.size(); off += kMaxPiece) {
    const std::size_t n = std::min(kMaxPiece, text.size() - off);
    MPI_Send(text.data() + off, static_cast<int>(n), MPI_BYTE, 0, kTextTag, MPI_COMM_WORLD);
  }
}

// Rank 0: receives the next chunk of rank `src`, which must hold the rows [begin, end).
void receive_chunk(int src, std::uint64_t begin, std::uint64_t end, Chunk& into) {
  ChunkHeader h{};
  MPI_Recv(&h, static_cast<int>(sizeof h), MPI_BYTE, src, kHeaderTag, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  if (h.begin != begin || h.end != end) {
    throw SweepError(SweepError::Kind::io,
                     "MPI: rank " + std::to_string(src) + " sent rows " + std::to_string(h.begin) +
                         ".." + std::to_string(h.end) + " where rows " + std::to_string(begin) +
                         ".." + std::to_string(end) + " were expected");
  }
  into.begin = h.begin;
  into.end = h.end;
  into.counts = {h.ok, h.infeasible, h.error, h.uncertified, h.corrected};
  into.best = {};
  if (h.found != 0) into.best.offer(h.best_index, h.best_margin);
  into.text.clear();
  char* dst = into.text.room(h.text_bytes);
  for (std::uint64_t off = 0; off < h.text_bytes; off += kMaxPiece) {
    const std::size_t n = std::min<std::uint64_t>(kMaxPiece, h.text_bytes - off);
    MPI_Recv(dst + off, static_cast<int>(n), MPI_BYTE, src, kTextTag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
  }
  into.text.commit(dst + h.text_bytes);
}

}  // namespace vacts::sweep::detail
#endif
