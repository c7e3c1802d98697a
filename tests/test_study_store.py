"""The study store: real SQLite in WAL mode; a task's clock starts at its first prompt; records survive reopening."""

from __future__ import annotations

import sqlite3

import pytest

from skillcomposer.study.store import StudyStore


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_task_lifecycle_and_reopen(tmp_path):
    clock = FakeClock()
    st = StudyStore(tmp_path / "d" / "study.db", clock=clock)
    assert st.join("P1", "s", ["a", "b"]) == ["a", "b"]
    assert st.join("P1", "s", ["b", "a"]) == ["a", "b"]  # a returning participant keeps the first order
    row = st.open_task("P1", "a", 1, "peach", False, "feeding", 24)
    clock.now = 110.0
    st.mark_started(row)
    clock.now = 115.0
    st.add_prompt(row, "Put the peach on the plate", [{"function": "f", "args": {}}], None, True, True, None, "ok")
    clock.now = 130.0
    st.add_prompt(row, "again", None, None, False, False, "no program", None)
    clock.now = 140.0
    st.close_task(row, "done", True, "Peach rests on Plate", True)
    st.close_task(row, "gave_up", False, "late", False)  # a second close changes nothing
    st.save_answers("P1", "a", {"sus1": 4, "easy": 6})
    st.close()

    again = StudyStore(tmp_path / "d" / "study.db")
    (t,) = again.tasks("P1")
    assert (t["opened"], t["started"], t["ended"], t["ending"], t["n_prompts"], t["success"]) == (
        100.0, 110.0, 140.0, "done", 2, 1)
    ps = again.prompts(row)
    assert [p["prompt"] for p in ps] == ["Put the peach on the plate", "again"] and ps[1]["error"] == "no program"
    assert {a["item"]: a["value"] for a in again.answers("P1")} == {"sus1": 4, "easy": 6}
    assert again.participants()[0]["conditions"] == ["a", "b"]
    again.close()
    mode = sqlite3.connect(tmp_path / "d" / "study.db").execute("PRAGMA journal_mode").fetchone()[0]
    assert mode == "wal"


def test_first_prompt_starts_the_clock_when_not_marked(tmp_path):
    clock = FakeClock()
    st = StudyStore(tmp_path / "study.db", clock=clock)
    row = st.open_task("P1", "a", 1, "t", False, "feeding", None)
    clock.now = 105.0
    st.add_prompt(row, "x", None, None, False, False, None, None)
    assert st.tasks()[0]["started"] == 105.0


def test_bad_ending_is_refused(tmp_path):
    st = StudyStore(tmp_path / "study.db")
    row = st.open_task("P1", "a", 1, "t", False, "feeding", None)
    with pytest.raises(ValueError, match="ending"):
        st.close_task(row, "finished", None, None, True)
    assert st.tasks()[0]["ended"] is None
