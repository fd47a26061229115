// Results are written to a temporary file in the same directory and renamed into place, so
// that a reader never sees a half-written file, whatever interrupts the writer.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>


namespace uavnav {

// Writes `content` to `path` atomically (temp file, flush, fsync, rename, fsync of the
// directory). Throws InputError with the path and the reason on failure; the destination is
// then left as it was and the temp file removed.
void write_file_atomic(const std::string& path, std::string_view content);

// The largest input file read_file accepts unless told otherwise (model checkpoints with a
// large replay memory are the biggest legitimate inputs).
inline constexpr std::size_t kMaxInputBytes = std::size_t{1} << 30;

// Reads a whole regular file of at most max_bytes. Throws InputError naming the path and
// what is wrong: missing, a directory, not a regular file (a FIFO, a device such as
// /dev/zero: refused without reading, so it never blocks or grows), or too large.
std::string read_file(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

// An exclusive lock on an output directory (flock on DIR/.uavnav.lock), held for the life of
// the object, so that two runs never write into one directory. The directory is created if
// needed. Throws ConfigError naming the directory when another process holds the lock, and
// when DIR is not a directory or cannot be written.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// Removes the temp files that write_file_atomic leaves behind when a writer is killed
// (`*.tmp.<pid>.<n>` in `dir`). Call only while holding the directory's lock. Returns how many.
int remove_stale_temp_files(const std::string& dir);

}  // namespace uavnav
