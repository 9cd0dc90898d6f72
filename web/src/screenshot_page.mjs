// screenshot_page: a PNG of the replay page as headless Chromium draws it (opened from file://,
// offline), at time T of the first run.
//   node web/src/screenshot_page.mjs PAGE.html OUT.png [--time T]
import path from "node:path";
import { screenshot } from "./browser.mjs";

const [html, png, flag, value] = process.argv.slice(2);
if (!html || !png || (flag && flag !== "--time")) {
  console.error("usage: screenshot_page PAGE.html OUT.png [--time T]");
  process.exit(2);
}
const t = flag ? Number(value) : 6.3;
try {
  const errors = await screenshot(`file://${path.resolve(html)}`, png, async (page) => {
    await page.evaluate((tt) => window.replay.seek(tt), t);
    await page.waitForTimeout(200);
  });
  if (errors.length) throw new Error(`the page logged errors: ${errors.join(" | ")}`);
  console.log(`screenshot_page: ${png}`);
} catch (e) {
  console.error(`screenshot_page: error: ${e.message}`);
  process.exit(1);
}
