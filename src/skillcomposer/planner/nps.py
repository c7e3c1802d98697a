"""Noun phrases: tagged tokens -> NP slots (determiner, number, modifiers, head, post-modifiers).

"the strawberry closest to the ham", "one of the yellow fruits", "everything that is not food": the inner order is
fixed, so each part is read in turn; what follows the head (a comparative's landmark, "on the far right", a
negated clause) is read after it.
"""

from __future__ import annotations

from .slots import DEST_VERBS, HEADS, NP, NP_START, Clause
from .tokens import Tok

_PARTITIVE = {"one": 1, "any": 1, "a": 1, "an": 1, "some": None, "each": None, "all": None, "both": 2, "either": 1}
_RANKS = ("leftmost", "rightmost", "closest", "farthest", "highest", "lowest")


def verb_at(toks: list[Tok], i: int) -> bool:
    t = toks[i]
    if not (t.has("verb") or t.has("unsupported")):
        return False
    return not (i > 0 and toks[i - 1].has("det"))


def np_start(toks: list[Tok], i: int) -> bool:
    t = toks[i]
    if t.has("num") and i + 1 < len(toks) and toks[i + 1].has("unit"):
        return False
    if t.only_stop:
        return False
    if t.has("det") and not any(t.has(k) for k in ("generic", "noun", "name", "pron", "num")) \
            and not np_continues(toks, i + 1):
        return False  # a determiner with nothing after it ("a", "the") names nothing
    if t.has("det") and t.has("stop") and i + 1 < len(toks) and not np_continues(toks, i + 1):
        return False
    if t.has("unknown"):
        # an unknown word where a noun belongs ("the torch") is an unknown object, reported by the resolver
        return i > 0 and (toks[i - 1].has("det") or toks[i - 1].has("verb"))
    return any(t.has(k) for k in NP_START) or starts_np_with_dir(toks, i)


def np_continues(toks: list[Tok], i: int) -> bool:
    return i < len(toks) and (any(toks[i].has(k) for k in NP_START) or toks[i].has("unknown")
                              or starts_np_with_dir(toks, i) or starts_np_with_middle(toks, i))


def starts_np_with_middle(toks: list[Tok], i: int) -> bool:
    """"the middle banana": the place word for the table's centre between a determiner and a noun is a position
    adjective (read as a place it was a second destination: "give me the middle banana")."""
    t = toks[i]
    if not (t.has("place") and t.value("place") == "table_center" and " " not in t.text):
        return False
    nxt = toks[i + 1] if i + 1 < len(toks) else None
    return i > 0 and toks[i - 1].has("det") and nxt is not None and any(nxt.has(k) for k in HEADS)


def starts_np_with_dir(toks: list[Tok], i: int) -> bool:
    """"the left banana": a left/right word between a determiner and a noun is a position adjective."""
    t = toks[i]
    if not (t.has("dir") and t.value("dir") in ("left", "right") and " " not in t.text):
        return False
    prev_det = i > 0 and toks[i - 1].has("det")
    nxt = toks[i + 1] if i + 1 < len(toks) else None
    return prev_det and nxt is not None and any(nxt.has(k) for k in HEADS)


def _bare(np: NP, toks: list[Tok], i: int) -> bool:
    return np.head == ("generic", None) and bool(np.colors or np.sizes) and not toks[i - 1].has("generic")


def parse_np_list(toks: list[Tok], i: int, c: Clause) -> tuple[list[NP], int]:
    nps = []
    bare: list[NP] = []  # adjectives with no noun yet: "the green and blue cubes"
    np, i = parse_np(toks, i, c)
    nps.append(np)
    if _bare(np, toks, i):
        bare.append(np)
    while i < len(toks) and (toks[i].has("and") or toks[i].has("comma")):
        j = i + 1
        while j < len(toks) and (toks[j].has("and") or toks[j].has("comma")):
            j += 1
        if j < len(toks) and np_start(toks, j) and not verb_at(toks, j):
            np, i = parse_np(toks, j, c)
            nps.append(np)
            if _bare(np, toks, i):
                bare.append(np)
        else:
            break
    if nps[-1].head[0] in ("noun", "category", "shape"):
        for b in bare:
            if b is not nps[-1]:
                b.head = nps[-1].head
    return nps, i


def parse_np(toks: list[Tok], i: int, c: Clause) -> tuple[NP, int]:
    start = i
    part = _partitive(toks, i, c)
    if part is not None:
        return part
    np = NP()
    i = _words(toks, i, c, np)
    i = _postposed(toks, start, i, np)
    i = _comparative_landmark(toks, i, c, np)
    i = _rank_after(toks, i, np)
    i = _post_supers(toks, i, c, np)
    i = _parse_exclusions(toks, i, c, np)
    if np.head == ("generic", None) and toks[start].text in ("everything", "all"):
        np.plural = True
    np.text = " ".join(t.text for t in toks[start:i])
    if np.det == "universal":
        np.plural = True
    return np, i


# English puts the adjectives of these after them ("something red"); read apart, "red" was a second object
_POSTPOSED_HEADS = frozenset({"something", "anything", "everything"})


def _postposed(toks: list[Tok], start: int, i: int, np: NP) -> int:
    """"something red", "anything small": colour, size and shape words right after an indefinite pronoun."""
    if not (start < i <= len(toks) and toks[i - 1].text in _POSTPOSED_HEADS and np.head == ("generic", None)):
        return i
    while i < len(toks):
        t = toks[i]
        if t.has("color"):
            np.colors.append(t.value("color"))
        elif t.has("size"):
            np.sizes.append(t.value("size"))
        elif t.has("shape") and not t.has("noun"):
            np.shapes.append(t.value("shape"))
        else:
            break
        i += 1
    return i


def _partitive(toks: list[Tok], i: int, c: Clause) -> tuple[NP, int] | None:
    """"one of the yellow fruits", "two of the strawberries": a count of the phrase after "of"."""
    if not (i + 2 < len(toks) and toks[i + 1].text == "of" and (toks[i].text in _PARTITIVE or toks[i].has("num"))
            and np_start(toks, i + 2)):
        return None
    inner, j = parse_np(toks, i + 2, c)
    n = _PARTITIVE.get(toks[i].text) if toks[i].text in _PARTITIVE else int(toks[i].value("num"))
    if n is not None:
        inner.count, inner.det, inner.plural = n, "indefinite" if n == 1 else inner.det, n > 1
    else:
        inner.det, inner.plural = "universal", True
    inner.text = " ".join(t.text for t in toks[i:j])
    return inner, j


def _words(toks: list[Tok], i: int, c: Clause, np: NP) -> int:
    """The determiner, the modifiers and the head; returns the index after them."""
    negate = [False]  # a "not" before a colour or category word negates that word only
    while i < len(toks):
        j, ends = _modifier(toks, i, c, np, negate)
        if j is None:
            return i + 1 if _head(toks[i], np, negate[0]) else i
        i = j
        if ends:
            return i
    return i


def _modifier(toks: list[Tok], i: int, c: Clause, np: NP, negate: list[bool]) -> tuple[int | None, bool]:
    """One word before the head: (the next index, whether the phrase ends there), or (None, _) at the head."""
    t = toks[i]
    nxt_np = np_continues(toks, i + 1)
    fresh = not (np.colors or np.supers or np.sizes or np.shapes or np.categories or np.color_groups)
    if t.has("det") and (np.det is None or np.det == "universal") and fresh and not t.has("name") \
            and not (t.has("generic") and not nxt_np):
        np.det = t.value("det")
        if t.has("num") and t.value("det") != "indefinite":
            np.count = int(t.value("num"))
        return i + 1, False
    if t.has("neg"):
        negate[0] = True
        return i + 1, False
    if t.has("name") and not (t.has("color") and i + 1 < len(toks) and any(
            toks[i + 1].has(k) for k in ("noun", "category", "shape", "generic"))):  # "the orange fruit"
        np.head = ("name", t.value("name"))
        return i + 1, True
    if t.has("num") and not t.has("noun") and nxt_np:
        np.count = int(t.value("num"))
    elif t.has("ordinal") and nxt_np:
        np.ordinal = t.value("ordinal")
    elif t.has("super"):
        return _super(toks, i, c, np), False
    elif t.has("size") and nxt_np:
        np.sizes.append(t.value("size"))
    elif t.has("color_group"):
        np.color_groups.append(t.value("color_group"))
    elif t.has("color") and (nxt_np or not t.has("noun")):
        (np.neg_colors if negate[0] else np.colors).append(t.value("color"))
        negate[0] = False
        return i + 1, not nxt_np  # "the red one" missing: "the red" -> any red object
    elif starts_np_with_dir(toks, i):
        np.supers.append(["leftmost" if t.value("dir") == "left" else "rightmost", None])
    elif starts_np_with_middle(toks, i):
        np.supers.append(["middle", None])
    elif t.has("category") and nxt_np and not t.has("noun") and not (t.has("dish") or toks[i + 1].has("rel")):
        (np.neg_categories if negate[0] else np.categories).append(t.value("category"))
        negate[0] = False
    elif t.has("shape") and nxt_np and not t.has("noun"):
        np.shapes.append(t.value("shape"))
    elif t.has("noun") and nxt_np and i + 1 < len(toks) and toks[i + 1].has("dish"):
        np.dish_filling = t.value("noun")
    else:
        return None, False
    return i + 1, False


def _super(toks: list[Tok], i: int, c: Clause, np: NP) -> int:
    """A superlative before the head, with its landmark when one follows at once ("the closest to the ham")."""
    t = toks[i]
    np.supers.append([t.value("super"), None])
    i += 1
    if t.value("super") in ("closest", "farthest") and i < len(toks) and toks[i].has("rel") \
            and toks[i].value("rel") in ("to", "next_to", "from", "away_from") and " " not in t.text:
        j = i + 1
        if j < len(toks) and np_start(toks, j) and not toks[j].has("place"):
            lm, i = parse_np(toks, j, c)
            np.supers[-1][1] = lm
    return i


def _head(t: Tok, np: NP, negate: bool) -> bool:
    """Read `t` as the phrase's head; False when it is none (the phrase ended before it)."""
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
        return False
    np.plural = t.has("plural") or t.text in ("everything", "all", "objects", "items", "things")
    return True


def _comparative_landmark(toks: list[Tok], i: int, c: Clause, np: NP) -> int:
    """"the closest food item to the red cube": the landmark of a comparative comes after the head, unless the
    verb wants a destination and this is it ("move the closest fruit to the plate")."""
    pending = next((s for s in np.supers if s[0] in ("closest", "farthest") and s[1] is None), None)
    if pending is not None and i + 1 < len(toks) and toks[i].has("rel") and toks[i].value("rel") in (
            "to", "from", "next_to") and c.verb not in DEST_VERBS and np_start(toks, i + 1) \
            and not toks[i + 1].has("place"):
        pending[1], i = parse_np(toks, i + 1, c)
    return i


def _rank_after(toks: list[Tok], i: int, np: NP) -> int:
    """"the banana on the far right": a superlative after "on/at the" describes the phrase, never a destination."""
    j = i
    if j < len(toks) and toks[j].has("rel") and toks[j].value("rel") in ("on", "to", "at"):
        j += 1
        if j < len(toks) and toks[j].has("det"):
            j += 1
        if j < len(toks) and toks[j].has("super") and toks[j].value("super") in _RANKS and not (
                j + 1 < len(toks) and toks[j + 1].text == "of"):
            np.supers.append([toks[j].value("super"), None])
            i = j + 1
            if i < len(toks) and toks[i].text in ("side", "end", "one"):
                i += 1
    return i


def _post_supers(toks: list[Tok], i: int, c: Clause, np: NP) -> int:
    """Post-modifiers: "closest to the ham", "nearest the can", "that is nearest to the blue cube"."""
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
        if j + 1 < len(toks) and toks[j].has("det") and toks[j + 1].value("place") == "user":
            j += 1  # "closest to the person"
        if j < len(toks) and toks[j].has("place") and toks[j].value("place") == "user":
            np.supers.append([key, None])
            i = j + 1
        elif j < len(toks) and np_start(toks, j):
            lm, i = parse_np(toks, j, c)
            np.supers.append([key, lm])
        elif " " in toks[i].text:  # "closest to me"
            np.supers.append([key, None])
            i += 1
        else:
            break
    return i


def _parse_exclusions(toks: list[Tok], i: int, c: Clause, np: NP) -> int:
    """A negated post-modifier after the head ("everything that is not food", "the cubes which aren't red",
    "all objects other than the banana", "everything except food and the cup") names what the phrase leaves out."""
    while True:
        k = i
        while k < len(toks) and toks[k].only_stop:
            k += 1  # "that is", "which are"
        if not (k + 1 < len(toks) and toks[k].has("neg") and np_start(toks, k + 1)):
            return i
        k += 1
        while k < len(toks) and toks[k].has("neg"):
            k += 1  # "not ... except": stacked negation words read as one
        exs, i = parse_np_list(toks, k, c)
        for ex in exs:  # every object the excluded phrase describes is left out, not one of them
            ex.det, ex.plural = "universal", True
        np.excluded.extend(exs)
