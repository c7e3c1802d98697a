"""Arrangement nouns: "put the cubes in a stack", "make a tower out of the blocks" mean "stack the cubes".

A noun from phrasing.yaml `arrangements`, after a determiner, names what the clause's verb should make of its
objects: the verb becomes that arrangement's verb, and the noun with its determiner and joining word go.
"""

from __future__ import annotations

from .lexicon import Reading
from .phrasing import rules
from .tokens import Tok


def _arrangement(t: Tok) -> str | None:
    for verb, nouns in rules()["arrangements"].items():
        if t.text in nouns:
            return verb
    return None


def rewrite(toks: list[Tok]) -> list[Tok]:
    links = set(rules()["arrangement_links"])
    out = list(toks)
    k = 1
    while k < len(out):
        verb = _arrangement(out[k])
        if verb is None or not out[k - 1].has("det"):
            k += 1
            continue
        v = next((j for j in range(k - 2, -1, -1) if out[j].has("verb") and (j == 0 or not out[j - 1].has("det"))
                  or out[j].has("break") or out[j].has("period")), None)
        if v is None or not out[v].has("verb"):
            k += 1
            continue
        lo, hi = k - 1, k + 1
        if lo - 1 > v and out[lo - 1].text in links:
            lo -= 1
        elif hi < len(out) and out[hi].text in links:
            hi += 1
        elif out[v].value("verb") != "make":
            k += 1  # "put the apple on the stack": a stack already there, a destination
            continue
        out[v] = Tok(out[v].text, [Reading("verb", verb)])
        del out[lo:hi]
        k = lo
    return out
