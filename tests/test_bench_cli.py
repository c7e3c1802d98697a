"""`skillcomposer bench` end to end: the real session, world and offline planner, a small plan, two worker
processes; then resuming the finished run does nothing, and --compare-reference reads the seed's runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from skillcomposer.bench.episodes import EpisodeLog
from skillcomposer.cli import main

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"


def test_small_offline_bench_run_end_to_end(tmp_path, capsys):
    out = tmp_path / "b"
    args = ["bench", "--llm", "offline", "--variants", "coder,full", "--scenes", "objects", "--prompts", "4",
            "--jobs", "2", "--out", str(out), "--no-progress"]
    assert main(args) == 0
    eps = EpisodeLog(out / "episodes.jsonl").load()
    assert sorted((e.variant, e.prompt_id) for e in eps) == [("coder", 4), ("full", 4)]
    for e in eps:
        assert e.llm == "offline planner" and e.attempts >= 1 and e.runtime_s > 0 and e.reason
        trace = json.loads((out / e.trace).read_text())
        assert trace["turn"]["prompt"] == e.prompt and trace["initial_state"]["objects"]
    table = (out / "table.md").read_text()
    assert "| Object Manipulation | *Grab a yellow fruit* | Coder |" in table
    assert (out / "macros.png").stat().st_size > 0
    err = capsys.readouterr().err
    assert "2 episodes run" in err

    assert main(args + ["--resume"]) == 0
    assert len(EpisodeLog(out / "episodes.jsonl").load()) == 2
    assert "0 episodes run, 2 skipped as done" in capsys.readouterr().err


def test_bench_refuses_bad_lists_with_a_message(tmp_path, capsys):
    assert main(["bench", "--variants", "coder,gpt5", "--out", str(tmp_path)]) == 2
    assert "unknown gpt5" in capsys.readouterr().err
    assert main(["bench", "--prompts", "0,41", "--out", str(tmp_path)]) == 2
    assert "unknown prompt ids [0, 41]" in capsys.readouterr().err
    assert not (tmp_path / "episodes.jsonl").exists()


def test_compare_reference_prints_the_seed_table(capsys, tmp_path):
    if not (REFERENCE / "runs").is_dir():
        pytest.skip(f"the seed's reference data is not at {REFERENCE}")
    assert main(["bench", "--compare-reference", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "| Goal Planning | *Stack all the cubes* | Coder | 1.72 ± 2.06 |" in out
    assert "|  |  | Coder + Eval | 13.07 ± 11.21 |" in out


def test_compare_reference_skips_clearly_without_the_data(capsys, tmp_path):
    assert main(["bench", "--compare-reference", "--reference", str(tmp_path / "nowhere")]) == 0
    assert "skipped: the seed's reference runs are not at" in capsys.readouterr().err
