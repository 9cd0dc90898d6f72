// The replay page's data for one recording: decimated to `rateHz`, packed as base64 typed arrays
// (leg joint points in {H} as Int16 in 0.1 mm steps, everything else Float32), plus the stance
// timeline at full rate as intervals and the misdetections (truth and estimate disagree).
import { bodyToWorld, rotate } from "./geometry.mjs";
import { LEGS, rowBySeq } from "./recording.mjs";

export const POINT_SCALE_M = 1e-4;

const b64 = (typed) => Buffer.from(typed.buffer, typed.byteOffset, typed.byteLength).toString("base64");

// Runs of equal values of a 0/1 array over times t: [[t0, t1], ...] where v is 1.
function intervals(t, v, dt) {
  const out = [];
  let start = -1;
  for (let i = 0; i <= v.length; i++) {
    const on = i < v.length && v[i] === 1;
    if (on && start < 0) start = i;
    if (!on && start >= 0) {
      out.push([t[start], t[i - 1] + dt]);
      start = -1;
    }
  }
  return out;
}

/** Everything the page draws for recording `rec`, named `name`. */
export function pageData(name, rec, { rateHz = 100, minMisdetectionS = 0.002 } = {}) {
  const { truth, legs, estimates, scene, summary } = rec;
  const legRow = rowBySeq(legs);
  const estRow = estimates ? rowBySeq(estimates) : new Map();
  const tt = truth.col.stamp_s;
  const n = truth.rows;
  const dt = n > 1 ? (tt[n - 1] - tt[0]) / (n - 1) : 0.001;
  const every = Math.max(1, Math.round(1 / (rateHz * dt)));
  const frames = [];
  for (let i = 0; i < n; i += every) if (legRow.has(truth.col.seq[i])) frames.push(i);
  const m = frames.length;
  const nPts = LEGS.length * scene.sides.length * scene.points.length;
  const time = new Float32Array(m);
  const pose = new Float32Array(m * 7);
  const points = new Int16Array(m * nPts * 2);
  const trueStance = new Uint8Array(m * 4);
  const trueP = new Float32Array(m * 12);
  const trueF = new Float32Array(m * 12);
  const estStance = new Uint8Array(m * 4);
  const estP = new Float32Array(m * 12);
  const estF = new Float32Array(m * 12);
  const pointCols = [];
  for (const leg of LEGS) for (const side of scene.sides) for (const p of scene.points) {
    pointCols.push(legs.col[`${leg}_${side}_${p}_x`], legs.col[`${leg}_${side}_${p}_z`]);
  }
  const c = truth.col;
  frames.forEach((i, f) => {
    time[f] = tt[i];
    const p = [c.p_WB_x[i], c.p_WB_y[i], c.p_WB_z[i]];
    const q = [c.q_WB_w[i], c.q_WB_x[i], c.q_WB_y[i], c.q_WB_z[i]];
    pose.set([...p, ...q], f * 7);
    const il = legRow.get(c.seq[i]);
    for (let k = 0; k < pointCols.length; k++) points[f * nPts * 2 + k] = Math.round(pointCols[k][il] / POINT_SCALE_M);
    const ie = estRow.get(c.seq[i]);
    LEGS.forEach((leg, k) => {
      trueStance[f * 4 + k] = c[`${leg}_contact`][i] ? 1 : 0;
      trueP.set([c[`${leg}_p_contact_W_x`][i], c[`${leg}_p_contact_W_y`][i], c[`${leg}_p_contact_W_z`][i]], f * 12 + k * 3);
      trueF.set([c[`${leg}_f_contact_W_x`][i], c[`${leg}_f_contact_W_y`][i], c[`${leg}_f_contact_W_z`][i]], f * 12 + k * 3);
      if (ie === undefined) return;
      const e = estimates.col;
      estStance[f * 4 + k] = e[`${leg}_state`][ie] === 1 ? 1 : 0;
      estP.set(bodyToWorld(p, q, [e[`${leg}_p_contact_B_x`][ie], e[`${leg}_p_contact_B_y`][ie], e[`${leg}_p_contact_B_z`][ie]]), f * 12 + k * 3);
      estF.set(rotate(q, [e[`${leg}_f_contact_H_x`][ie], 0, e[`${leg}_f_contact_H_z`][ie]]), f * 12 + k * 3);
    });
  });
  // Full-rate timeline: true and estimated stance intervals, and the misdetections.
  // Stance at full rate, one byte per sample: bit k truth of leg k, bit 4 + k its estimate.
  const stanceBits = new Uint8Array(n);
  const timeline = LEGS.map((leg, k) => {
    const tv = new Uint8Array(n);
    const ev = new Uint8Array(n);
    const miss = new Uint8Array(n);
    for (let i = 0; i < n; i++) {
      tv[i] = c[`${leg}_contact`][i] ? 1 : 0;
      const ie = estRow.get(c.seq[i]);
      ev[i] = ie !== undefined && estimates.col[`${leg}_state`][ie] === 1 ? 1 : 0;
      miss[i] = ie !== undefined && tv[i] !== ev[i] ? 1 : 0;
      stanceBits[i] |= (tv[i] << k) | (ev[i] << (4 + k));
    }
    const mis = intervals(tt, miss, dt).map(([a, b]) => {
      const i = Math.min(n - 1, Math.max(0, Math.round((a - tt[0]) / dt)));
      return { t0: a, t1: b, kind: tv[i] ? "missed stance" : "false stance" };
    });
    return { leg, truth: intervals(tt, tv, dt), estimate: intervals(tt, ev, dt), misdetections: mis };
  });
  const notable = [];
  timeline.forEach((row) => row.misdetections.forEach((x) => {
    if (x.t1 - x.t0 >= minMisdetectionS) notable.push({ leg: row.leg, ...x });
  }));
  notable.sort((a, b) => a.t0 - b.t0);
  return {
    name,
    summary: {
      scenario: summary.scenario ?? name, terrain: summary.terrain, duration_s: summary.duration_s,
      mean_forward_speed_mps: summary.mean_forward_speed_mps, seed: summary.seed,
      hasEstimates: !!estimates,
    },
    scene,
    legs: LEGS,
    frames: m,
    rateHz: 1 / (every * dt),
    pointScale: POINT_SCALE_M,
    fullRate: { t0: tt[0], dt, samples: n },
    misdetectionMinS: minMisdetectionS,
    arrays: {
      time: b64(time), pose: b64(pose), points: b64(points), trueStance: b64(trueStance),
      trueP: b64(trueP), trueF: b64(trueF), estStance: b64(estStance), estP: b64(estP), estF: b64(estF),
      stanceBits: b64(stanceBits),
    },
    timeline,
    misdetections: notable,
  };
}
