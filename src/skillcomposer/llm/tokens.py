"""Counting a chat prompt's tokens as a llama.cpp server would: the GGUF's own chat template, then its tokenizer
(vocabulary only, no weights loaded). Needs llama-cpp-python (the `[local]` extra)."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

from .base import LLMError


@lru_cache(maxsize=2)
def _vocab(path: str):
    try:
        import llama_cpp
        from llama_cpp.llama_chat_format import Jinja2ChatFormatter
    except ImportError:
        raise LLMError("llama-cpp-python is not installed: pip install 'skillcomposer[local]'", endpoint="local",
                       kind="missing") from None
    llm = llama_cpp.Llama(model_path=path, vocab_only=True, verbose=False)
    template = llm.metadata.get("tokenizer.chat_template")
    if not template:
        raise LLMError(f"{Path(path).name} has no chat template", endpoint="local", kind="missing")
    eos = llm.detokenize([llm.token_eos()]).decode("utf-8", "replace")
    bos = llm.detokenize([llm.token_bos()]).decode("utf-8", "replace")
    return llm, Jinja2ChatFormatter(template=template, eos_token=eos, bos_token=bos)


class PromptTokenizer:
    """`count(messages)`: prompt tokens of a chat request; `count_text(text)`: tokens of plain text."""

    def __init__(self, gguf: str | Path | None = None):
        if gguf is None:
            from .local_backend import default_gguf

            gguf = default_gguf()
        self.path = str(Path(gguf).expanduser().resolve())
        self.name = Path(self.path).name
        self._llm, self._fmt = _vocab(self.path)

    def render(self, messages: list[dict[str, Any]]) -> str:
        return self._fmt(messages=messages).prompt

    def count(self, messages: list[dict[str, Any]]) -> int:
        return self.count_text(self.render(messages))

    def count_text(self, text: str) -> int:
        return len(self._llm.tokenize(text.encode("utf-8"), add_bos=False, special=True))
