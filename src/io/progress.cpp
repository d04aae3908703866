#include "vacts/io/progress.hpp"

#include <algorithm>

namespace vacts::io {

Progress::Progress(std::uint64_t total, std::uint64_t done, std::FILE* out)
    : total_(total),
      start_done_(done),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      written_(done) {}

void Progress::update(std::uint64_t done) {
  if (out_ == nullptr) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  written_ = done;
  if (std::chrono::steady_clock::now() - last_ < std::chrono::milliseconds(200)) return;
  draw(false);
}

void Progress::evaluated(std::uint64_t rows) {
  if (out_ == nullptr) return;
  evaluated_.fetch_add(rows, std::memory_order_relaxed);
  // Workers never wait for the terminal: whoever holds the lock draws.
  const std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  if (drawn_ && std::chrono::steady_clock::now() - last_ < std::chrono::milliseconds(200)) return;
  draw(false);
}

void Progress::finish(std::uint64_t done) {
  if (out_ == nullptr) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  written_ = done;
  draw(true);
}

void Progress::draw(bool final) {
  const auto now = std::chrono::steady_clock::now();
  last_ = now;
  drawn_ = true;
  const double t = std::chrono::duration<double>(now - start_).count();
  // Rows evaluated in this run, or written when that is more (a caller that only writes).
  const std::uint64_t run =
      std::max(evaluated_.load(std::memory_order_relaxed), written_ - start_done_);
  const std::uint64_t done = final ? written_ : std::min(total_, start_done_ + run);
  const double rate = t > 0 ? static_cast<double>(final ? written_ - start_done_ : run) / t : 0.0;
  const double pct =
      total_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  // \r and the clear-to-end-of-line escape redraw one line in place.
  std::fprintf(out_, "\r\033[K%llu/%llu rows (%.1f%%)  %.3g rows/s  ETA %.0f s%s",
               static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_), pct,
               rate, eta, final ? "\n" : "");
  std::fflush(out_);
}

}  // namespace vacts::io
