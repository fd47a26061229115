// The model file format: round trips, and refusal of corrupt, truncated, foreign and
// mismatched files with InputError (never a crash); checkpoints resume exactly.
#include "uavnav/rl/model_file.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "toy_game.hpp"
#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/rl/trainer.hpp"

namespace uavnav::rl {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("uavnav_rl_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

ModelMeta meta_for(const Mlp& net) {
  ModelMeta meta;
  meta.algo = "dqn-replay";
  meta.layer_sizes = net.layer_sizes();
  meta.layout = {{"kind", "toy"}};
  meta.config_toml = "[agent]\ngamma = 0.7\n";
  meta.seed = 18446744073709551615ULL;
  meta.episodes = 3;
  return meta;
}

std::string expect_input_error(const std::string& path) {
  try {
    load_model(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

TEST(ModelFile, RoundTripIsExact) {
  const auto dir = temp_dir("roundtrip");
  Mlp net({5, 8, 9});
  net.initialise(3, Init::kHe);
  const std::string path = (dir / "m.uavnav").string();
  save_model(path, net, meta_for(net));
  const LoadedModel loaded = load_model(path);
  EXPECT_EQ(loaded.net.params(), net.params());
  EXPECT_EQ(loaded.meta.layer_sizes, net.layer_sizes());
  EXPECT_EQ(loaded.meta.algo, "dqn-replay");
  EXPECT_EQ(loaded.meta.seed, 18446744073709551615ULL);
  EXPECT_EQ(loaded.meta.episodes, 3);
  EXPECT_EQ(loaded.meta.config_toml, "[agent]\ngamma = 0.7\n");
  EXPECT_EQ(loaded.meta.layout["kind"], "toy");
  // Saving again gives the same bytes; no temporary file is left behind.
  const std::string path2 = (dir / "m2.uavnav").string();
  save_model(path2, loaded.net, loaded.meta);
  EXPECT_EQ(read_file(path), read_file(path2));
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2);
}

TEST(ModelFile, RefusesCorruptTruncatedAndForeignFiles) {
  const auto dir = temp_dir("corrupt");
  Mlp net({5, 8, 9});
  net.initialise(3, Init::kHe);
  const std::string good = (dir / "good.uavnav").string();
  save_model(good, net, meta_for(net));
  const std::string bytes = read_file(good);
  auto variant = [&](const std::string& name, const std::string& content) {
    const std::string p = (dir / name).string();
    write_file_atomic(p, content);
    return expect_input_error(p);
  };
  // Every single flipped byte is caught (by the checksum, or earlier checks).
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x5a);
    EXPECT_THROW(ModelFileReader(bad, "flip"), InputError) << "byte " << i;
  }
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 1;
  EXPECT_NE(variant("flip1.uavnav", flipped).find("checksum"), std::string::npos);
  for (const std::size_t len :
       {std::size_t{0}, std::size_t{10}, std::size_t{30}, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_FALSE(variant("trunc.uavnav", bytes.substr(0, len)).empty()) << len;
  }
  EXPECT_NE(variant("trunc2.uavnav", bytes.substr(0, bytes.size() - 9)).find("truncated"),
            std::string::npos);
  EXPECT_NE(variant("magic.uavnav", "NOTAMODEL" + bytes.substr(9)).find("magic"),
            std::string::npos);
  EXPECT_NE(
      variant("text.uavnav", "[scenario]\nnum_points = 14\n" + std::string(40, ' ')).find("magic"),
      std::string::npos);
  std::string v2 = bytes;
  v2[8] = 2;
  EXPECT_NE(variant("v2.uavnav", v2).find("version 2"), std::string::npos);
  EXPECT_NE(expect_input_error((dir / "missing.uavnav").string()).find("missing"),
            std::string::npos);
}

TEST(ModelFile, RefusesAWellFormedFileWithTheWrongKindOrBlocks) {
  const auto dir = temp_dir("kind");
  nlohmann::json h = {{"format", "uavnav-dqn"}, {"kind", "model"},
                      {"algo", "dqn"},          {"network", {{"layer_sizes", {2, 3}}}},
                      {"observation_size", 2},  {"num_actions", 3},
                      {"config_toml", ""},      {"seed", 1u},
                      {"episodes", 0}};
  ModelFileWriter w(h);
  const float few[4] = {1, 2, 3, 4};
  w.add_f32("theta", few);  // a 2 -> 3 net has 9 parameters
  const std::string p = (dir / "short.uavnav").string();
  w.write(p);
  EXPECT_NE(expect_input_error(p).find("expected 9"), std::string::npos);
  h["kind"] = "checkpoint";
  ModelFileWriter w2(h);
  w2.add_f32("theta", few);
  w2.write(p);
  EXPECT_NE(expect_input_error(p).find("expected a model"), std::string::npos);
}

TEST(ModelFile, CheckpointResumeEqualsAnUninterruptedRun) {
  const auto dir = temp_dir("checkpoint");
  testing::ToyGame game;
  AgentConfig c;
  c.learn_start_steps = 30;
  c.target_sync_steps = 17;
  c.epsilon_decay_episodes = 10;
  for (const Algo algo : {Algo::kDqnReplay, Algo::kDqn}) {
    const int obs = game.observation_size(), na = game.num_distinct_actions();
    DqnAgent straight(algo, c, obs, na, 5);
    Trainer t1(game, straight, 5);
    for (int e = 0; e < 8; ++e) t1.run_episode(e);

    DqnAgent first(algo, c, obs, na, 5);
    Trainer t2(game, first, 5);
    for (int e = 0; e < 4; ++e) t2.run_episode(e);
    const std::string path = (dir / "ck.uavnav").string();
    ModelMeta meta = meta_for(first.online());
    meta.algo = algo_name(algo);
    save_checkpoint(path, first, meta, 4, "log so far");

    DqnAgent resumed(algo, c, obs, na, 5);
    const CheckpointInfo info = load_checkpoint(path, resumed);
    EXPECT_EQ(info.next_episode, 4);
    EXPECT_EQ(info.extra, "log so far");
    Trainer t3(game, resumed, 5);
    for (int e = 4; e < 8; ++e) t3.run_episode(e);
    EXPECT_EQ(resumed.online().params(), straight.online().params()) << algo_name(algo);
    EXPECT_EQ(resumed.target().params(), straight.target().params());
    EXPECT_EQ(resumed.updates(), straight.updates());

    // A checkpoint of another shape or algo is refused, and leaves the agent untouched.
    DqnAgent other(algo, c, obs + 1, na, 5);
    const Eigen::VectorXf before = other.online().params();
    EXPECT_THROW(load_checkpoint(path, other), InputError);
    EXPECT_EQ(other.online().params(), before);
    DqnAgent other_algo(algo == Algo::kDqn ? Algo::kDqnReplay : Algo::kDqn, c, obs, na, 5);
    EXPECT_THROW(load_checkpoint(path, other_algo), InputError);
    EXPECT_THROW(load_model(path), InputError);  // a checkpoint is not a model
  }
}

}  // namespace
}  // namespace uavnav::rl
