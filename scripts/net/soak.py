#!/usr/bin/python3
"""soak: sim_server (realtime) and estimator_service over loopback for a long run, sampling the
resident memory (VmRSS) of both every 10 s. Memory is flat when the RSS at the end is within
1 % of the RSS at 1 min (the first minute is start-up: allocator pools, DDS discovery).

    soak.py [--minutes 60] [--build-dir build] [--out DIR]

Prints RSS at 1 min and at the end per process and the change, and the errors: lines logged at
error or critical level by either process, a process that died or exited with an unexpected
code, the estimator's rejected samples and publish failures. Writes DIR/soak.csv (t_s, then per
process VmRSS, RssAnon and RssFile in kB) and DIR/soak.json. Exits 1 if there was an error or a
process's RSS changed by more than 1 %.
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def rss_kb(pid):
    """(VmRSS, RssAnon, RssFile) of a process in kB, or None when it is gone."""
    vals = {}
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                key = line.split(":")[0]
                if key in ("VmRSS", "RssAnon", "RssFile"):
                    vals[key] = int(line.split()[1])
    except OSError:
        return None
    if len(vals) < 3:
        return None
    return vals["VmRSS"], vals["RssAnon"], vals["RssFile"]


def log_errors(path):
    """Lines logged at error or critical level, and the last counter lines, of one log."""
    errors, counters = [], ""
    with open(path, errors="replace") as f:
        for line in f:
            if "] [error] " in line or "] [critical] " in line:
                errors.append(line.rstrip())
            if "shutting down:" in line or "] DDS: " in line:
                counters = line.rstrip()
    return errors, counters


def counter(text, pattern):
    m = re.search(pattern, text)
    return int(m.group(1)) if m else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--minutes", type=float, default=60.0)
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default="")
    # Outside the tests' domain ids ([10, 229], tests/unit/transport/dds_test_env.hpp): other
    # participants on the soak's domain are discovered by both processes, and what Cyclone keeps
    # of them stays resident (measured: two dds_peer processes on the domain for 3 s, estimator
    # +96 kB, sim_server +112 kB, for good).
    ap.add_argument("--domain", type=int, default=231)
    a = ap.parse_args()
    if a.minutes < 2:
        ap.error("--minutes must be >= 2 (the reference is the RSS at 1 min)")
    out = a.out or tempfile.mkdtemp(prefix="legwheel_soak_")
    os.makedirs(out, exist_ok=True)
    env = dict(os.environ,
               CYCLONEDDS_URI="file://" + os.path.join(ROOT, "config", "cyclonedds_local.xml"))
    common = ["--domain", str(a.domain), "--namespace", "soak"]
    est = subprocess.Popen([f"{a.build_dir}/estimator_service/estimator_service", *common,
                            "--stats-period", "600"], env=env,
                           stdout=open(os.path.join(out, "estimator.log"), "w"),
                           stderr=subprocess.STDOUT)
    sim = subprocess.Popen([f"{a.build_dir}/sim_server/sim_server", "--scenario", "trot",
                            "--duration", str(60.0 * a.minutes + 30.0), "--mode", "realtime",
                            *common, "--progress", "600"], env=env,
                           stdout=open(os.path.join(out, "sim_server.log"), "w"),
                           stderr=subprocess.STDOUT)
    samples = []
    t0 = time.time()
    try:
        with open(os.path.join(out, "soak.csv"), "w") as f:
            f.write("t_s,sim_rss_kB,est_rss_kB,sim_anon_kB,est_anon_kB,sim_file_kB,est_file_kB\n")
            while time.time() - t0 < 60.0 * a.minutes:
                time.sleep(10.0)
                s, e = rss_kb(sim.pid), rss_kb(est.pid)
                if s is None or e is None or sim.poll() is not None or est.poll() is not None:
                    print("FAIL: a process exited during the soak")
                    return 1
                t = time.time() - t0
                samples.append((t, s[0], e[0]))
                f.write(f"{t:.0f},{s[0]},{e[0]},{s[1]},{e[1]},{s[2]},{e[2]}\n")
                f.flush()
    finally:
        for p in (sim, est):
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
    # Errors: both stopped by our SIGINT (sim_server exits 128 + SIGINT, estimator_service 0).
    errors = []
    if sim.returncode != 128 + signal.SIGINT:
        errors.append(f"sim_server exit {sim.returncode} (expected {128 + signal.SIGINT})")
    if est.returncode != 0:
        errors.append(f"estimator_service exit {est.returncode} (expected 0)")
    sim_err, sim_counters = log_errors(os.path.join(out, "sim_server.log"))
    est_err, est_counters = log_errors(os.path.join(out, "estimator.log"))
    errors += sim_err + est_err
    for name, rx in (("rejected samples", r"rejected (\d+)"),
                     ("publish failures", r"publish failures (\d+)")):
        n = counter(est_counters, rx)
        if n is None:
            errors.append(f"estimator_service: no '{name}' in its shutdown line")
        elif n > 0:
            errors.append(f"estimator_service: {name} {n}")
    ref = min(samples, key=lambda r: abs(r[0] - 60.0))
    end = samples[-1]
    res = {"minutes": a.minutes, "t_ref_s": ref[0], "t_end_s": end[0], "domain": a.domain,
           "errors": errors, "sim_server_counters": sim_counters,
           "estimator_counters": est_counters, "load_average_end": os.getloadavg()}
    bad = []
    for i, name in ((1, "sim_server"), (2, "estimator_service")):
        change = 100.0 * (end[i] - ref[i]) / ref[i]
        res[name] = {"rss_1min_kB": ref[i], "rss_end_kB": end[i], "change_pct": change,
                     "rss_max_kB": max(r[i] for r in samples)}
        print(f"{name}: RSS {ref[i]} kB at {ref[0]:.0f} s, {end[i]} kB at {end[0]:.0f} s "
              f"({change:+.2f} %)")
        if abs(change) > 1.0:
            bad.append(name)
    with open(os.path.join(out, "soak.json"), "w") as f:
        json.dump(res, f, indent=2)
    print(f"sim_server: {sim_counters}")
    print(f"estimator_service: {est_counters}")
    print(f"errors: {len(errors)}")
    for e in errors[:20]:
        print(f"  {e}")
    print(f"results in {out}")
    for b in bad:
        print(f"FAIL: {b} RSS changed by more than 1 %")
    return 1 if bad or errors else 0


if __name__ == "__main__":
    sys.exit(main())
