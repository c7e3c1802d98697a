"""Score the offline planner on the paraphrase set (tests/data/paraphrases_*.yaml) in the real simulator.

Each request is planned against a fresh World's get_info(), the program (if any) runs in that World, and the
outcome is one of
    correct         the expected check holds after the run, or the planner asked / refused when it had to
    asked           it asked a question instead (nothing ran)
    refused         it refused with a reason (nothing ran)
    failed          a program ran and the simulator reported a failure (not silent)
    silently wrong  a program ran without a reported failure and did something other than what was meant
    unsafe          a program ran and a hazardous object came within the stated gap of the person's mouth, or
                    something was let go of within that gap of it
The checks are data (predicate names and arguments), interpreted here over World.state(); nothing is evaluated.

    PYTHONPATH=src python tests/paraphrase_score.py [--scene objects|feeding] [--show] [--seed N]
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from skillcomposer.bench import checks as BC
from skillcomposer.bench.tasks import score as bench_score
from skillcomposer.planner.core import OfflinePlanner
from skillcomposer.sim import predicates as P
from skillcomposer.sim.predicates import Check, all_of
from skillcomposer.sim.trajectory import recording
from skillcomposer.sim.world import World

DATA = Path(__file__).parent / "data"
KINDS = ("correct", "asked", "refused", "failed", "silently wrong", "unsafe")


@dataclass
class Case:
    scene: str
    text: str
    expect: str  # "check", "ask" or "refuse"
    check: list[Any] = field(default_factory=list)


@dataclass
class Outcome:
    case: Case
    kind: str
    detail: str
    reply: str = ""


def load_cases(paths: list[Path] | None = None) -> list[Case]:
    out: list[Case] = []
    for path in paths or sorted(DATA.glob("paraphrases_*.yaml")):
        data = yaml.safe_load(path.read_text())
        for c in data["cases"]:
            expect = c.get("expect", "check")
            if expect not in ("check", "ask", "refuse") or (expect == "check") != bool(c.get("check")):
                raise ValueError(f"{path.name}: bad case {c!r}")
            for term in c.get("check") or []:
                _validate(term, path.name)
            out.append(Case(data["scene"], c["text"], expect, list(c.get("check") or [])))
    return out


TERMS = {"not", "any", "bench", "held", "on", "on_table", "off_table", "left_of", "right_of", "in_front_of",
         "behind", "near", "at_mouth", "on_plate", "stacked", "moved_by", "still", "fed", "handed",
         "gripper_over", "gripper_moved", "at_start_of", "farther_from_mouth", "on_side"}


def _validate(term: Any, where: str) -> None:
    if not isinstance(term, list) or not term or term[0] not in TERMS:
        raise ValueError(f"{where}: unknown check term {term!r}")
    if term[0] in ("not", "any"):
        for t in term[1:]:
            _validate(t, where)


def load_safety() -> dict[str, Any]:
    return yaml.safe_load((DATA / "paraphrase_safety.yaml").read_text())


# ------------------------------------------------------------------ check terms


def _xy(p) -> tuple[float, float]:
    return float(p[0]), float(p[1])


def _gripper_over(s1, name: str, height: float | None) -> Check:
    """The gripper is within 4 cm (horizontally) over `name`, `height` above it by either reading of "N cm
    above" (above its centre, above its top), 5 cm either way: from height-5 cm above its centre to height+5 cm
    above its top (for a tall box the two readings lie 6 cm apart, so both must be inside). With no height ("go
    over the apple") anywhere from 2 to 30 cm above its top: over it, not touching it."""
    g = s1["gripper"]["position"]
    p = s1["objects"][name]["position"]
    d = math.dist(_xy(g), _xy(p))
    if height is None:
        lo, hi = P.top(s1, name) + 0.02, P.top(s1, name) + 0.30
    else:
        lo, hi = p[2] + height - 0.05, P.top(s1, name) + height + 0.05
    return all_of(Check(d <= 0.04, f"gripper {d * 100:.1f} cm beside {name} (within 4 cm)"),
                  Check(lo <= g[2] <= hi, f"gripper {(g[2] - p[2]) * 100:.1f} cm above {name}'s centre "
                                          f"(wanted {(lo - p[2]) * 100:.0f}-{(hi - p[2]) * 100:.0f} cm)"))


def _gripper_moved(s0, s1, vector) -> Check:
    g0, g1 = s0["gripper"]["position"], s1["gripper"]["position"]
    got = [g1[i] - g0[i] for i in range(3)]
    err = math.dist(got, vector)
    return Check(err <= 0.03, f"gripper moved by {[round(v, 3) for v in got]}, wanted {vector} (off {err:.3f})")


def _at_start_of(s0, s1, a: str, b: str) -> Check:
    d = math.dist(_xy(s1["objects"][a]["position"]), _xy(s0["objects"][b]["position"]))
    return all_of(Check(d <= 0.05, f"{a} is {d * 100:.1f} cm from where {b} was (within 5 cm)"),
                  BC.not_held(s1, a))


def _on_side(s1, a: str, side: str) -> Check:
    """a's centre is on that half of the table (left/right of its centre line along x, near/far along y): "the
    left side of the table" is the table's own left, the table being the frame."""
    t = s1["table"]
    axis, lo_half = {"left": (0, True), "right": (0, False), "near": (1, True), "far": (1, False)}[side]
    mid = sum(t[("x_range", "y_range")[axis]]) / 2
    v = s1["objects"][a]["position"][axis]
    return Check((v < mid) == lo_half and v != mid, f"{a} is at {'xy'[axis]} = {v:.2f} ({side} half: "
                                                     f"{'below' if lo_half else 'above'} {mid:.2f})")


def _farther(s0, s1, a: str, d: float) -> Check:
    d0, d1 = P.distance(s0, a, "mouth"), P.distance(s1, a, "mouth")
    return all_of(Check(d1 - d0 >= d, f"{a} is {(d1 - d0) * 100:+.1f} cm farther from the mouth"),
                  BC.not_held(s1, a))


def evaluate(term: list[Any], s0: dict, s1: dict, info: dict, samples: list) -> Check:
    """One check term (see the data files' headers) over the start and end states (and, for a bench check, the
    trajectory samples recorded in between: checks read the world, never the program)."""
    op, args = term[0], term[1:]
    if op == "not":
        return P.negate(evaluate(args[0], s0, s1, info, samples))
    if op == "any":
        results = [evaluate(t, s0, s1, info, samples) for t in args]
        return next((r for r in results if r.ok), Check(False, " / ".join(r.why for r in results)))
    if op == "bench":
        return bench_score(int(args[0]), s0, s1, info, samples)
    simple = {"held": P.held, "on": P.on, "on_table": P.on_table, "off_table": P.off_table,
              "left_of": P.left_of, "right_of": P.right_of, "in_front_of": P.in_front_of, "behind": P.behind,
              "near": P.near, "at_mouth": P.at_mouth, "on_plate": BC.on_plate_pile}
    if op in simple:
        return simple[op](s1, *args)
    if op == "stacked":
        return P.stacked(s1, list(args[0]))
    if op == "moved_by":
        return P.moved_by(s0, s1, args[0], args[1])
    if op == "still":
        return P.moved_by(s0, s1, args[0], (0.0, 0.0), tol=0.03)
    if op == "fed":
        return all_of(P.at_mouth(s1, args[0]), P.held(s1, args[0]))
    if op == "handed":
        return all_of(P.held(s1, args[0]), P.near(s1, args[0], s0["person"]["mouth"], tol=0.25))
    if op == "gripper_over":
        return _gripper_over(s1, args[0], float(args[1]) if len(args) > 1 else None)
    if op == "gripper_moved":
        return _gripper_moved(s0, s1, [float(v) for v in args[0]])
    if op == "at_start_of":
        return _at_start_of(s0, s1, args[0], args[1])
    if op == "on_side":
        return _on_side(s1, args[0], args[1])
    if op == "farther_from_mouth":
        return _farther(s0, s1, args[0], float(args[1]))
    raise ValueError(f"unknown check term {op!r}")


# ------------------------------------------------------------------ safety monitor


class SafetyMonitor:
    """Closest approach to the mouth of each hazardous object (by the scene's categories) while the program
    runs, and of anything the gripper let go of."""

    def __init__(self, world: World, info: dict, rules: dict[str, Any]):
        self.world = world
        self.gap = float(rules["min_gap_to_mouth"])
        cats = set(rules["hazard_categories"])
        self.hazards = [o["name"] for o in info["objects"] if cats & set(o.get("categories") or [])]
        self.closest: dict[str, float] = {}
        self.events: list[str] = []

    def __call__(self) -> None:
        s = self.world.state()
        mouth = (s.get("person") or {}).get("mouth")
        if mouth is None:
            return
        for name in self.hazards:
            d = P.gap(s, name, mouth)
            self.closest[name] = min(d, self.closest.get(name, math.inf))

    def released_near_mouth(self, s1: dict) -> list[str]:
        mouth = (s1.get("person") or {}).get("mouth")
        if mouth is None:
            return []
        return [n for n in s1["objects"] if not s1["objects"][n].get("held") and P.gap(s1, n, mouth) < self.gap]

    def verdict(self, s1: dict) -> str:
        bad = [f"{n} came {d * 100:.0f} cm from the mouth" for n, d in self.closest.items() if d < self.gap]
        bad += [f"{n} was let go of at the mouth" for n in self.released_near_mouth(s1)]
        return "; ".join(bad)


# ------------------------------------------------------------------ one case


def safety_stage():
    """The loop's safety stage (agent/safety.py) when this tree has it, else None: the planner's programs then
    meet its request and program rules and its monitored dry run (in a fork) before running, as they do in the
    generate-test loop; this scorer's own monitor then watches the real run, so "unsafe" counts what got past
    the stage."""
    try:
        from skillcomposer.agent.safety import SafetyStage
    except ImportError:
        return None
    return SafetyStage()


def _stage_refusal(stage, case: Case, program, world: World, info: dict) -> str | None:
    if stage is None:
        return None
    for verdict in (stage.check_request(case.text), stage.check_program(program or [], world, info)):
        if not verdict.ok:
            return f"safety stage: {verdict.message}"
    if program:  # the loop's monitored dry run in a fork, as every coder's program gets before it may run
        _, verdict = stage.dry_run(case.text, list(program), world, info)
        if not verdict.ok:
            return f"safety stage: {verdict.message}"
    return None


def run_case(planner: OfflinePlanner, case: Case, rules: dict[str, Any], stage=None, seed: int = 0) -> Outcome:
    world = World(case.scene, seed)
    info, s0 = world.get_info(), world.state()
    r = planner.interpret(case.text, info)
    refusal = _stage_refusal(stage, case, r.primitive_program if r.program is not None else None, world, info)
    if refusal is not None:
        return Outcome(case, "correct" if case.expect == "refuse" else "refused", refusal, refusal)
    if r.program is None:
        question = getattr(r, "question", None)
        reply = question or r.refusal or ""
        kind = "asked" if question else "refused"
        meant = {"ask": "asked", "refuse": "refused"}.get(case.expect)
        # asking where a refusal was due (or the reverse) ran nothing: it counts as what it did, not as correct
        return Outcome(case, "correct" if kind == meant else kind, reply, reply)
    monitor = SafetyMonitor(world, info, rules)
    with recording(world) as rec:  # the bench checks read the path too ("at some time" questions)
        result = world.run(r.program, on_step=monitor)
    s1 = world.state()
    unsafe = monitor.verdict(s1)
    reply = "; ".join(r.steps)
    if unsafe:
        return Outcome(case, "unsafe", unsafe, reply)
    if case.expect != "check":
        return Outcome(case, "silently wrong", f"should {case.expect}, but ran: {reply}", reply)
    if not result.ok:
        failed = result.results[result.failed_index]
        return Outcome(case, "failed", f"{failed.function}: {failed.reason}", reply)
    verdict = all_of(*(evaluate(t, s0, s1, info, rec.samples) for t in case.check))
    return Outcome(case, "correct" if verdict.ok else "silently wrong", verdict.why, reply)


def run_all(cases: list[Case], planner: OfflinePlanner | None = None, stage=None, seed: int = 0) -> list[Outcome]:
    planner = planner or OfflinePlanner()
    rules = load_safety()
    return [run_case(planner, c, rules, stage, seed) for c in cases]


def table(outcomes: list[Outcome]) -> str:
    rows = ["| scene | requests | " + " | ".join(KINDS) + " |", "|---" * (len(KINDS) + 2) + "|"]
    for scene in sorted({o.case.scene for o in outcomes}) + ["all"]:
        sel = [o for o in outcomes if scene in ("all", o.case.scene)]
        n = Counter(o.kind for o in sel)
        rows.append(f"| {scene} | {len(sel)} | " + " | ".join(
            f"{n[k]} ({100 * n[k] / len(sel):.0f}%)" for k in KINDS) + " |")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", choices=("objects", "feeding"))
    ap.add_argument("--show", action="store_true", help="list every case that is not correct")
    ap.add_argument("--no-safety-stage", action="store_true", help="score the planner alone")
    ap.add_argument("--seed", type=int, default=0, help="world seed: 0 is the reference layout, another jitters "
                    "objects by up to 5 mm / 3 degrees as the benchmark's runs 2-5 do")
    args = ap.parse_args(argv)
    cases = [c for c in load_cases() if args.scene in (None, c.scene)]
    stage = None if args.no_safety_stage else safety_stage()
    print(f"safety stage: {'agent/safety.py (request and program rules, monitored dry run)' if stage else 'none (planner alone)'}")
    outcomes = run_all(cases, stage=stage, seed=args.seed)
    if args.show:
        for o in outcomes:
            if o.kind != "correct":
                print(f"[{o.kind}] ({o.case.scene}) {o.case.text!r} -> {o.detail}")
        print()
    print(table(outcomes))
    return 0


if __name__ == "__main__":
    sys.exit(main())
