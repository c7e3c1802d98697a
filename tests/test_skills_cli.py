"""`skillcomposer skills ...` through its main(argv)."""

import json
from pathlib import Path

import pytest

from skillcomposer.skills.cli import main

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"


def pp(obj, dest):
    return [{"function": "move_to_object", "args": {"name": obj}}, {"function": "grasp_object", "args": {"name": obj}},
            {"function": "move_to_object", "args": {"name": dest}}, {"function": "release_object", "args": {}}]


@pytest.fixture
def corpus_file(tmp_path):
    path = tmp_path / "corpus.jsonl"
    lines = [{"prompt": f"put {o} on {d}", "program": pp(o, d)}
             for o, d in [("Cube1", "Plate"), ("Cube2", "Bowl"), ("Banana1", "Plate"), ("Cube3", "Plate")]]
    path.write_text("\n".join(json.dumps(x) for x in lines) + "\nnot json\n")
    return path


def test_learn_json_reports_sizes_and_macros(corpus_file, capsys):
    assert main(["learn", "--corpus", str(corpus_file), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["corpus"]["read"] == 4 and len(out["corpus"]["unreadable"]) == 1
    assert out["corpus"]["calls_before"] == 16 and out["corpus"]["calls_after"] == 4
    names = [m["name"] for m in out["macros"]]
    assert names == ["pick_and_place_object", "place_object_on_plate"]
    assert out["macros"][1]["uses"] == 3 and out["ratio"] > 2 and out["written_ratio"] > 1
    assert out["macros"][0]["body"][0] == {"function": "move_to_object",
                                          "args": {"name": {"$param": "name"}, "offset_x": 0.0, "offset_y": 0.0,
                                                   "offset_z": 0.1, "duration": 2.0}}


def test_learn_with_db_then_list_show_export_delete_import(corpus_file, tmp_path, capsys):
    db = str(tmp_path / "lib.db")
    assert main(["--db", db, "learn", "--corpus", str(corpus_file), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "library corpus 0 -> 4 programs" in text and "place_object_on_plate(name)  uses: 3" in text
    assert "grasp_object(name=<name>, lift_height=0.15)" in text
    assert main(["--db", db, "list"]) == 0
    assert "2 skills; 4 programs in the corpus." in capsys.readouterr().out
    assert main(["--db", db, "show", "place_object_on_plate"]) == 0
    shown = capsys.readouterr().out
    assert "- name (string, required)" in shown and "history: created" in shown
    assert main(["--db", db, "show", "nope"]) == 1
    assert "no skill called 'nope'" in capsys.readouterr().err
    exported = tmp_path / "skills.json"
    assert main(["--db", db, "export", str(exported)]) == 0
    assert main(["--db", db, "delete", "place_object_on_plate"]) == 0
    assert "relearning will not bring it back" in capsys.readouterr().out
    assert main(["--db", db, "list", "--json"]) == 0
    assert [m["name"] for m in json.loads(capsys.readouterr().out)] == ["pick_and_place_object"]
    other = str(tmp_path / "other.db")
    assert main(["--db", other, "import", str(exported)]) == 0
    assert "Imported 2 skills" in capsys.readouterr().out


def test_bad_usage_and_bad_files(tmp_path, capsys):
    assert main(["list"]) == 2
    assert "give --db" in capsys.readouterr().err
    assert main(["--db", str(tmp_path / "missing.db"), "list"]) == 2
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    assert main(["--db", str(tmp_path / "x.db"), "import", str(bad)]) == 1
    assert "nothing imported: not a skills file" in capsys.readouterr().err
    assert main(["learn", "--corpus", str(tmp_path / "none.jsonl")]) == 2
    assert main(["learn", "--corpus", str(bad), "--schemas", str(tmp_path / "none.json")]) == 2
    assert main([]) == 2


def test_learn_on_a_seed_csv_with_the_seed_schemas(capsys):
    if not REFERENCE.is_dir():
        pytest.skip(f"reference data not found at {REFERENCE}")
    csv = REFERENCE / "runs" / "eval_feeding" / "eval_20260618_052346.csv"
    assert main(["learn", "--corpus", str(csv), "--schemas", str(REFERENCE / "primitive_schemas.json"),
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["corpus"]["read"] >= 15 and out["macros"]
    assert out["corpus"]["calls_after"] < out["corpus"]["calls_before"]


def test_register_adds_the_skills_command():
    import argparse

    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    from skillcomposer.skills.cli import register

    register(sub)
    args = parser.parse_args(["skills", "--db", "x.db", "show", "foo"])
    assert args.command == "skills" and args.name == "foo" and callable(args.func)


def test_a_file_that_is_not_a_library_is_refused_cleanly(tmp_path, capsys):
    bad = tmp_path / "notes.db"
    bad.write_text("hello")
    assert main(["--db", str(bad), "list"]) == 2
    assert main(["--db", str(bad), "import", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "not a usable skill library" in err and "Traceback" not in err
    assert bad.read_text() == "hello"


def test_programs_the_schemas_refuse_are_reported_and_never_stored(corpus_file, tmp_path, capsys):
    bad = [{"prompt": "fly", "program": [{"function": "fly", "args": {}}]},
           {"prompt": "odd", "program": [{"function": "grasp_object", "args": {"name": "Cube1", "bogus": 1}}]}]
    with corpus_file.open("a") as fh:
        fh.write("".join(json.dumps(x) + "\n" for x in bad))
    db = str(tmp_path / "lib.db")
    assert main(["--db", db, "learn", "--corpus", str(corpus_file), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["corpus"]["read"] == 4 and out["corpus"]["programs_after"] == 4
    unreadable = " ".join(out["corpus"]["unreadable"])
    assert "fly" in unreadable and "bogus" in unreadable
    from skillcomposer.skills.store import LibraryStore

    with LibraryStore(db) as store:
        kept = store.corpus()
    assert len(kept) == 4 and {c.function for e in kept for c in e.program} <= {"move_to_object", "grasp_object",
                                                                                 "release_object"}
    assert all("bogus" not in c.args for e in kept for c in e.program)


def test_a_corpus_with_nothing_usable_is_an_error_and_stores_nothing(tmp_path, capsys):
    binary = tmp_path / "corpus.jsonl"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00garbage")
    db = tmp_path / "lib.db"
    assert main(["--db", str(db), "learn", "--corpus", str(binary)]) == 2
    err = capsys.readouterr().err
    assert "nothing to learn from" in err and "not UTF-8 text" in err and "Traceback" not in err
    prose = tmp_path / "notes.jsonl"
    prose.write_text("just some words\n{\"program\": [{\"function\": \"fly\", \"args\": {}}]}\n")
    assert main(["--db", str(db), "learn", "--corpus", str(prose)]) == 2
    assert "nothing to learn from" in capsys.readouterr().err
    assert not db.exists()  # refused before the library file is opened


def test_an_imported_macro_without_a_schema_says_what_is_missing(tmp_path, capsys):
    from skillcomposer.skills.exchange import EXPORT_FORMAT, SCHEMA_VERSION

    f = tmp_path / "skills.json"
    body = [{"function": "grasp_object", "args": {"name": "Cube1"}}]
    f.write_text(json.dumps({"format": EXPORT_FORMAT, "version": SCHEMA_VERSION, "macros": [{"body": body}]}))
    assert main(["--db", str(tmp_path / "x.db"), "import", str(f)]) == 1
    err = capsys.readouterr().err
    assert "macro 1" in err and '"schema" object' in err and "'schema'" not in err
