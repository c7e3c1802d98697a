from ui_fakes import fake_macro

from skillcomposer.agent.events import LoopEvent
from skillcomposer.program.model import Call, ParamRef
from skillcomposer.ui import chat


def test_user_text_is_escaped():
    msg = chat.user_message('<img src=x onerror="alert(1)">')
    assert "<img" not in msg["content"] and "&lt;img" in msg["content"]


def test_stage_log_pending_then_done():
    log = chat.StageLog()
    log.add(LoopEvent("writing", 1, 5))
    log.add(LoopEvent("evaluating", 2, 5, detail="<b>bad</b>"))
    m = log.message()
    assert m["metadata"]["status"] == "pending"
    assert "evaluating (try 2 of 5)" in m["metadata"]["title"]
    assert "<b>bad</b>" not in m["content"] and "&lt;b&gt;bad" in m["content"]
    log.add(LoopEvent("done"))
    assert log.message()["metadata"]["status"] == "done"


def test_calls_mark_learned_skills_and_show_primitives():
    prog = [Call("stack_on", {"a": "Cube2", "b": "Cube1"}), Call("release_object", {})]
    expanded = [Call("grasp_object", {"name": "Cube2"}), Call("release_object", {})]
    html = chat.calls_html(prog, {"stack_on"}, expanded)
    assert html.count("★ skill") == 1
    assert "stack_on(a=&#x27;Cube2&#x27;, b=&#x27;Cube1&#x27;)" in html
    assert "as primitives (2 calls)" in html


def test_call_text_is_readable():
    c = Call("move_to_object", {"name": "Cube1", "offset_z": 0.1, "relative": True, "h": ParamRef("h")})
    assert chat.call_text(c) == "move_to_object(name='Cube1', offset_z=0.1, relative=true, h=⟨h⟩)"


def test_reply_with_error_says_what_to_try_and_escapes():
    m = chat.reply_message(summary=None, program=None, skills=set(), error="bad <script>",
                           what_to_try="say <i>less</i>")
    assert "What to try: say &lt;i&gt;less&lt;/i&gt;" in m["content"]
    assert "<script>" not in m["content"]


def test_learned_skill_is_announced():
    m = chat.reply_message(summary="ok", program=[Call("release_object", {})], skills=set(),
                           learned=[fake_macro("stack_<x>")])
    assert "New skill learned" in m["content"] and "stack_&lt;x&gt;" in m["content"]


def test_unexecuted_program_is_labelled():
    m = chat.reply_message(summary=None, program=[Call("release_object", {})], skills=set(), executed=False)
    assert "not executed" in m["content"]
