#include "vacts/io/progress.hpp"

namespace vacts::io {

Progress::Progress(std::uint64_t total, std::uint64_t done, std::FILE* out)
    : total_(total),
      start_done_(done),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(std::uint64_t done) {
  if (out_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  draw(done, false);
}

void Progress::finish(std::uint64_t done) {
  if (out_ == nullptr) return;
  draw(done, true);
}

void Progress::draw(std::uint64_t done, bool final) {
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = t > 0 ? static_cast<double>(done - start_done_) / t : 0.0;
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
