"""Fraction of each promised reach region (sim/reach.py) the arm reaches pointing down, per scene.

    .venv/bin/python benchmarks/reach.py [--scenes objects,feeding,bananas] [--step 0.05] [--fixed]

Each region (the seed layout's footprint from resting height to 34 cm above, the floor drop strips past the
table edges, and the whole stated workspace box) is sampled on a grid every `--step` metres at three heights,
and each point is solved by the world's own IK from the home posture at eight wrist yaws. `--fixed` also
measures the same scene with the rail taken out (the base fixed at the rail's home), the evidence for the rail.
Pure kinematics: nothing is stepped. Prints the CPU time per scene.
"""

from __future__ import annotations

import argparse
import copy
import time

from skillcomposer.sim.reach import reached_fraction, regions
from skillcomposer.sim.scenes import bananas, feeding, objects
from skillcomposer.sim.scenes.builder import Region, build_from_data, load_scene_data
from skillcomposer.sim.world import World

DATA = {"objects": objects.DATA, "feeding": feeding.DATA, "bananas": bananas.DATA}


def world_from(scene: str, data: dict) -> World:
    built = build_from_data(data)
    w = World.__new__(World)
    w._setup(scene, 0, built.model, built.info)
    w.reset()
    return w


def measure(w: World, step: float) -> list[tuple[str, float, int]]:
    info = w.info
    box = Region("workspace", info.workspace_lo, info.workspace_hi)
    out = []
    for region in [*regions(info), box]:
        frac, missed = reached_fraction(w.ik, w.home_q, region, step)
        out.append((region.name, frac, len(missed)))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", default="objects,feeding,bananas")
    ap.add_argument("--step", type=float, default=0.05)
    ap.add_argument("--fixed", action="store_true", help="also measure with the rail removed")
    args = ap.parse_args()
    for scene in args.scenes.split(","):
        data = load_scene_data(DATA[scene])
        setups = [("rail", data)]
        if args.fixed and data["robot"].get("rail"):
            fixed = copy.deepcopy(data)
            del fixed["robot"]["rail"]
            setups.append(("fixed base", fixed))
        for label, d in setups:
            t = time.process_time()
            rows = measure(world_from(scene, d), args.step)
            cells = ", ".join(f"{name} {frac:.2f} ({missed} missed)" for name, frac, missed in rows)
            print(f"{scene:8s} {label:10s} {cells}   [{time.process_time() - t:.1f} s CPU]")


if __name__ == "__main__":
    main()
