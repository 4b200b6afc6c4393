// End-to-end test of the calculator page, part 3 of 3 (see page.test.mjs):
// the assessment panel and its report, stale results, the P2 force and the
// page's finite-element verification in a worker.
// Its own browser (page-session.mjs), from the page's defaults.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import {
  shots, page, problems, openPage, loadPage, foreignRequests, runs, summaryText, waitForRun,
  setOpen, dragPoint,
} from './page-session.mjs';

openPage();

test('the page loads at its defaults', async () => {
  await loadPage();
  assert.deepEqual(problems, []);
});

test('assessment panel: a dragged point takes the weld from pass to fail; bands are editable; one-page report', async () => {
  // A gentle 0.10 mm, 400 mm cosine dip, 5 mm samples over 1 m: within the band and the gradient limit at 80 km/h.
  const lines = ['x_mm,r_mm'];
  for (let x = 0; x <= 1000; x += 5) {
    const u = x - 300;
    lines.push(`${x},${(u >= 0 && u <= 400 ? 0.05 * (1 - Math.cos(2 * Math.PI * u / 400)) : 0).toFixed(6)}`);
  }
  await page.fill('#csv-text', lines.join('\n'));
  await page.check('input[name=csv-sign][value=dip_positive]');
  const b0 = await page.evaluate(() => Number(document.body.dataset.bays ?? 0));
  let n = await runs();
  await page.click('#csv-load');
  await waitForRun(n, 'gentle dip');
  await page.waitForFunction((k) => Number(document.body.dataset.bays ?? 0) > k, b0, { timeout: 20_000 });
  assert.equal(await page.evaluate(() => document.body.dataset.verdict), 'pass');
  assert.equal(await page.textContent('#assess-verdict'), 'PASS');
  assert.equal(await page.textContent('#as-dip'), '−0.100 mm');
  assert.equal(await page.textContent('#as-dip-ok'), 'pass');
  // Max slope of the cosine: 0.05·2π/400 = 0.785 mrad, less after the 5-sample average.
  const grad = Number((await page.textContent('#as-grad')).match(/^(\d+\.\d\d) mrad/)[1]);
  assert.ok(grad > 0.6 && grad <= 0.79, `gradient ${grad} mrad`);
  assert.match(await page.textContent('#as-grad-limit'), /^1\.93 mrad at 80 km\/h$/);
  assert.match(await page.textContent('#as-band'), /^−0\.20 \/ \+0\.30 mm \(0–160 km\/h\)$/);
  assert.match(await page.textContent('#as-sources'), /not values from an EN standard/);
  assert.match(await page.textContent('#as-force'), /^\d+\.\d kN at x = \d\.\d\d m$/);
  assert.match(await page.textContent('#as-bay'), /^\d+\.\d kN \(\+\d+\.\d %\) at 0\.\d\d of the bay; swept: the weld's deepest point at 9 places in the bay$/);
  const bay = await page.evaluate(() => window.wheelrail.bay);
  assert.equal(bay.fractions.length, 9);
  assert.ok(bay.worst_max_force_kn >= Math.max(...bay.max_force_kn) - 1e-9 && bay.worst_max_force_kn > 100);
  console.log(`[e2e] worst case over the bay (9 positions at 80 km/h, the core's bay_sweep in the page's worker): ${bay.worst_max_force_kn.toFixed(1)} kN ` +
    `at ${bay.worst_fraction.toFixed(2)} of the bay, ${bay.ms.toFixed(0)} ms`);
  await page.locator('.force-row').screenshot({ path: join(shots, 'assessment-pass.png') });

  // Drag the deepest point 0.2 mm deeper: rail low −0.3 mm, below the −0.2 mm band.
  const p = await page.evaluate(() => window.wheelrail.profile);
  const i = p.r_mm.indexOf(Math.max(...p.r_mm));
  n = await runs();
  await dragPoint(i, 0.2);
  await waitForRun(n, 'drag below the band');
  assert.equal(await page.evaluate(() => document.body.dataset.verdict), 'fail');
  assert.equal(await page.textContent('#assess-verdict'), 'FAIL');
  assert.equal(await page.textContent('#as-dip-ok'), 'fail');
  const dip = Number((await page.textContent('#as-dip')).replace('−', '-').match(/^(-\d\.\d{3}) mm$/)[1]);
  assert.ok(dip < -0.2, `rail low ${dip} mm`);
  await page.locator('.force-row').screenshot({ path: join(shots, 'assessment-fail.png') });
  await page.locator('#profile-chart').screenshot({ path: join(shots, 'profile-chart-assessed.png') });

  // The band is editable: allow −0.4 mm and the straightedge passes again.
  await setOpen('criteria-details', true);
  n = await runs();
  await page.fill('input[data-path="bands.bands.0.dip_low_min_mm"]', '-0.4');
  await waitForRun(n, 'band edited');
  assert.equal(await page.textContent('#as-dip-ok'), 'pass');
  assert.match(await page.textContent('#as-band'), /^−0\.40 \/ \+0\.30 mm/);
  // A bad band: the core's message names the field; then back to the shipped values.
  await page.fill('input[data-path="bands.bands.1.from_kmh"]', '150');
  await page.waitForFunction(() => document.getElementById('err-criteria').textContent !== '');
  assert.match(await page.textContent('#err-criteria'), /bands\[1\]\.from_kmh = 150 km\/h: speed ranges must join without gap or overlap/);
  n = await runs();
  await page.click('#criteria-reset');
  await waitForRun(n, 'criteria reset');
  assert.equal(await page.textContent('#err-criteria'), '');
  assert.equal(await page.textContent('#as-dip-ok'), 'fail');
  await setOpen('criteria-details', false);

  // The printable report: one A4 page with the charts, inputs, figures and the model version.
  await page.emulateMedia({ media: 'print' });
  await page.setViewportSize({ width: 794, height: 1123 });
  await page.evaluate(() => window.dispatchEvent(new Event('beforeprint')));
  await page.waitForTimeout(300);
  assert.match(await page.textContent('#print-meta'), /^wheelrail v\d+\.\d+\.\d+ \(model of Correa et al/);
  await page.screenshot({ path: join(shots, 'report-print.png'), fullPage: true });
  const pdf = await page.pdf({ path: join(shots, 'report.pdf'), format: 'A4', printBackground: true });
  const pages = (pdf.toString('latin1').match(/\/Type\s*\/Page[^s]/g) ?? []).length;
  console.log(`[e2e] printed report: ${pages} page(s), ${(pdf.length / 1024).toFixed(0)} KiB`);
  await page.emulateMedia({ media: 'screen' });
  await page.setViewportSize({ width: 1280, height: 900 });
  assert.equal(pages, 1, 'the report fits one page');
  n = await runs();
  await page.click('#reset');
  await waitForRun(n, 'reset after the assessment');
  assert.deepEqual(problems, []);
});

test('results that no longer match the inputs are marked stale, and a stale report is not printed', async () => {
  // A sweep, then a valid change its chart does not include: the sweep is out of date.
  const s0 = await page.evaluate(() => Number(document.body.dataset.sweeps ?? 0));
  await page.click('#sweep-speed');
  await page.waitForFunction((k) => Number(document.body.dataset.sweeps ?? 0) > k, s0);
  assert.equal(await page.evaluate(() => document.body.dataset.stale), '');
  let n = await runs();
  await page.fill('#speed_kmh', '200');
  await waitForRun(n, 'speed 200 km/h');
  assert.equal(await page.evaluate(() => document.body.dataset.stale), '', 'a speed sweep does not depend on the speed');
  n = await runs();
  await page.fill('#wheel_load_kn', '110');
  await waitForRun(n, 'wheel load 110 kN');
  assert.equal(await page.evaluate(() => document.body.dataset.stale), 'sweep');
  assert.ok(await page.locator('#sweep-figure.stale').count() === 1);
  assert.match(await page.textContent('#sweep-stale'), /^Out of date: the inputs changed since this sweep was computed/);
  // The reported case: 200 km/h, an invalid unsprung mass, then 40 km/h.
  const verdict200 = await page.textContent('#assess-verdict');
  const tiles200 = await summaryText();
  await page.fill('#unsprung_mass_kg', '-5');
  await page.waitForFunction(() => /results/.test(document.body.dataset.stale));
  await page.fill('#speed_kmh', '40');
  await page.waitForTimeout(300);
  assert.equal(await page.inputValue('#speed_kmh'), '40');
  assert.equal(await summaryText(), tiles200, 'the tiles are not recomputed');
  assert.equal(await page.textContent('#assess-verdict'), verdict200);
  for (const id of ['summary', 'assessment', 'charts-col', 'warnings']) {
    assert.ok(await page.locator(`#${id}.stale`).count() === 1, `#${id} is marked stale`);
  }
  const banner = await page.textContent('#stale-banner');
  assert.match(banner, /^Out of date: the figures, charts and verdict below are for the last inputs that could be computed/);
  assert.match(banner, /unsprung mass m_w -5 kg: must be > 0/);
  await page.screenshot({ path: join(shots, 'page-stale.png'), fullPage: true });
  // Printing is refused, with the reason.
  await page.evaluate(() => { window.__printed = 0; window.print = () => { window.__printed += 1; }; });
  await page.click('#print-report');
  assert.equal(await page.evaluate(() => window.__printed), 0);
  assert.match(await page.textContent('#err-print'), /^Not printed: the results are out of date/);
  // Fixed: fresh again, and printing goes ahead.
  n = await runs();
  await page.fill('#unsprung_mass_kg', '600');
  await page.fill('#wheel_load_kn', '100');
  await page.fill('#speed_kmh', '80');
  await waitForRun(n, 'inputs fixed');
  assert.equal(await page.evaluate(() => document.body.dataset.stale), '');
  assert.ok(await page.locator('#stale-banner').isHidden());
  await page.click('#print-report');
  // Printed once its SVG charts are ready (report.js).
  await page.waitForFunction(() => window.__printed === 1, null, { timeout: 10_000 });
  assert.equal(await page.textContent('#err-print'), '');
  assert.deepEqual(problems, []);
});

test('the P2 force of Jenkins et al. beside the simulated force split, with its inputs', async () => {
  assert.match(await page.textContent('#as-p2'), /^\d+\.\d kN \(\+\d+\.\d kN over P0\)$/);
  assert.match(await page.textContent('#as-p2-low'), /^\d+\.\d kN at x = \d\.\d\d m \(below 200 Hz, zero-phase 2nd-order Butterworth\)$/);
  assert.match(await page.textContent('#as-p2-full'), /^\d+\.\d kN$/);
  const inputs = await page.textContent('#as-p2-inputs');
  assert.match(inputs, /over 200 mm each side of the deepest point/);
  assert.match(inputs, /Kt = 150 MN\/m, Ct = 55\.4 kN·s\/m, Mt = 245 kg/);
  assert.match(inputs, /Jenkins, Stephenson, Clayton, Morland, Lyon/);
  // The hand computation of tests/assess_p2.rs: 2α = 10 mrad at 100 km/h, Mu 600 kg, P0 100 kN: 161.64 kN.
  let n = await runs();
  await page.fill('#p2_dip_angle_mrad', '10');
  await page.fill('#speed_kmh', '100');
  await waitForRun(n, 'P2 with a given dip angle');
  assert.equal(await page.textContent('#as-p2'), '161.6 kN (+61.6 kN over P0)');
  assert.match(await page.textContent('#as-p2-inputs'), /^P2: 2α = 10\.00 mrad \(given\), V = 100 km\/h/);
  // A bad track value: the core's message beside the field, in its unit.
  await page.fill('#p2_track_stiffness_mn_per_m', '-1');
  await page.waitForFunction(() => document.getElementById('err-p2').textContent !== '');
  assert.equal(await page.textContent('#err-p2'), 'track stiffness Kt -1 MN/m: must be > 0');
  assert.ok(await page.locator('#p2_track_stiffness_mn_per_m.invalid').count() === 1);
  n = await runs();
  await page.fill('#p2_track_stiffness_mn_per_m', '150');
  await page.fill('#p2_dip_angle_mrad', '');
  await page.fill('#speed_kmh', '80');
  await waitForRun(n, 'P2 back to the profile');
  assert.equal(await page.textContent('#err-p2'), '');
  assert.deepEqual(problems, []);
});

test('the page verifies its own case with the full finite-element model in a worker: progress, cancel, figures side by side', async () => {
  // The paper's flat (Fig. 8: 0.9 × 100 mm) at 100 km/h on pieringer2008, on a smooth rail.
  let n = await runs();
  await page.selectOption('#track', 'pieringer2008.json');
  await waitForRun(n, 'pieringer2008');
  n = await runs();
  await page.selectOption('#example', '');
  await page.fill('#speed_kmh', '100');
  await page.fill('#flat_depth_mm', '0.9');
  await page.fill('#flat_length_mm', '100');
  await page.fill('#flat_position_fraction_of_bay', '0');
  await page.check('#flat_on');
  await waitForRun(n, 'the paper flat at 100 km/h');
  // Started, with progress; cancelled; started again and finished.
  await page.click('#verify-run');
  await page.waitForFunction(() => document.getElementById('verify-progress').value > 0, null, { timeout: 30_000 });
  assert.ok(await page.locator('#verify-cancel').isVisible());
  await page.click('#verify-cancel');
  assert.equal(await page.textContent('#verify-status'), 'Cancelled.');
  assert.ok(await page.locator('#verify-progress').isHidden());
  const v0 = await page.evaluate(() => Number(document.body.dataset.verifications ?? 0));
  await page.click('#verify-run');
  await page.waitForFunction((k) => Number(document.body.dataset.verifications ?? 0) > k, v0, { timeout: 180_000 });
  const status = await page.textContent('#verify-status');
  const wall = Number(status.match(/^Verified in (\d+\.\d) s/)[1]);
  const cells = await page.locator('#verify-table tbody tr').evaluateAll((rows) =>
    rows.map((r) => [...r.cells].map((c) => c.textContent)));
  assert.deepEqual(cells.map((r) => r[0]), ['peak contact force', 'lowest contact force', 'contact loss (total length)',
    'rail displacement range', 'time']);
  const peak = cells[0];
  const rel = Number(peak[3].match(/\(([+−]\d+\.\d\d) %\)$/)[1].replace('−', '-'));
  assert.ok(Math.abs(rel) <= 2, `peak: fast ${peak[1]}, FE ${peak[2]}, ${peak[3]}`);
  console.log(`[e2e] verification of the paper's flat (pieringer2008, 100 km/h, 6 m) in the worker: ${wall} s; ` +
    `peak fast ${peak[1]}, FE ${peak[2]} (${peak[3]})`);
  await page.locator('#verify').screenshot({ path: join(shots, 'verify.png') });
  // The goal's case, 4 m at 100 km/h (timed, reported).
  const four = await page.evaluate(() => window.wheelrail.verifyNow({ length_m: 4 }));
  console.log(`[e2e] verification, 4 m at 100 km/h: ${(four.wall_ms / 1000).toFixed(1)} s (FE ${(four.fe_ms / 1000).toFixed(1)} s, fast ${four.fast_ms.toFixed(0)} ms)`);
  // A changed input marks the result out of date.
  n = await runs();
  await page.fill('#speed_kmh', '90');
  await waitForRun(n, 'speed 90 km/h');
  assert.ok(await page.locator('#verify-table.stale').count() === 1);
  assert.match(await page.textContent('#verify-status'), /^Out of date/);
  // A hysteretic track is refused with the reason.
  n = await runs();
  await page.selectOption('#track', 'correa2012-table1.json');
  await waitForRun(n, 'correa2012-table1');
  await page.click('#verify-run');
  await page.waitForFunction(() => document.getElementById('err-verify').textContent !== '', null, { timeout: 30_000 });
  assert.match(await page.textContent('#err-verify'), /^verification: correa2012-table1 has hysteretic damping \(loss factors\)/);
  n = await runs();
  await page.uncheck('#flat_on');
  await page.selectOption('#example', 'synthetic-dip-0.15mm-5mm.csv');
  await page.fill('#speed_kmh', '80');
  await waitForRun(n, 'back to the example');
  assert.deepEqual(problems, []);
});

test('no console errors, uncaught exceptions or failed requests; every request to the page\'s own origin', () => {
  assert.deepEqual(problems, []);
  assert.deepEqual(foreignRequests(), []);
});
