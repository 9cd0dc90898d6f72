// foxglove_msgs/msg/SceneUpdate of one instant: one entity per leg (bars and rims as line
// strips, the true contact as a green sphere, the estimate as an orange sphere with its force
// arrow), the body box and the terrain; every entity in frame "world", replaced by the next update.
import { sceneAt, terrainBoxes } from "./scene_geometry.mjs";

export const FORCE_SCALE_M_PER_N = 0.002;
const IDENTITY = { position: { x: 0, y: 0, z: 0 }, orientation: { x: 0, y: 0, z: 0, w: 1 } };
const COLORS = {
  bar: { r: 0.75, g: 0.78, b: 0.82, a: 1 },
  rim: { r: 0.2, g: 0.55, b: 0.95, a: 1 },
  truth: { r: 0.1, g: 0.85, b: 0.35, a: 1 },
  estimate: { r: 1.0, g: 0.55, b: 0.1, a: 1 },
  body: { r: 0.35, g: 0.38, b: 0.45, a: 0.6 },
  ground: { r: 0.5, g: 0.5, b: 0.5, a: 1 },
  step: { r: 0.62, g: 0.58, b: 0.5, a: 1 },
};
const pt = (p) => ({ x: p[0], y: p[1], z: p[2] });

function entity(id, stamp, fields) {
  return {
    timestamp: stamp, frame_id: "world", id, lifetime: { sec: 0, nanosec: 0 }, frame_locked: false,
    metadata: [], arrows: [], cubes: [], spheres: [], cylinders: [], lines: [], triangles: [],
    texts: [], models: [], ...fields,
  };
}

function line(points, color, thickness) {
  return { type: 0, pose: IDENTITY, thickness, scale_invariant: false, points: points.map(pt), color, colors: [], indices: [] };
}

function sphere(p, d, color) {
  return { pose: { position: pt(p), orientation: IDENTITY.orientation }, size: { x: d, y: d, z: d }, color };
}

// Quaternion (x, y, z, w) turning +x onto the unit vector u.
function xTo(u) {
  const w = 1 + u[0];
  if (w < 1e-9) return { x: 0, y: 0, z: 1, w: 0 };
  const q = [0, -u[2], u[1], w]; // axis x cross u = (0, -uz, uy)
  const n = Math.hypot(...q);
  return { x: q[0] / n, y: q[1] / n, z: q[2] / n, w: q[3] / n };
}

function arrow(p, f) {
  const len = Math.hypot(...f) * FORCE_SCALE_M_PER_N;
  const u = len > 0 ? f.map((v) => (v * FORCE_SCALE_M_PER_N) / len) : [0, 0, 1];
  const head = Math.min(0.04, 0.4 * len);
  return {
    pose: { position: pt(p), orientation: xTo(u) },
    shaft_length: Math.max(len - head, 0), shaft_diameter: 0.008, head_length: head, head_diameter: 0.02,
    color: COLORS.estimate,
  };
}

/** The SceneUpdate at truth row it / legs row il / estimates row ie (-1: none), stamped `stamp`. */
export function sceneUpdateMessage(rec, it, il, ie, stamp, { xMin, xMax }) {
  const s = sceneAt(rec, it, il, ie);
  const entities = s.legs.map((leg, k) => {
    const tc = s.trueContacts[k];
    const ec = s.estContacts[k];
    return entity(`leg_${leg.leg}`, stamp, {
      lines: [...leg.bars.map((l) => line(l, COLORS.bar, 0.006)), ...leg.rims.map((l) => line(l, COLORS.rim, 0.012))],
      spheres: [...(tc.stance ? [sphere(tc.p_W, 0.03, COLORS.truth)] : []), ...(ec?.stance ? [sphere(ec.p_W, 0.03, COLORS.estimate)] : [])],
      arrows: ec?.stance ? [arrow(ec.p_W, ec.f_W)] : [],
    });
  });
  const size = rec.scene.body_size_m;
  entities.push(entity("body", stamp, {
    cubes: [{
      pose: { position: pt(s.pose.p), orientation: { x: s.pose.q[1], y: s.pose.q[2], z: s.pose.q[3], w: s.pose.q[0] } },
      size: { x: size[0], y: size[1], z: size[2] }, color: COLORS.body,
    }],
  }));
  const boxes = terrainBoxes(rec.scene.terrain, xMin, xMax);
  entities.push(entity("terrain", stamp, {
    cubes: boxes.map((b, i) => ({
      pose: { position: pt(b.center), orientation: IDENTITY.orientation },
      size: { x: b.size[0], y: b.size[1], z: b.size[2] },
      color: i === boxes.length - 1 ? COLORS.ground : COLORS.step,
    })),
  }));
  return { deletions: [], entities };
}
