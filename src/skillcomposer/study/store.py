"""The study's records in SQLite (WAL, so the page can write while an export reads): participants and their
condition order, one row per task attempt, every prompt in it, and the questionnaire answers."""

from __future__ import annotations

import json
import sqlite3
import threading
import time
from pathlib import Path
from typing import Any

SCHEMA = """
CREATE TABLE IF NOT EXISTS participants (
  participant TEXT PRIMARY KEY, study TEXT NOT NULL, conditions TEXT NOT NULL, joined REAL NOT NULL);
CREATE TABLE IF NOT EXISTS tasks (
  id INTEGER PRIMARY KEY AUTOINCREMENT, participant TEXT NOT NULL, condition TEXT NOT NULL,
  position INTEGER NOT NULL, task TEXT NOT NULL, practice INTEGER NOT NULL, scene TEXT NOT NULL,
  opened REAL NOT NULL, started REAL, ended REAL, ending TEXT, n_prompts INTEGER NOT NULL DEFAULT 0,
  check_id INTEGER, check_ok INTEGER, check_reason TEXT, success INTEGER);
CREATE TABLE IF NOT EXISTS prompts (
  task_row INTEGER NOT NULL REFERENCES tasks(id), idx INTEGER NOT NULL, at REAL NOT NULL, prompt TEXT NOT NULL,
  program TEXT, expanded TEXT, accepted INTEGER NOT NULL, executed INTEGER NOT NULL, error TEXT, summary TEXT,
  PRIMARY KEY (task_row, idx));
CREATE TABLE IF NOT EXISTS answers (
  participant TEXT NOT NULL, condition TEXT NOT NULL, item TEXT NOT NULL, value INTEGER NOT NULL, at REAL NOT NULL,
  PRIMARY KEY (participant, condition, item));
"""
ENDINGS = ("done", "gave_up")


class StudyStore:
    def __init__(self, path: str | Path, clock=time.time):
        self.path = str(path)
        Path(self.path).parent.mkdir(parents=True, exist_ok=True)
        self._clock = clock
        self._lock = threading.Lock()  # one connection shared by the page's worker threads
        self._db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA foreign_keys=ON")
        self._db.executescript(SCHEMA)

    def close(self) -> None:
        with self._lock:
            self._db.close()

    def _run(self, sql: str, args: tuple = ()) -> sqlite3.Cursor:
        with self._lock:
            return self._db.execute(sql, args)

    def _rows(self, sql: str, args: tuple = ()) -> list[dict[str, Any]]:
        with self._lock:
            cur = self._db.execute(sql, args)
            names = [d[0] for d in cur.description]
            return [dict(zip(names, r)) for r in cur.fetchall()]

    # ---- writing

    def join(self, participant: str, study: str, conditions: list[str]) -> list[str]:
        """Record a participant's order; a returning participant keeps the order first recorded."""
        with self._lock:
            row = self._db.execute("SELECT conditions FROM participants WHERE participant=?",
                                   (participant,)).fetchone()
            if row is not None:
                return json.loads(row[0])
            self._db.execute("INSERT INTO participants VALUES (?,?,?,?)",
                             (participant, study, json.dumps(conditions), self._clock()))
            return list(conditions)

    def open_task(self, participant: str, condition: str, position: int, task: str, practice: bool, scene: str,
                  check_id: int | None) -> int:
        cur = self._run("INSERT INTO tasks (participant, condition, position, task, practice, scene, opened, "
                        "check_id) VALUES (?,?,?,?,?,?,?,?)",
                        (participant, condition, position, task, int(practice), scene, self._clock(), check_id))
        return int(cur.lastrowid)

    def mark_started(self, task_row: int) -> None:
        """The task's clock starts when its first prompt is sent (not when the page showed the task)."""
        self._run("UPDATE tasks SET started=COALESCE(started, ?) WHERE id=?", (self._clock(), task_row))

    def add_prompt(self, task_row: int, prompt: str, program: Any, expanded: Any, accepted: bool, executed: bool,
                   error: str | None, summary: str | None) -> None:
        now = self._clock()
        with self._lock:
            db = self._db
            db.execute("BEGIN")
            try:
                n = db.execute("SELECT n_prompts FROM tasks WHERE id=?", (task_row,)).fetchone()[0]
                db.execute("INSERT INTO prompts VALUES (?,?,?,?,?,?,?,?,?,?)",
                           (task_row, n, now, prompt, _json(program), _json(expanded), int(accepted),
                            int(executed), error, summary))
                db.execute("UPDATE tasks SET n_prompts=n_prompts+1, started=COALESCE(started, ?) WHERE id=?",
                           (now, task_row))
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise

    def close_task(self, task_row: int, ending: str, check_ok: bool | None, check_reason: str | None,
                   success: bool) -> None:
        if ending not in ENDINGS:
            raise ValueError(f"ending must be one of {ENDINGS}")
        self._run("UPDATE tasks SET ended=?, ending=?, check_ok=?, check_reason=?, success=? WHERE id=? AND "
                  "ended IS NULL", (self._clock(), ending, None if check_ok is None else int(check_ok),
                                    check_reason, int(success), task_row))

    def save_answers(self, participant: str, condition: str, answers: dict[str, int]) -> None:
        now = self._clock()
        with self._lock:
            db = self._db
            db.execute("BEGIN")
            try:
                for item, value in answers.items():
                    db.execute("INSERT OR REPLACE INTO answers VALUES (?,?,?,?,?)",
                               (participant, condition, item, int(value), now))
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise

    # ---- reading

    def participants(self) -> list[dict[str, Any]]:
        rows = self._rows("SELECT * FROM participants ORDER BY joined")
        for r in rows:
            r["conditions"] = json.loads(r["conditions"])
        return rows

    def tasks(self, participant: str | None = None) -> list[dict[str, Any]]:
        if participant is None:
            return self._rows("SELECT * FROM tasks ORDER BY id")
        return self._rows("SELECT * FROM tasks WHERE participant=? ORDER BY id", (participant,))

    def prompts(self, task_row: int) -> list[dict[str, Any]]:
        return self._rows("SELECT * FROM prompts WHERE task_row=? ORDER BY idx", (task_row,))

    def answers(self, participant: str | None = None) -> list[dict[str, Any]]:
        if participant is None:
            return self._rows("SELECT * FROM answers ORDER BY participant, condition, item")
        return self._rows("SELECT * FROM answers WHERE participant=? ORDER BY condition, item", (participant,))


def _json(v: Any) -> str | None:
    return None if v is None else json.dumps(v)
