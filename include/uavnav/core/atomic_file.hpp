// Results are written to a temporary file in the same directory and renamed into place, so
// that a reader never sees a half-written file, whatever interrupts the writer.
#pragma once

#include <string>
#include <string_view>

namespace uavnav {

// Writes `content` to `path` atomically (temp file, flush, rename). Throws InputError with
// the path and the reason on failure; the destination is then left as it was.
void write_file_atomic(const std::string& path, std::string_view content);

// Reads a whole file; throws InputError naming the path when it cannot.
std::string read_file(const std::string& path);

}  // namespace uavnav
