"""episodes.jsonl: round trip, concurrent appends from several processes, crash-cut tails, damaged lines."""

from __future__ import annotations

import multiprocessing as mp

import pytest

from skillcomposer.bench.episodes import Episode, EpisodeLog


def ep(pid=1, run=1, variant="full", **kw):
    base = dict(variant=variant, scene="objects", run=run, prompt_id=pid, prompt=f"p{pid}", category="C",
                success=True, reason="ok", accepted=True, attempts=1, program_length=2, macro_calls=1,
                runtime_s=1.5, llm_s=0.5)
    base.update(kw)
    return Episode(**base)


def test_round_trip_and_derived_fields(tmp_path):
    log = EpisodeLog(tmp_path / "e.jsonl")
    log.append(ep(1))
    log.append(ep(2, program_length=0, macro_calls=0))
    a, b = log.load()
    assert a == ep(1) and a.own_s == 1.0 and a.macro_usage_pct == 50.0
    assert b.macro_usage_pct is None  # an empty program has no macro share
    assert log.done() == {("full", "objects", 1, 1), ("full", "objects", 1, 2)}


def _writer(path, worker, n):
    log = EpisodeLog(path)
    for i in range(n):
        log.append(ep(i, run=worker, reason="x" * 3000))  # long lines: more than one page each


def test_appends_from_several_processes_never_interleave(tmp_path):
    path = tmp_path / "e.jsonl"
    ctx = mp.get_context("spawn")
    procs = [ctx.Process(target=_writer, args=(path, w, 40)) for w in range(1, 4)]
    for p in procs:
        p.start()
    for p in procs:
        p.join()
    eps = EpisodeLog(path).load()
    assert len(eps) == 120 and len({e.key for e in eps}) == 120


def test_a_line_cut_by_a_crash_is_ignored_but_a_damaged_middle_line_is_an_error(tmp_path):
    path = tmp_path / "e.jsonl"
    log = EpisodeLog(path)
    log.append(ep(1))
    with path.open("ab") as fh:
        fh.write(b'{"variant": "full", "sce')
    assert [e.prompt_id for e in log.load()] == [1]
    with path.open("ab") as fh:
        fh.write(b"\n")
    log.append(ep(2))
    with pytest.raises(ValueError, match=r"e.jsonl:2: not an episode record"):
        log.load()


def test_missing_fields_are_named(tmp_path):
    with pytest.raises(ValueError, match="missing fields: .*success"):
        Episode.from_json({"variant": "full", "scene": "objects", "run": 1, "prompt_id": 1})
