"""Programs written as function-call lines: `grasp_object(name='Cube1', lift_height=0.15)`, one per line.

Small models write this instead of JSON, and it is the form `describe.py` shows users. A block counts only when
every non-empty line of it is one such call (optionally numbered "1." and ending in ";"), so prose that merely
mentions a call ("I could call grasp_object(name='Apple') but...") is never taken for a program. Values are
JSON or Python literals (single-quoted strings with Python escapes, True / False / None, inf / nan), read by the
small recursive-descent reader below; nothing is evaluated.
"""

from __future__ import annotations

import json
from typing import Any

from .errors import SkillComposerError
from .model import Call

MAX_DEPTH = 20
_WORDS = {"true": True, "false": False, "null": None, "True": True, "False": False, "None": None,
          "inf": float("inf"), "nan": float("nan")}
_ESCAPES = {"\\": "\\", "'": "'", '"': '"', "n": "\n", "r": "\r", "t": "\t", "0": "\0", "a": "\a", "b": "\b",
            "f": "\f", "v": "\v"}


class _NoCall(SkillComposerError):
    pass


def parse_call_lines(text: str) -> list[Call] | None:
    """The calls in the text's one call block (a fenced block or the whole text), or None if there is none."""
    found = [calls for calls in (_block_calls(b) for b in _blocks(text)) if calls]
    return found[0] if len(found) == 1 else None


def _blocks(text: str) -> list[str]:
    parts = text.split("```")
    if len(parts) < 3:
        return [text]
    blocks = []
    for inside in parts[1::2]:  # odd parts are inside fences; drop the language tag line
        first, _, rest = inside.partition("\n")
        blocks.append(rest if first.strip().isidentifier() or not first.strip() else inside)
    return blocks


def _block_calls(block: str) -> list[Call] | None:
    calls = []
    for line in block.splitlines():
        line = line.strip()
        if not line:
            continue
        try:
            calls.append(_Reader(_strip_numbering(line)).call())
        except (_NoCall, RecursionError, ValueError):
            return None
    return calls or None


def _strip_numbering(line: str) -> str:
    head, dot, rest = line.partition(".")
    if dot and head.isdigit():
        return rest.strip()
    return line


class _Reader:
    def __init__(self, text: str):
        self.s = text.rstrip(";").rstrip()
        self.i = 0

    def call(self) -> Call:
        name = self._ident()
        self._expect("(")
        args: dict[str, Any] = {}
        self._ws()
        while not self._peek(")"):
            key = self._ident()
            self._expect("=")
            if key in args:
                raise _NoCall
            args[key] = self._value(0)
            self._ws()
            if not self._peek(")"):
                self._expect(",")
                self._ws()
        self._expect(")")
        if self.i != len(self.s):
            raise _NoCall
        return Call(name, args)

    def _value(self, depth: int) -> Any:
        if depth > MAX_DEPTH:
            raise _NoCall
        self._ws()
        ch = self.s[self.i:self.i + 1]
        if ch in ("'", '"'):
            return self._string(ch)
        if ch == "[":
            return self._list(depth)
        if ch == "{":
            return self._dict(depth)
        return self._scalar()

    def _list(self, depth: int) -> list[Any]:
        self.i += 1
        out = []
        self._ws()
        while not self._peek("]"):
            out.append(self._value(depth + 1))
            self._ws()
            if not self._peek("]"):
                self._expect(",")
                self._ws()
        self.i += 1
        return out

    def _dict(self, depth: int) -> dict[str, Any]:
        self.i += 1
        out: dict[str, Any] = {}
        self._ws()
        while not self._peek("}"):
            key = self._value(depth + 1)
            if not isinstance(key, str):
                raise _NoCall
            self._ws()
            self._expect(":")
            out[key] = self._value(depth + 1)
            self._ws()
            if not self._peek("}"):
                self._expect(",")
                self._ws()
        self.i += 1
        return out

    def _scalar(self) -> Any:
        j = self.i
        while j < len(self.s) and (self.s[j].isalnum() or self.s[j] in "+-._"):
            j += 1
        word = self.s[self.i:j]
        if not word:
            raise _NoCall
        self.i = j
        if word in _WORDS:
            return _WORDS[word]
        if word in ("-inf", "+inf"):
            return float(word)
        try:
            return json.loads(word)  # JSON's number grammar: 1, -0.5, 1e+16 (not 1_000 or 0x1f)
        except ValueError:
            raise _NoCall from None

    def _string(self, quote: str) -> str:
        self.i += 1
        out = []
        while self.i < len(self.s):
            ch = self.s[self.i]
            if ch == quote:
                self.i += 1
                return "".join(out)
            if ch == "\\":
                out.append(self._escape())
                continue
            out.append(ch)
            self.i += 1
        raise _NoCall

    def _escape(self) -> str:
        code = self.s[self.i + 1:self.i + 2]
        if code in _ESCAPES:
            self.i += 2
            return _ESCAPES[code]
        width = {"x": 2, "u": 4, "U": 8}.get(code)
        digits = self.s[self.i + 2:self.i + 2 + width] if width else ""
        if not width or len(digits) != width or any(c not in "0123456789abcdefABCDEF" for c in digits):
            raise _NoCall
        self.i += 2 + width
        point = int(digits, 16)
        if point > 0x10FFFF:
            raise _NoCall
        return chr(point)

    def _ident(self) -> str:
        self._ws()
        j = self.i
        while j < len(self.s) and (self.s[j].isalnum() or self.s[j] == "_"):
            j += 1
        word = self.s[self.i:j]
        if not word.isidentifier():
            raise _NoCall
        self.i = j
        return word

    def _ws(self) -> None:
        while self.i < len(self.s) and self.s[self.i] in " \t":
            self.i += 1

    def _peek(self, ch: str) -> bool:
        if self.i >= len(self.s):
            raise _NoCall
        return self.s[self.i] == ch

    def _expect(self, ch: str) -> None:
        self._ws()
        if not self._peek(ch):
            raise _NoCall
        self.i += 1
