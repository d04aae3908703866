#pragma once
// Durable output files for result tables: an append-only file with explicit fsync, atomic
// replacement of small files (write a temporary, fsync, rename, fsync the folder), and one error
// type that names the file and the system's reason. A sweep never leaves a half-written table
// under a final name: it grows `results.csv.partial` and renames it when complete.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vacts::io {

/// An input/output failure: what() is "PATH: WHAT: REASON" (e.g. "out/results.csv.partial:
/// cannot write: No space left on device").
class IoError : public std::runtime_error {
 public:
  IoError(const std::filesystem::path& path, const std::string& what, int error_number);
  [[nodiscard]] int error_number() const { return errno_; }

 private:
  int errno_;
};

/// A file written by appending, through a POSIX descriptor (no stdio buffering: the callers
/// already write whole chunks).
class AppendFile {
 public:
  /// Creates or empties `path`.
  static AppendFile create(const std::filesystem::path& path);
  /// Opens an existing `path`, cuts it to `size` bytes (discarding anything written after the
  /// last checkpoint) and positions at its end. Throws IoError if it is shorter than `size`.
  static AppendFile reopen_at(const std::filesystem::path& path, std::uint64_t size);

  AppendFile(AppendFile&& other) noexcept;
  AppendFile& operator=(AppendFile&& other) noexcept;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile();

  /// Writes all of `bytes` (retrying short writes and EINTR); throws IoError (e.g. ENOSPC, or
  /// a failure of a background fdatasync, below).
  ///
  /// Every kBackgroundSyncBytes written, a thread of this file's own runs fdatasync on it while
  /// the caller goes on: sync() then waits only for what was written since. On a virtual disk an
  /// fdatasync costs about 0.5 ms per MB written before it, whether or not the kernel had written
  /// those pages back already (measured here: 140 ms for a 230 MB table, the million workload's),
  /// so without it the sweep's serial output stage waited that long at its last checkpoint and at
  /// every periodic one. The thread is started only once a file passes that size.
  void write(std::string_view bytes);
  /// Forces written data to the device (fdatasync); waits for a background one in progress
  /// first, and reports its failure if it had one (the kernel reports a write-back error to one
  /// fdatasync only).
  void sync();
  /// The bytes after which write() hands an fdatasync to the background thread (16 MiB).
  static constexpr std::uint64_t kBackgroundSyncBytes = std::uint64_t{16} << 20;
  /// Closes, reporting a failure as IoError.
  void close();
  /// Bytes in the file (what was there plus what was written).
  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  AppendFile(std::filesystem::path path, int fd, std::uint64_t size);
  void stop_background();
  struct Background;  // the thread, and what it was asked to sync (src/io/files.cpp)
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::uint64_t requested_ = 0;  ///< size_ when a background fdatasync was last requested
  std::unique_ptr<Background> background_;
};

/// Replaces `path` by `contents` atomically: readers see the old file or the new one, never a
/// mix, even after a crash (write `path.tmp`, fsync, rename, fsync the folder).
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

/// Renames `from` to `to` (same folder) and makes the rename durable.
void rename_durable(const std::filesystem::path& from, const std::filesystem::path& to);

/// fsync of a folder, so that creations and renames in it survive a crash.
void sync_directory(const std::filesystem::path& dir);

/// Reads a file, or its first `max_bytes` bytes; throws IoError.
std::string read_file(const std::filesystem::path& path,
                      std::size_t max_bytes = static_cast<std::size_t>(-1));

/// Creates `dir` (and parents) and checks that a file can be created in it; throws IoError with
/// a clear reason otherwise ("cannot create folder", "folder is not writable").
void ensure_writable_directory(const std::filesystem::path& dir);

}  // namespace vacts::io
