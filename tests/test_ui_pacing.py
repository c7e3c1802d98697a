import pytest

from skillcomposer.ui.pacing import Pacer


class Clock:
    def __init__(self):
        self.now = 100.0
        self.slept = []

    def __call__(self):
        return self.now

    def sleep(self, s):
        self.slept.append(s)
        self.now += s


def test_waits_for_the_wall_clock_to_catch_up():
    sim = [0.0]
    c = Clock()
    p = Pacer(lambda: sim[0], speed=1.0, clock=c, sleep=c.sleep)
    p()
    sim[0] = 1 / 30
    p()
    assert c.slept == [pytest.approx(1 / 30)]


def test_double_speed_halves_the_wait():
    sim = [0.0]
    c = Clock()
    p = Pacer(lambda: sim[0], speed=2.0, clock=c, sleep=c.sleep)
    p()
    sim[0] = 0.1
    p()
    assert c.slept == [pytest.approx(0.05)]


def test_falls_behind_without_rushing_and_restarts_after_restore():
    sim = [0.0]
    c = Clock()
    p = Pacer(lambda: sim[0], clock=c, sleep=c.sleep)
    p()
    c.now += 5.0  # the machine stalled
    sim[0] = 0.1
    p()
    assert c.slept == []
    sim[0] = 0.0  # restored to an earlier state: pacing starts over instead of waiting
    p()
    assert c.slept == []


def test_speed_must_be_positive():
    with pytest.raises(ValueError, match="positive"):
        Pacer(lambda: 0.0, speed=0)
