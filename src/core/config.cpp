#include "uavnav/core/config.hpp"

namespace uavnav {

// Chosen on tuning seeds 1-3 at |P| = 14 (docs/agents.md, "The uavnav agent"); the keys not
// set here keep the paper agents' defaults (gamma 0.7, batch 32 among them).
AgentConfig uavnav_agent_defaults() {
  AgentConfig a;
  a.hidden_units = 64;  // 128 with demo_candidates 0: configs/uavnav-long.toml
  a.learning_rate = 1e-4;
  a.replay_capacity = 50000;
  a.target_sync_steps = 500;
  a.epsilon_decay_episodes = 2000;
  a.epsilon_decay_max_fraction = 0.5;
  a.train_episodes = 4000;
  a.learn_start_steps = 1000;
  a.features = "lookahead";
  a.target = "double";
  a.head = "dueling";
  a.n_step = 3;
  a.update_period = 2;
  a.replay = "prioritized";
  a.demo_episodes = 100;  // the planner's, of the 4000 (docs/agents.md, "Demonstrations")
  a.demo_candidates = 4;  // a cheaper teacher than planner.candidates = 16 (the 60 s budget)
  a.gamma = 0.95;
  a.aoi_miss_ee_weight = 0.5;  // the EE credit where only (18) breaks (docs/agents.md)
  return a;
}

}  // namespace uavnav
