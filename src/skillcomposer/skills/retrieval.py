"""Pick the macros most relevant to a request when the library holds more than fit a prompt budget.

Lexical and offline: BM25 over a small document per macro (its name split at underscores, description,
parameter names, the string constants in its body such as "Plate", and prompts where it was used), ties broken
by how often the coder used it. No model, no network; deterministic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..program.model import ParamRef
from ..program.schemas import FunctionSchema


@dataclass(frozen=True)
class RetrievalConfig:
    budget: int = 8  # at most this many macros go to the coder
    use_prompts: bool = True  # include prompts where the macro was used in its document
    k1: float = 1.2
    b: float = 0.75


def tokens(text: str) -> list[str]:
    out: list[str] = []
    word: list[str] = []
    for ch in text.lower() + " ":
        if ch.isalnum():
            word.append(ch)
        elif word:
            out.append(_stem("".join(word)))
            word = []
    return out


def _stem(w: str) -> str:
    # Only plural "s" and "ing": stripping "es"/"ed" would split "plate" from "plates".
    if len(w) > 5 and w.endswith("ing"):
        return w[:-3]
    if len(w) > 3 and w.endswith("s") and not w.endswith("ss"):
        return w[:-1]
    return w


def document_text(schema: FunctionSchema, use_prompts: bool = True) -> str:
    parts = [schema.name.replace("_", " "), schema.description]
    parts += [p.name.replace("_", " ") for p in schema.params]
    if schema.macro is not None:
        for c in schema.macro.body:
            parts.append(c.function.replace("_", " "))
            parts += [v for v in c.args.values() if isinstance(v, str) and not isinstance(v, ParamRef)]
        if use_prompts:
            prompts = schema.macro.source.get("prompts") or []
            parts += [p for p in prompts if isinstance(p, str)]
    return " ".join(parts)


def select(
    request: str,
    macros: list[FunctionSchema],
    config: RetrievalConfig | None = None,
    usage: dict[str, int] | None = None,
) -> list[FunctionSchema]:
    """All macros if they fit the budget; otherwise the `budget` best for `request`, in library order."""
    config = config or RetrievalConfig()
    if config.budget <= 0:
        return []
    if len(macros) <= config.budget:
        return list(macros)
    scores = score(request, macros, config)
    usage = usage or {}
    order = sorted(range(len(macros)), key=lambda i: (-scores[i], -usage.get(macros[i].name, 0), i))
    keep = set(order[: config.budget])
    return [m for i, m in enumerate(macros) if i in keep]


def score(request: str, macros: list[FunctionSchema], config: RetrievalConfig | None = None) -> list[float]:
    config = config or RetrievalConfig()
    docs = [tokens(document_text(m, config.use_prompts)) for m in macros]
    query = set(tokens(request))
    n = len(docs)
    avg = sum(len(d) for d in docs) / n if n else 0.0
    df = {t: sum(1 for d in docs if t in d) for t in query}
    out = []
    for d in docs:
        s = 0.0
        for t in query:
            tf = d.count(t)
            if not tf:
                continue
            idf = math.log(1 + (n - df[t] + 0.5) / (df[t] + 0.5))
            s += idf * tf * (config.k1 + 1) / (tf + config.k1 * (1 - config.b + config.b * len(d) / (avg or 1)))
        out.append(s)
    return out

