"""ui/advice.py: the Try row's requests and the starting view per scene, and how a reply that ran nothing is headed."""

import pytest

from skillcomposer.config import SCENES
from skillcomposer.ui import advice


@pytest.mark.parametrize("scene", SCENES)
def test_every_scene_offers_requests_the_offline_planner_reads_there(scene):
    from skillcomposer.planner.core import OfflinePlanner
    from skillcomposer.sim.world import World

    offered = advice.examples(scene)
    assert len(offered) >= 2, f"the Try row offers {offered} in {scene}"
    info = World(scene).get_info()
    planner = OfflinePlanner()
    for request in offered:
        reading = planner.interpret(request, info)
        assert reading.program and reading.refusal is None, f"{scene}: {request!r} -> {reading.refusal}"


def test_questions_back_are_told_from_quoted_question_marks():
    assert advice.is_question("Which bread do you mean: Bread1 or Bread2? (I understood: ...) Nothing was run.")
    assert advice.is_question("Should I move Peach first?")
    assert not advice.is_question("I don't understand 'why?' in 'why?'. Nothing was run.")
    assert not advice.is_question("I can't pour (it cannot tilt what it holds). Nothing was run.")


def test_every_scene_starts_in_a_preset_view_the_page_offers():
    from skillcomposer.sim.render_camera import PRESET_NAMES

    for scene in SCENES:
        assert advice.view_for(scene) in PRESET_NAMES, scene
    assert advice.view_for("feeding") == "side" and advice.view_for(None) == "front"


def test_the_suggested_example_is_something_the_arm_can_pick_up():
    class InfoWorld:  # a get_info() in the ARCHITECTURE.md shape, surface first
        def get_info(self):
            return {"objects": [{"name": "Plate", "graspable": False}, {"name": "Peach", "graspable": True}]}

    names = advice.object_names(InfoWorld())
    assert names == ["Peach", "Plate"]
    assert "pick up the Peach" in advice.rephrase_tip("do it", names)
