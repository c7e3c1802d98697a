"""The planner asks or refuses where the program would do something other than what was asked."""

from __future__ import annotations

from planner_scenes import scene

from skillcomposer.planner.core import OfflinePlanner
from skillcomposer.planner.guards import round_in_middle, taken_by
from skillcomposer.planner.scene import Scene
from skillcomposer.sim.world import World


def test_a_spot_is_taken_only_when_the_objects_would_interpenetrate():
    sc = Scene.from_info(scene("objects"))
    crackers, cube2 = sc.objects["Crackers"], sc.objects["Cube2"]
    assert taken_by(sc, crackers, cube2.position[0] + 0.02, cube2.position[1]).name == "Cube2"
    assert taken_by(sc, crackers, cube2.position[0] + 0.12, cube2.position[1]) is None


def test_a_move_onto_another_object_is_asked_about():
    r = OfflinePlanner().interpret("move the crackers 19 cm closer to me", scene("objects"))
    assert r.program is None and r.question and "Cube2" in r.question


def test_nothing_is_piled_onto_a_round_thing_on_the_plate():
    info = World("feeding").get_info()  # the real 13 cm plate: no room for the banana beside the peach
    sc = Scene.from_info(info)
    plate, peach = sc.objects["Plate"], sc.objects["Peach"]
    assert round_in_middle(sc, plate, sc.objects["Banana"], lambda o: o.shape) is None
    r = OfflinePlanner().interpret("put the peach on the plate and then put the banana on the plate", info)
    assert r.program is None and "Peach" in r.refusal and "round" in r.refusal
    assert peach.name == "Peach" and plate.surface
