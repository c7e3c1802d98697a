"""The generate-test loop: coder → evaluator (if on) → static validator → dry run in a fork (if on) → accept,
else the finding goes back to the coder, up to `max_attempts` tries. Nothing here touches the caller's world:
the dry run uses `world.fork()`, and execution is the session's job."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..config import LoopSettings
from ..core.roles import CoderRequest, EvalRequest, Roles, Turn, Usage
from ..core.world import WorldLike
from ..llm.base import LLMError
from ..program.expand import expand as expand_program
from ..program.model import Call, program_to_json
from ..program.parse import parse_program
from ..program.schemas import SchemaStore
from ..program.validate import SceneFacts
from ..program.validate import validate as validate_program
from ..sim.tape import tape_for
from .events import LoopEvent, OnEvent, no_events
from .objections import Progress, Seen, load_policy, objection_note, program_key, repeat_error
from .safety import SafetyStage, SafetyVerdict


@dataclass
class Checks:
    """The program checks the loop runs; real ones by default (imported when first used)."""

    validate: Callable[..., list[Any]] | None = None  # (program, store, facts) -> problems
    expand: Callable[[list[Call], SchemaStore], list[Call]] | None = None

    def resolved(self) -> Checks:
        return Checks(self.validate or validate_program, self.expand or expand_program)


@dataclass
class AttemptTrace:
    attempt: int
    messages: list[dict[str, Any]] = field(default_factory=list)
    raw_text: str = ""
    tool_calls: list[dict[str, Any]] | None = None
    program: list[dict[str, Any]] | None = None
    parse_error: str | None = None
    refusal: str | None = None
    verdict: dict[str, Any] | None = None
    problems: list[str] = field(default_factory=list)
    dry_run: dict[str, Any] | None = None
    safety: dict[str, Any] | None = None  # the SafetyVerdict, when the program got that far
    feedback: str | None = None  # what went back to the coder; None when accepted
    accepted: bool = False
    objection: dict[str, Any] | None = None  # {"text", "decision", "why"} under the evaluator policy
    stop: str | None = None  # why the loop ended early (no progress)
    modes: dict[str, str] = field(default_factory=dict)  # how each role's answer was constrained
    key: str | None = field(default=None, repr=False)  # the program's identity, for spotting repeats
    tape: Any = field(default=None, repr=False)  # the accepted dry run, taped (sim/tape.py); not in the trace
    llm_seconds: float = 0.0
    own_seconds: float = 0.0
    usage: Usage = field(default_factory=Usage)

    def to_json(self) -> dict[str, Any]:
        d = {k: getattr(self, k) for k in (
            "attempt", "messages", "raw_text", "tool_calls", "program", "parse_error", "refusal", "verdict",
            "problems", "dry_run", "safety", "feedback", "accepted", "objection", "stop", "modes")}
        d["llm_seconds"] = round(self.llm_seconds, 4)
        d["own_seconds"] = round(self.own_seconds, 4)
        d["tokens"] = self.usage.to_json()
        return d


@dataclass
class LoopOutcome:
    accepted: bool
    program: list[Call] | None = None
    expanded: list[Call] | None = None
    attempts: list[AttemptTrace] = field(default_factory=list)
    refusal: str | None = None
    error: str | None = None
    llm_error: bool = False  # the model endpoint failed (not the program)
    safety: SafetyVerdict | None = None  # set when the request itself was refused as unsafe
    notes: list[str] = field(default_factory=list)  # e.g. an evaluator objection the program ran despite
    tape: Any = None  # the accepted program's taped dry run, for the session to adopt (None: simulate it)

    @property
    def llm_seconds(self) -> float:
        return sum(a.llm_seconds for a in self.attempts)

    @property
    def own_seconds(self) -> float:
        return sum(a.own_seconds for a in self.attempts)

    @property
    def usage(self) -> Usage:
        total = Usage()
        for a in self.attempts:
            total = total + a.usage
        return total


@dataclass
class _Ask:
    """What every attempt of one prompt shares."""

    prompt: str
    info: dict[str, Any]
    facts: SceneFacts
    world: WorldLike
    store: SchemaStore
    history: list[Turn]
    checks: Checks
    emit: OnEvent
    n: int  # attempts allowed
    progress: Progress


@dataclass(frozen=True)
class _Repeat:
    earlier: Seen  # the attempt that wrote the same program


class GenerateTestLoop:
    def __init__(self, roles: Roles, config: LoopSettings, checks: Checks | None = None):
        self.roles = roles
        self.config = config
        self.checks = checks or Checks()
        self.safety = SafetyStage()  # not a setting: every variant and coder goes through it

    def run(self, prompt: str, world: WorldLike, store: SchemaStore, history: list[Turn] | None = None,
            on_event: OnEvent | None = None) -> LoopOutcome:
        emit = on_event or no_events
        checks = self.checks.resolved()
        n = self.config.max_attempts
        info = world.get_info()
        facts = world.facts()
        feedback: list[str] = []
        previous: str | None = None
        out = LoopOutcome(accepted=False)
        asked = self.safety.check_request(prompt)
        if not asked.ok:  # before any coder runs
            out.safety, out.refusal, out.error = asked, asked.message, asked.message
            emit(LoopEvent("error", detail=out.error))
            return out
        progress = Progress(load_policy(self.config.evaluator_policy))
        ask = _Ask(prompt, info, facts, world, store, history or [], checks, emit, n, progress)
        for i in range(1, n + 1):
            tr = AttemptTrace(attempt=i)
            out.attempts.append(tr)
            t0 = time.perf_counter()
            try:
                ok = self._attempt(tr, ask, feedback, previous)
            except LLMError as e:
                tr.own_seconds = max(0.0, time.perf_counter() - t0 - tr.llm_seconds)
                out.error, out.llm_error = str(e), True
                emit(LoopEvent("error", i, n, out.error))
                return out
            tr.own_seconds = max(0.0, time.perf_counter() - t0 - tr.llm_seconds)
            if tr.refusal is not None:
                out.refusal = tr.refusal
                out.error = f"the coder did not write a program: {tr.refusal}"
                emit(LoopEvent("error", i, n, out.error))
                return out
            if tr.stop is not None:
                out.error = tr.stop
                emit(LoopEvent("error", i, n, out.error))
                return out
            if ok is not None:
                out.accepted, out.program, out.expanded, out.tape = True, ok[0], ok[1], tr.tape
                if tr.objection and tr.objection["decision"] != "blocked":
                    out.notes.append(objection_note(tr.objection["text"], tr.objection["decision"],
                                                    tr.objection["why"]))
                return out
            feedback.append(tr.feedback or "the program was not accepted")
            if tr.key in progress.seen and progress.seen[tr.key].attempt == i:
                progress.seen[tr.key].feedback = feedback[-1]
            previous = tr.raw_text or (json.dumps(tr.tool_calls) if tr.tool_calls else None)
        last = feedback[-1] if feedback else "no attempt was made"
        out.error = f"no acceptable program after {n} tries; last problem: {last}"
        emit(LoopEvent("error", n, n, out.error))
        return out

    def _attempt(self, tr: AttemptTrace, ask: _Ask, feedback: list[str], previous: str | None):
        """One try: write, read, (evaluate), validate, expand, safety and dry run. Returns (program, expanded)
        when accepted, else None with the reason in `tr`."""
        written = self._write(tr, ask, feedback, previous)
        if isinstance(written, _Repeat):
            return self._repeated(tr, written.earlier)
        if written is None:
            return None
        program, key = written
        if self.config.evaluator and not self._evaluate(tr, ask, program):
            return None
        expanded = self._checked(tr, ask, program)
        if expanded is None or not self._safe_run(tr, ask, expanded):
            return None
        if tr.objection is not None and not self._settle_objection(tr, ask, key, program, expanded):
            return None
        tr.accepted = True
        return program, expanded

    def _write(self, tr: AttemptTrace, ask: _Ask, feedback: list[str],
               previous: str | None) -> tuple[list[Call], str] | _Repeat | None:
        """The coder's program and its key; a program it already wrote; or None (the reason in `tr`)."""
        ask.emit(LoopEvent("writing", tr.attempt, ask.n))
        reply = self.roles.coder.write(CoderRequest(
            prompt=ask.prompt, scene_info=ask.info, schemas=ask.store, history=list(ask.history),
            feedback=list(feedback), attempt=tr.attempt, previous_text=previous))
        tr.messages, tr.raw_text, tr.tool_calls = reply.messages, reply.text, reply.tool_calls
        tr.llm_seconds += reply.llm_seconds
        tr.usage = tr.usage + reply.usage
        tr.modes["coder"] = getattr(reply, "mode", None) or "n/a"
        if reply.refusal:
            tr.refusal = reply.refusal
            return None

        parsed = parse_program(reply.tool_calls if reply.tool_calls else reply.text)
        key = program_key(parsed.program, reply.text or json.dumps(reply.tool_calls))
        earlier = ask.progress.repeat(key)
        if earlier is not None:
            return _Repeat(earlier)
        tr.key = key
        ask.progress.record(key, Seen(tr.attempt, None))
        if parsed.program is None:
            # a model stopped by the token cap is not helped by rephrasing: its user must raise the cap
            cap = " (the model stopped at its token limit: raise --max-tokens)" if getattr(reply, "cut_off", False) else ""
            tr.parse_error = parsed.error + cap
            tr.feedback = f"your answer could not be read as a program: {parsed.error}{cap}"
            return None
        program = parsed.program
        tr.program = program_to_json(program)
        if not program:
            tr.feedback = "the program is empty: write at least one call, or ask a question if unsure"
            return None
        return program, key

    def _evaluate(self, tr: AttemptTrace, ask: _Ask, program: list[Call]) -> bool:
        """False when the evaluator's objection sends the program back now (the strict policy)."""
        ask.emit(LoopEvent("evaluating", tr.attempt, ask.n))
        verdict = self.roles.evaluator.judge(EvalRequest(ask.prompt, program, ask.info, ask.store))
        tr.llm_seconds += verdict.llm_seconds
        tr.usage = tr.usage + verdict.usage
        tr.verdict = {"ok": verdict.ok, "feedback": verdict.feedback, "raw": verdict.raw}
        tr.modes["evaluator"] = getattr(verdict, "mode", None) or "n/a"
        if not verdict.ok:
            tr.objection = {"text": verdict.feedback, "decision": "blocked", "why": ""}
            if ask.progress.policy.strict:  # the paper: an objection always goes back to the coder
                tr.feedback = f"the evaluator rejected it: {verdict.feedback}"
                return False
        return True

    @staticmethod
    def _checked(tr: AttemptTrace, ask: _Ask, program: list[Call]) -> list[Call] | None:
        """The program validated and expanded into primitives, or None with the problems as feedback."""
        ask.emit(LoopEvent("validating", tr.attempt, ask.n))
        problems = ask.checks.validate(program, ask.store, ask.facts)
        tr.problems = [str(p) for p in problems]
        if problems:
            tr.feedback = "the validator found: " + "; ".join(tr.problems) + _also(tr)
            return None
        try:
            return ask.checks.expand(program, ask.store)
        except Exception as e:  # noqa: BLE001 -- ExpansionError, or anything a broken macro raises: it goes back as feedback
            tr.feedback = f"the program could not be expanded into primitives: {e}" + _also(tr)
            return None

    def _safe_run(self, tr: AttemptTrace, ask: _Ask, expanded: list[Call]) -> bool:
        """The safety stage and the dry run; False with the reason as feedback."""
        world, info = ask.world, ask.info
        verdict = self.safety.check_program(expanded, world, info)
        if verdict.ok and (self.config.dry_run or self.safety.watches(world, info)):
            ask.emit(LoopEvent("dry_run", tr.attempt, ask.n))  # near a person the monitored run is never skipped
            tape = tape_for(world) if self.config.replay_dry_run else None  # kept for the real world to adopt
            run, verdict = self.safety.dry_run(ask.prompt, expanded, world, info, tape=tape)
            tr.tape = tape if verdict.ok else None
        tr.safety = verdict.to_json()
        if not verdict.ok:
            tr.feedback = f"the safety check refused it: {verdict.message}"
            return False
        if self.config.dry_run:
            tr.dry_run = run_to_json(run, expanded)
            if not run.ok:
                tr.tape = None
                tr.feedback = "in a dry run " + describe_failure(run, expanded) + _also(tr)
                return False
        return True

    @staticmethod
    def _settle_objection(tr: AttemptTrace, ask: _Ask, key: str, program: list[Call],
                          expanded: list[Call]) -> bool:
        """Under the lenient policy, an objection is judged once the checks have passed; False: sent back."""
        decision, why = ask.progress.judge(tr.objection["text"], program, ask.info, ask.store,
                                           tr.dry_run["ok"] if tr.dry_run else None)
        tr.objection.update(decision=decision, why=why)
        if decision == "sent_back":
            tr.tape = None
            tr.feedback = f"the evaluator rejected it: {tr.objection['text']}"
            ask.progress.seen[key].checked = (program, expanded)
            ask.progress.seen[key].objection = tr.objection["text"]
            return False
        return True

    @staticmethod
    def _repeated(tr: AttemptTrace, earlier: Seen):
        """The coder wrote a program it already wrote. One that only the evaluator objected to runs now (the coder
        stands by it; the objection is shown); any other would fail the same deterministic checks again."""
        if earlier.checked is not None:
            tr.program = program_to_json(earlier.checked[0])
            tr.objection = {"text": earlier.objection or "", "decision": "overruled",
                            "why": f"the coder wrote the same program again (as in try {earlier.attempt}), and it "
                                   "had passed the checks"}
            tr.accepted = True
            return earlier.checked
        tr.stop = tr.feedback = repeat_error(tr.attempt, earlier)
        return None


def _also(tr: AttemptTrace) -> str:
    """Under the lenient policy an objection waits for the checks; when they fail too, the coder hears both."""
    return f"; the evaluator also objected: {tr.objection['text']}" if tr.objection else ""


def run_to_json(run, program: list[Call]) -> dict[str, Any]:
    d: dict[str, Any] = {"ok": bool(run.ok), "failed_index": run.failed_index}
    if not run.ok and run.failed_index is not None:
        r = run.results[run.failed_index] if run.failed_index < len(run.results) else None
        d["function"] = str(program[run.failed_index]) if run.failed_index < len(program) else None
        d["reason"] = getattr(r, "reason", None)
        d["kind"] = getattr(r, "kind", None)
    return d


def describe_failure(run, program: list[Call]) -> str:
    """"step 3, grasp_object(name='Can') failed: the gripper closed on nothing" — one line a coder can act on."""
    i = run.failed_index
    if i is None:
        return "the program failed"
    call = str(program[i]) if i < len(program) else "?"
    r = run.results[i] if i < len(run.results) else None
    reason = getattr(r, "reason", None) or getattr(r, "kind", None) or "it failed"
    return f"step {i + 1}, {call} failed: {reason}"
