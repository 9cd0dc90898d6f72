#!/usr/bin/python3
"""The robustness matrix command on its tiny matrix (trot, nominal and noise x2, 3 s, seed 1):
every cell of the table has both detectors' accuracies and the contact RMS, and the plot is
written. Then the same matrix in 3 shards merged gives the same table as the unsharded run.

    robustness_tiny.py SOURCE_DIR BUILD_DIR
"""
import json
import os
import subprocess
import sys
import tempfile


def run(cmd, env):
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {r.returncode}:\n{r.stdout}")
    return r.stdout


def table(path):
    with open(os.path.join(path, "robustness.json")) as f:
        return json.load(f)["cells"]


def main():
    src, build = sys.argv[1], sys.argv[2]
    tool = os.path.join(src, "scripts", "robustness")
    env = dict(os.environ, BUILD_DIR=build)
    with tempfile.TemporaryDirectory() as tmp:
        whole = os.path.join(tmp, "whole")
        out = run([tool, "run", "--matrix", "tiny", "--jobs", "2", "--out", whole], env)
        cells = table(whole)
        names = {(c["gait"], c["condition"], c["seed"]) for c in cells}
        want = {("trot", "nominal", 1), ("trot", "noise_x2", 1)}
        if names != want:
            sys.exit(f"FAIL: cells {sorted(names)}, expected {sorted(want)}\n{out}")
        for c in cells:
            if c["status"] != "ok":
                sys.exit(f"FAIL: cell {c} not ok")
            for det in ("paper", "final"):
                for k in ("single", "overall", "rms_mm"):
                    v = c[det][k]
                    if not (isinstance(v, (int, float)) and 0.0 <= v and (k == "rms_mm" or v <= 100)):
                        sys.exit(f"FAIL: {c['condition']} {det}.{k} = {v}")
            if c["fell"]:
                sys.exit(f"FAIL: the robot fell in {c['condition']}")
        md = open(os.path.join(whole, "robustness.md")).read()
        for c in cells:
            if f"| trot | {c['condition']} | 1 |" not in md:
                sys.exit(f"FAIL: robustness.md has no row for {c['condition']}")
        if not os.path.getsize(os.path.join(whole, "robustness.png")):
            sys.exit("FAIL: empty plot")
        # --resume: nothing left to run.
        again = run([tool, "run", "--matrix", "tiny", "--resume", "--out", whole], env)
        if "0 to run" not in again:
            sys.exit(f"FAIL: --resume re-ran cells:\n{again}")
        # Three shards, merged.
        shards = []
        for k in (1, 2, 3):
            d = os.path.join(tmp, f"shard{k}")
            run([tool, "run", "--matrix", "tiny", "--jobs", "1", "--shard", f"{k}/3", "--out", d],
                env)
            shards.append(d)
        merged = os.path.join(tmp, "merged")
        run([tool, "merge", "--out", merged] + shards, env)

        def strip(cs):
            return sorted(json.dumps(c, sort_keys=True) for c in cs)

        if strip(table(merged)) != strip(cells):
            sys.exit("FAIL: 3 shards merged differ from the unsharded run")
    print("robustness tiny matrix: every cell present, shards merged equal the whole run")
    return 0


if __name__ == "__main__":
    sys.exit(main())
