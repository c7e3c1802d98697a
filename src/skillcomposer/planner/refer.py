"""Referring expressions: a noun phrase -> the scene objects it denotes, with the rule used when it was ambiguous."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..core.errors import SkillComposerError
from .frames import NP
from .lexicon import Lexicon
from .scene import Obj, Scene


class Unresolvable(SkillComposerError):
    """The phrase names nothing here (or too little); the message says what and lists what there is."""


class Question(Unresolvable):
    """The request has more than one reading (or misses a part): the message is the question to ask."""


class Ambiguous(Question):
    """A definite phrase ("the banana") fits several objects: the message is the question naming them."""

    def __init__(self, what: str, candidates: list[str]):
        self.candidates = candidates
        names = ", ".join(candidates[:-1]) + f" or {candidates[-1]}"
        super().__init__(f"Which {what} do you mean: {names}?")


@dataclass
class Context:
    """What "it" and "them" refer to: the objects most recently mentioned, newest last."""

    last: list[str] = field(default_factory=list)
    history_object: str | None = None  # the last object an earlier turn's program touched


def _median_x(objs: list[Obj]) -> float:
    xs = sorted(o.position[0] for o in objs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def _dist2(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


class Resolver:
    def __init__(self, lex: Lexicon, scene: Scene, operator_distance: float):
        self.lex = lex
        self.scene = scene
        self.operator_distance = operator_distance
        self.notes: list[str] = []

    # -- matching ------------------------------------------------------------------------------------------
    def shape_of(self, o: Obj) -> str | None:
        if o.shape:
            return o.shape.lower()
        for shape, ws in self.lex.data["shapes"].items():
            if o.type in ws:
                return shape
        return None

    def color_of(self, o: Obj) -> str:
        """The lexicon's name for the object's reported colour ("silver" is grey)."""
        c = (o.color or "").lower()
        return next((k for k, ws in self.lex.data["colors"].items() if c in ws), c)

    def in_category(self, o: Obj, cat: str) -> bool:
        return cat in o.categories or o.type in self.lex.category_members(cat) or (
            cat.endswith("s") and cat[:-1] in o.categories)

    def is_noun(self, o: Obj, noun: str) -> bool:
        forms = {noun, self.lex.singular(noun)}
        return bool(forms & {o.type, self.lex.singular(o.type), (o.shape or "").lower()}) or any(
            f in o.categories for f in forms)

    def _noun_matches(self, pool: list[Obj], noun: str, np: NP) -> list[Obj]:
        """Objects a noun names: those of that kind first, else those in that category, else that shape
        ("the ball" is the ball, not the round fruit beside it), the first that the phrase's adjectives fit
        ("the red ball" is then the round red fruit)."""
        forms = {noun, self.lex.singular(noun)}
        tiers = [t for t in ([o for o in pool if forms & {o.type, self.lex.singular(o.type)}],
                             [o for o in pool if forms & set(o.categories)],
                             [o for o in pool if (o.shape or "").lower() in forms]) if t]
        for t in tiers:
            try:
                self._filter(np, t)
                return t
            except Unresolvable:
                continue
        return tiers[0] if tiers else []

    def catalogue(self) -> str:
        return ", ".join(o.describe() for o in self.scene.objects.values())

    def _head_candidates(self, np: NP, pool: list[Obj]) -> list[Obj]:
        kind, value = np.head
        if kind == "name":
            return [self.scene.objects[value]]
        if kind == "noun":
            found = self._noun_matches(pool, value, np)
            if not found:
                for alt in self.lex.near_synonyms(value):
                    found = self._noun_matches(pool, alt, np)
                    if found:
                        self.notes.append(f"There is no {value} here, so I used the {alt} "
                                          f"({', '.join(o.name for o in found)}).")
                        break
            if not found:
                raise Unresolvable(f"I don't know an object called '{value}'; objects here: {self.catalogue()}.")
            return found
        if kind == "dish" and (named := [o for o in pool if self.is_noun(o, value)]):
            return named  # "grab the snack" where something is a snack
        if kind == "unknown":
            raise Unresolvable(f"I don't know an object called '{value}'; objects here: {self.catalogue()}.")
        if kind == "category":
            found = [o for o in pool if self.in_category(o, value)]
            if not found:
                raise Unresolvable(f"Nothing here is a {value}; objects here: {self.catalogue()}.")
            return found
        if kind == "shape":
            found = [o for o in pool if self.shape_of(o) == value]
            if not found:
                raise Unresolvable(f"Nothing here is a {value}; objects here: {self.catalogue()}.")
            return found
        return list(pool)

    def _filter(self, np: NP, found: list[Obj]) -> list[Obj]:
        before = list(found)
        steps = []
        for c in np.colors:
            found = [o for o in found if self.color_of(o) == c]
            steps.append(c)
        for g in np.color_groups:
            members = self.lex.color_group(g)
            found = [o for o in found if (o.color or "").lower() in members]
            steps.append(f"{g}-coloured")
        for c in np.neg_colors:
            found = [o for o in found if self.color_of(o) != c]
        for s in np.shapes:
            found = [o for o in found if self.shape_of(o) == s]
            steps.append(s)
        for cat in np.categories:
            found = [o for o in found if self.in_category(o, cat)]
            steps.append(cat)
        for cat in np.neg_categories:
            found = [o for o in found if not self.in_category(o, cat)]
            steps.append(f"non-{cat}")
        for rel, what in np.filters:
            found = self._location_filter(found, rel, what)
        for ex in np.excluded:
            left_out = {o.name for o in self.resolve(ex)}
            found = [o for o in found if o.name not in left_out]
            steps.append(f"not {ex.text}")
        if not found:
            what = " ".join(w for w in np.text.split() if w not in ("the", "a", "an", "any", "some")) or \
                " ".join(steps)
            raise Unresolvable(f"There is no {what} here; candidates were: "
                               f"{', '.join(o.describe() for o in before) or 'none'}.")
        return found

    def _location_filter(self, found: list[Obj], rel: str, what) -> list[Obj]:
        if what == "table":
            return [o for o in found if (o.resting_on or "Table").lower() == "table" or o.resting_on is None]
        if what in ("left", "right", "toward_user", "away_user"):
            key = {"left": "leftmost", "right": "rightmost", "toward_user": "closest", "away_user": "farthest"}[what]
            return [self._rank(found, key, None)[0]]
        if isinstance(what, NP):
            targets = {o.name for o in self.resolve(what, landmark=True)}
            return [o for o in found if o.resting_on in targets]
        return found

    # -- ranking -------------------------------------------------------------------------------------------
    def _rank(self, found: list[Obj], key: str, landmark: Obj | None) -> list[Obj]:
        user = self.scene.user_point(self.operator_distance)
        if key == "leftmost":
            return sorted(found, key=lambda o: o.position[0])
        if key == "rightmost":
            return sorted(found, key=lambda o: -o.position[0])
        if key in ("closest", "farthest"):
            ref = landmark.position if landmark is not None else user
            pool = [o for o in found if landmark is None or o.name != landmark.name]
            ranked = sorted(pool, key=lambda o: _dist2(o.position, ref))
            return ranked if key == "closest" else ranked[::-1]
        if key == "largest":
            return sorted(found, key=lambda o: -o.volume)
        if key == "smallest":
            return sorted(found, key=lambda o: o.volume)
        if key == "highest":
            return sorted(found, key=lambda o: -o.top)
        if key == "lowest":
            return sorted(found, key=lambda o: o.top)
        if key == "middle":  # along the user's left-right: the one with as many on either side
            mid = _median_x(found)
            return sorted(found, key=lambda o: abs(o.position[0] - mid))
        return found

    def _tied(self, ranked: list[Obj], key: str, landmark: Obj | None, n: int) -> list[Obj]:
        """The candidates tied with the n-th in a ranking that cannot tell them apart (equal sizes, equal
        distances within a centimetre); empty when the ranking decides."""
        if len(ranked) <= n:
            return []
        if key in ("largest", "smallest"):
            measure = lambda o: o.volume
            close = lambda a, b: abs(a - b) <= 0.02 * max(a, b)
        elif key in ("closest", "farthest"):
            ref = landmark.position if landmark is not None else self.scene.user_point(self.operator_distance)
            measure = lambda o: _dist2(o.position, ref)
            close = lambda a, b: abs(a - b) <= 0.01
        elif key == "middle":  # an even number has two middle ones, equally far from the median
            mid = _median_x(ranked)
            measure = lambda o: abs(o.position[0] - mid)
            close = lambda a, b: abs(a - b) <= 0.01
        else:
            return []
        edge = measure(ranked[n - 1])
        tied = [o for o in ranked if close(measure(o), edge)]
        return tied if len(tied) > n else []

    def _ask_whose_side(self, np: NP, key: str, ranked: list[Obj]) -> None:
        """"closest to me" where a person sits across the table: the speaker may be at the near edge (where
        "toward me" points) or be that person; ask when the two readings pick different objects."""
        if key not in ("closest", "farthest") or self.scene.mouth is None or not ranked \
                or not set(np.text.lower().split()) & set(self.lex.data["speaker_words"]):
            return
        cx, _ = self.scene.center
        edge = (cx, self.scene.y_range[0] - self.operator_distance)
        near = sorted(ranked, key=lambda o: _dist2(o.position, edge))
        other = near[0] if key == "closest" else near[-1]
        if other.name != ranked[0].name:
            how = "closest to" if key == "closest" else "farthest from"
            raise Question(f"'{np.text}': {how} you at the near edge of the table ({other.name}) or {how} the "
                           f"person across it ({ranked[0].name})?")

    def by_user_distance(self, found: list[Obj]) -> list[Obj]:
        return self._rank(found, "closest", None)

    def _medium(self, found: list[Obj], np: NP) -> list[Obj]:
        classed = [o for o in found if (o.size_class or "").lower() == "medium"]
        if classed:
            return classed
        if len(found) < 3:
            raise Unresolvable(f"'{np.text}': there are only {len(found)} to choose from "
                               f"({', '.join(o.describe() for o in found)}), so none is medium-sized; which one?")
        ranked = sorted(found, key=lambda o: o.volume)
        return [ranked[len(ranked) // 2]]

    # -- the entry point -----------------------------------------------------------------------------------
    @property
    def you(self) -> str:
        return "the person" if self.scene.mouth is not None else "you"

    def resolve(self, np: NP, ctx: Context | None = None, landmark: bool = False,
                surface: bool = False) -> list[Obj]:
        """The objects `np` denotes (a list of one for a singular phrase). `surface`: the phrase names where
        something is put on, so of several candidates the one surface things are put on is meant."""
        kind, value = np.head
        if kind == "pron":
            return self._pronoun(np, ctx)
        pool = list(self.scene.objects.values()) if landmark else self.scene.movable()
        if kind == "name":
            return [self.scene.objects[value]]
        found = self._filter(np, self._head_candidates(np, pool))
        found, by_size = self._by_size(np, found)
        found, by_rank = self._by_rank(np, found, ctx)
        found, by_order = self._by_ordinal(np, found)
        if by_size or by_rank or by_order:
            return found
        return self._choose(np, found, surface)

    def _by_size(self, np: NP, found: list[Obj]) -> tuple[list[Obj], bool]:
        """Size words: the scene's size class where it states one, else the largest / smallest (a pick)."""
        picked = False
        for size in np.sizes:
            classed = [o for o in found if (o.size_class or "").lower() == size]
            if classed:
                found = classed
            elif len(found) > 1:
                found = self._rank(found, "largest" if size == "large" else "smallest", None)[:1]
                picked = True
        return found, picked

    def _by_rank(self, np: NP, found: list[Obj], ctx: Context | None) -> tuple[list[Obj], bool]:
        picked = False
        for key, lm in np.supers:
            if key == "medium":
                found = self._medium(found, np)
                continue
            lm_obj = None
            if isinstance(lm, NP):
                lm_objs = self.resolve(lm, ctx, landmark=True)
                lm_obj = lm_objs[0]
            ranked = self._rank(found, key, lm_obj)
            if lm_obj is None:
                self._ask_whose_side(np, key, ranked)
            if not ranked:
                raise Unresolvable(f"'{np.text}': nothing else to compare with.")
            n = np.count or 1
            tied = self._tied(ranked, key, lm_obj, n)
            if tied and not np.plural and np.det != "indefinite":
                raise Ambiguous(" ".join(w for w in np.text.split() if w != "the"), [o.name for o in tied])
            found = ranked[:n] if not (np.plural and np.count is None and np.det == "universal") else ranked
            picked = True
        return found, picked

    def _by_ordinal(self, np: NP, found: list[Obj]) -> tuple[list[Obj], bool]:
        if np.ordinal is None:
            return found, False
        ranked = sorted(found, key=lambda o: o.position[0])
        idx = np.ordinal - 1 if np.ordinal > 0 else len(ranked) + np.ordinal
        if not 0 <= idx < len(ranked):
            raise Unresolvable(f"'{np.text}': there are only {len(ranked)}.")
        self.notes.append(f"I counted '{np.text}' from the left: {ranked[idx].name}.")
        return [ranked[idx]], True

    def _choose(self, np: NP, found: list[Obj], surface: bool) -> list[Obj]:
        """What a phrase with no ranking word denotes among the objects it fits: a count of them, all of them,
        the one surface, or one of them (asked about when "the" says a particular one was meant)."""
        if np.count is not None:
            if len(found) < np.count:
                raise Unresolvable(f"'{np.text}': there are only {len(found)} "
                                   f"({', '.join(o.name for o in found)}).")
            chosen = self.by_user_distance(found)[:np.count]
            if len(found) > np.count:
                self.notes.append(f"For '{np.text}' I took the {np.count} closest to {self.you}: "
                                  f"{', '.join(o.name for o in chosen)}.")
            return chosen
        if np.plural or np.det == "universal":
            return sorted(found, key=lambda o: (o.position[0], o.position[1]))
        if len(found) == 1:
            return found
        surfaces = [o for o in found if o.surface and not o.graspable] or [o for o in found if o.surface]
        if surface and len(surfaces) == 1:
            note = f"I read '{np.text}' as {surfaces[0].name}, the one that things are put on."
            if note not in self.notes:
                self.notes.append(note)
            return surfaces
        if np.det == "definite":
            what = " ".join(w for w in np.text.split() if w not in ("the", "this", "that")) or "one"
            raise Ambiguous(what, [o.name for o in sorted(found, key=lambda o: o.position[0])])
        chosen = self.by_user_distance(found)[0]
        names = ", ".join(o.name for o in found)
        if np.det == "indefinite":
            self.notes.append(f"Any of {names} fits '{np.text}'; I took {chosen.name}, the one closest to {self.you}.")
        else:
            self.notes.append(f"'{np.text}' could be {names}; I took {chosen.name}, the one closest to {self.you}.")
        return [chosen]

    def _pronoun(self, np: NP, ctx: Context | None) -> list[Obj]:
        plural = np.head[1] == "plural"
        if ctx is not None and ctx.last:
            names = ctx.last if plural else ctx.last[-1:]
            return [self.scene.objects[n] for n in names]
        if self.scene.holding:
            return [self.scene.objects[self.scene.holding]]
        if ctx is not None and ctx.history_object and ctx.history_object in self.scene.objects:
            return [self.scene.objects[ctx.history_object]]
        raise Question(f"What should '{np.text}' be? Nothing was mentioned before it.")
