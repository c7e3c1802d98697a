"""The program language: calls over function schemas, parsed, validated, expanded and turned into s-expressions.

Pure: nothing here imports the simulator, an LLM client, the UI or Stitch.
"""

from .describe import describe_call, describe_program
from .expand import ExpansionError, expand, fill_defaults
from .model import Call, ParamRef, Program, program_from_json, program_to_json
from .parse import ParseResult, parse_program, program_to_text
from .schemas import FunctionSchema, MacroDef, Param, SchemaStore, load_primitives
from .sexpr import (
    SexprError,
    decode_value,
    encode_value,
    format_sexpr,
    parse_sexpr,
    program_to_sexpr,
    sexpr_to_program,
)
from .validate import Problem, SceneFacts, validate

__all__ = [
    "Call", "ExpansionError", "FunctionSchema", "MacroDef", "Param", "ParamRef", "ParseResult", "Problem",
    "Program", "SceneFacts", "SchemaStore", "SexprError", "decode_value", "describe_call", "describe_program",
    "encode_value", "expand", "fill_defaults", "format_sexpr", "load_primitives", "parse_program",
    "parse_sexpr", "program_from_json", "program_to_json", "program_to_sexpr", "program_to_text",
    "sexpr_to_program", "validate",
]
