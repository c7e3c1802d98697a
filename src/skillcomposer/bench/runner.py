"""Run the benchmark: one sequence per (variant, scene, run), the scene's prompts in order in one session, so
macro learning accumulates as in the paper; each sequence starts from a fresh, empty skill library.

Before every prompt the world (and the conversation) is reset to the scene's start, so each prompt is scored
from the same initial state; only the skill library carries over. Sequences run in parallel worker processes
or as Ray tasks (bench/backends.py).

Resuming: each episode is appended to episodes.jsonl only after its trace and a snapshot of the sequence's
library (as it stands after that episode) are on disk. `--resume` skips recorded episodes and continues a
half-done sequence from the snapshot of its last recorded episode, so learning state and records agree.
"""

from __future__ import annotations

import json
import os
import sqlite3
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path
from typing import Any, Protocol

from ..config import Config, load_config
from ..core.world import WorldLike
from ..program.schemas import load_primitives
from ..session import Session
from ..sim.trajectory import recording
from .episodes import Episode, EpisodeLog
from .suite import BenchPrompt, load_suite
from .tasks import score


@dataclass(frozen=True)
class SequenceSpec:
    variant: str
    scene: str
    run: int  # 1-based

    @property
    def name(self) -> str:
        return f"{self.variant.replace('+', '-')}_{self.scene}_run{self.run}"


@dataclass(frozen=True)
class BenchPlan:
    out: Path
    variants: tuple[str, ...]
    scenes: tuple[str, ...]
    runs: int
    flags: dict[str, Any] = field(default_factory=dict)  # config flags (config.load_config's names)
    config_path: str | None = None
    prompt_ids: tuple[int, ...] | None = None  # a subset, for smoke runs; None: all of each scene's prompts
    single_shot_baselines: bool = False  # evaluator-off variants get one attempt and no dry run, as in the paper

    def sequences(self) -> list[SequenceSpec]:
        return [SequenceSpec(v, s, r) for r in range(1, self.runs + 1) for v in self.variants for s in self.scenes]

    def prompts(self, scene: str) -> list[BenchPrompt]:
        ps = load_suite().for_scene(scene)
        return [p for p in ps if self.prompt_ids is None or p.id in self.prompt_ids]


# ------------------------------------------------------------------------------------------ one sequence


class BenchTurn(Protocol):
    """What the runner reads of a turn: session.TurnResult."""

    trace: list[Any]  # the attempts, each with to_json()
    notes: list[str]
    failed_step: int | None

    def to_json(self) -> dict[str, Any]: ...  # the `run --json` line


class BenchLibrary(Protocol):
    def macros(self) -> list[Any]: ...

    def close(self) -> None: ...


class BenchSession(Protocol):
    """What the runner drives: session.Session, or the replay's Session over seed programs."""

    label: str
    world: WorldLike
    library: BenchLibrary | None

    def reset(self) -> None: ...

    def handle(self, prompt: str) -> BenchTurn: ...


SessionFactory = Callable[[Config], BenchSession]


def default_session_factory(config: Config) -> BenchSession:
    return Session(config)


def make_config(plan: BenchPlan, spec: SequenceSpec, db_path: Path) -> Config:
    flags = dict(plan.flags)
    flags.update(variant=spec.variant, scene=spec.scene, seed=spec.run - 1, db=str(db_path))
    cfg = load_config(flags, config_path=plan.config_path)
    if plan.single_shot_baselines and not cfg.loop.evaluator:
        cfg = replace(cfg, loop=replace(cfg.loop, max_attempts=1, dry_run=False))
    return cfg


def run_sequence(plan: BenchPlan, spec: SequenceSpec, done: set[int], report: Callable[[dict], None] | None = None,
                 factory: SessionFactory = default_session_factory) -> int:
    """Run the sequence's prompts not in `done` (ids); returns how many episodes it recorded."""
    out = plan.out
    log = EpisodeLog(out / "episodes.jsonl")
    lib_dir = out / "libraries"
    lib_dir.mkdir(parents=True, exist_ok=True)
    live = lib_dir / f"{spec.name}.db"
    prompts = plan.prompts(spec.scene)
    last_done = max((p.id for p in prompts if p.id in done), default=None)
    _prepare_library(live, lib_dir / f"{spec.name}.after{last_done}.db" if last_done is not None else None)
    session = factory(make_config(plan, spec, live))
    recorded = 0
    for p in prompts:
        if p.id in done:
            continue
        episode, trace = run_episode(session, spec, p)
        trace_rel = Path("traces") / spec.name / f"p{p.id:02d}.json"
        episode.trace = str(trace_rel)
        _write_json_atomic(out / trace_rel, trace)
        _snapshot(session, live, lib_dir / f"{spec.name}.after{p.id}.db")
        log.append(episode)
        _drop_old_snapshots(lib_dir, spec.name, keep=p.id)
        recorded += 1
        if report is not None:
            report({"sequence": spec.name, "prompt_id": p.id, "success": episode.success})
    _close(session)
    return recorded


def run_episode(session: BenchSession, spec: SequenceSpec, p: BenchPrompt) -> tuple[Episode, dict[str, Any]]:
    session.reset()
    world = session.world
    s0, info = world.state(), world.get_info()
    before = _macro_count(session)
    t0, c0 = time.perf_counter(), time.process_time()
    with recording(world) as rec:  # the world as it runs, for "at some time" questions
        result = session.handle(p.text)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    turn = result.to_json()
    s1 = turn.get("world") or world.state()
    samples = list(rec.samples)
    verdict = score(p.id, s0, s1, info, samples)
    attempts = [a.to_json() for a in result.trace]
    # Program length is that of the final program; when none was accepted, the last one written (as the seed's
    # CSVs log what the model wrote whether or not it worked). It does not run either way.
    program, program_from = turn.get("program"), "accepted"
    if program is None:
        last = next((a.get("program") for a in reversed(attempts) if a.get("program")), None)
        program, program_from = (last, "last attempt") if last else ([], "none")
    program = [c for c in program if isinstance(c, dict)]
    macro_calls = sum(1 for c in program if c.get("function") not in _primitive_names())
    timings = turn.get("timings") or {}
    llm_s = float(timings.get("llm_wait_s", 0.0) or 0.0)
    # The paper's runtime: the time to an accepted program (all generate-test iterations), not execution.
    runtime = float(timings.get("to_accept_s", timings.get("total_s", wall)) or 0.0)
    tokens = _tokens(turn)
    episode = Episode(
        variant=spec.variant, scene=spec.scene, run=spec.run, prompt_id=p.id, prompt=p.text, category=p.category,
        # The world decides: a rejected program executes nothing, and doing nothing passes no prompt's check.
        success=bool(verdict), reason=verdict.why,
        accepted=bool(turn.get("accepted")), attempts=int(turn.get("attempts") or 0),
        program_length=len(program), macro_calls=macro_calls, runtime_s=runtime, llm_s=min(llm_s, runtime),
        prompt_tokens=tokens[0], completion_tokens=tokens[1], macros_available=before,
        macros_after=_macro_count(session), error=turn.get("error"), llm=session.label,
        # This process's CPU time for the turn: with other load on the machine, wall time overstates our cost.
        extra={**{k: round(float(v), 4) for k, v in timings.items() if isinstance(v, (int, float))},
               "cpu_s": round(cpu, 4), "wall_s": round(wall, 4), "program_from": program_from,
               "trajectory_samples": len(samples), "replayed": bool(turn.get("replayed")),
               # Feeding: the world's care-recipient monitor over this turn's real execution (max tool speed
               # near the head, contacts with the person); the world resets it with the scene.
               **({"safety": dict(session.world.safety)} if session.world.safety else {})},
    )
    trace = {"episode": episode.to_json(), "check": {"ok": verdict.ok, "why": verdict.why},
             "initial_state": s0, "initial_info": info, "turn": turn, "trajectory": samples, "attempts": attempts,
             "notes": list(result.notes), "failed_step": result.failed_step}
    return episode, trace


# ------------------------------------------------------------------------------------------ session readings


@lru_cache(maxsize=1)
def _primitive_names() -> frozenset[str]:
    return frozenset(s.name for s in load_primitives())


def _macros(session: BenchSession) -> list[Any]:
    lib = session.library
    if lib is None:
        return []
    try:
        return list(lib.macros())
    except Exception:  # noqa: BLE001 -- a library that cannot list its macros counts none; the episode records
        return []


def _macro_count(session: BenchSession) -> int:
    return len(_macros(session))


def _tokens(turn: dict[str, Any]) -> tuple[int, int]:
    t = turn.get("tokens") or {}
    if not isinstance(t, dict):
        return 0, 0
    return int(t.get("prompt", 0) or 0), int(t.get("completion", 0) or 0)


def _close(session: BenchSession) -> None:
    if session.library is not None:
        session.library.close()


# ------------------------------------------------------------------------------------------ files


def _write_json_atomic(path: Path, obj: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    # Compact: a trace holds every trajectory sample, and pretty-printing it cost 4x the time of writing it.
    tmp.write_text(json.dumps(obj, ensure_ascii=False, separators=(",", ":"), default=str), encoding="utf-8")
    os.replace(tmp, path)


def _prepare_library(live: Path, snapshot: Path | None) -> None:
    """Start the sequence's library: empty for a new sequence, the last recorded episode's snapshot on resume."""
    for suffix in ("", "-wal", "-shm"):
        Path(str(live) + suffix).unlink(missing_ok=True)
    if snapshot is None:
        return
    if not snapshot.exists():
        raise FileNotFoundError(f"cannot resume {live.stem}: its library snapshot {snapshot} is missing")
    _sqlite_copy(snapshot, live)


def _snapshot(session, live: Path, dest: Path) -> None:
    """Copy the live library to `dest` atomically (SQLite's backup API: consistent even with a WAL pending).
    A library that keeps no file leaves an empty snapshot: resuming then starts from an empty library."""
    tmp = dest.with_name(dest.name + ".tmp")
    tmp.unlink(missing_ok=True)
    if live.exists():
        _sqlite_copy(live, tmp)
    else:
        tmp.write_bytes(b"")
    os.replace(tmp, dest)


def _sqlite_copy(src: Path, dest: Path) -> None:
    if src.stat().st_size == 0:
        dest.write_bytes(b"")
        return
    a, b = sqlite3.connect(src), sqlite3.connect(dest)
    try:
        a.backup(b)
    finally:
        a.close()
        b.close()


def _drop_old_snapshots(lib_dir: Path, name: str, keep: int) -> None:
    for f in lib_dir.glob(f"{name}.after*.db"):
        if f.name != f"{name}.after{keep}.db":
            f.unlink(missing_ok=True)


# ------------------------------------------------------------------------------------------ the whole plan


def run_plan(plan: BenchPlan, jobs: int = 1, resume: bool = False, on_episode: Callable[[dict], None] | None = None,
             factory: SessionFactory = default_session_factory, backend=None) -> dict[str, Any]:
    """Run every sequence of the plan (skipping recorded episodes on resume); returns counts and wall time.
    `backend` (bench/backends.py) runs the sequences; None: a process pool of `jobs` workers."""
    from .backends import BackendConfig, make_backend

    log = EpisodeLog(plan.out / "episodes.jsonl")
    if log.path.exists() and not resume:
        raise FileExistsError(f"{plan.out} already holds episodes.jsonl: pass --resume to continue it, or choose "
                              f"another --out")
    plan.out.mkdir(parents=True, exist_ok=True)
    done = log.done()
    todo: list[tuple[SequenceSpec, set[int]]] = []
    skipped = 0
    for spec in plan.sequences():
        ids = {p.id for p in plan.prompts(spec.scene)}
        have = {k[3] for k in done if k[:3] == (spec.variant, spec.scene, spec.run)} & ids
        skipped += len(have)
        if have != ids:
            todo.append((spec, have))
    backend = backend or make_backend(BackendConfig(jobs=jobs))
    t0 = time.perf_counter()
    recorded = backend.run(plan, todo, on_episode, factory)
    return {"recorded": recorded, "skipped": skipped, "sequences": len(todo), "wall_s": time.perf_counter() - t0}
