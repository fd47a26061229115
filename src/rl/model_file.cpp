#include "uavnav/rl/model_file.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/hash.hpp"

namespace uavnav::rl {

namespace {

nlohmann::json meta_header(const ModelMeta& meta, const std::string& kind) {
  return {{"format", "uavnav-dqn"},
          {"format_version", kModelFormatVersion},
          {"kind", kind},
          {"algo", meta.algo},
          {"network",
           {{"layer_sizes", meta.layer_sizes},
            {"hidden_activation", "relu"},
            {"output_activation", "linear"},
            {"dtype", "f32"},
            {"parameter_order", "per layer l: W_l (out x in, column-major), then b_l"}}},
          {"observation_size", meta.layer_sizes.front()},
          {"num_actions", meta.layer_sizes.back()},
          {"layout", meta.layout},
          {"seed", meta.seed},
          {"episodes", meta.episodes},
          {"config_toml", meta.config_toml}};
}

ModelMeta read_meta(const ModelFileReader& r, const std::string& kind) {
  if (r.get_string("format") != "uavnav-dqn") r.fail("not a uavnav-dqn file");
  if (r.get_string("kind") != kind) {
    r.fail("is a " + r.get_string("kind") + " file, expected a " + kind);
  }
  ModelMeta meta;
  meta.algo = r.get_string("algo");
  (void)parse_algo(meta.algo);
  const auto& h = r.header();
  const auto& net = h.contains("network") ? h["network"] : nlohmann::json();
  if (!net.is_object() || !net.contains("layer_sizes") || !net["layer_sizes"].is_array()) {
    r.fail("header has no network.layer_sizes");
  }
  for (const auto& s : net["layer_sizes"]) {
    if (!s.is_number_unsigned() || s.get<std::int64_t>() < 1 || s.get<std::int64_t>() > 65536) {
      r.fail("bad network.layer_sizes");
    }
    meta.layer_sizes.push_back(s.get<int>());
  }
  if (meta.layer_sizes.size() < 2) r.fail("network.layer_sizes needs at least 2 entries");
  if (r.get_int("observation_size") != meta.layer_sizes.front() ||
      r.get_int("num_actions") != meta.layer_sizes.back()) {
    r.fail("observation_size / num_actions disagree with network.layer_sizes");
  }
  meta.layout = h.contains("layout") ? h["layout"] : nlohmann::json::object();
  meta.config_toml = r.get_string("config_toml");
  meta.seed = r.get_uint("seed");
  meta.episodes = r.get_int("episodes");
  return meta;
}

std::span<const float> as_span(const Eigen::VectorXf& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}
std::span<const float> as_span(const Eigen::MatrixXf& m) {
  return {m.data(), static_cast<std::size_t>(m.size())};
}

template <typename Dst>
void copy_into(const std::vector<float>& src, Dst& dst) {
  std::memcpy(dst.data(), src.data(), src.size() * sizeof(float));
}

bool all_finite(const std::vector<float>& values) {
  return std::all_of(values.begin(), values.end(), [](float x) { return std::isfinite(x); });
}

// The first `n` entries of a vector or of a column-major matrix's storage.
std::span<const float> head(std::span<const float> all, std::int64_t n) {
  return all.first(static_cast<std::size_t>(n));
}

}  // namespace

void save_model(const std::string& path, const Mlp& net, const ModelMeta& meta) {
  ModelFileWriter w(meta_header(meta, "model"));
  w.add_f32("theta", as_span(net.params()));
  w.write(path);
}

LoadedModel load_model(const std::string& path) {
  const ModelFileReader r = ModelFileReader::open(path);
  ModelMeta meta = read_meta(r, "model");
  Mlp net(meta.layer_sizes);
  const auto theta = r.f32("theta", net.num_params());
  if (!all_finite(theta)) r.fail("the weights hold NaN or infinity (training diverged?)");
  copy_into(theta, net.params());
  return {std::move(meta), std::move(net)};
}

void save_checkpoint(const std::string& path, const DqnAgent& agent, const ModelMeta& meta,
                     std::int64_t next_episode, const std::string& extra) {
  nlohmann::json h = meta_header(meta, "checkpoint");
  const auto& opt = agent.optimizer().state();
  const auto& mem = agent.memory();
  h["next_episode"] = next_episode;
  h["env_steps"] = agent.env_steps();
  h["updates"] = agent.updates();
  h["optimizer_steps"] = opt.steps;
  // Only the filled slots: the ring fills 0..size-1 before it wraps, so they are a prefix.
  h["replay"] = {{"capacity", mem.capacity()},
                 {"size", mem.size()},
                 {"next", mem.next_index()},
                 {"stored", "filled"}};
  if (mem.kept() > 0) h["replay"]["kept"] = mem.kept();  // the demonstrations
  h["extra"] = extra;
  const std::int64_t filled = mem.size();
  const std::int64_t obs = mem.obs_size();
  ModelFileWriter w(std::move(h));
  w.add_f32("theta", as_span(agent.online().params()));
  w.add_f32("theta_target", as_span(agent.target().params()));
  w.add_f32("optimizer_m", as_span(opt.m));
  w.add_f32("optimizer_v", as_span(opt.v));
  w.add_f32("replay_obs", head(as_span(mem.obs()), obs * filled));
  w.add_f32("replay_next_obs", head(as_span(mem.next_obs()), obs * filled));
  const std::vector<std::int32_t> actions(mem.actions().begin(), mem.actions().begin() + filled);
  w.add_i32("replay_actions", actions);
  w.add_f32("replay_rewards", head(as_span(mem.rewards()), filled));
  w.add_f32("replay_next_values", head(as_span(mem.next_values()), filled));
  w.add_u8("replay_done",
           std::span<const std::uint8_t>(mem.done()).first(static_cast<std::size_t>(filled)));
  w.add_u8("replay_next_masks", std::span<const std::uint8_t>(mem.next_masks())
                                    .first(static_cast<std::size_t>(filled * mem.num_actions())));
  if (agent.config().expert_label_rate > 0.0) {  // labels beyond the kept demonstrations
    const std::vector<std::int32_t> experts(mem.experts().begin(), mem.experts().begin() + filled);
    w.add_i32("replay_experts", experts);
  }
  if (mem.prioritized()) {
    std::vector<float> priorities(static_cast<std::size_t>(filled));
    for (int i = 0; i < filled; ++i) priorities[i] = mem.priority_at(i);
    priorities.push_back(mem.max_priority());  // the running maximum, last
    w.add_f32("replay_priorities", priorities);
  }
  w.write(path);
}

CheckpointInfo load_checkpoint(const std::string& path, DqnAgent& agent) {
  const ModelFileReader r = ModelFileReader::open(path);
  CheckpointInfo info{read_meta(r, "checkpoint"), r.get_int("next_episode"), ""};
  if (info.meta.algo != algo_name(agent.algo())) {
    r.fail("checkpoint of algo '" + info.meta.algo + "', this run is '" + algo_name(agent.algo()) +
           "'");
  }
  if (info.meta.layer_sizes != agent.online().layer_sizes()) {
    r.fail("checkpoint network shape differs from this run's");
  }
  const auto& h = r.header();
  if (!h.contains("replay") || !h["replay"].is_object()) r.fail("no replay section");
  auto& mem = agent.memory();
  const auto& rep = h["replay"];
  if (rep.value("capacity", -1) != mem.capacity()) {
    r.fail("checkpoint replay capacity differs from this run's");
  }
  const auto n = agent.online().num_params();
  const int size = rep.value("size", -1);
  const int next = rep.value("next", -1);
  const int kept = rep.value("kept", 0);  // the demonstrations; absent before they existed
  if (size < 0 || size > mem.capacity() || next < 0 || next >= mem.capacity() || kept < 0 ||
      kept > size || kept >= mem.capacity() ||
      (kept > 0 && size == mem.capacity() && next < kept)) {
    r.fail("bad replay position");
  }
  // Version 0.2 stores the filled slots only; older checkpoints the whole capacity.
  const bool filled_only = rep.value("stored", std::string()) == "filled";
  const std::int64_t cap = filled_only ? size : mem.capacity();
  const std::int64_t obs = mem.obs_size();
  // Read everything first, so that a bad file leaves the agent untouched.
  const auto theta = r.f32("theta", n);
  const auto theta_target = r.f32("theta_target", n);
  auto& opt = agent.optimizer().state();
  const auto m = r.f32("optimizer_m", opt.m.size());
  const auto v = r.f32("optimizer_v", opt.v.size());
  const auto rs_obs = r.f32("replay_obs", obs * cap);
  const auto rs_next = r.f32("replay_next_obs", obs * cap);
  const auto rs_actions = r.i32("replay_actions", cap);
  const auto rs_rewards = r.f32("replay_rewards", cap);
  const auto rs_values = r.f32("replay_next_values", cap);
  const auto rs_done = r.u8("replay_done", cap);
  const auto rs_masks = r.u8("replay_next_masks", cap * mem.num_actions());
  // The expert's action per slot: stored with labels; else a demonstration's own action.
  std::vector<std::int32_t> rs_experts;
  if (r.has_block("replay_experts")) {
    rs_experts = r.i32("replay_experts", cap);
    for (const auto e : rs_experts) {
      if (e < -1 || e >= mem.num_actions()) r.fail("replay expert action out of range");
    }
  } else {
    rs_experts.assign(static_cast<std::size_t>(cap), -1);
    for (int i = 0; i < kept && i < cap; ++i) rs_experts[i] = rs_actions[i];
  }
  std::vector<float> rs_priorities;
  if (mem.prioritized()) {
    if (!filled_only) r.fail("a prioritized memory needs a checkpoint of version 0.2 or later");
    rs_priorities = r.f32("replay_priorities", cap + 1);
    for (const float p : rs_priorities) {
      if (!(p > 0.0f) || !std::isfinite(p)) r.fail("replay priority not finite and > 0");
    }
  }
  if (!all_finite(theta) || !all_finite(theta_target) || !all_finite(m) || !all_finite(v)) {
    r.fail("the weights or optimiser state hold NaN or infinity (training diverged?)");
  }
  for (const auto a : rs_actions) {
    if (a < 0 || a >= mem.num_actions()) r.fail("replay action out of range");
  }
  const std::int64_t opt_steps = r.get_int("optimizer_steps");
  const std::int64_t env_steps = r.get_int("env_steps");
  const std::int64_t updates = r.get_int("updates");
  if (opt_steps < 0 || env_steps < 0 || updates < 0 || info.next_episode < 0) {
    r.fail("negative counters");
  }
  if (h.contains("extra") && h["extra"].is_string()) info.extra = h["extra"].get<std::string>();

  copy_into(theta, agent.online().params());
  copy_into(theta_target, agent.target().params());
  copy_into(m, opt.m);
  copy_into(v, opt.v);
  opt.steps = opt_steps;
  opt.beta1_pow = 1.0;
  opt.beta2_pow = 1.0;
  for (std::int64_t t = 0; t < opt_steps && agent.optimizer().kind() == OptimizerKind::kAdam;
       ++t) {  // the same products as Optimizer::step, so the same bits
    opt.beta1_pow *= Optimizer::kBeta1;
    opt.beta2_pow *= Optimizer::kBeta2;
  }
  copy_into(rs_obs, mem.obs());
  copy_into(rs_next, mem.next_obs());
  std::copy(rs_actions.begin(), rs_actions.end(), mem.actions().begin());
  copy_into(rs_rewards, mem.rewards());
  copy_into(rs_values, mem.next_values());
  std::copy(rs_done.begin(), rs_done.end(), mem.done().begin());
  std::copy(rs_masks.begin(), rs_masks.end(), mem.next_masks().begin());
  std::copy(rs_experts.begin(), rs_experts.end(), mem.experts().begin());
  mem.set_position(size, next, kept);
  if (mem.prioritized()) {
    mem.restore_priorities(
        std::span<const float>(rs_priorities).first(static_cast<std::size_t>(size)),
        rs_priorities.back());
  }
  agent.set_counters(env_steps, updates);
  return info;
}

}  // namespace uavnav::rl
