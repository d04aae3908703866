#pragma once
// gzip for result tables (docs/sweep.md "Output volume"), with Debian's zlib: a table is a
// sequence of gzip members (RFC 1952 allows any number; gzip, Python's gzip module and so pandas
// read them as one stream). A member ends at every checkpoint, so the bytes up to a checkpoint are
// a complete gzip file and a resumed table continues with a new member.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string_view>

#include "vacts/io/files.hpp"

namespace vacts::io {

/// Compresses what it is given into gzip members appended to an AppendFile.
class GzipWriter {
 public:
  /// zlib level 1: the writer is the sweep's one serial stage, and on a case-study table level 1
  /// deflates 62 MB/s of CSV per core to 1/2.55 of its size, level 6 (zlib's default) 17 MB/s to
  /// 1/2.8 (measured with gzip -1/-6 on 50 MB of a 10^6-row table): 3.6x the speed for 10 % more.
  explicit GzipWriter(int level = 1);
  ~GzipWriter();
  GzipWriter(const GzipWriter&) = delete;
  GzipWriter& operator=(const GzipWriter&) = delete;

  /// Compresses `bytes` into `file` (a member opens on the first bytes after a finish).
  void write(std::string_view bytes, AppendFile& file);
  /// Ends the open member (if any) with its trailer, so that `file` is a complete gzip file.
  void finish(AppendFile& file);

 private:
  void pump(AppendFile& file, int flush);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads a table file, plain or gzip (any number of members), as its uncompressed bytes.
class TableReader {
 public:
  /// Opens `path`; gzip when its first two bytes are the gzip magic 1f 8b.
  explicit TableReader(const std::filesystem::path& path);
  ~TableReader();
  TableReader(const TableReader&) = delete;
  TableReader& operator=(const TableReader&) = delete;

  /// Up to `n` uncompressed bytes into `out`; 0 at the end. Throws IoError (also for a corrupt
  /// or truncated gzip stream).
  std::size_t read(char* out, std::size_t n);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vacts::io
