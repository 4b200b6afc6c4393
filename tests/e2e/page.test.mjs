// End-to-end test of the served page (www/index.html + the release pkg/):
// headless Debian Chromium driven by playwright-core from .tools/.
//
//   WHEELRAIL_E2E_URL=http://127.0.0.1:8080/www/ node --test tests/e2e/
//
// scripts/test.sh builds pkg/, starts the server and sets the URL.
// Screenshots land in target/e2e/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
// playwright-core lives in .tools/node_modules (installed by scripts/setup.sh).
const { chromium } = createRequire(join(root, '.tools', 'package.json'))('playwright-core');

const url = process.env.WHEELRAIL_E2E_URL;
const executablePath = process.env.CHROMIUM ?? '/usr/bin/chromium';
const shots = join(root, 'target', 'e2e');
const DEVICE_SCALE = 2; // a high-DPI screen: the canvas must be sized for it
const ARGS = [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--disable-dev-shm-usage',
];

let userDataDir;
let context;
let page;
/** Console errors, uncaught exceptions and failed requests, as they happen. */
const problems = [];

before(async () => {
  assert.ok(url, 'set WHEELRAIL_E2E_URL to the page, e.g. http://127.0.0.1:8080/www/');
  mkdirSync(shots, { recursive: true });
  userDataDir = mkdtempSync(join(tmpdir(), 'wheelrail-e2e-'));
  context = await chromium.launchPersistentContext(userDataDir, {
    executablePath,
    args: ARGS,
    headless: true,
    viewport: { width: 1000, height: 800 },
    deviceScaleFactor: DEVICE_SCALE,
  });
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

/** Pixel statistics of the chart canvas, read back from its backing store. */
function canvasStats() {
  return page.evaluate(() => {
    const c = document.getElementById('chart');
    const { width: w, height: h } = c;
    const data = c.getContext('2d').getImageData(0, 0, w, h).data;
    const at = (x, y) => (y * w + x) * 4;
    const isDark = (i) => data[i + 3] > 0 && data[i] < 110 && data[i + 1] < 110 && data[i + 2] < 110;
    const isBlue = (i) => data[i + 2] > 140 && data[i] < 90 && Math.abs(data[i + 1] - 119) < 40;
    let nonWhite = 0, blue = 0, darkLeft = 0, darkBottom = 0;
    const stripW = Math.round(40 * devicePixelRatio); // left of the y tick labels
    const stripH = Math.round(30 * devicePixelRatio); // below the x tick labels
    for (let y = 0; y < h; y++) {
      for (let x = 0; x < w; x++) {
        const i = at(x, y);
        if (!(data[i] > 250 && data[i + 1] > 250 && data[i + 2] > 250)) nonWhite++;
        if (isBlue(i)) blue++;
        if (isDark(i) && x < stripW) darkLeft++;
        if (isDark(i) && y >= h - stripH) darkBottom++;
      }
    }
    const rect = c.getBoundingClientRect();
    return { w, h, cssW: rect.width, cssH: rect.height, ratio: devicePixelRatio,
             total: w * h, nonWhite, blue, darkLeft, darkBottom };
  });
}

function assertChartDrawn(stats) {
  // Backing store = CSS box × devicePixelRatio: sharp on high-DPI screens.
  assert.equal(stats.ratio, DEVICE_SCALE);
  assert.equal(stats.w, Math.round(stats.cssW * DEVICE_SCALE), JSON.stringify(stats));
  assert.equal(stats.h, Math.round(stats.cssH * DEVICE_SCALE), JSON.stringify(stats));
  assert.ok(stats.w >= 800, `canvas too narrow: ${JSON.stringify(stats)}`);
  // White background with axes, grid, text and the curve on it.
  assert.ok(stats.nonWhite > stats.total * 0.01, `canvas looks blank: ${JSON.stringify(stats)}`);
  assert.ok(stats.nonWhite < stats.total * 0.5, `canvas looks filled: ${JSON.stringify(stats)}`);
  assert.ok(stats.blue > 3000, `no curve: ${JSON.stringify(stats)}`);
  // Axis titles: no font would leave these strips empty.
  assert.ok(stats.darkLeft > 200, `no y-axis title: ${JSON.stringify(stats)}`);
  assert.ok(stats.darkBottom > 200, `no x-axis title: ${JSON.stringify(stats)}`);
}

test('page loads the wasm module and draws the chart', async () => {
  await page.goto(url, { waitUntil: 'load' });
  try {
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 30_000 });
  } catch (err) {
    await page.screenshot({ path: join(shots, 'page-failed.png'), fullPage: true });
    assert.fail(`chart not drawn: ${err.message}\nstatus: ${await page.textContent('#status')}\n${problems.join('\n')}`);
  }
  await page.screenshot({ path: join(shots, 'page.png'), fullPage: true });
  await page.locator('#chart').screenshot({ path: join(shots, 'chart.png') });

  // Numbers computed in wasm reach the page: 93.7e9 N/m^1.5 · (0.2e-3 m)^1.5 = 265.0 kN.
  assert.match(await page.textContent('#status'), /f\(δ = 0\.20 mm\) = 265\.0 kN with C_H = 93\.7 GN\/m\^1\.5/);
  assert.match(await page.textContent('#version'), /^v\d+\.\d+\.\d+/);
  assertChartDrawn(await canvasStats());
  assert.deepEqual(problems, []);
});

test('bad input shows the Rust error and keeps the chart; good input redraws', async () => {
  await page.fill('#delta-max', '-1');
  await page.waitForSelector('#status.error');
  assert.match(await page.textContent('#status'),
    /Cannot draw: maximum compression must be finite and > 0 mm, got -1/);
  assertChartDrawn(await canvasStats());

  await page.fill('#delta-max', '0.3');
  await page.waitForFunction(() => !document.getElementById('status').classList.contains('error'));
  // 93.7e9 · (0.3e-3)^1.5 N = 486.9 kN.
  assert.match(await page.textContent('#status'), /f\(δ = 0\.30 mm\) = 486\.9 kN/);
  assertChartDrawn(await canvasStats());
  await page.screenshot({ path: join(shots, 'page-0.3mm.png'), fullPage: true });
  assert.deepEqual(problems, []);
});

test('no console errors, uncaught exceptions or failed requests', () => {
  assert.deepEqual(problems, []);
});
