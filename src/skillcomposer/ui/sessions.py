"""One Session (world, history, camera) per browser tab, keyed by Gradio's session hash; shared library.

Gradio calls `close()` from demo.unload when a tab goes away. Sessions are capped, so a crowd of tabs cannot
exhaust memory or GL contexts: the next tab gets a clear message instead of a world.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..core.errors import SkillComposerError
from .advice import view_for

log = logging.getLogger(__name__)

MAX_SESSIONS = 8
IDLE_SECONDS = 30 * 60  # a tab silent this long gives its world up when a new tab needs the room


class TooManySessions(SkillComposerError, RuntimeError):
    pass


class Busy(SkillComposerError, RuntimeError):
    """The session is running a program; a second action would fight over the same arm."""


@dataclass
class UserSession:
    key: str
    session: Any  # skillcomposer.session.Session
    make_streamer: Callable[[Any], Any]  # world -> FrameStreamer
    streamer: Any = None
    chat: list[dict[str, Any]] = field(default_factory=list)  # the page's chat messages, as Gradio shows them
    closed: bool = False
    created: float = field(default_factory=time.monotonic)
    last_used: float = field(default_factory=time.monotonic)
    _busy: threading.Lock = field(default_factory=threading.Lock)
    _streamer_world: Any = None
    _guard: threading.Lock = field(default_factory=threading.Lock)

    def ensure_streamer(self) -> Any:
        """The streamer for the session's current world: made on first use (blocking: it starts a render
        thread, so call it from a worker thread), pointed at the new world after a reset to another scene."""
        with self._guard:
            if self.closed:
                return None
            world = self.session.world
            if self.streamer is None:
                self.streamer = self.make_streamer(world)
            elif self._streamer_world is not world:
                self.streamer.set_world(world)
                if self._streamer_world is not None and getattr(self._streamer_world, "scene", None) != getattr(
                        world, "scene", None):  # another scene starts in its own view (ui/scenes.yaml)
                    self.streamer.set_camera(view_for(getattr(world, "scene", None)), home=True)
                else:
                    self.streamer.reset_camera()
            self._streamer_world = world
            return self.streamer

    def action(self):
        """Context manager: hold the session for one program or manual action, or raise Busy."""
        session = self

        class _Hold:
            def __enter__(self_inner):
                if not session._busy.acquire(blocking=False):
                    raise Busy("the robot is still busy with the last request; wait until it finishes")
                return session

            def __exit__(self_inner, *exc):
                session._busy.release()

        return _Hold()

    @property
    def busy(self) -> bool:
        return self._busy.locked()

    def close(self) -> None:
        with self._guard:
            self.closed = True
            streamer, self.streamer = self.streamer, None
        if streamer is not None:
            try:
                streamer.close()
            except Exception:  # a stuck render thread must not keep the tab's cleanup from finishing
                log.exception("closing the frame streamer of session %s", self.key)


class SessionRegistry:
    def __init__(self, make_session: Callable[[], Any], make_streamer: Callable[[Any], Any],
                 max_sessions: int = MAX_SESSIONS, idle_seconds: float = IDLE_SECONDS,
                 clock: Callable[[], float] = time.monotonic):
        self._idle = idle_seconds
        self._clock = clock
        self._make_session = make_session
        self._make_streamer = make_streamer
        self._max = max_sessions
        self._sessions: dict[str, UserSession] = {}
        self._lock = threading.Lock()
        self._creating: dict[str, threading.Event] = {}

    def get(self, key: str) -> UserSession:
        """The tab's session, made on first use (outside the registry lock: a world takes a while to build)."""
        while True:
            with self._lock:
                if key in self._sessions:
                    user = self._sessions[key]
                    user.last_used = self._clock()
                    return user
                pending = self._creating.get(key)
                if pending is None:
                    if len(self._sessions) + len(self._creating) >= self._max:
                        self._reap_locked()
                    if len(self._sessions) + len(self._creating) >= self._max:
                        raise TooManySessions(f"this server already runs {self._max} sessions, its limit; "
                                              "close another tab or try again later")
                    pending = self._creating[key] = threading.Event()
                    mine = True
                else:
                    mine = False
            if not mine:
                pending.wait()
                continue
            try:
                user = UserSession(key, self._make_session(), self._make_streamer, last_used=self._clock())
                with self._lock:
                    self._sessions[key] = user
                return user
            finally:
                with self._lock:
                    self._creating.pop(key, None)
                pending.set()

    def _reap_locked(self) -> None:
        """Close tabs idle for longer than idle_seconds (their unload never arrived, e.g. a lost connection)."""
        now = self._clock()
        stale = [k for k, u in self._sessions.items() if now - u.last_used > self._idle and not u.busy]
        for k in stale:
            user = self._sessions.pop(k)
            threading.Thread(target=user.close, name=f"reap-{k[:8]}", daemon=True).start()
            log.info("closed idle session %s", k)

    def peek(self, key: str) -> UserSession | None:
        with self._lock:
            return self._sessions.get(key)

    def close(self, key: str) -> None:
        with self._lock:
            user = self._sessions.pop(key, None)
        if user is not None:
            user.close()
            log.info("closed session %s", key)

    def close_all(self) -> None:
        with self._lock:
            users, self._sessions = list(self._sessions.values()), {}
        for u in users:
            u.close()

    def __len__(self) -> int:
        with self._lock:
            return len(self._sessions)
