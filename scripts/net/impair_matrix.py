#!/usr/bin/python3
"""impair_matrix: sim_server and estimator_service on two "hosts" (network namespaces) over an
impaired link, for every case x clock mode, and a table of what the controller would get.

    impair_matrix.py [--cases veth,delay1,delay5,loss1,loss10,outage2] [--modes lockstep,realtime]
                     [--duration 10] [--out DIR] [--build-dir build] [--check-replay]
                     [--cyclone-base docker/cyclonedds.xml] [--max-wall-ratio R]
                     [--max-recovery-ms M] [--max-recovery-share S] [--rt-priority P]
                     [--rt-roles sim,est,link]

Cases: veth (plain veth pair); the others run through link_emulator (TUN, no netem): delay1
(1 ms each way), delay5 (5 +- 1 ms), loss1 / loss10 (1 % / 10 % of packets each way), outage2
(link down for 2 s, 3 s into the run). Writes DIR/matrix.md and DIR/matrix.json: wall time of
the DDS loop, e2e latency, deadline misses, samples never answered, observer resets, stale
estimates, and the accuracy of the controller's view (estimate_score); for lockstep also where
each sample's time went (sim_server's lockstep_timing.csv): loss recovery (first write to the
write of the copy that was answered, less the simulator's own delays) and the answered copy's
round trip (transit, the estimator's work, and any stall of a process). --check-replay: every
lockstep run must answer every sample and equal the offline replay (by seq). --max-wall-ratio:
lockstep runs of a loss case must finish within R x the veth run's loop wall time;
--max-recovery-ms: no lockstep sample's loss recovery may exceed M ms (a stall of a process on
this shared machine is not loss recovery and is reported apart); --rt-priority P (default 20;
0: normal scheduling) runs sim_server and estimator_service with SCHED_FIFO priority P (their
own --rt-priority, which their DDS threads inherit) and the link emulator under chrt -f P, as
on a robot, where the estimator and the clock do not wait behind other work; where SCHED_FIFO
is not allowed (not root, no CAP_SYS_NICE) it says so and runs with normal scheduling.
--rt-roles picks which of sim, est, link get the priority (to find out whose wake-ups make
the latency); --max-recovery-share: the loss
recovery of a lockstep loss run may add up to at most S x the veth run's loop wall time (the
wall-time target without the machine's stalls: S = 1 is "at most 2 x"). Exit 77 when namespaces are
not available here (the reason is printed), 1 when a check fails.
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
sys.path.insert(0, os.path.join(ROOT, "scripts", "report"))

import netlab  # noqa: E402

CASES = {
    "veth": {},
    "delay1": {"delay_ms": 1.0},
    "delay5": {"delay_ms": 5.0, "jitter_ms": 1.0},
    "loss1": {"loss": 0.01},
    "loss10": {"loss": 0.10},
    "outage2": {"outage_s": 2.0, "outage_at_s": 3.0},
}
DOMAIN = 7
NS = "net"


def estimator_counters(log_text):
    """The numbers of estimator_service's shutdown line."""
    m = re.search(r"shutting down: (.*)", log_text)
    if not m:
        return {}
    line = m.group(1)
    keys = {"resets": r"observer resets (\d+)", "gaps_bridged": r"gaps bridged (\d+)",
            "superseded": r"superseded \(stepped, not answered\) (\d+)",
            "backlog_dropped": r"stale backlogs dropped \d+ \((\d+) samples\)",
            "seq_gaps": r"seq gaps (\d+)", "samples_missing": r"samples missing (\d+)",
            "outages": r"outages (\d+)", "restarts": r"simulator restarts (\d+)",
            "backlog_drops": r"stale backlogs dropped (\d+)"}
    out = {}
    for k, rx in keys.items():
        mm = re.search(rx, line)
        out[k] = int(mm.group(1)) if mm else None
    return out


def lockstep_recovery_total_s(path):
    """Sum of the per-sample loss recovery of a lockstep run (lockstep_timing.csv), s."""
    total = 0.0
    with open(path) as f:
        col = f.readline().strip().split(",").index("loss_recovery_us")
        for line in f:
            total += float(line.split(",")[col])
    return total * 1e-6


def targets(rows):
    """The realtime targets: 10 % loss within 3 points of the loss-free run (controller view,
    single-leg) with no observer reset caused by a lost sample; 5 ms link: e2e p99 within
    2 x (2 x 5 ms + compute p50), and the estimates older than the stale limit (the simulator
    marks every one kEstimateStale, so a controller skips them) counted, with the oldest."""
    by = {(r["case"], r["mode"]): r for r in rows if r.get("sim_exit") == 0}
    out = {}
    base, loss = by.get(("veth", "realtime")), by.get(("loss10", "realtime"))
    if base and loss and "controller_view" in base and "controller_view" in loss:
        d = 100 * (loss["controller_view"]["single_leg_accuracy"] -
                   base["controller_view"]["single_leg_accuracy"])
        est = loss["estimator"] or {}
        resets = est.get("resets")
        # Resets that a lost sample caused: gaps too long to bridge, not stale backlogs dropped
        # (the estimator starved) nor restarts.
        by_loss = (None if resets is None else
                   resets - (est.get("backlog_drops") or 0) - (est.get("restarts") or 0))
        out["loss10_realtime"] = {"single_leg_change_points": d, "observer_resets": resets,
                                  "resets_from_lost_samples": by_loss,
                                  "gaps_bridged": est.get("gaps_bridged"),
                                  "met": d >= -3.0 and by_loss == 0}
    d5 = by.get(("delay5", "realtime"))
    if d5:
        bound_us = 2 * (2 * 5000.0 + d5["compute_us"]["p50"])
        out["delay5_realtime"] = {"e2e_p99_us": d5["e2e_latency_us"]["p99"], "bound_us": bound_us,
                                  "e2e_max_us": d5["e2e_latency_us"]["max"],
                                  "stale_limit_us": 1e6 * (d5.get("max_estimate_age_s") or 0.02),
                                  "estimates_stale": d5["estimates_stale"],
                                  "met": d5["e2e_latency_us"]["p99"] <= bound_us}
    return out


def run_one(args, bins, case, mode, work):
    params = dict(CASES[case])
    outage_at = params.pop("outage_at_s", None)
    emulated = case != "veth"
    tag = f"{case[:5]}{mode[0]}{os.getpid() % 1000}"
    rec = os.path.join(work, f"{case}_{mode}")
    os.makedirs(rec, exist_ok=True)
    xml = netlab.cyclone_xml(args.cyclone_base, os.path.join(rec, "cyclonedds.xml"))
    env = dict(os.environ, CYCLONEDDS_URI="file://" + xml)
    row = {"case": case, "mode": mode}
    prio = {role: (args.rt_priority if role in args.rt_roles else 0)
            for role in ("sim", "est", "link")}
    row["rt_priority"] = prio
    with netlab.NetLab(tag, emulator=bins["link_emulator"] if emulated else None,
                       log_dir=rec, rt_priority=prio["link"], rt_children=False, **params) as lab:
        est = lab.popen("est", [bins["estimator_service"], "--domain", str(DOMAIN), "--namespace",
                                NS, "--robot", args.robot, "--config", args.estimator_config,
                                "--stats-period", "0", "--rt-priority", str(prio["est"])],
                        os.path.join(rec, "estimator.log"), env)
        sim_cmd = [bins["sim_server"], "--scenario", "trot", "--duration", str(args.duration),
                   "--mode", mode, "--domain", str(DOMAIN), "--namespace", NS, "--record", rec,
                   "--connect-timeout", "30", "--estimate-timeout", "10",
                   "--rt-priority", str(prio["sim"])]
        t0 = time.time()
        sim = lab.popen("sim", sim_cmd, os.path.join(rec, "sim_server.log"), env)
        if outage_at is not None:
            time.sleep(outage_at)
            lab.outage()
        try:
            rc = sim.wait(timeout=max(120.0, 60.0 * args.duration))
        except subprocess.TimeoutExpired:
            sim.kill()
            rc = -999
        row["process_wall_s"] = round(time.time() - t0, 2)
        est.send_signal(signal.SIGINT)
        try:
            est.wait(timeout=10)
        except subprocess.TimeoutExpired:
            est.kill()
    row["sim_exit"] = rc
    with open(os.path.join(rec, "estimator.log")) as f:
        est_log = f.read()
    row["estimator"] = estimator_counters(est_log)
    m = re.search(r"taken here p50 ([\d.]+) us, p99 ([\d.]+) us, max ([\d.]+) us", est_log)
    if m:  # sample written by the simulator -> taken by the estimator (link + wake-up)
        row["sample_transit_us"] = {"p50": float(m.group(1)), "p99": float(m.group(2)),
                                    "max": float(m.group(3))}
    if emulated and os.path.exists(lab.emu_log):
        late = re.findall(r"(a->b|b->a) .*released late by p50 ([\d.]+) ms, p99 ([\d.]+) ms, "
                          r"max ([\d.]+) ms", open(lab.emu_log).read())
        # a->b: sim -> estimator; b->a: estimator -> sim. The emulator's own wake-up delay.
        row["emulator_late_ms"] = {d: {"p50": float(a), "p99": float(b), "max": float(c)}
                                   for d, a, b, c in late}
    if rc != 0:
        with open(os.path.join(rec, "sim_server.log")) as f:
            row["error"] = f.read()[-600:]
        return row, rec
    with open(os.path.join(rec, "summary.json")) as f:
        summ = json.load(f)
    dds = summ["dds"]
    row["samples"] = summ["samples"]
    row["loop_wall_s"] = dds.get("run_wall_s")
    row["e2e_latency_us"] = summ["e2e_latency_us"]
    row["compute_us"] = summ["estimator_compute_us"]
    row["max_estimate_age_s"] = dds.get("max_estimate_age_s")
    row["sim_priority_applied"] = dds.get("realtime_priority_applied")
    for k in ("deadline_misses", "estimates_received", "estimates_stale", "outages",
              "outage_max_s", "resyncs", "wall_lost_s", "samples_resent", "handshake_s"):
        row[k] = dds.get(k)
    if "lockstep" in summ:
        row["lockstep"] = summ["lockstep"]
        row["answered_round_trip_us"] = summ["latency_breakdown_us"]["answered_round_trip"]
        row["lockstep"]["loss_recovery_total_s"] = lockstep_recovery_total_s(
            os.path.join(rec, "lockstep_timing.csv"))
    sc = subprocess.run([bins["estimate_score"], rec, "--settle", "2"], capture_output=True,
                        text=True)
    if sc.returncode == 0:
        with open(os.path.join(rec, "dds_metrics.json")) as f:
            m = json.load(f)
        row["seqs_answered"] = m["seqs_answered"]
        row["lost_samples"] = summ["samples"] - m["seqs_answered"]
        for way in ("answered", "controller_view"):
            row[way] = {k: m[way][k] for k in ("single_leg_accuracy", "overall_accuracy",
                                               "coverage")}
    else:
        row["score_error"] = sc.stderr[-400:]
    if args.check_replay and mode == "lockstep":
        rep = subprocess.run([bins["estimator_replay"], rec, "--prefix", "replay_", "--robot",
                              args.robot, "--config", args.estimator_config],
                             capture_output=True, text=True)
        if rep.returncode == 0:
            import plots  # noqa: E402 - numpy, only when checking
            import report  # noqa: E402
            row["dds_vs_replay"] = report.dds_equals_replay(
                plots.load_csv(os.path.join(rec, "estimates.csv")),
                plots.load_csv(os.path.join(rec, "replay_estimates.csv")))
        else:
            row["dds_vs_replay"] = {"error": rep.stderr[-400:]}
    return row, rec


def fmt(v, spec):
    return "n/a" if v is None else format(v, spec)


def markdown(rows, duration):
    L = [f"# Two hosts over an impaired link: trot {duration:g} s\n",
         "| link | mode | loop wall s | e2e p50 / p99 / max ms | deadline misses | lost samples | "
         "observer resets | stale | outages (max s) | controller view single-leg / overall "
         "(coverage) | answered single-leg / overall (coverage) | lockstep loss recovery p99 / "
         "max / total | slowest answered round trip ms | sample transit p50 / p99 ms | "
         "emulator late p99 sim->est / est->sim ms |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r.get("sim_exit") != 0:
            L.append(f"| {r['case']} | {r['mode']} | failed (exit {r.get('sim_exit')}) |"
                     + " |" * 12)
            continue
        e = r["e2e_latency_us"]
        cv, an = r.get("controller_view", {}), r.get("answered", {})
        ls = r.get("lockstep")
        rec = (f"{ls['loss_recovery_us']['p99'] / 1e3:.1f} / {ls['loss_recovery_us']['max'] / 1e3:.1f}"
               f" ms / {ls['loss_recovery_total_s']:.2f} s" if ls else "n/a")
        rtt = f"{r['answered_round_trip_us']['max'] / 1e3:.1f}" if ls else "n/a"
        st = r.get("sample_transit_us")
        transit = f"{st['p50'] / 1e3:.2f} / {st['p99'] / 1e3:.2f}" if st else "n/a"
        el = r.get("emulator_late_ms", {})
        emu = (f"{el['a->b']['p99']:.1f} / {el['b->a']['p99']:.1f}"
               if "a->b" in el and "b->a" in el else "n/a")
        L.append(
            f"| {r['case']} | {r['mode']} | {fmt(r['loop_wall_s'], '.1f')} | "
            f"{e['p50'] / 1e3:.2f} / {e['p99'] / 1e3:.2f} / {e['max'] / 1e3:.1f} | "
            f"{r['deadline_misses']} | {r.get('lost_samples')} | "
            f"{(r['estimator'] or {}).get('resets')} | {r['estimates_stale']} | "
            f"{r['outages']} ({fmt(r['outage_max_s'], '.2f')}) | "
            f"{100 * cv.get('single_leg_accuracy', 0):.2f} / "
            f"{100 * cv.get('overall_accuracy', 0):.2f} % ({100 * cv.get('coverage', 0):.1f} %) | "
            f"{100 * an.get('single_leg_accuracy', 0):.2f} / "
            f"{100 * an.get('overall_accuracy', 0):.2f} % ({100 * an.get('coverage', 0):.1f} %) | "
            f"{rec} | {rtt} | {transit} | {emu} |")
    L.append("\nloop wall: sim_server's DDS loop (handshake to last tick); e2e: sample published "
             "to its estimate received (p99 is capped at 50 ms by the histogram, max is exact); "
             "lost: samples never answered; controller view: every sample scored against the "
             "newest estimate received before it (estimate_score), warm-up included; loss "
             "recovery: per lockstep sample, first write to the write of the copy that was "
             "answered, less the simulator's own delays; the slowest answered round trip is "
             "transit + estimator work + any stall of a process (machine load, not loss); sample "
             "transit: written by the simulator -> taken by the estimator (link + the estimator's "
             "wake-up); emulator late: how far behind its release time link_emulator sent a "
             "packet (its own wake-up delay, added to the emulated delay).")
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--modes", default="lockstep,realtime")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--out", default="")
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    ap.add_argument("--robot", default=os.path.join(ROOT, "config", "robot.yaml"))
    ap.add_argument("--estimator-config", default=os.path.join(ROOT, "config", "estimator.yaml"))
    ap.add_argument("--cyclone-base", default=os.path.join(ROOT, "docker", "cyclonedds.xml"))
    ap.add_argument("--check-replay", action="store_true")
    ap.add_argument("--max-wall-ratio", type=float, default=0.0)
    ap.add_argument("--max-recovery-ms", type=float, default=0.0)
    ap.add_argument("--max-recovery-share", type=float, default=0.0)
    ap.add_argument("--rt-priority", type=int, default=20)
    ap.add_argument("--rt-roles", default="sim,est,link")
    args = ap.parse_args()
    args.rt_roles = [r for r in args.rt_roles.split(",") if r]
    if not 0 <= args.rt_priority <= 99 or set(args.rt_roles) - {"sim", "est", "link"}:
        ap.error("--rt-priority in [0, 99]; --rt-roles a subset of sim,est,link")
    cases = [c for c in args.cases.split(",") if c]
    modes = [m for m in args.modes.split(",") if m]
    bad = [c for c in cases if c not in CASES] + [m for m in modes if m not in ("lockstep",
                                                                              "realtime")]
    if bad:
        ap.error(f"unknown case or mode {bad}; cases: {', '.join(CASES)}; modes: lockstep, "
                 "realtime")
    why = netlab.why_not_available()
    if why:
        print(f"SKIP: {why}")
        return 77
    if args.rt_priority > 0:
        probe = subprocess.run(["chrt", "-f", str(args.rt_priority), "true"], capture_output=True,
                               text=True)
        if probe.returncode != 0:
            print(f"[impair] realtime priority {args.rt_priority} not allowed here "
                  f"({probe.stderr.strip() or 'chrt failed'}; needs root or CAP_SYS_NICE): "
                  "running with normal scheduling, so the realtime figures depend on this "
                  "machine's other load", flush=True)
            args.rt_priority = 0
        else:
            print(f"[impair] SCHED_FIFO priority {args.rt_priority} for "
                  f"{', '.join(args.rt_roles) or 'none'} (--rt-priority 0: normal scheduling)",
                  flush=True)
    b = args.build_dir
    bins = {"sim_server": f"{b}/sim_server/sim_server",
            "estimator_service": f"{b}/estimator_service/estimator_service",
            "estimator_replay": f"{b}/estimator_service/estimator_replay",
            "estimate_score": f"{b}/evaluation/estimate_score",
            "link_emulator": f"{b}/tests/integration/link_emulator"}
    for name, path in bins.items():
        if not os.access(path, os.X_OK):
            print(f"FAIL: {name} not built ({path})")
            return 1
    out = args.out or tempfile.mkdtemp(prefix="legwheel_impair_")
    os.makedirs(out, exist_ok=True)
    rows, failures = [], []
    for case in cases:
        for mode in modes:
            print(f"[impair] {case} {mode} ...", flush=True)
            row, rec = run_one(args, bins, case, mode, out)
            rows.append(row)
            print(f"[impair] {case} {mode}: exit {row['sim_exit']}, loop wall "
                  f"{row.get('loop_wall_s')} s, lost {row.get('lost_samples')}, e2e "
                  f"{row.get('e2e_latency_us')}, controller view {row.get('controller_view')}",
                  flush=True)
            if row["sim_exit"] != 0:
                failures.append(f"{case} {mode}: sim_server exit {row['sim_exit']} ({rec})")
                continue
            if args.check_replay and mode == "lockstep":
                q = row.get("dds_vs_replay", {})
                if (q.get("max_abs_difference", 1.0) > 1e-9 or q.get("missing_seqs", 1) != 0
                        or q.get("matched_by_seq") != row["samples"]):
                    failures.append(f"{case} lockstep: not every sample answered and equal to the "
                                    f"replay: {q} ({rec})")
    base = {r["mode"]: r for r in rows if r["case"] == "veth" and r.get("sim_exit") == 0}
    for r in rows:
        if r.get("sim_exit") != 0 or r["mode"] != "lockstep" or not r["case"].startswith("loss"):
            continue
        if "lockstep" in base:
            r["wall_ratio_to_veth"] = r["loop_wall_s"] / base["lockstep"]["loop_wall_s"]
        if args.max_wall_ratio > 0 and "lockstep" in base:
            ratio = r["wall_ratio_to_veth"]
            if ratio > args.max_wall_ratio:
                failures.append(f"{r['case']} lockstep: loop wall {r['loop_wall_s']:.1f} s is "
                                f"{ratio:.2f} x the veth run (limit {args.max_wall_ratio:g} x)")
        if args.max_recovery_share > 0 and "lockstep" in base:
            share = r["lockstep"]["loss_recovery_total_s"] / base["lockstep"]["loop_wall_s"]
            r["recovery_share_of_veth_wall"] = share
            if share > args.max_recovery_share:
                failures.append(f"{r['case']} lockstep: loss recovery added "
                                f"{r['lockstep']['loss_recovery_total_s']:.2f} s, {share:.2f} x "
                                f"the veth run's loop wall time (limit "
                                f"{args.max_recovery_share:g} x)")
        worst = r["lockstep"]["loss_recovery_us"]["max"]
        if args.max_recovery_ms > 0 and worst > 1e3 * args.max_recovery_ms:
            failures.append(f"{r['case']} lockstep: a sample's loss recovery took "
                            f"{worst / 1e3:.1f} ms (limit {args.max_recovery_ms:g} ms)")
    tg = targets(rows)
    with open(os.path.join(out, "matrix.json"), "w") as f:
        json.dump({"duration_s": args.duration, "cyclone_base": args.cyclone_base,
                   "rt_priority": args.rt_priority, "rt_roles": args.rt_roles,
                   "load_average": os.getloadavg(),
                   "rows": rows, "targets": tg}, f, indent=2)
    with open(os.path.join(out, "matrix.md"), "w") as f:
        f.write(markdown(rows, args.duration))
        la = os.getloadavg()
        f.write(f"\nscheduling: {'SCHED_FIFO ' + str(args.rt_priority) + ' for ' + ','.join(args.rt_roles) if args.rt_priority > 0 else 'normal (no realtime priority)'}; "
                f"load average at the end {la[0]:.1f} / {la[1]:.1f} / {la[2]:.1f}\n")
        for name, t in tg.items():
            f.write(f"\n{name}: {json.dumps(t)}\n")
    print(open(os.path.join(out, "matrix.md")).read())
    for x in failures:
        print("FAIL:", x)
    if failures or args.out:
        print(f"results in {out}")
    else:  # a temporary folder: keep only the tables
        import shutil
        keep = os.path.join(tempfile.gettempdir(), f"impair_matrix_{os.getpid()}.md")
        shutil.copy(os.path.join(out, "matrix.md"), keep)
        shutil.rmtree(out, ignore_errors=True)
        print(f"table kept in {keep}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
