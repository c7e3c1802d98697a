"""The skill library: the corpus of accepted programs, the learned macros with their history, and learning runs.

SQLite in WAL mode. Every write is one transaction: `add_accepted` commits the program before any learning
starts, and a relearn writes its macros and its run record in one transaction after all the slow work
(Stitch, documentation calls, verification) is done, so a crash at any point loses no accepted program and
leaves either the old or the new macro set, never a mix.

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
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Self

from ..core.errors import SkillComposerError
from ..core.roles import Documenter
from ..program.expand import ExpansionError, expand
from ..program.model import Call, ParamRef, program_from_json, program_to_json
from ..program.schemas import FunctionSchema, MacroDef, SchemaStore
from ..program.sexpr import SexprError, program_to_sexpr
from . import incremental, retrieval
from .learner import LearnError, LearnResult, Mode, body_key, learn_with_settings
from .macro_schema import Known, clean_text, name_macros, rename_calls
from .naming import is_snake_identifier
from .stitch_backend import StitchError

SCHEMA_VERSION = 1
EXPORT_FORMAT = "skillcomposer-skills"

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


class LibraryError(SkillComposerError, ValueError):
    """A request the library refuses (unknown name, name taken, bad file, ...); nothing was changed."""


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


@dataclass
class RelearnReport:
    run_id: int
    result: LearnResult
    names: list[str]
    new: list[str] = field(default_factory=list)
    documented: int = 0  # documentation calls made
    retired: list[str] = field(default_factory=list)
    incremental: bool = False  # the last full run's macros replayed on the grown corpus (no search)


class SkillLibrary:
    def __init__(self, db_path: str | Path | None = None, primitives: SchemaStore | None = None):
        self.path = str(db_path) if db_path is not None else ":memory:"
        self.primitives = primitives if primitives is not None else SchemaStore()
        self._lock = threading.RLock()  # one connection shared by the UI's threads
        self._learn_lock = threading.Lock()  # two relearns must not interleave their documentation calls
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
        if not is_snake_identifier(new):
            raise LibraryError(f"{new!r} is not a usable name: use lower-case letters, digits and _ "
                               "(e.g. stack_cubes)")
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
            _event(db, key, "renamed", {"from": old, "to": new})

    def set_description(self, name: str, text: str) -> None:
        text = clean_text(text if isinstance(text, str) else "")
        if not text:
            raise LibraryError("the description is empty: say what the skill does")
        with self._write() as db:
            key, schema = self._active(db, name)
            updated = replace(schema, description=text)
            db.execute("UPDATE macros SET schema = ?, updated = ? WHERE key = ?",
                       (json.dumps(schema_to_json(updated)), time.time(), key))
            _event(db, key, "described", {"description": text})

    def delete(self, name: str) -> None:
        with self._write() as db:
            key, _ = self._active(db, name)
            db.execute("UPDATE macros SET status = 'deleted', pinned = 0, updated = ? WHERE key = ?",
                       (time.time(), key))
            _event(db, key, "deleted", {"name": name})

    def record_use(self, names: list[str] | set[str] | tuple[str, ...]) -> None:
        """Count calls of macros in an accepted program (names that are not active macros are ignored)."""
        with self._write() as db:
            for n in names:
                db.execute("UPDATE macros SET uses = uses + 1 WHERE name = ? AND status = 'active'", (n,))

    def usage_counts(self) -> dict[str, int]:
        return {r[0]: int(r[1]) for r in self._query("SELECT name, uses FROM macros WHERE status = 'active'")}

    def relevant(self, request: str, config: retrieval.RetrievalConfig | None = None) -> list[FunctionSchema]:
        """The macros to show the coder for `request`: all if they fit `config.budget`, else the most relevant."""
        return retrieval.select(request, self.macros(), config or retrieval.RetrievalConfig(), self.usage_counts())

    def _active(self, db: sqlite3.Connection, name: str) -> tuple[str, FunctionSchema]:
        row = db.execute("SELECT key, schema FROM macros WHERE name = ? AND status = 'active'", (name,)).fetchone()
        if row is None:
            raise LibraryError(f"no skill called {name!r}")
        return row[0], schema_from_json(json.loads(row[1]))

    # ---- learning

    def relearn(
        self,
        primitives: SchemaStore | None = None,
        documenter: Documenter | None = None,
        mode: Mode = "sequence",
        *,
        max_macros: int = 10,
        on_step: Any = None,
    ) -> RelearnReport:
        """Learn macros from the whole corpus and make them the active set (pinned imports stay)."""
        prims = (primitives or self.primitives).with_macros([])
        with self._learn_lock:
            entries = self.corpus()
            rows = self._query("SELECT key, name, schema, status, pinned FROM macros")
            deleted = {r[0] for r in rows if r[3] == "deleted"}
            pinned = {r[0] for r in rows if r[4] and r[3] == "active"}
            started = time.perf_counter()
            memo_rows = self._query("SELECT value FROM meta WHERE key = 'learn_memo'")
            memo = incremental.Memo.from_json(memo_rows[0][0] if memo_rows else None)
            result = None
            if incremental.reusable(memo, mode, len(entries), deleted | pinned, max_macros):
                try:
                    result = incremental.replay(memo, [e.program for e in entries], prims, deleted | pinned)
                except (LearnError, StitchError, ValueError):
                    result = None  # the remembered macros do not fit any more: search from scratch
            full = result is None
            try:
                if result is None:
                    result = learn_with_settings([e.program for e in entries], prims, mode, max_macros,
                                                 exclude=deleted | pinned, on_step=on_step,
                                                 sources=[e.prompt for e in entries])
            except (LearnError, ValueError) as exc:
                self._record_failed_run(mode, len(entries), str(exc), time.perf_counter() - started)
                raise
            keys = {m.key for m in result.macros}
            known = {}
            for key, name, schema_text, status, _ in rows:
                if status != "deleted":
                    s = schema_from_json(json.loads(schema_text))
                    known[key] = Known(s.name, s.description, {p.name: p.description for p in s.params})
            reserved = {name for key, name, _, status, _ in rows if status != "deleted" and key not in keys}
            prompts = [e.prompt for e in entries]
            named = name_macros(result.macros, prims, documenter, known, reserved, prompts, result.originals)
            schemas = []
            for (schema, _origin), m in zip(named, result.macros):
                source = dict(schema.macro.source) if schema.macro else {}
                source["prompts"] = [prompts[i] for i in m.used_in[:5]]
                source["corpus_ids"] = [entries[i].id for i in m.used_in[:50]]
                schemas.append(replace(schema, macro=MacroDef(schema.macro.body, source)))
            problems = verify_expansion(result, schemas, prims, [s for s in self.macros() if _key(s) in pinned])
            if problems:
                msg = "learned macros do not expand back to the corpus: " + "; ".join(problems[:3])
                self._record_failed_run(mode, len(entries), msg, time.perf_counter() - started)
                raise LearnError(msg)
            documented = sum(1 for _, origin in named if origin != "known")
            now = time.time()
            with self._write() as db:
                existing = {r[0]: r for r in db.execute("SELECT key, name, status, pinned FROM macros")}
                for ordinal, (schema, m) in enumerate(zip(schemas, result.macros)):
                    text = json.dumps(schema_to_json(schema))
                    if m.key in existing:
                        db.execute("UPDATE macros SET name = ?, schema = ?, status = 'active', ordinal = ?, "
                                   "updated = ? WHERE key = ?", (schema.name, text, ordinal, now, m.key))
                        if existing[m.key][2] != "active":
                            _event(db, m.key, "restored", {"name": schema.name})
                    else:
                        db.execute("INSERT INTO macros(key, name, schema, status, ordinal, created, updated) "
                                   "VALUES (?, ?, ?, 'active', ?, ?, ?)",
                                   (m.key, schema.name, text, ordinal, now, now))
                        _event(db, m.key, "created", {"name": schema.name, "description": schema.description})
                retired = []
                for key, name, status, pin in existing.values():
                    if status == "active" and not pin and key not in keys:
                        db.execute("UPDATE macros SET status = 'retired', updated = ? WHERE key = ?", (now, key))
                        _event(db, key, "retired", {"name": name})
                        retired.append(name)
                if full:
                    db.execute("INSERT OR REPLACE INTO meta(key, value) VALUES ('learn_memo', ?)",
                               (incremental.memo_of(result, len(entries), deleted | pinned, max_macros).to_json(),))
                cur = db.execute(
                    "INSERT INTO runs(at, mode, corpus_size, ratio, call_ratio, macros, seconds, status) "
                    "VALUES (?, ?, ?, ?, ?, ?, ?, 'ok')",
                    (now, mode, len(entries), result.ratio, result.call_ratio,
                     json.dumps([s.name for s in schemas]), time.perf_counter() - started))
                run_id = int(cur.lastrowid or 0)
            new = [s.name for s, m in zip(schemas, result.macros) if m.key not in existing]
            return RelearnReport(run_id, result, [s.name for s in schemas], new, documented, retired, not full)

    def _record_failed_run(self, mode: str, size: int, error: str, seconds: float) -> None:
        with self._write() as db:
            db.execute("INSERT INTO runs(at, mode, corpus_size, ratio, call_ratio, macros, seconds, status, error) "
                       "VALUES (?, ?, ?, 1.0, 1.0, '[]', ?, 'failed', ?)", (time.time(), mode, size, seconds, error))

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
        try:
            data = json.loads(Path(path).read_text(encoding="utf-8"))
        except OSError as exc:
            raise LibraryError(f"cannot read {path}: {exc.strerror or exc}") from None
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise LibraryError(f"{path} is not JSON: {exc}") from None
        except RecursionError:
            raise LibraryError(f"{path} is not a skills file: its JSON is nested too deeply") from None
        schemas = parse_export(data, self.primitives)
        now = time.time()
        with self._write() as db:
            for s in schemas:
                key = _key(s)
                row = db.execute("SELECT key FROM macros WHERE name = ? AND status != 'deleted' AND key != ?",
                                 (s.name, key)).fetchone()
                if row is not None:
                    raise LibraryError(f"{path}: the name {s.name!r} is taken by a different skill in this library")
            for ordinal, s in enumerate(schemas, 1000):
                key = _key(s)
                text = json.dumps(schema_to_json(s))
                if db.execute("SELECT 1 FROM macros WHERE key = ?", (key,)).fetchone():
                    db.execute("UPDATE macros SET name = ?, schema = ?, status = 'active', pinned = 1, updated = ? "
                               "WHERE key = ?", (s.name, text, now, key))
                else:
                    db.execute("INSERT INTO macros(key, name, schema, status, pinned, ordinal, created, updated) "
                               "VALUES (?, ?, ?, 'active', 1, ?, ?, ?)", (key, s.name, text, ordinal, now, now))
                _event(db, key, "imported", {"name": s.name, "file": str(path)})
        return [s.name for s in schemas]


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


def _event(db: sqlite3.Connection, key: str, event: str, detail: dict[str, Any]) -> None:
    db.execute("INSERT INTO macro_history(key, event, detail, at) VALUES (?, ?, ?, ?)",
               (key, event, json.dumps(detail), time.time()))


def _key(schema: FunctionSchema) -> str:
    assert schema.macro is not None
    return body_key(schema.macro.body)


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


# ---- schema files ---------------------------------------------------------------------------------------


def schema_to_json(schema: FunctionSchema) -> dict[str, Any]:
    assert schema.macro is not None
    return {"schema": schema.to_openai(), "body": program_to_json(list(schema.macro.body)),
            "source": schema.macro.source}


def schema_from_json(obj: dict[str, Any]) -> FunctionSchema:
    s = FunctionSchema.from_openai(obj["schema"], "macro")
    body = tuple(program_from_json(obj["body"]))
    return replace(s, macro=MacroDef(body, dict(obj.get("source") or {})))


def parse_export(data: Any, primitives: SchemaStore) -> list[FunctionSchema]:
    """Check an exported file as strictly as model output; raises LibraryError naming the first problem."""
    if not isinstance(data, dict) or data.get("format") != EXPORT_FORMAT:
        raise LibraryError(f"not a skills file: expected an object with \"format\": \"{EXPORT_FORMAT}\"")
    if data.get("version") != SCHEMA_VERSION:
        raise LibraryError(f"unsupported skills file version {data.get('version')!r} (this build reads "
                           f"{SCHEMA_VERSION})")
    items = data.get("macros")
    if not isinstance(items, list):
        raise LibraryError("\"macros\" must be a list")
    out: list[FunctionSchema] = []
    seen_names: set[str] = set()
    seen_keys: set[str] = set()
    for i, item in enumerate(items):
        where = f"macro {i + 1}"
        if not isinstance(item, dict) or not isinstance(item.get("body"), list):
            raise LibraryError(f"{where}: expected an object with \"schema\" and a \"body\" list")
        try:
            schema = schema_from_json(item)
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            raise LibraryError(f"{where}: {exc}") from None
        where = f"macro {i + 1} ({clean_text(str(schema.name), 64)})"  # the file's text, but one line
        texts = [schema.description] + [p.description for p in schema.params]
        if not all(isinstance(t, str) for t in texts):
            raise LibraryError(f"{where}: descriptions must be strings")
        # a file's descriptions reach the coder's prompt and the page: one clean line each, like a model's
        schema = replace(schema, description=clean_text(schema.description),
                         params=tuple(replace(p, description=clean_text(p.description)) for p in schema.params))
        if not is_snake_identifier(schema.name):
            raise LibraryError(f"{where}: the name must be snake_case letters, digits and _")
        if schema.name in primitives:
            raise LibraryError(f"{where}: the name is a primitive's")
        if schema.name in seen_names:
            raise LibraryError(f"{where}: the name appears twice in the file")
        _check_body(schema, primitives, where)
        key = _key(schema)
        if key in seen_keys:
            raise LibraryError(f"{where}: the same body appears twice in the file")
        seen_names.add(schema.name)
        seen_keys.add(key)
        out.append(schema)
    return out


def _check_body(schema: FunctionSchema, primitives: SchemaStore, where: str) -> None:
    assert schema.macro is not None
    body = schema.macro.body
    if not body:
        raise LibraryError(f"{where}: the body is empty")
    declared = {p.name: p for p in schema.params}
    used: set[str] = set()
    for j, call in enumerate(body):
        prim = primitives.get(call.function)
        if prim is None or prim.kind != "primitive":
            raise LibraryError(f"{where}: body call {j + 1} calls {call.function!r}, which is not a primitive")
        for arg, value in call.args.items():
            p = prim.param(arg)
            if p is None:
                raise LibraryError(f"{where}: body call {j + 1} ({call.function}) has no argument {arg!r}")
            if isinstance(value, ParamRef):
                mp = declared.get(value.name)
                if mp is None:
                    raise LibraryError(f"{where}: body call {j + 1} uses undeclared parameter {value.name!r}")
                if mp.type != p.type:
                    raise LibraryError(f"{where}: parameter {value.name!r} is {mp.type} but fills "
                                       f"{call.function}.{arg}, which is {p.type}")
                used.add(value.name)
            elif not _value_fits(value, p.type, p.nullable):
                raise LibraryError(f"{where}: body call {j + 1}: {call.function}.{arg} = {value!r} is not "
                                   f"a {p.type}")
        for p in prim.params:
            if p.required and p.name not in call.args:
                raise LibraryError(f"{where}: body call {j + 1} ({call.function}) lacks required {p.name!r}")
    unused = sorted(set(declared) - used)
    if unused:
        raise LibraryError(f"{where}: parameter(s) {', '.join(unused)} are declared but not used in the body")


def _value_fits(value: Any, type_: str, nullable: bool) -> bool:
    if value is None:
        return nullable
    if type_ == "string":
        return isinstance(value, str)
    if type_ == "boolean":
        return isinstance(value, bool)
    if type_ == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    if type_ == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    return False
