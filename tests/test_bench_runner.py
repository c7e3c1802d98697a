"""The runner with a fake session (named so): sequences, episode fields, traces, and resuming after a crash.

The fake session's world answers with states of the real Objects scene (its start, and the green cube held, built
by placing it in the real model: tests/bench_stage.py)."""

from __future__ import annotations

import json
import sqlite3
from functools import lru_cache

import pytest
from bench_stage import Stage

from skillcomposer.bench.episodes import EpisodeLog
from skillcomposer.bench.runner import BenchPlan, run_plan


class FakeLibrary:
    """Counts accepted programs in a real SQLite file at the session's db path (so snapshots have content)."""

    def __init__(self, path):
        self.db = sqlite3.connect(path)
        self.db.execute("create table if not exists corpus (prompt text)")
        self.db.commit()

    def add(self, prompt):
        self.db.execute("insert into corpus values (?)", (prompt,))
        self.db.commit()

    def macros(self):
        n = self.db.execute("select count(*) from corpus").fetchone()[0]
        return [type("M", (), {"name": f"macro_{i}"})() for i in range(n // 2)]  # one macro per two programs

    def close(self):
        self.db.close()


@lru_cache(maxsize=1)
def real_states():
    from skillcomposer.sim.world import World

    st = Stage(World("objects"))
    return st.s0, st.info, st.hold("Cube3").end()


class FakeWorld:
    def __init__(self):
        self.s0, self.info, self.green_held = real_states()
        self.s = self.s0
        self.safety = {}

    def reset(self):
        self.s = self.s0

    def state(self):
        return self.s

    def get_info(self):
        return self.info


class FakeSession:
    """Grabs the green cube for every prompt; prompt 2 is 'answered' with a macro call. Can crash on cue."""

    crash_at: int | None = None
    handled: list[str] = []

    def __init__(self, config):
        self.config = config
        self.world = FakeWorld()
        self.library = FakeLibrary(config.db_path)
        self.label = "fake session"

    def reset(self):
        self.world.reset()

    def handle(self, prompt):
        FakeSession.handled.append(prompt)
        if FakeSession.crash_at is not None and len(FakeSession.handled) == FakeSession.crash_at:
            raise KeyboardInterrupt("simulated crash")
        self.world.s = self.world.green_held
        program = [{"function": "move_to_object", "args": {"name": "Cube3"}},
                   {"function": "grasp_object", "args": {"name": "Cube3"}}]
        if prompt.startswith("Move 20cm"):
            program = [{"function": "pick_up_object", "args": {"name": "Cube3"}}]
        self.library.add(prompt)
        return _Done({"prompt": prompt, "accepted": True, "attempts": 2, "program": program, "expanded": program,
                "skills_used": [], "summary": "", "error": None,
                "timings": {"to_accept_s": 0.5, "llm_wait_s": 0.2, "total_s": 0.9},
                "tokens": {"prompt": 100, "completion": 20}, "world": self.world.s})


class _Done:
    """An accepted turn as the runner reads it (session.TurnResult's fields it uses)."""

    def __init__(self, line):
        self.line, self.trace, self.notes, self.failed_step = line, [], [], None

    def to_json(self):
        return self.line


@pytest.fixture(autouse=True)
def _fresh_fake():
    FakeSession.crash_at, FakeSession.handled = None, []
    yield


def plan(tmp_path, **kw):
    kw.setdefault("prompt_ids", (1, 2, 3, 4))
    return BenchPlan(out=tmp_path, variants=("coder", "full"), scenes=("objects",), runs=1, **kw)


def test_runs_each_sequence_in_order_and_records_every_episode(tmp_path):
    stats = run_plan(plan(tmp_path), factory=FakeSession)
    eps = EpisodeLog(tmp_path / "episodes.jsonl").load()
    assert stats["recorded"] == 8 and len(eps) == 8
    assert [e.prompt_id for e in eps if e.variant == "coder"] == [1, 2, 3, 4]
    e1 = next(e for e in eps if e.variant == "full" and e.prompt_id == 1)
    assert e1.success and "Cube3 is held" in e1.reason
    e3 = next(e for e in eps if e.variant == "full" and e.prompt_id == 3)
    assert not e3.success and "Cube2" in e3.reason  # grabbed the wrong cube for "medium-sized"
    e2 = next(e for e in eps if e.variant == "full" and e.prompt_id == 2)
    assert e2.macro_calls == 1 and e2.macro_usage_pct == 100.0
    assert (e1.runtime_s, e1.llm_s, e1.own_s, e1.attempts) == (0.5, 0.2, 0.3, 2)
    assert (e1.prompt_tokens, e1.completion_tokens) == (100, 20)
    assert [e.macros_after for e in eps if e.variant == "full"] == [0, 1, 1, 2]
    trace = json.loads((tmp_path / e1.trace).read_text())
    assert trace["check"]["ok"] and trace["turn"]["prompt"] == "Grab the green cube"
    assert trace["initial_state"]["objects"]["Cube3"]["held"] is False
    assert trace["trajectory"] == []  # the fake world does not step, so nothing was sampled in between


def test_refuses_to_overwrite_an_existing_run_without_resume(tmp_path):
    run_plan(plan(tmp_path, prompt_ids=(1,)), factory=FakeSession)
    before = (tmp_path / "episodes.jsonl").read_bytes()
    with pytest.raises(FileExistsError, match="--resume"):
        run_plan(plan(tmp_path, prompt_ids=(1,)), factory=FakeSession)
    assert (tmp_path / "episodes.jsonl").read_bytes() == before


def test_resume_skips_done_episodes_and_continues_the_library(tmp_path):
    FakeSession.crash_at = 3  # dies inside the coder sequence's third prompt
    with pytest.raises(KeyboardInterrupt):
        run_plan(plan(tmp_path), factory=FakeSession)
    done = EpisodeLog(tmp_path / "episodes.jsonl").load()
    assert [(e.variant, e.prompt_id) for e in done] == [("coder", 1), ("coder", 2)]

    FakeSession.crash_at, FakeSession.handled = None, []
    stats = run_plan(plan(tmp_path), resume=True, factory=FakeSession)
    assert stats["skipped"] == 2 and stats["recorded"] == 6
    assert FakeSession.handled[:2] == ["Grab the medium-sized cube", "Grab a yellow fruit"]
    eps = EpisodeLog(tmp_path / "episodes.jsonl").load()
    keys = [e.key for e in eps]
    assert len(keys) == len(set(keys)) == 8
    # The library came back from the snapshot after prompt 2 (two programs), not empty and not with the
    # crashed prompt's program in it: after prompts 3 and 4 it holds four programs -> two macros.
    coder = [e for e in eps if e.variant == "coder"]
    assert [e.macros_after for e in coder] == [0, 1, 1, 2]

    again = run_plan(plan(tmp_path), resume=True, factory=FakeSession)
    assert again["recorded"] == 0 and again["skipped"] == 8


def test_rescore_recomputes_verdicts_from_the_traces(tmp_path):
    from skillcomposer.bench.rescore import rescore

    run_plan(plan(tmp_path, prompt_ids=(1, 3)), factory=FakeSession)
    log = EpisodeLog(tmp_path / "episodes.jsonl")
    lines = [json.loads(x) for x in log.path.read_text().splitlines()]
    for d in lines:  # as if an older check had judged the other way
        d["success"], d["reason"] = not d["success"], "old verdict"
    log.path.write_text("".join(json.dumps(d) + "\n" for d in lines))
    n, changed = rescore(tmp_path)
    eps = log.load()
    assert (n, changed) == (4, 4)
    assert [(e.prompt_id, e.success) for e in eps if e.variant == "coder"] == [(1, True), (3, False)]
    assert all(e.reason != "old verdict" for e in eps)


class _Attempt:
    def __init__(self, program):
        self.program = program

    def to_json(self):
        return {"program": self.program}


class _Turn:
    """A rejected turn: no accepted program, two attempts in the trace."""

    def __init__(self, prompt, world):
        self.trace = [_Attempt([{"function": "grasp_object", "args": {"name": "Cube1"}}]),
                      _Attempt([{"function": "move_to_object", "args": {"name": "Cube1"}},
                                {"function": "grasp_object", "args": {"name": "Cube1"}}])]
        self.prompt, self.world = prompt, world
        self.notes, self.failed_step = [], None

    def to_json(self):
        return {"prompt": self.prompt, "accepted": False, "attempts": 2, "program": None, "expanded": None,
                "error": "no acceptable program after 2 tries", "timings": {"to_accept_s": 1.0},
                "tokens": {"prompt": 0, "completion": 0}, "world": self.world}


class RejectingSession(FakeSession):
    def handle(self, prompt):
        return _Turn(prompt, self.world.state())


def test_a_rejected_turn_counts_the_last_program_written_and_runs_nothing(tmp_path):
    run_plan(plan(tmp_path, prompt_ids=(1,)), factory=RejectingSession)
    e = EpisodeLog(tmp_path / "episodes.jsonl").load()[0]
    assert not e.accepted and not e.success and e.program_length == 2
    assert e.extra["program_from"] == "last attempt" and "no acceptable program" in e.error
    trace = json.loads((tmp_path / e.trace).read_text())
    assert len(trace["attempts"]) == 2
