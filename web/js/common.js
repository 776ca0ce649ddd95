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

// Query options of /v1/fits and /v1/shear-bands from the page state (SPEC §3 filter options).
export function analysisParams(s, { fit = true } = {}) {
  const p = {
    filter: s.filter === 'amplitude' ? 'amplitude' : undefined,
    window: s.window ? 'true' : undefined,
    threshold: s.threshold !== undefined && s.threshold !== 0.3 ? s.threshold : undefined,
  };
  if (fit && s.skip === '1') p.skip_sparse = 'true';
  return p;
}
export const thresholdOf = (s) => (s.threshold > 0 ? s.threshold : 0.3);

// Whether runs are queued or running where a view looks (any of the given keys may be left out), so
// that a view refreshes only while its data can change. Unknown (run list not loaded): yes.
export function pendingAt(catalog, { phi, eps, L } = {}) {
  if (!catalog.loaded) return true;
  return catalog.list().some((p) => (phi === undefined || p.phi === phi) && (eps === undefined || p.eps === eps) &&
    (L === undefined || p.L === L) && (p.queued || 0) + (p.running || 0) > 0);
}

// A point label "φ = 0.78, ε = 0.05, L = 20".
export const pointLabel = (s) => `φ = ${s.phi}, ε = ${s.eps}, L = ${s.L}`;

// Debounce.
export function debounce(fn, ms) {
  let t = null;
  return (...a) => { clearTimeout(t); t = setTimeout(() => fn(...a), ms); };
}
