// What the calculator page's e2e files (page*.test.mjs) share: one browser
// with a profile of its own per file (its own storage and service worker),
// its page, the problems and requests it saw, and the helpers that drive and
// read the page. (A helper, not a test file: node --test tests/e2e/*.test.mjs
// does not run it.) Each file calls openPage() at its top level, then its
// first test loadPage().
import { before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { ARGS, settleRuns } from './chromium.mjs';

export { ARGS };
export const root = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
// playwright-core lives in .tools/node_modules (installed by scripts/setup.sh).
export const { chromium } = createRequire(join(root, '.tools', 'package.json'))('playwright-core');

export const url = process.env.WHEELRAIL_E2E_URL;
export const executablePath = process.env.CHROMIUM ?? '/usr/bin/chromium';
export const shots = join(root, 'target', 'e2e');
export const DEVICE_SCALE = 2; // a high-DPI screen: the canvases must be sized for it
export const CHARTS = ['force-chart', 'displacement-chart', 'profile-chart'];

let userDataDir;
/** The file's browser context and its first page (set by openPage's `before`). */
export let context;
export let page;
/** Console errors, uncaught exceptions and failed requests, as they happen. */
export const problems = [];
/** Every request of the context (pages, workers, the service worker): URL and where from. */
export const requests = [];

/** Registers the file's `before` (a browser at 1280×900 with a fresh profile) and `after` (closes it). */
export function openPage() {
  before(async () => {
    assert.ok(url, 'set WHEELRAIL_E2E_URL to the page, e.g. http://127.0.0.1:8080/www/');
    mkdirSync(shots, { recursive: true });
    userDataDir = mkdtempSync(join(tmpdir(), 'wheelrail-e2e-'));
    context = await chromium.launchPersistentContext(userDataDir, {
      executablePath,
      args: ARGS,
      headless: true,
      viewport: { width: 1280, height: 900 },
      deviceScaleFactor: DEVICE_SCALE,
    });
    context.on('request', (r) => requests.push(r.url()));
    page = context.pages()[0] ?? (await context.newPage());
    page.on('console', (m) => {
      if (m.type() === 'error') problems.push(`console error: ${m.text()}`);
    });
    page.on('pageerror', (e) => problems.push(`uncaught exception: ${e.message}`));
    page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
    page.on('response', (r) => {
      if (r.status() >= 400) problems.push(`HTTP ${r.status()} for ${r.url()}`);
    });
  });

  after(async () => {
    await context?.close();
    if (userDataDir) rmSync(userDataDir, { recursive: true, force: true });
  });
}

/** Opens the page (fresh profile: the defaults) and waits for its first result. */
export async function loadPage() {
  await page.goto(url, { waitUntil: 'load' });
  try {
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 30_000 });
  } catch (err) {
    await page.screenshot({ path: join(shots, 'page-failed.png'), fullPage: true });
    assert.fail(`no first result: ${err.message}\nstatus: ${await page.textContent('#status')}\n${problems.join('\n')}`);
  }
  await waitForRun(0, 'first load');
}

/** The requests that went to another origin than the page's (none may). */
export function foreignRequests() {
  const origin = new URL(url).origin;
  return requests.filter((u) => !(u.startsWith(`${origin}/`) || u.startsWith('blob:') || u.startsWith('data:')));
}

export function canvasStats(id) {
  return page.evaluate((id) => {
    const c = document.getElementById(id);
    const { width: w, height: h } = c;
    const data = c.getContext('2d').getImageData(0, 0, w, h).data;
    const isDark = (i) => data[i + 3] > 0 && data[i] < 110 && data[i + 1] < 110 && data[i + 2] < 110;
    const isBlue = (i) => data[i + 2] > 140 && data[i] < 90 && Math.abs(data[i + 1] - 119) < 40;
    let nonWhite = 0, blue = 0, darkLeft = 0, darkBottom = 0, sum = 0;
    const stripW = Math.round(30 * devicePixelRatio); // the y-axis title
    const stripH = Math.round(24 * devicePixelRatio); // the x-axis title
    for (let y = 0; y < h; y++) {
      for (let x = 0; x < w; x++) {
        const i = (y * w + x) * 4;
        if (!(data[i] > 250 && data[i + 1] > 250 && data[i + 2] > 250)) nonWhite++;
        if (isBlue(i)) blue++;
        if (isDark(i) && x < stripW) darkLeft++;
        if (isDark(i) && y >= h - stripH) darkBottom++;
        sum = (sum * 31 + data[i] + 7 * data[i + 1] + 13 * data[i + 2]) % 2147483647;
      }
    }
    const rect = c.getBoundingClientRect();
    return { id, w, h, cssW: rect.width, cssH: rect.height, ratio: devicePixelRatio,
             total: w * h, nonWhite, blue, darkLeft, darkBottom, sum };
  }, id);
}

export function assertChartDrawn(stats) {
  const s = JSON.stringify(stats);
  // Backing store = CSS box × devicePixelRatio: sharp on high-DPI screens.
  assert.equal(stats.ratio, DEVICE_SCALE);
  assert.equal(stats.w, Math.round(stats.cssW * DEVICE_SCALE), s);
  assert.equal(stats.h, Math.round(stats.cssH * DEVICE_SCALE), s);
  assert.ok(stats.w >= 1200, `canvas too narrow: ${s}`);
  // White background with axes, grid, text and curves on it.
  assert.ok(stats.nonWhite > stats.total * 0.02, `canvas looks blank: ${s}`);
  assert.ok(stats.nonWhite < stats.total * 0.6, `canvas looks filled: ${s}`);
  assert.ok(stats.blue > 2000, `no blue curve: ${s}`);
  // Axis titles: no font would leave these strips empty.
  assert.ok(stats.darkLeft > 200, `no y-axis title: ${s}`);
  assert.ok(stats.darkBottom > 200, `no x-axis title: ${s}`);
}

export async function allCharts() {
  const out = {};
  for (const id of CHARTS) out[id] = await canvasStats(id);
  return out;
}

export const runs = () => page.evaluate(() => Number(document.body.dataset.runs ?? 0));
export const summaryText = () => page.textContent('#summary');

/** Waits for a re-simulation after `runsBefore`, failing with the page's state. */
export async function waitForRun(runsBefore, what) {
  try {
    await page.waitForFunction((n) => Number(document.body.dataset.runs ?? 0) > n, runsBefore, { timeout: 20_000 });
  } catch (err) {
    await page.screenshot({ path: join(shots, 'page-failed.png'), fullPage: true });
    assert.fail(`${what}: no re-simulation: ${err.message}\nstatus: ${await page.textContent('#status')}\n` +
      `errors: ${await page.evaluate(() => [...document.querySelectorAll('.field-error')].map((e) => e.textContent).join(' | '))}\n` +
      problems.join('\n'));
  }
  await settleRuns(page);
}

/** Parses "123.4 kN" out of the max-force tile. */
export async function maxForceKn() {
  const t = await page.textContent('#sum-max-force');
  const m = t.match(/^(\d+\.\d) kN at x = (\d+\.\d\d) m$/);
  assert.ok(m, `max force tile: ${t}`);
  return Number(m[1]);
}

export async function assertNoNaN() {
  const text = await page.evaluate(() => document.body.innerText);
  assert.doesNotMatch(text, /NaN|undefined|Infinity/);
}

/** Opens or closes a <details> (its toggle event fires only on a change). */
export const setOpen = (id, open) => page.evaluate(([id, open]) => { document.getElementById(id).open = open; }, [id, open]);

/** Counts requestAnimationFrame ticks and the longest gap between two, in the page. */
export async function startHeartbeat(p) {
  await p.evaluate(() => {
    const hb = { ticks: 0, maxGapMs: 0, last: performance.now(), on: true };
    window.__heartbeat = hb;
    const tick = (t) => {
      hb.maxGapMs = Math.max(hb.maxGapMs, t - hb.last);
      hb.last = t;
      hb.ticks++;
      if (hb.on) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
}
export const stopHeartbeat = (p) => p.evaluate(() => { window.__heartbeat.on = false; return window.__heartbeat; });

/** Drags profile point `i` down by `mm` (r grows: a deeper dip), as a user would. */
export async function dragPoint(i, mm) {
  await page.locator('#profile-chart').scrollIntoViewIfNeeded();
  const { profile, mapping, rect, ratio } = await page.evaluate(() => ({
    profile: window.wheelrail.profile,
    mapping: window.wheelrail.profileMapping,
    rect: document.getElementById('profile-chart').getBoundingClientRect().toJSON(),
    ratio: devicePixelRatio,
  }));
  const px = mapping.left_px + (profile.x_mm[i] - mapping.x_left) / (mapping.x_right - mapping.x_left) * (mapping.right_px - mapping.left_px);
  const py = mapping.top_px + (profile.r_mm[i] - mapping.y_top) / (mapping.y_bottom - mapping.y_top) * (mapping.bottom_px - mapping.top_px);
  const cssPerMm = (mapping.bottom_px - mapping.top_px) / (mapping.y_bottom - mapping.y_top) / ratio;
  const [sx, sy] = [rect.x + px / ratio, rect.y + py / ratio];
  await page.mouse.move(sx, sy);
  await page.mouse.down();
  for (let k = 1; k <= 5; k++) await page.mouse.move(sx, sy + (mm * cssPerMm * k) / 5);
  await page.mouse.up();
}
