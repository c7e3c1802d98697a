"""Relearning time at 40, 200 and 1,000 programs (goal: <= 0.1 s at 40, <= 1 s at 1,000).

The corpora are synthetic but shaped like accepted programs in our scenes (seeded, reproducible): one to three
tasks per program drawn from pick-and-place onto an object or the plate, handing an object to the user's mouth,
moving above an object, and relative nudges, over a dozen object names and a few offsets, sometimes preceded by
get_info. Timed: `learner.learn` (Stitch + our outer loop, sequence mode, the default) and the whole
`SkillLibrary.relearn` on a file database (corpus read, learning, offline naming, verification by expansion,
one write transaction), best of `--repeat` runs each.

    .venv/bin/python benchmarks/relearn_speed.py [--sizes 40,200,1000] [--repeat 3] [--mode sequence] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import random
import sys
import tempfile
import time
from pathlib import Path

from skillcomposer.program.model import Call
from skillcomposer.program.schemas import SchemaStore
from skillcomposer.skills.learner import learn
from skillcomposer.skills.library import SkillLibrary

OBJECTS = ["Cube1", "Cube2", "Cube3", "Banana1", "Banana2", "Apple", "Can", "Sphere", "Cup", "Fork", "Spoon", "Peach"]
GOALS = {"objects": 0.4, "feeding": 0.1}


def task(rng: random.Random) -> list[Call]:
    obj = rng.choice(OBJECTS)
    kind = rng.random()
    if kind < 0.35:
        dest = rng.choice([o for o in OBJECTS if o != obj])
        return [Call("move_to_object", {"name": obj}), Call("grasp_object", {"name": obj}),
                Call("move_to_object", {"name": dest, "offset_z": rng.choice([0.05, 0.1, 0.15])}),
                Call("release_object", {})]
    if kind < 0.6:
        return [Call("move_to_object", {"name": obj}), Call("grasp_object", {"name": obj}),
                Call("move_to_object", {"name": "Plate", "offset_z": 0.05}), Call("release_object", {})]
    if kind < 0.8:
        return [Call("move_to_object", {"name": obj}), Call("grasp_object", {"name": obj, "lift_height": 0.2}),
                Call("move_to_object", {"name": "mouth", "offset_y": -0.05, "offset_z": 0.0})]
    if kind < 0.9:
        return [Call("move_to_object", {"name": obj, "offset_z": rng.choice([0.1, 0.2])})]
    return [Call("move_to_position", {"x": rng.choice([-0.1, 0.1]), "y": 0.0, "z": 0.0, "relative": True})]


def corpus(n: int, seed: int = 0) -> list[list[Call]]:
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        prog = [Call("get_info", {})] if rng.random() < 0.3 else []
        for _ in range(rng.choice([1, 1, 2, 3])):
            prog += task(rng)
        out.append(prog)
    return out


def best_of(fn, repeat: int) -> tuple[float, float, object]:
    """Best wall time and best CPU time of this process (Stitch runs in-process, single-threaded), and the value.

    CPU time is reported too because the build machines are shared: under load, wall time measures the
    neighbours."""
    best, best_cpu, value = float("inf"), float("inf"), None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        value = fn()
        best = min(best, time.perf_counter() - t)
        best_cpu = min(best_cpu, time.process_time() - c)
    return best, best_cpu, value


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="40,200,1000")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--mode", default="sequence", choices=("sequence", "paper"))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    store = SchemaStore()
    rows = []
    for n in [int(s) for s in args.sizes.split(",")]:
        programs = corpus(n)
        t_learn, cpu_learn, result = best_of(lambda p=programs: learn(p, store, args.mode), args.repeat)
        with tempfile.TemporaryDirectory() as tmp:
            lib = SkillLibrary(Path(tmp) / "lib.db")
            for i, p in enumerate(programs):
                lib.add_accepted(f"prompt {i}", p, "objects")
            t_relearn, cpu_relearn, _ = best_of(lambda lib=lib: lib.relearn(mode=args.mode), args.repeat)
            lib.close()
        rows.append({"programs": n, "learn_s": round(t_learn, 4), "learn_cpu_s": round(cpu_learn, 4),
                     "relearn_s": round(t_relearn, 4), "relearn_cpu_s": round(cpu_relearn, 4),
                     "macros": len(result.macros), "ratio": round(result.ratio, 3),
                     "call_ratio": round(result.call_ratio, 3), "steps": len(result.steps),
                     "chosen_ranks": [s.chosen_rank for s in result.steps]})
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        print(f"load average {load:.1f} on {os.cpu_count()} cores; best of {args.repeat}; {args.mode} mode")
        print(f"{'programs':>8} {'learn s':>8} {'(cpu)':>7} {'relearn s':>10} {'(cpu)':>7} {'macros':>6} {'ratio':>6}"
              "  chosen ranks")
        for r in rows:
            print(f"{r['programs']:>8} {r['learn_s']:>8.3f} {r['learn_cpu_s']:>7.3f} {r['relearn_s']:>10.3f} "
                  f"{r['relearn_cpu_s']:>7.3f} {r['macros']:>6} {r['ratio']:>6.2f}  {r['chosen_ranks']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
