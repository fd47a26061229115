// The [uplink] and [backhaul] sections: the channel models' parameters (eqs. 1-8). Assembled
// with the other layers' sections in experiments/config_io.cpp.
#include "uavnav/channel/config_rules.hpp"

namespace uavnav::channel {

ConfigSection uplink_config_section() {
  return {"uplink",
          "IoT -> UAV air-to-ground channel (eqs. 1-5)",
          {
              {UAVNAV_CONFIG_KEY(uplink, carrier_freq_hz), ConfigRange::open_closed(0, 1e12),
               "f_c, uplink carrier, Hz (Table I: 2 GHz)"},
              {UAVNAV_CONFIG_KEY(uplink, bandwidth_hz), ConfigRange::open_closed(0, 1e12),
               "beta_u, uplink band shared by the devices, Hz (Table I: 20 MHz)"},
              {UAVNAV_CONFIG_KEY(uplink, tx_power_dbm), ConfigRange::closed(-100, 60),
               "IoT transmit power, dBm"},
              {UAVNAV_CONFIG_KEY(uplink, noise_dbm), ConfigRange::closed(-250, 60),
               "sigma^2, noise power, dBm (Table I)"},
              {UAVNAV_CONFIG_KEY(uplink, sinr_threshold_db), ConfigRange::closed(-100, 100),
               "gamma_th, minimum SINR for a non-zero rate, dB (Table I: 5)"},
              {UAVNAV_CONFIG_KEY(uplink, los_a), ConfigRange::open_closed(0, 1000),
               "alpha, LoS probability parameter a, dimensionless (urban: 9.61)"},
              {UAVNAV_CONFIG_KEY(uplink, los_b), ConfigRange::open_closed(0, 100),
               "alpha-hat, LoS probability parameter b, 1/degree (urban: 0.16)"},
              {UAVNAV_CONFIG_KEY(uplink, eta_los_db), ConfigRange::closed(0, 200),
               "epsilon, LoS excess path loss, dB"},
              {UAVNAV_CONFIG_KEY(uplink, eta_nlos_db), ConfigRange::closed(0, 200),
               "epsilon-bar, NLoS excess path loss, dB"},
              {UAVNAV_CONFIG_KEY(uplink, coverage_radius_m), ConfigRange::open_closed(0, 1e5),
               "horizontal radius within which a UAV serves devices, m (Table I: 300)"},
          }};
}

ConfigSection backhaul_config_section() {
  return {"backhaul",
          "UAV -> ground BS mmWave link (eqs. 6-8)",
          {
              {UAVNAV_CONFIG_KEY(backhaul, carrier_freq_hz), ConfigRange::open_closed(0, 1e12),
               "f_c^mmWave, backhaul carrier, Hz (Table I: 28 GHz)"},
              {UAVNAV_CONFIG_KEY(backhaul, bandwidth_hz), ConfigRange::open_closed(0, 1e12),
               "beta^mmWave, backhaul bandwidth, Hz (Table I: 20 x 100 MHz)"},
              {UAVNAV_CONFIG_KEY(backhaul, tx_power_dbm), ConfigRange::closed(-100, 60),
               "P_{b,u}^tx, UAV transmit power, dBm (Table I: 20)"},
              {UAVNAV_CONFIG_KEY(backhaul, gain_tx_dbi), ConfigRange::closed(-50, 100),
               "UAV antenna gain, dBi"},
              {UAVNAV_CONFIG_KEY(backhaul, gain_rx_dbi), ConfigRange::closed(-50, 100),
               "ground BS antenna gain, dBi"},
              {UAVNAV_CONFIG_KEY(backhaul, noise_dbm), ConfigRange::closed(-250, 60),
               "sigma^2, noise power, dBm"},
              {UAVNAV_CONFIG_KEY(backhaul, range_m), ConfigRange::closed(0, 1e5),
               "alpha-bar, horizontal distance to the BS within which the link works, m"},
          }};
}

}  // namespace uavnav::channel
