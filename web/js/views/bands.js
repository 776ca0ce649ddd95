// Shear bands: the probability of a rejected (non-uniform) snapshot against φ per ε (paper Fig. 5b),
// and for one run the 10-stripe velocity profiles with the admissible band around the ideal line,
// accepted and rejected snapshots marked (paper Fig. 3). Every verdict is the daemon's, under the
// analysis options the page sends.
// GET /v1/shear-bands?eps=&L=&filter=&threshold=&window=&<run selection> per ε; GET /v1/runs?phi=&eps=&L=&state=done&<run selection>;
// GET /v1/runs/{id}/acceptance?filter=&threshold=&window=.
import { get, qs } from '../api.js';
import { analysisParams, errorBox, filterText, pendingAt, pointLabel, scrollTable } from '../common.js';
import { esc, fmt, fmtPct, isNum } from '../format.js';
import { MARKERS, PALETTE, makePlot } from '../plots.js';
import { cachedGet, doneRunsAt, runPicker } from '../runs.js';
import { selectionNote, selectionParams } from '../selection.js';

const ACC = '#2b8a3e', REJ = '#c92a2a';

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
    title: 'Shear-band probability against packing fraction (paper Fig. 5b)', width: w, height: Math.round(Math.min(380, w * 0.66)),
    x: { label: 'packing fraction φ', short: 'φ' },
    y: { label: 'shear-band probability', range: [-0.03, 1.03] },
    series,
    hlines: [{ y: 0, color: '#bbb' }, { y: 1, color: '#bbb' }],
    caption: 'Fraction of snapshots rejected by the uniform-shear filter: per shear rate the mean over runs of each run\'s fraction; per φ the shear rates weighted equally, error bars combining the rates\' standard errors across runs (the table gives each rate).',
  });
}

function rateTable(d) {
  if (!d || !d.ok) return '';
  let rows = '';
  for (const p of d.value.points || [])
    for (const r of p.by_shear_rate || [])
      rows += `<tr><td class="num">${p.phi}</td><td class="num">${r.shear_rate}</td><td class="num">${fmtPct(r.probability, r.probability_err)}</td>
        <td class="num">${r.runs}</td><td class="num">${r.accepted}/${r.rejected}</td></tr>`;
  const warnings = (d.value.points || []).flatMap((p) => (p.warnings || []).map((w) => `<li>φ ${esc(p.phi)}: ${esc(w)}</li>`));
  const list = warnings.length ? `<ul class="warnings" id="bands-warnings">${warnings.join('')}</ul>` : '';
  return rows ? scrollTable(`<table class="compact" id="bands-table"><thead><tr><th class="num">φ</th><th class="num">γ̇ (1/τ)</th><th class="num">probability</th>
    <th class="num">runs</th><th class="num">acc./rej.</th></tr></thead><tbody>${rows}</tbody></table>`) + list : '';
}

// The judged snapshots of the daemon's acceptance document, with what the plots draw.
function judgedSnapshots(acc) {
  return (acc.snapshots || []).filter((sn) => sn.judged).map((sn) => ({
    index: sn.index, strain: sn.strain, vy: sn.v_y, rel: sn.deviation, accepted: sn.accepted,
    worst: isNum(sn.max_deviation) ? sn.max_deviation : Infinity,  // null: not finite
  }));
}

const pct = (t) => `${fmt(t * 100, 3)} %`;

function profilePlots(root, ctx, acc, snaps, sel, onSelect) {
  const { mode, threshold, window: useWindow } = acc.filter;
  const { x: xc, ideal_v_y: ideal, scale } = acc.stripes;
  const gd = acc.params.shear_rate, L = acc.params.L;
  const cur = snaps[sel];
  const w = ctx.width > 900 ? Math.floor(ctx.width / 2) - 12 : ctx.width - 10;
  const color = cur.accepted ? ACC : REJ;
  const others = snaps.filter((s) => s !== cur);
  makePlot(root.querySelector('#plot-profile'), {
    title: `Velocity profile, snapshot ${sel + 1} of ${snaps.length} at strain ${fmt(cur.strain, 4)}: ${cur.accepted ? 'accepted' : 'rejected'}`,
    width: w, height: Math.round(Math.min(360, w * 0.62)),
    x: { label: 'gradient direction x (D)', short: 'x', range: [0, L] },
    y: { label: `stripe velocity v_y (D/τ)` },
    series: [
      { label: `ideal γ̇ (x − L/2), γ̇ = ${gd}`, kind: 'line', color: '#111', width: 1.2, x: xc, y: ideal },
      { label: `±${pct(threshold)} (${mode})`, kind: 'line', color: '#777', width: 0.8, dash: [4, 3], x: xc, y: ideal.map((v, k) => v + threshold * scale[k]) },
      { label: 'lower bound', kind: 'line', color: '#777', width: 0.8, dash: [4, 3], legend: false, x: xc, y: ideal.map((v, k) => v - threshold * scale[k]) },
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
    caption: `Centre-of-mass velocity of the 10 stripes (${useWindow ? 'averaged over the steps since the previous snapshot' : 'instantaneous'}). Thin lines: the other ${others.length} snapshots (green accepted, red rejected). Shaded: the band the ${mode} filter admits at the stripe centres.`,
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
    hlines: [{ y: threshold, color: '#333', label: `+${pct(threshold)}` }, { y: -threshold, color: '#333', label: `−${pct(threshold)}` }, { y: 0, color: '#bbb' }],
    caption: mode === 'local' ? 'Values beyond the frame are clipped (the local criterion is strict near the centre, where the ideal velocity vanishes).' : 'Deviations relative to the amplitude γ̇L/2 of the ideal profile.',
  });
  const accd = snaps.filter((s) => s.accepted), rej = snaps.filter((s) => !s.accepted);
  const finiteWorst = (s) => (Number.isFinite(s.worst) && s.worst > 0 ? s.worst : null);
  makePlot(root.querySelector('#plot-worst'), {
    title: 'Largest relative deviation per snapshot (click to select)', width: w, height: Math.round(Math.min(300, w * 0.5)),
    x: { label: 'strain γ̇t', short: 'strain' },
    y: { label: 'max. rel. deviation', log: true },
    series: [
      { label: `accepted (${accd.length})`, kind: 'points', color: ACC, marker: 'square', filled: false, size: 3.5, x: accd.map((s) => s.strain), y: accd.map(finiteWorst),
        highlight: (i, x) => x === cur.strain },
      { label: `rejected (${rej.length})`, kind: 'points', color: REJ, marker: 'cross', size: 3.5, x: rej.map((s) => s.strain), y: rej.map(finiteWorst),
        highlight: (i, x) => x === cur.strain },
    ],
    hlines: [{ y: threshold, color: '#333', dash: [4, 3], label: `threshold ${threshold}` }],
    vlines: [{ x: cur.strain, color: color, dash: [2, 2] }],
    caption: `The largest deviation over the 10 stripes of each snapshot; above ${threshold} the daemon rejects the snapshot as shear-banded.`,
    onClick: (idx, u) => {
      const x = u.data[0][idx];
      const j = snaps.findIndex((s) => s.strain === x);
      if (j >= 0) onSelect(j);
    },
  });
}

// The daemon's verdict on every snapshot of the run, one row each.
function verdictTable(acc) {
  const rows = (acc.snapshots || []).map((sn) => {
    const verdict = !sn.judged ? 'not judged (empty window)' : sn.accepted ? 'accepted' : 'rejected';
    const dev = !sn.judged ? '<span class="na" title="not judged: the snapshot has no (or an empty) window, so there is no deviation">—</span>'
      : isNum(sn.max_deviation) ? fmt(sn.max_deviation, 3) : '∞';
    return `<tr data-index="${sn.index}" data-verdict="${!sn.judged ? 'skipped' : sn.accepted ? 'accepted' : 'rejected'}"${sn.judged ? '' : ' class="muted"'}>
      <td class="num">${sn.index + 1}</td><td class="num">${fmt(sn.strain, 4)}</td><td class="num">${dev}</td><td>${verdict}</td></tr>`;
  }).join('');
  // collapsed: a run may have 150 snapshots
  return `<details id="snap-details"><summary>Verdict on every snapshot (${(acc.snapshots || []).length} rows)</summary>${scrollTable(`<table class="compact" id="snap-table"><thead><tr><th class="num">snapshot</th><th class="num">strain</th>
    <th class="num">max. deviation</th><th>verdict</th></tr></thead><tbody>${rows}</tbody></table>`)}</details>`;
}

export default {
  id: 'bands',
  title: 'Shear bands',
  selector: ['L', 'eps', 'phi', 'filter', 'threshold', 'window'],
  selection: 'shear-bands',
  live: (ctx) => ctx.active && pendingAt(ctx.catalog, { L: ctx.state.L }),
  needsCatalog: (s) => s.L !== undefined,

  async render(el, ctx, isRefresh) {
    const s = ctx.state;
    if (s.L === undefined) { el.innerHTML = '<p class="muted">Loading the run list…</p>'; return; }
    const filterParams = analysisParams(s, { fit: false });
    const runSel = selectionParams(s, 'shear-bands');
    const epsList = ctx.catalog.loaded ? ctx.catalog.epsFor(s.L) : s.eps !== undefined ? [s.eps] : [];
    const [bandRes, runsRes] = await Promise.all([
      Promise.allSettled(epsList.map((eps) => get('shear-bands', { eps, L: s.L, ...filterParams, ...runSel }))),
      s.phi !== undefined && s.eps !== undefined ? doneRunsAt(s, runSel).then((v) => ({ ok: true, v }), (e) => ({ ok: false, e })) : Promise.resolve(null),
    ]);
    const data = bandRes.map((r, i) => ({ eps: epsList[i], ok: r.status === 'fulfilled', value: r.value, error: r.reason }));

    let html = `<h2>Shear bands at L = ${esc(s.L)}</h2>${selectionNote(s, 'shear-bands')}`;
    for (const d of data) if (!d.ok) html += errorBox(d.error, `shear bands at ε = ${d.eps}`);
    const shown = data.find((d) => d.ok);
    if (shown) html += `<p class="muted" id="bands-filter">${filterText(shown.value.filter)}</p>`;
    html += `<div class="plots2"><div id="plot-bands"></div><div><h3 style="margin-top:0">By shear rate at ε = ${esc(s.eps ?? '—')}</h3>${rateTable(data.find((d) => d.eps === s.eps))}</div></div>`;
    html += `<h2>Velocity profiles of one run${s.phi !== undefined ? ` at ${pointLabel(s)}` : ''} (paper Fig. 3)</h2><div id="profile-area"></div>`;
    el.innerHTML = html;
    probabilityPlot(el.querySelector('#plot-bands'), ctx, data);

    const area = el.querySelector('#profile-area');
    if (!runsRes) { area.innerHTML = '<p class="muted">Choose φ and ε above to see the runs.</p>'; return; }
    if (!runsRes.ok) { area.innerHTML = errorBox(runsRes.e, 'runs'); return; }
    const runs = runsRes.v.runs;
    let runId = s.run;
    if (!runId && runs.length) runId = runs[0].id;
    if (!runId) { area.innerHTML = '<p class="muted">No done run at this point yet.</p>'; return; }
    let acc;
    try {
      acc = await cachedGet(`runs/${runId}/acceptance${qs(filterParams)}`);  // a done run's verdicts never change
    } catch (e) {
      area.innerHTML = `<div class="controls">${runPicker(runs, runId)}</div>${errorBox(e, `verdicts on run ${runId}`)}`;
      wirePicker(area, ctx);
      return;
    }
    const f = acc.filter;
    const snaps = judgedSnapshots(acc);
    if (!snaps.length) {
      area.innerHTML = `<div class="controls">${runPicker(runs, runId)}</div><div class="notice">Run ${esc(runId)} has no snapshot the filter could judge.</div>`;
      wirePicker(area, ctx);
      return;
    }
    let sel = isNum(s.snap) ? Math.max(0, Math.min(snaps.length - 1, s.snap)) : snaps.findIndex((x) => !x.accepted);
    if (sel < 0) sel = snaps.length - 1;
    const p = acc.params;
    area.innerHTML = `<div class="controls">${runPicker(runs, runId)}
      <button id="snap-prev">◀</button><input id="snap-slider" type="range" min="0" max="${snaps.length - 1}" value="${sel}" style="width:260px">
      <button id="snap-next">▶</button><span id="snap-label"></span></div>
      <p id="run-verdict" data-filter="${esc(f.mode)}" data-threshold="${esc(f.threshold)}" data-window="${f.window}" data-accepted="${acc.accepted}" data-total="${acc.total}">
      Run <code>${esc(runId)}</code> (γ̇ = ${esc(p.shear_rate)}, seed ${esc(p.seed)}, N = ${esc(acc.N)}):
      <b>${acc.accepted}</b> of ${acc.total} snapshots accepted, ${acc.rejected} rejected${acc.skipped ? `, ${acc.skipped} not judged` : ''}
      (${filterText(f)}; the daemon's verdicts).</p>
      <div class="plots2"><div id="plot-profile"></div><div><div id="plot-rel"></div><div id="plot-worst"></div></div></div>
      ${verdictTable(acc)}`;
    wirePicker(area, ctx);
    const slider = area.querySelector('#snap-slider');
    const draw = (j) => {
      sel = j;
      slider.value = String(j);
      area.querySelector('#snap-label').textContent = `snapshot ${j + 1}/${snaps.length}, strain ${fmt(snaps[j].strain, 4)}`;
      profilePlots(area, ctx, acc, snaps, j, (k) => { ctx.setQuiet({ snap: k }); draw(k); });
    };
    slider.oninput = () => { const j = Number(slider.value); ctx.setQuiet({ snap: j }); draw(j); };
    area.querySelector('#snap-prev').onclick = () => { const j = Math.max(0, sel - 1); ctx.setQuiet({ snap: j }); draw(j); };
    area.querySelector('#snap-next').onclick = () => { const j = Math.min(snaps.length - 1, sel + 1); ctx.setQuiet({ snap: j }); draw(j); };
    draw(sel);
    if (!isRefresh && !s.run) ctx.setQuiet({ run: runId });
  },
};

function wirePicker(area, ctx) {
  const pick = area.querySelector('#run-pick');
  if (pick) pick.onchange = () => ctx.navigate({ run: pick.value, snap: undefined });
}
