// gzip members for result tables (docs/sweep.md "Output volume"), with zlib.
#include "vacts/io/gzip.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace vacts::io {

struct GzipWriter::Impl {
  z_stream z{};
  bool open = false;  // a member has begun
  int level;
  std::vector<unsigned char> out = std::vector<unsigned char>(1 << 18);
  explicit Impl(int l) : level(l) {
    // windowBits 15 + 16: a gzip header and trailer (no file name, mtime 0: the same bytes for
    // the same input and member boundaries).
    if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
      throw std::runtime_error("zlib: deflateInit2 failed");
  }
  ~Impl() { deflateEnd(&z); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

GzipWriter::GzipWriter(int level) : impl_(std::make_unique<Impl>(level)) {}
GzipWriter::~GzipWriter() = default;

void GzipWriter::pump(AppendFile& file, int flush) {
  z_stream& z = impl_->z;
  for (;;) {
    z.next_out = impl_->out.data();
    z.avail_out = static_cast<uInt>(impl_->out.size());
    const int rc = deflate(&z, flush);
    if (rc == Z_STREAM_ERROR) throw IoError(file.path(), "zlib: deflate failed", 0);
    const std::size_t have = impl_->out.size() - z.avail_out;
    if (have > 0)
      file.write(std::string_view(reinterpret_cast<const char*>(impl_->out.data()), have));
    if (flush == Z_FINISH) {
      if (rc == Z_STREAM_END) return;
    } else if (z.avail_in == 0 && z.avail_out != 0) {
      return;
    }
  }
}

void GzipWriter::write(std::string_view bytes, AppendFile& file) {
  if (bytes.empty()) return;
  z_stream& z = impl_->z;
  impl_->open = true;
  while (!bytes.empty()) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), 1u << 30);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    z.avail_in = static_cast<uInt>(n);
    pump(file, Z_NO_FLUSH);
    bytes.remove_prefix(n);
  }
}

void GzipWriter::finish(AppendFile& file) {
  if (!impl_->open) return;
  impl_->z.next_in = nullptr;
  impl_->z.avail_in = 0;
  pump(file, Z_FINISH);
  deflateReset(&impl_->z);
  impl_->open = false;
}

struct TableReader::Impl {
  std::filesystem::path path;
  int fd = -1;
  bool gzip = false;
  bool in_member = false;
  z_stream z{};
  std::vector<unsigned char> in = std::vector<unsigned char>(1 << 18);
  bool eof = false;
  ~Impl() {
    if (gzip) inflateEnd(&z);
    if (fd >= 0) ::close(fd);
  }
  std::size_t raw(unsigned char* out, std::size_t n) {
    for (;;) {
      const ssize_t r = ::read(fd, out, n);
      if (r >= 0) return static_cast<std::size_t>(r);
      if (errno != EINTR) throw IoError(path, "cannot read", errno);
    }
  }
};

TableReader::TableReader(const std::filesystem::path& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (impl_->fd < 0) throw IoError(path, "cannot open", errno);
  unsigned char magic[2] = {0, 0};
  const std::size_t n = impl_->raw(magic, 2);
  impl_->gzip = n == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  if (::lseek(impl_->fd, 0, SEEK_SET) != 0) throw IoError(path, "cannot seek", errno);
  if (impl_->gzip && inflateInit2(&impl_->z, 15 + 16) != Z_OK)
    throw IoError(path, "zlib: inflateInit2 failed", 0);
}
TableReader::~TableReader() = default;

std::size_t TableReader::read(char* out, std::size_t n) {
  Impl& m = *impl_;
  if (!m.gzip) return m.raw(reinterpret_cast<unsigned char*>(out), n);
  z_stream& z = m.z;
  z.next_out = reinterpret_cast<Bytef*>(out);
  z.avail_out = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
  const uInt want = z.avail_out;
  while (z.avail_out == want) {
    if (z.avail_in == 0) {
      if (m.eof) {
        if (m.in_member) throw IoError(m.path, "truncated gzip stream", 0);
        return 0;
      }
      const std::size_t r = m.raw(m.in.data(), m.in.size());
      if (r == 0) {
        m.eof = true;
        continue;
      }
      z.next_in = m.in.data();
      z.avail_in = static_cast<uInt>(r);
    }
    m.in_member = true;
    const int rc = inflate(&z, Z_NO_FLUSH);
    if (rc == Z_STREAM_END) {
      // The next member, if any, starts with the bytes left over.
      inflateReset(&z);
      m.in_member = false;
      continue;
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR)
      throw IoError(m.path, std::string("corrupt gzip stream: ") + (z.msg ? z.msg : "?"), 0);
  }
  return want - z.avail_out;
}

}  // namespace vacts::io
