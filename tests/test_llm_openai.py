
import pytest
from http_fakes import FakeOpenAIServer, completion, free_port

from skillcomposer.config import LLMSettings
from skillcomposer.llm import make_chat_model
from skillcomposer.llm.base import LLMError
from skillcomposer.llm.openai_backend import OpenAIChatModel

SCHEMA = {"type": "object", "properties": {"ok": {"type": "boolean"}}, "required": ["ok"]}
MSGS = [{"role": "user", "content": "hi"}]


def model(url, **kw):
    return OpenAIChatModel(LLMSettings(backend="openai", base_url=url, **{"max_retries": 0, "timeout": 5, **kw}))


def test_json_schema_request_text_and_usage():
    with FakeOpenAIServer(lambda b: (200, completion('{"ok": true}', prompt_tokens=21, completion_tokens=3))) as srv:
        m = model(srv.url)
        r = m.chat(MSGS, json_schema=SCHEMA)
    assert r.text == '{"ok": true}' and r.mode == "json_schema"
    assert (r.usage.prompt_tokens, r.usage.completion_tokens) == (21, 3) and r.seconds > 0
    req = srv.requests[0]
    assert req["model"] == "fake-model"  # no --model: the server's first listed model
    assert req["response_format"]["type"] == "json_schema"
    assert req["response_format"]["json_schema"]["schema"] == SCHEMA
    assert req["temperature"] == 0.0 and req["seed"] == 0
    assert m.label == f"openai:fake-model@{srv.url}"


def test_falls_back_to_plain_text_when_server_rejects_structured_output_and_remembers():
    def handler(body):
        if "response_format" in body or "tools" in body:
            return 400, {"error": {"message": "response_format is not supported", "type": "invalid_request_error"}}
        return 200, completion("[]")

    with FakeOpenAIServer(handler) as srv:
        m = model(srv.url, model="m")
        r1 = m.chat(MSGS, json_schema=SCHEMA)
        r2 = m.chat(MSGS, json_schema=SCHEMA)
    assert (r1.text, r1.mode, r2.mode) == ("[]", "text", "text")
    # json_schema and json_object refused once each, then plain text twice
    assert [r.get("response_format", {}).get("type") for r in srv.requests] == [
        "json_schema", "json_object", None, None]


def test_llama_cpp_style_500_on_response_format_falls_back_to_json_object():
    def handler(body):
        if body.get("response_format", {}).get("type") == "json_schema":
            return 500, {"error": {"message": "1 validation error: ('body', 'response_format', 'type')"}}
        return 200, completion('{"ok": false}')

    with FakeOpenAIServer(handler) as srv:
        m = model(srv.url, model="m")
        r = m.chat(MSGS, json_schema=SCHEMA)
        r2 = m.chat(MSGS, json_schema=SCHEMA)
    assert (r.mode, r2.mode, r.text) == ("json_object", "json_object", '{"ok": false}')
    assert srv.requests[-1]["response_format"] == {"type": "json_object", "schema": SCHEMA}
    assert sum(1 for q in srv.requests if q["response_format"]["type"] == "json_schema") == 1  # remembered


def test_tool_calls_are_returned_as_openai_dicts():
    tc = [{"id": "t1", "type": "function", "function": {"name": "grasp_object", "arguments": '{"name": "Cube1"}'}}]
    with FakeOpenAIServer(lambda b: (200, completion(None, tool_calls=tc))) as srv:
        r = model(srv.url, model="m").chat(MSGS, tools=[{"type": "function", "function": {"name": "grasp_object"}}])
    assert srv.requests[0]["tools"][0]["function"]["name"] == "grasp_object"
    assert r.mode == "tools" and r.text == ""
    assert r.tool_calls == tc


def _one_line(e: LLMError, url: str):
    msg = str(e)
    assert "\n" not in msg and url in msg and "--llm offline" in msg
    return msg


def test_endpoint_down_is_one_line_naming_endpoint_and_fix():
    url = f"http://127.0.0.1:{free_port()}/v1"
    with pytest.raises(LLMError) as ei:
        model(url, model="m").chat(MSGS)
    msg = _one_line(ei.value, url)
    assert msg.startswith("cannot reach LLM endpoint") and "--base-url" in msg and ei.value.kind == "unreachable"


def test_server_error_500_after_bounded_retries():
    with FakeOpenAIServer(lambda b: (500, {"error": {"message": "model crashed"}})) as srv, \
            pytest.raises(LLMError) as ei:
        model(srv.url, model="m", max_retries=1).chat(MSGS)
    msg = _one_line(ei.value, srv.url)
    assert "HTTP 500" in msg and "model crashed" in msg
    assert len(srv.requests) == 2  # the SDK retried once


def test_slow_server_times_out():
    with FakeOpenAIServer(delay=1.5) as srv, pytest.raises(LLMError) as ei:
        model(srv.url, model="m", timeout=0.3).chat(MSGS)
    msg = _one_line(ei.value, srv.url)
    assert "did not answer within 0.3 s" in msg and ei.value.kind == "timeout"


def test_wrong_model_and_bad_key():
    with FakeOpenAIServer(lambda b: (404, {"error": {"message": "model x not found"}})) as srv, \
            pytest.raises(LLMError, match="has no model 'x'"):
        model(srv.url, model="x").chat(MSGS)
    with FakeOpenAIServer(lambda b: (401, {"error": {"message": "bad key"}})) as srv, \
            pytest.raises(LLMError, match="refused the API key"):
        model(srv.url, model="x").chat(MSGS)


def test_factory_and_key_not_leaked():
    m = make_chat_model(LLMSettings(backend="openai", base_url="http://127.0.0.1:9/v1", model="m",
                                    api_key="sk-very-secret"))
    assert isinstance(m, OpenAIChatModel) and "sk-very-secret" not in m.label + repr(m.settings)
    with pytest.raises(LLMError, match="offline planner needs none"):
        make_chat_model(LLMSettings())


def test_structured_setting_picks_tools_even_with_a_schema():
    tools = [{"type": "function", "function": {"name": "grasp_object"}}]
    with FakeOpenAIServer(lambda b: (200, completion("[]"))) as srv:
        model(srv.url, model="m", structured="tools").chat(MSGS, tools=tools, json_schema=SCHEMA)
        model(srv.url, model="m", structured="text").chat(MSGS, tools=tools, json_schema=SCHEMA)
    assert "tools" in srv.requests[0] and "response_format" not in srv.requests[0]
    assert "tools" not in srv.requests[1] and "response_format" not in srv.requests[1]


def test_a_request_refused_in_every_mode_does_not_turn_structured_output_off():
    state = {"too_long": True}

    def handler(body):
        if state["too_long"]:
            return 400, {"error": {"message": "the prompt is longer than the context", "type": "invalid_request"}}
        return 200, completion('{"ok": true}')

    with FakeOpenAIServer(handler) as srv:
        m = model(srv.url, model="m")
        with pytest.raises(LLMError, match="longer than the context"):
            m.chat(MSGS, json_schema=SCHEMA)
        state["too_long"] = False
        r = m.chat(MSGS, json_schema=SCHEMA)
    assert r.mode == "json_schema"  # the refusal was about the request, not the server's structured output


def _no_models(srv_cls, handler):
    """A FakeOpenAIServer whose GET /models answers 404 (a base URL without /v1 on most servers)."""
    class NoListing(srv_cls):
        def __init__(self, h):
            super().__init__(h)
            get = self.httpd.RequestHandlerClass.do_GET

            def do_get(req):
                if req.path.rstrip("/").endswith("/models"):
                    return req._send(404, {"error": {"message": "not found"}})
                return get(req)
            self.httpd.RequestHandlerClass.do_GET = do_get
    return NoListing(handler)


def test_a_404_names_the_base_url_when_the_model_name_cannot_be_at_fault():
    # no --model and no model list: the message said "has no model None"
    with _no_models(FakeOpenAIServer, lambda b: (404, {"error": {"message": "not found"}})) as srv, \
            pytest.raises(LLMError) as ei:
        model(srv.url).chat(MSGS)
    assert "None" not in str(ei.value) and f"no model list at {srv.url}/models" in str(ei.value)
    assert "ends in /v1" in str(ei.value) and ei.value.kind == "missing"
    # a model the server lists itself, then 404 on chat: the path is wrong, not the name
    with FakeOpenAIServer(lambda b: (404, {"error": {"message": "not found"}})) as srv, \
            pytest.raises(LLMError) as ei:
        model(srv.url).chat(MSGS)
    assert "lists model 'fake-model' but has no" in str(ei.value) and "--base-url" in str(ei.value)
