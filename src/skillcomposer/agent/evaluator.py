"""The LLM evaluator: judges a parsed program against the request before anything runs."""

from __future__ import annotations

from ..llm.base import ChatModel
from ..prompts import load_prompt, render
from .context import functions_text, readable_program, scene_text
from .jsonreply import first_json_object
from .roles import EvalRequest, Verdict

VERDICT_SCHEMA = {
    "type": "object",
    "properties": {"ok": {"type": "boolean"}, "feedback": {"type": "string"}},
    "required": ["ok", "feedback"],
    "additionalProperties": False,
}


class LLMEvaluator:
    def __init__(self, model: ChatModel):
        self.model = model
        self.label = model.label
        self.prompts = load_prompt("evaluator")

    def judge(self, req: EvalRequest) -> Verdict:
        msgs = [
            {"role": "system", "content": render(self.prompts["system"], functions=functions_text(req.schemas))},
            {"role": "user", "content": render(self.prompts["user"], scene=scene_text(req.scene_info),
                                               prompt=req.prompt, program=readable_program(req.program))},
        ]
        reply = self.model.chat(msgs, json_schema=VERDICT_SCHEMA)
        obj = first_json_object(reply.text)
        if obj is None or not isinstance(obj.get("ok"), bool):
            # An unreadable verdict is no objection: the validator and the dry run still guard the program.
            return Verdict(ok=True, feedback="(evaluator answer unreadable; ignored)", usage=reply.usage,
                           llm_seconds=reply.seconds, raw=reply.text, mode=reply.mode)
        fb = obj.get("feedback")
        fb = fb.strip() if isinstance(fb, str) else ""
        if not obj["ok"] and not fb:
            fb = "the evaluator judged that the program does not do what was asked"
        return Verdict(ok=obj["ok"], feedback=fb, usage=reply.usage, llm_seconds=reply.seconds, raw=reply.text,
                       mode=reply.mode)
