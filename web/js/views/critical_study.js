// One critical-force study (docs/api.md, Studies; docs/analysis.md, Critical-force studies), shown by the
// studies list when the chosen study's kind is critical_force: its state, F_c ± err, bracket and hold, the
// bracket's ends against the CPU spent (history[]), the survival curves of its held forces (forces[]: the
// fraction of trajectories still flowing against the time since the hold began) and its last decisions.
import { scrollTable } from '../common.js';
import { esc, fmt, fmtBracket, fmtDuration, fmtPM, isNum } from '../format.js';
import { makePlot, PALETTE } from '../plots.js';

const LAST_DECISIONS = 6;  // decisions shown, newest first

// The study's panel, plots and decisions as HTML; drawCriticalStudy draws the plots into it.
export function criticalStudyHtml(s, pointText) {
  const b = s.bracket;
  let html = `<h3>Critical-force study ${esc(s.id)} at ${pointText(s.point)}</h3><div class="panel" id="critical-panel"><div class="kv">
    <div class="k">state</div><div><b id="study-state">${esc(s.state)}</b>${s.reason ? ` <span class="muted" id="study-reason">— ${esc(s.reason)}</span>` : ''}</div>
    <div class="k">F<sub>c</sub></div><div id="critical-fc"><b>${fmtPM(s.F_c, s.F_c_err)}</b> F<sub>c</sub></div>
    <div class="k">bracket</div><div id="critical-bracket">${b ? `${fmtBracket(b.lo, b.hi, 4)} <span class="muted">(relative width ${fmt(b.rel_width, 3)}, target ${fmt(s.target?.bracket_rel_width, 3)})</span>` : '—'}</div>
    <div class="k">hold</div><div id="critical-hold">${isNum(s.hold) ? `${fmt(s.hold, 4)} τ` : '—'}${isNum(s.converged_hold) ? ' <span class="muted">(converged)</span>' : ''}</div>
    <div class="k">CPU time spent</div><div id="study-cpu">${fmtDuration(s.cpu_spent)} of ${fmtDuration(s.budget_cpu_seconds)} <span class="muted">(${fmt(s.cpu_spent, 4)} s)</span></div>
    </div></div><div class="grid2"><div id="plot-critical-bracket"></div><div id="plot-critical-survival"></div></div>`;
  const decisions = (s.decisions || []).slice(-LAST_DECISIONS).reverse();
  let rows = '';
  for (const d of decisions) {
    rows += `<tr><td class="num">${fmtDuration(d.cpu_seconds)}</td><td data-col="action">${esc(d.action)}</td>
      <td class="num">${isNum(d.force) ? fmt(d.force, 4) : ''}</td><td class="num">${isNum(d.hold) ? fmt(d.hold, 4) : ''}</td><td>${esc(d.reason || '')}</td></tr>`;
  }
  html += `<h3>Last decisions</h3>${rows ? scrollTable(`<table class="compact" id="study-decisions"><thead><tr><th class="num">CPU spent</th><th>action</th>
    <th class="num">force (F<sub>c</sub>)</th><th class="num">hold (τ)</th><th>reason</th></tr></thead><tbody>${rows}</tbody></table>`) : '<p class="muted">None yet.</p>'}`;
  return html;
}

export function drawCriticalStudy(el, s, ctx) {
  const w = ctx.width > 1100 ? Math.round((ctx.width - 40) / 2) : ctx.width - 10;
  const h = Math.round(Math.min(360, w * 0.6));
  const hist = (s.history || []).filter((p) => isNum(p.cpu_seconds) && p.cpu_seconds > 0 && isNum(p.lo) && isNum(p.hi));
  const bracketEl = el.querySelector('#plot-critical-bracket');
  if (!hist.length) {
    bracketEl.innerHTML = '<p class="muted" id="critical-no-bracket">No bracket yet: it starts once a held force arrests and one flows.</p>';
  } else {
    const xs = hist.map((p) => p.cpu_seconds);
    makePlot(bracketEl, {
      title: 'The bracket of F_c against the study\'s CPU seconds', width: w, height: h,
      x: { label: 'CPU time (s)', short: 't', log: true },
      y: { label: 'held force (F_c)' },
      series: [
        { label: 'upper end (flows)', kind: 'points', color: '#c92a2a', marker: 'triangle', size: 4.5, x: xs, y: hist.map((p) => p.hi) },
        { label: 'upper', kind: 'line', color: '#c92a2a', step: true, x: xs, y: hist.map((p) => p.hi), legend: false },
        { label: 'lower end (arrests)', kind: 'points', color: '#1f77b4', marker: 'circle', size: 4.5, x: xs, y: hist.map((p) => p.lo) },
        { label: 'lower', kind: 'line', color: '#1f77b4', step: true, x: xs, y: hist.map((p) => p.lo), legend: false },
      ],
      caption: 'Each pair of points: the bracket at the hold then, after a finished batch of runs.',
    });
  }
  const forces = (s.forces || []).filter((f) => (f.survival || []).length);
  const survivalEl = el.querySelector('#plot-critical-survival');
  if (!forces.length) {
    survivalEl.innerHTML = '<p class="muted" id="critical-no-survival">No held run has finished yet.</p>';
    return;
  }
  makePlot(survivalEl, {
    title: 'Fraction still flowing against the time held', width: w, height: h,
    x: { label: 'time since the hold began (τ)', short: 't', zero: true },
    y: { label: 'fraction flowing', range: [-0.05, 1.05] },
    series: forces.map((f, i) => ({
      label: `F = ${fmt(f.force, 4)} (${f.trajectories})`, kind: 'line', step: true, color: PALETTE[i % PALETTE.length],
      x: f.survival.map((p) => p.time), y: f.survival.map((p) => p.flowing),
    })),
    caption: 'One line per held force (its trajectories in brackets), to the shortest hold observed at it.',
  });
}
