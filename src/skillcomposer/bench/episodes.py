"""One benchmark episode (one prompt in one sequence) and the append-only episodes.jsonl that holds them.

Several worker processes append to the same file: each episode is one line written with a single `write()` on
an O_APPEND descriptor under an exclusive `flock`, then fsync'd, so a reader never sees half an episode and an
interrupted run loses at most the episode that was in flight.
"""

from __future__ import annotations

import fcntl
import json
import os
from dataclasses import MISSING, asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

Key = tuple[str, str, int, int]  # (variant, scene, run, prompt_id)


@dataclass
class Episode:
    variant: str
    scene: str
    run: int
    prompt_id: int
    prompt: str
    category: str
    success: bool
    reason: str  # the success check's explanation, one line
    accepted: bool  # the system accepted (and executed) a program
    attempts: int
    program_length: int  # calls in the final program, macros counted as one call
    macro_calls: int
    runtime_s: float  # time to the accepted program (or to giving up)
    llm_s: float  # of which waiting for the LLM
    prompt_tokens: int = 0
    completion_tokens: int = 0
    macros_available: int = 0  # learned macros in the library when the prompt was given
    macros_after: int = 0  # learned macros after the turn (after relearning)
    error: str | None = None
    llm: str = ""
    trace: str = ""  # path of the full trace, relative to the output directory
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def key(self) -> Key:
        return (self.variant, self.scene, self.run, self.prompt_id)

    @property
    def own_s(self) -> float:
        """Time spent in our own code (planning, validation, dry runs, physics, learning)."""
        return max(0.0, self.runtime_s - self.llm_s)

    @property
    def macro_usage_pct(self) -> float | None:
        """Share of the program's calls that are macros; undefined for an empty program (as in the seed's
        summaries, which average the percentage only over runs that produced calls)."""
        if self.program_length <= 0:
            return None
        return 100.0 * self.macro_calls / self.program_length

    def to_json(self) -> dict[str, Any]:
        out = asdict(self)
        out["own_s"] = round(self.own_s, 6)
        out["macro_usage_pct"] = self.macro_usage_pct
        return out

    @staticmethod
    def from_json(obj: dict[str, Any]) -> Episode:
        if not isinstance(obj, dict):
            raise ValueError("an episode must be a JSON object")
        known = {f.name: f for f in fields(Episode)}
        required = [n for n, f in known.items() if f.default is MISSING and f.default_factory is MISSING]
        missing = [n for n in required if n not in obj]
        if missing:
            raise ValueError(f"episode is missing fields: {', '.join(missing)}")
        return Episode(**{k: v for k, v in obj.items() if k in known})


class EpisodeLog:
    """episodes.jsonl: append one episode at a time; read back all complete ones."""

    def __init__(self, path: Path):
        self.path = Path(path)

    def append(self, episode: Episode) -> None:
        line = (json.dumps(episode.to_json(), ensure_ascii=False, sort_keys=True) + "\n").encode("utf-8")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
            view = memoryview(line)
            while view:  # a regular-file write is complete in practice; loop in case it is not
                n = os.write(fd, view)
                view = view[n:]
            os.fsync(fd)
        finally:
            os.close(fd)  # closing releases the lock

    def load(self) -> list[Episode]:
        """All complete episodes, in file order. A last line cut off by a crash is ignored (its episode reruns);
        any other unreadable line is an error naming the line, so a damaged file is never silently dropped."""
        if not self.path.exists():
            return []
        data = self.path.read_bytes()
        lines = data.split(b"\n")
        tail_cut = not data.endswith(b"\n") and data != b""
        out: list[Episode] = []
        for i, raw in enumerate(lines, start=1):
            if not raw.strip():
                continue
            if tail_cut and i == len(lines):
                break
            try:
                out.append(Episode.from_json(json.loads(raw)))
            except (ValueError, TypeError) as exc:
                raise ValueError(f"{self.path}:{i}: not an episode record ({exc})") from None
        return out

    def done(self) -> set[Key]:
        return {e.key for e in self.load()}
