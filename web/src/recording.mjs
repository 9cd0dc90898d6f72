// Reads a sim_server recording folder (sensors.csv, truth.csv, estimates.csv, legs.csv,
// scene.json, summary.json) into column arrays: { columns: [names], col: {name: Float64Array},
// rows: n }. seq columns are exact integers below 2^53, so Float64 holds them.
import fs from "node:fs";
import path from "node:path";

export const LEGS = ["LF", "RF", "RH", "LH"];
export const MOTORS = ["LF_R", "LF_L", "RF_R", "RF_L", "RH_R", "RH_L", "LH_R", "LH_L"];

export class RecordingError extends Error {}

/**
 * Parses one CSV recording (every `every`-th data row from the first, default all); throws
 * RecordingError naming the file and line on a bad row.
 */
export function readCsv(file, { every = 1 } = {}) {
  let text;
  try {
    text = fs.readFileSync(file, "utf8");
  } catch (e) {
    throw new RecordingError(`${file}: cannot read (${e.code ?? e.message})`);
  }
  const lines = text.split("\n");
  const columns = lines[0].trim().split(",");
  if (columns.length < 2) throw new RecordingError(`${file}: no header row`);
  let last = lines.length - 1;
  while (last > 0 && lines[last].trim() === "") last--;
  const n = Math.ceil(last / every);
  const col = {};
  for (const c of columns) col[c] = new Float64Array(n);
  const arrays = columns.map((c) => col[c]);
  for (let i = 1, r = 0; i <= last; i += every, r++) {
    const cells = lines[i].split(",");
    if (cells.length !== columns.length) {
      throw new RecordingError(`${file}:${i + 1}: ${cells.length} columns, expected ${columns.length}`);
    }
    for (let j = 0; j < cells.length; j++) {
      const v = Number(cells[j]);
      if (Number.isNaN(v) && cells[j].trim() !== "nan") {
        throw new RecordingError(`${file}:${i + 1}: column '${columns[j]}': cannot parse '${cells[j]}'`);
      }
      arrays[j][r] = v;
    }
  }
  return { file, columns, col, rows: n };
}

/**
 * The folder's files; estimates and legs are null when the recording lacks them. legs.csv is
 * large (the joint points of every sample): `legsEvery` keeps every n-th of its rows.
 */
export function loadRecording(dir, { needLegs = true, legsEvery = 1 } = {}) {
  const p = (f) => path.join(dir, f);
  if (!fs.existsSync(dir)) throw new RecordingError(`${dir}: no such recording folder`);
  const rec = {
    dir,
    sensors: readCsv(p("sensors.csv")),
    truth: readCsv(p("truth.csv")),
    estimates: fs.existsSync(p("estimates.csv")) ? readCsv(p("estimates.csv")) : null,
    legs: fs.existsSync(p("legs.csv")) ? readCsv(p("legs.csv"), { every: legsEvery }) : null,
    scene: fs.existsSync(p("scene.json")) ? JSON.parse(fs.readFileSync(p("scene.json"), "utf8")) : null,
    summary: fs.existsSync(p("summary.json")) ? JSON.parse(fs.readFileSync(p("summary.json"), "utf8")) : {},
  };
  if (needLegs && (!rec.legs || !rec.scene)) {
    throw new RecordingError(
      `${dir}: no legs.csv / scene.json (the simulated joint points); record it again with this ` +
        `sim_server (--record DIR writes them)`,
    );
  }
  return rec;
}

/** Index of the row whose seq column equals seq in table t (rows are in seq order). */
export function rowBySeq(t) {
  const m = new Map();
  const s = t.col.seq;
  for (let i = 0; i < t.rows; i++) m.set(s[i], i);
  return m;
}
