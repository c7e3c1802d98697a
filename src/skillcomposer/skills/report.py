"""The skills results table: learning on the seed's released primitive-only runs, in both validity modes.

Corpora: every `eval_*.csv` under `runs/none_<env>` and `runs/eval_<env>` (the seed's systems without macro
learning, so their programs are primitives only), for Objects, Feeding and both together, read with the seed's
own primitive schemas. For each corpus and mode: Stitch's compression ratio (corpus cost before / after), the
ratio in calls, the valid macros found, whether pick-and-place, place-on-plate and hand-to-user patterns are
among them, and whether every program of the corpus expands back (with `program.expand` and the final macro
schemas) to exactly the primitives it replaced.

Patterns, over a macro's primitive body:
  - pick-and-place: grasp_object, later a move, later release_object;
  - place-on-plate: a move to an object whose name contains "plate", then release_object;
  - hand-to-user: grasp_object, later a move to the user: move_to_object to mouth/user/person, or (the seed
    had no mouth object) move_to_position to the seed's fixed user point (-1.02, 1.6, -0.07) absolute.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..program.model import Call, ParamRef
from ..program.naming import USER_TARGETS
from ..program.schemas import SchemaStore, load_primitives
from .corpus import read_many
from .learner import learn_with_settings
from .macro_schema import name_macros
from .relearn import verify_expansion

SEED_USER_POINT = (-1.02, 1.6, -0.07)
ENVS = ("objects", "feeding")


@dataclass
class Row:
    corpus: str
    mode: str
    programs: int
    unreadable: int
    ratio: float
    written_ratio: float
    call_ratio: float
    calls_before: int
    calls_after: int
    macros: list[str]
    pick_and_place: list[str]
    place_on_plate: list[str]
    hand_to_user: list[str]
    verified: bool
    seconds: float


def corpus_files(reference: Path, env: str) -> list[Path]:
    return sorted((reference / "runs" / f"none_{env}").glob("eval_*.csv")) + \
        sorted((reference / "runs" / f"eval_{env}").glob("eval_*.csv"))


def build_rows(reference: Path, modes: tuple[str, ...] = ("paper", "sequence"), progress: Any = None) -> list[Row]:
    prims = SchemaStore(load_primitives(str(reference / "primitive_schemas.json")))
    sets = {env: corpus_files(reference, env) for env in ENVS}
    sets["both"] = sets["objects"] + sets["feeding"]
    rows = []
    for name, files in sets.items():
        corpus = read_many(files)
        for mode in modes:
            if progress is not None:
                progress(f"{name} / {mode}")
            t = time.perf_counter()
            result = learn_with_settings(corpus.programs, prims, mode,  # type: ignore[arg-type]
                                         sources=[e.prompt for e in corpus.entries])
            seconds = time.perf_counter() - t
            named = name_macros(result.macros, prims, None, {}, set(), [e.prompt for e in corpus.entries],
                                result.originals)
            schemas = [s for s, _ in named]
            verified = not verify_expansion(result, schemas, prims, [])
            bodies = [(s.name, list(s.macro.body)) for s in schemas if s.macro is not None]
            rows.append(Row(
                corpus=name, mode=mode, programs=len(corpus.entries) - len(result.skipped),
                unreadable=len(corpus.problems) + len(result.skipped), ratio=result.ratio,
                written_ratio=result.written_ratio,
                call_ratio=result.call_ratio, calls_before=result.calls_before, calls_after=result.calls_after,
                macros=[n for n, _ in bodies],
                pick_and_place=[n for n, b in bodies if is_pick_and_place(b)],
                place_on_plate=[n for n, b in bodies if is_place_on_plate(b)],
                hand_to_user=[n for n, b in bodies if is_hand_to_user(b)],
                verified=verified, seconds=seconds))
    return rows


def _index(body: list[Call], fn: str, start: int = 0) -> int:
    return next((i for i in range(start, len(body)) if body[i].function == fn), -1)


def _is_move(c: Call) -> bool:
    return c.function in ("move_to_object", "move_to_position")


def is_pick_and_place(body: list[Call]) -> bool:
    g = _index(body, "grasp_object")
    if g < 0:
        return False
    m = next((i for i in range(g + 1, len(body)) if _is_move(body[i])), -1)
    return m >= 0 and _index(body, "release_object", m + 1) >= 0


def is_place_on_plate(body: list[Call]) -> bool:
    for a, b in itertools.pairwise(body):
        name = a.args.get("name")
        if (a.function == "move_to_object" and isinstance(name, str) and not isinstance(name, ParamRef)
                and "plate" in name.lower() and b.function == "release_object"):
            return True
    return False


def _to_user(c: Call) -> bool:
    if c.function == "move_to_object":
        name = c.args.get("name")
        return isinstance(name, str) and name.lower() in USER_TARGETS
    if c.function == "move_to_position" and c.args.get("relative") is False:
        point = tuple(c.args.get(k) for k in ("x", "y", "z"))
        return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in point) and \
            all(abs(float(v) - u) < 1e-6 for v, u in zip(point, SEED_USER_POINT))  # type: ignore[arg-type]
    return False


def is_hand_to_user(body: list[Call]) -> bool:
    g = _index(body, "grasp_object")
    return g >= 0 and any(_to_user(c) for c in body[g + 1:])


def markdown(rows: list[Row], reference: Path) -> str:
    def yes(names: list[str]) -> str:
        return f"yes ({', '.join(f'`{n}`' for n in names[:2])}{', ...' if len(names) > 2 else ''})" if names \
            else "no"

    lines = [
        "# Skill learning on the seed's released corpora",
        "",
        ("Produced by `skillcomposer skills table` (module `skillcomposer.skills.report`) from "
        f"`{reference}`: the seed's primitive-only runs (`runs/none_*` and `runs/eval_*`, every `eval_*.csv`), "
        "read with the seed's own primitive schemas; stitch-core 0.1.29, at most 20 iterations, at most 10 "
        "valid macros, our outer loop with each mode's settings from `skills/learning.yaml` (paper: arity <= 5, "
        "Stitch's choice as the paper had it; sequence: arity <= 8, the first macro chosen among the first three "
        "valid candidates by the compression of the whole run from each, a macro without parameters must serve programs "
        "of two different requests (told apart by the objects their programs touch), vector components completed "
        "as optional parameters, `get_info` calls (queries) left out of what is learned, an integer where the "
        "schema says number written as that float). Ratio = Stitch's corpus cost before / after; as written = the "
        "same cost of the programs as they are written (calls chained by `then`, last call last, a call's "
        "arguments as passed; no terminator symbols), before / after, the same count in both modes; calls = "
        "primitive calls before -> calls after rewriting. Paper mode writes programs as the paper did (last call "
        "in the last `then` slot); sequence mode ends every chain in a terminator symbol and allows a "
        "continuation variable."),
        "",
        ("| corpus | mode | programs | ratio | as written | calls | valid macros | pick-and-place | place-on-plate "
         "| hand-to-user | expands back exactly | time |"),
        "|---|---|---:|---:|---:|---|---:|---|---|---|---|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r.corpus} | {r.mode} | {r.programs} | {r.ratio:.2f}x | {r.written_ratio:.2f}x | {r.calls_before} -> {r.calls_after} "
            f"({r.call_ratio:.2f}x) | {len(r.macros)} | {yes(r.pick_and_place)} | {yes(r.place_on_plate)} | "
            f"{yes(r.hand_to_user)} | {'yes' if r.verified else 'NO'} | {r.seconds:.1f} s |")
    lines += ["", "Macros found (offline names from `program/naming.py`):", ""]
    for r in rows:
        lines.append(f"- {r.corpus} / {r.mode}: {', '.join(f'`{n}`' for n in r.macros) or 'none'}")
    lines += ["", "Unreadable rows (empty cells, prose) are left out: "
              + ", ".join(f"{r.corpus} {r.unreadable}" for r in rows if r.mode == rows[0].mode) + ".", ""]
    return "\n".join(lines)
