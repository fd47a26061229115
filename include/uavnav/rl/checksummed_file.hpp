// The checksummed container of uavnav's model and checkpoint files (docs/agents.md, "Model
// file format"): magic, version, a JSON header, typed little-endian blocks, an FNV-1a 64
// checksum. It knows nothing of networks; model_file.hpp lays a DQN out in it.
//
//   offset  size  field
//   0       8     magic "UAVNAVQN"
//   8       4     format version, u32 little-endian (1)
//   12      4     header length H, u32 LE
//   16      8     payload length N, u64 LE
//   24      H     header: UTF-8 JSON (for a DQN, model_file.hpp: format, kind, algo, network shape,
//   observation and
//                 action layout, training config as TOML, seed, episodes, list of blocks)
//   24+H    N     payload: the blocks listed in the header, in order, each a packed
//                 little-endian array of its type (f32, i32, u8), no padding
//   24+H+N  8     FNV-1a 64 checksum of bytes [0, 24+H+N), u64 LE
//
// A reader checks, in order: size, magic, version, lengths against the file size,
// checksum, JSON, and each block's name, type and count against what it expects. Any
// failure throws InputError naming the file and what is wrong; nothing is half-loaded.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavnav/core/hash.hpp"

namespace uavnav::rl {

inline constexpr std::string_view kModelMagic = "UAVNAVQN";
inline constexpr std::uint32_t kModelFormatVersion = 1;

using uavnav::fnv1a64;  // the file checksum (core/hash.hpp)

// Builds a file: header fields plus typed blocks.
class ModelFileWriter {
 public:
  explicit ModelFileWriter(nlohmann::json header) : header_(std::move(header)) {}
  void add_f32(const std::string& name, std::span<const float> values);
  void add_i32(const std::string& name, std::span<const std::int32_t> values);
  void add_u8(const std::string& name, std::span<const std::uint8_t> values);
  std::string bytes() const;
  // Atomic: a temporary file in the same directory, then rename.
  void write(const std::string& path) const;

 private:
  nlohmann::json header_;
  nlohmann::json blocks_ = nlohmann::json::array();
  std::string payload_;
};

// Parses and verifies a whole file; throws InputError (with `source` in the message).
class ModelFileReader {
 public:
  ModelFileReader(std::string bytes, std::string source);
  static ModelFileReader open(const std::string& path);

  const nlohmann::json& header() const { return header_; }
  const std::string& source() const { return source_; }
  bool has_block(const std::string& name) const;
  // The block `name`; throws InputError if it is missing, of another type, or (when
  // expected_count >= 0) of another length.
  std::vector<float> f32(const std::string& name, std::int64_t expected_count = -1) const;
  std::vector<std::int32_t> i32(const std::string& name, std::int64_t expected_count = -1) const;
  std::vector<std::uint8_t> u8(const std::string& name, std::int64_t expected_count = -1) const;
  // Header field accessors that throw InputError when absent or mistyped.
  std::int64_t get_int(const std::string& key) const;
  std::uint64_t get_uint(const std::string& key) const;
  std::string get_string(const std::string& key) const;
  [[noreturn]] void fail(const std::string& what) const;

 private:
  struct BlockRef {
    std::string type;
    std::int64_t count = 0;
    std::size_t offset = 0;  // in bytes_
  };
  const BlockRef& block(const std::string& name, const std::string& type,
                        std::int64_t expected_count) const;
  std::string bytes_;
  std::string source_;
  nlohmann::json header_;
  std::vector<std::pair<std::string, BlockRef>> blocks_;
};

}  // namespace uavnav::rl
