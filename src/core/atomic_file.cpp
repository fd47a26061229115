#include "uavnav/core/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "uavnav/core/error.hpp"

namespace uavnav {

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
    const bool closed = std::fclose(file) == 0;
    if (written != content.size() || !flushed || !closed) {
      fs::remove(temp, ec);
      throw InputError("cannot write '" + path + "' (disk full?)");
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw InputError("cannot rename '" + temp.string() + "' to '" + path + "': " + ec.message());
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError("error while reading '" + path + "'");
  return buffer.str();
}

}  // namespace uavnav
