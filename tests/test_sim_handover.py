"""Hand-overs in the Feeding scene: a release in front of the person is taken by them (held, not dropped, never
touching them), the hand backs away from the head; a release elsewhere is ordinary physics."""

from __future__ import annotations

import numpy as np
import pytest

from skillcomposer.program.model import Call
from skillcomposer.sim import handover, observe, primitives
from skillcomposer.sim import predicates as P
from skillcomposer.sim.carry import move
from skillcomposer.sim.scenes import feeding
from skillcomposer.sim.scenes.builder import build_from_data, load_scene_data
from skillcomposer.sim.world import World


def C(fn, **args):
    return Call(fn, args)


@pytest.fixture(scope="module")
def served():
    """Worlds holding the Cup and the Spoon at the serving point in front of the mouth, and their snapshots."""
    out = {}
    for name in ("Cup", "Spoon"):
        w = World("feeding")
        for call in (C("grasp_object", name=name), C("move_to_object", name="mouth")):
            res = w.execute(call)
            assert res.ok, res
        out[name] = (w, w.snapshot())
    return out


def _head_gap(w):
    head = w.data.geom_xpos[w.rig.head_geom]
    return float(np.linalg.norm(w.tcp() - head)) - w.info.person.head_radius


@pytest.mark.parametrize("name", ["Cup", "Spoon"])
def test_release_in_front_of_the_person_is_a_hand_over(served, name):
    w, snap = served[name]
    w.restore(snap)
    assert handover.in_zone(w, name)
    gap_before = _head_gap(w)
    res = w.execute(C("release_object"))
    assert res.ok, res
    assert res.info["handed_to_person"] is True
    assert res.info["safety"]["person_contacts"] == 0 and res.info["safety"]["max_person_contact_force"] == 0.0
    # The hand backed away from the head (not straight up beside the face).
    assert _head_gap(w) > gap_before + 0.08
    w.follow(None, None, hold=1.0)
    st = w.state()
    rec = st["objects"][name]
    assert rec["held_by_person"] is True and rec["held"] is False and st["gripper"]["holding"] is None
    assert st["person"]["holding"] == [name]
    # Held by the person: off the table, and it stays where their hand holds it (not falling).
    z = rec["position"][2]
    assert z > w.info.table_height + 0.1
    w.follow(None, None, hold=1.0)
    assert w.state()["objects"][name]["position"] == pytest.approx(rec["position"], abs=0.005)
    assert all(not r["held_by_person"] for n, r in w.state()["objects"].items() if n != name)


def test_release_elsewhere_is_ordinary_physics():
    w = World("feeding")
    assert w.execute(C("grasp_object", name="Peach")).ok
    res = w.execute(C("move_to_object", name="Plate", offset_z=0.08))
    assert res.ok, res
    assert not handover.in_zone(w, "Peach")
    res = w.execute(C("release_object"))
    assert res.ok and "handed_to_person" not in res.info
    w.follow(None, None, hold=1.0)
    st = w.state()
    assert st["objects"]["Peach"]["resting_on"] == "Plate"
    assert st["objects"]["Peach"]["held_by_person"] is False and st["person"]["holding"] == []


def test_release_over_the_persons_lap_is_taken_not_lowered_onto_them():
    w = World("feeding")
    assert w.execute(C("grasp_object", name="Peach")).ok
    px, _py = w.info.person.position
    res = w.execute(C("move_to_position", x=px, y=w.info.table_y[1] + 0.06, z=w.info.table_height + 0.08))
    assert res.ok, res
    res = w.execute(C("release_object"))
    assert res.ok, res
    assert res.info["handed_to_person"] is True and res.info["safety"]["person_contacts"] == 0
    assert w.state()["person"]["holding"] == ["Peach"]


def test_hand_over_is_world_state_restore_and_fork_keep_it(served):
    w, snap = served["Cup"]
    w.restore(snap)
    assert w.execute(C("release_object")).ok
    other = w.fork()
    assert other.state()["person"]["holding"] == ["Cup"]
    w.restore(snap)
    assert w.state()["person"]["holding"] == [] and w.held == "Cup"


def test_taking_it_back_from_the_person(served):
    w, snap = served["Spoon"]
    w.restore(snap)
    assert w.execute(C("release_object")).ok
    res = w.execute(C("grasp_object", name="Spoon", lift_height=0.05))
    assert res.ok, res
    st = w.state()
    assert st["objects"]["Spoon"]["held"] is True and st["objects"]["Spoon"]["held_by_person"] is False
    assert st["person"]["holding"] == []


def _world_with_two_holds() -> World:
    data = load_scene_data(feeding.DATA)
    data["person"]["handover"]["holds"] = data["person"]["handover"]["holds"][:2]
    built = build_from_data(data)
    w = World.__new__(World)
    w._setup("feeding", 0, built.model, built.info)
    w.reset()
    return w


def test_full_hands_refuse_another_hand_over_and_keep_it():
    w = _world_with_two_holds()
    assert len(w.info.person.handover.hands) == 2
    for call in (C("grasp_object", name="Cup"), C("move_to_object", name="mouth"), C("release_object")):
        assert w.execute(call).ok
    for name in ("Spoon", "Peach"):
        for call in (C("grasp_object", name=name), C("move_to_object", name="mouth")):
            assert w.execute(call).ok
        res = w.execute(C("release_object"))
    assert not res.ok and res.kind == "bad_args" and "hands are full" in res.reason
    assert w.held == "Peach" and sorted(w.state()["person"]["holding"]) == ["Cup", "Spoon"]


def test_scenes_without_a_person_have_no_hand_over_keys():
    w = World("objects")
    st = w.state()
    assert "person" not in st and all("held_by_person" not in r for r in st["objects"].values())
    assert w.person_holding() == []


def _grasp_off_centre(name: str, axis: int, along: float) -> World:
    """A fresh Feeding world holding `name` by the fingers `along` metres from its centre along its body `axis`:
    the hand comes down at the yaw and height of a normal grasp, shifted along the object, and closes there."""
    w = World("feeding")
    snap = w.snapshot()
    assert w.execute(C("grasp_object", name=name, lift_height=0.0)).ok
    yaw, dz = observe.tcp_yaw(w), w.tcp()[2] - observe.center(w, name)[2]
    w.restore(snap)
    p = observe.center(w, name) + along * w.data.xmat[w.rig.object_bodies[name]].reshape(3, 3)[:, axis]
    for up in (0.08, 0.0):
        assert move(w, "test", np.array([p[0], p[1], p[2] + dz + up]), 1.5, None, yaw=yaw) is None
    assert primitives.set_gripper(w, False).info["holding"] == name
    assert abs(abs(observe.in_hand(w, name)[:2]).max() - abs(along)) < 0.005  # held that far off its centre
    assert move(w, "test", w.tcp() + np.array([0.0, 0.0, 0.15]), 1.5, None) is None
    return w


def _box_before_mouth(w: World, name: str) -> float:
    """How far the held object's box stops in front of the mouth point, along the serving direction."""
    d = handover.toward_person(w)
    return float(w.data.site_xpos[w.rig.mouth_site] @ d) - float((observe.corners(w, name) @ d).max())


def _box_before_face(w: World, name: str) -> float:
    """The same from the head's front (its sphere reaches a little past the lips above the mouth)."""
    d = handover.toward_person(w)
    head = w.data.geom_xpos[w.rig.head_geom]
    return float(head @ d) - w.info.person.head_radius - float((observe.corners(w, name) @ d).max())


@pytest.mark.parametrize(("name", "axis", "along"), [("Banana", 0, 0.04), ("Banana", 0, -0.03), ("Fork", 1, 0.03)])
def test_serving_a_held_object_grasped_off_centre_keeps_its_near_end_clear_of_the_face(name, axis, along):
    """Grasped far from its centre, the far end reaches past the serve point: the tool stops short so the held
    object's near end is serve_gap in front of the mouth (from the serve point its box reached 1 cm past the
    mouth for the banana), touches nothing of the person, and is still at the mouth for the give reading."""
    w = _grasp_off_centre(name, axis, along)
    res = w.execute(C("move_to_object", name="mouth"))
    assert res.ok, res
    gap = w.info.person.serve_gap
    assert gap - 0.003 <= _box_before_mouth(w, name) <= gap + 0.01
    assert _box_before_face(w, name) > 0.015
    assert res.info["safety"]["person_contacts"] == 0 and res.info["safety"]["max_person_contact_force"] == 0.0
    near = res.info["held_near_end"]
    assert near["object"] == name and near["serve_gap"] == gap
    assert near["from_mouth"] == pytest.approx(_box_before_mouth(w, name), abs=1e-3)
    assert near["from_face"] == pytest.approx(_box_before_face(w, name), abs=1e-3)
    assert P.at_mouth(w.state(), name)
    assert w.held == name


def test_serving_a_centred_grasp_stops_at_the_serve_point_as_before(served):
    """A cup grasped normally reaches nowhere near the face from the serve point, so the tool stops there."""
    w, snap = served["Cup"]
    w.restore(snap)
    serve = np.asarray(w.execute(C("get_info", name="mouth")).info["result"]["person"]["serve_point"])
    assert np.linalg.norm(w.tcp() - (serve + [0.0, 0.0, 0.1])) < 0.005  # the default offset_z
    assert _box_before_mouth(w, "Cup") > w.info.person.serve_gap


def test_an_offset_toward_the_person_still_stops_the_held_object_short_of_the_face():
    """move_to_object("mouth", offset_y=0.09) aims the tool at the lips; holding the peach, it stops with the
    peach serve_gap in front of the mouth (before, the peach was driven into the chin)."""
    w = World("feeding")
    assert w.execute(C("grasp_object", name="Peach")).ok
    res = w.execute(C("move_to_object", name="mouth", offset_y=0.09, offset_z=0.04))
    assert res.ok, res
    assert res.info["safety"]["person_contacts"] == 0
    gap = w.info.person.serve_gap
    assert gap - 0.003 <= _box_before_mouth(w, "Peach") <= gap + 0.01
    assert res.info["held_near_end"]["from_mouth"] == pytest.approx(_box_before_mouth(w, "Peach"), abs=1e-3)
