"""A scripted chat model for unit tests only: it answers from a list and records what it was asked."""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

from .base import ChatReply, LLMError, Usage

Script = str | dict | list | ChatReply | LLMError | Callable[[list[dict[str, Any]]], Any]


class FakeChatModel:
    """Replies in order from `script`; each entry is text, a JSON value (sent as its JSON text), a ChatReply, an
    LLMError (raised) or a function of the messages. Running out of script is an error, so tests notice."""

    label = "fake"

    def __init__(self, script: list[Script], *, tokens: tuple[int, int] = (10, 5)):
        self.script = list(script)
        self.calls: list[dict[str, Any]] = []
        self.tokens = tokens

    def chat(self, messages, *, tools=None, json_schema=None) -> ChatReply:
        self.calls.append({"messages": messages, "tools": tools, "json_schema": json_schema})
        if not self.script:
            raise AssertionError(f"FakeChatModel ran out of replies after {len(self.calls) - 1} calls")
        item = self.script.pop(0)
        if callable(item) and not isinstance(item, (ChatReply, LLMError)):
            item = item(messages)
        if isinstance(item, LLMError):
            raise item
        if isinstance(item, ChatReply):
            return item
        text = item if isinstance(item, str) else json.dumps(item)
        return ChatReply(text=text, usage=Usage(*self.tokens), seconds=0.0,
                         mode="json_schema" if json_schema is not None else "text")
