"""A user-study file (YAML): the conditions compared, the practice task, the tasks and the questionnaires.

Every problem is reported as a StudyError naming the file and the place in it, before anything runs. A condition
is a variant of the system plus optional LLM settings; the participant never sees its name.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from ..bench.tasks import TASKS
from ..config import BACKENDS, SCENES, VARIANTS, Config, ConfigError, apply_variant, validate_config
from ..core.errors import SkillComposerError

LLM_KEYS = ("backend", "model", "base_url", "gguf_path")
LIKERT_POINTS = 7
SUS_POINTS = 5


class StudyError(SkillComposerError, ValueError):
    """The study file is missing, unreadable or wrong; the message says where and how to fix it."""


@dataclass(frozen=True)
class Condition:
    name: str
    variant: str
    llm: dict[str, str] = field(default_factory=dict)  # overrides of the server's LLM settings

    def config(self, base: Config, scene: str) -> Config:
        """The server's config with this condition's variant and LLM settings, in `scene`."""
        llm = replace(base.llm, **self.llm)  # the API key stays the server's: it never goes in a study file
        return replace(base, llm=llm, loop=apply_variant(base.loop, self.variant), scene=scene, db_path=None)


@dataclass(frozen=True)
class StudyTask:
    id: str
    scene: str
    instruction: str
    check: int | None = None  # a benchmark prompt id whose success check decides the outcome


@dataclass(frozen=True)
class LikertItem:
    id: str
    text: str
    low: str = "Strongly disagree"
    high: str = "Strongly agree"


@dataclass(frozen=True)
class Study:
    name: str
    conditions: tuple[Condition, ...]
    practice: StudyTask | None
    tasks: tuple[StudyTask, ...]
    sus: bool
    likert: tuple[LikertItem, ...]
    path: str = ""

    def condition(self, name: str) -> Condition:
        for c in self.conditions:
            if c.name == name:
                return c
        raise KeyError(name)

    def task(self, task_id: str) -> StudyTask:
        if self.practice is not None and task_id == self.practice.id:
            return self.practice
        for t in self.tasks:
            if t.id == task_id:
                return t
        raise KeyError(task_id)


def load_study(path: str | Path) -> Study:
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise StudyError(f"{p}: no such study file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise StudyError(f"{p}: cannot read the study file ({e})") from None
    return parse_study(text, str(p))


def parse_study(text: str, where: str = "study file") -> Study:
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise StudyError(f"{where}: not valid YAML ({' '.join(str(e).split())})") from None
    if not isinstance(raw, dict):
        raise StudyError(f"{where}: expected a mapping with conditions, tasks and questionnaires at the top")
    _known(raw, {"name", "conditions", "practice", "tasks", "questionnaires"}, where)
    conditions = _conditions(raw.get("conditions"), where)
    tasks = _tasks(raw.get("tasks"), where)
    practice = None
    if raw.get("practice") is not None:
        practice = _task(raw["practice"], f"{where}: practice", default_id="practice")
        if practice.id in {t.id for t in tasks}:
            raise StudyError(f"{where}: practice: its id {practice.id!r} is also a task's id")
    sus, likert = _questionnaires(raw.get("questionnaires"), where)
    name = raw.get("name", Path(where).stem)
    if not isinstance(name, str) or not name.strip():
        raise StudyError(f"{where}: name must be a non-empty string")
    return Study(name.strip(), conditions, practice, tasks, sus, likert, where)


def _known(d: dict, keys: set[str], where: str) -> None:
    extra = sorted(str(k) for k in d if k not in keys)
    if extra:
        raise StudyError(f"{where}: unknown key{'s' if len(extra) > 1 else ''} {', '.join(extra)} "
                         f"(expected {', '.join(sorted(keys))})")


def _text(d: dict, key: str, where: str) -> str:
    v = d.get(key)
    if not isinstance(v, str) or not v.strip():
        raise StudyError(f"{where}: {key} must be a non-empty string")
    return v.strip()


def _conditions(raw: Any, where: str) -> tuple[Condition, ...]:
    if not isinstance(raw, list) or len(raw) < 2:
        raise StudyError(f"{where}: conditions must be a list of at least two (a study compares systems)")
    out: list[Condition] = []
    for i, c in enumerate(raw):
        at = f"{where}: conditions[{i}]"
        if not isinstance(c, dict):
            raise StudyError(f"{at}: expected a mapping with name and variant")
        _known(c, {"name", "variant", "llm"}, at)
        name = _text(c, "name", at)
        if not name.replace("-", "").replace("_", "").isalnum() or not name.isascii():
            raise StudyError(f"{at}: name {name!r} must be letters, digits, - and _ (it names files and columns)")
        variant = c.get("variant", "full")
        if variant not in VARIANTS:
            raise StudyError(f"{at}: unknown variant {variant!r}: use one of {', '.join(VARIANTS)}")
        llm = c.get("llm") or {}
        if not isinstance(llm, dict):
            raise StudyError(f"{at}: llm must be a mapping (backend, model, base_url, gguf_path)")
        _known(llm, set(LLM_KEYS), f"{at}: llm")
        if "backend" in llm and llm["backend"] not in BACKENDS:
            raise StudyError(f"{at}: llm: unknown backend {llm['backend']!r}: use one of {', '.join(BACKENDS)}")
        for k, v in llm.items():
            if not isinstance(v, str):
                raise StudyError(f"{at}: llm: {k} must be a string")
        out.append(Condition(name, variant, dict(llm)))
    names = [c.name for c in out]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise StudyError(f"{where}: conditions: the name {dup[0]!r} is used twice; names must differ")
    return tuple(out)


def _tasks(raw: Any, where: str) -> tuple[StudyTask, ...]:
    if not isinstance(raw, list) or not raw:
        raise StudyError(f"{where}: tasks must be a non-empty list")
    out = [_task(t, f"{where}: tasks[{i}]") for i, t in enumerate(raw)]
    ids = [t.id for t in out]
    dup = sorted({n for n in ids if ids.count(n) > 1})
    if dup:
        raise StudyError(f"{where}: tasks: the id {dup[0]!r} is used twice; ids must differ")
    return tuple(out)


def _task(raw: Any, at: str, default_id: str | None = None) -> StudyTask:
    if not isinstance(raw, dict):
        raise StudyError(f"{at}: expected a mapping with scene and instruction")
    _known(raw, {"id", "scene", "instruction", "check"}, at)
    tid = raw.get("id", default_id)
    if isinstance(tid, int) and not isinstance(tid, bool):
        tid = str(tid)
    if not isinstance(tid, str) or not tid.strip() or not tid.strip().replace("_", "").replace("-", "").isalnum():
        raise StudyError(f"{at}: id must be a short name of letters, digits, - and _ (e.g. peach)")
    scene = raw.get("scene")
    if scene not in SCENES:
        raise StudyError(f"{at}: scene must be one of {', '.join(SCENES)}, not {scene!r}")
    check = raw.get("check")
    if check is not None and (isinstance(check, bool) or not isinstance(check, int) or check not in TASKS):
        raise StudyError(f"{at}: check {check!r} is not a benchmark success check: use a prompt id "
                         f"{min(TASKS)}-{max(TASKS)} (bench/data/prompts.yaml)")
    return StudyTask(tid.strip(), scene, _text(raw, "instruction", at), check)


def _questionnaires(raw: Any, where: str) -> tuple[bool, tuple[LikertItem, ...]]:
    at = f"{where}: questionnaires"
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise StudyError(f"{at}: expected a mapping with sus (true/false) and likert (a list of items)")
    _known(raw, {"sus", "likert"}, at)
    sus = raw.get("sus", True)
    if not isinstance(sus, bool):
        raise StudyError(f"{at}: sus must be true or false")
    items_raw = raw.get("likert") or []
    if not isinstance(items_raw, list):
        raise StudyError(f"{at}: likert must be a list of items with id and text")
    items = []
    for i, it in enumerate(items_raw):
        here = f"{at}: likert[{i}]"
        if not isinstance(it, dict):
            raise StudyError(f"{here}: expected a mapping with id and text")
        _known(it, {"id", "text", "low", "high"}, here)
        iid = _text(it, "id", here)
        if not iid.replace("_", "").isalnum() or iid.lower().startswith("sus"):
            raise StudyError(f"{here}: id {iid!r} must be letters, digits and _ and not start with 'sus'")
        items.append(LikertItem(iid, _text(it, "text", here), it.get("low", "Strongly disagree"),
                                it.get("high", "Strongly agree")))
    ids = [i.id for i in items]
    dup = sorted({n for n in ids if ids.count(n) > 1})
    if dup:
        raise StudyError(f"{at}: likert: the id {dup[0]!r} is used twice")
    if not sus and not items:
        raise StudyError(f"{at}: nothing to ask: set sus: true or list likert items")
    return sus, tuple(items)


def sus_items() -> list[str]:
    raw = yaml.safe_load(resources.files("skillcomposer.study").joinpath("data/sus.yaml").read_text("utf-8"))
    return list(raw["items"])


def sus_score(answers: list[int]) -> float:
    """The standard SUS score (0-100) from the ten answers on the 1-5 scale, in item order: odd items count
    answer - 1, even items 5 - answer, and the sum is scaled by 2.5."""
    if len(answers) != 10:
        raise ValueError(f"SUS needs 10 answers, got {len(answers)}")
    total = 0
    for i, a in enumerate(answers, start=1):
        if isinstance(a, bool) or not isinstance(a, int) or not 1 <= a <= SUS_POINTS:
            raise ValueError(f"SUS item {i}: answer {a!r} is not on the 1-{SUS_POINTS} scale")
        total += (a - 1) if i % 2 == 1 else (SUS_POINTS - a)
    return total * 2.5


def check_config(study: Study, base: Config) -> None:
    """Each condition's settings must make a valid config (a missing model or URL fails at start, not mid-study)."""
    for c in study.conditions:
        try:
            validate_config(c.config(base, study.tasks[0].scene))
        except ConfigError as e:
            raise StudyError(f"{study.path}: condition {c.name!r}: {e}") from None
