#include "uavnav/experiments/experiment.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/format.hpp"
#include "uavnav/core/hash.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/core/version.hpp"
#include "uavnav/env/baselines.hpp"
#include "uavnav/env/metrics.hpp"
#include "uavnav/experiments/config_io.hpp"

namespace uavnav::experiments {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw ConfigError("experiment file '" + path + "': " + what);
}

std::string get_string(const toml::table& t, const std::string& key, const std::string& path,
                       const std::string& fallback, bool required) {
  const auto node = t[key];
  if (!node) {
    if (required) fail(path, "missing key '" + key + "'");
    return fallback;
  }
  if (!node.is_string()) fail(path, "key '" + key + "' must be a string");
  return std::string(*node.value<std::string>());
}

double as_number(const toml::node& node, const std::string& path, const std::string& key) {
  if (node.is_integer()) return static_cast<double>(*node.value<std::int64_t>());
  if (node.is_floating_point()) {
    const double v = *node.value<double>();
    if (!std::isfinite(v)) fail(path, "key '" + key + "' must be finite");
    return v;
  }
  fail(path, "key '" + key + "' must be a number");
}

std::vector<double> get_numbers(const toml::table& t, const std::string& key,
                                const std::string& path) {
  const auto* arr = t[key].as_array();
  if (arr == nullptr) fail(path, "key '" + key + "' must be an array of numbers");
  std::vector<double> out;
  for (const auto& el : *arr) out.push_back(as_number(el, path, key));
  return out;
}

std::vector<std::string> get_strings(const toml::table& t, const std::string& key,
                                     const std::string& path, bool required) {
  const auto node = t[key];
  if (!node) {
    if (required) fail(path, "missing key '" + key + "'");
    return {};
  }
  const auto* arr = node.as_array();
  if (arr == nullptr) fail(path, "key '" + key + "' must be an array of strings");
  std::vector<std::string> out;
  for (const auto& el : *arr) {
    if (!el.is_string()) fail(path, "key '" + key + "' must be an array of strings");
    out.emplace_back(*el.value<std::string>());
  }
  return out;
}

int get_positive_int(const toml::table& t, const std::string& key, const std::string& path,
                     int fallback) {
  const auto node = t[key];
  if (!node) return fallback;
  if (!node.is_integer()) fail(path, "key '" + key + "' must be an integer");
  const auto v = *node.value<std::int64_t>();
  if (v < 1 || v > 1000000) {
    fail(path, "key '" + key + "' = " + std::to_string(v) + " must be in 1..1000000");
  }
  return static_cast<int>(v);
}

Budget read_budget(const toml::table& t, const std::string& path, const Budget& fallback) {
  Budget b;
  b.seeds = get_positive_int(t, "seeds", path, fallback.seeds);
  b.train_episodes = get_positive_int(t, "train_episodes", path, fallback.train_episodes);
  b.test_episodes = get_positive_int(t, "test_episodes", path, fallback.test_episodes);
  return b;
}

std::string value_to_override_text(const toml::node& node, const std::string& path,
                                   const std::string& key) {
  if (node.is_string()) {
    std::string quoted = "\"";  // built in steps: GCC 12 warns (-Wrestrict) on "x" + s + "x"
    quoted += *node.value<std::string>();
    quoted += '"';
    return quoted;
  }
  if (node.is_boolean()) return *node.value<bool>() ? "true" : "false";
  return format_axis_value(as_number(node, path, key));
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::vector<std::string> known_algorithms() {
  std::vector<std::string> names = {"dqn-replay", "dqn", "uavnav"};
  for (const auto& b : env::baseline_policy_names()) names.push_back(b);
  names.push_back("planner");
  names.push_back("oracle");
  return names;
}

// One [[claim]] entry, checked against the experiment's metrics, algorithms and values.
Claim read_claim(const toml::table& t, const ExperimentSpec& spec, const std::string& path) {
  Claim c;
  c.kind = get_string(t, "kind", path, "", true);
  c.metric = get_string(t, "metric", path, "", true);
  c.algorithm = get_string(t, "algorithm", path, "", true);
  c.text = get_string(t, "text", path, "", false);
  if (c.kind != "best_at" && c.kind != "increasing") {
    fail(path, "claim kind = '" + c.kind + "' must be 'best_at' or 'increasing'");
  }
  if (std::find(spec.metrics.begin(), spec.metrics.end(), c.metric) == spec.metrics.end()) {
    fail(path, "claim metric = '" + c.metric + "' is not in metrics (" + join(spec.metrics) + ")");
  }
  if (std::find(spec.algorithms.begin(), spec.algorithms.end(), c.algorithm) ==
      spec.algorithms.end()) {
    fail(path, "claim algorithm = '" + c.algorithm + "' is not in algorithms (" +
                   join(spec.algorithms) + ")");
  }
  if (c.kind == "best_at") {
    const auto node = t["axis_value"];
    if (!node) fail(path, "a best_at claim needs 'axis_value'");
    c.axis_value = as_number(*node.node(), path, "axis_value");
    if (std::find(spec.values.begin(), spec.values.end(), c.axis_value) == spec.values.end()) {
      fail(path, "claim axis_value = " + format_axis_value(c.axis_value) + " is not in values");
    }
  }
  return c;
}

}  // namespace

int search_candidates_of(const std::string& algorithm) {
  static const std::string prefix = "uavnav+search";
  if (algorithm.rfind(prefix, 0) != 0) return 0;
  const char* first = algorithm.data() + prefix.size();
  const char* last = algorithm.data() + algorithm.size();
  int k = 0;
  const auto [end, error] = std::from_chars(first, last, k);
  const bool canonical = first != last && *first != '0' && error == std::errc() && end == last;
  return canonical && k >= 1 && k <= kMaxJointActions ? k : 0;
}

std::string trained_algorithm(const std::string& algorithm) {
  return search_candidates_of(algorithm) > 0 ? "uavnav" : algorithm;
}

bool is_learning_algorithm(const std::string& algorithm) {
  return algorithm == "dqn-replay" || algorithm == "dqn" || algorithm == "uavnav" ||
         search_candidates_of(algorithm) > 0;
}

bool is_reference_algorithm(const std::string& algorithm) {
  return algorithm == "planner" || algorithm == "oracle";
}

std::string format_axis_value(double value) { return shortest_double(value); }

namespace {

// Names taken from the file become file names under the output directory: one path
// component of letters, digits, '.', '_' and '-', not "." or "..".
void check_file_name(const std::string& path, const std::string& key, const std::string& name) {
  const bool ok =
      !name.empty() && name.size() <= 100 && name != "." && name != ".." &&
      std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '_' || c == '-';
      });
  if (!ok) {
    fail(path, key + " = \"" + name.substr(0, 100) +
                   "\" must be a plain file name (letters, digits, '.', '_', '-'; no '/' or '..')");
  }
}

// Every key of a table must be one of `allowed`.
void check_keys(const toml::table& t, const std::string& path, const std::string& where,
                const std::vector<std::string>& allowed) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      fail(path, "unknown key '" + key + "' in " + where + "; allowed: " + join(allowed));
    }
  }
}

}  // namespace

ExperimentSpec load_experiment(const std::string& path) {
  toml::table root;
  std::string text;
  try {
    text = read_file(path, std::size_t{1} << 20);
  } catch (const InputError& e) {
    fail(path, e.what());
  }
  check_toml_nesting(text, path);
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    fail(path, std::string(e.description()) + " at line " + std::to_string(e.source().begin.line));
  }
  check_keys(root, path, "the file",
             {"experiment", "overrides", "paper", "paper_gaps", "quick", "claim"});
  const auto* exp = root["experiment"].as_table();
  if (exp == nullptr) fail(path, "missing table [experiment]");
  check_keys(*exp, path, "[experiment]",
             {"name", "kind", "title", "axis", "axis_label", "values", "algorithms", "seeds",
              "train_episodes", "test_episodes", "metrics", "figures", "metric_labels",
              "normalise_by_last"});
  ExperimentSpec spec;
  spec.source_path = path;
  spec.name = get_string(*exp, "name", path, "", true);
  check_file_name(path, "name", spec.name);
  spec.kind = get_string(*exp, "kind", path, "figure", false);
  if (spec.kind != "table" && spec.kind != "figure") {
    fail(path, "kind = '" + spec.kind + "' must be 'table' or 'figure'");
  }
  spec.title = get_string(*exp, "title", path, spec.name, false);
  spec.axis = get_string(*exp, "axis", path, "", true);
  spec.axis_label = get_string(*exp, "axis_label", path, spec.axis, false);
  spec.values = get_numbers(*exp, "values", path);
  if (spec.values.empty()) fail(path, "values must not be empty");
  spec.algorithms = get_strings(*exp, "algorithms", path, true);
  if (spec.algorithms.empty()) fail(path, "algorithms must not be empty");
  const std::vector<std::string> known = known_algorithms();
  for (std::size_t i = 0; i < spec.algorithms.size(); ++i) {
    const std::string& a = spec.algorithms[i];
    if (std::find(spec.algorithms.begin(), spec.algorithms.begin() + i, a) !=
        spec.algorithms.begin() + i) {
      fail(path, "algorithm '" + a + "' is listed twice in algorithms (each once)");
    }
    if (std::find(known.begin(), known.end(), a) == known.end() && search_candidates_of(a) == 0) {
      fail(path, "algorithm '" + a + "' is not one of " + join(known) +
                     ", uavnav+searchK (K = 1.." + std::to_string(kMaxJointActions) + ")");
    }
  }
  spec.metrics = get_strings(*exp, "metrics", path, true);
  if (spec.metrics.empty()) fail(path, "metrics must not be empty");
  std::vector<std::string> metric_names;
  for (const auto& info : env::metric_infos()) metric_names.emplace_back(info.name);
  for (const auto& m : spec.metrics) {
    if (std::find(metric_names.begin(), metric_names.end(), m) == metric_names.end()) {
      fail(path, "metric '" + m + "' is not one of " + join(metric_names));
    }
  }
  spec.figures = get_strings(*exp, "figures", path, false);
  for (const auto& f : spec.figures) check_file_name(path, "figures", f);
  spec.metric_labels = get_strings(*exp, "metric_labels", path, false);
  if (spec.kind == "figure" && spec.figures.size() != spec.metrics.size()) {
    fail(path, "a figure experiment needs one name in 'figures' per metric");
  }
  if (!spec.metric_labels.empty() && spec.metric_labels.size() != spec.metrics.size()) {
    fail(path, "'metric_labels' needs one label per metric");
  }
  spec.normalise_by_last = (*exp)["normalise_by_last"].value_or(false);
  spec.budget = read_budget(*exp, path, Budget{});
  if (root.contains("quick") && root["quick"].as_table() == nullptr) {
    fail(path, "'quick' must be a table ([quick])");
  }
  if (const auto* q = root["quick"].as_table()) {
    check_keys(*q, path, "[quick]", {"seeds", "train_episodes", "test_episodes"});
    spec.quick = read_budget(*q, path, Budget{2, 40, 10});
    spec.has_quick = true;
  } else {
    spec.quick = Budget{2, 40, 10};
  }
  for (const char* table : {"overrides", "paper", "paper_gaps"}) {
    if (root.contains(table) && root[table].as_table() == nullptr) {
      fail(path, std::string("'") + table + "' must be a table ([" + table + "])");
    }
  }
  if (const auto* ov = root["overrides"].as_table()) {
    for (const auto& [k, v] : *ov) {
      const std::string key(k.str());
      spec.overrides.push_back(key + "=" + value_to_override_text(v, path, key));
    }
  }
  if (const auto* paper = root["paper"].as_table()) {
    for (const auto& [metric, algos] : *paper) {
      const auto* t = algos.as_table();
      if (t == nullptr) fail(path, "[paper." + std::string(metric.str()) + "] must be a table");
      for (const auto& [algo, values] : *t) {
        const std::string key = std::string(metric.str()) + "." + std::string(algo.str());
        toml::table wrapper;
        wrapper.insert("v", values);
        auto numbers = get_numbers(wrapper, "v", path);
        if (numbers.size() != spec.values.size()) {
          fail(path, "paper." + key + " needs one value per axis value");
        }
        spec.paper_values[std::string(metric.str())][std::string(algo.str())] = numbers;
      }
    }
  }
  const auto has = [](const std::vector<std::string>& list, const std::string& item) {
    return std::find(list.begin(), list.end(), item) != list.end();
  };
  for (const auto& [metric, by_algorithm] : spec.paper_values) {
    if (!has(spec.metrics, metric)) fail(path, "[paper." + metric + "]: not in metrics");
    for (const auto& [algorithm, values] : by_algorithm) {
      if (!has(spec.algorithms, algorithm)) {
        fail(path, "paper." + metric + "." + algorithm + ": not in algorithms");
      }
    }
  }
  if (const auto* gaps = root["paper_gaps"].as_table()) {
    if (!has(spec.algorithms, "dqn-replay")) {
      fail(path, "[paper_gaps] are gaps of dqn-replay, which is not in algorithms");
    }
    for (const auto& [metric, entries] : *gaps) {
      const std::string m(metric.str());
      const auto* t = entries.as_table();
      if (t == nullptr) fail(path, "[paper_gaps." + m + "] must be a table");
      if (!has(spec.metrics, m)) fail(path, "[paper_gaps." + m + "]: not in metrics");
      for (const auto& [k, v] : *t) {
        const std::string where(k.str());
        const auto at = where.find('@');
        const std::string algorithm = where.substr(0, at);
        double axis_value = std::nan("");
        if (at != std::string::npos) {
          const std::string text = where.substr(at + 1);
          const auto r = std::from_chars(text.data(), text.data() + text.size(), axis_value);
          if (r.ec != std::errc() || r.ptr != text.data() + text.size()) axis_value = std::nan("");
        }
        if (at == std::string::npos || !has(spec.algorithms, algorithm) ||
            std::find(spec.values.begin(), spec.values.end(), axis_value) == spec.values.end()) {
          fail(path, "paper_gaps." + m + ".\"" + where +
                         "\": must be \"ALGORITHM@VALUE\" with an algorithm of algorithms and a "
                         "value of values");
        }
        spec.paper_gaps[m][where] = as_number(v, path, where);
      }
    }
  }
  if (const auto node = root["claim"]) {
    const auto* arr = node.as_array();
    if (arr == nullptr) fail(path, "'claim' must be an array of tables ([[claim]])");
    for (const auto& el : *arr) {
      const auto* t = el.as_table();
      if (t == nullptr) fail(path, "'claim' must be an array of tables ([[claim]])");
      check_keys(*t, path, "[[claim]]", {"kind", "metric", "algorithm", "axis_value", "text"});
      spec.claims.push_back(read_claim(*t, spec, path));
    }
  }
  // Fail early on a bad axis or override: build every point's config once.
  for (double v : spec.values) {
    try {
      (void)point_config(spec, v, {});
    } catch (const ConfigError& e) {
      fail(path, std::string("at ") + spec.axis + " = " + format_axis_value(v) + ": " + e.what());
    }
  }
  return spec;
}

std::vector<ExperimentSpec> load_experiments(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw ConfigError("experiments directory '" + dir + "' not found");
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".toml") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<ExperimentSpec> out;
  for (const auto& p : paths) out.push_back(load_experiment(p));
  return out;
}

Config point_config(const ExperimentSpec& spec, double axis_value,
                    const std::vector<std::string>& extra_overrides, const Config& base) {
  Config config = base;
  for (const std::string& o : spec.overrides) apply_override(config, o);
  for (const std::string& o : extra_overrides) apply_override(config, o);
  apply_override(config, spec.axis + "=" + format_axis_value(axis_value));
  validate_config(config);
  return config;
}

std::vector<JobSpec> experiment_jobs(const ExperimentSpec& spec, bool quick,
                                     std::uint64_t base_seed, int seeds_override,
                                     const std::vector<std::string>& extra_overrides,
                                     const Config& base) {
  const Budget& budget = quick ? spec.quick : spec.budget;
  const int seeds = seeds_override > 0 ? seeds_override : budget.seeds;
  std::vector<JobSpec> jobs;
  for (double value : spec.values) {
    Config config = point_config(spec, value, extra_overrides, base);
    AgentConfig& uavnav = config.agent_uavnav;
    if (quick && uavnav.demo_episodes > 0 && uavnav.train_episodes > 0) {
      // --quick trains the uavnav agent on the quick budget; its demonstrations keep their
      // share of its own budget (100 of 4000: one episode of a quick run), not all of it.
      const std::int64_t share = static_cast<std::int64_t>(uavnav.demo_episodes) *
                                 budget.train_episodes / uavnav.train_episodes;
      uavnav.demo_episodes = static_cast<int>(std::max<std::int64_t>(1, share));
    }
    // A job's key covers the sections its algorithm reads, as JSON (values only, so a new
    // key or a description elsewhere leaves it alone): the scenario's physics and
    // [baseline] for all; then [agent] for the paper's agents, [agent_uavnav] for the uavnav
    // agent, [planner] and [oracle] for the references, and [planner] for an agent it
    // teaches (demo_episodes).
    const nlohmann::json full = config_to_json(config);
    const auto sections_text = [&](std::initializer_list<const char*> own, bool taught) {
      nlohmann::json j = nlohmann::json::object();
      for (const char* s :
           {"scenario", "uplink", "backhaul", "propulsion", "data", "mdp", "baseline"}) {
        j[s] = full.at(s);
      }
      for (const char* s : own) j[s] = full.at(s);
      if (taught) j["planner"] = full.at("planner");
      return j.dump();
    };
    const std::string baseline_config_text = sections_text({}, false);
    const std::string agent_config_text = sections_text({"agent"}, taught_by_planner(config.agent));
    const std::string uavnav_config_text =
        sections_text({"agent_uavnav"}, taught_by_planner(config.agent_uavnav));
    const std::string planner_config_text = sections_text({"planner", "oracle"}, false);
    // greedy-credit decides on the uavnav agent's training reward (its EE credit weight).
    const std::string credit_config_text = sections_text({"agent_uavnav"}, false);
    // uavnav+searchK: the uavnav agent's sections, and [planner] for the search at test time.
    const std::string search_config_text = sections_text({"agent_uavnav", "planner"}, false);
    for (const auto& algorithm : spec.algorithms) {
      for (int s = 0; s < seeds; ++s) {
        JobSpec job;
        job.algorithm = algorithm;
        job.config = config;
        job.seed_index = s;
        job.seed = base_seed + static_cast<std::uint64_t>(s);
        // The paper's agents train for the experiment's budget; the uavnav agent for its own
        // (agent_uavnav.train_episodes), except under --quick, a smoke test of the pipeline.
        const bool uavnav_agent = trained_algorithm(algorithm) == "uavnav";
        job.train_episodes = !is_learning_algorithm(algorithm) ? 0
                             : uavnav_agent && !quick          ? config.agent_uavnav.train_episodes
                                                               : budget.train_episodes;
        job.test_episodes = budget.test_episodes;
        // Maps: test episode 0 of seed 0 at the paper's largest scenario.
        job.record_trajectory = s == 0 && config.scenario.num_points == 14;
        const std::string identity = (algorithm == "uavnav"               ? uavnav_config_text
                                      : uavnav_agent                      ? search_config_text
                                      : algorithm == "greedy-credit"      ? credit_config_text
                                      : is_learning_algorithm(algorithm)  ? agent_config_text
                                      : is_reference_algorithm(algorithm) ? planner_config_text
                                                                          : baseline_config_text) +
                                     "\nversion=" UAVNAV_VERSION "\nalgorithm=" + algorithm +
                                     "\nseed=" + std::to_string(job.seed) +
                                     "\ntrain=" + std::to_string(job.train_episodes) +
                                     "\ntest=" + std::to_string(job.test_episodes) +
                                     "\ntrajectory=" + (job.record_trajectory ? "1" : "0");
        job.key = algorithm + "-" + hex16(fnv1a64(identity));
        job.description = spec.name + " " + spec.axis + "=" + format_axis_value(value) + " " +
                          algorithm + " seed#" + std::to_string(s);
        jobs.push_back(std::move(job));
      }
    }
  }
  return jobs;
}

std::vector<JobSpec> expand_jobs(const std::vector<ExperimentSpec>& experiments, bool quick,
                                 std::uint64_t base_seed, int seeds_override,
                                 const std::vector<std::string>& extra_overrides,
                                 const Config& base) {
  std::vector<std::vector<JobSpec>> per_experiment;
  for (const auto& spec : experiments)
    per_experiment.push_back(
        experiment_jobs(spec, quick, base_seed, seeds_override, extra_overrides, base));
  return unique_jobs(per_experiment);
}

std::vector<JobSpec> unique_jobs(const std::vector<std::vector<JobSpec>>& per_experiment) {
  std::vector<JobSpec> jobs;
  std::set<std::string> seen;
  for (const auto& experiment : per_experiment) {
    for (const auto& job : experiment) {
      if (seen.insert(job.key).second) jobs.push_back(job);
    }
  }
  return jobs;
}

}  // namespace uavnav::experiments
