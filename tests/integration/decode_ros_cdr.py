#!/usr/bin/env python3
"""Independent XCDR1 (CDR_LE) decoder of sensor_msgs/Imu, sensor_msgs/JointState and
rosgraph_msgs/Clock payloads as tshark extracts them, written from the ROS 2 message definitions
(not from the project's IDL). Checks that the layout is the ROS one: it must consume the payload
exactly and give plausible values. Usage: decode_ros_cdr.py <tshark fields file>
(lines: topic<TAB>encap_kind<TAB>hex payload)."""
import struct
import sys


class Cdr:
    def __init__(self, data):
        self.d, self.p = data, 0

    def align(self, n):
        self.p += (-self.p) % n

    def take(self, fmt, size):
        self.align(size)
        v = struct.unpack_from("<" + fmt, self.d, self.p)[0]
        self.p += size
        return v

    def i32(self): return self.take("i", 4)
    def u32(self): return self.take("I", 4)
    def f64(self): return self.take("d", 8)

    def string(self):
        n = self.u32()
        s = self.d[self.p:self.p + n]
        self.p += n
        assert n >= 1 and s[-1] == 0, "string not NUL-terminated"
        return s[:-1].decode()

    def time(self): return (self.i32(), self.u32())
    def header(self): return {"stamp": self.time(), "frame_id": self.string()}
    def doubles(self, n): return [self.f64() for _ in range(n)]
    def seq_doubles(self): return self.doubles(self.u32())
    def seq_strings(self): return [self.string() for _ in range(self.u32())]


def imu(c):
    return {"header": c.header(), "orientation_xyzw": c.doubles(4), "orientation_cov": c.doubles(9),
            "angular_velocity": c.doubles(3), "angular_velocity_cov": c.doubles(9),
            "linear_acceleration": c.doubles(3), "linear_acceleration_cov": c.doubles(9)}


def joint_state(c):
    return {"header": c.header(), "name": c.seq_strings(), "position": c.seq_doubles(),
            "velocity": c.seq_doubles(), "effort": c.seq_doubles()}


def clock(c): return {"clock": c.time()}


DECODERS = {"imu": imu, "joint_states": joint_state, "clock": clock}


def main():
    seen, ok = {}, True
    for line in open(sys.argv[1]):
        parts = line.rstrip("\n").split("\t")
        if len(parts) < 3 or not parts[2]:
            continue
        topics, kinds, payloads = parts[0].split(","), parts[1].split(","), parts[2].split(",")
        for topic, kind, payload in zip(topics, kinds, payloads):
            leaf = topic.rsplit("/", 1)[-1]
            if leaf not in DECODERS or kind != "0x0001":
                continue
            c = Cdr(bytes.fromhex(payload.replace(":", "")))
            msg = DECODERS[leaf](c)
            rest = len(c.d) - c.p
            if rest >= 4:  # RTPS pads the payload to 4 bytes; more means a layout mismatch
                print(f"{topic}: {rest} bytes left after decoding: layout differs from ROS 2")
                ok = False
            seen.setdefault(topic, msg)
    for topic, msg in sorted(seen.items()):
        print(topic, msg)
    imu_msgs = [m for t, m in seen.items() if t.endswith("/imu")]
    js_msgs = [m for t, m in seen.items() if t.endswith("/joint_states")]
    if not imu_msgs or not js_msgs or "rt/clock" not in seen:
        print("missing decoded samples of imu / joint_states / clock")
        return 1
    q = imu_msgs[0]["orientation_xyzw"]
    if abs(sum(v * v for v in q) - 1.0) > 1e-6 or abs(imu_msgs[0]["linear_acceleration"][2] - 9.81) > 1.0:
        print("implausible Imu values (quaternion norm or gravity)")
        ok = False
    if js_msgs[0]["name"][:2] != ["LF_R", "LF_L"] or len(js_msgs[0]["position"]) != 8:
        print("unexpected JointState names/positions")
        ok = False
    print("payload decode passed" if ok else "payload decode FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
