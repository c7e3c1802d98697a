"""The skill library's storage: the corpus of accepted programs, the macros with their history, and run records.

SQLite in WAL mode. Every write is one transaction: `add_accepted` commits the program before any learning
starts, and a relearn writes its macros and its run record in one transaction after all the slow work
(Stitch, documentation calls, verification) is done (`skills/relearn.py`), so a crash at any point loses no
accepted program and leaves either the old or the new macro set, never a mix.

Macro identity is the canonical body (`learner.body_key`). States:
  - active: in the current set, offered to the coder;
  - retired: learned before but not by the latest relearn; kept so that when the same body is learned again it
    comes back with the same name and docs, without a documentation call;
  - deleted: a tombstone. Relearning does not resurrect a deleted body silently: the learner excludes it and
    takes the next valid candidate. Importing a file that holds the body explicitly restores it.
Imported macros are pinned: they stay active across relearns until deleted.
"""

from __future__ import annotations

import json
import sqlite3
import threading
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Self

from ..program.model import Call, program_from_json, program_to_json
from ..program.naming import name_problem
from ..program.schemas import FunctionSchema, SchemaStore
from ..program.sexpr import SexprError, program_to_sexpr
from .exchange import (
    EXPORT_FORMAT,
    SCHEMA_VERSION,
    LibraryError,
    key_of,
    read_export,
    schema_from_json,
    schema_to_json,
)
from .macro_schema import clean_text

_DDL = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS corpus (
    id INTEGER PRIMARY KEY,
    prompt TEXT NOT NULL,
    program TEXT NOT NULL,
    sexpr TEXT,
    scene TEXT,
    created REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS macros (
    key TEXT PRIMARY KEY,
    name TEXT NOT NULL,
    schema TEXT NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('active', 'retired', 'deleted')),
    pinned INTEGER NOT NULL DEFAULT 0,
    ordinal INTEGER NOT NULL DEFAULT 0,
    uses INTEGER NOT NULL DEFAULT 0,
    created REAL NOT NULL,
    updated REAL NOT NULL
);
CREATE UNIQUE INDEX IF NOT EXISTS macros_live_name ON macros(name) WHERE status != 'deleted';
CREATE TABLE IF NOT EXISTS macro_history (
    id INTEGER PRIMARY KEY,
    key TEXT NOT NULL,
    event TEXT NOT NULL,
    detail TEXT NOT NULL,
    at REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS runs (
    id INTEGER PRIMARY KEY,
    at REAL NOT NULL,
    mode TEXT NOT NULL,
    corpus_size INTEGER NOT NULL,
    ratio REAL NOT NULL,
    call_ratio REAL NOT NULL,
    macros TEXT NOT NULL,
    seconds REAL NOT NULL,
    status TEXT NOT NULL,
    error TEXT
);
"""


@dataclass(frozen=True)
class CorpusEntry:
    id: int
    prompt: str
    program: list[Call]
    sexpr: str | None
    scene: str | None
    created: float


@dataclass(frozen=True)
class RunRecord:
    id: int
    at: float
    mode: str
    corpus_size: int
    ratio: float
    call_ratio: float
    macros: list[str]
    seconds: float
    status: str
    error: str | None


class LibraryStore:
    """The library's SQLite file: corpus, macros and runs; reads and edits, each write one transaction."""

    def __init__(self, db_path: str | Path | None = None, primitives: SchemaStore | None = None):
        self.path = str(db_path) if db_path is not None else ":memory:"
        self.primitives = primitives if primitives is not None else SchemaStore()
        self._lock = threading.RLock()  # one connection shared by the UI's threads
        self._db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None, timeout=30.0)
        try:
            self._db.execute("PRAGMA busy_timeout = 30000")
            _check_file(self._db, self.path)  # before anything writes: a foreign file must stay as it was
            if self.path != ":memory:":
                self._db.execute("PRAGMA journal_mode = WAL")
                self._db.execute("PRAGMA synchronous = NORMAL")
            with self._lock:
                self._db.executescript(_DDL)
            with self._write() as db:
                db.execute("INSERT OR IGNORE INTO meta(key, value) VALUES ('schema_version', ?)",
                           (str(SCHEMA_VERSION),))
        except sqlite3.DatabaseError as exc:  # not SQLite at all, or a damaged file
            self._db.close()
            raise LibraryError(f"{self.path} is not a usable skill library ({exc}): pass another --db file, or "
                               "move this one away to start an empty library") from None
        except LibraryError:
            self._db.close()
            raise

    # ---- plumbing

    def close(self) -> None:
        with self._lock:
            self._db.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _write(self) -> _Tx:
        return _Tx(self._db, self._lock)

    def _query(self, sql: str, params: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
        with self._lock:
            return self._db.execute(sql, params).fetchall()

    # ---- corpus

    def add_accepted(self, prompt: str, expanded_program: list[Call], scene: str | None = None) -> int:
        """Append an accepted program (macros expanded) to the corpus and commit it; returns its id."""
        if not isinstance(prompt, str):
            raise LibraryError("the prompt must be a string")
        if not isinstance(expanded_program, (list, tuple)) or not all(isinstance(c, Call) for c in expanded_program):
            raise LibraryError("the program must be a list of calls")
        program_json = json.dumps(program_to_json(list(expanded_program)))
        try:
            sexpr: str | None = program_to_sexpr(list(expanded_program), self.primitives)
        except SexprError:
            sexpr = None  # kept anyway (nothing accepted is lost); the learner reports why it skips it
        with self._write() as db:
            cur = db.execute("INSERT INTO corpus(prompt, program, sexpr, scene, created) VALUES (?, ?, ?, ?, ?)",
                             (prompt, program_json, sexpr, scene, time.time()))
            return int(cur.lastrowid or 0)

    def corpus(self) -> list[CorpusEntry]:
        rows = self._query("SELECT id, prompt, program, sexpr, scene, created FROM corpus ORDER BY id")
        return [CorpusEntry(r[0], r[1], program_from_json(json.loads(r[2])), r[3], r[4], r[5]) for r in rows]

    def corpus_size(self) -> int:
        return int(self._query("SELECT COUNT(*) FROM corpus")[0][0])

    # ---- macros

    def macros(self) -> list[FunctionSchema]:
        rows = self._query("SELECT schema FROM macros WHERE status = 'active' ORDER BY ordinal, created, key")
        return [schema_from_json(json.loads(r[0])) for r in rows]

    def macro(self, name: str) -> FunctionSchema | None:
        rows = self._query("SELECT schema FROM macros WHERE status = 'active' AND name = ?", (name,))
        return schema_from_json(json.loads(rows[0][0])) if rows else None

    def store(self) -> SchemaStore:
        return self.primitives.with_macros(self.macros())

    def history(self, name: str | None = None) -> list[dict[str, Any]]:
        if name is None:
            rows = self._query("SELECT key, event, detail, at FROM macro_history ORDER BY id")
        else:
            keys = [r[0] for r in self._query("SELECT key FROM macros WHERE name = ?", (name,))]
            rows = [r for k in keys for r in self._query(
                "SELECT key, event, detail, at FROM macro_history WHERE key = ? ORDER BY id", (k,))]
        return [{"key": r[0], "event": r[1], "detail": json.loads(r[2]), "at": r[3]} for r in rows]

    def runs(self) -> list[RunRecord]:
        rows = self._query("SELECT id, at, mode, corpus_size, ratio, call_ratio, macros, seconds, status, error "
                           "FROM runs ORDER BY id")
        return [RunRecord(r[0], r[1], r[2], r[3], r[4], r[5], json.loads(r[6]), r[7], r[8], r[9]) for r in rows]

    def rename(self, old: str, new: str) -> None:
        new = (new or "").strip()
        if (why := name_problem(new)) is not None:
            raise LibraryError(f"{clean_text(repr(new), 80)} is not a usable name: {why}")
        if new in self.primitives:
            raise LibraryError(f"{new!r} is a primitive's name")
        with self._write() as db:
            key, schema = self._active(db, old)
            if db.execute("SELECT 1 FROM macros WHERE name = ? AND status != 'deleted' AND key != ?",
                          (new, key)).fetchone():
                raise LibraryError(f"the name {new!r} is taken by another skill "
                                   "(perhaps one not learned at the moment)")
            updated = replace(schema, name=new)
            db.execute("UPDATE macros SET name = ?, schema = ?, updated = ? WHERE key = ?",
                       (new, json.dumps(schema_to_json(updated)), time.time(), key))
            event(db, key, "renamed", {"from": old, "to": new})

    def set_description(self, name: str, text: str) -> None:
        text = clean_text(text if isinstance(text, str) else "")
        if not text:
            raise LibraryError("the description is empty: say what the skill does")
        with self._write() as db:
            key, schema = self._active(db, name)
            updated = replace(schema, description=text)
            db.execute("UPDATE macros SET schema = ?, updated = ? WHERE key = ?",
                       (json.dumps(schema_to_json(updated)), time.time(), key))
            event(db, key, "described", {"description": text})

    def delete(self, name: str) -> None:
        with self._write() as db:
            key, _ = self._active(db, name)
            db.execute("UPDATE macros SET status = 'deleted', pinned = 0, updated = ? WHERE key = ?",
                       (time.time(), key))
            event(db, key, "deleted", {"name": name})

    def record_use(self, names: list[str] | set[str] | tuple[str, ...]) -> None:
        """Count calls of macros in an accepted program (names that are not active macros are ignored)."""
        with self._write() as db:
            for n in names:
                db.execute("UPDATE macros SET uses = uses + 1 WHERE name = ? AND status = 'active'", (n,))

    def usage_counts(self) -> dict[str, int]:
        return {r[0]: int(r[1]) for r in self._query("SELECT name, uses FROM macros WHERE status = 'active'")}

    def _active(self, db: sqlite3.Connection, name: str) -> tuple[str, FunctionSchema]:
        row = db.execute("SELECT key, schema FROM macros WHERE name = ? AND status = 'active'", (name,)).fetchone()
        if row is None:
            raise LibraryError(f"no skill called {name!r}")
        return row[0], schema_from_json(json.loads(row[1]))

    # ---- export / import

    def export(self, path: str | Path) -> int:
        """Write the active macros to a JSON file; returns how many."""
        macros = self.macros()
        data = {"format": EXPORT_FORMAT, "version": SCHEMA_VERSION,
                "macros": [schema_to_json(m) for m in macros]}
        tmp = Path(str(path) + ".tmp")
        tmp.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        tmp.replace(path)
        return len(macros)

    def import_(self, path: str | Path) -> list[str]:
        """Add the macros of an exported file (pinned). The whole file is checked first: on any problem nothing
        changes and LibraryError says what and where."""
        schemas = read_export(path, self.primitives)
        now = time.time()
        with self._write() as db:
            for s in schemas:
                key = key_of(s)
                row = db.execute("SELECT key FROM macros WHERE name = ? AND status != 'deleted' AND key != ?",
                                 (s.name, key)).fetchone()
                if row is not None:
                    raise LibraryError(f"{path}: the name {s.name!r} is taken by a different skill in this library")
            for ordinal, s in enumerate(schemas, 1000):
                key = key_of(s)
                text = json.dumps(schema_to_json(s))
                if db.execute("SELECT 1 FROM macros WHERE key = ?", (key,)).fetchone():
                    db.execute("UPDATE macros SET name = ?, schema = ?, status = 'active', pinned = 1, updated = ? "
                               "WHERE key = ?", (s.name, text, now, key))
                else:
                    db.execute("INSERT INTO macros(key, name, schema, status, pinned, ordinal, created, updated) "
                               "VALUES (?, ?, ?, 'active', 1, ?, ?, ?)", (key, s.name, text, ordinal, now, now))
                event(db, key, "imported", {"name": s.name, "file": str(path)})
        return [s.name for s in schemas]

    # ---- what a relearn reads and writes (skills/relearn.py)

    def macro_rows(self) -> list[tuple[str, str, str, str, int]]:
        """(key, name, schema JSON, status, pinned) of every macro ever stored."""
        return [tuple(r) for r in self._query("SELECT key, name, schema, status, pinned FROM macros")]

    def meta(self, key: str) -> str | None:
        rows = self._query("SELECT value FROM meta WHERE key = ?", (key,))
        return rows[0][0] if rows else None

    def record_failed_run(self, mode: str, size: int, error: str, seconds: float) -> None:
        with self._write() as db:
            db.execute("INSERT INTO runs(at, mode, corpus_size, ratio, call_ratio, macros, seconds, status, error) "
                       "VALUES (?, ?, ?, 1.0, 1.0, '[]', ?, 'failed', ?)", (time.time(), mode, size, seconds, error))

    def transaction(self) -> _Tx:
        """BEGIN IMMEDIATE ... COMMIT under the connection lock (ROLLBACK on any exception)."""
        return self._write()


def _check_file(db: sqlite3.Connection, path: str) -> None:
    """Refuse an SQLite file that some other program made, or a newer SkillComposer (nothing is written)."""
    tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    if not tables:
        return  # new or empty: ours to set up
    if "meta" not in tables or "corpus" not in tables:
        shown = ", ".join(sorted(tables)[:5])
        raise LibraryError(f"{path} is an SQLite file of another program (tables: {shown}), not a skill library: "
                           "pass another --db file")
    row = db.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
    # No row: killed between creating the tables and writing the version (both ours); the setup completes it.
    if row is not None and str(row[0]) != str(SCHEMA_VERSION):
        raise LibraryError(f"{path} is a skill library of schema version {row[0]}; this build "
                           f"reads version {SCHEMA_VERSION}: use the SkillComposer that wrote it, or another --db")


class _Tx:
    """BEGIN IMMEDIATE ... COMMIT under the connection lock; ROLLBACK on any exception."""

    def __init__(self, db: sqlite3.Connection, lock: threading.RLock):
        self.db, self.lock = db, lock

    def __enter__(self) -> sqlite3.Connection:
        self.lock.acquire()
        try:
            self.db.execute("BEGIN IMMEDIATE")
        except BaseException:
            self.lock.release()
            raise
        return self.db

    def __exit__(self, exc_type: type[BaseException] | None, *_: object) -> None:
        try:
            self.db.execute("ROLLBACK" if exc_type is not None else "COMMIT")
        finally:
            self.lock.release()


def event(db: sqlite3.Connection, key: str, what: str, detail: dict[str, Any]) -> None:
    db.execute("INSERT INTO macro_history(key, event, detail, at) VALUES (?, ?, ?, ?)",
               (key, what, json.dumps(detail), time.time()))

