// Trajectory graph and episode layout: invariants over many seeds, determinism, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "uavnav/core/config.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/scenario/scenario.hpp"

namespace uavnav::scenario {
namespace {

double dist(const Point& a, const Point& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

void expect_valid(const TrajectoryGraph& g, const Config& c, std::uint64_t seed) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  const auto& sc = c.scenario;
  ASSERT_EQ(g.num_points(), sc.num_points);
  EXPECT_EQ(check_graph(g, c), "");
  EXPECT_EQ(g.points[kBsPoint].x_m, sc.area_m / 2);
  EXPECT_EQ(g.points[kBsPoint].y_m, sc.area_m / 2);
  EXPECT_TRUE(g.is_connected());
  EXPECT_GE(g.degree(kBsPoint), sc.num_uavs);
  for (int p = 0; p < g.num_points(); ++p) {
    EXPECT_GE(g.points[p].x_m, 0.0);
    EXPECT_LE(g.points[p].x_m, sc.area_m);
    EXPECT_GE(g.points[p].y_m, 0.0);
    EXPECT_LE(g.points[p].y_m, sc.area_m);
    EXPECT_LE(g.degree(p), sc.max_degree);
    EXPECT_GE(g.degree(p), 1);
    for (int q = 0; q < p; ++q) EXPECT_GE(dist(g.points[p], g.points[q]), sc.min_separation_m);
    for (const Link& l : g.adjacency[p]) {
      EXPECT_LE(l.length_m, c.propulsion.max_speed_mps * sc.slot_s);
      EXPECT_NEAR(l.length_m, dist(g.points[p], g.points[l.to]), 1e-9);
      EXPECT_EQ(g.link_length_m(l.to, p), l.length_m);
    }
  }
  ASSERT_EQ(g.num_uavs(), sc.num_uavs);
  for (double h : g.uav_altitudes_m) {
    EXPECT_GE(h, sc.uav_altitude_min_m);
    EXPECT_LE(h, sc.uav_altitude_max_m);
  }
}

TEST(GraphTest, DefaultScenarioHoldsInvariantsOverManySeeds) {
  const Config c;
  for (std::uint64_t seed = 0; seed < 300; ++seed) expect_valid(generate_graph(c, seed), c, seed);
}

TEST(GraphTest, OtherSizesHoldInvariants) {
  for (int points : {4, 6, 10, 20}) {
    Config c;
    c.scenario.num_points = points;
    for (std::uint64_t seed = 0; seed < 50; ++seed) expect_valid(generate_graph(c, seed), c, seed);
  }
  Config c;
  c.scenario.num_uavs = 4;
  c.scenario.max_degree = 5;
  for (std::uint64_t seed = 0; seed < 50; ++seed) expect_valid(generate_graph(c, seed), c, seed);
}

TEST(GraphTest, SameSeedSameGraphOtherSeedDiffers) {
  const Config c;
  const TrajectoryGraph a = generate_graph(c, 7), b = generate_graph(c, 7),
                        d = generate_graph(c, 8);
  ASSERT_EQ(a.num_points(), b.num_points());
  for (int p = 0; p < a.num_points(); ++p) {
    EXPECT_EQ(a.points[p].x_m, b.points[p].x_m);
    EXPECT_EQ(a.points[p].y_m, b.points[p].y_m);
    ASSERT_EQ(a.degree(p), b.degree(p));
  }
  EXPECT_EQ(a.uav_altitudes_m, b.uav_altitudes_m);
  EXPECT_NE(a.points[1].x_m, d.points[1].x_m);
}

TEST(GraphTest, ImpossibleConfigsThrowConfigErrorNamingKeys) {
  Config crowded;
  crowded.scenario.num_points = 60;  // 60 points 350 m apart do not fit in 2 km x 2 km
  try {
    generate_graph(crowded, 1);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scenario.num_points"), std::string::npos) << msg;
    EXPECT_NE(msg.find("scenario.min_separation_m"), std::string::npos) << msg;
    EXPECT_NE(msg.find("scenario.area_m"), std::string::npos) << msg;
  }
  Config sparse;
  sparse.scenario.min_separation_m = 700.0;  // no link of <= 600 m can exist
  EXPECT_THROW(generate_graph(sparse, 1), ConfigError);
  Config degree;
  degree.scenario.num_uavs = 5;  // b needs 5 links but max_degree is 4
  EXPECT_THROW(generate_graph(degree, 1), ConfigError);
  Config too_many_uavs;
  too_many_uavs.scenario.num_points = 3;
  too_many_uavs.scenario.num_uavs = 4;
  too_many_uavs.scenario.max_degree = 4;
  EXPECT_THROW(generate_graph(too_many_uavs, 1), ConfigError);
}

TEST(GraphTest, CheckGraphDetectsBrokenGraphs) {
  const Config c;
  TrajectoryGraph g = generate_graph(c, 3);
  ASSERT_EQ(check_graph(g, c), "");
  TrajectoryGraph moved = g;
  moved.points[0].x_m += 1.0;
  EXPECT_NE(check_graph(moved, c), "");
  TrajectoryGraph asym = g;
  asym.adjacency[0].pop_back();
  EXPECT_NE(check_graph(asym, c), "");
  TrajectoryGraph cut = g;  // remove every link of point 1
  for (const Link& l : g.adjacency[1]) {
    auto& adj = cut.adjacency[l.to];
    for (size_t k = 0; k < adj.size(); ++k)
      if (adj[k].to == 1) adj.erase(adj.begin() + k);
  }
  cut.adjacency[1].clear();
  EXPECT_NE(check_graph(cut, c), "");
}

TEST(LayoutTest, DevicesAndStartsFollowTheRules) {
  const Config c;
  const TrajectoryGraph g = generate_graph(c, 11);
  std::set<int> used_points;
  for (std::uint64_t e = 0; e < 100; ++e) {
    const EpisodeLayout l = draw_episode(g, c, derive_seed(11, Stream::kTrainEpisode, e));
    ASSERT_EQ(static_cast<int>(l.devices.size()), c.scenario.num_devices);
    for (const Device& d : l.devices) {
      EXPECT_NE(d.point, kBsPoint);
      ASSERT_GE(d.point, 1);
      ASSERT_LT(d.point, g.num_points());
      used_points.insert(d.point);
      EXPECT_LE(dist({d.x_m, d.y_m}, g.points[d.point]), c.scenario.device_spread_m + 1e-9);
    }
    ASSERT_EQ(static_cast<int>(l.uav_start_points.size()), c.scenario.num_uavs);
    std::set<int> starts(l.uav_start_points.begin(), l.uav_start_points.end());
    EXPECT_EQ(static_cast<int>(starts.size()), c.scenario.num_uavs);
    for (int s : l.uav_start_points) {
      EXPECT_GE(s, 0);
      EXPECT_LT(s, g.num_points());
    }
  }
  EXPECT_EQ(static_cast<int>(used_points.size()), g.num_points() - 1);
}

TEST(LayoutTest, DeviceCountRangeAndDeterminism) {
  Config c;
  c.scenario.num_devices = 20;
  c.scenario.num_devices_max = 30;
  const TrajectoryGraph g = generate_graph(c, 5);
  std::set<size_t> counts;
  for (std::uint64_t e = 0; e < 200; ++e) {
    const EpisodeLayout l = draw_episode(g, c, e);
    EXPECT_GE(l.devices.size(), 20u);
    EXPECT_LE(l.devices.size(), 30u);
    counts.insert(l.devices.size());
  }
  EXPECT_GT(counts.size(), 5u);
  const EpisodeLayout a = draw_episode(g, c, 42), b = draw_episode(g, c, 42),
                      d = draw_episode(g, c, 43);
  ASSERT_EQ(a.devices.size(), b.devices.size());
  for (size_t i = 0; i < a.devices.size(); ++i) {
    EXPECT_EQ(a.devices[i].x_m, b.devices[i].x_m);
    EXPECT_EQ(a.devices[i].point, b.devices[i].point);
  }
  EXPECT_EQ(a.uav_start_points, b.uav_start_points);
  EXPECT_NE(a.devices[0].x_m, d.devices[0].x_m);
}

}  // namespace
}  // namespace uavnav::scenario
