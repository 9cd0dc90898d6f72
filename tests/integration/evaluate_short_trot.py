#!/usr/bin/python3
"""Integration test of the main job: `evaluate` runs a few seconds of trot end to end (two
processes over DDS in lockstep, offline replay, report) and must produce report.md, the plots
and a summary.json whose figures are within sane bounds.

usage: evaluate_short_trot.py REPO_ROOT BUILD_DIR CYCLONEDDS_XML
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile


def main():
    root, build, xml = sys.argv[1:4]
    out = tempfile.mkdtemp(prefix="legwheel_eval_")
    domain = str(150 + os.getpid() % 70)
    cmd = [os.path.join(root, "scripts", "evaluate"), "--scenarios", "trot", "--duration", "4",
           "--out", out, "--build-dir", build, "--domain", domain, "--cyclonedds-uri", xml]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    failures = []
    if res.returncode != 0:
        print(res.stdout[-4000:], res.stderr[-4000:])
        print(f"FAIL: evaluate exited {res.returncode} (output kept in {out})")
        return 1
    for name in ("report.md", "summary.json", "fig6_trot_final.png", "fig6_trot_paper.png",
                 "fig7_trot.png", "point_error_trot.png", "trot/sensors.csv", "trot/truth.csv",
                 "trot/estimates.csv"):
        path = os.path.join(out, name)
        if not os.path.exists(path) or os.path.getsize(path) == 0:
            failures.append(f"missing or empty: {name}")
    if not failures:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        trot = summary["scenarios"]["trot"]
        for det in ("paper", "final"):
            if not trot[det]["single_leg_accuracy"] > 0.5:
                failures.append(f"{det} single-leg accuracy {trot[det]['single_leg_accuracy']}")
            if not trot[det]["overall_accuracy"] > 0.5:
                failures.append(f"{det} overall accuracy {trot[det]['overall_accuracy']}")
            if not 0.0 < trot[det]["contact_rms_m"] < 0.05:
                failures.append(f"{det} contact RMS {trot[det]['contact_rms_m']} m")
        if trot["dds_vs_replay"]["max_abs_difference"] > 1e-9:
            failures.append(f"DDS estimates differ from the replay: {trot['dds_vs_replay']}")
        if trot["dds_vs_replay"]["dds_estimates"] != trot["sim"]["samples"]:
            failures.append(f"not every sample answered: {trot['dds_vs_replay']}")
        lat = summary["e2e_latency_us"]
        if not 0.0 < lat["p50"] <= lat["p99"] <= lat["max"]:
            failures.append(f"latency figures out of order: {lat}")
        with open(os.path.join(out, "report.md")) as f:
            text = f.read()
        for needle in ("Table II", "97.30 %", "17.3 mm", "fig7_trot.png"):
            if needle not in text:
                failures.append(f"report.md lacks '{needle}'")
    for f_ in failures:
        print("FAIL:", f_)
    if failures:
        print(f"0 passed, 1 failed (report kept in {out})")
        return 1
    shutil.rmtree(out)  # 40 MB of recordings per run; a failed run keeps them for diagnosis
    print("1 passed, 0 failed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
