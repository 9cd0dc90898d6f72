// ROS 2 message definitions as rosbag2 stores them in MCAP (schema encoding "ros2msg"): the
// type's own text, then every type it depends on, each after a line of 80 '=' and a line
// "MSG: pkg/Type". The project's types come from idl/legwheel_msgs/msg/*.msg, the standard
// ROS 2 types from web/msg/<pkg>/<Type>.msg, foxglove_msgs/SceneUpdate from @foxglove/schemas.
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { parse } from "@foxglove/rosmsg";
import { foxgloveMessageSchemas, generateRosMsgMergedSchema } from "@foxglove/schemas/internal.js";

const HERE = path.dirname(fileURLToPath(import.meta.url));
export const MSG_DIR = path.resolve(HERE, "../../idl/legwheel_msgs/msg");
const SEPARATOR = "=".repeat(80);

export const STD_MSG_DIR = path.resolve(HERE, "../msg");

/** The .msg text of a project type (legwheel_msgs/<Name>). */
export function projectMsgText(name) {
  const file = path.join(MSG_DIR, `${name}.msg`);
  return fs.readFileSync(file, "utf8");
}

function ownText(type) {
  const [pkg, name] = type.split("/");
  if (pkg === "legwheel_msgs") return projectMsgText(name);
  const file = path.join(STD_MSG_DIR, pkg, `${name}.msg`);
  if (!fs.existsSync(file)) throw new Error(`no message definition for ${type} (looked for ${file})`);
  return fs.readFileSync(file, "utf8");
}

// Complex field types of one definition text, resolved to pkg/Type (a bare name is in the
// same package, "Header" is std_msgs/Header as in ROS).
function dependencies(type, text) {
  const pkg = type.split("/")[0];
  const deps = [];
  for (const raw of text.split("\n")) {
    const line = raw.replace(/#.*/, "").trim();
    if (!line) continue;
    const t = line.split(/\s+/)[0].replace(/\[.*\]$/, "");
    if (/^(bool|byte|char|u?int(8|16|32|64)|float(32|64)|string|wstring|time|duration)$/.test(t)) continue;
    if (line.split(/\s+/)[1]?.includes("=")) continue; // a constant
    if (t.includes("/")) deps.push(t.replace("/msg/", "/"));
    else deps.push(t === "Header" ? "std_msgs/Header" : `${pkg}/${t}`);
  }
  return deps;
}

/** rosbag2's concatenated definition of `type` ("pkg/msg/Name" or "pkg/Name"). */
export function ros2Definition(type) {
  const root = type.replace("/msg/", "/");
  if (root === "foxglove_msgs/SceneUpdate") {
    return generateRosMsgMergedSchema(foxgloveMessageSchemas.SceneUpdate, { rosVersion: 2 });
  }
  const seen = new Set([root]);
  const order = [];
  const queue = dependencies(root, ownText(root));
  while (queue.length) {
    const dep = queue.shift();
    if (seen.has(dep)) continue;
    seen.add(dep);
    order.push(dep);
    queue.push(...dependencies(dep, ownText(dep)));
  }
  let text = ownText(root);
  for (const dep of order) text += `${SEPARATOR}\nMSG: ${dep}\n${ownText(dep)}`;
  return text;
}

/** Parsed definitions (@foxglove/rosmsg, ROS 2 grammar) for the CDR writer and reader. */
export function parsedDefinition(type) {
  return parse(ros2Definition(type), { ros2: true });
}
