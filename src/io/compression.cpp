// Compressed result tables (docs/sweep.md "Output volume"): gzip members with zlib, zstd frames
// with libzstd, and their reading back.
#include "vacts/io/compression.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace vacts::io {

namespace {
/// Each compression's word and table file.
struct Kind {
  Compression c;
  std::string_view name, file;
};
constexpr Kind kKinds[] = {{Compression::none, "none", "results.csv"},
                           {Compression::gzip, "gzip", "results.csv.gz"},
                           {Compression::zstd, "zstd", "results.csv.zst"}};
const Kind& kind_of(Compression c) {
  for (const Kind& k : kKinds) {
    if (k.c == c) return k;
  }
  return kKinds[0];
}
}  // namespace

std::string_view compression_name(Compression c) {
  return kind_of(c).name;
}

std::optional<Compression> compression_named(std::string_view word) {
  for (const Kind& k : kKinds) {
    if (word == k.name) return k.c;
  }
  return std::nullopt;
}

std::string_view table_file_name(Compression c) {
  return kind_of(c).file;
}

std::unique_ptr<Compressor> make_compressor(Compression c) {
  switch (c) {
    case Compression::gzip:
      return std::make_unique<GzipWriter>();
    case Compression::zstd:
      return std::make_unique<ZstdWriter>();
    case Compression::none:
      break;
  }
  return nullptr;
}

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

struct ZstdWriter::Impl {
  ZSTD_CCtx* z = ZSTD_createCCtx();
  bool open = false;  // a frame has begun
  std::vector<char> out = std::vector<char>(ZSTD_CStreamOutSize());
  explicit Impl(int level) {
    if (z == nullptr || ZSTD_isError(ZSTD_CCtx_setParameter(z, ZSTD_c_compressionLevel, level)) ||
        ZSTD_isError(ZSTD_CCtx_setParameter(z, ZSTD_c_checksumFlag, 1))) {
      ZSTD_freeCCtx(z);
      throw std::runtime_error("libzstd: cannot set up a compression context");
    }
  }
  ~Impl() { ZSTD_freeCCtx(z); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  Impl(Impl&&) = delete;
  Impl& operator=(Impl&&) = delete;
};

ZstdWriter::ZstdWriter(int level) : impl_(std::make_unique<Impl>(level)) {}
ZstdWriter::~ZstdWriter() = default;

void ZstdWriter::pump(AppendFile& file, std::string_view bytes, bool end) {
  ZSTD_inBuffer in{bytes.data(), bytes.size(), 0};
  for (;;) {
    ZSTD_outBuffer o{impl_->out.data(), impl_->out.size(), 0};
    const std::size_t rc =
        ZSTD_compressStream2(impl_->z, &o, &in, end ? ZSTD_e_end : ZSTD_e_continue);
    if (ZSTD_isError(rc) != 0)
      throw IoError(file.path(), std::string("libzstd: ") + ZSTD_getErrorName(rc), 0);
    if (o.pos > 0) file.write(std::string_view(impl_->out.data(), o.pos));
    // ZSTD_e_end: done when the frame is closed and flushed (rc == 0); ZSTD_e_continue: when the
    // input is consumed (what is not yet flushed stays in the context for the next call).
    if (end ? rc == 0 : in.pos == in.size) return;
  }
}

void ZstdWriter::write(std::string_view bytes, AppendFile& file) {
  if (bytes.empty()) return;
  impl_->open = true;
  pump(file, bytes, false);
}

void ZstdWriter::finish(AppendFile& file) {
  if (!impl_->open) return;
  pump(file, {}, true);
  impl_->open = false;
}

struct TableReader::Impl {
  std::filesystem::path path;
  int fd = -1;
  Compression kind = Compression::none;
  bool in_member = false;  // a member (frame) has begun and not ended
  z_stream z{};
  ZSTD_DCtx* zd = nullptr;
  std::vector<unsigned char> in = std::vector<unsigned char>(1 << 18);
  std::size_t in_pos = 0, in_size = 0;  // zstd: the unread input is in[in_pos, in_size)
  bool eof = false;
  Impl() = default;
  ~Impl() {
    if (kind == Compression::gzip) inflateEnd(&z);
    ZSTD_freeDCtx(zd);
    if (fd >= 0) ::close(fd);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  Impl(Impl&&) = delete;
  Impl& operator=(Impl&&) = delete;
  std::size_t raw(unsigned char* out, std::size_t n) const {
    for (;;) {
      const ssize_t r = ::read(fd, out, n);
      if (r >= 0) return static_cast<std::size_t>(r);
      if (errno != EINTR) throw IoError(path, "cannot read", errno);
    }
  }
  std::size_t gunzip(char* out, std::size_t n);
  std::size_t unzstd(char* out, std::size_t n);
};

TableReader::TableReader(const std::filesystem::path& path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (m.fd < 0) throw IoError(path, "cannot open", errno);
  unsigned char magic[4] = {0, 0, 0, 0};
  std::size_t n = 0;
  while (n < 4) {
    const std::size_t r = m.raw(magic + n, 4 - n);
    if (r == 0) break;
    n += r;
  }
  if (n >= 2 && magic[0] == 0x1f && magic[1] == 0x8b) {
    m.kind = Compression::gzip;
  } else if (n == 4 && magic[0] == 0x28 && magic[1] == 0xb5 && magic[2] == 0x2f &&
             magic[3] == 0xfd) {
    m.kind = Compression::zstd;
  }
  if (::lseek(m.fd, 0, SEEK_SET) != 0) throw IoError(path, "cannot seek", errno);
  if (m.kind == Compression::gzip && inflateInit2(&m.z, 15 + 16) != Z_OK) {
    m.kind = Compression::none;  // nothing for the destructor to end
    throw IoError(path, "zlib: inflateInit2 failed", 0);
  }
  if (m.kind == Compression::zstd && (m.zd = ZSTD_createDCtx()) == nullptr)
    throw IoError(path, "libzstd: cannot set up a decompression context", 0);
}
TableReader::~TableReader() = default;

std::size_t TableReader::read(char* out, std::size_t n) {
  if (n == 0) return 0;  // nothing asked: not the end (the decoders would wait for room forever)
  Impl& m = *impl_;
  switch (m.kind) {
    case Compression::gzip:
      return m.gunzip(out, n);
    case Compression::zstd:
      return m.unzstd(out, n);
    case Compression::none:
      break;
  }
  return m.raw(reinterpret_cast<unsigned char*>(out), n);
}

std::size_t TableReader::Impl::gunzip(char* out, std::size_t n) {
  z.next_out = reinterpret_cast<Bytef*>(out);
  z.avail_out = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
  const uInt want = z.avail_out;
  while (z.avail_out == want) {
    if (z.avail_in == 0) {
      if (eof) {
        if (in_member) throw IoError(path, "truncated gzip stream", 0);
        return 0;
      }
      const std::size_t r = raw(in.data(), in.size());
      if (r == 0) {
        eof = true;
        continue;
      }
      z.next_in = in.data();
      z.avail_in = static_cast<uInt>(r);
    }
    in_member = true;
    const int rc = inflate(&z, Z_NO_FLUSH);
    if (rc == Z_STREAM_END) {
      // The next member, if any, starts with the bytes left over.
      inflateReset(&z);
      in_member = false;
      continue;
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR)
      throw IoError(path, std::string("corrupt gzip stream: ") + (z.msg ? z.msg : "?"), 0);
  }
  return want - z.avail_out;
}

std::size_t TableReader::Impl::unzstd(char* out, std::size_t n) {
  ZSTD_outBuffer o{out, n, 0};
  while (o.pos == 0 && n > 0) {
    if (in_pos == in_size && !eof) {
      in_size = raw(in.data(), in.size());
      in_pos = 0;
      eof = in_size == 0;
    }
    if (in_pos == in_size && !in_member) return 0;  // the end, between frames
    ZSTD_inBuffer i{in.data(), in_size, in_pos};
    in_member = true;
    const std::size_t rc = ZSTD_decompressStream(zd, &o, &i);
    in_pos = i.pos;
    if (ZSTD_isError(rc) != 0)
      throw IoError(path, std::string("corrupt zstd stream: ") + ZSTD_getErrorName(rc), 0);
    // 0: a frame is decoded and flushed whole; the next frame, if any, starts with the bytes
    // left over (the context starts a new frame by itself). At the end of the file with a frame
    // open, a call that gives nothing more means the frame was cut.
    if (rc == 0) {
      in_member = false;
    } else if (eof && in_pos == in_size && o.pos == 0) {
      throw IoError(path, "truncated zstd stream", 0);
    }
  }
  return o.pos;
}

}  // namespace vacts::io
