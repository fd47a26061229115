// The one typed configuration of a uavnav run: every parameter of the paper's Table I and of
// docs/model.md (Modelling decisions), with the paper's values as defaults and units in the names.
// Each layer lists its sections' keys (type, range, description) and cross-key rules in its
// config_rules.cpp (core/config_schema.hpp); experiments/config_io.hpp reads, writes and
// validates through them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace uavnav {

struct ScenarioConfig {
  double area_m = 2000.0;             // side of the square area
  int num_points = 14;                // |P|, including the BS point b at the centre
  int num_uavs = 3;                   // |U|
  int num_devices = 100;              // |I| (lower bound when num_devices_max > 0)
  int num_devices_max = 0;            // 0: fixed count; else uniform in [num_devices, max]
  double min_separation_m = 350.0;    // minimum distance between trajectory points
  int max_degree = 4;                 // maximum number of links at a point
  int neighbours_per_point = 3;       // nearest-neighbour links tried per point
  double device_spread_m = 100.0;     // device offset radius around its point
  double uav_altitude_min_m = 140.0;  // Table I
  double uav_altitude_max_m = 250.0;  // Table I
  double slot_s = 6.0;                // slot length
  int horizon_slots = 60;             // T
  int graph_seed = -1;                // -1: the run's seed; else the trajectory graph's own seed
};

struct UplinkConfig {
  double carrier_freq_hz = 2e9;      // f_c
  double bandwidth_hz = 20e6;        // beta_u
  double tx_power_dbm = 20.0;        // IoT transmit power (not in the paper)
  double noise_dbm = -100.0;         // sigma^2
  double sinr_threshold_db = 5.0;    // gamma_th
  double los_a = 9.61;               // alpha (urban)
  double los_b = 0.16;               // alpha-hat (urban)
  double eta_los_db = 1.0;           // epsilon
  double eta_nlos_db = 20.0;         // epsilon-bar
  double coverage_radius_m = 300.0;  // "Radius of UAV-BS", horizontal
};

struct BackhaulConfig {
  double carrier_freq_hz = 28e9;  // f_c^mmWave
  double bandwidth_hz = 2e9;      // beta^mmWave = 20 * 100 MHz
  double tx_power_dbm = 20.0;     // P_{b,u}^tx
  double gain_tx_dbi = 10.0;      // G_u^tx (not in the paper)
  double gain_rx_dbi = 10.0;      // G_b^rx (not in the paper)
  double noise_dbm = -100.0;      // sigma^2
  double range_m = 300.0;         // alpha-bar, horizontal distance to b
};

struct PropulsionConfig {
  double k1 = 9.26e-4;  // Zeng & Zhang fixed-wing model
  double k2 = 2250.0;
  double max_speed_mps = 100.0;  // Table I
  double max_accel_mps2 = 5.0;   // Table I
  double gravity_mps2 = 9.8;
  double battery_j = 120000.0;  // per UAV (not in the paper)
};

struct DataConfig {
  double device_rate_bps = 1e5;     // data generation rate per device
  double device_buffer_bits = 2e7;  // finite device buffer
};

struct MdpConfig {
  double aoi_threshold = 0.7;               // normalised AoI threshold of constraint (18)
  double aoi_ref_slots = 20.0;              // AoI normalisation (docs/model.md: T/3)
  double ee_threshold = 0.01;               // normalised EE threshold eta_th of (17)
  double ee_ref_bit_per_j = 0.0;            // EE normalisation; 0 = derived (docs/model.md)
  double alpha1 = 1.0;                      // reward coefficient of eq. (19)
  double coverage_penalty_per_point = 1.0;  // (16): -alpha1 * this * uncovered points
  std::string observation = "rich";         // "rich" or "paper"
};

struct AgentConfig {
  int hidden_layers = 2;           // Sec. VI: two FC hidden layers
  int hidden_units = 100;          // of 100 nodes
  double gamma = 0.7;              // discount factor (Table II)
  std::string optimizer = "adam";  // "adam" or "sgd"
  double learning_rate = 1e-4;     // step size (docs/agents.md: chosen on seeds 1-3)
  double momentum = 0.0;           // SGD momentum
  std::string loss = "huber";      // "huber" or "mse"
  int replay_capacity = 200;       // M (Sec. VI)
  int batch_size = 32;
  int target_sync_steps = 100;  // theta^- <- theta every this many updates
  double epsilon_start = 1.0;
  double epsilon_end = 0.05;
  int epsilon_decay_episodes = 300;         // linear decay length (capped, see next)
  double epsilon_decay_max_fraction = 0.6;  // decay ends by this share of the budget; 0: no cap
  int train_episodes = 1000;                // default training budget
  int learn_start_steps = 64;               // transitions collected before the first update
  std::string action_set = "safe";          // "safe": valid moves keeping (15); "valid": all valid
  std::string reward_shaping = "coverage";  // "coverage": (16) credited when a point is covered
  std::string features = "moves";           // "moves": env observation + per-(UAV, move) features
  // Training reward only: in a slot that breaks (18) and keeps (15) and (17), where eq. (19)
  // pays 0, pay this share of alpha1 times the slot's normalised EE (0: eq. (19) as is).
  double aoi_miss_ee_weight = 0.0;
  // Components beyond the paper (docs/agents.md, "The uavnav agent"); the defaults are the
  // paper's Algorithm 1.
  std::string target = "max";        // "max": eq. (25); "double": Double DQN (van Hasselt 2016)
  std::string head = "joint";        // "joint" (Sec. VI), "dueling" or "branching" (rl/q_head.hpp)
  int n_step = 1;                    // n of the n-step return (1: eq. 25)
  int update_period = 1;             // env steps per update (1: Alg. 1, an update every step)
  std::string replay = "uniform";    // "uniform": U(M) of eq. (27); "prioritized": Schaul 2016
  double priority_alpha = 0.6;       // prioritized: P(i) ~ p_i^alpha
  double priority_beta_start = 0.4;  // prioritized: importance exponent, annealed to 1
  double priority_epsilon = 1e-3;    // prioritized: p_i = |delta_i| + this
  // Demonstrations (DQfD, Hester et al. 2018): the first demo_episodes training episodes are
  // played by the planner ([planner]); their transitions stay in M, and a large-margin loss
  // on them pulls Q(s, a_E) above every other Q(s, a) by demo_margin.
  int demo_episodes = 0;          // 0: none (the paper's Algorithm 1)
  double demo_margin = 0.8;       // l(a_E, a) for a != a_E, in reward units
  double demo_loss_weight = 1.0;  // lambda_E of the margin loss (0: TD on them only)
  // The teacher's rollout search: joint actions it rolls out per decision (planner.candidates
  // for the planner as a reference policy; 0: that value). Fewer make a cheaper teacher.
  int demo_candidates = 0;
  // DAgger-style labels (Ross et al. 2011): after the demonstrations, this share of the
  // agent's own training steps is labelled with the planner's action at the state the agent
  // reached; the same margin loss pulls Q(s, a_E) up there (0: none).
  double expert_label_rate = 0.0;
};

// Whether training with `a` needs the planner as a teacher (demonstrations or labels).
inline bool taught_by_planner(const AgentConfig& a) {
  return a.demo_episodes > 0 || a.expert_label_rate > 0.0;
}

// The named agent `--algo uavnav` (section [agent_uavnav]): the combination of the
// components above chosen on tuning seeds (docs/agents.md, "The uavnav agent").
AgentConfig uavnav_agent_defaults();

// The policies without learning (docs/model.md, "Policies without learning").
struct BaselineConfig {
  std::string greedy_tie_break = "ee";  // "ee", "random" or "first" (lowest index)
  int patrol_dwell_slots = 3;           // slots the patrol stays at each target
  double shaping_weight = 1.0;          // greedy-shaped's coverage credit, x alpha_1 c
};

// The rollout planner (docs/planner.md): a reference policy that searches the simulator.
struct PlannerConfig {
  std::string method = "rollout";             // "rollout" (one-step lookahead) or "mcts"
  std::string base_policy = "greedy-shaped";  // rollout policy: "greedy-shaped" or "greedy"
  int candidates = 16;            // rollout: joint actions rolled out per decision; 0 = all
  int depth_slots = 0;            // slots per rollout; 0 = to the end of the episode
  int mcts_iterations = 128;      // mcts: tree iterations (one rollout each) per decision
  double mcts_exploration = 1.0;  // mcts: UCB1 constant, in units of alpha_1
};

// The hindsight oracle (docs/planner.md): exact optimum of a small determinised episode.
struct OracleConfig {
  double max_nodes = 2e8;  // search nodes before the oracle gives up (unproven = error)
};

// Limits that several layers check: defined once here.
inline constexpr int kMaxJointActions = 4096;  // (max_degree + 1)^num_uavs: Q-network outputs

struct Config {
  ScenarioConfig scenario;
  UplinkConfig uplink;
  BackhaulConfig backhaul;
  PropulsionConfig propulsion;
  DataConfig data;
  MdpConfig mdp;
  AgentConfig agent;                                   // the paper's agents: dqn-replay, dqn
  AgentConfig agent_uavnav = uavnav_agent_defaults();  // the uavnav agent
  BaselineConfig baseline;
  PlannerConfig planner;
  OracleConfig oracle;
};

}  // namespace uavnav
