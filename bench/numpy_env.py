#!/usr/bin/env python3
"""A NumPy implementation of one uavnav slot, the way a Python project would write the
environment, for the speed ratio of docs/python.md. It takes the precomputed tables of the
C++ scenario (UavRelayEnv's tables(): flight energies, gains, coverage, backhaul capacities),
so it does strictly less work than a Python environment that also computes them, and steps
one episode slot by slot in NumPy (docs/model.md, "One slot"). check() plays the same
actions in both and requires the same rewards, so the comparison is between equal models.

    PYTHONPATH=build/python /usr/bin/python3 bench/numpy_env.py
"""
import time

import numpy as np

import uavnav


def ordered_sum(values):
    """Left-to-right sum, the order the C++ loops add in (np.sum pairs terms differently)."""
    total = 0.0
    for v in values:
        total += v
    return total


class NumpyUavEnv:
    def __init__(self, tables):
        self.t = dict(tables)
        self.M = self.t["move_target"].shape[1]
        self.reset()

    def reset(self):
        t = self.t
        U, P, I = t["num_uavs"], t["num_points"], t["num_devices"]
        self.slot = 0
        self.terminal = False
        self.pos = np.array(t["start_points"], dtype=np.int64)
        self.speed = np.zeros(U, dtype=np.int64)
        self.battery = np.full(U, t["battery_j"])
        self.owner = np.full(P, -1)
        self.visitors = np.zeros(P, dtype=np.int64)
        for u in range(U):
            self.visitors[self.pos[u]] |= 1 << u
            if self.owner[self.pos[u]] < 0:
                self.owner[self.pos[u]] = u
        self.buffer = np.zeros(I)
        self.carried = np.zeros(U)
        self.carried_stamp = np.full((U, P), -1)
        self.delivered_stamp = np.zeros(P, dtype=np.int64)
        self.has_devices = np.zeros(P, dtype=bool)
        self.has_devices[np.asarray(t["device_point"])] = True
        self.has_devices[0] = False
        self.sum_reward = 0.0

    def step(self, joint):
        t = self.t
        U, P, I, M = t["num_uavs"], t["num_points"], t["num_devices"], self.M
        moves = [(joint // M ** u) % M for u in range(U)]
        self.slot += 1
        active = self.battery > 0.0
        # 1. flight (eqs. 9-11) and (15)
        prop = np.zeros(U)
        trajectory = False
        for u in range(U):
            if not active[u]:
                continue
            frm = self.pos[u]
            to = t["move_target"][frm, moves[u]]
            cls = t["move_class"][frm, moves[u]]
            prop[u] = t["flight_energy_j"][self.speed[u], cls]
            self.speed[u] = cls
            self.pos[u] = to
            if moves[u] != 0 and to != 0 and (self.visitors[to] & ~(1 << u)) != 0:
                trajectory = True
        act = np.flatnonzero(active)
        ap = self.pos[act]
        nonb = ap[ap != 0]
        if len(nonb) != len(np.unique(nonb)):
            trajectory = True
        for u in act:
            self.visitors[self.pos[u]] |= 1 << u
            if self.owner[self.pos[u]] < 0:
                self.owner[self.pos[u]] = u
        # 2. data
        np.minimum(self.buffer + t["gen_bits"], t["cap_bits"], out=self.buffer)
        # 3. uplink (eqs. 1-5): association by the highest received power (ties: lower index)
        gain, cov = t["gain_w"], t["in_coverage"]
        power = np.full((U, I), -1.0)
        for u in act:
            c = cov[self.pos[u]].astype(bool)
            power[u, c] = gain[self.pos[u], u, c]
        winner = np.argmax(power, axis=0)
        served = [np.flatnonzero((winner == u) & (power[u] >= 0.0)) if active[u] else
                  np.zeros(0, dtype=np.int64) for u in range(U)]
        uplink = np.zeros(U)
        successful = 0
        for u in range(U):
            n = len(served[u])
            if n == 0:
                continue
            gu = gain[self.pos[u], u]
            interference = np.zeros(n)
            for v in range(U):
                if v != u and len(served[v]):
                    k = min(n, len(served[v]))
                    interference[:k] += gu[served[v][:k]]
            sinr = gu[served[u]] / (interference + t["noise_w"])
            ok = sinr > t["sinr_threshold"]
            rate = t["subchannel_bandwidth_hz"] * np.log2(1.0 + sinr)
            bits = np.where(ok, np.minimum(self.buffer[served[u]], rate * t["slot_s"]), 0.0)
            bits[~(bits > 0.0)] = 0.0
            got = bits > 0.0
            self.buffer[served[u]] -= bits
            total = ordered_sum(bits)  # in device order, as the C++ loop sums
            uplink[u] = total
            successful += int(got.sum())
            pts = np.asarray(t["device_point"])[served[u][got]]
            self.carried_stamp[u, pts] = self.slot
            self.carried[u] += total
        # 4. backhaul (eqs. 6-8)
        delivered = np.zeros(U)
        bh_energy = np.zeros(U)
        for u in act:
            if not self.carried[u] > 0.0:
                continue
            cap = t["backhaul_capacity_bps"][self.pos[u], u]
            if not cap > 0.0:
                continue
            bits = min(self.carried[u], cap * t["slot_s"])
            bh_energy[u] = t["backhaul_tx_w"] * min(bits / cap, t["slot_s"]) if bits > 0 else 0.0
            self.carried[u] -= bits
            if self.carried[u] < 1e-9 * bits:
                self.carried[u] = 0.0
            delivered[u] = bits
            np.maximum(self.delivered_stamp, self.carried_stamp[u], out=self.delivered_stamp)
            self.carried_stamp[u] = -1
        # 5. batteries
        emptied = False
        any_alive = False
        for u in act:
            self.battery[u] -= prop[u] + bh_energy[u]
            if self.battery[u] <= 0.0:
                self.battery[u] = 0.0
                emptied = True
            else:
                any_alive = True
        # 6-10. AoI, EE, constraints, reward (eqs. 12-19)
        aoi = np.where(self.has_devices,
                       np.minimum(1.0, (self.slot - self.delivered_stamp) * (1.0 / t["aoi_ref_slots"])),
                       0.0)
        n_dev_points = int(self.has_devices.sum())
        mean_aoi = ordered_sum(aoi) / n_dev_points if n_dev_points else 0.0
        up_total, del_total = ordered_sum(uplink), ordered_sum(delivered)
        energy = ordered_sum(prop) + ordered_sum(bh_energy)
        ee = (up_total + del_total) / energy if energy > 0.0 else 0.0
        nee = min(1.0, ee / t["ee_ref_bit_per_j"])
        energy_violated = nee < t["ee_threshold"] or emptied
        aoi_violated = mean_aoi > t["aoi_threshold"]
        a1 = t["alpha1"]
        reward = -a1 if (trajectory or energy_violated) else (0.0 if aoi_violated else a1 * nee)
        self.terminal = self.slot >= t["horizon"] or not any_alive
        if self.terminal:
            reward -= a1 * t["coverage_penalty_per_point"] * int((self.owner < 0).sum())
        self.sum_reward += reward
        return reward, self.terminal


def check(episodes=3, seed=1):
    """Same random valid actions in both: the rewards must agree slot by slot."""
    rng = np.random.default_rng(seed)
    worst = 0.0
    env = uavnav.UavRelayEnv(seed=seed)
    for e in range(episodes):
        _, info = env.reset()
        ref = NumpyUavEnv(env._core.tables())
        done = False
        while not done:
            a = int(np.argmax(info["action_mask"] * rng.random(125)))
            _, r, done, _, info = env.step(a)
            r2, done2 = ref.step(a)
            assert done == done2, "termination differs"
            worst = max(worst, abs(r - r2))
            assert abs(r - r2) <= 1e-9, f"episode {e} slot {ref.slot}: {r} against {r2}"
    return worst


def steps_per_second(steps=3000, seed=1):
    env = uavnav.UavRelayEnv(seed=seed)
    env.reset()
    ref = NumpyUavEnv(env._core.tables())
    rng = np.random.default_rng(seed)
    # Random valid joint actions: each UAV's move among those its point has.
    degree = (ref.t["move_target"] >= 0).sum(axis=1)
    t0 = time.perf_counter()
    for _ in range(steps):
        if ref.terminal:
            ref.reset()
        moves = [int(rng.integers(degree[p])) for p in ref.pos]
        ref.step(sum(m * ref.M ** u for u, m in enumerate(moves)))
    return steps / (time.perf_counter() - t0)


if __name__ == "__main__":
    worst = check()
    print(f"NumPy slot agrees with the C++ env (largest reward difference {worst:.1e})")
    print(f"NumPy single-env loop: {steps_per_second():,.0f} env steps/s")
