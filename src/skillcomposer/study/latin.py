"""Counterbalancing: a participant's number picks a row of a balanced Latin square over the conditions.

Balanced (Williams) square: over n participants (2n when n is odd) every condition comes at every position
equally often, and every condition directly follows every other equally often, so order and carry-over effects
cancel out across the sample.
"""

from __future__ import annotations


def balanced_latin_square(n: int) -> list[list[int]]:
    """Rows of condition indices: n rows for even n, 2n for odd n (each row then also reversed)."""
    if n < 1:
        raise ValueError("a Latin square needs at least one condition")
    first, lo, hi = [0], 1, n - 1
    while len(first) < n:  # 0, 1, n-1, 2, n-2, ...
        first.append(lo)
        lo += 1
        if len(first) < n:
            first.append(hi)
            hi -= 1
    rows = [[(c + r) % n for c in first] for r in range(n)]
    if n % 2:
        rows += [list(reversed(r)) for r in rows]
    return rows


def participant_number(participant: str) -> int:
    """The number a participant id ends with ("P07" -> 7); the id must end in digits."""
    pid = participant.strip()
    if not pid or len(pid) > 40 or not pid.replace("-", "").replace("_", "").isalnum() or not pid.isascii():
        raise ValueError(f"participant id {participant!r}: use up to 40 letters, digits, - and _ (e.g. P07)")
    digits = ""
    for ch in reversed(pid):
        if not ch.isdigit():
            break
        digits = ch + digits
    if not digits or int(digits) < 1:
        raise ValueError(f"participant id {participant!r} must end in a number from 1 (e.g. P07), which picks "
                         "the counterbalanced order")
    return int(digits)


def condition_order(names: list[str] | tuple[str, ...], participant: str) -> list[str]:
    rows = balanced_latin_square(len(names))
    row = rows[(participant_number(participant) - 1) % len(rows)]
    return [names[i] for i in row]
