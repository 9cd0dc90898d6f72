// The MCAP export read back by independent readers: @mcap/core's indexed reader and
// @foxglove/rosmsg2-serialization's CDR reader built from the schema text stored in the file.
// Every message's values must equal the CSV recording, and the summary's counts the messages.
//   node mcap_export.test.mjs BUILD_DIR REPO_ROOT RECORDING_DIR
import fs from "node:fs";
import path from "node:path";
import { McapIndexedReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { readCsv } from "../src/recording.mjs";
import { finish, testArgs } from "./procs.mjs";
import { exportMcap } from "../src/export_mcap.mjs";

const args = testArgs();
const [dir] = args.rest;
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); return ok; };
const LEGS = ["LF", "RF", "RH", "LH"];
const MOTORS = ["LF_R", "LF_L", "RF_R", "RF_L", "RH_R", "RH_L", "LH_R", "LH_L"];

const out = path.join(dir, "test_export.mcap");
const cpu0 = process.cpuUsage();
const t0 = performance.now();
const result = await exportMcap({ dir, out });
const wallS = (performance.now() - t0) / 1000;
const cpu = process.cpuUsage(cpu0);
const sensors = readCsv(path.join(dir, "sensors.csv"));
const truth = readCsv(path.join(dir, "truth.csv"));
const estimates = readCsv(path.join(dir, "estimates.csv"));
const simS = sensors.col.stamp_s[sensors.rows - 1] - sensors.col.stamp_s[0];
console.log(`export of a ${simS.toFixed(1)} s recording: ${wallS.toFixed(2)} s wall, ${((cpu.user + cpu.system) / 1e6).toFixed(2)} s CPU, ${(fs.statSync(out).size / 1e6).toFixed(1)} MB, ${result.messages} messages`);

// --- read back -------------------------------------------------------------------------------
const fd = fs.openSync(out, "r");
const readable = {
  size: async () => BigInt(fs.fstatSync(fd).size),
  read: async (offset, size) => {
    const buf = Buffer.alloc(Number(size));
    fs.readSync(fd, buf, 0, Number(size), Number(offset));
    return buf;
  },
};
const reader = await McapIndexedReader.Initialize({ readable });
check(reader.header.profile === "ros2", `header profile '${reader.header.profile}', expected ros2`);
const expectTypes = {
  "/clock": "rosgraph_msgs/msg/Clock", "/corgi/imu": "sensor_msgs/msg/Imu",
  "/corgi/joint_states": "sensor_msgs/msg/JointState", "/corgi/sensor_sample": "legwheel_msgs/msg/SensorSample",
  "/corgi/ground_truth": "legwheel_msgs/msg/GroundTruth", "/corgi/contact_estimate": "legwheel_msgs/msg/ContactEstimate",
  "/tf": "tf2_msgs/msg/TFMessage", "/corgi/scene": "foxglove_msgs/msg/SceneUpdate",
};
const decoders = new Map();
const byTopic = {};
for (const ch of reader.channelsById.values()) {
  const schema = reader.schemasById.get(ch.schemaId);
  byTopic[ch.topic] = ch.id;
  check(expectTypes[ch.topic] === schema.name, `channel ${ch.topic}: schema ${schema.name}, expected ${expectTypes[ch.topic]}`);
  check(ch.messageEncoding === "cdr", `${ch.topic}: message encoding ${ch.messageEncoding}`);
  check(schema.encoding === "ros2msg", `${schema.name}: schema encoding ${schema.encoding}`);
  const text = new TextDecoder().decode(schema.data);
  if (!["rosgraph_msgs/msg/Clock", "legwheel_msgs/msg/SensorSample"].includes(schema.name)) {
    check(/\n={80}\nMSG: [a-z_]+\/[A-Za-z]+\n/.test(text), `${schema.name}: no rosbag2 "MSG: pkg/Type" dependency sections`);
  }
  decoders.set(ch.id, new MessageReader(parse(text, { ros2: true })));
}
for (const t of Object.keys(expectTypes)) check(t in byTopic, `no channel ${t}`);

const counts = new Map();
const got = {};
for (const t of Object.keys(expectTypes)) got[t] = [];
let previousLogTime = -1n;
for await (const m of reader.readMessages()) {
  counts.set(m.channelId, (counts.get(m.channelId) ?? 0) + 1);
  const topic = reader.channelsById.get(m.channelId).topic;
  if (m.logTime < previousLogTime) check(false, `${topic}: log time goes back`);
  previousLogTime = m.logTime;
  const msg = decoders.get(m.channelId).readMessage(m.data);
  got[topic].push({ logTime: m.logTime, msg });
}
fs.closeSync(fd);

// --- summary counts -----------------------------------------------------------------------------
const stats = reader.statistics;
let total = 0;
for (const [id, n] of counts) {
  total += n;
  check(stats.channelMessageCounts.get(id) === BigInt(n), `summary count of ${reader.channelsById.get(id).topic}: ${stats.channelMessageCounts.get(id)} vs ${n} read`);
}
check(stats.messageCount === BigInt(total), `summary messageCount ${stats.messageCount} vs ${total} read`);
check(stats.channelCount === Object.keys(expectTypes).length, `summary channelCount ${stats.channelCount}`);
for (const t of ["/clock", "/corgi/imu", "/corgi/joint_states", "/corgi/sensor_sample"]) {
  check(got[t].length === sensors.rows, `${t}: ${got[t].length} messages for ${sensors.rows} samples`);
}
check(got["/corgi/ground_truth"].length === truth.rows, `ground_truth: ${got["/corgi/ground_truth"].length} for ${truth.rows} rows`);
check(got["/corgi/contact_estimate"].length === estimates.rows, `contact_estimate: ${got["/corgi/contact_estimate"].length} for ${estimates.rows} rows`);
check(got["/corgi/scene"].length >= sensors.rows / 10 - 1, `scene: only ${got["/corgi/scene"].length} updates`);

// --- values against the CSV -------------------------------------------------------------------
const stampNs = (t) => {
  const sec = Math.floor(t);
  const ns = Math.round((t - sec) * 1e9);
  return BigInt(sec) * 1000000000n + BigInt(ns);
};
const rosNs = (s) => BigInt(s.sec) * 1000000000n + BigInt(s.nanosec);
let bad = 0;
const eq = (a, b, what) => {
  if (a !== b && bad++ < 10) failures.push(`${what}: ${a} in the MCAP, ${b} in the CSV`);
};
const s = sensors.col;
for (let i = 0; i < sensors.rows; i++) {
  const imu = got["/corgi/imu"][i];
  const t = stampNs(s.stamp_s[i]);
  eq(imu.logTime, t, `imu ${i} log time`);
  eq(rosNs(imu.msg.header.stamp), t, `imu ${i} stamp`);
  eq(imu.msg.orientation.w, s.q_WB_w[i], `imu ${i} orientation.w`);
  eq(imu.msg.orientation.z, s.q_WB_z[i], `imu ${i} orientation.z`);
  eq(imu.msg.angular_velocity.x, s.gyro_B_x[i], `imu ${i} angular_velocity.x`);
  eq(imu.msg.linear_acceleration.z, s.accel_B_z[i], `imu ${i} linear_acceleration.z`);
  const js = got["/corgi/joint_states"][i].msg;
  MOTORS.forEach((mtr, k) => {
    eq(js.name[k], mtr, `joint_states ${i} name ${k}`);
    eq(js.position[k], s[`motor_angle_rad_${mtr}`][i], `joint_states ${i} position ${mtr}`);
    eq(js.effort[k], s[`motor_torque_nm_${mtr}`][i], `joint_states ${i} effort ${mtr}`);
  });
  const ss = got["/corgi/sensor_sample"][i].msg;
  eq(ss.seq, BigInt(s.seq[i]), `sensor_sample ${i} seq`);
  eq(ss.stamp_s, s.stamp_s[i], `sensor_sample ${i} stamp_s`);
  eq(ss.motor_torque_nm[7], s.motor_torque_nm_LH_L[i], `sensor_sample ${i} motor_torque_nm[7]`);
  eq(ss.q_wb[0], s.q_WB_w[i], `sensor_sample ${i} q_wb[0]`);
  eq(rosNs(got["/clock"][i].msg.clock), t, `clock ${i}`);
}
const e = estimates.col;
for (let i = 0; i < estimates.rows; i++) {
  const m = got["/corgi/contact_estimate"][i];
  eq(m.msg.seq, BigInt(e.seq[i]), `contact_estimate ${i} seq`);
  eq(m.logTime, stampNs(e.stamp_s[i]), `contact_estimate ${i} log time`);
  eq(m.msg.status, e.status[i], `contact_estimate ${i} status`);
  LEGS.forEach((leg, k) => {
    const l = m.msg.legs[k];
    eq(l.state, e[`${leg}_state`][i], `contact_estimate ${i} ${leg} state`);
    eq(l.p_contact_b[0], e[`${leg}_p_contact_B_x`][i], `contact_estimate ${i} ${leg} p_contact_b x`);
    eq(l.p_contact_b[2], e[`${leg}_p_contact_B_z`][i], `contact_estimate ${i} ${leg} p_contact_b z`);
    eq(l.p_contact_h[1], e[`${leg}_p_contact_H_z`][i], `contact_estimate ${i} ${leg} p_contact_h z`);
    eq(l.f_rm_valid, e[`${leg}_f_rm_valid`][i] !== 0, `contact_estimate ${i} ${leg} f_rm_valid`);
  });
}
const c = truth.col;
for (let i = 0; i < truth.rows; i++) {
  const g = got["/corgi/ground_truth"][i].msg;
  eq(g.seq, BigInt(c.seq[i]), `ground_truth ${i} seq`);
  eq(g.p_wb[2], c.p_WB_z[i], `ground_truth ${i} p_wb z`);
  LEGS.forEach((leg, k) => {
    eq(g.legs[k].contact, c[`${leg}_contact`][i] !== 0, `ground_truth ${i} ${leg} contact`);
    eq(g.legs[k].p_contact_w[0], c[`${leg}_p_contact_W_x`][i], `ground_truth ${i} ${leg} p_contact_w x`);
  });
  const tf = got["/tf"][i].msg.transforms[0];
  eq(tf.header.frame_id, "world", `tf ${i} parent`);
  eq(tf.child_frame_id, "corgi/base_link", `tf ${i} child`);
  eq(tf.transform.translation.x, c.p_WB_x[i], `tf ${i} translation x`);
  eq(tf.transform.rotation.w, c.q_WB_w[i], `tf ${i} rotation w`);
}
// The scene's legs start at the hips: the first bar's first point is O = p_WB + R_WB p_BoH_B.
const scene = JSON.parse(fs.readFileSync(path.join(dir, "scene.json"), "utf8"));
const first = got["/corgi/scene"][0].msg;
const ids = first.entities.map((x) => x.id);
for (const id of ["leg_LF", "leg_RF", "leg_RH", "leg_LH", "body", "terrain"]) check(ids.includes(id), `scene lacks entity ${id}`);
const lf = first.entities.find((x) => x.id === "leg_LF");
check(lf.lines.length === 2 * (scene.bars.length + scene.rims.length), `leg_LF has ${lf.lines.length} lines`);
const o = lf.lines[0].points[0];
const hip = scene.p_BoH_B_m[0];
check(Math.abs(o.x - (c.p_WB_x[0] + hip[0])) < 0.02 && Math.abs(o.y - (c.p_WB_y[0] + hip[1])) < 0.02 && Math.abs(o.z - c.p_WB_z[0]) < 0.02,
  `LF bar starts at (${o.x}, ${o.y}, ${o.z}), not at the LF hip`);
console.log(`read back ${total} messages on ${counts.size} channels; compared ${sensors.rows} samples, ${truth.rows} truths, ${estimates.rows} estimates with the CSVs`);
finish(failures, "mcap export");
