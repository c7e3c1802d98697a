"""What a carry costs with a held object's hand contacts on (the default) and off (the scene option), in one run.

    PYTHONPATH=src .venv/bin/python benchmarks/held_contacts.py [--object Cube1] [--duration 4] [--repeats 3]

Grasps the object in the Objects scene, then carries it across the workspace for `--duration` seconds and back,
once with the scene as it is and once with `grip: {hand_contacts_off_while_held: true}`; prints the CPU seconds of
the carry (time.process_time, best of the repeats: the machine is shared), the contacts and solver iterations per
step, and where the object ended up in each way.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from skillcomposer.program.model import Call
from skillcomposer.sim import observe
from skillcomposer.sim.scenes import objects
from skillcomposer.sim.scenes.builder import build_from_data, load_scene_data
from skillcomposer.sim.world import World


def _world(cut: bool) -> World:
    data = load_scene_data(objects.DATA)
    if cut:
        data["grip"] = {"hand_contacts_off_while_held": True}
    return World.of_scene(build_from_data(data))


def _carry(w: World, name: str, duration: float) -> tuple[float, float, float, np.ndarray]:
    stats: list[tuple[int, int]] = []

    def watch() -> None:
        stats.append((int(w.data.ncon), int(w.data.solver_niter[0])))

    start = w.tcp()
    c0 = time.process_time()
    for dx in (0.25, -0.25):
        to = {"x": float(start[0] + dx), "y": float(start[1]), "z": float(start[2]), "duration": duration / 2,
              "relative": False}
        res = w.execute(Call("move_to_position", to), on_step=watch)
        if not res.ok:
            raise SystemExit(f"the carry failed: {res}")
    cpu = time.process_time() - c0
    ncon, niter = np.mean(stats, axis=0)
    return cpu, float(ncon), float(niter), observe.center(w, name)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--object", default="Cube1")
    ap.add_argument("--duration", type=float, default=4.0)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    print(f"{'hand contacts':<14} {'carry cpu s':>11} {'contacts':>9} {'iterations':>10}  object at the end")
    for cut in (False, True):
        w = _world(cut)
        grasp = w.execute(Call("grasp_object", {"name": args.object, "lift_height": 0.1}))
        if not grasp.ok:
            raise SystemExit(f"the grasp failed: {grasp}")
        snap = w.snapshot()
        runs = []
        for _ in range(args.repeats):
            w.restore(snap)
            runs.append(_carry(w, args.object, args.duration))
        cpu, ncon, niter, end = min(runs, key=lambda r: r[0])
        print(f"{'off' if cut else 'on':<14} {cpu:>11.3f} {ncon:>9.1f} {niter:>10.2f}  {observe.r(end)}"
              f"  held: {w.held}")


if __name__ == "__main__":
    main()
