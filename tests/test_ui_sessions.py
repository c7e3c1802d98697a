import threading

import pytest
from ui_fakes import FakeStreamer, FakeWorld

from skillcomposer.ui.sessions import Busy, SessionRegistry, TooManySessions


class Made:
    def __init__(self):
        self.n = 0

    def __call__(self):
        self.n += 1
        s = type("S", (), {})()
        s.world = FakeWorld()
        return s


def test_one_session_per_key_and_cap():
    made = Made()
    reg = SessionRegistry(made, FakeStreamer, max_sessions=2)
    a1, a2 = reg.get("a"), reg.get("a")
    assert a1 is a2 and made.n == 1
    reg.get("b")
    with pytest.raises(TooManySessions, match="limit"):
        reg.get("c")
    reg.close("a")
    reg.get("c")
    assert len(reg) == 2


def test_close_stops_the_streamer_and_marks_closed():
    reg = SessionRegistry(Made(), FakeStreamer)
    u = reg.get("a")
    s = u.ensure_streamer()
    reg.close("a")
    assert s.closed and u.closed and u.ensure_streamer() is None


def test_streamer_follows_a_new_world():
    reg = SessionRegistry(Made(), FakeStreamer)
    u = reg.get("a")
    s = u.ensure_streamer()
    assert u.ensure_streamer() is s
    u.session.world = FakeWorld("feeding")
    # another scene starts in its own preset view (ui/scenes.yaml: from the front the arm hides the person)
    assert u.ensure_streamer() is s and s.world.scene == "feeding" and s.ops[-1] == ("set", "side")
    u.session.world = FakeWorld("feeding")  # the same scene again: back to where that scene's camera started
    assert u.ensure_streamer() is s and s.ops[-1] == ("reset",)


def test_one_action_at_a_time():
    u = SessionRegistry(Made(), FakeStreamer).get("a")
    with u.action():
        assert u.busy
        with pytest.raises(Busy, match="busy"), u.action():
            pass
    assert not u.busy


def test_concurrent_first_use_makes_one_session():
    made = Made()
    reg = SessionRegistry(made, FakeStreamer)
    got = []
    threads = [threading.Thread(target=lambda: got.append(reg.get("k"))) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert made.n == 1 and all(g is got[0] for g in got)


def test_failed_creation_does_not_poison_the_key():
    calls = []

    def flaky():
        calls.append(1)
        if len(calls) == 1:
            raise RuntimeError("scene failed to build")
        return Made()()

    reg = SessionRegistry(flaky, FakeStreamer)
    with pytest.raises(RuntimeError):
        reg.get("a")
    assert reg.get("a") is not None


def test_idle_tabs_make_room_for_new_ones_busy_ones_do_not():
    now = [0.0]
    reg = SessionRegistry(Made(), FakeStreamer, max_sessions=2, idle_seconds=60, clock=lambda: now[0])
    a, b = reg.get("a"), reg.get("b")
    now[0] = 30.0
    reg.get("b")  # b is in use
    now[0] = 80.0
    with b.action():
        pass
    hold = a.action()
    hold.__enter__()  # a is idle by the clock but running a program
    with pytest.raises(TooManySessions):
        reg.get("c")
    hold.__exit__(None, None, None)
    reg.get("c")
    assert reg.peek("a") is None and reg.peek("b") is b
