// Runs of one point and the immutable documents of done runs (result, frame), cached in memory.
import { get } from './api.js';
import { esc, isNum } from './format.js';
import { RUN } from './states.js';

const cache = new Map();
const MAX_CACHED = 12;

// GET once; a done run's result and frame never change.
export function cachedGet(path) {
  if (cache.has(path)) {
    const v = cache.get(path);
    cache.delete(path);
    cache.set(path, v);  // most recently used last
    return v;
  }
  const p = get(path).catch((e) => { cache.delete(path); throw e; });
  cache.set(path, p);
  while (cache.size > MAX_CACHED) cache.delete(cache.keys().next().value);
  return p;
}

// Done runs at (phi, eps, L) that the run selection `sel` ({name: value}, js/selection.js) selects, ordered by
// shear rate then seed.
export async function doneRunsAt(s, sel = {}) {
  const page = await get('runs', { ...sel, phi: s.phi, eps: s.eps, L: s.L, state: RUN.done, limit: 1000 });
  const runs = page.runs || [];
  runs.sort((a, b) => a.params.shear_rate - b.params.shear_rate || a.params.seed - b.params.seed);
  return { runs, more: !!page.next_cursor };
}

export function runPicker(runs, current, id = 'run-pick') {
  const opts = runs.map((r) => `<option value="${esc(r.id)}"${r.id === current ? ' selected' : ''}>γ̇ = ${esc(r.params.shear_rate)}, seed ${esc(r.params.seed)} — ${esc(r.id)}</option>`);
  if (current && !runs.some((r) => r.id === current)) opts.unshift(`<option value="${esc(current)}" selected>${esc(current)}</option>`);
  return `<label>run <select id="${id}">${opts.join('')}</select></label>`;
}

// How a cosine run drives its flow: "F 0.1 → 0 over 60 τ" (a ramp) or "F = 0.02 fixed" (F in F_c).
export function cosineDrive(p) {
  return isNum(p.ramp_time) && p.ramp_time > 0 && isNum(p.force_start)
    ? `F ${p.force_start} → ${p.force_amplitude} over ${p.ramp_time} τ` : `F = ${p.force_amplitude} fixed`;
}
