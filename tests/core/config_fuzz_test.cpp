// Deterministic fuzzing of the configuration readers: every input either yields a config that
// passes validate_config (and round-trips) or a ConfigError with a message; nothing else.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/experiments/config_io.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "support/trials.hpp"

namespace uavnav {
namespace {

const std::vector<std::string> kTokens = {"nan",
                                          "-nan",
                                          "+nan",
                                          "inf",
                                          "+inf",
                                          "-inf",
                                          "1e308",
                                          "-1e308",
                                          "1e-308",
                                          "4.9e-324",
                                          "1e999",
                                          "0",
                                          "-0",
                                          "+0",
                                          "-0.0",
                                          "0.0",
                                          "1",
                                          "-1",
                                          "2",
                                          "3",
                                          "4",
                                          "6",
                                          "14",
                                          "100",
                                          "0.5",
                                          "0.7",
                                          "1.5",
                                          "350",
                                          "2.5e3",
                                          "9223372036854775807",
                                          "-9223372036854775808",
                                          "99999999999999999999",
                                          "0x10",
                                          "0o7",
                                          "0b101",
                                          "1_000",
                                          "1__0",
                                          "\"\"",
                                          "\"rich\"",
                                          "\"paper\"",
                                          "\"adam\"",
                                          "'sgd'",
                                          "\"mse\"",
                                          "\"huber\"",
                                          "true",
                                          "false",
                                          "[]",
                                          "[1, 2]",
                                          "{}",
                                          "{a = 1}",
                                          "1979-05-27",
                                          "07:32:00",
                                          "1979-05-27T07:32:00Z",
                                          "\"\\u0000\"",
                                          "\"\xff\"",
                                          "",
                                          "=",
                                          "[",
                                          "]",
                                          "\"",
                                          "#",
                                          "'''",
                                          "\"\"\"",
                                          "\n",
                                          "[scenario]",
                                          "[[agent]]",
                                          "a.b.c",
                                          "\\",
                                          "\t"};

std::string random_token(Rng& rng) {
  if (rng.uniform() < 0.15) {
    // A random double or integer over many magnitudes.
    const double magnitude = std::pow(10.0, rng.uniform(-12.0, 14.0));
    const double v = (rng.uniform() < 0.2 ? -1.0 : 1.0) * magnitude;
    return rng.uniform() < 0.5 ? std::to_string(v) : std::to_string(static_cast<long long>(v));
  }
  return kTokens[rng.uniform_int(static_cast<std::uint32_t>(kTokens.size()))];
}

std::string random_name(Rng& rng) {
  const auto& schema = config_schema();
  if (rng.uniform() < 0.5) {
    const std::string& key = schema[rng.uniform_int(static_cast<std::uint32_t>(schema.size()))].key;
    return rng.uniform() < 0.5 ? key.substr(key.find('.') + 1) : key;
  }
  std::string name;
  const int len = 1 + static_cast<int>(rng.uniform_int(12));
  for (int i = 0; i < len; ++i) name += static_cast<char>(rng.uniform_int(256));
  return name;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

std::string mutate(const std::string& base, Rng& rng) {
  std::string text = base;
  const int mutations = 1 + static_cast<int>(rng.uniform_int(3));
  for (int m = 0; m < mutations; ++m) {
    std::vector<std::string> lines = split_lines(text);
    const auto pick_line = [&]() -> std::size_t {
      return lines.empty() ? 0 : rng.uniform_int(static_cast<std::uint32_t>(lines.size()));
    };
    switch (rng.uniform_int(7)) {
      case 0: {  // flip a few bytes
        const int flips = 1 + static_cast<int>(rng.uniform_int(4));
        for (int f = 0; f < flips && !text.empty(); ++f) {
          text[rng.uniform_int(static_cast<std::uint32_t>(text.size()))] =
              static_cast<char>(rng.uniform_int(256));
        }
        continue;
      }
      case 1:  // truncate
        text.resize(rng.uniform_int(static_cast<std::uint32_t>(text.size() + 1)));
        continue;
      case 2: {  // replace the value of a key line
        const std::size_t i = pick_line();
        if (i < lines.size()) {
          const std::size_t eq = lines[i].find(" = ");
          if (eq != std::string::npos) lines[i] = lines[i].substr(0, eq + 3) + random_token(rng);
        }
        break;
      }
      case 3: {  // insert a random key line
        const std::size_t i = pick_line();
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(std::min(i, lines.size())),
                     random_name(rng) + " = " + random_token(rng));
        break;
      }
      case 4: {  // delete a line
        const std::size_t i = pick_line();
        if (i < lines.size()) lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
        break;
      }
      case 5: {  // duplicate a line
        const std::size_t i = pick_line();
        if (i < lines.size())
          lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
        break;
      }
      default: {  // rename the key of a line
        const std::size_t i = pick_line();
        if (i < lines.size()) {
          const std::size_t eq = lines[i].find(" = ");
          if (eq != std::string::npos) lines[i] = random_name(rng) + lines[i].substr(eq);
        }
        break;
      }
    }
    text = join_lines(lines);
  }
  return text;
}

struct Tally {
  int valid = 0;
  int refused = 0;
};

// Runs `f`, which returns a Config; classifies the outcome, failing on anything but a valid
// config or a ConfigError.
template <typename F>
void classify(F&& f, const std::string& input, Tally& tally) {
  try {
    const Config c = f();
    EXPECT_NO_THROW(validate_config(c)) << input;
    EXPECT_TRUE(config_from_toml(config_to_toml(c)) == c) << input;
    ++tally.valid;
  } catch (const ConfigError& e) {
    EXPECT_GT(std::string(e.what()).size(), 10u) << input;
    ++tally.refused;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception " << e.what() << " for input:\n" << input;
  } catch (...) {
    ADD_FAILURE() << "unexpected non-standard exception for input:\n" << input;
  }
}

TEST(ConfigFuzz, MutatedTomlParsesOrFailsCleanly) {
  Rng rng(0xC0FFEE);
  const std::string base = config_to_toml(Config{});
  Tally tally;
  for (int trial = 0; trial < test_support::trials(4000); ++trial) {
    const std::string text = mutate(base, rng);
    classify([&] { return config_from_toml(text, "fuzz.toml"); }, text, tally);
    if (testing::Test::HasFailure()) break;  // one report is enough
  }
  // Both outcomes occur, or the mutations do not exercise the reader.
  EXPECT_GT(tally.valid, test_support::trials(200));
  EXPECT_GT(tally.refused, test_support::trials(1000));
}

TEST(ConfigFuzz, RandomOverridesApplyOrFailCleanly) {
  Rng rng(42);
  Tally tally;
  for (int trial = 0; trial < test_support::trials(4000); ++trial) {
    std::vector<std::string> overrides;
    const int n = 1 + static_cast<int>(rng.uniform_int(3));
    for (int k = 0; k < n; ++k) {
      std::string assignment = random_name(rng);
      if (rng.uniform() < 0.95) assignment += "=";
      assignment += random_token(rng);
      overrides.push_back(assignment);
    }
    std::string shown;
    for (const std::string& o : overrides) shown += "--set '" + o + "' ";
    classify([&] { return make_config("", overrides); }, shown, tally);
    if (testing::Test::HasFailure()) break;
  }
  EXPECT_GT(tally.valid, test_support::trials(20));
  EXPECT_GT(tally.refused, test_support::trials(1000));
}

nlohmann::json random_json_value(Rng& rng) {
  switch (rng.uniform_int(9)) {
    case 0:
      return rng.uniform(-1e6, 1e6);
    case 1:
      return static_cast<std::int64_t>(rng.next_u64());
    case 2:
      return rng.next_u64();
    case 3:
      return static_cast<int>(rng.uniform_int(20));
    case 4:
      return rng.uniform();
    case 5:
      return random_token(rng);
    case 6:
      return nullptr;
    case 7:
      return nlohmann::json::array({1, 2});
    default:
      return rng.uniform() < 0.5;
  }
}

TEST(ConfigFuzz, RandomJsonLoadsOrFailsCleanly) {
  Rng rng(7);
  Tally tally;
  for (int trial = 0; trial < test_support::trials(3000); ++trial) {
    nlohmann::json j = config_to_json(Config{});
    const int n = 1 + static_cast<int>(rng.uniform_int(3));
    for (int k = 0; k < n; ++k) {
      const std::string key = random_name(rng);
      const std::size_t dot = key.find('.');
      if (dot != std::string::npos && rng.uniform() < 0.8) {
        j[key.substr(0, dot)][key.substr(dot + 1)] = random_json_value(rng);
      } else if (rng.uniform() < 0.5) {
        j["scenario"][key] = random_json_value(rng);
      } else {
        j[key] = random_json_value(rng);
      }
    }
    const std::string shown = j.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
    classify([&] { return config_from_json(j); }, shown, tally);
    if (testing::Test::HasFailure()) break;
  }
  EXPECT_GT(tally.valid, test_support::trials(20));
  EXPECT_GT(tally.refused, test_support::trials(1000));
}

}  // namespace
}  // namespace uavnav
