import pytest

from skillcomposer.llm.base import ChatReply, LLMError
from skillcomposer.llm.fake import FakeChatModel


def test_scripted_replies_in_order_and_recorded():
    m = FakeChatModel(["a", {"ok": True}, ChatReply("c"), lambda msgs: msgs[-1]["content"].upper()])
    assert m.chat([{"role": "user", "content": "x"}]).text == "a"
    assert m.chat([], json_schema={"type": "object"}).text == '{"ok": true}'
    assert m.chat([]).text == "c"
    assert m.chat([{"role": "user", "content": "shout"}]).text == "SHOUT"
    assert m.calls[1]["json_schema"] == {"type": "object"}


def test_errors_are_raised_and_running_out_is_loud():
    m = FakeChatModel([LLMError("down", endpoint="e")])
    with pytest.raises(LLMError, match="down"):
        m.chat([])
    with pytest.raises(AssertionError, match="ran out"):
        m.chat([])
