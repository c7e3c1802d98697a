"""The base of every exception the package defines. It lives in the lowest layer so that `program/`'s own errors
can derive from it; every other room imports it from `skillcomposer.core.errors`."""

from __future__ import annotations


class SkillComposerError(Exception):
    """Base of every exception class defined in skillcomposer."""


class ParseFailure(SkillComposerError):
    """Inside the program parser: what the user is told; `parse_program` returns it as ParseResult.error."""
