"""Do grasps hold, and do they succeed from wherever an object rests? Real MuJoCo physics, every scene.

    python benchmarks/grasp_bench.py [--scenes objects,feeding,bananas] [--objects Cube1,Peach]
                                     [--placed 20] [--seeds 0,1] [--skip-carry] [--json out.json]

Three parts, matrix in benchmarks/grasp_bench.yaml:
- held: every graspable object x lift heights x durations: grasp with that lift, then carry to three points of
  the scene's workspace box (far corner high, near corner low, centre) at that duration, then hold still. Held
  means every move succeeded, the gripper still holds it, and it sits where it sat in the hand after the grasp.
  Unreachable moves are counted apart (a reach problem, not a slip).
- start: a grasp of every object from its start pose, in each of the listed layouts (seed 0 and jittered ones).
- placed: per object a chain of placements (on a free table spot, on the plate, on top of a block) each followed
  by a fresh grasp from where it came to rest; success is that grasp.
Prints a table and the totals; CPU time is quoted (the machine is shared).
"""

from __future__ import annotations

import argparse
import json
import time
import zlib
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from skillcomposer.program import bind
from skillcomposer.program.model import Call
from skillcomposer.sim import observe
from skillcomposer.sim.world import World

MATRIX = yaml.safe_load((Path(__file__).with_name("grasp_bench.yaml")).read_text())


def C(fn: str, **args: Any) -> Call:
    return Call(fn, args)


def hang(world: World, name: str) -> float:
    """How far the held object's bottom hangs below the tool point."""
    return float(world.tcp()[2] - observe.corners(world, name)[:, 2].min())


def carry_points(world: World, name: str) -> list[np.ndarray]:
    lo, hi = np.array(world.info.workspace_lo), np.array(world.info.workspace_hi)
    m = MATRIX["carry_inset"]
    low = world.info.table_height + MATRIX["carry_clearance"] + hang(world, name)
    high = max(low, hi[2] - m)
    mid = (lo + hi) / 2
    return [np.array([hi[0] - m, hi[1] - m, high]), np.array([lo[0] + m, lo[1] + m, low]),
            np.array([mid[0], mid[1], (low + high) / 2])]


def still_held(world: World, name: str) -> bool:
    return world.held == name and float(np.linalg.norm(observe.in_hand(world, name) - world.held_offset)) < 0.02


def held_case(world: World, name: str, lift: float, duration: float) -> str:
    """'held', 'dropped', 'unreachable' or 'grasp_failed' for one lift x duration x carries run."""
    g = world.execute(C("grasp_object", name=name, lift_height=lift))
    if not g.ok:
        return "grasp_failed"
    for p in carry_points(world, name):
        res = world.execute(C("move_to_position", x=float(p[0]), y=float(p[1]), z=float(p[2]), duration=duration))
        if not res.ok:
            return "unreachable" if res.kind == "unreachable" else "dropped"
    world.follow(None, None, hold=MATRIX["settle_seconds"])
    return "held" if still_held(world, name) else "dropped"


def placement_targets(world: World, name: str, rng: np.random.Generator, n: int) -> list[tuple[str, Any]]:
    """n placements cycling through: a free table spot, each surface object that is not the held one."""
    surfaces = [o.name for o in world.info.objects if o.surface and o.name != name]
    kinds: list[tuple[str, Any]] = []
    for i in range(n):
        if surfaces and i % 3 == 2:
            kinds.append(("on", surfaces[(i // 3) % len(surfaces)]))
        else:
            kinds.append(("table", rng.uniform(0, 1, 2)))
    return kinds


def free_table_spots(world: World, name: str, u: np.ndarray):
    """Spots on the table (inside its edges) clear of the other objects' footprints, in a quasi-random order."""
    lo = np.array([world.info.table_x[0], world.info.table_y[0]]) + MATRIX["table_inset"]
    hi = np.array([world.info.table_x[1], world.info.table_y[1]]) - MATRIX["table_inset"]
    me = observe.size(world, name)[:2].max() / 2
    gap = MATRIX["placement_clearance"]
    for k in range(200):
        p = lo + (hi - lo) * ((u + 0.618 * k * np.array([1.0, 0.7])) % 1.0)
        if all(np.linalg.norm(observe.center(world, o.name)[:2] - p)
               >= me + observe.size(world, o.name)[:2].max() / 2 + gap
               for o in world.info.objects if o.name != name):
            yield p


def place(world: World, name: str, target: tuple[str, Any]) -> str:
    """Carry the held object to the target and release it: 'placed', 'skipped' or the failing kind."""
    kind, what = target
    top_over = 0.05 + hang(world, name)
    res = None
    if kind == "on":
        top = float(observe.corners(world, what)[:, 2].max())
        res = world.execute(C("move_to_object", name=what, offset_z=top - float(observe.center(world, what)[2])
                              + top_over))
    else:
        # The first reachable free spot (an unreachable move moves nothing).
        for tries, p in enumerate(free_table_spots(world, name, what)):
            res = world.execute(C("move_to_position", x=float(p[0]), y=float(p[1]),
                                  z=world.info.table_height + top_over))
            if res.ok or res.kind != "unreachable" or tries >= MATRIX["spot_tries"]:
                break
        if res is None:
            return "skipped"
    if not res.ok:
        return res.kind or "failed"
    rel = world.execute(C("release_object"))
    world.follow(None, None, hold=0.5)
    return "placed" if rel.ok else (rel.kind or "failed")


def placed_chain(world: World, name: str, n: int, seed: int) -> dict[str, int]:
    rng = np.random.default_rng(seed)
    out = {"ok": 0, "failed": 0, "not_placed": 0}
    failures: list[str] = []
    if not world.execute(C("grasp_object", name=name)).ok:
        out["not_placed"] = n
        return out
    for target in placement_targets(world, name, rng, n):
        if world.held != name and not world.execute(C("grasp_object", name=name)).ok:
            out["not_placed"] += 1
            continue
        if place(world, name, target) != "placed":
            out["not_placed"] += 1
            if world.held is not None:
                world.execute(C("release_object"))
            continue
        g = world.execute(C("grasp_object", name=name))
        out["ok" if g.ok else "failed"] += 1
        if not g.ok:
            failures.append(f"{target[0]} {target[1] if target[0] == 'on' else ''}: {g.reason}")
    out["failures"] = failures  # type: ignore[assignment]
    return out


def run_scene(scene: str, only: set[str] | None, args: argparse.Namespace) -> list[dict[str, Any]]:
    rows = []
    world = World(scene)
    start = world.snapshot()
    default = bind.default("move_to_position", "duration")
    durations = {k: (default if v is None else v) for k, v in MATRIX["durations"].items()}
    names = [o.name for o in world.info.objects if o.graspable and (not only or o.name in only)]
    for name in names:
        t = time.process_time()
        row: dict[str, Any] = {"scene": scene, "object": name, "held": {}, "start": [0, 0]}
        if not args.skip_carry:
            for lift in MATRIX["lift_heights"]:
                for dname, d in durations.items():
                    world.restore(start)
                    row["held"][f"{lift:g}/{dname}"] = held_case(world, name, lift, d)
        for seed in args.seeds:
            w = world if seed == 0 else World(scene, seed)
            if seed == 0:
                w.restore(start)
            g = w.execute(C("grasp_object", name=name))
            row["start"][0 if g.ok else 1] += 1
            if not g.ok:
                row.setdefault("start_failures", []).append(f"seed {seed}: {g.reason}")
        world.restore(start)
        row["placed"] = placed_chain(world, name, args.placed, seed=zlib.crc32(name.encode()) % 1000) if args.placed else {}
        row["cpu_s"] = round(time.process_time() - t, 1)
        rows.append(row)
        print(summary_line(row), flush=True)
    return rows


def summary_line(row: dict[str, Any]) -> str:
    held = list(row["held"].values())
    n_held = sum(v == "held" for v in held)
    bad = {k: v for k, v in row["held"].items() if v != "held"}
    pl = row["placed"]
    text = (f"{row['scene']:8} {row['object']:12} held {n_held}/{len(held)}  start {row['start'][0]}/"
            f"{sum(row['start'])}  placed {pl.get('ok', 0)}/{pl.get('ok', 0) + pl.get('failed', 0)}"
            f" (not placed {pl.get('not_placed', 0)})  cpu {row['cpu_s']} s")
    if bad:
        text += f"\n    not held: {bad}"
    for f in row.get("start_failures", []) + pl.get("failures", []):
        text += f"\n    {f}"
    return text


def totals(rows: list[dict[str, Any]]) -> dict[str, Any]:
    held = [v for r in rows for v in r["held"].values()]
    counted = [v for v in held if v in ("held", "dropped", "grasp_failed")]
    start_ok = sum(r["start"][0] for r in rows)
    start_n = sum(sum(r["start"]) for r in rows)
    p_ok = sum(r["placed"].get("ok", 0) for r in rows)
    p_n = p_ok + sum(r["placed"].get("failed", 0) for r in rows)
    return {"held_pct": round(100 * sum(v == "held" for v in counted) / max(1, len(counted)), 1),
            "held_cases": len(counted), "unreachable_cases": sum(v == "unreachable" for v in held),
            "start_pct": round(100 * start_ok / max(1, start_n), 1), "start_grasps": start_n,
            "placed_pct": round(100 * p_ok / max(1, p_n), 1), "placed_grasps": p_n,
            "not_placed": sum(r["placed"].get("not_placed", 0) for r in rows)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", default="objects,feeding,bananas")
    ap.add_argument("--objects", default="", help="comma-separated object names (default: every graspable one)")
    ap.add_argument("--placed", type=int, default=MATRIX["placed_per_object"])
    ap.add_argument("--seeds", default=",".join(str(s) for s in MATRIX["start_seeds"]))
    ap.add_argument("--skip-carry", action="store_true")
    ap.add_argument("--json", default="")
    args = ap.parse_args()
    args.seeds = [int(s) for s in args.seeds.split(",") if s]
    only = {s for s in args.objects.split(",") if s} or None
    t = time.process_time()
    rows = [r for scene in args.scenes.split(",") for r in run_scene(scene, only, args)]
    tot = totals(rows)
    print(f"TOTAL held {tot['held_pct']}% of {tot['held_cases']} (unreachable {tot['unreachable_cases']}), "
          f"start {tot['start_pct']}% of {tot['start_grasps']}, placed {tot['placed_pct']}% of "
          f"{tot['placed_grasps']} (not placed {tot['not_placed']}); cpu {time.process_time() - t:.0f} s")
    if args.json:
        Path(args.json).write_text(json.dumps({"rows": rows, "totals": tot}, indent=1))


if __name__ == "__main__":
    main()
