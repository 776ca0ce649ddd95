// The daemon's studies (docs/api.md, Studies) inside the error-against-time view: the list (GET /v1/studies)
// and, for the chosen one (URL: study=ID; else the newest), its document (GET /v1/studies/{id}). A sigma_a
// study: its error-against-CPU curve history[] on log-log axes with the target error as a horizontal line,
// its state, σ_a ± err, the CPU spent and the projected further CPU to the target, and its last decisions; a
// critical-force study: critical_study.js.
import { get } from '../api.js';
import { errorBox, scrollTable } from '../common.js';
import { esc, fmt, fmtDuration, fmtPM, isNum } from '../format.js';
import { makePlot } from '../plots.js';
import { criticalStudyHtml, drawCriticalStudy } from './critical_study.js';
import { STUDY } from '../states.js';

const LIST_LIMIT = 100;      // studies listed (the first page of GET /v1/studies)
const LAST_DECISIONS = 6;    // decisions shown, newest first

// Whether the study shown last is still running: the view refreshes while it is.
let shownRunning = false;
export const studyLive = () => shownRunning;

const pointText = (p = {}) => `φ = ${esc(p.phi)}, ε = ${esc(p.eps)}, L = ${esc(p.L)}`;
const targetText = (t = {}) => (t.kind === 'sigma_a_rel_err' ? `${fmt(100 * t.value, 3)} % of |σ_a|` : `${fmt(t.value, 4)} F_c/D`);
const critical = (s) => s.kind === 'critical_force';
// The list's value and target columns: σ_a ± err and its target, or F_c ± err and the bracket's width.
const valueText = (s) => (critical(s) ? `F<sub>c</sub> ${fmtPM(s.F_c, s.F_c_err)}` : fmtPM(s.sigma_a, s.sigma_a_err));
const listTargetText = (s) => (critical(s) ? `width ≤ ${fmt(s.target?.bracket_rel_width, 3)}` : targetText(s.target));

export async function renderStudies(el, ctx) {
  let list;
  try {
    list = await get('studies', { limit: LIST_LIMIT });
  } catch (e) {
    shownRunning = false;
    el.innerHTML = errorBox(e, 'studies');
    return;
  }
  const studies = list.studies || [];
  if (!studies.length) {
    shownRunning = false;
    el.innerHTML = '<h3>Studies</h3><p class="muted" id="studies-none">No study yet (<code>wgclient study create</code>, POST /v1/studies).</p>';
    return;
  }
  const chosen = studies.find((s) => s.id === ctx.state.study) || studies[studies.length - 1];
  let rows = '';
  for (const s of studies) {
    rows += `<tr data-study="${esc(s.id)}" data-kind="${esc(s.kind)}"${s.id === chosen.id ? ' class="sel"' : ''}><td><a href="#" data-study="${esc(s.id)}">${esc(s.id)}</a></td>
      <td>${pointText(s.point)}</td><td data-col="state">${esc(s.state)}</td><td class="num" data-col="value">${valueText(s)}</td>
      <td class="num">${listTargetText(s)}</td><td class="num">${fmtDuration(s.cpu_spent)} of ${fmtDuration(s.budget_cpu_seconds)}</td></tr>`;
  }
  let html = `<h3>Studies</h3>${scrollTable(`<table class="compact" id="studies-table"><thead><tr><th>study</th><th>point</th><th>state</th>
    <th class="num">σ<sub>a</sub> (F<sub>c</sub>/D) or F<sub>c</sub></th><th class="num">target</th><th class="num">CPU spent of budget</th></tr></thead><tbody>${rows}</tbody></table>`)}`;
  if (list.next_cursor) html += `<p class="muted">The first ${studies.length} studies.</p>`;

  let s;
  try {
    s = await get(`studies/${encodeURIComponent(chosen.id)}`);
  } catch (e) {
    shownRunning = false;
    el.innerHTML = html + errorBox(e, `study ${chosen.id}`);
    return;
  }
  shownRunning = s.state === STUDY.running;
  const links = () => el.querySelectorAll('a[data-study]').forEach((a) => a.addEventListener('click', (ev) => {
    ev.preventDefault();
    ctx.navigate({ study: a.dataset.study });
  }));
  if (critical(s)) {
    el.innerHTML = html + criticalStudyHtml(s, pointText);
    links();
    drawCriticalStudy(el, s, ctx);
    return;
  }
  const rel = isNum(s.sigma_a_err) && isNum(s.sigma_a) && s.sigma_a !== 0 ? ` (${fmt((100 * s.sigma_a_err) / Math.abs(s.sigma_a), 3)} %)` : '';
  html += `<h3>Study ${esc(s.id)} at ${pointText(s.point)}</h3><div class="grid2"><div id="plot-study"></div><div class="panel" id="study-panel"><div class="kv">
    <div class="k">state</div><div><b id="study-state">${esc(s.state)}</b>${s.reason ? ` <span class="muted" id="study-reason">— ${esc(s.reason)}</span>` : ''}</div>
    <div class="k">σ<sub>a</sub></div><div id="study-sigma"><b>${fmtPM(s.sigma_a, s.sigma_a_err)}</b> F<sub>c</sub>/D${rel}</div>
    <div class="k">target</div><div id="study-target">${targetText(s.target)}${isNum(s.target_err) ? ` <span class="muted">(error ≤ ${fmt(s.target_err, 4)} F<sub>c</sub>/D)</span>` : ''}</div>
    <div class="k">CPU time spent</div><div id="study-cpu">${fmtDuration(s.cpu_spent)} of ${fmtDuration(s.budget_cpu_seconds)} <span class="muted">(${fmt(s.cpu_spent, 4)} s)</span></div>
    <div class="k">more CPU to target</div><div id="study-projected">${isNum(s.projected_cpu_to_target) ? `${fmtDuration(s.projected_cpu_to_target)} <span class="muted">(${fmt(s.projected_cpu_to_target, 4)} s)</span>` : '—'}</div>
    </div></div></div>`;
  const decisions = (s.decisions || []).slice(-LAST_DECISIONS).reverse();
  let drows = '';
  for (const dcs of decisions) {
    drows += `<tr><td class="num">${fmtDuration(dcs.cpu_seconds)}</td><td data-col="action">${esc(dcs.action)}</td><td>${esc(dcs.reason || '')}</td></tr>`;
  }
  html += `<h3>Last decisions</h3>${drows ? scrollTable(`<table class="compact" id="study-decisions"><thead><tr><th class="num">CPU spent</th><th>action</th><th>reason</th></tr></thead>
    <tbody>${drows}</tbody></table>`) : '<p class="muted">None yet.</p>'}`;
  el.innerHTML = html;

  links();
  drawCurve(el.querySelector('#plot-study'), s, ctx);
}

// history[] as points joined by a line, the target error as a line across the plot (log-log).
function drawCurve(el, s, ctx) {
  const pts = (s.history || []).filter((h) => isNum(h.cpu_seconds) && isNum(h.err) && h.cpu_seconds > 0 && h.err > 0);
  if (!pts.length) { el.innerHTML = '<p class="muted" id="study-no-curve">No error yet: the curve starts after the first batch of runs.</p>'; return; }
  const xs = pts.map((h) => h.cpu_seconds), ys = pts.map((h) => h.err);
  const ends = [...xs, s.cpu_spent].filter((v) => isNum(v) && v > 0);
  if (isNum(s.projected_cpu_to_target) && s.projected_cpu_to_target > 0) ends.push(s.cpu_spent + s.projected_cpu_to_target);
  const tMin = Math.min(...ends) / 2, tMax = Math.max(...ends) * 2;
  const series = [
    { label: 'σ_a error at each decision', kind: 'points', color: '#1f77b4', marker: 'circle', size: 4.5, x: xs, y: ys },
    { label: 'curve', kind: 'line', color: '#1f77b4', x: xs, y: ys, legend: false },
  ];
  if (isNum(s.target_err) && s.target_err > 0) {
    series.push({ label: 'target error', kind: 'line', color: '#c92a2a', dash: [5, 4], x: [tMin, tMax], y: [s.target_err, s.target_err] });
  }
  const w = ctx.width > 1100 ? ctx.width - 470 : ctx.width - 10;
  makePlot(el, {
    title: 'Standard error of σ_a against the study\'s CPU seconds', width: w, height: Math.round(Math.min(400, w * 0.6)),
    x: { label: 'CPU time (s)', short: 't', log: true, range: [tMin, tMax] },
    y: { label: 'standard error of σ_a (F_c/D)', log: true },
    series,
    caption: 'Each point: the planner\'s fit after a finished batch of runs, against the CPU seconds spent by then. Dashed: the target error.',
  });
}
