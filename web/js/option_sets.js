// The option sets of the runs a fit pooled: runs of one point made with different protocol options
// (strain, C, dt, …) measure different things, and the page offers to fit each set on its own by adding its
// values to the run selection (js/selection.js). The sets come from the fit's `runs.option_sets` when the
// daemon lists them (entries `{options: {name: value}, runs: count}`), else from the point's done runs
// (GET /v1/runs with the same selection), grouped by their values of the protocol options the fit route
// takes as run filters.
import { esc } from './format.js';

const COUNT_KEYS = ['runs', 'count'];
const count = (e) => COUNT_KEYS.map((k) => e[k]).find((v) => typeof v === 'number') ?? null;

// The sets of the fit's runs block, or null when the block does not list them. An entry without an `options`
// object is read as its option values beside its count.
export function setsFromFit(runsBlock) {
  const list = runsBlock && runsBlock.option_sets;
  if (!Array.isArray(list)) return null;
  const optionsOf = (e) => (e.options && typeof e.options === 'object' ? { ...e.options }
    : Object.fromEntries(Object.entries(e).filter(([k]) => !COUNT_KEYS.includes(k))));
  return list.map((e) => ({ options: optionsOf(e), runs: count(e) }));
}

// The sets of a list of runs (GET /v1/runs records), by their values of `names`; most runs first.
export function setsFromRuns(runs, names) {
  const groups = new Map();
  for (const r of runs) {
    const options = {};
    for (const n of names) if (r.params && r.params[n] !== undefined) options[n] = r.params[n];
    const key = JSON.stringify(options);
    if (!groups.has(key)) groups.set(key, { options, runs: 0 });
    groups.get(key).runs += 1;
  }
  return [...groups.values()].sort((a, b) => b.runs - a.runs);
}

// The sets with only the options whose values differ between them (what tells one set from another).
export function distinguishing(sets) {
  const names = [...new Set(sets.flatMap((s) => Object.keys(s.options)))];
  const differ = names.filter((n) => new Set(sets.map((s) => JSON.stringify(s.options[n]))).size > 1);
  return sets.map((s) => ({ runs: s.runs, options: Object.fromEntries(differ.filter((n) => s.options[n] !== undefined).map((n) => [n, s.options[n]])) }));
}

const setText = (o) => Object.entries(o).map(([k, v]) => `${k} = ${v}`).join(', ');

// The picker: one button per set (its distinguishing values and its run count); '' for fewer than 2 sets.
export function optionSetPicker(sets) {
  if (!sets || sets.length < 2) return '';
  const shown = distinguishing(sets);
  const buttons = shown.map((s, i) => `<button type="button" data-set="${i}" data-options="${esc(JSON.stringify(s.options))}">${esc(setText(s.options))}` +
    `${s.runs !== null ? ` <span class="muted">(${esc(s.runs)} runs)</span>` : ''}</button>`).join(' ');
  return `<div class="notice" id="option-sets">The runs of this fit came in ${sets.length} option sets, and the fit pools them.
    Fit one set on its own: ${buttons}</div>`;
}

// The options of a picker button (what the selection gets).
export const optionsOfButton = (b) => JSON.parse(b.dataset.options || '{}');
