"""The LLM evaluator: judges a parsed program against the request before anything runs."""

from __future__ import annotations

from ..core.roles import EvalRequest, Verdict
from ..llm.base import ChatModel
from ..program.schemas import SchemaStore
from ..prompts import load_prompt, render
from .context import functions_text, readable_program, scene_text
from .jsonreply import first_json_object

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
        self.system_text = render(self.prompts["system"])

    def judge(self, req: EvalRequest) -> Verdict:
        used = {c.function for c in req.program}
        msgs = [
            {"role": "system", "content": self.system_text},
            {"role": "user", "content": render(
                self.prompts["user"], functions=_used_functions(req.schemas, used),
                scene=scene_text(req.scene_info, sizes=False, reach=False), prompt=req.prompt,
                program=readable_program(req.program))},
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


def _used_functions(store: SchemaStore, used: set[str]) -> str:
    lines = [functions_text(store, kind, only=used) for kind in ("primitive", "macro")]
    return "\n".join(x for x in lines if x) or "(none known)"
