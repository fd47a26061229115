// The configuration schema and everything derived from it: TOML and JSON I/O, --set
// overrides, range and cross-key validation, documentation. Each key is listed exactly once,
// in kEntries below; adding a field to config.hpp means adding one row there.
#include "uavnav/core/config_io.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/format.hpp"

static_assert(TOML_EXCEPTIONS, "config_io.cpp expects toml++ to report errors by exception");

namespace uavnav {
namespace {

// ---------------------------------------------------------------------------------------
// The schema.

using FloatRef = double& (*)(Config&);
using IntRef = int& (*)(Config&);
using StringRef = std::string& (*)(Config&);

enum class Kind { kFloat, kInt, kString };

// Numeric interval; each end closed unless marked open.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
constexpr Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }

struct Entry {
  std::string_view key;  // "section.name"
  Kind kind;
  std::variant<FloatRef, IntRef, StringRef> ref;
  Range range;                            // float and int keys
  std::vector<std::string_view> choices;  // string keys
  std::string_view description;           // with unit

  Entry(std::string_view k, FloatRef r, Range rg, std::string_view d)
      : key(k), kind(Kind::kFloat), ref(r), range(rg), description(d) {}
  Entry(std::string_view k, IntRef r, Range rg, std::string_view d)
      : key(k), kind(Kind::kInt), ref(r), range(rg), description(d) {}
  Entry(std::string_view k, StringRef r, std::vector<std::string_view> c, std::string_view d)
      : key(k), kind(Kind::kString), ref(r), choices(std::move(c)), description(d) {}

  std::string_view section() const { return key.substr(0, key.find('.')); }
  std::string_view name() const { return key.substr(key.find('.') + 1); }

  double& as_float(Config& c) const { return std::get<FloatRef>(ref)(c); }
  int& as_int(Config& c) const { return std::get<IntRef>(ref)(c); }
  std::string& as_string(Config& c) const { return std::get<StringRef>(ref)(c); }
  // The accessors take Config&; reading through them never writes.
  double as_float(const Config& c) const { return as_float(const_cast<Config&>(c)); }
  int as_int(const Config& c) const { return as_int(const_cast<Config&>(c)); }
  const std::string& as_string(const Config& c) const { return as_string(const_cast<Config&>(c)); }
};

struct Section {
  std::string_view name;
  std::string_view description;
};

constexpr Section kSections[] = {
    {"scenario", "trajectory graph, devices, altitudes and time (Sec. II, Table I)"},
    {"uplink", "IoT -> UAV air-to-ground channel (eqs. 1-5)"},
    {"backhaul", "UAV -> ground BS mmWave link (eqs. 6-8)"},
    {"propulsion", "fixed-wing propulsion energy (eqs. 9-11)"},
    {"data", "device data generation and buffers"},
    {"mdp", "constraints, normalisation and reward (Sec. V)"},
    {"agent", "DQN network and training of the paper's agents, dqn-replay and dqn (Sec. VI)"},
    {"agent_uavnav", "the uavnav agent: DQN with the components chosen on tuning seeds"},
    {"baseline", "policies without learning: greedy (Sec. VI), patrol"},
    {"planner", "the rollout planner, a reference policy (docs/planner.md)"},
    {"oracle", "the hindsight oracle, an exact bound on small instances (docs/planner.md)"},
};

// The key string and the accessor come from one spelling, so they cannot disagree.
#define UAVNAV_KEY(section, name) \
#section "." #name, [](Config & c) -> auto& { return c.section.name; }

// The keys of an agent section; [agent] (the paper's agents) and [agent_uavnav] share them.
#define UAVNAV_AGENT_ENTRIES(section)                                                             \
  {UAVNAV_KEY(section, hidden_layers), closed(1, 16),                                             \
   "fully connected hidden layers (Sec. VI: 2)"},                                                 \
      {UAVNAV_KEY(section, hidden_units), closed(1, 4096),                                        \
       "units per hidden layer (Sec. VI: 100)"},                                                  \
      {UAVNAV_KEY(section, gamma), closed(0, 1), "discount factor (Table II: 0.7)"},              \
      {UAVNAV_KEY(section, optimizer), {"adam", "sgd"}, "optimiser"},                             \
      {UAVNAV_KEY(section, learning_rate), open_closed(0, 10), "optimiser step size"},            \
      {UAVNAV_KEY(section, momentum), closed_open(0, 1), "SGD momentum (sgd only)"},              \
      {UAVNAV_KEY(section, loss), {"huber", "mse"}, "temporal-difference loss"},                  \
      {UAVNAV_KEY(section, replay_capacity), closed(1, 1e7),                                      \
       "M, replay memory size, transitions (Sec. VI: 200)"},                                      \
      {UAVNAV_KEY(section, batch_size), closed(1, 65536), "transitions per update"},              \
      {UAVNAV_KEY(section, target_sync_steps), closed(1, 1e7),                                    \
       "updates between copies of the online network to the target network"},                     \
      {UAVNAV_KEY(section, epsilon_start), closed(0, 1), "initial exploration probability"},      \
      {UAVNAV_KEY(section, epsilon_end), closed(0, 1), "final exploration probability"},          \
      {UAVNAV_KEY(section, epsilon_decay_episodes), closed(0, 1e7),                               \
       "episodes of linear decay from epsilon_start to epsilon_end"},                             \
      {UAVNAV_KEY(section, epsilon_decay_max_fraction), closed(0, 1),                             \
       "the decay is at most this fraction of agent.train_episodes (so a short budget still "     \
       "ends exploiting); 0 = no cap"},                                                           \
      {UAVNAV_KEY(section, train_episodes), closed(0, 1e7), "default training budget, episodes"}, \
      {UAVNAV_KEY(section, learn_start_steps), closed(0, 1e9),                                    \
       "transitions collected before the first update"},                                          \
      {UAVNAV_KEY(section, action_set),                                                           \
       {"safe", "valid"},                                                                         \
       "moves the agent chooses from: safe (valid and keeping (15)) or valid (all valid moves)"}, \
      {UAVNAV_KEY(section, reward_shaping),                                                       \
       {"coverage", "none"},                                                                      \
       "coverage: the (16) penalty credited when a point is covered; none: as in the paper"},     \
      {UAVNAV_KEY(section, features),                                                             \
       {"moves", "env", "lookahead"},                                                             \
       "network input: moves (observation plus per-(UAV, move) features), env (observation) or "  \
       "lookahead (moves plus every joint action's one-step reward, added to its Q)"},            \
      {UAVNAV_KEY(section, target),                                                               \
       {"max", "double"},                                                                         \
       "bootstrap: max (eq. 25, max over a' under the target network) or double (argmax under "   \
       "the online network, valued by the target network; van Hasselt et al. 2016)"},             \
      {UAVNAV_KEY(section, head),                                                                 \
       {"joint", "dueling", "branching"},                                                         \
       "output layer: joint (one Q per joint action, Sec. VI), dueling (V + A - mean A) or "      \
       "branching (one dueling branch per UAV over its moves; Tavakoli et al. 2018)"},            \
      {UAVNAV_KEY(section, n_step), closed(1, 1000),                                              \
       "n of the n-step return sum_k gamma^k R_{t+k} + gamma^n v(s_{t+n}) (1: eq. 25)"},          \
      {UAVNAV_KEY(section, update_period), closed(1, 1000),                                       \
       "environment steps per gradient update (1: Alg. 1, one update every step)"},               \
      {UAVNAV_KEY(section, replay),                                                               \
       {"uniform", "prioritized"},                                                                \
       "minibatch draw: uniform (eq. 27) or prioritized (proportional to |TD error|^alpha, "      \
       "with importance weights; Schaul et al. 2016)"},                                           \
      {UAVNAV_KEY(section, priority_alpha), closed(0, 1),                                         \
       "prioritized: exponent alpha of P(i) ~ p_i^alpha (0 = uniform)"},                          \
      {UAVNAV_KEY(section, priority_beta_start), closed(0, 1),                                    \
       "prioritized: importance-weight exponent at the first episode, annealed linearly to 1 "    \
       "at the last"},                                                                            \
  {                                                                                               \
    UAVNAV_KEY(section, priority_epsilon), open_closed(0, 1e6),                                   \
        "prioritized: p_i = |TD error_i| + this, so no transition is never drawn"                 \
  }

const std::vector<Entry>& entries() {
  static const std::vector<Entry> kEntries = {
      // scenario
      {UAVNAV_KEY(scenario, area_m), closed(100, 1e5),
       "side of the square area, BS at its centre, m"},
      {UAVNAV_KEY(scenario, num_points), closed(2, 200),
       "|P|, trajectory points including the BS point (Table I: 6..14)"},
      {UAVNAV_KEY(scenario, num_uavs), closed(1, 6), "|U|, UAV base stations (Table I: 3)"},
      {UAVNAV_KEY(scenario, num_devices), closed(1, 10000),
       "|I|, IoT devices; the lower bound when num_devices_max > 0 (Table I: 100)"},
      {UAVNAV_KEY(scenario, num_devices_max), closed(0, 10000),
       "0: exactly num_devices; else a count uniform in [num_devices, this] per episode"},
      {UAVNAV_KEY(scenario, min_separation_m), open_closed(0, 1e5),
       "minimum distance between trajectory points, m"},
      {UAVNAV_KEY(scenario, max_degree), closed(1, 63), "maximum number of links at a point"},
      {UAVNAV_KEY(scenario, neighbours_per_point), closed(1, 63),
       "nearest-neighbour links tried per point (capped by max_degree)"},
      {UAVNAV_KEY(scenario, device_spread_m), closed(0, 1e5),
       "radius of a device's random offset around its point, m"},
      {UAVNAV_KEY(scenario, uav_altitude_min_m), open_closed(0, 1e4),
       "lowest UAV altitude, m (Table I: 140)"},
      {UAVNAV_KEY(scenario, uav_altitude_max_m), open_closed(0, 1e4),
       "highest UAV altitude, m (Table I: 250)"},
      {UAVNAV_KEY(scenario, slot_s), open_closed(0, 3600), "slot length, s"},
      {UAVNAV_KEY(scenario, horizon_slots), closed(1, 100000), "T, slots per episode"},
      {UAVNAV_KEY(scenario, graph_seed), closed(-1, 2147483647),
       "seed of the trajectory graph; -1 = the run's --seed (then test episodes and graph "
       "share it)"},
      // uplink
      {UAVNAV_KEY(uplink, carrier_freq_hz), open_closed(0, 1e12),
       "f_c, uplink carrier, Hz (Table I: 2 GHz)"},
      {UAVNAV_KEY(uplink, bandwidth_hz), open_closed(0, 1e12),
       "beta_u, uplink band shared by the devices, Hz (Table I: 20 MHz)"},
      {UAVNAV_KEY(uplink, tx_power_dbm), closed(-100, 60), "IoT transmit power, dBm"},
      {UAVNAV_KEY(uplink, noise_dbm), closed(-250, 60), "sigma^2, noise power, dBm (Table I)"},
      {UAVNAV_KEY(uplink, sinr_threshold_db), closed(-100, 100),
       "gamma_th, minimum SINR for a non-zero rate, dB (Table I: 5)"},
      {UAVNAV_KEY(uplink, los_a), open_closed(0, 1000),
       "alpha, LoS probability parameter a, dimensionless (urban: 9.61)"},
      {UAVNAV_KEY(uplink, los_b), open_closed(0, 100),
       "alpha-hat, LoS probability parameter b, 1/degree (urban: 0.16)"},
      {UAVNAV_KEY(uplink, eta_los_db), closed(0, 200), "epsilon, LoS excess path loss, dB"},
      {UAVNAV_KEY(uplink, eta_nlos_db), closed(0, 200), "epsilon-bar, NLoS excess path loss, dB"},
      {UAVNAV_KEY(uplink, coverage_radius_m), open_closed(0, 1e5),
       "horizontal radius within which a UAV serves devices, m (Table I: 300)"},
      // backhaul
      {UAVNAV_KEY(backhaul, carrier_freq_hz), open_closed(0, 1e12),
       "f_c^mmWave, backhaul carrier, Hz (Table I: 28 GHz)"},
      {UAVNAV_KEY(backhaul, bandwidth_hz), open_closed(0, 1e12),
       "beta^mmWave, backhaul bandwidth, Hz (Table I: 20 x 100 MHz)"},
      {UAVNAV_KEY(backhaul, tx_power_dbm), closed(-100, 60),
       "P_{b,u}^tx, UAV transmit power, dBm (Table I: 20)"},
      {UAVNAV_KEY(backhaul, gain_tx_dbi), closed(-50, 100), "UAV antenna gain, dBi"},
      {UAVNAV_KEY(backhaul, gain_rx_dbi), closed(-50, 100), "ground BS antenna gain, dBi"},
      {UAVNAV_KEY(backhaul, noise_dbm), closed(-250, 60), "sigma^2, noise power, dBm"},
      {UAVNAV_KEY(backhaul, range_m), closed(0, 1e5),
       "alpha-bar, horizontal distance to the BS within which the link works, m"},
      // propulsion
      {UAVNAV_KEY(propulsion, k1), open_closed(0, 100),
       "c1 of P(v) = k1 v^3 + (k2/v)(1 + a^2/g^2), kg/m (W per (m/s)^3)"},
      {UAVNAV_KEY(propulsion, k2), open_closed(0, 1e9), "c2 of the same model, kg m^3/s^4"},
      {UAVNAV_KEY(propulsion, max_speed_mps), open_closed(0, 1000), "v_max, m/s (Table I: 100)"},
      {UAVNAV_KEY(propulsion, max_accel_mps2), open_closed(0, 1000),
       "largest acceleration, m/s^2 (Table I: 5)"},
      {UAVNAV_KEY(propulsion, gravity_mps2), open_closed(0, 100), "g, m/s^2"},
      {UAVNAV_KEY(propulsion, battery_j), open_closed(0, 1e15), "battery energy per UAV, J"},
      // data
      {UAVNAV_KEY(data, device_rate_bps), closed(0, 1e12), "data generated by each device, bit/s"},
      {UAVNAV_KEY(data, device_buffer_bits), open_closed(0, 1e18),
       "capacity of a device's buffer, bit"},
      // mdp
      {UAVNAV_KEY(mdp, aoi_threshold), closed(0, 1),
       "normalised AoI threshold of constraint (18), dimensionless (paper: 0.3..0.9)"},
      {UAVNAV_KEY(mdp, aoi_ref_slots), open_closed(0, 1e6),
       "age that normalises AoI to 1, slots (docs/model.md: T/3)"},
      {UAVNAV_KEY(mdp, ee_threshold), closed(0, 1),
       "eta_th, normalised energy-efficiency threshold of (17), dimensionless"},
      {UAVNAV_KEY(mdp, ee_ref_bit_per_j), closed(0, 1e18),
       "energy efficiency that normalises EE to 1, bit/J; 0 = derived (docs/model.md)"},
      {UAVNAV_KEY(mdp, alpha1), open_closed(0, 1e6), "alpha_1, reward coefficient of (19)"},
      {UAVNAV_KEY(mdp, coverage_penalty_per_point), closed(0, 1e6),
       "end-of-episode penalty of (16) per uncovered point, in units of alpha_1"},
      {UAVNAV_KEY(mdp, observation),
       {"rich", "paper"},
       "agent state: rich (adds per-point AoI, loads, battery) or paper (Sec. V-A)"},
      // agent, agent_uavnav
      UAVNAV_AGENT_ENTRIES(agent),
      UAVNAV_AGENT_ENTRIES(agent_uavnav),
      // baseline
      {UAVNAV_KEY(baseline, greedy_tie_break),
       {"ee", "random", "first"},
       "greedy's order among equal rewards: ee (higher slot EE, then lower mean AoI, then "
       "lower index), random (seeded), first (lowest joint-action index, the pre-0.2 rule)"},
      {UAVNAV_KEY(baseline, patrol_dwell_slots), closed(1, 1000),
       "slots the patrol stays at each of its target points (arrival slot included)"},
      // planner
      {UAVNAV_KEY(planner, method),
       {"rollout", "mcts"},
       "search: rollout (every candidate rolled out once, the best first action played) or "
       "mcts (UCT over joint actions with progressive widening in the base policy's order)"},
      {UAVNAV_KEY(planner, base_policy),
       {"greedy-shaped", "greedy"},
       "policy that finishes each rollout (and ranks the candidates)"},
      {UAVNAV_KEY(planner, candidates), closed(0, 4096),
       "rollout: joint actions rolled out per decision, the base policy's best first; 0 = "
       "every action of the agents' set"},
      {UAVNAV_KEY(planner, depth_slots), closed(0, 100000),
       "slots simulated per rollout; 0 = to the end of the episode (then the planner never "
       "scores below its base policy)"},
      {UAVNAV_KEY(planner, mcts_iterations), closed(1, 1000000),
       "mcts: tree iterations per decision, one expansion and one rollout each"},
      {UAVNAV_KEY(planner, mcts_exploration), closed(0, 1000),
       "mcts: UCB1 exploration constant, in units of mdp.alpha1"},
      // oracle
      {UAVNAV_KEY(oracle, max_nodes), closed(1e3, 1e12),
       "search nodes the oracle may expand before it stops without a proof (an error)"},
  };
  return kEntries;
}

#undef UAVNAV_AGENT_ENTRIES
#undef UAVNAV_KEY

const Entry* find_entry(std::string_view key) {
  for (const Entry& e : entries()) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

bool is_section(std::string_view name) {
  return std::any_of(std::begin(kSections), std::end(kSections),
                     [&](const Section& s) { return s.name == name; });
}

// ---------------------------------------------------------------------------------------
// Formatting.

// Shortest text that reads back to the same double (std::to_chars round-trips).
std::string shortest(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = shortest_double(v);
  // "2e+09" -> "2e9": the same value, easier to read (TOML accepts both).
  const std::size_t e = s.find('e');
  if (e != std::string::npos) {
    std::size_t digits = e + 1;
    std::string exponent;
    if (s[digits] == '-') exponent += s[digits++];
    if (s[digits] == '+') ++digits;
    while (digits + 1 < s.size() && s[digits] == '0') ++digits;
    s = s.substr(0, e + 1) + exponent + s.substr(digits);
  }
  return s;
}

// As a TOML float: "2000" would read back as an integer.
std::string toml_float(double v) {
  std::string s = shortest(v);
  if (s.find_first_of(".eni") == std::string::npos) s += ".0";
  return s;
}

// Bytes from a file or the command line, made safe to print: control and non-ASCII bytes
// as \xNN, long text cut.
std::string printable(std::string_view text, std::size_t max_len = 80) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= max_len) {
      out += "...";
      break;
    }
    const auto ch = static_cast<unsigned char>(text[i]);
    if (ch >= 0x20 && ch < 0x7f) {
      out += static_cast<char>(ch);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", ch);
      out += buf;
    }
  }
  return out;
}

std::string quote_text(std::string_view text) { return std::string("\"") + printable(text) + "\""; }

// A TOML basic string (our strings are choices, but escape anyway).
std::string toml_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto ch = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (ch < 0x20 || ch == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04X", ch);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string type_name(Kind kind) {
  switch (kind) {
    case Kind::kFloat:
      return "float";
    case Kind::kInt:
      return "int";
    case Kind::kString:
      return "string";
  }
  return "?";
}

// Bounds up to ten million in full ("100000"), larger ones as "1e12".
std::string bound_text(double v) {
  if (v == std::floor(v) && std::fabs(v) <= 1e7) return std::to_string(static_cast<long>(v));
  return shortest(v);
}

std::string allowed_text(const Entry& e) {
  if (e.kind == Kind::kString) {
    std::string s = "one of";
    for (std::size_t i = 0; i < e.choices.size(); ++i) {
      s += (i == 0 ? " " : ", ");
      s += '"';
      s += e.choices[i];
      s += '"';
    }
    return s;
  }
  return std::string(e.kind == Kind::kInt ? "integer" : "float") + " in " +
         (e.range.lo_open ? "(" : "[") + bound_text(e.range.lo) + ", " + bound_text(e.range.hi) +
         (e.range.hi_open ? ")" : "]");
}

std::string value_text(const Entry& e, const Config& c) {
  switch (e.kind) {
    case Kind::kFloat:
      return toml_float(e.as_float(c));
    case Kind::kInt:
      return std::to_string(e.as_int(c));
    case Kind::kString:
      return toml_string(e.as_string(c));
  }
  return "";
}

std::string join_names(std::string_view section) {
  std::string s;
  for (const Entry& e : entries()) {
    if (e.section() != section) continue;
    if (!s.empty()) s += ", ";
    s += e.name();
  }
  return s;
}

std::string section_list() {
  std::string s;
  for (const Section& sec : kSections) {
    if (!s.empty()) s += ", ";
    s += "[" + std::string(sec.name) + "]";
  }
  return s;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)" for a near miss or the same name in another section; else "".
std::string suggestion(std::string_view key) {
  if (key.size() > 200) return "";
  const std::string_view name =
      key.substr(key.find('.') == std::string_view::npos ? 0 : key.find('.') + 1);
  const Entry* best = nullptr;
  std::size_t best_distance = 3;  // more than two edits is not a typo
  for (const Entry& e : entries()) {
    std::size_t d = edit_distance(key, e.key);
    if (e.name() == name) d = std::min<std::size_t>(d, 1);
    if (d < best_distance) {
      best_distance = d;
      best = &e;
    }
  }
  return best == nullptr ? "" : " (did you mean '" + std::string(best->key) + "'?)";
}

[[noreturn]] void unknown_key(const std::string& where, std::string_view key) {
  const std::size_t dot = key.find('.');
  if (dot == std::string_view::npos) {
    throw ConfigError(where + "unknown key '" + printable(key) +
                      "': keys are written section.name; sections: " + section_list() +
                      suggestion(key));
  }
  const std::string_view section = key.substr(0, dot);
  if (!is_section(section)) {
    throw ConfigError(where + "unknown key '" + printable(key) + "': no section [" +
                      printable(section) + "]; sections: " + section_list() + suggestion(key));
  }
  throw ConfigError(where + "unknown key '" + printable(key) + "'; valid keys of [" +
                    std::string(section) + "]: " + join_names(section) + suggestion(key));
}

// ---------------------------------------------------------------------------------------
// Values from TOML, JSON and the command line, and their assignment through the schema.

struct Value {
  enum class Type { kInt, kFloat, kString, kOther } type = Type::kOther;
  std::int64_t i = 0;
  double d = 0.0;
  std::string s;  // the string, or for kOther what it is ("a boolean", "an array")

  std::string text() const {
    switch (type) {
      case Type::kInt:
        return std::to_string(i);
      case Type::kFloat:
        return shortest(d);
      case Type::kString:
        return quote_text(s);
      case Type::kOther:
        return s;
    }
    return "";
  }
};

Value int_value(std::int64_t i) {
  Value v;
  v.type = Value::Type::kInt;
  v.i = i;
  return v;
}
Value float_value(double d) {
  Value v;
  v.type = Value::Type::kFloat;
  v.d = d;
  return v;
}
Value string_value(std::string s) {
  Value v;
  v.type = Value::Type::kString;
  v.s = std::move(s);
  return v;
}
Value other_value(std::string what) {
  Value v;
  v.s = std::move(what);
  return v;
}

Value from_toml(const toml::node& node) {
  if (const auto* p = node.as_integer()) return int_value(p->get());
  if (const auto* p = node.as_floating_point()) return float_value(p->get());
  if (const auto* p = node.as_string()) return string_value(p->get());
  if (const auto* p = node.as_boolean()) {
    return other_value(std::string("a boolean (") + (p->get() ? "true" : "false") + ")");
  }
  if (node.is_array()) return other_value("an array");
  if (node.is_table()) return other_value("a table");
  if (node.is_date()) return other_value("a date");
  if (node.is_time()) return other_value("a time");
  if (node.is_date_time()) return other_value("a date-time");
  return other_value("an unsupported value");
}

Value from_json(const nlohmann::json& j) {
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    if (u <= static_cast<std::uint64_t>(INT64_MAX)) return int_value(static_cast<std::int64_t>(u));
    return float_value(static_cast<double>(u));  // out of every int range anyway
  }
  if (j.is_number_integer()) return int_value(j.get<std::int64_t>());
  if (j.is_number_float()) return float_value(j.get<double>());
  if (j.is_string()) return string_value(j.get<std::string>());
  if (j.is_boolean()) return other_value(std::string("a boolean (") + j.dump() + ")");
  if (j.is_null()) return other_value("null");
  if (j.is_array()) return other_value("an array");
  return other_value("an object");
}

std::string key_is(const Entry& e, const std::string& value) {
  return "key '" + std::string(e.key) + "' = " + value;
}

[[noreturn]] void refuse(const std::string& where, const Entry& e, const std::string& value,
                         const std::string& reason) {
  throw ConfigError(where + key_is(e, value) + ": " + reason + "; allowed: " + allowed_text(e));
}

void check_number(const std::string& where, const Entry& e, double x, const std::string& text) {
  if (!std::isfinite(x)) refuse(where, e, text, "not a finite number");
  if (!e.range.contains(x)) refuse(where, e, text, "out of range");
}

void check_choice(const std::string& where, const Entry& e, const std::string& s) {
  if (std::find(e.choices.begin(), e.choices.end(), s) == e.choices.end()) {
    refuse(where, e, quote_text(s), "not a valid choice");
  }
}

void assign(Config& c, const Entry& e, const Value& v, const std::string& where) {
  using T = Value::Type;
  switch (e.kind) {
    case Kind::kFloat: {
      if (v.type != T::kInt && v.type != T::kFloat) {
        refuse(where, e, v.text(), "wrong type, expected a number");
      }
      const double x = v.type == T::kInt ? static_cast<double>(v.i) : v.d;
      check_number(where, e, x, v.text());
      e.as_float(c) = x + 0.0;  // -0.0 becomes +0.0, so the TOML text round-trips
      return;
    }
    case Kind::kInt: {
      if (v.type == T::kInt) {
        // Compare as int64 first: a huge value must not wrap when converted.
        if (v.i < static_cast<std::int64_t>(e.range.lo) ||
            v.i > static_cast<std::int64_t>(e.range.hi) ||
            !e.range.contains(static_cast<double>(v.i))) {
          refuse(where, e, v.text(), "out of range");
        }
        e.as_int(c) = static_cast<int>(v.i);
        return;
      }
      if (v.type == T::kFloat) {
        if (!std::isfinite(v.d)) refuse(where, e, v.text(), "not a finite number");
        if (v.d != std::floor(v.d)) refuse(where, e, v.text(), "not an integer");
        if (!e.range.contains(v.d)) refuse(where, e, v.text(), "out of range");
        e.as_int(c) = static_cast<int>(v.d);
        return;
      }
      refuse(where, e, v.text(), "wrong type, expected an integer");
    }
    case Kind::kString: {
      if (v.type != T::kString) refuse(where, e, v.text(), "wrong type, expected a string");
      check_choice(where, e, v.s);
      e.as_string(c) = v.s;
      return;
    }
  }
}

std::string location(std::string_view source, const toml::source_region& region) {
  std::string s(printable(source, 200));
  if (region.begin.line > 0) {
    s += ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
  }
  return s + ": ";
}

toml::table parse_toml(std::string_view text, std::string_view source) {
  check_toml_nesting(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(location(source, e.source()) +
                      "malformed TOML: " + printable(e.description(), 200));
  }
}

// Overlays a TOML document on `config` without the cross-key checks (those run once, after
// the overrides, so that an override can repair a file).
void merge_toml(Config& config, std::string_view text, std::string_view source) {
  const toml::table root = parse_toml(text, source);
  for (const auto& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    const std::string where = location(source, section_key.source());
    const toml::table* table = section_node.as_table();
    if (table == nullptr) {
      if (is_section(section)) {
        throw ConfigError(where + "'" + section + "' must be a table ([" + section + "]), not " +
                          from_toml(section_node).text());
      }
      unknown_key(where, section);
    }
    if (!is_section(section)) {
      throw ConfigError(where + "unknown section [" + printable(section) +
                        "]; sections: " + section_list() + suggestion(section));
    }
    for (const auto& [name_key, node] : *table) {
      const std::string key = section + "." + std::string(name_key.str());
      const Entry* entry = find_entry(key);
      if (entry == nullptr) unknown_key(location(source, name_key.source()), key);
      assign(config, *entry, from_toml(node), location(source, node.source()));
    }
  }
}

// Reads a config file; capped, and only a regular file, so that --config /dev/zero or a FIFO
// fails at once instead of filling memory or blocking.
std::string read_config_file(const std::string& path) {
  try {
    return read_file(path, std::size_t{1} << 20);
  } catch (const InputError& e) {
    throw ConfigError(std::string("config file: ") + printable(e.what(), 300));
  }
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

// ---------------------------------------------------------------------------------------
// Cross-key checks.

std::string num(double v) { return shortest(v); }

[[noreturn]] void inconsistent(const std::string& what, const std::string& rule) {
  throw ConfigError("inconsistent configuration: " + what + ": " + rule);
}

void check_combinations(const Config& c) {
  const ScenarioConfig& s = c.scenario;
  if (s.num_points < s.num_uavs + 1) {
    inconsistent("scenario.num_points = " + std::to_string(s.num_points) +
                     ", scenario.num_uavs = " + std::to_string(s.num_uavs),
                 "need num_points >= num_uavs + 1 (the BS point plus a point per UAV)");
  }
  if (s.uav_altitude_min_m > s.uav_altitude_max_m) {
    inconsistent("scenario.uav_altitude_min_m = " + num(s.uav_altitude_min_m) +
                     ", scenario.uav_altitude_max_m = " + num(s.uav_altitude_max_m),
                 "need uav_altitude_min_m <= uav_altitude_max_m");
  }
  const double reach_m = c.propulsion.max_speed_mps * s.slot_s;
  if (s.min_separation_m > reach_m) {
    inconsistent("scenario.min_separation_m = " + num(s.min_separation_m) +
                     ", propulsion.max_speed_mps = " + num(c.propulsion.max_speed_mps) +
                     ", scenario.slot_s = " + num(s.slot_s),
                 "no link is flyable in one slot: need min_separation_m <= max_speed_mps * "
                 "slot_s = " +
                     num(reach_m) + " m");
  }
  if (s.min_separation_m > s.area_m / 2) {
    inconsistent("scenario.min_separation_m = " + num(s.min_separation_m) +
                     ", scenario.area_m = " + num(s.area_m),
                 "need min_separation_m <= area_m / 2, so that points fit around the BS at "
                 "the centre");
  }
  // Random sequential placement of disks of diameter min_separation_m jams at about 55% of
  // the plane; 45% of the square that holds the disks leaves the generator a margin.
  const double disk_m2 = std::numbers::pi * (s.min_separation_m / 2) * (s.min_separation_m / 2);
  const double holder_m2 = (s.area_m + s.min_separation_m) * (s.area_m + s.min_separation_m);
  if (s.num_points * disk_m2 > 0.45 * holder_m2) {
    const int fit = static_cast<int>(0.45 * holder_m2 / disk_m2);
    inconsistent("scenario.num_points = " + std::to_string(s.num_points) +
                     ", scenario.min_separation_m = " + num(s.min_separation_m) +
                     ", scenario.area_m = " + num(s.area_m),
                 "the points do not fit: need num_points * pi * (min_separation_m/2)^2 <= "
                 "0.45 * (area_m + min_separation_m)^2, i.e. at most " +
                     std::to_string(fit) + " points");
  }
  if (s.num_points >= 3 && s.max_degree < 2) {
    inconsistent("scenario.max_degree = " + std::to_string(s.max_degree) +
                     ", scenario.num_points = " + std::to_string(s.num_points),
                 "a connected graph of 3 or more points needs max_degree >= 2");
  }
  if (s.max_degree < s.num_uavs) {
    inconsistent("scenario.max_degree = " + std::to_string(s.max_degree) +
                     ", scenario.num_uavs = " + std::to_string(s.num_uavs),
                 "the BS point needs a link per UAV (docs/model.md): need max_degree >= "
                 "num_uavs");
  }
  std::int64_t joint_actions = 1;
  for (int u = 0; u < s.num_uavs; ++u) joint_actions *= s.max_degree + 1;
  if (joint_actions > kMaxJointActions) {
    inconsistent(
        "scenario.max_degree = " + std::to_string(s.max_degree) +
            ", scenario.num_uavs = " + std::to_string(s.num_uavs),
        "the joint action space (max_degree + 1)^num_uavs = " + std::to_string(joint_actions) +
            " exceeds " + std::to_string(kMaxJointActions) + " Q-network outputs");
  }
  if (s.num_devices_max != 0 && s.num_devices_max < s.num_devices) {
    inconsistent("scenario.num_devices_max = " + std::to_string(s.num_devices_max) +
                     ", scenario.num_devices = " + std::to_string(s.num_devices),
                 "need num_devices_max = 0 (fixed count) or num_devices_max >= num_devices");
  }
  // Staying at a point means loitering at the minimum-power speed (k2 / (3 k1))^(1/4).
  const double loiter_mps = std::pow(c.propulsion.k2 / (3 * c.propulsion.k1), 0.25);
  if (!(loiter_mps <= c.propulsion.max_speed_mps)) {
    inconsistent(
        "propulsion.k1 = " + num(c.propulsion.k1) + ", propulsion.k2 = " + num(c.propulsion.k2) +
            ", propulsion.max_speed_mps = " + num(c.propulsion.max_speed_mps),
        "the loiter speed (k2 / (3 k1))^(1/4) = " + num(loiter_mps) + " m/s exceeds max_speed_mps");
  }
  for (const auto& [section, a] : {std::pair<std::string, const AgentConfig&>{"agent", c.agent},
                                   {"agent_uavnav", c.agent_uavnav}}) {
    if (a.batch_size > a.replay_capacity) {
      inconsistent(section + ".batch_size = " + std::to_string(a.batch_size) + ", " + section +
                       ".replay_capacity = " + std::to_string(a.replay_capacity),
                   "need batch_size <= replay_capacity");
    }
    if (a.epsilon_end > a.epsilon_start) {
      inconsistent(section + ".epsilon_end = " + num(a.epsilon_end) + ", " + section +
                       ".epsilon_start = " + num(a.epsilon_start),
                   "exploration decays: need epsilon_end <= epsilon_start");
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Public API.

const std::vector<ConfigKeyInfo>& config_schema() {
  static const std::vector<ConfigKeyInfo> kInfo = [] {
    const Config defaults;
    std::vector<ConfigKeyInfo> info;
    for (const Entry& e : entries()) {
      info.push_back({std::string(e.key), type_name(e.kind), allowed_text(e),
                      std::string(e.description), value_text(e, defaults)});
    }
    return info;
  }();
  return kInfo;
}

std::string config_to_toml(const Config& config) {
  std::string out =
      "# uavnav configuration: every parameter, defaults from the paper's Table I and the\n"
      "# docs/model.md. Read with --config FILE.toml; override one value with\n"
      "# --set section.key=value. `uavnav config --describe` lists the keys.\n";
  for (const Section& section : kSections) {
    out += "\n[" + std::string(section.name) + "]  # " + std::string(section.description) + "\n";
    for (const Entry& e : entries()) {
      if (e.section() != section.name) continue;
      out += "# " + std::string(e.description) + "; " + allowed_text(e) + "\n";
      out += std::string(e.name()) + " = " + value_text(e, config) + "\n";
    }
  }
  return out;
}

Config config_from_toml(std::string_view toml_text, std::string_view source_name) {
  Config config;
  merge_toml(config, toml_text, source_name);
  validate_config(config);
  return config;
}

Config load_config_file(const std::string& path) {
  return config_from_toml(read_config_file(path), path);
}

void apply_override(Config& config, std::string_view assignment) {
  const std::string where = "--set " + printable(assignment) + ": ";
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    throw ConfigError(where + "expected KEY=VALUE, e.g. scenario.num_points=14");
  }
  const std::string_view key = trim(assignment.substr(0, eq));
  const std::string_view text = trim(assignment.substr(eq + 1));
  const Entry* entry = find_entry(key);
  if (entry == nullptr) unknown_key(where, key);

  Value value;
  bool parsed = false;
  try {
    const std::string line = "v = " + std::string(text);
    check_toml_nesting(line, "--set " + std::string(key));
    const toml::table t = toml::parse(std::string_view(line), std::string_view("--set"));
    // One value only: "1\n[agent]\n..." must not smuggle in more.
    if (t.size() == 1 && t.contains("v")) {
      value = from_toml(*t.get("v"));
      parsed = true;
    }
  } catch (const toml::parse_error&) {
  }
  if (entry->kind == Kind::kString && (!parsed || value.type != Value::Type::kString)) {
    value = string_value(std::string(text));  // bare word: --set mdp.observation=paper
  } else if (!parsed) {
    refuse(where, *entry, quote_text(text), "not a TOML value");
  }
  assign(config, *entry, value, where);
}

void validate_config(const Config& config) {
  const std::string where;
  for (const Entry& e : entries()) {
    switch (e.kind) {
      case Kind::kFloat:
        check_number(where, e, e.as_float(config), shortest(e.as_float(config)));
        break;
      case Kind::kInt:
        check_number(where, e, e.as_int(config), std::to_string(e.as_int(config)));
        break;
      case Kind::kString:
        check_choice(where, e, e.as_string(config));
        break;
    }
  }
  check_combinations(config);
}

Config make_config(const std::string& config_path, const std::vector<std::string>& overrides) {
  Config config;
  if (!config_path.empty()) merge_toml(config, read_config_file(config_path), config_path);
  for (const std::string& o : overrides) apply_override(config, o);
  validate_config(config);
  return config;
}

nlohmann::json config_to_json(const Config& config) {
  nlohmann::json j = nlohmann::json::object();
  for (const Entry& e : entries()) {
    nlohmann::json& slot = j[std::string(e.section())][std::string(e.name())];
    switch (e.kind) {
      case Kind::kFloat:
        slot = e.as_float(config);
        break;
      case Kind::kInt:
        slot = e.as_int(config);
        break;
      case Kind::kString:
        slot = e.as_string(config);
        break;
    }
  }
  return j;
}

Config config_from_json(const nlohmann::json& json) {
  const std::string where = "config JSON: ";
  if (!json.is_object()) {
    throw ConfigError(where + "expected an object of sections, got " + from_json(json).text());
  }
  Config config;
  for (const auto& [section, body] : json.items()) {
    if (!is_section(section)) {
      throw ConfigError(where + "unknown section '" + printable(section) +
                        "'; sections: " + section_list() + suggestion(section));
    }
    if (!body.is_object()) {
      throw ConfigError(where + "section '" + section + "' must be an object, not " +
                        from_json(body).text());
    }
    for (const auto& [name, value] : body.items()) {
      const std::string key = section + "." + name;
      const Entry* entry = find_entry(key);
      if (entry == nullptr) unknown_key(where, key);
      assign(config, *entry, from_json(value), where);
    }
  }
  validate_config(config);
  return config;
}

void check_toml_nesting(std::string_view text, std::string_view source, int max_depth) {
  int depth = 0;      // open [ and { outside strings
  int key_parts = 1;  // parts of the dotted key or header being read
  int line = 1;
  bool in_key = true;      // reading a key: line start, a header, after '{' or ','
  bool line_start = true;  // only whitespace and '[' so far on this line
  const auto refuse = [&](const std::string& what) {
    throw ConfigError(std::string(printable(source, 200)) + ":" + std::to_string(line) + ": " +
                      what + " (at most " + std::to_string(max_depth) + " allowed)");
  };
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      key_parts = 1;
      in_key = depth == 0 || in_key;
      line_start = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    const bool header = c == '[' && line_start;  // [table] or [[array of tables]]
    line_start = line_start && c == '[';
    if (c == '#') {  // comment to the end of the line
      while (i + 1 < n && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {  // basic, literal and multi-line strings
      const bool triple = i + 2 < n && text[i + 1] == c && text[i + 2] == c;
      const std::size_t quote = triple ? 3 : 1;
      i += quote;
      for (; i < n; ++i) {
        if (text[i] == '\n') ++line;
        if (c == '"' && text[i] == '\\') {
          ++i;
          continue;
        }
        if (text[i] == c && (!triple || (i + 2 < n && text[i + 1] == c && text[i + 2] == c))) {
          i += quote - 1;
          break;
        }
      }
      continue;
    }
    if (c == '[' || c == '{') {
      if (++depth > max_depth) refuse("arrays, inline tables or headers nested too deeply");
      in_key = c == '{' || header;
      key_parts = 1;
    } else if (c == ']' || c == '}') {
      depth = depth > 0 ? depth - 1 : 0;
    } else if (c == ',') {
      key_parts = 1;
      in_key = true;
    } else if (c == '=') {
      in_key = false;
      key_parts = 1;
    } else if (c == '.' && in_key) {
      if (++key_parts > max_depth) refuse("a dotted key or table header with too many parts");
    }
  }
}

ObservationKind parse_observation(const std::string& name) {
  if (name == "rich") return ObservationKind::kRich;
  if (name == "paper") return ObservationKind::kPaper;
  throw ConfigError("mdp.observation = \"" + printable(name) + "\": must be \"rich\" or \"paper\"");
}

bool operator==(const Config& a, const Config& b) {
  for (const Entry& e : entries()) {
    switch (e.kind) {
      case Kind::kFloat:
        if (e.as_float(a) != e.as_float(b)) return false;
        break;
      case Kind::kInt:
        if (e.as_int(a) != e.as_int(b)) return false;
        break;
      case Kind::kString:
        if (e.as_string(a) != e.as_string(b)) return false;
        break;
    }
  }
  return true;
}

}  // namespace uavnav
