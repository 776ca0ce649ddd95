// A real wgserverd for the page tests: temp store, free loopback port (--listen 127.0.0.1:0 with
// --port-file), the web root under test, optionally a bearer token.
import { spawn } from 'node:child_process';
import { mkdtemp, readFile, rm, writeFile } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { setTimeout as sleep } from 'node:timers/promises';

export const WGSERVERD = process.env.WGSERVERD;
export const WEB_ROOT = process.env.WEB_ROOT;

export async function startDaemon({ workers = 2, token = null, name = 'daemon' } = {}) {
  if (!WGSERVERD) throw new Error('set WGSERVERD to the wgserverd binary');
  if (!WEB_ROOT) throw new Error('set WEB_ROOT to the web/ directory');
  const dir = await mkdtemp(join(tmpdir(), 'wetgran-web-'));
  const portFile = join(dir, 'port');
  const args = ['--db', join(dir, 'wetgran.db'), '--listen', '127.0.0.1:0', '--port-file', portFile,
    '--workers', String(workers), '--web-root', WEB_ROOT, '--log-level', 'warn'];
  if (token) {
    await writeFile(join(dir, 'token'), `${token}\n`, { mode: 0o600 });
    args.push('--token-file', join(dir, 'token'));
  }
  const proc = spawn(WGSERVERD, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  proc.stdout.on('data', (d) => { log += d; });
  proc.stderr.on('data', (d) => { log += d; });
  let exited = null;
  proc.on('exit', (code, signal) => { exited = { code, signal }; });

  let port = null;
  for (let i = 0; i < 200 && !port; i++) {
    if (exited) throw new Error(`${name} exited (${JSON.stringify(exited)}) before listening:\n${log}`);
    try { port = Number((await readFile(portFile, 'utf8')).trim()) || null; } catch { /* not yet */ }
    if (!port) await sleep(50);
  }
  if (!port) { proc.kill('SIGKILL'); throw new Error(`${name} did not write its port file:\n${log}`); }
  const base = `http://127.0.0.1:${port}`;

  async function api(method, path, body) {
    const headers = { Accept: 'application/json' };
    if (token) headers.Authorization = `Bearer ${token}`;
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    const r = await fetch(base + path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
    const text = await r.text();
    let json = null;
    try { json = text ? JSON.parse(text) : null; } catch { /* keep text */ }
    if (!r.ok) throw new Error(`${method} ${path}: ${r.status} ${text}`);
    return json;
  }

  async function waitFor(pred, what, timeoutMs = 60000) {
    const t0 = Date.now();
    for (;;) {
      const v = await pred();
      if (v) return v;
      if (Date.now() - t0 > timeoutMs) throw new Error(`timed out waiting for ${what}\n${log}`);
      await sleep(150);
    }
  }

  async function stop() {
    if (!exited) {
      proc.kill('SIGTERM');
      for (let i = 0; i < 100 && !exited; i++) await sleep(100);
      if (!exited) proc.kill('SIGKILL');
    }
    await rm(dir, { recursive: true, force: true });
  }

  return { base, dir, proc, api, waitFor, stop, log: () => log };
}
