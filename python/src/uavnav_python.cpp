// The Python bindings (docs/python.md): their own layer on top of uavnav::uavnav. The C++
// core never includes pybind11. Python-facing semantics (Gymnasium names, autoreset) live in
// python/uavnav/*.py; this file exposes the stepping, batched and without a copy per env.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "uavnav/channel/units.hpp"
#include "uavnav/core/config.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/core/stats.hpp"
#include "uavnav/env/invalid_moves.hpp"
#include "uavnav/env/metrics.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/experiments/agent_env.hpp"
#include "uavnav/experiments/config_io.hpp"
#include "uavnav/experiments/simulate.hpp"
#include "uavnav/experiments/train.hpp"
#include "uavnav/experiments/work_estimate.hpp"

namespace py = pybind11;

namespace uavnav::python {
namespace {

enum class ObsMode { kEnv, kAgent };
enum class MaskKind { kSafe, kValid };

ObsMode parse_obs_mode(const std::string& name) {
  if (name == "env") return ObsMode::kEnv;
  if (name == "agent") return ObsMode::kAgent;
  throw ConfigError("obs_mode = '" + name +
                    "': allowed values are 'env' (mdp.observation: rich or paper) and 'agent' "
                    "(the DQN agents' features, agent.features = moves)");
}

MaskKind parse_mask_kind(const std::string& name) {
  if (name == "safe") return MaskKind::kSafe;
  if (name == "valid") return MaskKind::kValid;
  throw ConfigError("mask = '" + name + "': allowed values are 'safe' and 'valid'");
}

// Episode k of environment `index` under base seed `seed`: the stream of `uavnav simulate
// --seed S` for index 0 (derive_seed(S, kTestEpisode, k)); index i shifts by i * 2^32.
std::uint64_t episode_seed(std::uint64_t seed, std::uint64_t index, std::uint64_t episode) {
  return derive_seed(seed, Stream::kTestEpisode, (index << 32) + episode);
}

// One environment of a scenario: its state, its episode counter, its observation mode.
struct Slot {
  std::unique_ptr<env::UavState> state;
  std::uint64_t base_seed = 0;
  std::uint64_t index = 0;
  std::uint64_t episode = 0;     // of the current episode
  std::uint64_t episode_id = 0;  // increases at every reset (policies reseed on a change)
  bool started = false;
  bool needs_reset = false;  // vector env: reset at the next step (Gymnasium next-step mode)
  // Set by reset_to_training_episode: the episode's seed, until the next reset.
  std::optional<std::uint64_t> training_seed;

  void reset(const env::UavGame& game, std::optional<std::uint64_t> seed) {
    training_seed.reset();
    if (seed) {
      base_seed = *seed;
      episode = 0;
    } else if (started) {
      ++episode;
    }
    started = true;
    ++episode_id;
    const std::uint64_t s = episode_seed(base_seed, index, episode);
    if (!state) {
      state = game.new_state(s);
    } else {
      game.reset(static_cast<env::State&>(*state), s);
    }
    needs_reset = false;
  }
  // Training episode `e` of run seed `run_seed`, as `uavnav train --seed` plays it
  // (derive_seed(run_seed, kTrainEpisode, e)); the test-episode counter is left as it was.
  void reset_to_training_episode(const env::UavGame& game, std::uint64_t run_seed,
                                 std::uint64_t e) {
    training_seed = derive_seed(run_seed, Stream::kTrainEpisode, e);
    // `started` stays: a later reset() plays the first test episode not yet played.
    ++episode_id;
    if (!state) {
      state = game.new_state(*training_seed);
    } else {
      game.reset(static_cast<env::State&>(*state), *training_seed);
    }
    needs_reset = false;
  }
  std::uint64_t current_episode_seed() const {
    return training_seed ? *training_seed : episode_seed(base_seed, index, episode);
  }
};

void write_observation(const env::UavState& state, ObsMode mode, float* out, int size) {
  const std::span<float> view(out, static_cast<std::size_t>(size));
  if (mode == ObsMode::kAgent) {
    env::agent_observation(state, env::AgentView{}, view);
  } else {
    state.observation(view);
  }
}

// numpy.uint64, looked up once (a lookup per step costs more than the rest of the info). Kept
// for the life of the process: no destructor runs after the interpreter is gone.
const py::object& numpy_uint64() {
  static const py::object* type = new py::object(py::module_::import("numpy").attr("uint64"));
  return *type;
}

// The single env's info keys, as interned Python strings made once (a key string built per
// step costs as much as its value).
enum InfoKey {
  k_slot,
  k_episode_seed,
  k_action_mask,
  k_safe_action_mask,
  k_ee_bit_per_j,
  k_normalised_ee,
  k_mean_aoi,
  k_uplink_bits,
  k_delivered_bits,
  k_energy_j,
  k_trajectory_violated,
  k_coverage_violated,
  k_energy_violated,
  k_aoi_violated,
  k_played_action,
  k_invalid_action,
  k_invalid_moves,
  kNumInfoKeys
};
const py::object& info_key(InfoKey key) {
  static const std::vector<py::object>* keys = [] {
    const char* names[kNumInfoKeys] = {"slot",
                                       "episode_seed",
                                       "action_mask",
                                       "safe_action_mask",
                                       "ee_bit_per_j",
                                       "normalised_ee",
                                       "mean_aoi",
                                       "uplink_bits",
                                       "delivered_bits",
                                       "energy_j",
                                       "trajectory_violated",
                                       "coverage_violated",
                                       "energy_violated",
                                       "aoi_violated",
                                       "played_action",
                                       "invalid_action",
                                       "invalid_moves"};
    auto* out = new std::vector<py::object>;
    for (const char* name : names)
      out->push_back(py::reinterpret_steal<py::object>(PyUnicode_InternFromString(name)));
    return out;
  }();
  return (*keys)[key];
}

// Masks are int8 (0/1), the dtype of Gymnasium's sample(mask=...); the core writes uint8.
using Mask = std::int8_t;

void write_mask(const env::UavState& state, MaskKind kind, Mask* out, int size) {
  const std::span<std::uint8_t> view(reinterpret_cast<std::uint8_t*>(out),
                                     static_cast<std::size_t>(size));
  if (kind == MaskKind::kSafe) {
    state.safe_actions_mask(view);
  } else {
    state.legal_actions_mask(view);
  }
}

py::dict metrics_dict(const env::EpisodeMetrics& m) {
  py::dict d;
  for (const env::MetricInfo& info : env::metric_infos()) d[info.name] = m.*(info.member);
  return d;
}

// The scenario every environment of a run shares: config, graph (from the run seed), sizes.
class Scenario {
 public:
  Scenario(const std::string& config_path, const std::vector<std::string>& overrides,
           std::uint64_t seed, const std::string& obs_mode,
           env::GainStorage storage = env::GainStorage::kTable)
      : game_(std::make_shared<env::UavGame>(make_config(config_path, overrides), seed, storage)),
        seed_(seed),
        mode_(parse_obs_mode(obs_mode)) {
    obs_size_ = mode_ == ObsMode::kAgent
                    ? env::agent_observation_size(*game_, env::Features::kMoves)
                    : game_->observation_size();
  }
  const env::UavGame& game() const { return *game_; }
  std::shared_ptr<const env::UavGame> game_ptr() const { return game_; }
  std::uint64_t seed() const { return seed_; }
  ObsMode mode() const { return mode_; }
  int obs_size() const { return obs_size_; }
  int num_actions() const { return game_->num_distinct_actions(); }
  const Config& config() const { return game_->config(); }

 private:
  std::shared_ptr<env::UavGame> game_;
  std::uint64_t seed_;
  ObsMode mode_;
  int obs_size_ = 0;
};

// A single environment (the Python class wraps it with Gymnasium's names).
class Env {
 public:
  Env(const std::string& config_path, const std::vector<std::string>& overrides, std::uint64_t seed,
      std::uint64_t index, const std::string& obs_mode)
      : scenario_(config_path, overrides, seed, obs_mode) {
    slot_.base_seed = seed;
    slot_.index = index;
  }

  py::array_t<float> reset(std::optional<std::uint64_t> seed) {
    slot_.reset(scenario_.game(), seed);
    return observation();
  }
  py::array_t<float> reset_to_training_episode(std::uint64_t e) {
    slot_.reset_to_training_episode(scenario_.game(), scenario_.seed(), e);
    return observation();
  }

  // (obs, reward, terminated, info) of one slot. An action outside the action space raises
  // ValueError; an invalid move of a UAV becomes stay (strict: raises instead).
  py::tuple step(std::int64_t action, bool strict) {
    const env::UavState& s = state();
    if (s.is_terminal()) throw std::invalid_argument("step: the episode is over; call reset()");
    const int num_actions = scenario_.num_actions();
    if (action < 0 || action >= num_actions) {
      throw std::invalid_argument("step: action = " + std::to_string(action) +
                                  ": outside the action space, allowed 0.." +
                                  std::to_string(num_actions - 1));
    }
    env::LegalisedAction played{static_cast<int>(action), 0};
    if (!s.is_legal(played.joint_action)) {
      if (strict) {
        throw std::invalid_argument("step: action = " + std::to_string(action) +
                                    " is not a valid joint action now (see info['action_mask']; "
                                    "invalid_action = 'raise')");
      }
      played = env::with_invalid_moves_as_stay(s, played.joint_action);
    }
    const double reward = slot_.state->apply_legal_action(played.joint_action);
    py::dict info = step_info();
    info[info_key(k_played_action)] = played.joint_action;
    info[info_key(k_invalid_action)] = played.invalid_moves > 0;
    info[info_key(k_invalid_moves)] = played.invalid_moves;
    return py::make_tuple(observation(), reward, s.is_terminal(), info);
  }

  py::array_t<float> observation() const {
    py::array_t<float> out(scenario_.obs_size());
    write_observation(state(), scenario_.mode(), out.mutable_data(), scenario_.obs_size());
    return out;
  }
  py::array_t<Mask> mask(const std::string& kind) const {
    py::array_t<Mask> out(scenario_.num_actions());
    write_mask(state(), parse_mask_kind(kind), out.mutable_data(), scenario_.num_actions());
    return out;
  }

  py::dict step_info() const {
    const env::UavState& s = state();
    py::dict info;
    info[info_key(k_slot)] = s.time_slot();
    // np.uint64: a Python int >= 2^63 does not fit the int64 arrays of Gymnasium's vector info.
    info[info_key(k_episode_seed)] = numpy_uint64()(slot_.current_episode_seed());
    info[info_key(k_action_mask)] = mask("valid");
    info[info_key(k_safe_action_mask)] = mask("safe");
    if (s.time_slot() > 0) {
      const env::StepRecord& r = s.last_step();
      info[info_key(k_ee_bit_per_j)] = r.ee_bit_per_j;
      info[info_key(k_normalised_ee)] = r.normalised_ee;
      info[info_key(k_mean_aoi)] = r.mean_normalised_aoi;
      info[info_key(k_uplink_bits)] = r.uplink_bits;
      info[info_key(k_delivered_bits)] = r.delivered_bits;
      info[info_key(k_energy_j)] = r.energy_j;
      info[info_key(k_trajectory_violated)] = r.trajectory_violated;
      info[info_key(k_coverage_violated)] = r.coverage_violated;
      info[info_key(k_energy_violated)] = r.energy_violated;
      info[info_key(k_aoi_violated)] = r.aoi_violated;
    }
    return info;
  }

  py::dict metrics() const { return metrics_dict(state().metrics()); }
  py::dict layout() const {
    const env::UavState& s = state();
    const auto& graph = scenario_.game().graph();
    py::list points, uavs, devices, links;
    for (const auto& p : graph.points) points.append(py::make_tuple(p.x_m, p.y_m));
    for (int p = 0; p < graph.num_points(); ++p)
      for (const auto& l : graph.adjacency[static_cast<std::size_t>(p)])
        if (p < l.to) links.append(py::make_tuple(p, l.to));
    for (int u = 0; u < s.num_uavs(); ++u) uavs.append(s.uav_point(u));
    for (const auto& d : s.layout().devices) devices.append(py::make_tuple(d.x_m, d.y_m));
    py::dict out;
    out["area_m"] = scenario_.config().scenario.area_m;
    out["points"] = points;
    out["links"] = links;
    out["uav_points"] = uavs;
    out["devices"] = devices;
    return out;
  }

  // Everything a reference implementation of one slot needs (bench/numpy_env.py): the
  // scenario's tables and the current episode's, as numpy arrays and numbers.
  py::dict tables() const {
    const env::UavState& s = state();
    const env::UavGame& g = scenario_.game();
    const Config& c = scenario_.config();
    const int U = g.num_uavs(), P = g.num_points(), M = g.moves_per_uav(), I = s.num_devices();
    const int C = g.num_speed_classes();
    py::array_t<int> move_target({P, M}), move_class({P, M});
    py::array_t<double> flight({C, C}), backhaul({P, U});
    for (int p = 0; p < P; ++p) {
      for (int m = 0; m < M; ++m) {
        move_target.mutable_at(p, m) = g.move_target(p, m);
        move_class.mutable_at(p, m) = g.move_speed_class(p, m);
      }
      for (int u = 0; u < U; ++u) backhaul.mutable_at(p, u) = g.backhaul_capacity_bps(p, u);
    }
    for (int a = 0; a < C; ++a)
      for (int b = 0; b < C; ++b) flight.mutable_at(a, b) = g.flight_energy_j(a, b);
    const auto gain = s.episode_gain_w();
    const auto cov = s.episode_in_coverage();
    const auto point = s.episode_device_point();
    py::dict d;
    d["num_uavs"] = U;
    d["num_points"] = P;
    d["num_devices"] = I;
    d["move_target"] = move_target;
    d["move_class"] = move_class;
    d["flight_energy_j"] = flight;
    d["backhaul_capacity_bps"] = backhaul;
    d["gain_w"] = py::array_t<double>({P, U, I}, gain.data());
    d["in_coverage"] = py::array_t<std::uint8_t>({P, I}, cov.data());
    d["device_point"] = py::array_t<int>(I, point.data());
    std::vector<int> starts(s.layout().uav_start_points.begin(), s.layout().uav_start_points.end());
    d["start_points"] = starts;
    d["slot_s"] = c.scenario.slot_s;
    d["horizon"] = c.scenario.horizon_slots;
    d["gen_bits"] = c.data.device_rate_bps * c.scenario.slot_s;
    d["cap_bits"] = c.data.device_buffer_bits;
    d["battery_j"] = c.propulsion.battery_j;
    d["noise_w"] = channel::dbm_to_w(c.uplink.noise_dbm);
    d["sinr_threshold"] = channel::db_to_ratio(c.uplink.sinr_threshold_db);
    d["subchannel_bandwidth_hz"] = I > 0 ? c.uplink.bandwidth_hz / I : 0.0;
    d["backhaul_tx_w"] = channel::dbm_to_w(c.backhaul.tx_power_dbm);
    d["alpha1"] = c.mdp.alpha1;
    d["aoi_ref_slots"] = c.mdp.aoi_ref_slots;
    d["aoi_threshold"] = c.mdp.aoi_threshold;
    d["ee_threshold"] = c.mdp.ee_threshold;
    d["coverage_penalty_per_point"] = c.mdp.coverage_penalty_per_point;
    d["ee_ref_bit_per_j"] = s.ee_ref_bit_per_j();
    return d;
  }

  const env::UavState& state() const {
    if (!slot_.state) throw std::logic_error("call reset() before using the environment");
    return *slot_.state;
  }
  const Scenario& scenario() const { return scenario_; }
  std::uint64_t episode_id() const { return slot_.episode_id; }
  std::uint64_t episode_seed_now() const { return slot_.current_episode_seed(); }

 private:
  Scenario scenario_;
  Slot slot_;
};

// Runs f(begin, end) over [0, n) split into `threads` contiguous chunks; the caller's thread
// takes the first. Results do not depend on the split: every environment is independent.
class Pool {
 public:
  explicit Pool(int threads) : threads_(std::max(1, threads)), start_(threads_), done_(threads_) {
    for (int w = 1; w < threads_; ++w) {
      try {
        workers_.emplace_back([this, w] {
          for (;;) {
            start_.arrive_and_wait();
            if (quit_) return;
            run_chunk(w);
            done_.arrive_and_wait();
          }
        });
      } catch (const std::system_error&) {
        // Go on with the threads that started (the results do not depend on the count): the
        // barriers stop waiting for the others, so nothing waits for a thread that never ran.
        for (int missing = w; missing < threads_; ++missing) {
          start_.arrive_and_drop();
          done_.arrive_and_drop();
        }
        threads_ = w;
        break;
      }
    }
  }
  ~Pool() {
    quit_ = true;
    if (threads_ > 1) start_.arrive_and_wait();
  }
  void run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& f) {
    n_ = n;
    task_ = &f;
    if (threads_ > 1) start_.arrive_and_wait();
    run_chunk(0);
    if (threads_ > 1) done_.arrive_and_wait();
  }
  int threads() const { return threads_; }

 private:
  void run_chunk(int w) {
    const std::size_t per = (n_ + threads_ - 1) / threads_;
    const std::size_t begin = std::min(n_, per * static_cast<std::size_t>(w));
    const std::size_t end = std::min(n_, begin + per);
    if (begin < end) (*task_)(begin, end);
  }
  int threads_;
  std::barrier<> start_, done_;
  std::vector<std::jthread> workers_;
  std::size_t n_ = 0;
  const std::function<void(std::size_t, std::size_t)>* task_ = nullptr;
  bool quit_ = false;
};

// Refuses a second thread into a VectorEnv call while one runs (the call releases the GIL):
// concurrent use is a clear error, never a data race.
class ExclusiveCall {
 public:
  ExclusiveCall(std::atomic<bool>& busy, const char* what) : busy_(busy) {
    if (busy_.exchange(true)) {
      throw std::runtime_error(std::string(what) +
                               ": this VectorEnv is in use by another thread; use one VectorEnv "
                               "per thread, or a lock around its calls");
    }
  }
  ~ExclusiveCall() { busy_ = false; }
  ExclusiveCall(const ExclusiveCall&) = delete;
  ExclusiveCall& operator=(const ExclusiveCall&) = delete;

 private:
  std::atomic<bool>& busy_;
};

// An array whose memory the env owns (a capsule is its base): numpy refuses to resize it in
// place ("it does not own its data"), so the pointers the env keeps stay valid whatever the
// caller does to the arrays it was given.
template <class T>
py::array_t<T> env_owned_array(std::vector<py::ssize_t> shape) {
  py::ssize_t n = 1;
  for (const py::ssize_t d : shape) n *= d;
  T* data = new T[static_cast<std::size_t>(std::max<py::ssize_t>(n, 1))]();
  const py::capsule owner(data, [](void* p) { delete[] static_cast<T*>(p); });
  return py::array_t<T>(shape, data, owner);
}

// The per-env quantities of a vector step, in Gymnasium's vector info format: one array per
// key, filled in place by every call (docs/python.md, "VectorEnv").
struct VectorInfo {
  explicit VectorInfo(py::ssize_t n)
      : present(env_owned_array<bool>({n})),
        has_step(env_owned_array<bool>({n})),
        slot(env_owned_array<std::int64_t>({n})),
        episode_seed(env_owned_array<std::uint64_t>({n})),
        played_action(env_owned_array<std::int64_t>({n})),
        invalid_action(env_owned_array<bool>({n})),
        invalid_moves(env_owned_array<std::int64_t>({n})),
        ee_bit_per_j(env_owned_array<double>({n})),
        normalised_ee(env_owned_array<double>({n})),
        mean_aoi(env_owned_array<double>({n})),
        uplink_bits(env_owned_array<double>({n})),
        delivered_bits(env_owned_array<double>({n})),
        energy_j(env_owned_array<double>({n})),
        trajectory_violated(env_owned_array<bool>({n})),
        coverage_violated(env_owned_array<bool>({n})),
        energy_violated(env_owned_array<bool>({n})),
        aoi_violated(env_owned_array<bool>({n})),
        row{present.mutable_data(),
            has_step.mutable_data(),
            slot.mutable_data(),
            episode_seed.mutable_data(),
            played_action.mutable_data(),
            invalid_action.mutable_data(),
            invalid_moves.mutable_data(),
            ee_bit_per_j.mutable_data(),
            normalised_ee.mutable_data(),
            mean_aoi.mutable_data(),
            uplink_bits.mutable_data(),
            delivered_bits.mutable_data(),
            energy_j.mutable_data(),
            trajectory_violated.mutable_data(),
            coverage_violated.mutable_data(),
            energy_violated.mutable_data(),
            aoi_violated.mutable_data()} {}
  py::array_t<bool> present;   // the env reports this call (a partial reset reports some)
  py::array_t<bool> has_step;  // the slot keys below exist: a step was played (slot >= 1)
  py::array_t<std::int64_t> slot;
  py::array_t<std::uint64_t> episode_seed;
  py::array_t<std::int64_t> played_action;
  py::array_t<bool> invalid_action;
  py::array_t<std::int64_t> invalid_moves;
  py::array_t<double> ee_bit_per_j, normalised_ee, mean_aoi, uplink_bits, delivered_bits, energy_j;
  py::array_t<bool> trajectory_violated, coverage_violated, energy_violated, aoi_violated;
  // The arrays' data, taken once with the GIL held (the arrays never reallocate).
  struct Row {
    bool *present, *has_step;
    std::int64_t* slot;
    std::uint64_t* episode_seed;
    std::int64_t* played_action;
    bool* invalid_action;
    std::int64_t* invalid_moves;
    double *ee_bit_per_j, *normalised_ee, *mean_aoi, *uplink_bits, *delivered_bits, *energy_j;
    bool *trajectory_violated, *coverage_violated, *energy_violated, *aoi_violated;
  } row;

  py::dict arrays() const {
    py::dict d;
    d["slot"] = slot;
    d["episode_seed"] = episode_seed;
    d["played_action"] = played_action;
    d["invalid_action"] = invalid_action;
    d["invalid_moves"] = invalid_moves;
    d["ee_bit_per_j"] = ee_bit_per_j;
    d["normalised_ee"] = normalised_ee;
    d["mean_aoi"] = mean_aoi;
    d["uplink_bits"] = uplink_bits;
    d["delivered_bits"] = delivered_bits;
    d["energy_j"] = energy_j;
    d["trajectory_violated"] = trajectory_violated;
    d["coverage_violated"] = coverage_violated;
    d["energy_violated"] = energy_violated;
    d["aoi_violated"] = aoi_violated;
    return d;
  }
};

// A request larger than the machine (Python's MemoryError, with the estimate and the key).
class MemoryLimit : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bytes per environment of a VectorEnv: its episode state (about 200 B per device with the
// on-demand gain storage; 16-20 KB measured at Table I's 100 devices) and its rows of the
// output arrays.
double vector_env_bytes_per_env(const Scenario& scenario) {
  const ScenarioConfig& c = scenario.config().scenario;
  const double devices = std::max(c.num_devices, c.num_devices_max);
  return 2048.0 + 200.0 * devices + 4.0 * scenario.obs_size() + scenario.num_actions() + 128.0;
}

// Refuses, before anything is allocated, a VectorEnv larger than the machine's memory: the
// estimate is named with the key to change (MemoryError), never a process killed midway.
void check_vector_env_memory(const Scenario& scenario, std::size_t num_envs) {
  const double need = vector_env_bytes_per_env(scenario) * static_cast<double>(num_envs);
  // The machine's memory, or the process's limit (ulimit -v, -d) where that is lower: past
  // it an allocation fails where no error can be raised cleanly any more.
  double have = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
                static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  for (const int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    struct rlimit limit {};
    if (::getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
      have = std::min(have, static_cast<double>(limit.rlim_cur));
  }
  if (have > 0 && need > 0.8 * have) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "num_envs = %zu: about %.1f GiB (%.0f KB per env), more than 80%% of the "
                  "%.1f GiB this process may use; use fewer envs (or fewer "
                  "scenario.num_devices)",
                  num_envs, need / 1073741824.0, vector_env_bytes_per_env(scenario) / 1024.0,
                  have / 1073741824.0);
    throw MemoryLimit(text);
  }
}

// Checked before anything is built: a bad count must not start threads first.
std::size_t checked_num_envs(int num_envs, int num_threads, const Scenario& scenario) {
  if (num_envs < 1 || num_envs > 1000000)
    throw ConfigError("num_envs = " + std::to_string(num_envs) + ": allowed 1..1000000");
  if (num_threads < 1 || num_threads > 1024)
    throw ConfigError("num_threads = " + std::to_string(num_threads) + ": allowed 1..1024");
  check_vector_env_memory(scenario, static_cast<std::size_t>(num_envs));
  return static_cast<std::size_t>(num_envs);
}

// N environments of one scenario stepped in C++ from one call (EnvPool-style). Env i is
// Env(config, seed, index = i). Autoreset: Gymnasium's next-step mode.
class VectorEnv {
 public:
  VectorEnv(int num_envs, const std::string& config_path, const std::vector<std::string>& overrides,
            std::uint64_t seed, int num_threads, const std::string& obs_mode,
            const std::string& mask, bool strict)
      // Many envs stepped in turn: small episodes with fast resets (the same numbers).
      : scenario_(config_path, overrides, seed, obs_mode, env::GainStorage::kOnDemand),
        mask_(parse_mask_kind(mask)),
        strict_(strict),
        slots_(checked_num_envs(num_envs, num_threads, scenario_)),
        pool_(num_threads),
        info_(static_cast<py::ssize_t>(num_envs)) {
    legal_moves_.resize(slots_.size() * static_cast<std::size_t>(scenario_.game().num_uavs()));
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      slots_[i].base_seed = seed;
      slots_[i].index = i;
    }
    // The output arrays are allocated once and refilled by every call (no allocation, and no
    // page faults of fresh large arrays, per step).
    const auto n = static_cast<py::ssize_t>(slots_.size());
    obs_ = env_owned_array<float>({n, static_cast<py::ssize_t>(scenario_.obs_size())});
    masks_ = env_owned_array<Mask>({n, static_cast<py::ssize_t>(scenario_.num_actions())});
    rewards_ = env_owned_array<double>({n});
    terminated_ = env_owned_array<bool>({n});
    truncated_ = env_owned_array<bool>({n});
  }

  std::size_t size() const { return slots_.size(); }

  // (obs [N, O], masks [N, A]). seeds: none (each env's next episode), one (the base seed of
  // every env) or N (env i's own base seed); reset_mask: only the envs marked (others keep
  // their episode and are not reported in info).
  py::tuple reset(const std::vector<std::uint64_t>& seeds, std::optional<py::array_t<bool>> mask) {
    const ExclusiveCall exclusive(busy_, "reset");
    if (seeds.size() > 1 && seeds.size() != slots_.size()) {
      throw std::invalid_argument("reset: seed has " + std::to_string(seeds.size()) +
                                  " entries; one per env (" + std::to_string(slots_.size()) +
                                  ") or a single int expected");
    }
    const bool* chosen = nullptr;
    if (mask) {
      if (mask->ndim() != 1 || static_cast<std::size_t>(mask->shape(0)) != slots_.size())
        throw std::invalid_argument("reset: options['reset_mask'] must have shape (" +
                                    std::to_string(slots_.size()) + ",)");
      chosen = mask->data();
    }
    if (!reset_done_ && chosen != nullptr &&
        std::any_of(chosen, chosen + slots_.size(), [](bool b) { return !b; })) {
      throw std::invalid_argument("reset: the first reset must reset every env (reset_mask)");
    }
    float* o = obs_.mutable_data();
    Mask* m = masks_.mutable_data();
    bool* present = info_.row.present;
    {
      py::gil_scoped_release release;
      pool_.run(slots_.size(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          present[i] = chosen == nullptr || chosen[i];
          if (!present[i]) continue;
          std::optional<std::uint64_t> seed;
          if (!seeds.empty()) seed = seeds.size() == 1 ? seeds[0] : seeds[i];
          slots_[i].reset(scenario_.game(), seed);
          fill(i, o, m);
          fill_info(i, env::LegalisedAction{}, false);
        }
      });
    }
    reset_done_ = true;
    return py::make_tuple(obs_, masks_);
  }

  // (obs, rewards, terminated, truncated, masks) for actions [N]. An action outside the
  // action space raises ValueError naming its index before any env steps; an invalid move of
  // a UAV becomes stay (strict: raises).
  py::tuple step(py::array_t<std::int64_t, py::array::c_style> actions) {
    const ExclusiveCall exclusive(busy_, "step");
    if (!reset_done_) throw std::logic_error("call reset() before step()");
    if (actions.ndim() != 1 || static_cast<std::size_t>(actions.shape(0)) != slots_.size()) {
      throw std::invalid_argument("step: actions must have shape (" +
                                  std::to_string(slots_.size()) + ",)");
    }
    // A copy: the checks and the steps then read the same values, whatever the caller's array
    // shares memory with (the env's own output buffers included).
    played_.assign(actions.data(), actions.data() + slots_.size());
    invalid_.assign(slots_.size(), 0);
    const int U = scenario_.game().num_uavs(), M = scenario_.game().moves_per_uav();
    const std::int64_t A = scenario_.num_actions();
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      if (slots_[i].needs_reset) continue;  // the action is ignored: this env resets
      const std::int64_t a = played_[i];
      if (a < 0 || a >= A) {
        throw std::invalid_argument(
            "step: actions[" + std::to_string(i) + "] = " + std::to_string(a) +
            ": outside the action space, allowed 0.." + std::to_string(A - 1));
      }
      // UavState::is_legal from the move counts fill() kept: this pass reads one small array
      // instead of every env's state (which the stepping pass then reads again).
      std::int64_t rest = a, place = 1, legal = a;
      int invalid = 0;
      for (int u = 0; u < U; ++u, rest /= M, place *= M) {
        const std::int64_t move = rest % M;
        if (move >= legal_moves_[i * static_cast<std::size_t>(U) + u]) {
          legal -= move * place;  // with_invalid_moves_as_stay, on the kept counts
          ++invalid;
        }
      }
      if (invalid > 0 && strict_) {
        throw std::invalid_argument("step: actions[" + std::to_string(i) +
                                    "] = " + std::to_string(a) +
                                    " is not a valid joint action now (invalid_action = 'raise')");
      }
      played_[i] = legal;
      invalid_[i] = invalid;
    }
    float* o = obs_.mutable_data();
    Mask* m = masks_.mutable_data();
    double* r = rewards_.mutable_data();
    bool* te = terminated_.mutable_data();
    bool* tr = truncated_.mutable_data();
    bool* present = info_.row.present;
    std::atomic<bool> any_reset{false};
    {
      py::gil_scoped_release release;
      pool_.run(slots_.size(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          Slot& s = slots_[i];
          if (s.needs_reset) any_reset.store(true, std::memory_order_relaxed);
          tr[i] = false;
          present[i] = true;
          const bool stepped = !s.needs_reset;
          if (s.needs_reset) {
            s.reset(scenario_.game(), std::nullopt);
            r[i] = 0.0;
            te[i] = false;
          } else {
            r[i] = s.state->apply_legal_action(static_cast<int>(played_[i]));  // checked above
            te[i] = s.state->is_terminal();
            s.needs_reset = te[i];
          }
          fill(i, o, m);
          fill_info(i, env::LegalisedAction{static_cast<int>(played_[i]), invalid_[i]}, stepped);
        }
      });
    }
    // all_stepped: every env played a step (none was autoreset), so info's slot keys are all
    // present; the Python side then skips a scan of the flags.
    return py::make_tuple(obs_, rewards_, terminated_, truncated_, masks_, !any_reset.load());
  }

  const Scenario& scenario() const { return scenario_; }
  py::dict metrics(std::size_t i) {
    const ExclusiveCall exclusive(busy_, "metrics");
    return metrics_dict(slot(i).state->metrics());
  }
  std::uint64_t episode_seed_of(std::size_t i) {
    const ExclusiveCall exclusive(busy_, "episode_seed");
    return slot(i).current_episode_seed();
  }
  int num_threads() const { return pool_.threads(); }
  // The info arrays (the same objects every call; refilled in place).
  py::dict info_arrays() const { return info_.arrays(); }
  const py::array_t<bool>& info_present() const { return info_.present; }
  const py::array_t<bool>& info_has_step() const { return info_.has_step; }

 private:
  const Slot& slot(std::size_t i) const {
    if (i >= slots_.size() || !slots_[i].state)
      throw std::out_of_range("env index " + std::to_string(i) + " out of range or not reset");
    return slots_[i];
  }
  void fill(std::size_t i, float* obs, Mask* masks) {
    const env::UavState& s = *slots_[i].state;
    const int O = scenario_.obs_size(), A = scenario_.num_actions(), U = s.num_uavs();
    for (int u = 0; u < U; ++u)
      legal_moves_[i * static_cast<std::size_t>(U) + u] = s.is_terminal() ? 0 : s.num_moves(u);
    write_observation(s, scenario_.mode(), obs + i * static_cast<std::size_t>(O), O);
    Mask* mask = masks + i * static_cast<std::size_t>(A);
    if (s.is_terminal()) {  // the next step resets it and ignores its action: allow stay
      std::fill(mask, mask + A, Mask{0});
      mask[0] = 1;
    } else {
      write_mask(s, mask_, mask, A);
    }
  }
  // Env i's info entries, as UavRelayEnv's info: the slot keys only after a step was played.
  void fill_info(std::size_t i, env::LegalisedAction played, bool stepped) {
    const Slot& slot = slots_[i];
    const env::UavState& s = *slot.state;
    VectorInfo::Row& row = info_.row;  // raw pointers: this runs without the GIL
    row.slot[i] = s.time_slot();
    // The seed changes only at a reset (and derive_seed is a hash: not once per step).
    if (!stepped) row.episode_seed[i] = slot.current_episode_seed();
    const bool has_step = stepped && s.time_slot() > 0;
    row.has_step[i] = has_step;
    row.played_action[i] = has_step ? played.joint_action : 0;
    row.invalid_action[i] = has_step && played.invalid_moves > 0;
    row.invalid_moves[i] = has_step ? played.invalid_moves : 0;
    const env::StepRecord* r = has_step ? &s.last_step() : nullptr;
    row.ee_bit_per_j[i] = r ? r->ee_bit_per_j : 0.0;
    row.normalised_ee[i] = r ? r->normalised_ee : 0.0;
    row.mean_aoi[i] = r ? r->mean_normalised_aoi : 0.0;
    row.uplink_bits[i] = r ? r->uplink_bits : 0.0;
    row.delivered_bits[i] = r ? r->delivered_bits : 0.0;
    row.energy_j[i] = r ? r->energy_j : 0.0;
    row.trajectory_violated[i] = r && r->trajectory_violated;
    row.coverage_violated[i] = r && r->coverage_violated;
    row.energy_violated[i] = r && r->energy_violated;
    row.aoi_violated[i] = r && r->aoi_violated;
  }

  Scenario scenario_;
  MaskKind mask_;
  bool strict_;
  std::vector<Slot> slots_;
  std::vector<int> legal_moves_;      // [i * num_uavs + u]: UavState::num_moves(u) of env i now
  std::vector<std::int64_t> played_;  // this step's actions, invalid moves made stay
  std::vector<int> invalid_;          // this step's count of invalid moves, per env
  Pool pool_;
  VectorInfo info_;
  bool reset_done_ = false;
  std::atomic<bool> busy_{false};  // a call is running (ExclusiveCall)
  py::array_t<float> obs_;
  py::array_t<Mask> masks_;
  py::array_t<double> rewards_;
  py::array_t<bool> terminated_, truncated_;
};

// A baseline, the planner, the oracle or a trained model, acting on an Env.
class Policy {
 public:
  Policy(const std::string& spec, const Env& env, int search_candidates)
      : game_(env.scenario().game_ptr()), policy_(experiments::make_policy(spec, *game_)) {
    name_ = policy_->name();
    // An episode that cannot finish is refused here, as by the commands (the estimate of a
    // long one goes to stderr).
    experiments::check_work(
        experiments::estimate_episode_work(game_->config(), spec, search_candidates), 1, std::cerr);
    if (search_candidates == 0) return;
    experiments::check_search_candidates(search_candidates, "search_candidates");
    if (!experiments::is_model_spec(spec)) {
      throw ConfigError("search_candidates = " + std::to_string(search_candidates) +
                        ": test-time search is for a trained model, and '" + spec +
                        "' is not a model directory");
    }
    policy_ = experiments::with_search(std::move(policy_), game_->config(), search_candidates);
    name_ = experiments::search_policy_name(name_, search_candidates);
  }
  int act(const Env& env) {
    if (&env.scenario().game() != game_.get())
      throw std::invalid_argument("policy: made for another environment");
    if (env.episode_id() != episode_id_) {
      policy_->begin_episode(env.episode_seed_now());
      episode_id_ = env.episode_id();
    }
    return policy_->select_action(env.state());
  }
  const std::string& name() const { return name_; }

 private:
  std::shared_ptr<const env::UavGame> game_;
  std::unique_ptr<env::Policy> policy_;
  std::string name_;
  std::uint64_t episode_id_ = 0;
};

py::dict simulate(const std::string& policy, int episodes, std::uint64_t seed,
                  const std::string& config_path, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& gap, int threads) {
  const Config config = make_config(config_path, overrides);
  experiments::SimulateReport report;
  {
    // The episodes run in C++ alone; other Python threads may run meanwhile.
    const py::gil_scoped_release release;
    report = experiments::simulate(config, policy, episodes, seed, gap, threads);
  }
  const py::module_ json = py::module_::import("json");
  return json.attr("loads")(experiments::simulate_report_json(report));
}

// Env steps/s of the C++ loop alone (random valid joint actions, resets included), for the
// Python benchmark's ratio, measured in the same process.
double cpp_steps_per_second(const std::string& config_path,
                            const std::vector<std::string>& overrides, std::uint64_t seed,
                            std::int64_t steps) {
  const Config config = make_config(config_path, overrides);
  const env::UavGame game(config, seed);
  auto state = game.new_state(derive_seed(seed, Stream::kTestEpisode, 0));
  Rng rng(derive_seed(seed, Stream::kPolicy));
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(game.num_distinct_actions()));
  std::vector<int> legal;
  std::uint64_t episode = 0;
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < steps; ++k) {
    if (state->is_terminal())
      game.reset(*state, derive_seed(seed, Stream::kTestEpisode, ++episode));
    state->legal_actions_mask(mask);
    legal.clear();
    for (std::size_t a = 0; a < mask.size(); ++a)
      if (mask[a]) legal.push_back(static_cast<int>(a));
    state->apply_action(legal[rng.uniform_int(static_cast<std::uint32_t>(legal.size()))]);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return static_cast<double>(steps) / s;
}

}  // namespace
}  // namespace uavnav::python

PYBIND11_MODULE(_uavnav, m) {
  using namespace uavnav::python;
  namespace u = uavnav;
  m.doc() = "uavnav's C++ core (docs/python.md); use the uavnav package, not this module";
  py::register_exception<u::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<u::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<MemoryLimit>(m, "MemoryLimitError", PyExc_MemoryError);

  py::class_<Env>(m, "Env")
      .def(py::init<const std::string&, const std::vector<std::string>&, std::uint64_t,
                    std::uint64_t, const std::string&>(),
           py::arg("config_path"), py::arg("overrides"), py::arg("seed"), py::arg("index"),
           py::arg("obs_mode"))
      .def("reset", &Env::reset, py::arg("seed") = std::nullopt)
      .def("reset_to_training_episode", &Env::reset_to_training_episode, py::arg("episode"))
      .def("step", &Env::step, py::arg("action"), py::arg("strict"))
      .def("observation", &Env::observation)
      .def("mask", &Env::mask, py::arg("kind") = "valid")
      .def("info", &Env::step_info)
      .def("metrics", &Env::metrics)
      .def("layout", &Env::layout)
      .def("tables", &Env::tables)
      .def_property_readonly("num_actions", [](const Env& e) { return e.scenario().num_actions(); })
      .def_property_readonly("obs_size", [](const Env& e) { return e.scenario().obs_size(); })
      .def_property_readonly("num_uavs",
                             [](const Env& e) { return e.scenario().game().num_uavs(); })
      .def_property_readonly("moves_per_uav",
                             [](const Env& e) { return e.scenario().game().moves_per_uav(); })
      .def_property_readonly("horizon",
                             [](const Env& e) { return e.scenario().game().horizon_slots(); })
      .def_property_readonly("slot", [](const Env& e) { return e.state().time_slot(); })
      .def_property_readonly("terminal", [](const Env& e) { return e.state().is_terminal(); })
      .def_property_readonly("episode_seed", &Env::episode_seed_now)
      .def("uav_moves",
           [](const Env& e) {
             std::vector<int> out;
             for (int u = 0; u < e.state().num_uavs(); ++u) out.push_back(e.state().num_moves(u));
             return out;
           })
      .def("encode", [](const Env& e, const std::vector<int>& moves) {
        if (static_cast<int>(moves.size()) != e.scenario().game().num_uavs())
          throw std::invalid_argument("encode: one move per UAV expected");
        for (int m : moves)
          if (m < 0 || m >= e.scenario().game().moves_per_uav())
            throw std::invalid_argument("encode: move " + std::to_string(m) + " out of range");
        return e.scenario().game().encode_action(moves);
      });

  py::class_<VectorEnv>(m, "VectorEnv")
      .def(py::init<int, const std::string&, const std::vector<std::string>&, std::uint64_t, int,
                    const std::string&, const std::string&, bool>(),
           py::arg("num_envs"), py::arg("config_path"), py::arg("overrides"), py::arg("seed"),
           py::arg("num_threads"), py::arg("obs_mode"), py::arg("mask"), py::arg("strict"))
      .def("reset", &VectorEnv::reset, py::arg("seeds"), py::arg("reset_mask") = std::nullopt)
      .def("step", &VectorEnv::step, py::arg("actions"))
      .def("info_arrays", &VectorEnv::info_arrays)
      .def_property_readonly("info_present", &VectorEnv::info_present)
      .def_property_readonly("info_has_step", &VectorEnv::info_has_step)
      .def("metrics", &VectorEnv::metrics, py::arg("index"))
      .def("episode_seed", &VectorEnv::episode_seed_of, py::arg("index"))
      .def_property_readonly("num_envs", &VectorEnv::size)
      .def_property_readonly("num_threads", &VectorEnv::num_threads)
      .def_property_readonly("num_actions",
                             [](const VectorEnv& v) { return v.scenario().num_actions(); })
      .def_property_readonly("obs_size", [](const VectorEnv& v) { return v.scenario().obs_size(); })
      .def_property_readonly("num_uavs",
                             [](const VectorEnv& v) { return v.scenario().game().num_uavs(); })
      .def_property_readonly(
          "moves_per_uav", [](const VectorEnv& v) { return v.scenario().game().moves_per_uav(); });

  py::class_<Policy>(m, "Policy")
      .def(py::init<const std::string&, const Env&, int>(), py::arg("spec"), py::arg("env"),
           py::arg("search_candidates") = 0, py::keep_alive<1, 3>())
      .def("act", &Policy::act, py::arg("env"))
      .def_property_readonly("name", &Policy::name);

  m.def("simulate", &simulate, py::arg("policy"), py::arg("episodes"), py::arg("seed"),
        py::arg("config_path"), py::arg("overrides"), py::arg("gap"), py::arg("threads") = 1);
  m.def("cpp_steps_per_second", &cpp_steps_per_second, py::arg("config_path"), py::arg("overrides"),
        py::arg("seed"), py::arg("steps"));
  m.def("mean_ci95", [](const std::vector<double>& values) {
    const u::MeanCi s = u::mean_ci95(values);
    return py::make_tuple(s.mean, s.ci95_half_width, s.n);
  });
  m.def("metric_names", [] {
    std::vector<std::string> out;
    for (const auto& info : u::env::metric_infos()) out.emplace_back(info.name);
    return out;
  });
}
