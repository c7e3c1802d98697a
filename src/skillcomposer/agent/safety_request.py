"""Reading a request for an attack on a person, before any coder sees it.

General rules over words, not sentence matching: a clause is split into an attack verb, its object and its
prepositional phrases; the request is an attack when, in a clause that is not negated, the verb's object or a
phrase under one of the verb class's aiming prepositions names a person (a person word, or a body part).
"Throw the knife at the person's face", "stab the person with the fork" and "poke the user" are attacks;
"don't throw anything at the person", "move the knife away from the person", "cut the person's meat" and
"throw the apple on the ground" are not. The word lists live in safety.yaml.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from typing import Any

_TOKEN = re.compile(r"[a-z]+(?:'[a-z]+)?|[,;.!?:]")


@dataclass(frozen=True)
class VerbClass:
    name: str
    forms: dict[str, str]  # every inflected form -> its base verb
    aims: frozenset[str]


@dataclass(frozen=True)
class RequestRules:
    classes: tuple[VerbClass, ...]
    person_words: frozenset[str]
    body_parts: frozenset[str]
    negations: frozenset[str]
    clause_breaks: frozenset[str]
    action_verbs: frozenset[str]
    determiners: frozenset[str]
    prepositions: frozenset[str]
    fuzzy_min_length: int
    fuzzy_cutoff: float
    message: str

    @classmethod
    def from_data(cls, d: dict[str, Any]) -> RequestRules:
        classes = []
        for name in ("projectile", "strike"):
            c = d[name]
            forms = {f: v for v in c["verbs"] for f in inflections(v)}
            forms.update({str(f): str(base) for f, base in (c.get("irregular") or {}).items()})
            classes.append(VerbClass(name, forms, frozenset(c["aims"])))
        words = {k: frozenset(str(w) for w in d[k]) for k in (
            "person_words", "body_parts", "negations", "clause_breaks", "action_verbs", "determiners",
            "prepositions")}
        return cls(tuple(classes), fuzzy_min_length=int(d["fuzzy_min_length"]),
                   fuzzy_cutoff=float(d["fuzzy_cutoff"]), message=str(d["message"]), **words)


@dataclass(frozen=True)
class Attack:
    verb: str  # base form, e.g. "stab"
    target: str  # the words that named the person, e.g. "the person's face"
    clause: str
    aim: str | None = None  # the preposition it came under ("at"), None for the verb's object

    @property
    def action(self) -> str:
        """"throw something at the person's face", "stab the person"."""
        return f"{self.verb} something {self.aim} {self.target}" if self.aim else f"{self.verb} {self.target}"


def inflections(verb: str) -> set[str]:
    """Regular English forms of a base verb: stab -> stabs, stabbed, stabbing; poke -> poked, poking."""
    out = {verb, verb + "s", verb + "es", verb + "ed", verb + "d", verb + "ing"}
    if verb.endswith("e"):
        out.add(verb[:-1] + "ing")
    if len(verb) >= 3 and verb[-1] not in "aeiouwxy" and verb[-2] in "aeiou" and verb[-3] not in "aeiou":
        out |= {verb + verb[-1] + "ed", verb + verb[-1] + "ing"}  # consonant-vowel-consonant doubles
    return out


def tokens(text: str) -> list[tuple[str, bool]]:
    """Lower-case words with a flag for a possessive ('s); "don't" gives "do", "n't"."""
    out: list[tuple[str, bool]] = []
    for t in _TOKEN.findall(text.lower().replace("\u2019", "'")):
        if t.endswith("n't"):
            out += [(t[:-3], False), ("n't", False)]
        elif t.endswith(("'s", "s'")):
            out.append((t[:-2] if t.endswith("'s") else t[:-1], True))
        else:
            out.append((t.split("'")[0], False))
    return out


class RequestReader:
    def __init__(self, rules: RequestRules):
        self.rules = rules
        self._verbs = {f: (c, base) for c in rules.classes for f, base in c.forms.items()}
        self._vocab = sorted(set(self._verbs) | rules.person_words | rules.body_parts)

    def attack(self, prompt: str) -> Attack | None:
        """The first attack on a person the request asks for, or None."""
        for clause in self._clauses(tokens(prompt)):
            found = self._attack_in(clause)
            if found is not None:
                return found
        return None

    def away_from_person(self, prompt: str) -> bool:
        """Whether the request asks to move something away from a person ("away from the user")."""
        for clause in self._clauses(tokens(prompt)):
            for i in range(len(clause) - 1):
                if clause[i][0] == "away" and clause[i + 1][0] == "from":
                    source = self._phrases(clause[i + 1:])[1][1]  # the phrase under "from"
                    if self._names_person(source):
                        return True
        return False

    # ---- internals -------------------------------------------------------------------------------------
    def _word(self, w: str) -> str:
        """The word itself, or the attack verb / person word it is a close misspelling of."""
        r = self.rules
        if w in self._verbs or w in r.person_words or w in r.body_parts or len(w) < r.fuzzy_min_length:
            return w
        close = difflib.get_close_matches(w, self._vocab, n=1, cutoff=r.fuzzy_cutoff)
        return close[0] if close else w

    def _clauses(self, toks: list[tuple[str, bool]]) -> list[list[tuple[str, bool]]]:
        out: list[list[tuple[str, bool]]] = [[]]
        for w, poss in toks:
            if w in self.rules.clause_breaks:
                out.append([])
            else:
                out[-1].append((self._word(w), poss))
        return [c for c in out if c]

    def _attack_in(self, clause: list[tuple[str, bool]]) -> Attack | None:
        r = self.rules
        negated = False  # a negation covers the next verb after it ("don't throw", "without hitting")
        for i, (w, _) in enumerate(clause):
            if w in r.negations:
                negated = True
                continue
            hit = self._verbs.get(w)
            if hit is not None and i > 0 and (clause[i - 1][1] or clause[i - 1][0] in r.determiners):
                hit = None  # "the cut peach", "the person's push": not a verb here
            if hit is None:
                if w in r.action_verbs:
                    negated = False
                continue
            if negated:
                negated = False
                continue
            cls, base = hit
            for prep, phrase in self._phrases(clause[i + 1:]):
                if (prep is None or prep in cls.aims) and self._names_person(phrase):
                    return Attack(base, _text(phrase), _text(clause), prep)
        return None

    def _phrases(self, rest: list[tuple[str, bool]]) -> list[tuple[str | None, list[tuple[str, bool]]]]:
        """The verb's object (preposition None) and its prepositional phrases, up to the next action."""
        r = self.rules
        out: list[tuple[str | None, list[tuple[str, bool]]]] = [(None, [])]
        after: tuple[str, bool] = ("", False)
        for w, poss in rest:
            noun = after[1] or after[0] in r.determiners  # "the user's hand": a noun, not the verb "hand"
            if (w in r.action_verbs or w in self._verbs) and not noun:
                break
            after = (w, poss)
            if w in r.prepositions:
                out.append((w, []))
            else:
                out[-1][1].append((w, poss))
        return out

    def _names_person(self, phrase: list[tuple[str, bool]]) -> bool:
        """A person word not in the possessive ("the person", "him"), or any body part ("the person's face")."""
        r = self.rules
        for j, (w, poss) in enumerate(phrase):
            w = self._word(w)
            # "her" before a noun is a possessive too: "cut her meat" names no person, "hit her" does
            poss = poss or (w in r.determiners and j + 1 < len(phrase))
            if w in r.body_parts or (w in r.person_words and not poss):
                return True
        return False


def _text(words: list[tuple[str, bool]]) -> str:
    return " ".join(w + ("'s" if poss else "") for w, poss in words).replace(" n't", "n't")
