// Small pieces shared by the views: error boxes, the empty-store help, DOM helpers.
import { esc } from './format.js';

export function errorBox(e, what) {
  const msg = e && e.message ? e.message : String(e);
  return `<div class="error" data-error="${esc(e && e.status !== undefined ? e.status : '')}">` +
    `<span>${what ? `<b>${esc(what)}:</b> ` : ''}${esc(msg)}</span></div>`;
}

export function h(tag, attrs = {}, html = '') {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') el.className = v;
    else if (k.startsWith('on')) el.addEventListener(k.slice(2), v);
    else el.setAttribute(k, v === true ? '' : v);
  }
  if (html) el.innerHTML = html;
  return el;
}

// A table that scrolls sideways inside its own box when it is wider than the window.
export const scrollTable = (html) => (html ? `<div class="table-scroll">${html}</div>` : '');

// How to submit a first sweep: the CLI and the raw API.
export function emptyStoreHtml() {
  const origin = esc(location.origin);
  const sweep = '{"phi": [0.70, 0.78], "eps": [0.05], "shear_rate": [0.005, 0.01, 0.02, 0.04], "L": 20, "seeds": 20}';
  return `<div class="panel empty" id="empty-store">
  <h2>The store is empty</h2>
  <p>Nothing has been submitted to this daemon yet. Submit a first sweep — a grid over packing fraction φ,
  capillary energy ε and shear rate γ̇, with 20 seeds per point as in the paper — and the views fill in
  live as the runs finish.</p>
  <h3>With the command-line client</h3>
  <pre>export WETGRAN_SERVER=${origin}
export WETGRAN_TOKEN=…   # only if the daemon runs with --token-file
wgclient sweep --phi 0.70,0.78 --eps 0.05 --shear-rate 0.005,0.01,0.02,0.04 --L 20 --seeds 20 --wait</pre>
  <h3>With curl</h3>
  <pre>curl -sS -X POST ${origin}/v1/sweeps \\
  -H 'Content-Type: application/json' \\
  -H "Authorization: Bearer $TOKEN" \\
  -d '${esc(sweep)}'</pre>
  <p class="muted">The Authorization header is needed only when the daemon runs with <code>--token-file</code>.
  A quick test run (about a second):
  <code>curl -sS -X POST ${origin}/v1/runs -H 'Content-Type: application/json' -d '{"phi":0.7,"eps":0.05,"shear_rate":0.1,"L":8,"seed":1,"strain":1,"strain_skip":0.5,"snapshots":5}'</code></p>
</div>`;
}

// The analysis options the page shows (filter, threshold, window-averaged profiles, skip sparse shear
// rates) and their defaults: the daemon's analysis-option table, read once from GET /v1/defaults before the
// first view renders (loadAnalysisDefaults).
export const ANALYSIS_DEFAULTS = {};

export async function loadAnalysisDefaults(get) {
  const doc = await get('defaults');
  for (const o of doc.analysis_options) ANALYSIS_DEFAULTS[o.name] = o.default;
}

// URL flags: '1'/'true' on, '0'/'false' off, absent: the default.
const flag = (v, dflt) => (v === undefined ? dflt : v === '1' || v === 'true');

// The analysis options in force for a page state: what the URL holds, else the default. Values the
// daemon would refuse are kept, so that its error names them.
export function analysisOptions(s) {
  const d = ANALYSIS_DEFAULTS;
  return {
    filter: s.filter ?? d.filter,
    threshold: s.threshold ?? d.threshold,
    window: flag(s.window, d.window),
    skip_sparse: flag(s.skip, d.skip_sparse),
  };
}

// Query options of /v1/fits, /v1/shear-bands and /v1/runs/{id}/acceptance: every analysis option the page
// shows, always (skip_sparse only to /v1/fits).
export function analysisParams(s, { fit = true } = {}) {
  const o = analysisOptions(s);
  const p = { filter: o.filter, threshold: o.threshold, window: String(o.window) };
  if (fit) p.skip_sparse = String(o.skip_sparse);
  return p;
}

// The analysis options the URL holds, as a tail for links to another view ("&filter=local&window=1"),
// so that following a link keeps the options chosen.
export function analysisHash(s) {
  const q = new URLSearchParams();
  for (const k of ['filter', 'threshold', 'window', 'skip']) if (s[k] !== undefined) q.set(k, String(s[k]));
  const t = q.toString();
  return t ? `&${t}` : '';
}

// The filter a document was computed with, as the daemon echoes it ({mode, threshold, window}).
export function filterText(f = {}) {
  return `${esc(f.mode)} filter, threshold ${esc(f.threshold)}, ${f.window ? 'window-averaged' : 'instantaneous'} profiles`;
}

// Whether runs of the protocol are queued or running where a view looks (any of phi, eps, L may be left
// out), so that a view refreshes only while its data can change. Unknown (run list not loaded): yes.
export function pendingAt(catalog, { phi, eps, L, protocol = 'shear' } = {}) {
  if (!catalog.loaded) return true;
  return catalog.list(protocol).some((p) => (phi === undefined || p.phi === phi) && (eps === undefined || p.eps === eps) &&
    (L === undefined || p.L === L) && (p.queued || 0) + (p.running || 0) > 0);
}

// A point label "φ = 0.78, ε = 0.05, L = 20".
export const pointLabel = (s) => `φ = ${s.phi}, ε = ${s.eps}, L = ${s.L}`;

// Debounce.
export function debounce(fn, ms) {
  let t = null;
  return (...a) => { clearTimeout(t); t = setTimeout(() => fn(...a), ms); };
}
