// Universality of the rupture rate (cosine protocol, paper Fig. 2): ν against φ (one series per ε), against ε
// on a log axis (one series per φ) and against L (one series per (φ, ε)); on each ν_cosine = F_c L/(8ε) from
// the critical force, ν_shear from the shear fits where the store has them and the formula Eq. 2 with
// B = 0.20 and with the fitted B. Beside them the fit of B and a table of the points. For one cosine run of a
// point: its stripe profile v_y with the fitted A cos(2πx/L), and V and F against time with the arrest marked.
// GET /v1/universality (every L) and /v1/universality?L=, each with the run selection; GET /v1/runs?protocol=cosine&phi=&eps=&L=&state=done;
// GET /v1/runs/{id}/result.
// URL keys: L (the L shown; absent: every L), phi, eps, pL (the point of the run panel), run, snap.
import { get } from '../api.js';
import { errorBox, pendingAt, scrollTable } from '../common.js';
import { Footnotes } from '../footnotes.js';
import { FORCE_UNIT, FORCE_UNIT_TEXT, esc, fmt, fmtPM, isNum } from '../format.js';
import { eq2 } from '../eq2.js';
import { PALETTE, grid, makePlot, paddedRange } from '../plots.js';
import { cachedGet, cosineDrive } from '../runs.js';
import { selectionNote, selectionParams } from '../selection.js';

const STRIPES = 10;  // stripes of width L/10 along x (docs/result-format.md)
const MARK_COSINE = 'circle', MARK_SHEAR = 'diamond';
const ARREST = '#c92a2a';

const sameNum = (a, b) => isNum(a) && isNum(b) && a === b;
const uniq = (vs) => [...new Set(vs.filter(isNum))].sort((a, b) => a - b);

// --- the three families of Fig. 2 ---

// One family plot: x is `xKey` of the points, one group per distinct `groupKeys` tuple. Per group ν_cosine
// (filled circles), ν_shear (open diamonds), Eq. 2 at B_paper (solid) and at the fitted B (dashed); Eq. 2 is
// drawn over the whole x axis (js/eq2.js) with B_paper and with the fitted B.
function familyPlot(el, doc, { xKey, xLabel, xShort, log, groupKeys, groupLabel, title, width, caption }) {
  const groups = new Map();
  for (const p of doc.points || []) {
    const key = groupKeys.map((k) => p[k]).join('|');
    if (!groups.has(key)) groups.set(key, []);
    groups.get(key).push(p);
  }
  const keys = [...groups.keys()].sort((a, b) => {
    const pa = groups.get(a)[0], pb = groups.get(b)[0];
    for (const k of groupKeys) if (pa[k] !== pb[k]) return pa[k] - pb[k];
    return 0;
  });
  const compact = keys.length > 1;  // several groups: the legend names the groups, the caption the styles
  const scale = isNum(doc.B) && isNum(doc.B_paper) && doc.B_paper !== 0 ? doc.B / doc.B_paper : null;
  const series = [], include = [];
  const range = paddedRange((doc.points || []).map((p) => p[xKey]), log);
  const xs = grid(range[0], range[1], 121, log);
  keys.forEach((key, i) => {
    const pts = groups.get(key).filter((p) => isNum(p[xKey])).sort((a, b) => a[xKey] - b[xKey]);
    const color = PALETTE[i % PALETTE.length];
    const name = groupLabel(pts[0]);
    const x = pts.map((p) => p[xKey]);
    series.push({ label: compact ? name : `ν_cosine, ${name}`, kind: 'points', color, marker: MARK_COSINE, size: 4.5,
      x, y: pts.map((p) => p.nu_cosine), err: pts.map((p) => p.nu_cosine_err) });
    const shear = pts.filter((p) => isNum(p.nu_shear));
    if (shear.length) series.push({ label: `ν_shear, ${name}`, kind: 'points', color, marker: MARK_SHEAR, filled: false, size: 4.5,
      legend: !compact, x: shear.map((p) => p[xKey]), y: shear.map((p) => p.nu_shear), err: shear.map((p) => p.nu_shear_err) });
    const theory = pts.filter((p) => isNum(p.nu_theory));
    if (theory.length) {
      // Eq. 2 between the points too: the group's fixed φ, ε with x varied over the whole axis
      const curve = (B) => xs.map((v) => eq2(xKey === 'phi' ? v : pts[0].phi, xKey === 'eps' ? v : pts[0].eps, B, doc.phi_rcp));
      include.push(...theory.map((p) => p.nu_theory), ...(scale !== null ? theory.map((p) => p.nu_theory * scale) : []));
      series.push({ label: `Eq. 2 (B = ${fmt(doc.B_paper, 3)}), ${name}`, kind: 'line', color, width: 1.2, legend: !compact, inRange: false,
        x: xs, y: curve(doc.B_paper) });
      if (scale !== null) series.push({ label: `Eq. 2 (B = ${fmt(doc.B, 3)}, fitted), ${name}`, kind: 'line', color, width: 1.2, dash: [5, 4],
        legend: !compact, inRange: false, x: xs, y: curve(doc.B) });
    }
  });
  const styles = 'Filled circles: ν_cosine = F_c L/(8ε) ± its error; open diamonds: ν_shear (the shear fit\'s γ̇ → 0 value) ± its error; ' +
    `solid lines: Eq. 2 with B = ${fmt(doc.B_paper, 3)}; dashed: Eq. 2 with the fitted B${scale === null ? ' (no fit)' : ` = ${fmt(doc.B, 3)}`}.`;
  makePlot(el, {
    title, width, height: Math.round(Math.min(380, width * 0.66)),
    x: { label: xLabel, short: xShort, log, range },
    y: { label: 'rupture rate ν (per disk per unit strain)', zero: true, include },
    series,
    caption: `${styles} ${caption || ''}${series.length ? '' : ' No point has a critical force.'}`,
  });
}

function fitSummary(doc, all) {
  const kv = (k, v, id) => `<div class="k">${k}</div><div${id ? ` id="${id}"` : ''}>${v}</div>`;
  const where = doc.L === null || doc.L === undefined ? 'every L' : `L = ${esc(doc.L)}`;
  let html = '<div class="kv" id="uni-fit">';
  html += kv(`B fitted (${where})`, isNum(doc.B)
    ? `<b>${fmtPM(doc.B, doc.B_err_scaled)}</b> <span class="muted" id="uni-B-err-shown">(error ${esc(doc.B_err_shown)}; statistical ${fmt(doc.B_err, 2)})</span>`
    : '<span class="muted">no fit (no sustained point with an error on ν_cosine)</span>', 'uni-B');
  html += kv('B of the paper', fmtPM(doc.B_paper, doc.B_paper_err), 'uni-B-paper');
  html += kv('χ²/dof', fmt(doc.chi2_dof, 3), 'uni-chi2');
  html += kv('points used', `${esc(doc.points_used ?? 0)} of ${(doc.points || []).length}`, 'uni-used');
  if (all !== doc && isNum(all.B)) html += kv('B fitted (every L)', `${fmtPM(all.B, all.B_err_scaled)} (error ${esc(all.B_err_shown)})`);
  html += '</div>';
  html += `<p class="muted">B by weighted least squares of ν_cosine = B g(φ, ε), g = −√(φ/(φ_rcp − φ)) ln(4ε/3)${isNum(doc.phi_rcp) ? ` with φ_rcp = ${doc.phi_rcp}` : ''}, weights 1/σ²(ν_cosine), over the points of the sustained reading only (docs/analysis.md).</p>`;
  const warnings = doc.warnings || [];
  if (warnings.length) html += `<ul class="warnings" id="uni-warnings">${warnings.map((w) => `<li>${esc(w)}</li>`).join('')}</ul>`;
  return html;
}

const pointId = (p) => `${p.phi}|${p.eps}|${p.L}`;

// Why a number of a point is null, from the point's warnings (docs/analysis.md: "nu_shear: …", "nu_theory: …",
// "… F_c is not determined", "… no ratio").
function pointReasons(p) {
  const w = p.warnings || [];
  const find = (re) => w.find((x) => re.test(x)) || null;
  const F_c = find(/F_c is not determined/);
  const nuShear = find(/^nu_shear/);
  return { F_c, nuTheory: find(/^nu_theory/), nuShear, ratio: F_c || find(/no ratio/) || nuShear };
}

// The sustained bracket F_low – F_high, each bound "—" with why it is missing.
function sustainedCell(b, notes) {
  const lo = b?.F_low, hi = b?.F_high;
  if (!isNum(lo) && !isNum(hi)) return notes.dash('—', 'held bracket: no run held at a fixed force after a flowing start at this point');
  const bound = (v, why) => (isNum(v) ? fmt(v, 3) : notes.dash('—', why));
  return `${bound(lo, 'F_low: no held force at which a run arrested')} – ${bound(hi, 'F_high: no held force above F_low at which no run arrested')}`;
}

function pointTable(doc, chosen, notes) {
  const rows = (doc.points || []).map((p) => {
    const why = pointReasons(p);
    const sel = chosen && pointId(p) === pointId(chosen);
    const warnings = (p.warnings || []).map((w) => `<li>${esc(w)}</li>`).join('');
    return `<tr data-phi="${p.phi}" data-eps="${p.eps}" data-l="${p.L}"${sel ? ' class="sel"' : ''} style="cursor:pointer" title="show the runs of this point">
      <td class="num">${p.phi}</td><td class="num">${p.eps}</td><td class="num">${p.L}</td>
      <td class="num">${notes.dash(fmtPM(p.F_c, p.F_c_err), why.F_c)}</td><td data-col="reading">${esc(p.reading)}</td>
      <td class="num" data-col="sustained">${sustainedCell(p.sustained, notes)}</td>
      <td class="num" data-col="F_c_ramp">${isNum(p.F_c_ramp) ? fmtPM(p.F_c_ramp, p.F_c_ramp_err) : notes.dash('—', 'F_c ramp: no decreasing ramp arrested at this point')}${isNum(p.F_c_ramp_rate) ? ` <span class="sub-line muted">at ${fmt(p.F_c_ramp_rate, 3)} ${FORCE_UNIT}/τ</span>` : ''}</td>
      <td class="num">${notes.dash(fmtPM(p.nu_cosine, p.nu_cosine_err), why.F_c)}</td>
      <td class="num" data-col="nu_theory">${notes.dash(fmt(p.nu_theory, 4), why.nuTheory)}</td><td class="num" data-col="nu_shear">${notes.dash(fmtPM(p.nu_shear, p.nu_shear_err), why.nuShear)}</td>
      <td class="num" data-col="ratio">${notes.dash(fmtPM(p.ratio, p.ratio_err), why.ratio)}</td><td class="num">${isNum(p.runs_used) ? esc(p.runs_used) : notes.dash('—', 'runs used: the document gives no count')}${p.runs && isNum(p.runs.total) ? ` of ${p.runs.total}` : ''}</td>
      <td class="wrap long" data-col="warnings">${warnings ? `<ul class="warnings">${warnings}</ul>` : ''}</td></tr>`;
  }).join('');
  return rows
    ? scrollTable(`<table class="compact fit" id="uni-table"><thead><tr><th class="num">φ</th><th class="num">ε</th><th class="num">L (D)</th>
      <th class="num">F<sub>c</sub> (${FORCE_UNIT})</th><th title="sustained: from runs held after a flowing start; ramp: a quick estimate from the slowest ramp, not fitted for B">reading</th>
      <th class="num" title="the largest force held after a flowing start at which a run arrested – the smallest above it at which every run kept flowing">held bracket</th>
      <th class="num" title="the slowest decreasing ramp's arrest force: a quick estimate, and its ramp rate">F<sub>c</sub> ramp (${FORCE_UNIT})</th><th class="num">ν<sub>cosine</sub></th><th class="num">ν theory</th>
      <th class="num">ν<sub>shear</sub></th><th class="num">ν<sub>cosine</sub>/ν<sub>shear</sub></th><th class="num" title="runs of the reading (held runs, or the ramp's arrested runs), of the point's runs">runs</th><th>warnings</th></tr></thead>
      <tbody>${rows}</tbody></table>`) + notes.html()
    : '';
}

// How to submit cosine runs, for a store without a critical force.
function noPointsHtml(ctx) {
  const origin = esc(location.origin);
  const pending = ctx.catalog.loaded ? ctx.catalog.list('cosine').reduce((n, p) => n + (p.queued || 0) + (p.running || 0), 0) : 0;
  const body = '{"protocol": "cosine", "phi": [0.70, 0.78], "eps": [0.05], "L": 18, "force_start": 0.1, "force_amplitude": 0, "ramp_time": 2000, "time": 2000, "seeds": 4}';
  return `<div class="panel empty" id="uni-empty">
  <h3 style="margin-top:0">No cosine point has a critical force yet</h3>
  ${pending ? `<div class="notice">${pending} cosine runs are queued or running; the view refreshes as they finish.</div>` : ''}
  <p>The critical force F<sub>c</sub> of a point (φ, ε, L) is bracketed by cosine runs held at a fixed force after a flowing
  start (<code>--force-start</code> above F<sub>c</sub>, a short <code>--ramp-time</code>, a hold at least as long): the largest
  force at which one arrested and the smallest above it at which all kept flowing. Decreasing ramps give a quick, lower
  estimate. Ramp runs, for a first look:</p>
  <pre>wgclient sweep --protocol cosine --phi 0.70,0.78 --eps 0.05 --L 18 --force-start 0.1 --force-amplitude 0 --ramp-time 2000 --time 2000 --seeds 4</pre>
  <p>or</p>
  <pre>curl -sS -X POST ${origin}/v1/sweeps -H 'Content-Type: application/json' -d '${esc(body)}'</pre>
</div>`;
}

// --- one cosine run ---

// Stripe centres x_k = (k + ½) L/10 (docs/result-format.md).
const stripeCentres = (L) => Array.from({ length: STRIPES }, (_, k) => ((k + 0.5) * L) / STRIPES);

// Least-squares amplitude A of A cos(2πx/L) through the stripe velocities (one parameter, no offset: the
// total momentum of a cosine run is zero): A = Σ v_k c_k / Σ c_k², c_k = cos(2π x_k/L).
export function cosineAmplitude(vy, L) {
  const xs = stripeCentres(L);
  let num = 0, den = 0;
  xs.forEach((x, k) => {
    if (!isNum(vy[k])) return;
    const c = Math.cos((2 * Math.PI * x) / L);
    num += vy[k] * c;
    den += c * c;
  });
  return den > 0 ? num / den : null;
}

// The profile of a snapshot: the window mean where the snapshot has a window, else the instantaneous one.
function profileOf(sn) {
  if (sn.window && Array.isArray(sn.window.v_y)) return { vy: sn.window.v_y, windowed: true };
  if (sn.stripes && Array.isArray(sn.stripes.v_y)) return { vy: sn.stripes.v_y, windowed: false };
  return null;
}

function runPicker(runs, current, used) {
  const opts = runs.map((r) => `<option value="${esc(r.id)}"${r.id === current ? ' selected' : ''}>${esc(cosineDrive(r.params))}, seed ${esc(r.params.seed)}${used.has(r.id) ? ' (in F_c)' : ''} — ${esc(r.id)}</option>`);
  if (current && !runs.some((r) => r.id === current)) opts.unshift(`<option value="${esc(current)}" selected>${esc(current)}</option>`);
  return `<label>run <select id="uni-run-pick">${opts.join('')}</select></label>`;
}

function arrestText(a) {
  if (!a) return '—';
  if (!a.arrested) return 'did not arrest';
  return `arrested at t<sub>a</sub> = ${fmt(a.time, 4)} τ, F(t<sub>a</sub>) = ${fmt(a.force, 4)} ${FORCE_UNIT}`;
}

function runInfo(id, r) {
  const p = r.params || {}, sm = r.summary || {};
  const a = sm.arrest || {};
  return `<p id="run-info" data-arrested="${a.arrested === true}">Run <code>${esc(id)}</code> (${esc(cosineDrive(p))}, seed ${esc(p.seed)},
    N = ${esc(r.N)}, time ${esc(p.time)} τ from ${esc(p.time_skip)} τ, arrest window ${esc(p.arrest_window)} τ):
    <span id="run-arrest">${arrestText(a)}</span>; V<sub>mean</sub> = <span id="run-V-mean">${fmt(sm.V_mean, 4)}</span> D/τ,
    ν<sub>flow</sub> = ${fmt(sm.nu_flow, 4)}, ${esc(sm.ruptures ?? '—')} ruptures (${fmt(sm.rupture_rate, 4)} per τ).</p>`;
}

function profilePlot(el, ctx, r, k, w) {
  const L = r.params.L;
  const sn = r.snapshots[k];
  const prof = profileOf(sn);
  const xs = stripeCentres(L);
  const A = prof ? cosineAmplitude(prof.vy, L) : null;
  const fine = grid(0, L, 101);
  const series = [];
  if (prof) series.push({ label: prof.windowed ? 'v_y, window mean' : 'v_y, instantaneous', kind: 'points', color: '#1f77b4', marker: 'square', size: 4, x: xs, y: prof.vy });
  if (isNum(A)) series.push({ label: `A cos(2πx/L), A = ${fmt(A, 4)}`, kind: 'line', color: '#111', width: 1.4, x: fine, y: fine.map((x) => A * Math.cos((2 * Math.PI * x) / L)) });
  makePlot(el, {
    title: `Stripe profile, snapshot ${k + 1} of ${r.snapshots.length} at t = ${fmt(sn.time, 4)} τ (F = ${fmt(sn.force, 4)})`,
    width: w, height: Math.round(Math.min(340, w * 0.6)),
    x: { label: 'x (D)', short: 'x', range: [0, L] },
    y: { label: 'stripe velocity v_y (D/τ)' },
    series,
    hlines: [{ y: 0, color: '#bbb' }],
    caption: `Centre-of-mass v_y of the ${STRIPES} stripes (${prof && prof.windowed ? 'averaged over the steps since the previous snapshot' : 'instantaneous: this snapshot has no window'}); ` +
      'line: the least-squares fit A cos(2πx/L) through them (the field drives v_y ∝ cos(2πx/L)).',
  });
  return A;
}

function timePlots(el, r, k, w, onSelect) {
  const snaps = r.snapshots;
  const t = snaps.map((s) => s.time);
  const a = (r.summary || {}).arrest || {};
  const sm = r.summary || {};
  const arrestLine = a.arrested && isNum(a.time) ? [{ x: a.time, color: ARREST, dash: [4, 3], label: `arrest t_a = ${fmt(a.time, 4)}` }] : [];
  const cur = [{ x: t[k], color: '#888', dash: [2, 2] }];
  const win = snaps.filter((s) => s.window && isNum(s.window.V));
  const h = Math.round(Math.min(260, w * 0.45));
  el.innerHTML = '<div id="plot-V"></div><div id="plot-F"></div>';
  const forceLine = a.arrested && isNum(a.force) ? [{ y: a.force, color: ARREST, dash: [4, 3], label: `F(t_a) = ${fmt(a.force, 4)}` }] : [];
  el.dataset.arrestTime = arrestLine.length ? String(arrestLine[0].x) : '';  // the arrest as marked, for the tests
  el.dataset.arrestForce = forceLine.length ? String(forceLine[0].y) : '';
  const select = (idx, u) => {
    const x = u.data[0][idx];
    const j = t.findIndex((v) => v === x);
    if (j >= 0) onSelect(j);
  };
  makePlot(el.querySelector('#plot-V'), {
    title: 'Flow amplitude V against time (click to select a snapshot)', width: w, height: h,
    x: { label: 'time t (τ)', short: 't' },
    y: { label: 'V (D/τ)' },
    series: [
      { label: 'V', kind: 'line', color: '#1f77b4', width: 1.5, x: t, y: snaps.map((s) => s.V) },
      { label: 'window mean of V', kind: 'points', color: '#1f77b4', marker: 'square', filled: false, size: 3.5, x: win.map((s) => s.time), y: win.map((s) => s.window.V) },
    ],
    hlines: [{ y: 0, color: '#bbb' }, ...(isNum(sm.V_mean) ? [{ y: sm.V_mean, color: '#555', dash: [5, 4], label: `V_mean = ${fmt(sm.V_mean, 3)}`, align: 'left' }] : [])],
    vlines: [...arrestLine, ...cur],
    caption: 'V = (2/N) Σ v_y,i cos(2πx_i/L) at each snapshot; squares: its mean over the steps since the previous snapshot; dashed: V_mean over [time_skip, time].',
    onClick: select,
  });
  makePlot(el.querySelector('#plot-F'), {
    title: 'Field force F against time', width: w, height: h,
    x: { label: 'time t (τ)', short: 't' },
    y: { label: `F (${FORCE_UNIT_TEXT})`, zero: true },
    series: [{ label: 'F(t)', kind: 'line', color: '#2ca02c', width: 1.5, x: t, y: snaps.map((s) => s.force) }],
    hlines: forceLine,
    vlines: [...arrestLine, ...cur],
    caption: `${a.arrested ? 'Red: the arrest time t_a and the force F(t_a) then' : 'The run did not arrest'} (summary.arrest; the criterion is in docs/engine.md, Protocols).`,
    onClick: select,
  });
}

// The point's F_c per ramp rate and its fixed-force runs, as the critical-force document lists them.
function rampsHtml(p) {
  const items = (p.ramps || []).map((r) => `<li>ramp at ${fmt(r.rate, 3)} ${FORCE_UNIT}/τ: F<sub>c</sub> ramp = ${fmtPM(r.F_c, r.F_c_err)}
    (${esc(r.arrested)} of ${esc(r.runs)} runs arrested)</li>`);
  for (const f of p.fixed_force || [])
    items.push(`<li>fixed F = ${fmt(f.force, 4)}${f.start ? ` from ${f.start === 'ramp' ? 'a ramp' : esc(f.start)}` : ''}: V<sub>mean</sub> = ${fmtPM(f.V_mean, f.V_mean_err)} D/τ (${esc(f.arrested)} of ${esc(f.runs)} runs arrested)</li>`);
  return items.length ? `<ul id="point-ramps">${items.join('')}</ul>` : '';
}

// Done cosine runs of a point, ordered by ramp, force and seed.
async function cosineRunsAt(p, sel) {
  const page = await get('runs', { ...sel, protocol: 'cosine', phi: p.phi, eps: p.eps, L: p.L, state: 'done', limit: 1000 });
  const runs = page.runs || [];
  const n = (v) => (isNum(v) ? v : -1);
  runs.sort((a, b) => n(a.params.ramp_time) - n(b.params.ramp_time) || n(b.params.force_start) - n(a.params.force_start) ||
    n(a.params.force_amplitude) - n(b.params.force_amplitude) || a.params.seed - b.params.seed);
  return runs;
}

async function runPanel(area, ctx, point, isRefresh) {
  const s = ctx.state;
  let runs;
  try {
    runs = await cosineRunsAt(point, selectionParams(s, 'universality'));
  } catch (e) {
    area.innerHTML = errorBox(e, `cosine runs at φ = ${point.phi}, ε = ${point.eps}, L = ${point.L}`);
    return;
  }
  const used = new Set(point.run_ids || []);  // the runs averaged into F_c
  let runId = s.run;
  if (!runId && runs.length) runId = (runs.find((r) => used.has(r.id)) || runs[0]).id;
  const head = rampsHtml(point);
  if (!runId) { area.innerHTML = `${head}<p class="muted">No done cosine run at this point.</p>`; return; }
  const wire = () => {
    const pick = area.querySelector('#uni-run-pick');
    if (pick) pick.onchange = () => ctx.navigate({ run: pick.value, snap: undefined });
  };
  let r;
  try {
    r = await cachedGet(`runs/${runId}/result`);  // a done run's result never changes
  } catch (e) {
    area.innerHTML = `${head}<div class="controls">${runPicker(runs, runId, used)}</div>${errorBox(e, `result of run ${runId}`)}`;
    wire();
    return;
  }
  const snaps = r.snapshots || [];
  if (r.status !== 'ok' || !snaps.length || !r.params) {
    area.innerHTML = `${head}<div class="controls">${runPicker(runs, runId, used)}</div><div class="notice">Run ${esc(runId)} has ${r.status !== 'ok' ? `status ${esc(r.status)}: ${esc(r.error || '')}` : 'no snapshots'}.</div>`;
    wire();
    return;
  }
  const first = snaps.findIndex((sn) => sn.window);
  let sel = isNum(s.snap) ? Math.max(0, Math.min(snaps.length - 1, s.snap)) : Math.max(0, first);
  area.innerHTML = `${head}<div class="controls">${runPicker(runs, runId, used)}
    <button id="uni-snap-prev">◀</button><input id="uni-snap-slider" type="range" min="0" max="${snaps.length - 1}" value="${sel}" style="width:260px">
    <button id="uni-snap-next">▶</button><span id="uni-snap-label"></span></div>
    ${runInfo(runId, r)}
    <div class="plots2"><div><div id="plot-profile"></div><p id="profile-A"></p></div><div id="plot-vf"></div></div>`;
  wire();
  const w = ctx.width > 900 ? Math.floor(ctx.width / 2) - 12 : ctx.width - 10;
  const slider = area.querySelector('#uni-snap-slider');
  const draw = (j) => {
    sel = j;
    slider.value = String(j);
    area.querySelector('#uni-snap-label').textContent = `snapshot ${j + 1}/${snaps.length}, t = ${fmt(snaps[j].time, 4)} τ`;
    const A = profilePlot(area.querySelector('#plot-profile'), ctx, r, j, w);
    const pA = area.querySelector('#profile-A');
    pA.dataset.amplitude = isNum(A) ? String(A) : '';
    pA.innerHTML = `A = <b>${fmt(A, 4)}</b> D/τ (least squares of the ${STRIPES} stripes); V = ${fmt(snaps[j].V, 4)} D/τ at this snapshot` +
      (snaps[j].window && isNum(snaps[j].window.V) ? `, ${fmt(snaps[j].window.V, 4)} D/τ over its window` : '') + '.';
    timePlots(area.querySelector('#plot-vf'), r, j, w, (k) => { ctx.setQuiet({ snap: k }); draw(k); });
  };
  slider.oninput = () => { const j = Number(slider.value); ctx.setQuiet({ snap: j }); draw(j); };
  area.querySelector('#uni-snap-prev').onclick = () => { const j = Math.max(0, sel - 1); ctx.setQuiet({ snap: j }); draw(j); };
  area.querySelector('#uni-snap-next').onclick = () => { const j = Math.min(snaps.length - 1, sel + 1); ctx.setQuiet({ snap: j }); draw(j); };
  draw(sel);
  if (!isRefresh && !s.run) ctx.setQuiet({ phi: point.phi, eps: point.eps, pL: point.L, run: runId });
}

export default {
  id: 'universality',
  title: 'Universality',
  selector: [],
  selection: 'universality',
  live: (ctx) => ctx.active && pendingAt(ctx.catalog, { protocol: 'cosine' }),

  async render(el, ctx, isRefresh) {
    const s = ctx.state;
    const sel = selectionParams(s, 'universality');
    const [allRes, selRes] = await Promise.allSettled([
      get('universality', sel),
      s.L !== undefined ? get('universality', { ...sel, L: s.L }) : Promise.resolve(null),
    ]);
    let html = `<h2>Universality of the rupture rate: the cosine protocol (paper Fig. 2)</h2>${selectionNote(s, 'universality')}`;
    if (allRes.status === 'rejected') {
      const e = allRes.reason;
      el.innerHTML = html + errorBox(e, 'universality') + (e.status === 404
        ? '<div class="notice" id="uni-missing">This daemon has no <code>GET /v1/universality</code>: it predates the cosine protocol.</div>' : '');
      return;
    }
    const all = allRes.value;
    const Ls = uniq((all.points || []).map((p) => p.L));
    const Lopts = ['<option value="">all</option>', ...uniq([...Ls, ...(s.L !== undefined ? [s.L] : [])])
      .map((L) => `<option value="${L}"${sameNum(L, s.L) ? ' selected' : ''}>${L}</option>`)];
    html += `<div class="controls"><label>L <select id="uni-L">${Lopts.join('')}</select></label>
      <span class="muted">${Ls.length ? `Ls with a critical force: ${Ls.join(', ')}` : ''}</span></div>`;
    if (selRes.status === 'rejected') {
      el.innerHTML = html + errorBox(selRes.reason, `universality at L = ${s.L}`);
      wireL(el, ctx);
      return;
    }
    const doc = selRes.value || all;
    if (!(all.points || []).length) {
      el.innerHTML = html + noPointsHtml(ctx);
      wireL(el, ctx);
      return;
    }
    const points = doc.points || [];
    const chosen = points.find((p) => sameNum(p.phi, s.phi) && sameNum(p.eps, s.eps) && sameNum(p.L, s.pL)) || points[0] || null;
    html += `<div class="grid2"><div><div class="plots2"><div id="plot-nu-phi"></div><div id="plot-nu-eps"></div></div><div id="plot-nu-L"></div></div>
      <div class="panel"><h3 style="margin-top:0">Fit of B</h3>${fitSummary(doc, all)}</div></div>
      <h3>Points (click one for its runs)</h3>${pointTable(doc, chosen, new Footnotes('uni-notes')) || `<p class="muted">No point with a critical force at L = ${esc(s.L)}.</p>`}
      <h2 id="uni-run-title">One cosine run${chosen ? ` at φ = ${chosen.phi}, ε = ${chosen.eps}, L = ${chosen.L}` : ''}</h2><div id="uni-run"></div>`;
    el.innerHTML = html;
    wireL(el, ctx);
    el.querySelectorAll('#uni-table tbody tr').forEach((tr) => {
      tr.onclick = () => ctx.navigate({ phi: Number(tr.dataset.phi), eps: Number(tr.dataset.eps), pL: Number(tr.dataset.l), run: undefined, snap: undefined });
    });

    const plotsW = Math.max(360, ctx.width - 460);
    const w = plotsW > 900 ? Math.floor(plotsW / 2) - 12 : plotsW - 10;
    const several = uniq(points.map((p) => p.L)).length > 1;
    const withL = (p, label) => (several ? `${label}, L = ${p.L}` : label);
    familyPlot(el.querySelector('#plot-nu-phi'), doc, {
      xKey: 'phi', xLabel: 'packing fraction φ', xShort: 'φ', groupKeys: several ? ['eps', 'L'] : ['eps'],
      groupLabel: (p) => withL(p, `ε = ${p.eps}`), title: 'ν against φ', width: w,
    });
    familyPlot(el.querySelector('#plot-nu-eps'), doc, {
      xKey: 'eps', xLabel: 'capillary energy ε (F_c D)', xShort: 'ε', log: true, groupKeys: several ? ['phi', 'L'] : ['phi'],
      groupLabel: (p) => withL(p, `φ = ${p.phi}`), title: 'ν against ε', width: w,
    });
    familyPlot(el.querySelector('#plot-nu-L'), all, {
      xKey: 'L', xLabel: 'box size L (D)', xShort: 'L', groupKeys: ['phi', 'eps'],
      groupLabel: (p) => `φ = ${p.phi}, ε = ${p.eps}`, title: 'ν against L (every L)', width: plotsW - 10,
      caption: 'This plot shows every L, with the B fitted to every L.',
    });
    if (chosen) await runPanel(el.querySelector('#uni-run'), ctx, chosen, isRefresh);
    else el.querySelector('#uni-run').innerHTML = '<p class="muted">Choose a point in the table.</p>';
  },
};

function wireL(el, ctx) {
  const sel = el.querySelector('#uni-L');
  if (sel) sel.onchange = () => ctx.navigate({ L: sel.value === '' ? undefined : Number(sel.value), phi: undefined, eps: undefined, pL: undefined, run: undefined, snap: undefined });
}
