// Shards of a sweep (docs/sweep.md).
#include "vacts/sweep/shard.hpp"

#include <charconv>
#include <system_error>

namespace vacts::sweep {

// ---------------------------------------------------------------------------------------------
// Shards

Shard parse_shard(std::string_view text) {
  const auto bad = [&] {
    return SweepError(SweepError::Kind::bad_input,
                      "--shard: expected i/N with integers 0 <= i < N (e.g. 0/4), got '" +
                          std::string(text) + "'");
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) throw bad();
  Shard s;
  const char* b = text.data();
  const char* m = b + slash;
  const char* e = b + text.size();
  auto r1 = std::from_chars(b, m, s.index);
  auto r2 = std::from_chars(m + 1, e, s.count);
  if (r1.ec != std::errc() || r1.ptr != m || r2.ec != std::errc() || r2.ptr != e || slash == 0 ||
      s.count == 0 || s.index >= s.count)
    throw bad();
  return s;
}

io::ShardInfo shard_rows(std::uint64_t rows, Shard s) {
  // floor(i R / N) without overflow: 128-bit product (a GCC/Clang extension).
  __extension__ using u128 = unsigned __int128;
  const auto edge = [&](std::uint64_t i) {
    return static_cast<std::uint64_t>(static_cast<u128>(rows) * i / s.count);
  };
  return {s.index, s.count, edge(s.index), edge(s.index + 1)};
}

}  // namespace vacts::sweep
