import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

// What the e2e files share: Debian's Chromium's flags for the tests, a browser
// with a profile of its own, and a chart canvas's pixel statistics. (A helper, not a test file: node --test
// tests/e2e/*.test.mjs does not run it.)

/** Headless, no sandbox (root in CI), no GPU, nothing from the network but the test's own. */
export const ARGS = [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--disable-dev-shm-usage',
];

/**
 * Launches a headless Chromium (playwright-core's `chromium`) with a profile
 * of its own, a temporary directory named after `name` (so its own storage
 * and service worker), and returns its context, its first page at `viewport`
 * (device scale 2, a high-DPI screen) and `close()`, which ends it and
 * removes the profile. Console errors, uncaught exceptions and failed
 * requests of that page are pushed onto `problems`.
 */
export async function launchPage(chromium, { name, viewport, problems }) {
  const userDataDir = mkdtempSync(join(tmpdir(), `wheelrail-e2e-${name}-`));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: ARGS, headless: true, viewport, deviceScaleFactor: 2,
  });
  const page = context.pages()[0] ?? (await context.newPage());
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`uncaught exception: ${e.message}`));
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()} for ${r.url()}`); });
  const close = async () => {
    await context.close();
    rmSync(userDataDir, { recursive: true, force: true });
  };
  return { context, page, close };
}

/**
 * Waits until the page's run counter (`data-runs` on its body) has not moved
 * for 150 ms: the inputs' debounce has settled after a run.
 */
export async function settleRuns(page) {
  const runs = () => page.evaluate(() => Number(document.body.dataset.runs ?? 0));
  let n = await runs();
  for (;;) {
    await page.waitForTimeout(150);
    const m = await runs();
    if (m === n) break;
    n = m;
  }
}

/**
 * The canvas `id` in `target` (a page or a frame): its backing-store size, its
 * CSS size, the share of pixels that are not white, and how many are within
 * 30 per channel of `rgb` (default: the charts' blue force curve).
 */
export function canvasStats(target, id, rgb = [31, 119, 180]) {
  return target.evaluate(([id, rgb]) => {
    const c = document.getElementById(id);
    const { width: w, height: h } = c;
    const d = c.getContext('2d').getImageData(0, 0, w, h).data;
    let nonWhite = 0;
    let near = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (!(d[i] > 250 && d[i + 1] > 250 && d[i + 2] > 250)) nonWhite++;
      if (Math.abs(d[i] - rgb[0]) < 30 && Math.abs(d[i + 1] - rgb[1]) < 30 && Math.abs(d[i + 2] - rgb[2]) < 30) near++;
    }
    const r = c.getBoundingClientRect();
    return { id, w, h, cssW: r.width, cssH: r.height, nonWhite: nonWhite / (w * h), near };
  }, [id, rgb]);
}
