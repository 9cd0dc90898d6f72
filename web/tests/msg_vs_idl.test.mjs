// The project's ROS 2 .msg files parse with @foxglove/rosmsg (ROS 2 grammar), and their fields
// (order, type, fixed array length) match the IDL that goes on the wire (idl/legwheel_msgs).
// The standard types of web/msg are checked against idl/<pkg>/msg/*.idl where the IDL exists.
//   node msg_vs_idl.test.mjs BUILD_DIR REPO_ROOT
import fs from "node:fs";
import path from "node:path";
import { parse } from "@foxglove/rosmsg";
import { finish, testArgs } from "./procs.mjs";
import { ros2Definition } from "../src/ros2_schemas.mjs";

const { root } = testArgs();
const failures = [];

const IDL_TYPES = {
  double: "float64", float: "float32", boolean: "bool", octet: "uint8", char: "char", string: "string",
  "unsigned long long": "uint64", "long long": "int64", "unsigned long": "uint32", long: "int32",
  "unsigned short": "uint16", short: "int16", int8: "int8", uint8: "uint8", int16: "int16",
  uint16: "uint16", int32: "int32", uint32: "uint32", int64: "int64", uint64: "uint64",
};

// Members of the one struct of an IDL file: [{name, type, arrayLength, isArray}].
function idlFields(file) {
  const text = fs.readFileSync(file, "utf8").replace(/\/\/.*$/gm, "");
  const body = /struct\s+\w+\s*\{([^}]*)\}/.exec(text);
  if (!body) throw new Error(`${file}: no struct`);
  const out = [];
  for (const decl of body[1].split(";").map((d) => d.trim()).filter(Boolean)) {
    let m = /^sequence<\s*([\w:\s]+?)\s*>\s+(\w+)$/.exec(decl);
    if (m) {
      out.push({ name: m[2], type: mapType(m[1]), isArray: true, arrayLength: undefined });
      continue;
    }
    m = /^([\w:\s]+?)\s+(\w+)\s*(?:\[(\d+)\])?$/.exec(decl);
    if (!m) throw new Error(`${file}: cannot read member '${decl}'`);
    out.push({ name: m[2], type: mapType(m[1]), isArray: m[3] !== undefined, arrayLength: m[3] ? Number(m[3]) : undefined });
  }
  return out;
}

function mapType(t) {
  t = t.trim().replace(/\s+/g, " ");
  if (IDL_TYPES[t]) return IDL_TYPES[t];
  const m = /^(\w+)::msg::dds_::(\w+)_$/.exec(t);
  if (m && m[1] === "builtin_interfaces") return m[2].toLowerCase(); // rosmsg's time / duration
  if (m) return `${m[1]}/${m[2]}`;
  throw new Error(`unknown IDL type '${t}'`);
}

// The .msg file is parsed with the files of the types it uses appended (rosbag2's layout).
function parseMsg(msgFile, pkg) {
  const type = `${pkg}/${path.basename(msgFile, ".msg")}`;
  const text = ros2Definition(type);
  if (!text.startsWith(fs.readFileSync(msgFile, "utf8"))) throw new Error(`${type}: definition does not start with ${msgFile}`);
  return parse(text, { ros2: true });
}

function compare(msgFile, idlFile, pkg) {
  let defs;
  try {
    defs = parseMsg(msgFile, pkg);
  } catch (e) {
    failures.push(`${msgFile}: @foxglove/rosmsg cannot parse it: ${e.message}`);
    return 0;
  }
  const msg = defs[0].definitions.filter((f) => !f.isConstant);
  const idl = idlFields(idlFile);
  const rel = path.relative(root, msgFile);
  if (msg.length !== idl.length) failures.push(`${rel}: ${msg.length} fields, the IDL has ${idl.length}`);
  for (let i = 0; i < Math.min(msg.length, idl.length); i++) {
    const a = msg[i];
    const b = idl[i];
    let type = a.type;
    if (a.isComplex && !type.includes("/")) type = `${pkg}/${type}`;
    type = type.replace("/msg/", "/");
    if (a.name !== b.name.toLowerCase()) failures.push(`${rel} field ${i}: '${a.name}' vs IDL '${b.name}'`);
    if (type !== b.type) failures.push(`${rel} field ${a.name}: type ${type} vs IDL ${b.type}`);
    if (!!a.isArray !== b.isArray || a.arrayLength !== b.arrayLength) {
      failures.push(`${rel} field ${a.name}: array ${a.isArray ? `[${a.arrayLength ?? ""}]` : "no"} vs IDL ${b.isArray ? `[${b.arrayLength ?? ""}]` : "no"}`);
    }
  }
  return msg.length;
}

let files = 0;
let fields = 0;
const own = path.join(root, "idl/legwheel_msgs/msg");
for (const f of fs.readdirSync(own).filter((x) => x.endsWith(".msg")).sort()) {
  const idl = path.join(own, f.replace(/\.msg$/, ".idl"));
  if (!fs.existsSync(idl)) { failures.push(`${f}: no IDL twin`); continue; }
  fields += compare(path.join(own, f), idl, "legwheel_msgs");
  files++;
}
if (files < 5) failures.push(`only ${files} legwheel_msgs .msg files found in ${own}`);
const std = path.join(root, "web/msg");
for (const pkg of fs.readdirSync(std).filter((p) => fs.statSync(path.join(std, p)).isDirectory())) {
  for (const f of fs.readdirSync(path.join(std, pkg)).filter((x) => x.endsWith(".msg"))) {
    const idl = path.join(root, "idl", pkg, "msg", f.replace(/\.msg$/, ".idl"));
    const msgFile = path.join(std, pkg, f);
    if (fs.existsSync(idl)) {
      fields += compare(msgFile, idl, pkg);
      files++;
    } else {
      try { parseMsg(msgFile, pkg); files++; } catch (e) { failures.push(`${msgFile}: ${e.message}`); }
    }
  }
}
console.log(`${files} .msg files parsed, ${fields} fields compared with the IDL`);
finish(failures, "msg vs idl");
