"""Indirect requests: "the person is thirsty" asks for a drink, "I want something to drink" for a hand-over.

A clause with no action word but a need (phrasing.yaml `needs`) becomes a hand-over of the object it names, or
else of "the <category>" the need calls for (so several candidates make the planner ask which). A need clause
next to a clause that says what to do is only the reason for it and is dropped.
"""

from __future__ import annotations

from .frames import NP, Clause
from .lexicon import Reading, words
from .phrasing import rules
from .tokens import Tok


def mark(toks: list[Tok]) -> list[Tok]:
    """Need words the lexicon does not know get a `need` reading (the parser passes over it)."""
    needs = rules()["needs"]
    return [Tok(t.text, [Reading("need", needs[t.text])]) if t.text in needs and t.has("unknown") else t
            for t in toks]


def _need(c: Clause) -> str | None:
    needs = rules()["needs"]
    return next((needs[w] for w in c.text.split() if w in needs), None)


def _wish(c: Clause) -> bool:
    text = f" {c.text} "
    return any(f" {' '.join(words(w))} " in text for w in rules()["wish_words"])


def apply(clauses: list[Clause]) -> list[Clause]:
    acting = any((c.verb or c.unsupported) and not _need(c) for c in clauses)
    out: list[Clause] = []
    for c in clauses:
        cat = _need(c)
        if c.verb is not None or c.unsupported or not (cat or (_wish(c) and c.objects)):
            out.append(c)
            continue
        if not c.objects and acting:
            continue  # "I'm hungry, could you hand me the apple": the need is the reason, not a request
        c.verb, c.verb_word = "feed", "give"
        # "the lady is thirsty": an unknown noun there is the person, not something to hand over
        c.objects = [np for np in c.objects if np.head[0] != "unknown"]
        if not c.objects:
            c.objects = [NP(text=f"the {cat}", det="definite", head=("category", cat))]
        c.dests = [d for d in c.dests if d.place == "user"]
        out.append(c)
    return out
