// Table-driven reference cases (ns-3 style) for the mmWave backhaul, eqs. (6)-(8).
// Expected values come from tests/reference/physics_reference.py (50-digit mpmath, written from
// docs/model.md (Modelling decisions), not from the C++ code); regenerate with
//   python3 tests/reference/physics_reference.py
// and paste the rows. Tolerance: relative 1e-12 (reference and code agree to about 1e-14
// here, so this leaves room for other libm versions); zeros are compared exactly.
#include "uavnav/channel/backhaul.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "support/reference.hpp"
#include "uavnav/channel/units.hpp"
#include "uavnav/core/config.hpp"

namespace uavnav::channel {
namespace {

using uavnav::testing::ExpectRel;
using uavnav::testing::InvalidArgumentMessage;
using uavnav::testing::kInf;
using uavnav::testing::kNaN;
using uavnav::testing::kRelTol;

struct FriisCase {
  double tx_power_w, gain_tx_dbi, gain_rx_dbi, distance_m, carrier_freq_hz, received_w;
};
const FriisCase kFriis[] = {
    {0.1, 10, 10, 200, 28e9, 1.8148704263850288e-10},
    {1, 0, 0, 1, 28e9, 7.2594817055401154e-7},  // (c / 4 pi f)^2 at 1 m
    {0.1, 10, 10, 360.55512754639892, 28e9, 5.5842166965693198e-11},
    {0.5, 3, -2, 1000, 2e9, 8.9563630756481268e-11},
};

TEST(Backhaul, FriisTable) {
  for (const auto& c : kFriis) {
    ExpectRel(friis_received_power_w(c.tx_power_w, c.gain_tx_dbi, c.gain_rx_dbi, c.distance_m,
                                     c.carrier_freq_hz),
              c.received_w, "d=" + std::to_string(c.distance_m));
  }
}

TEST(Backhaul, FriisFallsWithTheSquareOfDistance) {
  // The square in eq. (6): doubling the distance costs 6.02 dB, not 3.01 dB.
  const double near_w = friis_received_power_w(0.1, 10, 10, 150.0, 28e9);
  const double far_w = friis_received_power_w(0.1, 10, 10, 300.0, 28e9);
  EXPECT_NEAR(near_w / far_w, 4.0, 4.0 * kRelTol);
}

struct CapacityCase {
  double received_w, noise_w, bandwidth_hz, horizontal_distance_m, range_m, capacity_bps;
};
const CapacityCase kCapacity[] = {
    {1.5e-10, 1e-13, 2e9, 100, 300, 2.1103416523241377e+10},
    {1.5e-10, 1e-13, 2e9, 300, 300, 2.1103416523241377e+10},  // at the range: still in
    {1.5e-10, 1e-13, 2e9, 300.000001, 300, 0.0},              // just beyond: nothing
    {1e-13, 1e-13, 1e6, 0, 300, 1.0000000000000000e+6},       // SNR 1: one bit per Hz
    {0, 1e-13, 2e9, 0, 300, 0.0},
};

TEST(Backhaul, CapacityTable) {
  for (const auto& c : kCapacity) {
    ExpectRel(backhaul_capacity_bps(c.received_w, c.noise_w, c.bandwidth_hz,
                                    c.horizontal_distance_m, c.range_m),
              c.capacity_bps, "dh=" + std::to_string(c.horizontal_distance_m));
  }
}

TEST(Backhaul, InRangeIsInclusive) {
  EXPECT_TRUE(backhaul_in_range(0.0, 300.0));
  EXPECT_TRUE(backhaul_in_range(300.0, 300.0));
  EXPECT_FALSE(backhaul_in_range(std::nextafter(300.0, 400.0), 300.0));
}

struct EnergyCase {
  double tx_power_w, bits, capacity_bps, slot_s, energy_j;
};
const EnergyCase kBackhaulEnergy[] = {
    {0.1, 1e9, 2e10, 6, 0.0050000000000000000},   // 0.05 s of transmission
    {0.1, 1e12, 2e10, 6, 0.60000000000000000},    // needs 50 s: capped at the slot
    {0.1, 1.2e11, 2e10, 6, 0.60000000000000000},  // exactly one slot
    {0.1, 0, 2e10, 6, 0.0},                       // nothing to send
    {0.1, 1e9, 0, 6, 0.0},                        // out of range
    {2, 3e6, 1e6, 6, 6.0000000000000000},
};

TEST(Backhaul, EnergyTable) {
  for (const auto& c : kBackhaulEnergy) {
    ExpectRel(backhaul_energy_j(c.tx_power_w, c.bits, c.capacity_bps, c.slot_s), c.energy_j,
              "bits=" + std::to_string(c.bits) + " cap=" + std::to_string(c.capacity_bps));
  }
}

struct BudgetCase {
  double height_m, ground_distance_m, distance_m, received_dbm, snr_db, rate_bps;
};
const BudgetCase kBackhaulBudget[] = {
    {200, 100, 223.60679774997897, -68.380643892087946, 31.619356107912054, 2.1009432120476787e+10},
    {140, 300, 331.05890714493697, -71.789049390211262, 28.210950609788738,
     1.8747302814415448e+10},  // at the horizontal range
    {250, 301, 391.28122878563955, -73.240724122337643, 26.759275877662357, 0.0},  // beyond it
    {200, 0, 200.00000000000000, -67.411543762007382, 32.588456237992618, 2.1652891091452883e+10},
    {140, 2000, 2004.8940121612414, -87.432772224258999, 12.567227775741001, 0.0},
};

TEST(Backhaul, BudgetTable) {
  const BackhaulConfig backhaul;
  for (const auto& c : kBackhaulBudget) {
    const std::string what =
        "h=" + std::to_string(c.height_m) + " d=" + std::to_string(c.ground_distance_m);
    const BackhaulBudget b = backhaul_budget(c.height_m, c.ground_distance_m, backhaul);
    ExpectRel(b.distance_m, c.distance_m, what + " distance");
    ExpectRel(b.received_dbm, c.received_dbm, what + " received");
    ExpectRel(b.snr_db, c.snr_db, what + " snr");
    ExpectRel(b.rate_bps, c.rate_bps, what + " rate");
  }
}

TEST(Backhaul, InvalidInputsThrowNamingTheParameter) {
  const BackhaulConfig backhaul;
  EXPECT_NE(InvalidArgumentMessage([] {
              friis_received_power_w(0.1, 10, 10, 0.0, 28e9);
            }).find("distance_m"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] {
              friis_received_power_w(0.1, kNaN, 10, 10.0, 28e9);
            }).find("gain_tx_dbi"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] {
              backhaul_capacity_bps(1e-10, 1e-13, 2e9, -1.0, 300);
            }).find("horizontal_distance_m"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] {
              backhaul_capacity_bps(1e-10, 0.0, 2e9, 1.0, 300);
            }).find("noise_w"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { backhaul_energy_j(0.1, -1.0, 1e9, 6.0); }).find("bits"),
            std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([] { backhaul_energy_j(0.1, 1.0, kNaN, 6.0); }).find("capacity_bps"),
      std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { backhaul_budget(-1.0, 0.0, backhaul); }).find("height_m"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] {
              backhaul_budget(100.0, kNaN, backhaul);
            }).find("ground_distance_m"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { backhaul_budget(0.0, 0.0, backhaul); }).find("distance_m"),
            std::string::npos);
}

}  // namespace
}  // namespace uavnav::channel
