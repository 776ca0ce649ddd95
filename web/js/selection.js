// Run selection: which runs of a point an analysis takes. The analysis routes (/v1/fits, /v1/shear-bands,
// /v1/universality, /v1/stress-flow) take the run filters of GET /v1/runs — sweep, study and every protocol option of the
// run-parameter table (docs/api.md, Analysis). The page does not list them: it reads them from the daemon's
// OpenAPI document once, before the first view renders — for each route, the query parameters that the route
// and GET /v1/runs both take, but for the point (phi, eps, L), which the selectors above set.
// URL keys: `r.<name>=<value>` (e.g. `r.sweep=ab12…&r.strain=2`), sent as `<name>=<value>`.
import { esc } from './format.js';

const POINT = new Set(['phi', 'eps', 'L']);
const PREFIX = 'r.';

// route ('fits', 'shear-bands', 'universality', 'stress-flow') -> [{name, description, schema}]
export const SELECTION_NAMES = {};

const queryParameters = (doc, path) => (((doc.paths || {})[path] || {}).get || {}).parameters || [];

export async function loadSelectionNames(get) {
  const doc = await get('openapi.json');
  const runFilters = new Set(queryParameters(doc, '/v1/runs').filter((p) => p.in === 'query').map((p) => p.name));
  for (const route of ['fits', 'shear-bands', 'universality', 'stress-flow']) {
    SELECTION_NAMES[route] = queryParameters(doc, `/v1/${route}`)
      .filter((p) => p.in === 'query' && runFilters.has(p.name) && !POINT.has(p.name))
      .map((p) => ({ name: p.name, description: p.description || '', schema: p.schema || {} }));
  }
}

// The selection of a page state: {name: value} of its `r.` keys, in the order of the URL.
export function selectionOf(s) {
  const out = {};
  for (const [k, v] of Object.entries(s)) if (k.startsWith(PREFIX) && v !== '') out[k.slice(PREFIX.length)] = String(v);
  return out;
}

// The query parameters of the selection that `route` takes (all of them, when its names are not known).
export function selectionParams(s, route) {
  const sel = selectionOf(s);
  const names = SELECTION_NAMES[route];
  if (!names) return sel;
  const known = new Set(names.map((n) => n.name));
  return Object.fromEntries(Object.entries(sel).filter(([k]) => known.has(k)));
}

// A state patch that sets the selection to `sel` ({name: value}; a value of undefined drops that name).
export function selectionPatch(s, sel) {
  const patch = {};
  for (const k of Object.keys(s)) if (k.startsWith(PREFIX)) patch[k] = undefined;
  for (const [k, v] of Object.entries(sel)) patch[PREFIX + k] = v === undefined || v === null || v === '' ? undefined : String(v);
  return patch;
}

// The selection as text ("sweep = ab12, strain = 2"), or '' for none.
export function selectionText(sel) {
  return Object.entries(sel).map(([k, v]) => `${k} = ${v}`).join(', ');
}

// The line shown with a result: which runs it is of.
export function selectionNote(s, route) {
  const sel = selectionParams(s, route);
  const t = selectionText(sel);
  return `<p class="selection-note" id="selection-shown" data-selection="${esc(JSON.stringify(sel))}">Runs: ${t
    ? `only those with <b>${esc(t)}</b>` : 'every done run (no run selection)'}</p>`;
}
