# Moved to skillcomposer.program.naming (the planner uses it too); this re-export goes once callers import from there.
from ..program.naming import (  # noqa: F401
    MAX_NAME,
    USER_TARGETS,
    derive_description,
    derive_name,
    is_snake_identifier,
    snake,
    unique_name,
)
