"""Read a program out of whatever a model produced: text, a decoded JSON value, or OpenAI tool_calls.

Text is scanned for JSON values (`jsonscan`); among the values found, the ones shaped like calls (`jsoncall`)
make the program:
  - one JSON array of calls, or a wrapper {"steps" | "program" | "calls" | ...: [...]}, or
  - one or more single call objects (JSON lines, as in the seed's released runs).
Two separate programs in one answer are refused rather than guessed between (executing both would be wrong).
A block made only of call lines, `grasp_object(name='Cube1')`, is read as such first (see `callsyntax`).

Calls may spell their parts as LLMs do: function / name / tool for the name; args / arguments / parameters /
params / input for the arguments, which may be an object or a JSON string; OpenAI tool calls nest both under
"function". `parse_program` never raises: every failure is a `ParseResult` with a specific `error`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from .callsyntax import parse_call_lines
from .describe import kind_of
from .errors import ParseFailure
from .jsoncall import (
    WRAPPER_KEYS,
    call_from_value,
    is_tool_call_object,
    looks_like_single_call,
    tool_call_to_dict,
)
from .jsonscan import MAX_DEPTH, scan_json_values, spans_all
from .model import Call

MAX_TEXT_CHARS = 200_000  # a 60-call program in indented JSON is about 10k characters
MAX_CALLS = 10_000  # the validator enforces the real program-length limit; this only bounds work

__all__ = ["MAX_CALLS", "MAX_DEPTH", "MAX_TEXT_CHARS", "ParseResult", "parse_program", "program_to_text"]


@dataclass(frozen=True)
class ParseResult:
    program: list[Call] | None
    error: str | None = None
    form: str = ""  # how the program was written: "json", "json-lines", "tool_calls", ... (for traces)

    @property
    def ok(self) -> bool:
        return self.program is not None


def parse_program(raw: Any) -> ParseResult:
    try:
        return _parse(raw)
    except ParseFailure as e:
        return ParseResult(None, str(e))
    except RecursionError:
        return ParseResult(None, f"input nested too deeply (limit {MAX_DEPTH} levels)")
    except Exception as e:  # noqa: BLE001 -- the contract: never raise on model output; say what broke
        return ParseResult(None, f"could not read the program: {type(e).__name__}: {e}")


def _parse(raw: Any) -> ParseResult:
    if isinstance(raw, (bytes, bytearray)):
        raw = bytes(raw).decode("utf-8", errors="replace")
    if isinstance(raw, str):
        return _parse_text(raw)
    if isinstance(raw, (list, tuple)) and raw and all(is_tool_call_object(x) for x in raw):
        calls = [call_from_value(tool_call_to_dict(x), i) for i, x in enumerate(raw)]
        return ParseResult(calls, None, "tool_calls")
    if is_tool_call_object(raw):
        return ParseResult([call_from_value(tool_call_to_dict(raw), 0)], None, "tool_calls")
    program = _calls_from_value(raw, depth=0)
    if program is None:
        raise ParseFailure(f"expected a list of calls; got {kind_of(raw)}")
    return ParseResult(program, None, "json")


def _parse_text(text: str) -> ParseResult:
    if len(text) > MAX_TEXT_CHARS:
        raise ParseFailure(f"output too long to be a program ({len(text)} characters; limit {MAX_TEXT_CHARS})")
    if not text.strip():
        raise ParseFailure("expected a list of calls; the output is empty")
    stripped = text.strip()
    if stripped.startswith('"'):  # a JSON string holding the program (double-encoded)
        try:
            inner = json.loads(stripped)
        except ValueError:
            inner = None
        if isinstance(inner, str) and inner.strip() != stripped:
            return _parse_text(inner)

    # Call lines first: a block of nothing but calls is unambiguous, and JSON-looking text inside their
    # string arguments must not be mistaken for the program.
    call_lines = parse_call_lines(text)
    if call_lines is not None:
        return ParseResult(call_lines, None, "call-lines")
    repairs: list[str] = []
    values, first_error = scan_json_values(text, repairs)
    mended = f" (mended: {', '.join(repairs)})" if repairs else ""
    whole = len(values) == 1 and first_error is None and stripped[0] in "[{" and spans_all(stripped)
    if whole and not looks_like_single_call(values[0]):
        program = _calls_from_value(values[0], depth=0)  # the whole answer is JSON: be strict about it
        if program is None:
            raise ParseFailure(f"expected a list of calls; got {kind_of(values[0])}")
        return ParseResult(program, None, "json" + mended)
    programs: list[tuple[str, list[Call]]] = []  # (form, calls) per candidate
    singles: list[Call] = []
    for value in values:
        if looks_like_single_call(value):
            singles.append(call_from_value(value, len(singles)))
            continue
        calls = _calls_from_value(value, depth=0, strict=False)
        if calls is not None:
            programs.append(("json", calls))
    if programs and singles:
        raise ParseFailure("found both a list of calls and separate call objects; answer with one JSON list of calls")
    if len(programs) > 1:
        raise ParseFailure(f"found {len(programs)} separate programs; answer with exactly one JSON list of calls")
    if programs:
        return ParseResult(programs[0][1], None, programs[0][0] + mended)
    if singles:
        if len(singles) > MAX_CALLS:
            raise ParseFailure(f"too many calls ({len(singles)}; limit {MAX_CALLS})")
        return ParseResult(singles, None, ("json-lines" if len(singles) > 1 else "json") + mended)
    if first_error is not None:
        raise ParseFailure(first_error)
    if values:
        raise ParseFailure(f"expected a list of calls; found JSON that is not one ({kind_of(values[0])})")
    raise ParseFailure("expected a list of calls; found prose with no JSON")


def _calls_from_value(value: Any, depth: int, strict: bool = True) -> list[Call] | None:
    """The calls in a decoded JSON value, or None when it is not program-shaped at all.

    Raises ParseFailure when it is program-shaped but broken (so the error names the broken call). Not `strict`
    (JSON embedded in prose), a list counts only if some item looks like a call: models echo scene data too.
    """
    if depth > 3:
        return None
    if isinstance(value, str):
        if depth == 0:
            return None
        result = _parse_text(value)  # {"program": "[...]"}: a program serialised inside a string
        return result.program
    if isinstance(value, (list, tuple)):
        if not value:
            return [] if strict else None
        if not strict and not any(looks_like_single_call(x) or is_tool_call_object(x) for x in value):
            return None
        if not any(isinstance(x, (dict, Call)) or is_tool_call_object(x) for x in value):
            return None
        if len(value) > MAX_CALLS:
            raise ParseFailure(f"too many calls ({len(value)}; limit {MAX_CALLS})")
        return [call_from_value(x, i) for i, x in enumerate(value)]
    if isinstance(value, dict):
        for key in WRAPPER_KEYS:
            if key in value and not looks_like_single_call(value):
                inner = _calls_from_value(value[key], depth + 1, strict)
                if inner is not None:
                    return inner
        if looks_like_single_call(value):
            return [call_from_value(value, 0)]
    return None


def program_to_text(program: list[Call], form: str = "json") -> str:
    """Serialise a program as a model might write it: "json" (one array) or "json-lines" (one call a line)."""
    items = [c.to_json() for c in program]
    if form == "json-lines":
        return "\n".join(json.dumps(i, ensure_ascii=False) for i in items)
    return json.dumps(items, ensure_ascii=False)
