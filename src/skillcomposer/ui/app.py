"""What the page's controls do, per browser tab (the layout and wiring are in `page.py`).

Each tab has its own Session (world, conversation, undo stack) and camera, from a SessionRegistry keyed by
Gradio's session hash and closed on unload; all tabs share one SkillLibrary (one database). A turn runs in a
worker thread, so the event loop, the camera and other tabs keep going while an arm moves; the tab itself
refuses a second action until the first is done (one arm, one program at a time).
"""

from __future__ import annotations

import logging
import queue
import tempfile
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from html import escape
from pathlib import Path
from typing import Any

from ..config import Config, ConfigError, apply_variant, validate_config
from ..core.world import WorldLike
from ..program.naming import name_problem
from ..session import Session
from ..skills.library import SkillLibrary
from . import advice, chat, library_panel
from .pacing import Pacer
from .sessions import Busy, SessionRegistry, UserSession
from .stream import StreamLinks
from .streamer import FrameStreamer

log = logging.getLogger(__name__)

STEP_CHOICES = {"1 cm": 0.01, "2 cm": 0.02, "5 cm": 0.05, "10 cm": 0.10}
DEFAULT_STEP = "5 cm"
# The camera's frame grid: above the 30 fps a moving arm should be watched at, with room for a frame now and then
# drawn late on a busy machine; the world changes 50 times a second while the arm moves (sim/tape.py).
CAMERA_FPS = 40.0
DEFAULT_VIEW = advice.DEFAULT_VIEW


def backend_banner(config: Config) -> str:
    """One line saying what writes the programs; never shows an API key."""
    llm = config.llm
    if llm.backend == "offline":
        text = ("Runs on the <b>offline planner</b>: no LLM is configured, so programs come from built-in rules. "
                "Choose an LLM under Settings to use a model.")
    else:
        key = " · API key set (hidden)" if llm.api_key else ""
        text = f"LLM: <b>{escape(llm.label)}</b>{key}"
    loop = config.loop
    text += (f' <span class="sc-variant">variant {escape(loop.variant)} · dry run '
             f'{"on" if loop.dry_run else "off"}</span>')
    return f'<div class="sc-banner">{text}</div>'


def status_html(text: str, ok: bool = True) -> str:
    return f'<div class="{"sc-ok" if ok else "sc-bad"}">{escape(text)}</div>'


@dataclass
class LibraryView:
    html: str
    names: list[str]


def streamer_factory(detail: str = "auto", fps: float = CAMERA_FPS) -> Callable[[Any], Any]:
    """Makes each tab's FrameStreamer. detail "auto" draws the Panda's full meshes until that cannot keep up with
    `fps` on this machine, then steps down (reduced, coarse meshes, collision shapes) and back up when it can."""
    def make(world: Any) -> Any:
        return FrameStreamer(world, advice.view_for(getattr(world, "scene", None)), fps=fps, detail=detail)
    return make


class App:
    """Holds what the handlers share: the base config, the shared library, the tab registry."""

    def __init__(self, config: Config, library: SkillLibrary, *,
                 make_session: Callable[[Config, Any], Any] | None = None,
                 make_streamer: Callable[[Any], Any] | None = None, max_sessions: int = 8,
                 speed: float = 1.0):
        if not speed > 0:
            raise ValueError(f"speed must be positive, got {speed}")
        self.config = config
        self.library = library
        self.speed = speed
        self._make_session = make_session or self._default_session
        self.stream_links = StreamLinks()  # each tab's direct camera stream (ui/camera_route.py)
        self.registry = SessionRegistry(lambda: self._make_session(self.config, None),
                                        make_streamer or streamer_factory(), max_sessions)

    def _default_session(self, config: Config, world: WorldLike | None) -> Session:
        """A Session on the shared library; `world` is kept when settings change (None: a new world)."""
        return Session(config, self.library, world=world)

    # ---- per-tab state

    def user(self, key: str) -> UserSession:
        return self.registry.get(key)

    def chat_of(self, key: str) -> list[dict[str, Any]]:
        return self.user(key).chat

    def close(self, key: str) -> None:
        self.registry.close(key)
        self.stream_links.drop(key)

    def start_camera(self, key: str) -> Any:
        """The tab's frame streamer, started if needed (blocking)."""
        return self.user(key).ensure_streamer()

    def camera(self, key: str, op: str, *args: Any) -> None:
        """orbit(d_az, d_el) | zoom(factor) | reset() | view(name) on the tab's camera."""
        s = self.user(key).streamer
        if s is None:
            return
        if op == "orbit":
            s.orbit(*args)
        elif op == "zoom":
            s.zoom(*args)
        elif op == "reset":
            s.reset_camera()
        elif op == "view":
            s.set_camera(args[0])
        else:
            raise ValueError(f"unknown camera operation {op!r}")

    # ---- chat

    def turn(self, key: str, text: str) -> Iterator[tuple[list[dict[str, Any]], LibraryView | None]]:
        """Run one prompt; yields (chat history, library view when it changed) as stages arrive."""
        history = self.chat_of(key)
        text = (text or "").strip()
        if not text:
            yield history, None
            return
        user = self.user(key)
        history.append(chat.user_message(text))
        hold = user.action()
        try:
            hold.__enter__()
        except Busy as e:
            history.append(chat.reply_message(summary=None, program=None, skills=set(), error=str(e),
                                              what_to_try="wait for the arm to stop, then send again"))
            yield history, None
            return
        stages = chat.StageLog()
        history.append(stages.message())
        slot = len(history) - 1
        yield history, None
        events: queue.Queue = queue.Queue()
        session = user.session

        def work() -> None:
            # The worker, not the generator, releases the tab: a closed browser stops the generator, not the arm.
            try:
                pacer = Pacer(session.world.sim_time, self.speed)
                res = session.handle(text, on_event=lambda e: events.put(("event", e)), on_step=pacer)
                events.put(("result", res))
            except Exception as e:  # our own bug: report it in the chat, keep the page alive
                log.exception("turn failed")
                events.put(("crash", e))
            finally:
                hold.__exit__(None, None, None)

        threading.Thread(target=work, name=f"turn-{key[:8]}", daemon=True).start()
        while True:
            kind, item = events.get()
            if kind == "event":
                stages.add(item)
                history[slot] = stages.message()
                yield history, None
                continue
            stages.finished = True
            if kind == "crash":
                history[slot] = stages.message()
                history.append(chat.reply_message(
                    summary=None, program=None, skills=set(),
                    error=f"an internal error stopped this request ({type(item).__name__}: {item})",
                    what_to_try="press “Undo last program” if the scene changed, then try again"))
                yield history, None
                return
            stages.seconds = item.timings.get("total_s")
            history[slot] = stages.message()
            history.append(self.turn_reply(item, session))
            yield history, self.library_view(set(item.learned))
            return

    def turn_reply(self, res: Any, session: Any) -> dict[str, Any]:
        """The reply bubble for a finished TurnResult."""
        skills = {s.name for s in session.store.macros()} | set(res.skills_used)
        learned = [m for m in (self.macro(n) for n in res.learned) if m is not None]
        error = tip = None
        title = advice.WENT_WRONG
        if res.refusal:
            names = advice.object_names(session.world)
            title, error, tip = advice.refusal_reply(res.prompt, res.refusal, names)
        elif res.error:
            error, tip = res.error, advice.failure_tip(res, advice.object_names(session.world))
        summary = res.summary if res.summary and res.summary not in (res.error, res.refusal) else None
        msg = chat.reply_message(summary=summary, program=res.program, skills=skills, expanded=res.expanded,
                                 learned=learned, error=error, what_to_try=tip, executed=res.executed,
                                 error_title=title)
        if res.notes:
            msg["content"] += "".join(f'<div class="sc-note">{escape(n)}</div>' for n in res.notes)
        return msg

    # ---- manual control

    def _manual(self, key: str, fn: Callable[[UserSession], str]) -> str:
        user = self.user(key)
        try:
            with user.action():
                return status_html(fn(user))
        except Busy as e:
            return status_html(str(e), ok=False)
        except (ValueError, ConfigError) as e:
            return status_html(str(e), ok=False)

    def jog(self, key: str, direction: tuple[int, int, int], step: str) -> str:
        if step not in STEP_CHOICES:
            return status_html(f"unknown step {step!r}: choose one of {', '.join(STEP_CHOICES)}", ok=False)
        size = STEP_CHOICES[step]
        axis = "xyz"[[abs(c) for c in direction].index(1)]
        sign = "+" if sum(direction) > 0 else "−"
        return self._manual(key, lambda u: _said(f"jog {axis}{sign} {step}", u.session.world.jog(
            direction[0] * size, direction[1] * size, direction[2] * size)))

    def grip(self, key: str, open_: bool) -> str:
        return self._manual(key, lambda u: _said("open" if open_ else "close", u.session.world.set_gripper(open_)))

    def home(self, key: str) -> str:
        return self._manual(key, lambda u: _said("home", u.session.world.home()))

    def undo(self, key: str) -> str:
        def do(u: UserSession) -> str:
            if u.session.undo():
                return "Undone: the scene is back as it was before the last program."
            return "Nothing to undo: no program has run since the scene was reset."
        return self._manual(key, do)

    def reset(self, key: str, scene: str | None) -> tuple[str, list[dict[str, Any]]]:
        user = self.user(key)
        history = self.chat_of(key)
        try:
            with user.action():
                user.session.reset(scene or None)
        except (Busy, ValueError) as e:  # ConfigError is a ValueError
            return status_html(str(e), ok=False), history
        user.ensure_streamer()
        history.append(chat.notice_message(f"Scene reset to {user.session.scene}: the conversation and undo "
                                           "history start over (learned skills stay)."))
        return status_html(f"Scene {user.session.scene} reset."), history

    # ---- skill library

    def library_view(self, new: set[str] | frozenset[str] = frozenset()) -> LibraryView:
        macros = list(self.library.macros())
        uses = dict(self.library.usage_counts())
        return LibraryView(library_panel.library_html(macros, uses, new), [m.name for m in macros])

    def macro(self, name: str) -> Any:
        return next((m for m in self.library.macros() if m.name == name), None)

    def rename(self, old: str, new: str) -> str:
        old, new = (old or "").strip(), (new or "").strip()
        if not old:
            raise ValueError("choose a skill to rename first")
        if (problem := name_problem(new)) is not None:
            raise ValueError(f"{new[:80]!r} is not a usable name: {problem}")
        if old == new:
            raise ValueError(f"the skill is already called {new}")
        self.library.rename(old, new)
        return f"Renamed {old} to {new}."

    def describe(self, name: str, text: str) -> str:
        if not name:
            raise ValueError("choose a skill first")
        if not (text or "").strip():
            raise ValueError("the description is empty: say what the skill does")
        self.library.set_description(name, text.strip())
        return f"Description of {name} saved."

    def delete(self, name: str) -> str:
        if not name:
            raise ValueError("choose a skill to delete first")
        self.library.delete(name)
        return f"Deleted {name}. Programs already run are unaffected; new programs cannot call it."

    def export_skills(self) -> tuple[str, str]:
        """Write the library to a JSON file for the page to offer as a download: (path, message)."""
        if not self.library.macros():
            raise ValueError("no skills to export yet: they are learned from programs you run")
        folder = Path(tempfile.mkdtemp(prefix="skillcomposer-export-"))
        path = folder / "skills.json"
        n = self.library.export(path)
        return str(path), f"Exported {n} skill{'s' if n != 1 else ''} to skills.json: download it below."

    def import_skills(self, path: str | None) -> str:
        """Add the skills of an uploaded export file; a bad file changes nothing and says why (by its own name,
        not the server's upload path)."""
        if not path:
            raise ValueError("choose an exported skills file (.json) to import")
        name = Path(path).name
        try:
            names = self.library.import_(path)
        except ValueError as e:  # LibraryError: foreign, damaged or clashing; the library is unchanged
            raise ValueError(f"nothing imported: {str(e).replace(str(path), name)}") from None
        return f"Imported {len(names)} skill{'s' if len(names) != 1 else ''} from {name}: {', '.join(names) or 'none'}."

    # ---- settings

    def apply_settings(self, key: str, backend: str, model: str, base_url: str, api_key: str, variant: str,
                       dry_run: bool) -> tuple[str, str | None]:
        """Switch this tab's LLM/variant/dry run, keeping its world and conversation. (status, new banner)."""
        user = self.user(key)
        base = user.session.config
        typed_key = (api_key or "").strip()
        llm = replace(base.llm, backend=backend, model=(model or "").strip() or None,
                      base_url=(base_url or "").strip() or None,
                      api_key=typed_key or (base.llm.api_key if backend == base.llm.backend else None))
        try:
            if backend == "openai" and not (llm.base_url or llm.api_key):  # validate_config's fix names env vars
                raise ConfigError("the openai backend needs a Base URL (e.g. http://127.0.0.1:8080/v1 for a local "
                                  "server) or an API key: fill one in, or choose offline")
            cfg = replace(base, llm=llm, loop=replace(apply_variant(base.loop, variant), dry_run=bool(dry_run)))
            validate_config(cfg)
            with user.action():
                old = user.session
                fresh = self._make_session(cfg, old.world)
                fresh.scene = old.scene
                fresh.history = old.history
                user.session = fresh
        except (ConfigError, Busy) as e:
            return status_html(str(e), ok=False), None
        except Exception as e:  # e.g. a local model that cannot load: the tab keeps its old session
            log.exception("settings switch failed")
            return status_html(f"could not switch ({type(e).__name__}: {e}); the old settings stay", ok=False), None
        how = ("Running on the offline planner (no LLM)." if cfg.llm.backend == "offline"
               else f"Programs now come from {cfg.llm.label}.")
        return status_html(f"Settings applied. {how} The undo history starts over."), backend_banner(cfg)


def _said(what: str, res: Any) -> str:
    if res.ok:
        return f"{what}: done"
    raise ValueError(f"{what}: {res.reason or 'failed'}")

