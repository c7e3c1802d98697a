"""The chat-model interface every backend implements, and the one error type the rest of the system sees."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

from ..core.errors import SkillComposerError
from ..core.roles import Usage  # one token count for backends and roles


@dataclass
class ChatReply:
    text: str
    # OpenAI form: [{"id": ..., "type": "function", "function": {"name": ..., "arguments": "<json text>"}}]
    tool_calls: list[dict[str, Any]] | None = None
    usage: Usage = field(default_factory=Usage)
    seconds: float = 0.0  # wall time waiting for the model
    mode: str = "text"  # json_schema | json_object | tools | grammar (in-process llama.cpp) | text
    cut_off: bool = False  # the model stopped at the completion token cap (finish_reason "length")


class LLMError(SkillComposerError, RuntimeError):
    """A model call failed. `str()` is one line naming the endpoint and what to do about it."""

    def __init__(self, message: str, *, endpoint: str = "", kind: str = "error"):
        super().__init__(message)
        self.endpoint = endpoint
        self.kind = kind  # unreachable | timeout | http | auth | bad_reply | missing | error


class ChatModel(Protocol):
    label: str  # e.g. "openai:gpt-4o-mini@http://127.0.0.1:8080/v1"

    def chat(
        self,
        messages: list[dict[str, Any]],
        *,
        tools: list[dict[str, Any]] | None = None,
        json_schema: dict[str, Any] | None = None,
    ) -> ChatReply: ...
