// Flow curves of one (phi, eps, L): σ_xx, σ_yy, σ_xy against γ̇ with error bars and the fitted
// a + b γ̇² curves; the same as σ − a on log-log axes (paper Fig. 4); the fit table beside.
// A fit that cannot be made shows its reason and the runs' own mean stresses (GET /v1/export?per=run). At the
// paper's point the paper's fits are drawn too (js/paper.js).
// GET /v1/fits?phi=&eps=&L=&filter=&window=&[mix_options=true]&<run selection>; GET /v1/runs (the option sets of
// the point's runs, when the fit does not name them).
import { get, getLines, qs } from '../api.js';
import { analysisParams, errorBox, filterText, pendingAt, pointLabel, scrollTable } from '../common.js';
import { Footnotes } from '../footnotes.js';
import { esc, fmt, fmtPM, fmtPct, isNum } from '../format.js';
import { optionSetPicker, optionsOfButton, setsFromFit, setsFromRuns } from '../option_sets.js';
import { paperFlowFit } from '../paper.js';
import { COMPONENT_COLORS, grid, makePlot } from '../plots.js';
import { SELECTION_NAMES, selectionNote, selectionOf, selectionParams, selectionPatch } from '../selection.js';

const SHOWN = ['xx', 'yy', 'xy'];
const MARK = { xx: 'plus', yy: 'cross', xy: 'star', yx: 'circle' };
const NAME = { xx: 'σ_xx', yy: 'σ_yy', xy: 'σ_xy', yx: 'σ_yx' };

// The fit's query: the point, the analysis options, and mix_options=true when the URL asks to pool every
// set of protocol options (`mix=1`; else the daemon takes the set with the most runs).
export const mixesOptions = (s) => s.mix === '1' || s.mix === 'true';

export function fitParams(s) {
  return { phi: s.phi, eps: s.eps, L: s.L, ...analysisParams(s), ...(mixesOptions(s) ? { mix_options: 'true' } : {}) };
}

export function missingNote(fit) {
  const m = fit && fit.missing;
  if (!m || !m.total) return '';
  return `<div class="notice" id="missing-note">${m.running} running and ${m.queued} queued runs at this point are not in the fit yet; the page refreshes as they finish.</div>`;
}

// The daemon's flags on a Herschel–Bulkley fit (docs/analysis.md: flagged, never "fixed", when n < 1 or a < 0,
// the failure of paper §III.C, or with no degree of freedom), as short reasons.
const HB_FLAGS = {
  n_below_1: 'n < 1',
  negative_offset: 'a < 0',
  no_degrees_of_freedom: 'no degree of freedom: 3 rates for 3 parameters',
};

// The HB exponent of a component: n ± its error; "flagged" with the daemon's reasons instead of a number when
// the fit is flagged or did not converge (a degenerate n such as 10⁻⁴ means nothing); "—" with the reason
// when there is no HB fit.
export function hbCell(hb, notes) {
  if (!hb || hb.error || !isNum(hb.n)) return notes.dash('—', hb && hb.error ? `Herschel–Bulkley: ${hb.error}` : null);
  const why = (hb.flags || []).map((f) => HB_FLAGS[f] || f);
  if (hb.converged === false) why.push(`did not converge (${hb.status || 'no status'})`);
  if (!hb.flagged && hb.converged !== false) return fmtPM(hb.n, hb.n_err);
  const tip = `Herschel–Bulkley fit flagged by the daemon: ${why.join(', ')}; the fit gave n = ${fmt(hb.n, 3)}, ` +
    `a = ${fmt(hb.a, 3)} F_c/D, K = ${fmt(hb.K, 3)} (the form a + K γ̇ⁿ does not describe these points)`;
  return `<span class="flagged" data-flagged="${esc((hb.flags || []).join(' '))}" title="${esc(tip)}">flagged</span> <span class="muted">(${esc(why.join(', '))})</span>`;
}

function fitTable(fit, notes) {
  const c = fit.components || {};
  let rows = '';
  for (const k of ['xx', 'yy', 'xy', 'yx']) {
    const f = c[k];
    if (!f) continue;
    rows += `<tr data-component="${k}"><td><b style="color:${COMPONENT_COLORS[k]}">${NAME[k]}</b></td><td class="num">${fmtPM(f.a, f.a_err)}</td>
      <td class="num">${fmtPM(f.b, f.b_err)}</td><td class="num">${notes.dash(fmt(f.chi2_dof, 3), f.dof === 0 ? 'χ²/dof: no degree of freedom (as many parameters as shear rates)' : null)}</td>
      <td class="num wrap" data-col="hb">${hbCell(f.herschel_bulkley, notes)}</td></tr>`;
  }
  return scrollTable(`<table class="compact fit" id="fit-table"><thead><tr><th></th><th class="num">a (F<sub>c</sub>/D)</th><th class="num">b (F<sub>c</sub>τ²/D)</th>
    <th class="num">χ²/dof</th><th class="num" title="Herschel–Bulkley exponent of a + K γ̇ⁿ">HB n</th></tr></thead><tbody>${rows}</tbody></table>`);
}

function summary(fit, notes) {
  const t = fit.theory || {};
  const bs = fit.sigma_a_bootstrap;
  const kv = (k, v, id) => `<div class="k">${k}</div><div${id ? ` id="${id}"` : ''}>${v}</div>`;
  let html = '<div class="kv">';
  html += kv('σ<sub>a</sub> = a<sub>xy</sub>', `<b>${fmtPM(fit.sigma_a, fit.sigma_a_err)}</b> F<sub>c</sub>/D`, 'sigma-a');
  if (bs && bs.ci68) html += kv('bootstrap (68 %)', `[${fmt(bs.ci68[0])}, ${fmt(bs.ci68[1])}] (${bs.replicas} replicas)`);
  if (t.defined) {
    html += kv('ν theory', `${fmt(t.nu, 4)} <span class="muted">(B = ${t.B} ± ${t.B_err}, φ<sub>rcp</sub> = ${t.phi_rcp})</span>`);
    html += kv('n<sub>a</sub> ν ε', `${fmt(t.sigma_a_pred, 4)} F<sub>c</sub>/D`);
    html += kv('σ<sub>a</sub>/(n<sub>a</sub> ν ε)', `<b>${fmtPM(t.ratio_na, t.ratio_na_err)}</b> <span class="muted">(± ${fmt(t.ratio_na_err_sys, 2)} sys.)</span>`, 'ratio-na');
    html += kv('σ<sub>a</sub>/(φ ν ε)', `${fmtPM(t.ratio_phi, t.ratio_phi_err)}`);
  } else if (t.reason) {
    html += kv('theory', `<span class="muted">${esc(t.reason)}</span>`);
  }
  html += kv('ν measured', `${notes.dash(fmtPM(t.nu_measured, t.nu_measured_err), t.nu_measured_note ? `ν measured: ${t.nu_measured_note}` : null)} <span class="muted">ruptures per disk per unit strain</span>`, 'nu-measured');
  html += kv('n<sub>a</sub>, φ realised', `${fmt(fit.n_a, 4)} /D², ${fmt(fit.phi_actual, 4)}`);
  html += kv('shear-band probability', fmtPct(fit.shear_band_probability, fit.shear_band_probability_err));
  if (fit.runs) html += kv('runs', `${fit.runs.used} used of ${fit.runs.total} (${fit.runs.failed} failed, ${fit.runs.without_accepted} without accepted snapshots)`);
  if (fit.snapshots) html += kv('snapshots', `${fit.snapshots.accepted} accepted, ${fit.snapshots.rejected} rejected`);
  html += kv('filter', filterText(fit.filter), 'fit-filter');
  html += '</div>';
  return html;
}

function rateTable(fit, notes) {
  const rates = fit.shear_rates || [];
  if (!rates.length) return '';
  let rows = '';
  for (const r of rates) {
    rows += `<tr${r.fitted ? '' : ' class="muted"'}><td class="num">${r.shear_rate}</td><td class="num">${r.runs_with_accepted}/${r.runs_ok}</td>
      <td class="num">${r.accepted}/${r.rejected}</td><td class="num">${fmtPct(r.shear_band_probability, r.shear_band_probability_err)}</td>
      <td class="num">${notes.dash(fmtPM(r.nu_measured, r.nu_measured_err), r.fitted ? null : r.excluded_because)}</td><td>${r.fitted ? 'yes' : esc(r.excluded_because || 'no')}</td></tr>`;
  }
  return `<h3>Shear rates</h3>${scrollTable(`<table class="compact" id="rates-table"><thead><tr><th class="num">γ̇ (1/τ)</th><th class="num" title="runs with accepted snapshots / runs">runs</th>
    <th class="num">acc./rej.</th><th class="num">bands</th><th class="num">ν meas.</th><th>fitted</th></tr></thead><tbody>${rows}</tbody></table>`)}`;
}

// The point's done runs as one CSV table (GET /v1/export, docs/api.md), per snapshot and per run, with the
// analysis options in force (the accepted/rejected columns follow them).
export function exportLinks(s) {
  const q = (per) => `v1/export${qs({ protocol: 'shear', phi: s.phi, eps: s.eps, L: s.L, per, ...analysisParams(s), ...selectionParams(s, 'fits') })}`;
  return `Export the runs of this point (CSV): <a id="export-point" href="${esc(q('snapshot'))}" download>per snapshot</a> ·
    <a id="export-point-runs" href="${esc(q('run'))}" download>per run</a>`;
}

const PAPER_CAPTION = 'Dotted: the paper\'s fits at this point (docs/validation.md, 1.1).';

// The paper's a + b γ̇² per shown component over `xs`, dotted (none away from the paper's point).
function paperSeries(paper, xs) {
  if (!paper) return [];
  return SHOWN.filter((k) => paper[k]).map((k) => ({ label: `paper: ${NAME[k]} = ${paper[k].a} + ${paper[k].b} γ̇²`, kind: 'line',
    color: COMPONENT_COLORS[k], width: 1.2, dash: [2, 3], x: xs, y: xs.map((g) => paper[k].a + paper[k].b * g * g) }));
}

// The option sets of the point's done runs under the selection (js/option_sets.js; of its first 1000 runs), or
// null when the run list cannot be read (the picker is then left out).
async function runOptionSets(s, sel) {
  const names = (SELECTION_NAMES.fits || []).map((n) => n.name).filter((n) => n !== 'sweep' && n !== 'study');
  try {
    const page = await get('runs', { protocol: 'shear', state: 'done', phi: s.phi, eps: s.eps, L: s.L, ...sel, limit: 1000 });
    return setsFromRuns(page.runs || [], names);
  } catch {
    return null;
  }
}

// A set's button fits that set alone (its values join the run selection, the fit takes one set again); the
// mix button pools every set or goes back to the set with the most runs.
function wireOptionSets(el, ctx) {
  el.querySelectorAll('#option-sets button[data-options]').forEach((b) => {
    b.onclick = () => ctx.navigate({ ...selectionPatch(ctx.state, { ...selectionOf(ctx.state), ...optionsOfButton(b) }), mix: undefined, run: undefined, snap: undefined });
  });
  el.querySelectorAll('#option-sets button[data-mix]').forEach((b) => {
    b.onclick = () => ctx.navigate({ mix: b.dataset.mix === '1' ? '1' : undefined, run: undefined, snap: undefined });
  });
}

// Without a fit, the data there is: each done run's mean stress against its shear rate (GET /v1/export?per=run,
// summary.stress_mean_*: the mean over its snapshots after strain_skip, accepted or not).
async function runMeansPlot(el, s, sel, width, paper) {
  let rows;
  try {
    rows = await getLines('export', { protocol: 'shear', phi: s.phi, eps: s.eps, L: s.L, per: 'run', format: 'jsonl', ...analysisParams(s), ...sel });
  } catch (e) {
    el.innerHTML = errorBox(e, 'the runs of this point');
    return;
  }
  if (!rows.length) { el.innerHTML = '<p class="muted" id="runs-none">No done run at this point to show.</p>'; return; }
  const rates = rows.map((r) => r.shear_rate);
  const gmax = Math.max(...rates) * 1.08;
  const xs = grid(0, gmax, 80);
  // the plot layer holds one value per x and series: the j-th run of each shear rate goes into series j
  const nth = new Map(), layers = [];
  for (const r of rows) {
    const j = nth.get(r.shear_rate) || 0;
    nth.set(r.shear_rate, j + 1);
    (layers[j] = layers[j] || []).push(r);
  }
  const series = SHOWN.flatMap((k) => layers.map((layer, j) => ({ label: `${NAME[k]}, one point per run`, kind: 'points', color: COMPONENT_COLORS[k],
    marker: MARK[k], size: 4, legend: j === 0, x: layer.map((r) => r.shear_rate), y: layer.map((r) => r[`stress_mean_${k}`]) })));
  series.push(...paperSeries(paper, xs));
  makePlot(el, {
    title: `Mean stress of each of the ${rows.length} done runs (no fit)`, width, height: Math.round(Math.min(380, width * 0.55)),
    x: { label: 'shear rate γ̇ (1/τ)', short: 'γ̇', range: [0, gmax] },
    y: { label: 'stress σ (F_c/D)', zero: true },
    series,
    caption: 'Each run\'s mean stress over its snapshots after strain_skip (the run summary, every snapshot, accepted or not); ' +
      `runs at one shear rate share an x value. ${rows.reduce((n, r) => n + (r.accepted || 0), 0)} of ${rows.reduce((n, r) => n + (r.accepted || 0) + (r.rejected || 0), 0)} judged snapshots accepted under this filter.` +
      (paper ? ` ${PAPER_CAPTION}` : ''),
  });
}

export default {
  id: 'flow',
  title: 'Flow curves',
  selector: ['L', 'eps', 'phi', 'filter', 'threshold', 'window', 'skip'],
  selection: 'fits',
  live: (ctx) => ctx.active && pendingAt(ctx.catalog, ctx.state),

  async render(el, ctx) {
    const s = ctx.state;
    if (s.phi === undefined || s.eps === undefined || s.L === undefined) {
      el.innerHTML = ctx.catalog.loaded ? '<p class="muted">Choose a point (φ, ε, L) above.</p>' : '<p class="muted">Loading the run list…</p>';
      return;
    }
    const sel = selectionParams(s, 'fits');
    const title = `<h2>Flow curves at ${pointLabel(s)}</h2>${selectionNote(s, 'fits')}`;
    let fit;
    try {
      fit = await get('fits', { ...fitParams(s), ...sel });
    } catch (e) {
      el.innerHTML = `${title}${errorBox(e, 'fit')}`;
      return;
    }
    // the sets as the fit names them (the set taken first), else (a fit that pools every set) the runs' own
    const mixed = !!(fit.runs && fit.runs.options && fit.runs.options.mixed) || mixesOptions(s);
    const sets = setsFromFit(fit.runs) ?? await runOptionSets(s, sel);
    const head = `${title}${optionSetPicker(sets, { mixed })}${missingNote(fit)}`;
    const width = ctx.width;
    const paper = paperFlowFit(s);
    if (fit.error || !fit.components) {
      el.innerHTML = `${head}<div class="error" id="fit-error"><span><b>No fit yet:</b> ${esc(fit.error || 'no components')}</span></div>
        <p class="muted">${fit.runs_done ?? 0} done runs at this point (<span id="fit-filter">${filterText(fit.filter)}</span>). A fit needs at least 3 shear rates with 2 or more runs with accepted snapshots each.
        Try the amplitude filter or window-averaged profiles above, or submit more seeds.</p><div id="plot-runs"></div><p>${exportLinks(s)}</p>`;
      wireOptionSets(el, ctx);
      await runMeansPlot(el.querySelector('#plot-runs'), s, sel, Math.min(width - 10, 900), paper);
      return;
    }
    const notes = new Footnotes('flow-notes');
    const plotW = width > 1100 ? Math.floor((width - 470) / 1) : width - 10;
    el.innerHTML = `${head}<div class="grid2"><div><div id="plot-lin"></div><div id="plot-log"></div></div>
      <div class="panel" id="fit-panel"><h3 style="margin-top:0">Fit σ<sub>αβ</sub> = a<sub>αβ</sub> + b<sub>αβ</sub> γ̇²</h3>${fitTable(fit, notes)}
      ${summary(fit, notes)}${(fit.warnings || []).length ? `<h3>Warnings</h3><ul class="warnings">${fit.warnings.map((w) => `<li>${esc(w)}</li>`).join('')}</ul>` : ''}
      ${rateTable(fit, notes)}${notes.html()}<p>${exportLinks(s)}</p></div></div>`;
    wireOptionSets(el, ctx);

    const comps = fit.components;
    const allRates = SHOWN.flatMap((k) => (comps[k] ? comps[k].points.map((p) => p.shear_rate) : []));
    const gmax = Math.max(...allRates) * 1.08;
    const gmin = Math.min(...allRates);
    const xs = grid(0, gmax, 80);
    const series = [];
    for (const k of SHOWN) {
      const c = comps[k];
      if (!c) continue;
      series.push({ label: NAME[k], kind: 'points', color: COMPONENT_COLORS[k], marker: MARK[k], size: 4.5,
        x: c.points.map((p) => p.shear_rate), y: c.points.map((p) => p.mean), err: c.points.map((p) => p.stderr) });
      series.push({ label: `${NAME[k]} fit: ${fmt(c.a, 3)} + ${fmt(c.b, 3)} γ̇²`, kind: 'line', color: COMPONENT_COLORS[k],
        x: xs, y: xs.map((g) => c.a + c.b * g * g) });
    }
    series.push(...paperSeries(paper, xs));
    makePlot(el.querySelector('#plot-lin'), {
      title: 'Stress against shear rate', width: plotW, height: Math.round(Math.min(380, plotW * 0.55)),
      x: { label: 'shear rate γ̇ (1/τ)', short: 'γ̇', range: [0, gmax] },
      y: { label: 'stress σ (F_c/D)', zero: true },
      series,
      caption: 'Means over runs of the accepted-snapshot averages; error bars: standard error across runs. Lines: weighted least-squares fits a + b γ̇².' +
        (paper ? ` ${PAPER_CAPTION}` : ''),
    });

    // log-log: σ − a against γ̇, with the fitted b γ̇²
    const lx = grid(gmin / 1.5, gmax * 1.3, 40, true);
    const logSeries = [];
    let dropped = 0;
    for (const k of SHOWN) {
      const c = comps[k];
      if (!c) continue;
      const y = c.points.map((p) => p.mean - c.a);
      dropped += y.filter((v) => !(v > 0)).length;
      logSeries.push({ label: `${NAME[k]} − a_${k}`, kind: 'points', color: COMPONENT_COLORS[k], marker: MARK[k], size: 4.5,
        x: c.points.map((p) => p.shear_rate), y: y.map((v) => (v > 0 ? v : null)), err: c.points.map((p) => p.stderr) });
      if (c.b > 0) logSeries.push({ label: `b_${k} γ̇²`, kind: 'line', color: COMPONENT_COLORS[k], x: lx, y: lx.map((g) => c.b * g * g), inRange: false });
    }
    makePlot(el.querySelector('#plot-log'), {
      title: 'σ − a on log-log axes (paper Fig. 4)', width: plotW, height: Math.round(Math.min(380, plotW * 0.55)),
      x: { label: 'shear rate γ̇ (1/τ)', short: 'γ̇', log: true, range: [lx[0], lx[lx.length - 1]] },
      y: { label: 'σ − a (F_c/D)', log: true },
      series: logSeries,
      caption: `Slope 2 lines: the fitted b γ̇². Error bars: standard error of the mean (the error of a is not included).${dropped ? ` ${dropped} points with σ − a ≤ 0 cannot be shown on log axes.` : ''}`,
    });
  },
};
