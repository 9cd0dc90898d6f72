#!/usr/bin/python3
"""Compares the estimates received over DDS with an offline replay, matched by seq.

    compare_estimates.py DDS_ESTIMATES.csv REPLAY_ESTIMATES.csv [--samples N] [--tolerance T]

Prints the comparison as JSON; exits 1 if a seq is missing or repeated (when --samples is given,
the DDS file must answer exactly N seqs) or if any value differs by more than T (default 1e-9).
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "report"))
import plots  # noqa: E402
import report  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dds")
    ap.add_argument("replay")
    ap.add_argument("--samples", type=int, default=-1, help="seqs every run must answer")
    ap.add_argument("--tolerance", type=float, default=1e-9)
    a = ap.parse_args()
    eq = report.dds_equals_replay(plots.load_csv(a.dds), plots.load_csv(a.replay))
    print(json.dumps(eq))
    bad = []
    if a.samples >= 0 and (eq["matched_by_seq"] != a.samples or eq["replay_estimates"] != a.samples):
        bad.append(f"{eq['matched_by_seq']} of {a.samples} samples answered")
    if eq["repeated_seqs"] or eq["unknown_seqs"]:
        bad.append(f"{eq['repeated_seqs']} repeated, {eq['unknown_seqs']} unknown seqs")
    if eq["max_abs_difference"] > a.tolerance:
        bad.append(f"max difference {eq['max_abs_difference']:.3g} > {a.tolerance:g}")
    for b in bad:
        print("FAIL:", b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
