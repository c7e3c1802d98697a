"""Simulator faults during the real execution of an accepted program, through the real Session: the offline
planner writes the program, the dry run passes in a fork, and the fault is injected into the real world only
(through `on_step`, which the dry run does not get). Such a fault needs a real second run, so the session runs
with `--second-run` (loop.replay_dry_run off); by default the real world adopts the dry run and cannot fail
differently from it (tests/test_session_tape.py). The program must stop at the failing call with a reason,
the world must stay consistent (restored, for a physics blow-up), undo must bring back the start exactly, and
the failed program must not reach the corpus."""

import json
import math

import mujoco
import numpy as np
import pytest

from skillcomposer.config import Config, LoopSettings
from skillcomposer.program.model import program_to_json
from skillcomposer.session import Session
from skillcomposer.skills.library import SkillLibrary, schema_to_json

PROMPT = "Put the green cube on the red cube"  # grasp Cube3, move_to_object Cube1, release


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    lib = SkillLibrary(tmp_path_factory.mktemp("lib") / "lib.db")
    s = Session(Config(scene="objects", loop=LoopSettings(replay_dry_run=False)), lib)
    first = s.handle("Pick up the sphere")  # one accepted program in the corpus to keep intact
    assert first.accepted, first.error
    assert s.undo()
    yield s
    lib.close()


def corpus_view(lib):
    return ([(e.id, e.prompt, program_to_json(e.program)) for e in lib.corpus()],
            [schema_to_json(m) for m in lib.macros()], len(lib.runs()))


def teleport(world, name, xyz):
    m, d = world.model, world.data
    j = m.body(name).jntadr[0]
    adr, dof = m.jnt_qposadr[j], m.jnt_dofadr[j]
    d.qpos[adr:adr + 3] = xyz
    d.qvel[dof:dof + 6] = 0.0
    mujoco.mj_forward(m, d)


def consistent(state):
    """Finite numbers, one held object at most, agreeing with the gripper and near it."""
    flat = json.dumps(state)
    assert "NaN" not in flat and "Infinity" not in flat
    held = [n for n, o in state["objects"].items() if o["held"]]
    assert held == ([state["gripper"]["holding"]] if state["gripper"]["holding"] else [])
    for n in held:
        gap = np.linalg.norm(np.subtract(state["objects"][n]["position"], state["gripper"]["position"]))
        assert gap < 0.12, (n, gap)
    for o in state["objects"].values():
        assert all(math.isfinite(v) for v in o["position"])


class Fault:
    """An on_step hook that fires once when `when(world)` holds."""

    def __init__(self, world, when, act):
        self.world, self.when, self.act, self.fired = world, when, act, False

    def __call__(self):
        if not self.fired and self.when(self.world):
            with self.world.lock:
                self.act(self.world)
            self.fired = True


def start_xy(world, name):
    return np.array(world.state()["objects"][name]["position"][:2])


def carrying_toward_cube1(cube3_xy):
    # Holding Cube3 and already a few cm sideways from where it was: the move_to_object call (step 2).
    return lambda w: w.held == "Cube3" and np.linalg.norm(w.tcp()[:2] - cube3_xy) > 0.05


def lifting(w):  # the grasp call (step 1) has closed on Cube3 and is lifting it
    return w.held == "Cube3"


CASES = {
    # name: (when, act, failing step (0-based), kind words in the message)
    "grasp_missed": (lambda xy: (lambda w: w.held is None and w.tcp()[2] < 0.84),
                     lambda w: teleport(w, "Cube3", [1.2, 1.2, 0.05]), 0, "closed on nothing"),
    "dropped": (carrying_toward_cube1, lambda w: teleport(w, "Cube3", [0.0, -0.2, 0.8]), 1, "slipped out"),
    "target_knocked_off_table": (lambda xy: lifting, lambda w: teleport(w, "Cube1", [0.0, -0.7, 0.03]), 1,
                                 "out of reach"),
    "target_out_of_reach": (lambda xy: lifting, lambda w: teleport(w, "Cube1", [0.58, -0.3, 0.80]), 1,
                            "out of reach"),
    "nan_qvel": (carrying_toward_cube1, lambda w: w.data.qvel.__setitem__(0, np.nan), 1, "unstable"),
    "nan_force": (carrying_toward_cube1, lambda w: w.data.qfrc_applied.__setitem__(3, np.nan), 1, "unstable"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_fault_in_the_real_world_stops_reports_and_is_not_learned(session, case):
    world, lib = session.world, session.library
    when, act, step, words = CASES[case]
    before_state, before_lib = json.dumps(world.state()), corpus_view(lib)
    fault = Fault(world, when(start_xy(world, "Cube3")), act)
    res = session.handle(PROMPT, on_step=fault)
    assert fault.fired, "the fault hook never fired: the program changed shape"
    assert res.executed and not res.accepted
    assert [c.function for c in res.expanded] == ["grasp_object", "move_to_object", "release_object"]
    assert res.failed_step == step, (res.failed_step, res.error)
    assert f"failed in the real world at step {step + 1}, {res.expanded[step].function}(" in res.error
    assert words in res.error and "nothing was learned" in res.error and "\n" not in res.error
    assert res.learned == [] and corpus_view(lib) == before_lib
    after = world.state()
    consistent(after)
    if case.startswith("nan"):
        # restored to the state before the failing call: still holding the lifted cube, not yet moved sideways
        assert "world was restored" in res.error and after["gripper"]["holding"] == "Cube3"
    assert session.undo()
    assert json.dumps(world.state()) == before_state
    print(f"\nsim fault {case}: stopped at step {step + 1}: {res.error}")


def test_unreachable_target_before_the_prompt_is_caught_in_the_dry_run(session):
    """Nothing reaches the real world: every dry run fails, the loop gives up, the corpus is untouched."""
    world, lib = session.world, session.library
    with world.lock:
        teleport(world, "Orange", [0.58, -0.3, 0.80])
    world.follow(None, None, hold=0.3)
    before_state, before_lib = json.dumps(world.state()), corpus_view(lib)
    try:
        res = session.handle("Pick up the orange")
        assert not res.accepted and not res.executed, res.error
        assert "out of reach" in res.error
        assert json.dumps(world.state()) == before_state and corpus_view(lib) == before_lib
    finally:
        session.reset()
