// What the e2e files share: Debian's Chromium's flags for the tests, and a
// chart canvas's pixel statistics. (A helper, not a test file: node --test
// tests/e2e/*.test.mjs does not run it.)

/** Headless, no sandbox (root in CI), no GPU, nothing from the network but the test's own. */
export const ARGS = [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--disable-dev-shm-usage',
];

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
