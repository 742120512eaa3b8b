#!/usr/bin/python3
"""Hostile-input suite (issue 16): malformed files and option values fed to the itmnav CLI.

Every case states its exit code and the words its message must hold; every run must stay under
1 GB of peak memory (the child's max RSS) and 5 s, leave no temporary file, never print a
library's own message, and leave every file that existed before it byte for byte as it was.

Usage: run_hostile.py ITMNAV [--sanitized] [--only SUBSTRING] [-v]
  --sanitized  the binary is an ASan/UBSan build: time and memory limits are scaled (x10, x4)
"""
import argparse
import hashlib
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hostile_cases import build_cases  # noqa: E402

MEMORY_LIMIT_MB = 1024
TIME_LIMIT_S = 5.0
LEAKED_LIBRARY_WORDS = ("yaml-cpp", "bad_alloc", "_M_default_append", "vector::", "basic_string", "Success",
                        "ERROR 1:", "ERROR 4:", "rtcCommit", "Embree", "terminate called", "stoi", "stod",
                        "internal error", "Segmentation", "core dumped")


def snapshot(root):
    """Every file under root with its digest (outputs of earlier cases included)."""
    out = {}
    for d, _, files in os.walk(root):
        for f in files:
            p = os.path.join(d, f)
            with open(p, "rb") as fh:
                out[p] = hashlib.sha1(fh.read()).hexdigest()
    return out


def peak_rss_mb(cmd, cwd, limit_s):
    """Runs cmd and returns (rc, output, seconds, max RSS in MB, killed) using wait4's rusage."""
    start = time.monotonic()
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.setsid()
        os.chdir(cwd)
        os.dup2(w, 1)
        os.dup2(w, 2)
        os.close(r)
        try:
            os.execv(cmd[0], cmd)
        finally:
            os._exit(127)
    os.close(w)
    chunks = []
    os.set_blocking(r, False)
    killed = False
    status = None
    while True:
        try:
            data = os.read(r, 65536)
            if data:
                chunks.append(data)
        except BlockingIOError:
            pass
        done, st, usage = os.wait4(pid, os.WNOHANG)
        if done:
            status = (st, usage)
            break
        if time.monotonic() - start > limit_s * 4 and not killed:
            os.killpg(pid, signal.SIGKILL)
            killed = True
        time.sleep(0.005)
    while True:
        try:
            data = os.read(r, 65536)
        except BlockingIOError:
            break
        if not data:
            break
        chunks.append(data)
    os.close(r)
    st, usage = status
    rc = os.waitstatus_to_exitcode(st)
    return rc, b"".join(chunks).decode("utf-8", "replace"), time.monotonic() - start, usage.ru_maxrss / 1024.0, killed


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("itmnav")
    ap.add_argument("--sanitized", action="store_true")
    ap.add_argument("--only", default="")
    ap.add_argument("-v", action="store_true")
    args = ap.parse_args()
    itmnav = os.path.abspath(args.itmnav)
    time_limit = TIME_LIMIT_S * (10 if args.sanitized else 1)
    memory_limit = MEMORY_LIMIT_MB * (4 if args.sanitized else 1)
    failures = 0
    with tempfile.TemporaryDirectory(prefix="itmnav_hostile_") as root:
        cases = build_cases(root, itmnav)
        ran = 0
        for case in cases:
            if args.only not in case.name:
                continue
            ran += 1
            case.prepare()
            before = snapshot(root)
            rc, out, seconds, rss, killed = peak_rss_mb([itmnav] + case.args, root, time_limit)
            after = snapshot(root)
            problems = []
            if killed:
                problems.append(f"killed after {seconds:.1f} s")
            if rc != case.rc:
                problems.append(f"exit {rc}, expected {case.rc}")
            for word in case.words:
                if word not in out:
                    problems.append(f"message lacks {word!r}")
            for word in LEAKED_LIBRARY_WORDS:
                if word in out and word not in case.words:
                    problems.append(f"message leaks {word!r}")
            if any(ord(ch) < 9 or ord(ch) == 0xFFFD for ch in out):
                problems.append("message holds raw binary bytes")
            if seconds > time_limit:
                problems.append(f"took {seconds:.2f} s (limit {time_limit:g})")
            if rss > memory_limit:
                problems.append(f"peak memory {rss:.0f} MB (limit {memory_limit})")
            changed = [p for p in before if p in after and before[p] != after[p] and p not in case.may_change]
            vanished = [p for p in before if p not in after and p not in case.may_change]
            leftovers = [p for p in after if ".tmp" in os.path.basename(p)]
            created = [p for p in after if p not in before and p not in case.may_change]
            if changed:
                problems.append("changed files it had no right to: " + ", ".join(os.path.relpath(p, root) for p in changed))
            if vanished:
                problems.append("removed: " + ", ".join(os.path.relpath(p, root) for p in vanished))
            if leftovers:
                problems.append("left temporary files: " + ", ".join(os.path.relpath(p, root) for p in leftovers))
            if case.rc != 0 and created:
                problems.append("a failed run wrote: " + ", ".join(os.path.relpath(p, root) for p in created))
            problems += case.check(root) if case.check else []
            status = "FAIL" if problems else "ok"
            first_line = out.strip().splitlines()[-1] if out.strip() else ""
            print(f"{status:4} {case.name:58} rc={rc:<3} {seconds:5.2f} s {rss:6.0f} MB  {first_line[:150]}")
            for p in problems:
                print(f"       - {p}")
            if problems and args.v:
                print("       output: " + out.strip().replace("\n", "\n               "))
            failures += bool(problems)
        print(f"hostile-input suite: {ran} cases, {failures} failed (limits {time_limit:g} s, {memory_limit} MB per case)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
