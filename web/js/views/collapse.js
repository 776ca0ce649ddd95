// Collapse: σ_a/(n_a ν ε) against φ, one series per ε, with the line at 1 (paper Fig. 5a); a toggle
// for the paper's axis σ_a/(φ ν ε). Below: σ_a itself with the prediction n_a ν ε.
// GET /v1/fits?eps=&L=&filter=&window= (no phi: every phi of the slice), once per ε at the chosen L.
import { get } from '../api.js';
import { analysisHash, analysisParams, errorBox, pendingAt, scrollTable } from '../common.js';
import { Footnotes } from '../footnotes.js';
import { esc, fmt, fmtPM, isNum } from '../format.js';
import { MARKERS, PALETTE, makePlot } from '../plots.js';

export async function slices(ctx, epsList) {
  const s = ctx.state;
  const params = (eps) => ({ eps, L: s.L, ...analysisParams(s) });
  const res = await Promise.allSettled(epsList.map((eps) => get('fits', params(eps))));
  return res.map((r, i) => ({ eps: epsList[i], ok: r.status === 'fulfilled', value: r.value, error: r.reason }));
}

// Why the theory columns and ν measured of a fit have no value, in the daemon's words: no fit (its error),
// ν undefined (theory.reason), ν measured not fitted (theory.nu_measured_note).
function reasons(f) {
  const t = f.theory || {};
  const noFit = f.error ? `no fit: ${f.error}` : null;
  return {
    theory: noFit || (t.defined === false && t.reason ? `ν theory: ${t.reason}` : null),
    nuMeasured: noFit || (t.nu_measured_note ? `ν measured: ${t.nu_measured_note}` : null),
  };
}

export default {
  id: 'collapse',
  title: 'Collapse',
  selector: ['L', 'filter', 'threshold', 'window', 'skip'],
  live: (ctx) => ctx.active && pendingAt(ctx.catalog, { L: ctx.state.L }),
  needsCatalog: (s) => s.L !== undefined,

  async render(el, ctx) {
    const s = ctx.state;
    if (s.L === undefined) { el.innerHTML = '<p class="muted">Loading the run list…</p>'; return; }
    const epsList = ctx.catalog.loaded ? ctx.catalog.epsFor(s.L) : (s.eps !== undefined ? [s.eps] : []);
    if (!epsList.length) { el.innerHTML = ctx.catalog.loaded ? `<p class="muted">No runs at L = ${esc(s.L)}.</p>` : '<p class="muted">Loading the run list…</p>'; return; }
    const usePhi = s.axis === 'phi';
    const sys = s.sys === '1';
    const data = await slices(ctx, epsList);
    const key = usePhi ? 'ratio_phi' : 'ratio_na';
    const errKey = sys ? `${key}_err_total` : `${key}_err`;

    let html = `<h2>Collapse of the arrest stress at L = ${esc(s.L)} (paper Fig. 5a)</h2>
      <div class="controls"><label><input type="radio" name="axis" value="na" ${usePhi ? '' : 'checked'}> σ<sub>a</sub>/(n<sub>a</sub> ν ε) (the theory's prediction)</label>
      <label><input type="radio" name="axis" value="phi" ${usePhi ? 'checked' : ''}> σ<sub>a</sub>/(φ ν ε) (the paper's axis)</label>
      <label title="add the systematic error of B = 0.20 ± 0.02 in quadrature"><input type="checkbox" id="sys" ${sys ? 'checked' : ''}> include the error of B</label></div>`;
    for (const d of data) if (!d.ok) html += errorBox(d.error, `fits at ε = ${d.eps}`);
    const pending = data.filter((d) => d.ok).reduce((n, d) => n + d.value.fits.reduce((m, f) => m + ((f.missing && f.missing.total) || 0), 0), 0);
    if (pending) html += `<div class="notice">${pending} runs at L = ${esc(s.L)} are still queued or running; the plot refreshes as they finish.</div>`;
    html += '<div class="plots2"><div id="plot-collapse"></div><div id="plot-sigma"></div></div><h3>Points</h3><div id="collapse-table"></div>';
    el.innerHTML = html;
    el.querySelectorAll('input[name=axis]').forEach((r) => { r.onchange = () => ctx.navigate({ axis: r.value === 'phi' ? 'phi' : undefined }); });
    el.querySelector('#sys').onchange = (e) => ctx.navigate({ sys: e.target.checked ? '1' : undefined });

    const ratioSeries = [], sigmaSeries = [];
    let rows = '';
    let shown = 0;
    const notes = new Footnotes('collapse-notes');
    data.forEach((d, i) => {
      if (!d.ok) return;
      const color = PALETTE[i % PALETTE.length];
      const marker = MARKERS[i % MARKERS.length];
      const fits = d.value.fits || [];
      const good = fits.filter((f) => isNum(f.sigma_a) && f.theory && f.theory.defined && isNum(f.theory[key]));
      shown += good.length;
      ratioSeries.push({ label: `ε = ${d.eps}`, kind: 'points', color, marker, size: 4.5,
        x: good.map((f) => f.phi), y: good.map((f) => f.theory[key]), err: good.map((f) => f.theory[errKey]) });
      const withSigma = fits.filter((f) => isNum(f.sigma_a));
      sigmaSeries.push({ label: `σ_a, ε = ${d.eps}`, kind: 'points', color, marker, size: 4.5,
        x: withSigma.map((f) => f.phi), y: withSigma.map((f) => f.sigma_a), err: withSigma.map((f) => f.sigma_a_err) });
      if (good.length) sigmaSeries.push({ label: `n_a ν ε, ε = ${d.eps}`, kind: 'line', color, dash: [5, 4],
        x: good.map((f) => f.phi), y: good.map((f) => f.theory.sigma_a_pred) });
      for (const f of fits) {
        const t = f.theory || {};
        const why = reasons(f);
        const link = `#/flow?phi=${f.phi}&eps=${d.eps}&L=${s.L}${esc(analysisHash(s))}`;
        rows += `<tr data-phi="${f.phi}" data-eps="${d.eps}"><td class="num"><a href="${link}">${f.phi}</a></td><td class="num">${d.eps}</td>
          <td class="num">${f.error ? `<span class="err-text">${esc(f.error)}</span>` : fmtPM(f.sigma_a, f.sigma_a_err)}</td>
          <td class="num" data-col="sigma_a_pred">${notes.dash(fmt(t.sigma_a_pred, 4), why.theory)}</td>
          <td class="num" data-col="ratio_na">${notes.dash(fmtPM(t.ratio_na, t.ratio_na_err), why.theory)}</td>
          <td class="num" data-col="ratio_phi">${notes.dash(fmtPM(t.ratio_phi, t.ratio_phi_err), why.theory)}</td>
          <td class="num" data-col="nu">${notes.dash(fmt(t.nu, 4), why.theory)}</td>
          <td class="num" data-col="nu_measured">${notes.dash(fmtPM(t.nu_measured, t.nu_measured_err), why.nuMeasured)}</td>
          <td class="num">${f.runs_done}${f.missing && f.missing.total ? ` (+${f.missing.total})` : ''}</td></tr>`;
      }
    });
    const w = ctx.width > 900 ? Math.floor(ctx.width / 2) - 12 : ctx.width - 10;
    const label = usePhi ? 'σ_a / (φ ν ε)' : 'σ_a / (n_a ν ε)';
    makePlot(el.querySelector('#plot-collapse'), {
      title: `${label} against packing fraction`, width: w, height: Math.round(Math.min(400, w * 0.7)),
      x: { label: 'packing fraction φ', short: 'φ' },
      y: { label: `${label} (dimensionless)`, zero: true },
      series: ratioSeries,
      hlines: [{ y: 1, color: '#333', dash: [2, 3], label: 'theory = 1', align: 'left' }],
      caption: `σ_a = a_xy from the fit at each φ; ν = −B √(φ/(φ_rcp − φ)) ln(4ε/3) with B = 0.20, φ_rcp = 0.84 (defined for φ < φ_rcp, ε < 3/4). Error bars: ${sys ? 'statistical and the error of B in quadrature' : 'statistical (σ_a only)'}. ${shown ? '' : 'No point has a fit yet.'}`,
    });
    makePlot(el.querySelector('#plot-sigma'), {
      title: 'Arrest stress and the prediction', width: w, height: Math.round(Math.min(400, w * 0.7)),
      x: { label: 'packing fraction φ', short: 'φ' },
      y: { label: 'σ_a (F_c/D)', zero: true },
      series: sigmaSeries,
      caption: 'Points: σ_a ± its standard error. Dashed: the prediction n_a ν ε with the realised number density n_a.',
    });
    el.querySelector('#collapse-table').innerHTML = rows
      ? scrollTable(`<table class="compact"><thead><tr><th class="num">φ</th><th class="num">ε</th><th class="num">σ<sub>a</sub> (F<sub>c</sub>/D)</th><th class="num">n<sub>a</sub> ν ε</th>
        <th class="num">σ<sub>a</sub>/(n<sub>a</sub> ν ε)</th><th class="num">σ<sub>a</sub>/(φ ν ε)</th><th class="num">ν theory</th><th class="num">ν measured</th><th class="num">runs</th></tr></thead><tbody>${rows}</tbody></table>`) + notes.html()
      : '<p class="muted">No points.</p>';
  },
};
