"""A real wgserverd for the Python client's tests and the docs' examples (tests/docs): a temp store, a free
loopback port (--listen 127.0.0.1:0 with --port-file), runs computed by its local workers in a work dir
inside the temp dir (removed by stop()). The binary is
`binary` or else WGSERVERD; `extra_args` go to the daemon's command line."""

import os
import shutil
import subprocess
import tempfile
import time


class Daemon:
    def __init__(self, workers=2, token=None, binary=None, extra_args=(), prefix="wetgran-python-"):
        binary = binary or os.environ.get("WGSERVERD")
        if not binary:
            raise RuntimeError("set WGSERVERD to the wgserverd binary")
        self.dir = tempfile.mkdtemp(prefix=prefix)
        port_file = os.path.join(self.dir, "port")
        args = [binary, "--db", os.path.join(self.dir, "wetgran.db"), "--listen", "127.0.0.1:0",
                "--port-file", port_file, "--workers", str(workers), "--log-level", "warn",
                "--work-dir", os.path.join(self.dir, "work"), *extra_args]
        if token:
            with open(os.path.join(self.dir, "token"), "w") as f:
                f.write(token + "\n")
            os.chmod(os.path.join(self.dir, "token"), 0o600)
            args += ["--token-file", os.path.join(self.dir, "token")]
        self.log = open(os.path.join(self.dir, "log"), "w+")
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=subprocess.STDOUT)
        port = None
        for _ in range(400):
            if self.proc.poll() is not None:
                raise RuntimeError("wgserverd exited before listening:\n" + self.read_log())
            try:
                with open(port_file) as f:
                    port = int(f.read().strip() or 0) or None
            except (OSError, ValueError):
                port = None
            if port:
                break
            time.sleep(0.05)
        if not port:
            self.stop()
            raise RuntimeError("wgserverd wrote no port file:\n" + self.read_log())
        self.url = "http://127.0.0.1:%d" % port

    def read_log(self):
        self.log.flush()
        self.log.seek(0)
        return self.log.read()

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
        shutil.rmtree(self.dir, ignore_errors=True)
