// End-to-end test of a measured rail on the page: a 100 000-point profile (a
// 100 m survey at 1 mm, four welds) opened as a file, simulated whole with its
// sleepers placed in its own x, drawn, its events and welds listed; a drag
// edits it; a file the page cannot read changes nothing. Timings (load to
// first result, drag to redraw) are printed; only finishing and drawing are
// asserted. Its own browser context (the page test's state is not touched).
//
//   WHEELRAIL_E2E_URL=http://127.0.0.1:8080/www/ node --test tests/e2e/
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const { chromium } = createRequire(join(root, '.tools', 'package.json'))('playwright-core');
const url = process.env.WHEELRAIL_E2E_URL;
const shots = join(root, 'target', 'e2e');

/** The survey's welds: centre (mm) and depth (mm). */
const WELDS = [[12_500, 0.15], [37_500, 0.30], [62_500, 0.10], [87_500, 0.22]];
const POINTS = 100_000;

/** A 100 m survey at 1 mm (100 000 points), `;`-separated with a header. */
function surveyCsv() {
  const lines = ['# synthetic rail survey, 1 mm samples', 'x_mm;r_mm'];
  for (let k = 0; k < POINTS; k++) {
    const x = k;
    let r = 0.005 * Math.sin(2 * Math.PI * x / 317);
    for (const [c, d] of WELDS) {
      const u = x - c;
      if (Math.abs(u) < 100) r += d * 0.5 * (1 + Math.cos(Math.PI * u / 100));
    }
    lines.push(`${x};${r.toFixed(5)}`);
  }
  return `${lines.join('\n')}\n`;
}

let dir;
let context;
let page;
const problems = [];

before(async () => {
  assert.ok(url, 'set WHEELRAIL_E2E_URL to the page');
  mkdirSync(shots, { recursive: true });
  dir = mkdtempSync(join(tmpdir(), 'wheelrail-e2e-long-'));
  context = await chromium.launchPersistentContext(join(dir, 'profile'), {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--headless=new', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-dev-shm-usage'],
    headless: true,
    viewport: { width: 1400, height: 1000 },
    deviceScaleFactor: 1,
  });
  page = context.pages()[0] ?? (await context.newPage());
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`uncaught exception: ${e.message}`));
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
});

after(async () => {
  await context?.close();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

const runs = () => page.evaluate(() => Number(document.body.dataset.runs ?? 0));

async function waitForRun(n, what) {
  try {
    await page.waitForFunction((k) => Number(document.body.dataset.runs ?? 0) > k, n, { timeout: 60_000 });
  } catch (err) {
    assert.fail(`${what}: no run: ${err.message}\nstatus: ${await page.textContent('#status')}\n` +
      `csv error: ${await page.textContent('#err-csv')}\n${problems.join('\n')}`);
  }
}

test('a 100 000-point survey opens as a file, runs whole and draws; its events and welds are listed', async () => {
  const file = join(dir, 'survey-100m.csv');
  writeFileSync(file, surveyCsv());
  let n = await runs();
  await page.fill('#weld_sleeper_at_mm', '300');
  await waitForRun(n, 'sleeper position');
  // Let that run settle, then time the file from the choice to its first result. The page
  // starts its worker (the reader's module compiled and instantiated) once idle after its
  // first result (app.js warmWorker): a user's first file comes after that.
  await page.waitForTimeout(300);
  const warmAt = Number(await (await page.waitForFunction(() => document.body.dataset.workerReady, null,
    { timeout: 60_000 })).jsonValue());
  n = await runs();
  const t0 = Date.now();
  await page.setInputFiles('#csv-file', file);
  await page.waitForFunction((k) => Number(document.body.dataset.runs ?? 0) > k &&
    document.getElementById('table-range').textContent.includes('100,000'), n, { timeout: 60_000 });
  const loadMs = Date.now() - t0;
  const p = await page.evaluate(() => window.wheelrail.profile);
  assert.equal(p.x_mm.length, POINTS);
  // The table shows a page of rows, not 100 000.
  assert.ok(await page.locator('#profile-table tbody tr').count() <= 100);
  assert.match(await page.textContent('#table-range'), /of 100,000/);
  assert.match(await page.textContent('#csv-source'), /survey-100m\.csv: 100,000 points/);
  // The whole survey ran, in its own x; the events and the four welds are listed.
  const layout = await page.evaluate(() => window.wheelrail.layout);
  assert.equal(layout.coordinates, 'profile');
  assert.ok(layout.start_x_m + layout.length_m > 100, JSON.stringify(layout));
  assert.equal(await page.isVisible('#long-run'), true);
  assert.ok(await page.locator('#events-table tbody tr').count() >= 4);
  assert.equal(await page.locator('#sites-table tbody tr').count(), 4);
  const top = await page.textContent('#sites-table tbody tr:first-child td:first-child');
  assert.equal(Number(top), 37_500);
  const s = await page.evaluate(() => window.wheelrail.summary);
  assert.ok(Math.abs(s.max_force_x_m - 37.5) < 0.6, `peak at ${s.max_force_x_m} m`);
  // One more full run on its own, and the page's wall time for it.
  const renderMs = await page.evaluate(() => window.wheelrail.renderNow());
  console.log(`[e2e] 100 000-point profile: file to first result ${loadMs} ms (the first file of the page's life; ` +
    `its worker was ready ${warmAt} ms after the navigation); ` +
    `one re-simulation + redraw of the 100 m ${renderMs.toFixed(0)} ms`);
  // The same survey again, under another name: what a first file costs beyond any later one.
  const again = join(dir, 'survey-100m-again.csv');
  writeFileSync(again, surveyCsv());
  n = await runs();
  const t1 = Date.now();
  await page.setInputFiles('#csv-file', again);
  await page.waitForFunction((k) => Number(document.body.dataset.runs ?? 0) > k &&
    document.getElementById('csv-source').textContent.includes('survey-100m-again.csv'), n, { timeout: 60_000 });
  const secondMs = Date.now() - t1;
  const warmMs = await page.evaluate(() => Number(document.body.dataset.workerWarmMs));
  console.log(`[e2e] 100 000-point profile: first file ${loadMs} ms, the same file again ${secondMs} ms; ` +
    `the worker's start (module fetched, compiled, instantiated) ${warmMs} ms, done while the page was idle`);
  assert.equal((await page.evaluate(() => window.wheelrail.profile)).x_mm.length, POINTS);
  await page.screenshot({ path: join(shots, 'long-profile.png'), fullPage: true });
  assert.deepEqual(problems, []);
});

test('dragging on a 100 000-point profile edits a region and redraws each move (timed)', async () => {
  await page.locator('#profile-chart').scrollIntoViewIfNeeded();
  const { mapping, rect, ratio, profile } = await page.evaluate(() => ({
    mapping: window.wheelrail.profileMapping,
    rect: document.getElementById('profile-chart').getBoundingClientRect().toJSON(),
    ratio: devicePixelRatio,
    profile: window.wheelrail.profile,
  }));
  const i = profile.r_mm.indexOf(Math.max(...profile.r_mm));
  const px = mapping.left_px + (profile.x_mm[i] - mapping.x_left) / (mapping.x_right - mapping.x_left) * (mapping.right_px - mapping.left_px);
  const py = mapping.top_px + (profile.r_mm[i] - mapping.y_top) / (mapping.y_bottom - mapping.y_top) * (mapping.bottom_px - mapping.top_px);
  const [sx, sy] = [rect.x + px / ratio, rect.y + py / ratio];
  const n = await runs();
  await page.mouse.move(sx, sy);
  await page.mouse.down();
  for (let k = 1; k <= 20; k++) await page.mouse.move(sx, sy + k);
  await page.mouse.up();
  await waitForRun(n, 'drag');
  const times = await page.evaluate(() => window.wheelrail.dragMs);
  assert.ok(times.length >= 10, `${times.length} drag moves timed`);
  const sorted = [...times].sort((a, b) => a - b);
  const median = sorted[Math.floor(sorted.length / 2)];
  console.log(`[e2e] drag on the 100 000-point profile: edit + redraw median ${median.toFixed(1)} ms, ` +
    `max ${sorted.at(-1).toFixed(1)} ms over ${times.length} moves`);
  const after = await page.evaluate(() => window.wheelrail.profile);
  // A region moved (the brush spans a few pixels of 100 m), not one sample.
  const moved = after.r_mm.filter((r, k) => r !== profile.r_mm[k]).length;
  assert.ok(moved > 10, `${moved} samples moved`);
  assert.ok(after.r_mm[i] > profile.r_mm[i], 'the dip deepened');
  await page.locator('#profile-chart').screenshot({ path: join(shots, 'long-profile-dragged.png') });
  assert.deepEqual(problems, []);
});

test('a file the page cannot read changes nothing and names the line and column', async () => {
  const before = await page.evaluate(() => window.wheelrail.profile);
  const bad = join(dir, 'bad.csv');
  writeFileSync(bad, 'x_mm,r_mm\n0,0\n1,0.01\n2,oops\n');
  await page.setInputFiles('#csv-file', bad);
  await page.waitForFunction(() => document.getElementById('err-csv').textContent !== '');
  assert.match(await page.textContent('#err-csv'), /line 4, column 2/);
  const after = await page.evaluate(() => window.wheelrail.profile);
  assert.equal(after.x_mm.length, before.x_mm.length);
  assert.deepEqual(after.r_mm.slice(0, 1000), before.r_mm.slice(0, 1000));
  assert.deepEqual(problems, []);
});

test('a European export picks its columns, unit and sign from the header; a headerless table asks for its columns', async () => {
  // Index; position in m; height in mm (up positive), semicolons and decimal commas.
  const lines = ['Index;Position [m];Höhe [mm]'];
  for (let k = 0; k <= 100; k++) {
    const x = k * 0.01; // 0 … 1 m
    const h = x >= 0.4 && x <= 0.6 ? -0.1 * (1 - Math.cos(2 * Math.PI * (x - 0.4) / 0.2)) : 0;
    lines.push(`${k};${x.toFixed(2).replace('.', ',')};${h.toFixed(5).replace('.', ',')}`);
  }
  await page.fill('#csv-text', lines.join('\n'));
  let n = await runs();
  await page.click('#csv-load');
  await waitForRun(n, 'European CSV');
  const p = await page.evaluate(() => window.wheelrail.profile);
  assert.equal(p.x_mm.length, 101);
  assert.equal(p.x_mm.at(-1), 1000, 'x read in metres');
  assert.ok(Math.abs(Math.max(...p.r_mm) - 0.2) < 1e-9, 'a height read up positive: the dip is positive');
  assert.equal(await page.isVisible('#csv-picker'), true);
  assert.equal(await page.locator('#csv-preview tbody tr').count(), 5);
  const source = await page.textContent('#csv-source');
  assert.match(source, /pasted profile: 101 points/);
  assert.match(source, /height up/i, source);
  // Three columns and no header: the picker asks, and nothing is loaded until it is answered.
  const bare = ['0 0 0', '1 10 0.01', '2 20 0.02', '3 30 0.01', '4 40 0'].join('\n');
  await page.fill('#csv-text', bare);
  await page.click('#csv-load');
  await page.waitForFunction(() => document.getElementById('err-csv').textContent !== '');
  assert.equal((await page.evaluate(() => window.wheelrail.profile)).x_mm.length, 101, 'the profile stays');
  n = await runs();
  await page.selectOption('#csv-x-col', '2');
  await page.selectOption('#csv-r-col', '3');
  await waitForRun(n, 'columns chosen');
  const q = await page.evaluate(() => window.wheelrail.profile);
  assert.deepEqual(q.x_mm, [0, 10, 20, 30, 40]);
  assert.deepEqual(q.r_mm, [0, 0.01, 0.02, 0.01, 0]);
  await page.locator('#csv-drop').screenshot({ path: join(shots, 'column-picker.png') });
  assert.deepEqual(problems, []);
});

test('editing: undo inside a cell stays the cell\'s, the page\'s undo takes a table edit as one step; rows count from 1; a bad row is outlined', async () => {
  // A small profile: the first example.
  let n = await runs();
  await page.selectOption('#example', { index: 0 });
  await waitForRun(n, 'example');
  const base = await page.evaluate(() => window.wheelrail.profile);
  const undoBefore = await page.evaluate(() => window.wheelrail.history.undo);
  const firstRow = page.locator('#profile-table tbody tr').first();
  assert.equal(await firstRow.locator('td').first().textContent(), '1', 'rows count from 1');
  const cell = page.locator('#profile-table input[data-i="0"][data-k="r_mm"]');
  // Typing into a cell, then the cell's own undo: the cell's text comes back, the page's history is untouched.
  await cell.click();
  await page.keyboard.press('Control+A');
  await page.keyboard.type('0.5');
  assert.equal((await page.evaluate(() => window.wheelrail.profile)).r_mm[0], 0.5);
  await page.keyboard.press('Control+Z');
  await page.waitForFunction((r) => window.wheelrail.profile.r_mm[0] === r, base.r_mm[0]);
  assert.equal(await page.evaluate(() => window.wheelrail.history.undo), undoBefore, 'the cell\'s undo is not the page\'s');
  // A committed edit is one step of the page's undo.
  await page.keyboard.press('Control+A');
  await page.keyboard.type('0.3');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => window.wheelrail.history.undo), undoBefore + 1);
  n = await runs();
  await page.click('#undo');
  await waitForRun(n, 'page undo');
  assert.deepEqual(await page.evaluate(() => window.wheelrail.profile), base);
  assert.equal(await cell.inputValue(), String(+base.r_mm[0].toFixed(6)));
  // A cell that is not a number is outlined, named from 1, and the profile stays.
  const x2 = page.locator('#profile-table input[data-i="1"][data-k="x_mm"]');
  await x2.fill('');
  assert.match(await page.textContent('#err-weld'), /point 2: enter a number/);
  assert.equal(await x2.evaluate((e) => e.classList.contains('invalid')), true);
  assert.deepEqual(await page.evaluate(() => window.wheelrail.profile), base);
  assert.deepEqual(problems, []);
});
