# Moved to skillcomposer.core.roles; this re-export goes once every caller imports from there.
from ..core.roles import (  # noqa: F401
    Coder,
    CoderReply,
    CoderRequest,
    DocExample,
    DocRequest,
    Documenter,
    EvalRequest,
    Evaluator,
    MacroDoc,
    Roles,
    Summarizer,
    Turn,
    Usage,
    Verdict,
)
