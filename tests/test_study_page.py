"""The study page's controller on fake sessions (no physics, no browser): a tab's way through the steps, Done
refused while the arm moves, a reopened page taking over, and the Blocks built with the controls the browser
test drives. The page itself is driven end to end in test_browser_study.py."""

from __future__ import annotations

import pytest
from test_study_runner import FakeSession
from test_study_study import GOOD

from skillcomposer.config import Config
from skillcomposer.study.page import StudyApp, build
from skillcomposer.study.store import StudyStore
from skillcomposer.study.study import parse_study
from skillcomposer.ui.app import App
from skillcomposer.ui.sessions import Busy


class FakeStreamer:
    def __init__(self, world):
        self.world = world

    def set_world(self, world):
        self.world = world

    def reset_camera(self):
        pass

    def set_camera(self, camera, home=False):  # a tab that moves to another scene takes that scene's view
        pass

    def close(self):
        pass


@pytest.fixture
def sapp(tmp_path):
    app = App(Config(), None, make_session=lambda cfg, world: FakeSession(cfg, None), make_streamer=FakeStreamer)
    return StudyApp(parse_study(GOOD), StudyStore(tmp_path / "study.db"), app,
                    make_library=lambda p, c: (p, c), make_session=lambda cfg, lib, run: FakeSession(cfg, lib))


def test_a_tab_walks_the_steps(sapp):
    run = sapp.begin("tab1", "P1")
    user = sapp.app.user("tab1")
    assert user.session is run.session and user.session.config.scene == "bananas"
    user.ensure_streamer()
    sapp.finish("tab1", "done")
    assert user.session.config.scene == "feeding" and user.streamer.world is user.session.world  # camera follows
    sapp.finish("tab1", "gave_up")
    assert run.step.kind == "questionnaire"
    with pytest.raises(ValueError, match="no task to finish"):
        sapp.finish("tab1", "done")
    with pytest.raises(ValueError, match="has no answer yet"):
        sapp.answer("tab1", {})
    sapp.answer("tab1", {**{f"sus{i}": 4 for i in range(1, 11)}, "easy": 5})
    assert (run.step.kind, run.step.condition) == ("task", "B")


def test_done_is_refused_while_the_arm_moves(sapp):
    run = sapp.begin("tab1", "P1")
    with sapp.app.user("tab1").action(), pytest.raises(Busy):
        sapp.finish("tab1", "done")
    assert run.index == 0 and sapp.store.tasks()[0]["ended"] is None


def test_a_bad_id_starts_nothing(sapp):
    with pytest.raises(ValueError, match="must end in a number"):
        sapp.begin("tab1", "Pete")
    assert sapp.run("tab1") is None and sapp.store.participants() == []


def test_reopening_takes_over(sapp):
    sapp.begin("old", "P1")
    sapp.finish("old", "done")
    run = sapp.begin("new", "P1")
    assert sapp.run("old") is None and run.index == 1  # resumed after the practice


def test_page_builds(sapp):
    demo = build(sapp)
    ids = {getattr(b, "elem_id", None) for b in demo.blocks.values()}
    assert {"sc-study-pid", "sc-study-start", "sc-study-done", "sc-study-giveup", "sc-study-submit", "sc-chat",
            "sc-camera", "sc-q-sus1", "sc-q-sus10", "sc-q-easy", "sc-view"} <= ids
    assert "sc-banner" not in ids and "sc-tab-settings" not in ids  # nothing names the backend


def test_each_task_step_sets_the_view_radio_to_its_scenes_start_view(sapp):
    from types import SimpleNamespace

    from skillcomposer.study.page import _step_view
    from skillcomposer.ui.advice import view_for

    ui = SimpleNamespace(radios=[object()] * 11)
    run = sapp.begin("tab1", "P1")
    views = []
    for _ in range(2):  # the practice task (bananas), then the first condition's first task (feeding)
        out = _step_view(sapp, ui, "tab1")
        views.append((run.step.task.scene, out[8]["value"]))
        sapp.finish("tab1", "done")
    assert views == [("bananas", view_for("bananas")), ("feeding", "side")]
    assert len(out) == 8 + 1 + len(ui.radios) + 1


def test_a_participant_never_waits_for_a_full_search(tmp_path):
    from skillcomposer.study.page import _library_maker, _memory_library

    for lib in (_memory_library(), _library_maker(tmp_path)("P1", "A")):
        with lib:
            assert lib.background  # full searches run off the prompt's path, as on the main page
