// End-to-end test of the track supports (www/supports.js): a sleeper voided
// by a click on its mark on the force chart, fitted in the page's worker
// (timed: under 30 s), the peak force against the nominal run, the report's
// list of the deviation, the list in the inputs (add, edit, remove), the fit
// cache (re-voiding the same sleeper does not refit), a bad value named by the
// core, the link and a reload keeping the supports, screenshots at phone
// and desktop widths, and the fits kept across reloads (IndexedDB): restored
// without the worker, an altered entry refitted, the cache cleared.
//
//   WHEELRAIL_E2E_URL=http://127.0.0.1:8080/www/ node --test tests/e2e/supports.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { mkdirSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchPage, settleRuns } from './chromium.mjs';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const { chromium } = createRequire(join(root, '.tools', 'package.json'))('playwright-core');

const url = process.env.WHEELRAIL_E2E_URL;
const shots = join(root, 'target', 'e2e');
/** The limit on the worker's fit, s. */
const FIT_LIMIT_S = 30;

let context;
let close;
let page;
const problems = [];

before(async () => {
  assert.ok(url, 'set WHEELRAIL_E2E_URL to the page, e.g. http://127.0.0.1:8080/www/');
  mkdirSync(shots, { recursive: true });
  ({ context, page, close } = await launchPage(chromium, { name: 'supports', viewport: { width: 1280, height: 900 }, problems }));
});

after(async () => {
  await close?.();
});

const runs = () => page.evaluate(() => Number(document.body.dataset.runs ?? 0));
const fits = () => page.evaluate(() => Number(document.body.dataset.stretchFits ?? 0));

async function fail(what, err) {
  await page.screenshot({ path: join(shots, 'supports-failed.png'), fullPage: true });
  assert.fail(`${what}: ${err.message}\nstatus: ${await page.textContent('#status')}\n` +
    `fit: ${await page.textContent('#supports-fit-status')}\n` +
    `errors: ${await page.evaluate(() => [...document.querySelectorAll('.field-error')].map((e) => e.textContent).join(' | '))}\n` +
    problems.join('\n'));
}

/** Waits for a run after `before` runs, then for the debounce to settle. */
async function waitForRun(before, what, timeout = 20_000) {
  try {
    await page.waitForFunction((n) => Number(document.body.dataset.runs ?? 0) > n, before, { timeout });
  } catch (err) {
    await fail(`${what}: no re-simulation`, err);
  }
  await settleRuns(page);
}

const summary = () => page.evaluate(() => window.wheelrail.summary);

/** The client (CSS px) point of relative sleeper `n`'s mark on chart `name`, from the chart's last mapping. */
function sleeperPoint(name, n) {
  return page.evaluate(([name, n]) => {
    const m = window.wheelrail.chartMappings[name];
    const ref = window.wheelrail.layout.reference_sleeper_x_m;
    const l = window.wheelrail.summary.sleeper_spacing_m;
    const c = document.getElementById(`${name}-chart`);
    c.scrollIntoView({ block: 'center' });
    const r = c.getBoundingClientRect();
    const ratio = c.width / r.width;
    const x = ref + n * l;
    const px = m.left_px + ((x - m.x_left) / (m.x_right - m.x_left)) * (m.right_px - m.left_px);
    return { x: r.left + px / ratio, y: r.top + (m.top_px + m.bottom_px) / 2 / ratio, xM: x };
  }, [name, n]);
}

const signed = (n) => (n > 0 ? `+${n}` : String(n));
/** `t` as a regular expression matching it literally. */
const re = (t) => t.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
let voidN;
let nominalKn;
let voidedKn;
let fitS;

test('void the sleeper under the flat by clicking its mark on the force chart: fitted in the worker, the peak force rises', async () => {
  await page.goto(url, { waitUntil: 'load' });
  try {
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 30_000 });
  } catch (err) {
    await fail('no first result', err);
  }
  await waitForRun(0, 'first load');
  // The default case (the weld on the Table 1 track) with the page's wheel flat, every bay the same.
  let before = await runs();
  await page.check('#flat_on');
  await waitForRun(before, 'flat on');
  const s0 = await summary();
  nominalKn = s0.max_force_kn;
  assert.equal((await page.evaluate(() => window.wheelrail.scenario)).deviations, undefined);
  assert.match(await page.textContent('#supports'), /All sleepers nominal/);
  // The reference sleeper: the one nearest the weld's deepest point.
  const layout = await page.evaluate(() => window.wheelrail.layout);
  assert.ok(Math.abs(layout.reference_sleeper_x_m - Math.round(s0.weld_deepest_point_x_m / 0.6) * 0.6) < 1e-9,
    `reference sleeper ${layout.reference_sleeper_x_m} m, weld at ${s0.weld_deepest_point_x_m} m`);

  // A click a little off the mark still takes its sleeper; between two sleepers, none.
  const mid = await sleeperPoint('force', 0.5);
  await page.mouse.click(mid.x, mid.y);
  assert.equal(await page.evaluate(() => document.getElementById('support-dialog').open), false, 'a click between sleepers opens nothing');
  // The sleeper under the flat's impact (where it first meets the rail), counted from the reference sleeper.
  voidN = Math.round((s0.flat_first_contact_x_m - layout.reference_sleeper_x_m) / s0.sleeper_spacing_m);
  const p = await sleeperPoint('force', voidN);
  await page.mouse.click(p.x + 6, p.y);
  await page.waitForFunction(() => document.getElementById('support-dialog').open);
  assert.equal(await page.textContent('#support-dialog-title'), `Sleeper ${signed(voidN)}`);
  assert.match(await page.textContent('#support-dialog-where'), new RegExp(`x = ${p.xM.toFixed(3)} m`));
  // The labels state their units.
  const labels = await page.locator('.support-row label').allTextContents();
  assert.deepEqual(labels, ['Pad stiffness (−)', 'Pad damping (−)', 'Ballast stiffness (−)', 'Ballast damping (−)', 'Sleeper mass (under one rail) (−)']);
  await page.check('input[name=support-condition][value=custom]');
  await page.selectOption('#sd-pad_stiffness-unit', 'absolute');
  assert.equal(await page.textContent('#sd-pad_stiffness-label'), 'Pad stiffness (kN/mm)');
  await page.selectOption('#sd-pad_stiffness-unit', 'factor');
  await page.check('input[name=support-condition][value=voided]');
  const runsBefore = await runs();
  const fitsBefore = await fits();
  const t0 = Date.now();
  await page.click('#support-apply');
  // At once: the results are marked out of date while the worker fits, with progress and a cancel button.
  await page.waitForFunction(() => document.body.dataset.stretchFitting === '1', null, { timeout: 5_000 });
  assert.equal(await page.isVisible('#supports-cancel'), true);
  assert.match(await page.textContent('#supports-fit-status'), /^Fitting the track over the deviating sleepers… \d+ %/);
  assert.match(await page.evaluate(() => document.body.dataset.stale ?? ''), /results/);
  assert.match(await page.textContent('#stale-banner'), /track supports changed/);
  try {
    await page.waitForFunction((n) => Number(document.body.dataset.stretchFits ?? 0) > n, fitsBefore, { timeout: 120_000 });
  } catch (err) {
    await fail('no stretch fit', err);
  }
  fitS = (Date.now() - t0) / 1000;
  const workerMs = await page.evaluate(() => window.wheelrail.stretchFit.ms);
  await waitForRun(runsBefore, 'after the fit');
  console.log(`[e2e] stretch fit of one voided sleeper (correa2012-table1) in headless Chromium: ${(workerMs / 1000).toFixed(1)} s in the worker, ` +
    `${fitS.toFixed(1)} s from the click to the fit's end`);
  assert.ok(workerMs / 1000 < FIT_LIMIT_S, `the fit took ${(workerMs / 1000).toFixed(1)} s, over ${FIT_LIMIT_S} s`);
  assert.match(await page.textContent('#supports-fit-status'), /^Fitted in \d+\.\d s over \d+ bays each side/);
  assert.equal(await page.evaluate(() => document.body.dataset.stale ?? ''), '');

  const s1 = await summary();
  voidedKn = s1.max_force_kn;
  console.log(`[e2e] max force with the flat: nominal ${nominalKn.toFixed(2)} kN, sleeper ${signed(voidN)} under the flat voided ${voidedKn.toFixed(2)} kN ` +
    `(${(voidedKn - nominalKn >= 0 ? '+' : '')}${(voidedKn - nominalKn).toFixed(2)} kN, ${(100 * (voidedKn / nominalKn - 1)).toFixed(1)} %)`);
  assert.ok(voidedKn > nominalKn + 0.5, `voided ${voidedKn} kN, nominal ${nominalKn} kN`);
  // The run, the list and the scenario name the deviation.
  const dev = await page.evaluate(() => window.wheelrail.deviatingSleepers);
  assert.deepEqual(dev.map((d) => [d.relative_sleeper, d.description]), [[voidN, 'voided (ballast stiffness and damping × 0.1)']]);
  assert.ok(Math.abs(dev[0].x_m - p.xM) < 1e-6);
  assert.deepEqual((await page.evaluate(() => window.wheelrail.scenario)).deviations,
    { schema_version: 1, supports: [{ relative_sleeper: voidN, preset: 'voided' }] });
  assert.match(await page.textContent('#supports-list'), new RegExp(re(`Sleeper ${signed(voidN)} (x = ${p.xM.toFixed(3)} m): voided (ballast stiffness and damping × 0.1)`)));
  // The mark: the chart's own teal over the sleeper (drawn by the wasm module).
  const teal = await page.evaluate(([x]) => {
    const c = document.getElementById('force-chart');
    const r = c.getBoundingClientRect();
    const ratio = c.width / r.width;
    const px = Math.round((x - r.left) * ratio);
    const d = c.getContext('2d').getImageData(px - 3, 0, 7, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 40 && Math.abs(d[i + 1] - 128) < 30 && Math.abs(d[i + 2] - 128) < 30) n++;
    return n;
  }, [p.x]);
  assert.ok(teal > 200, `no teal mark at the voided sleeper (${teal} px)`);
  await page.locator('#force-chart').screenshot({ path: join(shots, 'supports-force-chart.png') });
  assert.doesNotMatch(await page.evaluate(() => document.body.innerText), /NaN|undefined/);
});

test('the report lists the deviating sleeper and says the fit was extended over a stretch', async () => {
  await page.evaluate(() => window.wheelrail.preparePrint());
  await page.emulateMedia({ media: 'print' });
  try {
    assert.equal(await page.isVisible('#print-supports'), true);
    const rows = await page.locator('#print-supports-table tbody tr').allTextContents();
    assert.equal(rows.length, 1);
    assert.match(rows[0], new RegExp(`^${re(signed(voidN))}\\d+\\.\\d{3}${re('voided (ballast stiffness and damping × 0.1)')}$`));
    assert.match(await page.textContent('#print-supports-note'), /fit was extended over a stretch of \d+ bays each side of the deviating sleepers/);
    // The force chart's SVG in the report carries the mark too.
    const src = await page.getAttribute('#force-chart + img.print-chart', 'src');
    assert.match(decodeURIComponent(src), new RegExp(re(`${signed(voidN)} voided`)));
    assert.match(decodeURIComponent(src), /deviating support/);
    await page.screenshot({ path: join(shots, 'supports-print.png'), fullPage: true });
  } finally {
    await page.emulateMedia({ media: 'screen' });
  }
});

test('the list: remove, add again at the same sleeper from the keyboard — no second fit — and a bad value named by the core', async () => {
  let before = await runs();
  await page.click(`#supports-list li[data-sleeper="${voidN}"] button:has-text("Remove")`);
  await waitForRun(before, 'removed');
  assert.ok(Math.abs((await summary()).max_force_kn - nominalKn) < 1e-9, 'back to the nominal run');
  assert.match(await page.textContent('#supports'), /All sleepers nominal/);

  // The keyboard's way in: the sleeper number, "Set its condition…", voided, Apply.
  const fitsBefore = await fits();
  before = await runs();
  await page.fill('#support-add-sleeper', String(voidN));
  await page.focus('#support-add');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => document.getElementById('support-dialog').open);
  await page.check('input[name=support-condition][value=voided]');
  await page.focus('#support-apply');
  await page.keyboard.press('Enter');
  await waitForRun(before, 'voided again');
  assert.equal(await fits(), fitsBefore, 'the same supports are not fitted again');
  assert.ok(Math.abs((await summary()).max_force_kn - voidedKn) < 1e-9);
  assert.equal(await page.evaluate(() => document.activeElement?.id), 'support-add', 'focus back where the editor was opened');

  // A custom value the core refuses: the message names the field; nothing changes, no NaN.
  await page.fill('#support-add-sleeper', String(voidN + 1));
  await page.click('#support-add');
  await page.check('input[name=support-condition][value=custom]');
  await page.fill('#sd-pad_stiffness', '-0.5');
  const runsNow = await runs();
  await page.click('#support-apply');
  // The values are checked by the core in the page's worker: the message follows.
  await page.waitForFunction(() => document.getElementById('err-support-dialog').textContent !== '', null, { timeout: 10_000 });
  assert.match(await page.textContent('#err-support-dialog'), /supports\[1\]\.pad_stiffness_factor/);
  assert.equal(await page.evaluate(() => document.getElementById('sd-pad_stiffness').classList.contains('invalid')), true);
  assert.equal(await page.evaluate(() => document.getElementById('support-dialog').open), true);
  await page.click('#support-cancel');
  assert.equal(await runs(), runsNow);
  assert.deepEqual((await page.evaluate(() => window.wheelrail.deviations)).map((s) => s.relative_sleeper), [voidN]);
  assert.doesNotMatch(await page.evaluate(() => document.body.innerText), /NaN/);
});

test('two pinned runs that differ only in their supports are named by them, not "same inputs"', async () => {
  // The voided run on screen, pinned; then the same case with every sleeper nominal.
  await page.click('#pin-run');
  let before = await runs();
  await page.click(`#supports-list li[data-sleeper="${voidN}"] button:has-text("Remove")`);
  await waitForRun(before, 'removed for the comparison');
  const [pin] = await page.evaluate(() => window.wheelrail.pins);
  assert.match(pin.label, new RegExp(`^pinned A: supports: sleeper ${re(signed(voidN))} voided \\(ballast stiffness and damping × 0\\.1\\)$`));
  assert.match(await page.textContent('#pins-table'), /supports: sleeper/);
  // The supports back (cached: no second fit), the pin dropped.
  const fitsBefore = await fits();
  before = await runs();
  await page.fill('#support-add-sleeper', String(voidN));
  await page.click('#support-add');
  await page.check('input[name=support-condition][value=voided]');
  await page.click('#support-apply');
  await waitForRun(before, 'voided again after the comparison');
  assert.equal(await fits(), fitsBefore);
  const [same] = await page.evaluate(() => window.wheelrail.pins);
  assert.equal(same.label, 'pinned A: same inputs');
  await page.click('#clear-pins');
  assert.deepEqual(await page.evaluate(() => window.wheelrail.pins), []);
});

test('the link and a reload keep the supports; screenshots at 390 px and at desktop width', async () => {
  const link = await page.evaluate(() => window.wheelrail.link());
  assert.match(link, /#z=/);
  // A reload: storage.
  let before = 0;
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60_000 });
  await waitForRun(before, 'reload', 120_000);
  assert.deepEqual(await page.evaluate(() => window.wheelrail.deviations), [{ relative_sleeper: voidN, preset: 'voided' }]);
  assert.ok(Math.abs((await summary()).max_force_kn - voidedKn) < 1e-9, 'the reloaded case refitted and ran as before');
  // The link, in a fresh tab without storage of its own.
  const other = await context.newPage();
  await other.goto(link, { waitUntil: 'load' });
  // (The same browser's fit cache, fit-cache.js, has this fit: the tab takes it from there.)
  await other.waitForFunction(() => document.body.dataset.ready === '1' &&
    Number(document.body.dataset.stretchFits ?? 0) + Number(document.body.dataset.stretchFitsCached ?? 0) > 0,
  null, { timeout: 120_000 });
  assert.equal(await other.evaluate(() => Number(document.body.dataset.stretchFitsCached ?? 0)), 1, 'the other tab used the cached fit');
  await other.waitForTimeout(500);
  assert.deepEqual(await other.evaluate(() => window.wheelrail.deviations), [{ relative_sleeper: voidN, preset: 'voided' }]);
  assert.ok(Math.abs((await other.evaluate(() => window.wheelrail.summary)).max_force_kn - voidedKn) < 1e-9);
  await other.close();

  // Add a custom support too, then look at the page as a user would.
  await page.fill('#support-add-sleeper', String(voidN - 1));
  await page.click('#support-add');
  await page.check('input[name=support-condition][value=custom]');
  await page.fill('#sd-pad_stiffness', '0.5');
  await page.selectOption('#sd-sleeper_mass-unit', 'absolute');
  await page.fill('#sd-sleeper_mass', '150');
  before = await runs();
  const f0 = await fits();
  await page.click('#support-apply');
  await page.waitForFunction((n) => Number(document.body.dataset.stretchFits ?? 0) > n, f0, { timeout: 120_000 });
  await waitForRun(before, 'two supports', 120_000);
  const dev = await page.evaluate(() => window.wheelrail.deviatingSleepers);
  assert.deepEqual(dev.map((d) => [d.relative_sleeper, d.description]),
    [[voidN - 1, 'pad stiffness × 0.5, sleeper mass 150 kg'], [voidN, 'voided (ballast stiffness and damping × 0.1)']]);
  await page.screenshot({ path: join(shots, 'supports-desktop.png'), fullPage: false });
  await page.locator('#supports').screenshot({ path: join(shots, 'supports-panel-desktop.png') });
  for (const [w, h] of [[390, 844], [1280, 900]]) {
    await page.setViewportSize({ width: w, height: h });
    await page.waitForTimeout(400);
    const wide = await page.evaluate(() => {
      const vw = document.documentElement.clientWidth;
      return [...document.querySelectorAll('#supports *, #charts-col *')]
        .filter((e) => e.getBoundingClientRect().right > vw + 1).map((e) => e.id || e.tagName);
    });
    assert.deepEqual(wide, [], `wider than the ${w} px screen`);
    await page.locator('#supports').screenshot({ path: join(shots, `supports-panel-${w}.png`) });
    await page.locator('#force-chart').screenshot({ path: join(shots, `supports-force-${w}.png`) });
    // The editor at this width.
    await page.click(`#supports-list li[data-sleeper="${voidN - 1}"] button:has-text("Edit")`);
    await page.waitForFunction(() => document.getElementById('support-dialog').open);
    const box = await page.locator('#support-dialog').boundingBox();
    assert.ok(box.x >= 0 && box.x + box.width <= w + 1, `the editor is wider than the screen: ${JSON.stringify(box)}`);
    await page.screenshot({ path: join(shots, `supports-dialog-${w}.png`) });
    await page.click('#support-cancel');
  }
  assert.deepEqual(problems, []);
});

test('stretch fits are kept across reloads: restored without the worker; an altered or old entry is refitted; "Clear cached fits" empties the cache', async () => {
  const hash = await page.evaluate(() => window.wheelrail.stretchFit.lastHash);
  assert.match(hash ?? '', /\S/);
  const before = await summary();
  assert.match(await page.textContent('#fit-cache-size'), /^\d+ track fits? kept in this browser \(\d+\.\d MB\)\.$/);
  // The stored entry is trusted whole only: another format, page version, hash or a changed digit is not.
  const checks = await page.evaluate(async (h) => {
    const cache = await import('./fit-cache.js');
    const entry = await cache.lookup(h);
    const digit = entry.json.replace(/\d(?=[^\d]*$)/, (d) => String((Number(d) + 1) % 10));
    return {
      fitMs: entry.fit_ms,
      stored: cache.valid(entry, h),
      format: cache.valid({ ...entry, format: cache.FORMAT + 1 }, h),
      version: cache.valid({ ...entry, version: '0.0.0-old' }, h),
      hash: cache.valid(entry, `${h}x`),
      digit: cache.valid({ ...entry, json: digit }, h),
      cut: cache.valid({ ...entry, json: entry.json.slice(0, -1) }, h),
    };
  }, hash);
  const workerMs = checks.fitMs;
  delete checks.fitMs;
  assert.ok(workerMs > 0);
  assert.deepEqual(checks, { stored: true, format: false, version: false, hash: false, digit: false, cut: false });

  // A reload: the fit comes from the cache, the worker fits nothing, the result is the same to the last bit.
  let t0 = Date.now();
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => document.body.dataset.ready === '1' && Number(document.body.dataset.stretchFitsCached ?? 0) > 0,
    null, { timeout: 60_000 });
  await waitForRun(0, 'the reload with a cached fit', 60_000);
  const reloadMs = Date.now() - t0;
  const hit = await page.evaluate(() => window.wheelrail.stretchFit);
  assert.equal(hit.fromCache, true);
  assert.equal(hit.fits, 0, 'no fit in the worker');
  assert.equal(await fits(), 0);
  assert.match(await page.textContent('#supports-fit-status'), /^Fit restored from this browser's cache in \d+ ms \(fitted earlier in \d+\.\d s\)/);
  assert.equal((await summary()).max_force_kn, before.max_force_kn);
  assert.equal(await page.evaluate(() => document.body.dataset.stale ?? ''), '');
  console.log(`[e2e] stretch fit after a reload: from the cache in ${hit.ms.toFixed(0)} ms (the worker's fit took ${(workerMs / 1000).toFixed(1)} s); ` +
    `reload to the result ${reloadMs} ms`);

  // An entry altered in storage (one digit of its coefficients): not trusted, fitted again in the worker, stored again.
  await page.evaluate((h) => new Promise((resolve, reject) => {
    const r = indexedDB.open('wheelrail-fit-cache');
    r.onsuccess = () => {
      const tx = r.result.transaction('stretch', 'readwrite');
      const st = tx.objectStore('stretch');
      const g = st.get(h);
      g.onsuccess = () => {
        const e = g.result;
        st.put({ ...e, json: e.json.replace(/\d(?=[^\d]*$)/, (d) => String((Number(d) + 1) % 10)) });
      };
      tx.oncomplete = () => { r.result.close(); resolve(); };
      tx.onerror = () => reject(tx.error);
    };
    r.onerror = () => reject(r.error);
  }), hash);
  t0 = Date.now();
  await page.reload({ waitUntil: 'load' });
  try {
    await page.waitForFunction(() => document.body.dataset.ready === '1' && Number(document.body.dataset.stretchFits ?? 0) > 0,
      null, { timeout: 180_000 });
  } catch (err) {
    await fail('the altered entry was not refitted', err);
  }
  await waitForRun(0, 'after the refit', 60_000);
  assert.equal(await page.evaluate(() => Number(document.body.dataset.stretchFitsCached ?? 0)), 0, 'the altered entry was not used');
  assert.match(await page.textContent('#supports-fit-status'), /^Fitted in \d+\.\d s/);
  assert.equal((await summary()).max_force_kn, before.max_force_kn);
  await page.waitForFunction((h) => import('./fit-cache.js').then(async (c) => c.valid(await c.lookup(h), h)), hash, { timeout: 10_000 });

  // Bounded: beyond MAX_ENTRIES the least recently used go (here the real fit and the first test entries).
  const ev = await page.evaluate(async () => {
    const c = await import('./fit-cache.js');
    const extra = 3;
    for (let i = 0; i < c.MAX_ENTRIES + extra; i++) {
      await c.store(`bound-${i}`, { coefficient_set_json: `{"entry":${i}}`, bays_each_side: 1, end_change: 0 }, 1);
    }
    const kept = [];
    for (let i = 0; i < c.MAX_ENTRIES + extra; i++) if (await c.lookup(`bound-${i}`)) kept.push(i);
    return { max: c.MAX_ENTRIES, extra, count: (await c.size()).count, kept };
  });
  assert.equal(ev.count, ev.max);
  assert.deepEqual(ev.kept, Array.from({ length: ev.max }, (_, i) => i + ev.extra));
  // Clear: the cache is empty, the line says so, and the next lookup misses.
  await page.click('#fit-cache-clear');
  await page.waitForFunction(() => Number(document.body.dataset.fitCacheCleared ?? 0) > 0);
  await page.waitForFunction(() => document.getElementById('fit-cache-size').textContent === 'No track fits kept in this browser.');
  assert.equal(await page.isDisabled('#fit-cache-clear'), true);
  assert.equal(await page.evaluate((h) => import('./fit-cache.js').then((c) => c.lookup(h)), hash), null);
  assert.deepEqual(await page.evaluate(() => import('./fit-cache.js').then((c) => c.size())), { count: 0, bytes: 0 });
  await page.locator('#supports').screenshot({ path: join(shots, 'supports-panel-cache-cleared.png') });
  assert.deepEqual(problems, []);
});
