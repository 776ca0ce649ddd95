// Error against run time: σ_a's standard error against the CPU seconds spent (fits on growing subsets
// of seeds), the 1/√t projection and the CPU time to 5 % and 1 %; a table of every φ of the slice.
// GET /v1/fits?phi=&eps=&L= and GET /v1/fits?eps=&L= (all φ). Below: the daemon's studies and the live
// error curve of one (study.js).
import { get } from '../api.js';
import { analysisHash, errorBox, pendingAt, pointLabel, scrollTable } from '../common.js';
import { Footnotes } from '../footnotes.js';
import { esc, fmt, fmtDuration, fmtPM, isNum } from '../format.js';
import { grid, makePlot } from '../plots.js';
import { fitParams, missingNote } from './flow.js';
import { renderStudies, studyLive } from './study.js';

const view = {
  id: 'cost',
  title: 'Error against run time',
  selector: ['L', 'eps', 'phi', 'filter', 'threshold', 'window', 'skip'],
  live: (ctx) => (ctx.active && pendingAt(ctx.catalog, ctx.state)) || studyLive(),

  async render(el, ctx) {
    // Each part fills its own box when its answers are in (a refresh keeps the boxes, so nothing flickers).
    if (!el.querySelector(':scope > #cost-point')) el.innerHTML = '<div id="cost-point"></div><section id="studies"></section>';
    await Promise.all([view.renderPoint(el.querySelector('#cost-point'), ctx), renderStudies(el.querySelector('#studies'), ctx)]);
  },

  // The fit at the chosen point: its error against CPU time, and the table of every φ of the slice.
  async renderPoint(el, ctx) {
    const s = ctx.state;
    if (s.phi === undefined || s.eps === undefined || s.L === undefined) {
      el.innerHTML = ctx.catalog.loaded ? '<p class="muted">Choose a point (φ, ε, L) above.</p>' : '<p class="muted">Loading the run list…</p>';
      return;
    }
    const params = fitParams(s);
    const [one, all] = await Promise.allSettled([get('fits', params), get('fits', { ...params, phi: undefined })]);
    let html = `<h2>Error of σ<sub>a</sub> against CPU time at ${pointLabel(s)}</h2>`;
    if (one.status === 'rejected') { el.innerHTML = html + errorBox(one.reason, 'fit'); return; }
    const fit = one.value;
    html += missingNote(fit);
    const e = fit.error_vs_cpu;
    if (fit.error || !e) {
      html += `<div class="error" id="fit-error"><span><b>No fit yet:</b> ${esc(fit.error || 'no error-vs-time data')}</span></div>`;
    } else {
      const spent = e.cpu_seconds_spent;
      const t5 = e.cpu_seconds_to_5pct, t1 = e.cpu_seconds_to_1pct;
      const panelNotes = new Footnotes('cost-panel-notes');
      const more = (t) => (isNum(t) && isNum(spent) && spent > 0 ? (t > spent ? ` — ${fmt(t / spent, 3)}× what was spent` : ' — reached') : '');
      html += `<div class="grid2"><div id="plot-cost"></div><div class="panel" id="cost-panel"><div class="kv">
        <div class="k">σ<sub>a</sub></div><div><b>${fmtPM(fit.sigma_a, fit.sigma_a_err)}</b> F<sub>c</sub>/D (${isNum(fit.sigma_a_err) && fit.sigma_a ? fmt((100 * fit.sigma_a_err) / Math.abs(fit.sigma_a), 3) : '—'} %)</div>
        <div class="k">CPU time spent</div><div id="cpu-spent">${fmtDuration(spent)} <span class="muted">(${fmt(spent, 4)} s)</span></div>
        <div class="k">to 5 %</div><div id="t5">${panelNotes.dash(fmtDuration(t5), e.note)} <span class="muted">(${fmt(t5, 4)} s)${more(t5)}</span></div>
        <div class="k">to 1 %</div><div id="t1">${panelNotes.dash(fmtDuration(t1), e.note)} <span class="muted">(${fmt(t1, 4)} s)${more(t1)}</span></div>
        <div class="k">law</div><div>σ<sub>a</sub> error = c/√t, c = ${fmt(e.coefficient, 4)} F<sub>c</sub>/D·s<sup>½</sup>; free exponent ${fmt(e.exponent_free, 3)} (−½ expected)</div>
        </div>${panelNotes.html() || (e.note ? `<p class="muted">${esc(e.note)}</p>` : '')}<p class="muted">${esc(e.method || '')}</p></div></div>`;
    }
    html += `<h3>Every φ at ε = ${esc(s.eps)}, L = ${esc(s.L)}</h3><div id="cost-table"></div>`;
    el.innerHTML = html;

    if (!fit.error && e) {
      const pts = (e.points || []).filter((p) => isNum(p.cpu_seconds) && isNum(p.sigma_a_err) && p.cpu_seconds > 0 && p.sigma_a_err > 0);
      const sa = Math.abs(fit.sigma_a);
      const tMin = Math.min(...pts.map((p) => p.cpu_seconds), e.cpu_seconds_spent || Infinity) / 2;
      // Up to the time to 1 %, but at most twelve decades of CPU time: a σ_a near zero puts that time
      // astronomically far, and the log axis needs a finite number of decades.
      const tMax = Math.min(tMin * 1e12, Math.max(...[...pts.map((p) => p.cpu_seconds), e.cpu_seconds_to_1pct, e.cpu_seconds_spent].filter((v) => isNum(v) && v > 0)) * 2);
      const series = [{ label: 'σ_a error (subsets of seeds)', kind: 'points', color: '#1f77b4', marker: 'circle', size: 4.5,
        x: pts.map((p) => p.cpu_seconds), y: pts.map((p) => p.sigma_a_err) }];
      if (isNum(e.coefficient) && e.coefficient > 0 && isFinite(tMax) && isFinite(tMin)) {
        const tx = grid(tMin, tMax, 30, true);
        series.push({ label: 'c/√t projection', kind: 'line', color: '#1f77b4', dash: [6, 4], x: tx, y: tx.map((t) => e.coefficient / Math.sqrt(t)), inRange: false });
      }
      const hlines = [], vlines = [];
      if (sa > 0) {
        hlines.push({ y: 0.05 * sa, color: '#e8590c', dash: [3, 3], label: '5 % of σ_a', align: 'left' });
        hlines.push({ y: 0.01 * sa, color: '#c92a2a', dash: [3, 3], label: '1 % of σ_a', align: 'left' });
      }
      if (isNum(e.cpu_seconds_to_5pct)) vlines.push({ x: e.cpu_seconds_to_5pct, color: '#e8590c', dash: [1, 3], label: `5 %: ${fmtDuration(e.cpu_seconds_to_5pct)}` });
      if (isNum(e.cpu_seconds_to_1pct)) vlines.push({ x: e.cpu_seconds_to_1pct, color: '#c92a2a', dash: [1, 3], label: `1 %: ${fmtDuration(e.cpu_seconds_to_1pct)}` });
      if (isNum(e.cpu_seconds_spent)) vlines.push({ x: e.cpu_seconds_spent, color: '#555', dash: [1, 2], label: 'spent' });
      const w = ctx.width > 1100 ? ctx.width - 470 : ctx.width - 10;
      makePlot(el.querySelector('#plot-cost'), {
        title: 'Standard error of σ_a against CPU seconds', width: w, height: Math.round(Math.min(400, w * 0.6)),
        x: { label: 'CPU time (s)', short: 't', log: true, range: [tMin, tMax] },
        y: { label: 'standard error of σ_a (F_c/D)', log: true },
        series, hlines, vlines,
        caption: 'Each point: the fit on the first k seeds at every shear rate (k = 2, 3, …) against the CPU seconds those runs took. Dashed: c/√t fitted to the points.',
      });
    }

    const tbl = el.querySelector('#cost-table');
    if (all.status === 'rejected') { tbl.innerHTML = errorBox(all.reason, 'fits of the slice'); return; }
    let rows = '';
    const notes = new Footnotes('cost-notes');
    for (const f of all.value.fits || []) {
      const c = f.error_vs_cpu || {};
      const why = f.error ? `no fit: ${f.error}` : c.note || null;  // the fit's error, or why a time cannot be projected
      const rel = isNum(f.sigma_a_err) && isNum(f.sigma_a) && f.sigma_a !== 0 ? `${fmt((100 * f.sigma_a_err) / Math.abs(f.sigma_a), 3)} %` : '—';
      rows += `<tr${f.phi === s.phi ? ' class="sel"' : ''}><td class="num"><a href="#/cost?phi=${f.phi}&eps=${s.eps}&L=${s.L}${esc(analysisHash(s))}">${f.phi}</a></td>
        <td class="num">${f.error ? `<span class="err-text">${esc(f.error)}</span>` : fmtPM(f.sigma_a, f.sigma_a_err)}</td><td class="num">${notes.dash(rel, f.error ? `no fit: ${f.error}` : 'σ_a has no standard error')}</td>
        <td class="num">${notes.dash(fmtDuration(c.cpu_seconds_spent), why)}</td><td class="num">${notes.dash(fmtDuration(c.cpu_seconds_to_5pct), why)}</td>
        <td class="num">${notes.dash(fmtDuration(c.cpu_seconds_to_1pct), why)}</td></tr>`;
    }
    tbl.innerHTML = rows ? scrollTable(`<table class="compact"><thead><tr><th class="num">φ</th><th class="num">σ<sub>a</sub> (F<sub>c</sub>/D)</th><th class="num">rel. error</th>
      <th class="num">CPU spent</th><th class="num">to 5 %</th><th class="num">to 1 %</th></tr></thead><tbody>${rows}</tbody></table>`) + notes.html() : '<p class="muted">No points.</p>';
  },
};

export default view;
