#!/usr/bin/env python3
"""Independent reference values for tests/channel and tests/energy (uavnav physics layer).

Written from docs/model.md (Modelling decisions) and eqs. (1)-(11) of arXiv:2003.04816, not
from the C++ code, in 50-digit mpmath arithmetic. Prints C++ table rows that are pasted into
tests/channel/air_to_ground_test.cpp, tests/channel/backhaul_test.cpp and
tests/energy/propulsion_test.cpp.

Regenerate: python3 tests/reference/physics_reference.py
"""
from mpmath import mp, mpf, atan, exp, log, log10, pi, sqrt, hypot, fabs

mp.dps = 50

C = mpf(299792458)
G = mpf("9.8")

# Uplink defaults (docs/model.md, Modelling decisions).
UL_F = mpf("2e9")
UL_BW = mpf("20e6")
UL_TX_DBM = mpf(20)
UL_NOISE_DBM = mpf(-100)
UL_THR_DB = mpf(5)
LOS_A = mpf("9.61")
LOS_B = mpf("0.16")
ETA_LOS = mpf(1)
ETA_NLOS = mpf(20)

# Backhaul defaults (docs/model.md, Modelling decisions).
BH_F = mpf("28e9")
BH_BW = mpf("2e9")
BH_TX_DBM = mpf(20)
BH_GAIN_DBI = mpf(10)
BH_NOISE_DBM = mpf(-100)
BH_RANGE = mpf(300)

# Propulsion defaults (docs/model.md, Modelling decisions).
K1 = mpf("9.26e-4")
K2 = mpf(2250)
V_MAX = mpf(100)
A_MAX = mpf(5)


def dbm_to_w(p_dbm):
    return mpf(10) ** ((p_dbm - 30) / 10)


def w_to_dbm(p_w):
    return 10 * log10(p_w) + 30


def db_to_ratio(x_db):
    return mpf(10) ** (x_db / 10)


def elevation_deg(h, d):
    if d == 0:
        return mpf(90)
    return atan(h / d) * 180 / pi


def los_prob(theta_deg, a=LOS_A, b=LOS_B):
    return 1 / (1 + a * exp(-b * (theta_deg - a)))


def fspl_db(dist, f):
    return 20 * log10(4 * pi * f * dist / C)


def mean_pl_db(h, d):
    p = los_prob(elevation_deg(h, d))
    fs = fspl_db(hypot(h, d), UL_F)
    return p * (fs + ETA_LOS) + (1 - p) * (fs + ETA_NLOS)


def rate(sinr, bw, thr):
    return bw * log(1 + sinr, 2) if sinr > thr else mpf(0)


def friis_w(tx_w, gt_dbi, gr_dbi, dist, f):
    return tx_w * db_to_ratio(gt_dbi) * db_to_ratio(gr_dbi) * (C / (4 * pi * dist * f)) ** 2


def capacity(rx_w, noise_w, bw, dh, rng):
    return bw * log(1 + rx_w / noise_w, 2) if dh <= rng else mpf(0)


def bh_energy(tx_w, bits, cap, slot):
    if bits == 0 or cap == 0:
        return mpf(0)
    return tx_w * min(bits / cap, slot)


def power(v, a):
    return K1 * v**3 + (K2 / v) * (1 + a**2 / G**2)


def v_min():
    return (K2 / (3 * K1)) ** mpf("0.25")


def fly(length, prev, slot):
    v = v_min() if length == 0 else length / slot
    assert v <= V_MAX
    a = min(fabs(v - prev) / slot, A_MAX)
    p = power(v, a)
    return v, a, p, p * slot


def f(x):
    """A double literal that round-trips (17 significant digits)."""
    return mp.nstr(mpf(x), 17, min_fixed=-4, max_fixed=6, strip_zeros=False)


def lit(s):
    """Inputs are written as decimal strings so C++ and Python parse the same number."""
    return mpf(s)


def row(*xs):
    return "    {" + ", ".join(xs) + "},"


def main():
    print("// ---- air_to_ground_test.cpp: kElevation {height_m, ground_distance_m, elevation_deg}")
    for h, d in [("100", "100"), ("200", "0"), ("0", "100"), ("140", "300"), ("250", "50"),
                 ("1", "10000"), ("0", "0")]:
        print(row(h, d, f(elevation_deg(lit(h), lit(d)))))

    print("// ---- kLosProbability {elevation_deg, a, b, p_los}")
    for t, a, b in [("0", "9.61", "0.16"), ("9.61", "9.61", "0.16"), ("30", "9.61", "0.16"),
                    ("45", "9.61", "0.16"), ("60", "9.61", "0.16"), ("90", "9.61", "0.16"),
                    ("45", "4.88", "0.43"), ("10", "12.08", "0.11")]:
        print(row(t, a, b, f(los_prob(lit(t), lit(a), lit(b)))))

    print("// ---- kFspl {distance_m, carrier_freq_hz, fspl_db}")
    for dist, fr in [("1", "2e9"), ("100", "2e9"), ("1000", "2e9"), ("223.60679774997897", "2e9"),
                     ("200", "28e9"), ("5000", "28e9")]:
        print(row(dist, fr, f(fspl_db(lit(dist), lit(fr)))))

    print("// ---- kMeanPathLoss {height_m, ground_distance_m, mean_path_loss_db} (uplink defaults)")
    for h, d in [("200", "100"), ("140", "300"), ("250", "0"), ("100", "1000"), ("150", "50"),
                 ("140", "5000")]:
        print(row(h, d, f(mean_pl_db(lit(h), lit(d)))))

    print("// ---- kReceivedPower {tx_power_w, path_loss_db, received_w}")
    for tx, pl in [("0.1", "100"), ("1", "0"), ("0.1", "87.25"), ("2", "-3"), ("0.1", "140")]:
        print(row(tx, pl, f(lit(tx) / db_to_ratio(lit(pl)))))

    print("// ---- kSinr {signal_w, interference_w, noise_w, sinr}")
    for s, i, n in [("1e-10", "0", "1e-13"), ("1e-10", "1e-11", "1e-13"), ("0", "1e-12", "1e-13"),
                    ("3e-12", "2e-12", "0")]:
        print(row(s, i, n, f(lit(s) / (lit(i) + lit(n)))))

    print("// ---- kRate {sinr, subchannel_bandwidth_hz, threshold, rate_bps}")
    thr = db_to_ratio(UL_THR_DB)
    print("// threshold 5 dB =", f(thr))
    for s, bw, th in [("10", "200000", "3.1622776601683795"), ("1000", "200000", "3.1622776601683795"),
                      ("3", "200000", "3.1622776601683795"), ("3.1622776601683795", "200000",
                                                              "3.1622776601683795"),
                      ("3.17", "200000", "3.1622776601683795"), ("0.5", "1e6", "0"),
                      ("0", "1e6", "0")]:
        print(row(s, bw, th, f(rate(lit(s), lit(bw), lit(th)))))

    print("// ---- kUplinkBudget {height_m, ground_distance_m, num_devices, elevation_deg, "
          "los_probability, distance_m, path_loss_db, received_dbm, snr_db, rate_bps}")
    for h, d, n in [("200", "100", 100), ("140", "300", 100), ("250", "0", 50), ("140", "5000", 100),
                    ("180", "700", 1), ("120", "1000", 100)]:
        hh, dd = lit(h), lit(d)
        th = elevation_deg(hh, dd)
        pl = mean_pl_db(hh, dd)
        rx_w = dbm_to_w(UL_TX_DBM) / db_to_ratio(pl)
        snr = rx_w / dbm_to_w(UL_NOISE_DBM)
        r = rate(snr, UL_BW / n, db_to_ratio(UL_THR_DB))
        print(row(h, d, str(n), f(th), f(los_prob(th)), f(hypot(hh, dd)), f(pl), f(w_to_dbm(rx_w)),
                  f(10 * log10(snr)), f(r)))

    print("// ---- backhaul_test.cpp: kFriis {tx_power_w, gain_tx_dbi, gain_rx_dbi, distance_m, "
          "carrier_freq_hz, received_w}")
    for tx, gt, gr, dist, fr in [("0.1", "10", "10", "200", "28e9"), ("1", "0", "0", "1", "28e9"),
                                 ("0.1", "10", "10", "360.55512754639892", "28e9"),
                                 ("0.5", "3", "-2", "1000", "2e9")]:
        print(row(tx, gt, gr, dist, fr, f(friis_w(lit(tx), lit(gt), lit(gr), lit(dist), lit(fr)))))

    print("// ---- kCapacity {received_w, noise_w, bandwidth_hz, horizontal_distance_m, range_m, "
          "capacity_bps}")
    for rx, n, bw, dh, rg in [("1.5e-10", "1e-13", "2e9", "100", "300"),
                              ("1.5e-10", "1e-13", "2e9", "300", "300"),
                              ("1.5e-10", "1e-13", "2e9", "300.000001", "300"),
                              ("1e-13", "1e-13", "1e6", "0", "300"),
                              ("0", "1e-13", "2e9", "0", "300")]:
        print(row(rx, n, bw, dh, rg, f(capacity(lit(rx), lit(n), lit(bw), lit(dh), lit(rg)))))

    print("// ---- kBackhaulEnergy {tx_power_w, bits, capacity_bps, slot_s, energy_j}")
    for tx, b, cap, sl in [("0.1", "1e9", "2e10", "6"), ("0.1", "1e12", "2e10", "6"),
                           ("0.1", "1.2e11", "2e10", "6"), ("0.1", "0", "2e10", "6"),
                           ("0.1", "1e9", "0", "6"), ("2", "3e6", "1e6", "6")]:
        print(row(tx, b, cap, sl, f(bh_energy(lit(tx), lit(b), lit(cap), lit(sl)))))

    print("// ---- kBackhaulBudget {height_m, ground_distance_m, distance_m, received_dbm, snr_db, "
          "rate_bps} (backhaul defaults)")
    for h, d in [("200", "100"), ("140", "300"), ("250", "301"), ("200", "0"), ("140", "2000")]:
        hh, dd = lit(h), lit(d)
        dist = hypot(hh, dd)
        rx = friis_w(dbm_to_w(BH_TX_DBM), BH_GAIN_DBI, BH_GAIN_DBI, dist, BH_F)
        nw = dbm_to_w(BH_NOISE_DBM)
        print(row(h, d, f(dist), f(w_to_dbm(rx)), f(10 * log10(rx / nw)),
                  f(capacity(rx, nw, BH_BW, dd, BH_RANGE))))

    print("// ---- propulsion_test.cpp: kPower {speed_mps, accel_mps2, power_w} (Zeng & Zhang)")
    for v, a in [("10", "0"), ("30", "0"), ("58.333333333333336", "4.7222222222222223"),
                 ("100", "5"), ("1", "0"), ("30", "-3"), ("75", "9.8")]:
        print(row(v, a, f(power(lit(v), lit(a)))))

    vm = v_min()
    print("// ---- min-power speed", f(vm), "power at it", f(power(vm, 0)))

    print("// ---- kFlySlot {link_length_m, previous_speed_mps, slot_s, speed_mps, accel_mps2, "
          "power_w, energy_j}; previous speed 'vmin' = loiter speed")
    for length, prev, sl in [("0", "vmin", "6"), ("350", "vmin", "6"), ("450", "vmin", "6"),
                             ("600", "vmin", "6"), ("0", "100", "6"), ("300", "50", "6"),
                             ("350", "0", "6"), ("100", "20", "2")]:
        p = vm if prev == "vmin" else lit(prev)
        v, a, pw, e = fly(lit(length), p, lit(sl))
        prev_txt = "kLoiter" if prev == "vmin" else prev
        print(row(length, prev_txt, sl, f(v), f(a), f(pw), f(e)))


if __name__ == "__main__":
    main()
