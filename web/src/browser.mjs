// Headless Chromium (Debian's /usr/bin/chromium, never a downloaded browser) through
// playwright-core, offline: every request that is not a file:// URL is refused and recorded.
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";

export const CHROMIUM = process.env.LEGWHEEL_CHROMIUM || "/usr/bin/chromium";
const ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
  "--enable-unsafe-swiftshader", "--use-angle=swiftshader"];

/** {context, page, close(), blocked: [urls], errors: [console errors and page errors]}. */
export async function openPage(url, { width = 1400, height = 860 } = {}) {
  if (!fs.existsSync(CHROMIUM)) throw new Error(`no Chromium at ${CHROMIUM} (apt-get install chromium)`);
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "legwheel-chromium-"));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM, headless: true, args: ARGS, viewport: { width, height },
  });
  const blocked = [];
  const errors = [];
  await context.route("**/*", (route) => {
    const u = route.request().url();
    if (u.startsWith("file://") || u.startsWith("data:")) return route.continue();
    blocked.push(u);
    return route.abort();
  });
  const page = context.pages()[0] ?? (await context.newPage());
  page.on("console", (m) => { if (m.type() === "error") errors.push(`console: ${m.text()}`); });
  page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
  await page.goto(url, { waitUntil: "load" });
  const close = async () => {
    await context.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  };
  return { context, page, close, blocked, errors };
}

/** Full-page screenshot of the page at url after `prepare(page)`, written to `png`. */
export async function screenshot(url, png, prepare = async () => {}) {
  const b = await openPage(url);
  try {
    await b.page.waitForFunction(() => window.replay !== undefined, null, { timeout: 20000 });
    await prepare(b.page);
    await b.page.screenshot({ path: png });
    return b.errors;
  } finally {
    await b.close();
  }
}
