#!/usr/bin/env python3
"""The daemon's memory under the two attacks of large results (docs/server.md, "Memory"):

1. ingest: the largest result this daemon admits (small box, as many snapshots as admission allows),
   computed by a real worker; the daemon's peak RSS (VmHWM) while it stores the result;
2. stalled readers: `--readers` connections send a request for that run and never read; the daemon's peak
   RSS while they hang, for each of GET /v1/runs/{id}/result (without Accept-Encoding, so the daemon
   decompresses: the costlier case), GET /v1/export?per=snapshot (the run's snapshot rows) and
   GET /v1/runs/{id}/acceptance (the filter's verdicts, from the decoded result).

Starts a real wgserverd on a temp store and a loopback port; stdlib only. Prints the figures and exits 1
when a target is missed: ingest peak under --ingest-factor x the result's size, each readers' peak under
--readers-limit-mb. --smoke: a small result and 10 readers (seconds), for CTest; a small result is dwarfed
by the idle daemon, so it checks the growth over the idle daemon instead: under --ingest-factor x while
ingesting, and under 2x the result with the readers of /result (each holding a decompressed copy would be
10x). The smoke form prints the figures of /export and /acceptance without checking them: a stalled reader
of those holds the rows of a whole run or the whole verdict document (docs/server.md, Memory).
"""
import argparse
import http.client
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time

RUN = {"phi": 0.7, "eps": 0.05, "shear_rate": 0.1, "L": 8, "strain": 10, "strain_skip": 0}


def status_kb(pid, key):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    raise RuntimeError(f"no {key} for pid {pid}")


def reset_peak(pid):
    """Resets VmHWM to the current RSS (Linux >= 4.0); False if the kernel refuses."""
    try:
        with open(f"/proc/{pid}/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


class Daemon:
    def __init__(self, wgserverd, tmp, name, args):
        self.port_file = os.path.join(tmp, name + ".port")
        self.log = open(os.path.join(tmp, name + ".log"), "w")
        cmd = [wgserverd, "--db", os.path.join(tmp, name + ".db"), "--listen", "127.0.0.1:0", "--port-file",
               self.port_file, "--log-level", "warn"] + args
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=self.log)
        deadline = time.time() + 20
        while not os.path.exists(self.port_file) or not open(self.port_file).read().strip():
            if self.proc.poll() is not None or time.time() > deadline:
                raise RuntimeError("wgserverd did not start: " + " ".join(cmd))
            time.sleep(0.05)
        self.port = int(open(self.port_file).read().strip())

    def request(self, method, target, body=None, headers=None):
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=120)
        data = json.dumps(body).encode() if body is not None else None
        hdrs = {"Content-Type": "application/json"} if data else {}
        hdrs.update(headers or {})
        conn.request(method, target, body=data, headers=hdrs)
        r = conn.getresponse()
        out = r.status, dict(r.getheaders()), r.read()
        conn.close()
        return out

    def stop(self):
        self.proc.terminate()
        try:
            self.proc.wait(20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self.log.close()


def largest_admissible_snapshots(wgserverd, tmp):
    """Bisection on POST /v1/runs of a daemon that computes nothing: the admission decides."""
    d = Daemon(wgserverd, tmp, "probe", ["--workers", "0"])
    try:
        lo, hi = 1, 100000
        if d.request("POST", "/v1/runs", dict(RUN, snapshots=hi))[0] == 202:
            return hi
        while hi - lo > 1:
            mid = (lo + hi) // 2
            status = d.request("POST", "/v1/runs", dict(RUN, snapshots=mid, seed=mid))[0]
            lo, hi = (mid, hi) if status == 202 else (lo, mid)
        return lo
    finally:
        d.stop()


class Sampler(threading.Thread):
    """The highest VmRSS seen, every 10 ms."""

    def __init__(self, pid):
        super().__init__(daemon=True)
        self.pid, self.peak_kb, self.running = pid, 0, True

    def run(self):
        while self.running:
            try:
                self.peak_kb = max(self.peak_kb, status_kb(self.pid, "VmRSS"))
            except (OSError, RuntimeError):
                return
            time.sleep(0.01)

    def stop(self):
        self.running = False
        self.join()
        return self.peak_kb


def stalled_readers(port, target, count):
    socks = []
    for _ in range(count):
        s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)  # a client that reads nothing
        s.connect(("127.0.0.1", port))
        s.sendall(f"GET {target} HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n".encode())
        socks.append(s)
    return socks


def mb(kb):
    return kb / 1024.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--wgserverd", default="build/server/wgserverd")
    ap.add_argument("--smoke", action="store_true", help="3,000 snapshots, 10 readers: seconds")
    ap.add_argument("--snapshots", type=int, help="default: the largest this daemon admits (full), 3000 (smoke)")
    ap.add_argument("--readers", type=int, help="stalled readers (default 30, smoke 10)")
    ap.add_argument("--hold", type=float, help="seconds the readers stall (default 10, smoke 2)")
    ap.add_argument("--readers-limit-mb", type=float, default=300)
    ap.add_argument("--ingest-factor", type=float, default=2,
                    help="the ingest peak's bound, times the result's JSON size (smoke: its growth's)")
    ap.add_argument("--daemon-args", default="", help="more wgserverd arguments, space-separated")
    a = ap.parse_args()
    readers = a.readers or (10 if a.smoke else 30)
    hold = a.hold or (2.0 if a.smoke else 10.0)
    extra = a.daemon_args.split()
    ingest_factor = a.ingest_factor

    with tempfile.TemporaryDirectory(prefix="wg-memory-") as tmp:
        snapshots = a.snapshots or (3000 if a.smoke else largest_admissible_snapshots(a.wgserverd, tmp))
        d = Daemon(a.wgserverd, tmp, "store", ["--workers", "1"] + extra)
        try:
            pid = d.proc.pid
            time.sleep(0.3)
            idle_kb = status_kb(pid, "VmRSS")
            reset_peak(pid)
            sampler = Sampler(pid)
            sampler.start()
            t0 = time.time()
            status, _, body = d.request("POST", "/v1/runs", dict(RUN, snapshots=snapshots))
            if status != 202:
                print(f"the run of {snapshots} snapshots was refused: {body.decode()}", file=sys.stderr)
                return 2
            run_id = json.loads(body)["id"]
            while True:
                rec = json.loads(d.request("GET", f"/v1/runs/{run_id}")[2])
                if rec["state"] in ("done", "failed", "cancelled"):
                    break
                time.sleep(0.1)
            ingest_s = time.time() - t0
            sampled_kb = sampler.stop()
            ingest_peak_kb = max(status_kb(pid, "VmHWM"), sampled_kb)
            if rec["state"] != "done":
                print(f"the run ended {rec['state']}: {rec.get('error')}", file=sys.stderr)
                return 2
            after_kb = status_kb(pid, "VmRSS")
            # The result's size: its Content-Length, header only (HEAD).
            status, headers, _ = d.request("HEAD", f"/v1/runs/{run_id}/result")
            result_bytes = int(headers["Content-Length"])
            status, headers, _ = d.request("HEAD", f"/v1/runs/{run_id}/result", headers={"Accept-Encoding": "gzip"})
            stored_bytes = int(headers["Content-Length"])

            attacks = []  # (name, RSS before, peak)
            for name, target in (("GET /result", f"/v1/runs/{run_id}/result"),
                                 ("GET /export", "/v1/export?protocol=shear&L=8&per=snapshot"),
                                 ("GET /acceptance", f"/v1/runs/{run_id}/acceptance")):
                status = d.request("HEAD" if "result" in target else "GET", target)[0]
                if status != 200:
                    print(f"{target}: HTTP {status}", file=sys.stderr)
                    return 2
                reset_peak(pid)
                before_kb = status_kb(pid, "VmRSS")
                sampler = Sampler(pid)
                sampler.start()
                socks = stalled_readers(d.port, target, readers)
                time.sleep(hold)
                attacks.append((name, before_kb, max(status_kb(pid, "VmHWM"), sampler.stop())))
                for s in socks:
                    s.close()
                time.sleep(0.5)
            # The daemon still serves the whole result afterwards.
            status, headers, body = d.request("GET", f"/v1/runs/{run_id}/result")
            served_ok = status == 200 and len(body) == result_bytes and json.loads(body)["status"] == "ok"
        finally:
            d.stop()

    result_mb = result_bytes / 2**20
    print(f"result: {snapshots} snapshots at L = {RUN['L']}: {result_mb:.1f} MiB of JSON, "
          f"{stored_bytes / 2**20:.1f} MiB stored (gzip); run + ingest {ingest_s:.1f} s")
    print(f"daemon RSS idle {mb(idle_kb):.1f} MiB; peak while the run was computed and ingested "
          f"{mb(ingest_peak_kb):.1f} MiB ({mb(ingest_peak_kb) / result_mb:.2f}x the result); after {mb(after_kb):.1f} MiB")
    for name, before_kb, peak_kb in attacks:
        print(f"{readers} stalled readers of {name} for {hold:.0f} s: RSS before {mb(before_kb):.1f} MiB, "
              f"peak {mb(peak_kb):.1f} MiB ({(mb(peak_kb) - mb(before_kb)) / readers:.2f} MiB per reader)")
    print(f"a reader afterwards got the whole result: {served_ok}")
    failures = []
    if a.smoke:  # a small result: the idle daemon's own memory would dominate, so the growth is checked
        if mb(ingest_peak_kb - idle_kb) > ingest_factor * result_mb:
            failures.append(f"ingest grew the daemon by more than {ingest_factor:g}x the result")
        for name, before_kb, peak_kb in attacks:
            if name == "GET /result" and mb(peak_kb - before_kb) > 2 * result_mb:
                failures.append(f"{readers} stalled readers of {name} grew the daemon by more than 2x the result")
    else:
        if mb(ingest_peak_kb) > ingest_factor * result_mb:
            failures.append(f"ingest peak over {ingest_factor:g}x the result")
        for name, _, peak_kb in attacks:
            if mb(peak_kb) > a.readers_limit_mb:
                failures.append(f"the peak with stalled readers of {name} over {a.readers_limit_mb:.0f} MiB")
    if not served_ok:
        failures.append("the result was not served whole after the readers")
    for f in failures:
        print("FAIL: " + f)
    print("PASS" if not failures else "")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
