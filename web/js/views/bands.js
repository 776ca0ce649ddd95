// Shear bands: the probability of a rejected (non-uniform) snapshot against φ per ε (paper Fig. 4b),
// and for one run the 10-stripe velocity profiles with the ±30 % band around the ideal line, accepted
// and rejected snapshots marked (paper Fig. 2).
// GET /v1/shear-bands?eps=&L=&filter=&window= per ε; GET /v1/runs?phi=&eps=&L=&state=done; GET /v1/runs/{id}/result.
import { get } from '../api.js';
import { analysisParams, errorBox, pendingAt, pointLabel, thresholdOf } from '../common.js';
import { esc, fmt, fmtPct, isNum } from '../format.js';
import { STRIPES, ideal, profileDeviation, stripeCentre } from '../physics.js';
import { MARKERS, PALETTE, makePlot } from '../plots.js';
import { cachedGet, doneRunsAt, runPicker } from '../runs.js';

const ACC = '#2b8a3e', REJ = '#c92a2a';
let THRESHOLD = 0.3;  // the filter threshold (SPEC §3), from the page state

function probabilityPlot(el, ctx, data) {
  const series = [];
  data.forEach((d, i) => {
    if (!d.ok) return;
    const pts = (d.value.points || []).filter((p) => isNum(p.probability));
    series.push({ label: `ε = ${d.eps}`, kind: 'points', color: PALETTE[i % PALETTE.length], marker: MARKERS[i % MARKERS.length], size: 4.5,
      x: pts.map((p) => p.phi), y: pts.map((p) => p.probability), err: pts.map((p) => p.probability_err) });
    if (pts.length > 1) series.push({ label: `ε = ${d.eps}`, kind: 'line', color: PALETTE[i % PALETTE.length], width: 1, dash: [3, 3], legend: false,
      x: pts.map((p) => p.phi), y: pts.map((p) => p.probability) });
  });
  const w = ctx.width > 900 ? Math.floor(ctx.width / 2) - 12 : ctx.width - 10;
  makePlot(el, {
    title: 'Shear-band probability against packing fraction (paper Fig. 4b)', width: w, height: Math.round(Math.min(380, w * 0.66)),
    x: { label: 'packing fraction φ', short: 'φ' },
    y: { label: 'probability of a shear band (fraction of snapshots)', range: [-0.03, 1.03] },
    series,
    hlines: [{ y: 0, color: '#bbb' }, { y: 1, color: '#bbb' }],
    caption: 'Fraction of snapshots rejected by the uniform-shear filter: mean over runs of each run\'s fraction, error bars the standard error across runs; all shear rates pooled.',
  });
}

function rateTable(d) {
  if (!d || !d.ok) return '';
  let rows = '';
  for (const p of d.value.points || [])
    for (const r of p.by_shear_rate || [])
      rows += `<tr><td class="num">${p.phi}</td><td class="num">${r.shear_rate}</td><td class="num">${fmtPct(r.probability, r.probability_err)}</td>
        <td class="num">${r.runs}</td><td class="num">${r.accepted}/${r.rejected}</td></tr>`;
  return rows ? `<table class="compact" id="bands-table"><thead><tr><th class="num">φ</th><th class="num">γ̇ (1/τ)</th><th class="num">probability</th>
    <th class="num">runs</th><th class="num">acc./rej.</th></tr></thead><tbody>${rows}</tbody></table>` : '';
}

// Per snapshot: the profile used by the filter, deviations, verdict.
function analyse(result, mode, useWindow) {
  const p = result.params || {};
  const gd = p.shear_rate, L = p.L;
  const snaps = [];
  (result.snapshots || []).forEach((sn, i) => {
    const vy = useWindow ? sn.window && sn.window.v_y : sn.stripes && sn.stripes.v_y;
    if (!Array.isArray(vy) || vy.length !== STRIPES) return;
    const dev = profileDeviation(vy, gd, L, mode);
    snaps.push({ i, strain: sn.strain, vy, rel: dev.rel, worst: dev.worst, accepted: dev.worst <= THRESHOLD });
  });
  return { gd, L, snaps };
}

function profilePlots(root, ctx, result, an, sel, mode, useWindow, onSelect) {
  const { gd, L, snaps } = an;
  const cur = snaps[sel];
  const w = ctx.width > 900 ? Math.floor(ctx.width / 2) - 12 : ctx.width - 10;
  const xc = Array.from({ length: STRIPES }, (_, k) => stripeCentre(k, L));
  const xl = [0, L / 4, L / 2, (3 * L) / 4, L];
  const band = (x) => (mode === 'local' ? THRESHOLD * Math.abs(ideal(x, gd, L)) : (THRESHOLD * Math.abs(gd) * L) / 2);
  const color = cur.accepted ? ACC : REJ;
  const others = snaps.filter((s) => s !== cur);
  makePlot(root.querySelector('#plot-profile'), {
    title: `Velocity profile, snapshot ${sel + 1} of ${snaps.length} at strain ${fmt(cur.strain, 4)}: ${cur.accepted ? 'accepted' : 'rejected'}`,
    width: w, height: Math.round(Math.min(360, w * 0.62)),
    x: { label: 'gradient direction x (D)', short: 'x', range: [0, L] },
    y: { label: `stripe velocity v_y (D/τ)` },
    series: [
      { label: `ideal γ̇ (x − L/2), γ̇ = ${gd}`, kind: 'line', color: '#111', width: 1.2, x: xl, y: xl.map((x) => ideal(x, gd, L)) },
      { label: `±${THRESHOLD * 100} % (${mode})`, kind: 'line', color: '#777', width: 0.8, dash: [4, 3], x: xl, y: xl.map((x) => ideal(x, gd, L) + band(x)) },
      { label: 'lower bound', kind: 'line', color: '#777', width: 0.8, dash: [4, 3], legend: false, x: xl, y: xl.map((x) => ideal(x, gd, L) - band(x)) },
      { label: `snapshot ${sel + 1} (${cur.accepted ? 'accepted' : 'rejected'})`, kind: 'line', color, width: 2, x: xc, y: cur.vy },
      { label: 'stripes', kind: 'points', color, marker: cur.accepted ? 'square' : 'circle', filled: false, size: 4, legend: false, x: xc, y: cur.vy },
    ],
    bands: [[1, 2, 'rgba(120,120,120,0.12)']],
    underlay: (u, c) => {
      const pr = devicePixelRatio || 1;
      c.lineWidth = 0.8 * pr;
      for (const s of others) {
        c.strokeStyle = s.accepted ? 'rgba(43,138,62,0.4)' : 'rgba(201,42,42,0.4)';
        c.beginPath();
        s.vy.forEach((v, k) => {
          const px = u.valToPos(xc[k], 'x', true), py = u.valToPos(v, 'y', true);
          if (k === 0) c.moveTo(px, py); else c.lineTo(px, py);
        });
        c.stroke();
      }
    },
    caption: `Centre-of-mass velocity of the 10 stripes (${useWindow ? 'averaged over the steps since the previous snapshot' : 'instantaneous'}). Thin lines: the other ${others.length} snapshots (green accepted, red rejected). Shaded: the admissible band of the ${mode} filter.`,
  });
  const relMax = Math.max(0.6, Math.min(2, 1.1 * Math.max(...cur.rel.filter(isNum).map(Math.abs))));
  makePlot(root.querySelector('#plot-rel'), {
    title: 'Relative deviation from the ideal profile', width: w, height: Math.round(Math.min(300, w * 0.5)),
    x: { label: 'gradient direction x (D)', short: 'x', range: [0, L] },
    y: { label: mode === 'local' ? '(v_y − γ̇(x − L/2)) / |γ̇(x − L/2)|' : '(v_y − γ̇(x − L/2)) / (γ̇L/2)', range: [-relMax, relMax] },
    series: [
      { label: `snapshot ${sel + 1}`, kind: 'line', color, width: 1.5, x: xc, y: cur.rel },
      { label: 'stripes', kind: 'points', color, marker: cur.accepted ? 'square' : 'circle', filled: false, size: 4, legend: false, x: xc, y: cur.rel },
    ],
    hlines: [{ y: THRESHOLD, color: '#333', label: `+${THRESHOLD * 100} %` }, { y: -THRESHOLD, color: '#333', label: `−${THRESHOLD * 100} %` }, { y: 0, color: '#bbb' }],
    caption: mode === 'local' ? 'Values beyond the frame are clipped (the local criterion is strict near the centre, where the ideal velocity vanishes).' : 'Deviations relative to the amplitude γ̇L/2 of the ideal profile.',
  });
  const acc = snaps.filter((s) => s.accepted), rej = snaps.filter((s) => !s.accepted);
  const finiteWorst = (s) => (Number.isFinite(s.worst) && s.worst > 0 ? s.worst : null);
  makePlot(root.querySelector('#plot-worst'), {
    title: 'Largest relative deviation per snapshot (click to select)', width: w, height: Math.round(Math.min(300, w * 0.5)),
    x: { label: 'strain γ̇t', short: 'strain' },
    y: { label: 'max. relative deviation', log: true },
    series: [
      { label: `accepted (${acc.length})`, kind: 'points', color: ACC, marker: 'square', filled: false, size: 3.5, x: acc.map((s) => s.strain), y: acc.map(finiteWorst),
        highlight: (i, x) => x === cur.strain },
      { label: `rejected (${rej.length})`, kind: 'points', color: REJ, marker: 'cross', size: 3.5, x: rej.map((s) => s.strain), y: rej.map(finiteWorst),
        highlight: (i, x) => x === cur.strain },
    ],
    hlines: [{ y: THRESHOLD, color: '#333', dash: [4, 3], label: `threshold ${THRESHOLD}` }],
    vlines: [{ x: cur.strain, color: color, dash: [2, 2] }],
    caption: `The largest deviation over the 10 stripes of each snapshot; above ${THRESHOLD} the snapshot is rejected as shear-banded.`,
    onClick: (idx, u) => {
      const x = u.data[0][idx];
      const j = snaps.findIndex((s) => s.strain === x);
      if (j >= 0) onSelect(j);
    },
  });
}

export default {
  id: 'bands',
  title: 'Shear bands',
  selector: ['L', 'eps', 'phi', 'filter', 'threshold', 'window'],
  live: (ctx) => ctx.active && pendingAt(ctx.catalog, { L: ctx.state.L }),
  needsCatalog: (s) => s.L !== undefined,

  async render(el, ctx, isRefresh) {
    const s = ctx.state;
    if (s.L === undefined) { el.innerHTML = '<p class="muted">Loading the run list…</p>'; return; }
    const mode = s.filter === 'amplitude' ? 'amplitude' : 'local';
    THRESHOLD = thresholdOf(s);
    const useWindow = !!s.window;
    const epsList = ctx.catalog.loaded ? ctx.catalog.epsFor(s.L) : s.eps !== undefined ? [s.eps] : [];
    const params = (eps) => ({ eps, L: s.L, ...analysisParams(s, { fit: false }) });
    const [bandRes, runsRes] = await Promise.all([
      Promise.allSettled(epsList.map((eps) => get('shear-bands', params(eps)))),
      s.phi !== undefined && s.eps !== undefined ? doneRunsAt(s).then((v) => ({ ok: true, v }), (e) => ({ ok: false, e })) : Promise.resolve(null),
    ]);
    const data = bandRes.map((r, i) => ({ eps: epsList[i], ok: r.status === 'fulfilled', value: r.value, error: r.reason }));

    let html = `<h2>Shear bands at L = ${esc(s.L)}</h2>`;
    for (const d of data) if (!d.ok) html += errorBox(d.error, `shear bands at ε = ${d.eps}`);
    html += `<div class="plots2"><div id="plot-bands"></div><div><h3 style="margin-top:0">By shear rate at ε = ${esc(s.eps ?? '—')}</h3>${rateTable(data.find((d) => d.eps === s.eps))}</div></div>`;
    html += `<h2>Velocity profiles of one run${s.phi !== undefined ? ` at ${pointLabel(s)}` : ''} (paper Fig. 2)</h2><div id="profile-area"></div>`;
    el.innerHTML = html;
    probabilityPlot(el.querySelector('#plot-bands'), ctx, data);

    const area = el.querySelector('#profile-area');
    if (!runsRes) { area.innerHTML = '<p class="muted">Choose φ and ε above to see the runs.</p>'; return; }
    if (!runsRes.ok) { area.innerHTML = errorBox(runsRes.e, 'runs'); return; }
    const runs = runsRes.v.runs;
    let runId = s.run;
    if (!runId && runs.length) runId = runs[0].id;
    if (!runId) { area.innerHTML = '<p class="muted">No done run at this point yet.</p>'; return; }
    let result;
    try {
      result = await cachedGet(`runs/${runId}/result`);
    } catch (e) {
      area.innerHTML = `<div class="controls">${runPicker(runs, runId)}</div>${errorBox(e, `result of run ${runId}`)}`;
      wirePicker(area, ctx);
      return;
    }
    const an = analyse(result, mode, useWindow);
    if (!an.snaps.length) {
      area.innerHTML = `<div class="controls">${runPicker(runs, runId)}</div><div class="notice">Run ${esc(runId)} has no ${useWindow ? 'window-averaged ' : ''}stripe profiles in its snapshots (profiles${useWindow ? '/window' : ''} off).</div>`;
      wirePicker(area, ctx);
      return;
    }
    let sel = isNum(s.snap) ? Math.max(0, Math.min(an.snaps.length - 1, s.snap)) : an.snaps.findIndex((x) => !x.accepted);
    if (sel < 0) sel = an.snaps.length - 1;
    const nAcc = an.snaps.filter((x) => x.accepted).length;
    const p = result.params || {};
    area.innerHTML = `<div class="controls">${runPicker(runs, runId)}
      <button id="snap-prev">◀</button><input id="snap-slider" type="range" min="0" max="${an.snaps.length - 1}" value="${sel}" style="width:260px">
      <button id="snap-next">▶</button><span id="snap-label"></span></div>
      <p id="run-verdict">Run <code>${esc(runId)}</code> (γ̇ = ${esc(p.shear_rate)}, seed ${esc(p.seed)}, N = ${esc(result.N)}):
      <b>${nAcc}</b> of ${an.snaps.length} snapshots accepted, ${an.snaps.length - nAcc} rejected (${mode} filter, threshold ${THRESHOLD},
      ${useWindow ? 'window-averaged' : 'instantaneous'} profiles; computed in the page with the analysis' rule).</p>
      <div class="plots2"><div id="plot-profile"></div><div><div id="plot-rel"></div><div id="plot-worst"></div></div></div>`;
    wirePicker(area, ctx);
    const slider = area.querySelector('#snap-slider');
    const draw = (j) => {
      sel = j;
      slider.value = String(j);
      area.querySelector('#snap-label').textContent = `snapshot ${j + 1}/${an.snaps.length}, strain ${fmt(an.snaps[j].strain, 4)}`;
      profilePlots(area, ctx, result, an, j, mode, useWindow, (k) => { ctx.setQuiet({ snap: k }); draw(k); });
    };
    slider.oninput = () => { const j = Number(slider.value); ctx.setQuiet({ snap: j }); draw(j); };
    area.querySelector('#snap-prev').onclick = () => { const j = Math.max(0, sel - 1); ctx.setQuiet({ snap: j }); draw(j); };
    area.querySelector('#snap-next').onclick = () => { const j = Math.min(an.snaps.length - 1, sel + 1); ctx.setQuiet({ snap: j }); draw(j); };
    draw(sel);
    if (!isRefresh && !s.run) ctx.setQuiet({ run: runId });
  },
};

function wirePicker(area, ctx) {
  const pick = area.querySelector('#run-pick');
  if (pick) pick.onchange = () => ctx.navigate({ run: pick.value, snap: undefined });
}
