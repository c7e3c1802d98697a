"""The benchmark suite: the seed's 40 prompts with their categories, read from `data/prompts.yaml`."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import yaml

SCENES = ("objects", "feeding")


@dataclass(frozen=True)
class BenchPrompt:
    id: int
    env: str  # "objects" | "feeding": the scene the prompt runs in
    category: str
    text: str
    earlier_variant: str | None = None  # the wording of the seed's runs before July 15


@dataclass(frozen=True)
class Category:
    name: str
    env: str
    example: str


@dataclass(frozen=True)
class Suite:
    prompts: tuple[BenchPrompt, ...]
    categories: tuple[Category, ...]
    source: str

    def for_scene(self, scene: str) -> list[BenchPrompt]:
        """The scene's prompts in benchmark order (the order learning accumulates in)."""
        return [p for p in self.prompts if p.env == scene]

    def by_id(self, pid: int) -> BenchPrompt:
        for p in self.prompts:
            if p.id == pid:
                return p
        raise KeyError(f"no benchmark prompt {pid}")

    def category_names(self, scenes: tuple[str, ...] | list[str] = SCENES) -> list[str]:
        return [c.name for c in self.categories if c.env in scenes]

    def match_text(self, text: str) -> BenchPrompt | None:
        """The prompt a seed CSV row means: exact wording, earlier wording, or curly/straight apostrophes."""
        want = _normal(text)
        for p in self.prompts:
            if want in (_normal(p.text), _normal(p.earlier_variant or "")):
                return p
        return None


def _normal(text: str) -> str:
    return " ".join(text.replace("\u2019", "'").split()).lower()


@lru_cache(maxsize=1)
def load_suite() -> Suite:
    raw = resources.files("skillcomposer.bench").joinpath("data/prompts.yaml").read_text(encoding="utf-8")
    data = yaml.safe_load(raw)
    prompts = tuple(
        BenchPrompt(int(p["id"]), p["env"], p["category"], p["prompt"], p.get("earlier_variant"))
        for p in data["prompts"]
    )
    cats = tuple(Category(c["name"], c["env"], c["example"]) for c in data["categories"])
    ids = [p.id for p in prompts]
    if ids != list(range(1, len(ids) + 1)):
        raise ValueError("bench/data/prompts.yaml: prompt ids must run 1..N in order")
    return Suite(prompts, cats, data["source"])
