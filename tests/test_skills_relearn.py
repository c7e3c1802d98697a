"""Relearning (skills/relearn.py): a commit checked against what it was built on, the documenter called with no
lock held, and the full search off the prompt's path (`SkillLibrary(background=True)`)."""

import threading

import pytest

from skillcomposer.core.roles import MacroDoc
from skillcomposer.program.model import Call
from skillcomposer.program.schemas import SchemaStore
from skillcomposer.skills import relearn as R
from skillcomposer.skills.library import SkillLibrary

OBJECTS = ["Cube1", "Cube2", "Cube3", "Banana1", "Apple", "Peach"]


def place(obj, dest, dz=0.1):
    return [Call("grasp_object", {"name": obj}), Call("move_to_object", {"name": dest, "offset_z": dz}),
            Call("release_object", {})]


def programs(n):
    out = []
    for i in range(n):
        obj, dest = OBJECTS[i % len(OBJECTS)], ["Plate", "Bowl"][i % 2]
        prog = place(obj, dest, 0.05 * (1 + i % 3))
        if i % 4 == 3:
            prog += [Call("move_to_object", {"name": obj, "offset_z": 0.2}), Call("grasp_object", {"name": obj})]
        out.append((f"request {i}", prog))
    return out


def fill(lib, entries):
    for prompt, prog in entries:
        lib.add_accepted(prompt, prog, "objects")
    return lib


def test_a_commit_built_on_a_library_that_changed_meanwhile_is_dropped():
    lib = fill(SkillLibrary(None), programs(12))
    first = lib.relearn()
    assert first.names
    prims = SchemaStore().with_macros([])
    snap = R.snapshot(lib)
    learned = R._learn(snap, prims, "sequence", 10, None, False, True)
    schemas, _ = R._name(lib, snap, learned.result, prims, None, "sequence", 0.0)
    lib.delete(first.names[0])  # a user's deletion while the relearn was under way
    runs = len(lib.runs())
    with pytest.raises(R.StaleRelearn):
        R._commit(lib, snap, learned, schemas, "sequence", 10, 0.0)
    assert len(lib.runs()) == runs and first.names[0] not in {m.name for m in lib.macros()}
    again = lib.relearn()  # a foreground relearn starts from the new state
    assert first.names[0] not in again.names


def test_the_documenter_is_called_with_no_library_lock_held():
    lib = fill(SkillLibrary(None), programs(12))
    inner = []

    class BusyDocumenter:
        """A fake documenter that, the first time it documents, has another thread write to the library and run a
        whole relearn of its own (which would wait for ever on a lock held around documentation)."""

        label = "fake"

        def document(self, request):
            if not inner:
                def other():
                    lib.add_accepted("meanwhile", place("Apple", "Bowl"))
                    inner.append(lib.relearn())
                t = threading.Thread(target=other)
                t.start()
                t.join(30)
                assert inner, "the other thread's relearn waited for this documentation call"
            return MacroDoc("skill_from_docs", "A skill.", {})

    report = lib.relearn(documenter=BusyDocumenter())
    assert inner and inner[0].names
    # the other relearn committed first, so this one was stale once and started again from its result
    assert report.result.originals[-1] is not None and len(report.result.originals) == 13
    assert [r.status for r in lib.runs()] == ["ok", "ok"]


def test_background_relearn_answers_with_a_replay_and_adopts_the_full_run_when_done(tmp_path):
    entries = programs(60)
    lib = fill(SkillLibrary(tmp_path / "bg.db", background=True), entries[:40])
    first = lib.relearn()
    assert not first.incremental and not first.due  # no earlier run to replay: the first one searches
    fill(lib, entries[40:])  # grown by half: a full run is due
    quick = lib.relearn()
    assert quick.incremental and quick.due and quick.names == first.names
    assert lib.wait_for_learning(120)
    full = lib.last_background
    assert isinstance(full, R.RelearnReport) and not full.incremental
    # the adopted set is what a relearn in the foreground finds on the same corpus
    ref = fill(SkillLibrary(tmp_path / "fg.db"), entries)
    assert full.result.ratio == ref.relearn().result.ratio
    assert sorted(m.name for m in lib.macros()) == sorted(full.names)
    nxt = lib.relearn()  # and the next prompt replays the full run's macros
    assert nxt.incremental and not nxt.due and nxt.names == full.names
    lib.close()
    ref.close()


def test_a_due_search_keeps_the_last_runs_first_macros_until_the_corpus_doubled(tmp_path):
    from skillcomposer.skills.learner import settings_for

    entries = programs(100)
    lib = fill(SkillLibrary(tmp_path / "warm.db"), entries[:40])
    first = lib.relearn()
    assert first.kept == 0 and not first.incremental  # no earlier run: a search from scratch
    keep = int(settings_for("sequence").keep * len(first.names))
    assert keep >= 1
    fill(lib, entries[40:50])  # grown by a quarter: past `refresh`, a search is due
    warm = lib.relearn()
    assert not warm.incremental and warm.kept == keep and warm.names[:keep] == first.names[:keep]
    assert not R.verify_expansion(warm.result, [lib.macro(n) for n in warm.names], lib.primitives, [])
    fill(lib, entries[50:85])  # more than doubled since the search from scratch (40): search from scratch again
    scratch = lib.relearn()
    assert scratch.kept == 0 and not scratch.incremental
    ref = fill(SkillLibrary(tmp_path / "ref.db"), entries[:85])
    assert scratch.result.ratio == ref.relearn().result.ratio  # the same as a fresh library's search
    lib.close()
    ref.close()


def test_a_new_body_is_not_given_the_name_of_a_deleted_skill():
    lib = fill(SkillLibrary(None), programs(12))
    first = lib.relearn()
    prims = SchemaStore().with_macros([])
    snap = R.snapshot(lib)
    learned = R._learn(snap, prims, "sequence", 10, None, False, True)
    top = learned.result.macros[0]
    row = next(r for r in snap.rows if r[0] == top.key)
    assert row[1] == first.names[0]
    # the library as if the user had deleted another body that went by this name: the learned body is new to it
    rows = [r for r in snap.rows if r[0] != top.key] + [("an-older-body", row[1], row[2], "deleted", 0)]
    schemas, _ = R._name(lib, R.Snapshot(snap.entries, rows, snap.memo_text), learned.result, prims, None,
                         "sequence", 0.0)
    names = [s.name for s in schemas]
    assert row[1] not in names and len(set(names)) == len(names)
    assert names[0].startswith(row[1])  # the same words, told apart (the namer's suffix)
