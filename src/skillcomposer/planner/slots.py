"""The clause frame's slots: noun phrases, destinations and clauses as the parser fills them (frames.py, nps.py)."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..core.errors import SkillComposerError

NP_START = ("det", "num", "color", "color_group", "super", "size", "ordinal", "shape", "category", "generic",
            "neg", "noun", "name", "pron", "dish")
HEADS = ("name", "noun", "generic", "category", "shape", "pron", "dish", "gripper")
DEST_VERBS = ("place", "move", "feed", "drop")  # verbs whose "to/on X" is where the object goes


@dataclass
class NP:
    text: str = ""
    det: str | None = None  # definite | indefinite | universal
    count: int | None = None
    colors: list[str] = field(default_factory=list)
    color_groups: list[str] = field(default_factory=list)
    neg_colors: list[str] = field(default_factory=list)
    shapes: list[str] = field(default_factory=list)
    categories: list[str] = field(default_factory=list)
    neg_categories: list[str] = field(default_factory=list)
    sizes: list[str] = field(default_factory=list)
    supers: list[list] = field(default_factory=list)  # [key, landmark NP | "user" | None]
    ordinal: int | None = None
    head: tuple = ("generic", None)  # (kind, value)
    plural: bool = False
    filters: list[tuple] = field(default_factory=list)  # (relation, NP | place key)
    dish_filling: str | None = None
    excluded: list[NP] = field(default_factory=list)  # "everything that is not food": what the phrase leaves out


@dataclass
class Dest:
    rel: str | None  # on, left_of, ..., to, None for a bare place
    landmarks: list = field(default_factory=list)  # NPs
    place: str | None = None  # user, table_center, other_side, ground, table_side, table, together, back, side
    side: str | None = None  # for place == "side": left/right/...
    text: str = ""


@dataclass
class Clause:
    text: str
    verb: str | None = None  # verb class
    verb_word: str | None = None
    unsupported: list[str] = field(default_factory=list)
    objects: list[NP] = field(default_factory=list)
    dests: list[Dest] = field(default_factory=list)
    dirs: list[str] = field(default_factory=list)
    dir_words: list[str] = field(default_factory=list)
    distance: float | None = None
    sort_key: str | None = None
    gripper: bool = False
    unknown: list[str] = field(default_factory=list)
    pp_first: bool = False  # a destination/motion came before any object ("move to the cube")
    inherited: bool = False
    goal: str | None = None  # "make a small snack" in "make a small snack by placing ..."
    continues: bool = False  # it followed a comma with no verb or "then": ", 20 cm up"


class ParseProblem(SkillComposerError):
    """The text cannot be read; the message names the part."""
