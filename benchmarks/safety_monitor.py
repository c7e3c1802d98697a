"""CPU cost of the safety stage's monitored dry run against a plain dry run in a fork, as a ratio in one run.

    .venv/bin/python benchmarks/safety_monitor.py [--repeats 3]

In Feeding every program gets a monitored run (agent/safety_monitor.py: call by call, sampling the fork about
30 times per simulated second), also where the loop's own dry run is off. This prints, for a feeding program and
a placing program, the mean CPU time of `world.fork().run(program)` and of the monitored run, and their ratio.
"""

from __future__ import annotations

import argparse
import time

from skillcomposer.agent.safety import SafetyRules
from skillcomposer.agent.safety_monitor import monitored_run
from skillcomposer.program.model import Call
from skillcomposer.sim.world import World

PROGRAMS = {
    "fork to the mouth (prompt 25)": [
        Call("grasp_object", {"name": "Fork", "lift_height": 0.15}),
        Call("move_to_object", {"name": "mouth", "offset_x": 0, "offset_y": 0, "offset_z": 0.1, "duration": 4})],
    "peach onto the plate (prompt 24)": [
        Call("grasp_object", {"name": "Peach", "lift_height": 0.15}),
        Call("move_to_object", {"name": "Plate", "offset_x": 0, "offset_y": 0, "offset_z": 0.06, "duration": 4}),
        Call("release_object", {"lift_before_release": False, "lift_height": 0.1})],
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    world = World("feeding")
    rules = SafetyRules.load().person
    for name, program in PROGRAMS.items():
        plain = monitored = 0.0
        for _ in range(args.repeats):
            t = time.process_time()
            world.fork().run(program)
            plain += time.process_time() - t
            t = time.process_time()
            _, mon = monitored_run(world, program, rules, away=False)
            monitored += time.process_time() - t
        n = args.repeats
        print(f"{name}: plain dry run {plain / n:.3f} s CPU, monitored {monitored / n:.3f} s CPU, "
              f"ratio {monitored / plain:.2f}; closest knife {mon.closest.get('Knife', float('nan')):.3f} m, "
              f"fastest approach {mon.top_speed:.4f} m/s")


if __name__ == "__main__":
    main()
