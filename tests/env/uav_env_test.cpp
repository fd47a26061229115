// UAV environment: hand-built slots checked against independent formulas, masking, clones,
// determinism, observation and metrics.
#include "uavnav/env/uav_env.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <vector>

#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"

namespace uavnav::env {
namespace {

using scenario::Device;
using scenario::EpisodeLayout;
using scenario::Link;
using scenario::TrajectoryGraph;

constexpr double kC = 299792458.0;
constexpr double kPi = 3.14159265358979323846;

// Independent re-derivation of eqs. (1)-(3) (docs/model.md), in watts.
double ref_rx_w(const Config& c, double h, double ground) {
  const double theta = ground == 0.0 ? 90.0 : std::atan(h / ground) * 180.0 / kPi;
  const double plos =
      1.0 / (1.0 + c.uplink.los_a * std::exp(-c.uplink.los_b * (theta - c.uplink.los_a)));
  const double d = std::sqrt(h * h + ground * ground);
  const double fspl = 20.0 * std::log10(4.0 * kPi * c.uplink.carrier_freq_hz * d / kC);
  const double pl = fspl + plos * c.uplink.eta_los_db + (1.0 - plos) * c.uplink.eta_nlos_db;
  return std::pow(10.0, (c.uplink.tx_power_dbm - 30.0 - pl) / 10.0);
}

double ref_prop_w(const Config& c, double v, double a) {
  const auto& p = c.propulsion;
  return p.k1 * v * v * v + p.k2 / v * (1.0 + a * a / (p.gravity_mps2 * p.gravity_mps2));
}

double loiter_v(const Config& c) {
  return std::pow(c.propulsion.k2 / (3.0 * c.propulsion.k1), 0.25);
}

double noise_w(const Config& c) { return std::pow(10.0, (c.uplink.noise_dbm - 30.0) / 10.0); }

double ref_backhaul_bps(const Config& c, double h, double ground) {
  const auto& b = c.backhaul;
  const double d = std::sqrt(h * h + ground * ground);
  const double lam = kC / (4.0 * kPi * d * b.carrier_freq_hz);
  const double rx =
      std::pow(10.0, (b.tx_power_dbm - 30.0 + b.gain_tx_dbi + b.gain_rx_dbi) / 10.0) * lam * lam;
  return b.bandwidth_hz * std::log2(1.0 + rx / std::pow(10.0, (b.noise_dbm - 30.0) / 10.0));
}

// Three points: b (1000,1000), p1 (1400,1000), p2 (1000,1500); links b-p1 (400), b-p2 (500).
TrajectoryGraph tiny_graph(std::vector<double> altitudes) {
  TrajectoryGraph g;
  g.area_m = 2000.0;
  g.max_degree = 2;
  g.points = {{1000.0, 1000.0}, {1400.0, 1000.0}, {1000.0, 1500.0}};
  g.adjacency = {{{1, 400.0}, {2, 500.0}}, {{0, 400.0}}, {{0, 500.0}}};
  g.uav_altitudes_m = std::move(altitudes);
  return g;
}

Config tiny_config() {
  Config c;
  c.scenario.num_uavs = 2;
  c.scenario.num_points = 3;
  c.scenario.num_devices = 2;
  c.scenario.max_degree = 2;
  c.scenario.horizon_slots = 10;
  return c;
}

// Device A on p1 itself, device B 50 m from p2.
EpisodeLayout tiny_layout(int start0, int start1) {
  EpisodeLayout l;
  l.devices = {Device{1, 1400.0, 1000.0}, Device{2, 1030.0, 1540.0}};
  l.uav_start_points = {start0, start1};
  return l;
}

TEST(UavEnvTest, HandBuiltSlotsMatchIndependentNumbers) {
  const Config c = tiny_config();
  const UavGame game(c, tiny_graph({200.0, 150.0}));
  ASSERT_EQ(game.num_distinct_actions(), 9);
  auto s = game.new_state(tiny_layout(0, 2));
  const double v0 = loiter_v(c), v = 400.0 / 6.0;
  const double p_loiter = ref_prop_w(c, v0, 0.0);
  const double ee_ref = 2.0 * 2 * 1e5 / (2 * p_loiter);
  EXPECT_NEAR(game.ee_ref_bit_per_j(2), ee_ref, 1e-9 * ee_ref);

  // Slot 1: UAV 0 flies b -> p1 (move 1), UAV 1 loiters at p2.
  double r1 = s->apply_action(game.encode_action(std::vector<int>{1, 0}));
  const StepRecord& rec = s->last_step();
  const double e0 = ref_prop_w(c, v, 5.0) * 6.0;  // |dv|/6 = 6.1 m/s^2 capped at 5
  const double e1 = p_loiter * 6.0;
  EXPECT_NEAR(rec.uav_propulsion_energy_j[0], e0, 1e-9 * e0);
  EXPECT_NEAR(rec.uav_propulsion_energy_j[1], e1, 1e-9 * e1);
  // Both devices are served on subchannel 0 and interfere; the 6e5 buffered bits are far
  // below rate * slot_s, so each sends its whole buffer.
  EXPECT_EQ(rec.served_devices, 2);
  EXPECT_EQ(rec.successful_uplinks, 2);
  EXPECT_DOUBLE_EQ(rec.uav_uplink_bits[0], 6e5);
  EXPECT_DOUBLE_EQ(rec.uav_uplink_bits[1], 6e5);
  EXPECT_DOUBLE_EQ(rec.delivered_bits, 0.0);  // neither UAV is within 300 m of b
  EXPECT_EQ(s->carried_stamp(0, 1), 1);
  EXPECT_EQ(s->carried_stamp(1, 2), 1);
  EXPECT_DOUBLE_EQ(rec.point_normalised_aoi[1], 1.0 / 20.0);
  EXPECT_DOUBLE_EQ(rec.point_normalised_aoi[0], 0.0);  // b is left out
  EXPECT_DOUBLE_EQ(rec.mean_normalised_aoi, 0.05);
  const double ee1 = 1.2e6 / (e0 + e1);
  EXPECT_NEAR(rec.ee_bit_per_j, ee1, 1e-9 * ee1);
  EXPECT_NEAR(rec.normalised_ee, std::min(1.0, ee1 / ee_ref), 1e-12);
  EXPECT_FALSE(rec.trajectory_violated);
  EXPECT_FALSE(rec.energy_violated);
  EXPECT_FALSE(rec.aoi_violated);
  EXPECT_NEAR(r1, std::min(1.0, ee1 / ee_ref), 1e-12);
  EXPECT_NEAR(s->battery_j(0), c.propulsion.battery_j - e0, 1e-6);

  // Slot 2: UAV 0 flies p1 -> b (no speed change), delivers; UAV 1 collects again alone.
  s->apply_action(game.encode_action(std::vector<int>{1, 0}));
  const double e0b = ref_prop_w(c, v, 0.0) * 6.0;
  EXPECT_NEAR(rec.uav_propulsion_energy_j[0], e0b, 1e-9 * e0b);
  EXPECT_DOUBLE_EQ(rec.uav_uplink_bits[0], 0.0);  // device A is 400 m from b
  EXPECT_DOUBLE_EQ(rec.uav_uplink_bits[1], 6e5);
  EXPECT_DOUBLE_EQ(rec.uav_delivered_bits[0], 6e5);
  const double cap = ref_backhaul_bps(c, 200.0, 0.0);
  const double ebh = std::pow(10.0, (c.backhaul.tx_power_dbm - 30.0) / 10.0) * 6e5 / cap;
  EXPECT_NEAR(rec.uav_backhaul_energy_j[0], ebh, 1e-9 * ebh);
  EXPECT_EQ(s->delivered_stamp(1), 1);
  EXPECT_EQ(s->carried_stamp(0, 1), -1);
  EXPECT_DOUBLE_EQ(s->carried_bits(0), 0.0);
  EXPECT_DOUBLE_EQ(rec.point_normalised_aoi[1], 1.0 / 20.0);  // t = 2, stamp 1
  EXPECT_DOUBLE_EQ(rec.point_normalised_aoi[2], 2.0 / 20.0);  // never delivered
  const double ee2 = 1.2e6 / (e0b + e1 + ebh);
  EXPECT_NEAR(rec.ee_bit_per_j, ee2, 1e-9 * ee2);

  // Slot 3: UAV 0 flies b -> p2, where UAV 1 is: (15) is violated, reward -alpha1.
  EXPECT_TRUE(s->would_violate_trajectory(game.encode_action(std::vector<int>{2, 0})));
  EXPECT_FALSE(s->would_violate_trajectory(game.encode_action(std::vector<int>{0, 0})));
  const double r3 = s->apply_action(game.encode_action(std::vector<int>{2, 0}));
  EXPECT_TRUE(rec.trajectory_violated);
  EXPECT_DOUBLE_EQ(r3, -c.mdp.alpha1);
}

TEST(UavEnvTest, RateLimitedUplinkWithInterference) {
  Config c = tiny_config();
  c.data.device_rate_bps = 1e12;  // buffers never limit: bits = rate * slot_s
  c.data.device_buffer_bits = 1e15;
  const UavGame game(c, tiny_graph({200.0, 150.0}));
  auto s = game.new_state(tiny_layout(1, 2));
  s->apply_action(0);  // both stay
  const StepRecord& rec = s->last_step();
  // Device A at UAV 0 (p1, h 200, ground 0); interferer B at p1: ground |(1030,1540)-(1400,1000)|.
  const double n = noise_w(c);
  const double gb_at_p1 = std::hypot(1030.0 - 1400.0, 1540.0 - 1000.0);
  const double sinr_a = ref_rx_w(c, 200.0, 0.0) / (ref_rx_w(c, 200.0, gb_at_p1) + n);
  const double ga_at_p2 = std::hypot(1400.0 - 1000.0, 1000.0 - 1500.0);
  const double sinr_b = ref_rx_w(c, 150.0, 50.0) / (ref_rx_w(c, 150.0, ga_at_p2) + n);
  const double bw = 20e6 / 2;
  EXPECT_NEAR(rec.uav_uplink_bits[0], bw * std::log2(1.0 + sinr_a) * 6.0, 1e-9 * 1e9);
  EXPECT_NEAR(rec.uav_uplink_bits[1], bw * std::log2(1.0 + sinr_b) * 6.0, 1e-9 * 1e9);
  // Interference is material here: the interference-free rate is higher.
  const double snr_b = ref_rx_w(c, 150.0, 50.0) / n;
  EXPECT_LT(rec.uav_uplink_bits[1], bw * std::log2(1.0 + snr_b) * 6.0 * (1 - 1e-6));
}

TEST(UavEnvTest, SinrThresholdZeroesTheRate) {
  Config c = tiny_config();
  c.uplink.sinr_threshold_db = 200.0;  // unreachable
  const UavGame game(c, tiny_graph({200.0, 150.0}));
  auto s = game.new_state(tiny_layout(1, 2));
  s->apply_action(0);
  EXPECT_EQ(s->last_step().served_devices, 2);
  EXPECT_EQ(s->last_step().successful_uplinks, 0);
  EXPECT_DOUBLE_EQ(s->last_step().uplink_bits, 0.0);
  EXPECT_DOUBLE_EQ(s->device_buffer_bits(0), 6e5);
  // No bits over positive energy: normalised EE 0 < threshold, so (17) is violated.
  EXPECT_TRUE(s->last_step().energy_violated);
  EXPECT_DOUBLE_EQ(s->last_step().reward, -c.mdp.alpha1);
}

TEST(UavEnvTest, MaxSnrAssociationAndTies) {
  // b, q1 (1350,1000), q2 (1550,1000); device D at (1500,1000) is covered from both.
  Config c = tiny_config();
  c.uplink.sinr_threshold_db = -50.0;  // the two co-channel devices interfere strongly
  TrajectoryGraph g;
  g.area_m = 2000.0;
  g.max_degree = 2;
  g.points = {{1000.0, 1000.0}, {1350.0, 1000.0}, {1550.0, 1000.0}};
  g.adjacency = {{{1, 350.0}}, {{0, 350.0}, {2, 200.0}}, {{1, 200.0}}};
  g.uav_altitudes_m = {200.0, 200.0};
  const UavGame game(c, g);
  EpisodeLayout l;
  l.devices = {Device{2, 1500.0, 1000.0}, Device{1, 1450.0, 1000.0}};  // D; E equidistant
  l.uav_start_points = {1, 2};
  auto s = game.new_state(l);
  s->apply_action(0);
  // D -> UAV 1 (50 m vs 150 m); E is 100 m from both at equal altitude: tie -> UAV 0.
  EXPECT_EQ(s->last_step().served_devices, 2);
  EXPECT_GT(s->last_step().uav_uplink_bits[0], 0.0);
  EXPECT_GT(s->last_step().uav_uplink_bits[1], 0.0);
  EXPECT_EQ(s->carried_stamp(1, 2), 1);
  EXPECT_EQ(s->carried_stamp(0, 1), 1);
  EXPECT_EQ(s->carried_stamp(0, 2), -1);
  EXPECT_DOUBLE_EQ(s->last_step().delivered_bits, 0.0);  // both are > 300 m from b
  // A lower UAV 1 hears E better: altitudes break the tie the other way.
  g.uav_altitudes_m = {400.0, 150.0};
  const UavGame game2(c, g);
  auto s2 = game2.new_state(l);
  s2->apply_action(0);
  EXPECT_EQ(s2->carried_stamp(1, 1), 1);
  EXPECT_EQ(s2->carried_stamp(0, 1), -1);
}

TEST(UavEnvTest, EnteringAPointAnotherUavVisitedViolates15) {
  const Config c = tiny_config();
  const UavGame game(c, tiny_graph({200.0, 150.0}));
  auto s = game.new_state(tiny_layout(1, 0));  // UAV 0 owns p1, UAV 1 at b
  EXPECT_EQ(s->point_owner(1), 0);
  EXPECT_EQ(s->point_owner(0), 1);
  s->apply_action(game.encode_action(std::vector<int>{1, 0}));  // UAV 0 p1 -> b: allowed
  EXPECT_FALSE(s->last_step().trajectory_violated);
  s->apply_action(game.encode_action(std::vector<int>{0, 1}));  // UAV 1 b -> p1: visited by 0
  EXPECT_TRUE(s->last_step().trajectory_violated);
  s->apply_action(game.encode_action(std::vector<int>{0, 0}));  // staying does not re-trigger
  EXPECT_FALSE(s->last_step().trajectory_violated);
}

TEST(UavEnvTest, CoveragePenaltyAtTheEnd) {
  Config c = tiny_config();
  c.scenario.horizon_slots = 2;
  c.mdp.coverage_penalty_per_point = 1.5;
  const UavGame game(c, tiny_graph({200.0, 150.0}));
  auto s = game.new_state(tiny_layout(0, 2));  // p1 never visited
  const double r1 = s->apply_action(0);
  EXPECT_FALSE(s->last_step().coverage_violated);
  EXPECT_FALSE(s->is_terminal());
  const double r2 = s->apply_action(0);
  EXPECT_TRUE(s->is_terminal());
  EXPECT_TRUE(s->last_step().final_slot);
  EXPECT_TRUE(s->last_step().coverage_violated);
  EXPECT_EQ(s->last_step().uncovered_points, 1);
  // Same slot without the end penalty equals r1's form: base reward of slot 2 minus 1.5.
  double base2 = s->last_step().trajectory_violated || s->last_step().energy_violated
                     ? -1.0
                     : (s->last_step().aoi_violated ? 0.0 : s->last_step().normalised_ee);
  EXPECT_DOUBLE_EQ(r2, base2 - 1.5);
  EXPECT_GT(r1, -1.0);
  EXPECT_THROW(s->apply_action(0), std::invalid_argument);
  EXPECT_EQ(s->metrics().uncovered_points, 1.0);
}

TEST(UavEnvTest, AoiThresholdGivesZeroReward) {
  Config c = tiny_config();
  c.mdp.aoi_ref_slots = 1.0;
  c.mdp.aoi_threshold = 0.5;
  const UavGame game(c, tiny_graph({200.0, 150.0}));
  auto s = game.new_state(tiny_layout(1, 2));
  const double r = s->apply_action(0);  // AoI 1 at both points -> normalised 1 > 0.5
  EXPECT_TRUE(s->last_step().aoi_violated);
  EXPECT_FALSE(s->last_step().energy_violated);
  EXPECT_DOUBLE_EQ(r, 0.0);
}

TEST(UavEnvTest, EmptyBatteryViolates17AndGrounds) {
  Config c = tiny_config();
  c.propulsion.battery_j = 1000.0;  // loitering costs ~600 J a slot
  const UavGame game(c, tiny_graph({200.0, 150.0}));
  auto s = game.new_state(tiny_layout(0, 2));
  s->apply_action(0);
  EXPECT_FALSE(s->last_step().battery_emptied);
  EXPECT_EQ(s->num_moves(0), 3);
  s->apply_action(0);
  EXPECT_TRUE(s->last_step().battery_emptied);
  EXPECT_TRUE(s->last_step().energy_violated);
  EXPECT_DOUBLE_EQ(s->last_step().reward, -c.mdp.alpha1 - 1.0);  // + 1 uncovered point
  EXPECT_TRUE(s->is_terminal());                                 // both batteries empty
  EXPECT_DOUBLE_EQ(s->battery_j(0), 0.0);
  EXPECT_FALSE(s->uav_alive(0));
}

TEST(UavEnvTest, DeadUavOnlyStaysAndDoesNothing) {
  Config c = tiny_config();
  c.propulsion.battery_j = 1000.0;
  const UavGame game(c, tiny_graph({200.0, 150.0}));
  auto s = game.new_state(tiny_layout(0, 2));
  s->apply_action(game.encode_action(std::vector<int>{1, 0}));  // UAV 0: ~1.7 kJ flight -> empty
  EXPECT_TRUE(s->last_step().battery_emptied);
  EXPECT_FALSE(s->uav_alive(0));
  EXPECT_TRUE(s->uav_alive(1));
  EXPECT_EQ(s->num_moves(0), 1);
  EXPECT_FALSE(s->is_legal(game.encode_action(std::vector<int>{1, 0})));
  EXPECT_THROW(s->apply_action(game.encode_action(std::vector<int>{1, 0})), std::invalid_argument);
  s->apply_action(0);
  EXPECT_DOUBLE_EQ(s->last_step().uav_propulsion_energy_j[0], 0.0);
  EXPECT_DOUBLE_EQ(s->last_step().uav_uplink_bits[0], 0.0);
}

TEST(UavEnvTest, MaskMatchesPerUavMoves) {
  const Config c;
  const UavGame game(c, 4);
  auto s = game.new_state(derive_seed(4, Stream::kTrainEpisode, 0));
  std::vector<std::uint8_t> mask(game.num_distinct_actions());
  Rng rng(9);
  std::vector<int> moves(game.num_uavs());
  while (!s->is_terminal()) {
    s->legal_actions_mask(mask);
    int expected = 1;
    for (int u = 0; u < game.num_uavs(); ++u) expected *= s->num_moves(u);
    EXPECT_EQ(std::accumulate(mask.begin(), mask.end(), 0), expected);
    for (int a = 0; a < game.num_distinct_actions(); ++a) {
      EXPECT_EQ(mask[a] != 0, s->is_legal(a));
      game.decode_action(a, moves);
      EXPECT_EQ(game.encode_action(moves), a);
      bool ok = true;
      for (int u = 0; u < game.num_uavs(); ++u)
        ok &= s->uav_alive(u) ? game.move_target(s->uav_point(u), moves[u]) >= 0 : moves[u] == 0;
      EXPECT_EQ(ok, mask[a] != 0);
    }
    std::vector<int> legal;
    for (int a = 0; a < game.num_distinct_actions(); ++a)
      if (mask[a]) legal.push_back(a);
    s->apply_action(legal[rng.uniform_int(static_cast<std::uint32_t>(legal.size()))]);
  }
  EXPECT_THROW(s->apply_action(0), std::invalid_argument);
  EXPECT_THROW(UavGame(c, 4).new_state(1)->apply_action(-1), std::invalid_argument);
}

int random_legal(const UavState& s, Rng& rng) {
  const UavGame& g = s.game();
  std::vector<int> moves(g.num_uavs());
  for (int u = 0; u < g.num_uavs(); ++u)
    moves[u] = static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(s.num_moves(u))));
  return g.encode_action(moves);
}

std::vector<double> trace(const UavGame& game, std::uint64_t episode_seed, std::uint64_t seed) {
  auto s = game.new_state(episode_seed);
  Rng rng(seed);
  std::vector<double> out;
  std::vector<float> obs(game.observation_size());
  while (!s->is_terminal()) {
    out.push_back(s->apply_action(random_legal(*s, rng)));
    out.push_back(s->last_step().uplink_bits);
    out.push_back(s->last_step().energy_j);
    s->observation(obs);
    out.insert(out.end(), obs.begin(), obs.end());
  }
  return out;
}

TEST(UavEnvTest, DeterministicPerSeed) {
  const Config c;
  const UavGame a(c, 21), b(c, 21);
  EXPECT_EQ(trace(a, 100, 5), trace(b, 100, 5));
  EXPECT_NE(trace(a, 100, 5), trace(a, 101, 5));
}

TEST(UavEnvTest, CloneAndCopyFromAreEquivalent) {
  const Config c;
  const UavGame game(c, 2);
  auto s = game.new_state(77);
  auto other = game.new_state(78);  // a different episode, overwritten by copy_from
  Rng rng(3);
  std::vector<float> o1(game.observation_size()), o2(game.observation_size()),
      o3(game.observation_size());
  int step = 0;
  while (!s->is_terminal()) {
    auto cl = s->clone();
    other->copy_from(*s);
    const int a = random_legal(*s, rng);
    const double r = s->apply_action(a);
    EXPECT_EQ(cl->apply_action(a), r);
    EXPECT_EQ(other->apply_action(a), r);
    s->observation(o1);
    cl->observation(o2);
    other->observation(o3);
    EXPECT_EQ(o1, o2);
    EXPECT_EQ(o1, o3);
    EXPECT_EQ(other->last_step().uav_points, s->last_step().uav_points);
    EXPECT_EQ(other->last_step().point_normalised_aoi, s->last_step().point_normalised_aoi);
    EXPECT_EQ(other->metrics().cumulative_reward, s->metrics().cumulative_reward);
    // Reverse: play on from the copy, the original stays as it was.
    if (++step == 10) {
      const double before = s->metrics().cumulative_reward;
      if (!other->is_terminal()) other->apply_action(0);
      EXPECT_EQ(s->metrics().cumulative_reward, before);
      other->copy_from(*s);
    }
  }
  // Reset of a state whose episode a clone shares leaves the clone intact.
  auto keep = s->clone();
  game.reset(*s, 99);
  EXPECT_TRUE(keep->is_terminal());
  EXPECT_FALSE(s->is_terminal());
  EXPECT_EQ(s->time_slot(), 0);
}

TEST(UavEnvTest, ObservationSizesAndRange) {
  Config c;
  const UavGame rich(c, 1);
  EXPECT_EQ(rich.observation_size(), 3 * 3 + 4 + 2 * 14 + 2 * 3 + 1);
  c.mdp.observation = "paper";
  const UavGame paper(c, 1);
  EXPECT_EQ(paper.observation_size(), 3 * 3 + 4);
  c.mdp.observation = "bogus";
  EXPECT_THROW(UavGame(c, 1), ConfigError);
  for (const UavGame* g : {&rich, &paper}) {
    auto s = g->new_state(5);
    Rng rng(1);
    std::vector<float> obs(g->observation_size());
    while (!s->is_terminal()) {
      s->observation(obs);
      for (float x : obs) {
        EXPECT_GE(x, 0.0f);
        EXPECT_LE(x, 1.0f);
      }
      s->apply_action(random_legal(*s, rng));
    }
    s->observation(obs);
    EXPECT_FLOAT_EQ(obs[9], 0.5f);  // b's x / area
    if (g == &rich) {               // t / T at the end (earlier than T when all batteries ran out)
      EXPECT_FLOAT_EQ(obs.back(), static_cast<float>(s->time_slot() / 60.0));
    }
  }
}

TEST(UavEnvTest, MetricsAgreeWithStepRecords) {
  const Config c;
  const UavGame game(c, 8);
  auto s = game.new_state(123);
  Rng rng(2);
  double reward = 0, delivered = 0, energy = 0, aoi = 0, uplink = 0;
  int traj = 0, en = 0, ao = 0, ok_uplinks = 0;
  while (!s->is_terminal()) {
    reward += s->apply_action(random_legal(*s, rng));
    const StepRecord& r = s->last_step();
    delivered += r.delivered_bits;
    uplink += r.uplink_bits;
    energy += r.energy_j;
    aoi += r.mean_normalised_aoi;
    traj += r.trajectory_violated;
    en += r.energy_violated;
    ao += r.aoi_violated;
    ok_uplinks += r.successful_uplinks;
    double e = 0;
    for (int u = 0; u < game.num_uavs(); ++u)
      e += r.uav_propulsion_energy_j[u] + r.uav_backhaul_energy_j[u];
    EXPECT_NEAR(e, r.energy_j, 1e-9 * e);
  }
  const EpisodeMetrics m = s->metrics();
  const double T = s->time_slot();  // random flights may empty the batteries before 60
  EXPECT_EQ(m.slots, T);
  EXPECT_GT(T, 0.0);
  EXPECT_NEAR(m.cumulative_reward, reward, 1e-9);
  EXPECT_DOUBLE_EQ(m.delivered_bits, delivered);
  EXPECT_NEAR(m.energy_j, energy, 1e-9 * energy);
  EXPECT_NEAR(m.mean_normalised_aoi, aoi / T, 1e-12);
  EXPECT_DOUBLE_EQ(m.trajectory_violation_fraction, traj / T);
  EXPECT_DOUBLE_EQ(m.energy_violation_fraction, en / T);
  EXPECT_DOUBLE_EQ(m.aoi_violation_fraction, ao / T);
  EXPECT_NEAR(m.uav_resource_utilisation, ok_uplinks / (3.0 * 100 * T), 1e-12);
  EXPECT_NEAR(m.bandwidth_efficiency_bps_per_hz, (uplink + delivered) / (T * 6.0) / (20e6 + 2e9),
              1e-15);
  EXPECT_GT(uplink, 0.0);
}

TEST(UavEnvTest, ExplicitGraphIsChecked) {
  const Config c = tiny_config();
  TrajectoryGraph g = tiny_graph({200.0, 150.0});
  g.adjacency[1].clear();  // asymmetric
  EXPECT_THROW(UavGame(c, g), ConfigError);
  TrajectoryGraph far = tiny_graph({200.0, 150.0});
  far.adjacency[0][1].length_m = far.adjacency[2][0].length_m = 700.0;  // > 600 m flyable
  EXPECT_THROW(UavGame(c, far), ConfigError);
}

}  // namespace
}  // namespace uavnav::env

namespace uavnav::env {
namespace {

TEST(UavEnvTest, GainTableMatchesTheChannelModel) {
  Config c;
  c.scenario.uav_altitude_min_m = 60.0;  // low altitude: the sharpest curve of eqs. (1)-(3)
  const UavGame game(c, 12);
  Rng rng(4);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const int u = static_cast<int>(rng.uniform_int(3));
    const double d = n < 200 ? n * 0.013 : rng.uniform(0.0, 2900.0);
    const double exact = ref_rx_w(c, game.graph().uav_altitudes_m[u], d);
    worst = std::max(worst, std::abs(game.uplink_gain_w(u, d) / exact - 1.0));
  }
  EXPECT_LT(worst, 1e-8);
  // Beyond the table: exact evaluation.
  const double far = ref_rx_w(c, game.graph().uav_altitudes_m[0], 9000.0);
  EXPECT_NEAR(game.uplink_gain_w(0, 9000.0) / far, 1.0, 1e-12);
}

TEST(UavEnvTest, InterferenceBoundHoldsForEveryCoveredDevice) {
  // The uplink skips the exact interference when its bound already drains a buffer: the bound
  // must hold for every device a UAV at q can serve, seen from every point p. It must also
  // bind: far pairs get a bound well below the strongest power.
  for (const double altitude_min_m : {60.0, 100.0}) {
    Config c;
    c.scenario.uav_altitude_min_m = altitude_min_m;
    const UavGame game(c, 5, GainStorage::kOnDemand);
    const int P = game.num_points(), U = game.num_uavs();
    int tight = 0;
    for (std::uint64_t e = 0; e < 5; ++e) {
      const auto s = game.new_state(e);
      for (int q = 0; q < P; ++q)
        for (const int i : s->devices_in_coverage(q))
          for (int p = 0; p < P; ++p)
            for (int u = 0; u < U; ++u) {
              const auto& d = s->layout().devices[i];
              const double gain_w = game.device_gain_w(u, p, d.x_m, d.y_m);
              ASSERT_LE(gain_w, game.interference_bound_w(p, q, u))
                  << "p " << p << " q " << q << " u " << u << " device " << i;
              tight += game.interference_bound_w(p, q, u) < 0.01 * game.uplink_gain_w(u, 0.0);
            }
    }
    EXPECT_GT(tight, 0);
  }
}

TEST(UavEnvTest, GainStoragesGiveTheSameBits) {
  // kTable and kOnDemand keep the interference powers differently; every slot must agree to
  // the bit: random safe and random legal play, a reset in between, several seeds, and a
  // layout with a device beyond the gain table (the exact model) and far from every point.
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    Config c;
    if (seed == 3) c.scenario.num_points = 6;
    const UavGame table(c, seed, GainStorage::kTable);
    const UavGame on_demand(c, seed, GainStorage::kOnDemand);
    Rng rng(seed);
    std::vector<std::uint8_t> mask(static_cast<size_t>(table.num_distinct_actions()));
    for (std::uint64_t e = 0; e < 4; ++e) {
      scenario::EpisodeLayout layout = scenario::draw_episode(table.graph(), c, 100 + e);
      if (e == 3) layout.devices[0].x_m = 9000.0;  // beyond the table
      auto a = table.new_state(layout);
      auto b = on_demand.new_state(layout);
      while (!a->is_terminal()) {
        (e % 2 == 0 ? a->safe_actions_mask(mask) : a->legal_actions_mask(mask));
        std::vector<int> legal;
        for (size_t k = 0; k < mask.size(); ++k)
          if (mask[k]) legal.push_back(static_cast<int>(k));
        const int action = legal[rng.uniform_int(static_cast<std::uint32_t>(legal.size()))];
        const double ra = a->apply_action(action), rb = b->apply_action(action);
        ASSERT_EQ(std::memcmp(&ra, &rb, sizeof ra), 0)
            << "seed " << seed << " slot " << a->time_slot();
        const StepRecord &x = a->last_step(), &y = b->last_step();
        ASSERT_EQ(x.uav_uplink_bits, y.uav_uplink_bits);
        ASSERT_EQ(x.uav_delivered_bits, y.uav_delivered_bits);
        ASSERT_EQ(x.successful_uplinks, y.successful_uplinks);
        ASSERT_EQ(b->is_terminal(), a->is_terminal());
      }
      ASSERT_EQ(a->episode_gain_w(), b->episode_gain_w());
    }
  }
}

}  // namespace
}  // namespace uavnav::env
