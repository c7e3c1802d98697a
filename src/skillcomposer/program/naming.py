"""Names and descriptions for macros, derived from the body alone: the offline documenter (planner/) and the
library's fallback (skills/) both use them, so offline and library names agree.

The body is read as a few steps (pick, place, move, drop, look, ...) and the steps are named in the words a user
would use: `pick_and_place_object`, `place_object_on_plate`, `hand_object_to_user`, `move_above_object`.
Works over any schema set: unknown primitives are named after themselves.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .model import Call, ParamRef

USER_TARGETS = frozenset({"mouth", "user", "person", "hand", "face"})
MAX_NAME = 48


@dataclass(frozen=True)
class _Step:
    verb: str  # pick | place | drop | move | release | look | pick_place | other
    obj: str = ""  # word for the thing acted on ("object" for a parameter)
    dest: str = ""  # word for the destination ("object", "plate", "user", "position", "offset")
    above: bool = False
    function: str = ""
    obj_label: str = ""  # the constant's own spelling, e.g. "Cube1", for descriptions
    dest_label: str = ""


def derive_name(body: list[Call] | tuple[Call, ...], taken: set[str] | frozenset[str] = frozenset()) -> str:
    """A readable snake_case name for the body, made unique against `taken` (suffix _2, _3, ...)."""
    return unique_name(_base_name(_steps(list(body))), taken)


def derive_description(body: list[Call] | tuple[Call, ...]) -> str:
    groups: list[list[_Step]] = []
    for st in _steps(list(body)):
        if groups and _replace_obj(groups[-1][0], "object") == _replace_obj(st, "object"):
            groups[-1].append(st)
        else:
            groups.append([st])
    parts: list[str] = []
    for g in groups:
        labels = [_obj_text(st) for st in g]
        if len(g) == 1:
            parts.append(_describe(g[0], labels[0]))
        elif len(set(labels)) == 1:
            parts.append(f"{_describe(g[0], labels[0])} (x{len(g)})")
        else:
            listed = ", ".join(labels[:-1]) + " and " + labels[-1]
            parts.append(_describe(g[0], f"{listed}, one at a time,").replace(" it ", " each "))
    if len(parts) > 4:
        parts = parts[:3] + [f"{len(parts) - 3} more steps"]
    text = "; then ".join(p for p in parts if p)
    return (text[:1].upper() + text[1:] + ".") if text else "A sequence of primitive calls."


def unique_name(base: str, taken: set[str] | frozenset[str]) -> str:
    base = snake(base) or "skill"
    name, n = base, 2
    while name in taken:
        name = f"{base}_{n}"
        n += 1
    return name


def snake(text: str) -> str:
    out: list[str] = []
    prev_lower = False
    for ch in text.strip():
        if ch.isalnum() and ch.isascii():
            if ch.isupper() and prev_lower:
                out.append("_")
            out.append(ch.lower())
            prev_lower = ch.islower() or ch.isdigit()
        else:
            if out and out[-1] != "_":
                out.append("_")
            prev_lower = False
    name = "".join(out).strip("_")
    while "__" in name:
        name = name.replace("__", "_")
    if name and name[0].isdigit():
        name = "skill_" + name
    return name[:MAX_NAME].rstrip("_")


MAX_IDENTIFIER = 64  # the longest skill name a library, an export file or a rename takes


def is_snake_identifier(name: Any) -> bool:
    return name_problem(name) is None


def name_problem(name: Any) -> str | None:
    """Why `name` cannot name a skill (lower-case snake_case, ASCII, at most 64 characters), or None."""
    if not isinstance(name, str) or not name:
        return "the name is empty"
    if len(name) > MAX_IDENTIFIER:
        return f"it is {len(name)} characters long; at most {MAX_IDENTIFIER}"
    bad = sorted({ch for ch in name if not (ch.isascii() and (ch.isalnum() or ch == "_"))})
    if bad:
        return f"it has {' '.join(repr(ch) for ch in bad)}: use lower-case letters, digits and _ (e.g. stack_cubes)"
    if name[0].isdigit() or name.startswith("_"):
        return "it must start with a letter"
    if name != name.lower():
        return "use lower-case letters (e.g. stack_cubes, not StackCubes)"
    return None


# --- reading the body as steps -------------------------------------------------------------------------------


def _word(value: Any) -> str:
    if isinstance(value, ParamRef) or value is None:
        return "object"
    if isinstance(value, str):
        w = snake(value)
        return "user" if w in USER_TARGETS else (w or "object")
    return "object"


def _label(value: Any) -> str:
    return value if isinstance(value, str) and not isinstance(value, ParamRef) else ""


def _dest_label(c: Call) -> str:
    if c.function != "move_to_object":
        return ""
    w = _word(c.args.get("name"))
    return "" if w in ("object", "user") else _label(c.args.get("name"))


def _is_move(c: Call) -> bool:
    return c.function in ("move_to_object", "move_to_position")


def _dest(c: Call) -> tuple[str, bool]:
    if c.function == "move_to_object":
        oz = c.args.get("offset_z", c.args.get("offset_y"))
        above = isinstance(oz, (int, float)) and not isinstance(oz, bool) and oz > 0
        return _word(c.args.get("name")), above
    rel = c.args.get("relative")
    return ("offset" if rel is True else "position"), False


def _steps(body: list[Call]) -> list[_Step]:
    steps: list[_Step] = []
    i = 0
    while i < len(body):
        c = body[i]
        nxt = body[i + 1] if i + 1 < len(body) else None
        if (c.function == "move_to_object" and nxt is not None and nxt.function == "grasp_object"
                and c.args.get("name") == nxt.args.get("name")):
            steps.append(_Step("pick", obj=_word(nxt.args.get("name")), obj_label=_label(nxt.args.get("name"))))
            i += 2
        elif c.function == "grasp_object":
            steps.append(_Step("pick", obj=_word(c.args.get("name")), obj_label=_label(c.args.get("name"))))
            i += 1
        elif _is_move(c) and nxt is not None and nxt.function == "release_object":
            dest, _ = _dest(c)
            drop = nxt.args.get("lift_before_release") is True
            steps.append(_Step("drop" if drop else "place", dest=dest, dest_label=_dest_label(c)))
            i += 2
        elif _is_move(c):
            dest, above = _dest(c)
            steps.append(_Step("move", dest=dest, above=above, dest_label=_dest_label(c)))
            i += 1
        elif c.function == "release_object":
            steps.append(_Step("drop" if c.args.get("lift_before_release") is True else "release"))
            i += 1
        elif c.function == "get_info":
            steps.append(_Step("look"))
            i += 1
        else:
            steps.append(_Step("other", function=c.function))
            i += 1
    merged: list[_Step] = []
    for s in steps:
        prev = merged[-1] if merged else None
        if prev is not None and prev.verb == "pick" and s.verb in ("place", "drop"):
            merged[-1] = _Step("pick_place" if s.verb == "place" else "pick_drop", obj=prev.obj, dest=s.dest,
                               obj_label=prev.obj_label, dest_label=s.dest_label)
        elif prev is not None and prev.verb == "pick" and s.verb == "move" and s.dest == "user":
            merged[-1] = _Step("hand", obj=prev.obj, dest="user", obj_label=prev.obj_label)
        elif prev is not None and prev.verb == "hand" and s.verb in ("release", "drop"):
            continue
        else:
            merged.append(s)
    return merged


def _step_name(s: _Step) -> str:
    obj = s.obj or "object"
    if s.verb == "pick":
        return f"pick_up_{obj}"
    if s.verb == "hand":
        return f"hand_{obj}_to_user"
    if s.verb in ("pick_place", "pick_drop"):
        verb = "place" if s.verb == "pick_place" else "drop"
        if s.dest == "user":
            return f"hand_{obj}_to_user"
        if s.dest == "object":
            return f"pick_and_{verb}_{obj}"
        if s.dest == "position":
            return f"pick_and_{verb}_{obj}_at_position"
        if s.dest == "offset":
            return f"pick_and_{verb}_{obj}_by_offset"
        return f"{verb}_{obj}_on_{s.dest}"
    if s.verb in ("place", "drop"):
        if s.dest == "user":
            return f"{s.verb}_held_object_at_user"
        where = {"object": "on_object", "position": "at_position", "offset": "by_offset"}.get(s.dest, f"on_{s.dest}")
        return f"{s.verb}_held_object_{where}"
    if s.verb == "move":
        if s.dest in ("position", "offset"):
            return "move_by_offset" if s.dest == "offset" else "move_to_position"
        return f"move_above_{s.dest}" if s.above else f"move_to_{s.dest}"
    if s.verb == "release":
        return "release_object"
    if s.verb == "drop":
        return "drop_object"
    if s.verb == "look":
        return "look"
    return s.function or "step"


def _base_name(steps: list[_Step]) -> str:
    # Runs of the same step collapse: twice / 3_times on one object, "3_objects" over different ones.
    groups: list[list[_Step]] = []
    for st in steps:
        if groups and _replace_obj(groups[-1][0], "object") == _replace_obj(st, "object"):
            groups[-1].append(st)
        else:
            groups.append([st])
    parts = []
    for g in groups:
        k = len(g)
        if k == 1:
            parts.append(_step_name(g[0]))
        elif len({st.obj for st in g}) == 1:
            parts.append(_step_name(g[0]) + ("_twice" if k == 2 else f"_{k}_times"))
        else:
            parts.append(_step_name(_replace_obj(g[0], f"{k}_objects")))
    if len(parts) > 1 and parts[0] == "look":
        parts = parts[1:]
    name = "_then_".join(parts)
    if len(name) > MAX_NAME and len(parts) > 2:
        name = f"{parts[0]}_then_more"
    if len(name) > MAX_NAME:
        name = parts[0]
    if len(name) > MAX_NAME:
        name = name[:MAX_NAME].rsplit("_", 1)[0]
    return name


def _replace_obj(st: _Step, obj: str) -> _Step:
    return _Step(st.verb, obj if st.obj else "", st.dest, st.above, st.function, "", st.dest_label)


def _obj_text(s: _Step) -> str:
    return s.obj_label or "an object"


def _describe(s: _Step, obj: str) -> str:
    dest = {"object": "another object", "position": "a position", "offset": "an offset from where the gripper is",
            "user": "the user"}.get(s.dest, s.dest_label or s.dest)
    if s.verb == "pick":
        return f"pick up {obj}"
    if s.verb == "hand":
        return f"pick up {obj} and bring it to the user"
    if s.verb == "pick_place":
        return f"pick up {obj} and place it on {dest}" if s.dest not in ("position", "offset") else \
            f"pick up {obj} and set it down at {dest}"
    if s.verb == "pick_drop":
        return f"pick up {obj} and drop it over {dest}"
    if s.verb == "place":
        return f"set the held object down on {dest}"
    if s.verb == "drop":
        return f"drop the held object over {dest}" if s.dest else "drop the held object"
    if s.verb == "move":
        return f"move the gripper {'above' if s.above else 'to'} {dest}"
    if s.verb == "release":
        return "release the held object"
    if s.verb == "look":
        return "look at the scene"
    return f"call {s.function}"
