"""`bench --backend ray`: the same sequences as Ray tasks on a local Ray instance give the same episodes (successes,
programs, attempts), traces and resume records as the process pool (`--jobs 2`). Real session, world and offline
planner; a 2-prompt smoke plan, one prompt per scene, so each backend runs two sequences side by side."""

from __future__ import annotations

import json

import pytest

from skillcomposer.bench.backends import BackendConfig, RayBackend, _ray_sequence, make_backend
from skillcomposer.bench.episodes import EpisodeLog
from skillcomposer.cli import main

ray = pytest.importorskip("ray", reason="the cluster extra (ray) is not installed")

SMOKE = ["bench", "--llm", "offline", "--variants", "full", "--scenes", "objects,feeding", "--prompts", "4,21",
         "--no-progress"]


@pytest.fixture
def local_ray():
    # Started here, cheaply, so the backend joins it instead of starting its own (and leaves it to us to stop).
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        yield
    finally:
        ray.shutdown()
    assert not ray.is_initialized()


def _episodes(out):
    rows = {}
    for e in EpisodeLog(out / "episodes.jsonl").load():
        trace = json.loads((out / e.trace).read_text())
        rows[e.key] = {"success": e.success, "reason": e.reason, "accepted": e.accepted, "attempts": e.attempts,
                       "program": trace["turn"].get("program"), "final": trace["turn"].get("world")}
    return rows


def test_ray_backend_records_the_same_episodes_as_the_process_pool(tmp_path, capsys, local_ray):
    pool_out, ray_out = tmp_path / "pool", tmp_path / "ray"
    assert main(SMOKE + ["--jobs", "2", "--out", str(pool_out)]) == 0
    assert main(SMOKE + ["--backend", "ray", "--jobs", "2", "--out", str(ray_out)]) == 0
    assert "2 episodes run" in capsys.readouterr().err
    pool, by_ray = _episodes(pool_out), _episodes(ray_out)
    assert sorted(by_ray) == sorted(pool) == [("full", "feeding", 1, 21), ("full", "objects", 1, 4)]
    for key in pool:
        assert by_ray[key]["program"], f"{key}: no accepted program"
        assert by_ray[key] == pool[key], key
    # Same side files as the pool's: a table, and each sequence's library snapshot for --resume.
    assert "| SkillComposer |" in (ray_out / "table.md").read_text()
    assert sorted(p.name for p in (ray_out / "libraries").glob("*.after*.db")) == \
        sorted(p.name for p in (pool_out / "libraries").glob("*.after*.db"))
    assert sorted(p.name for p in ray_out.iterdir()) == sorted(p.name for p in pool_out.iterdir())
    record = json.loads((ray_out / "runs.jsonl").read_text().splitlines()[-1])
    assert record["backend"] == "ray" and record["recorded"] == 2

    # Resuming the finished run through Ray runs nothing and records nothing twice.
    assert main(SMOKE + ["--backend", "ray", "--out", str(ray_out), "--resume"]) == 0
    assert "0 episodes run, 2 skipped as done" in capsys.readouterr().err
    assert len(EpisodeLog(ray_out / "episodes.jsonl").load()) == 2


def test_backend_config_refuses_bad_combinations(tmp_path, capsys):
    assert isinstance(make_backend(BackendConfig(kind="ray", jobs=2)), RayBackend)
    with pytest.raises(ValueError, match="unknown bench backend 'dask'"):
        BackendConfig(kind="dask")
    assert main(SMOKE + ["--ray-address", "auto", "--out", str(tmp_path / "x")]) == 2
    assert "--ray-address needs --backend ray" in capsys.readouterr().err
    assert not (tmp_path / "x" / "episodes.jsonl").exists()


def test_a_ray_task_that_cannot_see_the_output_directory_says_so(tmp_path):
    from skillcomposer.bench.runner import BenchPlan, SequenceSpec

    plan = BenchPlan(out=tmp_path / "elsewhere", variants=("full",), scenes=("objects",), runs=1, prompt_ids=(4,))
    with pytest.raises(RuntimeError, match="cannot see --out .*filesystem every node mounts"):
        _ray_sequence(plan, SequenceSpec("full", "objects", 1), set(), None, None)
    assert not (tmp_path / "elsewhere").exists()
