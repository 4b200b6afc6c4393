// End-to-end test of the calculator embedded in a real documentation site: a
// small MkDocs site (Material theme, its instant navigation: pages change
// without a reload) built here with `mkdocs build`, served from a second
// origin with the strict Content-Security-Policy such sites set, embedding the
// calculator from the first origin with the <wheelrail-calculator> element and
// with a plain iframe, in the full and the compact (force) views, on two pages;
// at 1280 px on a host that serves .wasm as application/wasm, at 390 px on one
// that serves it as application/octet-stream (the wasm-bindgen glue's fallback).
//
//   node --test tests/e2e/docsite.test.mjs
//
// It starts its own two servers (tests/e2e/docsite/server.mjs), since it sets
// their headers: the calculator (www/, pkg/, pkg-worker/, data/ of this repo)
// on http://127.0.0.1:P, the site on http://localhost:Q. WHEELRAIL_E2E_URL
// (the suite's server) is not needed. Screenshots: target/e2e/docsite-*.png.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { ARGS, canvasStats } from './chromium.mjs';
import { serve } from './docsite/server.mjs';
import { buildSite, mkdocsPath, strictCsp } from './docsite/site.mjs';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const { chromium } = createRequire(join(root, '.tools', 'package.json'))('playwright-core');
const executablePath = process.env.CHROMIUM ?? '/usr/bin/chromium';
const shots = join(root, 'target', 'e2e');
let browser;
/** The two sites, each with its own pair of origins: `plain` (.wasm served as application/wasm) and `octet`. */
const sites = {};

/** The calculator page's own policy (its <meta> in www/index.html). */
function pagePolicy() {
  const html = readFileSync(join(root, 'www', 'index.html'), 'utf8');
  return html.match(/<meta http-equiv="Content-Security-Policy" content="([^"]+)">/)[1];
}

/**
 * The calculator's server (this repo's www/, pkg/, pkg-worker/, data/ on
 * 127.0.0.1, .wasm served as `wasmType`; its pages with the page's own policy
 * as a header too, as a host may send it, plus the frame-ancestors a header
 * alone can set: the site) and the documentation site's (localhost, its
 * strict CSP on every page), the site built for these two origins in target/`name`.
 */
async function makeSite(name, wasmType) {
  const site = { csp: '' };
  const pages = (path) => /\.html$|\/$/.test(path);
  site.calc = await serve(root, {
    only: ['www', 'pkg', 'pkg-worker', 'data'],
    wasmType,
    headers: (path) => (pages(path) ? { 'Content-Security-Policy': `${pagePolicy()}; frame-ancestors ${site.docs.origin}` } : {}),
  });
  site.docs = await serve(join(root, 'target', name, 'site'), {
    name: 'localhost',
    headers: (path) => (pages(path) ? { 'Content-Security-Policy': site.csp } : {}),
  });
  const dir = await buildSite(root, join(root, 'target', name), { docs: site.docs.origin, calc: site.calc.origin });
  site.csp = strictCsp(dir, site.calc.origin);
  return site;
}

before(async () => {
  assert.ok(existsSync(mkdocsPath(root)), 'mkdocs missing: run scripts/setup.sh (it makes .tools/docsite-venv)');
  assert.ok(existsSync(join(root, 'pkg', 'wheelrail_bg.wasm')), 'pkg/ missing: run scripts/build-wasm.sh');
  mkdirSync(shots, { recursive: true });
  const t0 = performance.now();
  [sites.plain, sites.octet] = await Promise.all([makeSite('docsite', 'application/wasm'), makeSite('docsite-octet', 'application/octet-stream')]);
  console.log(`[docsite] two mkdocs builds: ${(performance.now() - t0).toFixed(0)} ms; calculator ${sites.plain.calc.origin}, site ${sites.plain.docs.origin}`);
  console.log(`[docsite] the site's CSP: ${sites.plain.csp}`);
  browser = await chromium.launch({ executablePath, args: ARGS, headless: true });
});

after(async () => {
  await browser?.close();
  for (const s of Object.values(sites)) {
    await s.calc.close();
    await s.docs.close();
  }
});

/**
 * A fresh browser context on the site at `width` px: every request, console
 * error, uncaught exception, failed request and CSP violation (in the site's
 * page and in the calculator's frames and workers) recorded.
 */
async function open(site, width, height = 900) {
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1 });
  const requests = [];
  const problems = [];
  const warnings = [];
  context.on('request', (r) => requests.push(r.url()));
  await context.addInitScript(() => {
    document.addEventListener('securitypolicyviolation', (e) => {
      console.error(`CSP violation on ${location.origin}: ${e.violatedDirective} blocked ${e.blockedURI}`);
    });
  });
  const page = await context.newPage();
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console error: ${m.text()} (${m.location()?.url})`);
    if (m.type() === 'warning') warnings.push(m.text());
  });
  page.on('pageerror', (e) => problems.push(`uncaught exception: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()} for ${r.url()}`); });
  page.on('worker', (w) => w.on('console', (m) => {
    if (m.type() === 'error') problems.push(`worker console error: ${m.text()}`);
    if (m.type() === 'warning') warnings.push(m.text());
  }));
  return { ...site, context, page, requests, problems, warnings, width };
}

/** The calculator's frame of an element (`#id`, its iframe in the shadow root) or of a plain iframe (`#id`). */
async function calculatorFrame({ page, problems }, id) {
  let handle;
  try {
    handle = await page.waitForSelector(`#${id} iframe, iframe#${id}`, { state: 'attached', timeout: 10_000 });
  } catch (err) {
    assert.fail(`no calculator frame #${id}: ${err.message}\n${problems.join('\n')}`);
  }
  await handle.scrollIntoViewIfNeeded();
  const frame = await handle.contentFrame();
  try {
    await frame.waitForFunction(() => document.body?.dataset.ready === '1' && Number(document.body.dataset.runs ?? 0) > 0,
      null, { timeout: 90_000 });
  } catch (err) {
    assert.fail(`${id} (${frame.url()}) did not draw: ${err.message}\n${problems.join('\n')}`);
  }
  return frame;
}

/**
 * The calculator `id` on the site's page has drawn: its force chart has a
 * curve, the largest force is a figure in kN (shown, in the full view), and its
 * frame's height follows the content (within 2 px, no inner scroll bar).
 * Resolves to the largest force's text.
 */
async function assertCalculator(at, id, view) {
  const { page, width } = at;
  const t0 = performance.now();
  const frame = await calculatorFrame(at, id);
  const tReady = performance.now() - t0;
  // Embedded, the page registers no service worker (app.js sets data-sw when it does).
  assert.equal(await frame.evaluate(() => document.body.dataset.sw), undefined, `${id}: a service worker`);
  const s = await canvasStats(frame, 'force-chart');
  assert.ok(s.cssW >= 250 && s.cssH >= 150, `${id}: force chart ${s.cssW}×${s.cssH} CSS px`);
  assert.ok(s.nonWhite > 0.02 && s.nonWhite < 0.6 && s.near > 300, `${id}: the force chart looks blank: ${JSON.stringify(s)}`);
  const force = await frame.textContent('#sum-max-force');
  assert.match(force, /^\d+\.\d kN at x = \d+\.\d\d m$/, `${id}: largest force`);
  const kn = Number(force.match(/^(\d+\.\d)/)[1]);
  // The static wheel loads of these pages are 90 and 100 kN: a dip adds to them.
  assert.ok(kn > 90 && kn < 400, `${id}: ${force}`);
  assert.equal(await frame.locator('#sum-max-force').isVisible(), view === 'full', `${id}: the summary shows in the full view only`);
  assert.equal(await frame.locator('#inputs').isVisible(), view === 'full', `${id}: the inputs show in the full view only`);
  // The frame follows its content: poll, the height message follows a ResizeObserver.
  let last;
  for (let i = 0; i < 50; i++) {
    const content = await frame.evaluate(() => {
      const cs = getComputedStyle(document.body);
      return document.body.offsetHeight + parseFloat(cs.marginTop) + parseFloat(cs.marginBottom);
    });
    const box = await page.evaluate((id) => document.getElementById(id).getBoundingClientRect().height, id);
    const inner = await frame.evaluate(() => ({ scroll: document.documentElement.scrollHeight, client: document.documentElement.clientHeight }));
    last = { content, box, inner };
    if (Math.abs(box - content) <= 2 && inner.scroll <= inner.client + 1) break;
    await page.waitForTimeout(100);
  }
  assert.ok(Math.abs(last.box - last.content) <= 2, `${id}: frame ${last.box} px high for ${last.content} px of content`);
  assert.ok(last.inner.scroll <= last.inner.client + 1, `${id}: an inner scroll bar (${JSON.stringify(last.inner)})`);
  if (view !== 'full') assert.ok(last.box < 700, `${id}: the compact view is ${last.box} px high`);
  // What a reader sees there: the viewport with the calculator's result in it
  // (a compact view whole; the full view from its summary, below the site's 48 px bar).
  const summary = view === 'full' ? await frame.evaluate(() => document.getElementById('summary').getBoundingClientRect().top) : 0;
  await page.evaluate(([id, view, summary]) => {
    const box = document.getElementById(id).getBoundingClientRect();
    scrollBy(0, view === 'full' ? box.top + summary - 60 : box.top + box.height / 2 - innerHeight / 2);
  }, [id, view, summary]);
  await page.waitForTimeout(150);
  await page.screenshot({ path: join(shots, `docsite-${id}-${width}.png`) });
  console.log(`[docsite] ${id} at ${width} px: drawn ${tReady.toFixed(0)} ms, checked ${(performance.now() - t0).toFixed(0)} ms`);
  return { frame, force, height: last.box };
}

/** Follows the content link `text` on the site: Material's instant navigation, no page load. */
async function navigate(page, text, heading) {
  await page.evaluate(() => { window.__sameDocument = true; });
  const link = page.locator('article a', { hasText: text }).first();
  // The frames above it may still be settling to their content's height: let the link stay put first.
  let y;
  for (let i = 0; i < 20; i++) {
    await link.scrollIntoViewIfNeeded();
    const box = await link.boundingBox();
    if (box && y === box.y) break;
    y = box?.y;
    await page.waitForTimeout(150);
  }
  await link.click();
  try {
    await page.waitForFunction((h) => document.querySelector('article h1')?.textContent.trim() === h, heading, { timeout: 30_000 });
  } catch (err) {
    const now = await page.evaluate(() => `${location.href}: ${document.querySelector('article h1')?.textContent}`);
    assert.fail(`${text}: not on "${heading}" (${now}): ${err.message}`);
  }
  assert.equal(await page.evaluate(() => window.__sameDocument), true, `${text}: the page was reloaded, not navigated in place`);
}

/**
 * What the embedded calculators downloaded from their host: no service worker
 * and so no precache of every file (both wasm modules, every fit and weld) for a reader of one page.
 */
function assertNoPrecache({ requests, calc }) {
  const fromCalc = requests.filter((u) => u.startsWith(calc.origin)).map((u) => new URL(u).pathname);
  assert.deepEqual(fromCalc.filter((p) => /\/sw\.js$|\/build-id\.js$/.test(p)), [], 'an embedded calculator registered its service worker');
  return fromCalc.length;
}

/** The origins of every request other than the site's and the calculator's. */
function thirdOrigins({ requests, calc, docs }) {
  const mine = new Set([calc.origin, docs.origin]);
  return [...new Set(requests.filter((u) => /^https?:/.test(u)).map((u) => new URL(u).origin))].filter((o) => !mine.has(o));
}

const noOverflow = async (page) => {
  const o = await page.evaluate(() => ({ scroll: document.documentElement.scrollWidth, inner: innerWidth }));
  assert.ok(o.scroll <= o.inner, `the site's page is ${o.scroll} px wide in ${o.inner} px`);
};

/**
 * Page 1 (the element in the full view, an iframe in the force view), then by
 * instant navigation page 2 (the element in the force view, an iframe in the
 * full view), and with `back`, page 1 again.
 */
async function tour(at, { back }) {
  const { page, docs, csp, width } = at;
  const t0 = performance.now();
  const response = await page.goto(`${docs.origin}/`, { waitUntil: 'domcontentloaded' });
  assert.equal(response.headers()['content-security-policy'], csp);
  assert.match(csp, /frame-src http:\/\/127\.0\.0\.1:\d+/);
  assert.doesNotMatch(csp, /unsafe-eval|wasm-unsafe-eval|script-src[^;]*unsafe-inline/);

  const full = await assertCalculator(at, 'weld-full', 'full');
  const frame = await assertCalculator(at, 'weld-frame', 'force');
  await noOverflow(page);

  await navigate(page, 'speeds on the Pieringer track', 'Speeds');
  const compact = await assertCalculator(at, 'speed-compact', 'force');
  const whole = await assertCalculator(at, 'speed-frame', 'full');
  await noOverflow(page);
  // The compact element's slider re-runs its calculator.
  const runs = await compact.frame.evaluate(() => Number(document.body.dataset.runs));
  await compact.frame.locator('#embed-speed').fill('160');
  await compact.frame.waitForFunction((k) => Number(document.body.dataset.runs) > k && document.getElementById('speed_kmh').value === '160', runs);
  await compact.frame.waitForTimeout(200);
  assert.notEqual(await compact.frame.textContent('#sum-max-force'), compact.force);
  // The plain iframe grows with its content: open the charts' table.
  await whole.frame.evaluate(() => { document.getElementById('series-details').open = true; });
  await page.waitForFunction(([h]) => document.getElementById('speed-frame').getBoundingClientRect().height > h + 100, [whole.height]);

  // A site that runs the element's script again (a theme re-inserting scripts on navigation): no error, no second definition.
  await page.evaluate((src) => new Promise((ok, fail) => {
    const again = Object.assign(document.createElement('script'), { src });
    again.onload = ok;
    again.onerror = () => fail(new Error(`${src} did not load again`));
    document.body.append(again);
  }), `${at.calc.origin}/www/wheelrail-calculator.js`);

  if (back) {
    // The calculators of page 1 start again in the new content, with the same figures.
    await navigate(page, 'welds', 'Welds');
    assert.equal((await assertCalculator(at, 'weld-full', 'full')).force, full.force);
    assert.equal((await assertCalculator(at, 'weld-frame', 'force')).force, frame.force);
  }
  console.log(`[docsite] ${width} px: ${(performance.now() - t0).toFixed(0)} ms; heights: element full ${full.height} px, ` +
    `iframe force ${frame.height} px, element force ${compact.height} px, iframe full ${whole.height} px; ${at.requests.length} requests`);
  return { full, whole };
}

/** Every check of a tour, and what the embedded calculators asked of their host. */
function assertClean(at) {
  assert.deepEqual(thirdOrigins(at), [], 'a request to a third origin');
  console.log(`[docsite] ${at.width} px: ${assertNoPrecache(at)} requests to the calculator's host`);
  assert.deepEqual(at.problems, []);
}

// Independent contexts and servers: DOCSITE_CONCURRENCY=2 runs them side by side.
describe('the calculator on a documentation site', { concurrency: Number(process.env.DOCSITE_CONCURRENCY ?? 1) }, () => {
  test('MkDocs site at 1280 px, second origin, strict CSP: element and iframe, full and compact, there and back by instant navigation', async () => {
    const at = await open(sites.plain, 1280);
    await tour(at, { back: true });
    await at.context.close();
    assertClean(at);
  });

  test('the same at 390 px, on a host that serves .wasm as application/octet-stream: the glue falls back to WebAssembly.instantiate', async () => {
    const at = await open(sites.octet, 390);
    const types = new Set();
    at.page.on('response', (r) => { if (r.url().endsWith('.wasm')) types.add(`${new URL(r.url()).pathname}: ${r.headers()['content-type']}`); });
    const { whole } = await tour(at, { back: false });
    // The worker's module too: the full view's worst case over the bay runs in the worker.
    await whole.frame.waitForFunction(() => window.wheelrail.bay?.worst_max_force_kn > 0, null, { timeout: 30_000 });
    const seen = [...types].join('; ');
    assert.ok(seen.includes('/pkg/wheelrail_bg.wasm: application/octet-stream'), seen);
    assert.ok(seen.includes('/pkg-worker/wheelrail_bg.wasm: application/octet-stream'), `the worker's module: ${seen}`);
    const fallbacks = at.warnings.filter((w) => /instantiateStreaming.*application\/wasm/s.test(w));
    assert.ok(fallbacks.length >= 2, `the page's and the worker's fallback warnings: ${at.warnings.join(' | ')}`);
    console.log(`[docsite] wrong MIME: ${seen}; ${fallbacks.length} fallback warnings`);
    await at.context.close();
    assertClean(at);
  });
});
