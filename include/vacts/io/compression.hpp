#pragma once
// Compressed result tables (docs/model.md §14, docs/sweep.md "Output volume"): gzip with Debian's
// zlib, zstd with Debian's libzstd. A table is a sequence of gzip members or of zstd frames (RFC
// 1952 and RFC 8878 both allow any number; gzip -d, zstd -d, Python's gzip module and zstandard,
// and so pandas, read them as one stream). A member or frame ends at every checkpoint, so the
// bytes up to a checkpoint are a complete compressed file and a resumed table continues with a
// new one.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>

#include "vacts/io/files.hpp"

namespace vacts::io {

/// How a table file is compressed (`output.compress`, `--compress`).
enum class Compression : std::uint8_t { none, gzip, zstd };

/// "none", "gzip" or "zstd": the word of study files, the command line and results.json.
[[nodiscard]] std::string_view compression_name(Compression c);
/// The compression a word names; nullopt for any other word.
[[nodiscard]] std::optional<Compression> compression_named(std::string_view word);
/// The file name of a table: results.csv, results.csv.gz or results.csv.zst.
[[nodiscard]] std::string_view table_file_name(Compression c);

/// Compresses what it is given into members (frames) appended to an AppendFile.
class Compressor {
 public:
  Compressor() = default;
  virtual ~Compressor() = default;
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  Compressor(Compressor&&) = delete;
  Compressor& operator=(Compressor&&) = delete;

  /// Compresses `bytes` into `file` (a member opens on the first bytes after a finish).
  virtual void write(std::string_view bytes, AppendFile& file) = 0;
  /// Ends the open member (if any), so that `file` is a complete compressed file.
  virtual void finish(AppendFile& file) = 0;
};

/// gzip members (zlib).
class GzipWriter final : public Compressor {
 public:
  /// zlib level 1: the writer is the sweep's one serial stage, and on a case-study table level 1
  /// deflates 62 MB/s of CSV per core to 1/2.55 of its size, level 6 (zlib's default) 17 MB/s to
  /// 1/2.8 (measured with gzip -1/-6 on 50 MB of a 10^6-row table): 3.6x the speed for 10 % more.
  explicit GzipWriter(int level = 1);
  ~GzipWriter() override;
  GzipWriter(const GzipWriter&) = delete;
  GzipWriter& operator=(const GzipWriter&) = delete;
  GzipWriter(GzipWriter&&) = delete;
  GzipWriter& operator=(GzipWriter&&) = delete;

  void write(std::string_view bytes, AppendFile& file) override;
  void finish(AppendFile& file) override;

 private:
  void pump(AppendFile& file, int flush);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// zstd frames (libzstd), each with a checksum of its content (32 bits of XXH64), as a gzip
/// member carries a CRC-32: a reader detects a corrupt frame.
class ZstdWriter final : public Compressor {
 public:
  /// zstd level 1: on 231 MB of the case-study table (studies/bench/million.yaml) `zstd -1`
  /// compresses 352 MB/s to 1/3.19 of its size, where `gzip -1` gives 95 MB/s and 1/2.68 on the
  /// same machine; levels 2 and 3 are slower and, on this CSV, larger (1/3.0 and 1/2.74).
  explicit ZstdWriter(int level = 1);
  ~ZstdWriter() override;
  ZstdWriter(const ZstdWriter&) = delete;
  ZstdWriter& operator=(const ZstdWriter&) = delete;
  ZstdWriter(ZstdWriter&&) = delete;
  ZstdWriter& operator=(ZstdWriter&&) = delete;

  void write(std::string_view bytes, AppendFile& file) override;
  void finish(AppendFile& file) override;

 private:
  void pump(AppendFile& file, std::string_view bytes, bool end);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The compressor of `c`; nullptr for Compression::none.
[[nodiscard]] std::unique_ptr<Compressor> make_compressor(Compression c);

/// Appends table bytes to `file`: through `compressor` (make_compressor), or as they are where it
/// is null (a plain table). The one place that chooses, for the sweep's sink and `vacts merge`.
inline void write_table(Compressor* compressor, std::string_view bytes, AppendFile& file) {
  if (compressor != nullptr) {
    compressor->write(bytes, file);
  } else {
    file.write(bytes);
  }
}

/// Reads a table file, plain, gzip or zstd (any number of members or frames), as its
/// uncompressed bytes. The format is told by the file's first bytes (the gzip magic 1f 8b, the
/// zstd magic 28 b5 2f fd), never by its name.
class TableReader {
 public:
  explicit TableReader(const std::filesystem::path& path);
  ~TableReader();
  TableReader(const TableReader&) = delete;
  TableReader& operator=(const TableReader&) = delete;
  TableReader(TableReader&&) = delete;
  TableReader& operator=(TableReader&&) = delete;

  /// Up to `n` uncompressed bytes into `out`; 0 at the end (or for n = 0). Throws IoError (also for
  /// a corrupt or truncated stream).
  std::size_t read(char* out, std::size_t n);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vacts::io
