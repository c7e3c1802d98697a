"""The page layout and its wiring to `App` (Gradio Blocks). Handlers here only translate between Gradio and App.

Every listener has concurrency_limit=None: Gradio's default of one run per listener across *all* tabs would make
one tab's long program hold up every other tab's prompt. Each tab is still one action at a time (App refuses a
second), and the camera stream is an async generator, so it holds no worker thread.
"""

from __future__ import annotations

import asyncio
import logging
import os
from importlib import resources
from types import SimpleNamespace
from typing import Any

os.environ.setdefault("GRADIO_ANALYTICS_ENABLED", "False")  # before gradio is imported: no phoning home

import gradio as gr

from ..config import BACKENDS, SCENES, VARIANTS, Config
from ..skills.library import SkillLibrary
from . import advice, library_panel, stream
from .app import DEFAULT_STEP, STEP_CHOICES, App, LibraryView, backend_banner, status_html
from .camera_route import add_camera_route
from .sessions import TooManySessions

log = logging.getLogger(__name__)

ORBIT_DEG = 15.0
ZOOM = 1.25
VIEWS = ("front", "user", "top", "side")
JOGS = (("x −", (-1, 0, 0)), ("x +", (1, 0, 0)), ("y − (toward me)", (0, -1, 0)), ("y + (away)", (0, 1, 0)),
        ("z −", (0, 0, -1)), ("z +", (0, 0, 1)))
QUICK = {"concurrency_limit": None, "show_progress": "hidden"}


def css() -> str:
    return resources.files("skillcomposer.ui").joinpath("assets/style.css").read_text(encoding="utf-8")


def camera_stream_for(app: App):
    """The page-load generator that streams a tab's camera as data URIs (shared with the study page)."""

    async def camera_stream(request: gr.Request):
        key = session_key(request)
        try:
            await asyncio.to_thread(app.start_camera, key)
            user = await asyncio.to_thread(app.user, key)
        except TooManySessions as e:
            yield stream.message_uri(str(e))
            return
        except Exception as e:  # no GL backend, a broken scene: say so where the picture would be
            log.exception("camera could not start")
            yield stream.message_uri(f"The camera could not start: {e}")
            return
        # First the tab's direct-stream link (camera.js opens it), then data URIs for as long as it is not read.
        yield stream.link_uri(app.stream_links.issue(key))
        async for uri in stream.frames(lambda: None if app.stream_links.is_read(key) else user.streamer,
                                       lambda: not user.closed):
            yield uri

    return camera_stream


def session_key(request: gr.Request | None) -> str:
    key = getattr(request, "session_hash", None)
    if not key:
        raise gr.Error("this request has no browser session; reload the page")
    return key


def keyed(fn, n_inputs: int = 0):
    """A handler Gradio can call: `fn(session_key, *inputs)`. Gradio injects gr.Request by annotation, which a
    lambda cannot carry, hence the explicit signatures."""
    if n_inputs == 0:
        def handler(request: gr.Request):
            return fn(session_key(request))
    elif n_inputs == 1:
        def handler(a, request: gr.Request):
            return fn(session_key(request), a)
    else:
        raise ValueError("keyed() supports 0 or 1 inputs")
    return handler


def _library_updates(view: LibraryView, keep: str | None = None) -> tuple[str, Any]:
    value = keep if keep in view.names else (view.names[0] if view.names else None)
    return view.html, gr.update(choices=view.names, value=value)


def build(app: App) -> gr.Blocks:
    """The main page: camera and manual control on the left, chat, skill library and settings on the right."""
    with gr.Blocks(title="SkillComposer") as demo:
        ui = SimpleNamespace()
        with gr.Row(elem_classes="sc-top"):
            gr.HTML('<div class="sc-title">SkillComposer <span>plain-language robot programming</span></div>')
            ui.banner = gr.HTML(backend_banner(app.config), elem_id="sc-banner")
        with gr.Row(equal_height=False):
            with gr.Column(scale=5, min_width=660):
                _camera_controls(ui, app.config.scene)
                _manual_controls(ui, app.config)
            with gr.Column(scale=4, min_width=420):
                _chat_box(ui, app.config.scene)
                with gr.Tabs():
                    with gr.Tab("Skill library", elem_id="sc-tab-library"):
                        _library_panel(ui)
                    with gr.Tab("Settings", elem_id="sc-tab-settings"):
                        _settings_panel(ui, app.config)
        _wire_camera(demo, app, ui)
        _wire_chat(app, ui)
        _wire_manual(app, ui)
        _wire_library(app, ui)
        _wire_settings(app, ui)
        _wire_load(demo, app, ui)
    return demo


# ---- the page's parts: each puts its components on `ui` for the wiring below


def _camera_controls(ui: SimpleNamespace, scene: str) -> None:
    ui.camera = gr.HTML(stream.PLACEHOLDER, html_template=stream.TEMPLATE, js_on_load=stream.camera_js(),
                        elem_id="sc-camera", padding=False)
    with gr.Row(elem_classes="sc-camctl"):
        ui.cam_buttons = [
            (gr.Button("⟲ orbit left", size="sm", elem_id="sc-orbit-left"), ("orbit", -ORBIT_DEG, 0.0)),
            (gr.Button("orbit right ⟳", size="sm", elem_id="sc-orbit-right"), ("orbit", ORBIT_DEG, 0.0)),
            (gr.Button("▲ higher", size="sm"), ("orbit", 0.0, -ORBIT_DEG)),
            (gr.Button("▼ lower", size="sm"), ("orbit", 0.0, ORBIT_DEG)),
            (gr.Button("+ zoom in", size="sm", elem_id="sc-zoom-in"), ("zoom", ZOOM)),
            (gr.Button("− zoom out", size="sm"), ("zoom", 1.0 / ZOOM)),
        ]
    with gr.Row(elem_classes="sc-camctl"):
        ui.view = gr.Radio(list(VIEWS), value=advice.view_for(scene), label="Preset view", scale=3,
                           elem_id="sc-view")
        view_reset = gr.Button("Reset view", size="sm", scale=1, elem_id="sc-view-reset")
        ui.cam_buttons.append((view_reset, ("reset",)))


def _manual_controls(ui: SimpleNamespace, cfg: Config) -> None:
    with gr.Column(variant="panel", elem_classes="sc-manual"):
        gr.HTML('<div class="sc-h">Manual control <span>x: your right · y: away from you · z: up</span></div>')
        ui.step = gr.Radio(list(STEP_CHOICES), value=DEFAULT_STEP, label="Step", elem_id="sc-step")
        with gr.Row():
            ui.jogs = [(gr.Button(label, size="sm", elem_classes="sc-jog"), d) for label, d in JOGS]
        with gr.Row():
            ui.open_b = gr.Button("Open gripper", size="sm", elem_id="sc-open")
            ui.close_b = gr.Button("Close gripper", size="sm", elem_id="sc-close")
            ui.home_b = gr.Button("Home", size="sm", elem_id="sc-home")
        with gr.Row():
            scenes = list(SCENES) + ([cfg.scene] if cfg.scene not in SCENES else [])  # a --scene FILE.yaml
            ui.scene = gr.Dropdown(scenes, value=cfg.scene, label="Scene", scale=2, elem_id="sc-scene")
            ui.reset_b = gr.Button("Reset scene", size="sm", scale=1, elem_id="sc-reset")
            ui.undo_b = gr.Button("Undo last program", size="sm", scale=1, elem_id="sc-undo")
        ui.manual_status = gr.HTML("", elem_id="sc-manual-status")


def _chat_box(ui: SimpleNamespace, scene: str) -> None:
    ui.chatbot = gr.Chatbot(value=[], height=470, elem_id="sc-chat", show_label=False, render_markdown=False,
                            feedback_options=None, buttons=["copy"],
                            placeholder="Tell the robot what to do in plain words; the “Try” row below has "
                                        "requests for this scene.")
    with gr.Row():
        ui.prompt = gr.Textbox(placeholder=_hint(scene), show_label=False, scale=5, elem_id="sc-prompt",
                               max_lines=4)
        ui.send = gr.Button("Send", variant="primary", scale=1, elem_id="sc-send")
    # A Dataset, not gr.Examples: its samples follow the tab's scene (Feeding has no cubes to stack).
    ui.examples = gr.Dataset(components=[ui.prompt], samples=_samples(scene), label="Try", elem_id="sc-try",
                             visible=bool(_samples(scene)))  # a scene file of one's own comes with none


def _samples(scene: str) -> list[list[str]]:
    return [[e] for e in advice.examples(scene)]


def _hint(scene: str) -> str:
    first = advice.examples(scene)[:1]
    return f"e.g. {first[0]}" if first else "Tell the robot what to do"


def _scene_examples(scene: str) -> tuple[Any, Any, Any]:
    """Updates for the Try row, the prompt's hint and the preset view once a tab shows `scene`."""
    samples = _samples(scene)
    return (gr.Dataset(samples=samples, visible=bool(samples)), gr.update(placeholder=_hint(scene)),
            gr.update(value=advice.view_for(scene)))


def _library_panel(ui: SimpleNamespace) -> None:
    ui.library = gr.HTML(library_panel.library_html([], {}), elem_id="sc-library")
    with gr.Row():
        ui.pick = gr.Dropdown([], label="Skill", scale=2, elem_id="sc-pick")
        ui.refresh_b = gr.Button("Refresh", size="sm", scale=1, elem_id="sc-lib-refresh")
    with gr.Row():
        ui.new_name = gr.Textbox(label="Name", scale=2, elem_id="sc-newname")
        ui.rename_b = gr.Button("Rename", size="sm", scale=1, elem_id="sc-rename")
    ui.desc = gr.Textbox(label="Description", lines=2, elem_id="sc-desc")
    with gr.Row():
        ui.desc_b = gr.Button("Save description", size="sm", elem_id="sc-save-desc")
        ui.delete_b = gr.Button("Delete skill", size="sm", variant="stop", elem_id="sc-delete")
    with gr.Row():
        ui.export_b = gr.Button("Export skills", size="sm", elem_id="sc-export")
        ui.import_b = gr.UploadButton("Import skills…", file_types=[".json"], size="sm", elem_id="sc-import")
    ui.export_file = gr.File(label="Exported skills", visible=False, interactive=False, elem_id="sc-export-file")
    ui.lib_status = gr.HTML("", elem_id="sc-lib-status")


def _settings_panel(ui: SimpleNamespace, cfg: Config) -> None:
    llm = cfg.llm
    ui.backend = gr.Dropdown(list(BACKENDS), value=llm.backend, label="LLM backend",
                             info="offline = the built-in planner, no model")
    ui.model = gr.Textbox(value=llm.model or "", label="Model", placeholder="e.g. gpt-4o-mini")
    ui.base_url = gr.Textbox(value=llm.base_url or "", label="Base URL", placeholder="e.g. http://127.0.0.1:8080/v1")
    ui.api_key = gr.Textbox(value="", type="password", label="API key",
                            placeholder=("set (hidden); type to replace" if llm.api_key
                                         else "not needed for a local server"))
    ui.variant = gr.Dropdown(list(VARIANTS), value=cfg.loop.variant, label="Variant",
                             info="coder · coder+eval · coder+stitch · full (the paper's systems)")
    ui.dry_run = gr.Checkbox(value=cfg.loop.dry_run, label="Dry run in a copy of the world first")
    ui.apply_b = gr.Button("Apply settings", variant="primary", size="sm", elem_id="sc-apply")
    ui.settings_status = gr.HTML("", elem_id="sc-settings-status")


# ---- the wiring


def _wire_camera(demo: gr.Blocks, app: App, ui: SimpleNamespace) -> None:
    demo.load(camera_stream_for(app), None, ui.camera, **QUICK)
    for btn, (op, *args) in ui.cam_buttons:
        btn.click(keyed(lambda k, _op=op, _args=tuple(args): app.camera(k, _op, *_args)), None, None, **QUICK)
    ui.view.input(keyed(lambda k, name: app.camera(k, "view", name), 1), [ui.view], None, **QUICK)


def _wire_chat(app: App, ui: SimpleNamespace) -> None:
    def on_submit(text: str, keep: str | None, request: gr.Request):
        # Clear the box once: later updates must not wipe what the user types while the arm moves.
        box: Any = ""
        status: Any = ""  # an old "Undone" or jog line would read as news about this turn
        for history, lib in app.turn(session_key(request), text):
            if lib is None:
                yield history, box, gr.update(), gr.update(), status
            else:
                yield (history, box, *_library_updates(lib, keep), status)
            box = status = gr.update()

    for trigger in (ui.prompt.submit, ui.send.click):
        trigger(on_submit, [ui.prompt, ui.pick], [ui.chatbot, ui.prompt, ui.library, ui.pick, ui.manual_status],
                **QUICK)
    ui.examples.click(lambda sample: sample[0] if sample else "", [ui.examples], [ui.prompt], **QUICK)


def _wire_manual(app: App, ui: SimpleNamespace) -> None:
    status = [ui.manual_status]
    for btn, d in ui.jogs:
        btn.click(keyed(lambda k, s, _d=d: app.jog(k, _d, s), 1), [ui.step], status, **QUICK)
    ui.open_b.click(keyed(lambda k: app.grip(k, True)), None, status, **QUICK)
    ui.close_b.click(keyed(lambda k: app.grip(k, False)), None, status, **QUICK)
    ui.home_b.click(keyed(app.home), None, status, **QUICK)
    ui.undo_b.click(keyed(app.undo), None, status, **QUICK)
    def reset(key: str, scene: str | None):
        status_, history = app.reset(key, scene)
        return (status_, history, *_scene_examples(app.user(key).session.scene))

    outputs = [ui.manual_status, ui.chatbot, ui.examples, ui.prompt, ui.view]
    ui.reset_b.click(keyed(reset, 1), [ui.scene], outputs, **QUICK)
    ui.scene.input(keyed(reset, 1), [ui.scene], outputs, **QUICK)  # choosing a scene opens it


def _wire_library(app: App, ui: SimpleNamespace) -> None:
    def lib_action(fn):
        def handler(*args: Any):
            keep = args[0] if args else None
            try:
                msg, ok = fn(*args), True
            except (ValueError, KeyError, LookupError) as e:
                msg, ok = str(e), False
            view_ = app.library_view()
            if ok and fn is app.rename:
                keep = (args[1] or "").strip()
            return (*_library_updates(view_, keep), status_html(msg, ok))
        return handler

    outputs = [ui.library, ui.pick, ui.lib_status]
    ui.rename_b.click(lib_action(app.rename), [ui.pick, ui.new_name], outputs, **QUICK)
    ui.desc_b.click(lib_action(app.describe), [ui.pick, ui.desc], outputs, **QUICK)
    ui.delete_b.click(lib_action(app.delete), [ui.pick], outputs, **QUICK)
    ui.refresh_b.click(lib_action(lambda keep: "Library reloaded."), [ui.pick], outputs, **QUICK)

    def on_pick(name: str | None):
        m = app.macro(name) if name else None
        return (m.description if m else ""), (name or "")

    ui.pick.change(on_pick, [ui.pick], [ui.desc, ui.new_name], **QUICK)

    def on_export():
        try:
            path, msg = app.export_skills()
        except (ValueError, OSError) as e:
            return gr.update(visible=False), status_html(f"could not export: {e}", ok=False)
        return gr.update(value=path, visible=True), status_html(msg)

    ui.export_b.click(on_export, None, [ui.export_file, ui.lib_status], **QUICK)
    upload = lib_action(lambda keep, f: app.import_skills(getattr(f, "name", f)))
    ui.import_b.upload(upload, [ui.pick, ui.import_b], outputs, **QUICK)


def _wire_settings(app: App, ui: SimpleNamespace) -> None:
    def on_apply(b, m, url, key, var, dry, request: gr.Request):
        status, new_banner = app.apply_settings(session_key(request), b, m, url, key, var, dry)
        return status, (new_banner if new_banner is not None else gr.update()), ""

    ui.apply_b.click(on_apply, [ui.backend, ui.model, ui.base_url, ui.api_key, ui.variant, ui.dry_run],
                     [ui.settings_status, ui.banner, ui.api_key], **QUICK)


def _wire_load(demo: gr.Blocks, app: App, ui: SimpleNamespace) -> None:
    def on_load(request: gr.Request):
        key = session_key(request)
        try:
            user = app.user(key)
        except TooManySessions as e:
            return ([{"role": "assistant", "content": status_html(str(e), ok=False)}], gr.update(),
                    gr.update(), gr.update(), gr.update(), gr.update(), gr.update(), gr.update())
        return (app.chat_of(key), *_library_updates(app.library_view()), backend_banner(user.session.config),
                gr.update(value=user.session.scene), *_scene_examples(user.session.scene))

    demo.load(on_load, None, [ui.chatbot, ui.library, ui.pick, ui.banner, ui.scene, ui.examples, ui.prompt,
                              ui.view], **QUICK)
    demo.unload(keyed(app.close))


def launch(config: Config, *, host: str = "127.0.0.1", port: int = 7860, library: Any = None,
           auth: tuple[str, str] | None = None, **app_options: Any) -> None:
    if library is None:
        library = SkillLibrary(config.db_path, background=True)  # a prompt never waits for a full search
    app = App(config, library, **app_options)
    serve(build(app), app, host=host, port=port, auth=auth, sign_in="SkillComposer: sign in")


def serve(demo: gr.Blocks, app: App, *, host: str, port: int, auth: tuple[str, str] | None, sign_in: str) -> None:
    """Serve a built page until it stops, then close every tab's world (shared with the study page)."""
    demo.queue(default_concurrency_limit=None)
    try:
        demo.launch(server_name=host, server_port=port, css=css(), theme=gr.themes.Soft(), quiet=True,
                    show_error=False, auth=auth, auth_message=sign_in if auth else None, prevent_thread_lock=True)
        add_camera_route(demo.server_app, app)
        demo.block_thread()
    finally:
        app.registry.close_all()
