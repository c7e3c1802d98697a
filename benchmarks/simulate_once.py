"""Simulate once vs. a second run: CPU time per prompt of the offline benchmark, both ways, in one run.

    PYTHONPATH=src .venv/bin/python benchmarks/simulate_once.py [--variants full] [--prompts 1,2,21] [--out DIR]

Runs the benchmark's sequences in this process (one job), first with the default (the real world adopts the
accepted dry run, sim/tape.py), then with `--second-run` (the program is simulated again), and prints for each
prompt category the median and 90th percentile of the CPU seconds of a turn (time.process_time around
Session.handle: planning, checks, dry run, execution, learning), the successes, and whether the two ways
recorded the same successes and programs. CPU time, because the machine is usually shared.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
from pathlib import Path

from skillcomposer.bench.episodes import EpisodeLog
from skillcomposer.bench.runner import BenchPlan, run_plan
from skillcomposer.bench.suite import SCENES


def _run(out: Path, variants, prompts, second: bool) -> list:
    flags = {"llm": "offline", "evaluator_policy": "strict", "second_run": second or None}
    plan = BenchPlan(out=out, variants=variants, scenes=SCENES, runs=1, flags=flags, prompt_ids=prompts)
    run_plan(plan, jobs=1)
    return EpisodeLog(out / "episodes.jsonl").load()


def _p90(xs: list[float]) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, round(0.9 * (len(xs) - 1)))]


def _programs(out: Path, eps) -> dict:
    return {e.key: (e.success, json.loads((out / e.trace).read_text())["turn"].get("program")) for e in eps}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", default="full")
    ap.add_argument("--prompts", default=None, help="prompt ids (default: all 40)")
    ap.add_argument("--out", default=None, help="keep the two runs here (default: a temporary directory)")
    args = ap.parse_args()
    variants = tuple(args.variants.split(","))
    prompts = tuple(int(x) for x in args.prompts.split(",")) if args.prompts else None
    root = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="simulate-once-"))
    runs = {}
    for name, second in (("adopt dry run", False), ("second run", True)):
        out = root / name.replace(" ", "-")
        runs[name] = (out, _run(out, variants, prompts, second))
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; CPU seconds per turn")
    print(f"{'category':34} {'way':14} {'n':>3} {'median':>7} {'p90':>7} {'ok':>4} {'replayed':>8}")
    cats = sorted({e.category for _, eps in runs.values() for e in eps})
    for cat in cats:
        for name, (_, eps) in runs.items():
            cpu = [float(e.extra["cpu_s"]) for e in eps if e.category == cat]
            ok = sum(e.success for e in eps if e.category == cat)
            rep = sum(bool(e.extra.get("replayed")) for e in eps if e.category == cat)
            print(f"{cat:34} {name:14} {len(cpu):3} {statistics.median(cpu):7.3f} {_p90(cpu):7.3f} {ok:4} {rep:8}")
    (a_out, a), (b_out, b) = runs["adopt dry run"], runs["second run"]
    total = {k: sum(float(e.extra["cpu_s"]) for e in eps) for k, (_, eps) in runs.items()}
    print(f"total CPU: adopt {total['adopt dry run']:.1f} s, second run {total['second run']:.1f} s, ratio "
          f"{total['adopt dry run'] / total['second run']:.2f}")
    same = _programs(a_out, a) == _programs(b_out, b)
    print(f"same successes and programs both ways: {same}; runs kept in {root}")


if __name__ == "__main__":
    main()
