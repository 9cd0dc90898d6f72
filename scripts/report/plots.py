"""Report plots in the spirit of the paper's Figs. 6 and 7, from a recording folder.

Reads the CSV recordings (sensors.csv, truth.csv, estimates.csv) written by sim_server and the
estimator; every column is documented in common/include/legwheel/recording.hpp.
"""
import json
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LEGS = ["LF", "RF", "RH", "LH"]
SEGMENTS = ["upper_L", "lower_L", "toe", "lower_R", "upper_R"]


def load_csv(path):
    """Loads a recording CSV into a dict column name -> numpy array (float)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, k] for k, name in enumerate(header)}


def _spans(mask):
    """(start, end) index pairs of the runs where mask is True."""
    m = np.concatenate([[False], mask.astype(bool), [False]])
    d = np.diff(m.astype(int))
    return list(zip(np.where(d == 1)[0], np.where(d == -1)[0]))


def plot_detection(truth, est, thresholds, out_png, title, legs=LEGS, t_window=None):
    """Fig. 6 style: per leg, tau_beta and F_Rm (or the theta-row force) against their
    thresholds, background green where the detected state is right and red where wrong, the
    true contact state as a step line."""
    t = truth["stamp_s"]
    sel = np.ones_like(t, dtype=bool)
    if t_window is not None:
        sel = (t >= t_window[0]) & (t <= t_window[1])
    fig, axes = plt.subplots(len(legs), 1, figsize=(11, 2.3 * len(legs)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, leg in zip(axes, legs):
        tt = t[sel]
        true_c = truth[f"{leg}_contact"][sel] > 0.5
        est_c = est[f"{leg}_state"][sel] == 1
        ok = true_c == est_c
        for a, b in _spans(ok):
            ax.axvspan(tt[a], tt[min(b, len(tt) - 1)], color="#c8f0c8", lw=0)
        for a, b in _spans(~ok):
            ax.axvspan(tt[a], tt[min(b, len(tt) - 1)], color="#f5b5b5", lw=0)
        tau = est[f"{leg}_tau_beta_nm"][sel]
        frm = np.where(est[f"{leg}_f_rm_valid"][sel] > 0.5, est[f"{leg}_f_rm_n"][sel], np.nan)
        ax.plot(tt, tau, color="tab:blue", lw=0.9, label=r"$\hat\tau_\beta$ [N m]")
        ax.plot(tt, frm, color="tab:orange", lw=0.9, label=r"$\hat F_{R_m}$ [N]")
        for key, color in (("tau_beta_nm", "tab:blue"), ("f_rm_n", "tab:orange")):
            if key in thresholds:
                ax.axhline(thresholds[key], color=color, ls="--", lw=0.8)
                ax.axhline(-thresholds[key], color=color, ls="--", lw=0.8)
        top = np.nanmax(np.abs(np.concatenate([tau, np.nan_to_num(frm)]))) or 1.0
        ax.step(tt, true_c * top, where="post", color="red", lw=1.0, label="true contact")
        ax.set_ylabel(leg)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8, ncol=3)
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def plot_contact_error(truth, est, out_png, title):
    """Contact point error (leg plane, m) over time for samples where truth and estimate both
    say stance, one trace per leg."""
    t = truth["stamp_s"]
    fig, ax = plt.subplots(figsize=(11, 3.2))
    for leg in LEGS:
        both = (truth[f"{leg}_contact"] > 0.5) & (est[f"{leg}_state"] == 1)
        ex = est[f"{leg}_p_contact_H_x"] - truth[f"{leg}_p_contact_H_x"]
        ez = est[f"{leg}_p_contact_H_z"] - truth[f"{leg}_p_contact_H_z"]
        err = np.where(both, np.hypot(ex, ez), np.nan)
        ax.plot(t, err * 1000.0, lw=0.7, label=leg)
    ax.set_ylabel("contact point error [mm]")
    ax.set_xlabel("time [s]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=4)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def leg_outline(model_info, robot_yaml, theta, beta):
    """Joint points and segment outlines of one leg from the C++ model (model_info --json).
    The true theta can sag a few thousandths of a degree below the wheel-mode stop (17 deg) and
    beta winds up in wheel mode: for drawing, theta is clamped to the linkage range and beta
    wrapped to (-180, 180] deg."""
    theta_deg = float(np.clip(np.degrees(theta), 17.0, 160.0))
    beta_deg = float((np.degrees(beta) + 180.0) % 360.0 - 180.0)
    out = subprocess.run([model_info, "--robot", robot_yaml, "--theta", str(theta_deg),
                          "--beta", str(beta_deg), "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def plot_localisation(truth, est, sample_indices, model_info, robot_yaml, out_png, title,
                      force_scale_m_per_n=0.002):
    """Fig. 7 style: for chosen samples, every leg's outline in its hip frame with the true
    (green) and estimated (red) contact points and the estimated contact force (red arrow)."""
    n = len(sample_indices)
    fig, axes = plt.subplots(n, 4, figsize=(12, 3.0 * n), squeeze=False)
    for row, k in enumerate(sample_indices):
        for col, leg in enumerate(LEGS):
            ax = axes[row][col]
            th, be = truth[f"theta_rad_{leg}"][k], truth[f"beta_rad_{leg}"][k]
            geo = leg_outline(model_info, robot_yaml, th, be)
            for name, pts in geo["segments"].items():
                p = np.array(pts)
                ax.plot(p[:, 0], p[:, 1], color="0.35", lw=1.5)
            for side in ("R", "L"):
                P = geo["points"][side]
                for a, b in (("A", "E"), ("D", "C"), ("B", "C")):
                    ax.plot([P[a][0], P[b][0]], [P[a][1], P[b][1]], color="0.7", lw=0.8)
                ax.plot([0, P["B"][0]], [0, P["B"][1]], color="0.7", lw=0.8)
            if truth[f"{leg}_contact"][k] > 0.5:
                ax.plot(truth[f"{leg}_p_contact_H_x"][k], truth[f"{leg}_p_contact_H_z"][k], "o",
                        color="tab:green", ms=7, label="truth")
            if est[f"{leg}_state"][k] == 1:
                px, pz = est[f"{leg}_p_contact_H_x"][k], est[f"{leg}_p_contact_H_z"][k]
                fx, fz = est[f"{leg}_f_contact_H_x"][k], est[f"{leg}_f_contact_H_z"][k]
                ax.plot(px, pz, "o", color="tab:red", ms=4, label="estimate")
                ax.arrow(px, pz, fx * force_scale_m_per_n, fz * force_scale_m_per_n,
                         color="tab:red", width=0.002, length_includes_head=True)
            state = "stance" if est[f"{leg}_state"][k] == 1 else "swing"
            ax.set_title(f"{leg}  t={truth['stamp_s'][k]:.3f} s  ({state})", fontsize=8)
            ax.set_aspect("equal")
            ax.set_xlim(-0.4, 0.4)
            ax.set_ylim(-0.45, 0.25)
            ax.axhline(0, color="0.85", lw=0.5)
            ax.tick_params(labelsize=6)
    axes[0][0].legend(fontsize=6, loc="upper left")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out_png, dpi=100)
    plt.close(fig)


def transition_samples(truth, count=4, settle_s=1.0):
    """Indices of instants around touchdowns/lift-offs (the hard moments of Fig. 7)."""
    t = truth["stamp_s"]
    c = truth["LF_contact"] > 0.5
    edges = np.where((np.diff(c.astype(int)) != 0) & (t[1:] > t[0] + settle_s))[0]
    if len(edges) == 0:
        n = len(t)
        return [int(n * f) for f in np.linspace(0.3, 0.9, count)]
    picks = edges[np.linspace(0, len(edges) - 1, min(count, len(edges))).astype(int)]
    return [int(min(p + 15, len(t) - 1)) for p in picks]
