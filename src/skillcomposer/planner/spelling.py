"""Spelling correction of words the planner does not know, against its own vocabulary and the scene's words.

Distances are rapidfuzz's Damerau-Levenshtein (a swap of two neighbouring letters is one edit). Of the closest
known words, a word the scene uses wins, then one with the same letters (a swap), then one with the same first
letter; if several still remain the correction is ambiguous and the caller asks which was meant.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from importlib import resources

from rapidfuzz import process
from rapidfuzz.distance import DamerauLevenshtein


@functools.cache
def common_english(min_count: int) -> frozenset[str]:
    """English words at least this frequent in symspellpy's frequency dictionary (word count per line)."""
    text = resources.files("symspellpy").joinpath("frequency_dictionary_en_82_765.txt").read_text()
    out = set()
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and int(parts[1]) >= min_count:
            out.add(parts[0])
    return frozenset(out)


@dataclass(frozen=True)
class Correction:
    word: str
    best: str | None  # the correction, None when there is none or it is ambiguous
    tied: tuple[str, ...] = ()  # the candidates when ambiguous


class Speller:
    def __init__(self, vocabulary: set[str], scene_words: set[str], min_length: int = 3, long_word: int = 8,
                 real_words: frozenset[str] = frozenset()):
        # only plain words are candidates: a correction to a number or a one-letter unit would change meaning
        self.vocabulary = sorted(w for w in vocabulary if w.isalpha() and len(w) >= 2)
        self.scene_words = scene_words
        self.min_length = min_length
        self.long_word = long_word
        self.real_words = real_words  # words that are never taken for misspellings

    def correct(self, word: str) -> Correction:
        if len(word) < self.min_length or not word.isalpha() or word in self.real_words:
            return Correction(word, None)
        limit = 2 if len(word) >= self.long_word else 1
        found = process.extract(word, self.vocabulary, scorer=DamerauLevenshtein.distance, score_cutoff=limit,
                                limit=None)
        if not found:
            return Correction(word, None)
        best = min(d for _, d, _ in found)
        cands = [w for w, d, _ in found if d == best]
        if len(word) <= 3:  # too short to tell a dropped letter from another word ("cb": "cub"? "cab"?)
            cands = [w for w in cands if len(w) == len(word) or w in self.scene_words]
        for prefer in (lambda w: w in self.scene_words, lambda w: sorted(w) == sorted(word),
                       lambda w: w[0] == word[0]):
            narrowed = [w for w in cands if prefer(w)]
            if narrowed:
                cands = narrowed
            if len(cands) == 1:
                return Correction(word, cands[0])
        # two readings left: ask which; more: the word is likely not a misspelling of any of them
        return Correction(word, None, tuple(cands) if len(cands) == 2 else ())
