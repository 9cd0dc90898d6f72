#!/usr/bin/python3
"""latency_bench: Cyclone's own round trip (ddsperf ping/pong) beside the project's lockstep
sample-to-estimate latency, in one run and under the same Cyclone config, over loopback and
over a veth link between two network namespaces, with a per-hop breakdown.

    latency_bench.py [--links loopback,veth] [--duration 5] [--repeat 1] [--rt-priority P]
                     [--build-dir build] [--out DIR]

ddsperf prints half the round trip ("ping" latency); it is doubled here. Per link: ddsperf RTT
p50 / p99, then the project's lockstep trot: e2e p50 / p99 (sim_server's summary.json),
estimator compute p50 / p99, and the breakdown: the sample write, sample written -> taken by
the estimator (estimator_service's log), estimate written -> arrived at the simulator, and
arrival -> the simulation thread holding it. Targets (loopback): e2e p50 <= 1.15 x (RTT p50 +
compute p50), p99 <= 1.5 x (RTT p99 + compute p99). --repeat N measures every link N times,
interleaved (ddsperf and the project's run side by side each time; this machine is shared and
noisy), and adds the spread; --rt-priority P runs every process (ddsperf's too) with
SCHED_FIFO priority P (chrt), so the other load of the machine counts less. Writes
DIR/latency.md and latency.json.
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

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import netlab  # noqa: E402

LINE = re.compile(r"size (\d+) mean ([\d.]+)us min ([\d.]+)us 50% ([\d.]+)us 90% ([\d.]+)us "
                  r"99% ([\d.]+)us max ([\d.]+)us cnt (\d+)")


def ddsperf_rtt(lines):
    """Round trip p50 / p99 (us): ddsperf's per-second one-way figures, doubled, weighted by
    their sample counts (the first second, discovery, is skipped)."""
    rows = []
    for line in lines:
        m = LINE.search(line)
        if m:
            rows.append((float(m.group(4)), float(m.group(6)), float(m.group(7)), int(m.group(8))))
    rows = rows[1:] if len(rows) > 1 else rows
    n = sum(r[3] for r in rows)
    if n == 0:
        return None
    return {"p50": 2 * sum(r[0] * r[3] for r in rows) / n,
            "p99": 2 * sum(r[1] * r[3] for r in rows) / n,
            "max": 2 * max(r[2] for r in rows), "count": n}


def run_pair(start, a_cmd, b_cmd, logs, wait_s):
    """Starts b then a (via start(side, argv, log)), waits for a; returns a's exit code."""
    b = start("est", b_cmd, logs[1])
    time.sleep(0.5)
    a = start("sim", a_cmd, logs[0])
    try:
        rc = a.wait(timeout=wait_s)
    except subprocess.TimeoutExpired:
        a.kill()
        rc = -999
    b.send_signal(signal.SIGINT)
    try:
        b.wait(timeout=10)
    except subprocess.TimeoutExpired:
        b.kill()
    return rc


def measure(args, link, out, rep=0):
    d = os.path.join(out, link if args.repeat == 1 else f"{link}_{rep + 1}")
    os.makedirs(d, exist_ok=True)
    res = {"link": link, "repeat": rep + 1, "rt_priority": args.rt_priority}
    chrt = ["chrt", "-f", str(args.rt_priority)] if args.rt_priority > 0 else []
    domain = 40 + os.getpid() % 50
    lab = None
    if link == "loopback":
        xml = os.path.join(ROOT, "config", "cyclonedds_local.xml")
        env = dict(os.environ, CYCLONEDDS_URI="file://" + xml)

        def start(side, argv, log):
            return subprocess.Popen([*chrt, *argv], stdout=open(log, "w"),
                                    stderr=subprocess.STDOUT, env=env)
    else:
        xml = netlab.cyclone_xml(os.path.join(ROOT, "docker", "cyclonedds.xml"),
                                 os.path.join(d, "cyclonedds.xml"))
        env = dict(os.environ, CYCLONEDDS_URI="file://" + xml)
        lab = netlab.NetLab(f"lat{os.getpid() % 1000}", log_dir=d,
                            rt_priority=args.rt_priority).__enter__()

        def start(side, argv, log):
            return lab.popen(side, argv, log, env)
    try:
        res["cyclone_config"] = xml
        dur = str(int(args.duration) + 1)
        run_pair(start, ["ddsperf", "-D", dur, "-i", str(domain), "ping", "1000Hz", "size", "300"],
                 ["ddsperf", "-D", str(int(dur) + 3), "-i", str(domain), "pong"],
                 [os.path.join(d, "ddsperf_ping.log"), os.path.join(d, "ddsperf_pong.log")],
                 args.duration + 30)
        with open(os.path.join(d, "ddsperf_ping.log")) as f:
            res["ddsperf_rtt_us"] = ddsperf_rtt(f.readlines())
        b = args.build_dir
        rec = os.path.join(d, "run")
        rc = run_pair(start, [f"{b}/sim_server/sim_server", "--scenario", "trot", "--duration",
                              str(args.duration), "--mode", "lockstep", "--domain", str(domain),
                              "--namespace", "lat", "--record", rec],
                      [f"{b}/estimator_service/estimator_service", "--domain", str(domain),
                       "--namespace", "lat", "--stats-period", "0",
                       # as ddsperf: SCHED_FIFO only with --rt-priority (the service's own
                       # default is 20)
                       "--rt-priority", str(args.rt_priority)],
                      [os.path.join(d, "sim_server.log"), os.path.join(d, "estimator.log")],
                      60 * args.duration + 60)
        if rc != 0:
            res["error"] = f"sim_server exit {rc}"
            return res
        with open(os.path.join(rec, "summary.json")) as f:
            s = json.load(f)
        res["e2e_us"] = s["e2e_latency_us"]
        res["compute_us"] = s["estimator_compute_us"]
        res["breakdown_us"] = s.get("latency_breakdown_us", {})
        with open(os.path.join(d, "estimator.log")) as f:
            m = re.search(r"taken here p50 ([\d.]+) us, p99 ([\d.]+) us, max ([\d.]+) us",
                          f.read())
        if m:
            res["breakdown_us"]["sample_transit"] = {"p50": float(m.group(1)),
                                                     "p99": float(m.group(2)),
                                                     "max": float(m.group(3))}
        rtt = res["ddsperf_rtt_us"]
        if rtt:
            res["target_p50_us"] = 1.15 * (rtt["p50"] + res["compute_us"]["p50"])
            res["target_p99_us"] = 1.5 * (rtt["p99"] + res["compute_us"]["p99"])
            res["p50_met"] = res["e2e_us"]["p50"] <= res["target_p50_us"]
            res["p99_met"] = res["e2e_us"]["p99"] <= res["target_p99_us"]
    finally:
        if lab is not None:
            lab.close()
    return res


def markdown(rows):
    L = ["| link | ddsperf RTT p50 / p99 | compute p50 / p99 | e2e p50 / p99 / max | target p50 "
         "/ p99 (met) | sample write | sample transit p50 / p99 | answered round trip p50 / p99 | "
         "sim wake p50 / p99 |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r or not r.get("ddsperf_rtt_us"):
            L.append(f"| {r['link']} | {r.get('error', 'ddsperf gave no figures')} |" + " |" * 7)
            continue
        t, c, e, b = r["ddsperf_rtt_us"], r["compute_us"], r["e2e_us"], r["breakdown_us"]

        def pp(x):
            return f"{x['p50']:.0f} / {x['p99']:.0f}" if x else "n/a"
        L.append(f"| {r['link']} | {pp(t)} us | {pp(c)} us | {e['p50']:.0f} / {e['p99']:.0f} / "
                 f"{e['max']:.0f} us | {r['target_p50_us']:.0f} / {r['target_p99_us']:.0f} us "
                 f"({'yes' if r['p50_met'] else 'no'} / {'yes' if r['p99_met'] else 'no'}) | "
                 f"{pp(b.get('sample_write'))} us | {pp(b.get('sample_transit'))} us | "
                 f"{pp(b.get('answered_round_trip'))} us | {pp(b.get('sim_wake'))} us |")
    L.append("\nRTT: ddsperf ping/pong 1000 Hz, 300 B, its one-way figure doubled. e2e: "
             "sim_server lockstep trot, sample published -> estimate received. Sample transit "
             "(written -> taken by the estimator) includes the estimator's wake-up and take; the "
             "answered round trip runs from the write of the copy answered to the estimate's "
             "arrival (both transits, wake-up and compute). Transit figures compare wall clocks "
             "of one machine.")
    spread = {}
    for r in rows:
        if "error" not in r and r.get("ddsperf_rtt_us"):
            spread.setdefault(r["link"], []).append(
                r["e2e_us"]["p50"] / (r["ddsperf_rtt_us"]["p50"] + r["compute_us"]["p50"]))
    if any(len(v) > 1 for v in spread.values()):
        L.append("\n| link | runs | e2e p50 / (RTT p50 + compute p50): median (min - max) | p50 "
                 "target met |\n|---|---|---|---|")
        for link, v in spread.items():
            v = sorted(v)
            L.append(f"| {link} | {len(v)} | {v[len(v) // 2]:.2f} ({v[0]:.2f} - {v[-1]:.2f}) | "
                     f"{sum(x <= 1.15 for x in v)} of {len(v)} |")
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--links", default="loopback,veth")
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--rt-priority", type=int, default=0)
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default="")
    a = ap.parse_args()
    links = [x for x in a.links.split(",") if x]
    if any(x not in ("loopback", "veth") for x in links):
        ap.error("--links: loopback and/or veth")
    if "veth" in links and netlab.why_not_available():
        print(f"veth skipped: {netlab.why_not_available()}")
        links.remove("veth")
    out = a.out or tempfile.mkdtemp(prefix="legwheel_latency_")
    if a.repeat < 1:
        ap.error("--repeat must be >= 1")
    rows = [measure(a, link, out, i) for i in range(a.repeat) for link in links]
    with open(os.path.join(out, "latency.json"), "w") as f:
        json.dump(rows, f, indent=2)
    md = markdown(rows)
    with open(os.path.join(out, "latency.md"), "w") as f:
        f.write(md)
    print(md)
    print(f"results in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
