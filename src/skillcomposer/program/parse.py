"""Read a program out of whatever a model produced: text, a decoded JSON value, or OpenAI tool_calls.

Text is scanned for JSON values with `json.JSONDecoder.raw_decode` starting at each '[' / '{' (no regex): a
bracket-aware pre-scan finds where each value would end, so truncated output is reported as truncated instead of
being salvaged into a shorter program, and prose such as "[x, y, z]" is skipped. Among the values found, the ones
shaped like calls make the program:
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
from .errors import SkillComposerError
from .jsonrepair import repair
from .model import Call

MAX_TEXT_CHARS = 200_000  # a 60-call program in indented JSON is about 10k characters
MAX_DEPTH = 40  # nesting of brackets / containers; programs need about 4
MAX_CALLS = 10_000  # the validator enforces the real program-length limit; this only bounds work
_SCAN_BUDGET_FACTOR = 50  # bracket-matching steps allowed per input character (guards against O(n^2) prose)

FUNCTION_KEYS = ("function", "name", "tool", "function_name", "tool_name")
ARG_KEYS = ("args", "arguments", "parameters", "params", "input", "kwargs")
WRAPPER_KEYS = ("steps", "program", "calls", "tool_calls", "actions", "plan", "commands", "functions", "code")
# Keys a model adds to a call that carry no argument; dropped when arguments are written inline.
META_KEYS = frozenset({"id", "type", "index", "comment", "comments", "description", "reason", "reasoning",
                       "thought", "note", "notes", "explanation", "step", "why", "call_id"})

_DECODER = json.JSONDecoder()


@dataclass(frozen=True)
class ParseResult:
    program: list[Call] | None
    error: str | None = None
    form: str = ""  # how the program was written: "json", "json-lines", "tool_calls", ... (for traces)

    @property
    def ok(self) -> bool:
        return self.program is not None


class _Fail(SkillComposerError):
    """An internal signal carrying the user-facing message."""


def parse_program(raw: Any) -> ParseResult:
    try:
        return _parse(raw)
    except _Fail as e:
        return ParseResult(None, str(e))
    except RecursionError:
        return ParseResult(None, f"input nested too deeply (limit {MAX_DEPTH} levels)")
    except Exception as e:  # never raise on model output; say what broke
        return ParseResult(None, f"could not read the program: {type(e).__name__}: {e}")


def _parse(raw: Any) -> ParseResult:
    if isinstance(raw, (bytes, bytearray)):
        raw = bytes(raw).decode("utf-8", errors="replace")
    if isinstance(raw, str):
        return _parse_text(raw)
    if isinstance(raw, (list, tuple)) and raw and all(_is_tool_call_object(x) for x in raw):
        calls = [_call_from_value(_tool_call_to_dict(x), i) for i, x in enumerate(raw)]
        return ParseResult(calls, None, "tool_calls")
    if _is_tool_call_object(raw):
        return ParseResult([_call_from_value(_tool_call_to_dict(raw), 0)], None, "tool_calls")
    program = _calls_from_value(raw, depth=0)
    if program is None:
        raise _Fail(f"expected a list of calls; got {_describe_value(raw)}")
    return ParseResult(program, None, "json")


# ---------------------------------------------------------------- text


def _parse_text(text: str) -> ParseResult:
    if len(text) > MAX_TEXT_CHARS:
        raise _Fail(f"output too long to be a program ({len(text)} characters; limit {MAX_TEXT_CHARS})")
    if not text.strip():
        raise _Fail("expected a list of calls; the output is empty")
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
    values, first_error = _scan_json_values(text, repairs)
    mended = f" (mended: {', '.join(repairs)})" if repairs else ""
    whole = len(values) == 1 and first_error is None and stripped[0] in "[{" and _spans_all(stripped)
    if whole and not _looks_like_single_call(values[0]):
        program = _calls_from_value(values[0], depth=0)  # the whole answer is JSON: be strict about it
        if program is None:
            raise _Fail(f"expected a list of calls; got {_describe_value(values[0])}")
        return ParseResult(program, None, "json" + mended)
    programs: list[tuple[str, list[Call]]] = []  # (form, calls) per candidate
    singles: list[Call] = []
    for value in values:
        if _looks_like_single_call(value):
            singles.append(_call_from_value(value, len(singles)))
            continue
        calls = _calls_from_value(value, depth=0, strict=False)
        if calls is not None:
            programs.append(("json", calls))
    if programs and singles:
        raise _Fail("found both a list of calls and separate call objects; answer with one JSON list of calls")
    if len(programs) > 1:
        raise _Fail(f"found {len(programs)} separate programs; answer with exactly one JSON list of calls")
    if programs:
        return ParseResult(programs[0][1], None, programs[0][0] + mended)
    if singles:
        if len(singles) > MAX_CALLS:
            raise _Fail(f"too many calls ({len(singles)}; limit {MAX_CALLS})")
        return ParseResult(singles, None, ("json-lines" if len(singles) > 1 else "json") + mended)
    if first_error is not None:
        raise _Fail(first_error)
    if values:
        raise _Fail(f"expected a list of calls; found JSON that is not one ({_describe_value(values[0])})")
    raise _Fail("expected a list of calls; found prose with no JSON")


def _scan_json_values(text: str, repairs: list[str]) -> tuple[list[Any], str | None]:
    """Every top-level JSON array/object in `text`, in order, plus the first error worth reporting.

    What had to be mended to read a value is added to `repairs`.
    """
    values: list[Any] = []
    first_error: str | None = None
    budget = [_SCAN_BUDGET_FACTOR * len(text) + 10_000]
    pos = 0
    n = len(text)
    next_open = {"[": -1, "{": -1}  # cached next positions: re-finding both from every pos is quadratic
    while pos < n:
        for ch in next_open:
            if next_open[ch] < pos and next_open[ch] != n:
                found = text.find(ch, pos)
                next_open[ch] = n if found < 0 else found
        start = min(next_open.values())
        if start >= n:
            break
        if not _json_like_opening(text, start):  # "[x, y, z]", "{the cube}": cannot start a JSON value
            pos = start + 1
            continue
        end, problem = _match_brackets(text, start, budget)
        if problem == "budget":
            raise _Fail("could not find the program: too many unbalanced brackets in the output")
        if problem == "depth":
            raise _Fail(f"JSON nested deeper than {MAX_DEPTH} levels at {_where(text, start)}")
        if problem == "unclosed":
            # The model stopped mid-program; a shorter salvaged program would do the wrong thing.
            last = max(len(text.rstrip()) - 1, start)  # the last character the model wrote
            raise _Fail(f"JSON truncated at {_where(text, last)} (the {text[start]!r} opened at "
                        f"{_where(text, start)} is never closed)")
        try:
            # Decode just the region: a failed decode of the whole text costs O(len) to locate its error.
            value, stop = _DECODER.raw_decode(text[start:end])
        except json.JSONDecodeError as e:
            mended = _mended(text[start:end])
            if mended is not None:
                values.append(mended[0])
                repairs.extend(x for x in mended[1] if x not in repairs)
                pos = end
                continue
            if first_error is None:
                at = start + e.pos
                first_error = f"invalid JSON at {_where(text, at)}: {e.msg}{_hint(text, at)}"
            pos = end  # nothing inside a broken value is trusted either (it may be half a program)
            continue
        except ValueError as e:  # e.g. an integer with too many digits
            if first_error is None:
                first_error = f"invalid JSON at {_where(text, start)}: {e}"
            pos = end
            continue
        values.append(value)
        pos = start + stop
    return values, first_error


def _mended(region: str) -> tuple[Any, list[str]] | None:
    """The value of a region after mending trailing commas, comments and Python literals, if that suffices."""
    fixed, notes = repair(region)
    if not notes:
        return None
    try:
        value, stop = _DECODER.raw_decode(fixed)
    except ValueError:
        return None
    return (value, notes) if not fixed[stop:].strip() else None


def _match_brackets(text: str, start: int, budget: list[int]) -> tuple[int, str | None]:
    """Index just past the bracket matching text[start], honouring JSON strings.

    Returns (end, None) when balanced, (end, "mismatch") at a wrong closer, (len, "unclosed") at end of text,
    or a limit name ("depth", "budget").
    """
    stack: list[str] = []
    in_string = False
    i = start
    n = len(text)
    closer = {"[": "]", "{": "}"}
    while i < n:
        budget[0] -= 1
        if budget[0] < 0:
            return i, "budget"
        ch = text[i]
        if in_string:
            if ch == "\\":
                i += 2
                continue
            if ch == '"' or ch == "\n":
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in closer:
            stack.append(closer[ch])
            if len(stack) > MAX_DEPTH:
                return i, "depth"
        elif ch in "]}":
            if ch != stack[-1]:
                return i + 1, "mismatch"
            stack.pop()
            if not stack:
                return i + 1, None
        i += 1
    return n, "unclosed"


def _json_like_opening(text: str, start: int) -> bool:
    """Does the bracket at `start` open JSON (rather than prose like "[x, y, z]" or "{the cube}")?"""
    j = start + 1
    while j < len(text) and text[j] in " \t\r\n":
        j += 1
    if j >= len(text):
        return True
    nxt = text[j]
    if text[start] == "{":
        return nxt in "\"}'/"
    return nxt in "[{\"]-0123456789'NI/" or text.startswith(("true", "false", "null", "True", "False", "None"), j)


def _hint(text: str, pos: int) -> str:
    before = text[:pos].rstrip()
    at = text[pos:pos + 1]
    if before.endswith(",") and at in "]}":
        return " (trailing comma)"
    if at == "'":
        return " (JSON needs double quotes)"
    word = text[pos:pos + 5]
    if word.startswith(("True", "False", "None")):
        return " (JSON spells these true, false, null)"
    return ""


def _where(text: str, pos: int) -> str:
    line = text.count("\n", 0, pos) + 1
    col = pos - (text.rfind("\n", 0, pos) + 1) + 1
    return f"line {line} column {col}"


# ---------------------------------------------------------------- JSON values → calls


def _spans_all(stripped: str) -> bool:
    try:
        _, stop = _DECODER.raw_decode(stripped, 0)
    except ValueError:
        return False
    return stop == len(stripped)


def _calls_from_value(value: Any, depth: int, strict: bool = True) -> list[Call] | None:
    """The calls in a decoded JSON value, or None when it is not program-shaped at all.

    Raises _Fail when it is program-shaped but broken (so the error names the broken call). Not `strict`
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
        if not strict and not any(_looks_like_single_call(x) or _is_tool_call_object(x) for x in value):
            return None
        if not any(isinstance(x, (dict, Call)) or _is_tool_call_object(x) for x in value):
            return None
        if len(value) > MAX_CALLS:
            raise _Fail(f"too many calls ({len(value)}; limit {MAX_CALLS})")
        return [_call_from_value(x, i) for i, x in enumerate(value)]
    if isinstance(value, dict):
        for key in WRAPPER_KEYS:
            if key in value and not _looks_like_single_call(value):
                inner = _calls_from_value(value[key], depth + 1, strict)
                if inner is not None:
                    return inner
        if _looks_like_single_call(value):
            return [_call_from_value(value, 0)]
    return None


def _looks_like_single_call(value: Any) -> bool:
    if not isinstance(value, dict):
        return False
    fn = value.get("function")
    if isinstance(fn, str) or (isinstance(fn, dict) and isinstance(fn.get("name"), str)):
        return True
    for key in FUNCTION_KEYS[1:]:
        if isinstance(value.get(key), str):
            others = set(value) - {key} - META_KEYS
            # {"name": "Cup"} alone is an argument object, not a call (the seed's runs hold such lines)
            return others <= set(ARG_KEYS) and (bool(others) or key != "name")
    return _single_key_call(value) is not None


def _single_key_call(value: dict) -> tuple[str, Any] | None:
    """{"grasp_object": {"name": "Cube1"}}: the function name as the only key."""
    if len(value) != 1:
        return None
    (key, args), = value.items()
    reserved = (*WRAPPER_KEYS, *ARG_KEYS, *FUNCTION_KEYS)
    if isinstance(key, str) and key.isidentifier() and key not in reserved and isinstance(args, dict):
        return key, args
    return None


def _call_from_value(value: Any, index: int) -> Call:
    label = f"call {index + 1}"
    if isinstance(value, Call):  # already a program (e.g. from the offline planner)
        value = {"function": value.function, "args": value.args}
    if _is_tool_call_object(value):
        value = _tool_call_to_dict(value)
    if not isinstance(value, dict):
        raise _Fail(f"{label} is {_describe_value(value)}, not a call object like "
                    '{"function": "grasp_object", "args": {"name": "Cube1"}}')
    fn_value = value.get("function")
    if isinstance(fn_value, dict):  # OpenAI tool call: {"type": "function", "function": {"name", "arguments"}}
        inner = dict(fn_value)
        if "id" in value:
            inner.setdefault("id", value["id"])
        value = inner
    name_key = next((k for k in FUNCTION_KEYS if isinstance(value.get(k), str)), None)
    if name_key is None:
        single = _single_key_call(value)
        if single is not None:
            return Call(single[0], _json_args(single[1], label, single[0]))
        present = next((k for k in FUNCTION_KEYS if k in value), None)
        if present is not None:
            raise _Fail(f"{label}: '{present}' must be the function name as a string, got "
                        f"{_describe_value(value[present])}")
        raise _Fail(f"{label} has no 'function' name (keys: {', '.join(map(str, list(value)[:6])) or 'none'})")
    function = value[name_key].strip()
    if not function:
        raise _Fail(f"{label} has an empty 'function' name")
    arg_key = next((k for k in ARG_KEYS if k in value), None)
    if arg_key is not None:
        args = value[arg_key]
        if isinstance(args, str):
            args = _decode_args_string(args, label, function)
    else:  # arguments written inline next to the name
        args = {k: v for k, v in value.items() if k != name_key and k not in META_KEYS}
    return Call(function, _json_args(args, label, function))


def _decode_args_string(text: str, label: str, function: str) -> Any:
    if not text.strip():
        return {}
    try:
        return json.loads(text)
    except ValueError as e:
        where = f"line {e.lineno} column {e.colno}: {e.msg}" if isinstance(e, json.JSONDecodeError) else str(e)
        raise _Fail(f"{label} ({function}): its arguments string is not valid JSON ({where})") from None


def _json_args(args: Any, label: str, function: str) -> dict[str, Any]:
    if args is None:
        return {}
    if isinstance(args, (list, tuple)) and not args:
        return {}
    if not isinstance(args, dict):
        raise _Fail(f"{label} ({function}): arguments must be an object of name: value, got {_describe_value(args)}")
    out = {}
    for k, v in args.items():
        if not isinstance(k, str):
            raise _Fail(f"{label} ({function}): argument names must be strings, got {k!r:.40}")
        out[k] = _json_value(v, f"{label} ({function}) argument '{k}'", 0)
    return out


def _json_value(v: Any, label: str, depth: int) -> Any:
    """A copy of `v` as plain JSON data; rejects anything else (sets, objects, cycles via depth)."""
    if depth > MAX_DEPTH:
        raise _Fail(f"{label} is nested deeper than {MAX_DEPTH} levels")
    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    if isinstance(v, (list, tuple)):
        return [_json_value(x, label, depth + 1) for x in v]
    if isinstance(v, dict):
        if not all(isinstance(k, str) for k in v):
            raise _Fail(f"{label} has a non-string key")
        return {k: _json_value(x, label, depth + 1) for k, x in v.items()}
    raise _Fail(f"{label} is not a JSON value ({type(v).__name__})")


# ---------------------------------------------------------------- OpenAI tool_calls objects


def _is_tool_call_object(x: Any) -> bool:
    """An SDK object (or dict) with .function.name, as in ChatCompletionMessage.tool_calls."""
    if isinstance(x, dict):
        fn = x.get("function")
        return isinstance(fn, dict) and isinstance(fn.get("name"), str)
    if isinstance(x, (str, bytes, list, tuple, int, float, bool)) or x is None:
        return False
    fn = getattr(x, "function", None)
    return fn is not None and isinstance(getattr(fn, "name", None), str)


def _tool_call_to_dict(x: Any) -> dict[str, Any]:
    if isinstance(x, dict):
        return x
    fn = x.function
    return {"id": getattr(x, "id", None), "function": {"name": fn.name, "arguments": getattr(fn, "arguments", None)}}


def _describe_value(v: Any) -> str:
    if isinstance(v, bool) or v is None:
        return json.dumps(v)
    if isinstance(v, (int, float)):
        return f"the number {v!r}"
    if isinstance(v, str):
        return f"the string {v[:40]!r}"
    if isinstance(v, (list, tuple)):
        return f"a list of {len(v)} item{'s' if len(v) != 1 else ''}"
    if isinstance(v, dict):
        keys = ", ".join(repr(k) for k in list(v)[:5])
        return f"an object with keys {keys}" if keys else "an empty object"
    return f"a {type(v).__name__}"


def program_to_text(program: list[Call], form: str = "json") -> str:
    """Serialise a program as a model might write it: "json" (one array) or "json-lines" (one call a line)."""
    items = [c.to_json() for c in program]
    if form == "json-lines":
        return "\n".join(json.dumps(i, ensure_ascii=False) for i in items)
    return json.dumps(items, ensure_ascii=False)
