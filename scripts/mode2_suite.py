#!/usr/bin/env python3
"""Mode II over every world: the reach table of docs/BENCHMARKS.md ("Mode II over all worlds").

Usage: scripts/mode2_suite.py [--seeds N] [--noises 0.05,0.10,0.15] [--jobs J] [--gen K]
                              [--bin target/release/acotc] [--json OUT] [-- NAVIGATE OPTIONS...]

Runs `acotc navigate PLAN --robot sim --world WORLD --noise X --seed S --time-scale 50 --json`
for every world below, noise level and seed 1..N, J at a time, and prints per world and noise:
reached (the navigation's verdict), truly within a cell of the target (the simulator's truth),
collisions, the pose error at arrival against the simulator's truth (mean, max), the pose error
over the whole run (each run's mean over its poses, averaged), the looks around at the target,
and a total row per noise level. Options after `--` go to every navigation (e.g. `--localize scan`).
The simulated robot runs in lock-step (navigate's default `--sim-clock`), so the table repeats
exactly, whatever J (default 6) and whatever else the machine does; `-- --sim-clock real-time`
gives the robot that drives on while it waits, whose runs vary by a run or two.

The worlds: every shipped Mode II world (the known cluttered and narrow-gap maps, the half-known
random world, the hidden cluttered, rooms, trap and slalom worlds planned on free50, the wide
rooms with a 4 cm body) and K generated worlds of scripts/make_drift_worlds.py (half of their
obstacles known), written into a temporary folder.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

SHIPPED = [
    ("cluttered50 (known)", "maps/cluttered50.json", "maps/cluttered50.json", []),
    ("narrow_gap50 (known)", "maps/narrow_gap50.json", "maps/narrow_gap50.json", []),
    ("random50 (half known)", "maps/random50_partial.json", "maps/random50.json", []),
    ("cluttered50 (hidden)", "maps/free50.json", "maps/cluttered50.json", []),
    ("rooms50 (hidden)", "maps/free50.json", "maps/rooms50.json", []),
    ("trap50 (hidden)", "maps/free50.json", "maps/trap50.json", []),
    ("slalom50 (hidden)", "maps/free50.json", "maps/slalom50.json", []),
    ("rooms50_wide, 4 cm body (hidden)", "maps/free50.json", "maps/rooms50_wide.json", ["--robot-radius-cm", "4"]),
]


# The cell of every world the suite runs (50 × 50 cells of 4 cm).
CELL_CM = 4.0


def run(binary, plan, world, noise, seed, extra):
    cmd = [binary, "navigate", plan, "--robot", "sim", "--world", world, "--noise", str(noise), "--seed", str(seed),
           "--time-scale", "50", "--json", "--quiet"] + extra
    try:
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=900)
        r = json.loads(p.stdout)
    except (subprocess.TimeoutExpired, ValueError):
        return {"reached": False, "collisions": 0, "why": "no report (timeout or crash)"}
    return {
        "reached": bool(r.get("reached")),
        "collisions": int(r.get("collisions", 0)),
        "pose_error_final": (r.get("pose_error_cm") or {}).get("final"),
        "pose_error_mean": (r.get("pose_error_cm") or {}).get("mean"),
        "looks": (r.get("localization") or {}).get("looks", 0),
        "true_target_error": r.get("true_target_error_cm"),
        "why": (r.get("outcome") or {}).get("why", ""),
        "replans": r.get("replans"),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--noises", default="0.05,0.10,0.15")
    # The simulated robot runs in lock-step (navigate's default): a run's result does not depend
    # on how busy the machine is, so more jobs than cores only make the suite faster.
    ap.add_argument("--jobs", type=int, default=6)
    ap.add_argument("--gen", type=int, default=3)
    ap.add_argument("--bin", default=os.environ.get("ACOTC", "target/release/acotc"))
    ap.add_argument("--json")
    ap.add_argument("extra", nargs="*")
    a = ap.parse_args()
    noises = [float(n) for n in a.noises.split(",")]
    worlds = list(SHIPPED)
    tmp = tempfile.mkdtemp(prefix="acotc-worlds-")
    if a.gen > 0:
        subprocess.run([sys.executable, os.path.join(ROOT, "scripts/make_drift_worlds.py"), tmp, str(a.gen)], check=True)
        for k in range(1, a.gen + 1):
            worlds.append((f"gen{k} (half known)", f"{tmp}/gen{k}_plan.json", f"{tmp}/gen{k}_world.json", []))
    jobs = [(w, n, s) for w in worlds for n in noises for s in range(1, a.seeds + 1)]
    binary = os.path.join(ROOT, a.bin) if not os.path.isabs(a.bin) else a.bin
    try:
        with ThreadPoolExecutor(a.jobs) as pool:
            results = list(pool.map(lambda j: run(binary, j[0][1], j[0][2], j[1], j[2], j[0][3] + a.extra), jobs))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    table = {}
    for (w, n, s), r in zip(jobs, results):
        table.setdefault((w[0], n), []).append(dict(r, seed=s))
    print("| world | noise | reached | truly within a cell of the target | collisions "
          "| pose error at arrival, cm (mean, max) | pose error over the run, cm (mean) | looks around at the target (mean) |")
    print("|---|---|---|---|---|---|---|---|")

    def row(name, n, rs):
        ok = [r for r in rs if r["reached"]]
        pe = [r["pose_error_final"] for r in ok if r["pose_error_final"] is not None]
        col = sum(r["collisions"] for r in rs)
        mean = sum(pe) / len(pe) if pe else float("nan")
        # The drift between the stops and the looks: the mean over each run's poses, averaged.
        over = [r["pose_error_mean"] for r in ok if r.get("pose_error_mean") is not None]
        looks = [r.get("looks") or 0 for r in ok]
        # "Reached" is the navigation's own verdict, from the robot's pose estimate; the simulator
        # knows where the robot truly stopped.
        near = sum(1 for r in ok if r["true_target_error"] is not None and r["true_target_error"] <= CELL_CM)
        print(f"| {name} | {n:.2f} | {len(ok)}/{len(rs)} ({100 * len(ok) / len(rs):.0f} %) "
              f"| {near}/{len(rs)} ({100 * near / len(rs):.0f} %) | {col} | "
              f"{mean:.1f}, {max(pe, default=float('nan')):.1f} | "
              f"{sum(over) / len(over) if over else float('nan'):.1f} | "
              f"{sum(looks) / len(looks) if looks else float('nan'):.1f} |")

    for w in worlds:
        for n in noises:
            row(w[0], n, table[(w[0], n)])
    for n in noises:
        row("**all worlds**", n, [r for w in worlds for r in table[(w[0], n)]])
    if a.json:
        out = [{"world": w, "noise": n, "runs": rs} for (w, n), rs in table.items()]
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
