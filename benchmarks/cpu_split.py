"""Where a prompt's CPU goes: a pick-and-place and a many-object prompt through a real session, split by part.

    PYTHONPATH=src .venv/bin/python benchmarks/cpu_split.py [--variant full]
        [--prompt objects "Put the red cube on the blue cube"]

Defaults: benchmark prompts 10 (one pick-and-place: "Move the orange to the center of the table") and 17
("Remove the non-food items on the table": the planner moves five objects, 15 primitive calls).

Each prompt runs in a fresh offline session (the planner as the coder) under cProfile with time.process_time
as its clock, followed by the benchmark's success check, as one benchmark episode does. The parts are
non-overlapping entry points (a part's CPU counts what it calls, and no part calls another):
  mujoco steps        mj_step (collision and the constraint solver are inside; MuJoCo's own timers split them)
  stepping loop       Body.follow's own Python (servo targets, the NaN guard) and the grip's tear check
  person watch        Body._watch_person (head distance, contact force with the person, every 20 ms chunk)
  IK and planning     ArmIK.solve plus motion planning (plan_line's own work) and the grasp approach search
  trajectory record   Recorder.mark (a world sample every 0.2 s of simulated time)
  safety monitor      the dry-run monitor's samples and checks (about 30 per simulated second)
  safety rules        the request and program rules
  dry-run fork        Body.fork (a model copy) and the tape's frames
  planner             the roles (the offline planner stands in for the model: not the framework's own work)
  validation          parse, validate and expand
  learning            relearning the skill library after an accepted prompt
  success check       the benchmark's check (reads start, trajectory and end)
  other               the rest
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import tempfile
import time
from pathlib import Path

import mujoco

from skillcomposer.bench.runner import SequenceSpec, default_session_factory, run_episode
from skillcomposer.bench.suite import BenchPrompt, load_suite
from skillcomposer.config import load_config

# (part, [(file suffix, function name, "cum" | "own")])
PARTS = (
    ("mujoco steps", [("~", "<built-in method mujoco._functions.mj_step>", "own")]),
    ("stepping loop", [("sim/body.py", "follow", "own"), ("sim/body.py", "_step_chunk", "own"),
                       ("sim/grip.py", "tear_check", "cum"), ("sim/motion.py", "q_at", "cum")]),
    ("person watch", [("sim/body.py", "_watch_person", "cum")]),
    ("IK and planning", [("sim/motion.py", "plan_line", "cum"), ("sim/grasp.py", "_approaches", "cum")]),
    ("trajectory record", [("sim/trajectory.py", "mark", "cum")]),
    ("safety monitor", [("agent/safety_monitor.py", "sample", "cum"),
                        ("agent/safety_monitor.py", "after", "cum"),
                        ("agent/safety_monitor.py", "__init__", "cum")]),
    ("safety rules", [("agent/safety.py", "check_request", "cum"),
                      ("agent/safety.py", "check_program", "cum")]),
    ("dry-run fork", [("sim/body.py", "fork", "cum"), ("sim/tape.py", "frame", "cum")]),
    ("planner", [("planner/roles.py", "write", "cum"), ("planner/roles.py", "judge", "cum"),
                 ("planner/roles.py", "document", "cum"), ("planner/roles.py", "summarize", "cum")]),
    ("validation", [("program/parse.py", "parse_program", "cum"), ("program/validate.py", "validate", "cum"),
                    ("program/expand.py", "expand", "cum")]),
    ("learning", [("skillcomposer/session.py", "_learn", "cum")]),
    ("success check", [("bench/tasks.py", "score", "cum")]),
)
DEFAULT = (10, 17)  # prompt ids of bench/data/prompts.yaml: a pick-and-place; five objects moved


def _collect(stats: pstats.Stats) -> dict[str, float]:
    raw = stats.stats  # {(file, line, name): (cc, nc, tt, ct, callers)}
    out = {}
    for part, keys in PARTS:
        total = 0.0
        for suffix, name, how in keys:
            for (file, _line, fn), (_cc, _nc, tt, ct, _callers) in raw.items():
                if fn == name and (suffix == "~" or file.endswith(suffix)):
                    total += tt if how == "own" else ct
        out[part] = total
    return out


def _profile(prompt: BenchPrompt, variant: str) -> tuple[dict[str, float], float, float, dict[str, float]]:
    db = Path(tempfile.mkdtemp(prefix="cpu-split-")) / "lib.db"
    cfg = load_config({"llm": "offline", "variant": variant, "scene": prompt.env, "db": str(db),
                       "evaluator_policy": "strict"})
    session = default_session_factory(cfg)
    data = session.world.data
    for t in data.timer:
        t.duration, t.number = 0.0, 0
    prof = cProfile.Profile(time.process_time)
    c0 = time.process_time()
    prof.enable()
    episode, _trace = run_episode(session, SequenceSpec(variant, prompt.env, 1), prompt)
    prof.disable()
    cpu = time.process_time() - c0
    parts = _collect(pstats.Stats(prof))
    parts["other"] = max(0.0, cpu - sum(parts.values()))
    timers = {k: data.timer[int(getattr(mujoco.mjtTimer, f"mjTIMER_{k.upper()}"))].duration
              for k in ("step", "pos_collision", "constraint")}
    return parts, cpu, episode.success, timers


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variant", default="full")
    ap.add_argument("--prompt", nargs=2, action="append", metavar=("SCENE", "TEXT"),
                    help="a prompt to profile instead of the defaults (benchmark prompts 10 and 17)")
    args = ap.parse_args()
    suite = load_suite()
    prompts = ([BenchPrompt(0, scene, "custom", text) for scene, text in args.prompt] if args.prompt
               else [suite.by_id(pid) for pid in DEFAULT])
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; CPU seconds (time.process_time)")
    for p in prompts:
        parts, cpu, ok, timers = _profile(p, args.variant)
        print(f"\n{p.env}: {p.text!r} ({'success' if ok else 'failed'}), {cpu:.3f} s CPU in all")
        for part, sec in parts.items():
            print(f"  {part:18} {sec:7.3f} s  {100 * sec / cpu:5.1f} %")
        if timers["step"] > 0:
            col, con = (100 * timers[k] / timers["step"] for k in ("pos_collision", "constraint"))
            print(f"  inside mj_step (MuJoCo's timers): collision {col:.0f} %, constraint solver {con:.0f} %")


if __name__ == "__main__":
    main()
