// ctest fixture: records a lockstep trot (sim_server + estimator_service over DDS, private
// domain) into OUT_DIR for the MCAP and replay-page tests.
//   node record_fixture.mjs BUILD_DIR REPO_ROOT OUT_DIR [DURATION_S]
import fs from "node:fs";
import { privateDomain, recordLockstep, testArgs } from "./procs.mjs";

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
console.log(`recorded a ${duration} s lockstep trot in ${((performance.now() - t0) / 1000).toFixed(1)} s wall: ${dir}`);
