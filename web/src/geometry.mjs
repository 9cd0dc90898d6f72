// Frame changes for drawing a recording (no kinematics: the joint points come from legs.csv).
// Quaternions (w, x, y, z) as recorded; {H} is {B} translated to the hip, the leg in its x-z plane.

/** R(q) v for q = (w, x, y, z); writes out[0..2]. */
export function rotate(q, v, out = [0, 0, 0]) {
  const [w, x, y, z] = q;
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  out[0] = v[0] + w * tx + (y * tz - z * ty);
  out[1] = v[1] + w * ty + (z * tx - x * tz);
  out[2] = v[2] + w * tz + (x * ty - y * tx);
  return out;
}

/** p_W of a point given in {B}: p_WB + R_WB p_B. */
export function bodyToWorld(p_WB, q_WB, p_B, out = [0, 0, 0]) {
  rotate(q_WB, p_B, out);
  out[0] += p_WB[0];
  out[1] += p_WB[1];
  out[2] += p_WB[2];
  return out;
}

/** p_W of a hip-frame point (x, z) of the leg whose hip is p_BoH_B. */
export function hipToWorld(p_WB, q_WB, p_BoH_B, x_H, z_H, out = [0, 0, 0]) {
  return bodyToWorld(p_WB, q_WB, [p_BoH_B[0] + x_H, p_BoH_B[1], p_BoH_B[2] + z_H], out);
}

/** Points of the arc about c from a to b (2-D, leg plane), the shorter way round, n segments. */
export function arcPoints2(c, a, b, n) {
  const r = Math.hypot(a[0] - c[0], a[1] - c[1]);
  const a0 = Math.atan2(a[1] - c[1], a[0] - c[0]);
  let d = Math.atan2(b[1] - c[1], b[0] - c[0]) - a0;
  while (d > Math.PI) d -= 2 * Math.PI;
  while (d < -Math.PI) d += 2 * Math.PI;
  const out = [];
  for (let i = 0; i <= n; i++) {
    const t = a0 + (d * i) / n;
    out.push([c[0] + r * Math.cos(t), c[1] + r * Math.sin(t)]);
  }
  return out;
}
