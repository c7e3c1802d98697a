"""The skill library: its storage (`store.LibraryStore`: corpus, macros, history, runs, export and import) and its
relearning (`relearn`), with the full search optionally off the prompt's path.

With `background=True` a relearn after a prompt never waits for a full Stitch search: while the corpus has grown
by at most `refresh` (learning.yaml) since the last full run its macros are replayed (as without background);
past that, the replay still answers at once, and a full run starts in a thread whose result becomes the active
set when it is done (unless the library changed meanwhile in a way that makes it stale: then it is dropped and
the next relearn starts it again). `wait_for_learning` waits for it; closing the library waits too. Off by
default: the benchmark's episodes must not depend on when a thread finishes; the UI turns it on. While a Stitch
step runs, file descriptor 1 is redirected to read its candidates (stitch_backend.py), so what other threads
print to standard output in that time is lost (standard error is not touched).
"""

from __future__ import annotations

import threading
from pathlib import Path
from typing import Any

from ..core.roles import Documenter
from ..program.schemas import FunctionSchema, SchemaStore
from . import retrieval
from .exchange import (  # noqa: F401 - re-exported: callers import these from here
    EXPORT_FORMAT,
    SCHEMA_VERSION,
    LibraryError,
    parse_export,
    schema_from_json,
    schema_to_json,
)
from .learner import Mode
from .relearn import RelearnReport, StaleRelearn, relearn, verify_expansion  # noqa: F401 - re-exported
from .store import CorpusEntry, LibraryStore, RunRecord  # noqa: F401 - re-exported


class SkillLibrary(LibraryStore):
    def __init__(self, db_path: str | Path | None = None, primitives: SchemaStore | None = None, *,
                 background: bool = False):
        super().__init__(db_path, primitives)
        self.background = background
        self._thread: threading.Thread | None = None
        self._thread_lock = threading.Lock()
        self.last_background: RelearnReport | BaseException | None = None  # the last background run's outcome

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
        prims = primitives or self.primitives
        report = relearn(self, prims, documenter, mode, max_macros=max_macros, on_step=on_step,
                         replay_any=self.background)
        if report.due:
            self._start_full(prims, documenter, mode, max_macros)
        return report

    def relevant(self, request: str, config: retrieval.RetrievalConfig | None = None) -> list[FunctionSchema]:
        """The macros to show the coder for `request`: all if they fit `config.budget`, else the most relevant."""
        return retrieval.select(request, self.macros(), config or retrieval.RetrievalConfig(), self.usage_counts())

    def wait_for_learning(self, timeout: float | None = None) -> bool:
        """Wait for a background relearn to finish; False if it is still running after `timeout` seconds."""
        thread = self._thread
        if thread is not None:
            thread.join(timeout)
            return not thread.is_alive()
        return True

    def close(self) -> None:
        self.wait_for_learning()
        super().close()

    def _start_full(self, prims: SchemaStore, documenter: Documenter | None, mode: Mode, max_macros: int) -> None:
        with self._thread_lock:
            if self._thread is not None and self._thread.is_alive():
                return  # one at a time; a later relearn starts the next if it is still due

            def run() -> None:
                try:
                    self.last_background = relearn(self, prims, documenter, mode, max_macros=max_macros,
                                                   full=True, retry=False)
                except Exception as exc:  # noqa: BLE001 - kept for the caller to see; the replay stays active
                    self.last_background = exc

            self._thread = threading.Thread(target=run, name="skill-relearn", daemon=True)
            self._thread.start()
