"""The LLM coder: prompt from data files, answer constrained to {"program": [...], "question": ...}."""

from __future__ import annotations

from typing import Any

from ..core.roles import CoderReply, CoderRequest
from ..llm.base import ChatModel
from ..program.schemas import SchemaStore
from ..prompts import load_prompt, render
from ..skills.retrieval import RetrievalConfig, select
from .context import functions_text, history_text, program_json_schema, scene_text
from .jsonreply import first_json_object

FEEDBACK_SHOWN = 2  # the latest problems; older ones were already fixed or repeat


class LLMCoder:
    def __init__(self, model: ChatModel, max_attempts: int = 5, retrieval: RetrievalConfig | None = None):
        self.model = model
        self.label = model.label
        self.max_attempts = max_attempts
        self.prompts = load_prompt("coder")
        self.retrieval = retrieval or RetrievalConfig()

    def shown_schemas(self, req: CoderRequest) -> SchemaStore:
        """Primitives plus the macros that fit the prompt budget, most relevant to the request first.

        The validator still checks against the whole store; this only keeps a large library from crowding out
        the scene and the request in the coder's context."""
        macros = req.schemas.macros()
        shown = select(req.prompt, macros, self.retrieval)
        return req.schemas if len(shown) == len(macros) else req.schemas.with_macros(shown)

    def messages(self, req: CoderRequest, schemas: SchemaStore | None = None) -> list[dict[str, Any]]:
        p = self.prompts
        schemas = schemas or self.shown_schemas(req)
        macros = functions_text(schemas, kind="macro")
        skills = render(p["skills"], skills=macros) + "\n" if macros else ""
        msgs = [
            # Primitives only: the same bytes on every call, so a server's prefix cache keeps it.
            {"role": "system", "content": render(p["system"], functions=functions_text(schemas, "primitive"))},
            {"role": "user", "content": render(p["user"], skills=skills, scene=scene_text(req.scene_info),
                                               history=history_text(req.history), prompt=req.prompt)},
        ]
        if req.feedback:
            if req.previous_text:
                msgs.append({"role": "assistant", "content": req.previous_text})
            fb = "\n".join(f"- {f}" for f in req.feedback[-FEEDBACK_SHOWN:])
            msgs.append({"role": "user", "content": render(
                p["revision"], attempt_prev=req.attempt - 1, max_attempts=self.max_attempts, feedback=fb,
                prompt=req.prompt)})
        return msgs

    def write(self, req: CoderRequest) -> CoderReply:
        schemas = self.shown_schemas(req)
        msgs = self.messages(req, schemas)
        schema = program_json_schema(schemas, req.scene_info)
        reply = self.model.chat(msgs, tools=schemas.to_openai(), json_schema=schema)
        refusal = None
        obj = first_json_object(reply.text) if not reply.tool_calls else None
        if obj is not None:
            q = obj.get("question")
            if not obj.get("program") and isinstance(q, str) and q.strip():
                refusal = q.strip()
        return CoderReply(text=reply.text, tool_calls=reply.tool_calls, refusal=refusal, usage=reply.usage,
                          llm_seconds=reply.seconds, messages=msgs, mode=reply.mode,
                          cut_off=getattr(reply, "cut_off", False))
