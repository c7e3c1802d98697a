"""kill -9 a real session (offline planner, real World, SkillLibrary on disk) while it executes a program in the
world, or while it learns after one, then restart: every program accepted before is still in the corpus, the
library is the one its corpus gives (relearning from the corpus yields the same macros), SQLite's integrity
check passes. (tests/test_skills_crash.py kills the library itself mid-relearn, many times over.)"""

import os
import signal
import sqlite3
import subprocess
import sys
import textwrap

import pytest

from skillcomposer.program.model import program_to_json
from skillcomposer.skills.library import SkillLibrary

PROMPTS = ["Put the green cube on the red cube", "Put the apple on the blue cube", "Pick up the sphere",
           "Put the orange on the red cube", "Put the can on the blue cube"]

CHILD = textwrap.dedent("""
    import sys
    from skillcomposer.config import Config
    from skillcomposer.session import Session

    db, prompts = sys.argv[1], sys.argv[2:]
    s = Session(Config(scene="objects", db_path=db))
    for k, p in enumerate(prompts):
        s.reset()
        seen = set()
        def on_event(ev, k=k):
            if ev.stage in ("executing", "learning") and ev.stage not in seen:
                seen.add(ev.stage)
                print(ev.stage.upper(), k, flush=True)
        def on_step(k=k):
            if "step" not in seen:
                seen.add("step")
                print("STEP", k, flush=True)
        res = s.handle(p, on_event=on_event, on_step=on_step)
        print("ACCEPTED" if res.accepted else "REJECTED", k, flush=True)
""")


def run_and_kill(db, stage: str, at_turn: int):
    """Run the prompts in a child; SIGKILL it on `stage` ("STEP" = mid-execution, "LEARNING") of `at_turn`."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(db), *PROMPTS], stdout=subprocess.PIPE, text=True,
                            env=env)
    accepted, killed = [], False
    try:
        for line in proc.stdout:
            word, _, k = line.strip().partition(" ")
            if word == "ACCEPTED":
                accepted.append(PROMPTS[int(k)])
            if word == stage and int(k) == at_turn:
                os.kill(proc.pid, signal.SIGKILL)
                killed = True
                break
    finally:
        proc.wait()
        proc.stdout.close()
    assert killed, f"the child finished without reaching {stage} of turn {at_turn + 1}"
    assert proc.returncode == -signal.SIGKILL
    return accepted


def macro_view(lib):
    return sorted((m.name, repr(program_to_json(list(m.macro.body)))) for m in lib.macros())


@pytest.mark.parametrize("stage", ["STEP", "LEARNING"])
def test_kill_minus_nine_during_a_turn_loses_no_accepted_program(tmp_path, stage):
    db = tmp_path / "lib.db"
    at_turn = 3
    accepted = run_and_kill(db, stage, at_turn)
    assert len(accepted) >= 2, accepted  # enough accepted before the kill for the check to mean something

    con = sqlite3.connect(db)
    assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    con.close()
    from skillcomposer.config import Config
    from skillcomposer.planner import make_roles

    documenter = make_roles(Config()).documenter
    with SkillLibrary(db) as lib:
        prompts = [e.prompt for e in lib.corpus()]
        in_flight = PROMPTS[at_turn]
        if stage == "STEP":
            # killed mid-execution: the program never finished, so it is not in the corpus
            assert prompts == accepted
        else:
            # killed after the corpus commit or just before it; never half of it
            assert prompts in (accepted, accepted + [in_flight])
        runs = [r for r in lib.runs() if r.status == "ok"]
        assert sorted(m.name for m in lib.macros()) == sorted(runs[-1].macros)  # the last complete relearn
        before = macro_view(lib)
        lib.relearn(documenter=documenter)
        after = macro_view(lib)
        if prompts == accepted:
            assert after == before, "the library on disk is what its corpus gives"
        assert lib.runs()[-1].status == "ok"
    print(f"\nkill -9 at {stage} of turn {at_turn + 1}: {len(accepted)} accepted programs kept, "
          f"{len(prompts)} in the corpus, {len(before)} macros, integrity ok")
