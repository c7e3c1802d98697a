"""Mend the small, unambiguous slips models make in JSON: trailing commas, // and /* */ comments, and Python's
True / False / None. Nothing else is guessed (single quotes, for one, are left as errors: an apostrophe inside a
string makes them ambiguous). Works outside strings only, character by character; no regex.
"""

from __future__ import annotations

_PY_WORDS = {"True": "true", "False": "false", "None": "null"}


def repair(text: str) -> tuple[str, list[str]]:
    """The mended text and what was mended ([] when nothing was)."""
    out: list[str] = []
    notes: list[str] = []
    i, n = 0, len(text)
    in_string = False
    while i < n:
        ch = text[i]
        if in_string:
            out.append(ch)
            if ch == "\\" and i + 1 < n:
                out.append(text[i + 1])
                i += 2
                continue
            if ch == '"':
                in_string = False
            i += 1
            continue
        if ch == '"':
            in_string = True
            out.append(ch)
            i += 1
        elif text.startswith("//", i):
            end = text.find("\n", i)
            i = n if end < 0 else end
            _note(notes, "comment")
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            if end < 0:
                return text, []  # an unclosed comment: leave the error to the JSON decoder
            i = end + 2
            _note(notes, "comment")
        elif ch == ",":
            j = i + 1
            while j < n and text[j] in " \t\r\n":
                j += 1
            if j < n and text[j] in "]}":
                _note(notes, "trailing comma")
            else:
                out.append(ch)
            i += 1
        elif ch.isalpha() and not (i and (text[i - 1].isalnum() or text[i - 1] == "_")):
            j = i
            while j < n and (text[j].isalnum() or text[j] == "_"):
                j += 1
            word = text[i:j]
            if word in _PY_WORDS:
                out.append(_PY_WORDS[word])
                _note(notes, f"{word} written as {_PY_WORDS[word]}")
            else:
                out.append(word)
            i = j
        else:
            out.append(ch)
            i += 1
    return "".join(out), notes


def _note(notes: list[str], what: str) -> None:
    if what not in notes:
        notes.append(what)
