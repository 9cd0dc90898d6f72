"""Detection figures over parts of a run: the transition windows sim_server lists in
summary.json ("windows", e.g. a transformation) against the steady parts, and the true
lift-offs with the delay at which the estimate follows them. Same definitions as the C++
metrics (evaluation/): a leg is right when its estimated state equals the truth; single-leg
accuracy is the mean over legs, overall the fraction of samples with all four legs right;
contact RMS over the samples where truth and estimate both say stance (hip-frame x, z)."""
import numpy as np

LEGS = ["LF", "RF", "RH", "LH"]


def _aligned(truth, est):
    n = min(len(truth["seq"]), len(est["seq"]))
    return {k: v[:n] for k, v in truth.items()}, {k: v[:n] for k, v in est.items()}


def figures(truth, est, mask):
    """single-leg / overall accuracy and contact RMS over the samples where mask is True."""
    if not mask.any():
        return {"samples": 0, "single_leg_accuracy": None, "overall_accuracy": None,
                "contact_rms_m": None}
    right, sq, both = [], [], 0
    for leg in LEGS:
        t = truth[f"{leg}_contact"][mask] > 0.5
        e = est[f"{leg}_state"][mask] == 1
        right.append(t == e)
        b = t & e
        both += int(b.sum())
        dx = truth[f"{leg}_p_contact_H_x"][mask][b] - est[f"{leg}_p_contact_H_x"][mask][b]
        dz = truth[f"{leg}_p_contact_H_z"][mask][b] - est[f"{leg}_p_contact_H_z"][mask][b]
        sq.append(dx * dx + dz * dz)
    right = np.array(right)
    sq = np.concatenate(sq)
    return {"samples": int(mask.sum()),
            "single_leg_accuracy": float(right.mean()),
            "overall_accuracy": float(right.all(axis=0).mean()),
            "contact_rms_m": float(np.sqrt(sq.mean())) if sq.size else None}


def window_figures(truth, est, windows, settle_s):
    """Figures inside each listed window, inside all of them, and in the steady rest (after
    settle_s, outside every window)."""
    truth, est = _aligned(truth, est)
    t = truth["stamp_s"]
    inside = np.zeros(len(t), dtype=bool)
    out = {}
    for w in windows:
        m = (t >= w["t_begin_s"]) & (t <= w["t_end_s"])
        inside |= m
        out[w["name"]] = dict(figures(truth, est, m), t_begin_s=w["t_begin_s"],
                              t_end_s=w["t_end_s"])
    out["all_windows"] = figures(truth, est, inside)
    out["steady"] = figures(truth, est, (~inside) & (t >= settle_s))
    return out


def liftoff_delays(truth, est, settle_s, max_delay_s=0.03, min_airborne_s=0.03,
                   min_stance_s=0.03, min_stance_force_n=1.0):
    """Every true lift-off after settle_s (stance -> swing) that ends a stance and after which
    the leg stays off the ground, and the delay until the estimate of that leg is swing (0 when
    it already was); detected when within max_delay_s.
    - Off the ground: no truth contact (normal force at most truth.contact_threshold_n, 1 N)
      for at least min_airborne_s. Shorter flights (contact chatter at edges, a few ms) are
      counted apart (shorter_liftoffs): a detection within max_delay_s of one would often come
      after its touchdown, and they cost accuracy in the sample figures anyway.
    - Ending a stance, the same rule the other way: over the min_stance_s before the lift-off
      the wheel's normal force averages at least min_stance_force_n (shipped 1 N, the truth's
      contact threshold: the wheel carried it on average for that long). A touch of a few ms in
      the middle of a flight (a wheel grazing the ground: mean 0.2-0.8 N over the 30 ms before,
      peaks of 1.3-5 N, on wheel_lift and wheel_obstacles) ends no stance, and no detector can
      be asked to see its end; those are counted apart (no_stance_liftoffs). min_stance_s = 0
      turns the rule off (every lift-off followed by min_airborne_s off the ground counts, as
      before 22 Dec 2026).
    The stance rule's count is the figure; callers report the count without it beside
    (liftoff_counts)."""
    truth, est = _aligned(truth, est)
    t = truth["stamp_s"]
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1e-3
    n_stance = int(round(min_stance_s / dt)) if min_stance_s > 0 else 0
    delays, short, no_stance = [], 0, 0
    for leg in LEGS:
        c = truth[f"{leg}_contact"] > 0.5
        fn = truth[f"{leg}_normal_force_n"]
        e = est[f"{leg}_state"] == 1
        downs = np.where(~c[:-1] & c[1:])[0] + 1
        for i in np.where(c[:-1] & ~c[1:])[0] + 1:
            if t[i] < settle_s:
                continue
            later = downs[downs > i]
            t_down = t[later[0]] if later.size else t[-1]
            if t_down - t[i] < min_airborne_s - 1e-9:
                short += 1
                continue
            if n_stance > 0 and fn[max(0, i - n_stance):i].mean() < min_stance_force_n:
                no_stance += 1
                continue
            j = i
            while j < len(t) and e[j] and t[j] - t[i] <= max_delay_s + 1e-9:
                j += 1
            delays.append(float(t[j] - t[i]) if j < len(t) and not e[j] else None)
    det = [d for d in delays if d is not None and d <= max_delay_s + 1e-9]
    return {"true_liftoffs": len(delays), "min_airborne_s": min_airborne_s,
            "shorter_liftoffs": short, "min_stance_s": min_stance_s,
            "min_stance_force_n": min_stance_force_n, "no_stance_liftoffs": no_stance,
            "detected_within_s": max_delay_s, "detected": len(det),
            "mean_delay_ms": 1000.0 * float(np.mean(det)) if det else None,
            "max_delay_ms": 1000.0 * float(np.max(det)) if det else None}


def liftoff_counts(truth, est, settle_s):
    """liftoff_delays with the stance rule (the figure) and, under "without_stance_rule", the
    same count without it (min_stance_s = 0), so that both are reported."""
    out = liftoff_delays(truth, est, settle_s)
    out["without_stance_rule"] = liftoff_delays(truth, est, settle_s, min_stance_s=0.0)
    return out
