// End-to-end test of the calculator page, part 2 of 3 (see page.test.mjs):
// a custom track fitted in the worker, the chart exports, the keyboard, the
// rolling-circle filter, the custom element, and the narrow-screen layouts.
// Its own browser (page-session.mjs), from the page's defaults.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  ARGS, chromium, url, executablePath, shots, DEVICE_SCALE, context, page, problems, openPage,
  loadPage, foreignRequests, canvasStats, assertChartDrawn, runs, summaryText, waitForRun,
  maxForceKn, assertNoNaN, setOpen, startHeartbeat, stopHeartbeat,
} from './page-session.mjs';

openPage();

test('the page loads at its defaults', async () => {
  await loadPage();
  assert.deepEqual(problems, []);
});

test('a custom track is fitted in a worker without freezing the page, and changes the result', async () => {
  await page.selectOption('#track', 'correa2012-table1.json');
  await page.selectOption('#track_path', 'common-pole');
  let n = await runs();
  await page.fill('#speed_kmh', '80');
  await page.click('#reset');
  await waitForRun(n, 'reset before the custom track');
  const shipped = { f: await maxForceKn(), force: await canvasStats('force-chart') };
  const fits = () => page.evaluate(() => Number(document.body.dataset.customFits ?? 0));
  const fits0 = await fits();
  await startHeartbeat(page);
  n = await runs();
  await page.selectOption('#track', 'custom');
  // Prefilled from the shipped track (the page's worker reads its
  // definition): its parameters in interface units.
  await page.waitForFunction(() => document.getElementById('pad_stiffness_kn_per_mm').value !== '', null, { timeout: 5_000 });
  assert.equal(await page.inputValue('#pad_stiffness_kn_per_mm'), '348.6');
  assert.equal(await page.inputValue('#sleeper_spacing_mm'), '600');
  await page.waitForFunction(() => document.body.dataset.fitting === '1', null, { timeout: 5_000 }).catch(() => {});
  await page.waitForFunction((k) => Number(document.body.dataset.customFits ?? 0) > k, fits0, { timeout: 60_000 });
  const hb1 = await stopHeartbeat(page);
  await waitForRun(n, 'custom track fitted');
  const same = await page.evaluate(() => window.wheelrail.fit);
  assert.match(await page.textContent('#custom-fit-status'),
    /^Fitted in \d+\.\d s: order \d+ \((converged|iteration limit)\), worst \|α\| error \d\.\d\d dB from 100 Hz up/);
  assert.ok(same.summary.worst_mag_max_db_above_100_hz < 0.8, JSON.stringify(same.summary));
  // The shipped track's own parameters: the same force within the fits' difference.
  assert.ok(Math.abs(await maxForceKn() - shipped.f) < 1, `${await maxForceKn()} vs ${shipped.f} kN`);
  assert.match(await page.textContent('#status'), /\(custom, common-pole form/);

  // A softer pad (120 kN/mm): a new fit, a different result.
  await startHeartbeat(page);
  n = await runs();
  await page.fill('#pad_stiffness_kn_per_mm', '120');
  await page.waitForFunction((k) => Number(document.body.dataset.customFits ?? 0) > k, fits0 + 1, { timeout: 60_000 });
  const hb2 = await stopHeartbeat(page);
  await waitForRun(n, 'softer pad fitted');
  const soft = await page.evaluate(() => window.wheelrail.fit);
  assert.notEqual(await maxForceKn(), shipped.f);
  assert.notEqual((await canvasStats('force-chart')).sum, shipped.force.sum);
  assertChartDrawn(await canvasStats('force-chart'));
  console.log(`[e2e] custom-track fit in a worker (wasm): ${same.ms.toFixed(0)} ms (shipped parameters, order ${same.summary.order}, ` +
    `${same.summary.worst_mag_max_db_above_100_hz.toFixed(2)} dB), ${soft.ms.toFixed(0)} ms (120 kN/mm pad, order ${soft.summary.order}, ` +
    `${soft.summary.worst_mag_max_db_above_100_hz.toFixed(2)} dB); main thread meanwhile: ${hb1.ticks} and ${hb2.ticks} animation frames, ` +
    `longest gap ${hb1.maxGapMs.toFixed(0)} and ${hb2.maxGapMs.toFixed(0)} ms; peak ${shipped.f} → ${await maxForceKn()} kN`);
  // The page kept drawing frames while the worker fitted (a fit on the main
  // thread would stall it for the whole fit, ~1 s).
  assert.ok(hb2.ticks >= 5, `only ${hb2.ticks} frames during the fit`);
  assert.ok(hb2.maxGapMs < Math.max(500, 0.5 * soft.ms), `main thread blocked ${hb2.maxGapMs} ms during a ${soft.ms} ms fit`);
  await page.screenshot({ path: join(shots, 'page-custom-track.png'), fullPage: true });

  // An edit during a fit cancels it: of two fits started, only the second reports.
  const k = await fits();
  await page.fill('#pad_stiffness_kn_per_mm', '150');
  await page.waitForFunction(() => document.body.dataset.fitting === '1', null, { timeout: 5_000 });
  // The second edit while the first fit runs (checked in the page, in the
  // same task as the edit, so the first cannot finish in between).
  const wasRunning = await page.evaluate(() => {
    const running = window.wheelrail.fit.running;
    const el = document.getElementById('pad_stiffness_kn_per_mm');
    el.value = '130';
    el.dispatchEvent(new Event('input', { bubbles: true }));
    return running;
  });
  assert.ok(wasRunning, 'the first fit was still running at the second edit');
  await page.waitForFunction((j) => Number(document.body.dataset.customFits ?? 0) > j, k, { timeout: 60_000 });
  await page.waitForTimeout(1500);
  assert.equal(await fits(), k + 1, 'the cancelled fit reported too');
  assert.match(await page.textContent('#custom-fit-status'), /^Fitted in /);

  // A bad parameter: the message next to that field, the last result kept.
  const text = await summaryText();
  await page.fill('#sleeper_mass_kg', '-5');
  await page.waitForFunction(() => document.getElementById('err-sleeper_mass_kg').textContent !== '', null, { timeout: 20_000 });
  assert.equal(await page.textContent('#err-sleeper_mass_kg'), 'sleeper mass under one rail -5 kg: must be > 0');
  assert.match(await page.textContent('#custom-fit-status'), /^Not fitted/);
  assert.equal(await summaryText(), text);
  await page.fill('#sleeper_mass_kg', '');
  await page.waitForFunction(() => /enter a number/.test(document.getElementById('err-sleeper_mass_kg').textContent), null, { timeout: 5_000 });
  assert.equal(await page.textContent('#err-sleeper_mass_kg'), 'sleeper mass under one rail (kg): enter a number');

  // The fit view and its table follow the custom track.
  await page.fill('#sleeper_mass_kg', '162');
  await page.waitForFunction(() => document.getElementById('err-sleeper_mass_kg').textContent === '');
  await page.waitForFunction(() => /^Fitted/.test(document.getElementById('custom-fit-status').textContent), null, { timeout: 60_000 });
  await setOpen('fit-details', true);
  await page.waitForFunction(() => /^custom: /.test(document.getElementById('fit-status').textContent), null, { timeout: 20_000 });
  assert.ok(await page.locator('#fit-table tbody tr').count() >= 15);
  await page.locator('#fit-chart').screenshot({ path: join(shots, 'fit-chart-custom.png') });
  await setOpen('fit-details', false);

  n = await runs();
  await page.selectOption('#track', 'correa2012-table1.json');
  await waitForRun(n, 'back to the shipped track');
  assert.equal(await maxForceKn(), shipped.f);
  await assertNoNaN();
  assert.deepEqual(problems, []);
});

test('each chart downloads as PNG and as SVG', async () => {
  await page.click('#sweep-speed');
  await page.waitForFunction(() => !document.getElementById('sweep-figure').hidden);
  assert.equal(await page.locator('#sweep-table tbody tr').count(), 20);
  await setOpen('fit-details', true);
  await page.waitForFunction(() => document.getElementById('fit-table').tBodies[0].rows.length > 0);
  const sizes = [];
  for (const name of ['force', 'displacement', 'profile', 'sweep', 'fit']) {
    for (const format of ['png', 'svg']) {
      const [d] = await Promise.all([page.waitForEvent('download'), page.click(`button[data-export=${name}][data-format=${format}]`)]);
      assert.equal(d.suggestedFilename(), `wheelrail-${name}.${format}`);
      const bytes = readFileSync(await d.path());
      if (format === 'png') {
        assert.deepEqual([...bytes.subarray(0, 8)], [137, 80, 78, 71, 13, 10, 26, 10], `${name}: not a PNG`);
        // Width and height in the IHDR chunk: the canvas at devicePixelRatio.
        assert.ok(bytes.readUInt32BE(16) >= 1200, `${name}.png is ${bytes.readUInt32BE(16)} px wide`);
      } else {
        const text = bytes.toString('utf8');
        assert.match(text, /^<svg[^>]+width="\d+"/);
        assert.ok(text.includes('<polyline') && text.includes('<text'), `${name}.svg has no curve or text`);
      }
      assert.ok(bytes.length > 2000, `${name}.${format}: ${bytes.length} bytes`);
      sizes.push(`${name}.${format} ${(bytes.length / 1024).toFixed(0)} KiB`);
    }
  }
  console.log(`[e2e] exports: ${sizes.join(', ')}`);
  await setOpen('fit-details', false);
  assert.equal(await page.textContent('#err-general'), '');
  assert.deepEqual(problems, []);
});

test('the keyboard moves a profile point; the summary changes and undo restores it', async () => {
  const before = { text: await summaryText(), profile: await page.evaluate(() => window.wheelrail.profile), f: await maxForceKn() };
  await page.focus('#profile-chart');
  // Focus selects the deepest point and announces it.
  const i = before.profile.r_mm.indexOf(Math.max(...before.profile.r_mm));
  assert.equal(await page.evaluate(() => window.wheelrail.selected), i);
  assert.match(await page.textContent('#profile-announce'), new RegExp(`^Point ${i + 1} of ${before.profile.x_mm.length}: x = `));
  const n = await runs();
  for (let k = 0; k < 3; k++) await page.keyboard.press('Shift+ArrowDown');
  await page.keyboard.press('ArrowDown');
  await waitForRun(n, 'keyboard move');
  const after = await page.evaluate(() => window.wheelrail.profile);
  assert.ok(Math.abs(after.r_mm[i] - before.profile.r_mm[i] - 0.31) < 1e-9, `moved by ${after.r_mm[i] - before.profile.r_mm[i]} mm`);
  assert.match(await page.textContent('#profile-announce'), /r = \d\.\d{3} mm \(dip\)$/);
  assert.notEqual(await summaryText(), before.text);
  assert.ok(await maxForceKn() > before.f);
  // ← → pick the neighbours: the selection moves, the profile does not.
  await page.keyboard.press('ArrowRight');
  assert.equal(await page.evaluate(() => window.wheelrail.selected), i + 1);
  await page.locator('#profile-chart').screenshot({ path: join(shots, 'profile-chart-keyboard.png') });
  // Four key presses on one point: one undo step.
  const m = await runs();
  await page.keyboard.press('Control+z');
  await waitForRun(m, 'undo of the keyboard move');
  assert.deepEqual(await page.evaluate(() => window.wheelrail.profile), before.profile);
  assert.equal(await summaryText(), before.text);
  assert.deepEqual(problems, []);
});

test('the rolling-circle contact filter changes what the wheel sees and the force', async () => {
  const before = { text: await summaryText(), f: await maxForceKn(), profile: await canvasStats('profile-chart') };
  let n = await runs();
  await page.selectOption('#contact_filter', 'rolling_circle');
  await waitForRun(n, 'rolling circle');
  assert.notEqual(await summaryText(), before.text);
  assert.notEqual((await canvasStats('profile-chart')).sum, before.profile.sum);
  const f = await maxForceKn();
  await page.locator('#profile-chart').screenshot({ path: join(shots, 'profile-chart-rolling-circle.png') });
  n = await runs();
  await page.fill('#wheel_radius_mm', '-1');
  await page.waitForFunction(() => document.getElementById('err-wheel_radius_mm').textContent !== '');
  assert.equal(await page.textContent('#err-wheel_radius_mm'), 'rolling-circle wheel radius R -1 mm: must be > 0');
  await page.fill('#wheel_radius_mm', '460');
  await waitForRun(n, 'radius back');
  assert.equal(await maxForceKn(), f);
  n = await runs();
  await page.selectOption('#contact_filter', 'moving_average');
  await waitForRun(n, 'moving average again');
  assert.equal(await maxForceKn(), before.f);
  console.log(`[e2e] weld peak at 80 km/h: moving average 25 mm ${before.f} kN, rolling circle R = 460 mm ${f} kN`);
  assert.deepEqual(problems, []);
});

test('the custom element renders the calculator on an embedding page', async () => {
  const embed = await context.newPage();
  embed.on('pageerror', (e) => problems.push(`uncaught exception (embed page): ${e.message}`));
  embed.on('console', (m) => { if (m.type() === 'error') problems.push(`console error (embed page): ${m.text()}`); });
  await embed.goto(new URL('embed-example.html', url).href, { waitUntil: 'load' });
  const frames = {};
  for (const id of ['shipped', 'inline']) {
    const handle = await embed.waitForSelector(`#${id} >> iframe`);
    const frame = await handle.contentFrame();
    await frame.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 30_000 });
    frames[id] = frame;
  }
  // Attributes are the inputs; no page chrome; nothing written to localStorage.
  assert.equal(await frames.shipped.inputValue('#speed_kmh'), '120');
  assert.equal(await frames.inline.inputValue('#speed_kmh'), '100');
  assert.equal(await frames.inline.inputValue('#wheel_load_kn'), '90');
  assert.equal(await frames.inline.inputValue('#track'), 'pieringer2008.json');
  assert.deepEqual((await frames.inline.evaluate(() => window.wheelrail.profile)).r_mm, [0, 0, 0.02, 0.08, 0.12, 0.08, 0.02, 0, 0]);
  // The inline profile spans the 1 m straightedge, so the embedded panel
  // assesses it (a shorter one is refused with a message).
  await frames.inline.waitForFunction(() => /^(PASS|FAIL)$/.test(document.getElementById('assess-verdict').textContent.trim()), null, { timeout: 20_000 });
  assert.equal((await frames.shipped.evaluate(() => window.wheelrail.profile)).x_mm.length, 1001);
  assert.ok(await frames.shipped.locator('header').isHidden());
  for (const f of Object.values(frames)) {
    const t = await f.textContent('#sum-max-force');
    assert.match(t, /^\d+\.\d kN at x = /);
  }
  // The element follows the content height (no inner scroll bar).
  const h = await embed.evaluate(() => document.querySelector('#inline').shadowRoot.querySelector('iframe').getBoundingClientRect().height);
  assert.ok(h > 1000, `iframe height ${h}`);
  // A changed attribute updates the embedded calculator.
  const before = await frames.inline.textContent('#sum-max-force');
  const r = await frames.inline.evaluate(() => Number(document.body.dataset.runs));
  await embed.evaluate(() => document.querySelector('#inline').setAttribute('speed-kmh', '40'));
  await frames.inline.waitForFunction((k) => Number(document.body.dataset.runs) > k && document.getElementById('speed_kmh').value === '40', r, { timeout: 20_000 });
  await frames.inline.waitForTimeout(200);
  assert.notEqual(await frames.inline.textContent('#sum-max-force'), before);
  await embed.screenshot({ path: join(shots, 'embed-example.png'), fullPage: true });
  await embed.close();
  assert.deepEqual(problems, []);
});

// ---------------------------------------------------------------- narrow screens: the answer first
/** A fresh browser at `width`×`height` (no storage), the page loaded and run. */
async function openAt(width, height, path = '') {
  const browser = await chromium.launch({ executablePath, args: ARGS, headless: true });
  const ctx = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: DEVICE_SCALE });
  const p = await ctx.newPage();
  const seen = [];
  p.on('console', (m) => { if (m.type() === 'error') seen.push(`console error: ${m.text()}`); });
  p.on('pageerror', (e) => seen.push(`uncaught exception: ${e.message}`));
  await p.goto(`${url}${path}`, { waitUntil: 'load' });
  await p.waitForFunction(() => document.body.dataset.ready === '1' && Number(document.body.dataset.runs ?? 0) > 0,
    null, { timeout: 60_000 });
  await p.waitForFunction(() => /^(PASS|FAIL)$/.test(document.getElementById('assess-verdict').textContent));
  await p.waitForTimeout(300);
  return { browser, p, seen };
}

/** Bounding boxes (viewport px) of elements by id, and the viewport. */
const boxes = (p, ids) => p.evaluate((list) => ({
  vh: innerHeight,
  vw: innerWidth,
  ...Object.fromEntries(list.map((id) => [id, document.getElementById(id).getBoundingClientRect().toJSON()])),
}), ids);

/** The max-force tile's figure ("123.4 kN", without its sub-line). */
const tileForce = (p) => p.evaluate(() => document.getElementById('sum-max-force').firstChild.textContent.trim());

test('at 390×844 the largest force, the verdict and the force chart come first; a compact summary stays while editing', async () => {
  const { browser, p, seen } = await openAt(390, 844);
  try {
    await p.evaluate(() => scrollTo(0, 0));
    const b = await boxes(p, ['sum-max-force', 'sum-verdict', 'force-chart', 'inputs', 'summary', 'profile-chart']);
    // Within the first screen, without scrolling: the force tile, the verdict tile and the whole force chart.
    for (const id of ['sum-max-force', 'sum-verdict', 'force-chart']) {
      assert.ok(b[id].top >= 0 && b[id].bottom <= b.vh && b[id].height > 0, `${id} at ${b[id].top}–${b[id].bottom} px, viewport ${b.vh} px`);
    }
    assert.ok(b['force-chart'].height > 150, `force chart ${b['force-chart'].height} px high`);
    assert.ok(b.inputs.top >= b['force-chart'].bottom, 'the inputs follow the force chart');
    assert.ok(b['profile-chart'].top > b.inputs.top, 'the editor follows the inputs');
    assert.match(await tileForce(p), /^\d+\.\d kN$/);
    assert.equal(await p.textContent('#sum-verdict'), await p.textContent('#assess-verdict'));
    // The document keeps its order (keyboard, screen reader, print): the inputs before the results.
    assert.ok(await p.evaluate(() => Boolean(document.getElementById('inputs').compareDocumentPosition(
      document.getElementById('summary')) & Node.DOCUMENT_POSITION_FOLLOWING)));
    // No compact bar while the tiles are in view.
    assert.equal(await p.isVisible('#sticky-summary'), false);
    await p.screenshot({ path: join(shots, 'phone-390-first-screen.png') });
    await p.screenshot({ path: join(shots, 'phone-390.png'), fullPage: true });
    await p.keyboard.press('Tab');
    assert.equal(await p.evaluate(() => document.activeElement.closest('form')?.id ?? document.activeElement.id), 'inputs',
      'the first Tab goes to the inputs, as on the desktop');
    await p.evaluate(() => scrollTo(0, 0));

    // Editing further down: the compact summary at the top of the screen, the same figure as the tile.
    await p.locator('#profile-chart').scrollIntoViewIfNeeded();
    await p.waitForFunction(() => !document.getElementById('sticky-summary').hidden);
    const bar = await boxes(p, ['sticky-summary', 'profile-chart']);
    assert.ok(bar['sticky-summary'].top === 0 && bar['sticky-summary'].height > 10 && bar['sticky-summary'].height < 70,
      JSON.stringify(bar['sticky-summary']));
    assert.equal(await p.isVisible('#sticky-summary'), true);
    assert.equal(await p.textContent('#bar-force'), await tileForce(p));
    assert.equal(await p.textContent('#bar-verdict'), await p.textContent('#assess-verdict'));
    assert.equal(await p.isVisible('#bar-stale'), false);
    await p.screenshot({ path: join(shots, 'phone-390-editing.png') });
    // A change further down: the bar follows the new result.
    const before = await tileForce(p);
    const n = await p.evaluate(() => Number(document.body.dataset.runs));
    await p.fill('#speed_kmh', '140');
    await p.waitForFunction((k) => Number(document.body.dataset.runs) > k, n);
    await p.waitForTimeout(200);
    assert.notEqual(await tileForce(p), before);
    assert.equal(await p.textContent('#bar-force'), await tileForce(p));
    // An input that cannot be computed: the bar says the figure is out of date.
    await p.fill('#unsprung_mass_kg', '-5');
    await p.waitForFunction(() => /results/.test(document.body.dataset.stale ?? ''));
    await p.locator('#unsprung_mass_kg').scrollIntoViewIfNeeded();
    await p.waitForFunction(() => !document.getElementById('sticky-summary').hidden);
    assert.equal(await p.isVisible('#bar-stale'), true);
    assert.equal(await p.textContent('#bar-stale'), 'out of date');
    // The focused field is not under the bar.
    const f = await boxes(p, ['unsprung_mass_kg', 'sticky-summary']);
    assert.ok(f.unsprung_mass_kg.top >= f['sticky-summary'].bottom - 1, `field at ${f.unsprung_mass_kg.top} px, bar to ${f['sticky-summary'].bottom} px`);
    await p.screenshot({ path: join(shots, 'phone-390-stale.png') });
    await p.fill('#unsprung_mass_kg', '600');
    await p.waitForFunction(() => !/results/.test(document.body.dataset.stale ?? ''));
    assert.equal(await p.isVisible('#bar-stale'), false);
    // Back at the top: the bar goes.
    await p.evaluate(() => scrollTo(0, 0));
    await p.waitForFunction(() => document.getElementById('sticky-summary').hidden);
    const o = await p.evaluate(() => ({ scroll: document.documentElement.scrollWidth, inner: innerWidth }));
    assert.ok(o.scroll <= o.inner, `page is ${o.scroll} px wide in ${o.inner} px`);
    // The printed report keeps the document's order (inputs, then the figures and the charts) and has no bar.
    await p.emulateMedia({ media: 'print' });
    const printed = await boxes(p, ['inputs', 'charts-col']);
    assert.ok(printed.inputs.top < printed['charts-col'].top, 'printed: the inputs first');
    assert.equal(await p.isVisible('#sticky-summary'), false);
    assert.equal(await p.isVisible('#sum-verdict'), false);
    await p.emulateMedia({ media: 'screen' });
    assert.deepEqual(seen, []);
  } finally {
    await browser.close();
  }
});

test('at 320×700 the largest force is on the first screen; at 1400×1000 the desktop layout is unchanged', async () => {
  {
    const { browser, p, seen } = await openAt(320, 700);
    try {
      const b = await boxes(p, ['sum-max-force', 'sum-verdict', 'force-chart', 'inputs']);
      for (const id of ['sum-max-force', 'sum-verdict']) assert.ok(b[id].bottom <= b.vh, `${id} at ${b[id].bottom} px`);
      assert.ok(b['force-chart'].top < b.vh, 'the force chart starts on the first screen');
      assert.ok(b.inputs.top >= b['force-chart'].bottom);
      const o = await p.evaluate(() => ({ scroll: document.documentElement.scrollWidth, inner: innerWidth }));
      assert.ok(o.scroll <= o.inner, `page is ${o.scroll} px wide in ${o.inner} px`);
      await p.screenshot({ path: join(shots, 'phone-320-first-screen.png') });
      await p.screenshot({ path: join(shots, 'phone-320.png'), fullPage: true });
      assert.deepEqual(seen, []);
    } finally {
      await browser.close();
    }
  }
  const { browser, p, seen } = await openAt(1400, 1000);
  try {
    const b = await boxes(p, ['inputs', 'summary', 'force-chart', 'profile-chart', 'assessment']);
    // The inputs on the left, the results beside them: tiles, then the force chart, the editor under it, the verdict beside.
    assert.ok(b.inputs.right <= b.summary.left, 'the inputs beside the results');
    assert.ok(Math.abs(b.inputs.top - b.summary.top) < 80, `inputs at ${b.inputs.top} px, tiles at ${b.summary.top} px`);
    assert.ok(b.summary.bottom <= b['force-chart'].top && b['force-chart'].bottom <= b['profile-chart'].top);
    assert.ok(b.assessment.left >= b['force-chart'].right - 1);
    assert.equal(await p.isVisible('#sum-verdict'), false, 'no verdict tile on the desktop (the panel has it)');
    await p.locator('#profile-chart').scrollIntoViewIfNeeded();
    await p.waitForTimeout(200);
    assert.equal(await p.isVisible('#sticky-summary'), false, 'no compact bar on the desktop');
    await p.evaluate(() => scrollTo(0, 0));
    await p.screenshot({ path: join(shots, 'desktop-1400-first-screen.png') });
    assert.deepEqual(seen, []);
  } finally {
    await browser.close();
  }
});

test('the compact embedded force view at 390 px is unchanged by the phone layout', async () => {
  const { browser, p, seen } = await openAt(390, 844, '?embed=1&view=force');
  try {
    assert.equal(await p.isVisible('#inputs'), false);
    assert.equal(await p.isVisible('#summary'), false);
    assert.equal(await p.isVisible('#force-chart'), true);
    await p.evaluate(() => scrollTo(0, document.body.scrollHeight));
    await p.waitForTimeout(200);
    assert.equal(await p.isVisible('#sticky-summary'), false);
    await p.screenshot({ path: join(shots, 'phone-390-embed-force.png'), fullPage: true });
    assert.deepEqual(seen, []);
  } finally {
    await browser.close();
  }
});

test('no console errors, uncaught exceptions or failed requests; every request to the page\'s own origin', () => {
  assert.deepEqual(problems, []);
  assert.deepEqual(foreignRequests(), []);
});
