"""Reading corpora to learn from: JSON lines `{"prompt", "program": [calls]}` and the seed's released run CSVs.

The seed's `code` cells hold one JSON call per line, but a few are empty, prose, a JSON list, or JSON spread over
several lines; they go through the same forgiving reader as model output (`program.parse`), and rows it cannot
read are reported, not guessed at.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

from ..program.model import Call
from ..program.parse import parse_program


@dataclass(frozen=True)
class Entry:
    prompt: str
    program: list[Call]
    source: str  # "file:line" or "file:row"


@dataclass
class Corpus:
    entries: list[Entry]
    problems: list[str]  # one line per unreadable record, with where it was

    @property
    def programs(self) -> list[list[Call]]:
        return [e.program for e in self.entries]


def read_corpus(path: str | Path) -> Corpus:
    """A `.csv` file is read as a seed run; anything else as JSON lines."""
    p = Path(path)
    try:
        return read_seed_csv(p) if p.suffix.lower() == ".csv" else read_jsonl(p)
    except UnicodeDecodeError as exc:
        why = f"{path}: not UTF-8 text (byte {exc.start}): a corpus is JSON lines or a seed run's .csv"
        return Corpus([], [why])


def read_jsonl(path: str | Path) -> Corpus:
    entries: list[Entry] = []
    problems: list[str] = []
    with open(path, encoding="utf-8") as fh:
        for n, line in enumerate(fh, 1):
            if not line.strip():
                continue
            where = f"{path}:{n}"
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as exc:
                problems.append(f"{where}: not JSON ({exc.msg})")
                continue
            if not isinstance(obj, dict) or "program" not in obj:
                problems.append(f"{where}: expected an object with a 'program' list")
                continue
            prompt = obj.get("prompt", "")
            if not isinstance(prompt, str):
                problems.append(f"{where}: 'prompt' must be a string")
                continue
            result = parse_program(obj["program"])
            if not result.ok:
                problems.append(f"{where}: {result.error}")
                continue
            entries.append(Entry(prompt, list(result.program or []), where))
    return Corpus(entries, problems)


def read_seed_csv(path: str | Path) -> Corpus:
    entries: list[Entry] = []
    problems: list[str] = []
    with open(path, encoding="utf-8", newline="") as fh:
        reader = csv.DictReader(fh)
        if reader.fieldnames is None or "code" not in reader.fieldnames:
            return Corpus([], [f"{path}: no 'code' column"])
        for n, row in enumerate(reader, 2):
            where = f"{path}:row {n}"
            code = (row.get("code") or "").strip()
            if not code:
                problems.append(f"{where}: empty code cell")
                continue
            result = parse_program(code)
            if not result.ok:
                problems.append(f"{where}: {result.error}")
                continue
            entries.append(Entry(row.get("prompt") or "", list(result.program or []), where))
    return Corpus(entries, problems)


def read_many(paths: list[str | Path]) -> Corpus:
    entries: list[Entry] = []
    problems: list[str] = []
    for path in paths:
        c = read_corpus(path)
        entries.extend(c.entries)
        problems.extend(c.problems)
    return Corpus(entries, problems)
