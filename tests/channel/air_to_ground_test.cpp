// Table-driven reference cases (ns-3 style) for the IoT -> UAV-BS uplink, eqs. (1)-(5).
// Expected values come from tests/reference/physics_reference.py (50-digit mpmath, written from
// docs/model.md (Modelling decisions), not from the C++ code); regenerate with
//   python3 tests/reference/physics_reference.py
// and paste the rows. Tolerance: relative 1e-12 (reference and code agree to about 1e-14
// here, so this leaves room for other libm versions); zeros are compared exactly.
#include "uavnav/channel/air_to_ground.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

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

struct ElevationCase {
  double height_m, ground_distance_m, elevation_deg;
};
const ElevationCase kElevation[] = {
    {100, 100, 45.000000000000000},
    {200, 0, 90.000000000000000},  // directly above
    {0, 100, 0.0},                 // on the ground
    {140, 300, 25.016893478100022},
    {250, 50, 78.690067525979787},
    {1, 10000, 0.0057295779322096390},
    {0, 0, 90.000000000000000},  // d = 0 is 90 deg by definition
};

TEST(AirToGround, ElevationAngleTable) {
  for (const auto& c : kElevation) {
    ExpectRel(elevation_angle_deg(c.height_m, c.ground_distance_m), c.elevation_deg,
              "h=" + std::to_string(c.height_m) + " d=" + std::to_string(c.ground_distance_m));
  }
}

struct LosCase {
  double elevation_deg, a, b, p_los;
};
const LosCase kLosProbability[] = {
    {0, 9.61, 0.16, 0.021872621233283408},
    {9.61, 9.61, 0.16, 0.094250706880301602},  // theta = a: 1 / (1 + a)
    {30, 9.61, 0.16, 0.73097909614549645},
    {45, 9.61, 0.16, 0.96769189994724234},
    {60, 9.61, 0.16, 0.99698036700045011},
    {90, 9.61, 0.16, 0.99997507453790302},
    {45, 4.88, 0.43, 0.99999984291125511},    // suburban
    {10, 12.08, 0.11, 0.061783105921775036},  // dense urban
};

TEST(AirToGround, LosProbabilityTable) {
  for (const auto& c : kLosProbability) {
    ExpectRel(los_probability(c.elevation_deg, c.a, c.b), c.p_los,
              "theta=" + std::to_string(c.elevation_deg));
  }
}

TEST(AirToGround, LosProbabilityIsMonotoneAndBounded) {
  double previous = 0.0;
  for (double theta_deg = 0.0; theta_deg <= 90.0; theta_deg += 0.5) {
    const double p = los_probability(theta_deg, 9.61, 0.16);
    EXPECT_GT(p, previous) << theta_deg;
    EXPECT_LT(p, 1.0) << theta_deg;
    previous = p;
  }
}

struct FsplCase {
  double distance_m, carrier_freq_hz, fspl_db;
};
const FsplCase kFspl[] = {
    {1, 2e9, 38.468383135162998},    {100, 2e9, 78.468383135162998},
    {1000, 2e9, 98.468383135162998}, {223.60679774997897, 2e9, 85.458083178523186},
    {200, 28e9, 107.41154376200738}, {5000, 28e9, 135.37034393544813},
};

TEST(AirToGround, FreeSpacePathLossTable) {
  for (const auto& c : kFspl) {
    ExpectRel(free_space_path_loss_db(c.distance_m, c.carrier_freq_hz), c.fspl_db,
              "d=" + std::to_string(c.distance_m));
  }
}

struct MeanPathLossCase {
  double height_m, ground_distance_m, path_loss_db;
};
const MeanPathLossCase kMeanPathLoss[] = {
    {200, 100, 86.491240383208949}, {140, 300, 98.408833452549270},
    {250, 0, 87.427656892383593},   {100, 1000, 117.50812150555208},
    {150, 50, 83.456823720809544},  {140, 5000, 131.91744387571209},
};

TEST(AirToGround, MeanPathLossTable) {
  const UplinkConfig uplink;
  for (const auto& c : kMeanPathLoss) {
    ExpectRel(mean_path_loss_db(c.height_m, c.ground_distance_m, uplink), c.path_loss_db,
              "h=" + std::to_string(c.height_m) + " d=" + std::to_string(c.ground_distance_m));
  }
}

TEST(AirToGround, MeanPathLossLiesBetweenLosAndNlos) {
  const UplinkConfig uplink;
  const double fspl_db = free_space_path_loss_db(std::hypot(140.0, 300.0), uplink.carrier_freq_hz);
  const double pl_db = mean_path_loss_db(140.0, 300.0, uplink);
  EXPECT_GT(pl_db, fspl_db + uplink.eta_los_db);
  EXPECT_LT(pl_db, fspl_db + uplink.eta_nlos_db);
}

struct ReceivedPowerCase {
  double tx_power_w, path_loss_db, received_w;
};
const ReceivedPowerCase kReceivedPower[] = {
    {0.1, 100, 1.0000000000000000e-11},   {1, 0, 1.0000000000000000},
    {0.1, 87.25, 1.8836490894898005e-10}, {2, -3, 3.9905246299377592},
    {0.1, 140, 1.0000000000000000e-15},
};

TEST(AirToGround, ReceivedPowerTable) {
  for (const auto& c : kReceivedPower) {
    ExpectRel(received_power_w(c.tx_power_w, c.path_loss_db), c.received_w,
              "pl=" + std::to_string(c.path_loss_db));
  }
}

struct SinrCase {
  double signal_w, interference_w, noise_w, sinr;
};
const SinrCase kSinr[] = {
    {1e-10, 0, 1e-13, 1000.0000000000000},
    {1e-10, 1e-11, 1e-13, 9.9009900990099010},
    {0, 1e-12, 1e-13, 0.0},
    {3e-12, 2e-12, 0, 1.5000000000000000},  // interference only
};

TEST(AirToGround, SinrTable) {
  for (const auto& c : kSinr) {
    ExpectRel(sinr(c.signal_w, c.interference_w, c.noise_w), c.sinr,
              "s=" + std::to_string(c.signal_w));
  }
}

struct RateCase {
  double sinr, subchannel_bandwidth_hz, threshold, rate_bps;
};
// 5 dB = 3.1622776601683795 as a double.
const RateCase kRate[] = {
    {10, 200000, 3.1622776601683795, 691886.32372745945},
    {1000, 200000, 3.1622776601683795, 1.9934452517671987e+6},
    {3, 200000, 3.1622776601683795, 0.0},                    // below threshold
    {3.1622776601683795, 200000, 3.1622776601683795, 0.0},   // at threshold: eq. (5) needs >
    {3.17, 200000, 3.1622776601683795, 412009.47673398778},  // just above
    {0.5, 1e6, 0, 584962.50072115618},
    {0, 1e6, 0, 0.0},
};

TEST(AirToGround, UplinkRateTable) {
  for (const auto& c : kRate) {
    ExpectRel(uplink_rate_bps(c.sinr, c.subchannel_bandwidth_hz, c.threshold), c.rate_bps,
              "sinr=" + std::to_string(c.sinr));
  }
  EXPECT_EQ(db_to_ratio(5.0), 3.1622776601683795);  // the table's threshold is 5 dB exactly
}

struct UplinkBudgetCase {
  double height_m, ground_distance_m;
  int num_devices;
  double elevation_deg, los_probability, distance_m, path_loss_db, received_dbm, snr_db, rate_bps;
};
const UplinkBudgetCase kUplinkBudget[] = {
    {200, 100, 100, 63.434948822922011, 0.99825488396390718, 223.60679774997897, 86.491240383208949,
     -66.491240383208949, 33.508759616791051, 2.2264023971991132e+6},
    {140, 300, 100, 25.016893478100022, 0.55040290653143320, 331.05890714493697, 98.408833452549270,
     -78.408833452549270, 21.591166547450730, 1.4364794202493547e+6},
    {250, 0, 50, 90.000000000000000, 0.99997507453790302, 250.00000000000000, 87.427656892383593,
     -67.427656892383593, 32.572343107616407, 4.3284383331451169e+6},
    // Far away: SNR -11.9 dB, below threshold.
    {140, 5000, 100, 1.6038627711549308, 0.028091730573581773, 5001.9596159905170,
     131.91744387571209, -111.91744387571209, -11.917443875712094, 0.0},
    // One device gets the whole 20 MHz.
    {180, 700, 1, 14.420773127510985, 0.18345980797408660, 722.77243998370607, 112.16267846632553,
     -92.162678466325527, 7.8373215336744727, 5.6465206845082962e+7},
    // Positive SNR (2.66 dB) but below the 5 dB threshold.
    {120, 1000, 100, 6.8427734126309404, 0.062646041274533158, 1007.1742649611337,
     117.34020075632344, -97.340200756323442, 2.6597992436765576, 0.0},
};

TEST(AirToGround, UplinkBudgetTable) {
  const UplinkConfig uplink;
  for (const auto& c : kUplinkBudget) {
    const std::string what =
        "h=" + std::to_string(c.height_m) + " d=" + std::to_string(c.ground_distance_m);
    const UplinkBudget b = uplink_budget(c.height_m, c.ground_distance_m, uplink, c.num_devices);
    ExpectRel(b.elevation_deg, c.elevation_deg, what + " elevation");
    ExpectRel(b.los_probability, c.los_probability, what + " p_los");
    ExpectRel(b.distance_m, c.distance_m, what + " distance");
    ExpectRel(b.path_loss_db, c.path_loss_db, what + " path loss");
    ExpectRel(b.received_dbm, c.received_dbm, what + " received");
    ExpectRel(b.snr_db, c.snr_db, what + " snr");
    ExpectRel(b.rate_bps, c.rate_bps, what + " rate");
  }
}

TEST(AirToGround, UplinkBudgetUsesConfigTxPowerAndNoise) {
  UplinkConfig uplink;
  const UplinkBudget base = uplink_budget(200.0, 100.0, uplink, 100);
  uplink.tx_power_dbm = 23.0;
  uplink.noise_dbm = -104.0;
  const UplinkBudget louder = uplink_budget(200.0, 100.0, uplink, 100);
  EXPECT_NEAR(louder.received_dbm - base.received_dbm, 3.0, 1e-9);
  EXPECT_NEAR(louder.snr_db - base.snr_db, 7.0, 1e-9);
  EXPECT_EQ(louder.path_loss_db, base.path_loss_db);
}

TEST(AirToGround, AssociationPicksMaxSinrAmongEligible) {
  const std::vector<double> s{3.0, 9.0, 7.0};
  EXPECT_EQ(associate_max_sinr(s, std::vector<std::uint8_t>{1, 1, 1}), 1);
  // The best UAV is out of coverage: the next best eligible one serves.
  EXPECT_EQ(associate_max_sinr(s, std::vector<std::uint8_t>{1, 0, 1}), 2);
  EXPECT_EQ(associate_max_sinr(s, std::vector<std::uint8_t>{1, 0, 0}), 0);
}

TEST(AirToGround, AssociationTiesGoToLowestIndex) {
  const std::vector<double> s{2.0, 5.0, 5.0, 5.0};
  EXPECT_EQ(associate_max_sinr(s, std::vector<std::uint8_t>{1, 1, 1, 1}), 1);
  EXPECT_EQ(associate_max_sinr(s, std::vector<std::uint8_t>{1, 0, 1, 1}), 2);
  const std::vector<double> zeros{0.0, 0.0};
  EXPECT_EQ(associate_max_sinr(zeros, std::vector<std::uint8_t>{1, 1}), 0);
}

TEST(AirToGround, AssociationNoneEligible) {
  const std::vector<double> s{3.0, 9.0};
  EXPECT_EQ(associate_max_sinr(s, std::vector<std::uint8_t>{0, 0}), -1);
  EXPECT_EQ(associate_max_sinr(std::vector<double>{}, std::vector<std::uint8_t>{}), -1);
}

TEST(AirToGround, AssociationRejectsMismatchedSizes) {
  const std::vector<double> s{3.0, 9.0};
  EXPECT_THROW(associate_max_sinr(s, std::vector<std::uint8_t>{1}), std::invalid_argument);
}

// The one-candidate rule the environment calls: u wins unless an eligible UAV (SINR >= 0) has
// a higher SINR or an equal one at a lower index; ineligible UAVs are negative.
TEST(AirToGround, WinsMaxSinrTable) {
  struct Case {
    std::vector<double> sinr;  // negative: not eligible
    int u;
    bool wins;
  };
  const Case cases[] = {
      {{3.0, 9.0, 7.0}, 1, true},   {{3.0, 9.0, 7.0}, 2, false},
      {{3.0, -1.0, 7.0}, 2, true},  {{5.0, 5.0, 2.0}, 0, true},
      {{5.0, 5.0, 2.0}, 1, false},  {{-1.0, 5.0, 5.0}, 1, true},
      {{-1.0, 5.0, 5.0}, 2, false}, {{0.0, 0.0}, 0, true},
      {{-1.0, 4.0}, 0, false},      {{4.0}, 0, true},
  };
  for (const Case& c : cases) {
    const auto sinr_of = [&](int v) { return c.sinr[static_cast<std::size_t>(v)]; };
    EXPECT_EQ(wins_max_sinr(c.u, static_cast<int>(c.sinr.size()), sinr_of), c.wins) << c.u;
  }
  EXPECT_THROW(associate_max_sinr(std::vector<double>{-2.0}, std::vector<std::uint8_t>{1}),
               std::invalid_argument);
}

TEST(AirToGround, InvalidInputsThrowNamingTheParameter) {
  const UplinkConfig uplink;
  EXPECT_NE(InvalidArgumentMessage([] { elevation_angle_deg(-1.0, 10.0); }).find("height_m"),
            std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([] { elevation_angle_deg(10.0, kNaN); }).find("ground_distance_m"),
      std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { elevation_angle_deg(kInf, 10.0); }).find("height_m"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { free_space_path_loss_db(0.0, 2e9); }).find("distance_m"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { free_space_path_loss_db(-5.0, 2e9); }).find("distance_m"),
            std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([] { free_space_path_loss_db(5.0, 0.0); }).find("carrier_freq_hz"),
      std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { mean_path_loss_db(-3.0, 10.0, uplink); }).find("height_m"),
            std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([&] { uplink_budget(100.0, 10.0, uplink, 0); }).find("num_devices"),
      std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { sinr(1.0, 0.0, 0.0); }).find("noise"), std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { los_probability(kNaN, 9.61, 0.16); }).find("elevation_deg"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { received_power_w(-1.0, 80.0); }).find("tx_power_w"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { uplink_rate_bps(kNaN, 1e5, 1.0); }).find("sinr_linear"),
            std::string::npos);
}

}  // namespace
}  // namespace uavnav::channel
