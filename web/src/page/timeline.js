// The stance timeline: per leg a truth row and an estimate row (stance filled), the
// misdetections in red between them, and the current time as a cursor. 2-D canvas.
const AXIS_H = 14; // px (CSS) for the seconds axis at the top
const LABEL_W = 44; // px (CSS) for the leg names

function xOf(run, t, w) {
  const t0 = run.time[0];
  const t1 = run.time[run.frames - 1];
  return LABEL_W + ((t - t0) / (t1 - t0 || 1)) * (w - LABEL_W - 8);
}

/** Time at a click at fraction fx of the width (fy unused: every row maps time the same). */
export function timelineTimeAt(run, fx) {
  const dpr = window.devicePixelRatio || 1;
  const w = document.getElementById("timeline").width / dpr;
  const t0 = run.time[0];
  const t1 = run.time[run.frames - 1];
  return t0 + ((fx * w - LABEL_W) / (w - LABEL_W - 8)) * (t1 - t0);
}

export function drawTimeline(canvas, run, t) {
  const dpr = window.devicePixelRatio || 1;
  const ctx = canvas.getContext("2d");
  const w = canvas.width / dpr;
  const h = canvas.height / dpr;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = "#101318";
  ctx.fillRect(0, 0, w, h);
  const rowH = (h - AXIS_H) / run.timeline.length;
  ctx.font = "11px ui-monospace, monospace";
  ctx.textBaseline = "middle";
  // Seconds grid.
  const t0 = run.time[0];
  const t1 = run.time[run.frames - 1];
  ctx.strokeStyle = "#232a33";
  ctx.fillStyle = "#5d6877";
  const step = t1 - t0 > 30 ? 5 : t1 - t0 > 8 ? 1 : 0.5;
  ctx.textAlign = "center";
  for (let s = Math.ceil(t0 / step) * step; s <= t1; s += step) {
    const x = xOf(run, s, w);
    ctx.beginPath(); ctx.moveTo(x, AXIS_H); ctx.lineTo(x, h); ctx.stroke();
    ctx.fillText(`${+s.toFixed(1)}`, x, AXIS_H / 2);
  }
  ctx.textAlign = "left";
  run.timeline.forEach((row, k) => {
    const y = AXIS_H + k * rowH;
    ctx.fillStyle = "#c8ccd4";
    ctx.fillText(row.leg, 6, y + rowH * 0.3);
    ctx.fillStyle = "#5d6877";
    ctx.font = "9px ui-monospace, monospace";
    ctx.fillText("true", 22, y + rowH * 0.28);
    ctx.fillText("est", 22, y + rowH * 0.72);
    ctx.font = "11px ui-monospace, monospace";
    const bar = (list, yy, hh, color) => {
      ctx.fillStyle = color;
      for (const [a, b] of list) {
        const xa = xOf(run, a, w);
        ctx.fillRect(xa, yy, Math.max(1, xOf(run, b, w) - xa), hh);
      }
    };
    bar(row.misdetections.map((m) => [m.t0, m.t1]), y + rowH * 0.04, rowH * 0.92, "rgba(255,59,48,0.9)");
    bar(row.truth, y + rowH * 0.12, rowH * 0.32, "#2ed158");
    bar(row.estimate, y + rowH * 0.56, rowH * 0.32, "#ff8c1a");
  });
  const x = xOf(run, t, w);
  ctx.strokeStyle = "#ffffff";
  ctx.lineWidth = 1.5;
  ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, h); ctx.stroke();
  ctx.lineWidth = 1;
}
