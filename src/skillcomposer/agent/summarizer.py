"""The LLM summarizer, and the plain sentence used when there is no model answer to show."""

from __future__ import annotations

import json
from typing import Any

from ..llm.base import ChatModel, LLMError
from ..program.model import Call
from ..prompts import load_prompt, render
from .context import readable_program
from .jsonreply import first_json_object

SUMMARY_SCHEMA = {
    "type": "object",
    "properties": {"summary": {"type": "string"}},
    "required": ["summary"],
    "additionalProperties": False,
}
MAX_SUMMARY = 400


def plain_summary(prompt: str, program: list[Call], outcome: dict[str, Any]) -> str:
    n = len(program)
    if outcome.get("ok"):
        return f"Ran {n} call{'s' if n != 1 else ''} for \"{prompt}\"; all succeeded."
    where = outcome.get("failed_index")
    fn = outcome.get("function") or "a call"
    reason = outcome.get("reason") or "it failed"
    step = f"step {where + 1} " if isinstance(where, int) else ""
    return f"Stopped at {step}({fn}): {reason}."


class LLMSummarizer:
    def __init__(self, model: ChatModel):
        self.model = model
        self.label = model.label
        self.prompts = load_prompt("summarizer")

    def summarize(self, prompt: str, program: list[Call], outcome: dict[str, Any]) -> str:
        msgs = [
            {"role": "system", "content": render(self.prompts["system"])},
            {"role": "user", "content": render(self.prompts["user"], prompt=prompt,
                                               program=readable_program(program),
                                               outcome=json.dumps(outcome, default=str))},
        ]
        try:
            reply = self.model.chat(msgs, json_schema=SUMMARY_SCHEMA)
        except LLMError:
            return plain_summary(prompt, program, outcome)  # the program already ran; a summary must not fail it
        obj = first_json_object(reply.text)
        text = obj.get("summary") if obj else None
        if not isinstance(text, str) or not text.strip():
            return plain_summary(prompt, program, outcome)
        text = " ".join(text.split())
        return text if len(text) <= MAX_SUMMARY else text[: MAX_SUMMARY - 1] + "…"
