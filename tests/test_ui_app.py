import copy
import threading

import pytest
from ui_fakes import FakeLibrary, FakeSession, FakeStreamer, fake_macro

from skillcomposer.config import Config, LLMSettings
from skillcomposer.ui.app import App, backend_banner


def make_app(**kw):
    lib = FakeLibrary()
    made = []

    def make_session(cfg, world):
        s = FakeSession(cfg, lib, world=world)
        made.append(s)
        return s

    app = App(Config(), lib, make_session=make_session, make_streamer=FakeStreamer, **kw)
    return app, lib, made


def run_turn(app, key, text):
    """Every yield as the page would show it then (the generator keeps updating one history list)."""
    return [(copy.deepcopy(h), lib) for h, lib in app.turn(key, text)]


def test_turn_streams_stages_then_calls_and_learns_on_second_prompt():
    app, _, _ = make_app()
    out = run_turn(app, "k", "Stack all the cubes")
    titles = [h[1].get("metadata", {}).get("title", "") for h, _ in out[:-1] if len(h) > 1]
    assert any("writing the program (try 1 of 5)" in t for t in titles)
    assert any("executing" in t for t in titles)
    history, lib_view = out[-1]
    reply = history[-1]["content"]
    assert "grasp_object(name=&#x27;Cube2&#x27;)" in reply and "I stacked Cube2" in reply
    assert lib_view is not None and lib_view.names == []
    history, lib_view = run_turn(app, "k", "Stack the cubes again")[-1]
    assert "New skill learned" in history[-1]["content"] and lib_view.names == ["stack_on"]
    assert "sc-new" in lib_view.html
    history, _ = run_turn(app, "k", "and once more")[-1]
    assert "★ skill" in history[-1]["content"]


def test_empty_prompt_does_nothing():
    app, _, _ = make_app()
    (history, lib), = run_turn(app, "k", "   ")
    assert history == [] and lib is None


def test_failed_turn_says_what_to_try():
    app, _, _ = make_app()
    history, _ = run_turn(app, "k", "please fail")[-1]
    assert "Something went wrong" in history[-1]["content"] and "What to try" in history[-1]["content"]


def test_a_question_back_asks_for_an_answer():
    app, _, _ = make_app()
    history, _ = run_turn(app, "k", "move which one")[-1]
    assert "Which cube do you mean?" in history[-1]["content"] and "answer the question" in history[-1]["content"]


def test_second_prompt_while_busy_is_refused_and_first_finishes():
    app, _, _ = make_app()
    user = app.user("k")
    gate = threading.Event()
    user.session.gate = gate
    gen = app.turn("k", "Stack all the cubes")
    history, _ = next(gen)
    while "executing" not in history[-1]["metadata"]["title"]:
        history, _ = next(gen)
    busy, _ = run_turn(app, "k", "another")[-1]
    assert "still busy" in busy[-1]["content"]
    assert "still busy" in app.jog("k", (1, 0, 0), "1 cm")
    gate.set()
    last = list(gen)[-1][0]
    assert "I stacked" in last[-1]["content"]


def test_tabs_have_separate_worlds_and_chats():
    app, _, _ = make_app()
    run_turn(app, "a", "Stack all the cubes")
    assert app.user("a").session.world is not app.user("b").session.world
    assert app.chat_of("b") == [] and app.chat_of("a")
    assert app.user("b").session.world.cubes["Cube2"] == [0.1, 0.3, 0.8]


def test_undo_restores_and_says_when_there_is_nothing():
    app, _, _ = make_app()
    assert "Nothing to undo" in app.undo("k")
    before = app.user("k").session.world.snapshot()
    run_turn(app, "k", "Stack all the cubes")
    assert app.user("k").session.world.snapshot() != before
    assert "Undone" in app.undo("k")
    assert app.user("k").session.world.snapshot() == before


def test_manual_control():
    app, _, _ = make_app()
    w = app.user("k").session.world
    assert "done" in app.jog("k", (0, 0, 1), "10 cm") and w.gripper[2] == pytest.approx(1.1)
    assert "unknown step" in app.jog("k", (0, 0, 1), "bogus")
    app.grip("k", False)
    assert w.open is False
    app.home("k")
    assert w.gripper == [0.0, 0.3, 1.0]
    for _ in range(10):
        msg = app.jog("k", (0, 0, 1), "10 cm")
    assert "unreachable" in msg and "sc-bad" in msg


def test_reset_to_another_scene_moves_the_camera_and_notes_it():
    app, _, _ = make_app()
    s = app.start_camera("k")
    status, history = app.reset("k", "feeding")
    assert "feeding" in status and "start over" in history[-1]["content"]
    assert s.world.scene == "feeding"
    status, _ = app.reset("k", "mars")
    assert "sc-bad" in status and "mars" in status


def test_camera_operations_reach_the_streamer():
    app, _, _ = make_app()
    s = app.start_camera("k")
    app.camera("k", "orbit", 15.0, 0.0)
    app.camera("k", "zoom", 1.25)
    app.camera("k", "view", "top")
    app.camera("k", "reset")
    assert s.ops == [("orbit", 15.0, 0.0), ("zoom", 1.25), ("set", "top"), ("reset",)]
    with pytest.raises(ValueError):
        app.camera("k", "spin")


def test_library_edits_and_messages():
    app, lib, _ = make_app()
    lib.add(fake_macro())
    with pytest.raises(ValueError, match="usable name"):
        app.rename("stack_on", "has space")
    assert "Renamed" in app.rename("stack_on", "put_on")
    assert app.library_view().names == ["put_on"]
    with pytest.raises(ValueError, match="empty"):
        app.describe("put_on", "  ")
    app.describe("put_on", "Places one thing on another.")
    assert app.macro("put_on").description == "Places one thing on another."
    app.delete("put_on")
    assert app.library_view().names == []
    with pytest.raises(ValueError):
        app.delete("")


def test_settings_switch_keeps_world_and_never_echoes_the_key():
    app, _, _ = make_app()
    world = app.user("k").session.world
    status, banner = app.apply_settings("k", "openai", "gpt-x", "http://127.0.0.1:9/v1", "sk-secret-123",
                                        "coder+eval", False)
    assert "Settings applied" in status and "sk-secret" not in status + banner
    assert "API key set (hidden)" in banner and "dry run off" in banner
    s = app.user("k").session
    assert s.world is world and s.config.llm.api_key == "sk-secret-123" and s.config.loop.learning is False
    status, banner = app.apply_settings("k", "openai", "", "not-a-url", "", "full", True)
    assert banner is None and "http://" in status and app.user("k").session is s
    status, banner = app.apply_settings("k", "offline", "", "", "", "full", True)
    assert "offline planner" in status and "offline planner" in banner


def test_banner_says_offline_plainly():
    assert "offline planner" in backend_banner(Config())
    b = backend_banner(Config(llm=LLMSettings(backend="openai", model="m", api_key="sk-zzz")))
    assert "sk-zzz" not in b and "hidden" in b


def test_close_frees_the_tab():
    app, _, _ = make_app()
    s = app.start_camera("k")
    app.close("k")
    assert s.closed and len(app.registry) == 0


# ---- replies that ran nothing: a question back or a refusal is not "something went wrong", and what to try names
# this scene's objects


def _reply_for(res, objects=None):
    app, _, made = make_app()
    app.user("k")
    session = made[-1]
    if objects is not None:
        session.world.cubes = {name: [0.0, 0.3, 0.8] for name in objects}
    return app.turn_reply(res, session)["content"]


def test_a_planner_question_with_a_trailer_is_headed_as_a_question():
    from skillcomposer.session import TurnResult

    text = ("Which banana do you mean: Banana2 or Banana1? (I understood: put the banana on the plate.) "
            "Nothing was run.")
    reply = _reply_for(TurnResult("put the banana on the plate", False, 1, refusal=text, summary=text))
    assert "A question first:" in reply and "answer the question" in reply
    assert "Something went wrong" not in reply


def test_a_refusal_suggests_this_scenes_objects_and_the_undo_button():
    from skillcomposer.session import TurnResult

    text = "I don't understand 'undo' in 'undo that'. Nothing was run."
    reply = _reply_for(TurnResult("undo that", False, 1, refusal=text, summary=text),
                       objects=["Plate", "Strawberry1", "Knife"])
    assert "Not done." in reply and "Something went wrong" not in reply
    assert "pick up the Plate" in reply and "Strawberry1" in reply and "Cube1" not in reply
    assert "Undo last program" in reply


def test_a_question_to_the_robot_is_told_the_objects_instead():
    from skillcomposer.session import TurnResult

    text = "I couldn't find what to do in 'what is on the table' (no action word I know). Nothing was run."
    reply = _reply_for(TurnResult("what is on the table?", False, 1, refusal=text, summary=text),
                       objects=["Apple", "Can"])
    assert "does not answer questions" in reply and "The objects here: Apple, Can." in reply
    assert "A question first:" not in reply  # the refusal itself asks nothing back


def test_a_rename_says_which_rule_the_new_name_breaks():
    app, lib, _ = make_app()
    lib.add(fake_macro())
    with pytest.raises(ValueError, match="at most 64"):
        app.rename("stack_on", "a" * 100)
    with pytest.raises(ValueError, match="lower-case"):
        app.rename("stack_on", "StackOn")
    assert [m.name for m in lib.macros()] == ["stack_on"]


def test_settings_without_an_endpoint_say_what_to_fill_in_on_the_page():
    app, _, _ = make_app()
    s = app.user("k").session
    status, banner = app.apply_settings("k", "openai", "gpt-4o", "", "", "full", True)
    assert banner is None and app.user("k").session is s
    assert "Base URL" in status and "API key" in status
    assert "SKILLCOMPOSER_" not in status and "--llm" not in status  # neither can be typed into the page


# ---- export and import from the page, with the real SQLite library


def _real_library_with_a_skill():
    from skillcomposer.program.model import Call
    from skillcomposer.skills.library import SkillLibrary

    lib = SkillLibrary(None)
    for a, b in (("Cube3", "Cube1"), ("Apple", "Cube2"), ("Orange", "Cube1")):
        lib.add_accepted(f"put {a} on {b}", [Call("grasp_object", {"name": a}), Call("move_to_object", {"name": b}),
                                             Call("release_object", {})], "objects")
    lib.relearn()
    assert lib.macros()
    return lib


def _app_on(lib):
    return App(Config(), lib, make_session=lambda c, w: FakeSession(c, lib, world=w), make_streamer=FakeStreamer)


def test_skills_export_from_the_page_and_import_into_another_library():
    from skillcomposer.skills.library import SkillLibrary

    source = _real_library_with_a_skill()
    path, msg = _app_on(source).export_skills()
    assert "Exported 1 skill" in msg and path.endswith("skills.json")
    target = SkillLibrary(None)
    with pytest.raises(ValueError, match="no skills to export yet"):
        _app_on(target).export_skills()
    msg = _app_on(target).import_skills(path)
    assert "Imported 1 skill from skills.json" in msg
    assert [m.name for m in target.macros()] == [m.name for m in source.macros()]


@pytest.mark.parametrize("content, words", [
    (b"\x89PNG\r\n\x1a\n\x00garbage", "not JSON"),
    (b'{"format": "something-else", "macros": []}', ""),
    (b'[1, 2, 3]', ""),
])
def test_a_malformed_import_changes_nothing_and_names_the_file_not_the_upload_path(tmp_path, content, words):
    lib = _real_library_with_a_skill()
    before = [(m.name, m.description) for m in lib.macros()]
    upload = tmp_path / "gradio-upload-3f2a" / "my skills.json"
    upload.parent.mkdir()
    upload.write_bytes(content)
    with pytest.raises(ValueError) as e:
        _app_on(lib).import_skills(str(upload))
    text = str(e.value)
    assert text.startswith("nothing imported:") and words in text
    assert str(upload.parent) not in text
    assert [(m.name, m.description) for m in lib.macros()] == before
    with pytest.raises(ValueError, match="choose an exported skills file"):
        _app_on(lib).import_skills(None)
