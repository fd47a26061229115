// The UAV-BS relay environment: slot dynamics of Sections III-V of arXiv:2003.04816.
// The slot order and every definition are documented in docs/model.md.
#include "uavnav/env/uav_env.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>

#include "env/simd/gain_table.hpp"
#include "uavnav/channel/air_to_ground.hpp"
#include "uavnav/channel/backhaul.hpp"
#include "uavnav/channel/units.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/core/simd_level.hpp"
#include "uavnav/energy/propulsion.hpp"
#include "uavnav/env/config_rules.hpp"

namespace uavnav::env {

namespace {
// UAVs are bits of a 32-bit mask (active UAVs, visitors of a point).
constexpr int kMaxUavs = 32;
}  // namespace

using scenario::kBsPoint;

// Immutable per-episode data, shared by a state and its clones (copy_from copies a pointer).
struct UavState::Episode {
  scenario::EpisodeLayout layout;
  int num_devices = 0;
  int num_device_points = 0;  // points other than b with >= 1 device
  double ee_ref_bit_per_j = 1.0;
  double subchannel_bandwidth_hz = 0.0;         // beta_u / |I|, eq. (5)
  double bits_per_log2_unit = 0.0;              // subchannel bandwidth * slot_s
  std::vector<int> device_point;                // per device
  std::vector<std::uint8_t> point_has_devices;  // per point (b: 0)
  std::vector<double> device_x_m, device_y_m;   // per device (layout.devices, as arrays)
  std::vector<int> cov_start;                   // CSR: devices within coverage of point p
  std::vector<int> cov_devices;                 //   (horizontal distance <= coverage_radius_m)
  // The same list with what a slot reads of each covered device, packed in coverage order.
  struct Covered {
    double x_m, y_m;
    int device, point;
  };
  std::vector<Covered> covered;
  // eq. (3) received power of every device at every UAV over every point, [(p * U + u) * I + i]
  // (interference, eq. 4, comes from any device another UAV serves, at any distance), and the
  // same for the covered devices, packed per (point, UAV) in coverage order for association:
  // [cov_start[p] * U + u * n_p + k], n_p = cov_start[p + 1] - cov_start[p].
  std::vector<double> gain_w;  // empty under GainStorage::kOnDemand
  std::vector<double> cov_gain_w;
  bool devices_in_table = false;  // kOnDemand: every device inside the table's box
};

namespace {

// Lower bound of log2(1 + x) for x >= 1: the binary exponent of x (floor(log2 x)).
inline double log2_1p_lower_bound(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  return static_cast<double>(static_cast<int>((bits >> 52) & 0x7FF) - 1023);
}

void check_explicit_graph(const scenario::TrajectoryGraph& g, const Config& config) {
  const int n = g.num_points();
  if (n < 1 || static_cast<int>(g.adjacency.size()) != n)
    throw ConfigError("explicit graph: points and adjacency sizes differ or are empty");
  if (g.num_uavs() < 1 || g.num_uavs() > n)
    throw ConfigError("explicit graph: needs 1..num_points UAV altitudes");
  const double max_link_m = config.propulsion.max_speed_mps * config.scenario.slot_s;
  for (int p = 0; p < n; ++p) {
    if (g.degree(p) > g.max_degree)
      throw ConfigError("explicit graph: point " + std::to_string(p) + " exceeds max_degree");
    for (size_t k = 0; k < g.adjacency[p].size(); ++k) {
      const scenario::Link& l = g.adjacency[p][k];
      if (l.to < 0 || l.to >= n || l.to == p || (k > 0 && g.adjacency[p][k - 1].to >= l.to) ||
          g.link_length_m(l.to, p) != l.length_m || !(l.length_m > 0.0) || l.length_m > max_link_m)
        throw ConfigError("explicit graph: bad link at point " + std::to_string(p) +
                          " (must be symmetric, sorted, 0 < length <= max_speed_mps * slot_s)");
    }
  }
  for (double h : g.uav_altitudes_m)
    if (!(h > 0.0)) throw ConfigError("explicit graph: UAV altitudes must be > 0");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// UavGame

UavGame::UavGame(const Config& config, std::uint64_t run_seed, GainStorage storage)
    : UavGame(config, scenario::generate_graph(config, scenario::graph_seed_of(config, run_seed)),
              storage) {}

UavGame::UavGame(const Config& config, scenario::TrajectoryGraph graph, GainStorage storage)
    : config_(config), graph_(std::move(graph)), gain_storage_(storage) {
  check_explicit_graph(graph_, config_);
  init_tables();
}

UavGame::~UavGame() = default;

void UavGame::init_tables() {
  const auto& sc = config_.scenario;
  const auto& prop = config_.propulsion;
  num_uavs_ = graph_.num_uavs();
  num_points_ = graph_.num_points();
  moves_per_uav_ = graph_.max_degree + 1;
  double actions = 1.0;
  for (int u = 0; u < num_uavs_; ++u) actions *= moves_per_uav_;
  if (actions > kMaxJointActions) {
    throw ConfigError("(scenario.max_degree + 1)^scenario.num_uavs = " + std::to_string(actions) +
                      " joint actions: too many (at most " + std::to_string(kMaxJointActions) +
                      ")");
  }
  num_actions_ = static_cast<int>(actions);
  if (num_uavs_ > kMaxUavs) {
    throw ConfigError("scenario.num_uavs must be <= " + std::to_string(kMaxUavs));
  }
  rich_observation_ = parse_observation(config_.mdp.observation) == ObservationKind::kRich;
  if (!(sc.slot_s > 0.0) || sc.horizon_slots < 1)
    throw ConfigError("scenario.slot_s must be > 0 and scenario.horizon_slots >= 1");
  if (!(config_.mdp.aoi_ref_slots > 0.0)) throw ConfigError("mdp.aoi_ref_slots must be > 0");
  if (!(prop.battery_j > 0.0)) throw ConfigError("propulsion.battery_j must be > 0");
  observation_size_ = 3 * num_uavs_ + 4;
  {  // the observation's parts an episode does not change: point positions, UAV altitudes
    const auto clamp01 = [](double x) { return static_cast<float>(std::clamp(x, 0.0, 1.0)); };
    const double inv_area = 1.0 / graph_.area_m;
    const double h_max =
        std::max(sc.uav_altitude_max_m,
                 *std::max_element(graph_.uav_altitudes_m.begin(), graph_.uav_altitudes_m.end()));
    static_observation_.clear();
    for (int p = 0; p < num_points_; ++p) {
      static_observation_.push_back(clamp01(graph_.points[p].x_m * inv_area));
      static_observation_.push_back(clamp01(graph_.points[p].y_m * inv_area));
    }
    for (int u = 0; u < num_uavs_; ++u)
      static_observation_.push_back(clamp01(graph_.uav_altitudes_m[u] / h_max));
    // The AoI of a point (eq. 13) is an age in slots, 0..horizon; the owner an index or -1.
    observed_aoi_.resize(static_cast<size_t>(sc.horizon_slots) + 1);
    for (int age = 0; age <= sc.horizon_slots; ++age)
      observed_aoi_[age] = clamp01(std::min(1.0, age / config_.mdp.aoi_ref_slots));
    observed_owner_.assign(1, 0.0f);
    for (int u = 0; u < num_uavs_; ++u) observed_owner_.push_back(clamp01((u + 1.0) / num_uavs_));
  }
  if (rich_observation_) observation_size_ += 2 * num_points_ + 2 * num_uavs_ + 1;

  loiter_speed_mps_ = energy::min_power_speed_mps(prop);
  loiter_power_w_ = energy::fixed_wing_power_w(loiter_speed_mps_, 0.0, prop);

  // Speed classes: 0 = loiter, 1 + k = the k-th undirected link (lower endpoint first).
  speed_class_mps_.assign(1, loiter_speed_mps_);
  std::vector<double> class_length_m{0.0};
  std::vector<int> link_class(static_cast<size_t>(num_points_) * num_points_, -1);
  for (int a = 0; a < num_points_; ++a)
    for (const auto& l : graph_.adjacency[a])
      if (a < l.to) {
        link_class[a * num_points_ + l.to] = link_class[l.to * num_points_ + a] =
            static_cast<int>(class_length_m.size());
        class_length_m.push_back(l.length_m);
        speed_class_mps_.push_back(l.length_m / sc.slot_s);
      }
  const int num_classes = static_cast<int>(speed_class_mps_.size());
  point_num_moves_.resize(num_points_);
  for (int p = 0; p < num_points_; ++p) point_num_moves_[p] = graph_.degree(p) + 1;
  move_target_.assign(static_cast<size_t>(num_points_) * moves_per_uav_, -1);
  move_speed_id_.assign(move_target_.size(), -1);
  for (int p = 0; p < num_points_; ++p) {
    move_target_[p * moves_per_uav_] = p;
    move_speed_id_[p * moves_per_uav_] = 0;
    for (int k = 0; k < graph_.degree(p); ++k) {
      const int q = graph_.adjacency[p][k].to;
      move_target_[p * moves_per_uav_ + k + 1] = q;
      move_speed_id_[p * moves_per_uav_ + k + 1] = link_class[p * num_points_ + q];
    }
  }
  // eqs. (9)-(11): energy of a slot depends on the link flown and the previous speed only.
  flight_energy_j_.assign(static_cast<size_t>(num_classes) * num_classes, 0.0);
  flight_speed_mps_.assign(flight_energy_j_.size(), 0.0);
  for (int prev = 0; prev < num_classes; ++prev)
    for (int c = 0; c < num_classes; ++c) {
      const energy::SlotFlight f =
          energy::fly_slot(class_length_m[c], speed_class_mps_[prev], sc.slot_s, prop);
      flight_energy_j_[prev * num_classes + c] = f.energy_j;
      flight_speed_mps_[prev * num_classes + c] = f.speed_mps;
    }
  min_flight_energy_j_ = *std::min_element(flight_energy_j_.begin(), flight_energy_j_.end());
  max_flight_energy_j_ = *std::max_element(flight_energy_j_.begin(), flight_energy_j_.end());
  // eqs. (6)-(7): backhaul capacity of UAV u at point p.
  const auto& bh = config_.backhaul;
  const double bh_tx_w = channel::dbm_to_w(bh.tx_power_dbm);
  backhaul_tx_w_ = bh_tx_w;
  uplink_noise_w_ = channel::dbm_to_w(config_.uplink.noise_dbm);
  sinr_threshold_linear_ = channel::db_to_ratio(config_.uplink.sinr_threshold_db);
  const double bh_noise_w = channel::dbm_to_w(bh.noise_dbm);
  backhaul_capacity_bps_.assign(static_cast<size_t>(num_points_) * num_uavs_, 0.0);
  const scenario::Point& b = graph_.points[kBsPoint];
  for (int p = 0; p < num_points_; ++p) {
    const double ground_m = std::hypot(graph_.points[p].x_m - b.x_m, graph_.points[p].y_m - b.y_m);
    for (int u = 0; u < num_uavs_; ++u) {
      const double dist_m = std::hypot(ground_m, graph_.uav_altitudes_m[u]);
      const double rx_w = channel::friis_received_power_w(bh_tx_w, bh.gain_tx_dbi, bh.gain_rx_dbi,
                                                          dist_m, bh.carrier_freq_hz);
      backhaul_capacity_bps_[p * num_uavs_ + u] =
          channel::backhaul_capacity_bps(rx_w, bh_noise_w, bh.bandwidth_hz, ground_m, bh.range_m);
    }
  }
  // eqs. (1)-(3) per UAV altitude over the ground distance; reset interpolates it.
  const auto& up = config_.uplink;
  const double up_tx_w = channel::dbm_to_w(up.tx_power_dbm);
  const double max_ground_m = graph_.area_m * std::sqrt(2.0) + 2.0 * sc.device_spread_m + 10.0;
  gain_table_size_ = static_cast<int>(std::ceil(max_ground_m / kGainStepM)) + 4;
  gain_table_w_.resize(static_cast<size_t>(num_uavs_) * gain_table_size_);
  for (int u = 0; u < num_uavs_; ++u)
    for (int k = 0; k < gain_table_size_; ++k)
      gain_table_w_[static_cast<size_t>(u) * gain_table_size_ + k] = channel::received_power_w(
          up_tx_w, channel::mean_path_loss_db(graph_.uav_altitudes_m[u], k * kGainStepM, up));
  // An upper bound of the interference power at UAV u over point p of any device another UAV
  // serves from point q: that device is within coverage_radius_m of q, so at least
  // d(p, q) - coverage_radius_m from p, and the interpolated power there is at most
  // 2 x the largest table node from two nodes before that distance on (the interpolation
  // weights' absolute values sum to <= 1.625). Valid for devices inside the table's range.
  {
    std::vector<double> suffix_max(gain_table_size_ + 1, 0.0);
    interference_bound_w_.assign(static_cast<size_t>(num_points_) * num_points_ * num_uavs_, 0.0);
    for (int u = 0; u < num_uavs_; ++u) {
      const double* row = &gain_table_w_[static_cast<size_t>(u) * gain_table_size_];
      for (int k = gain_table_size_ - 1; k >= 0; --k)
        suffix_max[k] = std::max(suffix_max[k + 1], row[k]);
      for (int p = 0; p < num_points_; ++p)
        for (int q = 0; q < num_points_; ++q) {
          const double d_m = std::hypot(graph_.points[p].x_m - graph_.points[q].x_m,
                                        graph_.points[p].y_m - graph_.points[q].y_m) -
                             up.coverage_radius_m;
          const int k0 = std::clamp(static_cast<int>(std::floor(d_m / kGainStepM)) - 2, 0,
                                    gain_table_size_ - 1);
          interference_bound_w_[(static_cast<size_t>(p) * num_points_ + q) * num_uavs_ + u] =
              2.0 * suffix_max[k0];
        }
    }
    // Devices in this box are within the table's range of every point (max_ground_m).
    table_box_lo_m_ = -sc.device_spread_m;
    table_box_hi_m_ = graph_.area_m + sc.device_spread_m;
  }
  fill_gains_avx512_ = selected_simd_level() == SimdLevel::kAvx512;
  action_digit_.resize(static_cast<size_t>(num_actions_) * num_uavs_);
  for (int a = 0; a < num_actions_; ++a) {
    int rest = a;
    for (int u = 0; u < num_uavs_; ++u) {
      action_digit_[a * num_uavs_ + u] = rest % moves_per_uav_;
      rest /= moves_per_uav_;
    }
  }
}

double UavGame::uplink_gain_w(int u, double ground_m) const {
  double gain_w;
  if (simd::interpolate_gain(gain_table_w_.data() + static_cast<std::size_t>(u) * gain_table_size_,
                             gain_table_size_, ground_m, &gain_w))
    return gain_w;
  return exact_uplink_gain_w(u, ground_m);
}

simd::FillGainsFn UavGame::fill_gains_fn() const {
#if defined(__x86_64__)
  if (fill_gains_avx512_) return simd::fill_gains_avx512;
#endif
  return simd::fill_gains_scalar;
}

double UavGame::exact_uplink_gain_w(int u, double ground_m) const {
  return channel::received_power_w(
      channel::dbm_to_w(config_.uplink.tx_power_dbm),
      channel::mean_path_loss_db(graph_.uav_altitudes_m[u], ground_m, config_.uplink));
}

int UavGame::encode_action(std::span<const int> moves) const {
  if (static_cast<int>(moves.size()) != num_uavs_)
    throw std::invalid_argument("encode_action: one move per UAV expected");
  int a = 0;
  for (int u = num_uavs_ - 1; u >= 0; --u) {
    if (moves[u] < 0 || moves[u] >= moves_per_uav_)
      throw std::invalid_argument("encode_action: move out of range");
    a = a * moves_per_uav_ + moves[u];
  }
  return a;
}

void UavGame::decode_action(int joint_action, std::span<int> moves) const {
  if (joint_action < 0 || joint_action >= num_actions_ ||
      static_cast<int>(moves.size()) != num_uavs_)
    throw std::invalid_argument("decode_action: bad joint action or span size");
  for (int u = 0; u < num_uavs_; ++u) moves[u] = action_digit_[joint_action * num_uavs_ + u];
}

int UavGame::move_target(int point, int move) const {
  if (point < 0 || point >= num_points_ || move < 0 || move >= moves_per_uav_) return -1;
  return move_target_[point * moves_per_uav_ + move];
}

double UavGame::ee_ref_bit_per_j(int num_devices) const {
  if (config_.mdp.ee_ref_bit_per_j > 0.0) return config_.mdp.ee_ref_bit_per_j;
  // All generated data collected (uplink) and delivered (backhaul), both counted by eq. (12),
  // at the cheapest flight power of every UAV (loitering).
  const double ref =
      2.0 * num_devices * config_.data.device_rate_bps / (num_uavs_ * loiter_power_w_);
  return ref > 0.0 ? ref : 1.0;
}

std::unique_ptr<State> UavGame::new_initial_state(std::uint64_t episode_seed) const {
  return new_state(episode_seed);
}

std::unique_ptr<UavState> UavGame::new_state(std::uint64_t episode_seed) const {
  auto state = std::make_unique<UavState>(*this);
  reset(*state, scenario::draw_episode(graph_, config_, episode_seed));
  return state;
}

std::unique_ptr<UavState> UavGame::new_state(const scenario::EpisodeLayout& layout) const {
  auto state = std::make_unique<UavState>(*this);
  reset(*state, layout);
  return state;
}

void UavGame::reset(State& state, std::uint64_t episode_seed) const {
  auto* s = dynamic_cast<UavState*>(&state);
  if (s == nullptr || s->game_ != this)
    throw std::invalid_argument("UavGame::reset: state of another game");
  thread_local scenario::EpisodeLayout layout;  // storage reused: no allocation per reset
  scenario::draw_episode(graph_, config_, episode_seed, layout);
  reset(*s, layout);
}

void UavGame::reset(UavState& s, const scenario::EpisodeLayout& layout) const {
  if (s.game_ != this) throw std::invalid_argument("UavGame::reset: state of another game");
  const int P = num_points_, U = num_uavs_;
  const int I = static_cast<int>(layout.devices.size());
  if (static_cast<int>(layout.uav_start_points.size()) != U)
    throw std::invalid_argument("layout: one start point per UAV expected");
  for (int u = 0; u < U; ++u) {
    const int p = layout.uav_start_points[u];
    if (p < 0 || p >= P) throw std::invalid_argument("layout: start point out of range");
    for (int v = 0; v < u; ++v)
      if (layout.uav_start_points[v] == p)
        throw std::invalid_argument("layout: start points must be distinct");
  }
  for (const auto& d : layout.devices)
    if (d.point < 0 || d.point >= P)
      throw std::invalid_argument("layout: device point out of range");

  // Reuse the episode storage unless a clone still shares it.
  std::shared_ptr<UavState::Episode> ep;
  if (s.dyn_.episode && s.dyn_.episode.use_count() == 1)
    ep = std::const_pointer_cast<UavState::Episode>(s.dyn_.episode);
  else
    ep = std::make_shared<UavState::Episode>();
  s.dyn_.episode.reset();
  ep->layout = layout;
  ep->num_devices = I;
  ep->ee_ref_bit_per_j = ee_ref_bit_per_j(I);
  ep->subchannel_bandwidth_hz = I > 0 ? config_.uplink.bandwidth_hz / I : 0.0;
  ep->bits_per_log2_unit = ep->subchannel_bandwidth_hz * config_.scenario.slot_s;
  ep->device_point.resize(I);
  ep->point_has_devices.assign(P, 0);
  for (int i = 0; i < I; ++i) {
    ep->device_point[i] = layout.devices[i].point;
    if (layout.devices[i].point != kBsPoint) ep->point_has_devices[layout.devices[i].point] = 1;
  }
  ep->num_device_points = 0;
  for (int p = 0; p < P; ++p) ep->num_device_points += ep->point_has_devices[p];
  // Coverage (horizontal distance <= coverage_radius_m) and eq. (3) received powers.
  const double r2 = config_.uplink.coverage_radius_m * config_.uplink.coverage_radius_m;
  ep->device_x_m.resize(I);
  ep->device_y_m.resize(I);
  for (int i = 0; i < I; ++i) {
    ep->device_x_m[i] = layout.devices[i].x_m;
    ep->device_y_m[i] = layout.devices[i].y_m;
  }
  // Branch-free compaction: every device is written, the count advances for the covered ones.
  ep->cov_start.assign(P + 1, 0);
  ep->cov_devices.resize(static_cast<std::size_t>(P) * I + 1);
  int* cov = ep->cov_devices.data();
  const double* dev_x = ep->device_x_m.data();
  const double* dev_y = ep->device_y_m.data();
  int n_cov = 0;
  for (int p = 0; p < P; ++p) {
    for (int i = 0; i < I; ++i) {
      cov[n_cov] = i;
      n_cov += ground_distance2_m2(p, dev_x[i], dev_y[i]) <= r2;
    }
    ep->cov_start[p + 1] = n_cov;
  }
  ep->cov_devices.resize(n_cov);
  // kTable: the whole table (the vector kernel where the CPU has one; the same bits), then the
  // packed rows from it. kOnDemand: the packed rows alone, with the same arithmetic.
  ep->covered.resize(n_cov);
  ep->cov_gain_w.resize(static_cast<std::size_t>(n_cov) * U);
  if (gain_storage_ == GainStorage::kTable) {
    ep->gain_w.resize(static_cast<std::size_t>(P) * U * I);
    const simd::GainTable table{gain_table_w_.data(), gain_table_size_, U};
    const simd::FillGainsFn fill = fill_gains_fn();
    for (int p = 0; p < P; ++p) {
      double* rows = ep->gain_w.data() + static_cast<std::size_t>(p) * U * I;
      const double px = graph_.points[p].x_m, py = graph_.points[p].y_m;
      if (!fill(table, px, py, dev_x, dev_y, I, rows, static_cast<std::size_t>(I)))
        for (int i = 0; i < I; ++i) {  // a device beyond the table (explicit layouts only)
          const double ground_m = std::sqrt(ground_distance2_m2(p, dev_x[i], dev_y[i]));
          for (int u = 0; u < U; ++u) rows[u * I + i] = uplink_gain_w(u, ground_m);
        }
    }
  } else {
    ep->gain_w.clear();
    ep->devices_in_table = true;  // what the interference bound needs (init_tables)
    for (int i = 0; i < I; ++i)
      ep->devices_in_table &= dev_x[i] >= table_box_lo_m_ && dev_x[i] <= table_box_hi_m_ &&
                              dev_y[i] >= table_box_lo_m_ && dev_y[i] <= table_box_hi_m_;
  }
  thread_local std::vector<double> cov_x_m, cov_y_m;  // kOnDemand: one point's covered devices
  for (int p = 0; p < P; ++p) {
    const int first = ep->cov_start[p], n_p = ep->cov_start[p + 1] - first;
    double* rows = ep->cov_gain_w.data() + static_cast<std::size_t>(first) * U;  // [u * n_p + k]
    for (int k = 0; k < n_p; ++k) {
      const int i = cov[first + k];
      ep->covered[first + k] = {dev_x[i], dev_y[i], i, ep->device_point[i]};
      if (!ep->gain_w.empty())
        for (int u = 0; u < U; ++u)
          rows[u * n_p + k] = ep->gain_w[(static_cast<std::size_t>(p) * U + u) * I + i];
    }
    if (!ep->gain_w.empty() || n_p == 0) continue;
    // kOnDemand: the table kernel on the covered devices alone (the same bits as the table).
    cov_x_m.resize(static_cast<std::size_t>(n_p));
    cov_y_m.resize(static_cast<std::size_t>(n_p));
    for (int k = 0; k < n_p; ++k) {
      cov_x_m[k] = dev_x[cov[first + k]];
      cov_y_m[k] = dev_y[cov[first + k]];
    }
    const simd::GainTable table{gain_table_w_.data(), gain_table_size_, U};
    if (!fill_gains_fn()(table, graph_.points[p].x_m, graph_.points[p].y_m, cov_x_m.data(),
                         cov_y_m.data(), n_p, rows, static_cast<std::size_t>(n_p)))
      for (int k = 0; k < n_p; ++k) {  // a device beyond the table (explicit layouts only)
        const double ground_m = std::sqrt(ground_distance2_m2(p, cov_x_m[k], cov_y_m[k]));
        for (int u = 0; u < U; ++u) rows[u * n_p + k] = uplink_gain_w(u, ground_m);
      }
  }
  s.reset_from(std::move(ep));
}

// ---------------------------------------------------------------------------------------------
// UavState

UavState::UavState(const UavGame& game) : game_(&game) {
  const int U = game.num_uavs_, P = game.num_points_;
  const auto& sc = game.config_.scenario;
  const int max_devices = std::max(sc.num_devices, sc.num_devices_max);
  dyn_.uav_point.assign(U, 0);
  dyn_.uav_speed_class.assign(U, 0);
  dyn_.battery_j.assign(U, 0.0);
  dyn_.owner.assign(P, -1);
  dyn_.visitors.assign(P, 0);
  dyn_.buffer_bits.reserve(max_devices);
  dyn_.carried_bits.assign(U, 0.0);
  dyn_.carried_stamp.assign(static_cast<size_t>(U) * P, -1);
  dyn_.delivered_stamp.assign(P, 0);
  served_capacity_ = max_devices;
  served_scratch_.assign(static_cast<size_t>(U) * max_devices, 0);
  served_count_.assign(U, 0);
  dyn_.record.uav_points.assign(U, 0);
  dyn_.record.uav_propulsion_energy_j.assign(U, 0.0);
  dyn_.record.uav_backhaul_energy_j.assign(U, 0.0);
  dyn_.record.uav_uplink_bits.assign(U, 0.0);
  dyn_.record.uav_delivered_bits.assign(U, 0.0);
  dyn_.record.point_normalised_aoi.assign(P, 0.0);
}

UavState::~UavState() = default;

const scenario::EpisodeLayout& UavState::layout() const { return dyn_.episode->layout; }

void UavState::reset_from(std::shared_ptr<const Episode> episode) {
  const UavGame& g = *game_;
  const int U = g.num_uavs_, P = g.num_points_;
  dyn_.episode = std::move(episode);
  const Episode& ep = *dyn_.episode;
  dyn_.t = 0;
  dyn_.terminal = false;
  std::fill(dyn_.owner.begin(), dyn_.owner.end(), -1);
  std::fill(dyn_.visitors.begin(), dyn_.visitors.end(), 0u);
  for (int u = 0; u < U; ++u) {
    dyn_.uav_point[u] = ep.layout.uav_start_points[u];
    dyn_.uav_speed_class[u] = 0;  // the episode starts loitering
    dyn_.battery_j[u] = g.config_.propulsion.battery_j;
    dyn_.visitors[dyn_.uav_point[u]] |= 1u << u;
    if (dyn_.owner[dyn_.uav_point[u]] < 0) dyn_.owner[dyn_.uav_point[u]] = u;
  }
  if (ep.num_devices > served_capacity_) {  // only for explicit layouts above the config's count
    served_capacity_ = ep.num_devices;
    served_scratch_.assign(static_cast<size_t>(U) * served_capacity_, 0);
  }
  dyn_.buffer_bits.assign(ep.num_devices, 0.0);  // buffers start empty
  std::fill(dyn_.carried_bits.begin(), dyn_.carried_bits.end(), 0.0);
  std::fill(dyn_.carried_stamp.begin(), dyn_.carried_stamp.end(), -1);
  std::fill(dyn_.delivered_stamp.begin(), dyn_.delivered_stamp.end(), 0);  // AoI = 0 at t = 0
  StepRecord& r = dyn_.record;
  r.slot = 0;
  r.trajectory_violated = r.coverage_violated = r.energy_violated = r.aoi_violated = false;
  r.battery_emptied = r.final_slot = false;
  r.uncovered_points = uncovered_points();
  r.served_devices = r.successful_uplinks = 0;
  r.uplink_bits = r.delivered_bits = r.propulsion_energy_j = r.backhaul_energy_j = 0.0;
  r.energy_j = r.ee_bit_per_j = r.normalised_ee = r.mean_normalised_aoi = r.reward = 0.0;
  std::copy(dyn_.uav_point.begin(), dyn_.uav_point.end(), r.uav_points.begin());
  std::fill(r.uav_propulsion_energy_j.begin(), r.uav_propulsion_energy_j.end(), 0.0);
  std::fill(r.uav_backhaul_energy_j.begin(), r.uav_backhaul_energy_j.end(), 0.0);
  std::fill(r.uav_uplink_bits.begin(), r.uav_uplink_bits.end(), 0.0);
  std::fill(r.uav_delivered_bits.begin(), r.uav_delivered_bits.end(), 0.0);
  std::fill(r.point_normalised_aoi.begin(), r.point_normalised_aoi.end(), 0.0);
  (void)P;
  dyn_.sum_reward = dyn_.sum_aoi = dyn_.sum_ee = dyn_.sum_nee = 0.0;
  dyn_.sum_uplink_bits = dyn_.sum_delivered_bits = dyn_.sum_energy_j = dyn_.sum_successful_uplinks =
      0.0;
  dyn_.n_trajectory = dyn_.n_energy = dyn_.n_aoi = 0;
}

double UavState::uav_speed_mps(int u) const {
  return game_->speed_class_mps_[dyn_.uav_speed_class[u]];
}

int UavState::num_devices() const { return dyn_.episode->num_devices; }

std::span<const int> UavState::devices_in_coverage(int p) const {
  const Episode& ep = *dyn_.episode;
  return std::span<const int>(ep.cov_devices)
      .subspan(static_cast<std::size_t>(ep.cov_start[p]),
               static_cast<std::size_t>(ep.cov_start[p + 1] - ep.cov_start[p]));
}

std::vector<double> UavState::episode_gain_w() const {
  const Episode& ep = *dyn_.episode;
  if (!ep.gain_w.empty()) return ep.gain_w;
  const UavGame& g = *game_;
  const int U = g.num_uavs_, P = g.num_points_, I = ep.num_devices;
  std::vector<double> gain(static_cast<size_t>(P) * U * I);
  for (int p = 0; p < P; ++p)
    for (int u = 0; u < U; ++u)
      for (int i = 0; i < I; ++i)
        gain[static_cast<size_t>(p * U + u) * I + i] =
            g.device_gain_w(u, p, ep.device_x_m[i], ep.device_y_m[i]);
  return gain;
}

std::vector<std::uint8_t> UavState::episode_in_coverage() const {
  const Episode& ep = *dyn_.episode;
  const int P = game_->num_points_, I = ep.num_devices;
  std::vector<std::uint8_t> cov(static_cast<size_t>(P) * I, 0);
  for (int p = 0; p < P; ++p)
    for (int c = ep.cov_start[p]; c < ep.cov_start[p + 1]; ++c) cov[p * I + ep.cov_devices[c]] = 1;
  return cov;
}

std::span<const int> UavState::episode_device_point() const { return dyn_.episode->device_point; }

double UavState::ee_ref_bit_per_j() const { return dyn_.episode->ee_ref_bit_per_j; }

int UavState::uncovered_points() const {
  int n = 0;
  for (int owner : dyn_.owner) n += owner < 0;
  return n;
}

const UavState& UavState::of(const State& state, const char* who) {
  const auto* uav = dynamic_cast<const UavState*>(&state.simulator_state());
  if (uav == nullptr) throw std::invalid_argument(std::string(who) + " needs a UavState");
  return *uav;
}

void UavState::legal_actions_mask(std::span<std::uint8_t> mask) const {
  const UavGame& g = *game_;
  if (static_cast<int>(mask.size()) != g.num_actions_)
    throw std::invalid_argument("legal_actions_mask: span size != num_distinct_actions");
  if (dyn_.terminal) {
    std::fill(mask.begin(), mask.end(), 0);
    return;
  }
  // The joint action is a base-M number with UAV 0 as the lowest digit, so the mask is a
  // product: the block of the first u digits, repeated for each legal move of UAV u and zero
  // for the others.
  const int U = g.num_uavs_, M = g.moves_per_uav_;
  std::uint8_t* m = mask.data();
  const int limit0 = num_moves(0);
  for (int d = 0; d < M; ++d) m[d] = d < limit0;
  std::size_t block = static_cast<std::size_t>(M);
  for (int u = 1; u < U; ++u) {
    const int limit = num_moves(u);
    for (int d = 1; d < M; ++d) {
      if (d < limit)
        std::memcpy(m + d * block, m, block);
      else
        std::memset(m + d * block, 0, block);
    }
    block *= static_cast<std::size_t>(M);
  }
}

bool UavState::is_legal(int joint_action) const {
  const UavGame& g = *game_;
  if (dyn_.terminal || joint_action < 0 || joint_action >= g.num_actions_) return false;
  const int* digit = &g.action_digit_[joint_action * g.num_uavs_];
  for (int u = 0; u < g.num_uavs_; ++u)
    if (digit[u] >= num_moves(u)) return false;
  return true;
}

void UavState::safe_actions_mask(std::span<std::uint8_t> mask) const {
  legal_actions_mask(mask);
  bool any = false;
  for (std::size_t a = 0; a < mask.size(); ++a) {
    if (mask[a] != 0 && violates_trajectory(static_cast<int>(a))) mask[a] = 2;
    any = any || mask[a] == 1;
  }
  // Keep the moves that respect (15); when none does, every legal move.
  for (auto& m : mask) m = any ? (m == 1 ? 1 : 0) : (m != 0 ? 1 : 0);
}

bool UavState::would_violate_trajectory(int joint_action) const {
  if (!is_legal(joint_action)) throw std::invalid_argument("would_violate_trajectory: illegal");
  return violates_trajectory(joint_action);
}

bool UavState::violates_trajectory(int joint_action) const {
  const UavGame& g = *game_;
  const int U = g.num_uavs_;
  const int* digit = &g.action_digit_[joint_action * U];
  int to[32];
  for (int u = 0; u < U; ++u) {
    to[u] = g.move_target_[dyn_.uav_point[u] * g.moves_per_uav_ + digit[u]];
    if (!uav_alive(u)) continue;
    if (digit[u] != 0 && to[u] != kBsPoint && (dyn_.visitors[to[u]] & ~(1u << u)) != 0) return true;
    for (int v = 0; v < u; ++v)
      if (uav_alive(v) && to[v] == to[u] && to[u] != kBsPoint) return true;
  }
  return false;
}

double UavState::normalised_aoi(int p) const {
  if (!dyn_.episode->point_has_devices[p]) return 0.0;
  // eq. (13): t minus the stamp of the freshest delivered packet, normalised and capped.
  return std::min(1.0, (dyn_.t - dyn_.delivered_stamp[p]) / game_->config_.mdp.aoi_ref_slots);
}

double UavState::mean_normalised_aoi() const {
  const Episode& ep = *dyn_.episode;
  if (ep.num_device_points == 0) return 0.0;
  double sum = 0.0;
  for (int p = 0; p < game_->num_points_; ++p) sum += normalised_aoi(p);
  return sum / ep.num_device_points;
}

// What one slot's phases add up (apply_action).
struct UavState::SlotTotals {
  unsigned active = 0;  // bit u: UAV u had charge at the start of the slot
  bool trajectory = false;
  bool emptied = false;
  bool any_alive = false;
  double propulsion_j = 0.0;
  double backhaul_j = 0.0;
  double uplink_bits = 0.0;
  double delivered_bits = 0.0;
  int served = 0;
  int successful = 0;
};

double UavState::apply_action(int joint_action) {
  if (!is_legal(joint_action))
    throw std::invalid_argument(dyn_.terminal ? "apply_action: terminal state"
                                              : "apply_action: illegal joint action " +
                                                    std::to_string(joint_action));
  return apply_legal_action(joint_action);
}

double UavState::apply_legal_action(int joint_action) {
  ++dyn_.t;
  dyn_.record.slot = dyn_.t;
  SlotTotals totals;
  fly(&game_->action_digit_[joint_action * game_->num_uavs_], totals);  // 1, eqs. (9)-(11)
  generate_data();                                                      // 2
  uplink(totals);                                                       // 3, eqs. (1)-(5)
  backhaul(totals);                                                     // 4, eqs. (6)-(8)
  drain_batteries(totals);
  return score(totals);  // 5, eqs. (12)-(19)
}

// 1. Flight to the new points, eqs. (9)-(11). UAVs with an empty battery do nothing.
void UavState::fly(const int* digit, SlotTotals& totals) {
  const UavGame& g = *game_;
  const int U = g.num_uavs_;
  const int M = g.moves_per_uav_;
  const int num_classes = static_cast<int>(g.speed_class_mps_.size());
  StepRecord& r = dyn_.record;
  unsigned active = 0;
  bool trajectory = false;
  for (int u = 0; u < U; ++u) {
    r.uav_propulsion_energy_j[u] = r.uav_backhaul_energy_j[u] = 0.0;
    r.uav_uplink_bits[u] = r.uav_delivered_bits[u] = 0.0;
    if (dyn_.battery_j[u] <= 0.0) continue;
    active |= 1u << u;
    const int from = dyn_.uav_point[u];
    const int to = g.move_target_[from * M + digit[u]];
    const int cls = g.move_speed_id_[from * M + digit[u]];
    const double e_j = g.flight_energy_j_[dyn_.uav_speed_class[u] * num_classes + cls];
    r.uav_propulsion_energy_j[u] = e_j;
    totals.propulsion_j += e_j;
    dyn_.uav_speed_class[u] = cls;
    dyn_.uav_point[u] = to;
    // (15), second part: entering a point another UAV visited earlier (b excepted).
    if (digit[u] != 0 && to != kBsPoint && (dyn_.visitors[to] & ~(1u << u)) != 0) trajectory = true;
  }
  // (15), first part: two active UAVs at one point other than b.
  for (int u = 0; u < U; ++u) {
    if (!(active >> u & 1u)) continue;
    for (int v = 0; v < u; ++v)
      if ((active >> v & 1u) && dyn_.uav_point[v] == dyn_.uav_point[u] &&
          dyn_.uav_point[u] != kBsPoint)
        trajectory = true;
  }
  for (int u = 0; u < U; ++u) {
    if (!(active >> u & 1u)) continue;
    const int p = dyn_.uav_point[u];
    dyn_.visitors[p] |= 1u << u;
    if (dyn_.owner[p] < 0) dyn_.owner[p] = u;  // simultaneous arrivals: the lowest index owns it
  }
  totals.active = active;
  totals.trajectory = trajectory;
}

// 2. Data generation into the finite device buffers.
void UavState::generate_data() {
  const Config& cfg = game_->config_;
  const double gen_bits = cfg.data.device_rate_bps * cfg.scenario.slot_s;
  const double cap_bits = cfg.data.device_buffer_bits;
  double* buf = dyn_.buffer_bits.data();
  const int I = dyn_.episode->num_devices;
  for (int i = 0; i < I; ++i) buf[i] = std::min(buf[i] + gen_bits, cap_bits);
}

// 3. Uplink at the new positions, eqs. (1)-(5).
void UavState::uplink(SlotTotals& totals) {
  const UavGame& g = *game_;
  const Episode& ep = *dyn_.episode;
  const Config& cfg = g.config_;
  const int U = g.num_uavs_, P = g.num_points_;
  const unsigned active = totals.active;
  const int t = dyn_.t;
  StepRecord& r = dyn_.record;
  double* buf = dyn_.buffer_bits.data();
  // Association: among the active UAVs within coverage, the one with the highest received
  // power (= the interference-free SINR, the noise being common); ties to the lowest UAV index.
  // The rule of channel::associate_max_sinr, as a running maximum over the UAVs in index order
  // (strictly greater replaces, so a tie keeps the lower index), on the packed covered rows.
  // The running maximum per device lives in scratch of this thread, not of the state: every
  // state stepped on the thread shares it (hot in cache when a VectorEnv steps many), and it
  // is back to "no candidate" after every slot.
  struct Candidate {
    double power_w = -1.0;
    int uav = -1;
  };
  thread_local std::vector<Candidate> best;
  thread_local std::vector<double> sinr_scratch;
  if (best.size() < static_cast<std::size_t>(ep.num_devices)) {
    best.resize(ep.num_devices);
    sinr_scratch.resize(ep.num_devices);
  }
  double* sinr_of = sinr_scratch.data();
  const Episode::Covered* covered = ep.covered.data();
  for (int u = 0; u < U; ++u) {
    if (!(active >> u & 1u)) continue;
    const int p = dyn_.uav_point[u];
    const int first = ep.cov_start[p], n_p = ep.cov_start[p + 1] - first;
    const double* power_w = ep.cov_gain_w.data() + static_cast<size_t>(first) * U + u * n_p;
    for (int k = 0; k < n_p; ++k) {
      Candidate& c = best[covered[first + k].device];
      if (power_w[k] > c.power_w) c = {power_w[k], u};
    }
  }
  // served: positions in the UAV's coverage list, in device order (= subchannel order).
  int* served = served_scratch_.data();
  const int stride = served_capacity_;
  for (int u = 0; u < U; ++u) {
    served_count_[u] = 0;
    if (!(active >> u & 1u)) continue;
    const int p = dyn_.uav_point[u];
    const int first = ep.cov_start[p], n_p = ep.cov_start[p + 1] - first;
    int count = 0;
    for (int k = 0; k < n_p; ++k)
      if (best[covered[first + k].device].uav == u) served[u * stride + count++] = k;
    served_count_[u] = count;
  }
  for (int u = 0; u < U; ++u) {  // back to "no candidate" for the next slot
    if (!(active >> u & 1u)) continue;
    const int p = dyn_.uav_point[u];
    for (int c = ep.cov_start[p]; c < ep.cov_start[p + 1]; ++c) best[covered[c].device] = {};
  }
  const double noise_w = g.uplink_noise_w_;
  const double threshold = g.sinr_threshold_linear_;
  for (int u = 0; u < U; ++u) {
    const int n_u = served_count_[u];
    if (n_u == 0) continue;
    const int p = dyn_.uav_point[u];
    const int first = ep.cov_start[p], n_p = ep.cov_start[p + 1] - first;
    const double* own_w = ep.cov_gain_w.data() + static_cast<size_t>(first) * U + u * n_p;
    // The SINRs first, free of data-dependent branches (their latencies overlap), then the
    // bits.
    if (!ep.gain_w.empty()) {  // GainStorage::kTable
      const double* gu = ep.gain_w.data() + static_cast<size_t>(p * U + u) * ep.num_devices;
      for (int k = 0; k < n_u; ++k) {
        // eq. (4): interference from the devices on subchannel k at the other UAVs.
        double interference_w = 0.0;
        for (int v = 0; v < U; ++v) {
          if (v == u || k >= served_count_[v]) continue;
          interference_w +=
              gu[covered[ep.cov_start[dyn_.uav_point[v]] + served[v * stride + k]].device];
        }
        sinr_of[k] = own_w[served[u * stride + k]] / (interference_w + noise_w);
      }
    } else {  // GainStorage::kOnDemand: the same powers, interpolated when needed
      const double* bound_w = &g.interference_bound_w_[static_cast<size_t>(p) * P * U + u];
      for (int k = 0; k < n_u; ++k) {
        const double own_power_w = own_w[served[u * stride + k]];
        // When an upper bound of the interference already gives a SINR above the threshold
        // whose rate (its cheap lower bound) drains the buffer, the slot sends the whole
        // buffer whatever the interference: the bits below are those of the exact SINR, which
        // is only larger. Else the exact interference, as above.
        if (ep.devices_in_table) {
          double bound_sum_w = 0.0;
          for (int v = 0; v < U; ++v)
            if (v != u && k < served_count_[v]) bound_sum_w += bound_w[dyn_.uav_point[v] * U];
          const double sinr_floor = own_power_w / (bound_sum_w + noise_w);
          const double bits = buf[covered[first + served[u * stride + k]].device];
          if (sinr_floor > threshold && sinr_floor >= 1.0 &&
              ep.bits_per_log2_unit * log2_1p_lower_bound(sinr_floor) >= bits) {
            sinr_of[k] = sinr_floor;
            continue;
          }
        }
        double interference_w = 0.0;
        for (int v = 0; v < U; ++v) {
          if (v == u || k >= served_count_[v]) continue;
          const Episode::Covered& other =
              covered[ep.cov_start[dyn_.uav_point[v]] + served[v * stride + k]];
          interference_w += g.device_gain_w(u, p, other.x_m, other.y_m);
        }
        sinr_of[k] = own_power_w / (interference_w + noise_w);
      }
    }
    double bits_u = 0.0;
    for (int k = 0; k < n_u; ++k) {
      const int pos = served[u * stride + k];
      const Episode::Covered& dev = covered[first + pos];
      const int i = dev.device;
      const double sinr = sinr_of[k];
      if (!(sinr > threshold)) continue;  // eq. (5): no rate below gamma_th
      double bits = buf[i];
      // min(rate * slot_s, buffer); log2 only when the cheap lower bound does not settle it.
      if (!(sinr >= 1.0 && ep.bits_per_log2_unit * log2_1p_lower_bound(sinr) >= bits)) {
        const double rate_bps =
            channel::uplink_rate_bps(sinr, ep.subchannel_bandwidth_hz, threshold);
        bits = std::min(bits, rate_bps * cfg.scenario.slot_s);
      }
      if (!(bits > 0.0)) continue;
      buf[i] -= bits;
      bits_u += bits;
      ++totals.successful;
      // Generate-at-will: a packet from the device's point, stamped with this slot.
      dyn_.carried_stamp[u * P + dev.point] = t;
    }
    totals.served += n_u;
    r.uav_uplink_bits[u] = bits_u;
    dyn_.carried_bits[u] += bits_u;
    totals.uplink_bits += bits_u;
  }
}

// 4. Backhaul, eqs. (6)-(8): a UAV within range of b delivers what it carries.
void UavState::backhaul(SlotTotals& totals) {
  const UavGame& g = *game_;
  const Config& cfg = g.config_;
  const int U = g.num_uavs_, P = g.num_points_;
  StepRecord& r = dyn_.record;
  const double bh_tx_w = g.backhaul_tx_w_;
  for (int u = 0; u < U; ++u) {
    if (!(totals.active >> u & 1u) || !(dyn_.carried_bits[u] > 0.0)) continue;
    const double capacity_bps = g.backhaul_capacity_bps_[dyn_.uav_point[u] * U + u];
    if (!(capacity_bps > 0.0)) continue;
    const double bits = std::min(dyn_.carried_bits[u], capacity_bps * cfg.scenario.slot_s);
    const double e_j = channel::backhaul_energy_j(bh_tx_w, bits, capacity_bps, cfg.scenario.slot_s);
    dyn_.carried_bits[u] -= bits;
    if (dyn_.carried_bits[u] < 1e-9 * bits) dyn_.carried_bits[u] = 0.0;
    r.uav_delivered_bits[u] = bits;
    r.uav_backhaul_energy_j[u] = e_j;
    totals.delivered_bits += bits;
    totals.backhaul_j += e_j;
    // The freshest packets go first: every held stamp reaches b.
    int* stamps = &dyn_.carried_stamp[u * P];
    for (int q = 0; q < P; ++q) {
      if (stamps[q] > dyn_.delivered_stamp[q]) dyn_.delivered_stamp[q] = stamps[q];
      stamps[q] = -1;
    }
  }
}

// Batteries: minus the slot's propulsion and backhaul energy; an emptied one is grounded.
void UavState::drain_batteries(SlotTotals& totals) {
  const StepRecord& r = dyn_.record;
  for (int u = 0; u < game_->num_uavs_; ++u) {
    if (!(totals.active >> u & 1u)) continue;
    dyn_.battery_j[u] -= r.uav_propulsion_energy_j[u] + r.uav_backhaul_energy_j[u];
    if (dyn_.battery_j[u] <= 0.0) {
      dyn_.battery_j[u] = 0.0;
      totals.emptied = true;
    } else {
      totals.any_alive = true;
    }
  }
}

// 5. AoI at b (eqs. 13-14), EE (eq. 12), constraints (15)-(18), reward (eq. 19); the step
// record and the running sums.
double UavState::score(const SlotTotals& totals) {
  const Episode& ep = *dyn_.episode;
  const Config& cfg = game_->config_;
  const int P = game_->num_points_;
  const int t = dyn_.t;
  StepRecord& r = dyn_.record;
  double aoi_sum = 0.0;
  const double inv_ref = 1.0 / cfg.mdp.aoi_ref_slots;
  for (int p = 0; p < P; ++p) {
    double a = 0.0;
    if (ep.point_has_devices[p]) a = std::min(1.0, (t - dyn_.delivered_stamp[p]) * inv_ref);
    r.point_normalised_aoi[p] = a;
    aoi_sum += a;
  }
  const double mean_aoi = ep.num_device_points > 0 ? aoi_sum / ep.num_device_points : 0.0;

  // eq. (12): (uplink + delivered bits) / (propulsion + backhaul energy) of the slot.
  const double uplink_total = totals.uplink_bits, delivered_total = totals.delivered_bits;
  const double energy_j = totals.propulsion_j + totals.backhaul_j;
  const double ee = energy_j > 0.0 ? (uplink_total + delivered_total) / energy_j : 0.0;
  const double nee = std::min(1.0, ee / ep.ee_ref_bit_per_j);
  const bool trajectory = totals.trajectory;
  const bool energy_violated = nee < cfg.mdp.ee_threshold || totals.emptied;  // (17)
  const bool aoi_violated = mean_aoi > cfg.mdp.aoi_threshold;                 // (18)
  const double alpha1 = cfg.mdp.alpha1;
  // eq. (19).
  double reward = (trajectory || energy_violated) ? -alpha1 : aoi_violated ? 0.0 : alpha1 * nee;
  dyn_.terminal = t >= cfg.scenario.horizon_slots || !totals.any_alive;
  const int uncovered = uncovered_points();
  if (dyn_.terminal) reward -= alpha1 * cfg.mdp.coverage_penalty_per_point * uncovered;  // (16)

  r.trajectory_violated = trajectory;
  r.coverage_violated = dyn_.terminal && uncovered > 0;
  r.energy_violated = energy_violated;
  r.aoi_violated = aoi_violated;
  r.battery_emptied = totals.emptied;
  r.final_slot = dyn_.terminal;
  r.uncovered_points = uncovered;
  r.served_devices = totals.served;
  r.successful_uplinks = totals.successful;
  r.uplink_bits = uplink_total;
  r.delivered_bits = delivered_total;
  r.propulsion_energy_j = totals.propulsion_j;
  r.backhaul_energy_j = totals.backhaul_j;
  r.energy_j = energy_j;
  r.ee_bit_per_j = ee;
  r.normalised_ee = nee;
  r.mean_normalised_aoi = mean_aoi;
  r.reward = reward;
  std::copy(dyn_.uav_point.begin(), dyn_.uav_point.end(), r.uav_points.begin());

  dyn_.sum_reward += reward;
  dyn_.sum_aoi += mean_aoi;
  dyn_.sum_ee += ee;
  dyn_.sum_nee += nee;
  dyn_.sum_uplink_bits += uplink_total;
  dyn_.sum_delivered_bits += delivered_total;
  dyn_.sum_energy_j += energy_j;
  dyn_.sum_successful_uplinks += totals.successful;
  dyn_.n_trajectory += trajectory;
  dyn_.n_energy += energy_violated;
  dyn_.n_aoi += aoi_violated;
  return reward;
}

void UavState::observation(std::span<float> out) const {
  const UavGame& g = *game_;
  if (static_cast<int>(out.size()) != g.observation_size_)
    throw std::invalid_argument("observation: span size != observation_size()");
  const auto& sc = g.config_.scenario;
  const int U = g.num_uavs_, P = g.num_points_;
  auto clamp01 = [](double x) { return static_cast<float>(std::clamp(x, 0.0, 1.0)); };
  const float* static_part = g.static_observation_.data();  // positions, altitudes, b
  int k = 0;
  for (int u = 0; u < U; ++u) {
    const int p = dyn_.uav_point[u];
    out[k++] = static_part[2 * p];
    out[k++] = static_part[2 * p + 1];
    out[k++] = static_part[2 * P + u];
  }
  out[k++] = static_part[2 * kBsPoint];
  out[k++] = static_part[2 * kBsPoint + 1];
  out[k++] = clamp01(dyn_.t > 0 ? dyn_.sum_nee / dyn_.t : 0.0);  // running normalised EE
  out[k++] = clamp01(dyn_.t > 0 ? dyn_.sum_aoi / dyn_.t : 0.0);  // running eq. (14), normalised
  if (g.rich_observation_) {
    const Episode& ep = *dyn_.episode;
    // normalised_aoi(p) and the owner's share, looked up (the same floats: see init_tables).
    const float* aoi_of_age = g.observed_aoi_.data();
    for (int p = 0; p < P; ++p)
      out[k++] = ep.point_has_devices[p] ? aoi_of_age[dyn_.t - dyn_.delivered_stamp[p]] : 0.0f;
    for (int p = 0; p < P; ++p) out[k++] = g.observed_owner_[dyn_.owner[p] + 1];
    for (int u = 0; u < U; ++u)
      out[k++] = clamp01(dyn_.battery_j[u] / g.config_.propulsion.battery_j);
    const int n_dev_points = ep.num_device_points;
    for (int u = 0; u < U; ++u) {
      int held = 0;
      const int* stamps = &dyn_.carried_stamp[u * P];
      for (int p = 0; p < P; ++p) held += stamps[p] >= 0;
      out[k++] = n_dev_points > 0 ? clamp01(static_cast<double>(held) / n_dev_points) : 0.0f;
    }
    out[k++] = clamp01(static_cast<double>(dyn_.t) / sc.horizon_slots);
  }
}

std::unique_ptr<State> UavState::clone() const { return std::make_unique<UavState>(*this); }

void UavState::copy_from(const State& other) {
  const auto* o = dynamic_cast<const UavState*>(&other);
  if (o == nullptr || o->game_ != game_)
    throw std::invalid_argument("UavState::copy_from: state of another game");
  if (o == this) return;
  dyn_ = o->dyn_;
  if (served_capacity_ < o->served_capacity_) {
    served_capacity_ = o->served_capacity_;
    served_scratch_.resize(o->served_scratch_.size());
  }
}

EpisodeMetrics UavState::metrics() const {
  EpisodeMetrics m;
  const auto& cfg = game_->config_;
  const double slots = dyn_.t;
  m.slots = slots;
  m.cumulative_reward = dyn_.sum_reward;
  m.uncovered_points = uncovered_points();
  m.delivered_bits = dyn_.sum_delivered_bits;
  m.energy_j = dyn_.sum_energy_j;
  if (dyn_.t == 0) return m;
  m.mean_normalised_aoi = dyn_.sum_aoi / slots;
  m.mean_energy_efficiency_bit_per_j = dyn_.sum_ee / slots;
  m.mean_normalised_ee = dyn_.sum_nee / slots;
  m.bandwidth_efficiency_bps_per_hz = (dyn_.sum_uplink_bits + dyn_.sum_delivered_bits) /
                                      (slots * cfg.scenario.slot_s) /
                                      (cfg.uplink.bandwidth_hz + cfg.backhaul.bandwidth_hz);
  const double offered = static_cast<double>(game_->num_uavs_) * dyn_.episode->num_devices * slots;
  m.uav_resource_utilisation = offered > 0.0 ? dyn_.sum_successful_uplinks / offered : 0.0;
  m.trajectory_violation_fraction = dyn_.n_trajectory / slots;
  m.energy_violation_fraction = dyn_.n_energy / slots;
  m.aoi_violation_fraction = dyn_.n_aoi / slots;
  return m;
}

}  // namespace uavnav::env
