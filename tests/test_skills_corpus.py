"""Reading corpora: JSON lines and the seed's run CSVs, with every unreadable record reported."""

import json
from pathlib import Path

import pytest

from skillcomposer.program.model import Call
from skillcomposer.skills.corpus import read_corpus, read_many

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"


def test_jsonl_reads_programs_and_reports_bad_lines(tmp_path):
    path = tmp_path / "c.jsonl"
    path.write_text("\n".join([
        json.dumps({"prompt": "grab", "program": [{"function": "grasp_object", "args": {"name": "Cube1"}}]}),
        "",
        "{broken",
        json.dumps({"prompt": 3, "program": []}),
        json.dumps({"prompt": "x"}),
        json.dumps({"prompt": "y", "program": "prose only"}),
    ]))
    c = read_corpus(path)
    assert [e.program for e in c.entries] == [[Call("grasp_object", {"name": "Cube1"})]]
    assert c.entries[0].prompt == "grab" and c.entries[0].source.endswith(":1")
    assert len(c.problems) == 4
    assert any(":3: not JSON" in p for p in c.problems) and any("'prompt' must be a string" in p for p in c.problems)


def test_csv_cells_with_one_call_per_line(tmp_path):
    path = tmp_path / "run.csv"
    code = '{"function": "grasp_object", "args": {"name": "Cube3"}}\n{"function": "release_object", "args": {}}'
    path.write_text('prompt,code\n"Grab it","' + code.replace('"', '""') + '"\nEmpty,\n')
    c = read_corpus(path)
    assert [len(e.program) for e in c.entries] == [2]
    assert c.problems == [f"{path}:row 3: empty code cell"]
    (tmp_path / "nocode.csv").write_text("a,b\n1,2\n")
    assert "no 'code' column" in read_corpus(tmp_path / "nocode.csv").problems[0]


def test_the_seed_runs_read():
    if not REFERENCE.is_dir():
        pytest.skip(f"reference data not found at {REFERENCE}")
    files = sorted((REFERENCE / "runs" / "none_objects").glob("eval_*.csv"))
    c = read_many(files)
    assert len(c.entries) > 80 and c.problems
    assert all(call.function for e in c.entries for call in e.program)
