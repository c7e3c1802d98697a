"""The skill library beside the chat: every learned macro with its name, description, parameters, body in
primitives and how often it was used. Rendering only; edits go through `skills.library.SkillLibrary`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from html import escape

from ..program.schemas import FunctionSchema, Param
from .chat import call_text

EMPTY = ('<div class="sc-lib-empty">No learned skills yet. Skills are learned from programs you accept: '
         'ask for similar things twice (e.g. "Stack all the cubes", then "Stack the cubes again").</div>')


def _param_html(p: Param) -> str:
    default = f" = {escape(repr(p.default))}" if p.has_default else ""
    desc = f" — {escape(p.description)}" if p.description else ""
    return f"<li><code>{escape(p.name)}</code>: {escape(p.type)}{default}{desc}</li>"


def skill_html(m: FunctionSchema, uses: int, highlight: bool = False) -> str:
    body = m.macro.body if m.macro is not None else ()
    params = "".join(_param_html(p) for p in m.params) or "<li>none</li>"
    steps = "".join(f"<li><code>{escape(call_text(c))}</code></li>" for c in body)
    cls = "sc-skillcard sc-new" if highlight else "sc-skillcard"
    times = "once" if uses == 1 else f"{uses} times"
    return (f'<div class="{cls}" data-skill="{escape(m.name)}">'
            f'<div class="sc-skillhead"><b>{escape(m.name)}</b>'
            f'<span class="sc-uses">used {times}</span></div>'
            f'<div class="sc-skilldesc">{escape(m.description) or "<i>no description</i>"}</div>'
            f'<details><summary>parameters and body ({len(body)} primitive calls)</summary>'
            f'<div class="sc-sub">Parameters</div><ul>{params}</ul>'
            f'<div class="sc-sub">Body</div><ol>{steps}</ol></details></div>')


def library_html(macros: Sequence[FunctionSchema], uses: Mapping[str, int],
                 new: set[str] | frozenset[str] = frozenset()) -> str:
    if not macros:
        return f'<div class="sc-library">{EMPTY}</div>'
    cards = "".join(skill_html(m, int(uses.get(m.name, 0)), m.name in new) for m in macros)
    return f'<div class="sc-library"><div class="sc-lib-count">{len(macros)} learned skill(s)</div>{cards}</div>'
