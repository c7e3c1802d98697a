"""Learned macros as function schemas, and the documentation step that names and describes them.

Parameters are traced from the abstraction's variables to the primitive arguments they fill: a parameter takes
its type, enum and description from that primitive parameter, and its default too when every position it fills
has the same default (then it is optional); otherwise it is required.

Documentation: a `Documenter` (LLM, or the offline planner's) is asked once per new body, with the draft schema
and the prompts/programs where the macro is used. An answer that is missing, not snake_case, taken, or raises
falls back to `naming`, part by part, so a bad answer never breaks learning. A body already known (same
canonical form) keeps its name and docs without a documentation call.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from ..core.roles import DocExample, DocRequest, Documenter, MacroDoc
from ..program.model import Call, ParamRef
from ..program.naming import derive_description, derive_name, is_snake_identifier, snake, unique_name
from ..program.schemas import FunctionSchema, MacroDef, Param, SchemaStore
from .learner import LearnedMacro

MAX_EXAMPLES = 4
MAX_DESCRIPTION = 600


def clean_text(text: str, limit: int = MAX_DESCRIPTION) -> str:
    """One line of printable text at most `limit` long: a description from a model or a file must not add lines
    (fake instructions) to the prompts it is shown in, nor control characters to files and pages."""
    return " ".join("".join(c if c.isprintable() else " " for c in text).split())[:limit]


@dataclass(frozen=True)
class Known:
    """What the library already has for a body: its current name and docs."""

    name: str
    description: str
    param_descriptions: dict[str, str]


def draft_schema(macro: LearnedMacro, store: SchemaStore, name: str, description: str = "") -> FunctionSchema:
    params: list[Param] = []
    for trace in macro.params:
        slot_params = []
        for ci, pname in trace.slots:
            schema = store.get(macro.body[ci].function)
            p = schema.param(pname) if schema is not None else None
            if p is None:
                raise ValueError(f"macro body calls {macro.body[ci].function}.{pname}, which the schemas lack")
            slot_params.append(p)
        first = slot_params[0]
        if trace.optional:  # a completed vector component: its default is the constant Stitch kept
            params.append(Param(name=trace.name, type=first.type, description=first.description,
                                default=trace.default, required=False, enum=first.enum, nullable=first.nullable))
            continue
        defaults = {repr(p.default) for p in slot_params}
        shared_default = all(p.has_default for p in slot_params) and len(defaults) == 1
        params.append(Param(
            name=trace.name,
            type=first.type,
            description=first.description,
            default=first.default if shared_default else Param.NO_DEFAULT,
            required=not shared_default,
            enum=first.enum,
            nullable=first.nullable,
        ))
    source = {
        "key": macro.key,
        "stitch_body": macro.stitch_body,
        "continuation": macro.continuation is not None,
        "uses": macro.uses,
        "slots": {t.name: [[ci, p] for ci, p in t.slots] for t in macro.params},
    }
    # required parameters first, each group in the body's order: a signature shown to a coder or a user then
    # reads as a call can be written ("f(name, name_2, offset_z=0.1)", not "f(name, offset_z=0.1, name_2)")
    ordered = [p for p in params if p.required] + [p for p in params if not p.required]
    return FunctionSchema(name, description, tuple(ordered), "macro", MacroDef(tuple(macro.body), source))


def examples_for(macro: LearnedMacro, prompts: list[str], programs: list[list[Call] | None]) -> list[DocExample]:
    out = []
    for i in macro.used_in[:MAX_EXAMPLES]:
        prog = programs[i] if i < len(programs) else None
        if prog is not None:
            out.append(DocExample(prompts[i] if i < len(prompts) else "", list(prog)))
    return out


def document(
    draft: FunctionSchema,
    examples: list[DocExample],
    taken: set[str],
    documenter: Documenter | None,
) -> tuple[FunctionSchema, str]:
    """The documented schema and where its name came from ("documenter" or "fallback")."""
    assert draft.macro is not None
    body = list(draft.macro.body)
    fallback_name = derive_name(body, taken)
    doc: MacroDoc | None = None
    if documenter is not None:
        try:
            doc = documenter.document(DocRequest(draft, examples, set(taken)))
        except Exception:  # noqa: BLE001 - a documenter failure must never break learning; the fallback below names it
            doc = None
    name, origin = fallback_name, "fallback"
    description = derive_description(body)
    param_docs: dict[str, str] = {}
    if isinstance(doc, MacroDoc):
        if is_snake_identifier(doc.name) and doc.name not in taken and \
                not names_a_parameter_value(doc.name, draft, examples):
            name, origin = doc.name, "documenter"
        if isinstance(doc.description, str) and doc.description.strip():
            description = clean_text(doc.description) or description
        if isinstance(doc.param_descriptions, dict):
            param_docs = {k: clean_text(v) for k, v in doc.param_descriptions.items()
                          if isinstance(k, str) and isinstance(v, str) and clean_text(v)}
    return apply_docs(draft, name, description, param_docs), origin


def names_a_parameter_value(name: str, draft: FunctionSchema, examples: list[DocExample]) -> bool:
    """True when `name` holds an object that a parameter chose in the examples but the body does not fix.

    Such a name ("place_peach_on_plate" for a skill whose object is a parameter) tells the coder the skill is
    about the peach, when it is about any object."""
    assert draft.macro is not None
    fixed = {snake(v) for c in draft.macro.body for v in c.args.values() if isinstance(v, str)
             and not isinstance(v, ParamRef)}
    words = set(name.split("_"))
    for ex in examples:
        for call in ex.program:
            for v in call.args.values():
                if isinstance(v, str) and not isinstance(v, ParamRef):
                    w = snake(v)
                    kind = w.rstrip("0123456789").rstrip("_")
                    if w not in fixed and (w in words or (len(kind) >= 3 and kind in words and kind not in
                                                          {snake(f).rstrip("0123456789") for f in fixed})):
                        return True
    return False


def apply_docs(draft: FunctionSchema, name: str, description: str, param_docs: dict[str, str]) -> FunctionSchema:
    params = tuple(replace(p, description=param_docs.get(p.name, p.description)) for p in draft.params)
    return replace(draft, name=name, description=description, params=params)


def name_macros(
    learned: list[LearnedMacro],
    store: SchemaStore,
    documenter: Documenter | None,
    known: dict[str, Known],
    reserved: set[str],
    prompts: list[str],
    programs: list[list[Call] | None],
) -> list[tuple[FunctionSchema, str]]:
    """Schemas for `learned`, in order, with (schema, origin): origin "known", "documenter" or "fallback".

    `known` maps body keys to existing names/docs (kept, no documentation call); `reserved` holds names that may
    not be given to a new macro (primitives, deleted or other macros' names).
    """
    # Names of known bodies are claimed first, so a new macro earlier in the list cannot take one of them.
    kept = {m.key: known[m.key] for m in learned if m.key in known}
    taken = set(reserved) | {s.name for s in store} | {k.name for k in kept.values()}
    out: list[tuple[FunctionSchema, str]] = []
    for m in learned:
        k = kept.get(m.key)
        if k is not None:
            draft = draft_schema(m, store, k.name)
            schema = apply_docs(draft, k.name, k.description, k.param_descriptions)
            origin = "known"
        else:
            draft = draft_schema(m, store, unique_name("skill", taken))
            schema, origin = document(draft, examples_for(m, prompts, programs), taken, documenter)
        taken.add(schema.name)
        out.append((schema, origin))
    return out


def param_descriptions(schema: FunctionSchema) -> dict[str, str]:
    return {p.name: p.description for p in schema.params}


def rename_calls(program: list[Call], names: dict[str, str]) -> list[Call]:
    return [Call(names.get(c.function, c.function), dict(c.args)) for c in program]


def describe_body(schema: FunctionSchema) -> list[str]:
    """The body as lines `function(arg=value, param=<name>)`, for listings."""
    assert schema.macro is not None
    return [str(c) for c in schema.macro.body]


def json_source(schema: FunctionSchema) -> dict[str, Any]:
    return dict(schema.macro.source) if schema.macro is not None else {}
