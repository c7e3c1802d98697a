"""Reading a role's JSON answer: the whole text as one JSON value, or the first JSON value in it (models like to
wrap answers in prose or code fences). Decoding is json's own; nothing is cut out by pattern."""

from __future__ import annotations

import json
from typing import Any


def first_json_object(text: str) -> dict[str, Any] | None:
    text = text.strip()
    try:
        value = json.loads(text)
        return value if isinstance(value, dict) else None
    except ValueError:
        pass
    dec = json.JSONDecoder()
    start = text.find("{")
    while start != -1:
        try:
            value, _ = dec.raw_decode(text, start)
            if isinstance(value, dict):
                return value
        except ValueError:
            pass
        start = text.find("{", start + 1)
    return None
