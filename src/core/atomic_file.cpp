#include "uavnav/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "uavnav/core/error.hpp"

namespace uavnav {

namespace {

// Flushes a file or directory to stable storage; false on failure.
bool sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

std::string size_text(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MiB";
  }
  return std::to_string(bytes) + " bytes";
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) {
    throw InputError("cannot create directory '" + target.parent_path().string() +
                     "': " + ec.message());
  }
  // Same directory as the target, so that rename() is atomic on POSIX file systems.
  fs::path temp = target;
  // Unique per process and call, so that concurrent writers (threads, MPI ranks) never share.
  static std::atomic<unsigned long long> counter{0};
  temp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  {
    std::FILE* file = std::fopen(temp.c_str(), "wb");
    if (file == nullptr) {
      throw InputError("cannot write '" + temp.string() + "': " + std::strerror(errno));
    }
    const std::size_t written = std::fwrite(content.data(), 1, content.size(), file);
    const bool flushed = std::fflush(file) == 0;
    // Data on disk before the rename makes it visible: a crash leaves the old file or the
    // whole new one.
    const bool synced = flushed && ::fsync(::fileno(file)) == 0;
    const int err = errno;
    const bool closed = std::fclose(file) == 0;
    if (written != content.size() || !flushed || !synced || !closed) {
      fs::remove(temp, ec);
      // The path was writable: the disk refused the bytes, which is no input error.
      throw RunError("cannot write '" + path + "': " + std::strerror(err ? err : EIO) +
                     " (disk full?); nothing was replaced");
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw RunError("cannot rename '" + temp.string() + "' to '" + path + "': " + ec.message());
  }
  // The rename itself is durable once the directory is synced (best effort: some file
  // systems refuse fsync on directories).
  (void)sync_path(target.has_parent_path() ? target.parent_path().string() : ".", true);
}

std::string read_file(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below anyway.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError("cannot read '" + path + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw InputError("cannot read '" + path + "': " + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw InputError("cannot read '" + path + "': it is " + kind + ", not a regular file");
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw InputError("cannot read '" + path + "': it is " +
                     size_text(static_cast<std::size_t>(st.st_size)) + ", more than the " +
                     size_text(max_bytes) + " allowed for this input");
  }
  std::string out;
  out.resize(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  // Read at most the size seen (and one byte more, to notice a file that grows).
  while (true) {
    if (done == out.size()) {
      if (out.size() > max_bytes) break;
      out.resize(out.size() + 1);
    }
    const ssize_t n = ::read(fd, out.data() + done, out.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw InputError("error while reading '" + path + "': " + std::strerror(err));
    }
    if (n == 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  out.resize(done);
  if (out.size() > max_bytes) {
    throw InputError("cannot read '" + path + "': it grew past the " + size_text(max_bytes) +
                     " allowed for this input");
  }
  return out;
}

DirectoryLock::DirectoryLock(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw ConfigError("--out '" + dir + "' exists and is not a directory");
  }
  if (fs::is_symlink(fs::symlink_status(dir, ec)) && !fs::exists(dir, ec)) {
    throw ConfigError("--out '" + dir + "' is a symbolic link to '" +
                      fs::read_symlink(dir, ec).string() +
                      "', which does not exist; create that directory or choose another --out");
  }
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError("--out '" + dir + "': cannot create the directory: " + ec.message());
  const std::string path = (fs::path(dir) / ".uavnav.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw ConfigError("--out '" + dir + "' is not writable: " + std::strerror(errno));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      throw ConfigError("--out '" + dir +
                        "' is in use by another uavnav run (it holds .uavnav.lock); wait for "
                        "it to finish or choose another directory");
    }
    throw ConfigError("--out '" + dir + "': cannot lock: " + std::strerror(err));
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

int remove_stale_temp_files(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  int removed = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.find(".tmp.") == std::string::npos || !it->is_regular_file(ec)) continue;
    std::error_code ignored;
    if (fs::remove(it->path(), ignored)) ++removed;
  }
  return removed;
}

}  // namespace uavnav
