// The results page: hash router (deep links hold the view and the point), the point selector, the
// token, health polling and live refresh. Views live in js/views/*.js.
import { get, getToken, setToken } from './api.js';
import { Catalog } from './catalog.js';
import { analysisOptions, errorBox, emptyStoreHtml, debounce, loadAnalysisDefaults } from './common.js';
import { esc, fmtDuration } from './format.js';
import { SELECTION_NAMES, loadSelectionNames, selectionOf, selectionPatch } from './selection.js';
import queue from './views/queue.js';
import flow from './views/flow.js';
import collapse from './views/collapse.js';
import bands from './views/bands.js';
import cost from './views/cost.js';
import snapshot from './views/snapshot.js';
import universality from './views/universality.js';
import stress from './views/stress.js';

const VIEWS = { queue, flow, collapse, bands, cost, snapshot, universality, stress };
const NUMERIC = new Set(['phi', 'eps', 'L', 'pL', 'snap', 'threshold']);
const $ = (id) => document.getElementById(id);

const app = {
  state: { view: 'queue' },
  stateHash: null,  // the URL hash app.state was read from (or recorded to): the one the view shows once rendered
  catalog: new Catalog(),
  health: null,
  healthError: null,
  rendering: false,
  pendingRender: false,
  lastTotals: '',
};
window.wetgran = app;  // for the tests and the curious

// --- URL state: #/view?phi=..&eps=..&L=..&run=..&filter=..&threshold=..&window=1 ---
function parseHash() {
  const h = location.hash.replace(/^#\/?/, '');
  const [path, query] = h.split('?');
  const state = { view: VIEWS[path] ? path : 'queue' };
  for (const [k, v] of new URLSearchParams(query || '')) {
    if (NUMERIC.has(k)) { const n = Number(v); if (Number.isFinite(n)) state[k] = n; }
    else state[k] = v;
  }
  return state;
}
function hashOf(state) {
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(state)) if (k !== 'view' && v !== undefined && v !== null && v !== '') q.set(k, String(v));
  const s = q.toString();
  return `#/${state.view}${s ? `?${s}` : ''}`;
}
// Go to a new state (a history entry, re-render).
function navigate(patch) {
  const next = { ...app.state, ...patch };
  for (const k of Object.keys(next)) if (next[k] === undefined || next[k] === null || next[k] === '') delete next[k];
  const h = hashOf(next);
  if (h === location.hash) render();
  else location.hash = h;
}
// Record a state change in the URL without re-rendering (a slider, a checkbox inside a view).
function setQuiet(patch) {
  Object.assign(app.state, patch);
  for (const k of Object.keys(app.state)) if (app.state[k] === undefined || app.state[k] === null || app.state[k] === '') delete app.state[k];
  history.replaceState(null, '', hashOf(app.state));
  app.stateHash = location.hash;
  if (!app.rendering) $('view').dataset.hash = app.stateHash;
}

// --- global errors (actions): shown until dismissed ---
export function reportError(e, what) {
  const box = document.createElement('div');
  box.innerHTML = errorBox(e, what);
  const el = box.firstElementChild;
  const close = document.createElement('button');
  close.className = 'close';
  close.textContent = '×';
  close.title = 'dismiss';
  close.onclick = () => el.remove();
  el.appendChild(close);
  $('errors').appendChild(el);
  console.warn(what || 'error', e.message || e);
}

// --- selector ---
function fillSelect(sel, values, current, label = (v) => String(v)) {
  const vals = [...values];
  if (current !== undefined && !vals.includes(current)) vals.push(current);
  vals.sort((a, b) => a - b);
  sel.innerHTML = vals.map((v) => `<option value="${v}"${v === current ? ' selected' : ''}>${esc(label(v))}</option>`).join('');
  sel.disabled = vals.length === 0;
}

// Fill in a missing L/eps/phi from the catalog (most done runs), keeping what the URL gives.
function completePoint(needs) {
  const s = app.state, c = app.catalog;
  if (!c.loaded) return false;
  const patch = {};
  if (needs.includes('L') && s.L === undefined) {
    const b = c.best();
    if (b) patch.L = b.L;
  }
  const L = patch.L ?? s.L;
  if (needs.includes('eps') && s.eps === undefined && L !== undefined) {
    const b = c.best((p) => p.L === L);
    if (b) patch.eps = b.eps;
  }
  const eps = patch.eps ?? s.eps;
  if (needs.includes('phi') && s.phi === undefined && L !== undefined && eps !== undefined) {
    const b = c.best((p) => p.L === L && p.eps === eps);
    if (b) patch.phi = b.phi;
  }
  if (Object.keys(patch).length) { setQuiet(patch); return true; }
  return false;
}

// `navigated`: the state comes from a new URL, so every field shows it, even the one being typed in.
function renderSelector(view, { navigated = false } = {}) {
  const sel = $('selector');
  const needs = view.selector || [];
  const s = app.state, c = app.catalog;
  const runNames = (view.selection && SELECTION_NAMES[view.selection]) || [];
  sel.classList.toggle('hidden', needs.length === 0 && runNames.length === 0);
  renderRunSelection(runNames, s);
  for (const k of ['L', 'eps', 'phi']) $(`sel-${k}`).parentElement.style.display = needs.includes(k) ? '' : 'none';
  for (const k of ['filter', 'window', 'threshold', 'skip']) $(`sel-${k}`).closest('label').style.display = needs.includes(k) ? '' : 'none';
  fillSelect($('sel-L'), c.Ls(), s.L);
  fillSelect($('sel-eps'), s.L !== undefined ? c.epsFor(s.L) : [], s.eps);
  fillSelect($('sel-phi'), s.L !== undefined && s.eps !== undefined ? c.phisFor(s.eps, s.L) : [], s.phi);
  const o = analysisOptions(s);  // what the views send, defaults included
  $('sel-filter').value = o.filter;
  $('sel-window').checked = o.window;
  $('sel-skip').checked = o.skip_sparse;
  // A live refresh re-renders the selector; it must not wipe a threshold the user is typing.
  if (navigated || document.activeElement !== $('sel-threshold')) $('sel-threshold').value = String(o.threshold);
  let note = '';
  if (c.error) note = `run list: ${c.error.message}`;
  else if (!c.loaded) note = 'loading the run list…';
  else {
    const p = s.phi !== undefined ? c.get(s.phi, s.eps, s.L) : null;
    if (p && needs.includes('phi')) note = `${p.total} runs here: ${p.done} done` + (p.queued + p.running ? `, ${p.running} running, ${p.queued} queued` : '') + (p.failed ? `, ${p.failed} failed` : '') + `; ${p.rates.size} shear rates`;
    if (c.truncated) note += ' (run list truncated: the selectors show the first 20 000 runs)';
  }
  $('selector-note').textContent = note;
}

// The run selection of the view (js/selection.js): one chip per chosen filter, a select of the filters the
// view's endpoint takes and a value field.
function renderRunSelection(names, s) {
  $('sel-runs').style.display = names.length ? '' : 'none';
  if (!names.length) return;
  const taken = new Set(names.map((n) => n.name));
  const chosen = Object.entries(selectionOf(s));
  $('sel-runs-chips').innerHTML = chosen.length ? chosen.map(([k, v]) => `<span class="chip" data-name="${esc(k)}"${taken.has(k) ? '' : ' title="this view\'s endpoint does not take this filter"'}>` +
    `${esc(k)} = ${esc(v)}${taken.has(k) ? '' : ' (not used here)'} <button type="button" data-remove="${esc(k)}" title="drop this filter">×</button></span>`).join('')
    : '<span class="muted" id="sel-runs-all">all</span>';
  const pick = $('sel-run-name');
  const current = pick.value;
  pick.innerHTML = names.map((n) => `<option value="${esc(n.name)}" title="${esc(n.description)}">${esc(n.name)}</option>`).join('');
  if (taken.has(current)) pick.value = current;
}

// Suggestions for the value field: the choices of an enumerated filter, the newest sweeps or studies.
async function fillRunValues(names) {
  const name = $('sel-run-name').value;
  const n = names.find((x) => x.name === name);
  let values = (n && n.schema && n.schema.enum) || [];
  try {
    if (name === 'sweep') values = ((await get('sweeps', { limit: 50 })).sweeps || []).map((w) => w.id);
    if (name === 'study') values = ((await get('studies', { limit: 100 })).studies || []).map((w) => w.id);
  } catch { /* suggestions only */ }
  if ($('sel-run-name').value === name) $('sel-run-values').innerHTML = values.map((v) => `<option value="${esc(v)}">`).join('');
}

function wireRunSelection() {
  const apply = (sel) => navigate({ ...selectionPatch(app.state, sel), run: undefined, snap: undefined });
  $('sel-run-add').onclick = () => {
    const name = $('sel-run-name').value, value = $('sel-run-value').value.trim();
    if (!name || value === '') return;
    $('sel-run-value').value = '';
    apply({ ...selectionOf(app.state), [name]: value });
  };
  $('sel-run-value').onkeydown = (e) => { if (e.key === 'Enter') $('sel-run-add').click(); };
  // suggestions are read when the value field is about to be used, not on every render
  const suggest = () => fillRunValues(SELECTION_NAMES[VIEWS[app.state.view].selection] || []);
  $('sel-run-name').onchange = suggest;
  $('sel-run-value').onfocus = suggest;
  $('sel-runs-chips').onclick = (e) => {
    const b = e.target.closest('button[data-remove]');
    if (b) apply({ ...selectionOf(app.state), [b.dataset.remove]: undefined });
  };
}

function wireSelector() {
  wireRunSelection();
  const num = (el) => (el.value === '' ? undefined : Number(el.value));
  $('sel-L').onchange = (e) => {
    const L = num(e.target);
    const eps = app.catalog.epsFor(L).includes(app.state.eps) ? app.state.eps : undefined;
    const phi = eps !== undefined && app.catalog.phisFor(eps, L).includes(app.state.phi) ? app.state.phi : undefined;
    navigate({ L, eps, phi, run: undefined, snap: undefined });
  };
  $('sel-eps').onchange = (e) => {
    const eps = num(e.target);
    const phi = app.catalog.phisFor(eps, app.state.L).includes(app.state.phi) ? app.state.phi : undefined;
    navigate({ eps, phi, run: undefined, snap: undefined });
  };
  $('sel-phi').onchange = (e) => navigate({ phi: num(e.target), run: undefined, snap: undefined });
  // A choice is kept in the URL as made, the default included; the daemon judges its range.
  $('sel-filter').onchange = (e) => navigate({ filter: e.target.value });
  $('sel-window').onchange = (e) => navigate({ window: e.target.checked ? '1' : '0' });
  $('sel-skip').onchange = (e) => navigate({ skip: e.target.checked ? '1' : '0' });
  $('sel-threshold').onchange = (e) => {
    const t = e.target.value === '' ? NaN : Number(e.target.value);
    navigate({ threshold: Number.isFinite(t) ? t : undefined });
  };
}

// --- token ---
function wireToken() {
  const input = $('token'), stateEl = $('token-state');
  const show = () => { stateEl.textContent = getToken() ? 'stored' : ''; };
  input.value = getToken();
  show();
  $('token-save').onclick = () => { setToken(input.value.trim()); show(); };
  $('token-form').onsubmit = (e) => { e.preventDefault(); setToken(input.value.trim()); show(); };
  $('token-clear').onclick = () => { input.value = ''; setToken(''); show(); };
}

// --- health ---
const totalRuns = (h) => Object.values((h && h.runs) || {}).reduce((a, b) => a + b, 0);
const activeRuns = (h) => ((h && h.runs && (h.runs.queued || 0) + (h.runs.running || 0)) || 0);

async function pollHealth() {
  try {
    app.health = await get('health');
    app.healthError = null;
    const h = app.health;
    const r = h.runs || {};
    $('health').innerHTML = `wgserverd ${esc(h.version)} (engine ${esc(h.engine_version)}) · ${esc(h.executor)} executor, ${h.workers} workers` +
      ` · runs: ${r.running || 0} running, ${r.queued || 0} queued, ${r.done || 0} done, ${r.failed || 0} failed, ${r.cancelled || 0} cancelled` +
      ` · auth: ${esc(h.auth)} · up ${fmtDuration(h.uptime_seconds)}` +
      (h.workers === 0 ? ' · <b>no workers: runs stay queued</b>' : '');
  } catch (e) {
    app.health = null;
    if (!app.healthError) reportError(e, 'daemon health');
    app.healthError = e;
    $('health').textContent = `daemon unreachable: ${e.message}`;
  }
}

// --- render ---
function ctxFor(view) {
  return {
    state: app.state,
    catalog: app.catalog,
    health: app.health,
    healthPromise: app.healthPromise,
    getHealth: () => app.health,
    empty: app.health ? totalRuns(app.health) === 0 : false,
    active: activeRuns(app.health) > 0,
    navigate,
    setQuiet,
    reportError,
    width: Math.max(200, $('view').clientWidth - 8),
    rerender: () => render(),
    view,
  };
}

async function render(isRefresh = false) {
  if (app.rendering) { if (!isRefresh) app.pendingRender = true; return; }
  app.rendering = true;
  try {
    if (!isRefresh) { app.stateHash = location.hash; app.state = parseHash(); }
    const view = VIEWS[app.state.view];
    document.querySelectorAll('#tabs a').forEach((a) => a.classList.toggle('active', a.dataset.view === app.state.view));
    document.title = `wetgran — ${view.title}`;
    completePoint(view.selector || []);
    renderSelector(view, { navigated: !isRefresh });
    const el = $('view');
    // the queue view waits for the health answer itself, in parallel with its own requests
    if (!app.health && app.healthPromise && view.id !== 'queue') await app.healthPromise;
    const ctx = ctxFor(view);
    if (!isRefresh) { el.dataset.view = app.state.view; el.dataset.ready = '0'; }
    if (ctx.empty && view.id !== 'queue') {
      el.innerHTML = emptyStoreHtml();
    } else {
      const y = window.scrollY;
      try {
        await view.render(el, ctx, isRefresh);
      } catch (e) {
        el.innerHTML = errorBox(e, `${view.title}`);
        console.error(e);
      }
      if (isRefresh) window.scrollTo(0, y);
    }
    el.dataset.ready = '1';
    el.dataset.hash = app.stateHash;
    el.dataset.readyAt = String(Math.round(performance.now()));
    el.dataset.rendered = String((Number(el.dataset.rendered) || 0) + 1);
  } finally {
    app.rendering = false;
    if (app.pendingRender) { app.pendingRender = false; setTimeout(() => render(), 0); }
  }
}

// --- live refresh: health every 2 s while runs are active (10 s otherwise); views that show live
// data re-render; the run list behind the selectors is reloaded when the store's counts change.
async function tick() {
  await pollHealth();
  const h = app.health;
  const totals = h ? JSON.stringify(h.runs) : '';
  const changed = totals !== app.lastTotals;
  if (changed) {
    app.lastTotals = totals;
    app.catalog.load().then(() => { if (!app.rendering) renderSelector(VIEWS[app.state.view]); }).catch(() => {});
  }
  const view = VIEWS[app.state.view];
  const ctx = ctxFor(view);
  // refresh while the view's data can change, and once when the store changed (e.g. the last run ended)
  if (!app.rendering && ((view.live && view.live(ctx)) || (changed && view.refreshOnChange !== false))) await render(true);
  setTimeout(tick, activeRuns(h) > 0 ? 2000 : 10000);
}

async function start() {
  wireToken();
  wireSelector();
  window.addEventListener('hashchange', () => render());
  window.addEventListener('resize', debounce(() => render(true), 250));
  // The first view renders while the health answer is on its way; the run list behind the
  // selectors loads after it, so that it never competes with the first view's requests.
  app.healthPromise = pollHealth().then(() => { app.lastTotals = app.health ? JSON.stringify(app.health.runs) : ''; });
  const [defaults, names] = await Promise.allSettled([loadAnalysisDefaults(get), loadSelectionNames(get)]);
  if (defaults.status === 'rejected') reportError(defaults.reason, 'analysis defaults (GET /v1/defaults)');
  if (names.status === 'rejected') reportError(names.reason, 'run filters (GET /v1/openapi.json)');
  await render();
  await app.healthPromise;
  try {
    await app.catalog.load();
    // A view that waited for a default point renders again now that the catalog knows the points.
    const view = VIEWS[app.state.view];
    const needs = view.selector || [];
    if (completePoint(needs) || (view.needsCatalog && view.needsCatalog(app.state))) render();
    else renderSelector(view);
  } catch (e) {
    reportError(e, 'run list');
    renderSelector(VIEWS[app.state.view]);
  }
  setTimeout(tick, activeRuns(app.health) > 0 ? 2000 : 10000);
}

start();
