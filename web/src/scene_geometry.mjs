// The robot in {W} at one sample, from a recording: each leg's bars and rims (the simulator's
// joint points of legs.csv, placed with the true body pose), true and estimated contact points
// and the estimated contact forces. Shared by the MCAP scene and the tests.
import { arcPoints2, bodyToWorld, hipToWorld, rotate } from "./geometry.mjs";
import { LEGS } from "./recording.mjs";

export const ARC_SEGMENTS = 16;

/** Body pose (p_WB, q_WB as w x y z) of truth row i. */
export function bodyPose(truth, i) {
  const c = truth.col;
  return {
    p: [c.p_WB_x[i], c.p_WB_y[i], c.p_WB_z[i]],
    q: [c.q_WB_w[i], c.q_WB_x[i], c.q_WB_y[i], c.q_WB_z[i]],
  };
}

/** Joint points of one leg and side at legs row i, hip frame: {A: [x, z], ...}, plus O. */
export function legPointsH(legs, scene, i, leg, side) {
  const pts = { O: [0, 0] };
  for (const name of scene.points) {
    const pre = `${leg}_${side}_${name}_`;
    pts[name] = [legs.col[`${pre}x`][i], legs.col[`${pre}z`][i]];
  }
  return pts;
}

/** The leg's polylines in its hip frame (x, z): bars, then rims as arcs about their centres. */
export function legPolylinesH(pts, scene) {
  const bars = scene.bars.map((chain) => chain.map((n) => pts[n]));
  const rims = scene.rims.map((r) => arcPoints2(pts[r.center], pts[r.from], pts[r.to], ARC_SEGMENTS));
  return { bars, rims };
}

/**
 * Everything to draw at one instant: truth row it, legs row il, estimates row ie (-1: none).
 * Lines in {W}; contacts {leg, p_W, stance}; estimated forces f_W (on the leg, N).
 */
export function sceneAt(rec, it, il, ie) {
  const { truth, legs, estimates, scene } = rec;
  const pose = bodyPose(truth, it);
  const out = { pose, legs: [], trueContacts: [], estContacts: [] };
  LEGS.forEach((leg, k) => {
    const hip = scene.p_BoH_B_m[k];
    const toW = (p) => hipToWorld(pose.p, pose.q, hip, p[0], p[1]);
    const lines = { leg, bars: [], rims: [] };
    for (const side of scene.sides) {
      const poly = legPolylinesH(legPointsH(legs, scene, il, leg, side), scene);
      lines.bars.push(...poly.bars.map((l) => l.map(toW)));
      lines.rims.push(...poly.rims.map((l) => l.map(toW)));
    }
    out.legs.push(lines);
    const tc = truth.col;
    out.trueContacts.push({
      leg,
      stance: tc[`${leg}_contact`][it] !== 0,
      p_W: [tc[`${leg}_p_contact_W_x`][it], tc[`${leg}_p_contact_W_y`][it], tc[`${leg}_p_contact_W_z`][it]],
    });
    if (ie >= 0) {
      const ec = estimates.col;
      const p_B = [ec[`${leg}_p_contact_B_x`][ie], ec[`${leg}_p_contact_B_y`][ie], ec[`${leg}_p_contact_B_z`][ie]];
      const f_B = [ec[`${leg}_f_contact_H_x`][ie], 0, ec[`${leg}_f_contact_H_z`][ie]];
      out.estContacts.push({
        leg,
        stance: ec[`${leg}_state`][ie] === 1,
        p_W: bodyToWorld(pose.p, pose.q, p_B),
        f_W: rotate(pose.q, f_B),
      });
    }
  });
  return out;
}

/** Axis-aligned boxes of the terrain (centre, size, m) from scene.json's terrain. */
export function terrainBoxes(terrain, xMin, xMax) {
  const boxes = [];
  const width = 4.0;
  if (terrain?.type === "stairs") {
    for (let k = 1; k <= terrain.count; k++) {
      const x0 = terrain.start_x_m + (k - 1) * terrain.depth_m;
      const x1 = k === terrain.count ? Math.max(xMax, x0 + terrain.depth_m) + 2.0 : x0 + terrain.depth_m;
      const h = k * terrain.height_m;
      boxes.push({ center: [(x0 + x1) / 2, 0, h / 2], size: [x1 - x0, width, h] });
    }
  }
  boxes.push({ center: [(xMin + xMax) / 2, 0, -0.01], size: [xMax - xMin + 4.0, width, 0.02] });
  return boxes;
}
