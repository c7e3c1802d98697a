"""A corpus from our own offline benchmark: the offline planner's programs for the 40 benchmark prompts.

Each prompt is planned from its scene's start state (the world built with a given seed, whose small jitter of the
object poses changes the coordinates the planner writes), so seeds play the part of the seed's runs: "runs 1-3"
are seeds 1-3. Prompts the planner refuses give no program. The prompts are read from the benchmark's data file
(`bench/data/prompts.yaml`, through the package's resources: its empty `__init__` runs, none of its
modules, which sit above this layer).
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources

import yaml

from ..planner.core import OfflinePlanner
from ..program.expand import ExpansionError, expand
from ..program.model import Call
from ..program.schemas import SchemaStore
from ..sim.world import World
from .corpus import Corpus, Entry


@dataclass(frozen=True)
class BenchPrompt:
    id: int
    env: str
    prompt: str


def bench_prompts() -> list[BenchPrompt]:
    raw = resources.files("skillcomposer.bench").joinpath("data/prompts.yaml").read_text(encoding="utf-8")
    data = yaml.safe_load(raw)
    return [BenchPrompt(int(p["id"]), str(p["env"]), str(p["prompt"])) for p in data["prompts"]]


def bench_corpus(env: str, seeds: tuple[int, ...], ids: set[int] | None = None) -> Corpus:
    """The planner's programs for the prompts of `env` (all, or those in `ids`), once per seed."""
    planner = OfflinePlanner()
    store = SchemaStore()
    entries: list[Entry] = []
    problems: list[str] = []
    prompts = [p for p in bench_prompts() if p.env == env and (ids is None or p.id in ids)]
    for seed in seeds:
        world = World(env, seed)
        info = world.get_info()
        for p in prompts:
            where = f"bench prompt {p.id}, seed {seed}"
            interp = planner.interpret(p.prompt, info)
            if interp.program is None:
                problems.append(f"{where}: refused ({interp.refusal})")
                continue
            try:
                program: list[Call] = expand(list(interp.program), store)
            except ExpansionError as exc:
                problems.append(f"{where}: {exc}")
                continue
            entries.append(Entry(p.prompt, program, where))
    return Corpus(entries, problems)

