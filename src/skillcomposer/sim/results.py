# Moved to skillcomposer.core.results; this re-export goes once every caller imports from there.
from ..core.results import (  # noqa: F401
    ALREADY_HOLDING,
    BAD_ARGS,
    COLLISION_PERSON,
    DROPPED,
    GRASP_MISSED,
    KINDS,
    NOTHING_HELD,
    UNKNOWN_OBJECT,
    UNREACHABLE,
    UNSTABLE,
    CallResult,
    RunResult,
    failure,
    success,
)
