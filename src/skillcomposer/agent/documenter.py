"""The LLM documenter: a readable name and description for a macro the learner found."""

from __future__ import annotations

from ..core.roles import DocRequest, MacroDoc
from ..llm.base import ChatModel
from ..prompts import load_prompt, render
from .context import macro_body_text
from .jsonreply import first_json_object

DOC_SCHEMA = {
    "type": "object",
    "properties": {
        "name": {"type": "string"},
        "description": {"type": "string"},
        "params": {"type": "object", "additionalProperties": {"type": "string"}},
    },
    "required": ["name", "description", "params"],
}
MAX_NAME = 48


def clean_name(raw: object, taken: set[str]) -> str | None:
    """snake_case identifier, or None if the model's name can't be made one or is taken."""
    if not isinstance(raw, str):
        return None
    chars = [c.lower() if c.isascii() and c.isalnum() else "_" for c in raw.strip()]
    name = "_".join(part for part in "".join(chars).split("_") if part)[:MAX_NAME].strip("_")
    if not name or not name[0].isalpha() or name in taken:
        return None
    return name


class LLMDocumenter:
    def __init__(self, model: ChatModel):
        self.model = model
        self.label = model.label
        self.prompts = load_prompt("documenter")

    def document(self, req: DocRequest) -> MacroDoc:
        body = req.draft.macro.body if req.draft.macro else ()
        examples = "\n".join(f"- {e.prompt}" for e in req.examples[:6]) or "- (none)"
        msgs = [
            {"role": "system", "content": render(self.prompts["system"],
                                                 taken=", ".join(sorted(req.taken_names)) or "(none)")},
            {"role": "user", "content": render(self.prompts["user"], body=macro_body_text(body), examples=examples)},
        ]
        reply = self.model.chat(msgs, json_schema=DOC_SCHEMA)
        obj = first_json_object(reply.text) or {}
        name = clean_name(obj.get("name"), req.taken_names) or req.draft.name
        desc = obj.get("description")
        desc = desc.strip() if isinstance(desc, str) and desc.strip() else req.draft.description
        params_in = obj.get("params") if isinstance(obj.get("params"), dict) else {}
        params = {p: str(params_in[p]).strip() for p in req.draft.param_names
                  if isinstance(params_in.get(p), str) and params_in[p].strip()}
        return MacroDoc(name=name, description=desc, param_descriptions=params, usage=reply.usage)
