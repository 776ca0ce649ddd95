// Snapshot: a run's final configuration drawn to scale on a canvas (paper Fig. 1): small and large
// disks, capillary bridges as liquid necks, the force network coloured by force (attractive blue,
// repulsive red), Lees-Edwards images across the boundaries.
// GET /v1/runs?phi=&eps=&L=&state=done, GET /v1/runs/{id}, GET /v1/runs/{id}/frame.
import { get } from '../api.js';
import { errorBox, pointLabel } from '../common.js';
import { esc, fmt } from '../format.js';
import { cachedGet, doneRunsAt, runPicker } from '../runs.js';

const SMALL_FILL = '#dfe7ef', LARGE_FILL = '#b9c8d8', DISK_EDGE = '#4a5a6a', BRIDGE = 'rgba(40,150,200,0.55)';

// Force colour: attractive (f < 0) blue shades, repulsive (f > 0) orange to dark red.
function mix(a, b, t) {
  return `rgb(${a.map((v, i) => Math.round(v + (b[i] - v) * t)).join(',')})`;
}
export function forceColor(f, fNeg, fPos) {
  if (f < 0) return mix([150, 185, 235], [20, 60, 170], Math.min(1, -f / (fNeg || 1)));
  return mix([245, 190, 70], [160, 10, 30], Math.min(1, f / (fPos || 1)));
}

function quantile(values, q) {
  if (!values.length) return 0;
  const v = [...values].sort((a, b) => a - b);
  return v[Math.min(v.length - 1, Math.floor(q * (v.length - 1)))];
}

// The image of point (x, y) closest to (x0, y0) under Lees-Edwards boundaries: crossing x = L shifts y by +offset.
function nearestImage(x0, y0, x, y, L, offset) {
  let dx = x - x0, dy = y - y0;
  if (dx > L / 2) { dx -= L; dy -= offset; } else if (dx < -L / 2) { dx += L; dy += offset; }
  dy -= L * Math.round(dy / L);
  return [x0 + dx, y0 + dy];
}

function drawFrame(canvas, frame, opts) {
  const { L, offset } = frame;
  const n = frame.x.length;
  const css = opts.size;
  const pr = window.devicePixelRatio || 1;
  canvas.width = Math.round(css * pr);
  canvas.height = Math.round(css * pr);
  canvas.style.width = `${css}px`;
  canvas.style.height = `${css}px`;
  const c = canvas.getContext('2d');
  c.setTransform(pr, 0, 0, pr, 0, 0);
  c.fillStyle = '#fff';
  c.fillRect(0, 0, css, css);
  const s = css / L;
  const X = (x) => x * s, Y = (y) => css - y * s;
  c.save();
  c.beginPath(); c.rect(0, 0, css, css); c.clip();

  const rSmall = Math.min(...frame.r), rLarge = Math.max(...frame.r);
  const images = (x, y, r) => {
    const out = [];
    for (let ix = -1; ix <= 1; ix++) {
      const xi = x + ix * L;
      if (xi + r < 0 || xi - r > L) continue;
      let yi = y + ix * offset;
      yi -= L * Math.floor(yi / L);
      for (let iy = -1; iy <= 1; iy++) {
        const yy = yi + iy * L;
        if (yy + r < 0 || yy - r > L) continue;
        out.push([xi, yy]);
      }
    }
    return out;
  };
  // a segment from i to the nearest image of j, and from j to the nearest image of i (both halves of a
  // bond that crosses a boundary), drawn with all images of the starting point
  const bond = (i, j) => {
    const segs = [];
    const [xj, yj] = nearestImage(frame.x[i], frame.y[i], frame.x[j], frame.y[j], L, offset);
    segs.push([frame.x[i], frame.y[i], xj, yj]);
    const [xi, yi] = nearestImage(frame.x[j], frame.y[j], frame.x[i], frame.y[i], L, offset);
    if (Math.abs(xi - frame.x[i]) > 1e-9 || Math.abs(yi - frame.y[i]) > 1e-9) segs.push([frame.x[j], frame.y[j], xi, yi]);
    return segs;
  };
  const line = (x1, y1, x2, y2) => { c.moveTo(X(x1), Y(y1)); c.lineTo(X(x2), Y(y2)); };

  // bridges first, under the disks: only the liquid neck in the gap stays visible
  let nBridges = 0;
  if (opts.bridges && frame.bridges) {
    c.strokeStyle = BRIDGE;
    c.lineCap = 'round';
    c.lineWidth = Math.max(1.5, 0.3 * s);
    c.beginPath();
    for (const [i, j] of frame.bridges) { for (const sg of bond(i, j)) line(...sg); nBridges++; }
    c.stroke();
  }
  // disks, with their periodic / Lees-Edwards images
  c.lineWidth = Math.max(0.4, Math.min(1, 0.04 * s));
  c.strokeStyle = DISK_EDGE;
  for (let i = 0; i < n; i++) {
    const r = frame.r[i];
    const large = r > (rSmall + rLarge) / 2;
    c.fillStyle = large ? LARGE_FILL : SMALL_FILL;
    for (const [xi, yi] of opts.images ? images(frame.x[i], frame.y[i], r) : [[frame.x[i], frame.y[i]]]) {
      c.beginPath();
      c.arc(X(xi), Y(yi), r * s, 0, 2 * Math.PI);
      c.fill();
      c.stroke();
    }
  }
  // force network
  let nForces = 0;
  if (opts.forces && frame.forces) {
    c.lineCap = 'round';
    const sorted = [...frame.forces].sort((a, b) => Math.abs(a[2]) - Math.abs(b[2]));  // strong on top
    for (const [i, j, f] of sorted) {
      c.strokeStyle = forceColor(f, opts.fNeg, opts.fPos);
      const t = f < 0 ? Math.min(1, -f / (opts.fNeg || 1)) : Math.min(1, f / (opts.fPos || 1));
      c.lineWidth = Math.min(7, Math.max(0.7, (0.03 + 0.09 * t) * s));
      c.beginPath();
      for (const sg of bond(i, j)) line(...sg);
      c.stroke();
      nForces++;
    }
  }
  c.restore();
  c.strokeStyle = '#222';
  c.lineWidth = 1;
  c.strokeRect(0.5, 0.5, css - 1, css - 1);
  canvas.dataset.disks = String(n);
  canvas.dataset.bridges = String(nBridges);
  canvas.dataset.forces = String(nForces);
}

function drawColorbar(canvas, fMin, fMax, fNeg, fPos, height) {
  const w = 86, pr = window.devicePixelRatio || 1;
  canvas.width = w * pr; canvas.height = height * pr;
  canvas.style.width = `${w}px`; canvas.style.height = `${height}px`;
  const c = canvas.getContext('2d');
  c.setTransform(pr, 0, 0, pr, 0, 0);
  c.clearRect(0, 0, w, height);
  const top = 40, bottom = height - 30, x0 = 8, bw = 16;
  const lo = Math.min(-fNeg, fMin), hi = Math.max(fPos, fMax);
  const yOf = (f) => bottom - ((f - lo) / (hi - lo || 1)) * (bottom - top);
  for (let y = top; y <= bottom; y++) {
    const f = lo + ((bottom - y) / (bottom - top)) * (hi - lo);
    c.fillStyle = forceColor(f, fNeg, fPos);
    c.fillRect(x0, y, bw, 1.5);
  }
  c.strokeStyle = '#333';
  c.strokeRect(x0 + 0.5, top + 0.5, bw, bottom - top);
  c.fillStyle = '#222';
  c.font = '11px system-ui, sans-serif';
  c.textBaseline = 'middle';
  const ticks = [...new Set([lo, 0, hi].map((v) => Number(v.toPrecision(3))))];
  for (const f of ticks) {
    const y = yOf(f);
    c.beginPath(); c.moveTo(x0 + bw, y); c.lineTo(x0 + bw + 4, y); c.stroke();
    c.fillText(fmt(f, 3), x0 + bw + 6, y);
  }
  c.textBaseline = 'alphabetic';
  c.font = 'bold 11px system-ui, sans-serif';
  c.fillText('f_ij (F_c)', 2, 12);
  c.font = '11px system-ui, sans-serif';
  c.fillStyle = '#a01020';
  c.fillText('+ repulsive', 2, 28);
  c.fillStyle = '#143ca8';
  c.fillText('− attractive', 2, height - 10);
}

export default {
  id: 'snapshot',
  title: 'Snapshot',
  selector: ['L', 'eps', 'phi'],
  live: () => false,
  refreshOnChange: false,

  async render(el, ctx) {
    const s = ctx.state;
    if (!s.run && (s.phi === undefined || s.eps === undefined || s.L === undefined)) {
      el.innerHTML = ctx.catalog.loaded ? '<p class="muted">Choose a point (φ, ε, L) above, or open a run from the queue.</p>' : '<p class="muted">Loading the run list…</p>';
      return;
    }
    let runs = [];
    let listError = null;
    if (s.phi !== undefined && s.eps !== undefined && s.L !== undefined) {
      try { runs = (await doneRunsAt(s)).runs; } catch (e) { listError = e; }
    }
    const runId = s.run || (runs[0] && runs[0].id);
    let html = `<h2>Final configuration${s.phi !== undefined ? ` at ${pointLabel(s)}` : ''} (paper Fig. 1)</h2>`;
    if (listError) html += errorBox(listError, 'runs');
    if (!runId) { el.innerHTML = html + '<p class="muted">No done run at this point yet.</p>'; return; }
    html += `<div class="controls">${runPicker(runs, runId)}
      <label><input type="checkbox" id="opt-forces" ${s.forces === '0' ? '' : 'checked'}> force network</label>
      <label><input type="checkbox" id="opt-bridges" ${s.bridges === '0' ? '' : 'checked'}> capillary bridges</label>
      <label><input type="checkbox" id="opt-images" ${s.images === '0' ? '' : 'checked'}> Lees-Edwards images at the edges</label></div>
      <div id="frame-area"></div>`;
    el.innerHTML = html;
    const pick = el.querySelector('#run-pick');
    if (pick) pick.onchange = () => ctx.navigate({ run: pick.value });
    const area = el.querySelector('#frame-area');
    let frame, run;
    try {
      [frame, run] = await Promise.all([cachedGet(`runs/${runId}/frame`), get(`runs/${runId}`)]);
    } catch (e) {
      area.innerHTML = errorBox(e, `frame of run ${runId}`);
      return;
    }
    if (!frame || !Array.isArray(frame.x) || !frame.x.length) { area.innerHTML = errorBox(new Error('the frame holds no disks'), `frame of run ${runId}`); return; }
    const forces = frame.forces || [];
    const fs = forces.map((f) => f[2]);
    const fMin = fs.length ? Math.min(...fs) : -1, fMax = fs.length ? Math.max(...fs) : 1;
    const fNeg = Math.max(1e-12, -Math.min(0, fMin));
    const pos = fs.filter((f) => f > 0);
    const fPos = Math.max(1e-12, pos.length ? quantile(pos, 0.98) : 1);
    const nAttr = fs.filter((f) => f < 0).length;
    const rs = frame.r;
    const rSmall = Math.min(...rs), rLarge = Math.max(...rs);
    const nLarge = rs.filter((r) => r > (rSmall + rLarge) / 2).length;
    const p = run.params || {};
    const size = Math.max(300, Math.min(780, ctx.width - 420, window.innerHeight - 190));
    area.innerHTML = `<div class="snapshot-wrap"><canvas id="colorbar"></canvas><canvas id="snapshot-canvas" class="snapshot"
      aria-label="final configuration of run ${esc(runId)}"></canvas><div class="panel" style="min-width:260px"><div class="kv" id="frame-info">
      <div class="k">run</div><div class="mono">${esc(runId)}</div>
      <div class="k">point</div><div>φ = ${esc(p.phi)}, ε = ${esc(p.eps)}, γ̇ = ${esc(p.shear_rate)}, seed ${esc(p.seed)}</div>
      <div class="k">box</div><div>L = ${fmt(frame.L)} D, Lees-Edwards offset Δ = ${fmt(frame.offset, 4)} D</div>
      <div class="k">disks</div><div>${rs.length}: ${rs.length - nLarge} small (R = ${fmt(rSmall, 3)}), ${nLarge} large (R = ${fmt(rLarge, 3)})</div>
      <div class="k">bridges</div><div>${(frame.bridges || []).length}</div>
      <div class="k">forces</div><div>${forces.length} pairs: ${nAttr} attractive, ${forces.length - nAttr} repulsive</div>
      <div class="k">f range</div><div>${fmt(fMin, 3)} … ${fmt(fMax, 3)} F<sub>c</sub> (colour saturates at ${fmt(fPos, 3)})</div>
      <div class="k">strain</div><div>${fmt(p.strain)} (final frame)</div></div>
      <p class="muted">Drawn to scale: x (gradient) to the right, y (flow) up. Disks crossing an edge are drawn with their
      periodic images; across x = 0 / L the image is shifted by Δ in y. Bridges: blue necks; force lines between centres,
      colour and width by the force f<sub>ij</sub> along the line of centres (negative = attractive, positive = repulsive).</p></div></div>`;
    const canvas = area.querySelector('#snapshot-canvas');
    const redraw = () => {
      const opts = {
        size, fNeg, fPos,
        forces: el.querySelector('#opt-forces').checked,
        bridges: el.querySelector('#opt-bridges').checked,
        images: el.querySelector('#opt-images').checked,
      };
      drawFrame(canvas, frame, opts);
      drawColorbar(area.querySelector('#colorbar'), fMin, fMax, fNeg, fPos, size);
    };
    for (const [id, key] of [['opt-forces', 'forces'], ['opt-bridges', 'bridges'], ['opt-images', 'images']])
      el.querySelector(`#${id}`).onchange = (e) => { ctx.setQuiet({ [key]: e.target.checked ? undefined : '0' }); redraw(); };
    redraw();
    if (!s.run) ctx.setQuiet({ run: runId });
  },
};
