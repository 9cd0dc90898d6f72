// Test helpers: start the project's processes (sim_server, estimator_service, foxglove_bridge)
// on a private DDS domain and namespace over the loopback Cyclone config, and stop them.
import { spawn } from "node:child_process";
import fs from "node:fs";
import path from "node:path";

/** {build, root, xml} from the command line: node TEST.mjs BUILD_DIR REPO_ROOT [more...]. */
export function testArgs() {
  const [build, root, ...rest] = process.argv.slice(2);
  if (!build || !root) {
    console.error(`usage: node ${path.basename(process.argv[1])} BUILD_DIR REPO_ROOT [...]`);
    process.exit(2);
  }
  return { build: path.resolve(build), root: path.resolve(root), xml: path.join(path.resolve(root), "tests/integration/cyclonedds_loopback.xml"), rest };
}

export function ddsEnv(xml) {
  return { ...process.env, CYCLONEDDS_URI: `file://${xml}` };
}

/** A started process whose output goes to `log`; .exited resolves with its exit code. */
export function start(bin, args, { env, log }) {
  const out = fs.openSync(log, "w");
  const p = spawn(bin, args, { env, stdio: ["ignore", out, out] });
  p.exited = new Promise((resolve) => p.on("exit", (code, signal) => resolve(code ?? `signal ${signal}`)));
  return p;
}

/** SIGINT, then SIGKILL after `graceMs`; resolves with the exit code. */
export async function stop(p, graceMs = 5000) {
  if (p.exitCode !== null || p.signalCode !== null) return p.exited;
  p.kill("SIGINT");
  const timer = setTimeout(() => p.kill("SIGKILL"), graceMs);
  const code = await p.exited;
  clearTimeout(timer);
  return code;
}

/** A domain id for this test from its name and pid (10..229, apart from the C++ tests' spread). */
export function privateDomain(salt) {
  let h = process.pid;
  for (const ch of salt) h = (h * 31 + ch.charCodeAt(0)) >>> 0;
  return 10 + (h % 220);
}

/**
 * Records a lockstep co-simulation (sim_server + estimator_service) into dir; resolves when
 * sim_server is done. Throws with the logs' tails when a process fails.
 */
export async function recordLockstep({ build, root, xml }, { dir, scenario = "trot", durationS = 4, domain, ns }) {
  fs.mkdirSync(dir, { recursive: true });
  const env = ddsEnv(xml);
  const est = start(path.join(build, "estimator_service/estimator_service"),
    ["--domain", String(domain), "--namespace", ns, "--robot", path.join(root, "config/robot.yaml"),
      "--config", path.join(root, "config/estimator.yaml")], { env, log: path.join(dir, "estimator_service.log") });
  const sim = start(path.join(build, "sim_server/sim_server"),
    ["--scenario", scenario, "--duration", String(durationS), "--mode", "lockstep", "--domain", String(domain),
      "--namespace", ns, "--record", dir, "--config", path.join(root, "config/robot.yaml")],
    { env, log: path.join(dir, "sim_server.log") });
  const code = await sim.exited;
  await stop(est);
  if (code !== 0) {
    const tail = (f) => fs.readFileSync(path.join(dir, f), "utf8").split("\n").slice(-15).join("\n");
    throw new Error(`sim_server exited ${code}\n${tail("sim_server.log")}\n--- estimator_service:\n${tail("estimator_service.log")}`);
  }
  return { sim, est };
}

/** Prints the result line ctest shows and exits 0 / 1. */
export function finish(failures, what) {
  for (const f of failures) console.log(`FAIL: ${f}`);
  console.log(failures.length ? `${what}: ${failures.length} check(s) failed` : `${what}: all checks passed`);
  process.exit(failures.length ? 1 : 0);
}
