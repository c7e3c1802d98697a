"""Real-time pacing for the live view. Headless physics runs many times faster than real time; a person
watching the camera needs the arm to move at its real speed, so the UI's on_step callback waits for the wall
clock to catch up with simulated time. Benchmarks and the CLI pass no callback and run at full speed."""

from __future__ import annotations

import time
from collections.abc import Callable

MAX_LAG_S = 0.25  # when rendering or the machine falls behind, let the clock slip rather than rush to catch up


class Pacer:
    """Call it every few physics steps; it sleeps so sim time advances at most `speed` × wall time.

    `sim_time()` reads the simulation clock (e.g. `lambda: world.data.time`).
    """

    def __init__(self, sim_time: Callable[[], float], speed: float = 1.0,
                 clock: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep):
        if not speed > 0:
            raise ValueError(f"speed must be positive, got {speed}")
        self._sim_time, self._speed, self._clock, self._sleep = sim_time, speed, clock, sleep
        self._origin: tuple[float, float] | None = None  # (wall, sim) at the first call

    def __call__(self) -> None:
        now, sim = self._clock(), float(self._sim_time())
        if self._origin is None or sim < self._origin[1]:  # first call, or the world was restored/reset
            self._origin = (now, sim)
            return
        wall0, sim0 = self._origin
        due = wall0 + (sim - sim0) / self._speed
        ahead = due - now
        if ahead > 0:
            self._sleep(ahead)
        elif -ahead > MAX_LAG_S:
            self._origin = (now, sim)
