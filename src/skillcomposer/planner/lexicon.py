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
        for cls, phrases in d["verbs"].items():
            for p in phrases:
                self.add(p, Reading("verb", cls))
        for verb in d["unsupported_verbs"]:
            self.add(verb, Reading("unsupported", verb))
        for kind, phrases in d["determiners"].items():
            for p in phrases:
                self.add(p, Reading("det", kind))
        for rel, phrases in d["relations"].items():
            for p in phrases:
                self.add(p, Reading("rel", rel))
        for place, phrases in d["places"].items():
            for p in phrases:
                self.add(p, Reading("place", place))
        for name, spec in d["directions"].items():
            for p in spec["words"]:
                self.add(p, Reading("dir", name))
        for name, spec in d["units"].items():
            for p in spec["words"]:
                self.add(p, Reading("unit", float(spec["scale"])))
        for p, value in d["numbers"].items():
            self.add(p, Reading("num", float(value)))
        for color, phrases in d["colors"].items():
            for p in phrases:
                self.add(p, Reading("color", color))
        for group, phrases in d["color_groups"].items():
            for p in phrases:
                self.add(p, Reading("color_group", group))
        for key, phrases in d["superlatives"].items():
            for p in phrases:
                self.add(p, Reading("super", key))
        for key, phrases in d["sizes"].items():
            for p in phrases:
                self.add(p, Reading("size", key))
        for p, n in d["ordinals"].items():
            self.add(p, Reading("ordinal", int(n)))
        for shape, phrases in d["shapes"].items():
            for p in phrases:
                self.add(p, Reading("shape", shape))
        for cat, phrases in d["category_words"].items():
            for p in phrases:
                self.add(p, Reading("category", cat))
        for p in d["generic_nouns"]:
            self.add(p, Reading("generic"))
        for p in d["negations"]:
            self.add(p, Reading("neg"))
        for key, phrases in d["sort_keys"].items():
            for p in phrases:
                self.add(p, Reading("sort_key", key))
        for p in d["gripper_words"]:
            self.add(p, Reading("gripper"))
        for p in d["clause_breaks"]:
            self.add(p, Reading("break"))
        for p in d["sequence_markers"]:
            self.add(p, Reading("seq"))
        for number, phrases in d["pronouns"].items():
            for p in phrases:
                self.add(p, Reading("pron", number))
        for p in d["together_words"]:
            self.add(p, Reading("together"))
        for p in d["by_words"]:
            self.add(p, Reading("by"))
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
