"""Replay the seed's released programs through our session: `skillcomposer bench --replay-reference ...`.

Each of the seed's run files (the newest five of `none_<env>` for Coder, `eval_<env>` for Coder + Eval, as behind
the paper's Table 1) becomes one benchmark sequence. Its coder is `SeedReplayCoder`: a script, not an LLM, that
answers each prompt with the program the seed's GPT wrote for it in that run, mapped into our frame
(bench/frame_map.py). The program then takes the path every coder's program takes: parse, static validator,
dry run in a fork, real run, and the prompt's success check. One attempt, no evaluator: the seed's evaluator
already chose the program the file records, and a second try would be a program the seed never wrote.

Every run uses the scene's reference layout (world seed 0), the layout the seed's coordinates were read from.
A prompt a run file has no row for is answered with a refusal and recorded; the report leaves it out of the
averages (the seed's per-prompt means cover the rows present), and lists it.
"""

from __future__ import annotations

import csv
import importlib
import json
from dataclasses import dataclass, replace
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from ..core.roles import CoderReply, CoderRequest, DocRequest, EvalRequest, MacroDoc, Roles, Verdict
from ..program.model import Call, program_to_json
from ..program.parse import parse_program
from ..program.schemas import load_primitives
from ..session import Session
from .frame_map import FrameMap, SceneFrame, SeedFrame
from .reference import PAPER_RUNS
from .runner import BenchPlan
from .suite import Suite, load_suite

MISSING_ROW = "the seed's run file has no row for this prompt"


@lru_cache(maxsize=1)
def replay_data() -> dict[str, Any]:
    return yaml.safe_load(resources.files("skillcomposer.bench").joinpath("data/replay.yaml").read_text("utf-8"))


def folder_prefix(system: str) -> str:
    systems = replay_data()["systems"]
    if system not in systems:
        raise ValueError(f"cannot replay {system!r}: the seed's released runs cover {', '.join(systems)}")
    return systems[system]


def seed_run_files(ref_dir: Path, system: str, scene: str) -> list[Path]:
    """The run files behind the paper's figures for one system and scene, oldest first (run 1 = oldest)."""
    folder = Path(ref_dir) / "runs" / f"{folder_prefix(system)}_{scene}"
    return sorted(folder.glob("eval_*.csv"))[-PAPER_RUNS:]


# ------------------------------------------------------------------------------------------ reading the CSVs


@dataclass(frozen=True)
class SeedRow:
    prompt_id: int
    prompt: str  # as the seed's file wrote it (an earlier wording for some runs)
    code: str  # the raw cell: JSON lines, a JSON list, JSON over several lines, prose, or empty
    file: str
    line: int  # 1-based record number in the file


def read_seed_rows(path: Path, suite: Suite, scene: str) -> tuple[dict[int, SeedRow], list[str]]:
    """{prompt id: row} of one run file, and the prompts it has that the suite does not know (left out).
    A prompt given twice keeps its first row (the seed's scorer reads files top-down)."""
    rows: dict[int, SeedRow] = {}
    unknown: list[str] = []
    with Path(path).open(encoding="utf-8", newline="") as fh:
        for n, rec in enumerate(csv.DictReader(fh), start=1):
            text = rec.get("prompt") or ""
            p = suite.match_text(text)
            if p is None or p.env != scene:
                unknown.append(text)
                continue
            rows.setdefault(p.id, SeedRow(p.id, text, rec.get("code") or "", Path(path).name, n))
    return rows, unknown


# ------------------------------------------------------------------------------------------ the frame


def scene_frame(scene: str) -> SceneFrame:
    """Our scene's frame, from its data file (so a change of scale or origin there is followed here)."""
    module = importlib.import_module(f"skillcomposer.sim.scenes.{scene}")
    with open(module.DATA, encoding="utf-8") as fh:
        return SceneFrame.from_scene_data(yaml.safe_load(fh))


def seed_defaults(ref_dir: Path) -> dict[str, dict[str, Any]]:
    """The seed's primitive defaults, from its own schema file (reference/primitive_schemas.json)."""
    data = json.loads((Path(ref_dir) / "primitive_schemas.json").read_text(encoding="utf-8"))
    out: dict[str, dict[str, Any]] = {}
    for fn in data:
        props = (fn.get("parameters") or {}).get("properties") or {}
        out[fn["name"]] = {k: p["default"] for k, p in props.items() if p.get("default") is not None}
    return out


def our_defaults(function: str) -> dict[str, Any]:
    for s in load_primitives():
        if s.name == function:
            return {p.name: p.default for p in s.params if p.has_default}
    return {}


def frame_map(ref_dir: Path, scene: str) -> FrameMap:
    seed = replay_data()["seed"]
    sf = SeedFrame(table_top_y=float(seed["table_top_y"]), mouth=tuple(float(v) for v in seed["mouth"]),
                   mouth_radius=float(seed["mouth_radius"]), defaults=seed_defaults(ref_dir))
    mouth = {k: float(v) for k, v in our_defaults("move_to_object").items() if k.startswith("offset_")}
    return FrameMap(sf, scene_frame(scene), mouth)


# ------------------------------------------------------------------------------------------ the scripted roles


class SeedReplayCoder:
    """Answers with the seed's recorded program for the prompt, mapped into our frame. Not an LLM."""

    def __init__(self, rows: dict[int, SeedRow], fmap: FrameMap, source: str, suite: Suite | None = None):
        self.rows, self.fmap, self.suite = rows, fmap, suite or load_suite()
        self.label = f"seed-replay:{source}"

    def write(self, request: CoderRequest) -> CoderReply:
        p = self.suite.match_text(request.prompt)
        row = self.rows.get(p.id) if p is not None else None
        if row is None:
            return CoderReply(text="", refusal=MISSING_ROW, messages=[{"role": "replay", "content": MISSING_ROW}])
        text, mapped = self.mapped_text(row, request.prompt)
        note = {"role": "replay", "content": f"{row.file} record {row.line}", "seed_prompt": row.prompt,
                "seed_code": row.code, "mapped": mapped}
        return CoderReply(text=text, messages=[note])

    def mapped_text(self, row: SeedRow, prompt: str) -> tuple[str, list[dict[str, Any]] | None]:
        """The program in our frame as JSON; a cell that holds no program goes on unchanged, so the loop
        reports it as it would a coder's unreadable answer."""
        parsed = parse_program(row.code)
        if parsed.program is None or not parsed.program:
            return row.code, None
        calls = self.fmap.map_program(parsed.program, prompt)
        as_json = program_to_json(calls)
        return json.dumps(as_json), as_json


class ReplayEvaluator:
    """Never consulted (the replay runs with the evaluator off); present because a session has four roles."""

    label = "seed-replay"

    def judge(self, request: EvalRequest) -> Verdict:
        return Verdict(True, "the seed's evaluator already chose this program")


class ReplayDocumenter:
    label = "seed-replay"

    def document(self, request: DocRequest) -> MacroDoc:
        return MacroDoc(request.draft.name, request.draft.description)


class ReplaySummarizer:
    label = "seed-replay"

    def summarize(self, prompt: str, program: list[Call], outcome: dict[str, Any]) -> str:
        return ""  # the session falls back to its plain summary


@dataclass(frozen=True)
class ReplayFactory:
    """Builds a replay session for one benchmark sequence (picklable, for the worker processes).

    The runner's config names the sequence: variant = system, scene, seed = run - 1 (bench/runner.make_config)."""

    ref_dir: str

    def sequence_rows(self, system: str, scene: str, run: int) -> tuple[dict[int, SeedRow], str]:
        files = seed_run_files(Path(self.ref_dir), system, scene)
        if not 1 <= run <= len(files):
            raise ValueError(f"no seed run {run} for {system} in {scene}: {len(files)} run files")
        rows, _ = read_seed_rows(files[run - 1], load_suite(), scene)
        return rows, f"{files[run - 1].parent.name}/{files[run - 1].name}"

    def __call__(self, config):
        system, scene, run = config.loop.variant, config.scene, config.seed + 1
        rows, source = self.sequence_rows(system, scene, run)
        roles = Roles(SeedReplayCoder(rows, frame_map(Path(self.ref_dir), scene), source), ReplayEvaluator(),
                      ReplayDocumenter(), ReplaySummarizer())
        loop = replace(config.loop, evaluator=False, max_attempts=1, dry_run=True, learning=False)
        return Session(replace(config, loop=loop, seed=0), roles=roles)


def replay_plan(out: Path, systems: tuple[str, ...], scenes: tuple[str, ...], prompt_ids=None,
                config_path: str | None = None) -> BenchPlan:
    for s in systems:
        folder_prefix(s)  # an unknown system fails here, before any worker starts
    return BenchPlan(out=out, variants=systems, scenes=scenes, runs=PAPER_RUNS, flags={"llm": "offline"},
                     config_path=config_path, prompt_ids=prompt_ids)


def missing_rows(ref_dir: Path, systems, scenes, suite: Suite) -> set[tuple[str, str, int, int]]:
    """(system, scene, run, prompt id) the seed's files have no row for."""
    out = set()
    for system in systems:
        for scene in scenes:
            for run, f in enumerate(seed_run_files(ref_dir, system, scene), start=1):
                rows, _ = read_seed_rows(f, suite, scene)
                out |= {(system, scene, run, p.id) for p in suite.for_scene(scene) if p.id not in rows}
    return out
