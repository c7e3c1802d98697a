"""The skills file: how a macro is written as JSON (in the library's rows and in exported files), and the strict
check of a file before anything of it is imported (as strict as model output: names, bodies, parameter types).
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..core.errors import SkillComposerError
from ..program.model import ParamRef, program_from_json, program_to_json
from ..program.naming import is_snake_identifier
from ..program.schemas import FunctionSchema, MacroDef, SchemaStore
from .judge import body_key
from .macro_schema import clean_text

SCHEMA_VERSION = 1
EXPORT_FORMAT = "skillcomposer-skills"


class LibraryError(SkillComposerError, ValueError):
    """A request the library refuses (unknown name, name taken, bad file, ...); nothing was changed."""


def key_of(schema: FunctionSchema) -> str:
    """A macro's identity: its canonical body."""
    assert schema.macro is not None
    return body_key(schema.macro.body)


def read_export(path: str | Path, primitives: SchemaStore) -> list[FunctionSchema]:
    """The macros of an exported file, checked; LibraryError says what is wrong and where."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise LibraryError(f"cannot read {path}: {exc.strerror or exc}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise LibraryError(f"{path} is not JSON: {exc}") from None
    except RecursionError:
        raise LibraryError(f"{path} is not a skills file: its JSON is nested too deeply") from None
    return parse_export(data, primitives)


def schema_to_json(schema: FunctionSchema) -> dict[str, Any]:
    assert schema.macro is not None
    return {"schema": schema.to_openai(), "body": program_to_json(list(schema.macro.body)),
            "source": schema.macro.source}


def schema_from_json(obj: dict[str, Any]) -> FunctionSchema:
    s = FunctionSchema.from_openai(obj["schema"], "macro")
    body = tuple(program_from_json(obj["body"]))
    return replace(s, macro=MacroDef(body, dict(obj.get("source") or {})))


def parse_export(data: Any, primitives: SchemaStore) -> list[FunctionSchema]:
    """Check an exported file as strictly as model output; raises LibraryError naming the first problem."""
    if not isinstance(data, dict) or data.get("format") != EXPORT_FORMAT:
        raise LibraryError(f"not a skills file: expected an object with \"format\": \"{EXPORT_FORMAT}\"")
    if data.get("version") != SCHEMA_VERSION:
        raise LibraryError(f"unsupported skills file version {data.get('version')!r} (this build reads "
                           f"{SCHEMA_VERSION})")
    items = data.get("macros")
    if not isinstance(items, list):
        raise LibraryError("\"macros\" must be a list")
    out: list[FunctionSchema] = []
    seen_names: set[str] = set()
    seen_keys: set[str] = set()
    for i, item in enumerate(items):
        where = f"macro {i + 1}"
        if not isinstance(item, dict) or not isinstance(item.get("body"), list):
            raise LibraryError(f"{where}: expected an object with \"schema\" and a \"body\" list")
        if not isinstance(item.get("schema"), dict):
            raise LibraryError(f"{where}: expected a \"schema\" object (the function's name, description and "
                               "parameters) beside its \"body\"")
        try:
            schema = schema_from_json(item)
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            raise LibraryError(f"{where}: {exc}") from None
        where = f"macro {i + 1} ({clean_text(str(schema.name), 64)})"  # the file's text, but one line
        texts = [schema.description] + [p.description for p in schema.params]
        if not all(isinstance(t, str) for t in texts):
            raise LibraryError(f"{where}: descriptions must be strings")
        # a file's descriptions reach the coder's prompt and the page: one clean line each, like a model's
        schema = replace(schema, description=clean_text(schema.description),
                         params=tuple(replace(p, description=clean_text(p.description)) for p in schema.params))
        if not is_snake_identifier(schema.name):
            raise LibraryError(f"{where}: the name must be snake_case letters, digits and _")
        if schema.name in primitives:
            raise LibraryError(f"{where}: the name is a primitive's")
        if schema.name in seen_names:
            raise LibraryError(f"{where}: the name appears twice in the file")
        _check_body(schema, primitives, where)
        key = key_of(schema)
        if key in seen_keys:
            raise LibraryError(f"{where}: the same body appears twice in the file")
        seen_names.add(schema.name)
        seen_keys.add(key)
        out.append(schema)
    return out


def _check_body(schema: FunctionSchema, primitives: SchemaStore, where: str) -> None:
    assert schema.macro is not None
    body = schema.macro.body
    if not body:
        raise LibraryError(f"{where}: the body is empty")
    declared = {p.name: p for p in schema.params}
    used: set[str] = set()
    for j, call in enumerate(body):
        prim = primitives.get(call.function)
        if prim is None or prim.kind != "primitive":
            raise LibraryError(f"{where}: body call {j + 1} calls {call.function!r}, which is not a primitive")
        for arg, value in call.args.items():
            p = prim.param(arg)
            if p is None:
                raise LibraryError(f"{where}: body call {j + 1} ({call.function}) has no argument {arg!r}")
            if isinstance(value, ParamRef):
                mp = declared.get(value.name)
                if mp is None:
                    raise LibraryError(f"{where}: body call {j + 1} uses undeclared parameter {value.name!r}")
                if mp.type != p.type:
                    raise LibraryError(f"{where}: parameter {value.name!r} is {mp.type} but fills "
                                       f"{call.function}.{arg}, which is {p.type}")
                used.add(value.name)
            elif not _value_fits(value, p.type, p.nullable):
                raise LibraryError(f"{where}: body call {j + 1}: {call.function}.{arg} = {value!r} is not "
                                   f"a {p.type}")
        for p in prim.params:
            if p.required and p.name not in call.args:
                raise LibraryError(f"{where}: body call {j + 1} ({call.function}) lacks required {p.name!r}")
    unused = sorted(set(declared) - used)
    if unused:
        raise LibraryError(f"{where}: parameter(s) {', '.join(unused)} are declared but not used in the body")


def _value_fits(value: Any, type_: str, nullable: bool) -> bool:
    if value is None:
        return nullable
    if type_ == "string":
        return isinstance(value, str)
    if type_ == "boolean":
        return isinstance(value, bool)
    if type_ == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    if type_ == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    return False
