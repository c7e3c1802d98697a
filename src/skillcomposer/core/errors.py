"""The package's errors: `SkillComposerError`, the one base every exception class of skillcomposer derives from
(defined in program/errors.py, the lowest layer, so `program/` can use it too), and the errors that several
rooms raise.

Subclasses keep a builtin secondary base (ValueError, RuntimeError, LookupError) where callers catch that.
"""

from __future__ import annotations

from ..program.errors import SkillComposerError


class UsageError(SkillComposerError):
    """Bad command-line usage caught after argparse (exit 2); raised by the root CLI and the rooms' CLIs."""


__all__ = ["SkillComposerError", "UsageError"]
