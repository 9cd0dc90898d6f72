// build_page: the self-contained 3D replay page (one HTML file: the bundled JS and the runs'
// data inlined, opens from file:// without a server or network).
//
//   node web/src/build_page.mjs --out report.html [--rate HZ] NAME=DIR [NAME=DIR ...]
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import * as esbuild from "esbuild";
import { loadRecording } from "./recording.mjs";
import { pageData } from "./page_data.mjs";

const HERE = path.dirname(fileURLToPath(import.meta.url));

/** The page's JS, bundled (three.js included) as one IIFE. */
export async function bundlePage() {
  const r = await esbuild.build({
    entryPoints: [path.join(HERE, "page", "main.js")],
    bundle: true, format: "iife", minify: true, write: false, target: "es2020", legalComments: "none",
    logLevel: "silent",
  });
  return r.outputFiles[0].text;
}

/** Writes the page for runs [{name, dir}] to `out`; returns its size in bytes. */
export async function buildPage({ out, runs, rateHz = 100 }) {
  const legsEvery = Math.max(1, Math.round(1000 / rateHz)); // 1 kHz recordings
  const data = runs.map(({ name, dir }) => pageData(name, loadRecording(dir, { legsEvery }), { rateHz }));
  const template = fs.readFileSync(path.join(HERE, "page", "template.html"), "utf8");
  // "</" never appears inside the inlined script blocks.
  const json = JSON.stringify({ runs: data }).replace(/<\//g, "<\\/");
  const js = (await bundlePage()).replace(/<\/script/gi, "<\\/script");
  const html = template
    .replace("__TITLE__", `legwheel-contact replay: ${runs.map((r) => r.name).join(", ")}`)
    .replace("__DATA__", () => json)
    .replace("__BUNDLE__", () => js);
  fs.writeFileSync(out, html);
  return html.length;
}

async function main() {
  const argv = process.argv.slice(2);
  const usage = "usage: build_page --out FILE [--rate HZ] NAME=DIR [NAME=DIR ...]";
  let out = null;
  let rateHz = 100;
  const runs = [];
  try {
    for (let i = 0; i < argv.length; i++) {
      if (argv[i] === "--out") out = argv[++i];
      else if (argv[i] === "--rate") {
        rateHz = Number(argv[++i]);
        if (!(rateHz >= 1 && rateHz <= 1000)) throw new Error(`--rate: ${argv[i]} is out of range [1, 1000] Hz`);
      } else if (argv[i].includes("=")) {
        const [name, dir] = argv[i].split("=");
        runs.push({ name, dir });
      } else throw new Error(`unexpected argument '${argv[i]}'; ${usage}`);
    }
    if (!out || runs.length === 0) throw new Error(usage);
    const t0 = performance.now();
    const bytes = await buildPage({ out, runs, rateHz });
    console.log(`build_page: ${out}: ${(bytes / 1e6).toFixed(1)} MB, ${runs.length} run(s), ${((performance.now() - t0) / 1000).toFixed(1)} s`);
  } catch (e) {
    console.error(`build_page: error: ${e.message}`);
    process.exit(1);
  }
}

if (import.meta.url === `file://${process.argv[1]}`) main();
