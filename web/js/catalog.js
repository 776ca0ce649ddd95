// The points (phi, eps, L) the store holds per protocol, from the paginated run list, for the selectors.
// Loads in the background (pages of 1000 runs, at most maxPages), so the first view never waits for it.
// The shear views ask for the shear points (the default protocol), the universality view for the cosine ones.
import { get } from './api.js';

export const pointKey = (phi, eps, L, protocol = 'shear') => `${protocol}|${phi}|${eps}|${L}`;
// A params echo without a protocol is a shear run's (results written before the cosine protocol existed).
export const protocolOf = (params) => (params && params.protocol) || 'shear';

export class Catalog {
  constructor() {
    this.points = new Map();
    this.loaded = false;
    this.truncated = false;
    this.runs = 0;
    this.error = null;
    this.loading = null;
  }

  load(maxPages = 20) {
    if (this.loading) return this.loading;
    this.loading = (async () => {
      const points = new Map();
      let cursor = null, pages = 0, runs = 0;
      try {
        do {
          const page = await get('runs', { limit: 1000, cursor });
          for (const r of page.runs || []) {
            const p = r.params || {};
            const protocol = protocolOf(p);
            const key = pointKey(p.phi, p.eps, p.L, protocol);
            let pt = points.get(key);
            if (!pt) {
              pt = { protocol, phi: p.phi, eps: p.eps, L: p.L, total: 0, queued: 0, running: 0, done: 0, failed: 0, cancelled: 0, rates: new Set() };
              points.set(key, pt);
            }
            pt.total++;
            pt[r.state] = (pt[r.state] || 0) + 1;
            if (protocol === 'shear') pt.rates.add(p.shear_rate);
            runs++;
          }
          cursor = page.next_cursor;
          pages++;
        } while (cursor && pages < maxPages);
        this.points = points;
        this.runs = runs;
        this.truncated = !!cursor;
        this.loaded = true;
        this.error = null;
      } catch (e) {
        this.error = e;
        throw e;
      } finally {
        this.loading = null;
      }
      return this;
    })();
    return this.loading;
  }

  list(protocol = 'shear') { return [...this.points.values()].filter((p) => p.protocol === protocol); }
  Ls() { return uniqSorted(this.list().map((p) => p.L)); }
  epsFor(L) { return uniqSorted(this.list().filter((p) => p.L === L).map((p) => p.eps)); }
  phisFor(eps, L) { return uniqSorted(this.list().filter((p) => p.L === L && p.eps === eps).map((p) => p.phi)); }
  get(phi, eps, L, protocol = 'shear') { return this.points.get(pointKey(phi, eps, L, protocol)); }

  // The shear point with the most done runs (a sensible default view).
  best(filter = () => true) {
    let best = null;
    for (const p of this.list()) if (filter(p) && (!best || p.done > best.done)) best = p;
    return best;
  }
}

function uniqSorted(values) {
  return [...new Set(values.filter((v) => typeof v === 'number'))].sort((a, b) => a - b);
}
