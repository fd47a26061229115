#include "uavnav/core/config.hpp"

namespace uavnav {

// Chosen on tuning seeds 1-6 at |P| = 14 (docs/agents.md, "The uavnav agent"); the keys not
// set here keep the paper agents' defaults.
AgentConfig uavnav_agent_defaults() {
  AgentConfig a;
  a.hidden_units = 128;
  a.gamma = 0.9;
  a.learning_rate = 3e-4;
  a.replay_capacity = 50000;
  a.target_sync_steps = 500;
  a.epsilon_decay_episodes = 2000;
  a.epsilon_decay_max_fraction = 0.5;
  a.train_episodes = 4000;
  a.learn_start_steps = 1000;
  a.target = "double";
  a.head = "dueling";
  a.n_step = 3;
  a.replay = "prioritized";
  return a;
}

}  // namespace uavnav
