#include "uavnav/rl/checksummed_file.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <span>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"

namespace uavnav::rl {

static_assert(std::endian::native == std::endian::little,
              "the model format is little-endian; add byte swapping for this host");

namespace {

constexpr std::size_t kFixedHeader = 24;  // magic, version, H, N
constexpr std::size_t kChecksumSize = 8;

template <typename T>
void append_raw(std::string& out, const T& value) {
  char buf[sizeof(T)];
  std::memcpy(buf, &value, sizeof(T));
  out.append(buf, sizeof(T));
}

template <typename T>
T read_raw(const std::string& bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

std::size_t type_size(const std::string& type) {
  if (type == "f32" || type == "i32") return 4;
  if (type == "u8") return 1;
  return 0;
}

}  // namespace

void ModelFileWriter::add_f32(const std::string& name, std::span<const float> values) {
  blocks_.push_back({{"name", name}, {"type", "f32"}, {"count", values.size()}});
  payload_.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
}

void ModelFileWriter::add_i32(const std::string& name, std::span<const std::int32_t> values) {
  blocks_.push_back({{"name", name}, {"type", "i32"}, {"count", values.size()}});
  payload_.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
}

void ModelFileWriter::add_u8(const std::string& name, std::span<const std::uint8_t> values) {
  blocks_.push_back({{"name", name}, {"type", "u8"}, {"count", values.size()}});
  payload_.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
}

std::string ModelFileWriter::bytes() const {
  nlohmann::json header = header_;
  header["blocks"] = blocks_;
  const std::string text = header.dump(1);
  std::string out(kModelMagic);
  append_raw(out, kModelFormatVersion);
  append_raw(out, static_cast<std::uint32_t>(text.size()));
  append_raw(out, static_cast<std::uint64_t>(payload_.size()));
  out += text;
  out += payload_;
  append_raw(out, fnv1a64(out));
  return out;
}

void ModelFileWriter::write(const std::string& path) const { write_file_atomic(path, bytes()); }

void ModelFileReader::fail(const std::string& what) const {
  throw InputError("model file '" + source_ + "': " + what);
}

ModelFileReader ModelFileReader::open(const std::string& path) {
  return ModelFileReader(read_file(path), path);
}

ModelFileReader::ModelFileReader(std::string bytes, std::string source)
    : bytes_(std::move(bytes)), source_(std::move(source)) {
  const std::size_t size = bytes_.size();
  if (size < kFixedHeader + kChecksumSize) {
    fail("too short (" + std::to_string(size) + " bytes): not a uavnav model, or truncated");
  }
  if (std::string_view(bytes_).substr(0, kModelMagic.size()) != kModelMagic) {
    fail("bad magic: not a uavnav model file");
  }
  const auto version = read_raw<std::uint32_t>(bytes_, 8);
  if (version != kModelFormatVersion) {
    fail("format version " + std::to_string(version) + ", this build reads version " +
         std::to_string(kModelFormatVersion));
  }
  const auto header_len = read_raw<std::uint32_t>(bytes_, 12);
  const auto payload_len = read_raw<std::uint64_t>(bytes_, 16);
  if (payload_len > size || header_len > size ||
      kFixedHeader + header_len + payload_len + kChecksumSize != size) {
    fail("truncated or extended: " + std::to_string(size) + " bytes, the header says " +
         std::to_string(kFixedHeader + static_cast<std::uint64_t>(header_len) + payload_len +
                        kChecksumSize));
  }
  const std::size_t body = size - kChecksumSize;
  if (fnv1a64(std::string_view(bytes_).substr(0, body)) != read_raw<std::uint64_t>(bytes_, body)) {
    fail("checksum mismatch: the file is corrupt");
  }
  try {
    header_ = nlohmann::json::parse(bytes_.substr(kFixedHeader, header_len));
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("bad header JSON: ") + e.what());
  }
  if (!header_.is_object() || !header_.contains("blocks") || !header_["blocks"].is_array()) {
    fail("header has no block list");
  }
  std::size_t offset = kFixedHeader + header_len;
  for (const auto& b : header_["blocks"]) {
    if (!b.is_object() || !b.contains("name") || !b["name"].is_string() || !b.contains("type") ||
        !b["type"].is_string() || !b.contains("count") || !b["count"].is_number_unsigned()) {
      fail("malformed block entry in the header");
    }
    BlockRef ref{b["type"].get<std::string>(), b["count"].get<std::int64_t>(), offset};
    const std::size_t elem = type_size(ref.type);
    if (elem == 0) fail("block '" + b["name"].get<std::string>() + "' has unknown type");
    const std::uint64_t len = static_cast<std::uint64_t>(ref.count) * elem;
    if (ref.count < 0 || len > body - offset) fail("blocks overrun the payload");
    offset += len;
    blocks_.emplace_back(b["name"].get<std::string>(), ref);
  }
  if (offset != body) fail("blocks do not fill the payload");
}

bool ModelFileReader::has_block(const std::string& name) const {
  for (const auto& [n, ref] : blocks_) {
    if (n == name) return true;
  }
  return false;
}

const ModelFileReader::BlockRef& ModelFileReader::block(const std::string& name,
                                                        const std::string& type,
                                                        std::int64_t expected_count) const {
  for (const auto& [n, ref] : blocks_) {
    if (n != name) continue;
    if (ref.type != type) fail("block '" + name + "' is " + ref.type + ", expected " + type);
    if (expected_count >= 0 && ref.count != expected_count) {
      fail("block '" + name + "' has " + std::to_string(ref.count) + " values, expected " +
           std::to_string(expected_count));
    }
    return ref;
  }
  fail("missing block '" + name + "'");
}

std::vector<float> ModelFileReader::f32(const std::string& name, std::int64_t count) const {
  const auto& ref = block(name, "f32", count);
  std::vector<float> out(static_cast<std::size_t>(ref.count));
  std::memcpy(out.data(), bytes_.data() + ref.offset, out.size() * sizeof(float));
  return out;
}

std::vector<std::int32_t> ModelFileReader::i32(const std::string& name, std::int64_t count) const {
  const auto& ref = block(name, "i32", count);
  std::vector<std::int32_t> out(static_cast<std::size_t>(ref.count));
  std::memcpy(out.data(), bytes_.data() + ref.offset, out.size() * sizeof(std::int32_t));
  return out;
}

std::vector<std::uint8_t> ModelFileReader::u8(const std::string& name, std::int64_t count) const {
  const auto& ref = block(name, "u8", count);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(ref.count));
  std::memcpy(out.data(), bytes_.data() + ref.offset, out.size());
  return out;
}

std::int64_t ModelFileReader::get_int(const std::string& key) const {
  if (!header_.contains(key) || !header_[key].is_number_integer()) {
    fail("header field '" + key + "' missing or not an integer");
  }
  return header_[key].get<std::int64_t>();
}

std::uint64_t ModelFileReader::get_uint(const std::string& key) const {
  if (!header_.contains(key) || !header_[key].is_number_unsigned()) {
    fail("header field '" + key + "' missing or not an unsigned integer");
  }
  return header_[key].get<std::uint64_t>();
}

std::string ModelFileReader::get_string(const std::string& key) const {
  if (!header_.contains(key) || !header_[key].is_string()) {
    fail("header field '" + key + "' missing or not a string");
  }
  return header_[key].get<std::string>();
}

}  // namespace uavnav::rl
