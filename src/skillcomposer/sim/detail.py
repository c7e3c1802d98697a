"""When a camera stream should draw less (or again more) detail: a pure decision on measured frame times.

The stream wants every frame done within its period (1/fps). Full detail is kept while it fits. When the median
of the last `window` frames does not fit, the ladder steps one level down. It steps back up only when the upper
level is predicted to fit with room to spare: the prediction scales today's median by the ratio the two levels
showed when the step down happened (the same machine's own measurement, not a constant), and a level is held
for at least `hold_s` seconds, so a loaded machine does not flap between levels (each switch rebuilds a GL
context, which itself costs frames). The numbers (and the other camera-stream numbers) live in render.yaml.
"""

from __future__ import annotations

import statistics
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

DATA = Path(__file__).with_name("render.yaml")


@dataclass(frozen=True)
class RenderSettings:
    """The camera stream's numbers, from render.yaml (why each is what it is: there)."""

    reduced_cell_m: float
    coarse_cell_m: float
    plane_grid_m: float
    auto_window: int
    up_margin: float
    hold_s: float
    max_hold_s: float
    poll_s: float


@cache
def settings() -> RenderSettings:
    import yaml

    raw = yaml.safe_load(DATA.read_text(encoding="utf-8"))
    fields = set(RenderSettings.__dataclass_fields__)
    if set(raw) != fields:
        raise ValueError(f"{DATA.name}: expected the keys {sorted(fields)}, got {sorted(raw)}")
    return RenderSettings(**raw)


UP_MARGIN = settings().up_margin  # step up only when the upper level is predicted to take at most this part


class DetailLadder:
    """levels: best first, e.g. ("full", "reduced", "coarse", "fast"). `record(seconds)` after each frame returns
    the level to switch to, or None to stay."""

    def __init__(self, levels: tuple[str, ...], period: float, window: int | None = None,
                 hold_s: float | None = None, clock: Callable[[], float] | None = None) -> None:
        window = settings().auto_window if window is None else window
        hold_s = settings().hold_s if hold_s is None else hold_s
        if not levels:
            raise ValueError("a detail ladder needs at least one level")
        if not period > 0 or window < 1:
            raise ValueError(f"period must be positive and window at least 1, got {period}, {window}")
        import time

        self.levels, self.period, self.hold_s = levels, period, hold_s
        self.max_hold_s = max(hold_s, settings().max_hold_s)
        self._hold = hold_s  # the hold now: doubled after each step up that did not last (see _move)
        self._clock = clock or time.monotonic
        self._times: deque[float] = deque(maxlen=window)
        self._index = 0
        self._since = self._clock()
        self._ratios: dict[int, float] = {}  # level i -> (median at i) / (median at i + 1), measured at the switch
        self._down_from: float | None = None  # the median that made us step down, until the lower one is known
        self._went_up = False  # whether the last move was a step up

    @property
    def level(self) -> str:
        return self.levels[self._index]

    def record(self, seconds: float) -> str | None:
        self._times.append(seconds)
        if len(self._times) < self._times.maxlen:
            return None
        median = statistics.median(self._times)
        if self._down_from is not None:  # the first full window at the lower level: the ratio of the two
            self._ratios[self._index - 1] = self._down_from / max(median, 1e-6)
            self._down_from = None
        if median > self.period and self._index < len(self.levels) - 1:
            self._down_from = median
            return self._move(+1)
        upper = self._index - 1
        held = self._clock() - self._since < self._hold
        if upper >= 0 and not held and upper in self._ratios \
                and median * self._ratios[upper] <= UP_MARGIN * self.period:
            return self._move(-1)
        return None

    def _move(self, step: int) -> str:
        """step +1: one level down, -1: one up. A step down within the hold after a step up means that step up
        was wrong (on a shared machine the load changes by the second): the next step up waits twice as long,
        up to max_hold_s, because every switch uploads the meshes again and costs frames. A level stepped up to
        that lasts a whole hold brings the wait back to hold_s."""
        now = self._clock()
        if self._went_up and now - self._since >= self._hold:
            self._hold = self.hold_s
        elif self._went_up and step > 0:
            self._hold = min(2 * self._hold, self.max_hold_s)
        self._went_up = step < 0
        self._index += step
        self._times.clear()
        self._since = now
        return self.level
