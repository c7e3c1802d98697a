"""The seed's released runs (`../shared/reference/runs/<system>_<env>/eval_*.csv`) as observations.

Their success was scored by hand and is not in the files, so only program length, macro usage and runtime are
read. The columns the seed wrote are used as they are (that is what its Table 1 reports); each `code` cell is
also parsed with our program parser to count its calls, and rows where that count differs from the column are
reported, so a reader can see how far the seed's own bookkeeping can be trusted.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

from ..program.parse import parse_program
from .metrics import Obs
from .suite import Suite

SYSTEMS = {"none": "coder", "eval": "coder+eval", "stitch": "coder+stitch", "all": "full"}
PAPER_RUNS = 5  # the paper averages five runs: the newest five files of each folder (checked against Table 1)


def default_reference_dir() -> Path:
    """../shared/reference next to the repository (the repo root's parent is the workspace)."""
    return Path(__file__).resolve().parents[3].parent / "shared" / "reference"


@dataclass(frozen=True)
class RefRow:
    system: str  # our variant name
    env: str
    file: str
    prompt_id: int
    category: str
    program_length: int
    macro_calls: int
    seconds: float | None
    parsed_length: int | None  # calls our parser finds in `code`; None if it found no program

    @property
    def macro_usage_pct(self) -> float | None:
        return 100.0 * self.macro_calls / self.program_length if self.program_length > 0 else None


@dataclass
class Reference:
    rows: list[RefRow]
    files: dict[str, list[str]]  # folder -> files used
    unmatched_prompts: list[str]

    def obs(self, metric: str) -> list[Obs]:
        get = {
            "program_length": lambda r: float(r.program_length),
            "macro_usage": lambda r: r.macro_usage_pct,
            "runtime": lambda r: r.seconds,
        }[metric]
        return [Obs(r.system, r.category, r.prompt_id, get(r)) for r in self.rows]

    def length_mismatches(self) -> list[RefRow]:
        return [r for r in self.rows if r.parsed_length is not None and r.parsed_length != r.program_length]


def load_reference(root: Path, suite: Suite, batch: str = "paper") -> Reference:
    """Read every `<system>_<env>` folder. batch "paper": the newest PAPER_RUNS files per folder (the runs
    behind the paper's Table 1); "all": every run file."""
    runs = Path(root) / "runs"
    if not runs.is_dir():
        raise FileNotFoundError(f"no seed runs at {runs}")
    rows: list[RefRow] = []
    used: dict[str, list[str]] = {}
    unmatched: set[str] = set()
    for prefix, system in SYSTEMS.items():
        for env in ("objects", "feeding"):
            folder = runs / f"{prefix}_{env}"
            files = sorted(folder.glob("eval_*.csv"))  # names carry the timestamp, so sorted is oldest first
            if batch == "paper":
                files = files[-PAPER_RUNS:]
            used[folder.name] = [f.name for f in files]
            for f in files:
                rows.extend(_read_file(f, system, env, suite, unmatched))
    return Reference(rows, used, sorted(unmatched))


def _read_file(path: Path, system: str, env: str, suite: Suite, unmatched: set[str]) -> list[RefRow]:
    out = []
    with path.open(encoding="utf-8", newline="") as fh:
        for rec in csv.DictReader(fh):
            prompt = suite.match_text(rec.get("prompt") or "")
            if prompt is None or prompt.env != env:
                unmatched.add(rec.get("prompt") or "")
                continue
            code = rec.get("code") or ""
            parsed = _count_calls(code) if code.strip() else None
            out.append(RefRow(
                system=system, env=env, file=path.name, prompt_id=prompt.id, category=prompt.category,
                program_length=_int(rec.get("program_length")), macro_calls=_int(rec.get("macro_usage")),
                seconds=_float(rec.get("duration_seconds")), parsed_length=parsed,
            ))
    return out


def _count_calls(code: str) -> int | None:
    """The calls our model-output parser reads in a `code` cell (None: it reads no program there)."""
    result = parse_program(code)
    return len(result.program) if result.program is not None else None


def _int(text: str | None) -> int:
    try:
        return int(float(text)) if text not in (None, "") else 0
    except ValueError:
        return 0


def _float(text: str | None) -> float | None:
    try:
        return float(text) if text not in (None, "") else None
    except ValueError:
        return None
