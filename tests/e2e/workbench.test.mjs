// End-to-end tests of the page as a working tool: any screen width, the
// report fit to file, the compact link and the state file, pinned runs,
// editable sweeps, hostile text, the compact embedded views. Each test
// opens fresh browser contexts (headless Chromium via playwright-core, as
// page.test.mjs does). Screenshots land in target/e2e/, one per width.
import { test, before, after, beforeEach } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { mkdirSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { inflateRawSync } from 'node:zlib';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { ARGS, canvasStats } from './chromium.mjs';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const { chromium } = createRequire(join(root, '.tools', 'package.json'))('playwright-core');
const url = process.env.WHEELRAIL_E2E_URL;
const executablePath = process.env.CHROMIUM ?? '/usr/bin/chromium';
const shots = join(root, 'target', 'e2e');
const CHARTS = ['force-chart', 'displacement-chart', 'profile-chart'];
const HOSTILE = '"><img src=x onerror=window.__x=1>';

let browser;
const problems = [];

before(async () => {
  assert.ok(url, 'set WHEELRAIL_E2E_URL to the page, e.g. http://127.0.0.1:8080/www/');
  mkdirSync(shots, { recursive: true });
  browser = await chromium.launch({ executablePath, args: ARGS });
});

after(async () => {
  await browser?.close();
});

beforeEach(() => {
  problems.length = 0;
});

/** A fresh context (own storage) at `width`×`height`, and a page in it watched for errors. */
async function open(width, height, { scale = 2 } = {}) {
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: scale, acceptDownloads: true });
  const page = await context.newPage();
  page.on('pageerror', (e) => problems.push(`uncaught exception at ${width} px: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console error at ${width} px: ${m.text()}`);
  });
  return { context, page };
}

/** A fresh context with the page loaded and run. */
async function openPage(width, height, options) {
  const opened = await open(width, height, options);
  await opened.page.goto(url, { waitUntil: 'load' });
  await ready(opened.page);
  return opened;
}

const ready = (page) => page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 30_000 });

/** Waits for a run after `n` runs, then for the debounce to settle. */
async function settle(page, n) {
  try {
    await page.waitForFunction((k) => Number(document.body.dataset.runs ?? 0) > k, n, { timeout: 20_000 });
  } catch (err) {
    const why = await page.evaluate(() => [...document.querySelectorAll('.field-error')].map((e) => e.textContent).join(' | '));
    assert.fail(`no run: ${err.message}; errors: ${why}; ${problems.join('; ')}`);
  }
  let m = await page.evaluate(() => Number(document.body.dataset.runs));
  for (;;) {
    await page.waitForTimeout(200);
    const k = await page.evaluate(() => Number(document.body.dataset.runs));
    if (k === m) return;
    m = k;
  }
}

const runs = (page) => page.evaluate(() => Number(document.body.dataset.runs ?? 0));

async function assertChartsDrawn(page, what) {
  for (const id of CHARTS) {
    const s = await canvasStats(page, id);
    assert.ok(s.cssW >= 280 && s.cssH >= 150, `${what}: ${id} is ${s.cssW}×${s.cssH} CSS px`);
    assert.ok(s.nonWhite > 0.02 && s.nonWhite < 0.6, `${what}: ${id} looks blank or filled: ${JSON.stringify(s)}`);
    assert.ok(s.near > 500, `${what}: ${id} has no blue curve: ${JSON.stringify(s)}`);
  }
}

/** The widest element's right edge and the viewport's width. */
const overflow = (page) => page.evaluate(() => ({ scroll: document.documentElement.scrollWidth, inner: innerWidth }));

// ---------------------------------------------------------------- layout
for (const [width, height] of [[390, 844], [1400, 1000]]) {
  test(`layout at ${width}×${height}: nothing wider than the screen, every chart draws, tiles wrap`, async () => {
    const { context, page } = await open(width, height);
    await page.goto(url, { waitUntil: 'load' });
    await ready(page);
    await page.waitForTimeout(400);
    const o = await overflow(page);
    assert.ok(o.scroll <= o.inner, `page is ${o.scroll} px wide in a ${o.inner} px viewport`);
    await assertChartsDrawn(page, `${width} px`);
    // The tiles wrap their text instead of cutting it ("123.…").
    const cut = await page.evaluate(() => [...document.querySelectorAll('.summary .v')]
      .filter((e) => e.scrollWidth > e.clientWidth + 1).map((e) => e.id));
    assert.deepEqual(cut, []);
    // The limits editor's columns are whole (no clipped "rail high" column).
    await page.click('#criteria-details summary');
    const clipped = await page.evaluate(() => {
      const t = document.querySelector('#criteria-editor table');
      const box = document.getElementById('assessment').getBoundingClientRect();
      return t.getBoundingClientRect().right - box.right;
    });
    assert.ok(clipped <= 1, `criteria table sticks out by ${clipped} px`);
    await page.click('#criteria-details summary');
    if (width >= 1400) {
      // The profile editor directly under the force chart, the verdict beside both.
      const r = await page.evaluate(() => {
        const box = (id) => document.getElementById(id).getBoundingClientRect().toJSON();
        return { force: box('force-chart'), profile: box('profile-chart'), verdict: box('assessment') };
      });
      // Between them only the editor's title, its tools and its hints.
      assert.ok(r.profile.top - r.force.bottom < 240, `profile chart ${r.profile.top - r.force.bottom} px below the force chart`);
      assert.ok(r.verdict.left >= r.force.right - 1, 'the assessment is beside the charts');
      // Editing: with the profile chart in view, the verdict stays in view too (sticky).
      await page.locator('#profile-chart').scrollIntoViewIfNeeded();
      const v = await page.evaluate(() => ({ ...document.getElementById('assess-verdict').getBoundingClientRect().toJSON(), vh: innerHeight }));
      assert.ok(v.top >= 0 && v.bottom <= v.vh, `verdict at ${v.top}–${v.bottom} px with the profile in view`);
      await page.evaluate(() => scrollTo(0, 0));
    }
    await page.evaluate(() => scrollTo(0, 0));
    await page.screenshot({ path: join(shots, `layout-${width}.png`), fullPage: true });
    await page.screenshot({ path: join(shots, `layout-${width}-top.png`) });
    // The results on a phone: the force chart and the tiles, as a supervisor sees them.
    await page.locator('#summary').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(shots, `layout-${width}-results.png`) });
    await context.close();
    assert.deepEqual([...new Set(problems)], []);
  });
}

test('charts draw at 320 px wide with a legend above the plot, and the fit view in plain numbers', async () => {
  const { context, page } = await open(320, 700, { scale: 1 });
  await page.goto(url, { waitUntil: 'load' });
  await ready(page);
  await page.waitForTimeout(300);
  assert.equal(await page.textContent('#err-general'), '');
  await assertChartsDrawn(page, '320 px');
  const o = await overflow(page);
  assert.ok(o.scroll <= o.inner, `page is ${o.scroll} px wide in ${o.inner} px`);
  await page.click('#fit-details summary');
  await page.waitForFunction(() => Number(document.body.dataset.fits ?? 0) > 0, null, { timeout: 30_000 });
  const s = await canvasStats(page, 'fit-chart');
  assert.ok(s.nonWhite > 0.02, JSON.stringify(s));
  const svg = await page.evaluate(async () => {
    const { fitViewSvg, fitViewOf, shippedCalculator } = await import('./calc.js');
    return fitViewSvg(await fitViewOf(await shippedCalculator('correa2012-table1')), 320, 240);
  });
  assert.match(svg, /Receptance magnitude \|α\| \(nm\/N\)/);
  assert.doesNotMatch(svg, /\de-\d/);
  assert.doesNotMatch(svg, /VectorFitting/);
  await page.screenshot({ path: join(shots, 'layout-320.png'), fullPage: true });
  await context.close();
  assert.deepEqual([...new Set(problems)], []);
});

// ---------------------------------------------------------------- link and state file
/** A measured-like profile: 2,400 samples at 0.5 mm, r to 0.1 µm (4 decimals), a dip and noise. */
function longProfile() {
  const x = [];
  const r = [];
  let seed = 12345;
  for (let i = 0; i < 2400; i++) {
    seed = (seed * 1103515245 + 12345) % 2147483648;
    const noise = (seed / 2147483648 - 0.5) * 0.004;
    const u = (i - 1200) / 120;
    x.push(i / 2);
    r.push(Number((0.12 * Math.exp(-u * u) + noise).toFixed(4)) + 0); // + 0: no -0
  }
  return { x_mm: x, r_mm: r };
}

/** A state file (link.js's document) for `scenario` changes on the page's default case. */
async function stateFile(page, changes) {
  const doc = await page.evaluate(async () => {
    const { pageDocument } = await import('./storage.js');
    return pageDocument();
  });
  const out = changes(structuredClone(doc));
  const path = join(shots, `state-${Date.now()}.json`);
  writeFileSync(path, JSON.stringify(out));
  return path;
}

test('a 2,400-point profile link is under 8,000 characters, round-trips exactly, carries edited limits; old links open', async () => {
  const { context, page } = await openPage(1400, 1000);
  const profile = longProfile();
  const file = await stateFile(page, (d) => {
    d.scenario.weld = { name: 'measured weld W-2400', x_mm: profile.x_mm, r_mm: profile.r_mm, position_fraction_of_bay: null };
    d.report = { weld_id: 'W-2400', engineer: 'A. Tester' };
    return d;
  });
  let n = await runs(page);
  await page.setInputFiles('#open-state-file', file);
  await settle(page, n);
  assert.deepEqual(await page.evaluate(() => window.wheelrail.profile), profile);
  assert.equal(await page.inputValue('#report_weld_id'), 'W-2400');
  assert.match(await page.textContent('#profile-source'), /measured weld W-2400 \(2400 samples\)/);
  // Edited limits: a tighter band flips the verdict.
  await page.click('#criteria-details summary');
  const before = await page.evaluate(() => document.body.dataset.verdict);
  n = await runs(page);
  const field = page.locator('#criteria-editor input[data-path="bands.bands.0.dip_low_min_mm"]');
  await field.fill(before === 'pass' ? '-0.01' : '-5');
  await settle(page, n);
  const verdict = await page.evaluate(() => document.body.dataset.verdict);
  assert.notEqual(verdict, before);
  const link = await page.evaluate(() => window.wheelrail.link());
  console.log(`[e2e] link for a 2,400-point profile: ${link.length} characters`);
  assert.ok(link.length < 8000, `${link.length} characters`);
  const text = inflateRawSync(Buffer.from(link.split('#z=')[1], 'base64url')).toString('utf8');
  assert.doesNotMatch(text, /undefined|""/);
  const doc = JSON.parse(text);
  assert.equal(doc.format, 'wheelrail-page-state');
  assert.equal(doc.limits, 'edited');
  // The address bar keeps a link to what is on screen.
  await page.waitForFunction(() => location.hash.startsWith('#z='));

  // A fresh context: the same profile to the bit, the same verdict with the link's limits, and the question.
  const fresh = await open(1400, 1000);
  await fresh.page.goto(link, { waitUntil: 'load' });
  await ready(fresh.page);
  await fresh.page.waitForTimeout(300);
  assert.deepEqual(await fresh.page.evaluate(() => window.wheelrail.profile), profile);
  assert.equal(await fresh.page.evaluate(() => document.body.dataset.verdict), verdict);
  assert.equal(await fresh.page.textContent('#sum-max-force'), await page.textContent('#sum-max-force'));
  assert.ok(await fresh.page.locator('#limits-ask').isVisible());
  assert.equal(await fresh.page.evaluate(() => localStorage.getItem('wheelrail.limits.v1')), null);

  // The first context has its own saved limits: a link with the shipped ones does not overwrite them.
  const mine = await page.evaluate(() => localStorage.getItem('wheelrail.limits.v1'));
  assert.ok(mine);
  const shipped = await fresh.page.evaluate(async () => {
    const { set } = await import('./state.js');
    const { shippedCriteria } = await import('./calc.js');
    set({ criteria: shippedCriteria() }, { restore: true });
    return window.wheelrail.link();
  });
  const other = await page.context().newPage();
  await other.goto(shipped, { waitUntil: 'load' });
  await ready(other);
  assert.ok(await other.locator('#limits-ask').isVisible());
  assert.equal(await other.evaluate(() => localStorage.getItem('wheelrail.limits.v1')), mine);
  await other.close();
  await fresh.context.close();

  // Old links still open: the scenario document, base64url…
  const s = JSON.parse(JSON.stringify(await page.evaluate(() => window.wheelrail.scenario)));
  s.speed_kmh = 77;
  const old = `${url}#scenario=${Buffer.from(JSON.stringify(s)).toString('base64url')}`;
  const third = await open(1000, 900);
  await third.page.goto(old, { waitUntil: 'load' });
  await ready(third.page);
  assert.equal(await third.page.inputValue('#speed_kmh'), '77');
  assert.deepEqual(await third.page.evaluate(() => window.wheelrail.profile), profile);
  // …and the field list of the first pages.
  // (pasted into the address bar of the open page: a new fragment is applied at once)
  await third.page.goto(`${url}#v=1&speed_kmh=95&profile=0:0,400:0,500:0.1,600:0,1000:0`, { waitUntil: 'load' });
  await third.page.waitForFunction(() => document.getElementById('speed_kmh').value === '95' &&
    window.wheelrail.profile.x_mm.length === 5, null, { timeout: 20_000 });
  await third.context.close();

  // Save as file: the whole state, versioned, opens again.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#save-state')]);
  const saved = JSON.parse(readFileSync(await download.path(), 'utf8'));
  assert.equal(saved.version, 1);
  assert.equal(saved.report.weld_id, 'W-2400');
  assert.deepEqual(saved.scenario.weld.r_mm, profile.r_mm);
  assert.ok(saved.scenario.assessment.criteria.bands);
  await context.close();
  assert.deepEqual([...new Set(problems)], []);
});

// ---------------------------------------------------------------- report
test('the report: header fields, only the active inputs, SVG charts; one page at A4 and at US Letter', async () => {
  const { context, page } = await openPage(1400, 1000);
  const header = { report_weld_id: 'W-17/2026', report_line_km: 'Up Main, 12.345 km', report_date: '2026-12-01',
    report_engineer: 'J. Doe', report_notes: 'Ground on 30 November.' };
  for (const [id, v] of Object.entries(header)) await page.fill(`#${id}`, v);
  await page.focus('#speed_kmh');
  await page.evaluate(() => window.wheelrail.preparePrint());
  await page.emulateMedia({ media: 'print' });
  const printed = await page.evaluate((ids) => ({
    header: document.getElementById('print-header').innerText,
    meta: document.getElementById('print-meta').innerText,
    charts: [...document.querySelectorAll('img.print-chart')].map((i) => ({ src: i.src.slice(0, 26), w: i.naturalWidth, h: i.naturalHeight,
      shown: i.getBoundingClientRect().width > 0 })),
    canvases: ids.map((id) => document.getElementById(id).getBoundingClientRect().width),
    flat: document.getElementById('flat-inputs').getBoundingClientRect().height,
    text: document.body.innerText,
  }), CHARTS);
  for (const v of Object.values(header)) assert.ok(printed.header.includes(v), `${v} not in ${printed.header}`);
  assert.equal(printed.charts.length, 3);
  for (const c of printed.charts) {
    assert.equal(c.src, 'data:image/svg+xml;charset');
    assert.ok(c.shown, JSON.stringify(c));
  }
  assert.deepEqual(printed.canvases, [0, 0, 0], 'the canvases are replaced by the SVG charts');
  assert.equal(printed.flat, 0, 'an unticked flat is not printed');
  assert.doesNotMatch(printed.text, /drag a point|Drag a point|Pin this result|Save as file/);
  assert.match(printed.meta, /Weld profile: example synthetic/);
  for (const format of ['A4', 'Letter']) {
    const pdf = await page.pdf({ path: join(shots, `report-${format}.pdf`), format, printBackground: true });
    const pages = (pdf.toString('latin1').match(/\/Type\s*\/Page[^s]/g) ?? []).length;
    console.log(`[e2e] report at ${format}: ${pages} page(s), ${(pdf.length / 1024).toFixed(0)} KiB`);
    assert.equal(pages, 1, `${format}: ${pages} pages`);
  }
  await page.screenshot({ path: join(shots, 'report-print-1400.png'), fullPage: true });
  await context.close();
  assert.deepEqual([...new Set(problems)], []);
});

// ---------------------------------------------------------------- compare
test('compare: pin two runs at different speeds, both traces and the table, the CSV of the pinned series', async () => {
  const { context, page } = await openPage(1400, 1000);
  for (const speed of ['60', '120']) {
    const n = await runs(page);
    await page.fill('#speed_kmh', speed);
    await settle(page, n);
    await page.click('#pin-run');
  }
  const n = await runs(page);
  await page.fill('#speed_kmh', '90');
  await settle(page, n);
  const pins = await page.evaluate(() => window.wheelrail.pins);
  assert.deepEqual(pins.map((p) => p.label), ['pinned A: 60 km/h', 'pinned B: 120 km/h']);
  // Both traces, in their colours, over the force and displacement charts.
  for (const id of ['force-chart', 'displacement-chart', 'profile-chart']) {
    const purple = await canvasStats(page, id, [148, 103, 189]);
    // On the profile chart the same profile lies under the sample dots: a little purple shows.
    assert.ok(purple.near > (id === 'profile-chart' ? 40 : 300), `${id}: no trace of pin A ${JSON.stringify(purple)}`);
  }
  for (const id of ['force-chart', 'displacement-chart']) {
    const brown = await canvasStats(page, id, [140, 86, 75]);
    assert.ok(brown.near > 300, `${id}: no trace of pin B ${JSON.stringify(brown)}`);
  }
  const table = await page.textContent('#pins-table');
  assert.match(table, /pinned A/);
  assert.match(table, /pinned B/);
  const cells = await page.$$eval('#pins-table tbody tr:nth-child(3) td', (t) => t.map((c) => Number(c.textContent)));
  assert.equal(cells.length, 3);
  assert.ok(cells.every((v) => v > 100), `max forces ${cells}`);
  assert.notEqual(cells[1], cells[2]);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-pins')]);
  const lines = readFileSync(await download.path(), 'utf8').trim().split('\n');
  assert.equal(lines[1], 'pin,label,x_m,force_kn,wheel_mm,rail_mm');
  const body = lines.slice(2);
  assert.equal(body.filter((l) => l.startsWith('A,')).length, body.filter((l) => l.startsWith('B,')).length);
  assert.ok(body.length > 2000);
  await page.screenshot({ path: join(shots, 'compare-1400.png'), fullPage: false });
  await context.close();
  assert.deepEqual([...new Set(problems)], []);
});

// ---------------------------------------------------------------- sweeps
test('the speed sweep takes its range and flags a largest force at the end of it', async () => {
  const { context, page } = await openPage(1400, 1000);
  await page.fill('#sweep-from', '20');
  await page.fill('#sweep-to', '160');
  await page.fill('#sweep-steps', '8');
  await page.click('#sweep-speed');
  await page.waitForFunction(() => Number(document.body.dataset.sweeps ?? 0) > 0, null, { timeout: 60_000 });
  const rows = await page.$$eval('#sweep-table tbody tr', (t) => t.length);
  assert.equal(rows, 8);
  const status = await page.textContent('#sweep-status');
  const end = await page.evaluate(() => document.body.dataset.sweepEnd);
  const last = await page.$$eval('#sweep-table tbody tr', (t) => t.map((r) => Number(r.cells[1].textContent)));
  const k = last.indexOf(Math.max(...last));
  assert.equal(end, k === 0 || k === last.length - 1 ? 'yes' : 'no', status);
  if (end === 'yes') assert.match(status, /at the (end|start) of the range/);
  // A bad range: a typed error naming the field in km/h.
  await page.fill('#sweep-to', '10');
  await page.click('#sweep-speed');
  assert.match(await page.textContent('#err-sweep'), /sweep speed to \(km\/h\): enter a speed above the start, 20 km\/h/);
  await context.close();
  assert.deepEqual([...new Set(problems)], []);
});

// ---------------------------------------------------------------- hostile text
test('hostile text from a state file, a link and a CSV stays text; the CSP is present; no innerHTML', async () => {
  for (const f of readdirSync(join(root, 'www')).filter((n) => n.endsWith('.js') || n.endsWith('.html'))) {
    const text = readFileSync(join(root, 'www', f), 'utf8');
    assert.doesNotMatch(text, /innerHTML|outerHTML|insertAdjacentHTML|document\.write/, `www/${f}`);
  }
  const { context, page } = await openPage(1400, 1000);
  const csp = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', 'content');
  assert.match(csp, /script-src 'self' 'wasm-unsafe-eval'/);
  const file = await stateFile(page, (d) => {
    d.example = HOSTILE;
    d.report = { weld_id: HOSTILE, line_km: HOSTILE, date: HOSTILE, engineer: HOSTILE, notes: HOSTILE };
    d.scenario.weld = { name: HOSTILE, x_mm: [0, 400, 500, 600, 1000], r_mm: [0, 0, 0.1, 0, 0], position_fraction_of_bay: null };
    d.scenario.assessment.criteria = structuredClone(d.scenario.assessment.criteria ?? null);
    return d;
  });
  let n = await runs(page);
  await page.setInputFiles('#open-state-file', file);
  await settle(page, n);
  // The criteria sources too, edited as a user would.
  await page.click('#criteria-details summary');
  await page.fill('#criteria-band-source', `</textarea>${HOSTILE}`);
  await page.waitForTimeout(300);
  n = await runs(page);
  await page.fill('#csv-text', `${HOSTILE}\n# ${HOSTILE}\n0,0\n400,0\n500,0.1\n600,0\n1000,0\n`);
  await page.click('#csv-load');
  await page.waitForTimeout(500);
  await page.evaluate(() => window.wheelrail.preparePrint());
  assert.equal(await page.evaluate(() => window.__x), undefined);
  assert.equal(await page.evaluate(() => document.querySelectorAll('img[src="x"]').length), 0);
  const link = await page.evaluate(() => window.wheelrail.link());
  await page.reload({ waitUntil: 'load' });
  await ready(page);
  await page.waitForTimeout(300);
  assert.equal(await page.evaluate(() => window.__x), undefined);
  const fresh = await open(1400, 1000);
  await fresh.page.goto(link, { waitUntil: 'load' });
  await ready(fresh.page);
  await fresh.page.evaluate(() => window.wheelrail.preparePrint());
  await fresh.page.waitForTimeout(300);
  assert.equal(await fresh.page.evaluate(() => window.__x), undefined);
  assert.equal(await fresh.page.inputValue('#report_weld_id'), HOSTILE);
  await fresh.page.reload({ waitUntil: 'load' });
  await ready(fresh.page);
  assert.equal(await fresh.page.evaluate(() => window.__x), undefined);
  await fresh.context.close();
  await context.close();
  assert.deepEqual([...new Set(problems)], []);
});

// ---------------------------------------------------------------- embedding
for (const width of [390, 1000]) {
  test(`the compact embedded views at ${width} px: force and assessment under 600 px high, nothing too wide`, async () => {
    const { context, page } = await open(width, 900);
    await page.goto(new URL('embed-example.html', url).href, { waitUntil: 'load' });
    const frames = {};
    for (const id of ['shipped', 'inline', 'force-view', 'assessment-view']) {
      const handle = await page.waitForSelector(`#${id} >> iframe`);
      await handle.scrollIntoViewIfNeeded();
      const frame = await handle.contentFrame();
      try {
        await frame.waitForFunction(() => document.body?.dataset.ready === '1', null, { timeout: 40_000 });
      } catch (err) {
        assert.fail(`${id} (${frame.url()}) not ready: ${err.message}`);
      }
      frames[id] = frame;
    }
    await page.waitForTimeout(500);
    const heights = await page.evaluate(() => Object.fromEntries(['force-view', 'assessment-view', 'shipped']
      .map((id) => [id, document.getElementById(id).getBoundingClientRect().height])));
    console.log(`[e2e] embedded heights at ${width} px: ${JSON.stringify(heights)}`);
    assert.ok(heights['force-view'] < 600 && heights['force-view'] > 150, JSON.stringify(heights));
    assert.ok(heights['assessment-view'] < 600 && heights['assessment-view'] > 100, JSON.stringify(heights));
    const o = await overflow(page);
    assert.ok(o.scroll <= o.inner, `embedding page is ${o.scroll} px wide in ${o.inner} px`);
    for (const [id, f] of Object.entries(frames)) {
      const fo = await overflow(f);
      assert.ok(fo.scroll <= fo.inner, `${id}: ${fo.scroll} px in ${fo.inner} px`);
    }
    // The force view: its chart drawn, a speed slider that re-runs.
    const s = await canvasStats(frames['force-view'], 'force-chart');
    assert.ok(s.nonWhite > 0.02 && s.near > 300, JSON.stringify(s));
    const before = await frames['force-view'].textContent('#sum-max-force');
    const n = await runs(frames['force-view']);
    await frames['force-view'].locator('#embed-speed').fill('150');
    await frames['force-view'].waitForFunction((k) => Number(document.body.dataset.runs) > k, n);
    await frames['force-view'].waitForTimeout(300);
    assert.equal(await frames['force-view'].inputValue('#speed_kmh'), '150');
    assert.notEqual(await frames['force-view'].textContent('#sum-max-force'), before);
    assert.ok(await frames['force-view'].locator('#embed-weld-position').isVisible());
    // The assessment view: the verdict.
    await frames['assessment-view'].waitForFunction(() => /^(PASS|FAIL)$/.test(document.getElementById('assess-verdict').textContent.trim()), null, { timeout: 20_000 });
    assert.equal(await frames['assessment-view'].textContent('#assess-verdict'), 'FAIL');
    await page.locator('#force-view').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(shots, `embed-compact-${width}.png`), fullPage: true });
    await context.close();
    assert.deepEqual([...new Set(problems)], []);
  });
}

test('a profile_url on another origin is fetched only after the user agrees, and says where from', async () => {
  // localhost and 127.0.0.1 are different origins for the browser.
  const here = new URL(url);
  const elsewhere = `http://localhost:${here.port}/data/welds/synthetic-dip-0.35mm-fails-1mm.csv`;
  const { context, page } = await open(1400, 1000);
  const asked = [];
  page.on('request', (r) => { if (r.url().startsWith('http://localhost')) asked.push(r.url()); });
  await page.goto(`${url}#v=1&speed_kmh=90&profile_url=${encodeURIComponent(elsewhere)}`, { waitUntil: 'load' });
  await ready(page);
  await page.waitForTimeout(300);
  assert.ok(await page.locator('#fetch-ask').isVisible());
  assert.match(await page.textContent('#fetch-ask'), /from another site: http:\/\/localhost:\d+\/data\/welds\/synthetic-dip-0\.35mm-fails-1mm\.csv/);
  assert.deepEqual(asked, [], 'nothing fetched before the user agrees');
  assert.equal((await page.evaluate(() => window.wheelrail.profile)).x_mm.length > 0, true, 'the example is shown meanwhile');
  await page.click('#fetch-ask button:first-of-type');
  await page.waitForTimeout(500);
  assert.equal(asked.length, 1);
  await context.close();
  // A server without CORS refuses it: that failure is the only error expected here.
  assert.ok(problems.every((p) => /CORS|Failed to fetch|ERR_FAILED|localhost/.test(p)), problems.join("\n"));
});
