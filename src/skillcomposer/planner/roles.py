"""The offline roles: the four protocols of core.roles without a model, labelled as what they are.

OfflineCoder plans with the rule-based planner; OfflineEvaluator accepts (the static validator and the dry run do
the checking); OfflineDocumenter names macros from their body and the prompts behind them; OfflineSummarizer says
in one sentence what was done and what failed. The coder and summarizer share a small memory (per instance, not
global) so the summary can state the rules the coder applied ("I took Banana2, the one closest to you").
"""

from __future__ import annotations

import json
import math
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

from ..core.roles import CoderReply, CoderRequest, DocRequest, EvalRequest, MacroDoc, Roles, Verdict
from ..program.model import Call, ParamRef, program_to_json
from ..program.naming import derive_description, derive_name
from .core import Interpretation, OfflinePlanner
from .guards import join_words
from .lexicon import words
from .plan import load_params

LABEL = "offline planner"


@dataclass
class PlanMemory:
    """The latest interpretation per prompt text, so the summarizer can explain what the coder decided."""

    by_prompt: dict[str, Interpretation] = field(default_factory=dict)
    limit: int = 64

    def remember(self, prompt: str, interp: Interpretation) -> None:
        self.by_prompt.pop(prompt, None)
        self.by_prompt[prompt] = interp
        while len(self.by_prompt) > self.limit:
            self.by_prompt.pop(next(iter(self.by_prompt)))

    def get(self, prompt: str) -> Interpretation | None:
        return self.by_prompt.get(prompt)


def _history_object(history) -> str | None:
    """The last object an earlier turn acted on, for an "it" that opens a new request."""
    for turn in reversed(history or []):
        for call in reversed(turn.program or []):
            name = call.args.get("name")
            if isinstance(name, str) and name != "mouth":
                return name
    return None


class OfflineCoder:
    label = LABEL

    def __init__(self, planner: OfflinePlanner | None = None, memory: PlanMemory | None = None):
        self.planner = planner or OfflinePlanner()
        self.memory = memory if memory is not None else PlanMemory()

    def write(self, request: CoderRequest) -> CoderReply:
        params = None
        if request.attempt > 1:
            # a retry after a failed dry run: plan again with wider gaps; if that gives the same program, stop
            params = dict(self.planner.params)
            params["clearance"] *= 1.0 + request.attempt
            params["drop_clearance"] *= 1.5
        try:
            interp = self._interpret(request, params)
            if params is not None and interp.refusal is not None:
                interp = self._interpret(request, None)  # wider gaps did not fit: the plain plan, judged below
        except Exception as e:  # noqa: BLE001 - a planner bug must not take the session down; say so plainly
            msg = f"The offline planner failed on this request (an internal error: {type(e).__name__}: {e})."
            return CoderReply(text=msg, refusal=msg)
        self.memory.remember(request.prompt, interp)
        trace = [{"role": "user", "content": request.prompt},
                 {"role": "assistant", "content": _explain(interp)}]
        if interp.refusal is not None:
            return CoderReply(text=interp.refusal, refusal=interp.refusal, messages=trace)
        text = json.dumps(program_to_json(interp.program))
        if request.attempt > 1 and request.previous_text is not None and _same(text, request.previous_text):
            why = request.feedback[-1] if request.feedback else "the previous attempt failed"
            msg = f"The offline planner has no other plan for this request ({why})."
            return CoderReply(text=msg, refusal=msg, messages=trace)
        return CoderReply(text=text, messages=trace)


    def _interpret(self, request: CoderRequest, params: dict[str, float] | None) -> Interpretation:
        return self.planner.interpret(request.prompt, request.scene_info, request.schemas,
                                      history_object=_history_object(request.history), params=params)


def _same(a: str, b: str) -> bool:
    try:
        return json.loads(a) == json.loads(b)
    except ValueError:
        return False


def _explain(interp: Interpretation) -> str:
    if interp.refusal is not None:
        return f"[{LABEL}] refused: {interp.refusal}"
    lines = [f"[{LABEL}] read as: " + "; ".join(interp.steps)]
    lines += [f"rule: {n}" for n in interp.notes]
    if interp.macros_used:
        lines.append("uses learned skills: " + ", ".join(dict.fromkeys(interp.macros_used)))
    return "\n".join(lines)


class OfflineEvaluator:
    label = f"{LABEL} (accepts; the static validator and the dry run check the program)"

    def judge(self, request: EvalRequest) -> Verdict:
        return Verdict(ok=True, feedback="accepted without review: the offline evaluator relies on the static "
                                         "validator and the dry run in the simulator")


class OfflineSummarizer:
    label = LABEL

    def __init__(self, memory: PlanMemory | None = None, params: dict[str, float] | None = None):
        self.memory = memory if memory is not None else PlanMemory()
        self.tolerance = (params or load_params())["set_down_tolerance"]

    def summarize(self, prompt: str, program: list[Call], outcome: dict[str, Any]) -> str:
        interp = self.memory.get(prompt)
        steps = list(interp.steps) if interp is not None else []
        ends = list(interp.step_ends) if interp is not None else []
        notes = list(interp.notes) if interp is not None else []
        failed = outcome.get("failed_index")
        astray = self._astray(interp, outcome) if outcome.get("ok") else []
        if astray:
            text = f"The program ran, but not as planned: {join_words(astray)}."
        elif outcome.get("ok"):
            done = join_words(steps) if steps else f"ran {len(program)} call{'s' if len(program) != 1 else ''}"
            text = f"Done: {done}."
        else:
            reason = outcome.get("reason") or "it failed"
            fn = outcome.get("function") or "a call"
            if isinstance(failed, int) and steps:
                k = next((j for j, e in enumerate(ends) if failed < e), len(steps) - 1)
                before = join_words(steps[:k])
                text = (f"Done: {before}. " if before else "") + f"Failed to {steps[k]}: {fn}: {reason}."
            else:
                text = f"Failed at {fn}: {reason}."
        if notes:
            text += " " + " ".join(notes[:3])
        return text


    def _astray(self, interp: Interpretation | None, outcome: dict[str, Any]) -> list[str]:
        """Releases whose step result puts the object farther than the tolerance from where it was set down
        (it rolled, tipped or was knocked away): the run reports no failure, yet the target was not reached."""
        infos = outcome.get("infos") or []
        out = []
        for sd in interp.set_downs if interp is not None else []:
            info = infos[sd.call] if sd.call < len(infos) and isinstance(infos[sd.call], dict) else {}
            pos = info.get("position")
            if info.get("object") != sd.name or not isinstance(pos, (list, tuple)) or len(pos) < 2:
                continue
            off = math.hypot(float(pos[0]) - sd.at[0], float(pos[1]) - sd.at[1])
            if off > self.tolerance:
                out.append(f"{sd.name} ended {off * 100:.0f} cm from where I set it down")
        return out




# -- documenter ----------------------------------------------------------------------------------------------
_PARAM_ROLES = {
    ("grasp_object", "name"): "the object to pick up (its exact name from get_info)",
    ("grasp_object", "lift_height"): "how far to lift it after grasping, in metres",
    ("move_to_object", "name"): "the object to move to (exact name), or 'mouth' for the person's mouth",
    ("move_to_object", "offset_x"): "offset from that object along x in metres (positive = the user's right)",
    ("move_to_object", "offset_y"): "offset along y in metres (positive = away from the user)",
    ("move_to_object", "offset_z"): "height above that object's centre in metres",
    ("move_to_position", "x"): "x in metres (positive = the user's right)",
    ("move_to_position", "y"): "y in metres (positive = away from the user)",
    ("move_to_position", "z"): "z in metres (up)",
    ("move_to_position", "relative"): "true: x, y, z are offsets from the gripper; false: absolute",
    ("release_object", "lift_before_release"): "true: drop it from a height; false: set it down gently",
}


class OfflineDocumenter:
    label = LABEL

    def __init__(self, planner: OfflinePlanner | None = None):
        self.lex = (planner or OfflinePlanner()).lex

    def document(self, request: DocRequest) -> MacroDoc:
        draft = request.draft
        body = list(draft.macro.body) if draft.macro is not None else []
        name, description = _body_name_and_description(body, request.taken_names)
        verbs = self._prompt_verbs([e.prompt for e in request.examples])
        if verbs:
            description += f" Learned from requests like: {'; '.join(repr(e.prompt) for e in request.examples[:2])}."
        params: dict[str, str] = {}
        for p in draft.params:
            uses = [(c.function, arg) for c in body for arg, v in c.args.items()
                    if isinstance(v, ParamRef) and v.name == p.name]
            if uses:
                params[p.name] = _PARAM_ROLES.get(uses[0], f"{uses[0][1]} of {uses[0][0]}")
            else:
                params[p.name] = p.description or p.name.replace("_", " ")
        return MacroDoc(name=name, description=description, param_descriptions=params)

    def _prompt_verbs(self, prompts: list[str]) -> list[str]:
        verbs: Counter[str] = Counter()
        for text in prompts:
            for w in words(text):
                for r in self.lex.phrases.get((w,), []):
                    if r.kind == "verb":
                        verbs[r.value] += 1
        return [v for v, _ in verbs.most_common()]


def _body_name_and_description(body: list[Call], taken: set[str]) -> tuple[str, str]:
    """The body-derived naming the library uses too (program/naming.py), so offline and library names agree."""
    return derive_name(body, taken), derive_description(body)


def make_roles(config: Any = None):
    """The four offline roles, sharing one planner and one memory."""
    planner = OfflinePlanner()
    memory = PlanMemory()
    return Roles(coder=OfflineCoder(planner, memory), evaluator=OfflineEvaluator(),
                 documenter=OfflineDocumenter(planner), summarizer=OfflineSummarizer(memory))
