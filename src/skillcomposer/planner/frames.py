"""Clause splitting and the clause parser: tagged tokens -> clause frames (verb, object phrases, destination, motion).

The parser fills slots rather than matching a fixed word order, because English moves arguments around freely
("move it to the right 50cm" / "move it 50cm to the right" / "50 cm right, the banana"). Noun phrases have a fixed
inner structure (nps.py): determiner, number, modifiers, head, post-modifiers ("the strawberry closest to the ham").
"""

from __future__ import annotations

from .nps import np_start, parse_np, parse_np_list, starts_np_with_dir, verb_at
from .slots import DEST_VERBS, HEADS, NP, NP_START, Clause, Dest, ParseProblem
from .tokens import Tok

__all__ = ["DEST_VERBS", "HEADS", "NP", "NP_START", "Clause", "Dest", "ParseProblem", "parse", "parse_clause",
           "split_clauses"]


# -- splitting ----------------------------------------------------------------------------------------------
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
            elif j < len(toks) and (verb_at(toks, j) or (t.has("comma") and _motion_start(toks, j))):
                cut()
                if not verb_at(toks, j):
                    clauses[-1].append(Tok("cont:", []))  # ", 20 cm up": a motion word after a comma only
                i = j - 1
            else:
                clauses[-1].append(t)
        elif t.has("by") and i + 1 < len(toks) and verb_at(toks, _next_meaningful(toks, i + 1)):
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
    has_verb_later = [any(verb_at(toks, j) for j in range(i, len(toks))) for i in range(len(toks))]
    i = 0
    while i < len(toks):
        t = toks[i]
        # before the verb only filler may stand ("please", "can you", "first", "now")
        if c.verb is None and has_verb_later[i] and not verb_at(toks, i) and (
                t.only_stop or t.has("stop") or t.has("seq") or t.has("break") or t.has("and")):
            i += 1
            continue
        for read in _READERS:
            j = read(toks, i, c)
            if j is not None:
                i = j
                break
        else:
            if t.has("unknown"):
                c.unknown.append(t.text)
            i += 1
    _attach_filters(c)
    return c


# Each reader takes the clause's token at i when it is its kind and returns the index after what it read, else
# None; the first that takes it wins (the order is the precedence).
def _read_verb(toks: list[Tok], i: int, c: Clause) -> int | None:
    t = toks[i]
    if c.verb is None and not c.unsupported and verb_at(toks, i):
        if t.has("verb"):
            c.verb, c.verb_word = t.value("verb"), t.text
        else:
            c.unsupported.append(t.text)
        return i + 1
    if t.has("unsupported") and verb_at(toks, i) and not t.has("category"):
        c.unsupported.append(t.text)
        return i + 1
    return None


def _read_amount(toks: list[Tok], i: int, c: Clause) -> int | None:
    t, prev = toks[i], toks[i - 1] if i > 0 else None
    if t.has("num") and i + 1 < len(toks) and toks[i + 1].has("unit"):
        c.distance = t.value("num") * toks[i + 1].value("unit")
        return i + 2
    if t.has("num") and i + 2 < len(toks) and toks[i + 1].text in ("a", "an") and toks[i + 2].has("unit"):
        c.distance = t.value("num") * toks[i + 2].value("unit")  # "half a metre"
        return i + 3
    if t.has("by") and i + 1 < len(toks) and (toks[i + 1].has("num") or toks[i + 1].has("sort_key")):
        return i + 1
    if t.has("sort_key") and (prev is not None and (prev.has("by") or prev.has("stop"))):
        c.sort_key = t.value("sort_key")
        return i + 1
    return None


def _read_direction(toks: list[Tok], i: int, c: Clause) -> int | None:
    t = toks[i]
    if not t.has("dir") or starts_np_with_dir(toks, i):
        return None
    if not (c.objects or c.gripper or c.dirs or c.dests):
        c.pp_first = True
    if t.text == "back" and c.distance is None and not _later_distance(toks, i) and c.verb in (
            "place", "move", "pick", None):
        c.dests.append(Dest(None, place="back", text="back"))
    elif i + 1 < len(toks) and toks[i + 1].value("place") == "table_side" and not toks[i + 1].has("name") \
            and t.value("dir") in _TABLE_SIDES:
        # "the table's left side", "the left edge": that side of the table, not a shift and a side
        c.dests.append(Dest(None, place="side", side=t.value("dir"), text=f"{t.text} {toks[i + 1].text}"))
        return i + 2
    else:
        c.dirs.append(t.value("dir"))
        c.dir_words.append(t.text)
    return i + 1


def _read_destination(toks: list[Tok], i: int, c: Clause) -> int | None:
    t, prev = toks[i], toks[i - 1] if i > 0 else None
    if t.has("rel") and not (t.has("by") and i + 1 < len(toks) and toks[i + 1].has("num")):
        if not (c.objects or c.gripper or c.dests):
            c.pp_first = True
        dest, i = _parse_pp(toks, i, c)
        if dest is not None:
            c.dests.append(dest)
        return i
    if t.has("place") and not (t.has("pron") and c.verb not in ("feed",)):
        if not (c.objects or c.gripper):
            c.pp_first = True
        if prev is not None and prev.value("place") == t.value("place") and c.dests \
                and c.dests[-1].place == t.value("place"):
            return i + 1  # "give her face ...": the same place again
        c.dests.append(Dest(None, place=t.value("place"), text=t.text))
        return i + 1
    if t.has("together"):
        c.dests.append(Dest("next_to", place="together", text=t.text))
        return i + 1
    return None


def _read_object(toks: list[Tok], i: int, c: Clause) -> int | None:
    t = toks[i]
    if t.has("gripper"):
        c.gripper = True
        return i + 1
    if np_start(toks, i):
        nps, j = parse_np_list(toks, i, c)
        if j > i:
            c.objects.extend(nps)
            return j
        if t.has("seq") or t.has("stop"):  # "feed the peach first": an ordinal with no noun after it
            return i + 1
    return None


_READERS = (_read_verb, _read_amount, _read_direction, _read_destination, _read_object)


_TABLE_SIDES = ("left", "right", "toward_user", "away_user")
_TABLE_SIDE_OF = {"left_of": "left", "right_of": "right", "in_front_of": "toward_user", "behind": "away_user"}


def _later_distance(toks: list[Tok], i: int) -> bool:
    return any(t.has("unit") for t in toks[i:])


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
        end = i + 1
        if end < len(toks) and toks[end].value("place") in ("table", "table_side") and not toks[end].has("name"):
            end += 1  # "on the left edge of the table": one side, said in more words
        d = Dest(None, place="side", side=toks[i].value("dir"), text=" ".join(x.text for x in toks[start:end]))
        return d, end
    if i < len(toks) and toks[i].value("place") in ("table", "table_side") and rel in _TABLE_SIDE_OF \
            and not toks[i].has("name"):
        # "on the left side of the table", "behind the table": the table is the frame here, so its side is
        # meant, not a spot past the table's own footprint
        return Dest(None, place="side", side=_TABLE_SIDE_OF[rel],
                    text=" ".join(x.text for x in toks[start:i + 1])), i + 1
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
    if i < len(toks) and np_start(toks, i):
        if rel == "between":
            nps, i = parse_np_list(toks, i, c)
        else:
            np, i = parse_np(toks, i, c)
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
