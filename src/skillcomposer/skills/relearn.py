"""Relearning: macros learned again from the library's whole corpus and made its active set (pinned imports stay).

Three phases, and no lock is held across the slow ones: read a snapshot (corpus, macro rows, the last full run's
memo); learn (a replay of the memo's macros while the corpus has grown little, else a Stitch search, from the
memo's first macros while the corpus has not doubled since the last search from scratch), name the macros (the
documenter, only for bodies never seen before) and verify them by expansion; then commit in one
transaction, which first checks that what the result was built on still holds (the same deleted and pinned
bodies, the same last full run). If not, the result is dropped (`StaleRelearn`) and a caller in the foreground
starts again from the new state. So two relearns (a prompt's and a background one) never mix their macro sets, and
the documenter is never called while a lock is held.

`replay_any`: replay the memo however much the corpus has grown and say in the report that a full run is due
(`RelearnReport.due`), for the library to run it off the prompt's path (`SkillLibrary(background=True)`).
"""

from __future__ import annotations

import ctypes
import json
import sqlite3
import time
from dataclasses import dataclass, field, replace
from typing import Any

from ..core.errors import SkillComposerError
from ..core.roles import Documenter
from ..program.expand import ExpansionError, expand
from ..program.schemas import FunctionSchema, MacroDef, SchemaStore
from . import incremental
from .exchange import schema_from_json, schema_to_json
from .learner import LearnError, LearnResult, Mode, learn_with_settings
from .macro_schema import Known, name_macros, rename_calls
from .stitch_backend import StitchError
from .store import CorpusEntry, LibraryStore, event

MEMO_KEY = "learn_memo"
RETRIES = 3


class StaleRelearn(SkillComposerError, RuntimeError):
    """What a relearn was built on changed before it could commit (another relearn, a deletion); nothing written."""


@dataclass
class RelearnReport:
    run_id: int
    result: LearnResult
    names: list[str]
    new: list[str] = field(default_factory=list)
    documented: int = 0  # documentation calls made
    retired: list[str] = field(default_factory=list)
    incremental: bool = False  # the last full run's macros replayed on the grown corpus (no search)
    due: bool = False  # a replay standing in for a full run that is due (run in the background)
    kept: int = 0  # the last run's first macros kept as they were, the rest searched (`incremental.warm_start`)
    cpu_s: float = 0.0  # CPU seconds of this thread for the whole relearn


@dataclass(frozen=True)
class Snapshot:
    entries: list[CorpusEntry]
    rows: list[tuple[str, str, str, str, int]]  # (key, name, schema JSON, status, pinned)
    memo_text: str | None

    @property
    def exclude(self) -> set[str]:
        """Bodies the learner must not return: deleted ones, and pinned imports (kept as they are)."""
        return {r[0] for r in self.rows if r[3] == "deleted" or (r[4] and r[3] == "active")}


def snapshot(store: LibraryStore) -> Snapshot:
    return Snapshot(store.corpus(), store.macro_rows(), store.meta(MEMO_KEY))


def relearn(store: LibraryStore, primitives: SchemaStore, documenter: Documenter | None, mode: Mode, *,
            max_macros: int = 10, on_step: Any = None, replay_any: bool = False, full: bool = False,
            retry: bool = True) -> RelearnReport:
    """Relearn from `store`'s corpus and commit; retried from a fresh snapshot when it went stale (if `retry`)."""
    prims = primitives.with_macros([])
    for attempt in range(RETRIES if retry else 1):
        started, cpu = time.perf_counter(), time.thread_time()
        snap = snapshot(store)
        try:
            learned = _learn(snap, prims, mode, max_macros, on_step, replay_any, full)
        except (LearnError, ValueError) as exc:
            store.record_failed_run(mode, len(snap.entries), str(exc), time.perf_counter() - started)
            raise
        schemas, documented = _name(store, snap, learned.result, prims, documenter, mode, started)
        try:
            report = _commit(store, snap, learned, schemas, mode, max_macros, started)
        except sqlite3.IntegrityError:  # a name another relearn gave meanwhile: rolled back, so stale
            if attempt + 1 >= (RETRIES if retry else 1):
                raise StaleRelearn("another relearn took a name meanwhile") from None
            continue
        except StaleRelearn:
            if attempt + 1 >= (RETRIES if retry else 1):
                raise
            continue
        report.documented, report.due, report.kept = documented, learned.due, learned.kept
        report.cpu_s = time.thread_time() - cpu
        return report
    raise AssertionError("unreachable")


@dataclass(frozen=True)
class _Learned:
    result: LearnResult
    searched_size: int | None  # the memo's last search from scratch after this run; None: replayed, memo kept
    due: bool = False  # a replay standing in for a full search that is due
    kept: int = 0  # the last run's first macros kept without searching (`incremental.warm_start`)


def _learn(snap: Snapshot, prims: SchemaStore, mode: Mode, max_macros: int, on_step: Any, replay_any: bool,
           full: bool) -> _Learned:
    """A replay of the memo while the corpus grew little, else a search (from the memo's first macros while
    `incremental.warm_start` allows it, else from scratch); `full`: from scratch whatever the memo."""
    programs = [e.program for e in snap.entries]
    memo = incremental.Memo.from_json(snap.memo_text)
    start: tuple[tuple[str, str, int], ...] = ()
    if not full:
        for any_growth in (False, True) if replay_any else (False,):
            if not incremental.reusable(memo, mode, len(programs), snap.exclude, max_macros, any_growth):
                continue
            try:
                return _Learned(incremental.replay(memo, programs, prims, snap.exclude), None, any_growth)
            except (LearnError, StitchError, ValueError):
                break  # the remembered macros do not fit any more: search from scratch
        start = incremental.warm_start(memo, mode, len(programs), snap.exclude, max_macros)
    sources = [e.prompt for e in snap.entries]
    result = None
    if start and memo is not None:
        try:
            result = learn_with_settings(programs, prims, mode, max_macros, exclude=snap.exclude, on_step=on_step,
                                         sources=sources, start=start)
        except (LearnError, StitchError, ValueError):
            start = ()  # a kept macro does not hold any more: search from scratch
    if result is None:
        result = learn_with_settings(programs, prims, mode, max_macros, exclude=snap.exclude, on_step=on_step,
                                     sources=sources)
    _return_freed_memory()
    searched = (memo.searched_size or memo.corpus_size) if start and memo is not None else len(programs)
    return _Learned(result, searched, False, len(start))


def _return_freed_memory() -> None:
    """A full search allocates and frees much (Stitch's candidates); glibc keeps the freed pages in the process
    unless asked to give them back, so a long-running UI's RSS grew with every search although nothing was live."""
    try:
        ctypes.CDLL(None).malloc_trim(0)
    except (OSError, AttributeError):  # not glibc (macOS, musl): nothing to ask
        pass


def _name(store: LibraryStore, snap: Snapshot, result: LearnResult, prims: SchemaStore,
          documenter: Documenter | None, mode: str, started: float) -> tuple[list[FunctionSchema], int]:
    """Schemas for the learned macros (known bodies keep their names and docs), verified by expansion."""
    keys = {m.key for m in result.macros}
    known, reserved, pinned = {}, set(), []
    for key, name, schema_text, status, pin in snap.rows:
        if status == "deleted":
            reserved.add(name)  # a new body under a deleted skill's name would look like the deletion undone
            continue
        s = schema_from_json(json.loads(schema_text))
        known[key] = Known(s.name, s.description, {p.name: p.description for p in s.params})
        if key not in keys:
            reserved.add(name)
        if pin and status == "active":
            pinned.append(s)
    prompts = [e.prompt for e in snap.entries]
    named = name_macros(result.macros, prims, documenter, known, reserved, prompts, result.originals)
    schemas = []
    for (schema, _origin), m in zip(named, result.macros):
        source = dict(schema.macro.source) if schema.macro else {}
        source["prompts"] = [prompts[i] for i in m.used_in[:5]]
        source["corpus_ids"] = [snap.entries[i].id for i in m.used_in[:50]]
        schemas.append(replace(schema, macro=MacroDef(schema.macro.body, source)))
    problems = verify_expansion(result, schemas, prims, pinned)
    if problems:
        msg = "learned macros do not expand back to the corpus: " + "; ".join(problems[:3])
        store.record_failed_run(mode, len(snap.entries), msg, time.perf_counter() - started)
        raise LearnError(msg)
    return schemas, sum(1 for _, origin in named if origin != "known")


def _commit(store: LibraryStore, snap: Snapshot, learned: _Learned, schemas: list[FunctionSchema], mode: str,
            max_macros: int, started: float) -> RelearnReport:
    now, result = time.time(), learned.result
    keys = {m.key for m in result.macros}
    with store.transaction() as db:
        rows = db.execute("SELECT key, name, schema, status, pinned FROM macros").fetchall()
        memo = db.execute("SELECT value FROM meta WHERE key = ?", (MEMO_KEY,)).fetchone()
        if Snapshot([], [tuple(r) for r in rows], None).exclude != snap.exclude or \
                (memo[0] if memo else None) != snap.memo_text:
            raise StaleRelearn("the library changed while learning")
        existing = {r[0]: r for r in rows}
        for ordinal, (schema, m) in enumerate(zip(schemas, result.macros)):
            text = json.dumps(schema_to_json(schema))
            if m.key in existing:
                db.execute("UPDATE macros SET name = ?, schema = ?, status = 'active', ordinal = ?, "
                           "updated = ? WHERE key = ?", (schema.name, text, ordinal, now, m.key))
                if existing[m.key][3] != "active":
                    event(db, m.key, "restored", {"name": schema.name})
            else:
                db.execute("INSERT INTO macros(key, name, schema, status, ordinal, created, updated) "
                           "VALUES (?, ?, ?, 'active', ?, ?, ?)", (m.key, schema.name, text, ordinal, now, now))
                event(db, m.key, "created", {"name": schema.name, "description": schema.description})
        retired = []
        for key, name, _schema, status, pin in existing.values():
            if status == "active" and not pin and key not in keys:
                db.execute("UPDATE macros SET status = 'retired', updated = ? WHERE key = ?", (now, key))
                event(db, key, "retired", {"name": name})
                retired.append(name)
        if learned.searched_size is not None:
            memo_text = incremental.memo_of(result, len(snap.entries), snap.exclude, max_macros,
                                            learned.searched_size).to_json()
            db.execute("INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)", (MEMO_KEY, memo_text))
        cur = db.execute("INSERT INTO runs(at, mode, corpus_size, ratio, call_ratio, macros, seconds, status) "
                         "VALUES (?, ?, ?, ?, ?, ?, ?, 'ok')",
                         (now, mode, len(snap.entries), result.ratio, result.call_ratio,
                          json.dumps([s.name for s in schemas]), time.perf_counter() - started))
    new = [s.name for s, m in zip(schemas, result.macros) if m.key not in existing]
    return RelearnReport(int(cur.lastrowid or 0), result, [s.name for s in schemas], new, 0, retired,
                         learned.searched_size is None)


def verify_expansion(result: LearnResult, schemas: list[FunctionSchema], prims: SchemaStore,
                     pinned: list[FunctionSchema]) -> list[str]:
    """Expand every rewritten program with the real expander and the final schemas; must give the original."""
    store = prims.with_macros(pinned + schemas)
    names = {m.stitch_name: s.name for m, s in zip(result.macros, schemas)}
    problems = []
    for i, (orig, prog) in enumerate(zip(result.originals, result.programs)):
        if orig is None:
            continue
        try:
            back = expand(rename_calls(prog or [], names), store)
        except ExpansionError as exc:
            problems.append(f"program {i}: {exc}")
            continue
        if back != orig:
            problems.append(f"program {i} expands differently")
    return problems


