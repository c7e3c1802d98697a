"""The framework's own work per prompt, this checkout beside another commit (the current way), in one run.

    PYTHONPATH=src .venv/bin/python benchmarks/own_work.py [--base main] [--variants full] [--prompts 1,2,21]
                                                           [--json out.json]

Runs the offline benchmark's sequences (both scenes, one run, one process at a time) twice: with the code of
`--base` (exported by `git archive` into a temporary directory) and with this checkout's src/, and prints for
single-object and multi-object prompts the median and 90th percentile of the own work per prompt.

Own work: everything in a turn that is not the model's thinking. Here the model is the offline planner, so its
time stands in for the model's and is left out, as an LLM's would be: own work = the turn's CPU seconds
(time.process_time around Session.handle: validation, safety checks, the dry run's physics and monitoring, the
real run or its adoption, relearning) minus the CPU seconds spent inside the four roles (coder, evaluator,
documenter, summarizer). The planner's share is printed beside it. CPU time, because the machine is shared;
wall time is printed too with the load average.

Single-object prompts: the seed's Object Manipulation, Spatial Reasoning and Human-Robot Interaction
categories (one object handled); multi-object: Multi-Step Actions, Goal Planning, Multi-Step Human-Robot
Interaction.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SINGLE = ("Object Manipulation", "Spatial Reasoning", "Human-Robot Interaction")
ROLES = (("coder", "write"), ("evaluator", "judge"), ("documenter", "document"), ("summarizer", "summarize"))
ROOT = Path(__file__).resolve().parents[1]


# ------------------------------------------------------------------------------------------ worker
class _RoleClock:
    """Wraps the roles' methods of a session: CPU and wall seconds spent inside them, cumulative."""

    def __init__(self) -> None:
        self.cpu = 0.0
        self.wall = 0.0

    def wrap(self, role, method: str) -> None:
        inner = getattr(role, method)

        def timed(*args, **kwargs):
            c0, t0 = time.process_time(), time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                self.cpu += time.process_time() - c0
                self.wall += time.perf_counter() - t0
        setattr(role, method, timed)


def _worker(out: Path, variants: tuple[str, ...], prompts: tuple[int, ...] | None) -> None:
    """Runs in a subprocess with the measured code first on sys.path; writes own_work.json (a row per
    episode)."""
    from skillcomposer.bench.episodes import EpisodeLog
    from skillcomposer.bench.runner import BenchPlan, default_session_factory, run_sequence
    from skillcomposer.bench.suite import SCENES

    clock = _RoleClock()

    def factory(config):
        session = default_session_factory(config)
        for role, method in ROLES:
            clock.wrap(getattr(session.roles, role), method)
        return session

    marks: dict[tuple[str, int], tuple[float, float]] = {}
    last = [0.0, 0.0]

    def report(ev: dict) -> None:
        marks[(ev["sequence"], ev["prompt_id"])] = (clock.cpu - last[0], clock.wall - last[1])
        last[:] = [clock.cpu, clock.wall]

    flags = {"llm": "offline", "evaluator_policy": "strict"}
    plan = BenchPlan(out=out, variants=variants, scenes=SCENES, runs=1, flags=flags, prompt_ids=prompts)
    out.mkdir(parents=True, exist_ok=True)
    for spec in plan.sequences():
        last[:] = [clock.cpu, clock.wall]
        run_sequence(plan, spec, set(), report, factory)
    rows = []
    for e in EpisodeLog(out / "episodes.jsonl").load():
        seq = f"{e.variant.replace('+', '-')}_{e.scene}_run{e.run}"
        role_cpu, role_wall = marks.get((seq, e.prompt_id), (0.0, 0.0))
        cpu, wall = float(e.extra["cpu_s"]), float(e.extra["wall_s"])
        rows.append({"prompt_id": e.prompt_id, "category": e.category, "variant": e.variant,
                     "success": e.success, "cpu_s": cpu, "wall_s": wall, "model_cpu_s": role_cpu,
                     "own_cpu_s": max(0.0, cpu - role_cpu),
                     "own_wall_s": max(0.0, wall - role_wall), "program": _program(out / e.trace)})
    (out / "own_work.json").write_text(json.dumps(rows), encoding="utf-8")


def _program(trace: Path):
    return json.loads(trace.read_text(encoding="utf-8"))["turn"].get("program")


# ------------------------------------------------------------------------------------------ driver
def _export(rev: str, dest: Path) -> Path:
    """`git archive` of rev's src/ into dest; returns the src directory."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src"], check=True, capture_output=True)
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive.stdout, check=True)
    return dest / "src"


def _measure(src: Path, out: Path, args: argparse.Namespace) -> list[dict]:
    env = {**os.environ, "PYTHONPATH": str(src), "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", str(out), "--variants", args.variants]
    if args.prompts:
        cmd += ["--prompts", args.prompts]
    subprocess.run(cmd, env=env, check=True)
    return json.loads((out / "own_work.json").read_text(encoding="utf-8"))


def _p90(xs: list[float]) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, round(0.9 * (len(xs) - 1)))]


def _summary(rows: list[dict]) -> dict[str, dict[str, float]]:
    out = {}
    for group, keep in (("single-object", lambda r: r["category"] in SINGLE),
                        ("multi-object", lambda r: r["category"] not in SINGLE)):
        sel = [r for r in rows if keep(r)]
        if not sel:
            continue
        own = [r["own_cpu_s"] for r in sel]
        out[group] = {"n": len(sel), "median": statistics.median(own), "p90": _p90(own), "max": max(own),
                      "median_wall": statistics.median(r["own_wall_s"] for r in sel),
                      "planner_median": statistics.median(r["model_cpu_s"] for r in sel),
                      "ok": sum(r["success"] for r in sel)}
    return out


def _print(results: dict[str, list[dict]]) -> None:
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; own work = turn CPU minus the "
          "roles' CPU (seconds per prompt)")
    print(f"{'code':22} {'prompts':14} {'n':>3} {'median':>7} {'p90':>7} {'max':>7} {'wall med':>8} "
          f"{'planner':>7} {'ok':>3}")
    for name, rows in results.items():
        for group, s in _summary(rows).items():
            print(f"{name:22} {group:14} {s['n']:3} {s['median']:7.3f} {s['p90']:7.3f} {s['max']:7.3f} "
                  f"{s['median_wall']:8.3f} {s['planner_median']:7.3f} {s['ok']:3}")
        own, turns = sum(r["own_cpu_s"] for r in rows), sum(r["cpu_s"] for r in rows)
        print(f"{name:22} total own CPU {own:.1f} s, turns {turns:.1f} s")
    ra, rb = list(results.values())
    ka, kb = _keyed(ra), _keyed(rb)
    diff = sorted(k[1] for k in ka if ka[k] != kb.get(k))
    print(f"same successes and programs: {not diff}" + (f" (differ: prompts {diff})" if diff else ""))


def _keyed(rows: list[dict]) -> dict:
    return {(r["variant"], r["prompt_id"]): (r["success"], r["program"]) for r in rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default="main", help="the commit to compare with (default: main)")
    ap.add_argument("--variants", default="full")
    ap.add_argument("--prompts", default=None, help="prompt ids (default: all 40)")
    ap.add_argument("--json", default=None, help="also write the per-prompt figures here")
    ap.add_argument("--worker", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    variants = tuple(args.variants.split(","))
    prompts = tuple(int(x) for x in args.prompts.split(",")) if args.prompts else None
    if args.worker:
        _worker(Path(args.worker), variants, prompts)
        return
    tmp = Path(tempfile.mkdtemp(prefix="own-work-"))
    results = {}
    for name, src in ((f"base {args.base}", _export(args.base, tmp)), ("this checkout", ROOT / "src")):
        results[name] = _measure(src, tmp / name.split()[0], args)
    _print(results)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1), encoding="utf-8")


if __name__ == "__main__":
    main()
