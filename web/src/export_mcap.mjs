// export_mcap: a recording folder as a rosbag2-compatible MCAP file (profile "ros2", schemas
// "ros2msg" with rosbag2's concatenated definitions, messages "cdr", log time = sample time).
//
//   node web/src/export_mcap.mjs DIR [--out FILE] [--namespace NS] [--scene-rate HZ]
//
// Channels: /clock, /<ns>/imu, /<ns>/joint_states, /<ns>/sensor_sample, /<ns>/ground_truth,
// /<ns>/contact_estimate (when estimates.csv is there), /tf (world -> <ns>/base_link, true pose) and
// /<ns>/scene (foxglove_msgs/msg/SceneUpdate in CDR: the legs, contacts, forces and terrain).
import fs from "node:fs";
import path from "node:path";
import { McapWriter } from "@mcap/core";
import { MessageWriter } from "@foxglove/rosmsg2-serialization";
import { imuMessage, jointStateMessage, projectMessageBuilder, rosTime, tfMessage, timeNs } from "./messages.mjs";
import { parsedDefinition, ros2Definition } from "./ros2_schemas.mjs";
import { loadRecording, rowBySeq } from "./recording.mjs";
import { sceneUpdateMessage } from "./scene_message.mjs";

// rosbag2's offered_qos_profiles metadata: reliable, keep-last `depth`, volatile.
function qosYaml(depth) {
  const inf = "\n    sec: 9223372036\n    nsec: 854775807";
  return `- history: 1\n  depth: ${depth}\n  reliability: 1\n  durability: 2\n  deadline:${inf}\n` +
    `  lifespan:${inf}\n  liveliness: 1\n  liveliness_lease_duration:${inf}\n` +
    "  avoid_ros_namespace_conventions: false";
}

// An IWritable over a file descriptor (synchronous writes, position as bigint).
class FileWritable {
  constructor(file) {
    this.fd = fs.openSync(file, "w");
    this.pos = 0n;
  }
  position() {
    return this.pos;
  }
  async write(buf) {
    fs.writeSync(this.fd, buf);
    this.pos += BigInt(buf.byteLength);
  }
  close() {
    fs.closeSync(this.fd);
  }
}

function parseArgs(argv) {
  const usage = "usage: export_mcap DIR [--out FILE] [--namespace NS] [--scene-rate HZ]";
  const opts = { dir: null, out: null, ns: "corgi", sceneRateHz: 100 };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new Error(`${a} needs a value; ${usage}`);
      return argv[++i];
    };
    if (a === "--out") opts.out = val();
    else if (a === "--namespace") opts.ns = val().replace(/^\/+|\/+$/g, "");
    else if (a === "--scene-rate") {
      opts.sceneRateHz = Number(val());
      if (!(opts.sceneRateHz > 0 && opts.sceneRateHz <= 1000)) {
        throw new Error(`--scene-rate: ${argv[i]} is out of range (0, 1000] Hz`);
      }
    } else if (a === "-h" || a === "--help") {
      console.log(usage);
      process.exit(0);
    } else if (a.startsWith("-")) throw new Error(`unknown option ${a}; ${usage}`);
    else if (!opts.dir) opts.dir = a;
    else throw new Error(`unexpected argument ${a}; ${usage}`);
  }
  if (!opts.dir) throw new Error(usage);
  if (!/^[A-Za-z_][A-Za-z0-9_/]*$|^$/.test(opts.ns)) throw new Error(`--namespace: '${opts.ns}' is not a ROS name`);
  opts.out ??= path.join(opts.dir, "recording.mcap");
  return opts;
}

/** Writes the MCAP file of recording folder `dir`; returns {file, messages, channels, seconds}. */
export async function exportMcap({ dir, out, ns = "corgi", sceneRateHz = 100 }) {
  const t0 = performance.now();
  // The scene needs the joint points at its own rate only (recordings are 1 kHz): one scene
  // update per row of legs.csv kept.
  const rec = loadRecording(dir, { legsEvery: Math.max(1, Math.round(1000 / sceneRateHz)) });
  const { sensors, truth, estimates, legs } = rec;
  const topic = (leaf) => (ns ? `/${ns}/${leaf}` : `/${leaf}`);
  // The body frame as live DDS names it (sim_server's IMU header): <ns>/base_link.
  const baseFrame = ns ? `${ns}/base_link` : "base_link";
  const writable = new FileWritable(out);
  const writer = new McapWriter({ writable, useStatistics: true, useSummaryOffsets: true, chunkSize: 4 << 20 });
  await writer.start({ profile: "ros2", library: "legwheel export_mcap" });

  const channels = {};
  async function addChannel(key, topicName, type, depth) {
    const schemaId = await writer.registerSchema({
      name: type,
      encoding: "ros2msg",
      data: new TextEncoder().encode(ros2Definition(type)),
    });
    const id = await writer.registerChannel({
      topic: topicName,
      schemaId,
      messageEncoding: "cdr",
      metadata: new Map([["offered_qos_profiles", qosYaml(depth)]]),
    });
    channels[key] = { id, seq: 0, writer: new MessageWriter(parsedDefinition(type)), count: 0 };
  }
  await addChannel("clock", "/clock", "rosgraph_msgs/msg/Clock", 1);
  await addChannel("imu", topic("imu"), "sensor_msgs/msg/Imu", 5);
  await addChannel("joints", topic("joint_states"), "sensor_msgs/msg/JointState", 5);
  await addChannel("sample", topic("sensor_sample"), "legwheel_msgs/msg/SensorSample", 10);
  await addChannel("truth", topic("ground_truth"), "legwheel_msgs/msg/GroundTruth", 10);
  if (estimates) await addChannel("estimate", topic("contact_estimate"), "legwheel_msgs/msg/ContactEstimate", 10);
  await addChannel("tf", "/tf", "tf2_msgs/msg/TFMessage", 100);
  await addChannel("scene", topic("scene"), "foxglove_msgs/msg/SceneUpdate", 10);

  async function put(key, logTime, msg) {
    const ch = channels[key];
    await writer.addMessage({
      channelId: ch.id,
      sequence: ch.seq++,
      logTime,
      publishTime: logTime,
      data: ch.writer.writeMessage(msg),
    });
    ch.count++;
  }

  const robotId = (i) => sensors.col.robot_id[i];
  const sampleMsg = projectMessageBuilder(parsedDefinition("legwheel_msgs/msg/SensorSample"), sensors);
  const truthRow = rowBySeq(truth);
  const legsRow = rowBySeq(legs);
  const estRow = estimates ? rowBySeq(estimates) : new Map();
  const truthMsg = projectMessageBuilder(parsedDefinition("legwheel_msgs/msg/GroundTruth"), truth, {
    robot_id: (i) => robotId(Math.min(i, sensors.rows - 1)),
  });
  const estMsg = estimates
    ? projectMessageBuilder(parsedDefinition("legwheel_msgs/msg/ContactEstimate"), estimates)
    : null;
  const xs = truth.col.p_WB_x;
  let xMin = Infinity, xMax = -Infinity;
  for (let i = 0; i < truth.rows; i++) { xMin = Math.min(xMin, xs[i]); xMax = Math.max(xMax, xs[i]); }

  for (let i = 0; i < sensors.rows; i++) {
    const seq = sensors.col.seq[i];
    const stamp = rosTime(sensors.col.stamp_s[i]);
    const t = timeNs(stamp);
    await put("clock", t, { clock: stamp });
    await put("imu", t, imuMessage(sensors, i, baseFrame));
    await put("joints", t, jointStateMessage(sensors, i));
    await put("sample", t, sampleMsg(i));
    const it = truthRow.get(seq);
    if (it !== undefined) {
      await put("truth", t, truthMsg(it));
      await put("tf", t, tfMessage(truth, it, "world", baseFrame));
    }
    const ie = estRow.get(seq);
    if (ie !== undefined) await put("estimate", t, estMsg(ie));
    const il = legsRow.get(seq);
    if (it !== undefined && il !== undefined) {
      await put("scene", t, sceneUpdateMessage(rec, it, il, ie ?? -1, stamp, { xMin, xMax }));
    }
  }
  await writer.end();
  writable.close();
  const counts = Object.fromEntries(Object.entries(channels).map(([k, c]) => [k, c.count]));
  return { file: out, counts, messages: Object.values(counts).reduce((a, b) => a + b, 0), seconds: (performance.now() - t0) / 1000 };
}

async function main() {
  let opts;
  try {
    opts = parseArgs(process.argv.slice(2));
    const r = await exportMcap(opts);
    console.log(`export_mcap: ${r.file}: ${r.messages} messages (${Object.entries(r.counts).map(([k, v]) => `${k} ${v}`).join(", ")}) in ${r.seconds.toFixed(2)} s`);
  } catch (e) {
    console.error(`export_mcap: error: ${e.message}`);
    process.exit(1);
  }
}

if (import.meta.url === `file://${process.argv[1]}`) main();
