// The daemon's REST API (docs/api.md): fetch with the bearer token on changing requests, errors
// (RFC 9457 problem+json) turned into ApiError with a readable message. Same origin: paths are
// relative to the page, so the page also works behind a path prefix.

const TOKEN_KEY = 'wetgran.token';

export function getToken() {
  try { return localStorage.getItem(TOKEN_KEY) || ''; } catch { return ''; }
}
export function setToken(token) {
  try {
    if (token) localStorage.setItem(TOKEN_KEY, token); else localStorage.removeItem(TOKEN_KEY);
  } catch { /* storage disabled: the token lives for this page only */ }
  memoryToken = token || '';
}
let memoryToken = '';
function token() { return getToken() || memoryToken; }

export class ApiError extends Error {
  constructor(status, problem, method, path) {
    const p = problem || {};
    let msg = `${method} ${path}: `;
    msg += status ? `${status} ${p.title || ''}`.trim() : (p.title || 'network error');
    if (p.detail) msg += ` — ${p.detail}`;
    if (p.field) msg += ` (field: ${p.field}${p.allowed ? `; allowed: ${p.allowed}` : ''})`;
    super(msg);
    this.status = status;
    this.problem = p;
    this.method = method;
    this.path = path;
  }
}

// Query string from an object, leaving out null/undefined/'' values.
export function qs(params) {
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(params || {})) if (v !== undefined && v !== null && v !== '') q.set(k, String(v));
  const s = q.toString();
  return s ? `?${s}` : '';
}

export async function api(method, path, { body, params, signal, lines = false } = {}) {
  const url = 'v1/' + path.replace(/^\/?(v1\/)?/, '') + qs(params);
  const headers = { Accept: 'application/json, application/problem+json' };
  if (method !== 'GET' && method !== 'HEAD') {
    const t = token();
    if (t) headers.Authorization = `Bearer ${t}`;
  }
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  let resp;
  try {
    resp = await fetch(url, { method, headers, body: body === undefined ? undefined : JSON.stringify(body), signal, cache: 'no-store' });
  } catch (e) {
    if (e.name === 'AbortError') throw e;
    throw new ApiError(0, { title: 'network error', detail: `cannot reach the daemon (${e.message})` }, method, '/' + url);
  }
  const text = await resp.text();
  let json = null;
  try { json = text ? JSON.parse(text) : null; } catch { /* not JSON */ }
  if (resp.ok && lines) {
    try {
      return text.split('\n').filter((l) => l.trim()).map((l) => JSON.parse(l));
    } catch (e) {
      throw new ApiError(resp.status, { title: 'unexpected response', detail: `not JSON lines: ${e.message}` }, method, '/' + url);
    }
  }
  if (!resp.ok) {
    const problem = json && typeof json === 'object' ? json : { title: resp.statusText, detail: text.slice(0, 300) };
    throw new ApiError(resp.status, problem, method, '/' + url);
  }
  if (text && json === null)
    throw new ApiError(resp.status, { title: 'unexpected response', detail: `not JSON: ${text.slice(0, 120)}` }, method, '/' + url);
  return json;
}

export const get = (path, params, opts = {}) => api('GET', path, { ...opts, params });
// A JSON-lines answer (GET /v1/export?format=jsonl) as an array of objects.
export const getLines = (path, params) => api('GET', path, { params, lines: true });
