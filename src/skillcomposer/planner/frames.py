"""Clause splitting and the clause parser: tagged tokens -> clause frames (verb, object phrases, destination, motion).

The parser fills slots rather than matching a fixed word order, because English moves arguments around freely
("move it to the right 50cm" / "move it 50cm to the right" / "50 cm right, the banana"). Noun phrases have a fixed
inner structure: determiner, number, modifiers, head, post-modifiers ("the strawberry closest to the ham").
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..core.errors import SkillComposerError
from .tokens import Tok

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
    excluded: list["NP"] = field(default_factory=list)  # "everything that is not food": what the phrase leaves out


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


# -- splitting ----------------------------------------------------------------------------------------------
def _verb_at(toks: list[Tok], i: int) -> bool:
    t = toks[i]
    if not (t.has("verb") or t.has("unsupported")):
        return False
    return not (i > 0 and toks[i - 1].has("det"))


def _next_meaningful(toks: list[Tok], i: int) -> int:
    while i < len(toks) and toks[i].only_stop:
        i += 1
    return i


def split_clauses(toks: list[Tok]) -> list[list[Tok]]:
    clauses: list[list[Tok]] = [[]]

    def cut() -> None:
        if clauses[-1]:
            clauses.append([])

    i = 0
    while i < len(toks):
        t = toks[i]
        if t.has("break") and not t.has("ordinal") or t.has("period"):
            cut()
        elif t.has("and") or t.has("comma"):
            j = _next_meaningful(toks, i + 1)
            while j < len(toks) and (toks[j].has("and") or toks[j].has("comma")):
                j = _next_meaningful(toks, j + 1)
            if j < len(toks) and toks[j].has("break"):
                cut()
                i = j
            elif j < len(toks) and (_verb_at(toks, j) or (t.has("comma") and _motion_start(toks, j))):
                cut()
                if not _verb_at(toks, j):
                    clauses[-1].append(Tok("cont:", []))  # ", 20 cm up": a motion word after a comma only
                i = j - 1
            else:
                clauses[-1].append(t)
        elif t.has("by") and i + 1 < len(toks) and _verb_at(toks, _next_meaningful(toks, i + 1)):
            goal = " ".join(x.text for x in clauses[-1])
            clauses[-1] = [Tok(f"goal:{goal}", [])]
        else:
            clauses[-1].append(t)
        i += 1
    return [c for c in clauses if any(not x.only_stop for x in c)]


def _motion_start(toks: list[Tok], j: int) -> bool:
    t = toks[j]
    return t.has("dir") or (t.has("num") and j + 1 < len(toks) and toks[j + 1].has("unit"))


# -- clause parsing -----------------------------------------------------------------------------------------
def parse_clause(toks: list[Tok]) -> Clause:
    goal = None
    if toks and toks[0].text.startswith("goal:") and not toks[0].readings:
        goal = toks[0].text[5:]
        toks = toks[1:]
    continues = bool(toks) and toks[0].text == "cont:" and not toks[0].readings
    toks = toks[1:] if continues else toks
    c = Clause(text=" ".join(t.text for t in toks), goal=goal, continues=continues)
    has_verb_later = [any(_verb_at(toks, j) for j in range(i, len(toks))) for i in range(len(toks))]
    i = 0
    while i < len(toks):
        t = toks[i]
        prev = toks[i - 1] if i > 0 else None
        # before the verb only filler may stand ("please", "can you", "first", "now")
        if c.verb is None and has_verb_later[i] and not _verb_at(toks, i) and (
                t.only_stop or t.has("stop") or t.has("seq") or t.has("break") or t.has("and")):
            i += 1
            continue
        if c.verb is None and not c.unsupported and _verb_at(toks, i):
            if t.has("verb"):
                c.verb, c.verb_word = t.value("verb"), t.text
            else:
                c.unsupported.append(t.text)
            i += 1
            continue
        if t.has("unsupported") and _verb_at(toks, i) and not t.has("category"):
            c.unsupported.append(t.text)
            i += 1
            continue
        if t.has("num") and i + 1 < len(toks) and toks[i + 1].has("unit"):
            c.distance = t.value("num") * toks[i + 1].value("unit")
            i += 2
            continue
        if t.has("num") and i + 2 < len(toks) and toks[i + 1].text in ("a", "an") and toks[i + 2].has("unit"):
            c.distance = t.value("num") * toks[i + 2].value("unit")  # "half a metre"
            i += 3
            continue
        if t.has("by") and i + 1 < len(toks) and (toks[i + 1].has("num") or toks[i + 1].has("sort_key")):
            i += 1
            continue
        if t.has("sort_key") and (prev is not None and (prev.has("by") or prev.has("stop"))):
            c.sort_key = t.value("sort_key")
            i += 1
            continue
        if t.has("dir") and not _starts_np_with_dir(toks, i):
            if not (c.objects or c.gripper or c.dirs or c.dests):
                c.pp_first = True
            if t.text == "back" and c.distance is None and not _later_distance(toks, i) and c.verb in (
                    "place", "move", "pick", None):
                c.dests.append(Dest(None, place="back", text="back"))
            else:
                c.dirs.append(t.value("dir"))
                c.dir_words.append(t.text)
            i += 1
            continue
        if t.has("rel") and not (t.has("by") and i + 1 < len(toks) and toks[i + 1].has("num")):
            if not (c.objects or c.gripper or c.dests):
                c.pp_first = True
            dest, i = _parse_pp(toks, i, c)
            if dest is not None:
                c.dests.append(dest)
            continue
        if t.has("place") and not (t.has("pron") and c.verb not in ("feed",)):
            if not (c.objects or c.gripper):
                c.pp_first = True
            if prev is not None and prev.value("place") == t.value("place") and c.dests \
                    and c.dests[-1].place == t.value("place"):
                i += 1  # "give her face ...": the same place again
                continue
            c.dests.append(Dest(None, place=t.value("place"), text=t.text))
            i += 1
            continue
        if t.has("together"):
            c.dests.append(Dest("next_to", place="together", text=t.text))
            i += 1
            continue
        if t.has("gripper"):
            c.gripper = True
            i += 1
            continue
        if _np_start(toks, i):
            nps, j = _parse_np_list(toks, i, c)
            if j > i:
                c.objects.extend(nps)
                i = j
                continue
            if t.has("seq") or t.has("stop"):  # "feed the peach first": an ordinal with no noun after it
                i += 1
                continue
        if t.has("unknown"):
            c.unknown.append(t.text)
        i += 1
    _attach_filters(c)
    return c


def _later_distance(toks: list[Tok], i: int) -> bool:
    return any(t.has("unit") for t in toks[i:])


def _np_start(toks: list[Tok], i: int) -> bool:
    t = toks[i]
    if t.has("num") and i + 1 < len(toks) and toks[i + 1].has("unit"):
        return False
    if t.only_stop:
        return False
    if t.has("det") and not any(t.has(k) for k in ("generic", "noun", "name", "pron", "num")) \
            and not _np_continues(toks, i + 1):
        return False  # a determiner with nothing after it ("a", "the") names nothing
    if t.has("det") and t.has("stop") and i + 1 < len(toks) and not _np_continues(toks, i + 1):
        return False
    if t.has("unknown"):
        # an unknown word where a noun belongs ("the torch") is an unknown object, reported by the resolver
        return i > 0 and (toks[i - 1].has("det") or toks[i - 1].has("verb"))
    return any(t.has(k) for k in NP_START) or _starts_np_with_dir(toks, i)


def _np_continues(toks: list[Tok], i: int) -> bool:
    return i < len(toks) and (any(toks[i].has(k) for k in NP_START) or toks[i].has("unknown")
                              or _starts_np_with_dir(toks, i))


def _starts_np_with_dir(toks: list[Tok], i: int) -> bool:
    """"the left banana": a left/right word between a determiner and a noun is a position adjective."""
    t = toks[i]
    if not (t.has("dir") and t.value("dir") in ("left", "right") and " " not in t.text):
        return False
    prev_det = i > 0 and toks[i - 1].has("det")
    nxt = toks[i + 1] if i + 1 < len(toks) else None
    return prev_det and nxt is not None and any(nxt.has(k) for k in HEADS)


def _parse_np_list(toks: list[Tok], i: int, c: Clause) -> tuple[list[NP], int]:
    nps = []
    bare: list[NP] = []  # adjectives with no noun yet: "the green and blue cubes"
    np, i = _parse_np(toks, i, c)
    nps.append(np)
    if np.head == ("generic", None) and (np.colors or np.sizes) and not toks[i - 1].has("generic"):
        bare.append(np)
    while i < len(toks) and (toks[i].has("and") or toks[i].has("comma")):
        j = i + 1
        while j < len(toks) and (toks[j].has("and") or toks[j].has("comma")):
            j += 1
        if j < len(toks) and _np_start(toks, j) and not _verb_at(toks, j):
            np, i = _parse_np(toks, j, c)
            nps.append(np)
            if np.head == ("generic", None) and (np.colors or np.sizes) and not toks[i - 1].has("generic"):
                bare.append(np)
        else:
            break
    if nps[-1].head[0] in ("noun", "category", "shape"):
        for b in bare:
            if b is not nps[-1]:
                b.head = nps[-1].head
    return nps, i


_PARTITIVE = {"one": 1, "any": 1, "a": 1, "an": 1, "some": None, "each": None, "all": None, "both": 2, "either": 1}


def _parse_np(toks: list[Tok], i: int, c: Clause) -> tuple[NP, int]:
    start = i
    # "one of the yellow fruits", "two of the strawberries": a count of the phrase after "of"
    if i + 2 < len(toks) and toks[i + 1].text == "of" and (toks[i].text in _PARTITIVE or toks[i].has("num")) \
            and _np_start(toks, i + 2):
        inner, j = _parse_np(toks, i + 2, c)
        n = _PARTITIVE.get(toks[i].text) if toks[i].text in _PARTITIVE else int(toks[i].value("num"))
        if n is not None:
            inner.count, inner.det, inner.plural = n, "indefinite" if n == 1 else inner.det, n > 1
        else:
            inner.det, inner.plural = "universal", True
        inner.text = " ".join(t.text for t in toks[start:j])
        return inner, j
    np = NP()
    negate = False
    while i < len(toks):
        t = toks[i]
        nxt_np = _np_continues(toks, i + 1)
        fresh = not (np.colors or np.supers or np.sizes or np.shapes or np.categories or np.color_groups)
        if t.has("det") and (np.det is None or np.det == "universal") and fresh and not t.has("name") \
                and not (t.has("generic") and not nxt_np):
            np.det = t.value("det")
            if t.has("num") and t.value("det") != "indefinite":
                np.count = int(t.value("num"))
            i += 1
            continue
        if t.has("neg"):
            negate = True
            i += 1
            continue
        if t.has("name") and not (t.has("color") and i + 1 < len(toks) and any(
                toks[i + 1].has(k) for k in ("noun", "category", "shape", "generic"))):  # "the orange fruit"
            np.head = ("name", t.value("name"))
            i += 1
            break
        if t.has("num") and not t.has("noun") and nxt_np:
            np.count = int(t.value("num"))
            i += 1
            continue
        if t.has("ordinal") and nxt_np:
            np.ordinal = t.value("ordinal")
            i += 1
            continue
        if t.has("super"):
            np.supers.append([t.value("super"), None])
            i += 1
            if t.value("super") in ("closest", "farthest") and i < len(toks) and toks[i].has("rel") \
                    and toks[i].value("rel") in ("to", "next_to", "from", "away_from") and " " not in t.text:
                j = i + 1
                if j < len(toks) and _np_start(toks, j) and not toks[j].has("place"):
                    lm, i = _parse_np(toks, j, c)
                    np.supers[-1][1] = lm
            continue
        if t.has("size") and nxt_np:
            np.sizes.append(t.value("size"))
            i += 1
            continue
        if t.has("color_group"):
            np.color_groups.append(t.value("color_group"))
            i += 1
            continue
        if t.has("color") and (nxt_np or not t.has("noun")):
            (np.neg_colors if negate else np.colors).append(t.value("color"))
            negate = False
            i += 1
            if not nxt_np:  # "the red one" missing: "the red" -> any red object
                break
            continue
        if _starts_np_with_dir(toks, i):
            np.supers.append(["leftmost" if t.value("dir") == "left" else "rightmost", None])
            i += 1
            continue
        if t.has("category") and nxt_np and not t.has("noun") and not (t.has("dish") or toks[i + 1].has("rel")):
            (np.neg_categories if negate else np.categories).append(t.value("category"))
            negate = False
            i += 1
            continue
        if t.has("shape") and nxt_np and not t.has("noun"):
            np.shapes.append(t.value("shape"))
            i += 1
            continue
        if t.has("noun") and nxt_np and i + 1 < len(toks) and toks[i + 1].has("dish"):
            np.dish_filling = t.value("noun")
            i += 1
            continue
        # the head
        if t.has("pron"):
            np.head = ("pron", t.value("pron"))
        elif t.has("dish"):
            np.head = ("dish", t.value("dish"))
        elif t.has("noun"):
            np.head = ("noun", t.value("noun"))
        elif t.has("category"):
            if negate:
                np.neg_categories.append(t.value("category"))
            else:
                np.head = ("category", t.value("category"))
        elif t.has("shape"):
            np.head = ("shape", t.value("shape"))
        elif t.has("generic"):
            np.head = ("generic", None)
        elif t.has("unknown"):
            np.head = ("unknown", t.text)
        elif t.has("size"):
            np.sizes.append(t.value("size"))
        elif t.has("color"):
            np.colors.append(t.value("color"))
        else:
            break
        np.plural = t.has("plural") or t.text in ("everything", "all", "objects", "items", "things")
        i += 1
        break
    # "the closest food item to the red cube": the landmark of a comparative comes after the head, unless the
    # verb wants a destination and this is it ("move the closest fruit to the plate")
    pending = next((s for s in np.supers if s[0] in ("closest", "farthest") and s[1] is None), None)
    if pending is not None and i + 1 < len(toks) and toks[i].has("rel") and toks[i].value("rel") in (
            "to", "from", "next_to") and c.verb not in DEST_VERBS and _np_start(toks, i + 1) \
            and not toks[i + 1].has("place"):
        pending[1], i = _parse_np(toks, i + 1, c)
    # "the banana on the far right": a superlative after "on/at the" describes the phrase, never a destination
    j = i
    if j < len(toks) and toks[j].has("rel") and toks[j].value("rel") in ("on", "to", "at"):
        j += 1
        if j < len(toks) and toks[j].has("det"):
            j += 1
        if j < len(toks) and toks[j].has("super") and toks[j].value("super") in (
                "leftmost", "rightmost", "closest", "farthest", "highest", "lowest") and not (
                j + 1 < len(toks) and toks[j + 1].text == "of"):
            np.supers.append([toks[j].value("super"), None])
            i = j + 1
            if i < len(toks) and toks[i].text in ("side", "end", "one"):
                i += 1
    # post-modifiers: "closest to the ham", "nearest the can", "that is nearest to the blue cube"
    k = i
    while k < len(toks) and toks[k].only_stop:
        k += 1
    if k > i and k < len(toks) and toks[k].has("super") and toks[k].value("super") in ("closest", "farthest"):
        i = k
    while i < len(toks) and toks[i].has("super") and toks[i].value("super") in ("closest", "farthest"):
        key = toks[i].value("super")
        j = i + 1
        if j < len(toks) and toks[j].has("rel") and toks[j].value("rel") in ("to", "next_to", "from"):
            j += 1
        if j < len(toks) and toks[j].has("place") and toks[j].value("place") == "user":
            np.supers.append([key, None])
            i = j + 1
        elif j < len(toks) and _np_start(toks, j):
            lm, i = _parse_np(toks, j, c)
            np.supers.append([key, lm])
        elif " " in toks[i].text:  # "closest to me"
            np.supers.append([key, None])
            i += 1
        else:
            break
    i = _parse_exclusions(toks, i, c, np)
    if np.head == ("generic", None) and toks[start].text in ("everything", "all"):
        np.plural = True
    np.text = " ".join(t.text for t in toks[start:i])
    if np.det == "universal":
        np.plural = True
    return np, i


def _parse_exclusions(toks: list[Tok], i: int, c: Clause, np: NP) -> int:
    """A negated post-modifier after the head ("everything that is not food", "the cubes which aren't red",
    "all objects other than the banana", "everything except food and the cup") names what the phrase leaves out."""
    while True:
        k = i
        while k < len(toks) and toks[k].only_stop:
            k += 1  # "that is", "which are"
        if not (k + 1 < len(toks) and toks[k].has("neg") and _np_start(toks, k + 1)):
            return i
        k += 1
        while k < len(toks) and toks[k].has("neg"):
            k += 1  # "not ... except": stacked negation words read as one
        exs, i = _parse_np_list(toks, k, c)
        for ex in exs:  # every object the excluded phrase describes is left out, not one of them
            ex.det, ex.plural = "universal", True
        np.excluded.extend(exs)


def _parse_pp(toks: list[Tok], i: int, c: Clause) -> tuple[Dest | None, int]:
    t = toks[i]
    rel = t.value("rel")
    start = i
    i += 1
    while i < len(toks) and (toks[i].only_stop or (toks[i].has("det") and i + 1 < len(toks) and (
            toks[i + 1].has("place") or toks[i + 1].has("dir")) and not toks[i + 1].has("name"))):
        i += 1
    if i < len(toks) and toks[i].has("dir") and rel in ("on", "to", "next_to") and \
            toks[i].value("dir") in ("left", "right", "toward_user", "away_user"):
        d = Dest(None, place="side", side=toks[i].value("dir"), text=" ".join(x.text for x in toks[start:i + 1]))
        return d, i + 1
    if i < len(toks) and toks[i].has("place") and not toks[i].has("name"):
        place = toks[i].value("place")
        i += 1
        while i < len(toks) and toks[i].value("place") == place and not toks[i].has("name"):
            i += 1  # "away from her face": one place in two words
        return Dest(rel, place=place, text=" ".join(x.text for x in toks[start:i])), i
    if i < len(toks) and toks[i].has("together"):
        return Dest("next_to", place="together", text=toks[i].text), i + 1
    if i < len(toks) and toks[i].has("gripper"):
        return Dest(rel, place="gripper", text=toks[i].text), i + 1
    if i < len(toks) and _np_start(toks, i):
        if rel == "between":
            nps, i = _parse_np_list(toks, i, c)
        else:
            np, i = _parse_np(toks, i, c)
            nps = [np]
        return Dest(rel, nps, text=" ".join(x.text for x in toks[start:i])), i
    if rel == "above" or rel == "away_from":
        return Dest(rel, text=t.text), i
    if rel in ("on", "to", "at", "from") or t.only_stop:
        return None, i  # a stray preposition
    return Dest(rel, text=t.text), i


def _attach_filters(c: Clause) -> None:
    """Turn location phrases that describe an object ("the food on the table") into filters on it."""
    takes_dest = c.verb in DEST_VERBS or c.verb in (None, "stack", "clear", "sort")
    keep: list[Dest] = []
    for k, d in enumerate(c.dests):
        later_dest = any(x.rel not in ("from",) for x in c.dests[k + 1:])
        side = d.place == "side" and c.verb in ("pick", "feed", "clear")  # "feed her the one on the right"
        describes = (d.rel in ("on", "from") and d.place in ("table", None)) or side
        if c.objects and describes and (later_dest or not takes_dest or d.rel == "from" or side):
            c.objects[-1].filters.append((d.rel or "on", d.side if d.place == "side" else (
                d.place if d.place else d.landmarks[0] if d.landmarks else None)))
        else:
            keep.append(d)
    c.dests = keep


def parse(toks: list[Tok]) -> list[Clause]:
    """Clauses in order, with verbless ones ("then the banana") given the verb and arguments they lack."""
    clauses = [parse_clause(part) for part in split_clauses(toks)]
    for c in clauses:
        if c.verb == "pick" and not c.objects and c.pp_first and any(d.rel == "above" for d in c.dests):
            c.gripper = True  # "hold above the crackers": nothing to hold but the gripper
    for k in range(len(clauses) - 1, 0, -1):
        c, p = clauses[k], clauses[k - 1]
        if c.continues and c.verb is None and not (c.objects or c.dests or c.unknown) and c.dirs == ["up"] \
                and c.distance is not None and p.distance is None and any(d.rel == "above" for d in p.dests):
            p.distance = c.distance  # "above the crackers, 20 cm up": how far above, not a second move
            del clauses[k]
    for k, c in enumerate(clauses):
        if c.verb is None and not c.unsupported and k > 0:
            p = clauses[k - 1]
            c.verb, c.verb_word, c.inherited = p.verb, p.verb_word, True
            if not c.objects and not c.gripper:
                c.gripper = p.gripper
                if not p.gripper and p.objects and (c.dirs or c.distance is not None or c.dests):
                    c.objects = [NP(text="it", head=("pron", "singular"))]
            if not c.dests and not c.dirs and p.dests:
                c.dests = p.dests
    # "go to the smallest cube, then to the largest one": "one" stands for the noun of the phrase before it
    head = None
    for c in clauses:
        for np in c.objects + [lm for d in c.dests for lm in d.landmarks if isinstance(lm, NP)]:
            if np.head == ("generic", None) and np.text.split()[-1:] == ["one"] and head is not None \
                    and (np.supers or np.colors or np.sizes):
                np.head = head
            elif np.head[0] in ("noun", "category", "shape"):
                head = np.head
    # "put the banana first, then the peach on the plate": an earlier clause borrows a later destination
    for k in range(len(clauses) - 1, 0, -1):
        c, p = clauses[k], clauses[k - 1]
        if c.inherited and c.dests and not p.dests and not p.dirs and p.verb == c.verb:
            p.dests = c.dests
    return clauses
