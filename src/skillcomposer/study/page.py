"""The study page (`skillcomposer ui --study FILE`): participant id, then each task with the same chat and live
camera as the main page, "Done" / "Give up", a questionnaire after each condition, and a thank-you.

It reuses the main page's App (per-tab sessions, turns in worker threads, the camera stream) and swaps the tab's
Session at the start of each task. Nothing on it names the condition or the backend: no banner, no settings, no
skill library panel, so both conditions look the same.
"""

from __future__ import annotations

import logging
import os
import threading
from html import escape
from pathlib import Path
from types import SimpleNamespace
from typing import Any

os.environ.setdefault("GRADIO_ANALYTICS_ENABLED", "False")

import gradio as gr

from ..config import Config
from ..session import Session
from ..skills.library import SkillLibrary
from ..ui import stream
from ..ui.advice import view_for
from ..ui.app import DEFAULT_VIEW, App, status_html
from ..ui.page import QUICK, VIEWS, camera_stream_for, keyed, serve, session_key
from ..ui.sessions import Busy, TooManySessions
from .runner import ParticipantRun, questionnaire_items
from .store import StudyStore
from .study import LIKERT_POINTS, SUS_POINTS, Study, sus_items

log = logging.getLogger(__name__)
SUS_SCALE = ("Strongly disagree", "Disagree", "Neutral", "Agree", "Strongly agree")


def _recording_session(config: Config, library: Any, run: ParticipantRun):
    class RecordingSession(Session):
        """A Session that hands every finished turn to the study log."""

        def handle(self, prompt, on_event=None, on_step=None):
            run.prompt_sent()
            res = super().handle(prompt, on_event=on_event, on_step=on_step)
            run.record_turn(res)
            return res

    return RecordingSession(config, library)


def _memory_library():
    return SkillLibrary(None, background=True)  # as on the main page: a prompt never waits for a full search


def _library_maker(out_dir: Path):
    """One library file per participant x condition under the records folder: a resumed participant keeps the
    skills the system learned with them, and the export can show them later."""
    def make(participant: str, condition: str):
        folder = out_dir / "libraries"
        folder.mkdir(parents=True, exist_ok=True)
        return SkillLibrary(folder / f"{participant}--{condition}.db", background=True)
    return make


class StudyApp:
    """The per-tab participant runs, next to the main page's App that runs their chats and cameras."""

    def __init__(self, study: Study, store: StudyStore, app: App, make_library=None, make_session=None):
        self.study, self.store, self.app = study, store, app
        self._make_library = make_library or (lambda participant, condition: _memory_library())
        self._make_session = make_session or _recording_session  # (config, library, run) -> Session
        self._runs: dict[str, ParticipantRun] = {}
        self._lock = threading.Lock()

    def run(self, key: str) -> ParticipantRun | None:
        with self._lock:
            return self._runs.get(key)

    def begin(self, key: str, participant: str) -> ParticipantRun:
        pid = (participant or "").strip()
        with self._lock:  # a participant who reopens the page takes over from their old tab
            for k in [k for k, r in self._runs.items() if r.participant == pid and k != key]:
                del self._runs[k]
        run = ParticipantRun(self.study, self.store, pid, self.app.config,
                             lambda cfg, lib: self._make_session(cfg, lib, run), self._make_library)
        with self._lock:
            self._runs[key] = run
        self.enter_step(key)
        return run

    def enter_step(self, key: str) -> None:
        """Set the tab up for the run's current step: a task gets a fresh session in its scene."""
        run = self.run(key)
        if run is None or run.step.kind != "task":
            return
        user = self.app.user(key)
        with user.action():
            user.session = run.start_task()
            user.chat.clear()
        user.ensure_streamer()

    def finish(self, key: str, ending: str) -> None:
        run = self.run(key)
        if run is None or run.step.kind != "task":
            raise ValueError("there is no task to finish")
        user = self.app.user(key)
        with user.action():  # not while the arm is moving
            run.finish_task(ending)
        self.enter_step(key)

    def answer(self, key: str, answers: dict[str, Any]) -> None:
        run = self.run(key)
        if run is None or run.step.kind != "questionnaire":
            raise ValueError("there is no questionnaire to answer")
        run.submit_answers(answers)
        self.enter_step(key)

    def close(self, key: str) -> None:
        with self._lock:
            self._runs.pop(key, None)
        self.app.close(key)


def build(sapp: StudyApp) -> gr.Blocks:
    """The study page: a welcome, the task view, the questionnaire and the end, one visible at a time."""
    with gr.Blocks(title="SkillComposer study") as demo:
        ui = SimpleNamespace()
        gr.HTML('<div class="sc-title">SkillComposer <span>user study</span></div>')
        with gr.Column(visible=True, elem_id="sc-study-welcome") as ui.id_col:
            gr.HTML("<p>Welcome. Enter the participant id the researcher gave you, then press Start.</p>")
            ui.pid = gr.Textbox(label="Participant id", placeholder="e.g. P01", elem_id="sc-study-pid")
            ui.start_b = gr.Button("Start", variant="primary", elem_id="sc-study-start")
        with gr.Column(visible=False, elem_id="sc-study-task") as ui.task_col:
            _task_view(ui)
        with gr.Column(visible=False, elem_id="sc-study-questionnaire") as ui.q_col:
            _questionnaire(ui, sapp.study)
        with gr.Column(visible=False, elem_id="sc-study-end") as ui.end_col:
            gr.HTML("<h2>Thank you!</h2><p>You have finished the study. Please tell the researcher.</p>")
        ui.status = gr.HTML("", elem_id="sc-study-status")
        _wire_steps(sapp, ui)
        _wire_task(demo, sapp, ui)
    return demo


def _task_view(ui: SimpleNamespace) -> None:
    ui.header = gr.HTML("", elem_id="sc-study-header")
    ui.instruction = gr.HTML("", elem_id="sc-study-instruction")
    with gr.Row(equal_height=False):
        with gr.Column(scale=5, min_width=660):
            ui.camera = gr.HTML(stream.PLACEHOLDER, html_template=stream.TEMPLATE,
                                js_on_load=stream.camera_js(), elem_id="sc-camera", padding=False)
            ui.view_pick = gr.Radio(list(VIEWS), value=DEFAULT_VIEW, label="Camera view", elem_id="sc-view")
        with gr.Column(scale=4, min_width=420):
            ui.chatbot = gr.Chatbot(value=[], height=420, elem_id="sc-chat", show_label=False,
                                    render_markdown=False, feedback_options=None, buttons=["copy"],
                                    placeholder="Tell the robot what to do.")
            with gr.Row():
                ui.prompt = gr.Textbox(show_label=False, scale=5, elem_id="sc-prompt", max_lines=4,
                                       placeholder="Tell the robot what to do")
                ui.send = gr.Button("Send", variant="primary", scale=1, elem_id="sc-send")
            with gr.Row():
                ui.done_b = gr.Button("Done: the task is complete", variant="primary", elem_id="sc-study-done")
                ui.giveup_b = gr.Button("Give up on this task", variant="stop", elem_id="sc-study-giveup")


def _questionnaire(ui: SimpleNamespace, study: Study) -> None:
    ui.q_header = gr.HTML("", elem_id="sc-study-qheader")
    ui.radios = []
    if study.sus:
        gr.HTML("<p>How much do you agree with each statement about the system you just used?</p>")
        for i, text in enumerate(sus_items(), start=1):
            ui.radios.append(gr.Radio([(f"{n} {SUS_SCALE[n - 1]}", n) for n in range(1, SUS_POINTS + 1)],
                                      label=f"{i}. {text}", elem_id=f"sc-q-sus{i}"))
    for item in study.likert:
        choices = [(str(n), n) for n in range(1, LIKERT_POINTS + 1)]
        ui.radios.append(gr.Radio(choices, label=item.text, info=f"1 = {item.low} · {LIKERT_POINTS} = "
                                  f"{item.high}", elem_id=f"sc-q-{item.id}"))
    ui.submit_b = gr.Button("Submit answers", variant="primary", elem_id="sc-study-submit")


def _step_view(sapp: StudyApp, ui: SimpleNamespace, key: str, note: str = "", ok: bool = True) -> list[Any]:
    """Updates for every output of a step change: which column shows, its texts, cleared answers, the status."""
    run = sapp.run(key)
    kind = "welcome" if run is None else run.step.kind
    out: list[Any] = [gr.update(visible=kind == "welcome"), gr.update(visible=kind == "task"),
                      gr.update(visible=kind == "questionnaire"), gr.update(visible=kind == "end")]
    if kind == "task":
        # A task starts with the camera in its scene's home view (the streamer's), so the radio says that view.
        out += [f'<div class="sc-h">{escape(run.condition_label())} · {escape(run.progress())}</div>',
                f'<div class="sc-instruction"><b>Your task:</b> {escape(run.step.task.instruction)}</div>',
                sapp.app.chat_of(key), gr.update(), gr.update(value=view_for(run.step.task.scene))]
    elif kind == "questionnaire":
        title = (f'<div class="sc-h">{escape(run.condition_label())} · {escape(run.progress())}: '
                 'questions about the system you just used</div>')
        out += [gr.update(), gr.update(), gr.update(), title, gr.update()]
    else:
        out += [gr.update()] * 5
    out += [gr.update(value=None) if kind == "questionnaire" else gr.update() for _ in ui.radios]
    return [*out, status_html(note, ok) if note else ""]


def _wire_steps(sapp: StudyApp, ui: SimpleNamespace) -> None:
    """Start, Done, Give up and Submit: each moves the tab's run on a step and redraws the whole view."""
    outputs = [ui.id_col, ui.task_col, ui.q_col, ui.end_col, ui.header, ui.instruction, ui.chatbot, ui.q_header,
               ui.view_pick, *ui.radios, ui.status]

    def guarded(fn):
        def handler(*args: Any):
            *inputs, request = args
            key = session_key(request)
            try:
                note = fn(key, *inputs) or ""
                return _step_view(sapp, ui, key, note)
            except (ValueError, Busy, TooManySessions) as e:
                return _step_view(sapp, ui, key, str(e), ok=False)
        return handler

    def on_start(key: str, participant: str) -> str:
        sapp.begin(key, participant)
        return ""

    def on_submit_q(key: str, *values: Any) -> str:
        sapp.answer(key, dict(zip(questionnaire_items(sapp.study), values)))
        return "Thank you, answers saved."

    def start_handler(participant, request: gr.Request):
        return guarded(on_start)(participant, request)

    def done_handler(request: gr.Request):
        return guarded(lambda k: sapp.finish(k, "done"))(request)

    def giveup_handler(request: gr.Request):
        return guarded(lambda k: sapp.finish(k, "gave_up"))(request)

    ui.start_b.click(start_handler, [ui.pid], outputs, **QUICK)
    ui.pid.submit(start_handler, [ui.pid], outputs, **QUICK)
    ui.done_b.click(done_handler, None, outputs, **QUICK)
    ui.giveup_b.click(giveup_handler, None, outputs, **QUICK)

    # Gradio puts gr.Request at the annotated parameter's position among the inputs, hence request first.
    def q_handler(request: gr.Request, *values: Any):
        return guarded(on_submit_q)(*values, request)

    ui.submit_b.click(q_handler, ui.radios, outputs, **QUICK)


def _wire_task(demo: gr.Blocks, sapp: StudyApp, ui: SimpleNamespace) -> None:
    """The chat (only during a task), the camera stream and view, and closing the tab's run on unload."""
    app = sapp.app

    def on_send(text: str, request: gr.Request):
        key = session_key(request)
        if sapp.run(key) is None or sapp.run(key).step.kind != "task":
            yield gr.update(), gr.update()
            return
        box: Any = ""
        for history, _lib in app.turn(key, text):
            yield history, box
            box = gr.update()

    for trigger in (ui.prompt.submit, ui.send.click):
        trigger(on_send, [ui.prompt], [ui.chatbot, ui.prompt], **QUICK)

    demo.load(camera_stream_for(app), None, ui.camera, **QUICK)
    ui.view_pick.input(keyed(lambda k, name: app.camera(k, "view", name), 1), [ui.view_pick], None, **QUICK)

    def on_unload(request: gr.Request):
        sapp.close(session_key(request))

    demo.unload(on_unload)


def launch_study(config: Config, study: Study, out_dir: str | Path, *, host: str = "127.0.0.1", port: int = 7860,
                 auth: tuple[str, str] | None = None, **app_options: Any) -> None:
    store = StudyStore(Path(out_dir) / "study.db")
    scene = study.practice.scene if study.practice is not None else study.tasks[0].scene
    from dataclasses import replace

    app = App(replace(config, scene=scene, db_path=None), _memory_library(), **app_options)
    demo = build(StudyApp(study, store, app, _library_maker(Path(out_dir))))
    try:
        serve(demo, app, host=host, port=port, auth=auth, sign_in="SkillComposer study: sign in")
    finally:
        store.close()
