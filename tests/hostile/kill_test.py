#!/usr/bin/python3
"""Kills `terrain`, `mesh` and `mission` with SIGKILL and SIGINT at random moments (issue 16).

Each command replaces an earlier output (a world folder, an ITM file, a mission folder). After
every kill the output must be either the old one, byte for byte, or a complete new one; after
SIGINT the command must exit 130 (or 0 if it had finished) and leave no temporary file. After
SIGKILL a temporary left beside the output is allowed (nothing can clean up after SIGKILL) and
counted; the output itself must still be old or complete.

Usage: kill_test.py ITMNAV [--runs N] [--seed S]
"""
import argparse
import hashlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def digest_tree(path):
    """{relative name: sha1} of a file or of every file in a folder; None when absent."""
    if not os.path.exists(path):
        return None
    if os.path.isfile(path):
        with open(path, "rb") as f:
            return {"": hashlib.sha1(f.read()).hexdigest()}
    out = {}
    for name in sorted(os.listdir(path)):
        with open(os.path.join(path, name), "rb") as f:
            out[name] = hashlib.sha1(f.read()).hexdigest()
    return out


def temporaries(folder):
    return sorted(n for n in os.listdir(folder) if ".tmp" in n or n.startswith(".itmnav-probe"))


def timed_run(cmd, cwd, finished=(0,)):
    """Runs cmd to its end; its exit code must be one of `finished`."""
    start = time.monotonic()
    rc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    if rc not in finished:
        raise SystemExit(f"{' '.join(cmd)}: exit code {rc}, expected one of {finished}")
    return time.monotonic() - start


def complete_world(path):
    names = set(os.listdir(path))
    return {"world.json", "world.ply", "global_dem.tif"} <= names and len(names) == 3


def complete_mission(path):
    """mission.json parses, every leg's ITM is there, legs.jsonl holds one line per leg."""
    try:
        with open(os.path.join(path, "mission.json")) as f:
            j = json.load(f)
        with open(os.path.join(path, "legs.jsonl")) as f:
            lines = [json.loads(line) for line in f if line.strip()]
    except (OSError, ValueError):
        return False
    if len(lines) != len(j["legs"]) or not os.path.exists(os.path.join(path, "map.png")):
        return False
    return all(os.path.exists(os.path.join(path, leg["itm_file"])) for leg in j["legs"] if "itm_file" in leg)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("itmnav")
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    itmnav = os.path.abspath(args.itmnav)
    rng = random.Random(args.seed)
    failures = []
    counts = {}
    with tempfile.TemporaryDirectory(prefix="itmnav_kill_") as root:
        def p(name):
            return os.path.join(root, name)

        timed_run([itmnav, "terrain", "--preset", "met", "--seed", "1", "--out", p("world_old")], root)
        timed_run([itmnav, "scan", "--world", p("world_old"), "--at", "10,15", "--out", p("s.pscan")], root)
        timed_run([itmnav, "mesh", p("s.pscan"), "--out", p("itm_old.ply"), "--max-error", "0.03"], root)
        mission = ["mission", "--world", p("world_old"), "--from", "5,8", "--to", "17,9"]
        # A mission that ends short of its goal (exit 4) has still written a complete folder: that is
        # what this test is about, not whether the simulated rover arrives.
        mission_finished = (0, 4)
        timed_run([itmnav] + mission + ["--seed", "1", "--out", p("mission_old")], root, mission_finished)
        jobs = {
            "terrain": dict(cmd=["terrain", "--preset", "met", "--seed", "2", "--out", "{out}"], old=p("world_old"),
                            complete=complete_world, finished=(0,)),
            "mesh": dict(cmd=["mesh", p("s.pscan"), "--out", "{out}"], old=p("itm_old.ply"), complete=None, finished=(0,)),
            "mission": dict(cmd=mission + ["--seed", "2", "--out", "{out}"], old=p("mission_old"), complete=complete_mission,
                            finished=mission_finished),
        }
        for name, job in jobs.items():
            new_ref = p(name + "_new_reference")
            seconds = timed_run([itmnav] + [a.format(out=new_ref) for a in job["cmd"]], root, job["finished"])
            new_digest, old_digest = digest_tree(new_ref), digest_tree(job["old"])
            for sig in (signal.SIGKILL, signal.SIGINT):
                outcomes = {"old": 0, "new": 0, "interrupted-complete": 0, "leftover temporaries": 0}
                for run in range(args.runs):
                    work = p(f"{name}_{sig.name}_{run}")
                    os.mkdir(work)
                    target = os.path.join(work, "out" + (".ply" if name == "mesh" else ""))
                    if os.path.isdir(job["old"]):
                        shutil.copytree(job["old"], target)
                    else:
                        shutil.copy(job["old"], target)
                    delay = rng.uniform(0.0, 1.1 * seconds)
                    proc = subprocess.Popen([itmnav] + [a.format(out=target) for a in job["cmd"]], cwd=work,
                                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                    time.sleep(delay)
                    proc.send_signal(sig)
                    rc = proc.wait(timeout=120)
                    now = digest_tree(target)
                    where = f"{name} {sig.name} run {run} (after {delay:.2f} s, rc {rc})"
                    left = temporaries(work)
                    if now == old_digest:
                        outcomes["old"] += 1
                    elif now == new_digest:
                        outcomes["new"] += 1
                    elif job["complete"] and job["complete"](target):
                        # Complete and consistent (a mission's timings differ run to run); a mission stopped by
                        # SIGINT after its current leg says so in mission.json.
                        interrupted = name == "mission" and '"interrupted"' in open(os.path.join(target, "mission.json")).read()
                        outcomes["interrupted-complete" if interrupted else "new"] += 1
                    else:
                        failures.append(f"{where}: the output is neither the old one nor a complete new one: {now}")
                    if left:
                        outcomes["leftover temporaries"] += 1
                        if sig == signal.SIGINT:
                            failures.append(f"{where}: temporaries left after SIGINT: {left}")
                    if sig == signal.SIGINT and rc not in (130, -signal.SIGINT) + job["finished"]:
                        failures.append(f"{where}: exit code {rc}, expected 130 (or {job['finished']} when it had finished)")
                    if sig == signal.SIGINT and rc == -signal.SIGINT and now != old_digest:
                        failures.append(f"{where}: died of SIGINT after changing its output")
                    shutil.rmtree(work)
                counts[f"{name} {sig.name}"] = outcomes
                print(f"{name:8} {sig.name:8} {args.runs} kills over {seconds:.2f} s: " +
                      ", ".join(f"{k} {v}" for k, v in outcomes.items()), flush=True)
    for f in failures:
        print("FAIL " + f)
    print(f"kill test: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
