"""The Blocks build and wire up (no server): listeners are unlimited so tabs never queue behind each other."""

import gradio as gr
import pytest
from ui_fakes import FakeLibrary, FakeSession, FakeStreamer

from skillcomposer.config import Config
from skillcomposer.ui import page
from skillcomposer.ui.app import App


@pytest.fixture(scope="module")
def demo():
    lib = FakeLibrary()
    app = App(Config(), lib, make_session=lambda c, w: FakeSession(c, lib, world=w), make_streamer=FakeStreamer)
    return page.build(app)


def test_page_builds_with_the_controls(demo):
    assert isinstance(demo, gr.Blocks)
    ids = {getattr(b, "elem_id", None) for b in demo.blocks.values()}
    for needed in ("sc-camera", "sc-chat", "sc-prompt", "sc-send", "sc-library", "sc-undo", "sc-reset",
                   "sc-scene", "sc-orbit-left", "sc-zoom-in", "sc-view", "sc-view-reset", "sc-apply"):
        assert needed in ids, needed


def test_no_listener_is_limited_to_one_run_across_tabs(demo):
    # "default" follows demo.queue(default_concurrency_limit=None), which page.launch sets
    limited = [fn.name for fn in demo.fns.values() if fn.concurrency_limit not in (None, "default")]
    assert limited == []


def test_api_key_box_is_a_password_field_and_starts_empty(demo):
    boxes = [b for b in demo.blocks.values() if isinstance(b, gr.Textbox) and b.type == "password"]
    assert len(boxes) == 1 and boxes[0].value == ""


def test_analytics_are_off():
    import os

    assert os.environ.get("GRADIO_ANALYTICS_ENABLED") == "False"


def test_the_try_row_follows_the_tabs_scene():
    lib = FakeLibrary()
    app = App(Config(scene="feeding"), lib, make_session=lambda c, w: FakeSession(c, lib, world=w),
              make_streamer=FakeStreamer)
    built = page.build(app)
    rows = [b for b in built.blocks.values() if isinstance(b, gr.Dataset) and b.elem_id == "sc-try"]
    assert len(rows) == 1
    offered = " ".join(str(s) for s in rows[0].samples)
    assert "cube" not in offered.lower() and "strawberry" in offered.lower(), offered
    view = next(b for b in built.blocks.values() if getattr(b, "elem_id", None) == "sc-view")
    assert view.value == "side"  # from the front the arm hides the person


def test_a_scene_file_is_offered_beside_the_built_in_scenes():
    lib = FakeLibrary()
    app = App(Config(scene="/somewhere/my_table.yaml"), lib, make_session=lambda c, w: FakeSession(c, lib, world=w),
              make_streamer=FakeStreamer)
    built = page.build(app)
    dropdown = next(b for b in built.blocks.values() if getattr(b, "elem_id", None) == "sc-scene")
    names = [c[0] if isinstance(c, tuple) else c for c in dropdown.choices]
    assert names[:3] == ["objects", "feeding", "bananas"] and "/somewhere/my_table.yaml" in names
    assert dropdown.value == "/somewhere/my_table.yaml"
