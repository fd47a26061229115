// FNV-1a 64: a fast, stable, non-cryptographic hash of bytes, used for job keys, job-file
// checksums, model-file checksums and graph fingerprints. One definition for all of them.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace uavnav {

constexpr std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

// 16 lower-case hex digits.
inline std::string hex16(std::uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[i] = kDigits[v & 0xF];
  return s;
}

}  // namespace uavnav
