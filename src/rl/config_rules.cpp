// The agent sections: [agent] (the paper's agents, dqn-replay and dqn) and [agent_uavnav]
// (the uavnav agent) share one list of keys. Assembled with the other layers' sections in
// experiments/config_io.cpp.
#include "uavnav/rl/config_rules.hpp"

#include <cstdint>
#include <string>

namespace uavnav::rl {
namespace {

#define UAVNAV_AGENT_ENTRIES(section)                                                             \
  {UAVNAV_CONFIG_KEY(section, hidden_layers), ConfigRange::closed(1, 16),                         \
   "fully connected hidden layers (Sec. VI: 2)"},                                                 \
      {UAVNAV_CONFIG_KEY(section, hidden_units), ConfigRange::closed(1, 4096),                    \
       "units per hidden layer (Sec. VI: 100)"},                                                  \
      {UAVNAV_CONFIG_KEY(section, gamma), ConfigRange::closed(0, 1),                              \
       "discount factor (Table II: 0.7)"},                                                        \
      {UAVNAV_CONFIG_KEY(section, optimizer), {"adam", "sgd"}, "optimiser"},                      \
      {UAVNAV_CONFIG_KEY(section, learning_rate), ConfigRange::open_closed(0, 10),                \
       "optimiser step size"},                                                                    \
      {UAVNAV_CONFIG_KEY(section, momentum), ConfigRange::closed_open(0, 1),                      \
       "SGD momentum (sgd only)"},                                                                \
      {UAVNAV_CONFIG_KEY(section, loss), {"huber", "mse"}, "temporal-difference loss"},           \
      {UAVNAV_CONFIG_KEY(section, replay_capacity), ConfigRange::closed(1, 1e7),                  \
       "M, replay memory size, transitions (Sec. VI: 200)"},                                      \
      {UAVNAV_CONFIG_KEY(section, batch_size), ConfigRange::closed(1, 65536),                     \
       "transitions per update"},                                                                 \
      {UAVNAV_CONFIG_KEY(section, target_sync_steps), ConfigRange::closed(1, 1e7),                \
       "updates between copies of the online network to the target network"},                     \
      {UAVNAV_CONFIG_KEY(section, epsilon_start), ConfigRange::closed(0, 1),                      \
       "initial exploration probability"},                                                        \
      {UAVNAV_CONFIG_KEY(section, epsilon_end), ConfigRange::closed(0, 1),                        \
       "final exploration probability"},                                                          \
      {UAVNAV_CONFIG_KEY(section, epsilon_decay_episodes), ConfigRange::closed(0, 1e7),           \
       "episodes of linear decay from epsilon_start to epsilon_end"},                             \
      {UAVNAV_CONFIG_KEY(section, epsilon_decay_max_fraction), ConfigRange::closed(0, 1),         \
       "the decay is at most this fraction of agent.train_episodes (so a short budget still "     \
       "ends exploiting); 0 = no cap"},                                                           \
      {UAVNAV_CONFIG_KEY(section, train_episodes), ConfigRange::closed(0, 1e7),                   \
       "default training budget, episodes"},                                                      \
      {UAVNAV_CONFIG_KEY(section, learn_start_steps), ConfigRange::closed(0, 1e9),                \
       "transitions collected before the first update"},                                          \
      {UAVNAV_CONFIG_KEY(section, action_set),                                                    \
       {"safe", "valid"},                                                                         \
       "moves the agent chooses from: safe (valid and keeping (15)) or valid (all valid moves)"}, \
      {UAVNAV_CONFIG_KEY(section, reward_shaping),                                                \
       {"coverage", "none"},                                                                      \
       "coverage: the (16) penalty credited when a point is covered; none: as in the paper"},     \
      {UAVNAV_CONFIG_KEY(section, aoi_miss_ee_weight), ConfigRange::closed(0, 1),                 \
       "training reward: in a slot that breaks (18) only, where eq. (19) pays 0, this share of "  \
       "alpha1 times the slot's normalised EE (0: eq. (19))"},                                    \
      {UAVNAV_CONFIG_KEY(section, features),                                                      \
       {"moves", "env", "lookahead"},                                                             \
       "network input: moves (observation plus per-(UAV, move) features), env (observation) or "  \
       "lookahead (moves plus every joint action's one-step reward, added to its Q)"},            \
      {UAVNAV_CONFIG_KEY(section, target),                                                        \
       {"max", "double"},                                                                         \
       "bootstrap: max (eq. 25, max over a' under the target network) or double (argmax under "   \
       "the online network, valued by the target network; van Hasselt et al. 2016)"},             \
      {UAVNAV_CONFIG_KEY(section, head),                                                          \
       {"joint", "dueling", "branching"},                                                         \
       "output layer: joint (one Q per joint action, Sec. VI), dueling (V + A - mean A) or "      \
       "branching (one dueling branch per UAV over its moves; Tavakoli et al. 2018)"},            \
      {UAVNAV_CONFIG_KEY(section, n_step), ConfigRange::closed(1, 1000),                          \
       "n of the n-step return sum_k gamma^k R_{t+k} + gamma^n v(s_{t+n}) (1: eq. 25)"},          \
      {UAVNAV_CONFIG_KEY(section, update_period), ConfigRange::closed(1, 1000),                   \
       "environment steps per gradient update (1: Alg. 1, one update every step)"},               \
      {UAVNAV_CONFIG_KEY(section, replay),                                                        \
       {"uniform", "prioritized"},                                                                \
       "minibatch draw: uniform (eq. 27) or prioritized (proportional to |TD error|^alpha, "      \
       "with importance weights; Schaul et al. 2016)"},                                           \
      {UAVNAV_CONFIG_KEY(section, priority_alpha), ConfigRange::closed(0, 1),                     \
       "prioritized: exponent alpha of P(i) ~ p_i^alpha (0 = uniform)"},                          \
      {UAVNAV_CONFIG_KEY(section, priority_beta_start), ConfigRange::closed(0, 1),                \
       "prioritized: importance-weight exponent at the first episode, annealed linearly to 1 "    \
       "at the last"},                                                                            \
      {UAVNAV_CONFIG_KEY(section, priority_epsilon), ConfigRange::open_closed(0, 1e6),            \
       "prioritized: p_i = |TD error_i| + this, so every transition can be drawn"},               \
      {UAVNAV_CONFIG_KEY(section, demo_episodes), ConfigRange::closed(0, 1e6),                    \
       "training episodes at the start played by the planner ([planner]) as demonstrations, "     \
       "kept in the replay memory (DQfD, Hester et al. 2018); 0 = none"},                         \
      {UAVNAV_CONFIG_KEY(section, demo_margin), ConfigRange::closed(0, 1e6),                      \
       "demonstrations: margin l of the loss max_a [Q(s,a) + l [a != a_E]] - Q(s,a_E), in "       \
       "reward units"},                                                                           \
      {UAVNAV_CONFIG_KEY(section, demo_loss_weight), ConfigRange::closed(0, 1e6),                 \
       "demonstrations: weight lambda_E of that margin loss (0 = the TD loss only)"},             \
      {UAVNAV_CONFIG_KEY(section, demo_candidates), ConfigRange::closed(0, 4096),                 \
       "demonstrations and labels: joint actions the teaching planner rolls out per decision "    \
       "(planner.method = rollout; mcts ignores it); 0 = planner.candidates"},                    \
  {                                                                                               \
    UAVNAV_CONFIG_KEY(section, expert_label_rate), ConfigRange::closed(0, 1),                     \
        "share of the agent's own training steps, after the demonstrations, labelled with the "   \
        "planner's action there (DAgger); the margin loss applies to them (0 = none)"             \
  }

void check_agent(const std::string& section, const AgentConfig& a) {
  if (a.batch_size > a.replay_capacity) {
    config_inconsistent(section + ".batch_size = " + std::to_string(a.batch_size) + ", " + section +
                            ".replay_capacity = " + std::to_string(a.replay_capacity),
                        "need batch_size <= replay_capacity");
  }
  if (a.epsilon_end > a.epsilon_start) {
    config_inconsistent(section + ".epsilon_end = " + config_number_text(a.epsilon_end) + ", " +
                            section + ".epsilon_start = " + config_number_text(a.epsilon_start),
                        "exploration decays: need epsilon_end <= epsilon_start");
  }
}

}  // namespace

void check_demonstrations_fit(const std::string& section, const AgentConfig& a, int horizon_slots) {
  // The demonstrations stay in M for the whole run, so they must leave room for the rest.
  const std::int64_t demo_transitions = static_cast<std::int64_t>(a.demo_episodes) * horizon_slots;
  if (a.demo_episodes > 0 && demo_transitions >= a.replay_capacity) {
    config_inconsistent(section + ".demo_episodes = " + std::to_string(a.demo_episodes) +
                            ", scenario.horizon_slots = " + std::to_string(horizon_slots) + ", " +
                            section + ".replay_capacity = " + std::to_string(a.replay_capacity),
                        "training: the demonstrations (demo_episodes * horizon_slots = " +
                            std::to_string(demo_transitions) +
                            " transitions) must leave room in the replay memory");
  }
}

ConfigSection agent_config_section() {
  return {"agent",
          "DQN network and training of the paper's agents, dqn-replay and dqn (Sec. VI)",
          {UAVNAV_AGENT_ENTRIES(agent)},
          [](const Config& c) { check_agent("agent", c.agent); }};
}

ConfigSection uavnav_agent_config_section() {
  return {"agent_uavnav",
          "the uavnav agent: DQN with the components chosen on tuning seeds",
          {UAVNAV_AGENT_ENTRIES(agent_uavnav)},
          [](const Config& c) { check_agent("agent_uavnav", c.agent_uavnav); }};
}

#undef UAVNAV_AGENT_ENTRIES

}  // namespace uavnav::rl
