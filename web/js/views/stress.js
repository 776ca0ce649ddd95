// The stress protocol at one point (docs/analysis.md, Stress runs): σ against γ̇ under both controls on the same
// axes — the stress runs' steady γ̇ at each held σ (from rest and after a flowing start; arrested levels drawn
// at γ̇ = 0 and marked), the shear runs' σ_xy(γ̇) and their fit a + b γ̇² — with the thresholds σ_y and
// σ_a^stress bracketed; and γ̇(t) of one stress run with its start-up and arrest times marked.
// GET /v1/stress-flow?phi=&eps=&L=&<run selection>; GET /v1/runs?protocol=stress&phi=&eps=&L=&state=done;
// GET /v1/runs/{id}/result.
// URL keys: phi, eps, pL (the point), run.
import { get } from '../api.js';
import { errorBox, pendingAt, scrollTable } from '../common.js';
import { esc, fmt, fmtBracket, fmtPM, isNum } from '../format.js';
import { COMPONENT_COLORS, grid, makePlot } from '../plots.js';
import { cachedGet } from '../runs.js';
import { selectionNote, selectionParams } from '../selection.js';

const ROUTE = 'stress-flow';
const REST = '#1f77b4', FLOW = '#ff7f0e', ARREST = '#c92a2a', STARTUP = '#2ca02c';
const sameNum = (a, b) => isNum(a) && isNum(b) && a === b;
const pointOf = (s) => ({ phi: s.phi, eps: s.eps, L: s.pL });

// The stress points of the catalog, the one the URL names (if the catalog has it) or the one with most done runs.
function choosePoint(ctx) {
  const points = ctx.catalog.list('stress').sort((a, b) => a.L - b.L || a.eps - b.eps || a.phi - b.phi);
  const s = ctx.state;
  const named = points.find((p) => sameNum(p.phi, s.phi) && sameNum(p.eps, s.eps) && sameNum(p.L, s.pL));
  if (named) return { points, point: named };
  let best = null;
  for (const p of points) if (!best || p.done > best.done) best = p;
  return { points, point: best };
}

function pointPicker(points, point) {
  const opts = points.map((p, i) => `<option value="${i}"${p === point ? ' selected' : ''}>φ = ${p.phi}, ε = ${p.eps}, L = ${p.L} (${p.done} done)</option>`);
  return `<label>point <select id="stress-point">${opts.join('')}</select></label>`;
}

// The levels of a start ('rest' or 'flow') as plot series: flowing levels at their mean γ̇ ± its error,
// arrested levels at γ̇ = 0 (crosses), a level with both drawn both ways.
function levelSeries(levels, name, color, marker) {
  const flowing = levels.filter((l) => l.flowing > 0 && isNum(l.shear_rate));
  const arrested = levels.filter((l) => (l.arrested || []).length > 0);
  const out = [];
  if (flowing.length) out.push({ label: `stress control, ${name}: steady γ̇`, kind: 'points', color, marker, size: 5,
    x: flowing.map((l) => l.shear_rate), y: flowing.map((l) => l.stress), xerr: flowing.map((l) => l.shear_rate_err) });
  if (arrested.length) out.push({ label: `stress control, ${name}: arrested (γ̇ = 0)`, kind: 'points', color: ARREST, marker: 'cross', size: 6,
    x: arrested.map(() => 0), y: arrested.map((l) => l.stress) });
  return out;
}

function flowPlot(el, doc, width) {
  const series = [...levelSeries(doc.from_rest || [], 'from rest', REST, 'circle'), ...levelSeries(doc.after_flow || [], 'after flow', FLOW, 'square')];
  const fit = doc.shear_fit && doc.shear_fit.components ? doc.shear_fit.components.xy : null;
  const rates = [...(doc.from_rest || []), ...(doc.after_flow || [])].map((l) => l.shear_rate).filter(isNum);
  if (fit && (fit.points || []).length) {
    series.push({ label: 'rate control: σ_xy of the shear runs', kind: 'points', color: COMPONENT_COLORS.xy, marker: 'diamond', filled: false, size: 5,
      x: fit.points.map((p) => p.shear_rate), y: fit.points.map((p) => p.mean), err: fit.points.map((p) => p.stderr) });
    rates.push(...fit.points.map((p) => p.shear_rate));
  }
  const gmax = Math.max(0.01, ...rates) * 1.08;
  if (fit && isNum(fit.a) && isNum(fit.b)) {
    const xs = grid(0, gmax, 80);
    series.push({ label: `rate control: fit ${fmt(fit.a, 3)} + ${fmt(fit.b, 3)} γ̇²`, kind: 'line', color: COMPONENT_COLORS.xy, width: 1.5,
      x: xs, y: xs.map((g) => fit.a + fit.b * g * g) });
  }
  const hlines = [];
  const mid = (b) => (b && isNum(b.below) && isNum(b.above) ? (b.below + b.above) / 2 : null);
  if (mid(doc.sigma_y) !== null) hlines.push({ y: mid(doc.sigma_y), color: REST, dash: [5, 4], label: `σ_y ≈ ${fmt(mid(doc.sigma_y), 3)}`, align: 'left' });
  if (mid(doc.sigma_a_stress) !== null) hlines.push({ y: mid(doc.sigma_a_stress), color: FLOW, dash: [2, 3], label: `σ_a^stress ≈ ${fmt(mid(doc.sigma_a_stress), 3)}`, align: 'left' });
  makePlot(el, {
    title: 'Stress against shear rate under both controls', width, height: Math.round(Math.min(400, width * 0.6)),
    x: { label: 'shear rate γ̇ (1/τ)', short: 'γ̇', range: [0, gmax] },
    y: { label: 'shear stress σ (F_c/D)', zero: true },
    series, hlines,
    caption: 'Stress control: the held stress against the steady γ̇ (the mean over the flowing seeds of each run\'s mean γ̇ over [time_skip, time], ± its error across seeds); red crosses: held stresses at which every run or some runs arrested, at γ̇ = 0. ' +
      'Rate control: σ_xy of the shear runs per rate and their fit a + b γ̇² (the Fit document of GET /v1/fits). Dashed: the midpoints of the σ_y and σ_a^stress brackets.',
  });
}

function thresholdsHtml(doc) {
  const kv = (k, v, id) => `<div class="k">${k}</div><div id="${id}">${v}</div>`;
  const fit = doc.shear_fit;
  let html = '<div class="kv" id="stress-thresholds">';
  html += kv('σ<sub>y</sub> (held from rest)', fmtBracket(doc.sigma_y?.below, doc.sigma_y?.above), 'stress-sigma-y');
  html += kv('σ<sub>a</sub><sup>stress</sup> (held after flow)', fmtBracket(doc.sigma_a_stress?.below, doc.sigma_a_stress?.above), 'stress-sigma-a-stress');
  html += kv('σ<sub>y</sub> / σ<sub>a</sub><sup>stress</sup>', isNum(doc.ratio) ? fmt(doc.ratio, 3) : '—', 'stress-ratio');
  html += kv('σ<sub>a</sub> (rate control, a of a + b γ̇²)', fit && isNum(fit.sigma_a) ? fmtPM(fit.sigma_a, fit.sigma_a_err) : '<span class="muted">no shear fit at this point</span>', 'stress-sigma-a');
  html += '</div><p class="muted">Each threshold lies between the highest held stress at which every run arrested and the lowest at which every run flowed (F_c/D).</p>';
  const warnings = doc.warnings || [];
  if (warnings.length) html += `<ul class="warnings" id="stress-warnings">${warnings.map((w) => `<li>${esc(w)}</li>`).join('')}</ul>`;
  return html;
}

function levelTable(doc) {
  const rows = [];
  for (const [start, levels] of [['from rest', doc.from_rest || []], ['after flow', doc.after_flow || []]])
    for (const l of levels)
      rows.push(`<tr data-start="${start}" data-stress="${l.stress}"><td>${start}</td><td class="num">${fmt(l.stress, 4)}</td>
        <td class="num">${l.flowing > 0 ? fmtPM(l.shear_rate, l.shear_rate_err) : '0 (arrested)'}</td><td class="num">${esc(l.flowing)}</td>
        <td>${(l.arrested || []).map((a) => `seed ${esc(a.seed)} at t = ${fmt(a.time, 4)} τ`).join(', ')}</td></tr>`);
  return rows.length ? scrollTable(`<table class="compact" id="stress-levels"><thead><tr><th>start</th><th class="num">held σ (F_c/D)</th>
    <th class="num">steady γ̇ (1/τ)</th><th class="num">flowing</th><th>arrested runs</th></tr></thead><tbody>${rows.join('')}</tbody></table>`) : '';
}

// A stress run's drive as text: "σ = 0.3 held" or "σ 0.4 → 0.02 over 10 τ".
function stressDrive(p) {
  return isNum(p.ramp_time) && p.ramp_time > 0 && isNum(p.stress_start)
    ? `σ ${p.stress_start} → ${p.stress} over ${p.ramp_time} τ` : `σ = ${p.stress} held`;
}

// The done stress runs of the point and the result of the chosen one (the URL's run, else the first), fetched
// before the view replaces its content, so that a refresh swaps the whole view at once.
async function loadRun(ctx, point) {
  const s = ctx.state;
  let runs;
  try {
    const page = await get('runs', { ...selectionParams(s, ROUTE), protocol: 'stress', phi: point.phi, eps: point.eps, L: point.L, state: 'done', limit: 1000 });
    runs = (page.runs || []).sort((a, b) => a.params.stress - b.params.stress || (a.params.ramp_time || 0) - (b.params.ramp_time || 0) || a.params.seed - b.params.seed);
  } catch (e) {
    return { error: errorBox(e, 'stress runs of the point') };
  }
  if (!runs.length) return { runs };
  const runId = runs.some((r) => r.id === s.run) ? s.run : runs[0].id;
  try {
    return { runs, runId, result: await cachedGet(`runs/${runId}/result`) };
  } catch (e) {
    return { runs, runId, error: errorBox(e, `result of run ${runId}`) };
  }
}

function runPanel(area, ctx, loaded, width) {
  const { runs, runId, result: r } = loaded;
  if (!runs) { area.innerHTML = loaded.error; return; }
  if (!runs.length) { area.innerHTML = '<p class="muted">No done stress run at this point.</p>'; return; }
  const picker = `<label>run <select id="stress-run-pick">${runs.map((x) => `<option value="${esc(x.id)}"${x.id === runId ? ' selected' : ''}>${esc(stressDrive(x.params))}, seed ${esc(x.params.seed)} — ${esc(x.id)}</option>`).join('')}</select></label>`;
  if (!r) {
    area.innerHTML = `<div class="controls">${picker}</div>${loaded.error}`;
    area.querySelector('#stress-run-pick').onchange = (e) => ctx.navigate({ run: e.target.value });
    return;
  }
  const snaps = (r.snapshots || []).filter((sn) => isNum(sn.time) && isNum(sn.shear_rate));
  const sm = r.summary || {};
  const arrest = sm.arrest || {}, startup = sm.startup || {};
  const vlines = [];
  if (startup.started && isNum(startup.time)) vlines.push({ x: startup.time, color: STARTUP, dash: [4, 3], label: `start-up t = ${fmt(startup.time, 3)} τ` });
  if (arrest.arrested && isNum(arrest.time)) vlines.push({ x: arrest.time, color: ARREST, label: `arrest t_a = ${fmt(arrest.time, 3)} τ` });
  const marked = [startup.started ? `started at t = ${fmt(startup.time, 4)} τ (σ_target ${fmt(startup.stress, 3)})` : 'never started',
    arrest.arrested ? `arrested at t_a = ${fmt(arrest.time, 4)} τ (σ_target ${fmt(arrest.stress, 3)})` : 'did not arrest'];
  area.innerHTML = `<div class="controls">${picker}</div>
    <p id="stress-run-info" data-run="${esc(runId)}" data-startup="${isNum(startup.time) ? startup.time : ''}" data-arrest="${isNum(arrest.time) ? arrest.time : ''}">
    Run ${esc(runId)}: ${esc(stressDrive(r.params || {}))}, seed ${esc((r.params || {}).seed)}; ${esc(marked.join('; '))}; mean γ̇ ${fmt(sm.shear_rate_mean, 4)} 1/τ, strain ${fmt(sm.strain, 4)}.</p>
    <div id="plot-stress-rate"></div>`;
  area.querySelector('#stress-run-pick').onchange = (e) => ctx.navigate({ run: e.target.value });
  makePlot(area.querySelector('#plot-stress-rate'), {
    title: 'Shear rate against time', width, height: Math.round(Math.min(320, width * 0.5)),
    x: { label: 'time t (τ)', short: 't' },
    y: { label: 'shear rate γ̇ (1/τ)' },
    series: [
      { label: 'γ̇(t)', kind: 'line', color: REST, width: 1.5, x: snaps.map((sn) => sn.time), y: snaps.map((sn) => sn.shear_rate) },
    ],
    hlines: [{ y: 0, color: '#bbb' }],
    vlines,
    caption: 'γ̇(t) of the step ending at each snapshot; green dashed: the start-up time (summary.startup), red: the arrest time t_a (summary.arrest).',
  });
}

export default {
  id: 'stress',
  title: 'Stress control',
  selector: [],
  selection: ROUTE,
  live: (ctx) => ctx.active && pendingAt(ctx.catalog, { protocol: 'stress' }),
  async render(el, ctx) {
    if (!ctx.catalog.loaded) await ctx.catalog.load().catch(() => null);
    const s = ctx.state;
    let html = `<h2>Stress control: σ against γ̇, and γ̇(t) of one run</h2>${selectionNote(s, ROUTE)}`;
    const { points, point } = choosePoint(ctx);
    if (!point) {
      const body = '{"protocol": "stress", "phi": 0.8, "eps": 0.05, "L": 10, "stress": [0.02, 0.3], "time": 60, "time_skip": 20, "seeds": 2}';
      el.innerHTML = `${html}<div class="panel empty" id="stress-empty"><h3 style="margin-top:0">No stress runs yet</h3>
        <p>Submit held stresses (<code>POST /v1/sweeps</code>, or <code>wgclient sweep --protocol stress …</code>):</p>
        <pre>curl -X POST -H 'Content-Type: application/json' -d '${esc(body)}' ${esc(location.origin)}/v1/sweeps</pre></div>`;
      return;
    }
    let doc;
    const run = loadRun(ctx, point);
    try {
      doc = await get(ROUTE, { ...selectionParams(s, ROUTE), phi: point.phi, eps: point.eps, L: point.L });
    } catch (e) {
      el.innerHTML = `${html}<div class="controls">${pointPicker(points, point)}</div>${errorBox(e, `stress flow at φ = ${point.phi}, ε = ${point.eps}, L = ${point.L}`)}`;
      this.wire(el, ctx, points);
      return;
    }
    const loaded = await run;
    const width = ctx.width > 1000 ? Math.floor(ctx.width * 0.62) : ctx.width - 10;
    html += `<div class="controls">${pointPicker(points, point)}</div>
      <div class="grid2"><div id="plot-stress-flow"></div><div class="panel"><h3 style="margin-top:0">Thresholds</h3>${thresholdsHtml(doc)}</div></div>
      <h3>Held stresses</h3>${levelTable(doc) || '<p class="muted">No done stress run at this point yet.</p>'}
      <h2>One stress run</h2><div id="stress-run"></div>`;
    el.innerHTML = html;
    this.wire(el, ctx, points);
    flowPlot(el.querySelector('#plot-stress-flow'), doc, width);
    runPanel(el.querySelector('#stress-run'), ctx, loaded, width);
  },
  wire(el, ctx, points) {
    const pick = el.querySelector('#stress-point');
    if (pick) pick.onchange = () => { const p = points[Number(pick.value)]; ctx.navigate({ phi: p.phi, eps: p.eps, pL: p.L, run: undefined }); };
  },
};
