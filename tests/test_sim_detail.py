"""DetailLadder: when the camera stream steps its detail down and back up, on made-up frame times (pure)."""

from __future__ import annotations

import pytest

from skillcomposer.sim.detail import UP_MARGIN, DetailLadder, settings

LEVELS = ("full", "reduced", "fast")


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def feed(ladder: DetailLadder, seconds: float, n: int, clock: Clock | None = None) -> list[str]:
    out = []
    for _ in range(n):
        if clock is not None:
            clock.t += 0.033
        change = ladder.record(seconds)
        if change is not None:
            out.append(change)
    return out


def test_keeps_full_detail_while_frames_fit():
    ladder = DetailLadder(LEVELS, period=0.033, window=5)
    assert feed(ladder, 0.030, 50) == [] and ladder.level == "full"


def test_steps_down_one_level_per_window_until_it_fits():
    ladder = DetailLadder(LEVELS, period=0.033, window=5)
    assert feed(ladder, 0.050, 5) == ["reduced"]
    assert feed(ladder, 0.040, 5) == ["fast"]
    assert feed(ladder, 0.040, 20) == [] and ladder.level == "fast"  # nothing lower: stays


def test_steps_back_up_when_the_upper_level_is_predicted_to_fit_after_the_hold():
    clock = Clock()
    ladder = DetailLadder(LEVELS, period=0.033, window=5, hold_s=2.0, clock=clock)
    assert feed(ladder, 0.060, 5, clock) == ["reduced"]  # full took 60 ms
    assert feed(ladder, 0.030, 5, clock) == []  # reduced takes 30 ms: full is 2x reduced here
    # Load eases: reduced at 10 ms predicts full at 20 ms, under UP_MARGIN of the period; after the hold, up.
    assert 0.010 * 2 <= UP_MARGIN * 0.033
    assert feed(ladder, 0.010, 5, clock) == []  # still within the 2 s hold
    clock.t += 2.0
    assert feed(ladder, 0.010, 5, clock) == ["full"]


def test_does_not_step_up_when_the_prediction_would_not_fit():
    clock = Clock()
    ladder = DetailLadder(LEVELS, period=0.033, window=5, hold_s=0.0, clock=clock)
    feed(ladder, 0.060, 5, clock)
    feed(ladder, 0.020, 5, clock)  # full is 3x reduced on this machine
    assert feed(ladder, 0.015, 50, clock) == [] and ladder.level == "reduced"  # 45 ms predicted: no


def test_a_step_up_taken_back_at_once_doubles_the_next_hold_and_one_that_lasts_resets_it():
    clock = Clock()
    ladder = DetailLadder(LEVELS, period=0.033, window=5, hold_s=2.0, clock=clock)
    feed(ladder, 0.060, 5, clock)  # full does not fit: reduced; full is 2x reduced here
    feed(ladder, 0.030, 5, clock)
    holds = []
    for _ in range(4):  # the load comes and goes: up after the hold, down again at once
        waited = 0.0
        while feed(ladder, 0.010, 1, clock) != ["full"]:
            waited += 0.033
        holds.append(waited)
        assert feed(ladder, 0.060, 5, clock) == ["reduced"]
        feed(ladder, 0.030, 5, clock)
    assert holds[1] > 1.8 * holds[0] and holds[2] > 1.8 * holds[1]  # each flap doubles the wait...
    assert holds[3] <= ladder.max_hold_s + 0.1  # ...up to max_hold_s
    while feed(ladder, 0.010, 1, clock) != ["full"]:
        pass
    clock.t += ladder.max_hold_s  # full lasts this time
    assert feed(ladder, 0.060, 5, clock) == ["reduced"]
    feed(ladder, 0.030, 5, clock)
    start = clock.t
    while feed(ladder, 0.010, 1, clock) != ["full"]:
        pass
    assert clock.t - start < 2.0 + 0.5  # back to the base hold


def test_rejects_nonsense():
    with pytest.raises(ValueError, match="at least one"):
        DetailLadder((), period=0.1)
    with pytest.raises(ValueError, match="period"):
        DetailLadder(LEVELS, period=0.0)


def test_settings_come_from_the_data_file_with_every_key():
    cfg = settings()
    assert 0 < cfg.reduced_cell_m < 0.02 and cfg.auto_window >= 1 and 0 < cfg.up_margin < 1 and cfg.hold_s >= 0
    assert cfg.max_hold_s >= cfg.hold_s
    assert DetailLadder(LEVELS, period=0.033).record(0.1) is None  # defaults from the file: a window to fill
