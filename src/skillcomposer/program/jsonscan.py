"""Find the JSON values in a model's text, without regexes and without salvaging truncated output.

`scan_json_values` starts `json.JSONDecoder.raw_decode` at each '[' / '{' that can open JSON: a bracket-aware
pre-scan finds where each value would end, so a value the model never closed is reported as truncated (a shorter
salvaged program would do the wrong thing) and prose such as "[x, y, z]" is skipped. Regions that fail to decode
are mended once (trailing commas, comments, Python literals: `jsonrepair`) before they count as errors.
"""

from __future__ import annotations

import json
from typing import Any

from .errors import ParseFailure
from .jsonrepair import repair

MAX_DEPTH = 40  # nesting of brackets / containers; programs need about 4
_SCAN_BUDGET_FACTOR = 50  # bracket-matching steps allowed per input character (guards against O(n^2) prose)

DECODER = json.JSONDecoder()


def scan_json_values(text: str, repairs: list[str]) -> tuple[list[Any], str | None]:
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
        for ch, at in next_open.items():
            if at < pos and at != n:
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
            raise ParseFailure("could not find the program: too many unbalanced brackets in the output")
        if problem == "depth":
            raise ParseFailure(f"JSON nested deeper than {MAX_DEPTH} levels at {_where(text, start)}")
        if problem == "unclosed":
            # The model stopped mid-program; a shorter salvaged program would do the wrong thing.
            last = max(len(text.rstrip()) - 1, start)  # the last character the model wrote
            raise ParseFailure(f"JSON truncated at {_where(text, last)} (the {text[start]!r} opened at "
                        f"{_where(text, start)} is never closed)")
        try:
            # Decode just the region: a failed decode of the whole text costs O(len) to locate its error.
            value, stop = DECODER.raw_decode(text[start:end])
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
        value, stop = DECODER.raw_decode(fixed)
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


def spans_all(stripped: str) -> bool:
    try:
        _, stop = DECODER.raw_decode(stripped, 0)
    except ValueError:
        return False
    return stop == len(stripped)
