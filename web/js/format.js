// Number formatting for physicists: values with uncertainties, durations, compact numbers.

const SUP = { '-': '⁻', 0: '⁰', 1: '¹', 2: '²', 3: '³', 4: '⁴', 5: '⁵', 6: '⁶', 7: '⁷', 8: '⁸', 9: '⁹' };
const sup = (n) => String(n).split('').map((c) => SUP[c] ?? c).join('');
export const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
// The unit of force (the capillary force, common/include/wetgran/units.h kForceUnit) where the critical
// force F_c of the cosine protocol is shown beside it; FORCE_UNIT_TEXT for plot labels (plain text).
export const FORCE_UNIT = 'F<sub>cap</sub>', FORCE_UNIT_TEXT = 'F_cap';

// A number to `sig` significant digits, switching to a×10ⁿ outside [1e-3, 1e5).
export function fmt(v, sig = 4) {
  if (v === null || v === undefined) return '—';
  if (!isNum(v)) return String(v);
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e-3 && a < 1e5) return String(Number(v.toPrecision(sig)));
  const e = Math.floor(Math.log10(a));
  const m = Number((v / 10 ** e).toPrecision(sig));
  return `${m}×10${sup(e)}`;
}

// value ± error with the error to two significant digits and the value to the same decimal.
export function fmtPM(v, e) {
  if (!isNum(v)) return '—';
  if (!isNum(e) || e <= 0) return fmt(v);
  const decimals = 1 - Math.floor(Math.log10(e));  // position of the 2nd significant digit of e
  const big = Math.max(Math.abs(v), e);
  if (big >= 1e-3 && big < 1e5 && decimals >= 0 && decimals <= 9) return `${v.toFixed(decimals)} ± ${e.toFixed(decimals)}`;
  if (big >= 1e-3 && big < 1e5 && decimals < 0) return `${Math.round(v)} ± ${Math.round(e)}`;
  const x = Math.floor(Math.log10(big));
  const s = 10 ** x;
  const d = Math.max(0, decimals + x);
  return `(${(v / s).toFixed(d)} ± ${(e / s).toFixed(d)})×10${sup(x)}`;
}

// Seconds as a human duration.
export function fmtDuration(s) {
  if (!isNum(s)) return '—';
  if (s < 0) return '—';
  if (s < 1) return `${Number((s * 1000).toPrecision(2))} ms`;
  if (s < 120) return `${s.toPrecision(3)} s`;
  if (s < 7200) return `${(s / 60).toPrecision(3)} min`;
  if (s < 2 * 86400) return `${(s / 3600).toPrecision(3)} h`;
  if (s < 2 * 365.25 * 86400) return `${(s / 86400).toPrecision(3)} d`;
  return `${(s / (365.25 * 86400)).toPrecision(3)} yr`;
}

export function fmtPct(v, err) {
  if (!isNum(v)) return '—';
  if (isNum(err) && err > 0) return `${(100 * v).toFixed(1)} ± ${(100 * err).toFixed(1)} %`;
  return `${(100 * v).toFixed(1)} %`;
}

export function fmtDate(iso) {
  if (!iso) return '—';
  const d = new Date(iso);
  if (Number.isNaN(d.getTime())) return String(iso);
  const now = new Date();
  const sameDay = d.toDateString() === now.toDateString();
  const pad = (n) => String(n).padStart(2, '0');
  const t = `${pad(d.getHours())}:${pad(d.getMinutes())}:${pad(d.getSeconds())}`;
  return sameDay ? t : `${d.getFullYear()}-${pad(d.getMonth() + 1)}-${pad(d.getDate())} ${t}`;
}

// Escape text for innerHTML templates.
export function esc(s) {
  return String(s ?? '').replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]);
}

// A bracket "lo – hi" of two bounds, each "—" when not a number ("—" alone when neither is).
export function fmtBracket(lo, hi, digits = 3) {
  if (!isNum(lo) && !isNum(hi)) return '—';
  return `${isNum(lo) ? fmt(lo, digits) : '—'} – ${isNum(hi) ? fmt(hi, digits) : '—'}`;
}
