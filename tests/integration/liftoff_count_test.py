#!/usr/bin/python3
"""Tests of the lift-off count (scripts/report/windows.py, liftoff_delays / liftoff_counts) on
small synthetic runs: 1 kHz, one leg (LF) moving, the others on the ground, the estimate given.

usage: liftoff_count_test.py REPO_ROOT
"""
import sys
import unittest

import numpy as np

if len(sys.argv) != 2:
    sys.exit(__doc__)
sys.path.insert(0, sys.argv[1] + "/scripts/report")
import windows  # noqa: E402

LEGS = windows.LEGS


def run(lf_force_n, lf_est_stance):
    """Truth and estimate of a run: LF's normal force per sample (N; contact above 1 N, the
    truth's threshold) and its estimated stance; the other legs carry 50 N in stance."""
    n = len(lf_force_n)
    truth = {"seq": np.arange(n), "stamp_s": np.arange(n) * 1e-3}
    est = {"seq": np.arange(n)}
    for leg in LEGS:
        f = np.asarray(lf_force_n, float) if leg == "LF" else np.full(n, 50.0)
        truth[f"{leg}_normal_force_n"] = f
        truth[f"{leg}_contact"] = (f > 1.0).astype(float)
        e = np.asarray(lf_est_stance, bool) if leg == "LF" else np.ones(n, bool)
        est[f"{leg}_state"] = e.astype(float)
    return truth, est


def stance_then_flight(stance_n, stance_ms, flight_ms=100, lead_ms=100):
    """Lead-in flight, a stance of stance_ms at stance_n, then a flight of flight_ms."""
    return np.concatenate([np.zeros(lead_ms), np.full(stance_ms, stance_n), np.zeros(flight_ms)])


class LiftoffCount(unittest.TestCase):
    def test_lift_off_after_a_stance_counts_and_is_detected_by_a_swing_estimate(self):
        f = stance_then_flight(20.0, 200)
        truth, est = run(f, f > 1.0)
        lo = windows.liftoff_delays(truth, est, 0.0)
        self.assertEqual((lo["true_liftoffs"], lo["detected"], lo["no_stance_liftoffs"]),
                         (1, 1, 0))

    def test_graze_of_a_few_ms_in_a_flight_ends_no_stance(self):
        f = stance_then_flight(1.5, 3)  # 3 ms at 1.5 N: 0.15 N on average over 30 ms
        truth, est = run(f, np.zeros(len(f), bool))
        lo = windows.liftoff_delays(truth, est, 0.0)
        self.assertEqual((lo["true_liftoffs"], lo["no_stance_liftoffs"]), (0, 1))

    def test_graze_counts_without_the_stance_rule(self):
        f = stance_then_flight(1.5, 3)
        truth, est = run(f, np.ones(len(f), bool))  # estimate stance throughout: missed
        lo = windows.liftoff_counts(truth, est, 0.0)
        self.assertEqual(lo["true_liftoffs"], 0)
        self.assertEqual((lo["without_stance_rule"]["true_liftoffs"],
                          lo["without_stance_rule"]["detected"]), (1, 0))

    def test_estimate_still_in_stance_after_30_ms_is_a_miss(self):
        f = stance_then_flight(20.0, 200)
        e = f > 1.0
        e[300:340] = True  # lift-off at sample 300, the estimate follows 40 ms later
        truth, est = run(f, e)
        lo = windows.liftoff_delays(truth, est, 0.0)
        self.assertEqual((lo["true_liftoffs"], lo["detected"]), (1, 0))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
