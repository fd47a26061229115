// The DQN layout of a model or checkpoint file (docs/agents.md, "Model file format"): the
// header fields (format "uavnav-dqn", kind, algo, network shape, observation and action
// layout, training config, seed, episodes) and the blocks of each kind, in the checksummed
// container of checksummed_file.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "uavnav/rl/checksummed_file.hpp"
#include "uavnav/rl/dqn.hpp"

namespace uavnav::rl {

// What a model says about itself besides its weights.
struct ModelMeta {
  std::string algo;              // "dqn-replay" | "dqn"
  std::vector<int> layer_sizes;  // {obs, hidden..., actions}
  nlohmann::json layout;         // observation and action layout (from the environment)
  std::string config_toml;       // the full config it was trained with
  std::uint64_t seed = 0;        // training seed (also the scenario graph's seed)
  std::int64_t episodes = 0;     // training episodes done
};

// kind "model": the online network theta (what testing uses, Alg. 1 step 3).
void save_model(const std::string& path, const Mlp& net, const ModelMeta& meta);
struct LoadedModel {
  ModelMeta meta;
  Mlp net;
};
LoadedModel load_model(const std::string& path);

// kind "checkpoint": everything training needs to go on exactly: theta, theta^-, the
// optimiser state, the replay memory with its ring position and cached values, counters,
// the next episode and `extra` (e.g. the training log so far).
void save_checkpoint(const std::string& path, const DqnAgent& agent, const ModelMeta& meta,
                     std::int64_t next_episode, const std::string& extra);
struct CheckpointInfo {
  ModelMeta meta;
  std::int64_t next_episode = 0;
  std::string extra;
};
// Restores `agent` (made with the same algo, config and shape) from a checkpoint.
CheckpointInfo load_checkpoint(const std::string& path, DqnAgent& agent);

}  // namespace uavnav::rl
