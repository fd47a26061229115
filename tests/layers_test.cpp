// The layers of docs/architecture.md, checked on the sources: a file of layer L includes
// uavnav headers of L and of the layers below it only, and rl sees the environment only
// through its interface (env/game.hpp, env/policy.hpp). The per-layer CMake targets make a
// wrong call fail to link; this makes a wrong include fail the suite.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

namespace uavnav {
namespace {

namespace fs = std::filesystem;

const std::map<std::string, std::set<std::string>> kAllowed = {
    {"core", {"core"}},
    {"channel", {"core", "channel"}},
    {"energy", {"core", "energy"}},
    {"scenario", {"core", "scenario"}},
    {"env", {"core", "channel", "energy", "scenario", "env"}},
    {"rl", {"core", "env", "rl"}},
    {"experiments", {"core", "channel", "energy", "scenario", "env", "rl", "experiments"}},
};

TEST(Layers, IncludesPointDown) {
  const fs::path root(UAVNAV_SOURCE_DIR);
  const std::regex include_re(R"re(#include\s+"uavnav/([a-z]+)/([a-z_]+\.hpp)")re");
  int files = 0;
  for (const auto& [layer, allowed] : kAllowed) {
    for (const fs::path& dir : {root / "src" / layer, root / "include" / "uavnav" / layer}) {
      ASSERT_TRUE(fs::is_directory(dir)) << dir;
      for (const auto& entry : fs::directory_iterator(dir)) {
        std::ifstream in(entry.path());
        ++files;
        int line_no = 0;
        for (std::string line; std::getline(in, line);) {
          ++line_no;
          std::smatch m;
          if (!std::regex_search(line, m, include_re)) continue;
          const std::string target = m[1], header = m[2];
          EXPECT_TRUE(allowed.count(target) > 0)
              << entry.path().string() << ":" << line_no << ": layer " << layer
              << " includes uavnav/" << target << "/" << header;
          if (layer == "rl" && target == "env") {
            EXPECT_TRUE(header == "game.hpp" || header == "policy.hpp")
                << entry.path().string() << ":" << line_no
                << ": rl sees the environment only through env/game.hpp and env/policy.hpp";
          }
        }
      }
    }
  }
  EXPECT_GT(files, 50);
}

// The check itself must bite: a line that breaks the rule is recognised.
TEST(Layers, TheRuleRecognisesAWrongInclude) {
  const std::regex include_re(R"re(#include\s+"uavnav/([a-z]+)/([a-z_]+\.hpp)")re");
  std::smatch m;
  const std::string line = "#include \"uavnav/experiments/train.hpp\"";
  ASSERT_TRUE(std::regex_search(line, m, include_re));
  EXPECT_EQ(kAllowed.at("env").count(m[1]), 0u);
}

}  // namespace
}  // namespace uavnav
