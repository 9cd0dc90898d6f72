// ctest fixture: records a lockstep trot (sim_server + estimator_service over DDS, private
// domain) into OUT_DIR for the MCAP and replay-page tests.
//   node record_fixture.mjs BUILD_DIR REPO_ROOT OUT_DIR [DURATION_S]
import fs from "node:fs";
import { privateDomain, recordLockstep, testArgs } from "./procs.mjs";
import { readCsv } from "../src/recording.mjs";

const args = testArgs();
const [dir, duration = "20"] = args.rest;
fs.rmSync(dir, { recursive: true, force: true });
const t0 = performance.now();
try {
  await recordLockstep(args, { dir, durationS: Number(duration), domain: privateDomain("fixture"), ns: `web_fixture_${process.pid}` });
} catch (e) {
  console.log(`FAIL: ${e.message}`);
  process.exit(1);
}
for (const f of ["sensors.csv", "truth.csv", "estimates.csv", "legs.csv", "scene.json", "summary.json"]) {
  if (!fs.existsSync(`${dir}/${f}`)) {
    console.log(`FAIL: the recording lacks ${f}`);
    process.exit(1);
  }
}
// The recorded joint points are the simulated linkage: every rim end at R from its centre, and
// the pins the two sides share (E, G: loop closures) in one place to within the closure error.
const legs = readCsv(`${dir}/legs.csv`);
const R = JSON.parse(fs.readFileSync(`${dir}/scene.json`, "utf8")).rim_radius_m;
let worst = 0;
for (const leg of ["LF", "RF", "RH", "LH"]) for (const side of ["R", "L"]) {
  const c = (p, a) => legs.col[`${leg}_${side}_${p}_${a}`];
  for (let i = 0; i < legs.rows; i += 7) {
    for (const [centre, end] of [["U", "H"], ["U", "F"], ["L", "F"], ["L", "G"]]) {
      const d = Math.hypot(c(end, "x")[i] - c(centre, "x")[i], c(end, "z")[i] - c(centre, "z")[i]);
      worst = Math.max(worst, Math.abs(d - R));
    }
  }
}
let apart = 0;
for (const leg of ["LF", "RF", "RH", "LH"]) for (const p of ["E", "G"]) {
  const c = (side, a) => legs.col[`${leg}_${side}_${p}_${a}`];
  for (let i = 0; i < legs.rows; i += 7) {
    apart = Math.max(apart, Math.hypot(c("R", "x")[i] - c("L", "x")[i], c("R", "z")[i] - c("L", "z")[i]));
  }
}
if (!(apart < 2e-3)) {
  console.log(`FAIL: legs.csv: the two sides' E or G are ${(apart * 1000).toFixed(2)} mm apart`);
  process.exit(1);
}
if (!(worst < 1e-3)) {
  console.log(`FAIL: legs.csv: a rim end is ${(worst * 1000).toFixed(2)} mm off the rim radius ${R} m`);
  process.exit(1);
}
console.log(`legs.csv: rim ends within ${(worst * 1e6).toFixed(0)} um of R = ${R} m, shared pins E and G within ${(apart * 1e6).toFixed(0)} um`);
console.log(`recorded a ${duration} s lockstep trot in ${((performance.now() - t0) / 1000).toFixed(1)} s wall: ${dir}`);
