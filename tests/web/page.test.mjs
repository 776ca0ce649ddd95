// The results page in a real headless browser (Debian's chromium via playwright-core) against a real
// wgserverd holding tiny finished runs. Every view must render with data (plot elements present,
// values from the API shown), cancel/retry must work with the token, screenshots go to SCREENSHOT_DIR.
// Run by run-tests.sh (CTest: web.page).
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir, mkdtemp, readFile, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { WEB_ROOT, startDaemon } from './daemon.mjs';

const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const SHOTS = process.env.SCREENSHOT_DIR || join(process.cwd(), 'screenshots');
const ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--no-first-run', '--disable-quic'];
const TOKEN = 'web-test-token-4711';
// Tiny runs (L = 8, strain 1) reject almost every snapshot with the paper's local filter; the views
// that need a fit use the amplitude filter on window-averaged profiles.
const FILTER = 'filter=amplitude&window=1';
const API_FILTER = 'filter=amplitude&window=true';
const TINY = { L: 8, strain: 1, strain_skip: 0.25, snapshots: 5 };
// Tiny cosine runs (docs/engine.md, Protocols): the force ramps down from 0.2 to 0 over 60 τ and is held
// at 0 for 20 τ (a hold shorter than the ramp: still a ramp run), so that a flow that arrests late in the ramp
// lasts the arrest window beyond its arrest. The points φ 0.7, L 6 and φ 0.8, L 8 flow and arrest during the
// ramp (a ramp reading); at the other two the flow is never sustained or does not arrest (no F_c).
const COSINE = { protocol: 'cosine', phi: [0.7, 0.8], eps: [0.05], L: [6, 8], force_start: 0.2, force_amplitude: 0, ramp_time: 60,
  time: 80, time_skip: 0, snapshots: 10, seeds: [1, 2] };
// forces held after a fast ramp from a flowing start (the sustained bracket of the point phi 0.7, eps 0.05,
// L 6): at 0 the flow arrests, at 0.15 it flows to the end
const HELD = { protocol: 'cosine', phi: [0.7], eps: [0.05], L: [6], force_start: 0.2, force_amplitude: [0, 0.15], ramp_time: 10,
  time: 60, time_skip: 0, snapshots: 10, seeds: [1] };
// A point whose fits lack numbers, each with the daemon's reason: at φ = 0.4 no bridge ruptures in these
// tiny runs (ν measured cannot be fitted: zero spread), and ε = 0.8 lies outside the theory's 0 < ε < 3/4.
const REASONS = { phi: [0.4], eps: [0.05, 0.8], shear_rate: [0.05, 0.1, 0.2], seeds: [1, 2], ...TINY, L: 6 };
const SHEAR_RUNS = 24, COSINE_RUNS = 8 + 2, REASON_RUNS = 12;

// The page's own formatting, so that expected texts are spelled as the page spells them. Imported as a
// data: URL, which Node always reads as an ES module (a .js file outside a "type": "module" package is read
// as CommonJS by Node 18, Debian 12's Node).
const formatSource = await readFile(join(WEB_ROOT, 'js/format.js'), 'utf8');
const { fmt, fmtPM, fmtDuration, fmtBracket } = await import(`data:text/javascript,${encodeURIComponent(formatSource)}`);

let d;            // the daemon with data
let context, page, profileDir;
const pageErrors = [];
const external = [];  // requests that leave the loopback daemons (the page must work offline)
const analysisRequests = [];  // URLs of the page's requests to the analysis endpoints
const ANALYSIS_PATH = /\/v1\/(fits|shear-bands|runs\/[0-9a-f]{16}\/acceptance)\?/;
let sweepId, cosineSweepId;

async function shot(name) {
  await page.screenshot({ path: join(SHOTS, `${name}.png`), fullPage: true });
}

// Opens a view and waits until it shows the URL's state: a goto that changes only the hash keeps the page, whose
// old view stays marked ready until the route has run, so `ready` is read together with the hash it was drawn for.
async function open(hash, selector) {
  await page.goto(`${d.base}/${hash}`);
  await page.waitForFunction(() => {
    const v = document.getElementById('view');
    return v.dataset.ready === '1' && v.dataset.hash === location.hash;
  }, null, { timeout: 15000 });
  await page.waitForSelector(selector, { timeout: 15000 });
}

const text = (sel) => page.locator(sel).first().innerText();

// Clicks `target` (a selector or a locator) and waits for the view's next render: the hash changes at the
// click, but until the route has run the view is the old one, still marked ready, so waiting on the hash and
// `ready` alone can pass before the new view exists. `readyAt` changes with each render.
// The /v1/fits requests since request `from` that carry the new selection: the old view may still refresh
// (and fetch with the old selection) between the click and the route, so the view's own requests are those
// from the first that `ok` accepts on; at least one, and every one of them accepts.
function fitsOfNewView(from, ok) {
  const fits = requestsSince(from).filter((r) => r.path === '/v1/fits');
  const first = fits.findIndex(ok);
  const mine = first < 0 ? [] : fits.slice(first);
  assert.ok(mine.length && mine.every(ok), fits.map((r) => `${r.path}?${r.q}`).join(' '));
}

async function clickAndRender(target) {
  const before = await page.evaluate(() => document.getElementById('view').dataset.readyAt);
  await (typeof target === 'string' ? page.click(target) : target.click());
  await page.waitForFunction((b) => {
    const v = document.getElementById('view');
    return v.dataset.ready === '1' && v.dataset.readyAt !== b;
  }, before);
}

before(async () => {
  await mkdir(SHOTS, { recursive: true });
  d = await startDaemon({ workers: 2, token: TOKEN });
  const sweep = await d.api('POST', '/v1/sweeps', { phi: [0.7, 0.78], eps: [0.05, 0.1], shear_rate: [0.05, 0.1, 0.2], seeds: [1, 2], ...TINY });
  sweepId = sweep.id;
  cosineSweepId = (await d.api('POST', '/v1/sweeps', COSINE)).id;
  const heldSweepId = (await d.api('POST', '/v1/sweeps', HELD)).id;
  const reasonSweepId = (await d.api('POST', '/v1/sweeps', REASONS)).id;
  for (const id of [sweepId, cosineSweepId, heldSweepId, reasonSweepId])
    await d.waitFor(async () => (await d.api('GET', `/v1/sweeps/${id}?runs=false`)).finished, `sweep ${id} to finish`);
  profileDir = await mkdtemp(join(tmpdir(), 'wetgran-chromium-'));
  context = await chromium.launchPersistentContext(profileDir, {
    executablePath: CHROMIUM, args: ARGS, headless: true, viewport: { width: 1400, height: 1000 },
  });
  page = context.pages()[0] || (await context.newPage());
  page.on('pageerror', (e) => pageErrors.push(e.stack || e.message));
  context.on('request', (r) => {
    if (!/^(http:\/\/127\.0\.0\.1:\d+\/|about:|data:)/.test(r.url())) external.push(r.url());
    if (ANALYSIS_PATH.test(r.url())) analysisRequests.push(r.url());
  });
  page.on('console', (m) => { if (m.type() === 'error' && !/status of 4\d\d/.test(m.text())) pageErrors.push(`console: ${m.text()}`); });
});

after(async () => {
  if (context) await context.close();
  if (profileDir) await rm(profileDir, { recursive: true, force: true });
  if (d) await d.stop();
});

test('queue view: sweep and runs with state, progress and CPU time', async () => {
  await open('#/queue', '#runs-table tbody tr');
  assert.equal(await page.locator('#runs-table tbody tr').count(), SHEAR_RUNS + COSINE_RUNS + REASON_RUNS);
  assert.equal(await text('[data-count=done]'), String(SHEAR_RUNS + COSINE_RUNS + REASON_RUNS));
  assert.equal(await page.locator(`#sweeps-table tr[data-sweep="${sweepId}"]`).count(), 1);
  assert.match(await text(`#sweeps-table tr[data-sweep="${sweepId}"]`), /100 %/);
  const runs = (await d.api('GET', '/v1/runs?limit=1')).runs;
  const row = page.locator(`#runs-table tr[data-run="${runs[0].id}"]`);
  assert.match(await row.innerText(), /done/);
  assert.ok((await row.innerText()).includes(fmtDuration(runs[0].cpu_seconds)), 'CPU time of the run shown');
  // strain (shear) or time (cosine) and dt of every run, as its params give them
  const all = (await d.api('GET', '/v1/runs?limit=100')).runs;
  for (const r of all) {
    const tr = page.locator(`#runs-table tr[data-run="${r.id}"]`);
    const p = r.params;
    assert.equal((await tr.locator('[data-col=length]').innerText()).trim(), p.protocol === 'cosine' ? `${p.time} τ` : String(p.strain), r.id);
    assert.equal((await tr.locator('[data-col=dt]').innerText()).trim(), String(p.dt) + (p.dt_factor !== 1 ? ` × ${p.dt_factor}` : ''), r.id);
  }
  assert.ok(all.some((r) => r.params.protocol === 'cosine') && all.some((r) => r.params.protocol !== 'cosine'), 'both protocols in the table');
  // the sweep's export link gives the CSV of its done runs, one row per snapshot
  const href = await page.locator(`#sweeps-table tr[data-sweep="${sweepId}"] a.export-sweep`).getAttribute('href');
  const csv = await page.evaluate(async (h) => { const r = await fetch(h); return { type: r.headers.get('content-type'), body: await r.text() }; }, href);
  assert.match(csv.type, /^text\/csv/);
  const lines = csv.body.trim().split('\r\n');
  assert.match(lines[0], /^run_id,sweep_id,protocol,phi,eps,shear_rate,L,seed,strain,/);
  assert.equal(lines.length, 1 + SHEAR_RUNS * TINY.snapshots, 'a row per snapshot of every run of the sweep');
  await shot('queue');
});

test('flow curves: both plots, the fit table with the API values, deep link', async () => {
  const fit = await d.api('GET', `/v1/fits?phi=0.7&eps=0.05&L=8&${API_FILTER}`);
  assert.ok(fit.components, 'the daemon fits the tiny runs with the amplitude filter');
  await open(`#/flow?phi=0.7&eps=0.05&L=8&${FILTER}`, '#fit-table');
  assert.equal(await page.locator('#plot-lin .uplot').count(), 1);
  assert.equal(await page.locator('#plot-log .uplot').count(), 1);
  assert.equal(await page.locator('#plot-lin .uplot').getAttribute('data-points'), '9');  // 3 components x 3 rates
  const xy = await text('#fit-table tr[data-component=xy]');
  assert.ok(xy.includes(fmtPM(fit.components.xy.a, fit.components.xy.a_err)), `a_xy in ${xy}`);
  assert.ok(xy.includes(fmtPM(fit.components.xy.b, fit.components.xy.b_err)), `b_xy in ${xy}`);
  assert.ok((await text('#sigma-a')).includes(fmtPM(fit.sigma_a, fit.sigma_a_err)));
  assert.ok((await text('#ratio-na')).includes(fmtPM(fit.theory.ratio_na, fit.theory.ratio_na_err)));
  const legend = await text('#plot-lin .u-legend');
  for (const s of ['σ_xx', 'σ_yy', 'σ_xy', 'fit']) assert.ok(legend.includes(s), `legend has ${s}`);
  assert.equal(await page.locator('#plot-lin .uplot').getAttribute('data-xlabel'), 'shear rate γ̇ (1/τ)');
  assert.equal(await page.locator('#plot-lin .uplot').getAttribute('data-ylabel'), 'stress σ (F_c/D)');
  // the selectors follow the deep link, and choosing another phi changes the URL
  assert.equal(await page.locator('#sel-phi').inputValue(), '0.7');
  // the shear points only: the cosine runs at φ = 0.8 have no flow curve
  assert.deepEqual(await page.locator('#sel-phi option').allTextContents(), ['0.7', '0.78']);
  // Herschel–Bulkley: a fit the daemon flags shows "flagged" and its reasons, not its degenerate n
  let flagged = 0;
  for (const [k, c] of Object.entries(fit.components)) {
    const hb = c.herschel_bulkley;
    const cell = page.locator(`#fit-table tr[data-component=${k}] [data-col=hb]`);
    const shown = await cell.innerText();
    if (hb.flagged) {
      flagged++;
      assert.match(shown, /flagged/, `σ_${k}`);
      assert.ok(!shown.includes(fmtPM(hb.n, hb.n_err)) && !shown.includes(fmt(hb.n, 4)), `σ_${k}: no number for a flagged n (${shown})`);
      if (hb.flags.includes('n_below_1')) assert.match(shown, /n < 1/, `σ_${k}`);
      if (hb.flags.includes('negative_offset')) assert.match(shown, /a < 0/, `σ_${k}`);
      assert.match(await cell.locator('.flagged').getAttribute('title'), new RegExp(`n = ${fmt(hb.n, 3).replace(/[.()×]/g, '\\$&')}`), `σ_${k} tooltip`);
    } else {
      assert.equal(shown.trim(), fmtPM(hb.n, hb.n_err), `σ_${k}`);
    }
  }
  assert.ok(flagged > 0 && fit.components.xy.herschel_bulkley.flagged, 'the tiny runs give a flagged HB fit of σ_xy');
  // the point's export link gives the CSV of its runs under the options in force
  const href = await page.locator('#export-point').getAttribute('href');
  assert.match(href, /^v1\/export\?/);
  const q = new URL(href, d.base).searchParams;
  assert.deepEqual([q.get('phi'), q.get('eps'), q.get('L'), q.get('filter'), q.get('window')], ['0.7', '0.05', '8', 'amplitude', 'true']);
  const csv = await page.evaluate(async (h) => { const r = await fetch(h); return { type: r.headers.get('content-type'), body: await r.text() }; }, href);
  assert.match(csv.type, /^text\/csv/);
  assert.equal(csv.body.trim().split('\r\n').length, 1 + 6 * TINY.snapshots, 'a row per snapshot of the 6 runs of the point');
  await shot('flow');
  await page.selectOption('#sel-phi', '0.78');
  await page.waitForFunction(() => location.hash.includes('phi=0.78'));
  await page.waitForSelector('#fit-table');
  assert.match(await text('#view h2'), /φ = 0\.78/);
});

test('flow curves: API errors are shown, not swallowed', async () => {
  await open('#/flow?phi=0.7&eps=0.05&L=8&filter=local', '#fit-error');  // the literal reading: nothing to fit
  assert.match(await text('#fit-error'), /too few runs/);
  // no fit, but the data: each done run's mean stresses (the export's per-run rows) are plotted
  await page.waitForSelector('#plot-runs .uplot');
  const rows = (await (await fetch(`${d.base}/v1/export?protocol=shear&phi=0.7&eps=0.05&L=8&per=run&format=jsonl&filter=local`)).text())
    .trim().split('\n').map((l) => JSON.parse(l));
  assert.equal(rows.length, 6);
  assert.equal(await page.locator('#plot-runs .uplot').getAttribute('data-points'), String(3 * rows.length), 'σ_xx, σ_yy, σ_xy of every run');
  const plotted = await page.evaluate(() => {
    const u = document.querySelector('#plot-runs').uplot;
    const out = [];
    u.series.forEach((s, i) => { if (i && /^σ_xy, one point per run/.test(s.label)) u.data[i].forEach((y, j) => { if (y !== null) out.push([u.data[0][j], y]); }); });
    return out.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  });
  assert.deepEqual(plotted, rows.map((r) => [r.shear_rate, r.stress_mean_xy]).sort((a, b) => a[0] - b[0] || a[1] - b[1]));
  await open('#/flow?phi=0.5&eps=0.05&L=8', '#view .error');
  assert.match(await text('#view .error'), /404/);
  await shot('flow-error');
});

test('collapse: one series per eps, the line at 1, the paper-axis toggle', async () => {
  const fits = await d.api('GET', `/v1/fits?eps=0.05&L=8&${API_FILTER}`);
  await open(`#/collapse?L=8&${FILTER}`, '#plot-collapse .uplot');
  assert.equal(await page.locator('#plot-collapse .uplot').getAttribute('data-points'), '4');  // 2 phi x 2 eps
  const legend = await text('#plot-collapse .u-legend');
  assert.ok(legend.includes('ε = 0.05') && legend.includes('ε = 0.1'), legend);
  const t = fits.fits.find((f) => f.phi === 0.7).theory;
  const row = await text('#collapse-table tr[data-phi="0.7"][data-eps="0.05"]');
  assert.ok(row.includes(fmtPM(t.ratio_na, t.ratio_na_err)), row);
  assert.ok(row.includes(fmtPM(t.ratio_phi, t.ratio_phi_err)), row);
  await shot('collapse');
  await page.check('input[name=axis][value=phi]');
  await page.waitForFunction(() => location.hash.includes('axis=phi'));
  await page.waitForFunction(() => document.querySelector('#plot-collapse .u-title')?.textContent.includes('φ ν ε'));
  await shot('collapse-paper-axis');
});

test('the reason for every "—": ν measured, ν theory and the ratios in the collapse table', async () => {
  const [f05, f08] = await Promise.all([0.05, 0.8].map((eps) => d.api('GET', `/v1/fits?eps=${eps}&L=6&phi=0.4&${API_FILTER}`)));
  assert.ok(f05.components && f05.theory.nu_measured === null && f05.theory.nu_measured_note, `ν measured not fitted: ${JSON.stringify(f05.theory)}`);
  assert.ok(f08.components && f08.theory.defined === false && f08.theory.reason, `theory undefined: ${JSON.stringify(f08.theory)}`);
  await open(`#/collapse?L=6&${FILTER}`, '#collapse-table table');
  const noteOf = async (sel) => {
    const cell = page.locator(sel);
    assert.equal((await cell.locator('.na').innerText()).replace(/\d+$/, ''), '—', sel);
    const title = await cell.locator('.na').getAttribute('title');
    const n = await cell.locator('.na').getAttribute('data-note');
    assert.equal(await cell.locator('sup').innerText(), n, `${sel}: the visible marker`);
    assert.equal(await page.locator(`#collapse-notes li[data-note="${n}"]`).innerText(), title, `${sel}: the footnote says what the tooltip says`);
    return title;
  };
  const row05 = '#collapse-table tr[data-phi="0.4"][data-eps="0.05"]', row08 = '#collapse-table tr[data-phi="0.4"][data-eps="0.8"]';
  assert.equal(await noteOf(`${row05} [data-col=nu_measured]`), `ν measured: ${f05.theory.nu_measured_note}`);
  for (const col of ['nu', 'sigma_a_pred', 'ratio_na', 'ratio_phi'])
    assert.equal(await noteOf(`${row08} [data-col=${col}]`), `ν theory: ${f08.theory.reason}`, col);
  assert.equal(await page.locator(`${row05} [data-col=nu] .na`).count(), 0, 'a value the daemon gives has no marker');
  const distinct = new Set([f05, f08].filter((f) => f.theory.nu_measured_note).map((f) => `ν measured: ${f.theory.nu_measured_note}`));
  distinct.add(`ν theory: ${f08.theory.reason}`);
  const listed = await page.locator('#collapse-notes li').allInnerTexts();
  assert.deepEqual(new Set(listed), distinct, 'the footnotes are the daemon\'s reasons');
  assert.equal(listed.length, distinct.size, 'one footnote per distinct reason');
  await shot('collapse-reasons');

  // the universality table: ν_shear of a point without shear runs, in the daemon's words
  const uni = await d.api('GET', '/v1/universality');
  const bare = uni.points.find((p) => p.nu_shear === null);
  assert.ok(bare, 'a cosine point without shear runs');
  const why = bare.warnings.find((w) => w.startsWith('nu_shear'));
  assert.ok(why, `the daemon says why ν_shear is null: ${JSON.stringify(bare.warnings)}`);
  await open('#/universality', '#uni-table');
  const cell = page.locator(`${rowSel(bare)} [data-col=nu_shear] .na`);
  assert.equal(await cell.getAttribute('title'), why);
  assert.ok((await text('#uni-notes')).includes(why));
});

// Independent re-implementation of the amplitude filter (docs/analysis.md) for the cross-check.
function acceptedCount(result, t = 0.3) {
  const { shear_rate: gd, L } = result.params;
  let n = 0;
  for (const s of result.snapshots) {
    if (!s.window) continue;  // the first snapshot has no window
    const ok = s.window.v_y.every((u, k) => Math.abs(u - gd * ((k + 0.5) * L / 10 - L / 2)) <= t * Math.abs(gd) * L / 2);
    if (ok) n++;
  }
  return n;
}

test('shear bands: probability per eps, the profile of one run with accepted/rejected snapshots', async () => {
  const bands = await d.api('GET', `/v1/shear-bands?eps=0.05&L=8&${API_FILTER}`);
  const runs = (await d.api('GET', '/v1/runs?phi=0.7&eps=0.05&L=8&shear_rate=0.05&state=done')).runs;
  assert.equal(runs.length, 2);
  const results = await Promise.all(runs.map((r) => d.api('GET', `/v1/runs/${r.id}/result`)));
  // the page's rule agrees with the daemon's counts at this shear rate
  const apiRate = bands.points.find((p) => p.phi === 0.7).by_shear_rate.find((r) => r.shear_rate === 0.05);
  assert.equal(results.reduce((n, r) => n + acceptedCount(r), 0), apiRate.accepted);

  await open(`#/bands?phi=0.7&eps=0.05&L=8&run=${runs[0].id}&${FILTER}`, '#run-verdict');
  assert.equal(await page.locator('#plot-bands .uplot').count(), 1);
  for (const id of ['#plot-profile', '#plot-rel', '#plot-worst']) assert.equal(await page.locator(`${id} .uplot`).count(), 1, id);
  const verdict = await text('#run-verdict');
  const windowed = results[0].snapshots.filter((s) => s.window).length;  // 4 of the 5: the first has none
  assert.equal(windowed, 4);
  assert.ok(verdict.includes(`${acceptedCount(results[0])} of ${windowed} snapshots accepted`), verdict);
  assert.ok((await text('#bands-table')).includes('0.05'));
  const before = await text('#snap-label');
  await page.click('#snap-next');
  await page.waitForFunction((b) => document.getElementById('snap-label').textContent !== b, before);
  assert.match(await page.evaluate(() => location.hash), /snap=\d/);
  assert.match(await text('#plot-profile'), /±30 %/);
  await shot('bands');

  // another threshold: the page passes it to the daemon and uses it for the run's snapshots
  const bands5 = await d.api('GET', `/v1/shear-bands?eps=0.05&L=8&threshold=0.5&${API_FILTER}`);
  const rate5 = bands5.points.find((p) => p.phi === 0.7).by_shear_rate.find((r) => r.shear_rate === 0.05);
  assert.equal(results.reduce((n, r) => n + acceptedCount(r, 0.5), 0), rate5.accepted);
  await page.fill('#sel-threshold', '0.5');
  await page.press('#sel-threshold', 'Enter');
  await page.waitForFunction(() => location.hash.includes('threshold=0.5'));
  await page.waitForFunction(() => /threshold 0\.5/.test(document.getElementById('run-verdict')?.textContent || ''));
  assert.ok((await text('#run-verdict')).includes(`${acceptedCount(results[0], 0.5)} of ${windowed} snapshots accepted`));
  assert.ok((await text('#bands-table')).includes(`${rate5.accepted}/${rate5.rejected}`));
});

// The analysis requests the page made since `from` (an index into `analysisRequests`).
function requestsSince(from) {
  return analysisRequests.slice(from).map((u) => ({ path: new URL(u).pathname, q: new URL(u).searchParams }));
}
// Every analysis request carries every analysis option the page shows, with the values in force.
function assertSentEverything(reqs, { filter, threshold, window }) {
  assert.ok(reqs.length > 0, 'the view asked the daemon');
  for (const { path, q } of reqs) {
    assert.equal(q.get('filter'), filter, `filter sent to ${path}?${q}`);
    assert.equal(Number(q.get('threshold')), threshold, `threshold sent to ${path}?${q}`);
    assert.equal(q.get('window'), String(window), `window sent to ${path}?${q}`);
    if (path === '/v1/fits') assert.ok(q.has('skip_sparse'), `skip_sparse sent to ${path}?${q}`);
  }
}
const rowOf = (bands, phi, rate) => bands.points.find((p) => p.phi === phi).by_shear_rate.find((r) => r.shear_rate === rate);

// The filter the user chose, or none (the daemon's default): the page shows what the daemon computed
// under exactly that filter -- the run's verdicts, the shear-band counts, the fit.
for (const choice of [{ name: 'the default (no filter chosen)', hash: '', api: '' }, { name: 'filter=local', hash: '&filter=local', api: 'filter=local' }]) {
  test(`analysis options, ${choice.name}: verdicts, shear bands and fit are the daemon's under that filter`, async () => {
    const runs = (await d.api('GET', '/v1/runs?phi=0.7&eps=0.05&L=8&state=done')).runs;
    const verdicts = async (id, q) => d.api('GET', `/v1/runs/${id}/acceptance?${q}`);
    // a run on which the two filters disagree, so that showing the other filter's verdicts cannot pass
    let run = null;
    for (const r of runs) {
      const [dflt, local] = await Promise.all([verdicts(r.id, ''), verdicts(r.id, 'filter=local')]);
      if (dflt.accepted !== local.accepted) { run = r; break; }
    }
    assert.ok(run, 'a run whose verdicts differ between the default and the local filter');
    const acc = await verdicts(run.id, choice.api);
    const bands = await d.api('GET', `/v1/shear-bands?eps=0.05&L=8&${choice.api}`);
    const other = await d.api('GET', `/v1/shear-bands?eps=0.05&L=8&${choice.api ? '' : 'filter=local'}`);
    const rate = rowOf(bands, 0.7, run.params.shear_rate);
    assert.notEqual(rate.accepted, rowOf(other, 0.7, run.params.shear_rate).accepted, 'the filters disagree on the shear-band counts');
    const inForce = { filter: acc.filter.mode, threshold: acc.filter.threshold, window: acc.filter.window };

    let from = analysisRequests.length;
    await open(`#/bands?phi=0.7&eps=0.05&L=8&run=${run.id}${choice.hash}`, '#run-verdict');
    const verdict = await text('#run-verdict');
    assert.ok(verdict.includes(`${acc.accepted} of ${acc.total} snapshots accepted`), `${verdict} (daemon: ${acc.accepted} of ${acc.total})`);
    assert.ok(verdict.includes(`${acc.filter.mode} filter`), verdict);
    const cell = (n, v) => ({ has: page.locator(`td:nth-child(${n})`, { hasText: new RegExp(`^${String(v).replace('.', '\\.')}$`) }) });
    const rateRow = await page.locator('#bands-table tbody tr').filter(cell(1, 0.7)).filter(cell(2, run.params.shear_rate)).first().innerText();
    assert.ok(rateRow.includes(`${rate.accepted}/${rate.rejected}`), `${rateRow} (daemon: ${rate.accepted}/${rate.rejected})`);
    for (const sn of acc.snapshots) {
      const want = !sn.judged ? 'skipped' : sn.accepted ? 'accepted' : 'rejected';
      assert.equal(await page.locator(`#snap-table tr[data-index="${sn.index}"]`).getAttribute('data-verdict'), want, `snapshot ${sn.index}`);
    }
    // the verdict table (a row per snapshot: 150 in the paper's runs) is collapsed until asked for
    assert.equal(await page.locator('#snap-table').isVisible(), false, 'the verdict table is collapsed');
    assert.match(await text('#snap-details summary'), new RegExp(`${acc.snapshots.length} rows`));
    await page.click('#snap-details summary');
    assert.equal(await page.locator('#snap-table').isVisible(), true, 'a click shows it');
    assert.equal(await page.locator('#sel-filter').inputValue(), acc.filter.mode);
    assert.equal(Number(await page.locator('#sel-threshold').inputValue()), acc.filter.threshold);
    assert.equal(await page.locator('#sel-window').isChecked(), acc.filter.window);
    assertSentEverything(requestsSince(from), inForce);
    await shot(`bands-${choice.api ? 'local' : 'default'}`);

    // the flow view of the point: the daemon's fit under that filter, or its reason for having none
    const fit = await d.api('GET', `/v1/fits?phi=0.7&eps=0.05&L=8&window=true&${choice.api}`);
    assert.equal(fit.filter.mode, acc.filter.mode);
    from = analysisRequests.length;
    await open(`#/flow?phi=0.7&eps=0.05&L=8&window=1${choice.hash}`, '#fit-filter');
    assert.ok((await text('#fit-filter')).includes(`${fit.filter.mode} filter`));
    if (fit.components) {
      assert.equal(await page.locator('#fit-error').count(), 0, 'the daemon fits, the page shows the fit');
      assert.ok((await text('#sigma-a')).includes(fmtPM(fit.sigma_a, fit.sigma_a_err)));
    } else {
      assert.ok((await text('#fit-error')).includes(fit.error), `${await text('#fit-error')} (daemon: ${fit.error})`);
    }
    // the flow view's own requests (a live refresh of the previous view may still be finishing)
    assertSentEverything(requestsSince(from).filter((r) => r.path === '/v1/fits'), { ...inForce, window: true });
  });
}

test('error against run time: points, projection and the times to 5 % and 1 %', async () => {
  const fit = await d.api('GET', `/v1/fits?phi=0.78&eps=0.05&L=8&${API_FILTER}`);
  const e = fit.error_vs_cpu;
  await open(`#/cost?phi=0.78&eps=0.05&L=8&${FILTER}`, '#plot-cost .uplot');
  assert.ok((await text('#t5')).includes(fmtDuration(e.cpu_seconds_to_5pct)));
  assert.ok((await text('#t1')).includes(fmtDuration(e.cpu_seconds_to_1pct)));
  assert.ok((await text('#cpu-spent')).includes(fmtDuration(e.cpu_seconds_spent)));
  assert.ok(Number(await page.locator('#plot-cost .uplot').getAttribute('data-points')) >= 1);
  assert.match(await text('#plot-cost .u-legend'), /c\/√t projection/);
  await shot('cost');
});

test('snapshot: the final frame drawn to scale with bridges and the force network', async () => {
  const run = (await d.api('GET', '/v1/runs?phi=0.78&eps=0.05&L=8&shear_rate=0.2&state=done&limit=1')).runs[0];
  const frame = await d.api('GET', `/v1/runs/${run.id}/frame`);
  await open(`#/snapshot?phi=0.78&eps=0.05&L=8&run=${run.id}`, '#snapshot-canvas[data-disks]');
  const c = page.locator('#snapshot-canvas');
  assert.equal(await c.getAttribute('data-disks'), String(frame.x.length));
  assert.equal(await c.getAttribute('data-forces'), String(frame.forces.length));
  assert.equal(await c.getAttribute('data-bridges'), String(frame.bridges.length));
  assert.match(await text('#frame-info'), new RegExp(`${frame.x.length}: `));
  // pixels: mostly drawn on, with both attractive (blue) and repulsive (red/orange) force colours
  const px = await page.evaluate(() => {
    const cv = document.getElementById('snapshot-canvas');
    const data = cv.getContext('2d').getImageData(0, 0, cv.width, cv.height).data;
    let white = 0, blue = 0, red = 0;
    for (let i = 0; i < data.length; i += 4) {
      const [r, g, b] = [data[i], data[i + 1], data[i + 2]];
      if (r > 250 && g > 250 && b > 250) white++;
      if (b > 140 && r < 90 && g < 120) blue++;
      if (r > 140 && b < 90 && g < 200) red++;
    }
    return { white, blue, red, total: data.length / 4 };
  });
  assert.ok(px.white < 0.7 * px.total, `canvas drawn on (${JSON.stringify(px)})`);
  const fs = frame.forces.map((f) => f[2]);
  if (fs.some((f) => f < 0)) assert.ok(px.blue > 50, `attractive forces drawn (${JSON.stringify(px)})`);
  if (fs.some((f) => f > 0)) assert.ok(px.red > 50, `repulsive forces drawn (${JSON.stringify(px)})`);
  await shot('snapshot');
  await page.uncheck('#opt-forces');
  await page.waitForFunction(() => document.getElementById('snapshot-canvas')?.dataset.forces === '0');
  await shot('snapshot-no-forces');
});

// Independent re-implementation of the profile fit: least-squares A of A cos(2πx/L) through the 10 stripe
// velocities at the stripe centres x_k = (k + ½) L/10 (docs/result-format.md).
function cosineAmplitude(vy) {
  let num = 0, den = 0;
  vy.forEach((v, k) => {
    const c = Math.cos((2 * Math.PI * (k + 0.5)) / 10);
    num += v * c;
    den += c * c;
  });
  return num / den;
}
const finite = (v) => typeof v === 'number' && Number.isFinite(v);
const rowSel = (p) => `#uni-table tr[data-phi="${p.phi}"][data-eps="${p.eps}"][data-l="${p.L}"]`;

test('universality: the Fig. 2 families and the B fit from the API, one cosine run with its profile and V/F plot', async () => {
  const uni = await d.api('GET', '/v1/universality');
  assert.ok(uni.points.length >= 1, `the tiny cosine runs give a critical force: ${JSON.stringify(uni)}`);
  await open('#/universality', '#uni-table');
  for (const id of ['#plot-nu-phi', '#plot-nu-eps', '#plot-nu-L']) assert.equal(await page.locator(`${id} .uplot`).count(), 1, id);
  // every nu_cosine and nu_shear of the document is a marker on each family plot
  const markers = uni.points.filter((p) => finite(p.nu_cosine)).length + uni.points.filter((p) => finite(p.nu_shear)).length;
  for (const id of ['#plot-nu-phi', '#plot-nu-eps', '#plot-nu-L'])
    assert.equal(await page.locator(`${id} .uplot`).getAttribute('data-points'), String(markers), id);
  assert.ok((await text('#plot-nu-phi .u-legend')).includes('ε = 0.05'));
  // Eq. 2 (B of the paper) is a curve over the whole x axis, not a line through the points, and it is the
  // daemon's nu_theory at every point
  for (const id of ['#plot-nu-phi', '#plot-nu-eps']) {
    const curves = await page.evaluate((sel) => {
      const u = document.querySelector(sel).uplot;
      return u.series.map((s, i) => ({ s, i })).filter(({ s, i }) => i && /^Eq\. 2 \(B = 0\.2\)/.test(s.label)).map(({ i }) => {
        const xs = u.data[0].filter((x, j) => u.data[i][j] !== null);
        return { n: xs.length, first: xs[0], last: xs[xs.length - 1], min: u.scales.x.min, max: u.scales.x.max };
      });
    }, id);
    assert.ok(curves.length >= 1, `${id}: an Eq. 2 curve`);
    for (const c of curves) {
      assert.ok(c.n >= 100, `${id}: Eq. 2 drawn at ${c.n} points`);
      assert.ok(Math.abs(c.first - c.min) <= 1e-9 * Math.abs(c.min) && Math.abs(c.last - c.max) <= 1e-9 * Math.abs(c.max), `${id}: from ${c.first} to ${c.last} on an axis ${c.min}..${c.max}`);
    }
  }
  const atPoints = await page.evaluate(async (doc) => {
    const { eq2: f } = await import('./js/eq2.js');
    return doc.points.filter((p) => typeof p.nu_theory === 'number').map((p) => [f(p.phi, p.eps, doc.B_paper, doc.phi_rcp), p.nu_theory]);
  }, uni);
  assert.ok(atPoints.length > 0);
  for (const [page_, daemon] of atPoints) assert.ok(Math.abs(page_ - daemon) <= 1e-9 * Math.abs(daemon), `Eq. 2: page ${page_}, daemon ${daemon}`);
  assert.equal(await page.locator('#plot-nu-eps .uplot').getAttribute('data-xlabel'), 'capillary energy ε (F_c D)');
  // the fit beside the paper's, and every point's numbers as the API gives them
  assert.ok((await text('#uni-B-paper')).includes(fmtPM(uni.B_paper, uni.B_paper_err)));
  if (finite(uni.B)) {
    // B with the error the document says is shown (scaled by sqrt(chi2_dof) above 1), labelled
    assert.ok((await text('#uni-B')).includes(fmtPM(uni.B, uni.B_err_scaled)), await text('#uni-B'));
    assert.ok((await text('#uni-B-err-shown')).includes(`error ${uni.B_err_shown}`), await text('#uni-B-err-shown'));
  }
  assert.ok((await text('#uni-used')).startsWith(`${uni.points_used} of ${uni.points.length}`));
  // the critical force and the unit of force have different names on screen
  const head = await text('#uni-table thead');
  assert.ok(head.includes('Fc (Fcap)') && head.includes('Fc ramp (Fcap)'), head);
  assert.ok(!/Fc \(Fc( units)?\)/.test(head), `no "F_c (F_c)": ${head}`);
  assert.equal(await page.locator('#uni-table tbody tr').count(), uni.points.length);
  for (const p of uni.points) {
    const row = await text(rowSel(p));
    for (const want of [fmtPM(p.F_c, p.F_c_err), fmtPM(p.nu_cosine, p.nu_cosine_err), fmt(p.nu_theory, 4), fmtPM(p.nu_shear, p.nu_shear_err),
      fmtPM(p.ratio, p.ratio_err), fmtBracket(p.sustained.F_low, p.sustained.F_high), fmtPM(p.F_c_ramp, p.F_c_ramp_err)])
      assert.ok(row.includes(want), `${want} in ${row}`);
    assert.equal((await text(`${rowSel(p)} [data-col=reading]`)).trim(), p.reading);
    // every warning of the point (a ramp reading, disagreeing ramp rates, ...) is on the page, not only in JSON
    for (const w of p.warnings) assert.ok(row.includes(w), `${w} in ${row}`);
  }
  const held = uni.points.find((p) => p.phi === 0.7 && p.eps === 0.05 && p.L === 6);
  assert.ok(held && finite(held.sustained.F_low), `the held runs give a bracket: ${JSON.stringify(held && held.sustained)}`);
  assert.equal(held.reading, 'sustained', `the held bracket is the point's F_c: ${JSON.stringify(held)}`);
  assert.equal(held.F_c, (held.sustained.F_low + held.sustained.F_high) / 2);
  for (const p of uni.points.filter((q) => q !== held)) assert.equal(p.reading, 'ramp', 'ramps only: the ramp reading');
  await shot('universality');

  // L chosen: the page shows the document of that L
  const uni8 = await d.api('GET', '/v1/universality?L=8');
  await page.selectOption('#uni-L', '8');
  await page.waitForFunction(() => /[?&]L=8(&|$)/.test(location.hash) && document.getElementById('view').dataset.ready === '1' &&
    /L = 8/.test(document.getElementById('uni-fit')?.textContent || ''));
  assert.match(await text('#uni-fit'), /B fitted \(L = 8\)/);
  if (finite(uni8.B)) assert.ok((await text('#uni-B')).includes(fmtPM(uni8.B, uni8.B_err_scaled)));

  // one run of the last point: chosen from the table, its profile and its V and F against time
  const point = uni8.points[uni8.points.length - 1];
  await page.click(rowSel(point));
  await page.waitForFunction((p) => document.getElementById('view').dataset.ready === '1' && !!document.getElementById('run-info') &&
    (document.getElementById('uni-run-title')?.textContent || '').includes(`φ = ${p.phi}, ε = ${p.eps}, L = ${p.L}`), point);
  assert.match(await text('#uni-run-title'), new RegExp(`φ = ${point.phi}, ε = ${point.eps}, L = ${point.L}`));
  const runs = (await d.api('GET', `/v1/runs?protocol=cosine&phi=${point.phi}&eps=${point.eps}&L=${point.L}&state=done`)).runs;
  assert.equal(runs.length, 2, 'two seeds');
  assert.equal(await page.locator('#uni-run-pick option').count(), runs.length);
  const runId = await page.locator('#uni-run-pick').inputValue();
  assert.ok(runs.some((r) => r.id === runId), runId);
  if ((point.run_ids || []).length) assert.ok(point.run_ids.includes(runId), 'the run shown first is one averaged into F_c');
  for (const r of point.ramps || []) if (finite(r.F_c)) assert.ok((await text('#point-ramps')).includes(fmtPM(r.F_c, r.F_c_err)), `ramp ${r.rate}`);
  const result = await d.api('GET', `/v1/runs/${runId}/result`);
  assert.equal(await page.locator('#plot-profile .uplot').getAttribute('data-points'), '10');
  for (const id of ['#plot-V', '#plot-F']) assert.equal(await page.locator(`#plot-vf ${id} .uplot`).count(), 1, id);
  // the profile shown is the first snapshot's window mean (the first snapshot with a window), its fit A
  const k = result.snapshots.findIndex((sn) => sn.window);
  assert.ok(k >= 0, 'a snapshot with a window');
  assert.equal(await text('#uni-snap-label'), `snapshot ${k + 1}/${result.snapshots.length}, t = ${fmt(result.snapshots[k].time, 4)} τ`);
  const A = cosineAmplitude(result.snapshots[k].window.v_y);
  assert.ok((await text('#profile-A')).includes(`A = ${fmt(A, 4)} D/τ`), `${await text('#profile-A')} (A = ${A})`);
  const arrest = result.summary.arrest;
  assert.equal(await page.locator('#run-info').getAttribute('data-arrested'), String(arrest.arrested));
  const vf = page.locator('#plot-vf');
  if (arrest.arrested) {
    const shown = await text('#run-arrest');
    assert.ok(shown.includes(`${fmt(arrest.time, 4)} τ`) && shown.includes(`${fmt(arrest.force, 4)} F`), `${shown} (${JSON.stringify(arrest)})`);
    assert.equal(Number(await vf.getAttribute('data-arrest-time')), arrest.time, 'the arrest marked on the V and F plots');
    assert.equal(Number(await vf.getAttribute('data-arrest-force')), arrest.force);
  } else {
    assert.match(await text('#run-arrest'), /did not arrest/);
    assert.equal(await vf.getAttribute('data-arrest-time'), '');
  }
  assert.ok((await text('#run-V-mean')).includes(fmt(result.summary.V_mean, 4)));
  // the stepper moves through the snapshots and keeps the choice in the URL
  await page.click('#uni-snap-next');
  await page.waitForFunction((j) => location.hash.includes(`snap=${j}`), k + 1);
  const A2 = cosineAmplitude(result.snapshots[k + 1].window.v_y);
  assert.ok((await text('#profile-A')).includes(`A = ${fmt(A2, 4)} D/τ`), `${await text('#profile-A')} (A = ${A2})`);
  await shot('universality-run');
});

test('queue: live progress, cancel needs the token, cancel and retry work', async () => {
  // three long runs on two workers: two run, one waits
  const long = [];
  for (const seed of [101, 102, 103])
    long.push(await d.api('POST', '/v1/runs', { phi: 0.7, eps: 0.05, shear_rate: 0.1, seed, L: 12, strain: 3000, strain_skip: 1, snapshots: 5 }));
  await d.waitFor(async () => {
    const s = await d.api('GET', '/v1/health');
    return s.runs.running === 2 && s.runs.queued === 1;
  }, 'two running and one queued run');
  const queued = (await d.api('GET', '/v1/runs?state=queued')).runs[0];
  await page.evaluate(() => localStorage.removeItem('wetgran.token'));
  await open('#/queue', '#running-table tbody tr');
  assert.equal(await page.locator('#running-table tbody tr').count(), 2);
  // progress advances while the page refreshes by itself
  await page.waitForFunction(() => [...document.querySelectorAll('#running-table tbody tr')].some((tr) => tr.dataset.state === 'running' && !/(^|\s)0 %/.test(tr.innerText) && tr.querySelector('[data-col=eta]').innerText.trim() !== '—'), null, { timeout: 20000 });
  await shot('queue-live');

  // without the token the daemon refuses, and the page says so
  const qrow = () => page.locator(`#runs-table tr[data-run="${queued.id}"]`);
  await qrow().locator('button[data-action=cancel]').click();
  await page.waitForSelector('#errors .error');
  assert.match(await text('#errors .error'), /401/);
  assert.equal((await d.api('GET', `/v1/runs/${queued.id}`)).state, 'queued');
  await page.locator('#errors .error .close').click();

  // with the token it is cancelled
  await page.fill('#token', TOKEN);
  await page.click('#token-save');
  assert.equal(await page.evaluate(() => localStorage.getItem('wetgran.token')), TOKEN);
  await qrow().locator('button[data-action=cancel]').click();
  await page.waitForFunction((id) => document.querySelector(`#runs-table tr[data-run="${id}"]`)?.dataset.state === 'cancelled', queued.id);
  assert.equal((await d.api('GET', `/v1/runs/${queued.id}`)).state, 'cancelled');
  assert.match(await text('#queue-message'), /cancelled/);

  // retry puts it back in the queue; cancel it again
  await qrow().locator('button[data-action=retry]').click();
  await page.waitForFunction((id) => document.querySelector(`#runs-table tr[data-run="${id}"]`)?.dataset.state === 'queued', queued.id);
  await qrow().locator('button[data-action=cancel]').click();
  await page.waitForFunction((id) => document.querySelector(`#runs-table tr[data-run="${id}"]`)?.dataset.state === 'cancelled', queued.id);

  // cancel the running ones from the "running now" table
  for (let i = 0; i < 2; i++) {
    const b = page.locator('#running-table button[data-action=cancel]').first();
    const id = await b.getAttribute('data-id');
    await b.click();
    await page.waitForFunction((rid) => !document.querySelector(`#running-table tr[data-run="${rid}"]`), id);
    assert.equal((await d.api('GET', `/v1/runs/${id}`)).state, 'cancelled');
  }
  for (const r of long) assert.equal((await d.api('GET', `/v1/runs/${r.id}`)).state, 'cancelled');
  await shot('queue-cancelled');
});

test('queue: a whole sweep is cancelled and retried from its row', async () => {
  // the token is saved by the previous test; long runs so that the sweep is still unfinished when cancelled
  const sweep = await d.api('POST', '/v1/sweeps', { phi: [0.7], eps: [0.05], shear_rate: [0.1], seeds: [201, 202, 203], L: 12,
    strain: 3000, strain_skip: 1, snapshots: 5 });
  const row = () => page.locator(`#sweeps-table tr[data-sweep="${sweep.id}"]`);
  await open('#/queue', `#sweeps-table tr[data-sweep="${sweep.id}"] button[data-action=cancel-sweep]`);
  assert.equal(await row().locator('button[data-action=retry-sweep]').count(), 0, 'nothing to retry yet');
  await row().locator('button[data-action=cancel-sweep]').click();
  await page.waitForFunction((id) => /3 cancelled/.test(document.querySelector(`#sweeps-table tr[data-sweep="${id}"]`)?.innerText || ''), sweep.id);
  assert.equal((await d.api('GET', `/v1/sweeps/${sweep.id}?runs=false`)).counts.cancelled, 3);
  assert.match(await text('#queue-message'), new RegExp(`sweep ${sweep.id}: 3 runs cancelled`));
  // progress counts the done runs of the planned ones: a cancelled sweep is not at 100 %, and says it is cancelled
  const after = await d.api('GET', `/v1/sweeps/${sweep.id}?runs=false`);
  const progress = Number(await row().locator('.sweep-progress [data-progress]').getAttribute('data-progress'));
  assert.equal(progress, (after.counts.done || 0) / after.total);
  assert.doesNotMatch(await row().locator('.sweep-progress').innerText(), /100 %/);
  assert.equal(await row().locator('[data-sweep-state=cancelled]').count(), 1, 'labelled cancelled');
  await row().locator('button[data-action=retry-sweep]').click();
  await page.waitForFunction((id) => !/cancelled/.test(document.querySelector(`#sweeps-table tr[data-sweep="${id}"]`)?.innerText || 'cancelled'), sweep.id);
  const again = (await d.api('GET', `/v1/sweeps/${sweep.id}?runs=false`)).counts;
  assert.equal((again.queued || 0) + (again.running || 0), 3, JSON.stringify(again));
  await row().locator('button[data-action=cancel-sweep]').click();  // leave the workers free for the next tests
  await page.waitForFunction((id) => /3 cancelled/.test(document.querySelector(`#sweeps-table tr[data-sweep="${id}"]`)?.innerText || ''), sweep.id);
});

test('empty store shows how to submit; 1,000 runs load fast and paginate', async () => {
  const e = await startDaemon({ workers: 0, name: 'empty daemon' });
  try {
    await page.goto(`${e.base}/`);
    await page.waitForSelector('#empty-store');
    const help = await text('#empty-store');
    assert.match(help, /wgclient sweep/);
    assert.match(help, /curl -sS -X POST .*\/v1\/sweeps/);
    await page.screenshot({ path: join(SHOTS, 'empty.png'), fullPage: true });

    // 1,000 queued runs (no workers): the queue view shows the first page quickly
    const grid = { phi: [0.6, 0.62, 0.64, 0.66, 0.68, 0.7, 0.72, 0.74, 0.76, 0.78], eps: 0.05, shear_rate: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1], L: 20, seeds: 10 };
    const sw = await e.api('POST', '/v1/sweeps', grid);
    assert.equal(sw.total, 1000);
    // best of three loads, so that a machine busy with other tests does not decide the result
    const BUDGET = Number(process.env.WEB_LOAD_BUDGET_MS || 1000);
    const times = [];
    for (let k = 0; k < 3; k++) {
      await page.goto('about:blank');
      await page.goto(`${e.base}/#/queue`);
      await page.waitForSelector('#runs-table tbody tr');
      await page.waitForFunction(() => document.getElementById('view').dataset.ready === '1');
      // from the navigation start to the first complete render of the view, as the page measures it
      times.push(Number(await page.locator('#view').getAttribute('data-ready-at')));
      assert.equal(await page.locator('#runs-table tbody tr').count(), 100);
      if (times[k] < BUDGET) break;
    }
    const ms = Math.min(...times);
    console.log(`queue view with 1,000 runs rendered ${times.join(', ')} ms after navigation start`);
    assert.ok(ms < BUDGET, `queue view with 1,000 runs rendered after ${times.join(', ')} ms (budget ${BUDGET} ms)`);
    await page.click('#runs-next');
    await page.waitForFunction(() => location.hash.includes('cursor='));
    await page.waitForFunction(() => document.querySelectorAll('#runs-table tbody tr').length === 100);
    await page.screenshot({ path: join(SHOTS, 'queue-1000.png') });

    // a store without cosine runs: the universality view says how to make a critical force
    await page.goto(`${e.base}/#/universality`);
    await page.waitForSelector('#uni-empty');
    assert.match(await text('#uni-empty'), /wgclient sweep --protocol cosine/);
    // and the stress-control view how to submit stress runs
    await page.goto(`${e.base}/#/stress`);
    await page.waitForSelector('#stress-empty');
    assert.match(await text('#stress-empty'), /wgclient sweep --protocol stress/);
  } finally {
    await e.stop();
  }
});

test('stress control: σ against γ̇ under both controls, the thresholds, γ̇(t) of one run with its arrest marked', async () => {
  // A daemon of its own, so that the other views' counts stay as they are: held stresses of 0.02 (they arrest)
  // and 0.3 (they flow) from rest and after a flowing start at 0.4, and shear runs of the same point. The page
  // leaves the previous test's daemon first (it may be stopped: its health polls would fail while these run).
  await page.goto('about:blank');
  const e = await startDaemon({ workers: 2, name: 'stress daemon' });
  try {
    const held = { protocol: 'stress', phi: 0.8, eps: 0.05, L: 10, stress: [0.02, 0.3], time: 60, time_skip: 20, snapshots: 5, arrest_window: 10, seeds: [1, 2] };
    const ids = [(await e.api('POST', '/v1/sweeps', held)).id, (await e.api('POST', '/v1/sweeps', { ...held, stress_start: 0.4, ramp_time: 10 })).id,
      (await e.api('POST', '/v1/sweeps', { phi: 0.8, eps: 0.05, L: 10, shear_rate: [0.05, 0.1, 0.2], strain: 2, strain_skip: 0.5, snapshots: 10, seeds: [1, 2, 3] })).id];
    for (const id of ids) await e.waitFor(async () => (await e.api('GET', `/v1/sweeps/${id}?runs=false`)).finished, `sweep ${id} to finish`);
    const doc = await e.api('GET', '/v1/stress-flow?phi=0.8&eps=0.05&L=10');
    assert.ok(doc.shear_fit && finite(doc.shear_fit.sigma_a), JSON.stringify(doc.warnings));
    await page.goto(`${e.base}/#/stress`);
    await page.waitForSelector('#plot-stress-flow .uplot');
    await page.waitForSelector('#plot-stress-rate .uplot');
    await page.waitForFunction(() => document.getElementById('view').dataset.ready === '1');
    // σ against γ̇: the flowing levels at their steady γ̇, the arrested ones at γ̇ = 0, the shear runs' σ_xy and
    // their fit, every number the daemon's
    const drawn = await page.evaluate(() => {
      const u = document.querySelector('#plot-stress-flow').uplot;
      return u.series.slice(1).map((s, k) => ({ label: s.label, pts: u.data[0].map((x, j) => [x, u.data[k + 1][j]]).filter(([, y]) => y !== null) }));
    });
    const series = (re) => drawn.find((s) => re.test(s.label));
    const flowingRest = doc.from_rest.filter((l) => l.flowing > 0);
    assert.deepEqual(series(/from rest: steady/).pts, flowingRest.map((l) => [l.shear_rate, l.stress]));
    assert.deepEqual(series(/after flow: steady/).pts, doc.after_flow.filter((l) => l.flowing > 0).map((l) => [l.shear_rate, l.stress]));
    assert.deepEqual(series(/from rest: arrested/).pts, doc.from_rest.filter((l) => l.arrested.length).map((l) => [0, l.stress]));
    assert.deepEqual(series(/after flow: arrested/).pts, doc.after_flow.filter((l) => l.arrested.length).map((l) => [0, l.stress]));
    const xy = doc.shear_fit.components.xy;
    assert.deepEqual(series(/σ_xy of the shear runs/).pts, xy.points.map((p) => [p.shear_rate, p.mean]));
    const fitLine = series(/rate control: fit/);
    assert.ok(fitLine.pts.length >= 50, 'the fit drawn as a curve');
    for (const [g, y] of fitLine.pts) assert.ok(Math.abs(y - (xy.a + xy.b * g * g)) <= 1e-12 * Math.max(1, Math.abs(y)), `fit at ${g}`);
    assert.equal(fitLine.pts[0][0], 0, 'the fit from γ̇ = 0, where it is σ_a');
    // the thresholds and the rate-controlled σ_a as the document gives them
    assert.equal(await text('#stress-sigma-y'), fmtBracket(doc.sigma_y.below, doc.sigma_y.above));
    assert.equal(await text('#stress-sigma-a-stress'), fmtBracket(doc.sigma_a_stress.below, doc.sigma_a_stress.above));
    assert.equal(await text('#stress-ratio'), fmt(doc.ratio, 3));
    assert.equal(await text('#stress-sigma-a'), fmtPM(doc.shear_fit.sigma_a, doc.shear_fit.sigma_a_err));
    assert.equal(await page.locator('#stress-levels tbody tr').count(), doc.from_rest.length + doc.after_flow.length);
    await page.screenshot({ path: join(SHOTS, 'stress.png'), fullPage: true });

    // γ̇(t) of one run: an arrested run after flow, its start-up and arrest times marked
    const runs = (await e.api('GET', '/v1/runs?protocol=stress&state=done&ramp_time=10&stress=0.02&limit=10')).runs;
    const run = runs[0];
    const result = await e.api('GET', `/v1/runs/${run.id}/result`);
    assert.equal(result.summary.arrest.arrested, true);
    await page.selectOption('#stress-run-pick', run.id);
    await page.waitForFunction((id) => document.getElementById('stress-run-info')?.dataset.run === id &&
      document.getElementById('view').dataset.ready === '1', run.id);
    const info = page.locator('#stress-run-info');
    assert.equal(Number(await info.getAttribute('data-arrest')), result.summary.arrest.time);
    assert.equal(Number(await info.getAttribute('data-startup')), result.summary.startup.time);
    assert.ok((await text('#stress-run-info')).includes(`arrested at t_a = ${fmt(result.summary.arrest.time, 4)} τ`));
    const rate = await page.evaluate(() => {
      const u = document.querySelector('#plot-stress-rate').uplot;
      return { x: [...u.data[0]], y: [...u.data[1]] };
    });
    assert.deepEqual(rate.x, result.snapshots.map((sn) => sn.time));
    assert.deepEqual(rate.y, result.snapshots.map((sn) => sn.shear_rate));
    assert.ok(page.url().includes(`run=${run.id}`), page.url());
  } finally {
    await page.goto('about:blank');  // no health polls of a stopped daemon
    await e.stop();
  }
});

test('log axes draw from any range, not only from a power of ten', async () => {
  await page.goto(`${d.base}/#/queue`);
  const errorsBefore = pageErrors.length;
  // ranges that start just below a power of ten: uPlot's own log splits never end on them
  const ranges = [[0.0972768763619608, 2069522583.29], [0.0009801306578276967, 0.0456905], [0.0993134719, 48.836], [3.7, 3.9]];
  const made = await page.evaluate(async (ranges) => {
    const { makePlot, logSplits } = await import('/js/plots.js');
    const out = [];
    for (const [lo, hi] of ranges) {
      const el = document.createElement('div');
      document.body.appendChild(el);
      makePlot(el, { title: 't', width: 400, height: 300, x: { label: 'x', log: true, range: [lo, hi] }, y: { label: 'y', log: true, range: [lo, hi] },
        series: [{ label: 's', kind: 'points', x: [lo, hi], y: [lo, hi] }] });
      const s = logSplits(lo, hi);
      out.push({ plot: !!el.querySelector('.uplot'), n: s.length, inside: s.every((v) => v >= lo && v <= hi), sorted: s.every((v, i) => i === 0 || v > s[i - 1]) });
      el.remove();
    }
    return out;
  }, ranges);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
  assert.deepEqual(pageErrors.slice(errorsBefore), [], 'drawing the plots threw');
  for (const [i, m] of made.entries()) {
    assert.ok(m.plot && m.inside && m.sorted, `range ${ranges[i]}: ${JSON.stringify(m)}`);
    const decades = Math.log10(ranges[i][1] / ranges[i][0]);
    assert.ok(m.n >= Math.floor(decades) * 9 - 9 && m.n <= Math.ceil(decades + 1) * 9, `range ${ranges[i]}: ${m.n} splits`);
  }
});

// The labels uPlot drew on a plot's axis (its `values` output) with their extents in CSS pixels along the axis.
async function drawnLabels(sel, axisIdx) {
  return page.evaluate(({ sel, axisIdx }) => {
    const u = document.querySelector(sel).uplot;
    const axis = u.axes[axisIdx];
    u.ctx.font = axis.font[0];
    const pr = devicePixelRatio || 1;
    return axis._splits.map((v, i) => ({ v, label: axis._values[i] })).filter((x) => x.label).map((x) => {
      const pos = u.valToPos(x.v, axis.scale);
      const half = axis.side % 2 === 0 ? u.ctx.measureText(x.label).width / pr / 2 : axis.font[1] / pr / 2;
      return { ...x, lo: pos - half, hi: pos + half };
    });
  }, { sel, axisIdx });
}
const decadesIn = (lo, hi) => { const out = []; for (let e = Math.ceil(Math.log10(lo)); 10 ** e <= hi; e++) out.push(Number(`1e${e}`)); return out; };

test('log axes label every decade (and 2, 5 × 10ⁿ over 1 to 2 decades), never overlapping', async () => {
  await open('#/queue', '#runs-table');
  // 1, 2 and 5 decades, on both axes of a 420 × 300 plot
  const cases = [{ range: [0.0095, 0.105], decades: 1 }, { range: [0.0093, 1.07], decades: 2 }, { range: [0.95e-5, 1.06], decades: 5 }];
  for (const { range, decades } of cases) {
    await page.evaluate(() => document.getElementById('log-probe')?.remove());
    const installed = await page.evaluate(async (range) => {
      const { makePlot, logTickValues } = await import('/js/plots.js');
      const el = document.createElement('div');
      el.id = 'log-probe';
      document.body.appendChild(el);
      makePlot(el, { title: 't', width: 420, height: 300, x: { label: 'x', log: true, range }, y: { label: 'y', log: true, range },
        series: [{ label: 's', kind: 'points', x: range, y: range }] });
      return el.uplot.axes.map((a) => a.values === logTickValues);
    }, range);
    assert.deepEqual(installed, [true, true], 'the log axes use the exported logTickValues');
    for (const axisIdx of [0, 1]) {
      const labels = await drawnLabels('#log-probe', axisIdx);
      const shown = labels.map((l) => l.v);
      const what = `${decades} decades, axis ${axisIdx}: ${labels.map((l) => l.label).join(' ')}`;
      for (const v of decadesIn(...range)) assert.ok(shown.includes(v), `${v} labelled (${what})`);
      if (decades <= 2) {
        for (const m of [2, 5]) {
          const want = decadesIn(range[0] / 10, range[1]).map((v) => m * v).filter((v) => v >= range[0] && v <= range[1]);
          for (const v of want) assert.ok(shown.some((x) => Math.abs(x / v - 1) < 1e-9), `${v} labelled (${what})`);
        }
      } else {
        assert.ok(shown.every((v) => decadesIn(v, v).length === 1), `decades only (${what})`);
      }
      labels.sort((p, q) => p.lo - q.lo);
      for (let i = 1; i < labels.length; i++) assert.ok(labels[i].lo >= labels[i - 1].hi, `no overlap: ${labels[i - 1].label} and ${labels[i].label} (${what})`);
      assert.ok(labels.every((l) => /^(\d+(\.\d+)?|\d+e-?\d+)$/.test(l.label)), `readable labels (${what})`);
    }
  }
  await page.evaluate(() => document.getElementById('log-probe').remove());
  // a real plot of the page: the flow view's log-log plot uses the same function and labels its decades
  await open(`#/flow?phi=0.7&eps=0.05&L=8&${FILTER}`, '#plot-log .uplot');
  assert.deepEqual(await page.evaluate(async () => {
    const { logTickValues } = await import('/js/plots.js');
    return document.querySelector('#plot-log').uplot.axes.map((a) => a.values === logTickValues);
  }), [true, true]);
  for (const axisIdx of [0, 1]) {
    const [lo, hi] = await page.evaluate((i) => { const u = document.querySelector('#plot-log').uplot; const sc = u.scales[u.axes[i].scale]; return [sc.min, sc.max]; }, axisIdx);
    const shown = (await drawnLabels('#plot-log', axisIdx)).map((l) => l.v);
    assert.ok(shown.length >= 2, `the flow log plot's axis ${axisIdx} has at least two labels: ${shown} in [${lo}, ${hi}]`);
    for (const v of decadesIn(lo, hi)) assert.ok(shown.includes(v), `${v} labelled on the flow log plot's axis ${axisIdx}`);
  }
});

// A study (docs/api.md, Studies) with a loose target, as tests/server/test_studies.cpp makes one that is met:
// tiny runs at three rates, every snapshot accepted. The page is opened while it runs and must follow it to its end.
// Its point (L 10) holds no other runs: its runs (strain_skip 0.5) would be the option set with the most runs at
// φ 0.7, ε 0.05, L 8 and take the place of the sweep's runs in the fit that the later tests show there.
const STUDY = { point: { phi: 0.7, eps: 0.05, L: 10, strain: 1, strain_skip: 0.5, snapshots: 5 }, target: { sigma_a_abs_err: 10 },
  budget: { cpu_seconds: 1000 }, design: { shear_rates: [0.05, 0.1, 0.2], seeds_per_rate: 3 }, analysis: { threshold: 1000 } };
const END_STATES = ['met', 'budget_spent', 'out_of_reach', 'model_rejected', 'cancelled'];

test('error against run time: a study is listed, followed live to its end, its curve and target line drawn', async () => {
  const created = await d.api('POST', '/v1/studies', STUDY);
  await open(`#/cost?phi=0.78&eps=0.05&L=8&${FILTER}&study=${created.id}`, `#studies-table tr[data-study="${created.id}"]`);
  // the page refreshes while the study runs: its state text reaches an end state without a reload
  await page.waitForFunction((ends) => ends.includes(document.getElementById('study-state')?.textContent), END_STATES, { timeout: 180000 });
  const s = await d.api('GET', `/v1/studies/${created.id}`);
  assert.ok(END_STATES.includes(s.state), s.state);
  await page.waitForSelector('#plot-study .uplot');
  await page.waitForFunction(() => document.getElementById('view').dataset.ready === '1');
  assert.equal(await text('#study-state'), s.state);
  assert.match(await text(`#studies-table tr[data-study="${created.id}"] [data-col=state]`), new RegExp(`^${s.state}$`));
  assert.ok((await text('#study-sigma')).includes(fmtPM(s.sigma_a, s.sigma_a_err)));
  assert.ok((await text('#study-cpu')).includes(fmtDuration(s.cpu_spent)));
  assert.equal((await text('#study-decisions tbody tr [data-col=action]')).trim(), s.decisions[s.decisions.length - 1].action);
  assert.ok(s.history.length > 0 && s.history.every((h) => h.cpu_seconds > 0 && h.err > 0), 'the tiny study has a curve');
  const plot = await page.evaluate(() => {
    const u = document.querySelector('#plot-study').uplot;
    return { labels: u.series.map((x) => x.label), data: u.data, log: [u.scales.x.distr, u.scales.y.distr] };
  });
  assert.deepEqual(plot.log, [3, 3], 'log-log axes');
  const values = (label) => plot.data[plot.labels.indexOf(label)].map((v, i) => [plot.data[0][i], v]).filter(([, v]) => v !== null);
  const pts = values('σ_a error at each decision');
  assert.equal(pts.length, s.history.length, 'a point per history entry');
  assert.deepEqual(pts, s.history.map((h) => [h.cpu_seconds, h.err]).sort((a, b) => a[0] - b[0]));
  const target = values('target error');
  assert.equal(target.length, 2);
  for (const [, v] of target) assert.equal(v, s.target_err, 'the target line lies at target_err');
  assert.equal(await page.locator('#plot-study .uplot').getAttribute('data-points'), String(s.history.length));
  await shot('cost-study');
});

// The collapse and shear-band views at the five capillary energies of docs/validation.md §1.2: one series per ε
// in each, each in its own colour, and as many collapse points as the daemon has fits with a ratio.
const FIVE_EPS = [0.01, 0.02, 0.05, 0.1, 0.2];
test('collapse and shear bands at five capillary energies: a series and a colour per ε', async () => {
  const sweep = await d.api('POST', '/v1/sweeps', { phi: [0.7], eps: FIVE_EPS, shear_rate: [0.05, 0.1, 0.2], seeds: [1, 2], ...TINY, L: 7 });
  await d.waitFor(async () => (await d.api('GET', `/v1/sweeps/${sweep.id}?runs=false`)).finished, `sweep ${sweep.id} to finish`, 180000);
  const fits = await Promise.all(FIVE_EPS.map((eps) => d.api('GET', `/v1/fits?eps=${eps}&L=7&${API_FILTER}`)));
  const withRatio = fits.flatMap((f) => f.fits).filter((f) => typeof f.sigma_a === 'number' && f.theory && f.theory.defined && typeof f.theory.ratio_na === 'number');
  const series = (sel) => page.evaluate((s) => {
    const u = document.querySelector(s).uplot;
    return u.series.slice(1).filter((x) => x.show !== false && x.label.startsWith('ε = '))
      .map((x, i) => ({ label: x.label, stroke: typeof x.stroke === 'function' ? x.stroke(u, i + 1) : x.stroke }));
  }, sel);
  const distinct = (list) => new Set(list.map((x) => x.label)).size;
  await page.goto('about:blank');  // a fresh load: the page's run catalog (its L and ε lists) is read at start
  await open(`#/collapse?L=7&${FILTER}`, '#plot-collapse .uplot');
  const collapse = (await series('#plot-collapse')).filter((x, i, a) => a.findIndex((y) => y.label === x.label) === i);
  assert.deepEqual(collapse.map((x) => x.label), FIVE_EPS.map((e) => `ε = ${e}`));
  assert.equal(new Set(collapse.map((x) => x.stroke)).size, 5, `five colours: ${JSON.stringify(collapse)}`);
  assert.equal(await page.locator('#plot-collapse .uplot').getAttribute('data-points'), String(withRatio.length));
  await shot('collapse-five-eps');
  await open(`#/bands?L=7&eps=0.05&${FILTER}`, '#plot-bands .uplot');
  const bands = await series('#plot-bands');
  assert.equal(distinct(bands), 5, JSON.stringify(bands));
  for (const e of FIVE_EPS) assert.ok(bands.some((x) => x.label === `ε = ${e}`), `bands series for ε = ${e}`);
  await shot('bands-five-eps');
});

// Run selection: two option sets at one point (strain 1 and 1.5 at φ 0.7, ε 0.05, L 9) and six runs at the paper's
// point (φ 0.78, ε 0.05, L 20).
const SETS = [1, 1.5].map((strain) => ({ phi: [0.7], eps: [0.05], shear_rate: [0.05, 0.1, 0.2], seeds: [1, 2], ...TINY, L: 9, strain }));
const PAPER_POINT = { phi: [0.78], eps: [0.05], shear_rate: [0.05, 0.1, 0.2], seeds: [1, 2], ...TINY, L: 20 };
let setSweeps = [];

// The run filters an analysis route takes, as the daemon's OpenAPI document lists them: the query parameters
// that the route and GET /v1/runs both take, but for the point.
async function runFilterNames(route) {
  const doc = await d.api('GET', '/v1/openapi.json');
  const names = (path) => doc.paths[path].get.parameters.filter((q) => q.in === 'query').map((q) => q.name);
  const runs = new Set(names('/v1/runs'));
  return names(`/v1/${route}`).filter((n) => runs.has(n) && !['phi', 'eps', 'L'].includes(n));
}

test('run selection: the filters are the daemon\'s, the chosen runs go into the query and are shown; a fit\'s option sets can be picked', async () => {
  setSweeps = [];
  for (const body of [...SETS, PAPER_POINT]) setSweeps.push((await d.api('POST', '/v1/sweeps', body)).id);
  for (const id of setSweeps)
    await d.waitFor(async () => (await d.api('GET', `/v1/sweeps/${id}?runs=false`)).finished, `sweep ${id} to finish`, 180000);
  await page.goto('about:blank');  // a fresh load: the run catalog knows L = 9 and 20
  const base = `#/flow?phi=0.7&eps=0.05&L=9&${FILTER}`;
  let from = analysisRequests.length;
  await open(base, '#fit-table');
  assert.deepEqual(await page.locator('#sel-run-name option').evaluateAll((os) => os.map((o) => o.value)), await runFilterNames('fits'));
  assert.match(await text('#selection-shown'), /every done run/);
  // the runs came in two option sets: the page offers each, with its run count, and says which one the fit took
  const buttons = page.locator('#option-sets button[data-options]');
  assert.equal(await buttons.count(), 2);
  assert.deepEqual((await buttons.allInnerTexts()).map((t) => t.trim()).sort(), ['strain = 1 (6 runs)', 'strain = 1.5 (6 runs)']);
  const fitOne = await d.api('GET', `/v1/fits?phi=0.7&eps=0.05&L=9&${API_FILTER}`);
  assert.equal(fitOne.runs.options.mixed, false);
  assert.equal(fitOne.runs.used, 6, 'the fit takes one set');
  assert.equal(await text('#option-set-taken'), `strain = ${fitOne.runs.options.taken.strain}`);
  assert.equal((await page.locator('#option-sets button[data-taken]').innerText()).trim(), `strain = ${fitOne.runs.options.taken.strain} (6 runs)`);
  assert.ok((await text('#fit-table tr[data-component=xy]')).includes(fmtPM(fitOne.components.xy.a, fitOne.components.xy.a_err)));
  // pooling every set: mix_options=true goes into the query and the fit of all twelve runs is shown
  from = analysisRequests.length;
  await clickAndRender('#option-sets button[data-mix="1"]');
  await page.waitForFunction(() => location.hash.includes('mix=1') && document.getElementById('view').dataset.ready === '1' && !!document.getElementById('fit-table'));
  fitsOfNewView(from, (r) => r.q.get('mix_options') === 'true');
  const fitMixed = await d.api('GET', `/v1/fits?phi=0.7&eps=0.05&L=9&${API_FILTER}&mix_options=true`);
  assert.equal(fitMixed.runs.used, 12);
  assert.ok((await text('#fit-table tr[data-component=xy]')).includes(fmtPM(fitMixed.components.xy.a, fitMixed.components.xy.a_err)));
  assert.equal(await page.locator('#option-sets').getAttribute('data-mixed'), '1');
  assert.equal(await page.locator('#option-sets button[data-options]').count(), 2, 'each set can still be fitted alone');
  from = analysisRequests.length;
  await clickAndRender(page.locator('#option-sets button', { hasText: 'strain = 1.5' }));
  await page.waitForFunction(() => location.hash.includes('r.strain=1.5') && !location.hash.includes('mix=') && document.getElementById('view').dataset.ready === '1' && !!document.getElementById('fit-table'));
  fitsOfNewView(from, (r) => r.q.get('strain') === '1.5' && !r.q.has('mix_options'));
  const fit15 = await d.api('GET', `/v1/fits?phi=0.7&eps=0.05&L=9&${API_FILTER}&strain=1.5`);
  assert.equal(fit15.runs.used, 6);
  assert.ok((await text('#fit-table tr[data-component=xy]')).includes(fmtPM(fit15.components.xy.a, fit15.components.xy.a_err)));
  assert.match(await text('#selection-shown'), /only those with strain = 1\.5/);
  assert.equal(await page.locator('#option-sets').count(), 0, 'one option set left: nothing to pick');
  await shot('flow-selection');

  // the control: drop the filter, select a sweep instead
  await clickAndRender('#sel-runs-chips button[data-remove=strain]');
  await page.waitForFunction(() => !location.hash.includes('r.strain') && document.getElementById('view').dataset.ready === '1');
  await page.selectOption('#sel-run-name', 'sweep');
  await page.fill('#sel-run-value', setSweeps[0]);
  from = analysisRequests.length;
  await clickAndRender('#sel-run-add');
  await page.waitForFunction((id) => location.hash.includes(`r.sweep=${id}`) && document.getElementById('view').dataset.ready === '1' && !!document.getElementById('fit-table'), setSweeps[0]);
  fitsOfNewView(from, (r) => r.q.get('sweep') === setSweeps[0]);
  const fitSweep = await d.api('GET', `/v1/fits?phi=0.7&eps=0.05&L=9&${API_FILTER}&sweep=${setSweeps[0]}`);
  assert.ok((await text('#sigma-a')).includes(fmtPM(fitSweep.sigma_a, fitSweep.sigma_a_err)));
  assert.match(await text('#selection-shown'), new RegExp(`sweep = ${setSweeps[0]}`));
  assert.match(await text('#sel-runs-chips'), new RegExp(`sweep = ${setSweeps[0]}`));

  // shear bands: the selection goes to /v1/shear-bands and to the run list of the point
  from = analysisRequests.length;
  await open(`#/bands?phi=0.7&eps=0.05&L=9&${FILTER}&r.strain=1.5`, '#run-verdict');
  assert.deepEqual(await page.locator('#sel-run-name option').evaluateAll((os) => os.map((o) => o.value)), await runFilterNames('shear-bands'));
  const bandReqs = requestsSince(from).filter((r) => r.path === '/v1/shear-bands');
  assert.ok(bandReqs.length && bandReqs.every((r) => r.q.get('strain') === '1.5'), bandReqs.map((r) => `${r.path}?${r.q}`).join(' '));
  const picked = (await d.api('GET', '/v1/runs?phi=0.7&eps=0.05&L=9&state=done&strain=1.5')).runs.map((r) => r.id).sort();
  assert.deepEqual((await page.locator('#run-pick option').evaluateAll((os) => os.map((o) => o.value))).sort(), picked);
  assert.match(await text('#selection-shown'), /strain = 1\.5/);

  // universality: the cosine sweep only (the held runs of the other sweep are left out)
  const uniAll = await d.api('GET', '/v1/universality');
  const uniSel = await d.api('GET', `/v1/universality?sweep=${cosineSweepId}`);
  const held = (doc) => doc.points.find((p) => p.phi === 0.7 && p.eps === 0.05 && p.L === 6);
  assert.notDeepEqual(held(uniSel).sustained, held(uniAll).sustained, 'the selection changes the document');
  await open(`#/universality?r.sweep=${cosineSweepId}`, '#uni-table');
  assert.deepEqual(await page.locator('#sel-run-name option').evaluateAll((os) => os.map((o) => o.value)), await runFilterNames('universality'));
  assert.ok((await text('#uni-used')).startsWith(`${uniSel.points_used} of ${uniSel.points.length}`));
  // without the held runs the point has no sustained bracket, and the page says why
  assert.equal(held(uniSel).sustained?.F_low ?? null, null);
  assert.match(await page.locator('#uni-table tr[data-phi="0.7"][data-eps="0.05"][data-l="6"] [data-col=sustained] .na').getAttribute('title'), /no run held/);
  assert.match(await text('#selection-shown'), new RegExp(`sweep = ${cosineSweepId}`));
  await shot('universality-selection');
});

test('option sets: the page reads the fit\'s runs.options (the set taken and the other sets), else groups the runs', async () => {
  const out = await page.evaluate(async () => {
    const m = await import('./js/option_sets.js');
    const listed = m.setsFromFit({ used: 7, total: 7, options: { mixed: false, left_out: 5, taken: { strain: 1, C: 1e4 },
      other_sets: [{ options: { strain: 2, C: 1e4 }, runs: 5 }] } });
    const alone = m.setsFromFit({ used: 7, total: 7, options: { mixed: false, left_out: 0, taken: { strain: 1, C: 1e4 }, other_sets: [] } });
    const mixed = m.setsFromFit({ used: 12, total: 12, options: { mixed: true, left_out: 0, taken: null, other_sets: [] } });
    const none = m.setsFromFit({ used: 12, total: 12 });
    const grouped = m.setsFromRuns([{ params: { strain: 1, dt: 'auto' } }, { params: { strain: 2, dt: 'auto' } }, { params: { strain: 1, dt: 'auto' } }], ['strain', 'dt']);
    const picker = (sets, o) => { const div = document.createElement('div'); div.innerHTML = m.optionSetPicker(sets, o); return div; };
    const p = picker(listed), pm = picker(grouped, { mixed: true });
    return { listed, alone, mixed, none, grouped, shown: m.distinguishing(listed),
      picker: { taken: p.querySelector('#option-set-taken')?.textContent, takenButton: p.querySelector('button[data-taken]')?.dataset.options,
        mix: p.querySelector('button[data-mix]')?.dataset.mix, buttons: p.querySelectorAll('button[data-options]').length },
      mixedPicker: { taken: !!pm.querySelector('#option-set-taken, button[data-taken]'), mix: pm.querySelector('button[data-mix]')?.dataset.mix,
        buttons: pm.querySelectorAll('button[data-options]').length },
      single: m.optionSetPicker(alone) };
  });
  assert.deepEqual(out.listed, [{ options: { strain: 1, C: 1e4 }, runs: 7, taken: true }, { options: { strain: 2, C: 1e4 }, runs: 5, taken: false }]);
  assert.equal(out.alone.length, 1, 'one set: the set taken');
  assert.equal(out.single, '', 'one set: nothing to pick');
  assert.equal(out.mixed, null, 'a fit that pools every set names none: the page groups the runs itself');
  assert.equal(out.none, null, 'a runs block without options: the page groups the runs itself');
  assert.deepEqual(out.grouped, [{ options: { strain: 1, dt: 'auto' }, runs: 2 }, { options: { strain: 2, dt: 'auto' }, runs: 1 }]);
  assert.deepEqual(out.shown, [{ options: { strain: 1 }, runs: 7, taken: true }, { options: { strain: 2 }, runs: 5, taken: false }], 'only the options that differ name a set');
  assert.deepEqual(out.picker, { taken: 'strain = 1', takenButton: '{"strain":1}', mix: '1', buttons: 2 }, 'the set taken is named, the others can be picked or pooled');
  assert.deepEqual(out.mixedPicker, { taken: false, mix: '0', buttons: 2 }, 'pooled: no set taken, a way back to one set');
});

test('the paper\'s a + b γ̇² is drawn at the paper\'s point only, with the coefficients of docs/validation.md', async () => {
  // the paper's column of docs/validation.md, 1.1: "| σ_xy | 0.09 + 6 γ̇² | …"
  const md = await readFile(join(WEB_ROOT, '../docs/validation.md'), 'utf8');
  const want = {};
  for (const k of ['xx', 'yy', 'xy']) {
    const m = md.match(new RegExp(`^\\| σ_${k} \\| ([0-9.]+) \\+ ([0-9.]+) γ̇² \\|`, 'm'));
    assert.ok(m, `σ_${k} row in docs/validation.md`);
    want[k] = { a: Number(m[1]), b: Number(m[2]) };
  }
  const paperCurves = () => page.evaluate(() => {
    const el = document.querySelector('#plot-lin') || document.querySelector('#plot-runs');
    const u = el.uplot;
    return u.series.map((s, i) => ({ label: s.label, pts: u.data[0].map((x, j) => [x, u.data[i][j]]).filter(([, y]) => y !== null) }))
      .filter((c) => /^paper: /.test(c.label));
  });
  await open(`#/flow?phi=0.78&eps=0.05&L=20&${FILTER}`, '#plot-lin .uplot, #plot-runs .uplot');
  await page.waitForSelector('#plot-lin .uplot, #plot-runs .uplot');
  const curves = await paperCurves();
  assert.deepEqual(curves.map((c) => c.label), ['xx', 'yy', 'xy'].map((k) => `paper: σ_${k} = ${want[k].a} + ${want[k].b} γ̇²`));
  for (const [i, k] of ['xx', 'yy', 'xy'].entries()) {
    assert.ok(curves[i].pts.length >= 50, 'a curve, not a few points');
    for (const [x, y] of curves[i].pts) assert.ok(Math.abs(y - (want[k].a + want[k].b * x * x)) < 1e-12, `σ_${k} at ${x}`);
  }
  await shot('flow-paper');
  await open(`#/flow?phi=0.7&eps=0.05&L=8&${FILTER}`, '#plot-lin .uplot');
  assert.deepEqual(await paperCurves(), [], 'no paper curve away from the paper\'s point');
});

// The "—" of every table in a view: each has its reason as a tooltip (an element with a title) or a footnote marker.
const dashesWithoutReason = () => page.evaluate(() => {
  const out = [];
  for (const td of document.querySelectorAll('#view td')) {
    const walker = document.createTreeWalker(td, NodeFilter.SHOW_TEXT);
    for (let n = walker.nextNode(); n; n = walker.nextNode()) {
      if (!n.textContent.includes('—')) continue;
      let e = n.parentElement, ok = false;
      for (; e && e !== td.parentElement; e = e.parentElement) if (e.title || e.dataset.note) { ok = true; break; }
      if (!ok) out.push(`${td.closest('table')?.id}: ${td.textContent.trim().slice(0, 60)}`);
    }
  }
  return out;
});
const legendPlaceholders = () => page.evaluate(() => [...document.querySelectorAll('#view .u-legend .u-value')]
  .map((v) => v.textContent).filter((t) => /—|--/.test(t)));

const EVERY_VIEW = () => {
  const run = (q) => d.api('GET', `/v1/runs?${q}&state=done&limit=1`).then((p) => p.runs[0]);
  return run('phi=0.78&eps=0.05&L=8&shear_rate=0.2').then((r) => [['#/queue', '#runs-table'],
    [`#/flow?phi=0.7&eps=0.05&L=8&${FILTER}`, '#plot-log .uplot'], ['#/flow?phi=0.7&eps=0.05&L=8&filter=local', '#plot-runs .uplot'],
    ['#/flow?phi=0.4&eps=0.8&L=6', '#view h2'], [`#/collapse?L=8&${FILTER}`, '#plot-collapse .uplot'], ['#/collapse?L=6', '#view h2'],
    [`#/bands?phi=0.7&eps=0.05&L=8&${FILTER}`, '#plot-worst .uplot'], [`#/cost?phi=0.78&eps=0.05&L=8&${FILTER}`, '#plot-cost .uplot'],
    [`#/snapshot?phi=0.78&eps=0.05&L=8&run=${r.id}`, '#snapshot-canvas[data-disks]'], ['#/universality', '#plot-V .uplot']]);
};

test('every "—" in a table has its reason, and no legend shows a placeholder', async () => {
  for (const [hash, ready] of await EVERY_VIEW()) {
    await open(hash, ready);
    assert.deepEqual(await dashesWithoutReason(), [], `${hash}: every "—" has a reason`);
    assert.deepEqual(await legendPlaceholders(), [], `${hash}: legend values`);
  }
});

// At 1280 × 800 nothing of these is cut off: it lies inside its scrolling box (which does not scroll) and the window.
test('a 1280 px window: the Herschel–Bulkley column, the universality warnings and the queue\'s links and actions are not cut off', async () => {
  const cut = (sel) => page.evaluate((s) => [...document.querySelectorAll(s)].map((e) => {
    const box = e.closest('.table-scroll, .panel') || document.documentElement;
    const r = e.getBoundingClientRect(), b = box.getBoundingClientRect();
    return { what: `${s}: ${e.textContent.trim().slice(0, 40)}`, right: r.right, boxRight: b.right, scroll: box.scrollWidth, client: box.clientWidth };
  }).filter((m) => m.right > Math.min(m.boxRight, innerWidth) + 0.5 || m.scroll > m.client + 1), sel);
  await page.setViewportSize({ width: 1280, height: 800 });
  try {
    await open('#/queue', '#runs-table');
    const queue = await cut('#sweeps-table td a, #sweeps-table td button, #runs-table td a, #runs-table td button');
    await open(`#/flow?phi=0.7&eps=0.05&L=8&${FILTER}`, '#fit-table');
    assert.ok(await page.locator('#fit-table [data-col=hb] .flagged').count(), 'a flagged Herschel–Bulkley fit (the longest cell)');
    const hb = await cut('#fit-table [data-col=hb], #fit-table [data-col=hb] *');
    await shot('wide-flow');
    await open('#/universality', '#uni-table');
    const uni = await cut('#uni-warnings li, #uni-table [data-col=warnings] li');
    await shot('wide-universality');
    assert.deepEqual([...queue, ...hb, ...uni], []);
  } finally {
    await page.setViewportSize({ width: 1400, height: 1000 });
  }
});

// Every view at a 400 px wide viewport: the page does not scroll sideways (tables scroll in their own box),
// plots fit their container, and the y axis is wide enough for its tick labels.
test('a 400 px wide window: no view scrolls sideways, plots and their axis labels fit', async () => {
  const uni = await d.api('GET', '/v1/universality');
  const run = (await d.api('GET', '/v1/runs?phi=0.78&eps=0.05&L=8&shear_rate=0.2&state=done&limit=1')).runs[0];
  const views = [['#/queue', '#runs-table'], [`#/flow?phi=0.7&eps=0.05&L=8&${FILTER}`, '#plot-log .uplot'],
    [`#/collapse?L=8&${FILTER}`, '#plot-collapse .uplot'], [`#/bands?phi=0.7&eps=0.05&L=8&${FILTER}`, '#plot-worst .uplot'],
    [`#/cost?phi=0.78&eps=0.05&L=8&${FILTER}`, '#plot-study .uplot'], [`#/snapshot?phi=0.78&eps=0.05&L=8&run=${run.id}`, '#snapshot-canvas[data-disks]'],
    ['#/universality', '#plot-V .uplot']];
  assert.ok(uni.points.length, 'universality has points');
  await page.setViewportSize({ width: 400, height: 900 });
  try {
    for (const [hash, ready] of views) {
      await open(hash, ready);
      const m = await page.evaluate(() => {
        const root = document.documentElement;
        const plots = [...document.querySelectorAll('#view .uplot')].map((el) => {
          const u = el.parentElement.uplot;
          const box = el.getBoundingClientRect(), parent = el.parentElement.getBoundingClientRect();
          // the y axis: its size against the widest label it draws (plus the tick length)
          const y = u.axes[1];
          u.ctx.font = y.font[0];
          const widest = Math.max(0, ...(y._values || []).map((l) => u.ctx.measureText(String(l)).width / (devicePixelRatio || 1)));
          // the y axis title: the whole label, inside the plot's box and no taller than its plotting area
          const t = el.querySelector('.y-title span'), over = el.querySelector('.u-over').getBoundingClientRect();
          const tb = t ? t.getBoundingClientRect() : null;
          let title = tb && { text: t.textContent, want: el.dataset.ylabel, inside: tb.left >= box.left - 0.5 && tb.right <= box.right + 0.5 &&
            tb.top >= over.top - 0.5 && tb.bottom <= over.bottom + 0.5, box: [tb.left, tb.top, tb.right, tb.bottom], plot: [box.left, over.top, box.right, over.bottom] };
          if (!t && y.label) {  // a title drawn on the canvas: its length along the axis against the plotting area's height
            u.ctx.font = y.labelFont[0];
            const length = u.ctx.measureText(String(y.label)).width / (devicePixelRatio || 1);
            title = { text: String(y.label), want: el.dataset.ylabel, inside: length <= over.height + 0.5, box: [`canvas text ${length} px long`], plot: [`${over.height} px high`] };
          }
          return { id: el.parentElement.id, width: box.width, room: parent.width, right: box.right, ySize: y._size, yNeeds: widest + y.ticks.size,
            ylabel: el.dataset.ylabel, title };
        });
        const tables = [...document.querySelectorAll('#view table:not(.u-legend)')].map((t) => ({ id: t.id, inScroll: !!t.closest('.table-scroll') }));
        return { scrollWidth: root.scrollWidth, plots, tables };
      });
      await shot(`narrow-${hash.slice(2).split('?')[0]}`);
      assert.ok(m.scrollWidth <= 400, `${hash}: the page is ${m.scrollWidth} px wide`);
      for (const t of m.tables) assert.ok(t.inScroll, `${hash}: table ${t.id} scrolls in its own box`);
      for (const p of m.plots) {
        assert.ok(p.width <= p.room + 0.5 && p.right <= 400, `${hash}: plot ${p.id} ${p.width} px in ${p.room} px, right edge ${p.right}`);
        assert.ok(p.ySize >= p.yNeeds, `${hash}: plot ${p.id}'s y axis ${p.ySize} px for labels needing ${p.yNeeds} px`);
        if (p.ylabel) {
          assert.ok(p.title, `${hash}: plot ${p.id} has its y title`);
          assert.equal(p.title.text, p.title.want, `${hash}: plot ${p.id}: the whole title`);
          assert.ok(p.title.inside, `${hash}: plot ${p.id}'s y title ${JSON.stringify(p.title.box)} inside ${JSON.stringify(p.title.plot)}`);
        }
      }
    }
  } finally {
    await page.setViewportSize({ width: 1400, height: 1000 });
  }
});

// A critical-force study (docs/api.md, Studies) with a loose target, as tests/server/test_critical_studies.cpp
// makes one that is met: tiny cosine runs. Chosen from the studies list, its own view shows F_c, the bracket,
// the bracket's history and a survival curve per held force. (After the 400 px test, which shows the newest
// study's σ_a curve.)
const CRITICAL_STUDY = { kind: 'critical_force', point: { phi: 0.8, eps: 0.05, L: 8, snapshots: 5, arrest_window: 20 },
  target: { bracket_rel_width: 1 }, budget: { cpu_seconds: 1000 },
  design: { seeds: 2, ramp_force_start: 0.2, ramp_time: 100, hold_time: 40, hold_ramp_time: 20 } };

test('a critical-force study: listed, its bracket history and survival curves drawn', async () => {
  const created = await d.api('POST', '/v1/studies', CRITICAL_STUDY);
  await d.waitFor(async () => (await d.api('GET', `/v1/studies/${created.id}`)).state !== 'running', `study ${created.id} to end`, 120000);
  const s = await d.api('GET', `/v1/studies/${created.id}`);
  assert.equal(s.state, 'met', s.reason);
  await open(`#/cost?phi=0.78&eps=0.05&L=8&${FILTER}`, `#studies-table tr[data-study="${created.id}"]`);
  // reachable from the list: a click on its id
  await page.click(`#studies-table a[data-study="${created.id}"]`);
  await page.waitForSelector('#plot-critical-survival .uplot');
  await page.waitForFunction(() => document.getElementById('view').dataset.ready === '1');
  assert.equal(await text('#study-state'), 'met');
  assert.equal(await page.locator(`#studies-table tr[data-study="${created.id}"]`).getAttribute('data-kind'), 'critical_force');
  assert.ok((await text(`#studies-table tr[data-study="${created.id}"] [data-col=value]`)).includes(fmtPM(s.F_c, s.F_c_err)));
  assert.ok((await text('#critical-fc')).includes(fmtPM(s.F_c, s.F_c_err)));
  assert.ok((await text('#critical-bracket')).includes(fmt(s.bracket.lo, 4)));
  assert.ok((await text('#critical-bracket')).includes(fmt(s.bracket.hi, 4)));
  assert.equal((await text('#study-decisions tbody tr [data-col=action]')).trim(), 'stop');
  const plots = await page.evaluate(() => {
    const read = (sel) => { const u = document.querySelector(sel).uplot; return { labels: u.series.map((x) => x.label), data: u.data }; };
    return { bracket: read('#plot-critical-bracket'), survival: read('#plot-critical-survival') };
  });
  const values = (plot, label) => plot.data[plot.labels.indexOf(label)].map((v, i) => [plot.data[0][i], v]).filter(([, v]) => v !== null);
  assert.deepEqual(values(plots.bracket, 'lower end (arrests)'), s.history.map((h) => [h.cpu_seconds, h.lo]).sort((a, b) => a[0] - b[0]));
  assert.deepEqual(values(plots.bracket, 'upper end (flows)'), s.history.map((h) => [h.cpu_seconds, h.hi]).sort((a, b) => a[0] - b[0]));
  assert.equal(plots.survival.labels.length - 1, s.forces.length, 'a survival curve per held force');
  for (const f of s.forces) {
    const label = `F = ${fmt(f.force, 4)} (${f.trajectories})`;
    assert.ok(plots.survival.labels.includes(label), `${label} in ${plots.survival.labels}`);
    assert.deepEqual(values(plots.survival, label), f.survival.map((p) => [p.time, p.flowing]));
  }
  await shot('cost-critical-study');
});

test('no uncaught errors in the page, no request leaves the daemon', () => {
  assert.deepEqual(pageErrors, []);
  assert.deepEqual(external, []);
});
