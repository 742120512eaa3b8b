#!/usr/bin/env python3
"""`itmnav view` stops on SIGTERM at once, however soon after it began serving.

cpp-httplib ignores a stop that comes before its listening loop has begun, and the loop then
runs for ever; on a loaded machine a SIGTERM right after "serving" hung the console about one
time in a hundred. Each run here is terminated the moment it prints its URL (the race), and
must exit (0, or 130) within a few seconds.
Usage: view_stop_test.py ITMNAV [--runs N]
"""
import argparse
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("itmnav")
    ap.add_argument("--runs", type=int, default=200)
    args = ap.parse_args()
    failures = []
    with tempfile.TemporaryDirectory() as served:
        for run in range(args.runs):
            proc = subprocess.Popen([args.itmnav, "view", served, "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                    text=True)
            line = proc.stdout.readline()
            proc.terminate()
            try:
                code = proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                failures.append(f"run {run}: still serving 10 s after SIGTERM ({line.strip()!r})")
                continue
            if "serving" not in line or code not in (0, 130):
                failures.append(f"run {run}: printed {line.strip()!r}, exited {code}: {proc.stderr.read().strip()}")
    for f in failures:
        print(f)
    print(f"{args.runs - len(failures)} of {args.runs} runs stopped at once on SIGTERM")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
