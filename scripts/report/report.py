"""Writes the evaluation report (report.md, summary.json, plots) from the scenario folders of an
`evaluate` run. Every figure comes from the files of that run: sim_server's summary.json and
CSV recordings, the DDS estimates (estimates.csv), and the offline replay's metrics
(estimator_metrics.json, computed by the C++ evaluation library)."""
import datetime
import json
import os
import subprocess

import numpy as np
import yaml

import plots
import replay_page
import windows as win

# Paper Table II (single-leg average, overall) and Sec. IV-C contact point RMS.
PAPER = {"walk": (0.9916, 0.9676), "hybrid": (0.9504, 0.8028), "trot": (0.9730, 0.8920),
         "climb": (0.9260, 0.7924),
         "climb_toe": (0.9260, 0.7924)}  # the toe climb is compared with the same row
PAPER_TROT_RMS_M = 0.0173
TARGET_TROT_RMS_M = 0.010
# The robot's own moves (final detector): single-leg, overall, contact RMS (climb: the
# targets of the paper's rim-on-edge climb); the transform's
# transition windows separately; wheel over obstacles: true lift-offs detected within 30 ms.
MOVE_TARGETS = {"climb": (0.95, 0.85, 0.015), "transform": (0.97, 0.90, 0.012),
                "wheel_obstacles": (0.97, 0.90, None)}
TRANSITION_TARGETS = (0.90, 0.75)
MIN_LIFTOFFS = 20
SETTLE_S = 2.0
# EstimateStatus bit the simulator sets on an estimate that arrived too late (types.hpp).
ESTIMATE_STALE_BIT = 1 << 4


def _load_json(path):
    with open(path) as f:
        return json.load(f)


def _pct(x):
    return "n/a" if x is None else f"{100.0 * x:.2f} %"


def _mm(x):
    return "n/a" if x is None else f"{1000.0 * x:.1f} mm"


def _git_commit(root):
    try:
        return subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except Exception:  # noqa: BLE001 - a report outside a checkout has no commit
        return "unknown"


def _stats(values):
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return {"count": 0, "p50": 0.0, "p99": 0.0, "max": 0.0}
    return {"count": int(v.size), "p50": float(np.percentile(v, 50)),
            "p99": float(np.percentile(v, 99)), "max": float(v.max())}


def dds_equals_replay(dds, replay):
    """Compares the DDS estimates with the offline replay sample by sample, matched by seq
    (not by row: a realtime run may lack some seqs or hold a seq twice). Returns the largest
    absolute difference over every numeric column except the compute time and the status bits
    the transport adds (stale), and how many seqs were answered, missing or repeated."""
    rseq = replay["seq"].astype(np.int64)
    dseq = dds["seq"].astype(np.int64)
    row_of = {int(s): i for i, s in enumerate(rseq)}
    uniq, first = np.unique(dseq, return_index=True)
    rows = np.array([row_of.get(int(s), -1) for s in uniq], dtype=np.int64)
    known = rows >= 0
    d_idx, r_idx = first[known], rows[known]
    worst = 0.0
    for name, col in replay.items():
        if name in ("compute_time_us", "status") or name not in dds or d_idx.size == 0:
            continue
        diff = np.abs(dds[name][d_idx] - col[r_idx])
        worst = max(worst, float(np.nanmax(diff)))
    if "status" in dds and d_idx.size:
        mask = ~np.int64(ESTIMATE_STALE_BIT)
        ds = dds["status"][d_idx].astype(np.int64) & mask
        rs = replay["status"][r_idx].astype(np.int64) & mask
        worst = max(worst, float(np.max(np.abs(ds - rs))))
    return {"dds_estimates": int(len(dseq)), "replay_estimates": int(len(rseq)),
            "matched_by_seq": int(d_idx.size), "missing_seqs": int(len(rseq) - d_idx.size),
            "repeated_seqs": int(len(dseq) - len(uniq)), "unknown_seqs": int((~known).sum()),
            "max_abs_difference": worst}


def scenario_figures(name, folder, out_dir, model_info, robot_yaml, thresholds, period_hint):
    """Makes the plots of one scenario; returns their file names (relative to out_dir)."""
    truth = plots.load_csv(os.path.join(folder, "truth.csv"))
    dds = plots.load_csv(os.path.join(folder, "estimates.csv"))
    paper = plots.load_csv(os.path.join(folder, "replay_estimates_paper.csv"))
    n = min(len(truth["seq"]), len(dds["seq"]), len(paper["seq"]))
    truth = {k: v[:n] for k, v in truth.items()}
    dds = {k: v[:n] for k, v in dds.items()}
    paper = {k: v[:n] for k, v in paper.items()}
    t0 = 3.0
    window = (t0, t0 + max(2.0, 3.0 * period_hint))
    files = {}
    files["fig6_final"] = f"fig6_{name}_final.png"
    plots.plot_detection(truth, dds, thresholds["final"], os.path.join(out_dir, files["fig6_final"]),
                         f"{name}: final detector (over DDS), {window[0]:.1f}-{window[1]:.1f} s",
                         t_window=window)
    files["fig6_paper"] = f"fig6_{name}_paper.png"
    plots.plot_detection(truth, paper, thresholds, os.path.join(out_dir, files["fig6_paper"]),
                         f"{name}: paper threshold detector (eq. 12), {window[0]:.1f}-{window[1]:.1f} s",
                         t_window=window)
    files["fig7"] = f"fig7_{name}.png"
    picks = plots.transition_samples(truth, count=3, settle_s=t0)
    plots.plot_localisation(truth, dds, picks, model_info, robot_yaml,
                            os.path.join(out_dir, files["fig7"]),
                            f"{name}: true (green) and estimated (red) contact points, "
                            f"estimated force (arrow)")
    files["point_error"] = f"point_error_{name}.png"
    plots.plot_contact_error(truth, dds, os.path.join(out_dir, files["point_error"]),
                             f"{name}: contact point error, samples where truth and estimate "
                             f"say stance")
    return files


def write_report(out_dir, folders, model_info, robot_yaml, estimator_yaml, seed):
    """Writes report.md and summary.json into out_dir; returns the report path."""
    with open(estimator_yaml) as f:
        ecfg = yaml.safe_load(f)
    det = ecfg.get("detector", {})
    thresholds = {"tau_beta_nm": float(det.get("eps_tau_beta_nm", 0.0)),
                  "f_rm_n": float(det.get("eps_force_n", 0.0))}
    # The final detector may have its own thresholds (0 = the paper's) on a faster channel.
    thresholds["final"] = {
        "tau_beta_nm": float(det.get("final_eps_tau_beta_nm", 0.0)) or thresholds["tau_beta_nm"],
        "f_rm_n": float(det.get("final_eps_force_n", 0.0)) or thresholds["f_rm_n"]}
    thresholds["final_cutoff_hz"] = float(ecfg.get("observer", {}).get("detector_cutoff_hz", 0.0)
                                          or ecfg.get("observer", {}).get("cutoff_hz", 0.0))
    thresholds["cutoff_hz"] = float(ecfg.get("observer", {}).get("cutoff_hz", 0.0))
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    summary = {"generated": datetime.datetime.now().isoformat(timespec="seconds"),
               "commit": _git_commit(root), "seed": seed, "scenarios": {}}
    rows, figures = {}, {}
    for name, folder in folders.items():
        sim = _load_json(os.path.join(folder, "summary.json"))
        met = _load_json(os.path.join(folder, "estimator_metrics.json"))
        dds = plots.load_csv(os.path.join(folder, "estimates.csv"))
        replay = plots.load_csv(os.path.join(folder, "replay_estimates.csv"))
        eq = dds_equals_replay(dds, replay)
        dds_path = os.path.join(folder, "dds_metrics.json")
        scored = _load_json(dds_path) if os.path.exists(dds_path) else None
        compute = _stats(dds["compute_time_us"])
        entry = {"sim": {k: sim.get(k) for k in (
                     "duration_s", "samples", "realtime_factor", "max_loop_closure_error_m",
                     "commanded_speed_mps", "mean_forward_speed_mps", "fell", "steps_climbed",
                     "stance_fraction", "segment_fraction")},
                 "e2e_latency_us": sim.get("e2e_latency_us"),
                 "estimator_compute_us": compute,
                 "dds_vs_replay": eq,
                 "dds_scored": None if scored is None else {
                     way: {k: scored[way][k] for k in ("single_leg_accuracy", "overall_accuracy",
                                                       "coverage", "samples")}
                     for way in ("answered", "controller_view")},
                 "evaluated_span_s": [met["final"]["t_begin_s"], met["final"]["t_end_s"]]}
        for detector in ("paper", "final"):
            m = met[detector]
            entry[detector] = {
                "single_leg_accuracy": m["single_leg_accuracy"],
                "overall_accuracy": m["overall_accuracy"],
                "contact_rms_m": m["point_rms_m"],
                "contact_coverage": m["point_coverage"],
                "contact_rms_misdetected_m": m["point_error_misdetected_m"]["rms"],
                "contact_rms_all_correct_m": m["point_error_all_correct_m"]["rms"],
                "precision": m["precision"], "recall": m["recall"],
                "touchdown_delay_ms": m["touchdown"]["delay_ms"],
                "liftoff_delay_ms": m["liftoff"]["delay_ms"],
                "segment_agreement": m["segment_agreement"],
            }
        if sim.get("windows"):
            truth = plots.load_csv(os.path.join(folder, "truth.csv"))
            entry["windows"] = win.window_figures(truth, dds, sim["windows"], SETTLE_S)
        if name.startswith("wheel"):
            truth = plots.load_csv(os.path.join(folder, "truth.csv"))
            entry["liftoffs"] = win.liftoff_counts(truth, dds, SETTLE_S)
        entry["warnings"] = sim.get("warnings", [])
        summary["scenarios"][name] = entry
        rows[name] = entry
        figures[name] = scenario_figures(name, folder, out_dir, model_info, robot_yaml,
                                         thresholds, _period_from_metrics(met))
    lat = [rows[n]["e2e_latency_us"] for n in rows if rows[n].get("e2e_latency_us")]
    summary["e2e_latency_us"] = lat[0] if len(lat) == 1 else {n: rows[n]["e2e_latency_us"] for n in rows}
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    path = os.path.join(out_dir, "report.md")
    with open(path, "w") as f:
        f.write(_markdown(summary, rows, figures, folders, thresholds, out_dir))
    with open(path, "a") as f:  # the 3D replay page beside the report, linked at its end
        f.write("\n".join(replay_page.write_replay_page(out_dir, folders)) + "\n")
    return path


def _period_from_metrics(met):
    return float(met.get("cycle_period_s", 0.0) or 0.5)


def _markdown(summary, rows, figures, folders, thresholds, out_dir):
    L = []
    L.append("# Contact estimation: evaluation report\n")
    L.append(f"Generated {summary['generated']} from commit `{summary['commit']}`, sensor noise "
             f"seed {summary['seed']}. sim_server and estimator_service ran as two processes "
             "over Cyclone DDS in lockstep; the paper-detector figures come from an offline "
             "replay of the same recording (the replay of the default detector is checked equal "
             "to what came over DDS). Truth: a leg is in stance when the total normal force of "
             "its rims on the terrain exceeds 1 N. Metrics exclude the first 2 s (start-up from "
             "standing) and are computed over whole gait cycles.\n")
    # Table II
    L.append("## Contact state detection (layout of paper Table II)\n")
    L.append("| gait | single-leg, paper | single-leg, ours: paper detector | single-leg, ours: final | "
             "overall, paper | overall, ours: paper detector | overall, ours: final |")
    L.append("|---|---|---|---|---|---|---|")
    missed = []
    for name, r in rows.items():
        ps, po = PAPER.get(name, (None, None))
        L.append(f"| {name} | {_pct(ps)} | {_pct(r['paper']['single_leg_accuracy'])} | "
                 f"**{_pct(r['final']['single_leg_accuracy'])}** | {_pct(po)} | "
                 f"{_pct(r['paper']['overall_accuracy'])} | **{_pct(r['final']['overall_accuracy'])}** |")
        if ps is not None:
            if r["final"]["single_leg_accuracy"] <= ps:
                missed.append(f"{name}: single-leg accuracy {_pct(r['final']['single_leg_accuracy'])} "
                              f"is not above the paper's {_pct(ps)}")
            if r["final"]["overall_accuracy"] <= po:
                missed.append(f"{name}: overall accuracy {_pct(r['final']['overall_accuracy'])} "
                              f"is not above the paper's {_pct(po)}")
    L.append("")
    L.append(f"Thresholds (one set for every gait): paper detector eps_tau = "
             f"{thresholds['tau_beta_nm']} N m, eps_F = {thresholds['f_rm_n']} N on the "
             f"{thresholds['cutoff_hz']:g} Hz observer; final detector "
             f"{thresholds['final']['tau_beta_nm']} N m / {thresholds['final']['f_rm_n']} N "
             f"(Euclidean score, HMM with hysteresis) on a {thresholds['final_cutoff_hz']:g} Hz "
             f"observer channel. The plots show the {thresholds['cutoff_hz']:g} Hz wrench. "
             "Precision / recall of stance (final): " +
             ", ".join(f"{n} {r['final']['precision']:.3f} / {r['final']['recall']:.3f}"
                       for n, r in rows.items()) + ".\n")
    # Contact point
    L.append("## Contact point\n")
    L.append("| gait | RMS, paper detector | RMS, final | coverage of true stance (final) | "
             "RMS while another leg is misdetected | segment agreement |")
    L.append("|---|---|---|---|---|---|")
    for name, r in rows.items():
        f_ = r["final"]
        L.append(f"| {name} | {_mm(r['paper']['contact_rms_m'])} | **{_mm(f_['contact_rms_m'])}** | "
                 f"{_pct(f_['contact_coverage'])} | {_mm(f_['contact_rms_misdetected_m'])} | "
                 f"{_pct(f_['segment_agreement'])} |")
    L.append("")
    L.append(f"Paper (trot): {PAPER_TROT_RMS_M * 1000:.1f} mm. Error in the leg plane (hip frame) "
             "over samples where truth and estimate both say stance.\n")
    if "trot" in rows and rows["trot"]["final"]["contact_rms_m"] > TARGET_TROT_RMS_M:
        missed.append(f"trot: contact point RMS {_mm(rows['trot']['final']['contact_rms_m'])} is "
                      f"above the 10 mm target")
    _moves_section(L, rows, missed)
    # Delays
    L.append("## Detection delays (final detector; estimated minus true edge)\n")
    L.append("| gait | touchdown mean / p90 | lift-off mean / p90 | true touchdowns matched |")
    L.append("|---|---|---|---|")
    for name, r in rows.items():
        td, lo = r["final"]["touchdown_delay_ms"], r["final"]["liftoff_delay_ms"]
        L.append(f"| {name} | {td['mean']:.1f} / {td['p90']:.1f} ms | {lo['mean']:.1f} / "
                 f"{lo['p90']:.1f} ms | {td['count']} |")
    L.append("")
    # Timing
    L.append("## Compute time and end-to-end latency\n")
    L.append("| gait | estimator step p50 / p99 / max | DDS sample-to-estimate p50 / p99 / max | "
             "seqs answered / samples | DDS = replay by seq (max abs diff) |")
    L.append("|---|---|---|---|---|")
    for name, r in rows.items():
        c, e, q = r["estimator_compute_us"], r.get("e2e_latency_us") or {}, r["dds_vs_replay"]
        L.append(f"| {name} | {c['p50']:.1f} / {c['p99']:.1f} / {c['max']:.1f} us | "
                 f"{e.get('p50', 0):.1f} / {e.get('p99', 0):.1f} / {e.get('max', 0):.1f} us | "
                 f"{q['matched_by_seq']} / {r['sim']['samples']} | {q['max_abs_difference']:.3g} |")
    L.append("")
    if any(r.get("dds_scored") for r in rows.values()):
        L.append("Scored over DDS (estimate_score, by seq, warm-up included): the answered "
                 "samples with their own estimates, and every sample with the newest estimate the "
                 "simulator had received before it (what a controller there would use).\n")
        L.append("| gait | answered: single-leg / overall (coverage) | controller's view: "
                 "single-leg / overall (coverage) |")
        L.append("|---|---|---|")
        for name, r in rows.items():
            d = r.get("dds_scored")
            if not d:
                continue
            a, c = d["answered"], d["controller_view"]
            L.append(f"| {name} | {_pct(a['single_leg_accuracy'])} / {_pct(a['overall_accuracy'])} "
                     f"({_pct(a['coverage'])}) | {_pct(c['single_leg_accuracy'])} / "
                     f"{_pct(c['overall_accuracy'])} ({_pct(c['coverage'])}) |")
        L.append("")
    # Simulation
    L.append("## The simulated runs\n")
    L.append("| gait | simulated | commanded / mean speed | fell | steps climbed | "
             "real-time factor (physics alone) | max closure error |")
    L.append("|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        s = r["sim"]
        L.append(f"| {name} | {s['duration_s']:.1f} s | {s['commanded_speed_mps']:.3f} / "
                 f"{s['mean_forward_speed_mps']:.3f} m/s | {s['fell']} | {s['steps_climbed']} | "
                 f"{s['realtime_factor']:.1f} | {1000 * s['max_loop_closure_error_m']:.3f} mm |")
    L.append("")
    # Verdict
    L.append("## Targets\n")
    if missed:
        L.append("Missed (stated plainly):\n")
        L.extend(f"- {m}" for m in missed)
    else:
        L.append("Every target of this run is met: accuracy above paper Table II on every gait "
                 "evaluated, contact point RMS in trot at most 10 mm.")
    L.append("")
    # Figures
    L.append("## Plots\n")
    for name, figs in figures.items():
        L.append(f"### {name}\n")
        L.append(f"Detection, final detector (paper Fig. 6 style): ![]({figs['fig6_final']})\n")
        L.append(f"Detection, paper detector: ![]({figs['fig6_paper']})\n")
        L.append(f"Localisation at gait transitions (paper Fig. 7 style): ![]({figs['fig7']})\n")
        L.append(f"Contact point error over time: ![]({figs['point_error']})\n")
        L.append(f"Recordings (CSV, columns in common/include/legwheel/recording.hpp): "
                 f"`{os.path.relpath(folders[name], out_dir)}/`\n")
    return "\n".join(L) + "\n"


def _moves_section(L, rows, missed):
    """The robot's own moves: targets, transition windows, lift-offs, run warnings."""
    moves = [n for n in rows if n in MOVE_TARGETS or "windows" in rows[n] or "liftoffs" in rows[n]]
    if not moves:
        return
    L.append("## The robot's own moves (final detector)\n")
    L.append("| scenario | part | samples | single-leg (target) | overall (target) | "
             "contact RMS (target) |")
    L.append("|---|---|---|---|---|---|")
    for name in moves:
        r = rows[name]
        ts, to, trms = MOVE_TARGETS.get(name, (None, None, None))
        parts = [("whole run", {"samples": None,
                                "single_leg_accuracy": r["final"]["single_leg_accuracy"],
                                "overall_accuracy": r["final"]["overall_accuracy"],
                                "contact_rms_m": r["final"]["contact_rms_m"]}, ts, to, trms)]
        for wname, w in r.get("windows", {}).items():
            if wname == "steady":
                parts.append(("steady parts", w, ts, to, trms))
            elif wname == "all_windows":
                parts.append(("all transitions", w) + TRANSITION_TARGETS + (trms,))
            else:
                parts.append((f"{wname} {w['t_begin_s']:.1f}-{w['t_end_s']:.1f} s", w) +
                             TRANSITION_TARGETS + (trms,))
        for part, f_, a, b, c in parts:
            tgt = lambda x, lim: ("" if lim is None else f" ({_pct(lim)})")
            L.append(f"| {name} | {part} | {f_['samples'] if f_['samples'] is not None else ''} | "
                     f"{_pct(f_['single_leg_accuracy'])}{tgt(0, a)} | "
                     f"{_pct(f_['overall_accuracy'])}{tgt(0, b)} | {_mm(f_['contact_rms_m'])}"
                     f"{'' if c is None else f' (<= {_mm(c)})'} |")
            for label, got, lim, above in (("single-leg", f_["single_leg_accuracy"], a, True),
                                           ("overall", f_["overall_accuracy"], b, True),
                                           ("contact RMS", f_["contact_rms_m"], c, False)):
                if lim is None or got is None:
                    continue
                if (got < lim) if above else (got > lim):
                    shown = _mm if label == "contact RMS" else _pct
                    missed.append(f"{name} ({part}): {label} {shown(got)} misses {shown(lim)}")
    L.append("")
    for name in moves:
        lo = rows[name].get("liftoffs")
        if lo is None:
            continue
        mean = "n/a" if lo["mean_delay_ms"] is None else f"{lo['mean_delay_ms']:.1f} ms"
        L.append(f"- {name}: {lo['true_liftoffs']} true lift-offs after {SETTLE_S:g} s "
                 f"(airborne >= {1000 * lo['min_airborne_s']:.0f} ms; "
                 f"{lo['shorter_liftoffs']} shorter ones not counted), "
                 f"{lo['detected']} detected within {1000 * lo['detected_within_s']:.0f} ms "
                 f"(mean delay {mean}); {lo['no_stance_liftoffs']} after no stance (mean force "
                 f"under {lo['min_stance_force_n']:g} N over the "
                 f"{1000 * lo['min_stance_s']:.0f} ms before) not counted; counting those: "
                 f"{lo['without_stance_rule']['detected']} of "
                 f"{lo['without_stance_rule']['true_liftoffs']}.")
        if name == "wheel_obstacles" and (lo["true_liftoffs"] < MIN_LIFTOFFS or
                                          lo["detected"] < lo["true_liftoffs"]):
            missed.append(f"{name}: {lo['detected']} of {lo['true_liftoffs']} true lift-offs "
                          f"detected within 30 ms (target: >= {MIN_LIFTOFFS}, all)")
    for name, r in rows.items():
        for w in r.get("warnings", []):
            L.append(f"- {name}: sim_server warns: {w}")
    L.append("")
