// The 3D replay page: the robot's linkages and rims (the simulator's joint points), the terrain,
// true and estimated contact points and forces, and a stance timeline per leg with the
// misdetections, over one or more recordings inlined in the page (script#replay-data).
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { LineSegments2 } from "three/addons/lines/LineSegments2.js";
import { LineSegmentsGeometry } from "three/addons/lines/LineSegmentsGeometry.js";
import { LineMaterial } from "three/addons/lines/LineMaterial.js";
import { arcPoints2, hipToWorld } from "../geometry.mjs";
import { drawTimeline, timelineTimeAt } from "./timeline.js";

const FORCE_SCALE_M_PER_N = 0.002;
const ARC_SEGMENTS = 16;
const COLORS = { bar: 0xc8ccd4, rim: 0x3b8cf0, truth: 0x2ed158, estimate: 0xff8c1a, body: 0x59606e };

function decode(b64, Type) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

function unpack(run) {
  const a = run.arrays;
  return {
    ...run,
    time: decode(a.time, Float32Array), pose: decode(a.pose, Float32Array), points: decode(a.points, Int16Array),
    trueStance: decode(a.trueStance, Uint8Array), trueP: decode(a.trueP, Float32Array), trueF: decode(a.trueF, Float32Array),
    estStance: decode(a.estStance, Uint8Array), estP: decode(a.estP, Float32Array), estF: decode(a.estF, Float32Array),
    stanceBits: decode(a.stanceBits, Uint8Array),
  };
}

const $ = (id) => document.getElementById(id);
const runs = JSON.parse($("replay-data").textContent).runs;

// --- three.js scene --------------------------------------------------------------------------
const viewport = $("viewport");
// A software rasteriser (SwiftShader: no GPU, headless) gets no MSAA and one pixel per CSS pixel.
function softwareWebGL() {
  const gl = document.createElement("canvas").getContext("webgl2");
  const info = gl?.getExtension("WEBGL_debug_renderer_info");
  const name = gl ? String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER)) : "";
  gl?.getExtension("WEBGL_lose_context")?.loseContext();
  return /swiftshader|llvmpipe|software/i.test(name);
}
const software = softwareWebGL();
const renderer = new THREE.WebGLRenderer({ antialias: !software, preserveDrawingBuffer: true });
renderer.setPixelRatio(software ? 1 : window.devicePixelRatio || 1);
viewport.appendChild(renderer.domElement);
const scene3 = new THREE.Scene();
scene3.background = new THREE.Color(0x14171c);
scene3.fog = new THREE.Fog(0x14171c, 3, 7);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
camera.up.set(0, 0, 1);
camera.position.set(0.45, -1.3, 0.5);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 0.2);
scene3.add(new THREE.HemisphereLight(0xffffff, 0x404048, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
sun.position.set(2, -3, 5);
scene3.add(sun);

const lineMaterial = new LineMaterial({ vertexColors: true, linewidth: 3, worldUnits: false });
const legLines = new LineSegments2(new LineSegmentsGeometry(), lineMaterial);
legLines.frustumCulled = false;
scene3.add(legLines);

function sphere(color, r, opacity) {
  const m = new THREE.Mesh(new THREE.SphereGeometry(r, 24, 16),
    new THREE.MeshStandardMaterial({ color, roughness: 0.4, transparent: opacity < 1, opacity, depthWrite: opacity >= 1 }));
  scene3.add(m);
  return m;
}
// The true point as a larger translucent ball, the estimate as a solid one inside it.
const trueSpheres = [0, 1, 2, 3].map(() => sphere(COLORS.truth, 0.02, 0.45));
const estSpheres = [0, 1, 2, 3].map(() => sphere(COLORS.estimate, 0.011, 1));
const estArrows = [0, 1, 2, 3].map(() => {
  const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, COLORS.estimate, 0.035, 0.022);
  scene3.add(a);
  return a;
});
const trueArrows = [0, 1, 2, 3].map(() => {
  const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, COLORS.truth, 0.03, 0.016);
  scene3.add(a);
  return a;
});
const body = new THREE.Group();
scene3.add(body);
let terrain = new THREE.Group();
scene3.add(terrain);

function buildTerrain(run) {
  scene3.remove(terrain);
  terrain = new THREE.Group();
  const t = run.scene.terrain;
  const xs = [];
  for (let f = 0; f < run.frames; f++) xs.push(run.pose[f * 7]);
  const xMin = Math.min(...xs) - 1.5;
  const xMax = Math.max(...xs) + 1.5;
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(xMax - xMin, 3), new THREE.MeshStandardMaterial({ color: 0x2a2f38, roughness: 1 }));
  ground.position.set((xMin + xMax) / 2, 0, 0);
  terrain.add(ground);
  const grid = new THREE.GridHelper(Math.ceil(xMax - xMin) + 2, (Math.ceil(xMax - xMin) + 2) * 4, 0x4a5260, 0x353b46);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(Math.round((xMin + xMax) / 2), 0, 0.0005);
  terrain.add(grid);
  if (t?.type === "stairs") {
    for (let k = 1; k <= t.count; k++) {
      const x0 = t.start_x_m + (k - 1) * t.depth_m;
      const x1 = k === t.count ? Math.max(xMax, x0 + t.depth_m) : x0 + t.depth_m;
      const h = k * t.height_m;
      const box = new THREE.Mesh(new THREE.BoxGeometry(x1 - x0, 1.2, h), new THREE.MeshStandardMaterial({ color: 0x8f8470, roughness: 0.9 }));
      box.position.set((x0 + x1) / 2, 0, h / 2);
      terrain.add(box);
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(box.geometry), new THREE.LineBasicMaterial({ color: 0x2b2721 }));
      edges.position.copy(box.position);
      terrain.add(edges);
    }
  }
  scene3.add(terrain);
}

function buildBody(run) {
  body.clear();
  const s = run.scene.body_size_m;
  const geo = new THREE.BoxGeometry(s[0], s[1], s[2]);
  body.add(new THREE.Mesh(geo, new THREE.MeshStandardMaterial({ color: COLORS.body, transparent: true, opacity: 0.35, depthWrite: false })));
  body.add(new THREE.LineSegments(new THREE.EdgesGeometry(geo), new THREE.LineBasicMaterial({ color: 0x9aa3b5 })));
  const axes = new THREE.AxesHelper(0.15);
  body.add(axes);
}

// --- state -----------------------------------------------------------------------------------
const state = { run: null, t: 0, playing: false, speed: 1, follow: true, showTrueForce: false, lastWall: null };
const rafTimes = [];

// Truth and estimate stance of leg k at time t, at the recording's full rate.
function stanceAt(run, t, k) {
  const i = Math.min(run.fullRate.samples - 1, Math.max(0, Math.round((t - run.fullRate.t0) / run.fullRate.dt)));
  const b = run.stanceBits[i];
  return { ts: ((b >> k) & 1) === 1, es: ((b >> (4 + k)) & 1) === 1 };
}

function frameAt(run, t) {
  const f = Math.round((t - run.time[0]) * run.rateHz);
  return Math.min(run.frames - 1, Math.max(0, f));
}

// Leg polylines of frame f in {W} as flat segment lists, and their colors.
function legSegments(run, f) {
  const sc = run.scene;
  const nP = sc.points.length;
  const pos = [];
  const col = [];
  const p = run.pose.subarray(f * 7, f * 7 + 7);
  const pW = [p[0], p[1], p[2]];
  const qW = [p[3], p[4], p[5], p[6]];
  const bar = new THREE.Color(COLORS.bar);
  const rim = new THREE.Color(COLORS.rim);
  const base = f * run.legs.length * sc.sides.length * nP * 2;
  run.legs.forEach((leg, k) => {
    const hip = sc.p_BoH_B_m[k];
    sc.sides.forEach((side, si) => {
      const pts = { O: [0, 0] };
      sc.points.forEach((name, j) => {
        const o = base + ((k * sc.sides.length + si) * nP + j) * 2;
        pts[name] = [run.points[o] * run.pointScale, run.points[o + 1] * run.pointScale];
      });
      const add = (chain, c) => {
        for (let i = 0; i + 1 < chain.length; i++) {
          const a = hipToWorld(pW, qW, hip, chain[i][0], chain[i][1]);
          const b = hipToWorld(pW, qW, hip, chain[i + 1][0], chain[i + 1][1]);
          pos.push(...a, ...b);
          col.push(c.r, c.g, c.b, c.r, c.g, c.b);
        }
      };
      for (const chain of sc.bars) add(chain.map((n) => pts[n]), bar);
      for (const r of sc.rims) add(arcPoints2(pts[r.center], pts[r.from], pts[r.to], ARC_SEGMENTS), rim);
    });
  });
  return { pos, col };
}

function setArrow(arrow, p, f, visible) {
  const len = Math.hypot(f[0], f[1], f[2]) * FORCE_SCALE_M_PER_N;
  arrow.visible = visible && len > 1e-3;
  if (!arrow.visible) return;
  arrow.position.set(p[0], p[1], p[2]);
  arrow.setDirection(new THREE.Vector3(f[0], f[1], f[2]).normalize());
  arrow.setLength(len, Math.min(0.035, 0.4 * len), Math.min(0.022, 0.3 * len));
}

function render() {
  const run = state.run;
  const f = frameAt(run, state.t);
  const { pos, col } = legSegments(run, f);
  legLines.geometry.dispose();
  legLines.geometry = new LineSegmentsGeometry();
  legLines.geometry.setPositions(pos);
  legLines.geometry.setColors(col);
  const p = run.pose.subarray(f * 7, f * 7 + 7);
  body.position.set(p[0], p[1], p[2]);
  body.quaternion.set(p[4], p[5], p[6], p[3]);
  const rows = [];
  for (let k = 0; k < 4; k++) {
    const { ts, es } = stanceAt(run, state.t, k);
    const tp = run.trueP.subarray(f * 12 + k * 3, f * 12 + k * 3 + 3);
    const ep = run.estP.subarray(f * 12 + k * 3, f * 12 + k * 3 + 3);
    const ef = run.estF.subarray(f * 12 + k * 3, f * 12 + k * 3 + 3);
    const tf = run.trueF.subarray(f * 12 + k * 3, f * 12 + k * 3 + 3);
    trueSpheres[k].visible = ts;
    trueSpheres[k].position.set(tp[0], tp[1], tp[2]);
    estSpheres[k].visible = es;
    estSpheres[k].position.set(ep[0], ep[1], ep[2]);
    setArrow(estArrows[k], ep, ef, es);
    setArrow(trueArrows[k], tp, tf, ts && state.showTrueForce);
    const err = ts && es ? Math.hypot(tp[0] - ep[0], tp[1] - ep[1], tp[2] - ep[2]) * 1000 : null;
    rows.push({ leg: run.legs[k], ts, es, err, fN: es ? Math.hypot(...ef) : null, tN: ts ? Math.hypot(...tf) : null });
  }
  if (state.follow) {
    const d = new THREE.Vector3().subVectors(camera.position, controls.target);
    controls.target.set(p[0], p[1], Math.max(0.15, p[2] - 0.1));
    camera.position.copy(controls.target).add(d);
  }
  controls.update();
  lineMaterial.resolution.set(renderer.domElement.width, renderer.domElement.height);
  renderer.render(scene3, camera);
  updatePanel(rows, run.time[f]);
  drawTimeline($("timeline"), run, state.t);
  $("scrub").value = String(state.t);
  $("clock").textContent = `${state.t.toFixed(2)} / ${run.time[run.frames - 1].toFixed(2)} s`;
}

function updatePanel(rows) {
  const cell = (on) => `<span class="pill ${on ? "on" : "off"}">${on ? "stance" : "swing"}</span>`;
  $("legs").innerHTML = rows.map((r) => {
    const bad = r.ts !== r.es;
    return `<tr class="${bad ? "bad" : ""}"><td>${r.leg}</td><td>${cell(r.ts)}</td><td>${cell(r.es)}</td>` +
      `<td>${r.err === null ? "–" : r.err.toFixed(1)}</td><td>${r.tN === null ? "–" : r.tN.toFixed(0)}</td>` +
      `<td>${r.fN === null ? "–" : r.fN.toFixed(0)}</td></tr>`;
  }).join("");
}

function resize() {
  const w = viewport.clientWidth;
  const h = viewport.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = `${w}px`;
  renderer.domElement.style.height = `${h}px`;
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  const tl = $("timeline");
  tl.width = tl.clientWidth * (window.devicePixelRatio || 1);
  tl.height = tl.clientHeight * (window.devicePixelRatio || 1);
  if (state.run) render();
}

function seek(t) {
  const run = state.run;
  state.t = Math.min(run.time[run.frames - 1], Math.max(run.time[0], t));
  render();
}

function setPlaying(on) {
  state.playing = on;
  state.lastWall = null;
  $("play").textContent = on ? "❚❚ Pause" : "▶ Play";
}

function tick(now) {
  if (state.playing) {
    rafTimes.push(now);
    if (state.lastWall !== null) {
      const run = state.run;
      const end = run.time[run.frames - 1];
      state.t += ((now - state.lastWall) / 1000) * state.speed;
      if (state.t >= end) state.t = run.time[0];
    }
    state.lastWall = now;
    render();
  }
  requestAnimationFrame(tick);
}

function selectRun(i) {
  state.run = unpack(runs[i]);
  $("run").value = String(i);
  const run = state.run;
  buildTerrain(run);
  buildBody(run);
  $("scrub").min = String(run.time[0]);
  $("scrub").max = String(run.time[run.frames - 1]);
  const s = run.summary;
  $("meta").textContent = `${s.terrain ?? "flat"} terrain · ${(+s.duration_s).toFixed(1)} s · mean speed ${(+s.mean_forward_speed_mps).toFixed(3)} m/s · seed ${s.seed} · page data ${run.rateHz.toFixed(0)} Hz`;
  $("mis-count").textContent = `${run.misdetections.length}`;
  $("mis-min").textContent = `${(run.misdetectionMinS * 1000).toFixed(0)} ms`;
  $("mis").innerHTML = run.misdetections.map((m, j) =>
    `<li data-i="${j}" data-t="${m.t0}"><b>${m.leg}</b> ${m.kind} <span>${m.t0.toFixed(3)} s · ${((m.t1 - m.t0) * 1000).toFixed(0)} ms</span></li>`).join("") ||
    "<li class=none>none</li>";
  seek(run.time[0]);
}

// --- controls --------------------------------------------------------------------------------
$("run").innerHTML = runs.map((r, i) => `<option value="${i}">${r.name}</option>`).join("");
$("run").addEventListener("change", (e) => selectRun(+e.target.value));
$("play").addEventListener("click", () => setPlaying(!state.playing));
$("speed").addEventListener("change", (e) => { state.speed = +e.target.value; });
$("scrub").addEventListener("input", (e) => { setPlaying(false); seek(+e.target.value); });
$("follow").addEventListener("change", (e) => { state.follow = e.target.checked; render(); });
$("trueforce").addEventListener("change", (e) => { state.showTrueForce = e.target.checked; render(); });
$("mis").addEventListener("click", (e) => {
  const li = e.target.closest("li[data-t]");
  if (!li) return;
  setPlaying(false);
  seek(+li.dataset.t);
});
const jumpMis = (dir) => {
  const ms = state.run.misdetections;
  const next = dir > 0 ? ms.find((m) => m.t0 > state.t + 1e-4) : [...ms].reverse().find((m) => m.t0 < state.t - 1e-4);
  if (next) { setPlaying(false); seek(next.t0); }
};
$("prev-mis").addEventListener("click", () => jumpMis(-1));
$("next-mis").addEventListener("click", () => jumpMis(1));
let dragging = false;
const tl = $("timeline");
const tlSeek = (e) => { const r = tl.getBoundingClientRect(); seek(timelineTimeAt(state.run, (e.clientX - r.left) / r.width, (e.clientY - r.top) / r.height)); };
tl.addEventListener("pointerdown", (e) => { dragging = true; setPlaying(false); tlSeek(e); });
window.addEventListener("pointermove", (e) => { if (dragging) tlSeek(e); });
window.addEventListener("pointerup", () => { dragging = false; });
window.addEventListener("keydown", (e) => {
  if (e.target.tagName === "SELECT") return;
  if (e.code === "Space") { e.preventDefault(); setPlaying(!state.playing); }
  if (e.code === "ArrowRight") seek(state.t + (e.shiftKey ? 1 : 0.01));
  if (e.code === "ArrowLeft") seek(state.t - (e.shiftKey ? 1 : 0.01));
});
controls.addEventListener("change", () => { if (!state.playing) renderer.render(scene3, camera); });
window.addEventListener("resize", resize);

// For tests and the curious: seek, play, pause, where the legs are on screen, frame times.
window.replay = {
  seek, play: () => setPlaying(true), pause: () => setPlaying(false),
  setSpeed: (s) => { state.speed = s; },
  state: () => ({ t: state.t, playing: state.playing, run: state.run.name }),
  rafTimes,
  runs: () => runs.map((r) => r.name),
  selectRun,
  /** Screen box (CSS px, relative to the canvas) around every leg line at the current time. */
  legScreenBox() {
    const { pos } = legSegments(state.run, frameAt(state.run, state.t));
    const r = renderer.domElement.getBoundingClientRect();
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let i = 0; i < pos.length; i += 3) {
      const v = new THREE.Vector3(pos[i], pos[i + 1], pos[i + 2]).project(camera);
      const x = ((v.x + 1) / 2) * r.width;
      const y = ((1 - v.y) / 2) * r.height;
      x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
    }
    return { x: x0 + r.left, y: y0 + r.top, width: x1 - x0, height: y1 - y0 };
  },
};

resize();
selectRun(0);
requestAnimationFrame(tick);
