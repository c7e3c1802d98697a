"""Prompt size, counted with SmolLM2's own chat template and tokenizer (skipped without llama-cpp-python): a
1.5B model on two cores prefills about 30 tokens/s, so every hundred tokens is seconds per call."""

import pytest

pytest.importorskip("llama_cpp", reason="llama-cpp-python (the [local] extra) is not installed")

from skillcomposer.agent.coder import LLMCoder
from skillcomposer.agent.evaluator import LLMEvaluator
from skillcomposer.core.roles import CoderRequest, EvalRequest
from skillcomposer.llm.base import LLMError
from skillcomposer.llm.fake import FakeChatModel
from skillcomposer.program.model import Call
from skillcomposer.program.schemas import SchemaStore


@pytest.fixture(scope="module")
def tok():
    from skillcomposer.llm.tokens import PromptTokenizer

    try:
        return PromptTokenizer()
    except LLMError as e:
        pytest.skip(f"no SmolLM2 GGUF: {e}")


@pytest.fixture(scope="module")
def objects_info():
    from skillcomposer.sim.world import World

    return World("objects").get_info()


def test_counts_the_chat_template_too(tok):
    msgs = [{"role": "user", "content": "hello"}]
    assert tok.count(msgs) > tok.count_text("hello") >= 1
    assert "hello" in tok.render(msgs)


def test_coder_and_evaluator_prompts_for_a_simple_request_stay_small(tok, objects_info):
    coder_msgs = LLMCoder(FakeChatModel([])).messages(CoderRequest("Grab the green cube", objects_info,
                                                                   SchemaStore()))
    ev = FakeChatModel([{"ok": True, "feedback": ""}])
    LLMEvaluator(ev).judge(EvalRequest("Grab the green cube", [Call("grasp_object", {"name": "Cube3"})],
                                       objects_info, SchemaStore()))
    coder_n, eval_n = tok.count(coder_msgs), tok.count(ev.calls[0]["messages"])
    assert coder_n <= 1000, coder_n  # issue 16: about 1,350 before
    assert eval_n <= 1100, eval_n  # about 1,580 before
    assert "Cube3" in coder_msgs[1]["content"] and "green cube" in coder_msgs[1]["content"]
