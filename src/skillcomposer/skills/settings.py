"""The learner's settings per validity mode, read from `learning.yaml` (`settings_for`), and what Stitch is given in
each mode (`encoding_for`). `Rules` are the generality rules of the outer loop (learner.py)."""

from __future__ import annotations

import functools
from dataclasses import dataclass
from importlib import resources
from typing import Literal

import yaml

from .encoding import Encoding
from .terms import TERMINATOR

Mode = Literal["paper", "sequence"]
MODES: tuple[str, ...] = ("paper", "sequence")
DISTINCT = ("prompt", "objects")


@dataclass(frozen=True)
class Rules:
    """How strongly the learner prefers general macros (all off: Stitch's own choice, as the paper had it).

    generalize: a constant that varies across the call sites becomes a variable when the corpus cost grows by at
      most this fraction (None: never).
    min_sources: a macro without parameters must be used by programs of at least this many different requests.
    distinct: what makes two requests different. "prompt": their texts (programs when none are given);
      "objects": the objects their programs touch (every string argument), so that two wordings of one request
      ("Stack all the cubes", "... again") are one request, and one wording in two scenes is two.
    complete_vectors: when some components of a call's vector (x/y/z, offset_x/offset_y/offset_z: parameters
      whose names differ only in a final axis letter) are parameters, the constant ones become optional
      parameters defaulting to that constant. Stitch's abstraction and so every figure stay as they are; the
      macro offered to coders and the planner accepts any point, not only the plane its examples happened to lie in.
    """

    generalize: float | None = None
    min_sources: int = 1
    complete_vectors: bool = False
    distinct: str = "prompt"


PAPER_RULES = Rules()


@dataclass(frozen=True)
class Settings:
    """The learner's knobs for one mode, from `learning.yaml`."""

    max_arity: int
    lookahead: int
    rules: Rules
    refresh: float = 0.0  # replay the last full run's macros while the corpus grew by at most this fraction
    queries: frozenset[str] = frozenset()
    canonical_numbers: bool = False
    keep: float = 0.0  # past `refresh`: keep this fraction of the last run's first macros, search the rest
    research: float = 0.0  # ... until the corpus grew by this fraction since the last search from scratch
    beam: int = 1  # a search from scratch: the first macro chosen among this many, by the whole run's compression


@functools.cache  # read once per process: every relearn after every prompt asks for it, Settings is frozen
def settings_for(mode: str) -> Settings:
    if mode not in MODES:
        raise ValueError(f"unknown validity mode {mode!r}; use one of {', '.join(MODES)}")
    raw = yaml.safe_load(resources.files("skillcomposer.skills").joinpath("learning.yaml").read_text("utf-8"))
    m = raw[mode]
    distinct = str(m.get("distinct", "prompt"))
    if distinct not in DISTINCT:
        raise ValueError(f"learning.yaml: {mode}.distinct is {distinct!r}; use one of {', '.join(DISTINCT)}")
    rules = Rules(None if m["generalize"] is None else float(m["generalize"]), int(m["min_sources"]),
                  bool(m.get("complete_vectors", False)), distinct)
    return Settings(int(m["max_arity"]), int(m["lookahead"]), rules, float(m.get("refresh", 0.0)),
                    frozenset(m.get("queries") or ()), bool(m.get("canonical_numbers", False)),
                    float(m.get("keep", 0.0)), float(m.get("research", 0.0)), int(m.get("beam", 1)))


def encoding_for(mode: str, terminator: str | bool | None = None) -> Encoding:
    """What Stitch is given in `mode` (`terminator` None: the mode's own; True: the terminator symbol)."""
    s = settings_for(mode)
    if terminator is None:
        terminator = mode == "sequence"
    return Encoding(TERMINATOR if terminator is True else (terminator or None), s.queries, s.canonical_numbers)
