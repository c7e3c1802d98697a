"""A sampled record of the world while it runs, so success checks can ask "at some time" questions.

A `Recorder` attached to a World (`world.recorder`) is ticked by the stepping loop after every control chunk;
it keeps one sample every `period` seconds of simulated time and one at the end of every motion (when the arm
has arrived, which is when "the peach was at the mouth" is most likely true). Forks (dry runs) start without a
recorder, so only what really happened is recorded; a dry run the real world adopts (sim/tape.py) records on a
branch of the real recorder, whose samples become the real ones when the world adopts the run.

A sample is the `World.state()` dict without what cannot change during a run (the table, object sizes), plus:
    "t": simulated seconds,
    "person": {..., "touching": [names of what touches the person: objects, or "robot"]}   (Feeding only)
Whatever `state()` reports is kept, including hand-over keys (`objects[name]["held_by_person"]`,
`person["holding"]`) where the world has them. `full_states(samples, s0)` puts the constant parts back, so every
sample can be read by the same predicates as a start or end state.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

import numpy as np

from skillcomposer.sim import observe

if TYPE_CHECKING:
    from skillcomposer.sim.world import World

PERIOD = 0.2           # seconds of simulated time between samples (5 Hz)
MIN_GAP = 0.05         # a motion's end is sampled unless a sample is this recent (grasps close in 20 ms steps)
MAX_SAMPLES = 20_000   # about an hour of motion at 5 Hz; then recording stops

State = dict[str, Any]


class Recorder:
    def __init__(self, period: float = PERIOD, max_samples: int = MAX_SAMPLES):
        if period <= 0:
            raise ValueError(f"a recorder's period must be positive, got {period}")
        self.period = float(period)
        self.max_samples = int(max_samples)
        self.samples: list[State] = []
        self._last = float("-inf")

    def tick(self, world: World, motion_end: bool = False) -> None:
        """After a control chunk: sample if a period has passed since the last sample; at the end of a motion,
        sample unless one was just taken."""
        gap = float(world.data.time) - self._last  # negative after a restore took the world back in time
        due = gap < 0 or gap + 1e-9 >= (MIN_GAP if motion_end else self.period)
        if due and len(self.samples) < self.max_samples:
            self.mark(world)

    def mark(self, world: World) -> None:
        """Sample now."""
        self.samples.append(sample(world))
        self._last = float(world.data.time)

    def branch(self) -> Recorder:
        """An empty recorder that samples on as this one would (sim/tape.py puts it on a dry run's fork)."""
        other = Recorder(self.period, self.max_samples - len(self.samples))
        other._last = self._last
        return other

    def merge(self, branch: Recorder) -> None:
        """Take a branch's samples as this recorder's own, as if it had taken them."""
        self.samples.extend(branch.samples)
        self._last = branch._last


def sample(world: World) -> State:
    with world.lock:
        s = observe.state(world)
        s.pop("table", None)
        for rec in s["objects"].values():
            rec.pop("size", None)
        s["t"] = round(float(world.data.time), 3)
        if "person" in s:
            s["person"]["touching"] = touching_person(world)
        return s


def touching_person(world: World) -> list[str]:
    """Names of the objects (and "robot") in contact with the person's body at this instant."""
    model, rig = world.model, world.rig
    if rig.person_body is None:
        return []
    data = world.contacts.of(model, world.data)  # an object asleep against the person touches them too
    if data.ncon == 0:
        return []
    bodies = model.geom_bodyid[data.contact.geom[: data.ncon]]
    first = bodies[:, 0] == rig.person_body
    hit = (first | (bodies[:, 1] == rig.person_body)) & ~(data.contact.dist[: data.ncon] > 0.001)
    out: set[str] = set()
    for other in np.where(first, bodies[:, 1], bodies[:, 0])[hit].tolist():
        if other in rig.robot_bodies:
            out.add("robot")
        elif other in rig.body_object:
            out.add(rig.body_object[other])
    return sorted(out)


@contextmanager
def recording(world: World, period: float = PERIOD) -> Iterator[Recorder]:
    """Attach a recorder for the duration of the block. Its samples are what happened in between: the start and
    end states are the caller's (`world.state()` before and after)."""
    rec = Recorder(period)
    previous = getattr(world, "recorder", None)
    world.recorder = rec
    try:
        yield rec
    finally:
        world.recorder = previous


def full_states(samples: Sequence[State], s0: State) -> list[State]:
    """The samples with the constant parts (table, object sizes) filled in from the start state s0."""
    out = []
    for smp in samples:
        s = _copy(smp)
        s.setdefault("table", s0.get("table"))
        for name, rec in s.get("objects", {}).items():
            if "size" not in rec and name in s0.get("objects", {}):
                rec["size"] = s0["objects"][name]["size"]
        if "person" in s0 and "person" in s:
            s["person"].setdefault("mouth", s0["person"].get("mouth"))
        out.append(s)
    return out


_LEAVES = (float, int, str, bool, type(None))


def _copy(x: Any) -> Any:
    """A deep copy of a sample (dicts, lists, numbers, strings): copy.deepcopy's result, for a fraction of its
    cost (success checks read every sample of a turn). Most of a sample is numbers: those are tested first."""
    if type(x) in _LEAVES:
        return x
    if isinstance(x, dict):
        return {k: _copy(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_copy(v) for v in x]
    if isinstance(x, tuple):
        return tuple(_copy(v) for v in x)
    return x
