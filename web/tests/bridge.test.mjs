// foxglove_bridge with a real Foxglove client (@foxglove/ws-protocol's FoxgloveClient over the
// `ws` package) during a lockstep co-simulation (sim_server + estimator_service, private domain
// and namespace): the channels are advertised with ROS 2 schemas, /<ns>/contact_estimate
// decodes (@foxglove/rosmsg2-serialization, from the advertised schema) with increasing seq,
// and clients that send garbage or vanish mid-stream stop neither the bridge nor the simulation.
//   node bridge.test.mjs BUILD_DIR REPO_ROOT WORK_DIR
import fs from "node:fs";
import net from "node:net";
import path from "node:path";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const { FoxgloveClient } = wsProtocol;
import { ddsEnv, finish, privateDomain, start, stop, testArgs } from "./procs.mjs";

const args = testArgs();
const [work] = args.rest;
const { build, root, xml } = args;
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); return ok; };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const domain = privateDomain("bridge");
const ns = `fg_test_${process.pid}`;
const env = ddsEnv(xml);

async function freePort() {
  return new Promise((resolve) => {
    const s = net.createServer().listen(0, "127.0.0.1", () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

// A FoxgloveClient connected to the bridge; resolves with {client, ws, channels, statuses}.
function connect(url, timeoutMs = 10000) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const client = new FoxgloveClient({ ws });
    const statuses = [];
    let serverInfo = null;
    const timer = setTimeout(() => reject(new Error(`no advertise from ${url} within ${timeoutMs} ms`)), timeoutMs);
    client.on("error", (e) => { clearTimeout(timer); reject(e); });
    client.on("serverInfo", (i) => { serverInfo = i; });
    client.on("status", (s) => statuses.push(s));
    client.on("advertise", (channels) => { clearTimeout(timer); resolve({ client, ws, channels, statuses, serverInfo }); });
  });
}

async function connectWithRetry(url) {
  for (let i = 0; ; i++) {
    try {
      return await connect(url, 3000);
    } catch (e) {
      if (i >= 40) throw e;
      await sleep(250);
    }
  }
}

const port = await freePort();
const url = `ws://127.0.0.1:${port}`;
const bridge = start(path.join(build, "foxglove_bridge/foxglove_bridge"),
  ["--domain", String(domain), "--namespace", ns, "--port", String(port)], { env, log: path.join(work, "foxglove_bridge.log") });
let est = null;
let sim = null;
try {
  const main = await connectWithRetry(url);
  check(main.ws.protocol === "foxglove.websocket.v1", `negotiated subprotocol '${main.ws.protocol}'`);
  check(main.serverInfo !== null, "no serverInfo before advertise");
  const expect = {
    [`/${ns}/sensor_sample`]: "legwheel_msgs/msg/SensorSample", [`/${ns}/ground_truth`]: "legwheel_msgs/msg/GroundTruth",
    [`/${ns}/contact_estimate`]: "legwheel_msgs/msg/ContactEstimate", [`/${ns}/imu`]: "sensor_msgs/msg/Imu",
    [`/${ns}/joint_states`]: "sensor_msgs/msg/JointState", "/clock": "rosgraph_msgs/msg/Clock",
  };
  const byTopic = Object.fromEntries(main.channels.map((c) => [c.topic, c]));
  for (const [topic, type] of Object.entries(expect)) {
    const c = byTopic[topic];
    if (!check(c, `channel ${topic} not advertised (got ${main.channels.map((x) => x.topic).join(", ")})`)) continue;
    check(c.schemaName === type, `${topic}: schemaName ${c.schemaName}, expected ${type}`);
    check(c.encoding === "cdr" && c.schemaEncoding === "ros2msg", `${topic}: encoding ${c.encoding} / ${c.schemaEncoding}`);
    try { parse(c.schema, { ros2: true }); } catch (e) { check(false, `${topic}: schema does not parse: ${e.message}`); }
  }
  console.log(`advertised: ${main.channels.map((c) => `${c.topic} (${c.schemaName})`).join(", ")}`);

  // Subscribe to the estimates (decoded from the advertised schema) and the IMU.
  const estChannel = byTopic[`/${ns}/contact_estimate`];
  const imuChannel = byTopic[`/${ns}/imu`];
  const estReader = new MessageReader(parse(estChannel.schema, { ros2: true }));
  const imuReader = new MessageReader(parse(imuChannel.schema, { ros2: true }));
  const estSub = main.client.subscribe(estChannel.id);
  const imuSub = main.client.subscribe(imuChannel.id);
  const seqs = [];
  let imuCount = 0;
  let imuFrame = null;
  let decodeErrors = 0;
  main.client.on("message", (m) => {
    const bytes = new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength);
    try {
      if (m.subscriptionId === estSub) seqs.push(estReader.readMessage(bytes).seq);
      if (m.subscriptionId === imuSub) { imuFrame = imuReader.readMessage(bytes).header.frame_id; imuCount++; }
    } catch (e) {
      if (decodeErrors++ < 3) failures.push(`decode failed: ${e.message}`);
    }
  });

  // The co-simulation in lockstep.
  est = start(path.join(build, "estimator_service/estimator_service"),
    ["--domain", String(domain), "--namespace", ns, "--robot", path.join(root, "config/robot.yaml"), "--config", path.join(root, "config/estimator.yaml")],
    { env, log: path.join(work, "estimator_service.log") });
  sim = start(path.join(build, "sim_server/sim_server"),
    ["--scenario", "trot", "--duration", "5", "--mode", "lockstep", "--domain", String(domain), "--namespace", ns, "--config", path.join(root, "config/robot.yaml")],
    { env, log: path.join(work, "sim_server.log") });

  // Wait for the stream, then misbehave.
  for (let i = 0; i < 200 && seqs.length < 50; i++) await sleep(100);
  check(seqs.length >= 50, `only ${seqs.length} estimates within 20 s of the start`);
  const before = seqs.length;

  // 1. A client that subscribes to everything and vanishes without a close frame.
  const rude = await connect(url);
  for (const c of rude.channels) rude.client.subscribe(c.id);
  await sleep(300);
  rude.ws._socket.destroy();
  // 2. A client that sends garbage: bad JSON, a bad subscribe, an unknown op, binary junk.
  const noisy = await connect(url);
  noisy.ws.send("{{ not json");
  noisy.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 99999 }] }));
  noisy.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: -5, channelId: "x" }] }));
  noisy.ws.send(JSON.stringify({ op: "getParameters", parameterNames: [] }));
  noisy.ws.send(Buffer.from([0xff, 0x00, 0x13, 0x37]));
  // 3. Raw TCP: HTTP garbage, then a half-done WebSocket frame, then gone.
  await new Promise((resolve) => {
    const s = net.connect(port, "127.0.0.1", () => {
      s.write("GARBAGE / NOT-HTTP\r\n\x00\x01\x02\r\n\r\n");
      setTimeout(() => { s.destroy(); resolve(); }, 200);
    });
    s.on("error", resolve);
  });
  await sleep(500);
  check(noisy.statuses.some((s) => s.level === 2), `no error status for the garbage (${JSON.stringify(noisy.statuses)})`);
  noisy.ws._socket.destroy();

  const simCode = await sim.exited;
  check(simCode === 0, `sim_server exited ${simCode} (see ${work}/sim_server.log)`);
  await sleep(500);
  check(seqs.length > before + 50, `the stream stalled after the bad clients (${before} -> ${seqs.length})`);
  check(seqs.length >= 100, `only ${seqs.length} contact estimates decoded`);
  let increasing = true;
  for (let i = 1; i < seqs.length; i++) if (!(seqs[i] > seqs[i - 1])) { increasing = false; break; }
  check(increasing, "contact_estimate seq values do not increase");
  check(imuCount > 100 && imuFrame === `${ns}/base_link`, `imu: ${imuCount} messages, frame '${imuFrame}'`);
  console.log(`decoded ${seqs.length} contact estimates (seq ${seqs[0]}..${seqs[seqs.length - 1]}, increasing: ${increasing}) and ${imuCount} IMU messages; ${before} before the bad clients`);

  // Still serving: the bridge runs and a new client gets the channels.
  check(bridge.exitCode === null, `foxglove_bridge exited (${bridge.exitCode})`);
  const late = await connect(url);
  check(late.channels.length === main.channels.length, "a client after the bad ones got no channels");
  late.client.unsubscribe?.(0);
  late.client.close();
  main.client.unsubscribe(estSub);
  main.client.close();
} catch (e) {
  failures.push(`unexpected: ${e.stack ?? e.message}`);
} finally {
  if (sim) await stop(sim);
  if (est) await stop(est);
  const code = await stop(bridge);
  check(code === 0, `foxglove_bridge exited ${code} on SIGINT (see ${work}/foxglove_bridge.log)`);
  console.log(fs.readFileSync(path.join(work, "foxglove_bridge.log"), "utf8").trim().split("\n").slice(-2).join("\n"));
}
finish(failures, "foxglove bridge");
