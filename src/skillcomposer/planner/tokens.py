"""Tagging: a sentence becomes tokens, each with every reading the lexicon (plus the scene's own names) allows."""

from __future__ import annotations

from dataclasses import dataclass

from .lexicon import Lexicon, Reading, words
from .scene import Scene, name_key


@dataclass
class Tok:
    text: str
    readings: list[Reading]

    def has(self, kind: str) -> bool:
        return any(r.kind == kind for r in self.readings)

    def get(self, kind: str) -> Reading | None:
        return next((r for r in self.readings if r.kind == kind), None)

    def value(self, kind: str):
        r = self.get(kind)
        return None if r is None else r.value

    @property
    def only_stop(self) -> bool:
        return all(r.kind == "stop" for r in self.readings)

    def __repr__(self) -> str:
        return f"{self.text}<{'|'.join(r.kind for r in self.readings)}>"


def scene_phrases(lex: Lexicon, scene: Scene) -> dict[tuple[str, ...], list[Reading]]:
    """The lexicon's phrases plus this scene's object names, kinds, shapes and categories."""
    table = {k: list(v) for k, v in lex.phrases.items()}

    def add(phrase: tuple[str, ...], reading: Reading, first: bool = False) -> None:
        bucket = table.setdefault(phrase, [])
        if reading not in bucket:
            bucket.insert(0, reading) if first else bucket.append(reading)

    for o in scene.objects.values():
        add(tuple(words(o.name)), Reading("name", o.name), first=True)
        add((name_key(o.name),), Reading("name", o.name), first=True)
        add((o.type,), Reading("noun", o.type))
        if o.shape:
            add((o.shape.lower(),), Reading("shape", o.shape.lower()))
        for c in o.categories:
            add(tuple(words(c)), Reading("category", c))
    return table


def tag(text: str, lex: Lexicon, scene: Scene, ws: list[str] | None = None) -> list[Tok]:
    """Tokens of `text`, or of its words `ws` when a normalising pass (phrasing.py) already split them."""
    table = scene_phrases(lex, scene)
    max_len = max(len(k) for k in table)
    ws = _split_unknown_hyphens(words(text) if ws is None else ws, table, lex)
    out: list[Tok] = []
    i = 0
    while i < len(ws):
        for k in range(min(max_len, len(ws) - i), 0, -1):
            phrase = tuple(ws[i:i + k])
            readings = table.get(phrase)
            if readings is None and k == 1:
                readings = _single(ws[i], table, lex)
            if readings and k > 1 and _is_number(phrase[-1]) and i + k < len(ws) and any(
                    r.kind == "unit" for r in table.get((ws[i + k],), [])):
                continue  # "the red cube 2 inches forward": the number is a distance, not part of "Cube 2"
            if readings:
                out.append(Tok(" ".join(phrase), list(readings)))
                i += k
                break
        else:
            w = ws[i]
            if _is_number(w):
                out.append(Tok(w, [Reading("num", float(w))]))
            elif w in ",;:":
                out.append(Tok(w, [Reading("comma")]))
            elif w in ".!?":
                out.append(Tok(w, [Reading("period")]))
            else:
                out.append(Tok(w, [Reading("unknown", w)]))
            i += 1
    return out


def _single(w: str, table, lex: Lexicon) -> list[Reading] | None:
    """Readings of an inflected word: its lemma's, with nouns marked plural."""
    for form in (lex.lemma(w), lex.singular(w)):
        if form != w and (form,) in table:
            readings = []
            for r in table[(form,)]:
                if r.kind in ("noun", "category", "shape", "generic") and form == lex.singular(w):
                    readings.append(Reading(r.kind, r.value))
                    readings.append(Reading("plural"))
                else:
                    readings.append(r)
            return readings
    if w.endswith("ing") and len(w) > 5:  # a gerund whose lemma is a known verb: "placing" -> "place"
        for stem in (w[:-3], w[:-3] + "e", w[:-4]):
            if (stem,) in table and any(r.kind in ("verb", "unsupported") for r in table[(stem,)]):
                return [r for r in table[(stem,)] if r.kind in ("verb", "unsupported")]
    return None


def _split_unknown_hyphens(ws: list[str], table, lex: Lexicon) -> list[str]:
    out: list[str] = []
    for w in ws:
        if "-" in w and (w,) not in table and _single(w, table, lex) is None:
            out.extend(p for p in w.split("-") if p)
        else:
            out.append(w)
    return out


def _is_number(w: str) -> bool:
    try:
        float(w)
        return True
    except ValueError:
        return False
