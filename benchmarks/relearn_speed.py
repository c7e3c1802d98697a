"""Relearning time at 40, 200 and 1,000 programs and on the seed's corpora (goal: <= 1 s a prompt waits at 1,000 and
on each seed corpus).

The corpora are synthetic but shaped like accepted programs in our scenes (seeded, reproducible): one to three
tasks per program drawn from pick-and-place onto an object or the plate, handing an object to the user's mouth,
moving above an object, and relative nudges, over a dozen object names and a few offsets, sometimes preceded by
get_info. With `--reference DIR` the same is done on the seed's primitive-only corpora (objects, feeding, both).
CPU seconds of the relearning thread (Stitch runs in it, single-threaded), best of `--repeat`:

  - learn: `learner.learn` alone (Stitch + our outer loop, sequence mode);
  - full: a whole `SkillLibrary.relearn` that searches (corpus read, learning, offline naming, verification by
    expansion, one write transaction);
  - next: the relearn after one more accepted program: the last full run's macros replayed (skills/incremental.py);
  - due fg: the relearn after the corpus grew past `refresh` (10%) since the last full run, in the foreground
    (the default): a search the prompt waits for, from the last run's first `keep` macros ("kept", learning.yaml)
    while the corpus has grown by at most `research` since the last search from scratch;
  - due bg: the same with `SkillLibrary(background=True)`: what the prompt waits for (a replay), and "bg full" the
    full run's CPU in its thread, adopted when done; "bg ratio" is the adopted set's ratio beside the foreground's.

    .venv/bin/python benchmarks/relearn_speed.py [--sizes 40,200,1000] [--repeat 3] [--mode sequence] [--json]
        [--reference ../shared/reference]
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
from skillcomposer.skills.learner import learn_with_settings
from skillcomposer.skills.library import RelearnReport, SkillLibrary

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


def seed_corpora(reference: Path) -> list[tuple[str, list[tuple[str, list[Call]]], SchemaStore]]:
    from skillcomposer.program.schemas import load_primitives
    from skillcomposer.skills.corpus import read_many
    from skillcomposer.skills.report import corpus_files

    prims = SchemaStore(load_primitives(str(reference / "primitive_schemas.json")))
    files = {env: corpus_files(reference, env) for env in ("objects", "feeding")}
    files["both"] = files["objects"] + files["feeding"]
    return [(f"seed {name}", [(e.prompt, e.program) for e in read_many(fs).entries], prims)
            for name, fs in files.items()]


def _filled(path: Path, entries: list[tuple[str, list[Call]]], store: SchemaStore, background: bool = False):
    lib = SkillLibrary(path, store, background=background)
    for q, p in entries:
        lib.add_accepted(q, p, "objects")
    return lib


def _relearned(lib: SkillLibrary, mode: str) -> SkillLibrary:
    lib.relearn(mode=mode)
    return lib


def _thread_cpu(fn) -> tuple[float, object]:
    c = time.thread_time()
    value = fn()
    return time.thread_time() - c, value


def measure(name: str, entries: list[tuple[str, list[Call]]], store: SchemaStore, args: argparse.Namespace) -> dict:
    programs = [p for _, p in entries]
    prompts = [q for q, _ in entries]
    t_learn, cpu_learn, result = best_of(
        lambda: learn_with_settings(programs, store, args.mode, sources=prompts), args.repeat)
    extra = entries[len(entries) // 2]  # one more accepted program, as after a prompt
    start = entries[:max(2, int(len(entries) / 1.15))]  # the corpus then grows by 15%: a full run is due
    with tempfile.TemporaryDirectory() as tmp:
        # a fresh library for each repeat: on the same one a second relearn would be a replay, not a search
        libs = [_filled(Path(tmp) / f"lib{i}.db", entries, store) for i in range(max(1, args.repeat))]
        fresh = iter(libs)
        t_relearn, cpu_relearn, lib = best_of(lambda: _relearned(next(fresh), args.mode), args.repeat)
        for other in libs:
            if other is not lib:
                other.close()
        lib.add_accepted(*extra, "objects")
        cpu_next, nxt = _thread_cpu(lambda: lib.relearn(mode=args.mode))
        lib.close()
        fg = _filled(Path(tmp) / "fg.db", start, store)
        fg.relearn(mode=args.mode)
        for q, p in entries[len(start):]:
            fg.add_accepted(q, p, "objects")
        cpu_due_fg, due_fg = _thread_cpu(lambda: fg.relearn(mode=args.mode))
        fg.close()
        bg = _filled(Path(tmp) / "bg.db", start, store, background=True)
        bg.relearn(mode=args.mode)
        for q, p in entries[len(start):]:
            bg.add_accepted(q, p, "objects")
        wall = time.perf_counter()
        due_bg = bg.relearn(mode=args.mode)
        wall_due_bg = time.perf_counter() - wall
        bg.wait_for_learning()
        adopted = bg.last_background
        bg.close()
    if not isinstance(adopted, RelearnReport):
        raise SystemExit(f"{name}: the background relearn failed: {adopted!r}")
    full = learn_with_settings(programs + [extra[1]], store, args.mode, sources=prompts + [extra[0]])
    return {"corpus": name, "programs": len(entries), "learn_s": round(t_learn, 4), "learn_cpu_s": round(cpu_learn, 4),
            "relearn_s": round(t_relearn, 4), "relearn_cpu_s": round(cpu_relearn, 4),
            "next_cpu_s": round(cpu_next, 4), "next_incremental": nxt.incremental,
            "due_fg_cpu_s": round(cpu_due_fg, 4), "due_fg_incremental": due_fg.incremental,
            "due_fg_kept": due_fg.kept,
            "due_bg_cpu_s": round(due_bg.cpu_s, 4), "due_bg_wall_s": round(wall_due_bg, 4),
            "due_bg_incremental": due_bg.incremental, "bg_full_cpu_s": round(adopted.cpu_s, 4),
            "bg_ratio": round(adopted.result.ratio, 3), "fg_ratio": round(due_fg.result.ratio, 3),
            "macros": len(result.macros), "ratio": round(result.ratio, 3), "next_ratio": round(nxt.result.ratio, 3),
            "full_ratio": round(full.ratio, 3), "call_ratio": round(result.call_ratio, 3),
            "steps": len(result.steps), "chosen_ranks": [s.chosen_rank for s in result.steps]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="40,200,1000")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--mode", default="sequence", choices=("sequence", "paper"))
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--reference", default=None, help="the seed's reference folder: also its corpora")
    args = ap.parse_args(argv)
    store = SchemaStore()
    corpora = [(f"synthetic {n}", [(f"prompt {i}", p) for i, p in enumerate(corpus(n))], store)
               for n in [int(s) for s in args.sizes.split(",")]]
    if args.reference:
        corpora += seed_corpora(Path(args.reference))
    rows = [measure(name, entries, st, args) for name, entries, st in corpora]
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        print(f"load average {load:.1f} on {os.cpu_count()} cores; best of {args.repeat}; {args.mode} mode")
        cols = [("corpus", 15, "corpus", "s"), ("programs", 8, "programs", "d"), ("learn", 6, "learn_cpu_s", ".2f"),
                ("full", 6, "relearn_cpu_s", ".2f"), ("next", 6, "next_cpu_s", ".2f"),
                ("due fg", 6, "due_fg_cpu_s", ".2f"), ("kept", 4, "due_fg_kept", "d"),
                ("due bg", 6, "due_bg_cpu_s", ".2f"),
                ("bg full", 7, "bg_full_cpu_s", ".2f"), ("ratio", 6, "ratio", ".2f"),
                ("next ratio", 10, "next_ratio", ".2f"), ("full ratio", 10, "full_ratio", ".2f"),
                ("fg ratio", 8, "fg_ratio", ".2f"), ("bg ratio", 8, "bg_ratio", ".2f")]
        print("CPU seconds of the relearning thread; due fg / due bg: what a prompt waits for once a full run is due")
        print(" ".join(f"{h:>{w}}" for h, w, _, _ in cols))
        for r in rows:
            print(" ".join(f"{r[k]:>{w}{f}}" for _, w, k, f in cols))
    return 0


if __name__ == "__main__":
    sys.exit(main())
