"""A session: one world, the schema store (primitives + the library's macros), the skill library and the
conversation. The UI, the CLI and the benchmark all drive this; it holds no global state."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .agent.events import LoopEvent, OnEvent, no_events
from .agent.factory import make_roles
from .agent.loop import AttemptTrace, Checks, GenerateTestLoop, LoopOutcome, describe_failure
from .agent.summarizer import plain_summary
from .config import Config, ConfigError, check_scene
from .core.results import RunResult
from .core.roles import Roles, Turn, Usage
from .core.world import WorldLike
from .program.model import Call, program_to_json
from .program.schemas import SchemaStore
from .sim.tape import adopt
from .sim.world import World
from .skills.library import LibraryError, SkillLibrary

MAX_UNDO = 20


@dataclass
class TurnResult:
    prompt: str
    accepted: bool  # a program was accepted and ran to the end in the real world
    attempts: int
    program: list[Call] | None = None
    expanded: list[Call] | None = None
    skills_used: list[str] = field(default_factory=list)
    summary: str = ""
    error: str | None = None
    refusal: str | None = None
    timings: dict[str, float] = field(default_factory=dict)
    tokens: Usage = field(default_factory=Usage)
    world: dict[str, Any] = field(default_factory=dict)
    learned: list[str] = field(default_factory=list)  # macros new in the library after this turn
    trace: list[AttemptTrace] = field(default_factory=list)
    executed: bool = False  # something ran in the real world (possibly failing part-way)
    failed_step: int | None = None  # 0-based index into `expanded` of the real-world failure
    llm_error: bool = False
    notes: list[str] = field(default_factory=list)  # e.g. learning failed (the turn itself still counts)
    replayed: bool = False  # the real world adopted the dry run instead of simulating the program again

    def to_json(self) -> dict[str, Any]:
        """The `skillcomposer run --json` line (the contract in docs/ARCHITECTURE.md), plus tokens/learned."""
        return {
            "prompt": self.prompt,
            "accepted": self.accepted,
            "attempts": self.attempts,
            "program": program_to_json(self.program) if self.program is not None else None,
            "expanded": program_to_json(self.expanded) if self.expanded is not None else None,
            "skills_used": list(self.skills_used),
            "summary": self.summary,
            "error": self.error,
            "timings": {k: round(v, 4) for k, v in self.timings.items()},
            "tokens": self.tokens.to_json(),
            "learned": list(self.learned),
            "notes": list(self.notes),
            "replayed": self.replayed,
            "world": self.world,
        }


def _default_world(scene: str, seed: int) -> WorldLike:
    return World(scene, seed=seed)


def _default_library(config: Config) -> SkillLibrary:
    try:
        return SkillLibrary(config.db_path)
    except LibraryError as e:  # a foreign or damaged --db file: a configuration problem (exit 2), said in one line
        raise ConfigError(str(e)) from None


class Session:
    def __init__(self, config: Config, library: SkillLibrary | None = None, *, roles: Roles | None = None,
                 world: WorldLike | None = None, checks: Checks | None = None,
                 world_factory: Callable[[str, int], WorldLike] | None = None):
        self.config = config
        self.roles = roles if roles is not None else make_roles(config)  # a model that cannot load fails first
        self._world_factory = world_factory or _default_world
        self.world: WorldLike = world if world is not None else self._world_factory(config.scene, config.seed)
        self.scene = config.scene
        self.library = library if library is not None else _default_library(config)
        self.primitives = SchemaStore()
        self.history: list[Turn] = []
        self._undo: list[Any] = []
        self._checks = checks
        self.loop = GenerateTestLoop(self.roles, config.loop, checks)

    @property
    def label(self) -> str:
        return self.roles.coder.label

    @property
    def store(self) -> SchemaStore:
        """Primitives plus the library's macros; without learning the coder sees primitives only (the paper's
        Coder and Coder+Eval systems)."""
        if not self.config.loop.learning or self.library is None:
            return self.primitives.copy()
        return self.primitives.with_macros(self.library.macros())

    # ---- one prompt --------------------------------------------------------------------------------------

    def handle(self, prompt: str, on_event: OnEvent | None = None,
               on_step: Callable[[], None] | None = None) -> TurnResult:
        emit = on_event or no_events
        t0 = time.perf_counter()
        prompt = prompt.strip()
        if not prompt:
            res = TurnResult(prompt, False, 0, error="the prompt is empty: say what the robot should do")
            return self._finish(res, t0, None, emit)
        store = self.store
        out = self.loop.run(prompt, self.world, store, self.history, emit)
        t_accept = time.perf_counter()
        res = TurnResult(prompt, False, len(out.attempts), program=out.program, expanded=out.expanded,
                         refusal=out.refusal, error=out.error, trace=out.attempts, tokens=out.usage,
                         llm_error=out.llm_error, notes=list(out.notes))
        res.timings["to_accept_s"] = t_accept - t0
        if not out.accepted:
            res.summary = out.refusal or out.error or "no program was accepted"
            self.history.append(Turn(prompt, None, res.summary))
            return self._finish(res, t0, out, emit)

        res.skills_used = _macros_called(out.program, store)
        self._undo.append(self.world.snapshot())
        del self._undo[:-MAX_UNDO]
        emit(LoopEvent("executing", detail=f"{len(out.expanded)} primitive calls"))
        t_ex = time.perf_counter()
        run = self._adopt(out, on_step)
        res.replayed = run is not None
        if run is None:  # no dry run kept (--second-run, --no-dry-run, a repeated program): simulate it
            run = self.world.run(out.expanded, on_step=on_step)
        res.timings["execute_s"] = time.perf_counter() - t_ex
        res.executed = True
        outcome = _outcome(run, out.expanded)
        if not run.ok:
            res.failed_step = run.failed_index
            res.error = (f"the program failed in the real world at {describe_failure(run, out.expanded)}; "
                         "nothing was learned from it (undo restores the scene)")
        else:
            res.accepted = True
            if res.skills_used and self.library is not None:
                self._safe(res, "recording skill use", lambda: self.library.record_use(res.skills_used))
            if self.config.loop.learning and self.library is not None:
                res.learned = self._learn(prompt, out.expanded, res, emit)

        t_sum = time.perf_counter()
        res.summary = self._summarize(prompt, out.program, outcome)
        res.timings["summary_s"] = time.perf_counter() - t_sum
        self.history.append(Turn(prompt, out.program, res.summary))
        return self._finish(res, t0, out, emit)

    def _adopt(self, out: LoopOutcome, on_step: Callable[[], None] | None):
        """The accepted dry run as the real run (sim/tape.py), its frames played through `on_step`; None when
        there is none to adopt or it no longer starts where the world is."""
        tape, out.tape = out.tape, None  # adopted once; its frames go with the turn
        for attempt in out.attempts:
            attempt.tape = None
        if tape is None or not self.config.loop.replay_dry_run:
            return None
        return adopt(self.world, tape, on_step)

    def _learn(self, prompt: str, expanded: list[Call], res: TurnResult, emit: OnEvent) -> list[str]:
        emit(LoopEvent("learning"))
        t = time.perf_counter()
        before = {m.name for m in self.library.macros()}
        ok = self._safe(res, "adding the program to the corpus",
                        lambda: self.library.add_accepted(prompt, expanded, self.scene))
        if ok:
            self._safe(res, "learning skills", lambda: self.library.relearn(
                self.primitives, self.roles.documenter, self.config.loop.learn_mode))
        res.timings["learn_s"] = time.perf_counter() - t
        return [m.name for m in self.library.macros() if m.name not in before]

    def _summarize(self, prompt: str, program: list[Call], outcome: dict[str, Any]) -> str:
        try:
            text = self.roles.summarizer.summarize(prompt, program, outcome)
        except Exception:  # noqa: BLE001 -- the program has run; a broken summary must not turn that into an error
            text = ""
        return text or plain_summary(prompt, program, outcome)

    @staticmethod
    def _safe(res: TurnResult, what: str, fn: Callable[[], Any]) -> bool:
        try:
            fn()
            return True
        except Exception as e:  # noqa: BLE001 -- learning is a bonus after a successful turn; report, don't fail the turn
            res.notes.append(f"{what} failed: {type(e).__name__}: {e}")
            return False

    def _finish(self, res: TurnResult, t0: float, out: LoopOutcome | None, emit: OnEvent) -> TurnResult:
        res.timings["total_s"] = time.perf_counter() - t0
        res.timings["llm_wait_s"] = out.llm_seconds if out else 0.0
        res.timings["own_s"] = out.own_seconds if out else 0.0
        res.world = self.world.state()
        if res.accepted:
            emit(LoopEvent("done", detail=res.summary))
        elif res.error and (out is None or out.accepted):
            emit(LoopEvent("error", detail=res.error))  # a loop that gave up has reported it already
        return res

    # ---- undo / reset ------------------------------------------------------------------------------------

    def undo(self) -> bool:
        """Restore the world as it was before the last program; False if there is nothing to undo."""
        if not self._undo:
            return False
        self.world.restore(self._undo.pop())
        for i in range(len(self.history) - 1, -1, -1):
            if self.history[i].program is not None:
                del self.history[i]
                break
        return True

    def reset(self, scene: str | None = None) -> None:
        """A fresh scene (the current one unless `scene` is given); the conversation and undo stack start over.
        The library is kept: skills outlive scenes."""
        if scene is not None and scene != self.scene:
            check_scene(scene)
            self.world = self._world_factory(scene, self.config.seed)
            self.scene = scene
        else:
            self.world.reset()
        self.history.clear()
        self._undo.clear()


def _macros_called(program: list[Call], store: SchemaStore) -> list[str]:
    seen: list[str] = []
    for c in program:
        s = store.get(c.function)
        if s is not None and s.kind == "macro" and c.function not in seen:
            seen.append(c.function)
    return seen


def _outcome(run: RunResult, program: list[Call]) -> dict[str, Any]:
    d: dict[str, Any] = {"ok": bool(run.ok), "calls": len(program), "failed_index": run.failed_index,
                         "infos": [dict(r.info or {}) for r in run.results]}  # step results
    i = run.failed_index
    if not run.ok and i is not None and i < len(run.results):
        r = run.results[i]
        d["function"] = str(program[i]) if i < len(program) else None
        d["reason"] = r.reason
    return d
