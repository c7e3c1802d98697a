"""The normalising pass before tagging: contractions, filler, result clauses and spelling, by the rules in
phrasing.yaml. It returns the words the tagger reads, what it changed (for the reply) and, when a misspelt word
could be two different known words, the question to ask instead of guessing."""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

import yaml

from .lexicon import Lexicon, words
from .scene import Scene
from .spelling import Speller, common_english
from .tokens import _single, _split_unknown_hyphens, scene_phrases


@functools.cache
def rules() -> dict[str, Any]:
    data = yaml.safe_load(resources.files("skillcomposer.planner").joinpath("phrasing.yaml").read_text())
    if not isinstance(data, dict):
        raise TypeError("phrasing.yaml must hold a mapping")
    return data


@dataclass
class Prepared:
    words: list[str]
    notes: list[str] = field(default_factory=list)
    question: str | None = None


def expand_contractions(text: str) -> str:
    text = text.lower().replace("\u2019", "'").replace("\u2018", "'")
    table = rules()["contractions"]
    for short in sorted(table, key=len, reverse=True):  # whole words ("can't") before endings ("n't")
        if short.startswith(("'", "n'")):
            text = re.sub(rf"(?<=[a-z]){re.escape(short)}\b", table[short], text)
        else:
            text = re.sub(rf"\b{re.escape(short)}\b", table[short], text)
    return text


def _phrases(items: list[str]) -> list[list[str]]:
    return sorted((words(p) for p in items), key=len, reverse=True)


def _match(ws: list[str], i: int, options: list[list[str]]) -> int:
    """The length of the longest option that starts at ws[i] (0 when none does)."""
    return next((len(p) for p in options if ws[i:i + len(p)] == p), 0)


def drop_phrases(ws: list[str], phrases: list[list[str]]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(ws):
        n = _match(ws, i, phrases)
        if n:
            i += n
        else:
            out.append(ws[i])
            i += 1
    return out


def drop_result_clauses(ws: list[str]) -> list[str]:
    """'so that it stands to the right of' -> 'to the right of': marker + subject + posture verb go."""
    r = rules()["result_clause"]
    markers, subjects, verbs = _phrases(r["markers"]), _phrases(r["subjects"]), _phrases(r["verbs"])
    out: list[str] = []
    i = 0
    while i < len(ws):
        m = _match(ws, i, markers)
        s = _match(ws, i + m, subjects) if m else 0
        v = _match(ws, i + m + s, verbs) if s else 0
        if m and s and v:
            i += m + s + v
            # "... so that it stands on it": the relation points back at the landmark already named
            rest = next((k for k in range(i, min(i + 3, len(ws))) if ws[k] in ",.;!?"), len(ws))
            if rest - i <= 3 and rest > i and ws[rest - 1] in {w for p in subjects for w in p}:
                i = rest
            continue
        out.append(ws[i])
        i += 1
    return out


def vocabulary(lex: Lexicon, table) -> set[str]:
    r = rules()
    vocab = {w for phrase in table for w in phrase}
    vocab |= set(lex.data["lemmas"]) | set(r["needs"]) | {w for p in r["wish_words"] for w in words(p)}
    vocab |= {w for ws in r["arrangements"].values() for w in ws}
    return vocab


def scene_words(scene: Scene) -> set[str]:
    out: set[str] = set()
    for o in scene.objects.values():
        out |= set(words(o.name)) | {o.type}
        out |= {w for v in (o.color, o.shape) if v for w in words(v)}
        out |= {w for c in o.categories for w in words(c)}
    return out


def prepare(text: str, lex: Lexicon, scene: Scene) -> Prepared:
    r = rules()
    table = scene_phrases(lex, scene)
    ws = _split_unknown_hyphens(words(expand_contractions(text)), table, lex)
    filler = set(r["filler_words"])
    ws = drop_result_clauses([w for w in drop_phrases(ws, _phrases(r["filler_phrases"])) if w not in filler])
    vocab = vocabulary(lex, table)
    cfg = r["spelling"]
    speller = Speller(vocab, scene_words(scene), int(cfg["min_length"]), int(cfg["long_word"]),
                      common_english(int(cfg["english_min_count"])))
    out = Prepared([])
    for w in ws:
        if w in vocab or not w.isalpha() or _single(w, table, lex) is not None:
            out.words.append(w)
            continue
        fix = speller.correct(w)
        if fix.best is not None:
            out.notes.append(f"I read '{w}' as '{fix.best}'.")
            out.words.append(fix.best)
        elif fix.tied and out.question is None:
            out.question = f"Did you mean {' or '.join(repr(t) for t in fix.tied)} by '{w}'?"
            out.words.append(w)
        else:
            out.words.append(w)
    return out
