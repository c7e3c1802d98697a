"""Chat-model backends: `make_chat_model(settings)` picks one from the settings."""

from __future__ import annotations

from ..config import LLMSettings
from .base import ChatModel, ChatReply, LLMError, Usage

__all__ = ["ChatModel", "ChatReply", "LLMError", "Usage", "make_chat_model"]


def make_chat_model(settings: LLMSettings) -> ChatModel:
    if settings.backend == "openai":
        from .openai_backend import OpenAIChatModel

        return OpenAIChatModel(settings)
    if settings.backend == "local":
        from .local_backend import LocalChatModel

        return LocalChatModel(settings)
    raise LLMError(f"backend {settings.backend!r} has no chat model (the offline planner needs none)",
                   endpoint=settings.backend, kind="missing")
