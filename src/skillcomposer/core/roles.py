"""The four roles of the generate-test loop, as protocols, with their request and reply types.

The LLM-backed implementations live in `agent/`, the offline ones in `planner/`; the loop only ever talks to
these, and `skills/` asks a Documenter for macro names through them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

from ..program.model import Call
from ..program.schemas import FunctionSchema, SchemaStore


@dataclass
class Usage:
    """Tokens one model call (or a sum of calls) used; the chat backends and every role reply share it."""

    prompt_tokens: int = 0
    completion_tokens: int = 0

    def __add__(self, other: Usage) -> Usage:
        return Usage(self.prompt_tokens + other.prompt_tokens, self.completion_tokens + other.completion_tokens)

    def to_json(self) -> dict[str, int]:
        return {"prompt": self.prompt_tokens, "completion": self.completion_tokens}


@dataclass
class Turn:
    """One earlier exchange in the conversation, as the coder sees it."""

    prompt: str
    program: list[Call] | None
    summary: str


@dataclass
class CoderRequest:
    prompt: str
    scene_info: dict[str, Any]  # World.get_info()
    schemas: SchemaStore  # primitives + current macros
    history: list[Turn] = field(default_factory=list)
    feedback: list[str] = field(default_factory=list)  # one entry per failed earlier attempt, oldest first
    attempt: int = 1
    previous_text: str | None = None  # the raw text of the last attempt, for revision


@dataclass
class CoderReply:
    text: str  # raw output (model text or the planner's JSON); the loop parses it
    tool_calls: list[dict[str, Any]] | None = None
    refusal: str | None = None  # a question or "I don't know ..." instead of a program
    usage: Usage = field(default_factory=Usage)
    llm_seconds: float = 0.0
    messages: list[dict[str, Any]] = field(default_factory=list)  # what was sent, for the trace
    mode: str | None = None  # how the model's answer was constrained (json_schema, json_object, tools, text)
    cut_off: bool = False  # the model stopped at its completion token cap, so the text may be unfinished


@dataclass
class EvalRequest:
    prompt: str
    program: list[Call]
    scene_info: dict[str, Any]
    schemas: SchemaStore


@dataclass
class Verdict:
    ok: bool
    feedback: str = ""
    usage: Usage = field(default_factory=Usage)
    llm_seconds: float = 0.0
    raw: str = ""
    mode: str | None = None


@dataclass
class DocExample:
    prompt: str
    program: list[Call]


@dataclass
class DocRequest:
    draft: FunctionSchema  # kind "macro", traced params, placeholder name/description
    examples: list[DocExample]
    taken_names: set[str]


@dataclass
class MacroDoc:
    name: str
    description: str
    param_descriptions: dict[str, str] = field(default_factory=dict)
    usage: Usage = field(default_factory=Usage)


class Coder(Protocol):
    label: str  # shown to users, e.g. "offline planner" or "openai:gpt-4o-mini"

    def write(self, request: CoderRequest) -> CoderReply: ...


class Evaluator(Protocol):
    label: str

    def judge(self, request: EvalRequest) -> Verdict: ...


class Documenter(Protocol):
    label: str

    def document(self, request: DocRequest) -> MacroDoc: ...


class Summarizer(Protocol):
    label: str

    def summarize(self, prompt: str, program: list[Call], outcome: dict[str, Any]) -> str: ...


@dataclass
class Roles:
    coder: Coder
    evaluator: Evaluator
    documenter: Documenter
    summarizer: Summarizer
