// ROS 2 messages (plain objects for @foxglove/rosmsg2-serialization's MessageWriter) from one
// row of a recording: the project's types field by field from their parsed .msg definitions
// (CSV column = field name, case-insensitive, "_<suffix>" per array element, legs prefixed
// "<leg>_"), and the standard types the simulator also publishes over DDS.
import { LEGS, MOTORS } from "./recording.mjs";

/** ROS time {sec, nanosec} of a time in seconds (as the transport's ToRosTime). */
export function rosTime(t_s) {
  if (!(t_s > 0)) return { sec: 0, nanosec: 0 };
  let sec = Math.floor(t_s);
  let ns = Math.round((t_s - sec) * 1e9);
  if (ns >= 1e9) {
    sec += 1;
    ns -= 1e9;
  }
  return { sec, nanosec: ns };
}

/** Nanoseconds (bigint) of a ROS time: the MCAP log time of a sample. */
export function timeNs(t) {
  return BigInt(t.sec) * 1000000000n + BigInt(t.nanosec);
}

// Column lookup of one table: exact (lower-case) names and, for arrays, the columns of a prefix.
function columnIndex(table) {
  const lower = new Map(table.columns.map((c) => [c.toLowerCase(), c]));
  return {
    scalar(name) {
      return lower.get(name.toLowerCase());
    },
    array(prefix, n) {
      const p = `${prefix.toLowerCase()}_`;
      const cols = table.columns.filter((c) => c.toLowerCase().startsWith(p));
      return cols.length === n ? cols : null;
    },
  };
}

const INT_TYPES = new Set(["int8", "uint8", "int16", "uint16", "int32", "uint32", "byte", "char"]);

function convert(type, v) {
  if (type === "bool") return v !== 0;
  if (type === "uint64" || type === "int64") return BigInt(Math.round(v));
  if (INT_TYPES.has(type)) return Math.round(v);
  return v;
}

/**
 * A builder of messages of a project type (parsed definitions `defs`, root first) from rows of
 * `table`. Fields without a column come from `defaults` (e.g. robot_id of the ground truth).
 * Throws naming the field when a column is missing and there is no default.
 */
export function projectMessageBuilder(defs, table, defaults = {}) {
  const byName = new Map(defs.filter((d) => d.name).map((d) => [d.name, d]));
  const idx = columnIndex(table);
  const col = table.col;
  // A compiled list of (field, getter) for a definition under a column prefix.
  function compile(def, prefix) {
    const out = [];
    for (const f of def.definitions) {
      if (f.isConstant) continue;
      const full = prefix + f.name;
      if (f.isComplex) {
        const sub = byName.get(f.type);
        if (f.isArray && f.arrayLength === LEGS.length) {
          const parts = LEGS.map((leg) => compile(sub, `${prefix}${leg}_`));
          out.push([f.name, (i) => parts.map((p) => build(p, i))]);
        } else {
          const part = compile(sub, `${full}_`);
          out.push([f.name, (i) => build(part, i)]);
        }
      } else if (f.isArray) {
        const cols = idx.array(full, f.arrayLength);
        if (!cols) throw new Error(`${table.file}: no ${f.arrayLength} columns '${full}_*' for field ${f.name}`);
        const arrs = cols.map((c) => col[c]);
        out.push([f.name, (i) => arrs.map((a) => convert(f.type, a[i]))]);
      } else {
        const c = idx.scalar(full);
        if (c) {
          const a = col[c];
          out.push([f.name, (i) => convert(f.type, a[i])]);
        } else if (f.name in defaults) {
          const d = defaults[f.name];
          out.push([f.name, (i) => convert(f.type, typeof d === "function" ? d(i) : d)]);
        } else {
          throw new Error(`${table.file}: no column '${full}' for field ${f.name}`);
        }
      }
    }
    return out;
  }
  function build(part, i) {
    const m = {};
    for (const [name, get] of part) m[name] = get(i);
    return m;
  }
  const root = compile(defs[0], "");
  return (i) => build(root, i);
}

const ZERO9 = new Array(9).fill(0);

/** sensor_msgs/Imu from sensors.csv row i, as the simulator publishes it (zero covariances). */
export function imuMessage(s, i, frameId) {
  const c = s.col;
  return {
    header: { stamp: rosTime(c.stamp_s[i]), frame_id: frameId },
    orientation: { x: c.q_WB_x[i], y: c.q_WB_y[i], z: c.q_WB_z[i], w: c.q_WB_w[i] },
    orientation_covariance: ZERO9,
    angular_velocity: { x: c.gyro_B_x[i], y: c.gyro_B_y[i], z: c.gyro_B_z[i] },
    angular_velocity_covariance: ZERO9,
    linear_acceleration: { x: c.accel_B_x[i], y: c.accel_B_y[i], z: c.accel_B_z[i] },
    linear_acceleration_covariance: ZERO9,
  };
}

/** sensor_msgs/JointState: the eight motors' angles and torques (no velocities, as over DDS). */
export function jointStateMessage(s, i) {
  const c = s.col;
  return {
    header: { stamp: rosTime(c.stamp_s[i]), frame_id: "" },
    name: MOTORS,
    position: MOTORS.map((m) => c[`motor_angle_rad_${m}`][i]),
    velocity: [],
    effort: MOTORS.map((m) => c[`motor_torque_nm_${m}`][i]),
  };
}

/** tf2_msgs/TFMessage: world -> base frame from the true body pose of truth.csv row i. */
export function tfMessage(t, i, parent, child) {
  const c = t.col;
  return {
    transforms: [{
      header: { stamp: rosTime(c.stamp_s[i]), frame_id: parent },
      child_frame_id: child,
      transform: {
        translation: { x: c.p_WB_x[i], y: c.p_WB_y[i], z: c.p_WB_z[i] },
        rotation: { x: c.q_WB_x[i], y: c.q_WB_y[i], z: c.q_WB_z[i], w: c.q_WB_w[i] },
      },
    }],
  };
}
