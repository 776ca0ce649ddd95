// Queue: sweeps and runs with state, progress, ETA and CPU time; cancel and retry.
// GET /v1/health (counts), GET /v1/sweeps, GET /v1/sweeps/{id}?runs=false, GET /v1/runs?state=&sweep=&limit=&cursor=,
// DELETE /v1/runs/{id}, POST /v1/runs/{id}/retry, DELETE /v1/sweeps/{id}, POST /v1/sweeps/{id}/retry.
import { api, get } from '../api.js';
import { protocolOf } from '../catalog.js';
import { errorBox, emptyStoreHtml, scrollTable } from '../common.js';
import { naDash } from '../footnotes.js';
import { esc, fmtDate, fmtDuration, isNum } from '../format.js';
import { cosineDrive } from '../runs.js';
import { RUN, runIsOpen, runIsRetryable } from '../states.js';

const PAGE = 100;
const STATES = ['queued', 'running', 'done', 'failed', 'cancelled'];
const cursorStack = [];  // previous cursors of the run table (for "previous page")
let lastMessage = null;
let busy = false;

function bar(fractions, wide) {
  let left = 0, html = '';
  for (const [cls, f] of fractions) {
    if (!(f > 0)) continue;
    html += `<span class="${cls}" style="left:${(100 * left).toFixed(2)}%;width:${(100 * Math.min(f, 1 - left)).toFixed(2)}%"></span>`;
    left += f;
  }
  return `<span class="bar${wide ? ' wide' : ''}">${html}</span>`;
}

const pct = (p) => `${(100 * p).toFixed(p < 0.1 && p > 0 ? 1 : 0)} %`;

// Stacked state bar of a sweep and its progress: the share of its planned runs that are done, the running ones
// by their progress (`running`: the sum of their progress, in runs); failed and cancelled runs count nothing.
// A sweep that ended with cancelled runs says so.
function sweepBar(c, t, running = 0) {
  const prog = ((c.done || 0) + running) / t;
  const open = (c.queued || 0) + (c.running || 0);
  const cancelled = !open && c.cancelled ? ' <span class="state cancelled" data-sweep-state="cancelled">cancelled</span>' : '';
  return `${bar([['done', (c.done || 0) / t], ['failed', (c.failed || 0) / t], ['cancelled', (c.cancelled || 0) / t],
    ['running', running / t]], true)} <span class="num" data-progress="${prog}">${pct(prog)}</span>${cancelled}`;
}

// The progress of unfinished sweeps (GET /v1/sweeps/{id}?runs=false), filled in after the first paint. The
// daemon's `progress` counts every finished run (done, failed, cancelled) as 1 and running ones by their
// progress; what the running runs add is that less the finished runs.
async function fillSweepProgress(el, sweeps) {
  const open = sweeps.filter((w) => !w.finished).slice(0, 20);
  const res = await Promise.allSettled(open.map((w) => get(`sweeps/${w.id}`, { runs: 'false' })));
  res.forEach((r, i) => {
    const cell = el.querySelector(`#sweeps-table tr[data-sweep="${CSS.escape(open[i].id)}"] .sweep-progress`);
    if (!cell) return;
    if (r.status === 'fulfilled' && isNum(r.value.progress)) {
      const c = r.value.counts || {}, t = r.value.total || 1;
      const running = Math.max(0, r.value.progress * t - (c.done || 0) - (c.failed || 0) - (c.cancelled || 0));
      cell.innerHTML = sweepBar(c, t, running);
    } else if (r.status === 'rejected') cell.insertAdjacentHTML('beforeend', ` <span class="err-text">${esc(r.reason.message)}</span>`);
  });
}

function runProgress(r) {
  const p = isNum(r.progress) ? r.progress : 0;
  const done = r.state === RUN.done;
  const cls = r.state === RUN.done || runIsRetryable(r.state) ? r.state : RUN.running;
  return `${bar([[cls, done ? 1 : p]])} <span class="num" style="display:inline-block;width:3.5em">${pct(done ? 1 : p)}</span>`;
}

const list = (v) => (Array.isArray(v) ? (v.length > 6 ? `${v.slice(0, 3).join(', ')}, … (${v.length})` : v.join(', ')) : v ?? '—');

function sweepSummary(req) {
  if (!req) return '';
  const seeds = Array.isArray(req.seeds) ? `${req.seeds.length} seeds` : `${req.seeds ?? 1} seeds`;
  if (req.protocol === 'cosine') {
    const ramp = req.force_start !== undefined ? ` from F {${esc(list(req.force_start))}} over {${esc(list(req.ramp_time))}} τ` : '';
    return `cosine: φ {${esc(list(req.phi))}} × ε {${esc(list(req.eps))}} × F {${esc(list(req.force_amplitude))}}${ramp} × L {${esc(list(req.L ?? 20))}} × ${esc(seeds)}`;
  }
  return `φ {${esc(list(req.phi))}} × ε {${esc(list(req.eps))}} × γ̇ {${esc(list(req.shear_rate))}} × L {${esc(list(req.L ?? 20))}} × ${esc(seeds)}`;
}

function pointLinks(p, r) {
  if (protocolOf(p) === 'cosine') {
    const run = r && r.state === RUN.done ? `&run=${r.id}` : '';
    return `<a href="#/universality?phi=${p.phi}&eps=${p.eps}&pL=${p.L}${run}" title="critical force of this point and this run's profile">universality</a>`;
  }
  const base = `phi=${p.phi}&eps=${p.eps}&L=${p.L}`;
  let html = `<a href="#/flow?${base}" title="flow curve of this point">flow</a>`;
  if (r && r.state === RUN.done) {
    html += ` · <a href="#/bands?${base}&run=${r.id}" title="velocity profiles of this run">profile</a>`;
    html += ` · <a href="#/snapshot?${base}&run=${r.id}" title="final configuration of this run">snapshot</a>`;
  }
  return html;
}

function actions(r) {
  let html = '';
  if (runIsOpen(r.state))
    html += `<button class="danger" data-action="cancel" data-id="${esc(r.id)}" title="DELETE /v1/runs/${esc(r.id)}">cancel</button>`;
  if (runIsRetryable(r.state))
    html += `<button data-action="retry" data-id="${esc(r.id)}" title="POST /v1/runs/${esc(r.id)}/retry">retry</button>`;
  return html;
}

// CPU seconds are known when a run ends; while it runs, the wall time since it started.
function cpuCell(r) {
  if (isNum(r.cpu_seconds)) return fmtDuration(r.cpu_seconds);
  if (r.state === RUN.running && r.started_at) {
    const s = (Date.now() - new Date(r.started_at).getTime()) / 1000;
    if (s >= 0) return `<span class="muted" title="wall time since the run started (CPU seconds are reported when it ends)">${fmtDuration(s)} wall</span>`;
  }
  return naDash(r.state === RUN.queued ? 'not started yet' : 'no CPU time reported for this run');
}

// How long a run runs: the strain of a shear run, the time of a cosine run (τ).
function lengthCell(p) {
  if (protocolOf(p) === 'cosine') return isNum(p.time) ? `<span title="cosine protocol: simulated time">${esc(p.time)} τ</span>` : naDash('no time in the run\'s parameters');
  return isNum(p.strain) ? esc(p.strain) : naDash('no strain in the run\'s parameters');
}

// The time step: a number (τ), or "auto" (chosen by the engine from C and the masses, docs/engine.md), and the
// factor it is scaled by when that is not 1.
function dtCell(p) {
  const factor = isNum(p.dt_factor) && p.dt_factor !== 1 ? ` × ${esc(p.dt_factor)}` : '';
  if (p.dt === 'auto') return `<span title="dt chosen by the engine from the contact stiffness and the masses (docs/engine.md)">auto</span>${factor}`;
  return isNum(p.dt) ? `${esc(p.dt)}${factor}` : naDash('no dt in the run\'s parameters');
}

function runRow(r) {
  const p = r.params || {};
  const err = r.error ? `<div class="err-text">${esc(r.error)}</div>` : '';
  // Handed to Slurm but still in its queue (executor_state "pending", with Slurm's reason).
  const waiting = r.state === RUN.running && r.executor_state === 'pending'
    ? ` <span class="muted" title="waiting in the Slurm queue">pending${r.executor_reason ? ` (${esc(r.executor_reason)})` : ''}</span>` : '';
  // A run of several threads takes as many worker slots (docs/server.md, Worker slots).
  const threads = isNum(p.threads) && p.threads > 1
    ? ` <span class="muted" data-col="threads" title="computed on ${esc(p.threads)} threads: takes ${esc(p.threads)} worker slots">${esc(p.threads)} threads</span>` : '';
  return `<tr data-run="${esc(r.id)}" data-state="${esc(r.state)}">
    <td class="mono" title="${esc(r.id)}">${esc(r.id)}</td>
    <td class="num">${esc(p.phi)}</td><td class="num">${esc(p.eps)}</td><td class="num">${protocolOf(p) === 'cosine' ? `<span class="muted" title="cosine protocol: ${esc(cosineDrive(p))}">cosine</span>` : esc(p.shear_rate)}</td>
    <td class="num">${esc(p.L)}</td><td class="num">${esc(p.seed)}</td>
    <td class="num" data-col="length">${lengthCell(p)}</td><td class="num" data-col="dt">${dtCell(p)}</td>
    <td><span class="state ${esc(r.state)}">${esc(r.state)}</span>${threads}${waiting}${err}</td>
    <td>${runProgress(r)}</td>
    <td class="num" data-col="eta">${r.state === RUN.running ? (isNum(r.eta_seconds) ? fmtDuration(r.eta_seconds) : naDash('no estimate yet: the run has not reported progress'))
    : r.state === RUN.queued ? '<span class="muted">queued</span>' : naDash(`the run has ended (${r.state})`)}</td>
    <td class="num">${cpuCell(r)}</td>
    <td class="num">${fmtDate(r.finished_at || r.started_at || r.created_at)}</td>
    <td>${pointLinks(p, r)}</td>
    <td>${actions(r)}</td>
  </tr>`;
}

const RUN_HEAD = `<tr><th>run</th><th class="num">φ</th><th class="num">ε</th><th class="num">γ̇ (1/τ)</th><th class="num">L (D)</th>
  <th class="num">seed</th><th class="num" title="shear: total strain γ̇t; cosine: simulated time">strain / time</th><th class="num" title="time step (τ)">dt (τ)</th><th>state</th><th>progress</th><th class="num">ETA</th><th class="num">CPU</th><th class="num">time</th><th>views</th><th></th></tr>`;

export default {
  id: 'queue',
  title: 'Queue',
  selector: [],
  live: (ctx) => ctx.active,

  async render(el, ctx) {
    const s = ctx.state;
    const runState = STATES.includes(s.state) ? s.state : undefined;
    const [sweeps, running, runs] = await Promise.allSettled([
      get('sweeps', { limit: 50, cursor: s.scursor }),
      get('runs', { state: 'running', limit: 50 }),
      get('runs', { state: runState, sweep: s.sweep, limit: PAGE, cursor: s.cursor }),
      ctx.healthPromise,
    ]);
    const h = ctx.getHealth();
    const counts = (h && h.runs) || {};
    const empty = h && Object.values(counts).reduce((a, b) => a + b, 0) === 0;
    const active = (counts.queued || 0) + (counts.running || 0) > 0;
    let html = '';
    if (empty) html += emptyStoreHtml();
    if (lastMessage) html += `<div class="info" id="queue-message">${esc(lastMessage)}</div>`;
    html += `<div class="counts" id="queue-counts">${STATES.map((k) =>
      `<span class="c"><span class="state ${k}">${k}</span> <b class="num" data-count="${k}">${counts[k] || 0}</b></span>`).join('')}
      ${h ? `<span class="muted">${esc(h.executor)} executor, ${h.workers} workers${active ? ' · refreshing every 2 s' : ''}</span>` : ''}</div>`;

    // Running now
    html += '<h2>Running now</h2>';
    if (running.status === 'rejected') html += errorBox(running.reason, 'running runs');
    else if (!running.value.runs.length) html += '<p class="muted">Nothing is running.</p>';
    else html += scrollTable(`<table class="compact fit" id="running-table"><thead>${RUN_HEAD}</thead><tbody>${running.value.runs.map(runRow).join('')}</tbody></table>`);

    // Sweeps
    html += '<h2>Sweeps</h2>';
    if (sweeps.status === 'rejected') html += errorBox(sweeps.reason, 'sweeps');
    else if (!sweeps.value.sweeps.length) html += '<p class="muted">No sweeps. Single runs appear in the run table below.</p>';
    else {
      html += `<div class="table-scroll"><table class="compact fit" id="sweeps-table"><thead><tr><th>sweep</th><th>created</th><th>grid</th><th class="num">runs</th>
        <th>progress</th><th>states</th><th></th></tr></thead><tbody>`;
      for (const w of sweeps.value.sweeps) {
        const c = w.counts || {};
        const t = w.total || 1;
        const states = STATES.filter((k) => c[k]).map((k) => `${c[k]} ${k}`).join(', ');
        const req = w.request || {};
        const first = { phi: Array.isArray(req.phi) ? req.phi[0] : req.phi, eps: Array.isArray(req.eps) ? req.eps[0] : req.eps, L: Array.isArray(req.L) ? req.L[0] : req.L ?? 20 };
        html += `<tr data-sweep="${esc(w.id)}"><td class="mono">${esc(w.id)}</td><td class="num">${fmtDate(w.created_at)}</td>
          <td class="wrap">${sweepSummary(req)}</td><td class="num">${w.total}</td>
          <td class="sweep-progress">${sweepBar(c, t)}</td>
          <td>${esc(states)}</td>
          <td><a href="#/queue?sweep=${esc(w.id)}">runs</a> · <a href="#/collapse?L=${esc(first.L)}">collapse</a> · <a href="#/flow?phi=${esc(first.phi)}&eps=${esc(first.eps)}&L=${esc(first.L)}">flow</a>
          · <a class="export-sweep" href="v1/export?sweep=${encodeURIComponent(w.id)}" download title="GET /v1/export?sweep=${esc(w.id)}: the done runs of the sweep, one row per snapshot">CSV</a>
          ${(c.queued || 0) + (c.running || 0) ? `<button class="danger" data-action="cancel-sweep" data-id="${esc(w.id)}" title="DELETE /v1/sweeps/${esc(w.id)}">cancel</button>` : ''}
          ${(c.failed || 0) + (c.cancelled || 0) ? `<button data-action="retry-sweep" data-id="${esc(w.id)}" title="POST /v1/sweeps/${esc(w.id)}/retry">retry</button>` : ''}</td></tr>`;
      }
      html += '</tbody></table></div>';
      if (sweeps.value.next_cursor) html += `<p><a href="#/queue?scursor=${esc(sweeps.value.next_cursor)}">more sweeps →</a></p>`;
      else if (s.scursor) html += '<p><a href="#/queue">← first sweeps</a></p>';
    }

    // Runs
    html += `<h2>Runs</h2><div class="controls">
      <label>state <select id="run-state"><option value="">all</option>${STATES.map((k) => `<option${k === runState ? ' selected' : ''}>${k}</option>`).join('')}</select></label>
      ${s.sweep ? `<span>sweep <code>${esc(s.sweep)}</code> <a href="#/queue${runState ? `?state=${runState}` : ''}">show all</a></span>` : ''}
      <span class="muted">${PAGE} per page, oldest first</span>
      <button id="runs-prev" ${s.cursor ? '' : 'disabled'}>← previous</button>
      <button id="runs-next" ${runs.status === 'fulfilled' && runs.value.next_cursor ? '' : 'disabled'}>next →</button></div>`;
    if (runs.status === 'rejected') html += errorBox(runs.reason, 'runs');
    else if (!runs.value.runs.length) html += '<p class="muted">No runs match.</p>';
    else html += scrollTable(`<table class="compact fit" id="runs-table"><thead>${RUN_HEAD}</thead><tbody>${runs.value.runs.map(runRow).join('')}</tbody></table>`);

    el.innerHTML = html;
    if (sweeps.status === 'fulfilled') fillSweepProgress(el, sweeps.value.sweeps || []);  // errors go into the cells

    const stateSel = el.querySelector('#run-state');
    stateSel.onchange = () => { cursorStack.length = 0; ctx.navigate({ state: stateSel.value || undefined, cursor: undefined }); };
    el.querySelector('#runs-next').onclick = () => {
      cursorStack.push(s.cursor || '');
      ctx.navigate({ cursor: runs.value.next_cursor });
    };
    el.querySelector('#runs-prev').onclick = () => ctx.navigate({ cursor: cursorStack.pop() || undefined });
    el.onclick = async (e) => {
      const b = e.target.closest('button[data-action]');
      if (!b || busy) return;
      const id = b.dataset.id;
      busy = true;
      b.disabled = true;
      try {
        if (b.dataset.action === 'cancel') {
          const r = await api('DELETE', `runs/${id}`);
          lastMessage = `run ${id} is now ${r.state}`;
        } else if (b.dataset.action === 'retry') {
          const r = await api('POST', `runs/${id}/retry`);
          lastMessage = `run ${id} is ${r.state} again`;
        } else if (b.dataset.action === 'cancel-sweep') {
          const r = await api('DELETE', `sweeps/${id}`);
          lastMessage = `sweep ${id}: ${r.changed} runs cancelled`;
        } else if (b.dataset.action === 'retry-sweep') {
          const r = await api('POST', `sweeps/${id}/retry`);
          lastMessage = `sweep ${id}: ${r.changed} runs queued again`;
        }
      } catch (err) {
        lastMessage = null;
        ctx.reportError(err, `${b.dataset.action.replace('-sweep', '')} ${b.dataset.action.endsWith('-sweep') ? 'sweep' : 'run'} ${id}`);
      } finally {
        busy = false;
      }
      ctx.rerender();
    };
    if (lastMessage) setTimeout(() => { lastMessage = null; }, 8000);
  },
};
