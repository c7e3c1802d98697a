"""The SQLite skill library: corpus, relearning with stable names, management, export/import, retrieval."""

import json

import pytest

from skillcomposer.core.roles import MacroDoc
from skillcomposer.program.model import Call
from skillcomposer.skills.library import LibraryError, SkillLibrary
from skillcomposer.skills.retrieval import RetrievalConfig


def pp(obj, dest):
    return [Call("move_to_object", {"name": obj}), Call("grasp_object", {"name": obj}),
            Call("move_to_object", {"name": dest}), Call("release_object", {})]


PROGRAMS = [("put Cube1 on the plate", pp("Cube1", "Plate")), ("put Cube2 in the bowl", pp("Cube2", "Bowl")),
            ("put Banana1 on the plate", pp("Banana1", "Plate")), ("put Cube3 on the plate", pp("Cube3", "Plate"))]


class CountingDocumenter:
    """A fake documenter: a fixed answer per call, counting calls."""

    label = "fake"

    def __init__(self):
        self.calls = 0

    def document(self, request):
        self.calls += 1
        return MacroDoc(f"documented_{self.calls}", f"Doc {self.calls}.", {})


def filled(lib):
    for prompt, prog in PROGRAMS:
        lib.add_accepted(prompt, prog, "objects")
    return lib


def test_add_accepted_commits_and_corpus_reads_back(tmp_path):
    db = tmp_path / "lib.db"
    with SkillLibrary(db) as lib:
        i = lib.add_accepted("put Cube1 on the plate", pp("Cube1", "Plate"), "objects")
        j = lib.add_accepted("unknown", [Call("fly", {})], "objects")  # kept even though it cannot be learned
    with SkillLibrary(db) as lib:
        entries = lib.corpus()
        assert [e.id for e in entries] == [i, j]
        assert entries[0].program == pp("Cube1", "Plate") and entries[0].sexpr.startswith("(then (move_to_object")
        assert entries[1].sexpr is None and entries[1].scene == "objects"
        with pytest.raises(LibraryError):
            lib.add_accepted("x", "not a program")
        assert lib.corpus_size() == 2


def test_relearn_is_stable_no_redocumentation_for_known_bodies(tmp_path):
    doc = CountingDocumenter()
    with filled(SkillLibrary(tmp_path / "lib.db")) as lib:
        rep = lib.relearn(documenter=doc)
        assert rep.documented == doc.calls == len(rep.names) == 2
        names = [m.name for m in lib.macros()]
        assert names == ["documented_1", "documented_2"]
        rep2 = lib.relearn(documenter=doc)
        assert doc.calls == 2 and rep2.documented == 0 and rep2.new == []
        assert [m.name for m in lib.macros()] == names
        assert lib.runs()[-1].status == "ok" and lib.runs()[-1].corpus_size == 4
        assert lib.runs()[-1].ratio > 2


def test_rename_and_describe_persist_across_relearn_and_reopen(tmp_path):
    db = tmp_path / "lib.db"
    with filled(SkillLibrary(db)) as lib:
        lib.relearn()
        first = lib.macros()[0].name
        lib.rename(first, "carry_thing")
        lib.set_description("carry_thing", "Carries a thing.")
        with pytest.raises(LibraryError, match="taken"):
            lib.rename("carry_thing", lib.macros()[1].name)
        with pytest.raises(LibraryError, match="primitive"):
            lib.rename("carry_thing", "grasp_object")
        with pytest.raises(LibraryError, match="not a usable name: it has ' '"):
            lib.rename("carry_thing", "Carry Thing")
        with pytest.raises(LibraryError, match="not a usable name: it is 70 characters long"):
            lib.rename("carry_thing", "a" * 70)
        with pytest.raises(LibraryError, match="no skill"):
            lib.rename("nope", "x")
    with SkillLibrary(db) as lib:
        lib.relearn()
        m = lib.macro("carry_thing")
        assert m is not None and m.description == "Carries a thing."
        events = [h["event"] for h in lib.history("carry_thing")]
        assert events == ["created", "renamed", "described"]


def test_deleted_macro_stays_deleted_on_relearn(tmp_path):
    with filled(SkillLibrary(tmp_path / "lib.db")) as lib:
        lib.relearn()
        victim = lib.macros()[0]
        lib.delete(victim.name)
        assert victim.name not in [m.name for m in lib.macros()]
        lib.relearn()
        bodies = [m.macro.body for m in lib.macros()]
        assert victim.macro.body not in bodies
        with pytest.raises(LibraryError):
            lib.delete(victim.name)


def test_macros_not_relearned_retire_and_come_back_with_the_same_name(tmp_path):
    with SkillLibrary(tmp_path / "lib.db") as lib:
        for prompt, prog in PROGRAMS[:2]:
            lib.add_accepted(prompt, prog)
        lib.relearn()
        [general] = lib.macros()
        lib.rename(general.name, "move_item")
        lib.relearn(max_macros=0)
        assert lib.macros() == []
        lib.relearn()
        assert [m.name for m in lib.macros()] == ["move_item"]
        assert [h["event"] for h in lib.history("move_item")] == ["created", "renamed", "retired", "restored"]


def test_record_use_and_usage_counts():
    with filled(SkillLibrary()) as lib:
        lib.relearn()
        name = lib.macros()[0].name
        lib.record_use([name, name, "grasp_object", "unknown"])
        assert lib.usage_counts()[name] == 2


def test_export_import_round_trip_pins_the_macros(tmp_path):
    out = tmp_path / "skills.json"
    with filled(SkillLibrary()) as lib:
        lib.relearn()
        assert lib.export(out) == 2
        exported = lib.macros()
    with SkillLibrary(tmp_path / "other.db") as other:
        assert other.import_(out) == [m.name for m in exported]
        assert [m.macro.body for m in other.macros()] == [m.macro.body for m in exported]
        other.relearn()  # an empty corpus learns nothing, but imported skills are pinned
        assert len(other.macros()) == 2


@pytest.mark.parametrize("content, message", [
    ("not json", "not JSON"),
    ('{"format": "other"}', "not a skills file"),
    ('{"format": "skillcomposer-skills", "version": 9, "macros": []}', "version"),
    ('{"format": "skillcomposer-skills", "version": 1, "macros": {}}', "must be a list"),
])
def test_bad_import_files_change_nothing_and_say_why(tmp_path, content, message):
    bad = tmp_path / "bad.json"
    bad.write_text(content)
    with filled(SkillLibrary()) as lib:
        lib.relearn()
        before = [m.name for m in lib.macros()]
        with pytest.raises(LibraryError, match=message):
            lib.import_(bad)
        assert [m.name for m in lib.macros()] == before


def test_import_checks_every_macro_before_adding_any(tmp_path):
    out = tmp_path / "skills.json"
    with filled(SkillLibrary()) as lib:
        lib.relearn()
        lib.export(out)
    data = json.loads(out.read_text())

    def broken(edit):
        d = json.loads(json.dumps(data))
        edit(d["macros"])
        return d

    def set_in(path, value):
        def edit(macros):
            target = macros
            for step in path[:-1]:
                target = target[step]
            target[path[-1]] = value
        return edit

    cases = [
        (broken(set_in([1, "body", 0, "function"], "teleport")), "not a primitive"),
        (broken(set_in([1, "schema", "function", "name"], "grasp_object")), "primitive"),
        (broken(set_in([1, "body", 0, "args", "name"], {"$param": "ghost"})), "undeclared"),
        (broken(set_in([1, "body", 1, "args", "lift_height"], "high")), "not a number"),
        (broken(lambda macros: macros.append(macros[0])), "twice"),
    ]
    for i, (payload, message) in enumerate(cases):
        path = tmp_path / f"bad{i}.json"
        path.write_text(json.dumps(payload))
        with SkillLibrary() as fresh:
            with pytest.raises(LibraryError, match=message):
                fresh.import_(path)
            assert fresh.macros() == []


def test_import_refuses_a_name_taken_by_a_different_body(tmp_path):
    out = tmp_path / "skills.json"
    with filled(SkillLibrary()) as lib:
        lib.relearn()
        lib.export(out)
    data = json.loads(out.read_text())
    with filled(SkillLibrary()) as lib:
        lib.relearn()
        taken = lib.macros()[1].name
        data["macros"] = data["macros"][:1]
        data["macros"][0]["schema"]["function"]["name"] = taken
        out.write_text(json.dumps(data))
        with pytest.raises(LibraryError, match="taken"):
            lib.import_(out)


def test_relevant_returns_all_within_budget_and_the_best_matches_beyond():
    with filled(SkillLibrary()) as lib:
        lib.relearn()
        assert len(lib.relevant("anything")) == 2
        picked = lib.relevant("put the banana on the plate", RetrievalConfig(budget=1))
        assert [m.name for m in picked] == ["place_object_on_plate"]
        assert lib.relevant("x", RetrievalConfig(budget=0)) == []


def test_relearning_after_a_few_new_programs_replays_the_last_runs_macros():
    from skillcomposer.skills import incremental

    lib = SkillLibrary(None)
    objs = ["Cube1", "Cube2", "Cube3", "Apple", "Peach", "Can", "Fork", "Spoon", "Cup", "Bowl", "Ham", "Bread"]
    for i, obj in enumerate(objs[:11]):
        lib.add_accepted(f"put the {obj.lower()} on the plate {i}", [
            Call("grasp_object", {"name": obj}), Call("move_to_object", {"name": "Plate", "offset_z": 0.1 + i / 100}),
            Call("release_object", {})])
    first = lib.relearn(mode="sequence")
    assert not first.incremental and first.names
    lib.add_accepted("put the bread on the plate", [
        Call("grasp_object", {"name": "Bread"}), Call("move_to_object", {"name": "Plate", "offset_z": 0.2}),
        Call("release_object", {})])
    second = lib.relearn(mode="sequence")  # 12 programs <= 11 * 1.1: replayed, not searched
    assert second.incremental and second.names == first.names
    assert any(len(p) == 1 for p in second.result.programs[-1:])  # the new program is rewritten with the macro
    scratch = incremental.replay(incremental.Memo.from_json(
        lib._query("SELECT value FROM meta WHERE key = 'learn_memo'")[0][0]),
        [e.program for e in lib.corpus()], lib.primitives)
    assert scratch.ratio == second.result.ratio
    for _ in range(2):
        lib.add_accepted("put the cup on the plate", [
            Call("grasp_object", {"name": "Cup"}), Call("move_to_object", {"name": "Plate", "offset_z": 0.1}),
            Call("release_object", {})])
    assert not lib.relearn(mode="sequence").incremental  # grown by more than the refresh fraction: full run
