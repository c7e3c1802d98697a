"""What the chat shows for one turn, as HTML fragments. Every piece of user or model text is escaped here.

A turn is: the user's words, a "thought" bubble listing the stages as they happen (writing, evaluating — try 2 of 5,
validating, dry run, executing, learning), then the reply: a plain summary, the calls in readable form with learned
skills marked, any newly learned skill, or an error that says what went wrong and what to try.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from html import escape
from typing import Any

from ..program.model import Call, ParamRef
from ..program.schemas import FunctionSchema
from .advice import WENT_WRONG

STAGE_ICONS = {
    "writing": "✎", "evaluating": "⚖", "validating": "✓", "dry_run": "⟲", "executing": "▶",
    "learning": "★", "done": "✔", "error": "✖",
}


def user_message(prompt: str) -> dict[str, Any]:
    return {"role": "user", "content": escape(prompt)}


@dataclass
class StageLog:
    """The stages of one turn so far; becomes the chat's collapsible "thought" message."""

    lines: list[str] = field(default_factory=list)
    current: str = "starting"
    finished: bool = False
    seconds: float | None = None

    def add(self, event: Any) -> None:
        """`event` is an agent.events.LoopEvent (stage, attempt, of, detail)."""
        stage = getattr(event, "stage", "")
        icon = STAGE_ICONS.get(stage, "•")
        self.current = str(event)
        self.lines.append(f"{icon} {escape(str(event))}")
        if stage in ("done", "error"):
            self.finished = True

    def message(self) -> dict[str, Any]:
        meta: dict[str, Any] = {"title": ("Stages" if self.finished else f"Working: {escape(self.current)}"),
                                "status": "done" if self.finished else "pending"}
        if self.seconds is not None:
            meta["duration"] = round(self.seconds, 1)
        body = "<br>".join(self.lines) if self.lines else "…"
        return {"role": "assistant", "content": f'<div class="sc-stages">{body}</div>', "metadata": meta}


def format_value(v: Any) -> str:
    if isinstance(v, ParamRef):
        return f"⟨{v.name}⟩"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, str):
        return repr(v)
    return str(v)


def call_text(call: Call) -> str:
    """One call as a person reads it: name(arg=value, ...), floats shortened. Not escaped."""
    inner = ", ".join(f"{k}={format_value(v)}" for k, v in call.args.items())
    return f"{call.function}({inner})"


def calls_html(program: Iterable[Call], skills: set[str], expanded: list[Call] | None = None) -> str:
    """The program as a numbered list; calls to learned skills are marked, primitives behind a fold."""
    items = []
    for call in program:
        mark = '<span class="sc-skill" title="learned skill">★ skill</span> ' if call.function in skills else ""
        items.append(f"<li>{mark}<code>{escape(call_text(call))}</code></li>")
    out = f'<ol class="sc-calls">{"".join(items)}</ol>'
    if expanded is not None and any(c.function in skills for c in program):
        prim = "".join(f"<li><code>{escape(call_text(c))}</code></li>" for c in expanded)
        out += (f'<details class="sc-expanded"><summary>as primitives ({len(expanded)} calls)</summary>'
                f'<ol>{prim}</ol></details>')
    return out


def learned_html(macros: Iterable[FunctionSchema]) -> str:
    parts = []
    for m in macros:
        params = ", ".join(escape(p.name) for p in m.params)
        parts.append(f'<div class="sc-learned">★ New skill learned: <b>{escape(m.name)}</b>({params}) — '
                     f'{escape(m.description)}</div>')
    return "".join(parts)


def error_html(what: str, what_to_try: str | None, title: str = WENT_WRONG) -> str:
    """A reply that ran nothing or failed; `title` heads it (a question back is not something gone wrong)."""
    tip = f'<div class="sc-try">What to try: {escape(what_to_try)}</div>' if what_to_try else ""
    return f'<div class="sc-error"><b>{escape(title)}</b> {escape(what)}{tip}</div>'


def reply_message(*, summary: str | None, program: list[Call] | None, skills: set[str],
                  expanded: list[Call] | None = None, learned: Iterable[FunctionSchema] = (),
                  error: str | None = None, what_to_try: str | None = None,
                  executed: bool = True, error_title: str = WENT_WRONG) -> dict[str, Any]:
    parts = []
    if error:
        parts.append(error_html(error, what_to_try, error_title))
    if summary:
        parts.append(f'<div class="sc-summary">{escape(summary)}</div>')
    if program:
        label = "Calls" if executed else "Calls (not executed)"
        parts.append(f'<div class="sc-label">{label}</div>' + calls_html(program, skills, expanded))
    parts.append(learned_html(learned))
    return {"role": "assistant", "content": "".join(p for p in parts if p)}


def notice_message(text: str) -> dict[str, Any]:
    """A short line from the page itself (manual control, undo, scene changes)."""
    return {"role": "assistant", "content": f'<div class="sc-notice">{escape(text)}</div>'}
