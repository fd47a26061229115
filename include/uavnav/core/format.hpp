// Number formatting shared by every output that must read back exactly.
#pragma once

#include <charconv>
#include <string>

namespace uavnav {

// The shortest text that reads back to the same double (std::to_chars): "0.7", "14",
// "1e-05". CSVs, job keys, playthroughs and axis values use it.
inline std::string shortest_double(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace uavnav
