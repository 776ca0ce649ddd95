// The option sets of a point's runs: runs of one point made with different protocol options (strain, C, dt, …)
// measure different things, so the daemon's fit pools only the set with the most runs (docs/analysis.md, Which
// runs an analysis takes) unless `mix_options=true` asks it to pool every set. The fit's `runs.options` block
// `{mixed, taken, left_out, other_sets: [{options, runs}]}` says which set it took and which it left out; the
// page offers a button per set, which adds that set's values to the run selection (js/selection.js), and one
// that pools every set (URL key `mix=1`, sent as `mix_options=true`) or goes back to the set taken. When the
// block does not list the sets (a fit that pools every set lists none), they come from the point's done runs
// (GET /v1/runs with the same selection), grouped by their values of the protocol options the fit route takes
// as run filters.
import { esc } from './format.js';

// The sets of the fit's runs block, the set taken first (`taken: true`, its count the block's `total`), then
// the other sets as listed; null when the block names no set taken (mixed, or no `options` block).
export function setsFromFit(runsBlock) {
  const o = runsBlock && runsBlock.options;
  if (!o || typeof o !== 'object' || o.mixed || !o.taken || typeof o.taken !== 'object') return null;
  const num = (v) => (typeof v === 'number' ? v : null);
  const others = Array.isArray(o.other_sets) ? o.other_sets : [];
  return [{ options: { ...o.taken }, runs: num(runsBlock.total), taken: true },
    ...others.filter((e) => e && e.options && typeof e.options === 'object').map((e) => ({ options: { ...e.options }, runs: num(e.runs), taken: false }))];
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

// The sets with only the options whose values differ between them (what tells one set from another); the
// other fields of a set (runs, taken) are kept.
export function distinguishing(sets) {
  const names = [...new Set(sets.flatMap((s) => Object.keys(s.options)))];
  const differ = names.filter((n) => new Set(sets.map((s) => JSON.stringify(s.options[n]))).size > 1);
  return sets.map((s) => ({ ...s, options: Object.fromEntries(differ.filter((n) => s.options[n] !== undefined).map((n) => [n, s.options[n]])) }));
}

const setText = (o) => Object.entries(o).map(([k, v]) => `${k} = ${v}`).join(', ');
const runsText = (n) => (n !== null && n !== undefined ? ` <span class="muted">(${esc(n)} runs)</span>` : '');

// The picker ('' for fewer than 2 sets): which set the fit took (or that it pools them all, `mixed`), one
// button per set (its distinguishing values and its run count; the set taken has data-taken) that fits that
// set alone, and a button that pools every set (data-mix="1") or, when mixed, takes the largest set again
// (data-mix="0").
export function optionSetPicker(sets, { mixed = false } = {}) {
  if (!sets || sets.length < 2) return '';
  const shown = distinguishing(sets);
  const buttons = shown.map((s, i) => `<button type="button" data-set="${i}"${s.taken ? ' data-taken="1"' : ''} data-options="${esc(JSON.stringify(s.options))}">${esc(setText(s.options))}` +
    `${runsText(s.runs)}</button>`).join(' ');
  const taken = shown.find((s) => s.taken);
  let what;
  if (mixed) what = `The runs of this point came in ${sets.length} option sets, and the fit pools them all (mix_options).`;
  else if (taken) {
    const left = shown.filter((s) => !s.taken).reduce((n, s) => n + (s.runs || 0), 0);
    what = `The runs of this point came in ${sets.length} option sets. The fit takes only the set with the most runs,
      <b id="option-set-taken">${esc(setText(taken.options))}</b>${runsText(taken.runs)}, and leaves out the other sets (${left} runs).`;
  } else what = `The runs of this point came in ${sets.length} option sets.`;
  const mix = mixed ? '<button type="button" data-mix="0">take the set with the most runs</button>'
    : '<button type="button" data-mix="1">pool every set</button>';
  return `<div class="notice" id="option-sets" data-mixed="${mixed ? 1 : 0}">${what}
    Fit one set on its own: ${buttons} — or ${mix}</div>`;
}

// The options of a picker button (what the selection gets).
export const optionsOfButton = (b) => JSON.parse(b.dataset.options || '{}');
