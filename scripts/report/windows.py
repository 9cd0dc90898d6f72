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


def liftoff_delays(truth, est, settle_s, max_delay_s=0.03, min_airborne_s=0.03):
    """Every true lift-off after settle_s (stance -> swing) after which the leg stays off the
    ground for at least min_airborne_s, and the delay until the estimate of that leg is swing
    (0 when it already was); detected when within max_delay_s. Shorter flights (contact
    chatter at edges, a few ms) are counted apart: a detection within max_delay_s of one would
    often come after its touchdown, and they cost accuracy in the sample figures anyway."""
    truth, est = _aligned(truth, est)
    t = truth["stamp_s"]
    delays, short = [], 0
    for leg in LEGS:
        c = truth[f"{leg}_contact"] > 0.5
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
            j = i
            while j < len(t) and e[j] and t[j] - t[i] <= max_delay_s + 1e-9:
                j += 1
            delays.append(float(t[j] - t[i]) if j < len(t) and not e[j] else None)
    det = [d for d in delays if d is not None and d <= max_delay_s + 1e-9]
    return {"true_liftoffs": len(delays), "min_airborne_s": min_airborne_s,
            "shorter_liftoffs": short, "detected_within_s": max_delay_s,
            "detected": len(det),
            "mean_delay_ms": 1000.0 * float(np.mean(det)) if det else None,
            "max_delay_ms": 1000.0 * float(np.max(det)) if det else None}
