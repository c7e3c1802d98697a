"""Simulate once, through the session: with the default config the real world adopts the accepted program's dry
run, ending exactly where `--second-run` (a real second simulation) ends, with the same trajectory samples for
the benchmark's checks; the UI's pacer sees the taped frames at real speed. Real world, offline planner."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import pytest

from skillcomposer.config import ConfigError, load_config
from skillcomposer.session import Session
from skillcomposer.sim.tape import STREAM_FPS
from skillcomposer.sim.trajectory import recording
from skillcomposer.ui.pacing import Pacer

PROMPT = "put the red cube on the blue cube"


def _session(scene: str = "objects", **flags) -> Session:
    return Session(load_config({"llm": "offline", "variant": "coder", "scene": scene, **flags}))


def _turn(session: Session, prompt: str, on_step=None):
    with recording(session.world) as rec:
        res = session.handle(prompt, on_step=on_step)
    return res, rec.samples


@pytest.mark.parametrize("scene,prompt", [("objects", PROMPT), ("feeding", "bring the cup to my mouth")])
def test_adopting_the_dry_run_ends_where_a_second_run_ends(scene, prompt):
    once, twice = _session(scene), _session(scene, second_run=True)
    assert once.config.loop.replay_dry_run and not twice.config.loop.replay_dry_run
    a, samples_a = _turn(once, prompt)
    b, samples_b = _turn(twice, prompt)
    assert a.accepted and b.accepted, (a.error, b.error)
    assert a.replayed and not b.replayed and a.to_json()["replayed"] is True
    assert a.to_json()["program"] == b.to_json()["program"]
    assert np.array_equal(once.world.snapshot().state, twice.world.snapshot().state)
    assert a.world == b.world and once.world.safety == twice.world.safety
    assert samples_a and samples_a == samples_b  # what the benchmark's checks read
    # the world's own time line goes on from there alike
    c, _ = _turn(once, prompt)
    d, _ = _turn(twice, prompt)
    assert c.world == d.world and c.replayed


def test_the_ui_pacer_plays_the_taped_frames_at_real_speed():
    session = _session()
    clock = [0.0]
    slept: list[float] = []
    seen: list[tuple[float, bytes]] = []

    def sleep(s: float) -> None:
        slept.append(s)
        clock[0] += s

    pacer = Pacer(lambda: float(session.world.data.time), speed=1.0, clock=lambda: clock[0], sleep=sleep)

    def on_step() -> None:
        seen.append((float(session.world.data.time), session.world.data.qpos.tobytes()))
        pacer()

    t0 = float(session.world.data.time)
    res, _ = _turn(session, PROMPT, on_step)
    assert res.accepted and res.replayed
    times = [t for t, _ in seen]
    duration = times[-1] - t0
    assert duration > 1.0 and all(b > a for a, b in pairwise(times))
    assert len(seen) == pytest.approx(duration * STREAM_FPS, rel=0.06)  # one per control chunk, above the camera
    assert len({q for _, q in seen}) > 0.8 * len(seen)  # each frame shows the arm somewhere new
    assert sum(slept) == pytest.approx(duration - (times[0] - t0), rel=0.01)  # the viewer waits real time


def test_the_camera_streams_the_adopted_run():
    """The page's real FrameStreamer, drawing the session's world while the pacer plays the taped frames (at 4x
    real speed to keep the test short): it draws the arm moving, not only the start and the end."""
    from skillcomposer.ui.streamer import FrameStreamer

    session = _session()
    with FrameStreamer(session.world, "main", fps=30, width=160, height=120, detail="fast") as cam:
        cam.wait_for_frame(0, timeout=30)
        drawn: list[int] = []
        pacer = Pacer(lambda: float(session.world.data.time), speed=4.0)

        def on_step() -> None:
            pacer()
            drawn.append(cam.frame_count)

        first = cam.latest_jpeg()
        res, _ = _turn(session, PROMPT, on_step)
        assert res.accepted and res.replayed
        cam.wait_for_frame(drawn[-1], timeout=30)
        assert drawn[-1] - drawn[0] >= 3, "frames drawn while the taped run played"
        assert cam.latest_jpeg() != first


def test_without_a_dry_run_the_program_is_simulated_and_the_setting_reads_from_a_file(tmp_path):
    res, samples = _turn(_session(dry_run=False), PROMPT)
    assert res.accepted and not res.replayed and samples  # nothing was taped: it ran for real, and recorded
    cfg = tmp_path / "c.yaml"
    cfg.write_text("loop: {replay_dry_run: false}\n")
    assert load_config({"llm": "offline"}, config_path=cfg).loop.replay_dry_run is False
    cfg.write_text("loop: {replay_dry_run: maybe}\n")
    with pytest.raises(ConfigError, match="replay_dry_run must be a bool"):
        load_config({"llm": "offline"}, config_path=cfg)
