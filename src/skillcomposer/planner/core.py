"""The offline planner's entry point: instruction + scene (get_info) -> program, or a refusal saying why."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..program.model import Call
from ..program.schemas import SchemaStore
from . import arrange, needs, phrasing
from .frames import parse
from .lexicon import Lexicon
from .macros import apply_macros
from .plan import CannotPlan, Planner, SetDown, load_params
from .refer import Context, Question, Unresolvable
from .scene import Scene
from .tokens import tag


@dataclass
class Interpretation:
    program: list[Call] | None  # None when refused
    refusal: str | None = None
    notes: list[str] = field(default_factory=list)  # ambiguity rules applied, substitutions, warnings
    steps: list[str] = field(default_factory=list)  # what each action was read as
    step_ends: list[int] = field(default_factory=list)  # steps[k] ends before primitive_program[step_ends[k]]
    primitive_program: list[Call] = field(default_factory=list)  # before macro substitution
    macros_used: list[str] = field(default_factory=list)
    question: str | None = None  # set when refused to ask which of several readings was meant (also in refusal)
    set_downs: list[SetDown] = field(default_factory=list)  # where each release should leave its object


class OfflinePlanner:
    """Deterministic: the same text and scene always give the same program."""

    def __init__(self, lexicon: Lexicon | None = None, params: dict[str, float] | None = None):
        self.lex = lexicon or Lexicon.load()
        self.params = params or load_params()

    def interpret(self, prompt: str, scene_info: dict[str, Any], store: SchemaStore | None = None,
                  history_object: str | None = None, params: dict[str, float] | None = None) -> Interpretation:
        scene = Scene.from_info(scene_info)
        prep = phrasing.prepare(prompt, self.lex, scene)
        if prep.question:
            return Interpretation(None, refusal=prep.question + " Nothing was run.", notes=prep.notes,
                                  question=prep.question)
        toks = arrange.rewrite(needs.mark(tag(prompt, self.lex, scene, prep.words)))
        clauses = needs.apply(parse(toks))
        if not clauses:
            return Interpretation(None, refusal=f"I found nothing to do in '{prompt}'.")
        planner = Planner(self.lex, scene, params or self.params, Context(history_object=history_object))
        planner.notes.extend(prep.notes)
        try:
            result = planner.plan(clauses)
        except (Unresolvable, CannotPlan) as exc:
            done = "; ".join(planner.steps)
            msg = str(exc)
            if done:
                msg += f" I understood: {done}."
            msg += " Nothing was run."
            question = None
            if isinstance(exc, Question):
                question = msg = f"{exc} (I understood: {planner.current.text}.) Nothing was run."
            return Interpretation(None, refusal=msg, notes=list(planner.notes), steps=list(planner.steps),
                                  question=question)
        if not result.program:
            return Interpretation(None, refusal=f"'{prompt}' needs no motion here. Nothing was run.",
                                  notes=result.notes, steps=result.steps)
        program = result.program
        used: list[str] = []
        if store is not None and store.macros():
            program = apply_macros(program, store)
            used = [c.function for c in program if (s := store.get(c.function)) is not None and s.kind == "macro"]
        return Interpretation(program, None, result.notes, result.steps, result.step_ends, result.program, used,
                              set_downs=result.set_downs)
