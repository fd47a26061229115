// `uavnav link` and `uavnav propulsion`: one link budget or one propulsion power, as JSON.
// The callbacks only check and parse arguments; the physics is in src/channel and src/energy.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "uavnav/channel/air_to_ground.hpp"
#include "uavnav/channel/backhaul.hpp"
#include "uavnav/core/config.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/energy/propulsion.hpp"

namespace uavnav::cli {
namespace {

std::string format_value(double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

[[noreturn]] void bad_option(const std::string& option, const std::string& value,
                             const std::string& allowed) {
  throw ConfigError(option + " = " + value + ": must be " + allowed);
}

// Upper bounds far beyond any physical case, so that every accepted input gives finite
// results (1e308 m/s would make the power infinite).
constexpr double kMaxDistanceM = 1e7;
constexpr double kMaxDbm = 300.0;

void require_finite(const std::string& option, double value, double max_abs) {
  if (!std::isfinite(value) || std::abs(value) > max_abs) {
    bad_option(
        option, format_value(value),
        "a finite number in [-" + format_value(max_abs) + ", " + format_value(max_abs) + "]");
  }
}

void require_nonneg(const std::string& option, double value, double max = kMaxDistanceM) {
  if (!std::isfinite(value) || value < 0.0 || value > max) {
    bad_option(option, format_value(value), "a finite number in [0, " + format_value(max) + "]");
  }
}

void require_positive(const std::string& option, double value, double max) {
  if (!std::isfinite(value) || value <= 0.0 || value > max) {
    bad_option(option, format_value(value), "a finite number in (0, " + format_value(max) + "]");
  }
}

// The results printed must be numbers: a non-finite one means the inputs were out of the
// models' domain, which is a usage error, not a crash.
void require_finite_results(const nlohmann::json& out) {
  for (auto it = out.begin(); it != out.end(); ++it) {
    if (it->is_number_float() && !std::isfinite(it->get<double>())) {
      throw ConfigError("the inputs give a non-finite " + it.key() +
                        "; they are outside the models' domain");
    }
  }
}

struct LinkArgs {
  std::string kind;
  double height_m = 0.0;
  double ground_distance_m = 0.0;
  double freq_ghz = 0.0;
  double tx_dbm = 0.0;
  double noise_dbm = 0.0;
  double bandwidth_hz = 0.0;
  double gain_tx_dbi = 0.0;
  double gain_rx_dbi = 0.0;
  double range_m = 0.0;
  int devices = 0;
  // Options whose default depends on --kind, or that belong to one kind only.
  CLI::Option* freq_opt = nullptr;
  CLI::Option* bandwidth_opt = nullptr;
  CLI::Option* tx_opt = nullptr;
  CLI::Option* noise_opt = nullptr;
  CLI::Option* devices_opt = nullptr;
  CLI::Option* gain_tx_opt = nullptr;
  CLI::Option* gain_rx_opt = nullptr;
  CLI::Option* range_opt = nullptr;
};

void reject_for_kind(const CLI::Option* opt, const std::string& kind) {
  if (opt->count() > 0) {
    const std::string other = kind == "uplink" ? "backhaul" : "uplink";
    throw ConfigError(opt->get_name() + " applies only to --kind " + other + ", not " + kind);
  }
}

// Values given on the command line override the config defaults of that kind.
void apply_common(const LinkArgs& a, double& freq_hz, double& bandwidth_hz, double& tx_dbm,
                  double& noise_dbm) {
  if (a.freq_opt->count() > 0) {
    require_positive("--freq-ghz", a.freq_ghz, 1e4);
    freq_hz = a.freq_ghz * 1e9;
  }
  if (a.bandwidth_opt->count() > 0) {
    require_positive("--bandwidth-hz", a.bandwidth_hz, 1e13);
    bandwidth_hz = a.bandwidth_hz;
  }
  if (a.tx_opt->count() > 0) {
    require_finite("--tx-dbm", a.tx_dbm, kMaxDbm);
    tx_dbm = a.tx_dbm;
  }
  if (a.noise_opt->count() > 0) {
    require_finite("--noise-dbm", a.noise_dbm, kMaxDbm);
    noise_dbm = a.noise_dbm;
  }
}

void run_link(const LinkArgs& a) {
  if (a.kind != "uplink" && a.kind != "backhaul") {
    bad_option("--kind", "'" + a.kind + "'", "one of uplink, backhaul");
  }
  require_nonneg("--height-m", a.height_m);
  require_nonneg("--ground-distance-m", a.ground_distance_m);
  if (a.height_m == 0.0 && a.ground_distance_m == 0.0) {
    throw ConfigError(
        "--height-m = 0 and --ground-distance-m = 0: the link distance must be > 0 (path loss "
        "is undefined at 0 m)");
  }
  nlohmann::json out;
  out["kind"] = a.kind;
  out["height_m"] = a.height_m;
  out["ground_distance_m"] = a.ground_distance_m;
  if (a.kind == "uplink") {
    reject_for_kind(a.gain_tx_opt, a.kind);
    reject_for_kind(a.gain_rx_opt, a.kind);
    reject_for_kind(a.range_opt, a.kind);
    UplinkConfig uplink;
    apply_common(a, uplink.carrier_freq_hz, uplink.bandwidth_hz, uplink.tx_power_dbm,
                 uplink.noise_dbm);
    int devices = ScenarioConfig{}.num_devices;
    if (a.devices_opt->count() > 0) {
      if (a.devices < 1) bad_option("--devices", std::to_string(a.devices), "an integer >= 1");
      devices = a.devices;
    }
    const channel::UplinkBudget b =
        channel::uplink_budget(a.height_m, a.ground_distance_m, uplink, devices);
    out["carrier_freq_hz"] = uplink.carrier_freq_hz;
    out["subchannel_bandwidth_hz"] = uplink.bandwidth_hz / devices;
    out["elevation_deg"] = b.elevation_deg;
    out["los_probability"] = b.los_probability;
    out["distance_m"] = b.distance_m;
    out["path_loss_db"] = b.path_loss_db;
    out["received_dbm"] = b.received_dbm;
    out["snr_db"] = b.snr_db;
    out["sinr_threshold_db"] = uplink.sinr_threshold_db;
    out["rate_bps"] = b.rate_bps;
  } else {
    reject_for_kind(a.devices_opt, a.kind);
    BackhaulConfig backhaul;
    apply_common(a, backhaul.carrier_freq_hz, backhaul.bandwidth_hz, backhaul.tx_power_dbm,
                 backhaul.noise_dbm);
    if (a.gain_tx_opt->count() > 0) {
      require_finite("--gain-tx-dbi", a.gain_tx_dbi, kMaxDbm);
      backhaul.gain_tx_dbi = a.gain_tx_dbi;
    }
    if (a.gain_rx_opt->count() > 0) {
      require_finite("--gain-rx-dbi", a.gain_rx_dbi, kMaxDbm);
      backhaul.gain_rx_dbi = a.gain_rx_dbi;
    }
    if (a.range_opt->count() > 0) {
      require_nonneg("--range-m", a.range_m);
      backhaul.range_m = a.range_m;
    }
    const channel::BackhaulBudget b =
        channel::backhaul_budget(a.height_m, a.ground_distance_m, backhaul);
    out["carrier_freq_hz"] = backhaul.carrier_freq_hz;
    out["distance_m"] = b.distance_m;
    out["received_dbm"] = b.received_dbm;
    out["snr_db"] = b.snr_db;
    out["range_m"] = backhaul.range_m;
    out["in_range"] = channel::backhaul_in_range(a.ground_distance_m, backhaul.range_m);
    out["rate_bps"] = b.rate_bps;
  }
  require_finite_results(out);
  std::cout << out.dump() << "\n";
}

struct PropulsionArgs {
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
};

void run_propulsion(const PropulsionArgs& a) {
  require_positive("--speed-mps", a.speed_mps, 1000.0);
  require_finite("--accel-mps2", a.accel_mps2, 1000.0);
  const PropulsionConfig prop;
  nlohmann::json out;
  out["speed_mps"] = a.speed_mps;
  out["accel_mps2"] = a.accel_mps2;
  out["power_w"] = energy::fixed_wing_power_w(a.speed_mps, a.accel_mps2, prop);
  require_finite_results(out);
  std::cout << out.dump() << "\n";
}

}  // namespace

void register_link_commands(CLI::App& app) {
  auto link_args = std::make_shared<LinkArgs>();
  CLI::App* link = app.add_subcommand(
      "link", "Interference-free link budget of one IoT->UAV uplink or UAV->BS backhaul (JSON)");
  link->add_option("--kind", link_args->kind, "uplink (eqs. 1-5) or backhaul (eqs. 6-7)")
      ->required();
  link->add_option("--height-m", link_args->height_m, "UAV altitude [m]")->required();
  link->add_option("--ground-distance-m", link_args->ground_distance_m,
                   "horizontal distance to the device or the BS [m]")
      ->required();
  link_args->freq_opt = link->add_option("--freq-ghz", link_args->freq_ghz,
                                         "carrier frequency [GHz] (uplink 2, backhaul 28)");
  link_args->tx_opt =
      link->add_option("--tx-dbm", link_args->tx_dbm, "transmit power [dBm] (default 20)");
  link_args->noise_opt =
      link->add_option("--noise-dbm", link_args->noise_dbm, "noise power [dBm] (default -100)");
  link_args->bandwidth_opt = link->add_option("--bandwidth-hz", link_args->bandwidth_hz,
                                              "band [Hz] (uplink 20e6 shared, backhaul 2e9)");
  link_args->devices_opt = link->add_option("--devices", link_args->devices,
                                            "uplink only: devices sharing the band (default 100)");
  link_args->gain_tx_opt = link->add_option("--gain-tx-dbi", link_args->gain_tx_dbi,
                                            "backhaul only: UAV antenna gain [dBi] (default 10)");
  link_args->gain_rx_opt = link->add_option("--gain-rx-dbi", link_args->gain_rx_dbi,
                                            "backhaul only: BS antenna gain [dBi] (default 10)");
  link_args->range_opt =
      link->add_option("--range-m", link_args->range_m,
                       "backhaul only: horizontal range to the BS [m] (default 300)");
  // The physics functions refuse inputs outside their domain with std::invalid_argument;
  // here that is a usage error (exit status 2).
  link->callback([link_args] {
    try {
      run_link(*link_args);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
  });

  auto prop_args = std::make_shared<PropulsionArgs>();
  CLI::App* propulsion = app.add_subcommand(
      "propulsion", "Fixed-wing propulsion power P(v, a) of eq. (11), Zeng & Zhang (JSON)");
  propulsion->add_option("--speed-mps", prop_args->speed_mps, "airspeed [m/s], > 0")->required();
  propulsion->add_option("--accel-mps2", prop_args->accel_mps2, "acceleration [m/s^2] (default 0)");
  propulsion->callback([prop_args] {
    try {
      run_propulsion(*prop_args);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
  });
}

}  // namespace uavnav::cli
