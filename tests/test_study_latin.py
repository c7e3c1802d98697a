"""Counterbalancing: the balanced Latin square puts every condition at every position, and after every other
condition, equally often."""

from __future__ import annotations

from collections import Counter

import pytest

from skillcomposer.study.latin import balanced_latin_square, condition_order, participant_number


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_balanced(n):
    rows = balanced_latin_square(n)
    assert len(rows) == (n if n % 2 == 0 else 2 * n)
    reps = len(rows) // n
    for r in rows:
        assert sorted(r) == list(range(n))
    for pos in range(n):
        assert Counter(r[pos] for r in rows) == {c: reps for c in range(n)}
    pairs = Counter((r[i], r[i + 1]) for r in rows for i in range(n - 1))
    assert set(pairs.values()) == {reps} and len(pairs) == n * (n - 1)


def test_two_conditions_alternate_by_participant():
    names = ["baseline", "full"]
    orders = [condition_order(names, f"P{i:02d}") for i in range(1, 13)]
    assert orders[0] == ["baseline", "full"] and orders[1] == ["full", "baseline"]
    assert Counter(o[0] for o in orders) == {"baseline": 6, "full": 6}


def test_participant_ids():
    assert participant_number("P07") == 7 and participant_number("s-12") == 12
    for bad in ("Pete", "P0", "", "P 1", "../P1", "P1;drop"):
        with pytest.raises(ValueError, match="participant id"):
            participant_number(bad)
