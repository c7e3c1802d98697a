"""The planner's vocabulary, loaded from lexicon.yaml, as a phrase table of readings.

A phrase (one or more words) can have several readings, e.g. "orange" is a colour and a fruit, "take" a pick verb,
"in" a relation and a unit. The tagger keeps every reading; the clause parser picks one from context.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

import yaml

# Words and numbers; "user's" -> "user", "'s"; "20cm" -> "20", "cm"; hyphenated words kept whole.
_WORD = re.compile(r"\d+(?:\.\d+)?|[a-z]+(?:-[a-z]+)*|'s|[,;.!?:]")


def words(text: str) -> list[str]:
    text = text.lower().replace("\u2019", "'").replace("\u2018", "'")
    return _WORD.findall(text)


@dataclass(frozen=True)
class Reading:
    kind: str  # verb, unsupported, det, rel, place, dir, unit, num, color, color_group, super, size, ordinal,
    #            shape, category, generic, neg, sort_key, gripper, break, seq, pron, together, by, stop, noun
    value: Any = None


# lexicon.yaml sections as (section, reading kind, layout), in the order their readings are added: a phrase keeps
# every reading, in this order. Layouts: grouped {value: [phrases]}, listed [phrases] (no value), self [phrases]
# (the phrase is the value), words {value: {words: [phrases]}}, scaled {value: {words, scale}} (the scale is the
# value), valued {phrase: number}.
_SECTIONS = (
    ("verbs", "verb", "grouped"), ("unsupported_verbs", "unsupported", "self"), ("determiners", "det", "grouped"),
    ("relations", "rel", "grouped"), ("places", "place", "grouped"), ("directions", "dir", "words"),
    ("units", "unit", "scaled"), ("numbers", "num", "valued"), ("colors", "color", "grouped"),
    ("color_groups", "color_group", "grouped"), ("superlatives", "super", "grouped"), ("sizes", "size", "grouped"),
    ("ordinals", "ordinal", "counted"), ("shapes", "shape", "grouped"), ("category_words", "category", "grouped"),
    ("generic_nouns", "generic", "listed"), ("negations", "neg", "listed"), ("sort_keys", "sort_key", "grouped"),
    ("gripper_words", "gripper", "listed"), ("clause_breaks", "break", "listed"),
    ("sequence_markers", "seq", "listed"), ("pronouns", "pron", "grouped"), ("together_words", "together", "listed"),
    ("by_words", "by", "listed"),
)


def _readings(section: Any, kind: str, style: str):
    """(phrase, reading) for every phrase of one lexicon section laid out as `style`."""
    if style == "grouped":
        return ((p, Reading(kind, value)) for value, phrases in section.items() for p in phrases)
    if style == "listed":
        return ((p, Reading(kind)) for p in section)
    if style == "self":
        return ((p, Reading(kind, p)) for p in section)
    if style == "words":
        return ((p, Reading(kind, value)) for value, spec in section.items() for p in spec["words"])
    if style == "scaled":
        return ((p, Reading(kind, float(spec["scale"]))) for spec in section.values() for p in spec["words"])
    if style == "valued":
        return ((p, Reading(kind, float(v))) for p, v in section.items())
    return ((p, Reading(kind, int(v))) for p, v in section.items())  # counted


@dataclass
class Lexicon:
    data: dict[str, Any]
    phrases: dict[tuple[str, ...], list[Reading]] = field(default_factory=dict)
    max_len: int = 1

    @staticmethod
    def load(text: str | None = None) -> Lexicon:
        if text is None:
            text = resources.files("skillcomposer.planner").joinpath("lexicon.yaml").read_text()
        data = yaml.safe_load(text)
        if not isinstance(data, dict):
            raise TypeError("lexicon.yaml must hold a mapping")
        lex = Lexicon(data)
        lex._build()
        return lex

    def add(self, phrase: str, reading: Reading) -> None:
        key = tuple(words(phrase)) if phrase not in ('"',) else ('"',)
        if not key:
            return
        bucket = self.phrases.setdefault(key, [])
        if reading not in bucket:
            bucket.append(reading)
        self.max_len = max(self.max_len, len(key))

    def _build(self) -> None:
        d = self.data
        for section, kind, style in _SECTIONS:
            for phrase, reading in _readings(d[section], kind, style):
                self.add(phrase, reading)
        self.add("and", Reading("and"))
        for members in d["categories"].values():
            for m in members:
                self.add(m, Reading("noun", m))
        for noun in d["near_synonyms"]:
            self.add(noun, Reading("noun", noun))
        for dish in d["dishes"]:
            self.add(dish, Reading("dish", dish))
        for p in d["stopwords"]:
            self.add(p, Reading("stop"))

    # -- lookups -------------------------------------------------------------------------------------------
    def lemma(self, word: str) -> str:
        lemmas = self.data["lemmas"]
        if word in lemmas:
            return lemmas[word]
        return word

    def singular(self, word: str) -> str:
        """A plural noun's singular ("bananas" -> "banana"); the word itself when it is not plural."""
        if word in self.data["lemmas"]:
            return self.data["lemmas"][word]
        if len(word) > 3 and word.endswith("ies"):
            return word[:-3] + "y"
        if len(word) > 3 and word.endswith(("ches", "shes", "xes", "sses")):
            return word[:-2]
        if len(word) > 2 and word.endswith("s") and not word.endswith("ss"):
            return word[:-1]
        return word

    def category_members(self, category: str) -> set[str]:
        return set(self.data["categories"].get(category, []))

    def color_group(self, group: str) -> set[str]:
        return set(self.data["color_group_members"].get(group, []))

    def direction_vector(self, name: str) -> tuple[float, float, float]:
        v = self.data["directions"][name]["vector"]
        return (float(v[0]), float(v[1]), float(v[2]))

    def near_synonyms(self, noun: str) -> list[str]:
        return list(self.data["near_synonyms"].get(noun, []))

    def unsupported_reason(self, verb: str) -> str:
        return self.data["unsupported_verbs"][verb]

    def dish(self, name: str) -> dict[str, Any]:
        return self.data["dishes"][name]
