"""One participant's way through a study: practice, then per condition (in counterbalanced order) its tasks and
its questionnaire, then the end. Knows nothing of Gradio; the page asks it what to show and tells it what happened.

Each task gets a fresh world in the task's scene (the world is reset between tasks); each participant x condition
gets its own skill library (`make_library(participant, condition)`), so skills the full system learns carry over
between that condition's tasks but never into the other condition or to another participant.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..bench.tasks import score
from ..config import Config
from ..program.model import program_to_json
from ..sim.trajectory import Recorder
from .latin import condition_order
from .store import StudyStore
from .study import LIKERT_POINTS, SUS_POINTS, Study, StudyTask, sus_items


@dataclass(frozen=True)
class Step:
    kind: str  # "task" | "questionnaire" | "end"
    condition: str | None = None
    position: int = 0  # 1-based place of the condition in the participant's order (0: practice)
    task: StudyTask | None = None
    practice: bool = False


def steps_for(study: Study, order: list[str]) -> list[Step]:
    out: list[Step] = []
    if study.practice is not None:  # practised on the first condition the participant will use
        out.append(Step("task", order[0], 0, study.practice, practice=True))
    for pos, cond in enumerate(order, start=1):
        out += [Step("task", cond, pos, t) for t in study.tasks]
        out.append(Step("questionnaire", cond, pos))
    out.append(Step("end"))
    return out


def questionnaire_items(study: Study) -> list[str]:
    """Item ids in the order the page asks them: sus1..sus10, then the Likert ids."""
    return ([f"sus{i}" for i in range(1, 11)] if study.sus else []) + [i.id for i in study.likert]


def check_answers(study: Study, answers: dict[str, Any]) -> dict[str, int]:
    """The answers as ints, or ValueError naming the first unanswered or out-of-range item."""
    out: dict[str, int] = {}
    texts = dict(zip([f"sus{i}" for i in range(1, 11)], sus_items()))
    texts.update({i.id: i.text for i in study.likert})
    for item in questionnaire_items(study):
        top = SUS_POINTS if item.startswith("sus") else LIKERT_POINTS
        v = answers.get(item)
        if v is None or v == "":
            raise ValueError(f"please answer every statement: “{texts[item]}” has no answer yet")
        try:
            n = int(v)
        except (TypeError, ValueError):
            raise ValueError(f"{item}: {v!r} is not an answer on the 1-{top} scale") from None
        if not 1 <= n <= top:
            raise ValueError(f"{item}: {n} is not on the 1-{top} scale")
        out[item] = n
    return out


class ParticipantRun:
    """Where one participant is; `make_session(config, library)` builds a Session that calls `prompt_sent`
    when a prompt arrives and passes each `handle` result to `record_turn` (the page wires that up)."""

    def __init__(self, study: Study, store: StudyStore, participant: str, base: Config,
                 make_session: Callable[[Config, Any], Any], make_library: Callable[[str, str], Any]):
        self.study = study
        self.store = store
        self.participant = participant.strip()
        order = condition_order([c.name for c in study.conditions], self.participant)
        self.order = store.join(self.participant, study.name, order)
        self.base = base
        self._make_session = make_session
        self._make_library = make_library
        self._libraries: dict[str, Any] = {}
        self.steps = steps_for(study, self.order)
        self.index = self._resume_at()
        self.task_row: int | None = None
        self.session: Any = None
        self._s0: dict[str, Any] = {}
        self._info: dict[str, Any] = {}
        self._recorder = Recorder()  # the task's world as it runs: its check reads the world, not the programs

    def _resume_at(self) -> int:
        """The first step this participant has not finished: a reloaded page or a returning participant
        carries on where they left off instead of repeating (and double-logging) finished tasks."""
        closed = {(t["condition"], t["task"], bool(t["practice"])) for t in self.store.tasks(self.participant)
                  if t["ended"] is not None}
        answered = {a["condition"] for a in self.store.answers(self.participant)}
        for i, s in enumerate(self.steps):
            if s.kind == "task" and (s.condition, s.task.id, s.practice) not in closed:
                return i
            if s.kind == "questionnaire" and s.condition not in answered:
                return i
        return len(self.steps) - 1

    @property
    def step(self) -> Step:
        return self.steps[self.index]

    def progress(self) -> str:
        """"Task 2 of 7" style, counting the practice and the questionnaires; never names a condition."""
        return f"Step {self.index + 1} of {len(self.steps) - 1}" if self.step.kind != "end" else "Finished"

    def condition_label(self) -> str:
        """What the participant may see of the condition: its place in their order, not its name."""
        s = self.step
        return "Practice" if s.practice else f"Part {s.position} of {len(self.order)}"

    # ---- tasks

    def start_task(self) -> Any:
        """A new Session for the current task (fresh world in its scene); opens the task's log row."""
        s = self.step
        if s.kind != "task":
            raise RuntimeError(f"step {self.index} is a {s.kind}, not a task")
        cond = self.study.condition(s.condition)
        if s.condition not in self._libraries:
            self._libraries[s.condition] = self._make_library(self.participant, s.condition)
        self.session = self._make_session(cond.config(self.base, s.task.scene), self._libraries[s.condition])
        world = self.session.world
        self._s0, self._info, self._recorder = world.state(), world.get_info(), Recorder()
        world.recorder = self._recorder
        self.task_row = self.store.open_task(self.participant, s.condition, s.position, s.task.id, s.practice,
                                             s.task.scene, s.task.check)
        return self.session

    def prompt_sent(self) -> None:
        if self.task_row is not None:
            self.store.mark_started(self.task_row)

    def record_turn(self, res: Any) -> None:
        if self.task_row is None:
            return
        self.store.add_prompt(
            self.task_row, res.prompt, program_to_json(res.program) if res.program is not None else None,
            program_to_json(res.expanded) if res.expanded is not None else None, bool(res.accepted),
            bool(res.executed), res.error or res.refusal, res.summary)

    def finish_task(self, ending: str) -> tuple[bool, str | None]:
        """Close the task ("done" or "gave_up"), score it, move on. (success, the check's reason or None)."""
        if self.task_row is None:
            raise RuntimeError("no task is open")
        task = self.step.task
        ok = reason = None
        if task.check is not None:
            with self.session.world.lock:
                s1 = self.session.world.state()
            verdict = score(task.check, self._s0, s1, self._info, list(self._recorder.samples))
            ok, reason = bool(verdict.ok), verdict.why
        success = ending == "done" and ok is not False
        self.store.close_task(self.task_row, ending, ok, reason, success)
        self.task_row = None
        self.index += 1
        return success, reason

    # ---- questionnaires

    def submit_answers(self, answers: dict[str, Any]) -> None:
        s = self.step
        if s.kind != "questionnaire":
            raise RuntimeError(f"step {self.index} is a {s.kind}, not a questionnaire")
        self.store.save_answers(self.participant, s.condition, check_answers(self.study, answers))
        self.index += 1
