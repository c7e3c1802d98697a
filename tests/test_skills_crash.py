"""Kill -9 a process in the middle of relearning; every accepted program must survive, the library consistent."""

import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time

from skillcomposer.program.expand import expand
from skillcomposer.program.model import ParamRef
from skillcomposer.program.schemas import SchemaStore
from skillcomposer.skills.library import SkillLibrary

CHILD = textwrap.dedent("""
    import random, sys
    from skillcomposer.program.model import Call
    from skillcomposer.skills.library import SkillLibrary

    rng = random.Random(7)
    objs = ["Cube1", "Cube2", "Cube3", "Banana1", "Can", "Apple", "Sphere"]
    def program():
        out = []
        for _ in range(rng.randint(1, 3)):
            o, d = rng.sample(objs, 2)
            out += [Call("move_to_object", {"name": o}), Call("grasp_object", {"name": o}),
                    Call("move_to_object", {"name": rng.choice([d, "Plate"]), "offset_z": rng.choice([0.05, 0.1])}),
                    Call("release_object", {})]
        return out
    lib = SkillLibrary(sys.argv[1])
    for k in range(10_000):
        i = lib.add_accepted(f"prompt {k}", program(), "objects")
        print("ADDED", i, flush=True)
        print("LEARNING", k, flush=True)
        lib.relearn()
        print("LEARNED", k, flush=True)
""")


def _run_and_kill(db, kill_after_learning: int):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(db)], stdout=subprocess.PIPE, text=True, env=env)
    added, last = [], ""
    try:
        for line in proc.stdout:
            word, _, value = line.strip().partition(" ")
            if word == "ADDED":
                added.append(int(value))
            last = word
            if word == "LEARNING" and int(value) >= kill_after_learning:
                time.sleep(0.02 * (int(value) - kill_after_learning))
                os.kill(proc.pid, signal.SIGKILL)
                break
    finally:
        proc.wait()
        proc.stdout.close()
    return added, last


def test_kill_minus_nine_mid_learning_loses_nothing(tmp_path):
    db = tmp_path / "lib.db"
    added, last = _run_and_kill(db, kill_after_learning=8)
    assert last == "LEARNING"  # killed after the program was committed, while learning ran
    assert len(added) == 9

    con = sqlite3.connect(db)
    assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    con.close()
    with SkillLibrary(db) as lib:
        ids = [e.id for e in lib.corpus()]
        assert ids == added  # every accepted program is there, in order, nothing extra
        runs = [r for r in lib.runs() if r.status == "ok"]
        assert runs, "earlier relearns completed"
        active = lib.macros()
        assert sorted(m.name for m in active) == sorted(runs[-1].macros)  # the last complete run, not a mix
        store = SchemaStore().with_macros(active)
        for m in active:
            args = {p.name: (p.default if p.has_default else "Cube1") for p in m.params}
            primitives = expand([type(m.macro.body[0])(m.name, args)], store)
            assert all(not isinstance(v, ParamRef) for c in primitives for v in c.args.values())
        lib.add_accepted("after the crash", [active[0].macro.body[0].__class__("get_info", {})])
        report = lib.relearn()  # the reopened library learns again normally
        assert lib.runs()[-1].status == "ok" and report.result.macros
