"""Real-time factor of a headless pick-and-place: simulated seconds per wall-clock second.

    .venv/bin/python benchmarks/sim_speed.py [--repeats 5] [--scene objects]

Runs "pick the red cube and place it on the blue cube" (grasp, move above, release) from the same snapshot
`--repeats` times and prints the simulated time, wall time and CPU time of each run, and the median real-time
factors. No rendering happens inside the physics loop.
"""

from __future__ import annotations

import argparse
import statistics
import time

from skillcomposer.program.model import Call
from skillcomposer.sim.world import World

PROGRAMS = {
    "objects": [Call("grasp_object", {"name": "Cube1"}), Call("move_to_object", {"name": "Cube2", "offset_z": 0.12}),
                Call("release_object", {})],
    "feeding": [Call("grasp_object", {"name": "Strawberry1"}), Call("move_to_object", {"name": "Plate"}),
                Call("release_object", {})],
    "bananas": [Call("grasp_object", {"name": "Banana1"}), Call("move_to_position", {"x": 0.1, "y": 0, "z": 0, "relative": True}),
                Call("release_object", {})],
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="objects", choices=sorted(PROGRAMS))
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    world = World(args.scene)
    start = world.snapshot()
    wall_rtf, cpu_rtf = [], []
    for i in range(args.repeats):
        world.restore(start)
        t_sim, t_wall, t_cpu = world.data.time, time.perf_counter(), time.process_time()
        run = world.run(PROGRAMS[args.scene])
        sim = world.data.time - t_sim
        wall = time.perf_counter() - t_wall
        cpu = time.process_time() - t_cpu
        if not run.ok:
            raise SystemExit(f"run {i}: {run.results[-1]}")
        wall_rtf.append(sim / wall)
        cpu_rtf.append(sim / cpu)
        print(f"run {i}: {sim:.2f} s simulated in {wall:.3f} s wall ({sim / wall:.1f}x), {cpu:.3f} s CPU "
              f"({sim / cpu:.1f}x)")
    print(f"{args.scene} pick-and-place, timestep {world.model.opt.timestep * 1000:.0f} ms: median real-time "
          f"factor {statistics.median(wall_rtf):.1f}x wall, {statistics.median(cpu_rtf):.1f}x CPU")


if __name__ == "__main__":
    main()
