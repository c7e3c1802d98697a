"""The program data model: a program is an ordered list of calls over function schemas.

Values are plain JSON values (str, int, float, bool, None, lists, dicts). Inside a macro body an argument may
instead be a `ParamRef`, a hole filled from the macro's own parameters when the macro is expanded.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

JSONValue = None | bool | int | float | str | list["JSONValue"] | dict[str, "JSONValue"]


@dataclass(frozen=True)
class ParamRef:
    """A reference to a macro parameter inside a macro body. JSON form: {"$param": "name"}."""

    name: str

    def to_json(self) -> dict[str, str]:
        return {"$param": self.name}


@dataclass(frozen=True)
class Call:
    """One function call. `args` maps argument names to JSON values (or ParamRefs in macro bodies)."""

    function: str
    args: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"function": self.function, "args": {k: _value_to_json(v) for k, v in self.args.items()}}

    @staticmethod
    def from_json(obj: dict[str, Any]) -> Call:
        """Build a call from its canonical JSON form; raises ValueError on any other shape.

        The forgiving reader for model output is `skillcomposer.program.parse`; this is for our own files.
        """
        if not isinstance(obj, dict) or not isinstance(obj.get("function"), str):
            raise ValueError(f"not a call object: {obj!r:.120}")
        args = obj.get("args", {})
        if args is None:
            args = {}
        if not isinstance(args, dict):
            raise ValueError(f"call {obj['function']!r}: 'args' must be an object, got {type(args).__name__}")
        return Call(obj["function"], {str(k): _value_from_json(v) for k, v in args.items()})

    def __str__(self) -> str:
        inner = ", ".join(f"{k}={_short(v)}" for k, v in self.args.items())
        return f"{self.function}({inner})"


Program = list[Call]


def program_to_json(program: list[Call]) -> list[dict[str, Any]]:
    return [c.to_json() for c in program]


def program_from_json(items: list[dict[str, Any]]) -> list[Call]:
    if not isinstance(items, list):
        raise ValueError("a program must be a JSON list of calls")
    return [Call.from_json(i) for i in items]


def _value_to_json(v: Any) -> Any:
    if isinstance(v, ParamRef):
        return v.to_json()
    if isinstance(v, list):
        return [_value_to_json(x) for x in v]
    if isinstance(v, dict):
        return {k: _value_to_json(x) for k, x in v.items()}
    return v


def _value_from_json(v: Any) -> Any:
    if isinstance(v, dict):
        if set(v) == {"$param"} and isinstance(v["$param"], str):
            return ParamRef(v["$param"])
        return {k: _value_from_json(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_value_from_json(x) for x in v]
    return v


def _short(v: Any) -> str:
    if isinstance(v, ParamRef):
        return f"<{v.name}>"
    if isinstance(v, str):
        return repr(v)
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)
