// The page's number formats, one function per style; none ever shows "NaN"
// (anything not finite is an em dash).

const DASH = '—';

/** `v` with `d` decimals: `fixed(1.234, 2)` → "1.23", a negative with "-" as toFixed writes it. */
export function fixed(v, d) {
  return Number.isFinite(v) ? v.toFixed(d) : DASH;
}

/** A change, its sign always written, the minus a true minus: "+1.2", "−0.5". */
export function signed(v, d) {
  return Number.isFinite(v) ? `${v >= 0 ? '+' : '−'}${Math.abs(v).toFixed(d)}` : DASH;
}

/** An increment, "+" written before zero and up: "+12.5", "-3.0". */
export function plus(v, d) {
  return Number.isFinite(v) ? `${v >= 0 ? '+' : ''}${v.toFixed(d)}` : DASH;
}

/** A relative sleeper: "+2", "0", "-1". */
export function sleeper(n) {
  return n > 0 ? `+${n}` : String(n);
}

/** A count with thousands separators: "100,000". */
export function count(n) {
  return Number.isFinite(n) ? n.toLocaleString('en') : DASH;
}

/** A value to edit, to 6 significant digits without trailing zeros: "0.0125", "93.7". */
export function significant(v, digits = 6) {
  return Number.isFinite(v) ? String(+v.toPrecision(digits)) : '';
}
