"""Typed settings for the LLM backend and the generate-test loop.

Precedence, highest first: command-line flags > environment variables > the config file (YAML, `--config PATH`
or ~/.config/skillcomposer/config.yaml) > defaults. With nothing configured the backend is the offline planner.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import yaml

from .core.errors import SkillComposerError

BACKENDS = ("offline", "openai", "local")
SCENES = ("objects", "feeding", "bananas")
SCENE_FILE_SUFFIXES = (".yaml", ".yml")  # a scene of one's own, in the format of sim/scenes/objects.yaml
# The paper's four ablation systems: (evaluator on, learning on).
VARIANTS: dict[str, tuple[bool, bool]] = {
    "coder": (False, False),
    "coder+eval": (True, False),
    "coder+stitch": (False, True),
    "full": (True, True),
}
LEARN_MODES = ("sequence", "paper")
EVALUATOR_POLICIES = ("lenient", "strict")  # agent/objections.yaml defines them
DEFAULT_CONFIG_PATH = Path("~/.config/skillcomposer/config.yaml")
ENV_VARS = ("SKILLCOMPOSER_LLM", "SKILLCOMPOSER_MODEL", "SKILLCOMPOSER_BASE_URL", "SKILLCOMPOSER_API_KEY")


class ConfigError(SkillComposerError, ValueError):
    """A setting is missing or wrong; the message says which and how to fix it."""


@dataclass
class LLMSettings:
    backend: str = "offline"
    model: str | None = None
    base_url: str | None = None
    api_key: str | None = field(default=None, repr=False)
    timeout: float = 60.0
    max_retries: int = 2
    temperature: float = 0.0
    seed: int = 0
    gguf_path: str | None = None
    max_tokens: int = 1024
    # auto: ask for tool calls / json_schema output and fall back to plain text when the server rejects them.
    structured: str = "auto"
    n_ctx: int = 4096

    def __repr__(self) -> str:
        shown = ", ".join(
            f"{f.name}={getattr(self, f.name)!r}" for f in fields(self) if f.name != "api_key"
        )
        key = "None" if self.api_key is None else "'***'"
        return f"LLMSettings({shown}, api_key={key})"

    @property
    def label(self) -> str:
        if self.backend == "offline":
            return "offline planner"
        if self.backend == "local":
            return f"local:{Path(self.gguf_path).name if self.gguf_path else 'SmolLM2-135M'}"
        return f"openai:{self.model or 'server default model'}@{self.base_url or 'api.openai.com'}"


@dataclass
class LoopSettings:
    max_attempts: int = 5
    evaluator: bool = True
    learning: bool = True
    dry_run: bool = True
    # Simulate once: the real world adopts the accepted program's dry run (sim/tape.py) instead of running it
    # again; false (--second-run) runs it a second time for real.
    replay_dry_run: bool = True
    learn_mode: str = "sequence"
    # strict: the paper's loop (an evaluator objection always blocks); lenient: see agent/objections.yaml.
    evaluator_policy: str = "lenient"

    @property
    def variant(self) -> str:
        for name, (ev, le) in VARIANTS.items():
            if (ev, le) == (self.evaluator, self.learning):
                return name
        return "full"  # unreachable: the table covers all four combinations


@dataclass
class Config:
    llm: LLMSettings = field(default_factory=LLMSettings)
    loop: LoopSettings = field(default_factory=LoopSettings)
    scene: str = "objects"
    seed: int = 0
    db_path: str | None = None

    def with_variant(self, variant: str) -> Config:
        return replace(self, loop=apply_variant(self.loop, variant))


def apply_variant(loop: LoopSettings, variant: str) -> LoopSettings:
    if variant not in VARIANTS:
        raise ConfigError(f"unknown variant {variant!r}: choose one of {', '.join(VARIANTS)}")
    ev, le = VARIANTS[variant]
    return replace(loop, evaluator=ev, learning=le)


# ---- loading -------------------------------------------------------------------------------------------------

_LLM_KEYS = {f.name for f in fields(LLMSettings)}
_LOOP_KEYS = {f.name for f in fields(LoopSettings)}
_TOP_KEYS = {"llm", "loop", "scene", "seed", "db", "variant"}


def read_config_file(path: str | os.PathLike | None, *, required: bool) -> dict[str, Any]:
    """The YAML file as a dict ({} if absent and not required)."""
    p = Path(path if path is not None else DEFAULT_CONFIG_PATH).expanduser()
    if not p.exists():
        if required:
            raise ConfigError(f"config file {p} does not exist: fix the --config path")
        return {}
    try:
        data = yaml.safe_load(p.read_text(encoding="utf-8"))
    except yaml.YAMLError as e:
        raise ConfigError(f"config file {p} is not valid YAML ({_first_line(e)}): fix the file") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"config file {p} must hold a mapping like 'llm: {{backend: openai}}'")
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise ConfigError(
            f"config file {p}: unknown key(s) {', '.join(sorted(map(str, unknown)))}; "
            f"allowed: {', '.join(sorted(_TOP_KEYS))}"
        )
    for section, allowed in (("llm", _LLM_KEYS), ("loop", _LOOP_KEYS)):
        sec = data.get(section)
        if sec is None:
            continue
        if not isinstance(sec, dict):
            raise ConfigError(f"config file {p}: '{section}' must be a mapping")
        bad = set(sec) - allowed
        if bad:
            raise ConfigError(
                f"config file {p}: unknown {section} key(s) {', '.join(sorted(map(str, bad)))}; "
                f"allowed: {', '.join(sorted(allowed))}"
            )
    return data


def load_config(
    flags: Mapping[str, Any] | None = None,
    env: Mapping[str, str] | None = None,
    config_path: str | os.PathLike | None = None,
) -> Config:
    """Merge flags > env > file > defaults and validate.

    `flags` uses the CLI names: llm, model, base_url, api_key, variant, dry_run, scene, seed, db, max_attempts,
    timeout, gguf_path, evaluator_policy, second_run; a value of None means "not given".
    """
    flags = {k: v for k, v in (flags or {}).items() if v is not None}
    env = os.environ if env is None else env
    data = read_config_file(config_path, required=config_path is not None)
    file_llm = dict(data.get("llm") or {})
    file_loop = dict(data.get("loop") or {})

    llm_vals: dict[str, Any] = dict(file_llm)
    for key, var in (("backend", "SKILLCOMPOSER_LLM"), ("model", "SKILLCOMPOSER_MODEL"),
                     ("base_url", "SKILLCOMPOSER_BASE_URL"), ("api_key", "SKILLCOMPOSER_API_KEY")):
        if env.get(var):
            llm_vals[key] = env[var]
    for key, flag in (("backend", "llm"), ("model", "model"), ("base_url", "base_url"),
                      ("api_key", "api_key"), ("timeout", "timeout"), ("gguf_path", "gguf_path"),
                      ("max_tokens", "max_tokens"), ("max_retries", "max_retries"), ("structured", "structured")):
        if flag in flags:
            llm_vals[key] = flags[flag]
    if "backend" not in llm_vals and llm_vals.get("base_url"):
        # A server address alone means "talk to it"; a bare OPENAI_API_KEY does not switch backends.
        llm_vals["backend"] = "openai"
    if llm_vals.get("backend") == "openai" and not llm_vals.get("api_key") and env.get("OPENAI_API_KEY"):
        llm_vals["api_key"] = env["OPENAI_API_KEY"]
    llm = _build(LLMSettings, llm_vals, "llm")

    loop = _build(LoopSettings, file_loop, "loop")
    variant = flags.get("variant", data.get("variant"))
    if variant is not None:
        loop = apply_variant(loop, str(variant))
    if "dry_run" in flags:
        loop = replace(loop, dry_run=bool(flags["dry_run"]))
    if flags.get("second_run"):
        loop = replace(loop, replay_dry_run=False)
    if "max_attempts" in flags:
        loop = replace(loop, max_attempts=flags["max_attempts"])
    if "evaluator_policy" in flags:
        loop = replace(loop, evaluator_policy=flags["evaluator_policy"])

    cfg = Config(
        llm=llm,
        loop=loop,
        scene=str(flags.get("scene", data.get("scene", "objects"))),
        seed=flags.get("seed", data.get("seed", 0)),
        db_path=flags.get("db", data.get("db")),
    )
    validate_config(cfg)
    return cfg


def validate_config(cfg: Config) -> None:
    llm, loop = cfg.llm, cfg.loop
    if llm.backend not in BACKENDS:
        raise ConfigError(f"unknown LLM backend {llm.backend!r}: use one of {', '.join(BACKENDS)}")
    if llm.backend == "openai":
        if not llm.base_url and not llm.api_key:
            raise ConfigError(
                "no LLM configured: set SKILLCOMPOSER_BASE_URL (e.g. http://127.0.0.1:8080/v1 for a local server) "
                "or SKILLCOMPOSER_API_KEY / OPENAI_API_KEY, or use --llm offline"
            )
        if llm.base_url and not llm.base_url.startswith(("http://", "https://")):
            raise ConfigError(f"base URL {llm.base_url!r} must start with http:// or https://")
        if not llm.model and not llm.base_url:
            raise ConfigError("no model given for the OpenAI API: pass --model (e.g. gpt-4o-mini) or set "
                              "SKILLCOMPOSER_MODEL")
    if llm.backend == "local" and llm.gguf_path and not Path(llm.gguf_path).expanduser().is_file():
        raise ConfigError(f"GGUF file {llm.gguf_path} not found: fix gguf_path or leave it empty for SmolLM2-135M")
    if llm.structured not in ("auto", "tools", "json_schema", "text"):
        raise ConfigError(f"llm.structured {llm.structured!r}: use auto, tools, json_schema or text")
    _check_number(llm.timeout, "llm.timeout", lo=0.1)
    _check_int(llm.max_retries, "llm.max_retries", lo=0)
    _check_number(llm.temperature, "llm.temperature", lo=0.0, hi=2.0)
    _check_int(llm.seed, "llm.seed", lo=0)
    _check_int(llm.max_tokens, "llm.max_tokens", lo=16)
    _check_int(llm.n_ctx, "llm.n_ctx", lo=512)
    _check_int(loop.max_attempts, "max_attempts", lo=1, hi=20)
    for name in ("evaluator", "learning", "dry_run", "replay_dry_run"):
        if not isinstance(getattr(loop, name), bool):
            raise ConfigError(f"loop.{name} must be true or false, got {getattr(loop, name)!r}")
    if loop.evaluator_policy not in EVALUATOR_POLICIES:
        raise ConfigError(f"--evaluator {loop.evaluator_policy!r}: use one of {', '.join(EVALUATOR_POLICIES)}")
    if loop.learn_mode not in LEARN_MODES:
        raise ConfigError(f"loop.learn_mode {loop.learn_mode!r}: use one of {', '.join(LEARN_MODES)}")
    check_scene(cfg.scene)
    _check_int(cfg.seed, "seed", lo=0)
    _check_db(cfg.db_path)


def is_scene_file(scene: Any) -> bool:
    return isinstance(scene, str) and scene.lower().endswith(SCENE_FILE_SUFFIXES)


def check_scene(scene: Any) -> None:
    """A built-in scene's name, or a scene file that exists (its contents are checked when it is built)."""
    if scene in SCENES:
        return
    if is_scene_file(scene):
        if not Path(scene).expanduser().is_file():
            raise ConfigError(f"scene file {scene} does not exist")
        return
    raise ConfigError(f"unknown scene {scene!r}: use one of {', '.join(SCENES)}, or a scene file FILE.yaml "
                      "(the format of src/skillcomposer/sim/scenes/objects.yaml)")


def scene_arg(value: str) -> str:
    """argparse type for --scene: a built-in name or a FILE.yaml (whose existence config checks)."""
    if value in SCENES or is_scene_file(value):
        return value
    raise argparse.ArgumentTypeError(f"invalid choice: {value!r} (choose from {', '.join(map(repr, SCENES))}, "
                                     "or a scene file FILE.yaml)")


def _check_db(db_path: Any) -> None:
    """The library file must be a file in a folder that exists (SQLite only says "unable to open database file",
    and only once the world is built)."""
    if db_path is None:
        return
    if not isinstance(db_path, str | os.PathLike) or not str(db_path):
        raise ConfigError(f"db must be a file path, got {db_path!r}")
    problem = file_path_problem(db_path, "--db", "skills.db")
    if problem is not None:
        raise ConfigError(problem)


def file_path_problem(path: str | os.PathLike, flag: str, example: str) -> str | None:
    """Why `path`, given with `flag`, cannot be a file to write: a folder, or in a folder that does not exist."""
    p = Path(path).expanduser()
    if p.is_dir():
        return f"{flag} {path} is a folder: give a file, e.g. {p / example}"
    if not p.parent.is_dir():
        return f"{flag} {path}: the folder {p.parent} does not exist; create it or choose another file"
    return None


def _build(cls, values: dict[str, Any], section: str):
    kinds = {f.name: f.type for f in fields(cls)}
    out = {}
    for k, v in values.items():
        if k not in kinds:
            raise ConfigError(f"unknown {section} setting {k!r}")
        out[k] = _coerce(v, str(kinds[k]), f"{section}.{k}")
    return cls(**out)


def _coerce(v: Any, kind: str, where: str) -> Any:
    # Env vars and YAML give strings for numbers sometimes; accept those, refuse anything else with a message.
    if v is None:
        return None
    try:
        if kind.startswith("bool"):
            if isinstance(v, bool):
                return v
            if str(v).lower() in ("1", "true", "yes", "on"):
                return True
            if str(v).lower() in ("0", "false", "no", "off"):
                return False
            raise ValueError
        if kind.startswith("int"):
            if isinstance(v, bool):
                raise ValueError
            f = float(v)
            if f != int(f):
                raise ValueError
            return int(f)
        if kind.startswith("float"):
            if isinstance(v, bool):
                raise ValueError
            return float(v)
    except (TypeError, ValueError):
        raise ConfigError(f"{where} must be a {kind.split()[0]}, got {v!r}") from None
    return str(v)


def _check_number(v: Any, name: str, lo: float | None = None, hi: float | None = None) -> None:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{name} must be a number, got {v!r}")
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise ConfigError(f"{name} = {v} is out of range [{lo}, {hi if hi is not None else '∞'}]")


def _check_int(v: Any, name: str, lo: int | None = None, hi: int | None = None) -> None:
    if isinstance(v, bool) or not isinstance(v, int):
        raise ConfigError(f"{name} must be a whole number, got {v!r}")
    _check_number(v, name, lo, hi)


def _first_line(e: Exception) -> str:
    return str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__


# ---- shared command-line flags (run, ui, bench use the same ones) -------------------------------------------

def add_llm_arguments(parser: argparse.ArgumentParser) -> None:
    """The LLM/loop flags every command shares. Defaults are None so that env and file can fill them."""
    g = parser.add_argument_group("LLM and loop")
    g.add_argument("--llm", choices=BACKENDS, default=None, help="LLM backend (default: offline planner)")
    g.add_argument("--model", default=None, help="model name for the openai backend")
    g.add_argument("--base-url", dest="base_url", default=None, help="OpenAI-compatible endpoint, e.g. "
                   "http://127.0.0.1:8080/v1")
    g.add_argument("--gguf", dest="gguf_path", default=None, help="GGUF file for --llm local")
    g.add_argument("--timeout", type=float, default=None, help="seconds per LLM request")
    g.add_argument("--max-tokens", dest="max_tokens", type=int, default=None, help="completion token cap")
    g.add_argument("--structured", choices=("auto", "json_schema", "tools", "text"), default=None,
                   help="how answers are constrained: auto (default: a JSON schema where the server takes one, "
                        "else plain text), json_schema, tools, or text")
    g.add_argument("--max-attempts", dest="max_attempts", type=int, default=None,
                   help="tries of the generate-test loop (default 5)")
    g.add_argument("--config", dest="config_path", default=None, help="YAML config file "
                   "(default ~/.config/skillcomposer/config.yaml)")
    g.add_argument("--evaluator", dest="evaluator_policy", choices=EVALUATOR_POLICIES, default=None,
                   help="what an evaluator objection does: lenient (default: objections the checks disprove are "
                        "dismissed, others send a program back once, a repeated program stops the loop) or strict "
                        "(the paper: every objection blocks; the benchmark's default)")
    g.add_argument("--no-dry-run", dest="dry_run", action="store_const", const=False, default=None,
                   help="skip the dry run in a copy of the world")
    g.add_argument("--second-run", dest="second_run", action="store_const", const=True, default=None,
                   help="run an accepted program again in the real world instead of adopting its dry run (the "
                        "same end state, twice the physics)")


def config_from_args(args: argparse.Namespace, env: Mapping[str, str] | None = None) -> Config:
    flags = {k: getattr(args, k, None) for k in (
        "llm", "model", "base_url", "gguf_path", "timeout", "max_tokens", "max_attempts", "dry_run",
        "variant", "scene", "seed", "db", "evaluator_policy", "structured", "second_run")}
    return load_config(flags, env=env, config_path=getattr(args, "config_path", None))
