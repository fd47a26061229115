// The UAV-BS relay environment of Sections III-V (OpenSpiel-style Game/State, game.hpp).
// UavGame is immutable: config, trajectory graph and per-scenario tables. UavState is one
// episode. The slot order and every definition are in docs/model.md:
//   1. each UAV flies its move (propulsion energy, eqs. 9-11, via energy::fly_slot);
//   2. device buffers gain device_rate_bps * slot_s (capped at device_buffer_bits);
//   3. uplink at the new positions (eqs. 1-5): max-SNR association among UAVs within
//      coverage, subchannels 0,1,2.. per UAV in device order, co-channel interference from the
//      other UAVs' devices with the same subchannel index; a UAV that receives > 0 bits from a
//      device of point q holds a packet from q stamped with the current slot;
//   4. backhaul (eqs. 6-8): a UAV within range of b delivers what it carries;
//   5. AoI at b (eqs. 13-14), EE (eq. 12), constraints (15)-(18), reward (eq. 19).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/env/game.hpp"
#include "uavnav/env/metrics.hpp"
#include "uavnav/scenario/scenario.hpp"

namespace uavnav::env {

namespace simd {
struct GainTable;  // src/env/simd/gain_table.hpp
using FillGainsFn = bool (*)(const GainTable&, double, double, const double*, const double*, int,
                             double*, std::size_t);
}  // namespace simd

// What one apply_action did. Per-UAV vectors have num_uavs entries, per-point vectors
// num_points entries. Valid after the first apply_action of an episode (slot >= 1).
struct StepRecord {
  int slot = 0;                      // 1-based index of the slot just played
  bool trajectory_violated = false;  // (15)
  bool coverage_violated = false;    // (16), only evaluated at the final slot
  bool energy_violated = false;      // (17): normalised EE < threshold or a battery emptied
  bool aoi_violated = false;         // (18): mean normalised AoI > threshold
  bool battery_emptied = false;      // some battery reached 0 in this slot
  bool final_slot = false;           // the episode ended with this slot
  int uncovered_points = 0;          // points never visited so far (penalised at the end)
  int served_devices = 0;            // associated device-subchannels
  int successful_uplinks = 0;        // ... with SINR > threshold and > 0 bits
  double uplink_bits = 0.0;          // all UAVs
  double delivered_bits = 0.0;       // backhaul, all UAVs
  double propulsion_energy_j = 0.0;  // all UAVs
  double backhaul_energy_j = 0.0;    // all UAVs
  double energy_j = 0.0;             // propulsion + backhaul
  double ee_bit_per_j = 0.0;         // eq. (12) of the slot
  double normalised_ee = 0.0;        // ee / ee_ref, capped at 1
  double mean_normalised_aoi = 0.0;  // over points with devices, b excluded
  double reward = 0.0;               // eq. (19), incl. the end-of-episode (16) penalty
  std::vector<int> uav_points;       // after the move
  std::vector<double> uav_propulsion_energy_j;
  std::vector<double> uav_backhaul_energy_j;
  std::vector<double> uav_uplink_bits;
  std::vector<double> uav_delivered_bits;
  std::vector<double> point_normalised_aoi;  // 0 for b and for points without devices
};

class UavState;

// Where an episode keeps the received powers of eq. (4)'s interference (results are the same
// bits either way). kTable: the whole |P| x |U| x |I| table at every reset (33 KB at Table I),
// the fastest steps (what greedy, the planner and the lookahead do: copy + step). kOnDemand:
// only the covered devices' powers; an interfering device's power is interpolated when a slot
// needs it, unless a bound already settles the slot's bits. Resets are 2x faster and an
// episode is 4x smaller: for many environments stepped in turn (VectorEnv).
enum class GainStorage { kTable, kOnDemand };

class UavGame final : public Game {
 public:
  // Scenario of the run seeded with run_seed: generate_graph(config, graph_seed_of(config,
  // run_seed)), i.e. scenario.graph_seed when it is set.
  UavGame(const Config& config, std::uint64_t run_seed, GainStorage storage = GainStorage::kTable);
  // Explicit graph (tests, hand-built cases). Throws ConfigError if it is malformed
  // (asymmetric, degree > max_degree, altitudes missing...).
  UavGame(const Config& config, scenario::TrajectoryGraph graph,
          GainStorage storage = GainStorage::kTable);
  ~UavGame() override;

  std::unique_ptr<State> new_initial_state(std::uint64_t episode_seed) const override;
  void reset(State& state, std::uint64_t episode_seed) const override;
  int num_distinct_actions() const override { return num_actions_; }
  // One digit per UAV over its moves (decode_action).
  std::vector<int> action_factors() const override {
    return std::vector<int>(num_uavs_, moves_per_uav_);
  }
  int observation_size() const override { return observation_size_; }
  int horizon_slots() const override { return config_.scenario.horizon_slots; }

  // Typed variants; the layout ones take an explicit episode (tests).
  std::unique_ptr<UavState> new_state(std::uint64_t episode_seed) const;
  std::unique_ptr<UavState> new_state(const scenario::EpisodeLayout& layout) const;
  void reset(UavState& state, const scenario::EpisodeLayout& layout) const;

  const Config& config() const { return config_; }
  const scenario::TrajectoryGraph& graph() const { return graph_; }
  int num_uavs() const { return num_uavs_; }
  int num_points() const { return num_points_; }
  int moves_per_uav() const { return moves_per_uav_; }  // max_degree + 1

  // Joint action = sum_u m_u (max_degree+1)^u, m_u = 0 (stay) or k (k-th neighbour).
  int encode_action(std::span<const int> moves) const;
  void decode_action(int joint_action, std::span<int> moves) const;
  // Point reached from `point` by `move`, or -1 when the move does not exist.
  int move_target(int point, int move) const;
  // Reference of the EE normalisation for an episode with `num_devices` devices:
  // mdp.ee_ref_bit_per_j when > 0, else 2 |I| device_rate_bps / (|U| P_loiter).
  double ee_ref_bit_per_j(int num_devices) const;
  double loiter_speed_mps() const { return loiter_speed_mps_; }
  // eqs. (1)-(3): received power (W) at UAV u of a device ground_m away horizontally, from
  // the per-scenario table (cubic interpolation on a 0.5 m grid, relative error < 1e-8;
  // exact channel:: evaluation beyond the table). What the environment uses.
  double uplink_gain_w(int u, double ground_m) const;
  // Upper bound of device_gain_w(u, p, x, y) over the devices within coverage of point q
  // (inside the area, give or take device_spread_m): what lets a kOnDemand uplink skip the exact
  // interference when even the bound leaves a device's buffer drained.
  double interference_bound_w(int p, int q, int u) const {
    return interference_bound_w_[(static_cast<std::size_t>(p) * num_points_ + q) * num_uavs_ + u];
  }
  // The same for a device at (x_m, y_m) and UAV u flying over trajectory point `point`.
  double device_gain_w(int u, int point, double x_m, double y_m) const {
    return uplink_gain_w(u, std::sqrt(ground_distance2_m2(point, x_m, y_m)));
  }
  // Squared horizontal distance from trajectory point `point` to (x_m, y_m), m^2.
  double ground_distance2_m2(int point, double x_m, double y_m) const {
    const double dx = x_m - graph_.points[point].x_m, dy = y_m - graph_.points[point].y_m;
    return dx * dx + dy * dy;
  }
  // eq. (7) capacity of UAV u's backhaul at `point` (0 beyond backhaul.range_m).
  double backhaul_capacity_bps(int point, int u) const {
    return backhaul_capacity_bps_[point * num_uavs_ + u];
  }
  // Smallest and largest propulsion energy of one UAV in one slot, over every speed
  // transition of the flight table (eqs. 9-11): bounds for search (env/oracle.hpp).
  double min_slot_flight_energy_j() const { return min_flight_energy_j_; }
  double max_slot_flight_energy_j() const { return max_flight_energy_j_; }
  // The flight tables (eqs. 9-11), for reference implementations (bench/numpy_env.py): the
  // speed class of a move (0 = loiter) and the energy of one slot from class `prev` to `cls`.
  int num_speed_classes() const { return static_cast<int>(speed_class_mps_.size()); }
  int move_speed_class(int point, int move) const {
    return move_speed_id_[point * moves_per_uav_ + move];
  }
  double flight_energy_j(int prev, int cls) const {
    return flight_energy_j_[prev * num_speed_classes() + cls];
  }

 private:
  friend class UavState;
  void init_tables();
  double exact_uplink_gain_w(int u, double ground_m) const;  // channel:: model, no table
  simd::FillGainsFn fill_gains_fn() const;

  Config config_;
  scenario::TrajectoryGraph graph_;
  int num_uavs_ = 0;
  int num_points_ = 0;
  int moves_per_uav_ = 0;
  int num_actions_ = 0;
  int observation_size_ = 0;
  bool rich_observation_ = true;
  double loiter_speed_mps_ = 0.0;
  double loiter_power_w_ = 0.0;
  // Per-scenario tables (see uav_env.cpp).
  GainStorage gain_storage_ = GainStorage::kTable;
  std::vector<double> interference_bound_w_;            // [(p * P + q) * U + u], see init_tables
  double table_box_lo_m_ = 0.0, table_box_hi_m_ = 0.0;  // devices inside are in the table
  bool fill_gains_avx512_ = false;  // the episode gain table's kernel (src/env/simd/)
  std::vector<float> static_observation_;
  std::vector<float> observed_aoi_;       // [age in slots]: the rich observation's AoI entry
  std::vector<float> observed_owner_;     // [owner + 1]: the rich observation's owner entry  // per
                                          // point (x, y) / area, then per UAV h / h_max
  std::vector<int> point_num_moves_;      // per point: degree + 1 (staying is a move)
  std::vector<int> move_target_;          // [point * moves_per_uav + move] -> point or -1
  std::vector<int> move_speed_id_;        // same index -> speed class (0 = loiter)
  std::vector<double> speed_class_mps_;   // speed of each class
  std::vector<double> flight_energy_j_;   // [prev_class * num_classes + class]
  std::vector<double> flight_speed_mps_;  // speed after that transition
  double min_flight_energy_j_ = 0.0, max_flight_energy_j_ = 0.0;  // over flight_energy_j_
  std::vector<double> backhaul_capacity_bps_;                     // [point * num_uavs + u], eq. (7)
  double backhaul_tx_w_ = 0.0;                                    // backhaul.tx_power_dbm in W
  double uplink_noise_w_ = 0.0;                                   // uplink.noise_dbm in W
  double sinr_threshold_linear_ = 0.0;       // uplink.sinr_threshold_db as a ratio
  std::vector<int> action_digit_;            // [joint * num_uavs + u] -> move of UAV u
  static constexpr double kGainStepM = 0.5;  // grid of the uplink gain table
  int gain_table_size_ = 0;                  // nodes per UAV, at 0, 0.5, 1, ... m
  std::vector<double> gain_table_w_;         // [u * size + k]: received power at k * step
};

class UavState final : public State {
 public:
  // Storage only: a state is usable after UavGame::reset (new_state does both).
  explicit UavState(const UavGame& game);
  ~UavState() override;

  // The UavState under `state` (state.simulator_state()); std::invalid_argument
  // "WHO needs a UavState" for a state of another game. Policies reach the simulator here.
  static const UavState& of(const State& state, const char* who);

  int num_distinct_actions() const override { return game_->num_actions_; }
  void legal_actions_mask(std::span<std::uint8_t> mask) const override;
  bool is_legal(int joint_action) const override;
  double apply_action(int joint_action) override;
  // apply_action without its check, for a caller that has checked is_legal(joint_action)
  // itself (VectorEnv validates a whole batch before stepping any).
  double apply_legal_action(int joint_action);
  bool is_terminal() const override { return dyn_.terminal; }
  int time_slot() const override { return dyn_.t; }
  void observation(std::span<float> out) const override;
  std::unique_ptr<State> clone() const override;
  void copy_from(const State& other) override;

  const UavGame& game() const { return *game_; }
  const scenario::EpisodeLayout& layout() const;
  int num_uavs() const { return game_->num_uavs_; }
  int uav_point(int u) const { return dyn_.uav_point[u]; }
  double uav_speed_mps(int u) const;
  double battery_j(int u) const { return dyn_.battery_j[u]; }
  bool uav_alive(int u) const { return dyn_.battery_j[u] > 0.0; }
  // Legal moves of UAV u now: 0..degree(point), or only 0 when its battery is empty.
  int num_moves(int u) const {
    return uav_alive(u) ? game_->point_num_moves_[dyn_.uav_point[u]] : 1;
  }
  // First UAV to be at point p this episode (start points count), or -1. For b: the first
  // UAV at b (b is shared; (15) never applies to it).
  int point_owner(int p) const { return dyn_.owner[p]; }
  bool point_visited(int p) const { return dyn_.owner[p] >= 0; }
  int uncovered_points() const;
  // Would this (legal) joint action violate (15)? Does not change the state.
  bool would_violate_trajectory(int joint_action) const;
  // The action set A_{s_t} of Sec. V-A: the legal joint actions that keep (15), or every legal
  // one when none does (1 = in the set). What the agents (agent.action_set = "safe") and the
  // greedy baselines choose from.
  void safe_actions_mask(std::span<std::uint8_t> mask) const;
  double device_buffer_bits(int device) const { return dyn_.buffer_bits[device]; }
  int num_devices() const;
  // Devices within coverage of point p (horizontal distance <= coverage_radius_m): the only
  // ones a UAV at p can serve.
  std::span<const int> devices_in_coverage(int p) const;
  // The EE that normalises this episode's reward (eq. 19), bit/J.
  double ee_ref_bit_per_j() const;
  // This episode's uplink tables, for reference implementations: received power
  // [(p * U + u) * I + i] (eq. 3) and coverage [p * I + i] (both copies), each device's point.
  std::vector<double> episode_gain_w() const;
  std::vector<std::uint8_t> episode_in_coverage() const;
  std::span<const int> episode_device_point() const;
  double carried_bits(int u) const { return dyn_.carried_bits[u]; }
  // Stamp (slot) of the freshest undelivered packet from point p that UAV u holds, or -1.
  int carried_stamp(int u, int p) const { return dyn_.carried_stamp[u * game_->num_points_ + p]; }
  // Stamp of the freshest packet from p delivered to b (0 before any: AoI starts at 0).
  int delivered_stamp(int p) const { return dyn_.delivered_stamp[p]; }
  double normalised_aoi(int p) const;  // current, eq. (13) / aoi_ref_slots, capped at 1
  double mean_normalised_aoi() const;  // over points with devices, b excluded
  const StepRecord& last_step() const { return dyn_.record; }
  // Metrics of the slots played so far (definitions: docs/model.md).
  EpisodeMetrics metrics() const;

 private:
  friend class UavGame;
  // would_violate_trajectory of an action known to be legal (safe_actions_mask's loop).
  bool violates_trajectory(int legal_joint_action) const;
  struct Episode;  // immutable per-episode data, shared by clones
  void reset_from(std::shared_ptr<const Episode> episode);
  // The phases of apply_action, in order (docs/model.md, "One slot").
  struct SlotTotals;
  void fly(const int* moves, SlotTotals& totals);
  void generate_data();
  void uplink(SlotTotals& totals);
  void backhaul(SlotTotals& totals);
  void drain_batteries(SlotTotals& totals);
  double score(const SlotTotals& totals);

  const UavGame* game_;
  // Everything an episode changes, in one place: a copy of the state is one assignment
  // (copy_from; the vectors keep their storage, so it does not allocate).
  struct Dynamics {
    std::shared_ptr<const Episode> episode;  // immutable per-episode data, shared by clones
    int t = 0;
    bool terminal = false;
    std::vector<int> uav_point;
    std::vector<int> uav_speed_class;
    std::vector<double> battery_j;
    std::vector<int> owner;               // per point
    std::vector<std::uint32_t> visitors;  // per point: bit u = UAV u has been there
    std::vector<double> buffer_bits;      // per device
    std::vector<double> carried_bits;     // per UAV
    std::vector<int> carried_stamp;       // [u * P + p]
    std::vector<int> delivered_stamp;     // per point
    StepRecord record;
    // Running sums for metrics() and the observation.
    double sum_reward = 0.0, sum_aoi = 0.0, sum_ee = 0.0, sum_nee = 0.0;
    double sum_uplink_bits = 0.0, sum_delivered_bits = 0.0, sum_energy_j = 0.0;
    double sum_successful_uplinks = 0.0;
    int n_trajectory = 0, n_energy = 0, n_aoi = 0;
  };
  Dynamics dyn_;
  // Scratch of uplink(), not state.
  int served_capacity_ = 0;          // row length of served_scratch_
  std::vector<int> served_scratch_;  // [u * capacity + k]: device on subchannel k
  std::vector<int> served_count_;    // per UAV
};

}  // namespace uavnav::env
