"""The SkillComposer page: a live camera beside the chat, manual control, the skill library and settings.

Each browser tab gets its own Session (world, conversation, undo stack, camera) from a SessionRegistry keyed by
Gradio's session hash and closed on unload; all tabs share one SkillLibrary (one database). Programs run in a
worker thread per turn, so the event loop, the camera and other tabs keep going while an arm moves.
"""

from __future__ import annotations

import logging
import os
import queue
import threading
from dataclasses import replace
from html import escape
from importlib import resources
from typing import Any, Callable, Iterator

os.environ.setdefault("GRADIO_ANALYTICS_ENABLED", "False")  # before gradio is imported: no phoning home

import gradio as gr  # noqa: E402

from ..config import BACKENDS, SCENES, VARIANTS, Config, ConfigError, apply_variant, validate_config  # noqa: E402
from . import chat, library_panel, stream  # noqa: E402
from .pacing import Pacer  # noqa: E402
from .sessions import Busy, SessionRegistry, TooManySessions, UserSession  # noqa: E402

log = logging.getLogger(__name__)

STEP_CHOICES = {"1 cm": 0.01, "2 cm": 0.02, "5 cm": 0.05, "10 cm": 0.10}
ORBIT_DEG = 15.0
ZOOM = 1.2
CAMERA_FPS = 30.0
VIEW_CHOICES = ("front", "user", "top", "side")
EXAMPLES = ("Stack all the cubes", "Put the red cube on the blue cube", "Move the sphere 20 cm to the right")


def _css() -> str:
    return resources.files("skillcomposer.ui").joinpath("assets/style.css").read_text(encoding="utf-8")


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


class App:
    """Holds what the page's handlers share: the base config, the shared library, the tab registry."""

    def __init__(self, config: Config, library: Any, *,
                 make_session: Callable[[Config, Any], Any] | None = None,
                 make_streamer: Callable[[Any], Any] | None = None, max_sessions: int = 8,
                 speed: float = 1.0):
        self.config = config
        self.library = library
        self.speed = speed
        self._make_session = make_session or self._default_session
        self.registry = SessionRegistry(lambda: self._make_session(self.config, None), make_streamer or
                                        _default_streamer, max_sessions)
        self._chats: dict[str, list[dict[str, Any]]] = {}
        self._chats_lock = threading.Lock()

    def _default_session(self, config: Config, world: Any) -> Any:
        """A Session on the shared library; `world` is kept when settings change (None: a new world)."""
        from ..session import Session

        return Session(config, self.library, world=world)

    def session_with(self, config: Config, old: Any) -> Any:
        """A session with new settings that keeps the tab's world and conversation."""
        fresh = self._make_session(config, old.world)
        fresh.scene = old.scene
        fresh.history = old.history
        return fresh

    # ---- per-tab state

    def user(self, request: gr.Request) -> UserSession:
        return self.registry.get(_key(request))

    def chat_of(self, request: gr.Request) -> list[dict[str, Any]]:
        with self._chats_lock:
            return self._chats.setdefault(_key(request), [])

    def close(self, request: gr.Request) -> None:
        key = _key(request)
        with self._chats_lock:
            self._chats.pop(key, None)
        self.registry.close(key)

    # ---- library

    def library_view(self, new: set[str] = frozenset()) -> tuple[str, Any]:
        macros = list(self.library.macros())
        uses = _use_counts(self.library, macros)
        names = [m.name for m in macros]
        return (library_panel.library_html(macros, uses, new),
                gr.update(choices=names, value=names[0] if names else None))

    def macro(self, name: str) -> Any:
        return next((m for m in self.library.macros() if m.name == name), None)


def _key(request: gr.Request | None) -> str:
    key = getattr(request, "session_hash", None)
    if not key:
        raise gr.Error("this request has no browser session; reload the page")
    return key


def _default_streamer(world: Any) -> Any:
    from ..sim.render import FrameStreamer

    return FrameStreamer(world, "front", fps=CAMERA_FPS)


def _use_counts(library: Any, macros: list[Any]) -> dict[str, int]:
    counts = getattr(library, "usage_counts", None)
    if callable(counts):
        return dict(counts())
    return {m.name: int((m.macro.source or {}).get("uses", 0)) if m.macro else 0 for m in macros}


def _sim_clock(world: Any) -> Callable[[], float]:
    return lambda: float(world.data.time)


# ---------------------------------------------------------------- the page


def build(app: App) -> gr.Blocks:
    with gr.Blocks(title="SkillComposer") as demo:
        with gr.Row(elem_classes="sc-top"):
            gr.HTML('<div class="sc-title">SkillComposer <span>plain-language robot programming</span></div>')
            banner = gr.HTML(backend_banner(app.config))
        with gr.Row(equal_height=False):
            with gr.Column(scale=5, min_width=660):
                camera = gr.HTML(stream.PLACEHOLDER, html_template=stream.TEMPLATE, js_on_load=stream.camera_js(),
                                 elem_id="sc-camera", padding=False)
                with gr.Row(elem_classes="sc-camctl"):
                    orbit_l = gr.Button("⟲ orbit left", size="sm")
                    orbit_r = gr.Button("orbit right ⟳", size="sm")
                    tilt_u = gr.Button("▲ tilt up", size="sm")
                    tilt_d = gr.Button("▼ tilt down", size="sm")
                    zoom_in = gr.Button("+ zoom in", size="sm")
                    zoom_out = gr.Button("− zoom out", size="sm")
                with gr.Row(elem_classes="sc-camctl"):
                    view = gr.Dropdown(list(VIEW_CHOICES), value="front", label="View", scale=2,
                                       elem_id="sc-view")
                    view_reset = gr.Button("Reset view", size="sm", scale=1)
                with gr.Column(elem_classes="sc-manual", variant="panel"):
                    gr.HTML('<div class="sc-h">Manual control <span>x: your right · y: away from you · '
                            'z: up</span></div>')
                    step = gr.Radio(list(STEP_CHOICES), value="5 cm", label="Step", elem_id="sc-step")
                    with gr.Row():
                        jog = {}
                        for label, d in (("x −", (-1, 0, 0)), ("x +", (1, 0, 0)), ("y − (toward me)", (0, -1, 0)),
                                         ("y + (away)", (0, 1, 0)), ("z −", (0, 0, -1)), ("z +", (0, 0, 1))):
                            jog[label] = (gr.Button(label, size="sm", elem_classes="sc-jog"), d)
                    with gr.Row():
                        open_b = gr.Button("Open gripper", size="sm")
                        close_b = gr.Button("Close gripper", size="sm")
                        home_b = gr.Button("Home", size="sm")
                    with gr.Row():
                        scene = gr.Dropdown(list(SCENES), value=app.config.scene, label="Scene", scale=2,
                                            elem_id="sc-scene")
                        reset_b = gr.Button("Reset scene", size="sm", scale=1, elem_id="sc-reset")
                        undo_b = gr.Button("Undo last program", size="sm", scale=1, elem_id="sc-undo")
                    manual_status = gr.HTML("", elem_id="sc-manual-status")
            with gr.Column(scale=4, min_width=420):
                chatbot = gr.Chatbot(value=[], height=460, elem_id="sc-chat", show_label=False,
                                     render_markdown=False, feedback_options=None, buttons=["copy"],
                                     placeholder="Tell the robot what to do, e.g. <b>Stack all the cubes</b>.")
                with gr.Row():
                    prompt = gr.Textbox(placeholder="e.g. Stack all the cubes", show_label=False, scale=5,
                                        elem_id="sc-prompt", max_lines=4, submit_btn=False)
                    send = gr.Button("Send", variant="primary", scale=1, elem_id="sc-send")
                gr.Examples([[e] for e in EXAMPLES], inputs=[prompt], label="Try")
                with gr.Tabs():
                    with gr.Tab("Skill library", elem_id="sc-tab-library"):
                        library = gr.HTML(library_panel.library_html([], {}), elem_id="sc-library")
                        with gr.Row():
                            pick = gr.Dropdown([], label="Skill", scale=2, elem_id="sc-pick")
                            refresh_b = gr.Button("Refresh", size="sm", scale=1)
                        with gr.Row():
                            new_name = gr.Textbox(label="New name", scale=2, elem_id="sc-newname")
                            rename_b = gr.Button("Rename", size="sm", scale=1)
                        desc = gr.Textbox(label="Description", lines=2, elem_id="sc-desc")
                        with gr.Row():
                            desc_b = gr.Button("Save description", size="sm")
                            delete_b = gr.Button("Delete skill", size="sm", variant="stop")
                        lib_status = gr.HTML("", elem_id="sc-lib-status")
                    with gr.Tab("Settings", elem_id="sc-tab-settings"):
                        llm = app.config.llm
                        backend = gr.Dropdown(list(BACKENDS), value=llm.backend, label="LLM backend")
                        model = gr.Textbox(value=llm.model or "", label="Model", placeholder="e.g. gpt-4o-mini")
                        base_url = gr.Textbox(value=llm.base_url or "", label="Base URL",
                                              placeholder="e.g. http://127.0.0.1:8080/v1")
                        api_key = gr.Textbox(value="", type="password", label="API key",
                                             placeholder=("set (hidden); type to replace" if llm.api_key
                                                          else "leave empty for a local server"))
                        variant = gr.Dropdown(list(VARIANTS), value=app.config.loop.variant, label="Variant")
                        dry_run = gr.Checkbox(value=app.config.loop.dry_run, label="Dry run in a copy first")
                        apply_b = gr.Button("Apply settings", variant="primary", size="sm")
                        settings_status = gr.HTML("", elem_id="sc-settings-status")

        # ---- camera stream and camera controls

        async def camera_stream(request: gr.Request):
            import asyncio

            try:
                user = await asyncio.to_thread(app.user, request)
                streamer = await asyncio.to_thread(user.ensure_streamer)
            except TooManySessions as e:
                yield stream.message_uri(str(e))
                return
            except Exception as e:  # no GL backend, broken scene: say so where the picture would be
                log.exception("camera could not start")
                yield stream.message_uri(f"The camera could not start: {e}")
                return
            if streamer is None:
                return
            async for uri in stream.frames(lambda: user.streamer, lambda: not user.closed):
                yield uri

        demo.load(camera_stream, None, camera, concurrency_limit=None, show_progress="hidden",
                  queue=True)

        def camera_op(op: Callable[[Any], None]) -> Callable[..., None]:
            def handler(request: gr.Request) -> None:
                s = app.user(request).streamer
                if s is not None:
                    op(s)
            return handler

        for btn, op in ((orbit_l, lambda s: s.orbit(-ORBIT_DEG, 0.0)), (orbit_r, lambda s: s.orbit(ORBIT_DEG, 0.0)),
                        (tilt_u, lambda s: s.orbit(0.0, -ORBIT_DEG)), (tilt_d, lambda s: s.orbit(0.0, ORBIT_DEG)),
                        (zoom_in, lambda s: s.zoom(ZOOM)), (zoom_out, lambda s: s.zoom(1.0 / ZOOM)),
                        (view_reset, lambda s: s.reset_camera())):
            btn.click(camera_op(op), None, None, concurrency_limit=None, show_progress="hidden", queue=False)

        def set_view(name: str, request: gr.Request) -> None:
            s = app.user(request).streamer
            if s is not None and name:
                s.set_camera(name)

        view.change(set_view, [view], None, concurrency_limit=None, show_progress="hidden")

        # ---- chat

        def on_submit(text: str, request: gr.Request) -> Iterator[tuple[Any, ...]]:
            history = app.chat_of(request)
            text = (text or "").strip()
            if not text:
                yield history, gr.update(), gr.update(), gr.update()
                return
            user = app.user(request)
            history.append(chat.user_message(text))
            try:
                hold = user.action()
                hold.__enter__()
            except Busy as e:
                history.append(chat.reply_message(summary=None, program=None, skills=set(), error=str(e),
                                                  what_to_try="wait for the arm to stop, then send again"))
                yield history, "", gr.update(), gr.update()
                return
            log_ = chat.StageLog()
            history.append(log_.message())
            yield history, "", gr.update(), gr.update()
            events: queue.Queue = queue.Queue()
            session = user.session

            def work() -> None:
                try:
                    pacer = Pacer(_sim_clock(session.world), app.speed)
                    events.put(("result", session.handle(text, on_event=lambda e: events.put(("event", e)),
                                                         on_step=pacer)))
                except Exception as e:  # the turn failed inside our own code: report it, keep the page alive
                    log.exception("turn failed")
                    events.put(("crash", e))
                finally:
                    hold.__exit__(None, None, None)

            threading.Thread(target=work, name=f"turn-{_key(request)[:8]}", daemon=True).start()
            while True:
                kind, item = events.get()
                if kind == "event":
                    log_.add(item)
                    history[-1] = log_.message()
                    yield history, gr.update(), gr.update(), gr.update()
                    continue
                log_.finished = True
                if kind == "crash":
                    history[-1] = log_.message()
                    history.append(chat.reply_message(
                        summary=None, program=None, skills=set(),
                        error=f"an internal error stopped this request ({type(item).__name__}: {item})",
                        what_to_try="undo if the scene changed, then try again; the server log has details"))
                    yield history, gr.update(), gr.update(), gr.update()
                    return
                res = item
                log_.seconds = res.timings.get("total_s")
                history[-1] = log_.message()
                history.append(turn_reply(res, session, app))
                lib_html, picks = app.library_view(set(res.learned))
                yield history, gr.update(), lib_html, picks
                return

        chat_outputs = [chatbot, prompt, library, pick]
        for trigger in (prompt.submit, send.click):
            trigger(on_submit, [prompt], chat_outputs, concurrency_limit=None, show_progress="hidden")

        # ---- manual control

        def manual(fn: Callable[[UserSession], str]) -> Callable[..., str]:
            def handler(*args: Any) -> str:
                request = args[-1]
                user = app.user(request)
                try:
                    with user.action():
                        return status_html(fn(user, *args[:-1]))
                except Busy as e:
                    return status_html(str(e), ok=False)
                except (ValueError, ConfigError) as e:
                    return status_html(str(e), ok=False)
            return handler

        def result_text(what: str, res: Any) -> str:
            if getattr(res, "ok", False):
                return f"{what}: done"
            return f"{what}: {getattr(res, 'reason', None) or 'failed'}"

        for label, (btn, (ux, uy, uz)) in jog.items():
            def do_jog(user: UserSession, step_label: str, _d=(ux, uy, uz), _l=label) -> str:
                size = STEP_CHOICES.get(step_label, 0.05)
                res = user.session.world.jog(_d[0] * size, _d[1] * size, _d[2] * size)
                return result_text(f"jog {_l.split(' (')[0]} {step_label}", res)
            btn.click(manual(do_jog), [step], [manual_status], concurrency_limit=None, show_progress="hidden")

        open_b.click(manual(lambda u: result_text("open", u.session.world.set_gripper(True))), None,
                     [manual_status], concurrency_limit=None, show_progress="hidden")
        close_b.click(manual(lambda u: result_text("close", u.session.world.set_gripper(False))), None,
                      [manual_status], concurrency_limit=None, show_progress="hidden")
        home_b.click(manual(lambda u: result_text("home", u.session.world.home())), None,
                     [manual_status], concurrency_limit=None, show_progress="hidden")

        def do_undo(user: UserSession) -> str:
            if user.session.undo():
                return "Undone: the scene is back as it was before the last program."
            return "Nothing to undo: no program has run since the scene was reset."

        undo_b.click(manual(do_undo), None, [manual_status], concurrency_limit=None, show_progress="hidden")

        def do_reset(name: str, request: gr.Request) -> tuple[Any, ...]:
            user = app.user(request)
            try:
                with user.action():
                    user.session.reset(name or None)
                    user.ensure_streamer()
            except (Busy, ValueError) as e:
                return status_html(str(e), ok=False), gr.update()
            history = app.chat_of(request)
            history.append(chat.notice_message(f"Scene reset to {user.session.scene}: the conversation and "
                                               "undo history start over (learned skills stay)."))
            return status_html(f"Scene {user.session.scene} reset."), history

        reset_b.click(do_reset, [scene], [manual_status, chatbot], concurrency_limit=None, show_progress="hidden")

        # ---- skill library

        def lib_action(fn: Callable[..., str]) -> Callable[..., tuple[Any, ...]]:
            def handler(*args: Any) -> tuple[Any, ...]:
                try:
                    msg, ok = fn(*args), True
                except (ValueError, KeyError, LookupError) as e:
                    msg, ok = str(e), False
                html_, picks = app.library_view()
                return html_, picks, status_html(msg, ok)
            return handler

        def do_rename(old: str, new: str) -> str:
            old, new = (old or "").strip(), (new or "").strip()
            if not old:
                raise ValueError("choose a skill to rename first")
            if not new.isidentifier():
                raise ValueError(f"{new!r} is not a usable name: use letters, digits and _ (e.g. stack_cubes)")
            app.library.rename(old, new)
            return f"Renamed {old} to {new}."

        def do_describe(name: str, text: str) -> str:
            if not name:
                raise ValueError("choose a skill first")
            if not (text or "").strip():
                raise ValueError("the description is empty: say what the skill does")
            app.library.set_description(name, text.strip())
            return f"Description of {name} saved."

        def do_delete(name: str) -> str:
            if not name:
                raise ValueError("choose a skill to delete first")
            app.library.delete(name)
            return f"Deleted {name}."

        lib_outputs = [library, pick, lib_status]
        rename_b.click(lib_action(do_rename), [pick, new_name], lib_outputs, concurrency_limit=None)
        desc_b.click(lib_action(do_describe), [pick, desc], lib_outputs, concurrency_limit=None)
        delete_b.click(lib_action(do_delete), [pick], lib_outputs, concurrency_limit=None)
        refresh_b.click(lib_action(lambda: "Library reloaded."), None, lib_outputs, concurrency_limit=None)

        def on_pick(name: str) -> tuple[str, str]:
            m = app.macro(name) if name else None
            return (m.description if m else ""), (name or "")

        pick.change(on_pick, [pick], [desc, new_name], show_progress="hidden")

        # ---- settings

        def apply_settings(b: str, m: str, url: str, key: str, var: str, dry: bool,
                           request: gr.Request) -> tuple[Any, ...]:
            user = app.user(request)
            base = user.session.config
            llm = replace(base.llm, backend=b, model=(m or "").strip() or None,
                          base_url=(url or "").strip() or None,
                          api_key=(key.strip() if key and key.strip() else base.llm.api_key))
            try:
                cfg = replace(base, llm=llm, loop=replace(apply_variant(base.loop, var), dry_run=bool(dry)))
                validate_config(cfg)
                with user.action():
                    old = user.session
                    fresh = app.session_with(cfg, old)
                    user.session = fresh
            except (ConfigError, Busy) as e:
                return status_html(str(e), ok=False), gr.update(), ""
            except Exception as e:  # e.g. the local model file cannot load: the old session stays
                return status_html(f"could not switch: {type(e).__name__}: {e}", ok=False), gr.update(), ""
            return (status_html("Settings applied. " + _plain_backend(cfg)), backend_banner(cfg), "")

        apply_b.click(apply_settings, [backend, model, base_url, api_key, variant, dry_run],
                      [settings_status, banner, api_key], concurrency_limit=None)

        # ---- page load / unload

        def on_load(request: gr.Request) -> tuple[Any, ...]:
            try:
                user = app.user(request)
            except TooManySessions as e:
                return ([chat.notice_message(str(e))], gr.update(), gr.update(), gr.update(), gr.update())
            html_, picks = app.library_view()
            return (app.chat_of(request), html_, picks, backend_banner(user.session.config),
                    gr.update(value=user.session.scene))

        demo.load(on_load, None, [chatbot, library, pick, banner, scene], concurrency_limit=None)
        demo.unload(app.close)
    return demo


def _plain_backend(cfg: Config) -> str:
    if cfg.llm.backend == "offline":
        return "Running on the offline planner (no LLM)."
    return f"Programs now come from {cfg.llm.label}."


def turn_reply(res: Any, session: Any, app: App) -> dict[str, Any]:
    """The reply bubble for a finished TurnResult."""
    store = session.store
    skills = {s.name for s in store.macros()}
    learned = [m for m in (app.macro(n) for n in res.learned) if m is not None]
    error, tip = None, None
    if res.refusal:
        error, tip = f"The planner did not write a program: {res.refusal}", "rephrase the request more concretely"
    elif res.error:
        error, tip = res.error, _what_to_try(res)
    summary = res.summary if res.summary and res.summary not in (res.error, res.refusal) else None
    notes = list(getattr(res, "notes", []) or [])
    msg = chat.reply_message(summary=summary, program=res.program, skills=skills, expanded=res.expanded,
                             learned=learned, error=error, what_to_try=tip, executed=res.executed)
    if notes:
        msg["content"] += "".join(f'<div class="sc-note">{escape(n)}</div>' for n in notes)
    return msg


def _what_to_try(res: Any) -> str:
    if getattr(res, "llm_error", False):
        return "check the LLM settings (endpoint, model, key), or switch to the offline planner in Settings"
    if getattr(res, "executed", False):
        return "press “Undo last program” to put the scene back, then ask for something smaller or more precise"
    if res.attempts and res.attempts > 1:
        return "nothing was executed; name the objects (e.g. Cube1) or split the request into steps"
    return "nothing was executed; rephrase the request"


def launch(config: Config, *, host: str = "127.0.0.1", port: int = 7860, library: Any = None,
           **app_options: Any) -> None:
    if library is None:
        from ..skills.library import SkillLibrary

        library = SkillLibrary(config.db_path)
    app = App(config, library, **app_options)
    demo = build(app)
    demo.queue(default_concurrency_limit=None)
    try:
        demo.launch(server_name=host, server_port=port, css=_css(), show_error=False, quiet=True,
                    theme=gr.themes.Soft())
    finally:
        app.registry.close_all()
