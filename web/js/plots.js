// A thin layer over uPlot for scientific plots: scatter series with error bars and marker shapes,
// fit lines, log axes, bands, reference lines, axis labels with units. Series may have different x
// values; they are aligned onto the union of x values (nulls elsewhere, lines span the gaps).
import uPlot from '../vendor/uPlot-1.6.32.esm.js';
import { fmt, isNum } from './format.js';

export { uPlot };

export const COMPONENT_COLORS = { xx: '#d62728', yy: '#2ca02c', xy: '#1f77b4', yx: '#9467bd' };
export const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];
export const MARKERS = ['circle', 'square', 'triangle', 'diamond', 'plus', 'cross', 'star'];

const FONT = '12px system-ui, "DejaVu Sans", sans-serif';
const LABEL_FONT = '13px system-ui, "DejaVu Sans", sans-serif';
const MIN_WIDTH = 200;  // px: narrower containers scroll

// Align series onto the union of their x values.
function align(series) {
  const xs = [...new Set(series.flatMap((s) => s.x.filter(isNum)))].sort((a, b) => a - b);
  const at = new Map(xs.map((x, i) => [x, i]));
  const data = [xs];
  const errs = [null];
  for (const s of series) {
    const y = new Array(xs.length).fill(null);
    const e = s.err ? new Array(xs.length).fill(null) : null;
    s.x.forEach((x, i) => {
      if (!at.has(x)) return;
      const v = s.y[i];
      y[at.get(x)] = isNum(v) ? v : null;
      if (e) e[at.get(x)] = isNum(s.err[i]) ? s.err[i] : null;
    });
    data.push(y);
    errs.push(e);
  }
  return { data, errs };
}

// [min, max] of an axis from the values (and error bars), padded; positive only on log axes.
export function paddedRange(values, log, opt = {}) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) {
    if (!isNum(v) || (log && v <= 0)) continue;
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  if (opt.zero && !log) { lo = Math.min(lo, 0); hi = Math.max(hi, 0); }
  if (!Number.isFinite(lo)) return log ? [0.1, 10] : [0, 1];
  if (log) {
    if (lo === hi) { lo /= 2; hi *= 2; }
    const f = (hi / lo) ** 0.06;
    return [lo / f, hi * f];
  }
  if (lo === hi) { const d = Math.abs(lo) * 0.1 || 1; lo -= d; hi += d; }
  const pad = (hi - lo) * 0.06;
  return [opt.zero && lo === 0 ? 0 : lo - pad, hi + pad];
}

function drawMarker(ctx, shape, x, y, r, color, filled) {
  ctx.beginPath();
  switch (shape) {
    case 'square': ctx.rect(x - r * 0.85, y - r * 0.85, 1.7 * r, 1.7 * r); break;
    case 'triangle': ctx.moveTo(x, y - r * 1.1); ctx.lineTo(x + r, y + r * 0.8); ctx.lineTo(x - r, y + r * 0.8); ctx.closePath(); break;
    case 'diamond': ctx.moveTo(x, y - r * 1.2); ctx.lineTo(x + r, y); ctx.lineTo(x, y + r * 1.2); ctx.lineTo(x - r, y); ctx.closePath(); break;
    case 'plus': ctx.moveTo(x - r * 1.2, y); ctx.lineTo(x + r * 1.2, y); ctx.moveTo(x, y - r * 1.2); ctx.lineTo(x, y + r * 1.2); break;
    case 'cross': ctx.moveTo(x - r, y - r); ctx.lineTo(x + r, y + r); ctx.moveTo(x - r, y + r); ctx.lineTo(x + r, y - r); break;
    case 'star':
      for (let k = 0; k < 3; k++) {
        const a = (k * Math.PI) / 3;
        ctx.moveTo(x - r * 1.2 * Math.cos(a), y - r * 1.2 * Math.sin(a));
        ctx.lineTo(x + r * 1.2 * Math.cos(a), y + r * 1.2 * Math.sin(a));
      }
      break;
    default: ctx.arc(x, y, r, 0, 2 * Math.PI);
  }
  const open = shape === 'plus' || shape === 'cross' || shape === 'star';
  if (!open && filled) { ctx.fillStyle = color; ctx.fill(); }
  else if (!open) { ctx.fillStyle = '#fff'; ctx.fill(); }
  ctx.strokeStyle = color;
  ctx.stroke();
}

function clip(u, ctx) {
  ctx.beginPath();
  ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
  ctx.clip();
}

// Reference lines and marker series drawn on the canvas.
function overlayHook(spec, model) {
  return (u) => {
    const ctx = u.ctx;
    const pr = uPlot.pxRatio;
    ctx.save();
    clip(u, ctx);
    const top = u.bbox.top, bottom = u.bbox.top + u.bbox.height, left = u.bbox.left, right = u.bbox.left + u.bbox.width;
    // horizontal and vertical reference lines
    for (const h of spec.hlines || []) {
      const y = u.valToPos(h.y, 'y', true);
      if (!Number.isFinite(y)) continue;
      ctx.strokeStyle = h.color || '#333';
      ctx.lineWidth = (h.width || 1) * pr;
      ctx.setLineDash((h.dash || []).map((d) => d * pr));
      ctx.beginPath(); ctx.moveTo(left, y); ctx.lineTo(right, y); ctx.stroke();
      if (h.label) {
        ctx.setLineDash([]);
        ctx.fillStyle = h.color || '#333';
        ctx.font = `${11 * pr}px system-ui, sans-serif`;
        ctx.textAlign = h.align === 'left' ? 'left' : 'right';
        ctx.fillText(h.label, h.align === 'left' ? left + 4 * pr : right - 4 * pr, y - 4 * pr);
      }
    }
    for (const v of spec.vlines || []) {
      const x = u.valToPos(v.x, 'x', true);
      if (!Number.isFinite(x)) continue;
      ctx.strokeStyle = v.color || '#333';
      ctx.lineWidth = (v.width || 1) * pr;
      ctx.setLineDash((v.dash || []).map((d) => d * pr));
      ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, bottom); ctx.stroke();
      if (v.label) {
        ctx.setLineDash([]);
        ctx.fillStyle = v.color || '#333';
        ctx.font = `${11 * pr}px system-ui, sans-serif`;
        ctx.textAlign = 'left';
        ctx.save();
        ctx.translate(x + 3 * pr, top + 6 * pr);
        ctx.rotate(Math.PI / 2);
        ctx.fillText(v.label, 0, 0);
        ctx.restore();
      }
    }
    ctx.setLineDash([]);
    // error bars and markers of point series
    const xs = u.data[0];
    spec.series.forEach((s, k) => {
      const si = k + 1;
      if (s.kind !== 'points' || !u.series[si].show) return;
      const ys = u.data[si];
      const es = model.errs[si];
      const color = s.color || '#000';
      const r = (s.size || 4) * pr;
      ctx.lineWidth = (s.lineWidth || 1.3) * pr;
      ctx.strokeStyle = color;
      for (let i = 0; i < xs.length; i++) {
        const v = ys[i];
        if (v === null) continue;
        const px = u.valToPos(xs[i], 'x', true);
        const py = u.valToPos(v, 'y', true);
        if (!Number.isFinite(px) || !Number.isFinite(py)) continue;
        const e = es ? es[i] : null;
        if (isNum(e) && e > 0) {
          const lo = v - e, hi = v + e;
          let pyLo = spec.y.log && lo <= 0 ? bottom + 2 : u.valToPos(lo, 'y', true);
          let pyHi = u.valToPos(hi, 'y', true);
          if (!Number.isFinite(pyLo)) pyLo = bottom + 2;
          const cap = 3.5 * pr;
          ctx.beginPath();
          ctx.moveTo(px, pyLo); ctx.lineTo(px, pyHi);
          ctx.moveTo(px - cap, pyHi); ctx.lineTo(px + cap, pyHi);
          if (pyLo <= bottom) { ctx.moveTo(px - cap, pyLo); ctx.lineTo(px + cap, pyLo); }
          ctx.stroke();
        }
        const xe = s.xerr ? s.xerr[i] : null;
        if (isNum(xe) && xe > 0) {
          ctx.beginPath();
          ctx.moveTo(u.valToPos(xs[i] - xe, 'x', true), py); ctx.lineTo(u.valToPos(xs[i] + xe, 'x', true), py);
          ctx.stroke();
        }
        const hl = s.highlight && s.highlight(i, xs[i]);
        drawMarker(ctx, s.marker || 'circle', px, py, hl ? r * 1.6 : r, color, s.filled !== false);
      }
    });
    ctx.restore();
    if (spec.overlay) { ctx.save(); spec.overlay(u, ctx); ctx.restore(); }
  };
}

// y-axis width that fits the tick labels.
function axisSize(self, values, axisIdx, cycleNum) {
  const axis = self.axes[axisIdx];
  if (cycleNum > 1) return axis._size;
  let size = axis.ticks.size + axis.gap;
  const longest = (values || []).reduce((acc, v) => (String(v).length > acc.length ? String(v) : acc), '');
  if (longest) {
    self.ctx.font = axis.font[0];
    size += self.ctx.measureText(longest).width / uPlot.pxRatio;
  }
  return Math.ceil(size) + 4;
}

// Every split goes to the values function, which decides the labels (uPlot's own log filter drops 2 and 5 × 10ⁿ).
const keepSplits = (u, splits) => splits;

// The splits of a log axis: m × 10ⁿ (m = 1…9) inside [min, max]. uPlot's own log splits assume a range
// that starts on a power of ten; from other starts (0.0973, say) its loop never ends and throws
// "Invalid array length". Our ranges are padded data extents, so the splits are computed here. A range
// narrower than two of these steps (3.7 to 3.9, say) gets evenly spaced splits instead, so that it has ticks.
export function logSplits(min, max) {
  if (!(min > 0) || !(max >= min) || !Number.isFinite(max)) return [];
  const out = [];
  for (let e = Math.floor(Math.log10(min)); e <= Math.ceil(Math.log10(max)); e++) {
    for (let m = 1; m <= 9; m++) {
      const v = Number(`${m}e${e}`);
      if (v >= min && v <= max) out.push(v);
    }
  }
  return out.length >= 2 || max === min ? out : linearSplits(min, max);
}
const logAxisSplits = (u, axisIdx, min, max) => logSplits(min, max);

// 2 to 10 evenly spaced round values (steps of 1, 2 or 5 × 10ⁿ) inside [min, max].
function linearSplits(min, max) {
  let step = 10 ** Math.floor(Math.log10(max - min));
  for (const f of [0.5, 0.4, 0.5]) if ((max - min) / step < 4) step *= f;  // 1 → 0.5 → 0.2 → 0.1
  const out = [];
  for (let k = Math.ceil(min / step); k * step <= max; k++) out.push(Number((k * step).toPrecision(12)));
  return out;
}

// The label of a log-axis split: plain from 10⁻³ to 10⁴ (0.002, 50, 1000), else m e n (1e-5, 2e6).
export function logLabel(v) {
  const e = Math.floor(Math.log10(v) + 1e-9);
  if (e >= -3 && e <= 4) return String(Number(v.toPrecision(6)));
  return `${Number((v / 10 ** e).toPrecision(6))}e${e}`;
}

// Which splits of a log axis spanning `decades` get a label, by rank: the decades always (rank 0); over
// 1 to 2 decades also 5 and 2 × 10ⁿ (ranks 1, 2); under a decade every split (rank 3). null: no label.
function logRank(v, decades) {
  const e = Math.floor(Math.log10(v) + 1e-9);
  const m = v / 10 ** e;
  const whole = Math.abs(m - Math.round(m)) < 1e-6;
  if (whole && Math.round(m) === 1) return 0;
  if (decades > 2.5) return null;
  if (whole && Math.round(m) === 5) return 1;
  if (whole && Math.round(m) === 2) return 2;
  return decades < 1 ? 3 : null;
}

const LABEL_GAP = 6;  // px between neighbouring tick labels

/**
 * The labels of a log axis (uPlot axis `values`), one per split ('' for none): every decade, and 2 and 5 × 10ⁿ
 * over 1 to 2 decades (every split under one decade). Labels that would overlap on the drawn axis are left
 * out, lowest rank first (the decades last; among decades every other one), so none ever overlap.
 */
export function logTickValues(u, splits, axisIdx) {
  const axis = u.axes[axisIdx];
  const sc = u.scales[axis.scale];
  const decades = Math.log10(sc.max / sc.min);
  const labels = splits.map((v) => (v > 0 && logRank(v, decades) !== null ? logLabel(v) : ''));
  const horizontal = axis.side % 2 === 0;
  const pr = uPlot.pxRatio;
  u.ctx.font = axis.font[0];
  const extent = (i) => (horizontal ? u.ctx.measureText(labels[i]).width / pr : axis.font[1] / pr) / 2;  // half a label
  const order = splits.map((v, i) => i).filter((i) => labels[i])
    .sort((a, b) => logRank(splits[a], decades) - logRank(splits[b], decades) || a - b);
  const kept = [];  // [lo, hi] in CSS pixels along the axis
  for (const i of order) {
    const pos = u.valToPos(splits[i], axis.scale);
    const half = extent(i);
    const lo = pos - half - LABEL_GAP / 2, hi = pos + half + LABEL_GAP / 2;
    if (!Number.isFinite(pos) || kept.some(([a, b]) => lo < b && hi > a)) labels[i] = '';
    else kept.push([lo, hi]);
  }
  return labels;
}

// The y axis title is a DOM element, not uPlot's canvas text (which a title longer than the plot's height runs
// past): rotated, centred on the plotting area, in the label font made smaller (down to Y_TITLE_MIN px) and
// then wrapped onto two lines until it is no taller than that area. Y_TITLE_SIZE: the width kept for it (two
// lines of the smallest font).
const Y_TITLE_SIZE = 24, Y_TITLE_MAX = 13, Y_TITLE_MIN = 10;
let measureCtx = null;
function textWidth(text, px) {
  measureCtx = measureCtx || document.createElement('canvas').getContext('2d');
  measureCtx.font = LABEL_FONT.replace(/^\d+px/, `${px}px`);
  return measureCtx.measureText(text).width;
}

function placeYTitle(u, text) {
  const pr = uPlot.pxRatio;
  const top = u.bbox.top / pr, height = u.bbox.height / pr;
  const axis = u.axes[1];
  const full = textWidth(text, Y_TITLE_MAX);
  const px = full <= height ? Y_TITLE_MAX : Math.max(Y_TITLE_MIN, Math.floor((Y_TITLE_MAX * height) / full));
  const box = document.createElement('div');
  box.className = 'y-title';
  box.style.cssText = `left:${Math.max(0, (axis._lpos ?? Y_TITLE_SIZE) - Y_TITLE_SIZE)}px;top:${top}px;height:${height}px;width:${Y_TITLE_SIZE}px`;
  const span = document.createElement('span');
  span.textContent = text;
  span.style.fontSize = `${px}px`;
  span.style.maxHeight = `${height}px`;
  box.appendChild(span);
  u.root.querySelector('.u-wrap').appendChild(box);
}

const linearTickValues = (u, splits) => splits.map((v) => (v === null || v === undefined ? '' : fmt(v, 6)));

/**
 * Make a plot in `el` (replacing its content). spec:
 *  { title, width, height, x: {label, log, range, zero}, y: {label, log, range, zero, include: [values the range holds]},
 *    series: [{label, kind: 'points'|'line', x, y, err, xerr, color, marker, filled, size, dash, width, legend: false,
 *              inRange: false (left out of the y range), step: true (a line: each value held until the next x)}],
 *    bands: [[upperSeriesIdx, lowerSeriesIdx, fill]] (0-based over spec.series),
 *    hlines: [{y, color, dash, label}], vlines: [{x, color, dash, label}], underlay(u, ctx), overlay(u, ctx),
 *    caption, onClick(idx) }
 * Returns the uPlot instance.
 */
export function makePlot(el, spec) {
  const model = align(spec.series);
  // Never wider than the container: in a narrow window the plot takes the container's width (and is
  // made lower in proportion, down to 70 % of the asked height).
  const room = el.clientWidth || 600;
  const asked = spec.width || Math.min(900, room - 4);
  const width = Math.max(MIN_WIDTH, Math.min(asked, room));
  const height = spec.height ? Math.round(spec.height * Math.max(0.7, Math.min(1, width / asked)))
    : Math.round(Math.min(420, width * 0.62));
  const xVals = [...model.data[0]];
  for (const s of spec.series) if (s.xerr) s.x.forEach((x, i) => isNum(s.xerr[i]) && xVals.push(x - s.xerr[i], x + s.xerr[i]));
  for (const v of spec.vlines || []) if (v.inRange !== false) xVals.push(v.x);
  const yVals = [];
  spec.series.forEach((s, k) => {
    if (s.inRange === false) return;
    const ys = model.data[k + 1], es = model.errs[k + 1];
    ys.forEach((v, i) => {
      if (v === null) return;
      yVals.push(v);
      if (es && isNum(es[i])) { yVals.push(v + es[i]); if (!spec.y.log || v - es[i] > 0) yVals.push(v - es[i]); }
    });
  });
  for (const h of spec.hlines || []) if (h.inRange !== false) yVals.push(h.y);
  yVals.push(...(spec.y.include || []));  // values the y range must hold beyond the series'
  const xr = spec.x.range || paddedRange(xVals, spec.x.log, spec.x);
  const yr = spec.y.range || paddedRange(yVals, spec.y.log, spec.y);

  const dataX0 = model.data[0].length ? model.data[0][0] : null;
  const dataX1 = model.data[0].length ? model.data[0][model.data[0].length - 1] : null;
  const series = [{ label: spec.x.short || spec.x.label, value: (u, v) => (v === null || v === undefined ? '' : fmt(v, 4)) }];
  spec.series.forEach((s, k) => {
    const si = k + 1;
    const errs = model.errs[si];
    const base = {
      label: s.label,
      stroke: s.color || '#000',
      value: (u, v, sIdx, idx) => {
        // no value under the cursor (or no cursor): an empty cell, not a placeholder
        if (v === null || v === undefined) return '';
        const e = errs && idx !== null && idx !== undefined ? errs[idx] : null;
        return isNum(e) ? `${fmt(v, 4)} ± ${fmt(e, 2)}` : fmt(v, 4);
      },
    };
    if (s.kind === 'points') {
      series.push({ ...base, width: 0, paths: () => null, points: { show: false } });
    } else {
      series.push({
        ...base, width: s.width || 1.6, dash: s.dash, spanGaps: true, points: { show: false },
        fill: s.fill, ...(s.step ? { paths: uPlot.paths.stepped({ align: 1 }) } : {}),
      });
    }
  });
  const bands = (spec.bands || []).map(([a, b, fill]) => ({ series: [a + 1, b + 1], fill }));

  const opts = {
    title: spec.title,
    width,
    height,
    pxAlign: 0,
    cursor: { drag: { x: true, y: true, uni: 20 }, points: { show: false }, focus: { prox: 24 } },
    focus: { alpha: 0.35 },
    scales: {
      // The x range function is also called with the zoomed extent; the data extent means "reset".
      x: { time: false, distr: spec.x.log ? 3 : 1, log: 10,
        range: (u, min, max) => (min === null || max === null || (min <= dataX0 && max >= dataX1) ? xr : [min, max]) },
      y: { distr: spec.y.log ? 3 : 1, log: 10, range: () => yr },
    },
    axes: [
      { label: spec.x.label, labelFont: LABEL_FONT, font: FONT, stroke: '#222', grid: { stroke: '#eceff2' },
        ticks: { stroke: '#999' }, values: spec.x.log ? logTickValues : linearTickValues, labelSize: 22, filter: keepSplits,
        ...(spec.x.log ? { splits: logAxisSplits } : {}) },
      { label: spec.y.label ? '' : null, labelFont: LABEL_FONT, font: FONT, stroke: '#222', grid: { stroke: '#eceff2' },
        ticks: { stroke: '#999' }, values: spec.y.log ? logTickValues : linearTickValues, size: axisSize, labelSize: Y_TITLE_SIZE, filter: keepSplits,
        ...(spec.y.log ? { splits: logAxisSplits } : {}) },
    ],
    series,
    bands,
    legend: { show: spec.legend !== false, live: true },
    hooks: {
      drawAxes: spec.underlay ? [(u) => { const c = u.ctx; c.save(); clip(u, c); spec.underlay(u, c); c.restore(); }] : [],
      draw: [overlayHook(spec, model)],
      ready: [(u) => {
        if (spec.y.label) placeYTitle(u, spec.y.label);
        // series with legend: false keep out of the legend (e.g. band edges)
        const rows = u.root.querySelectorAll('.u-legend .u-series');
        spec.series.forEach((s, k) => { if (s.legend === false && rows[k + 1]) rows[k + 1].style.display = 'none'; });
        if (spec.onClick) {
          u.over.addEventListener('click', () => { if (u.cursor.idx !== null && u.cursor.idx !== undefined) spec.onClick(u.cursor.idx, u); });
          u.over.style.cursor = 'pointer';
        }
      }],
    },
  };
  el.innerHTML = '';
  el.classList.add('plot');
  const u = new uPlot(opts, model.data, el);
  el.uplot = u;  // the instance, for the page tests (axis options, drawn tick labels)
  u.root.dataset.series = String(spec.series.length);
  u.root.dataset.xlabel = spec.x.label || '';
  u.root.dataset.ylabel = spec.y.label || '';
  u.root.dataset.points = String(spec.series.filter((s) => s.kind === 'points').reduce((n, s) => n + s.y.filter(isNum).length, 0));
  if (spec.caption) {
    const c = document.createElement('div');
    c.className = 'caption';
    c.innerHTML = spec.caption;
    el.appendChild(c);
  }
  return u;
}

// n values evenly spaced (or log-spaced) over [a, b].
export function grid(a, b, n, log = false) {
  const out = [];
  for (let i = 0; i < n; i++) {
    const t = i / (n - 1);
    out.push(log ? a * (b / a) ** t : a + (b - a) * t);
  }
  return out;
}
