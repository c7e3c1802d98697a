"""What the loop does with an evaluator's objection and with a coder that makes no progress (issue 16).

A small evaluator model can reject a right program for a reason that is plainly false ("there is no object
named Cube3" when Cube3 is in the scene), and a coder that trusts its program resubmits it until the tries run
out. The policy (data in objections.yaml, picked by `--evaluator strict|lenient`):

- strict, the paper's loop: an objection always sends the program back; every try is used.
- lenient: an objection whose premise the validator or the dry run has just disproved is dismissed; any other
  objection to a program that passed both sends it back at most `objection_rounds` times, then it runs and the
  reply shows the objection; a coder that writes a program it already wrote is stopped (or, when that program
  was only objected to, it runs), because the checks are deterministic and would say the same again.

Recognising a premise is a reading of the objection's words (patterns in the data file), and can miss; it only
ever lets through a program that the validator and the dry run have already accepted, and the objection is
always shown.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any

import yaml

from ..program.model import Call, program_to_json
from ..program.schemas import SchemaStore

POLICY_NAMES = ("strict", "lenient")
_SENTENCE = re.compile(r"(?<=[.;!?])\s+|\n+")


@dataclass(frozen=True)
class LoopPolicy:
    name: str
    dismiss_contradicted: bool  # drop objections whose premise the checks disproved
    objection_rounds: int | None  # times an objection to a checked program sends it back; None: always
    stop_on_repeat: bool  # stop when the coder writes a program it already wrote

    @property
    def strict(self) -> bool:
        return self.objection_rounds is None


@dataclass(frozen=True)
class Claim:
    kind: str
    settled_by: str  # validator | dry_run
    patterns: tuple[re.Pattern[str], ...]
    requires_call: str | None = None
    needs_mention: bool = False  # settled only when the sentence names something the scene or functions have


@dataclass(frozen=True)
class Contradiction:
    kind: str  # the claim kind, e.g. "names"
    why: str  # one line: what the checks established

    def __str__(self) -> str:
        return self.why


@lru_cache(maxsize=1)
def _data() -> dict[str, Any]:
    text = resources.files(__package__).joinpath("objections.yaml").read_text(encoding="utf-8")
    return yaml.safe_load(text)


def load_policy(name: str) -> LoopPolicy:
    policies = _data()["policies"]
    if name not in policies:
        raise ValueError(f"unknown evaluator policy {name!r}: use one of {', '.join(policies)}")
    p = policies[name]
    rounds = p["objection_rounds"]
    return LoopPolicy(name, bool(p["dismiss_contradicted"]), None if rounds is None else int(rounds),
                      bool(p["stop_on_repeat"]))


@lru_cache(maxsize=1)
def claims() -> tuple[Claim, ...]:
    return tuple(Claim(kind, c["settled_by"], tuple(re.compile(x, re.IGNORECASE) for x in c["patterns"]),
                       c.get("requires_call"), bool(c.get("needs_mention", False)))
                 for kind, c in _data()["claims"].items())


def contradiction(objection: str, program: list[Call], info: dict[str, Any], store: SchemaStore,
                  dry_run_ok: bool | None) -> Contradiction | None:
    """The first premise of `objection` that the checks disproved, for a program that passed the validator
    (and the dry run, when `dry_run_ok` is True); None when none is recognised."""
    called = {c.function for c in program}
    known = _known_names(info, store)
    for sentence in (s for s in _SENTENCE.split(objection) if s.strip()):
        for claim in claims():
            if claim.settled_by == "dry_run" and dry_run_ok is not True:
                continue
            if claim.requires_call and claim.requires_call not in called:
                continue
            if not any(p.search(sentence) for p in claim.patterns):
                continue
            if claim.needs_mention:
                named = _mentioned(sentence, known)
                if named:
                    return Contradiction(claim.kind, f"it says {', '.join(named)} does not exist, but the scene "
                                                     "and the function list have it (the validator checked)")
                continue
            if claim.settled_by == "dry_run":
                return Contradiction(claim.kind, "it expects the program to fail, but the dry run in a copy of "
                                                 "the world completed every step")
            return Contradiction(claim.kind, "every name the program uses is in the scene or the function list "
                                             "(the validator checked)")
    return None


def _known_names(info: dict[str, Any], store: SchemaStore) -> list[tuple[str, re.Pattern[str]]]:
    """(shown name, pattern) for every object, extra target, "colour shape" description and function."""
    out: list[tuple[str, re.Pattern[str]]] = []
    for o in info.get("objects", []):
        name = o.get("name") if isinstance(o, dict) else None
        if not isinstance(name, str) or not name:
            continue
        # A digit-free name is often a word too ("Can", "Orange"): only its written capitalisation counts.
        flags = re.IGNORECASE if re.search(r"[\d_]", name) else 0
        out.append((name, re.compile(rf"(?<![\w]){re.escape(name)}(?![\w])", flags)))
        desc = " ".join(str(o[k]) for k in ("color", "shape") if o.get(k))
        if " " in desc:
            out.append((f"the {desc} ({name})", re.compile(rf"\b{re.escape(desc)}\b", re.IGNORECASE)))
    if (info.get("person") or {}).get("mouth") is not None:
        out.append(("mouth", re.compile(r"\bmouth\b", re.IGNORECASE)))
    for s in store:
        out.append((s.name, re.compile(rf"\b{re.escape(s.name)}\b", re.IGNORECASE)))
    return out


def _mentioned(sentence: str, known: list[tuple[str, re.Pattern[str]]]) -> list[str]:
    return [shown for shown, pat in known if pat.search(sentence)]


def program_key(program: list[Call] | None, raw_text: str) -> str:
    """The same program written twice has the same key (argument order and spacing aside)."""
    if program is not None:
        return json.dumps(program_to_json(program), sort_keys=True)
    return "text:" + " ".join(raw_text.split())


@dataclass
class Seen:
    attempt: int
    feedback: str | None  # why it was not accepted
    checked: tuple[list[Call], list[Call]] | None = None  # (program, expanded): passed the validator and dry run
    objection: str | None = None


class Progress:
    """One prompt's tries under a policy: the programs already written, and the objection rounds used."""

    def __init__(self, policy: LoopPolicy):
        self.policy = policy
        self.seen: dict[str, Seen] = {}
        self.rounds = 0

    def repeat(self, key: str) -> Seen | None:
        """The earlier try that wrote this program, when the policy stops on repeats."""
        return self.seen.get(key) if self.policy.stop_on_repeat else None

    def record(self, key: str, seen: Seen) -> None:
        self.seen.setdefault(key, seen)

    def judge(self, objection: str, program: list[Call], info: dict[str, Any], store: SchemaStore,
              dry_run_ok: bool | None) -> tuple[str, str]:
        """(decision, why) for an objection to a program that passed the validator and the dry run (if on):
        "dismissed" (its premise is false), "sent_back" (one more round for the coder) or "overruled" (the
        rounds are used up: it runs, and the reply shows the objection)."""
        if self.policy.dismiss_contradicted:
            c = contradiction(objection, program, info, store, dry_run_ok)
            if c is not None:
                return "dismissed", c.why
        if self.policy.objection_rounds is None or self.rounds < self.policy.objection_rounds:
            self.rounds += 1
            return "sent_back", ""
        return "overruled", (f"the program passed the validator{' and the dry run' if dry_run_ok else ''}, "
                             f"and the evaluator had objected {self.rounds} time(s) already")


def repeat_error(attempt: int, earlier: Seen) -> str:
    why = f": {earlier.feedback}" if earlier.feedback else ""
    return (f"no progress: try {attempt} wrote the same program as try {earlier.attempt}, which was not "
            f"accepted{why}; stopped early instead of repeating it (rephrase the request, or use a stronger "
            "model)")


def objection_note(objection: str, decision: str, why: str) -> str:
    if decision == "dismissed":
        return f"The evaluator objected: {objection} — dismissed: {why}."
    return f"The evaluator still objects: {objection} (it ran because {why})."
