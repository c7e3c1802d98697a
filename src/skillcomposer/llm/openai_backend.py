"""Any OpenAI-compatible chat endpoint (OpenAI, Ollama, vLLM, llama.cpp server, LM Studio) through the openai SDK.

Structured output is asked for where the server takes it (response_format json_schema, or tool calls); a server
that rejects the request shape is asked again in plain text, and remembered, so the parser gets whatever it can.
Retries with backoff are the SDK's own (max_retries); every failure becomes one `LLMError` line.
"""

from __future__ import annotations

import time
from typing import Any

import openai

from ..config import LLMSettings
from ..core.errors import SkillComposerError
from .base import ChatReply, LLMError, Usage

_FIX = "or use --llm offline"


class OpenAIChatModel:
    def __init__(self, settings: LLMSettings, client: Any | None = None):
        self.settings = settings
        self.endpoint = (settings.base_url or "https://api.openai.com/v1").rstrip("/")
        self._model = settings.model
        # A local server needs no key, but the SDK insists on one.
        self._client = client or openai.OpenAI(
            base_url=settings.base_url or None,
            api_key=settings.api_key or "not-needed",
            timeout=settings.timeout,
            max_retries=settings.max_retries,
        )
        self._rejected: set[str] = set()  # structured modes this server refused

    @property
    def label(self) -> str:
        return f"openai:{self._model or '?'}@{self.endpoint}"

    @property
    def model(self) -> str:
        if self._model is None:
            self._model = self._first_model()
        return self._model

    def chat(self, messages, *, tools=None, json_schema=None) -> ChatReply:
        modes = self._modes(tools, json_schema)
        t0 = time.perf_counter()
        refused: list[str] = []
        for mode in modes:
            kwargs = self._request(messages, mode, tools, json_schema)
            try:
                resp = self._call(lambda kw=kwargs: self._client.chat.completions.create(**kw), mode)
            except _Rejected as rej:
                if mode == "text":
                    # Plain text was refused too: the request itself is wrong (e.g. too long), not the structured
                    # mode, so nothing is remembered against the server.
                    raise LLMError(rej.message, endpoint=self.endpoint, kind="http") from None
                refused.append(mode)
                continue
            break
        self._rejected.update(refused)
        seconds = time.perf_counter() - t0
        if not getattr(resp, "choices", None):
            raise LLMError(f"LLM endpoint {self.endpoint} sent a reply with no choices: check the server {_FIX}",
                           endpoint=self.endpoint, kind="bad_reply")
        try:  # the SDK does not validate a reply's shape: a wrong one must still be one LLMError line
            msg = resp.choices[0].message
            text = msg.content or ""
            calls = None
            if getattr(msg, "tool_calls", None):
                calls = [
                    {"id": tc.id, "type": "function",
                     "function": {"name": tc.function.name, "arguments": tc.function.arguments or "{}"}}
                    for tc in msg.tool_calls
                    if getattr(tc, "function", None) is not None
                ]
            cut_off = getattr(resp.choices[0], "finish_reason", None) == "length"
            u = getattr(resp, "usage", None)
            usage = Usage(int(getattr(u, "prompt_tokens", 0) or 0), int(getattr(u, "completion_tokens", 0) or 0))
            if not isinstance(text, str):
                raise TypeError("content is not a string")
        except (AttributeError, IndexError, KeyError, TypeError, ValueError):
            raise LLMError(f"LLM endpoint {self.endpoint} sent a reply that is not a chat completion: check the "
                           f"server {_FIX}", endpoint=self.endpoint, kind="bad_reply") from None
        return ChatReply(text=text, tool_calls=calls or None, usage=usage, seconds=seconds, mode=mode,
                         cut_off=cut_off)

    # ---- internals ---------------------------------------------------------------------------------------

    def _modes(self, tools, json_schema) -> list[str]:
        """Structured modes to try in order, ending in plain text. json_object+schema is llama-cpp-python's
        spelling of schema-constrained output (its server refuses the json_schema type)."""
        want = self.settings.structured
        modes: list[str] = []
        if json_schema is not None and want in ("auto", "json_schema"):
            modes += ["json_schema", "json_object"]
        if tools and (want == "tools" or (want == "auto" and json_schema is None)):
            modes.append("tools")
        return [m for m in modes if m not in self._rejected] + ["text"]

    def _request(self, messages, mode, tools, json_schema) -> dict[str, Any]:
        kw: dict[str, Any] = {
            "model": self.model,
            "messages": messages,
            "temperature": self.settings.temperature,
            "seed": self.settings.seed,
            "max_tokens": self.settings.max_tokens,
        }
        if mode == "json_schema":
            kw["response_format"] = {
                "type": "json_schema",
                "json_schema": {"name": "answer", "schema": json_schema, "strict": False},
            }
        elif mode == "json_object":
            kw["response_format"] = {"type": "json_object", "schema": json_schema}
        elif mode == "tools":
            kw["tools"] = tools
        return kw

    def _first_model(self) -> str:
        page = self._call(lambda: self._client.models.list(), "listing")
        data = list(getattr(page, "data", None) or [])
        if not data:
            raise LLMError(f"LLM endpoint {self.endpoint} lists no models: pass --model", endpoint=self.endpoint,
                           kind="missing")
        return data[0].id

    def _call(self, fn, mode: str):
        s, url = self.settings, self.endpoint
        try:
            return fn()
        except openai.APITimeoutError:
            raise LLMError(
                f"LLM endpoint {url} did not answer within {s.timeout:g} s ({s.max_retries} retries): check the "
                f"server or raise --timeout, {_FIX}", endpoint=url, kind="timeout") from None
        except openai.APIConnectionError as e:
            raise LLMError(
                f"cannot reach LLM endpoint {url} ({_cause(e)}): start the server or fix --base-url / "
                f"SKILLCOMPOSER_BASE_URL, {_FIX}", endpoint=url, kind="unreachable") from None
        except openai.AuthenticationError:
            raise LLMError(
                f"LLM endpoint {url} refused the API key (HTTP 401): set SKILLCOMPOSER_API_KEY or OPENAI_API_KEY, "
                f"{_FIX}", endpoint=url, kind="auth") from None
        except openai.NotFoundError:
            raise LLMError(self._not_found(mode), endpoint=url, kind="missing") from None
        except (openai.BadRequestError, openai.UnprocessableEntityError) as e:
            raise _Rejected(
                f"LLM endpoint {url} rejected the request (HTTP {e.status_code}: {_short(e)}): check --model and "
                f"the server's options, {_FIX}") from None
        except openai.APIStatusError as e:
            # Some servers (llama-cpp-python) answer an unsupported request shape with a 500 naming the field.
            if mode in _MODE_FIELD and _MODE_FIELD[mode] in str(getattr(e, "message", "") or e):
                raise _Rejected(f"HTTP {e.status_code}: {_short(e)}") from None
            raise LLMError(
                f"LLM endpoint {url} answered HTTP {e.status_code} ({_short(e)}) after {s.max_retries} retries: "
                f"check the server log, {_FIX}", endpoint=url, kind="http") from None
        except openai.OpenAIError as e:
            raise LLMError(f"LLM endpoint {url} failed ({_short(e)}): {_FIX.removeprefix('or ')}",
                           endpoint=url, kind="error") from None
        except ValueError as e:  # a body that is not JSON (json.JSONDecodeError) escapes the SDK as is
            raise LLMError(f"LLM endpoint {url} sent a reply that is not valid JSON ({_short(e, 80)}): check the "
                           f"server {_FIX}", endpoint=url, kind="bad_reply") from None

    def _not_found(self, mode: str) -> str:
        """HTTP 404: from the model listing or for a listed model the base URL is wrong (a server's OpenAI API
        is usually under /v1); only for a model the user named can the name be what is wrong."""
        url = self.endpoint
        check_url = "check --base-url (an OpenAI-compatible server's usually ends in /v1)"
        if mode == "listing":
            return (f"LLM endpoint {url} has no model list at {url}/models (HTTP 404): {check_url}, or pass --model, "
                    f"{_FIX}")
        if self.settings.model is None:
            return (f"LLM endpoint {url} lists model {self._model!r} but has no {url}/chat/completions (HTTP 404): "
                    f"{check_url}, {_FIX}")
        return (f"LLM endpoint {url} has no model {self._model!r} (HTTP 404): pass --model with a name from "
                f"{url}/models, or {check_url}, {_FIX}")


_MODE_FIELD = {"json_schema": "response_format", "json_object": "response_format", "tools": "tools"}


class _Rejected(SkillComposerError):
    def __init__(self, message: str):
        super().__init__(message)
        self.message = message


def _short(e: Exception, limit: int = 120) -> str:
    text = getattr(e, "message", None) or str(e) or type(e).__name__
    line = " ".join(str(text).split())
    return line if len(line) <= limit else line[: limit - 1] + "…"


def _cause(e: Exception) -> str:
    c = e.__cause__ or e.__context__
    return _short(c, 80) if c is not None else "connection failed"
