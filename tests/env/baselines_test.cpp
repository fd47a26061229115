#include "uavnav/env/baselines.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>
#include <vector>

#include "uavnav/core/config.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/env/shaping.hpp"
#include "uavnav/env/uav_env.hpp"
#include "uavnav/scenario/scenario.hpp"

namespace uavnav::env {
namespace {

Config small_config(int points) {
  Config config;
  config.scenario.num_points = points;
  return config;
}

std::vector<int> legal_actions(const State& state) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(state.num_distinct_actions()));
  state.legal_actions_mask(mask);
  std::vector<int> out;
  for (std::size_t a = 0; a < mask.size(); ++a) {
    if (mask[a] != 0) out.push_back(static_cast<int>(a));
  }
  return out;
}

// What one action scores for greedy, computed here from a fresh clone and the step record.
struct Score {
  int action;
  double reward, ee, aoi;
};

// The immediate reward greedy-shaped decides on, recomputed from its definition (docs/agents.md):
// eq. (19) + alpha_1 c per point covered in the slot; at the final slot (16) is given back.
double shaped_by_hand(const UavState& before, const UavState& after, double reward) {
  const MdpConfig& mdp = before.game().config().mdp;
  const double c = mdp.alpha1 * mdp.coverage_penalty_per_point;
  reward += c * (before.uncovered_points() - after.uncovered_points());
  if (after.is_terminal()) reward += c * after.uncovered_points();
  return reward;
}

// Over the agents' action set: the valid actions that keep (15), or all valid ones.
std::vector<Score> enumerate_scores(const UavState& state, bool shaped) {
  std::vector<int> actions;
  for (const int a : legal_actions(state)) {
    if (!state.would_violate_trajectory(a)) actions.push_back(a);
  }
  if (actions.empty()) actions = legal_actions(state);
  std::vector<Score> out;
  for (const int a : actions) {
    std::unique_ptr<State> copy = state.clone();
    auto& uav = dynamic_cast<UavState&>(*copy);
    double r = uav.apply_action(a);
    if (shaped) r = shaped_by_hand(state, uav, r);
    out.push_back({a, r, uav.last_step().ee_bit_per_j, uav.last_step().mean_normalised_aoi});
  }
  return out;
}

// The lexicographic maximum of (reward, EE, -AoI), lowest index among equal triples.
int lexicographic_best(const std::vector<Score>& scores) {
  const auto key = [](const Score& s) { return std::make_tuple(s.reward, s.ee, -s.aoi); };
  const Score* best = &scores.front();
  for (const Score& s : scores) {
    if (key(s) > key(*best)) best = &s;  // strict: equal triples keep the first (lowest index)
  }
  return best->action;
}

// Property test over many random states: greedy's (reward, EE, -AoI) is the lexicographic
// maximum over the valid actions, and deciding leaves the state unchanged.
TEST(GreedyPolicy, PicksTheLexicographicMaximumOfRewardEeAndAoi) {
  for (const bool shaped : {false, true}) {
    int states = 0, tied_states = 0;
    for (const int points : {6, 10, 14}) {
      const UavGame game(small_config(points), 7 + points);
      GreedyPolicy greedy(GreedyOptions{TieBreak::kEe, shaped});
      RandomSafePolicy mover(game);
      for (int episode = 0; episode < 4; ++episode) {
        std::unique_ptr<UavState> state = game.new_state(100 + episode);
        mover.begin_episode(100 + episode);
        greedy.begin_episode(100 + episode);
        for (int slot = 0; !state->is_terminal(); ++slot) {
          std::vector<float> before(static_cast<std::size_t>(game.observation_size()));
          state->observation(before);
          const std::vector<Score> scores = enumerate_scores(*state, shaped);
          const int expected = lexicographic_best(scores);
          const int chosen = greedy.select_action(*state);
          ASSERT_EQ(chosen, expected) << "shaped " << shaped << " |P| " << points << " episode "
                                      << episode << " slot " << slot;
          const auto best = std::find_if(scores.begin(), scores.end(),
                                         [&](const Score& s) { return s.action == chosen; });
          EXPECT_EQ(greedy.last_best_reward(), best->reward);
          EXPECT_EQ(greedy.last_best_ee_bit_per_j(), best->ee);
          EXPECT_EQ(greedy.last_best_mean_aoi(), best->aoi);
          const int at_best =
              static_cast<int>(std::count_if(scores.begin(), scores.end(), [&](const Score& s) {
                return s.reward == best->reward;
              }));
          if (at_best > 1) ++tied_states;
          ++states;
          std::vector<float> after(before.size());
          state->observation(after);
          EXPECT_EQ(before, after);
          EXPECT_EQ(state->time_slot(), slot);
          // Move on along a random-safe trajectory, so that later slots are varied states.
          state->apply_action(mover.select_action(*state));
        }
      }
    }
    // The property must be exercised where it matters: states with tied best rewards.
    EXPECT_GT(tied_states, states / 10) << "shaped " << shaped;
  }
}

// The ee rule's order, table-driven: reward first, then EE, then the lower AoI; equal
// scores are never preferred, so the lower index keeps its place.
TEST(GreedyPolicy, EeRuleOrdersByRewardThenEeThenLowerAoi) {
  struct Case {
    GreedyScore candidate, incumbent;
    bool prefers;
  };
  const Case cases[] = {
      {{0.2, 10.0, 0.9}, {0.1, 99.0, 0.1}, true},  // higher reward wins outright
      {{0.1, 99.0, 0.1}, {0.2, 10.0, 0.9}, false},
      {{0.0, 500.0, 0.9}, {0.0, 400.0, 0.1}, true},  // tie at 0: higher EE
      {{0.0, 400.0, 0.1}, {0.0, 500.0, 0.9}, false},
      {{0.0, 400.0, 0.3}, {0.0, 400.0, 0.4}, true},  // tie in reward and EE: lower AoI
      {{0.0, 400.0, 0.4}, {0.0, 400.0, 0.3}, false},
      {{-1.0, 0.0, 0.5}, {-1.0, 0.0, 0.5}, false},  // equal: the incumbent (lower index) stays
  };
  for (const Case& c : cases) {
    EXPECT_EQ(ee_rule_prefers(c.candidate, c.incumbent), c.prefers)
        << c.candidate.reward << " " << c.candidate.ee_bit_per_j << " " << c.candidate.mean_aoi;
  }
}

// A constructed tie: with mdp.aoi_threshold = 0, (18) breaks in every slot, so every action
// that keeps (15) and (17) pays exactly 0 under eq. (19); they differ in EE. The ee rule picks
// the highest EE among them; the old first rule picks joint action 0 (every UAV stays).
TEST(GreedyPolicy, BreaksTiesAtZeroRewardByTheHighestEe) {
  Config config = small_config(10);
  config.mdp.aoi_threshold = 0.0;
  config.mdp.ee_threshold = 0.0;
  const UavGame game(config, 5);
  int states = 0, staying_not_best = 0;
  for (int episode = 0; episode < 5; ++episode) {
    std::unique_ptr<UavState> state = game.new_state(900 + episode);
    RandomSafePolicy mover(game);
    mover.begin_episode(900 + episode);
    for (int slot = 0; slot < 20 && !state->is_terminal(); ++slot) {
      const std::vector<Score> scores = enumerate_scores(*state, false);
      double best_ee = -1.0;
      std::set<double> tied_ees;
      for (const Score& s : scores) {
        ASSERT_LE(s.reward, 0.0);  // nothing can pay while (18) is broken
        if (s.reward != 0.0) continue;
        tied_ees.insert(s.ee);
        best_ee = std::max(best_ee, s.ee);
      }
      ASSERT_GT(tied_ees.size(), 1u) << "the tied actions must differ in EE";
      GreedyPolicy by_ee(GreedyOptions{TieBreak::kEe, false});
      const int chosen = by_ee.select_action(*state);
      EXPECT_EQ(by_ee.last_best_reward(), 0.0);
      EXPECT_EQ(by_ee.last_best_ee_bit_per_j(), best_ee);
      GreedyPolicy first(GreedyOptions{TieBreak::kFirst, false});
      EXPECT_EQ(first.select_action(*state), 0);
      staying_not_best += chosen != 0 ? 1 : 0;
      ++states;
      state->apply_action(mover.select_action(*state));
    }
  }
  // The two rules must differ somewhere, or the test could not tell them apart.
  EXPECT_GT(staying_not_best, states / 10);
}

// The random rule: always an action of the highest reward, deterministic per episode seed,
// and not always the same one among ties.
TEST(GreedyPolicy, RandomTieBreakIsSeededAndStaysAmongTheBest) {
  const UavGame game(small_config(14), 3);
  auto play = [&](std::uint64_t seed, std::set<int>* distinct_ties) {
    GreedyPolicy greedy(GreedyOptions{TieBreak::kRandom, false});
    std::unique_ptr<UavState> state = game.new_state(seed);
    greedy.begin_episode(seed);
    std::vector<int> actions;
    while (!state->is_terminal()) {
      const std::vector<Score> scores = enumerate_scores(*state, false);
      double best = scores.front().reward;
      for (const Score& s : scores) best = std::max(best, s.reward);
      const int a = greedy.select_action(*state);
      const auto it =
          std::find_if(scores.begin(), scores.end(), [&](const Score& s) { return s.action == a; });
      EXPECT_EQ(it->reward, best);
      if (distinct_ties != nullptr &&
          std::count_if(scores.begin(), scores.end(),
                        [&](const Score& s) { return s.reward == best; }) > 1) {
        distinct_ties->insert(a);
      }
      actions.push_back(a);
      state->apply_action(a);
    }
    return actions;
  };
  std::set<int> tied_choices;
  const std::vector<int> first = play(77, &tied_choices);
  EXPECT_EQ(play(77, nullptr), first);
  EXPECT_NE(play(78, nullptr), first);
  EXPECT_GT(tied_choices.size(), 2u);
}

// Under coverage shaping an episode's shaped return is its eq. (19) return plus alpha_1 c
// times the points uncovered at the start (docs/agents.md).
TEST(CoverageShaping, ShapedReturnIsTheReturnPlusTheInitialUncoveredPenalty) {
  for (const int points : {6, 14}) {
    Config config = small_config(points);
    config.mdp.coverage_penalty_per_point = 1.5;
    const UavGame game(config, 21);
    RandomSafePolicy mover(game);
    for (int episode = 0; episode < 5; ++episode) {
      std::unique_ptr<UavState> state = game.new_state(300 + episode);
      mover.begin_episode(300 + episode);
      const int uncovered_at_start = state->uncovered_points();
      double shaped = 0.0, plain = 0.0;
      while (!state->is_terminal()) {
        const int before = state->uncovered_points();
        const double r = state->apply_action(mover.select_action(*state));
        plain += r;
        shaped += coverage_shaped_reward(*state, r, before);
      }
      EXPECT_NEAR(shaped, plain + 1.5 * uncovered_at_start, 1e-9);
      EXPECT_NEAR(plain, state->metrics().cumulative_reward, 1e-9);
    }
  }
}

TEST(GreedyPolicy, ChoiceEqualsTheRewardOfApplyingIt) {
  const UavGame game(small_config(8), 3);
  GreedyPolicy greedy;
  std::unique_ptr<UavState> state = game.new_state(42);
  while (!state->is_terminal()) {
    const int a = greedy.select_action(*state);
    ASSERT_TRUE(state->is_legal(a));
    const double predicted = greedy.last_best_reward();
    EXPECT_DOUBLE_EQ(state->apply_action(a), predicted);
  }
}

// greedy-credit ranks by the uavnav agent's training reward: eq. (19), the coverage credit and
// the EE credit of agent_uavnav.aoi_miss_ee_weight, each action's value computed here from a
// clone, the credit part of the chosen value in some slots.
TEST(GreedyPolicy, CreditRanksByTheUavnavTrainingReward) {
  Config config = small_config(10);
  config.mdp.aoi_threshold = 0.3;  // (18) breaks in many slots
  config.agent_uavnav.aoi_miss_ee_weight = 1.0;
  const UavGame game(config, 5);
  auto credit = make_baseline_policy("greedy-credit", game);
  EXPECT_EQ(credit->name(), "greedy-credit");
  std::vector<std::uint8_t> safe(game.num_distinct_actions());
  UavState next(game);
  int credited = 0;
  for (int episode = 0; episode < 3; ++episode) {
    std::unique_ptr<UavState> state = game.new_state(60 + episode);
    credit->begin_episode(60 + episode);
    while (!state->is_terminal()) {
      state->safe_actions_mask(safe);
      double best = -1e300, best_credit = 0.0;
      for (std::size_t a = 0; a < safe.size(); ++a) {
        if (safe[a] == 0) continue;
        next.copy_from(*state);
        const int before = state->uncovered_points();
        const double r =
            coverage_shaped_reward(next, next.apply_action(static_cast<int>(a)), before);
        const StepRecord& s = next.last_step();
        const bool pays = s.aoi_violated && !s.trajectory_violated && !s.energy_violated;
        const double value_credit = pays ? 1.0 * config.mdp.alpha1 * s.normalised_ee : 0.0;
        if (r + value_credit > best) {
          best = r + value_credit;
          best_credit = value_credit;
        }
      }
      const int a = credit->select_action(*state);
      ASSERT_EQ(safe[a], 1);
      EXPECT_DOUBLE_EQ(dynamic_cast<GreedyPolicy&>(*credit).last_best_reward(), best);
      credited += best_credit > 0.0;
      state->apply_action(a);
    }
  }
  EXPECT_GT(credited, 0);
}

TEST(RandomPolicy, PicksOnlyValidActionsAndIsDeterministicPerSeed) {
  const UavGame game(small_config(12), 11);
  auto play = [&](std::uint64_t seed) {
    RandomPolicy policy;
    std::unique_ptr<UavState> state = game.new_state(5);
    policy.begin_episode(seed);
    std::vector<int> actions;
    while (!state->is_terminal()) {
      const int a = policy.select_action(*state);
      EXPECT_TRUE(state->is_legal(a)) << a;
      actions.push_back(a);
      state->apply_action(a);
    }
    return actions;
  };
  const std::vector<int> a1 = play(1);
  EXPECT_EQ(a1, play(1));
  EXPECT_NE(a1, play(2));
  // Uniform over many valid actions: far more than a handful of distinct choices.
  EXPECT_GT(std::set<int>(a1.begin(), a1.end()).size(), 10u);
}

TEST(RandomSafePolicy, NeverViolatesTrajectoryConstraint) {
  for (const int points : {6, 10, 14}) {
    const UavGame game(small_config(points), 21);
    RandomSafePolicy policy(game);
    int moves = 0;
    for (int episode = 0; episode < 5; ++episode) {
      std::unique_ptr<UavState> state = game.new_state(1000 + episode);
      policy.begin_episode(1000 + episode);
      while (!state->is_terminal()) {
        const int a = policy.select_action(*state);
        ASSERT_TRUE(state->is_legal(a));
        EXPECT_FALSE(state->would_violate_trajectory(a));
        if (a != 0) ++moves;
        state->apply_action(a);
        EXPECT_FALSE(state->last_step().trajectory_violated) << "points " << points;
      }
      EXPECT_EQ(state->metrics().trajectory_violation_fraction, 0.0);
    }
    EXPECT_GT(moves, 0) << "random-safe should move, not only stay";
  }
}

TEST(RandomSafePolicy, IsDeterministicPerSeed) {
  const UavGame game(small_config(10), 2);
  auto play = [&](std::uint64_t seed) {
    RandomSafePolicy policy(game);
    std::unique_ptr<UavState> state = game.new_state(9);
    policy.begin_episode(seed);
    std::vector<int> actions;
    while (!state->is_terminal())
      actions.push_back(policy.select_action(*state)), state->apply_action(actions.back());
    return actions;
  };
  EXPECT_EQ(play(4), play(4));
  EXPECT_NE(play(4), play(5));
}

TEST(StayPolicy, AlwaysStays) {
  const UavGame game(small_config(9), 4);
  StayPolicy policy;
  std::unique_ptr<UavState> state = game.new_state(3);
  std::vector<int> start;
  for (int u = 0; u < game.num_uavs(); ++u) start.push_back(state->uav_point(u));
  std::vector<int> moves(static_cast<std::size_t>(game.num_uavs()));
  while (!state->is_terminal()) {
    const int a = policy.select_action(*state);
    game.decode_action(a, moves);
    EXPECT_EQ(std::count(moves.begin(), moves.end(), 0), game.num_uavs());
    state->apply_action(a);
  }
  for (int u = 0; u < game.num_uavs(); ++u) EXPECT_EQ(state->uav_point(u), start[u]);
}

TEST(PatrolPolicy, PartitionsPointsAndVisitsThemReturningToBs) {
  const int b = scenario::kBsPoint;
  int clean_episodes = 0;
  for (const int points : {6, 10, 14}) {
    const UavGame game(small_config(points), 13);
    PatrolPolicy policy(game);
    for (int episode = 0; episode < 6; ++episode) {
      std::unique_ptr<UavState> state = game.new_state(500 + episode);
      policy.begin_episode(500 + episode);
      std::vector<int> b_visits(static_cast<std::size_t>(game.num_uavs()), 0);
      std::vector<std::set<int>> visited(static_cast<std::size_t>(game.num_uavs()));
      bool first = true;
      bool regions_cover_all = false;
      int longest_approach = 0;
      int last_violation_slot = 0;
      while (!state->is_terminal()) {
        const int a = policy.select_action(*state);
        ASSERT_TRUE(state->is_legal(a));
        if (first) {
          // Regions: disjoint, b excluded, together every other point.
          std::set<int> all;
          std::size_t total = 0;
          for (const auto& region : policy.assigned_points()) {
            total += region.size();
            all.insert(region.begin(), region.end());
          }
          EXPECT_EQ(total, all.size());
          EXPECT_EQ(all.count(b), 0u);
          EXPECT_LE(static_cast<int>(all.size()), points - 1);
          regions_cover_all = static_cast<int>(all.size()) == points - 1;
          // Longest first flight to b: the slots until every UAV is on its cycle.
          for (const auto& path : policy.approaches()) {
            longest_approach = std::max(longest_approach, static_cast<int>(path.size()));
            if (!path.empty()) {
              EXPECT_EQ(path.back(), b);
            }
          }
          // Every cycle starts after b and ends at b.
          for (const auto& cycle : policy.cycles()) {
            if (!cycle.empty()) {
              EXPECT_EQ(cycle.back(), b);
            }
          }
          first = false;
        }
        state->apply_action(a);
        if (state->last_step().trajectory_violated) last_violation_slot = state->time_slot();
        for (int u = 0; u < game.num_uavs(); ++u) {
          visited[u].insert(state->uav_point(u));
          if (state->uav_point(u) == b) ++b_visits[u];
        }
      }
      // Each UAV with a region returns to b more than once in 60 slots.
      for (int u = 0; u < game.num_uavs(); ++u) {
        if (!policy.assigned_points()[u].empty()) {
          EXPECT_GE(b_visits[u], 2) << "uav " << u;
        }
      }
      // (15) can break only on the first flights to b, when start points block the way.
      EXPECT_LE(last_violation_slot, longest_approach + 1);
      const EpisodeMetrics m = state->metrics();
      if (m.trajectory_violation_fraction == 0.0) {
        ++clean_episodes;
        EXPECT_TRUE(regions_cover_all);
        // Small graphs: one cycle per region fits in the horizon, so every point is covered.
        if (points <= 10) {
          EXPECT_EQ(m.uncovered_points, 0.0) << points << " " << episode;
        }
      }
    }
  }
  EXPECT_GE(clean_episodes, 6);
}

TEST(PatrolPolicy, FollowsItsPlanSlotBySlot) {
  const UavGame game(small_config(14), 5);
  PatrolPolicy policy(game);
  for (int episode = 0; episode < 5; ++episode) {
    std::unique_ptr<UavState> state = game.new_state(70 + episode);
    policy.begin_episode(70 + episode);
    std::vector<std::vector<int>> expected;  // per UAV: position after each slot
    while (!state->is_terminal()) {
      const int a = policy.select_action(*state);
      if (state->time_slot() == 0) {
        for (int u = 0; u < game.num_uavs(); ++u) {
          std::vector<int> seq = policy.approaches()[u];
          const auto& cycle = policy.cycles()[u];
          while (!cycle.empty() && seq.size() < 200)
            seq.insert(seq.end(), cycle.begin(), cycle.end());
          while (seq.size() < 200) seq.push_back(scenario::kBsPoint);
          expected.push_back(seq);
        }
      }
      const int t = state->time_slot();
      state->apply_action(a);
      for (int u = 0; u < game.num_uavs(); ++u) {
        if (state->uav_alive(u)) {
          EXPECT_EQ(state->uav_point(u), expected[u][t]) << u << " " << t;
        }
      }
    }
  }
}

TEST(PatrolPolicy, DwellsTheGivenSlotsAtEachTarget) {
  const UavGame game(small_config(10), 8);
  PatrolPolicy policy(game, 4);
  std::unique_ptr<UavState> state = game.new_state(1);
  policy.select_action(*state);
  for (std::size_t u = 0; u < policy.cycles().size(); ++u) {
    const auto& cycle = policy.cycles()[u];
    for (const int p : policy.assigned_points()[u]) {
      // Somewhere in the cycle p occurs 4 times in a row.
      int best_run = 0;
      int run = 0;
      for (const int q : cycle) {
        run = (q == p) ? run + 1 : 0;
        best_run = std::max(best_run, run);
      }
      EXPECT_EQ(best_run, 4) << "uav " << u << " point " << p;
    }
  }
}

TEST(MakeBaselinePolicy, KnowsEveryNameAndRejectsOthers) {
  const UavGame game(small_config(6), 1);
  for (const std::string& name : baseline_policy_names()) {
    EXPECT_EQ(make_baseline_policy(name, game)->name(), name);
  }
  Config bad = small_config(6);
  bad.baseline.greedy_tie_break = "best";
  const UavGame bad_game(bad, 1);
  EXPECT_THROW(make_baseline_policy("greedy", bad_game), ConfigError);
  try {
    make_baseline_policy("greediest", game);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("greediest"), std::string::npos);
    for (const std::string& name : baseline_policy_names()) {
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace uavnav::env

namespace uavnav::env {
namespace {

// Every baseline refuses a terminal state the same way (stay and patrol used to return an
// action after the episode was over).
TEST(Baselines, EveryBaselineRefusesATerminalState) {
  Config c;
  c.scenario.num_points = 6;
  c.scenario.horizon_slots = 3;
  const UavGame game(c, 2);
  auto state = game.new_state(5);
  while (!state->is_terminal()) state->apply_action(0);
  for (const std::string& name : baseline_policy_names()) {
    auto policy = make_baseline_policy(name, game);
    policy->begin_episode(5);
    try {
      (void)policy->select_action(*state);
      ADD_FAILURE() << name << " chose an action on a terminal state";
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find("the episode is over"), std::string::npos)
          << name << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace uavnav::env

namespace uavnav::env {
namespace {

// baseline.shaping_weight scales greedy-shaped's coverage credit: weight 0 is plain greedy
// (the same actions, slot by slot), and the credit of weight w is w times the unit credit.
TEST(Baselines, ShapingWeightScalesTheCoverageCredit) {
  Config c;
  c.scenario.num_points = 10;
  Config unshaped = c;
  unshaped.baseline.shaping_weight = 0.0;
  const UavGame game(unshaped, 3);
  auto state = game.new_state(7), twin = game.new_state(7);
  auto shaped_zero = make_baseline_policy("greedy-shaped", game);
  auto greedy = make_baseline_policy("greedy", game);
  shaped_zero->begin_episode(7);
  greedy->begin_episode(7);
  while (!state->is_terminal()) {
    const int a = shaped_zero->select_action(*state);
    EXPECT_EQ(a, greedy->select_action(*twin)) << "slot " << state->time_slot();
    state->apply_action(a);
    twin->apply_action(a);
  }
  const UavGame unit_game(c, 3);
  auto s = unit_game.new_state(7);
  const int before = s->uncovered_points();
  s->apply_action(1);  // the first UAV moves: a point may be covered
  const double r = s->last_step().reward;
  const double unit = coverage_shaped_reward(*s, r, before) - r;
  EXPECT_DOUBLE_EQ(coverage_shaped_reward(*s, r, before, 2.0) - r, 2.0 * unit);
  EXPECT_EQ(coverage_shaped_reward(*s, r, before, 1.0), coverage_shaped_reward(*s, r, before));
}

}  // namespace
}  // namespace uavnav::env
