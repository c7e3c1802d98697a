"""FrameStreamer on the real objects scene, with real EGL/OSMesa rendering in its own thread."""

from __future__ import annotations

import io
import os
import threading
from itertools import pairwise

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported; CI sets it too

import pytest
from PIL import Image
from test_sim_render import teleport

from skillcomposer.sim.render import AUTO_WINDOW, OrbitCamera, RenderError
from skillcomposer.ui.jpeg import jpeg_comment
from skillcomposer.ui.streamer import FrameStreamer


def jpeg_size(data: bytes) -> tuple[int, int]:
    return Image.open(io.BytesIO(data)).size


def test_streamer_delivers_new_frames_while_the_world_moves(world):
    with FrameStreamer(world, "main", fps=50, width=160, height=120) as s:
        n, jpeg = s.wait_for_frame(0, timeout=30)
        assert n >= 1 and jpeg_size(jpeg) == (160, 120)
        counts = [n]
        for _ in range(3):
            teleport(world, "Cube1", 0.02)  # from this (non-render) thread, under world.lock
            n, jpeg = s.wait_for_frame(counts[-1], timeout=30)
            counts.append(n)
        assert counts == sorted(set(counts))  # strictly increasing
        assert s.backend in ("egl", "osmesa")
        assert s.stats()["frames"] == counts[-1]
        assert jpeg_comment(jpeg).startswith(f"sc n={counts[-1]} m=")  # the page reads the number from it


def test_streamer_does_not_redraw_an_unchanged_world(world):
    with FrameStreamer(world, "main", fps=50, width=64, height=48) as s:
        n, _ = s.wait_for_frame(0, timeout=30)
        assert s.wait_for_frame(n, timeout=0.3)[0] == n
        s.notify()
        assert s.wait_for_frame(n, timeout=30)[0] == n + 1


def test_streamer_camera_controls_make_new_frames(world):
    with FrameStreamer(world, "main", fps=50, width=160, height=120) as s:
        n, first = s.wait_for_frame(0, timeout=30)
        s.orbit(40.0, 0.0)
        assert isinstance(s.camera, OrbitCamera)
        n, orbited = s.wait_for_frame(n, timeout=30)
        assert orbited != first
        s.zoom(2.0)
        n, _ = s.wait_for_frame(n, timeout=30)
        s.reset_camera()
        assert s.camera == "main"
        n, _ = s.wait_for_frame(n, timeout=30)
        assert n >= 4


def test_streamer_while_a_primitive_runs_in_another_thread(world):
    results = []
    with FrameStreamer(world, "main", fps=50, width=64, height=48) as s:
        n0, _ = s.wait_for_frame(0, timeout=30)
        mover = threading.Thread(target=lambda: results.append(world.jog(0.0, 0.0, 0.05)))
        mover.start()
        mover.join()
        n1, _ = s.wait_for_frame(n0, timeout=30)
        assert n1 > n0 and s.error is None
    assert results and results[0].ok, results


def test_streamer_close_stops_the_thread_and_wakes_waiters(world):
    s = FrameStreamer(world, "main", fps=50, width=64, height=48)
    s.wait_for_frame(0, timeout=30)
    s.close()
    assert not any(t.name == "FrameStreamer" and t.is_alive() for t in threading.enumerate())
    n = s.frame_count
    assert s.wait_for_frame(n, timeout=30)[0] == n  # returns at once: the streamer is stopped


def test_streamer_follows_a_new_world(world):
    with FrameStreamer(world, "main", fps=50, width=64, height=48) as s:
        n, _ = s.wait_for_frame(0, timeout=30)
        other = world.fork()  # its own model copy, so the streamer must make a new renderer
        s.set_world(other)
        n, _ = s.wait_for_frame(n, timeout=30)
        teleport(other, "Cube1", 0.05)  # changes in the new world are what is drawn now
        n2, _ = s.wait_for_frame(n, timeout=30)
        assert n2 > n and s.error is None


def test_auto_detail_steps_down_to_fast_when_drawing_cannot_keep_up(world):
    # A 1 ms frame budget: no llvmpipe draw of this scene fits, so auto must give up full, reduced, coarse.
    with FrameStreamer(world, "main", fps=1000, width=64, height=48) as s:
        assert s.detail == "full"
        n, _ = s.wait_for_frame(0, timeout=30)
        seen = []
        for _ in range(3 * AUTO_WINDOW + 3):
            teleport(world, "Cube1", 0.002)
            n, jpeg = s.wait_for_frame(n, timeout=30)
            seen.append(jpeg_comment(jpeg).rsplit("d=", 1)[1])
        assert s.stats()["detail"] == "fast" and s.error is None
        assert sorted(set(seen), key=seen.index) == ["full", "reduced", "coarse", "fast"]  # in order, each once


def test_ticks_the_renderer_could_not_serve_while_the_world_moved_are_counted(world):
    # The world changes all the time and a 1 ms period is far shorter than any draw of the Panda's meshes:
    # every frame leaves ticks unserved. An unchanging world leaves none (nothing was asked for).
    stop = threading.Event()

    def mover() -> None:
        while not stop.is_set():
            teleport(world, "Cube1", 1e-5)

    with FrameStreamer(world, "main", fps=1000, width=64, height=48, detail="full") as s:
        n, _ = s.wait_for_frame(0, timeout=30)
        still = s.stats()["missed"]
        t = threading.Thread(target=mover, daemon=True)
        t.start()
        try:
            n2, jpeg = s.wait_for_frame(n + 5, timeout=60)
        finally:
            stop.set()
            t.join()
        tagged = int(jpeg_comment(jpeg).split("m=")[1].split()[0])
        assert still == 0 and n2 > n + 5 and 0 < tagged <= s.stats()["missed"]
    with FrameStreamer(world, "main", fps=1000, width=64, height=48, detail="full") as s:
        n, _ = s.wait_for_frame(0, timeout=30)
        for _ in range(AUTO_WINDOW + 1):
            teleport(world, "Cube1", 0.002)
            n, _ = s.wait_for_frame(n, timeout=30)
        assert s.detail == "full"  # asked for explicitly: never changed


def test_streamer_reports_a_renderer_that_cannot_start():
    class Broken:
        model = None
        data = None
        lock = threading.RLock()

    with pytest.raises(RenderError):
        FrameStreamer(Broken(), fps=10)


def test_streamer_rejects_bad_fps_and_detail(world):
    with pytest.raises(ValueError, match="fps"):
        FrameStreamer(world, fps=0)
    with pytest.raises(ValueError, match="auto"):
        FrameStreamer(world, detail="ultra")



# ------------------------------------------------------------------- FrameGrid (pure, simulated time)


def _drawn(grid, changes, look=0.004, cost=0.0):
    """Simulate the render thread on `grid`: the world takes the states at `changes` (seconds); the thread looks
    every `look` s and draws (taking `cost` s) whenever a new state is there and its slot is open, then sleeps
    until the next slot, as FrameStreamer._tick does. Returns the times frames were drawn and the slots missed."""
    from skillcomposer.ui.streamer import FrameGrid

    assert isinstance(grid, FrameGrid)
    now, seen, drawn, missed, since = 0.0, -1, [], 0, None
    end = changes[-1] + 0.1
    while now < end:
        newest = max((i for i, t in enumerate(changes) if t <= now), default=-1)
        if newest > seen:
            late = grid.take(now, since if since is not None else now)
            if late is None:
                since = now if since is None else since
                now = max(now + 1e-6, now + grid.wait(now))
                continue
            drawn.append(now)
            missed += late
            seen, since = newest, now
            now += cost
            now += grid.wait(now)
            continue
        else:
            since = None
        now += look
    return drawn, missed


def test_grid_draws_a_world_changing_every_chunk_at_the_configured_rate_without_drift():
    from skillcomposer.ui.streamer import FrameGrid

    # A moving arm: a new state every 20 ms control chunk for 10 s, drawn on a 40 fps grid with 4 ms looks
    # (looks that land 0-4 ms after a slot: a grid that restarted from each frame's time would drift to ~36).
    drawn, missed = _drawn(FrameGrid(40.0), [i * 0.02 for i in range(501)], look=0.0037)
    assert len(drawn) == pytest.approx(400, abs=2) and missed == 0
    gaps = [b - a for a, b in pairwise(drawn)]
    assert min(gaps) >= 0.025 - 1e-9  # never two frames in one slot
    assert max(gaps) < 0.025 + 0.02 + 1e-9


def test_grid_draws_every_change_of_a_slower_world():
    from skillcomposer.ui.streamer import FrameGrid

    # A live run's changes come at 40 ms: each is drawn when seen, none is skipped.
    drawn, missed = _drawn(FrameGrid(40.0), [i * 0.04 for i in range(100)])
    assert len(drawn) == 100 and missed == 0


def test_grid_counts_the_slots_a_slow_renderer_could_not_serve():
    from skillcomposer.ui.streamer import FrameGrid

    # Each frame takes 1.5 periods to draw while the world changes every 10 ms: about two frames in three slots,
    # the third counted missed. A slot only partly passed when the grid restarts is not counted, so drawn +
    # missed comes near the configured rate from below, never above it.
    drawn, missed = _drawn(FrameGrid(40.0), [i * 0.01 for i in range(1001)], cost=0.0375)
    assert len(drawn) == pytest.approx(10 / 0.0375, abs=2)
    assert 0.9 * 400 <= len(drawn) + missed <= 400 and missed >= 0.3 * len(drawn)


def test_grid_waits_for_the_next_slot_and_starts_again_after_a_pause():
    from skillcomposer.ui.streamer import FrameGrid

    grid = FrameGrid(40.0)
    assert grid.take(1.0) == 0 and grid.take(1.01) is None
    assert grid.wait(1.01) == pytest.approx(0.015)
    assert grid.take(1.025) == 0  # on its slot
    assert grid.take(5.0) == 0  # after a still world nothing is owed, and the grid starts from now
    assert grid.take(5.02) is None and grid.wait(5.02) == pytest.approx(0.005)
    assert grid.take(5.21, since=5.02) == 7  # waiting from 5.02: seven whole slots since 5.025 had no frame
    with pytest.raises(ValueError, match="fps"):
        FrameGrid(0)
