#include "vacts/io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <system_error>
#include <thread>
#include <utility>

namespace vacts::io {

namespace fs = std::filesystem;

IoError::IoError(const fs::path& path, const std::string& what, int error_number)
    : std::runtime_error(
          path.string() + ": " + what +
          (error_number != 0 ? std::string(": ") + std::strerror(error_number) : std::string())),
      errno_(error_number) {}

/// The background fdatasync of an AppendFile (AppendFile::write): one request at a time; a
/// request made while one runs is served after it.
struct AppendFile::Background {
  explicit Background(int descriptor) : fd(descriptor), thread([this] { run(); }) {}
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  ~Background() {
    {
      const std::lock_guard<std::mutex> lock(m);
      quit = true;
    }
    cv.notify_all();
    thread.join();
  }
  void request() {
    {
      const std::lock_guard<std::mutex> lock(m);
      wanted = true;
    }
    cv.notify_all();
  }
  /// Waits for a sync in progress; returns the first failure so far (an errno, or 0).
  int settle() {
    std::unique_lock<std::mutex> lock(m);
    wanted = false;  // the caller's own fdatasync covers it
    cv.wait(lock, [this] { return !busy; });
    return error;
  }
  [[nodiscard]] int failure() {
    const std::lock_guard<std::mutex> lock(m);
    return error;
  }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(m);
    for (;;) {
      cv.wait(lock, [this] { return wanted || quit; });
      if (quit) return;
      wanted = false;
      busy = true;
      lock.unlock();
      const int e = ::fdatasync(fd) != 0 ? errno : 0;
      lock.lock();
      busy = false;
      if (error == 0) error = e;
      cv.notify_all();
    }
  }
  int fd;
  std::mutex m;
  std::condition_variable cv;
  bool wanted = false, busy = false, quit = false;
  int error = 0;
  std::thread thread;  // last: started once the members above are initialised
};

AppendFile::AppendFile(fs::path path, int fd, std::uint64_t size)
    : path_(std::move(path)), fd_(fd), size_(size), requested_(size) {}

AppendFile AppendFile::create(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path, "cannot create", errno);
  return AppendFile(path, fd, 0);
}

AppendFile AppendFile::reopen_at(const fs::path& path, std::uint64_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(path, "cannot open", errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw IoError(path, "cannot stat", e);
  }
  if (static_cast<std::uint64_t>(st.st_size) < size) {
    ::close(fd);
    throw IoError(path,
                  "is shorter (" + std::to_string(st.st_size) + " bytes) than its checkpoint (" +
                      std::to_string(size) + " bytes): it was changed or truncated",
                  0);
  }
  if (::ftruncate(fd, static_cast<off_t>(size)) != 0 ||
      ::lseek(fd, static_cast<off_t>(size), SEEK_SET) < 0) {
    const int e = errno;
    ::close(fd);
    throw IoError(path, "cannot truncate to its checkpoint", e);
  }
  return AppendFile(path, fd, size);
}

AppendFile::AppendFile(AppendFile&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      size_(other.size_),
      requested_(other.requested_),
      background_(std::move(other.background_)) {}

AppendFile& AppendFile::operator=(AppendFile&& other) noexcept {
  if (this != &other) {
    stop_background();
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
    requested_ = other.requested_;
    background_ = std::move(other.background_);
  }
  return *this;
}

AppendFile::~AppendFile() {
  stop_background();
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::stop_background() {
  background_.reset();
}

void AppendFile::write(std::string_view bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;  // a signal (SIGINT: stop requested) is not a failure
      throw IoError(path_, "cannot write", errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
    size_ += static_cast<std::uint64_t>(n);
  }
  if (size_ - requested_ >= kBackgroundSyncBytes) {
    requested_ = size_;
    if (!background_) {
      try {
        background_ = std::make_unique<Background>(fd_);
      } catch (const std::system_error&) {
        return;  // no thread to be had (a process limit): sync() does it all, as before
      }
    } else if (const int e = background_->failure(); e != 0) {
      throw IoError(path_, "cannot sync", e);
    }
    background_->request();
  }
}

void AppendFile::sync() {
  const int earlier = background_ ? background_->settle() : 0;
  if (::fdatasync(fd_) != 0) throw IoError(path_, "cannot sync", errno);
  if (earlier != 0) throw IoError(path_, "cannot sync", earlier);
}

void AppendFile::close() {
  stop_background();
  if (fd_ < 0) return;
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) throw IoError(path_, "cannot close", errno);
}

void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw IoError(dir, "cannot open folder", errno);
  // Some file systems refuse fsync on folders (EINVAL): their renames are durable anyway.
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int e = errno;
    ::close(fd);
    throw IoError(dir, "cannot sync folder", e);
  }
  ::close(fd);
}

void write_file_atomic(const fs::path& path, std::string_view contents) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    AppendFile f = AppendFile::create(tmp);
    try {
      f.write(contents);
      f.sync();
      f.close();
    } catch (...) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
  }
  rename_durable(tmp, path);
}

void rename_durable(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0)
    throw IoError(to, "cannot rename " + from.string() + " to it", errno);
  sync_directory(to.parent_path());
}

std::string read_file(const fs::path& path, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(path, "cannot open", errno);
  std::string out;
  char buf[65536];
  while (out.size() < max_bytes) {
    const ssize_t n = ::read(fd, buf, std::min(sizeof buf, max_bytes - out.size()));
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw IoError(path, "cannot read", e);
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

void ensure_writable_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir, "cannot create folder", ec.value());
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "is not a folder", 0);
  // access(W_OK) is not enough (read-only mounts, ACLs): try to create a file.
  const fs::path probe = dir / ".vacts-write-test";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(dir, "folder is not writable", errno);
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace vacts::io
