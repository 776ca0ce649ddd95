#!/usr/bin/env python3
"""docs.examples: runs the examples of the user docs against a real wgserverd, as a user would paste them.

Which fenced blocks run (the convention is written down in docs/testing.md, docs.examples):
- ```sh blocks: run by bash, in document order, one shell environment per file (variables and functions a
  block sets are seen by the blocks after it), each block with `set -eo pipefail`. A block must exit 0,
  and every curl in it must carry --fail-with-body (or --fail / -f), so that an HTTP error is an exit code.
- ```python blocks: each run by python3 on its own, with python/ on PYTHONPATH.
- Other blocks (json, plain output, ...) are not run.
Markers, an HTML comment on the line right before the opening fence (invisible in the rendered page):
- <!-- not run: REASON -->: the block is not run (REASON is required: say why it cannot run in the test).
- <!-- expect exit N -->, <!-- expect exit N, output containing "TEXT" -->: the block shows a refusal; it must
  exit with N (curl --fail-with-body exits 22 on HTTP >= 400) and its output (stdout and stderr) must
  contain TEXT (\" in TEXT is a quote).

Each file gets its own daemon: a temp store, a free loopback port (--listen 127.0.0.1:0, --port-file). The
documented URL http://127.0.0.1:8080 is rewritten to the daemon's, and WETGRAN_SERVER points wgclient at
it. A failing block is reported as FILE:LINE with the block, its exit code and its output; the rest of
that file is not run (its blocks may depend on the failed one) and the test fails.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from daemon import Daemon  # noqa: E402

DOC_URL = "http://127.0.0.1:8080"
BLOCK_TIMEOUT = 120  # seconds per block: the examples are tiny runs; a hung wait fails here, not at CTest's limit

NOT_RUN = re.compile(r"^<!--\s*not run:\s*(\S.*?)\s*-->$")
EXPECT = re.compile(r'^<!--\s*expect exit (\d+)(?:, output containing "(.*)")?\s*-->$')
FENCE = re.compile(r"^( *)```(\S*)\s*$")  # a fence may be indented (inside a list item)
CURL = re.compile(r"(?:^|[\s;|&(])curl\s")
CURL_FAILS = re.compile(r"\s(--fail(-with-body)?|-[a-zA-Z]*f[a-zA-Z]*)(?=\s|$)")


class Block:
    def __init__(self, path, line, lang, text, skip, expect_code, expect_text):
        self.path, self.line, self.lang, self.text = path, line, lang, text
        self.skip, self.expect_code, self.expect_text = skip, expect_code, expect_text

    def where(self):
        return "%s:%d" % (self.path, self.line)


def read_blocks(path, shown_path):
    """The fenced blocks of one markdown file with their markers; raises ValueError for a malformed one."""
    lines = open(path, encoding="utf-8").read().split("\n")
    blocks, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        start, indent, lang = i, len(m.group(1)), m.group(2)
        j = i + 1
        while j < len(lines) and not lines[j].lstrip(" ").startswith("```"):
            j += 1
        if j == len(lines):
            raise ValueError("%s:%d: fenced block is not closed" % (shown_path, start + 1))
        marker = lines[start - 1].strip() if start > 0 else ""
        skip = expect_code = expect_text = None
        if marker.startswith("<!--") and ("not run" in marker or "expect" in marker):
            n, e = NOT_RUN.match(marker), EXPECT.match(marker)
            if n:
                skip = n.group(1)
            elif e:
                expect_code = int(e.group(1))
                expect_text = e.group(2).replace('\\"', '"') if e.group(2) is not None else None  # \" is a quote
            else:
                raise ValueError("%s:%d: malformed marker %r (write <!-- not run: REASON --> or "
                                 "<!-- expect exit N, output containing \"TEXT\" -->)" % (shown_path, start, marker))
        body = [s[indent:] if s[:indent].strip() == "" else s for s in lines[start + 1:j]]
        text = "".join(s + "\n" for s in body)
        blocks.append(Block(shown_path, start + 1, lang, text, skip, expect_code, expect_text))
        i = j + 1
    return blocks


def curl_without_fail(text):
    """The first curl command of a shell block that would let an HTTP error pass as success, or None."""
    joined = re.sub(r"\\\n", " ", text)
    for command in joined.split("\n"):
        if CURL.search(command) and not CURL_FAILS.search(" " + command.split("curl", 1)[1]):
            return command.strip()
    return None


def start_daemon(binary, web_root, name):
    """The file's daemon (tests/python/daemon.py), serving the page from web_root."""
    return Daemon(workers=2, binary=binary, prefix="wetgran-docs-%s-" % name, extra_args=["--web-root", web_root])


# Runs one shell block: the variables and functions of the earlier blocks from STATE, the block with errexit,
# then every variable and function the shell holds that it did not hold at the start (and bash's own
# excepted) back into STATE for the next block.
SHELL_WRAPPER = r'''
__baseline=" $(compgen -v | tr '\n' ' ') "
__fbaseline=" $(compgen -A function | tr '\n' ' ') "
source "$__STATE"
__save() {
  local __v
  for __v in $(compgen -v); do
    case "$__v" in __*|BASH*|PIPESTATUS|FUNCNAME|_|OPTIND|OPTARG|REPLY|COLUMNS|LINES) continue ;; esac
    case "$__baseline" in *" $__v "*) continue ;; esac
    declare -p "$__v"
  done
  for __v in $(compgen -A function); do
    case "$__v" in __*) continue ;; esac
    case "$__fbaseline" in *" $__v "*) continue ;; esac
    declare -f "$__v"
  done
}
trap '__save > "$__STATE.next" 2>/dev/null' EXIT
set -eo pipefail
source "$__BLOCK"
'''


def run_block(block, text, env, work, state):
    """(exit code, output) of one block; output is stdout and stderr interleaved."""
    if block.lang == "sh":
        block_file = os.path.join(work, ".block.sh")
        with open(block_file, "w") as f:
            f.write(text)
        env = dict(env, __STATE=state, __BLOCK=block_file)
        args = ["bash", "-c", SHELL_WRAPPER]
    else:
        args = [env["WG_PYTHON"], "-c", text]
    try:
        p = subprocess.run(args, cwd=work, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=BLOCK_TIMEOUT)
        code, out = p.returncode, p.stdout.decode("utf-8", "replace")
    except subprocess.TimeoutExpired as e:
        code = None
        out = (e.stdout or b"").decode("utf-8", "replace") + "\n(timed out after %d s)\n" % BLOCK_TIMEOUT
    if block.lang == "sh" and os.path.exists(state + ".next"):
        os.replace(state + ".next", state)
    return code, out


def check_file(path, shown_path, args):
    """Runs the examples of one file; returns (list of failure texts, blocks run, blocks skipped)."""
    try:
        blocks = read_blocks(path, shown_path)
    except ValueError as e:
        return [str(e)], 0, 0
    runnable = [b for b in blocks if b.lang in ("sh", "python")]
    failures = []
    for b in runnable:
        if b.lang == "sh" and not b.skip:
            bad = curl_without_fail(b.text)
            if bad:
                failures.append("%s: curl without --fail-with-body (an HTTP error would pass unnoticed): %s"
                                % (b.where(), bad))
    if failures:
        return failures, 0, 0
    daemon = start_daemon(args.wgserverd, args.web_root, os.path.splitext(os.path.basename(path))[0])
    work = tempfile.mkdtemp(prefix="wetgran-docs-work-")
    state = os.path.join(work, ".state.sh")
    open(state, "w").close()
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join(args.path + [env.get("PATH", "/usr/bin:/bin")])
    env["PYTHONPATH"] = args.pythonpath
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    env["WETGRAN_SERVER"] = daemon.url
    env["WG_PYTHON"] = args.python
    env.pop("WETGRAN_TOKEN", None)
    ran = skipped = 0
    try:
        for b in runnable:
            if b.skip:
                skipped += 1
                print("%s: not run (%s)" % (b.where(), b.skip))
                continue
            t0 = time.monotonic()
            code, out = run_block(b, b.text.replace(DOC_URL, daemon.url), env, work, state)
            ran += 1
            expected = b.expect_code if b.expect_code is not None else 0
            problem = None
            if code != expected:
                problem = "exited %s, expected %d" % ("(timeout)" if code is None else code, expected)
            elif b.expect_text is not None and b.expect_text not in out:
                problem = "output does not contain %r" % b.expect_text
            print("%s: %s %s (%.1f s)" % (b.where(), b.lang, "FAILED" if problem else "ok", time.monotonic() - t0))
            if args.verbose and not problem:
                print(out, end="" if out.endswith("\n") or not out else "\n")
            if problem:
                failures.append("%s: the %s block %s\n--- block ---\n%s--- output ---\n%s--- daemon log ---\n%s"
                                % (b.where(), b.lang, problem, b.text, out, daemon.read_log()))
                break
    finally:
        daemon.stop()
        shutil.rmtree(work, ignore_errors=True)
    return failures, ran, skipped


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wgserverd", required=True)
    ap.add_argument("--web-root", required=True)
    ap.add_argument("--pythonpath", required=True, help="the python/ directory of the wetgran client")
    ap.add_argument("--python", default=sys.executable, help="interpreter of the python blocks")
    ap.add_argument("--path", action="append", default=[], help="directory put first on PATH (repeatable)")
    ap.add_argument("--root", default=None, help="files are shown relative to this directory")
    ap.add_argument("--verbose", action="store_true", help="also print the output of the blocks that pass")
    ap.add_argument("files", nargs="+")
    args = ap.parse_args()
    args.path = [os.path.abspath(p) for p in args.path]
    args.pythonpath, args.web_root = os.path.abspath(args.pythonpath), os.path.abspath(args.web_root)
    args.wgserverd = os.path.abspath(args.wgserverd)
    for tool in ("bash", "curl", "jq"):
        if not shutil.which(tool):
            print("docs.examples: %s is not installed (scripts/install-deps.sh installs it)" % tool)
            return 1
    failures, ran, skipped = [], 0, 0
    for f in args.files:
        shown = os.path.relpath(f, args.root) if args.root else f
        fl, r, s = check_file(f, shown, args)
        failures += fl
        ran += r
        skipped += s
    print("docs.examples: %d blocks run, %d not run, %d failed" % (ran, skipped, len(failures)))
    for f in failures:
        print("\nFAILED " + f)
    return 1 if failures or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
