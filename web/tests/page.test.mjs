// The replay page in headless Chromium (playwright-core, Debian's chromium), opened from the
// file system with every network request refused: no console errors, a canvas that is not
// blank, legs that move when the slider is scrubbed, a misdetection click that jumps there; the
// frame rate while playing is printed (not asserted) and a screenshot kept beside the page.
//   node page.test.mjs BUILD_DIR REPO_ROOT RECORDING_DIR OUT_DIR
import fs from "node:fs";
import path from "node:path";
import { buildPage } from "../src/build_page.mjs";
import { openPage } from "../src/browser.mjs";
import { finish, testArgs } from "./procs.mjs";

const { rest } = testArgs();
const [recording, outDir] = rest;
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); return ok; };
fs.mkdirSync(outDir, { recursive: true });
const html = path.join(outDir, "report.html");
const bytes = await buildPage({ out: html, runs: [{ name: "trot", dir: recording }] });
console.log(`page: ${html}, ${(bytes / 1e6).toFixed(2)} MB`);

const b = await openPage(`file://${html}`);
const { page } = b;
try {
  await page.waitForFunction(() => window.replay !== undefined, null, { timeout: 30000 });
  await page.waitForTimeout(300);

  // Pixel statistics of the WebGL canvas: many distinct, non-background pixels.
  const stats = await page.evaluate(() => {
    const src = document.querySelector("#viewport canvas");
    const c = document.createElement("canvas");
    c.width = src.width; c.height = src.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(src, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const bg = [d[0], d[1], d[2]];
    let differ = 0, sum = 0, sum2 = 0;
    const colors = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const l = 0.3 * d[i] + 0.59 * d[i + 1] + 0.11 * d[i + 2];
      sum += l; sum2 += l * l;
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) differ++;
      if (i % 40 === 0) colors.add((d[i] >> 4) * 256 + (d[i + 1] >> 4) * 16 + (d[i + 2] >> 4));
    }
    const n = d.length / 4;
    return { w: c.width, h: c.height, differFraction: differ / n, std: Math.sqrt(sum2 / n - (sum / n) ** 2), colors: colors.size };
  });
  console.log(`canvas ${stats.w}x${stats.h}: ${(100 * stats.differFraction).toFixed(1)} % non-background, luminance std ${stats.std.toFixed(1)}, ${stats.colors} colour bins`);
  check(stats.w > 300 && stats.h > 200, `canvas is ${stats.w}x${stats.h}`);
  check(stats.differFraction > 0.05 && stats.std > 5 && stats.colors > 20, `the canvas looks blank: ${JSON.stringify(stats)}`);

  // Scrubbing with the slider (a real click on it) moves the legs: the leg region differs.
  const slider = await page.locator("#scrub").boundingBox();
  const clickAt = async (fx) => {
    await page.mouse.click(slider.x + fx * slider.width, slider.y + slider.height / 2);
    await page.waitForTimeout(150);
    return page.evaluate(() => ({ t: window.replay.state().t, box: window.replay.legScreenBox() }));
  };
  const a = await clickAt(0.31);
  const b2 = await clickAt(0.33);
  check(b2.t > a.t, `the slider did not move the time (${a.t} -> ${b2.t})`);
  const box = {
    x: Math.floor(Math.min(a.box.x, b2.box.x)) - 4, y: Math.floor(Math.min(a.box.y, b2.box.y)) - 4,
    width: Math.ceil(Math.max(a.box.x + a.box.width, b2.box.x + b2.box.width) - Math.min(a.box.x, b2.box.x)) + 8,
    height: Math.ceil(Math.max(a.box.y + a.box.height, b2.box.y + b2.box.height) - Math.min(a.box.y, b2.box.y)) + 8,
  };
  check(box.width > 40 && box.height > 40, `the legs cover only ${box.width}x${box.height} px`);
  await page.evaluate((t) => window.replay.seek(t), a.t);
  const shotA = await page.screenshot({ clip: box });
  await page.evaluate((t) => window.replay.seek(t), b2.t);
  const shotB = await page.screenshot({ clip: box });
  await page.evaluate((t) => window.replay.seek(t), a.t);
  const shotA2 = await page.screenshot({ clip: box });
  check(!shotA.equals(shotB), `the leg region at ${a.t.toFixed(2)} s and ${b2.t.toFixed(2)} s is identical`);
  check(shotA.equals(shotA2), "the same time drawn twice gives different pictures");
  console.log(`scrub ${a.t.toFixed(3)} s -> ${b2.t.toFixed(3)} s: leg region ${box.width}x${box.height} px changed`);

  // Clicking a misdetection in the list jumps there; the legs table shows the disagreement.
  const items = page.locator("#mis li[data-t]");
  const count = await items.count();
  if (check(count > 0, "no misdetection listed (the recording has none?)")) {
    const k = Math.min(count - 1, Math.floor(count / 2));
    const target = Number(await items.nth(k).getAttribute("data-t"));
    await items.nth(k).click();
    await page.waitForTimeout(150);
    const st = await page.evaluate(() => window.replay.state());
    check(Math.abs(st.t - target) < 0.0015, `clicking the misdetection at ${target} s left the time at ${st.t} s`);
    check(await page.locator("#legs tr.bad").count() > 0, `at the misdetection (${target} s) no leg shows truth != estimate`);
    // The same through the timeline: a click at a misdetection's x position lands inside it.
    const tl = await page.locator("#timeline").boundingBox();
    const x = target;
    const t0 = await page.evaluate(() => Number(document.getElementById("scrub").min));
    const t1 = await page.evaluate(() => Number(document.getElementById("scrub").max));
    const labelW = 44;
    const px = tl.x + labelW + ((x - t0) / (t1 - t0)) * (tl.width - labelW - 8);
    await page.mouse.click(px, tl.y + tl.height / 8);
    await page.waitForTimeout(150);
    const st2 = await page.evaluate(() => window.replay.state());
    check(Math.abs(st2.t - target) < 0.05, `a timeline click at ${target.toFixed(3)} s went to ${st2.t.toFixed(3)} s`);
    console.log(`misdetection ${k + 1}/${count} at ${target.toFixed(3)} s: list click -> ${st.t.toFixed(3)} s, timeline click -> ${st2.t.toFixed(3)} s`);
  }

  // Frame rate while playing at 1x (printed, not asserted).
  await page.evaluate(() => { window.replay.seek(2.0); window.replay.rafTimes.length = 0; window.replay.play(); });
  await page.waitForTimeout(3000);
  const fps = await page.evaluate(() => {
    window.replay.pause();
    const ts = window.replay.rafTimes;
    const dts = ts.slice(1).map((t, i) => t - ts[i]).sort((x, y) => x - y);
    return { frames: ts.length, fps: (ts.length - 1) / ((ts[ts.length - 1] - ts[0]) / 1000), p50: dts[Math.floor(dts.length / 2)], p95: dts[Math.floor(dts.length * 0.95)], t: window.replay.state().t };
  });
  console.log(`frame rate while playing the trot at 1x: ${fps.fps.toFixed(1)} fps over ${fps.frames} frames (frame time p50 ${fps.p50?.toFixed(1)} ms, p95 ${fps.p95?.toFixed(1)} ms; headless Chromium, software WebGL)`);
  check(fps.t > 2.0, "playing did not advance the time");

  await page.evaluate(() => window.replay.seek(6.3));
  await page.waitForTimeout(200);
  const png = path.join(outDir, "report.png");
  await page.screenshot({ path: png });
  console.log(`screenshot: ${png}`);
  check(b.errors.length === 0, `console errors: ${b.errors.join(" | ")}`);
  check(b.blocked.length === 0, `the page asked for the network: ${b.blocked.join(", ")}`);
} finally {
  await b.close();
}
finish(failures, "replay page");
