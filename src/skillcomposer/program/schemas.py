"""Function schemas (OpenAI tool format) and the store that holds primitives and learned macros."""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from importlib import resources
from typing import Any, Literal

from .model import Call

Kind = Literal["primitive", "macro"]
JSON_TYPES = ("string", "number", "integer", "boolean")
_NO_DEFAULT = object()


@dataclass(frozen=True)
class Param:
    """One parameter. `default` is `Param.NO_DEFAULT` when the parameter has none (it is then required)."""

    name: str
    type: str  # one of JSON_TYPES
    description: str = ""
    default: Any = _NO_DEFAULT
    required: bool = False
    enum: tuple[Any, ...] | None = None
    nullable: bool = False  # a default of null (get_info's name) makes None a legal value
    # Sane ranges for numbers (JSON Schema's minimum / maximum / exclusiveMinimum / exclusiveMaximum).
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: float | None = None
    exclusive_maximum: float | None = None
    # What a string names, for the validator: "object" (an exact scene object), "object_or_target" (an object
    # or an extra target such as "mouth"), "object_query" (a partial, case-insensitive match). JSON: x-refers-to.
    refers_to: str | None = None

    NO_DEFAULT = _NO_DEFAULT

    @property
    def has_default(self) -> bool:
        return self.default is not _NO_DEFAULT

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"type": self.type, "description": self.description}
        if self.has_default:
            out["default"] = self.default
        if self.enum is not None:
            out["enum"] = list(self.enum)
        for key, value in (("minimum", self.minimum), ("maximum", self.maximum),
                           ("exclusiveMinimum", self.exclusive_minimum),
                           ("exclusiveMaximum", self.exclusive_maximum)):
            if value is not None:
                out[key] = value
        # refers_to stays out of the OpenAI form: strict tool schemas reject unknown keywords.
        return out


@dataclass(frozen=True)
class MacroDef:
    """A learned macro's body: primitive calls whose arguments may be ParamRefs to the macro's params."""

    body: tuple[Call, ...]
    source: dict[str, Any] = field(default_factory=dict)  # provenance, e.g. the stitch body, uses


@dataclass(frozen=True)
class FunctionSchema:
    name: str
    description: str
    params: tuple[Param, ...]
    kind: Kind = "primitive"
    macro: MacroDef | None = None  # set iff kind == "macro"

    def param(self, name: str) -> Param | None:
        return next((p for p in self.params if p.name == name), None)

    @property
    def param_names(self) -> list[str]:
        return [p.name for p in self.params]

    def to_openai(self) -> dict[str, Any]:
        """The schema in OpenAI's tool format: {"type": "function", "function": {...}}."""
        return {
            "type": "function",
            "function": {
                "name": self.name,
                "description": self.description,
                "parameters": {
                    "type": "object",
                    "properties": {p.name: p.to_json() for p in self.params},
                    "required": [p.name for p in self.params if p.required],
                },
            },
        }

    @staticmethod
    def from_openai(obj: dict[str, Any], kind: Kind = "primitive") -> FunctionSchema:
        """Read a schema in OpenAI tool format (with or without the {"type":"function"} wrapper)."""
        fn = obj.get("function", obj) if isinstance(obj, dict) else None
        if not isinstance(fn, dict) or not isinstance(fn.get("name"), str):
            raise ValueError(f"not a function schema: {obj!r:.120}")
        spec = fn.get("parameters") or {}
        props = spec.get("properties") or {}
        required = set(spec.get("required") or [])
        params = []
        for pname, p in props.items():
            ptype = p.get("type", "string")
            if isinstance(ptype, list):  # e.g. ["string", "null"]
                nullable = "null" in ptype
                ptype = next((t for t in ptype if t != "null"), "string")
            else:
                nullable = False
            if ptype not in JSON_TYPES:
                raise ValueError(f"schema {fn['name']!r}: parameter {pname!r} has unsupported type {ptype!r}")
            default = p.get("default", _NO_DEFAULT)
            params.append(
                Param(
                    name=pname,
                    type=ptype,
                    description=p.get("description", ""),
                    default=default,
                    required=pname in required,
                    enum=tuple(p["enum"]) if "enum" in p else None,
                    nullable=nullable or (default is None),
                    minimum=p.get("minimum"),
                    maximum=p.get("maximum"),
                    exclusive_minimum=p.get("exclusiveMinimum"),
                    exclusive_maximum=p.get("exclusiveMaximum"),
                    refers_to=p.get("x-refers-to"),
                )
            )
        return FunctionSchema(fn["name"], fn.get("description", ""), tuple(params), kind)


def load_primitives(path: str | None = None) -> list[FunctionSchema]:
    """The five primitives from the packaged data file (or from `path`, e.g. the seed's own schemas)."""
    if path is None:
        text = resources.files("skillcomposer.program").joinpath("primitives.json").read_text()
    else:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    data = json.loads(text)
    if not isinstance(data, list):
        raise ValueError("a schema file must hold a JSON list of function schemas")
    return [FunctionSchema.from_openai(item, "primitive") for item in data]


class SchemaStore:
    """Primitives plus learned macros, by name. Order is stable: primitives first, then macros as added."""

    def __init__(self, schemas: list[FunctionSchema] | None = None):
        self._by_name: dict[str, FunctionSchema] = {}
        for s in schemas if schemas is not None else load_primitives():
            self.add(s)

    def add(self, schema: FunctionSchema) -> None:
        if schema.kind == "macro" and schema.macro is None:
            raise ValueError(f"macro {schema.name!r} has no body")
        existing = self._by_name.get(schema.name)
        if existing is not None and existing.kind == "primitive":
            raise ValueError(f"{schema.name!r} is a primitive and cannot be redefined")
        self._by_name[schema.name] = schema

    def remove(self, name: str) -> None:
        s = self._by_name.get(name)
        if s is not None and s.kind == "primitive":
            raise ValueError(f"{name!r} is a primitive and cannot be removed")
        self._by_name.pop(name, None)

    def get(self, name: str) -> FunctionSchema | None:
        return self._by_name.get(name)

    def __contains__(self, name: object) -> bool:
        return name in self._by_name

    def __iter__(self):
        return iter(self._by_name.values())

    def __len__(self) -> int:
        return len(self._by_name)

    @property
    def names(self) -> list[str]:
        return list(self._by_name)

    def primitives(self) -> list[FunctionSchema]:
        return [s for s in self._by_name.values() if s.kind == "primitive"]

    def macros(self) -> list[FunctionSchema]:
        return [s for s in self._by_name.values() if s.kind == "macro"]

    def with_macros(self, macros: list[FunctionSchema]) -> SchemaStore:
        """A copy holding these primitives and exactly `macros` (the library's current set)."""
        return SchemaStore(self.primitives() + list(macros))

    def copy(self) -> SchemaStore:
        return SchemaStore(list(self._by_name.values()))

    def to_openai(self) -> list[dict[str, Any]]:
        return [s.to_openai() for s in self._by_name.values()]

    def rename(self, old: str, new: str) -> None:
        s = self._by_name.get(old)
        if s is None or s.kind != "macro":
            raise ValueError(f"no macro called {old!r}")
        if new in self._by_name:
            raise ValueError(f"the name {new!r} is taken")
        self._by_name = {(new if k == old else k): (replace(v, name=new) if k == old else v)
                         for k, v in self._by_name.items()}
