// <wheelrail-calculator>: the calculator embedded in any page.
//
//   <script src="https://…/www/wheelrail-calculator.js"></script>   (or type="module": either works)
//   <wheelrail-calculator track="correa2012-table1" speed-kmh="120" example="synthetic-dip-0.15mm-1mm.csv">
//   </wheelrail-calculator>
//
// It shows the page in ?embed=1 mode (no page chrome, nothing stored) in an
// iframe, with the attributes as its inputs; changing an attribute updates it.
// The iframe keeps the calculator's styles and wasm instance apart from the
// embedding page (whose Content-Security-Policy then needs no 'wasm-unsafe-eval').
// A plain script, not an ES module: a classic <script> needs no CORS headers
// from the calculator's host, and documentation generators (MkDocs'
// extra_javascript, Docusaurus's `scripts`) write classic script tags. Loaded
// twice (a site's client-side navigation re-running it), it defines nothing twice.
// Attributes (all optional; the page's defaults otherwise):
//   track             correa2012-table1 | correa2012-table1-canonical | correa2012-table1-rfp-ga |
//                     pieringer2008 | pieringer2008-rfp-ga
//   track-path        common-pole | paper
//   speed-kmh, wheel-load-kn, unsprung-mass-kg, hertz-gn-per-m15, filter-mm
//   weld-position     deepest point of the weld in the bay, fraction of the sleeper spacing
//   flat-depth-mm, flat-length-mm   a wheel flat (both needed)
//   example           a shipped weld file name (data/welds/)
//   profile           an inline profile, "x:r" pairs in mm (r positive = dip): "0:0, 100:0.08, 200:0"
//   profile-src       a CSV profile URL (x mm, r mm), relative to the embedding page; it must be
//                     same-origin with the calculator or served with CORS
//   sign              dip_positive (default) | height_up: the sign of r in profile-src
//   height            iframe height in px (default: follows the content)
//   view              full (default: the whole calculator) | force (the force chart and sliders) |
//                     assessment (the verdict and the figures)
//   controls          the inputs shown as sliders in a compact view, e.g. "speed,weld-position"
//                     (also wheel-load; the force view shows the speed by default)
//
// Height: the embedded page posts { wheelrail: 'height', height } (px) to its
// parent whenever its content changes height; the element follows it. A plain
// <iframe> of the page follows it too when it has the attribute
// data-wheelrail-autosize and this script is loaded on the embedding page.
// Only messages from the calculator's origin, from that very frame, count.

(() => {
  if (window.customElements?.get('wheelrail-calculator')) return;

  // This script's own URL (a classic script: document.currentScript; a module has none, so its tag).
  const tag = document.currentScript ??
    [...document.querySelectorAll('script[src]')].find((s) => /\/wheelrail-calculator\.js([?#]|$)/.test(s.src));
  if (!tag) throw new Error('wheelrail-calculator.js: load it with a <script src="…/www/wheelrail-calculator.js"> tag');
  const PAGE = new URL('index.html', tag.src);

  /** The height (px) a message from the calculator's page asks for, or null if it is not one. */
  function askedHeight(e) {
    if (e.origin !== PAGE.origin || e.data?.wheelrail !== 'height') return null;
    const h = Number(e.data.height);
    return Number.isFinite(h) && h >= 0 && h < 1e5 ? Math.ceil(h) : null;
  }

  /** Attribute → the page's form field (URL fragment key). */
  const FIELDS = {
    'track': 'track', 'track-path': 'track_path', 'speed-kmh': 'speed_kmh', 'wheel-load-kn': 'wheel_load_kn',
    'unsprung-mass-kg': 'unsprung_mass_kg', 'hertz-gn-per-m15': 'hertz_gn_per_m15',
    'weld-position': 'weld_position_fraction_of_bay', 'flat-position': 'flat_position_fraction_of_bay', 'filter-mm': 'filter_mm', 'example': 'example',
    'flat-depth-mm': 'flat_depth_mm', 'flat-length-mm': 'flat_length_mm',
  };

  class WheelrailCalculator extends HTMLElement {
    static get observedAttributes() {
      return [...Object.keys(FIELDS), 'profile', 'profile-src', 'sign', 'height', 'view', 'controls'];
    }

    constructor() {
      super();
      const root = this.attachShadow({ mode: 'open' });
      const style = document.createElement('style');
      style.textContent = ':host { display: block; } iframe { display: block; width: 100%; border: 0; }';
      this.frame = document.createElement('iframe');
      this.frame.setAttribute('title', 'wheelrail calculator');
      this.frame.setAttribute('loading', 'lazy');
      root.append(style, this.frame);
      this.onMessage = (e) => {
        const h = askedHeight(e);
        if (h == null || e.source !== this.frame.contentWindow) return;
        if (!this.hasAttribute('height')) this.frame.style.height = `${h}px`;
      };
    }

    connectedCallback() {
      window.addEventListener('message', this.onMessage);
      this.update();
    }

    disconnectedCallback() {
      window.removeEventListener('message', this.onMessage);
    }

    attributeChangedCallback() {
      if (this.isConnected) this.update();
    }

    /** The page URL for the current attributes: ?embed=1 and the inputs in the fragment. */
    src() {
      const q = new URLSearchParams();
      q.set('v', '1');
      for (const [attr, field] of Object.entries(FIELDS)) {
        let v = this.getAttribute(attr);
        if (v == null) continue;
        if (attr === 'track' && !v.endsWith('.json')) v = `${v}.json`;
        q.set(field, v);
      }
      if (this.hasAttribute('flat-depth-mm') && this.hasAttribute('flat-length-mm')) q.set('flat_on', '1');
      if (this.hasAttribute('profile-src')) {
        q.set('profile_url', new URL(this.getAttribute('profile-src'), document.baseURI).href);
        q.set('sign', this.getAttribute('sign') ?? 'dip_positive');
      } else if (this.hasAttribute('profile')) {
        q.set('profile', this.getAttribute('profile').replace(/\s+/g, ''));
      }
      const url = new URL(PAGE);
      const search = new URLSearchParams({ embed: '1' });
      for (const attr of ['view', 'controls']) {
        if (this.hasAttribute(attr)) search.set(attr, this.getAttribute(attr));
      }
      url.search = `?${search}`;
      url.hash = q.toString();
      return url.href;
    }

    update() {
      const h = this.getAttribute('height');
      this.frame.style.height = h ? `${Number(h)}px` : this.frame.style.height || (this.hasAttribute('view') && this.getAttribute('view') !== 'full' ? '420px' : '900px');
      const src = this.src();
      // Same page, new fragment: the page applies it without reloading.
      if (this.frame.src !== src) this.frame.src = src;
    }
  }

  customElements.define('wheelrail-calculator', WheelrailCalculator);

  // Plain iframes of the page that ask for it (data-wheelrail-autosize) follow its height too.
  window.addEventListener('message', (e) => {
    const h = askedHeight(e);
    if (h == null) return;
    for (const f of document.querySelectorAll('iframe[data-wheelrail-autosize]')) {
      if (f.contentWindow === e.source) f.style.height = `${h}px`;
    }
  });
})();
